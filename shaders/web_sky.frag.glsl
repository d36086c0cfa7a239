// The three.js runtime's sky pass (runtime/three, GLSL ES 3.00 through three's
// RawShaderMaterial): each fragment looks along the world direction its vertex stage passed
// (three's world axes are the style frame: +Y up, -Z azimuth 0, +X azimuth 90) and writes the
// model's radiance: linear, for float targets and image-based lighting, or tone-mapped with the
// style's own operator (AOAS_OUTPUT_SRGB) when it draws straight to the screen. With
// AOAS_WEB_DIRECTIONS the direction is read from a texture, one per fragment instead (the
// runtime's probes: the ground's and the cloud layer's ambient light, and the tests).
// Assembled after the prelude, the model, gpu_tables.glsl, tonemap.glsl and the pattern layer
// by runtime/three/src/shaders.js, with the same feature defines as the aoas tool's GPU renderer.
// With AOAS_CLOUD_PANORAMA_BAKE it fills the cloud panorama instead (a texel per fragment), and
// with AOAS_CLOUD_PANORAMA the sky reads the layer from it where it is filled (pattern.glsl).

layout(location = 0) out vec4 fragColor;

uniform SkyParams uSky;
uniform vec3 uUp;
uniform float uExposure;
uniform int uToneOperator;
#if AOAS_ENABLE_AMBIGUITY || AOAS_ENABLE_CLOUDS
layout(std140) uniform PatternBlock { PatternParams uPattern; };
#endif

#if AOAS_WEB_DIRECTIONS
uniform highp sampler2D uDirections;
#elif !AOAS_CLOUD_PANORAMA_BAKE
in vec3 vDirection;
#endif

void main() {
#if AOAS_CLOUD_PANORAMA_BAKE
  // A texel of the cloud panorama: the layer along its direction over a black sky, and its opacity.
  fragColor = cloudPanoramaTexel(uSky, uPattern, cloudPanoramaDirection(gl_FragCoord.xy / uPanoramaSize), uUp);
#else
#if AOAS_WEB_DIRECTIONS
  vec3 d = normalize(texelFetch(uDirections, ivec2(gl_FragCoord.xy), 0).xyz);
#else
  vec3 d = normalize(vDirection);
#endif
#if AOAS_ENABLE_AMBIGUITY || AOAS_ENABLE_CLOUDS
  vec3 L = patternedSkyRadiance(uSky, uPattern, d, uUp);
#else
  vec3 L = skyRadiance(uSky, d, uUp);
#endif
#if AOAS_OUTPUT_SRGB
  L = tonemapToSrgb(L, uExposure, uToneOperator);
#endif
  fragColor = vec4(L, 1.0);
#endif
}
