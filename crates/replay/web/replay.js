/*
 * quatcopter replay: the page of replay.html — its data, playback controls
 * and readout. The scene is drawn by the shared renderer (renderer.js,
 * window.QuatcopterRenderer), the same one the live page uses.
 *
 * The page embeds its data as JSON in the script element with id
 * "replay-data" (layout: see crates/replay/src/encode.rs; a desired
 * position that does not exist at a sample is NaN).
 *
 * Test hook: window.quatcopterReplay (see the end of start()).
 */
"use strict";

(function () {
  const R = window.QuatcopterRenderer;
  const { STROBE, SPIN, DEG, fmt, norm, sub } = R;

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


  /** The box of everything the replay draws, and its grid (renderer.sceneExtent). */
  function replayExtent(data) {
    const box = R.emptyBox();
    R.growColumn(box, data.pos, data.n);
    R.growColumn(box, data.desired, data.n);
    for (const obj of data.objects) {
      const p = obj.position;
      R.growBox(box, p);
      R.growBox(box, [p[0], p[1], p[2] + (obj.height ? 1.1 * obj.height : 0)]);
    }
    let wind = 0;
    if (data.wind) {
      for (let i = 0; i < data.n; i++) wind = Math.max(wind, Math.hypot(data.wind[i * 3], data.wind[i * 3 + 1], data.wind[i * 3 + 2]));
    }
    return R.sceneExtent(box, data.vehicle, wind);
  }

  // ------------------------------------------------------------------
  // Readout
  // ------------------------------------------------------------------

  /** The readout text for a state. */
  function readoutText(data, state) {
    const p = state.position;
    const d = state.desired;
    const q = state.attitude;
    const e = R.eulerZYX(q);
    const lines = [];
    lines.push(`t        ${fmt(state.time, 3, 8)} s    frame ${state.frame} / ${data.n - 1}`);
    lines.push(`position x ${fmt(p[0], 3, 7)}  y ${fmt(p[1], 3, 7)}  z ${fmt(p[2], 3, 7)} m`);
    if (d.every((v) => isFinite(v))) {
      lines.push(`desired  x ${fmt(d[0], 3, 7)}  y ${fmt(d[1], 3, 7)}  z ${fmt(d[2], 3, 7)} m`);
      lines.push(`error    |r − r_d| = ${fmt(norm(sub(p, d)), 3)} m`);
    } else {
      lines.push(`desired  none: an attitude schedule flies, no desired position`);
      lines.push(`error    |r − r_d|: none`);
    }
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


  // ------------------------------------------------------------------
  // The application: state, rendering, controls
  // ------------------------------------------------------------------

  function start() {
    const data = loadData();
    const extent = replayExtent(data);
    const el = (id) => document.getElementById(id);
    const canvas = el("scene");
    const ctx = canvas.getContext("2d");
    const slider = el("time");
    const playButton = el("play");
    const followBox = el("follow");
    const ghostBox = el("show-ghosts");

    document.title = data.title || document.title;
    el("title").textContent = data.title || "quatcopter replay";
    el("legend").innerHTML = R.legendHtml(Boolean(data.wind));
    slider.min = String(data.start);
    slider.max = String(data.end);

    const app = {
      state: sampleAt(data, data.start),
      playing: false,
      speed: 1,
      lastTick: null,
      camera: null,
      fitted: null,
      view: null,
      labels: [],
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
      if (app.fitted && (canvas.clientWidth !== app.fitted[0] || canvas.clientHeight !== app.fitted[1])) app.dirty = true;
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

    /** Draws the whole scene for the current state. */
    function render() {
      app.dirty = false;
      const state = app.state;
      const [w, h] = R.resizeCanvas(canvas, ctx);
      if (!app.camera || (app.fitted && (app.fitted[0] !== w || app.fitted[1] !== h))) {
        app.camera = R.fitCamera(extent, w, h);
        app.fitted = [w, h];
      }
      if (app.follow) app.camera.target = state.position.slice();
      const view = R.makeView(app.camera, w, h);
      app.view = view;
      const v = data.vehicle;
      const k = app.vehicleScale;
      const vehicle = { arm: [k * v.arm[0], k * v.arm[1]], rotor_radius: k * v.rotor_radius };
      app.labels = R.drawScene(ctx, view, {
        extent,
        vehicle,
        objects: data.objects,
        state,
        paths: {
          desired: { column: data.desired, count: data.n },
          flown: { column: data.pos, count: data.n, upto: state.frame, last: state.position },
        },
        ghosts: app.showGhosts ? app.ghosts.map((t, i) => ({ state: sampleAt(data, t), number: i + 1 })) : [],
      });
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
      app.camera = null;
      setFollow(false);
      render();
    }

    function setFollow(on) {
      app.follow = on;
      followBox.checked = on;
      if (on) {
        if (!app.camera) render();
        app.fitted = null;
        // Close enough to see the vehicle well, never farther than now.
        const v = data.vehicle;
        const size = app.vehicleScale * (Math.max(v.arm[0], v.arm[1]) + v.rotor_radius);
        app.camera.distance = Math.min(app.camera.distance, Math.max(1.5, 10 * size));
      }
      render();
    }

    function attachMouse() {
      R.attachOrbit(canvas, () => app.camera, {
        changed: ({ panned }) => {
          app.fitted = null;
          if (panned && app.follow) setFollow(false);
          render();
        },
        reset: resetView,
      });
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
      /** The vehicle's projected position now, CSS pixels, and the canvas size. */
      vehicleScreenPosition: () => {
        const s = app.view ? R.project(app.view, app.state.position) : null;
        return { x: s ? s[0] : NaN, y: s ? s[1] : NaN, width: canvas.clientWidth, height: canvas.clientHeight };
      },
      /** The labels drawn in the last frame, [x0, y0, x1, y1] each. */
      labelBoxes: () => app.labels.map((r) => r.slice()),
      /** The readout's text. */
      readout: () => el("readout").textContent,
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
