// hydrostage's page: a form for the rocket, the server's answers shown as charts and tables.
// Plain JS modules, no build step. Everything is computed by the server (see README, "The web
// page"); the page only turns the form into a rocket in the rocket file's schema and draws
// answers. This is the entry module: it wires the buttons to the other modules and loads the
// Table 1 preset.
import { $ } from "./dom.js";
import { showError } from "./fields.js";
import { buildForm, readForm, changed } from "./form.js";
import { loadPresets, applyPreset } from "./presets.js";
import { lastFlight, fly } from "./flight.js";
import { showCharts } from "./charts.js";
import { downloadToml, downloadCsv } from "./downloads.js";
import { fillSweepPaths, suggestRange, runSweep, lastSweep, showSweep } from "./sweep.js";
import { runCompare } from "./compare.js";

// Stages added and removed: the form is rebuilt from the rocket it holds, with the sweep's
// parameters for the new number of stages.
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
  // A launch tube or a parachute filled in or cleared adds or drops its sweep parameters.
  for (const type of ["input", "change"]) $("rocket-form").addEventListener(type, fillSweepPaths);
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
