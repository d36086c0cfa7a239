#include "sky_core/accuracy.h"

#include <algorithm>
#include <cmath>

#include "sky_core/camera.h"

namespace sky {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
}  // namespace

std::vector<glm::dvec3> skyDirections(int count) {
  std::vector<glm::dvec3> dirs;
  dirs.reserve(size_t(std::max(count, 0)));
  const double minY = std::sin(5.0 * kDeg);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double y = minY + (1.0 - minY) * (i + 0.5) / count;  // uniform in solid angle
    const double r = std::sqrt(1.0 - y * y);
    const double phi = golden * i;
    dirs.emplace_back(r * std::cos(phi), y, r * std::sin(phi));
  }
  return dirs;
}

std::vector<glm::dvec3> horizonBandDirections(int azimuths, int elevations) {
  std::vector<glm::dvec3> dirs;
  for (int j = 0; j < elevations; ++j) {
    const double el = (elevations == 1) ? 0.0 : (-5.0 + 10.0 * j / (elevations - 1)) * kDeg;
    for (int i = 0; i < azimuths; ++i) {
      const double az = 2.0 * kPi * (i + 0.5) / azimuths;
      dirs.emplace_back(std::sin(az) * std::cos(el), std::sin(el), -std::cos(az) * std::cos(el));
    }
  }
  return dirs;
}

ErrorStats relativeErrors(const std::vector<glm::dvec3>& approx, const std::vector<glm::dvec3>& reference,
                          const std::vector<glm::dvec3>& directions, const glm::dvec3& sunDirection,
                          double sunAngularRadius) {
  ErrorStats stats;
  if (reference.empty()) return stats;
  double mean = 0.0;
  for (const auto& r : reference) mean += (r.x + r.y + r.z) / 3.0;
  mean /= double(reference.size());
  const double floor = std::max(1e-3 * mean, 1e-30);
  const double cosSun = std::cos(2.0 * sunAngularRadius);
  std::vector<double> errors;
  errors.reserve(reference.size());
  for (size_t i = 0; i < reference.size() && i < approx.size(); ++i) {
    if (sunAngularRadius > 0.0 && glm::dot(directions[i], sunDirection) > cosSun) continue;
    double e = 0.0;
    for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(approx[i][c] - reference[i][c]) / std::max(reference[i][c], floor));
    errors.push_back(e);
  }
  if (errors.empty()) return stats;
  double sumSq = 0.0;
  for (double e : errors) sumSq += e * e;
  stats.count = int(errors.size());
  stats.rms = std::sqrt(sumSq / errors.size());
  std::sort(errors.begin(), errors.end());
  stats.max = errors.back();
  stats.p99 = errors[std::min(errors.size() - 1, size_t(std::ceil(0.99 * errors.size())) - 1)];
  return stats;
}

std::vector<glm::dvec3> evaluateAll(const SkyEvaluator& sky, const std::vector<glm::dvec3>& directions,
                                    unsigned threads) {
  std::vector<glm::dvec3> out(directions.size());
  const int chunk = 64;
  const int chunks = int((directions.size() + chunk - 1) / chunk);
  parallelRows(chunks, threads, [&](int c) {
    const size_t end = std::min(directions.size(), size_t(c + 1) * chunk);
    for (size_t i = size_t(c) * chunk; i < end; ++i) out[i] = sky.radiance(directions[i]);
  });
  return out;
}

}  // namespace sky
