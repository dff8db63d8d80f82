// Models compared: the rocket flown by every model and integrator, and by the refined model
// with each of its mends turned off, as two tables.
import { $, el } from "./dom.js";
import { fmt } from "./units.js";
import { api } from "./api.js";
import { showError } from "./fields.js";
import { readForm } from "./form.js";

export async function runCompare() {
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
