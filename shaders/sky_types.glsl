// Types and constants of the AOAS sky model, shared by GLSL and C++ (see sky_model.glsl
// for the rules of the subset). The host fills SkyParams; the model reads it.

#ifndef AOAS_SKY_TYPES_GLSL
#define AOAS_SKY_TYPES_GLSL

const Real kPi = Real(3.14159265358979323846);

// Model tiers (SkyParams.model).
const int kModelOneil = 0;
const int kModelIntegrated = 1;
const int kModelLut = 2;        // single scattering, the sun's transmittance from a table

// The multiple-scattering bake (after Hillaire 2020, 5.5): directions per texel (kMsZeniths
// bands of zenith cosine, half of them above the horizon, x kMsAzimuths) and steps along each.
// Measured against the path tracer (sun 10 to -6 degrees): 8 bands left the second order up
// to 16 % off where the sky is lit from the horizon (12: 4.6 % RMS at -6 degrees against 6.4);
// 6 azimuths do as well as 8 by day and better in twilight (3.7 % against 4.7 at -6 degrees);
// 10, 12 and 20 steps agree within 0.1 points.
const int kMsZeniths = 12;
const int kMsAzimuths = 6;
const int kMsSteps = 10;
// The bake's second pass (the third order, gathered from the second; sky_model.glsl): its
// azimuths about the zenith, on the same rays (8 changed nothing but its cost).
const int kMsOrderAzimuths = 4;


// Ground modes (SkyParams.groundMode).
const int kGroundLit = 0;
const int kGroundHorizon = 1;
const int kGroundColor = 2;

// Tone-mapping operators (tonemap.glsl).
const int kToneExposure = 0;  // O'Neil's 1 - exp(-k L)
const int kToneReinhard = 1;  // x / (1 + x)
const int kToneAces = 2;      // Narkowicz 2015 fit of the ACES filmic curve
const int kToneLinear = 3;    // clamp(x, 0, 1)

// Every parameter the sky model reads. Filled by the host (sky_core/src/sky_params.cpp)
// from a Style; mirrored as a uniform block by the GPU renderer.
struct SkyParams {
  int model;                  // kModelOneil | kModelIntegrated | kModelLut
  int viewSamples;            // primary samples along the view ray, [1, 1024]
  int lightSamples;           // samples towards the sun (integrated tier), [1, 1024]
  int groundMode;             // kGround*
  int transmittanceWidth;     // the lut tier's table T(r, mu): texels along mu, [16, 1024]
  int transmittanceHeight;    // texels along r, [4, 512]
  int viewTableWidth;         // the lut tier's view table (azimuth from the sun); 0: none,
  int viewTableHeight;        // each direction integrated instead (zenith angle; even)
  Real viewTableMuS;          // the sun's zenith cosine the view table was baked for
  int msTableWidth;           // the multiple-scattering table psi_ms(mu_s, h): texels along
  int msTableHeight;          // the sun's zenith cosine, along altitude; 0: none
  Real multipleScattering;    // the artist's factor on psi_ms: 0 single scattering, 1 physical

  Real planetRadius;          // R, km, > 0
  Real atmosphereHeight;      // top radius = R + atmosphereHeight, km, > 0
  Real rayleighScaleHeight;   // H_R, km, > 0
  Real mieScaleHeight;        // H_M, km, > 0
  Real ozoneCenter;           // altitude of the ozone tent's peak, km
  Real ozoneHalfWidth;        // half width of the tent, km (0 = no ozone)
  Real viewerAltitude;        // km above the ground, >= 0

  Real3 rayleighScattering;   // beta_R, 1/km, per channel
  Real3 mieScattering;        // beta_M,s, 1/km
  Real3 mieExtinction;        // beta_M,s + Mie absorption, 1/km
  Real mieG;                  // Cornette-Shanks asymmetry, clamped to [-0.999, 0.999]
  Real3 ozoneAbsorption;      // 1/km at the tent's peak (0 when disabled)

  // O'Neil tier: the same coefficients mapped onto his fixed geometry so that the vertical
  // optical depth from the ground matches per channel (host: oneilCoefficients()).
  Real3 oneilRayleigh;        // 1/km in the equivalent planet (R' = 40 T, top = 41 T)
  Real3 oneilMieScattering;
  Real3 oneilExtinction;      // Rayleigh + Mie extinction + ozone, mapped

  Real3 sunIlluminance;       // E: sun colour * intensity
  Real3 sunDirection;         // unit vector, style frame (+Y up)
  Real sunAngularRadius;      // radians
  Real sunLimbDarkening;      // linear law coefficient u, [0, 1]
  Real3 sunDiskRadiance;      // E * disk intensity; 0 hides the disk

  Real3 groundColor;          // albedo (lit) or flat colour (color mode)
  Real3 groundAlbedo;         // the ground's reflectance in the multiple-scattering bounce
  Real3 groundAmbient;        // irradiance from the sky on the ground (host: zenith radiance * pi)
};

// One of the multiple-scattering bake's directions from a point, with all that does not depend
// on the sun (sky_model.glsl, multipleScatteringRay).
// The transmittance table prepared at one altitude for lookups at many zenith cosines
// (sky_model.glsl, transmittanceRowAt and transmittanceRowLookup): what transmittanceTableUv
// and the filter compute from the altitude alone.
struct TransmittanceRow {
  Real r;        // R + h
  Real groundC;  // h (2R + h): a ray with mu < 0 meets the ground when (r mu)^2 >= it
  Real cTop;     // r^2 - top^2, never above 0
  Real dMin;     // the shortest distance to the top, and 1 / (longest - shortest), 0 when equal
  Real invSpan;
  int y0;        // the filter's rows and weight
  int y1;
  Real ay;
};

struct MsRay {
  bool valid;
  bool hitsGround;
  Real tEnd;
  Real3 seen;      // the integral of sigma_s T along the ray (f_ms's share)
  Real3 toGround;  // T to the ground, where it meets it
  TransmittanceRow stepRow[kMsSteps];
  Real stepT[kMsSteps];
  Real stepInvR[kMsSteps];
  Real3 stepWeightRayleigh[kMsSteps];  // T sigma_R dt
  Real3 stepWeightMie[kMsSteps];       // T sigma_M dt
  int stepOrderY0[kMsSteps];           // the multiple-scattering table's rows at the step's
  int stepOrderY1[kMsSteps];           // altitude, and the filter's weight between them
  Real stepOrderAy[kMsSteps];
};

// The multiple-scattering bake's sums over a texel's directions (sky_model.glsl): the second
// order; its moments on the spherical harmonics that the phase functions read, in the texel's
// frame (z up, x towards the sun's azimuth; the field is mirror-symmetric about the sun's
// vertical plane, so only cosine terms): P2(mu) (anisotropic), sin^2 cos(2 phi) (spread) and
// sin cos(phi) (sunward); and f_ms's share.
struct MsSums {
  Real3 second;
  Real3 anisotropic;
  Real3 spread;
  Real3 sunward;
  Real3 fraction;
};

// What the phase functions make of the multiple-scattering field's shape towards a view
// (sky_model.glsl, multipleScatteringPhase): Rayleigh's factor and Mie's, times psi_ms.
struct MsPhase {
  Real3 rayleigh;
  Real3 mie;
};

// The table's planes (sky_model.glsl, multipleScatteringSource): psi_ms, then the second order's
// moments that the phase functions read, each over the second order itself.
const int kMsPlanes = 4;

// The four texels a value is filtered from in a table, and its weights between them
// (sky_model.glsl: linearTableCell for the transmittance and multiple-scattering tables,
// viewTableCell for the view table's halves).
struct TableCell {
  int x0;
  int x1;
  int y0;
  int y1;
  Real ax;
  Real ay;
};

// What a tier computes along one view ray.
struct SkySample {
  Real3 inscatter;            // single-scattered radiance reaching the viewer
  Real3 transmittance;        // along the ray through the atmosphere (to the ground if hit);
                              // the oneil tier computes it only where it is read (ground
                              // rays, rays within the sun disk's reach) and leaves 0 elsewhere
  bool hitsGround;
  Real3 groundIrradiance;     // at the ground point (sun through the atmosphere + ambient)
};

// The lut tier's single-scattering sums along one view ray, without the phase functions
// (which hold the sun's sharp Mie peak): what its view table stores per texel.
struct LutView {
  Real3 rayleigh;             // E beta_R * integral; times the Rayleigh phase: radiance
  Real3 mie;                  // E beta_M,s * integral; times the Mie phase: radiance
  Real3 transmittance;        // along the ray (to the ground if hit)
  Real3 multiple;             // E k integral of sigma_s T psi_ms: radiance (isotropic, no phase)
};

// The part of a view ray inside the atmosphere: [tStart, tEnd], and whether it ends on the
// ground. valid is false when the ray misses the atmosphere (viewer in space).
struct RaySegment {
  Real tStart;
  Real tEnd;
  bool hitsGround;
  bool valid;
};

// A point along a view ray: altitude, and the view and sun zenith cosines there.
// The i-th of n steps of [a, a + span] at midpoints warped towards a (t = a + u^2 span, u the
// midpoint of [i / n, (i + 1) / n]): its start ta, its sample t and its length dt
// (sky_model.glsl, warpedStep).
struct WarpedStep {
  Real ta;
  Real t;
  Real dt;
};

struct RayPoint {
  Real h;
  Real mu;
  Real mu_s;
};

#endif  // AOAS_SKY_TYPES_GLSL
