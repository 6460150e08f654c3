"""Issue 20, point 6: a drone app's flight is the same at every `--speed`.

MAVSDK-Python (4.x) flies, as a drone app would, from the ground: arm, take
off to 5 m, a three-waypoint mission ending 6 m east of home, then
offboard: stream (0, 0, -5) NED, start offboard (a 6 m move west), then
(5, 0, -5) (a 5 m move north). The same flight at `--speed` 1, 4 and 10,
each against its own `quatcopter mavlink` process, checking:

- **altitude**: from the end of the take-off (first at 4.9 m) to the end,
  no sample is more than 0.3 m below the setpoint (5 m above home: every
  step holds 5 m), and the run never stops (no crash, no divergence) nor
  fails safe;
- **the same flight**: the positions at the same simulated times agree
  between speed 1 and speeds 4 and 10, within what the app's own timing
  explains (below).

**Timing.** The app schedules every step on the *vehicle's* clock: it
watches LOCAL_POSITION_NED at 50 Hz of simulated time (through MAVSDK's
MavlinkDirect: MAVSDK's PositionVelocityNed carries no timestamp) and
takes step k once the simulated time it sees reaches `T0 + OFFSETS[k]`
(T0: a time just after the app is ready, on the ground). A step cannot
land before that. Right after it, the app asks for a parameter
(PARAM_REQUEST_READ): answers follow their effect and the vehicle handles
messages in order, so that answer comes after everything the step caused,
and the first sample after it bounds when the step landed. Each step thus
landed within a measured window `[T0 + OFFSETS[k], bound]`: the wall
latency times the speed, plus a snapshot interval. Two flights whose steps
landed within windows of at most `d` are one flight shifted in time by at
most `d`, so at any time their positions differ by at most `|v| d` (`|v|`
the fastest either flies within `d` of that time): the check allows
`0.1 m + |v| d`, `d` the widest window of the steps taken so far in either
flight. Positions are compared where both flights have samples (a loaded
machine can hold the vehicle's thread up for a tenth of a wall second: a
simulated second at `--speed 10`); the coverage is printed.

MAVSDK re-sends offboard setpoints at 20 Hz of *wall* time — 20, 5 and 2
per simulated second at the three speeds — which is the stream's timing
the flights may differ by: a setpoint sent again is the same setpoint, so
a vehicle that flies setpoints as PX4 does flies the same at every speed.
Since 2 per simulated second leave PX4's default `COM_OF_LOSS_T` of 1 s
only 0.1 s of wall time at `--speed 10`, the app sets it to 3 s.

Usage: python test_mavsdk_speeds.py path/to/quatcopter [SPEED ...]
(`--fly SPEED OUT.json`: one flight, in a process of its own, its record
written to OUT.json.)
"""

import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time

from vehicle import Vehicle, check, free_udp_port, until

SPEEDS = (1, 4, 10)
ALTITUDE = 5.0  # m above home: every setpoint after the take-off
MAX_SAG = 0.3  # m below it, at most
RATE = 50.0  # LOCAL_POSITION_NED, Hz of simulated time
# The steps, simulated s after T0: take-off 1 s after arming (5 m at
# MPC_TKO_SPEED takes 4 to 7 s); the mission (3 legs of 6 m at up to
# 5 m/s, 8 s today, 12 s with PX4's 3 m/s² and its 0.5 s stops) from 11 s;
# offboard from 28 s, its second setpoint at 38 s; the end at 48 s.
OFFSETS = {"arm": 0.0, "takeoff": 1.0, "mission": 11.0, "offboard": 28.0, "north": 38.0, "end": 48.0}
WAYPOINTS = [(6.0, 0.0), (6.0, 6.0), (0.0, 6.0)]  # north, east, m from home
FIRST = (0.0, 0.0, -ALTITUDE)  # NED
SECOND = (5.0, 0.0, -ALTITUDE)
OFFBOARD_LOSS_TIME = 3.0  # COM_OF_LOSS_T, s (above)
GRID = 0.1  # compare the flights every 0.1 s of simulated time
BASE_TOLERANCE = 0.1  # m
MARKER = "COM_OF_LOSS_T"  # the parameter read after each step


class Clock:
    """The vehicle's simulated clock, as LOCAL_POSITION_NED shows it: every
    sample kept (t s, x, y, z m NED, vx, vy, vz m/s), with the
    STATUSTEXTs and where each PARAM_VALUE came among the samples."""

    def __init__(self):
        self.samples, self.texts, self.markers = [], [], []
        self.cond = threading.Condition()

    def position(self, m, _ud=None):
        f = json.loads(m.fields_json)
        s = (f["time_boot_ms"] / 1000.0, f["x"], f["y"], f["z"], f["vx"], f["vy"], f["vz"])
        with self.cond:
            if not self.samples or s[0] > self.samples[-1][0]:
                self.samples.append(s)
                self.cond.notify_all()

    def statustext(self, m, _ud=None):
        f = json.loads(m.fields_json)
        text = f["text"] if isinstance(f["text"], str) else bytes(f["text"]).decode(errors="replace")
        with self.cond:
            self.texts.append((self.now(), text.rstrip("\x00")))

    def param(self, m, _ud=None):
        if json.loads(m.fields_json).get("param_id", "").rstrip("\x00") != MARKER:
            return
        with self.cond:
            self.markers.append(len(self.samples))
            self.cond.notify_all()

    def now(self):
        return self.samples[-1][0] if self.samples else -1.0

    def stopped(self):
        return any("Simulation stopped" in t for _, t in self.texts)

    def wait_until(self, t):
        """Waits until the simulated time reaches t; False when the run
        stopped (the clock stands) or the clock stood for 5 s of wall time."""
        with self.cond:
            last, seen = time.time(), self.now()
            while self.now() < t:
                if self.stopped():
                    return False
                self.cond.wait(0.05)
                if self.now() > seen:
                    last, seen = time.time(), self.now()
                elif time.time() - last > 5.0:
                    return False
            return True

    def after_marker(self, n, wall_deadline=10.0):
        """The time of the first sample after the first PARAM_VALUE among
        markers[n:] (None if none came)."""
        end = time.time() + wall_deadline
        with self.cond:
            while time.time() < end:
                if len(self.markers) > n and len(self.samples) > self.markers[n]:
                    return self.samples[self.markers[n]][0]
                self.cond.wait(0.05)
        return None


def fly(binary, speed):
    """One flight at `speed`: its record (T0, steps, samples, texts)."""
    from mavsdk import ComponentType, Configuration, Mavsdk
    from mavsdk.plugins.action import Action
    from mavsdk.plugins.mavlink_direct import MavlinkDirect, MavlinkMessage
    from mavsdk.plugins.mission import Mission, MissionItem, MissionPlan
    from mavsdk.plugins.offboard import Offboard, PositionNedYaw
    from mavsdk.plugins.param import Param
    from mavsdk.plugins.telemetry import Telemetry

    port = free_udp_port()
    vehicle = Vehicle(binary, f"udpout://127.0.0.1:{port}", "--speed", speed)
    record = {"speed": speed, "steps": {}, "stopped": None}
    clock = Clock()
    try:
        mav = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
        mav.add_any_connection(f"udpin://127.0.0.1:{port}")
        system = mav.first_autopilot(20.0)
        if system is None:
            raise AssertionError("MAVSDK found no autopilot")
        telemetry, action, param = Telemetry(system), Action(system), Param(system)
        mission, offboard, direct = Mission(system), Offboard(system), MavlinkDirect(system)
        direct.subscribe_message("LOCAL_POSITION_NED", clock.position)
        direct.subscribe_message("STATUSTEXT", clock.statustext)
        direct.subscribe_message("PARAM_VALUE", clock.param)
        telemetry.set_rate_position_velocity_ned(RATE)
        until("health: global position and home ok", 30,
              lambda: (lambda h: h.is_global_position_ok and h.is_home_position_ok)(telemetry.health()))
        until("LOCAL_POSITION_NED at 50 Hz", 10, lambda: len(clock.samples) > 10)

        home = telemetry.home()
        lat0, lon0, r = home.latitude_deg, home.longitude_deg, 6371000.0
        items = []
        for n, e in WAYPOINTS:
            items.append(MissionItem(latitude_deg=lat0 + math.degrees(n / r),
                                     longitude_deg=lon0 + math.degrees(e / (r * math.cos(math.radians(lat0)))),
                                     relative_altitude_m=ALTITUDE, speed_m_s=5.0, is_fly_through=False,
                                     acceptance_radius_m=1.0))
        mission.upload_mission(MissionPlan(items))  # on the ground: wall time, nothing flies
        action.set_takeoff_altitude(ALTITUDE)
        param.set_param_float("COM_OF_LOSS_T", OFFBOARD_LOSS_TIME)
        marker = MavlinkMessage(message_name="PARAM_REQUEST_READ", system_id=255, component_id=190,
                                target_system_id=1, target_component_id=1,
                                fields_json=json.dumps({"target_system": 1, "target_component": 1,
                                                        "param_id": MARKER, "param_index": -1}))

        t0 = math.ceil((clock.now() + 0.5) / GRID) * GRID
        record["t0"] = t0

        def step(name, do):
            """Step `name` at its time, and the bound of when it landed."""
            at = t0 + OFFSETS[name]
            if not clock.wait_until(at):
                return False
            n = len(clock.markers)
            do()
            direct.send_message(marker)
            record["steps"][name] = {"at": at, "landed_by": clock.after_marker(n)}
            return True

        def start_offboard():
            offboard.set_position_ned(PositionNedYaw(*FIRST, 0.0))
            offboard.start()

        def flight():
            if not (step("arm", action.arm)
                    and step("takeoff", action.takeoff)
                    and step("mission", mission.start_mission)
                    and clock.wait_until(t0 + OFFSETS["offboard"] - 0.5)):
                return False
            record["mission_finished"] = mission.is_mission_finished()
            # MAVSDK streams each setpoint meanwhile (20 Hz of wall time).
            return (step("offboard", start_offboard)
                    and step("north", lambda: offboard.set_position_ned(PositionNedYaw(*SECOND, 0.0)))
                    and clock.wait_until(t0 + OFFSETS["end"]))

        flown = flight()
        if not flown:
            record["stopped"] = clock.now()
        time.sleep(0.3)  # the last samples
    finally:
        vehicle.stop()
    record["samples"] = clock.samples
    record["texts"] = clock.texts
    return record


def spacing(record):
    """The flight's usual sample interval, s (one snapshot's worth at most:
    at --speed 10 the vehicle's snapshots come every 0.05 s)."""
    s = record["samples"]
    return statistics.median(b[0] - a[0] for a, b in zip(s, s[1:]))


def at(record, t):
    """The sample at simulated time t, interpolated between neighbours at
    most 2.5 usual intervals apart (None in a gap or outside)."""
    samples = record["samples"]
    lo, hi = 0, len(samples) - 1
    if not samples or t < samples[0][0] or t > samples[-1][0]:
        return None
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if samples[mid][0] <= t:
            lo = mid
        else:
            hi = mid
    a, b = samples[lo], samples[hi]
    if b[0] - a[0] > 2.5 * record["spacing"]:
        return None
    w = 0.0 if b[0] == a[0] else (t - a[0]) / (b[0] - a[0])
    return [a[i] + w * (b[i] - a[i]) for i in range(1, 7)]


def window(record, tau):
    """The widest landing window of the steps taken up to tau s after T0."""
    d = record["spacing"]
    for s in record["steps"].values():
        if s["at"] - record["t0"] <= tau + 1e-9:
            d = max(d, (s["landed_by"] if s["landed_by"] is not None else math.inf) - s["at"])
    return d


def sag(record):
    """The worst altitude below the setpoint after the take-off, m, and when
    (s after T0); None when it never got to 4.9 m."""
    samples, t0 = record["samples"], record["t0"]
    up = next((i for i, s in enumerate(samples) if s[0] > t0 and -s[3] >= ALTITUDE - 0.1), None)
    if up is None:
        return None
    worst = max(samples[up:], key=lambda s: s[3])
    return worst[3] + ALTITUDE, worst[0] - t0


def coverage(record):
    """The share of the flight (T0 to the end) within a usual interval of a
    sample."""
    n = sum(1 for k in range(int(OFFSETS["end"] / GRID) + 1) if at(record, record["t0"] + k * GRID) is not None)
    return n / (int(OFFSETS["end"] / GRID) + 1)


def compare(a, b):
    """b against a at the same times after T0: where b came closest to (or
    went furthest past) the tolerance (distance / tolerance, tau s,
    distance m, tolerance m), and the farthest apart they were, m."""
    worst, farthest = (-math.inf, None, None, None), 0.0
    for k in range(int(OFFSETS["end"] / GRID) + 1):
        tau = k * GRID
        pa, pb = at(a, a["t0"] + tau), at(b, b["t0"] + tau)
        if pa is None or pb is None:
            continue
        d = max(window(a, tau), window(b, tau))
        speed = 0.0
        for rec in (a, b):
            for j in (-1, 0, 1):
                s = at(rec, rec["t0"] + tau + j * d)
                if s is not None:
                    speed = max(speed, math.hypot(*s[3:6]))
        tol = BASE_TOLERANCE + speed * d
        dist = math.dist(pa[:3], pb[:3])
        farthest = max(farthest, dist)
        if dist / tol > worst[0]:
            worst = (dist / tol, tau, dist, tol)
    return worst, farthest


def summary(r):
    s = sag(r)
    steps = ", ".join(
        f"{k} +{v['landed_by'] - v['at']:.3f} s" if v["landed_by"] is not None else f"{k} (no bound)"
        for k, v in r["steps"].items())
    stop = [t for _, t in r["texts"] if "Simulation stopped" in t]
    p = r["samples"][-1] if r["samples"] else None
    return (f"speed {r['speed']:>2}: worst {('%.2f m below the setpoint at t0+%.1f s' % s) if s else 'never at 5 m'}; "
            f"{'STOPPED: ' + stop[0] if stop else 'ran to the end'}; "
            f"end NED ({p[1]:.2f}, {p[2]:.2f}, {p[3]:.2f}); telemetry covers {100 * coverage(r):.0f} %; "
            f"steps landed within: {steps}")


def main():
    if len(sys.argv) == 5 and sys.argv[2] == "--fly":
        record = fly(sys.argv[1], int(sys.argv[3]))
        with open(sys.argv[4], "w") as f:
            json.dump(record, f)
        return
    binary = sys.argv[1]
    speeds = [int(s) for s in sys.argv[2:]] or list(SPEEDS)
    records = []
    for speed in speeds:
        started = time.time()
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "flight.json")
            out = subprocess.run([sys.executable, os.path.abspath(__file__), binary, "--fly", str(speed), path],
                                 capture_output=True, text=True, timeout=300)
            if out.returncode != 0:
                sys.stderr.write(out.stdout + out.stderr)
                raise AssertionError(f"the flight at --speed {speed} did not complete")
            with open(path) as f:
                record = json.load(f)
        record["spacing"] = spacing(record)
        records.append(record)
        print(f"flown at --speed {speed} in {time.time() - started:.1f} s of wall time")
    for r in records:
        print(summary(r))
    failures = []
    for r in records:
        s = sag(r)
        stop = [t for _, t in r["texts"] if "Simulation stopped" in t]
        lapses = [t for _, t in r["texts"] if "Failsafe" in t]
        if stop or r["stopped"] is not None:
            failures.append(f"--speed {r['speed']}: the run stopped ({stop[0] if stop else 'the clock stood'})")
        if lapses:
            failures.append(f"--speed {r['speed']}: {lapses[0]}")
        if s is None:
            failures.append(f"--speed {r['speed']}: never reached the take-off altitude")
        elif s[0] > MAX_SAG:
            failures.append(f"--speed {r['speed']}: {s[0]:.2f} m below the setpoint at t0+{s[1]:.1f} s "
                            f"(at most {MAX_SAG} m)")
        if not r.get("mission_finished"):
            failures.append(f"--speed {r['speed']}: the mission had not finished by t0+{OFFSETS['offboard'] - 0.5} s")
    base = records[0]
    for r in records[1:]:
        (ratio, tau, dist, tol), farthest = compare(base, r)
        if tau is None:
            failures.append(f"--speed {r['speed']} vs {base['speed']}: no common samples")
        elif ratio > 1:
            failures.append(f"--speed {r['speed']} vs {base['speed']}: positions at t0+{tau:.1f} s "
                            f"{dist:.2f} m apart (tolerance {tol:.2f} m)")
        else:
            print(f"ok: --speed {r['speed']} flies as --speed {base['speed']}: at most {farthest:.3f} m apart; "
                  f"closest to the tolerance at t0+{tau:.1f} s, {dist:.3f} m apart (tolerance {tol:.3f} m)")
    for f in failures:
        print("FAIL:", f)
    check(not failures, "the flight holds its altitude and is the same at every speed")
    print("MAVSDK speeds: all checks passed")


if __name__ == "__main__":
    main()
