"""Typed stubs of the native module ``quatcopter._native`` (PyO3)."""

from os import PathLike
from typing import Any, ClassVar, Dict, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__version__: str

__all__ = [
    "ScenarioError", "Scenario", "load", "parse", "RunResult", "run", "export", "Batch", "Betaflight", "RunSet", "Randomizer", "SweepPlan", "STATE_COLUMNS",
    "observe", "OBS_COLUMNS", "OBS_LOW", "OBS_HIGH", "TERMINATION_REASONS", "__version__",
]

#: The columns of a state row, in order (log.csv's names): position
#: ``x, y, z`` (m, inertial), velocity ``vx, vy, vz`` (m/s, inertial),
#: attitude ``qw, qx, qy, qz`` (body to inertial), body rates
#: ``wx, wy, wz`` (rad/s), rotor speeds ``omega1..omega4`` (rad/s).
STATE_COLUMNS: Tuple[str, ...]

#: The environments' observation entries, their bounds, and the names of
#: the termination codes (``quatcopter.gym.engine``).
OBS_COLUMNS: Tuple[str, ...]
OBS_LOW: Tuple[float, ...]
OBS_HIGH: Tuple[float, ...]
TERMINATION_REASONS: Tuple[str, ...]

_Ids = Union[Sequence[int], npt.NDArray[np.integer]]
_Source = Union[str, "PathLike[str]"]

class ScenarioError(ValueError):
    """A scenario that cannot be read or does not validate.

    ``str(e)`` is the message the ``quatcopter`` command prints after
    ``error: ``.
    """

    #: The file (as given), or the argument that named no file.
    file: str
    #: 1-based line, when known.
    line: Optional[int]
    #: 1-based column, when known.
    column: Optional[int]
    #: The dotted key path (``vehicle.mass``), when known.
    key: Optional[str]
    #: What is wrong.
    message: str

@final
class Scenario:
    """A validated scenario (what ``quatcopter check`` accepts)."""

    @property
    def name(self) -> str:
        """The run folder's name: the file's stem or the built-in's name."""
    @property
    def label(self) -> str:
        """The path as given, or ``NAME (built-in)``."""
    @property
    def dt(self) -> float:
        """``sim.dt``, s."""
    @property
    def duration(self) -> float:
        """``sim.duration``, s."""
    @property
    def seed(self) -> int:
        """``sim.seed``."""
    @property
    def mass(self) -> float:
        """The vehicle's mass, kg."""
    @property
    def gravity(self) -> float:
        """g, m/s²."""
    @property
    def hover_rotor_speed(self) -> float:
        """√(m g / 4k), rad/s."""
    @property
    def max_rotor_speed(self) -> float:
        """The largest rotor speed, rad/s."""
    def initial_state(self) -> npt.NDArray[np.float64]:
        """The state at t = 0: a (17,) row of STATE_COLUMNS."""
    def to_toml(self) -> str:
        """The scenario as TOML with every default filled in."""
    def set(self, key: str, value: Union[float, int, bool, str, Sequence[Any]]) -> None:
        """Sets ``key`` (``"vehicle.mass"``) to ``value``, validated as the
        file would be; raises ScenarioError (the scenario unchanged)."""

_Value = Union[float, int, bool, str, Sequence[Any]]

def load(
    source: _Source,
    *,
    vehicle: Optional[str] = None,
    overrides: Optional[Dict[str, _Value]] = None,
) -> Scenario:
    """The scenario at path ``source``, or else the built-in of that name,
    validated; ``vehicle`` (``"crazyflie-2.1"``) flies that preset vehicle
    instead of the scenario's (``quatcopter vehicles`` lists them);
    ``overrides`` (``{"vehicle.mass": 1.2}``) sets keys as ``Scenario.set``
    does, all at once, after the preset. Raises ScenarioError (with
    ``file``, ``line``, ``column``, ``key``)."""

def parse(
    text: str,
    file: str = "<string>",
    *,
    vehicle: Optional[str] = None,
    overrides: Optional[Dict[str, _Value]] = None,
) -> Scenario:
    """Parses and validates TOML ``text`` (``file`` names it in errors);
    ``overrides`` as for ``load``. Raises ScenarioError."""

@final
class RunResult:
    """A flown scenario: its log, summary and status."""

    @property
    def log(self) -> Dict[str, npt.NDArray[np.float64]]:
        """One float64 array per log.csv column, log.csv's names and order,
        the same values bit for bit (an empty cell is NaN)."""
    @property
    def summary(self) -> Dict[str, Any]:
        """summary.json's keys and values."""
    @property
    def status(self) -> str:
        """``ok``, ``nonfinite``, ``diverged``, ``crashed``, ``collided`` or ``battery_empty``."""
    @property
    def stop_reason(self) -> Optional[str]:
        """Why the run stopped early, or None."""
    @property
    def scenario(self) -> Scenario:
        """The scenario flown."""
    def to_pandas(self) -> Any:
        """The log as a pandas.DataFrame (needs pandas)."""
    def write(self, dir: _Source, formats: Union[str, Sequence[str], None] = None) -> Any:
        """Writes what ``quatcopter run`` writes (log.csv, summary.json,
        scenario.toml, replay.html; with ``formats`` "ulog", "mcap": log.ulg,
        log.mcap) into ``dir``; returns the folder."""

def run(scenario: Union[Scenario, _Source], *, out: Optional[_Source] = None) -> RunResult:
    """Flies ``scenario`` as ``quatcopter run`` does, the log kept in memory;
    with ``out``, also writes that run folder."""

def export(run_dir: _Source, *, to: Union[str, Sequence[str]]) -> List[Any]:
    """Writes a run folder's log as ``to`` ("ulog": log.ulg, "mcap":
    log.mcap) beside its log.csv, the same bytes as ``--format``; returns the
    paths written."""

@final
class Batch:
    """N vehicles flown together by the batch engine; states as one
    (N, 17) float64 array (STATE_COLUMNS). Stepping releases the GIL."""

    STATE_COLUMNS: ClassVar[List[str]]
    #: The columns of references(): x_d, y_d, z_d (m), vx_d, vy_d, vz_d
    #: (m/s), ax_d, ay_d, az_d (m/s²), yaw_d (rad).
    REFERENCE_COLUMNS: ClassVar[List[str]]
    #: Names of the status codes: ``ok``, ``nonfinite``, ``diverged``,
    #: ``crashed``, ``collided``, ``battery_empty``.
    STATUS_NAMES: ClassVar[List[str]]

    def __new__(
        cls, scenario: Scenario, n: int = 1, *, states: Optional[npt.NDArray[np.float64]] = None
    ) -> "Batch":
        """``n`` copies of ``scenario``'s vehicle (seed ``sim.seed + i``),
        at its initial state or the rows of ``states`` (n, 17); the
        scenario's whole world flies. Raises ValueError for a scheme
        controller."""
    @staticmethod
    def from_scenarios(scenarios: Sequence[Scenario]) -> "Batch":
        """One vehicle per scenario (same ``sim.dt``), each its own
        parameters, initial state and seed."""
    def __len__(self) -> int: ...
    @property
    def dt(self) -> float:
        """The step, s."""
    @property
    def state_dim(self) -> int:
        """17."""
    @staticmethod
    def kernel() -> str:
        """``avx512f``, ``avx2`` or ``baseline``."""
    @staticmethod
    def threads() -> int:
        """Threads the vehicles are shared over."""
    def step(self) -> None:
        """One step of every flying vehicle (the cascade on its trajectory)."""
    def run(self, steps: int) -> None:
        """``steps`` steps of every flying vehicle."""
    def step_with_voltages(self, u: npt.NDArray[np.float64], steps: int = 1) -> None:
        """``steps`` steps with the voltages ``u`` (N, 4), each in [0, 1],
        held in place of the cascade."""
    def reset(self, ids: Optional[_Ids] = None) -> None:
        """Vehicles ``ids`` (all when None) back to their initial state,
        time 0, flying."""
    def reset_to(self, ids: _Ids, states: npt.NDArray[np.float64]) -> None:
        """Vehicle ``ids[k]`` to state row ``states[k]`` (len(ids), 17),
        time 0, flying."""
    def reset_with(
        self,
        ids: _Ids,
        states: npt.NDArray[np.float64],
        seeds: Sequence[int],
        scenarios: Optional[Sequence[Scenario]] = None,
    ) -> None:
        """Vehicle ``ids[k]`` started afresh at ``states[k]`` flying
        ``scenarios[k]`` (None: what it flew) with its random streams from
        ``seeds[k]``: as a fresh batch of that scenario, bit for bit."""
    def step_setpoints(
        self,
        mode: str,
        actions: npt.NDArray[np.float64],
        steps: int,
        max_rate: float,
        max_offset: float,
        max_speed: float,
    ) -> None:
        """``steps`` physics steps with each row of ``actions`` (N, 4), in
        [-1, 1], as a ``rates``, ``position`` or ``velocity`` setpoint
        through the cascade, in one GIL-free call."""
    def states(self) -> npt.NDArray[np.float64]:
        """Every state: a new (N, 17) array."""
    def references(self) -> npt.NDArray[np.float64]:
        """Every vehicle's path reference at its time: a new (N, 10) array
        (REFERENCE_COLUMNS)."""
    def times(self) -> npt.NDArray[np.float64]:
        """Each vehicle's time since its last reset, s: (N,)."""
    def voltages(self) -> npt.NDArray[np.float64]:
        """The voltages of each vehicle's last step: (N, 4)."""
    def statuses(self) -> npt.NDArray[np.uint8]:
        """Each vehicle's status code (STATUS_NAMES): (N,)."""
    def summary(self, i: int) -> Dict[str, Any]:
        """Vehicle ``i``'s run statistics so far."""

@final
class Betaflight:
    """The real Betaflight firmware (its SITL build) flying one vehicle,
    stepped with RC channels; started and configured from the scenario's
    ``[betaflight]`` when made (default: ``quatcopter betaflight``'s
    scenario), stopped by ``close()``. Raises FileNotFoundError, with the
    install command, when no firmware is found."""

    def __new__(
        cls,
        scenario: Optional[Scenario] = None,
        firmware: Optional[_Source] = None,
        speed: Optional[float] = None,
    ) -> "Betaflight": ...
    def step(self, channels: Sequence[int], seconds: float = 0.02) -> Dict[str, Any]:
        """Sends ``channels`` (µs: roll, pitch, throttle, yaw, AUX1, ...)
        and flies ``seconds``; returns ``state()``."""
    def state(self) -> Dict[str, Any]:
        """time, position_i, velocity_i, attitude_ib, rates_b, status, and
        the firmware's armed, modes, arming_disabled, outputs, rc."""
    def close(self) -> None:
        """Stops the firmware and removes its folder."""
    def __enter__(self) -> "Betaflight": ...
    def __exit__(self, *_args: Any) -> None: ...

@final
class RunSet:
    """N caller-stepped runs (``Simulation::run``'s loop, one per vehicle)
    flying setpoints through the preset cascade, the scenario's whole world
    included: what the single environment's rates, position and velocity
    modes fly. Stepping releases the GIL and uses every core."""

    def __new__(cls, scenario: Scenario, n: int = 1) -> "RunSet":
        """``n`` copies of ``scenario`` at its initial state (a scheme
        controller is refused)."""
    def __len__(self) -> int: ...
    @property
    def dt(self) -> float:
        """The step, s."""
    def step_setpoints(
        self,
        mode: str,
        actions: npt.NDArray[np.float64],
        steps: int,
        max_rate: float,
        max_offset: float,
        max_speed: float,
    ) -> None:
        """``steps`` physics steps with each row of ``actions`` (N, 4), in
        [-1, 1], as a ``rates``, ``position`` or ``velocity`` setpoint."""
    def reset_to(self, ids: _Ids, states: npt.NDArray[np.float64]) -> None:
        """Vehicle ``ids[k]`` to state row ``states[k]``, time 0."""
    def reset_with(
        self,
        ids: _Ids,
        states: npt.NDArray[np.float64],
        seeds: Sequence[int],
        scenarios: Optional[Sequence[Scenario]] = None,
    ) -> None:
        """Vehicle ``ids[k]``'s run started afresh at ``states[k]`` flying
        ``scenarios[k]`` (None: what it flew) with its random streams from
        ``seeds[k]``."""
    def states(self) -> npt.NDArray[np.float64]:
        """Every true state: a new (N, 17) array."""
    def times(self) -> npt.NDArray[np.float64]:
        """Each vehicle's time since its last reset, s."""
    def voltages(self) -> npt.NDArray[np.float64]:
        """The voltages of each vehicle's last control step: (N, 4)."""
    def status_names(self) -> List[str]:
        """Each vehicle's status (``ok`` while it flies)."""

@final
class Randomizer:
    """Ranges of scenario keys drawn per episode (an environment's
    ``randomize=``): ``{"vehicle.mass": (0.9, 1.1)}`` sets a key,
    ``{"vehicle.inertia*": (0.8, 1.2)}`` scales it. Checked against the
    scenario (each end as ``Scenario.set`` checks a value); raises
    ScenarioError naming the key."""

    def __new__(
        cls, scenario: Scenario, ranges: Dict[str, Tuple[float, float]]
    ) -> "Randomizer": ...
    @property
    def keys(self) -> List[str]:
        """The keys as given, in order."""
    @property
    def lows(self) -> List[float]:
        """Each range's low end."""
    @property
    def highs(self) -> List[float]:
        """Each range's high end."""
    def scenario(self, values: Sequence[float], seed: int) -> Scenario:
        """The scenario with ``sim.seed = seed`` and each key at
        ``values[k]`` (scaled by it for a ``*`` key), validated once."""
    def __len__(self) -> int: ...

def observe(
    fleet: Union[Batch, RunSet], box: float
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.int8]]:
    """The environments' (observations (N, 24), rewards (N,), termination
    codes (N,)) of every vehicle (``quatcopter.gym.engine``)."""

@final
class SweepPlan:
    """A sweep planned by the sweep library (what ``quatcopter sweep``
    runs): every run validated, the engine chosen."""

    def __new__(cls, scenario: Scenario, runs: int, vary: List[str], engine: str) -> "SweepPlan": ...
    @property
    def engine(self) -> str:
        """``batch`` or ``simulation``."""
    @property
    def chunk(self) -> int:
        """Runs per chunk of the sweep library."""
    @property
    def runs(self) -> int: ...
    def header(self) -> str:
        """sweep.csv's header line."""
    def fly_csv(self, start: int, stop: int) -> str:
        """Flies runs ``start..stop``; their sweep.csv lines."""
    def _payload(self) -> Tuple[str, str, int, List[str], str]: ...
    @staticmethod
    def _from_payload(payload: Tuple[str, str, int, List[str], str]) -> "SweepPlan": ...
