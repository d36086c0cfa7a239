// The style's fields, each described once: its JSON pointer, the member it lives in, its accepted
// range, its unit and how the editor shows it. The loader (style_json.cpp) reads the keys of a
// document in this order and checks them against these ranges, the saver writes them in this
// order, and the editor's panels take their labels and slider spans from here. The schema
// (styles/aoas-style.schema.json) and the key tables of docs/style-format.md are checked against
// this table by the tests. A new style field is one line here, plus the model code that uses it.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "sky_core/lut.h"
#include "sky_core/style.h"

namespace sky {

// The accepted values of a number (and of each channel of a colour, and of an integer).
struct FieldRange {
  double lo = 0.0;
  double hi = 0.0;
  bool loOpen = false;  // lo itself is excluded
  bool hiOpen = false;

  constexpr bool contains(double v) const {
    return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
  }
  std::string text() const;  // "[0.001, 1000000]", "(0, 90]": as messages and the docs write it
};

constexpr FieldRange closedRange(double lo, double hi) { return {lo, hi, false, false}; }
constexpr FieldRange aboveZeroTo(double hi) { return {0.0, hi, true, false}; }

// How the editor shows a field: its label and, for numbers, the slider's span (inside the
// accepted range, often narrower: the planet's radius slides from 1 km, the file may say 1 m),
// the printf format of the shown value and whether the slider is logarithmic.
struct FieldUi {
  const char* label = "";
  double min = 0.0;
  double max = 0.0;
  const char* format = "";
  bool logarithmic = false;
  // An angle around the horizon: shown and edited as the same direction within [min, max], one
  // turn, whatever turn the file writes it in (200 degrees shows as -160).
  bool wrapsAround = false;
};

// The value a wrapping field's control shows: v moved by whole turns into [ui.min, ui.max];
// other fields' values as they are.
inline double shownValue(const FieldUi& ui, double v) {
  if (!ui.wrapsAround || !(ui.max > ui.min) || !std::isfinite(v)) return v;
  const double turn = ui.max - ui.min, centre = 0.5 * (ui.min + ui.max);
  return centre + std::remainder(v - centre, turn);
}

// The names a choice is written with, in the order messages list them.
template <typename E>
struct EnumName {
  const char* name;
  E value;
};

inline constexpr EnumName<GroundMode> kGroundModeNames[] = {
    {"lit", GroundMode::Lit}, {"horizon", GroundMode::Horizon}, {"color", GroundMode::Color}};
// Reference is not a style's tier (the saver writes it as "integrated").
inline constexpr EnumName<ModelTier> kModelTierNames[] = {{"oneil", ModelTier::ONeil},
                                                          {"integrated", ModelTier::Integrated},
                                                          {"lut", ModelTier::Lut},
                                                          {"auto", ModelTier::Auto}};
inline constexpr EnumName<CloudTier> kCloudTierNames[] = {
    {"full", CloudTier::Full}, {"balanced", CloudTier::Balanced}, {"fast", CloudTier::Fast}, {"auto", CloudTier::Auto}};
inline constexpr EnumName<ToneOperator> kToneOperatorNames[] = {{"exposure", ToneOperator::Exposure},
                                                                {"reinhard", ToneOperator::Reinhard},
                                                                {"aces", ToneOperator::Aces},
                                                                {"linear", ToneOperator::Linear}};
inline constexpr EnumName<CloudShapeKind> kShapeKindNames[] = {{"points", CloudShapeKind::Points},
                                                               {"spline", CloudShapeKind::Spline}};
inline constexpr EnumName<CloudProjection> kCloudProjectionNames[] = {{"dome", CloudProjection::Dome},
                                                                      {"layer", CloudProjection::Layer}};
inline constexpr EnumName<CloudType> kCloudTypeNames[] = {
    {"fbm", CloudType::Fbm}, {"cumulus", CloudType::Cumulus}, {"cirrus", CloudType::Cirrus}};
inline constexpr EnumName<CloudNoise> kCloudNoiseNames[] = {{"procedural", CloudNoise::Procedural},
                                                            {"baked", CloudNoise::Baked}};

constexpr std::span<const EnumName<GroundMode>> enumNames(GroundMode) { return kGroundModeNames; }
constexpr std::span<const EnumName<ModelTier>> enumNames(ModelTier) { return kModelTierNames; }
constexpr std::span<const EnumName<CloudTier>> enumNames(CloudTier) { return kCloudTierNames; }
constexpr std::span<const EnumName<ToneOperator>> enumNames(ToneOperator) { return kToneOperatorNames; }
constexpr std::span<const EnumName<CloudShapeKind>> enumNames(CloudShapeKind) { return kShapeKindNames; }
constexpr std::span<const EnumName<CloudProjection>> enumNames(CloudProjection) { return kCloudProjectionNames; }
constexpr std::span<const EnumName<CloudType>> enumNames(CloudType) { return kCloudTypeNames; }
constexpr std::span<const EnumName<CloudNoise>> enumNames(CloudNoise) { return kCloudNoiseNames; }

// The member a field lives in, reached from its root (the style, a cloud shape or a point).
template <typename Root, typename T>
using FieldAccessor = T& (*)(Root&);

template <typename Root>
using FieldAccess =
    std::variant<FieldAccessor<Root, std::string>, FieldAccessor<Root, double>, FieldAccessor<Root, Rgb>,
                 FieldAccessor<Root, bool>, FieldAccessor<Root, int>, FieldAccessor<Root, std::uint32_t>,
                 FieldAccessor<Root, std::optional<int>>, FieldAccessor<Root, std::optional<Rgb>>,
                 FieldAccessor<Root, GroundMode>, FieldAccessor<Root, ModelTier>, FieldAccessor<Root, CloudTier>,
                 FieldAccessor<Root, ToneOperator>, FieldAccessor<Root, CloudShapeKind>,
                 FieldAccessor<Root, CloudProjection>, FieldAccessor<Root, CloudType>,
                 FieldAccessor<Root, CloudNoise>, FieldAccessor<Root, std::vector<CloudShape>>,
                 FieldAccessor<Root, std::vector<SkyPoint>>, FieldAccessor<Root, nlohmann::json>>;

template <typename Root>
struct Field {
  std::string_view pointer;  // JSON pointer from the root ("/clouds/layer/baseKm")
  FieldAccess<Root> access;
  FieldRange range{};        // numbers, integers and each channel of a colour
  std::string_view unit{};   // as the docs' tables write it ("km", "degrees"); "" for none
  FieldUi ui{};

  template <typename T>
  T& in(Root& root) const {
    return std::get<FieldAccessor<Root, T>>(access)(root);
  }
  template <typename T>
  const T& in(const Root& root) const {
    return std::get<FieldAccessor<Root, T>>(access)(const_cast<Root&>(root));
  }
  // The key: the pointer's last token.
  constexpr std::string_view key() const { return pointer.substr(pointer.rfind('/') + 1); }
};

using StyleField = Field<Style>;
using ShapeField = Field<CloudShape>;
using PointField = Field<SkyPoint>;

// A member of Root, as a field's accessor.
#define AOAS_FIELD_MEMBER(Root, path) (+[](Root & r) -> auto& { return r.path; })

inline constexpr FieldRange kAzimuthRangeDeg = closedRange(-360.0, 360.0);
inline constexpr FieldRange kElevationRangeDeg = closedRange(-90.0, 90.0);
inline constexpr FieldRange kCoefficientRangePerKm = closedRange(0.0, 10.0);
inline constexpr FieldRange kUnitRange = closedRange(0.0, 1.0);  // fractions and albedos
inline constexpr FieldRange kSeedRange = closedRange(0.0, 4294967295.0);
inline constexpr FieldRange kSmallAngleRangeDeg = aboveZeroTo(90.0);  // grain, blob radius, stroke width
inline constexpr FieldRange kIntensityRange = closedRange(0.0, 1e6);
inline constexpr FieldRange kSampleRange = closedRange(kMinSamples, kMaxSamples);
// The editor's span of a scattering or absorption coefficient's strength (1/km).
inline constexpr FieldUi coefficientUi(const char* label) { return {label, 1e-6, 10.0, "%.5f", true}; }

#define AOAS_S(path) AOAS_FIELD_MEMBER(Style, path)
// The style's keys in document order (the order the loader reads them and the saver writes them).
// "format" and "version" are the header's, checked before any of these.
inline constexpr StyleField kStyleFields[] = {
    {"/name", AOAS_S(name), {}, "", {"name"}},
    {"/description", AOAS_S(description), {}, "", {"description"}},

    {"/atmosphere/planetRadiusKm", AOAS_S(atmosphere.planetRadiusKm), closedRange(1e-3, 1e6), "km",
     {"planet radius", 1.0, 1e6, "%.0f km", true}},
    {"/atmosphere/atmosphereHeightKm", AOAS_S(atmosphere.atmosphereHeightKm), closedRange(1e-3, 1e5), "km",
     {"atmosphere height", 0.1, 1e5, "%.1f km", true}},
    {"/atmosphere/rayleighScaleHeightKm", AOAS_S(atmosphere.rayleighScaleHeightKm), closedRange(1e-3, 1e4), "km",
     {"Rayleigh scale height", 0.01, 1e4, "%.2f km", true}},
    {"/atmosphere/mieScaleHeightKm", AOAS_S(atmosphere.mieScaleHeightKm), closedRange(1e-3, 1e4), "km",
     {"Mie scale height", 0.01, 1e4, "%.2f km", true}},
    {"/atmosphere/ozone/enabled", AOAS_S(atmosphere.ozone.enabled), {}, "", {"ozone layer"}},
    {"/atmosphere/ozone/absorptionPerKm", AOAS_S(atmosphere.ozone.absorptionPerKm), kCoefficientRangePerKm, "1/km",
     coefficientUi("ozone absorption")},
    {"/atmosphere/ozone/peakAltitudeKm", AOAS_S(atmosphere.ozone.peakAltitudeKm), closedRange(0.0, 1e5), "km",
     {"ozone peak altitude", 0.0, 1e3, "%.1f km", true}},
    {"/atmosphere/ozone/widthKm", AOAS_S(atmosphere.ozone.widthKm), closedRange(1e-3, 1e5), "km",
     {"ozone layer width", 0.1, 1e3, "%.1f km", true}},
    {"/atmosphere/multipleScattering", AOAS_S(atmosphere.multipleScattering), closedRange(0.0, 2.0), "",
     {"multiple scattering", 0.0, 2.0, "%.2f"}},
    {"/atmosphere/cloudShadows/enabled", AOAS_S(atmosphere.cloudShadows.enabled), {}, "", {"cloud shadows in the air"}},
    {"/atmosphere/cloudShadows/strength", AOAS_S(atmosphere.cloudShadows.strength), kUnitRange, "",
     {"shadow strength", 0.0, 1.0, "%.2f"}},

    {"/scattering/rayleighPerKm", AOAS_S(scattering.rayleighPerKm), kCoefficientRangePerKm, "1/km",
     coefficientUi("Rayleigh scattering")},
    {"/scattering/miePerKm", AOAS_S(scattering.miePerKm), kCoefficientRangePerKm, "1/km",
     coefficientUi("Mie scattering")},
    {"/scattering/mieAbsorptionPerKm", AOAS_S(scattering.mieAbsorptionPerKm), kCoefficientRangePerKm, "1/km",
     coefficientUi("Mie absorption")},
    {"/scattering/mieAnisotropy", AOAS_S(scattering.mieAnisotropy), closedRange(-1.0, 1.0), "",
     {"Mie anisotropy g", -1.0, 1.0, "%.3f"}},

    {"/sun/azimuthDeg", AOAS_S(sun.azimuthDeg), kAzimuthRangeDeg, "degrees", {"azimuth", -180.0, 180.0, "%.1f deg", false, true}},
    {"/sun/elevationDeg", AOAS_S(sun.elevationDeg), kElevationRangeDeg, "degrees",
     {"elevation", -90.0, 90.0, "%.2f deg"}},
    {"/sun/color", AOAS_S(sun.color), closedRange(0.0, 1e4), "linear RGB", {"colour"}},  // a tint, may exceed 1
    {"/sun/intensity", AOAS_S(sun.intensity), kIntensityRange, "", {"intensity", 0.0, 1e6, "%.2f", true}},
    {"/sun/disk/visible", AOAS_S(sun.disk.visible), {}, "", {"disk visible"}},
    {"/sun/disk/angularRadiusDeg", AOAS_S(sun.disk.angularRadiusDeg), closedRange(0.0, 45.0), "degrees",
     {"disk radius", 0.0, 45.0, "%.3f deg", true}},
    {"/sun/disk/intensity", AOAS_S(sun.disk.intensity), kIntensityRange, "",
     {"disk intensity", 0.0, 1e6, "%.1f", true}},
    {"/sun/disk/limbDarkening", AOAS_S(sun.disk.limbDarkening), kUnitRange, "",
     {"limb darkening", 0.0, 1.0, "%.2f"}},

    {"/viewer/altitudeKm", AOAS_S(viewer.altitudeKm), closedRange(0.0, 1e5), "km",
     {"viewer altitude", 0.0, 1e5, "%.2f km", true}},

    {"/ambiguity/radiusDeg", AOAS_S(ambiguity.radiusDeg), closedRange(0.0, 90.0), "degrees",
     {"radius", 0.0, 90.0, "%.2f deg"}},
    {"/ambiguity/grainDeg", AOAS_S(ambiguity.grainDeg), kSmallAngleRangeDeg, "degrees",
     {"grain", 0.01, 90.0, "%.2f deg", true}},
    {"/ambiguity/seed", AOAS_S(ambiguity.seed), kSeedRange, "", {"seed"}},

    {"/clouds/projection", AOAS_S(clouds.projection), {}, "", {"projection"}},
    {"/clouds/type", AOAS_S(clouds.type), {}, "", {"type"}},
    {"/clouds/noise", AOAS_S(clouds.noise), {}, "", {"noise"}},
    {"/clouds/layer/baseKm", AOAS_S(clouds.layer.baseKm), closedRange(0.0, 1e3), "km", {"base", 0.0, 20.0, "%.2f km"}},
    {"/clouds/layer/thicknessKm", AOAS_S(clouds.layer.thicknessKm), closedRange(0.01, 100.0), "km",
     {"thickness", 0.01, 20.0, "%.2f km", true}},
    {"/clouds/windDeg", AOAS_S(clouds.windDeg), kAzimuthRangeDeg, "degrees", {"wind", -180.0, 180.0, "%.0f deg", false, true}},
    {"/clouds/coverage", AOAS_S(clouds.coverage), kUnitRange, "", {"coverage", 0.0, 1.0, "%.2f"}},
    {"/clouds/density", AOAS_S(clouds.density), closedRange(0.0, 100.0), "", {"density", 0.0, 100.0, "%.2f", true}},
    {"/clouds/complexity", AOAS_S(clouds.complexity), closedRange(1, 8), "", {"complexity", 1, 8, "%d"}},
    {"/clouds/scaleDeg", AOAS_S(clouds.scaleDeg), aboveZeroTo(180.0), "degrees",
     {"scale", 0.1, 180.0, "%.1f deg", true}},
    {"/clouds/softness", AOAS_S(clouds.softness), kUnitRange, "", {"softness", 0.0, 1.0, "%.2f"}},
    {"/clouds/seed", AOAS_S(clouds.seed), kSeedRange, "", {"seed"}},
    {"/clouds/color", AOAS_S(clouds.color), kUnitRange, "linear RGB", {"colour"}},
    {"/clouds/shapes", AOAS_S(clouds.shapes), {}, "", {"shapes"}},

    {"/ground/mode", AOAS_S(ground.mode), {}, "", {"mode"}},
    {"/ground/color", AOAS_S(ground.color), kUnitRange, "linear RGB", {"colour"}},
    {"/ground/albedo", AOAS_S(ground.albedo), kUnitRange, "linear RGB", {"albedo"}},  // absent: the colour

    {"/render/model", AOAS_S(render.model), {}, "", {"model tier"}},
    {"/render/viewSamples", AOAS_S(render.viewSamples), kSampleRange, "", {"view samples", kMinSamples, kMaxSamples, "%d", true}},
    {"/render/lightSamples", AOAS_S(render.lightSamples), kSampleRange, "",
     {"light samples", kMinSamples, kMaxSamples, "%d", true}},
    {"/render/maxErrorPercent", AOAS_S(render.maxErrorPercent), closedRange(0.01, 100.0), "%",
     {"error budget", 0.01, 100.0, "%.2f %%", true}},
    {"/render/cloudTier", AOAS_S(render.cloudTier), {}, "", {"cloud tier"}},
    {"/render/transmittanceWidth", AOAS_S(render.transmittanceWidth),
     closedRange(kMinTransmittanceWidth, kMaxTransmittanceWidth), "texels",
     {"table width", kMinTransmittanceWidth, kMaxTransmittanceWidth, "%d"}},
    {"/render/transmittanceHeight", AOAS_S(render.transmittanceHeight),
     closedRange(kMinTransmittanceHeight, kMaxTransmittanceHeight), "texels",
     {"table height", kMinTransmittanceHeight, kMaxTransmittanceHeight, "%d"}},

    {"/tonemap/exposure", AOAS_S(tonemap.exposure), closedRange(0.0, 1e6), "", {"exposure", 0.0, 1e3, "%.3f", true}},
    {"/tonemap/operator", AOAS_S(tonemap.op), {}, "", {"operator"}},

    {"/extras", AOAS_S(extras), {}, "", {"extras"}},
};
#undef AOAS_S

#define AOAS_SHAPE(path) AOAS_FIELD_MEMBER(CloudShape, path)
// A cloud shape's keys, from the shape ("/radiusDeg"), in the order the saver writes them. Points
// shapes have radiusDeg; splines have closed, widthDeg and fill.
inline constexpr ShapeField kShapeFields[] = {
    {"/kind", AOAS_SHAPE(kind), {}, "", {"kind"}},
    {"/points", AOAS_SHAPE(points), {}, "", {"points"}},
    {"/closed", AOAS_SHAPE(closed), {}, "", {"closed"}},
    {"/widthDeg", AOAS_SHAPE(widthDeg), kSmallAngleRangeDeg, "degrees", {"stroke width", 0.1, 90.0, "%.2f deg", true}},
    {"/fill", AOAS_SHAPE(fill), {}, "", {"filled"}},
    {"/radiusDeg", AOAS_SHAPE(radiusDeg), kSmallAngleRangeDeg, "degrees", {"blob radius", 0.1, 90.0, "%.2f deg", true}},
    {"/strength", AOAS_SHAPE(strength), closedRange(0.0, 10.0), "", {"strength", 0.0, 10.0, "%.2f"}},
};
#undef AOAS_SHAPE

// A shape's point, from the point.
inline constexpr PointField kPointFields[] = {
    {"/azimuthDeg", AOAS_FIELD_MEMBER(SkyPoint, azimuthDeg), kAzimuthRangeDeg, "degrees", {"azimuth"}},
    {"/elevationDeg", AOAS_FIELD_MEMBER(SkyPoint, elevationDeg), kElevationRangeDeg, "degrees", {"elevation"}},
};

// The field at pointer. Evaluated at compile time where the pointer is a constant, so that a
// pointer naming no field does not build.
template <typename Root, std::size_t N>
constexpr const Field<Root>& fieldAt(const Field<Root> (&fields)[N], std::string_view pointer) {
  for (const Field<Root>& f : fields)
    if (f.pointer == pointer) return f;
  throw std::out_of_range("no style field at this pointer");
}
consteval const StyleField& styleField(std::string_view pointer) { return fieldAt(kStyleFields, pointer); }
consteval const ShapeField& shapeField(std::string_view pointer) { return fieldAt(kShapeFields, pointer); }

}  // namespace sky
