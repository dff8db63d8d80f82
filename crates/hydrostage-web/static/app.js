// hydrostage's page: a form for the rocket, the server's answers shown as charts and tables.
// Plain JS, no build step. Everything is computed by the server (see README, "The web page");
// the page only turns the form into a rocket in the rocket file's schema and draws answers.
"use strict";

// ---------------------------------------------------------------- units and quantities

// Units the form offers per kind of value, and their factor to SI (temperature: offset too).
const UNITS = {
  mass: { g: 1e-3, kg: 1 },
  volume: { mL: 1e-6, L: 1e-3, cm3: 1e-6, m3: 1 },
  pressure: { atm: 101325, bar: 1e5, psi: 6894.757293168, kPa: 1e3, Pa: 1 },
  area: { mm2: 1e-6, cm2: 1e-4, m2: 1 },
  length: { mm: 1e-3, cm: 1e-2, m: 1 },
  temperature: { C: 1, K: 1 },
  time: { ms: 1e-3, s: 1 },
  density: { "kg/m3": 1, "g/cm3": 1000 },
  acceleration: { "m/s2": 1 },
  gas: { "J/(kg K)": 1 },
  number: { "": 1 },
};
// What a plain number means (SI), per kind.
const SI = {
  mass: "kg", volume: "m3", pressure: "Pa", area: "m2", length: "m", temperature: "K",
  time: "s", density: "kg/m3", acceleration: "m/s2", gas: "J/(kg K)", number: "",
};
// Units to show study values in, per SI unit of a parameter path.
const DISPLAY = {
  "kg": ["g", 1e-3], "m³": ["mL", 1e-6], "Pa": ["atm", 101325], "m²": ["mm2", 1e-6],
  "m": ["mm", 1e-3], "s": ["s", 1], "K": ["K", 1], "kg/m³": ["kg/m3", 1],
  "m/s²": ["m/s2", 1], "J/(kg K)": ["J/(kg K)", 1], "": ["", 1],
};

function toSI(number, unit, kind) {
  if (kind === "temperature") return unit === "C" ? number + 273.15 : number;
  return number * (UNITS[kind][unit] ?? 1);
}
function fromSI(si, unit, kind) {
  if (kind === "temperature") return unit === "C" ? si - 273.15 : si;
  return si / (UNITS[kind][unit] ?? 1);
}
// A short number for an input: up to 6 significant digits, no trailing zeros.
function short(x) {
  if (!Number.isFinite(x)) return "";
  return String(Number(x.toPrecision(6)));
}
function fmt(x, digits = 2) {
  return Number.isFinite(x) ? x.toFixed(digits) : "–";
}

// Splits a rocket-file value (a number in SI, or "600 mL") into [text, unit] for `kind`,
// adding the unit to the list when the form does not know it (nothing is lost).
function splitValue(value, kind) {
  if (value === undefined || value === null) return ["", null];
  if (typeof value === "number") return [String(value), SI[kind]];
  const m = String(value).trim().match(/^([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*)$/);
  if (!m) return [String(value), null];
  const unit = m[2].replace(/\^/g, "").replace("³", "3").replace("²", "2").replace("°", "");
  if (unit === "") return [m[1], SI[kind]];
  const known = Object.keys(UNITS[kind]).find((u) => u.toLowerCase() === unit.toLowerCase());
  if (known) return [m[1], known];
  UNITS[kind][unit] = NaN; // unknown to the page, known to the server: offered as is
  return [m[1], unit];
}

// ---------------------------------------------------------------- the form's fields

// A field: its rocket-file key, label and kind; `alt` is the other way to give it (gauge
// pressure, a diameter), chosen with a small select.
const STAGE_FIELDS = [
  { key: "name", label: "Name", kind: "text" },
  { key: "dry_mass", label: "Dry mass", kind: "mass", unit: "g" },
  { key: "bottle_volume", label: "Bottle volume", kind: "volume", unit: "L" },
  { key: "water_volume", label: "Water", kind: "volume", unit: "mL" },
  { key: "pressure", label: "Launch pressure", kind: "pressure", unit: "atm",
    modes: [["pressure", "absolute", "pressure"], ["gauge_pressure", "gauge", "pressure"]] },
  { key: "inner_area", label: "Inner cross-section", kind: "area", unit: "mm2",
    modes: [["inner_area", "area", "area"], ["inner_diameter", "diameter", "length"]] },
  { key: "outer_area", label: "Outer (drag) cross-section", kind: "area", unit: "mm2",
    modes: [["outer_area", "area", "area"], ["outer_diameter", "diameter", "length"]] },
  { key: "nozzle_area", label: "Nozzle", kind: "area", unit: "mm2",
    modes: [["nozzle_area", "area", "area"], ["nozzle_diameter", "diameter", "length"]] },
  { key: "drag_coefficient", label: "Drag coefficient C_D", kind: "number" },
  { key: "discharge_coefficient", label: "Discharge coeff. C_d (refined)", kind: "number", optional: true },
  { key: "neck_length", label: "Neck length (refined)", kind: "length", unit: "mm", optional: true },
];
const ENV_FIELDS = [
  { key: "ambient_pressure", label: "Ambient pressure", kind: "pressure", unit: "Pa", placeholder: "101325 Pa" },
  { key: "air_density", label: "Air density", kind: "density", unit: "kg/m3", placeholder: "1.1839" },
  { key: "water_density", label: "Water density", kind: "density", unit: "kg/m3", placeholder: "997" },
  { key: "gravity", label: "Gravity", kind: "acceleration", unit: "m/s2", placeholder: "9.81" },
  { key: "temperature", label: "Temperature", kind: "temperature", unit: "C", placeholder: "25 C" },
  { key: "heat_capacity_ratio", label: "Heat-capacity ratio k", kind: "number", placeholder: "1.4" },
  { key: "gas_constant", label: "Gas constant R", kind: "gas", placeholder: "287.05" },
];
const SIM_FIELDS = [
  { key: "dt", label: "Euler step dt", kind: "time", unit: "ms", placeholder: "0.5 ms" },
  { key: "t_max", label: "Longest flight t_max", kind: "time", unit: "s", placeholder: "60 s" },
  { key: "rtol", label: "rtol (dopri5)", kind: "number", placeholder: "model default" },
  { key: "atol", label: "atol (dopri5)", kind: "number", placeholder: "model default" },
  { key: "output_interval", label: "Sample every", kind: "time", unit: "ms", placeholder: "every step" },
  { key: "max_steps", label: "Most steps", kind: "number", placeholder: "server's limit" },
  { key: "polytropic_exponent", label: "Polytropic n (refined)", kind: "number", placeholder: "k" },
  { key: "quasi_steady_time", label: "Quasi-steady time (refined)", kind: "time", unit: "ms", placeholder: "1 ms" },
];
const MENDS = ["no_jet_pressure_thrust", "unsteady_outflow", "discharge_coefficient",
  "polytropic_gas", "compressible_air_phase", "air_mass", "exact_separation"];

const $ = (id) => document.getElementById(id);
function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else if (k === "text") e.textContent = v;
    else if (k.startsWith("data-")) e.setAttribute(k, v);
    else e[k] = v;
  }
  for (const c of children) if (c) e.append(c);
  return e;
}

// Every widget by the dotted keys the server may name in an error.
let widgets = new Map();

// One labelled input with a unit select (and a mode select for alternatives). `at` is the
// key prefix (`stage.2`, `environment`); `value` the rocket file's value for it.
function fieldWidget(spec, at, table) {
  const id = `f-${at}-${spec.key}`.replace(/[^\w-]/g, "-");
  const wrap = el("div", { class: "field" + (spec.kind === "text" ? " wide" : "") });
  const input = el("input", { id, type: "text", placeholder: spec.placeholder ?? "" });
  if (spec.kind !== "text") input.inputMode = "decimal";
  const msg = el("div", { class: "msg" });
  const w = { spec, at, input, msg, unitSelect: null, modeSelect: null, kind: spec.kind };
  let key = spec.key;
  let kind = spec.kind;
  if (spec.modes) {
    const present = spec.modes.find(([k]) => table[k] !== undefined) ?? spec.modes[0];
    key = present[0];
    kind = present[2];
    w.modeSelect = el("select", { "aria-label": spec.label + " given as" });
    for (const [k, label] of spec.modes) w.modeSelect.append(el("option", { value: k, text: label }));
    w.modeSelect.value = key;
  }
  let [text, unit] = splitValue(table[key], kind);
  // A plain number is SI: shown in the field's usual unit (0.00028 m2 as 280 mm2).
  const preferred = kind === spec.kind ? spec.unit : kind === "length" ? "mm" : undefined;
  if (typeof table[key] === "number" && preferred && kind !== "temperature") {
    text = short(fromSI(table[key], preferred, kind));
    unit = preferred;
  }
  input.value = text;
  w.key = key;
  w.kind = kind;
  // What the rocket said, and how it is shown: sent back as it was while untouched, so that
  // a plain SI number shown in a friendlier unit (0.00369 m² as 3690 mm²) stays bit-exact.
  w.original = { key, value: table[key], text, unit };
  if (kind !== "text" && kind !== "number") {
    w.unitSelect = el("select", { "aria-label": spec.label + " unit" });
    fillUnits(w.unitSelect, kind, unit ?? (kind === spec.kind ? spec.unit : SI[kind]) ?? SI[kind]);
    w.unitSelect.dataset.last = w.unitSelect.value;
    // Changing the unit keeps the quantity: the number is converted.
    w.unitSelect.addEventListener("change", () => {
      const x = Number(input.value);
      const from = w.unitSelect.dataset.last;
      if (input.value.trim() !== "" && Number.isFinite(x) && Number.isFinite(UNITS[w.kind][from])) {
        input.value = short(fromSI(toSI(x, from, w.kind), w.unitSelect.value, w.kind));
      }
      w.unitSelect.dataset.last = w.unitSelect.value;
      changed();
    });
  }
  if (w.modeSelect) {
    w.modeSelect.addEventListener("change", () => {
      const mode = spec.modes.find(([k]) => k === w.modeSelect.value);
      w.key = mode[0];
      if (w.kind !== mode[2]) {
        w.kind = mode[2];
        input.value = "";
        fillUnits(w.unitSelect, w.kind, w.kind === "length" ? "mm" : spec.unit);
        w.unitSelect.dataset.last = w.unitSelect.value;
      }
      changed();
    });
  }
  input.addEventListener("input", changed);
  const labelRow = el("div", { class: "label-row" }, el("label", { htmlFor: id, text: spec.label }), w.modeSelect);
  wrap.append(labelRow, el("div", { class: "inputs" }, input, w.unitSelect), msg);
  for (const [k] of spec.modes ?? [[spec.key]]) widgets.set(`${at ? at + "." : ""}${k}`, w);
  return [wrap, w];
}

function fillUnits(select, kind, chosen) {
  select.replaceChildren(...Object.keys(UNITS[kind]).map((u) => el("option", { value: u, text: u || "–" })));
  select.value = Object.keys(UNITS[kind]).includes(chosen) ? chosen : SI[kind];
}

// The widget's value as the rocket file takes it, or undefined when blank (the default).
function widgetValue(w) {
  const text = w.input.value.trim();
  if (text === "") return undefined;
  const o = w.original;
  if (o && o.value !== undefined && w.key === o.key && w.input.value === o.text
      && (w.unitSelect?.value ?? null) === (w.unitSelect ? o.unit : null)) {
    return o.value;
  }
  if (w.kind === "text") return text;
  if (w.kind === "number") return Number.isFinite(Number(text)) ? Number(text) : text;
  const unit = w.unitSelect.value;
  return unit ? `${text} ${unit}` : text;
}

// ---------------------------------------------------------------- the form

let form = { stages: [], valves: [], env: [], sim: [], model: null, integrator: null, mends: {} };

function buildForm(rocket) {
  widgets = new Map();
  $("rocket-name").value = rocket.name ?? "";
  widgets.set("name", { input: $("rocket-name"), msg: document.querySelector('[data-msg="name"]') });
  const stages = Array.isArray(rocket.stage) ? rocket.stage : rocket.stage ? [rocket.stage] : [{}];
  form.stages = stages.map((s, i) => stageFieldset(s, i));
  $("stages").replaceChildren(...form.stages.map((f) => f.box));
  buildValves(rocket, stages.length);
  buildEnvironment(rocket.environment ?? {});
  buildSimulation(rocket.simulation ?? {});
  $("remove-stage").disabled = stages.length <= 1;
}

function stageFieldset(stage, i) {
  const at = `stage.${i + 1}`;
  const fields = el("div", { class: "fields" });
  const list = STAGE_FIELDS.map((spec) => {
    const [wrap, w] = fieldWidget(spec, at, stage);
    fields.append(wrap);
    return w;
  });
  const title = i === 0 ? "Stage 1 (bottom, fires first)" : `Stage ${i + 1}`;
  const box = el("fieldset", { class: "stage" }, el("legend", { text: title }), fields);
  return { box, list };
}

function buildValves(rocket, stageCount) {
  const box = $("valves");
  form.valves = [];
  box.replaceChildren(el("legend", { text: "Check valves" }));
  if (stageCount < 2) {
    box.append(el("p", { class: "hint", text: "One stage: no check valve." }));
    return;
  }
  const given = Array.isArray(rocket.check_valve) ? rocket.check_valve
    : rocket.check_valve ? [rocket.check_valve] : [];
  const fields = el("div", { class: "fields" });
  for (let i = 0; i < stageCount - 1; i++) {
    const at = stageCount === 2 ? "check_valve" : `check_valve.${i + 1}`;
    const spec = { key: "pressure_difference", label: `DP, stages ${i + 1}–${i + 2}`, kind: "pressure", unit: "atm" };
    const [wrap, w] = fieldWidget(spec, at, given[i] ?? {});
    fields.append(wrap);
    form.valves.push(w);
  }
  box.append(fields, el("p", { class: "hint", text: "The stages part when the upper stage's pressure leads the lower one's by DP." }));
}

function buildEnvironment(env) {
  const fields = el("div", { class: "fields" });
  form.env = ENV_FIELDS.map((spec) => {
    const [wrap, w] = fieldWidget(spec, "environment", env);
    fields.append(wrap);
    return w;
  });
  $("environment").replaceChildren(el("legend", { text: "Environment" }), fields);
}

function buildSimulation(sim) {
  const fields = el("div", { class: "fields" });
  const choice = (key, label, options, value) => {
    const select = el("select", { id: `f-sim-${key}` });
    for (const [v, t] of options) select.append(el("option", { value: v, text: t }));
    select.value = value;
    select.addEventListener("change", () => { showModelFields(); changed(); });
    const msg = el("div", { class: "msg" });
    widgets.set(`simulation.${key}`, { input: select, msg });
    fields.append(el("div", { class: "field" }, el("label", { htmlFor: select.id, text: label }), select, msg));
    return select;
  };
  form.model = choice("model", "Model", [["chang-weng", "Chang & Weng (the paper)"], ["refined", "refined"]], sim.model ?? "chang-weng");
  form.integrator = choice("integrator", "Integrator", [["euler", "Euler (fixed dt)"], ["dopri5", "dopri5 (adaptive)"]], sim.integrator ?? "euler");
  form.sim = SIM_FIELDS.map((spec) => {
    const [wrap, w] = fieldWidget(spec, "simulation", sim);
    fields.append(wrap);
    w.wrap = wrap;
    return w;
  });
  const checks = el("div", { class: "checks" });
  form.mends = {};
  for (const name of MENDS) {
    const box = el("input", { type: "checkbox", checked: (sim.mends ?? {})[name] !== false });
    box.addEventListener("change", changed);
    form.mends[name] = box;
    checks.append(el("label", {}, box, name.replace(/_/g, " ")));
  }
  const mendsBox = el("div", { id: "mends", class: "wide" },
    el("p", { class: "hint", text: "Mends of the refined model (off: see what each is worth):" }), checks,
    el("div", { class: "msg", "data-msg": "simulation.mends" }));
  widgets.set("simulation.mends", { input: checks, msg: mendsBox.lastChild });
  $("simulation").replaceChildren(el("legend", { text: "Model and integration" }), fields, mendsBox);
  showModelFields();
}

// Refined-only and integrator-only fields are shown only where they matter.
function showModelFields() {
  const refined = form.model.value === "refined";
  const euler = form.integrator.value === "euler";
  for (const w of form.sim) {
    const k = w.spec.key;
    const hidden = (!refined && (k === "polytropic_exponent" || k === "quasi_steady_time"))
      || (euler && (k === "rtol" || k === "atol")) || (!euler && k === "dt");
    w.wrap.hidden = hidden;
  }
  $("mends").hidden = !refined;
}

// The form as a rocket in the rocket file's schema.
function readForm() {
  const rocket = {};
  const name = $("rocket-name").value.trim();
  if (name) rocket.name = name;
  const table = (list) => {
    const t = {};
    for (const w of list) {
      const v = widgetValue(w);
      if (v !== undefined) t[w.key] = v;
    }
    return t;
  };
  rocket.stage = form.stages.map((s) => table(s.list));
  const valves = form.valves.map((w) => table([w]));
  if (valves.length === 1) rocket.check_valve = valves[0];
  else if (valves.length > 1) rocket.check_valve = valves;
  const env = table(form.env);
  if (Object.keys(env).length) rocket.environment = env;
  const sim = { model: form.model.value, integrator: form.integrator.value, ...table(form.sim) };
  const mends = {};
  for (const [name, box] of Object.entries(form.mends)) if (!box.checked) mends[name] = false;
  if (Object.keys(mends).length) sim.mends = mends;
  rocket.simulation = sim;
  return rocket;
}

// ---------------------------------------------------------------- talking to the server

async function api(path, body) {
  const options = body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
  };
  let response;
  try {
    response = await fetch(path, options);
  } catch (e) {
    throw { field: null, message: `the server did not answer (${e.message})` };
  }
  const data = await response.json().catch(() => null);
  if (!response.ok) throw data?.error ?? { field: null, message: `${response.status} ${response.statusText}` };
  return data;
}

// Shows `error` next to its field (or in `box` when no field of the form has that key).
function showError(error, box) {
  const w = error.field ? widgets.get(error.field) : null;
  if (w) {
    w.msg.textContent = error.message;
    w.input.classList?.add("invalid");
  } else {
    box.textContent = error.field ? `${error.field}: ${error.message}` : error.message;
  }
}

function clearErrors() {
  for (const w of widgets.values()) {
    w.msg.textContent = "";
    w.input.classList?.remove("invalid");
  }
  $("form-message").textContent = "";
}

// Validation as the user types: the server checks the rocket 300 ms after the last key.
let checkTimer = null;
let checkSeq = 0;
function changed() {
  clearTimeout(checkTimer);
  checkTimer = setTimeout(validate, 300);
}
async function validate() {
  const seq = ++checkSeq;
  try {
    await api("/api/check", readForm());
    if (seq === checkSeq) clearErrors();
    return true;
  } catch (e) {
    if (seq !== checkSeq) return false;
    clearErrors();
    showError(e, $("form-message"));
    return false;
  }
}

// ---------------------------------------------------------------- presets

let presets = [];
async function loadPresets() {
  const data = await api("/api/presets");
  presets = data.presets;
  const select = $("preset");
  const groups = new Map();
  for (const p of presets) {
    if (!groups.has(p.group)) groups.set(p.group, el("optgroup", { label: p.group }));
    groups.get(p.group).append(el("option", { value: p.id, text: p.title }));
  }
  select.replaceChildren(...groups.values());
}

function applyPreset(id) {
  const p = presets.find((x) => x.id === id);
  if (!p) return;
  clearErrors();
  buildForm(structuredClone(p.rocket));
  fillSweepPaths();
  if (p.sweep) {
    $("sweep-path").value = p.sweep.path;
    $("sweep-from").value = p.sweep.from;
    $("sweep-to").value = p.sweep.to;
    $("sweep-points").value = p.sweep.points;
  } else {
    suggestRange();
  }
}

// ---------------------------------------------------------------- the flight

const COLORS = ["#1f6feb", "#d1495b", "#2a9d8f", "#e9a03b", "#7b4fc9"];
const EVENT_MARKS = {
  LiftOff: "L", WaterDepleted: "W", AirDepleted: "A", Separation: "S", Apogee: "Ap", Landing: "Ld", Launch: "0",
};
let lastFlight = null;
let charts = [];

async function fly() {
  const button = $("run");
  button.disabled = true;
  $("run-message").textContent = "";
  try {
    const data = await api("/api/simulate", readForm());
    clearErrors();
    lastFlight = data;
    showSummary(data.summary);
    showCharts(data);
    showEvents(data.summary);
  } catch (e) {
    clearErrors();
    showError(e, $("run-message"));
    if (e.field && widgets.has(e.field)) $("run-message").textContent = "The rocket has an error: see the form.";
  } finally {
    button.disabled = false;
  }
}

function card(label, value, sub) {
  return el("div", { class: "card" }, el("div", { class: "label", text: label }),
    el("div", { class: "value", text: value }), sub ? el("div", { class: "sub", text: sub }) : null);
}

function showSummary(s) {
  const sep = s.separation;
  const cards = [
    Object.assign(card("Apogee", `${fmt(s.apogee_m)} m`, `at t = ${fmt(s.apogee_time_s, 3)} s`), { id: "apogee" }),
    card("Max. velocity", `${fmt(s.max_velocity_m_s)} m/s`),
    card("Max. acceleration", `${fmt(s.max_acceleration_m_s2, 1)} m/s²`),
    card("Separation", sep ? `t = ${fmt(sep.time_s, 4)} s` : "none", sep ? `at ${fmt(sep.height_m)} m, ${fmt(sep.velocity_m_s)} m/s` : null),
    card("Burnout", s.burnout ? `t = ${fmt(s.burnout.time_s, 4)} s` : "–", s.burnout ? `at ${fmt(s.burnout.height_m)} m` : null),
    card("Flight time", `${fmt(s.flight_time_s)} s`, `${s.model}, ${s.integrator}`),
  ];
  if (s.paper) {
    cards.push(card("Paper (Table 1)", `${fmt(s.paper.paper_apogee_m)} m`,
      `measured ${fmt(s.paper.measured_apogee_m)} ± ${fmt(s.paper.measured_spread_m)} m; gap ${fmt(s.paper.gap_to_paper_percent)} %`));
  }
  $("summary").replaceChildren(...cards);
  $("apogee").dataset.apogee = String(s.apogee_m);
  $("warnings").replaceChildren(...s.warnings.map((w) => el("p", { class: "warning", text: `⚠ ${w.message}` })));
}

// Charts: height, velocity and acceleration against time, one series per branch, events
// marked on their branch's curve.
const QUANTITIES = [
  ["height_m", "Height", "m"],
  ["velocity_m_s", "Velocity", "m/s"],
  ["acceleration_m_s2", "Acceleration", "m/s²"],
];

function showCharts(data) {
  for (const c of charts) c.destroy();
  charts = [];
  const box = $("charts");
  box.replaceChildren();
  const eventsByBranch = new Map(data.summary.events.map((b) => [b.branch, b.events]));
  const width = Math.max(260, box.clientWidth - 10);
  for (const [key, title, unit] of QUANTITIES) {
    const tables = data.branches.map((b) => [b.time_s, b[key]]);
    const aligned = uPlot.join(tables);
    const holder = el("div", { class: "chart", "data-chart": key });
    const head = el("div", { class: "chart-head" }, el("h3", { text: `${title} (${unit})` }));
    const png = el("button", { type: "button", text: "PNG" });
    head.append(el("div", { class: "downloads" }, png));
    holder.append(head);
    box.append(holder);
    const opts = {
      width,
      height: Math.round(Math.min(260, Math.max(170, width * 0.42))),
      scales: { x: { time: false } },
      axes: [{ label: "time (s)", size: 40 }, { label: unit, size: 55 }],
      series: [{ label: "t (s)", value: (u, v) => (v == null ? "–" : v.toFixed(3)) },
        ...data.branches.map((b, i) => ({
          label: b.name, stroke: COLORS[i % COLORS.length], width: 1.5, spanGaps: true,
          value: (u, v) => (v == null ? "–" : v.toFixed(2)),
        }))],
      hooks: { draw: [(u) => drawEvents(u, data.branches, eventsByBranch, key)] },
      legend: { live: true },
    };
    const chart = new uPlot(opts, aligned, holder);
    charts.push(chart);
    png.addEventListener("click", () => downloadChartPng(chart, `${title} (${unit})`, key));
  }
  box.append(el("p", { class: "event-legend", text: "Events: L lift-off, W water out, A air out, S separation, Ap apogee, Ld landing." }));
}

function drawEvents(u, branches, eventsByBranch, key) {
  const ctx = u.ctx;
  ctx.save();
  ctx.font = `${Math.round(10 * devicePixelRatio)}px sans-serif`;
  branches.forEach((b, i) => {
    for (const ev of eventsByBranch.get(b.name) ?? []) {
      const mark = EVENT_MARKS[ev.kind];
      if (!mark || ev.kind === "Launch") continue;
      const j = nearestIndex(b.time_s, ev.time_s);
      const y = key === "height_m" ? ev.height_m : key === "velocity_m_s" ? ev.velocity_m_s : b[key][j];
      if (!Number.isFinite(y)) continue;
      const cx = u.valToPos(ev.time_s, "x", true);
      const cy = u.valToPos(y, "y", true);
      ctx.fillStyle = COLORS[i % COLORS.length];
      ctx.beginPath();
      ctx.arc(cx, cy, 3.5 * devicePixelRatio, 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillStyle = "#1d2430";
      ctx.fillText(mark, cx + 4 * devicePixelRatio, cy - 4 * devicePixelRatio);
    }
  });
  ctx.restore();
}

function nearestIndex(times, t) {
  let lo = 0;
  let hi = times.length - 1;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (times[mid] < t) lo = mid + 1; else hi = mid;
  }
  return lo;
}

function showEvents(s) {
  const rows = [];
  for (const b of s.events) {
    for (const e of b.events) {
      rows.push(el("tr", {}, el("td", { text: b.branch }), el("td", { class: "text", text: e.kind }),
        el("td", { text: e.stage ?? "" }), el("td", { text: fmt(e.time_s, 4) }),
        el("td", { text: fmt(e.height_m, 3) }), el("td", { text: fmt(e.velocity_m_s, 2) })));
    }
  }
  const head = el("thead", {}, el("tr", {}, ...["branch", "event", "stage", "t (s)", "height (m)", "velocity (m/s)"]
    .map((h, i) => el("th", { class: i < 2 ? "text" : "", text: h }))));
  $("events").replaceChildren(head, el("tbody", {}, ...rows));
}

// ---------------------------------------------------------------- downloads

function download(name, blob) {
  const a = el("a", { href: URL.createObjectURL(blob), download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
function fileStem() {
  return ($("rocket-name").value.trim() || "rocket").replace(/[^\w.-]+/g, "-");
}

async function downloadToml() {
  try {
    const data = await api("/api/check", readForm());
    download(`${fileStem()}.toml`, new Blob([data.toml], { type: "application/toml" }));
  } catch (e) {
    clearErrors();
    showError(e, $("form-message"));
  }
}

// The whole record (every sample), not the thinned one the charts draw.
async function downloadCsv() {
  try {
    const data = await api("/api/simulate?points=all", readForm());
    const cols = ["time_s", "height_m", "velocity_m_s", "acceleration_m_s2", "mass_kg", "thrust_n", "drag_n"];
    const lines = [["branch", ...cols].join(",")];
    for (const b of data.branches) {
      for (let i = 0; i < b.time_s.length; i++) lines.push([b.name, ...cols.map((c) => b[c][i])].join(","));
    }
    download(`${fileStem()}.csv`, new Blob([lines.join("\n") + "\n"], { type: "text/csv" }));
  } catch (e) {
    showError(e, $("run-message"));
  }
}

// A chart as PNG: its canvas on white, with the title above.
function downloadChartPng(chart, title, key) {
  const src = chart.ctx.canvas;
  const pad = Math.round(28 * devicePixelRatio);
  const out = el("canvas", { width: src.width, height: src.height + pad });
  const ctx = out.getContext("2d");
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.fillStyle = "#1d2430";
  ctx.font = `${Math.round(14 * devicePixelRatio)}px sans-serif`;
  ctx.fillText(`${$("rocket-name").value}: ${title}`, 8, Math.round(19 * devicePixelRatio));
  ctx.drawImage(src, 0, pad);
  out.toBlob((blob) => download(`${fileStem()}-${key}.png`, blob), "image/png");
}

// ---------------------------------------------------------------- sweep

const SWEEP_STAGE_FIELDS = [
  ["water_volume", "water"], ["pressure", "launch pressure (absolute)"], ["dry_mass", "dry mass"],
  ["bottle_volume", "bottle volume"], ["nozzle_area", "nozzle area"], ["drag_coefficient", "drag coefficient"],
];
let sweepChart = null;

function fillSweepPaths() {
  const select = $("sweep-path");
  const keep = select.value;
  const n = form.stages.length;
  const options = [];
  if (n >= 2) options.push(["check_valve.pressure_difference", "check valve DP" + (n > 2 ? " (every valve)" : "")]);
  for (let i = 1; i <= n; i++) {
    for (const [f, label] of SWEEP_STAGE_FIELDS) options.push([`stage.${i}.${f}`, `stage ${i}: ${label}`]);
  }
  if (n >= 2) options.push(["stage.*.pressure", "every stage: launch pressure"]);
  options.push(["environment.gravity", "gravity"], ["environment.temperature", "temperature"],
    ["environment.air_density", "air density"], ["simulation.dt", "Euler step dt"]);
  select.replaceChildren(...options.map(([v, t]) => el("option", { value: v, text: t })));
  if (options.some(([v]) => v === keep)) select.value = keep;
}

// A range around the rocket's own value, in the display unit.
function suggestRange() {
  const path = $("sweep-path").value;
  const presets = {
    water_volume: ["200 mL", "1500 mL"], pressure: ["3 atm", "10 atm"], dry_mass: ["50 g", "400 g"],
    bottle_volume: ["0.6 L", "3 L"], nozzle_area: ["5 mm2", "400 mm2"], drag_coefficient: ["0.2", "1"],
    pressure_difference: ["0 atm", "7 atm"], gravity: ["1.62", "9.81"], temperature: ["273 K", "313 K"],
    air_density: ["0.9", "1.3"], dt: ["0.0001 s", "0.002 s"],
  };
  const [from, to] = presets[path.split(".").pop()] ?? ["", ""];
  $("sweep-from").value = from;
  $("sweep-to").value = to;
}

async function runSweep() {
  const button = $("run-sweep");
  button.disabled = true;
  for (const m of document.querySelectorAll("#sweep-form .msg")) m.textContent = "";
  $("sweep-message").textContent = "";
  const path = $("sweep-path").value;
  const from = $("sweep-from").value.trim();
  const to = $("sweep-to").value.trim();
  const asValue = (t) => (t !== "" && Number.isFinite(Number(t)) ? Number(t) : t);
  const rocket = readForm();
  const figure = $("sweep-figure").value;
  try {
    const sweep = await api("/api/sweep", {
      rocket, path, from: asValue(from), to: asValue(to),
      points: Number($("sweep-points").value), figure,
    });
    let optimum = null;
    try {
      optimum = await api("/api/optimize", {
        rocket, figure, variables: [{ path, lower: Math.min(sweep.rows[0].value, sweep.rows.at(-1).value),
          upper: Math.max(sweep.rows[0].value, sweep.rows.at(-1).value) }],
      });
    } catch (e) {
      $("sweep-message").textContent = `No optimum: ${e.field ? e.field + ": " : ""}${e.message}`;
    }
    showSweep(sweep, optimum);
  } catch (e) {
    const msg = document.querySelector(`#sweep-form [data-msg="${e.field}"]`);
    if (msg) msg.textContent = e.message;
    else showError(e, $("sweep-message"));
  } finally {
    button.disabled = false;
  }
}

let lastSweep = null;
function showSweep(sweep, optimum) {
  lastSweep = [sweep, optimum];
  const [unit, factor] = DISPLAY[sweep.unit] ?? [sweep.unit, 1];
  const xs = sweep.rows.map((r) => r.value / factor);
  const ys = sweep.rows.map((r) => (r.error ? null : r[sweep.figure]));
  const failed = sweep.rows.filter((r) => r.error);
  const label = $("sweep-figure").selectedOptions[0].text;
  const parts = [];
  if (sweep.best) parts.push(`best of the sweep: ${short(sweep.best.value / factor)} ${unit} → ${fmt(sweep.best.figure_value)}`);
  if (optimum) parts.push(`optimum (${optimum.method}, ${optimum.evaluations} flights): ${short(optimum.values[0] / factor)} ${unit} → ${fmt(optimum.objective)}`);
  if (failed.length) parts.push(`${failed.length} point(s) could not fly, e.g. ${short(failed[0].value / factor)} ${unit}: ${failed[0].error.message}`);
  $("sweep-result").replaceChildren(...parts.map((p) => el("p", { class: "hint", text: p })));
  if (sweepChart) sweepChart.destroy();
  const holder = $("sweep-chart");
  holder.replaceChildren();
  holder.className = "chart";
  const width = Math.max(260, $("sweep-panel").clientWidth - 10);
  const marks = [];
  if (sweep.best) marks.push([sweep.best.value / factor, sweep.best.figure_value, "#e9a03b", "best"]);
  if (optimum) marks.push([optimum.values[0] / factor, optimum.objective, "#d1495b", "optimum"]);
  sweepChart = new uPlot({
    width,
    height: Math.round(Math.min(260, Math.max(170, width * 0.42))),
    scales: { x: { time: false } },
    axes: [{ label: `${sweep.path} (${unit})`, size: 40 }, { label, size: 55 }],
    series: [{ label: unit, value: (u, v) => (v == null ? "–" : short(v)) },
      { label, stroke: COLORS[0], width: 1.5, points: { show: true, size: 4 }, value: (u, v) => (v == null ? "–" : v.toFixed(2)) }],
    hooks: {
      draw: [(u) => {
        const ctx = u.ctx;
        ctx.save();
        ctx.font = `${Math.round(11 * devicePixelRatio)}px sans-serif`;
        marks.forEach(([x, y, color, text], i) => {
          const cx = u.valToPos(x, "x", true);
          const cy = u.valToPos(y, "y", true);
          ctx.strokeStyle = color;
          ctx.fillStyle = color;
          ctx.lineWidth = 2 * devicePixelRatio;
          ctx.beginPath();
          ctx.arc(cx, cy, 5 * devicePixelRatio, 0, 2 * Math.PI);
          ctx.stroke();
          // "best" above-left of its point, "optimum" below-right, so that both stay legible.
          const dx = i === 0 ? -ctx.measureText(text).width - 7 * devicePixelRatio : 7 * devicePixelRatio;
          ctx.fillText(text, cx + dx, cy + (i === 0 ? -6 : 16) * devicePixelRatio);
        });
        ctx.restore();
      }],
    },
  }, [xs, ys], holder);
  holder.dataset.points = String(xs.length);
}

// ---------------------------------------------------------------- compare

async function runCompare() {
  const button = $("run-compare");
  button.disabled = true;
  $("compare-message").textContent = "";
  try {
    const c = await api("/api/compare", readForm());
    const table1 = c.measured_apogee_m !== undefined;
    const head = ["", "apogee (m)", "at (s)", "max. vel. (m/s)", "sep. at (s)", "sep. h (m)", ...(table1 ? ["vs paper (%)", "vs measured (%)"] : []), "steps"];
    const rows = c.models.map((r) => el("tr", {}, el("td", { text: r.name }), el("td", { text: fmt(r.apogee_m, 3) }),
      el("td", { text: fmt(r.apogee_time_s, 3) }), el("td", { text: fmt(r.max_velocity_m_s) }),
      el("td", { text: fmt(r.separation_time_s ?? NaN, 4) }), el("td", { text: fmt(r.separation_height_m ?? NaN, 3) }),
      ...(table1 ? [el("td", { text: fmt(r.gap_to_paper_percent) }), el("td", { text: fmt(r.gap_to_measured_percent) })] : []),
      el("td", { text: String(r.steps) })));
    if (table1) {
      rows.unshift(el("tr", {}, el("td", { text: "measured (Table 1)" }), el("td", { text: `${fmt(c.measured_apogee_m)}` })),
        el("tr", {}, el("td", { text: "the paper's prediction" }), el("td", { text: `${fmt(c.paper_apogee_m)}` })));
    }
    const mendHead = el("tr", {}, el("th", { class: "text", text: "refined model, one mend off" }), el("th", { text: "apogee (m)" }), el("th", { text: "change (m)" }));
    const mendRows = c.mends.map((m) => el("tr", {}, el("td", { text: m.mend.replace(/_/g, " ") }),
      el("td", { text: fmt(m.apogee_m, 3) }), el("td", { text: (m.change_m >= 0 ? "+" : "") + fmt(m.change_m, 3) })));
    $("compare").replaceChildren(
      el("thead", {}, el("tr", {}, ...head.map((h, i) => el("th", { class: i === 0 ? "text" : "", text: h })))),
      el("tbody", {}, ...rows), el("thead", {}, mendHead), el("tbody", {}, ...mendRows));
  } catch (e) {
    showError(e, $("compare-message"));
  } finally {
    button.disabled = false;
  }
}

// ---------------------------------------------------------------- stages added and removed

function addStage() {
  const rocket = readForm();
  const top = rocket.stage.at(-1) ?? {};
  rocket.stage.push({ ...top, name: `stage ${rocket.stage.length + 1}` });
  const dp = { pressure_difference: "3 atm" };
  const valves = Array.isArray(rocket.check_valve) ? rocket.check_valve : rocket.check_valve ? [rocket.check_valve] : [];
  valves.push(dp);
  rocket.check_valve = valves;
  buildForm(rocket);
  fillSweepPaths();
  changed();
}
function removeStage() {
  const rocket = readForm();
  if (rocket.stage.length <= 1) return;
  rocket.stage.pop();
  const valves = Array.isArray(rocket.check_valve) ? rocket.check_valve : rocket.check_valve ? [rocket.check_valve] : [];
  rocket.check_valve = valves.slice(0, rocket.stage.length - 1);
  buildForm(rocket);
  fillSweepPaths();
  changed();
}

// ---------------------------------------------------------------- start

async function start() {
  $("run").addEventListener("click", fly);
  $("run-bottom").addEventListener("click", () => { fly(); $("results-panel").scrollIntoView(); });
  $("download-toml").addEventListener("click", downloadToml);
  $("download-csv").addEventListener("click", downloadCsv);
  $("run-sweep").addEventListener("click", runSweep);
  $("run-compare").addEventListener("click", runCompare);
  $("add-stage").addEventListener("click", addStage);
  $("remove-stage").addEventListener("click", removeStage);
  $("rocket-name").addEventListener("input", changed);
  $("sweep-path").addEventListener("change", suggestRange);
  $("preset").addEventListener("change", () => { applyPreset($("preset").value); fly(); });
  let resizeTimer = null;
  window.addEventListener("resize", () => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => {
      if (lastFlight) showCharts(lastFlight);
      if (lastSweep) showSweep(...lastSweep);
    }, 200);
  });
  try {
    await loadPresets();
    applyPreset("table1");
    $("preset").value = "table1";
    await fly();
    document.body.dataset.ready = "true";
  } catch (e) {
    showError(e, $("form-message"));
  }
}

start();
