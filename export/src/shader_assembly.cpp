#include "sky_export/shader_assembly.h"

#include <algorithm>
#include <cmath>

#include "aoas_embedded_shaders.h"
#include "sky_core/model.h"
#include "sky_core/pattern.h"

namespace sky {
namespace {
// "#define NAME 1" or "... 0": a feature compiled in or out.
std::string define(const char* name, bool on) { return std::string("#define ") + name + (on ? " 1\n" : " 0\n"); }
}  // namespace

ShaderFeatures shaderFeaturesFor(const Style& style, ModelTier tier) {
  ShaderFeatures f;
  f.tier = tier == ModelTier::ONeil ? gpu::kModelOneil : tier == ModelTier::Lut ? gpu::kModelLut : gpu::kModelIntegrated;
  f.ambiguity = ambiguityEnabled(style);
  f.clouds = cloudsEnabled(style);
  f.cloudLayer = f.clouds && style.clouds.projection == CloudProjection::Layer;
  f.cloudNoise = f.cloudLayer && style.clouds.noise == CloudNoise::Baked;
  f.cloudAirShadow = f.cloudLayer && style.atmosphere.cloudShadows.enabled && style.atmosphere.cloudShadows.strength > 0.0;
  const Scattering& s = style.scattering;
  f.mie = false;
  for (int c = 0; c < 3; ++c) f.mie = f.mie || s.miePerKm[size_t(c)] != 0.0 || s.mieAbsorptionPerKm[size_t(c)] != 0.0;
  f.ozone = style.atmosphere.ozone.enabled && style.atmosphere.ozone.widthKm > 0.0;
  f.planetShadow = tier != ModelTier::ONeil && planetShadowPossible(style);
  f.multipleScattering = tier != ModelTier::Reference && style.atmosphere.multipleScattering > 0.0;
  f.groundMode = style.ground.mode == GroundMode::Lit       ? gpu::kGroundLit
                 : style.ground.mode == GroundMode::Horizon ? gpu::kGroundHorizon
                                                            : gpu::kGroundColor;
  return f;
}

bool previewTableCarriesMiePhase(double g, int width, int height) {
  g = std::min(std::abs(g), 0.999);
  if (g < 1e-6) return true;  // isotropic
  const double pi = 3.14159265358979323846;
  const int m = std::max(height / 2, 2);
  // The steps: azimuth pi / (w - 1); zenith angle at the zenith row, the warp's widest,
  // d theta / d c = 2 theta_h (1 - c) at c = 0 over m - 1 rows (theta_h <= pi: any viewer).
  const double step = std::max(pi / double(std::max(width - 1, 1)), 2.0 * (pi / 2.0) / double(m - 1));
  const double theta0 = (1.0 - g) / std::sqrt(g);
  return 3.0 * step * step / (8.0 * theta0 * theta0) <= 0.02;
}

bool planetShadowPossible(const Style& style) {
  const double R = style.atmosphere.planetRadiusKm, top = style.atmosphere.atmosphereHeightKm;
  const double h = std::max(style.viewer.altitudeKm, 0.0);
  const double longest = std::sqrt(h * (2.0 * R + h)) + std::sqrt(top * (2.0 * R + top));
  const double muS = std::sin(style.sun.elevationDeg * 3.14159265358979323846 / 180.0);
  return !((R + h) * muS >= 1.001 * longest + 1e-3);
}

bool groundPossibleInView(const glm::dvec3& forward, const glm::dvec3& right, const glm::dvec3& down) {
  for (double a : {-1.0, 1.0})
    for (double b : {-1.0, 1.0}) {
      const glm::dvec3 corner = glm::normalize(forward + a * right + b * down);
      if (!(corner.y >= 1e-4)) return true;  // the cone above the horizontal is convex
    }
  return false;
}

std::string assembleSkyFragmentShader(const ShaderFeatures& features, const SkyPassVariant& variant, int glslVersion) {
  std::string src = "#version " + std::to_string(glslVersion) + " core\n";
  src += "#define AOAS_TIER " + std::to_string(features.tier) + "\n";
  src += define("AOAS_ENABLE_AMBIGUITY", features.ambiguity);
  src += define("AOAS_ENABLE_CLOUDS", features.clouds);
  src += define("AOAS_CLOUD_LAYER", features.cloudLayer);
  src += define("AOAS_CLOUD_NOISE_VOLUME", features.cloudNoise);
  src += define("AOAS_CLOUD_AIR_SHADOW", features.cloudAirShadow);
  src += define("AOAS_ENABLE_MIE", features.mie);
  src += define("AOAS_ENABLE_OZONE", features.ozone);
  src += "#define AOAS_GROUND_MODE " + std::to_string(features.groundMode) + "\n";
  src += define("AOAS_MULTIPLE_SCATTERING", features.multipleScattering);
  src += "#define AOAS_FILTER_MS_TABLE 1\n";
  src += define("AOAS_PLANET_SHADOW", features.planetShadow);
  src += define("AOAS_GROUND_IN_VIEW", variant.groundInView);
  ViewTableRead read = variant.viewTable;
  if (read == ViewTableRead::FromFeatures)
    read = !features.viewTable      ? ViewTableRead::Integrate
           : features.viewTableOnly ? ViewTableRead::TableOnly
                                    : ViewTableRead::TableOrIntegrate;
  src += "#define AOAS_VIEW_TABLE " + std::to_string(int(read)) + "\n";
  src += "#define AOAS_PROJECTION " + std::to_string(variant.projection) + "\n";
  src += define("AOAS_OUTPUT_SRGB", variant.srgb);
  src += define("AOAS_FAST_SRGB", variant.srgb && features.preview);
  src += define("AOAS_PREVIEW_MIE_IN_TABLE", features.previewMieInTable);
  src += define("AOAS_SUN_DISK", variant.sunDisk);
  src += "#define AOAS_TONE_OPERATOR " + std::to_string(variant.srgb ? variant.toneOperator : -1) + "\n";
  const int panorama = features.cloudLayer ? variant.cloudPanorama : 0;
  src += "#define AOAS_CLOUD_PANORAMA " + std::to_string(panorama == 1 || panorama == 2 ? panorama : 0) + "\n";
  src += define("AOAS_CLOUD_PANORAMA_BAKE", panorama == 3);
  for (std::string_view part : {aoas::shaders::kGlslPrelude, aoas::shaders::kSkyTypes, aoas::shaders::kSkyModel,
                                aoas::shaders::kGpuTables, aoas::shaders::kTonemap, aoas::shaders::kProjection, aoas::shaders::kPatternTypes,
                                aoas::shaders::kPattern, aoas::shaders::kSkyPass}) {
    src += part;
    src += "\n";
  }
  return src;
}

namespace {
// A lut bake pass: the version, the tier, `defines`, then the model and the pass's entry point.
std::string assembleBakeShader(int glslVersion, const std::string& defines, std::string_view entryPoint) {
  std::string src = "#version " + std::to_string(glslVersion) + " core\n";
  src += "#define AOAS_TIER " + std::to_string(gpu::kModelLut) + "\n";
  src += defines;
  for (std::string_view part : {aoas::shaders::kGlslPrelude, aoas::shaders::kSkyTypes, aoas::shaders::kSkyModel,
                                aoas::shaders::kGpuTables, entryPoint}) {
    src += part;
    src += "\n";
  }
  return src;
}
}  // namespace

std::string assembleTransmittanceBakeShader(int glslVersion) {
  return assembleBakeShader(glslVersion, "", aoas::shaders::kTransmittanceBake);
}

std::string assembleViewTableBakeShader(const ShaderFeatures& features, int glslVersion) {
  return assembleBakeShader(glslVersion,
                            "#define AOAS_VIEW_TABLE 0\n" + define("AOAS_MULTIPLE_SCATTERING", features.multipleScattering) +
                                define("AOAS_PLANET_SHADOW", features.planetShadow) +
                                define("AOAS_ENABLE_MIE", features.mie) + define("AOAS_ENABLE_OZONE", features.ozone) +
                                define("AOAS_PREVIEW_BAKE", features.viewTableOnly),
                            aoas::shaders::kViewTableBake);
}

std::string assemblePreviewTableShader(const ShaderFeatures& features, int glslVersion) {
  return assembleBakeShader(glslVersion,
                            "#define AOAS_VIEW_TABLE 0\n" + define("AOAS_MULTIPLE_SCATTERING", features.multipleScattering) +
                                define("AOAS_PLANET_SHADOW", features.planetShadow) +
                                define("AOAS_ENABLE_MIE", features.mie) + define("AOAS_ENABLE_OZONE", features.ozone) +
                                "#define AOAS_GROUND_MODE " + std::to_string(features.groundMode) + "\n" +
                                define("AOAS_PREVIEW_MIE_IN_TABLE", features.previewMieInTable),
                            aoas::shaders::kPreviewTable);
}

std::string assembleMultipleScatteringBakeShader(const ShaderFeatures& features, int glslVersion) {
  return assembleBakeShader(glslVersion, define("AOAS_ENABLE_MIE", features.mie) + define("AOAS_ENABLE_OZONE", features.ozone),
                            aoas::shaders::kMultipleScatteringBake);
}

std::string assembleMultipleScatteringOrderBakeShader(const ShaderFeatures& features, int glslVersion) {
  return assembleBakeShader(glslVersion, define("AOAS_ENABLE_MIE", features.mie) + define("AOAS_ENABLE_OZONE", features.ozone),
                            aoas::shaders::kMultipleScatteringOrderBake);
}

std::string skyVertexShader(int glslVersion) {
  return "#version " + std::to_string(glslVersion) +
         " core\n"
         "// A triangle covering the viewport: (-1,-1), (3,-1), (-1,3).\n"
         "void main() {\n"
         "  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);\n"
         "  gl_Position = vec4(p, 0.0, 1.0);\n"
         "}\n";
}

}  // namespace sky
