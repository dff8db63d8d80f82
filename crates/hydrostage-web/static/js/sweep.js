// The sweep: one parameter over a range, the chosen figure at every point, and the optimum
// the optimiser finds over the same range, drawn as one chart.
import { $, el } from "./dom.js";
import { DISPLAY, PATH_DISPLAY, short, fmt } from "./units.js";
import { api } from "./api.js";
import { showError } from "./fields.js";
import { form, readForm } from "./form.js";
import { COLORS } from "./charts.js";

// Each stage's parameters offered to sweep, with their labels.
const SWEEP_STAGE_FIELDS = [
  ["water_volume", "water"], ["pressure", "launch pressure (absolute)"], ["dry_mass", "dry mass"],
  ["bottle_volume", "bottle volume"], ["nozzle_area", "nozzle area"], ["drag_coefficient", "drag coefficient"],
];
// The launch tube's and a parachute's, offered when the rocket has them. A parachute's
// max_deploy_speed is a study path too, but it only decides a warning, so it is not offered
// for a figure's sweep; `time` and `height` are offered under the rule that takes them.
const SWEEP_LAUNCHER_FIELDS = [
  ["tube_length", "launch tube length"], ["tube_outer_area", "launch tube outer area"],
  ["gas_volume", "launcher gas volume"],
];
// The launch and the wind, offered for every rocket.
const SWEEP_LAUNCH_PATHS = [
  ["launcher.elevation", "launch elevation"], ["launcher.azimuth", "launch azimuth"],
  ["launcher.rail_length", "rail length"], ["launcher.pad_height", "pad height"],
  ["environment.wind.speed", "wind speed"], ["environment.wind.direction", "wind direction (from)"],
];
const SWEEP_PARACHUTE_FIELDS = [
  ["drag_coefficient", "canopy C_D"], ["area", "canopy area"], ["delay", "deploy delay"],
  ["inflation_time", "inflation time"], ["time", "deploy time", "time"], ["height", "deploy height", "height"],
];
let sweepChart = null;

export function fillSweepPaths() {
  const select = $("sweep-path");
  const keep = select.value;
  const n = form.stages.length;
  const options = [];
  const before = [...select.options].map((o) => o.value).join(" ");
  if (n >= 2) options.push(["check_valve.pressure_difference", "check valve DP" + (n > 2 ? " (every valve)" : "")]);
  const rocket = readForm();
  for (let i = 1; i <= n; i++) {
    for (const [f, label] of SWEEP_STAGE_FIELDS) options.push([`stage.${i}.${f}`, `stage ${i}: ${label}`]);
    const chute = rocket.stage[i - 1].parachute;
    if (!chute) continue;
    for (const [f, label, rule] of SWEEP_PARACHUTE_FIELDS) {
      if (!rule || rule === chute.deploy) options.push([`stage.${i}.parachute.${f}`, `stage ${i} parachute: ${label}`]);
    }
  }
  if (n >= 2) options.push(["stage.*.pressure", "every stage: launch pressure"]);
  if (rocket.launcher?.tube_length !== undefined) {
    for (const [f, label] of SWEEP_LAUNCHER_FIELDS) options.push([`launcher.${f}`, label]);
  }
  options.push(...SWEEP_LAUNCH_PATHS);
  options.push(["environment.gravity", "gravity"], ["environment.temperature", "temperature"],
    ["environment.air_density", "air density"], ["simulation.dt", "Euler step dt"]);
  // Unchanged paths leave the select alone (it is refilled as the rocket is edited).
  if (options.map(([v]) => v).join(" ") === before) return;
  select.replaceChildren(...options.map(([v, t]) => el("option", { value: v, text: t })));
  if (options.some(([v]) => v === keep)) select.value = keep;
  else suggestRange();
}

// The last two keys of a path (`parachute.area` of `stage.1.parachute.area`).
const lastTwo = (path) => path.split(".").slice(-2).join(".");

// A range around the rocket's own value, in the display unit.
export function suggestRange() {
  const path = $("sweep-path").value;
  const presets = {
    water_volume: ["200 mL", "1500 mL"], pressure: ["3 atm", "10 atm"], dry_mass: ["50 g", "400 g"],
    bottle_volume: ["0.6 L", "3 L"], nozzle_area: ["5 mm2", "400 mm2"], drag_coefficient: ["0.2", "1"],
    pressure_difference: ["0 atm", "7 atm"], gravity: ["1.62", "9.81"], temperature: ["273 K", "313 K"],
    air_density: ["0.9", "1.3"], dt: ["0.0001 s", "0.002 s"],
    tube_length: ["5 cm", "50 cm"], tube_outer_area: ["0.5 cm2", "3 cm2"], gas_volume: ["0 mL", "100 mL"],
    "parachute.drag_coefficient": ["0.8", "2"], "parachute.area": ["0.02 m2", "0.5 m2"],
    "parachute.delay": ["0 s", "2 s"], "parachute.inflation_time": ["0.05 s", "1 s"],
    "parachute.time": ["0.5 s", "6 s"], "parachute.height": ["5 m", "60 m"],
    "launcher.elevation": ["45 deg", "90 deg"], "launcher.azimuth": ["0 deg", "350 deg"],
    "launcher.rail_length": ["0 m", "2 m"], "launcher.pad_height": ["0 m", "2 m"],
    "wind.speed": ["0 m/s", "8 m/s"], "wind.direction": ["0 deg", "350 deg"],
  };
  const [from, to] = presets[lastTwo(path)] ?? presets[path.split(".").pop()] ?? ["", ""];
  $("sweep-from").value = from;
  $("sweep-to").value = to;
}

export async function runSweep() {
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
    // The sweep's values are in SI; a bare number for an angle is degrees, so an angle's
    // bounds go back in radians, said.
    const bound = (v) => (sweep.unit === "rad" ? `${v} rad` : v);
    try {
      optimum = await api("/api/optimize", {
        rocket, figure, variables: [{ path, lower: bound(Math.min(sweep.rows[0].value, sweep.rows.at(-1).value)),
          upper: bound(Math.max(sweep.rows[0].value, sweep.rows.at(-1).value)) }],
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

// The last sweep and optimum, drawn again when the window is resized.
export let lastSweep = null;
export function showSweep(sweep, optimum) {
  lastSweep = [sweep, optimum];
  const [unit, factor] = PATH_DISPLAY[lastTwo(sweep.path)] ?? DISPLAY[sweep.unit] ?? [sweep.unit, 1];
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
