// The layer's shadow map's bake (the three.js runtime's; the aoas tool bakes the same texels on
// the CPU, sky_core/pattern.h): one fragment per texel, the transmittance pattern.glsl's
// cloudShadowMapBakeTexel computes, in .r. Assembled after the prelude, the model's types, the
// model, the pattern layer's types and the pattern layer.
layout(location = 0) out vec4 fragColor;
layout(std140) uniform PatternBlock { PatternParams uPattern; };
uniform SkyParams uSky;
void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  fragColor = vec4(cloudShadowMapBakeTexel(uSky, uPattern, texel.x, texel.y), 0.0, 0.0, 1.0);
}
