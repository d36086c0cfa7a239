// The path-traced cloud reference (sky_core/path_tracer.h, PathTracerOptions::clouds): its first
// order against a quadrature of the same cloud's single scattering, written here independently
// (fine steps through the layer, the cloud's shadow by a march towards the sun); deterministic for
// a seed; a layer with no cloud is the clear sky to the bit; finite at the extremes.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sky_core/evaluator.h"
#include "sky_core/lut.h"
#include "sky_core/path_tracer.h"
#include "sky_core/pattern.h"
#include "sky_core/reference.h"
#include "sky_core/sky_params.h"
#include "sky_core/style_json.h"
#include "test_support.h"

using namespace sky;
using test::azEl;
using test::luminance;

namespace {
constexpr double kPi = 3.14159265358979323846;

Style presetStyle(const std::string& name) {
  StyleLoadResult r = loadStyleFile(std::string(AOAS_SOURCE_DIR) + "/styles/" + name);
  REQUIRE(r.ok());
  Style s = *r.style;
  s.sun.disk.visible = false;
  return s;
}

// Along x + t w from tA to tB: the sum of f(t) dt by the midpoint rule, steps of at most `step`.
template <class F>
void march(double tA, double tB, double step, F&& f) {
  if (!(tB > tA)) return;
  const int n = std::max(1, int(std::ceil((tB - tA) / step)));
  const double dt = (tB - tA) / n;
  for (int i = 0; i < n; ++i) f(tA + (i + 0.5) * dt, dt);
}

// The distance along x + t w (|w| = 1) to the sphere of radius S, leaving it (the far root).
double exitDistance(const glm::dvec3& x, const glm::dvec3& w, double S) {
  const double b = glm::dot(x, w), c = glm::dot(x, x) - S * S;
  return -b + std::sqrt(std::max(b * b - c, 0.0));
}

// The single scattering of air and cloud along d (upwards, from a viewer below the layer):
// sigma_s P E T_sun T_cloud(sun) T(view), midpoint steps of 4 m through the layer and 100 m
// elsewhere, the cloud's optical depth towards the sun by 8 m steps to the layer's top.
glm::dvec3 singleScatteringQuadrature(const dbl::SkyParams& p, const dbl::PatternParams& q, double lod, const glm::dvec3& d) {
  const double R = p.planetRadius, h = p.viewerAltitude, base = q.cloudBaseKm, thick = q.cloudThicknessKm;
  const double sigma = q.cloudOpticalDepth / thick;
  const glm::dvec3 x0(0.0, R + h, 0.0), sun = p.sunDirection;
  const glm::dvec3 albedo(q.cloudTint);
  auto cloudExtinction = [&](const glm::dvec3& y) {
    const double hf = (glm::length(y) - R - base) / thick;
    if (!(hf > 0.0) || !(hf < 1.0)) return 0.0;
    return sigma * dbl::cloudLayerDensityAt(q, glm::dvec3(y.x, y.y - R, y.z), hf, h, lod);
  };
  const double nu = glm::dot(d, sun);
  const double phaseR = dbl::rayleighPhase(nu), phaseM = dbl::cornetteShanksPhase(p.mieG, nu), phaseC = dbl::cloudPhase(nu);
  // (A viewer inside the layer starts in it: its base is behind the viewer.)
  const double tBase = h > base ? 0.0 : exitDistance(x0, d, R + base), tTop = exitDistance(x0, d, R + base + thick);
  const double tEnd = exitDistance(x0, d, R + p.atmosphereHeight);
  glm::dvec3 depth(0.0), L(0.0);
  auto step = [&](double t, double dt) {
    const glm::dvec3 y = x0 + d * t;
    const double alt = glm::length(y) - R;
    const double rR = dbl::rayleighDensity(p, alt), rM = dbl::mieDensity(p, alt), rO = dbl::ozoneDensity(p, alt);
    const double c = cloudExtinction(y);
    const glm::dvec3 extinction = p.rayleighScattering * rR + p.mieExtinction * rM + p.ozoneAbsorption * rO + glm::dvec3(c);
    const glm::dvec3 T = glm::exp(-(depth + extinction * (0.5 * dt)));
    double shadow = 0.0;
    march(0.0, exitDistance(y, sun, R + base + thick), 0.008, [&](double s, double ds) { shadow += cloudExtinction(y + sun * s) * ds; });
    const glm::dvec3 E = p.sunIlluminance * referenceSunTransmittance(p, alt, glm::dot(y / glm::length(y), sun)) * std::exp(-shadow);
    L += T * (p.rayleighScattering * rR * phaseR + p.mieScattering * rM * phaseM + albedo * c * phaseC) * E * dt;
    depth += extinction * dt;
  };
  march(0.0, tBase, 0.1, step);
  march(tBase, tTop, 0.004, step);
  march(tTop, tEnd, 0.1, step);
  return L;
}
}  // namespace

TEST_CASE("cloud reference: its first order is a quadrature of the same cloud's single scattering") {
  Style s = presetStyle("cumulus-afternoon.json");
  const dbl::PatternParams q = makePatternParams(s);
  // The path tracer's first order along d against the quadrature, both at the march's detail level.
  auto compare = [&q](const dbl::SkyParams& p, const PathGuide& guide, const glm::dvec3& d, int paths) {
    const double lod = dbl::cloudViewDetailLod(p, q, d, {0, 1, 0});
    const glm::dvec3 want = singleScatteringQuadrature(p, q, lod, d);
    PathTracerOptions o;
    o.guide = &guide;
    o.paths = paths;
    o.maxOrder = 1;
    o.clouds = &q;
    o.cloudLod = lod;
    const PathTracedRadiance got = pathTraceRadiance(p, d, {0, 1, 0}, o);
    for (int k = 0; k < 3; ++k) {
      CAPTURE(k);
      CHECK(std::abs(got.mean[k] - want[k]) <= 4.0 * got.standardError[k] + 5e-3 * want[k]);
    }
    MESSAGE("first order " << got.mean.x << " " << got.mean.y << " " << got.mean.z << " +- " << got.standardError.y
                           << ", quadrature " << want.x << " " << want.y << " " << want.z);
  };
  const dbl::SkyParams p = makeSkyParams(s, ModelTier::Integrated);
  const PathGuide guide = buildPathGuide(p);
  for (const glm::dvec3& d : {azEl(0, 60), azEl(100, 35), azEl(200, 75)}) compare(p, guide, d, 6000);
  // A viewer inside the layer: the camera's segment starts in the cloud, so every next event,
  // the air's too, is taken at its collisions.
  s.viewer.altitudeKm = 2.2;
  const dbl::SkyParams inside = makeSkyParams(s, ModelTier::Integrated);
  const PathGuide insideGuide = buildPathGuide(inside);
  for (const glm::dvec3& d : {azEl(0, 60), azEl(150, 80)}) compare(inside, insideGuide, d, 8000);
}

TEST_CASE("cloud reference: deterministic for a seed, a layer without cloud is the clear sky to the bit, and every order adds light") {
  Style s = presetStyle("cumulus-afternoon.json");
  const dbl::SkyParams p = makeSkyParams(s, ModelTier::Integrated);
  const dbl::PatternParams q = makePatternParams(s);
  Style clear = s;
  clear.clouds.coverage = 0.0;
  const dbl::PatternParams none = makePatternParams(clear);
  const glm::dvec3 d = azEl(0, 60);
  const PathGuide guide = buildPathGuide(p);
  PathTracerOptions o;
  o.guide = &guide;
  o.paths = 1500;
  const PathTracedRadiance sky = pathTraceRadiance(p, d, {0, 1, 0}, o);
  o.clouds = &none;
  CHECK(pathTraceRadiance(p, d, {0, 1, 0}, o).mean == sky.mean);
  o.clouds = &q;
  const PathTracedRadiance a = pathTraceRadiance(p, d, {0, 1, 0}, o), b = pathTraceRadiance(p, d, {0, 1, 0}, o);
  CHECK(a.mean == b.mean);
  o.maxOrder = 1;
  const PathTracedRadiance first = pathTraceRadiance(p, d, {0, 1, 0}, o);
  for (int k = 0; k < 3; ++k) {
    // Through the cloud most of the light is scattered more than once (measured: 3 x the first order).
    CHECK(a.mean[k] > 2.0 * first.mean[k]);
    CHECK(a.mean[k] != sky.mean[k]);
  }
  MESSAGE("60° up through a cumulus: every order / the first " << a.mean.y / first.mean.y << " (green), clear sky "
                                                               << sky.mean.y << ", clouded " << a.mean.y);
}

TEST_CASE("cloud reference: finite and non-negative at the extremes (density 100, 10 m and 100 km thick, coverage 1, inside the layer, sun -6°)") {
  struct Case {
    double coverage, density, thickness, viewer, sun;
  };
  for (const Case& c : {Case{1.0, 100.0, 0.01, 0.0, 45.0}, Case{1.0, 100.0, 100.0, 0.0, 45.0}, Case{0.6, 2.0, 1.5, 2.0, 20.0},
                        Case{1.0, 3.0, 1.5, 0.0, -6.0}, Case{0.5, 0.001, 1.5, 5.0, 1.0}}) {
    CAPTURE(c.coverage);
    CAPTURE(c.density);
    CAPTURE(c.thickness);
    CAPTURE(c.viewer);
    CAPTURE(c.sun);
    Style s = presetStyle("overcast.json");
    s.clouds.coverage = c.coverage;
    s.clouds.density = c.density;
    s.clouds.layer = {1.5, c.thickness};
    s.viewer.altitudeKm = c.viewer;
    s.sun.elevationDeg = c.sun;
    const dbl::SkyParams p = makeSkyParams(s, ModelTier::Integrated);
    const dbl::PatternParams q = makePatternParams(s);
    const PathGuide guide = buildPathGuide(p);
    PathTracerOptions o;
    o.guide = &guide;
    o.paths = 6;
    o.clouds = &q;
    for (const glm::dvec3& d : {azEl(0, 80), azEl(90, 10), azEl(180, -30)}) {
      const PathTracedRadiance r = pathTraceRadiance(p, d, {0, 1, 0}, o);
      CHECK(test::allFiniteNonNegative(r.mean));
      CHECK(test::allFiniteNonNegative(r.standardError));
    }
  }
}

TEST_CASE("cloud reference: a noon cumulus' bases are darker than its sunlit tops, in the march as in the path tracer") {
  // cumulus-afternoon at 45°, seen from the ground (bases) and from 5 km (tops), through cloud
  // only (the march's opacity above 0.6). These 4 steep directions a side measure the bases at
  // 0.42 of the tops' luminance in the path tracer (1024 paths, ~3 % SE each) and 0.56 in the
  // march. The bounds leave room for the path tracer's noise: both below 0.85, and within 0.25
  // of each other.
  Style s = presetStyle("cumulus-afternoon.json");
  s.sun.elevationDeg = 45.0;
  Style above = s;
  above.viewer.altitudeKm = 5.0;
  const SkyEvaluator below(s, ModelTier::Integrated), over(above, ModelTier::Integrated);
  auto throughCloud = [](const SkyEvaluator& sky, double elevation) {
    std::vector<glm::dvec3> dirs;
    const TransmittanceTableScope scope(sky.transmittanceTable(), nullptr, sky.multipleScatteringTable());
    for (double az = 0; az < 360 && dirs.size() < 4; az += 7)
      for (double e = elevation; std::abs(e) <= 80 && dirs.size() < 4; e += (elevation > 0 ? 9 : -9)) {
        const glm::dvec3 d = azEl(az, e);
        if (gpu::cloudLayerVolume(sky.floatParams(), *sky.floatPattern(), glm::vec3(d), glm::vec3(0, 1, 0)).alpha > 0.6f)
          dirs.push_back(d);
      }
    CAPTURE(elevation);
    REQUIRE(dirs.size() == 4);
    return dirs;
  };
  const std::vector<glm::dvec3> bases = throughCloud(below, 55.0), tops = throughCloud(over, -55.0);
  auto meanLuminance = [](auto&& radiance, const std::vector<glm::dvec3>& dirs) {
    double sum = 0.0;
    for (const glm::dvec3& d : dirs) sum += luminance(radiance(d));
    return sum / double(dirs.size());
  };
  const double marchRatio = meanLuminance([&](const glm::dvec3& d) { return below.radiance(d); }, bases) /
                            meanLuminance([&](const glm::dvec3& d) { return over.radiance(d); }, tops);
  const dbl::SkyParams pBelow = makeSkyParams(s, ModelTier::Integrated), pAbove = makeSkyParams(above, ModelTier::Integrated);
  const dbl::PatternParams q = makePatternParams(s);
  const PathGuide guideBelow = buildPathGuide(pBelow), guideAbove = buildPathGuide(pAbove);
  auto traced = [&](const dbl::SkyParams& p, const PathGuide& guide) {
    return [&p, &guide, &q](const glm::dvec3& d) {
      PathTracerOptions o;
      o.paths = 1024;
      o.guide = &guide;
      o.clouds = &q;
      return pathTraceRadiance(p, d, {0, 1, 0}, o).mean;
    };
  };
  const double tracedRatio = meanLuminance(traced(pBelow, guideBelow), bases) / meanLuminance(traced(pAbove, guideAbove), tops);
  MESSAGE("bases / tops: march " << marchRatio << ", path tracer " << tracedRatio);
  CHECK(marchRatio < 0.85);
  CHECK(tracedRatio < 0.85);
  CHECK(std::abs(marchRatio - tracedRatio) < 0.25);
}
