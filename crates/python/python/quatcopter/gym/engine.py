"""N copies of a task flown by one ``quatcopter.Batch``: the logic the single
environment (N = 1) and the vector environment share, vectorised over N.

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

from .. import Batch, Scenario, load
from . import actions
from .tasks import Task, draw_start

OBS_DIM = 24

#: The observation's entries, in order.
OBS_COLUMNS = (
    ("ex", "ey", "ez", "evx", "evy", "evz")
    + tuple(f"r{i}{j}" for i in range(3) for j in range(3))
    + ("wx", "wy", "wz", "omega1", "omega2", "omega3", "omega4", "cos_yaw_d", "sin_yaw_d")
)

OBS_HIGH = np.array([10.0] * 3 + [50.0] * 3 + [1.0] * 9 + [100.0] * 3 + [1.5] * 4 + [1.0] * 2)
OBS_LOW = np.array([-10.0] * 3 + [-50.0] * 3 + [-1.0] * 9 + [-100.0] * 3 + [0.0] * 4 + [-1.0] * 2)

#: Why an episode ended (``info["termination"]``).
REASONS = ("", "crashed", "left_box", "diverged")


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
        self.batch = Batch(self.scenario, num)
        self.num = num
        self.env_dt = self.scenario.dt * self.physics_steps
        seconds = task.episode_seconds if episode_seconds is None else float(episode_seconds)
        if not np.isfinite(seconds) or seconds <= 0:
            raise ValueError(f"episode_seconds must be a finite number > 0, got {episode_seconds!r}")
        self.max_steps = max(1, int(round(seconds / self.env_dt)))
        self.box = task.box if box is None else float(box)
        if not np.isfinite(self.box) or self.box <= 0:
            raise ValueError(f"box must be a finite number > 0 m, got {box!r}")
        self.reference0 = self.batch.references()[0].copy()
        self.hover_speed = self.scenario.hover_rotor_speed
        self.max_speed = self.scenario.max_rotor_speed
        self.steps = np.zeros(num, dtype=np.int64)
        self.closed = False

    def reset(self, ids: Sequence[int], rngs: Sequence[np.random.Generator]) -> None:
        """Puts vehicles ``ids`` at starts drawn from ``rngs`` (one per id)."""
        rows = np.stack(
            [draw_start(rng, self.task, self.reference0, self.hover_speed) for rng in rngs]
        )
        self.batch.reset_to(np.asarray(ids, dtype=np.int64), rows)
        self.steps[np.asarray(ids, dtype=np.int64)] = 0

    def fly(self, a: np.ndarray) -> None:
        """One env step of every vehicle with the (checked) actions ``a``."""
        actions.fly(self.batch, self.mode, a, self.physics_steps, self.scale)
        self.steps += 1

    def observe(self):
        """(observations, rewards, termination codes, truncated) of all N."""
        s = self.batch.states()
        ref = self.batch.references()
        e_p = s[:, 0:3] - ref[:, 0:3]
        e_v = s[:, 3:6] - ref[:, 3:6]
        w, x, y, z = s[:, 6], s[:, 7], s[:, 8], s[:, 9]
        obs = np.empty((self.num, OBS_DIM))
        obs[:, 0:3] = e_p
        obs[:, 3:6] = e_v
        obs[:, 6] = 1 - 2 * (y * y + z * z)
        obs[:, 7] = 2 * (x * y - w * z)
        obs[:, 8] = 2 * (x * z + w * y)
        obs[:, 9] = 2 * (x * y + w * z)
        obs[:, 10] = 1 - 2 * (x * x + z * z)
        obs[:, 11] = 2 * (y * z - w * x)
        obs[:, 12] = 2 * (x * z - w * y)
        obs[:, 13] = 2 * (y * z + w * x)
        obs[:, 14] = 1 - 2 * (x * x + y * y)
        obs[:, 15:18] = s[:, 10:13]
        obs[:, 18:22] = s[:, 13:17] / self.max_speed
        cy, sy = np.cos(ref[:, 9]), np.sin(ref[:, 9])
        obs[:, 22] = cy
        obs[:, 23] = sy
        # Heading of body x in the horizontal plane, against ψ_d.
        hx, hy = obs[:, 6], obs[:, 9]
        h = np.sqrt(hx * hx + hy * hy) + 1e-12
        cos_e = (hx * cy + hy * sy) / h
        cost = (
            np.sqrt(np.sum(e_p * e_p, axis=1))
            + 0.1 * np.sqrt(np.sum(e_v * e_v, axis=1))
            + 0.05 * np.sqrt(np.sum(s[:, 10:13] ** 2, axis=1))
            + 0.1 * (1 - cos_e)
        )
        reward = np.exp(-cost)
        reason = np.zeros(self.num, dtype=np.int8)
        reason[np.any(np.abs(e_p) > self.box, axis=1)] = 2
        reason[s[:, 2] < 0] = 1
        reason[self.batch.statuses() != 0] = 3
        truncated = (self.steps >= self.max_steps) & (reason == 0)
        np.clip(obs, OBS_LOW, OBS_HIGH, out=obs)
        return obs, reward, reason, truncated
