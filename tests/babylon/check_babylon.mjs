// Babylon.js reads our --target babylon exports, with its own code (npm @babylonjs/core, pinned
// in tests/babylon/package-lock.json), in Node on a NullEngine, and the sun must land where
// Babylon's skybox samples it.
//
// What is Babylon's and what is ours:
//   - Babylon's: CubeTexture(rootUrl, scene, [six extensions]) -> ThinEngine.createCubeTexture ->
//     AbstractEngine.createCubeTextureBase -> _cascadeLoadImgs -> LoadImage, which ends in
//     gl.texImage2D(<cube face target>, ..., image); HDRCubeTexture(url, scene, size) ->
//     EnvCubeTexture._loadTexture -> ThinEngine.createRawCubeTextureFromUrl -> LoadFile ->
//     GetCubeMapTextureData (RGBE_ReadHeader, RGBE_ReadPixels,
//     PanoramaToCubeMapTools.ConvertPanoramaToCubemap) -> EnvCubeTexture._FacesMapping ->
//     updateRawCubeTexture -> gl.texImage2D(<cube face target>, ..., floats).
//   - Ours (stand-ins for the browser, not for Babylon): an XMLHttpRequest that reads files from
//     disk, an Image that decodes PNG with pngjs, and a WebGL context that records which data
//     is uploaded to which cube face target and whether UNPACK_FLIP_Y_WEBGL is set. The GL enum
//     values below are the WebGL spec's; which file goes to which face is Babylon's doing.
//   - Ours, written from the OpenGL spec: the cube map lookup (major axis, sc, tc; OpenGL ES 3.0
//     section 3.8.10, table 3.21), and texel (s, t) -> (column floor(s N), row floor(t N)), row 0
//     being the first row uploaded when UNPACK_FLIP_Y_WEBGL is off.
//   - The direction Babylon's skybox hands to that lookup is its left-handed world direction,
//     unchanged: default.vertex.fx `vPositionUVW = positionUpdated` (under REFLECTIONMAP_SKYBOX),
//     reflectionFunction.fx `computeSkyBoxCoords(vPositionUVW, reflectionMatrix)` =
//     `vec3(reflectionMatrix * vec4(positionW, 1.))` with the texture's identity reflection
//     matrix, then default.fragment.fx `textureCube(reflectionCubeSampler, vReflectionUVW)`, with
//     `vReflectionUVW.z *= -1.0` only under REFLECTIONMAP_OPPOSITEZ, which
//     materialHelper.functions PrepareDefinesForReflection sets only for a right-handed scene or
//     a texture with invertZ. The script checks those strings in the pinned version's shaders and
//     the defines a StandardMaterial skybox gets, so that a Babylon that changes this fails here.
//
// Frames: the style frame is right-handed, +Y up, azimuth 0 = -Z, azimuth 90 = +X, sun
// d = (sin az cos el, sin el, -cos az cos el). Babylon's world is left-handed, +Y up, +Z forward,
// +X right: the style's forward (-Z) is Babylon's +Z, so style (x, y, z) is Babylon (x, y, -z).
//
// For each sun: the brightest texel over the six faces Babylon uploaded (r + g + b) must be on the
// face, and within 1 texel of the texel, that the GL cube lookup of the Babylon-axes sun gives.
// Usage: AOAS=<aoas> node check_babylon.mjs <source dir> <babylon cache dir> <work dir>
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';

const [src, cache, work] = process.argv.slice(2);
const aoas = process.env.AOAS;
if (!src || !cache || !work || !aoas) {
  console.error('usage: AOAS=<aoas> node check_babylon.mjs <source dir> <babylon cache dir> <work dir>');
  process.exit(2);
}

process.chdir(work); // Babylon gets URLs relative to the work folder
let failures = 0;
function check(ok, what) {
  if (!ok) failures++;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  return ok;
}

const requireFromCache = createRequire(path.join(cache, 'package.json'));
const { PNG } = requireFromCache('pngjs');

// ---- browser stand-ins --------------------------------------------------------------------
// Every URL Babylon asks for, in order, through XMLHttpRequest or Image.
const requested = [];
const readUrl = (url) => fs.readFileSync(url.startsWith('file://') ? new URL(url) : url);

class FakeXMLHttpRequest {
  static UNSENT = 0;
  static OPENED = 1;
  static DONE = 4;
  constructor() {
    this.readyState = 0;
    this.status = 0;
    this.statusText = '';
    this.response = null;
    this.responseType = '';
    this.responseURL = '';
    this._listeners = new Map();
  }
  open(method, url) {
    this._url = url;
    this.readyState = 1;
  }
  setRequestHeader() {}
  getResponseHeader() {
    return null;
  }
  addEventListener(type, fn) {
    if (!this._listeners.has(type)) this._listeners.set(type, []);
    this._listeners.get(type).push(fn);
  }
  removeEventListener(type, fn) {
    const list = this._listeners.get(type) || [];
    const i = list.indexOf(fn);
    if (i >= 0) list.splice(i, 1);
  }
  abort() {}
  _fire(type) {
    for (const fn of [...(this._listeners.get(type) || [])]) fn.call(this, { type, target: this });
  }
  send() {
    setImmediate(() => {
      requested.push(this._url);
      try {
        const b = readUrl(this._url);
        this.response = b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);
        this.status = 200;
        this.statusText = 'OK';
      } catch (e) {
        this.status = 404;
        this.statusText = 'Not Found';
      }
      this.responseURL = this._url;
      this.readyState = 4;
      this._fire('readystatechange');
      this._fire(this.status === 200 ? 'load' : 'error');
      this._fire('loadend');
    });
  }
}

// An <img>: setting src decodes the PNG; pixels are RGBA, row 0 the image's top row.
class FakeImage extends EventTarget {
  constructor() {
    super();
    this.width = 0;
    this.height = 0;
    this.crossOrigin = null;
  }
  set src(url) {
    this._src = url;
    setImmediate(() => {
      requested.push(url);
      try {
        const png = PNG.sync.read(readUrl(url));
        this.width = this.naturalWidth = png.width;
        this.height = this.naturalHeight = png.height;
        this.pixels = png.data;
        this.dispatchEvent(new Event('load'));
      } catch (e) {
        this.dispatchEvent(new Event('error'));
      }
    });
  }
  get src() {
    return this._src;
  }
}

globalThis.XMLHttpRequest = FakeXMLHttpRequest;
globalThis.Image = FakeImage;
globalThis.HTMLImageElement = FakeImage;
globalThis.document ??= new EventTarget(); // LoadImage listens for securitypolicyviolation

// WebGL enum values from the WebGL 1/2 specs (only those Babylon's texture paths read).
const GL = {
  TEXTURE_2D: 0x0de1, TEXTURE_CUBE_MAP: 0x8513,
  TEXTURE_CUBE_MAP_POSITIVE_X: 0x8515, TEXTURE_CUBE_MAP_NEGATIVE_X: 0x8516,
  TEXTURE_CUBE_MAP_POSITIVE_Y: 0x8517, TEXTURE_CUBE_MAP_NEGATIVE_Y: 0x8518,
  TEXTURE_CUBE_MAP_POSITIVE_Z: 0x8519, TEXTURE_CUBE_MAP_NEGATIVE_Z: 0x851a,
  UNSIGNED_BYTE: 0x1401, FLOAT: 0x1406, HALF_FLOAT: 0x140b, HALF_FLOAT_OES: 0x8d61,
  ALPHA: 0x1906, RGB: 0x1907, RGBA: 0x1908, LUMINANCE: 0x1909, LUMINANCE_ALPHA: 0x190a,
  RED: 0x1903, RG: 0x8227, RED_INTEGER: 0x8d94, RG_INTEGER: 0x8228, RGB_INTEGER: 0x8d98, RGBA_INTEGER: 0x8d99,
  R8: 0x8229, RG8: 0x822b, RGB8: 0x8051, RGBA8: 0x8058, SRGB8: 0x8c41, SRGB8_ALPHA8: 0x8c43,
  R16F: 0x822d, RG16F: 0x822f, RGB16F: 0x881b, RGBA16F: 0x881a,
  R32F: 0x822e, RG32F: 0x8230, RGB32F: 0x8815, RGBA32F: 0x8814,
  UNPACK_FLIP_Y_WEBGL: 0x9240, UNPACK_PREMULTIPLY_ALPHA_WEBGL: 0x9241, UNPACK_ALIGNMENT: 0x0cf5,
  TEXTURE_MAG_FILTER: 0x2800, TEXTURE_MIN_FILTER: 0x2801, TEXTURE_WRAP_S: 0x2802, TEXTURE_WRAP_T: 0x2803,
  TEXTURE_WRAP_R: 0x8072, TEXTURE_MAX_LEVEL: 0x813d, CLAMP_TO_EDGE: 0x812f, REPEAT: 0x2901,
  NEAREST: 0x2600, LINEAR: 0x2601, NEAREST_MIPMAP_NEAREST: 0x2700, LINEAR_MIPMAP_NEAREST: 0x2701,
  NEAREST_MIPMAP_LINEAR: 0x2702, LINEAR_MIPMAP_LINEAR: 0x2703,
};
const faceName = {
  [GL.TEXTURE_CUBE_MAP_POSITIVE_X]: '+X', [GL.TEXTURE_CUBE_MAP_NEGATIVE_X]: '-X',
  [GL.TEXTURE_CUBE_MAP_POSITIVE_Y]: '+Y', [GL.TEXTURE_CUBE_MAP_NEGATIVE_Y]: '-Y',
  [GL.TEXTURE_CUBE_MAP_POSITIVE_Z]: '+Z', [GL.TEXTURE_CUBE_MAP_NEGATIVE_Z]: '-Z',
};
// Records uploads: { target, flipY, width, height, format, type, source | pixels }.
const uploads = [];
const unknownGl = new Set();
function makeRecordingGl() {
  let flipY = false;
  const calls = {
    pixelStorei(pname, value) {
      if (pname === GL.UNPACK_FLIP_Y_WEBGL) flipY = !!value;
    },
    texImage2D(target, level, internalFormat, ...rest) {
      if (level !== 0) return;
      if (rest.length === 3) {
        const [format, type, source] = rest; // (target, level, internalformat, format, type, source)
        uploads.push({ target, flipY, width: source.width, height: source.height, format, type, source });
      } else {
        const [width, height, , format, type, pixels] = rest;
        if (pixels) uploads.push({ target, flipY, width, height, format, type, pixels });
      }
    },
    createTexture: () => ({}),
    getParameter: () => 0,
    getExtension: () => null,
  };
  return new Proxy(calls, {
    get(obj, prop) {
      if (prop in obj) return obj[prop];
      if (typeof prop === 'string' && prop in GL) return GL[prop];
      if (typeof prop === 'string' && /^[A-Z0-9_]+$/.test(prop)) {
        unknownGl.add(prop);
        return 0x7f000000 + unknownGl.size;
      }
      return () => undefined; // any other gl call: nothing to do
    },
  });
}

// ---- Babylon ------------------------------------------------------------------------------
const coreRoot = path.join(cache, 'node_modules', '@babylonjs', 'core');
const bjsVersion = JSON.parse(fs.readFileSync(path.join(coreRoot, 'package.json'), 'utf8')).version;
const BABYLON = await import(pathToFileURL(path.join(coreRoot, 'index.js')).href);
const shaderText = async (rel) => (await import(pathToFileURL(path.join(coreRoot, rel)).href));
const { NullEngine, Scene, CubeTexture, HDRCubeTexture, EnvCubeTexture, StandardMaterial, MeshBuilder, Texture,
  FreeCamera, Vector3, Logger } = BABYLON;
Logger.LogLevels = Logger.ErrorLogLevel;
console.log(`Babylon.js ${bjsVersion} (@babylonjs/core), NullEngine`);

const engine = new NullEngine();
engine._gl = makeRecordingGl();
// A desktop WebGL2 browser has linear-filtered float textures; NullEngine reports none, which
// would make EnvCubeTexture clamp the HDR faces to bytes. With these, Babylon uploads its floats.
engine._caps.textureFloat = true;
engine._caps.textureFloatLinearFiltering = true;
const scene = new Scene(engine);
new FreeCamera('camera', Vector3.Zero(), scene);

// ---- frames and the GL cube lookup (ours) -------------------------------------------------
const rad = (deg) => (deg * Math.PI) / 180;
const styleSun = (az, el) => [Math.sin(rad(az)) * Math.cos(rad(el)), Math.sin(rad(el)), -Math.cos(rad(az)) * Math.cos(rad(el))];
// Style (right-handed, forward -Z) to Babylon (left-handed, forward +Z): negate z.
const styleToBabylon = ([x, y, z]) => [x, y, -z];
const angleDeg = (a, b) => {
  const na = Math.hypot(...a), nb = Math.hypot(...b);
  const c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (na * nb);
  return (Math.acos(Math.min(1, Math.max(-1, c))) * 180) / Math.PI;
};
// OpenGL ES 3.0 table 3.21: major axis direction -> target, sc, tc, ma.
function glCubeLookup([rx, ry, rz]) {
  const ax = Math.abs(rx), ay = Math.abs(ry), az = Math.abs(rz);
  let target, sc, tc, ma;
  if (ax >= ay && ax >= az) {
    ma = ax;
    if (rx > 0) [target, sc, tc] = [GL.TEXTURE_CUBE_MAP_POSITIVE_X, -rz, -ry];
    else [target, sc, tc] = [GL.TEXTURE_CUBE_MAP_NEGATIVE_X, rz, -ry];
  } else if (ay >= az) {
    ma = ay;
    if (ry > 0) [target, sc, tc] = [GL.TEXTURE_CUBE_MAP_POSITIVE_Y, rx, rz];
    else [target, sc, tc] = [GL.TEXTURE_CUBE_MAP_NEGATIVE_Y, rx, -rz];
  } else {
    ma = az;
    if (rz > 0) [target, sc, tc] = [GL.TEXTURE_CUBE_MAP_POSITIVE_Z, rx, -ry];
    else [target, sc, tc] = [GL.TEXTURE_CUBE_MAP_NEGATIVE_Z, -rx, -ry];
  }
  return { target, s: (sc / ma + 1) / 2, t: (tc / ma + 1) / 2 };
}

// ---- exports ------------------------------------------------------------------------------
function exportSky(name, sun, args) {
  const style = {
    format: 'aoas-style', version: 1, name,
    sun: { azimuthDeg: sun.az, elevationDeg: sun.el, disk: { visible: true, angularRadiusDeg: 2.5, limbDarkening: 0.0 } },
    clouds: { coverage: 0.0 },
  };
  const dir = path.join(work, `${name}-${args.includes('equirect') ? 'equirect' : 'faces'}`);
  fs.mkdirSync(dir, { recursive: true });
  const stylePath = path.join(dir, 'style.json');
  fs.writeFileSync(stylePath, JSON.stringify(style));
  const out = execFileSync(aoas, ['export', stylePath, '--target', 'babylon', '-o', dir, '--backend', 'cpu', '--force', ...args],
    { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] });
  // The file names are printed one a line, indented, after the summary line.
  const files = out.split('\n').filter((l) => /^\s+\S/.test(l)).map((l) => path.resolve(l.trim()));
  return { dir, files };
}

// The sidecar's sun against our own conversion.
function checkSidecar(label, files, sun) {
  const sidecar = files.find((f) => f.endsWith('.aoas.json'));
  if (!check(!!sidecar && fs.existsSync(sidecar), `${label}: sidecar .aoas.json written`)) return;
  const meta = JSON.parse(fs.readFileSync(sidecar, 'utf8'));
  const d = styleSun(sun.az, sun.el);
  const engineDir = meta.sun?.directionEngine, styleDir = meta.sun?.direction;
  const eErr = Array.isArray(engineDir) ? angleDeg(engineDir, styleToBabylon(d)) : NaN;
  const sErr = Array.isArray(styleDir) ? angleDeg(styleDir, d) : NaN;
  check(eErr <= 0.1, `${label}: sidecar sun.directionEngine [${engineDir?.map((v) => v.toFixed(4))}] is the Babylon-axes sun `
    + `[${styleToBabylon(d).map((v) => v.toFixed(4))}] (off by ${eErr.toFixed(4)} deg, allowed 0.1)`);
  check(sErr <= 0.1, `${label}: sidecar sun.direction is the style-frame sun (off by ${sErr.toFixed(4)} deg, allowed 0.1)`);
}

// Brightest texel (r + g + b) over six uploaded faces; faces: Map target -> {size, value(x, y)}.
// Texels within `tie` of the brightest count as tied (the PNG faces are dithered by one 8-bit
// step a channel; Babylon's panorama conversion samples nearest, so neighbours can repeat one
// panorama pixel exactly); every tied texel is checked, and their centroid reported.
function brightest(faces, tie) {
  let best = -Infinity;
  for (const f of faces.values())
    for (let y = 0; y < f.size; y++) for (let x = 0; x < f.size; x++) best = Math.max(best, f.value(x, y));
  const hits = [];
  for (const [target, f] of faces)
    for (let y = 0; y < f.size; y++) for (let x = 0; x < f.size; x++) if (f.value(x, y) >= best - tie) hits.push({ target, x, y });
  const cx = hits.reduce((a, h) => a + h.x, 0) / hits.length, cy = hits.reduce((a, h) => a + h.y, 0) / hits.length;
  return { value: best, hits, targets: [...new Set(hits.map((h) => h.target))], x: cx, y: cy };
}

// Where the GL cube lookup puts a direction: face target, exact position (texels), texel.
function lookupTexel(dir, faces, size) {
  const look = glCubeLookup(dir);
  const flipY = faces.get(look.target)?.flipY;
  // Row 0 is the first row uploaded; with UNPACK_FLIP_Y_WEBGL on it would be the last.
  const fs_ = look.s * size, ft = flipY ? size - look.t * size : look.t * size;
  return { ...look, fs: fs_, ft, x: Math.min(size - 1, Math.floor(fs_)), y: Math.min(size - 1, Math.floor(ft)) };
}
// Largest distance (texels, per axis) of the tied brightest texels from texel `at`; Infinity when
// one is on another face.
const worstOffset = (peak, at) =>
  Math.max(...peak.hits.map((h) => (h.target === at.target ? Math.max(Math.abs(h.x - at.x), Math.abs(h.y - at.y)) : Infinity)));

function checkSun(label, faces, sun, size, tie) {
  const dirB = styleToBabylon(styleSun(sun.az, sun.el));
  const at = lookupTexel(dirB, faces, size);
  const peak = brightest(faces, tie);
  const worst = worstOffset(peak, at);
  const where = `${peak.targets.map((t) => faceName[t]).join('+')} (${peak.x.toFixed(2)}, ${peak.y.toFixed(2)})`
    + (peak.hits.length > 1 ? ` (centroid of ${peak.hits.length} tied)` : '');
  const exact = `(${(peak.x + 0.5 - at.fs).toFixed(2)}, ${(peak.y + 0.5 - at.ft).toFixed(2)})`;
  check(worst <= 1, `${label}: sun az ${sun.az} el ${sun.el}, Babylon dir [${dirB.map((v) => v.toFixed(4))}] -> GL face `
    + `${faceName[at.target]} s ${at.s.toFixed(4)} t ${at.t.toFixed(4)} -> texel (${at.x}, ${at.y}); brightest texel on ${where}, `
    + `offset (${(peak.x - at.x).toFixed(2)}, ${(peak.y - at.y).toFixed(2)}) texels, worst ${worst === Infinity ? 'on another face' : worst} (allowed 1); ${exact} from the exact sun`);
  // The check has teeth: the style-frame direction, z left as it is, must land elsewhere.
  const wrong = lookupTexel(styleSun(sun.az, sun.el), faces, size);
  const wrongWorst = worstOffset(peak, wrong);
  check(wrongWorst > 1, `${label}: (control) the unconverted style-frame direction would give ${faceName[wrong.target]} `
    + `texel (${wrong.x}, ${wrong.y}), ${wrongWorst === Infinity ? 'another face' : `${wrongWorst} texels`} from the brightest: this check tells the frames apart`);
}

const waitFor = (make) => new Promise((resolve, reject) => {
  const timer = setTimeout(() => reject(new Error('Babylon did not finish loading within 20 s')), 20000);
  make(() => { clearTimeout(timer); resolve(); }, (msg, e) => { clearTimeout(timer); reject(new Error(`${msg}${e ? `: ${e}` : ''}`)); });
});

const suns = [
  { tag: 'high', az: 30, el: 60 },
  { tag: 'horizon', az: -60, el: 3 },
  { tag: 'behind', az: 160, el: 20 },
];
const exts = ['_px.png', '_py.png', '_pz.png', '_nx.png', '_ny.png', '_nz.png'];
// Which GL face target a file named _px ... _nz is meant for (the naming convention).
const extTarget = {
  _px: GL.TEXTURE_CUBE_MAP_POSITIVE_X, _nx: GL.TEXTURE_CUBE_MAP_NEGATIVE_X,
  _py: GL.TEXTURE_CUBE_MAP_POSITIVE_Y, _ny: GL.TEXTURE_CUBE_MAP_NEGATIVE_Y,
  _pz: GL.TEXTURE_CUBE_MAP_POSITIVE_Z, _nz: GL.TEXTURE_CUBE_MAP_NEGATIVE_Z,
};

// ---- Babylon's skybox lookup is the world direction, unchanged ----------------------------
{
  const vs = (await shaderText('Shaders/default.vertex.js')).defaultVertexShader.shader;
  const fs_ = (await shaderText('Shaders/default.fragment.js')).defaultPixelShader.shader;
  const rf = (await shaderText('Shaders/ShadersInclude/reflectionFunction.js')).reflectionFunction.shader;
  check(/#ifdef REFLECTIONMAP_SKYBOX\s*vPositionUVW=positionUpdated;/.test(vs),
    'default.vertex.fx: REFLECTIONMAP_SKYBOX sets vPositionUVW = positionUpdated (the skybox vertex, unchanged)');
  check(/#ifdef REFLECTIONMAP_SKYBOX\s*return computeSkyBoxCoords\(vPositionUVW,reflectionMatrix\);/.test(rf)
    && /vec3 computeSkyBoxCoords\(vec3 positionW,mat4 reflectionMatrix\)\s*\{return vec3\(reflectionMatrix\*vec4\(positionW,1\.\)\);\}/.test(rf),
    'reflectionFunction.fx: skybox coords = reflectionMatrix * vPositionUVW');
  check(/vReflectionUVW=computeReflectionCoords\(vec4\(vPositionW,1\.0\),normalW\);\s*#ifdef REFLECTIONMAP_OPPOSITEZ\s*vReflectionUVW\.z\*=-1\.0;\s*#endif\s*#ifdef REFLECTIONMAP_3D/.test(fs_)
    && /textureCube\(reflectionCubeSampler,vReflectionUVW\)/.test(fs_),
    'default.fragment.fx: textureCube(reflectionCubeSampler, vReflectionUVW), z negated only under REFLECTIONMAP_OPPOSITEZ');
}

// ---- faces: CubeTexture(rootUrl, scene, extensions) ---------------------------------------
let skyboxChecked = false;
for (const sun of suns) {
  const name = `bab-${sun.tag}`;
  const size = 32;
  const { dir, files } = exportSky(name, sun, ['--size', String(size)]);
  const label = `faces ${sun.tag}`;
  // A relative URL, as a web page would use: Babylon reads an extension (.env, .dds, ...) off
  // the root URL's last dot, which must not come from a folder name.
  const rootUrl = path.relative(work, path.join(dir, name));
  const want = exts.map((e) => rootUrl + e);
  const pngs = files.filter((f) => f.endsWith('.png'));
  check(pngs.length === 6 && want.every((w) => pngs.includes(path.resolve(work, w))) && files.length === 7,
    `${label}: aoas printed the six ${name}_{px,py,pz,nx,ny,nz}.png and the sidecar (${files.map((f) => path.basename(f)).join(' ')})`);
  checkSidecar(label, files, sun);

  requested.length = 0;
  uploads.length = 0;
  let cube;
  try {
    await waitFor((ok, err) => {
      cube = new CubeTexture(rootUrl, scene, exts, false, null, ok, err);
    });
  } catch (e) {
    check(false, `${label}: Babylon CubeTexture did not load: ${e.message}`);
    continue;
  }
  const got = [...requested].sort(), wanted = [...want].sort();
  check(JSON.stringify(got) === JSON.stringify(wanted),
    `${label}: Babylon requested exactly our six files (${requested.map((u) => path.basename(u)).join(' ')})`);
  const faces = new Map();
  let mapped = 0;
  const assigned = [];
  for (const u of uploads) {
    const file = u.source?.src;
    const m = file && /(_[pn][xyz])\.png$/.exec(file);
    assigned.push(`${m ? m[1] : '?'}->${faceName[u.target] ?? u.target}${u.flipY ? '(flipY)' : ''}`);
    if (m && extTarget[m[1]] === u.target && u.width === size && u.height === size) mapped++;
    const px = u.source.pixels;
    faces.set(u.target, {
      size: u.width, flipY: u.flipY,
      value: (x, y) => px[4 * (y * u.width + x)] + px[4 * (y * u.width + x) + 1] + px[4 * (y * u.width + x) + 2],
    });
  }
  check(uploads.length === 6 && faces.size === 6 && mapped === 6,
    `${label}: Babylon uploaded each ${size}x${size} file to the GL face its name says (${assigned.join(' ')})`);
  check(uploads.every((u) => !u.flipY), `${label}: Babylon uploads the faces with UNPACK_FLIP_Y_WEBGL off (first row = t 0)`);
  if (!skyboxChecked) {
    // The defines a StandardMaterial skybox gets in this (left-handed) scene.
    skyboxChecked = true;
    const box = MeshBuilder.CreateBox('skyBox', { size: 100 }, scene);
    const mat = new StandardMaterial('skyBox', scene);
    mat.backFaceCulling = false;
    mat.disableLighting = true;
    mat.reflectionTexture = cube;
    cube.coordinatesMode = Texture.SKYBOX_MODE;
    box.material = mat;
    box.infiniteDistance = true;
    mat.isReadyForSubMesh(box, box.subMeshes[0], false);
    const defs = box.subMeshes[0].materialDefines;
    check(!!defs && defs.REFLECTIONMAP_SKYBOX === true && defs.REFLECTIONMAP_3D === true && defs.REFLECTIONMAP_OPPOSITEZ === false
      && scene.useRightHandedSystem === false && cube.getReflectionTextureMatrix().isIdentity(),
      `StandardMaterial skybox in a left-handed scene: REFLECTIONMAP_SKYBOX ${defs?.REFLECTIONMAP_SKYBOX}, `
      + `REFLECTIONMAP_3D ${defs?.REFLECTIONMAP_3D}, REFLECTIONMAP_OPPOSITEZ ${defs?.REFLECTIONMAP_OPPOSITEZ}, `
      + `reflection matrix identity ${cube.getReflectionTextureMatrix().isIdentity()}`);
    box.dispose();
    mat.dispose();
  }
  checkSun(label, faces, sun, size, 3);
  cube.dispose();
}

// ---- equirect .hdr: HDRCubeTexture(url, scene, size) --------------------------------------
check(JSON.stringify(EnvCubeTexture?._FacesMapping) === JSON.stringify(['right', 'left', 'up', 'down', 'front', 'back']),
  `EnvCubeTexture._FacesMapping (Babylon's panorama face -> +X..-Z order) is ${JSON.stringify(EnvCubeTexture?._FacesMapping)}`);
for (const sun of suns) {
  const name = `bab-${sun.tag}`;
  const pano = 64, size = 32;
  const { files } = exportSky(name, sun, ['--layout', 'equirect', '--format', 'hdr', '--size', String(pano)]);
  const label = `equirect ${sun.tag}`;
  const hdr = files.find((f) => f.endsWith(`${name}_equirect.hdr`));
  check(!!hdr && files.length === 2, `${label}: aoas printed ${name}_equirect.hdr and the sidecar (${files.map((f) => path.basename(f)).join(' ')})`);
  checkSidecar(label, files, sun);
  if (!hdr) continue;
  const header = BABYLON.HDRTools.RGBE_ReadHeader(new Uint8Array(fs.readFileSync(hdr)));
  check(header.width === 2 * pano && header.height === pano,
    `${label}: Babylon's RGBE_ReadHeader reads ${header.width}x${header.height} (want ${2 * pano}x${pano})`);

  const hdrUrl = path.relative(work, hdr);
  requested.length = 0;
  uploads.length = 0;
  let tex;
  try {
    await waitFor((ok, err) => {
      // url, scene, size, noMipmap, generateHarmonics, gammaSpace, prefilterOnLoad, onLoad, onError
      tex = new HDRCubeTexture(hdrUrl, scene, size, true, false, false, false, ok, err);
    });
  } catch (e) {
    check(false, `${label}: Babylon HDRCubeTexture did not load: ${e.message}`);
    continue;
  }
  check(requested.length === 1 && requested[0] === hdrUrl, `${label}: Babylon requested our .hdr (${requested.map((u) => path.basename(u)).join(' ')})`);
  const faces = new Map();
  for (const u of uploads) {
    const channels = u.pixels.length / (u.width * u.height);
    const px = u.pixels;
    faces.set(u.target, {
      size: u.width, flipY: u.flipY,
      value: (x, y) => px[channels * (y * u.width + x)] + px[channels * (y * u.width + x) + 1] + px[channels * (y * u.width + x) + 2],
    });
  }
  const allFloat = uploads.every((u) => u.pixels instanceof Float32Array && u.type === GL.FLOAT);
  check(uploads.length === 6 && faces.size === 6 && allFloat && uploads.every((u) => u.width === size),
    `${label}: Babylon uploaded six ${size}x${size} float faces (${uploads.map((u) => `${faceName[u.target]}${u.flipY ? '(flipY)' : ''}`).join(' ')})`);
  checkSun(label, faces, sun, size, 0);
  tex.dispose();
}

if (unknownGl.size) console.log(`(gl constants Babylon read that the stand-in does not define: ${[...unknownGl].join(' ')})`);
scene.dispose();
engine.dispose();
if (failures) {
  console.log(`babylon_loaders: ${failures} check(s) failed`);
  process.exit(1);
}
console.log('babylon_loaders: all checks passed');
