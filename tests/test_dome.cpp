// AOAS dome -> earth mapping: the colour along a direction does not
// depend on the dome's size, shape or position; the viewer-at-centre fallback.
#include <doctest/doctest.h>

#include "test_support.h"

using namespace sky;
using test::azEl;

namespace {
// A point on an ellipsoidal dome (radii a horizontally, b vertically) around `centre`,
// seen from `viewer` along d: solve |(viewer + t d - centre) / (a, b, a)| = 1 for t > 0.
glm::dvec3 domePoint(const glm::dvec3& viewer, const glm::dvec3& d, const glm::dvec3& centre, double a, double b) {
  const glm::dvec3 scale(1.0 / a, 1.0 / b, 1.0 / a);
  const glm::dvec3 o = (viewer - centre) * scale, v = d * scale;
  const double A = glm::dot(v, v), B = glm::dot(o, v), C = glm::dot(o, o) - 1.0;
  const double t = (-B + std::sqrt(B * B - A * C)) / A;
  return viewer + d * t;
}
}  // namespace

TEST_CASE("dome invariance over radii 1e-3 ... 1e6, tall and short domes, a dome far from the origin") {
  for (ModelTier tier : test::kFastTiers) {
    Style s;
    s.render.model = tier;
    s.sun.elevationDeg = 12.0;
    SkyEvaluator sky(s);
    for (const glm::dvec3& d : {azEl(0, 5), azEl(100, 30), azEl(200, 80), azEl(45, 0.5)}) {
      const glm::dvec3 expected = sky.radiance(d);
      for (double radius : {1e-3, 1.0, 1e3, 1e6}) {
        for (double shape : {0.2, 1.0, 3.0}) {  // short, regular, tall
          for (const glm::dvec3& centre : {glm::dvec3(0.0), glm::dvec3(1e5, -2e4, 3e5)}) {
            const glm::dvec3 viewer = centre;  // the usual case: viewer at the dome centre
            const glm::dvec3 fragment = domePoint(viewer, d, centre, radius, radius * shape);
            const glm::dvec3 got = sky.radianceDome(viewer, fragment, centre);
            CAPTURE(toString(tier));
            CAPTURE(radius);
            CAPTURE(shape);
            CHECK(test::maxRelativeDifference(got, expected, 1e-9) < 1e-4);
          }
        }
      }
    }
  }
}

TEST_CASE("the viewer's offset from the dome centre sets the apex, dome size does not matter") {
  Style s;
  s.sun.elevationDeg = 25.0;
  SkyEvaluator sky(s);
  // A viewer raised above the centre keeps the apex +Y whatever the dome's size: the same sky.
  for (double radius : {0.01, 50.0, 1e5}) {
    const glm::dvec3 centre(3.0, 4.0, 5.0), viewer = centre + glm::dvec3(0.0, 0.1 * radius, 0.0);
    const glm::dvec3 d = azEl(60, 20);
    const glm::dvec3 fragment = domePoint(viewer, d, centre, radius, radius);
    CHECK(test::maxRelativeDifference(sky.radianceDome(viewer, fragment, centre), sky.radiance(d), 1e-9) < 1e-4);
  }
  // A viewer offset along +X stands on the planet where +X is up: looking along +X is its zenith.
  const glm::dvec3 centre(0.0), viewer(2.0, 0.0, 0.0);
  const dbl::SkyParams& p = sky.params();
  const glm::dvec3 apex = dbl::domeApex(viewer, centre, {0, 1, 0});
  CHECK(apex.x == doctest::Approx(1.0));
  const glm::dvec3 zenithThere = sky.radianceDome(viewer, viewer + glm::dvec3(5, 0, 0), centre);
  const glm::dvec3 expected(gpu::skyRadiance(sky.floatParams(), glm::vec3(1, 0, 0), glm::vec3(1, 0, 0)));
  CHECK(test::maxRelativeDifference(zenithThere, expected, 1e-9) < 1e-6);
  (void)p;
}

TEST_CASE("viewer exactly at the dome centre falls back to the dome's up axis") {
  const glm::dvec3 c(7.0, -2.0, 1e6);
  CHECK(dbl::domeApex(c, c, {0, 1, 0}) == glm::dvec3(0, 1, 0));
  CHECK(dbl::domeApex(c, c, {0, 0, 1}) == glm::dvec3(0, 0, 1));
  CHECK(gpu::domeApex(glm::vec3(0), glm::vec3(0), glm::vec3(0, 1, 0)) == glm::vec3(0, 1, 0));
  // A fragment at the viewer (degenerate) looks along the apex instead of producing NaN.
  CHECK(dbl::domeViewDirection(c, c, {0, 1, 0}) == glm::dvec3(0, 1, 0));
  Style s;
  SkyEvaluator sky(s);
  CHECK(test::allFiniteNonNegative(sky.radianceDome(c, c, c)));
}
