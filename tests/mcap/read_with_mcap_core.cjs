// Independent check of pf_mcap output with the reference TypeScript reader (@mcap/core).
//   node read_with_mcap_core.cjs <deps_dir> <file.mcap> <expected.json>
// McapIndexedReader validates the footer, summary CRC and chunk CRCs and reads the Metadata
// records through their summary index; the data section CRC is recomputed here from the raw
// bytes. Exits non-zero with a one-line reason on any mismatch.
"use strict";
const path = require("path");
const fs = require("fs");
const { createRequire } = require("module");

async function main() {
  const [depsDir, file, expectedFile] = process.argv.slice(2);
  if (!depsDir || !file || !expectedFile) throw new Error("usage: read_with_mcap_core.cjs <deps_dir> <file.mcap> <expected.json>");
  const requireDep = createRequire(path.join(path.resolve(depsDir), "resolver.cjs"));
  const { McapIndexedReader, McapStreamReader } = requireDep("@mcap/core");
  const zstd = requireDep("@foxglove/wasm-zstd");
  const lz4 = requireDep("@foxglove/wasm-lz4");
  const { crc32 } = requireDep("@foxglove/crc");
  await zstd.isLoaded;
  await lz4.isLoaded;
  const decompressHandlers = {
    zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
    lz4: (buffer, size) => lz4(buffer, Number(size)),
  };

  const expected = JSON.parse(fs.readFileSync(expectedFile, "utf8"));
  const bytes = new Uint8Array(fs.readFileSync(file));
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const fail = (what) => {
    throw new Error(`${path.basename(file)}: ${what}`);
  };

  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const stats = reader.statistics;
  if (!stats) fail("no statistics record in summary");
  if (stats.messageCount !== BigInt(expected.messages.length)) {
    fail(`statistics.messageCount ${stats.messageCount} != ${expected.messages.length}`);
  }
  if (reader.schemasById.size !== expected.schema_count) fail(`schema count ${reader.schemasById.size} != ${expected.schema_count}`);
  for (const [id, topic] of Object.entries(expected.channels)) {
    const channel = reader.channelsById.get(Number(id));
    if (!channel || channel.topic !== topic) fail(`channel ${id} should be ${topic}, got ${channel && channel.topic}`);
  }
  if (reader.chunkIndexes.length < 10) fail(`expected many chunks, got ${reader.chunkIndexes.length}`);
  if (Number(stats.chunkCount) !== reader.chunkIndexes.length) fail(`statistics.chunkCount ${stats.chunkCount} != ${reader.chunkIndexes.length} chunk indexes`);

  if (reader.dataSectionCrc === undefined) fail("DataEnd has no data section CRC");
  const dataCrc = crc32(bytes.subarray(0, Number(reader.dataEndOffset)));
  if (dataCrc !== reader.dataSectionCrc) fail(`data section CRC ${dataCrc} != stored ${reader.dataSectionCrc}`);

  let i = 0;
  const perChannel = new Map();
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    const want = expected.messages[i];
    if (!want) fail(`more messages than the ${expected.messages.length} written`);
    const got = {
      channel: message.channelId,
      sequence: message.sequence,
      log_time: message.logTime.toString(),
      publish_time: message.publishTime.toString(),
      size: message.data.byteLength,
      crc32: crc32(message.data),
    };
    for (const key of Object.keys(want)) {
      if (String(got[key]) !== String(want[key])) fail(`message ${i}: ${key} ${got[key]} != ${want[key]}`);
    }
    perChannel.set(message.channelId, (perChannel.get(message.channelId) || 0) + 1);
    ++i;
  }
  if (i !== expected.messages.length) fail(`read ${i} messages, wrote ${expected.messages.length}`);
  for (const [channel, count] of stats.channelMessageCounts) {
    if (BigInt(perChannel.get(channel) || 0) !== count) fail(`channel ${channel}: statistics say ${count}, read ${perChannel.get(channel)}`);
  }

  // Metadata: indexed in the summary, counted in the statistics, each index pointing at its record.
  const wantMetadata = expected.metadata || [];
  if (Number(stats.metadataCount) !== wantMetadata.length) fail(`statistics.metadataCount ${stats.metadataCount} != ${wantMetadata.length}`);
  if (reader.metadataIndexes.length !== wantMetadata.length) fail(`${reader.metadataIndexes.length} metadata indexes, wrote ${wantMetadata.length}`);
  const sameEntries = (map, object) =>
    map.size === Object.keys(object).length && Object.entries(object).every(([k, v]) => map.get(k) === v);
  let m = 0;
  for await (const record of reader.readMetadata()) {
    const want = wantMetadata[m];
    if (!want) fail(`more metadata records than the ${wantMetadata.length} written`);
    if (record.name !== want.name) fail(`metadata ${m}: name ${record.name} != ${want.name}`);
    if (!sameEntries(record.metadata, want.metadata)) {
      fail(`metadata ${m} (${want.name}): ${JSON.stringify([...record.metadata])} != ${JSON.stringify(want.metadata)}`);
    }
    ++m;
  }
  if (m !== wantMetadata.length) fail(`read ${m} metadata records, wrote ${wantMetadata.length}`);
  for (const index of reader.metadataIndexes) {
    for (const chunk of reader.chunkIndexes) {
      if (index.offset >= chunk.chunkStartOffset && index.offset < chunk.chunkStartOffset + chunk.chunkLength) {
        fail(`metadata ${index.name} at ${index.offset} lies inside the chunk at ${chunk.chunkStartOffset}`);
      }
    }
  }

  // The streaming reader walks every record linearly (chunk CRCs validated again).
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  let streamed = 0;
  let streamedMetadata = 0;
  for (let record; (record = stream.nextRecord()); ) {
    if (record.type === "Message") ++streamed;
    if (record.type === "Metadata") ++streamedMetadata;
  }
  if (!stream.done()) fail("McapStreamReader did not reach the end of the file");
  if (streamed !== expected.messages.length) fail(`stream reader saw ${streamed} messages, wrote ${expected.messages.length}`);
  if (streamedMetadata !== wantMetadata.length) fail(`stream reader saw ${streamedMetadata} metadata records, wrote ${wantMetadata.length}`);

  console.log(`${path.basename(file)}: OK (${i} messages, ${reader.chunkIndexes.length} chunks, ${m} metadata records, CRCs valid)`);
}

main().catch((err) => {
  console.error(`FAIL: ${err && err.message ? err.message : err}`);
  process.exit(1);
});
