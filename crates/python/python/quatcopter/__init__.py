"""quatcopter: a quadcopter simulator from Python.

The same code the ``quatcopter`` command runs (unit-quaternion attitude, DC
motors driven by voltage, the paper's feedback-linearization cascade), with
numpy in and out:

>>> import quatcopter
>>> s = quatcopter.load("paper-circle")          # a file or a built-in name
>>> batch = quatcopter.Batch(s, 8)                # the batch engine, 8 vehicles
>>> batch.run(100)
>>> batch.states().shape
(8, 17)

``quatcopter.gym`` registers Gymnasium environments under ``quatcopter/``.
See docs/python.md in the repository.
"""

from ._native import (
    STATE_COLUMNS,
    Batch,
    Randomizer,
    RunResult,
    RunSet,
    Scenario,
    ScenarioError,
    __version__,
    export,
    load,
    parse,
    run,
)
from . import sweep as sweep_module
from .sweep import SweepTable, sweep

__all__ = [
    "STATE_COLUMNS",
    "Batch",
    "Randomizer",
    "RunResult",
    "RunSet",
    "Scenario",
    "ScenarioError",
    "__version__",
    "export",
    "load",
    "parse",
    "run",
    "sweep",
    "SweepTable",
]
