// Types and constants of the pattern layer (ambiguity and clouds, pattern.glsl), shared by
// GLSL and C++ in the subset of sky_model.glsl. The host fills PatternParams from a Style
// (sky_core/src/pattern.cpp); the GPU renderer mirrors it as a std140 uniform block.
//
// Layout: PatternParams holds only 4-byte scalars (in groups of four) and Real4 arrays, so
// that its float C++ version (sky::gpu::PatternParams) has exactly the std140 layout of
// the GLSL struct and can be uploaded as is (static_asserts in sky_core/pattern.h). Its
// size, 13 968 bytes, stays under 16 384, the smallest GL_MAX_UNIFORM_BLOCK_SIZE that
// OpenGL 4.5 allows.

#ifndef AOAS_PATTERN_TYPES_GLSL
#define AOAS_PATTERN_TYPES_GLSL

// C++ defines Uint as std::uint32_t before including this file (sky_core/pattern.h).
// Both sides wrap unsigned arithmetic modulo 2^32, so the hashes agree bit for bit.
#ifndef __cplusplus
#define Uint uint
#endif

// Capacities of the packed shape arrays. The style loader allows 64 shapes of up to 256
// points each; the host packs what fits and reports the rest (PatternPackingReport).
const int kMaxCloudBlobs = 128;     // one blob per point of the "points" shapes
const int kMaxCloudSplines = 64;    // "spline" shapes
const int kMaxCloudVertices = 512;  // tessellated spline vertices, all splines together
const int kMaxCloudOctaves = 8;     // fBm octaves ("complexity")

// Fill modes of a spline (PatternParams.cloudSplineFill[i].w).
const int kCloudFillNone = 0;                // open, or closed without fill: a stroke only
const int kCloudFillReferenceOutside = 1;    // filled; its reference direction is outside
const int kCloudFillReferenceInside = 2;     // filled; its reference direction is inside

// Improved Perlin noise lattice coordinates are offset by this before they are hashed as
// unsigned integers, so that no negative int is converted (the host keeps |lattice
// coordinate| < 2^17 by bounding the frequencies).
const int kLatticeBias = 1073741824;  // 2^30

// Standard deviation of improvedPerlinNoise over the unit sphere at frequencies 2..400
// (measured: 0.264 .. 0.276). fbmNoise divides by it so that its result is close to a unit
// normal variable whatever the octave count; after uniformizeNoise the deciles come out
// within 0.01 of uniform (measured, 1, 4 and 8 octaves).
const Real kPerlinNoiseStdDev = Real(0.27);

// The ambiguity offset field's tangent part reaches the full radius at this length. Its
// median length is 0.33 and its 90th percentile 0.57 (measured), so the median
// perturbation is two thirds of the radius and about a sixth of directions reach it.
const Real kAmbiguityFullOffset = Real(0.5);

// The cloud layer.
const Real kCloudLayerHeightKm = Real(2);             // lit as if 2 km above the viewer
const Real kCloudHorizonFadeMu = Real(0.0871557427);  // sin(5 deg): clouds fade out below it
const Real kCloudOpticalDepthPerDensity = Real(3);    // density 1 -> tau 3, alpha 0.95
const Real kCloudShapeNoiseDetail = Real(0.5);       // shapes: density = mask * mix(1, noise, k)
// Self-shadowing: the density a quarter of a base feature towards the sun shadows the
// sunlit terms, so the far side of a cloud is darker and the near edge lights up.
const Real kCloudShadowStep = Real(0.25);             // in units of the first octave's cell
const Real kCloudShadowStrength = Real(0.6);          // optical depth per unit of that density
// Two-lobe Henyey-Greenstein phase, Frostbite's defaults (Hillaire 2016, seed 000):
// lerp(HG(0.8), HG(-0.5), 0.5).
const Real kCloudForwardG = Real(0.8);
const Real kCloudBackwardG = Real(-0.5);
const Real kCloudBackwardWeight = Real(0.5);
// Diffuse transmittance of a conservative slab, two-stream (Eddington) form
// 1 / (1 + 3/4 (1 - g) tau) with the asymmetry of cloud droplets, g = 0.85.
const Real kCloudTwoStreamSlope = Real(0.1125);

// The cloud layer with perspective (projection "layer", pattern.glsl's cloudLayerVolume).
const int kCloudProjectionDome = 0;
const int kCloudProjectionLayer = 1;
const int kCloudTypeFbm = 0;
const int kCloudTypeCumulus = 1;
const int kCloudTypeCirrus = 2;
// Cloud tiers, the most exact first (render.cloudTier).
const int kCloudTierFull = 0;
const int kCloudTierBalanced = 1;
const int kCloudTierFast = 2;
const Real kCloudMinStepScale = Real(0.25);
const Real kCloudMaxStepScale = Real(2);
const int kCloudViewSteps = 8;        // density samples along the view ray through the layer, at least
const int kCloudMaxViewSteps = 96;    // and at most
const int kCloudShadowSteps = 3;      // towards the sun from each (the top tier; cheaper tiers fewer)
const Real kCloudShadowReach = Real(2);  // features: how far towards the sun the shadow looks, at most
const int kCloudShadowRestSegments = 4;  // the rest of the way out of the layer: stretches by height
// The layer's shadow in the air (crepuscular rays; atmosphere.cloudShadows): the sun's
// visibility through the layer sampled at this many points along a view ray's stretch below the
// layer's top (the balanced tier; times the tier's step scale), plus kCloudAirLitSamples over the
// rest of the ray, which no cloud shadows, for the share of the in-scattering it holds (each
// point's light through the layer: pattern.glsl's cloudAirSunVisibility).
const int kCloudAirShadowSamples = 16;
const int kCloudAirMaxShadowSamples = 32;
const int kCloudAirLitSamples = 4;
// The layer's transmittance towards the sun from its base, baked per style and sun (the shadow
// map; pattern.glsl's cloudShadowMapBakeTexel): a polar grid around the point below the viewer,
// kCloudShadowMapWidth texels around, kCloudShadowMapHeight outwards over the distance
// cloudShadowMapReach (km along the base), warped as distance = reach s^2 so texels crowd near the
// viewer; each texel marches the sun's ray through the layer in steps of at most a
// 1 / kCloudShadowMapStepsPerFeature feature, at most kCloudShadowMapMaxSteps of them.
const int kCloudShadowMapWidth = 512;
const int kCloudShadowMapHeight = 256;
const int kCloudShadowMapStepsPerFeature = 3;
const int kCloudShadowMapMaxSteps = 64;
const Real kCloudCirrusStretch = Real(6);  // streaks: features this many times longer along the wind
// The layer's diffuse transmittance, two-stream 1 / (1 + 3/4 (1 - g) tau), with g the mean cosine
// of the two-lobe phase above: 0.5 x 0.8 + 0.5 x (-0.5) = 0.15.
const Real kCloudDiffusionSlope = Real(0.6375);
const Real kCloudPowder = Real(0.6);  // Beer-powder: how much darker a cloud's sunlit edge's far side is
// Wrenninge's multiple-scattering octaves: each scatters a^i as much (a from the style's optical
// depth, pattern.glsl's cloudLayerVolume), sees b^i the optical depth towards the sun and a phase
// of c^i the anisotropy.
const int kCloudScatterOctaves = 3;
const Real kCloudOctaveB = Real(0.5);
const Real kCloudOctaveC = Real(0.5);
// Where a feature looks this many times smaller than overhead (distance over the layer's
// height above the viewer) the noise starts to fade to its mean, and where it has faded (a layer
// thins into the horizon haze instead of aliasing into speckle).
const Real kCloudDetailFadeStart = Real(12);
const Real kCloudDetailFadeEnd = Real(60);
const Real kCloudMeanMask = Real(0.6);        // the coverage mask's mean where it is not 0 (soft edges)
const Real kCloudLensErosion = Real(0.6);    // fbm layer: the coverage cut up to this much higher at its base and top (x (1 - coverage))
const Real kCloudMeanProfile = Real(0.75);    // the height profiles' mean over the layer (about 0.8 fbm and cumulus, 0.5 cirrus)
const Real kCloudVerticalSquash = Real(0.5);  // the clouds' bodies change this much slower with height
const int kCloudShapeOctaves = 2;             // octaves of a cloud's body; the rest are detail
const Real kCloudDetailLodBias = Real(0.5);   // detail octaves kept beyond two samples per period
const Real kCloudDetailErosion = Real(0.6);   // the most the detail takes off a body's density
const Real kCloudDetailMinLateral = Real(0.25);  // a near-vertical ray's steps count this much across

// Where the layer's body noise comes from (clouds.noise): computed at every sample (a field that
// never repeats; every file without the key), or read from a baked volume of a tiled field
// (every kCloudNoisePeriod features), kCloudNoiseTexelsPerUnit texels per feature, stored as an
// atlas of its kCloudNoiseTexels slices (kCloudNoiseAtlasColumns across, the rest down).
const int kCloudNoiseProcedural = 0;
const int kCloudNoiseBaked = 1;
const int kCloudNoisePeriod = 16;           // lattice units (features); a power of two
const int kCloudNoiseTexelsPerUnit = 8;
const int kCloudNoiseTexels = 128;          // per axis: kCloudNoisePeriod x kCloudNoiseTexelsPerUnit
const int kCloudNoiseAtlasColumns = 16;     // slices side by side: the atlas is 2048 x 1024
const int kCloudNoiseAtlasWidth = 2048;     // kCloudNoiseTexels x kCloudNoiseAtlasColumns
const int kCloudNoiseAtlasHeight = 1024;    // kCloudNoiseTexels x (kCloudNoiseTexels / kCloudNoiseAtlasColumns)

// Every parameter the pattern layer reads. Angles in radians, frequencies in lattice
// cells per radian of arc (the noise is evaluated at direction * frequency).
struct PatternParams {
  Real ambiguityRadius;     // [0, pi]; 0 = no perturbation (the sky is left untouched)
  Real ambiguityFrequency;  // 1 / grain
  Uint ambiguitySeed;
  int cloudsEnabled;        // 0 = no cloud layer at all

  Real cloudCoverage;       // [0, 1]: fraction of the sky the noise layer covers
  Real cloudOpticalDepth;   // optical depth where the cloud density is 1
  Real cloudFrequency;      // 1 / feature size of the first octave
  Real cloudEdgeWidth;      // (0, 1]: soft edge, as a fraction of each cloud's noise range

  Uint cloudSeed;
  int cloudOctaves;         // [1, kMaxCloudOctaves]
  int cloudBlobCount;       // used entries of cloudBlobs
  int cloudSplineCount;     // used entries of cloudSpline*

  Real4 cloudTint;          // rgb: the artist's cloud colour (linear); w unused

  int cloudProjection;      // kCloudProjectionDome or kCloudProjectionLayer
  int cloudType;            // kCloudTypeFbm, kCloudTypeCumulus or kCloudTypeCirrus
  Real cloudBaseKm;         // the layer's base above the ground, and its thickness (km)
  Real cloudThicknessKm;

  // The cloud tier's march (render.cloudTier; sky_core/pattern.h's cloudTierSettings): the view
  // steps as a multiple of the balanced tier's (kCloudViewSteps .. kCloudMaxViewSteps), and the
  // steps of each shadow ray.
  Real cloudStepScale;      // [kCloudMinStepScale, kCloudMaxStepScale]
  int cloudShadowSteps;     // [1, kCloudShadowSteps]
  int cloudTier;            // kCloudTier*: which tier the two above are (for readouts)
  int cloudNoise;           // kCloudNoiseProcedural or kCloudNoiseBaked

  Real4 cloudWind;          // xyz: the wind's unit direction (horizontal, style frame); w: 1 / feature size (1/km)
  Real4 cloudAmbientTop;    // rgb: the sky's mean radiance over the upper hemisphere at the layer (host)
  Real4 cloudAmbientBottom; // rgb: over the lower hemisphere (the ground and the haze below it)
  Real4 cloudAirShadow;     // x: how much the layer shadows the air's in-scattering, [0, 1] (0: off); yzw unused

  Real4 cloudBlobs[kMaxCloudBlobs];                // xyz unit direction, w radius
  Real4 cloudBlobStrengths[kMaxCloudBlobs / 4];    // strength of blob i: [i / 4][i % 4]
  Real4 cloudVertices[kMaxCloudVertices];          // xyz unit direction, w = 1 / |v_i x v_i+1| (0: none)
  Real4 cloudSplineSpans[kMaxCloudSplines];        // x first vertex, y vertex count, z half width, w strength
  Real4 cloudSplineBounds[kMaxCloudSplines];       // xyz cone axis, w cos(cone radius); -2: unbounded
  Real4 cloudSplineFill[kMaxCloudSplines];         // xyz reference direction, w fill mode (kCloudFill*)
};

// The cloud layer along one view direction: its opacity and the radiance it sends to the
// viewer where it is opaque (composited as L = L_behind (1 - alpha) + radiance alpha).
struct CloudLayer {
  Real alpha;
  Real3 radiance;
};

// The layer along one view direction (projection "layer"): its opacity, the light it sends
// towards the viewer (at the cloud, before the air in front of it) and the
// transmittance-weighted distance to it (km).
struct CloudVolume {
  Real alpha;
  Real3 radiance;
  Real distance;
  Real airShadow;  // how much of the sun's light the air in front of the cloud gets (1: unshadowed)
  Real skyShadow;  // the factor on the sky seen past the cloud and through the gaps (1: unshadowed)
};

#endif  // AOAS_PATTERN_TYPES_GLSL
