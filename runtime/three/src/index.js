// aoas-sky-three: an AOAS Sky Studio style, drawn live in three.js with the aoas tool's own sky
// model (its GLSL, generated from shaders/ at build time).
//
//   import { AoasSky } from 'aoas-sky-three';
//   const sky = await AoasSky.load('sunset.json', { renderer });
//   scene.add(sky.mesh, sky.sunLight, sky.sunLight.target);
//
// The style's frame is three's world frame: +Y up, azimuth 0 along -Z, azimuth 90 along +X.
import * as THREE from 'three';
import { loadStyle, normalizeStyle, StyleError, defaultStyle } from './style.js';
import {
  makeSkyParams,
  makePatternParams,
  packPatternBlock,
  kPatternBlockBytes,
  shaderFeatures,
  runtimeTier,
  toneOperatorId,
  kMsTableWidth,
  kMsTableHeight,
  kModelIntegrated,
  kModelLut,
} from './params.js';
import { skyFragmentShader, skyVertexShader, fullScreenVertexShader, transmittanceBakeShader, multipleScatteringBakeShader } from './shaders.js';

export { StyleError, loadStyle, normalizeStyle, defaultStyle };

const PATTERN_BINDING = 0;  // the uniform block's binding point (every program's default)
const VECTOR_FIELDS = new Set([
  'rayleighScattering', 'mieScattering', 'mieExtinction', 'ozoneAbsorption', 'oneilRayleigh', 'oneilMieScattering',
  'oneilExtinction', 'sunIlluminance', 'sunDirection', 'sunDiskRadiance', 'groundColor', 'groundAlbedo', 'groundAmbient',
]);

function skyUniformValue(p) {
  const value = {};
  for (const [k, v] of Object.entries(p)) value[k] = VECTOR_FIELDS.has(k) ? new THREE.Vector3(v[0], v[1], v[2]) : v;
  return value;
}

function floatTarget(width, height, count = 1) {
  return new THREE.WebGLRenderTarget(width, height, {
    type: THREE.FloatType,
    format: THREE.RGBAFormat,
    minFilter: THREE.NearestFilter,
    magFilter: THREE.NearestFilter,
    depthBuffer: false,
    generateMipmaps: false,
    count,
  });
}

function fullScreenTriangle() {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute([-1, -1, 0, 3, -1, 0, -1, 3, 0], 3));
  return g;
}

// Where JSON pointer `path` ("/sun/elevationDeg") lives in `style`, set to `value`.
function setAtPointer(style, path, value) {
  const keys = path.split('/').filter((k) => k.length);
  if (!keys.length) throw new StyleError('set', [`${path}: not a field`]);
  let node = style;
  for (const key of keys.slice(0, -1)) {
    if (node[key] === undefined || typeof node[key] !== 'object') throw new StyleError('set', [`${path}: no such field`]);
    node = node[key];
  }
  node[keys[keys.length - 1]] = value;
}

export class AoasSky {
  // AoasSky.load(urlOrObject, { renderer }): reads and checks the style (StyleError, one line per
  // problem: the source, the JSON pointer, what was expected, the value) and prepares the sky.
  static async load(source, options = {}) {
    const style = await loadStyle(source);
    return new AoasSky(style, options);
  }

  constructor(style, { renderer, output = 'display' } = {}) {
    if (!renderer) throw new Error('AoasSky needs { renderer } (a THREE.WebGLRenderer): the tables are baked on its GPU');
    this.renderer = renderer;
    this.output = output;  // 'display': the style's own tone map to sRGB; 'linear': radiance
    this._ubo = null;
    this._patternBytes = new ArrayBuffer(kPatternBlockBytes);
    this._quad = fullScreenTriangle();
    this._camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
    this.mesh = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), new THREE.RawShaderMaterial());
    this.mesh.frustumCulled = false;
    this.mesh.renderOrder = -1e9;
    this.mesh.name = 'AoasSky';
    this.mesh.onBeforeRender = () => this._bindPattern();
    this.sunLight = new THREE.DirectionalLight(0xffffff, 1);
    this.sunLight.name = 'AoasSky sun';
    this.setStyle(style);
  }

  // The whole style at once (an object; checked like load).
  setStyle(style) {
    this.style = normalizeStyle(structuredClone(style), 'style');
    this._rebuild();
  }

  // Any one field by its JSON pointer, e.g. set('/clouds/coverage', 0.6); checked against the schema.
  set(pointer, value) {
    const next = structuredClone(this.style);
    setAtPointer(next, pointer, value);
    this.setStyle(next);
  }

  // The sun by azimuth and elevation (degrees).
  setSun(azimuthDeg, elevationDeg) {
    const next = structuredClone(this.style);
    next.sun.azimuthDeg = azimuthDeg;
    next.sun.elevationDeg = elevationDeg;
    this.setStyle(next);
  }

  get tier() {
    return this._tier;
  }

  _uploadPattern(q) {
    packPatternBlock(q, this._patternBytes);
    const gl = this.renderer.getContext();
    if (!this._ubo) this._ubo = gl.createBuffer();
    gl.bindBuffer(gl.UNIFORM_BUFFER, this._ubo);
    gl.bufferData(gl.UNIFORM_BUFFER, this._patternBytes, gl.DYNAMIC_DRAW);
    gl.bindBuffer(gl.UNIFORM_BUFFER, null);
  }

  _bindPattern() {
    if (!this._ubo) return;
    const gl = this.renderer.getContext();
    gl.bindBufferBase(gl.UNIFORM_BUFFER, PATTERN_BINDING, this._ubo);
  }

  _material(fragmentShader, uniforms, extra = {}) {
    return new THREE.RawShaderMaterial({
      glslVersion: THREE.GLSL3,
      vertexShader: extra.vertexShader ?? fullScreenVertexShader,
      fragmentShader,
      uniforms,
      depthTest: false,
      depthWrite: false,
      ...extra.options,
    });
  }

  _draw(material, target) {
    const mesh = new THREE.Mesh(this._quad, material);
    mesh.frustumCulled = false;
    mesh.onBeforeRender = () => this._bindPattern();
    const scene = new THREE.Scene();
    scene.add(mesh);
    const previous = this.renderer.getRenderTarget();
    const autoClear = this.renderer.autoClear;
    this.renderer.autoClear = false;
    this.renderer.setRenderTarget(target);
    this.renderer.render(scene, this._camera);
    this.renderer.setRenderTarget(previous);
    this.renderer.autoClear = autoClear;
  }

  _tableUniforms() {
    return {
      uTransmittance: { value: this._transmittance?.texture ?? null },
      uMultipleScattering: { value: this._multiple?.textures[0] ?? null },
      uMultipleScatteringAnisotropic: { value: this._multiple?.textures[1] ?? null },
    };
  }

  // Radiance along each of `directions` ([x, y, z] arrays, style frame) with `params` (a
  // SkyParams value; its model picks the program's tier), through a probe program; `pattern`:
  // with the style's pattern layer, else the sky alone (a program without it: smaller, faster
  // to compile).
  _probe(directions, params, { pattern = false } = {}) {
    const n = directions.length;
    const data = new Float32Array(n * 4);
    directions.forEach((d, i) => data.set([d[0], d[1], d[2], 1], 4 * i));
    const tex = new THREE.DataTexture(data, n, 1, THREE.RGBAFormat, THREE.FloatType);
    tex.needsUpdate = true;
    const target = floatTarget(n, 1);
    const material = this._material(
      skyFragmentShader(
        pattern ? this._features : { ...this._features, tier: params.model, ambiguity: false, clouds: false, cloudLayer: false },
        { directions: true },
      ),
      {
        uSky: { value: skyUniformValue(params) },
        uUp: { value: new THREE.Vector3(0, 1, 0) },
        uExposure: { value: 1 },
        uToneOperator: { value: 0 },
        uDirections: { value: tex },
        ...this._tableUniforms(),
      },
    );
    this._draw(material, target);
    const out = new Float32Array(n * 4);
    this.renderer.readRenderTargetPixels(target, 0, 0, n, 1, out);
    material.dispose();
    target.dispose();
    tex.dispose();
    const result = [];
    for (let i = 0; i < n; ++i) result.push([out[4 * i], out[4 * i + 1], out[4 * i + 2]]);
    return result;
  }

  // Radiance along directions as the sky draws it (the tests compare it with `aoas sample`).
  sample(directions) {
    return this._probe(directions, this._params, { pattern: true });
  }

  _rebuild() {
    const style = this.style;
    const tier = runtimeTier(style);
    this._tier = tier;
    const features = shaderFeatures(style, tier);
    this._features = features;
    const params = makeSkyParams(style, tier);
    // The tables: transmittance for lut (and for the multiple-scattering bake), psi_ms whenever
    // multiple scattering is on (every tier), baked by the aoas tool's own bake passes.
    const multiple = params.multipleScattering > 0;
    this._transmittance?.dispose();
    this._multiple?.dispose();
    this._transmittance = null;
    this._multiple = null;
    if (tier === 'lut' || multiple) {
      this._transmittance = floatTarget(params.transmittanceWidth, params.transmittanceHeight);
      this._draw(this._material(transmittanceBakeShader(), { uSky: { value: skyUniformValue(params) } }), this._transmittance);
    }
    if (multiple) {
      // The bake maps its texels through the table's size (multipleScatteringTexelRay).
      params.msTableWidth = kMsTableWidth;
      params.msTableHeight = kMsTableHeight;
      this._multiple = floatTarget(kMsTableWidth, kMsTableHeight, 2);
      this._draw(
        this._material(multipleScatteringBakeShader(features), {
          uSky: { value: skyUniformValue(params) },
          uTransmittance: { value: this._transmittance.texture },
        }),
        this._multiple,
      );
    }
    // The pattern block is bound for every pass, the probes' too (a program that declares it
    // needs a buffer there to draw): the style's, its layer ambient filled in below.
    const q = makePatternParams(style);
    this._pattern = q;
    this._uploadPattern(q);
    // The ground's ambient light: pi x the zenith radiance without the sun disk (the host's
    // evaluator; the lut tier's zenith integrated with 128 sun samples).
    const zenith = { ...params, sunDiskRadiance: [0, 0, 0] };
    if (tier === 'lut') Object.assign(zenith, { model: kModelIntegrated, lightSamples: 128 });
    params.groundAmbient = this._probe([[0, 1, 0]], zenith)[0].map((v) => v * Math.PI);
    this._params = params;
    // The pattern layer; a cloud layer's skylight is the sky's mean radiance over each
    // hemisphere at the layer's middle, 48 directions each (SkyEvaluator::setCloudAmbient).
    if (features.clouds && q.cloudProjection === 1) {
      const at = { ...params, viewerAltitude: Math.max(q.cloudBaseKm + 0.5 * q.cloudThicknessKm, 0), sunDiskRadiance: [0, 0, 0] };
      if (tier === 'lut') at.model = kModelIntegrated;
      const up = [];
      const down = [];
      for (let i = 0; i < 4; ++i)
        for (let j = 0; j < 12; ++j) {
          const mu = (i + 0.5) / 4;
          const phi = (2 * Math.PI * (j + 0.5)) / 12;
          const s = Math.sqrt(1 - mu * mu);
          up.push([s * Math.cos(phi), mu, s * Math.sin(phi)]);
          down.push([s * Math.cos(phi), -mu, s * Math.sin(phi)]);
        }
      const mean = (list) => {
        const L = this._probe(list, at);
        const m = [0, 0, 0];
        for (const v of L) for (let c = 0; c < 3; ++c) m[c] += v[c] / L.length;
        return [...m, 0];
      };
      q.cloudAmbientTop = mean(up);
      q.cloudAmbientBottom = mean(down);
      this._uploadPattern(q);
    }
    // The sky box's program.
    const srgb = this.output === 'display';
    this.mesh.material.dispose();
    this.mesh.material = this._material(
      skyFragmentShader(features, { srgb, toneOperator: toneOperatorId(style.tonemap.operator) }),
      {
        uSky: { value: skyUniformValue(params) },
        uUp: { value: new THREE.Vector3(0, 1, 0) },
        uExposure: { value: style.tonemap.exposure },
        uToneOperator: { value: toneOperatorId(style.tonemap.operator) },
        ...this._tableUniforms(),
      },
      { vertexShader: skyVertexShader, options: { side: THREE.BackSide, depthTest: true, depthWrite: false } },
    );
    this._updateSunLight(params);
  }

  // The sun as a DirectionalLight: its direction, and its colour and intensity as seen from the
  // viewer, through the atmosphere (the model's own transmittance towards the sun: the disk's
  // centre with the disk on, less the sky without it, over the disk's radiance).
  _updateSunLight(params) {
    const d = params.sunDirection;
    const E = params.sunIlluminance;
    const withDisk = { ...params, sunDiskRadiance: [...E], sunAngularRadius: Math.max(params.sunAngularRadius, 0.005) };
    const without = { ...withDisk, sunDiskRadiance: [0, 0, 0] };
    const [a] = this._probe([d], withDisk);
    const [b] = this._probe([d], without);
    const seen = [0, 1, 2].map((c) => (E[c] > 0 ? Math.max(a[c] - b[c], 0) : 0));
    const peak = Math.max(seen[0], seen[1], seen[2]);
    this.sunLight.position.set(d[0], d[1], d[2]);
    this.sunLight.target.position.set(0, 0, 0);
    this.sunLight.color.setRGB(peak > 0 ? seen[0] / peak : 1, peak > 0 ? seen[1] / peak : 1, peak > 0 ? seen[2] / peak : 1, THREE.LinearSRGBColorSpace);
    this.sunLight.intensity = peak;
    this.sunIlluminanceSeen = seen;
  }

  // The sky as an environment map for image-based lighting (PMREMGenerator), in the model's
  // linear radiance (scale it into the scene's light units with scene.environmentIntensity).
  renderEnvironment({ pmrem } = {}) {
    const generator = pmrem ?? new THREE.PMREMGenerator(this.renderer);
    const scene = new THREE.Scene();
    const mesh = new THREE.Mesh(this.mesh.geometry, this._material(
      skyFragmentShader(this._features, {}),
      {
        uSky: { value: skyUniformValue(this._params) },
        uUp: { value: new THREE.Vector3(0, 1, 0) },
        uExposure: { value: 1 },
        uToneOperator: { value: 0 },
        ...this._tableUniforms(),
      },
      { vertexShader: skyVertexShader, options: { side: THREE.BackSide, depthTest: false, depthWrite: false } },
    ));
    mesh.frustumCulled = false;
    mesh.onBeforeRender = () => this._bindPattern();
    scene.add(mesh);
    const target = generator.fromScene(scene, 0, 0.1, 100);
    mesh.material.dispose();
    if (!pmrem) generator.dispose();
    return target;
  }

  dispose() {
    this.mesh.material.dispose();
    this.mesh.geometry.dispose();
    this._transmittance?.dispose();
    this._multiple?.dispose();
    this._quad.dispose();
    if (this._ubo) this.renderer.getContext().deleteBuffer(this._ubo);
    this._ubo = null;
  }
}
