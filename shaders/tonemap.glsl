// Tone mapping for previews and LDR files only: exposure, an operator, then the sRGB
// transfer function. HDR outputs stay linear. Same GLSL/C++ subset as sky_model.glsl;
// the operator ids (kTone*) are in sky_types.glsl.

#ifndef AOAS_TONEMAP_GLSL
#define AOAS_TONEMAP_GLSL

Real toneCurve(Real x, int op) {
#if defined(AOAS_TONE_OPERATOR) && AOAS_TONE_OPERATOR >= 0
  op = AOAS_TONE_OPERATOR;  // GPU previews compile the style's operator in (a software
                            // rasteriser would run all four)
#endif
  // Bounded so that x*x below stays finite in float; every curve is flat (1) there.
  x = clamp(x, Real(0), Real(1e15));
  if (op == kToneReinhard) return x / (Real(1) + x);
  if (op == kToneAces) {
    Real y = (x * (Real(2.51) * x + Real(0.03))) / (x * (Real(2.43) * x + Real(0.59)) + Real(0.14));
    return clamp(y, Real(0), Real(1));
  }
  if (op == kToneLinear) return min(x, Real(1));
  return Real(1) - exp(-x);
}

Real srgbEncode(Real c) {
  c = clamp(c, Real(0), Real(1));
#if defined(AOAS_FAST_SRGB) && AOAS_FAST_SRGB
  // GPU previews (8-bit canvases): Chilliant's fit from three square roots, within 0.25 of an
  // 8-bit step of the curve below (tested); a software rasteriser's pow costs 4 ms a 1280 x 720 frame.
  Real s1 = sqrt(c);
  Real s2 = sqrt(s1);
  Real s3 = sqrt(s2);
  Real fit = Real(0.662002687) * s1 + Real(0.684122060) * s2 - Real(0.323583601) * s3 - Real(0.0225411470) * c;
  return (c <= Real(0.0031308)) ? Real(12.92) * c : fit;
#else
  if (c <= Real(0.0031308)) return Real(12.92) * c;
  return Real(1.055) * pow(c, Real(1) / Real(2.4)) - Real(0.055);
#endif
}

// Linear radiance -> display sRGB in [0, 1]. NaN or negative input maps to 0 (the
// comparisons below are false for NaN), +Inf to 1.
Real3 tonemapToSrgb(IN(Real3) radiance, Real exposure, int op) {
  Real3 x = radiance * max(exposure, Real(0));
  Real r = (x.x > Real(0)) ? x.x : Real(0);
  Real g = (x.y > Real(0)) ? x.y : Real(0);
  Real b = (x.z > Real(0)) ? x.z : Real(0);
  return Real3(srgbEncode(toneCurve(r, op)), srgbEncode(toneCurve(g, op)), srgbEncode(toneCurve(b, op)));
}

#endif  // AOAS_TONEMAP_GLSL
