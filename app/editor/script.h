// Scripted editor sessions (`aoas edit --script FILE`), for end-to-end tests and demos: one
// command per line, run one per frame once the window is up; '#' starts a comment.
//   set POINTER VALUE   a JSON pointer of the style file format and a JSON value (a bare
//                       word is taken as a string): set /sun/elevationDeg 12
//   undo | redo | new | quit
//   open PATH | save [PATH] | screenshot PATH.png
//   frames N            let N frames go by (the preview refines, timers report)
//   view camera|dome|cross
//   camera YAW PITCH FOV  (degrees)
//   key CHORD...        quick taps (ctrl+s, ctrl+shift+z), each pressed and released through
//                       the window's key events before the next frame looks at the keyboard
//   recovery recover|discard   answers the crash-recovery offer shown now
// Commands never ask: open and new drop unsaved changes, quit leaves as a clean quit does.
// A command that fails stops the script with "FILE:LINE: what went wrong".
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "editor/document.h"
#include "editor/key_presses.h"
#include "editor/picking.h"

namespace sky::editor {

enum class ScriptVerb { Set, Undo, Redo, New, Open, Save, Screenshot, Frames, View, Camera, Key, Recovery, Quit };

struct ScriptCommand {
  ScriptVerb verb = ScriptVerb::Quit;
  std::string pointer;                     // set
  std::string value;                       // set: the value's text; open, save, screenshot: the path
  int frames = 0;                          // frames
  PreviewView view = PreviewView::Camera;  // view
  Camera camera;                           // camera
  std::vector<KeyChord> chords;            // key
  bool recover = false;                    // recovery: recover (else discard)
  std::string where;                       // "FILE:LINE", prefixed to its errors
};

struct ScriptParseResult {
  std::vector<ScriptCommand> commands;
  std::vector<std::string> errors;  // "FILE:LINE: ..."
  bool ok() const { return errors.empty(); }
};
ScriptParseResult parseScript(std::string_view text, const std::string& sourceName);
ScriptParseResult loadScriptFile(const std::string& path);

// `set`: the style as its file's JSON, the value put at the pointer, read back by the style
// loader (so the result is a valid style, or the loader's message). The pointer's parent must
// exist; a key the loader does not know is an error here, not a warning.
struct SetResult {
  std::optional<Style> style;
  std::string error;
};
SetResult applySetCommand(const Style& style, const std::string& pointer, const std::string& valueText);

// What a script drives: the editor, or a test's stand-in.
class ScriptHost {
 public:
  virtual ~ScriptHost() = default;
  virtual StyleDocument& document() = 0;
  // Each returns "" on success, else the reason.
  virtual std::string newDocument() = 0;
  virtual std::string openFile(const std::string& path) = 0;
  virtual std::string saveFile(const std::string& path) = 0;  // "" = the document's own path
  // Taken once the preview shows its full-resolution image; a failure to write it stops the
  // script there.
  virtual std::string requestScreenshot(const std::string& path) = 0;
  // True while an earlier command has not taken effect yet (a screenshot waiting for the
  // preview): the runner waits.
  virtual bool busy() const = 0;
  virtual void showView(PreviewView view) = 0;
  virtual void setCamera(const Camera& camera) = 0;
  // Taps the chords through the window's key callback at the start of the next frame; busy()
  // until then.
  virtual void tapKeys(const std::vector<KeyChord>& chords) = 0;
  // Recover or discard the recovery file offered now; busy() until it is done. "" or why not
  // (none is offered).
  virtual std::string answerRecovery(bool recover) = 0;
  // Leaves the editor as a clean quit does, unsaved changes discarded.
  virtual void quit() = 0;
};

class ScriptRunner {
 public:
  explicit ScriptRunner(std::vector<ScriptCommand> commands) : commands_(std::move(commands)) {}
  // One frame's share: waits for the host, counts down a `frames` wait or runs the next
  // command. "" or the error.
  std::string step(ScriptHost& host);
  bool finished() const { return next_ >= commands_.size() && waitFrames_ == 0; }

 private:
  std::string run(const ScriptCommand& command, ScriptHost& host);
  std::vector<ScriptCommand> commands_;
  std::size_t next_ = 0;
  int waitFrames_ = 0;
};

}  // namespace sky::editor
