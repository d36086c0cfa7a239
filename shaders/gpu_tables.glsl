// The GPU side of the model's table hook (sky_model.glsl declares transmittanceTexel; the
// CPU defines it in sky_core/src/lut.cpp): the lut tier's transmittance table, baked on the
// GPU by transmittance_bake.frag.glsl from the same model code. Texels are fetched, not
// filtered: sky_model.glsl filters them, identically on both sides.
uniform sampler2D uTransmittance;
vec3 transmittanceTexel(int x, int y) { return texelFetch(uTransmittance, ivec2(x, y), 0).rgb; }
