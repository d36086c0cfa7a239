// Reading a style: the format, the version, every field's type and range, and the defaults of
// omitted keys, all from the style schema (styles/aoas-style.schema.json, the one place the
// ranges live; generated into ../generated at build time). Bad input is refused with the same
// kind of line as `aoas validate`: the file, the JSON pointer, what was expected and the value.
import { styleSchema } from '../generated/aoas-generated.js';

export class StyleError extends Error {
  constructor(source, problems) {
    super(problems.map((p) => `${source}: ${p}`).join('\n'));
    this.name = 'StyleError';
    this.source = source;
    this.problems = problems;
  }
}

const KNOWN_VERSION = 1;

function resolveRef(node) {
  if (node && node.$ref) {
    const name = node.$ref.split('/').pop();
    const { $ref, ...rest } = node;
    return { ...styleSchema.$defs[name], ...rest };
  }
  return node;
}

function shown(value) {
  const text = JSON.stringify(value);
  return text === undefined ? String(value) : text.length > 60 ? text.slice(0, 57) + '...' : text;
}

// "a number in [0, 90]", "(0, 90]", "an integer in [1, 8]".
function describeNumber(node) {
  const lo = node.exclusiveMinimum ?? node.minimum;
  const hi = node.exclusiveMaximum ?? node.maximum;
  const kind = node.type === 'integer' ? 'an integer' : 'a number';
  if (lo === undefined && hi === undefined) return kind;
  const open = node.exclusiveMinimum !== undefined ? '(' : '[';
  const close = node.exclusiveMaximum !== undefined ? ')' : ']';
  return `${kind} in ${open}${lo ?? '-inf'}, ${hi ?? 'inf'}${close}`;
}

function describe(node) {
  node = resolveRef(node);
  if (node.const !== undefined) return JSON.stringify(node.const);
  if (node.enum) return 'one of ' + node.enum.map((v) => JSON.stringify(v)).join(', ');
  if (node.type === 'number' || node.type === 'integer') return describeNumber(node);
  if (node.type === 'boolean') return 'true or false';
  if (node.type === 'string') return 'a string';
  if (node.type === 'array') return `an array of ${node.minItems ?? 0} to ${node.maxItems ?? 'any number of'} elements`;
  if (node.type === 'object') return 'an object';
  return 'a value';
}

// Checks `value` against the schema node and returns the normalised value (defaults filled in
// for omitted keys of objects), pushing "pointer: problem" lines into `problems`.
function check(node, value, pointer, problems) {
  node = resolveRef(node);
  if (node.oneOf) {
    // The shapes: picked by their "kind".
    const kinds = node.oneOf.map((n) => resolveRef(n));
    if (value === null || typeof value !== 'object' || Array.isArray(value)) {
      problems.push(`${pointer}: expected an object, got ${shown(value)}`);
      return value;
    }
    const options = kinds.map((k) => k.properties.kind.const);
    if (!('kind' in value)) {
      problems.push(`${pointer}/kind: missing required key (expected one of ${options.map((o) => JSON.stringify(o)).join(', ')})`);
      return value;
    }
    const match = kinds.find((k) => k.properties.kind.const === value.kind);
    if (!match) {
      problems.push(`${pointer}/kind: expected one of ${options.map((o) => JSON.stringify(o)).join(', ')}, got ${shown(value.kind)}`);
      return value;
    }
    let chosen = match;
    if (match.if && match.then && value.closed === true) {
      chosen = { ...match, properties: { ...match.properties, points: { ...match.properties.points, ...match.then.properties.points } } };
    }
    return check(chosen, value, pointer, problems);
  }
  if (node.const !== undefined) {
    if (value !== node.const) problems.push(`${pointer}: expected ${JSON.stringify(node.const)}, got ${shown(value)}`);
    return value;
  }
  switch (node.type) {
    case 'object': {
      if (value === null || typeof value !== 'object' || Array.isArray(value)) {
        problems.push(`${pointer}: expected an object, got ${shown(value)}`);
        return value;
      }
      const out = {};
      for (const key of node.required ?? [])
        if (!(key in value)) problems.push(`${pointer}/${key}: missing required key (expected ${describe(node.properties[key])})`);
      for (const [key, child] of Object.entries(node.properties ?? {})) {
        if (key in value) out[key] = check(child, value[key], `${pointer}/${key}`, problems);
        else {
          // An omitted object is filled from its own members' defaults (a style without
          // "render" still has a model).
          const c = resolveRef(child);
          if (c.type === 'object' && c.properties) out[key] = check(c, structuredClone(c.default ?? {}), `${pointer}/${key}`, problems);
          else if (c.default !== undefined) out[key] = structuredClone(c.default);
        }
      }
      for (const key of Object.keys(value)) if (!(key in out) && !(key in (node.properties ?? {}))) out[key] = value[key];
      return out;
    }
    case 'array': {
      if (!Array.isArray(value)) {
        problems.push(`${pointer}: expected ${describe(node)}, got ${shown(value)}`);
        return value;
      }
      if ((node.minItems !== undefined && value.length < node.minItems) || (node.maxItems !== undefined && value.length > node.maxItems)) {
        problems.push(`${pointer}: expected ${describe(node)}, got an array of ${value.length} elements`);
        return value;
      }
      return value.map((v, i) => check(node.items, v, `${pointer}/${i}`, problems));
    }
    case 'number':
    case 'integer': {
      const ok =
        typeof value === 'number' &&
        Number.isFinite(value) &&
        (node.type !== 'integer' || Number.isInteger(value)) &&
        (node.minimum === undefined || value >= node.minimum) &&
        (node.maximum === undefined || value <= node.maximum) &&
        (node.exclusiveMinimum === undefined || value > node.exclusiveMinimum) &&
        (node.exclusiveMaximum === undefined || value < node.exclusiveMaximum);
      if (!ok) problems.push(`${pointer}: expected ${describeNumber(node)}, got ${shown(value)}`);
      return value;
    }
    case 'boolean':
      if (typeof value !== 'boolean') problems.push(`${pointer}: expected true or false, got ${shown(value)}`);
      return value;
    case 'string':
      if (typeof value !== 'string') problems.push(`${pointer}: expected a string, got ${shown(value)}`);
      else if (node.enum && !node.enum.includes(value))
        problems.push(`${pointer}: expected ${describe(node)}, got ${shown(value)}`);
      return value;
    default:
      return value;
  }
}

// A style object (parsed JSON) -> the complete style, every omitted key at its default. Throws
// StyleError with every problem found, each "source: /pointer: expected ..., got ...".
export function normalizeStyle(json, source = 'style') {
  if (json === null || typeof json !== 'object' || Array.isArray(json))
    throw new StyleError(source, [`expected a JSON object (an AOAS style), got ${shown(json)}`]);
  if (json.format !== 'aoas-style')
    throw new StyleError(source, [
      'format' in json ? `/format: expected "aoas-style", got ${shown(json.format)}` : '/format: missing required key (expected "aoas-style")',
    ]);
  if (!Number.isInteger(json.version))
    throw new StyleError(source, ['version' in json ? `/version: expected an integer, got ${shown(json.version)}` : '/version: missing required key (expected an integer)']);
  if (json.version > KNOWN_VERSION)
    throw new StyleError(source, [`/version: ${json.version} is newer than this runtime reads (${KNOWN_VERSION}); update aoas-sky-three`]);
  if (json.version < 1) throw new StyleError(source, [`/version: expected 1, got ${json.version}`]);
  const problems = [];
  const style = check(styleSchema, json, '', problems);
  if (problems.length) throw new StyleError(source, problems);
  return style;
}

// The default style (every key at its schema default).
export function defaultStyle() {
  return normalizeStyle({ format: 'aoas-style', version: KNOWN_VERSION }, 'default style');
}

// A URL, a JSON text or an object -> the complete style.
export async function loadStyle(source) {
  if (typeof source === 'string' && !source.trimStart().startsWith('{')) {
    const response = await fetch(source);
    if (!response.ok) throw new StyleError(source, [`cannot read: HTTP ${response.status} ${response.statusText}`]);
    const text = await response.text();
    let json;
    try {
      json = JSON.parse(text);
    } catch (e) {
      throw new StyleError(source, [`not JSON: ${e.message}`]);
    }
    return normalizeStyle(json, source);
  }
  if (typeof source === 'string') {
    let json;
    try {
      json = JSON.parse(source);
    } catch (e) {
      throw new StyleError('style text', [`not JSON: ${e.message}`]);
    }
    return normalizeStyle(json, 'style text');
  }
  return normalizeStyle(structuredClone(source), 'style object');
}
