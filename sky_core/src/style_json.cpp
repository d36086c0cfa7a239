#include "sky_core/style_json.h"

#include "sky_core/lut.h"
#include "sky_core/staged_write.h"
#include "sky_core/style_fields.h"

#include <array>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <algorithm>
#include <set>
#include <span>
#include <system_error>
#include <tuple>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace sky {
namespace {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// Text helpers for messages.

std::string errnoText(int err) { return std::generic_category().message(err); }

// Shortest text that reads back as v; integral values without exponent ("1000000", not "1e+06").
std::string formatNumber(double v) {
  if (std::trunc(v) == v && std::fabs(v) < 1e15) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.0f", v);
    return buffer;
  }
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

// At most maxBytes bytes of s, cut at a UTF-8 character boundary, "..." marking a cut.
std::string truncateUtf8(const std::string& s, std::size_t maxBytes) {
  if (s.size() <= maxBytes) return s;
  std::size_t cut = maxBytes - 3;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  return s.substr(0, cut) + "...";
}

// A JSON value as a message shows it: short values verbatim, long containers by their size.
std::string describe(const json& value) {
  constexpr std::size_t kMaxShown = 60;
  if (value.is_string()) {
    const std::string& s = value.get_ref<const std::string&>();
    return json(truncateUtf8(s, kMaxShown)).dump(-1, ' ', false, json::error_handler_t::replace);
  }
  const std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() <= kMaxShown || value.is_primitive()) return text;
  if (value.is_array()) return "an array of " + std::to_string(value.size()) + " elements";
  return "an object with " + std::to_string(value.size()) + " keys";
}

// One reference token of a JSON pointer (RFC 6901): '~' -> "~0", '/' -> "~1".
std::string escapePointerToken(std::string_view token) {
  std::string out;
  out.reserve(token.size());
  for (char c : token) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string childPointer(const std::string& parent, std::string_view key) {
  return parent + "/" + escapePointerToken(key);
}

std::string childPointer(const std::string& parent, std::size_t index) {
  return parent + "/" + std::to_string(index);
}

// 1-based line and column (in characters) of a byte offset.
struct TextPosition {
  std::size_t line = 1;
  std::size_t column = 1;
};

TextPosition positionOf(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  TextPosition p;
  for (std::size_t i = 0; i < offset; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++p.line;
      p.column = 1;
    } else if ((c & 0xC0) != 0x80) {  // the first byte of a UTF-8 character
      ++p.column;
    }
  }
  return p;
}

std::string positionText(std::string_view text, std::size_t offset) {
  const TextPosition p = positionOf(text, offset);
  return "line " + std::to_string(p.line) + ", column " + std::to_string(p.column);
}

// ---------------------------------------------------------------------------------------------
// Choices, as messages list them (the names and every range are in style_fields.h).

template <typename E>
std::string enumChoices(std::span<const EnumName<E>> names) {
  std::string out = "one of ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += ", ";
    out += '"';
    out += names[i].name;
    out += '"';
  }
  return out;
}

template <typename E>
const char* enumName(std::span<const EnumName<E>> names, E value) {
  for (const auto& n : names)
    if (n.value == value) return n.name;
  return names.front().name;
}

// ---------------------------------------------------------------------------------------------
// Parsing: nlohmann's SAX parser (iterative, so deep input cannot overflow the stack) feeding a
// DOM builder that refuses nesting deeper than kMaxStyleNestingDepth and records duplicate keys,
// which nlohmann's own DOM parser would silently collapse.

class GuardedDomBuilder {
 public:
  explicit GuardedDomBuilder(json& root) : root_(root) {}

  bool null() { return addScalar(json(nullptr)); }
  bool boolean(bool v) { return addScalar(json(v)); }
  bool number_integer(json::number_integer_t v) { return addScalar(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return addScalar(json(v)); }
  bool number_float(json::number_float_t v, const std::string&) { return addScalar(json(v)); }
  bool string(std::string& v) { return addScalar(json(std::move(v))); }
  bool binary(json::binary_t& v) { return addScalar(json::binary(std::move(v))); }
  bool start_object(std::size_t) { return openContainer(json::object()); }
  bool start_array(std::size_t) { return openContainer(json::array()); }
  bool end_object() { return closeContainer(); }
  bool end_array() { return closeContainer(); }

  bool key(std::string& k) {
    if (stack_.back()->contains(k)) duplicateKeys_.push_back(childPointer(currentPointer(), k));
    pendingKey_ = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& lastToken,
                   const json::exception& e) {
    error_ = ParseError{position, lastToken, e.id, e.what(), nextValuePointer()};
    return false;
  }

  struct ParseError {
    std::size_t position;
    std::string lastToken;
    int id;
    std::string what;
    std::string pointer;  // where the value being read would have gone
  };
  const std::optional<ParseError>& error() const { return error_; }
  bool depthExceeded() const { return depthExceeded_; }
  const std::vector<std::string>& duplicateKeys() const { return duplicateKeys_; }

 private:
  // The pointer of the container on top of the stack.
  std::string currentPointer() const {
    std::string p;
    for (std::size_t i = 1; i < tokens_.size(); ++i) p += "/" + tokens_[i];
    return p;
  }
  std::string nextValuePointer() const {
    if (stack_.empty()) return "";
    const json& parent = *stack_.back();
    if (parent.is_array()) return childPointer(currentPointer(), parent.size());
    return childPointer(currentPointer(), pendingKey_);
  }

  json* place(json&& value, std::string& token) {
    if (stack_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    json& parent = *stack_.back();
    if (parent.is_array()) {
      token = std::to_string(parent.size());
      parent.push_back(std::move(value));
      return &parent.back();
    }
    token = escapePointerToken(pendingKey_);
    json& slot = parent[pendingKey_];
    slot = std::move(value);
    return &slot;
  }
  bool addScalar(json&& value) {
    std::string token;
    place(std::move(value), token);
    return true;
  }
  bool openContainer(json&& container) {
    if (stack_.size() >= static_cast<std::size_t>(kMaxStyleNestingDepth)) {
      depthExceeded_ = true;
      return false;
    }
    std::string token;
    json* slot = place(std::move(container), token);
    stack_.push_back(slot);
    tokens_.push_back(std::move(token));
    return true;
  }
  bool closeContainer() {
    stack_.pop_back();
    tokens_.pop_back();
    return true;
  }

  json& root_;
  std::vector<json*> stack_;         // open containers; pointers stay valid while they are open
  std::vector<std::string> tokens_;  // the pointer token of each open container
  std::string pendingKey_;
  std::vector<std::string> duplicateKeys_;
  std::optional<ParseError> error_;
  bool depthExceeded_ = false;
};

// The byte offset of the first bracket nested deeper than the limit (valid JSON up to there).
std::size_t offsetOfExcessNesting(std::string_view text) {
  int depth = 0;
  bool inString = false;
  bool escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxStyleNestingDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return text.size();
}

// s with every byte that is not part of a well-formed UTF-8 character written as "\xHH", so that
// messages quoting broken input stay valid UTF-8.
std::string sanitizeUtf8(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t length = c < 0x80 ? 1 : (c >= 0xC2 && c <= 0xDF) ? 2 : (c >= 0xE0 && c <= 0xEF) ? 3
                                : (c >= 0xF0 && c <= 0xF4) ? 4 : 0;
    bool wellFormed = length > 0 && i + length <= s.size();
    for (std::size_t k = 1; wellFormed && k < length; ++k)
      wellFormed = (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80;
    if (wellFormed) {
      out.append(s, i, length);
      i += length;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
      ++i;
    }
  }
  return out;
}

// nlohmann's message without its "[json.exception...] parse error at line L, column C: "
// prefix (this loader computes the position itself).
std::string parseErrorDetail(const std::string& what) {
  std::string detail = what;
  if (detail.rfind("[json.exception.", 0) == 0) {
    const auto close = detail.find("] ");
    if (close != std::string::npos) detail.erase(0, close + 2);
  }
  if (detail.rfind("parse error", 0) == 0) {
    const auto colon = detail.find(": ");
    if (colon != std::string::npos) detail.erase(0, colon + 2);
  }
  return truncateUtf8(sanitizeUtf8(detail), 200);
}

// ---------------------------------------------------------------------------------------------
// Reading the document into a Style.

class Diagnostics {
 public:
  Diagnostics(const std::string& source, StyleLoadResult& result)
      : source_(source), result_(result) {}

  void error(const std::string& pointer, const std::string& what) {
    ++errorCount_;
    if (result_.errors.size() < kMaxReportedStyleErrors) result_.errors.push_back(line(pointer, what));
  }
  void warning(const std::string& pointer, const std::string& what) {
    result_.warnings.push_back(line(pointer, what));
  }
  bool hasErrors() const { return errorCount_ > 0; }
  // Adds the "N more errors" line when some were left out.
  void finish() {
    if (errorCount_ > result_.errors.size()) {
      result_.errors.push_back(source_ + ": " + std::to_string(errorCount_ - result_.errors.size()) +
                               " more errors not shown");
    }
  }

 private:
  std::string line(const std::string& pointer, const std::string& what) const {
    return pointer.empty() ? source_ + ": " + what : source_ + ": " + pointer + ": " + what;
  }
  const std::string& source_;
  StyleLoadResult& result_;
  std::size_t errorCount_ = 0;
};

bool readNumber(Diagnostics& d, const json& v, const std::string& pointer, const FieldRange& range,
                double& out) {
  if (v.is_number()) {
    const double x = v.get<double>();
    if (std::isfinite(x) && range.contains(x)) {
      out = x;
      return true;
    }
  }
  d.error(pointer, "expected a number in " + range.text() + ", got " + describe(v));
  return false;
}

std::optional<long long> integralValue(const json& v) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<json::number_unsigned_t>();
    if (u <= static_cast<json::number_unsigned_t>(LLONG_MAX)) return static_cast<long long>(u);
    return std::nullopt;
  }
  if (v.is_number_integer()) return v.get<json::number_integer_t>();
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isfinite(x) && std::trunc(x) == x && std::fabs(x) < 9.0e18) return static_cast<long long>(x);
  }
  return std::nullopt;
}

bool readInteger(Diagnostics& d, const json& v, const std::string& pointer, long long lo,
                 long long hi, long long& out) {
  const auto value = integralValue(v);
  if (value && *value >= lo && *value <= hi) {
    out = *value;
    return true;
  }
  d.error(pointer, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "], got " + describe(v));
  return false;
}

bool readRgb(Diagnostics& d, const json& v, const std::string& pointer, const FieldRange& range,
             Rgb& out) {
  if (!v.is_array() || v.size() != 3) {
    d.error(pointer, "expected an array of 3 numbers in " + range.text() + ", got " + describe(v));
    return false;
  }
  Rgb c{};
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) ok = readNumber(d, v[i], childPointer(pointer, i), range, c[i]) && ok;
  if (ok) out = c;
  return ok;
}

// One JSON object being read: hands out its keys and reports the ones nobody asked for. The
// value readers return false when they reported an error (an absent key is not one).
class ObjectReader {
 public:
  ObjectReader(Diagnostics& d, json& unknown, const json& object, std::string pointer)
      : d_(d), unknown_(unknown), object_(object), pointer_(std::move(pointer)) {}

  std::string at(std::string_view key) const { return childPointer(pointer_, key); }

  // The value of key (marking the key known), or nullptr when absent.
  const json* take(const std::string& key) {
    known_.insert(key);
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }

  bool number(const std::string& key, double& out, const FieldRange& range) {
    const json* v = take(key);
    return !v || readNumber(d_, *v, at(key), range, out);
  }
  template <typename Int>
  bool integer(const std::string& key, Int& out, long long lo, long long hi) {
    const json* v = take(key);
    if (!v) return true;
    long long value = 0;
    if (!readInteger(d_, *v, at(key), lo, hi, value)) return false;
    out = static_cast<Int>(value);
    return true;
  }
  bool boolean(const std::string& key, bool& out) {
    const json* v = take(key);
    if (!v) return true;
    if (v->is_boolean()) {
      out = v->get<bool>();
      return true;
    }
    d_.error(at(key), "expected true or false, got " + describe(*v));
    return false;
  }
  bool text(const std::string& key, std::string& out) {
    const json* v = take(key);
    if (!v) return true;
    if (v->is_string()) {
      out = v->get<std::string>();
      return true;
    }
    d_.error(at(key), "expected a string, got " + describe(*v));
    return false;
  }
  bool rgb(const std::string& key, Rgb& out, const FieldRange& range) {
    const json* v = take(key);
    return !v || readRgb(d_, *v, at(key), range, out);
  }
  template <typename E>
  bool choice(const std::string& key, E& out, std::span<const EnumName<E>> names) {
    const json* v = take(key);
    if (!v) return true;
    if (v->is_string()) {
      for (const auto& n : names) {
        if (*v == n.name) {
          out = n.value;
          return true;
        }
      }
    }
    d_.error(at(key), "expected " + enumChoices(names) + ", got " + describe(*v));
    return false;
  }
  // The sub-object under key, or nullptr when absent or (reported) not an object.
  const json* object(const std::string& key) {
    const json* v = take(key);
    if (!v) return nullptr;
    if (v->is_object()) return v;
    d_.error(at(key), "expected an object, got " + describe(*v));
    return nullptr;
  }

  // Warns about every key not taken and keeps it in Style::unknown under its pointer.
  // noteFor may give a more specific note for a key; it returns "" for the generic one.
  void keepUnknownKeys(const std::function<std::string(const std::string&)>& noteFor = {}) {
    for (const auto& [key, value] : object_.items()) {
      if (known_.count(key)) continue;
      const std::string pointer = at(key);
      const std::string note = noteFor ? noteFor(key) : std::string();
      d_.warning(pointer, note.empty() ? "unknown key, kept" : note);
      unknown_[pointer] = value;
    }
  }

 private:
  Diagnostics& d_;
  json& unknown_;
  const json& object_;
  std::string pointer_;
  std::set<std::string, std::less<>> known_;
};

class StyleReader {
 public:
  StyleReader(Diagnostics& d, Style& style) : d_(d), style_(style) {}

  void readDocument(const json& doc) {
    ObjectReader root = section(doc, "");
    root.take("format");  // both checked by readHeader
    root.take("version");
    std::size_t next = 0;
    readSection(root, "", next);
    root.keepUnknownKeys();
  }

 private:
  ObjectReader section(const json& object, const std::string& pointer) {
    return ObjectReader(d_, style_.unknown, object, pointer);
  }

  // Reads the fields of kStyleFields under prefix, from index next on, into the object o: its
  // own keys, and its sub-objects each as they come (a section's fields are contiguous in the
  // table). Leaves next at the first field outside prefix.
  void readSection(ObjectReader& o, const std::string& prefix, std::size_t& next) {
    const std::span<const StyleField> fields = kStyleFields;
    const auto inside = [&](std::string_view pointer, const std::string& p) {
      return pointer.size() > p.size() && pointer.substr(0, p.size()) == p && pointer[p.size()] == '/';
    };
    while (next < fields.size() && inside(fields[next].pointer, prefix)) {
      const StyleField& field = fields[next];
      const std::string_view rest = field.pointer.substr(prefix.size() + 1);
      const std::size_t slash = rest.find('/');
      if (slash == std::string_view::npos) {
        readField(o, field);
        ++next;
        continue;
      }
      const std::string sub(rest.substr(0, slash));
      const std::string subPrefix = prefix + "/" + sub;
      if (const json* v = o.object(sub)) {
        ObjectReader subReader = section(*v, o.at(sub));
        readSection(subReader, subPrefix, next);
        subReader.keepUnknownKeys();
      } else {
        while (next < fields.size() && inside(fields[next].pointer, subPrefix)) ++next;
      }
    }
  }

  void readField(ObjectReader& o, const StyleField& field) {
    const std::string key(field.key());
    const FieldRange& range = field.range;
    std::visit(
        [&](auto accessor) {
          auto& member = accessor(style_);
          using T = std::remove_reference_t<decltype(member)>;
          if constexpr (std::is_same_v<T, std::string>) {
            o.text(key, member);
          } else if constexpr (std::is_same_v<T, double>) {
            o.number(key, member, range);
          } else if constexpr (std::is_same_v<T, Rgb>) {
            o.rgb(key, member, range);
          } else if constexpr (std::is_same_v<T, bool>) {
            o.boolean(key, member);
          } else if constexpr (std::is_integral_v<T>) {
            o.integer(key, member, static_cast<long long>(range.lo), static_cast<long long>(range.hi));
          } else if constexpr (std::is_same_v<T, std::optional<int>>) {  // absent: the tier's default
            int value = 0;
            if (o.take(key) && o.integer(key, value, static_cast<long long>(range.lo), static_cast<long long>(range.hi)))
              member = value;
          } else if constexpr (std::is_same_v<T, std::optional<Rgb>>) {  // absent: another field's value
            Rgb value{};
            if (const json* v = o.take(key); v && readRgb(d_, *v, o.at(key), range, value)) member = value;
          } else if constexpr (std::is_enum_v<T>) {
            o.choice<T>(key, member, enumNames(T{}));
          } else if constexpr (std::is_same_v<T, std::vector<CloudShape>>) {
            if (const json* shapes = o.take(key)) readShapes(*shapes, o.at(key));
          } else if constexpr (std::is_same_v<T, json>) {
            if (const json* v = o.object(key)) member = *v;
          } else {
            static_assert(std::is_same_v<T, std::vector<SkyPoint>>, "a style field of a type the loader cannot read");
            throw std::logic_error("a shape's points are read with their shape");
          }
        },
        field.access);
  }

  void readShapes(const json& shapes, const std::string& pointer) {
    if (!shapes.is_array() || shapes.size() > kMaxCloudShapes) {
      d_.error(pointer, "expected an array of at most " + std::to_string(kMaxCloudShapes) +
                            " shapes, got " + describe(shapes));
      return;
    }
    std::vector<CloudShape> out(shapes.size());
    for (std::size_t i = 0; i < shapes.size(); ++i) readShape(shapes[i], childPointer(pointer, i), out[i]);
    style_.clouds.shapes = std::move(out);
  }

  void readShape(const json& v, const std::string& pointer, CloudShape& shape) {
    if (!v.is_object()) {
      d_.error(pointer, "expected an object (a cloud shape), got " + describe(v));
      return;
    }
    ObjectReader o = section(v, pointer);
    // Without a valid kind the other keys cannot be judged: report only the kind.
    if (!o.take("kind")) {
      d_.error(o.at("kind"), "missing required key (expected " + enumChoices(enumNames(CloudShapeKind{})) + ")");
      return;
    }
    if (!o.choice<CloudShapeKind>("kind", shape.kind, enumNames(CloudShapeKind{}))) return;

    const bool spline = shape.kind == CloudShapeKind::Spline;
    const auto number = [&](const ShapeField& f) { o.number(std::string(f.key()), f.in<double>(shape), f.range); };
    if (spline) o.boolean("closed", shape.closed);
    const std::size_t minPoints = !spline ? 1 : shape.closed ? 3 : 2;
    const std::string pointsWanted = "an array of " + std::to_string(minPoints) + " to " +
                                     std::to_string(kMaxShapePoints) + " points";
    if (const json* points = o.take("points")) readPoints(*points, o.at("points"), minPoints, pointsWanted, shape.points);
    else d_.error(o.at("points"), "missing required key (expected " + pointsWanted + ")");
    if (spline) {
      number(shapeField("/widthDeg"));
      o.boolean("fill", shape.fill);
    } else {
      number(shapeField("/radiusDeg"));
    }
    number(shapeField("/strength"));

    const std::string otherKindNote =
        std::string("not used by \"") + enumName(enumNames(CloudShapeKind{}), shape.kind) + "\" shapes, kept";
    o.keepUnknownKeys([&](const std::string& key) {
      const bool otherKindKey = spline ? key == "radiusDeg" : (key == "closed" || key == "widthDeg" || key == "fill");
      return otherKindKey ? otherKindNote : std::string();
    });
  }

  void readPoints(const json& v, const std::string& pointer, std::size_t minPoints,
                  const std::string& wanted, std::vector<SkyPoint>& out) {
    if (!v.is_array() || v.size() < minPoints || v.size() > kMaxShapePoints) {
      d_.error(pointer, "expected " + wanted + ", got " + describe(v));
      return;
    }
    std::vector<SkyPoint> points(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string at = childPointer(pointer, i);
      if (!v[i].is_object()) {
        d_.error(at, "expected an object {\"azimuthDeg\", \"elevationDeg\"}, got " + describe(v[i]));
        continue;
      }
      ObjectReader p = section(v[i], at);
      for (const PointField& coordinate : kPointFields) {
        const std::string key(coordinate.key());
        if (p.take(key)) p.number(key, coordinate.in<double>(points[i]), coordinate.range);
        else d_.error(p.at(key), "missing required key (expected a number in " + coordinate.range.text() + ")");
      }
      p.keepUnknownKeys();
    }
    out = std::move(points);
  }

  Diagnostics& d_;
  Style& style_;
};

// ---------------------------------------------------------------------------------------------
// From text to a Style.

const std::string kTooLarge = "is larger than 16 MiB (" + std::to_string(kMaxStyleFileBytes) +
                              " bytes), the limit for style files";

bool parseJson(std::string_view text, Diagnostics& d, json& doc) {
  GuardedDomBuilder builder(doc);
  const bool parsed = json::sax_parse(text.begin(), text.end(), &builder);
  if (builder.depthExceeded()) {
    d.error("", positionText(text, offsetOfExcessNesting(text)) + ": nested deeper than " +
                    std::to_string(kMaxStyleNestingDepth) + " levels, the limit for style files");
    return false;
  }
  if (const auto& e = builder.error()) {
    constexpr int kNumberOverflow = 406;  // nlohmann: a number beyond the range of a double
    if (e->id == kNumberOverflow) {
      const std::size_t start = e->position - std::min(e->position, e->lastToken.size());
      d.error(e->pointer, "expected a finite number, got " + truncateUtf8(sanitizeUtf8(e->lastToken), 60) + " (" +
                              positionText(text, start) + ")");
    } else {
      // nlohmann counts the offending character as read: it sits one before the position.
      d.error("", positionText(text, e->position == 0 ? 0 : e->position - 1) +
                      ": invalid JSON: " + parseErrorDetail(e->what));
    }
    return false;
  }
  if (!parsed) {
    d.error("", "invalid JSON");
    return false;
  }
  for (const std::string& pointer : builder.duplicateKeys())
    d.error(pointer, "duplicate key (a key may appear only once in an object)");
  return builder.duplicateKeys().empty();
}

// Checks "format" and "version"; returns the file's version when this build can read it.
std::optional<int> readHeader(const json& doc, Diagnostics& d) {
  const std::string expectedFormat = json(kStyleFormatName).dump();
  const auto format = doc.find("format");
  if (format == doc.end()) {
    d.error("/format", "missing required key (expected " + expectedFormat + ")");
    return std::nullopt;
  }
  if (*format != kStyleFormatName) {
    d.error("/format", "expected " + expectedFormat + ", got " + describe(*format));
    return std::nullopt;
  }
  const auto version = doc.find("version");
  if (version == doc.end()) {
    d.error("/version", "missing required key (expected the integer " + std::to_string(kStyleFormatVersion) + ")");
    return std::nullopt;
  }
  const auto v = integralValue(*version);
  if (!v || *v < 1) {
    d.error("/version", "expected a positive integer (the format's major version), got " + describe(*version));
    return std::nullopt;
  }
  if (*v > kStyleFormatVersion) {
    d.error("/version", "this build reads style format version " + std::to_string(kStyleFormatVersion) +
                            ", the file is version " + std::to_string(*v));
    return std::nullopt;
  }
  return static_cast<int>(*v);
}

// Migration: a document of an older format version is rewritten into the current one, in
// place, before it is read. kMigrationSteps[v - 1] turns a version-v document into version
// v + 1 (renaming or converting the keys that version changed); steps chain, so any older file
// walks up to kStyleFormatVersion. Version 1 is the first format: there is no step yet, and a
// new version adds its step here (the array's size follows kStyleFormatVersion).
using MigrationStep = void (*)(json& doc);
constexpr std::array<MigrationStep, kStyleFormatVersion - 1> kMigrationSteps{};

void migrate(json& doc, int fromVersion) {
  for (int v = fromVersion; v < kStyleFormatVersion; ++v) kMigrationSteps[static_cast<std::size_t>(v - 1)](doc);
  doc["version"] = kStyleFormatVersion;
}

bool startsWith(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}

std::optional<Style> readStyleText(std::string_view text, Diagnostics& d) {
  if (text.size() > kMaxStyleFileBytes) {
    d.error("", kTooLarge);
    return std::nullopt;
  }
  if (startsWith(text, "\xFE\xFF") || startsWith(text, "\xFF\xFE")) {
    d.error("", "is UTF-16 (it starts with a UTF-16 byte order mark); style files are UTF-8");
    return std::nullopt;
  }
  if (startsWith(text, "\xEF\xBB\xBF")) {
    d.warning("", "starts with a UTF-8 byte order mark, ignored (saving writes none)");
    text.remove_prefix(3);
  }
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    d.error("", "is empty (expected a JSON object with \"format\": " + json(kStyleFormatName).dump() + ")");
    return std::nullopt;
  }
  json doc;
  if (!parseJson(text, d, doc)) return std::nullopt;
  if (!doc.is_object()) {
    d.error("", "expected a JSON object (a style), got " + describe(doc));
    return std::nullopt;
  }
  const std::optional<int> version = readHeader(doc, d);
  if (!version) return std::nullopt;
  migrate(doc, *version);

  Style style;
  StyleReader(d, style).readDocument(doc);
  if (d.hasErrors()) return std::nullopt;
  return style;
}

// ---------------------------------------------------------------------------------------------
// From a Style to JSON.

ordered_json rgbJson(const Rgb& c) { return ordered_json::array({c[0], c[1], c[2]}); }

ordered_json shapeJson(const CloudShape& shape) {
  ordered_json j = ordered_json::object();
  j["kind"] = enumName(enumNames(CloudShapeKind{}), shape.kind);
  ordered_json points = ordered_json::array();
  for (const SkyPoint& p : shape.points) {
    ordered_json point = ordered_json::object();
    point["azimuthDeg"] = p.azimuthDeg;
    point["elevationDeg"] = p.elevationDeg;
    points.push_back(std::move(point));
  }
  j["points"] = std::move(points);
  if (shape.kind == CloudShapeKind::Spline) {
    j["closed"] = shape.closed;
    j["widthDeg"] = shape.widthDeg;
    j["fill"] = shape.fill;
  } else {
    j["radiusDeg"] = shape.radiusDeg;
  }
  j["strength"] = shape.strength;
  return j;
}

}  // namespace

std::string FieldRange::text() const {
  return std::string(loOpen ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) + (hiOpen ? ")" : "]");
}

std::optional<std::vector<std::string>> splitJsonPointer(const std::string& pointer) {
  if (pointer.empty() || pointer[0] != '/') return std::nullopt;
  std::vector<std::string> tokens;
  std::string token;
  for (std::size_t i = 1; i <= pointer.size(); ++i) {
    if (i == pointer.size() || pointer[i] == '/') {
      tokens.push_back(std::move(token));
      token.clear();
    } else if (pointer[i] == '~') {
      if (i + 1 >= pointer.size() || (pointer[i + 1] != '0' && pointer[i + 1] != '1')) return std::nullopt;
      token += pointer[i + 1] == '0' ? '~' : '/';
      ++i;
    } else {
      token += pointer[i];
    }
  }
  return tokens;
}

std::optional<std::size_t> jsonPointerIndex(const std::string& token) {
  if (token.empty() || token.size() > 9 || token.find_first_not_of("0123456789") != std::string::npos ||
      (token.size() > 1 && token[0] == '0'))
    return std::nullopt;
  return static_cast<std::size_t>(std::stoul(token));
}

namespace {

// Puts a kept unknown key back where it was read. Skipped when its parent is no longer there
// (a shape the editor removed) or when the key is now a known one.
void restoreUnknownKey(ordered_json& doc, const std::string& pointer, const json& value) {
  const auto tokens = splitJsonPointer(pointer);
  if (!tokens) return;
  ordered_json* node = &doc;
  for (std::size_t i = 0; i + 1 < tokens->size(); ++i) {
    const std::string& t = (*tokens)[i];
    if (node->is_object()) {
      const auto it = node->find(t);
      if (it == node->end()) return;
      node = &*it;
    } else if (node->is_array()) {
      const auto index = jsonPointerIndex(t);
      if (!index || *index >= node->size()) return;
      node = &(*node)[*index];
    } else {
      return;
    }
  }
  const std::string& key = tokens->back();
  if (node->is_object() && !node->contains(key)) (*node)[key] = ordered_json(value);
}

bool hasOnlyScalars(const ordered_json& container) {
  for (const auto& element : container)
    if (element.is_structured()) return false;
  return true;
}

// The canonical layout: 2-space indentation; arrays of scalars (colours) and objects of scalars
// inside arrays (points) on one line; numbers in nlohmann's shortest form that reads back
// exactly; strings as UTF-8 (an invalid byte, possible only in memory, becomes U+FFFD).
void writeJson(std::string& out, const ordered_json& value, int indent, bool inArray) {
  const auto scalar = [](const ordered_json& v) {
    return v.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
  };
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
  if (value.is_object()) {
    if (value.empty()) {
      out += "{}";
    } else if (inArray && hasOnlyScalars(value)) {
      out += '{';
      const char* separator = "";
      for (const auto& [key, element] : value.items()) {
        out += separator + scalar(key) + ": " + scalar(element);
        separator = ", ";
      }
      out += '}';
    } else {
      out += "{\n";
      const char* separator = "";
      for (const auto& [key, element] : value.items()) {
        out += separator + pad + scalar(key) + ": ";
        writeJson(out, element, indent + 2, false);
        separator = ",\n";
      }
      out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "}";
    }
  } else if (value.is_array()) {
    if (value.empty()) {
      out += "[]";
    } else if (hasOnlyScalars(value)) {
      out += '[';
      const char* separator = "";
      for (const auto& element : value) {
        out += separator + scalar(element);
        separator = ", ";
      }
      out += ']';
    } else {
      out += "[\n";
      const char* separator = "";
      for (const auto& element : value) {
        out += separator + pad;
        writeJson(out, element, indent + 2, true);
        separator = ",\n";
      }
      out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "]";
    }
  } else {
    out += scalar(value);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API.

StyleLoadResult parseStyle(std::string_view text, const std::string& sourceName) {
  StyleLoadResult result;
  Diagnostics d(sourceName, result);
  std::optional<Style> style = readStyleText(text, d);
  d.finish();
  if (result.errors.empty()) result.style = std::move(style);
  return result;
}

StyleLoadResult loadStyleFile(const std::string& path) {
  StyleLoadResult result;
  const auto fail = [&](const std::string& what) {
    result.errors.push_back(path + ": " + what);
    return result;
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return fail("cannot open: " + errnoText(errno));
  if (S_ISDIR(st.st_mode)) return fail("is a directory, not a style file");
  if (S_ISREG(st.st_mode) && static_cast<std::uintmax_t>(st.st_size) > kMaxStyleFileBytes) return fail(kTooLarge);

  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail("cannot open: " + errnoText(errno));
  std::string text;
  char buffer[1 << 16];
  // Reads at most one byte past the limit, so that a device or pipe cannot exhaust memory.
  while (text.size() <= kMaxStyleFileBytes) {
    const std::size_t want = std::min(sizeof buffer, kMaxStyleFileBytes + 1 - text.size());
    const ssize_t got = ::read(fd, buffer, want);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      const int err = errno;
      ::close(fd);
      return fail("cannot read: " + errnoText(err));
    }
    if (got == 0) break;
    text.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fd);
  if (text.size() > kMaxStyleFileBytes) return fail(kTooLarge);
  return parseStyle(text, path);
}

nlohmann::ordered_json styleToJson(const Style& style) {
  ordered_json j = ordered_json::object();
  j["format"] = kStyleFormatName;
  j["version"] = kStyleFormatVersion;

  for (const StyleField& field : kStyleFields) {
    std::optional<ordered_json> value = std::visit(
        [&](auto accessor) -> std::optional<ordered_json> {
          const auto& member = accessor(const_cast<Style&>(style));
          using T = std::remove_cvref_t<decltype(member)>;
          if constexpr (std::is_same_v<T, Rgb>) {
            return rgbJson(member);
          } else if constexpr (std::is_same_v<T, std::optional<int>>) {
            return member ? std::optional<ordered_json>(*member) : std::nullopt;
          } else if constexpr (std::is_same_v<T, std::optional<Rgb>>) {
            return member ? std::optional<ordered_json>(rgbJson(*member)) : std::nullopt;
          } else if constexpr (std::is_same_v<T, ModelTier>) {
            return enumName(enumNames(T{}), member == ModelTier::Reference ? ModelTier::Integrated : member);
          } else if constexpr (std::is_enum_v<T>) {
            return enumName(enumNames(T{}), member);
          } else if constexpr (std::is_same_v<T, std::vector<CloudShape>>) {
            ordered_json shapes = ordered_json::array();
            for (const CloudShape& shape : member) shapes.push_back(shapeJson(shape));
            return shapes;
          } else if constexpr (std::is_same_v<T, json>) {
            return member.is_object() ? ordered_json(member) : ordered_json::object();
          } else if constexpr (std::is_same_v<T, std::vector<SkyPoint>>) {
            throw std::logic_error("a shape's points are written with their shape");
          } else {
            return ordered_json(member);
          }
        },
        field.access);
    if (value) j[ordered_json::json_pointer(std::string(field.pointer))] = std::move(*value);
  }

  if (style.unknown.is_object())
    for (const auto& [pointer, value] : style.unknown.items()) restoreUnknownKey(j, pointer, value);
  return j;
}

std::string serializeStyleJson(const nlohmann::ordered_json& styleJson) {
  std::string text;
  writeJson(text, styleJson, 0, false);
  text += '\n';
  return text;
}

std::string serializeStyle(const Style& style) { return serializeStyleJson(styleToJson(style)); }

std::string saveStyleFile(const Style& style, const std::string& path) {
  const std::string text = serializeStyle(style);
  const StyleLoadResult check = parseStyle(text, path);
  if (!check.ok()) return "refusing to save an invalid style: " + check.errors.front();
  return writeFileAtomically(path, text);
}

std::string writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string reason = writeFileStaged(path, text);
  return reason.empty() ? "" : "cannot save " + path + ": " + reason;
}

const Style& defaultStyle() {
  static const Style style = [] {
    Style s;
    s.name = "AOAS default";
    s.render.model = ModelTier::Auto;  // new styles: the cheapest tier within the error budget
    s.clouds.projection = CloudProjection::Layer;  // new styles: clouds with perspective
    s.render.cloudTier = CloudTier::Auto;          // and their cheapest tier within the budget
    s.clouds.noise = CloudNoise::Baked;            // and the baked noise
    s.atmosphere.cloudShadows.enabled = true;      // and the layer's shadow in the air
    s.description =
        "The built-in default: an Earth-like atmosphere (Bruneton's constants), the sun 30 degrees "
        "high straight ahead. Start here.";
    return s;
  }();
  return style;
}

}  // namespace sky
