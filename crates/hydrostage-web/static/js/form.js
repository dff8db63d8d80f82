// The rocket form: built from a rocket in the rocket file's schema, read back into one, and
// checked by the server as the user types.
import { $, el } from "./dom.js";
import { api } from "./api.js";
import {
  STAGE_FIELDS, LAUNCHER_FIELDS, PARACHUTE_FIELDS, DEPLOY_RULES, ENV_FIELDS, WIND_FIELDS,
  WIND_PROFILES, SIM_FIELDS, MENDS, widgets, resetWidgets, fieldWidget, widgetValue, showError,
  clearErrors,
} from "./fields.js";

// The form's widgets: per stage (its parachute's among them), the launcher's, per check
// valve, the environment's and its wind's, the simulation's, the model and integrator selects
// and the mends' checkboxes.
export const form = {
  stages: [], launcher: [], valves: [], env: [], wind: null, sim: [], model: null, integrator: null,
  mends: {},
};

export function buildForm(rocket) {
  resetWidgets();
  $("rocket-name").value = rocket.name ?? "";
  widgets.set("name", { input: $("rocket-name"), msg: document.querySelector('[data-msg="name"]') });
  const stages = Array.isArray(rocket.stage) ? rocket.stage : rocket.stage ? [rocket.stage] : [{}];
  form.stages = stages.map((s, i) => stageFieldset(s, i));
  $("stages").replaceChildren(...form.stages.map((f) => f.box));
  buildLauncher(rocket.launcher ?? {});
  buildValves(rocket, stages.length);
  buildEnvironment(rocket.environment ?? {});
  buildSimulation(rocket.simulation ?? {});
  $("remove-stage").disabled = stages.length <= 1;
}

function stageFieldset(stage, i) {
  const at = `stage.${i + 1}`;
  const fields = el("div", { class: "fields" });
  const list = STAGE_FIELDS.map((spec) => {
    const [wrap, w] = fieldWidget(spec, at, stage, changed);
    fields.append(wrap);
    return w;
  });
  const title = i === 0 ? "Stage 1 (bottom, fires first)" : `Stage ${i + 1}`;
  const chute = parachuteBox(stage.parachute ?? {}, `${at}.parachute`, i);
  const box = el("fieldset", { class: "stage" }, el("legend", { text: title }), fields, chute.box);
  return { box, list, chute };
}

// A stage's parachute, folded away unless the stage has one: the deploy rule's select and
// the canopy's fields, `time` and `height` shown only under the rule that takes them.
function parachuteBox(chute, at, i) {
  const fields = el("div", { class: "fields" });
  const id = `f-stage-${i + 1}-parachute-deploy`;
  const deploy = el("select", { id });
  const rules = [...DEPLOY_RULES];
  // A rule the page does not know is offered as it is, for the server to name.
  if (chute.deploy !== undefined && !rules.some(([v]) => v === chute.deploy)) rules.push([String(chute.deploy), String(chute.deploy)]);
  for (const [v, t] of rules) deploy.append(el("option", { value: v, text: t }));
  deploy.value = chute.deploy ?? "apogee";
  const msg = el("div", { class: "msg" });
  widgets.set(`${at}.deploy`, { input: deploy, msg });
  const list = PARACHUTE_FIELDS.map((spec) => {
    const [wrap, w] = fieldWidget(spec, at, chute, changed);
    w.wrap = wrap;
    return w;
  });
  const [canopy, size, ...rest] = list;
  fields.append(canopy.wrap, size.wrap,
    el("div", { class: "field" }, el("label", { htmlFor: id, text: "Deploy" }), deploy, msg),
    ...rest.map((w) => w.wrap));
  const p = { list, deploy };
  showRuleFields(list, deploy);
  deploy.addEventListener("change", () => { showRuleFields(list, deploy); changed(); });
  p.box = el("details", { class: "parachute", open: Object.keys(chute).length > 0 },
    el("summary", { text: "Parachute" }), fields,
    el("p", { class: "hint", text: "All blank: no parachute." }));
  return p;
}

// The fields of `list` that belong to a rule (a parachute's deploy rule, the wind's profile)
// are shown only while `select` picks it.
function showRuleFields(list, select) {
  for (const w of list) w.wrap.hidden = w.spec.rule !== undefined && w.spec.rule !== select.value;
}

function buildLauncher(launcher) {
  const fields = el("div", { class: "fields" });
  form.launcher = LAUNCHER_FIELDS.map((spec) => {
    const [wrap, w] = fieldWidget(spec, "launcher", launcher, changed);
    fields.append(wrap);
    return w;
  });
  $("launcher").replaceChildren(el("legend", { text: "Launcher" }), fields,
    el("p", { class: "hint", text: "The rail's direction and length, the pad's height above the ground the rocket lands on, and a launch tube the rocket slides up; all blank: a bare vertical pad on the ground." }));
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
    const [wrap, w] = fieldWidget(spec, at, given[i] ?? {}, changed);
    fields.append(wrap);
    form.valves.push(w);
  }
  box.append(fields, el("p", { class: "hint", text: "The stages part when the upper stage's pressure leads the lower one's by DP." }));
}

function buildEnvironment(env) {
  const fields = el("div", { class: "fields" });
  form.env = ENV_FIELDS.map((spec) => {
    const [wrap, w] = fieldWidget(spec, "environment", env, changed);
    fields.append(wrap);
    return w;
  });
  form.wind = windBox(env.wind ?? {});
  $("environment").replaceChildren(el("legend", { text: "Environment" }), fields, form.wind.box);
}

// The wind, folded away unless the rocket has one: the profile's select and the wind's
// fields, `exponent` and `roughness_length` shown only under the profile that takes them.
function windBox(wind) {
  const at = "environment.wind";
  const fields = el("div", { class: "fields" });
  const id = "f-environment-wind-profile";
  const profile = el("select", { id });
  const profiles = [...WIND_PROFILES];
  // A profile the page does not know is offered as it is, for the server to name.
  if (wind.profile !== undefined && !profiles.some(([v]) => v === wind.profile)) profiles.push([String(wind.profile), String(wind.profile)]);
  for (const [v, t] of profiles) profile.append(el("option", { value: v, text: t }));
  profile.value = wind.profile ?? "uniform";
  const msg = el("div", { class: "msg" });
  widgets.set(`${at}.profile`, { input: profile, msg });
  const list = WIND_FIELDS.map((spec) => {
    const [wrap, w] = fieldWidget(spec, at, wind, changed);
    w.wrap = wrap;
    return w;
  });
  const byRule = list.filter((w) => w.spec.rule === undefined);
  fields.append(...byRule.map((w) => w.wrap),
    el("div", { class: "field" }, el("label", { htmlFor: id, text: "Profile with height" }), profile, msg),
    ...list.filter((w) => w.spec.rule !== undefined).map((w) => w.wrap));
  const p = { list, profile };
  showRuleFields(list, profile);
  profile.addEventListener("change", () => { showRuleFields(list, profile); changed(); });
  p.box = el("details", { class: "wind", open: Object.keys(wind).length > 0 },
    el("summary", { text: "Wind" }), fields,
    el("p", { class: "hint", text: "Where it blows from, as a weather report gives it; all blank: calm." }));
  return p;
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
    const [wrap, w] = fieldWidget(spec, "simulation", sim, changed);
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
export function readForm() {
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
  rocket.stage = form.stages.map((s) => {
    const stage = table(s.list);
    const chute = table(s.chute.list.filter((w) => !w.wrap.hidden));
    if (Object.keys(chute).length) stage.parachute = { deploy: s.chute.deploy.value, ...chute };
    return stage;
  });
  const launcher = table(form.launcher);
  if (Object.keys(launcher).length) rocket.launcher = launcher;
  const valves = form.valves.map((w) => table([w]));
  if (valves.length === 1) rocket.check_valve = valves[0];
  else if (valves.length > 1) rocket.check_valve = valves;
  const env = table(form.env);
  const wind = table(form.wind.list.filter((w) => !w.wrap.hidden));
  const profile = form.wind.profile.value;
  if (Object.keys(wind).length || profile !== "uniform") env.wind = { ...wind, profile };
  if (Object.keys(env).length) rocket.environment = env;
  const sim = { model: form.model.value, integrator: form.integrator.value, ...table(form.sim) };
  const mends = {};
  for (const [name, box] of Object.entries(form.mends)) if (!box.checked) mends[name] = false;
  if (Object.keys(mends).length) sim.mends = mends;
  rocket.simulation = sim;
  return rocket;
}

// Validation as the user types: the server checks the rocket 300 ms after the last key.
let checkTimer = null;
let checkSeq = 0;
export function changed() {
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
