// The pattern layer (shaders/pattern.glsl): ambiguity and clouds. Each case measures the
// property it names on real values, with the tolerance stated where it is not exact.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "sky_core/pattern.h"
#include "sky_core/style_json.h"
#include "test_support.h"

using namespace sky;
using test::azEl;
using test::luminance;

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
const glm::vec3 kUp(0.0f, 1.0f, 0.0f);

// PatternParams is large (14 KB in float, 28 KB in double): tests keep it on the heap.
struct Pattern {
  std::unique_ptr<dbl::PatternParams> precise;
  std::unique_ptr<gpu::PatternParams> single;
  PatternPackingReport report;
};

Pattern makePattern(const Style& s) {
  Pattern p;
  p.precise = std::make_unique<dbl::PatternParams>(makePatternParams(s, &p.report));
  p.single = std::make_unique<gpu::PatternParams>(toFloat(*p.precise));
  return p;
}

// Evenly spread unit directions (Fibonacci sphere); `upperOnly` keeps the sky half.
std::vector<glm::vec3> fibonacciDirections(int n, bool upperOnly = false) {
  std::vector<glm::vec3> out;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = upperOnly ? 1.0 - (i + 0.5) / n : 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - y * y));
    out.emplace_back(float(r * std::cos(golden * i)), float(y), float(r * std::sin(golden * i)));
  }
  return out;
}

glm::vec3 toF(const glm::dvec3& d) { return glm::vec3(d); }

double angleBetween(const glm::vec3& a, const glm::vec3& b) {
  return 2.0 * std::asin(std::min(0.5 * double(glm::length(glm::dvec3(a) - glm::dvec3(b))), 1.0));
}

bool finiteNonNegative(const glm::vec3& v) { return test::allFiniteNonNegative(glm::dvec3(v)); }

bool sameBits(const glm::vec3& a, const glm::vec3& b) { return std::memcmp(&a, &b, sizeof(a)) == 0; }

// A direction rotated by `angleDeg` from d towards the direction of azimuth `towardsDeg`
// in d's tangent plane (its own east/north frame; the zenith uses +X as east).
glm::dvec3 offsetDirection(const glm::dvec3& d, double angleDeg, double towardsDeg) {
  glm::dvec3 east = glm::cross(glm::dvec3(0, 1, 0), d);
  if (glm::length(east) < 1e-9) east = glm::dvec3(1, 0, 0);
  east = glm::normalize(east);
  const glm::dvec3 north = glm::cross(d, east);
  const double a = angleDeg * kDegToRad, t = towardsDeg * kDegToRad;
  return glm::normalize(d * std::cos(a) + (east * std::cos(t) + north * std::sin(t)) * std::sin(a));
}

Style ambiguityStyle(double radiusDeg, double grainDeg, std::uint32_t seed = 7) {
  Style s;
  s.ambiguity.radiusDeg = radiusDeg;
  s.ambiguity.grainDeg = grainDeg;
  s.ambiguity.seed = seed;
  return s;
}

Style cloudyStyle(double coverage, int octaves = 4) {
  Style s;
  s.clouds.coverage = coverage;
  s.clouds.complexity = octaves;
  s.clouds.density = 1.0;
  return s;
}

CloudShape pointsShape(std::vector<SkyPoint> points, double radiusDeg = 3.0, double strength = 1.0) {
  CloudShape c;
  c.kind = CloudShapeKind::Points;
  c.points = std::move(points);
  c.radiusDeg = radiusDeg;
  c.strength = strength;
  return c;
}

CloudShape splineShape(std::vector<SkyPoint> points, bool closed, bool fill, double widthDeg = 2.0) {
  CloudShape c;
  c.kind = CloudShapeKind::Spline;
  c.points = std::move(points);
  c.closed = closed;
  c.fill = fill;
  c.widthDeg = widthDeg;
  return c;
}

Style winnieThePooh() {
  const StyleLoadResult r = loadStyleFile(std::string(AOAS_SOURCE_DIR) + "/styles/winnie-the-pooh.json");
  REQUIRE(r.ok());
  return *r.style;
}

const CloudShape& firstShapeOfKind(const Style& s, CloudShapeKind kind) {
  for (const CloudShape& c : s.clouds.shapes)
    if (c.kind == kind) return c;
  FAIL("the style has no shape of that kind");
  return s.clouds.shapes.front();
}
}  // namespace

TEST_CASE("pattern: the same style gives bit-identical output twice") {
  Style s = winnieThePooh();
  s.ambiguity.radiusDeg = 3.0;
  s.ambiguity.grainDeg = 1.5;
  s.clouds.coverage = 0.4;
  REQUIRE(patternEnabled(s));
  const SkyEvaluator sky1(s), sky2(s);
  const Pattern a = makePattern(s), b = makePattern(s);
  CHECK(std::memcmp(a.single.get(), b.single.get(), sizeof(gpu::PatternParams)) == 0);
  int compared = 0;
  for (const glm::vec3& d : fibonacciDirections(2000)) {
    const glm::vec3 la = gpu::patternedSkyRadiance(sky1.floatParams(), *a.single, d, kUp);
    const glm::vec3 lb = gpu::patternedSkyRadiance(sky2.floatParams(), *b.single, d, kUp);
    CHECK(sameBits(la, lb));
    compared += finiteNonNegative(la);
  }
  CHECK(compared == 2000);
}

TEST_CASE("pattern: disabled layer is skyRadiance bit for bit (default style, zero coverage, zero strength)") {
  Style plain;
  CHECK_FALSE(patternEnabled(plain));
  Style inert = plain;
  inert.clouds.coverage = 0.0;
  inert.clouds.shapes = {pointsShape({{0, 45}}, 5.0, 0.0), splineShape({}, true, true)};
  CHECK_FALSE(patternEnabled(inert));
  Style invisible = cloudyStyle(0.8);
  invisible.clouds.density = 0.0;
  CHECK_FALSE(patternEnabled(invisible));
  for (const Style& s : {plain, inert, invisible}) {
    for (ModelTier tier : test::kFastTiers) {
      for (GroundMode ground : {GroundMode::Lit, GroundMode::Horizon, GroundMode::Color}) {
        Style t = s;
        t.ground.mode = ground;
        const SkyEvaluator sky(t, tier);
        const TransmittanceTableScope tables = sky.tablesInScope();
        const Pattern q = makePattern(t);
        CHECK(q.single->cloudsEnabled == 0);
        CHECK(q.single->ambiguityRadius == 0.0f);
        std::vector<glm::vec3> dirs = fibonacciDirections(400);
        dirs.push_back(glm::vec3(sky.floatParams().sunDirection));  // the disk
        for (const glm::vec3& d : dirs)
          CHECK(sameBits(gpu::patternedSkyRadiance(sky.floatParams(), *q.single, d, kUp),
                         gpu::skyRadiance(sky.floatParams(), d, kUp)));
      }
    }
  }
}

TEST_CASE("ambiguity: radius 0 is the identity, bit for bit") {
  const Pattern q = makePattern(ambiguityStyle(0.0, 2.0));
  for (const glm::vec3& d : fibonacciDirections(1000)) CHECK(sameBits(gpu::ambiguousDirection(*q.single, d), d));
  // With clouds on, radius 0 still leaves the sky under them untouched.
  Style s = cloudyStyle(0.5);
  const SkyEvaluator sky(s);
  const Pattern clouds = makePattern(s);
  for (const glm::vec3& d : fibonacciDirections(300)) {
    const gpu::CloudLayer c = gpu::cloudLayer(sky.floatParams(), *clouds.single, d, kUp);
    const glm::vec3 expected = c.alpha > 0.0f ? gpu::compositeCloudLayer(gpu::skyRadiance(sky.floatParams(), d, kUp), c)
                                              : gpu::skyRadiance(sky.floatParams(), d, kUp);
    CHECK(sameBits(gpu::patternedSkyRadiance(sky.floatParams(), *clouds.single, d, kUp), expected));
  }
}

TEST_CASE("ambiguity: the perturbed direction stays within the radius and does move") {
  for (double radiusDeg : {0.5, 4.0, 30.0, 90.0}) {
    CAPTURE(radiusDeg);
    const Pattern q = makePattern(ambiguityStyle(radiusDeg, 2.0));
    const double radius = radiusDeg * kDegToRad;
    std::vector<double> angles;
    for (const glm::vec3& d : fibonacciDirections(20000)) {
      const glm::vec3 dp = gpu::ambiguousDirection(*q.single, d);
      CHECK(std::abs(glm::length(dp) - 1.0f) < 1e-6f);
      angles.push_back(angleBetween(d, dp));
      // The double build computes the same field.
      const glm::dvec3 dd = dbl::ambiguousDirection(*q.precise, glm::dvec3(d));
      CHECK(angleBetween(dp, glm::vec3(dd)) < 1e-4 * std::max(radius, 1.0));
    }
    std::sort(angles.begin(), angles.end());
    // Float rounding of the rotation: 1e-6 rad.
    CHECK(angles.back() <= radius + 1e-6);
    // Measured: median 2/3 of the radius, a sixth of directions at the full radius.
    CHECK(angles[angles.size() / 2] == doctest::Approx(0.66 * radius).epsilon(0.1));
    CHECK(angles[angles.size() * 95 / 100] > 0.99 * radius);
  }
}

TEST_CASE("ambiguity: d' is continuous across every cube-face edge") {
  const Style s = ambiguityStyle(4.0, 2.0);
  const Pattern q = makePattern(s);
  const SkyEvaluator sky(s, ModelTier::Integrated);
  const float eps = 1e-4f;  // the two sides are ~1.4e-4 rad apart
  double worstJump = 0.0, worstRadianceJump = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      if (i == j) continue;
      const int k = 3 - i - j;
      for (float si : {-1.0f, 1.0f})
        for (float sj : {-1.0f, 1.0f})
          for (float t : {-0.7f, 0.0f, 0.31f, 0.9f}) {
            glm::vec3 a(0.0f), b(0.0f);
            a[i] = si;  // on face i
            a[j] = sj * (1.0f - eps);
            a[k] = t;
            b[i] = si * (1.0f - eps);  // on face j
            b[j] = sj;
            b[k] = t;
            a = glm::normalize(a), b = glm::normalize(b);
            worstJump = std::max(worstJump, angleBetween(gpu::ambiguousDirection(*q.single, a),
                                                          gpu::ambiguousDirection(*q.single, b)));
            if (a.y > 0.05f && b.y > 0.05f) {
              const glm::dvec3 la(gpu::patternedSkyRadiance(sky.floatParams(), *q.single, a, kUp));
              const glm::dvec3 lb(gpu::patternedSkyRadiance(sky.floatParams(), *q.single, b, kUp));
              worstRadianceJump = std::max(worstRadianceJump, test::maxRelativeDifference(la, lb, 1e-6));
            }
          }
    }
  // A seam would jump by a sizeable part of the 0.07 rad radius; the field's slope gives
  // at most ~8x the 1.4e-4 rad separation.
  CHECK(worstJump < 2e-3);
  CHECK(worstRadianceJump < 1e-2);
}

TEST_CASE("ambiguity: the grain sets the pattern's size in degrees, whatever the sampling") {
  // Mean change of the offset d' - d between directions `separation` apart, relative to its
  // change between uncorrelated directions: ~0 well inside a grain, ~1 beyond it.
  auto relativeChange = [](double grainDeg, double separationDeg) {
    const Pattern q = makePattern(ambiguityStyle(1.0, grainDeg, 3));
    double near = 0.0, far = 0.0;
    const std::vector<glm::vec3> dirs = fibonacciDirections(4000);
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const glm::dvec3 d(dirs[i]);
      const glm::dvec3 o = glm::dvec3(gpu::ambiguousDirection(*q.single, dirs[i])) - d;
      const glm::vec3 e = toF(offsetDirection(d, separationDeg, 37.0 * double(i)));
      const glm::vec3 f = toF(offsetDirection(d, 10.0 * grainDeg, 37.0 * double(i)));
      near += glm::length(o - (glm::dvec3(gpu::ambiguousDirection(*q.single, e)) - glm::dvec3(e)));
      far += glm::length(o - (glm::dvec3(gpu::ambiguousDirection(*q.single, f)) - glm::dvec3(f)));
    }
    return near / far;
  };
  for (double grain : {1.0, 4.0}) {
    CAPTURE(grain);
    CHECK(relativeChange(grain, grain / 8.0) < 0.3);
    CHECK(relativeChange(grain, 3.0 * grain) > 0.8);
  }
  // Self-similar: the same fraction of a grain gives the same change for 1 and 4 degrees.
  CHECK(relativeChange(1.0, 0.25) == doctest::Approx(relativeChange(4.0, 1.0)).epsilon(0.1));
  // A coarse and a fine lattice of directions agree where they meet (no pixel in the
  // formula): the fine lattice's every 4th node is the coarse lattice's node.
  const Pattern q = makePattern(ambiguityStyle(2.0, 1.0));
  for (int i = 0; i <= 16; ++i)
    for (int j = 0; j <= 8; ++j) {
      const glm::vec3 coarse = toF(azEl(360.0 * (i / 16.0), -90.0 + 180.0 * (j / 8.0)));
      const glm::vec3 fine = toF(azEl(360.0 * ((4 * i) / 64.0), -90.0 + 180.0 * ((4 * j) / 32.0)));
      CHECK(sameBits(gpu::ambiguousDirection(*q.single, coarse), gpu::ambiguousDirection(*q.single, fine)));
    }
}

TEST_CASE("ambiguity: the sun disk stays at its place and is not smeared") {
  const Style s = ambiguityStyle(5.0, 1.0);
  for (ModelTier tier : test::kFastTiers) {
    CAPTURE(toString(tier));
    const SkyEvaluator sky(s, tier);
    const TransmittanceTableScope tables = sky.tablesInScope();
    const Pattern q = makePattern(s);
    const glm::vec3 sun(sky.floatParams().sunDirection);
    const double disk = luminance(glm::dvec3(gpu::skyRadiance(sky.floatParams(), sun, kUp)));
    // At the sun's centre: the disk (the perturbed sky adds only a little).
    const double centre = luminance(glm::dvec3(gpu::patternedSkyRadiance(sky.floatParams(), *q.single, sun, kUp)));
    CHECK(centre == doctest::Approx(disk).epsilon(0.01));
    // Around it, within the ambiguity radius, never any part of the disk.
    double brightest = 0.0;
    for (int i = 0; i < 3000; ++i) {
      const glm::vec3 d = toF(offsetDirection(glm::dvec3(sun), 0.5 + 3.5 * (i % 50) / 49.0, 360.0 * i / 3000.0 * 7.0));
      brightest = std::max(brightest, luminance(glm::dvec3(gpu::patternedSkyRadiance(sky.floatParams(), *q.single, d, kUp))));
    }
    CHECK(brightest < 1e-2 * disk);
  }
}

TEST_CASE("clouds: more octaves add high-frequency energy") {
  // Mean squared difference of the noise between directions scale/2000 apart (well inside
  // the finest octave's cell, where the difference measures the gradient).
  std::vector<double> msd;
  for (int octaves = 1; octaves <= 8; ++octaves) {
    const Pattern q = makePattern(cloudyStyle(0.5, octaves));
    double sum = 0.0;
    const std::vector<glm::vec3> dirs = fibonacciDirections(5000);
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const glm::vec3 e = toF(offsetDirection(glm::dvec3(dirs[i]), 20.0 / 2000.0, 53.0 * double(i)));
      const double du = gpu::cloudNoiseField(*q.single, dirs[i]) - gpu::cloudNoiseField(*q.single, e);
      sum += du * du;
    }
    msd.push_back(sum / double(dirs.size()));
  }
  for (int k = 1; k < 8; ++k) {
    CAPTURE(k);
    CHECK(msd[std::size_t(k)] > 1.05 * msd[std::size_t(k - 1)]);
  }
  CHECK(msd[7] > 3.0 * msd[0]);
}

TEST_CASE("clouds: coverage is the fraction of sky with cloud, at every complexity") {
  for (int octaves : {1, 4, 8})
    for (double coverage : {0.2, 0.5, 0.8}) {
      CAPTURE(octaves);
      CAPTURE(coverage);
      Style s = cloudyStyle(coverage, octaves);
      s.clouds.scaleDeg = 8.0;  // many clouds on the sphere, so the fraction is well sampled
      const Pattern q = makePattern(s);
      int cloudy = 0;
      const std::vector<glm::vec3> dirs = fibonacciDirections(20000);
      for (const glm::vec3& d : dirs) cloudy += gpu::cloudDensity(*q.single, d) > 0.0f;
      CHECK(double(cloudy) / double(dirs.size()) == doctest::Approx(coverage).epsilon(0.1));
    }
}

TEST_CASE("clouds: zero coverage and no shapes give the clear sky, bit for bit, ambiguity on or off") {
  for (double radius : {0.0, 3.0}) {
    Style clear = ambiguityStyle(radius, 1.0);
    Style noCover = clear;
    noCover.clouds.coverage = 0.0;
    noCover.clouds.density = 5.0;
    noCover.clouds.complexity = 8;
    const SkyEvaluator sky(clear);
    const Pattern a = makePattern(clear), b = makePattern(noCover);
    CHECK(b.single->cloudsEnabled == 0);
    for (const glm::vec3& d : fibonacciDirections(500)) {
      CHECK(gpu::cloudLayer(sky.floatParams(), *b.single, d, kUp).alpha == 0.0f);
      CHECK(sameBits(gpu::patternedSkyRadiance(sky.floatParams(), *b.single, d, kUp),
                     gpu::patternedSkyRadiance(sky.floatParams(), *a.single, d, kUp)));
    }
  }
}

TEST_CASE("shapes: inside a filled heart is cloud, far outside is clear") {
  const Style s = winnieThePooh();
  const CloudShape& heart = firstShapeOfKind(s, CloudShapeKind::Spline);
  REQUIRE(heart.closed);
  REQUIRE(heart.fill);
  Style only = s;
  only.clouds.coverage = 0.0;
  only.clouds.shapes = {heart};
  const Pattern q = makePattern(only);
  REQUIRE(q.report.splinesPacked == 1);
  CHECK(q.report.segmentsPerSpan == kSplineSegmentsPerSpan);
  CHECK(q.single->cloudSplineFill[0].w != float(gpu::kCloudFillNone));
  for (const SkyPoint& inside : std::vector<SkyPoint>{{18, 30}, {15, 33}, {21, 33}, {18, 26.5}, {13, 34}, {23, 34}}) {
    CAPTURE(inside.azimuthDeg);
    CAPTURE(inside.elevationDeg);
    const glm::vec3 d = toF(azEl(inside.azimuthDeg, inside.elevationDeg));
    CHECK(gpu::cloudShapeMask(*q.single, d) == doctest::Approx(heart.strength));
    CHECK(gpu::cloudDensity(*q.single, d) >= 0.5f * float(heart.strength));
  }
  for (const SkyPoint& outside : std::vector<SkyPoint>{{18, 45}, {5, 30}, {32, 30}, {18, 18}, {198, 30}, {18, -31}}) {
    CAPTURE(outside.azimuthDeg);
    CAPTURE(outside.elevationDeg);
    const glm::vec3 d = toF(azEl(outside.azimuthDeg, outside.elevationDeg));
    CHECK(gpu::cloudShapeMask(*q.single, d) == 0.0f);
    CHECK(gpu::cloudDensity(*q.single, d) == 0.0f);
  }
  // The outline reads at the control points; unfilled, the inside is clear.
  CloudShape outline = heart;
  outline.fill = false;
  only.clouds.shapes = {outline};
  const Pattern stroke = makePattern(only);
  CHECK(gpu::cloudShapeMask(*stroke.single, toF(azEl(18, 30))) == 0.0f);
  for (const SkyPoint& p : heart.points) CHECK(gpu::cloudShapeMask(*stroke.single, toF(azEl(p.azimuthDeg, p.elevationDeg))) == doctest::Approx(1.0).epsilon(1e-3));
  // Half a stroke width (1 degree) off the curve: clear (the tip points straight down).
  CHECK(gpu::cloudShapeMask(*stroke.single, toF(azEl(18, 24.35 - 1.5))) == 0.0f);
  // Filled or not, the float mask agrees with the double one.
  for (const glm::vec3& d : fibonacciDirections(3000, true))
    CHECK(std::abs(gpu::cloudShapeMask(*q.single, d) - dbl::cloudShapeMask(*q.precise, glm::dvec3(d))) < 1e-3);
}

TEST_CASE("shapes: a point blob falls off smoothly with angular distance") {
  Style s;
  s.clouds.shapes = {pointsShape({{40, 30}}, 6.0, 2.0)};
  const Pattern q = makePattern(s);
  REQUIRE(q.report.blobsPacked == 1);
  const glm::dvec3 centre = azEl(40, 30);
  double previous = 2.0 + 1e-6;
  for (double fraction : {0.0, 0.1, 0.25, 0.5, 0.75, 0.9}) {
    CAPTURE(fraction);
    for (double towards : {0.0, 90.0, 200.0}) {
      const float m = gpu::cloudShapeMask(*q.single, toF(offsetDirection(centre, 6.0 * fraction, towards)));
      // 2 (1 - smoothstep(0, 1, x)), x = angle / radius
      const double x = fraction;
      CHECK(m == doctest::Approx(2.0 * (1.0 - x * x * (3.0 - 2.0 * x))).epsilon(2e-3));
    }
    const float m = gpu::cloudShapeMask(*q.single, toF(offsetDirection(centre, 6.0 * fraction, 0.0)));
    CHECK(m < previous);
    previous = m;
  }
  CHECK(gpu::cloudShapeMask(*q.single, toF(offsetDirection(centre, 6.01, 10.0))) == 0.0f);
  CHECK(gpu::cloudShapeMask(*q.single, toF(offsetDirection(centre, 30.0, 10.0))) == 0.0f);
}

TEST_CASE("shapes: the smiley's eyes peak where their points say, and its mouth is an arc below them") {
  const Style s = winnieThePooh();
  const CloudShape& smiley = firstShapeOfKind(s, CloudShapeKind::Points);
  REQUIRE(smiley.points.size() == 2);
  const Pattern q = makePattern(s);
  for (const SkyPoint& p : smiley.points) {
    CAPTURE(p.azimuthDeg);
    CAPTURE(p.elevationDeg);
    const glm::dvec3 centre = azEl(p.azimuthDeg, p.elevationDeg);
    const float peak = gpu::cloudShapeMask(*q.single, toF(centre));
    CHECK(peak == doctest::Approx(smiley.strength));
    for (double towards = 0.0; towards < 360.0; towards += 45.0) {
      const float near = gpu::cloudShapeMask(*q.single, toF(offsetDirection(centre, 0.3, towards)));
      CHECK(near < peak);
      CHECK(near > 0.9f * peak);
      CHECK(gpu::cloudShapeMask(*q.single, toF(offsetDirection(centre, smiley.radiusDeg + 0.01, towards))) == 0.0f);
    }
  }
  // Between the eyes (5 degrees from each, radius 3): clear.
  CHECK(gpu::cloudShapeMask(*q.single, toF(azEl(-17.0, 38.0))) == 0.0f);
  // The mouth: an open spline whose middle sits lower than its corners (a smile), cloud along
  // it, clear between it and the eyes.
  const CloudShape* open = nullptr;
  for (const CloudShape& c : s.clouds.shapes)
    if (c.kind == CloudShapeKind::Spline && !c.closed && !open) open = &c;
  REQUIRE(open != nullptr);
  const CloudShape& mouth = *open;
  REQUIRE(mouth.points.size() >= 3);
  const SkyPoint& middle = mouth.points[mouth.points.size() / 2];
  CHECK(middle.elevationDeg < mouth.points.front().elevationDeg - 2.0);
  CHECK(middle.elevationDeg < mouth.points.back().elevationDeg - 2.0);
  CHECK(gpu::cloudShapeMask(*q.single, toF(azEl(middle.azimuthDeg, middle.elevationDeg))) > 0.9f);
  CHECK(gpu::cloudShapeMask(*q.single, toF(azEl(middle.azimuthDeg, middle.elevationDeg + 4.0))) == 0.0f);
}

TEST_CASE("shapes: degenerate shapes pack and render finite") {
  const std::vector<std::pair<const char*, CloudShape>> cases = {
      {"points without points", pointsShape({})},
      {"spline without points", splineShape({}, false, false)},
      {"spline of one point", splineShape({{10, 30}}, false, false)},
      {"closed filled spline of one point", splineShape({{10, 30}}, true, true)},
      {"repeated points", splineShape({{10, 30}, {10, 30}, {10, 30}, {20, 30}, {20, 30}}, false, false)},
      {"closed spline of two points", splineShape({{10, 30}, {25, 35}}, true, true)},
      {"all points equal, closed and filled", splineShape({{5, 5}, {5, 5}, {5, 5}, {5, 5}}, true, true)},
      {"figure eight", splineShape({{0, 20}, {10, 30}, {20, 20}, {10, 10}, {0, 20}, {-10, 30}, {-20, 20}, {-10, 10}}, true, true)},
      {"star (self-intersecting)", splineShape({{0, 50}, {20, 20}, {-25, 40}, {25, 40}, {-20, 20}}, true, true)},
      {"points at the zenith", splineShape({{0, 90}, {90, 90}, {45, 80}, {200, 90}}, true, true)},
      {"blob at the zenith", pointsShape({{123, 90}})},
      {"below the horizon", splineShape({{0, -30}, {40, -10}, {80, -45}}, true, true)},
      {"antipodal neighbours", splineShape({{0, 0}, {180, 0}, {0, 0}}, false, false)},
      {"around the horizon", splineShape({{0, 10}, {90, 10}, {180, 10}, {270, 10}}, true, true)},
      {"great circle", splineShape({{0, 0}, {90, 0}, {180, 0}, {270, 0}}, true, true)},
  };
  std::vector<glm::vec3> dirs = fibonacciDirections(1500);
  dirs.push_back(kUp);
  dirs.push_back(-kUp);
  for (const auto& entry : cases) {
    const char* name = entry.first;
    const CloudShape& shape = entry.second;
    CAPTURE(name);
    Style s;
    s.clouds.shapes = {shape};
    s.ambiguity.radiusDeg = 2.0;
    for (const SkyPoint& p : shape.points) dirs.push_back(toF(azEl(p.azimuthDeg, p.elevationDeg)));
    const Pattern q = makePattern(s);
    const SkyEvaluator sky(s);
    bool allFinite = true;
    for (const glm::vec3& d : dirs) {
      const float m = gpu::cloudShapeMask(*q.single, d);
      allFinite = allFinite && std::isfinite(m) && m >= 0.0f;
      allFinite = allFinite && finiteNonNegative(gpu::patternedSkyRadiance(sky.floatParams(), *q.single, d, kUp));
    }
    CHECK(allFinite);
  }
  // A filled loop around the horizon covers the sky above it.
  Style ring;
  ring.clouds.shapes = {splineShape({{0, 10}, {90, 10}, {180, 10}, {270, 10}}, true, true)};
  const Pattern r = makePattern(ring);
  CHECK(gpu::cloudShapeMask(*r.single, kUp) == 1.0f);
  CHECK(gpu::cloudShapeMask(*r.single, toF(azEl(45, -30))) == 0.0f);
}

TEST_CASE("pattern: values the loader would refuse (NaN, infinities) still render finite") {
  const double nan = std::nan(""), inf = HUGE_VAL;
  Style s;
  s.ambiguity.radiusDeg = inf;
  s.ambiguity.grainDeg = nan;
  s.clouds.coverage = inf;
  s.clouds.density = inf;
  s.clouds.scaleDeg = 0.0;
  s.clouds.softness = nan;
  s.clouds.complexity = 1000;
  s.clouds.color = {nan, inf, -1.0};
  s.clouds.shapes = {pointsShape({{nan, 10}, {20, 30}}, nan, inf), splineShape({{inf, 0}, {10, 20}, {30, 40}, {nan, nan}}, true, true, inf)};
  const Pattern q = makePattern(s);
  CHECK(q.single->ambiguityRadius == doctest::Approx(3.14159265f));
  CHECK(q.single->cloudOctaves == gpu::kMaxCloudOctaves);
  CHECK(q.report.blobsPacked == 1);
  const SkyEvaluator sky{Style{}};
  bool allFinite = true;
  for (const glm::vec3& d : fibonacciDirections(500))
    allFinite = allFinite && finiteNonNegative(gpu::patternedSkyRadiance(sky.floatParams(), *q.single, d, kUp));
  CHECK(allFinite);
}

TEST_CASE("shapes: more than fits is packed within the limits and reported") {
  Style s;
  std::vector<SkyPoint> many;
  for (int i = 0; i < 256; ++i) many.push_back({360.0 * i / 256.0, 20.0 + 10.0 * std::sin(i * 0.3)});
  s.clouds.shapes = {pointsShape(many, 1.0)};
  for (int k = 0; k < 63; ++k) s.clouds.shapes.push_back(splineShape(many, k % 2 == 0, k % 3 == 0, 1.0));
  const Pattern q = makePattern(s);
  CHECK(q.report.blobsPacked == gpu::kMaxCloudBlobs);
  CHECK(q.report.blobsDropped == 256 - gpu::kMaxCloudBlobs);
  CHECK(q.report.splinesPacked + q.report.splinesDropped == 63);
  CHECK(q.report.splinesPacked >= 50);
  CHECK(q.report.splinesThinned > 0);
  CHECK(q.report.verticesPacked <= gpu::kMaxCloudVertices);
  const SkyEvaluator sky(s);
  bool allFinite = true;
  for (const glm::vec3& d : fibonacciDirections(300)) allFinite = allFinite && finiteNonNegative(gpu::patternedSkyRadiance(sky.floatParams(), *q.single, d, kUp));
  CHECK(allFinite);
  // The heart (closed, 14 spans) and the mouth (open, 4 spans) are tessellated at the full density.
  const Pattern heart = makePattern(winnieThePooh());
  CHECK(heart.report.segmentsPerSpan == kSplineSegmentsPerSpan);
  CHECK(heart.report.verticesPacked == (14 * kSplineSegmentsPerSpan + 1) + (4 * kSplineSegmentsPerSpan + 1));
  CHECK(heart.report.blobsDropped + heart.report.splinesDropped + heart.report.splinesThinned == 0);
}

TEST_CASE("splines: centripetal Catmull-Rom through the points, on the sphere") {
  const std::vector<glm::dvec3> points = {azEl(0, 20), azEl(10, 30), azEl(20, 25), azEl(35, 40)};
  const std::vector<glm::dvec3> open = tessellateCloudSpline(points, false, 8);
  REQUIRE(open.size() == 3 * 8 + 1);
  for (std::size_t i = 0; i < points.size(); ++i) CHECK(glm::length(open[8 * i] - points[i]) < 1e-12);
  for (const glm::dvec3& v : open) CHECK(glm::length(v) == doctest::Approx(1.0).epsilon(1e-12));
  // Neighbouring samples are close: no loops or cusps (centripetal: none within a span).
  for (std::size_t i = 0; i + 1 < open.size(); ++i) CHECK(glm::length(open[i + 1] - open[i]) < 0.06);
  const std::vector<glm::dvec3> closed = tessellateCloudSpline(points, true, 8);
  REQUIRE(closed.size() == 4 * 8 + 1);
  CHECK(glm::length(closed.back() - closed.front()) == 0.0);
  CHECK(tessellateCloudSpline({}, true, 8).empty());
  CHECK(tessellateCloudSpline({points[0], points[0]}, false, 8).size() == 2);
}

TEST_CASE("lighting: clouds turn orange at sunset") {
  for (ModelTier tier : test::kFastTiers) {
    CAPTURE(toString(tier));
    auto redOverBlue = [tier](double sunElevation, double viewAzimuth) {
      Style s = cloudyStyle(1.0);
      s.clouds.softness = 1.0;
      s.sun.elevationDeg = sunElevation;
      const SkyEvaluator sky(s, tier);
      const TransmittanceTableScope table(sky.transmittanceTable());  // lut: the model reads its table
      const Pattern q = makePattern(s);
      // Average over a patch of sky so the noise does not decide.
      glm::dvec3 sum(0.0);
      for (int i = 0; i < 50; ++i) {
        const glm::vec3 d = toF(offsetDirection(azEl(viewAzimuth, 40.0), 10.0 * (i % 7) / 6.0, 360.0 * i / 50.0));
        const gpu::CloudLayer c = gpu::cloudLayer(sky.floatParams(), *q.single, d, kUp);
        sum += glm::dvec3(c.radiance) * double(c.alpha);
      }
      REQUIRE(sum.z > 0.0);
      return sum.x / sum.z;
    };
    for (double azimuth : {0.0, 90.0, 180.0}) {
      CAPTURE(azimuth);
      const double noon = redOverBlue(60.0, azimuth), sunset = redOverBlue(2.0, azimuth);
      CHECK(sunset > 1.5 * noon);
      CHECK(sunset > 1.0);  // more red than blue: orange
    }
  }
}

TEST_CASE("lighting: a cloud in front of the sun dims the disk, and thin cloud near the sun shines") {
  Style s;
  s.clouds.density = 2.0;
  s.clouds.shapes = {pointsShape({{s.sun.azimuthDeg, s.sun.elevationDeg}}, 3.0, 2.0)};
  const SkyEvaluator sky(s);
  const Pattern q = makePattern(s);
  const glm::vec3 sun(sky.floatParams().sunDirection);
  const gpu::CloudLayer c = gpu::cloudLayer(sky.floatParams(), *q.single, sun, kUp);
  CHECK(c.alpha > 0.99f);
  const double clear = luminance(glm::dvec3(gpu::skyRadiance(sky.floatParams(), sun, kUp)));
  const double covered = luminance(glm::dvec3(gpu::patternedSkyRadiance(sky.floatParams(), *q.single, sun, kUp)));
  CHECK(covered < 0.02 * clear);
  CHECK(covered > 0.0);
  // Silver lining: the forward lobe makes the cloud's thin edge near the sun brighter than
  // the same cloud seen away from the sun, and brighter than its own dense core.
  const glm::dvec3 sunD(sun);
  const gpu::CloudLayer edge = gpu::cloudLayer(sky.floatParams(), *q.single, toF(offsetDirection(sunD, 2.7, 90.0)), kUp);
  const gpu::CloudLayer core = gpu::cloudLayer(sky.floatParams(), *q.single, toF(offsetDirection(sunD, 0.5, 90.0)), kUp);
  CHECK(luminance(glm::dvec3(edge.radiance)) > 2.0 * luminance(glm::dvec3(core.radiance)));
  Style away = s;
  away.clouds.shapes = {pointsShape({{s.sun.azimuthDeg + 180.0, s.sun.elevationDeg}}, 3.0, 2.0)};
  const Pattern qa = makePattern(away);
  const gpu::CloudLayer awayEdge = gpu::cloudLayer(sky.floatParams(), *qa.single,
                                                   toF(offsetDirection(azEl(s.sun.azimuthDeg + 180.0, s.sun.elevationDeg), 2.7, 90.0)), kUp);
  CHECK(luminance(glm::dvec3(edge.radiance)) > 5.0 * luminance(glm::dvec3(awayEdge.radiance)));
}

TEST_CASE("clouds: none below the horizon, fading out towards it") {
  Style s = cloudyStyle(1.0);
  s.clouds.softness = 1.0;
  const SkyEvaluator sky(s);
  const Pattern q = makePattern(s);
  double low = 0.0, high = 0.0;
  for (double az = 0.0; az < 360.0; az += 3.0) {
    for (double el : {-0.01, -5.0, -60.0}) CHECK(gpu::cloudLayer(sky.floatParams(), *q.single, toF(azEl(az, el)), kUp).alpha == 0.0f);
    CHECK(gpu::cloudLayer(sky.floatParams(), *q.single, toF(azEl(az, 0.0)), kUp).alpha == 0.0f);
    low += gpu::cloudLayer(sky.floatParams(), *q.single, toF(azEl(az, 1.0)), kUp).alpha;
    high += gpu::cloudLayer(sky.floatParams(), *q.single, toF(azEl(az, 10.0)), kUp).alpha;
  }
  CHECK(low < 0.3 * high);
  CHECK(high > 0.0);
}
