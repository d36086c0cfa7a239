// Measuring an approximation against the reference: linear relative
// error per direction, summarised as RMS, p99 and max, over the sky and over a dense
// band within ±5° of the horizon; directions near the sun disk are reported apart.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "sky_core/evaluator.h"

namespace sky {

// Deterministic direction sets in the style frame (+Y up).
// Sky: a Fibonacci lattice on the upper hemisphere (elevation > 5°).
std::vector<glm::dvec3> skyDirections(int count);
// Horizon band: `azimuths` x `elevations` directions evenly spread over [-5°, +5°].
std::vector<glm::dvec3> horizonBandDirections(int azimuths, int elevations);

struct ErrorStats {
  double rms = 0.0;
  double p99 = 0.0;
  double max = 0.0;
  int count = 0;
};

// Per direction: the largest over channels of |a - b| / max(b, floor), where floor is
// 1e-3 times the reference's mean radiance over the set (so the deep-shadow directions
// of a set sun do not divide by zero). Directions within 2 sun radii of the sun are
// skipped (the disk is measured apart).
ErrorStats relativeErrors(const std::vector<glm::dvec3>& approx, const std::vector<glm::dvec3>& reference,
                          const std::vector<glm::dvec3>& directions, const glm::dvec3& sunDirection,
                          double sunAngularRadius);

// Evaluates `sky` over the directions on `threads` threads (0 = all cores).
std::vector<glm::dvec3> evaluateAll(const SkyEvaluator& sky, const std::vector<glm::dvec3>& directions,
                                    unsigned threads = 0);

}  // namespace sky
