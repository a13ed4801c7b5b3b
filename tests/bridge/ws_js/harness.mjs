// Shared by the ws_js tests: PASS/FAIL counting, the adaptarm children of a test (their output
// echoed with a [name] prefix), bounded waits and the bridge's listening port.
import { spawn } from "node:child_process";
import { mkdirSync, rmSync } from "node:fs";

// Rejects when `promise` has not settled within `ms`, naming `what`.
export function within(promise, what, ms = 60000) {
  let timer;
  return Promise.race([promise, new Promise((_, reject) => {
    timer = setTimeout(() => reject(new Error(`timed out waiting for ${what}`)), ms);
  })]).finally(() => clearTimeout(timer));
}

export const sameNumbers = (a, b) => JSON.stringify(Array.from(a ?? [])) === JSON.stringify(Array.from(b ?? []));

// One test run of `adaptarm` processes in a fresh `workDir`.
export function testRun(adaptarm, workDir) {
  let passed = 0;
  let failed = 0;
  const children = [];
  rmSync(workDir, { recursive: true, force: true });
  mkdirSync(workDir, { recursive: true });

  function check(condition, what) {
    if (condition) passed++; else failed++;
    console.log(`${condition ? "PASS" : "FAIL"} ${what}`);
  }
  // `adaptarm ARGS…` in workDir; child.output collects its stdout and stderr, child.exited
  // resolves with { code, signal }.
  function start(name, args) {
    const child = spawn(adaptarm, args, { cwd: workDir, stdio: ["ignore", "pipe", "pipe"] });
    child.output = "";
    child.exited = new Promise((resolve) => child.on("exit", (code, signal) => resolve({ code, signal })));
    for (const stream of [child.stdout, child.stderr]) {
      stream.on("data", (chunk) => {
        child.output += chunk;
        for (const line of String(chunk).split("\n")) if (line) console.log(`[${name}] ${line}`);
      });
    }
    children.push(child);
    return child;
  }
  // Runs `body` (an exception is one failure), kills what is still running, prints
  // "N passed, M failed" and exits 0 only if nothing failed.
  async function finish(body) {
    try {
      await body();
    } catch (e) {
      failed++;
      console.log(`FAIL ${e.message}`);
    } finally {
      for (const c of children) if (c.exitCode === null) c.kill("SIGKILL");
    }
    console.log(`${passed} passed, ${failed} failed`);
    process.exit(failed === 0 ? 0 : 1);
  }
  return { check, start, finish };
}

// The port of a `bridge --port 0` child, from its "ws://127.0.0.1:PORT" line.
export function listeningPort(bridge) {
  return within(new Promise((resolve) => bridge.stdout.on("data", () => {
    const m = /ws:\/\/127\.0\.0\.1:(\d+)/.exec(bridge.output);
    if (m) resolve(Number(m[1]));
  })), "the bridge's listening line");
}
