// Style -> the shader's parameters: SkyParams (a struct uniform) and PatternParams (a std140
// uniform block), as the aoas tool's host code makes them (sky_core/src/sky_params.cpp and
// pattern.cpp; the constants are the shaders' own, shaders/*_types.glsl). The tests compare what
// this writes with what `aoas params` prints for every preset, field by field.

import { msTable, tierDefaults } from '../generated/aoas-generated.js';
import { own } from './style.js';

const DEG = Math.PI / 180;

// Model ids and limits (shaders/sky_types.glsl, pattern_types.glsl, sky_core/style.h, lut.h).
export const kModelOneil = 0;
export const kModelIntegrated = 1;
export const kModelLut = 2;
// Name -> id tables, looked up by style strings: without a prototype, so that no name
// ("constructor", "__proto__") finds anything but the ids listed.
const table = (entries) => Object.freeze(Object.assign(Object.create(null), entries));
const kGround = table({ lit: 0, horizon: 1, color: 2 });
const kTone = table({ exposure: 0, reinhard: 1, aces: 2, linear: 3 });
const kMinSamples = 1;
const kMaxSamples = 1024;
// The multiple-scattering table's size: sky_core/include/sky_core/lut.h's kMsTableWidth/Height
// (generated).
export const kMsTableWidth = msTable.width;
export const kMsTableHeight = msTable.height;
const kMaxCloudBlobs = 128;
const kMaxCloudSplines = 64;
const kMaxCloudVertices = 512;
const kMaxCloudOctaves = 8;
const kCloudOpticalDepthPerDensity = 3;
const kCloudFill = table({ none: 0, referenceOutside: 1, referenceInside: 2 });
const kSplineSegmentsPerSpan = 16;
const kMinPatternAngleDeg = 1e-3;
const kMaxLatticeCoordinate = 65536;
const kSamePointChord = 1e-6;
const kTierDefaults = table(tierDefaults);  // sky_core/include/sky_core/style.h's, generated
// The cloud tiers (sky_core/src/pattern.cpp's cloudTierSettings): [id, view step scale, shadow
// steps]; "auto" is resolved before the parameters are made (auto.js), unresolved it is balanced.
const kCloudTiers = table({ full: [0, 2, 3], balanced: [1, 1, 3], fast: [2, 0.5, 2] });

export function toneOperatorId(name) {
  return kTone[name] ?? 0;
}

const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const mul = (a, b) => [a[0] * b[0], a[1] * b[1], a[2] * b[2]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const length = (a) => Math.sqrt(dot(a, a));
const normalize = (a) => scale(a, 1 / length(a));
const clamp = (v, lo, hi) => Math.min(Math.max(v, lo), hi);

export function directionFromAzimuthElevation(azimuthDeg, elevationDeg) {
  const az = azimuthDeg * DEG;
  const el = elevationDeg * DEG;
  return [Math.sin(az) * Math.cos(el), Math.sin(el), -Math.cos(az) * Math.cos(el)];
}

function exponentialColumn(scaleHeight, top) {
  return scaleHeight * -Math.expm1(-top / scaleHeight);
}

function ozoneColumn(o, top) {
  const halfWidth = 0.5 * o.widthKm;
  if (!o.enabled || halfWidth <= 0) return 0;
  const a = o.peakAltitudeKm - halfWidth;
  const c = o.peakAltitudeKm;
  const b = o.peakAltitudeKm + halfWidth;
  const upTo = (h) => {
    if (h <= a) return 0;
    if (h <= c) return (0.5 * (h - a) * (h - a)) / halfWidth;
    if (h <= b) return halfWidth - (0.5 * (b - h) * (b - h)) / halfWidth;
    return halfWidth;
  };
  return upTo(top) - upTo(0);
}

// shaders/sky_model.glsl's oneilScale / oneilDepthUp (T * scale(1) * 1), in double like the host.
function oneilColumn(top) {
  const x = 0;
  return top * 0.25 * Math.exp(-0.00287 + x * (0.459 + x * (3.83 + x * (-6.8 + x * 5.25))));
}

// The SkyParams struct uniform's value for three.js (plain numbers and [r, g, b] arrays). The
// ground ambient and the multiple-scattering table size are filled in by the runtime after its
// bakes (AoasSky), as the host's evaluator fills them after its own.
export function makeSkyParams(style, tier) {
  const a = style.atmosphere;
  const s = style.scattering;
  const [defaultView, defaultLight] = kTierDefaults[tier];
  const samples = (n) => clamp(n, kMinSamples, kMaxSamples);
  const ozone = a.ozone.enabled && a.ozone.widthKm > 0;
  const top = a.atmosphereHeightKm;
  const column = oneilColumn(top);
  const rayleighColumn = exponentialColumn(a.rayleighScaleHeightKm, top);
  const mieColumn = exponentialColumn(a.mieScaleHeightKm, top);
  const mieExtinction = add(s.miePerKm, s.mieAbsorptionPerKm);
  const oneilRayleigh = scale(s.rayleighPerKm, rayleighColumn / column);
  const ozoneDepth = ozone ? ozoneColumn(a.ozone, top) : 0;
  const sunIlluminance = scale(style.sun.color, style.sun.intensity);
  const ground = style.ground;
  const reflectance = own(ground, 'albedo') ?? ground.color;
  return {
    model: tier === 'oneil' ? kModelOneil : tier === 'lut' ? kModelLut : kModelIntegrated,
    viewSamples: samples(own(style.render, 'viewSamples') ?? defaultView),
    lightSamples: samples(own(style.render, 'lightSamples') ?? defaultLight),
    groundMode: kGround[ground.mode],
    transmittanceWidth: style.render.transmittanceWidth,
    transmittanceHeight: style.render.transmittanceHeight,
    viewTableWidth: 0,
    viewTableHeight: 0,
    viewTableMuS: 0,
    msTableWidth: 0,
    msTableHeight: 0,
    multipleScattering: clamp(a.multipleScattering, 0, 2),
    planetRadius: a.planetRadiusKm,
    atmosphereHeight: a.atmosphereHeightKm,
    rayleighScaleHeight: a.rayleighScaleHeightKm,
    mieScaleHeight: a.mieScaleHeightKm,
    ozoneCenter: a.ozone.peakAltitudeKm,
    ozoneHalfWidth: ozone ? 0.5 * a.ozone.widthKm : 0,
    viewerAltitude: Math.max(style.viewer.altitudeKm, 0),
    mieG: clamp(s.mieAnisotropy, -0.999, 0.999),
    rayleighScattering: [...s.rayleighPerKm],
    mieScattering: [...s.miePerKm],
    mieExtinction,
    ozoneAbsorption: ozone ? [...a.ozone.absorptionPerKm] : [0, 0, 0],
    oneilRayleigh,
    oneilMieScattering: scale(s.miePerKm, mieColumn / column),
    oneilExtinction: add(add(oneilRayleigh, scale(mieExtinction, mieColumn / column)), scale(ozone ? a.ozone.absorptionPerKm : [0, 0, 0], ozoneDepth / column)),
    sunIlluminance,
    sunDirection: directionFromAzimuthElevation(style.sun.azimuthDeg, style.sun.elevationDeg),
    sunAngularRadius: style.sun.disk.angularRadiusDeg * DEG,
    sunLimbDarkening: clamp(style.sun.disk.limbDarkening, 0, 1),
    sunDiskRadiance: style.sun.disk.visible ? scale(sunIlluminance, style.sun.disk.intensity) : [0, 0, 0],
    groundColor: [...(ground.mode === 'lit' ? reflectance : ground.color)],
    groundAlbedo: [...reflectance],
    groundAmbient: [0, 0, 0],
  };
}

// ---------------------------------------------------------------------------------------
// The pattern layer (sky_core/src/pattern.cpp).

const bounded = (v, lo, hi, ifNaN) => (Number.isNaN(v) ? ifNaN : clamp(v, lo, hi));
const angleRad = (degrees) => bounded(degrees, kMinPatternAngleDeg, 180, kMinPatternAngleDeg) * DEG;
const shapeStrength = (shape) => bounded(own(shape, 'strength') ?? 1, 0, 1e3, 0);
const shapeVisible = (shape) => shape.points.length > 0 && shapeStrength(shape) > 0;
const shapePoint = (p) => directionFromAzimuthElevation(p.azimuthDeg, p.elevationDeg);
const angleFromChord = (chord) => 2 * Math.asin(Math.min(chord * 0.5, 1));
const angleBetween = (a, b) => angleFromChord(length(sub(a, b)));

export function ambiguityEnabled(style) {
  return style.ambiguity.radiusDeg > 0;
}

export function cloudsEnabled(style) {
  const c = style.clouds;
  if (!(c.density > 0)) return false;
  if (c.coverage > 0) return true;
  return c.shapes.some(shapeVisible);
}

function mergeRepeatedPoints(points, closed) {
  const distinct = [];
  for (const p of points) if (distinct.length === 0 || length(sub(p, distinct[distinct.length - 1])) > kSamePointChord) distinct.push(p);
  while (closed && distinct.length > 1 && length(sub(distinct[distinct.length - 1], distinct[0])) <= kSamePointChord) distinct.pop();
  return distinct;
}

function centripetalCatmullRom(p0, p1, p2, p3, u) {
  const t0 = 0;
  const t1 = t0 + Math.sqrt(length(sub(p1, p0)));
  const t2 = t1 + Math.sqrt(length(sub(p2, p1)));
  const t3 = t2 + Math.sqrt(length(sub(p3, p2)));
  const t = t1 + u * (t2 - t1);
  const lerp = (a, b, ta, tb) => (tb - ta > 0 ? add(scale(a, (tb - t) / (tb - ta)), scale(b, (t - ta) / (tb - ta))) : a);
  const a1 = lerp(p0, p1, t0, t1);
  const a2 = lerp(p1, p2, t1, t2);
  const a3 = lerp(p2, p3, t2, t3);
  const b1 = lerp(a1, a2, t0, t2);
  const b2 = lerp(a2, a3, t1, t3);
  return lerp(b1, b2, t1, t2);
}

function thinPoints(points, closed, count) {
  const n = points.length;
  if (count >= n) return points;
  const kept = [];
  for (let i = 0; i < count; ++i) {
    const index = closed ? Math.floor((i * n) / count) : Math.round((i * (n - 1)) / Math.max(count - 1, 1));
    kept.push(points[index]);
  }
  return kept;
}

const spansOf = (distinct, closed) => (distinct < 2 ? 0 : closed ? distinct : distinct - 1);

function inverseArcSine(a, b) {
  const s = length(cross(a, b));
  return s > 1e-9 ? 1 / s : 0;
}

function tessellateCloudSpline(points, closed, segmentsPerSpan) {
  const unit = points.filter((p) => length(p) > 0).map(normalize);
  const c = mergeRepeatedPoints(unit, closed);
  const n = c.length;
  if (n === 0) return [];
  if (n === 1) return [c[0], c[0]];
  const k = clamp(segmentsPerSpan, 1, kSplineSegmentsPerSpan);
  const at = (i) => {
    if (closed) return c[((i % n) + n) % n];
    if (i < 0) return sub(scale(c[0], 2), c[1]);
    if (i >= n) return sub(scale(c[n - 1], 2), c[n - 2]);
    return c[i];
  };
  const spans = spansOf(n, closed);
  const out = [];
  for (let span = 0; span < spans; ++span) {
    const p0 = at(span - 1);
    const p1 = at(span);
    const p2 = at(span + 1);
    const p3 = at(span + 2);
    for (let j = 0; j < k; ++j) {
      if (j === 0) {
        out.push(p1);
        continue;
      }
      const onCurve = centripetalCatmullRom(p0, p1, p2, p3, j / k);
      if (length(onCurve) > 1e-6) out.push(normalize(onCurve));
    }
  }
  out.push(closed ? c[0] : c[n - 1]);
  return out;
}

// shaders/pattern.glsl's chordSquaredToArc and arcsCross, in double as the host runs them.
function chordSquaredToArc(d, a, b, abNormal, inverseSine) {
  const toA = sub(d, a);
  const toB = sub(d, b);
  let nearest = Math.min(dot(toA, toA), dot(toB, toB));
  if (inverseSine > 0) {
    const da = dot(d, a);
    const db = dot(d, b);
    const ab = dot(a, b);
    if (db - ab * da >= 0 && da - ab * db >= 0) {
      const s = Math.min(Math.abs(dot(d, abNormal)) * inverseSine, 1);
      nearest = Math.min(nearest, (2 * s * s) / (1 + Math.sqrt(1 - s * s)));
    }
  }
  return nearest;
}

function arcsCross(d, m, dmNormal, a, b, abNormal) {
  const sa = dot(dmNormal, a);
  const sb = dot(dmNormal, b);
  if (sa > 0 === sb > 0) return false;
  const sd = dot(abNormal, d);
  const sm = dot(abNormal, m);
  if (sd > 0 === sm > 0) return false;
  const onAB = add(scale(a, Math.abs(sb)), scale(b, Math.abs(sa)));
  const onDM = add(scale(d, Math.abs(sm)), scale(m, Math.abs(sd)));
  return dot(onAB, onDM) > 0;
}

function oddCrossings(vertices, d, m) {
  const dm = cross(d, m);
  let odd = false;
  for (let i = 0; i + 1 < vertices.length; ++i) if (arcsCross(d, m, dm, vertices[i], vertices[i + 1], cross(vertices[i], vertices[i + 1]))) odd = !odd;
  return odd;
}

function angleToPolyline(vertices, d) {
  let nearest = 4;
  for (let i = 0; i + 1 < vertices.length; ++i) {
    const a = vertices[i];
    const b = vertices[i + 1];
    nearest = Math.min(nearest, chordSquaredToArc(d, a, b, cross(a, b), inverseArcSine(a, b)));
  }
  return angleFromChord(Math.sqrt(nearest));
}

function fillReference(vertices, axis) {
  const helper = Math.abs(axis[0]) < 0.6 ? [1, 0, 0] : [0, 0, 1];
  const e1 = normalize(cross(axis, helper));
  const e2 = cross(axis, e1);
  let best = e1;
  let bestClearance = -1;
  const kCandidates = 16;
  for (let k = 0; k < kCandidates / 2; ++k) {  // m and -m tie: the half circle (pattern.cpp)
    const phi = (2 * Math.PI * k) / kCandidates;
    const m = add(scale(e1, Math.cos(phi)), scale(e2, Math.sin(phi)));
    const clearance = Math.min(angleToPolyline(vertices, m), angleToPolyline(vertices, scale(m, -1)));
    if (clearance > bestClearance) {
      bestClearance = clearance;
      best = m;
    }
  }
  return { direction: best, inside: oddCrossings(vertices, best, scale(axis, -1)) };
}

function packSplines(style, q) {
  const shapes = [];
  const controls = [];
  for (const shape of style.clouds.shapes) {
    if (shape.kind !== 'spline' || !shapeVisible(shape)) continue;
    if (shapes.length === kMaxCloudSplines) continue;
    controls.push(mergeRepeatedPoints(shape.points.map(shapePoint), own(shape, 'closed') ?? false));
    shapes.push(shape);
  }
  let totalSpans = 0;
  shapes.forEach((s, i) => (totalSpans += spansOf(controls[i].length, own(s, 'closed') ?? false)));
  const dots = controls.filter((c) => c.length === 1).length;
  const room = kMaxCloudVertices - shapes.length - dots;
  const segmentsPerSpan = totalSpans > 0 ? clamp(Math.floor(room / totalSpans), 1, kSplineSegmentsPerSpan) : 1;
  if (totalSpans > room) {
    shapes.forEach((s, i) => {
      const closed = own(s, 'closed') ?? false;
      const spans = spansOf(controls[i].length, closed);
      if (spans === 0) return;
      const keptSpans = Math.max(1, Math.floor((spans * room) / totalSpans));
      if (keptSpans < spans) controls[i] = thinPoints(controls[i], closed, closed ? Math.max(keptSpans, 2) : keptSpans + 1);
    });
  }
  let vertexCount = 0;
  shapes.forEach((shape, i) => {
    const closed = own(shape, 'closed') ?? false;
    const vertices = tessellateCloudSpline(controls[i], closed, segmentsPerSpan);
    const n = vertices.length;
    if (n === 0 || vertexCount + n > kMaxCloudVertices) return;
    const halfWidth = 0.5 * angleRad(own(shape, 'widthDeg') ?? 3);
    let sum = [0, 0, 0];
    for (let v = 0; v < (closed ? n - 1 : n); ++v) sum = add(sum, vertices[v]);
    const hasMean = length(sum) > 1e-6 * n;
    const axis = hasMean ? normalize(sum) : [0, 1, 0];
    let coneRadius = 0;
    for (const v of vertices) coneRadius = Math.max(coneRadius, angleBetween(axis, v));
    coneRadius += halfWidth + 1e-4;
    const coneCosine = hasMean && coneRadius < 0.5 * Math.PI ? Math.cos(coneRadius) : -2;
    const s = q.cloudSplineCount++;
    q.cloudSplineSpans[s] = [vertexCount, n, halfWidth, shapeStrength(shape)];
    q.cloudSplineBounds[s] = [...axis, coneCosine];
    let fillMode = kCloudFill.none;
    let reference = [0, 1, 0];
    if (closed && own(shape, 'fill') && n >= 3) {
      const r = fillReference(vertices, axis);
      reference = r.direction;
      fillMode = r.inside ? kCloudFill.referenceInside : kCloudFill.referenceOutside;
    }
    q.cloudSplineFill[s] = [...reference, fillMode];
    for (let v = 0; v < n; ++v) q.cloudVertices[vertexCount + v] = [...vertices[v], v + 1 < n ? inverseArcSine(vertices[v], vertices[v + 1]) : 0];
    vertexCount += n;
  });
}

function packBlobs(style, q) {
  for (const shape of style.clouds.shapes) {
    if (shape.kind !== 'points' || !shapeVisible(shape)) continue;
    for (const p of shape.points) {
      if (q.cloudBlobCount === kMaxCloudBlobs) continue;
      const i = q.cloudBlobCount++;
      q.cloudBlobs[i] = [...shapePoint(p), angleRad(own(shape, 'radiusDeg') ?? 5)];
      q.cloudBlobStrengths[i >> 2][i & 3] = shapeStrength(shape);
    }
  }
}

const zeros = (n) => Array.from({ length: n }, () => [0, 0, 0, 0]);

// The PatternParams struct as plain values (pattern.cpp's makePatternParams). The layer's two
// ambient colours are filled in by the runtime from the sky it draws (AoasSky).
export function makePatternParams(style) {
  const q = {
    ambiguityRadius: 0,
    ambiguityFrequency: 0,
    ambiguitySeed: 0,
    cloudsEnabled: 0,
    cloudCoverage: 0,
    cloudOpticalDepth: 0,
    cloudFrequency: 0,
    cloudEdgeWidth: 0,
    cloudSeed: 0,
    cloudOctaves: 0,
    cloudBlobCount: 0,
    cloudSplineCount: 0,
    cloudTint: [0, 0, 0, 0],
    cloudProjection: 0,
    cloudType: 0,
    cloudBaseKm: 0,
    cloudThicknessKm: 0,
    cloudStepScale: 0,
    cloudShadowSteps: 0,
    cloudTier: 0,
    cloudNoise: 0,
    cloudWind: [0, 0, 0, 0],
    cloudAmbientTop: [0, 0, 0, 0],
    cloudAmbientBottom: [0, 0, 0, 0],
    cloudAirShadow: [0, 0, 0, 0],
    cloudBlobs: zeros(kMaxCloudBlobs),
    cloudBlobStrengths: zeros(kMaxCloudBlobs / 4),
    cloudVertices: zeros(kMaxCloudVertices),
    cloudSplineSpans: zeros(kMaxCloudSplines),
    cloudSplineBounds: zeros(kMaxCloudSplines),
    cloudSplineFill: zeros(kMaxCloudSplines),
  };
  const a = style.ambiguity;
  q.ambiguityRadius = ambiguityEnabled(style) ? bounded(a.radiusDeg, 0, 180, 0) * DEG : 0;
  q.ambiguityFrequency = Math.min(1 / angleRad(a.grainDeg), kMaxLatticeCoordinate);
  q.ambiguitySeed = a.seed >>> 0;
  const c = style.clouds;
  q.cloudOctaves = clamp(c.complexity, 1, kMaxCloudOctaves);
  q.cloudCoverage = bounded(c.coverage, 0, 1, 0);
  q.cloudOpticalDepth = kCloudOpticalDepthPerDensity * bounded(c.density, 0, 1e4, 0);
  q.cloudFrequency = Math.min(1 / angleRad(c.scaleDeg), kMaxLatticeCoordinate / 2 ** (q.cloudOctaves - 1));
  q.cloudEdgeWidth = bounded(c.softness, 1e-3, 1, 1);
  q.cloudSeed = c.seed >>> 0;
  q.cloudTint = [bounded(c.color[0], 0, 1e6, 0), bounded(c.color[1], 0, 1e6, 0), bounded(c.color[2], 0, 1e6, 0), 1];
  q.cloudProjection = c.projection === 'layer' ? 1 : 0;
  q.cloudType = c.type === 'cumulus' ? 1 : c.type === 'cirrus' ? 2 : 0;
  q.cloudNoise = c.noise === 'baked' ? 1 : 0;
  q.cloudBaseKm = bounded(c.layer.baseKm, 0, 1e3, 1.5);
  q.cloudThicknessKm = bounded(c.layer.thicknessKm, 0.01, 100, 1.5);
  const tier = kCloudTiers[own(style.render, 'cloudTier')] ?? kCloudTiers.balanced;
  q.cloudTier = tier[0];
  q.cloudStepScale = tier[1];
  q.cloudShadowSteps = tier[2];
  const featureKm = Math.max((q.cloudBaseKm + 0.5 * q.cloudThicknessKm) * angleRad(c.scaleDeg), 1e-3);
  const wind = bounded(c.windDeg, -360, 360, 0) * DEG;
  q.cloudWind = [Math.sin(wind), 0, -Math.cos(wind), 1 / featureKm];
  // The layer's shadow in the air: only a layer casts one (pattern.cpp's makePatternParams).
  const shadows = style.atmosphere.cloudShadows;
  q.cloudAirShadow = [shadows.enabled && c.projection === 'layer' ? bounded(shadows.strength, 0, 1, 0) : 0, 0, 0, 0];
  if (cloudsEnabled(style)) {
    packBlobs(style, q);
    packSplines(style, q);
    q.cloudsEnabled = q.cloudCoverage > 0 || q.cloudBlobCount > 0 || q.cloudSplineCount > 0 ? 1 : 0;
  }
  roundVerticesToFloat(q);
  return q;
}

// As the host's toFloat (pattern.cpp): the vertices are renormalised after rounding to float
// and each 1 / |a x b| recomputed from the rounded vectors, in float, so the shader's sines match
// the vectors it reads (a short segment's 1 / sine is sensitive to the last bit).
function roundVerticesToFloat(q) {
  const f = Math.fround;
  const fdot = (a, b) => f(f(f(a[0] * b[0]) + f(a[1] * b[1])) + f(a[2] * b[2]));
  for (let i = 0; i < q.cloudVertices.length; ++i) {
    const v = q.cloudVertices[i];
    let x = [f(v[0]), f(v[1]), f(v[2])];
    const len = f(Math.sqrt(fdot(x, x)));
    if (len > 0) {
      const inv = f(1 / len);
      x = x.map((c) => f(c * inv));
    }
    q.cloudVertices[i] = [...x, f(v[3])];
  }
  for (let s = 0; s < q.cloudSplineCount; ++s) {
    const first = q.cloudSplineSpans[s][0];
    const count = q.cloudSplineSpans[s][1];
    for (let v = first; v + 1 < first + count; ++v) {
      const a = q.cloudVertices[v];
      const b = q.cloudVertices[v + 1];
      const c = [f(f(a[1] * b[2]) - f(a[2] * b[1])), f(f(a[2] * b[0]) - f(a[0] * b[2])), f(f(a[0] * b[1]) - f(a[1] * b[0]))];
      const sine = f(Math.sqrt(fdot(c, c)));
      q.cloudVertices[v][3] = q.cloudVertices[v][3] > 0 && sine > 0 ? f(1 / sine) : 0;
    }
  }
}

// The PatternParams block in std140 (the C++ layout, sky_core/pattern.h asserts it): 13984 bytes.
export const kPatternBlockBytes = 13984;
export function packPatternBlock(q, target = new ArrayBuffer(kPatternBlockBytes)) {
  const view = new DataView(target);
  let offset = 0;
  const f = (v) => {
    view.setFloat32(offset, v, true);
    offset += 4;
  };
  const i = (v) => {
    view.setInt32(offset, v, true);
    offset += 4;
  };
  const u = (v) => {
    view.setUint32(offset, v >>> 0, true);
    offset += 4;
  };
  const v4 = (v) => v.forEach(f);
  f(q.ambiguityRadius);
  f(q.ambiguityFrequency);
  u(q.ambiguitySeed);
  i(q.cloudsEnabled);
  f(q.cloudCoverage);
  f(q.cloudOpticalDepth);
  f(q.cloudFrequency);
  f(q.cloudEdgeWidth);
  u(q.cloudSeed);
  i(q.cloudOctaves);
  i(q.cloudBlobCount);
  i(q.cloudSplineCount);
  v4(q.cloudTint);
  i(q.cloudProjection);
  i(q.cloudType);
  f(q.cloudBaseKm);
  f(q.cloudThicknessKm);
  f(q.cloudStepScale);
  i(q.cloudShadowSteps);
  i(q.cloudTier);
  i(q.cloudNoise);
  v4(q.cloudWind);
  v4(q.cloudAmbientTop);
  v4(q.cloudAmbientBottom);
  v4(q.cloudAirShadow);
  for (const key of ['cloudBlobs', 'cloudBlobStrengths', 'cloudVertices', 'cloudSplineSpans', 'cloudSplineBounds', 'cloudSplineFill'])
    q[key].forEach(v4);
  if (offset !== kPatternBlockBytes) throw new Error(`PatternParams packed to ${offset} bytes, expected ${kPatternBlockBytes}`);
  return target;
}

// The shader features a style compiles in (export/src/shader_assembly.cpp's shaderFeaturesFor).
export function shaderFeatures(style, tier) {
  const s = style.scattering;
  const a = style.atmosphere;
  const clouds = cloudsEnabled(style);
  const R = a.planetRadiusKm;
  const h = Math.max(style.viewer.altitudeKm, 0);
  const longest = Math.sqrt(h * (2 * R + h)) + Math.sqrt(a.atmosphereHeightKm * (2 * R + a.atmosphereHeightKm));
  const muS = Math.sin(style.sun.elevationDeg * DEG);
  return {
    tier: tier === 'oneil' ? kModelOneil : tier === 'lut' ? kModelLut : kModelIntegrated,
    ambiguity: ambiguityEnabled(style),
    clouds,
    cloudLayer: clouds && style.clouds.projection === 'layer',
    cloudAirShadow: clouds && style.clouds.projection === 'layer' && a.cloudShadows.enabled && a.cloudShadows.strength > 0,
    cloudNoise: clouds && style.clouds.projection === 'layer' && style.clouds.noise === 'baked',
    mie: [0, 1, 2].some((k) => s.miePerKm[k] !== 0 || s.mieAbsorptionPerKm[k] !== 0),
    ozone: a.ozone.enabled && a.ozone.widthKm > 0,
    planetShadow: tier !== 'oneil' && !((R + h) * muS >= 1.001 * longest + 1e-3),
    multipleScattering: a.multipleScattering > 0,
    groundMode: kGround[style.ground.mode],
  };
}

export const _testing = { mul, sub };
