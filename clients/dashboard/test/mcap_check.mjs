// Reads a drive recording (`altpilot drive --record FILE.mcap`) with an MCAP reader that is not
// altpilot's own (@mcap/core, Foxglove's), as a viewer would, and checks it:
//   - the indexed view (summary, chunk indexes, statistics) and a streaming pass with every CRC
//     validated agree on channels, schemas and per-channel message counts;
//   - every message decodes with the protobuf schema embedded in the file (protobufjs);
//   - every foxglove.* schema the file uses declares only fields that Foxglove's published schemas
//     (@foxglove/schemas) have, with the same numbers and types.
// Usage: node test/mcap_check.mjs FILE.mcap [--expect-topics a,b,...]
// Prints a JSON summary on the last line; exits non-zero on the first failure.
import { McapIndexedReader, McapStreamReader } from '@mcap/core';
import { decompress } from 'fzstd';
import protobuf from 'protobufjs';
import descriptor from 'protobufjs/ext/descriptor/index.js';
import { open, readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const { generateProto, foxgloveMessageSchemas, foxgloveEnumSchemas } = require('@foxglove/schemas/internal');

function fail(message) {
  console.error(`mcap_check: ${message}`);
  process.exit(1);
}

const path = process.argv[2];
if (!path) fail('usage: node test/mcap_check.mjs FILE.mcap [--expect-topics a,b]');
const expectAt = process.argv.indexOf('--expect-topics');
const expected = expectAt > 0 ? process.argv[expectAt + 1].split(',') : [];

const decompressHandlers = {
  zstd: (buffer, size) => decompress(buffer, new Uint8Array(Number(size))),
};

// 1. The indexed view.
const fh = await open(path, 'r');
const size = (await fh.stat()).size;
const readable = {
  size: async () => BigInt(size),
  read: async (offset, length) => {
    const b = Buffer.alloc(Number(length));
    await fh.read(b, 0, Number(length), Number(offset));
    return new Uint8Array(b.buffer, b.byteOffset, b.length);
  },
};
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
if (!indexed.statistics) fail('no statistics record in the summary');
const channels = new Map([...indexed.channelsById].map(([id, c]) => [id, c]));
for (const t of expected) {
  if (![...channels.values()].some((c) => c.topic === t)) fail(`no channel ${t}`);
}

// 2. A streaming pass, CRCs validated, counting messages per channel and decoding each.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(await readFile(path));
const schemas = new Map();
const types = new Map();  // schema id -> protobufjs Type
const counts = new Map();
let record;
let messages = 0;
let records = 0;
let sawDataEnd = false;
while ((record = stream.nextRecord())) {
  ++records;
  if (record.type === 'Schema') {
    if (record.encoding !== 'protobuf') fail(`schema ${record.name} is ${record.encoding}, not protobuf`);
    schemas.set(record.id, record);
    const set = descriptor.FileDescriptorSet.decode(record.data);
    const root = protobuf.Root.fromDescriptor(set);
    types.set(record.id, root.lookupType(record.name));
  } else if (record.type === 'Message') {
    const channel = channels.get(record.channelId);
    if (!channel) fail(`message on channel ${record.channelId}, which the summary does not list`);
    const type = types.get(channel.schemaId);
    if (!type) fail(`channel ${channel.topic} has no schema before its messages`);
    try {
      type.decode(record.data);
    } catch (e) {
      fail(`a ${channel.topic} message does not decode as ${type.fullName}: ${e.message}`);
    }
    counts.set(record.channelId, (counts.get(record.channelId) ?? 0) + 1);
    ++messages;
  } else if (record.type === 'DataEnd') {
    sawDataEnd = true;
  }
}
if (!stream.done()) fail('the stream reader did not reach the end of the file');
if (!sawDataEnd) fail('no DataEnd record');
if (BigInt(messages) !== indexed.statistics.messageCount) {
  fail(`${messages} messages streamed, the statistics say ${indexed.statistics.messageCount}`);
}
for (const [id, n] of indexed.statistics.channelMessageCounts) {
  if (BigInt(counts.get(id) ?? 0) !== n) {
    fail(`channel ${channels.get(id).topic}: ${counts.get(id)} streamed, ${n} in the statistics`);
  }
}
let viaIndex = 0;
for await (const _ of indexed.readMessages()) ++viaIndex;
if (viaIndex !== messages) fail(`${viaIndex} messages through the chunk indexes, ${messages} streamed`);

// 3. Our foxglove.* declarations against Foxglove's published schemas.
const checked = [];
for (const [id, type] of types) {
  const name = schemas.get(id).name;
  if (!name.startsWith('foxglove.')) continue;
  const seen = new Set();
  const check = (ours) => {
    if (seen.has(ours.fullName)) return;
    seen.add(ours.fullName);
    const short = ours.fullName.replace(/^\.?foxglove\./, '');
    const schema = foxgloveMessageSchemas[short];
    if (!schema) fail(`${ours.fullName} is not one of Foxglove's schemas`);
    const enums = Object.values(foxgloveEnumSchemas).filter((e) => e.parentSchemaName === short);
    const parsed = protobuf.parse(generateProto(schema, enums), { keepCase: true });
    const theirs = parsed.root.lookupType(`foxglove.${short}`);
    for (const f of ours.fieldsArray) {
      const t = theirs.fields[f.name];
      if (!t) fail(`${ours.fullName}.${f.name} is not a field of Foxglove's ${short}`);
      const base = (x) => x.split('.').pop();  // resolved (".foxglove.Pose") or as written ("Pose")
      if (t.id !== f.id || base(t.type) !== base(f.type) || t.repeated !== f.repeated) {
        const show = (x) => `${x.id} ${x.type}${x.repeated ? '[]' : ''}`;
        fail(`${ours.fullName}.${f.name}: ours ${show(f)}, Foxglove's ${show(t)}`);
      }
      f.resolve();
      const nested = f.resolvedType;
      if (nested instanceof protobuf.Type && /^\.?foxglove\./.test(nested.fullName)) check(nested);
    }
  };
  type.resolveAll();
  check(type);
  checked.push(name);
}
await fh.close();
const topics = Object.fromEntries([...channels.values()].map((c) => [c.topic, Number(counts.get(c.id) ?? 0)]));
const chunks = indexed.chunkIndexes.length;
console.log(`${channels.size} channels, ${schemas.size} schemas, ${messages} messages in ${chunks} chunks; ` +
            `CRCs valid; foxglove schemas match: ${checked.join(', ')}`);
console.log(JSON.stringify({ channels: channels.size, schemas: schemas.size, messages, chunks, records,
                             foxglove_schemas: checked, topics }));
