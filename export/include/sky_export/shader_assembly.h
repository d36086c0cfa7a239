// Building the GPU sky shader from the embedded shared sources. Features a style does not
// use are compiled out with defines, so a scene pays only for what it needs.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "sky_core/style.h"

namespace sky {

struct ShaderFeatures {
  int tier = -1;  // -1: every tier (uniform switch); otherwise only gpu::kModelOneil, kModelIntegrated or kModelLut
  bool ambiguity = false;
  bool clouds = false;
  bool cloudLayer = false;  // the clouds lie on the layer with perspective (else the dome's code only)
  bool cloudNoise = false;  // ... and read their body from the baked noise volume (clouds.noise "baked")
  bool cloudAirShadow = false;  // ... and shadow the air (atmosphere.cloudShadows on, strength > 0): the shadow map
  bool mie = true;    // false: the style has no Mie scattering or absorption (compiled out)
  bool ozone = true;  // false: no ozone layer (compiled out)
  int groundMode = -1;  // the style's gpu::kGround* compiled in; -1: switched by SkyParams.groundMode
  bool multipleScattering = false;  // the style's atmosphere.multipleScattering > 0 (else compiled out)
  bool planetShadow = true;  // false: the sun is too high for the planet's shadow to reach any view
                             // ray (planetShadowPossible), its tests compiled out
  bool viewTable = false;  // lut drawn from its view table (GpuSkyRenderer::setViewTableSize)
  bool viewTableOnly = false;  // ... filtered everywhere, never integrated (interactive previews)
  bool preview = false;  // an interactive preview (8-bit canvas): sRGB by a fit (tonemap.glsl)
  bool previewMieInTable = false;  // with viewTableOnly: the preview table carries the Mie phase too
  bool operator==(const ShaderFeatures&) const = default;
};

ShaderFeatures shaderFeaturesFor(const Style& style, ModelTier tier);

// Whether a w x h preview table can carry the aerosols' phase (Cornette-Shanks, anisotropy g)
// baked in at its texels (sky_model.glsl, previewTableTexel): its peak's log, filtered
// linearly between texels, is off by at most 3 D^2 / (8 theta0^2), theta0 = (1 - |g|) / sqrt(|g|)
// its angular width and D the table's largest texel step near any sun (the zenith row's). True
// when that is <= 2 %: then a preview pixel skips a second read (g <= ~0.8 at 64 x 128).
bool previewTableCarriesMiePhase(double g, int width, int height);

// Whether any point of any view ray (or the ground under it) can be in the planet's shadow:
// false when r mu_s exceeds the longest ray through the atmosphere, sqrt(r^2 - R^2) +
// sqrt(top^2 - R^2) (the one grazing the ground), with a margin for float rounding.
bool planetShadowPossible(const Style& style);
// Whether a square view by basis (a cube face, a camera) can show the ground: false when every
// corner of its image looks above the horizontal (+Y), so every pixel does.
bool groundPossibleInView(const glm::dvec3& forward, const glm::dvec3& right, const glm::dvec3& down);

// How the lut tier's view table is read in one sky pass (AOAS_VIEW_TABLE, sky_model.glsl).
enum class ViewTableRead {
  FromFeatures = -1,   // Integrate without a view table, TableOrIntegrate with one, TableOnly for previews
  Integrate = 0,       // every pixel integrated
  TableOrIntegrate = 1,  // the table where it is exact, else integrated, in one shader
  TableOnly = 2,       // the table everywhere, filtered by the texture unit (interactive previews)
  TableWhereExact = 3,  // the table where it is exact, other pixels discarded (an export's first pass)
};

// One compiled variant of the sky pass: a software rasteriser runs every branch of a shader,
// so the projection and the output encoding are compiled in rather than switched by uniforms.
struct SkyPassVariant {
  int projection = 0;  // GpuProjection: 0 a square view by basis, 1 equirect, 2 dome
  bool srgb = false;   // tone-mapped sRGB (previews) instead of linear radiance
  int toneOperator = -1;  // with srgb: the operator compiled in (toneOperatorId); -1 switched by a uniform
  ViewTableRead viewTable = ViewTableRead::FromFeatures;
  bool groundInView = true;  // false: no pixel of the draw looks below the horizon (groundPossibleInView)
  bool sunDisk = true;  // false: a preview's pass without the sun disk (GpuSkyRenderer::draw adds it
                        // in a second pass over the disk's pixels only)
  // The cloud panorama (pattern.glsl; GpuSkyRenderer::setCloudPanoramaWidth), for a style with a
  // cloud layer: 0 the layer marched; 1 read where the panorama is filled, marched elsewhere; 2 read
  // everywhere (complete: no march compiled in); 3 the pass fills the panorama instead.
  int cloudPanorama = 0;
  bool operator==(const SkyPassVariant&) const = default;
};

// The fragment shader of the sky pass for a GLSL version such as 450 or 330.
std::string assembleSkyFragmentShader(const ShaderFeatures& features, const SkyPassVariant& variant = {},
                                      int glslVersion = 450);
// The lut tier's transmittance bake: one fragment per table texel (draw it over a W x H target).
std::string assembleTransmittanceBakeShader(int glslVersion = 450);
// The lut tier's view-table bake: three outputs, one per plane (draw it over the table's W x H).
std::string assembleViewTableBakeShader(const ShaderFeatures& features, int glslVersion = 450);
// The preview table (previews of the lut tier): two outputs, over the view table's W x H.
std::string assemblePreviewTableShader(const ShaderFeatures& features, int glslVersion = 450);
// The multiple-scattering bake's two passes: one fragment per texel of the second order and its
// moments (four outputs), then one per texel of psi_ms.
std::string assembleMultipleScatteringBakeShader(const ShaderFeatures& features, int glslVersion = 450);
std::string assembleMultipleScatteringOrderBakeShader(const ShaderFeatures& features, int glslVersion = 450);
// The matching vertex shader (a full-screen triangle from gl_VertexID).
std::string skyVertexShader(int glslVersion = 450);

}  // namespace sky
