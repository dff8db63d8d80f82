// The form's fields: what each field is, the widget that edits it, its value as the rocket
// file takes it, and the server's messages shown beside it.
import { $, el } from "./dom.js";
import { UNITS, SI, toSI, fromSI, short, splitValue } from "./units.js";

// A field: its rocket-file key, label and kind; `modes` are the other ways to give it (gauge
// pressure, a diameter), chosen with a small select: [key, label, kind, unit shown (optional)].
export const STAGE_FIELDS = [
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
// The launcher (`[launcher]`): all blank is a bare vertical pad on the ground, no table sent.
export const LAUNCHER_FIELDS = [
  { key: "elevation", label: "Elevation (above the horizon)", kind: "angle", unit: "deg", placeholder: "90 deg" },
  { key: "azimuth", label: "Azimuth (clockwise from north)", kind: "angle", unit: "deg", placeholder: "0 deg" },
  { key: "rail_length", label: "Rail length", kind: "length", unit: "m", placeholder: "0 m" },
  { key: "pad_height", label: "Pad height", kind: "length", unit: "m", placeholder: "0 m" },
  { key: "tube_outer_diameter", label: "Launch tube outer size", kind: "length", unit: "mm",
    modes: [["tube_outer_diameter", "diameter", "length", "mm"], ["tube_outer_area", "area", "area", "mm2"]] },
  { key: "tube_length", label: "Tube length inside the rocket", kind: "length", unit: "cm" },
  { key: "gas_volume", label: "Launcher gas (bore + hose)", kind: "volume", unit: "mL", placeholder: "0 mL" },
];
// The wind (`[environment.wind]`): all blank is calm, no table sent. `profile` is a select
// (WIND_PROFILES); `exponent` and `roughness_length` are shown, and sent, only under the
// profile that takes them.
export const WIND_FIELDS = [
  { key: "speed", label: "Wind speed", kind: "speed", unit: "m/s", placeholder: "calm" },
  { key: "direction", label: "From (clockwise from north)", kind: "angle", unit: "deg", placeholder: "0 deg" },
  { key: "reference_height", label: "At height", kind: "length", unit: "m", placeholder: "10 m" },
  { key: "exponent", label: "Exponent", kind: "number", placeholder: "0.142857", rule: "power" },
  { key: "roughness_length", label: "Roughness length", kind: "length", unit: "m", placeholder: "0.03 m", rule: "log" },
];
export const WIND_PROFILES = [["uniform", "uniform"], ["power", "power law"], ["log", "log law"]];
// A stage's parachute (`[stage.parachute]`): all blank is no parachute. `deploy` is a select
// (DEPLOY_RULES); `time` and `height` are shown, and sent, only under the rule that takes them.
export const PARACHUTE_FIELDS = [
  { key: "drag_coefficient", label: "Canopy C_D", kind: "number" },
  { key: "diameter", label: "Canopy size", kind: "length", unit: "cm",
    modes: [["diameter", "diameter", "length", "cm"], ["area", "area", "area", "m2"]] },
  { key: "time", label: "Deploy at (after lift-off)", kind: "time", unit: "s", rule: "time" },
  { key: "height", label: "Deploy at height (descending)", kind: "length", unit: "m", rule: "height" },
  { key: "delay", label: "Delay", kind: "time", unit: "s", placeholder: "0 s" },
  { key: "inflation_time", label: "Inflation time", kind: "time", unit: "s", placeholder: "0.2 s" },
  { key: "max_deploy_speed", label: "Max. deploy speed (warns)", kind: "speed", unit: "m/s", placeholder: "none" },
];
export const DEPLOY_RULES = [["apogee", "at apogee"], ["separation", "at separation"],
  ["time", "at a time"], ["height", "at a height"]];
export const ENV_FIELDS = [
  { key: "ambient_pressure", label: "Ambient pressure", kind: "pressure", unit: "Pa", placeholder: "101325 Pa" },
  { key: "air_density", label: "Air density", kind: "density", unit: "kg/m3", placeholder: "1.1839" },
  { key: "water_density", label: "Water density", kind: "density", unit: "kg/m3", placeholder: "997" },
  { key: "gravity", label: "Gravity", kind: "acceleration", unit: "m/s2", placeholder: "9.81" },
  { key: "temperature", label: "Temperature", kind: "temperature", unit: "C", placeholder: "25 C" },
  { key: "heat_capacity_ratio", label: "Heat-capacity ratio k", kind: "number", placeholder: "1.4" },
  { key: "gas_constant", label: "Gas constant R", kind: "gas", placeholder: "287.05" },
];
export const SIM_FIELDS = [
  { key: "dt", label: "Euler step dt", kind: "time", unit: "ms", placeholder: "0.5 ms" },
  { key: "t_max", label: "Longest flight t_max", kind: "time", unit: "s", placeholder: "60 s" },
  { key: "rtol", label: "rtol (dopri5)", kind: "number", placeholder: "model default" },
  { key: "atol", label: "atol (dopri5)", kind: "number", placeholder: "model default" },
  { key: "output_interval", label: "Sample every", kind: "time", unit: "ms", placeholder: "every step" },
  { key: "max_steps", label: "Most steps", kind: "number", placeholder: "server's limit" },
  { key: "polytropic_exponent", label: "Polytropic n (refined)", kind: "number", placeholder: "k" },
  { key: "quasi_steady_time", label: "Quasi-steady time (refined)", kind: "time", unit: "ms", placeholder: "1 ms" },
];
export const MENDS = ["no_jet_pressure_thrust", "unsteady_outflow", "discharge_coefficient",
  "polytropic_gas", "compressible_air_phase", "air_mass", "exact_separation"];

// Every widget by the dotted keys the server may name in an error; a new map for every form
// built (resetWidgets), as the old form's widgets are gone.
export let widgets = new Map();
export function resetWidgets() {
  widgets = new Map();
}

// One labelled input with a unit select (and a mode select for alternatives). `at` is the
// key prefix (`stage.2`, `environment`); `table` the rocket file's table that holds the value;
// `onChange` is called on every edit (the form validates then).
export function fieldWidget(spec, at, table, onChange) {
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
  const modeUnit = spec.modes?.find(([k]) => k === key)?.[3];
  const preferred = modeUnit ?? (kind === spec.kind ? spec.unit : kind === "length" ? "mm" : undefined);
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
    fillUnits(w.unitSelect, kind, unit ?? modeUnit ?? (kind === spec.kind ? spec.unit : SI[kind]));
    w.unitSelect.dataset.last = w.unitSelect.value;
    // Changing the unit keeps the quantity: the number is converted.
    w.unitSelect.addEventListener("change", () => {
      const x = Number(input.value);
      const from = w.unitSelect.dataset.last;
      if (input.value.trim() !== "" && Number.isFinite(x) && Number.isFinite(UNITS[w.kind][from])) {
        input.value = short(fromSI(toSI(x, from, w.kind), w.unitSelect.value, w.kind));
      }
      w.unitSelect.dataset.last = w.unitSelect.value;
      onChange();
    });
  }
  if (w.modeSelect) {
    w.modeSelect.addEventListener("change", () => {
      const mode = spec.modes.find(([k]) => k === w.modeSelect.value);
      w.key = mode[0];
      if (w.kind !== mode[2]) {
        w.kind = mode[2];
        input.value = "";
        fillUnits(w.unitSelect, w.kind, mode[3] ?? (w.kind === "length" ? "mm" : spec.unit));
        w.unitSelect.dataset.last = w.unitSelect.value;
      }
      onChange();
    });
  }
  input.addEventListener("input", onChange);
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
export function widgetValue(w) {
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

// Shows `error` next to its field (or in `box` when no field of the form has that key).
export function showError(error, box) {
  const w = error.field ? widgets.get(error.field) : null;
  if (w) {
    w.msg.textContent = error.message;
    w.input.classList?.add("invalid");
  } else {
    box.textContent = error.field ? `${error.field}: ${error.message}` : error.message;
  }
}

export function clearErrors() {
  for (const w of widgets.values()) {
    w.msg.textContent = "";
    w.input.classList?.remove("invalid");
  }
  $("form-message").textContent = "";
}
