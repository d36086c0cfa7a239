// The AOAS sky model, written once.
//
// This file is GLSL (4.50 core) in a subset that also compiles as C++ with GLM: the host
// defines Real / Real2 / Real3, IN(T) / OUT(T) and (in C++) pulls GLM's functions into
// scope, then includes this file (see sky_core/src/model_float.cpp and model_double.cpp,
// and export/'s shader assembly). The same code therefore runs in the GPU renderer, the
// CPU evaluator (float, like the GPU) and the reference (double precision). It needs
// sky_types.glsl before it.
//
// Rules of the subset: literals that meet a vector or a GLM function are written Real(x);
// no recursion, no pointers, no arrays, structs returned by value; `bool` is fine.
//
// Notation follows Bruneton 2017: a ray starts at altitude h above a planet of radius R,
// with mu = cos(view zenith angle), mu_s = cos(sun zenith angle), nu = cos(view-sun angle).
// Every length is in km. Radiance is linear, in the units of the sun illuminance E.

#ifndef AOAS_SKY_MODEL_GLSL
#define AOAS_SKY_MODEL_GLSL

// ---------------------------------------------------------------------------------------
// Small numerics

Real safeSqrt(Real a) { return sqrt(max(a, Real(0))); }
Real clampCosine(Real mu) { return clamp(mu, Real(-1), Real(1)); }

// r^2 - R^2 for a point at altitude h, without forming r^2.
Real radiusSquaredExcess(Real R, Real h) { return h * (Real(2) * R + h); }

// Altitude at distance t along a ray from altitude h with zenith cosine mu. Written as
// (t^2 + 2 r mu t + h(2R+h)) / (r(t) + R) so it never subtracts two planet-sized numbers.
Real altitudeAlongRay(Real R, Real h, Real mu, Real t) {
  Real r = R + h;
  Real excess = t * t + Real(2) * r * mu * t + radiusSquaredExcess(R, h);
  Real rt = sqrt(max(r * r + Real(2) * r * mu * t + t * t, R * R));
  return max(excess / (rt + R), Real(0));
}

// Zenith cosine of the same ray (or of any fixed direction whose cosine at the start is
// mu0 and whose dot with the ray is nu0) at distance t: (r mu0 + t nu0) / r(t).
Real cosineAlongRay(Real R, Real h, Real mu, Real mu0, Real nu0, Real t) {
  Real r = R + h;
  Real rt = sqrt(max(r * r + Real(2) * r * mu * t + t * t, R * R));
  return clampCosine((r * mu0 + t * nu0) / rt);
}

// Where a ray (from altitude h with zenith cosine mu; the sun at mu_s, nu) is at distance
// t: its altitude and the view and sun zenith cosines there (RayPoint), sharing one r(t).
RayPoint rayPointAt(Real R, Real h, Real mu, Real mu_s, Real nu, Real t) {
  Real r = R + h;
  Real rt = sqrt(max(r * r + Real(2) * r * mu * t + t * t, R * R));
  Real invRt = Real(1) / rt;
  RayPoint q;
  q.h = max((t * t + Real(2) * r * mu * t + radiusSquaredExcess(R, h)) / (rt + R), Real(0));
  q.mu = clampCosine((r * mu + t) * invRt);
  q.mu_s = clampCosine((r * mu_s + t * nu) * invRt);
  return q;
}

// Nearest positive root of t^2 + 2 b t + c = 0 (b = r mu, c = r^2 - S^2), or -1 if the
// ray misses. Stable form q = -(b + sign(b) sqrt(D)) of Ray Tracing Gems ch. 7; the far
// root is returned when the start is inside the sphere (c < 0).
Real sphereExitDistance(Real b, Real c) {
  Real disc = b * b - c;
  if (disc < Real(0)) return Real(-1);
  Real s = sqrt(disc);
  Real q = (b >= Real(0)) ? -(b + s) : (s - b);
  if (c <= Real(0)) {
    // Inside (or on) the sphere: one root >= 0.
    if (b >= Real(0)) return (q != Real(0)) ? c / q : Real(0);
    return q;
  }
  return Real(-1);
}

// Nearest intersection with a sphere we are outside of (c > 0), or -1.
Real sphereEntryDistance(Real b, Real c) {
  if (c <= Real(0) || b >= Real(0)) return Real(-1);
  Real disc = b * b - c;
  if (disc < Real(0)) return Real(-1);
  Real q = sqrt(disc) - b;  // > 0
  return c / q;
}

// Does a ray from altitude h with zenith cosine mu hit the planet?
bool rayHitsGround(Real R, Real h, Real mu) {
  if (mu >= Real(0)) return false;
  Real b = (R + h) * mu;
  return b * b - radiusSquaredExcess(R, h) >= Real(0);
}

// Cosine of the horizon (dip) direction from altitude h: -sqrt(1 - (R/r)^2).
Real horizonCosine(Real R, Real h) {
  Real r = R + h;
  return -sqrt(max(radiusSquaredExcess(R, h), Real(0))) / r;
}

// Altitude of the lowest point (perigee) of the line through altitude h with zenith
// cosine c: r^2 (1 - c^2) - R^2 over (r_p + R), negative when the line meets the planet.
Real perigeeAltitude(Real R, Real h, Real c) {
  Real r = R + h;
  Real rp = r * safeSqrt(Real(1) - c * c);
  return (radiusSquaredExcess(R, h) - r * r * c * c) / (rp + R);
}

// What a GPU draw may leave out (the host proves each from the style and the view; without
// the defines, the CPU, both are tested per ray):
//  * AOAS_GROUND_IN_VIEW 0: every direction of the draw looks above the horizon, so no view
//    ray meets the ground (atmosphereSegment, the view table's half);
//  * AOAS_PLANET_SHADOW 0: the sun is so high that no point of any view ray, nor the ground
//    under it, is in the planet's shadow (r mu_s >= the longest ray in the atmosphere).
bool groundInView() {
#if defined(AOAS_GROUND_IN_VIEW) && AOAS_GROUND_IN_VIEW == 0
  return false;
#else
  return true;
#endif
}
bool planetShadowInView() {
#if defined(AOAS_PLANET_SHADOW) && AOAS_PLANET_SHADOW == 0
  return false;
#else
  return true;
#endif
}

RaySegment atmosphereSegment(Real R, Real Htop, Real h, Real mu) {
  RaySegment seg;
  seg.tStart = Real(0);
  seg.tEnd = Real(0);
  seg.hitsGround = false;
  seg.valid = true;
  Real r = R + h;
  Real b = r * mu;
  // c = r^2 - (R + Htop)^2 = (h - Htop)(2R + h + Htop)
  Real cTop = (h - Htop) * (Real(2) * R + h + Htop);
  if (cTop > Real(0)) {
    Real entry = sphereEntryDistance(b, cTop);
    if (entry < Real(0)) {
      seg.valid = false;
      return seg;
    }
    seg.tStart = entry;
    Real disc = max(b * b - cTop, Real(0));
    seg.tEnd = sqrt(disc) - b;  // far root of the top sphere
  } else {
    seg.tEnd = max(sphereExitDistance(b, cTop), Real(0));
  }
  if (groundInView() && mu < Real(0)) {
    Real cGround = radiusSquaredExcess(R, h);
    Real disc = b * b - cGround;
    if (disc >= Real(0)) {
      Real q = sqrt(disc) - b;
      Real tGround = (q > Real(0)) ? cGround / q : Real(0);
      if (tGround <= seg.tEnd) {
        seg.tEnd = max(tGround, seg.tStart);
        seg.hitsGround = true;
      }
    }
  }
  return seg;
}

// Distance from altitude h along zenith cosine mu to the top of the atmosphere (inside).
Real distanceToTop(Real R, Real Htop, Real h, Real mu) {
  Real cTop = (min(h, Htop) - Htop) * (Real(2) * R + min(h, Htop) + Htop);
  return max(sphereExitDistance((R + min(h, Htop)) * mu, cTop), Real(0));
}

// ---------------------------------------------------------------------------------------
// Phase functions

Real rayleighPhase(Real nu) {
  return Real(3) * (Real(1) + nu * nu) / (Real(16) * kPi);
}

Real clampAnisotropy(Real g) { return clamp(g, Real(-0.999), Real(0.999)); }

// Cornette-Shanks. 1 + g^2 - 2 g nu is formed as (1-g)^2 + 2g(1-nu), which keeps its
// relative precision near the forward peak when |g| -> 1.
Real cornetteShanksPhase(Real g, Real nu) {
  g = clampAnisotropy(g);
  Real g2 = g * g;
  Real denom = (Real(1) - g) * (Real(1) - g) + Real(2) * g * (Real(1) - nu);
  denom = max(denom, Real(1e-12));
  return Real(3) * (Real(1) - g2) * (Real(1) + nu * nu) /
         (Real(8) * kPi * (Real(2) + g2) * denom * sqrt(denom));
}

// Henyey-Greenstein, with the same stable denominator (used by the cloud layer).
Real henyeyGreensteinPhase(Real g, Real nu) {
  g = clampAnisotropy(g);
  Real denom = (Real(1) - g) * (Real(1) - g) + Real(2) * g * (Real(1) - nu);
  denom = max(denom, Real(1e-12));
  return (Real(1) - g * g) / (Real(4) * kPi * denom * sqrt(denom));
}

// ---------------------------------------------------------------------------------------
// Densities (integrated tier, reference)

Real rayleighDensity(IN(SkyParams) p, Real h) { return exp(-h / p.rayleighScaleHeight); }
// A scene pays only for what it uses: a style without Mie or without ozone has them compiled
// out of its GPU shader (AOAS_ENABLE_MIE / AOAS_ENABLE_OZONE = 0, export/'s shader assembly),
// and skipped at run time on the CPU on the same condition. Every term the feature adds is
// multiplied by a zero coefficient, so the CPU's skip is exact; the GPU's two programs agree
// to float rounding (<= 4e-7 relative measured; the shader compiler schedules them apart).
#ifndef AOAS_ENABLE_MIE
#define AOAS_ENABLE_MIE 1
#endif
#ifndef AOAS_ENABLE_OZONE
#define AOAS_ENABLE_OZONE 1
#endif
Real mieDensity(IN(SkyParams) p, Real h) {
#if AOAS_ENABLE_MIE
  if (p.mieExtinction == Real3(0) && p.mieScattering == Real3(0)) return Real(0);
  return exp(-h / p.mieScaleHeight);
#else
  return Real(0);
#endif
}
Real ozoneDensity(IN(SkyParams) p, Real h) {
#if !AOAS_ENABLE_OZONE
  return Real(0);
#endif
  if (p.ozoneHalfWidth <= Real(0)) return Real(0);
  return max(Real(0), Real(1) - abs(h - p.ozoneCenter) / p.ozoneHalfWidth);
}

// Extinction coefficient (1/km) at altitude h.
Real3 extinctionAt(IN(SkyParams) p, Real h) {
  return p.rayleighScattering * rayleighDensity(p, h) + p.mieExtinction * mieDensity(p, h) +
         p.ozoneAbsorption * ozoneDensity(p, h);
}

// The ground mode (kGround*). GPU builds compile the style's in (AOAS_GROUND_MODE >= 0): a
// software rasteriser runs every branch of a shader, and ground mode "horizon" alone costs a
// second sky sample per pixel.
int groundModeOf(IN(SkyParams) p) {
#if defined(AOAS_GROUND_MODE) && AOAS_GROUND_MODE >= 0
  return AOAS_GROUND_MODE;
#else
  return p.groundMode;
#endif
}

// ---------------------------------------------------------------------------------------
// Sun disk (seen through the atmosphere's transmittance along the view ray)

// Could the sun disk (with its soft edge, 1.05 of the radius) be seen along a direction
// at cosine nu from the sun? A cheap test that keeps the disk's asin and the tiers'
// view transmittance off every other pixel.
bool sunDiskReaches(IN(SkyParams) p, Real nu) {
  return p.sunDiskRadiance != Real3(0) && p.sunAngularRadius > Real(0) &&
         nu >= cos(min(Real(1.05) * p.sunAngularRadius, kPi));
}

Real3 sunDisk(IN(SkyParams) p, IN(Real3) viewDir, IN(Real3) transmittance) {
  Real alpha = p.sunAngularRadius;
  if (alpha <= Real(0)) return Real3(0);
  if (!sunDiskReaches(p, dot(viewDir, p.sunDirection))) return Real3(0);  // the usual case: cheap
  // The angle from the chord |d - s| = 2 sin(theta/2): acos(nu) is too coarse in float
  // for a half-degree disk.
  Real chord = length(viewDir - p.sunDirection);
  Real theta = Real(2) * asin(min(chord * Real(0.5), Real(1)));
  Real edge = Real(0.05) * alpha;  // soft edge, 5% of the radius, against aliasing
  Real coverage = Real(1) - smoothstep(alpha - edge, alpha + edge, theta);
  if (coverage <= Real(0)) return Real3(0);
  Real x = min(theta / alpha, Real(1));
  Real limb = Real(1) - p.sunLimbDarkening * (Real(1) - safeSqrt(Real(1) - x * x));
  return p.sunDiskRadiance * transmittance * (coverage * limb);
}

// ---------------------------------------------------------------------------------------
// Tier "integrated": Nishita 1993 single scattering by numerical quadrature.
// Primary samples are midpoints in u with t = tStart + u^2 (tEnd - tStart), which puts
// them where the density changes fastest; each sample's sun transmittance is integrated
// with lightSamples warped midpoints. Positions are never accumulated: every altitude is
// computed from the viewer's (h, mu) and the sample's t.

// Optical depth is accumulated as three scalar columns (Rayleigh, Mie, ozone density x
// length) and weighted by the coefficients once: the same sum, a third of the work.
Real3 columnsToDepth(IN(SkyParams) p, Real columnR, Real columnM, Real columnO) {
  return p.rayleighScattering * columnR + p.mieExtinction * columnM + p.ozoneAbsorption * columnO;
}

// Optical depth from altitude h along zenith cosine mu to the top, with n warped midpoints
// (the ray is not tested against the ground).
Real3 opticalDepthToTop(IN(SkyParams) p, Real h, Real mu, int n) {
  Real R = p.planetRadius;
  Real tTop = distanceToTop(R, p.atmosphereHeight, h, mu);
  n = clamp(n, 1, 1024);
  Real invN = Real(1) / Real(n);
  Real columnR = Real(0);
  Real columnM = Real(0);
  Real columnO = Real(0);
  for (int j = 0; j < n; ++j) {
    Real u0 = Real(j) * invN;
    Real u1 = Real(j + 1) * invN;
    Real um = (Real(j) + Real(0.5)) * invN;
    Real dt = (u1 * u1 - u0 * u0) * tTop;
    Real hj = altitudeAlongRay(R, h, mu, um * um * tTop);
    columnR += rayleighDensity(p, hj) * dt;
    columnM += mieDensity(p, hj) * dt;
    columnO += ozoneDensity(p, hj) * dt;
  }
  return columnsToDepth(p, columnR, columnM, columnO);
}

Real3 integratedSunTransmittance(IN(SkyParams) p, Real h, Real mu_s) {
  if (planetShadowInView() && rayHitsGround(p.planetRadius, h, mu_s)) return Real3(0);
  return exp(-opticalDepthToTop(p, h, mu_s, p.lightSamples));
}

// ---------------------------------------------------------------------------------------
// The transmittance table of tier "lut": T(r, mu) to the top of the atmosphere, for rays
// that do not meet the ground, in Bruneton 2017's parameterisation (his
// GetTransmittanceTextureUvFromRMu): x_r = rho / H with rho = sqrt(r^2 - R^2) and
// H = sqrt(top^2 - R^2); x_mu = (d - d_min) / (d_max - d_min) with d the distance to the top,
// d_min = top - r, d_max = rho + H (the horizon ray). Both are remapped so that 0 and 1 fall
// on the first and last texel centres (no extrapolation at the ends). Every r^2 - R^2 is
// formed as h (2R + h).
//
// The host provides the texels, a row's pair at a time: transmittanceTexelMix(x0, x1, y, a) =
// mix(texel (x0, y), texel (x1, y), a), row y along r (the filter's step along a row: on the CPU
// one bounds check and one load for the pair). The GPU reads its bake with texelFetch, the CPU
// its own array; the bilinear filter is written here once so both filter identically (hardware
// filtering weights are 8-bit on some GPUs).
Real3 transmittanceTexelMix(int x0, int x1, int y, Real a);

Real tableCoordFromUnit(Real x, int n) { return Real(0.5) / Real(n) + x * (Real(1) - Real(1) / Real(n)); }
Real tableUnitFromCoord(Real u, int n) { return (u - Real(0.5) / Real(n)) / (Real(1) - Real(1) / Real(n)); }

Real2 transmittanceTableUv(IN(SkyParams) p, Real h, Real mu) {
  Real R = p.planetRadius;
  Real top = p.atmosphereHeight;
  h = clamp(h, Real(0), top);
  Real H = sqrt(radiusSquaredExcess(R, top));
  Real rho = sqrt(radiusSquaredExcess(R, h));
  Real d = distanceToTop(R, top, h, mu);
  Real dMin = top - h;
  Real dMax = rho + H;
  Real xMu = (dMax > dMin) ? clamp((d - dMin) / (dMax - dMin), Real(0), Real(1)) : Real(0);
  Real xR = (H > Real(0)) ? clamp(rho / H, Real(0), Real(1)) : Real(0);
  return Real2(tableCoordFromUnit(xMu, p.transmittanceWidth), tableCoordFromUnit(xR, p.transmittanceHeight));
}

// The ray (h, mu) a table coordinate stands for: the inverse of transmittanceTableUv.
Real2 transmittanceTableRay(IN(SkyParams) p, Real2 uv) {
  Real R = p.planetRadius;
  Real top = p.atmosphereHeight;
  Real xMu = clamp(tableUnitFromCoord(uv.x, p.transmittanceWidth), Real(0), Real(1));
  Real xR = clamp(tableUnitFromCoord(uv.y, p.transmittanceHeight), Real(0), Real(1));
  Real H = sqrt(radiusSquaredExcess(R, top));
  Real rho = H * xR;
  Real h = min(rho * rho / (sqrt(rho * rho + R * R) + R), top);  // r - R without cancelling
  Real r = R + h;
  Real dMin = top - h;
  Real dMax = rho + H;
  Real d = dMin + xMu * (dMax - dMin);
  // top^2 = r^2 + 2 r mu d + d^2, with top^2 - r^2 = (top - h)(2R + top + h).
  Real mu = (d > Real(0)) ? ((top - h) * (Real(2) * R + top + h) - d * d) / (Real(2) * r * d) : Real(1);
  return Real2(h, clampCosine(mu));
}

// The table's bake integrates the optical depth to the top by Gauss-Legendre quadrature, which
// converges fast on smooth integrands: Rayleigh's and Mie's exponentials with
// the 8 nodes of gaussLegendre8Node in u, t = u^2 tTop (the same warp as opticalDepthToTop), or,
// for a ray that dips, that many on each side of its closest approach; the
// ozone tent, whose kinks would cost any fixed rule its order, piece by piece between the
// distances where the ray crosses its three levels, 2 nodes a piece (the tent is linear in the
// altitude there). Measured (double, 256 x 64 table, against the reference): at the table's own
// interpolation floor for every sun elevation and for dipping rays from 20-60 km, where 32 warped
// midpoints, at about twice the cost, were 0.16 % off at 5 degrees (floor 0.10 %).

// Node j in [0, 1] of the 8-point rule on [-1, 1], and its weight over [0, 1].
Real gaussLegendre8Node(int j) {
  Real x = (j % 4 == 0) ? Real(0.18343464249564980) : (j % 4 == 1) ? Real(0.52553240991632899)
         : (j % 4 == 2) ? Real(0.79666647741362674) : Real(0.96028985649753623);
  return Real(0.5) + Real(0.5) * ((j < 4) ? -x : x);
}
Real gaussLegendre8Weight(int j) {
  return (j % 4 == 0) ? Real(0.18134189168918099) : (j % 4 == 1) ? Real(0.15685332293894364)
       : (j % 4 == 2) ? Real(0.11119051722668724) : Real(0.05061426814518813);
}

// The distances along a ray from altitude h (b = r mu) where it is at altitude level, the two
// roots of t^2 + 2 b t = X with X = (R + level)^2 - r^2, in the stable form; both -b (the
// closest approach) where it never reaches that level.
Real2 levelCrossings(Real R, Real h, Real b, Real level) {
  Real X = (level - h) * (Real(2) * R + level + h);
  Real disc = b * b + X;
  if (disc <= Real(0)) return Real2(-b, -b);
  Real s = sqrt(disc);
  if (b >= Real(0)) return Real2(-(b + s), X / (b + s));
  return Real2(-X / (s - b), s - b);
}

// The ozone density integrated over [a, c] along the ray, 2 Gauss-Legendre nodes (0 if empty).
Real ozoneColumnPiece(IN(SkyParams) p, Real h, Real mu, Real a, Real c) {
  if (c <= a) return Real(0);
  Real halfLength = Real(0.5) * (c - a);
  Real middle = a + halfLength;
  Real off = halfLength * Real(0.57735026918962576);
  Real R = p.planetRadius;
  return halfLength * (ozoneDensity(p, altitudeAlongRay(R, h, mu, middle - off)) + ozoneDensity(p, altitudeAlongRay(R, h, mu, middle + off)));
}

// Rayleigh's and Mie's density integrated over the piece of the ray from distance t0 to
// t0 + length (length < 0: backwards), the nodes at t0 + length u^2: crowded at t0, where the
// densities peak (the ray's start, or its closest approach to the ground).
Real2 exponentialColumns(IN(SkyParams) p, Real h, Real mu, Real t0, Real length) {
  Real2 column = Real2(0);
  if (length == Real(0)) return column;
  for (int j = 0; j < 8; ++j) {  // gaussLegendre8Node's nodes
    Real u = gaussLegendre8Node(j);
    Real w = Real(2) * u * gaussLegendre8Weight(j) * abs(length);
    Real hj = altitudeAlongRay(p.planetRadius, h, mu, t0 + u * u * length);
    column += Real2(rayleighDensity(p, hj), mieDensity(p, hj)) * w;
  }
  return column;
}

Real3 transmittanceBakeDepth(IN(SkyParams) p, Real h, Real mu) {
  Real R = p.planetRadius;
  Real tTop = distanceToTop(R, p.atmosphereHeight, h, mu);
  // A ray that dips (mu < 0) is densest at its closest approach: integrated out from there.
  Real tClosest = clamp(-(R + h) * mu, Real(0), tTop);
  Real2 exponential = exponentialColumns(p, h, mu, tClosest, -tClosest) + exponentialColumns(p, h, mu, tClosest, tTop - tClosest);
  Real columnR = exponential.x;
  Real columnM = exponential.y;
  Real columnO = Real(0);
#if AOAS_ENABLE_OZONE
  if (p.ozoneHalfWidth > Real(0) && p.ozoneAbsorption != Real3(0)) {
    // The crossings of the tent's three levels come in the order -s3 < -s2 < -s1 < s1 < s2 < s3
    // about the closest approach; clamped to the ray, they cut it into 7 pieces.
    Real b = (R + h) * mu;
    Real2 low = levelCrossings(R, h, b, p.ozoneCenter - p.ozoneHalfWidth);
    Real2 mid = levelCrossings(R, h, b, p.ozoneCenter);
    Real2 high = levelCrossings(R, h, b, p.ozoneCenter + p.ozoneHalfWidth);
    Real c1 = clamp(high.x, Real(0), tTop);
    Real c2 = clamp(mid.x, c1, tTop);
    Real c3 = clamp(low.x, c2, tTop);
    Real c4 = clamp(low.y, c3, tTop);
    Real c5 = clamp(mid.y, c4, tTop);
    Real c6 = clamp(high.y, c5, tTop);
    columnO = ozoneColumnPiece(p, h, mu, Real(0), c1) + ozoneColumnPiece(p, h, mu, c1, c2) +
              ozoneColumnPiece(p, h, mu, c2, c3) + ozoneColumnPiece(p, h, mu, c3, c4) +
              ozoneColumnPiece(p, h, mu, c4, c5) + ozoneColumnPiece(p, h, mu, c5, c6) +
              ozoneColumnPiece(p, h, mu, c6, tTop);
  }
#endif
  return columnsToDepth(p, columnR, columnM, columnO);
}

// One texel of the bake: the transmittance along the ray its centre stands for.
Real3 transmittanceTableTexel(IN(SkyParams) p, int x, int y) {
  Real2 uv = Real2((Real(x) + Real(0.5)) / Real(p.transmittanceWidth), (Real(y) + Real(0.5)) / Real(p.transmittanceHeight));
  Real2 ray = transmittanceTableRay(p, uv);
  return exp(-transmittanceBakeDepth(p, ray.x, ray.y));
}

#if defined(AOAS_VIEW_TABLE) && AOAS_VIEW_TABLE >= 2
// The sky passes that read the view table (GPU only: previews, and an export's first pass) let
// the texture unit filter this table (for the lit ground): 8-bit filter weights on some GPUs
// move a value by at most 1/512 of the step between neighbouring texels, which in this smooth
// table is far below its own error; the bakes and the integrating passes filter as the CPU does.
Real3 transmittanceTableFiltered(Real2 uv);
#endif

// Along one axis of an n-texel table, the two texels a filter coordinate f in [0, n - 1] (texel
// centres on the integers) falls between, i0 and i1 (the last texel twice at the end), and the
// weight a of i1.
void tableAxisCell(Real f, int n, OUT(int) i0, OUT(int) i1, OUT(Real) a) {
  i0 = min(int(f), n - 1);
  i1 = min(i0 + 1, n - 1);
  a = f - Real(i0);
}

// The four texels a table coordinate uv (in [0, 1]^2) is filtered from in a w x n table, and
// its weights: bilinear, clamped to the edge texels, texel centres at (i + 0.5) / n — what
// GL_LINEAR does. (TableCell: sky_types.glsl.)
TableCell linearTableCell(Real2 uv, int w, int n) {
  Real fx = clamp(uv.x * Real(w) - Real(0.5), Real(0), Real(w - 1));
  Real fy = clamp(uv.y * Real(n) - Real(0.5), Real(0), Real(n - 1));
  TableCell c;
  tableAxisCell(fx, w, c.x0, c.x1, c.ax);
  tableAxisCell(fy, n, c.y0, c.y1, c.ay);
  return c;
}

Real3 transmittanceTableLookup(IN(SkyParams) p, Real2 uv) {
#if defined(AOAS_VIEW_TABLE) && AOAS_VIEW_TABLE >= 2
  return transmittanceTableFiltered(uv);
#endif
  TableCell c = linearTableCell(uv, p.transmittanceWidth, p.transmittanceHeight);
  Real3 bottom = transmittanceTexelMix(c.x0, c.x1, c.y0, c.ax);
  Real3 upper = transmittanceTexelMix(c.x0, c.x1, c.y1, c.ax);
  return mix(bottom, upper, c.ay);
}

// The sun's transmittance at altitude h from the table, 0 where the planet hides the sun: the
// same exact ray-sphere test as the integrated tier and the reference (a point sun).
Real3 lutSunTransmittance(IN(SkyParams) p, Real h, Real mu_s) {
  if (planetShadowInView() && rayHitsGround(p.planetRadius, h, mu_s)) return Real3(0);
  return transmittanceTableLookup(p, transmittanceTableUv(p, h, mu_s));
}

// The table at one altitude h, prepared for transmittanceRowLookup (TransmittanceRow: the parts
// of transmittanceTableUv and linearTableCell that do not depend on the zenith cosine).
TransmittanceRow transmittanceRowAt(IN(SkyParams) p, Real h) {
  TransmittanceRow row;
  Real R = p.planetRadius;
  Real top = p.atmosphereHeight;
  h = clamp(h, Real(0), top);
  Real H = sqrt(radiusSquaredExcess(R, top));
  Real rho = sqrt(radiusSquaredExcess(R, h));
  row.r = R + h;
  row.groundC = radiusSquaredExcess(R, h);
  row.cTop = (h - top) * (Real(2) * R + h + top);
  row.dMin = top - h;
  Real dMax = rho + H;
  row.invSpan = (dMax > row.dMin) ? Real(1) / (dMax - row.dMin) : Real(0);
  Real xR = (H > Real(0)) ? clamp(rho / H, Real(0), Real(1)) : Real(0);
  int n = p.transmittanceHeight;
  Real fy = clamp(tableCoordFromUnit(xR, n) * Real(n) - Real(0.5), Real(0), Real(n - 1));
  tableAxisCell(fy, n, row.y0, row.y1, row.ay);
  return row;
}

// lutSunTransmittance at the row's altitude for the sun at zenith cosine mu_s: the same table,
// coordinates and filter, without re-deriving what depends on the altitude alone (the
// multiple-scattering bake reads it 640 times a texel).
Real3 transmittanceRowLookup(IN(SkyParams) p, IN(TransmittanceRow) row, Real mu_s) {
  Real b = row.r * mu_s;
  if (planetShadowInView() && mu_s < Real(0) && b * b >= row.groundC) return Real3(0);
  Real d = max(sphereExitDistance(b, row.cTop), Real(0));
  Real xMu = clamp((d - row.dMin) * row.invSpan, Real(0), Real(1));
  int w = p.transmittanceWidth;
  // tableCoordFromUnit(xMu, w) * w - 1/2, in [0, w - 1] for xMu in [0, 1].
  int x0;
  int x1;
  Real ax;
  tableAxisCell(xMu * Real(w - 1), w, x0, x1, ax);
  Real3 bottom = transmittanceTexelMix(x0, x1, row.y0, ax);
  Real3 upper = transmittanceTexelMix(x0, x1, row.y1, ax);
  return mix(bottom, upper, row.ay);
}

// ---------------------------------------------------------------------------------------
// Multiple scattering (after Hillaire 2020, "A Scalable and Production Ready Sky and Atmosphere
// Rendering Technique", 5.5). Light scattered two or more times varies slowly, so it is
// tabulated per style as psi_ms(mu_s, h): the mean radiance that all orders >= 2 bring to
// altitude h with the sun at zenith cosine mu_s, per unit sun illuminance, with the field's
// shape beside it. The bake has two passes over the same directions (kMsZeniths bands of
// zenith cosine x kMsAzimuths, sky_types.glsl):
// 1. Per texel, the second order L2 (the sky's single-scattered light arriving from each
//    direction, through Rayleigh's and Cornette-Shanks' own phase functions, plus the ground's
//    Lambertian bounce of the sun with its albedo), its moments on the harmonics that the
//    phase functions read (MsSums), and f_ms, the fraction of an isotropic field that a point's
//    surroundings, the ground included, scatter back to it.
// 2. Per texel, the third order gathered from the first pass's L2 at the points along each
//    direction, and psi = L2 + L3 / (1 - f_ms) (multipleScatteringTotal).
// Hillaire's one pass, psi = L2 / (1 - f_ms), takes a point's surroundings to be as bright as
// the point, and reads the field as isotropic. Against the path tracer (aoas bench
// --multiple-scattering-only), that left deep twilight (sun -6 degrees) 11 % RMS off: the
// orders >= 3 20-50 % short in blue, where the sunlit air above the Earth's shadow lights the
// shadowed air below it, and the second order +20-40 % too bright across the sun's azimuth
// and -20 % towards it, where the field is anything but isotropic. The table's planes: psi,
// then the second order's moments over it, which the last scattering towards the viewer
// reads through the phase functions (multipleScatteringSource). Every tier adds
// k E multipleScatteringSource(...) along the view ray (k: p.multipleScattering). Sun zenith
// cosines below the horizon are stored: they carry twilight.
//
// The host provides the texels (multipleScatteringTexelMix: texels x0 and x1 of row y of a plane,
// mixed by a (1 - a, a), as transmittanceTexelMix; plane 0 psi, planes 1-3 the moments
// of P2(mu), sin^2 cos(2 phi) and sin cos(phi) over L2; row y along altitude), baked from
// multipleScatteringBakeSums and multipleScatteringOrderBakeTexel, which read the
// transmittance table.
Real3 multipleScatteringTexelMix(int plane, int x0, int x1, int y, Real a);

// The largest f_ms the series is summed for: an absurdly dense, purely scattering atmosphere
// (f_ms -> 1) saturates at 1000 times the third order instead of diverging.
const Real kMaxMsFraction = Real(0.999);

// The table's sun axis: the unit coordinate of a sun zenith cosine, uniform in the square root
// of its distance from kMsSunCentre on either side, so that its columns crowd the twilight (the
// sun a few degrees below the horizon), where psi falls by orders of magnitude between uniform
// columns and a bilinear read between them overshoots (sun -6 degrees, 32 uniform columns: the
// sky 33 % RMS too bright; with these 10 %).
const Real kMsSunCentre = Real(-0.1);
const Real kMsSunAbove = Real(1) / (Real(1) - kMsSunCentre);  // 1 / the range above the centre
const Real kMsSunBelow = Real(1) / (Real(1) + kMsSunCentre);  // and below it
Real multipleScatteringSunCoord(Real mu_s) {
  Real d = clamp(mu_s, Real(-1), Real(1)) - kMsSunCentre;
  Real s = sqrt(min(abs(d) * (d >= Real(0) ? kMsSunAbove : kMsSunBelow), Real(1)));
  return Real(0.5) + Real(0.5) * (d >= Real(0) ? s : -s);
}
Real multipleScatteringSunFromCoord(Real x) {
  Real s = Real(2) * clamp(x, Real(0), Real(1)) - Real(1);
  Real range = s >= Real(0) ? Real(1) - kMsSunCentre : Real(1) + kMsSunCentre;
  return clampCosine(kMsSunCentre + (s >= Real(0) ? s * s : -s * s) * range);
}

// The table's altitude axis: uniform in sqrt(h / top), its rows crowded towards the ground,
// where the air is densest.
Real multipleScatteringAltitudeCoord(IN(SkyParams) p, Real h) {
  return sqrt(clamp(h / max(p.atmosphereHeight, Real(1e-6)), Real(0), Real(1)));
}
Real multipleScatteringAltitudeFromCoord(IN(SkyParams) p, Real x) {
  Real u = clamp(x, Real(0), Real(1));
  return p.atmosphereHeight * u * u;
}

// The cell of the table that (h, mu_s) is filtered from, and its weights: linearTableCell of
// multipleScatteringUv without the round trip through texture coordinates, whose texel
// centres at (i + 1/2) / n make it x (n - 1) for a unit coordinate x (no division).
TableCell multipleScatteringCell(IN(SkyParams) p, Real h, Real mu_s) {
  int w = p.msTableWidth;
  int n = p.msTableHeight;
  TableCell c;
  tableAxisCell(multipleScatteringSunCoord(mu_s) * Real(w - 1), w, c.x0, c.x1, c.ax);
  tableAxisCell(multipleScatteringAltitudeCoord(p, h) * Real(n - 1), n, c.y0, c.y1, c.ay);
  return c;
}

Real2 multipleScatteringUv(IN(SkyParams) p, Real h, Real mu_s) {
  Real xMu = multipleScatteringSunCoord(mu_s);
  Real xH = multipleScatteringAltitudeCoord(p, h);
  return Real2(tableCoordFromUnit(xMu, p.msTableWidth), tableCoordFromUnit(xH, p.msTableHeight));
}

#if defined(AOAS_FILTER_MS_TABLE) && AOAS_FILTER_MS_TABLE
// GPU sky passes let the texture unit filter psi_ms (a read per view sample; the table is small
// and smooth, so 8-bit filter weights on some GPUs cost nothing visible); the bakes filter as
// the CPU does.
Real3 multipleScatteringFiltered(int plane, Real2 uv);
#endif

// A plane of the table, bilinear in the cell, as transmittanceTableLookup.
Real3 multipleScatteringPlane(int plane, IN(TableCell) c) {
  Real3 bottom = multipleScatteringTexelMix(plane, c.x0, c.x1, c.y0, c.ax);
  Real3 upper = multipleScatteringTexelMix(plane, c.x0, c.x1, c.y1, c.ax);
  return mix(bottom, upper, c.ay);
}

// psi_ms at altitude h, sun zenith cosine mu_s (the isotropic part alone).
Real3 multipleScatteringLookup(IN(SkyParams) p, Real h, Real mu_s) {
  if (p.msTableWidth <= 0 || p.msTableHeight <= 0) return Real3(0);
#if defined(AOAS_FILTER_MS_TABLE) && AOAS_FILTER_MS_TABLE
  return multipleScatteringFiltered(0, multipleScatteringUv(p, h, mu_s));
#else
  return multipleScatteringPlane(0, multipleScatteringCell(p, h, mu_s));
#endif
}

// The light that all orders >= 2 scatter towards the viewer per km at a view sample (per unit sun
// illuminance): altitude h, sun zenith cosine mu_s, the view ray's local zenith cosine mu_v there,
// its cosine with the sun nu, and the Rayleigh and Mie scattering coefficients (1/km) there.
// The phase functions read the field through its moments (the addition theorem): Rayleigh's,
// (1 + P2(cos) / 2) / 4 pi, sees the degree-2 ones exactly, P2(mu_v) a2 and the view's spread
// towards the sun's azimuth, (3/4) sin^2(theta_v) cos(2 phi_v) s2; Mie's, expanded as
// Henyey-Greenstein's (1 + 3 g P1 + 5 g^2 P2 + ...) / 4 pi, also the dipole towards the sun's
// azimuth, sin(theta_v) cos(phi_v) d1, and is cut there (kept >= 0: the cut series of a forward
// lobe can undershoot). The moments are the second order's, over the second order; the orders
// above are taken to share its shape.
MsPhase multipleScatteringPhase(IN(SkyParams) p, IN(Real3) a2, IN(Real3) s2, IN(Real3) d1, Real mu_s, Real mu_v,
                                Real nu) {
  // sin(theta_v) cos(phi_v), the view's component towards the sun's azimuth: (nu - mu_v mu_s) /
  // sin(theta_s); with the sun at the zenith the moments that read it are 0.
  Real sinV2 = max(Real(1) - mu_v * mu_v, Real(0));
  Real sinS = safeSqrt(Real(1) - mu_s * mu_s);
  Real bound = sqrt(sinV2);
  Real toward = sinS > Real(1e-4) ? clamp((nu - mu_v * mu_s) / sinS, -bound, bound) : Real(0);
  Real p2 = Real(1.5) * mu_v * mu_v - Real(0.5);
  Real3 q2 = p2 * a2 + Real(0.75) * (Real(2) * toward * toward - sinV2) * s2;
  Real g = clampAnisotropy(p.mieG);
  MsPhase phase;
  phase.rayleigh = max(Real3(1) + Real(0.5) * q2, Real3(0));
  phase.mie = max(Real3(1) + Real(3) * g * toward * d1 + Real(5) * g * g * q2, Real3(0));
  return phase;
}

// psi_ms times the phase functions' factors (multipleScatteringPhase) at a view sample: what
// Rayleigh's and Mie's scattering coefficients there multiply.
MsPhase multipleScatteringField(IN(SkyParams) p, Real h, Real mu_s, Real mu_v, Real nu) {
  MsPhase f;
  f.rayleigh = Real3(0);
  f.mie = Real3(0);
  if (p.msTableWidth <= 0 || p.msTableHeight <= 0) return f;
#if defined(AOAS_FILTER_MS_TABLE) && AOAS_FILTER_MS_TABLE
  Real2 uv = multipleScatteringUv(p, h, mu_s);
  Real3 psi = multipleScatteringFiltered(0, uv);
  Real3 a2 = multipleScatteringFiltered(1, uv);
  Real3 s2 = multipleScatteringFiltered(2, uv);
  Real3 d1 = multipleScatteringFiltered(3, uv);
#else
  TableCell c = multipleScatteringCell(p, h, mu_s);
  Real3 psi = multipleScatteringPlane(0, c);
  Real3 a2 = multipleScatteringPlane(1, c);
  Real3 s2 = multipleScatteringPlane(2, c);
  Real3 d1 = multipleScatteringPlane(3, c);
#endif
  f = multipleScatteringPhase(p, a2, s2, d1, mu_s, mu_v, nu);
  f.rayleigh *= psi;
  f.mie *= psi;
  return f;
}

Real3 multipleScatteringSource(IN(SkyParams) p, Real h, Real mu_s, Real mu_v, Real nu, IN(Real3) sigmaR,
                               IN(Real3) sigmaM) {
  MsPhase f = multipleScatteringField(p, h, mu_s, mu_v, nu);
  return sigmaR * f.rayleigh + sigmaM * f.mie;
}

// Whether the tiers add multiple scattering: the style asks for it and the host baked the table.
// GPU builds of a style without it compile it out (AOAS_MULTIPLE_SCATTERING 0).
bool multipleScatteringOn(IN(SkyParams) p) {
#if defined(AOAS_MULTIPLE_SCATTERING) && AOAS_MULTIPLE_SCATTERING == 0
  return false;
#else
  return p.multipleScattering > Real(0) && p.msTableWidth > 0 && p.msTableHeight > 0;
#endif
}

// The integral of exp(-e s) ds over [0, dt], per channel ((1 - exp(-e dt)) / e; dt (1 - e dt / 2)
// where e dt is small enough that float would lose it).
Real3 multipleScatteringStepLength(IN(Real3) e, Real dt) {
  Real3 a = e * dt;
  Real3 r;
  r.x = a.x > Real(1e-3) ? (Real(1) - exp(-a.x)) / e.x : dt * (Real(1) - Real(0.5) * a.x);
  r.y = a.y > Real(1e-3) ? (Real(1) - exp(-a.y)) / e.y : dt * (Real(1) - Real(0.5) * a.y);
  r.z = a.z > Real(1e-3) ? (Real(1) - exp(-a.z)) / e.z : dt * (Real(1) - Real(0.5) * a.z);
  return r;
}

// One of the bake's directions from altitude h (zenith cosine mu), with all that does not
// depend on the sun, so that a row of texels (one altitude, every sun) shares it: per step the
// altitude, the distance and 1 / r there, T sigma_s over the step (multipleScatteringStepLength)
// and the table rows of its altitude; the ray's share of f_ms; the ground.
// (MsRay: sky_types.glsl.)
MsRay multipleScatteringRay(IN(SkyParams) p, Real h, Real mu) {
  MsRay ray;
  Real R = p.planetRadius;
  RaySegment seg = atmosphereSegment(R, p.atmosphereHeight, h, mu);
  ray.valid = seg.valid && seg.tEnd > seg.tStart;
  ray.hitsGround = seg.hitsGround;
  ray.tEnd = seg.tEnd;
  ray.seen = Real3(0);
  Real3 column = Real3(0);  // optical depth from the point to the current step's start
  Real span = seg.tEnd - seg.tStart;
  Real r = R + h;
  for (int k = 0; k < kMsSteps; ++k) {
    Real u0 = Real(k) / Real(kMsSteps);
    Real u1 = Real(k + 1) / Real(kMsSteps);
    Real um = (Real(k) + Real(0.5)) / Real(kMsSteps);
    Real t = seg.tStart + um * um * span;
    Real dt = (u1 * u1 - u0 * u0) * span;
    Real rt = sqrt(max(r * r + Real(2) * r * mu * t + t * t, R * R));
    Real hq = max((t * t + Real(2) * r * mu * t + radiusSquaredExcess(R, h)) / (rt + R), Real(0));
    Real3 extinction = extinctionAt(p, hq);
    // T to the step's start times the integral of exp(-extinction s) over the step: exact for
    // the step's own extinction, so that a dense medium scatters back what enters it (f_ms -> 1)
    // instead of the midpoint rule's exp(-extinction dt / 2) dt.
    Real3 toStep = ray.valid ? exp(-column) * multipleScatteringStepLength(extinction, dt) : Real3(0);
    ray.stepRow[k] = transmittanceRowAt(p, hq);
    ray.stepT[k] = t;
    ray.stepInvR[k] = Real(1) / rt;
    ray.stepWeightRayleigh[k] = toStep * p.rayleighScattering * rayleighDensity(p, hq);
    ray.stepWeightMie[k] = toStep * p.mieScattering * mieDensity(p, hq);
    int n = max(p.msTableHeight, 1);
    tableAxisCell(multipleScatteringAltitudeCoord(p, hq) * Real(n - 1), n, ray.stepOrderY0[k], ray.stepOrderY1[k],
                  ray.stepOrderAy[k]);  // as multipleScatteringCell
    ray.seen += ray.stepWeightRayleigh[k] + ray.stepWeightMie[k];
    column += extinction * dt;
  }
  ray.toGround = exp(-column);
  return ray;
}

// A ray's share of f_ms (over its share of the sphere): the medium's scattering and, where the ray
// meets the ground, the ground's Lambertian reflection of the same isotropic field (a unit field
// reflects albedo x 1).
Real3 multipleScatteringBack(IN(SkyParams) p, IN(MsRay) ray) {
  Real3 back = ray.valid ? ray.seen : Real3(0);
  if (ray.hitsGround) back += ray.toGround * p.groundAlbedo;
  return back;
}

// A ray's light for the sun at zenith cosine mu_s, summed over kMsAzimuths azimuths about the
// zenith (in mirror pairs: the azimuths phi and 2 pi - phi see the same sun), added to the sums
// with its band's share of the sphere (multipleScatteringZenithShare).
void multipleScatteringAccumulate(IN(SkyParams) p, IN(MsRay) ray, Real h, Real mu, Real mu_s, Real share,
                                  INOUT(MsSums) sums) {
  // A ray from the ground itself (the bottom row) that goes down has no length but still sees
  // the ground at its feet: only its medium part is empty.
  bool groundSeen = ray.hitsGround;
  if (!ray.valid && !groundSeen) return;
  Real R = p.planetRadius;
  Real r = R + h;
  Real sinS = safeSqrt(Real(1) - mu_s * mu_s);
  Real sinV = safeSqrt(Real(1) - mu * mu);
  Real p2 = Real(1.5) * mu * mu - Real(0.5);
  for (int j = 0; j < kMsAzimuths / 2; ++j) {
    Real phi = kPi * (Real(2) * Real(j) + Real(1)) / Real(kMsAzimuths);
    Real nu = clampCosine(mu * mu_s + sinV * sinS * cos(phi));
    // Each scattering's share summed apart and weighted by its phase once (the phase is the
    // same at every step of a ray).
    Real3 lightR = Real3(0);
    Real3 lightM = Real3(0);
    Real rMuS = r * mu_s;
    for (int k = 0; k < kMsSteps; ++k) {
      Real3 sun = transmittanceRowLookup(p, ray.stepRow[k], clampCosine((rMuS + ray.stepT[k] * nu) * ray.stepInvR[k]));
      lightR += ray.stepWeightRayleigh[k] * sun;
      lightM += ray.stepWeightMie[k] * sun;
    }
    Real3 light = lightR * rayleighPhase(nu) + lightM * cornetteShanksPhase(p.mieG, nu);
    if (groundSeen) {
      Real mu_s_g = cosineAlongRay(R, h, mu, mu_s, nu, ray.tEnd);
      light += ray.toGround * lutSunTransmittance(p, Real(0), mu_s_g) * max(mu_s_g, Real(0)) * p.groundAlbedo / kPi;
    }
    Real3 both = (Real(2) * share / Real(kMsAzimuths)) * light;  // the mirror pair's
    Real toward = sinV * cos(phi);
    sums.second += both;
    sums.anisotropic += p2 * both;
    sums.spread += (Real(2) * toward * toward - sinV * sinV) * both;
    sums.sunward += toward * both;
  }
  sums.fraction += share * multipleScatteringBack(p, ray);
}

// The zenith cosine of the bake's i-th band of directions, and its share of the sphere: each
// hemisphere in kMsZeniths / 2 bands uniform in sqrt(|mu|) (mu = +-u^2 at the midpoints), fine
// about the horizon, where the light comes through the longest paths: in twilight nearly all of
// it, and from just below the horizon too (the limb under an elevated point). Measured against
// the path tracer (aoas bench --multiple-scattering-only), 8 bands of equal solid angle (7
// degrees apart at the horizon) left the second order 13-50 % short in red at sun -6 degrees and
// the day's sky 2-5 % dark; these give what 32 equal bands give.
Real multipleScatteringZenith(int i) {
  int perSide = kMsZeniths / 2;
  bool up = i < perSide;
  Real u = (Real(up ? i : i - perSide) + Real(0.5)) / Real(perSide);
  return up ? u * u : -u * u;
}
Real multipleScatteringZenithShare(int i) {
  int perSide = kMsZeniths / 2;
  int j = i < perSide ? i : i - perSide;
  return Real(0.5) * Real(2 * j + 1) / Real(perSide * perSide);  // (u1^2 - u0^2) / 2
}

MsSums emptyMsSums() {
  MsSums s;
  s.second = Real3(0);
  s.anisotropic = Real3(0);
  s.spread = Real3(0);
  s.sunward = Real3(0);
  s.fraction = Real3(0);
  return s;
}

// What a point at altitude h gathers with the sun at zenith cosine mu_s, each sum the mean over
// the bake's directions: the second order (per unit sun illuminance), its anisotropic part, f_ms.
MsSums multipleScatteringGather(IN(SkyParams) p, Real h, Real mu_s) {
  MsSums s = emptyMsSums();
  for (int i = 0; i < kMsZeniths; ++i) {
    Real mu = multipleScatteringZenith(i);
    multipleScatteringAccumulate(p, multipleScatteringRay(p, h, mu), h, mu, mu_s, multipleScatteringZenithShare(i), s);
  }
  return s;
}

// A moment over the second order, per channel (0 where there is no second order), within
// [-1, 1] (every harmonic the planes hold is).
Real3 multipleScatteringRatio(IN(Real3) moment, IN(Real3) second) {
  Real3 r;
  r.x = second.x > Real(0) ? moment.x / second.x : Real(0);
  r.y = second.y > Real(0) ? moment.y / second.y : Real(0);
  r.z = second.z > Real(0) ? moment.z / second.z : Real(0);
  return clamp(r, Real3(-1), Real3(1));
}

// The orders above the second. A point's third order is gathered from its surroundings' second
// (the bake's second pass reads the first pass's table of it through the host's
// multipleScatteringOrderTexel, isotropically, over the same directions); the orders above it
// form the series L3 / (1 - f_ms). The series alone from the second order, Hillaire's
// L2 / (1 - f_ms), assumes that a point's surroundings are as bright as the point itself; in
// twilight the sunlit air above the shadow is much brighter than the shadow where the point
// is, and the series left the orders >= 3 20-50 % short in blue (sun -6 degrees).
Real3 multipleScatteringOrderTexel(int x, int y);

// The previous order's psi at sun zenith cosine mu_s between the table's rows y0 and y1 (weight
// ay), bilinear (multipleScatteringOrderTexel).
Real3 multipleScatteringOrderLookup(IN(SkyParams) p, int y0, int y1, Real ay, Real mu_s) {
  int w = p.msTableWidth;
  int x0;
  int x1;
  Real ax;
  tableAxisCell(multipleScatteringSunCoord(mu_s) * Real(w - 1), w, x0, x1, ax);  // as multipleScatteringCell
  Real3 bottom = mix(multipleScatteringOrderTexel(x0, y0), multipleScatteringOrderTexel(x1, y0), ax);
  Real3 upper = mix(multipleScatteringOrderTexel(x0, y1), multipleScatteringOrderTexel(x1, y1), ax);
  return mix(bottom, upper, ay);
}

// A ray's share of the next order for the sun at zenith cosine mu_s: the previous order's field
// scattered back along the ray as if it were isotropic (its shape through the phase functions,
// as the view samples read it, cost 4x as much and moved the sky by -0.3 to +0.8 points of RMS
// error, sun 10 to -6 degrees), and the ground's Lambertian reflection of it.
Real3 multipleScatteringOrderAccumulate(IN(SkyParams) p, IN(MsRay) ray, Real h, Real mu, Real mu_s, Real share) {
  Real3 sum = Real3(0);
  bool groundSeen = ray.hitsGround;
  if (!ray.valid && !groundSeen) return sum;
  Real R = p.planetRadius;
  Real r = R + h;
  Real sinS = safeSqrt(Real(1) - mu_s * mu_s);
  Real sinV = safeSqrt(Real(1) - mu * mu);
  Real rMuS = r * mu_s;
  for (int j = 0; j < kMsOrderAzimuths / 2; ++j) {
    Real phi = kPi * (Real(2) * Real(j) + Real(1)) / Real(kMsOrderAzimuths);
    Real nu = clampCosine(mu * mu_s + sinV * sinS * cos(phi));
    Real3 light = Real3(0);
    if (ray.valid) {
      for (int k = 0; k < kMsSteps; ++k) {
        Real3 psi = multipleScatteringOrderLookup(p, ray.stepOrderY0[k], ray.stepOrderY1[k], ray.stepOrderAy[k],
                                                  clampCosine((rMuS + ray.stepT[k] * nu) * ray.stepInvR[k]));
        light += (ray.stepWeightRayleigh[k] + ray.stepWeightMie[k]) * psi;
      }
    }
    if (groundSeen) {
      Real mu_s_g = cosineAlongRay(R, h, mu, mu_s, nu, ray.tEnd);
      light += ray.toGround * p.groundAlbedo * multipleScatteringOrderLookup(p, 0, 0, Real(0), mu_s_g);
    }
    sum += (Real(2) * share / Real(kMsOrderAzimuths)) * light;
  }
  return sum;
}

// psi_ms from the second order, the third and f_ms: L2 + L3 / (1 - f_ms). The largest f_ms
// summed is kMaxMsFraction.
Real3 multipleScatteringTotal(IN(Real3) second, IN(Real3) third, IN(Real3) fraction) {
  return second + third / (Real3(1) - min(fraction, Real3(kMaxMsFraction)));
}

// The (mu_s, h) of a texel of the bake.
Real2 multipleScatteringTexelRay(IN(SkyParams) p, int x, int y) {
  return Real2(multipleScatteringSunFromCoord(Real(x) / Real(max(p.msTableWidth - 1, 1))),
               multipleScatteringAltitudeFromCoord(p, Real(y) / Real(max(p.msTableHeight - 1, 1))));
}

// One texel of the bake's first pass: the means for the (mu_s, h) its centre stands for (the
// GPU's; the CPU prepares each row's rays once, sky_core/src/lut.cpp, with the same functions).
// Its planes: the second order, then the moments over it (multipleScatteringRatio).
MsSums multipleScatteringBakeSums(IN(SkyParams) p, int x, int y) {
  Real2 ray = multipleScatteringTexelRay(p, x, y);
  return multipleScatteringGather(p, ray.y, ray.x);
}

// One texel of the bake's second pass: psi_ms, from the first pass's second order (read through
// multipleScatteringOrderTexel, the texel's own included) and the third order gathered from it.
Real3 multipleScatteringOrderBakeTexel(IN(SkyParams) p, int x, int y) {
  Real2 t = multipleScatteringTexelRay(p, x, y);
  Real3 third = Real3(0);
  Real3 fraction = Real3(0);
  for (int i = 0; i < kMsZeniths; ++i) {
    Real mu = multipleScatteringZenith(i);
    Real share = multipleScatteringZenithShare(i);
    MsRay ray = multipleScatteringRay(p, t.y, mu);
    third += multipleScatteringOrderAccumulate(p, ray, t.y, mu, t.x, share);
    fraction += share * multipleScatteringBack(p, ray);
  }
  return multipleScatteringTotal(multipleScatteringOrderTexel(x, y), third, fraction);
}

// What a tier returns for a ray that sees nothing: no light, full transmittance, no ground.
SkySample emptySkySample() {
  SkySample s;
  s.inscatter = Real3(0);
  s.transmittance = Real3(1);
  s.hitsGround = false;
  s.groundIrradiance = Real3(0);
  return s;
}

SkySample integratedSky(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu) {
  SkySample s = emptySkySample();
  Real R = p.planetRadius;
  RaySegment seg = atmosphereSegment(R, p.atmosphereHeight, h, mu);
  if (!seg.valid) return s;
  s.hitsGround = seg.hitsGround;
  Real span = seg.tEnd - seg.tStart;
  // A ray that meets the ground at the viewer's feet (from 0 m, half of every panorama)
  // has nothing to integrate: skip the loop, whose every term would be multiplied by 0.
  int n = (seg.tEnd > seg.tStart) ? clamp(p.viewSamples, 1, 1024) : 0;
  Real invN = Real(1) / Real(n);
  // Columns (density x length) from the entry point to the current sample's start.
  Real columnR = Real(0);
  Real columnM = Real(0);
  Real columnO = Real(0);
  Real3 sumR = Real3(0);
  Real3 sumM = Real3(0);
  Real3 sumMs = Real3(0);
  // Multiple scattering's weights (T sigma dt) of the samples since the table was last read.
  Real3 msR = Real3(0);
  Real3 msM = Real3(0);
  bool multiple = multipleScatteringOn(p);
  for (int i = 0; i < n; ++i) {
    Real u0 = Real(i) * invN;
    Real u1 = Real(i + 1) * invN;
    Real um = (Real(i) + Real(0.5)) * invN;
    Real ta = seg.tStart + u0 * u0 * span;
    Real tb = seg.tStart + u1 * u1 * span;
    Real t = seg.tStart + um * um * span;
    RayPoint q = rayPointAt(R, h, mu, mu_s, nu, t);
    Real hi = q.h;
    Real rhoR = rayleighDensity(p, hi);
    Real rhoM = mieDensity(p, hi);
    Real rhoO = ozoneDensity(p, hi);
    Real toSample = t - ta;
    Real3 depthHere = columnsToDepth(p, columnR + rhoR * toSample, columnM + rhoM * toSample, columnO + rhoO * toSample);
    Real dt = tb - ta;
    columnR += rhoR * dt;
    columnM += rhoM * dt;
    columnO += rhoO * dt;
    Real3 viewT = exp(-depthHere);
    Real3 tr = viewT * integratedSunTransmittance(p, hi, q.mu_s);
    sumR += tr * (rhoR * dt);
    sumM += tr * (rhoM * dt);
    // Multiple scattering: the density and T at every sample, the table (psi and its shape,
    // which vary slowly along the ray) read at every second sample for the pair (half the
    // reads: the term cost +28 % a direction reading it at each).
    if (multiple) {
      msR += viewT * (p.rayleighScattering * (rhoR * dt));
      msM += viewT * (p.mieScattering * (rhoM * dt));
      if ((i & 1) == 1 || i == n - 1) {
        MsPhase f = multipleScatteringField(p, hi, q.mu_s, q.mu, nu);
        sumMs += msR * f.rayleigh + msM * f.mie;
        msR = Real3(0);
        msM = Real3(0);
      }
    }
  }
  s.inscatter = p.sunIlluminance * (p.rayleighScattering * sumR * rayleighPhase(nu) +
                                    p.mieScattering * sumM * cornetteShanksPhase(p.mieG, nu) +
                                    p.multipleScattering * sumMs);
  s.transmittance = exp(-columnsToDepth(p, columnR, columnM, columnO));
  if (seg.hitsGround && groundModeOf(p) == kGroundLit) {  // only the lit ground reads it
    Real mu_s_g = cosineAlongRay(R, h, mu, mu_s, nu, seg.tEnd);
    s.groundIrradiance = p.sunIlluminance * integratedSunTransmittance(p, Real(0), mu_s_g) *
                             max(mu_s_g, Real(0)) +
                         p.groundAmbient;
  }
  return s;
}

// ---------------------------------------------------------------------------------------
// Tier "lut": single scattering along the view ray, each sample's sun transmittance one
// bilinear read of the per-style table (no inner light loop), the planet's shadow exact.
// The view ray is integrated with composite 2-point Gauss-Legendre in u, t = a + u^2 (b - a)
// (O(h^4): at 16 samples it is as close to the reference as the midpoint rule at 32), and
// only over its sunlit part: where the viewer stands in the planet's shadow (twilight) the
// shadowed stretch adds only its optical depth, so every sample lands where there is light.

// The stretch of [a, b] inside the planet's shadow, a cylinder of radius R behind the planet
// (parallel sunlight: |p - (p.s) s| < R with p.s < 0, p = r up + t d): Real2(lo, hi), empty
// when lo >= hi. The reference splits its quadrature at the same surfaces.
Real2 shadowInterval(Real R, Real h, Real mu, Real mu_s, Real nu, Real a, Real b) {
  Real r = R + h;
  Real A = Real(1) - nu * nu;
  Real B = r * (mu - mu_s * nu);
  Real C = radiusSquaredExcess(R, h) - r * r * mu_s * mu_s;
  Real lo = a;
  Real hi = b;
  if (A < Real(1e-9)) {
    if (C >= Real(0)) return Real2(b, b);  // along the axis, outside the cylinder
  } else {
    Real disc = B * B - A * C;
    if (disc <= Real(0)) return Real2(b, b);
    Real q = -(B + ((B >= Real(0)) ? sqrt(disc) : -sqrt(disc)));
    Real t1 = q / A;
    Real t2 = (q != Real(0)) ? C / q : t1;
    lo = max(lo, min(t1, t2));
    hi = min(hi, max(t1, t2));
  }
  if (nu > Real(0)) hi = min(hi, -r * mu_s / nu);
  else if (nu < Real(0)) lo = max(lo, -r * mu_s / nu);
  else if (mu_s >= Real(0)) return Real2(b, b);
  return Real2(lo, hi);
}

const Real kGauss2 = Real(0.28867513459481287);  // half the node spacing of 2-point GL: 1 / (2 sqrt 3)

// Density columns (Rayleigh, Mie, ozone: density x length) along the view ray over [a, b],
// n subintervals of 2-point Gauss-Legendre in u.
Real3 viewColumns(IN(SkyParams) p, Real h, Real mu, Real a, Real b, int n) {
  Real3 col = Real3(0);
  if (!(b > a)) return col;
  Real R = p.planetRadius;
  Real span = b - a;
  Real du = Real(1) / Real(n);
  for (int i = 0; i < n; ++i) {
    Real um = (Real(i) + Real(0.5)) * du;
    for (int k = 0; k < 2; ++k) {
      Real u = um + ((k == 0) ? -kGauss2 : kGauss2) * du;
      Real w = Real(0.5) * du * Real(2) * u * span;
      Real hk = altitudeAlongRay(R, h, mu, a + u * u * span);
      col += Real3(rayleighDensity(p, hk), mieDensity(p, hk), ozoneDensity(p, hk)) * w;
    }
  }
  return col;
}

// WarpedStep i of [a, a + span] with du = 1 / n.
WarpedStep warpedStep(Real a, Real span, int i, Real du) {
  Real u0 = Real(i) * du;
  Real u1 = Real(i + 1) * du;
  Real um = (Real(i) + Real(0.5)) * du;
  WarpedStep w;
  w.ta = a + u0 * u0 * span;
  w.t = a + um * um * span;
  w.dt = (u1 * u1 - u0 * u0) * span;
  return w;
}

// The in-scattering sums over the lit stretch [a, b] with n warped midpoints (as the
// integrated tier places them); col enters as the column to a and leaves as the column to b.
void lutInscatterSums(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu, Real a, Real b, int n, INOUT(Real3) col,
                      OUT(Real3) sumR, OUT(Real3) sumM) {
  sumR = Real3(0);
  sumM = Real3(0);
  Real R = p.planetRadius;
  Real span = b - a;
  if (!(span > Real(0))) return;
  Real du = Real(1) / Real(n);
  for (int i = 0; i < n; ++i) {
    WarpedStep w = warpedStep(a, span, i, du);
    RayPoint q = rayPointAt(R, h, mu, mu_s, nu, w.t);
    Real3 rho = Real3(rayleighDensity(p, q.h), mieDensity(p, q.h), ozoneDensity(p, q.h));
    Real3 toSample = col + rho * (w.t - w.ta);  // the column to the sample, as the integrated tier forms it
    Real3 tr = exp(-columnsToDepth(p, toSample.x, toSample.y, toSample.z)) * lutSunTransmittance(p, q.h, q.mu_s);
    sumR += tr * (rho.x * w.dt);
    sumM += tr * (rho.y * w.dt);
    col += rho * w.dt;
  }
}

// The multiple-scattering sum over [a, b] (the whole ray: the isotropic field lights the planet's
// shadow too), n warped midpoints: the integral of sigma_s T psi_ms, times E and the artist's k.
Real3 lutMultipleSum(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu, Real a, Real b, int n) {
  Real3 sum = Real3(0);
  Real span = b - a;
  if (!multipleScatteringOn(p) || !(span > Real(0))) return sum;
  Real R = p.planetRadius;
  Real3 column = Real3(0);
  Real du = Real(1) / Real(n);
  for (int i = 0; i < n; ++i) {
    WarpedStep w = warpedStep(a, span, i, du);
    RayPoint q = rayPointAt(R, h, mu, mu_s, nu, w.t);
    Real3 extinction = extinctionAt(p, q.h);
    sum += exp(-(column + extinction * (w.t - w.ta))) *
           multipleScatteringSource(p, q.h, q.mu_s, q.mu, nu, p.rayleighScattering * rayleighDensity(p, q.h),
                                    p.mieScattering * mieDensity(p, q.h)) *
           w.dt;
    column += extinction * w.dt;
  }
  return p.sunIlluminance * p.multipleScattering * sum;
}

// The phase-less sums along one view ray; the viewer outside the atmosphere looking past it
// sees nothing (zero sums, full transmittance).
LutView lutView(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu) {
  LutView v;
  v.rayleigh = Real3(0);
  v.mie = Real3(0);
  v.transmittance = Real3(1);
  v.multiple = Real3(0);
  Real R = p.planetRadius;
  RaySegment seg = atmosphereSegment(R, p.atmosphereHeight, h, mu);
  if (!seg.valid) return v;
  Real a = seg.tStart;
  Real b = seg.tEnd;
  // viewSamples counts every sample: 2n for the fine sum, n for the coarse one.
  int n = max(clamp(p.viewSamples, 1, 1024) / 3, 1);
  // The sunlit stretch [litA, litB]. No point of the ray can be in shadow when r mu_s >= b
  // (p.s >= r mu_s - t > 0): a sun well above the horizon skips the test.
  Real litA = a;
  Real litB = b;
  if (planetShadowInView() && (R + h) * mu_s < b && b > a) {
    Real2 sh = shadowInterval(R, h, mu, mu_s, nu, a, b);
    if (sh.x < sh.y) {
      if (sh.x <= a) litA = min(sh.y, b);       // the viewer is in the shadow
      else if (sh.y >= b) litB = max(sh.x, a);  // the ray ends in it
    }
  }
  int nShadow = max(n / 2, 1);
  Real3 col = viewColumns(p, h, mu, a, litA, nShadow);
  // A viewer in the planet's shadow (twilight) sees light only from far along the ray, lit
  // at grazing incidence, where the integrand is least smooth: twice the samples there
  // (measured, Earth, sun -6 degrees: 1.3 % -> 0.2 % RMS in the horizon band).
#if !(defined(AOAS_PREVIEW_BAKE) && AOAS_PREVIEW_BAKE)
  if (litA > a) n *= 2;
#endif
  Real3 sumR = Real3(0);
  Real3 sumM = Real3(0);
  Real3 colLit = col;
  lutInscatterSums(p, h, mu, mu_s, nu, litA, litB, 2 * n, colLit, sumR, sumM);
  if (n >= 2) {
    // Richardson: the midpoint rule's error is c h^2 (measured: it falls 4.0-4.2x per
    // doubling), so (4 L(2n) - L(n)) / 3 cancels it: O(h^4) for 1.5x the samples.
    Real3 coarseR = Real3(0);
    Real3 coarseM = Real3(0);
    Real3 colCoarse = col;
    lutInscatterSums(p, h, mu, mu_s, nu, litA, litB, n, colCoarse, coarseR, coarseM);
    sumR = max((Real(4) * sumR - coarseR) / Real(3), Real3(0));
    sumM = max((Real(4) * sumM - coarseM) / Real(3), Real3(0));
  }
  col = colLit;
  if (litB < b) col += viewColumns(p, h, mu, litB, b, nShadow);
  v.rayleigh = p.sunIlluminance * p.rayleighScattering * sumR;
  v.mie = p.sunIlluminance * p.mieScattering * sumM;
  v.transmittance = exp(-columnsToDepth(p, col.x, col.y, col.z));
  v.multiple = lutMultipleSum(p, h, mu, mu_s, nu, a, b, max(n, 8));
  return v;
}

// A tier's sample from the lut sums: the phase functions applied, and the ground point's
// irradiance (the sun through the table, plus the ambient) for a ray that meets it.
SkySample lutSample(IN(SkyParams) p, IN(LutView) v, Real h, Real mu, Real mu_s, Real nu) {
  SkySample s = emptySkySample();
  Real R = p.planetRadius;
  RaySegment seg = atmosphereSegment(R, p.atmosphereHeight, h, mu);
  if (!seg.valid) return s;
  s.inscatter = v.rayleigh * rayleighPhase(nu) + v.mie * cornetteShanksPhase(p.mieG, nu) + v.multiple;
  s.transmittance = v.transmittance;
  s.hitsGround = seg.hitsGround;
  if (seg.hitsGround && groundModeOf(p) == kGroundLit) {  // only the lit ground reads it
    Real mu_s_g = cosineAlongRay(R, h, mu, mu_s, nu, seg.tEnd);
    s.groundIrradiance = p.sunIlluminance * lutSunTransmittance(p, Real(0), mu_s_g) * max(mu_s_g, Real(0)) +
                         p.groundAmbient;
  }
  return s;
}

LutView viewTableLookup(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu);

// Tier lut: from the style's view table when the host baked one (p.viewTableWidth > 0),
// else integrated along this ray.
// GPU builds fix the choice at compile time (AOAS_VIEW_TABLE 0: integrate, 1: the table,
// integrating where it is not exact enough, 2: the table everywhere, for previews).
SkySample lutSky(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu) {
#if defined(AOAS_VIEW_TABLE) && AOAS_VIEW_TABLE >= 1
  return lutSample(p, viewTableLookup(p, h, mu, mu_s, nu), h, mu, mu_s, nu);
#elif defined(AOAS_VIEW_TABLE)
  return lutSample(p, lutView(p, h, mu, mu_s, nu), h, mu, mu_s, nu);
#else
  if (p.viewTableWidth > 0) return lutSample(p, viewTableLookup(p, h, mu, mu_s, nu), h, mu, mu_s, nu);
  return lutSample(p, lutView(p, h, mu, mu_s, nu), h, mu, mu_s, nu);
#endif
}

// ---------------------------------------------------------------------------------------
// Tier "oneil": O'Neil 2005 (GPU Gems 2, ch. 16).
// His scale function fits the optical depth to the top of an atmosphere whose top radius
// is 1.025 R and whose (single) scale height is 0.25 of its thickness T. We evaluate it in
// that "equivalent planet" in km: R' = 40 T, top = 41 T, H' = T / 4; the style's
// coefficients are mapped onto it (host: oneilCoefficients) so the vertical optical depth
// matches the physical atmosphere per channel.
//
// The fit is only valid for rays that go up (cos >= 0); below the local horizon the raw
// polynomial grows without bound (x2.5e17 at cos = -1). We never evaluate it there:
//  * a downward segment is measured backwards (along -d, which points up at both ends),
//  * a ray that dips and rises again is split at its perigee, where cos = 0,
//  * a sun ray that meets the planet continues the density below the ground (a soft
//    planet shadow, oneilDepthToSpace), so its transmittance falls smoothly to 0.
// So the tier stays finite for every direction and sun position (tested).

Real oneilScale(Real c) {
  Real x = Real(1) - clamp(c, Real(0), Real(1));
  return Real(0.25) * exp(Real(-0.00287) + x * (Real(0.459) + x * (Real(3.83) + x * (Real(-6.80) + x * Real(5.25)))));
}

// O'Neil's density exp(-h / H') with H' = T / 4.
Real oneilDensity(Real T, Real h) { return exp(-h / (Real(0.25) * T)); }
const Real kOneilTopDensity = Real(0.018315639);  // oneilDensity(T, T) = exp(-4)

// Optical depth (density-weighted km) from a point of density `density` to the top along
// an upward ray with zenith cosine c >= 0, in the equivalent planet with thickness T.
Real oneilDepthUp(Real T, Real density, Real c) { return T * oneilScale(c) * density; }

// (1 - exp(-k d)) / k per channel, given exp(-k d): the integral over a depth d of exp(-k x) dx.
// Where k d is small the quotient loses its digits (float: eps / (k d) relative; k = 0 divides
// by 0): below k d = 0.1 the series to (k d)^4 instead, whose remainder is < 2e-8 there.
Real3 oneMinusExpOver(IN(Real3) k, Real d, IN(Real3) expKd) {
  Real3 x = k * d;
  Real3 series = d * (Real3(1) - x * (Real3(1) / Real(2) - x * (Real3(1) / Real(6) - x * (Real3(1) / Real(24) - x / Real(120)))));
  Real3 quotient = (Real3(1) - expKd) / max(k, Real3(1e-30));
  return mix(quotient, series, lessThan(x, Real3(0.1)));
}

// Same, for any direction from altitude h: a downward ray is split at its perigee, where
// it is horizontal. A sun ray that meets the planet has its perigee below the ground; the
// exponential density is continued there (a soft planet shadow), so the depth grows
// smoothly and fast instead of jumping to infinity, and 5 samples show no shadow contour.
// The perigee is bounded at 20 scale heights underground: exp(20) keeps float finite and
// exp(-beta * depth) is already 0 well before it.
Real oneilDepthToSpace(Real T, Real h, Real density, Real c) {
  if (c >= Real(0)) return oneilDepthUp(T, density, c);
  Real hp = max(perigeeAltitude(Real(40) * T, h, c), Real(-5) * T);
  return max(Real(2) * oneilDepthUp(T, oneilDensity(T, hp), Real(0)) - oneilDepthUp(T, density, -c), Real(0));
}

// Optical depth along a ray between its start (cosine mu0) and a point further on
// (density densityT, cosine mut). depth0 = oneilDepthUp at the start with |mu0|;
// depthPerigee2 = twice oneilDepthUp at the perigee (only read for rays that start down).
Real oneilDepthBetween(Real T, Real mu0, Real depth0, Real depthPerigee2, Real densityT, Real mut) {
  Real dt = oneilDepthUp(T, densityT, abs(mut));
  Real d;
  if (mu0 >= Real(0)) d = depth0 - dt;           // up all the way
  else if (mut <= Real(0)) d = dt - depth0;      // still going down: measure backwards
  else d = depthPerigee2 - depth0 - dt;          // down through the perigee, then up
  return max(d, Real(0));
}

SkySample oneilSky(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu) {
  SkySample s = emptySkySample();
  Real T = p.atmosphereHeight;
  Real R = Real(40) * T;
  RaySegment seg = atmosphereSegment(R, T, h, mu);
  if (!seg.valid) return s;
  s.hitsGround = seg.hitsGround;

  // The segment's start (the viewer, or where the ray enters from space).
  RayPoint start = rayPointAt(R, h, mu, mu_s, nu, seg.tStart);
  Real mu0 = start.mu;
  Real depth0 = oneilDepthUp(T, oneilDensity(T, start.h), abs(mu0));
  Real depthPerigee2 = Real(0);
  if (mu0 < Real(0)) {
    // Only read when the ray rises again, so its perigee is above the ground.
    Real hp = max(perigeeAltitude(R, start.h, mu0), Real(0));
    depthPerigee2 = Real(2) * oneilDepthUp(T, oneilDensity(T, hp), Real(0));
  }

  // A ray that meets the ground at the viewer's feet (from 0 m, half of every panorama)
  // has nothing to integrate: skip the loop, whose every term would be multiplied by 0.
  int n = (seg.tEnd > seg.tStart) ? clamp(p.viewSamples, 1, 1024) : 0;
  // Midpoints in u with t = tStart + u^2 span, as in the integrated tier: O'Neil's uniform
  // samples waste most of a near-horizontal ray on thin air (5 samples: 7% -> 2% RMS in
  // his own domain, measured).
  Real span = seg.tEnd - seg.tStart;
  Real invN = Real(1) / Real(n);
  Real3 sum = Real3(0);
  Real2 middle = Real2(h, mu_s);  // the middle sample's altitude and sun cosine
  for (int i = 0; i < n; ++i) {
    Real u0 = Real(i) * invN;
    Real u1 = Real(i + 1) * invN;
    Real um = (Real(i) + Real(0.5)) * invN;
    Real t = seg.tStart + um * um * span;
    Real dt = (u1 * u1 - u0 * u0) * span;
    RayPoint q = rayPointAt(R, h, mu, mu_s, nu, t);
    if (i == n / 2) middle = Real2(q.h, q.mu_s);
    Real density = oneilDensity(T, q.h);
    Real depthView = oneilDepthBetween(T, mu0, depth0, depthPerigee2, density, q.mu);
    Real depthSun = oneilDepthToSpace(T, q.h, density, q.mu_s);
    sum += exp(-p.oneilExtinction * (depthView + depthSun)) * (density * dt);
  }
  // The view transmittance is read for the ground, the sun disk and multiple scattering;
  // elsewhere it would cost five exponentials a pixel for nothing (SkySample documents the 0).
  bool multiple = multipleScatteringOn(p) && n > 0;
  if (seg.hitsGround || sunDiskReaches(p, nu) || multiple) {
    // The ray ends on the ground or at the top, whose radius and density are known: no square
    // root, no exponential for them.
    Real invREnd = Real(1) / (seg.hitsGround ? R : R + T);
    RayPoint end;
    end.h = seg.hitsGround ? Real(0) : T;
    end.mu = clampCosine(((R + h) * mu + seg.tEnd) * invREnd);
    end.mu_s = clampCosine(((R + h) * mu_s + seg.tEnd * nu) * invREnd);
    Real depthEnd = oneilDepthBetween(T, mu0, depth0, depthPerigee2, seg.hitsGround ? Real(1) : kOneilTopDensity, end.mu);
    s.transmittance = exp(-p.oneilExtinction * depthEnd);
    // Multiple scattering from the style's own table (physical altitude = this altitude above
    // the equivalent planet's ground, the same km), re-scattered by O'Neil's coefficients. The
    // fast tier reads psi (isotropic) once, at the middle sample (a quarter along the ray for
    // the default 5), and holds it: then what it scatters along the ray is the view depth's own
    // integral, the integral of density exp(-k D) = (1 - exp(-k D_end)) / k (D' = density), in
    // closed form (a read per sample cost more than this tier's five samples; an exponential
    // per sample cost +28 % a direction).
    if (multiple) {
      Real3 along = oneMinusExpOver(p.oneilExtinction, depthEnd, s.transmittance);
      s.inscatter = p.sunIlluminance * p.multipleScattering * (p.oneilRayleigh + p.oneilMieScattering) * along *
                    multipleScatteringLookup(p, middle.x, middle.y);
    }
    if (seg.hitsGround && groundModeOf(p) == kGroundLit) {  // only the lit ground reads it
      Real3 sunT = exp(-p.oneilExtinction * oneilDepthToSpace(T, Real(0), Real(1), end.mu_s));
      s.groundIrradiance = p.sunIlluminance * sunT * max(end.mu_s, Real(0)) + p.groundAmbient;
    }
  }
  s.inscatter += p.sunIlluminance * (p.oneilRayleigh * rayleighPhase(nu) + p.oneilMieScattering * cornetteShanksPhase(p.mieG, nu)) * sum;
  if (!(seg.hitsGround || sunDiskReaches(p, nu))) s.transmittance = Real3(0);  // read for the ground and the disk only
  return s;
}

// ---------------------------------------------------------------------------------------
// AOAS dome -> earth mapping.
// The dome's centre is the planet's centre. The viewer's offset from it gives the apex
// (local up) direction; the viewer stands at R + viewerAltitude along it, whatever the
// dome's size. The view direction d = normalize(P_f - P_v) is shared by both spaces, so
// the colour along d does not depend on the dome's size or shape.

Real3 domeApex(IN(Real3) viewerDome, IN(Real3) domeCentre, IN(Real3) domeUp) {
  Real3 offset = viewerDome - domeCentre;
  Real len = length(offset);
  if (!(len > Real(0))) return domeUp;  // viewer exactly at the centre (or underflow)
  return offset / len;
}

Real3 domeViewDirection(IN(Real3) viewerDome, IN(Real3) fragmentDome, IN(Real3) apex) {
  Real3 v = fragmentDome - viewerDome;
  Real len = length(v);
  if (!(len > Real(0))) return apex;
  return v / len;
}

// ---------------------------------------------------------------------------------------
// Composition: tier + ground + sun disk.

// AOAS_TIER (GPU builds) compiles a single tier in; without it both are, and
// p.model chooses at run time.
SkySample skySample(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu) {
#if defined(AOAS_TIER) && AOAS_TIER == 0
  return oneilSky(p, h, mu, mu_s, nu);
#elif defined(AOAS_TIER) && AOAS_TIER == 1
  return integratedSky(p, h, mu, mu_s, nu);
#elif defined(AOAS_TIER) && AOAS_TIER == 2
  return lutSky(p, h, mu, mu_s, nu);
#else
  if (p.model == kModelIntegrated) return integratedSky(p, h, mu, mu_s, nu);
  if (p.model == kModelLut) return lutSky(p, h, mu, mu_s, nu);
  return oneilSky(p, h, mu, mu_s, nu);
#endif
}

// The sun's transmittance from altitude h with sun zenith cosine mu_s, as the tier in use
// computes it (0, or smoothly towards 0 for oneil, in the planet's shadow). The pattern
// layer lights its clouds with it.
Real3 tierSunTransmittance(IN(SkyParams) p, Real h, Real mu_s) {
#if defined(AOAS_TIER) && AOAS_TIER == 0
  return exp(-p.oneilExtinction * oneilDepthToSpace(p.atmosphereHeight, h, oneilDensity(p.atmosphereHeight, h), mu_s));
#elif defined(AOAS_TIER) && AOAS_TIER == 1
  return integratedSunTransmittance(p, h, mu_s);
#elif defined(AOAS_TIER) && AOAS_TIER == 2
  return lutSunTransmittance(p, h, mu_s);
#else
  if (p.model == kModelIntegrated) return integratedSunTransmittance(p, h, mu_s);
  if (p.model == kModelLut) return lutSunTransmittance(p, h, mu_s);
  return exp(-p.oneilExtinction * oneilDepthToSpace(p.atmosphereHeight, h, oneilDensity(p.atmosphereHeight, h), mu_s));
#endif
}

// For ground mode "horizon": the direction on the horizon (just above the dip) with the
// same azimuth as d. Straight down has no azimuth; any horizontal direction is as good.
Real3 horizonDirection(IN(Real3) d, IN(Real3) up, Real muHorizon) {
  Real3 horizontal = d - up * dot(d, up);
  Real len = length(horizontal);
  if (!(len > Real(1e-6))) {
    horizontal = cross(up, Real3(0, 0, 1));
    if (length(horizontal) < Real(1e-3)) horizontal = cross(up, Real3(1, 0, 0));
    len = length(horizontal);
  }
  Real muH = min(muHorizon + Real(1e-4), Real(1));
  return (horizontal / len) * safeSqrt(Real(1) - muH * muH) + up * muH;
}

// The earth-space radius of the planet a tier uses (O'Neil's is fixed by his fit).
Real tierPlanetRadius(IN(SkyParams) p) {
  return (p.model == kModelOneil) ? Real(40) * p.atmosphereHeight : p.planetRadius;
}

// What the viewer sees along d given the tier's sample s: the sky plus the sun disk, or
// the ground as the style asks. horizonInscatter (the sky just above the horizon at d's
// azimuth) is read only in ground mode "horizon". Linear HDR, never negative.
// The ground as the style's ground mode draws it, for a sample s that meets it.
Real3 groundRadiance(IN(SkyParams) p, IN(SkySample) s, IN(Real3) horizonInscatter) {
  if (groundModeOf(p) == kGroundLit) return s.inscatter + s.transmittance * p.groundColor * s.groundIrradiance / kPi;
  if (groundModeOf(p) == kGroundHorizon) return horizonInscatter;
  return p.groundColor * p.sunIlluminance / kPi;
}

Real3 composeRadiance(IN(SkyParams) p, IN(Real3) d, IN(SkySample) s, IN(Real3) horizonInscatter) {
  Real3 L;
  if (!s.hitsGround) L = s.inscatter + sunDisk(p, d, s.transmittance);
  else L = groundRadiance(p, s, horizonInscatter);
  return max(L, Real3(0));
}

// Radiance reaching the viewer from direction d (unit) with local up `up` (unit).
// skyRadiance, and the in-scattering along d from the viewer that it composed (the cloud
// layer's composite reads it rather than sampling the sky along d a second time).
Real3 skyRadianceAndInscatter(IN(SkyParams) p, IN(Real3) d, IN(Real3) up, OUT(Real3) inscatter) {
  Real h = max(p.viewerAltitude, Real(0));
  Real mu = clampCosine(dot(d, up));
  Real mu_s = clampCosine(dot(p.sunDirection, up));
  Real nu = clampCosine(dot(d, p.sunDirection));
  SkySample s = skySample(p, h, mu, mu_s, nu);
  inscatter = s.inscatter;
  Real3 horizonInscatter = Real3(0);
  if (s.hitsGround && groundModeOf(p) == kGroundHorizon) {
    Real3 dh = horizonDirection(d, up, horizonCosine(tierPlanetRadius(p), h));
    horizonInscatter = skySample(p, h, clampCosine(dot(dh, up)), mu_s, clampCosine(dot(dh, p.sunDirection))).inscatter;
  }
  return composeRadiance(p, d, s, horizonInscatter);
}

Real3 skyRadiance(IN(SkyParams) p, IN(Real3) d, IN(Real3) up) {
  Real3 inscatter = Real3(0);
  return skyRadianceAndInscatter(p, d, up, inscatter);
}

// ---------------------------------------------------------------------------------------
// The lut tier's view table (after Hillaire 2020's sky-view table): the phase-less sums
// (LutView) for one style, sun elevation and viewer altitude, indexed by the view's azimuth
// from the sun (the sky is symmetric about the sun's vertical plane) and its zenith angle,
// in two halves that meet at the horizon: the sky (rows 0 .. m-1, zenith to horizon) and
// the ground (rows m .. 2m-1, horizon to nadir), so that filtering never blends the two. The
// phase functions are applied per direction, so the sun's sharp Mie peak is exact and the
// table holds only smooth fields.
//  * Zenith angles are warped towards the horizon (Hillaire: c = 1 - sqrt(1 - theta/theta_h)
//    in the sky, sqrt((theta - theta_h) / (pi - theta_h)) below). Azimuths are not warped
//    (u = az / pi): Hillaire's sin(az / 2) crowds texels at the sun, whose peak the phase
//    functions carry here, and leaves 10-degree texels opposite it, where twilight has the
//    planet's shadow and the Belt of Venus (measured: 0.8 % -> 0.2 % RMS in the horizon band).
//  * Texel centres fall on both ends of every axis (the zenith, the horizon, the nadir; the
//    sun's azimuth and its opposite), so nothing is extrapolated and the zenith is one value.
//  * Each plane holds the logarithm of its values, filtered bilinearly: twilight's sky varies
//    by decades per degree inside the planet's shadow, where linear filtering of the values
//    is off by tens of percent and the logarithm's is exact for the exponential fall-off.
// A direction is then one filtered read of three planes instead of an integration. The host
// bakes it (CPU: sky_core/src/lut.cpp; GPU: view_table_bake.frag.glsl), sets p.viewTableWidth,
// and provides the texels: Real3 viewTableTexel(int plane, int x, int y), plane 3 the
// multiple-scattering sums (read only when multipleScatteringOn), plane 0 the
// Rayleigh sums, 1 the Mie sums, 2 the transmittance.
Real3 viewTableTexel(int plane, int x, int y);

// Each plane stores log(v + s): the logarithm where v >> s, linear where v << s (near the
// edge of the planet's shadow, where a single-scattered sky falls to exactly 0 and a
// logarithm would blend towards minus infinity). s is 1e-9 of the plane's natural scale (a
// zenith sum at noon: E beta H; 1 for the transmittance), far below what can be seen.
const Real kViewTableSoftness = Real(1e-9);
// The largest step in the logarithm of the Rayleigh plane between the texels a direction
// is filtered from; beyond it the direction is integrated (viewTableLookup). At 1 (a factor
// e) the Earth's band at -6 degrees was 2.1 % p99 off; at 0.8 (2.2x) 0.85 % (tests/test_lut.cpp).
const Real kViewTableMaxLogStep = Real(0.8);
Real3 viewTableSoftening(IN(SkyParams) p, int plane) {
  if (plane == 0) return kViewTableSoftness * p.sunIlluminance * p.rayleighScattering * p.rayleighScaleHeight;
  if (plane == 1) return kViewTableSoftness * p.sunIlluminance * p.mieScattering * p.mieScaleHeight;
  if (plane == 3) return kViewTableSoftness * p.sunIlluminance * p.rayleighScattering * p.rayleighScaleHeight;
  return Real3(kViewTableSoftness);
}
Real3 viewTableEncode(IN(SkyParams) p, int plane, IN(Real3) v) {
  return log(max(v + viewTableSoftening(p, plane), Real3(Real(1e-37))));
}
Real3 viewTableDecode(IN(SkyParams) p, int plane, IN(Real3) y) {
  return max(exp(y) - viewTableSoftening(p, plane), Real3(0));
}

// The table coordinates (u, c), both in [0, 1], of a direction: mu = cos(view zenith),
// cosAz = cos(azimuth from the sun), in the sky half or the ground half.
Real2 viewTableCoord(Real R, Real h, Real mu, Real cosAz, bool ground) {
  Real zenithHorizon = acos(clampCosine(horizonCosine(R, h)));  // the horizon's zenith angle, >= pi/2
  Real theta = acos(clampCosine(mu));
  Real c;
  if (!ground) c = Real(1) - sqrt(clamp(Real(1) - theta / zenithHorizon, Real(0), Real(1)));
  else c = sqrt(clamp((theta - zenithHorizon) / max(kPi - zenithHorizon, Real(1e-6)), Real(0), Real(1)));
  return Real2(acos(clampCosine(cosAz)) / kPi, c);
}

// The inverse: the (mu, cosAz) of table coordinates. The horizon itself is approached from
// its own side (a ray exactly along it would be neither).
Real2 viewTableRay(Real R, Real h, Real2 uc, bool ground) {
  Real zenithHorizon = acos(clampCosine(horizonCosine(R, h)));
  Real theta;
  if (!ground) {
    Real c = Real(1) - min(uc.y, Real(0.999));  // theta <= (1 - 1e-6) theta_h (float pi/2 is past it)
    theta = (Real(1) - c * c) * zenithHorizon;
  } else {
    Real c = max(uc.y, Real(1e-3));
    theta = zenithHorizon + c * c * (kPi - zenithHorizon);
  }
  return Real2(cos(theta), clampCosine(cos(uc.x * kPi)));
}

// The view-sun cosine of a view at zenith cosine mu and azimuth cosAz from a sun at mu_s.
Real viewSunCosine(Real mu, Real mu_s, Real cosAz) {
  return clampCosine(mu * mu_s + safeSqrt(Real(1) - mu * mu) * safeSqrt(Real(1) - mu_s * mu_s) * cosAz);
}

// The ray texel (x, y) stands for, the sun at the table's zenith cosine p.viewTableMuS: its
// zenith cosine mu and its cosine nu from the sun.
Real2 viewTableTexelRay(IN(SkyParams) p, int x, int y) {
  int m = p.viewTableHeight / 2;
  bool ground = y >= m;
  int row = ground ? y - m : y;
  Real2 uc = Real2(Real(x) / Real(max(p.viewTableWidth - 1, 1)), Real(row) / Real(max(m - 1, 1)));
  Real2 ray = viewTableRay(p.planetRadius, max(p.viewerAltitude, Real(0)), uc, ground);
  return Real2(ray.x, viewSunCosine(ray.x, p.viewTableMuS, ray.y));
}

// One texel of the bake, encoded: the sums along the ray it stands for.
LutView viewTableBakeTexel(IN(SkyParams) p, int x, int y) {
  Real h = max(p.viewerAltitude, Real(0));
  Real2 ray = viewTableTexelRay(p, x, y);
  LutView v = lutView(p, h, ray.x, p.viewTableMuS, ray.y);
  v.rayleigh = viewTableEncode(p, 0, v.rayleigh);
  v.mie = viewTableEncode(p, 1, v.mie);
  v.transmittance = viewTableEncode(p, 2, v.transmittance);
  v.multiple = viewTableEncode(p, 3, v.multiple);
  return v;
}

// (The four texels a direction is filtered from, and its weights: TableCell.)

// Where a direction falls in the table, in texels: x along the azimuth, y down the rows of
// its half (0 .. m - 1), and which half.
struct ViewTablePosition {
  Real x;
  Real y;
  bool ground;
};

ViewTablePosition viewTablePosition(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu) {
  Real den = safeSqrt(Real(1) - mu * mu) * safeSqrt(Real(1) - mu_s * mu_s);
  Real cosAz = (den > Real(1e-12)) ? clamp((nu - mu * mu_s) / den, Real(-1), Real(1)) : Real(1);
  ViewTablePosition at;
  at.ground = groundInView() && rayHitsGround(p.planetRadius, h, mu);  // as the sample's hitsGround
  Real2 uc = viewTableCoord(p.planetRadius, h, mu, cosAz, at.ground);
  at.x = uc.x * Real(p.viewTableWidth - 1);
  at.y = uc.y * Real(p.viewTableHeight / 2 - 1);
  return at;
}

TableCell viewTableCell(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu) {
  ViewTablePosition at = viewTablePosition(p, h, mu, mu_s, nu);
  int w = p.viewTableWidth;
  int m = p.viewTableHeight / 2;
  TableCell c;
  c.x0 = clamp(int(floor(at.x)), 0, w - 1);
  int r0 = clamp(int(floor(at.y)), 0, m - 1);
  c.x1 = min(c.x0 + 1, w - 1);
  int r1 = min(r0 + 1, m - 1);
  c.ax = clamp(at.x - Real(c.x0), Real(0), Real(1));
  c.ay = clamp(at.y - Real(r0), Real(0), Real(1));
  c.y0 = at.ground ? r0 + m : r0;
  c.y1 = at.ground ? r1 + m : r1;
  return c;
}

// One plane's four texels of a cell, as stored (encoded).
struct ViewTableQuad {
  Real3 t00;
  Real3 t10;
  Real3 t01;
  Real3 t11;
};

ViewTableQuad viewTableQuad(int plane, IN(TableCell) c) {
  ViewTableQuad q;
  q.t00 = viewTableTexel(plane, c.x0, c.y0);
  q.t10 = viewTableTexel(plane, c.x1, c.y0);
  q.t01 = viewTableTexel(plane, c.x0, c.y1);
  q.t11 = viewTableTexel(plane, c.x1, c.y1);
  return q;
}

// A plane's value at the cell's weights, decoded.
Real3 viewTableBlend(IN(SkyParams) p, int plane, IN(TableCell) c, IN(ViewTableQuad) q) {
  return viewTableDecode(p, plane, mix(mix(q.t00, q.t10, c.ax), mix(q.t01, q.t11, c.ax), c.ay));
}

// The filtered read (the table's sun assumed), the Rayleigh plane's texels already read.
LutView viewTableFiltered(IN(SkyParams) p, IN(TableCell) c, IN(ViewTableQuad) rayleigh) {
  LutView v;
  v.rayleigh = viewTableBlend(p, 0, c, rayleigh);
  v.mie = viewTableBlend(p, 1, c, viewTableQuad(1, c));
  v.transmittance = viewTableBlend(p, 2, c, viewTableQuad(2, c));
  v.multiple = multipleScatteringOn(p) ? viewTableBlend(p, 3, c, viewTableQuad(3, c)) : Real3(0);
  return v;
}

// Whether the sky changes by more than a factor exp(kViewTableMaxLogStep) between the Rayleigh
// plane's texels of a cell: the edge of the planet's shadow in twilight, where a
// single-scattered sky falls to 0 along a line no texel grid follows and filtering is not
// exact enough.
bool viewTableSteep(IN(ViewTableQuad) q) {
  Real3 hi = max(max(q.t00, q.t10), max(q.t01, q.t11));
  Real3 lo = min(min(q.t00, q.t10), min(q.t01, q.t11));
  return max(hi.x - lo.x, max(hi.y - lo.y, hi.z - lo.z)) > kViewTableMaxLogStep;
}

// A texel of the table as the bake stored it, decoded.
LutView viewTableDecodedTexel(IN(SkyParams) p, int x, int y) {
  LutView v;
  v.rayleigh = viewTableDecode(p, 0, viewTableTexel(0, x, y));
  v.mie = viewTableDecode(p, 1, viewTableTexel(1, x, y));
  v.transmittance = viewTableDecode(p, 2, viewTableTexel(2, x, y));
  v.multiple = multipleScatteringOn(p) ? viewTableDecode(p, 3, viewTableTexel(3, x, y)) : Real3(0);
  return v;
}

// The preview table (GPU previews, AOAS_VIEW_TABLE 2; baked per edit from the view table by
// preview_table.frag.glsl): per texel of the view table, what a preview pixel needs, so that a
// pixel is two filtered reads instead of four plus the phase functions, the ground and the
// transmittance table (llvmpipe: a filtered read of a 1280 x 720 frame costs ~4 ms).
//  * rayleigh: in the sky half, the Rayleigh sums with their phase plus multiple scattering;
//    in the ground half, the whole ground as the style's ground mode draws it;
//  * mie: in the sky half, the Mie sums (a pixel applies their phase: its forward peak can be
//    sharper than the table); in the ground half those of the horizon above it in ground mode
//    "horizon", else 0. Where the table is fine enough for the
//    style's peak (AOAS_PREVIEW_MIE_IN_TABLE, the host's previewTableCarriesMiePhase), the Mie
//    sums go into the first plane through their phase and a pixel reads only that one.
// Both are encoded as the view table's planes 0 and 1.
LutView previewTableTexel(IN(SkyParams) p, int x, int y) {
  int m = p.viewTableHeight / 2;
  Real h = max(p.viewerAltitude, Real(0));
  Real mu_s = p.viewTableMuS;
  Real2 ray = viewTableTexelRay(p, x, y);
  LutView v = viewTableDecodedTexel(p, x, y);
  LutView t;
  t.transmittance = Real3(1);
  t.multiple = Real3(0);
  if (y < m) {
#if defined(AOAS_PREVIEW_MIE_IN_TABLE) && AOAS_PREVIEW_MIE_IN_TABLE
    t.rayleigh = v.rayleigh * rayleighPhase(ray.y) + v.mie * cornetteShanksPhase(p.mieG, ray.y) + v.multiple;
    t.mie = Real3(0);
#else
    t.rayleigh = v.rayleigh * rayleighPhase(ray.y) + v.multiple;
    t.mie = v.mie;
#endif
  } else {
    SkySample s = lutSample(p, v, h, ray.x, mu_s, ray.y);
    Real3 horizon = Real3(0);
    t.mie = Real3(0);
    if (groundModeOf(p) == kGroundHorizon) {  // the sky's last row, at the horizon
      Real2 hr = viewTableTexelRay(p, x, m - 1);
      LutView hv = viewTableDecodedTexel(p, x, m - 1);
#if defined(AOAS_PREVIEW_MIE_IN_TABLE) && AOAS_PREVIEW_MIE_IN_TABLE
      horizon = lutSample(p, hv, h, hr.x, mu_s, hr.y).inscatter;
#else
      horizon = hv.rayleigh * rayleighPhase(hr.y) + hv.multiple;  // the pixel adds the Mie sums' phase
      t.mie = hv.mie;
#endif
    }
    t.rayleigh = max(groundRadiance(p, s, horizon), Real3(0));
  }
  t.rayleigh = viewTableEncode(p, 0, t.rayleigh);
  t.mie = viewTableEncode(p, 1, t.mie);
  return t;
}

// Texture coordinates of a direction's position in the table (for the texture unit's filter).
Real2 viewTableFilterUv(IN(SkyParams) p, IN(ViewTablePosition) at) {
  Real row = at.ground ? at.y + Real(p.viewTableHeight / 2) : at.y;
  return Real2((at.x + Real(0.5)) / Real(p.viewTableWidth), (row + Real(0.5)) / Real(p.viewTableHeight));
}

#if defined(AOAS_VIEW_TABLE) && AOAS_VIEW_TABLE == 2
// Interactive previews (GPU only) filter in the texture unit: one filtered fetch per plane at
// texture coordinates uv (the host sets the planes' filter to linear). A texel centre falls on
// every row end, so the filter never blends the sky half with the ground half.
Real3 viewTableFilteredTexel(int plane, Real2 uv);
Real3 previewTableFilteredTexel(int plane, Real2 uv);

LutView viewTableLookup(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu) {
  Real2 uv = viewTableFilterUv(p, viewTablePosition(p, h, mu, mu_s, nu));
  LutView v;
  v.rayleigh = viewTableDecode(p, 0, viewTableFilteredTexel(0, uv));
  v.mie = viewTableDecode(p, 1, viewTableFilteredTexel(1, uv));
  v.transmittance = viewTableDecode(p, 2, viewTableFilteredTexel(2, uv));
  v.multiple = multipleScatteringOn(p) ? viewTableDecode(p, 3, viewTableFilteredTexel(3, uv)) : Real3(0);
  return v;
}

// sunDisk for previews, without its inverse sine (a software rasteriser runs every line of a
// shader for every pixel, so sunDisk's early out saves nothing there): the angle from the chord c,
// 2 asin(c / 2) = c + c^3 / 24 + 3 c^5 / 640 + ..., to 1e-4 up to 30 degrees from the sun.
Real3 previewSunDisk(IN(SkyParams) p, IN(Real3) viewDir, IN(Real3) transmittance) {
  Real alpha = max(p.sunAngularRadius, Real(1e-9));
  Real chord = length(viewDir - p.sunDirection);
  Real c2 = chord * chord;
  Real theta = chord * (Real(1) + c2 * (Real(1) / Real(24) + c2 * Real(3.0 / 640.0)));
  Real edge = Real(0.05) * alpha;
  Real coverage = Real(1) - smoothstep(alpha - edge, alpha + edge, theta);
  Real x = min(theta / alpha, Real(1));
  Real limb = Real(1) - p.sunLimbDarkening * (Real(1) - safeSqrt(Real(1) - x * x));
  return (p.sunAngularRadius > Real(0) ? coverage * limb : Real(0)) * p.sunDiskRadiance * transmittance;
}

// What a preview pixel shows along d (clear skies; up: the viewer's apex), from the preview
// table: the sky's light, the Mie sums through their phase, the sun disk (left out by
// AOAS_SUN_DISK 0: the host draws the disk's few pixels in a second pass). The disk's
// transmittance is the host's along the ray to the sun's centre, sunT, varying across the disk
// with the view's zenith cosine at the rate sunTSlope (d T / d mu; sunset reddens its lower
// limb): a preview reads no transmittance per pixel.
Real3 previewRadiance(IN(SkyParams) p, IN(Real3) d, IN(Real3) up, IN(Real3) sunT, IN(Real3) sunTSlope) {
  Real h = max(p.viewerAltitude, Real(0));
  Real mu = clampCosine(dot(d, up));
  Real mu_s = clampCosine(dot(p.sunDirection, up));
  Real nu = clampCosine(dot(d, p.sunDirection));
  ViewTablePosition at = viewTablePosition(p, h, mu, mu_s, nu);
  Real2 uv = viewTableFilterUv(p, at);
  Real3 L = viewTableDecode(p, 0, previewTableFilteredTexel(0, uv));
#if AOAS_ENABLE_MIE && !(defined(AOAS_PREVIEW_MIE_IN_TABLE) && AOAS_PREVIEW_MIE_IN_TABLE)
  // Below the horizon in ground mode "horizon" the Mie sums are the horizon's, seen at its angle.
  Real nuMie = nu;
  if (at.ground && groundModeOf(p) == kGroundHorizon)
    nuMie = clampCosine(dot(horizonDirection(d, up, horizonCosine(p.planetRadius, h)), p.sunDirection));
  L += viewTableDecode(p, 1, previewTableFilteredTexel(1, uv)) * cornetteShanksPhase(p.mieG, nuMie);
#endif
#if !defined(AOAS_SUN_DISK) || AOAS_SUN_DISK
  if (!at.ground) L += previewSunDisk(p, d, max(sunT + sunTSlope * (mu - mu_s), Real3(0)));
#endif
  return max(L, Real3(0));
}
#else
// The table's sums for a view ray (h is the viewer's altitude the table was baked for):
// bilinear in the logarithm within the half (sky or ground) the ray is in; integrated where
// the table is steep, or for a sun elevation other than the table's (a dome whose apex is not
// the style's up). One call of lutView for all of them: a GPU compiler inlines each call.
// AOAS_VIEW_TABLE 3 (GPU exports, first pass) discards those directions instead: a second
// pass integrates just them (a software rasteriser runs every line of a shader, taken or not,
// so the integration is kept out of the pass that draws the rest).
LutView viewTableLookup(IN(SkyParams) p, Real h, Real mu, Real mu_s, Real nu) {
  TableCell c = viewTableCell(p, h, mu, mu_s, nu);
  ViewTableQuad rayleigh = viewTableQuad(0, c);
  bool exact = abs(mu_s - p.viewTableMuS) <= Real(1e-5) && !viewTableSteep(rayleigh);
#if defined(AOAS_VIEW_TABLE) && AOAS_VIEW_TABLE == 3
  if (!exact) discard;
  return viewTableFiltered(p, c, rayleigh);
#else
  if (exact) return viewTableFiltered(p, c, rayleigh);
  return lutView(p, h, mu, mu_s, nu);
#endif
}
#endif

#endif  // AOAS_SKY_MODEL_GLSL
