// The web page end to end, in a real headless browser: Debian's chromium driven by
// playwright-core. It starts the release binary's `serve` on a free port, loads the Table 1
// preset and flies it, compares the apogee shown with `hydrostage simulate --format json`,
// checks that the charts drew and that every page module loaded as JavaScript, types an invalid value and reads the server's message next
// to the field (the same message `hydrostage check` prints for that rocket file), and runs
// a sweep. A second test fills in a launch tube and a parachute on each stage, flies them,
// finds their events in the table and on the charts and the figures the CLI gives for the
// rocket the page downloads, and sweeps the tube's length. A third draws the side and top
// views of the Table 1 answer moved off the pad's vertical (a flight straight up has neither);
// a fourth, skipped until the 3-D flight lands, flies a 45° launch from the form. Screenshots
// (desktop and phone widths) are kept under target/e2e/.
//
// Run by scripts/test-web (HYDROSTAGE_BIN: the binary; CHROMIUM: the browser).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { spawn, execFileSync, spawnSync } from "node:child_process";
import { mkdtempSync, mkdirSync, readdirSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, "../../../..");
const bin = process.env.HYDROSTAGE_BIN ?? path.join(root, "target/release/hydrostage");
const browserPath = process.env.CHROMIUM ?? "/usr/bin/chromium";
const artefacts = path.join(root, "target/e2e");
const FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
  "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic"];

let server;
let url;
let context;
let profile;

// Starts `hydrostage serve --port 0` and reads the URL it prints.
function startServer() {
  return new Promise((resolve, reject) => {
    const child = spawn(bin, ["serve", "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
    let out = "";
    const timer = setTimeout(() => reject(new Error(`no URL from serve: ${out}`)), 20000);
    child.stdout.on("data", (chunk) => {
      out += chunk;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m) {
        clearTimeout(timer);
        resolve([child, m[0]]);
      }
    });
    child.on("exit", (code) => reject(new Error(`serve exited with ${code}: ${out}`)));
  });
}

before(async () => {
  mkdirSync(artefacts, { recursive: true });
  [server, url] = await startServer();
  profile = mkdtempSync(path.join(tmpdir(), "hydrostage-chromium-"));
  // A persistent context is how playwright takes a --user-data-dir: a fresh one here.
  context = await chromium.launchPersistentContext(profile, {
    executablePath: browserPath, headless: true, args: FLAGS, viewport: { width: 1280, height: 900 },
  });
});

after(async () => {
  await context?.close();
  server?.kill("SIGINT");
  if (profile) rmSync(profile, { recursive: true, force: true });
});

// Pixels of `rgb` on the chart's canvas: the curves' colour, so axes and grid do not count.
async function pixelsOfColour(page, chart, [r, g, b]) {
  return page.evaluate(([selector, r, g, b]) => {
    const canvas = document.querySelector(`${selector} canvas`);
    const { data } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
    let n = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (Math.abs(data[i] - r) < 40 && Math.abs(data[i + 1] - g) < 40 && Math.abs(data[i + 2] - b) < 40 && data[i + 3] > 200) n++;
    }
    return n;
  }, [chart, r, g, b]);
}

test("the page flies Table 1 as the CLI does, draws it, names a bad field and sweeps", async () => {
  const page = context.pages()[0] ?? (await context.newPage());
  const problems = [];
  page.on("pageerror", (e) => problems.push(e.message));
  // The browser logs every 4xx answer; a 422 is the API's answer to the invalid value below.
  page.on("console", (m) => {
    if (m.type() === "error" && !m.text().includes("status of 422")) problems.push(m.text());
  });
  // No request may leave this server: the page and its chart library are embedded.
  page.on("request", (r) => { if (!r.url().startsWith(url)) problems.push(`off-site request ${r.url()}`); });
  // The page's ES modules as the browser got them: path → [status, content type].
  const modules = new Map();
  page.on("response", (r) => {
    const { pathname } = new URL(r.url());
    if (pathname.startsWith("/js/")) modules.set(pathname, [r.status(), r.headers()["content-type"]]);
  });

  await page.goto(url);
  await page.waitForSelector("body[data-ready=true]");
  // Every module under static/js was loaded from the binary, as JavaScript (a browser runs a
  // module only with a JavaScript content type), and no other.
  const moduleFiles = readdirSync(path.join(root, "crates/hydrostage-web/static/js"))
    .filter((f) => f.endsWith(".js")).map((f) => `/js/${f}`).sort();
  assert.ok(moduleFiles.includes("/js/main.js"), moduleFiles.join(" "));
  assert.deepEqual([...modules.keys()].sort(), moduleFiles, "the page loaded every module");
  for (const [p, [status, type]] of modules) {
    assert.equal(status, 200, p);
    assert.equal(type, "text/javascript; charset=utf-8", p);
  }

  // Load another preset, then the Table 1 one, and fly it.
  await page.selectOption("#preset", "single-stage");
  await page.waitForFunction(() => document.querySelector("#rocket-name").value === "2 L soda bottle");
  await page.selectOption("#preset", "table1");
  await page.waitForFunction(() => document.querySelector("#rocket-name").value === "Chang & Weng, Table 1");
  await page.click("#run");
  await page.waitForFunction(() => document.querySelector("#summary").textContent.includes("Paper (Table 1)"));

  const cli = JSON.parse(execFileSync(bin, ["simulate", "--format", "json"], { encoding: "utf8" }));
  const shown = await page.getAttribute("#apogee", "data-apogee");
  assert.equal(Number(shown), cli.apogee_m, "the page's apogee is the CLI's, to the last bit");
  const text = await page.textContent("#apogee .value");
  assert.equal(text, `${cli.apogee_m.toFixed(2)} m`);

  // Three charts, each with the main branch's curve (blue) and the spent stage's (red).
  for (const key of ["height_m", "velocity_m_s", "acceleration_m_s2"]) {
    const selector = `.chart[data-chart="${key}"]`;
    assert.ok(await pixelsOfColour(page, selector, [31, 111, 235]) > 100, `${key}: main branch drawn`);
    assert.ok(await pixelsOfColour(page, selector, [209, 73, 91]) > 30, `${key}: spent stage drawn`);
  }
  // Straight up in still air: no side or top view, a note saying why, no landing point.
  assert.equal(await page.locator('.chart[data-chart="side_view"], .chart[data-chart="top_view"]').count(), 0);
  assert.match(await page.textContent("#no-views"), /straight up and down over the pad/);
  assert.equal(await page.locator("#landing-point").count(), 0);
  const eventRows = await page.locator("#events tbody tr").count();
  const cliEvents = cli.events.reduce((n, b) => n + b.events.length, 0);
  assert.equal(eventRows, cliEvents, "one row per event of every branch");
  await page.screenshot({ path: path.join(artefacts, "page-desktop.png"), fullPage: true });

  // Downloads: the rocket as TOML (the same rocket), every sample as CSV, a chart as PNG.
  const saved = async (click) => {
    const [download] = await Promise.all([page.waitForEvent("download"), page.click(click)]);
    const file = path.join(artefacts, download.suggestedFilename());
    await download.saveAs(file);
    return [download.suggestedFilename(), readFileSync(file)];
  };
  const [tomlName, tomlFile] = await saved("#download-toml");
  assert.equal(tomlName, "Chang-Weng-Table-1.toml");
  const fromPage = spawnSync(bin, ["check", path.join(artefacts, tomlName)], { encoding: "utf8" });
  const fromExample = spawnSync(bin, ["check", path.join(root, "examples/chang-weng-table1.toml")], { encoding: "utf8" });
  assert.equal(fromPage.status, 0, fromPage.stderr + tomlFile);
  // The first line names the file; the rest is the resolved rocket.
  const resolved = (out) => out.split("\n").slice(1).join("\n");
  assert.equal(resolved(fromPage.stdout), resolved(fromExample.stdout), "the downloaded TOML is the Table 1 rocket");
  const [, csv] = await saved("#download-csv");
  const rows = csv.toString().trim().split("\n");
  assert.equal(rows[0], "branch,time_s,height_m,velocity_m_s,acceleration_m_s2,mass_kg,thrust_n,drag_n,x_m,y_m,vx_m_s,vy_m_s");
  const steps = cli.stats.steps;
  assert.ok(rows.length - 1 >= steps, `${rows.length - 1} rows for ${steps} steps: every sample`);
  const [pngName, png] = await saved('.chart[data-chart="height_m"] button');
  assert.match(pngName, /height_m\.png$/);
  assert.deepEqual([...png.subarray(0, 8)], [137, 80, 78, 71, 13, 10, 26, 10], "a PNG file");

  // An invalid value: more water than the bottle holds. The message appears beside the
  // field and is the one `hydrostage check` gives for the same rocket file.
  const water = page.locator("#f-stage-1-water_volume");
  await water.fill("3000");
  const message = page.locator('.field:has(#f-stage-1-water_volume) .msg');
  await message.filter({ hasText: /./ }).waitFor();
  const pageMessage = await message.textContent();
  const dir = mkdtempSync(path.join(tmpdir(), "hydrostage-e2e-"));
  const toml = readFileSync(path.join(root, "examples/chang-weng-table1.toml"), "utf8")
    .replace('water_volume = "600 mL"', 'water_volume = "3000 mL"');
  writeFileSync(path.join(dir, "bad.toml"), toml);
  const check = spawnSync(bin, ["check", path.join(dir, "bad.toml")], { encoding: "utf8" });
  rmSync(dir, { recursive: true, force: true });
  assert.notEqual(check.status, 0);
  assert.match(check.stderr, /stage\.1\.water_volume/);
  assert.ok(check.stderr.includes(pageMessage.trim()), `CLI: ${check.stderr}\npage: ${pageMessage}`);
  assert.equal(await water.getAttribute("class"), "invalid");
  await page.screenshot({ path: path.join(artefacts, "page-invalid.png") });
  await water.fill("600");
  await page.waitForFunction(() =>
    document.querySelector(".field:has(#f-stage-1-water_volume) .msg").textContent === "");

  // A sweep of the first stage's water, with the optimum marked.
  await page.selectOption("#sweep-path", "stage.1.water_volume");
  await page.fill("#sweep-from", "200 mL");
  await page.fill("#sweep-to", "1500 mL");
  await page.fill("#sweep-points", "14");
  await page.click("#run-sweep");
  await page.waitForSelector('#sweep-chart[data-points="14"]');
  const result = await page.textContent("#sweep-result");
  assert.match(result, /best of the sweep: \d/);
  assert.match(result, /optimum \(brent/);
  assert.ok(await pixelsOfColour(page, "#sweep-chart", [31, 111, 235]) > 50, "sweep curve drawn");

  await page.click("#run-compare");
  await page.waitForSelector("#compare tbody tr");
  assert.equal(await page.locator("#compare tbody").first().locator("tr").count(), 5);
  await page.screenshot({ path: path.join(artefacts, "page-desktop-studies.png"), fullPage: true });

  // The phone-sized screen: one column, nothing wider than the screen.
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(400);
  await page.screenshot({ path: path.join(artefacts, "page-phone.png"), fullPage: true });
  await page.screenshot({ path: path.join(artefacts, "page-phone-top.png") });
  await page.locator("#sweep-panel").scrollIntoViewIfNeeded();
  await page.screenshot({ path: path.join(artefacts, "page-phone-sweep.png") });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 0, `the page is ${overflow} px wider than a phone`);

  assert.deepEqual(problems, []);
});

test("the page flies a launch tube and parachutes, marks their events and sweeps the tube", async () => {
  const page = await context.newPage();
  const problems = [];
  page.on("pageerror", (e) => problems.push(e.message));
  // A 422 is the check's answer while the rocket is half typed (a tube with no length yet).
  page.on("console", (m) => {
    if (m.type() === "error" && !m.text().includes("status of 422")) problems.push(m.text());
  });
  await page.goto(url);
  await page.waitForSelector("body[data-ready=true]");
  // Table 1 has no tube and no parachute: no launcher table is sent, the parachutes are
  // folded away, and no tube or parachute parameter is offered to sweep (the launch angles,
  // the rail and the pad are, for every rocket).
  const sweepPaths = () => page.$$eval("#sweep-path option", (os) => os.map((o) => o.value));
  const tubePaths = ["launcher.tube_length", "launcher.tube_outer_area", "launcher.gas_volume"];
  assert.ok(!(await sweepPaths()).some((p) => tubePaths.includes(p) || p.includes(".parachute.")));
  assert.equal(await page.locator("details.parachute[open]").count(), 0);

  await page.fill("#f-launcher-tube_outer_diameter", "15");
  assert.equal(await page.inputValue('.field:has(#f-launcher-tube_outer_diameter) .inputs select'), "mm");
  await page.fill("#f-launcher-tube_length", "30");
  assert.equal(await page.inputValue('.field:has(#f-launcher-tube_length) .inputs select'), "cm");
  const chutes = page.locator("details.parachute summary");
  assert.equal(await chutes.count(), 2, "a parachute section per stage");
  await chutes.nth(0).click();
  await page.fill("#f-stage-1-parachute-drag_coefficient", "1.5");
  await page.fill("#f-stage-1-parachute-diameter", "35");
  // The deploy rule shows the time or the height only where it takes one.
  const shown = async () => [await page.isVisible("#f-stage-1-parachute-time"), await page.isVisible("#f-stage-1-parachute-height")];
  assert.deepEqual(await shown(), [false, false], "apogee takes neither");
  await page.selectOption("#f-stage-1-parachute-deploy", "time");
  assert.deepEqual(await shown(), [true, false]);
  await page.selectOption("#f-stage-1-parachute-deploy", "height");
  assert.deepEqual(await shown(), [false, true]);
  await page.selectOption("#f-stage-1-parachute-deploy", "separation");
  assert.deepEqual(await shown(), [false, false]);
  await page.fill("#f-stage-1-parachute-delay", "0.3");
  await chutes.nth(1).click();
  await page.fill("#f-stage-2-parachute-drag_coefficient", "1.5");
  await page.fill("#f-stage-2-parachute-diameter", "30");
  // The server checks the rocket as it is typed: nothing to say about this one.
  await page.waitForTimeout(800);
  const messages = await page.$$eval("#rocket-form .msg, #form-message", (ms) => ms.map((m) => m.textContent).join(""));
  assert.equal(messages, "", "the rocket is valid");
  const paths = await sweepPaths();
  for (const p of ["launcher.tube_length", "launcher.tube_outer_area", "launcher.gas_volume",
    "stage.1.parachute.area", "stage.1.parachute.delay", "stage.2.parachute.drag_coefficient"]) {
    assert.ok(paths.includes(p), `${p} offered to sweep`);
  }
  assert.ok(!paths.includes("stage.2.parachute.time"), "a deploy time only under the time rule");

  await page.click("#run");
  await page.waitForFunction(() => document.querySelector("#events").textContent.includes("LaunchTubeExit"));
  const rows = await page.$$eval("#events tbody tr", (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  const has = (branch, kind, stage) => rows.some((r) => r[0] === branch && r[1] === kind && r[2] === stage);
  assert.ok(has("main", "LaunchTubeExit", ""), "the tube's exit in the main branch");
  assert.ok(rows.find((r) => r[1] === "LaunchTubeExit")[6] !== "", "with its pressure");
  for (const [branch, stage] of [["main", "2"], ["spent-stage-1", "1"]]) {
    assert.ok(has(branch, "ParachuteDeployed", stage), `${branch}: stage ${stage}'s parachute deployed`);
    assert.ok(has(branch, "ParachuteOpen", stage), `${branch}: stage ${stage}'s parachute open`);
  }
  // Marked on the charts like the other events.
  for (const key of ["height_m", "velocity_m_s"]) {
    const marks = (await page.getAttribute(`.chart[data-chart="${key}"]`, "data-marks")).split(" ");
    for (const m of ["main:T", "main:P", "main:O", "spent-stage-1:P", "spent-stage-1:O"]) {
      assert.ok(marks.includes(m), `${key}: ${m} in ${marks.join(" ")}`);
    }
  }
  assert.match(await page.textContent(".event-legend"), /T off the launch tube.*P parachute deployed, O parachute open/);

  // The figures are the CLI's for the rocket the page downloads.
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#download-toml")]);
  const file = path.join(artefacts, "tube-parachutes.toml");
  await download.saveAs(file);
  const cli = JSON.parse(execFileSync(bin, ["simulate", file, "--format", "json"], { encoding: "utf8" }));
  assert.equal(Number(await page.getAttribute("#apogee", "data-apogee")), cli.apogee_m);
  assert.equal(Number(await page.getAttribute("#acceleration", "data-acceleration1ms")), cli.max_acceleration_1ms_m_s2);
  assert.equal(Number(await page.getAttribute("#acceleration", "data-acceleration-peak")), cli.max_acceleration_m_s2);
  const label = await page.textContent("#acceleration .label");
  assert.equal(label, cli.max_acceleration_1ms_m_s2 === cli.max_acceleration_m_s2 ? "Max. acceleration" : "Max. acceleration (1 ms)");
  const landing = JSON.parse(await page.getAttribute("#landing", "data-landing"));
  const cliLanding = Object.fromEntries(cli.branches.filter((b) => b.landing_speed_m_s !== null).map((b) => [b.branch, b.landing_speed_m_s]));
  assert.deepEqual(landing, cliLanding);
  assert.deepEqual(Object.keys(landing).sort(), ["main", "spent-stage-1"]);
  assert.equal(await page.textContent("#landing .value"), `${cli.branches[0].landing_speed_m_s.toFixed(1)} m/s`);
  await page.screenshot({ path: path.join(artefacts, "page-tube-parachutes.png"), fullPage: true });

  // A sweep of the tube's length.
  await page.selectOption("#sweep-path", "launcher.tube_length");
  await page.fill("#sweep-from", "10 cm");
  await page.fill("#sweep-to", "50 cm");
  await page.fill("#sweep-points", "5");
  await page.click("#run-sweep");
  await page.waitForSelector('#sweep-chart[data-points="5"]');
  assert.match(await page.textContent("#sweep-result"), /best of the sweep: [\d.]+ cm/);

  // All blank again: a bare pad, its tube's parameters gone from the sweep.
  await page.fill("#f-launcher-tube_outer_diameter", "");
  await page.fill("#f-launcher-tube_length", "");
  assert.ok(!(await sweepPaths()).some((p) => tubePaths.includes(p)));
  await page.click("#run");
  await page.waitForFunction(() => !document.querySelector("#events").textContent.includes("LaunchTubeExit"));
  assert.deepEqual(problems, []);
  await page.close();
});

// What the views show of a flight that leaves the pad's vertical, whatever flies it: the Table 1
// answer the page holds, its branches moved east (the main body 3 m a second, and 1 m south; the
// spent stage 2 m a second) and its events and landings with them, drawn by the page's own
// charts module.
test("the side and top views draw each branch's track, its events, its landing and the pad", async () => {
  const page = await context.newPage();
  const problems = [];
  page.on("pageerror", (e) => problems.push(e.message));
  page.on("console", (m) => { if (m.type() === "error") problems.push(m.text()); });
  await page.goto(url);
  await page.waitForSelector("body[data-ready=true]");
  const lengths = await page.evaluate(async () => {
    const { lastFlight } = await import("/js/flight.js");
    const { showCharts } = await import("/js/charts.js");
    const data = structuredClone(lastFlight);
    const drift = { main: [3, -1], "spent-stage-1": [2, 0] };
    for (const b of data.branches) {
      const [east, north] = drift[b.name];
      b.x_m = b.time_s.map((t) => east * t);
      b.y_m = b.time_s.map((t) => north * t);
    }
    for (const group of data.summary.events) {
      const [east, north] = drift[group.branch];
      for (const e of group.events) Object.assign(e, { x_m: east * e.time_s, y_m: north * e.time_s });
    }
    for (const b of data.summary.branches) {
      const [east, north] = drift[b.branch];
      Object.assign(b, { landing_x_m: east * b.end_time_s, landing_y_m: north * b.end_time_s });
    }
    showCharts(data);
    return Object.fromEntries(data.branches.map((b) => [b.name, b.time_s.length]));
  });
  // uPlot draws on the next frame.
  await page.waitForSelector('.chart[data-chart="side_view"][data-marks]');
  await page.waitForSelector('.chart[data-chart="top_view"][data-marks]');
  const drawn = await page.evaluate(() => {
    const attr = (key, name) => document.querySelector(`.chart[data-chart="${key}"]`).dataset[name];
    return {
      sidePoints: JSON.parse(attr("side_view", "points")), topPoints: JSON.parse(attr("top_view", "points")),
      sideMarks: attr("side_view", "marks").split(" "), topMarks: attr("top_view", "marks").split(" "),
      scales: JSON.parse(attr("top_view", "scales")), note: document.querySelector("#no-views"),
    };
  });
  assert.deepEqual(drawn.sidePoints, lengths, "every sample of each branch in the side view");
  assert.deepEqual(drawn.topPoints, lengths, "and in the top view");
  for (const m of ["main:L", "main:S", "main:Ap", "main:Ld", "spent-stage-1:Ap", "spent-stage-1:Ld"]) {
    assert.ok(drawn.sideMarks.includes(m), `side view: ${m} in ${drawn.sideMarks.join(" ")}`);
  }
  assert.deepEqual(drawn.topMarks.sort(), ["main:Ld", "pad", "spent-stage-1:Ld"]);
  // One scale: a metre spans as many pixels east as north (to the pixel's rounding).
  const { x, y, box } = drawn.scales;
  const [sx, sy] = [(x[1] - x[0]) / box[0], (y[1] - y[0]) / box[1]];
  assert.ok(Math.abs(sx - sy) <= 0.01 * sx, `${sx} m/px east, ${sy} m/px north`);
  assert.equal(drawn.note, null, "no note when there are views");
  for (const key of ["side_view", "top_view"]) {
    const selector = `.chart[data-chart="${key}"]`;
    assert.ok(await pixelsOfColour(page, selector, [31, 111, 235]) > 100, `${key}: main branch drawn`);
    assert.ok(await pixelsOfColour(page, selector, [209, 73, 91]) > 30, `${key}: spent stage drawn`);
  }
  await page.screenshot({ path: path.join(artefacts, "page-views.png"), fullPage: true });
  assert.deepEqual(problems, []);
  await page.close();
});

// A 45° launch to the east from the form: the top view gets the main body's track, east of
// the pad, and the landing point card says where it came down.
test("a launch at 45 degrees to the east draws its ground track", async () => {
  const page = await context.newPage();
  const problems = [];
  page.on("pageerror", (e) => problems.push(e.message));
  page.on("console", (m) => {
    if (m.type() === "error" && !m.text().includes("status of 422")) problems.push(m.text());
  });
  await page.goto(url);
  await page.waitForSelector("body[data-ready=true]");
  await page.fill("#f-launcher-elevation", "45");
  assert.equal(await page.inputValue('.field:has(#f-launcher-elevation) .inputs select'), "deg");
  await page.fill("#f-launcher-azimuth", "90");
  await page.click("#run");
  await page.waitForSelector('.chart[data-chart="top_view"]');
  const points = JSON.parse(await page.getAttribute('.chart[data-chart="top_view"]', "data-points"));
  assert.ok(points.main > 100, `top view: ${JSON.stringify(points)}`);
  assert.ok(await pixelsOfColour(page, '.chart[data-chart="top_view"]', [31, 111, 235]) > 100, "main track drawn");
  const range = JSON.parse(await page.getAttribute("#landing-point", "data-range"));
  assert.ok(range.main > 1, JSON.stringify(range));
  // The figures are the CLI's for the rocket the page downloads.
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#download-toml")]);
  const file = path.join(artefacts, "east-45.toml");
  await download.saveAs(file);
  const cli = JSON.parse(execFileSync(bin, ["simulate", file, "--format", "json"], { encoding: "utf8" }));
  assert.equal(range.main, cli.branches[0].range_m);
  assert.ok(cli.branches[0].landing_x_m > 0 && Math.abs(cli.branches[0].bearing_deg - 90) < 1e-6);
  await page.screenshot({ path: path.join(artefacts, "page-east-45.png"), fullPage: true });
  // The launch and the wind are offered to sweep: the elevation, shown in degrees.
  const offered = await page.$$eval("#sweep-path option", (os) => os.map((o) => o.value));
  for (const p of ["launcher.elevation", "launcher.azimuth", "launcher.rail_length", "launcher.pad_height",
    "environment.wind.speed", "environment.wind.direction"]) assert.ok(offered.includes(p), p);
  await page.selectOption("#sweep-path", "launcher.elevation");
  assert.equal(await page.inputValue("#sweep-from"), "45 deg");
  await page.fill("#sweep-points", "5");
  await page.click("#run-sweep");
  await page.waitForSelector('#sweep-chart[data-points="5"]');
  assert.match(await page.textContent("#sweep-result"), /best of the sweep: \d+(\.\d+)? deg/);
  assert.deepEqual(problems, []);
  await page.close();
});
