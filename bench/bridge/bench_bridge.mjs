// Bridge throughput on this machine's loopback: a lockstep plant + controller, run three ways
//   (a) alone, (b) with `adaptarm bridge` up but no client, (c) with one Foxglove ws-protocol
//   client subscribed to the four per-step topics (joint_state, joint_command, controller_status,
//   plant_truth), and reports the lockstep rate of each (steps/s = plant steps / time between the
//   plant's "starting at t = 0" and "stopped" log lines) and, for (c), the messages/s the client
//   received and what the bridge dropped. The three alternate REPEAT times (a loaded machine slows
//   one run more than another); the median of each is printed last.
// BRIDGE_ARGS: extra bridge flags, e.g. "--reliable".
// Usage (node_modules from tests/bridge/ws_js, e.g. the build tree's copy):
//   NODE_PATH=build/tests/bridge/ws_js/node_modules node bench/bridge/bench_bridge.mjs \
//     build/cli/adaptarm config/runs/paper_nominal.yaml [SIM_SECONDS=20] [DDS=fastdds] [DOMAIN=95] [REPEAT=3]
import { spawn } from "node:child_process";
import { createRequire } from "node:module";
import path from "node:path";

const require = createRequire(path.resolve(process.env.NODE_PATH ?? ".", "x.js"));
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const [adaptarm, runFile, simSeconds = "20", dds = "fastdds", domain = "95", repeat = "3"] = process.argv.slice(2);
if (!runFile) throw new Error("usage: node bench_bridge.mjs ADAPTARM RUN_FILE [SIM_SECONDS] [DDS] [DOMAIN]");
const flags = ["--domain", domain, "--partition", `bridge_bench_${process.pid}`, "--dds", dds, "--run", runFile];

function start(args) {
  const child = spawn(adaptarm, args, { stdio: ["ignore", "pipe", "pipe"] });
  child.output = "";
  child.stdout.on("data", (c) => (child.output += c));
  child.stderr.on("data", (c) => (child.output += c));
  child.exited = new Promise((resolve) => child.on("exit", (code) => resolve(code)));
  return child;
}
const stamp = (line) => {
  const m = /^\[(\d+):(\d+):(\d+)\.(\d+)\]/.exec(line);
  return ((Number(m[1]) * 60 + Number(m[2])) * 60 + Number(m[3])) + Number(m[4]) / 1000;
};
function lockstepRate(plantOutput) {
  const lines = plantOutput.split("\n");
  const begin = lines.find((l) => l.includes("starting at t = 0"));
  const end = lines.find((l) => l.includes("stopped at step"));
  const steps = Number(/stopped at step (\d+)/.exec(end)[1]);
  return { steps, seconds: stamp(end) - stamp(begin), rate: steps / (stamp(end) - stamp(begin)) };
}

async function run(mode) {
  let bridge;
  let client;
  const counts = { messages: 0, first: 0, last: 0 };
  if (mode !== "alone") {
    bridge = start(["bridge", ...flags, "--port", "0", ...(process.env.BRIDGE_ARGS ?? "").split(" ").filter(Boolean)]);
    const port = await new Promise((resolve) => bridge.stdout.on("data", () => {
      const m = /ws:\/\/127\.0\.0\.1:(\d+)/.exec(bridge.output);
      if (m) resolve(Number(m[1]));
    }));
    if (mode === "client") {
      client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
      const channels = await new Promise((resolve) => client.on("advertise", resolve));
      for (const c of channels) {
        if (/(joint_state|joint_command|controller_status|plant_truth)$/.test(c.topic)) client.subscribe(c.id);
      }
      client.on("message", () => {
        const now = performance.now();
        if (counts.messages++ === 0) counts.first = now;
        counts.last = now;
      });
    }
  }
  // joint_state readers: the controller, and the bridge's reader while the client subscribes
  const readers = mode === "client" ? "2" : "1";
  const controller = start(["controller", ...flags, "--wait-for-readers", "1"]);
  const plant = start(["plant", ...flags, "--duration", simSeconds, "--wait-for-readers", readers]);
  await Promise.all([plant.exited, controller.exited]);
  const result = { mode, ...lockstepRate(plant.output) };
  if (client) {
    await new Promise((r) => setTimeout(r, 1000));  // the tail still in flight
    result.client_messages = counts.messages;
    result.client_rate = counts.messages / ((counts.last - counts.first) / 1000);
    client.close();
  }
  if (bridge) {
    bridge.kill("SIGTERM");
    await bridge.exited;
    const m = /stopped: (\d+) clients, (\d+) samples received, (\d+) messages sent, (\d+) dropped/.exec(bridge.output);
    if (m) Object.assign(result, { bridge_received: Number(m[2]), bridge_sent: Number(m[3]), bridge_dropped: Number(m[4]) });
  }
  return result;
}

const modes = ["alone", "bridge, no client", "client"];
const results = Object.fromEntries(modes.map((m) => [m, []]));
for (let i = 0; i < Number(repeat); i++) {
  for (const mode of modes) {
    const r = await run(mode);
    results[mode].push(r);
    console.log(JSON.stringify(r));
  }
}
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
for (const mode of modes) {
  const rs = results[mode];
  const line = { mode, median_lockstep_steps_per_s: Math.round(median(rs.map((r) => r.rate))) };
  if (mode === "client") {
    line.median_client_messages_per_s = Math.round(median(rs.map((r) => r.client_rate)));
    line.dropped = rs.map((r) => r.bridge_dropped);
    line.received_of_sent = rs.map((r) => `${r.client_messages}/${4 * (r.steps + 1)}`);
  }
  console.log("median " + JSON.stringify(line));
}
