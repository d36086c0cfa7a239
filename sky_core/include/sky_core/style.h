// The style: everything an artist sets about a sky, in artist units (km, degrees, linear
// Rec.709 colours). The JSON file format (styles/aoas-style.schema.json) mirrors this
// struct one key per field; the defaults here are the built-in default style. Each field's range,
// unit and editor control are in sky_core/style_fields.h, the one list of the style's keys.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sky {

using Rgb = std::array<double, 3>;

// Lut: single scattering with a transmittance table (per style). Reference: the double
// quadrature (tests, bench, accuracy). Auto is a style's choice, resolved per style to the
// cheapest tier predicted to meet render.maxErrorPercent (sky_core/auto_tier.h).
enum class ModelTier { ONeil, Integrated, Reference, Lut, Auto };
// How exactly the cloud layer is marched (render.cloudTier), the most exact first: full (the top
// tier), balanced (what every file without the key means), fast; auto resolves per style to
// the cheapest within render.maxErrorPercent of full (sky_core/auto_tier.h, sky_core/pattern.h's
// cloudTierSettings).
enum class CloudTier { Full, Balanced, Fast, Auto };
enum class GroundMode { Lit, Horizon, Color };
enum class ToneOperator { Exposure, Reinhard, Aces, Linear };

// The gradient: the physically based composition of the atmosphere.
struct OzoneLayer {
  bool enabled = true;
  Rgb absorptionPerKm{0.650e-3, 1.881e-3, 0.085e-3};  // at the peak of the tent profile
  double peakAltitudeKm = 25.0;                        // centre of the tent
  double widthKm = 30.0;                               // full width of the tent (10..40 km)
};

// The cloud layer's shadow in the air (crepuscular rays, the haze beneath a deck): off in every
// file without the key (the layer's mean shadow only, as before it), on in new styles.
struct CloudShadows {
  bool enabled = false;    // new styles: true (defaultStyle)
  double strength = 1.0;   // [0, 1]: 1 the physical shadow, less lets the shadowed air keep some light
};

struct Atmosphere {
  double planetRadiusKm = 6360.0;
  double atmosphereHeightKm = 60.0;
  double rayleighScaleHeightKm = 8.0;
  double mieScaleHeightKm = 1.2;
  OzoneLayer ozone;
  // Light scattered more than once (sky_model.glsl, "Multiple scattering"): 0 single
  // scattering (what a file without the key means), 1 physical, up to 2 an artistic boost.
  double multipleScattering = 0.0;
  CloudShadows cloudShadows;
};

// The hue: scattering constants, any colour allowed (non-photoreal included).
struct Scattering {
  Rgb rayleighPerKm{5.802e-3, 13.558e-3, 33.1e-3};
  Rgb miePerKm{3.996e-3, 3.996e-3, 3.996e-3};
  Rgb mieAbsorptionPerKm{0.444e-3, 0.444e-3, 0.444e-3};
  double mieAnisotropy = 0.8;  // Cornette-Shanks g; |g| is clamped to 0.999
};

struct SunDisk {
  bool visible = true;
  double angularRadiusDeg = 0.2678;  // the real sun: 0.004675 rad
  double intensity = 1000.0;         // disk-centre radiance / sun illuminance (real sun ≈ 14560)
  double limbDarkening = 0.6;        // linear limb-darkening coefficient u
};

struct Sun {
  double azimuthDeg = 0.0;    // 0 = -Z (forward), 90 = +X
  double elevationDeg = 30.0; // above the horizon
  Rgb color{1.0, 1.0, 1.0};
  double intensity = 20.0;    // illuminance scale: the sky is linear in it
  SunDisk disk;
};

struct Viewer {
  double altitudeKm = 0.0;    // above the ground, in earth space
};

struct Ambiguity {
  double radiusDeg = 0.0;     // 0 = no perturbation
  double grainDeg = 1.0;
  std::uint32_t seed = 1;
};

struct SkyPoint {
  double azimuthDeg = 0.0;
  double elevationDeg = 0.0;
  friend bool operator==(const SkyPoint&, const SkyPoint&) = default;
};

enum class CloudShapeKind { Points, Spline };

struct CloudShape {
  CloudShapeKind kind = CloudShapeKind::Points;
  std::vector<SkyPoint> points;
  double radiusDeg = 5.0;   // points: blob radius
  double strength = 1.0;
  bool closed = false;      // spline
  double widthDeg = 3.0;    // spline: stroke width
  bool fill = false;        // closed spline: fill the inside
  friend bool operator==(const CloudShape&, const CloudShape&) = default;
};

// How the clouds sit in the sky: painted on the direction sphere (the dome: no perspective,
// what every file without the key means) or on a spherical shell around the planet (the layer:
// perspective, thinning into the horizon, seen from above by a viewer over it).
enum class CloudProjection { Dome, Layer };
// The noise the layer's coverage cuts: fBm (every file without the key), cumulus billows
// (Perlin-Worley), cirrus streaks (stretched along the wind, domain-warped).
enum class CloudType { Fbm, Cumulus, Cirrus };
// Where the layer's body noise comes from: computed at every sample (a field that never repeats;
// every file without the key), or read from a volume baked once per seed and type (a field that
// repeats every 16 features: a different sky from the same seed, and about half the cost;
// docs/model.md, "Baked noise").
enum class CloudNoise { Procedural, Baked };

struct CloudLayerGeometry {
  double baseKm = 1.5;       // above the ground
  double thicknessKm = 1.5;
  friend bool operator==(const CloudLayerGeometry&, const CloudLayerGeometry&) = default;
};

struct Clouds {
  CloudProjection projection = CloudProjection::Dome;  // new styles: Layer (defaultStyle)
  CloudType type = CloudType::Fbm;
  CloudNoise noise = CloudNoise::Procedural;  // new styles: Baked (defaultStyle)
  CloudLayerGeometry layer;
  double windDeg = 0.0;     // the azimuth the cirrus streaks run along (and the layer drifts)
  double coverage = 0.0;
  double density = 1.0;
  int complexity = 4;       // fBm octaves
  double scaleDeg = 20.0;
  double softness = 0.3;
  std::uint32_t seed = 1;
  Rgb color{1.0, 1.0, 1.0};
  std::vector<CloudShape> shapes;
};

struct Ground {
  GroundMode mode = GroundMode::Lit;
  Rgb color{0.12, 0.11, 0.10};  // albedo (lit) or flat colour
  // The ground's reflectance: the lit ground and the multiple-scattering bounce. Absent (files
  // from before it): `color`, which is what the lit ground always reflected.
  std::optional<Rgb> albedo;
  Rgb reflectance() const { return albedo.value_or(color); }
};

struct RenderSettings {
  ModelTier model = ModelTier::ONeil;
  std::optional<int> viewSamples;   // absent: the tier's default
  std::optional<int> lightSamples;  // absent: the tier's default
  int transmittanceWidth = 256;     // the lut tier's table (sky_core/lut.h has the limits)
  int transmittanceHeight = 64;
  double maxErrorPercent = 1.0;     // the error budget "auto" chooses a tier for
  CloudTier cloudTier = CloudTier::Balanced;  // new styles: Auto (defaultStyle)
};

struct Tonemap {
  double exposure = 2.0;
  ToneOperator op = ToneOperator::Exposure;
};

struct Style {
  std::string name = "AOAS default";
  std::string description = "Earth-like atmosphere, sun 30 degrees high.";
  Atmosphere atmosphere;
  Scattering scattering;
  Sun sun;
  Viewer viewer;
  Ambiguity ambiguity;
  Clouds clouds;
  Ground ground;
  RenderSettings render;
  Tonemap tonemap;
  nlohmann::json extras = nlohmann::json::object();
  // Keys this build does not know, kept verbatim so that load -> save loses nothing.
  nlohmann::json unknown = nlohmann::json::object();
};

// Sample counts each tier uses when the style does not set them (docs/style-format.md); the
// three.js runtime's build reads them from these lines.
struct TierDefaults {
  int viewSamples;
  int lightSamples;
};
inline constexpr TierDefaults kOneilDefaults{5, 1};        // the light path is analytic in this tier
inline constexpr TierDefaults kIntegratedDefaults{32, 12};
inline constexpr TierDefaults kLutDefaults{30, 1};         // 20 + 10 (Richardson); the light path is a table read
inline constexpr TierDefaults kReferenceDefaults{64, 16};  // Gauss-Legendre segments of 8 nodes
TierDefaults tierDefaults(ModelTier tier);

// Limits that keep every tier finite and affordable; the model clamps to them.
inline constexpr int kMinSamples = 1;
inline constexpr int kMaxSamples = 1024;

const char* toString(ModelTier tier);
const char* toString(CloudTier tier);
std::optional<ModelTier> parseModelTier(const std::string& s);

}  // namespace sky
