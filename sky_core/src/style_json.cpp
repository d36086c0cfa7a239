#include "sky_core/style_json.h"

#include "sky_core/lut.h"
#include "sky_core/staged_write.h"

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
// Ranges: the one place this build's limits live (the schema repeats them; a test checks both
// agree).

struct Range {
  double lo;
  double hi;
  bool loOpen = false;  // lo itself is excluded
  bool hiOpen = false;

  bool contains(double v) const {
    return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
  }
  std::string text() const {
    return std::string(loOpen ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) +
           (hiOpen ? ")" : "]");
  }
};

constexpr Range closedRange(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Range aboveZeroTo(double hi) { return {0.0, hi, true, false}; }

constexpr Range kPlanetRadiusKm = closedRange(1e-3, 1e6);
constexpr Range kAtmosphereHeightKm = closedRange(1e-3, 1e5);
constexpr Range kScaleHeightKm = closedRange(1e-3, 1e4);
constexpr Range kCoefficientPerKm = closedRange(0.0, 10.0);
constexpr Range kOzonePeakAltitudeKm = closedRange(0.0, 1e5);
constexpr Range kOzoneWidthKm = closedRange(1e-3, 1e5);
constexpr Range kAnisotropy = closedRange(-1.0, 1.0);
constexpr Range kMultipleScattering = closedRange(0.0, 2.0);
constexpr Range kAzimuthDeg = closedRange(-360.0, 360.0);
constexpr Range kElevationDeg = closedRange(-90.0, 90.0);
constexpr Range kLightColor = closedRange(0.0, 1e4);   // sun colour: a tint, may exceed 1
constexpr Range kIntensity = closedRange(0.0, 1e6);
constexpr Range kDiskAngularRadiusDeg = closedRange(0.0, 45.0);
constexpr Range kUnit = closedRange(0.0, 1.0);         // fractions and albedos
constexpr Range kViewerAltitudeKm = closedRange(0.0, 1e5);
constexpr Range kAmbiguityRadiusDeg = closedRange(0.0, 90.0);
constexpr Range kSmallAngleDeg = aboveZeroTo(90.0);     // grain, shape radius, stroke width
constexpr Range kCloudDensity = closedRange(0.0, 100.0);
constexpr Range kCloudScaleDeg = aboveZeroTo(180.0);
constexpr Range kCloudBaseKm = closedRange(0.0, 1e3);
constexpr Range kCloudThicknessKm = {0.01, 100.0, false, false};
constexpr Range kShapeStrength = closedRange(0.0, 10.0);
constexpr Range kExposure = closedRange(0.0, 1e6);
constexpr Range kErrorBudgetPercent = {0.01, 100.0, false, false};

constexpr long long kMaxSeed = 4294967295LL;
constexpr long long kMinComplexity = 1;
constexpr long long kMaxComplexity = 8;

template <typename E>
struct EnumName {
  const char* name;
  E value;
};

constexpr EnumName<GroundMode> kGroundModes[] = {
    {"lit", GroundMode::Lit}, {"horizon", GroundMode::Horizon}, {"color", GroundMode::Color}};
constexpr EnumName<ModelTier> kModelTiers[] = {
    {"oneil", ModelTier::ONeil}, {"integrated", ModelTier::Integrated}, {"lut", ModelTier::Lut}, {"auto", ModelTier::Auto}};
constexpr EnumName<CloudTier> kCloudTiers[] = {{"full", CloudTier::Full},
                                               {"balanced", CloudTier::Balanced},
                                               {"fast", CloudTier::Fast},
                                               {"auto", CloudTier::Auto}};
constexpr EnumName<ToneOperator> kToneOperators[] = {{"exposure", ToneOperator::Exposure},
                                                      {"reinhard", ToneOperator::Reinhard},
                                                      {"aces", ToneOperator::Aces},
                                                      {"linear", ToneOperator::Linear}};
constexpr EnumName<CloudShapeKind> kShapeKinds[] = {{"points", CloudShapeKind::Points},
                                                     {"spline", CloudShapeKind::Spline}};
constexpr EnumName<CloudProjection> kCloudProjections[] = {{"dome", CloudProjection::Dome},
                                                           {"layer", CloudProjection::Layer}};
constexpr EnumName<CloudType> kCloudTypes[] = {
    {"fbm", CloudType::Fbm}, {"cumulus", CloudType::Cumulus}, {"cirrus", CloudType::Cirrus}};
constexpr EnumName<CloudNoise> kCloudNoises[] = {{"procedural", CloudNoise::Procedural}, {"baked", CloudNoise::Baked}};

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

bool readNumber(Diagnostics& d, const json& v, const std::string& pointer, const Range& range,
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

bool readRgb(Diagnostics& d, const json& v, const std::string& pointer, const Range& range,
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

  bool number(const std::string& key, double& out, const Range& range) {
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
  bool rgb(const std::string& key, Rgb& out, const Range& range) {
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
    root.text("name", style_.name);
    root.text("description", style_.description);
    if (const json* v = root.object("atmosphere")) readAtmosphere(section(*v, root.at("atmosphere")));
    if (const json* v = root.object("scattering")) readScattering(section(*v, root.at("scattering")));
    if (const json* v = root.object("sun")) readSun(section(*v, root.at("sun")));
    if (const json* v = root.object("viewer")) readViewer(section(*v, root.at("viewer")));
    if (const json* v = root.object("ambiguity")) readAmbiguity(section(*v, root.at("ambiguity")));
    if (const json* v = root.object("clouds")) readClouds(section(*v, root.at("clouds")));
    if (const json* v = root.object("ground")) readGround(section(*v, root.at("ground")));
    if (const json* v = root.object("render")) readRender(section(*v, root.at("render")));
    if (const json* v = root.object("tonemap")) readTonemap(section(*v, root.at("tonemap")));
    if (const json* v = root.object("extras")) style_.extras = *v;
    root.keepUnknownKeys();
  }

 private:
  ObjectReader section(const json& object, const std::string& pointer) {
    return ObjectReader(d_, style_.unknown, object, pointer);
  }

  void readAtmosphere(ObjectReader o) {
    Atmosphere& a = style_.atmosphere;
    o.number("planetRadiusKm", a.planetRadiusKm, kPlanetRadiusKm);
    o.number("atmosphereHeightKm", a.atmosphereHeightKm, kAtmosphereHeightKm);
    o.number("rayleighScaleHeightKm", a.rayleighScaleHeightKm, kScaleHeightKm);
    o.number("mieScaleHeightKm", a.mieScaleHeightKm, kScaleHeightKm);
    if (const json* v = o.object("ozone")) {
      ObjectReader oz = section(*v, o.at("ozone"));
      oz.boolean("enabled", a.ozone.enabled);
      oz.rgb("absorptionPerKm", a.ozone.absorptionPerKm, kCoefficientPerKm);
      oz.number("peakAltitudeKm", a.ozone.peakAltitudeKm, kOzonePeakAltitudeKm);
      oz.number("widthKm", a.ozone.widthKm, kOzoneWidthKm);
      oz.keepUnknownKeys();
    }
    o.number("multipleScattering", a.multipleScattering, kMultipleScattering);
    o.keepUnknownKeys();
  }

  void readScattering(ObjectReader o) {
    Scattering& s = style_.scattering;
    o.rgb("rayleighPerKm", s.rayleighPerKm, kCoefficientPerKm);
    o.rgb("miePerKm", s.miePerKm, kCoefficientPerKm);
    o.rgb("mieAbsorptionPerKm", s.mieAbsorptionPerKm, kCoefficientPerKm);
    o.number("mieAnisotropy", s.mieAnisotropy, kAnisotropy);
    o.keepUnknownKeys();
  }

  void readSun(ObjectReader o) {
    Sun& s = style_.sun;
    o.number("azimuthDeg", s.azimuthDeg, kAzimuthDeg);
    o.number("elevationDeg", s.elevationDeg, kElevationDeg);
    o.rgb("color", s.color, kLightColor);
    o.number("intensity", s.intensity, kIntensity);
    if (const json* v = o.object("disk")) {
      ObjectReader disk = section(*v, o.at("disk"));
      disk.boolean("visible", s.disk.visible);
      disk.number("angularRadiusDeg", s.disk.angularRadiusDeg, kDiskAngularRadiusDeg);
      disk.number("intensity", s.disk.intensity, kIntensity);
      disk.number("limbDarkening", s.disk.limbDarkening, kUnit);
      disk.keepUnknownKeys();
    }
    o.keepUnknownKeys();
  }

  void readViewer(ObjectReader o) {
    o.number("altitudeKm", style_.viewer.altitudeKm, kViewerAltitudeKm);
    o.keepUnknownKeys();
  }

  void readAmbiguity(ObjectReader o) {
    Ambiguity& a = style_.ambiguity;
    o.number("radiusDeg", a.radiusDeg, kAmbiguityRadiusDeg);
    o.number("grainDeg", a.grainDeg, kSmallAngleDeg);
    o.integer("seed", a.seed, 0, kMaxSeed);
    o.keepUnknownKeys();
  }

  void readClouds(ObjectReader o) {
    Clouds& c = style_.clouds;
    o.choice<CloudProjection>("projection", c.projection, kCloudProjections);
    o.choice<CloudType>("type", c.type, kCloudTypes);
    o.choice<CloudNoise>("noise", c.noise, kCloudNoises);
    if (const json* v = o.object("layer")) readCloudLayer(section(*v, o.at("layer")));
    o.number("windDeg", c.windDeg, kAzimuthDeg);
    o.number("coverage", c.coverage, kUnit);
    o.number("density", c.density, kCloudDensity);
    o.integer("complexity", c.complexity, kMinComplexity, kMaxComplexity);
    o.number("scaleDeg", c.scaleDeg, kCloudScaleDeg);
    o.number("softness", c.softness, kUnit);
    o.integer("seed", c.seed, 0, kMaxSeed);
    o.rgb("color", c.color, kUnit);
    if (const json* shapes = o.take("shapes")) readShapes(*shapes, o.at("shapes"));
    o.keepUnknownKeys();
  }

  void readCloudLayer(ObjectReader o) {
    CloudLayerGeometry& g = style_.clouds.layer;
    o.number("baseKm", g.baseKm, kCloudBaseKm);
    o.number("thicknessKm", g.thicknessKm, kCloudThicknessKm);
    o.keepUnknownKeys();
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
      d_.error(o.at("kind"), "missing required key (expected " + enumChoices<CloudShapeKind>(kShapeKinds) + ")");
      return;
    }
    if (!o.choice<CloudShapeKind>("kind", shape.kind, kShapeKinds)) return;

    const bool spline = shape.kind == CloudShapeKind::Spline;
    if (spline) o.boolean("closed", shape.closed);
    const std::size_t minPoints = !spline ? 1 : shape.closed ? 3 : 2;
    const std::string pointsWanted = "an array of " + std::to_string(minPoints) + " to " +
                                     std::to_string(kMaxShapePoints) + " points";
    if (const json* points = o.take("points")) readPoints(*points, o.at("points"), minPoints, pointsWanted, shape.points);
    else d_.error(o.at("points"), "missing required key (expected " + pointsWanted + ")");
    if (spline) {
      o.number("widthDeg", shape.widthDeg, kSmallAngleDeg);
      o.boolean("fill", shape.fill);
    } else {
      o.number("radiusDeg", shape.radiusDeg, kSmallAngleDeg);
    }
    o.number("strength", shape.strength, kShapeStrength);

    const std::string otherKindNote =
        std::string("not used by \"") + enumName<CloudShapeKind>(kShapeKinds, shape.kind) + "\" shapes, kept";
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
      const std::tuple<const char*, Range, double SkyPoint::*> coordinates[] = {
          {"azimuthDeg", kAzimuthDeg, &SkyPoint::azimuthDeg},
          {"elevationDeg", kElevationDeg, &SkyPoint::elevationDeg}};
      for (const auto& [key, range, field] : coordinates) {
        if (p.take(key)) p.number(key, points[i].*field, range);
        else d_.error(p.at(key), std::string("missing required key (expected a number in ") + range.text() + ")");
      }
      p.keepUnknownKeys();
    }
    out = std::move(points);
  }

  void readGround(ObjectReader o) {
    o.choice<GroundMode>("mode", style_.ground.mode, kGroundModes);
    o.rgb("color", style_.ground.color, kUnit);
    if (const json* v = o.take("albedo")) {
      Rgb albedo = style_.ground.reflectance();
      if (readRgb(d_, *v, o.at("albedo"), kUnit, albedo)) style_.ground.albedo = albedo;
    }
    o.keepUnknownKeys();
  }

  void readRender(ObjectReader o) {
    RenderSettings& r = style_.render;
    o.choice<ModelTier>("model", r.model, kModelTiers);
    const std::pair<const char*, std::optional<int> RenderSettings::*> sampleCounts[] = {
        {"viewSamples", &RenderSettings::viewSamples}, {"lightSamples", &RenderSettings::lightSamples}};
    for (const auto& [key, field] : sampleCounts) {
      int samples = 0;
      if (o.take(key) && o.integer(key, samples, kMinSamples, kMaxSamples)) r.*field = samples;
    }
    o.number("maxErrorPercent", r.maxErrorPercent, kErrorBudgetPercent);
    o.choice<CloudTier>("cloudTier", r.cloudTier, kCloudTiers);
    o.integer("transmittanceWidth", r.transmittanceWidth, kMinTransmittanceWidth, kMaxTransmittanceWidth);
    o.integer("transmittanceHeight", r.transmittanceHeight, kMinTransmittanceHeight, kMaxTransmittanceHeight);
    o.keepUnknownKeys();
  }

  void readTonemap(ObjectReader o) {
    o.number("exposure", style_.tonemap.exposure, kExposure);
    o.choice<ToneOperator>("operator", style_.tonemap.op, kToneOperators);
    o.keepUnknownKeys();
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
  j["kind"] = enumName<CloudShapeKind>(kShapeKinds, shape.kind);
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
  j["name"] = style.name;
  j["description"] = style.description;

  const Atmosphere& a = style.atmosphere;
  ordered_json& atmosphere = j["atmosphere"] = ordered_json::object();
  atmosphere["planetRadiusKm"] = a.planetRadiusKm;
  atmosphere["atmosphereHeightKm"] = a.atmosphereHeightKm;
  atmosphere["rayleighScaleHeightKm"] = a.rayleighScaleHeightKm;
  atmosphere["mieScaleHeightKm"] = a.mieScaleHeightKm;
  ordered_json& ozone = atmosphere["ozone"] = ordered_json::object();
  ozone["enabled"] = a.ozone.enabled;
  ozone["absorptionPerKm"] = rgbJson(a.ozone.absorptionPerKm);
  ozone["peakAltitudeKm"] = a.ozone.peakAltitudeKm;
  ozone["widthKm"] = a.ozone.widthKm;
  atmosphere["multipleScattering"] = a.multipleScattering;

  const Scattering& s = style.scattering;
  ordered_json& scattering = j["scattering"] = ordered_json::object();
  scattering["rayleighPerKm"] = rgbJson(s.rayleighPerKm);
  scattering["miePerKm"] = rgbJson(s.miePerKm);
  scattering["mieAbsorptionPerKm"] = rgbJson(s.mieAbsorptionPerKm);
  scattering["mieAnisotropy"] = s.mieAnisotropy;

  const Sun& sunIn = style.sun;
  ordered_json& sun = j["sun"] = ordered_json::object();
  sun["azimuthDeg"] = sunIn.azimuthDeg;
  sun["elevationDeg"] = sunIn.elevationDeg;
  sun["color"] = rgbJson(sunIn.color);
  sun["intensity"] = sunIn.intensity;
  ordered_json& disk = sun["disk"] = ordered_json::object();
  disk["visible"] = sunIn.disk.visible;
  disk["angularRadiusDeg"] = sunIn.disk.angularRadiusDeg;
  disk["intensity"] = sunIn.disk.intensity;
  disk["limbDarkening"] = sunIn.disk.limbDarkening;

  j["viewer"] = ordered_json::object();
  j["viewer"]["altitudeKm"] = style.viewer.altitudeKm;

  ordered_json& ambiguity = j["ambiguity"] = ordered_json::object();
  ambiguity["radiusDeg"] = style.ambiguity.radiusDeg;
  ambiguity["grainDeg"] = style.ambiguity.grainDeg;
  ambiguity["seed"] = style.ambiguity.seed;

  const Clouds& c = style.clouds;
  ordered_json& clouds = j["clouds"] = ordered_json::object();
  clouds["projection"] = enumName<CloudProjection>(kCloudProjections, c.projection);
  clouds["type"] = enumName<CloudType>(kCloudTypes, c.type);
  clouds["noise"] = enumName<CloudNoise>(kCloudNoises, c.noise);
  clouds["layer"] = ordered_json{{"baseKm", c.layer.baseKm}, {"thicknessKm", c.layer.thicknessKm}};
  clouds["windDeg"] = c.windDeg;
  clouds["coverage"] = c.coverage;
  clouds["density"] = c.density;
  clouds["complexity"] = c.complexity;
  clouds["scaleDeg"] = c.scaleDeg;
  clouds["softness"] = c.softness;
  clouds["seed"] = c.seed;
  clouds["color"] = rgbJson(c.color);
  ordered_json shapes = ordered_json::array();
  for (const CloudShape& shape : c.shapes) shapes.push_back(shapeJson(shape));
  clouds["shapes"] = std::move(shapes);

  ordered_json& ground = j["ground"] = ordered_json::object();
  ground["mode"] = enumName<GroundMode>(kGroundModes, style.ground.mode);
  ground["color"] = rgbJson(style.ground.color);
  if (style.ground.albedo) ground["albedo"] = rgbJson(*style.ground.albedo);

  ordered_json& render = j["render"] = ordered_json::object();
  const ModelTier tier = style.render.model == ModelTier::Reference ? ModelTier::Integrated : style.render.model;
  render["model"] = enumName<ModelTier>(kModelTiers, tier);
  if (style.render.viewSamples) render["viewSamples"] = *style.render.viewSamples;
  if (style.render.lightSamples) render["lightSamples"] = *style.render.lightSamples;
  render["maxErrorPercent"] = style.render.maxErrorPercent;
  render["cloudTier"] = enumName<CloudTier>(kCloudTiers, style.render.cloudTier);
  render["transmittanceWidth"] = style.render.transmittanceWidth;
  render["transmittanceHeight"] = style.render.transmittanceHeight;

  ordered_json& tonemap = j["tonemap"] = ordered_json::object();
  tonemap["exposure"] = style.tonemap.exposure;
  tonemap["operator"] = enumName<ToneOperator>(kToneOperators, style.tonemap.op);

  j["extras"] = style.extras.is_object() ? ordered_json(style.extras) : ordered_json::object();

  if (style.unknown.is_object())
    for (const auto& [pointer, value] : style.unknown.items()) restoreUnknownKey(j, pointer, value);
  return j;
}

std::string serializeStyle(const Style& style) {
  std::string text;
  writeJson(text, styleToJson(style), 0, false);
  text += '\n';
  return text;
}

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
    s.description =
        "The built-in default: an Earth-like atmosphere (Bruneton's constants), the sun 30 degrees "
        "high straight ahead. Start here.";
    return s;
  }();
  return style;
}

}  // namespace sky
