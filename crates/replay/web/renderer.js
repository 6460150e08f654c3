/*
 * quatcopter renderer: the 3-D scene of replay.html and of the live page
 * (`quatcopter serve`), one renderer for both. It draws on a canvas 2-D
 * with a small perspective camera: metric ground grid, the X-frame vehicle
 * with spinning rotor discs and body axes, flown and desired paths (a gap
 * where a sample has no desired position), scene objects, the wind arrow,
 * numbered ghost snapshots. It fetches nothing.
 *
 * Conventions (as in the simulator): inertial frame z up; quaternion
 * q = (qw, qx, qy, qz), Hamilton, rotating body vectors into the inertial
 * frame; rotor 1 at (+lx, +ly), 2 at (-lx, +ly), 3 at (-lx, -ly),
 * 4 at (+lx, -ly); rotors 1 and 3 spin counter-clockwise seen from above,
 * 2 and 4 clockwise.
 *
 * Framing: `fitCamera` places the camera so that a box (the paths, the
 * objects, the wind arrow, the vehicle) fills the view with a margin, at
 * any size from a 0.5 m hover to a 50 m path; labels (grid numbers, marker
 * labels, ghost badges) are placed only where they overlap no label
 * already drawn in the frame (`labels`).
 *
 * Exposes window.QuatcopterRenderer (see the end of this file).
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
  // Scene extent and the metric grid
  // ------------------------------------------------------------------

  /** Smallest "nice" step (1, 2, 5 × 10^k) at least `raw`. */
  function niceStep(raw) {
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
    return 10 * p;
  }

  /** A box that holds nothing yet: grow it with growBox / growColumn. */
  function emptyBox() {
    return { lo: [Infinity, Infinity, Infinity], hi: [-Infinity, -Infinity, -Infinity] };
  }

  /** Grows `box` to hold the point p (points with a non-finite value are skipped). */
  function growBox(box, p) {
    if (!(isFinite(p[0]) && isFinite(p[1]) && isFinite(p[2]))) return box;
    for (let k = 0; k < 3; k++) {
      box.lo[k] = Math.min(box.lo[k], p[k]);
      box.hi[k] = Math.max(box.hi[k], p[k]);
    }
    return box;
  }

  /** Grows `box` by rows [0, count) of an interleaved xyz column. */
  function growColumn(box, column, count) {
    for (let i = 0; i < count; i++) growBox(box, [column[i * 3], column[i * 3 + 1], column[i * 3 + 2]]);
    return box;
  }

  /** Grows `box` by `r` metres on every side. */
  function padBox(box, r) {
    return { lo: box.lo.map((v) => v - r), hi: box.hi.map((v) => v + r) };
  }

  /**
   * What a scene must show: the box of its content (paths, objects, the
   * wind arrow at `maxWind` m/s above the vehicle's path), padded by the
   * vehicle's size, down to the ground (z = 0), at least `minSpan` m
   * across; and the metric grid under it (about 8 steps across).
   */
  function sceneExtent(content, vehicle, maxWind) {
    const size = Math.max(vehicle.arm[0], vehicle.arm[1]) + vehicle.rotor_radius;
    let box = { lo: content.lo.slice(), hi: content.hi.slice() };
    if (!isFinite(box.lo[0])) box = { lo: [0, 0, 0], hi: [0, 0, 0] };
    if (maxWind > 0) {
      // The arrow: based 2.2 sizes + 0.25 m above the vehicle, up to 2.5 m long.
      const len = Math.min(2.5, 0.3 * maxWind);
      box.hi[2] += 2.2 * size + 0.25;
      box = padBox(box, len);
    }
    box = padBox(box, 1.5 * size);
    box.lo[2] = Math.min(box.lo[2], 0);
    box.hi[2] = Math.max(box.hi[2], 0);
    const minSpan = Math.max(1, 8 * size);
    for (let k = 0; k < 2; k++) {
      const extra = 0.5 * (minSpan - (box.hi[k] - box.lo[k]));
      if (extra > 0) {
        box.lo[k] -= extra;
        box.hi[k] += extra;
      }
    }
    const span = Math.max(box.hi[0] - box.lo[0], box.hi[1] - box.lo[1]);
    const step = niceStep(span / 8);
    const grid = {
      step: step,
      x0: Math.floor(box.lo[0] / step) * step,
      x1: Math.ceil(box.hi[0] / step) * step,
      y0: Math.floor(box.lo[1] / step) * step,
      y1: Math.ceil(box.hi[1] / step) * step,
    };
    return { lo: box.lo, hi: box.hi, span: span, grid: grid };
  }

  // ------------------------------------------------------------------
  // Camera: orbit around a target, perspective projection
  // ------------------------------------------------------------------

  /** The eight corners of a box. */
  function corners(box) {
    const out = [];
    for (const x of [box.lo[0], box.hi[0]])
      for (const y of [box.lo[1], box.hi[1]]) for (const z of [box.lo[2], box.hi[2]]) out.push([x, y, z]);
    return out;
  }

  /** Margins kept free around a fitted scene, as fractions of the view. */
  const FIT_MARGIN = { left: 0.06, right: 0.06, top: 0.1, bottom: 0.11 };

  /**
   * The camera that shows `extent`'s box whole in a width × height view:
   * looking from the azimuth and elevation given (default −62°, 30°), at
   * the distance where the box's projected corners just fit inside the
   * margins (FIT_MARGIN), centred on them.
   */
  function fitCamera(extent, width, height, azimuth, elevation) {
    const cam = {
      target: [
        0.5 * (extent.lo[0] + extent.hi[0]),
        0.5 * (extent.lo[1] + extent.hi[1]),
        0.5 * (extent.lo[2] + extent.hi[2]),
      ],
      distance: 1,
      azimuth: azimuth === undefined ? -62 / DEG : azimuth,
      elevation: elevation === undefined ? 30 / DEG : elevation,
      fov: 45 / DEG,
    };
    const pts = corners(extent);
    const x0 = FIT_MARGIN.left * width;
    const x1 = (1 - FIT_MARGIN.right) * width;
    const y0 = FIT_MARGIN.top * height;
    const y1 = (1 - FIT_MARGIN.bottom) * height;
    const bounds = (d) => {
      cam.distance = d;
      const view = makeView(cam, width, height);
      let b = [Infinity, Infinity, -Infinity, -Infinity];
      for (const p of pts) {
        const c = toCamera(view, p);
        if (c[2] < NEAR) return null;
        const s = camToScreen(view, c);
        b = [Math.min(b[0], s[0]), Math.min(b[1], s[1]), Math.max(b[2], s[0]), Math.max(b[3], s[1])];
      }
      return { b, view };
    };
    const fits = (d) => {
      const r = bounds(d);
      if (!r) return false;
      const [l, t, rt, bt] = r.b;
      // Fits when its size fits (the centring below moves it into place).
      return rt - l <= x1 - x0 && bt - t <= y1 - y0;
    };
    const size = Math.max(1e-3, Math.hypot(extent.hi[0] - extent.lo[0], extent.hi[1] - extent.lo[1], extent.hi[2] - extent.lo[2]));
    for (let pass = 0; pass < 3; pass++) {
      let lo = 0.05 * size;
      let hi = 100 * size;
      for (let i = 0; i < 50; i++) {
        const mid = Math.sqrt(lo * hi);
        if (fits(mid)) hi = mid;
        else lo = mid;
      }
      const r = bounds(hi);
      cam.distance = hi;
      if (!r) break;
      // Centre the projected box in the free area: move the target along
      // the camera's right and up axes by the pixel offset at its depth.
      const [l, t, rt, bt] = r.b;
      const dx = 0.5 * (l + rt) - 0.5 * (x0 + x1);
      const dy = 0.5 * (t + bt) - 0.5 * (y0 + y1);
      const perPixel = cam.distance / r.view.focal;
      cam.target = add(cam.target, add(scale(r.view.right, dx * perPixel), scale(r.view.up, -dy * perPixel)));
    }
    return cam;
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
    for (let i = from; i <= to; i++) {
      const p = [column[i * 3], column[i * 3 + 1], column[i * 3 + 2]];
      // A sample with no value (NaN: no desired position then) lifts the pen.
      if (isFinite(p[0]) && isFinite(p[1]) && isFinite(p[2])) visit(p);
      else prev = null;
    }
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

  /**
   * The labels drawn in the current frame, as screen rectangles
   * [x0, y0, x1, y1]: a label is drawn only where it overlaps none of them.
   */
  let labels = [];

  /** Forgets the labels of the last frame. */
  function beginLabels() {
    labels = [];
  }

  /** Whether the rectangle r overlaps a label already drawn (with a 1 px gap). */
  function overlapsLabel(r) {
    return labels.some((q) => r[0] < q[2] + 1 && q[0] < r[2] + 1 && r[1] < q[3] + 1 && q[1] < r[3] + 1);
  }

  /** The screen rectangle of `text` drawn at (x, y) with the context's font. */
  function textBox(ctx, text, x, y, align, baseline) {
    const w = ctx.measureText(text).width;
    const size = parseFloat(/(\d+(?:\.\d+)?)px/.exec(ctx.font)?.[1] || "12");
    const x0 = align === "center" ? x - 0.5 * w : align === "right" ? x - w : x;
    const y0 = baseline === "middle" ? y - 0.6 * size : baseline === "top" ? y : y - size;
    return [x0, y0, x0 + w, y0 + 1.2 * size];
  }

  /**
   * Text at a world point, at the first of `offsets` ([dx, dy, align] in
   * pixels) where it overlaps no label of this frame; skipped when every
   * place overlaps or the point is behind the camera. Returns whether it
   * was drawn.
   */
  function placeLabel(ctx, view, p, text, color, offsets) {
    const s = project(view, p);
    if (!s) return false;
    const baseline = ctx.textBaseline;
    for (const [dx, dy, align] of offsets) {
      const r = textBox(ctx, text, s[0] + dx, s[1] + dy, align, baseline);
      if (overlapsLabel(r)) continue;
      labels.push(r);
      ctx.fillStyle = color;
      ctx.textAlign = align;
      ctx.fillText(text, s[0] + dx, s[1] + dy);
      return true;
    }
    return false;
  }

  /** Text at a world point, offset by (dx, dy) pixels, where it overlaps no other label. */
  function drawLabel(ctx, view, p, text, color, dx, dy, align) {
    return placeLabel(ctx, view, p, text, color, [[dx || 0, dy || 0, align || "left"]]);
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
  }

  /**
   * The grid's labels (metres) along its edges nearer to the camera, and
   * the axis names: drawn last in a frame, each only where it overlaps
   * nothing labelled before.
   */
  function drawGridLabels(ctx, view, extent) {
    const g = extent.grid;
    const count = (a, b) => Math.round((b - a) / g.step);
    const nx = count(g.x0, g.x1);
    const ny = count(g.y0, g.y1);
    const yEdge = view.eye[1] < 0.5 * (g.y0 + g.y1) ? g.y0 : g.y1;
    const xEdge = view.eye[0] < 0.5 * (g.x0 + g.x1) ? g.x0 : g.x1;
    const every = Math.max(1, Math.ceil(Math.max(nx, ny) / 14));
    const pad = 0.35 * g.step;
    ctx.textBaseline = "middle";
    ctx.font = "bold 12px system-ui, sans-serif";
    const yOff = yEdge === g.y0 ? -2.4 * pad : 2.4 * pad;
    const xOff = xEdge === g.x0 ? -2.6 * pad : 2.6 * pad;
    drawLabel(ctx, view, [0.5 * (g.x0 + g.x1), yEdge + yOff, 0], "x [m]", COLOR.gridLabel, 0, 0, "center");
    drawLabel(ctx, view, [xEdge + xOff, 0.5 * (g.y0 + g.y1), 0], "y [m]", COLOR.gridLabel, 0, 0, "center");
    ctx.font = "11px system-ui, sans-serif";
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

  /**
   * The desired path (dashed; gaps where a sample has none), the flown
   * trail up to now (rows [0, upto] and the point `last`), and the rest of
   * the flight faintly (rows (upto, count)).
   * paths = { desired: {column, count}, flown: {column, count, upto, last} }.
   */
  function drawPaths(ctx, view, paths) {
    ctx.lineJoin = "round";
    const d = paths.desired;
    const f = paths.flown;
    if (d && d.count > 1) {
      ctx.setLineDash([6, 4]);
      ctx.strokeStyle = COLOR.desired;
      ctx.lineWidth = 1.5;
      strokeColumnPath(ctx, view, d.column, 0, d.count - 1, null);
      ctx.setLineDash([]);
    }
    if (!f || f.count < 1) return;
    const upto = Math.min(f.upto === undefined ? f.count - 1 : f.upto, f.count - 1);
    if (upto < f.count - 1) {
      ctx.globalAlpha = 0.18;
      ctx.strokeStyle = COLOR.flown;
      ctx.lineWidth = 1.2;
      strokeColumnPath(ctx, view, f.column, upto + 1, f.count - 1, null);
      ctx.globalAlpha = 1;
    }
    ctx.strokeStyle = COLOR.flown;
    ctx.lineWidth = 2.4;
    strokeColumnPath(ctx, view, f.column, 0, upto, f.last || null);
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
    placeLabel(ctx, view, p, obj.label, COLOR.marker, [
      [7, 0, "left"],
      [-7, 0, "right"],
      [0, -12, "center"],
      [0, 12, "center"],
      [7, -12, "left"],
      [-7, 12, "right"],
    ]);
    ctx.textBaseline = "alphabetic";
  }

  /** Numbered badge beside a ghost, where it overlaps no other label (else none). */
  function drawBadge(ctx, view, p, number) {
    const s = project(view, p);
    if (!s) return;
    for (const [ox, oy] of [[16, -16], [-16, -16], [16, 16], [-16, 16], [0, -26], [0, 26], [26, 0], [-26, 0]]) {
      const x = s[0] + ox;
      const y = s[1] + oy;
      const r = [x - 9, y - 9, x + 9, y + 9];
      if (overlapsLabel(r)) continue;
      labels.push(r);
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
      return;
    }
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
  // Numbers and legend
  // ------------------------------------------------------------------

  /** Fixed-point number padded to `width`, without "-0.00". */
  function fmt(v, digits, width) {
    let s = v.toFixed(digits);
    if (/^-0\.?0*$/.test(s)) s = s.slice(1);
    return s.padStart(width || 0);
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
  // One frame, picking, mouse
  // ------------------------------------------------------------------

  /** The point on the ground (z = 0) under screen point (x, y), or null. */
  function groundPoint(view, x, y) {
    const dir = add(view.forward, add(scale(view.right, (x - view.cx) / view.focal), scale(view.up, -(y - view.cy) / view.focal)));
    if (!(dir[2] < -1e-9)) return null;
    const t = -view.eye[2] / dir[2];
    return t > 0 ? add(view.eye, scale(dir, t)) : null;
  }

  /**
   * Draws one frame on `ctx` (CSS pixels) through `view`:
   * frame = {
   *   extent: sceneExtent(...),
   *   vehicle: {arm, rotor_radius} (as drawn, already scaled),
   *   objects: [...],
   *   state: {position, attitude, phase: [4 blade angles], wind: [x, y, z] | null},
   *   paths: see drawPaths,
   *   ghosts: [{state, number}],
   * }.
   * Returns the labels drawn (screen rectangles), for tests.
   */
  function drawScene(ctx, view, frame) {
    beginLabels();
    const state = frame.state;
    const vehicle = frame.vehicle;
    drawBackground(ctx, view);
    drawGround(ctx, view, frame.extent);
    drawPaths(ctx, view, frame.paths);
    drawShadow(ctx, view, vehicle, state);
    // The vehicle's own place on screen is kept free of labels.
    const at = project(view, state.position);
    if (at) {
      const r = pixels(view, state.position, Math.max(vehicle.arm[0], vehicle.arm[1]) + vehicle.rotor_radius, 4, 400);
      labels.push([at[0] - r, at[1] - r, at[0] + r, at[1] + r]);
    }
    const items = [];
    for (const obj of frame.objects) {
      items.push({
        depth: toCamera(view, obj.position)[2],
        draw: () => (obj.kind === "robot" ? drawRobot(ctx, view, obj) : drawMarker(ctx, view, obj)),
      });
    }
    for (const ghost of frame.ghosts || []) {
      items.push({
        depth: toCamera(view, ghost.state.position)[2],
        draw: () => {
          ctx.save();
          ctx.globalAlpha = GHOST_ALPHA;
          drawVehicle(ctx, view, vehicle, ghost.state, { axes: false, rotorNumbers: false });
          ctx.restore();
          drawBadge(ctx, view, ghost.state.position, ghost.number);
        },
      });
    }
    items.push({
      depth: toCamera(view, state.position)[2],
      draw: () => drawVehicle(ctx, view, vehicle, state, { axes: true, rotorNumbers: true }),
    });
    items.sort((a, b) => b.depth - a.depth);
    items.forEach((item) => item.draw());
    if (state.wind) drawWind(ctx, view, vehicle, state);
    drawGridLabels(ctx, view, frame.extent);
    drawGizmo(ctx, view);
    return labels.slice();
  }

  /**
   * Mouse control of a camera on `canvas`: drag orbits, shift-/right-drag
   * pans, the wheel zooms, double-click calls `on.reset()`; a click that
   * does not move calls `on.click(x, y, event)` (CSS pixels in the canvas).
   * Every change calls `on.changed({panned})`. `camera()` gives the
   * camera to move.
   */
  function attachOrbit(canvas, camera, on) {
    let drag = null;
    canvas.addEventListener("contextmenu", (e) => e.preventDefault());
    canvas.addEventListener("pointerdown", (e) => {
      drag = { x: e.clientX, y: e.clientY, x0: e.clientX, y0: e.clientY, moved: false, pan: e.button === 2 || e.button === 1 || e.shiftKey };
      canvas.setPointerCapture(e.pointerId);
      canvas.classList.add("dragging");
    });
    canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x;
      const dy = e.clientY - drag.y;
      drag.x = e.clientX;
      drag.y = e.clientY;
      if (Math.hypot(e.clientX - drag.x0, e.clientY - drag.y0) > 4) drag.moved = true;
      if (!drag.moved) return;
      const cam = camera();
      if (drag.pan) {
        const view = makeView(cam, canvas.clientWidth, canvas.clientHeight);
        const perPixel = cam.distance / view.focal;
        cam.target = add(cam.target, add(scale(view.right, -dx * perPixel), scale(view.up, dy * perPixel)));
      } else {
        cam.azimuth -= dx * 0.008;
        cam.elevation = Math.min(89 / DEG, Math.max(-80 / DEG, cam.elevation + dy * 0.008));
      }
      on.changed({ panned: drag.pan });
    });
    const end = (e) => {
      const wasClick = drag && !drag.moved && e.type === "pointerup" && e.button === 0 && !e.shiftKey;
      drag = null;
      canvas.classList.remove("dragging");
      if (canvas.hasPointerCapture(e.pointerId)) canvas.releasePointerCapture(e.pointerId);
      if (wasClick && on.click) {
        const r = canvas.getBoundingClientRect();
        on.click(e.clientX - r.left, e.clientY - r.top, e);
      }
    };
    canvas.addEventListener("pointerup", end);
    canvas.addEventListener("pointercancel", end);
    canvas.addEventListener(
      "wheel",
      (e) => {
        e.preventDefault();
        const unit = e.deltaMode === 1 ? 16 : e.deltaMode === 2 ? 400 : 1;
        const factor = Math.exp(e.deltaY * unit * 0.0015);
        const cam = camera();
        cam.distance = Math.min(1e4, Math.max(0.2, cam.distance * factor));
        on.changed({ panned: false });
      },
      { passive: false }
    );
    canvas.addEventListener("dblclick", () => on.reset());
  }

  /** Keeps the canvas backing store at its element size × devicePixelRatio; returns [w, h] in CSS pixels. */
  function resizeCanvas(canvas, ctx) {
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

  window.QuatcopterRenderer = {
    COLOR,
    STROBE,
    SPIN,
    DEG,
    add,
    sub,
    scale,
    norm,
    quatToMatrix,
    eulerZYX,
    fmt,
    legendHtml,
    emptyBox,
    growBox,
    growColumn,
    sceneExtent,
    fitCamera,
    makeView,
    project,
    groundPoint,
    drawScene,
    attachOrbit,
    resizeCanvas,
  };
})();
