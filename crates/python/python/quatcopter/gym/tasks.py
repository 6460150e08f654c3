"""The tasks: which scenario is flown, where episodes start, how long they last.

A task is data: the built-in scenario whose vehicle, controller gains and
trajectory are flown (the trajectory is the reference the agent is scored
against), how starts are drawn around the reference's first point, the box
the vehicle must stay in, and the default episode length.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np


@dataclass(frozen=True)
class Task:
    """One task of ``quatcopter.gym``.

    Attributes:
        name: The Gymnasium id's name (``quatcopter/<name>-v0``).
        scenario: The built-in scenario (or a path) flown by default.
        start_position: Half-width of the uniform start box around the
            reference's first point, m, per axis.
        start_velocity: Half-width of the uniform start velocity about the
            reference's, m/s, per axis.
        start_tilt: Largest start tilt, rad (about a uniformly drawn
            horizontal axis).
        start_yaw: Half-width of the uniform start yaw about the
            reference's, rad.
        start_rates: Half-width of the uniform start body rates, rad/s, per
            axis.
        box: The episode ends (terminated) when any component of
            ``r - r_d`` exceeds this, m.
        episode_seconds: Default episode length (truncation), s.
    """

    name: str
    scenario: str
    start_position: float
    start_velocity: float
    start_tilt: float
    start_yaw: float
    start_rates: float
    box: float
    episode_seconds: float


#: Hover at the ``hover`` scenario's point (1, -0.5, 2.5) m with yaw 0,
#: from starts up to 1 m away, 0.5 m/s, 0.3 rad of tilt.
HOVER = Task(
    name="Hover",
    scenario="hover",
    start_position=1.0,
    start_velocity=0.5,
    start_tilt=0.3,
    start_yaw=0.5,
    start_rates=0.5,
    box=3.0,
    episode_seconds=5.0,
)

#: Track the paper's circle (R = 3 m around the origin at 2 m, T = 60 s)
#: with its yaw ψ_d = 2πt/T, from starts near its first point.
CIRCLE = Task(
    name="Circle",
    scenario="paper-circle",
    start_position=0.25,
    start_velocity=0.25,
    start_tilt=0.1,
    start_yaw=0.2,
    start_rates=0.2,
    box=3.0,
    episode_seconds=60.0,
)

#: Track the ``waypoints`` scenario's minimum-jerk path through six timed
#: waypoints (a 4 m square, then a climb), with its yaw.
WAYPOINTS = Task(
    name="Waypoints",
    scenario="waypoints",
    start_position=0.25,
    start_velocity=0.25,
    start_tilt=0.1,
    start_yaw=0.2,
    start_rates=0.2,
    box=3.0,
    episode_seconds=40.0,
)

TASKS = {t.name: t for t in (HOVER, CIRCLE, WAYPOINTS)}


def draw_starts(
    rngs: Sequence[np.random.Generator],
    task: Task,
    reference: np.ndarray,
    rotor_speed: float,
) -> np.ndarray:
    """Start states (rows of ``quatcopter.STATE_COLUMNS``), one drawn from
    each generator of ``rngs``.

    ``reference`` is the reference at t = 0 (a row of
    ``Batch.REFERENCE_COLUMNS``). Each generator gives 12 uniform numbers
    in [0, 1) (``rng.random(12)``): the position offset (3), the velocity
    offset (3), the tilt axis's angle, the tilt, the yaw offset, the body
    rates (3), each scaled to its range; the rotors start at
    ``rotor_speed``. The same generator state gives the same start, whatever
    the environment (single or vector) that draws it.
    """
    u = np.stack([rng.random(12) for rng in rngs]) if len(rngs) else np.empty((0, 12))
    k = len(u)
    sym = 2.0 * u - 1.0
    axis_angle = np.pi * sym[:, 6]
    tilt = task.start_tilt * u[:, 7]
    yaw = reference[9] + task.start_yaw * sym[:, 8]
    # q = q_z(yaw) ⊗ q_tilt(axis in the horizontal plane, tilt).
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    ct, st = np.cos(tilt / 2), np.sin(tilt / 2)
    tx, ty = st * np.cos(axis_angle), st * np.sin(axis_angle)
    rows = np.empty((k, 17))
    rows[:, 0:3] = reference[0:3] + task.start_position * sym[:, 0:3]
    rows[:, 3:6] = reference[3:6] + task.start_velocity * sym[:, 3:6]
    rows[:, 6] = cy * ct
    rows[:, 7] = cy * tx - sy * ty
    rows[:, 8] = cy * ty + sy * tx
    rows[:, 9] = sy * ct
    rows[:, 10:13] = task.start_rates * sym[:, 9:12]
    rows[:, 13:17] = rotor_speed
    return rows
