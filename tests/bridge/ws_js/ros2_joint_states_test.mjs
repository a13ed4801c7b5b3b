// ROS 2 joint_states on the wire: a lockstep plant with --ros2-joint-states (the paper arm from
// its URDF) publishes rt/joint_states; `adaptarm bridge --ros2-joint-states` reads it with the
// note's DDS names, and Foxglove's ws-protocol client receives the bytes, which Foxglove's OMG
// IDL decoder reads against an IDL written here from ROS 2's field list (not the repo's IDL).
// Each decoded message must be the arm's joint_state of the same step (names from the URDF).
//
// Usage: node ros2_joint_states_test.mjs ADAPTARM RUN_FILE ROBOT_FILE WORK_DIR DOMAIN DDS
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import { listeningPort, sameNumbers, testRun, within } from "./harness.mjs";

const { FoxgloveClient } = wsProtocol;  // a CommonJS package
const [adaptarm, runFile, robotFile, workDir, domain, dds] = process.argv.slice(2);
if (!dds) throw new Error("usage: node ros2_joint_states_test.mjs ADAPTARM RUN_FILE ROBOT_FILE WORK_DIR DOMAIN DDS");
const stackFlags = ["--domain", domain, "--partition", `ros2_test_${process.pid}`, "--dds", dds];

// ROS 2's own definitions: builtin_interfaces/Time, std_msgs/Header, sensor_msgs/JointState.
const NOTE_IDL = `
module builtin_interfaces { module msg { module dds_ {
  struct Time_ { long sec; unsigned long nanosec; };
}; }; };
module std_msgs { module msg { module dds_ {
  struct Header_ { builtin_interfaces::msg::dds_::Time_ stamp; string frame_id; };
}; }; };
module sensor_msgs { module msg { module dds_ {
  struct JointState_ {
    std_msgs::msg::dds_::Header_ header;
    sequence<string> name;
    sequence<double> position;
    sequence<double> velocity;
    sequence<double> effort;
  };
}; }; };
`;

const { check, start, finish } = testRun(adaptarm, workDir);

await finish(async () => {
  const bridge = start("bridge", ["bridge", ...stackFlags, "--port", "0", "--reliable", "--ros2-joint-states",
    "--client-queue", "100000"]);
  const port = await listeningPort(bridge);
  const client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const channels = await within(new Promise((resolve) => client.on("advertise", resolve)), "advertise");
  const ros = channels.find((c) => c.topic === "rt/joint_states");
  const own = channels.find((c) => c.topic === "adaptarm/joint_state");
  check(ros !== undefined, "the bridge advertises rt/joint_states");
  check(ros?.schemaName === "sensor_msgs::msg::dds_::JointState_" && ros?.encoding === "cdr",
    "its type is sensor_msgs::msg::dds_::JointState_, cdr");
  const rosMessages = [];
  const ownMessages = [];
  const rosSub = client.subscribe(ros.id);
  const ownSub = client.subscribe(own.id);
  client.on("message", (m) => {
    const bytes = new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength).slice();
    (m.subscriptionId === rosSub ? rosMessages : m.subscriptionId === ownSub ? ownMessages : []).push(bytes);
  });

  const controller = start("controller", ["controller", ...stackFlags, "--run", runFile, "--robot", robotFile,
    "--wait-for-readers", "1"]);
  // joint_state readers: controller + bridge; rt/joint_states readers: the bridge
  const plant = start("plant", ["plant", ...stackFlags, "--run", runFile, "--robot", robotFile, "--duration", "0.5",
    "--ros2-joint-states", "--wait-for-readers", "2", "--wait-for-ros2-readers", "1"]);
  for (const [name, child] of [["plant", plant], ["controller", controller]]) {
    check((await within(child.exited, `${name} to finish`)).code === 0, `${name} exits 0`);
  }
  await within(new Promise((resolve) => {
    const poll = () => (rosMessages.length >= 501 && ownMessages.length >= 501 ? resolve() : setTimeout(poll, 20));
    poll();
  }), "501 states on both topics", 15000).catch(() => {});

  const rosReader = new MessageReader("sensor_msgs::msg::dds_::JointState_", parseIDL(NOTE_IDL));
  const ownReader = new MessageReader(own.schemaName, parseIDL(own.schema));
  const byStamp = new Map(ownMessages.map((b) => ownReader.readMessage(b)).map((s) => [s.stamp_ns, s]));
  const decoded = rosMessages.map((b) => rosReader.readMessage(b));
  console.log(`rt/joint_states: ${decoded.length} messages, adaptarm/joint_state: ${byStamp.size} states`);
  // The plant re-sends state 0 until the first command answers it (start-up handshake), on both
  // topics; every step must be there, each stamp once besides those re-sends of step 0.
  const rosStamps = decoded.map((m) => BigInt(m.header.stamp.sec) * 1000000000n + BigInt(m.header.stamp.nanosec));
  const distinct = new Set(rosStamps);
  const repeats = rosStamps.length - distinct.size;
  console.log(`rt/joint_states: ${distinct.size} distinct stamps, ${repeats} re-sent`);
  check(distinct.size === 501 && rosStamps.filter((t) => t !== 0n).length === 500,
    "every step on rt/joint_states once (reliable, writer matched before the run; only state 0 re-sent)");
  const d = decoded[decoded.length - 1];
  if (d) {
    console.log(`decoded rt/joint_states: stamp ${d.header.stamp.sec}.${String(d.header.stamp.nanosec).padStart(9, "0")} ` +
      `frame_id "${d.header.frame_id}" name ${JSON.stringify(d.name)} position ${JSON.stringify(Array.from(d.position))} ` +
      `velocity ${JSON.stringify(Array.from(d.velocity))} effort ${JSON.stringify(Array.from(d.effort))}`);
  }
  check(decoded.every((m) => sameNumbers(m.name, ["shoulder", "elbow"])), "names are the URDF's joints (shoulder, elbow)");
  check(decoded.every((m) => m.header.frame_id === "base_link"), "frame_id base_link");
  const mismatched = decoded.filter((m) => {
    const s = byStamp.get(BigInt(m.header.stamp.sec) * 1000000000n + BigInt(m.header.stamp.nanosec));
    return !s || !sameNumbers(m.position, s.q) || !sameNumbers(m.velocity, s.qd) || !sameNumbers(m.effort, s.tau);
  });
  check(decoded.length > 0 && mismatched.length === 0,
    "each message equals adaptarm/joint_state of the same stamp (position = q, velocity = qd, effort = tau)");
  client.close();
  bridge.kill("SIGTERM");
  check((await within(bridge.exited, "the bridge to stop")).code === 0, "bridge stops cleanly");
});
