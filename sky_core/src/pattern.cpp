// Host side of the pattern layer: Style (degrees, artist units) -> PatternParams (unit
// vectors, radians), with the splines tessellated and every shape packed into the fixed
// arrays of pattern_types.glsl.
#include "sky_core/pattern.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>

#include "sky_core/sky_params.h"
#include "on_every_core.h"

namespace sky {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
// Lattice coordinates stay below 2^16 at the finest octave: float keeps 1/128 of a cell
// there, and the lattice bias of pattern_types.glsl stays far from overflow.
constexpr double kMaxLatticeCoordinate = 65536.0;
// Consecutive spline points closer than this (chord) are one point: centripetal knots
// would otherwise have zero intervals.
constexpr double kSamePointChord = 1e-6;

// Styles built in code may hold values the loader would refuse (NaN, infinities, out of
// range): every number is brought into a range where the shader stays finite.
double bounded(double v, double lo, double hi, double ifNaN) { return std::isnan(v) ? ifNaN : std::clamp(v, lo, hi); }

// A small angle (grain, scale, radius, width) in radians, at least kMinPatternAngleDeg.
double angleRad(double degrees) { return bounded(degrees, kMinPatternAngleDeg, 180.0, kMinPatternAngleDeg) * kDegToRad; }

double shapeStrength(const CloudShape& shape) { return bounded(shape.strength, 0.0, 1e3, 0.0); }

bool shapeVisible(const CloudShape& shape) { return !shape.points.empty() && shapeStrength(shape) > 0.0; }

glm::dvec3 shapePoint(const SkyPoint& p) { return directionFromAzimuthElevation(p.azimuthDeg, p.elevationDeg); }

bool finiteDirection(const glm::dvec3& d) { return std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z); }

// Angle between unit vectors, from their chord.
double angleBetween(const glm::dvec3& a, const glm::dvec3& b) { return dbl::angleFromChord(glm::length(a - b)); }

std::vector<glm::dvec3> mergeRepeatedPoints(const std::vector<glm::dvec3>& points, bool closed) {
  std::vector<glm::dvec3> distinct;
  for (const glm::dvec3& p : points)
    if (distinct.empty() || glm::length(p - distinct.back()) > kSamePointChord) distinct.push_back(p);
  while (closed && distinct.size() > 1 && glm::length(distinct.back() - distinct.front()) <= kSamePointChord)
    distinct.pop_back();
  return distinct;
}

// Centripetal Catmull-Rom between p1 and p2 at parameter u in [0, 1] (Barry-Goldman):
// knots t_{i+1} = t_i + |p_{i+1} - p_i|^0.5; the four points are distinct neighbours.
glm::dvec3 centripetalCatmullRom(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                                 const glm::dvec3& p3, double u) {
  const double t0 = 0.0;
  const double t1 = t0 + std::sqrt(glm::length(p1 - p0));
  const double t2 = t1 + std::sqrt(glm::length(p2 - p1));
  const double t3 = t2 + std::sqrt(glm::length(p3 - p2));
  const double t = t1 + u * (t2 - t1);
  auto lerp = [t](const glm::dvec3& a, const glm::dvec3& b, double ta, double tb) {
    return (tb - ta > 0.0) ? a * ((tb - t) / (tb - ta)) + b * ((t - ta) / (tb - ta)) : a;
  };
  const glm::dvec3 a1 = lerp(p0, p1, t0, t1), a2 = lerp(p1, p2, t1, t2), a3 = lerp(p2, p3, t2, t3);
  const glm::dvec3 b1 = lerp(a1, a2, t0, t2), b2 = lerp(a2, a3, t1, t3);
  return lerp(b1, b2, t1, t2);
}

// Evenly spread subset of `count` points (keeping both ends of an open curve).
std::vector<glm::dvec3> thinPoints(const std::vector<glm::dvec3>& points, bool closed, int count) {
  const int n = int(points.size());
  if (count >= n) return points;
  std::vector<glm::dvec3> kept;
  for (int i = 0; i < count; ++i) {
    const int index = closed ? (i * n) / count : int(std::lround(double(i) * (n - 1) / std::max(count - 1, 1)));
    kept.push_back(points[std::size_t(index)]);
  }
  return kept;
}

int spansOf(int distinctPoints, bool closed) {
  if (distinctPoints < 2) return 0;
  return closed ? distinctPoints : distinctPoints - 1;
}

// 1 / |a x b| for a segment, 0 where it is too short or too close to a half turn for
// its plane to be defined (then only its end points count).
double inverseArcSine(const glm::dvec3& a, const glm::dvec3& b) {
  const double s = glm::length(glm::cross(a, b));
  return s > 1e-9 ? 1.0 / s : 0.0;
}

struct Polyline {
  std::vector<glm::dvec3> vertices;  // unit vectors; a closed loop repeats its first vertex
  bool closed = false;
};

// Parity of the crossings between the polyline and the minor arc d -> m, with the same
// test the shader uses (in double).
bool oddCrossings(const Polyline& line, const glm::dvec3& d, const glm::dvec3& m) {
  const glm::dvec3 dm = glm::cross(d, m);
  bool odd = false;
  for (std::size_t i = 0; i + 1 < line.vertices.size(); ++i) {
    const glm::dvec3 &a = line.vertices[i], &b = line.vertices[i + 1];
    if (dbl::arcsCross(d, m, dm, a, b, glm::cross(a, b))) odd = !odd;
  }
  return odd;
}

double angleToPolyline(const Polyline& line, const glm::dvec3& d) {
  double nearest = 4.0;
  for (std::size_t i = 0; i + 1 < line.vertices.size(); ++i) {
    const glm::dvec3 &a = line.vertices[i], &b = line.vertices[i + 1];
    nearest = std::min(nearest, dbl::chordSquaredToArc(d, a, b, glm::cross(a, b), inverseArcSine(a, b)));
  }
  return dbl::angleFromChord(std::sqrt(nearest));
}

// What the shader needs to fill a closed spline: a reference direction far from the
// polyline (and whose antipode is far from it too, since arcs d -> m get long near -m),
// and whether it is inside. "Inside" is the side of the loop away from -c, c being the
// loop's mean direction: for a loop within a hemisphere, the smaller side.
struct FillReference {
  glm::dvec3 direction;
  bool inside;
};

FillReference fillReference(const Polyline& line, const glm::dvec3& axis) {
  // Candidates on the great circle perpendicular to the axis: 90 degrees from the mean,
  // so they are outside any loop within a cone narrower than that.
  const glm::dvec3 helper = std::abs(axis.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1);
  const glm::dvec3 e1 = glm::normalize(glm::cross(axis, helper)), e2 = glm::cross(axis, e1);
  glm::dvec3 best = e1;
  double bestClearance = -1.0;
  // m and -m always have the same clearance (both ends of the arc count): only the half circle
  // is searched, so rounding never picks an antipode over its twin (the three.js runtime
  // repeats this search in JavaScript and must land on the same candidate).
  constexpr int kCandidates = 16;
  for (int k = 0; k < kCandidates / 2; ++k) {
    const double phi = 2.0 * kPi * k / kCandidates;
    const glm::dvec3 m = e1 * std::cos(phi) + e2 * std::sin(phi);
    const double clearance = std::min(angleToPolyline(line, m), angleToPolyline(line, -m));
    if (clearance > bestClearance) {
      bestClearance = clearance;
      best = m;
    }
  }
  // The arc from the candidate to -axis is exactly 90 degrees long: well defined.
  return {best, oddCrossings(line, best, -axis)};
}

// Vertex budget: every spline gets the same number of segments per span, as many as fit
// (at most kSplineSegmentsPerSpan); if even one per span does not fit, control points
// are thinned in proportion.
struct SplinePlan {
  std::vector<std::vector<glm::dvec3>> controlPoints;  // distinct, possibly thinned
  std::vector<const CloudShape*> shapes;
  int segmentsPerSpan = 1;
};

SplinePlan planSplines(const Style& style, PatternPackingReport& report) {
  SplinePlan plan;
  for (const CloudShape& shape : style.clouds.shapes) {
    if (shape.kind != CloudShapeKind::Spline || !shapeVisible(shape)) continue;
    if (int(plan.shapes.size()) == dbl::kMaxCloudSplines) {
      ++report.splinesDropped;
      continue;
    }
    std::vector<glm::dvec3> points;
    for (const SkyPoint& p : shape.points)
      if (finiteDirection(shapePoint(p))) points.push_back(shapePoint(p));
    plan.controlPoints.push_back(mergeRepeatedPoints(points, shape.closed));
    plan.shapes.push_back(&shape);
  }
  const int splines = int(plan.shapes.size());
  int totalSpans = 0;
  for (std::size_t i = 0; i < plan.shapes.size(); ++i) totalSpans += spansOf(int(plan.controlPoints[i].size()), plan.shapes[i]->closed);
  // Each spline uses spans * k + 1 vertices; a dot (one distinct point) uses 2.
  const int dots = int(std::count_if(plan.controlPoints.begin(), plan.controlPoints.end(),
                                     [](const std::vector<glm::dvec3>& c) { return c.size() == 1; }));
  const int room = dbl::kMaxCloudVertices - splines - dots;
  plan.segmentsPerSpan = totalSpans > 0 ? std::clamp(room / totalSpans, 1, kSplineSegmentsPerSpan) : 1;
  if (totalSpans > room) {
    // Even one segment per span is too many: keep a share of each spline's spans.
    for (std::size_t i = 0; i < plan.shapes.size(); ++i) {
      const bool closed = plan.shapes[i]->closed;
      const int spans = spansOf(int(plan.controlPoints[i].size()), closed);
      if (spans == 0) continue;
      const int keptSpans = std::max(1, int(std::floor(double(spans) * room / totalSpans)));
      if (keptSpans < spans) {
        plan.controlPoints[i] = thinPoints(plan.controlPoints[i], closed, closed ? std::max(keptSpans, 2) : keptSpans + 1);
        ++report.splinesThinned;
      }
    }
  }
  report.segmentsPerSpan = plan.segmentsPerSpan;
  return plan;
}

void packSplines(const Style& style, dbl::PatternParams& q, PatternPackingReport& report) {
  const SplinePlan plan = planSplines(style, report);
  int vertexCount = 0;
  for (std::size_t i = 0; i < plan.shapes.size(); ++i) {
    const CloudShape& shape = *plan.shapes[i];
    Polyline line;
    line.closed = shape.closed;
    line.vertices = tessellateCloudSpline(plan.controlPoints[i], shape.closed, plan.segmentsPerSpan);
    const int n = int(line.vertices.size());
    if (n == 0) continue;
    if (vertexCount + n > dbl::kMaxCloudVertices) {  // cannot happen with the plan above; kept as a guard
      ++report.splinesDropped;
      continue;
    }
    const double halfWidth = 0.5 * angleRad(shape.widthDeg);

    // Bounding cone about the mean direction; a cap narrower than a hemisphere contains
    // the great arcs between its points, so the vertices bound the whole polyline.
    glm::dvec3 sum(0.0);
    for (int v = 0; v < (line.closed ? n - 1 : n); ++v) sum += line.vertices[std::size_t(v)];
    const bool hasMean = glm::length(sum) > 1e-6 * n;
    const glm::dvec3 axis = hasMean ? glm::normalize(sum) : glm::dvec3(0.0, 1.0, 0.0);
    double coneRadius = 0.0;
    for (const glm::dvec3& v : line.vertices) coneRadius = std::max(coneRadius, angleBetween(axis, v));
    coneRadius += halfWidth + 1e-4;  // the stroke, and float rounding in the shader's dot
    const double coneCosine = (hasMean && coneRadius < 0.5 * kPi) ? std::cos(coneRadius) : -2.0;

    const int s = q.cloudSplineCount++;
    q.cloudSplineSpans[s] = glm::dvec4(vertexCount, n, halfWidth, shapeStrength(shape));
    q.cloudSplineBounds[s] = glm::dvec4(axis, coneCosine);
    int fillMode = dbl::kCloudFillNone;
    glm::dvec3 reference(0.0, 1.0, 0.0);
    if (shape.closed && shape.fill && n >= 3) {
      const FillReference r = fillReference(line, axis);
      reference = r.direction;
      fillMode = r.inside ? dbl::kCloudFillReferenceInside : dbl::kCloudFillReferenceOutside;
    }
    q.cloudSplineFill[s] = glm::dvec4(reference, fillMode);
    for (int v = 0; v < n; ++v) {
      const glm::dvec3& a = line.vertices[std::size_t(v)];
      const double inverseSine = (v + 1 < n) ? inverseArcSine(a, line.vertices[std::size_t(v + 1)]) : 0.0;
      q.cloudVertices[vertexCount + v] = glm::dvec4(a, inverseSine);
    }
    vertexCount += n;
    ++report.splinesPacked;
  }
  report.verticesPacked = vertexCount;
}

void packBlobs(const Style& style, dbl::PatternParams& q, PatternPackingReport& report) {
  for (const CloudShape& shape : style.clouds.shapes) {
    if (shape.kind != CloudShapeKind::Points || !shapeVisible(shape)) continue;
    for (const SkyPoint& p : shape.points) {
      if (!finiteDirection(shapePoint(p))) continue;
      if (q.cloudBlobCount == dbl::kMaxCloudBlobs) {
        ++report.blobsDropped;
        continue;
      }
      const int i = q.cloudBlobCount++;
      q.cloudBlobs[i] = glm::dvec4(shapePoint(p), angleRad(shape.radiusDeg));
      q.cloudBlobStrengths[i / 4][i % 4] = shapeStrength(shape);
    }
  }
  report.blobsPacked = q.cloudBlobCount;
}

}  // namespace

std::vector<glm::dvec3> tessellateCloudSpline(const std::vector<glm::dvec3>& points, bool closed, int segmentsPerSpan) {
  std::vector<glm::dvec3> unit;
  for (const glm::dvec3& p : points)
    if (glm::length(p) > 0.0) unit.push_back(glm::normalize(p));
  const std::vector<glm::dvec3> c = mergeRepeatedPoints(unit, closed);
  const int n = int(c.size());
  if (n == 0) return {};
  if (n == 1) return {c[0], c[0]};
  const int k = std::clamp(segmentsPerSpan, 1, kSplineSegmentsPerSpan);
  // Neighbours of point i: wrapped when closed, mirrored phantoms at open ends.
  auto at = [&](int i) -> glm::dvec3 {
    if (closed) return c[std::size_t(((i % n) + n) % n)];
    if (i < 0) return 2.0 * c[0] - c[1];
    if (i >= n) return 2.0 * c[std::size_t(n - 1)] - c[std::size_t(n - 2)];
    return c[std::size_t(i)];
  };
  const int spans = spansOf(n, closed);
  std::vector<glm::dvec3> out;
  out.reserve(std::size_t(spans * k + 1));
  for (int span = 0; span < spans; ++span) {
    const glm::dvec3 p0 = at(span - 1), p1 = at(span), p2 = at(span + 1), p3 = at(span + 2);
    for (int j = 0; j < k; ++j) {
      if (j == 0) {
        out.push_back(p1);
        continue;
      }
      const glm::dvec3 onCurve = centripetalCatmullRom(p0, p1, p2, p3, double(j) / k);
      // A span between nearly antipodal points can pass through the centre: such a
      // sample has no direction and is left out (the segment then joins its neighbours).
      if (glm::length(onCurve) > 1e-6) out.push_back(glm::normalize(onCurve));
    }
  }
  out.push_back(closed ? c[0] : c[std::size_t(n - 1)]);
  return out;
}

bool ambiguityEnabled(const Style& style) { return style.ambiguity.radiusDeg > 0.0; }

bool cloudsEnabled(const Style& style) {
  const Clouds& c = style.clouds;
  if (!(c.density > 0.0)) return false;
  if (c.coverage > 0.0) return true;
  return std::any_of(c.shapes.begin(), c.shapes.end(), shapeVisible);
}

bool patternEnabled(const Style& style) { return ambiguityEnabled(style) || cloudsEnabled(style); }

CloudTierSettings cloudTierSettings(CloudTier tier) {
  switch (tier) {
    case CloudTier::Full: return {2.0, dbl::kCloudShadowSteps};
    case CloudTier::Fast: return {0.5, 2};
    case CloudTier::Balanced:
    case CloudTier::Auto: break;
  }
  return {1.0, dbl::kCloudShadowSteps};
}

int cloudTierId(CloudTier tier) {
  return tier == CloudTier::Full ? dbl::kCloudTierFull : tier == CloudTier::Fast ? dbl::kCloudTierFast : dbl::kCloudTierBalanced;
}

dbl::PatternParams makePatternParams(const Style& style, PatternPackingReport* report) {
  PatternPackingReport local;
  PatternPackingReport& r = report ? *report : local;
  r = PatternPackingReport{};
  dbl::PatternParams q{};

  const Ambiguity& a = style.ambiguity;
  q.ambiguityRadius = ambiguityEnabled(style) ? bounded(a.radiusDeg, 0.0, 180.0, 0.0) * kDegToRad : 0.0;
  q.ambiguityFrequency = std::min(1.0 / angleRad(a.grainDeg), kMaxLatticeCoordinate);
  q.ambiguitySeed = a.seed;

  const Clouds& c = style.clouds;
  q.cloudOctaves = std::clamp(c.complexity, 1, dbl::kMaxCloudOctaves);
  q.cloudCoverage = bounded(c.coverage, 0.0, 1.0, 0.0);
  q.cloudOpticalDepth = dbl::kCloudOpticalDepthPerDensity * bounded(c.density, 0.0, 1e4, 0.0);
  q.cloudFrequency = std::min(1.0 / angleRad(c.scaleDeg), kMaxLatticeCoordinate / std::ldexp(1.0, q.cloudOctaves - 1));
  q.cloudEdgeWidth = bounded(c.softness, 1e-3, 1.0, 1.0);
  q.cloudSeed = c.seed;
  q.cloudTint = glm::dvec4(bounded(c.color[0], 0.0, 1e6, 0.0), bounded(c.color[1], 0.0, 1e6, 0.0),
                           bounded(c.color[2], 0.0, 1e6, 0.0), 1.0);
  q.cloudProjection = c.projection == CloudProjection::Layer ? dbl::kCloudProjectionLayer : dbl::kCloudProjectionDome;
  q.cloudType = c.type == CloudType::Cumulus  ? dbl::kCloudTypeCumulus
                : c.type == CloudType::Cirrus ? dbl::kCloudTypeCirrus
                                              : dbl::kCloudTypeFbm;
  q.cloudNoise = c.noise == CloudNoise::Baked ? dbl::kCloudNoiseBaked : dbl::kCloudNoiseProcedural;
  q.cloudBaseKm = bounded(c.layer.baseKm, 0.0, 1e3, 1.5);
  q.cloudThicknessKm = bounded(c.layer.thicknessKm, 0.01, 100.0, 1.5);
  {
    const CloudTierSettings t = cloudTierSettings(style.render.cloudTier);
    q.cloudStepScale = t.stepScale;
    q.cloudShadowSteps = t.shadowSteps;
    q.cloudTier = cloudTierId(style.render.cloudTier);
  }
  {
    // The layer's features appear scaleDeg wide overhead, seen from the ground: a feature of
    // (middle of the layer) x scale km. The noise is evaluated only within kCloudDetailFadeEnd
    // layer heights of the viewer (beyond, its mean): lattice coordinates stay below
    // 60 x 2^7 / scale, far inside the lattice bias.
    const double featureKm = std::max((q.cloudBaseKm + 0.5 * q.cloudThicknessKm) * angleRad(c.scaleDeg), 1e-3);
    const double frequency = 1.0 / featureKm;
    const double wind = bounded(c.windDeg, -360.0, 360.0, 0.0) * kDegToRad;
    q.cloudWind = glm::dvec4(std::sin(wind), 0.0, -std::cos(wind), frequency);
  }
  {
    // The layer's shadow in the air: only a layer casts one (painted clouds stand nowhere).
    const CloudShadows& cs = style.atmosphere.cloudShadows;
    const bool shadows = cs.enabled && c.projection == CloudProjection::Layer;
    q.cloudAirShadow = glm::dvec4(shadows ? bounded(cs.strength, 0.0, 1.0, 0.0) : 0.0, 0.0, 0.0, 0.0);
  }
  if (cloudsEnabled(style)) {
    packBlobs(style, q, r);
    packSplines(style, q, r);
    q.cloudsEnabled = (q.cloudCoverage > 0.0 || q.cloudBlobCount > 0 || q.cloudSplineCount > 0) ? 1 : 0;
  }
  return q;
}

gpu::PatternParams toFloat(const dbl::PatternParams& d) {
  gpu::PatternParams f{};
  f.ambiguityRadius = float(d.ambiguityRadius);
  f.ambiguityFrequency = float(d.ambiguityFrequency);
  f.ambiguitySeed = d.ambiguitySeed;
  f.cloudsEnabled = d.cloudsEnabled;
  f.cloudCoverage = float(d.cloudCoverage);
  f.cloudOpticalDepth = float(d.cloudOpticalDepth);
  f.cloudFrequency = float(d.cloudFrequency);
  f.cloudEdgeWidth = float(d.cloudEdgeWidth);
  f.cloudSeed = d.cloudSeed;
  f.cloudOctaves = d.cloudOctaves;
  f.cloudBlobCount = d.cloudBlobCount;
  f.cloudSplineCount = d.cloudSplineCount;
  f.cloudTint = glm::vec4(d.cloudTint);
  f.cloudProjection = d.cloudProjection;
  f.cloudType = d.cloudType;
  f.cloudBaseKm = float(d.cloudBaseKm);
  f.cloudThicknessKm = float(d.cloudThicknessKm);
  f.cloudStepScale = float(d.cloudStepScale);
  f.cloudShadowSteps = d.cloudShadowSteps;
  f.cloudTier = d.cloudTier;
  f.cloudNoise = d.cloudNoise;
  f.cloudWind = glm::vec4(d.cloudWind);
  f.cloudAmbientTop = glm::vec4(d.cloudAmbientTop);
  f.cloudAmbientBottom = glm::vec4(d.cloudAmbientBottom);
  f.cloudAirShadow = glm::vec4(d.cloudAirShadow);
  for (int i = 0; i < gpu::kMaxCloudBlobs; ++i) f.cloudBlobs[i] = glm::vec4(d.cloudBlobs[i]);
  for (int i = 0; i < gpu::kMaxCloudBlobs / 4; ++i) f.cloudBlobStrengths[i] = glm::vec4(d.cloudBlobStrengths[i]);
  for (int i = 0; i < gpu::kMaxCloudVertices; ++i) {
    // Unit vectors are renormalised after rounding to float, and 1 / |a x b| is
    // recomputed from the rounded vectors (below) so the shader's sines match them.
    glm::vec3 v(d.cloudVertices[i]);
    if (glm::length(v) > 0.0f) v = glm::normalize(v);
    f.cloudVertices[i] = glm::vec4(v, float(d.cloudVertices[i].w));
  }
  for (int s = 0; s < d.cloudSplineCount; ++s) {
    const int first = int(d.cloudSplineSpans[s].x), count = int(d.cloudSplineSpans[s].y);
    for (int v = first; v + 1 < first + count; ++v) {
      const glm::vec3 a(f.cloudVertices[v]), b(f.cloudVertices[v + 1]);
      const float sine = glm::length(glm::cross(a, b));
      f.cloudVertices[v].w = (d.cloudVertices[v].w > 0.0 && sine > 0.0f) ? 1.0f / sine : 0.0f;
    }
  }
  for (int i = 0; i < gpu::kMaxCloudSplines; ++i) {
    f.cloudSplineSpans[i] = glm::vec4(d.cloudSplineSpans[i]);
    f.cloudSplineBounds[i] = glm::vec4(d.cloudSplineBounds[i]);
    f.cloudSplineFill[i] = glm::vec4(d.cloudSplineFill[i]);
  }
  return f;
}

CloudNoiseVolume bakeCloudNoiseVolume(const CloudNoiseKey& key) {
  gpu::PatternParams q{};
  q.cloudSeed = key.seed;
  q.cloudType = key.cells ? gpu::kCloudTypeCumulus : gpu::kCloudTypeFbm;
  q.cloudOctaves = key.octaves;
  CloudNoiseVolume v{key, std::vector<float>(size_t(kCloudNoiseAtlasTexels))};
  auto rows = [&](int first, int step) {
    for (int y = first; y < gpu::kCloudNoiseAtlasHeight; y += step)
      for (int x = 0; x < gpu::kCloudNoiseAtlasWidth; ++x) {
        const float t = gpu::cloudNoiseBakeTexel(q, x, y);
        v.texels[size_t(y) * size_t(gpu::kCloudNoiseAtlasWidth) + size_t(x)] = std::isfinite(t) ? t : 0.0f;
      }
  };
  detail::onEveryCore(rows);
  return v;
}

CloudShadowMap bakeCloudShadowMap(const gpu::SkyParams& p, const gpu::PatternParams& q) {
  CloudShadowMap m{std::vector<float>(size_t(kCloudShadowMapTexels))};
  auto rows = [&](int first, int step) {
    for (int y = first; y < gpu::kCloudShadowMapHeight; y += step)
      for (int x = 0; x < gpu::kCloudShadowMapWidth; ++x) {
        const float t = gpu::cloudShadowMapBakeTexel(p, q, x, y);
        m.texels[size_t(y) * size_t(gpu::kCloudShadowMapWidth) + size_t(x)] = std::isfinite(t) ? t : 1.0f;
      }
  };
  detail::onEveryCore(rows);
  return m;
}

namespace {
// What a shadow map's texels depend on: the pattern block without the tier's step counts, the
// skylight and the shadow's strength, and the sun, the planet and the viewer.
struct CloudShadowMapKey {
  gpu::PatternParams q;
  glm::vec3 sun;
  float planetRadius;
  float viewerAltitude;
};
CloudShadowMapKey cloudShadowMapKeyOf(const gpu::SkyParams& p, const gpu::PatternParams& q) {
  CloudShadowMapKey k;
  std::memset(&k, 0, sizeof k);
  k.q = q;
  k.q.cloudStepScale = 0.0f;
  k.q.cloudShadowSteps = 0;
  k.q.cloudTier = 0;
  k.q.cloudAmbientTop = glm::vec4(0.0f);
  k.q.cloudAmbientBottom = glm::vec4(0.0f);
  k.q.cloudAirShadow = glm::vec4(0.0f);
  k.sun = p.sunDirection;
  k.planetRadius = p.planetRadius;
  k.viewerAltitude = p.viewerAltitude;
  return k;
}
constexpr size_t kCloudShadowMapsCached = 4;
std::mutex cloudShadowMutex;
std::deque<std::pair<std::shared_ptr<const CloudShadowMapKey>, std::shared_ptr<const CloudShadowMap>>> cloudShadowCache;
}  // namespace

std::shared_ptr<const CloudShadowMap> cloudShadowMapFor(const gpu::SkyParams& p, const gpu::PatternParams& q) {
  auto key = std::make_shared<const CloudShadowMapKey>(cloudShadowMapKeyOf(p, q));
  const std::lock_guard lock(cloudShadowMutex);
  for (auto it = cloudShadowCache.begin(); it != cloudShadowCache.end(); ++it)
    if (std::memcmp(it->first.get(), key.get(), sizeof(CloudShadowMapKey)) == 0) {
      auto entry = *it;
      cloudShadowCache.erase(it);
      cloudShadowCache.push_front(entry);
      return entry.second;
    }
  // Baked under the lock: evaluators of one style made at once (auto's) wait for the one bake.
  auto map = std::make_shared<const CloudShadowMap>(bakeCloudShadowMap(p, q));
  cloudShadowCache.emplace_front(std::move(key), map);
  if (cloudShadowCache.size() > kCloudShadowMapsCached) cloudShadowCache.pop_back();
  return map;
}

CloudShadowMapScope::CloudShadowMapScope(const CloudShadowMap* map) : previous_(detail::currentCloudShadowMap) {
  detail::currentCloudShadowMap = map;
}
CloudShadowMapScope::~CloudShadowMapScope() { detail::currentCloudShadowMap = previous_; }

namespace {
// The cache: the last kCloudNoiseCached volumes used (8 MiB each), the newest first.
constexpr size_t kCloudNoiseCached = 4;
std::mutex cloudNoiseMutex;
std::condition_variable cloudNoiseBaked;
std::deque<std::shared_ptr<const CloudNoiseVolume>> cloudNoiseCache;
std::vector<CloudNoiseKey> cloudNoiseBaking;
}  // namespace

std::shared_ptr<const CloudNoiseVolume> cloudNoiseVolumeFor(const CloudNoiseKey& key) {
  std::unique_lock lock(cloudNoiseMutex);
  for (;;) {
    for (auto it = cloudNoiseCache.begin(); it != cloudNoiseCache.end(); ++it)
      if ((*it)->key == key) {
        std::shared_ptr<const CloudNoiseVolume> v = *it;
        cloudNoiseCache.erase(it);
        cloudNoiseCache.push_front(v);
        return v;
      }
    if (std::find(cloudNoiseBaking.begin(), cloudNoiseBaking.end(), key) == cloudNoiseBaking.end()) break;
    cloudNoiseBaked.wait(lock);  // another thread bakes this one
  }
  cloudNoiseBaking.push_back(key);
  lock.unlock();
  auto v = std::make_shared<const CloudNoiseVolume>(bakeCloudNoiseVolume(key));
  lock.lock();
  cloudNoiseBaking.erase(std::find(cloudNoiseBaking.begin(), cloudNoiseBaking.end(), key));
  cloudNoiseCache.push_front(v);
  if (cloudNoiseCache.size() > kCloudNoiseCached) cloudNoiseCache.pop_back();
  cloudNoiseBaked.notify_all();
  return v;
}

}  // namespace sky
