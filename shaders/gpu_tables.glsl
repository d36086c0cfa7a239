// The GPU side of the model's table hooks (sky_model.glsl declares transmittanceTexelMix and
// viewTableTexel; the CPU defines them in sky_core/src/lut.cpp): the lut tier's tables,
// baked on the GPU by transmittance_bake.frag.glsl and view_table_bake.frag.glsl from the
// same model code. Texels are fetched, not filtered: sky_model.glsl filters them,
// identically on both sides; only interactive previews (AOAS_VIEW_TABLE 2) let the texture
// unit filter the view table.
uniform sampler2D uTransmittance;
vec3 transmittanceTexelMix(int x0, int x1, int y, float a) {
  return mix(texelFetch(uTransmittance, ivec2(x0, y), 0).rgb, texelFetch(uTransmittance, ivec2(x1, y), 0).rgb, a);
}

uniform sampler2D uViewRayleigh;
uniform sampler2D uViewMie;
uniform sampler2D uViewTransmittance;
uniform sampler2D uViewMultiple;
vec3 viewTableTexel(int plane, int x, int y) {
  if (plane == 0) return texelFetch(uViewRayleigh, ivec2(x, y), 0).rgb;
  if (plane == 1) return texelFetch(uViewMie, ivec2(x, y), 0).rgb;
  if (plane == 3) return texelFetch(uViewMultiple, ivec2(x, y), 0).rgb;
  return texelFetch(uViewTransmittance, ivec2(x, y), 0).rgb;
}

// The multiple-scattering table's planes (sky_model.glsl, multipleScatteringSource): psi_ms,
// then the second order's moments over it; and, for the bake's second pass only, the first
// pass's second order (multipleScatteringOrderTexel).
uniform sampler2D uMultipleScattering;
uniform sampler2D uMultipleScatteringAnisotropic;
uniform sampler2D uMultipleScatteringSpread;
uniform sampler2D uMultipleScatteringSunward;
uniform sampler2D uMultipleScatteringOrder;
vec3 multipleScatteringTexel(int plane, int x, int y) {
  if (plane == 1) return texelFetch(uMultipleScatteringAnisotropic, ivec2(x, y), 0).rgb;
  if (plane == 2) return texelFetch(uMultipleScatteringSpread, ivec2(x, y), 0).rgb;
  if (plane == 3) return texelFetch(uMultipleScatteringSunward, ivec2(x, y), 0).rgb;
  return texelFetch(uMultipleScattering, ivec2(x, y), 0).rgb;
}
vec3 multipleScatteringTexelMix(int plane, int x0, int x1, int y, float a) {
  return mix(multipleScatteringTexel(plane, x0, y), multipleScatteringTexel(plane, x1, y), a);
}
vec3 multipleScatteringOrderTexel(int x, int y) { return texelFetch(uMultipleScatteringOrder, ivec2(x, y), 0).rgb; }
#if defined(AOAS_FILTER_MS_TABLE) && AOAS_FILTER_MS_TABLE
vec3 multipleScatteringFiltered(int plane, vec2 uv) {
  if (plane == 1) return texture(uMultipleScatteringAnisotropic, uv).rgb;
  if (plane == 2) return texture(uMultipleScatteringSpread, uv).rgb;
  if (plane == 3) return texture(uMultipleScatteringSunward, uv).rgb;
  return texture(uMultipleScattering, uv).rgb;
}
#endif
#if defined(AOAS_VIEW_TABLE) && AOAS_VIEW_TABLE >= 2
vec3 transmittanceTableFiltered(vec2 uv) { return texture(uTransmittance, uv).rgb; }
#endif
#if defined(AOAS_VIEW_TABLE) && AOAS_VIEW_TABLE == 2
uniform sampler2D uPreviewLight;
uniform sampler2D uPreviewMie;
vec3 previewTableFilteredTexel(int plane, vec2 uv) {
  if (plane == 1) return texture(uPreviewMie, uv).rgb;
  return texture(uPreviewLight, uv).rgb;
}
vec3 viewTableFilteredTexel(int plane, vec2 uv) {
  if (plane == 0) return texture(uViewRayleigh, uv).rgb;
  if (plane == 1) return texture(uViewMie, uv).rgb;
  if (plane == 3) return texture(uViewMultiple, uv).rgb;
  return texture(uViewTransmittance, uv).rgb;
}
#endif
