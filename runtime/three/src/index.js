// aoas-sky-three: an AOAS Sky Studio style, drawn live in three.js with the aoas tool's own sky
// model (its GLSL, generated from shaders/ at build time).
//
//   import { AoasSky } from 'aoas-sky-three';
//   const sky = await AoasSky.load('sunset.json', { renderer });
//   scene.add(sky.mesh, sky.sunLight, sky.sunLight.target);
//
// The style's frame is three's world frame: +Y up, azimuth 0 along -Z, azimuth 90 along +X.
import * as THREE from 'three';
import { loadStyle, normalizeStyle, StyleError, defaultStyle, withField, decodePointer } from './style.js';
import {
  makeSkyParams,
  makePatternParams,
  packPatternBlock,
  kPatternBlockBytes,
  shaderFeatures,
  toneOperatorId,
  kMsTableWidth,
  kMsTableHeight,
  kModelIntegrated,
  kModelLut,
} from './params.js';
import { chooseAutoTier, resolveAutoStyle, probeSkyDirections, probeBandDirections, chooseAutoCloudTier, cloudProbeDirections } from './auto.js';
import {
  skyFragmentShader,
  skyVertexShader,
  fullScreenVertexShader,
  transmittanceBakeShader,
  multipleScatteringBakeShader,
  multipleScatteringOrderBakeShader,
  cloudNoiseBakeShader,
  cloudShadowMapBakeShader,
} from './shaders.js';
import { cloudNoise as kCloudNoise, skyParamsFields } from '../generated/aoas-generated.js';

export { StyleError, loadStyle, normalizeStyle, defaultStyle, decodePointer };

const kMinThreeRevision = 162;  // package.json's peerDependencies; tested on r162 and r187
const PATTERN_BINDING = 0;  // the uniform block's binding point (every program's default)
// The SkyParams struct uniform's value: every field of the shader's struct (the generated list,
// from shaders/sky_types.glsl), its vec3s as THREE.Vector3; a field the parameters lack is a bug.
function skyUniformValue(p) {
  const value = {};
  for (const { name, type } of skyParamsFields) {
    const v = p[name];
    if (v === undefined) throw new Error(`aoas-sky-three: internal error: SkyParams.${name} was not made`);
    value[name] = type === 'Real3' ? new THREE.Vector3(v[0], v[1], v[2]) : v;
  }
  return value;
}

function floatTarget(width, height, count = 1, format = THREE.RGBAFormat) {
  return new THREE.WebGLRenderTarget(width, height, {
    type: THREE.FloatType,
    format,
    minFilter: THREE.NearestFilter,
    magFilter: THREE.NearestFilter,
    depthBuffer: false,
    generateMipmaps: false,
    count,
  });
}

// One float per texel, fetched by texel (the baked noise, the shadow map).
const fetchedFloatTarget = (width, height) => floatTarget(width, height, 1, THREE.RedFormat);

function fullScreenTriangle() {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute([-1, -1, 0, 3, -1, 0, -1, 3, 0], 3));
  return g;
}

export class AoasSky {
  // AoasSky.load(urlOrObject, { renderer }): reads and checks the style (StyleError, one line per
  // problem: the source, the JSON pointer, what was expected, the value) and prepares the sky.
  static async load(source, options = {}) {
    const style = await loadStyle(source);
    return new AoasSky(style, options);
  }

  // cloudPanorama: false, or { width = 2048, rowsPerUpdate = 16 }: a cloud layer is drawn from a
  // panorama of the layer (width x width / 2 texels over the whole sphere) that update() fills,
  // rowsPerUpdate rows a call, after every change of style; where it is not filled yet the layer
  // is marched, so nothing stale is ever drawn. Once filled, a frame costs a lookup, not a march.
  constructor(style, { renderer, output = 'display', cloudPanorama = false } = {}) {
    if (!renderer) throw new Error('AoasSky needs { renderer } (a THREE.WebGLRenderer): the tables are baked on its GPU');
    // Render targets with several textures (the multiple-scattering bake) came in r162.
    if (Number.parseInt(THREE.REVISION, 10) < kMinThreeRevision)
      throw new Error(`AoasSky needs three r${kMinThreeRevision} or newer (this page has r${THREE.REVISION})`);
    this.renderer = renderer;
    this.output = output;  // 'display': the style's own tone map to sRGB; 'linear': radiance
    this._panoramaOptions = cloudPanorama ? { width: 2048, rowsPerUpdate: 16, ...cloudPanorama } : null;
    this._panorama = null;  // { target, width, height, rows, bake }: the cloud panorama, when drawn from one
    this._passes = new Map();  // fragment source -> its material (_pass)
    this._state = null;  // the prepared sky: tier, parameters, tables, pattern block
    this._bound = null;  // the pattern block the next draw binds
    this._quad = fullScreenTriangle();
    this._camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
    this.mesh = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), new THREE.RawShaderMaterial());
    this.mesh.frustumCulled = false;
    this.mesh.renderOrder = -1e9;
    this.mesh.name = 'AoasSky';
    this.mesh.onBeforeRender = () => this._bindPattern(this._state);
    this.sunLight = new THREE.DirectionalLight(0xffffff, 1);
    this.sunLight.name = 'AoasSky sun';
    this.setStyle(style);
  }

  // The whole style at once (an object; checked like load).
  setStyle(style) {
    this.style = normalizeStyle(structuredClone(style), 'style');
    this._rebuild();
  }

  // Any one field by its JSON pointer (RFC 6901), e.g. set('/clouds/coverage', 0.6). The pointer
  // must name a field the style schema defines (an existing element of an array), and the value
  // must be one the schema accepts; anything else throws StyleError ("set: <pointer>: <why>", or
  // the field and the value) before anything is written, and the sky keeps its style.
  set(pointer, value) {
    this.setStyle(withField(this.style, pointer, value));
  }

  // The sun by azimuth and elevation (degrees).
  setSun(azimuthDeg, elevationDeg) {
    const next = structuredClone(this.style);
    next.sun.azimuthDeg = azimuthDeg;
    next.sun.elevationDeg = elevationDeg;
    this.setStyle(next);
  }

  // The tier the sky is drawn with (auto's choice for an auto style: see autoChoice).
  get tier() {
    return this._tier;
  }

  // The cloud tier the layer is marched with (auto's choice for an auto cloud tier: see
  // cloudAutoChoice).
  get cloudTier() {
    return this._cloudTier;
  }

  get _params() {
    return this._state.params;
  }

  get _pattern() {
    return this._state.pattern;
  }

  _uploadPattern(state) {
    packPatternBlock(state.pattern, state.patternBytes);
    const gl = this.renderer.getContext();
    if (!state.ubo) state.ubo = gl.createBuffer();
    gl.bindBuffer(gl.UNIFORM_BUFFER, state.ubo);
    gl.bufferData(gl.UNIFORM_BUFFER, state.patternBytes, gl.DYNAMIC_DRAW);
    gl.bindBuffer(gl.UNIFORM_BUFFER, null);
  }

  _bindPattern(state) {
    if (!state?.ubo) return;
    const gl = this.renderer.getContext();
    gl.bindBufferBase(gl.UNIFORM_BUFFER, PATTERN_BINDING, state.ubo);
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

  // A full-screen pass's material, one per program source, kept (a compile in software GL takes
  // up to seconds, and three drops a program with its last material): `uniforms`' values are
  // written into it.
  _pass(fragmentShader, uniforms) {
    let material = this._passes.get(fragmentShader);
    if (!material) {
      material = this._material(fragmentShader, uniforms);
      this._passes.set(fragmentShader, material);
      return material;
    }
    for (const [k, u] of Object.entries(uniforms)) {
      if (material.uniforms[k]) material.uniforms[k].value = u.value;
      else material.uniforms[k] = u;
    }
    return material;
  }

  _draw(material, target, state) {
    const mesh = new THREE.Mesh(this._quad, material);
    mesh.frustumCulled = false;
    mesh.onBeforeRender = () => this._bindPattern(state);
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

  _tableUniforms(state) {
    return {
      uTransmittance: { value: state.transmittance?.texture ?? null },
      // psi_ms from the second pass, the moments from the first (its texture 0 is the second order).
      uMultipleScattering: { value: state.multiplePsi?.texture ?? null },
      uMultipleScatteringAnisotropic: { value: state.multiple?.textures[1] ?? null },
      uMultipleScatteringSpread: { value: state.multiple?.textures[2] ?? null },
      uMultipleScatteringSunward: { value: state.multiple?.textures[3] ?? null },
      uCloudNoise: { value: state.cloudNoise?.texture ?? null },
      uCloudShadowMap: { value: state.cloudShadow?.texture ?? null },
    };
  }

  // The baked cloud noise's atlas for the state's pattern (pattern.glsl, cloudNoiseBakeTexel), one
  // float per texel, baked by the tool's own texel function; kept while its key (seed, whether the
  // body has Worley cells, the body's octaves; sky_core/pattern.h's cloudNoiseKey) is unchanged.
  _cloudNoiseFor(state) {
    const q = state.pattern;
    const octaves = Math.min(Math.max(q.cloudOctaves, 1), kCloudNoise.kCloudShapeOctaves);
    const key = `${q.cloudSeed}/${q.cloudType === kCloudNoise.kCloudTypeCumulus ? 1 : 0}/${octaves}`;
    if (this._cloudNoise?.key === key) return this._cloudNoise.target;
    this._cloudNoise?.target.dispose();
    const target = fetchedFloatTarget(kCloudNoise.kCloudNoiseAtlasWidth, kCloudNoise.kCloudNoiseAtlasHeight);
    this._draw(this._pass(cloudNoiseBakeShader(), {}), target, state);
    this._cloudNoise = { key, target };
    return target;
  }

  // Radiance along each of `directions` ([x, y, z] arrays, style frame) of the prepared sky
  // `state` with `params` (a SkyParams value; its model picks the program's tier), through a
  // probe program; `pattern`: with the state's pattern layer, else the sky alone (a program
  // without it: smaller, faster to compile). `anyTier`: the pattern's program with every tier
  // compiled in and switched by params.model (and the planet's shadow tests, which every tier
  // but oneil may need), so that auto's candidates share one program: a cloud layer's costs
  // seconds to compile in software GL, against milliseconds to draw the probe.
  _probe(state, directions, params, { pattern = false, anyTier = false } = {}) {
    const n = directions.length;
    const data = new Float32Array(n * 4);
    directions.forEach((d, i) => data.set([d[0], d[1], d[2], 1], 4 * i));
    const tex = new THREE.DataTexture(data, n, 1, THREE.RGBAFormat, THREE.FloatType);
    tex.needsUpdate = true;
    const target = floatTarget(n, 1);
    const f = state.features;
    const material = this._pass(
      skyFragmentShader(
        pattern ? (anyTier ? { ...f, tier: -1, planetShadow: true } : f)
          : { ...f, tier: params.model, ambiguity: false, clouds: false, cloudLayer: false },
        { directions: true },
      ),
      {
        uSky: { value: skyUniformValue(params) },
        uUp: { value: new THREE.Vector3(0, 1, 0) },
        uExposure: { value: 1 },
        uToneOperator: { value: 0 },
        uDirections: { value: tex },
        ...this._tableUniforms(state),
      },
    );
    this._draw(material, target, state);
    const out = new Float32Array(n * 4);
    this.renderer.readRenderTargetPixels(target, 0, 0, n, 1, out);
    target.dispose();
    tex.dispose();
    const result = [];
    for (let i = 0; i < n; ++i) result.push([out[4 * i], out[4 * i + 1], out[4 * i + 2]]);
    return result;
  }

  // Radiance along directions as the sky draws it (the tests compare it with `aoas sample`).
  sample(directions) {
    return this._probe(this._state, directions, this._state.params, { pattern: true });
  }

  // A style (its render.model a tier) made ready to draw, as the tool's SkyEvaluator: the
  // parameters, the tables, the ground's ambient and the pattern block with its layer's skylight.
  _prepare(style, tier) {
    const features = shaderFeatures(style, tier);
    const params = makeSkyParams(style, tier);
    const state = { tier, features, params, pattern: null, patternBytes: new ArrayBuffer(kPatternBlockBytes), ubo: null, transmittance: null, multiple: null, multiplePsi: null };
    // The tables: transmittance for lut (and for the multiple-scattering bake), psi_ms whenever
    // multiple scattering is on (every tier), baked by the aoas tool's own bake passes.
    const multiple = params.multipleScattering > 0;
    if (tier === 'lut' || multiple) {
      state.transmittance = floatTarget(params.transmittanceWidth, params.transmittanceHeight);
      this._draw(this._pass(transmittanceBakeShader(), { uSky: { value: skyUniformValue(params) } }), state.transmittance, state);
    }
    if (multiple) {
      // The bake maps its texels through the table's size (multipleScatteringTexelRay).
      params.msTableWidth = kMsTableWidth;
      params.msTableHeight = kMsTableHeight;
      state.multiple = floatTarget(kMsTableWidth, kMsTableHeight, 4);
      this._draw(
        this._pass(multipleScatteringBakeShader(features), {
          uSky: { value: skyUniformValue(params) },
          uTransmittance: { value: state.transmittance.texture },
        }),
        state.multiple,
        state,
      );
      state.multiplePsi = floatTarget(kMsTableWidth, kMsTableHeight);
      this._draw(
        this._pass(multipleScatteringOrderBakeShader(features), {
          uSky: { value: skyUniformValue(params) },
          uTransmittance: { value: state.transmittance.texture },
          uMultipleScatteringOrder: { value: state.multiple.textures[0] },
        }),
        state.multiplePsi,
        state,
      );
    }
    // The pattern block is bound for every pass, the probes' too (a program that declares it
    // needs a buffer there to draw): the style's, its layer ambient filled in below.
    const q = makePatternParams(style);
    state.pattern = q;
    this._uploadPattern(state);
    if (features.cloudNoise) state.cloudNoise = this._cloudNoiseFor(state);
    // The layer's shadow map for this style and sun, by the tool's own texel function.
    if (features.cloudAirShadow) {
      state.cloudShadow = fetchedFloatTarget(kCloudNoise.kCloudShadowMapWidth, kCloudNoise.kCloudShadowMapHeight);
      const bake = { uSky: { value: skyUniformValue(params) }, uCloudNoise: { value: state.cloudNoise?.texture ?? null } };
      this._draw(this._pass(cloudShadowMapBakeShader(features), bake), state.cloudShadow, state);
    }
    // The ground's ambient light: pi x the zenith radiance without the sun disk (the host's
    // evaluator; the lut tier's zenith integrated with 128 sun samples).
    const zenith = { ...params, sunDiskRadiance: [0, 0, 0] };
    if (tier === 'lut') Object.assign(zenith, { model: kModelIntegrated, lightSamples: 128 });
    params.groundAmbient = this._probe(state, [[0, 1, 0]], zenith)[0].map((v) => v * Math.PI);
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
        const L = this._probe(state, list, at);
        const m = [0, 0, 0];
        for (const v of L) for (let c = 0; c < 3; ++c) m[c] += v[c] / L.length;
        return [...m, 0];
      };
      q.cloudAmbientTop = mean(up);
      q.cloudAmbientBottom = mean(down);
      this._uploadPattern(state);
    }
    return state;
  }

  _release(state) {
    if (!state) return;
    state.transmittance?.dispose();
    state.multiple?.dispose();
    state.multiplePsi?.dispose();
    state.cloudShadow?.dispose();
    if (state.ubo) this.renderer.getContext().deleteBuffer(state.ubo);
    state.ubo = null;
  }

  _rebuild() {
    // auto: the tool's rule (auto.js), on this GPU's evaluation of its probe.
    let style = this.style;
    this.autoChoice = null;
    if (style.render.model === 'auto') {
      this.autoChoice = chooseAutoTier(style, (probe, tier) => {
        const state = this._prepare(probe, tier);
        try {
          return {
            sky: this._probe(state, probeSkyDirections, state.params, { pattern: true, anyTier: true }),
            band: this._probe(state, probeBandDirections, state.params, { pattern: true, anyTier: true }),
          };
        } finally {
          this._release(state);
        }
      });
      style = resolveAutoStyle(style, this.autoChoice);
    }
    // And the cloud tier's, on this GPU's march of the cloud probe.
    this.cloudAutoChoice = null;
    if (style.render.cloudTier === 'auto') {
      this.cloudAutoChoice = chooseAutoCloudTier(style, (probe) => {
        const state = this._prepare(probe, 'oneil');
        try {
          return this._probe(state, cloudProbeDirections(probe), state.params, { pattern: true });
        } finally {
          this._release(state);
        }
      });
      style = structuredClone(style);
      style.render.cloudTier = this.cloudAutoChoice.tier;
    }
    const state = this._prepare(style, style.render.model);
    this._release(this._state);
    this._state = state;
    this._tier = state.tier;
    this._cloudTier = style.render.cloudTier;
    const { features, params } = state;
    // The sky box's program.
    const srgb = this.output === 'display';
    this.mesh.material.dispose();
    const panorama = this._startPanorama(state);
    const skyMaterial = (panoramaMode) =>
      this._material(
        skyFragmentShader(features, { srgb, toneOperator: toneOperatorId(style.tonemap.operator), panorama: panoramaMode }),
        {
          uSky: { value: skyUniformValue(params) },
          uUp: { value: new THREE.Vector3(0, 1, 0) },
          uExposure: { value: style.tonemap.exposure },
          uToneOperator: { value: toneOperatorId(style.tonemap.operator) },
          ...this._tableUniforms(state),
          ...(panorama ? this._panoramaUniforms(panorama) : {}),
        },
        { vertexShader: skyVertexShader, options: { side: THREE.BackSide, depthTest: true, depthWrite: false } },
      );
    this.mesh.material = skyMaterial(!!panorama);
    if (panorama) {
      panorama.complete?.dispose();
      panorama.complete = skyMaterial('complete');
    }
    this._updateSunLight(params);
  }

  // A new style's cloud panorama, empty (its rows are filled by update()); null when the style
  // has no cloud layer or the sky was made without cloudPanorama. The table is kept across
  // styles of the same size.
  _startPanorama(state) {
    const o = this._panoramaOptions;
    if (!o || !state.features.cloudLayer) {
      this._panorama?.complete?.dispose();
      this._panorama?.target.dispose();
      this._panorama = null;
      return null;
    }
    const width = Math.max(8, Math.round(o.width));
    const height = Math.max(4, Math.round(width / 2));
    if (!this._panorama || this._panorama.width !== width) {
      this._panorama?.complete?.dispose();
      this._panorama?.target.dispose();
      this._panorama = { target: floatTarget(width, height), width, height, rows: 0, uniforms: null };
    }
    this._panorama.rows = 0;
    this._panorama.state = state;
    this._panorama.uniforms = {
      uCloudPanorama: { value: this._panorama.target.texture },
      uPanoramaSize: { value: new THREE.Vector2(width, height) },
      uPanoramaRows: { value: 0 },
    };
    this._panorama.bake = skyFragmentShader(state.features, { panoramaBake: true });
    return this._panorama;
  }

  // The sky programs' panorama uniforms: one set per style, shared by both (update() moves the rows).
  _panoramaUniforms(panorama) {
    return panorama.uniforms;
  }

  // Fills the next rows of the cloud panorama (call it once a frame, before rendering); the sky
  // draws each filled row from the table at once. Returns the share filled, 1 when complete (or
  // when there is no panorama to fill).
  update() {
    const p = this._panorama;
    if (!p) return 1;
    if (p.rows >= p.height) return 1;
    const rows = Math.min(Math.max(1, Math.round(this._panoramaOptions.rowsPerUpdate)), p.height - p.rows);
    const material = this._pass(p.bake, {
      uSky: { value: skyUniformValue(p.state.params) },
      uUp: { value: new THREE.Vector3(0, 1, 0) },
      uExposure: { value: 1 },
      uToneOperator: { value: 0 },
      uPanoramaSize: { value: new THREE.Vector2(p.width, p.height) },
      ...this._tableUniforms(p.state),
    });
    p.target.scissor.set(0, p.rows, p.width, rows);
    p.target.scissorTest = true;
    this._draw(material, p.target, p.state);
    p.target.scissorTest = false;
    p.rows += rows;
    if (p.uniforms) p.uniforms.uPanoramaRows.value = p.rows;
    // Complete: the sky's program without the march (smaller, and no march left to branch over).
    if (p.rows >= p.height && p.complete) {
      this.mesh.material.dispose();
      this.mesh.material = p.complete;
      p.complete = null;
    }
    return p.rows / p.height;
  }

  // The cloud panorama's size and how many of its rows are filled (null without one).
  get cloudPanorama() {
    const p = this._panorama;
    return p ? { width: p.width, height: p.height, rows: p.rows } : null;
  }

  // The sun as a DirectionalLight: its direction, and its colour and intensity as seen from the
  // viewer, through the atmosphere (the model's own transmittance towards the sun: the disk's
  // centre with the disk on, less the sky without it, over the disk's radiance).
  _updateSunLight(params) {
    const d = params.sunDirection;
    const E = params.sunIlluminance;
    const withDisk = { ...params, sunDiskRadiance: [...E], sunAngularRadius: Math.max(params.sunAngularRadius, 0.005) };
    const without = { ...withDisk, sunDiskRadiance: [0, 0, 0] };
    const [a] = this._probe(this._state, [d], withDisk);
    const [b] = this._probe(this._state, [d], without);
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
      skyFragmentShader(this._state.features, {}),
      {
        uSky: { value: skyUniformValue(this._state.params) },
        uUp: { value: new THREE.Vector3(0, 1, 0) },
        uExposure: { value: 1 },
        uToneOperator: { value: 0 },
        ...this._tableUniforms(this._state),
      },
      { vertexShader: skyVertexShader, options: { side: THREE.BackSide, depthTest: false, depthWrite: false } },
    ));
    mesh.frustumCulled = false;
    mesh.onBeforeRender = () => this._bindPattern(this._state);
    scene.add(mesh);
    const target = generator.fromScene(scene, 0, 0.1, 100);
    mesh.material.dispose();
    if (!pmrem) generator.dispose();
    return target;
  }

  dispose() {
    this._panorama?.complete?.dispose();
    this._panorama?.target.dispose();
    this._panorama = null;
    this._cloudNoise?.target.dispose();
    this._cloudNoise = null;
    this.mesh.material.dispose();
    this.mesh.geometry.dispose();
    this._quad.dispose();
    for (const material of this._passes.values()) material.dispose();
    this._passes.clear();
    this._release(this._state);
    this._state = null;
  }
}
