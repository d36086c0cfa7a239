// Geometry and optical-depth numerics of the shared model (shaders/sky_model.glsl).
#include <doctest/doctest.h>

#include "sky_core/reference.h"
#include "test_support.h"

using namespace sky;

TEST_CASE("altitude along a ray keeps metre precision in float at planet scale") {
  // |P| - R in float loses everything below ~0.5 m; the cancellation-free
  // form must agree with a double evaluation to well under a metre.
  const float R = 6360.0f;
  for (float mu : {1.0f, 0.3f, 0.0f, -0.01f, -0.3f}) {
    for (float t : {0.001f, 0.01f, 1.0f, 50.0f, 300.0f}) {
      const double exact = dbl::altitudeAlongRay(6360.0, 0.002, mu, t);
      const float got = gpu::altitudeAlongRay(R, 0.002f, mu, t);
      CHECK(std::abs(got - exact) < 1e-4);  // 10 cm, in km
    }
  }
  // A naive |P| - R in float cannot even see a 1 mm step (the trap this form avoids).
  CHECK(6360.0f + 1e-6f == 6360.0f);
  CHECK(gpu::altitudeAlongRay(R, 0.0f, 1.0f, 1e-6f) == doctest::Approx(1e-6f).epsilon(1e-3));
}

TEST_CASE("sphere intersections: stable roots, the horizon and the inside case") {
  // From the ground straight up, the top of a 60 km atmosphere is 60 km away.
  CHECK(dbl::distanceToTop(6360, 60, 0, 1) == doctest::Approx(60.0).epsilon(1e-12));
  // Horizontal from the ground: sqrt((R+H)^2 - R^2).
  CHECK(dbl::distanceToTop(6360, 60, 0, 0) == doctest::Approx(std::sqrt(6420.0 * 6420.0 - 6360.0 * 6360.0)).epsilon(1e-12));
  // Exactly on the top sphere looking horizontally: distance 0, no 0/0.
  CHECK(dbl::distanceToTop(6360, 60, 60, 0) == 0.0);
  CHECK(gpu::distanceToTop(6360.0f, 60.0f, 60.0f, 0.0f) == 0.0f);
  // The ground: from 1 km up, the horizon dips by acos(R / (R + h)).
  const double dip = dbl::horizonCosine(6360, 1);
  CHECK(dip == doctest::Approx(-std::sqrt(1.0 - std::pow(6360.0 / 6361.0, 2))).epsilon(1e-12));
  CHECK(dbl::rayHitsGround(6360, 1, dip - 1e-6));
  CHECK_FALSE(dbl::rayHitsGround(6360, 1, dip + 1e-6));
  CHECK_FALSE(dbl::rayHitsGround(6360, 0, 0.0));
  CHECK(dbl::rayHitsGround(6360, 0, -1e-9));
}

TEST_CASE("atmosphere segment from space enters at the top sphere") {
  const double R = 6360, H = 60;
  // From 1000 km straight down: enter after 940 km, hit the ground after 1000 km.
  dbl::RaySegment s = dbl::atmosphereSegment(R, H, 1000, -1);
  CHECK(s.valid);
  CHECK(s.tStart == doctest::Approx(940).epsilon(1e-12));
  CHECK(s.tEnd == doctest::Approx(1000).epsilon(1e-12));
  CHECK(s.hitsGround);
  // Straight up from space: misses.
  CHECK_FALSE(dbl::atmosphereSegment(R, H, 1000, 1).valid);
  // Grazing just above the top sphere: misses; just below: a short chord.
  const double r = R + 1000;
  const double muTangent = -std::sqrt(1.0 - std::pow((R + H) / r, 2));
  CHECK_FALSE(dbl::atmosphereSegment(R, H, 1000, muTangent + 1e-6).valid);
  dbl::RaySegment chord = dbl::atmosphereSegment(R, H, 1000, muTangent - 1e-4);
  CHECK(chord.valid);
  CHECK_FALSE(chord.hitsGround);
  CHECK(chord.tEnd > chord.tStart);
}

TEST_CASE("O'Neil's scale function is within a few percent of the exact optical depth for cos >= 0") {
  // O'Neil's scale function is fitted for top = 1.025 R and H = 0.25 T. Measured: +1.6% at c = 1,
  // +0.2% at 0.2, -2.4% at 0. We allow 3% over [0, 1].
  const double T = 1.0, R = 40.0, H = 0.25;
  for (double c = 0.0; c <= 1.0001; c += 0.05) {
    const double exact = referenceColumn(R, T, H, 0.0, std::min(c, 1.0), 512);
    const double fit = dbl::oneilScale(std::min(c, 1.0)) * T;
    CAPTURE(c);
    CHECK(std::abs(fit / exact - 1.0) < 0.03);
  }
  // And it explodes below the horizon if evaluated raw: the model never does (see below).
  const double x = 2.0;  // c = -1
  const double raw = 0.25 * std::exp(-0.00287 + x * (0.459 + x * (3.83 + x * (-6.80 + x * 5.25))));
  CHECK(raw / referenceColumn(R, T, H, 0.0, 0.0, 512) > 1e10);
}

TEST_CASE("O'Neil depth to space below the local horizon uses the perigee split and stays bounded") {
  const double T = 60.0;
  // From 10 km up, a ray 1 degree below horizontal grazes down and out: its depth must lie
  // between the horizontal depth at 10 km and twice the horizontal depth at the perigee.
  const double h = 10.0, c = -std::sin(1.0 * 3.14159265358979 / 180.0);
  const double d = dbl::oneilDepthToSpace(T, h, dbl::oneilDensity(T, h), c);
  const double horizontal = dbl::oneilDepthUp(T, dbl::oneilDensity(T, h), 0.0);
  CHECK(d > horizontal);
  CHECK(d < 3.0 * horizontal);
  // Exact depth (quadrature in the equivalent planet) for comparison: within 10%.
  const double exact = referenceColumn(40 * T, T, 0.25 * T, h, c, 1024);
  CHECK(std::abs(d / exact - 1.0) < 0.10);
}

TEST_CASE("O'Neil mapping: the vertical optical depth matches the physical atmosphere per channel") {
  Style s;
  const OneilCoefficients oc = oneilCoefficients(s);
  const glm::dvec3 physical = verticalOpticalDepth(s);
  const double column = dbl::oneilDepthUp(s.atmosphere.atmosphereHeightKm, 1.0, 1.0);
  for (int c = 0; c < 3; ++c) CHECK(oc.extinction[c] * column == doctest::Approx(physical[c]).epsilon(1e-12));
  // Earth: the Rayleigh vertical optical depth is beta_R H_R (1 - e^(-60/8)).
  CHECK(oc.rayleigh.z * column == doctest::Approx(33.1e-3 * 8.0 * -std::expm1(-60.0 / 8.0)).epsilon(1e-12));
  // And the float model's sunlight at the ground, sun at the zenith, is E exp(-tau) of the
  // physical column (seen from a ray that looks straight down onto the ground point).
  gpu::SkyParams p = toFloat(makeSkyParams(s, ModelTier::ONeil));
  const gpu::SkySample down = gpu::oneilSky(p, 0.0f, -1.0f, 1.0f, -1.0f);
  REQUIRE(down.hitsGround);
  for (int c = 0; c < 3; ++c)
    CHECK(down.groundIrradiance[c] == doctest::Approx(s.sun.intensity * std::exp(-physical[c])).epsilon(1e-5));
}

TEST_CASE("integrated tier transmittance to the sun matches the reference (Bruneton's Earth figures)") {
  // Measured with ozone on: zenith (0.940, 0.868, 0.762).
  Style s;
  dbl::SkyParams p = makeSkyParams(s, ModelTier::Integrated);
  const glm::dvec3 zenith = referenceSunTransmittance(p, 0.0, 1.0);
  CHECK(zenith.x == doctest::Approx(0.940).epsilon(2e-3));
  CHECK(zenith.y == doctest::Approx(0.868).epsilon(2e-3));
  CHECK(zenith.z == doctest::Approx(0.762).epsilon(2e-3));
  // Horizon (0.106, 0.0096, 5.2e-5): within 3% (the table's own rounding and quadrature).
  const glm::dvec3 horizon = referenceSunTransmittance(p, 0.0, 0.0);
  CHECK(horizon.x == doctest::Approx(0.106).epsilon(0.03));
  CHECK(horizon.y == doctest::Approx(0.0096).epsilon(0.03));
  CHECK(horizon.z == doctest::Approx(5.2e-5).epsilon(0.03));
  // The float tier with its default 12 warped light samples: within 0.2% at the zenith
  // (measured 0.13%), 2% with the sun 85° from the zenith (a long, curved path).
  gpu::SkyParams f = toFloat(p);
  const glm::dvec3 fz(gpu::integratedSunTransmittance(f, 0.0f, 1.0f));
  CHECK(test::maxRelativeDifference(fz, zenith) < 2e-3);
  const double mu85 = std::cos(85.0 * 3.14159265358979 / 180.0);
  const glm::dvec3 f85(gpu::integratedSunTransmittance(f, 0.0f, float(mu85)));
  CHECK(test::maxRelativeDifference(f85, referenceSunTransmittance(p, 0.0, mu85)) < 0.02);
}

// The oneil tier holds psi along a ray and integrates exp(-k D) in closed form,
// (1 - exp(-k d)) / k: against the analytic value in double, from k d = 1e-9 (where the quotient
// would lose its digits in float) to 40, and k = 0 (no extinction: the depth itself).
TEST_CASE("the oneil tier's closed form (1 - exp(-k d)) / k is exact to float rounding, k = 0 included") {
  double worst = 0;
  for (double kd = 1e-9; kd < 40.0; kd *= 1.7) {
    for (double d : {1e-3, 1.0, 250.0}) {
      const double k = kd / d;
      const glm::vec3 kf(float(k), float(0.5 * k), float(2.0 * k));
      const glm::vec3 e = glm::exp(-kf * float(d));
      const glm::vec3 got = gpu::oneMinusExpOver(kf, float(d), e);
      for (int c = 0; c < 3; ++c) {
        const double kc = double(kf[c]);
        const double want = -std::expm1(-kc * d) / kc;
        REQUIRE(std::isfinite(got[c]));
        worst = std::max(worst, std::abs(got[c] - want) / want);
      }
    }
  }
  CHECK(worst < 1e-6);
  MESSAGE("largest relative error " << worst);
  const glm::vec3 zero = gpu::oneMinusExpOver(glm::vec3(0.0f), 3.5f, glm::vec3(1.0f));
  for (int c = 0; c < 3; ++c) CHECK(zero[c] == 3.5f);
}
