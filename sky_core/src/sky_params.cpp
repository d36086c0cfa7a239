#include "sky_core/sky_params.h"

#include "aoas_sky_params_fields.h"

#include <algorithm>
#include <cmath>

namespace sky {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

glm::dvec3 toVec(const Rgb& c) { return {c[0], c[1], c[2]}; }

int clampSamples(int n) { return std::clamp(n, kMinSamples, kMaxSamples); }

// Integral of exp(-h/H) from 0 to top: H (1 - exp(-top/H)).
double exponentialColumn(double scaleHeight, double top) {
  return scaleHeight * -std::expm1(-top / scaleHeight);
}

// Integral of the ozone tent (peak 1) between the ground and the top.
double ozoneColumn(const OzoneLayer& o, double top) {
  const double halfWidth = 0.5 * o.widthKm;
  if (!o.enabled || halfWidth <= 0.0) return 0.0;
  // Integrate the tent max(0, 1 - |h - c| / w) over [0, top] in closed form, piecewise.
  auto integralUpTo = [&](double h) {  // integral from -inf to h
    const double a = o.peakAltitudeKm - halfWidth, c = o.peakAltitudeKm, b = o.peakAltitudeKm + halfWidth;
    if (h <= a) return 0.0;
    if (h <= c) return 0.5 * (h - a) * (h - a) / halfWidth;
    if (h <= b) return halfWidth - 0.5 * (b - h) * (b - h) / halfWidth;
    return halfWidth;
  };
  return integralUpTo(top) - integralUpTo(0.0);
}

}  // namespace

glm::dvec3 directionFromAzimuthElevation(double azimuthDeg, double elevationDeg) {
  const double az = azimuthDeg * kDegToRad, el = elevationDeg * kDegToRad;
  return {std::sin(az) * std::cos(el), std::sin(el), -std::cos(az) * std::cos(el)};
}

glm::dvec3 verticalOpticalDepth(const Style& style) {
  const Atmosphere& a = style.atmosphere;
  const Scattering& s = style.scattering;
  const double top = a.atmosphereHeightKm;
  const glm::dvec3 mieExt = toVec(s.miePerKm) + toVec(s.mieAbsorptionPerKm);
  return toVec(s.rayleighPerKm) * exponentialColumn(a.rayleighScaleHeightKm, top) +
         mieExt * exponentialColumn(a.mieScaleHeightKm, top) +
         toVec(a.ozone.absorptionPerKm) * ozoneColumn(a.ozone, top);
}

OneilCoefficients oneilCoefficients(const Style& style) {
  const Atmosphere& a = style.atmosphere;
  const Scattering& s = style.scattering;
  const double top = a.atmosphereHeightKm;
  // O'Neil's zenith optical depth per unit coefficient, from the ground of his planet:
  // oneilDepthUp(T, density 1, cos 1) = T * scale(1).
  const double oneilColumn = dbl::oneilDepthUp(top, 1.0, 1.0);
  const double rayleighColumn = exponentialColumn(a.rayleighScaleHeightKm, top);
  const double mieColumn = exponentialColumn(a.mieScaleHeightKm, top);
  OneilCoefficients c;
  c.rayleigh = toVec(s.rayleighPerKm) * (rayleighColumn / oneilColumn);
  c.mieScattering = toVec(s.miePerKm) * (mieColumn / oneilColumn);
  c.extinction = c.rayleigh + (toVec(s.miePerKm) + toVec(s.mieAbsorptionPerKm)) * (mieColumn / oneilColumn) +
                 toVec(a.ozone.absorptionPerKm) * (ozoneColumn(a.ozone, top) / oneilColumn);
  return c;
}

dbl::SkyParams makeSkyParams(const Style& style, ModelTier tier) {
  const Atmosphere& a = style.atmosphere;
  const Scattering& s = style.scattering;
  const TierDefaults defaults = tierDefaults(tier);
  dbl::SkyParams p{};
  p.model = tier == ModelTier::ONeil ? dbl::kModelOneil : tier == ModelTier::Lut ? dbl::kModelLut : dbl::kModelIntegrated;
  p.transmittanceWidth = style.render.transmittanceWidth;
  p.transmittanceHeight = style.render.transmittanceHeight;
  p.viewSamples = clampSamples(style.render.viewSamples.value_or(defaults.viewSamples));
  p.lightSamples = clampSamples(style.render.lightSamples.value_or(defaults.lightSamples));
  switch (style.ground.mode) {
    case GroundMode::Lit: p.groundMode = dbl::kGroundLit; break;
    case GroundMode::Horizon: p.groundMode = dbl::kGroundHorizon; break;
    case GroundMode::Color: p.groundMode = dbl::kGroundColor; break;
  }
  p.planetRadius = a.planetRadiusKm;
  p.atmosphereHeight = a.atmosphereHeightKm;
  p.rayleighScaleHeight = a.rayleighScaleHeightKm;
  p.mieScaleHeight = a.mieScaleHeightKm;
  const bool ozone = a.ozone.enabled && a.ozone.widthKm > 0.0;
  p.ozoneCenter = a.ozone.peakAltitudeKm;
  p.ozoneHalfWidth = ozone ? 0.5 * a.ozone.widthKm : 0.0;
  p.viewerAltitude = std::max(style.viewer.altitudeKm, 0.0);
  p.mieG = std::clamp(s.mieAnisotropy, -0.999, 0.999);

  p.rayleighScattering = toVec(s.rayleighPerKm);
  p.mieScattering = toVec(s.miePerKm);
  p.mieExtinction = toVec(s.miePerKm) + toVec(s.mieAbsorptionPerKm);
  p.ozoneAbsorption = ozone ? toVec(a.ozone.absorptionPerKm) : glm::dvec3(0.0);

  Style mapped = style;
  if (!ozone) mapped.atmosphere.ozone.enabled = false;
  const OneilCoefficients oc = oneilCoefficients(mapped);
  p.oneilRayleigh = oc.rayleigh;
  p.oneilMieScattering = oc.mieScattering;
  p.oneilExtinction = oc.extinction;

  p.sunIlluminance = toVec(style.sun.color) * style.sun.intensity;
  p.sunDirection = directionFromAzimuthElevation(style.sun.azimuthDeg, style.sun.elevationDeg);
  p.sunAngularRadius = style.sun.disk.angularRadiusDeg * kDegToRad;
  p.sunLimbDarkening = std::clamp(style.sun.disk.limbDarkening, 0.0, 1.0);
  p.sunDiskRadiance = style.sun.disk.visible ? p.sunIlluminance * style.sun.disk.intensity : glm::dvec3(0.0);

  // The lit ground reflects its albedo (its colour in files from before ground.albedo).
  p.groundColor = toVec(style.ground.mode == GroundMode::Lit ? style.ground.reflectance() : style.ground.color);
  p.groundAlbedo = toVec(style.ground.reflectance());
  p.multipleScattering = std::clamp(style.atmosphere.multipleScattering, 0.0, 2.0);
  p.groundAmbient = glm::dvec3(0.0);
  return p;
}

int toneOperatorId(ToneOperator op) {
  switch (op) {
    case ToneOperator::Exposure: return gpu::kToneExposure;
    case ToneOperator::Reinhard: return gpu::kToneReinhard;
    case ToneOperator::Aces: return gpu::kToneAces;
    case ToneOperator::Linear: return gpu::kToneLinear;
  }
  return gpu::kToneExposure;
}

namespace {
int floatOf(int v) { return v; }
float floatOf(double v) { return float(v); }
glm::vec3 floatOf(const glm::dvec3& v) { return glm::vec3(v); }
}  // namespace

// The list is the whole struct (no padding between its 4-byte scalars and vec3s), so nothing
// is left out of the copy below, the GPU upload or `aoas params`.
#define AOAS_FIELD_SIZE(type, name) +sizeof(gpu::SkyParams::name)
static_assert(sizeof(gpu::SkyParams) == 0 AOAS_SKY_PARAMS_FIELDS(AOAS_FIELD_SIZE));
#undef AOAS_FIELD_SIZE
#define AOAS_FIELD_SIZE(type, name) +sizeof(dbl::SkyParams::name)
static_assert(sizeof(dbl::SkyParams) == 0 AOAS_SKY_PARAMS_FIELDS(AOAS_FIELD_SIZE));
#undef AOAS_FIELD_SIZE

// Every field (AOAS_SKY_PARAMS_FIELDS: the struct's own list), in float.
gpu::SkyParams toFloat(const dbl::SkyParams& d) {
  gpu::SkyParams f{};
#define AOAS_COPY_FIELD(type, name) f.name = floatOf(d.name);
  AOAS_SKY_PARAMS_FIELDS(AOAS_COPY_FIELD)
#undef AOAS_COPY_FIELD
  return f;
}

}  // namespace sky
