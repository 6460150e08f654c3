"""The action modes: what an action is, and how it is flown.

Every mode's action is a float32 vector in a normalised box (Gymnasium's
recommendation), scaled here to physical units:

``voltages``
    ``(U1, U2, U3, U4)`` in [0, 1]: the paper's normalised motor voltages
    (eq. 6), held over the env step; nothing of the cascade runs.
``rates``
    ``(a_T, a_p, a_q, a_r)`` in [-1, 1]: collective thrust ``(1 + a_T) m g``
    (so 0 is the hover thrust, 1 twice the weight) and body rates
    ``ω_d = max_rate · (a_p, a_q, a_r)`` rad/s, flown through the attitude
    law (eq. 8 with e = 0: ``Reference::Rates``), the mixer and the motor
    law (eq. 13).
``position``
    ``(a_x, a_y, a_z, a_ψ)`` in [-1, 1]: a position setpoint
    ``r_d + max_offset · (a_x, a_y, a_z)`` m and yaw ``ψ_d + π a_ψ`` around
    the task's reference point, with the reference's velocity and
    acceleration, flown through the whole cascade (eqs. 9 to 13:
    ``Reference::Path``). The zero action flies the scenario's own cascade.
``velocity``
    ``(a_x, a_y, a_z, a_ψ)`` in [-1, 1]: a velocity setpoint
    ``max_speed · (a_x, a_y, a_z)`` m/s and yaw ``ψ_d + π a_ψ``, flown
    through the cascade from eq. (9)'s velocity term on
    (``Reference::Velocity``).

Actions outside the box are clipped to it; a non-finite action is an error.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MODES = ("voltages", "rates", "position", "velocity")


@dataclass(frozen=True)
class ActionScale:
    """The physical scales of the normalised actions.

    Attributes:
        max_rate: Body rate at ``|a| = 1`` in ``rates`` mode, rad/s.
        max_offset: Position offset at ``|a| = 1`` in ``position`` mode, m.
        max_speed: Speed per axis at ``|a| = 1`` in ``velocity`` mode, m/s.
    """

    max_rate: float = 6.0
    max_offset: float = 1.0
    max_speed: float = 2.0


def bounds(mode: str) -> tuple[np.ndarray, np.ndarray]:
    """The action box of ``mode``: (low, high), float32, 4 entries."""
    if mode == "voltages":
        return np.zeros(4, np.float32), np.ones(4, np.float32)
    if mode in MODES:
        return -np.ones(4, np.float32), np.ones(4, np.float32)
    raise ValueError(f"action_mode must be one of {', '.join(MODES)}; got {mode!r}")


def check(actions: np.ndarray, low: np.ndarray, high: np.ndarray, name: str = "action") -> np.ndarray:
    """``actions`` as a float64 array clipped to ``[low, high]``.

    Raises ValueError for a non-finite entry (naming it).
    """
    a = np.asarray(actions, dtype=np.float64)
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))[0]
        raise ValueError(
            f"{name}{list(bad)} is {a[tuple(bad)]}: every action entry must be finite "
            f"(the action box is {low.tolist()} to {high.tolist()})"
        )
    return np.clip(a, low, high)


def flown(mode: str) -> bool:
    """Whether this build flies ``mode`` (all of :data:`MODES`)."""
    return mode in MODES


def fly(fleet, mode: str, actions: np.ndarray, steps: int, scale: ActionScale) -> None:
    """Flies ``steps`` physics steps of ``fleet`` (a ``Batch``, or a
    ``RunSet`` for the single env's setpoint modes) with the checked,
    clipped ``actions`` (one row per vehicle) held, in one native call."""
    if mode == "voltages":
        fleet.step_with_voltages(actions, steps)
    else:
        fleet.step_setpoints(mode, actions, steps, scale.max_rate, scale.max_offset, scale.max_speed)
