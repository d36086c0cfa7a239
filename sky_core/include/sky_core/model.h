// The shared sky model (shaders/sky_types.glsl, sky_model.glsl, tonemap.glsl,
// projection.glsl) seen from
// C++, twice: sky::gpu in float (what the GPU computes; the CPU evaluator) and sky::dbl in
// double (the reference's building blocks). The function bodies live in the GLSL files
// and are compiled once per precision in model_float.cpp / model_double.cpp; this header
// declares the ones C++ code calls.
#pragma once

#include "sky_core/glsl_compat.h"

#define AOAS_DECLARE_MODEL_API                                                              \
  Real safeSqrt(Real a);                                                                    \
  Real radiusSquaredExcess(Real R, Real h);                                                 \
  Real altitudeAlongRay(Real R, Real h, Real mu, Real t);                                   \
  Real cosineAlongRay(Real R, Real h, Real mu, Real mu0, Real nu0, Real t);                 \
  RayPoint rayPointAt(Real R, Real h, Real mu, Real mu_s, Real nu, Real t);                \
  Real sphereExitDistance(Real b, Real c);                                                  \
  Real sphereEntryDistance(Real b, Real c);                                                 \
  bool rayHitsGround(Real R, Real h, Real mu);                                              \
  Real horizonCosine(Real R, Real h);                                                       \
  Real perigeeAltitude(Real R, Real h, Real c);                                                       \
  RaySegment atmosphereSegment(Real R, Real Htop, Real h, Real mu);                         \
  Real distanceToTop(Real R, Real Htop, Real h, Real mu);                                   \
  Real rayleighPhase(Real nu);                                                              \
  Real clampAnisotropy(Real g);                                                             \
  Real cornetteShanksPhase(Real g, Real nu);                                                \
  Real henyeyGreensteinPhase(Real g, Real nu);                                              \
  Real rayleighDensity(IN(SkyParams) p, Real h);                                            \
  Real mieDensity(IN(SkyParams) p, Real h);                                                 \
  Real ozoneDensity(IN(SkyParams) p, Real h);                                               \
  Real3 extinctionAt(IN(SkyParams) p, Real h);                                              \
  bool sunDiskReaches(IN(SkyParams) p, Real nu);                                            \
  Real3 sunDisk(IN(SkyParams) p, IN(Real3) viewDir, IN(Real3) transmittance);               \
  Real3 columnsToDepth(IN(SkyParams) p, Real columnR, Real columnM, Real columnO);          \
  Real3 opticalDepthToTop(IN(SkyParams) p, Real h, Real mu, int n);                         \
  Real3 integratedSunTransmittance(IN(SkyParams) p, Real h, Real mu_s);                     \
  Real tableCoordFromUnit(Real x, int n);                                                   \
  Real tableUnitFromCoord(Real u, int n);                                                   \
  Real2 transmittanceTableUv(IN(SkyParams) p, Real h, Real mu);                             \
  Real2 transmittanceTableRay(IN(SkyParams) p, Real2 uv);                                   \
  Real3 transmittanceTableTexel(IN(SkyParams) p, int x, int y);                             \
  Real3 transmittanceTableLookup(IN(SkyParams) p, Real2 uv);                                \
  Real3 lutSunTransmittance(IN(SkyParams) p, Real h, Real mu_s);                            \
  Real2 shadowInterval(Real R, Real h, Real mu, Real mu_s, Real nu, Real a, Real b);        \
  Real3 viewColumns(IN(SkyParams) p, Real h, Real mu, Real a, Real b, int n);               \
  SkySample emptySkySample();                                                               \
  SkySample integratedSky(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu);            \
  LutView lutView(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu);                    \
  SkySample lutSample(IN(SkyParams) p, IN(LutView) v, Real h, Real mu, Real mu_s, Real nu);  \
  SkySample lutSky(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu);                   \
  Real3 viewTableTexel(int plane, int x, int y);                                            \
  Real3 viewTableSoftening(IN(SkyParams) p, int plane);                                     \
  Real3 viewTableEncode(IN(SkyParams) p, int plane, IN(Real3) v);                           \
  Real3 viewTableDecode(IN(SkyParams) p, int plane, IN(Real3) y);                           \
  Real2 viewTableCoord(Real R, Real h, Real mu, Real cosAz, bool ground);                   \
  Real2 viewTableRay(Real R, Real h, Real2 uc, bool ground);                                \
  Real viewSunCosine(Real mu, Real mu_s, Real cosAz);                                       \
  LutView viewTableBakeTexel(IN(SkyParams) p, int x, int y);                                \
  LutView viewTableLookup(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu);            \
  Real oneilScale(Real c);                                                                  \
  Real oneilDensity(Real T, Real h);                                                        \
  Real oneilDepthUp(Real T, Real density, Real c);                                          \
  Real oneilDepthToSpace(Real T, Real h, Real density, Real c);                             \
  Real3 oneMinusExpOver(IN(Real3) k, Real d, IN(Real3) expKd);                              \
  SkySample oneilSky(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu);                 \
  Real3 domeApex(IN(Real3) viewerDome, IN(Real3) domeCentre, IN(Real3) domeUp);             \
  Real3 domeViewDirection(IN(Real3) viewerDome, IN(Real3) fragmentDome, IN(Real3) apex);    \
  SkySample skySample(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu);                \
  Real3 tierSunTransmittance(IN(SkyParams) p, Real h, Real mu_s);                           \
  Real3 horizonDirection(IN(Real3) d, IN(Real3) up, Real muHorizon);                        \
  Real tierPlanetRadius(IN(SkyParams) p);                                                   \
  int groundModeOf(IN(SkyParams) p);                                                        \
  TableCell linearTableCell(Real2 uv, int w, int n);                                        \
  MsSums multipleScatteringBakeSums(IN(SkyParams) p, int x, int y);                         \
  MsSums multipleScatteringGather(IN(SkyParams) p, Real h, Real mu_s);                      \
  MsSums emptyMsSums();                                                                     \
  MsRay multipleScatteringRay(IN(SkyParams) p, Real h, Real mu);                            \
  void multipleScatteringAccumulate(IN(SkyParams) p, IN(MsRay) ray, Real h, Real mu, Real mu_s, Real share,      \
                                    INOUT(MsSums) sums);                                    \
  Real multipleScatteringZenith(int i);                                                     \
  Real multipleScatteringZenithShare(int i);                                                \
  Real3 multipleScatteringRatio(IN(Real3) moment, IN(Real3) second);                        \
  Real3 multipleScatteringBack(IN(SkyParams) p, IN(MsRay) ray);                             \
  Real3 multipleScatteringOrderLookup(IN(SkyParams) p, int y0, int y1, Real ay, Real mu_s);  \
  MsPhase multipleScatteringField(IN(SkyParams) p, Real h, Real mu_s, Real mu_v, Real nu); \
  MsPhase multipleScatteringPhase(IN(SkyParams) p, IN(Real3) a2, IN(Real3) s2, IN(Real3) d1, Real mu_s, Real mu_v, Real nu); \
  Real3 multipleScatteringOrderAccumulate(IN(SkyParams) p, IN(MsRay) ray, Real h, Real mu, Real mu_s, Real share); \
  Real3 multipleScatteringTotal(IN(Real3) second, IN(Real3) third, IN(Real3) fraction);     \
  Real3 multipleScatteringOrderBakeTexel(IN(SkyParams) p, int x, int y);                    \
  Real2 multipleScatteringTexelRay(IN(SkyParams) p, int x, int y);                          \
  Real3 multipleScatteringLookup(IN(SkyParams) p, Real h, Real mu_s);                       \
  Real3 multipleScatteringSource(IN(SkyParams) p, Real h, Real mu_s, Real mu_v, Real nu, IN(Real3) sigmaR, IN(Real3) sigmaM); \
  bool multipleScatteringOn(IN(SkyParams) p);                                               \
  bool groundInView();                                                                      \
  bool planetShadowInView();                                                                \
  Real3 composeRadiance(IN(SkyParams) p, IN(Real3) d, IN(SkySample) s, IN(Real3) horizonInscatter); \
  Real3 skyRadianceAndInscatter(IN(SkyParams) p, IN(Real3) d, IN(Real3) up, OUT(Real3) inscatter); \
  Real3 skyRadiance(IN(SkyParams) p, IN(Real3) d, IN(Real3) up);                            \
  Real toneCurve(Real x, int op);                                                           \
  Real srgbEncode(Real c);                                                                  \
  Real3 tonemapToSrgb(IN(Real3) radiance, Real exposure, int op);                           \
  Real3 faceDirection(IN(Real3) forward, IN(Real3) right, IN(Real3) down, Real s, Real t);  \
  Real3 equirectDirection(Real u, Real v, Real yaw);                                        \
  Real3 domeDirection(Real s, Real t);

namespace sky::gpu {
using Real = float;
using Real2 = glm::vec2;
using Real3 = glm::vec3;
using Real4 = glm::vec4;
#include "sky_types.glsl"
AOAS_DECLARE_MODEL_API
}  // namespace sky::gpu

namespace sky::dbl {
using Real = double;
using Real2 = glm::dvec2;
using Real3 = glm::dvec3;
using Real4 = glm::dvec4;
#undef AOAS_SKY_TYPES_GLSL
#include "sky_types.glsl"
AOAS_DECLARE_MODEL_API
}  // namespace sky::dbl
