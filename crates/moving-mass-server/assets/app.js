// The moving-mass page: a scenario (JSON with the TOML file's sections), sliders and a form
// that edit it, and plots of what the server's library computes for it. No numbers are
// computed here except for display (unit prefixes, significant figures).
"use strict";

const $ = (id) => document.getElementById(id);

const state = {
  scenario: null, // the current scenario (JSON, the TOML file's structure)
  current: null, // the last simulation: {summary, timeseries, scenario, scenario_toml}
  modal: null, // the last frequency table of the current scenario
  sweep: null, // the last residual-vs-t_d sweep {td, rms}
  pinned: null, // {sim, modal, label}
  base: null, // the example's own values: the slider ranges
  plots: {},
  updates: 0,
  busy: false,
  again: false,
  timer: null,
  slowTimer: null,
  slowSeq: 0,
  slowAbort: null, // aborts the frequency table and sweep requests of an older design
};

// ---------- numbers for display ----------

function sig(x, n = 4) {
  if (x === null || x === undefined) return "–";
  if (!Number.isFinite(x)) return String(x);
  if (x === 0) return "0";
  const e = Math.floor(Math.log10(Math.abs(x)));
  if (e < -4 || e >= 6) return x.toExponential(n - 1).replace("e+", "e");
  return x.toFixed(Math.max(0, n - 1 - e));
}

const PREFIXES = [
  { symbol: "", scale: 1 },
  { symbol: "m", scale: 1e3 },
  { symbol: "µ", scale: 1e6 },
  { symbol: "n", scale: 1e9 },
];

function prefixFor(magnitude) {
  const m = Math.abs(magnitude);
  if (!(Number.isFinite(m) && m > 0)) return PREFIXES[0];
  return PREFIXES.find((p) => m * p.scale >= 1 - 1e-12) || PREFIXES[3];
}

function length(x) {
  if (x === null || x === undefined) return "–";
  const p = prefixFor(x);
  return `${sig(x * p.scale)} ${p.symbol}m`;
}

const accel = (x) => (x === null || x === undefined ? "–" : `${sig(x)} m/s²`);

// ---------- the API ----------

class ApiError extends Error {
  constructor(status, body) {
    super(body && body.message ? body.message : `HTTP ${status}`);
    this.status = status;
    this.field = body ? body.field : null;
    this.line = body ? body.line : null;
  }
}

async function api(method, path, body, signal) {
  const init = { method, headers: {}, signal };
  if (body !== undefined) {
    init.headers["content-type"] = "application/json";
    init.body = JSON.stringify(body);
  }
  const res = await fetch(path, init);
  const text = await res.text();
  let json = null;
  try {
    json = JSON.parse(text);
  } catch (_) {
    json = { field: null, message: text };
  }
  if (!res.ok) throw new ApiError(res.status, json);
  return json;
}

function showError(e) {
  const box = $("error");
  document.querySelectorAll(".invalid").forEach((el) => el.classList.remove("invalid"));
  if (!e) {
    box.hidden = true;
    box.textContent = "";
    return;
  }
  box.hidden = false;
  const where = e.field ? `${e.field}${e.line ? ` (line ${e.line})` : ""}: ` : "";
  box.textContent = where + e.message;
  const input = e.field && document.querySelector(`[data-key="${e.field}"]`);
  if (input) input.classList.add("invalid");
}

// ---------- scenario keys ----------

function getKey(path) {
  const [section, key] = path.split(".");
  const s = state.scenario[section];
  return s ? s[key] : undefined;
}

function setKey(path, value) {
  const [section, key] = path.split(".");
  if (!state.scenario[section]) state.scenario[section] = {};
  if (value === undefined || value === "" || value === null) delete state.scenario[section][key];
  else state.scenario[section][key] = value;
}

const kind = () => getKey("profile.kind");
const usesAccel = () => ["trapezoidal", "s-curve", "shaped"].includes(kind());
const usesJerk = () =>
  kind() === "s-curve" || (kind() === "shaped" && getKey("profile.base") === "s-curve");
const nodal = () => getKey("solver.scheme") === "nodal";

// Changing the kind keeps t_m, t_r, t_a and t_d where the new kind uses them.
function setKind(k) {
  const p = state.scenario.profile;
  const keep = { kind: k, move_time: p.move_time, residual_time: p.residual_time };
  if (p.residual_step !== undefined) keep.residual_step = p.residual_step;
  const tm = p.move_time;
  if (["trapezoidal", "s-curve", "shaped"].includes(k)) {
    keep.accel_time = p.accel_time || tm / 5;
    keep.decel_time = p.decel_time || tm / 5;
  }
  if (k === "s-curve") keep.jerk_time = Math.min(keep.accel_time, keep.decel_time) / 4;
  if (k === "shaped") keep.shaper = "zv";
  state.scenario.profile = keep;
}

// ---------- sliders and form ----------

function sliderDefs() {
  const b = state.base;
  const L = getKey("beam.length");
  const h = L / getKey("beam.elements");
  const defs = [{ key: "profile.move_time", label: "t_m (s)", min: b.tm / 4, max: b.tm * 2, step: b.tm / 400 }];
  if (usesAccel()) {
    defs.push({ key: "profile.accel_time", label: "t_a (s)", min: 0, max: b.tm, step: b.tm / 600 });
    defs.push({ key: "profile.decel_time", label: "t_d (s)", min: 0, max: b.tm, step: b.tm / 600 });
  }
  if (usesJerk()) defs.push({ key: "profile.jerk_time", label: "t_j (s)", min: b.tm / 2000, max: b.tm / 2, step: b.tm / 2000 });
  defs.push({ key: "load.mass", label: "mass (kg)", min: 0, max: b.mass > 0 ? 3 * b.mass : 100, step: b.mass > 0 ? b.mass / 100 : 1 });
  if (kind() !== "table") defs.push({ key: "load.stop", label: "stop (m)", min: nodal() ? h : 0, max: L, step: nodal() ? h : L / 400 });
  return defs;
}

// Keeps the profile's times consistent while a slider moves, so the sliders never send a
// scenario that the library must refuse (t_a + t_d ≤ t_m, t_j ≤ min(t_a, t_d)/2, stop ≠ start).
function clampProfile(moved) {
  const p = state.scenario.profile;
  if (usesAccel()) {
    const room = p.move_time;
    if (p.accel_time + p.decel_time > room) {
      if (moved === "profile.accel_time") p.accel_time = room - p.decel_time;
      else if (moved === "profile.decel_time") p.decel_time = room - p.accel_time;
      else {
        const k = room / (p.accel_time + p.decel_time);
        p.accel_time *= k;
        p.decel_time *= k;
      }
    }
    if (usesJerk()) {
      const most = Math.min(p.accel_time, p.decel_time) / 2;
      if (moved === "profile.jerk_time" && p.jerk_time > most) p.jerk_time = most;
      else if (p.jerk_time > most) p.jerk_time = most;
    }
  }
  const l = state.scenario.load;
  const start = l.start === undefined ? 0 : l.start;
  if (l.stop !== undefined && Math.abs(l.stop - start) < 1e-12) {
    const L = getKey("beam.length");
    l.stop = start + L / getKey("beam.elements");
  }
}

function buildSliders() {
  const box = $("sliders");
  box.replaceChildren();
  for (const d of sliderDefs()) {
    const row = document.createElement("div");
    row.className = "slider";
    const id = `slider-${d.key.replace(".", "-")}`;
    const label = document.createElement("label");
    label.htmlFor = id;
    label.textContent = d.label;
    const input = document.createElement("input");
    input.type = "range";
    input.id = id;
    input.dataset.key = d.key;
    input.min = d.min;
    input.max = d.max;
    input.step = d.step;
    const value = getKey(d.key);
    input.value = value === undefined ? d.min : value;
    const out = document.createElement("output");
    out.htmlFor = id;
    out.textContent = sig(Number(input.value));
    input.addEventListener("input", () => {
      setKey(d.key, Number(input.value));
      clampProfile(d.key);
      syncControls();
      schedule();
    });
    row.append(label, input, out);
    box.append(row);
  }
}

const FORM = [
  { key: "beam.length", label: "beam.length (m)", type: "number" },
  { key: "beam.elements", label: "beam.elements", type: "number", integer: true },
  { key: "load.start", label: "load.start (m)", type: "number" },
  { key: "profile.kind", label: "profile.kind", type: "select", options: ["trapezoidal", "s-curve", "cycloidal", "shaped"] },
  { key: "profile.shaper", label: "profile.shaper", type: "select", options: ["zv", "zvd", "ei"], when: () => kind() === "shaped" },
  { key: "profile.residual_time", label: "profile.residual_time (s)", type: "number" },
  { key: "solver.scheme", label: "solver.scheme", type: "select", options: ["continuous", "nodal"] },
  { key: "damping.mass_coefficient", label: "damping η (1/s)", type: "number" },
  { key: "damping.stiffness_coefficient", label: "damping β (s)", type: "number" },
  { key: "output.sensor", label: "output.sensor", type: "text" },
];

function buildForm() {
  const box = $("form");
  box.replaceChildren();
  for (const f of FORM) {
    if (f.when && !f.when()) continue;
    const label = document.createElement("label");
    label.textContent = f.label;
    let input;
    if (f.type === "select") {
      input = document.createElement("select");
      const opts = f.options.slice();
      const v = getKey(f.key);
      if (v !== undefined && !opts.includes(v)) opts.push(v);
      for (const o of opts) input.append(new Option(o, o));
      input.value = v === undefined ? opts[0] : v;
    } else {
      input = document.createElement("input");
      input.type = f.type;
      if (f.type === "number") input.step = "any";
      const v = getKey(f.key);
      input.value = v === undefined ? "" : v;
    }
    input.dataset.key = f.key;
    input.id = `form-${f.key.replace(".", "-")}`;
    label.htmlFor = input.id;
    input.addEventListener("change", () => {
      let v = input.value;
      if (f.type === "number") v = v === "" ? undefined : f.integer ? parseInt(v, 10) : Number(v);
      if (f.key === "output.sensor" && v !== "mid" && v !== "stop" && v !== "" && Number.isFinite(Number(v))) v = Number(v);
      if (f.key === "profile.kind") setKind(v);
      else setKey(f.key, v);
      if (f.key === "solver.scheme") {
        // The keys of one scheme are refused by the other.
        if (v === "nodal") delete state.scenario.solver.time_step;
        else delete state.scenario.profile.residual_step;
      }
      rebuild();
      schedule(0);
    });
    box.append(label, input);
  }
}

function syncControls() {
  for (const input of document.querySelectorAll("#sliders input")) {
    const v = getKey(input.dataset.key);
    if (v !== undefined && Number(input.value) !== v) input.value = v;
    input.nextElementSibling.textContent = sig(v === undefined ? Number(input.value) : v);
  }
}

function rebuild() {
  buildSliders();
  buildForm();
}

// ---------- updating ----------

// Debounced, with at most one request in flight: the latest values always win.
function schedule(delay = 15) {
  clearTimeout(state.timer);
  state.timer = setTimeout(update, delay);
}

async function update() {
  if (state.busy) {
    state.again = true;
    return;
  }
  state.busy = true;
  if (state.slowAbort) state.slowAbort.abort();
  clearTimeout(state.slowTimer);
  const t0 = performance.now();
  try {
    const sim = await api("POST", "/api/simulate", state.scenario);
    const t1 = performance.now();
    state.current = sim;
    showError(null);
    drawTimePlots();
    drawSummary();
    updateDownloads();
    if (document.activeElement !== $("toml")) $("toml").value = sim.scenario_toml;
    const ms = performance.now() - t0;
    state.updates += 1;
    document.body.dataset.updates = String(state.updates);
    document.body.dataset.lastMs = ms.toFixed(1);
    document.body.dataset.fetchMs = (t1 - t0).toFixed(1);
    $("status").textContent = `${sim.summary.steps} steps: ${ms.toFixed(0)} ms from request to plots`;
    scheduleSlow();
  } catch (e) {
    showError(e);
    $("status").textContent = "the last change was refused (see the message)";
  } finally {
    state.busy = false;
    if (state.again) {
      state.again = false;
      schedule(0);
    }
  }
}

// The frequency table and the residual sweep: slower, so they follow once the sliders rest
// (300 ms without a change), and a slider that moves again aborts them.
function scheduleSlow() {
  clearTimeout(state.slowTimer);
  state.slowTimer = setTimeout(updateSlow, 300);
}

async function updateSlow() {
  const seq = ++state.slowSeq;
  const abort = new AbortController();
  state.slowAbort = abort;
  const scenario = JSON.parse(JSON.stringify(state.scenario));
  const s = state.current.summary;
  try {
    const modal = await api("POST", "/api/modal", { scenario, positions: 21, modes: 1 }, abort.signal);
    if (seq !== state.slowSeq) return;
    state.modal = modal;
    drawFrequency();
    if (usesAccel() && s.t1_stop_s) {
      const p = scenario.profile;
      const t1 = s.t1_stop_s;
      let lo = Math.max(0, p.decel_time - t1);
      const hi = Math.min(p.move_time - p.accel_time, p.decel_time + t1);
      if (usesJerk()) lo = Math.max(lo, 2 * p.jerk_time);
      const n = 13;
      const values = [];
      for (let i = 0; i < n; i++) values.push(lo + ((hi - lo) * i) / (n - 1));
      const sweep = await api("POST", "/api/sweep", {
        scenario,
        vary: [{ key: "profile.decel_time", values }],
      }, abort.signal);
      if (seq !== state.slowSeq) return;
      state.sweep = {
        td: sweep.columns["profile.decel_time"],
        rms: sweep.columns.rms_residual_dynamic_deflection_m,
        at: p.decel_time,
      };
    } else {
      state.sweep = null;
    }
    drawResidual();
    document.body.dataset.slowUpdates = String(seq);
  } catch (e) {
    if (seq === state.slowSeq && e.name !== "AbortError") showError(e);
  }
}

// ---------- plots ----------

const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"];

function markerPlugin() {
  return {
    hooks: {
      draw: [
        (u) => {
          const ctx = u.ctx;
          for (const m of u.markers || []) {
            const x = u.valToPos(m.x, "x", true);
            if (!Number.isFinite(x)) continue;
            ctx.save();
            ctx.strokeStyle = m.color || "#888";
            ctx.setLineDash([4, 4]);
            ctx.lineWidth = 1.5 * devicePixelRatio;
            ctx.beginPath();
            ctx.moveTo(x, u.bbox.top);
            ctx.lineTo(x, u.bbox.top + u.bbox.height);
            ctx.stroke();
            ctx.fillStyle = m.color || "#555";
            ctx.font = `${11 * devicePixelRatio}px sans-serif`;
            ctx.fillText(m.label, x + 4 * devicePixelRatio, u.bbox.top + 12 * devicePixelRatio);
            ctx.restore();
          }
        },
      ],
    },
  };
}

// Draws (or redraws) plot `id` with x/y data sets: each set is {x, ys: [...]}, overlaid by
// uPlot.join; `series` names and styles each y in order.
function plot(id, title, xLabel, yLabel, sets, series, markers) {
  const el = $(id);
  const data = sets.length === 1 ? [sets[0].x, ...sets[0].ys] : uPlot.join(sets.map((s) => [s.x, ...s.ys]));
  const shape = series.map((s) => s.label).join("|") + "|" + title + yLabel;
  let u = state.plots[id];
  if (u && u.shape === shape) {
    u.markers = markers;
    u.setData(data);
    return;
  }
  if (u) u.destroy();
  const opts = {
    title,
    width: Math.max(300, el.clientWidth),
    height: 240,
    scales: { x: { time: false } },
    axes: [{ label: xLabel }, { label: yLabel, size: 70 }],
    series: [{ label: xLabel }, ...series.map((s) => ({ spanGaps: true, width: 1.5, ...s }))],
    plugins: [markerPlugin()],
    legend: { live: false },
  };
  u = new uPlot(opts, data, el);
  // No redraw here: uPlot draws once the constructor's deferred commit runs, and a redraw
  // before that leaves the x scale unset. The markers are read by the draw hook then.
  u.shape = shape;
  u.markers = markers;
  state.plots[id] = u;
}

const scaled = (a, k) => a.map((v) => v * k);

function maxAbs(...arrays) {
  let m = 0;
  for (const a of arrays) for (const v of a) if (Number.isFinite(v)) m = Math.max(m, Math.abs(v));
  return m;
}

function timeMarkers(sim, pinnedSim) {
  const m = [{ x: sim.summary.move_time_s, label: "t_m", color: "#1f3b5a" }];
  if (pinnedSim && pinnedSim.summary.move_time_s !== sim.summary.move_time_s)
    m.push({ x: pinnedSim.summary.move_time_s, label: "t_m (pinned)", color: "#999" });
  return m;
}

function drawTimePlots() {
  const cur = state.current.timeseries;
  const pin = state.pinned ? state.pinned.sim.timeseries : null;
  const sets = (cols, k) => {
    const out = [{ x: cur.time_s, ys: cols.map((c) => scaled(cur[c], k)) }];
    if (pin) out.push({ x: pin.time_s, ys: cols.map((c) => scaled(pin[c], k)) });
    return out;
  };
  const styles = (labels) => {
    const s = labels.map((l, i) => ({ label: l, stroke: COLORS[i] }));
    if (pin) labels.forEach((l, i) => s.push({ label: `${l} (pinned)`, stroke: COLORS[i], dash: [6, 4], alpha: 0.6 }));
    return s;
  };
  const markers = timeMarkers(state.current, state.pinned && state.pinned.sim);
  const x = state.current.summary.sensor_position_m;
  const p1 = prefixFor(maxAbs(cur.deflection_m, cur.static_deflection_m));
  plot("plot-deflection", `Deflection at x = ${sig(x)} m`, "time (s)", `deflection (${p1.symbol}m)`,
    sets(["deflection_m", "static_deflection_m"], p1.scale), styles(["total", "static"]), markers);
  const p2 = prefixFor(maxAbs(cur.dynamic_deflection_m));
  plot("plot-dynamic", "Dynamic deflection (total − static)", "time (s)", `dynamic deflection (${p2.symbol}m)`,
    sets(["dynamic_deflection_m"], p2.scale), styles(["dynamic"]), markers);
  plot("plot-acceleration", "Acceleration at the sensor", "time (s)", "acceleration (m/s²)",
    sets(["acceleration_m_s2"], 1), styles(["acceleration"]), markers);
  plot("plot-velocity", "Velocity of the mass (what the drive follows)", "time (s)", "velocity (m/s)",
    sets(["mass_velocity_m_s"], 1), styles(["velocity"]), markers);
}

function drawFrequency() {
  const rows = (t) => ({ x: t.positions.map((p) => p.position_m), ys: [t.positions.map((p) => p.bending_hz[0])] });
  const sets = [rows(state.modal)];
  const series = [{ label: "f_1", stroke: COLORS[0] }];
  if (state.pinned && state.pinned.modal) {
    sets.push(rows(state.pinned.modal));
    series.push({ label: "f_1 (pinned)", stroke: COLORS[0], dash: [6, 4] });
  }
  const stop = state.modal.stop;
  plot("plot-frequency", `First bending frequency against the mass position (f_1m = ${sig(stop.bending_hz[0], 5)} Hz at the stop)`,
    "mass position (m from A)", "f_1 (Hz)", sets, series, [{ x: stop.position_m, label: "stop", color: "#d62728" }]);
}

function drawResidual() {
  const el = $("plot-residual");
  if (!state.sweep) {
    if (state.plots["plot-residual"]) {
      state.plots["plot-residual"].destroy();
      delete state.plots["plot-residual"];
    }
    el.textContent = "Residual against t_d: for profile kinds with t_d (trapezoidal, s-curve, shaped).";
    return;
  }
  if (!state.plots["plot-residual"]) el.textContent = "";
  const s = state.sweep;
  const p = prefixFor(maxAbs(s.rms.map((v) => (v === null ? 0 : v))));
  plot("plot-residual", "Region-2 rms of the dynamic deflection against t_d (a live sweep)", "t_d (s)",
    `residual rms (${p.symbol}m)`, [{ x: s.td, ys: [s.rms.map((v) => (v === null ? null : v * p.scale))] }],
    [{ label: "Region-2 rms", stroke: COLORS[1], points: { show: true } }], [{ x: s.at, label: "t_d", color: "#1f3b5a" }]);
}

// ---------- summary, downloads ----------

const SUMMARY_ROWS = [
  ["steps", (s) => s.steps, String],
  ["f_1m (mass at the stop)", (s) => s.f1_stop_hz, (v) => `${sig(v, 5)} Hz`],
  ["T_1m", (s) => s.t1_stop_s, (v) => `${sig(v)} s`],
  ["t_m", (s) => s.move_time_s, (v) => `${sig(v)} s`],
  ["initial deflection", (s) => s.initial_deflection_m, length],
  ["min deflection", (s) => s.min_deflection_m, length],
  ["Region-1 rms dynamic deflection", (s) => s.rms.motion.dynamic_deflection_m, length, "rms-motion"],
  ["Region-1 rms acceleration", (s) => s.rms.motion.acceleration_m_s2, accel],
  ["Region-2 rms dynamic deflection", (s) => s.rms.residual.dynamic_deflection_m, length, "rms-residual"],
  ["Region-2 rms acceleration", (s) => s.rms.residual.acceleration_m_s2, accel],
  ["Region-2 peak dynamic deflection", (s) => s.peak.residual_dynamic_deflection_m, length],
];

function drawSummary() {
  const body = $("summary").tBodies[0];
  body.replaceChildren();
  const pin = state.pinned ? state.pinned.sim.summary : null;
  $("pinned-head").hidden = !pin;
  if (pin) $("pinned-head").textContent = `pinned: ${state.pinned.label}`;
  for (const [label, get, fmt, id] of SUMMARY_ROWS) {
    const tr = body.insertRow();
    tr.insertCell().textContent = label;
    const v = get(state.current.summary);
    const td = tr.insertCell();
    td.textContent = v === null || v === undefined ? "–" : fmt(v);
    if (id) {
      td.id = id;
      td.dataset.value = v === null || v === undefined ? "" : String(v);
    }
    if (pin) {
      const w = get(pin);
      const cell = tr.insertCell();
      cell.textContent = w === null || w === undefined ? "–" : fmt(w);
      if (id) cell.id = `${id}-pinned`;
    }
  }
  const w = state.current.summary.warnings;
  $("warnings").textContent = w.length ? `warnings: ${w.join("; ")}` : "";
}

function setDownload(id, text, type) {
  const a = $(id);
  if (a.dataset.url) URL.revokeObjectURL(a.dataset.url);
  const url = URL.createObjectURL(new Blob([text], { type }));
  a.dataset.url = url;
  a.href = url;
}

function updateDownloads() {
  setDownload("download-toml", state.current.scenario_toml, "application/toml");
  const t = state.current.timeseries;
  const cols = ["time_s", "mass_position_m", "mass_velocity_m_s", "mass_acceleration_m_s2"];
  const lines = [cols.join(",")];
  for (let i = 0; i < t.time_s.length; i++) lines.push(cols.map((c) => String(t[c][i])).join(","));
  setDownload("download-drive", lines.join("\n") + "\n", "text/csv");
}

// ---------- compare ----------

function pin(sim, modal, label) {
  state.pinned = { sim, modal, label };
  $("unpin").disabled = false;
  drawTimePlots();
  drawSummary();
  if (state.modal) drawFrequency();
}

function unpin() {
  state.pinned = null;
  $("unpin").disabled = true;
  drawTimePlots();
  drawSummary();
  if (state.modal) drawFrequency();
}

// ---------- tune ----------

const STAGES = { starting: 0, "modal analysis at the stop": 0.03, searching: 0.08, "searching move times": 0.08, "robustness band": 0.75 };

function tuneOptions() {
  const kinds = [...document.querySelectorAll("#tune-kinds input:checked")].map((c) => c.value);
  return kinds.length ? { kinds } : {};
}

async function tune() {
  $("tune").disabled = true;
  $("tune-panel").hidden = false;
  $("tune-table").tHead.replaceChildren();
  $("tune-table").tBodies[0].replaceChildren();
  $("tune-recommendation").textContent = "";
  $("tune-bar").style.width = "0";
  try {
    const { id } = await api("POST", "/api/tune", { scenario: state.scenario, options: tuneOptions() });
    let job;
    let stageStart = 0;
    let lastStage = "";
    for (;;) {
      job = await api("GET", `/api/jobs/${id}`);
      if (job.stage !== lastStage) {
        lastStage = job.stage;
        stageStart = job.simulations;
      }
      const base = STAGES[job.stage] || 0;
      const span = job.stage === "robustness band" ? 0.24 : 0.66;
      const within = 1 - Math.exp(-(job.simulations - stageStart) / 150);
      const frac = job.status === "running" ? base + (base > 0.05 ? span * within : 0) : 1;
      $("tune-bar").style.width = `${(100 * Math.min(frac, 0.99 + (job.status === "running" ? 0 : 0.01))).toFixed(1)}%`;
      $("tune-status").textContent = `${job.status}: ${job.stage}, ${job.simulations} simulations, ${job.elapsed_s.toFixed(1)} s`;
      if (job.status !== "running") break;
      await new Promise((r) => setTimeout(r, 250));
    }
    if (job.status === "done") await showTune(job);
    else if (job.status === "failed") showError(job.error);
    else $("tune-status").textContent = `cancelled: ${job.reason}`;
  } catch (e) {
    showError(e);
  } finally {
    $("tune").disabled = false;
  }
}

function describe(d) {
  const parts = [];
  if (d.shaper) parts.push(d.shaper.toUpperCase());
  if (d.accel_time !== undefined) parts.push(`t_a ${sig(d.accel_time)} s`);
  if (d.decel_time !== undefined) parts.push(`t_d ${sig(d.decel_time)} s`);
  if (d.jerk_time !== undefined) parts.push(`t_j ${sig(d.jerk_time)} s`);
  return parts.join(", ") || "–";
}

async function showTune(job) {
  const r = job.result;
  const head = $("tune-table").tHead.insertRow();
  for (const h of ["profile", "parameters", "t_m (s)", "peak v (m/s)", "peak a (m/s²)", "Region-1 rms", "Region-2 rms", "reduction", "worst reduction (robustness)"])
    head.insertCell().outerHTML = `<th>${h}</th>`;
  const body = $("tune-table").tBodies[0];
  r.rows.forEach((row, i) => {
    const tr = body.insertRow();
    if (i === r.recommended) tr.className = "recommended";
    const cells = [
      row.label,
      describe(row.design),
      sig(row.move_time_s),
      sig(row.peak_velocity_m_s),
      row.peak_acceleration_m_s2 === null ? "unbounded" : sig(row.peak_acceleration_m_s2),
      length(row.rms.motion.dynamic_deflection_m),
      length(row.rms.residual.dynamic_deflection_m),
      `${sig(100 * row.reduction)} %`,
      `${sig(100 * row.robustness.worst_reduction)} %`,
    ];
    for (const c of cells) tr.insertCell().textContent = c;
  });
  if (r.recommended === null || !job.recommended_toml) {
    $("tune-recommendation").textContent = "no searched kind meets the residual bound";
    return;
  }
  const rec = r.rows[r.recommended];
  $("tune-recommendation").textContent = `recommended: ${rec.label} (${describe(rec.design)}) — ${r.recommendation_rule}; pinned for compare.`;
  const a = $("download-recommended");
  a.hidden = false;
  setDownload("download-recommended", job.recommended_toml, "application/toml");
  const scenario = { toml: job.recommended_toml };
  const sim = await api("POST", "/api/simulate", scenario);
  const modal = await api("POST", "/api/modal", { scenario, positions: 21, modes: 1 });
  pin(sim, modal, `recommended ${rec.label}`);
  document.body.dataset.tuned = "1";
}

// ---------- examples, raw TOML ----------

async function loadExample(name) {
  const e = await api("GET", `/api/examples/${encodeURIComponent(name)}`);
  $("example-description").textContent = e.description;
  useScenario(e.scenario);
  schedule(0);
}

function useScenario(s) {
  if (!s.profile) {
    showError({ field: "moves", message: "this page explores one move's [profile]; run a cycle of [[moves]] with moving-mass simulate" });
    return;
  }
  state.scenario = s;
  state.base = { tm: s.profile.move_time || 1, mass: s.load.mass || 0 };
  rebuild();
}

async function applyToml() {
  try {
    const sim = await api("POST", "/api/simulate", { toml: $("toml").value });
    useScenario(sim.scenario);
    $("toml").blur();
    schedule(0);
  } catch (e) {
    showError(e);
  }
}

async function main() {
  const list = await api("GET", "/api/examples");
  const select = $("example");
  // The page explores one move's profile: cycles of [[moves]] are not listed.
  for (const e of list) if (!e.cycle) select.append(new Option(e.name, e.name));
  select.value = list.some((e) => e.name === "midspan-stop") ? "midspan-stop" : list[0].name;
  select.addEventListener("change", () => loadExample(select.value));
  $("apply-toml").addEventListener("click", applyToml);
  $("pin").addEventListener("click", () => {
    if (state.current) pin(state.current, state.modal, `t_d = ${sig(getKey("profile.decel_time") || 0)} s`);
  });
  $("unpin").addEventListener("click", unpin);
  $("tune").addEventListener("click", tune);
  const kinds = document.createElement("div");
  kinds.id = "tune-kinds";
  kinds.className = "buttons";
  for (const k of ["trapezoidal", "s-curve", "shaped", "limits", "cycloidal"]) {
    const l = document.createElement("label");
    const c = document.createElement("input");
    c.type = "checkbox";
    c.value = k;
    c.checked = true;
    l.append(c, ` ${k}`);
    kinds.append(l);
  }
  $("tune").parentElement.after(kinds);
  await loadExample(select.value);
}

main().catch(showError);
