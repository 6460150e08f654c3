// Headless-Chromium test of a quatcopter replay.html.
//
// usage: node test.mjs REPLAY_HTML LOG_CSV SCREENSHOT_PNG [--max-mb=5] [--max-ready-ms=2000]
//
// Uses Debian's Chromium at /usr/bin/chromium (override with CHROMIUM=path)
// through playwright-core; never downloads a browser. Every request that is
// not file:// is aborted, and any such attempt fails the test. Prints one
// line per check and ends with "N passed, M failed"; exits non-zero on any
// failure.

import { chromium } from "playwright-core";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";
import zlib from "node:zlib";

// ---------------------------------------------------------------------
// Arguments
// ---------------------------------------------------------------------

function parseArgs(argv) {
  const positional = [];
  const flags = { maxMb: 5, maxReadyMs: 2000 };
  for (const arg of argv) {
    const m = /^--([a-z-]+)=(.*)$/.exec(arg);
    if (!m) positional.push(arg);
    else if (m[1] === "max-mb") flags.maxMb = Number(m[2]);
    else if (m[1] === "max-ready-ms") flags.maxReadyMs = Number(m[2]);
    else throw new Error(`unknown flag --${m[1]}`);
  }
  if (positional.length !== 3 || !(flags.maxMb > 0) || !(flags.maxReadyMs > 0)) {
    console.error("usage: node test.mjs REPLAY_HTML LOG_CSV SCREENSHOT_PNG [--max-mb=5] [--max-ready-ms=2000]");
    process.exit(2);
  }
  const [html, csv, png] = positional.map((p) => path.resolve(p));
  return { html, csv, png, ...flags };
}

// ---------------------------------------------------------------------
// Results
// ---------------------------------------------------------------------

let passed = 0;
let failed = 0;

/** Records and prints one check. */
function check(name, ok, detail) {
  if (ok) passed++;
  else failed++;
  console.log(`${ok ? "PASS" : "FAIL"} ${name}${detail ? ": " + detail : ""}`);
  return ok;
}

// ---------------------------------------------------------------------
// The log: columns t, x, y, z, linear interpolation in t
// ---------------------------------------------------------------------

function readLog(file) {
  const lines = fs.readFileSync(file, "utf8").split(/\r?\n/).filter((l) => l.trim() !== "");
  const header = lines[0].split(",").map((h) => h.trim());
  const col = (name) => {
    const i = header.indexOf(name);
    if (i < 0) throw new Error(`${file}: no column "${name}" in header`);
    return i;
  };
  const idx = ["t", "x", "y", "z"].map(col);
  const rows = lines.slice(1).map((line) => {
    const cells = line.split(",");
    return idx.map((i) => Number(cells[i]));
  });
  return { t: rows.map((r) => r[0]), p: rows.map((r) => r.slice(1)) };
}

/** Logged position at time t, interpolated linearly between samples. */
function logPositionAt(log, t) {
  const ts = log.t;
  if (t <= ts[0]) return log.p[0];
  if (t >= ts[ts.length - 1]) return log.p[ts.length - 1];
  let lo = 0;
  let hi = ts.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (ts[mid] <= t) lo = mid;
    else hi = mid;
  }
  const f = (t - ts[lo]) / (ts[hi] - ts[lo]);
  return log.p[lo].map((a, k) => a + (log.p[hi][k] - a) * f);
}

// ---------------------------------------------------------------------
// Minimal PNG decoder (8-bit RGB/RGBA, non-interlaced: what Chromium writes)
// ---------------------------------------------------------------------

function decodePng(buf) {
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error("not a PNG");
  let off = 8;
  let width = 0;
  let height = 0;
  let channels = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off);
    const type = buf.toString("latin1", off + 4, off + 8);
    const body = buf.subarray(off + 8, off + 8 + len);
    if (type === "IHDR") {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      const depth = body[8];
      const colorType = body[9];
      if (depth !== 8 || (colorType !== 2 && colorType !== 6) || body[12] !== 0) {
        throw new Error(`unsupported PNG (depth ${depth}, colour type ${colorType})`);
      }
      channels = colorType === 6 ? 4 : 3;
    } else if (type === "IDAT") {
      idat.push(body);
    } else if (type === "IEND") {
      break;
    }
    off += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const pixels = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const row = pixels.subarray(y * stride, (y + 1) * stride);
    const prev = y > 0 ? pixels.subarray((y - 1) * stride, y * stride) : null;
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? row[i - channels] : 0;
      const b = prev ? prev[i] : 0;
      const c = prev && i >= channels ? prev[i - channels] : 0;
      let v;
      if (filter === 0) v = 0;
      else if (filter === 1) v = a;
      else if (filter === 2) v = b;
      else if (filter === 3) v = (a + b) >> 1;
      else {
        const p = a + b - c;
        const pa = Math.abs(p - a);
        const pb = Math.abs(p - b);
        const pc = Math.abs(p - c);
        v = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      row[i] = (src[i] + v) & 0xff;
    }
  }
  return { width, height, channels, pixels };
}

/** Distinct colours and share of pixels differing from the most common one. */
function colourStats(img) {
  const counts = new Map();
  const n = img.width * img.height;
  for (let i = 0; i < n; i++) {
    const o = i * img.channels;
    const key = (img.pixels[o] << 16) | (img.pixels[o + 1] << 8) | img.pixels[o + 2];
    counts.set(key, (counts.get(key) || 0) + 1);
  }
  let top = 0;
  for (const c of counts.values()) top = Math.max(top, c);
  return { distinct: counts.size, nonBackground: 1 - top / n };
}

// ---------------------------------------------------------------------
// The test
// ---------------------------------------------------------------------

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";

  // Size.
  const bytes = fs.statSync(args.html).size;
  const mb = bytes / 1e6;
  check("file size", mb <= args.maxMb, `${bytes} bytes (${mb.toFixed(2)} MB, limit ${args.maxMb} MB)`);

  const log = readLog(args.csv);
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "quatcopter-replay-chromium-"));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath,
    headless: true,
    viewport: { width: 1280, height: 800 },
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
  try {
    await runChecks(context, args, log);
  } finally {
    await context.close();
    fs.rmSync(userDataDir, { recursive: true, force: true });
  }
}

async function runChecks(context, args, log) {
  // Network: allow file:// only; record any other attempt.
  const blocked = new Set();
  await context.route("**/*", (route) => {
    const url = route.request().url();
    if (url.startsWith("file:")) return route.continue();
    blocked.add(url);
    return route.abort();
  });
  const page = context.pages()[0] || (await context.newPage());
  page.on("request", (req) => {
    const url = req.url();
    if (!url.startsWith("file:") && !url.startsWith("data:")) blocked.add(url);
  });
  const consoleErrors = [];
  const pageErrors = [];
  page.on("console", (msg) => {
    if (msg.type() === "error") consoleErrors.push(msg.text());
  });
  page.on("pageerror", (err) => pageErrors.push(String(err)));

  // Load and time to ready.
  const t0 = performance.now();
  await page.goto(pathToFileURL(args.html).href, { waitUntil: "commit" });
  let readyMs = NaN;
  try {
    // Ready, or an error reported through the hook (then fail at once).
    await page.waitForFunction(() => {
      const h = window.quatcopterReplay;
      return h && (h.ready === true || (Array.isArray(h.errors) && h.errors.length > 0));
    }, null, {
      timeout: Math.max(10000, 5 * args.maxReadyMs),
      polling: 10,
    });
    readyMs = performance.now() - t0;
    if (!(await page.evaluate(() => window.quatcopterReplay.ready === true))) throw new Error("not ready");
  } catch (err) {
    const errors = await page.evaluate(() => (window.quatcopterReplay || {}).errors).catch(() => null);
    check("ready", false, `window.quatcopterReplay.ready never became true; errors: ${JSON.stringify(errors)}`);
    return;
  }
  const inPage = await page.evaluate(() => window.quatcopterReplay.readyAt);
  check(
    "time to ready",
    readyMs <= args.maxReadyMs,
    `${readyMs.toFixed(0)} ms from navigation (in page: ${Number(inPage).toFixed(0)} ms; limit ${args.maxReadyMs} ms)`
  );

  // Hook shape.
  const info = await page.evaluate(() => {
    const h = window.quatcopterReplay;
    const fns = ["setTime", "getTime", "play", "pause", "isPlaying", "vehiclePosition"];
    return {
      duration: h.duration,
      frameCount: h.frameCount,
      missing: fns.filter((f) => typeof h[f] !== "function"),
      errorsIsArray: Array.isArray(h.errors),
      slider: (() => {
        const s = document.getElementById("time");
        return s ? { tag: s.tagName, type: s.type, min: Number(s.min), max: Number(s.max) } : null;
      })(),
    };
  });
  const logDuration = log.t[log.t.length - 1] - log.t[0];
  check(
    "test hook",
    info.missing.length === 0 && info.errorsIsArray,
    info.missing.length ? `missing ${info.missing.join(", ")}` : "all functions present"
  );
  check(
    "frame count and duration match the log",
    info.frameCount === log.t.length && Math.abs(info.duration - logDuration) < 1e-6,
    `frameCount ${info.frameCount} (log ${log.t.length}), duration ${info.duration} s (log ${logDuration} s)`
  );
  check(
    "time slider",
    info.slider && info.slider.tag === "INPUT" && info.slider.type === "range",
    info.slider ? `<input type=${info.slider.type}> ${info.slider.min}..${info.slider.max} s` : "no #time element"
  );

  // Canvas not blank (pixels of a real screenshot of the canvas).
  await page.evaluate(() => window.quatcopterReplay.setTime(window.quatcopterReplay.startTime ?? 0));
  const shot = await page.locator("canvas").first().screenshot();
  const stats = colourStats(decodePng(shot));
  check(
    "canvas is not blank",
    stats.distinct >= 50 && stats.nonBackground >= 0.02,
    `${stats.distinct} distinct colours, ${(100 * stats.nonBackground).toFixed(1)}% non-background pixels`
  );

  // Slider-driven positions against the log.
  const tStart = log.t[0];
  const tEnd = log.t[log.t.length - 1];
  const times = [0, 0.25, 0.37, 0.5, 0.5 + 0.0123 / logDuration, 0.913, 1].map((f) => tStart + f * logDuration);
  times.push(tStart + 0.4 * logDuration + 0.5 * (log.t[1] - log.t[0])); // halfway between two samples
  let worst = 0;
  let worstAt = null;
  let timeOk = true;
  for (const t of times) {
    const got = await page.evaluate((value) => {
      const slider = document.getElementById("time");
      slider.value = String(value);
      slider.dispatchEvent(new Event("input", { bubbles: true }));
      const h = window.quatcopterReplay;
      return { t: h.getTime(), p: h.vehiclePosition() };
    }, t);
    if (Math.abs(got.t - t) > 1e-6 * Math.max(1, Math.abs(t))) timeOk = false;
    const want = logPositionAt(log, got.t);
    const err = Math.hypot(got.p[0] - want[0], got.p[1] - want[1], got.p[2] - want[2]);
    if (!(err <= worst)) {
      worst = err;
      worstAt = { t: got.t, got: got.p, want };
    }
  }
  check("slider sets time", timeOk, `${times.length} times via input events`);
  check(
    "vehicle position matches the log (slider)",
    worst <= 1e-3,
    `max error ${worst.toExponential(2)} m over ${times.length} times` +
      (worst > 1e-3 ? ` (t=${worstAt.t}: drawn ${worstAt.got}, logged ${worstAt.want})` : "")
  );

  // setTime() API at an off-grid time.
  const tApi = tStart + 0.6173 * logDuration;
  const viaApi = await page.evaluate((value) => {
    const h = window.quatcopterReplay;
    h.setTime(value);
    return { t: h.getTime(), p: h.vehiclePosition(), slider: Number(document.getElementById("time").value) };
  }, tApi);
  const wantApi = logPositionAt(log, tApi);
  const errApi = Math.hypot(...viaApi.p.map((v, k) => v - wantApi[k]));
  check(
    "setTime() position matches the log",
    errApi <= 1e-3 && Math.abs(viaApi.t - tApi) < 1e-6 && Math.abs(viaApi.slider - tApi) < 1e-6,
    `t=${tApi.toFixed(4)} s, error ${errApi.toExponential(2)} m, slider follows`
  );

  // Play advances time.
  const playFrom = tStart + 0.1 * logDuration;
  await page.evaluate((t) => {
    const h = window.quatcopterReplay;
    h.setTime(t);
    h.play();
  }, playFrom);
  await sleep(600);
  const afterPlay = await page.evaluate(() => {
    const h = window.quatcopterReplay;
    const playing = h.isPlaying();
    h.pause();
    return { t: h.getTime(), playing, pausedAfter: !h.isPlaying() };
  });
  await sleep(150);
  const stillT = await page.evaluate(() => window.quatcopterReplay.getTime());
  check(
    "play advances time",
    afterPlay.playing && afterPlay.t > playFrom + 0.1 && afterPlay.pausedAfter && stillT === afterPlay.t,
    `${playFrom.toFixed(2)} s -> ${afterPlay.t.toFixed(2)} s in 0.6 s at 1x; pause holds`
  );

  // Keyboard: space toggles play, ArrowRight / ArrowLeft step one frame.
  const kFrame = Math.floor(log.t.length / 3);
  await page.evaluate((t) => window.quatcopterReplay.setTime(t), log.t[kFrame]);
  await page.locator("canvas").first().click({ position: { x: 5, y: 5 } });
  await page.keyboard.press("ArrowRight");
  const stepped = await page.evaluate(() => window.quatcopterReplay.getTime());
  await page.keyboard.press("ArrowLeft");
  await page.keyboard.press("ArrowLeft");
  const steppedBack = await page.evaluate(() => window.quatcopterReplay.getTime());
  await page.keyboard.press("Space");
  const spacePlays = await page.evaluate(() => window.quatcopterReplay.isPlaying());
  await page.keyboard.press("Space");
  const spacePauses = await page.evaluate(() => !window.quatcopterReplay.isPlaying());
  check(
    "keyboard: arrows step one frame, space plays/pauses",
    Math.abs(stepped - log.t[kFrame + 1]) < 1e-9 &&
      Math.abs(steppedBack - log.t[kFrame - 1]) < 1e-9 &&
      spacePlays &&
      spacePauses,
    `→ ${stepped} s, ←← ${steppedBack} s (frames ${kFrame + 1}, ${kFrame - 1}), space ${spacePlays ? "plays" : "does not play"} / ${spacePauses ? "pauses" : "does not pause"}`
  );

  // Screenshot: a moment in the second half with ghosts in view.
  await page.evaluate((t) => window.quatcopterReplay.setTime(t), tStart + 0.512 * logDuration);
  await page.screenshot({ path: args.png });
  check("screenshot saved", fs.existsSync(args.png) && fs.statSync(args.png).size > 0, args.png);

  // No errors anywhere, no network.
  const hookErrors = await page.evaluate(() => window.quatcopterReplay.errors.slice());
  check("no page errors", pageErrors.length === 0 && hookErrors.length === 0, [...pageErrors, ...hookErrors].join(" | ") || "none");
  check("no console errors", consoleErrors.length === 0, consoleErrors.join(" | ") || "none");
  check("no network requests", blocked.size === 0, blocked.size ? `attempted: ${[...blocked].join(", ")}` : "none attempted");
}

main()
  .catch((err) => {
    check("test ran", false, err && err.stack ? err.stack : String(err));
  })
  .finally(() => {
    console.log(`${passed} passed, ${failed} failed`);
    process.exitCode = failed > 0 ? 1 : 0;
  });
