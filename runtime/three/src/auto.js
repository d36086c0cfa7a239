// render.model "auto": the aoas tool's rule (sky_core/src/auto_tier.cpp, docs/model.md), run
// with the tool's constants (generated from sky_core/include/sky_core/auto_tier.h) on this
// GPU's evaluation of the same probe. The candidates, cheapest first, are oneil, lut at
// kLutFastSamples and lut at kLutPreciseSamples; each is evaluated on the probe directions (a
// small transmittance table, no sun disk, the style's pattern) and compared with a proxy, lut at
// kProxySamples: its predicted error is the larger RMS relative disagreement over the sky and
// the horizon band, x kProxyErrorScale, plus kProxyBoundPercent. The first within
// render.maxErrorPercent is chosen; with none, lut at kProxySamples. No reference is run.
import { autoRule as R } from '../generated/aoas-generated.js';
import { directionFromAzimuthElevation } from './params.js';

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
