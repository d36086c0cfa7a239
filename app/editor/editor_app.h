// `aoas edit`: the live sky editor. A GLFW window with a GL context, Dear ImGui panels over a
// StyleDocument, and the shared GPU renderer drawing the preview; or, with no display, a
// headless export of the style instead.
#pragma once

#include <string>

namespace sky::editor {

struct EditorOptions {
  std::string stylePath;                // "" = the built-in default style
  std::string scriptPath;               // "" = an interactive session (script.h)
  std::string fallbackOutputDir = ".";  // where the no-display export writes
};

struct EditorExit {
  int code = 0;
  std::string error;  // one line (or the loader's lines) when code != 0
};

EditorExit runEditor(const EditorOptions& options);

}  // namespace sky::editor
