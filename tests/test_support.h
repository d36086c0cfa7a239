// Helpers shared by the sky_core suites.
#pragma once

#include <cmath>
#include <string>

#include <doctest/doctest.h>
#include <glm/glm.hpp>

#include "sky_core/auto_tier.h"
#include "sky_core/evaluator.h"
#include "sky_core/sky_params.h"
#include "sky_core/style_json.h"

namespace sky::test {

inline bool allFiniteNonNegative(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && v.x >= 0 && v.y >= 0 && v.z >= 0;
}

inline double maxRelativeDifference(const glm::dvec3& a, const glm::dvec3& b, double floor = 1e-30) {
  double e = 0.0;
  for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(a[c] - b[c]) / std::max(std::abs(b[c]), floor));
  return e;
}

inline glm::dvec3 azEl(double az, double el) { return directionFromAzimuthElevation(az, el); }

inline double luminance(const glm::dvec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

// The tiers every property test runs on. The reference is slow; tests give it few directions.
inline const ModelTier kFastTiers[] = {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut};
inline const ModelTier kAllTiers[] = {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut, ModelTier::Reference};

// A reference cheap enough for property tests on a handful of directions (still
// converged to ~1e-6; the default options are verified separately).
inline ReferenceOptions fastReference() { return ReferenceOptions{16, 6}; }

// The style at `tier`, its cloud tier chosen first when it is auto.
inline SkyEvaluator makeSky(const Style& s, ModelTier tier) {
  return SkyEvaluator(resolveAutoStyle(s, tier), EvaluatorOptions{.tier = std::nullopt, .reference = fastReference()});
}

// A preset of styles/ by file name.
inline Style preset(const std::string& name) {
  StyleLoadResult r = loadStyleFile(std::string(AOAS_SOURCE_DIR) + "/styles/" + name);
  REQUIRE_MESSAGE(r.ok(), name);
  return *r.style;
}

// The style with the sun at this elevation and its disk hidden.
inline Style sunAt(const Style& base, double elevationDeg) {
  Style s = base;
  s.sun.elevationDeg = elevationDeg;
  s.sun.disk.visible = false;
  return s;
}

}  // namespace sky::test
