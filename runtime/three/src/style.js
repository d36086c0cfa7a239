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

// A style is read through its own properties only: `key in value` and `value[key]` would also
// see what a page's scripts (or a polluted Object.prototype) put on the prototype chain.
export const hasOwn = (object, key) => object !== null && typeof object === 'object' && Object.prototype.hasOwnProperty.call(object, key);
export const own = (object, key) => (hasOwn(object, key) ? object[key] : undefined);

// Writes object[key] as an own data property: for a key read from JSON ("__proto__" included)
// an assignment would set the object's prototype instead.
function defineOwn(object, key, value) {
  Object.defineProperty(object, key, { value, writable: true, enumerable: true, configurable: true });
}

// The schema with every object's prototype removed (its nodes are read with plain property
// accesses, which must not find "minimum" or "default" on a polluted Object.prototype).
function withoutPrototypes(node) {
  if (Array.isArray(node)) return node.map(withoutPrototypes);
  if (node === null || typeof node !== 'object') return node;
  const out = Object.create(null);
  for (const key of Object.keys(node)) out[key] = withoutPrototypes(node[key]);
  return out;
}
const schema = withoutPrototypes(styleSchema);
const merged = (...parts) => Object.assign(Object.create(null), ...parts);

function resolveRef(node) {
  if (node && node.$ref) {
    const name = node.$ref.split('/').pop();
    const rest = merged(node);
    delete rest.$ref;
    return merged(schema.$defs[name], rest);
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

// The member of a oneOf (the cloud shapes) that `value` is, by its own "kind"; a closed spline
// takes the member's `then` (more points). Null when no member has that kind.
function shapeKind(node, value) {
  const kind = own(value, 'kind');
  const match = node.oneOf.map((n) => resolveRef(n)).find((k) => k.properties.kind.const === kind);
  if (!match) return null;
  if (match.if && match.then && own(value, 'closed') === true)
    return merged(match, { properties: merged(match.properties, { points: merged(match.properties.points, match.then.properties.points) }) });
  return match;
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
    if (!hasOwn(value, 'kind')) {
      problems.push(`${pointer}/kind: missing required key (expected one of ${options.map((o) => JSON.stringify(o)).join(', ')})`);
      return value;
    }
    const match = shapeKind(node, value);
    if (!match) {
      problems.push(`${pointer}/kind: expected one of ${options.map((o) => JSON.stringify(o)).join(', ')}, got ${shown(own(value, 'kind'))}`);
      return value;
    }
    return check(match, value, pointer, problems);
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
        if (!hasOwn(value, key)) problems.push(`${pointer}/${key}: missing required key (expected ${describe(node.properties[key])})`);
      for (const [key, child] of Object.entries(node.properties ?? {})) {
        if (hasOwn(value, key)) out[key] = check(child, value[key], `${pointer}/${key}`, problems);
        else {
          // An omitted object is filled from its own members' defaults (a style without
          // "render" still has a model).
          const c = resolveRef(child);
          if (c.type === 'object' && c.properties) out[key] = check(c, structuredClone(c.default ?? {}), `${pointer}/${key}`, problems);
          else if (c.default !== undefined) out[key] = structuredClone(c.default);
        }
      }
      // Keys the schema does not name are kept as they are (as the tool keeps them), as own
      // data: a "__proto__" key read from JSON stays a key and sets no prototype.
      for (const key of Object.keys(value)) if (!hasOwn(out, key) && !hasOwn(node.properties, key)) defineOwn(out, key, value[key]);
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
  const format = own(json, 'format');
  const version = own(json, 'version');
  if (format !== 'aoas-style')
    throw new StyleError(source, [
      hasOwn(json, 'format') ? `/format: expected "aoas-style", got ${shown(format)}` : '/format: missing required key (expected "aoas-style")',
    ]);
  if (!Number.isInteger(version))
    throw new StyleError(source, [hasOwn(json, 'version') ? `/version: expected an integer, got ${shown(version)}` : '/version: missing required key (expected an integer)']);
  if (version > KNOWN_VERSION)
    throw new StyleError(source, [`/version: ${version} is newer than this runtime reads (${KNOWN_VERSION}); update aoas-sky-three`]);
  if (version < 1) throw new StyleError(source, [`/version: expected 1, got ${version}`]);
  const problems = [];
  const style = check(schema, json, '', problems);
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

// ---------------------------------------------------------------------------------------
// JSON Pointers (RFC 6901) to a style's fields: what set() takes from a page, a URL or a form.

// Segments that name no style field and are never followed, whatever the object holds.
const kNeverFields = new Set(['__proto__', 'constructor', 'prototype']);

// A pointer as an error line shows it: as typed when it is plain printable text, else quoted
// (the empty pointer, spaces, a line break), so a message stays one line.
function shownPointer(pointer) {
  if (typeof pointer !== 'string') return shown(pointer);
  return /^[\x21-\x7e]+$/.test(pointer) ? pointer : JSON.stringify(pointer);
}

// "/a~1b/c~0d" -> ["a/b", "c~d"]: a JSON pointer's reference tokens, escapes decoded (RFC 6901:
// "~1" is "/", "~0" is "~", and "~01" is "~1"); "" -> [] (the whole document). Throws StyleError
// for a text that is not a pointer: not a string, no leading "/", a "~" not followed by 0 or 1.
export function decodePointer(pointer, source = 'pointer') {
  const refuse = (why) => {
    throw new StyleError(source, [`${shownPointer(pointer)}: ${why}`]);
  };
  if (typeof pointer !== 'string') refuse('not a JSON pointer (expected a string such as "/sun/elevationDeg")');
  if (pointer === '') return [];
  if (pointer[0] !== '/') refuse('not a JSON pointer (it must start with "/", as in "/sun/elevationDeg")');
  return pointer
    .slice(1)
    .split('/')
    .map((token) => {
      if (/~(?![01])/.test(token)) refuse('not a JSON pointer ("~" must be followed by 0 or 1: "~0" is "~", "~1" is "/")');
      return token.replace(/~1/g, '/').replace(/~0/g, '~');
    });
}

// Where `pointer` names a field of the complete style `style`: { parent, key }, parent[key] being
// the field. Only fields the style schema defines, followed through own properties only, and array
// elements that exist. Any other pointer (unknown fields, "__proto__", "constructor" or "prototype"
// segments, indices out of range, a segment below a number, the empty pointer) throws StyleError
// (source, ["<pointer>: <why>"]); nothing is read past the first segment refused.
export function resolveStylePointer(style, pointer, source = 'set') {
  const refuse = (why) => {
    throw new StyleError(source, [`${shownPointer(pointer)}: ${why}`]);
  };
  const tokens = decodePointer(pointer, source);
  if (!tokens.length) refuse('the empty pointer names the whole style (set() changes one field; setStyle() replaces the style)');
  let node = schema;
  let value = style;
  let at = '';
  for (let i = 0; i < tokens.length; ++i) {
    const token = tokens[i];
    const where = at === '' ? 'the style' : at;
    if (kNeverFields.has(token)) refuse(`${JSON.stringify(token)} is not a style field (refused, never followed)`);
    node = resolveRef(node);
    if (node.oneOf) {
      node = shapeKind(node, value);
      if (!node) refuse(`${where} has no known "kind"`);
    }
    let child;
    if (node.type === 'object' && value !== null && typeof value === 'object' && !Array.isArray(value)) {
      if (!hasOwn(node.properties, token)) refuse(`${where} has no field ${JSON.stringify(token)}`);
      child = node.properties[token];
    } else if (node.type === 'array' && Array.isArray(value)) {
      if (!/^(0|[1-9][0-9]*)$/.test(token)) refuse(`${JSON.stringify(token)} is not an index of ${where} (an array of ${value.length})`);
      const index = Number(token);
      if (!(index < value.length)) refuse(`index ${token} is out of range (${where} has ${value.length} element${value.length === 1 ? '' : 's'})`);
      child = node.items;
    } else {
      refuse(`${where} is ${describe(node)}, which has no field ${JSON.stringify(token)}`);
    }
    if (i + 1 === tokens.length) return { parent: value, key: token };
    const next = own(value, token);
    at += '/' + token.replace(/~/g, '~0').replace(/\//g, '~1');
    if (next === undefined) refuse(`the style has no ${at} to hold ${JSON.stringify(tokens[i + 1])} (set ${at} whole)`);
    node = child;
    value = next;
  }
  return null;  // not reached: the loop returns or refuses
}

// A copy of the complete style `style` with the field at `pointer` set to `value`, for
// normalizeStyle to check. A pointer that names no field throws StyleError before anything is
// copied or written; `style` itself is never changed.
export function withField(style, pointer, value, source = 'set') {
  resolveStylePointer(style, pointer, source);
  const next = structuredClone(style);
  const { parent, key } = resolveStylePointer(next, pointer, source);
  defineOwn(parent, key, value);
  return next;
}
