// Independent reader of a pf-logger recording, using only published Foxglove/MCAP packages.
//   node read_recording.cjs <deps_dir> <recording.mcap>
// McapIndexedReader validates the footer, summary and chunk CRCs. Checks that the summary's
// per-channel counts equal the messages iterated, decodes the first message of every channel
// with the IDL embedded in its schema and prints one JSON object:
//   {"counts": {topic: n}, "first": {topic: {field: value}}, "schemas": {topic: name}}
// 64-bit integers are printed as decimal strings (they do not fit a JSON number).
"use strict";
const path = require("path");
const fs = require("fs");
const { createRequire } = require("module");

async function main() {
  const [depsDir, file] = process.argv.slice(2);
  if (!depsDir || !file) throw new Error("usage: read_recording.cjs <deps_dir> <recording.mcap>");
  const requireDep = createRequire(path.join(path.resolve(depsDir), "resolver.cjs"));
  const { McapIndexedReader } = requireDep("@mcap/core");
  const zstd = requireDep("@foxglove/wasm-zstd");
  const { parseIDL } = requireDep("@foxglove/omgidl-parser");
  const { MessageReader } = requireDep("@foxglove/omgidl-serialization");
  await zstd.isLoaded;

  const bytes = new Uint8Array(fs.readFileSync(file));
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({
    readable,
    decompressHandlers: { zstd: (buffer, size) => zstd.decompress(buffer, Number(size)) },
  });
  const fail = (what) => {
    throw new Error(`${path.basename(file)}: ${what}`);
  };
  if (!reader.statistics) fail("no statistics record in the summary");

  const decoders = new Map();
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    if (!schema) fail(`channel ${id} (${channel.topic}) has no schema`);
    if (schema.encoding !== "omgidl") fail(`schema ${schema.name} encoding ${schema.encoding}, expected omgidl`);
    if (channel.messageEncoding !== "cdr") fail(`channel ${channel.topic} encoding ${channel.messageEncoding}`);
    const definitions = parseIDL(new TextDecoder().decode(schema.data));
    decoders.set(id, new MessageReader(schema.name, definitions));
  }

  const counted = new Map();
  const first = {};
  const schemas = {};
  let total = 0n;
  for await (const message of reader.readMessages()) {
    const channel = reader.channelsById.get(message.channelId);
    counted.set(message.channelId, (counted.get(message.channelId) ?? 0n) + 1n);
    total += 1n;
    if (!(channel.topic in first)) {
      first[channel.topic] = decoders.get(message.channelId).readMessage(message.data);
      schemas[channel.topic] = reader.schemasById.get(channel.schemaId).name;
    }
  }
  if (total !== reader.statistics.messageCount) fail(`iterated ${total} messages, statistics say ${reader.statistics.messageCount}`);
  const counts = {};
  for (const [id, channel] of reader.channelsById) {
    const want = reader.statistics.channelMessageCounts.get(id) ?? 0n;
    const got = counted.get(id) ?? 0n;
    if (want !== got) fail(`channel ${channel.topic}: iterated ${got} messages, summary says ${want}`);
    counts[channel.topic] = Number(got);
  }
  const plain = (value) => {
    if (typeof value === "bigint") return value.toString();
    if (ArrayBuffer.isView(value)) return Array.from(value, plain);
    if (Array.isArray(value)) return value.map(plain);
    if (value && typeof value === "object") {
      const out = {};
      for (const [k, v] of Object.entries(value)) out[k] = plain(v);
      return out;
    }
    return value;
  };
  process.stdout.write(JSON.stringify({ counts, first: plain(first), schemas }) + "\n");
}

main().catch((error) => {
  process.stderr.write(`FAIL: ${error.message}\n`);
  process.exit(1);
});
