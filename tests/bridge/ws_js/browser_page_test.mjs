// The live page adaptarm bridge serves, in a real browser: headless Chromium (Debian's) driven
// by playwright-core, against a running stack.
//
//   1. bridge (port 0: its WebSocket and the page's HTTP), controller; Chromium opens
//      http://127.0.0.1:PORT/, the page connects and lists the controller's parameters with units
//   2. K = -1 typed into the page is refused: the page shows the controller's reason, never
//      "accepted"; K = 30 30 is accepted at a step the page shows
//      lockstep: both before the plant runs (accepted at step 0);
//      realtime: while the arm runs (a later step), the round trip is the retune's
//   3. what the page's charts hold (q, q_d, e, τ, s per joint, by state seq) equals the
//      recording's joint_state and controller_status samples: lockstep (--reliable), every
//      recorded state; realtime (best-effort), those that reached the page and the recorder
//   4. a screenshot into WORK_DIR/live_page.png; figures: samples/s at the page, round trips
//
// Usage: node browser_page_test.mjs ADAPTARM RUN_FILE WORK_DIR DOMAIN DDS lockstep|realtime CHROMIUM
import { readFileSync } from "node:fs";
import path from "node:path";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { McapIndexedReader } from "@mcap/core";
import { chromium } from "playwright-core";
import { listeningPort, testRun, within } from "./harness.mjs";

const [adaptarm, runFile, workDir, domain, dds, mode, chromiumPath] = process.argv.slice(2);
if (!["lockstep", "realtime"].includes(mode) || !chromiumPath) {
  throw new Error("usage: node browser_page_test.mjs ADAPTARM RUN_FILE WORK_DIR DOMAIN DDS lockstep|realtime CHROMIUM");
}
const lockstep = mode === "lockstep";
const stackFlags = ["--domain", domain, "--partition", `browser_test_${process.pid}`, "--dds", dds, "--mode", mode,
  "--run", runFile, "--log-level", "info"];
const WAIT_MS = 120000;  // generous: every wait is on a condition, this only bounds a hang
const { check, start, finish } = testRun(adaptarm, workDir);

await finish(async () => {
  // ---- 1. bridge, controller, the page ------------------------------------------------------
  // lockstep: every state to the page (reliable readers, a queue that never drops). realtime: the
  // bridge's defaults, as a user runs it (best-effort; a page that falls behind loses the oldest).
  const bridge = start("bridge", ["bridge", ...stackFlags, "--port", "0",
    ...(lockstep ? ["--reliable", "--client-queue", "1000000"] : [])]);
  const port = await listeningPort(bridge);
  const controller = start("controller", ["controller", ...stackFlags, "--wait-for-readers", "2",
    "--wait-for-status-readers", "1"]);
  // A fresh profile per run; without the background-networking flags Chromium's own connections
  // (refused on a closed network) hold the page up.
  const browser = await chromium.launchPersistentContext(path.join(workDir, "chromium-profile"), {
    executablePath: chromiumPath,
    headless: true,
    viewport: { width: 1500, height: 900 },
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(WAIT_MS);
    page.on("console", (m) => console.log(`[page] ${m.text()}`));
    page.on("pageerror", (e) => console.log(`[page error] ${e.message}`));
    const response = await page.goto(`http://127.0.0.1:${port}/`);
    check(response.status() === 200, `the bridge serves the page (HTTP ${response.status()})`);
    await page.waitForSelector('input[data-param="controller.K"]');
    await page.waitForFunction(() => {
      const row = document.querySelector('input[data-param="controller.K"]').closest("tr");
      return row.querySelector(".units").textContent !== "";
    });
    const kRow = async () => page.evaluate(() => {
      const row = document.querySelector('input[data-param="controller.K"]').closest("tr");
      return { value: row.querySelector(".value").textContent, units: row.querySelector(".units").textContent };
    });
    const initial = await kRow();
    console.log(`page: controller.K = ${initial.value} ${initial.units}`);
    check(initial.units === "N·m·s/rad", "the parameter panel shows K's units (N·m·s/rad)");

    const setK = async (text, n) => {
      await page.fill('input[data-param="controller.K"]', text);
      await page.click('button[data-param="controller.K"]');
      await page.waitForFunction((count) => window.adaptarmPage.paramLog.length >= count, n);
      return page.evaluate((i) => window.adaptarmPage.paramLog[i], n - 1);
    };
    let recorder, plant;
    const startRun = () => {
      recorder = start("recorder", ["record", ...stackFlags, "-o", "run.mcap", "--compression", "none"]);
      // joint_state readers: controller, recorder, bridge (the page subscribed); plant_truth: recorder
      plant = start("plant", ["plant", ...stackFlags, "--duration", lockstep ? "2" : "600", "--wait-for-readers", "3",
        "--wait-for-truth-readers", "1"]);
    };
    if (!lockstep) {
      startRun();
      await page.waitForFunction(() => window.adaptarmPage.stats.jointStates > 0);  // the arm runs
    }

    // ---- 2. refused, then accepted --------------------------------------------------------
    const refused = await setK("-1", 1);
    const shownRefused = await page.textContent("#param-result");
    console.log(`page after K = -1: "${shownRefused}"`);
    check(refused.outcome === "refused" && /refused: K/.test(refused.text) && !/accepted/.test(shownRefused),
      "K = -1: the page shows the controller's refusal, not an acceptance");
    check((await kRow()).value === initial.value, "K = -1: the panel keeps the old value");

    if (lockstep) {
      // Sent before the run: the controller applies it at the first step.
      await page.fill('input[data-param="controller.K"]', "30 30");
      await page.click('button[data-param="controller.K"]');
      startRun();
      await page.waitForFunction(() => window.adaptarmPage.paramLog.length >= 2);
    } else {
      await setK("30 30", 2);
    }
    const accepted = await page.evaluate(() => window.adaptarmPage.paramLog[1]);
    const shownAccepted = await page.textContent("#param-result");
    console.log(`page after K = 30 30: "${shownAccepted}"`);
    const step = Number(/applied at step (\d+)/.exec(accepted.text)?.[1]);
    check(accepted.outcome === "accepted" && Number.isInteger(step) && (lockstep ? step === 0 : step > 0),
      `K = 30 30: accepted at step ${step} (${lockstep ? "the first" : "a running"} step)`);
    await page.waitForFunction(() => /\[30, 30\]/.test(document.querySelector('input[data-param="controller.K"]')
      .closest("tr").querySelector(".value").textContent));
    check(true, "the panel shows K = [30, 30]");

    // ---- 3. the run ends; the charts against the recording ---------------------------------
    if (!lockstep) {
      plant.kill("SIGTERM");
      await within(plant.exited, "the plant to stop", WAIT_MS);
      recorder.kill("SIGTERM");
    }
    const { code: recorderCode } = await within(recorder.exited, "the recorder to finish", WAIT_MS);
    check(recorderCode === 0, "recorder exits 0");
    if (lockstep) {
      const { code } = await within(plant.exited, "the plant to finish", WAIT_MS);
      check(code === 0, "plant exits 0");
    }
    const bytes = readFileSync(path.join(workDir, "run.mcap"));
    const mcap = await McapIndexedReader.Initialize({
      readable: { size: async () => BigInt(bytes.length), read: async (o, n) => bytes.subarray(Number(o), Number(o + n)) },
    });
    const readerOf = (topic) => {
      const channel = [...mcap.channelsById.values()].find((c) => c.topic === topic);
      const schema = mcap.schemasById.get(channel.schemaId);
      return new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data)));
    };
    const states = new Map(), statuses = new Map();
    const stateReader = readerOf("adaptarm/joint_state"), statusReader = readerOf("adaptarm/controller_status");
    for await (const m of mcap.readMessages({ topics: ["adaptarm/joint_state", "adaptarm/controller_status"] })) {
      const topic = mcap.channelsById.get(m.channelId).topic;
      if (topic === "adaptarm/joint_state") {
        const s = stateReader.readMessage(m.data);
        states.set(Number(s.seq), s);
      } else {
        const s = statusReader.readMessage(m.data);
        statuses.set(Number(s.state_seq), s);
      }
    }
    if (lockstep) {  // every recorded state reaches the page (reliable readers); wait for the last frames
      await page.waitForFunction((n) => window.adaptarmPage.stats.jointStates >= n, states.size);
    }
    const plotted = await page.evaluate(() => ({
      q: window.adaptarmPage.plotted("q"), e: window.adaptarmPage.plotted("e"),
      tau: window.adaptarmPage.plotted("tau"), s: window.adaptarmPage.plotted("s"), stats: window.adaptarmPage.stats,
    }));
    const dof = (plotted.q.data.length - 1) / 2;
    let compared = 0, differing = 0, notRecorded = 0, statusCompared = 0;
    const firstDiff = [];
    plotted.q.seq.forEach((seq, i) => {
      const rec = states.get(seq);
      if (!rec) {
        notRecorded++;
        return;
      }
      compared++;
      const status = statuses.get(seq);
      const t = Number(rec.stamp_ns) / 1e9;
      let same = plotted.q.data[0][i] === t;
      for (let j = 0; j < dof; j++) {
        same &&= plotted.q.data[1 + 2 * j][i] === rec.q[j] && plotted.tau.data[1 + j][i] === rec.tau[j];
        if (status && plotted.q.data[2 + 2 * j][i] !== null) {
          same &&= plotted.q.data[2 + 2 * j][i] === status.q_desired[j] && plotted.e.data[1 + j][i] === status.error[j] &&
                   plotted.s.data[1 + j][i] === status.s[j];
          if (j === 0) statusCompared++;
        }
      }
      if (!same) {
        differing++;
        if (firstDiff.length < 3) firstDiff.push(seq);
      }
    });
    console.log(`charts: ${plotted.q.seq.length} states plotted (${dof} joints), recording ${states.size} states / ` +
      `${statuses.size} statuses; compared ${compared} (${statusCompared} with q_d, e, s), ${differing} differing ` +
      `${JSON.stringify(firstDiff)}, ${notRecorded} not in the recording`);
    check(compared > 0, "the charts received states");
    check(differing === 0, "every plotted sample equals the recording (t, q, τ; q_d, e, s of the controller's status)");
    check(statusCompared > 0, "the charts hold the controller's q_d, e, s");
    if (lockstep) check(compared === states.size && notRecorded === 0, "lockstep: every recorded state is plotted");
    const seconds = (plotted.stats.lastAt - plotted.stats.firstAt) / 1000;
    console.log(`figures: ${plotted.stats.jointStates} joint_state samples at the page in ${seconds.toFixed(2)} s ` +
      `(${(plotted.stats.jointStates / seconds).toFixed(0)}/s), refusal round trip ${refused.ms.toFixed(1)} ms, ` +
      `retune round trip ${accepted.ms.toFixed(1)} ms${lockstep ? " (sent before the run: includes its start)" : ""}`);
    const events = await page.$$eval("#events li", (items) => items.map((li) => li.textContent));
    console.log(`events shown: ${events.length}: ${JSON.stringify(events.slice(0, 4))}`);
    if (lockstep) {  // realtime under load: deadline events can push these out of the newest 200
      check(events.some((e) => /refused: K/.test(e)) && events.some((e) => /param_changed/.test(e)),
        "the events list shows the refusal and the controller's param_changed");
    }
    await page.screenshot({ path: path.join(workDir, "live_page.png"), fullPage: true });
    console.log(`screenshot: ${path.join(workDir, "live_page.png")}`);
  } finally {
    await browser.close();
  }
  controller.kill("SIGTERM");
  await within(controller.exited, "the controller to stop", WAIT_MS);
  bridge.kill("SIGTERM");
  const { code } = await within(bridge.exited, "the bridge to stop", WAIT_MS);
  check(code === 0, "bridge stops cleanly on SIGTERM");
});
