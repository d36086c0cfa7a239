// Multiple scattering: psi_ms against Hillaire 2020's figures, the style keys and old files,
// finiteness at the extremes, what it adds to every tier, and the tiers against the
// atmosphere's path tracer (its own first order checked against the reference).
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
using sky::test::preset;
using sky::test::sunAt;

}  // namespace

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
