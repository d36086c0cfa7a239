// The preview table (GPU previews only): one fragment per texel of the view table into its two
// planes, from sky_model.glsl's previewTableTexel, which reads the view table just baked and the
// transmittance table. Assembled after the prelude, the types, the model and gpu_tables.glsl.
layout(location = 0) out vec4 outLight;
layout(location = 1) out vec4 outMie;
uniform SkyParams uSky;
void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  LutView v = previewTableTexel(uSky, texel.x, texel.y);
  outLight = vec4(v.rayleigh, 1.0);
  outMie = vec4(v.mie, 1.0);
}
