"""The native vector environment: N copies stepped by the batch engine, one
GIL-free ``Batch`` call per env step (several physics steps) in every
action mode."""

from __future__ import annotations

from typing import Any, Optional, Sequence, Union

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import actions
from .engine import OBS_HIGH, OBS_LOW, REASONS, Engine
from .tasks import TASKS

_REASONS = np.array(REASONS)


class QuatcopterVectorEnv(VectorEnv):
    """``num_envs`` copies of a task in one batch of the batch engine.

    Made by ``gymnasium.make_vec("quatcopter/Hover-v0", num_envs=N,
    vectorization_mode="vector_entry_point", action_mode=...)``; the
    arguments are :class:`quatcopter.gym.QuatcopterEnv`'s. Autoreset is
    Gymnasium 1.x's default, next-step: a copy that terminated or truncated
    is reset by the following ``step`` (its action ignored; reward 0, not
    terminated, not truncated). ``reset(seed=s)`` seeds copy ``i`` with
    ``s + i`` (or ``seed[i]`` for a list), as ``SyncVectorEnv`` does, so
    that the same seeds and actions give the same observations, rewards,
    terminations and truncations as ``SyncVectorEnv`` over the single
    environment (``tests/test_gym.py`` finds them equal to the bit, with
    domain randomisation, turbulence and sensors too). Copy ``i``'s
    episodes draw their start, randomised values and stream seed from copy
    ``i``'s generator, as the single environment draws them from its
    ``np_random`` (``quatcopter.gym.engine``).
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int = 1,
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
        if int(num_envs) != num_envs or num_envs < 1:
            raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        if render_mode is not None:
            raise ValueError(f"quatcopter environments do not render; got render_mode={render_mode!r}")
        self.render_mode = None
        self.num_envs = int(num_envs)
        self._engine = Engine(
            TASKS[task],
            self.num_envs,
            action_mode=action_mode,
            physics_steps=physics_steps,
            episode_seconds=episode_seconds,
            scenario=scenario,
            box=box,
            scale=actions.ActionScale(max_rate, max_offset, max_speed),
            randomize=randomize,
            vector=True,
        )
        low, high = actions.bounds(action_mode)
        self.single_action_space = spaces.Box(low, high, dtype=np.float32)
        self.single_observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float64)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        # Safe stand-in actions for the copies being reset (their own are ignored).
        self._idle = np.clip(np.zeros(4), low, high)[None, :]
        self._rngs: list = [None] * self.num_envs
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._needs_reset = True

    @property
    def engine(self) -> Engine:
        """The batch and the task's settings."""
        return self._engine

    def reset(
        self,
        *,
        seed: Union[int, Sequence[Optional[int]], None] = None,
        options: Optional[dict] = None,
    ):
        """Resets every copy: copy ``i`` seeded with ``seed + i`` (an int),
        ``seed[i]`` (a list) or at random (None)."""
        self._check_open()
        n = self.num_envs
        if seed is None:
            seeds: Sequence[Optional[int]] = [None] * n
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"a list of seeds must have num_envs = {n} entries, got {len(seeds)}")
        for i, s in enumerate(seeds):
            if s is not None or self._rngs[i] is None:
                self._rngs[i], _ = seeding.np_random(s)
        self._engine.reset(range(n), self._rngs)
        self._autoreset[:] = False
        self._needs_reset = False
        obs, _, _, _ = self._engine.observe()
        return obs, {"time": np.zeros(n), "_time": np.ones(n, dtype=bool)}

    def step(self, actions_in):
        """One env step of every copy; copies that ended on the previous
        step are reset instead."""
        self._check_open()
        if self._needs_reset:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        e = self._engine
        n = self.num_envs
        a = np.asarray(actions_in)
        if a.shape != (n, 4):
            raise ValueError(f"actions must have shape ({n}, 4), got {a.shape}")
        a = np.asarray(a, dtype=np.float64)
        resetting = self._autoreset
        if resetting.any():
            a = a.copy()
            a[resetting] = self._idle
        a = actions.check(a, e.low, e.high, "actions")
        e.fly(a)
        ids = np.flatnonzero(resetting)
        if ids.size:
            e.reset(ids, [self._rngs[i] for i in ids])
        obs, reward, reason, truncated = e.observe()
        terminated = reason != 0
        if ids.size:
            reward[ids] = 0.0
            terminated[ids] = False
            truncated[ids] = False
        self._autoreset = terminated | truncated
        time = e.steps * e.env_dt
        info = {
            "time": time,
            "_time": np.ones(n, dtype=bool),
            "termination": _REASONS[reason],
            "_termination": terminated.copy(),
        }
        return obs, reward, terminated, truncated, info

    def close_extras(self, **kwargs: Any) -> None:
        """Frees the batch; stepping afterwards raises RuntimeError."""
        self._engine.closed = True

    def _check_open(self) -> None:
        if self._engine.closed:
            raise RuntimeError("the environment is closed")
