// The lut tier's transmittance bake (GPU only): one fragment per texel of the table, the
// texel sky_model.glsl's transmittanceTableTexel computes (the CPU bake calls the same
// function, sky_core/src/lut.cpp). Assembled after the prelude, the types and the model.
layout(location = 0) out vec4 fragColor;
uniform SkyParams uSky;
void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  fragColor = vec4(transmittanceTableTexel(uSky, texel.x, texel.y), 1.0);
}
