// Headless-Chromium check that replay.html frames every scene.
//
// usage: node framing.mjs OUT_DIR NAME...
//   each OUT_DIR/NAME/replay.html written by `quatcopter run NAME`
//
// For each replay, at every snapshot (ghost) time and at the start and end:
// the vehicle's projected position is inside the canvas, and no two labels
// drawn (grid numbers, axis names, marker labels, ghost badges, the wind's)
// overlap. Where a sample has no desired position (the loop's attitude
// phase), the readout says so. Saves OUT_DIR/NAME/framing.png. Every request
// that is not file:// is aborted and fails the check. Prints one line per
// check and ends with "N passed, M failed".

import { chromium } from "playwright-core";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";

const [outDir, ...names] = process.argv.slice(2);
if (!outDir || names.length === 0) {
  console.error("usage: node framing.mjs OUT_DIR NAME...");
  process.exit(2);
}

let passed = 0;
let failed = 0;
function check(name, ok, detail) {
  if (ok) passed++;
  else failed++;
  console.log(`${ok ? "PASS" : "FAIL"} ${name}${detail ? ": " + detail : ""}`);
}

function overlaps(boxes) {
  for (let i = 0; i < boxes.length; i++)
    for (let j = i + 1; j < boxes.length; j++) {
      const a = boxes[i];
      const b = boxes[j];
      if (a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]) return [a, b];
    }
  return null;
}

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "quatcopter-framing-"));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1280, height: 800 },
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
const blocked = new Set();
await context.route("**/*", (route) => {
  const url = route.request().url();
  if (url.startsWith("file:")) return route.continue();
  blocked.add(url);
  return route.abort();
});
const errors = [];
const page = context.pages()[0] || (await context.newPage());
page.on("pageerror", (e) => errors.push(e.message));
page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
try {
  for (const name of names) {
    const html = path.resolve(outDir, name, "replay.html");
    await page.goto(pathToFileURL(html).href);
    await page.waitForFunction(() => window.quatcopterReplay && window.quatcopterReplay.ready, null, { timeout: 10000 });
    const hook = await page.evaluate(() => ({ ghosts: window.quatcopterReplay.ghostTimes(), start: window.quatcopterReplay.startTime, end: window.quatcopterReplay.endTime }));
    const times = [hook.start, ...hook.ghosts, hook.end];
    let outside = [];
    let overlap = null;
    let fewest = Infinity;
    for (const t of times) {
      const r = await page.evaluate(async (t) => {
        window.quatcopterReplay.setTime(t);
        await new Promise((r) => requestAnimationFrame(() => r()));
        return { at: window.quatcopterReplay.vehicleScreenPosition(), labels: window.quatcopterReplay.labelBoxes() };
      }, t);
      const { x, y, width, height } = r.at;
      if (!(x > 0 && x < width && y > 0 && y < height)) outside.push(`t = ${t.toFixed(2)} s at (${x.toFixed(0)}, ${y.toFixed(0)})`);
      const o = overlap || overlaps(r.labels);
      if (o && !overlap) overlap = `t = ${t.toFixed(2)} s: ${JSON.stringify(o.map((b) => b.map(Math.round)))}`;
      fewest = Math.min(fewest, r.labels.length);
    }
    check(`${name}: the vehicle is in the canvas at ${times.length} snapshot times`, outside.length === 0, outside.join("; "));
    check(`${name}: no two labels overlap`, overlap === null, overlap || `${fewest}+ labels each frame`);
    check(`${name}: the grid is labelled`, fewest >= 4, `${fewest} labels at least`);
    if (name.includes("loop")) {
      const text = await page.evaluate(() => {
        window.quatcopterReplay.setTime(1.5);
        return window.quatcopterReplay.readout();
      });
      check(`${name}: the readout says there is no desired position in the turn`, text.includes("no desired position"), text.split("\n")[2]);
    }
    await page.evaluate((t) => window.quatcopterReplay.setTime(t), hook.start);
    await page.screenshot({ path: path.resolve(outDir, name, "framing.png") });
  }
} finally {
  check("no request leaves the machine", blocked.size === 0, [...blocked].join(", "));
  check("no console or page errors", errors.length === 0, errors.join(" | "));
  await context.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
