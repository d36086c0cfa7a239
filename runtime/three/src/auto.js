// render.model "auto": the aoas tool's rule (sky_core/src/auto_tier.cpp, docs/model.md), run
// with the tool's constants (generated from sky_core/include/sky_core/auto_tier.h) on this
// GPU's evaluation of the same probe. The candidates, cheapest first, are oneil, lut at
// kLutFastSamples and lut at kLutPreciseSamples; each is evaluated on the probe directions (a
// small transmittance table, no sun disk, the style's pattern) and compared with a proxy, lut at
// kProxySamples: its predicted error is the larger RMS relative disagreement over the sky and
// the horizon band, x kProxyErrorScale, plus kProxyBoundPercent. The first within
// render.maxErrorPercent is chosen; with none, lut at kProxySamples. No reference is run.
import { autoRule as R } from '../generated/aoas-generated.js';
import { cloudsEnabled, directionFromAzimuthElevation, makePatternParams, makeSkyParams } from './params.js';

const DEG = Math.PI / 180;

// sky_core/src/accuracy.cpp's skyDirections: a golden-angle spiral above 5 degrees, uniform in
// solid angle.
export function skyDirections(count) {
  const minY = Math.sin(5 * DEG);
  const golden = Math.PI * (3 - Math.sqrt(5));
  const dirs = [];
  for (let i = 0; i < count; ++i) {
    const y = minY + ((1 - minY) * (i + 0.5)) / count;
    const r = Math.sqrt(1 - y * y);
    const phi = golden * i;
    dirs.push([r * Math.cos(phi), y, r * Math.sin(phi)]);
  }
  return dirs;
}

// accuracy.cpp's horizonBandDirections: `azimuths` x `elevations` from -5 to +5 degrees.
export function horizonBandDirections(azimuths, elevations) {
  const dirs = [];
  for (let j = 0; j < elevations; ++j) {
    const el = elevations === 1 ? 0 : (-5 + (10 * j) / (elevations - 1)) * DEG;
    for (let i = 0; i < azimuths; ++i) {
      const az = (2 * Math.PI * (i + 0.5)) / azimuths;
      dirs.push([Math.sin(az) * Math.cos(el), Math.sin(el), -Math.cos(az) * Math.cos(el)]);
    }
  }
  return dirs;
}

// accuracy.cpp's relativeErrors(...).rms in per cent: per direction the largest channel's
// |a - r| / max(r, 1e-3 x the reference's mean), skipping twice the sun's radius around it.
export function rmsRelativePercent(approx, reference, directions, sunDirection, sunAngularRadius) {
  if (!reference.length) return 0;
  let mean = 0;
  for (const r of reference) mean += (r[0] + r[1] + r[2]) / 3;
  mean /= reference.length;
  const floor = Math.max(1e-3 * mean, 1e-30);
  const cosSun = Math.cos(2 * sunAngularRadius);
  let sumSq = 0;
  let count = 0;
  for (let i = 0; i < reference.length && i < approx.length; ++i) {
    const d = directions[i];
    if (sunAngularRadius > 0 && d[0] * sunDirection[0] + d[1] * sunDirection[1] + d[2] * sunDirection[2] > cosSun) continue;
    let e = 0;
    for (let c = 0; c < 3; ++c) e = Math.max(e, Math.abs(approx[i][c] - reference[i][c]) / Math.max(reference[i][c], floor));
    sumSq += e * e;
    ++count;
  }
  return count ? 100 * Math.sqrt(sumSq / count) : 0;
}

// printf's %.<p>g for the reason line.
function g(x, p) {
  if (x === 0 || !Number.isFinite(x)) return String(x);
  const [mantissa, exponent] = x.toExponential(p - 1).split('e');
  const e = Number(exponent);
  if (e >= -4 && e < p) return String(Number(x.toPrecision(p)));
  const m = mantissa.includes('.') ? mantissa.replace(/\.?0+$/, '') : mantissa;
  return `${m}e${e < 0 ? '-' : '+'}${String(Math.abs(e)).padStart(2, '0')}`;
}

export const probeSkyDirections = skyDirections(R.kProbeSkyDirections);
export const probeBandDirections = horizonBandDirections(R.kProbeBandAzimuths, R.kProbeBandElevations);

// The style the candidates are evaluated on: no sample counts of its own, no sun disk, the
// probe's small table.
export function probeStyle(style) {
  const probe = structuredClone(style);
  delete probe.render.viewSamples;
  delete probe.render.lightSamples;
  probe.sun.disk.visible = false;
  probe.render.transmittanceWidth = R.kProbeTableWidth;
  probe.render.transmittanceHeight = R.kProbeTableHeight;
  return probe;
}

// What auto picks for `style`. evaluate(style, tier) -> { sky, band }: the radiance along
// probeSkyDirections and probeBandDirections of `style` drawn with `tier` (its pattern included).
export function chooseAutoTier(style, evaluate) {
  const probe = probeStyle(style);
  const run = (tier, samples) => {
    const s = structuredClone(probe);
    s.render.model = tier;
    if (samples > 0) s.render.viewSamples = samples;
    return evaluate(s, tier);
  };
  const sun = directionFromAzimuthElevation(style.sun.azimuthDeg, style.sun.elevationDeg);
  const radius = style.sun.disk.angularRadiusDeg * DEG;
  const proxy = run('lut', R.kProxySamples);
  const predicted = (tier, samples) => {
    const v = run(tier, samples);
    const e = Math.max(
      rmsRelativePercent(v.sky, proxy.sky, probeSkyDirections, sun, radius),
      rmsRelativePercent(v.band, proxy.band, probeBandDirections, sun, radius),
    );
    return e * R.kProxyErrorScale + R.kProxyBoundPercent;
  };
  const budget = style.render.maxErrorPercent;
  const oneil = predicted('oneil', 0);
  const candidates = [['oneil', 0], ['lut', R.kLutFastSamples], ['lut', R.kLutPreciseSamples]];
  for (const [tier, samples] of candidates) {
    const e = tier === 'oneil' ? oneil : predicted(tier, samples);
    if (e <= budget) {
      const reason = tier === 'oneil'
        ? `oneil: predicted ${g(e, 2)}% <= ${g(budget, 3)}%`
        : `lut (${samples} samples): predicted ${g(e, 2)}% <= ${g(budget, 3)}% (oneil ${g(oneil, 2)}%)`;
      return { tier, viewSamples: samples, predictedErrorPercent: e, oneilPredictedPercent: oneil, reason };
    }
  }
  return {
    tier: 'lut',
    viewSamples: R.kProxySamples,
    predictedErrorPercent: R.kProxyBoundPercent,
    oneilPredictedPercent: oneil,
    reason: `lut (${R.kProxySamples} samples): the most exact; budget ${g(budget, 3)}% below every prediction`,
  };
}

// `style` with auto's choice written in (render.model and render.viewSamples), as the tool's
// resolveAutoStyle; a style that is not auto is returned as it is.
export function resolveAutoStyle(style, choice) {
  if (style.render.model !== 'auto') return style;
  const s = structuredClone(style);
  s.render.model = choice.tier;
  delete s.render.viewSamples;
  delete s.render.lightSamples;
  if (choice.viewSamples > 0) s.render.viewSamples = choice.viewSamples;
  return s;
}

// render.cloudTier "auto": the tool's rule (auto_tier.cpp's chooseAutoCloudTier, docs/model.md)
// on this GPU's march of the same probe. The tiers full, balanced and fast march the layer
// along kCloudProbeDirections directions that meet it, with the oneil atmosphere and no sun
// disk; a tier's error is the RMS of |Y - Y_full| / max(Y_full, 1e-3 x mean Y_full) in
// luminance; the cheapest within render.maxErrorPercent is chosen, else full. Dome clouds and
// styles without clouds: full.

// The same sphere crossing as sky_model.glsl's (in double, as the tool picks its probe).
function sphereExitDistance(b, c) {
  const disc = b * b - c;
  if (disc < 0) return -1;
  const s = Math.sqrt(disc);
  const q = b >= 0 ? -(b + s) : s - b;
  if (c <= 0) {
    if (b >= 0) return q !== 0 ? c / q : 0;
    return q;
  }
  return -1;
}
function sphereEntryDistance(b, c) {
  if (c <= 0 || b >= 0) return -1;
  const disc = b * b - c;
  if (disc < 0) return -1;
  return c / (Math.sqrt(disc) - b);
}
// pattern.glsl's cloudShellSegment: where a ray from altitude h (zenith cosine mu) is inside
// the shell [R + base, R + top], as [t0, t1]; t1 <= t0 when it misses.
export function cloudShellSegment(R, h, mu, base, top) {
  const r = R + h;
  const b = r * mu;
  const cTop = (h - top) * (2 * R + h + top);
  const cBase = (h - base) * (2 * R + h + base);
  const none = [0, -1];
  if (h < base) {
    if (mu < 0 && b * b - h * (2 * R + h) >= 0) return none;
    return [Math.max(sphereExitDistance(b, cBase), 0), Math.max(sphereExitDistance(b, cTop), 0)];
  }
  let t0 = 0;
  let t1 = 0;
  if (h > top) {
    t0 = sphereEntryDistance(b, cTop);
    if (t0 < 0) return none;
    t1 = Math.sqrt(Math.max(b * b - cTop, 0)) - b;
  } else {
    t1 = Math.max(sphereExitDistance(b, cTop), 0);
  }
  const tBase = sphereEntryDistance(b, cBase);
  if (tBase >= 0) t1 = Math.min(t1, tBase);
  return [t0, t1];
}

// auto_tier.cpp's cloudProbeDirections: a Fibonacci lattice over the sphere, dense enough that
// `count` of its directions meet the layer; those, in lattice order.
export function cloudProbeDirections(style, count = R.kCloudProbeDirections) {
  const p = makeSkyParams(style, 'oneil');
  const q = makePatternParams(style);
  const h = Math.max(p.viewerAltitude, 0);
  const top = q.cloudBaseKm + Math.max(q.cloudThicknessKm, 1e-3);
  const golden = Math.PI * (3 - Math.sqrt(5));
  let out = [];
  for (let n = count; out.length < count && n <= 16 * count; n *= 2) {
    out = [];
    for (let i = 0; i < n && out.length < count; ++i) {
      const y = 1 - ((i + 0.5) * 2) / n;
      const r = Math.sqrt(Math.max(1 - y * y, 0));
      const seg = cloudShellSegment(p.planetRadius, h, y, q.cloudBaseKm, top);
      if (seg[1] > seg[0]) out.push([r * Math.cos(golden * i), y, r * Math.sin(golden * i)]);
    }
  }
  return out;
}

// The probe style of a cloud tier (what the tool marches it with).
export function cloudProbeStyle(style, tier) {
  const s = structuredClone(style);
  s.render.model = 'oneil';
  delete s.render.viewSamples;
  delete s.render.lightSamples;
  s.sun.disk.visible = false;
  s.render.cloudTier = tier;
  return s;
}

// `march(probeStyle)`: the radiance along cloudProbeDirections(probeStyle), drawn with its
// cloud tier.
export function chooseAutoCloudTier(style, march) {
  if (!cloudsEnabled(style) || style.clouds.projection !== 'layer')
    return { tier: 'full', measuredErrorPercent: 0, balancedPercent: 0, fastPercent: 0, reason: 'full: the style has no cloud layer' };
  const luminance = (v) => 0.2126 * v[0] + 0.7152 * v[1] + 0.0722 * v[2];
  const run = (tier) => march(cloudProbeStyle(style, tier)).map(luminance);
  const full = run('full');
  const mean = full.reduce((a, y) => a + y, 0) / Math.max(full.length, 1);
  const floor = Math.max(1e-3 * mean, 1e-30);
  const errorOf = (tier) => {
    const y = run(tier);
    let sum = 0;
    for (let i = 0; i < full.length; ++i) sum += ((y[i] - full[i]) / Math.max(full[i], floor)) ** 2;
    return 100 * Math.sqrt(sum / Math.max(full.length, 1));
  };
  const fastPercent = errorOf('fast');
  const balancedPercent = errorOf('balanced');
  const budget = style.render.maxErrorPercent;
  const tier = fastPercent <= budget ? 'fast' : balancedPercent <= budget ? 'balanced' : 'full';
  const measuredErrorPercent = tier === 'fast' ? fastPercent : tier === 'balanced' ? balancedPercent : 0;
  const reason = tier === 'full'
    ? `full: balanced ${g(balancedPercent, 2)}%, fast ${g(fastPercent, 2)}% over the ${g(budget, 3)}% budget`
    : `${tier}: ${g(measuredErrorPercent, 2)}% <= ${g(budget, 3)}% against full (balanced ${g(balancedPercent, 2)}%, fast ${g(fastPercent, 2)}%)`;
  return { tier, measuredErrorPercent, balancedPercent, fastPercent, reason };
}
