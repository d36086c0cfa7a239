// The runtime's host code (runtime/three/src/params.js, a port of sky_params.cpp and pattern.cpp)
// against the tool's own, field by field, on seeded random styles drawn from the schema's whole
// accepted range (log-uniform over the wide ranges, the endpoints included) and random shapes:
// what `aoas params` prints is what the GPU renderer uploads. The ambient colours the runtime
// measures on the GPU (groundAmbient, cloudAmbient*) are left to the browser test.
// Usage: node check_params.mjs <work dir with src/ and generated/> <count> <seed>
import { execFileSync } from 'node:child_process';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { mulberry32 } from './mulberry32.mjs';

const [work, countText = '60', seedText = '1'] = process.argv.slice(2);
const { normalizeStyle } = await import(join(work, 'src', 'style.js'));
const { makeSkyParams, makePatternParams } = await import(join(work, 'src', 'params.js'));
const { styleSchema } = await import(join(work, 'generated', 'aoas-generated.js'));
const aoas = process.env.AOAS;

const random = mulberry32(seedText);
const resolve = (node) => (node.$ref ? { ...styleSchema.$defs[node.$ref.split('/').pop()], ...node } : node);

function number(node) {
  const lo = node.exclusiveMinimum ?? node.minimum ?? -1e3;
  const hi = node.maximum ?? 1e3;
  const r = random();
  if (r < 0.08) return node.exclusiveMinimum !== undefined ? lo + (hi - lo) * 1e-9 + Number.EPSILON : lo;
  if (r < 0.16) return hi;
  let v;
  if (lo >= 0 && hi / Math.max(lo, 1e-6) > 1e3) v = Math.exp(Math.log(Math.max(lo, 1e-6)) + random() * (Math.log(hi) - Math.log(Math.max(lo, 1e-6))));
  else v = lo + random() * (hi - lo);
  v = Math.min(Math.max(v, node.exclusiveMinimum !== undefined ? lo + Number.EPSILON * Math.max(1, Math.abs(lo)) : lo), hi);
  return node.type === 'integer' ? Math.min(Math.max(Math.round(v), Math.ceil(lo)), Math.floor(hi)) : v;
}

function value(node, key) {
  node = resolve(node);
  if (node.const !== undefined) return node.const;
  if (node.enum) return node.enum[Math.floor(random() * node.enum.length)];
  switch (node.type) {
    case 'number':
    case 'integer':
      return number(node);
    case 'boolean':
      return random() < 0.5;
    case 'string':
      return 'random';
    case 'array':
      if (key === 'shapes') {
        const shapes = [];
        const n = Math.floor(random() * 4);
        for (let i = 0; i < n; ++i) {
          const spline = random() < 0.6;
          const closed = spline && random() < 0.5;
          const count = 1 + Math.floor(random() * 12) + (spline ? 2 : 0);
          const points = Array.from({ length: count }, () => ({ azimuthDeg: -180 + 360 * random(), elevationDeg: -10 + 80 * random() }));
          shapes.push(spline
            ? { kind: 'spline', points, closed, fill: random() < 0.7, widthDeg: 0.5 + 10 * random(), strength: 2 * random() }
            : { kind: 'points', points, radiusDeg: 0.5 + 15 * random(), strength: 2 * random() });
        }
        return shapes;
      }
      return Array.from({ length: node.minItems ?? 3 }, () => value(node.items));
    case 'object': {
      const out = {};
      for (const [k, child] of Object.entries(node.properties ?? {})) if (k !== 'extras' && random() < 0.85) out[k] = value(child, k);
      return out;
    }
    default:
      return null;
  }
}

const count = Number(countText);
let fields = 0;
let failures = 0;
for (let n = 0; n < count; ++n) {
  const raw = value(styleSchema);
  raw.format = 'aoas-style';
  raw.version = 1;
  // So is the cloud tier's: here the packing of each tier.
  if (raw.render?.cloudTier === 'auto') raw.render.cloudTier = 'full';
  const style = normalizeStyle(raw, `random style ${n}`);
  // auto's choice runs on the GPU (the browser test checks it); here the packing of a tier.
  const tier = style.render.model === 'auto' ? 'lut' : style.render.model;
  const file = join(work, `random-${n}.json`);
  writeFileSync(file, JSON.stringify(raw));
  const tool = JSON.parse(execFileSync(aoas, ['params', file, '--model', tier], { encoding: 'utf8', maxBuffer: 1 << 26 }));
  const sky = makeSkyParams(style, tier);
  const pattern = makePatternParams(style);
  const mismatches = [];
  const f32 = Math.fround;
  const compare = (path, ours, theirs) => {
    if (Array.isArray(theirs)) {
      theirs.forEach((t, i) => compare(`${path}/${i}`, ours?.[i], t));
      return;
    }
    ++fields;
    // The tool prints float32 values: ours rounded the same way, within a float's last bits.
    const o = typeof ours === 'number' ? f32(ours) : NaN;
    if (!(Math.abs(o - theirs) <= 2e-6 * Math.abs(theirs) + 1e-30)) mismatches.push(`${path}: runtime ${ours}, aoas ${theirs}`);
  };
  for (const [key, v] of Object.entries(tool.sky)) {
    if (key === 'groundAmbient' || key === 'msTableWidth' || key === 'msTableHeight') continue;  // filled on the GPU
    compare(`sky/${key}`, sky[key], v);
  }
  for (const [key, v] of Object.entries(tool.pattern ?? {})) if (!key.startsWith('cloudAmbient')) compare(`pattern/${key}`, pattern[key], v);
  if (mismatches.length) {
    ++failures;
    console.error(`runtime_params: FAIL: random style ${n} (${file}): ${mismatches.slice(0, 5).join('; ')}`);
  }
}
if (failures) process.exit(1);
console.log(`runtime_params: ${count} random styles (seed ${seedText}), ${fields} parameters: the runtime packs what aoas params prints`);
