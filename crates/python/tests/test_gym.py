"""quatcopter.gym: Gymnasium's own checker, and the native vector env against
SyncVectorEnv over the single env."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
import quatcopter  # noqa: E402
import quatcopter.gym as qgym  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402

MODES = list(qgym.MODES)

#: Domain randomisation of the three quantities the issue names: a set
#: mass, inertia scaled, a set motor time constant.
RANDOMIZE = {
    "vehicle.mass": (0.8, 1.25),
    "vehicle.inertia*": (0.8, 1.2),
    "vehicle.motor.time_constant": (0.035, 0.065),
}


def test_ids_are_registered_with_their_vector_entry_point():
    assert set(qgym.IDS) == {"quatcopter/Hover-v0", "quatcopter/Circle-v0", "quatcopter/Waypoints-v0"}
    for env_id in qgym.IDS:
        spec = gym.spec(env_id)
        assert spec.vector_entry_point == "quatcopter.gym.vector:QuatcopterVectorEnv"


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("env_id", qgym.IDS)
def test_check_env_is_clean(env_id, mode):
    env = gym.make(env_id, action_mode=mode)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    env.close()


def test_reset_with_a_seed_repeats_the_episode():
    env = gym.make("quatcopter/Hover-v0")
    rng = np.random.default_rng(3)
    actions = rng.uniform(0.6, 0.8, (50, 4)).astype(np.float32)

    def episode(seed):
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for a in actions:
            obs, r, term, trunc, _ = env.step(a)
            out.append(np.append(obs, [r, term, trunc]))
        return np.concatenate(out)

    a, b, c = episode(11), episode(11), episode(12)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def run_both(env_id, n, steps, seed, make_actions, **kwargs):
    """Steps the native vector env and SyncVectorEnv with the same seeds and
    actions; returns the largest difference and the counts of
    terminations and truncations."""
    native = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kwargs)
    sync = gym.make_vec(env_id, num_envs=n, vectorization_mode="sync", **kwargs)
    assert isinstance(native, qgym.QuatcopterVectorEnv)
    assert isinstance(sync, gym.vector.SyncVectorEnv)
    o1, _ = native.reset(seed=seed)
    o2, _ = sync.reset(seed=seed)
    worst = float(np.max(np.abs(o1 - o2)))
    terminated = truncated = 0
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        a = make_actions(rng, n)
        r1, r2 = native.step(a), sync.step(a)
        for x, y in zip(r1[:4], r2[:4]):
            assert np.asarray(x).shape == np.asarray(y).shape
            worst = max(worst, float(np.max(np.abs(np.asarray(x, float) - np.asarray(y, float)))))
        assert np.array_equal(r1[2], r2[2]) and np.array_equal(r1[3], r2[3])
        terminated += int(r1[2].sum())
        truncated += int(r1[3].sum())
    native.close()
    sync.close()
    return worst, terminated, truncated


def mixed_actions(mode):
    """Half the copies near the neutral action (most last the episode:
    truncated), the others anything in the box (terminated, mostly)."""

    def actions(rng, n):
        if mode == "voltages":
            a = rng.uniform(0.62, 0.78, (n, 4))
            a[n // 2 :] = rng.uniform(0.0, 1.0, (n - n // 2, 4))
        else:
            a = rng.uniform(-0.3, 0.3, (n, 4))
            a[n // 2 :] = rng.uniform(-1.0, 1.0, (n - n // 2, 4))
        return a.astype(np.float32)

    return actions


def assert_native_is_sync(env_id, mode, **kwargs):
    worst, terminated, truncated = run_both(
        env_id, 6, 1000, 9, mixed_actions(mode), action_mode=mode, episode_seconds=1.0, **kwargs
    )
    assert worst == 0.0, f"differs by {worst}"  # bit for bit (the issue asks 1e-9)
    assert terminated > 0 or truncated > 0
    assert truncated > 0


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("env_id", qgym.IDS)
def test_vector_env_is_sync_vector_env_in_every_env_and_mode(env_id, mode):
    # The native vector env flies the batch engine; SyncVectorEnv's copies
    # are single envs (sim::Run in the setpoint modes). 1000 steps, resets
    # included.
    assert_native_is_sync(env_id, mode)


@pytest.mark.parametrize("mode", MODES)
def test_vector_env_is_sync_with_domain_randomisation(mode):
    assert_native_is_sync("quatcopter/Hover-v0", mode, randomize=RANDOMIZE)


@pytest.mark.parametrize("mode", MODES)
def test_vector_env_is_sync_in_turbulence_on_sensors_and_the_ekf(mode):
    # paper-circle-turbulence-noisy: Dryden turbulence over a mean wind,
    # body drag, the IMU, GNSS, barometer and compass, the EKF the cascade
    # reads; each copy's streams seeded per episode from its generator.
    assert_native_is_sync(
        "quatcopter/Circle-v0",
        mode,
        scenario="paper-circle-turbulence-noisy",
        randomize={"vehicle.mass": (0.9, 1.1)},
    )


def test_vector_env_equals_sync_vector_env_over_1000_steps_with_resets():
    # Voltages near the hover voltage for half the copies (most last the
    # 1 s episode: truncated), anything in [0, 1] for the others (they leave
    # the box or crash: terminated).
    def actions(rng, n):
        a = rng.uniform(0.62, 0.78, (n, 4))
        a[n // 2 :] = rng.uniform(0.0, 1.0, (n - n // 2, 4))
        return a.astype(np.float32)

    worst, terminated, truncated = run_both(
        "quatcopter/Hover-v0", 8, 1000, 42, actions, episode_seconds=1.0
    )
    assert worst <= 1e-9
    assert terminated > 0 and truncated > 0


@pytest.mark.parametrize("env_id", ["quatcopter/Circle-v0", "quatcopter/Waypoints-v0"])
def test_vector_env_equals_sync_on_the_tracking_tasks(env_id):
    def actions(rng, n):
        return rng.uniform(0.0, 1.0, (n, 4)).astype(np.float32)

    worst, terminated, _ = run_both(env_id, 4, 300, 5, actions)
    assert worst <= 1e-9
    assert terminated > 0


def test_bad_actions_raise_clear_errors():
    env = gym.make("quatcopter/Hover-v0").unwrapped
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.zeros(4, np.float32))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0, 0, 0], np.float32))
    with pytest.raises(ValueError, match=r"shape \(4,\)"):
        env.step(np.zeros(3, np.float32))
    # Outside the box: clipped, not an error.
    env.step(np.full(4, 7.0, np.float32))
    env.close()
    env.close()  # closing twice is allowed
    with pytest.raises(RuntimeError, match="closed"):
        env.step(np.zeros(4, np.float32))
    with pytest.raises(RuntimeError, match="closed"):
        env.reset()


def test_vector_env_bad_input():
    envs = gym.make_vec("quatcopter/Hover-v0", num_envs=3, vectorization_mode="vector_entry_point")
    envs.reset(seed=1)
    with pytest.raises(ValueError, match=r"shape \(3, 4\)"):
        envs.step(np.zeros((2, 4), np.float32))
    bad = np.zeros((3, 4), np.float32)
    bad[1, 2] = np.inf
    with pytest.raises(ValueError, match="finite"):
        envs.step(bad)
    with pytest.raises(ValueError, match="num_envs = 3"):
        envs.reset(seed=[1, 2])
    envs.close()
    with pytest.raises(RuntimeError, match="closed"):
        envs.step(np.zeros((3, 4), np.float32))


def test_bad_make_arguments():
    with pytest.raises(ValueError, match="action_mode must be one of"):
        gym.make("quatcopter/Hover-v0", action_mode="thrust")
    with pytest.raises(ValueError, match="physics_steps"):
        gym.make("quatcopter/Hover-v0", physics_steps=0)
    with pytest.raises(ValueError, match="episode_seconds"):
        gym.make("quatcopter/Hover-v0", episode_seconds=float("nan"))


def at_rest(engine, speed=None):
    """The engine's vehicle 0 level and still at the task's point, rotors at
    the hover speed (or ``speed``)."""
    row = engine.scenario.initial_state().copy()
    row[0:3] = engine.reference0[0:3]
    row[3:6] = 0.0
    row[6:10] = [1.0, 0.0, 0.0, 0.0]
    row[10:13] = 0.0
    row[13:17] = engine.hover_speed if speed is None else speed
    engine.batch.reset_to([0], row[None, :])
    engine.steps[:] = 0


def test_velocity_mode_follows_eq_9s_velocity_loop():
    # ṙ_d = (1, 0, 0) m/s from rest: eq. (9)'s velocity term alone gives
    # v(t) = 1 - exp(-K_vt t) with K_vt = 0.75 1/s (the hover scenario's
    # paper gains), lagged a little by the attitude loop.
    e = qgym.Engine(qgym.TASKS["Hover"], 1, action_mode="velocity", episode_seconds=10.0, box=50.0)
    at_rest(e)
    a = np.array([[0.5, 0.0, 0.0, 0.0]])  # max_speed 2 m/s · 0.5
    for _ in range(300):
        e.fly(a)
    vx = e.batch.states()[0, 3]
    assert abs(vx - (1 - np.exp(-0.75 * 3.0))) < 0.03


def test_rates_mode_flies_the_commanded_body_rate():
    # ω_d = 3 rad/s about body x, then about body z, at hover thrust:
    # eq. (8) with e = 0 drives ω to ω_d (K_vr = 20 1/s; the motors lag
    # with t_c = 0.05 s). Roll settles within 0.3 s; yaw, whose torque is
    # the rotors' drag (b = 1e-7), ramps at the mixer's limit and settles
    # within 1 s.
    for axis, steps, action in ((10, 30, [0.0, 0.5, 0.0, 0.0]), (12, 100, [0.0, 0.0, 0.0, 0.5])):
        e = qgym.Engine(qgym.TASKS["Hover"], 1, action_mode="rates")
        at_rest(e)
        for _ in range(steps):
            e.fly(np.array([action]))  # max_rate 6 rad/s · 0.5
        s = e.batch.states()[0]
        assert abs(s[axis] - 3.0) < 0.01
        others = [a for a in (10, 11, 12) if a != axis]
        assert np.all(np.abs(s[others]) < 0.01)


def hover_speed(mass):
    """√(m g / 4k) of the hover scenario's airframe with mass ``mass``."""
    return quatcopter.load("hover", overrides={"vehicle.mass": mass}).hover_rotor_speed


def test_randomised_episodes_fly_their_drawn_vehicle():
    # A range of one value is that value every episode: a 1.6 kg vehicle
    # starts at its own hover speed √(m g / 4k), and held at the 1 kg
    # vehicle's hover voltage it sinks (its weight exceeds the thrust),
    # while the 1 kg one holds its height.
    def flown(mass):
        env = gym.make("quatcopter/Hover-v0", randomize={"vehicle.mass": (mass, mass)}).unwrapped
        obs, _ = env.reset(seed=4)
        e = env.engine
        assert np.allclose(obs[18:22] * e.max_speed, hover_speed(mass), rtol=1e-12)
        at_rest(e, speed=hover_speed(mass))
        u = hover_voltage(e)
        for _ in range(30):
            e.fly(np.full((1, 4), u))
        return e.batch.states()[0]

    light, heavy = flown(1.0), flown(1.6)
    z0 = qgym.Engine(qgym.TASKS["Hover"], 1).reference0[2]
    assert abs(light[2] - z0) < 2e-3
    # The rotors decay from the heavy hover speed to the light one (t_c =
    # 0.05 s): the thrust falls from 1.6 m0 g to m0 g against the weight
    # 1.6 m0 g. Over 0.3 s it sinks less than under the whole deficit from
    # the start (a = −0.375 g: 0.166 m), and more than that deficit would
    # sink it starting 0.1 s late (two time constants).
    free = 0.5 * 0.375 * 9.81
    assert z0 - free * 0.3**2 < heavy[2] < z0 - free * 0.2**2


def hover_voltage(engine):
    """The normalised voltage of the base scenario's hover speed (the motor
    law's steady state: Ω = U Ω_idle)."""
    return engine.hover_speed / quatcopter.load("hover").max_rotor_speed


def test_randomised_values_are_drawn_per_episode_in_their_ranges():
    env = gym.make("quatcopter/Hover-v0", randomize={"vehicle.mass": (0.8, 1.25)}).unwrapped
    lo, hi = hover_speed(0.8), hover_speed(1.25)
    speeds = []
    for seed in range(20):
        obs, _ = env.reset(seed=seed)
        speeds.append(obs[18] * env.engine.max_speed)
    speeds = np.array(speeds)
    assert np.all((speeds >= lo) & (speeds <= hi))
    assert len(set(speeds.tolist())) == 20
    # The same seed, the same draw.
    again, _ = env.reset(seed=3)
    assert again[18] * env.engine.max_speed == speeds[3]


@pytest.mark.parametrize(
    "randomize,key,match",
    [
        ({"vehicle.mas": (0.9, 1.1)}, "vehicle.mas", "vehicle.mass"),
        ({"vehicle.mass": (1.1, 0.9)}, "vehicle.mass", "the low end 1.1 is above the high end 0.9"),
        ({"vehicle.mass": (-1.0, 1.0)}, "vehicle.mass", "at -1"),
        ({"vehicle.mass": (0.9, float("nan"))}, "vehicle.mass", "finite numbers"),
        ({"vehicle.mass": 1.0}, "vehicle.mass", "pair of finite numbers"),
        ({"sim.dt": (0.001, 0.002)}, "sim.dt", "cannot be drawn"),
        ({"trajectory.position[0]": (0.0, 1.0)}, "trajectory.position[0]", "cannot be drawn"),
        ({"controller.attitude_error*": (0.9, 1.1)}, "controller.attitude_error", "cannot be scaled"),
        ({"vehicle.motor.time_constant": (0.0, 0.05)}, "vehicle.motor.time_constant", "at 0"),
    ],
)
def test_bad_randomize_raises_a_scenario_error_naming_the_key(randomize, key, match):
    for make in (
        lambda: gym.make("quatcopter/Hover-v0", randomize=randomize),
        lambda: gym.make_vec(
            "quatcopter/Hover-v0", num_envs=2, vectorization_mode="vector_entry_point", randomize=randomize
        ),
    ):
        with pytest.raises(quatcopter.ScenarioError, match=match) as e:
            make()
        assert e.value.key == key
    with pytest.raises(TypeError, match="randomize must be a dict"):
        gym.make("quatcopter/Hover-v0", randomize=[("vehicle.mass", (0.9, 1.1))])


def test_turbulent_episodes_repeat_with_their_seed():
    env = gym.make(
        "quatcopter/Circle-v0", scenario="paper-circle-turbulence-noisy", action_mode="position"
    ).unwrapped
    a = np.zeros(4, np.float32)

    def episode(seed):
        obs, _ = env.reset(seed=seed)
        return np.stack([obs] + [env.step(a)[0] for _ in range(100)])

    first, again, other = episode(5), episode(5), episode(6)
    assert np.array_equal(first, again)
    assert not np.array_equal(first, other)


@pytest.mark.parametrize("preset", ["crazyflie-2.1", "fpv-5in"])
def test_the_envs_fly_a_preset_vehicle_with_randomisation_around_it(preset, tmp_path):
    # The Crazyflie's curve motors and asymmetric lags, the racer's DC
    # motors: Gymnasium's checker is clean, and the native vector env is
    # SyncVectorEnv bit for bit with the preset's figures randomised. (The
    # envs take the scenario as a file: make_vec copies its arguments.)
    loaded = quatcopter.load("hover", vehicle=preset)
    assert f'preset = "{preset}"' in loaded.to_toml()
    scenario = str(tmp_path / f"{preset}.toml")
    with open(scenario, "w") as f:
        f.write(loaded.to_toml())
    for mode in MODES:
        env = gym.make("quatcopter/Hover-v0", action_mode=mode, scenario=scenario)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            check_env(env.unwrapped)
        env.close()
    mass = loaded.mass
    worst, _, _ = run_both(
        "quatcopter/Hover-v0",
        4,
        300,
        5,
        mixed_actions("voltages"),
        action_mode="voltages",
        episode_seconds=0.5,
        scenario=scenario,
        randomize={"vehicle.mass": (0.9 * mass, 1.1 * mass), "vehicle.inertia*": (0.8, 1.2)},
    )
    assert worst == 0.0, f"differs by {worst}"


def test_vehicle_and_an_override_of_the_preset_are_one_too_many():
    with pytest.raises(ValueError, match="give one"):
        quatcopter.load("hover", vehicle="x500", overrides={"vehicle.preset": "x500"})
    with pytest.raises(quatcopter.ScenarioError) as info:
        quatcopter.load("hover", vehicle="x5000")
    assert info.value.key == "vehicle.preset" and '"fpv-5in"' in str(info.value)
    x500 = quatcopter.load("hover", vehicle="x500", overrides={"vehicle.mass": 2.2})
    assert x500.mass == 2.2
