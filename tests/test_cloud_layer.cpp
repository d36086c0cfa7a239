// The cloud layer with perspective (shaders/pattern.glsl, "The cloud layer with
// perspective"): geometry, the extremes, continuity, lighting and aerial perspective, measured
// on the values the renderers draw (SkyEvaluator::radiance and the layer's own volume).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <cstring>
#include <string>
#include <vector>

#include "sky_core/evaluator.h"
#include "sky_core/lut.h"
#include "sky_core/pattern.h"
#include "sky_core/style_json.h"
#include "test_support.h"

using namespace sky;
using test::azEl;
using test::luminance;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
const glm::vec3 kUp(0.0f, 1.0f, 0.0f);

Style layerStyle(double coverage, CloudType type = CloudType::Fbm) {
  Style s;
  s.sun.disk.visible = false;
  s.clouds.projection = CloudProjection::Layer;
  s.clouds.type = type;
  s.clouds.coverage = coverage;
  s.clouds.density = 2.0;
  s.clouds.complexity = 4;
  s.clouds.layer = {1.5, 1.5};
  return s;
}

// The layer's volume along d, as patternedSkyRadiance computes it.
gpu::CloudVolume volume(const SkyEvaluator& sky, const glm::dvec3& d) {
  const TransmittanceTableScope scope(sky.transmittanceTable(), nullptr, sky.multipleScatteringTable());
  return gpu::cloudLayerVolume(sky.floatParams(), *sky.floatPattern(), glm::vec3(d), kUp);
}
}  // namespace

TEST_CASE("cloud layer: foreshortened as the geometry says (features per degree at 8-12° against 30-89°)") {
  // A thin layer of small features: count where the opacity crosses 1/2 along vertical scans.
  // On a layer at altitude H seen from the ground, the horizontal distance x(e) = H / tan(e)
  // (the planet's curvature changes it by < 0.5 % at 10°), so features per degree of elevation
  // go as |dx/de| = H / sin^2(e): about 33 times more near 10° than overhead.
  Style s = layerStyle(0.5);
  s.clouds.layer = {2.0, 0.01};  // 10 m: a slant path at 9° crosses less than half a feature
  s.clouds.scaleDeg = 8.0;       // features of ~300 m, one octave: no small islands that a
  s.clouds.complexity = 1;       // slant path would merge
  s.clouds.softness = 0.05;
  s.clouds.density = 1.0;
  // Scans at 180 azimuths and three seeds (scans near the zenith share features: more seeds,
  // not more azimuths, make the high band's count independent).
  auto crossingsPerDegree = [&](double e0, double e1, double step) {
    int crossings = 0;
    double degrees = 0.0;
    for (std::uint32_t seed : {1u, 2u, 3u}) {
      Style seeded = s;
      seeded.clouds.seed = seed;
      const SkyEvaluator sky(seeded, ModelTier::ONeil);
      for (int scan = 0; scan < 180; ++scan) {
        const double az = 2.0 * scan;
        bool previous = volume(sky, azEl(az, e0)).alpha > 0.5f;
        for (double e = e0 + step; e <= e1; e += step) {
          const bool now = volume(sky, azEl(az, e)).alpha > 0.5f;
          crossings += now != previous;
          previous = now;
        }
        degrees += e1 - e0;
      }
    }
    return double(crossings) / degrees;
  };
  const double low = crossingsPerDegree(8.0, 12.0, 0.004), high = crossingsPerDegree(30.0, 89.0, 0.02);
  // The geometry's ratio: the mean of 1 / sin^2(e) over each range.
  auto meanInvSin2 = [](double a, double b) {  // integral of csc^2 = -cot
    return (1.0 / std::tan(a * kDegToRad) - 1.0 / std::tan(b * kDegToRad)) / ((b - a) * kDegToRad);
  };
  const double expected = meanInvSin2(8.0, 12.0) / meanInvSin2(30.0, 89.0);
  MESSAGE("crossings per degree at 8-12°: " << low << ", at 30-89°: " << high << ", ratio " << low / high
                                            << " (geometry " << expected << ")");
  REQUIRE(high > 0.05);
  CHECK(low / high == doctest::Approx(expected).epsilon(0.10));
}

TEST_CASE("cloud layer: a viewer above it sees it below the horizon and clear sky overhead") {
  Style s = layerStyle(1.0);
  s.viewer.altitudeKm = 5.0;  // the layer spans 1.5 - 3 km
  const SkyEvaluator sky(s, ModelTier::Integrated);
  CHECK(volume(sky, azEl(0, 90)).alpha == 0.0f);
  CHECK(volume(sky, azEl(0, 10)).alpha == 0.0f);
  double below = 0.0;
  for (double az = 0; az < 360; az += 30) below += volume(sky, azEl(az, -30)).alpha / 12.0;
  CHECK(below > 0.5);
  // From the ground the same layer is overhead, and nothing is below the horizon.
  Style ground = s;
  ground.viewer.altitudeKm = 0.0;
  const SkyEvaluator fromGround(ground, ModelTier::Integrated);
  CHECK(volume(fromGround, azEl(0, 90)).alpha > 0.5f);
  CHECK(volume(fromGround, azEl(0, -10)).alpha == 0.0f);
}

TEST_CASE("cloud layer: coverage 0 is the clear sky to the bit, and coverage 1 closes the sky overhead") {
  for (ModelTier tier : test::kFastTiers) {
    CAPTURE(toString(tier));
    Style clear = layerStyle(0.0), none = layerStyle(0.0);
    none.clouds.density = 0.0;
    const SkyEvaluator a(clear, tier), b(none, tier);
    for (const glm::dvec3& d : {azEl(0, 90), azEl(40, 10), azEl(200, 1)}) {
      const glm::dvec3 x = a.radiance(d), y = b.radiance(d);
      CHECK(std::memcmp(&x, &y, sizeof x) == 0);
    }
    const SkyEvaluator full(layerStyle(1.0), tier);
    CHECK(volume(full, azEl(0, 90)).alpha > 0.9f);
  }
}

TEST_CASE("cloud layer: every type, density and thickness extreme, sun 60/4/-2/-6°: finite, non-negative") {
  int checked = 0;
  for (CloudType type : {CloudType::Fbm, CloudType::Cumulus, CloudType::Cirrus})
    for (double density : {0.001, 100.0})
      for (double thickness : {0.01, 100.0})
        for (double base : {0.0, 1000.0})
          for (double sun : {60.0, 4.0, -2.0, -6.0}) {
            Style s = layerStyle(1.0, type);
            s.clouds.density = density;
            s.clouds.layer = {base, thickness};
            s.sun.elevationDeg = sun;
            const SkyEvaluator sky(s, ModelTier::ONeil);
            for (const glm::dvec3& d : {azEl(0, 90), azEl(0, 0.5), azEl(180, 3), azEl(90, -20), azEl(0, -90)}) {
              const glm::dvec3 L = sky.radiance(d);
              CAPTURE(density);
              CAPTURE(thickness);
              CAPTURE(base);
              CAPTURE(sun);
              REQUIRE(test::allFiniteNonNegative(L));
              ++checked;
            }
          }
  CHECK(checked == 3 * 2 * 2 * 2 * 4 * 5);
}

TEST_CASE("cloud layer: deterministic, and continuous across a cube face's edge") {
  const Style s = layerStyle(0.5, CloudType::Cumulus);
  const SkyEvaluator a(s, ModelTier::Lut), b(s, ModelTier::Lut);
  // The +X/+Y face edge at 45° elevation: directions a hair to either side agree closely. The
  // view steps' jitter is a function of the direction (cells of 2^-13), so it is the same on both
  // faces but is a grain from cell to cell: compare the two sides' means along a short stretch of
  // the edge (25 directions over 1e-3), which a seam would separate and the grain does not.
  for (double t = -0.9; t <= 0.9; t += 0.3) {
    const glm::dvec3 edge = glm::normalize(glm::dvec3(1.0, 1.0, t));
    const glm::dvec3 x = a.radiance(edge), y = b.radiance(edge);
    CHECK(std::memcmp(&x, &y, sizeof x) == 0);
    glm::dvec3 side1(0.0), side2(0.0);
    for (int k = -12; k <= 12; ++k) {
      const glm::dvec3 e = glm::normalize(glm::dvec3(1.0, 1.0, t + 4e-5 * k));
      side1 += a.radiance(glm::normalize(e + glm::dvec3(1e-5, -1e-5, 0.0)));
      side2 += a.radiance(glm::normalize(e + glm::dvec3(-1e-5, 1e-5, 0.0)));
    }
    CHECK(luminance(glm::abs(side1 - side2)) / 25.0 <= 0.01 * luminance(x) + 1e-6);
  }
}

TEST_CASE("cloud layer: at sunset the clouds away from the sun are darker than those towards it") {
  // Towards the sun the cloud phase's forward peak lights the thin parts and the edges; away
  // from it the viewer sees the faces the low sun reaches only through tens of km of layer.
  // Measured on what the viewer sees through cloud (the composed radiance where the layer is
  // opaque): 0.44 here; the path tracer gives 0.68 for the same sky (8 directions, 8192 paths),
  // where the march before the shadow's long path was 5-15 times too bright on both sides.
  Style s = layerStyle(0.6);
  s.sun.elevationDeg = 4.0;
  s.sun.azimuthDeg = 0.0;
  const SkyEvaluator sky(s, ModelTier::Integrated);
  auto mean = [&](double az) {
    glm::dvec3 sum(0.0);
    int n = 0;
    for (double da = -20; da <= 20; da += 4)
      for (double e = 8; e <= 30; e += 4) {
        const gpu::CloudVolume v = volume(sky, azEl(az + da, e));
        if (v.alpha > 0.2f) {
          sum += sky.radiance(azEl(az + da, e));
          ++n;
        }
      }
    REQUIRE(n > 5);
    return sum / double(n);
  };
  const glm::dvec3 towards = mean(0.0), away = mean(180.0);
  MESSAGE("through cloud, towards the sun " << luminance(towards) << ", away " << luminance(away));
  CHECK(luminance(away) < 0.8 * luminance(towards));
}

TEST_CASE("cloud layer: a distant cloud is seen through the air in front of it, an overhead one barely") {
  // The same full cover seen overhead and 3° up: how much of what the viewer sees is not the
  // cloud's own light through the air (its in-scattering, the sky behind in the gaps), the
  // cloud's light dimmed by the air's transmittance to it. (Not the contrast against the clear sky,
  // nor against the cloud composed without the air: the air beneath a full cover lies in its
  // shadow, and its grey haze is about as bright as the deck's base.)
  const Style cloudy = layerStyle(1.0);
  const SkyEvaluator a(cloudy, ModelTier::Integrated);
  auto airShare = [&](const glm::dvec3& d) {
    const gpu::CloudVolume v = volume(a, d);
    const gpu::SkyParams& p = a.floatParams();
    const glm::dvec3 T(gpu::cloudAirTransmittance(p, p.viewerAltitude, float(d.y), v.distance));
    const glm::dvec3 seen = a.radiance(d), cloudsOwn = T * glm::dvec3(v.radiance) * double(v.alpha);
    return 1.0 - luminance(cloudsOwn) / luminance(seen);
  };
  const double overhead = airShare(azEl(90, 80)), distant = airShare(azEl(90, 3));
  MESSAGE("the air's share of what is seen: overhead " << overhead << ", 3° up " << distant);
  CHECK(distant > 0.3);
  CHECK(distant > 3.0 * overhead);
  // And the air's transmittance to a distant cloud is well below 1.
  const gpu::CloudVolume v = volume(a, azEl(90, 3));
  CHECK(v.distance > 20.0f);
}

TEST_CASE("cloud layer: a high layer glows after sunset while its altitude still sees the sun, then fades") {
  // Cirrus at 8-8.6 km see the sun down to about -2.9° (the dip of the horizon from 8 km); a
  // layer at 1.5-3 km loses it by -1.8°.
  auto sunlit = [](double baseKm, double sunDeg) {
    Style s = layerStyle(0.7, CloudType::Cirrus);
    s.clouds.layer = {baseKm, 0.6};
    s.clouds.density = 1.0;
    s.sun.elevationDeg = sunDeg;
    s.sun.azimuthDeg = 0.0;
    const SkyEvaluator sky(s, ModelTier::Integrated);
    glm::dvec3 sum(0.0);
    for (double da = -30; da <= 30; da += 5)
      for (double e = 10; e <= 40; e += 5) {
        const gpu::CloudVolume v = volume(sky, azEl(da, e));
        sum += glm::dvec3(v.radiance) * double(v.alpha);
      }
    return sum;
  };
  const glm::dvec3 highDusk = sunlit(8.0, -2.0), highNight = sunlit(8.0, -6.0), lowDusk = sunlit(1.5, -2.0);
  MESSAGE("cloud light at -2°: 8 km layer " << luminance(highDusk) << " (red/blue " << highDusk.x / highDusk.z
                                            << "), 1.5 km layer " << luminance(lowDusk) << " (red/blue " << lowDusk.x / lowDusk.z << "); 8 km at -6° "
                                            << luminance(highNight));
  CHECK(highDusk.x > highDusk.z);                      // lit red from below the horizon
  // The low layer is in the planet's shadow: lit by the twilight sky only, it is dimmer and far
  // less red than the high one, which the reddened sun still reaches.
  CHECK(luminance(highDusk) > 3.0 * luminance(lowDusk));
  CHECK(highDusk.x / highDusk.z > 3.0 * (lowDusk.x / lowDusk.z));
  CHECK(luminance(highNight) < 0.2 * luminance(highDusk));
  CHECK(test::allFiniteNonNegative(highNight));
}

TEST_CASE("cloud layer: a shape keeps its outline, and the heart drawn in the sky is a heart on the layer") {
  // Winnie-the-Pooh's heart (a filled spline at azimuth 13-23°, elevation 26-35°) on a layer:
  // the layer's clouds lie where the viewer sees the outline; outside it the layer is clear.
  const StyleLoadResult r = loadStyleFile(std::string(AOAS_SOURCE_DIR) + "/styles/winnie-the-pooh.json");
  REQUIRE(r.ok());
  Style s = *r.style;
  std::vector<CloudShape> hearts;
  for (const CloudShape& c : s.clouds.shapes)
    if (c.kind == CloudShapeKind::Spline && c.closed && c.fill) hearts.push_back(c);
  REQUIRE(hearts.size() == 1);
  s.clouds.shapes = hearts;
  s.clouds.coverage = 0.0;
  s.clouds.projection = CloudProjection::Layer;
  s.clouds.layer = {1.5, 1.0};
  s.sun.elevationDeg = 40.0;
  for (double viewerKm : {0.0, 1.0}) {  // below the layer, and inside it
    CAPTURE(viewerKm);
    s.viewer.altitudeKm = viewerKm;
    const SkyEvaluator sky(s, ModelTier::Lut);
    for (const glm::dvec2& inside : {glm::dvec2(18, 30), glm::dvec2(15, 33), glm::dvec2(21, 33), glm::dvec2(18, 27)}) {
      CAPTURE(inside.x);
      CAPTURE(inside.y);
      CHECK(volume(sky, azEl(inside.x, inside.y)).alpha > 0.5f);
    }
    for (const glm::dvec2& outside : {glm::dvec2(18, 45), glm::dvec2(5, 30), glm::dvec2(32, 30), glm::dvec2(18, 18)}) {
      CAPTURE(outside.x);
      CAPTURE(outside.y);
      CHECK(volume(sky, azEl(outside.x, outside.y)).alpha == 0.0f);
    }
  }
}

TEST_CASE("cloud layer: an fbm layer's bodies change with height as fast as across, and every type thins towards the top (no columns)") {
  // Seen upwards, bodies that change more slowly with height than across are columns, and the
  // columns' sides converge on the zenith as streaks (an fbm layer's did: half a feature up its
  // density correlated 0.51, beside 0.26). Measured as the correlation of the density over
  // ground points 0.3 km apart between two points half a feature apart, one above the other and
  // one beside it. Cumulus towers (0.46 against 0.23) and cirrus sheets (0.41 against 0.12
  // across the wind) are meant to hold together with height: their shapes say so (towers
  // narrowing as they rise; streaks along the wind), so only fbm, which has no shape of its own,
  // is held to the same rate up and across.
  for (const CloudType type : {CloudType::Fbm, CloudType::Cumulus, CloudType::Cirrus}) {
    CAPTURE(int(type));
    Style s = layerStyle(0.5, type);
    const dbl::PatternParams q = makePatternParams(s);
    const double base = q.cloudBaseKm, thick = q.cloudThicknessKm, half = 0.5 / q.cloudWind.w;
    auto at = [&](double x, double hf, double z) {
      return dbl::cloudLayerDensityAt(q, glm::dvec3(x, base + hf * thick, z), hf, 0.0, 4.0);
    };
    std::vector<double> here, above, beside;
    double meanTop = 0.0, meanMiddle = 0.0;
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 40; ++j) {
        const double x = -6.0 + 0.3 * i, z = -6.0 + 0.3 * j, hf = 0.5 - 0.5 * half / thick;
        here.push_back(at(x, hf, z));
        above.push_back(at(x, hf + half / thick, z));
        beside.push_back(at(x + half, hf, z));
        meanTop += at(x, 0.95, z);
        meanMiddle += at(x, 0.5, z);
      }
    auto correlation = [](const std::vector<double>& a, const std::vector<double>& b) {
      double ma = 0, mb = 0;
      for (size_t k = 0; k < a.size(); ++k) {
        ma += a[k] / double(a.size());
        mb += b[k] / double(b.size());
      }
      double sab = 0, saa = 0, sbb = 0;
      for (size_t k = 0; k < a.size(); ++k) {
        sab += (a[k] - ma) * (b[k] - mb);
        saa += (a[k] - ma) * (a[k] - ma);
        sbb += (b[k] - mb) * (b[k] - mb);
      }
      return sab / std::sqrt(std::max(saa * sbb, 1e-300));
    };
    const double vertical = correlation(here, above), horizontal = correlation(here, beside);
    MESSAGE("type " << int(type) << ": half a feature up the density correlates " << vertical << ", beside "
                    << horizontal << "; the mean at 95 % of the height / at the middle " << meanTop / meanMiddle);
    if (type == CloudType::Fbm) CHECK(vertical < horizontal + 0.15);
    CHECK(vertical < 0.6);
    CHECK(meanTop < 0.5 * meanMiddle);
  }
}

// The march's shadow (cloudShadowDepth: three steps towards the sun, then the broken layer's mean
// transmittance over the heights the rest of the way crosses) against the density field's own
// optical depth, marched in 25 m steps to the layer's edge: the mean transmittance over 300 points
// at half the layer's height, each preset at a high and a low sun. Measured: cumulus 0.97 against
// 0.96 at 45 degrees, 0.75 against 0.81 at 6 (it was 0.03 while the rest saw the layer's mean
// coverage); overcast 0.15 against 0.16 at 45 (at 6 both dark: 5e-7 and 7e-6); cirrus 0.64
// against 0.63 at 6. Bounds: 0.08, or 15 % of the field's.
TEST_CASE("cloud layer: the shadow lets through what the field's own optical depth does, at a high and a low sun") {
  struct Case {
    const char* preset;
    double sunDeg;
  };
  for (const Case& c : {Case{"cumulus-afternoon.json", 45.0}, Case{"cumulus-afternoon.json", 6.0}, Case{"overcast.json", 45.0},
                        Case{"overcast.json", 6.0}, Case{"cirrus-sunset.json", 6.0}}) {
    const StyleLoadResult r = loadStyleFile(std::string(AOAS_SOURCE_DIR) + "/styles/" + c.preset);
    REQUIRE(r.ok());
    const dbl::PatternParams q = makePatternParams(*r.style);
    const double R = 6360.0, base = q.cloudBaseKm, thick = q.cloudThicknessKm, sigma = q.cloudOpticalDepth / thick;
    const double e = c.sunDeg * kDegToRad;
    const glm::dvec3 toSun(0.0, std::sin(e), std::cos(e));
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> across(-20.0, 20.0);
    double march = 0.0, field = 0.0;
    const int n = 300;
    for (int i = 0; i < n; ++i) {
      const double hf = 0.5;
      const glm::dvec3 x(across(rng), base + hf * thick, across(rng));
      march += std::exp(-dbl::cloudShadowDepth(q, x, hf, toSun, R, 0.0, sigma, base, thick)) / n;
      double tau = 0.0;
      const double step = 0.025;
      for (double t = 0.5 * step; t < 400.0; t += step) {
        const glm::dvec3 y = x + toSun * t;
        const double h = (dbl::cloudAltitude(y, R, glm::length(y + glm::dvec3(0.0, R, 0.0))) - base) / thick;
        if (!(h > 0.0 && h < 1.0)) break;
        tau += dbl::cloudLayerDensityAt(q, y, h, 0.0, 0.0) * sigma * step;
      }
      field += std::exp(-tau) / n;
    }
    CAPTURE(c.preset);
    CAPTURE(c.sunDeg);
    CAPTURE(march);
    CAPTURE(field);
    MESSAGE(std::string(c.preset) << " sun " << c.sunDeg << ": march " << march << ", field " << field);
    CHECK(std::abs(march - field) <= std::max(0.08, 0.15 * field));
  }
}

// The cloud panorama's texel layout (pattern.glsl): a direction's texel coordinates lead back to
// the direction; azimuth 0 is -Z and 90 is +X, the style frame's; the rows crowd towards the
// horizon (a row near it spans a hundredth of the zenith's); and a texel holds the layer over a
// black sky, so that sky (1 - alpha) + texel is the layer composited over that sky.
TEST_CASE("cloud layer: the panorama's texels lead back to their directions, and composite as the layer does") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const glm::dvec2 uv(u(rng), 0.002 + 0.996 * u(rng));
    const glm::dvec3 d = dbl::cloudPanoramaDirection(uv);
    CHECK(glm::length(d) == doctest::Approx(1.0).epsilon(1e-12));
    const glm::dvec2 back = dbl::cloudPanoramaUv(d);
    CHECK(std::min(std::abs(back.x - uv.x), 1.0 - std::abs(back.x - uv.x)) < 1e-9);
    CHECK(back.y == doctest::Approx(uv.y).epsilon(1e-9));
  }
  const glm::dvec3 north = dbl::cloudPanoramaDirection({0.0, 0.5}), east = dbl::cloudPanoramaDirection({0.25, 0.5});
  CHECK(north.z == doctest::Approx(-1.0));
  CHECK(east.x == doctest::Approx(1.0));
  CHECK(dbl::cloudPanoramaDirection({0.3, 1.0}).y == doctest::Approx(1.0));
  const auto elevationAt = [](double v) { return std::asin(dbl::cloudPanoramaDirection({0.0, v}).y); };
  const double dv = 1.0 / 1024.0;
  CHECK(elevationAt(0.5 + 0.01 + dv) - elevationAt(0.5 + 0.01) < 0.03 * (elevationAt(1.0) - elevationAt(1.0 - dv)));

  Style s = defaultStyle();
  s.clouds.projection = CloudProjection::Layer;
  s.clouds.coverage = 0.6;
  s.clouds.density = 2.0;
  s.sun.elevationDeg = 20.0;
  const dbl::SkyParams p = makeSkyParams(s, ModelTier::ONeil);
  const dbl::PatternParams q = makePatternParams(s);
  const glm::dvec3 up(0, 1, 0);
  int cloudy = 0;
  for (int i = 0; i < 64; ++i) {
    const glm::dvec3 d = azEl(360.0 * u(rng), 2.0 + 80.0 * u(rng));
    const glm::dvec4 texel = dbl::cloudPanoramaTexel(p, q, d, up);
    REQUIRE(texel.w >= 0.0);
    REQUIRE(texel.w <= 1.0);
    const glm::dvec3 sky = dbl::skyRadiance(p, d, up);
    const glm::dvec3 composite = dbl::patternedSkyRadiance(p, q, d, up);
    const glm::dvec3 fromTexel = sky * (1.0 - texel.w) + glm::dvec3(texel);
    for (int c = 0; c < 3; ++c) CHECK(fromTexel[c] == doctest::Approx(composite[c]).epsilon(1e-9));
    cloudy += texel.w > 0.1;
  }
  CHECK(cloudy > 10);
}
