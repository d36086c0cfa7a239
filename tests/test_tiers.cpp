// Accuracy of the tiers against the reference, and physical property checks.
#include <doctest/doctest.h>

#include "sky_core/accuracy.h"
#include "test_support.h"

using namespace sky;
using test::azEl;
using test::luminance;

namespace {
Style withSamples(Style s, ModelTier tier, int view, int light) {
  s.render.model = tier;
  s.render.viewSamples = view;
  s.render.lightSamples = light;
  return s;
}

// Directions a test can afford the reference on: a coarse sky lattice plus the horizon.
std::vector<glm::dvec3> probeDirections() {
  std::vector<glm::dvec3> d = skyDirections(24);
  for (double az : {0.0, 60.0, 120.0, 180.0, 270.0})
    for (double el : {0.5, 2.0, 5.0}) d.push_back(azEl(az, el));
  return d;
}

ErrorStats errorAgainst(const Style& s, const std::vector<glm::dvec3>& dirs, const std::vector<glm::dvec3>& ref) {
  SkyEvaluator sky(s);
  return relativeErrors(evaluateAll(sky, dirs), ref, dirs, sky.params().sunDirection, sky.params().sunAngularRadius);
}
}  // namespace

TEST_CASE("the reference is converged to 1e-5 relative (doubling its segments changes < 1e-6)") {
  for (double sunEl : {30.0, 2.0, -3.0}) {
    Style s;
    s.sun.elevationDeg = sunEl;
    SkyEvaluator ref(s, ModelTier::Reference);
    ReferenceOptions doubled{128, 32};
    SkyEvaluator ref2(s, EvaluatorOptions{.tier = ModelTier::Reference, .reference = doubled});
    SkyEvaluator fast(s, EvaluatorOptions{.tier = ModelTier::Reference, .reference = test::fastReference()});
    for (const glm::dvec3& d : {azEl(0, 90), azEl(0, 0.3), azEl(40, 3), azEl(180, 10)}) {
      CAPTURE(sunEl);
      const glm::dvec3 a = ref.radiance(d), b = ref2.radiance(d);
      CHECK(test::maxRelativeDifference(a, b, 1e-12) < 1e-6);
      // The cheaper options the property tests use are converged too.
      CHECK(test::maxRelativeDifference(fast.radiance(d), b, 1e-12) < 1e-5);
    }
  }
}

TEST_CASE("integrated converges to the reference as samples grow and its defaults stay under 1% RMS") {
  const auto dirs = probeDirections();
  for (double sunEl : {45.0, 4.0}) {
    Style s;
    s.sun.elevationDeg = sunEl;
    const auto ref = evaluateAll(SkyEvaluator(s, ModelTier::Reference), dirs);
    const ErrorStats coarse = errorAgainst(withSamples(s, ModelTier::Integrated, 8, 4), dirs, ref);
    const ErrorStats medium = errorAgainst(withSamples(s, ModelTier::Integrated, 32, 12), dirs, ref);
    const ErrorStats fine = errorAgainst(withSamples(s, ModelTier::Integrated, 128, 48), dirs, ref);
    Style defaults = s;
    defaults.render.model = ModelTier::Integrated;
    const ErrorStats atDefaults = errorAgainst(defaults, dirs, ref);
    CAPTURE(sunEl);
    CHECK(coarse.rms > medium.rms);
    CHECK(medium.rms > fine.rms);
    CHECK(fine.rms < 5e-4);      // float rounding and the last samples
    CHECK(atDefaults.rms < 0.01);
    CHECK(atDefaults.max < 0.03);
  }
}

TEST_CASE("O'Neil matches the reference inside the domain his fit was made for") {
  // Planet 40 T, top 41 T, one scale height T/4 for Rayleigh and Mie, no ozone: the only
  // differences left are the fit itself (a few %) and 5 warped midpoint samples
  // (measured: 1.9% RMS at 5 samples, 1.2% at 32).
  Style s;
  s.atmosphere.atmosphereHeightKm = 60.0;
  s.atmosphere.planetRadiusKm = 2400.0;
  s.atmosphere.rayleighScaleHeightKm = 15.0;
  s.atmosphere.mieScaleHeightKm = 15.0;
  s.atmosphere.ozone.enabled = false;
  s.sun.elevationDeg = 40.0;
  std::vector<glm::dvec3> dirs = skyDirections(24);
  const auto ref = evaluateAll(SkyEvaluator(s, ModelTier::Reference), dirs);
  const ErrorStats e5 = errorAgainst(withSamples(s, ModelTier::ONeil, 5, 1), dirs, ref);
  const ErrorStats e32 = errorAgainst(withSamples(s, ModelTier::ONeil, 32, 1), dirs, ref);
  CHECK(e5.rms < 0.05);
  CHECK(e32.rms < 0.03);
  // Outside it (Earth proportions) it is measurably worse: the trade the bench reports.
  Style earth;
  earth.sun.elevationDeg = 40.0;
  const auto refEarth = evaluateAll(SkyEvaluator(earth, ModelTier::Reference), dirs);
  const ErrorStats eEarth = errorAgainst(withSamples(earth, ModelTier::ONeil, 5, 1), dirs, refEarth);
  CHECK(eEarth.rms > e5.rms);
  CHECK(eEarth.rms < 0.25);
}

TEST_CASE("symmetry about the sun's vertical plane, every tier") {
  for (ModelTier tier : test::kAllTiers) {
    Style s;
    s.sun.azimuthDeg = 30.0;
    s.sun.elevationDeg = 20.0;
    SkyEvaluator sky = test::makeSky(s, tier);
    for (double offset : {10.0, 45.0, 120.0}) {
      for (double el : {1.0, 15.0, 60.0}) {
        CAPTURE(toString(tier));
        const glm::dvec3 a = sky.radiance(azEl(30.0 + offset, el));
        const glm::dvec3 b = sky.radiance(azEl(30.0 - offset, el));
        CHECK(test::maxRelativeDifference(a, b, 1e-9) < 1e-4);  // float rounding of the two directions
      }
    }
  }
}

TEST_CASE("the horizon reddens as the sun sets, a high sun has a horizon brighter than the zenith") {
  for (ModelTier tier : test::kAllTiers) {
    CAPTURE(toString(tier));
    double lastRedOverBlue = 0.0;
    for (double sunEl : {60.0, 30.0, 10.0, 3.0, 0.0}) {
      Style s;
      s.sun.elevationDeg = sunEl;
      SkyEvaluator sky = test::makeSky(s, tier);
      const glm::dvec3 horizon = sky.radiance(azEl(0.0, 1.0));  // towards the sun
      const double redOverBlue = horizon.x / horizon.z;
      CAPTURE(sunEl);
      CHECK(redOverBlue > lastRedOverBlue);
      lastRedOverBlue = redOverBlue;
      if (sunEl == 0.0) CHECK(horizon.x > horizon.z);  // a sun on the horizon gives a red horizon
      if (sunEl == 60.0) {
        CHECK(luminance(sky.radiance(azEl(180.0, 1.0))) > luminance(sky.radiance(azEl(0.0, 90.0))));
        CHECK(sky.radiance(azEl(0.0, 90.0)).z > sky.radiance(azEl(0.0, 90.0)).x);  // a blue zenith
      }
    }
  }
}

TEST_CASE("the sky darkens monotonically as the sun sets, down to a sun straight below") {
  for (ModelTier tier : test::kAllTiers) {
    CAPTURE(toString(tier));
    double last = 1e30;
    // sun cosines 1 ... -1, including the extremes' set -0.05, -0.3, -1.
    for (double mu_s : {1.0, 0.5, 0.2, 0.05, 0.0, -0.02, -0.05, -0.1, -0.3, -1.0}) {
      Style s;
      s.sun.elevationDeg = std::asin(mu_s) * 180.0 / 3.14159265358979323846;
      SkyEvaluator sky = test::makeSky(s, tier);
      const glm::dvec3 z = sky.radiance(azEl(90.0, 85.0));  // near the zenith, off the disk
      const glm::dvec3 away = sky.radiance(azEl(180.0, 20.0));
      CAPTURE(mu_s);
      CHECK(test::allFiniteNonNegative(z));
      CHECK(test::allFiniteNonNegative(away));
      CHECK(luminance(z) <= last);
      last = luminance(z);
      if (mu_s == -1.0) CHECK(luminance(z) == 0.0);  // the whole visible sky is in the planet's shadow
    }
  }
}

TEST_CASE("the sun disk: seen through the atmosphere, limb-darkened, hidden below the horizon") {
  for (ModelTier tier : test::kAllTiers) {
    CAPTURE(toString(tier));
    Style s;
    s.sun.elevationDeg = 20.0;
    s.sun.disk.limbDarkening = 0.6;
    SkyEvaluator sky = test::makeSky(s, tier);
    const glm::dvec3 sunDir = sky.params().sunDirection;
    const glm::dvec3 centre = sky.radiance(sunDir);
    const double alpha = sky.params().sunAngularRadius;
    // Disk radiance = E * intensity * T(view) * limb: a red-shifted, much brighter centre.
    CHECK(centre.x > 100.0 * sky.radiance(azEl(0.0, 20.0 + 3.0 * alpha * 57.29577951308232)).x);
    CHECK(centre.x > centre.z);
    // Limb darkening: at 0.8 of the radius the disk is dimmer by 1 - u (1 - sqrt(1 - 0.64)).
    const glm::dvec3 nearLimb = sky.radiance(azEl(0.0, 20.0 + 0.8 * alpha * 57.29577951308232));
    CHECK(nearLimb.y / centre.y == doctest::Approx(1.0 - 0.6 * (1.0 - 0.6)).epsilon(0.02));
    // Invisible disk: the centre is just sky.
    s.sun.disk.visible = false;
    SkyEvaluator noDisk = test::makeSky(s, tier);
    CHECK(noDisk.radiance(sunDir).y < 0.01 * centre.y);
    // A sun below the horizon is not seen through the ground.
    s.sun.disk.visible = true;
    s.sun.elevationDeg = -1.0;
    SkyEvaluator set = test::makeSky(s, tier);
    CHECK(set.radiance(set.params().sunDirection).y < 1.0);
  }
}
