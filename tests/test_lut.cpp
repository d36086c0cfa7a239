// The lut tier: its transmittance table against the reference's transmittance, the
// tier against the reference over the sun elevations artists work at, twilight down to -18
// degrees, and "auto".
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sky_core/accuracy.h"
#include "sky_core/auto_tier.h"
#include "sky_core/evaluator.h"
#include "sky_core/lut.h"
#include "sky_core/path_tracer.h"
#include "sky_core/reference.h"
#include "sky_core/sky_params.h"
#include "sky_core/style_json.h"
#include "test_support.h"

namespace {

using namespace sky;
using sky::test::azEl;

Style sunAt(const Style& base, double elevationDeg) {
  Style s = base;
  s.sun.elevationDeg = elevationDeg;
  s.sun.disk.visible = false;
  return s;
}

Style preset(const std::string& name) {
  StyleLoadResult r = loadStyleFile(std::string(AOAS_SOURCE_DIR) + "/styles/" + name);
  REQUIRE_MESSAGE(r.ok(), name);
  return *r.style;
}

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
      const SkyEvaluator ref(style, ModelTier::Reference, sky::test::fastReference());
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
  // The evaluator takes the choice, samples included.
  const SkyEvaluator e(style);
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
    const SkyEvaluator ref(style, ModelTier::Reference, sky::test::fastReference());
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
  const SkyEvaluator ref(style, ModelTier::Reference, sky::test::fastReference());
  const ErrorStats e = relativeErrors(evaluateAll(lut, sky), evaluateAll(ref, sky), sky, ref.params().sunDirection, 0.0);
  CAPTURE(e.rms);
  CHECK(e.rms <= 0.01);
}

// ---------------------------------------------------------------------------------------
// Multiple scattering: psi_ms, the style keys, their defaults for old files.

TEST_CASE("multiple scattering: Earth's f_ms within Hillaire 2020's figures at 0-15 km") {
  // Hillaire (2020, fig. 9) computes f_ms for Earth from 0 to 15 km: about 0.08-0.10 (red),
  // 0.15-0.18 (green), 0.25-0.33 (blue). The sun's elevation does not enter f_ms.
  // His f_ms is the medium's alone: a black ground here (ours adds the ground's reflection).
  gpu::SkyParams p = toFloat(makeSkyParams(defaultStyle(), ModelTier::Lut));
  p.groundAlbedo = glm::vec3(0.0f);
  const TransmittanceTable t = bakeTransmittanceTable(p);
  const TransmittanceTableScope scope(&t);
  for (float h : {0.0f, 5.0f, 10.0f, 15.0f}) {
    CAPTURE(h);
    const glm::vec3 fraction = gpu::multipleScatteringGather(p, h, 0.5f).fraction;
    MESSAGE("f_ms at " << h << " km: " << fraction.x << ", " << fraction.y << ", " << fraction.z);
    CHECK(fraction.x >= 0.06f);
    CHECK(fraction.x <= 0.11f);
    CHECK(fraction.y >= 0.12f);
    CHECK(fraction.y <= 0.19f);
    CHECK(fraction.z >= 0.21f);
    CHECK(fraction.z <= 0.34f);
    CHECK(fraction.x < fraction.y);
    CHECK(fraction.y < fraction.z);
  }
}

TEST_CASE("multiple scattering: a file without the key is single scattering, to the bit, and the keys round-trip") {
  // The Earth sunset preset as it was before the key existed (the preset itself now opts in).
  const StyleLoadResult file =
      loadStyleFile(std::string(AOAS_SOURCE_DIR) + "/tests/old_styles/earth-sunset-before-multiple-scattering.json");
  REQUIRE(file.ok());
  const Style old = *file.style;
  CHECK(old.atmosphere.multipleScattering == 0.0);
  CHECK_FALSE(old.ground.albedo.has_value());
  Style explicitZero = old;
  explicitZero.atmosphere.multipleScattering = 0.0;
  explicitZero.ground.albedo = old.ground.color;  // the lit ground reflected its colour
  for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
    const SkyEvaluator a(old, tier), b(explicitZero, tier);
    CHECK(a.multipleScatteringTable() == nullptr);
    for (const glm::dvec3& d : {azEl(0, 90), azEl(0, 2), azEl(180, 10), azEl(30, -20)}) CHECK(a.radiance(d) == b.radiance(d));
  }
  Style s = defaultStyle();
  s.atmosphere.multipleScattering = 1.25;
  s.ground.albedo = Rgb{0.3, 0.25, 0.2};
  const StyleLoadResult back = parseStyle(styleToJson(s).dump(), "<round trip>");
  REQUIRE(back.ok());
  CHECK(back.style->atmosphere.multipleScattering == 1.25);
  REQUIRE(back.style->ground.albedo.has_value());
  CHECK(*back.style->ground.albedo == Rgb{0.3, 0.25, 0.2});
  // Out of range: one line naming the source, the field and the value.
  nlohmann::json j = styleToJson(defaultStyle());
  j["atmosphere"]["multipleScattering"] = 2.5;
  const StyleLoadResult bad = parseStyle(j.dump(), "boost.json");
  REQUIRE(bad.errors.size() == 1);
  CHECK(bad.errors[0].find("boost.json: /atmosphere/multipleScattering") == 0);
  CHECK(bad.errors[0].find("2.5") != std::string::npos);
}

TEST_CASE("multiple scattering: finite when f_ms -> 1 (an absurdly dense, purely scattering atmosphere)") {
  Style s = defaultStyle();
  s.atmosphere.rayleighScaleHeightKm = 1e4;  // uniform to the top
  s.atmosphere.mieScaleHeightKm = 1e4;
  s.atmosphere.ozone.enabled = false;
  s.scattering.rayleighPerKm = {10, 10, 10};
  s.scattering.miePerKm = {10, 10, 10};
  s.scattering.mieAbsorptionPerKm = {0, 0, 0};
  s.atmosphere.multipleScattering = 2.0;
  s.ground.albedo = Rgb{1, 1, 1};
  gpu::SkyParams p = toFloat(makeSkyParams(s, ModelTier::Lut));
  const TransmittanceTable t = bakeTransmittanceTable(p);
  {
    const TransmittanceTableScope scope(&t);
    const glm::vec3 fraction = gpu::multipleScatteringGather(p, 1.0f, 0.5f).fraction;
    CHECK(fraction.x > 0.9f);  // the series is near its pole
  }
  const MultipleScatteringTable m = bakeMultipleScatteringTable(p, t);
  // psi_ms >= 0; the moments over the second order within their harmonics' ranges: P2 in
  // [-1/2, 1], sin^2 cos(2 phi) and sin cos(phi) in [-1, 1].
  REQUIRE(m.width % gpu::kMsPlanes == 0);
  const size_t w = size_t(m.width / gpu::kMsPlanes);
  const float low[gpu::kMsPlanes] = {0.0f, -0.5f, -1.0f, -1.0f};
  for (size_t i = 0; i < m.texels.size(); ++i) {
    const glm::vec3& v = m.texels[i];
    const size_t plane = (i % size_t(m.width)) / w;
    for (int c = 0; c < 3; ++c) {
      REQUIRE(std::isfinite(v[c]));
      REQUIRE(v[c] >= low[plane] - 1e-4f);
      if (plane > 0) REQUIRE(v[c] <= 1.0001f);
    }
  }
  for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut})
    for (double e : {60.0, 0.0, -10.0}) {
      const SkyEvaluator ev(sunAt(s, e), tier);
      for (const glm::dvec3& d : {azEl(0, 90), azEl(0, 1), azEl(90, -30)}) {
        const glm::dvec3 L = ev.radiance(d);
        for (int c = 0; c < 3; ++c) REQUIRE((std::isfinite(L[c]) && L[c] >= 0.0));
      }
    }
}

TEST_CASE("multiple scattering: it adds light to every tier, most in twilight, and the total to single ratios") {
  // Recorded in docs/performance.md: total / single scattering at the zenith and 2 degrees above the
  // horizon opposite the sun, Earth, with the lut tier.
  for (double e : {60.0, 10.0, 2.0, -2.0, -6.0}) {
    CAPTURE(e);
    Style single = sunAt(defaultStyle(), e), multiple = single;
    multiple.atmosphere.multipleScattering = 1.0;
    std::string line;
    for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
      const SkyEvaluator a(single, tier), b(multiple, tier);
      REQUIRE(b.multipleScatteringTable() != nullptr);
      for (const glm::dvec3& d : {azEl(0, 90), azEl(180, 2)}) {
        const glm::dvec3 s1 = a.radiance(d), s2 = b.radiance(d);
        for (int c = 0; c < 3; ++c) CHECK(s2[c] > s1[c]);
        if (tier == ModelTier::Lut) {
          char buf[128];
          if (s1.z > 1e-6 * s2.z)
            std::snprintf(buf, sizeof buf, " %s %.2f/%.2f/%.2f", d.y > 0.9 ? "zenith" : "2°", s2.x / s1.x, s2.y / s1.y,
                          s2.z / s1.z);
          else  // in the planet's shadow: single scattering is ~0, all of it is multiple
            std::snprintf(buf, sizeof buf, " %s multiple only (single %.1e of it)", d.y > 0.9 ? "zenith" : "2°", s1.z / s2.z);
          line += buf;
        }
      }
    }
    MESSAGE("sun " << e << "°: total/single (R/G/B)" << line);
  }
}

// The multiple-scattering reference: a path tracer whose first order must be the existing
// single-scattering reference (within its standard error), deterministic for a seed.
TEST_CASE("path tracer: its first order is the single-scattering reference within its standard error") {
  struct Case {
    double elevation;
    glm::dvec3 d;
  };
  int compared = 0;
  for (const Case& c : {Case{30.0, azEl(0, 90)}, Case{30.0, azEl(180, 10)}, Case{4.0, azEl(20, 5)}, Case{4.0, azEl(180, 3)}}) {
    CAPTURE(c.elevation);
    const Style s = sunAt(defaultStyle(), c.elevation);
    const dbl::SkyParams p = makeSkyParams(s, ModelTier::Integrated);
    PathTracerOptions o;
    o.paths = 6000;
    o.maxOrder = 1;
    const PathTracedRadiance pt = pathTraceRadiance(p, c.d, {0, 1, 0}, o);
    const glm::dvec3 ref = referenceRadiance(p, c.d, {0, 1, 0});
    for (int k = 0; k < 3; ++k) {
      CAPTURE(k);
      CHECK(pt.standardError[k] > 0.0);
      CHECK(pt.standardError[k] < 0.05 * ref[k]);
      // 4 standard errors (a false alarm about once in 16000 checks), and 0.03 %: the reference's
      // quadrature and the path tracer's along each segment (measured: within 0.03 %, SE 0.01-0.02 %).
      CHECK(std::abs(pt.mean[k] - ref[k]) <= 4.0 * pt.standardError[k] + 3e-4 * ref[k]);
      ++compared;
    }
    MESSAGE("sun " << c.elevation << ": first order " << pt.mean.z << " +- " << pt.standardError.z << ", reference "
                   << ref.z << " (blue)");
  }
  CHECK(compared == 12);
}

TEST_CASE("path tracer: deterministic for a seed, and every order adds light, and a black ground less than an albedo one") {
  const Style s = sunAt(defaultStyle(), 10.0);
  dbl::SkyParams p = makeSkyParams(s, ModelTier::Integrated);
  p.groundAlbedo = glm::dvec3(0.3);
  PathTracerOptions o;
  o.paths = 2000;
  const glm::dvec3 d = azEl(90, 20);
  const PathTracedRadiance a = pathTraceRadiance(p, d, {0, 1, 0}, o), b = pathTraceRadiance(p, d, {0, 1, 0}, o);
  CHECK(a.mean == b.mean);
  o.seed = 2;
  CHECK(pathTraceRadiance(p, d, {0, 1, 0}, o).mean != a.mean);
  o.seed = 1;
  o.paths = 6000;
  o.maxOrder = 1;
  const PathTracedRadiance single = pathTraceRadiance(p, d, {0, 1, 0}, o);
  o.maxOrder = 0;
  const PathTracedRadiance all = pathTraceRadiance(p, d, {0, 1, 0}, o);
  o.blackGround = true;
  const PathTracedRadiance black = pathTraceRadiance(p, d, {0, 1, 0}, o);
  for (int k = 0; k < 3; ++k) {
    CHECK(all.mean[k] > single.mean[k] + 3.0 * single.standardError[k]);
    CHECK(black.mean[k] < all.mean[k]);
    CHECK(std::isfinite(all.mean[k]));
  }
  MESSAGE("sun 10°, 20° up, 90° from the sun: all orders / first " << all.mean.x / single.mean.x << ", "
                                                                  << all.mean.y / single.mean.y << ", "
                                                                  << all.mean.z / single.mean.z);
}

// The table tiers with multiple scattering against the path tracer (every order, the style's
// albedo ground), on few directions with a modest path count (the bench runs the long
// comparison at 0.5 % standard error): the zenith, 20 and 5 degrees up, towards, across and
// away from the sun, by day, at low sun and at -2 degrees. The bounds on the RMS that make it
// worth its cost (3 % by day, 5 % at low sun and in twilight), with twice the path tracer's own RMS standard error; no
// direction more than 6 % + 4 SE off (measured here: RMS 1.1-2 %, the worst direction 3.4 %; at
// 0.5 % SE, aoas bench --multiple-scattering-only: docs/performance.md).
TEST_CASE("multiple scattering: lut and integrated within 3-5 % RMS of the path tracer, every order, day and dusk") {
  struct Sky {
    double elevation, limit;
  };
  for (const Sky& sky : {Sky{30.0, 0.03}, Sky{4.0, 0.05}, Sky{-2.0, 0.05}}) {
    CAPTURE(sky.elevation);
    Style s = sunAt(defaultStyle(), sky.elevation);
    s.sun.disk.visible = false;
    s.atmosphere.multipleScattering = 1.0;
    const SkyEvaluator lut(s, ModelTier::Lut), integrated(s, ModelTier::Integrated);
    const dbl::SkyParams p = SkyEvaluator(s, ModelTier::Reference).params();
    const PathGuide guide = buildPathGuide(p);
    PathTracerOptions o;
    o.paths = 4096;
    o.guide = &guide;
    double sumLut = 0.0, sumIntegrated = 0.0, sumSe = 0.0;
    int n = 0;
    for (const glm::dvec3& d : {azEl(0, 90), azEl(0, 20), azEl(90, 20), azEl(180, 5), azEl(90, 5)}) {
      const PathTracedRadiance pt = pathTraceRadiance(p, d, {0, 1, 0}, o);
      const glm::dvec3 a = lut.radiance(d), b = integrated.radiance(d);
      MESSAGE("sun " << sky.elevation << "°, direction " << d.x << "," << d.y << "," << d.z << ": lut/path tracer "
                     << a.x / pt.mean.x << " " << a.y / pt.mean.y << " " << a.z / pt.mean.z << " (SE "
                     << pt.standardError.z / pt.mean.z << ")");
      for (int k = 0; k < 3; ++k) {
        CAPTURE(k);
        REQUIRE(pt.mean[k] > 0.0);
        const double ea = (a[k] - pt.mean[k]) / pt.mean[k], eb = (b[k] - pt.mean[k]) / pt.mean[k];
        const double se = pt.standardError[k] / pt.mean[k];
        CHECK(std::abs(ea) <= 0.06 + 4.0 * se);
        CHECK(std::abs(eb) <= 0.06 + 4.0 * se);
        sumLut += ea * ea;
        sumIntegrated += eb * eb;
        sumSe += se * se;
        ++n;
      }
    }
    const double rmsLut = std::sqrt(sumLut / n), rmsIntegrated = std::sqrt(sumIntegrated / n), rmsSe = std::sqrt(sumSe / n);
    MESSAGE("sun " << sky.elevation << "°: RMS over 5 directions, lut " << 100 * rmsLut << " %, integrated "
                   << 100 * rmsIntegrated << " % (path tracer SE " << 100 * rmsSe << " %)");
    CHECK(rmsLut <= sky.limit + 2.0 * rmsSe);
    CHECK(rmsIntegrated <= sky.limit + 2.0 * rmsSe);
  }
}

// The guide moves the variance, not the mean: phase sampling alone and the mixture agree within
// their standard errors, and in twilight (the vertices in the planet's shadow, the light from the
// sunward horizon) the mixture's is smaller for the same paths.
TEST_CASE("path tracer: guided directions give the phase functions' mean with less variance in twilight") {
  Style s = sunAt(defaultStyle(), -4.0);
  s.sun.disk.visible = false;
  const dbl::SkyParams p = makeSkyParams(s, ModelTier::Integrated);
  const PathGuide guide = buildPathGuide(p);
  PathTracerOptions o;
  o.paths = 4096;
  o.guide = &guide;
  const glm::dvec3 d = azEl(150, 10);
  const PathTracedRadiance guided = pathTraceRadiance(p, d, {0, 1, 0}, o);
  o.guideFraction = 0.0;
  const PathTracedRadiance phase = pathTraceRadiance(p, d, {0, 1, 0}, o);
  double seGuided = 0.0, sePhase = 0.0;
  for (int k = 0; k < 3; ++k) {
    CAPTURE(k);
    const double both = std::hypot(guided.standardError[k], phase.standardError[k]);
    CHECK(std::abs(guided.mean[k] - phase.mean[k]) <= 4.0 * both);
    seGuided += guided.standardError[k] / guided.mean[k];
    sePhase += phase.standardError[k] / phase.mean[k];
  }
  MESSAGE("sun -4°, 10° up away from the sun, 4096 paths: relative SE guided " << seGuided / 3 << ", phase alone "
                                                                              << sePhase / 3);
  CHECK(seGuided < 0.8 * sePhase);
}
