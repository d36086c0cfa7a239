// The lut tier's view table (GPU only): one fragment per texel, its four planes at once
// (sky_model.glsl's viewTableBakeTexel). Assembled after the prelude, the types, the model and
// gpu_tables.glsl (the transmittance table it reads).
layout(location = 0) out vec4 outRayleigh;
layout(location = 1) out vec4 outMie;
layout(location = 2) out vec4 outTransmittance;
layout(location = 3) out vec4 outMultiple;
uniform SkyParams uSky;
void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  LutView v = viewTableBakeTexel(uSky, texel.x, texel.y);
  outRayleigh = vec4(v.rayleigh, 1.0);
  outMie = vec4(v.mie, 1.0);
  outTransmittance = vec4(v.transmittance, 1.0);
  outMultiple = vec4(v.multiple, 1.0);
}
