// Downloads: the rocket as TOML (as the server resolves it), every sample as CSV, a chart as
// PNG; each a file saved by the browser and named after the rocket.
import { $, el } from "./dom.js";
import { api } from "./api.js";
import { showError, clearErrors } from "./fields.js";
import { readForm } from "./form.js";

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

export async function downloadToml() {
  try {
    const data = await api("/api/check", readForm());
    download(`${fileStem()}.toml`, new Blob([data.toml], { type: "application/toml" }));
  } catch (e) {
    clearErrors();
    showError(e, $("form-message"));
  }
}

// The whole record (every sample), not the thinned one the charts draw: every column the
// server sends, in its order (the library's names and units).
export async function downloadCsv() {
  try {
    const data = await api("/api/simulate?points=all", readForm());
    const cols = Object.keys(data.branches[0] ?? {}).filter((c) => Array.isArray(data.branches[0][c]));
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
export function downloadChartPng(chart, title, key) {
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
