// The AOAS pattern layer (seed 002, "Aesthetic principles: pattern"), written once in the
// GLSL/C++ subset of sky_model.glsl: ambiguity (the view direction perturbed within a
// neighbourhood) and clouds (improved Perlin fBm for their complexity, artist shapes from
// points and splines, lit by the tier's sun transmittance). Needs sky_types.glsl,
// sky_model.glsl and pattern_types.glsl before it; compiled for the CPU in
// sky_core/src/pattern_float.cpp and pattern_double.cpp.
//
// Everything here is a function of the view direction in the style frame and of the
// parameters only, never of pixels: the preview, every cube face, every export size and
// every backend see the same pattern, and there are no seams (the noise is evaluated on
// the direction in 3-D, so there is no pole and no wrap-around either).
//
// GPU builds may compile either feature out with AOAS_ENABLE_AMBIGUITY 0 or
// AOAS_ENABLE_CLOUDS 0; the CPU compiles both in and skips them at run time.

#ifndef AOAS_PATTERN_GLSL
#define AOAS_PATTERN_GLSL

#ifndef AOAS_ENABLE_AMBIGUITY
#define AOAS_ENABLE_AMBIGUITY 1
#endif
#ifndef AOAS_ENABLE_CLOUDS
#define AOAS_ENABLE_CLOUDS 1
#endif

// ---------------------------------------------------------------------------------------
// Hashing and improved Perlin noise

// PCG-RXS-M-XS 32-bit hash (Jarzynski & Olano 2020, "Hash Functions for GPU Rendering").
// Unsigned arithmetic wraps in GLSL and in C++, so both compute the same bits.
Uint pcgHash(Uint v) {
  Uint state = v * 747796405u + 2891336453u;
  Uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

// Perlin 2002's quintic fade 6t^5 - 15t^4 + 10t^3 (C2 across cell faces).
Real perlinFade(Real t) { return t * t * t * (t * (t * Real(6) - Real(15)) + Real(10)); }

// Perlin 2002's gradient: dot((x, y, z), g) for one of the 12 cube-edge directions
// (1,1,0), (-1,1,0), ... chosen by the low 4 bits of the hash (16 cases, 4 repeated).
// The signs are applied as factors +-1 (exact) rather than branches: the hash bits are
// random, so branches would be mispredicted on the CPU half of the time.
Real perlinGradient(Uint hash, Real x, Real y, Real z) {
  int h = int(hash & 15u);
  Real u = (h < 8) ? x : y;
  Real v = (h < 4) ? y : ((h == 12 || h == 14) ? x : z);
  return u * Real(1 - 2 * (h & 1)) + v * Real(1 - (h & 2));
}

// The hashes' lattice index of cell c: c itself, or c wrapped into [0, period) for a tiled field
// (period a power of two; 0: untiled). Uint(c + bias) + 1u is latticeIndex(c + 1, 0) bit for bit.
Uint latticeIndex(int c, int period) { return Uint(((period > 0) ? (c & (period - 1)) : c) + kLatticeBias); }

// Improved Perlin noise (Perlin 2002) in 3-D, range about [-1, 1], 0 at lattice points.
// Perlin's 256-entry permutation table is replaced by a hash of the lattice coordinates
// and the seed (a C++ aggregate cannot be written as a GLSL array constructor, and a hash
// has no period): hash(x + hash(y + hash(z + seed))), the way the table is indexed. With a
// period (> 0, a power of two) the lattice wraps: the noise repeats every `period` cells.
Real improvedPerlinNoiseTiled(IN(Real3) x, Uint seed, int period) {
  Real3 cell = floor(x);
  Real3 f = x - cell;
  int cx = int(cell.x);
  int cy = int(cell.y);
  int cz = int(cell.z);
  Uint x0 = latticeIndex(cx, period);
  Uint x1 = latticeIndex(cx + 1, period);
  Uint y0 = latticeIndex(cy, period);
  Uint y1 = latticeIndex(cy + 1, period);
  Uint hz0 = pcgHash(latticeIndex(cz, period) + seed);
  Uint hz1 = pcgHash(latticeIndex(cz + 1, period) + seed);
  Uint h00 = pcgHash(y0 + hz0);
  Uint h10 = pcgHash(y1 + hz0);
  Uint h01 = pcgHash(y0 + hz1);
  Uint h11 = pcgHash(y1 + hz1);
  Real g000 = perlinGradient(pcgHash(x0 + h00), f.x, f.y, f.z);
  Real g100 = perlinGradient(pcgHash(x1 + h00), f.x - Real(1), f.y, f.z);
  Real g010 = perlinGradient(pcgHash(x0 + h10), f.x, f.y - Real(1), f.z);
  Real g110 = perlinGradient(pcgHash(x1 + h10), f.x - Real(1), f.y - Real(1), f.z);
  Real g001 = perlinGradient(pcgHash(x0 + h01), f.x, f.y, f.z - Real(1));
  Real g101 = perlinGradient(pcgHash(x1 + h01), f.x - Real(1), f.y, f.z - Real(1));
  Real g011 = perlinGradient(pcgHash(x0 + h11), f.x, f.y - Real(1), f.z - Real(1));
  Real g111 = perlinGradient(pcgHash(x1 + h11), f.x - Real(1), f.y - Real(1), f.z - Real(1));
  Real u = perlinFade(f.x);
  Real v = perlinFade(f.y);
  Real w = perlinFade(f.z);
  return mix(mix(mix(g000, g100, u), mix(g010, g110, u), v),
             mix(mix(g001, g101, u), mix(g011, g111, u), v), w);
}
Real improvedPerlinNoise(IN(Real3) x, Uint seed) { return improvedPerlinNoiseTiled(x, seed, 0); }

// Fractional Brownian motion: octaves of improved Perlin noise, each at twice the
// frequency and half the amplitude of the previous one, with its own seed and a shift
// that keeps the octaves' lattice points apart. Divided by the sum's standard deviation
// (sigma sqrt(sum a_k^2)), so the result is close to a unit normal variable for any
// octave count: coverage means the same fraction of sky at every complexity.
// With a period (> 0) the sum repeats every `period` cells of x (octave k's lattice wraps every
// period x 2^k of its own cells).
Real fbmNoiseTiled(IN(Real3) x, int octaves, Uint seed, int period) {
  Real sum = Real(0);
  Real amplitude = Real(1);
  Real sumSquares = Real(0);
  Real3 p = x;
  int count = clamp(octaves, 1, kMaxCloudOctaves);
  for (int octave = 0; octave < count; ++octave) {
    Real shift = Real(octave) * Real(0.37);
    sum += amplitude * improvedPerlinNoiseTiled(p + Real3(shift, Real(2) * shift, Real(3) * shift),
                                                pcgHash(seed + Uint(octave)), period << octave);
    sumSquares += amplitude * amplitude;
    amplitude *= Real(0.5);
    p = p * Real(2);
  }
  return sum / (sqrt(max(sumSquares, Real(1))) * kPerlinNoiseStdDev);
}
Real fbmNoise(IN(Real3) x, int octaves, Uint seed) { return fbmNoiseTiled(x, octaves, seed, 0); }

// Maps a roughly unit-normal value to (0, 1), roughly uniformly: the logistic
// approximation of the normal CDF, 1 / (1 + exp(-1.702 z)) (error < 0.01).
Real uniformizeNoise(Real z) { return Real(1) / (Real(1) + exp(Real(-1.702) * z)); }

// ---------------------------------------------------------------------------------------
// Ambiguity: the colour along d is the unperturbed sky colour along d', a direction within
// ambiguityRadius of d. The offset comes from a smooth 3-D vector field of improved Perlin
// noise with cells of one grain (so the look is set in degrees, not pixels): its part
// tangent to the sphere at d gives the direction of the step, its length the step's
// fraction of the radius. The three components sample the noise at shifted points so that
// they do not all vanish on the lattice. The angle is at most the radius by construction.
// Only the atmosphere is perturbed: the sun disk and the clouds are drawn at d itself, so
// the disk is not smeared and cloud shapes keep their outline.

Real3 ambiguousDirection(IN(PatternParams) q, IN(Real3) d) {
  if (!(q.ambiguityRadius > Real(0))) return d;
  Real3 x = d * q.ambiguityFrequency;
  Real3 field = Real3(improvedPerlinNoise(x, pcgHash(q.ambiguitySeed)),
                      improvedPerlinNoise(x + Real3(Real(0.5), Real(0.5), Real(0.5)), pcgHash(q.ambiguitySeed + 1u)),
                      improvedPerlinNoise(x + Real3(Real(0.25), Real(0.75), Real(0.5)), pcgHash(q.ambiguitySeed + 2u)));
  Real3 tangent = field - d * dot(field, d);
  Real len = length(tangent);
  if (!(len > Real(0))) return d;
  Real angle = q.ambiguityRadius * min(len / kAmbiguityFullOffset, Real(1));
  return normalize(d * cos(angle) + tangent * (sin(angle) / len));
}

// ---------------------------------------------------------------------------------------
// Cloud shapes: blobs at points, strokes along tessellated splines, filled closed splines.
// Distances are angles on the sphere, computed from chords (|a - b| = 2 sin(theta/2)),
// which keep their precision for small angles where acos(dot) does not.

Real angleFromChord(Real chord) { return Real(2) * asin(min(chord * Real(0.5), Real(1))); }

// Smooth falloff: 1 at x = 0, 0 from x = 1 on, flat at both ends.
Real cloudFalloff(Real x) { return Real(1) - smoothstep(Real(0), Real(1), x); }

// Squared chord from d to the nearest point of the minor great arc from a to b.
// abNormal = cross(a, b); inverseSine = 1 / |abNormal| (0 for a degenerate arc: only the
// end points count). The nearest point is inside the arc when d's projection onto the
// arc's plane lies between a and b: (a x d).(a x b) >= 0 and (d x b).(a x b) >= 0, i.e.
// d.b - (a.b)(d.a) >= 0 and d.a - (a.b)(d.b) >= 0. Its distance is then asin(|d.n|), with
// chord^2 = 2 s^2 / (1 + sqrt(1 - s^2)) for s = |d.n| (2 - 2 cos, without cancellation).
Real chordSquaredToArc(IN(Real3) d, IN(Real3) a, IN(Real3) b, IN(Real3) abNormal, Real inverseSine) {
  Real3 toA = d - a;
  Real3 toB = d - b;
  Real nearest = min(dot(toA, toA), dot(toB, toB));
  if (inverseSine > Real(0)) {
    Real da = dot(d, a);
    Real db = dot(d, b);
    Real ab = dot(a, b);
    if (db - ab * da >= Real(0) && da - ab * db >= Real(0)) {
      Real s = min(abs(dot(d, abNormal)) * inverseSine, Real(1));
      nearest = min(nearest, Real(2) * s * s / (Real(1) + sqrt(Real(1) - s * s)));
    }
  }
  return nearest;
}

// Does the minor great arc a -> b cross the minor arc d -> m? Each arc's end points must
// lie on opposite sides of the other's plane (half-open: "> 0" against "<= 0", so a
// vertex exactly on the arc is counted for one of its two segments), and the two planes'
// crossing points found on each arc must be the same point, not antipodes. dmNormal =
// cross(d, m), abNormal = cross(a, b).
bool arcsCross(IN(Real3) d, IN(Real3) m, IN(Real3) dmNormal, IN(Real3) a, IN(Real3) b, IN(Real3) abNormal) {
  Real sa = dot(dmNormal, a);
  Real sb = dot(dmNormal, b);
  if ((sa > Real(0)) == (sb > Real(0))) return false;
  Real sd = dot(abNormal, d);
  Real sm = dot(abNormal, m);
  if ((sd > Real(0)) == (sm > Real(0))) return false;
  Real3 onAB = a * abs(sb) + b * abs(sa);  // where a -> b meets the plane of d, m
  Real3 onDM = d * abs(sm) + m * abs(sd);  // where d -> m meets the plane of a, b
  return dot(onAB, onDM) > Real(0);
}

// Strongest blob at d: strength * falloff(angle / radius), blobs combined by max so each
// one's peak stays at its point.
Real cloudBlobMask(IN(PatternParams) q, IN(Real3) d) {
  Real mask = Real(0);
  for (int i = 0; i < q.cloudBlobCount; ++i) {
    Real4 blob = q.cloudBlobs[i];
    Real angle = angleFromChord(length(d - Real3(blob)));
    mask = max(mask, q.cloudBlobStrengths[i / 4][i % 4] * cloudFalloff(angle / blob.w));
  }
  return mask;
}

// Strongest spline at d. A stroke falls off over its half width from the polyline; a
// filled spline is 1 inside and falls off the same way outside. Inside is decided by the
// parity of crossings between the polyline and the arc from d to the spline's reference
// direction, whose side the host determined (even-odd rule: a self-intersecting loop
// alternates, and stays finite). Directions outside the spline's bounding cone skip it.
Real cloudSplineMask(IN(PatternParams) q, IN(Real3) d) {
  Real mask = Real(0);
  for (int s = 0; s < q.cloudSplineCount; ++s) {
    Real4 bound = q.cloudSplineBounds[s];
    if (dot(d, Real3(bound)) < bound.w) continue;
    Real4 span = q.cloudSplineSpans[s];
    int first = int(span.x);
    int last = first + int(span.y) - 1;
    Real4 fill = q.cloudSplineFill[s];
    int fillMode = int(fill.w);
    Real3 reference = Real3(fill);
    Real3 dmNormal = cross(d, reference);
    bool inside = (fillMode == kCloudFillReferenceInside);
    Real nearest = Real(4);
    for (int i = first; i < last; ++i) {
      Real4 va = q.cloudVertices[i];
      Real3 a = Real3(va);
      Real3 b = Real3(q.cloudVertices[i + 1]);
      Real3 abNormal = cross(a, b);
      nearest = min(nearest, chordSquaredToArc(d, a, b, abNormal, va.w));
      if (fillMode != kCloudFillNone && arcsCross(d, reference, dmNormal, a, b, abNormal)) inside = !inside;
    }
    Real value = (fillMode != kCloudFillNone && inside) ? Real(1) : cloudFalloff(angleFromChord(sqrt(nearest)) / span.z);
    mask = max(mask, span.w * value);
  }
  return mask;
}

// The artist shapes at d (0 = none), in units of cloud density.
Real cloudShapeMask(IN(PatternParams) q, IN(Real3) d) {
  return max(cloudBlobMask(q, d), cloudSplineMask(q, d));
}

// ---------------------------------------------------------------------------------------
// Cloud density: the noise layer and the shapes.

// The cloud noise at d, roughly uniform in (0, 1): fBm with `complexity` octaves whose
// first octave has cells of scaleDeg.
Real cloudNoiseField(IN(PatternParams) q, IN(Real3) d) {
  return uniformizeNoise(fbmNoise(d * q.cloudFrequency, q.cloudOctaves, q.cloudSeed));
}

// The noise layer's density for a noise value u: clouds where u is in the top `coverage`
// of its range (so coverage is the fraction of sky with any cloud), each rising smoothly
// from 0 at its edge to 1 over the first cloudEdgeWidth of its range.
Real cloudCoverageMask(IN(PatternParams) q, Real u) {
  if (!(q.cloudCoverage > Real(0))) return Real(0);
  Real depth = (u - (Real(1) - q.cloudCoverage)) / q.cloudCoverage;
  return smoothstep(Real(0), q.cloudEdgeWidth, depth);
}

// Density of the cloud at d, before the horizon fade: the noise layer united (max) with
// the shapes, which keep their outline but take the noise's texture: mask * mix(1, u, k).
Real cloudDensity(IN(PatternParams) q, IN(Real3) d) {
  Real shapes = cloudShapeMask(q, d);
  if (!(q.cloudCoverage > Real(0)) && !(shapes > Real(0))) return Real(0);
  Real u = cloudNoiseField(q, d);
  return max(cloudCoverageMask(q, u), shapes * mix(Real(1), u, kCloudShapeNoiseDetail));
}

// ---------------------------------------------------------------------------------------
// Cloud lighting: a thin slab of optical depth tau = cloudOpticalDepth * density, lit by
// the sun through the atmosphere and by the sky, seen from below.

// Two-lobe Henyey-Greenstein (Frostbite, seed 000): the forward lobe makes silver linings.
Real cloudPhase(Real nu) {
  return mix(henyeyGreensteinPhase(kCloudForwardG, nu), henyeyGreensteinPhase(kCloudBackwardG, nu), kCloudBackwardWeight);
}

// Sunset clouds turn orange because the sunlight that reaches them does: the tier's own sun
// transmittance (sky_model.glsl).
Real3 cloudSunTransmittance(IN(SkyParams) p, Real h, Real mu_s) { return tierSunTransmittance(p, h, mu_s); }

// The cloud layer along d (unit, style frame) with local up `up`: none below the horizon,
// fading out over its lowest 5 degrees (where real layers thin into haze). The layer is
// painted on the dome and lit as a slab kCloudLayerHeightKm above the viewer, at the
// point where the view ray meets that altitude (so the sun's elevation there is used).
// Per unit of opacity alpha = 1 - e^-tau, the slab sends towards the viewer:
//  * sunlight scattered once: E T_sun P(nu) tau e^-tau / alpha (the exact single
//    scattering of a slab seen in transmission, normal incidence; -> E T_sun P as tau -> 0),
//  * sunlight scattered many times: the two-stream diffuse transmittance minus the direct
//    and single-scattered parts, spread as a Lambertian emitter (/ pi),
//  * skylight, as bright as the zenith everywhere (groundAmbient / pi), diffusely
//    transmitted: denser clouds have darker bases.
CloudLayer cloudLayer(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up) {
  CloudLayer c;
  c.alpha = Real(0);
  c.radiance = Real3(0);
  if (q.cloudsEnabled == 0) return c;
  Real mu = dot(d, up);
  if (!(mu > Real(0))) return c;
  Real tau = q.cloudOpticalDepth * cloudDensity(q, d) * smoothstep(Real(0), kCloudHorizonFadeMu, mu);
  if (!(tau > Real(0))) return c;
  Real direct = exp(-tau);
  c.alpha = Real(1) - direct;
  // tau e^-tau / (1 - e^-tau), by its series where 1 - e^-tau loses its digits.
  Real singleScattered = (tau > Real(1e-3)) ? tau * direct / c.alpha : Real(1) - Real(0.5) * tau;
  Real twoStream = Real(1) / (Real(1) + kCloudTwoStreamSlope * tau);
  Real invAlpha = Real(1) / max(c.alpha, Real(1e-30));
  Real diffuseSun = max(twoStream - direct - tau * direct, Real(0)) * invAlpha;
  Real diffuseSky = max(twoStream - direct, Real(0)) * invAlpha;

  Real R = tierPlanetRadius(p);
  Real h = max(p.viewerAltitude, Real(0));
  Real hCloud = h + kCloudLayerHeightKm;
  Real mu_s = clamp(dot(p.sunDirection, up), Real(-1), Real(1));
  Real nu = clamp(dot(d, p.sunDirection), Real(-1), Real(1));
  Real tCloud = max(sphereExitDistance((R + h) * mu, (h - hCloud) * (Real(2) * R + h + hCloud)), Real(0));
  Real mu_s_cloud = cosineAlongRay(R, h, mu, mu_s, nu, tCloud);
  Real3 sunlight = p.sunIlluminance * cloudSunTransmittance(p, hCloud, mu_s_cloud);
  // Self-shadowing (kCloudShadowStep): one more density sample, towards the sun along the
  // sphere, attenuates the sunlight that reaches this part of the cloud.
  Real3 towardSun = p.sunDirection - d * nu;
  Real towardSunLength = length(towardSun);
  if (towardSunLength > Real(1e-6)) {
    Real3 dShadow = normalize(d + towardSun * (kCloudShadowStep / (q.cloudFrequency * towardSunLength)));
    Real tauShadow = q.cloudOpticalDepth * cloudDensity(q, dShadow);
    sunlight *= exp(-kCloudShadowStrength * tauShadow);
  }
  Real3 skylight = p.groundAmbient / kPi;
  c.radiance = Real3(q.cloudTint) * (sunlight * (cloudPhase(nu) * singleScattered + diffuseSun / kPi) + skylight * diffuseSky);
  return c;
}

// The cloud over what lies behind it (sky, sun disk, ground), in linear HDR.
Real3 compositeCloudLayer(IN(Real3) behind, IN(CloudLayer) c) {
  return behind * (Real(1) - c.alpha) + c.radiance * c.alpha;
}

// ---------------------------------------------------------------------------------------
// The cloud layer with perspective (projection "layer", Frostbite 2016 / Schneider 2015, seed
// 000): clouds fill a spherical shell [base, base + thickness] above the ground, so they
// foreshorten towards the horizon, thin into it and, for a viewer above the base, lie below the
// horizon. The density is a function of the position (km, with the ground point below the viewer
// as the origin), never of the pixel; the artist's shapes keep their directions: each fills the
// part of the layer that the viewer sees in its outline.

#ifndef AOAS_CLOUD_LAYER
#define AOAS_CLOUD_LAYER 1
#endif

// Worley (cellular) noise, F1: the distance from x to the nearest of one feature point per unit
// lattice cell, in [0, ~1]. Each cell is hashed like the Perlin lattice, hash(x + hash(y +
// hash(z + seed))), the inner hashes shared along the 3 x 3 x 3 neighbourhood's rows; the
// feature's offset in its cell is three bit fields of that one hash (11, 11 and 10 bits).
// With a period (> 0) the cells wrap: the noise repeats every `period` cells.
Real worleyNoiseTiled(IN(Real3) x, Uint seed, int period) {
  Real3 cell = floor(x);
  int cx = int(cell.x);
  int cy = int(cell.y);
  int cz = int(cell.z);
  Real3 f = x - cell;
  Real nearest = Real(8);
  for (int k = -1; k <= 1; ++k) {
    Uint hz = pcgHash(latticeIndex(cz + k, period) + seed);
    for (int j = -1; j <= 1; ++j) {
      Uint hyz = pcgHash(latticeIndex(cy + j, period) + hz);
      for (int i = -1; i <= 1; ++i) {
        Uint hash = pcgHash(latticeIndex(cx + i, period) + hyz);
        Real3 feature = Real3(Real(i) + Real(hash & 2047u) * Real(1.0 / 2048.0),
                              Real(j) + Real((hash >> 11u) & 2047u) * Real(1.0 / 2048.0),
                              Real(k) + Real(hash >> 22u) * Real(1.0 / 1024.0));
        Real3 dd = f - feature;
        nearest = min(nearest, dot(dd, dd));
      }
    }
  }
  return sqrt(nearest);
}
Real worleyNoise(IN(Real3) x, Uint seed) { return worleyNoiseTiled(x, seed, 0); }

// The altitude of x (km from the ground point below the viewer, +Y up there) over a planet of
// radius R, rx = |x + (0, R, 0)| its distance from the centre, without subtracting two
// planet-sized numbers: a 10 m layer stays resolved in float.
Real cloudAltitude(IN(Real3) x, Real R, Real rx) { return (dot(x, x) + Real(2) * R * x.y) / (rx + R); }

Real remapRange(Real v, Real lo, Real hi, Real newLo, Real newHi) {
  return newLo + (v - lo) / max(hi - lo, Real(1e-6)) * (newHi - newLo);
}

// The layer's noise at position x (km) in two parts (Schneider 2015). The body: the first
// kCloudShapeOctaves octaves, roughly uniform in (0, 1), with the altitude squashed: an outline
// changes slowly with height (columns, as a weather map's coverage), so a long grazing path
// through the layer does not stack several features into streaks; cumulus gathers it into round
// billows with inverted Worley cells, cirrus stretches it along the wind and warps it. The
// detail: the rest of the complexity octaves, isotropic, which erode the bodies' edges, each
// faded in only as far as the view ray's steps resolve it (cloudDetailLod), so the steps never
// slice fine detail into ripples.

// Lattice coordinates of x (km, altitude alt) for the body's noise.
Real3 cloudBodyCoordinates(IN(PatternParams) q, IN(Real3) x, Real alt) {
  Real f = q.cloudWind.w;  // 1 / feature size
  // (An fbm layer's bodies change with height as fast as across: lenses, not towers.)
  Real squash = (q.cloudType == kCloudTypeFbm) ? Real(1) : kCloudVerticalSquash;
  Real3 y = Real3(x.x * f, alt * f * squash, x.z * f);
  if (q.cloudType == kCloudTypeCirrus) {
    // Streaks: squeeze the coordinate along the wind, then warp it sideways with a coarse field.
    Real3 wind = Real3(q.cloudWind);
    Real along = dot(y, wind);
    y = y - wind * (along * (Real(1) - Real(1) / kCloudCirrusStretch));
    y += Real3(improvedPerlinNoise(y * Real(0.5), pcgHash(q.cloudSeed + 101u)),
               improvedPerlinNoise(y * Real(0.5) + Real3(Real(3.1), Real(1.7), Real(5.3)), pcgHash(q.cloudSeed + 102u)),
               improvedPerlinNoise(y * Real(0.5) + Real3(Real(7.2), Real(2.9), Real(0.4)), pcgHash(q.cloudSeed + 103u))) *
         Real(1.5);
  }
  return y;
}

// The body at lattice coordinates y, roughly uniform in (0, 1) (fbmNoise's first octaves); with a
// period (> 0), the tiled field the baked volume holds.
Real cloudBodyNoiseTiled(IN(PatternParams) q, IN(Real3) y, int period) {
  Real u = uniformizeNoise(fbmNoiseTiled(y, min(q.cloudOctaves, kCloudShapeOctaves), q.cloudSeed, period));
  if (q.cloudType == kCloudTypeCumulus) {
    Real cells = Real(1) - worleyNoiseTiled(y, pcgHash(q.cloudSeed + 211u), period);
    u = clamp(remapRange(u, cells - Real(1), Real(1), Real(0), Real(1)), Real(0), Real(1));
    u = mix(u, cells, Real(0.35));
  }
  return u;
}
Real cloudBodyNoise(IN(PatternParams) q, IN(Real3) y) { return cloudBodyNoiseTiled(q, y, 0); }

// The baked body (clouds.noise "baked"): texel (ax, ay) of the volume's atlas holds the tiled body
// at the centre of volume texel (x, y, z) = (ax mod n, ay mod n, ax / n + columns (ay / n)), n =
// kCloudNoiseTexels; hosts bake every texel with this function (sky_core/pattern.h on the CPU,
// the three.js runtime on its GPU) and read it back through cloudNoiseBilinear.
Real cloudNoiseBakeTexel(IN(PatternParams) q, int ax, int ay) {
  int n = kCloudNoiseTexels;
  Real3 texel = Real3(Real(ax % n), Real(ay % n), Real(ax / n + kCloudNoiseAtlasColumns * (ay / n)));
  return cloudBodyNoiseTiled(q, (texel + Real(0.5)) / Real(kCloudNoiseTexelsPerUnit), kCloudNoisePeriod);
}

#ifndef AOAS_CLOUD_NOISE_VOLUME
#define AOAS_CLOUD_NOISE_VOLUME 1
#endif
#if AOAS_CLOUD_NOISE_VOLUME
// The host's texels of the baked volume's atlas for q's seed, type and octaves, in one slice
// whose corner is (sx, sy): texels (x0 | x1, y0 | y1) mixed bilinearly by (fx, fy). The CPU's
// (sky_core/pattern.h) reads a cache of volumes baked on first use; the GPU's, the atlas texture.
#ifdef __cplusplus
Real cloudNoiseBilinear(IN(PatternParams) q, int sx, int sy, int x0, int x1, int y0, int y1, Real fx, Real fy);
#else
uniform highp sampler2D uCloudNoise;  // the atlas, one float per texel (.r)
Real cloudNoiseBilinear(IN(PatternParams) q, int sx, int sy, int x0, int x1, int y0, int y1, Real fx, Real fy) {
  return mix(mix(texelFetch(uCloudNoise, ivec2(sx + x0, sy + y0), 0).r, texelFetch(uCloudNoise, ivec2(sx + x1, sy + y0), 0).r, fx),
             mix(texelFetch(uCloudNoise, ivec2(sx + x0, sy + y1), 0).r, texelFetch(uCloudNoise, ivec2(sx + x1, sy + y1), 0).r, fx),
             fy);
}
#endif

// The baked body at lattice coordinates y: the volume's texels, wrapped, filtered trilinearly here
// (not by a texture unit) so that every backend computes the same value.
Real cloudNoiseVolume(IN(PatternParams) q, IN(Real3) y) {
  Real3 g = y * Real(kCloudNoiseTexelsPerUnit) - Real(0.5);
  Real3 c = floor(g);
  Real3 f = g - c;
  int m = kCloudNoiseTexels - 1;
  int n = kCloudNoiseTexels;
  int x0 = int(c.x) & m;
  int y0 = int(c.y) & m;
  int z0 = int(c.z) & m;
  int z1 = (z0 + 1) & m;
  // Slice z's corner in the atlas.
  Real a = cloudNoiseBilinear(q, (z0 % kCloudNoiseAtlasColumns) * n, (z0 / kCloudNoiseAtlasColumns) * n, x0, (x0 + 1) & m, y0,
                              (y0 + 1) & m, f.x, f.y);
  Real b = cloudNoiseBilinear(q, (z1 % kCloudNoiseAtlasColumns) * n, (z1 / kCloudNoiseAtlasColumns) * n, x0, (x0 + 1) & m, y0,
                              (y0 + 1) & m, f.x, f.y);
  return mix(a, b, f.z);
}
#endif

// The body the layer reads: baked or computed (clouds.noise). A GPU program is built for one or
// the other (AOAS_CLOUD_NOISE_VOLUME 1: the style's noise is baked), the CPU switches.
Real cloudBody(IN(PatternParams) q, IN(Real3) y) {
#if AOAS_CLOUD_NOISE_VOLUME && !defined(__cplusplus)
  return cloudNoiseVolume(q, y);
#elif AOAS_CLOUD_NOISE_VOLUME
  if (q.cloudNoise == kCloudNoiseBaked) return cloudNoiseVolume(q, y);
#endif
  return cloudBodyNoise(q, y);
}

// How much the detail at lattice coordinates z erodes a body's density, in [0, kCloudDetailErosion]:
// octaves kCloudShapeOctaves .. complexity - 1 (fbmNoise's amplitudes, seeds and shifts), octave
// k weighted by clamp(lod - (k - kCloudShapeOctaves), 0, 1); the erosion scales with the share of
// the detail's amplitude that is resolved, so unresolved detail neither erodes nor aliases.
Real cloudDetailErosion(IN(PatternParams) q, IN(Real3) z, Real lod) {
  Real sum = Real(0);
  Real sumSquares = Real(0);
  Real resolved = Real(0);
  Real total = Real(0);
  Real amplitude = Real(1);
  Real scale = Real(1);
  int count = clamp(q.cloudOctaves, 1, kMaxCloudOctaves);
  for (int octave = kCloudShapeOctaves; octave < count; ++octave) {
    amplitude = exp2(-Real(octave));
    scale = exp2(Real(octave));
    Real weight = clamp(lod - Real(octave - kCloudShapeOctaves), Real(0), Real(1));
    total += amplitude;
    if (!(weight > Real(0))) continue;
    Real shift = Real(octave) * Real(0.37);
    sum += weight * amplitude * improvedPerlinNoise(z * scale + Real3(shift, Real(2) * shift, Real(3) * shift),
                                                    pcgHash(q.cloudSeed + Uint(octave)));
    sumSquares += weight * weight * amplitude * amplitude;
    resolved += weight * amplitude;
  }
  if (!(resolved > Real(0))) return Real(0);
  Real u = uniformizeNoise(sum / (sqrt(sumSquares) * kPerlinNoiseStdDev));
  return kCloudDetailErosion * (resolved / total) * u;
}

// How many detail octaves a step of `step` km across the layer's features resolves (at least two
// samples per period, plus kCloudDetailLodBias).
Real cloudDetailLod(IN(PatternParams) q, Real step) {
  return log2(Real(1) / (Real(2) * max(step, Real(1e-6)) * q.cloudWind.w)) - Real(kCloudShapeOctaves) + Real(1) +
         kCloudDetailLodBias;
}

// How many steps the view ray's march takes over a path of `span` km through the layer (fractional,
// see cloudLayerVolume) at a step scale (the cloud tier's q.cloudStepScale: it scales both ends,
// keeping two steps at least), and the detail level its steps of dt km at zenith cosine mu resolve.
Real cloudViewStepCountAt(IN(PatternParams) q, Real span, Real stepScale) {
  Real scale = clamp(stepScale, kCloudMinStepScale, kCloudMaxStepScale);
  return clamp(span * q.cloudWind.w * Real(8) * scale, max(Real(kCloudViewSteps) * scale, Real(2)),
               max(Real(kCloudMaxViewSteps) * scale, Real(2)));
}
Real cloudViewStepLod(IN(PatternParams) q, Real dt, Real mu) {
  return cloudDetailLod(q, dt * max(sqrt(max(Real(1) - mu * mu, Real(0))), kCloudDetailMinLateral));
}

// The vertical profile of the layer's density at height fraction hf in [0, 1], and how much
// higher the coverage cut sits there (cumulus towers narrow as they rise).
Real cloudHeightProfile(IN(PatternParams) q, Real hf) {
  if (q.cloudType == kCloudTypeCirrus) return smoothstep(Real(0), Real(0.5), hf) * smoothstep(Real(1), Real(0.5), hf);
  if (q.cloudType == kCloudTypeCumulus) return smoothstep(Real(0), Real(0.08), hf) * smoothstep(Real(1), Real(0.7), hf);
  return smoothstep(Real(0), Real(0.2), hf) * smoothstep(Real(1), Real(0.8), hf);
}

// How much higher the coverage cut sits at height fraction hf: cumulus towers narrow as they
// rise; an fbm layer's bodies are lenses, thinning towards its base and its top (without it an
// outline that barely changes with height extrudes through the layer as a column, and seen
// upwards the columns' sides converge on the zenith as streaks), the less so the more of the
// sky the layer covers (a deck keeps its flat base) and the thinner it is than a feature (a
// sheet has no room for lenses).
Real cloudCoverageErosion(IN(PatternParams) q, Real hf) {
  Real lens = Real(2) * hf - Real(1);
  return (q.cloudType == kCloudTypeCumulus) ? Real(0.35) * hf
         : (q.cloudType == kCloudTypeFbm)   ? kCloudLensErosion * (Real(1) - q.cloudCoverage) *
                                                min(q.cloudThicknessKm * q.cloudWind.w, Real(1)) * lens * lens
                                            : Real(0);
}

// The share of the layer's body above t, P(u > t): what the coverage cut at t leaves covered.
// An fBm body (fbm, cirrus) is about uniform, 1 - t (within 0.013 of the baked volume's share);
// cumulus's, remapped by its Worley cells and mixed with them, lies in about (0.35, 0.95), and this
// is its share measured on the baked volume (2^21 texels; two seeds within 0.003), linear between.
Real cloudBodyExceedance(IN(PatternParams) q, Real t) {
  if (q.cloudType != kCloudTypeCumulus) return clamp(Real(1) - t, Real(0), Real(1));
  if (t < Real(0.40)) return Real(1);
  if (t < Real(0.45)) return mix(Real(1), Real(0.834), (t - Real(0.40)) / Real(0.05));
  if (t < Real(0.55)) return mix(Real(0.834), Real(0.601), (t - Real(0.45)) / Real(0.10));
  if (t < Real(0.65)) return mix(Real(0.601), Real(0.387), (t - Real(0.55)) / Real(0.10));
  if (t < Real(0.75)) return mix(Real(0.387), Real(0.159), (t - Real(0.65)) / Real(0.10));
  if (t < Real(0.80)) return mix(Real(0.159), Real(0.070), (t - Real(0.75)) / Real(0.05));
  if (t < Real(0.85)) return mix(Real(0.070), Real(0.021), (t - Real(0.80)) / Real(0.05));
  if (t < Real(0.95)) return mix(Real(0.021), Real(0), (t - Real(0.85)) / Real(0.10));
  return Real(0);
}

// Density (0 .. ~1) at x (km from the ground point below the viewer) at height fraction hf;
// viewer at (0, h, 0); lod as cloudLayerNoise's.
Real cloudLayerDensityAt(IN(PatternParams) q, IN(Real3) x, Real hf, Real h, Real lod) {
  if (!(hf > Real(0)) || !(hf < Real(1))) return Real(0);
  Real3 fromViewer = x - Real3(0, h, 0);
  Real distance = length(fromViewer);
  Real profile = cloudHeightProfile(q, hf);
  if (!(profile > Real(0))) return Real(0);
  Real shapes = cloudShapeMask(q, fromViewer / max(distance, Real(1e-6)));
  if (!(q.cloudCoverage > Real(0)) && !(shapes > Real(0))) return Real(0);
  // Far away the features look many times smaller than straight above or below (their apparent
  // size goes as the viewer's height from the layer's middle over the distance): the noise fades
  // to the mean density it would average to (coverage x kCloudMeanMask), so the layer thins into
  // a haze of its own. A viewer above the middle sees them fade by the same height, but no later
  // than a viewer on the ground would (by the middle's own height): from far above, from space,
  // they are too small to draw at any distance.
  Real mid = q.cloudBaseKm + Real(0.5) * q.cloudThicknessKm;
  Real height = max(abs(mid - h), Real(0.05));
  if (h > mid) height = min(height, max(mid, Real(0.05)));
  Real fade = smoothstep(kCloudDetailFadeStart, kCloudDetailFadeEnd, distance / height);
  Real alt = q.cloudBaseKm + hf * q.cloudThicknessKm;
  Real3 y = Real3(0);
  Real u = Real(0.5);
  if (fade < Real(1)) {
    y = cloudBodyCoordinates(q, x, alt);
    u = cloudBody(q, y);
  }
  Real erode = cloudCoverageErosion(q, hf);
  Real body = cloudCoverageMask(q, u - erode);
  // Detail erodes what the body fills (only there: empty space costs the body alone).
  if (body > Real(0) && fade < Real(1)) {
    Real3 z = (q.cloudType == kCloudTypeCirrus) ? y : Real3(x.x, alt, x.z) * q.cloudWind.w;
    Real e = cloudDetailErosion(q, z, lod);
    // Cirrus is fibrous throughout (the detail runs along the streaks); other bodies are eroded
    // at their edges only and stay full inside.
    body = (q.cloudType == kCloudTypeCirrus) ? body * (Real(1) - e) : clamp((body - e) / (Real(1) - e), Real(0), Real(1));
  }
  Real coverage = mix(body, q.cloudCoverage * kCloudMeanMask, fade);
  return profile * max(coverage, shapes * mix(Real(1), u, kCloudShapeNoiseDetail));
}

// Where a ray from altitude h (zenith cosine mu) is inside the shell [R + base, R + top]: the
// first stretch, t in [x, y]; y <= x when it misses. A ray that meets the ground first sees none
// below the viewer's own layer.
Real2 cloudShellSegment(Real R, Real h, Real mu, Real base, Real top) {
  Real r = R + h;
  Real b = r * mu;
  Real cTop = (h - top) * (Real(2) * R + h + top);
  Real cBase = (h - base) * (Real(2) * R + h + base);
  Real2 none = Real2(Real(0), Real(-1));
  if (h < base) {
    if (rayHitsGround(R, h, mu)) return none;
    return Real2(max(sphereExitDistance(b, cBase), Real(0)), max(sphereExitDistance(b, cTop), Real(0)));
  }
  Real t0 = Real(0);
  Real t1 = Real(0);
  if (h > top) {
    t0 = sphereEntryDistance(b, cTop);
    if (t0 < Real(0)) return none;
    Real disc = max(b * b - cTop, Real(0));
    t1 = sqrt(disc) - b;
  } else {
    t1 = max(sphereExitDistance(b, cTop), Real(0));
  }
  Real tBase = sphereEntryDistance(b, cBase);  // -1 when the ray stays above the base
  if (tBase >= Real(0)) t1 = min(t1, tBase);
  return Real2(t0, t1);
}

// The optical depth of the layer's mean transmittance along `length` km of a straight path from
// height fraction hfStart to hfEnd, seen as a broken layer: n features, each covered with
// probability c and then of optical depth tau1 (its mean density over a feature's length), each
// passing (1 - c) + c e^-tau1 of the light; the mean transmittance of such a layer, not the
// transmittance of its mean density, which would darken every gap the light finds. c and tau1 are
// those of the heights the path crosses, in kCloudShadowRestSegments stretches: the covered share
// at height fraction h is the body's share above the coverage cut there (cloudBodyExceedance), and
// a feature's density follows the height profile. (With the layer's mean coverage and profile
// instead, a low sun's light through the thin upper layer was 25-1000x too weak, measured against
// the field's own optical depth.)
Real cloudBrokenLayerDepth(IN(PatternParams) q, Real sigma, Real hfStart, Real hfEnd, Real length) {
  Real sum = Real(0);
  for (int k = 0; k < kCloudShadowRestSegments; ++k) {
    Real hk = mix(hfStart, hfEnd, (Real(k) + Real(0.5)) / Real(kCloudShadowRestSegments));
    Real c = cloudBodyExceedance(q, Real(1) - q.cloudCoverage + cloudCoverageErosion(q, hk));
    Real tau1 = sigma * kCloudMeanMask * cloudHeightProfile(q, hk) / q.cloudWind.w;
    sum -= log(max(Real(1) - c + c * exp(-tau1), Real(1e-30)));
  }
  return sum * length * q.cloudWind.w / Real(kCloudShadowRestSegments);
}

// Where in each view step the density is sampled, in [0, 1): a hash of d quantised to 2^-13, the
// same on every backend and face. The same offset in every step of a ray (stratified), a
// different one from ray to ray: steps that sample the same relative position in every pixel
// slice a cloud's side into stripes; this turns them into a fine grain.
Real cloudStepJitter(IN(Real3) d) {
  Real3 cell = floor(d * Real(8192));
  Uint hash = pcgHash(Uint(int(cell.x) + kLatticeBias) +
                      pcgHash(Uint(int(cell.y) + kLatticeBias) + pcgHash(Uint(int(cell.z) + kLatticeBias))));
  return Real(hash & 65535u) * Real(1.0 / 65536.0);
}

// One ray of sunlight through the layer from x (km) at height fraction hf: the optical depth of
// the clouds' bodies (the steps are too long to resolve the detail) along q.cloudShadowSteps steps
// towards the sun, each twice as long as the one before, over the path to the layer's top (or
// base) or kCloudShadowReach features, whichever is shorter, and beyond the reach the layer's mean
// density over the rest of the path (a low sun's light crosses tens of km of the layer: at 1
// degree the path out of a 1.5 km layer is 66 km on the curved Earth). The path out of the
// layer is the sphere's, from x's own vertical (far from the viewer the sun stands lower or
// higher than overhead). Equal steps over a low sun's long path would sample far-apart clouds
// and band the shading.
Real cloudShadowDepth(IN(PatternParams) q, IN(Real3) x, Real hf, IN(Real3) toSun, Real R, Real h, Real sigma, Real base,
                      Real thick) {
  Real reach = kCloudShadowReach / q.cloudWind.w;
  // The path inside the layer: up to its top, or down to its base for a sun below the horizon.
  Real3 fromCentre = x + Real3(0, R, 0);
  Real rx = length(fromCentre);
  Real alt = (hf * thick) + base;
  Real b = rx * dot(toSun, fromCentre / rx);
  Real top = base + thick;
  Real tBase = sphereEntryDistance(b, (alt - base) * (Real(2) * R + alt + base));
  Real inside = (tBase >= Real(0)) ? tBase : max(sphereExitDistance(b, (alt - top) * (Real(2) * R + alt + top)), Real(0));
  Real path = min(inside, reach);
  int steps = clamp(q.cloudShadowSteps, 1, kCloudShadowSteps);
  Real unit = path / (exp2(Real(steps)) - Real(1));
  Real tau = Real(0);
  Real start = Real(0);
  Real step = unit;
  for (int k = 0; k < kCloudShadowSteps; ++k) {
    if (k >= steps) break;
    Real3 y = x + toSun * (start + Real(0.5) * step);
    Real altY = cloudAltitude(y, R, length(y + Real3(0, R, 0)));
    tau += cloudLayerDensityAt(q, y, (altY - base) / thick, h, Real(0)) * sigma * step;
    start += step;
    step *= Real(2);
  }
  // The rest of the path, beyond the reach: the broken layer's mean transmittance.
  Real rest = max(inside - path, Real(0));
  if (!(rest > Real(0))) return tau;
  Real3 y = x + toSun * path;
  Real hfStart = clamp((cloudAltitude(y, R, length(y + Real3(0, R, 0))) - base) / thick, Real(0), Real(1));
  return tau + cloudBrokenLayerDepth(q, sigma, hfStart, (tBase >= Real(0)) ? Real(0) : Real(1), rest);
}

// The shadow map's reach: how far from the point below the viewer it covers the layer's base
// (km along the base sphere): 1.5 times the distance at which the layer's top sinks below the
// ground's horizon, which takes in every point of the air below the top that a view ray reaches
// and the sun's way from it to the base for a sun above about 1 degree.
Real cloudShadowMapReach(IN(SkyParams) p, IN(PatternParams) q) {
  Real top = q.cloudBaseKm + max(q.cloudThicknessKm, Real(1e-3));
  return Real(1.5) * sqrt(top * (Real(2) * p.planetRadius + top));
}

// The point on the layer's base (km, the viewer's frame) at arc distance rho along the base sphere
// from the point above the viewer's ground point, towards azimuth theta (0 at -Z, pi/2 at +X). Its
// height is base - 2 rb sin^2(a / 2), not rb cos(a) - R: a GPU's cosine is good to an absolute
// 1e-5 or so, which times the planet's radius moved the point tens of metres off the base.
Real3 cloudShadowMapPoint(IN(SkyParams) p, IN(PatternParams) q, Real rho, Real theta) {
  Real rb = p.planetRadius + q.cloudBaseKm;
  Real a = rho / rb;
  Real halfSine = sin(Real(0.5) * a);
  return Real3(rb * sin(a) * sin(theta), q.cloudBaseKm - Real(2) * rb * halfSine * halfSine, -rb * sin(a) * cos(theta));
}

// The layer's transmittance towards the sun from the point y on its base: its density (the bodies
// and their shapes, at the detail level of far-apart samples) marched along the sun's ray to the
// layer's top, in equal steps of at most 1 / kCloudShadowMapStepsPerFeature feature (at most
// kCloudShadowMapMaxSteps; a low sun's way through a broken layer crosses tens of its clouds). 1
// for a sun below y's horizon: it lights nothing below the layer there.
Real cloudLayerSunTransmittance(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) y) {
  Real R = p.planetRadius;
  Real base = q.cloudBaseKm;
  Real thick = max(q.cloudThicknessKm, Real(1e-3));
  Real top = base + thick;
  Real3 fromCentre = y + Real3(0, R, 0);
  Real rb = length(fromCentre);
  Real mu_s = dot(p.sunDirection, fromCentre / rb);
  if (!(mu_s > Real(0))) return Real(1);
  Real across = max(sphereExitDistance(rb * mu_s, (rb - R - top) * (rb + R + top)), Real(0));
  int steps = int(clamp(ceil(across * q.cloudWind.w * Real(kCloudShadowMapStepsPerFeature)), Real(1),
                        Real(kCloudShadowMapMaxSteps)));
  Real dt = across / Real(steps);
  Real sigma = q.cloudOpticalDepth / thick;
  Real h = max(p.viewerAltitude, Real(0));
  Real tau = Real(0);
  for (int i = 0; i < kCloudShadowMapMaxSteps; ++i) {
    if (i >= steps) break;
    Real3 x = y + p.sunDirection * ((Real(i) + Real(0.5)) * dt);
    Real alt = cloudAltitude(x, R, length(x + Real3(0, R, 0)));
    tau += cloudLayerDensityAt(q, x, (alt - base) / thick, h, Real(0)) * sigma * dt;
  }
  return exp(-tau);
}

// One texel (ix around, iy outwards) of the shadow map: the transmittance from its centre.
Real cloudShadowMapBakeTexel(IN(SkyParams) p, IN(PatternParams) q, int ix, int iy) {
  Real s = (Real(iy) + Real(0.5)) / Real(kCloudShadowMapHeight);
  Real theta = Real(2) * kPi * (Real(ix) + Real(0.5)) / Real(kCloudShadowMapWidth);
  return cloudLayerSunTransmittance(p, q, cloudShadowMapPoint(p, q, cloudShadowMapReach(p, q) * s * s, theta));
}

#ifndef AOAS_CLOUD_AIR_SHADOW
#define AOAS_CLOUD_AIR_SHADOW 1
#endif
#if AOAS_CLOUD_AIR_SHADOW
// The host's shadow map for the style and its sun: texel (ix, iy), in range. The CPU's reads the
// map its evaluator baked (sky_core/pattern.h), or computes the texel where none is in scope; the
// GPU's, the texture the host uploaded or baked.
#ifdef __cplusplus
Real cloudShadowMapFetch(IN(SkyParams) p, IN(PatternParams) q, int ix, int iy);
#else
uniform highp sampler2D uCloudShadowMap;  // kCloudShadowMapWidth x kCloudShadowMapHeight, .r
Real cloudShadowMapFetch(IN(SkyParams) p, IN(PatternParams) q, int ix, int iy) {
  return texelFetch(uCloudShadowMap, ivec2(ix, iy), 0).r;
}
#endif

// The layer's transmittance towards the sun from the point y on its base, from the shadow map,
// filtered bilinearly here (around wrapped, outwards clamped); `beyond` past the map's reach.
Real cloudShadowMapLookup(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) y, Real beyond) {
  Real R = p.planetRadius;
  Real3 fromCentre = y + Real3(0, R, 0);
  Real horizontal = length(Real2(fromCentre.x, fromCentre.z));
  Real rho = (R + q.cloudBaseKm) * atan(horizontal, fromCentre.y);
  Real s = sqrt(max(rho, Real(0)) / cloudShadowMapReach(p, q));
  if (!(s < Real(1))) return beyond;
  Real theta = atan(fromCentre.x, -fromCentre.z);
  Real gx = fract(theta / (Real(2) * kPi) + Real(1)) * Real(kCloudShadowMapWidth) - Real(0.5);
  Real gy = clamp(s * Real(kCloudShadowMapHeight) - Real(0.5), Real(0), Real(kCloudShadowMapHeight - 1));
  Real cx = floor(gx);
  Real cy = min(floor(gy), Real(kCloudShadowMapHeight - 2));
  Real fx = gx - cx;
  Real fy = gy - cy;
  int x0 = (int(cx) + kCloudShadowMapWidth) % kCloudShadowMapWidth;
  int x1 = (x0 + 1) % kCloudShadowMapWidth;
  int y0 = int(cy);
  return mix(mix(cloudShadowMapFetch(p, q, x0, y0), cloudShadowMapFetch(p, q, x1, y0), fx),
             mix(cloudShadowMapFetch(p, q, x0, y0 + 1), cloudShadowMapFetch(p, q, x1, y0 + 1), fx), fy);
}

// What every point of one view ray shares in the layer's shadow on the air (cloudAirShadowAlong):
// the layer's mean transmittance towards the sun, for points past the shadow map's reach; the
// clouds' diffuse transmittance; the sun's optical depth through the air at the bottom and top of
// the shadowed stretch, in which the weights interpolate by altitude.
struct CloudAirShadowRay {
  Real beyond;
  Real diffuse;
  Real altLow;
  Real altHigh;
  Real3 sunDepthLow;
  Real3 sunDepthHigh;
};

// The share of the sun's light that the air at x (km, the viewer's frame; altitude alt) gets
// past the layer: the direct light through the clouds towards the sun, plus what they intercept
// and pass on diffusely (two-stream through the mean column). 1 above the layer, where nothing
// stands between the air and a sun above the horizon. Below the layer the sun's ray is followed
// up to the base, where the shadow map has the rest; inside the layer, the map's transmittance
// from where the sun's ray through x enters the layer, for the share of the layer still above x.
Real cloudAirSunVisibility(IN(SkyParams) p, IN(PatternParams) q, IN(CloudAirShadowRay) ray, IN(Real3) x, Real alt) {
  Real R = p.planetRadius;
  Real base = q.cloudBaseKm;
  Real thick = max(q.cloudThicknessKm, Real(1e-3));
  if (alt >= base + thick) return Real(1);
  Real3 fromCentre = x + Real3(0, R, 0);
  Real b = dot(p.sunDirection, fromCentre);
  Real c = (alt - base) * (Real(2) * R + alt + base);
  Real direct;
  if (alt < base) {
    Real tOut = sphereExitDistance(b, c);
    if (!(tOut > Real(0))) return Real(1);
    direct = cloudShadowMapLookup(p, q, x + p.sunDirection * tOut, ray.beyond);
  } else {
    Real tBack = sphereEntryDistance(-b, c);  // back along the sun's ray, down to the base
    if (!(tBack >= Real(0))) return Real(1);
    Real above = clamp((base + thick - alt) / thick, Real(0), Real(1));
    direct = pow(max(cloudShadowMapLookup(p, q, x - p.sunDirection * tBack, ray.beyond), Real(1e-30)), above);
  }
  return direct + (Real(1) - direct) * ray.diffuse;
}

// The sun's optical depth through the air from altitude a (km) with zenith cosine mu_s, as the
// tier computes its transmittance (a large finite depth where it is 0).
Real3 cloudAirSunDepth(IN(SkyParams) p, Real a, Real mu_s) {
  return -log(max(cloudSunTransmittance(p, max(a, Real(0)), mu_s), Real3(1e-30)));
}

// Sums of the air's single scattering towards the viewer along d over [t0, t1] km, in `count`
// samples warped towards t0, each in the middle of its stretch: total, its share
// the layer shadows (`lost`, only where `shadowed`), and the optical depth from the viewer, carried
// from one stretch of the ray to the next. The weight is Rayleigh's and Mie's scattering with
// their phase functions, through the air in front and lit by the sun through the air, in
// luminance.
struct CloudAirShadowSums {
  Real total;
  Real lost;
  Real totalFront;  // the same over the ray's first tCut km (the air in front of a cloud)
  Real lostFront;
  Real3 depth;
  Real tPrevious;
};

CloudAirShadowSums cloudAirShadowStretch(IN(SkyParams) p, IN(PatternParams) q, IN(CloudAirShadowRay) ray, IN(Real3) d,
                                         Real t0, Real t1, Real tCut, int count, bool shadowed,
                                         IN(CloudAirShadowSums) before) {
  CloudAirShadowSums sums = before;
  Real R = p.planetRadius;
  Real h = max(p.viewerAltitude, Real(0));
  Real nu = clamp(dot(d, p.sunDirection), Real(-1), Real(1));
  Real phaseR = rayleighPhase(nu);
  Real phaseM = cornetteShanksPhase(p.mieG, nu);
  Real span = max(t1 - t0, Real(0));
  Real altSpan = max(ray.altHigh - ray.altLow, Real(1e-3));
  for (int i = 0; i < kCloudAirMaxShadowSamples; ++i) {
    if (i >= count) break;
    Real u0 = Real(i) / Real(count);
    Real u1 = Real(i + 1) / Real(count);
    Real um = (Real(i) + Real(0.5)) / Real(count);
    Real t = t0 + um * um * span;
    Real dt = (u1 * u1 - u0 * u0) * span;
    Real3 x = Real3(0, h, 0) + d * t;
    Real3 fromCentre = x + Real3(0, R, 0);
    Real alt = cloudAltitude(x, R, length(fromCentre));
    Real altAir = max(alt, Real(0));
    Real rayleigh = rayleighDensity(p, altAir);
    Real mie = mieDensity(p, altAir);
    sums.depth += (p.rayleighScattering * rayleigh + p.mieExtinction * mie + p.ozoneAbsorption * ozoneDensity(p, altAir)) *
                  (t - sums.tPrevious);
    sums.tPrevious = t;
    // Below the layer's top the sun's depth interpolated by altitude; elsewhere (a few samples) the tier's.
    Real3 sunDepth = shadowed ? mix(ray.sunDepthLow, ray.sunDepthHigh, clamp((altAir - ray.altLow) / altSpan, Real(0), Real(1)))
                              : cloudAirSunDepth(p, altAir, clamp(dot(p.sunDirection, fromCentre / length(fromCentre)), Real(-1), Real(1)));
    Real3 scattering = p.rayleighScattering * (rayleigh * phaseR) + p.mieScattering * (mie * phaseM);
    Real w = dot(scattering * exp(-(sums.depth + sunDepth)), Real3(0.2126, 0.7152, 0.0722)) * dt;
    if (!(w > Real(0))) continue;
    // The share of this sample's stretch in front of tCut, so the front's sums move smoothly with it.
    Real ta = t0 + u0 * u0 * span;
    Real front = clamp((tCut - ta) / max(dt, Real(1e-6)), Real(0), Real(1));
    Real lost = shadowed ? w * (Real(1) - cloudAirSunVisibility(p, q, ray, x, alt)) : Real(0);
    sums.total += w;
    sums.lost += lost;
    sums.totalFront += w * front;
    sums.lostFront += lost * front;
  }
  return sums;
}

// How much of the air's in-scattering along d the layer leaves, in [0, 1] (1: none of it
// shadowed; the in-scattering's single-scattering share, weighted as cloudAirShadowStretch
// weighs it): x over the whole ray, [0, tEnd] km, y over its first tCut km (the air in front of a
// cloud). The stretch of the ray below the layer's top gets the shadow samples (the tier's
// count), the rest kCloudAirLitSamples, for its share of the total only. One set of samples for
// both, at positions that do not depend on tCut: the front's share follows a cloud's distance
// smoothly instead of taking up its grain.
Real2 cloudAirShadowAlong(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up, Real tEnd, Real tCut,
                          Real diffuse) {
  Real R = p.planetRadius;
  Real h = max(p.viewerAltitude, Real(0));
  Real base = q.cloudBaseKm;
  Real thick = max(q.cloudThicknessKm, Real(1e-3));
  Real top = base + thick;
  Real mu = clamp(dot(d, up), Real(-1), Real(1));
  Real b = (R + h) * mu;
  Real cTop = (h - top) * (Real(2) * R + h + top);
  // [tIn, tOut]: the ray below the top of the layer (within [0, tEnd]).
  Real tIn = Real(0);
  Real tOut = tEnd;
  if (h < top) {
    tOut = min(tEnd, max(sphereExitDistance(b, cTop), Real(0)));
  } else {
    tIn = sphereEntryDistance(b, cTop);
    if (!(tIn >= Real(0)) || !(tIn < tEnd)) return Real2(Real(1), Real(1));
  }
  if (!(tOut > tIn)) return Real2(Real(1), Real(1));
  Real mu_s = clamp(dot(p.sunDirection, up), Real(-1), Real(1));
  CloudAirShadowRay ray;
  ray.diffuse = diffuse;
  {
    // Past the map's reach: the broken layer's mean transmittance along the sun's way through it.
    Real across = max(sphereExitDistance((R + base) * mu_s, (base - top) * (Real(2) * R + base + top)), Real(0));
    ray.beyond = (mu_s > Real(0)) ? exp(-cloudBrokenLayerDepth(q, q.cloudOpticalDepth / thick, Real(0), Real(1), across)) : Real(1);
  }
  ray.altLow = Real(0);
  ray.altHigh = top;
  ray.sunDepthLow = cloudAirSunDepth(p, ray.altLow, mu_s);
  ray.sunDepthHigh = cloudAirSunDepth(p, ray.altHigh, mu_s);
  // A short stretch (the ground a few hundred metres away, a ray that barely dips under the layer's
  // top) needs no more than two samples a feature.
  Real tierCount = Real(kCloudAirShadowSamples) * q.cloudStepScale;
  int count = clamp(int(min(tierCount, Real(4) + Real(2) * (tOut - tIn) * q.cloudWind.w) + Real(0.5)), 4,
                    kCloudAirMaxShadowSamples);
  // The same sample positions for every direction (no jitter): a jittered count this small drew
  // the shafts in a grain that changed with the last bit of a direction, from host to host.
  CloudAirShadowSums sums;
  sums.total = Real(0);
  sums.lost = Real(0);
  sums.totalFront = Real(0);
  sums.lostFront = Real(0);
  sums.depth = Real3(0);
  sums.tPrevious = Real(0);
  if (tIn > Real(0)) sums = cloudAirShadowStretch(p, q, ray, d, Real(0), tIn, tCut, kCloudAirLitSamples, false, sums);
  sums = cloudAirShadowStretch(p, q, ray, d, tIn, tOut, tCut, count, true, sums);
  if (tEnd > tOut) sums = cloudAirShadowStretch(p, q, ray, d, tOut, tEnd, tCut, kCloudAirLitSamples, false, sums);
  Real all = (sums.total > Real(0)) ? clamp(Real(1) - sums.lost / sums.total, Real(0), Real(1)) : Real(1);
  Real inFront = (sums.totalFront > Real(0)) ? clamp(Real(1) - sums.lostFront / sums.totalFront, Real(0), Real(1)) : all;
  return Real2(all, inFront);
}
#endif  // AOAS_CLOUD_AIR_SHADOW

// The detail level cloudLayerVolume reads the density at along d (0 where d misses the layer):
// the level of the field that the path-traced reference (sky_core/path_tracer.h) reads everywhere
// for that view.
Real cloudViewDetailLod(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up) {
  Real h = max(p.viewerAltitude, Real(0));
  Real mu = clamp(dot(d, up), Real(-1), Real(1));
  Real2 seg = cloudShellSegment(p.planetRadius, h, mu, q.cloudBaseKm, q.cloudBaseKm + max(q.cloudThicknessKm, Real(1e-3)));
  if (!(seg.y > seg.x)) return Real(0);
  Real span = seg.y - seg.x;
  return cloudViewStepLod(q, span / cloudViewStepCountAt(q, span, Real(1)), mu);
}

// The march through the layer along d: the cloud's opacity, light and distance, and the air in
// front's share of the sunlight as the broken layer's mean (cloudLayerVolume adds the shadow the
// layer's own clouds cast in the air, where the style asks for it).
CloudVolume cloudLayerMarch(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up) {
  CloudVolume v;
  v.alpha = Real(0);
  v.radiance = Real3(0);
  v.distance = Real(0);
  v.airShadow = Real(1);
  v.skyShadow = Real(1);
  Real R = p.planetRadius;
  Real h = max(p.viewerAltitude, Real(0));
  Real base = q.cloudBaseKm;
  Real thick = max(q.cloudThicknessKm, Real(1e-3));
  Real mu = clamp(dot(d, up), Real(-1), Real(1));
  Real2 seg = cloudShellSegment(R, h, mu, base, base + thick);
  if (!(seg.y > seg.x)) return v;
  // Frames: x in km from the ground point below the viewer, +Y up there (the style frame, up).
  Real sigma = q.cloudOpticalDepth / thick;  // extinction (1/km) at density 1
  Real3 tint = Real3(q.cloudTint);
  Real nu = clamp(dot(d, p.sunDirection), Real(-1), Real(1));
  Real span = seg.y - seg.x;
  Real transmittance = Real(1);
  Real weightedDistance = Real(0);
  Real3 light = Real3(0);
  // Steps of at most about a third of a feature, between kCloudViewSteps and kCloudMaxViewSteps
  // (a long grazing path through the layer is faded to its mean density far away anyway). The
  // count is fractional and the last step short, so the samples move continuously from one
  // direction to the next (a whole count would jump, drawing bands where it changes).
  Real count = cloudViewStepCountAt(q, span, q.cloudStepScale);
  Real dt = span / count;
  // The detail level of the balanced tier's steps whatever the tier: every tier marches the
  // same field, in shorter or longer steps (the jitter turns what longer steps miss into grain,
  // not ripples).
  Real lod = cloudViewStepLod(q, span / cloudViewStepCountAt(q, span, Real(1)), mu);
  Real jitter = cloudStepJitter(d);
  // The light from below the layer is the ground's and the haze's, which the layer shadows: its
  // covered fraction passes only the clouds' diffuse transmittance (two-stream, through the mean
  // column's optical depth).
  Real meanColumn = q.cloudOpticalDepth * kCloudMeanMask * kCloudMeanProfile;
  // Each of Wrenninge's octaves scatters this much of the one before: the share of light a layer
  // of the style's optical depth scatters again rather than lets out (two-stream: a thin cirrus
  // sheet passes most of it on, a deck of cumulus or stratus keeps it).
  Real octaveWeight = kCloudDiffusionSlope * q.cloudOpticalDepth / (Real(1) + kCloudDiffusionSlope * q.cloudOpticalDepth);
  Real groundShadow = Real(1) - q.cloudCoverage + q.cloudCoverage / (Real(1) + kCloudDiffusionSlope * meanColumn);
  for (int i = 0; i < 2 * kCloudMaxViewSteps + 1; ++i) {
    Real t0 = seg.x + Real(i) * dt;
    if (!(t0 < seg.y)) break;
    Real len = min(dt, seg.y - t0);
    Real t = t0 + jitter * len;
    Real3 x = Real3(0, h, 0) + d * t;
    Real3 fromCentre = x + Real3(0, R, 0);
    Real rx = length(fromCentre);
    Real alt = cloudAltitude(x, R, rx);
    Real hf = (alt - base) / thick;
    Real density = cloudLayerDensityAt(q, x, hf, h, lod);
    if (!(density > Real(0))) continue;
    Real sigmaT = density * sigma;
    Real3 localUp = fromCentre / rx;
    Real mu_s = clamp(dot(p.sunDirection, localUp), Real(-1), Real(1));
    // The sun through the atmosphere to this altitude (orange at sunset, 0 in the planet's
    // shadow), then through the cloud: Beer with Wrenninge's octaves, and the powder term.
    Real3 sunAtCloud = p.sunIlluminance * cloudSunTransmittance(p, max(alt, Real(0)), mu_s);
    Real3 scattered = Real3(0);
    if (sunAtCloud.x + sunAtCloud.y + sunAtCloud.z > Real(0)) {
      Real tauSun = cloudShadowDepth(q, x, hf, p.sunDirection, R, h, sigma, base, thick);
      Real powder = mix(Real(1), Real(1) - exp(Real(-2) * sigmaT * thick * Real(0.25)), kCloudPowder);
      Real a = Real(1);
      Real b = Real(1);
      Real c = Real(1);
      Real octaves = Real(0);
      for (int o = 0; o < kCloudScatterOctaves; ++o) {
        Real phase = mix(henyeyGreensteinPhase(kCloudForwardG * c, nu), henyeyGreensteinPhase(kCloudBackwardG * c, nu),
                         kCloudBackwardWeight);
        octaves += a * phase * exp(-b * tauSun);
        a *= octaveWeight;
        b *= kCloudOctaveB;
        c *= kCloudOctaveC;
      }
      scattered = sunAtCloud * (octaves * powder);
    }
    // The sky's light from above and below, through the cloud above and below this point
    // (isotropic: half of each hemisphere's mean radiance per unit scattering; the light from
    // below in the layer's own shadow).
    Real3 ambient = Real(0.5) * (Real3(q.cloudAmbientTop) * exp(-sigmaT * thick * (Real(1) - hf) * Real(0.5)) +
                                 groundShadow * Real3(q.cloudAmbientBottom) * exp(-sigmaT * thick * hf * Real(0.5)));
    Real3 source = tint * (scattered + ambient);  // per unit sigma_s (albedo = tint)
    // Frostbite's energy-conserving step: (S - S e^{-sigma dt}) / sigma with S = sigma source.
    Real stepT = exp(-sigmaT * len);
    light += transmittance * source * (Real(1) - stepT);
    weightedDistance += t * transmittance * (Real(1) - stepT);
    transmittance *= stepT;
    if (transmittance < Real(0.003)) break;
  }
  v.alpha = Real(1) - transmittance;
  if (!(v.alpha > Real(0))) return v;
  v.distance = weightedDistance / v.alpha;
  v.radiance = light / v.alpha;
  // Below the layer the air in front of the cloud lies in the layer's shadow: it gets the sun's
  // mean direct transmittance through the broken layer (from its base towards the sun, over the
  // heights the sun's path crosses) and, of the light the clouds intercept, what they pass on
  // diffusely (two-stream, through the mean column), as the ground below does. Beneath an
  // overcast deck at a low sun the haze otherwise glowed as in a clear sky.
  if (h < base) {
    Real b = (R + base) * clamp(p.sunDirection.y, Real(-1), Real(1));
    Real top = base + thick;
    Real across = max(sphereExitDistance(b, (base - top) * (Real(2) * R + base + top)), Real(0));
    Real direct = (p.sunDirection.y > Real(0)) ? exp(-cloudBrokenLayerDepth(q, sigma, Real(0), Real(1), across)) : Real(0);
    v.airShadow = direct + (Real(1) - direct) / (Real(1) + kCloudDiffusionSlope * meanColumn);
  }
  return v;
}

// The layer along d (cloudLayerMarch), with its clouds' shadows in the air where the style asks
// for them (q.cloudAirShadow.x > 0, atmosphere.cloudShadows): the air in front of the cloud, and
// the sky seen past it and through the gaps, get the sun's visibility through the layer along
// their own stretch of the ray (cloudAirShadowAlong) in place of the broken layer's mean. Shafts
// of light and shadow fan out from a low sun behind broken clouds and meet again at the antisolar
// point; beneath a deck the haze is dim. With the strength 0 the march's own composite, exactly.
CloudVolume cloudLayerVolume(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up) {
  CloudVolume v = cloudLayerMarch(p, q, d, up);
#if AOAS_CLOUD_AIR_SHADOW
  Real strength = clamp(q.cloudAirShadow.x, Real(0), Real(1));
  if (!(strength > Real(0))) return v;
  Real R = p.planetRadius;
  Real h = max(p.viewerAltitude, Real(0));
  Real mu = clamp(dot(d, up), Real(-1), Real(1));
  Real diffuse = Real(1) / (Real(1) + kCloudDiffusionSlope * q.cloudOpticalDepth * kCloudMeanMask * kCloudMeanProfile);
  RaySegment ray = atmosphereSegment(R, p.atmosphereHeight, h, mu);
  if (!ray.valid) return v;
  Real2 f = cloudAirShadowAlong(p, q, d, up, ray.tEnd, v.distance, diffuse);
  if (v.alpha > Real(0)) v.airShadow = mix(Real(1), f.y, strength);
  if (v.alpha < Real(0.999)) v.skyShadow = mix(Real(1), f.x, strength);
#endif
  return v;
}

// The atmosphere's transmittance along d from the viewer (altitude h, zenith cosine mu) over
// distance t: six samples of the style's extinction, warped towards the viewer.
Real3 cloudAirTransmittance(IN(SkyParams) p, Real h, Real mu, Real t) {
  Real3 depth = Real3(0);
  for (int i = 0; i < 6; ++i) {
    Real u0 = Real(i) / Real(6);
    Real u1 = Real(i + 1) / Real(6);
    Real um = (Real(i) + Real(0.5)) / Real(6);
    depth += extinctionAt(p, altitudeAlongRay(p.planetRadius, h, mu, um * um * t)) * ((u1 * u1 - u0 * u0) * t);
  }
  return exp(-depth);
}

// The sky along d with the layer in front of it, seen through the air between: L_sky behind
// the cloud is blocked by its opacity alpha, the cloud's light reaches the viewer through the
// air's transmittance T, and the air in front adds its own in-scattering, from the same tier:
// inscatter(viewer -> cloud) = S(viewer) - T S(cloud). So
//   L = (1 - alpha) L_sky + alpha (S(viewer) - T S(cloud)) + T alpha L_cloud,
// and distant clouds fade into the horizon's haze.
// `fromViewer`: the tier's in-scattering along d from the viewer, S(viewer) (skyRadianceAndInscatter's).
Real3 compositeCloudVolumeFrom(IN(SkyParams) p, IN(Real3) d, IN(Real3) up, IN(Real3) sky, IN(Real3) fromViewer,
                               IN(CloudVolume) c) {
  if (!(c.alpha > Real(0))) return max(sky * c.skyShadow, Real3(0));  // a gap: only the shadow in the air
  Real R = p.planetRadius;
  Real h = max(p.viewerAltitude, Real(0));
  Real mu = clamp(dot(d, up), Real(-1), Real(1));
  Real mu_s = clamp(dot(p.sunDirection, up), Real(-1), Real(1));
  Real nu = clamp(dot(d, p.sunDirection), Real(-1), Real(1));
  RayPoint at = rayPointAt(R, h, mu, mu_s, nu, c.distance);
  Real3 air = cloudAirTransmittance(p, h, mu, c.distance);
  Real3 fromCloud = skySample(p, at.h, at.mu, at.mu_s, nu).inscatter;
  Real3 inFront = max(fromViewer - air * fromCloud, Real3(0)) * c.airShadow;
  return max(sky * ((Real(1) - c.alpha) * c.skyShadow) + c.alpha * (inFront + air * c.radiance), Real3(0));
}

Real3 compositeCloudVolume(IN(SkyParams) p, IN(Real3) d, IN(Real3) up, IN(Real3) sky, IN(CloudVolume) c) {
  if (!(c.alpha > Real(0))) return max(sky * c.skyShadow, Real3(0));
  Real h = max(p.viewerAltitude, Real(0));
  Real3 fromViewer = skySample(p, h, clamp(dot(d, up), Real(-1), Real(1)), clamp(dot(p.sunDirection, up), Real(-1), Real(1)),
                               clamp(dot(d, p.sunDirection), Real(-1), Real(1)))
                         .inscatter;
  return compositeCloudVolumeFrom(p, d, up, sky, fromViewer, c);
}

// ---------------------------------------------------------------------------------------
// Composition

// The sun disk at d (not perturbed), seen through d's own transmittance; 0 where d is
// off the disk (checked first, so the extra sky sample is only paid inside the disk).
Real3 unperturbedSunDisk(IN(SkyParams) p, IN(Real3) d, IN(Real3) up) {
  Real alpha = p.sunAngularRadius;
  if (!(alpha > Real(0))) return Real3(0);
  // sunDisk's own test: the disk and its 5% soft edge end at 1.05 alpha.
  if (angleFromChord(length(d - p.sunDirection)) >= Real(1.05) * alpha) return Real3(0);
  Real h = max(p.viewerAltitude, Real(0));
  SkySample s = skySample(p, h, clamp(dot(d, up), Real(-1), Real(1)), clamp(dot(p.sunDirection, up), Real(-1), Real(1)),
                          clamp(dot(d, p.sunDirection), Real(-1), Real(1)));
  if (s.hitsGround) return Real3(0);
  return sunDisk(p, d, s.transmittance);
}

// The sky with ambiguity: the sky (or ground) of the perturbed direction d', composed as
// skyRadiance composes it but without its sun disk, plus the disk at d itself.
Real3 ambiguousSkyRadiance(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up) {
  Real3 perturbed = ambiguousDirection(q, d);
  Real h = max(p.viewerAltitude, Real(0));
  Real mu_s = clamp(dot(p.sunDirection, up), Real(-1), Real(1));
  // Keep the horizon a clean line: a perturbation that crosses it is mirrored back to d's
  // side (the mirror image is nearer d, so the radius still holds), so sky never speckles
  // the ground and ground never the sky.
  Real muHorizon = horizonCosine(tierPlanetRadius(p), h);
  Real sideD = dot(d, up) - muHorizon;
  Real sideP = dot(perturbed, up) - muHorizon;
  if (sideD * sideP < Real(0)) perturbed = normalize(perturbed - up * (Real(2) * sideP));
  SkySample s = skySample(p, h, clamp(dot(perturbed, up), Real(-1), Real(1)), mu_s,
                          clamp(dot(perturbed, p.sunDirection), Real(-1), Real(1)));
  Real3 horizonInscatter = Real3(0);
  if (s.hitsGround && groundModeOf(p) == kGroundHorizon) {
    Real3 dh = horizonDirection(perturbed, up, horizonCosine(tierPlanetRadius(p), h));
    horizonInscatter = skySample(p, h, clamp(dot(dh, up), Real(-1), Real(1)), mu_s,
                                 clamp(dot(dh, p.sunDirection), Real(-1), Real(1))).inscatter;
  }
  // composeRadiance draws the disk through s.transmittance on sky rays: zero it there
  // (ground rays keep theirs, it attenuates the lit ground).
  if (!s.hitsGround) s.transmittance = Real3(0);
  return composeRadiance(p, perturbed, s, horizonInscatter) + unperturbedSunDisk(p, d, up);
}

// ---------------------------------------------------------------------------------------
// The cloud panorama: the layer over the whole sphere in a table, for hosts that draw many views
// of one style (the editor's camera, dome and cross views; the three.js runtime), so that turning
// the camera costs a lookup, not a march. Texel (u, v): u the azimuth (0 at -Z, 0.25 at +X), v
// the elevation warped as t = 2v - 1, elevation = sign(t) t^2 90 degrees, so that rows crowd
// towards the horizon, where the layer is foreshortened. Each texel holds the layer along its
// direction composited over a black sky, premultiplied (compositeCloudVolume with sky 0), and its
// opacity; the sky behind is added per pixel: L = L_sky (1 - alpha) + rgb.
Real3 cloudPanoramaDirection(IN(Real2) uv) {
  Real t = Real(2) * uv.y - Real(1);
  Real el = sign(t) * t * t * Real(0.5) * kPi;
  Real az = Real(2) * kPi * uv.x;
  return Real3(sin(az) * cos(el), sin(el), -cos(az) * cos(el));
}

// Where d lies in the panorama, in [0, 1)^2 (cloudPanoramaDirection's inverse).
Real2 cloudPanoramaUv(IN(Real3) d) {
  Real el = asin(clamp(d.y, Real(-1), Real(1)));
  Real t = sign(el) * sqrt(abs(el) / (Real(0.5) * kPi));
  Real az = atan(d.x, -d.z);
  return Real2(fract(az / (Real(2) * kPi) + Real(1)), Real(0.5) * (t + Real(1)));
}

// One texel's content: the layer along d over a black sky (premultiplied) and its opacity.
Real4 cloudPanoramaTexel(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up) {
  CloudVolume v = cloudLayerVolume(p, q, d, up);
  Real3 over = (v.alpha > Real(0)) ? compositeCloudVolume(p, d, up, Real3(0), v) : Real3(0);
  // The sky behind is kept (1 - alpha) times, and of that the layer's shadow in the air keeps skyShadow.
  return Real4(over, Real(1) - (Real(1) - v.alpha) * v.skyShadow);
}

#if defined(AOAS_CLOUD_PANORAMA) && AOAS_CLOUD_PANORAMA && !defined(__cplusplus)
// The host's panorama (AOAS_CLOUD_PANORAMA 1: uPanoramaRows rows filled so far, from v = 0;
// 2: complete), filtered bilinearly here from the texels of the table (uPanoramaSize); w < 0
// where a row the filter needs is not filled yet (the layer is then marched). The aoas tool's
// exports define no panorama: they always march.
uniform highp sampler2D uCloudPanorama;
uniform vec2 uPanoramaSize;
uniform float uPanoramaRows;
Real4 cloudPanoramaLookup(IN(Real3) d) {
  vec2 texel = cloudPanoramaUv(d) * uPanoramaSize - 0.5;
  vec2 cell = floor(texel);
  vec2 f = texel - cell;
  int w = int(uPanoramaSize.x);
  int h = int(uPanoramaSize.y);
  int y0 = clamp(int(cell.y), 0, h - 1);
  int y1 = clamp(int(cell.y) + 1, 0, h - 1);
  if (float(max(y0, y1)) >= uPanoramaRows) return vec4(-1.0);
  int x0 = (int(cell.x) % w + w) % w;
  int x1 = (x0 + 1) % w;
  vec4 a = mix(texelFetch(uCloudPanorama, ivec2(x0, y0), 0), texelFetch(uCloudPanorama, ivec2(x1, y0), 0), f.x);
  vec4 b = mix(texelFetch(uCloudPanorama, ivec2(x0, y1), 0), texelFetch(uCloudPanorama, ivec2(x1, y1), 0), f.x);
  return mix(a, b, f.y);
}
#endif
#if defined(AOAS_CLOUD_PANORAMA_BAKE) && AOAS_CLOUD_PANORAMA_BAKE && !defined(__cplusplus)
uniform vec2 uPanoramaSize;  // the table being filled, one texel per fragment
#endif

// The entry point: radiance from direction d (unit, style frame) with local up `up`,
// with the pattern layer. With no ambiguity and no clouds it is skyRadiance(p, d, up),
// bit for bit.
Real3 patternedSkyRadiance(IN(SkyParams) p, IN(PatternParams) q, IN(Real3) d, IN(Real3) up) {
  Real3 L;
  // The sky's own in-scattering along d, for the cloud layer's composite (unless perturbed).
  Real3 inscatter = Real3(0);
  bool unperturbed = true;
#if AOAS_ENABLE_AMBIGUITY
  if (q.ambiguityRadius > Real(0)) {
    L = ambiguousSkyRadiance(p, q, d, up);
    unperturbed = false;
  } else {
    L = skyRadianceAndInscatter(p, d, up, inscatter);
  }
#else
  L = skyRadianceAndInscatter(p, d, up, inscatter);
#endif
#if AOAS_ENABLE_CLOUDS
  if (q.cloudsEnabled != 0) {
#if AOAS_CLOUD_LAYER
    if (q.cloudProjection == kCloudProjectionLayer) {
#if defined(AOAS_CLOUD_PANORAMA) && AOAS_CLOUD_PANORAMA == 2
      // The table is complete: the march is not compiled in at all.
      Real4 complete = cloudPanoramaLookup(d);
      return max(L * (Real(1) - complete.w) + Real3(complete), Real3(0));
#elif defined(AOAS_CLOUD_PANORAMA) && AOAS_CLOUD_PANORAMA
      Real4 panorama = cloudPanoramaLookup(d);
      if (panorama.w >= Real(0)) return max(L * (Real(1) - panorama.w) + Real3(panorama), Real3(0));
#endif
      CloudVolume v = cloudLayerVolume(p, q, d, up);
      if (v.alpha > Real(0) || v.skyShadow < Real(1))
        L = unperturbed ? compositeCloudVolumeFrom(p, d, up, L, inscatter, v) : compositeCloudVolume(p, d, up, L, v);
      return L;
    }
#endif
    CloudLayer c = cloudLayer(p, q, d, up);
    if (c.alpha > Real(0)) L = compositeCloudLayer(L, c);
  }
#endif
  return L;
}

#endif  // AOAS_PATTERN_GLSL
