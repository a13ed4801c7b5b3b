// The bridge's assets capability (Foxglove WebSocket protocol fetchAsset), read by Foxglove's own
// client: the meshes a robot description names are served byte for byte, and each one it cannot
// serve is refused with a reason that names it.
//
//   A URDF (config/robots/three_link.urdf with a visual per link) written into WORK_DIR names
//     meshes/link1.stl   relative to the URDF, on disk (every byte value, so nothing is text-decoded)
//     file:///…/big.stl  absolute, on disk, 300 kB (more than one 64 kB WebSocket frame)
//     meshes/gone.stl    relative, not on disk
//     package://…        a ROS package path, which adaptarm cannot resolve
//   `adaptarm bridge --run` of a run file with that robot, alone (no stack needed: the description
//   is the run's robot file); each fetchAsset answer is matched to its request id.
//
// Usage: node assets_test.mjs ADAPTARM CONFIG_DIR WORK_DIR DOMAIN DDS
import { randomBytes } from "node:crypto";
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import path from "node:path";
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import { listeningPort, testRun, within } from "./harness.mjs";

const { FoxgloveClient } = wsProtocol;
const [adaptarm, configDir, workDir, domain, dds] = process.argv.slice(2);
const threeLinkUrdf = path.join(configDir, "robots", "three_link.urdf");
const { check, start, finish } = testRun(adaptarm, workDir);

await finish(async () => {
  // ---- the robot: three_link.urdf with a mesh visual on each link --------------------------
  mkdirSync(path.join(workDir, "meshes"));
  const relative = Buffer.from(Array.from({ length: 4096 }, (_, i) => i % 256));
  writeFileSync(path.join(workDir, "meshes", "link1.stl"), relative);
  const bigPath = path.join(workDir, "big.stl");
  const big = randomBytes(300 * 1024);
  writeFileSync(bigPath, big);
  const uris = {
    relative: "meshes/link1.stl",
    absolute: `file://${bigPath}`,
    missing: "meshes/gone.stl",
    package: "package://three_link_description/meshes/link3.stl",
  };
  const visual = (uri) => `<visual><geometry><mesh filename="${uri}"/></geometry></visual>`;
  let urdf = readFileSync(threeLinkUrdf, "utf8");
  const links = { link1: uris.relative, link2: uris.absolute, link3: uris.missing, tool: uris.package };
  for (const [link, uri] of Object.entries(links)) {
    const withBody = new RegExp(`(<link name="${link}">)`);
    const empty = new RegExp(`<link name="${link}"\\s*/>`);
    if (withBody.test(urdf)) urdf = urdf.replace(withBody, `$1\n    ${visual(uri)}`);
    else if (empty.test(urdf)) urdf = urdf.replace(empty, `<link name="${link}">${visual(uri)}</link>`);
    else throw new Error(`${threeLinkUrdf}: no link ${link} to give a mesh`);
  }
  writeFileSync(path.join(workDir, "arm.urdf"), urdf);
  const robot = readFileSync(path.join(configDir, "robots", "three_link.yaml"), "utf8");
  check(robot.includes("file: three_link.urdf"), "three_link.yaml names three_link.urdf");
  writeFileSync(path.join(workDir, "robot.yaml"), robot.replace("file: three_link.urdf", "file: arm.urdf"));
  writeFileSync(path.join(workDir, "run.yaml"), `robot: robot.yaml\ncontroller: ${configDir}/controllers/rbf_smc.yaml\n` +
    `scenario: ${configDir}/scenarios/three_link_nominal.yaml\n`);

  // ---- the bridge and Foxglove's client ----------------------------------------------------
  const bridge = start("bridge", ["bridge", "--run", path.join(workDir, "run.yaml"), "--domain", domain,
    "--partition", `assets_test_${process.pid}`, "--dds", dds, "--port", "0", "--log-level", "info"]);
  const port = await listeningPort(bridge);
  const client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const info = await within(new Promise((resolve) => client.on("serverInfo", resolve)), "serverInfo");
  check(info.capabilities.includes("assets"), "serverInfo offers the assets capability");

  const responses = new Map();
  const waiting = new Map();
  client.on("fetchAssetResponse", (r) => {
    responses.set(r.requestId, r);
    waiting.get(r.requestId)?.(r);
  });
  const fetchAsset = (uri, id) => {
    const answered = new Promise((resolve) => waiting.set(id, resolve));
    client.fetchAsset(uri, id);
    return within(answered, `the fetchAsset response to ${uri}`);
  };
  const bytesOf = (r) => (r.data ? Buffer.from(r.data.buffer, r.data.byteOffset, r.data.byteLength) : Buffer.alloc(0));

  for (const [id, uri, want] of [[1, uris.relative, relative], [2, uris.absolute, big]]) {
    const r = await fetchAsset(uri, id);
    const got = bytesOf(r);
    console.log(`fetchAsset ${uri} -> status ${r.status}, ${got.length} bytes${r.error ? `: ${r.error}` : ""}`);
    check(r.requestId === id && r.status === 0, `${uri}: served (status 0, request id ${id})`);
    check(got.length === want.length && Buffer.compare(got, want) === 0, `${uri}: the bytes are the file's (${want.length})`);
  }
  const escaped = (text) => text.replace(/[.*+?^${}()|[\]\\]/g, "\\$&");
  const refusals = [
    [3, uris.missing, new RegExp(`^${escaped(uris.missing)}: cannot read ${escaped(path.join(workDir, uris.missing))}$`)],
    [4, uris.package, /^package:\/\/three_link_description\/meshes\/link3\.stl: package:\/\/ needs a ROS package path/],
    [5, "meshes/../../etc/passwd", /^meshes\/\.\.\/\.\.\/etc\/passwd: not a mesh of the robot description/],
  ];
  for (const [id, uri, reason] of refusals) {
    const r = await fetchAsset(uri, id);
    console.log(`fetchAsset ${uri} -> status ${r.status}: ${r.error}`);
    check(r.requestId === id && r.status === 1 && bytesOf(r).length === 0, `${uri}: refused (status 1, no data)`);
    check(reason.test(r.error ?? ""), `${uri}: the refusal names the asset and why (${reason})`);
  }
  check(responses.size === 5, `one answer per request (${responses.size} of 5)`);
  check(/fetchAsset meshes\/gone\.stl: cannot read/.test(bridge.output), "the bridge logs the asset it cannot serve");

  client.close();
  bridge.kill("SIGTERM");
  const { code } = await within(bridge.exited, "the bridge to stop");
  check(code === 0, "the bridge exits 0 on SIGTERM");
});
