// Checks styles/aoas-style.schema.json with ajv (JSON Schema draft 2020-12, strict mode):
// every preset in styles/ validates, and files the loader refuses for a value the schema can
// express are refused by the schema too, at the same place.
// Usage: node schema_check.mjs <source dir> <folder holding node_modules/ajv>
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const [sourceDir, nodeDir] = process.argv.slice(2);
if (!sourceDir || !nodeDir) {
  console.error('usage: node schema_check.mjs <source dir> <folder holding node_modules/ajv>');
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(nodeDir), 'node_modules', 'resolve-from-here.js'));
const Ajv2020 = require('ajv/dist/2020').default;

const stylesDir = path.join(sourceDir, 'styles');
const badDir = path.join(sourceDir, 'tests', 'bad_styles');
const schemaFile = 'aoas-style.schema.json';
const readJson = (file) => JSON.parse(fs.readFileSync(file, 'utf8'));

const ajv = new Ajv2020({ strict: true, allErrors: true });
const validate = ajv.compile(readJson(path.join(stylesDir, schemaFile)));
const describeErrors = (errors) =>
  (errors ?? []).map((e) => `  ${e.instancePath || '(root)'}: ${e.message}`).join('\n');

let failures = 0;
const fail = (message) => {
  console.error(`FAIL ${message}`);
  failures += 1;
};

// Every preset validates.
const presets = fs.readdirSync(stylesDir).filter((f) => f.endsWith('.json') && f !== schemaFile).sort();
if (presets.length === 0) fail(`no presets found in ${stylesDir}`);
for (const file of presets) {
  if (validate(readJson(path.join(stylesDir, file)))) console.log(`ok   styles/${file} validates`);
  else fail(`styles/${file} does not validate:\n${describeErrors(validate.errors)}`);
}

// Bad files the schema must refuse, each with the pointer of one error it must report.
const refused = {
  'wrong_types.json': '/sun/elevationDeg',
  'nan_strings.json': '/sun/elevationDeg',
  'out_of_range.json': '/sun/elevationDeg',
  'integer_fields.json': '/clouds/complexity',
  'huge_array.json': '/clouds/shapes/0/points',
  'too_many_shapes.json': '/clouds/shapes',
  'unknown_enums.json': '/render/model',
  'wrong_array_length.json': '/sun/color',
  'newer_version.json': '/version',
  'version_not_integer.json': '/version',
  'missing_format.json': '',
  'wrong_format.json': '/format',
  'not_an_object.json': '',
  'bad_shapes.json': '/clouds/shapes/1/points',
};
for (const [file, pointer] of Object.entries(refused)) {
  const doc = readJson(path.join(badDir, file));
  if (validate(doc)) {
    fail(`tests/bad_styles/${file} validates, but the schema should refuse it`);
  } else if (!validate.errors.some((e) => e.instancePath === pointer)) {
    fail(`tests/bad_styles/${file} is refused, but not at "${pointer}":\n${describeErrors(validate.errors)}`);
  } else {
    console.log(`ok   tests/bad_styles/${file} is refused at "${pointer || '(root)'}"`);
  }
}

// Unknown keys are allowed: the loader warns and keeps them.
if (validate(readJson(path.join(badDir, 'unknown_keys.json')))) console.log('ok   unknown keys are allowed');
else fail(`tests/bad_styles/unknown_keys.json should validate:\n${describeErrors(validate.errors)}`);

if (failures > 0) {
  console.error(`${failures} schema check(s) failed`);
  process.exit(1);
}
console.log('schema checks passed');
