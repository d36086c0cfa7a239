// The multiple-scattering table's first pass (GPU only): one fragment per texel, from
// sky_model.glsl's multipleScatteringBakeSums (the CPU bake calls the same functions,
// sky_core/src/lut.cpp): the second order, and its moments over it, the table's planes 1-3.
// Assembled after the prelude, the types, the model and gpu_tables.glsl (the transmittance
// table it reads).
layout(location = 0) out vec4 secondColor;
layout(location = 1) out vec4 anisotropicColor;
layout(location = 2) out vec4 spreadColor;
layout(location = 3) out vec4 sunwardColor;
uniform SkyParams uSky;
void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  MsSums mean = multipleScatteringBakeSums(uSky, texel.x, texel.y);
  secondColor = vec4(mean.second, 1.0);
  anisotropicColor = vec4(multipleScatteringRatio(mean.anisotropic, mean.second), 1.0);
  spreadColor = vec4(multipleScatteringRatio(mean.spread, mean.second), 1.0);
  sunwardColor = vec4(multipleScatteringRatio(mean.sunward, mean.second), 1.0);
}
