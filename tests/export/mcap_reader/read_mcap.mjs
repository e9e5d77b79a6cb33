// Independent reader for pbdvr's MCAP files (tests only): parses every record with @mcap/core
// (stream and indexed readers, CRCs checked: chunks, data section, summary), checks the index
// against the linear read, decodes every message with the ros2msg schema stored in the file
// (@foxglove/rosmsg + @foxglove/rosmsg2-serialization) and prints one JSON object:
//   {"records": {type: count}, "statistics": {...}, "topics": {topic: {"type", "messages": [...]}}}
// Usage: node read_mcap.mjs FILE.mcap > decoded.json   (exit 1 with a message on any problem)
import { readFileSync } from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import { crc32 } from "@foxglove/crc";
import { decompress as zstdDecompress } from "fzstd";
import lz4 from "lz4js";

const fail = (msg) => {
  process.stderr.write(`read_mcap: ${msg}\n`);
  process.exit(1);
};
const file = process.argv[2];
if (!file) fail("usage: node read_mcap.mjs FILE.mcap");
const bytes = new Uint8Array(readFileSync(file));
const decompressHandlers = {
  zstd: (buffer, size) => {
    const out = zstdDecompress(buffer);
    if (BigInt(out.byteLength) !== size) fail(`zstd chunk is ${out.byteLength} bytes, not ${size}`);
    return out;
  },
  lz4: (buffer, size) => {
    const out = Uint8Array.from(lz4.decompress(buffer));
    if (BigInt(out.byteLength) !== size) fail(`lz4 chunk is ${out.byteLength} bytes, not ${size}`);
    return out;
  },
};
const json = (v) =>
  JSON.stringify(v, (_k, x) =>
    typeof x === "bigint" ? x.toString() : ArrayBuffer.isView(x) ? Array.from(x) : x,
  );

// 1. Linear read: every record, chunk CRCs checked by the reader.
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
const counts = {};
const schemas = new Map();
const channels = new Map();
const linear = [];
let dataEnd, footer;
let dataEndOffset = -1;
for (let r; (r = stream.nextRecord()); ) {
  counts[r.type] = (counts[r.type] ?? 0) + 1;
  if (r.type === "Schema") schemas.set(r.id, r);
  if (r.type === "Channel") channels.set(r.id, r);
  if (r.type === "Message") linear.push(r);
  if (r.type === "DataEnd") dataEnd = r;
  if (r.type === "Footer") footer = r;
}
if (!stream.done()) fail("the stream reader did not reach the end of the file");
if (!dataEnd || !footer) fail("no DataEnd or Footer record");
// 2. The data-section CRC: every byte from the file's start up to the DataEnd record, found from
// the summary start in the footer (the DataEnd record is the 13 bytes before it).
const summaryStart = Number(footer.summaryStart);
dataEndOffset = summaryStart - 13;
if (bytes[dataEndOffset] !== 0x0f) fail("no DataEnd record just before the summary");
const dataCrc = crc32(bytes.subarray(0, dataEndOffset));
if (dataEnd.dataSectionCrc !== dataCrc)
  fail(`data section CRC ${dataEnd.dataSectionCrc} != ${dataCrc}`);

// 3. Indexed read: the summary CRC (checked by Initialize), then every message through the
// chunk and message indexes; it must give exactly the linear read's messages.
const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const viaIndex = [];
for await (const m of indexed.readMessages()) viaIndex.push(m);
if (viaIndex.length !== linear.length)
  fail(`index gives ${viaIndex.length} messages, linear read ${linear.length}`);
const key = (m) => `${m.channelId}:${m.sequence}`;
const linearByKey = new Map(linear.map((m) => [key(m), m]));
for (const m of viaIndex) {
  const l = linearByKey.get(key(m));
  if (
    !l ||
    l.logTime !== m.logTime ||
    Buffer.compare(Buffer.from(l.data), Buffer.from(m.data)) !== 0
  ) {
    fail(`indexed message ${key(m)} differs from the linear read`);
  }
}
const stats = indexed.statistics;
if (!stats || stats.messageCount !== BigInt(linear.length))
  fail("statistics message count is wrong");
for (let i = 1; i < viaIndex.length; ++i) {
  if (viaIndex[i].logTime < viaIndex[i - 1].logTime) fail("indexed messages are not in time order");
}

// 4. Decode with the schemas in the file.
const readers = new Map();
const topics = {};
for (const m of linear) {
  const ch = channels.get(m.channelId);
  const schema = schemas.get(ch.schemaId);
  if (ch.messageEncoding !== "cdr" || schema.encoding !== "ros2msg")
    fail(`channel ${ch.topic} is not cdr/ros2msg`);
  if (!ch.metadata.get("offered_qos_profiles"))
    fail(`channel ${ch.topic} has no offered_qos_profiles`);
  if (!readers.has(schema.id)) {
    const text = new TextDecoder().decode(schema.data);
    readers.set(schema.id, new MessageReader(parse(text, { ros2: true })));
  }
  const msg = readers.get(schema.id).readMessage(m.data);
  topics[ch.topic] ??= { type: schema.name, messages: [] };
  topics[ch.topic].messages.push({ log_time: m.logTime, sequence: m.sequence, msg });
}
process.stdout.write(
  json({ header: indexed.header, records: counts, statistics: stats, topics }) + "\n",
);
