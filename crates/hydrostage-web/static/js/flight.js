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
    accelerationCard(s),
    card("Separation", sep ? `t = ${fmt(sep.time_s, 4)} s` : "none", sep ? `at ${fmt(sep.height_m)} m, ${fmt(sep.velocity_m_s)} m/s` : null),
    card("Burnout", s.burnout ? `t = ${fmt(s.burnout.time_s, 4)} s` : "–", s.burnout ? `at ${fmt(s.burnout.height_m)} m` : null),
    card("Flight time", `${fmt(s.flight_time_s)} s`, `${s.model}, ${s.integrator}`),
  ];
  if (s.rail_exit_speed_m_s !== null && s.rail_exit_speed_m_s !== undefined) {
    const exit = s.events.find((b) => b.branch === "main")?.events.find((e) => e.kind === "RailExit");
    cards.push(Object.assign(card("Off the rail", `${fmt(s.rail_exit_speed_m_s, 1)} m/s`,
      exit ? `at t = ${fmt(exit.time_s, 4)} s` : null), { id: "rail-exit" }));
  }
  const landing = landingCard(s.branches);
  if (landing) cards.push(landing);
  const where = landingPointCard(s.branches);
  if (where) cards.push(where);
  if (s.paper) {
    cards.push(card("Paper (Table 1)", `${fmt(s.paper.paper_apogee_m)} m`,
      `measured ${fmt(s.paper.measured_apogee_m)} ± ${fmt(s.paper.measured_spread_m)} m; gap ${fmt(s.paper.gap_to_paper_percent)} %`));
  }
  $("summary").replaceChildren(...cards);
  $("apogee").dataset.apogee = String(s.apogee_m);
  $("warnings").replaceChildren(...s.warnings.map((w) => el("p", { class: "warning", text: `⚠ ${w.message}` })));
}

// The largest acceleration over 1 ms (what an accelerometer reads) leads; the instantaneous
// peak, which a launch tube's or a nozzle's first instant can make far larger, is shown
// beside it when the two differ.
function accelerationCard(s) {
  const peak = s.max_acceleration_m_s2;
  const mean = s.max_acceleration_1ms_m_s2;
  const c = Number.isFinite(mean) && mean !== peak
    ? card("Max. acceleration (1 ms)", `${fmt(mean, 1)} m/s²`, `instantaneous peak ${fmt(peak, 1)} m/s²`)
    : card("Max. acceleration", `${fmt(peak, 1)} m/s²`);
  c.id = "acceleration";
  c.dataset.acceleration1ms = String(mean);
  c.dataset.accelerationPeak = String(peak);
  return c;
}

// Each branch's landing speed: the main body's as the value, the spent stages' below it.
function landingCard(branches) {
  const landed = (branches ?? []).filter((b) => Number.isFinite(b.landing_speed_m_s));
  if (!landed.length) return null;
  const [first, ...rest] = landed;
  const c = card(`Landing speed (${first.branch})`, `${fmt(first.landing_speed_m_s, 1)} m/s`,
    rest.map((b) => `${b.branch}: ${fmt(b.landing_speed_m_s, 1)} m/s`).join("; ") || null);
  c.id = "landing";
  c.dataset.landing = JSON.stringify(Object.fromEntries(landed.map((b) => [b.branch, b.landing_speed_m_s])));
  return c;
}

// Where each branch landed: the main body's range and bearing as the value, every landed
// branch's point below it. Left out when everything landed on the pad (a vertical flight in
// still air), where it would say only zeros.
function landingPointCard(branches) {
  const landed = (branches ?? []).filter((b) => Number.isFinite(b.range_m));
  if (!landed.some((b) => b.range_m > 0)) return null;
  const [first] = landed;
  const c = card(`Landing point (${first.branch})`, `${fmt(first.range_m, 1)} m at ${fmt(first.bearing_deg, 0)}°`,
    landed.map((b) => `${b.branch}: ${fmt(b.landing_x_m, 1)} m east, ${fmt(b.landing_y_m, 1)} m north`).join("; "));
  c.id = "landing-point";
  c.dataset.range = JSON.stringify(Object.fromEntries(landed.map((b) => [b.branch, b.range_m])));
  return c;
}

function showEvents(s) {
  const rows = [];
  for (const b of s.events) {
    for (const e of b.events) {
      rows.push(el("tr", {}, el("td", { text: b.branch }), el("td", { class: "text", text: e.kind }),
        el("td", { text: e.stage ?? "" }), el("td", { text: fmt(e.time_s, 4) }),
        el("td", { text: fmt(e.height_m, 3) }), el("td", { text: fmt(e.velocity_m_s, 2) }),
        el("td", { text: e.pressure_pa === undefined ? "" : fmt(e.pressure_pa / 1000, 1) }),
        el("td", { text: fmt(e.x_m, 2) }), el("td", { text: fmt(e.y_m, 2) })));
    }
  }
  const head = el("thead", {}, el("tr", {}, ...["branch", "event", "stage", "t (s)", "height (m)", "velocity (m/s)", "pressure (kPa)", "x east (m)", "y north (m)"]
    .map((h, i) => el("th", { class: i < 2 ? "text" : "", text: h }))));
  $("events").replaceChildren(head, el("tbody", {}, ...rows));
}
