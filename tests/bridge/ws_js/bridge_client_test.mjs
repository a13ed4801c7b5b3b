// adaptarm bridge driven by clients nobody here wrote: Foxglove's ws-protocol client, and its
// OMG IDL parser + CDR deserializer for the advertised schemas.
//
//   1. bridge up (port 0), controller up; the client connects: serverInfo (parameters
//      capabilities) and one advertised channel per stack topic (omgidl schema, cdr encoding)
//   2. subscribes joint_state; reads the controller's parameters; a refused K (-1) comes back
//      unchanged with the controller's reason; K = [30, 30] is sent before the plant runs
//   3. plant + recorder run a lockstep run; the controller applies K at step 0 (its recorded
//      param_event says applied_at_seq 0) and the reply carries it (and a parameter update
//      reaches the subscription)
//   4. what reached the client equals the recording byte for byte and decodes with the
//      advertised schema to the same values: with `--reliable`, every recorded joint_state; with
//      the default best-effort readers, those that arrived; every plotted path of the shipped
//      Foxglove layout resolves to a number in what arrived
//
// Usage: node bridge_client_test.mjs ADAPTARM RUN_FILE LAYOUT WORK_DIR DOMAIN DDS reliable|best-effort
// Prints a summary (topics, a decoded state, the parameter round trip) and "N passed, M failed".
import { readFileSync } from "node:fs";
import path from "node:path";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import wsProtocol from "@foxglove/ws-protocol";
import { McapIndexedReader } from "@mcap/core";
import WebSocket from "ws";
import { listeningPort, sameNumbers, testRun, within } from "./harness.mjs";

const { FoxgloveClient } = wsProtocol;  // a CommonJS package

const [adaptarm, runFile, layoutFile, workDir, domain, dds, reliability] = process.argv.slice(2);
if (!["reliable", "best-effort"].includes(reliability)) {
  throw new Error("usage: node bridge_client_test.mjs ADAPTARM RUN_FILE LAYOUT WORK_DIR DOMAIN DDS reliable|best-effort");
}
const reliable = reliability === "reliable";
// A partition of its own: nothing else on this domain can reach this stack.
const stackFlags = ["--domain", domain, "--partition", `bridge_test_${process.pid}`, "--dds", dds, "--log-level", "info"];
const DURATION_S = "2";

const { check, start, finish } = testRun(adaptarm, workDir);
// Resolves with the first event `name` for which `accept` holds.
function next(client, name, accept = () => true) {
  return new Promise((resolve) => {
    const listener = (event) => {
      if (accept(event)) {
        client.off(name, listener);
        resolve(event);
      }
    };
    client.on(name, listener);
  });
}
const valueOf = (reply, name) => reply.parameters.find((p) => p.name === name)?.value;

await finish(async () => {
  // ---- 1. bridge, controller, client ------------------------------------------------------
  const bridge = start("bridge", ["bridge", ...stackFlags, "--port", "0", "--client-queue", "100000", "--run", runFile,
    ...(reliable ? ["--reliable"] : [])]);
  const port = await listeningPort(bridge);
  const controller = start("controller", ["controller", ...stackFlags, "--run", runFile, "--wait-for-readers", "2",
    "--wait-for-status-readers", "1"]);

  const client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const serverInfo = next(client, "serverInfo");
  const advertised = next(client, "advertise");
  const statuses = [];
  client.on("status", (s) => statuses.push(s));
  const info = await within(serverInfo, "serverInfo");
  const channels = await within(advertised, "advertise");
  console.log(`serverInfo: ${info.name}, capabilities ${JSON.stringify(info.capabilities)}, metadata ${JSON.stringify(info.metadata)}`);
  check(info.capabilities.includes("parameters") && info.capabilities.includes("parametersSubscribe"),
    "serverInfo offers parameters and parametersSubscribe");
  const prefix = "adaptarm/";
  // The stack's topics, and the arm's frames and description (the bridge was given the run).
  const expectedTopics = ["joint_state", "joint_command", "controller_status", "plant_truth", "param_request",
    "param_event", "disturbance", "event", "tf", "robot_description"].map((t) => prefix + t);
  console.log("topics seen:");
  for (const c of channels) console.log(`  ${c.id} ${c.topic} ${c.schemaName} (${c.encoding}, ${c.schemaEncoding})`);
  check(JSON.stringify(channels.map((c) => c.topic).sort()) === JSON.stringify([...expectedTopics].sort()),
    "one channel per stack topic");
  check(channels.every((c) => c.encoding === "cdr" && c.schemaEncoding === "omgidl" &&
    (c.schema.includes("module adaptarm") || ["tf", "robot_description"].includes(c.topic.slice(prefix.length)))),
    "every channel: cdr encoding, omgidl schema");
  const stateChannel = channels.find((c) => c.topic === prefix + "joint_state");
  check(stateChannel?.schemaName === "adaptarm::msg::JointState", "joint_state schema name adaptarm::msg::JointState");

  // ---- 2. subscribe, parameters -----------------------------------------------------------
  const received = [];
  const lastBySub = new Map();
  const stateSub = client.subscribe(stateChannel.id);
  const statusChannel = channels.find((c) => c.topic === prefix + "controller_status");
  const statusSub = client.subscribe(statusChannel.id);
  client.on("message", (m) => {
    const bytes = new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength).slice();
    if (m.subscriptionId === stateSub) received.push(bytes);
    lastBySub.set(m.subscriptionId, bytes);
  });

  // The controller's set arrives at the bridge once DDS discovery is done: ask until it is there.
  let initialK;
  for (let attempt = 0; attempt < 150 && initialK === undefined; attempt++) {
    const id = `get-${attempt}`;
    const reply = next(client, "parameterValues", (v) => v.id === id);
    client.getParameters([], id);
    initialK = valueOf(await within(reply, "getParameters reply"), "controller.K");
    if (initialK === undefined) await new Promise((r) => setTimeout(r, 200));
  }
  console.log(`getParameters: controller.K = ${JSON.stringify(initialK)}`);
  check(Array.isArray(initialK) && initialK.length === 2, "getParameters lists controller.K (2 joints)");
  client.subscribeParameterUpdates(["controller.K"]);

  const refusedReply = next(client, "parameterValues", (v) => v.id === "refuse");
  const refusedStatus = next(client, "status", (s) => s.message.startsWith("refused:"));
  client.setParameters([{ name: "controller.K", value: -1 }], "refuse");
  const refused = await within(refusedReply, "the refused set's reply");
  const refusal = await within(refusedStatus, "the refusal status");
  console.log(`setParameters K = -1 -> ${JSON.stringify(valueOf(refused, "controller.K"))}; status "${refusal.message}"`);
  check(sameNumbers(valueOf(refused, "controller.K"), initialK), "refused K comes back unchanged");
  // The controller's own reason, whole (README: "refused: K = [-1]: must be > 0 (N·m·s/rad)").
  check(refusal.level === 2 && refusal.message === "refused: K = [-1]: must be > 0 (N·m·s/rad)",
    "refusal status (error) carries the controller's reason, naming the parameter, the value and the bound");

  const acceptedReply = next(client, "parameterValues", (v) => v.id === "accept");
  const update = next(client, "parameterValues", (v) => v.id === undefined && sameNumbers(valueOf(v, "controller.K"), [30, 30]));
  client.setParameters([{ name: "controller.K", value: [30, 30] }], "accept");

  // ---- 3. the run -------------------------------------------------------------------------
  const recorder = start("recorder", ["record", ...stackFlags, "--run", runFile, "-o", "run.mcap", "--compression", "none"]);
  // joint_state readers: controller, recorder, bridge (subscribed above); plant_truth: recorder
  const plant = start("plant", ["plant", ...stackFlags, "--run", runFile, "--duration", DURATION_S,
    "--wait-for-readers", "3", "--wait-for-truth-readers", "1"]);
  const accepted = await within(acceptedReply, "the accepted set's reply");
  console.log(`setParameters K = [30, 30] -> ${JSON.stringify(valueOf(accepted, "controller.K"))}`);
  check(sameNumbers(valueOf(accepted, "controller.K"), [30, 30]), "accepted K comes back as set");
  await within(update, "the parameter update of the subscription");
  check(true, "subscribeParameterUpdates delivers the new K");
  for (const [name, child] of [["plant", plant], ["controller", controller], ["recorder", recorder]]) {
    const { code } = await within(child.exited, `${name} to finish`);
    check(code === 0, `${name} exits 0`);
  }

  // ---- 4. what the client got vs the recording --------------------------------------------
  const bytes = readFileSync(path.join(workDir, "run.mcap"));
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const mcap = await McapIndexedReader.Initialize({ readable });
  const recorded = new Map();  // seq -> bytes
  const reader = new MessageReader(stateChannel.schemaName, parseIDL(stateChannel.schema));
  for await (const m of mcap.readMessages({ topics: [prefix + "joint_state"] })) {
    recorded.set(reader.readMessage(m.data).seq, m.data);
  }
  // The last frames may still be in flight to us when the recorder has finished.
  await within(new Promise((resolve) => {
    const poll = () => (new Set(received.map((d) => reader.readMessage(d).seq)).size >= recorded.size ? resolve() : setTimeout(poll, 20));
    poll();
  }), "every recorded state at the client", 15000).catch(() => {});
  const decoded = received.map((d) => reader.readMessage(d));
  const seen = new Map();
  let mismatches = 0;
  for (let i = 0; i < received.length; i++) {
    const rec = recorded.get(decoded[i].seq);
    if (!rec || Buffer.compare(Buffer.from(rec), Buffer.from(received[i])) !== 0) mismatches++;
    else seen.set(decoded[i].seq, decoded[i]);
  }
  const expectedStates = Math.round(Number(DURATION_S) / 1e-3) + 1;
  console.log(`joint_state: ${received.length} messages at the client (${seen.size} distinct seq), ` +
    `${recorded.size} in the recording, ${mismatches} differing`);
  check(recorded.size === expectedStates, `the recording holds all ${expectedStates} states`);
  if (reliable) {
    check(seen.size === recorded.size && mismatches === 0, "every recorded joint_state reached the client, byte for byte");
  } else {
    check(seen.size > 0 && mismatches === 0, "every joint_state that reached the client is the recorded one, byte for byte");
  }
  // K = [30, 30] was sent before the plant ran: the controller applied it at step 0, and says so
  // in its recorded param_event (the answer every client sees).
  const eventChannel = channels.find((c) => c.topic === prefix + "param_event");
  const eventReader = new MessageReader(eventChannel.schemaName, parseIDL(eventChannel.schema));
  const kEvents = [];
  for await (const m of mcap.readMessages({ topics: [prefix + "param_event"] })) {
    const e = eventReader.readMessage(m.data);
    if (e.target === "controller" && e.name === "K" && e.accepted) kEvents.push(e);
  }
  console.log(`recorded accepted K events: ${kEvents.map((e) => `applied at step ${e.applied_at_seq}`).join(", ")}`);
  check(kEvents.length === 1 && kEvents[0].applied_at_seq === 0n, "K = [30, 30] applied at step 0 (recorded param_event)");
  const lastSeq = [...seen.keys()].reduce((a, b) => (b > a ? b : a), -1n);
  const last = seen.get(lastSeq);
  const fmt = (a) => `[${Array.from(a).map((x) => x.toPrecision(6)).join(", ")}]`;
  if (last) {
    console.log(`decoded state: seq ${last.seq} stamp_ns ${last.stamp_ns} q ${fmt(last.q)} qd ${fmt(last.qd)} tau ${fmt(last.tau)}`);
  }
  const lastRecorded = recorded.get(lastSeq);
  const fromRecording = lastRecorded && reader.readMessage(lastRecorded);
  check(last && fromRecording && sameNumbers(last.q, fromRecording.q) && sameNumbers(last.qd, fromRecording.qd) &&
    sameNumbers(last.tau, fromRecording.tau) && last.q.length === 2, "the last decoded state equals the recording's");
  check(statuses.filter((s) => s.level === 2).length === 1, "exactly one error status (the refusal)");

  // The shipped layout plots fields that exist: "adaptarm/<topic>.<field>[<i>]" -> a number.
  const layout = JSON.parse(readFileSync(layoutFile, "utf8"));
  const lastOf = {
    [stateChannel.topic]: reader.readMessage(lastBySub.get(stateSub)),
    [statusChannel.topic]: new MessageReader(statusChannel.schemaName, parseIDL(statusChannel.schema)).readMessage(lastBySub.get(statusSub)),
  };
  const plotted = Object.entries(layout.configById).filter(([id]) => id.startsWith("Plot!")).flatMap(([, c]) => c.paths.map((p) => p.value));
  const unresolved = plotted.filter((value) => {
    const m = /^(.+)\.(\w+)\[(\d+)\]$/.exec(value);
    return !m || typeof lastOf[m[1]]?.[m[2]]?.[Number(m[3])] !== "number";
  });
  console.log(`layout: ${plotted.length} plotted paths, unresolved: ${JSON.stringify(unresolved)}`);
  check(plotted.length > 0 && unresolved.length === 0, "every plotted path of the layout resolves to a number");
  check(Object.keys(layout.configById).some((id) => id.startsWith("Parameters!")), "the layout has a Parameters panel");

  client.close();
  bridge.kill("SIGTERM");
  const { code } = await within(bridge.exited, "the bridge to stop");
  check(code === 0, "bridge stops cleanly on SIGTERM");
  check(/1 clients/.test(bridge.output) && /0 dropped/.test(bridge.output), "bridge counted one client, nothing dropped");
});
