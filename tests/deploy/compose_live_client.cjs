// node compose_live_client.cjs PORT   (NODE_PATH = tests/bridge/ws_js's node_modules)
// Foxglove's own ws-protocol client against the compose `live` profile's bridge, from the host
// (ws://127.0.0.1:PORT, docker's published port). Prints "subscribed" once it has subscribed to
// adaptarm/joint_state; on SIGTERM (the stack has run) it checks what arrived, decoded with the
// advertised omgidl schema by Foxglove's parser: at least one state, 2 joints, finite numbers, seqs
// of the run (0..10000; a lockstep plant re-sends an unanswered state, so seqs repeat and come
// back out of order). Exit 0 only then; 1 on anything else. The same check runs when the bridge
// closes the socket after the subscription (the stack's end can stop the bridge before the
// SIGTERM comes): without it the process would just end, with no check and exit 0.
"use strict";
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");
const WebSocket = require("ws");

const port = Number(process.argv[2]);
const LAST_SEQ = 10000n;  // paper_nominal: 10 s at 1 ms
const fail = (why) => { console.log(`FAIL ${why}`); process.exit(1); };
const timer = setTimeout(() => fail("no joint_state channel within 60 s"), 60000);

const client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
client.on("error", (e) => {
  if (subscription === undefined) fail(`websocket: ${e?.message ?? e}`);
  console.log(`websocket: ${e?.message ?? e} (after subscribing)`);
});
let reader;
let subscription;
const states = [];
client.on("serverInfo", (info) => console.log(`serverInfo: ${info.name}`));
client.on("advertise", (channels) => {
  const channel = channels.find((c) => c.topic === "adaptarm/joint_state");
  if (!channel || subscription !== undefined) return;
  reader = new MessageReader(channel.schemaName, parseIDL(channel.schema));
  subscription = client.subscribe(channel.id);
  clearTimeout(timer);
  console.log(`subscribed to ${channel.topic} (${channel.schemaName}, ${channel.encoding})`);
});
client.on("message", (m) => {
  if (m.subscriptionId === subscription) states.push(reader.readMessage(m.data));
});
let reported = false;
function report() {
  if (reported) return;
  reported = true;
  const finite = (a) => Array.from(a).every(Number.isFinite);
  const bad = states.filter((s) => s.q.length !== 2 || s.qd.length !== 2 || !finite(s.q) || !finite(s.qd) ||
    BigInt(s.seq) > LAST_SEQ);
  const distinct = new Set(states.map((s) => BigInt(s.seq))).size;
  const last = states[states.length - 1];
  console.log(`joint_state at the host's client: ${states.length} states (${distinct} distinct seq)` +
    (last ? `, last seq ${last.seq} q [${Array.from(last.q).join(", ")}]` : ""));
  if (states.length === 0) fail("no joint state reached the client");
  if (bad.length) fail(`${bad.length} states not of the 2-joint run (first: seq ${bad[0].seq})`);
  console.log("PASS the live profile's bridge answers from the host with the run's joint states");
  process.exit(0);
}
process.on("SIGTERM", report);
client.on("close", () => {
  if (subscription === undefined) fail("the bridge closed the socket before the subscription");
  console.log("the bridge closed the socket");
  report();
});
