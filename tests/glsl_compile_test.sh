#!/usr/bin/env bash
# The shared model must also be valid GLSL 4.50: assemble it the way the GPU renderer does
# (prelude + types + model + tone map + an entry point) and compile it with glslangValidator.
set -euo pipefail
shaders="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
{
  echo "#version 450 core"
  echo "#define AOAS_TIER -1"
  cat "$shaders/glsl_prelude.glsl" "$shaders/sky_types.glsl" "$shaders/sky_model.glsl" "$shaders/gpu_tables.glsl" \
      "$shaders/tonemap.glsl"
  cat <<'GLSL'
layout(location = 0) in vec3 vDirection;
layout(location = 0) out vec4 fragColor;
uniform SkyParams uSky;
uniform float uExposure;
uniform int uToneOperator;
void main() {
  vec3 L = skyRadiance(uSky, normalize(vDirection), vec3(0.0, 1.0, 0.0));
  fragColor = vec4(tonemapToSrgb(L, uExposure, uToneOperator), 1.0);
}
GLSL
} > "$work/sky.frag"
glslangValidator "$work/sky.frag"
echo "shared model compiles as GLSL 4.50"
# The lut tier's transmittance bake pass.
{
  echo "#version 450 core"
  echo "#define AOAS_TIER 2"
  cat "$shaders/glsl_prelude.glsl" "$shaders/sky_types.glsl" "$shaders/sky_model.glsl" "$shaders/gpu_tables.glsl" \
      "$shaders/transmittance_bake.frag.glsl"
} > "$work/bake.frag"
glslangValidator "$work/bake.frag"
echo "the transmittance bake compiles as GLSL 4.50"
# The multiple-scattering bake's two passes.
for pass in multiple_scattering_bake multiple_scattering_order_bake; do
  {
    echo "#version 450 core"
    echo "#define AOAS_TIER 2"
    cat "$shaders/glsl_prelude.glsl" "$shaders/sky_types.glsl" "$shaders/sky_model.glsl" "$shaders/gpu_tables.glsl" \
        "$shaders/$pass.frag.glsl"
  } > "$work/$pass.frag"
  glslangValidator "$work/$pass.frag"
  echo "$pass compiles as GLSL 4.50"
done
