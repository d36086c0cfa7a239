#include "editor/script.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <variant>

#include <nlohmann/json.hpp>

#include "sky_core/style_json.h"

namespace sky::editor {
namespace {

constexpr int kMaxWaitFrames = 100000;

std::string_view trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

// The first word of `s` and what follows it (trimmed).
std::pair<std::string, std::string> splitWord(std::string_view s) {
  s = trimmed(s);
  const auto space = s.find_first_of(" \t");
  if (space == std::string_view::npos) return {std::string(s), ""};
  return {std::string(s.substr(0, space)), std::string(trimmed(s.substr(space)))};
}

std::optional<double> finiteNumber(const std::string& word) {
  try {
    std::size_t used = 0;
    const double x = std::stod(word, &used);
    if (used == word.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

const std::pair<const char*, ScriptVerb> kVerbs[] = {
    {"set", ScriptVerb::Set},
    {"undo", ScriptVerb::Undo},
    {"redo", ScriptVerb::Redo},
    {"new", ScriptVerb::New},
    {"open", ScriptVerb::Open},
    {"save", ScriptVerb::Save},
    {"screenshot", ScriptVerb::Screenshot},
    {"frames", ScriptVerb::Frames},
    {"view", ScriptVerb::View},
    {"camera", ScriptVerb::Camera},
    {"key", ScriptVerb::Key},
    {"recovery", ScriptVerb::Recovery},
    {"quit", ScriptVerb::Quit},
};

const std::pair<const char*, PreviewView> kViews[] = {
    {"camera", PreviewView::Camera}, {"dome", PreviewView::Dome}, {"cross", PreviewView::CubeCross}};

// Reads the arguments of one command; "" or what is wrong with them.
std::string parseArguments(const std::string& verbWord, const std::string& rest, ScriptCommand& c) {
  switch (c.verb) {
    case ScriptVerb::Set: {
      auto [pointer, value] = splitWord(rest);
      if (pointer.empty() || pointer[0] != '/' || value.empty())
        return "set: expected a JSON pointer and a value (set /sun/elevationDeg 12), got \"" + rest + "\"";
      c.pointer = pointer;
      c.value = value;
      return "";
    }
    case ScriptVerb::Open:
    case ScriptVerb::Screenshot:
      if (rest.empty()) return verbWord + ": expected a file path";
      c.value = rest;
      return "";
    case ScriptVerb::Save: c.value = rest; return "";
    case ScriptVerb::Frames: {
      const auto n = finiteNumber(rest);
      if (!n || *n < 1 || *n > kMaxWaitFrames || *n != std::floor(*n))
        return "frames: expected a whole number in [1, " + std::to_string(kMaxWaitFrames) + "], got \"" + rest + "\"";
      c.frames = int(*n);
      return "";
    }
    case ScriptVerb::View:
      for (const auto& [name, view] : kViews)
        if (rest == name) {
          c.view = view;
          return "";
        }
      return "view: expected camera, dome or cross, got \"" + rest + "\"";
    case ScriptVerb::Camera: {
      std::istringstream words(rest);
      std::string yaw, pitch, fov, extra;
      words >> yaw >> pitch >> fov >> extra;
      const auto y = finiteNumber(yaw), p = finiteNumber(pitch), f = finiteNumber(fov);
      if (!y || !p || !f || !extra.empty() || *p < -90.0 || *p > 90.0 || *f < kMinFieldOfViewDeg ||
          *f > kMaxFieldOfViewDeg)
        return "camera: expected YAW PITCH FOV in degrees (pitch in [-90, 90], fov in [10, 150]), got \"" + rest + "\"";
      c.camera = {*y, *p, *f};
      return "";
    }
    case ScriptVerb::Key: {
      std::istringstream words(rest);
      for (std::string word; words >> word;) {
        const std::optional<KeyChord> chord = parseKeyChord(word);
        if (!chord) return "key: expected chords such as ctrl+s or ctrl+shift+z, got \"" + word + "\"";
        c.chords.push_back(*chord);
      }
      if (c.chords.empty()) return "key: expected chords such as ctrl+s or ctrl+shift+z";
      return "";
    }
    case ScriptVerb::Recovery:
      if (rest != "recover" && rest != "discard") return "recovery: expected recover or discard, got \"" + rest + "\"";
      c.recover = rest == "recover";
      return "";
    case ScriptVerb::Undo:
    case ScriptVerb::Redo:
    case ScriptVerb::New:
    case ScriptVerb::Quit:
      if (!rest.empty()) return verbWord + ": takes no arguments, got \"" + rest + "\"";
      return "";
  }
  return "";
}

}  // namespace

ScriptParseResult parseScript(std::string_view text, const std::string& sourceName) {
  ScriptParseResult result;
  int lineNumber = 0;
  std::istringstream lines{std::string(text)};
  for (std::string line; std::getline(lines, line);) {
    ++lineNumber;
    const std::string_view content = trimmed(line);
    if (content.empty() || content[0] == '#') continue;
    const auto [verbWord, rest] = splitWord(content);
    ScriptCommand command;
    command.where = sourceName + ":" + std::to_string(lineNumber);
    bool known = false;
    for (const auto& [name, verb] : kVerbs)
      if (verbWord == name) {
        command.verb = verb;
        known = true;
      }
    if (!known) {
      result.errors.push_back(command.where + ": unknown command \"" + verbWord +
                              "\" (expected set, undo, redo, new, open, save, screenshot, frames, view, camera, "
                              "key, recovery or quit)");
      continue;
    }
    if (const std::string error = parseArguments(verbWord, rest, command); !error.empty()) {
      result.errors.push_back(command.where + ": " + error);
      continue;
    }
    result.commands.push_back(std::move(command));
  }
  return result;
}

ScriptParseResult loadScriptFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {{}, {path + ": cannot read the script"}};
  std::stringstream text;
  text << in.rdbuf();
  return parseScript(text.str(), path);
}

namespace {

// A pointer as a message shows it: "" for the empty one.
std::string shownPointer(const std::string& pointer) { return pointer.empty() ? "\"\"" : pointer; }

// The set command's pointer resolved in the style's JSON: its reference tokens, or why it names
// no field. Every segment but the last must exist (an object's key, or an index in canonical
// decimal below its array's size); the last must be an existing element of an array (set never
// grows one: "/clouds/shapes/4000000000" must not allocate) or a key of an object. A key the
// style does not have yet is left to the loader, which knows every field and refuses the rest.
std::variant<std::vector<std::string>, std::string> resolveSetPointer(const nlohmann::json& document,
                                                                     const std::string& pointer) {
  const std::string prefix = "set: " + shownPointer(pointer) + ": ";
  if (pointer.empty()) return prefix + "the empty pointer names the whole style (set takes one field; open replaces the style)";
  const auto tokens = splitJsonPointer(pointer);
  if (!tokens)
    return prefix + "not a JSON pointer (it starts with \"/\", and \"~\" is followed by 0 or 1: \"~0\" is \"~\", \"~1\" is \"/\")";
  const nlohmann::json* node = &document;
  std::string at;
  for (std::size_t i = 0; i < tokens->size(); ++i) {
    const std::string& token = (*tokens)[i];
    const std::string where = at.empty() ? "the style" : at;
    const bool last = i + 1 == tokens->size();
    const nlohmann::json* next = nullptr;
    if (node->is_object()) {
      const auto it = node->find(token);
      if (it == node->end()) {
        if (last) break;
        return prefix + "the style has no " + at + "/" + token;
      }
      next = &*it;
    } else if (node->is_array()) {
      const auto index = jsonPointerIndex(token);
      if (!index) return prefix + "\"" + token + "\" is not an index of " + where;
      if (*index >= node->size())
        return prefix + "index " + token + " is out of range (" + where + " has " + std::to_string(node->size()) +
               (node->size() == 1 ? " element)" : " elements)");
      next = &(*node)[*index];
    } else {
      return prefix + where + " is " + std::string(node->type_name()) + ", which has no field \"" + token + "\"";
    }
    at += "/";
    for (const char c : token) at += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
    node = next;
  }
  return *tokens;
}

}  // namespace

SetResult applySetCommand(const Style& style, const std::string& pointer, const std::string& valueText) {
  nlohmann::json document = styleToJson(style);
  const auto resolved = resolveSetPointer(document, pointer);
  if (const auto* error = std::get_if<std::string>(&resolved)) return {std::nullopt, *error};
  nlohmann::json::json_pointer at;
  for (const std::string& token : std::get<std::vector<std::string>>(resolved)) at /= token;
  nlohmann::json value = nlohmann::json::parse(valueText, nullptr, false);
  if (value.is_discarded()) value = valueText;
  document[at] = std::move(value);
  StyleLoadResult loaded = parseStyle(document.dump(), "set " + pointer);
  if (!loaded.ok()) return {std::nullopt, loaded.errors.front()};
  if (!loaded.warnings.empty()) return {std::nullopt, loaded.warnings.front()};
  Style next = std::move(*loaded.style);
  // The file format writes the reference tier as integrated; keep what the style had.
  if (pointer != "/render/model") next.render.model = style.render.model;
  return {std::move(next), ""};
}

std::string ScriptRunner::step(ScriptHost& host) {
  if (host.busy()) return "";
  if (waitFrames_ > 0) {
    --waitFrames_;
    return "";
  }
  if (next_ >= commands_.size()) return "";
  const ScriptCommand& command = commands_[next_++];
  const std::string error = run(command, host);
  return error.empty() ? "" : command.where + ": " + error;
}

std::string ScriptRunner::run(const ScriptCommand& c, ScriptHost& host) {
  StyleDocument& document = host.document();
  switch (c.verb) {
    case ScriptVerb::Set: {
      SetResult r = applySetCommand(document.style(), c.pointer, c.value);
      if (!r.style) return r.error;
      document.apply(*r.style);
      return "";
    }
    case ScriptVerb::Undo: return document.undo() ? "" : "undo: nothing to undo";
    case ScriptVerb::Redo: return document.redo() ? "" : "redo: nothing to redo";
    case ScriptVerb::New: return host.newDocument();
    case ScriptVerb::Open: return host.openFile(c.value);
    case ScriptVerb::Save: return host.saveFile(c.value);
    case ScriptVerb::Screenshot: return host.requestScreenshot(c.value);
    case ScriptVerb::Frames: waitFrames_ = c.frames - 1; return "";
    case ScriptVerb::View: host.showView(c.view); return "";
    case ScriptVerb::Camera: host.setCamera(c.camera); return "";
    case ScriptVerb::Key: host.tapKeys(c.chords); return "";
    case ScriptVerb::Recovery: return host.answerRecovery(c.recover);
    case ScriptVerb::Quit: host.quit(); return "";
  }
  return "";
}

}  // namespace sky::editor
