"""MAVSDK-Python (4.x, the native binding) against `quatcopter mavlink`:
connect, health (global position and home), arm, take-off, a mission
uploaded and flown to the end, offboard position and velocity setpoints
(start, move 5 m, stop), a gain read and set, return to launch, landed.

Usage: python test_mavsdk.py path/to/quatcopter
"""

import math
import sys
import time

from mavsdk import ComponentType, Configuration, Mavsdk
from mavsdk.plugins.action import Action
from mavsdk.plugins.mission import Mission, MissionItem, MissionPlan
from mavsdk.plugins.offboard import Offboard, PositionNedYaw, VelocityNedYaw
from mavsdk.plugins.param import Param
from mavsdk.plugins.telemetry import LandedState, Telemetry

from vehicle import Vehicle, check, free_udp_port, until

BINARY = sys.argv[1]
SPEED = 10

port = free_udp_port()
vehicle = Vehicle(BINARY, f"udpout://127.0.0.1:{port}", "--speed", SPEED)
try:
    mav = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
    mav.add_any_connection(f"udpin://127.0.0.1:{port}")
    system = mav.first_autopilot(20.0)
    check(system is not None, "connect: MAVSDK found the autopilot")
    telemetry, action = Telemetry(system), Action(system)
    mission, offboard, param = Mission(system), Offboard(system), Param(system)

    until("health: global position and home ok", 30,
          lambda: (lambda h: h.is_global_position_ok and h.is_home_position_ok)(telemetry.health()))
    print("ok: health: global position and home position ok")

    # A gain of the cascade, read and set while on the ground.
    check(abs(param.get_param_float("QC_KPT_X") - 1.0) < 1e-6, "param get QC_KPT_X = 1.0 (K_pt.x)")
    param.set_param_float("QC_KPT_X", 1.2)
    check(abs(param.get_param_float("QC_KPT_X") - 1.2) < 1e-6, "param set QC_KPT_X = 1.2, read back")
    param.set_param_float("QC_KPT_X", 1.0)

    # MAVSDK re-sends offboard setpoints at 20 Hz of wall time, 2 per
    # simulated second at --speed 10: PX4's default COM_OF_LOSS_T of 1 s
    # would leave 0.1 s of wall time, a stall of a loaded machine (the
    # failsafe itself is tested in lockstep, crates/mavlink/tests).
    param.set_param_float("COM_OF_LOSS_T", 3.0)
    action.set_takeoff_altitude(5.0)
    action.arm()
    until("armed", 10, telemetry.armed)
    print("ok: action.arm")
    action.takeoff()
    print("ok: action.takeoff")
    until("telemetry position at the take-off altitude (5 m)", 30,
          lambda: abs(telemetry.position().relative_altitude_m - 5.0) < 0.2)
    print(f"ok: telemetry position reaches 5 m: {telemetry.position().relative_altitude_m:.2f} m")
    until("in air", 10, lambda: telemetry.landed_state() == LandedState.IN_AIR)

    home = telemetry.home()
    lat0, lon0 = home.latitude_deg, home.longitude_deg
    r = 6371000.0

    def at(n, e):
        return (lat0 + math.degrees(n / r),
                lon0 + math.degrees(e / (r * math.cos(math.radians(lat0)))))

    items = []
    for n, e in [(15, 0), (15, 15), (0, 15)]:
        la, lo = at(n, e)
        items.append(MissionItem(latitude_deg=la, longitude_deg=lo, relative_altitude_m=5.0,
                                 speed_m_s=5.0, is_fly_through=False, acceptance_radius_m=1.0))
    mission.upload_mission(MissionPlan(items))
    print("ok: mission upload")
    mission.start_mission()
    print("ok: mission start")
    progress = []

    def finished():
        p = mission.mission_progress()
        if not progress or progress[-1] != (p.current, p.total):
            progress.append((p.current, p.total))
        return mission.is_mission_finished()

    until("the mission finished", 60, finished)
    check(progress[-1] == (3, 3), f"mission progress to the end: {progress}")

    # Offboard: stream first, start, move 5 m north, then 5 m east by velocity.
    pv = telemetry.position_velocity_ned().position
    n0, e0, d0 = pv.north_m, pv.east_m, pv.down_m
    offboard.set_position_ned(PositionNedYaw(n0, e0, d0, 0.0))
    offboard.start()
    until("offboard active", 10, offboard.is_active)
    print("ok: offboard start")
    offboard.set_position_ned(PositionNedYaw(n0 + 5.0, e0, d0, 0.0))
    until("5 m north by a position setpoint", 30,
          lambda: (lambda p: abs(p.north_m - n0 - 5) < 0.2 and abs(p.east_m - e0) < 0.2)(
              telemetry.position_velocity_ned().position))
    print("ok: offboard position setpoint flown: 5 m north")
    offboard.set_velocity_ned(VelocityNedYaw(0.0, 1.0, 0.0, 0.0))
    until("5 m east by a velocity setpoint", 30,
          lambda: telemetry.position_velocity_ned().position.east_m - e0 >= 5.0)
    offboard.set_velocity_ned(VelocityNedYaw(0.0, 0.0, 0.0, 0.0))
    print("ok: offboard velocity setpoint flown: 5 m east at 1 m/s")
    offboard.stop()
    check(not offboard.is_active(), "offboard stop")

    action.set_return_to_launch_altitude(10.0)
    action.return_to_launch()
    print("ok: action.return_to_launch")
    until("landed on ground", 120, lambda: telemetry.landed_state() == LandedState.ON_GROUND)
    p = telemetry.position()
    check(abs(p.latitude_deg - lat0) < 1e-6 and abs(p.longitude_deg - lon0) < 1e-6,
          "telemetry.landed_state ON_GROUND, at home")
    until("disarmed after landing", 30, lambda: not telemetry.armed())
    print("ok: disarmed after landing")
    check(vehicle.alive(), "the vehicle is still running")
finally:
    vehicle.stop()
print("MAVSDK: all checks passed")
