/*
 * quatcopter replay: the renderer and UI of replay.html.
 *
 * Everything here is the project's own code; nothing is fetched. The page
 * embeds its data as JSON in the script element with id "replay-data"
 * (layout: see crates/replay/src/encode.rs) and this script draws it on a
 * canvas 2-D with a small perspective camera.
 *
 * Conventions (as in the simulator): inertial frame z up; quaternion
 * q = (qw, qx, qy, qz), Hamilton, rotating body vectors into the inertial
 * frame; rotor 1 at (+lx, +ly), 2 at (-lx, +ly), 3 at (-lx, -ly),
 * 4 at (+lx, -ly); rotors 1 and 3 spin counter-clockwise seen from above,
 * 2 and 4 clockwise.
 *
 * Test hook: window.quatcopterReplay (see makeHook below).
 */
"use strict";

(function () {
  // ------------------------------------------------------------------
  // Constants
  // ------------------------------------------------------------------

  /** Drawing colours. */
  const COLOR = {
    skyTop: "#f4f7fb",
    skyBottom: "#dfe5ec",
    ground: "#f3f4ee",
    gridMinor: "#d9dde2",
    gridMajor: "#aeb6bf",
    gridLabel: "#4d5763",
    axisX: "#e53935",
    axisY: "#43a047",
    axisZ: "#1e88e5",
    frame: "#37474f",
    body: [96, 112, 124],
    rotorCCW: "#ff8f00", // rotors 1 and 3
    rotorCW: "#8e44ad", // rotors 2 and 4
    flown: "#c2185b",
    desired: "#546e7a",
    shadow: "rgba(40, 50, 60, 0.16)",
    wind: "#00838f",
    robotBody: [144, 164, 174],
    robotHead: [84, 110, 122],
    marker: "#6d4c41",
    ghostBadge: "#37474f",
  };

  /** Blade lines turn at this fraction of the logged rotor speed. */
  const STROBE = 1 / 64;
  /** Rotor spin direction seen from above: +1 counter-clockwise (1, 3), -1 clockwise (2, 4). */
  const SPIN = [1, -1, 1, -1];
  /** Rotor position signs in the body frame: rotor k at (sx lx, sy ly, 0). */
  const ROTOR_SIGNS = [
    [1, 1],
    [-1, 1],
    [-1, -1],
    [1, -1],
  ];
  /** Opacity of the ghost snapshots. */
  const GHOST_ALPHA = 0.33;
  /** Camera near plane, m. */
  const NEAR = 0.05;
  /** |cos θ| below this: ZYX Euler angles are undefined (gimbal lock). */
  const GIMBAL_EPS = 1e-6;
  const DEG = 180 / Math.PI;

  // ------------------------------------------------------------------
  // Test hook and error capture
  // ------------------------------------------------------------------

  /** The object automated tests talk to; filled in by start(). */
  const hook = {
    ready: false,
    /** performance.now() when ready became true, ms since navigation. */
    readyAt: null,
    duration: 0,
    frameCount: 0,
    errors: [],
  };
  window.quatcopterReplay = hook;

  window.addEventListener("error", (event) => {
    hook.errors.push(String(event.message || event.error || "error"));
  });
  window.addEventListener("unhandledrejection", (event) => {
    hook.errors.push("unhandled rejection: " + String(event.reason));
  });

  /** Shows an error over the scene and records it for tests. */
  function reportFatal(err) {
    const text = err && err.stack ? err.stack : String(err);
    hook.errors.push(text);
    const box = document.getElementById("fatal");
    if (box) {
      box.hidden = false;
      box.textContent = "The replay could not be shown:\n" + text;
    }
    console.error(err);
  }

  // ------------------------------------------------------------------
  // Data decoding
  // ------------------------------------------------------------------

  /** Base64 text to a DataView over its bytes. */
  function base64ToDataView(text) {
    const binary = atob(text);
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
    return new DataView(bytes.buffer);
  }

  /**
   * Decodes a base64 column of `count` rows of `width` little-endian
   * values, each `bytes` (4: float32, 8: float64) long, into a Float64Array.
   */
  function decodeColumn(text, count, width, bytes, name) {
    const view = base64ToDataView(text);
    const total = count * width;
    if (view.byteLength !== total * bytes) {
      throw new Error(`column ${name}: expected ${total * bytes} bytes, got ${view.byteLength}`);
    }
    const out = new Float64Array(total);
    for (let i = 0; i < total; i++) {
      out[i] = bytes === 8 ? view.getFloat64(i * 8, true) : view.getFloat32(i * 4, true);
    }
    return out;
  }

  /**
   * Integrates the rotor speeds over time into blade angles (rad), already
   * reduced by STROBE and signed by spin direction, so that the blade angle
   * at any time is a pure function of that time.
   */
  function bladePhases(t, rotors, n) {
    const phase = new Float64Array(n * 4);
    for (let i = 1; i < n; i++) {
      const dt = t[i] - t[i - 1];
      for (let k = 0; k < 4; k++) {
        const mean = 0.5 * (rotors[(i - 1) * 4 + k] + rotors[i * 4 + k]);
        phase[i * 4 + k] = phase[(i - 1) * 4 + k] + SPIN[k] * STROBE * mean * dt;
      }
    }
    return phase;
  }

  /** Reads and decodes the embedded payload. */
  function loadData() {
    const payload = JSON.parse(document.getElementById("replay-data").textContent);
    const n = payload.frameCount;
    const c = payload.columns;
    const data = {
      title: payload.title,
      n: n,
      t: decodeColumn(c.t, n, 1, 8, "t"),
      pos: decodeColumn(c.position, n, 3, 4, "position"),
      quat: decodeColumn(c.attitude, n, 4, 4, "attitude"),
      rotors: decodeColumn(c.rotorSpeeds, n, 4, 4, "rotorSpeeds"),
      desired: decodeColumn(c.desiredPosition, n, 3, 4, "desiredPosition"),
      wind: c.wind ? decodeColumn(c.wind, n, 3, 4, "wind") : null,
      vehicle: payload.vehicle,
      objects: payload.objects || [],
      ghostTimes: payload.ghostTimes || [],
    };
    data.phase = bladePhases(data.t, data.rotors, n);
    data.start = data.t[0];
    data.end = data.t[n - 1];
    return data;
  }

  // ------------------------------------------------------------------
  // Small vector and quaternion helpers (arrays of numbers)
  // ------------------------------------------------------------------

  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [
    a[1] * b[2] - a[2] * b[1],
    a[2] * b[0] - a[0] * b[2],
    a[0] * b[1] - a[1] * b[0],
  ];
  const norm = (a) => Math.sqrt(dot(a, a));
  const normalize = (a) => {
    const l = norm(a);
    return l > 0 ? scale(a, 1 / l) : [0, 0, 0];
  };

  /** Rotation matrix (rows) of the unit quaternion q = [w, x, y, z]. */
  function quatToMatrix(q) {
    const [w, x, y, z] = q;
    return [
      [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ];
  }

  /** Matrix (rows) times vector. */
  function mulMat(m, v) {
    return [dot(m[0], v), dot(m[1], v), dot(m[2], v)];
  }

  /**
   * ZYX Euler angles (yaw ψ about z, then pitch θ about y, then roll φ
   * about x) of a unit quaternion. `defined` is false at gimbal lock
   * (|cos θ| < GIMBAL_EPS), where ψ and φ are not separately defined.
   */
  function eulerZYX(q) {
    const m = quatToMatrix(q);
    const cosTheta = Math.hypot(m[0][0], m[1][0]);
    const theta = Math.atan2(-m[2][0], cosTheta);
    if (cosTheta < GIMBAL_EPS) {
      return { defined: false, yaw: NaN, pitch: theta, roll: NaN };
    }
    return {
      defined: true,
      yaw: Math.atan2(m[1][0], m[0][0]),
      pitch: theta,
      roll: Math.atan2(m[2][1], m[2][2]),
    };
  }

  // ------------------------------------------------------------------
  // Sampling the log at any time (linear interpolation)
  // ------------------------------------------------------------------

  /** Index i and fraction f with t[i] <= time <= t[i+1] (f = 0 at the ends). */
  function locate(data, time) {
    const t = data.t;
    if (!(time > t[0])) return { i: 0, f: 0 };
    if (time >= t[data.n - 1]) return { i: data.n - 1, f: 0 };
    let lo = 0;
    let hi = data.n - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (t[mid] <= time) lo = mid;
      else hi = mid;
    }
    return { i: lo, f: (time - t[lo]) / (t[lo + 1] - t[lo]) };
  }

  /** Row i (blended towards row i+1 by f) of an interleaved column. */
  function lerpRow(column, width, i, f) {
    const out = new Array(width);
    for (let k = 0; k < width; k++) {
      const a = column[i * width + k];
      out[k] = f > 0 ? a + (column[(i + 1) * width + k] - a) * f : a;
    }
    return out;
  }

  /** Normalised blend of two quaternion rows, taking the short way round. */
  function blendQuat(column, i, f) {
    const a = lerpRow(column, 4, i, 0);
    let q = a;
    if (f > 0) {
      const b = lerpRow(column, 4, i + 1, 0);
      const s = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0 ? -1 : 1;
      q = a.map((v, k) => v + (s * b[k] - v) * f);
    }
    const l = Math.hypot(q[0], q[1], q[2], q[3]);
    return q.map((v) => v / l);
  }

  /** Everything drawn and shown at one time. */
  function sampleAt(data, time) {
    const clamped = Math.min(Math.max(time, data.start), data.end);
    const { i, f } = locate(data, clamped);
    return {
      time: clamped,
      frame: i,
      position: lerpRow(data.pos, 3, i, f),
      attitude: blendQuat(data.quat, i, f),
      rotors: lerpRow(data.rotors, 4, i, f),
      phase: lerpRow(data.phase, 4, i, f),
      desired: lerpRow(data.desired, 3, i, f),
      wind: data.wind ? lerpRow(data.wind, 3, i, f) : null,
    };
  }

  // ------------------------------------------------------------------
  // Scene extent and the metric grid
  // ------------------------------------------------------------------

  /** Smallest "nice" step (1, 2, 5 × 10^k) at least `raw`. */
  function niceStep(raw) {
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
    return 10 * p;
  }

  /** Bounding box of paths and objects, and the grid laid under it. */
  function sceneExtent(data) {
    const lo = [0, 0, 0];
    const hi = [0, 0, 0];
    const grow = (x, y, z) => {
      lo[0] = Math.min(lo[0], x);
      lo[1] = Math.min(lo[1], y);
      lo[2] = Math.min(lo[2], z);
      hi[0] = Math.max(hi[0], x);
      hi[1] = Math.max(hi[1], y);
      hi[2] = Math.max(hi[2], z);
    };
    for (const col of [data.pos, data.desired]) {
      for (let i = 0; i < data.n; i++) grow(col[i * 3], col[i * 3 + 1], col[i * 3 + 2]);
    }
    for (const obj of data.objects) {
      const p = obj.position;
      grow(p[0], p[1], p[2] + (obj.height || 0));
    }
    const span = Math.max(hi[0] - lo[0], hi[1] - lo[1], 1);
    const step = niceStep(span / 10);
    const margin = Math.max(step, 0.12 * span);
    const grid = {
      step: step,
      x0: Math.floor((lo[0] - margin) / step) * step,
      x1: Math.ceil((hi[0] + margin) / step) * step,
      y0: Math.floor((lo[1] - margin) / step) * step,
      y1: Math.ceil((hi[1] + margin) / step) * step,
    };
    return { lo: lo, hi: hi, span: span, grid: grid };
  }

  // ------------------------------------------------------------------
  // Camera: orbit around a target, perspective projection
  // ------------------------------------------------------------------

  /** Initial camera for a scene extent. */
  function defaultCamera(extent) {
    const g = extent.grid;
    return {
      target: [
        0.5 * (extent.lo[0] + extent.hi[0]),
        0.5 * (extent.lo[1] + extent.hi[1]),
        0.45 * (extent.lo[2] + extent.hi[2]),
      ],
      distance: Math.max(3, 1.3 * Math.max(g.x1 - g.x0, g.y1 - g.y0, extent.hi[2] - extent.lo[2])),
      azimuth: -62 / DEG,
      elevation: 30 / DEG,
      fov: 45 / DEG,
    };
  }

  /** Camera basis and projection parameters for a viewport in CSS pixels. */
  function makeView(cam, width, height) {
    const ce = Math.cos(cam.elevation);
    const dir = [ce * Math.cos(cam.azimuth), ce * Math.sin(cam.azimuth), Math.sin(cam.elevation)];
    const eye = add(cam.target, scale(dir, cam.distance));
    const forward = scale(dir, -1);
    const right = normalize(cross(forward, [0, 0, 1]));
    const up = cross(right, forward);
    const focal = 0.5 * height / Math.tan(0.5 * cam.fov);
    return { eye, forward, right, up, focal, cx: 0.5 * width, cy: 0.5 * height, width, height };
  }

  /** World point to camera coordinates [right, up, depth]. */
  function toCamera(view, p) {
    const d = sub(p, view.eye);
    return [dot(d, view.right), dot(d, view.up), dot(d, view.forward)];
  }

  /** Camera coordinates (depth >= NEAR) to screen [x, y] in CSS pixels. */
  function camToScreen(view, c) {
    return [view.cx + (view.focal * c[0]) / c[2], view.cy - (view.focal * c[1]) / c[2]];
  }

  /** World point to screen, or null when behind the near plane. */
  function project(view, p) {
    const c = toCamera(view, p);
    return c[2] < NEAR ? null : camToScreen(view, c);
  }

  /** Size in pixels of `metres` seen at world point p, clamped. */
  function pixels(view, p, metres, min, max) {
    const depth = Math.max(toCamera(view, p)[2], NEAR);
    return Math.min(max, Math.max(min, (view.focal * metres) / depth));
  }

  /** The part of a camera-space segment in front of the near plane, or null. */
  function clipSegment(a, b) {
    if (a[2] < NEAR && b[2] < NEAR) return null;
    if (a[2] >= NEAR && b[2] >= NEAR) return [a, b];
    const s = (NEAR - a[2]) / (b[2] - a[2]);
    const m = [a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s, NEAR];
    return a[2] < NEAR ? [m, b] : [a, m];
  }

  /** Clips a camera-space polygon to the near plane (Sutherland–Hodgman). */
  function clipPolygon(points) {
    const out = [];
    for (let i = 0; i < points.length; i++) {
      const a = points[i];
      const b = points[(i + 1) % points.length];
      const ina = a[2] >= NEAR;
      const inb = b[2] >= NEAR;
      if (ina) out.push(a);
      if (ina !== inb) {
        const s = (NEAR - a[2]) / (b[2] - a[2]);
        out.push([a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s, NEAR]);
      }
    }
    return out;
  }

  // ------------------------------------------------------------------
  // Drawing primitives (world coordinates in, canvas out)
  // ------------------------------------------------------------------

  /** Strokes the world segment a–b. */
  function strokeSegment(ctx, view, a, b) {
    const seg = clipSegment(toCamera(view, a), toCamera(view, b));
    if (!seg) return;
    const p = camToScreen(view, seg[0]);
    const q = camToScreen(view, seg[1]);
    ctx.beginPath();
    ctx.moveTo(p[0], p[1]);
    ctx.lineTo(q[0], q[1]);
    ctx.stroke();
  }

  /**
   * Strokes a polyline through rows [from, to] of an interleaved xyz
   * column, optionally ending at an extra point `last`.
   */
  function strokeColumnPath(ctx, view, column, from, to, last) {
    ctx.beginPath();
    let prev = null;
    let penDown = false;
    const visit = (p) => {
      const c = toCamera(view, p);
      if (prev) {
        const seg = clipSegment(prev, c);
        if (seg) {
          const a = camToScreen(view, seg[0]);
          const b = camToScreen(view, seg[1]);
          if (!penDown || seg[0] !== prev) ctx.moveTo(a[0], a[1]);
          ctx.lineTo(b[0], b[1]);
          penDown = seg[1] === c;
        } else {
          penDown = false;
        }
      }
      prev = c;
    };
    for (let i = from; i <= to; i++) visit([column[i * 3], column[i * 3 + 1], column[i * 3 + 2]]);
    if (last) visit(last);
    ctx.stroke();
  }

  /** Fills (and optionally strokes) a planar world polygon. */
  function fillPolygon(ctx, view, points, fill, stroke) {
    const poly = clipPolygon(points.map((p) => toCamera(view, p)));
    if (poly.length < 3) return;
    ctx.beginPath();
    poly.forEach((c, i) => {
      const s = camToScreen(view, c);
      if (i === 0) ctx.moveTo(s[0], s[1]);
      else ctx.lineTo(s[0], s[1]);
    });
    ctx.closePath();
    if (fill) {
      ctx.fillStyle = fill;
      ctx.fill();
    }
    if (stroke) {
      ctx.strokeStyle = stroke;
      ctx.stroke();
    }
  }

  /** Text at a world point, offset by (dx, dy) pixels; skipped if behind the camera. */
  function drawLabel(ctx, view, p, text, color, dx, dy, align) {
    const s = project(view, p);
    if (!s) return;
    ctx.fillStyle = color;
    ctx.textAlign = align || "left";
    ctx.fillText(text, s[0] + (dx || 0), s[1] + (dy || 0));
  }

  /** A world-space arrow a→b with a screen-space head. */
  function drawArrow(ctx, view, a, b, color, width) {
    ctx.strokeStyle = color;
    ctx.fillStyle = color;
    ctx.lineWidth = width;
    strokeSegment(ctx, view, a, b);
    const pa = project(view, a);
    const pb = project(view, b);
    if (!pa || !pb) return;
    const dx = pb[0] - pa[0];
    const dy = pb[1] - pa[1];
    const len = Math.hypot(dx, dy);
    if (len < 2) return;
    const head = Math.min(4 + 2.5 * width, 0.45 * len);
    const ux = dx / len;
    const uy = dy / len;
    ctx.beginPath();
    ctx.moveTo(pb[0], pb[1]);
    ctx.lineTo(pb[0] - head * ux + 0.5 * head * uy, pb[1] - head * uy - 0.5 * head * ux);
    ctx.lineTo(pb[0] - head * ux - 0.5 * head * uy, pb[1] - head * uy + 0.5 * head * ux);
    ctx.closePath();
    ctx.fill();
  }

  /** rgb() of a base colour shaded by a light factor in [0, 1]. */
  function shade(rgb, light) {
    const k = 0.55 + 0.45 * light;
    return `rgb(${Math.round(rgb[0] * k)}, ${Math.round(rgb[1] * k)}, ${Math.round(rgb[2] * k)})`;
  }

  /** Direction the scene is lit from (above, a little from the side). */
  const LIGHT = normalize([0.4, -0.3, 1]);

  /**
   * Draws the faces of a convex solid: each face {points, color}, points
   * counter-clockwise seen from outside. Faces turned away are skipped.
   */
  function drawConvex(ctx, view, faces, outline) {
    for (const face of faces) {
      const p = face.points;
      const normal = normalize(cross(sub(p[1], p[0]), sub(p[2], p[0])));
      const centre = scale(p.reduce((s, v) => add(s, v), [0, 0, 0]), 1 / p.length);
      if (dot(normal, sub(view.eye, centre)) <= 0) continue;
      const light = Math.max(0, dot(normal, LIGHT));
      fillPolygon(ctx, view, p, shade(face.color, light), outline);
    }
  }

  /** Faces of a box, given a centre, rotation matrix and half extents. */
  function boxFaces(centre, m, half, color) {
    const corner = (sx, sy, sz) =>
      add(centre, mulMat(m, [sx * half[0], sy * half[1], sz * half[2]]));
    const c = [];
    for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1]) c.push(corner(sx, sy, sz));
    // c index = 4*(sx>0) + 2*(sy>0) + (sz>0)
    const quads = [
      [4, 6, 7, 5], // +x
      [0, 1, 3, 2], // -x
      [2, 3, 7, 6], // +y
      [0, 4, 5, 1], // -y
      [1, 5, 7, 3], // +z
      [0, 2, 6, 4], // -z
    ];
    return quads.map((q) => ({ points: q.map((i) => c[i]), color: color }));
  }

  /** Faces of an upright cylinder (prism) with base centre `base`. */
  function cylinderFaces(base, radius, height, color, sides) {
    const ring = (z) => {
      const out = [];
      for (let i = 0; i < sides; i++) {
        const a = (2 * Math.PI * i) / sides;
        out.push([base[0] + radius * Math.cos(a), base[1] + radius * Math.sin(a), base[2] + z]);
      }
      return out;
    };
    const bottom = ring(0);
    const top = ring(height);
    const faces = [];
    for (let i = 0; i < sides; i++) {
      const j = (i + 1) % sides;
      faces.push({ points: [bottom[i], bottom[j], top[j], top[i]], color: color });
    }
    faces.push({ points: top, color: color });
    faces.push({ points: bottom.slice().reverse(), color: color });
    return faces;
  }

  /** A horizontal circle of world points. */
  function circlePoints(centre, radius, segments, axisU, axisV) {
    const out = [];
    for (let i = 0; i < segments; i++) {
      const a = (2 * Math.PI * i) / segments;
      out.push(add(centre, add(scale(axisU, radius * Math.cos(a)), scale(axisV, radius * Math.sin(a)))));
    }
    return out;
  }

  // ------------------------------------------------------------------
  // Scene parts
  // ------------------------------------------------------------------

  /** Sky gradient. */
  function drawBackground(ctx, view) {
    const g = ctx.createLinearGradient(0, 0, 0, view.height);
    g.addColorStop(0, COLOR.skyTop);
    g.addColorStop(1, COLOR.skyBottom);
    ctx.fillStyle = g;
    ctx.fillRect(0, 0, view.width, view.height);
  }

  /** Number for a grid label ("-2", "0.5"). */
  function gridNumber(v, step) {
    const digits = step >= 1 ? 0 : Math.ceil(-Math.log10(step));
    const s = v.toFixed(digits);
    return s === "-0" ? "0" : s;
  }

  /** Ground plane, metric grid with labels in metres, inertial axes. */
  function drawGround(ctx, view, extent) {
    const g = extent.grid;
    fillPolygon(ctx, view, [[g.x0, g.y0, 0], [g.x1, g.y0, 0], [g.x1, g.y1, 0], [g.x0, g.y1, 0]], COLOR.ground, null);
    const count = (a, b) => Math.round((b - a) / g.step);
    const nx = count(g.x0, g.x1);
    const ny = count(g.y0, g.y1);
    const major = (v) => Math.abs(Math.round(v / g.step) % 5) === 0;
    ctx.lineWidth = 1;
    for (let i = 0; i <= nx; i++) {
      const x = g.x0 + i * g.step;
      ctx.strokeStyle = major(x) ? COLOR.gridMajor : COLOR.gridMinor;
      strokeSegment(ctx, view, [x, g.y0, 0], [x, g.y1, 0]);
    }
    for (let j = 0; j <= ny; j++) {
      const y = g.y0 + j * g.step;
      ctx.strokeStyle = major(y) ? COLOR.gridMajor : COLOR.gridMinor;
      strokeSegment(ctx, view, [g.x0, y, 0], [g.x1, y, 0]);
    }
    // Labels along the grid edges nearer to the camera.
    const yEdge = view.eye[1] < 0.5 * (g.y0 + g.y1) ? g.y0 : g.y1;
    const xEdge = view.eye[0] < 0.5 * (g.x0 + g.x1) ? g.x0 : g.x1;
    const every = Math.max(1, Math.ceil(Math.max(nx, ny) / 14));
    const pad = 0.35 * g.step;
    ctx.font = "11px system-ui, sans-serif";
    ctx.textBaseline = "middle";
    for (let i = 0; i <= nx; i += every) {
      const x = g.x0 + i * g.step;
      const off = yEdge === g.y0 ? -pad : pad;
      drawLabel(ctx, view, [x, yEdge + off, 0], gridNumber(x, g.step) + " m", COLOR.gridLabel, 0, 0, "center");
    }
    for (let j = 0; j <= ny; j += every) {
      const y = g.y0 + j * g.step;
      const off = xEdge === g.x0 ? -pad : pad;
      drawLabel(ctx, view, [xEdge + off, y, 0], gridNumber(y, g.step) + " m", COLOR.gridLabel, 0, 0, "center");
    }
    ctx.font = "bold 12px system-ui, sans-serif";
    const yOff = yEdge === g.y0 ? -2.4 * pad : 2.4 * pad;
    const xOff = xEdge === g.x0 ? -2.6 * pad : 2.6 * pad;
    drawLabel(ctx, view, [0.5 * (g.x0 + g.x1), yEdge + yOff, 0], "x [m]", COLOR.gridLabel, 0, 0, "center");
    drawLabel(ctx, view, [xEdge + xOff, 0.5 * (g.y0 + g.y1), 0], "y [m]", COLOR.gridLabel, 0, 0, "center");
    ctx.textBaseline = "alphabetic";
  }

  /**
   * Orientation gizmo in the lower-left corner: the inertial x, y, z axes
   * as the camera sees them (always visible, whatever the view).
   */
  function drawGizmo(ctx, view) {
    const cx = 46;
    const cy = view.height - 58;
    const len = 30;
    ctx.fillStyle = "rgba(255, 255, 255, 0.7)";
    ctx.beginPath();
    ctx.arc(cx, cy, len + 12, 0, 2 * Math.PI);
    ctx.fill();
    const axes = [
      [[1, 0, 0], COLOR.axisX, "x"],
      [[0, 1, 0], COLOR.axisY, "y"],
      [[0, 0, 1], COLOR.axisZ, "z"],
    ];
    // Draw the axis pointing away from the viewer first.
    axes.sort((a, b) => dot(b[0], view.forward) - dot(a[0], view.forward));
    ctx.font = "bold 11px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.lineWidth = 2.5;
    ctx.lineCap = "round";
    for (const [axis, color, name] of axes) {
      const dx = len * dot(axis, view.right);
      const dy = -len * dot(axis, view.up);
      ctx.strokeStyle = color;
      ctx.beginPath();
      ctx.moveTo(cx, cy);
      ctx.lineTo(cx + dx, cy + dy);
      ctx.stroke();
      ctx.fillStyle = color;
      ctx.fillText(name, cx + 1.3 * dx, cy + 1.3 * dy);
    }
    ctx.lineCap = "butt";
    ctx.textBaseline = "alphabetic";
  }

  /** Desired path (dashed), flown trail up to now, and the rest faintly. */
  function drawPaths(ctx, view, data, state) {
    ctx.lineJoin = "round";
    ctx.setLineDash([6, 4]);
    ctx.strokeStyle = COLOR.desired;
    ctx.lineWidth = 1.5;
    strokeColumnPath(ctx, view, data.desired, 0, data.n - 1, null);
    ctx.setLineDash([]);
    ctx.globalAlpha = 0.18;
    ctx.strokeStyle = COLOR.flown;
    ctx.lineWidth = 1.2;
    strokeColumnPath(ctx, view, data.pos, Math.min(state.frame + 1, data.n - 1), data.n - 1, null);
    ctx.globalAlpha = 1;
    ctx.lineWidth = 2.4;
    strokeColumnPath(ctx, view, data.pos, 0, state.frame, state.position);
  }

  /** Shadow on the ground and a dashed drop line, for depth perception. */
  function drawShadow(ctx, view, vehicle, state) {
    const p = state.position;
    if (p[2] <= 0) return;
    const ground = [p[0], p[1], 0];
    const r = Math.hypot(vehicle.arm[0], vehicle.arm[1]) + vehicle.rotor_radius;
    fillPolygon(ctx, view, circlePoints(ground, r, 28, [1, 0, 0], [0, 1, 0]), COLOR.shadow, null);
    ctx.strokeStyle = "rgba(60, 70, 80, 0.35)";
    ctx.lineWidth = 1;
    ctx.setLineDash([1, 3]);
    strokeSegment(ctx, view, p, ground);
    ctx.setLineDash([]);
  }

  /**
   * Draws the quadcopter: X-frame arms, central body, four rotor discs with
   * a blade line at the integrated (stroboscopically slowed) angle, and, if
   * asked, body axes and rotor numbers.
   */
  function drawVehicle(ctx, view, vehicle, state, options) {
    const p = state.position;
    const m = quatToMatrix(state.attitude);
    const lx = vehicle.arm[0];
    const ly = vehicle.arm[1];
    const r = vehicle.rotor_radius;
    const lift = 0.18 * r; // rotor plane above the arms
    const world = (b) => add(p, mulMat(m, b));
    const up = mulMat(m, [0, 0, 1]);
    const bx = mulMat(m, [1, 0, 0]);
    const by = mulMat(m, [0, 1, 0]);

    const parts = [];
    // Arms (the X) and motor hubs.
    ROTOR_SIGNS.forEach(([sx, sy]) => {
      const tip = world([sx * lx, sy * ly, 0]);
      parts.push({
        depth: toCamera(view, scale(add(p, tip), 0.5))[2],
        draw: () => {
          ctx.strokeStyle = COLOR.frame;
          ctx.lineCap = "round";
          ctx.lineWidth = pixels(view, tip, 0.16 * Math.min(lx, ly), 1.5, 14);
          strokeSegment(ctx, view, p, tip);
          ctx.lineWidth = pixels(view, tip, 0.3 * r, 2, 18);
          strokeSegment(ctx, view, tip, add(tip, scale(up, lift)));
          ctx.lineCap = "butt";
        },
      });
    });
    // Central body: a flat box, slightly longer along body x (the front).
    const half = [0.42 * lx, 0.3 * ly, 0.14 * Math.min(lx, ly)];
    parts.push({
      depth: toCamera(view, p)[2],
      draw: () => {
        ctx.lineWidth = 0.8;
        drawConvex(ctx, view, boxFaces(p, m, half, COLOR.body), "rgba(30, 40, 50, 0.6)");
      },
    });
    // Rotors.
    ROTOR_SIGNS.forEach(([sx, sy], k) => {
      const centre = world([sx * lx, sy * ly, lift]);
      const color = SPIN[k] > 0 ? COLOR.rotorCCW : COLOR.rotorCW;
      parts.push({
        depth: toCamera(view, centre)[2],
        draw: () => drawRotor(ctx, view, centre, bx, by, r, state.phase[k], color),
      });
    });
    parts.sort((a, b) => b.depth - a.depth);
    parts.forEach((part) => part.draw());

    if (options.axes) {
      const len = 1.35 * (Math.max(lx, ly) + r);
      const w = pixels(view, p, 0.012, 1.5, 4);
      ctx.font = "bold 11px system-ui, sans-serif";
      ctx.textBaseline = "middle";
      [[bx, COLOR.axisX, "x"], [by, COLOR.axisY, "y"], [up, COLOR.axisZ, "z"]].forEach(([axis, color, name]) => {
        const tip = add(p, scale(axis, len));
        drawArrow(ctx, view, p, tip, color, w);
        drawLabel(ctx, view, add(p, scale(axis, 1.15 * len)), name, color, 0, 0, "center");
      });
    }
    if (options.rotorNumbers && pixels(view, p, r, 0, 1000) > 9) {
      ctx.font = "bold 11px system-ui, sans-serif";
      ctx.textBaseline = "middle";
      ROTOR_SIGNS.forEach(([sx, sy], k) => {
        const at = world([sx * (lx + 1.25 * r * 0.7071), sy * (ly + 1.25 * r * 0.7071), lift]);
        drawLabel(ctx, view, at, String(k + 1), "#263238", 0, 0, "center");
      });
    }
    ctx.textBaseline = "alphabetic";
  }

  /** One rotor: translucent disc, rim, and a two-bladed line at angle `phase`. */
  function drawRotor(ctx, view, centre, bx, by, r, phase, color) {
    const disc = circlePoints(centre, r, 32, bx, by);
    ctx.lineWidth = 1.2;
    ctx.save();
    ctx.globalAlpha *= 0.3;
    fillPolygon(ctx, view, disc, color, null);
    ctx.restore();
    fillPolygon(ctx, view, disc, null, color);
    const blade = add(scale(bx, Math.cos(phase)), scale(by, Math.sin(phase)));
    ctx.strokeStyle = color;
    ctx.lineCap = "round";
    ctx.lineWidth = pixels(view, centre, 0.12 * r, 1.5, 7);
    strokeSegment(ctx, view, add(centre, scale(blade, -0.92 * r)), add(centre, scale(blade, 0.92 * r)));
    ctx.lineCap = "butt";
  }

  /** A robot stand-in: a cylinder body with a box head, base at `position`. */
  function drawRobot(ctx, view, obj) {
    const h = obj.height;
    const radius = Math.max(0.08, 0.16 * h);
    const base = obj.position;
    ctx.lineWidth = 0.6;
    const outline = "rgba(40, 50, 60, 0.35)";
    drawConvex(ctx, view, cylinderFaces(base, radius, 0.72 * h, COLOR.robotBody, 20), outline);
    const head = [base[0], base[1], base[2] + 0.86 * h];
    const identity = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
    drawConvex(ctx, view, boxFaces(head, identity, [0.85 * radius, 0.85 * radius, 0.14 * h], COLOR.robotHead), outline);
    ctx.font = "11px system-ui, sans-serif";
    drawLabel(ctx, view, [base[0], base[1], base[2] + 1.08 * h], "robot", "#37474f", 0, 0, "center");
  }

  /** A marker: a pole from the ground, a dot and its label. */
  function drawMarker(ctx, view, obj) {
    const p = obj.position;
    ctx.strokeStyle = COLOR.marker;
    ctx.lineWidth = 1.5;
    if (p[2] > 0) strokeSegment(ctx, view, [p[0], p[1], 0], p);
    const s = project(view, p);
    if (!s) return;
    ctx.fillStyle = COLOR.marker;
    ctx.beginPath();
    ctx.arc(s[0], s[1], 4, 0, 2 * Math.PI);
    ctx.fill();
    ctx.font = "12px system-ui, sans-serif";
    ctx.textBaseline = "middle";
    ctx.textAlign = "left";
    ctx.fillText(obj.label, s[0] + 7, s[1]);
    ctx.textBaseline = "alphabetic";
  }

  /** Numbered badge beside a ghost. */
  function drawBadge(ctx, view, p, number) {
    const s = project(view, p);
    if (!s) return;
    const x = s[0] + 16;
    const y = s[1] - 16;
    ctx.globalAlpha = 1;
    ctx.fillStyle = COLOR.ghostBadge;
    ctx.beginPath();
    ctx.arc(x, y, 9, 0, 2 * Math.PI);
    ctx.fill();
    ctx.fillStyle = "#fff";
    ctx.font = "bold 11px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.fillText(String(number), x, y + 0.5);
    ctx.textBaseline = "alphabetic";
  }

  /** Wind arrow above the vehicle, 0.3 m per m/s (at most 2.5 m), labelled. */
  function drawWind(ctx, view, vehicle, state) {
    const w = state.wind;
    const speed = norm(w);
    const base = add(state.position, [0, 0, 2.2 * (vehicle.arm[0] + vehicle.rotor_radius) + 0.25]);
    ctx.font = "12px system-ui, sans-serif";
    ctx.textBaseline = "middle";
    if (speed < 1e-3) {
      drawLabel(ctx, view, base, "wind 0.0 m/s", COLOR.wind, 0, 0, "center");
    } else {
      const len = Math.min(2.5, 0.3 * speed);
      const tip = add(base, scale(w, len / speed));
      drawArrow(ctx, view, base, tip, COLOR.wind, 2.5);
      drawLabel(ctx, view, tip, `wind ${speed.toFixed(1)} m/s`, COLOR.wind, 8, 0, "left");
    }
    ctx.textBaseline = "alphabetic";
  }

  // ------------------------------------------------------------------
  // Readout and legend
  // ------------------------------------------------------------------

  /** Fixed-point number padded to `width`, without "-0.00". */
  function fmt(v, digits, width) {
    let s = v.toFixed(digits);
    if (/^-0\.?0*$/.test(s)) s = s.slice(1);
    return s.padStart(width || 0);
  }

  /** The readout text for a state. */
  function readoutText(data, state) {
    const p = state.position;
    const d = state.desired;
    const q = state.attitude;
    const e = eulerZYX(q);
    const lines = [];
    lines.push(`t        ${fmt(state.time, 3, 8)} s    frame ${state.frame} / ${data.n - 1}`);
    lines.push(`position x ${fmt(p[0], 3, 7)}  y ${fmt(p[1], 3, 7)}  z ${fmt(p[2], 3, 7)} m`);
    lines.push(`desired  x ${fmt(d[0], 3, 7)}  y ${fmt(d[1], 3, 7)}  z ${fmt(d[2], 3, 7)} m`);
    lines.push(`error    |r − r_d| = ${fmt(norm(sub(p, d)), 3)} m`);
    lines.push(`q        w ${fmt(q[0], 4, 7)}  x ${fmt(q[1], 4, 7)}  y ${fmt(q[2], 4, 7)}  z ${fmt(q[3], 4, 7)}`);
    if (e.defined) {
      lines.push(
        `ZYX      ψ ${fmt(e.yaw * DEG, 2, 7)}°  θ ${fmt(e.pitch * DEG, 2, 7)}°  φ ${fmt(e.roll * DEG, 2, 7)}°`
      );
    } else {
      lines.push(`ZYX      ψ       —   θ ${fmt(e.pitch * DEG, 2, 7)}°  φ       —`);
      lines.push(`         undefined (gimbal lock, |cos θ| < 1e-6)`);
    }
    const w = state.rotors;
    lines.push(`rotors   Ω1 ${fmt(w[0], 1, 6)}  Ω2 ${fmt(w[1], 1, 6)}  Ω3 ${fmt(w[2], 1, 6)}  Ω4 ${fmt(w[3], 1, 6)} rad/s`);
    if (state.wind) {
      const v = state.wind;
      lines.push(`wind     x ${fmt(v[0], 2, 7)}  y ${fmt(v[1], 2, 7)}  z ${fmt(v[2], 2, 7)} m/s`);
    }
    return lines.join("\n");
  }

  /** Static legend (no user data in it). */
  function legendHtml(hasWind) {
    const rows = [
      `<span class="swatch" style="border-color:${COLOR.flown}"></span>flown path`,
      `<span class="swatch dashed" style="border-color:${COLOR.desired}"></span>desired path`,
      `<span class="dot" style="background:${COLOR.rotorCCW}"></span>rotors 1, 3 (CCW from above)`,
      `<span class="dot" style="background:${COLOR.rotorCW}"></span>rotors 2, 4 (CW from above)`,
      `<span class="swatch" style="border-color:${COLOR.axisX}"></span>x  ` +
        `<span class="swatch" style="border-color:${COLOR.axisY}"></span>y  ` +
        `<span class="swatch" style="border-color:${COLOR.axisZ}"></span>z body axes`,
    ];
    if (hasWind) rows.push(`<span class="swatch" style="border-color:${COLOR.wind}"></span>wind (0.3 m per m/s)`);
    rows.push(`<small>blades drawn at 1/${Math.round(1 / STROBE)} of the logged speed</small>`);
    return rows.join("<br>");
  }

  // ------------------------------------------------------------------
  // The application: state, rendering, controls
  // ------------------------------------------------------------------

  function start() {
    const data = loadData();
    const extent = sceneExtent(data);
    const el = (id) => document.getElementById(id);
    const canvas = el("scene");
    const ctx = canvas.getContext("2d");
    const slider = el("time");
    const playButton = el("play");
    const followBox = el("follow");
    const ghostBox = el("show-ghosts");

    document.title = data.title || document.title;
    el("title").textContent = data.title || "quatcopter replay";
    el("legend").innerHTML = legendHtml(Boolean(data.wind));
    slider.min = String(data.start);
    slider.max = String(data.end);

    const app = {
      state: sampleAt(data, data.start),
      playing: false,
      speed: 1,
      lastTick: null,
      camera: defaultCamera(extent),
      follow: false,
      vehicleScale: 1,
      ghosts: data.ghostTimes.slice(),
      showGhosts: true,
      dirty: true,
    };

    // --- time ---------------------------------------------------------

    /** Moves to time t (clamped), updates the slider and redraws. */
    function setTime(t, fromSlider) {
      if (typeof t !== "number" || !isFinite(t)) return;
      app.state = sampleAt(data, t);
      if (!fromSlider) slider.value = String(app.state.time);
      el("time-label").textContent = `${fmt(app.state.time, 2)} / ${fmt(data.end, 2)} s`;
      render();
    }

    /** Steps to the previous (dir < 0) or next (dir > 0) logged frame. */
    function stepFrame(dir) {
      pause();
      const t = app.state.time;
      const { i, f } = locate(data, t);
      let j;
      if (dir > 0) j = Math.min(data.n - 1, i + 1);
      else j = f > 0 ? i : Math.max(0, i - 1);
      setTime(data.t[j]);
    }

    function play() {
      if (app.state.time >= data.end) setTime(data.start);
      app.playing = true;
      app.lastTick = null;
      playButton.innerHTML = "&#10073;&#10073;";
    }

    function pause() {
      app.playing = false;
      playButton.innerHTML = "&#9654;";
    }

    /** Animation loop: advances time while playing. */
    function tick(now) {
      if (app.playing) {
        if (app.lastTick !== null) {
          const dt = Math.min(0.25, (now - app.lastTick) / 1000);
          const next = app.state.time + dt * app.speed;
          setTime(next);
          if (next >= data.end) pause();
        }
        app.lastTick = now;
      } else if (app.dirty) {
        render();
      }
      requestAnimationFrame(tick);
    }

    // --- drawing ------------------------------------------------------

    /** Keeps the canvas backing store at the element size × devicePixelRatio. */
    function resizeCanvas() {
      const dpr = window.devicePixelRatio || 1;
      const w = Math.max(1, canvas.clientWidth);
      const h = Math.max(1, canvas.clientHeight);
      if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
        canvas.width = Math.round(w * dpr);
        canvas.height = Math.round(h * dpr);
      }
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      return [w, h];
    }

    /** Draws the whole scene for the current state. */
    function render() {
      app.dirty = false;
      const state = app.state;
      if (app.follow) app.camera.target = state.position.slice();
      const [w, h] = resizeCanvas();
      const view = makeView(app.camera, w, h);
      const v = data.vehicle;
      const k = app.vehicleScale;
      const vehicle = { arm: [k * v.arm[0], k * v.arm[1]], rotor_radius: k * v.rotor_radius };
      drawBackground(ctx, view);
      drawGround(ctx, view, extent);
      drawPaths(ctx, view, data, state);
      drawShadow(ctx, view, vehicle, state);

      const items = [];
      for (const obj of data.objects) {
        const at = obj.position;
        items.push({
          depth: toCamera(view, at)[2],
          draw: () => (obj.kind === "robot" ? drawRobot(ctx, view, obj) : drawMarker(ctx, view, obj)),
        });
      }
      if (app.showGhosts) {
        app.ghosts.forEach((t, index) => {
          const ghost = sampleAt(data, t);
          items.push({
            depth: toCamera(view, ghost.position)[2],
            draw: () => {
              ctx.save();
              ctx.globalAlpha = GHOST_ALPHA;
              drawVehicle(ctx, view, vehicle, ghost, { axes: false, rotorNumbers: false });
              ctx.restore();
              drawBadge(ctx, view, ghost.position, index + 1);
            },
          });
        });
      }
      items.push({
        depth: toCamera(view, state.position)[2],
        draw: () => drawVehicle(ctx, view, vehicle, state, { axes: true, rotorNumbers: true }),
      });
      items.sort((a, b) => b.depth - a.depth);
      items.forEach((item) => item.draw());
      if (state.wind) drawWind(ctx, view, vehicle, state);
      drawGizmo(ctx, view);
      el("readout").textContent = readoutText(data, state);
    }

    // --- ghosts -------------------------------------------------------

    /** Rebuilds the numbered ghost buttons. */
    function rebuildGhostStrip() {
      app.ghosts.sort((a, b) => a - b);
      const strip = el("ghost-strip");
      strip.textContent = "";
      app.ghosts.forEach((t, index) => {
        const b = document.createElement("button");
        b.type = "button";
        b.className = "ghost";
        b.title = `Jump to ghost ${index + 1} (shift-click removes it)`;
        const num = document.createElement("b");
        num.textContent = String(index + 1);
        b.appendChild(num);
        b.appendChild(document.createTextNode(`${fmt(t, 2)} s`));
        b.addEventListener("click", (event) => {
          if (event.shiftKey) {
            app.ghosts.splice(index, 1);
            rebuildGhostStrip();
            render();
          } else {
            pause();
            setTime(t);
          }
          b.blur();
        });
        strip.appendChild(b);
      });
    }

    // --- camera interaction -----------------------------------------

    function resetView() {
      app.camera = defaultCamera(extent);
      setFollow(false);
      render();
    }

    function setFollow(on) {
      app.follow = on;
      followBox.checked = on;
      if (on) {
        // Close enough to see the vehicle well, never farther than now.
        const v = data.vehicle;
        const size = app.vehicleScale * (Math.max(v.arm[0], v.arm[1]) + v.rotor_radius);
        app.camera.distance = Math.min(app.camera.distance, Math.max(1.5, 10 * size));
      }
      render();
    }

    function attachMouse() {
      let drag = null;
      canvas.addEventListener("contextmenu", (e) => e.preventDefault());
      canvas.addEventListener("pointerdown", (e) => {
        drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.button === 1 || e.shiftKey };
        canvas.setPointerCapture(e.pointerId);
        canvas.classList.add("dragging");
      });
      canvas.addEventListener("pointermove", (e) => {
        if (!drag) return;
        const dx = e.clientX - drag.x;
        const dy = e.clientY - drag.y;
        drag.x = e.clientX;
        drag.y = e.clientY;
        const cam = app.camera;
        if (drag.pan) {
          if (app.follow) setFollow(false);
          const view = makeView(cam, canvas.clientWidth, canvas.clientHeight);
          const perPixel = cam.distance / view.focal;
          cam.target = add(cam.target, add(scale(view.right, -dx * perPixel), scale(view.up, dy * perPixel)));
        } else {
          cam.azimuth -= dx * 0.008;
          cam.elevation = Math.min(89 / DEG, Math.max(-80 / DEG, cam.elevation + dy * 0.008));
        }
        render();
      });
      const end = (e) => {
        drag = null;
        canvas.classList.remove("dragging");
        if (canvas.hasPointerCapture(e.pointerId)) canvas.releasePointerCapture(e.pointerId);
      };
      canvas.addEventListener("pointerup", end);
      canvas.addEventListener("pointercancel", end);
      canvas.addEventListener(
        "wheel",
        (e) => {
          e.preventDefault();
          const unit = e.deltaMode === 1 ? 16 : e.deltaMode === 2 ? 400 : 1;
          const factor = Math.exp(e.deltaY * unit * 0.0015);
          app.camera.distance = Math.min(1e4, Math.max(0.2, app.camera.distance * factor));
          render();
        },
        { passive: false }
      );
      canvas.addEventListener("dblclick", resetView);
    }

    // --- controls and keyboard ----------------------------------------

    function attachControls() {
      playButton.addEventListener("click", () => {
        if (app.playing) pause();
        else play();
        playButton.blur();
      });
      el("step-back").addEventListener("click", () => stepFrame(-1));
      el("step-forward").addEventListener("click", () => stepFrame(1));
      el("speed").addEventListener("change", (e) => {
        app.speed = parseFloat(e.target.value);
      });
      slider.addEventListener("input", () => setTime(parseFloat(slider.value), true));
      el("vehicle-scale").addEventListener("change", (e) => {
        app.vehicleScale = parseFloat(e.target.value);
        render();
      });
      followBox.addEventListener("change", () => setFollow(followBox.checked));
      ghostBox.addEventListener("change", () => {
        app.showGhosts = ghostBox.checked;
        render();
      });
      el("add-ghost").addEventListener("click", () => {
        if (!app.ghosts.includes(app.state.time)) app.ghosts.push(app.state.time);
        rebuildGhostStrip();
        render();
      });
      el("clear-ghosts").addEventListener("click", () => {
        app.ghosts = [];
        rebuildGhostStrip();
        render();
      });
      document.addEventListener("keydown", (e) => {
        if (e.target && e.target.tagName === "SELECT") return;
        if (e.key === " " || e.code === "Space") {
          e.preventDefault();
          if (app.playing) pause();
          else play();
        } else if (e.key === "ArrowRight" || e.key === "ArrowUp") {
          e.preventDefault();
          stepFrame(1);
        } else if (e.key === "ArrowLeft" || e.key === "ArrowDown") {
          e.preventDefault();
          stepFrame(-1);
        }
      });
      window.addEventListener("resize", () => {
        app.dirty = true;
      });
    }

    // --- test hook ----------------------------------------------------

    Object.assign(hook, {
      duration: data.end - data.start,
      startTime: data.start,
      endTime: data.end,
      frameCount: data.n,
      setTime: (t) => setTime(Number(t)),
      getTime: () => app.state.time,
      play: play,
      pause: pause,
      isPlaying: () => app.playing,
      stepFrame: stepFrame,
      setSpeed: (s) => {
        app.speed = Number(s);
        el("speed").value = String(s);
      },
      setFollow: (on) => setFollow(Boolean(on)),
      /** Position [x, y, z] of the vehicle as drawn now (interpolated). */
      vehiclePosition: () => app.state.position.slice(),
      /** Attitude [qw, qx, qy, qz] as drawn now (normalised, interpolated). */
      vehicleAttitude: () => app.state.attitude.slice(),
      ghostTimes: () => app.ghosts.slice(),
    });

    attachMouse();
    attachControls();
    rebuildGhostStrip();
    setTime(data.start);
    requestAnimationFrame(tick);
    hook.readyAt = performance.now();
    hook.ready = true;
  }

  try {
    start();
  } catch (err) {
    reportFatal(err);
  }
})();
