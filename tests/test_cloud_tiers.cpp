// The cloud tiers (render.cloudTier; sky_core/pattern.h's cloudTierSettings) and auto's choice
// among them (sky_core/auto_tier.h): the style field, what each tier marches, each tier against
// the top tier (full) on the presets and on seeded random layers, and auto against what it
// promises.
#include <doctest/doctest.h>
#include <stdexcept>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "sky_core/auto_tier.h"
#include "sky_core/evaluator.h"
#include "sky_core/pattern.h"
#include "sky_core/sky_params.h"
#include "sky_core/style_json.h"
#include "test_support.h"

using namespace sky;
using test::luminance;

namespace {

using sky::test::preset;

struct TierError {
  double rms = 0.0;
  double p99 = 0.0;
  double meanRatio = 1.0;  // mean luminance over the directions, tier / full
};

// A tier's luminance error against full over `count` directions through the layer (the
// oneil atmosphere: the clouds' error barely depends on it), as auto and the bench measure it.
TierError errorAgainstFull(const Style& style, CloudTier tier, int count) {
  Style s = style;
  s.sun.disk.visible = false;
  const std::vector<glm::dvec3> dirs = cloudProbeDirections(s, count);
  REQUIRE(int(dirs.size()) == count);
  s.render.cloudTier = CloudTier::Full;
  const SkyEvaluator full(s, ModelTier::ONeil);
  s.render.cloudTier = tier;
  const SkyEvaluator other(s, ModelTier::ONeil);
  std::vector<double> yf, yo;
  double mean = 0.0;
  for (const glm::dvec3& d : dirs) {
    yf.push_back(luminance(full.radiance(d)));
    yo.push_back(luminance(other.radiance(d)));
    mean += yf.back() / double(dirs.size());
  }
  std::vector<double> e;
  double sum = 0.0, meanOther = 0.0;
  for (double y : yo) meanOther += y / double(dirs.size());
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    e.push_back(std::abs(yo[i] - yf[i]) / std::max(yf[i], 1e-3 * mean));
    sum += e.back() * e.back();
  }
  std::sort(e.begin(), e.end());
  return {std::sqrt(sum / double(e.size())), e[std::size_t(0.99 * double(e.size() - 1))], meanOther / mean};
}

Style randomLayer(std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  Style s = defaultStyle();
  s.clouds.projection = CloudProjection::Layer;
  s.clouds.type = CloudType(std::uniform_int_distribution<int>(0, 2)(rng));
  s.clouds.coverage = uniform(0.2, 0.9);
  s.clouds.density = uniform(0.5, 4.0);
  s.clouds.complexity = std::uniform_int_distribution<int>(2, 6)(rng);
  s.clouds.scaleDeg = uniform(8.0, 30.0);
  s.clouds.layer = {uniform(0.5, 6.0), uniform(0.3, 3.0)};
  s.clouds.seed = seed;
  s.sun.elevationDeg = uniform(2.0, 70.0);
  s.sun.azimuthDeg = uniform(0.0, 360.0);
  return s;
}

}  // namespace

TEST_CASE("cloud tiers: the style field reads, writes and refuses as the others, and a file without it is balanced") {
  for (CloudTier tier : {CloudTier::Full, CloudTier::Balanced, CloudTier::Fast, CloudTier::Auto}) {
    Style s = defaultStyle();
    s.render.cloudTier = tier;
    const StyleLoadResult r = parseStyle(serializeStyle(s), "tier.json");
    REQUIRE(r.ok());
    CHECK((r.style->render.cloudTier == tier));
    CHECK(styleToJson(s)["render"]["cloudTier"].get<std::string>() == std::string(toString(tier)));
  }
  CHECK((defaultStyle().render.cloudTier == CloudTier::Auto));
  const StyleLoadResult old = parseStyle(R"({"format": "aoas-style", "version": 1, "render": {"model": "lut"}})", "old.json");
  REQUIRE(old.ok());
  CHECK((old.style->render.cloudTier == CloudTier::Balanced));
  const StyleLoadResult bad =
      parseStyle(R"({"format": "aoas-style", "version": 1, "render": {"cloudTier": "ultra"}})", "bad.json");
  REQUIRE_FALSE(bad.ok());
  REQUIRE(bad.errors.size() == 1);
  CHECK(bad.errors.front() ==
        "bad.json: /render/cloudTier: expected one of \"full\", \"balanced\", \"fast\", \"auto\", got \"ultra\"");
}

TEST_CASE("cloud tiers: balanced marches as a style without the key, full twice its steps, fast half of them") {
  Style s = preset("cumulus-afternoon.json");
  const dbl::PatternParams balanced = makePatternParams(s);
  CHECK(balanced.cloudTier == dbl::kCloudTierBalanced);
  CHECK(balanced.cloudStepScale == 1.0);
  CHECK(balanced.cloudShadowSteps == dbl::kCloudShadowSteps);
  s.render.cloudTier = CloudTier::Full;
  const dbl::PatternParams full = makePatternParams(s);
  s.render.cloudTier = CloudTier::Fast;
  const dbl::PatternParams fast = makePatternParams(s);
  CHECK(full.cloudTier == dbl::kCloudTierFull);
  CHECK(fast.cloudTier == dbl::kCloudTierFast);
  // The march's own step count over a path through the layer: twice and half balanced's (the
  // ends of the range scale too), and every tier reads the field at balanced's detail level.
  for (double span : {1.5, 6.0, 40.0}) {
    const double n = dbl::cloudViewStepCountAt(balanced, span, balanced.cloudStepScale);
    CHECK(dbl::cloudViewStepCountAt(full, span, full.cloudStepScale) == doctest::Approx(2.0 * n));
    CHECK(dbl::cloudViewStepCountAt(fast, span, fast.cloudStepScale) == doctest::Approx(0.5 * n));
  }
  const dbl::SkyParams p = makeSkyParams(s, ModelTier::ONeil);
  for (const glm::dvec3& d : {test::azEl(0, 80), test::azEl(90, 12), test::azEl(200, 3)})
    CHECK(dbl::cloudViewDetailLod(p, full, d, {0, 1, 0}) == dbl::cloudViewDetailLod(p, fast, d, {0, 1, 0}));
}

// Bounds: the measured errors (256 directions, oneil atmosphere) with about 1.5x margin. The
// bench (1024 directions, lut) measured balanced 0.4-3.8 % RMS and fast 4.6-18 % below the
// layer (docs/performance.md). From 2 km above the layer (cumulus, sun 45 degrees) balanced
// measured 2.7 % RMS (p99 8.8 %) and fast 13 %: seen from above, the layer's features fade into
// its mean no sooner than from below, so the tiers' grain shows there too.
TEST_CASE("cloud tiers: each tier against full on the cloud presets, sun 45° and 6°, below and above the layer") {
  struct Case {
    const char* preset;
    double sunDeg;
    bool above;
  };
  for (const Case& c : {Case{"cumulus-afternoon.json", 45.0, false}, Case{"overcast.json", 6.0, false},
                        Case{"cirrus-sunset.json", 6.0, false}, Case{"cumulus-afternoon.json", 45.0, true}}) {
    Style s = preset(c.preset);
    s.sun.elevationDeg = c.sunDeg;
    if (c.above) s.viewer.altitudeKm = s.clouds.layer.baseKm + s.clouds.layer.thicknessKm + 2.0;
    const TierError balanced = errorAgainstFull(s, CloudTier::Balanced, 256);
    const TierError fast = errorAgainstFull(s, CloudTier::Fast, 256);
    CAPTURE(c.preset);
    CAPTURE(c.sunDeg);
    CAPTURE(c.above);
    CAPTURE(balanced.rms);
    CAPTURE(fast.rms);
    CHECK(balanced.rms <= (c.above ? 0.045 : 0.06));
    CHECK(balanced.p99 <= (c.above ? 0.15 : 0.25));
    CHECK(fast.rms <= (c.above ? 0.20 : 0.30));
    // The dial is ordered: the cheaper tier is the further from the top.
    CHECK(balanced.rms < fast.rms);
  }
}

// Measured on these six layers (128 directions each): balanced 0.7-9.2 % RMS, fast 6-38 %; the
// mean luminance over the directions moves 0-8.6 % and 1-7 %. The bounds are those with 1.5x
// margin. Most of the RMS is the grain of the longer steps, direction by direction; the mean's
// share is the march's own convergence in its step count.
TEST_CASE("cloud tiers: on seeded random layers balanced stays within 14 % RMS of full and fast within 55 %, in that order") {
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const Style s = randomLayer(seed);
    const TierError balanced = errorAgainstFull(s, CloudTier::Balanced, 128);
    const TierError fast = errorAgainstFull(s, CloudTier::Fast, 128);
    CAPTURE(seed);
    CAPTURE(balanced.rms);
    CAPTURE(fast.rms);
    CHECK(balanced.rms <= 0.14);
    CHECK(std::abs(balanced.meanRatio - 1.0) <= 0.13);
    CHECK(std::abs(fast.meanRatio - 1.0) <= 0.11);
    CHECK(fast.rms <= 0.55);
    CHECK(balanced.rms <= fast.rms);
  }
}

TEST_CASE("cloud tiers: auto picks the cheapest tier within the budget, the evaluator marches it, and it keeps its promise") {
  Style s = preset("cumulus-afternoon.json");
  s.render.cloudTier = CloudTier::Auto;
  s.render.maxErrorPercent = 100.0;
  CHECK((chooseAutoCloudTier(s).tier == CloudTier::Fast));
  s.render.maxErrorPercent = 0.01;
  const CloudAutoChoice strict = chooseAutoCloudTier(s);
  CHECK((strict.tier == CloudTier::Full));
  CHECK(strict.probeDirections == kCloudProbeDirections);
  CHECK(strict.balancedPercent > 0.0);
  CHECK(strict.fastPercent > strict.balancedPercent);
  CHECK(strict.reason.rfind("full: balanced ", 0) == 0);
  // Between: the choice's error on a denser set of directions than auto's probe stays within
  // the budget (with the probe's sampling margin, 1.5x).
  for (double budget : {2.0, 5.0, 20.0}) {
    s.render.maxErrorPercent = budget;
    const CloudAutoChoice c = chooseAutoCloudTier(s);
    CAPTURE(budget);
    CAPTURE(c.reason);
    CHECK(c.measuredErrorPercent <= budget);
    if (c.tier != CloudTier::Full) CHECK(100.0 * errorAgainstFull(s, c.tier, 384).rms <= 1.5 * budget);
    // The evaluator (and through it the GPU's pattern block) marches what auto chose, once the
    // caller has chosen it: an evaluator is never handed an auto tier.
    CHECK_THROWS_AS(SkyEvaluator(s, ModelTier::ONeil), std::invalid_argument);
    const SkyEvaluator e(resolveAutoStyle(s, ModelTier::ONeil));
    REQUIRE(e.floatPattern() != nullptr);
    CHECK(e.floatPattern()->cloudTier == makePatternParams([&] {
                                            Style t = s;
                                            t.render.cloudTier = c.tier;
                                            return t;
                                          }())
                                             .cloudTier);
  }
  // Dome clouds and clear skies: full, at no cost.
  Style dome = preset("sunset-clouds.json");
  dome.clouds.projection = CloudProjection::Dome;
  dome.render.cloudTier = CloudTier::Auto;
  CHECK((chooseAutoCloudTier(dome).tier == CloudTier::Full));
  CHECK(chooseAutoCloudTier(defaultStyle()).reason == "full: the style has no cloud layer");
  CHECK(chooseAutoCloudTier(defaultStyle()).probeDirections == 0);
}

TEST_CASE("cloud tiers: every tier finite and non-negative at the extremes") {
  int checked = 0;
  for (CloudTier tier : {CloudTier::Full, CloudTier::Fast})
    for (double thickness : {0.01, 100.0})
      for (double density : {0.001, 100.0})
        for (double sun : {60.0, -6.0}) {
          Style s = defaultStyle();
          s.clouds.projection = CloudProjection::Layer;
          s.clouds.type = CloudType::Cumulus;
          s.clouds.coverage = 1.0;
          s.clouds.density = density;
          s.clouds.layer = {1.0, thickness};
          s.sun.elevationDeg = sun;
          s.render.cloudTier = tier;
          const SkyEvaluator sky(s, ModelTier::ONeil);
          for (const glm::dvec3& d : {test::azEl(0, 90), test::azEl(0, 0.5), test::azEl(180, 3), test::azEl(0, -90)}) {
            CAPTURE(thickness);
            CAPTURE(density);
            CAPTURE(sun);
            REQUIRE(test::allFiniteNonNegative(sky.radiance(d)));
            ++checked;
          }
        }
  CHECK(checked == 2 * 2 * 2 * 2 * 4);
}
