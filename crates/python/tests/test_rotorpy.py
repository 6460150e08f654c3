"""quatcopter's ``crazyflie-2.1`` against an independent model: RotorPy 3.0's
``Multirotor`` loaded with the preset's figures, flown open loop with the
same motor commands (docs/vehicles.md, "Against RotorPy").

Where the models coincide (rigid body, eq. 3's thrust and torques, a
symmetric first-order motor lag) they agree to the integrators' error:
quatcopter's RK4 at 1 ms against RotorPy's ``solve_ivp`` at tight
tolerances. Where they differ the test says which figure and why:
RotorPy's motor is a symmetric lag on a commanded *speed*, without a thrust
curve or a slower fall, and its own Crazyflie inertia is not a rigid body's.
"""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

import quatcopter

rotorpy_multirotor = pytest.importorskip("rotorpy.vehicles.multirotor")

DT = 0.001
HOLD = 0.02  # s each command is held (20 quatcopter steps, one RotorPy step)
STEPS = 100  # commands: 2 s


def resolved(scenario: quatcopter.Scenario) -> dict:
    """The scenario's resolved tables (what `quatcopter check` prints)."""
    return tomllib.loads(scenario.to_toml())


def rotorpy_params(v: dict, tau: float, max_speed: float) -> dict:
    """RotorPy's quad_params for quatcopter's resolved [vehicle] `v`.

    quatcopter's rotor 1 is at (+lx, +ly) and turns counter-clockwise seen
    from above (reaction torque -bΩ² about z), 2 at (-lx, +ly) clockwise,
    3 at (-lx, -ly), 4 at (+lx, -ly); RotorPy's yaw moment is
    ``rotor_directions * k_m Ω²``, so the directions are -1, +1, -1, +1.
    """
    lx, ly = v["arm"]
    ixx, iyy, izz = v["inertia"]
    return {
        "mass": v["mass"],
        "Ixx": ixx,
        "Iyy": iyy,
        "Izz": izz,
        "Ixy": 0.0,
        "Iyz": 0.0,
        "Ixz": 0.0,
        "num_rotors": 4,
        "rotor_pos": {
            "r1": np.array([lx, ly, 0.0]),
            "r2": np.array([-lx, ly, 0.0]),
            "r3": np.array([-lx, -ly, 0.0]),
            "r4": np.array([lx, -ly, 0.0]),
        },
        "rotor_directions": np.array([-1, 1, -1, 1]),
        "rI": np.zeros(3),
        # quatcopter's paper plant has no drag: neither does this RotorPy.
        "c_Dx": 0.0,
        "c_Dy": 0.0,
        "c_Dz": 0.0,
        "k_eta": v["thrust_coefficient"],
        "k_m": v["drag_coefficient"],
        "k_d": 0.0,
        "k_z": 0.0,
        "k_h": 0.0,
        "k_flap": 0.0,
        "tau_m": tau,
        "rotor_speed_min": 0.0,
        "rotor_speed_max": max_speed,
        "motor_noise_std": 0.0,
    }


def commands(hover: float) -> np.ndarray:
    """`STEPS` motor commands around `hover`: roll, pitch and yaw doublets
    and a collective pulse, so every axis moves."""
    k = np.arange(STEPS)
    u = np.full((STEPS, 4), hover)
    roll = 0.02 * np.sign(np.sin(2 * math.pi * k / 40))
    pitch = 0.015 * np.sign(np.sin(2 * math.pi * k / 28 + 1.0))
    yaw = 0.03 * np.sign(np.sin(2 * math.pi * k / 50 + 2.0))
    lift = 0.03 * ((k > 30) & (k < 45))
    # Rotor i's roll, pitch and yaw signs (eq. 3's).
    u += roll[:, None] * np.array([1, 1, -1, -1])
    u += pitch[:, None] * np.array([-1, 1, 1, -1])
    u += yaw[:, None] * np.array([-1, 1, -1, 1])
    u += lift[:, None]
    return u


def fly_quatcopter(scenario: quatcopter.Scenario, u: np.ndarray) -> np.ndarray:
    """States after each held command, (STEPS, 17) rows of STATE_COLUMNS."""
    batch = quatcopter.Batch(scenario, 1)
    rows = []
    for cmd in u:
        batch.step_with_voltages(cmd[None, :], steps=round(HOLD / DT))
        rows.append(batch.states()[0].copy())
    return np.array(rows)


def fly_rotorpy(params: dict, start: np.ndarray, speeds: np.ndarray) -> np.ndarray:
    """RotorPy's states after each held speed command, as quatcopter's rows."""
    state = {
        "x": start[0:3].copy(),
        "v": start[3:6].copy(),
        # quatcopter's (w, x, y, z) is RotorPy's (x, y, z, w).
        "q": np.array([start[7], start[8], start[9], start[6]]),
        "w": start[10:13].copy(),
        "wind": np.zeros(3),
        "rotor_speeds": start[13:17].copy(),
    }
    vehicle = rotorpy_multirotor.Multirotor(
        params,
        initial_state=state,
        control_abstraction="cmd_motor_speeds",
        aero=False,
        integrator_kwargs={"method": "RK45", "rtol": 1e-11, "atol": 1e-12},
    )
    rows = []
    for cmd in speeds:
        state = vehicle.step(state, {"cmd_motor_speeds": cmd}, HOLD)
        q = state["q"]
        rows.append(
            np.concatenate(
                [state["x"], state["v"], [q[3], q[0], q[1], q[2]], state["w"], state["rotor_speeds"]]
            )
        )
    return np.array(rows)


def crazyflie(motor: str = "") -> quatcopter.Scenario:
    text = f"""
[sim]
dt = {DT}
duration = {STEPS * HOLD}

[vehicle]
preset = "crazyflie-2.1"
{motor}

[trajectory]
kind = "hover"
position = [0.0, 0.0, 1.0]
"""
    return quatcopter.parse(text, "crazyflie.toml")


def test_where_the_models_coincide_they_agree_to_the_integrators_error():
    # The preset with its motor as RotorPy models one: a symmetric lag
    # (the preset's rise time constant) on the speed Ω_idle U, U the command.
    cf = resolved(crazyflie())["vehicle"]
    full = math.sqrt(sum(cf["motor"]["thrust_curve"]) / cf["thrust_coefficient"])
    tau = cf["motor"]["rise_time_constant"]
    s = crazyflie(
        f'[vehicle.motor]\nmodel = "dc"\nidle_speed = {full!r}\ntime_constant = {tau!r}'
    )
    v = resolved(s)["vehicle"]
    assert v["mass"] == cf["mass"] and v["inertia"] == cf["inertia"]
    u = commands(s.hover_rotor_speed / full)
    ours = fly_quatcopter(s, u)
    theirs = fly_rotorpy(rotorpy_params(v, tau, full), s.initial_state(), u * full)
    # The vehicle moved: 2 s of doublets turn and lift it.
    assert np.abs(ours[-1, 0:3] - ours[0, 0:3]).max() > 0.05
    assert np.abs(ours[:, 10:13]).max() > 1.0
    # ... and both integrate the same equations: RK4's error at 1 ms.
    worst = {
        "position, m": np.abs(ours[:, 0:3] - theirs[:, 0:3]).max(),
        "velocity, m/s": np.abs(ours[:, 3:6] - theirs[:, 3:6]).max(),
        "attitude": np.abs(ours[:, 6:10] - theirs[:, 6:10]).max(),
        "body rates, rad/s": np.abs(ours[:, 10:13] - theirs[:, 10:13]).max(),
        "rotor speeds, rad/s": np.abs(ours[:, 13:17] - theirs[:, 13:17]).max(),
    }
    print(worst)
    assert worst["position, m"] < 1e-7
    assert worst["velocity, m/s"] < 1e-7
    assert worst["attitude"] < 1e-7
    assert worst["body rates, rad/s"] < 1e-6
    assert worst["rotor speeds, rad/s"] < 1e-6


def test_where_they_differ_the_thrust_curve_and_the_slower_fall():
    # The preset as it is: l2f's thrust curve T(u) and a rotor that rises
    # with 0.0555 s and falls with 0.2494 s. RotorPy is driven with the
    # curve's steady speeds √(T(u)/k) and has one time constant, tau_m.
    s = crazyflie()
    v = resolved(s)["vehicle"]
    m = v["motor"]
    a0, a1, a2 = m["thrust_curve"]
    k = v["thrust_coefficient"]
    rise, fall = m["rise_time_constant"], m["fall_time_constant"]
    full = math.sqrt((a0 + a1 + a2) / k)

    def steady(x):
        return np.sqrt((a0 + a1 * x + a2 * x * x) / k)

    # The thrust at a command is the curve, not RotorPy's k (Ω_max u)²: the
    # figure that differs is the command-to-thrust map itself.
    x = np.linspace(0.0, 1.0, 11)
    curve = a0 + a1 * x + a2 * x * x
    linear = k * (full * x) ** 2
    # l2f's idle thrust a0 and linear term a1: up to 6.4 mN per rotor off
    # the square, 8.5 % of the hover thrust.
    per_rotor = v["mass"] * 9.81 / 4
    off = np.abs(curve - linear).max()
    print(f"thrust curve off RotorPy's k (Omega_max u)^2 by up to {off * 1e3:.2f} mN, {off / per_rotor:.1%} of hover")
    assert off > 0.05 * per_rotor, "l2f's curve is not a pure square"
    # A step up, then a step down, all four rotors alike, about the hover
    # command (where the curve carries the weight).
    u_hover = (-a1 + math.sqrt(a1 * a1 + 4 * a2 * (v["mass"] * 9.81 / 4 - a0))) / (2 * a2)
    up, down = u_hover + 0.1, u_hover - 0.1
    u = np.array([[up] * 4] * 25 + [[down] * 4] * 25)
    ours = fly_quatcopter(s, u)
    theirs = fly_rotorpy(rotorpy_params(v, rise, full), s.initial_state(), steady(u))
    w0 = s.hover_rotor_speed
    t = HOLD * np.arange(1, 26)
    # Rising, both lag by the rise time constant: they agree.
    ours_up = ours[:25, 13]
    theirs_up = theirs[:25, 13]
    assert np.abs(ours_up - theirs_up).max() < 1e-6 * full
    want_up = steady(up) + (w0 - steady(up)) * np.exp(-t / rise)
    assert np.abs(ours_up - want_up).max() < 1e-6 * full
    # Falling, quatcopter's rotor slows with its fall time constant,
    # 4.5 times the rise: the figure that differs is tau_m (RotorPy has one).
    w1 = ours_up[-1]
    ours_down = ours[25:, 13]
    theirs_down = theirs[25:, 13]
    want_fall = steady(down) + (w1 - steady(down)) * np.exp(-t / fall)
    rotorpy_fall = steady(down) + (theirs_up[-1] - steady(down)) * np.exp(-t / rise)
    assert np.abs(ours_down - want_fall).max() < 1e-6 * full
    assert np.abs(theirs_down - rotorpy_fall).max() < 1e-6 * full
    gap = np.abs(ours_down - theirs_down).max()
    print(f"fall: quatcopter tau {fall} s, RotorPy tau_m {rise} s: rotor speeds differ by up to {gap:.1f} rad/s")
    assert gap > 50.0


def test_rotorpys_own_crazyflie_inertia_is_no_rigid_body():
    # rotorpy/vehicles/crazyflie_params.py: Izz > Ixx + Iyy.
    from rotorpy.vehicles.crazyflie_params import quad_params

    ixx, iyy, izz = quad_params["Ixx"], quad_params["Iyy"], quad_params["Izz"]
    assert izz > ixx + iyy
    with pytest.raises(quatcopter.ScenarioError) as e:
        crazyflie(f"inertia = [{ixx}, {iyy}, {izz}]")
    assert e.value.key == "vehicle.inertia"
    assert "triangle inequality" in str(e.value)
