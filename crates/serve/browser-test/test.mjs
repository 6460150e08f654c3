// Headless-Chromium test of the live page of `quatcopter serve`.
//
// usage: node test.mjs URL RUN_LOG_CSV SCREENSHOT_PNG [--pacing-seconds=N]
//
// URL: the server's page (http://127.0.0.1:PORT/), flying `hover`. RUN_LOG_CSV:
// a log.csv written by `quatcopter run` (its header is what the download must
// have). Uses Debian's Chromium at /usr/bin/chromium (CHROMIUM=path) through
// playwright-core. Every request that is not to the server is aborted and
// fails the test. Prints one line per check and ends with "N passed, M failed".
// --pacing-seconds=N also measures, with two pages watching at speed 1, how
// far the simulated clock drifts from wall time over N s (a figure, printed).

import { chromium } from "playwright-core";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

function parseArgs(argv) {
  const positional = [];
  const flags = { pacingSeconds: 0 };
  for (const arg of argv) {
    const m = /^--([a-z-]+)=(.*)$/.exec(arg);
    if (!m) positional.push(arg);
    else if (m[1] === "pacing-seconds") flags.pacingSeconds = Number(m[2]);
    else throw new Error(`unknown flag --${m[1]}`);
  }
  if (positional.length !== 3) {
    console.error("usage: node test.mjs URL RUN_LOG_CSV SCREENSHOT_PNG [--pacing-seconds=N]");
    process.exit(2);
  }
  return { url: positional[0], csv: path.resolve(positional[1]), png: path.resolve(positional[2]), ...flags };
}

let passed = 0;
let failed = 0;

function check(name, ok, detail) {
  if (ok) passed++;
  else failed++;
  console.log(`${ok ? "PASS" : "FAIL"} ${name}${detail ? ": " + detail : ""}`);
  return ok;
}

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

/** GET a JSON route of the API (from the test, not the page). */
async function api(base, route) {
  const r = await fetch(new URL(route, base));
  return r.json();
}

async function state(base) {
  return (await api(base, "/api/state")).state;
}

/** Waits until `cond()` is truthy (polled), at most `ms`; returns its last value. */
async function until(cond, ms, every = 50) {
  const end = Date.now() + ms;
  let v;
  while (Date.now() < end) {
    v = await cond();
    if (v) return v;
    await sleep(every);
  }
  return v;
}

async function openPage(context, base, problems) {
  const page = await context.newPage();
  page.on("console", (m) => {
    if (m.type() === "error") problems.push(`console error: ${m.text()}`);
  });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  await page.goto(base, { waitUntil: "load" });
  await page.waitForFunction(() => window.quatcopterLive && window.quatcopterLive.ready && window.quatcopterLive.snapshots > 2, null, { timeout: 10000 });
  return page;
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const base = args.url;
  const origin = new URL(base).origin;
  const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "quatcopter-live-chromium-"));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath,
    headless: true,
    viewport: { width: 1400, height: 860 },
    acceptDownloads: true,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  const blocked = new Set();
  await context.route("**/*", (route) => {
    const url = route.request().url();
    if (url.startsWith(origin)) return route.continue();
    blocked.add(url);
    return route.abort();
  });
  const problems = [];
  try {
    await runChecks(context, args, base, problems);
  } catch (e) {
    check("no exception", false, String(e && e.stack ? e.stack : e));
  } finally {
    check("no request leaves the machine", blocked.size === 0, [...blocked].join(", "));
    check("no console or page errors", problems.length === 0, problems.join(" | "));
    await context.close();
    fs.rmSync(userDataDir, { recursive: true, force: true });
  }
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed === 0 ? 0 : 1);
}

async function runChecks(context, args, base, problems) {
  const page = await openPage(context, base, problems);
  for (const p of context.pages()) if (p !== page && p.url() === "about:blank") await p.close();

  // The canvas draws the vehicle: its projected position is in the canvas
  // and the pixels there are the frame's, not the sky's.
  await sleep(300);
  const at = await page.evaluate(() => window.quatcopterLive.vehicleScreenPosition());
  check("vehicle projected inside the canvas", at.x > 0 && at.x < at.width && at.y > 0 && at.y < at.height, JSON.stringify(at));
  const dark = await page.evaluate(({ x, y }) => {
    const c = document.getElementById("scene");
    const g = c.getContext("2d");
    const k = c.width / c.clientWidth;
    const d = g.getImageData(Math.round((x - 12) * k), Math.round((y - 12) * k), Math.round(24 * k), Math.round(24 * k)).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] < 3 * 140) n++;
    return n;
  }, at);
  check("the vehicle is drawn there (dark frame pixels)", dark > 10, `${dark} dark pixels around it`);

  // The charts move.
  const chartHash = () =>
    page.evaluate(() => {
      const c = document.getElementById("chart-altitude");
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      let h = 0;
      for (let i = 0; i < d.length; i += 97) h = (h * 31 + d[i]) >>> 0;
      return h;
    });
  const h0 = await chartHash();
  const n0 = (await page.evaluate(() => window.quatcopterLive.history())).count;
  await sleep(800);
  const h1 = await chartHash();
  const n1 = (await page.evaluate(() => window.quatcopterLive.history())).count;
  check("the charts move", h0 !== h1 && n1 > n0, `${n0} → ${n1} points`);

  // Click a point on the ground: the vehicle goes there (read back through the API).
  await page.selectOption("#speed", "10");
  const s0 = await state(base);
  const [x0, y0, z0] = s0.vehicle.position_i;
  const goal = [x0 + 1.5, y0 + 1.0, 0];
  const screen = await page.evaluate((p) => window.quatcopterLive.project(p), goal);
  const box = await page.locator("#scene").boundingBox();
  await page.mouse.click(box.x + screen[0], box.y + screen[1]);
  const sent = await until(async () => {
    const s = await state(base);
    return s.mode.mode === "go_to" || s.mode.mode === "hold" ? s : null;
  }, 3000);
  const target = sent && sent.mode.mode === "go_to" ? sent.mode.target : null;
  check("a click on the ground sends go_to there", target && Math.hypot(target[0] - goal[0], target[1] - goal[1]) < 0.05 && Math.abs(target[2] - z0) < 0.5, JSON.stringify(target)); // z: the altitude when clicked (it climbs)
  const arrived = await until(async () => {
    const s = await state(base);
    const p = s.vehicle.position_i;
    const e = target ? Math.hypot(p[0] - target[0], p[1] - target[1], p[2] - target[2]) : Infinity;
    return s.mode.mode === "hold" && e < 0.2 ? e : null;
  }, 20000, 100);
  check("the vehicle arrives within 0.2 m", arrived !== null && arrived !== undefined, `${arrived} m from the target`);

  // Pause: the clock stops.
  await page.selectOption("#speed", "1");
  await until(async () => (await state(base)).pacing.speed === 1, 2000);
  await page.click("#play");
  await until(async () => !(await state(base)).running, 2000);
  const t1 = (await state(base)).time;
  await sleep(600);
  const t2 = (await state(base)).time;
  check("pause stops the clock", t1 === t2, `${t1} s, then ${t2} s`);
  // The page's last snapshot may still be in flight: wait for it (paused, it stops there).
  const shown = await until(async () => {
    const t = await page.evaluate(() => window.quatcopterLive.snapshot().time);
    return t === t2 ? t : null;
  }, 3000);
  check("the page shows the stopped clock", shown === t2, `${shown} s`);

  // Change K_pt in the panel, read it back through the API.
  await page.waitForSelector("#param-K_pt\\.x");
  await page.fill("#param-K_pt\\.x", "0.5");
  await page.dispatchEvent("#param-K_pt\\.x", "change");
  const kpt = await until(async () => {
    const p = (await api(base, "/api/parameters")).parameters.find((q) => q.name === "K_pt.x");
    return p && p.value === 0.5 ? p.value : null;
  }, 3000);
  check("K_pt changed and read back", kpt === 0.5, String(kpt));

  // A second page sees the same state.
  const second = await openPage(context, base, problems);
  const same = (a, b) => a && b && a.time === b.time && a.session === b.session && JSON.stringify(a.vehicle.position_i) === JSON.stringify(b.vehicle.position_i);
  let a, b;
  await until(async () => {
    [a, b] = await Promise.all([page, second].map((p) => p.evaluate(() => window.quatcopterLive.snapshot())));
    return same(a, b);
  }, 3000);
  check("a second page sees the same state", Boolean(same(a, b)), `t ${a?.time} / ${b?.time}`);

  // Pacing: the clock against wall time while two pages watch (a figure).
  if (args.pacingSeconds > 0) {
    await page.click("#play");
    await until(async () => (await state(base)).running, 2000);
    await sleep(1000);
    const w0 = Date.now();
    const c0 = (await state(base)).time;
    await sleep(args.pacingSeconds * 1000);
    const w1 = Date.now();
    const c1 = (await state(base)).time;
    const wall = (w1 - w0) / 1000;
    const sim = c1 - c0;
    const err = Math.abs(sim - wall) / wall;
    console.log(`pacing: ${sim.toFixed(3)} s simulated in ${wall.toFixed(3)} s wall at speed 1 with two pages watching: ${(100 * err).toFixed(3)} % off`);
    check("pacing within 1 % of wall time", err < 0.01, `${(100 * err).toFixed(3)} %`);
    await page.selectOption("#speed", "fastest");
    await sleep(3000);
    const rtf = (await state(base)).real_time_factor;
    console.log(`real-time factor as fast as possible, live with two pages watching: ${rtf === null ? "—" : rtf.toFixed(0)}×`);
    await page.selectOption("#speed", "1");
    await page.click("#play");
    await until(async () => !(await state(base)).running, 2000);
  }
  await second.close();

  // Switch scenario.
  await page.selectOption("#scenario", "paper-loop");
  // The server switches first; the page learns of it from the next scene
  // message on its socket, so wait for both rather than read the page once.
  const switched = await until(async () => (await state(base)).scenario === "paper-loop", 5000);
  const pageScene = await until(async () => {
    const s = await page.evaluate(() => window.quatcopterLive.scene().scenario);
    return s === "paper-loop" ? s : null;
  }, 5000);
  const shownScene = pageScene ?? (await page.evaluate(() => window.quatcopterLive.scene().scenario));
  check("the scenario picker switches scenario", Boolean(switched) && pageScene === "paper-loop", `server ${switched ? "paper-loop" : "not switched"}, page ${shownScene}`);

  // Fly a little of the loop, then download the log and check its columns.
  await page.click("#play");
  await until(async () => (await state(base)).time > 4, 10000);
  await page.click("#play");
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#download-log")]);
  const file = await download.path();
  const csv = fs.readFileSync(file, "utf8");
  const header = csv.split("\n")[0];
  const expected = fs.readFileSync(args.csv, "utf8").split("\n")[0];
  check("the downloaded log.csv has the columns `run` writes", header === expected, header.slice(0, 80) + "…");
  const rows = csv.trim().split("\n").length - 1;
  check("the downloaded log.csv holds what was flown", rows > 300, `${rows} rows`);
  const [replay] = await Promise.all([page.waitForEvent("download"), page.click("#download-replay")]);
  const html = fs.readFileSync(await replay.path(), "utf8");
  check("the downloaded replay.html is a replay", html.startsWith("<!DOCTYPE html>") && html.includes("QuatcopterRenderer"), `${html.length} bytes`);

  // Bad input through the page: an error naming the field, the flight goes on.
  await page.fill("#go-x", "1e9");
  await page.click("#go");
  const message = await until(async () => {
    const t = await page.textContent("#message");
    return t && t.includes("position[0]") ? t : null;
  }, 3000);
  check("a bad go-to shows what is wrong", Boolean(message), message);

  const errors = await page.evaluate(() => window.quatcopterLive.errors);
  check("the page recorded no errors", errors.length === 0, errors.join(" | "));
  await page.screenshot({ path: args.png });
  check("screenshot saved", fs.existsSync(args.png), args.png);
}

main();
