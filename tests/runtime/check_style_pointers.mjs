// The runtime's style reading against hostile input, in Node (no browser, no GPU):
//  * decodePointer, RFC 6901's escapes ("~1" is "/", "~0" is "~", "~01" is "~1");
//  * withField (what AoasSky.set does before it draws) refuses every pointer that names no
//    field the style schema defines, with the pointer in one line, before anything is written:
//    Object.prototype gains nothing and the style is unchanged;
//  * a style holding "__proto__" keys loads without touching any prototype;
//  * a polluted Object.prototype (every style field's name and every schema keyword set on it)
//    changes neither a normalised style nor the parameters the runtime packs from it.
// Usage: node check_style_pointers.mjs <work dir with src/ and generated/> <source dir>
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { isDeepStrictEqual } from 'node:util';

const [work, src] = process.argv.slice(2);
const { normalizeStyle, loadStyle, decodePointer, withField, resolveStylePointer, StyleError } = await import(join(work, 'src', 'style.js'));
const { makeSkyParams, makePatternParams } = await import(join(work, 'src', 'params.js'));
const { styleSchema } = await import(join(work, 'generated', 'aoas-generated.js'));

let failures = 0;
let checks = 0;
const fail = (message) => {
  console.error(`runtime_style_pointers: FAIL: ${message}`);
  ++failures;
};
const expect = (ok, message) => {
  ++checks;
  if (!ok) fail(message);
};
const prototypeKeys = () => Object.getOwnPropertyNames(Object.prototype).sort().join(',');
const cleanPrototype = prototypeKeys();

// 1. The decoder: RFC 6901's own examples (section 5) and the escapes' order.
{
  const cases = [
    ['', []],
    ['/', ['']],
    ['/foo/0', ['foo', '0']],
    ['/a~1b', ['a/b']],
    ['/m~0n', ['m~n']],
    ['/c%d', ['c%d']],
    ['/ ', [' ']],
    ['/~01', ['~1']],  // "~0" first would give "~1" -> "/": decoded left to right it is "~1"
    ['/~10', ['/0']],
    ['/~0~1~1~0', ['~//~']],
    ['/a//b', ['a', '', 'b']],
  ];
  for (const [pointer, tokens] of cases) {
    const got = decodePointer(pointer);
    expect(isDeepStrictEqual(got, tokens), `decodePointer(${JSON.stringify(pointer)}) = ${JSON.stringify(got)}, expected ${JSON.stringify(tokens)}`);
  }
  for (const bad of ['sun/elevationDeg', '/~2', '/a~', '/~', 42, null, undefined]) {
    let message = '';
    try {
      decodePointer(bad);
    } catch (e) {
      message = e instanceof StyleError ? e.message : `not a StyleError: ${e}`;
    }
    expect(/not a JSON pointer/.test(message) && !message.includes('\n'), `decodePointer(${String(bad)}) gave "${message}"`);
  }
}

// 2. Hostile pointers, on a style with one shape: refused with the pointer, nothing written.
const base = normalizeStyle(JSON.parse(readFileSync(join(src, 'styles', 'cumulus-afternoon.json'), 'utf8')), 'cumulus-afternoon.json');
const shapes = base.clouds.shapes.length;
const hostile = [
  ['/__proto__/x', /"__proto__" is not a style field/],
  ['/__proto__/sun', /"__proto__" is not a style field/],
  ['/__proto__', /"__proto__" is not a style field/],
  ['/constructor/prototype/x', /"constructor" is not a style field/],
  ['/sun/__proto__/x', /"__proto__" is not a style field/],
  ['/sun/constructor', /"constructor" is not a style field/],
  ['/sun/prototype', /"prototype" is not a style field/],
  ['/clouds/shapes/999/x', /index 999 is out of range/],
  [`/clouds/shapes/${shapes}`, /is out of range/],
  ['/clouds/shapes/-', /"-" is not an index/],
  ['/clouds/shapes/01', /"01" is not an index/],
  ['/clouds/shapes/1e1', /"1e1" is not an index/],
  ['/', /the style has no field ""/],
  ['', /the empty pointer names the whole style/],
  ['/sun/elevationDeg/extra', /\/sun\/elevationDeg is a number in \[-90, 90\], which has no field "extra"/],
  ['/sun/elevation', /\/sun has no field "elevation"/],
  ['/sun~1elevationDeg', /the style has no field "sun\/elevationDeg"/],
  ['/nothing/here', /the style has no field "nothing"/],
  ['/extras/x', /\/extras has no field "x"/],
  ['/ground/albedo/0', /the style has no \/ground\/albedo/],
  ['/sun/~2', /not a JSON pointer/],
  ['sun', /not a JSON pointer/],
];
if (shapes > 0) hostile.push(['/clouds/shapes/0/points/0/toString', /has no field "toString"/]);
const before = JSON.stringify(base);
for (const [pointer, why] of hostile) {
  let message = 'accepted';
  try {
    withField(base, pointer, { polluted: 'yes' });
  } catch (e) {
    message = e instanceof StyleError ? e.message : `not a StyleError: ${e}`;
  }
  const shown = pointer === '' ? '""' : pointer;
  expect(message.startsWith(`set: ${shown}: `) && why.test(message) && !message.includes('\n'),
         `withField(${JSON.stringify(pointer)}) gave "${message}", expected "set: ${shown}: " and ${why}`);
  expect(prototypeKeys() === cleanPrototype && ({}).polluted === undefined, `${JSON.stringify(pointer)} wrote to Object.prototype`);
  expect(JSON.stringify(base) === before, `${JSON.stringify(pointer)} changed the style`);
}

// Valid pointers: resolved to the field, written to a copy only, checked by normalizeStyle.
{
  const edited = normalizeStyle(withField(base, '/sun/elevationDeg', 12));
  expect(edited.sun.elevationDeg === 12 && base.sun.elevationDeg !== 12, 'withField /sun/elevationDeg did not set the copy alone');
  const escaped = resolveStylePointer(base, '/scattering/rayleighPerKm/2');
  expect(escaped.parent === base.scattering.rayleighPerKm && escaped.key === '2', 'an array element resolved elsewhere');
  if (shapes > 0) {
    const p = normalizeStyle(withField(base, '/clouds/shapes/0/points/0/azimuthDeg', 33));
    expect(p.clouds.shapes[0].points[0].azimuthDeg === 33, 'a shape point was not set');
  }
  let message = '';
  try {
    normalizeStyle(withField(base, '/sun/elevationDeg', 120), 'style');
  } catch (e) {
    message = e.message;
  }
  expect(/^style: \/sun\/elevationDeg: expected a number in \[-90, 90\], got 120$/.test(message), `a bad value gave "${message}"`);
  expect(JSON.stringify(base) === before, 'valid pointers changed the original style');
}

// 3. "__proto__" keys in style JSON: kept as keys (as the tool keeps unknown keys), no prototype
// set anywhere, no field supplied by them.
{
  const text = JSON.stringify({ format: 'aoas-style', version: 1, sun: { azimuthDeg: 10 } })
    .replace('{"format"', '{"__proto__":{"polluted":"yes","sun":{"elevationDeg":80}},"format"')
    .replace('{"azimuthDeg"', '{"__proto__":{"elevationDeg":80},"azimuthDeg"');
  const defaults = normalizeStyle({ format: 'aoas-style', version: 1 });
  for (const style of [normalizeStyle(JSON.parse(text), 'proto.json'), await loadStyle(text)]) {
    expect(prototypeKeys() === cleanPrototype && ({}).polluted === undefined, 'a "__proto__" key in JSON wrote to Object.prototype');
    expect(Object.getPrototypeOf(style) === Object.prototype && Object.getPrototypeOf(style.sun) === Object.prototype,
           'a "__proto__" key in JSON set an object\'s prototype');
    expect(style.sun.elevationDeg === defaults.sun.elevationDeg && style.sun.azimuthDeg === 10 && style.polluted === undefined,
           `a "__proto__" key supplied a field (elevation ${style.sun.elevationDeg})`);
    // Kept as an own data key (which shadows the accessor: style.__proto__ reads the kept value).
    expect(Object.prototype.hasOwnProperty.call(style, '__proto__') && style.__proto__.polluted === 'yes',
           'the "__proto__" key was not kept as an own key');
    const again = normalizeStyle(JSON.parse(JSON.stringify(style)), 'round trip');
    expect(isDeepStrictEqual(JSON.parse(JSON.stringify(again)), JSON.parse(JSON.stringify(style))), 'a "__proto__" key did not round-trip');
  }
}

// 4. A polluted Object.prototype supplies nothing: every style field's name and every schema
// keyword, set on it with a number and then with true, leaves every preset's normalised style
// and packed parameters as they were.
{
  const names = new Set(['$ref', 'oneOf', 'const', 'enum', 'type', 'minimum', 'maximum', 'exclusiveMinimum', 'exclusiveMaximum',
    'default', 'required', 'properties', 'items', 'minItems', 'maxItems', 'if', 'then']);
  const collect = (node) => {
    if (Array.isArray(node)) node.forEach(collect);
    else if (node && typeof node === 'object') {
      for (const [k, v] of Object.entries(node)) {
        if (k === 'properties') Object.keys(v).forEach((name) => names.add(name));
        collect(v);
      }
    }
  };
  collect(styleSchema);
  const presets = readdirSync(join(src, 'styles')).filter((f) => f.endsWith('.json') && !f.includes('schema')).sort();
  const packed = (json) => {
    const style = normalizeStyle(structuredClone(json), 'preset');
    const tier = style.render.model === 'auto' ? 'lut' : style.render.model;
    return JSON.stringify({ style, sky: makeSkyParams(style, tier), pattern: makePatternParams(style) });
  };
  const clean = presets.map((f) => packed(JSON.parse(readFileSync(join(src, 'styles', f), 'utf8'))));
  for (const poison of [0.37, true]) {
    const differ = [];
    const jsons = presets.map((f) => JSON.parse(readFileSync(join(src, 'styles', f), 'utf8')));
    for (const name of names) Object.defineProperty(Object.prototype, name, { value: poison, writable: true, configurable: true, enumerable: false });
    try {
      jsons.forEach((json, i) => {
        let got;
        try {
          got = packed(json);
        } catch (e) {
          got = `threw ${e.message.split('\n')[0]}`;
        }
        if (got !== clean[i]) differ.push(presets[i]);
      });
    } finally {
      for (const name of names) delete Object.prototype[name];
    }
    expect(differ.length === 0, `with ${names.size} names set to ${poison} on Object.prototype, these presets changed: ${differ.join(', ')}`);
  }
  expect(prototypeKeys() === cleanPrototype, 'the pollution test left Object.prototype changed');
  console.log(`runtime_style_pointers: ${presets.length} presets unchanged with ${names.size} field names and schema keywords on Object.prototype`);
}

if (failures) process.exit(1);
console.log(`runtime_style_pointers: ${checks} checks passed (${hostile.length} hostile pointers refused with nothing written; RFC 6901 decoding; "__proto__" keys; a polluted prototype)`);
