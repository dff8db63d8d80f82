// The flight's charts (uPlot, loaded as a global by its own script before the modules run):
// one per quantity, with the events marked and a PNG button each; then, for a flight that
// leaves the pad's vertical, a side view and a top view.
import { $, el } from "./dom.js";
import { downloadChartPng } from "./downloads.js";

// A colour per branch, in branch order: the main branch first, then the spent stages.
export const COLORS = ["#1f6feb", "#d1495b", "#2a9d8f", "#e9a03b", "#7b4fc9"];
const EVENT_MARKS = {
  LiftOff: "L", LaunchTubeExit: "T", RailExit: "R", WaterDepleted: "W", AirDepleted: "A", Separation: "S",
  Apogee: "Ap", ParachuteDeployed: "P", ParachuteOpen: "O", Landing: "Ld", Launch: "0",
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

// A chart's holder, with its title and PNG button, appended to `box`.
function chartHolder(box, key, title) {
  const holder = el("div", { class: "chart", "data-chart": key });
  const head = el("div", { class: "chart-head" }, el("h3", { text: title }));
  const png = el("button", { type: "button", text: "PNG" });
  head.append(el("div", { class: "downloads" }, png));
  holder.append(head);
  box.append(holder);
  return [holder, png];
}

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
    const [holder, png] = chartHolder(box, key, `${title} (${unit})`);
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
  showViews(box, data, eventsByBranch, width);
  box.append(el("p", { class: "event-legend", text: "Events: L lift-off, T off the launch tube, R off the rail, W water out, A air out, S separation, Ap apogee, P parachute deployed, O parachute open, Ld landing." }));
}

// The side view (height against the distance over the ground from the pad, √(x² + y²): the
// range the summary gives at each landing, as meaningful for a vertical rail in a wind as for
// a tilted one) and the top view (the ground track, east against north at one scale, the pad
// and each landing marked). A flight that stays on the pad's vertical draws neither: a note
// says so. The paths run either way in x, so the charts are uPlot's mode 2 (a series is its
// own [x, y] pair of arrays) with a polyline of their own.
function showViews(box, data, eventsByBranch, width) {
  const leaves = data.branches.some((b) => [b.x_m, b.y_m].some((a) => (a ?? []).some((v) => v !== 0)));
  if (!leaves) {
    box.append(el("p", { id: "no-views", class: "hint", text: "No side or top view: every branch flew straight up and down over the pad." }));
    return;
  }
  const height = Math.round(Math.min(260, Math.max(170, width * 0.42)));
  const dist = (x, y) => Math.hypot(x, y);
  const side = data.branches.map((b) => [b.x_m.map((x, i) => dist(x, b.y_m[i])), b.height_m]);
  const d = extent(side.flatMap(([x]) => x));
  const z = extent(side.flatMap(([, y]) => y));
  const sideRanges = () => ({ x: [0, Math.max(d[1], 1e-3) * 1.04], y: [Math.min(0, z[0]), Math.max(z[1], 1e-3) * 1.05] });
  viewChart(box, "side_view", "Side view: height (m) against the distance from the pad (m)", {
    width, height, xLabel: "distance over the ground √(x² + y²) (m)", yLabel: "height (m)", data, tables: side,
    ranges: sideRanges,
    draw: (u) => {
      const drawn = [];
      data.branches.forEach((b, i) => {
        for (const ev of eventsByBranch.get(b.name) ?? []) {
          const mark = EVENT_MARKS[ev.kind];
          if (!mark || ev.kind === "Launch") continue;
          dot(u, dist(ev.x_m, ev.y_m), ev.height_m, COLORS[i % COLORS.length], mark);
          drawn.push(`${b.name}:${mark}`);
        }
      });
      return drawn;
    },
  });
  const top = data.branches.map((b) => [b.x_m, b.y_m]);
  const landings = (data.summary.branches ?? []).filter((b) => Number.isFinite(b.landing_x_m) && Number.isFinite(b.landing_y_m));
  const ex = extent([0, ...top.flatMap(([x]) => x), ...landings.map((b) => b.landing_x_m)]);
  const ey = extent([0, ...top.flatMap(([, y]) => y), ...landings.map((b) => b.landing_y_m)]);
  const pad = ([lo, hi]) => { const m = hi > lo ? 0.06 * (hi - lo) : 1; return [lo - m, hi + m]; };
  const [px, py] = [pad(ex), pad(ey)];
  const topHeight = Math.round(Math.min(420, Math.max(220, width * 0.6)));
  viewChart(box, "top_view", "Top view: the ground track, north (m) against east (m)", {
    width, height: topHeight, xLabel: "east x (m)", yLabel: "north y (m)", data, tables: top,
    // One scale on both axes: a metre is as long east as north (the plotting box once the
    // chart is laid out; the whole chart's size before).
    ranges: (u) => {
      const bb = u.bbox ?? {};
      const w = bb.width > 0 ? bb.width : width;
      const h = bb.height > 0 ? bb.height : topHeight;
      const per = Math.max((px[1] - px[0]) / w, (py[1] - py[0]) / h);
      const widen = ([lo, hi], n) => { const c = (lo + hi) / 2; return [c - per * n / 2, c + per * n / 2]; };
      return { x: widen(px, w), y: widen(py, h) };
    },
    draw: (u) => {
      const drawn = [];
      for (const b of landings) {
        const i = data.branches.findIndex((s) => s.name === b.branch);
        dot(u, b.landing_x_m, b.landing_y_m, COLORS[Math.max(i, 0) % COLORS.length], "Ld");
        drawn.push(`${b.branch}:Ld`);
      }
      cross(u, 0, 0);
      drawn.push("pad");
      return drawn;
    },
  });
}

// The smallest and largest finite value of `values`, as [min, max] ([0, 0] for none).
function extent(values) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  return lo <= hi ? [lo, hi] : [0, 0];
}

// One view: a chart of paths (`tables`: per branch [x[], y[]]), its scales from `ranges(u)`,
// `draw(u)` marking it and returning the marks drawn (kept as `data-marks` for the browser
// test, with each path's point count as `data-points`).
function viewChart(box, key, title, { width, height, xLabel, yLabel, data, tables, ranges, draw }) {
  const [holder, png] = chartHolder(box, key, title);
  const range = (axis) => (u) => ranges(u)[axis];
  const opts = {
    mode: 2,
    width,
    height,
    scales: { x: { time: false, auto: false, range: range("x") }, y: { auto: false, range: range("y") } },
    axes: [{ label: xLabel, size: 40 }, { label: yLabel, size: 55 }],
    legend: { show: false },
    cursor: { show: false },
    series: [null, ...data.branches.map((b, i) => ({
      label: b.name, stroke: COLORS[i % COLORS.length], width: 1.5, paths: polyline, points: { show: false },
      facets: [{ scale: "x", auto: false }, { scale: "y", auto: false }],
    }))],
    hooks: {
      // The marks drawn and the scales, on the holder (what the browser test reads).
      draw: [(u) => {
        holder.dataset.marks = draw(u).join(" ");
        holder.dataset.scales = JSON.stringify({ x: [u.scales.x.min, u.scales.x.max], y: [u.scales.y.min, u.scales.y.max], box: [u.bbox.width, u.bbox.height] });
      }],
      // The plotting box is known once the chart is laid out: the scales again from it.
      ready: [(u) => { const r = ranges(u); u.batch(() => { u.setScale("x", { min: r.x[0], max: r.x[1] }); u.setScale("y", { min: r.y[0], max: r.y[1] }); }); }],
    },
  };
  const chart = new uPlot(opts, [null, ...tables], holder);
  holder.dataset.points = JSON.stringify(Object.fromEntries(data.branches.map((b, i) => [b.name, tables[i][0].length])));
  charts.push(chart);
  png.addEventListener("click", () => downloadChartPng(chart, title, key));
}

// A series' path in the order of its points (mode 2: x goes either way).
function polyline(u, seriesIdx) {
  const [xs, ys] = u.data[seriesIdx];
  const path = new Path2D();
  for (let i = 0; i < xs.length; i++) {
    const x = u.valToPos(xs[i], "x", true);
    const y = u.valToPos(ys[i], "y", true);
    if (i === 0) path.moveTo(x, y); else path.lineTo(x, y);
  }
  return { stroke: path, fill: null, clip: null, flags: 0 };
}

// A dot in `color` at (x, y) with `mark` beside it; a cross at the pad.
function dot(u, x, y, color, mark) {
  const ctx = u.ctx;
  ctx.save();
  ctx.font = `${Math.round(10 * devicePixelRatio)}px sans-serif`;
  const cx = u.valToPos(x, "x", true);
  const cy = u.valToPos(y, "y", true);
  ctx.fillStyle = color;
  ctx.beginPath();
  ctx.arc(cx, cy, 3.5 * devicePixelRatio, 0, 2 * Math.PI);
  ctx.fill();
  ctx.fillStyle = "#1d2430";
  ctx.fillText(mark, cx + 4 * devicePixelRatio, cy - 4 * devicePixelRatio);
  ctx.restore();
}
function cross(u, x, y) {
  const ctx = u.ctx;
  const cx = u.valToPos(x, "x", true);
  const cy = u.valToPos(y, "y", true);
  const r = 6 * devicePixelRatio;
  ctx.save();
  ctx.strokeStyle = "#1d2430";
  ctx.lineWidth = 2 * devicePixelRatio;
  ctx.beginPath();
  ctx.moveTo(cx - r, cy);
  ctx.lineTo(cx + r, cy);
  ctx.moveTo(cx, cy - r);
  ctx.lineTo(cx, cy + r);
  ctx.stroke();
  ctx.font = `${Math.round(10 * devicePixelRatio)}px sans-serif`;
  ctx.fillStyle = "#1d2430";
  ctx.fillText("pad", cx + 5 * devicePixelRatio, cy + 12 * devicePixelRatio);
  ctx.restore();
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
