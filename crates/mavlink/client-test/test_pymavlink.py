"""pymavlink against `quatcopter mavlink`: a script and a ground station at
once (the vehicle streams to both, as PX4 SITL does); heartbeat as PX4 /
quadrotor; arm; take-off to 5 m; a 4-waypoint mission uploaded, downloaded
back equal and flown with every MISSION_ITEM_REACHED in order; land; on
the ground; disarm. Then, in lockstep, a known attitude and position read
back as NED / FRD numbers computed here.

Usage: python test_pymavlink.py path/to/quatcopter
"""

import math
import os
import sys
import tempfile
import threading
import time

os.environ["MAVLINK20"] = "1"
from pymavlink import mavutil  # noqa: E402

from vehicle import Vehicle, check, free_udp_port, until  # noqa: E402

M = mavutil.mavlink
BINARY = sys.argv[1]
SPEED = 10


def connect(port):
    c = mavutil.mavlink_connection(
        f"udpin:127.0.0.1:{port}", source_system=255, source_component=190, dialect="common"
    )
    return c


class Beating:
    """A client's heartbeat at 1 Hz (what a ground station sends)."""

    def __init__(self, conn):
        self.conn, self.stop = conn, False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not self.stop:
            self.conn.mav.heartbeat_send(M.MAV_TYPE_GCS, M.MAV_AUTOPILOT_INVALID, 0, 0, 0)
            time.sleep(1)


def recv(c, kind, timeout=10, cond=lambda m: True):
    deadline = time.time() + timeout
    while time.time() < deadline:
        m = c.recv_match(type=kind, blocking=True, timeout=0.2)
        if m is not None and cond(m):
            return m
    raise AssertionError(f"no {kind} within {timeout} s")


def request(c, kind):
    """REQUEST_MESSAGE: in lockstep nothing streams while the clock stands."""
    c.mav.command_long_send(1, 1, M.MAV_CMD_REQUEST_MESSAGE, 0, getattr(M, "MAVLINK_MSG_ID_" + kind), 0, 0, 0, 0, 0, 0)
    return recv(c, kind)


def command(c, cmd, *p):
    p = list(p) + [0.0] * (7 - len(p))
    c.mav.command_long_send(1, 1, cmd, 0, *p)
    ack = recv(c, "COMMAND_ACK", cond=lambda m: m.command == cmd)
    return ack.result


def flight(binary):
    script_port, gcs_port = free_udp_port(), free_udp_port()
    v = Vehicle(
        binary, f"udpout://127.0.0.1:{script_port}", f"udpout://127.0.0.1:{gcs_port}",
        "--speed", SPEED,
    )
    try:
        c = connect(script_port)
        gcs = connect(gcs_port)
        beats = [Beating(c), Beating(gcs)]
        hb = recv(c, "HEARTBEAT", cond=lambda m: m.get_srcSystem() == 1)
        check(hb.autopilot == M.MAV_AUTOPILOT_PX4, "heartbeat autopilot is PX4")
        check(hb.type == M.MAV_TYPE_QUADROTOR, "heartbeat type is quadrotor")
        check(not hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED, "starts disarmed")
        check(recv(gcs, "ATTITUDE") is not None, "the ground station gets telemetry too")

        c.mav.command_long_send(1, 1, M.MAV_CMD_REQUEST_MESSAGE, 0, M.MAVLINK_MSG_ID_HOME_POSITION, 0, 0, 0, 0, 0, 0)
        home = recv(c, "HOME_POSITION")
        home_amsl = home.altitude / 1000.0

        check(command(c, M.MAV_CMD_COMPONENT_ARM_DISARM, 1) == M.MAV_RESULT_ACCEPTED, "arm accepted")
        recv(c, "HEARTBEAT", cond=lambda m: m.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)
        nan = float("nan")
        check(
            command(c, M.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, nan, nan, nan, home_amsl + 5.0) == M.MAV_RESULT_ACCEPTED,
            "take-off to 5 m accepted (param7 above mean sea level, as PX4)",
        )
        recv(c, "EXTENDED_SYS_STATE", cond=lambda m: m.landed_state == M.MAV_LANDED_STATE_TAKEOFF)
        recv(c, "EXTENDED_SYS_STATE", timeout=20, cond=lambda m: m.landed_state == M.MAV_LANDED_STATE_IN_AIR)
        print("ok: EXTENDED_SYS_STATE went to taking off, then in air")
        # Settled: LOCAL_POSITION_NED within 0.2 m of 5 m up.
        time.sleep(0.5)
        lp = recv(c, "LOCAL_POSITION_NED", cond=lambda m: abs(m.z + 5.0) < 0.2 and abs(m.vz) < 0.05)
        check(abs(lp.x) < 0.2 and abs(lp.y) < 0.2, f"at 5 m: LOCAL_POSITION_NED z = {lp.z:.3f} m")
        gp = recv(gcs, "GLOBAL_POSITION_INT", cond=lambda m: abs(m.relative_alt / 1000.0 - 5.0) < 0.2)
        check(gp is not None, "the ground station sees it 5 m above home")

        # A square of 4 waypoints 10 m on a side, 5 m above home.
        lat0, lon0 = home.latitude * 1e-7, home.longitude * 1e-7
        r = 6371000.0
        def ll(n, e):
            return (int(round((lat0 + math.degrees(n / r)) * 1e7)),
                    int(round((lon0 + math.degrees(e / (r * math.cos(math.radians(lat0))))) * 1e7)))
        corners = [(10, 0), (10, 10), (0, 10), (0, 0)]
        items = []
        for seq, (n, e) in enumerate(corners):
            x, y = ll(n, e)
            items.append(dict(seq=seq, frame=M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, command=M.MAV_CMD_NAV_WAYPOINT,
                              current=int(seq == 0), autocontinue=1, param1=0.5, param2=0.5, param3=0.0,
                              param4=nan, x=x, y=y, z=5.0))
        c.mav.mission_count_send(1, 1, len(items), M.MAV_MISSION_TYPE_MISSION)
        while True:
            m = c.recv_match(type=["MISSION_REQUEST_INT", "MISSION_REQUEST", "MISSION_ACK"], blocking=True, timeout=5)
            if m is None:
                raise AssertionError("the upload stalled")
            if m.get_type() == "MISSION_ACK":
                check(m.type == M.MAV_MISSION_ACCEPTED, "mission upload accepted")
                break
            it = items[m.seq]
            c.mav.mission_item_int_send(1, 1, it["seq"], it["frame"], it["command"], it["current"],
                                        it["autocontinue"], it["param1"], it["param2"], it["param3"],
                                        it["param4"], it["x"], it["y"], it["z"], M.MAV_MISSION_TYPE_MISSION)
        # Download it back.
        c.mav.mission_request_list_send(1, 1, M.MAV_MISSION_TYPE_MISSION)
        n = recv(c, "MISSION_COUNT").count
        check(n == len(items), f"downloaded count {n}")
        for it in items:
            c.mav.mission_request_int_send(1, 1, it["seq"], M.MAV_MISSION_TYPE_MISSION)
            got = recv(c, "MISSION_ITEM_INT", cond=lambda m, s=it["seq"]: m.seq == s)
            same = all(getattr(got, k) == it[k] for k in ("seq", "frame", "command", "autocontinue", "param1",
                                                          "param2", "param3", "x", "y", "z"))
            check(same and math.isnan(got.param4), f"item {it['seq']} downloaded back equal")
        c.mav.mission_ack_send(1, 1, M.MAV_MISSION_ACCEPTED, M.MAV_MISSION_TYPE_MISSION)

        check(command(c, M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 4, 4) == M.MAV_RESULT_ACCEPTED,
              "mission mode (PX4 auto.mission) accepted")
        reached = []
        deadline = time.time() + 30
        while len(reached) < len(items) and time.time() < deadline:
            m = c.recv_match(type="MISSION_ITEM_REACHED", blocking=True, timeout=0.5)
            if m is not None:
                reached.append(m.seq)
        check(reached == [0, 1, 2, 3], f"every MISSION_ITEM_REACHED, in order: {reached}")
        lp = recv(c, "LOCAL_POSITION_NED")
        check(math.hypot(lp.x, lp.y) < 0.6, f"back at the last corner: ({lp.x:.2f}, {lp.y:.2f})")

        check(command(c, M.MAV_CMD_NAV_LAND, 0, 0, 0, nan, nan, nan, nan) == M.MAV_RESULT_ACCEPTED, "land accepted")
        recv(c, "EXTENDED_SYS_STATE", timeout=30, cond=lambda m: m.landed_state == M.MAV_LANDED_STATE_ON_GROUND)
        print("ok: landed state on ground")
        check(command(c, M.MAV_CMD_COMPONENT_ARM_DISARM, 0) == M.MAV_RESULT_ACCEPTED, "disarm accepted")
        recv(c, "HEARTBEAT", cond=lambda m: m.get_srcSystem() == 1 and not m.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)
        print("ok: disarmed")
        for b in beats:
            b.stop = True
        check(v.alive(), "the vehicle is still running")
    finally:
        v.stop()


def frames(binary):
    """Ours: at east 3, north 4, up 5, moving (1, -2, 0.5); roll 0.1, pitch
    0.2 about FLU y (nose down), yaw 90° + 0.3 (0.3 rad west of north);
    body rates (0.1, 0.2, 0.3) FLU. MAVLink should say: NED (4, 3, -5),
    velocity (-2, 1, -0.5); roll 0.1, pitch -0.2, heading -0.3; rates
    (0.1, -0.2, -0.3) FRD."""
    roll, pitch, yaw = 0.1, 0.2, math.pi / 2 + 0.3
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    q = [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
         cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy]
    here = os.path.dirname(os.path.abspath(__file__))
    text = open(os.path.join(here, "..", "..", "world", "vehicle.toml")).read().replace(
        "[initial]\nposition = [0.0, 0.0, 0.0]",
        "[initial]\nposition = [3.0, 4.0, 5.0]\nvelocity = [1.0, -2.0, 0.5]\n"
        "angular_velocity = [0.1, 0.2, 0.3]\nattitude = [%r, %r, %r, %r]" % tuple(q),
    )
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "known.toml")
        open(path, "w").write(text)
        port = free_udp_port()
        v = Vehicle(binary, path, f"udpout://127.0.0.1:{port}", "--lockstep")
        try:
            c = connect(port)
            lp = request(c, "LOCAL_POSITION_NED")
            check((lp.x, lp.y, lp.z) == (4.0, 3.0, -5.0), f"LOCAL_POSITION_NED ({lp.x}, {lp.y}, {lp.z})")
            check((lp.vx, lp.vy, lp.vz) == (-2.0, 1.0, -0.5), f"velocity NED ({lp.vx}, {lp.vy}, {lp.vz})")
            a = request(c, "ATTITUDE")
            want = [0.1, -0.2, -0.3, 0.1, -0.2, -0.3]
            got = [a.roll, a.pitch, a.yaw, a.rollspeed, a.pitchspeed, a.yawspeed]
            check(all(abs(g - w) < 1e-6 for g, w in zip(got, want)), f"ATTITUDE (FRD, heading from north) {got}")
            hud = request(c, "VFR_HUD")
            check(hud.heading == 343, f"VFR_HUD heading {hud.heading}° (−0.3 rad = 342.8°)")
        finally:
            v.stop()


def shared(binary):
    """`quatcopter serve --mavlink`: the page's JSON API and a MAVLink
    client fly the same vehicle, each seeing what the other asked."""
    import json
    import re
    import urllib.request

    port = free_udp_port()
    v = Vehicle(binary, "hover", "--port", 0, "--speed", SPEED, "--mavlink", f"udpout://127.0.0.1:{port}",
                command="serve")
    try:
        url = re.search(r"open (http://[^ ]+/)", "".join(v.banner)).group(1)

        def state():
            with urllib.request.urlopen(url + "api/state", timeout=5) as r:
                return json.load(r)["state"]

        def post(body):
            req = urllib.request.Request(url + "api/command", data=json.dumps(body).encode(),
                                         headers={"Content-Type": "application/json"})
            with urllib.request.urlopen(req, timeout=5) as r:
                return json.load(r)

        c = connect(port)
        Beating(c)
        hb = recv(c, "HEARTBEAT", cond=lambda m: m.get_srcSystem() == 1)
        check(hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED, "serve --mavlink: the served vehicle is armed, flying")
        # MAVLink asks; the page's API sees it: east 3, north 2, up 4.
        c.mav.command_long_send(1, 1, M.MAV_CMD_REQUEST_MESSAGE, 0, M.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN, 0, 0, 0, 0, 0, 0)
        o = recv(c, "GPS_GLOBAL_ORIGIN")
        lat0, lon0, alt0 = o.latitude * 1e-7, o.longitude * 1e-7, o.altitude / 1000.0
        r = 6371000.0
        lat = lat0 + math.degrees(2.0 / r)
        lon = lon0 + math.degrees(3.0 / (r * math.cos(math.radians(lat0))))
        # COMMAND_INT: a float latitude (COMMAND_LONG) carries only ~0.4 m.
        c.mav.command_int_send(1, 1, M.MAV_FRAME_GLOBAL, M.MAV_CMD_DO_REPOSITION, 0, 0, -1, 1, 0, float("nan"),
                               int(round(lat * 1e7)), int(round(lon * 1e7)), alt0 + 4.0)
        ack = recv(c, "COMMAND_ACK", cond=lambda m: m.command == M.MAV_CMD_DO_REPOSITION)
        check(ack.result == M.MAV_RESULT_ACCEPTED, "DO_REPOSITION (COMMAND_INT) accepted")
        p = until("the API sees the vehicle at (3, 2, 4)", 30,
                  lambda: (lambda s: s if math.dist(s["vehicle"]["position_i"], [3, 2, 4]) < 0.1 else None)(state()))
        print(f"ok: the page's API sees MAVLink's go-to: {[round(x, 3) for x in p['vehicle']['position_i']]}")
        # The page asks; MAVLink sees it.
        check(post({"command": "go_to", "position": [-2.0, 1.0, 3.0]})["reply"] == "ok", "the API's go_to accepted")
        lp = recv(c, "LOCAL_POSITION_NED", timeout=30,
                  cond=lambda m: math.dist([m.x, m.y, m.z], [1.0, -2.0, -3.0]) < 0.1)
        check(lp is not None, f"MAVLink sees the API's go-to: NED ({lp.x:.2f}, {lp.y:.2f}, {lp.z:.2f})")
    finally:
        v.stop()


flight(BINARY)
frames(BINARY)
shared(BINARY)
print("pymavlink: all checks passed")
