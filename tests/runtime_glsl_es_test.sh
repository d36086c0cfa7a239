#!/usr/bin/env bash
# The three.js runtime's programs are GLSL ES 3.00: generate them the way the runtime does
# (runtime/three/scripts/build.mjs, then src/shaders.js's assembly for every tier and feature
# set a style can ask for) and compile each with glslangValidator as ES 3.00 — the version line
# three's RawShaderMaterial adds, then the source.
# Usage: runtime_glsl_es_test.sh <source dir>
set -euo pipefail
src="$1"
source "$src/tests/require_node.sh"
require_node runtime_glsl_es
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
runtime_copy "$src" "$work/runtime"
cat > "$work/runtime/emit.mjs" <<'JS'
import { writeFileSync } from 'node:fs';
import { skyFragmentShader, skyVertexShader, fullScreenVertexShader, transmittanceBakeShader, multipleScatteringBakeShader, multipleScatteringOrderBakeShader, cloudNoiseBakeShader, cloudShadowMapBakeShader } from './src/shaders.js';
const out = process.argv[2];
const write = (name, text) => writeFileSync(`${out}/${name}`, '#version 300 es\n' + text);
let n = 0;
for (const tier of [0, 1, 2, -1])  // -1: every tier, switched by uSky.model (auto's probes)
  for (const pattern of [false, true])
    for (const [layer, noise, shadow] of [[false, false, false], [true, false, false], [true, true, false], [true, true, true]]) {
      if (layer && !pattern) continue;
      const f = { tier, ambiguity: pattern, clouds: pattern, cloudLayer: layer, cloudNoise: noise, cloudAirShadow: shadow, mie: true, ozone: true,
                  planetShadow: tier !== 0, multipleScattering: true, groundMode: 0 };
      write(`sky_${n}.frag`, skyFragmentShader(f, { srgb: pattern, toneOperator: 2 }));
      write(`probe_${n}.frag`, skyFragmentShader({ ...f, ambiguity: false, clouds: false, cloudLayer: false }, { directions: true }));
      write(`sample_${n}.frag`, skyFragmentShader(f, { directions: true }));
      if (layer) {
        write(`panorama_${n}.frag`, skyFragmentShader(f, { srgb: true, toneOperator: 2, panorama: true }));
        write(`panorama_bake_${n}.frag`, skyFragmentShader(f, { panoramaBake: true }));
        write(`panorama_complete_${n}.frag`, skyFragmentShader(f, { srgb: true, toneOperator: 2, panorama: 'complete' }));
      }
      ++n;
    }
write('transmittance.frag', transmittanceBakeShader());
write('cloud_noise.frag', cloudNoiseBakeShader());
write('cloud_shadow_map.frag', cloudShadowMapBakeShader({ cloudNoise: false }));
write('cloud_shadow_map_baked_noise.frag', cloudShadowMapBakeShader({ cloudNoise: true }));
write('multiple.frag', multipleScatteringBakeShader({ mie: true, ozone: false }));
write('multiple_order.frag', multipleScatteringOrderBakeShader({ mie: true, ozone: false }));
write('box.vert', skyVertexShader);
write('triangle.vert', fullScreenVertexShader);
JS
mkdir -p "$work/out"
node "$work/runtime/emit.mjs" "$work/out"
count=0
for f in "$work"/out/*; do
  glslangValidator "$f" >"$work/log" 2>&1 || { echo "runtime_glsl_es: FAIL: $(basename "$f") is not GLSL ES 3.00:"; cat "$work/log"; exit 1; }
  head -1 "$f" | grep -qx '#version 300 es' || { echo "runtime_glsl_es: FAIL: $(basename "$f") lacks its version line"; exit 1; }
  count=$((count + 1))
done
echo "runtime_glsl_es: $count generated programs compile as GLSL ES 3.00"
