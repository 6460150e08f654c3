/*
 * quatcopter live: the page of `quatcopter serve`. It talks to the server
 * only through the documented JSON API (docs/live-api.md): the WebSocket
 * /ws for snapshots, the scene and every command, and GET /api/log.csv,
 * /api/replay.html for downloads. The 3-D scene is drawn by the renderer
 * replay.html uses (renderer.js, window.QuatcopterRenderer), fed live.
 *
 * Test hook: window.quatcopterLive (see the end of this file).
 */
"use strict";

(function () {
  const R = window.QuatcopterRenderer;
  const { fmt, DEG } = R;
  const el = (id) => document.getElementById(id);

  /** Seconds of flight the trail and the charts keep. */
  const WINDOW = 20;
  /** Samples kept for the trail and the charts (display rate × WINDOW, generously). */
  const KEEP = 4096;
  /** Wall time between stick commands while a key or a pad is held, ms. */
  const STICK_PERIOD = 100;
  /** Stick speeds: horizontal, vertical (m/s), yaw rate (rad/s). */
  const STICK = { horizontal: 2, vertical: 1, yaw: 0.8 };

  const hook = { ready: false, errors: [], snapshots: 0, scenes: 0, replies: 0 };
  window.quatcopterLive = hook;
  window.addEventListener("error", (e) => hook.errors.push(String(e.message || e.error || "error")));
  window.addEventListener("unhandledrejection", (e) => hook.errors.push("unhandled rejection: " + String(e.reason)));

  // ------------------------------------------------------------------
  // Ring buffers of the recent flight
  // ------------------------------------------------------------------

  /** A ring of rows of `width` numbers, oldest first when read. */
  class Ring {
    constructor(width) {
      this.width = width;
      this.data = new Float64Array(KEEP * width);
      this.start = 0;
      this.count = 0;
    }
    clear() {
      this.start = 0;
      this.count = 0;
    }
    push(values) {
      const i = (this.start + this.count) % KEEP;
      for (let k = 0; k < this.width; k++) this.data[i * this.width + k] = values[k];
      if (this.count < KEEP) this.count++;
      else this.start = (this.start + 1) % KEEP;
    }
    /** Drops rows from the front while `old(row)` holds. */
    dropWhile(old) {
      while (this.count > 0 && old(this.row(0))) {
        this.start = (this.start + 1) % KEEP;
        this.count--;
      }
    }
    row(j) {
      const i = (this.start + j) % KEEP;
      return this.data.subarray(i * this.width, (i + 1) * this.width);
    }
    /** Column k as a plain array. */
    column(k) {
      const out = new Array(this.count);
      for (let j = 0; j < this.count; j++) out[j] = this.row(j)[k];
      return out;
    }
    /** Rows [0, count) of columns [from, from + 3) interleaved, for the renderer. */
    xyz(from) {
      const out = new Float64Array(this.count * 3);
      for (let j = 0; j < this.count; j++) {
        const r = this.row(j);
        out[j * 3] = r[from];
        out[j * 3 + 1] = r[from + 1];
        out[j * 3 + 2] = r[from + 2];
      }
      return out;
    }
  }

  // Columns of a history row.
  const H = {
    t: 0, x: 1, y: 2, z: 3, xd: 4, yd: 5, zd: 6, err: 7, roll: 8, pitch: 9, yaw: 10,
    w1: 11, w2: 12, w3: 13, w4: 14, u1: 15, u2: 16, u3: 17, u4: 18,
  };
  const history = new Ring(19);

  // ------------------------------------------------------------------
  // State
  // ------------------------------------------------------------------

  const canvas = el("scene");
  const ctx = canvas.getContext("2d");
  const app = {
    scene: null,
    snap: null,
    session: null,
    camera: null,
    auto: true,
    extent: null,
    view: null,
    follow: false,
    vehicleScale: 1,
    phase: [0, 0, 0, 0],
    lastTime: null,
    target: null,
    keys: new Set(),
    stickTimer: null,
    parameters: [],
    dirty: true,
  };

  // ------------------------------------------------------------------
  // The WebSocket and the API
  // ------------------------------------------------------------------

  let socket = null;
  let nextId = 1;
  const pending = new Map();

  function connect() {
    const url = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/ws";
    socket = new WebSocket(url);
    socket.addEventListener("open", () => {
      send({ command: "scenarios" }).then(showScenarios);
      refreshParameters();
    });
    socket.addEventListener("message", (event) => {
      let m;
      try {
        m = JSON.parse(event.data);
      } catch (e) {
        hook.errors.push("bad message: " + e);
        return;
      }
      if (m.type === "snapshot") onSnapshot(m);
      else if (m.type === "scene") onScene(m);
      else if (m.type === "reply") onReply(m);
    });
    socket.addEventListener("close", () => {
      for (const [, p] of pending) p.reject(new Error("connection closed"));
      pending.clear();
      say("connection lost; reconnecting…", true);
      setTimeout(connect, 1000);
    });
  }

  /** Sends a request; resolves with its reply (ok or not). */
  function send(request) {
    return new Promise((resolve, reject) => {
      if (!socket || socket.readyState !== WebSocket.OPEN) {
        reject(new Error("not connected"));
        return;
      }
      const id = nextId++;
      pending.set(id, { resolve, reject });
      socket.send(JSON.stringify(Object.assign({ id }, request)));
    });
  }

  function onReply(m) {
    hook.replies++;
    const p = pending.get(m.id);
    if (!p) return;
    pending.delete(m.id);
    p.resolve(m);
  }

  /** Sends a command and shows its error, if any. */
  function command(request) {
    return send(request)
      .then((reply) => {
        if (!reply.ok) say(`${reply.error.command || "request"}: ${reply.error.field} ${reply.error.message}`, true);
        else say("");
        return reply;
      })
      .catch((e) => say(String(e), true));
  }

  function say(text, error) {
    const m = el("message");
    m.textContent = text;
    m.className = error ? "error" : "";
  }

  // ------------------------------------------------------------------
  // Scene and snapshots
  // ------------------------------------------------------------------

  function onScene(scene) {
    hook.scenes++;
    app.scene = scene;
    app.auto = true;
    app.camera = null;
    app.target = null;
    history.clear();
    el("title").textContent = `quatcopter live: ${scene.scenario}`;
    const select = el("scenario");
    if ([...select.options].some((o) => o.value === scene.scenario)) select.value = scene.scenario;
    refreshParameters();
    app.dirty = true;
  }

  function onSnapshot(s) {
    hook.snapshots++;
    const previous = app.snap;
    app.snap = s;
    if (app.session !== s.session) {
      app.session = s.session;
      history.clear();
      app.auto = true;
      app.camera = null;
      app.lastTime = null;
    }
    // Blade angles: integrated from the rotor speeds between snapshots.
    if (previous && app.lastTime !== null && s.time >= app.lastTime) {
      const dt = s.time - app.lastTime;
      for (let k = 0; k < 4; k++) {
        const mean = 0.5 * (previous.vehicle.rotor_speeds[k] + s.vehicle.rotor_speeds[k]);
        app.phase[k] += R.SPIN[k] * R.STROBE * mean * Math.min(dt, 0.1);
      }
    }
    app.lastTime = s.time;
    const v = s.vehicle;
    const d = s.reference.position_i || [NaN, NaN, NaN];
    const e = v.euler || [NaN, NaN, NaN];
    const last = history.count ? history.row(history.count - 1)[H.t] : -Infinity;
    if (s.time > last) {
      history.push([
        s.time, ...v.position_i, ...d, s.reference.position_error === null ? NaN : s.reference.position_error,
        e[0] * DEG, e[1] * DEG, e[2] * DEG, ...v.rotor_speeds, ...v.voltages,
      ]);
    } else if (s.time < last) {
      history.clear();
    }
    history.dropWhile((r) => r[H.t] < s.time - WINDOW);
    if (s.mode.mode === "go_to") app.target = s.mode.target;
    else if (s.mode.mode !== "hold") app.target = null;
    el("play").textContent = s.running ? "pause" : "play";
    const speed = el("speed");
    const wanted = s.pacing.mode === "real_time" ? String(s.pacing.speed) : s.pacing.mode;
    if (document.activeElement !== speed && [...speed.options].some((o) => o.value === wanted)) speed.value = wanted;
    el("controller-kind").textContent = s.controller === "scheme" ? "(a scheme: its blocks' numbers)" : "(the preset cascade)";
    const banner = el("banner");
    banner.hidden = s.status.name === "ok";
    banner.textContent = s.status.message || s.status.name;
    app.dirty = true;
  }

  // ------------------------------------------------------------------
  // Drawing
  // ------------------------------------------------------------------

  /** The box the view keeps in frame: the trail, the desired trail, objects, the target. */
  function contentBox() {
    const box = R.emptyBox();
    R.growColumn(box, history.xyz(H.x), history.count);
    R.growColumn(box, history.xyz(H.xd), history.count);
    for (const o of app.scene.objects) {
      R.growBox(box, o.position);
      R.growBox(box, [o.position[0], o.position[1], o.position[2] + (o.height ? 1.1 * o.height : 0)]);
    }
    if (app.target) R.growBox(box, app.target);
    if (app.snap) R.growBox(box, app.snap.vehicle.position_i);
    return box;
  }

  /** Whether world point p projects inside the inner part of the view. */
  function wellInside(view, p, w, h) {
    const s = R.project(view, p);
    return s && s[0] > 0.08 * w && s[0] < 0.92 * w && s[1] > 0.1 * h && s[1] < 0.9 * h;
  }

  function render() {
    app.dirty = false;
    const [w, h] = R.resizeCanvas(canvas, ctx);
    if (!app.scene || !app.snap) {
      ctx.clearRect(0, 0, w, h);
      return;
    }
    const s = app.snap;
    const state = {
      position: s.vehicle.position_i,
      attitude: s.vehicle.attitude_ib,
      phase: app.phase,
      wind: s.wind_i,
    };
    const windSpeed = s.wind_i ? Math.hypot(...s.wind_i) : 0;
    const refit = () => {
      const box = contentBox();
      // Room to grow: a third of the box on every side.
      const pad = 0.33 * Math.max(box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2], 0);
      const grown = { lo: box.lo.map((v) => v - pad), hi: box.hi.map((v) => v + pad) };
      app.extent = R.sceneExtent(grown, app.scene.vehicle, Math.max(windSpeed, 3));
      app.camera = R.fitCamera(app.extent, w, h);
      app.fittedSize = [w, h];
    };
    if (!app.camera || !app.extent) refit();
    if (app.auto && (app.fittedSize[0] !== w || app.fittedSize[1] !== h)) refit();
    if (app.follow) app.camera.target = state.position.slice();
    let view = R.makeView(app.camera, w, h);
    const targetOut = app.target && !wellInside(view, app.target, w, h);
    if (app.auto && !app.follow && (!wellInside(view, state.position, w, h) || targetOut)) {
      refit();
      view = R.makeView(app.camera, w, h);
    }
    app.view = view;
    const k = app.vehicleScale;
    const v = app.scene.vehicle;
    const vehicle = { arm: [k * v.arm[0], k * v.arm[1]], rotor_radius: k * v.rotor_radius };
    const objects = app.scene.objects.slice();
    if (app.target) objects.push({ kind: "marker", position: app.target, label: "target" });
    app.labels = R.drawScene(ctx, view, {
      extent: app.extent,
      vehicle,
      objects,
      state,
      paths: {
        desired: { column: history.xyz(H.xd), count: history.count },
        flown: { column: history.xyz(H.x), count: history.count, last: state.position },
      },
      ghosts: [],
    });
    el("readout").textContent = readoutText(s);
    drawCharts();
  }

  function readoutText(s) {
    const v = s.vehicle;
    const p = v.position_i;
    const lines = [];
    const pacing = s.pacing.mode === "real_time" ? `${s.pacing.speed}× real time` : s.pacing.mode === "fastest" ? "as fast as possible" : "lockstep";
    const rtf = s.real_time_factor === null ? "—" : `${fmt(s.real_time_factor, s.real_time_factor < 10 ? 2 : 0)}×`;
    lines.push(`t        ${fmt(s.time, 3, 9)} s   ${s.running ? "running" : "stopped"}, ${pacing}, achieved ${rtf}`);
    lines.push(`mode     ${s.mode.mode}${s.mode.mode === "go_to" ? ` to (${s.mode.target.map((c) => fmt(c, 2)).join(", ")})` : ""}   status ${s.status.name}`);
    lines.push(`position x ${fmt(p[0], 3, 8)}  y ${fmt(p[1], 3, 8)}  z ${fmt(p[2], 3, 8)} m`);
    const d = s.reference.position_i;
    if (d) {
      lines.push(`desired  x ${fmt(d[0], 3, 8)}  y ${fmt(d[1], 3, 8)}  z ${fmt(d[2], 3, 8)} m   error ${fmt(s.reference.position_error, 3)} m`);
    } else {
      lines.push(`desired  none: the ${s.reference.stage} stage flies, no desired position`);
    }
    if (v.euler) {
      lines.push(`ZYX      φ ${fmt(v.euler[0] * DEG, 1, 7)}°  θ ${fmt(v.euler[1] * DEG, 1, 7)}°  ψ ${fmt(v.euler[2] * DEG, 1, 7)}°`);
    } else {
      lines.push(`ZYX      undefined (gimbal lock)`);
    }
    const w = v.rotor_speeds;
    lines.push(`rotors   ${w.map((x) => fmt(x, 0, 5)).join(" ")} rad/s   health ${v.rotor_health.map((x) => fmt(x, 1)).join(" ")}`);
    if (s.wind_i) lines.push(`wind     x ${fmt(s.wind_i[0], 2, 6)}  y ${fmt(s.wind_i[1], 2, 6)}  z ${fmt(s.wind_i[2], 2, 6)} m/s`);
    const b = v.battery;
    if (b) lines.push(`battery  ${fmt(b.voltage, 2)} V  ${fmt(b.current, 2)} A  ${fmt(b.soc * 100, 1)} %  ${fmt(b.energy / 3600, 3)} Wh drawn${b.empty ? "  EMPTY" : ""}`);
    for (const f of v.failures || []) lines.push(`FAILURE  ${f.text}`);
    const o = s.outside;
    if (o) {
      const armed = o.armed === null ? "—" : o.armed ? "ARMED" : "disarmed";
      lines.push(`firmware ${o.pilot}: ${armed}   modes ${o.modes.join(",") || "none"}`);
      lines.push(`         arming disabled: ${o.arming_disabled.join(" ") || "none"}`);
      lines.push(`outputs  ${o.outputs.map((x) => fmt(x, 3)).join(" ")}   rc ${o.rc.slice(0, 6).join(" ")} µs`);
      if (o.error) lines.push(`stopped  ${o.error}`);
    }
    return lines.join("\n");
  }

  // ------------------------------------------------------------------
  // Strip charts
  // ------------------------------------------------------------------

  const CHARTS = [
    { id: "chart-error", series: [[H.err, "#c2185b"]] },
    { id: "chart-altitude", series: [[H.z, "#c2185b"], [H.zd, "#546e7a", true]] },
    { id: "chart-attitude", series: [[H.roll, "#e53935"], [H.pitch, "#43a047"], [H.yaw, "#1e88e5"]] },
    { id: "chart-rotors", series: [[H.w1, "#ff8f00"], [H.w2, "#8e44ad"], [H.w3, "#f4511e"], [H.w4, "#3949ab"]] },
    { id: "chart-voltages", series: [[H.u1, "#ff8f00"], [H.u2, "#8e44ad"], [H.u3, "#f4511e"], [H.u4, "#3949ab"]] },
  ];

  function drawCharts() {
    const t = history.column(H.t);
    const t1 = t.length ? t[t.length - 1] : 0;
    const t0 = t1 - WINDOW;
    for (const chart of CHARTS) {
      const c = el(chart.id);
      const g = c.getContext("2d");
      const [w, h] = R.resizeCanvas(c, g);
      g.clearRect(0, 0, w, h);
      let lo = Infinity;
      let hi = -Infinity;
      const columns = chart.series.map(([k]) => history.column(k));
      for (const col of columns) for (const v of col) if (isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
      if (!isFinite(lo)) { lo = 0; hi = 1; }
      if (hi - lo < 1e-6) { lo -= 0.5; hi += 0.5; }
      const pad = 0.08 * (hi - lo);
      lo -= pad;
      hi += pad;
      const top = 16;
      const X = (x) => 34 + ((x - t0) / WINDOW) * (w - 38);
      const Y = (y) => top + (1 - (y - lo) / (hi - lo)) * (h - top - 14);
      g.font = "10px system-ui, sans-serif";
      g.fillStyle = "#37474f";
      g.fillText(c.dataset.title, 4, 11);
      g.fillStyle = "#78909c";
      g.fillText(fmt(hi, Math.abs(hi) < 10 ? 2 : 0), 2, top + 8);
      g.fillText(fmt(lo, Math.abs(lo) < 10 ? 2 : 0), 2, h - 16);
      g.fillText(`last ${WINDOW} s`, w - 50, h - 3);
      chart.series.forEach(([, color, dashed], i) => {
        const col = columns[i];
        g.strokeStyle = color;
        g.lineWidth = 1.3;
        g.setLineDash(dashed ? [4, 3] : []);
        g.beginPath();
        let pen = false;
        for (let j = 0; j < col.length; j++) {
          if (!isFinite(col[j])) { pen = false; continue; }
          const x = X(t[j]);
          const y = Y(col[j]);
          if (pen) g.lineTo(x, y);
          else g.moveTo(x, y);
          pen = true;
        }
        g.stroke();
      });
      g.setLineDash([]);
    }
  }

  // ------------------------------------------------------------------
  // Controls
  // ------------------------------------------------------------------

  function showScenarios(reply) {
    if (!reply.ok) return;
    const select = el("scenario");
    select.textContent = "";
    for (const e of reply.scenarios) {
      const o = document.createElement("option");
      o.value = e.name;
      o.textContent = e.origin === "file" ? `${e.name} (file)` : e.name;
      o.title = e.description;
      select.appendChild(o);
    }
    if (app.scene) select.value = app.scene.scenario;
  }

  function refreshParameters() {
    send({ command: "parameters" })
      .then((reply) => {
        if (!reply.ok) return;
        app.parameters = reply.parameters;
        const box = el("parameters");
        box.textContent = "";
        for (const p of reply.parameters) {
          const row = document.createElement("div");
          row.className = "param";
          row.title = p.description;
          const name = document.createElement("span");
          name.textContent = p.name;
          row.appendChild(name);
          let input;
          if (p.choices) {
            input = document.createElement("select");
            for (const c of p.choices) {
              const o = document.createElement("option");
              o.value = c;
              o.textContent = c;
              input.appendChild(o);
            }
            input.value = p.value;
          } else if (typeof p.value === "boolean") {
            input = document.createElement("input");
            input.type = "checkbox";
            input.checked = p.value;
          } else {
            input = document.createElement("input");
            input.type = "number";
            input.step = "any";
            input.value = String(p.value);
          }
          input.id = "param-" + p.name;
          input.dataset.name = p.name;
          input.addEventListener("change", () => {
            const value = input.type === "checkbox" ? input.checked : input.type === "number" ? Number(input.value) : input.value;
            command({ command: "set_parameter", name: p.name, value }).then(refreshParameters);
          });
          row.appendChild(input);
          box.appendChild(row);
        }
      })
      .catch(() => {});
  }

  function stepOne() {
    const s = app.snap;
    const every = s && app.scene ? Math.max(1, Math.round(1 / (app.scene.log_rate * app.scene.dt))) : 1;
    command({ command: "step", ticks: every });
  }

  function windRequest() {
    return {
      command: "wind",
      enabled: el("wind-on").checked,
      mean: ["wind-x", "wind-y", "wind-z"].map((id) => Number(el(id).value)),
      turbulence: Number(el("turbulence").value),
    };
  }

  function goTo(x, y, z) {
    command({ command: "go_to", position: [x, y, z] });
  }

  function attachControls() {
    el("play").addEventListener("click", () => command({ command: app.snap && app.snap.running ? "pause" : "play" }));
    el("step").addEventListener("click", stepOne);
    el("reset").addEventListener("click", () => command({ command: "reset" }));
    el("speed").addEventListener("change", (e) => {
      const v = e.target.value;
      if (v === "fastest" || v === "lockstep") command({ command: v });
      else command({ command: "speed", speed: Number(v) });
      e.target.blur();
    });
    el("scenario").addEventListener("change", (e) => {
      command({ command: "load_scenario", name: e.target.value });
      e.target.blur();
    });
    el("hold").addEventListener("click", () => command({ command: "hold" }));
    el("loop").addEventListener("click", () => command({ command: "loop" }));
    el("own").addEventListener("click", () => command({ command: "scenario" }));
    el("go").addEventListener("click", () => goTo(Number(el("go-x").value), Number(el("go-y").value), Number(el("go-z").value)));
    el("follow").addEventListener("change", (e) => {
      app.follow = e.target.checked;
      app.dirty = true;
    });
    el("vehicle-scale").addEventListener("change", (e) => {
      app.vehicleScale = Number(e.target.value);
      app.dirty = true;
    });
    for (const id of ["wind-on", "wind-x", "wind-y", "wind-z", "turbulence"]) {
      el(id).addEventListener("change", () => command(windRequest()));
    }
    el("gust").addEventListener("click", () => command({ command: "gust", amplitude: [0, 4, 0], duration: 2 }));
    el("push").addEventListener("click", () => command({ command: "push", kind: "force", frame: "inertial", value: [5, 0, 0], duration: 0.2 }));
    el("twist").addEventListener("click", () => command({ command: "push", kind: "torque", frame: "body", value: [0, 0, 0.5], duration: 0.2 }));
    el("cut").addEventListener("click", () => command({ command: "rotor_health", rotor: Number(el("rotor").value), health: 0 }));
    el("restore").addEventListener("click", async () => {
      for (let r = 1; r <= 4; r++) await command({ command: "rotor_health", rotor: r, health: 1 });
    });
    R.attachOrbit(canvas, () => app.camera, {
      changed: () => {
        app.auto = false;
        app.dirty = true;
      },
      reset: () => {
        app.auto = true;
        app.camera = null;
        app.dirty = true;
      },
      click: (x, y) => {
        if (!app.view || !app.snap) return;
        const g = R.groundPoint(app.view, x, y);
        if (!g) return;
        // Keep the altitude: go above the point clicked.
        goTo(g[0], g[1], app.snap.vehicle.position_i[2]);
      },
    });
  }

  // ------------------------------------------------------------------
  // Stick: keyboard and gamepad, through the cascade's velocity stage
  // ------------------------------------------------------------------

  const KEYS = {
    w: [1, 0, 0, 0], ArrowUp: [1, 0, 0, 0], s: [-1, 0, 0, 0], ArrowDown: [-1, 0, 0, 0],
    a: [0, 1, 0, 0], ArrowLeft: [0, 1, 0, 0], d: [0, -1, 0, 0], ArrowRight: [0, -1, 0, 0],
    r: [0, 0, 1, 0], f: [0, 0, -1, 0], q: [0, 0, 0, 1], e: [0, 0, 0, -1],
  };

  /** Stick from the keys held and the first gamepad: [ahead, left, up, yaw], each in [−1, 1]. */
  function stickNow() {
    const st = [0, 0, 0, 0];
    for (const k of app.keys) {
      const v = KEYS[k];
      if (v) for (let i = 0; i < 4; i++) st[i] += v[i];
    }
    const pads = navigator.getGamepads ? navigator.getGamepads() : [];
    for (const pad of pads) {
      if (!pad || pad.axes.length < 4) continue;
      const dz = (v) => (Math.abs(v) < 0.15 ? 0 : v);
      st[0] += -dz(pad.axes[1]);
      st[1] += -dz(pad.axes[0]);
      st[2] += -dz(pad.axes[3]);
      st[3] += -dz(pad.axes[2]);
      break;
    }
    return st.map((v) => Math.max(-1, Math.min(1, v)));
  }

  let sticking = false;
  /** A firmware's transmitter: throttle and the arm switch stay where set. */
  const tx = { throttle: 0, arm: false, used: false };

  /** Sticks as RC channels for a firmware in the loop (AUX1 arm, AUX2 ANGLE on). */
  function rcTick(st) {
    if (st.some((v) => v !== 0) || app.keys.has("r") || app.keys.has("f")) tx.used = true;
    if (!tx.used) return;
    tx.throttle = Math.max(0, Math.min(1, tx.throttle + 0.01 * st[2]));
    const us = (v) => Math.round(1500 + 500 * Math.max(-1, Math.min(1, v)));
    send({
      command: "rc_channels",
      // Roll right, pitch forward (nose down), throttle, yaw right; AUX1 arm, AUX2 ANGLE.
      channels: [us(-st[1]), us(st[0]), Math.round(1000 + 1000 * tx.throttle), us(-st[3]), tx.arm ? 2000 : 1000, 2000],
    }).catch(() => {});
  }

  function stickTick() {
    const st = stickNow();
    if (app.snap && app.snap.outside) {
      rcTick(st);
      return;
    }
    const active = st.some((v) => v !== 0);
    if (active) {
      sticking = true;
      // Lapses after 0.4 s of wall time at the rate the clock runs now.
      const rate = app.snap && app.snap.real_time_factor ? app.snap.real_time_factor : 1;
      const timeout = Math.min(60, Math.max(0.2, 0.4 * rate));
      send({
        command: "velocity",
        velocity: [st[0] * STICK.horizontal, st[1] * STICK.horizontal, st[2] * STICK.vertical],
        frame: "heading",
        yaw_rate: st[3] * STICK.yaw,
        timeout,
      }).catch(() => {});
    } else if (sticking) {
      sticking = false;
      send({ command: "hold" }).catch(() => {});
    }
  }

  function attachKeys() {
    document.addEventListener("keydown", (e) => {
      if (e.target && (e.target.tagName === "INPUT" || e.target.tagName === "SELECT")) return;
      if (e.key === " ") {
        e.preventDefault();
        command({ command: app.snap && app.snap.running ? "pause" : "play" });
        return;
      }
      const key = e.key.length === 1 ? e.key.toLowerCase() : e.key;
      if (key === "x" && app.snap && app.snap.outside && !e.repeat) {
        tx.arm = !tx.arm;
        tx.used = true;
        return;
      }
      if (KEYS[key]) {
        e.preventDefault();
        app.keys.add(key);
      }
    });
    document.addEventListener("keyup", (e) => {
      const key = e.key.length === 1 ? e.key.toLowerCase() : e.key;
      app.keys.delete(key);
    });
    window.addEventListener("blur", () => app.keys.clear());
    setInterval(stickTick, STICK_PERIOD);
  }

  // ------------------------------------------------------------------
  // Start
  // ------------------------------------------------------------------

  function frame() {
    if (app.dirty) render();
    requestAnimationFrame(frame);
  }

  try {
    el("legend").innerHTML = R.legendHtml(false);
    attachControls();
    attachKeys();
    connect();
    requestAnimationFrame(frame);
    window.addEventListener("resize", () => (app.dirty = true));
    Object.assign(hook, {
      /** The latest snapshot received. */
      snapshot: () => app.snap,
      /** The scene received. */
      scene: () => app.scene,
      /** Points in the charts' history, and the last row. */
      history: () => ({ count: history.count, last: history.count ? Array.from(history.row(history.count - 1)) : null }),
      /** The vehicle's projected position, CSS pixels in the canvas, and its size. */
      vehicleScreenPosition: () => {
        const s = app.view && app.snap ? R.project(app.view, app.snap.vehicle.position_i) : null;
        return { x: s ? s[0] : NaN, y: s ? s[1] : NaN, width: canvas.clientWidth, height: canvas.clientHeight };
      },
      /** Screen point (CSS pixels in the canvas) of world point p, with the current view. */
      project: (p) => (app.view ? R.project(app.view, p) : null),
      /** The parameters as last listed. */
      parameters: () => app.parameters.slice(),
      labelBoxes: () => (app.labels || []).map((r) => r.slice()),
    });
    hook.ready = true;
  } catch (err) {
    hook.errors.push(String(err && err.stack ? err.stack : err));
    throw err;
  }
})();
