// The cloud layer's shadow in the air (atmosphere.cloudShadows): the shadow map against a direct
// march of the layer, the wedge a single cloud casts into the haze of a low sun, the deck's
// shadowed haze, and the feature off giving back the layer's own composite exactly.
#include <cmath>
#include <vector>

#include <doctest/doctest.h>

#include "sky_core/pattern.h"
#include "sky_core/style_json.h"
#include "test_support.h"

using namespace sky;
using sky::test::azEl;
using sky::test::luminance;

namespace {

// A clear style with one round cloud on the layer, seen 15 degrees up towards the sun's azimuth,
// the sun 5 degrees high behind it: the cloud's shadow falls on the air between it and the viewer
// and on over the viewer's head.
Style singleCloudStyle(bool shadows) {
  Style s = defaultStyle();
  s.render.model = ModelTier::ONeil;
  s.render.cloudTier = CloudTier::Balanced;
  s.sun.azimuthDeg = 0.0;
  s.sun.elevationDeg = 5.0;
  s.sun.disk.visible = false;
  s.clouds.projection = CloudProjection::Layer;
  s.clouds.type = CloudType::Cumulus;
  s.clouds.coverage = 0.0;
  s.clouds.density = 4.0;
  CloudShape blob;
  blob.kind = CloudShapeKind::Points;
  blob.points = {{0.0, 15.0}};
  blob.radiusDeg = 6.0;
  s.clouds.shapes = {blob};
  s.atmosphere.cloudShadows.enabled = shadows;
  return s;
}

// A broken cumulus layer under a low sun.
Style brokenLayerStyle(double sunDeg) {
  Style s = defaultStyle();
  s.render.model = ModelTier::ONeil;
  s.render.cloudTier = CloudTier::Balanced;
  s.sun.elevationDeg = sunDeg;
  s.sun.disk.visible = false;
  s.clouds.projection = CloudProjection::Layer;
  s.clouds.type = CloudType::Cumulus;
  s.clouds.coverage = 0.4;
  s.clouds.density = 2.5;
  s.clouds.scaleDeg = 40.0;
  return s;
}

}  // namespace

TEST_CASE("cloud shadows: off, or at strength 0, the layer's own composite, bit for bit, and a file without the key is off") {
  const Style on = brokenLayerStyle(6.0);
  Style off = on;
  off.atmosphere.cloudShadows.enabled = false;
  Style zero = on;
  zero.atmosphere.cloudShadows.strength = 0.0;
  const SkyEvaluator a(off, ModelTier::ONeil), b(zero, ModelTier::ONeil), c(on, ModelTier::ONeil);
  CHECK(a.cloudShadowMap() == nullptr);
  CHECK(b.cloudShadowMap() == nullptr);
  REQUIRE(c.cloudShadowMap() != nullptr);
  int darker = 0;
  for (double az : {0.0, 60.0, 150.0, 240.0})
    for (double el : {-5.0, 2.0, 10.0, 35.0, 80.0}) {
      CAPTURE(az);
      CAPTURE(el);
      const glm::vec3 d(azEl(az, el));
      const glm::vec3 la = a.radianceFloat(d), lb = b.radianceFloat(d), lc = c.radianceFloat(d);
      CHECK(la == lb);
      CHECK(std::isfinite(lc.x + lc.y + lc.z));
      if (luminance(glm::dvec3(lc)) < 0.999 * luminance(glm::dvec3(la))) ++darker;
    }
  CHECK(darker >= 10);  // a broken layer under a low sun shadows most of the haze
  // A style file from before the key: off.
  const StyleLoadResult r = parseStyle(R"({"format":"aoas-style","version":1,"clouds":{"coverage":0.5,"projection":"layer"}})", "old.json");
  REQUIRE(r.ok());
  CHECK_FALSE(r.style->atmosphere.cloudShadows.enabled);
  CHECK(defaultStyle().atmosphere.cloudShadows.enabled);  // new styles: on
}

TEST_CASE("cloud shadows: the shadow map's filtered lookup follows a direct march of the layer towards the sun, with no seam at its wrap") {
  const Style style = brokenLayerStyle(8.0);
  const SkyEvaluator sky(style, ModelTier::ONeil);
  const gpu::SkyParams& p = sky.floatParams();
  const gpu::PatternParams& q = *sky.floatPattern();
  REQUIRE(sky.cloudShadowMap() != nullptr);
  const CloudShadowMapScope scope(sky.cloudShadowMap());
  const float reach = gpu::cloudShadowMapReach(p, q);
  // Texel centres: the map holds the march's own numbers.
  const std::vector<float>& texels = sky.cloudShadowMap()->texels;
  for (int iy : {0, 37, 128, 255})
    for (int ix : {0, 101, 511}) {
      const float s = (float(iy) + 0.5f) / float(gpu::kCloudShadowMapHeight);
      const float theta = 2.0f * 3.14159265f * (float(ix) + 0.5f) / float(gpu::kCloudShadowMapWidth);
      const glm::vec3 y = gpu::cloudShadowMapPoint(p, q, reach * s * s, theta);
      CHECK(texels[size_t(iy) * size_t(gpu::kCloudShadowMapWidth) + size_t(ix)] ==
            doctest::Approx(gpu::cloudLayerSunTransmittance(p, q, y)).epsilon(1e-5));
    }
  // Between texels: within the bilinear filter's error of the march, over the inner 10 km (texels
  // up to a quarter of a feature outwards) and over the whole map: measured 5.4 % and 6.5 % RMS in
  // transmittance (the clouds' shadows have sharp edges), bounded at 8 % and 10 %.
  double inner = 0.0, innerCount = 0.0, all = 0.0, allCount = 0.0;
  for (int i = 0; i < 400; ++i) {
    const float u = float((i * 7919) % 400) / 400.0f, v = float(i) / 400.0f;
    const float rho = reach * v * v;
    const glm::vec3 y = gpu::cloudShadowMapPoint(p, q, rho, 2.0f * 3.14159265f * u);
    const double e = std::abs(gpu::cloudShadowMapLookup(p, q, y, -1.0f) - gpu::cloudLayerSunTransmittance(p, q, y));
    all += e * e;
    allCount += 1.0;
    if (rho < 10.0f) {
      inner += e * e;
      innerCount += 1.0;
    }
  }
  MESSAGE("shadow map against the march: RMS ", std::sqrt(inner / innerCount), " within 10 km, ", std::sqrt(all / allCount),
          " over the map");
  CHECK(std::sqrt(inner / innerCount) < 0.08);
  CHECK(std::sqrt(all / allCount) < 0.10);
  // Across the wrap (azimuth 0, -Z): the two sides a hair apart read the same.
  for (float rho : {1.0f, 20.0f, 120.0f}) {
    const float a = gpu::cloudShadowMapLookup(p, q, gpu::cloudShadowMapPoint(p, q, rho, 1e-4f), -1.0f);
    const float b = gpu::cloudShadowMapLookup(p, q, gpu::cloudShadowMapPoint(p, q, rho, 2.0f * 3.14159265f - 1e-4f), -1.0f);
    CHECK(std::abs(a - b) < 1e-3);
  }
  // Past its reach: the given mean.
  CHECK(gpu::cloudShadowMapLookup(p, q, gpu::cloudShadowMapPoint(p, q, 1.01f * reach, 1.0f), 0.25f) == 0.25f);
}

TEST_CASE("cloud shadows: one cloud before a sun at 5 degrees darkens a wedge of the haze from the sun through the cloud, over the zenith, to the antisolar side") {
  const SkyEvaluator on(singleCloudStyle(true), ModelTier::ONeil), off(singleCloudStyle(false), ModelTier::ONeil);
  auto ratio = [&](double az, double el) {
    const glm::vec3 d(azEl(az, el));
    return luminance(glm::dvec3(on.radianceFloat(d))) / luminance(glm::dvec3(off.radianceFloat(d)));
  };
  // The wedge: on the great circle through the sun and the cloud, beyond the cloud (the air under
  // its shadow, which runs down towards the viewer and past it).
  double wedge = 0.0;
  int n = 0;
  for (double el : {25.0, 35.0, 50.0, 70.0}) {
    wedge += ratio(0.0, el);
    ++n;
  }
  for (double el : {70.0, 50.0}) {
    wedge += ratio(180.0, el);
    ++n;
  }
  wedge /= n;
  // Between the horizon and the sun, and well to either side: no shadow at all.
  const double below = ratio(0.0, 2.0);
  const double left = ratio(-70.0, 30.0), right = ratio(70.0, 30.0);
  MESSAGE("on/off luminance: wedge ", wedge, ", below the sun ", below, ", to the sides ", left, " and ", right);
  CHECK(wedge < 0.97);
  CHECK(below == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(left == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(right == doctest::Approx(1.0).epsilon(1e-6));
}

TEST_CASE("cloud shadows: beneath a deck the haze in front of it gets the deck's diffuse light, and a viewer above it sees its shadow through the gaps") {
  Style deck = brokenLayerStyle(30.0);
  deck.clouds.coverage = 1.0;
  deck.clouds.density = 10.0;
  const SkyEvaluator sky(deck, ModelTier::ONeil);
  const gpu::PatternParams& q = *sky.floatPattern();
  const CloudShadowMapScope scope(sky.cloudShadowMap());
  const float diffuse = 1.0f / (1.0f + gpu::kCloudDiffusionSlope * q.cloudOpticalDepth * gpu::kCloudMeanMask * gpu::kCloudMeanProfile);
  for (double el : {10.0, 45.0, 85.0}) {
    const gpu::CloudVolume v = gpu::cloudLayerVolume(sky.floatParams(), q, glm::vec3(azEl(120.0, el)), glm::vec3(0, 1, 0));
    CAPTURE(el);
    CHECK(v.alpha > 0.99f);
    CHECK(v.airShadow == doctest::Approx(diffuse).epsilon(0.05));
  }
  // Above a broken layer, looking down through it: the air below is partly in its shadow.
  Style above = brokenLayerStyle(30.0);
  above.viewer.altitudeKm = 5.0;
  const SkyEvaluator high(above, ModelTier::ONeil);
  const CloudShadowMapScope highScope(high.cloudShadowMap());
  double shadowed = 0.0;
  int gaps = 0;
  for (int i = 0; i < 64; ++i) {
    const glm::vec3 d(azEl(5.625 * i, -40.0 - 0.5 * (i % 8)));
    const gpu::CloudVolume v = gpu::cloudLayerVolume(high.floatParams(), *high.floatPattern(), d, glm::vec3(0, 1, 0));
    CHECK(v.skyShadow >= 0.0f);
    CHECK(v.skyShadow <= 1.0f);
    if (v.alpha < 0.5f) {
      shadowed += 1.0 - v.skyShadow;
      ++gaps;
    }
  }
  REQUIRE(gaps > 4);
  MESSAGE("seen from above through ", gaps, " gaps, the air below lost ", 100.0 * shadowed / gaps, " % of its light on average");
  CHECK(shadowed / gaps > 0.02);
}

TEST_CASE("cloud shadows at the extremes: finite, in [0, 1], no NaN") {
  struct Case {
    double sun, h, thickness;
  };
  for (const Case& c : {Case{-6.0, 0.0, 0.01}, Case{0.5, 0.0, 100.0}, Case{0.5, 30.0, 0.01}, Case{90.0, 2.2, 100.0},
                        Case{0.0, 2.2, 0.01}, Case{90.0, 30.0, 100.0}}) {
        const double sun = c.sun, h = c.h, thickness = c.thickness;
        Style s = brokenLayerStyle(sun);
        s.viewer.altitudeKm = h;
        s.clouds.layer.thicknessKm = thickness;
        s.clouds.coverage = 1.0;
        s.clouds.density = 100.0;
        const SkyEvaluator sky(s, ModelTier::ONeil);
        const CloudShadowMapScope scope(sky.cloudShadowMap());
        for (double el : {-89.0, -3.0, 0.0, 3.0, 89.0}) {
          CAPTURE(sun);
          CAPTURE(h);
          CAPTURE(thickness);
          CAPTURE(el);
          const glm::vec3 d(azEl(30.0, el));
          const gpu::CloudVolume v = gpu::cloudLayerVolume(sky.floatParams(), *sky.floatPattern(), d, glm::vec3(0, 1, 0));
          CHECK(std::isfinite(v.airShadow));
          CHECK(std::isfinite(v.skyShadow));
          CHECK(v.skyShadow >= 0.0f);
          CHECK(v.skyShadow <= 1.0f);
          const glm::vec3 L = sky.radianceFloat(d);
          CHECK(std::isfinite(L.x + L.y + L.z));
          CHECK(std::min({L.x, L.y, L.z}) >= 0.0f);
        }
      }
}
