"""N copies of a task: the logic the single environment (N = 1) and the
vector environment share, vectorised over N.

What flies: the vector environment flies its copies in one
``quatcopter.Batch`` (the batch engine) in every action mode; the single
environment flies ``quatcopter.RunSet`` of one (``sim::Run``, the loop of
``quatcopter.run``) in the setpoint modes and a ``Batch`` of one in the
``voltages`` mode (a run takes no voltages from outside). Both fly the
scenario's whole world: wind, gusts, Dryden turbulence, drag, ground,
disturbances, sensors and the EKF the cascade reads (the observation is the
true state).

Each episode (each ``reset`` of a copy) draws from the copy's generator, in
this order: the start (``rng.random(12)``, :func:`quatcopter.gym.tasks.draw_starts`),
then one number per ``randomize`` range, in the order of the dict
(``low + (high - low) * rng.random()``), then the seed of the episode's
random streams, ``rng.integers(0, 2**63)``: the scenario's turbulence and
sensor noise are drawn from it as ``quatcopter.run`` draws them from
``sim.seed``. The same generator state gives the same episode, single or
vector.

Observation (24 float64 entries, each clipped to its bound), with ``r_d``,
``ṙ_d``, ``ψ_d`` the task's reference at the vehicle's time:

==========  =====================================================  ==========
entries     what                                                   bound
==========  =====================================================  ==========
0-2         ``r - r_d``, m, inertial                               ±10
3-5         ``v - ṙ_d``, m/s, inertial                             ±50
6-14        ``R(q)``, body to inertial, row-major                  ±1
15-17       ``ω``, rad/s, body                                     ±100
18-21       ``Ω1..Ω4 / Ω_max``                                     0 to 1.5
22-23       ``cos ψ_d, sin ψ_d``                                   ±1
==========  =====================================================  ==========

Reward per env step: ``exp(-c)`` with the cost
``c = ‖r - r_d‖ + 0.1 ‖v - ṙ_d‖ + 0.05 ‖ω‖ + 0.1 (1 - cos(ψ - ψ_d))``
(ψ the heading of the body x axis): 1 on the reference at rest, always
positive, so staying alive always pays.

Terminated when the vehicle crashes (``z < 0``: below the ground plane),
leaves the box (``|r - r_d|`` above ``box`` on any axis) or diverges (the
batch engine stopped it: a non-finite state, or the cascade's divergence
distance). Truncated after ``episode_seconds`` of flight.
"""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from .. import Batch, Randomizer, RunSet, Scenario, _native, load
from . import actions
from .tasks import Task, draw_starts

#: The observation's entries, in order.
OBS_COLUMNS = tuple(_native.OBS_COLUMNS)
OBS_DIM = len(OBS_COLUMNS)
#: Each entry's bounds (the observation is clipped to them).
OBS_LOW = np.array(_native.OBS_LOW)
OBS_HIGH = np.array(_native.OBS_HIGH)

#: Why an episode ended (``info["termination"]``), by code.
REASONS = tuple(_native.TERMINATION_REASONS)


class Engine:
    """N copies of ``task`` in one batch (see the module's documentation)."""

    def __init__(
        self,
        task: Task,
        num: int,
        *,
        action_mode: str = "voltages",
        physics_steps: int = 10,
        episode_seconds: Optional[float] = None,
        scenario: "str | Scenario | None" = None,
        box: Optional[float] = None,
        scale: actions.ActionScale = actions.ActionScale(),
        randomize: Optional[dict] = None,
        vector: bool = False,
    ) -> None:
        if int(physics_steps) != physics_steps or physics_steps < 1:
            raise ValueError(f"physics_steps must be an integer >= 1, got {physics_steps!r}")
        self.task = task
        self.mode = action_mode
        self.low, self.high = actions.bounds(action_mode)
        self.scale = scale
        self.physics_steps = int(physics_steps)
        if scenario is None:
            scenario = task.scenario
        self.scenario = scenario if isinstance(scenario, Scenario) else load(scenario)
        # The vector env flies the batch engine; the single env's setpoint
        # modes the caller-stepped run (the batch is tested equal to it).
        if vector or action_mode == "voltages":
            self.batch = Batch(self.scenario, num)
        else:
            self.batch = RunSet(self.scenario, num)
        if randomize is not None and not isinstance(randomize, dict):
            raise TypeError(
                "randomize must be a dict of scenario keys to (low, high) ranges, "
                f'e.g. {{"vehicle.mass": (0.9, 1.1)}}; got a {type(randomize).__name__}'
            )
        self.randomizer = Randomizer(self.scenario, randomize) if randomize else None
        if self.randomizer is not None:
            self._low = np.array(self.randomizer.lows)
            self._span = np.array(self.randomizer.highs) - self._low
        self.num = num
        self.env_dt = self.scenario.dt * self.physics_steps
        seconds = task.episode_seconds if episode_seconds is None else float(episode_seconds)
        if not np.isfinite(seconds) or seconds <= 0:
            raise ValueError(f"episode_seconds must be a finite number > 0, got {episode_seconds!r}")
        self.max_steps = max(1, int(round(seconds / self.env_dt)))
        self.box = task.box if box is None else float(box)
        if not np.isfinite(self.box) or self.box <= 0:
            raise ValueError(f"box must be a finite number > 0 m, got {box!r}")
        self.reference0 = Batch(self.scenario, 1).references()[0].copy()
        self.hover_speed = self.scenario.hover_rotor_speed
        self.max_speed = self.scenario.max_rotor_speed
        self.steps = np.zeros(num, dtype=np.int64)
        self.closed = False

    def reset(self, ids: Sequence[int], rngs: Sequence[np.random.Generator]) -> None:
        """Starts an episode of vehicles ``ids``, drawn from ``rngs`` (one
        per id; see the module's documentation for what is drawn)."""
        ids = np.asarray(ids, dtype=np.int64)
        rows = draw_starts(rngs, self.task, self.reference0, self.hover_speed)
        scenarios = None
        if self.randomizer is not None:
            values = [self._low + self._span * rng.random(len(self._low)) for rng in rngs]
        seeds = [int(rng.integers(0, 2**63)) for rng in rngs]
        if self.randomizer is not None:
            scenarios = [self.randomizer.scenario(v.tolist(), s) for v, s in zip(values, seeds)]
            # Each vehicle starts at its own hover speed.
            rows[:, 13:17] = np.array([sc.hover_rotor_speed for sc in scenarios])[:, None]
        self.batch.reset_with(ids, rows, seeds, scenarios)
        self.steps[ids] = 0

    def fly(self, a: np.ndarray) -> None:
        """One env step of every vehicle with the (checked) actions ``a``."""
        actions.fly(self.batch, self.mode, a, self.physics_steps, self.scale)
        self.steps += 1

    def observe(self):
        """(observations, rewards, termination codes, truncated) of all N:
        new arrays, computed natively in one pass over the vehicles
        (``quatcopter._native.observe``)."""
        obs, reward, reason = _native.observe(self.batch, self.box)
        truncated = (self.steps >= self.max_steps) & (reason == 0)
        return obs, reward, reason, truncated
