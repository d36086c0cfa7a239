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
// with AOAS_CLOUD_PANORAMA the sky reads the layer from it where it is filled.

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

// The cloud panorama (AOAS_CLOUD_PANORAMA reads it, AOAS_CLOUD_PANORAMA_BAKE fills it): the whole
// sphere, u the azimuth (0 at -Z, 0.25 at +X), v the elevation warped as t = 2v - 1,
// elevation = sign(t) t^2 90 degrees, so that rows crowd towards the horizon where the layer is
// foreshortened; uPanoramaSize its texels, uPanoramaRows the rows filled so far (from v = 0).
#if AOAS_CLOUD_PANORAMA || AOAS_CLOUD_PANORAMA_BAKE
uniform vec2 uPanoramaSize;
const float kPanoramaPi = 3.14159265358979;
vec3 cloudPanoramaDirection(vec2 uv) {
  float t = 2.0 * uv.y - 1.0;
  float el = sign(t) * t * t * 0.5 * kPanoramaPi;
  float az = 2.0 * kPanoramaPi * uv.x;
  return vec3(sin(az) * cos(el), sin(el), -cos(az) * cos(el));
}
#endif
#if AOAS_CLOUD_PANORAMA
uniform highp sampler2D uCloudPanorama;
uniform float uPanoramaRows;
Real4 cloudPanoramaLookup(IN(Real3) d) {
  float el = asin(clamp(d.y, -1.0, 1.0));
  float t = sign(el) * sqrt(abs(el) / (0.5 * kPanoramaPi));
  float az = atan(d.x, -d.z);
  vec2 texel = vec2(fract(az / (2.0 * kPanoramaPi) + 1.0), 0.5 * (t + 1.0)) * uPanoramaSize - 0.5;
  vec2 cell = floor(texel);
  vec2 f = texel - cell;
  int w = int(uPanoramaSize.x);
  int h = int(uPanoramaSize.y);
  int y0 = clamp(int(cell.y), 0, h - 1);
  int y1 = clamp(int(cell.y) + 1, 0, h - 1);
  // Both rows of the filter must be filled (the table fills from row 0 upwards).
  if (float(max(y0, y1)) >= uPanoramaRows) return vec4(-1.0);
  int x0 = (int(cell.x) % w + w) % w;
  int x1 = (x0 + 1) % w;
  vec4 a = mix(texelFetch(uCloudPanorama, ivec2(x0, y0), 0), texelFetch(uCloudPanorama, ivec2(x1, y0), 0), f.x);
  vec4 b = mix(texelFetch(uCloudPanorama, ivec2(x0, y1), 0), texelFetch(uCloudPanorama, ivec2(x1, y1), 0), f.x);
  return mix(a, b, f.y);
}
#endif

void main() {
#if AOAS_CLOUD_PANORAMA_BAKE
  // A texel of the cloud panorama: the layer along its direction over a black sky, and its opacity.
  vec3 dp = cloudPanoramaDirection(gl_FragCoord.xy / uPanoramaSize);
  CloudVolume v = cloudLayerVolume(uSky, uPattern, dp, uUp);
  vec3 over = v.alpha > 0.0 ? compositeCloudVolume(uSky, dp, uUp, vec3(0.0), v) : vec3(0.0);
  fragColor = vec4(over, v.alpha);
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
