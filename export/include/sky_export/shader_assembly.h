// Building the GPU sky shader from the embedded shared sources. Features a style does not
// use are compiled out with defines, so a scene pays only for what it needs.
#pragma once

#include <string>

#include "sky_core/style.h"

namespace sky {

struct ShaderFeatures {
  int tier = -1;  // -1: every tier (uniform switch); otherwise only gpu::kModelOneil, kModelIntegrated or kModelLut
  bool ambiguity = false;
  bool clouds = false;
  bool mie = true;    // false: the style has no Mie scattering or absorption (compiled out)
  bool ozone = true;  // false: no ozone layer (compiled out)
  bool viewTable = false;  // lut drawn from its view table (GpuSkyRenderer::setViewTableSize)
  bool viewTableOnly = false;  // ... filtered everywhere, never integrated (interactive previews)
  bool operator==(const ShaderFeatures&) const = default;
};

ShaderFeatures shaderFeaturesFor(const Style& style, ModelTier tier);

// The fragment shader of the sky pass for a GLSL version such as 450 or 330.
std::string assembleSkyFragmentShader(const ShaderFeatures& features, int glslVersion = 450);
// The lut tier's transmittance bake: one fragment per table texel (draw it over a W x H target).
std::string assembleTransmittanceBakeShader(int glslVersion = 450);
// The lut tier's view-table bake: three outputs, one per plane (draw it over the table's W x H).
std::string assembleViewTableBakeShader(const ShaderFeatures& features, int glslVersion = 450);
// The matching vertex shader (a full-screen triangle from gl_VertexID).
std::string skyVertexShader(int glslVersion = 450);

}  // namespace sky
