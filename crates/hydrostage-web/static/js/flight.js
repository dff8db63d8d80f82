// The flight: the rocket flown by the server, its summary cards, charts and events table.
import { $, el } from "./dom.js";
import { fmt } from "./units.js";
import { api } from "./api.js";
import { widgets, showError, clearErrors } from "./fields.js";
import { readForm } from "./form.js";
import { showCharts } from "./charts.js";

// The last answer, drawn again when the window is resized.
export let lastFlight = null;

export async function fly() {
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
