// The lut tier's sky-view table for previews (GPU only): one fragment per texel, the texel
// sky_model.glsl's skyViewTexel computes. Assembled after the prelude, the types, the model and
// gpu_tables.glsl (which declares uSkyViewSize and the transmittance table it reads).
layout(location = 0) out vec4 fragColor;
uniform SkyParams uSky;
void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  fragColor = vec4(skyViewTexel(uSky, texel.x, texel.y, int(uSkyViewSize.x), int(uSkyViewSize.y)), 1.0);
}
