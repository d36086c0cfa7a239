// The multiple-scattering table (GPU only): one fragment per texel, sky_model.glsl's
// multipleScatteringBakeTexel (the CPU bake calls the same function, sky_core/src/lut.cpp).
// Assembled after the prelude, the types, the model and gpu_tables.glsl (the transmittance
// table it reads).
layout(location = 0) out vec4 fragColor;
uniform SkyParams uSky;
void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  fragColor = vec4(multipleScatteringBakeTexel(uSky, texel.x, texel.y), 1.0);
}
