// Checks an MCAP file written by `swarm export --mcap` with the official TypeScript reader
// (@mcap/core): usage
//   node mcap-check.mjs FILE.mcap [--info INFO.json] [--agents N] [--scene] [--compression C]
// INFO.json is `swarm info RUN.swrec --json`. Exits 1 naming the first failed check; prints one
// JSON line of what it found. Checks:
//  1. McapStreamReader (validateCrcs) parses every record from magic to magic: chunk CRCs,
//     record framing; the Data End CRC is recomputed here over the bytes before Data End.
//  2. McapIndexedReader: footer, summary CRC, summary offsets, statistics; every channel has
//     its schema; per-channel counts (statistics == the stream == swarm info's per topic).
//  3. Every JSON message parses and has its schema's required fields.
//  4. A seek into the middle via the chunk index returns exactly the messages the full stream
//     has in that time window (all topics, and one topic), reading only part of the file.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32, crc32Init, crc32Update, crc32Final } from "@foxglove/crc";
import { openSync, readSync, fstatSync, readFileSync, closeSync } from "node:fs";
import { decompress as zstdDecompress } from "fzstd";
import lz4 from "lz4js";

// Chunk decompression for compressed files (`--mcap-compression zstd|lz4`): pure-JS decoders
// (fzstd, lz4js) that work in Node 20 without native modules. The reader checks every
// decompressed chunk against its uncompressed CRC.
const decompressHandlers = {
  zstd: (buf, size) => zstdDecompress(buf, new Uint8Array(Number(size))),
  lz4: (buf, size) => Uint8Array.from(lz4.decompress(buf, Number(size))),
};

const args = process.argv.slice(2);
const file = args[0];
const opt = (name) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : undefined;
};
const infoPath = opt("--info");
const agents = opt("--agents") ? Number(opt("--agents")) : undefined;
const wantScene = args.includes("--scene");
const wantCompression = opt("--compression"); // every chunk must use it ("" = none)

function fail(msg) {
  console.error(`mcap-check: ${file}: ${msg}`);
  process.exit(1);
}
function check(cond, msg) {
  if (!cond) fail(msg);
}

const fd = openSync(file, "r");
const size = fstatSync(fd).size;
let bytesRead = 0;
const readable = {
  size: async () => BigInt(size),
  read: async (offset, length) => {
    const buf = Buffer.alloc(Number(length));
    const n = readSync(fd, buf, 0, Number(length), Number(offset));
    if (n !== Number(length)) throw new Error(`short read at ${offset}`);
    bytesRead += n;
    return new Uint8Array(buf.buffer, buf.byteOffset, n);
  },
};

// ---- 1. the whole stream -----------------------------------------------------------------
const stream = new McapStreamReader({ validateCrcs: true, includeChunks: true, decompressHandlers });
const counts = {}; // record type -> count
const perChannel = new Map();
const schemas = new Map();
const channels = new Map();
let dataEnd;
let footer;
const msgs = { time: [], channel: [], seq: [], crc: [] };
const required = new Map(); // schema id -> required fields
let jsonChecked = 0;
let lastScene;
{
  const step = 8 << 20;
  const buf = Buffer.alloc(step);
  for (let off = 0; off < size; off += step) {
    const n = readSync(fd, buf, 0, Math.min(step, size - off), off);
    stream.append(new Uint8Array(buf.buffer, buf.byteOffset, n).slice());
    for (let r; (r = stream.nextRecord()); ) {
      counts[r.type] = (counts[r.type] ?? 0) + 1;
      switch (r.type) {
        case "Schema":
          schemas.set(r.id, r);
          if (r.encoding === "jsonschema") {
            const s = JSON.parse(new TextDecoder().decode(r.data));
            required.set(r.id, s.required ?? []);
          }
          break;
        case "Channel":
          channels.set(r.id, r);
          break;
        case "Message": {
          perChannel.set(r.channelId, (perChannel.get(r.channelId) ?? 0) + 1);
          msgs.time.push(r.logTime);
          msgs.channel.push(r.channelId);
          msgs.seq.push(r.sequence);
          msgs.crc.push(crc32(r.data));
          const ch = channels.get(r.channelId);
          check(ch, `message on channel ${r.channelId} before its Channel record`);
          if (ch.messageEncoding === "json") {
            let m;
            try {
              m = JSON.parse(new TextDecoder().decode(r.data));
            } catch (e) {
              fail(`message ${r.sequence} on ${ch.topic} is not JSON: ${e.message}`);
            }
            for (const k of required.get(ch.schemaId) ?? []) {
              check(k in m, `message on ${ch.topic} lacks required field '${k}'`);
            }
            if (ch.topic === "/swarm/scene") lastScene = m;
            ++jsonChecked;
          }
          break;
        }
        case "DataEnd":
          dataEnd = r;
          break;
        case "Footer":
          footer = r;
          break;
      }
    }
  }
  check(stream.done(), "the stream reader did not reach a valid footer and trailing magic");
}
check(dataEnd, "no Data End record");
check(footer && footer.summaryStart > 0n, "no summary section");

// ---- 2. the index ------------------------------------------------------------------------
bytesRead = 0;
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const stats = reader.statistics;
check(stats, "no Statistics record");
check(reader.dataSectionCrc === dataEnd.dataSectionCrc, "Data End CRC differs between readers");
{
  // The Data End CRC covers every byte before the Data End record (leading magic included).
  const all = readFileSync(file);
  const c = crc32Final(crc32Update(crc32Init(), all.subarray(0, Number(reader.dataEndOffset))));
  check(dataEnd.dataSectionCrc !== 0 && c === dataEnd.dataSectionCrc,
    `data section CRC ${dataEnd.dataSectionCrc} != computed ${c}`);
}
check(stats.messageCount === BigInt(msgs.time.length),
  `statistics say ${stats.messageCount} messages, the stream has ${msgs.time.length}`);
check(stats.chunkCount === (counts.Chunk ?? 0) && reader.chunkIndexes.length === stats.chunkCount,
  `chunk count: statistics ${stats.chunkCount}, index ${reader.chunkIndexes.length}`);
for (const [id, ch] of reader.channelsById) {
  check(ch.schemaId !== 0 && reader.schemasById.has(ch.schemaId), `channel ${ch.topic} has no schema`);
  const s = reader.schemasById.get(ch.schemaId);
  check(s.data.length > 0 && s.encoding === "jsonschema", `schema ${s.name} is empty or not jsonschema`);
  check(BigInt(perChannel.get(id) ?? 0) === (stats.channelMessageCounts.get(id) ?? 0n),
    `channel ${ch.topic}: statistics ${stats.channelMessageCounts.get(id)}, stream ${perChannel.get(id)}`);
}
const compressions = [...new Set(reader.chunkIndexes.map((c) => c.compression))];
if (wantCompression !== undefined) {
  const want = wantCompression === "none" ? "" : wantCompression;
  check(compressions.length === 1 && compressions[0] === want,
    `chunk compression ${JSON.stringify(compressions)}, expected "${want}"`);
}
const chunkBytes = reader.chunkIndexes.reduce((a, c) => a + c.uncompressedSize, 0n);
const chunkStored = reader.chunkIndexes.reduce((a, c) => a + c.compressedSize, 0n);
const byTopic = {};
for (const [id, ch] of reader.channelsById) byTopic[ch.topic] = Number(stats.channelMessageCounts.get(id) ?? 0n);
if (infoPath) {
  const info = JSON.parse(readFileSync(infoPath, "utf8"));
  for (const t of info.topics) {
    check(t.name in byTopic, `topic ${t.name} of the recording has no channel`);
    check(byTopic[t.name] === t.message_count,
      `topic ${t.name}: ${byTopic[t.name]} messages in the MCAP, swarm info says ${t.message_count}`);
  }
}
if (wantScene) {
  const scene = [...reader.channelsById.values()].find((c) => c.topic === "/swarm/scene");
  check(scene, "no /swarm/scene channel");
  check(reader.schemasById.get(scene.schemaId).name === "foxglove.SceneUpdate", "scene schema is not foxglove.SceneUpdate");
  check(byTopic["/swarm/scene"] > 0 && lastScene, "no scene updates");
  const uavs = lastScene.entities.filter((e) => e.id.startsWith("uav/"));
  if (agents !== undefined) check(uavs.length === agents, `last scene has ${uavs.length} UAVs, expected ${agents}`);
  check(uavs.every((e) => e.spheres.length === 1 && e.lines.length === 1), "a UAV entity lacks its sphere or trail");
  const rings = lastScene.entities.find((e) => e.id === "rings");
  check(rings && rings.lines.length > 0, "the last scene has no expected rings");
}
closeSync(fd);

// ---- 4. seek into the middle -------------------------------------------------------------
const fd2 = openSync(file, "r");
readable.read = async (offset, length) => {
  const buf = Buffer.alloc(Number(length));
  const n = readSync(fd2, buf, 0, Number(length), Number(offset));
  bytesRead += n;
  return new Uint8Array(buf.buffer, buf.byteOffset, n);
};
const order = [...msgs.time.keys()].sort((a, b) => (msgs.time[a] < msgs.time[b] ? -1 : msgs.time[a] > msgs.time[b] ? 1 : a - b));
const lo = msgs.time[order[0]];
const hi = msgs.time[order[order.length - 1]];
const t0 = lo + (hi - lo) / 2n;
const t1 = t0 + (hi - lo) / 50n;
const key = (t, c, s, h) => `${t}/${c}/${s}/${h}`;
async function seekCheck(topic) {
  const expect = [];
  for (const i of order) {
    const t = msgs.time[i];
    if (t < t0 || t > t1) continue;
    if (topic && channels.get(msgs.channel[i]).topic !== topic) continue;
    expect.push(key(t, msgs.channel[i], msgs.seq[i], msgs.crc[i]));
  }
  bytesRead = 0;
  const got = [];
  let prev = -1n;
  for await (const m of reader.readMessages({ startTime: t0, endTime: t1, topics: topic ? [topic] : undefined, validateCrcs: true })) {
    check(m.logTime >= prev, "seek: messages out of log-time order");
    prev = m.logTime;
    got.push(key(m.logTime, m.channelId, m.sequence, crc32(m.data)));
  }
  check(got.length === expect.length && got.length > 0,
    `seek [${t0}, ${t1}]${topic ? " " + topic : ""}: ${got.length} messages, expected ${expect.length}`);
  const a = [...got].sort(), b = [...expect].sort();
  for (let i = 0; i < a.length; ++i) check(a[i] === b[i], `seek: message ${i} differs (${a[i]} vs ${b[i]})`);
  return { n: got.length, bytes: bytesRead };
}
const seekAll = await seekCheck();
const seekState = byTopic.swarm_state ? await seekCheck("swarm_state") : undefined;
if (reader.chunkIndexes.length >= 8) {
  check(seekAll.bytes < size / 2, `the seek read ${seekAll.bytes} of ${size} bytes: the index was not used`);
}
closeSync(fd2);

console.log(JSON.stringify({
  file, bytes: size, records: counts, messages: msgs.time.length, chunks: stats.chunkCount,
  schemas: reader.schemasById.size, channels: byTopic, json_checked: jsonChecked,
  compression: compressions, chunk_bytes: Number(chunkBytes), chunk_bytes_stored: Number(chunkStored),
  seek: { start: String(t0), end: String(t1), messages: seekAll.n, bytes_read: seekAll.bytes, state_messages: seekState?.n },
}));
