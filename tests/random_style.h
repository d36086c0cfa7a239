// Seeded random styles drawn from the schema's whole accepted range (tests/test_property.cpp,
// tests/test_export.cpp): every field log-uniform over the wide ranges, the endpoints included,
// random shapes; read through the real loader by the callers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "sky_core/style_json.h"

namespace sky::test {

inline const std::filesystem::path kStyleSchemaPath =
    std::filesystem::path(AOAS_SOURCE_DIR) / "styles" / "aoas-style.schema.json";

inline nlohmann::json readStyleSchema() {
  std::ifstream in(kStyleSchemaPath);
  return nlohmann::json::parse(in);
}

inline std::uint64_t envNumber(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

// splitmix64: small, deterministic, the same on every platform.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  bool chance(double p) { return uniform() < p; }

 private:
  std::uint64_t state_;
};

// Random values from the schema, as a hostile (or adventurous) user could write them.
class StyleGenerator {
 public:
  StyleGenerator(const nlohmann::json& schema, Random& random) : schema_(schema), random_(random) {}

  nlohmann::json style() {
    nlohmann::json s = value(schema_, "");
    s["format"] = kStyleFormatName;
    s["version"] = kStyleFormatVersion;
    return s;
  }

 private:
  const nlohmann::json& resolve(const nlohmann::json& node) const {
    if (node.contains("$ref")) {
      const std::string ref = node["$ref"];
      return schema_["$defs"][ref.substr(ref.rfind('/') + 1)];
    }
    return node;
  }

  double number(const nlohmann::json& node) {
    const bool open = node.contains("exclusiveMinimum");
    const double lo = open ? node["exclusiveMinimum"].get<double>() : node.value("minimum", -1e3);
    const double hi = node.value("maximum", 1e3);
    const bool integer = node.value("type", "") == "integer";
    const double r = random_.uniform();
    // The ends: the minimum itself, or the smallest double above an open one.
    double v;
    if (r < 0.1)
      v = open ? std::nextafter(lo, hi) : lo;
    else if (r < 0.2)
      v = hi;
    else if (r < 0.25 && open)
      v = lo + (hi - lo) * 1e-9;  // tiny but not denormal
    else if (lo >= 0.0 && hi / std::max(lo, 1e-300) > 1e3) {
      const double floor = std::max(lo, std::numeric_limits<double>::denorm_min());
      v = std::exp(std::log(floor) + random_.uniform() * (std::log(hi) - std::log(floor)));
    } else {
      v = lo + random_.uniform() * (hi - lo);
    }
    v = std::min(std::max(v, open ? std::nextafter(lo, hi) : lo), hi);
    if (integer) v = std::min(std::max(std::round(v), std::ceil(lo)), std::floor(hi));
    return v;
  }

  nlohmann::json shapes() {
    nlohmann::json list = nlohmann::json::array();
    const int n = int(random_.uniform() * 4);
    for (int i = 0; i < n; ++i) {
      const bool spline = random_.chance(0.6);
      const int count = 1 + int(random_.uniform() * 12) + (spline ? 2 : 0);
      nlohmann::json points = nlohmann::json::array();
      for (int k = 0; k < count; ++k)
        points.push_back({{"azimuthDeg", -180.0 + 360.0 * random_.uniform()}, {"elevationDeg", -90.0 + 180.0 * random_.uniform()}});
      if (spline)
        list.push_back({{"kind", "spline"}, {"points", points}, {"closed", random_.chance(0.5)}, {"fill", random_.chance(0.7)},
                        {"widthDeg", 1e-3 + 20.0 * random_.uniform()}, {"strength", 10.0 * random_.uniform()}});
      else
        list.push_back({{"kind", "points"}, {"points", points}, {"radiusDeg", 1e-3 + 30.0 * random_.uniform()},
                        {"strength", 10.0 * random_.uniform()}});
    }
    return list;
  }

  nlohmann::json value(const nlohmann::json& raw, const std::string& key) {
    const nlohmann::json& node = resolve(raw);
    if (node.contains("const")) return node["const"];
    if (node.contains("enum")) return node["enum"][std::size_t(random_.uniform() * node["enum"].size())];
    const std::string type = node.value("type", "");
    if (type == "number" || type == "integer") return number(node);
    if (type == "boolean") return random_.chance(0.5);
    if (type == "string") return "random";
    if (type == "array") {
      if (key == "shapes") return shapes();
      nlohmann::json a = nlohmann::json::array();
      for (int i = 0; i < node.value("minItems", 3); ++i) a.push_back(value(node["items"], ""));
      return a;
    }
    if (type == "object") {
      nlohmann::json o = nlohmann::json::object();
      if (node.contains("properties"))
        for (const auto& [k, child] : node["properties"].items())
          if (k != "extras" && random_.chance(0.85)) o[k] = value(child, k);
      return o;
    }
    return nullptr;
  }

  const nlohmann::json& schema_;
  Random& random_;
};

}  // namespace sky::test
