// The style file format (docs/style-format.md, styles/aoas-style.schema.json): a JSON object
// that mirrors sky::Style one key per field. The loader refuses anything it cannot read
// exactly (the result then holds no style), warns about keys it does not know and keeps them
// (Style::unknown) so that load -> save loses nothing; the saver writes every key in the
// documented order, numbers in their shortest exact form, and replaces files atomically.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sky_core/style.h"

namespace sky {

// The major version this build reads and writes. A file with a greater version is refused;
// older versions go through the loader's migration step before they are read.
inline constexpr int kStyleFormatVersion = 1;

// The value of the required "format" key.
inline constexpr const char* kStyleFormatName = "aoas-style";

// Guards against absurd input, checked before and while parsing.
inline constexpr std::size_t kMaxStyleFileBytes = 16u * 1024u * 1024u;
inline constexpr int kMaxStyleNestingDepth = 64;      // arrays and objects, the top level is 1
inline constexpr std::size_t kMaxCloudShapes = 64;
inline constexpr std::size_t kMaxShapePoints = 256;
inline constexpr std::size_t kMaxReportedStyleErrors = 50;  // then one "N more errors" line

struct StyleLoadResult {
  std::optional<Style> style;         // set exactly when errors is empty
  std::vector<std::string> errors;    // full lines: "<source>: <pointer>: <what>"
  std::vector<std::string> warnings;  // full lines; the style is still loaded
  bool ok() const { return style.has_value() && errors.empty(); }
};

// Reads a style from text. sourceName prefixes every message (a file name, "<clipboard>").
StyleLoadResult parseStyle(std::string_view text, const std::string& sourceName);

// Reads a style file; messages are prefixed with path exactly as given.
StyleLoadResult loadStyleFile(const std::string& path);

// The canonical JSON form: every key in the documented order (hence ordered_json; it converts
// implicitly to nlohmann::json, which sorts keys), unknown keys put back where they were read.
// Shapes write only the keys of their kind. The reference tier is a verification tool of this
// build, not a style property: a style holding it is written as "integrated".
nlohmann::ordered_json styleToJson(const Style& style);

// The canonical text of styleToJson: 2-space indentation, colours and points on one line each,
// numbers in the shortest form that reads back to the same double, UTF-8 without a byte order
// mark, '\n' line ends and a final '\n'. Equal styles give byte-identical text.
std::string serializeStyle(const Style& style);
// The same text from a document styleToJson made (for a caller that needs both, once each).
std::string serializeStyleJson(const nlohmann::ordered_json& styleJson);

// Writes serializeStyle(style) to path atomically (a temporary file in the same folder,
// fsync, rename; a symbolic link is written through to its target). Returns "" on success,
// else a message naming the path and the system's reason; the old file is then untouched and
// no temporary file remains. A style that would not load back (a NaN or an out-of-range
// value set in memory) is refused before anything is written.
std::string saveStyleFile(const Style& style, const std::string& path);

// The same staged replacement for any text file (sky_core/staged_write.h): "" on success,
// else "cannot save PATH: REASON" (the system's reason, e.g. "No space left on device").
std::string writeFileAtomically(const std::string& path, const std::string& text);

// The reference tokens of a JSON pointer (RFC 6901), escapes decoded ("~1" is "/", "~0" is "~",
// left to right, so "~01" is "~1"); nullopt when it is not one ("~" not followed by 0 or 1, no
// leading "/") or names the whole document ("").
std::optional<std::vector<std::string>> splitJsonPointer(const std::string& pointer);

// A reference token as an array index: decimal digits without a leading zero ("0", "12"), at
// most 9 of them; nullopt for anything else ("-", "01", "1e1", "+1", "").
std::optional<std::size_t> jsonPointerIndex(const std::string& token);

// The built-in default: Style{} named and described as styles/default.json.
const Style& defaultStyle();

}  // namespace sky
