"""Gymnasium environments on the batch engine.

Importing this module registers, under the ``quatcopter/`` namespace:

================================  ==========================================
id                                task
================================  ==========================================
``quatcopter/Hover-v0``           hover at the ``hover`` scenario's point from random starts
``quatcopter/Circle-v0``          track the paper's circle with its yaw (``paper-circle``)
``quatcopter/Waypoints-v0``       track the ``waypoints`` scenario's path with its yaw
================================  ==========================================

Each id has a single environment (:class:`QuatcopterEnv`, a batch of one)
and a native vector environment (:class:`QuatcopterVectorEnv`, registered as
the id's ``vector_entry_point``)::

    import gymnasium, quatcopter.gym
    env = gymnasium.make("quatcopter/Hover-v0", action_mode="rates")
    envs = gymnasium.make_vec("quatcopter/Hover-v0", num_envs=1024,
                              vectorization_mode="vector_entry_point")

``gymnasium.make("quatcopter.gym:quatcopter/Hover-v0")`` imports this module
itself. Action modes: :mod:`quatcopter.gym.actions`; observation, reward,
termination: :mod:`quatcopter.gym.engine`; tasks: :mod:`quatcopter.gym.tasks`.
"""

from __future__ import annotations

try:
    import gymnasium
except ImportError as e:  # pragma: no cover - exercised without the extra
    raise ImportError(
        "quatcopter.gym needs gymnasium: pip install 'quatcopter[gym]' "
        "(or ./crates/python[gym] from the repository)"
    ) from e

from .actions import MODES, ActionScale
from .engine import OBS_COLUMNS, OBS_DIM, REASONS, Engine
from .env import QuatcopterEnv
from .tasks import TASKS, Task
from .vector import QuatcopterVectorEnv

#: The registered ids.
IDS = tuple(f"quatcopter/{name}-v0" for name in TASKS)


def _register() -> None:
    for name in TASKS:
        env_id = f"quatcopter/{name}-v0"
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point="quatcopter.gym.env:QuatcopterEnv",
            vector_entry_point="quatcopter.gym.vector:QuatcopterVectorEnv",
            kwargs={"task": name},
            disable_env_checker=False,
        )


_register()

__all__ = [
    "IDS",
    "MODES",
    "OBS_COLUMNS",
    "OBS_DIM",
    "REASONS",
    "TASKS",
    "ActionScale",
    "Engine",
    "QuatcopterEnv",
    "QuatcopterVectorEnv",
    "Task",
]
