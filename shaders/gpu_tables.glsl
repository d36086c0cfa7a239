// The GPU side of the model's table hook (sky_model.glsl declares transmittanceTexel; the
// CPU defines it in sky_core/src/lut.cpp): the lut tier's transmittance table, baked on the
// GPU by transmittance_bake.frag.glsl from the same model code. Texels are fetched, not
// filtered: sky_model.glsl filters them, identically on both sides.
uniform sampler2D uTransmittance;
vec3 transmittanceTexel(int x, int y) { return texelFetch(uTransmittance, ivec2(x, y), 0).rgb; }

// The sky-view table of a lut preview (sky_model.glsl, skyViewTexel; baked by
// skyview_bake.frag.glsl): the sky at d from one filtered read, the sun disk composited after
// it through the view ray's transmittance from the transmittance table.
uniform sampler2D uSkyView;
uniform vec2 uSkyViewSize;
vec3 skyViewRadiance(SkyParams p, vec3 d, vec3 up) {
  float h = max(p.viewerAltitude, 0.0);
  float R = tierPlanetRadius(p);
  float mu = clampCosine(dot(d, up));
  vec3 sunFlat = p.sunDirection - up * dot(p.sunDirection, up);
  vec3 dFlat = d - up * dot(d, up);
  float cosAz = (length(sunFlat) > 1e-6 && length(dFlat) > 1e-6) ? dot(normalize(dFlat), normalize(sunFlat)) : 1.0;
  vec2 uv = skyViewUv(R, h, mu, cosAz);
  // Filter only within the half (sky or ground) the direction is in.
  float halfTexel = 0.5 / uSkyViewSize.y;
  uv.y = (uv.y < 0.5) ? clamp(uv.y, halfTexel, 0.5 - halfTexel) : clamp(uv.y, 0.5 + halfTexel, 1.0 - halfTexel);
  uv.x = clamp(uv.x, 0.5 / uSkyViewSize.x, 1.0 - 0.5 / uSkyViewSize.x);
  vec3 L = texture(uSkyView, uv).rgb;
  if (!rayHitsGround(R, h, mu) && sunDiskReaches(p, dot(d, p.sunDirection)))
    L += sunDisk(p, d, transmittanceTableLookup(p, transmittanceTableUv(p, h, mu)));
  return L;
}
