// Presets: the server's example rockets in the toolbar's select; choosing one fills the form
// and the sweep (the preset's own sweep, or a range suggested for the parameter).
import { $, el } from "./dom.js";
import { api } from "./api.js";
import { clearErrors } from "./fields.js";
import { buildForm } from "./form.js";
import { fillSweepPaths, suggestRange } from "./sweep.js";

let presets = [];
export async function loadPresets() {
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

export function applyPreset(id) {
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
