#!/usr/bin/env bash
# The pattern layer must be valid GLSL too: assemble it after the model the way the GPU
# renderer does (prelude + types + model + tone map + pattern types + pattern + an entry
# point reading PatternParams from a std140 uniform block) and compile it with
# glslangValidator: GLSL 4.50 and 3.30 (the renderer's fallback), each tier, and with each
# feature compiled out.
set -euo pipefail
shaders="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
assemble() {  # $1 = GLSL version, $2 = AOAS_TIER, $3 = extra defines
  echo "#version $1 core"
  echo "#define AOAS_TIER $2"
  printf '%b' "$3"
  cat "$shaders/glsl_prelude.glsl" "$shaders/sky_types.glsl" "$shaders/sky_model.glsl" "$shaders/gpu_tables.glsl" \
      "$shaders/tonemap.glsl" \
      "$shaders/pattern_types.glsl" "$shaders/pattern.glsl"
  cat <<'GLSL'
layout(location = 0) out vec4 fragColor;
uniform SkyParams uSky;
// The block's binding point is set with glUniformBlockBinding (GLSL 3.30 has no binding = N).
layout(std140) uniform PatternBlock { PatternParams uPattern; };
uniform vec3 uDirection;
uniform float uExposure;
uniform int uToneOperator;
void main() {
  vec3 L = patternedSkyRadiance(uSky, uPattern, normalize(uDirection + gl_FragCoord.xyz * 1e-3), vec3(0.0, 1.0, 0.0));
  fragColor = vec4(tonemapToSrgb(L, uExposure, uToneOperator), 1.0);
}
GLSL
}
count=0
for version in 450 330; do
  for tier in -1 0 1 2; do
    for defines in "" "#define AOAS_ENABLE_AMBIGUITY 0\n" "#define AOAS_ENABLE_CLOUDS 0\n" "#define AOAS_CLOUD_NOISE_VOLUME 0\n"; do
      file="$work/pattern_${count}.frag"
      assemble "$version" "$tier" "$defines" > "$file"
      glslangValidator "$file" > "$work/log" || { echo "GLSL $version, AOAS_TIER $tier, '$defines':"; cat "$work/log"; exit 1; }
      count=$((count + 1))
    done
  done
done
echo "pattern layer compiles as GLSL 4.50 and 3.30 ($count variants)"
