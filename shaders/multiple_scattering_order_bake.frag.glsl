// The multiple-scattering table's second pass (GPU only): psi_ms, the table's plane 0, per
// texel from sky_model.glsl's multipleScatteringOrderBakeTexel, which reads the first pass's
// second order (uMultipleScatteringOrder) and the transmittance table. Assembled as
// multiple_scattering_bake.frag.glsl.
layout(location = 0) out vec4 psiColor;
uniform SkyParams uSky;
void main() {
  ivec2 texel = ivec2(gl_FragCoord.xy);
  psiColor = vec4(multipleScatteringOrderBakeTexel(uSky, texel.x, texel.y), 1.0);
}
