// Connects to `swarm view --live` with Foxglove's own client (@foxglove/ws-protocol's
// FoxgloveClient over the `ws` WebSocket, subprotocol foxglove.websocket.v1): usage
//   node live-check.mjs ws://127.0.0.1:PORT --agents N [--seconds S] [--wait W] [--settle T]
// Checks serverInfo and the advertised channels (every swarm topic and the scene, each with a
// non-empty jsonschema schema), subscribes to swarm_state and /swarm/scene, waits (up to W s)
// until every agent 0..N-1 has sent a state, lets T more seconds pass (the run's start: agents
// publish at their full rate only once the run has begun), then counts states per agent for S s:
// every message must decode as JSON with a finite 3-vector position and an id below N. Then it
// unsubscribes and checks that the states stop. Prints one JSON line; exits 1 naming the first
// failed check (the rate itself is asserted by the caller).
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const args = process.argv.slice(2);
const url = args[0];
const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i >= 0 ? Number(args[i + 1]) : dflt;
};
const agents = opt("--agents", 9);
const seconds = opt("--seconds", 5);
const waitS = opt("--wait", 60);
const settle = opt("--settle", 3);

function fail(msg) {
  console.error(`live-check: ${url}: ${msg}`);
  process.exit(1);
}
const t_start = Date.now();
const overall = setTimeout(() => fail(`no result after ${waitS + settle + seconds + 10} s`),
  (waitS + settle + seconds + 10) * 1000);

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const decoder = new TextDecoder();
let serverInfo;
const channels = new Map(); // id -> channel
const subs = new Map(); // subscription id -> topic
let stateSub;
let phase = "wait"; // wait -> count -> unsubscribed
const seen = new Set();
const counts = new Array(agents).fill(0);
let counted = 0, windowStart = 0, sceneCount = 0, sceneUavs = 0, afterUnsub = 0, bad = 0;
const latencies = [];

client.on("error", (e) => fail(`client error: ${e?.message ?? e}`));
client.on("close", (e) => { if (phase !== "done") fail(`closed by the server (${e?.code} ${e?.reason})`); });
client.on("serverInfo", (info) => { serverInfo = info; });
client.on("advertise", (list) => {
  for (const c of list) {
    if (!c.schema || c.schema.length === 0) fail(`channel ${c.topic} has no schema`);
    if (c.schemaEncoding !== "jsonschema") fail(`channel ${c.topic}: schemaEncoding ${c.schemaEncoding}`);
    if (c.encoding !== "json") fail(`channel ${c.topic}: encoding ${c.encoding}`);
    JSON.parse(c.schema); // throws (-> error) if the schema is not JSON
    channels.set(c.id, c);
  }
  const topics = [...channels.values()].map((c) => c.topic);
  for (const t of ["swarm_state", "swarm_command", "swarm_run", "/swarm/scene", "/swarm/formation_frame"]) {
    if (!topics.includes(t)) fail(`no channel ${t} advertised (have ${topics.join(", ")})`);
  }
  if (!serverInfo) fail("advertise before serverInfo");
  const state = [...channels.values()].find((c) => c.topic === "swarm_state");
  if (state.schemaName !== "swarm::State") fail(`swarm_state schema ${state.schemaName}`);
  stateSub = client.subscribe(state.id);
  subs.set(stateSub, "swarm_state");
  const scene = [...channels.values()].find((c) => c.topic === "/swarm/scene");
  subs.set(client.subscribe(scene.id), "/swarm/scene");
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const topic = subs.get(subscriptionId);
  if (!topic) fail(`message for unknown subscription ${subscriptionId}`);
  const text = decoder.decode(data);
  const m = JSON.parse(text);
  if (topic === "/swarm/scene") {
    ++sceneCount;
    sceneUavs = m.entities.filter((e) => e.id.startsWith("uav/")).length;
    return;
  }
  if (phase === "unsubscribed") { ++afterUnsub; return; }
  const p = m.position;
  if (!Array.isArray(p) || p.length !== 3 || !p.every((v) => typeof v === "number" && Number.isFinite(v))) {
    ++bad;
    fail(`state of agent ${m.id}: position ${JSON.stringify(p)} is not a finite 3-vector`);
  }
  if (!(Number.isInteger(m.id) && m.id >= 0 && m.id < agents)) fail(`state with id ${m.id}`);
  seen.add(m.id);
  if (phase === "wait" && seen.size === agents) {
    phase = "settle";
    setTimeout(() => {
      phase = "count";
      windowStart = Date.now();
      setTimeout(finish, seconds * 1000);
    }, settle * 1000);
    return;
  }
  if (phase === "count") {
    ++counts[m.id];
    ++counted;
    latencies.push(Number(BigInt(Date.now()) * 1000000n - timestamp) / 1e6); // [ms]
  }
});
setTimeout(() => { if (phase === "wait") fail(`after ${waitS} s only agents ${[...seen].sort()} seen`); }, waitS * 1000);

function finish() {
  const window = (Date.now() - windowStart) / 1000;
  phase = "unsubscribed";
  client.unsubscribe(stateSub);
  // States already on the wire may still arrive; after 0.5 s none may.
  setTimeout(() => { afterUnsub = 0; }, 500);
  setTimeout(() => {
    phase = "done";
    clearTimeout(overall);
    if (afterUnsub > 0) fail(`${afterUnsub} states arrived more than 0.5 s after unsubscribe`);
    latencies.sort((a, b) => a - b);
    const q = (f) => latencies.length ? latencies[Math.min(latencies.length - 1, Math.floor(f * latencies.length))] : null;
    console.log(JSON.stringify({
      server: serverInfo.name, channels: [...channels.values()].map((c) => c.topic),
      window_s: window, per_agent: counts, total: counted, rate_per_s: counted / window,
      latency_ms: { p50: q(0.5), p95: q(0.95), max: latencies[latencies.length - 1] ?? null },
      scene_updates: sceneCount, scene_uavs: sceneUavs, bad, waited_s: (windowStart - t_start) / 1000,
    }));
    client.close();
    process.exit(0);
  }, 1500);
}
