// End-to-end test of the `moving-mass serve` page in Debian's headless Chromium, driven by
// playwright-core. It starts the command line tool's server on a free loopback port, loads
// the page, picks an example, moves the t_d slider with the keyboard, and checks that the
// dynamic-deflection plot and the displayed Region-2 rms change and equal the API's numbers
// for the scenario the page shows; then it runs a tune and checks the table and the pinned
// recommendation. Any browser console error or page error fails the test. Screenshots go to
// target/e2e/ of the repository.
//
// Usage: node e2e.mjs [path/to/moving-mass]   (default: target/release/moving-mass)
// Environment: CHROMIUM (default /usr/bin/chromium).

import { spawn } from "node:child_process";
import { mkdirSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const root = resolve(dirname(fileURLToPath(import.meta.url)), "../../..");
const bin = resolve(process.argv[2] || join(root, "target/release/moving-mass"));
const shots = join(root, "target/e2e");
mkdirSync(shots, { recursive: true });

let passed = 0;
let failed = 0;
function check(name, ok, detail = "") {
  if (ok) passed += 1;
  else failed += 1;
  console.log(`${ok ? "ok  " : "FAIL"} ${name}${detail ? `: ${detail}` : ""}`);
}

function startServer() {
  return new Promise((resolveUrl, reject) => {
    const child = spawn(bin, ["serve", "--port", "0"], { stdio: ["ignore", "pipe", "pipe"] });
    child.stderr.on("data", (d) => process.stderr.write(d));
    let out = "";
    const timer = setTimeout(() => reject(new Error(`no URL from ${bin} serve within 20 s`)), 20000);
    child.on("error", reject);
    child.on("exit", (code) => reject(new Error(`${bin} serve exited with ${code}`)));
    child.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/http:\/\/[^\s/]+\//);
      if (m) {
        clearTimeout(timer);
        resolveUrl({ child, url: m[0] });
      }
    });
  });
}

async function postJson(url, body) {
  const res = await fetch(url, { method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body) });
  if (!res.ok) throw new Error(`${url}: HTTP ${res.status} ${await res.text()}`);
  return res.json();
}

// Waits until the page has finished `count` or more simulations and none for `quietMs`.
async function settled(page, atLeast, quietMs = 400) {
  await page.waitForFunction((n) => Number(document.body.dataset.updates || 0) >= n, atLeast, { timeout: 30000 });
  let last = await page.evaluate(() => document.body.dataset.updates);
  for (;;) {
    await page.waitForTimeout(quietMs);
    const now = await page.evaluate(() => document.body.dataset.updates);
    const busy = await page.evaluate(() => state.busy || state.again);
    if (now === last && !busy) return Number(now);
    last = now;
  }
}

const { child, url } = await startServer();
const profile = mkdtempSync(join(tmpdir(), "mm-e2e-chromium-"));
const consoleErrors = [];
let context = null;
try {
  // A fresh profile directory (Playwright passes it as --user-data-dir).
  context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    viewport: { width: 1400, height: 1100 },
    args: [
      "--headless",
      "--no-sandbox",
      "--disable-gpu",
      "--disable-quic",
      "--no-first-run",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
    ],
  });
  const page = context.pages()[0] || (await context.newPage());
  page.on("console", (m) => {
    if (m.type() === "error") consoleErrors.push(m.text());
  });
  page.on("pageerror", (e) => consoleErrors.push(String(e)));

  await page.goto(url);
  await settled(page, 1);
  check("the page loads and simulates the default example", true, await page.textContent("#status"));

  // Pick an example: the paper's Table 2 shaped move (nodal, t_a = t_d = 0.5 s).
  const before = Number(await page.evaluate(() => document.body.dataset.updates));
  await page.selectOption("#example", "table2-shaped");
  let n = await settled(page, before + 1);
  const toml0 = await page.inputValue("#toml");
  check("picking an example loads it", /decel_time = 0\.5\b/.test(toml0), "decel_time = 0.5 in the raw TOML");
  await page.waitForFunction(() => document.body.dataset.slowUpdates !== undefined, null, { timeout: 30000 });
  await page.screenshot({ path: join(shots, "page.png"), fullPage: true });
  const rms0 = await page.getAttribute("#rms-residual", "data-value");
  const text0 = await page.textContent("#rms-residual");
  const plot0 = await page.locator("#plot-dynamic canvas").screenshot();

  // Move the t_d slider: 20 key presses of one step (t_m/600 = 0.005 s) each, +0.1 s.
  await page.focus("#slider-profile-decel_time");
  for (let i = 0; i < 20; i++) await page.keyboard.press("ArrowRight");
  n = await settled(page, n + 1);
  const toml1 = await page.inputValue("#toml");
  const td1 = Number(toml1.match(/decel_time = ([0-9.e-]+)/)[1]);
  check("the slider moved t_d", Math.abs(td1 - 0.6) < 1e-9, `t_d = ${td1} s`);
  const rms1 = await page.getAttribute("#rms-residual", "data-value");
  const text1 = await page.textContent("#rms-residual");
  const plot1 = await page.locator("#plot-dynamic canvas").screenshot();
  check("the displayed Region-2 rms changed", rms1 !== rms0 && text1 !== text0, `${text0} -> ${text1}`);
  check("the dynamic-deflection plot changed", !plot0.equals(plot1));
  const lastMs = Number(await page.evaluate(() => document.body.dataset.lastMs));
  console.log(`     last slider update: ${lastMs} ms from request to plots`);
  check("the slider update was timed from request to plots", Number.isFinite(lastMs) && lastMs > 0, `${lastMs} ms`);

  // The page's numbers are the API's numbers for the scenario it shows.
  const api = await postJson(`${url}api/simulate`, { toml: toml1 });
  const want = api.summary.rms.residual.dynamic_deflection_m;
  check("the displayed Region-2 rms equals the API's", Number(rms1) === want, `${rms1} vs ${want}`);
  const plotted = await page.evaluate(() => {
    const u = state.plots["plot-dynamic"];
    return { n: u.data[0].length, last: u.data[1][u.data[1].length - 1] };
  });
  const cur = api.timeseries.dynamic_deflection_m;
  // The plot is in the prefix its magnitude calls for (mm here): the last point × 1e3.
  check("the plotted dynamic deflection is the API's time series",
    plotted.n === cur.length && Math.abs(plotted.last - cur[cur.length - 1] * 1e3) <= 1e-12 * Math.abs(plotted.last),
    `${plotted.n} points, last ${plotted.last} mm`);
  await page.screenshot({ path: join(shots, "after-slider.png"), fullPage: true });

  // Latency of a slider step for every example: request, answer and redraw of the plots.
  // The issue's goal is 150 ms; the median of 5 steps is printed beside it.
  const names = await page.$$eval("#example option", (os) => os.map((o) => o.value));
  for (const name of names) {
    const k = Number(await page.evaluate(() => document.body.dataset.updates));
    await page.selectOption("#example", name);
    let m = await settled(page, k + 1, 250);
    const ms = [];
    const fetchMs = [];
    await page.focus("#slider-profile-move_time");
    for (let i = 0; i < 5; i++) {
      await page.keyboard.press("ArrowRight");
      m = await settled(page, m + 1, 150);
      ms.push(Number(await page.evaluate(() => document.body.dataset.lastMs)));
      fetchMs.push(Number(await page.evaluate(() => document.body.dataset.fetchMs)));
    }
    ms.sort((a, b) => a - b);
    fetchMs.sort((a, b) => a - b);
    // Timing is measured and printed, never asserted (speed goals are checked by benchmarks,
    // not by timed assertions that fail on a busy machine); what is checked is that every
    // step was drawn.
    check(`${name}: each of 5 slider steps redraws the plots`, ms.every((x) => Number.isFinite(x) && x > 0));
    console.log(`latency ${name}: median ${ms[2]} ms (of which the request ${fetchMs[2]} ms), ` +
      `slowest ${ms[4]} ms; goal 150 ms`);
  }
  // Back to table2-shaped with t_d = 0.6 s for the tune (each count read before its action,
  // so the wait cannot miss an update that was already done).
  let k = Number(await page.evaluate(() => document.body.dataset.updates));
  await page.selectOption("#example", "table2-shaped");
  k = await settled(page, k + 1);
  await page.focus("#slider-profile-decel_time");
  for (let i = 0; i < 20; i++) await page.keyboard.press("ArrowRight");
  await settled(page, k + 1);

  // Tune, searching the trapezoid only (the quickest search), and see the table.
  for (const k of ["s-curve", "shaped", "cycloidal"]) await page.uncheck(`#tune-kinds input[value="${k}"]`);
  await page.click("#tune");
  await page.waitForFunction(() => document.body.dataset.tuned === "1", null, { timeout: 300000 });
  const rows = await page.locator("#tune-table tbody tr").count();
  const labels = await page.locator("#tune-table tbody tr td:first-child").allTextContents();
  check("the tune table shows the unshaped, rule and trapezoidal rows", rows === 3 && labels.join(",") === "unshaped,rule,trapezoidal", labels.join(", "));
  const pinned = await page.textContent("#rms-residual-pinned");
  const recommended = await page.textContent("#tune-table tbody tr.recommended td:nth-child(7)");
  check("the recommendation is pinned beside the current design", pinned === recommended, `${pinned} (pinned) vs ${recommended} (table)`);
  await page.screenshot({ path: join(shots, "tune.png"), fullPage: true });
  check("no browser console errors", consoleErrors.length === 0, consoleErrors.join(" | "));
} catch (e) {
  check("the test ran to its end", false, String(e && e.stack ? e.stack : e));
} finally {
  if (context) await context.close();
  child.kill();
  rmSync(profile, { recursive: true, force: true });
}
console.log(`screenshots in ${shots}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
