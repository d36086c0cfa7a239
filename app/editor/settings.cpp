#include "editor/settings.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "sky_core/staged_write.h"

namespace sky::editor {
namespace fs = std::filesystem;

std::string configDirectoryFor(const char* xdgConfigHome, const char* home) {
  if (xdgConfigHome && xdgConfigHome[0] == '/') return (fs::path(xdgConfigHome) / "aoas").string();
  if (home && home[0] == '/') return (fs::path(home) / ".config" / "aoas").string();
  return "";
}

std::string configDirectory() { return configDirectoryFor(std::getenv("XDG_CONFIG_HOME"), std::getenv("HOME")); }

EditorSettings loadSettings(const std::string& file, std::string* warning) {
  EditorSettings settings;
  std::error_code ec;
  if (file.empty() || !fs::exists(file, ec)) return settings;
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return parseSettingsText(text.str(), file, warning);
}

EditorSettings parseSettingsText(std::string_view text, const std::string& file, std::string* warning) {
  EditorSettings settings;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  const auto damaged = [&] {
    if (warning) *warning = file + ": not a settings file, using the defaults";
    return settings;
  };
  if (j.is_discarded() || !j.is_object()) return damaged();
  if (const auto recent = j.find("recentFiles"); recent != j.end() && recent->is_array())
    for (const auto& entry : *recent)
      if (entry.is_string() && settings.recentFiles.size() < kMaxRecentFiles)
        settings.recentFiles.push_back(entry.get<std::string>());
  if (const auto window = j.find("window"); window != j.end() && window->is_object()) {
    const auto size = [&](const char* key, int fallback) {
      const auto v = window->find(key);
      if (v == window->end() || !v->is_number_integer()) return fallback;
      return std::clamp(v->get<int>(), kMinWindowSize, kMaxWindowSize);
    };
    settings.windowWidth = size("width", settings.windowWidth);
    settings.windowHeight = size("height", settings.windowHeight);
  }
  return settings;
}

std::string saveSettings(const EditorSettings& settings, const std::string& file) {
  nlohmann::ordered_json j;
  j["recentFiles"] = settings.recentFiles;
  j["window"] = {{"width", settings.windowWidth}, {"height", settings.windowHeight}};
  std::error_code ec;
  fs::create_directories(fs::path(file).parent_path(), ec);
  const std::string reason = writeFileStaged(file, j.dump(2) + "\n");
  return reason.empty() ? "" : "cannot write " + file + ": " + reason;
}

void rememberRecentFile(EditorSettings& settings, const std::string& path) {
  std::error_code ec;
  const std::string absolute = fs::absolute(path, ec).lexically_normal().string();
  const std::string entry = ec ? path : absolute;
  forgetRecentFile(settings, entry);
  settings.recentFiles.insert(settings.recentFiles.begin(), entry);
  if (settings.recentFiles.size() > kMaxRecentFiles) settings.recentFiles.resize(kMaxRecentFiles);
}

void forgetRecentFile(EditorSettings& settings, const std::string& path) { std::erase(settings.recentFiles, path); }

std::vector<Preset> findPresets(const std::vector<std::string>& folders) {
  std::vector<Preset> presets;
  std::set<std::string> seen;
  for (const std::string& folder : folders) {
    std::error_code ec;
    const fs::path styles = fs::path(folder) / "styles";
    for (fs::directory_iterator it(styles, ec), end; !ec && it != end; it.increment(ec)) {
      const fs::path file = it->path();
      const std::string name = file.filename().string();
      std::error_code fileError;
      if (file.extension() != ".json" || name.ends_with(".schema.json") || !it->is_regular_file(fileError)) continue;
      const std::string canonical = fs::weakly_canonical(file, fileError).string();
      if (!seen.insert(canonical).second) continue;
      presets.push_back({file.stem().string(), file.string()});
    }
  }
  std::sort(presets.begin(), presets.end(), [](const Preset& a, const Preset& b) { return a.name < b.name; });
  return presets;
}

}  // namespace sky::editor
