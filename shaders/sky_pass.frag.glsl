// The sky pass (GPU only): one full-screen triangle; each fragment looks along the
// direction its texel centre has in the image being rendered (projection.glsl) and
// writes the model's radiance. Assembled after the prelude, the model and projection.glsl
// by export/src/shader_assembly.cpp, which also sets the feature defines and the pass's
// variant: AOAS_PROJECTION (0: a square view by basis, a cube face or a camera; 1: equirect;
// 2: dome fisheye) and AOAS_OUTPUT_SRGB (0: linear radiance; 1: tone-mapped sRGB, previews).
// They are defines, not uniforms: a software rasteriser (llvmpipe) runs every branch of a
// shader, so three projections behind a uniform cost 7 ms more per 1280 x 720 frame. With
// AOAS_CLOUD_PANORAMA the layer is read from the cloud panorama where it is filled; with
// AOAS_CLOUD_PANORAMA_BAKE the pass fills the panorama instead, a texel per fragment
// (pattern.glsl, "The cloud panorama").

layout(location = 0) out vec4 fragColor;

uniform SkyParams uSky;
uniform vec3 uForward;        // basis of a square view (projection 0)
uniform vec3 uRight;
uniform vec3 uDown;
uniform float uYaw;           // equirect yaw, radians (projection 1)
uniform vec2 uImageSize;      // the whole image, pixels
uniform vec2 uTileOffset;     // this draw's tile: its lower-left corner in GL pixels
uniform int uRowsDown;        // 1: GL row 0 is the image's top row (offscreen renders read
                              // back in place); 0: the bottom row (drawing on screen)
uniform vec3 uUp;             // the viewer's apex (local up)
uniform float uExposure;
uniform int uToneOperator;
uniform vec3 uSunTransmittance;       // previews (AOAS_VIEW_TABLE 2): the sun disk's transmittance
uniform vec3 uSunTransmittanceSlope;  // and its rate along the zenith cosine (previewRadiance)
// The pattern layer's parameters (pattern_types.glsl), std140; inactive (and not bound)
// when both features are compiled out.
layout(std140) uniform PatternBlock { PatternParams uPattern; };

void main() {
#if AOAS_CLOUD_PANORAMA_BAKE
  fragColor = cloudPanoramaTexel(uSky, uPattern, cloudPanoramaDirection(gl_FragCoord.xy / uPanoramaSize), uUp);
#else
  vec2 pixel = gl_FragCoord.xy + uTileOffset;
  float s = pixel.x / uImageSize.x;
  // t = 0 is the image's top row; offscreen, t = (row + 0.5) / height exactly as on the CPU.
  float t = (uRowsDown == 1) ? pixel.y / uImageSize.y : Real(1) - pixel.y / uImageSize.y;
#if AOAS_PROJECTION == 1
  vec3 d = equirectDirection(s, t, uYaw);
#elif AOAS_PROJECTION == 2
  vec3 d = domeDirection(s, t);
#else
  vec3 d = faceDirection(uForward, uRight, uDown, s, t);
#endif
#if AOAS_CLOUD_PANORAMA == 2 && AOAS_VIEW_TABLE == 2 && !AOAS_ENABLE_AMBIGUITY
  // A preview with a complete cloud panorama: the clear sky's preview, the layer over it.
  vec3 L = previewRadiance(uSky, d, uUp, uSunTransmittance, uSunTransmittanceSlope);
  vec4 layer = cloudPanoramaLookup(d);
  L = max(L * (1.0 - layer.w) + layer.rgb, vec3(0.0));
#elif AOAS_ENABLE_AMBIGUITY || AOAS_ENABLE_CLOUDS
  vec3 L = patternedSkyRadiance(uSky, uPattern, d, uUp);
#elif AOAS_VIEW_TABLE == 2
  vec3 L = previewRadiance(uSky, d, uUp, uSunTransmittance, uSunTransmittanceSlope);
#else
  vec3 L = skyRadiance(uSky, d, uUp);
#endif
#if AOAS_OUTPUT_SRGB
  L = tonemapToSrgb(L, uExposure, uToneOperator);
#endif
  fragColor = vec4(L, 1.0);
#endif
}
