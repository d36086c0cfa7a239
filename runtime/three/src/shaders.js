// The runtime's GLSL ES 3.00 programs, assembled from the aoas tool's shader files (generated
// into ../generated/aoas-generated.js at build time) in the order and with the feature
// defines of export/src/shader_assembly.cpp. three's RawShaderMaterial adds "#version 300 es".
import { shaderSources as S } from '../generated/aoas-generated.js';

const PRECISION = 'precision highp float;\nprecision highp int;\nprecision highp sampler2D;\n';
const flag = (name, on) => `#define ${name} ${on ? 1 : 0}\n`;

// features: params.js's shaderFeatures(); options: { srgb, toneOperator, directions, panorama,
// panoramaBake }.
export function skyFragmentShader(features, options = {}) {
  let src = PRECISION;
  src += `#define AOAS_TIER ${features.tier}\n`;
  src += flag('AOAS_ENABLE_AMBIGUITY', features.ambiguity);
  src += flag('AOAS_ENABLE_CLOUDS', features.clouds);
  src += flag('AOAS_CLOUD_LAYER', features.cloudLayer);
  src += flag('AOAS_CLOUD_NOISE_VOLUME', features.cloudNoise);
  src += flag('AOAS_CLOUD_AIR_SHADOW', features.cloudAirShadow);
  src += flag('AOAS_ENABLE_MIE', features.mie);
  src += flag('AOAS_ENABLE_OZONE', features.ozone);
  src += `#define AOAS_GROUND_MODE ${features.groundMode}\n`;
  src += flag('AOAS_MULTIPLE_SCATTERING', features.multipleScattering);
  // The tables are filtered in the shader, as the CPU does (no float-linear extension needed).
  src += '#define AOAS_FILTER_MS_TABLE 0\n';
  src += flag('AOAS_PLANET_SHADOW', features.planetShadow);
  src += '#define AOAS_GROUND_IN_VIEW 1\n';
  src += '#define AOAS_VIEW_TABLE 0\n';  // every direction integrated, as exports are
  src += '#define AOAS_PROJECTION 0\n';
  src += flag('AOAS_OUTPUT_SRGB', options.srgb);
  src += `#define AOAS_TONE_OPERATOR ${options.srgb ? options.toneOperator : -1}\n`;
  src += flag('AOAS_WEB_DIRECTIONS', options.directions);
  // The cloud panorama: read by the sky (options.panorama), filled by its bake (options.panoramaBake).
  // panorama: true (read where filled, marched elsewhere) or 'complete' (read everywhere, no march).
  src += `#define AOAS_CLOUD_PANORAMA ${features.cloudLayer && options.panorama ? (options.panorama === 'complete' ? 2 : 1) : 0}\n`;
  src += flag('AOAS_CLOUD_PANORAMA_BAKE', options.panoramaBake && features.cloudLayer);
  for (const part of ['prelude', 'skyTypes', 'skyModel', 'gpuTables', 'tonemap', 'projection', 'patternTypes', 'pattern', 'webSky'])
    src += S[part] + '\n';
  return src;
}

function bakeShader(defines, entry) {
  return PRECISION + '#define AOAS_TIER 2\n' + defines + ['prelude', 'skyTypes', 'skyModel', 'gpuTables', entry].map((p) => S[p]).join('\n');
}

export function transmittanceBakeShader() {
  return bakeShader('', 'transmittanceBake');
}

// The multiple-scattering table's two passes: the second order and its moments, then psi_ms.
export function multipleScatteringBakeShader(features) {
  return bakeShader(flag('AOAS_ENABLE_MIE', features.mie) + flag('AOAS_ENABLE_OZONE', features.ozone), 'multipleScatteringBake');
}

export function multipleScatteringOrderBakeShader(features) {
  return bakeShader(flag('AOAS_ENABLE_MIE', features.mie) + flag('AOAS_ENABLE_OZONE', features.ozone), 'multipleScatteringOrderBake');
}

// The baked cloud noise's atlas (pattern.glsl, cloudNoiseBakeTexel), one texel per fragment.
export function cloudNoiseBakeShader() {
  return (
    PRECISION +
    '#define AOAS_TIER 2\n#define AOAS_CLOUD_LAYER 1\n#define AOAS_CLOUD_NOISE_VOLUME 0\n#define AOAS_CLOUD_PANORAMA 0\n' +
    ['prelude', 'skyTypes', 'skyModel', 'gpuTables', 'patternTypes', 'pattern', 'cloudNoiseBake'].map((p) => S[p]).join('\n')
  );
}

// The layer's shadow map (pattern.glsl, cloudShadowMapBakeTexel), one texel per fragment; it reads
// the body from the baked noise where the style's is baked.
export function cloudShadowMapBakeShader(features) {
  return (
    PRECISION +
    '#define AOAS_TIER 2\n#define AOAS_CLOUD_LAYER 1\n#define AOAS_CLOUD_AIR_SHADOW 0\n#define AOAS_CLOUD_PANORAMA 0\n' +
    flag('AOAS_CLOUD_NOISE_VOLUME', features.cloudNoise) +
    ['prelude', 'skyTypes', 'skyModel', 'gpuTables', 'patternTypes', 'pattern', 'cloudShadowMapBake'].map((p) => S[p]).join('\n')
  );
}

// The sky box: a unit cube around the camera whatever its position (the view's rotation only),
// drawn on the far plane (z = w), as three's own Sky is.
export const skyVertexShader = `precision highp float;
uniform mat4 modelMatrix;
uniform mat4 viewMatrix;
uniform mat4 projectionMatrix;
in vec3 position;
out vec3 vDirection;
void main() {
  vDirection = mat3(modelMatrix) * position;
  vec4 clip = projectionMatrix * vec4(mat3(viewMatrix) * vDirection, 1.0);
  gl_Position = clip.xyww;
}
`;

// A triangle over the whole target (the bakes and the probes).
export const fullScreenVertexShader = `precision highp float;
in vec3 position;
void main() { gl_Position = vec4(position.xy, 0.0, 1.0); }
`;
