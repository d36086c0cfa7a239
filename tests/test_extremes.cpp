// Every extreme, every tier. Each case checks what physics expects, not
// only that the numbers are finite.
#include <doctest/doctest.h>

#include "test_support.h"

using namespace sky;
using test::allFiniteNonNegative;
using test::azEl;
using test::luminance;

namespace {
constexpr double kRadToDeg = 57.29577951308232;

// A spread of directions over the whole sphere, including the exact horizon and nadir.
std::vector<glm::dvec3> sphereProbe() {
  std::vector<glm::dvec3> d;
  for (double el : {-90.0, -30.0, -1.0, -0.01, 0.0, 0.01, 1.0, 10.0, 45.0, 90.0})
    for (double az : {0.0, 90.0, 180.0}) d.push_back(azEl(az, el));
  return d;
}

void checkAllFinite(const SkyEvaluator& sky) {
  for (const auto& d : sphereProbe()) {
    CAPTURE(d.x);
    CAPTURE(d.y);
    CAPTURE(d.z);
    CHECK(allFiniteNonNegative(sky.radiance(d)));
  }
}
}  // namespace

TEST_CASE("sun at the zenith: symmetric in azimuth, disk overhead") {
  for (ModelTier tier : test::kAllTiers) {
    CAPTURE(toString(tier));
    Style s;
    s.sun.elevationDeg = 90.0;
    SkyEvaluator sky = test::makeSky(s, tier);
    checkAllFinite(sky);
    const glm::dvec3 a = sky.radiance(azEl(0, 30)), b = sky.radiance(azEl(137, 30));
    CHECK(test::maxRelativeDifference(a, b, 1e-9) < 1e-4);
    CHECK(luminance(sky.radiance({0, 1, 0})) > 100.0 * luminance(a));
  }
}

TEST_CASE("sun exactly on the horizon: finite, and the horizon towards it is red") {
  for (ModelTier tier : test::kAllTiers) {
    CAPTURE(toString(tier));
    Style s;
    s.sun.elevationDeg = 0.0;
    SkyEvaluator sky = test::makeSky(s, tier);
    checkAllFinite(sky);
    const glm::dvec3 h = sky.radiance(azEl(0, 0.5));
    CHECK(h.x > 2.0 * h.z);
    CHECK(luminance(h) > 0.0);
  }
}

TEST_CASE("view exactly at the horizon and just below it: no 0/0, continuous sky from altitude") {
  for (ModelTier tier : test::kAllTiers) {
    CAPTURE(toString(tier));
    Style s;
    SkyEvaluator sky = test::makeSky(s, tier);
    const glm::dvec3 at = sky.radiance(azEl(90, 0.0));
    CHECK(allFiniteNonNegative(at));
    CHECK(luminance(at) > 0.0);
    // From 1 km up the sky goes on below 0° down to the dip angle -sqrt(2h/R) (~1.0°).
    s.viewer.altitudeKm = 1.0;
    SkyEvaluator high = test::makeSky(s, tier);
    const double R = high.params().model == dbl::kModelOneil ? 40.0 * s.atmosphere.atmosphereHeightKm
                                                            : s.atmosphere.planetRadiusKm;
    const double dipDeg = std::asin(dbl::horizonCosine(R, 1.0)) * kRadToDeg;
    CHECK(dipDeg == doctest::Approx(-std::sqrt(2.0 / R) * kRadToDeg).epsilon(0.01));
    const dbl::SkyParams& p = high.params();
    const glm::dvec3 above = azEl(90, 0.5 * dipDeg), below = azEl(90, 1.5 * dipDeg);
    const TransmittanceTableScope tables = high.tablesInScope();
    CHECK_FALSE(dbl::skySample(p, 1.0, above.y, p.sunDirection.y, glm::dot(above, p.sunDirection)).hitsGround);
    CHECK(dbl::skySample(p, 1.0, below.y, p.sunDirection.y, glm::dot(below, p.sunDirection)).hitsGround);
    // Below the dip the sky meets the lit ground; far away the ground is hazed towards the sky.
    CHECK(allFiniteNonNegative(high.radiance(below)));
    CHECK(luminance(high.radiance(azEl(90, 0.5 * dipDeg))) > 0.0);
  }
}

TEST_CASE("below the horizon: each ground mode, straight down, never black by accident") {
  for (ModelTier tier : test::kAllTiers) {
    CAPTURE(toString(tier));
    Style s;
    s.sun.elevationDeg = 40.0;
    s.ground.color = {0.3, 0.2, 0.1};
    s.ground.mode = GroundMode::Lit;
    SkyEvaluator lit = test::makeSky(s, tier);
    const glm::dvec3 down = lit.radiance({0, -1, 0});
    // Lit ground from 0 m: albedo/pi * (E T_sun cos + ambient), with no atmosphere between.
    const dbl::SkyParams& p = lit.params();
    const double E = s.sun.intensity;
    CHECK(down.x > 0.3 / 3.14159 * E * 0.5 * std::sin(40.0 / kRadToDeg));
    CHECK(down.x > down.y);
    CHECK(down.y > down.z);
    CHECK(down.x < 0.3 / 3.14159 * (E + p.groundAmbient.x) * 1.0001);
    checkAllFinite(lit);

    s.ground.mode = GroundMode::Horizon;
    SkyEvaluator horizon = test::makeSky(s, tier);
    checkAllFinite(horizon);
    // The horizon continued: the ground at an azimuth equals the sky just above the horizon there.
    const glm::dvec3 g = horizon.radiance(azEl(70, -20)), hz = horizon.radiance(azEl(70, 0.01));
    CHECK(test::maxRelativeDifference(g, hz) < 0.02);

    s.ground.mode = GroundMode::Color;
    SkyEvaluator flat = test::makeSky(s, tier);
    const glm::dvec3 c = flat.radiance(azEl(10, -45));
    CHECK(c.x == doctest::Approx(0.3 * E / 3.14159265358979323846).epsilon(1e-5));
    CHECK(c.z == doctest::Approx(0.1 * E / 3.14159265358979323846).epsilon(1e-5));
    // Even with the sun set, the flat and horizon modes are not black.
    s.sun.elevationDeg = -3.0;
    CHECK(luminance(test::makeSky(s, tier).radiance({0, -1, 0})) > 0.0);
  }
}

TEST_CASE("looking into the sun with g = +-0.99 and g = +-1 (clamped): a finite peak") {
  for (ModelTier tier : test::kAllTiers) {
    for (double g : {0.99, -0.99, 1.0, -1.0}) {
      CAPTURE(toString(tier));
      CAPTURE(g);
      Style s;
      s.scattering.mieAnisotropy = g;
      s.sun.disk.visible = false;
      SkyEvaluator sky = test::makeSky(s, tier);
      const glm::dvec3 peak = sky.radiance(sky.params().sunDirection);
      CHECK(allFiniteNonNegative(peak));
      const glm::dvec3 side = sky.radiance(azEl(90, 30));
      if (g > 0) CHECK(luminance(peak) > 10.0 * luminance(side));  // a forward lobe
      checkAllFinite(sky);
    }
  }
}

TEST_CASE("all scattering 0: the sky is exactly black, with no NaN line at the horizon") {
  for (ModelTier tier : test::kAllTiers) {
    CAPTURE(toString(tier));
    Style s;
    s.scattering.rayleighPerKm = {0, 0, 0};
    s.scattering.miePerKm = {0, 0, 0};
    s.scattering.mieAbsorptionPerKm = {0, 0, 0};
    s.atmosphere.ozone.enabled = false;
    s.sun.disk.visible = false;
    SkyEvaluator sky = test::makeSky(s, tier);
    for (double el : {90.0, 30.0, 1.0, 0.001, 0.0}) {
      for (double az : {0.0, 90.0, 180.0}) {
        const glm::dvec3 L = sky.radiance(azEl(az, el));
        CHECK(L.x == 0.0);
        CHECK(L.y == 0.0);
        CHECK(L.z == 0.0);
      }
    }
    // The sun disk then shines unattenuated: transmittance exactly 1.
    s.sun.disk.visible = true;
    SkyEvaluator withDisk = test::makeSky(s, tier);
    CHECK(withDisk.radiance(withDisk.params().sunDirection).y ==
          doctest::Approx(s.sun.intensity * s.sun.disk.intensity).epsilon(1e-5));
  }
}

TEST_CASE("scattering x1e4 stays bounded: no more than the sun, scattered once, can give") {
  for (ModelTier tier : test::kAllTiers) {
    CAPTURE(toString(tier));
    Style s;
    for (auto* c : {&s.scattering.rayleighPerKm, &s.scattering.miePerKm, &s.scattering.mieAbsorptionPerKm})
      for (double& v : *c) v *= 1e4;
    SkyEvaluator sky = test::makeSky(s, tier);
    // Single scattering with albedo <= 1 is bounded by E times the largest phase value.
    const double bound = s.sun.intensity * (dbl::rayleighPhase(1.0) + dbl::cornetteShanksPhase(0.8, 1.0));
    for (const auto& d : sphereProbe()) {
      const glm::dvec3 L = sky.radiance(d);
      CHECK(allFiniteNonNegative(L));
      CHECK(L.x < bound);
    }
  }
}

TEST_CASE("viewer at the top of the atmosphere +- epsilon and in space") {
  for (ModelTier tier : test::kAllTiers) {
    CAPTURE(toString(tier));
    for (double h : {59.999, 60.0, 60.001, 400.0, 1e5}) {
      CAPTURE(h);
      Style s;
      s.viewer.altitudeKm = h;
      s.sun.disk.visible = false;
      SkyEvaluator sky = test::makeSky(s, tier);
      checkAllFinite(sky);
      // Looking up from the top or from space: (almost) no air above, (almost) black.
      CHECK(luminance(sky.radiance({0, 1, 0})) < 1e-3);
      // Looking straight down at the lit planet through the whole atmosphere: bright.
      CHECK(luminance(sky.radiance({0, -1, 0})) > 0.1);
    }
  }
}

TEST_CASE("0, 1 and 1024 samples: clamped to [1, 1024], finite, 1024 close to the reference") {
  Style s;
  s.sun.elevationDeg = 15.0;
  SkyEvaluator ref = test::makeSky(s, ModelTier::Reference);
  for (ModelTier tier : test::kFastTiers) {
    for (int n : {0, 1, 1024, 5000}) {
      CAPTURE(toString(tier));
      CAPTURE(n);
      Style t = s;
      t.render.model = tier;
      t.render.viewSamples = n;
      t.render.lightSamples = n;
      SkyEvaluator sky(t);
      CHECK(sky.params().viewSamples == std::clamp(n, 1, 1024));
      checkAllFinite(sky);
      if (tier == ModelTier::Integrated && n >= 1024) {
        for (const auto& d : {azEl(0, 45), azEl(90, 2)})
          CHECK(test::maxRelativeDifference(sky.radiance(d), ref.radiance(d)) < 1e-3);
      }
    }
  }
}
