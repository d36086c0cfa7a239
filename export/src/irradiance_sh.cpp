#include "sky_export/irradiance_sh.h"

#include <cmath>

namespace sky {

std::array<double, 9> shBasis(const glm::dvec3& d) {
  const double x = d.x, y = d.y, z = d.z;
  return {0.282095,
          0.488603 * y,
          0.488603 * z,
          0.488603 * x,
          1.092548 * x * y,
          1.092548 * y * z,
          0.315392 * (3.0 * z * z - 1.0),
          1.092548 * x * z,
          0.546274 * (x * x - y * y)};
}

namespace {
// The solid angle of the part of the plane z = 1 from (0, 0) to (x, y), signed.
double cornerArea(double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); }

void add(ShAccumulator& acc, const glm::dvec3& d, const float* rgb, double omega) {
  const std::array<double, 9> y = shBasis(d);
  const glm::dvec3 L(rgb[0], rgb[1], rgb[2]);
  for (int i = 0; i < 9; ++i) acc.coefficients[size_t(i)] += L * (y[size_t(i)] * omega);
  acc.solidAngle += omega;
}
}  // namespace

double texelSolidAngle(double u0, double v0, double u1, double v1) {
  return std::abs(cornerArea(u1, v1) - cornerArea(u0, v1) - cornerArea(u1, v0) + cornerArea(u0, v0));
}

void accumulateSh(ShAccumulator& acc, const RgbImage& face, const ViewBasis& b) {
  const int n = face.width;
  for (int j = 0; j < face.height; ++j)
    for (int i = 0; i < n; ++i) {
      const double s = (i + 0.5) / n, t = (j + 0.5) / face.height;
      const glm::dvec3 d = glm::normalize(b.forward + b.right * (2.0 * s - 1.0) + b.down * (2.0 * t - 1.0));
      const double omega = texelSolidAngle(2.0 * i / n - 1.0, 2.0 * j / face.height - 1.0, 2.0 * (i + 1) / n - 1.0,
                                           2.0 * (j + 1) / face.height - 1.0);
      add(acc, d, &face.pixels[(size_t(j) * n + i) * 3], omega);
    }
}

void accumulateShEquirect(ShAccumulator& acc, const RgbImage& pano, double yaw) {
  constexpr double kPi = 3.14159265358979323846;
  const int w = pano.width, h = pano.height;
  for (int j = 0; j < h; ++j) {
    const double top = kPi * (0.5 - double(j) / h), bottom = kPi * (0.5 - double(j + 1) / h);
    const double omega = (2.0 * kPi / w) * (std::sin(top) - std::sin(bottom));
    const double latitude = kPi * (0.5 - (j + 0.5) / h);
    for (int i = 0; i < w; ++i) {
      const double longitude = kPi * (1.0 - 2.0 * (i + 0.5) / w) + yaw;
      const glm::dvec3 d(std::sin(longitude) * std::cos(latitude), std::sin(latitude), std::cos(longitude) * std::cos(latitude));
      add(acc, d, &pano.pixels[(size_t(j) * w + i) * 3], omega);
    }
  }
}

}  // namespace sky
