// The flight's charts (uPlot, loaded as a global by its own script before the modules run):
// one per quantity, with the events marked and a PNG button each.
import { $, el } from "./dom.js";
import { downloadChartPng } from "./downloads.js";

// A colour per branch, in branch order: the main branch first, then the spent stages.
export const COLORS = ["#1f6feb", "#d1495b", "#2a9d8f", "#e9a03b", "#7b4fc9"];
const EVENT_MARKS = {
  LiftOff: "L", LaunchTubeExit: "T", WaterDepleted: "W", AirDepleted: "A", Separation: "S", Apogee: "Ap",
  ParachuteDeployed: "P", ParachuteOpen: "O", Landing: "Ld", Launch: "0",
};

// The charts drawn, destroyed before the next ones are drawn.
let charts = [];

// Charts: height, velocity and acceleration against time, one series per branch, events
// marked on their branch's curve.
const QUANTITIES = [
  ["height_m", "Height", "m"],
  ["velocity_m_s", "Velocity", "m/s"],
  ["acceleration_m_s2", "Acceleration", "m/s²"],
];

export function showCharts(data) {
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
  box.append(el("p", { class: "event-legend", text: "Events: L lift-off, T off the launch tube, W water out, A air out, S separation, Ap apogee, P parachute deployed, O parachute open, Ld landing." }));
}

function drawEvents(u, branches, eventsByBranch, key) {
  const ctx = u.ctx;
  ctx.save();
  ctx.font = `${Math.round(10 * devicePixelRatio)}px sans-serif`;
  // The marks drawn, as `branch:mark` words on the chart's holder (what the browser test reads).
  const drawn = [];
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
      drawn.push(`${b.name}:${mark}`);
    }
  });
  ctx.restore();
  u.root.parentElement.dataset.marks = drawn.join(" ");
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
