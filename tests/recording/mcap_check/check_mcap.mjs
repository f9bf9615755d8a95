// An independent reader for DELTA's recordings (tests only): opens FILE.mcap with @mcap/core —
// the indexed reader for a complete file (footer, summary, chunk indexes, statistics), the stream
// reader for a truncated one — decodes every message with Foxglove's OMG IDL decoder from the
// schema the file carries, and prints a JSON summary. Exit 0: the file reads as it claims;
// 1: it does not (the reason on stderr); 2: usage.
//
//   node check_mcap.mjs FILE.mcap [--csv FILE.csv --compare TOPIC:FIELD:A,B,C]... [--expect-truncated]
//
// --compare: every CSV row's columns A,B,C must equal (to the CSV's printed precision) the first
// elements of array FIELD of some decoded message on TOPIC: the recording and the scenario's CSV
// saw the same samples.
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const MAGIC = [0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a];

function fail(msg) {
  console.error(`check_mcap: ${msg}`);
  process.exit(1);
}

function parseArgs(argv) {
  const a = { file: undefined, expectTruncated: false, compare: [] };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    if (k === "--expect-truncated") a.expectTruncated = true;
    else if (k === "--csv") a.csv = argv[++i];
    else if (k === "--compare") {
      const [topic, field, columns] = (argv[++i] ?? "").split(":");
      if (!columns) {
        console.error(`check_mcap: --compare wants TOPIC:FIELD:A,B,C`);
        process.exit(2);
      }
      a.compare.push({ topic, field, columns: columns.split(",") });
    }
    else if (!a.file) a.file = k;
    else {
      console.error(`check_mcap: unexpected argument '${k}'`);
      process.exit(2);
    }
  }
  if (!a.file) {
    console.error("usage: node check_mcap.mjs FILE.mcap [--csv F --compare TOPIC:FIELD:A,B,C]... [--expect-truncated]");
    process.exit(2);
  }
  return a;
}

// One decoder per schema, built from the IDL text in the file (not from the project's sources).
class Decoders {
  #byChannel = new Map();
  add(channel, schema) {
    if (channel.messageEncoding !== "cdr") fail(`channel ${channel.topic}: message encoding '${channel.messageEncoding}', not cdr`);
    if (!schema || schema.encoding !== "omgidl") fail(`channel ${channel.topic}: schema encoding '${schema?.encoding}', not omgidl`);
    const idl = new TextDecoder().decode(schema.data);
    this.#byChannel.set(channel.id, { topic: channel.topic, type: schema.name, reader: new MessageReader(schema.name, parseIDL(idl)) });
  }
  decode(channelId, data) {
    const d = this.#byChannel.get(channelId);
    if (!d) fail(`a message on channel ${channelId}, which no record defines`);
    if (data[0] !== 0x00 || (data[1] !== 0x00 && data[1] !== 0x01)) fail(`${d.topic}: CDR header ${data[0]} ${data[1]} is not XCDR1 (a non-@final type?)`);
    try {
      return { topic: d.topic, type: d.type, value: d.reader.readMessage(data) };
    } catch (e) {
      fail(`${d.topic} (${d.type}): ${e.message}`);
    }
  }
}

class Tally {
  counts = {};
  types = {};
  first = {};
  total = 0;
  keep = {};
  constructor(keepTopics) {
    for (const t of keepTopics) this.keep[t] = [];
  }
  add(m) {
    this.counts[m.topic] = (this.counts[m.topic] ?? 0) + 1;
    this.types[m.topic] = m.type;
    this.first[m.topic] ??= m.value;
    this.total++;
    this.keep[m.topic]?.push(m.value);
  }
}

async function readIndexed(path, tally) {
  const fh = await open(path, "r");
  const readable = {
    size: async () => BigInt((await fh.stat()).size),
    read: async (offset, size) => {
      const buf = new Uint8Array(Number(size));
      await fh.read(buf, 0, Number(size), Number(offset));
      return buf;
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  if (!reader.statistics) fail("no statistics record in the summary");
  if (reader.chunkIndexes.length === 0) fail("no chunk indexes in the summary");
  const decoders = new Decoders();
  for (const ch of reader.channelsById.values()) decoders.add(ch, reader.schemasById.get(ch.schemaId));
  const perChannel = new Map();
  for await (const msg of reader.readMessages()) {
    tally.add(decoders.decode(msg.channelId, msg.data));
    perChannel.set(msg.channelId, (perChannel.get(msg.channelId) ?? 0n) + 1n);
  }
  const stats = reader.statistics;
  if (BigInt(tally.total) !== stats.messageCount) fail(`read ${tally.total} messages, the statistics say ${stats.messageCount}`);
  for (const [id, n] of stats.channelMessageCounts) {
    if ((perChannel.get(id) ?? 0n) !== n) fail(`channel ${id}: read ${perChannel.get(id) ?? 0n}, the statistics say ${n}`);
  }
  await fh.close();
  return { chunks: reader.chunkIndexes.length, channels: reader.channelsById.size, schemas: reader.schemasById.size };
}

function readStream(bytes, tally) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(bytes);
  const decoders = new Decoders();
  const schemas = new Map();
  let chunks = 0;
  for (let r; (r = reader.nextRecord()); ) {
    if (r.type === "Schema") schemas.set(r.id, r);
    else if (r.type === "Channel") decoders.add(r, schemas.get(r.schemaId));
    else if (r.type === "Message") tally.add(decoders.decode(r.channelId, r.data));
    else if (r.type === "MessageIndex") chunks++;  // one or more after each complete chunk
  }
  return { done: reader.done(), unparsed_bytes: reader.bytesRemaining() };
}

function compareCsv(csvText, keep, field, columns) {
  const lines = csvText.trim().split("\n");
  const header = lines[0].split(",");
  const idx = columns.map((c) => header.indexOf(c));
  if (idx.some((i) => i < 0)) fail(`the CSV has no column ${columns[idx.findIndex((i) => i < 0)]}`);
  // The CSV prints 6 significant digits: match on that.
  const key = (xs) => xs.map((x) => Number(x).toPrecision(6)).join(",");
  const recorded = new Set(keep.map((v) => key(Array.from(v[field]).slice(0, columns.length))));
  let matched = 0;
  const rows = lines.slice(1);
  for (const row of rows) {
    const cells = row.split(",");
    if (recorded.has(key(idx.map((i) => cells[i])))) matched++;
  }
  return { rows: rows.length, matched };
}

const args = parseArgs(process.argv.slice(2));
const bytes = new Uint8Array(await readFile(args.file));
if (!MAGIC.every((b, i) => bytes[i] === b)) fail(`${args.file} does not start with the MCAP magic`);
const tail = bytes.subarray(bytes.length - 8);
const complete = MAGIC.every((b, i) => tail[i] === b);
const tally = new Tally(args.compare.map((c) => c.topic));
const out = { file: args.file, complete };
if (complete) {
  if (args.expectTruncated) fail("the file is complete, a truncated one was expected");
  Object.assign(out, await readIndexed(args.file, tally));
} else {
  if (!args.expectTruncated) fail("the file does not end with the MCAP magic (truncated); --expect-truncated reads it as a stream");
  let indexedError = "";
  try {
    await McapIndexedReader.Initialize({ readable: { size: async () => BigInt(bytes.length), read: async (o, s) => bytes.subarray(Number(o), Number(o + s)) } });
  } catch (e) {
    indexedError = e.message;
  }
  if (!indexedError) fail("the indexed reader opened a truncated file");
  Object.assign(out, readStream(bytes, tally), { indexed_reader_error: indexedError });
  if (out.done) fail("the stream reader says the truncated file is complete");
}
out.messages = tally.total;
out.counts = tally.counts;
out.types = tally.types;
if (args.compare.length > 0) {
  if (!args.csv) fail("--compare needs --csv");
  const csv = await readFile(args.csv, "utf8");
  out.csv = {};
  for (const c of args.compare) {
    const r = compareCsv(csv, tally.keep[c.topic], c.field, c.columns);
    out.csv[`${c.topic}.${c.field}`] = r;
    if (r.rows === 0 || r.matched !== r.rows) fail(`${r.matched} of ${r.rows} CSV rows match a recorded ${c.topic}.${c.field}`);
  }
}
out.first = Object.fromEntries(Object.entries(tally.first).map(([t, v]) => [t, v]));
console.log(JSON.stringify(out, (k, v) => (typeof v === "bigint" ? v.toString() : v), 1));
