// Checks the gateway's OpenAPI document with independent tools: @apidevtools/swagger-parser
// validates it as an OpenAPI 3.1 document, and Ajv (JSON Schema 2020-12, the dialect of OpenAPI
// 3.1) validates answers recorded from a running gateway against the schema the document gives
// for their route, method and status.
//   node test/openapi_check.mjs SAMPLES.json
// SAMPLES.json: {"document": {...}, "samples": [{"method", "path" (the document's template),
// "status", "body"}]}. Prints one line per sample; exits 1 on the first invalid document or any
// sample that does not validate.
import { readFileSync } from 'node:fs';
import SwaggerParser from '@apidevtools/swagger-parser';
import Ajv2020 from 'ajv/dist/2020.js';
import addFormats from 'ajv-formats';

const input = JSON.parse(readFileSync(process.argv[2], 'utf8'));
const doc = input.document;

try {
  // validate() dereferences its argument in place: give it a copy.
  await SwaggerParser.validate(structuredClone(doc));
} catch (e) {
  console.log(`document: INVALID: ${e.message}`);
  process.exit(1);
}
console.log(`document: valid OpenAPI ${doc.openapi}, ${Object.keys(doc.paths).length} paths, ` +
            `${Object.keys(doc.components.schemas).length} schemas`);

const ajv = new Ajv2020({ strict: false, allErrors: true });
addFormats(ajv);
// Protobuf's unsigned fields (the document names them; JSON Schema has no such format).
ajv.addFormat('uint32', { type: 'number', validate: (n) => Number.isInteger(n) && n >= 0 && n <= 0xffffffff });
ajv.addFormat('uint64', { type: 'string', validate: (s) => /^[0-9]+$/.test(s) });
ajv.addSchema(doc, 'openapi.json');  // its #/components/... references resolve inside it

const pointer = (parts) => parts.map((p) => String(p).replaceAll('~', '~0').replaceAll('/', '~1')).join('/');
let failed = 0;
for (const s of input.samples) {
  const response = doc.paths?.[s.path]?.[s.method.toLowerCase()]?.responses?.[String(s.status)];
  const where = `${s.method} ${s.path} ${s.status}`;
  if (!response) {
    console.log(`${where}: NOT IN THE DOCUMENT`);
    failed++;
    continue;
  }
  const ref = 'openapi.json#/' +
              pointer(['paths', s.path, s.method.toLowerCase(), 'responses', String(s.status), 'content',
                       'application/json', 'schema']);
  const validate = ajv.compile({ $ref: ref });
  if (validate(s.body)) {
    console.log(`${where}: valid`);
  } else {
    console.log(`${where}: INVALID: ${ajv.errorsText(validate.errors, { separator: '; ' })}`);
    failed++;
  }
}
console.log(`${input.samples.length - failed} of ${input.samples.length} answers valid`);
process.exit(failed ? 1 : 0);
