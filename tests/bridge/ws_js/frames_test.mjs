// The arm in 3D, read by Foxglove's own packages: adaptarm bridge's tf (foxglove.FrameTransforms)
// and robot_description channels live, and the same channels in a recording opened with
// @mcap/core, decoded with Foxglove's OMG IDL deserializer.
//
//   1. bridge (--reliable) and controller up; the client sees tf (foxglove::FrameTransforms) and
//      robot_description (std_msgs::msg::String) advertised, the assets capability, and the
//      description (the URDF) on subscribing; a fetchAsset of a file the URDF does not name is
//      refused with the reason
//   2. a 2 s lockstep run of the paper arm, recorded: every state's tf (live and recorded) is the
//      arm's forward kinematics at that state's q (closed form of the paper arm: q1 from the
//      horizontal in the x-z plane) and carries its stamp; live and recorded tf bytes are equal
//   3. the shipped Foxglove layout names only topics the bridge advertises (plots, raw messages,
//      the 3D panel's tf topic and its URDF layer's description topic)
//
// Usage: node frames_test.mjs ADAPTARM RUN_FILE LAYOUT WORK_DIR DOMAIN DDS
import { readFileSync } from "node:fs";
import path from "node:path";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import wsProtocol from "@foxglove/ws-protocol";
import { McapIndexedReader } from "@mcap/core";
import WebSocket from "ws";
import { listeningPort, testRun, within } from "./harness.mjs";

const { FoxgloveClient } = wsProtocol;
const [adaptarm, runFile, layoutFile, workDir, domain, dds] = process.argv.slice(2);
const stackFlags = ["--domain", domain, "--partition", `frames_test_${process.pid}`, "--dds", dds, "--run", runFile,
  "--log-level", "info"];
const { check, start, finish } = testRun(adaptarm, workDir);
const next = (client, name, accept = () => true) => new Promise((resolve) => {
  const listener = (e) => {
    if (accept(e)) {
      client.off(name, listener);
      resolve(e);
    }
  };
  client.on(name, listener);
});

// The paper arm's link frames at q (l1 = 0.8, l2 = 1: config/robots/two_link_paper.yaml).
const L1 = 0.8, L2 = 1.0;
function paperPoses(q) {
  const elbow = [L1 * Math.cos(q[0]), 0, L1 * Math.sin(q[0])];
  const tip = [elbow[0] + L2 * Math.cos(q[0] + q[1]), 0, elbow[2] + L2 * Math.sin(q[0] + q[1])];
  return { link2: elbow, tip };
}
// Composes the decoded parent → child transforms into each link's position in the root frame.
function rotate(r, v) {  // quaternion r = {x, y, z, w} applied to v
  const { x, y, z, w } = r;
  const t = [2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])];
  return [v[0] + w * t[0] + (y * t[2] - z * t[1]), v[1] + w * t[1] + (z * t[0] - x * t[2]),
    v[2] + w * t[2] + (x * t[1] - y * t[0])];
}
function positionOf(transforms, link) {
  const byChild = new Map(transforms.map((t) => [t.child_frame_id, t]));
  let p = [0, 0, 0];
  for (let t = byChild.get(link); t; t = byChild.get(t.parent_frame_id)) {
    const r = rotate(t.rotation, p);
    p = [r[0] + t.translation.x, r[1] + t.translation.y, r[2] + t.translation.z];
  }
  return p;
}
const close = (a, b) => a.every((x, i) => Math.abs(x - b[i]) < 1e-12);

await finish(async () => {
  // ---- 1. channels, description, assets -----------------------------------------------------
  const bridge = start("bridge", ["bridge", ...stackFlags, "--port", "0", "--client-queue", "100000", "--reliable"]);
  const port = await listeningPort(bridge);
  const controller = start("controller", ["controller", ...stackFlags, "--wait-for-readers", "2"]);
  const client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const serverInfo = next(client, "serverInfo"), advertise = next(client, "advertise");  // sent back to back
  const info = await within(serverInfo, "serverInfo");
  const channels = await within(advertise, "advertise");
  check(info.capabilities.includes("assets"), "serverInfo offers the assets capability");
  const tf = channels.find((c) => c.topic === "adaptarm/tf");
  const description = channels.find((c) => c.topic === "adaptarm/robot_description");
  const stateChannel = channels.find((c) => c.topic === "adaptarm/joint_state");
  console.log(`tf: ${tf?.schemaName} (${tf?.encoding}, ${tf?.schemaEncoding}); robot_description: ${description?.schemaName}`);
  check(tf?.schemaName === "foxglove::FrameTransforms" && tf.encoding === "cdr" && tf.schemaEncoding === "omgidl",
    "tf advertised as foxglove::FrameTransforms (omgidl, cdr)");
  check(description?.schemaName === "std_msgs::msg::String" && description.encoding === "cdr",
    "robot_description advertised as std_msgs::msg::String (cdr)");
  const tfReader = new MessageReader(tf.schemaName, parseIDL(tf.schema));
  const stateReader = new MessageReader(stateChannel.schemaName, parseIDL(stateChannel.schema));
  const descriptionReader = new MessageReader(description.schemaName, parseIDL(description.schema));

  const live = { tf: [], states: [] };
  let liveDescription;
  const subs = { tf: client.subscribe(tf.id), state: client.subscribe(stateChannel.id) };
  const gotDescription = new Promise((resolve) => {
    const sub = client.subscribe(description.id);
    client.on("message", (m) => {
      const bytes = new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength).slice();
      if (m.subscriptionId === sub) resolve(bytes);
      if (m.subscriptionId === subs.tf) live.tf.push(bytes);
      if (m.subscriptionId === subs.state) live.states.push(stateReader.readMessage(bytes));
    });
  });
  liveDescription = await within(gotDescription, "the robot description");
  const urdf = descriptionReader.readMessage(liveDescription).data;
  console.log(`robot_description: ${urdf.length} characters, ${(urdf.match(/<joint /g) ?? []).length} joints, ` +
    `${(urdf.match(/<visual>/g) ?? []).length} visuals`);
  check(/<robot name="two_link_paper">/.test(urdf) && /<visual>/.test(urdf), "the description is the paper arm's URDF, with visuals");

  const asset = new Promise((resolve) => client.on("fetchAssetResponse", resolve));
  client.fetchAsset("file:///etc/passwd", 7);
  const refusedAsset = await within(asset, "the fetchAsset response");
  console.log(`fetchAsset file:///etc/passwd -> status ${refusedAsset.status}: ${refusedAsset.error}`);
  check(refusedAsset.requestId === 7 && refusedAsset.status === 1 && /not a mesh of the robot description/.test(refusedAsset.error),
    "fetchAsset of a file the URDF does not name is refused, saying why");

  // ---- 2. a recorded run --------------------------------------------------------------------
  const recorder = start("recorder", ["record", ...stackFlags, "-o", "run.mcap", "--compression", "none"]);
  const plant = start("plant", ["plant", ...stackFlags, "--duration", "2", "--wait-for-readers", "4",
    "--wait-for-truth-readers", "1"]);  // joint_state: controller, recorder, bridge's state + tf readers
  for (const [name, child] of [["plant", plant], ["recorder", recorder]]) {
    const { code } = await within(child.exited, `${name} to finish`, 120000);
    check(code === 0, `${name} exits 0`);
  }
  const bytes = readFileSync(path.join(workDir, "run.mcap"));
  const mcap = await McapIndexedReader.Initialize({
    readable: { size: async () => BigInt(bytes.length), read: async (o, n) => bytes.subarray(Number(o), Number(o + n)) },
  });
  console.log("@mcap/core: the recording's channels");
  const counts = mcap.statistics?.channelMessageCounts;
  for (const c of mcap.channelsById.values()) {
    const schema = mcap.schemasById.get(c.schemaId);
    console.log(`  ${c.id} ${c.topic}: schema ${schema?.name} (${schema?.encoding}), ${c.messageEncoding}, ` +
      `${counts?.get(c.id) ?? "?"} messages`);
  }
  const recorded = { tf: new Map(), states: new Map(), description: [] };
  for await (const m of mcap.readMessages({ topics: ["adaptarm/tf", "adaptarm/joint_state", "adaptarm/robot_description"] })) {
    const topic = mcap.channelsById.get(m.channelId).topic;
    if (topic === "adaptarm/tf") recorded.tf.set(m.sequence, m.data);
    else if (topic === "adaptarm/joint_state") recorded.states.set(m.sequence, stateReader.readMessage(m.data));
    else recorded.description.push(descriptionReader.readMessage(m.data).data);
  }
  check(recorded.description.length === 1 && recorded.description[0] === urdf,
    "the recording's robot_description is the URDF the bridge serves (one message)");
  check(recorded.states.size === 2001 && recorded.tf.size === recorded.states.size,
    `the recording has a tf per joint_state (${recorded.tf.size} of ${recorded.states.size})`);
  let wrong = 0;
  for (const [seq, state] of recorded.states) {
    const bytesOfTf = recorded.tf.get(seq);
    const msg = bytesOfTf && tfReader.readMessage(bytesOfTf);
    const want = paperPoses(state.q);
    const stampOk = msg && msg.transforms.every((t) => BigInt(t.timestamp.sec) * 1000000000n + BigInt(t.timestamp.nsec) === state.stamp_ns);
    if (!msg || !stampOk || !close(positionOf(msg.transforms, "link2"), want.link2) || !close(positionOf(msg.transforms, "tip"), want.tip)) wrong++;
  }
  check(wrong === 0, `every recorded tf is the forward kinematics of its state's q, with its stamp (${wrong} wrong)`);

  // Live: the tf the client got for each state (by stamp; a lockstep re-send repeats one) is the
  // one recorded for that state, byte for byte.
  const stampOf = (d) => {
    const t = tfReader.readMessage(d).transforms[0].timestamp;
    return BigInt(t.sec) * 1000000000n + BigInt(t.nsec);
  };
  await within(new Promise((resolve) => {
    const poll = () => (new Set(live.tf.map(stampOf)).size >= recorded.tf.size ? resolve() : setTimeout(poll, 20));
    poll();
  }), "every tf at the client", 30000).catch(() => {});
  const liveByStamp = new Map(live.tf.map((d) => [stampOf(d), d]));
  const recordedTf = [...recorded.tf.entries()].sort((a, b) => a[0] - b[0]).map(([, d]) => d);
  const liveSame = recordedTf.every((d) => {
    const l = liveByStamp.get(stampOf(d));
    return l && Buffer.compare(Buffer.from(l), Buffer.from(d)) === 0;
  }) && live.tf.every((d) => recordedTf.some((r) => Buffer.compare(Buffer.from(r), Buffer.from(d)) === 0) || false);
  console.log(`live tf: ${live.tf.length} messages (${liveByStamp.size} states), recorded ${recordedTf.length} states`);
  check(liveSame && liveByStamp.size === recordedTf.length, "the live tf of every state equals the recorded one, byte for byte");
  const sample = tfReader.readMessage(recordedTf[1000]);
  console.log(`tf at state 1000: ${JSON.stringify(sample.transforms.map((t) => ({
    parent: t.parent_frame_id, child: t.child_frame_id,
    t: [t.translation.x, t.translation.y, t.translation.z].map((x) => +x.toFixed(4)) })))}`);

  // ---- 3. the layout's topics ---------------------------------------------------------------
  const layout = JSON.parse(readFileSync(layoutFile, "utf8"));
  const named = new Set();
  for (const [id, config] of Object.entries(layout.configById)) {
    for (const p of config.paths ?? []) named.add(/^(.+?)\.[A-Za-z_]\w*(\[\d+\])?$/.exec(p.value)?.[1] ?? p.value);
    if (config.topicPath) named.add(config.topicPath);
    for (const topic of Object.keys(config.topics ?? {})) named.add(topic);
    for (const layer of Object.values(config.layers ?? {})) if (layer.sourceType === "topic") named.add(layer.topic);
    if (id.startsWith("3D!")) check(Object.values(config.layers ?? {}).some((l) => l.layerId === "foxglove.Urdf"),
      "the layout's 3D panel has a URDF layer");
  }
  const advertised = new Set(channels.map((c) => c.topic));
  const unknown = [...named].filter((t) => !advertised.has(t));
  console.log(`layout topics: ${JSON.stringify([...named])}; not advertised: ${JSON.stringify(unknown)}`);
  check(named.has("adaptarm/tf") && named.has("adaptarm/robot_description") && unknown.length === 0,
    "the layout names only topics the stack publishes, tf and robot_description among them");

  client.close();
  controller.kill("SIGTERM");
  await within(controller.exited, "the controller to stop");
  bridge.kill("SIGTERM");
  await within(bridge.exited, "the bridge to stop");
});
