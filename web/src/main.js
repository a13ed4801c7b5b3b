// The live page adaptarm bridge serves: a Foxglove WebSocket protocol client (Foxglove's own
// @foxglove/ws-protocol), the advertised omgidl schemas decoded with Foxglove's OMG IDL
// deserializer, uPlot charts of q vs q_d, e, τ and s per joint, the events, and a parameter panel
// that retunes through the protocol's parameters capability (the targets validate; a refusal is
// shown with its reason). window.adaptarmPage exposes what the charts hold (tests/bridge).
import { FoxgloveClient } from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import "./page.css";

// The charts show the newest states: 10 s at 1 kHz. Beyond it the oldest quarter goes, so a long
// realtime run costs the page the same per redraw as a short one and it keeps up with the stream.
const MAX_ROWS = 10000;
const REDRAW_MS = 250;
const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"];
const $ = (id) => document.getElementById(id);

// One row per joint_state (by seq); the controller's status for that state fills q_d, e, s.
const rows = { seq: [], t: [], q: [], tau: [], qd: [], e: [], s: [] };
const rowOfSeq = new Map();
const statusBeforeState = new Map();  // state_seq -> status that arrived first
let dof = 0;
const stats = { jointStates: 0, statuses: 0, events: 0, firstAt: undefined, lastAt: undefined };
const charts = {};
const paramLog = [];  // every set: { name, value, outcome, text, ms }
let dirty = false;

function perJoint(n) { return Array.from({ length: n }, () => []); }
function resetRows(n) {
  dof = n;
  for (const k of ["seq", "t"]) rows[k] = [];
  for (const k of ["q", "tau", "qd", "e", "s"]) rows[k] = perJoint(n);
  rowOfSeq.clear();
  makeCharts();
}
function dropOldest() {
  const quarter = Math.floor(rows.seq.length / 4);
  for (const seq of rows.seq.slice(0, quarter)) rowOfSeq.delete(seq);
  rows.seq.splice(0, quarter);
  rows.t.splice(0, quarter);
  for (const k of ["q", "tau", "qd", "e", "s"]) for (const col of rows[k]) col.splice(0, quarter);
  rowOfSeq.forEach((i, seq) => rowOfSeq.set(seq, i - quarter));
}

function fillStatus(i, st) {
  for (let j = 0; j < dof; j++) {
    rows.qd[j][i] = st.q_desired[j];
    rows.e[j][i] = st.error[j];
    rows.s[j][i] = st.s[j];
  }
}
function onJointState(m) {
  const n = m.q.length;
  if (n !== dof) resetRows(n);
  if (rows.seq.length >= MAX_ROWS) dropOldest();
  const seq = Number(m.seq);
  if (rowOfSeq.has(seq)) return;  // a lockstep re-send of a state already plotted
  const i = rows.seq.length;
  rows.seq.push(seq);
  rows.t.push(Number(m.stamp_ns) / 1e9);
  for (let j = 0; j < n; j++) {
    rows.q[j].push(m.q[j]);
    rows.tau[j].push(m.tau[j]);
    rows.qd[j].push(null);
    rows.e[j].push(null);
    rows.s[j].push(null);
  }
  rowOfSeq.set(seq, i);
  const early = statusBeforeState.get(seq);
  if (early) {
    fillStatus(i, early);
    statusBeforeState.delete(seq);
  }
  stats.jointStates++;
  dirty = true;
}
function onStatus(m) {
  stats.statuses++;
  const i = rowOfSeq.get(Number(m.state_seq));
  if (i === undefined) {
    if (statusBeforeState.size < 10000) statusBeforeState.set(Number(m.state_seq), m);
    return;
  }
  if (m.q_desired.length >= dof && m.error.length >= dof && m.s.length >= dof) fillStatus(i, m);
  dirty = true;
}

// ---- charts -------------------------------------------------------------------------------
const CHARTS = [
  { key: "q", title: "q vs q_d [rad]", columns: () => [rows.q, rows.qd], names: ["q", "q_d"] },
  { key: "e", title: "tracking error e [rad]", columns: () => [rows.e], names: ["e"] },
  { key: "tau", title: "torque τ [N·m]", columns: () => [rows.tau], names: ["τ"] },
  { key: "s", title: "sliding variable s", columns: () => [rows.s], names: ["s"] },
];
function chartData(def) {
  const data = [rows.t];
  const groups = def.columns();
  for (let j = 0; j < dof; j++) for (const g of groups) data.push(g[j]);
  return data;
}
function makeCharts() {
  const host = $("plots");
  host.replaceChildren();
  for (const def of CHARTS) {
    const box = document.createElement("div");
    box.className = "plot";
    box.dataset.chart = def.key;
    const h = document.createElement("h3");
    h.textContent = def.title;
    box.append(h);
    host.append(box);
    const series = [{ label: "t [s]" }];
    for (let j = 0; j < dof; j++) {
      def.names.forEach((name, g) => series.push({
        label: `${name}${j + 1}`, stroke: COLORS[j % COLORS.length], width: 1.5, dash: g === 1 ? [6, 4] : undefined,
        spanGaps: false,
      }));
    }
    charts[def.key] = new uPlot({ width: 520, height: 230, series, scales: { x: { time: false } },
      legend: { live: false } }, chartData(def), box);
  }
}
function redraw() {
  if (!dirty) return;
  dirty = false;
  for (const def of CHARTS) charts[def.key]?.setData(chartData(def));
  $("counts").textContent = `${stats.jointStates} states, ${stats.statuses} statuses, ${stats.events} events`;
}
setInterval(redraw, REDRAW_MS);

// ---- events -------------------------------------------------------------------------------
let eventKinds = [];
const MAX_EVENTS = 200;  // the newest; a realtime run under load can miss deadlines by the thousand
function addEventLine(text) {
  const list = $("events");
  const li = document.createElement("li");
  li.textContent = text;
  list.append(li);
  while (list.childElementCount > MAX_EVENTS) list.firstElementChild.remove();
}
function onEvent(m) {
  stats.events++;
  const kind = eventKinds[m.kind] ?? String(m.kind);
  addEventLine(`t=${(Number(m.stamp_ns) / 1e9).toFixed(3)} s ${m.source}: ${kind.replace(/^EVENT_/, "").toLowerCase()}` +
    (m.joint >= 0 ? ` joint ${m.joint + 1}` : "") + (m.detail ? ` — ${m.detail}` : ""));
}

// ---- parameters ---------------------------------------------------------------------------
const parameters = new Map();  // name -> { value, units, row }
let units = new Map();
let pendingSet;  // { id, name, value, t0, refusal }
let nextSetId = 1;
const format = (v) => (Array.isArray(v) ? `[${v.join(", ")}]` : String(v));

async function loadUnits() {
  const response = await fetch("parameters.json", { cache: "no-store" });
  if (!response.ok) return;
  units = new Map((await response.json()).map((p) => [p.name, p.units]));
  for (const [name, p] of parameters) p.row.querySelector(".units").textContent = units.get(name) ?? "";
}
function showParameters(list, client) {
  let added = false;
  for (const p of list) {
    let entry = parameters.get(p.name);
    if (!entry) {
      const row = document.createElement("tr");
      row.innerHTML = "<td class=name></td><td class=value></td><td class=units></td>" +
        "<td><input></td><td><button>set</button></td>";
      row.querySelector(".name").textContent = p.name;
      row.querySelector("input").dataset.param = p.name;
      row.querySelector("button").dataset.param = p.name;
      row.querySelector("button").addEventListener("click", () => setParameter(client, p.name, row.querySelector("input").value));
      $("parameters").tBodies[0].append(row);
      entry = { row };
      parameters.set(p.name, entry);
      added = true;
    }
    entry.value = p.value;
    entry.row.querySelector(".value").textContent = format(p.value);
    entry.row.querySelector(".units").textContent = units.get(p.name) ?? "";
  }
  if (added) {
    client.subscribeParameterUpdates([...parameters.keys()]);
    loadUnits();
  }
}
function showResult(outcome, text) {
  const p = $("param-result");
  p.className = outcome;
  p.textContent = text;
}
function setParameter(client, name, text) {
  const numbers = text.trim().split(/[\s,]+/).filter(Boolean).map(Number);
  if (numbers.length === 0 || numbers.some((x) => Number.isNaN(x))) {
    showResult("refused", `refused: ${name}: '${text}' is not a list of numbers`);
    return;
  }
  const id = `set-${nextSetId++}`;
  const value = numbers.length === 1 ? numbers[0] : numbers;
  pendingSet = { id, name, value, t0: performance.now(), refusal: undefined, accepted: undefined };
  showResult("pending", `${name} = ${format(value)} sent…`);
  client.setParameters([{ name, value }], id);
}
function finishSet(reply) {
  const set = pendingSet;
  pendingSet = undefined;
  const ms = performance.now() - set.t0;
  const now = reply.parameters.find((p) => p.name === set.name)?.value;
  // Accepted only when the target said so (the bridge's "accepted: … applied at step N"); an
  // error status (the target's refusal, no answer) or neither leaves the value as the reply has it.
  let outcome, text;
  if (set.refusal) {
    outcome = "refused";
    text = `${set.refusal} — ${set.name} stays ${format(now)}`;
  } else if (set.accepted) {
    outcome = "accepted";
    text = set.accepted;
  } else {
    outcome = "unanswered";
    text = `${set.name}: no answer from its target — it stays ${format(now)}`;
  }
  paramLog.push({ name: set.name, value: set.value, outcome, text, ms, now });
  showResult(outcome, `${text} (${ms.toFixed(0)} ms)`);
}

// ---- connection ---------------------------------------------------------------------------
function connect() {
  const url = `ws://${location.host}`;
  const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const readers = new Map();  // subscription id -> { reader, handle }
  client.on("open", () => { $("connection").textContent = `connected to ${url}`; });
  client.on("close", () => { $("connection").textContent = "disconnected"; });
  client.on("error", () => { $("connection").textContent = `cannot reach ${url}`; });
  client.on("serverInfo", (info) => {
    $("connection").textContent = `${info.name}: ${info.metadata?.mode ?? ""} ${info.metadata?.dds ?? ""}, domain ${info.metadata?.domain ?? "?"}`;
    client.getParameters([], "initial");
  });
  const handlers = { joint_state: onJointState, controller_status: onStatus, event: onEvent };
  client.on("advertise", (channels) => {
    for (const ch of channels) {
      const suffix = ch.topic.split("/").pop();
      const handle = handlers[suffix];
      if (!handle || ch.schemaEncoding !== "omgidl" || ch.encoding !== "cdr") continue;
      const definitions = parseIDL(ch.schema);
      if (suffix === "event") {
        eventKinds = definitions.find((d) => d.name.endsWith("::EventKind"))?.definitions.map((c) => c.name) ?? [];
      }
      readers.set(client.subscribe(ch.id), { reader: new MessageReader(ch.schemaName, definitions), handle });
    }
  });
  client.on("message", ({ subscriptionId, data }) => {
    const r = readers.get(subscriptionId);
    if (!r) return;
    const now = performance.now();
    stats.firstAt ??= now;
    stats.lastAt = now;
    r.handle(r.reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength)));
  });
  client.on("parameterValues", (reply) => {
    showParameters(reply.parameters, client);
    if (pendingSet && reply.id === pendingSet.id) finishSet(reply);
  });
  client.on("status", (s) => {
    if (pendingSet && s.level === 2) pendingSet.refusal = s.message;
    else if (pendingSet && s.level === 0 && s.message.startsWith("accepted:")) pendingSet.accepted = s.message;
    addEventLine(`bridge: ${s.message}`);
  });
}

resetRows(0);
connect();

window.adaptarmPage = {
  rows, stats, paramLog,
  // What each chart holds now: its x (t) and one column per series, with the rows' seq.
  plotted(key) {
    redraw();
    return { seq: rows.seq, data: charts[key].data.map((col) => Array.from(col)), series: charts[key].series.map((s) => s.label) };
  },
};
