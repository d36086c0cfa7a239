// The pattern layer (shaders/pattern_types.glsl, pattern.glsl) seen from C++, in sky::gpu
// (float, what the GPU computes) and sky::dbl (double), like the model in model.h; plus
// the host side: Style -> PatternParams, spline tessellation and the feature test.
//
// Use: if patternEnabled(style), radiance = patternedSkyRadiance(skyParams, patternParams,
// d, up); otherwise skyRadiance(skyParams, d, up) (the two agree bit for bit then).
#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "sky_core/model.h"
#include "sky_core/style.h"

#define AOAS_DECLARE_PATTERN_API                                                                     \
  Uint pcgHash(Uint v);                                                                              \
  Real perlinFade(Real t);                                                                           \
  Real perlinGradient(Uint hash, Real x, Real y, Real z);                                            \
  Real improvedPerlinNoise(IN(Real3) x, Uint seed);                                                  \
  Real fbmNoise(IN(Real3) x, int octaves, Uint seed);                                                \
  Real uniformizeNoise(Real z);                                                                      \
  Real3 ambiguousDirection(IN(PatternParams) q, IN(Real3) d);                                        \
  Real angleFromChord(Real chord);                                                                   \
  Real cloudFalloff(Real x);                                                                         \
  Real chordSquaredToArc(IN(Real3) d, IN(Real3) a, IN(Real3) b, IN(Real3) abNormal, Real inverseSine); \
  bool arcsCross(IN(Real3) d, IN(Real3) m, IN(Real3) dmNormal, IN(Real3) a, IN(Real3) b,            \
                 IN(Real3) abNormal);                                                                \
  Real cloudBlobMask(IN(PatternParams) q, IN(Real3) d);                                              \
  Real worleyNoise(IN(Real3) x, Uint seed);                                                          \
  Real improvedPerlinNoiseTiled(IN(Real3) x, Uint seed, int period);                                 \
  Real worleyNoiseTiled(IN(Real3) x, Uint seed, int period);                                         \
  Real cloudBodyNoiseTiled(IN(PatternParams) q, IN(Real3) y, int period);                            \
  Real cloudNoiseBakeTexel(IN(PatternParams) q, int ax, int ay);                                     \
  Real cloudShadowMapBakeTexel(IN(SkyParams) p, IN(PatternParams) q, int ix, int iy);                \
  Real cloudLayerSunTransmittance(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) y);                \
  Real3 cloudShadowMapPoint(IN(SkyParams) p, IN(PatternParams) q, Real rho, Real theta);             \
  Real cloudShadowMapReach(IN(SkyParams) p, IN(PatternParams) q);                                    \
  Real cloudShadowMapLookup(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) y, Real beyond);         \
  Real cloudNoiseVolume(IN(PatternParams) q, IN(Real3) y);                                           \
  Real cloudBody(IN(PatternParams) q, IN(Real3) y);                                                  \
  Real cloudAltitude(IN(Real3) x, Real R, Real rx);                                                  \
  Real2 cloudShellSegment(Real R, Real h, Real mu, Real base, Real top);                             \
  Real cloudLayerDensityAt(IN(PatternParams) q, IN(Real3) x, Real hf, Real h, Real lod);             \
  Real cloudViewStepCountAt(IN(PatternParams) q, Real span, Real stepScale);                          \
  Real cloudShadowDepth(IN(PatternParams) q, IN(Real3) x, Real hf, IN(Real3) toSun, Real R, Real h, Real sigma, \
                        Real base, Real thick);                                                      \
  Real cloudViewDetailLod(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up);          \
  CloudVolume cloudLayerMarch(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up);      \
  Real2 cloudAirShadowAlong(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up, Real tEnd, Real tCut, \
                            Real diffuse);                                                          \
  CloudVolume cloudLayerVolume(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up);     \
  Real3 cloudAirTransmittance(IN(SkyParams) p, Real h, Real mu, Real t);                             \
  Real3 compositeCloudVolumeFrom(IN(SkyParams) p, IN(Real3) d, IN(Real3) up, IN(Real3) sky, IN(Real3) fromViewer, \
                                 IN(CloudVolume) c);                                                 \
  Real3 compositeCloudVolume(IN(SkyParams) p, IN(Real3) d, IN(Real3) up, IN(Real3) sky, IN(CloudVolume) c); \
  Real3 cloudPanoramaDirection(IN(Real2) uv);                                                        \
  Real2 cloudPanoramaUv(IN(Real3) d);                                                                \
  Real4 cloudPanoramaTexel(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up);         \
  Real cloudSplineMask(IN(PatternParams) q, IN(Real3) d);                                            \
  Real cloudShapeMask(IN(PatternParams) q, IN(Real3) d);                                             \
  Real cloudNoiseField(IN(PatternParams) q, IN(Real3) d);                                            \
  Real cloudCoverageMask(IN(PatternParams) q, Real u);                                               \
  Real cloudDensity(IN(PatternParams) q, IN(Real3) d);                                               \
  Real cloudPhase(Real nu);                                                                          \
  Real3 cloudSunTransmittance(IN(SkyParams) p, Real h, Real mu_s);                                   \
  CloudLayer cloudLayer(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up);           \
  Real3 compositeCloudLayer(IN(Real3) behind, IN(CloudLayer) c);                                     \
  Real3 unperturbedSunDisk(IN(SkyParams) p, IN(Real3) d, IN(Real3) up);                              \
  Real3 ambiguousSkyRadiance(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up);       \
  Real3 patternedSkyRadiance(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up);

namespace sky::gpu {
using Uint = std::uint32_t;
#include "pattern_types.glsl"
AOAS_DECLARE_PATTERN_API
}  // namespace sky::gpu

namespace sky::dbl {
using Uint = std::uint32_t;
#undef AOAS_PATTERN_TYPES_GLSL
#include "pattern_types.glsl"
AOAS_DECLARE_PATTERN_API
}  // namespace sky::dbl

// The float struct is byte for byte the std140 layout of the GLSL struct (only 4-byte
// scalars in groups of four, then vec4 arrays), so a renderer can upload it as it is:
//   layout(std140, binding = N) uniform PatternBlock { PatternParams uPattern; };
static_assert(sizeof(float) == 4 && sizeof(int) == 4 && sizeof(sky::gpu::Uint) == 4);
static_assert(sizeof(glm::vec4) == 16);
static_assert(offsetof(sky::gpu::PatternParams, cloudCoverage) == 16);
static_assert(offsetof(sky::gpu::PatternParams, cloudSeed) == 32);
static_assert(offsetof(sky::gpu::PatternParams, cloudTint) == 48);
static_assert(offsetof(sky::gpu::PatternParams, cloudProjection) == 64);
static_assert(offsetof(sky::gpu::PatternParams, cloudStepScale) == 80);
static_assert(offsetof(sky::gpu::PatternParams, cloudWind) == 96);
static_assert(offsetof(sky::gpu::PatternParams, cloudAirShadow) == 144);
static_assert(offsetof(sky::gpu::PatternParams, cloudBlobs) == 160);
static_assert(offsetof(sky::gpu::PatternParams, cloudBlobStrengths) == 160 + 16 * sky::gpu::kMaxCloudBlobs);
static_assert(offsetof(sky::gpu::PatternParams, cloudVertices) == 160 + 16 * (sky::gpu::kMaxCloudBlobs * 5 / 4));
static_assert(offsetof(sky::gpu::PatternParams, cloudSplineFill) + 16 * sky::gpu::kMaxCloudSplines ==
              sizeof(sky::gpu::PatternParams));
static_assert(sizeof(sky::gpu::PatternParams) == 13984 && sizeof(sky::gpu::PatternParams) <= 16384,
              "PatternParams must fit the smallest uniform block OpenGL 4.5 guarantees");

namespace sky {

// What makePatternParams could not pack as given (all 0 for anything the style loader
// accepts with up to kMaxCloudBlobs points in "points" shapes and kMaxCloudVertices
// tessellated spline vertices).
struct PatternPackingReport {
  int blobsPacked = 0;
  int blobsDropped = 0;        // points beyond kMaxCloudBlobs, in shape order
  int splinesPacked = 0;
  int splinesDropped = 0;      // splines beyond kMaxCloudSplines
  int splinesThinned = 0;      // splines whose control points were subsampled to fit
  int segmentsPerSpan = 0;     // tessellation density used for every spline (1..16)
  int verticesPacked = 0;
};

// Limits the host applies (documented in pattern_types.glsl's capacities).
inline constexpr int kSplineSegmentsPerSpan = 16;   // the most; fewer when vertices run short
inline constexpr double kMinPatternAngleDeg = 1e-3; // grain, radii and widths are at least this

// Does the style use the pattern layer at all? False when the ambiguity radius is 0 and
// there is no visible cloud (density 0, or coverage 0 and no shape with a point and a
// strength > 0). The evaluator then calls skyRadiance.
bool ambiguityEnabled(const Style& style);
bool cloudsEnabled(const Style& style);
bool patternEnabled(const Style& style);

// What each cloud tier marches (PatternParams.cloudStepScale, cloudShadowSteps), the one table
// of them. Balanced is the layer's march as it has always been (what a file without
// render.cloudTier means); full, the top tier, takes twice its view steps, which resolves its
// grain (the per-direction jitter of the steps); fast takes half of them and two shadow steps
// of three. Every tier reads the same field (the detail level of balanced's steps). Their cost
// and error against full: docs/performance.md. Auto is resolved before the parameters are made
// (auto_tier.h); unresolved, it marches as balanced.
struct CloudTierSettings {
  double stepScale;
  int shadowSteps;
};
CloudTierSettings cloudTierSettings(CloudTier tier);
// PatternParams.cloudTier's id of a tier (kCloudTier*; auto: balanced's).
int cloudTierId(CloudTier tier);

// The pattern layer's parameters for a style (double; toFloat for the GPU / CPU evaluator).
dbl::PatternParams makePatternParams(const Style& style, PatternPackingReport* report = nullptr);
gpu::PatternParams toFloat(const dbl::PatternParams& q);

// The baked body noise of a cloud layer (clouds.noise "baked"; pattern.glsl, cloudNoiseBakeTexel):
// the atlas of the volume's kCloudNoiseTexels slices, one float per texel, row-major
// (kCloudNoiseAtlasWidth texels a row). What it depends on: the seed, whether the body has
// Worley cells (cumulus; fbm and cirrus bodies are the same fBm), and the body's octaves.
struct CloudNoiseKey {
  std::uint32_t seed = 0;
  int cells = 0;
  int octaves = 0;
  friend bool operator==(const CloudNoiseKey&, const CloudNoiseKey&) = default;
};
struct CloudNoiseVolume {
  CloudNoiseKey key;
  std::vector<float> texels;
};
inline constexpr int kCloudNoiseAtlasTexels = gpu::kCloudNoiseAtlasWidth * gpu::kCloudNoiseAtlasHeight;
template <class Q>
inline CloudNoiseKey cloudNoiseKey(const Q& q) {
  return {q.cloudSeed, q.cloudType == gpu::kCloudTypeCumulus ? 1 : 0,
          q.cloudOctaves < gpu::kCloudShapeOctaves ? (q.cloudOctaves < 1 ? 1 : q.cloudOctaves) : gpu::kCloudShapeOctaves};
}
// Every texel through gpu::cloudNoiseBakeTexel (float, the GPU's arithmetic), on every core;
// non-finite texels (none are expected) are stored as 0.
CloudNoiseVolume bakeCloudNoiseVolume(const CloudNoiseKey& key);
// The volume for a key, from a cache of the last few used (baked on first use; a thread that
// asks for one being baked waits for that bake). The CPU's cloudNoiseBilinear reads it, so every
// CPU path (renderers, the path tracer, the bench) reads the same texels the GPU is given.
std::shared_ptr<const CloudNoiseVolume> cloudNoiseVolumeFor(const CloudNoiseKey& key);

namespace detail {
// The volume this thread read last: the texel hook's one check per read.
inline thread_local std::shared_ptr<const CloudNoiseVolume> lastCloudNoise;
// The texels of the volume for `key` (the hook's, pattern.glsl's cloudNoiseBilinear); indices are
// in range (the shader wraps them), so they are only checked in debug builds.
inline const float* cloudNoiseTexelsOf(const CloudNoiseKey& key) {
  const CloudNoiseVolume* v = lastCloudNoise.get();
  if (!v || !(v->key == key)) {
    lastCloudNoise = cloudNoiseVolumeFor(key);
    v = lastCloudNoise.get();
  }
  return v->texels.data();
}
// pattern.glsl's cloudNoiseBilinear on the CPU, in float (pattern_float.cpp) and in double
// (pattern_double.cpp): texels (x0 | x1, y0 | y1) of the slice whose corner is (sx, sy), mixed
// bilinearly by (fx, fy).
template <class Real>
inline Real cloudNoiseBilinearOf(const CloudNoiseKey& key, int sx, int sy, int x0, int x1, int y0, int y1, Real fx, Real fy) {
  const float* t = cloudNoiseTexelsOf(key);
  const size_t w = size_t(gpu::kCloudNoiseAtlasWidth);
  const float* row0 = t + size_t(sy + y0) * w + size_t(sx);
  const float* row1 = t + size_t(sy + y1) * w + size_t(sx);
  assert(sx + x0 >= 0 && sx + x1 < gpu::kCloudNoiseAtlasWidth && sy + y0 >= 0 && sy + y1 < gpu::kCloudNoiseAtlasHeight);
  return glm::mix(glm::mix(Real(row0[x0]), Real(row0[x1]), fx), glm::mix(Real(row1[x0]), Real(row1[x1]), fx), fy);
}
}  // namespace detail

// The layer's shadow map (pattern.glsl, cloudShadowMapBakeTexel): its transmittance towards the
// sun from its base, kCloudShadowMapWidth x kCloudShadowMapHeight floats, row-major, baked for one
// style and sun. An evaluator whose style draws the layer's shadow in the air bakes one and puts
// it in scope while it evaluates; the GPU renderer uploads its texels.
struct CloudShadowMap {
  std::vector<float> texels;
};
inline constexpr int kCloudShadowMapTexels = gpu::kCloudShadowMapWidth * gpu::kCloudShadowMapHeight;
// Every texel through gpu::cloudShadowMapBakeTexel (float, the GPU's arithmetic), on every core;
// a non-finite texel (none is expected) is stored as 1.
CloudShadowMap bakeCloudShadowMap(const gpu::SkyParams& p, const gpu::PatternParams& q);
// The map for (p, q), from a cache of the last few baked (keyed by what the texels depend on: the
// layer's density field and the sun, the planet and the viewer's altitude, not the cloud tier
// nor the skylight), so the evaluators auto builds for one style share one bake.
std::shared_ptr<const CloudShadowMap> cloudShadowMapFor(const gpu::SkyParams& p, const gpu::PatternParams& q);
// Whether the layer's shadow in the air is drawn for q (a shadow map is needed).
template <class Q>
inline bool cloudAirShadowEnabled(const Q& q) {
  return q.cloudsEnabled != 0 && q.cloudProjection == gpu::kCloudProjectionLayer && q.cloudAirShadow.x > 0;
}

// Makes `map` the shadow map the model reads on this thread while the scope lives (null: none,
// and the hook computes each texel it reads, the same numbers, slowly).
class CloudShadowMapScope {
 public:
  explicit CloudShadowMapScope(const CloudShadowMap* map);
  ~CloudShadowMapScope();
  CloudShadowMapScope(const CloudShadowMapScope&) = delete;
  CloudShadowMapScope& operator=(const CloudShadowMapScope&) = delete;

 private:
  const CloudShadowMap* previous_;
};
namespace detail {
inline thread_local const CloudShadowMap* currentCloudShadowMap = nullptr;
}  // namespace detail

// A centripetal (alpha = 0.5) Catmull-Rom curve through unit vectors, evaluated in 3-D
// (Barry-Goldman pyramid) and projected back onto the sphere, sampled segmentsPerSpan
// times per span. Consecutive repeated points are merged first; open ends use mirrored
// phantom points (2 P0 - P1); a closed curve repeats its first vertex at the end. One
// distinct point gives that point twice (a dot); none gives nothing.
std::vector<glm::dvec3> tessellateCloudSpline(const std::vector<glm::dvec3>& points, bool closed,
                                              int segmentsPerSpan);

}  // namespace sky
