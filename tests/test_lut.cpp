// The lut tier: its transmittance table against the reference's transmittance, the
// tier against the reference over the sun elevations artists work at, twilight down to -18
// degrees, and "auto".
#include <doctest/doctest.h>
#include <stdexcept>

#include <cmath>
#include <string>
#include <vector>

#include "sky_core/accuracy.h"
#include "sky_core/auto_tier.h"
#include "sky_core/evaluator.h"
#include "sky_core/lut.h"
#include "sky_core/reference.h"
#include "sky_core/sky_params.h"
#include "sky_core/style_json.h"
#include "test_support.h"

namespace {

using namespace sky;
using sky::test::azEl;
using sky::test::preset;
using sky::test::sunAt;

// Skies of different kinds: Earth, Mars, a non-photoreal hue, a thin tall atmosphere on a small
// planet.
std::vector<std::pair<std::string, Style>> accuracySkies() {
  Style small = defaultStyle();
  small.atmosphere.planetRadiusKm = 600.0;
  small.atmosphere.atmosphereHeightKm = 120.0;
  small.atmosphere.rayleighScaleHeightKm = 20.0;
  small.atmosphere.mieScaleHeightKm = 3.0;
  Style mars = preset("mars-sunset.json");
  mars.atmosphere.multipleScattering = 0.0;  // these skies measure single scattering
  return {{"earth", defaultStyle()},
          {"mars", mars},
          {"green hue", preset("green-sky.json")},
          {"small planet, tall thin atmosphere", small}};
}

}  // namespace

TEST_CASE("lut table: texel centres and rays round-trip through Bruneton's parameterisation") {
  for (const auto& entry : accuracySkies()) {
    const auto& name = entry.first;  // not a structured binding: clang 14 cannot CAPTURE one
    const auto& style = entry.second;
    CAPTURE(name);
    const dbl::SkyParams p = makeSkyParams(style, ModelTier::Lut);
    double worst = 0;
    for (int y = 0; y < p.transmittanceHeight; ++y)
      for (int x = 0; x < p.transmittanceWidth; x += 5) {
        const glm::dvec2 uv((x + 0.5) / p.transmittanceWidth, (y + 0.5) / p.transmittanceHeight);
        const glm::dvec2 ray = dbl::transmittanceTableRay(p, uv);
        CHECK(ray.x >= 0.0);
        CHECK(ray.x <= p.atmosphereHeight);
        // Every ray of the table reaches the top without meeting the ground.
        CHECK_FALSE(dbl::rayHitsGround(p.planetRadius, ray.x, ray.y + 1e-12));
        worst = std::max(worst, glm::length(dbl::transmittanceTableUv(p, ray.x, ray.y) - uv));
      }
    CHECK(worst < 1e-9);
  }
}

// Measured here (Earth, 256 x 64, the Gauss-Legendre bake): 0.01 % at the zenith, <= 0.10 % for
// the sun >= 5 degrees, 0.16 % at 2, 0.86 % with the sun on the horizon (the table's steepest
// corner: its interpolation floor; 32 warped midpoints were 0.16 %, 0.19 % and 0.62 %).
TEST_CASE("lut table: the sun's transmittance within 0.2 % of the reference above 5 degrees, 0.3 % at 2, 1 % grazing") {
  const Style style = defaultStyle();
  const dbl::SkyParams p = makeSkyParams(style, ModelTier::Lut);
  const gpu::SkyParams f = toFloat(p);
  const TransmittanceTable table = bakeTransmittanceTable(f);
  const TransmittanceTableScope scope(&table);
  for (const auto& limit : {std::pair{90.0, 0.002}, {30.0, 0.002}, {10.0, 0.002}, {5.0, 0.002}, {2.0, 0.003},
                            {1.0, 0.005}, {0.0, 0.01}}) {
    const double elevation = limit.first, bound = limit.second;  // not a structured binding: clang 14 cannot CAPTURE one
    CAPTURE(elevation);
    double worst = 0;
    for (double h : {0.0, 0.5, 2.0, 8.0, 20.0, 40.0}) {
      const double mu = std::sin(elevation * 3.14159265358979323846 / 180.0);
      const glm::dvec3 ref = referenceSunTransmittance(p, h, mu, ReferenceOptions{});
      const glm::vec3 lut = gpu::lutSunTransmittance(f, float(h), float(mu));
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(lut[c] - ref[c]) / std::max(ref[c], 1e-6));
    }
    MESSAGE("transmittance table vs reference, sun " << elevation << " degrees: worst " << worst);
    CHECK(worst <= bound);
  }
}

TEST_CASE("lut table: every texel finite and in [0, 1] at the extremes, and no atmosphere transmits everything") {
  std::vector<Style> extremes;
  Style s = defaultStyle();
  s.scattering.rayleighPerKm = {0, 0, 0};
  s.scattering.miePerKm = {0, 0, 0};
  s.scattering.mieAbsorptionPerKm = {0, 0, 0};
  s.atmosphere.ozone.enabled = false;
  extremes.push_back(s);  // zero extinction: the table is exactly 1
  s = defaultStyle();
  s.scattering.rayleighPerKm = {10, 10, 10};
  s.scattering.miePerKm = {10, 10, 10};
  extremes.push_back(s);  // absurdly dense
  s = defaultStyle();
  s.atmosphere.planetRadiusKm = 1e6;
  s.atmosphere.atmosphereHeightKm = 1e-3;
  extremes.push_back(s);  // a huge planet with a skin of air
  s = defaultStyle();
  s.atmosphere.planetRadiusKm = 1e-3;
  s.atmosphere.atmosphereHeightKm = 1e5;
  extremes.push_back(s);  // a speck inside a vast atmosphere
  for (size_t i = 0; i < extremes.size(); ++i) {
    CAPTURE(i);
    const TransmittanceTable t = bakeTransmittanceTable(toFloat(makeSkyParams(extremes[i], ModelTier::Lut)));
    int bad = 0;
    for (const glm::vec3& v : t.texels)
      for (int c = 0; c < 3; ++c) bad += !(std::isfinite(v[c]) && v[c] >= 0.0f && v[c] <= 1.0f);
    CHECK(bad == 0);
    if (i == 0)
      for (const glm::vec3& v : t.texels) REQUIRE(v == glm::vec3(1.0f));
  }
}

// lut's budget: <= 0.5 % RMS and <= 2 % p99 above 5 degrees and in the +-5 degree band,
// for the sun at 90, 30, 10, 4, 1, 0, -2 and -6 degrees, on four kinds of sky, both as renders
// and exports run lut (from its view table) and integrating each direction. The reference runs
// on few directions (it is slow): 48 over the sky, 48 in the band.
TEST_CASE("lut tier: within 0.5 % RMS and 2 % p99 of the reference from noon to -6 degrees, four skies") {
  const std::vector<glm::dvec3> sky = skyDirections(48), band = horizonBandDirections(16, 3);
  double worst[2][3] = {{0, 0, 0}, {0, 0, 0}};  // [per direction, table][sky RMS, band RMS, p99]
  for (const auto& [name, base] : accuracySkies()) {
    for (double elevation : {90.0, 30.0, 10.0, 4.0, 1.0, 0.0, -2.0, -6.0}) {
      const Style style = sunAt(base, elevation);
      const SkyEvaluator ref(style, EvaluatorOptions{.tier = ModelTier::Reference, .reference = sky::test::fastReference()});
      const glm::dvec3 sun = ref.params().sunDirection;
      const auto refSky = evaluateAll(ref, sky), refBand = evaluateAll(ref, band);
      for (int path = 0; path < 2; ++path) {
        const std::string label = name + ", sun " + std::to_string(int(elevation)) + (path ? ", view table" : "");
        CAPTURE(label);
        SkyEvaluator lut(style, ModelTier::Lut);
        if (path == 1) lut.enableViewTable();
        REQUIRE((lut.viewTable() != nullptr) == (path == 1));
        const ErrorStats es = relativeErrors(evaluateAll(lut, sky), refSky, sky, sun, 0.0);
        const ErrorStats eb = relativeErrors(evaluateAll(lut, band), refBand, band, sun, 0.0);
        CAPTURE(es.rms);
        CAPTURE(es.p99);
        CAPTURE(eb.rms);
        CAPTURE(eb.p99);
        CHECK(es.rms <= 0.005);
        CHECK(eb.rms <= 0.005);
        CHECK(es.p99 <= 0.02);
        CHECK(eb.p99 <= 0.02);
        worst[path][0] = std::max(worst[path][0], es.rms);
        worst[path][1] = std::max(worst[path][1], eb.rms);
        worst[path][2] = std::max({worst[path][2], es.p99, eb.p99});
      }
    }
  }
  for (int path = 0; path < 2; ++path)
    MESSAGE("lut " << std::string(path ? "from its view table" : "per direction") << " vs reference: worst RMS "
                   << 100 * worst[path][0] << " % (sky), " << 100 * worst[path][1] << " % (band); worst p99 "
                   << 100 * worst[path][2] << " %");
}

// Civil, nautical and astronomical twilight: the sun from 0 down to -18 degrees. The sky stays
// finite and darkens monotonically; with the sun 18 degrees down the planet's shadow covers
// the whole atmosphere (Earth's top is 60 km; the shadow stands 330 km high), so the sky is
// black: night.
TEST_CASE("twilight: down to -18 degrees the sky darkens monotonically, and below it, night") {
  const std::vector<glm::dvec3> dirs = {azEl(0, 90), azEl(0, 5), azEl(90, 5), azEl(180, 5), azEl(0, 30)};
  for (ModelTier tier : {ModelTier::Lut, ModelTier::Integrated}) {
    const std::string tierName = toString(tier);
    CAPTURE(tierName);
    std::vector<double> previous(dirs.size(), 1e300);
    for (double elevation = 0.0; elevation >= -20.0; elevation -= 0.5) {
      CAPTURE(elevation);
      Style style = sunAt(defaultStyle(), elevation);
      const SkyEvaluator sky(style, tier);
      for (size_t i = 0; i < dirs.size(); ++i) {
        const glm::dvec3 L = sky.radiance(dirs[i]);
        REQUIRE(sky::test::allFiniteNonNegative(L));
        const double y = sky::test::luminance(L);
        CHECK(y <= previous[i] * (1.0 + 1e-6));
        previous[i] = y;
        if (elevation <= -18.0) CHECK(y == 0.0);
      }
    }
  }
}

TEST_CASE("auto: oneil when the budget allows it, lut at 1 %, lut at the proxy's samples below every prediction") {
  Style style = defaultStyle();
  CHECK((style.render.model == ModelTier::Auto));
  CHECK(style.render.maxErrorPercent == 1.0);
  style.render.maxErrorPercent = 1.0;
  AutoChoice c = chooseAutoTier(style);
  CHECK((c.tier == ModelTier::Lut));
  CHECK(c.viewSamples == kLutFastSamples);
  CHECK(c.oneilPredictedPercent > 1.0);
  style.render.maxErrorPercent = 100.0;
  c = chooseAutoTier(style);
  CHECK((c.tier == ModelTier::ONeil));
  style.render.maxErrorPercent = 0.1;  // below the proxy's own bound: the most exact candidate
  c = chooseAutoTier(style);
  CHECK((c.tier == ModelTier::Lut));
  CHECK(c.viewSamples == kProxySamples);
  // The evaluator takes the choice, samples included, once it is made: never an auto tier.
  CHECK_THROWS_AS(SkyEvaluator{style}, std::invalid_argument);
  const SkyEvaluator e(resolveAutoStyle(style));
  CHECK((e.tier() == ModelTier::Lut));
  CHECK(e.params().viewSamples == kProxySamples);
  CHECK(e.transmittanceTable() != nullptr);
}

// What "auto" predicts for oneil tracks what oneil really does: the prediction is its
// disagreement with lut, and lut is within its bound of the reference.
TEST_CASE("auto: the predicted oneil error is within lut's bound of oneil's measured error") {
  // Measured on denser sets than the probe's own (as the bench measures).
  const std::vector<glm::dvec3> sky = skyDirections(64), band = horizonBandDirections(24, 7);
  for (double elevation : {60.0, 10.0, 2.0}) {
    CAPTURE(elevation);
    const Style style = sunAt(defaultStyle(), elevation);
    const SkyEvaluator oneil(style, ModelTier::ONeil);
    const SkyEvaluator ref(style, EvaluatorOptions{.tier = ModelTier::Reference, .reference = sky::test::fastReference()});
    const glm::dvec3 sun = ref.params().sunDirection;
    const double measured =
        100.0 * std::max(relativeErrors(evaluateAll(oneil, sky), evaluateAll(ref, sky), sky, sun, 0.0).rms,
                         relativeErrors(evaluateAll(oneil, band), evaluateAll(ref, band), band, sun, 0.0).rms);
    const double predicted = chooseAutoTier(style).oneilPredictedPercent;
    CAPTURE(measured);
    CAPTURE(predicted);
    CHECK(predicted >= measured);  // a bound, not a guess
    CHECK(predicted <= measured + 2.0 * kLutBoundPercent + 0.15 * measured);  // and a useful one
  }
}

TEST_CASE("style: a file without render.model stays oneil, and auto and lut round-trip with their settings") {
  const std::string v1 = R"({"format": "aoas-style", "version": 1, "name": "old"})";
  const StyleLoadResult old = parseStyle(v1, "old.json");
  REQUIRE(old.ok());
  CHECK((old.style->render.model == ModelTier::ONeil));
  for (ModelTier tier : {ModelTier::Auto, ModelTier::Lut}) {
    Style s = defaultStyle();
    s.render.model = tier;
    s.render.maxErrorPercent = 0.25;
    s.render.transmittanceWidth = 128;
    s.render.transmittanceHeight = 32;
    const StyleLoadResult back = parseStyle(serializeStyle(s), "back.json");
    REQUIRE(back.ok());
    CHECK((back.style->render.model == tier));
    CHECK(back.style->render.maxErrorPercent == 0.25);
    CHECK(back.style->render.transmittanceWidth == 128);
    CHECK(back.style->render.transmittanceHeight == 32);
  }
}

// Clouds are lit by the tier's own sun transmittance: lut's, not oneil's (a third tier that fell
// into oneil's branch was 54 % off on this preset's dome clouds; measured now 0.17 %).
TEST_CASE("lut tier: sunset clouds lit through lut's own transmittance, within 1 % RMS of the reference") {
  Style style = preset("sunset-clouds.json");
  style.clouds.projection = CloudProjection::Dome;  // the dome's lighting reads the tier's transmittance
  style.sun.disk.visible = false;
  const std::vector<glm::dvec3> sky = skyDirections(48);
  const SkyEvaluator lut(style, ModelTier::Lut);
  const SkyEvaluator ref(style, EvaluatorOptions{.tier = ModelTier::Reference, .reference = sky::test::fastReference()});
  const ErrorStats e = relativeErrors(evaluateAll(lut, sky), evaluateAll(ref, sky), sky, ref.params().sunDirection, 0.0);
  CAPTURE(e.rms);
  CHECK(e.rms <= 0.01);
}
