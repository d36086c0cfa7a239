// What the editor remembers between runs (recent files, the window's size), where it keeps
// it (the config folder: $XDG_CONFIG_HOME/aoas, else ~/.config/aoas, which also holds
// imgui.ini and the recovery files), and where it finds the preset styles.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace sky::editor {

// $XDG_CONFIG_HOME/aoas when that is set to an absolute path, else $HOME/.config/aoas; "" when
// neither is usable.
std::string configDirectoryFor(const char* xdgConfigHome, const char* home);
std::string configDirectory();

struct EditorSettings {
  std::vector<std::string> recentFiles;  // absolute paths, most recent first
  int windowWidth = 1440;
  int windowHeight = 900;
};
inline constexpr std::size_t kMaxRecentFiles = 10;
inline constexpr int kMinWindowSize = 320;
inline constexpr int kMaxWindowSize = 16384;

// A missing file gives the defaults; a damaged one gives the defaults and *warning (values it
// can read are kept).
EditorSettings loadSettings(const std::string& file, std::string* warning = nullptr);
// The same from the file's text (`file` names it in the warning): the fuzzer's entry.
EditorSettings parseSettingsText(std::string_view text, const std::string& file, std::string* warning = nullptr);
// Atomic (temporary file, rename); "" on success.
std::string saveSettings(const EditorSettings& settings, const std::string& file);

// Puts `path` (made absolute) first in the list, once, keeping at most kMaxRecentFiles.
void rememberRecentFile(EditorSettings& settings, const std::string& path);
void forgetRecentFile(EditorSettings& settings, const std::string& path);

// The preset styles: every *.json (but the schema) in each folder's styles/ subfolder, in
// name order, each file once even when two folders are the same.
struct Preset {
  std::string name;  // the file name without .json
  std::string path;
};
std::vector<Preset> findPresets(const std::vector<std::string>& folders);

}  // namespace sky::editor
