// Phase functions: normalisation over the sphere, stability near |g| = 1.
#include <doctest/doctest.h>

#include "sky_core/reference.h"
#include "test_support.h"

using namespace sky;

namespace {
// Integral over the sphere of an axially symmetric phase: 2 pi * integral over nu in [-1, 1].
// Near |g| -> 1 the peak is narrow, so the nu axis is split finely near +-1.
template <class F>
double sphereIntegral(F&& phase) {
  double sum = 0.0;
  const double edges[] = {-1.0, -0.9999, -0.999, -0.99, -0.9, 0.0, 0.9, 0.99, 0.999, 0.9999, 1.0};
  for (size_t i = 0; i + 1 < std::size(edges); ++i)
    sum += gaussLegendre<double>(edges[i], edges[i + 1], 64, [&](double nu) { return phase(nu); });
  return 2.0 * 3.14159265358979323846 * sum;
}
}  // namespace

TEST_CASE("Rayleigh phase integrates to 1") {
  CHECK(sphereIntegral([](double nu) { return dbl::rayleighPhase(nu); }) == doctest::Approx(1.0).epsilon(1e-12));
}

TEST_CASE("Cornette-Shanks and Henyey-Greenstein integrate to 1 for g in (-1, 1)") {
  for (double g : {-0.99, -0.8, -0.3, 0.0, 0.3, 0.76, 0.9, 0.99}) {
    CAPTURE(g);
    CHECK(sphereIntegral([&](double nu) { return dbl::cornetteShanksPhase(g, nu); }) == doctest::Approx(1.0).epsilon(1e-6));
    CHECK(sphereIntegral([&](double nu) { return dbl::henyeyGreensteinPhase(g, nu); }) == doctest::Approx(1.0).epsilon(1e-6));
  }
}

TEST_CASE("phase functions stay finite at the peak for |g| -> 1 and g = +-1 is clamped") {
  for (float g : {0.99f, 0.999f, 1.0f, -1.0f, 1.5f}) {
    for (float nu : {1.0f, 0.99999f, 0.0f, -1.0f}) {
      const float cs = gpu::cornetteShanksPhase(g, nu);
      const float hg = gpu::henyeyGreensteinPhase(g, nu);
      CAPTURE(g);
      CAPTURE(nu);
      CHECK(std::isfinite(cs));
      CHECK(cs >= 0.0f);
      CHECK(std::isfinite(hg));
      CHECK(hg >= 0.0f);
    }
  }
  // g = 1 behaves as g = 0.999 (the documented clamp), in both precisions.
  CHECK(gpu::cornetteShanksPhase(1.0f, 1.0f) == gpu::cornetteShanksPhase(0.999f, 1.0f));
  CHECK(dbl::cornetteShanksPhase(1.0, 0.5) == dbl::cornetteShanksPhase(0.999, 0.5));
  // Forward peak of HG at g: (1 + g) / (4 pi (1 - g)^2), computed without cancellation in float.
  const double g = 0.999;
  CHECK(gpu::henyeyGreensteinPhase(float(g), 1.0f) == doctest::Approx((1 + g) / (4 * 3.14159265358979 * (1 - g) * (1 - g))).epsilon(1e-3));
  // The stable denominator keeps float close to double near the peak.
  CHECK(gpu::cornetteShanksPhase(0.99f, 0.9999f) == doctest::Approx(dbl::cornetteShanksPhase(double(0.99f), double(0.9999f))).epsilon(1e-3));
}
