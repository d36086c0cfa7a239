// three.js reads our exports: HDRLoader (.hdr; named RGBELoader before r180), EXRLoader
// (.exr, half and float) and HDRCubeTextureLoader (six .hdr faces into a CubeTexture), run in
// Node on ArrayBuffers. For every texel the loaders return, we work out the direction three.js
// samples it along, from three's own conventions (not from our exporter's code):
//   equirect: equirectUv (ShaderChunk common.glsl): u = atan(z, x) / 2pi + 0.5,
//     v = asin(y) / pi + 0.5; HDRLoader keeps the file's rows with flipY = true, EXRLoader
//     stores them bottom-up with flipY = false: either way the file's top row is v = 1;
//   cube: CubeTexture (flipY = false, images px nx py ny pz nz, row 0 at t = 0) sampled with x
//     negated (WebGLMaterials / WebGLBackground premultiply envMapRotation by diag(-1, 1, 1)
//     for a CubeTexture that is not a render target), through the OpenGL major-axis table;
// and compare the value with `aoas sample` along that direction (the CPU evaluator), within
// the file format's precision. An export turned or mirrored the wrong way fails at most texels.
// Usage: AOAS=<aoas> node check_loaders.mjs <source dir> <three cache dir> <work dir>
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [src, cache, work] = process.argv.slice(2);
const aoas = process.env.AOAS;
if (!src || !cache || !work || !aoas) {
  console.error('usage: AOAS=<aoas> node check_loaders.mjs <source dir> <three cache dir> <work dir>');
  process.exit(2);
}
// FileLoader reports progress with the browser's ProgressEvent, which Node lacks.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};
const threeRoot = path.join(cache, 'node_modules', 'three');
const load = (rel) => import(pathToFileURL(path.join(threeRoot, rel)).href);
const THREE = await load('build/three.module.js');
const { HDRLoader } = await load('examples/jsm/loaders/HDRLoader.js');
const { EXRLoader } = await load('examples/jsm/loaders/EXRLoader.js');
const { HDRCubeTextureLoader } = await load('examples/jsm/loaders/HDRCubeTextureLoader.js');

let failures = 0;
let checks = 0;
function check(ok, what) {
  checks++;
  if (!ok) {
    failures++;
    console.error(`FAIL: ${what}`);
  }
}

// A style with the sun at azimuth 60 (towards +X from -Z), elevation 20: off every axis, so
// that a mirrored or turned image moves it.
const style = JSON.parse(fs.readFileSync(path.join(src, 'styles', 'default.json'), 'utf8'));
style.name = 'three check';
style.sun.azimuthDeg = 60;
style.sun.elevationDeg = 20;
const stylePath = path.join(work, 'style.json');
fs.writeFileSync(stylePath, JSON.stringify(style, null, 2));
const az = (60 * Math.PI) / 180, el = (20 * Math.PI) / 180;
const sunDir = [Math.sin(az) * Math.cos(el), Math.sin(el), -Math.cos(az) * Math.cos(el)];

function exportSky(name, args) {
  const dir = path.join(work, name);
  fs.mkdirSync(dir);
  execFileSync(aoas, ['export', stylePath, '-o', dir, '--target', 'threejs', '-q', ...args], { stdio: ['ignore', 'ignore', 'inherit'] });
  return dir;
}

// Radiance along many directions from the CPU evaluator, in one call.
function sample(dirs) {
  const args = ['sample', stylePath, '--backend', 'cpu'];
  for (const d of dirs) args.push('--dir', d.map((x) => x.toPrecision(17)).join(','));
  const out = execFileSync(aoas, args, { maxBuffer: 64 << 20, encoding: 'utf8' });
  const values = JSON.parse(out);
  if (values.length !== dirs.length) throw new Error(`aoas sample returned ${values.length} values for ${dirs.length} directions`);
  return values;
}

const toArrayBuffer = (file) => {
  const b = fs.readFileSync(file);
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);
};
const value = (data, i, type) =>
  type === THREE.HalfFloatType ? THREE.DataUtils.fromHalfFloat(data[i]) : data[i];

// Compares an RGBA texel array with the samples: tolerance(want, maxChannel) per channel.
function compare(label, data, type, dirs, tolerance) {
  const want = sample(dirs);
  let bad = 0, worst = 0;
  for (let i = 0; i < dirs.length; i++) {
    const peak = Math.max(...want[i]);
    for (let c = 0; c < 3; c++) {
      const got = value(data, 4 * i + c, type);
      const err = Math.abs(got - want[i][c]);
      const allowed = tolerance(want[i][c], peak);
      worst = Math.max(worst, err / allowed);
      if (!(err <= allowed)) {
        if (bad < 5) console.error(`  ${label}: texel ${i} channel ${c}: three ${got}, aoas sample ${want[i][c]}`);
        bad++;
      }
    }
  }
  check(bad === 0, `${label}: ${bad} of ${3 * dirs.length} values differ from aoas sample`);
  console.log(`${label}: ${dirs.length} texels, largest error ${worst.toFixed(3)} of the allowed`);
}

// Per-format precision (the export runs on the GPU when it can, ~1e-6 from the CPU; a texel's
// direction is float there and double here, ~1e-7): RGBE shares one exponent, so 1% of the
// texel's largest channel; half 2^-11 relative (1e-3 asserted); float 1e-3 relative (the default
// style's auto picks lut, read from its view table through a log and an exp that differ between
// the GPU and libm by up to 6e-4).
const tolerances = {
  hdr: (w, peak) => 0.01 * peak + 1e-7,
  half: (w, peak) => 1e-3 * Math.abs(w) + 1e-5 * peak + 6e-8,
  float: (w, peak) => 1e-3 * Math.abs(w) + 1e-5 * peak + 1e-9,
};

// --- equirect panoramas: .hdr, half .exr, float .exr
const H = 16, W = 2 * H;
function equirectDirs(width, height) {
  const dirs = [];
  for (let row = 0; row < height; row++) {
    // Data row `row` of what the caller passes is the file's row `row` (top first).
    const v = 1 - (row + 0.5) / height;
    for (let x = 0; x < width; x++) {
      const u = (x + 0.5) / width;
      const phi = (u - 0.5) * 2 * Math.PI, theta = (v - 0.5) * Math.PI;
      dirs.push([Math.cos(theta) * Math.cos(phi), Math.sin(theta), Math.cos(theta) * Math.sin(phi)]);
    }
  }
  return dirs;
}
// EXRLoader's rows are bottom-up: put them back in file order to share equirectDirs.
function flipRows(data, width, height) {
  const out = new data.constructor(data.length);
  const stride = 4 * width;
  for (let r = 0; r < height; r++) out.set(data.subarray(r * stride, (r + 1) * stride), (height - 1 - r) * stride);
  return out;
}

{
  const dir = exportSky('equirect-hdr', ['--layout', 'equirect', '--format', 'hdr', '--size', String(H)]);
  const file = path.join(dir, 'three-check_equirect.hdr');
  const tex = new HDRLoader().setDataType(THREE.FloatType).parse(toArrayBuffer(file));
  check(tex.width === W && tex.height === H, `equirect .hdr is ${W}x${H} (got ${tex.width}x${tex.height})`);
  check(tex.type === THREE.FloatType && tex.data instanceof Float32Array, 'HDRLoader FloatType gives a Float32Array');
  check(tex.data.length === 4 * W * H, 'HDRLoader returns RGBA');
  check(tex.flipY === true, 'HDRLoader keeps the file rows, flipY = true');
  compare('equirect .hdr (HDRLoader, float)', tex.data, tex.type, equirectDirs(W, H), tolerances.hdr);
  const half = new HDRLoader().parse(toArrayBuffer(file));
  check(half.type === THREE.HalfFloatType && half.data instanceof Uint16Array, 'HDRLoader defaults to HalfFloatType');
  compare('equirect .hdr (HDRLoader, half)', half.data, half.type, equirectDirs(W, H),
          (w, peak) => tolerances.hdr(w, peak) + 1e-3 * Math.abs(w));

  // The sun's brightest texel where three's equirectUv puts the sun.
  let best = -1, at = -1;
  for (let i = 0; i < W * H; i++) {
    const l = 0.2126 * tex.data[4 * i] + 0.7152 * tex.data[4 * i + 1] + 0.0722 * tex.data[4 * i + 2];
    if (l > best) { best = l; at = i; }
  }
  const u = Math.atan2(sunDir[2], sunDir[0]) / (2 * Math.PI) + 0.5, v = Math.asin(sunDir[1]) / Math.PI + 0.5;
  const wantX = Math.floor(u * W), wantRow = Math.floor((1 - v) * H);
  const dx = Math.abs((at % W) - wantX);
  check(Math.min(dx, W - dx) <= 1 && Math.abs(Math.floor(at / W) - wantRow) <= 1,
        `equirect sun at texel (${at % W}, ${Math.floor(at / W)}), three expects (${wantX}, ${wantRow})`);
}
for (const [name, extra, kind] of [['equirect-exr-half', [], 'half'], ['equirect-exr-float', ['--exr-float'], 'float']]) {
  const dir = exportSky(name, ['--layout', 'equirect', '--format', 'exr', '--size', String(H), ...extra]);
  const file = path.join(dir, 'three-check_equirect.exr');
  const loader = new EXRLoader();
  if (kind === 'float') loader.setDataType(THREE.FloatType);
  const tex = loader.parse(toArrayBuffer(file));
  check(tex.width === W && tex.height === H, `${name} is ${W}x${H} (got ${tex.width}x${tex.height})`);
  const wantType = kind === 'float' ? THREE.FloatType : THREE.HalfFloatType;
  check(tex.type === wantType, `${name}: EXRLoader type ${tex.type}, expected ${wantType}`);
  check(tex.data instanceof (kind === 'float' ? Float32Array : Uint16Array), `${name}: data array type`);
  check(tex.data.length === 4 * W * H, `${name}: RGBA`);
  check(tex.flipY === false, `${name}: EXRLoader stores rows bottom-up, flipY = false`);
  compare(`${name} (EXRLoader)`, flipRows(tex.data, W, H), tex.type, equirectDirs(W, H), tolerances[kind]);
}

// --- six faces into a CubeTexture, loaded the way an app does (HDRCubeTextureLoader, through
// its FileLoader; data: URLs since Node's fetch reads no file: URLs)
{
  const N = 16;
  const dir = exportSky('faces-hdr', ['--layout', 'faces', '--format', 'hdr', '--size', String(N)]);
  const ids = ['px', 'nx', 'py', 'ny', 'pz', 'nz'];
  const urls = ids.map((id) => {
    const file = path.join(dir, `three-check_${id}.hdr`);
    return 'data:application/octet-stream;base64,' + fs.readFileSync(file).toString('base64');
  });
  const cube = await new HDRCubeTextureLoader().setDataType(THREE.FloatType).loadAsync(urls);
  check(cube.isCubeTexture === true && cube.isRenderTargetTexture === false, 'a CubeTexture (x is negated when sampled)');
  check(cube.flipY === false, 'CubeTexture flipY = false (row 0 at t = 0)');
  check(cube.images.length === 6, `six face images (got ${cube.images.length})`);
  // OpenGL's major-axis table: the cube direction of face f at (sc, tc).
  const glDir = [
    (sc, tc) => [1, -tc, -sc], (sc, tc) => [-1, -tc, sc], (sc, tc) => [sc, 1, tc],
    (sc, tc) => [sc, -1, -tc], (sc, tc) => [sc, -tc, 1], (sc, tc) => [-sc, -tc, -1],
  ];
  const data = new Float32Array(6 * N * N * 4);
  const dirs = [];
  let best = -1, at = -1;
  for (let f = 0; f < 6; f++) {
    const img = cube.images[f].image;
    check(img.width === N && img.height === N && img.data.length === 4 * N * N, `face ${ids[f]} is ${N}x${N} RGBA`);
    data.set(img.data, f * N * N * 4);
    for (let y = 0; y < N; y++)
      for (let x = 0; x < N; x++) {
        const g = glDir[f](2 * (x + 0.5) / N - 1, 2 * (y + 0.5) / N - 1);
        const len = Math.hypot(...g);
        dirs.push([-g[0] / len, g[1] / len, g[2] / len]);  // three samples the cube at (-x, y, z)
        const i = (y * N + x) * 4;
        const l = 0.2126 * img.data[i] + 0.7152 * img.data[i + 1] + 0.0722 * img.data[i + 2];
        if (l > best) { best = l; at = f; }
      }
  }
  compare('cube faces .hdr (HDRCubeTextureLoader)', data, THREE.FloatType, dirs, tolerances.hdr);
  // The face three's lookup of the sun's direction selects: GL lookup of (-x, y, z).
  const s = [-sunDir[0], sunDir[1], sunDir[2]].map(Math.abs);
  const m = s.indexOf(Math.max(...s));
  const wantFace = 2 * m + ([-sunDir[0], sunDir[1], sunDir[2]][m] >= 0 ? 0 : 1);
  check(at === wantFace, `the sun is brightest in face ${ids[at]}, three samples it in ${ids[wantFace]}`);
}

console.log(`three ${THREE.REVISION}: ${checks - failures}/${checks} checks passed`);
process.exit(failures === 0 ? 0 : 1);
