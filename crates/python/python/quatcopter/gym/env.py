"""The single environment: one vehicle, a batch of one."""

from __future__ import annotations

from typing import Any, Optional

import gymnasium
import numpy as np
from gymnasium import spaces

from . import actions
from .engine import OBS_HIGH, OBS_LOW, REASONS, Engine
from .tasks import TASKS


class QuatcopterEnv(gymnasium.Env):
    """One quadcopter flying a task (``Hover``, ``Circle``, ``Waypoints``).

    Made by ``gymnasium.make("quatcopter/Hover-v0", action_mode=...)``.
    Observation, reward, termination and truncation: ``quatcopter.gym.engine``;
    action modes: ``quatcopter.gym.actions``. The physics runs at the
    scenario's ``sim.dt`` (1 ms), ``physics_steps`` (10) steps per env step
    (100 Hz actions on a 1 kHz plant).

    Args:
        task: ``"Hover"``, ``"Circle"`` or ``"Waypoints"``.
        action_mode: ``"voltages"``, ``"rates"``, ``"position"`` or
            ``"velocity"``.
        physics_steps: Physics steps per env step.
        episode_seconds: Episode length before truncation, s (the task's
            default when None).
        scenario: The scenario flown (a built-in name, a path or a
            ``quatcopter.Scenario``; the task's own when None). Its
            trajectory is the reference.
        box: The half-width of the box around the reference, m (the task's
            default when None).
        max_rate, max_offset, max_speed: Action scales
            (``quatcopter.gym.actions.ActionScale``).
        randomize: Domain randomisation: ranges of scenario keys drawn per
            episode from the env's ``np_random`` at ``reset``, e.g.
            ``{"vehicle.mass": (0.9, 1.1), "vehicle.inertia*": (0.8, 1.2),
            "vehicle.motor.time_constant": (0.04, 0.06)}`` (a key ending in
            ``*`` scales the scenario's value by a factor drawn in the
            range; ``"vehicle.inertia[2]"`` is one axis). Checked at
            ``make`` time as ``Scenario.set`` checks a value (a bad key or
            range raises ``quatcopter.ScenarioError`` naming it); each
            episode's vehicle starts at its own hover speed. Keys under
            ``sim``, ``trajectory`` and ``initial`` cannot be drawn.
        render_mode: Only None (no rendering).

    What flies: ``quatcopter.gym.engine``. Each episode's random streams
    (turbulence, sensor noise) are seeded by a number drawn from
    ``np_random`` after the start and the randomised values.
    """

    metadata = {"render_modes": [], "render_fps": 100}

    def __init__(
        self,
        task: str = "Hover",
        action_mode: str = "voltages",
        physics_steps: int = 10,
        episode_seconds: Optional[float] = None,
        scenario: Any = None,
        box: Optional[float] = None,
        max_rate: float = 6.0,
        max_offset: float = 1.0,
        max_speed: float = 2.0,
        randomize: Optional[dict] = None,
        render_mode: Optional[str] = None,
    ) -> None:
        if task not in TASKS:
            raise ValueError(f"task must be one of {', '.join(TASKS)}; got {task!r}")
        if render_mode is not None:
            raise ValueError(f"quatcopter environments do not render; got render_mode={render_mode!r}")
        self.render_mode = None
        self._engine = Engine(
            TASKS[task],
            1,
            action_mode=action_mode,
            physics_steps=physics_steps,
            episode_seconds=episode_seconds,
            scenario=scenario,
            box=box,
            scale=actions.ActionScale(max_rate, max_offset, max_speed),
            randomize=randomize,
            vector=False,
        )
        low, high = actions.bounds(action_mode)
        self.action_space = spaces.Box(low, high, dtype=np.float32)
        self.observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float64)
        self.metadata = dict(self.metadata, render_fps=round(1.0 / self._engine.env_dt))
        self._needs_reset = True

    @property
    def engine(self) -> Engine:
        """The batch of one and the task's settings."""
        return self._engine

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Starts an episode from a start drawn from ``self.np_random``
        (seeded by ``seed``): the same seed, the same episode."""
        self._check_open()
        super().reset(seed=seed)
        self._engine.reset([0], [self.np_random])
        self._needs_reset = False
        obs, _, _, _ = self._engine.observe()
        return obs[0], {"time": 0.0}

    def step(self, action):
        """One env step (``physics_steps`` physics steps with ``action`` held)."""
        self._check_open()
        if self._needs_reset:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        a = np.asarray(action)
        if a.shape != (4,):
            raise ValueError(f"action must have shape (4,), got {a.shape}")
        e = self._engine
        a = actions.check(a[None, :], e.low, e.high)
        e.fly(a)
        obs, reward, reason, truncated = e.observe()
        info = {"time": float(e.steps[0] * e.env_dt), "termination": REASONS[reason[0]]}
        return obs[0], float(reward[0]), bool(reason[0] != 0), bool(truncated[0]), info

    def close(self) -> None:
        """Frees the batch; stepping afterwards raises RuntimeError."""
        self._engine.closed = True

    def _check_open(self) -> None:
        if self._engine.closed:
            raise RuntimeError("the environment is closed")
