// Reads a shipland MCAP file with the libraries Foxglove itself uses (@mcap/core, the OMG IDL
// parser and CDR reader) and checks it against the recording's own CSV export.
//
//   node check_mcap.cjs export FILE.mcap CSV_DIR   indexed read (CRCs validated), a streamed
//                                                  read, every message decoded and compared with
//                                                  the CSV rows of its table by seq
//   node check_mcap.cjs stream FILE.mcap           a streamed read of what a file holds (a file
//                                                  cut short included), every message decoded:
//                                                  per topic its count and, for step samples,
//                                                  distinct seqs, the first and the last
// Prints one line per channel (topic, schema, encodings, messages); exits 1 on any mismatch.
// The packages resolve from SHIPLAND_NPM (tools/setup.sh installs them into build/npm).
"use strict";
const path = require("path");
const fs = require("fs");
const npm = require("module").createRequire(
  path.join(path.resolve(process.env.SHIPLAND_NPM || path.join(__dirname, "../../build/npm")), "noop.js"));
const { McapIndexedReader, McapStreamReader } = npm("@mcap/core");
const { parseIDL } = npm("@foxglove/omgidl-parser");
const { MessageReader } = npm("@foxglove/omgidl-serialization");
const fzstd = npm("fzstd");
const lz4js = npm("lz4js");

const decompressHandlers = {
  zstd: (buffer) => fzstd.decompress(buffer),
  lz4: (buffer, size) => Uint8Array.from(lz4js.decompress(buffer, Number(size))),
};

let failures = 0;
function fail(message) {
  if (failures < 20) console.error("MISMATCH: " + message);
  failures += 1;
}

// A CSV file of the export as rows of strings by column name.
function readCsv(file) {
  const lines = fs.readFileSync(file, "utf8").split("\n").filter((l) => l.length > 0);
  const header = lines[0].split(",");
  return lines.slice(1).map((line) => {
    const cells = line.split(",");
    const row = {};
    header.forEach((h, i) => (row[h] = cells[i]));
    return row;
  });
}

// The decoded value of a CSV column: "p_E_m_2" is p_E_m[2], "seq" is stamp.seq.
function valueOf(decoded, column) {
  if (column in decoded) return decoded[column];
  if (decoded.stamp && column in decoded.stamp) return decoded.stamp[column];
  const m = /^(.*)_(\d+)$/.exec(column);
  if (m && m[1] in decoded) return decoded[m[1]][Number(m[2])];
  return undefined;
}

function same(decoded, text) {
  if (typeof decoded === "bigint") {
    // Exact where the recording's number is (stamps are INTEGER columns; a field beyond 2^53,
    // such as an all-ones seq, is stored as the nearest double).
    const exact = /^-?\d+$/.test(text) && (BigInt(text) < 2n ** 53n && BigInt(text) > -(2n ** 53n));
    return exact ? decoded === BigInt(text) : Number(decoded) === Number(text);
  }
  if (typeof decoded === "boolean") return (decoded ? 1 : 0) === Number(text);
  const want = text === "nan" || text === "" ? NaN : Number(text);
  return Number.isNaN(want) ? Number.isNaN(decoded) : decoded === want;
}

const kTimingColumns = new Set(["receive_system_ns", "receive_steady_ns", "refused_as"]);

function compareTable(topic, messages, rows) {
  if (rows.length !== messages.length) {
    fail(`${topic}: ${messages.length} messages, ${rows.length} rows in the recording`);
  }
  const bySeq = new Map(messages.map((m) => [String(m.decoded.stamp.seq), m]));
  for (const row of rows) {
    const m = bySeq.get(row.seq);
    if (!m) {
      fail(`${topic}: seq ${row.seq} is not in the MCAP file`);
      continue;
    }
    if (m.logTime !== BigInt(row.receive_system_ns)) fail(`${topic} seq ${row.seq}: log time`);
    if (m.publishTime !== BigInt(row.publish_system_ns)) fail(`${topic} seq ${row.seq}: publish time`);
    for (const [column, text] of Object.entries(row)) {
      if (kTimingColumns.has(column)) continue;
      const v = valueOf(m.decoded, column);
      if (v === undefined) fail(`${topic}: column ${column} has no field in the decoded message`);
      else if (!same(v, text)) fail(`${topic} seq ${row.seq} ${column}: ${v} != ${text}`);
    }
  }
}

// The truth a state carried equals its truth table's row.
function compareCarried(messages, rows, pairs) {
  const bySeq = new Map(rows.map((r) => [r.seq, r]));
  for (const m of messages) {
    const row = bySeq.get(String(m.decoded.stamp.seq));
    if (!row) continue;
    for (const [field, column] of pairs) {
      const a = m.decoded[field];
      if (typeof a === "number") {
        if (!same(a, row[column])) fail(`${field} of seq ${m.decoded.stamp.seq}`);
        continue;
      }
      for (let i = 0; i < a.length; ++i) {
        if (!same(a[i], row[`${column}_${i}`])) fail(`${field}[${i}] of seq ${m.decoded.stamp.seq}`);
      }
    }
  }
}

async function readIndexed(file) {
  const fd = await fs.promises.open(file, "r");
  const size = (await fd.stat()).size;
  const readable = {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const b = Buffer.alloc(Number(length));
      await fd.read(b, 0, Number(length), Number(offset));
      return new Uint8Array(b.buffer, b.byteOffset, b.length);
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  return { reader, fd };
}

function decoderFor(schema) {
  if (schema.encoding === "omgidl") {
    const defs = parseIDL(new TextDecoder().decode(schema.data));
    const r = new MessageReader(schema.name, defs);
    return (data) => r.readMessage(data);
  }
  if (schema.encoding === "jsonschema") {
    JSON.parse(new TextDecoder().decode(schema.data));
    return (data) => JSON.parse(new TextDecoder().decode(data));
  }
  throw new Error(`schema ${schema.name}: encoding ${schema.encoding} is not one shipland writes`);
}

// Every record of a file through the streaming reader (chunk CRCs validated).
function stream(file) {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(new Uint8Array(fs.readFileSync(file)));
  const schemas = new Map(), channels = new Map(), counts = new Map();
  let dataEnd = false, footer = false;
  for (let r; (r = reader.nextRecord()); ) {
    // The summary repeats the schemas and channels: the first of each is kept.
    if (r.type === "Schema") { if (!schemas.has(r.id)) schemas.set(r.id, r); }
    else if (r.type === "Channel") { if (!channels.has(r.id)) channels.set(r.id, r); }
    else if (r.type === "DataEnd") dataEnd = true;
    else if (r.type === "Footer") footer = true;
    else if (r.type === "Message") {
      const ch = channels.get(r.channelId);
      if (!ch.decode) ch.decode = decoderFor(schemas.get(ch.schemaId));
      const m = ch.decode(r.data);
      counts.set(ch.topic, (counts.get(ch.topic) || 0) + 1);
      if (m.stamp) {  // a step sample: the seqs it has, to find gaps
        if (!ch.seqs) ch.seqs = new Set();
        ch.seqs.add(m.stamp.seq);
      }
    }
  }
  return { channels, schemas, counts, dataEnd, footer, done: reader.done() };
}

async function checkExport(file, csvDir) {
  const streamed = stream(file);
  if (!streamed.dataEnd || !streamed.footer) fail("the streamed read ended before the footer");
  const { reader, fd } = await readIndexed(file);
  if (reader.chunkIndexes.length === 0) fail("no chunk indexes");
  if (!reader.statistics) fail("no statistics");
  const decoders = new Map(), byTopic = new Map();
  for (const [id, ch] of reader.channelsById) {
    decoders.set(id, decoderFor(reader.schemasById.get(ch.schemaId)));
    byTopic.set(ch.topic, []);
  }
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const ch = reader.channelsById.get(m.channelId);
    byTopic.get(ch.topic).push({ ...m, decoded: decoders.get(m.channelId)(m.data) });
  }
  await fd.close();
  let total = 0n;
  for (const [id, ch] of reader.channelsById) {
    const n = byTopic.get(ch.topic).length;
    total += BigInt(n);
    const stat = reader.statistics.channelMessageCounts.get(id) ?? 0n;
    if (stat !== BigInt(n)) fail(`${ch.topic}: statistics say ${stat}, read ${n}`);
    if ((streamed.counts.get(ch.topic) ?? 0) !== n) fail(`${ch.topic}: streamed read differs`);
    const schema = reader.schemasById.get(ch.schemaId);
    console.log(`${ch.topic}\t${schema.name}\t${schema.encoding}/${ch.messageEncoding}\t${n}`);
    const csv = path.join(csvDir, `${ch.metadata.get("table")}.csv`);
    if (ch.messageEncoding === "cdr" || fs.existsSync(csv)) {
      const rows = fs.existsSync(csv) ? readCsv(csv) : [];
      if (ch.messageEncoding === "cdr") compareTable(ch.topic, byTopic.get(ch.topic), rows);
      else if (rows.length !== n) fail(`${ch.topic}: ${n} messages, ${rows.length} rows`);
    }
  }
  if (reader.statistics.messageCount !== total) fail("statistics message count");
  const carried = [
    ["shipland/vessel_state", "vessel_truth", [["truth_d_tf_N", "d_tf_N"], ["truth_d_t4_Nm", "d_t4_Nm"], ["truth_sensor_error", "sensor_error"]]],
    ["shipland/quadrotor_state", "quadrotor_truth", [["truth_d_f_N", "d_f_N"], ["truth_d_m_Nm", "d_m_Nm"]]],
  ];
  for (const [topic, table, pairs] of carried) {
    const csv = path.join(csvDir, `${table}.csv`);
    if (byTopic.has(topic) && fs.existsSync(csv)) compareCarried(byTopic.get(topic), readCsv(csv), pairs);
  }
  checkTransitions(byTopic);
  console.log(`messages\t${total}\tchunks\t${reader.chunkIndexes.length}`);
}

// The mode_transition channel is the landing status's changes of flight mode and phase.
function checkTransitions(byTopic) {
  const status = (byTopic.get("shipland/landing_status") || []).slice();
  status.sort((a, b) => (a.decoded.stamp.seq < b.decoded.stamp.seq ? -1 : 1));
  let changes = 0;
  for (let i = 1; i < status.length; ++i) {
    if (status[i].decoded.flight_mode !== status[i - 1].decoded.flight_mode) changes += 1;
    if (status[i].decoded.landing_phase !== status[i - 1].decoded.landing_phase) changes += 1;
  }
  const events = byTopic.get("shipland/mode_transition") || [];
  if (events.length !== changes) fail(`${events.length} mode transitions, ${changes} changes`);
}

async function main() {
  const [command, file, csvDir] = process.argv.slice(2);
  if (command === "export" && file && csvDir) {
    await checkExport(file, csvDir);
  } else if (command === "stream" && file) {
    const s = stream(file);
    for (const [, ch] of s.channels) {
      const schema = s.schemas.get(ch.schemaId);
      const seqs = ch.seqs ? [...ch.seqs].sort((a, b) => (a < b ? -1 : 1)) : [];
      const range = seqs.length ? `\t${seqs.length}\t${seqs[0]}\t${seqs[seqs.length - 1]}` : "";
      console.log(`${ch.topic}\t${schema.name}\t${schema.encoding}/${ch.messageEncoding}\t${s.counts.get(ch.topic) || 0}${range}`);
    }
    console.log(`complete\t${s.dataEnd && s.footer ? 1 : 0}`);
  } else {
    console.error("usage: check_mcap.cjs export FILE.mcap CSV_DIR | stream FILE.mcap");
    process.exit(2);
  }
  if (failures > 0) {
    console.error(`${failures} mismatch(es)`);
    process.exit(1);
  }
}

main().catch((e) => {
  console.error(e.stack || String(e));
  process.exit(1);
});
