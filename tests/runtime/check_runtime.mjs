// The aoas-sky-three runtime in Debian's chromium (headless, SwiftShader's software GL, driven by
// puppeteer-core): for every preset, AoasSky.load draws the style and its radiance at 240
// directions (read back from a float render target) is compared with `aoas sample` of the same
// style — p99 relative error <= 0.5 % for a clear sky, <= 1 % with clouds or ambiguity; an auto
// style must be drawn with the tier the tool picks (the runtime runs the tool's rule on its GPU).
// The sky box itself is checked too: a camera render's pixels against the runtime's samples
// along the pixels' directions (three's camera and world axes, the style's frame). Bad styles
// must be refused with the field and the value.
// Usage: node check_runtime.mjs <source dir> <cache dir> <work dir> [preset ...]
import { createServer } from 'node:http';
import { readFileSync, readdirSync, existsSync, statSync } from 'node:fs';
import { join, extname } from 'node:path';
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import { mulberry32 } from './mulberry32.mjs';

const [src, cache, work, ...only] = process.argv.slice(2);
const require = createRequire(join(cache, 'package.json'));
const puppeteer = require('puppeteer-core');
const aoas = process.env.AOAS;
let failures = 0;
const fail = (message) => {
  console.error(`runtime_browser: FAIL: ${message}`);
  failures += 1;
};

// Directions: a Fibonacci sphere (both hemispheres, the horizon band included), plus the zenith
// and the nadir.
function directions(n) {
  const out = [[0, 1, 0], [0, -1, 0]];
  const golden = Math.PI * (3 - Math.sqrt(5));
  for (let i = 0; i < n - 2; ++i) {
    const y = 1 - (2 * (i + 0.5)) / (n - 2);
    const r = Math.sqrt(1 - y * y);
    out.push([Math.cos(golden * i) * r, y, Math.sin(golden * i) * r]);
  }
  return out;
}

const types = { '.js': 'text/javascript', '.mjs': 'text/javascript', '.json': 'application/json', '.html': 'text/html' };
// The server mirrors the repository (the demo's relative paths work as in a checkout), with the
// generated sources and the npm packages from the cache.
const roots = [
  ['/runtime/three/generated/', join(cache, 'generated')],
  ['/runtime/three/node_modules/', join(cache, 'node_modules')],
  ['/runtime/three/', join(src, 'runtime', 'three')],
  ['/styles/', join(src, 'styles')],
  ['/work/', work],
];
const page = `<!doctype html><html><head><meta charset="utf-8">
<script type="importmap">{"imports": {"three": "/runtime/three/node_modules/three/build/three.module.js"}}</script></head>
<body><script type="module">
import * as THREE from 'three';
import { AoasSky } from '/runtime/three/src/index.js';
window.THREE = THREE;
window.AoasSky = AoasSky;
// What a frame costs: the scene drawn into a float target of this size, the faster of 2 frames
// after a warm-up, each waited for by reading a pixel back (software GL: seconds with clouds).
window.frameMs = (renderer, scene, camera, width, height) => {
  const target = new THREE.WebGLRenderTarget(width, height, { type: THREE.FloatType });
  const one = new Float32Array(4);
  const times = [];
  for (let k = 0; k < 3; ++k) {
    const t = performance.now();
    renderer.setRenderTarget(target);
    renderer.render(scene, camera);
    renderer.readRenderTargetPixels(target, 0, 0, 1, 1, one);
    renderer.setRenderTarget(null);
    if (k > 0) times.push(performance.now() - t);
  }
  target.dispose();
  return Math.min(...times);
};
window.ready = true;
</script></body></html>`;
const server = createServer((req, res) => {
  const url = decodeURIComponent(req.url.split('?')[0]);
  if (url === '/favicon.ico') {
    res.writeHead(204);
    res.end();
    return;
  }
  if (url === '/' || url === '/test.html') {
    res.writeHead(200, { 'content-type': 'text/html' });
    res.end(page);
    return;
  }
  for (const [prefix, dir] of roots) {
    if (!url.startsWith(prefix)) continue;
    let file = join(dir, url.slice(prefix.length));
    if (url.endsWith('/')) file = join(file, 'index.html');
    if (!file.startsWith(dir) || !existsSync(file) || !statSync(file).isFile()) break;
    res.writeHead(200, { 'content-type': types[extname(file)] ?? 'application/octet-stream' });
    res.end(readFileSync(file));
    return;
  }
  console.error(`runtime_browser: 404 ${url}`);
  res.writeHead(404);
  res.end('not found');
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const origin = `http://127.0.0.1:${server.address().port}`;

const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM,
  headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--disable-dev-shm-usage'],
});
const tab = await browser.newPage();
const consoleErrors = [];
tab.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); else if (process.env.DEBUG) console.log('browser:', m.type(), m.text()); });
tab.on('pageerror', (e) => consoleErrors.push(String(e)));
await tab.goto(`${origin}/test.html`);
await tab.waitForFunction('window.ready === true', { timeout: 30000 });

// An auto style's choice, the runtime's (its GPU's evaluation of the probe) against the tool's
// (aoas params): the same tier and samples, on predictions within 2 % of each other; a different
// choice only where the budget lies within that of a prediction (float evaluations differ by
// ~1e-4, which moves a prediction by as much only at the budget's edge). Returns a note.
function checkAuto(name, ours, theirs, budget) {
  if (!theirs) {
    if (ours) fail(`${name}: the runtime made an auto choice for a style that is not auto`);
    return '';
  }
  if (!ours) {
    fail(`${name}: an auto style, but the runtime made no auto choice`);
    return '';
  }
  const close = (a, b) => Math.abs(a - b) <= 0.02 * Math.abs(b) + 0.002;
  if (!close(ours.oneilPredictedPercent, theirs.oneilPredictedPercent))
    fail(`${name}: oneil predicted ${ours.oneilPredictedPercent} % by the runtime, ${theirs.oneilPredictedPercent} % by the tool`);
  const same = ours.tier === theirs.tier && ours.viewSamples === theirs.viewSamples;
  if (same && !close(ours.predictedErrorPercent, theirs.predictedErrorPercent))
    fail(`${name}: auto predicted ${ours.predictedErrorPercent} % by the runtime, ${theirs.predictedErrorPercent} % by the tool`);
  const edge = [ours.predictedErrorPercent, theirs.predictedErrorPercent, ours.oneilPredictedPercent, theirs.oneilPredictedPercent]
    .some((e) => close(e, budget) || close(budget, e));
  if (!same && !edge)
    fail(`${name}: auto chose ${ours.tier}/${ours.viewSamples} in the runtime ("${ours.reason}"), ${theirs.tier}/${theirs.viewSamples} in the tool ("${theirs.reason}")`);
  return ` (auto: ${ours.reason}; the tool: ${theirs.reason})`;
}

const presets = (only.length ? only : readdirSync(join(src, 'styles')).filter((f) => f.endsWith('.json') && !f.includes('schema'))).sort();
const dirs = directions(240);
const luminance = (c) => 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
for (const preset of presets) {
  const style = JSON.parse(readFileSync(join(src, 'styles', preset), 'utf8'));
  const t0 = Date.now();
  const got = await tab.evaluate(
    async (name, dirs) => {
      const THREE = window.THREE;
      const canvas = document.createElement('canvas');
      const renderer = new THREE.WebGLRenderer({ canvas });
      const sky = await window.AoasSky.load(`/styles/${name}`, { renderer, output: 'linear' });
      const values = sky.sample(dirs);
      // The sky box through a camera: 8 x 8 pixels of a 64 x 64 float target.
      const target = new THREE.WebGLRenderTarget(64, 64, { type: THREE.FloatType, depthBuffer: true });
      const camera = new THREE.PerspectiveCamera(60, 1, 0.1, 10);
      camera.position.set(3, 1, -2);  // the sky does not move with the camera
      camera.lookAt(3 + Math.sin(0.5) * Math.cos(0.3), 1 + Math.sin(0.3), -2 - Math.cos(0.5) * Math.cos(0.3));
      camera.updateMatrixWorld();
      const scene = new THREE.Scene();
      scene.add(sky.mesh);
      renderer.setRenderTarget(target);
      renderer.render(scene, camera);
      const pixels = new Float32Array(64 * 64 * 4);
      renderer.readRenderTargetPixels(target, 0, 0, 64, 64, pixels);
      renderer.setRenderTarget(null);
      const boxDirs = [];
      const boxValues = [];
      for (let j = 4; j < 64; j += 8)
        for (let i = 4; i < 64; i += 8) {
          const ndc = new THREE.Vector3(((i + 0.5) / 64) * 2 - 1, ((j + 0.5) / 64) * 2 - 1, 0.5).unproject(camera);
          const d = ndc.sub(camera.position).normalize();
          boxDirs.push([d.x, d.y, d.z]);
          const k = 4 * (j * 64 + i);
          boxValues.push([pixels[k], pixels[k + 1], pixels[k + 2]]);
        }
      const boxSamples = sky.sample(boxDirs);
      const light = { dir: sky.sunLight.position.toArray(), color: sky.sunLight.color.toArray(), intensity: sky.sunLight.intensity };
      // What a frame costs: the sky box filling a 160 x 90 view.
      const frameMs = window.frameMs(renderer, scene, camera, 160, 90);
      const packed = { sky: sky._params, pattern: sky._pattern };
      sky.dispose();
      renderer.dispose();
      return { tier: sky.tier, auto: sky.autoChoice, values, boxValues, boxSamples, light, frameMs, packed };
    },
    preset,
    dirs,
  );
  const ms = Date.now() - t0;
  // The tool draws the style as it is (an auto style with its own choice of tier).
  const args = [join(src, 'styles', preset)];
  for (const d of dirs) args.push('--dir', d.map((v) => v.toPrecision(9)).join(','));
  const want = JSON.parse(execFileSync(aoas, ['sample', ...args], { encoding: 'utf8', maxBuffer: 1 << 24 }));
  // The runtime's packing, field by field, against what the tool's GPU renderer uploads.
  const tool = JSON.parse(execFileSync(aoas, ['params', join(src, 'styles', preset)], { encoding: 'utf8' }));
  if (tool.tier !== got.tier) fail(`${preset}: the runtime draws it with ${got.tier}, the tool with ${tool.tier}`);
  const autoLine = checkAuto(preset, got.auto, tool.auto, style.render?.maxErrorPercent ?? 1);
  let fields = 0;
  const mismatches = [];
  const compare = (path, ours, theirs, relative) => {
    if (Array.isArray(theirs)) {
      theirs.forEach((t, i) => compare(`${path}/${i}`, ours?.[i], t, relative));
      return;
    }
    ++fields;
    const ok = typeof ours === 'number' && Math.abs(ours - theirs) <= relative * Math.abs(theirs) + 1e-7;
    if (!ok) mismatches.push(`${path}: runtime ${ours}, aoas ${theirs}`);
  };
  for (const [key, value] of Object.entries(tool.sky)) compare(`sky/${key}`, got.packed.sky[key], value, key === 'groundAmbient' ? 1e-4 : 1e-5);
  for (const [key, value] of Object.entries(tool.pattern ?? {}))
    compare(`pattern/${key}`, got.packed.pattern[key], value, key.startsWith('cloudAmbient') ? 1e-4 : 1e-5);
  if (mismatches.length) fail(`${preset}: the runtime's parameters differ from aoas params: ${mismatches.slice(0, 6).join('; ')}`);
  const patterned = (style.clouds && (style.clouds.coverage > 0 || (style.clouds.shapes ?? []).length > 0)) || (style.ambiguity?.radiusDeg ?? 0) > 0;
  const limit = patterned ? 0.01 : 0.005;
  const brightest = Math.max(...want.map(luminance));
  const floor = 1e-3 * brightest;
  const errors = dirs.map((_, i) => Math.max(...[0, 1, 2].map((c) => Math.abs(got.values[i][c] - want[i][c]) / Math.max(Math.abs(want[i][c]), floor))));
  const finite = got.values.every((v) => v.every(Number.isFinite));
  errors.sort((a, b) => a - b);
  const p99 = errors[Math.floor(0.99 * (errors.length - 1))];
  const worst = errors[errors.length - 1];
  const boxErrors = got.boxValues.map((v, i) => Math.max(...[0, 1, 2].map((c) => Math.abs(v[c] - got.boxSamples[i][c]) / Math.max(Math.abs(got.boxSamples[i][c]), floor))));
  // The box interpolates its direction across each face: within 1e-4 of the camera's exact
  // direction, which a cloud's edge or the horizon turns into a few per cent at a few pixels.
  // A cloud layer's view steps are jittered per direction (a grain from pixel to pixel): there
  // the two means over the 64 pixels are compared instead, within 3 % in any channel (measured:
  // up to 2.0 % for cirrus-sunset's faint blue at sunset without the layer's shadow in the air,
  // 2.1 % with it; the runtime's samples against aoas sample are what holds the runtime to the
  // tool, p99 0.06 % there).
  boxErrors.sort((a, b) => a - b);
  const meanOf = (list) => [0, 1, 2].map((c) => list.reduce((sum, v) => sum + v[c], 0) / list.length);
  const boxMean = meanOf(got.boxValues);
  const sampleMean = meanOf(got.boxSamples);
  const layer = style.clouds?.projection === 'layer' && patterned;
  const box = layer
    ? Math.max(...[0, 1, 2].map((c) => Math.abs(boxMean[c] - sampleMean[c]) / Math.max(sampleMean[c], floor)))
    : boxErrors[Math.floor(0.9 * (boxErrors.length - 1))];
  console.log(
    `${preset}: tier ${got.tier}${autoLine}, ${fields} parameters as aoas params; ${dirs.length} directions vs aoas sample: p99 ${(100 * p99).toFixed(3)} %, max ${(100 * worst).toFixed(3)} % ` +
      `(limit p99 ${100 * limit} %); sky box vs samples ${layer ? 'mean' : 'p90'} ${(100 * box).toFixed(4)} %; sun light ${got.light.intensity.toPrecision(4)} ` +
      `[${got.light.color.map((v) => v.toFixed(3)).join(', ')}]; ${ms} ms in the browser (load, samples, renders), a 160x90 frame ${got.frameMs.toFixed(1)} ms (${((got.frameMs * 1e6) / (160 * 90)).toFixed(0)} ns/pixel)`,
  );
  if (!finite) fail(`${preset}: the runtime drew a non-finite value`);
  if (!(p99 <= limit)) fail(`${preset}: p99 relative error ${(100 * p99).toFixed(3)} % above ${100 * limit} %`);
  if (!(box <= (layer ? 0.03 : patterned ? 0.02 : 0.005))) fail(`${preset}: the sky box's pixels differ from the runtime's samples along their directions (${(100 * box).toFixed(3)} %)`);
}

// auto's choice on seeded random variations of the presets (the sun from -6 to 90 degrees, any
// azimuth, budgets from 0.2 to 100 % (a third above 15 %, where oneil can win), multiple
// scattering from 0 to 2), runtime against tool.
{
  const random = mulberry32(20261217);
  const { writeFileSync } = await import('node:fs');
  const count = Number(process.env.AUTO_STYLES ?? 12);
  const chosen = {};
  let slowest = 0;
  for (let i = 0; i < count; ++i) {
    const preset = presets[i % presets.length];
    const style = JSON.parse(readFileSync(join(src, 'styles', preset), 'utf8'));
    style.sun = { ...style.sun, elevationDeg: -6 + 96 * random(), azimuthDeg: -180 + 360 * random() };
    style.render = { ...style.render, model: 'auto', maxErrorPercent: random() < 0.35 ? 15 + 85 * random() : 0.2 * Math.exp(random() * Math.log(100)) };
    style.atmosphere = { ...style.atmosphere, multipleScattering: random() < 0.3 ? 0 : 2 * random() };
    const name = `auto-${i} (${preset}, sun ${style.sun.elevationDeg.toFixed(1)} deg, budget ${style.render.maxErrorPercent.toFixed(2)} %)`;
    const file = join(work, `auto-${i}.json`);
    writeFileSync(file, JSON.stringify(style));
    const got = await tab.evaluate(async (style) => {
      const renderer = new window.THREE.WebGLRenderer({ canvas: document.createElement('canvas') });
      const t = performance.now();
      const sky = await window.AoasSky.load(style, { renderer, output: 'linear' });
      const ms = performance.now() - t;
      sky.dispose();
      renderer.dispose();
      return { auto: sky.autoChoice, ms };
    }, style);
    const tool = JSON.parse(execFileSync(aoas, ['params', file], { encoding: 'utf8', maxBuffer: 1 << 24 }));
    console.log(`${name}: ${checkAuto(name, got.auto, tool.auto, style.render.maxErrorPercent).slice(2, -1)}; load ${got.ms.toFixed(0)} ms`);
    const key = `${got.auto.tier}/${got.auto.viewSamples}`;
    chosen[key] = (chosen[key] ?? 0) + 1;
    slowest = Math.max(slowest, got.ms);
  }
  console.log(`auto on ${count} random styles: the runtime chose ${Object.entries(chosen).map(([k, n]) => `${k} ${n}x`).join(', ')} as the tool did; slowest load ${slowest.toFixed(0)} ms`);
}

// The cloud panorama (cloudPanorama): a cumulus layer's sky box drawn before the panorama is
// filled is the march itself (the same pixels as a sky without a panorama: nothing is read from an
// empty table), and so is the first frame after an edit (its rows start again: nothing stale);
// filled, it agrees with the march within the panorama's bound at this size (256 x 128 texels,
// 1.4 degrees each, against 24 x 24 pixels of 2.1 degrees looking 55 degrees up; measured 23 %
// RMS in luminance, p99 75 %, at the clouds' edges and in the march's own grain) and correlates
// with it pixel by pixel (measured 0.985; a table read the wrong way round would not). Its frame
// cost against the march's is printed.
{
  const got = await tab.evaluate(async () => {
    const THREE = window.THREE;
    const renderer = new THREE.WebGLRenderer({ canvas: document.createElement('canvas') });
    const url = '/styles/cumulus-afternoon.json';
    const sky = await window.AoasSky.load(url, { renderer, output: 'linear', cloudPanorama: { width: 256, rowsPerUpdate: 32 } });
    const plain = await window.AoasSky.load(url, { renderer, output: 'linear' });
    const n = 24;
    const target = new THREE.WebGLRenderTarget(n, n, { type: THREE.FloatType, depthBuffer: true });
    const camera = new THREE.PerspectiveCamera(50, 1, 0.1, 10);
    camera.lookAt(Math.sin(0.4) * Math.cos(0.96), Math.sin(0.96), -Math.cos(0.4) * Math.cos(0.96));
    camera.updateMatrixWorld();
    const frame = (s) => {
      const scene = new THREE.Scene();
      scene.add(s.mesh);
      const t = performance.now();
      renderer.setRenderTarget(target);
      renderer.render(scene, camera);
      const pixels = new Float32Array(n * n * 4);
      renderer.readRenderTargetPixels(target, 0, 0, n, n, pixels);
      renderer.setRenderTarget(null);
      scene.remove(s.mesh);
      return { pixels: Array.from(pixels), ms: performance.now() - t };
    };
    frame(sky);  // compile the programs
    frame(plain);
    const empty = frame(sky);
    const marched = frame(plain);
    const updates = [];
    let share = 0;
    while (share < 1 && updates.length < 64) updates.push((share = sky.update()));
    frame(sky);
    const filled = frame(sky);
    const info = sky.cloudPanorama;
    // What a 160 x 90 frame costs: the table read, the march, and the same sky without clouds.
    const timeFrame = (s) => {
      const scene = new THREE.Scene();
      scene.add(s.mesh);
      const ms = window.frameMs(renderer, scene, camera, 160, 90);
      scene.remove(s.mesh);
      return ms;
    };
    const clearStyle = structuredClone(plain.style);
    clearStyle.clouds.coverage = 0;
    const clear = new window.AoasSky(clearStyle, { renderer, output: 'linear' });
    const bigMs = { table: timeFrame(sky), march: timeFrame(plain), clear: timeFrame(clear) };
    clear.dispose();
    sky.setSun(sky.style.sun.azimuthDeg + 1, sky.style.sun.elevationDeg);
    plain.setSun(plain.style.sun.azimuthDeg + 1, plain.style.sun.elevationDeg);
    const afterEdit = frame(sky);
    const marchedAfter = frame(plain);
    const rowsAfter = sky.cloudPanorama.rows;
    sky.dispose();
    plain.dispose();
    renderer.dispose();
    return { empty: empty.pixels, marched: marched.pixels, filled: filled.pixels, marchMs: marched.ms, lookupMs: filled.ms,
             updates, info, afterEdit: afterEdit.pixels, marchedAfter: marchedAfter.pixels, rowsAfter, bigMs };
  });
  const lum = (p) => Array.from({ length: p.length / 4 }, (_, k) => luminance(p.slice(4 * k, 4 * k + 3)));
  const worst = (a, b) => lum(a).reduce((w, y, k) => Math.max(w, Math.abs(y - lum(b)[k]) / Math.max(lum(b)[k], 1e-30)), 0);
  const [yp, ym] = [lum(got.filled), lum(got.marched)];
  const mean = ym.reduce((a, y) => a + y, 0) / ym.length;
  const e = yp.map((y, k) => Math.abs(y - ym[k]) / Math.max(ym[k], 1e-3 * mean)).sort((a, b) => a - b);
  const rms = Math.sqrt(e.reduce((a, x) => a + x * x, 0) / e.length);
  const p99 = e[Math.floor(0.99 * (e.length - 1))];
  const mp = yp.reduce((a, y) => a + y, 0) / yp.length;
  let sxy = 0, sxx = 0, syy = 0;
  for (let k = 0; k < yp.length; ++k) {
    sxy += (yp[k] - mp) * (ym[k] - mean);
    sxx += (yp[k] - mp) ** 2;
    syy += (ym[k] - mean) ** 2;
  }
  const correlation = sxy / Math.sqrt(sxx * syy);
  const before = worst(got.empty, got.marched);
  const after = worst(got.afterEdit, got.marchedAfter);
  if (!(before <= 1e-4)) fail(`cloud panorama: before it is filled the sky box is not the march (worst ${(100 * before).toFixed(4)} %)`);
  if (got.updates.length !== 4 || got.updates[3] !== 1) fail(`cloud panorama: 128 rows in 4 updates of 32 expected, got ${JSON.stringify(got.updates)}`);
  if (got.info.width !== 256 || got.info.height !== 128 || got.info.rows !== 128) fail(`cloud panorama: ${JSON.stringify(got.info)}`);
  if (!got.filled.some((v, k) => v !== got.empty[k])) fail('cloud panorama: the filled sky box is the march to the bit: the table was not read');
  if (!(rms <= 0.35 && correlation >= 0.95)) fail(`cloud panorama: filled, ${(100 * rms).toFixed(2)} % RMS (p99 ${(100 * p99).toFixed(2)} %), correlation ${correlation.toFixed(3)} with the march`);
  if (got.rowsAfter !== 0 || !(after <= 1e-4)) fail(`cloud panorama: after an edit, rows ${got.rowsAfter} and the sky box ${(100 * after).toFixed(4)} % from the march (a stale table drawn)`);
  console.log(`cloud panorama 256 x 128: filled in ${got.updates.length} updates; the sky box ${(100 * rms).toFixed(2)} % RMS, p99 ${(100 * p99).toFixed(2)} % from the march, correlation ${correlation.toFixed(3)}; a 160 x 90 frame ${got.bigMs.table.toFixed(1)} ms from the table, ${got.bigMs.march.toFixed(1)} ms marched, ${got.bigMs.clear.toFixed(1)} ms without clouds (${(got.bigMs.table / got.bigMs.clear).toFixed(2)}x and ${(got.bigMs.march / got.bigMs.clear).toFixed(1)}x clear)`);
}

// The cloud tier's auto, runtime against tool: a cumulus layer at a budget between its balanced
// and fast tiers' errors (about 4 % and 18 % against full), so the choice is balanced in both and
// each tier's measured error agrees within 5 % of itself (float marches on two machines).
{
  const { writeFileSync } = await import('node:fs');
  const style = JSON.parse(readFileSync(join(src, 'styles', 'cumulus-afternoon.json'), 'utf8'));
  style.render = { ...style.render, cloudTier: 'auto', maxErrorPercent: 8 };
  const file = join(work, 'cloud-auto.json');
  writeFileSync(file, JSON.stringify(style));
  const got = await tab.evaluate(async (style) => {
    const renderer = new window.THREE.WebGLRenderer({ canvas: document.createElement('canvas') });
    const sky = await window.AoasSky.load(style, { renderer, output: 'linear' });
    const out = { choice: sky.cloudAutoChoice, tier: sky.cloudTier, packed: sky._pattern.cloudTier };
    sky.dispose();
    renderer.dispose();
    return out;
  }, style);
  const tool = JSON.parse(execFileSync(aoas, ['params', file], { encoding: 'utf8', maxBuffer: 1 << 24 }));
  const theirs = tool.cloudAuto;
  if (!theirs || !got.choice) fail(`cloud auto: no choice (runtime ${JSON.stringify(got.choice)}, tool ${JSON.stringify(theirs)})`);
  else {
    if (got.choice.tier !== theirs.tier || got.tier !== theirs.tier)
      fail(`cloud auto: the runtime chose ${got.choice.tier} ("${got.choice.reason}"), the tool ${theirs.tier} ("${theirs.reason}")`);
    if (got.packed !== tool.pattern.cloudTier) fail(`cloud auto: the runtime packs cloud tier ${got.packed}, the tool ${tool.pattern.cloudTier}`);
    for (const key of ['balancedPercent', 'fastPercent'])
      if (!(Math.abs(got.choice[key] - theirs[key]) <= 0.05 * theirs[key] + 0.01))
        fail(`cloud auto: ${key} ${got.choice[key]} in the runtime, ${theirs[key]} in the tool`);
    console.log(`cloud auto: the runtime chose ${got.choice.tier} as the tool did (runtime: ${got.choice.reason}; tool: ${theirs.reason})`);
  }
}

// The sidecar's irradiance SH against three's own LightProbeGenerator.fromCubeTexture on our
// exported faces: PNG faces for target threejs (what fromCubeTexture reads: 8-bit, sRGB),
// tone-mapped with the linear operator at an exposure that keeps every texel below 1, so the
// PNG holds exposure x radiance; the disk hidden (a few texels of 8-bit could not hold it).
{
  const style = JSON.parse(readFileSync(join(src, 'styles', 'earth-sunset.json'), 'utf8'));
  style.sun.disk.visible = false;
  style.sun.azimuthDeg = 60;  // off every axis: a mirrored or turned cube would flip Y11 (x) or Y10 (z)
  const around = [];
  const sun = [Math.sin(style.sun.azimuthDeg * Math.PI / 180) * Math.cos(style.sun.elevationDeg * Math.PI / 180),
               Math.sin(style.sun.elevationDeg * Math.PI / 180),
               -Math.cos(style.sun.azimuthDeg * Math.PI / 180) * Math.cos(style.sun.elevationDeg * Math.PI / 180)];
  for (const d of [...directions(400), sun]) around.push('--dir', d.map((v) => v.toPrecision(9)).join(','));
  const file = join(work, 'sh-style.json');
  const { writeFileSync } = await import('node:fs');
  writeFileSync(file, JSON.stringify(style));
  const brightest = Math.max(...JSON.parse(execFileSync(aoas, ['sample', file, ...around], { encoding: 'utf8' })).flat());
  style.tonemap = { operator: 'linear', exposure: 0.8 / brightest };
  writeFileSync(file, JSON.stringify(style));
  execFileSync(aoas, ['export', file, '-o', join(work, 'sh'), '--size', '64', '--target', 'threejs', '--format', 'png', '--name', 'sky', '--backend', 'cpu'], { encoding: 'utf8' });
  const side = JSON.parse(readFileSync(join(work, 'sh', 'sky.aoas.json'), 'utf8'));
  const theirs = await tab.evaluate(async () => {
    const THREE = window.THREE;
    const { LightProbeGenerator } = await import('/runtime/three/node_modules/three/examples/jsm/lights/LightProbeGenerator.js');
    const faces = ['px', 'nx', 'py', 'ny', 'pz', 'nz'].map((f) => `/work/sh/sky_${f}.png`);
    const cube = await new THREE.CubeTextureLoader().loadAsync(faces);
    cube.colorSpace = THREE.SRGBColorSpace;
    const probe = LightProbeGenerator.fromCubeTexture(cube);
    return probe.sh.coefficients.map((v) => [v.x, v.y, v.z]);
  });
  const e = style.tonemap.exposure;
  const ours = side.irradianceSH.coefficients.map((c) => c.map((v) => v * e));
  const scale = Math.hypot(...ours[0]);
  let worst = 0;
  for (let i = 0; i < 9; ++i) for (let c = 0; c < 3; ++c) worst = Math.max(worst, Math.abs(theirs[i][c] - ours[i][c]) / scale);
  console.log(`irradiance SH: the sidecar's against three's LightProbeGenerator.fromCubeTexture on our PNG faces: worst ${(100 * worst).toFixed(2)} % of |L00| ` +
              `(L00 ours ${ours[0].map((v) => v.toFixed(4)).join(', ')}, three's ${theirs[0].map((v) => v.toFixed(4)).join(', ')}; Y11 (x) ours ${ours[3].map((v) => v.toFixed(4)).join(', ')}, three's ${theirs[3].map((v) => v.toFixed(4)).join(', ')}; Y10 (z) ours ${ours[2].map((v) => v.toFixed(4)).join(', ')}, three's ${theirs[2].map((v) => v.toFixed(4)).join(', ')})`);
  if (!(worst <= 0.02)) fail(`irradiance SH differs from three's LightProbeGenerator by ${(100 * worst).toFixed(2)} % of |L00|`);
}

// The setters: a field changed at run time draws what the tool draws for the changed style, and a
// bad value is refused with its field (the sky keeps its style).
{
  const style = JSON.parse(readFileSync(join(src, 'styles', 'earth-sunset.json'), 'utf8'));
  const some = directions(40);
  const got = await tab.evaluate(async (some) => {
    const renderer = new window.THREE.WebGLRenderer({ canvas: document.createElement('canvas') });
    const sky = await window.AoasSky.load('/styles/earth-sunset.json', { renderer, output: 'linear' });
    sky.set('/atmosphere/rayleighScaleHeightKm', 6.5);
    sky.setSun(120, 12);
    const values = sky.sample(some);
    let refused = '';
    try {
      sky.set('/sun/elevationDeg', 120);
    } catch (e) {
      refused = e.message;
    }
    const kept = sky.style.sun.elevationDeg;
    sky.dispose();
    renderer.dispose();
    return { values, refused, kept, tier: sky.tier };
  }, some);
  style.atmosphere.rayleighScaleHeightKm = 6.5;
  style.sun.azimuthDeg = 120;
  style.sun.elevationDeg = 12;
  const { writeFileSync } = await import('node:fs');
  const file = join(work, 'set-style.json');
  writeFileSync(file, JSON.stringify(style));
  const args = [file, '--model', got.tier];
  for (const d of some) args.push('--dir', d.map((v) => v.toPrecision(9)).join(','));
  const want = JSON.parse(execFileSync(aoas, ['sample', ...args], { encoding: 'utf8' }));
  const floor = 1e-3 * Math.max(...want.map(luminance));
  const worst = Math.max(...some.map((_, i) => Math.max(...[0, 1, 2].map((c) => Math.abs(got.values[i][c] - want[i][c]) / Math.max(Math.abs(want[i][c]), floor)))));
  console.log(`setters: set('/atmosphere/rayleighScaleHeightKm', 6.5) and setSun(120, 12) against aoas sample of the edited style: worst ${(100 * worst).toFixed(3)} %; ` +
              `set('/sun/elevationDeg', 120) refused: "${got.refused}" (elevation kept at ${got.kept})`);
  if (!(worst <= 0.005)) fail(`the edited sky differs from aoas sample of the edited style by ${(100 * worst).toFixed(3)} %`);
  if (!/\/sun\/elevationDeg: expected a number in \[-90, 90\], got 120/.test(got.refused)) fail(`a bad set was not refused with its field: "${got.refused}"`);
  if (got.kept !== 12) fail(`a refused set changed the style (elevation ${got.kept})`);
}

// set() against hostile pointers (what a page forwarding a URL, a form or a saved preset hands
// it): each refused with its pointer before anything is written. Object.prototype gains nothing,
// the sky keeps its style and still draws what it drew. Then a seeded random mix of valid and
// hostile pointers: every valid one draws what `aoas sample` draws for the edited style, every
// hostile one is refused with nothing changed.
{
  const random = mulberry32(20261222);
  const some = directions(24);
  // Valid edits: fields the schema defines, values well inside their ranges.
  const valid = [
    ['/sun/elevationDeg', () => -4 + 74 * random()],
    ['/sun/azimuthDeg', () => -180 + 360 * random()],
    ['/atmosphere/rayleighScaleHeightKm', () => 5 + 5 * random()],
    ['/atmosphere/mieScaleHeightKm', () => 0.8 + 1.2 * random()],
    ['/atmosphere/multipleScattering', () => 1.5 * random()],
    ['/scattering/rayleighPerKm/1', () => 0.008 + 0.012 * random()],
    ['/scattering/mieAnisotropy', () => 0.5 + 0.4 * random()],
    ['/ground/color/0', () => random()],
    ['/render/model', () => ['oneil', 'lut', 'integrated'][Math.floor(3 * random())]],
  ];
  // Hostile pointers: the fixed list, then corruptions of valid ones.
  const fixed = ['/__proto__/x', '/constructor/prototype/x', '/sun/__proto__/x', '/clouds/shapes/999/x', '/', '', '/sun/elevationDeg/extra',
    '/__proto__/sun', '/sun/constructor', '/scattering/rayleighPerKm/3', '/scattering/rayleighPerKm/-', '/sun~1elevationDeg', '/extras/x'];
  const corrupt = (pointer) => {
    const tokens = pointer.split('/').slice(1);
    const at = Math.floor(random() * (tokens.length + 1));
    switch (Math.floor(5 * random())) {
      case 0: tokens.splice(at, 0, ['__proto__', 'constructor', 'prototype'][Math.floor(3 * random())]); break;
      case 1: tokens.push('extra'); break;
      case 2: tokens[tokens.length - 1] += 'X'; break;
      case 3: tokens.splice(at, 0, '999'); break;
      default: return '/' + tokens.join('~1');
    }
    return '/' + tokens.join('/');
  };
  const ops = fixed.map((pointer) => ({ pointer, value: { polluted: 'yes' }, hostile: true }));
  for (let i = 0; i < 16; ++i) {
    const [pointer, draw] = valid[Math.floor(random() * valid.length)];
    const value = draw();
    ops.push(random() < 0.5 ? { pointer, value, hostile: false } : { pointer: corrupt(pointer), value, hostile: true });
  }
  const results = await tab.evaluate(async (ops, some) => {
    const renderer = new window.THREE.WebGLRenderer({ canvas: document.createElement('canvas') });
    const sky = await window.AoasSky.load('/styles/earth-sunset.json', { renderer, output: 'linear' });
    const names = () => Object.getOwnPropertyNames(Object.prototype).sort().join(',');
    const clean = names();
    const out = [];
    for (const op of ops) {
      const before = JSON.stringify(sky.style);
      const drawn = JSON.stringify(sky.sample(some));
      let refused = '';
      try {
        sky.set(op.pointer, op.value);
      } catch (e) {
        refused = `${e.name}: ${e.message}`;
      }
      const polluted = names() !== clean || ({}).polluted !== undefined || ({}).sun !== undefined || ({}).x !== undefined;
      const values = sky.sample(some);
      out.push({
        refused,
        polluted,
        unchanged: JSON.stringify(sky.style) === before,
        sameDrawing: JSON.stringify(values) === drawn,
        values,
        tier: sky.tier,
      });
    }
    sky.dispose();
    renderer.dispose();
    return out;
  }, ops, some);
  const style = JSON.parse(readFileSync(join(src, 'styles', 'earth-sunset.json'), 'utf8'));
  const { writeFileSync } = await import('node:fs');
  let validCount = 0;
  let hostileCount = 0;
  let worstValid = 0;
  for (let i = 0; i < ops.length; ++i) {
    const op = ops[i];
    const r = results[i];
    const shown = op.pointer === '' ? '""' : op.pointer;
    if (r.polluted) fail(`set(${JSON.stringify(op.pointer)}) added a property to Object.prototype`);
    if (op.hostile) {
      ++hostileCount;
      if (!r.refused.startsWith(`StyleError: set: ${shown}: `) || r.refused.includes('\n'))
        fail(`set(${JSON.stringify(op.pointer)}) was not refused with its pointer in one line: "${r.refused}"`);
      if (!r.unchanged || !r.sameDrawing) fail(`the refused set(${JSON.stringify(op.pointer)}) changed the sky (style kept: ${r.unchanged}, drawing kept: ${r.sameDrawing})`);
      continue;
    }
    ++validCount;
    if (r.refused) {
      fail(`the valid set(${op.pointer}, ${JSON.stringify(op.value)}) was refused: ${r.refused}`);
      continue;
    }
    // The same edit on the file's JSON (a trusted pointer from the list above), then the tool.
    const tokens = op.pointer.split('/').slice(1);
    let node = style;
    for (const t of tokens.slice(0, -1)) node = node[t];
    node[tokens[tokens.length - 1]] = op.value;
    const file = join(work, `set-mix-${i}.json`);
    writeFileSync(file, JSON.stringify(style));
    // The style as it is: an auto style with the tool's own choice (tier and samples), as the runtime's.
    const args = [file];
    for (const d of some) args.push('--dir', d.map((v) => v.toPrecision(9)).join(','));
    const want = JSON.parse(execFileSync(aoas, ['sample', ...args], { encoding: 'utf8' }));
    const floor = 1e-3 * Math.max(...want.map(luminance));
    const worst = Math.max(...some.map((_, k) => Math.max(...[0, 1, 2].map((c) => Math.abs(r.values[k][c] - want[k][c]) / Math.max(Math.abs(want[k][c]), floor)))));
    worstValid = Math.max(worstValid, worst);
    if (!(worst <= 0.005)) fail(`after set(${op.pointer}, ${JSON.stringify(op.value)}) the sky (${r.tier}, sun ${style.sun.elevationDeg.toFixed(2)} deg) differs from aoas sample of the edited style by ${(100 * worst).toFixed(3)} % (direction ${some.findIndex((_, k) => Math.max(...[0, 1, 2].map((c) => Math.abs(r.values[k][c] - want[k][c]) / Math.max(Math.abs(want[k][c]), floor))) === worst)})`);
  }
  console.log(`set() with ${hostileCount} hostile pointers (${fixed.length} fixed, the rest corrupted valid ones): each refused with its pointer, ` +
              `Object.prototype and the style unchanged; ${validCount} valid edits in between against aoas sample of the edited style: worst ${(100 * worstValid).toFixed(3)} %; ` +
              `e.g. "${results[0].refused}"`);
}

// Bad input: refused with the field and the value, as aoas validate does.
const refused = await tab.evaluate(async () => {
  const renderer = new window.THREE.WebGLRenderer({ canvas: document.createElement('canvas') });
  const out = [];
  for (const bad of [
    { format: 'aoas-style', version: 1, sun: { elevationDeg: 120 } },
    { format: 'aoas-style', version: 2 },
    { format: 'not-a-style', version: 1 },
    { format: 'aoas-style', version: 1, clouds: { type: 'stratus' } },
  ]) {
    try {
      await window.AoasSky.load(bad, { renderer });
      out.push('accepted');
    } catch (e) {
      out.push(e.message);
    }
  }
  renderer.dispose();
  return out;
});
const expected = [
  /\/sun\/elevationDeg: expected a number in \[-90, 90\], got 120/,
  /\/version: 2 is newer than this runtime reads/,
  /\/format: expected "aoas-style", got "not-a-style"/,
  /\/clouds\/type: expected one of "fbm", "cumulus", "cirrus", got "stratus"/,
];
refused.forEach((message, i) => {
  console.log(`bad style ${i + 1}: ${message}`);
  if (!expected[i].test(message)) fail(`bad style ${i + 1} gave "${message}", expected ${expected[i]}`);
});
if (consoleErrors.length) fail(`console errors: ${consoleErrors.join(' | ')}`);

// The demo page: loads a style from its URL parameter with no console errors and draws a frame
// with the sky, a lit object and the sky as its environment.
{
  const demo = await browser.newPage();
  const errors = [];
  demo.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  demo.on('pageerror', (e) => errors.push(String(e)));
  await demo.setViewport({ width: Number(process.env.DEMO_WIDTH ?? 320), height: Number(process.env.DEMO_HEIGHT ?? 200) });
  await demo.goto(`${origin}/runtime/three/demo/?style=/styles/earth-sunset.json`);
  try {
    await demo.waitForFunction('window.demoReady === true', { timeout: 120000 });
  } catch (e) {
    console.error(`runtime_browser: FAIL: the demo page never became ready (${e.message}); console: ${errors.join(' | ')}`);
    process.exit(1);
  }
  const { pixels, tier, light } = await demo.evaluate(() => ({
    pixels: window.demo.frame(96, 64),
    tier: window.demo.sky.tier,
    light: window.demo.sky.sunLight.intensity,
  }));
  const shown = await demo.$eval('#error', (e) => e.textContent);
  if (process.env.DEMO_SCREENSHOT) await demo.screenshot({ path: process.env.DEMO_SCREENSHOT });
  const lum = [];
  for (let k = 0; k < pixels.length; k += 4) lum.push(luminance([pixels[k], pixels[k + 1], pixels[k + 2]]));
  const mean = lum.reduce((a, b) => a + b, 0) / lum.length;
  const spread = Math.sqrt(lum.reduce((a, b) => a + (b - mean) ** 2, 0) / lum.length);
  // The knot sits in the middle of the view, the sky fills the top rows (row 0 is the bottom).
  const at = (x, y) => lum[y * 96 + x];
  console.log(`demo: tier ${tier}, sun light ${light.toPrecision(3)}, frame mean ${mean.toPrecision(3)}, spread ${spread.toPrecision(3)}, ` +
              `centre ${at(48, 32).toPrecision(3)}, sky ${at(48, 60).toPrecision(3)}; console errors: ${errors.length}`);
  if (errors.length) fail(`demo console errors: ${errors.join(' | ')}`);
  if (shown) fail(`demo shows an error: ${shown}`);
  if (!pixels.every(Number.isFinite)) fail('demo frame has non-finite pixels');
  if (!(spread > 0.05 * mean) || !(mean > 0)) fail(`demo frame is flat (mean ${mean}, spread ${spread})`);
  if (!(Math.abs(at(48, 32) - at(48, 60)) > 0.02 * Math.max(at(48, 60), 1e-3))) fail('demo: the object does not stand out from the sky');
  await demo.close();
}
await browser.close();
server.close();
if (failures) process.exit(1);
console.log(`runtime_browser: ${presets.length} presets drawn by the runtime agree with aoas sample`);
