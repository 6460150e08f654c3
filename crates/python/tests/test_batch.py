"""quatcopter.Batch: the batch engine with numpy in and out, and clear
Python exceptions for bad input."""

from __future__ import annotations

import numpy as np
import pytest

import quatcopter
from conftest import same_bits


@pytest.fixture()
def circle():
    return quatcopter.load("paper-circle")


def test_states_layout_and_initial_state(circle):
    b = quatcopter.Batch(circle, 5)
    assert len(b) == 5 and b.state_dim == 17 and b.dt == 0.001
    assert tuple(quatcopter.STATE_COLUMNS) == tuple(quatcopter.Batch.STATE_COLUMNS)
    s = b.states()
    assert s.shape == (5, 17) and s.dtype == np.float64
    assert np.array_equal(s, np.tile(circle.initial_state(), (5, 1)))
    assert np.all(b.times() == 0) and np.all(b.statuses() == 0)


def test_batch_flies_what_run_flies(circle):
    # 2 s of the paper's circle in the batch against Simulation::run's log
    # (the batch agrees to rounding: tests/batch.rs in the core).
    b = quatcopter.Batch(circle, 3)
    b.run(2000)
    log = quatcopter.run(circle).log
    row = int(np.flatnonzero(np.isclose(log["t"], 2.0))[0])
    want = np.array([log[c][row] for c in quatcopter.STATE_COLUMNS])
    for s in b.states():
        np.testing.assert_allclose(s, want, rtol=0, atol=1e-9)
    assert np.allclose(b.times(), 2.0)
    summary = b.summary(0)
    assert summary["status"] == "ok" and summary["steps"] == 2000


def test_run_equals_repeated_steps(circle):
    a, b = quatcopter.Batch(circle, 4), quatcopter.Batch(circle, 4)
    a.run(37)
    for _ in range(37):
        b.step()
    assert np.array_equal(a.states(), b.states())


def test_reset_and_reset_to(circle):
    b = quatcopter.Batch(circle, 6)
    b.run(100)
    flown = b.states()
    b.reset([1, 4])
    s = b.states()
    assert np.array_equal(s[[1, 4]], np.tile(circle.initial_state(), (2, 1)))
    assert np.array_equal(s[[0, 2, 3, 5]], flown[[0, 2, 3, 5]])
    assert b.times()[1] == 0 and b.times()[0] == pytest.approx(0.1)
    start = circle.initial_state().copy()
    start[2] = 5.0
    start[6:10] = [2.0, 0.0, 0.0, 0.0]  # normalised on the way in
    b.reset_to(np.array([3]), start[None, :])
    got = b.states()[3]
    assert got[2] == 5.0 and got[6] == 1.0
    b.reset()
    assert np.all(b.times() == 0)


def test_voltages_hold_the_motors(circle):
    b = quatcopter.Batch(circle, 2)
    u = np.array([[1.0, 1.0, 1.0, 1.0], [0.0, 0.0, 0.0, 0.0]])
    b.step_with_voltages(u, 500)
    s = b.states()
    # Full voltage climbs, zero voltage falls; the motors settle towards
    # Ω_idle U (eq. 6).
    assert s[0, 2] > 2.0 > s[1, 2]
    assert np.array_equal(b.voltages(), u)
    assert np.all(s[1, 13:17] < 0.1 * s[0, 13:17])


def test_per_vehicle_scenarios(circle):
    heavy = quatcopter.parse(circle.to_toml().replace("mass = 1.0", "mass = 1.5"), "heavy.toml")
    b = quatcopter.Batch.from_scenarios([circle, heavy])
    b.run(1000)
    s = b.states()
    assert s[1, 2] < s[0, 2], "the heavier vehicle sags further below the circle"


@pytest.mark.parametrize(
    "u,error,text",
    [
        (np.zeros((3, 4)), ValueError, "shape (2, 4), got shape (3, 4)"),
        (np.zeros(8), ValueError, "got shape (8,)"),
        (np.zeros((2, 4), dtype=np.float32), TypeError, "dtype float32"),
        ([[0.5] * 4] * 2, TypeError, "got a list"),
        (np.full((2, 4), np.nan), ValueError, "`u`[0, 0] is NaN"),
        (np.full((2, 4), 1.5), ValueError, "must be in [0, 1]"),
    ],
)
def test_bad_voltages(circle, u, error, text):
    b = quatcopter.Batch(circle, 2)
    with pytest.raises(error) as info:
        b.step_with_voltages(u)
    assert text in str(info.value)
    assert np.all(b.times() == 0), "nothing was stepped"


@pytest.mark.parametrize(
    "ids,error,text",
    [
        ([5], IndexError, "vehicle 5 is out of range for a batch of 2"),
        ([-1], IndexError, "vehicle -1 is out of range"),
        (np.array([0.0]), TypeError, "integer vehicle indices"),
        ("ab", TypeError, "sequence of integer vehicle indices"),
    ],
)
def test_bad_ids(circle, ids, error, text):
    b = quatcopter.Batch(circle, 2)
    with pytest.raises(error) as info:
        b.reset(ids)
    assert text in str(info.value)


def test_bad_reset_to_states(circle):
    b = quatcopter.Batch(circle, 2)
    good = circle.initial_state()[None, :]
    with pytest.raises(ValueError, match=r"shape \(1, 17\)"):
        b.reset_to([0], np.zeros((2, 17)))
    zero_q = good.copy()
    zero_q[0, 6:10] = 0
    with pytest.raises(ValueError, match="not a rotation"):
        b.reset_to([0], zero_q)
    bad_rotor = good.copy()
    bad_rotor[0, 13] = -1
    with pytest.raises(ValueError, match="omega1 = -1"):
        b.reset_to([0], bad_rotor)
    inf = good.copy()
    inf[0, 0] = np.inf
    with pytest.raises(ValueError, match="must be finite"):
        b.reset_to([0], inf)
    with pytest.raises(IndexError):
        b.summary(2)


def test_what_the_batch_does_not_fly_is_refused_by_name():
    with pytest.raises(ValueError, match="not supported by the batch engine|scheme"):
        quatcopter.Batch(quatcopter.load("paper-circle-scheme"), 2)
    with pytest.raises(ValueError, match="n >= 1"):
        quatcopter.Batch(quatcopter.load("paper-circle"), 0)


def test_reset_with_is_a_fresh_batch_of_that_scenario_and_seed():
    # Turbulence and sensors: the streams follow the seed. Vehicle 1 of a
    # batch that has flown 0.3 s is started afresh flying a heavier vehicle
    # with seed 77; it then flies as a fresh batch of that scenario with
    # sim.seed = 77 from the same state, bit for bit, while vehicles 0 and
    # 2 fly on untouched.
    base = quatcopter.load("paper-circle-turbulence-noisy")
    heavy = quatcopter.load("paper-circle-turbulence-noisy", overrides={"vehicle.mass": 1.2})
    b = quatcopter.Batch(base, 3)
    untouched = quatcopter.Batch(base, 3)
    b.run(300)
    untouched.run(300)
    row = b.states()[1:2].copy()
    row[0, 2] += 0.1
    b.reset_with([1], row, [77], [heavy])
    fresh = quatcopter.Batch(
        quatcopter.load(
            "paper-circle-turbulence-noisy", overrides={"vehicle.mass": 1.2, "sim.seed": 77}
        ),
        1,
        states=row,
    )
    for _ in range(5):
        b.run(200)
        untouched.run(200)
        fresh.run(200)
        s, u, f = b.states(), untouched.states(), fresh.states()
        assert same_bits(s[1], f[0])
        assert same_bits(s[[0, 2]], u[[0, 2]])
    assert b.summary(1) == fresh.summary(0)
    assert b.times()[1] == 1.0


def test_reset_with_seeds_the_streams():
    # The same start with the same seed flies the same gusts and noise;
    # another seed, others.
    s = quatcopter.load("paper-circle-turbulence-noisy")
    b = quatcopter.Batch(s, 3)
    rows = np.tile(s.initial_state(), (3, 1))
    b.reset_with([0, 1, 2], rows, [5, 5, 6])
    b.run(500)
    x = b.states()
    assert same_bits(x[0], x[1])
    assert not np.array_equal(x[0], x[2])


def test_reset_with_bad_input():
    s = quatcopter.load("hover")
    b = quatcopter.Batch(s, 2)
    rows = np.tile(s.initial_state(), (1, 1))
    with pytest.raises(ValueError, match="one seed per id"):
        b.reset_with([0], rows, [1, 2])
    with pytest.raises(ValueError, match="one scenario per id"):
        b.reset_with([0], rows, [1], [s, s])
    with pytest.raises(ValueError, match="sim.dt"):
        b.reset_with([0], rows, [1], [quatcopter.load("hover", overrides={"sim.dt": 0.002})])
    with pytest.raises(ValueError, match="sensors"):
        b.reset_with([0], rows, [1], [quatcopter.load("paper-circle-turbulence-noisy")])
    with pytest.raises(IndexError, match="out of range"):
        b.reset_with([2], rows, [1])
    before = b.states()
    assert np.array_equal(before, b.states())


def test_step_setpoints_bad_input():
    b = quatcopter.Batch(quatcopter.load("hover"), 2)
    with pytest.raises(ValueError, match="mode must be"):
        b.step_setpoints("thrust", np.zeros((2, 4)), 1, 6.0, 1.0, 2.0)
    with pytest.raises(ValueError, match=r"in \[-1, 1\]"):
        b.step_setpoints("rates", np.full((2, 4), 1.5), 1, 6.0, 1.0, 2.0)
    with pytest.raises(ValueError, match="shape"):
        b.step_setpoints("rates", np.zeros((3, 4)), 1, 6.0, 1.0, 2.0)
    loop = quatcopter.Batch(quatcopter.load("paper-loop"), 1)
    loop.run(1500)  # into the loop's attitude schedule
    with pytest.raises(ValueError, match="no path point"):
        loop.step_setpoints("position", np.zeros((1, 4)), 1, 6.0, 1.0, 2.0)


def test_run_set_and_batch_reset_with_fly_the_same_bits():
    # The single env's engine (sim::Run) and the vector env's (the batch)
    # started with a heavier vehicle and a seed, in turbulence on sensors,
    # flying position setpoints: the same bits, and not the unchanged
    # vehicle's.
    base = quatcopter.load("paper-circle-turbulence-noisy")
    heavy = quatcopter.load("paper-circle-turbulence-noisy", overrides={"vehicle.mass": 1.3})
    rows = np.tile(base.initial_state(), (2, 1))
    b, r = quatcopter.Batch(base, 2), quatcopter.RunSet(base, 2)
    for fleet in (b, r):
        fleet.reset_with([0, 1], rows, [11, 11], [heavy, base])
    a = np.array([[0.2, -0.1, 0.05, 0.1], [0.2, -0.1, 0.05, 0.1]])
    for _ in range(50):
        b.step_setpoints("position", a, 10, 6.0, 1.0, 2.0)
        r.step_setpoints("position", a, 10, 6.0, 1.0, 2.0)
    assert same_bits(b.states(), r.states())
    assert not np.array_equal(b.states()[0], b.states()[1])
