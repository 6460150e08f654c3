"""Sweeps: ``quatcopter sweep`` from Python, on every core or on Ray.

``sweep(scenario, runs, vary)`` returns the table ``quatcopter sweep``
writes (``sweep.csv``: the same rows, bit for bit). Locally the runs fly on
every core of this machine (through the batch engine when they qualify).
With ``ray=True`` or ``address=...`` the runs are split into chunks of
consecutive runs, each flown by a Ray task (each chunk through the batch
engine where its runs qualify) on whatever cluster ``ray.init`` reaches; a
chunk whose worker dies is retried by Ray, and the table is assembled in
run order, complete. Every run is planned and validated before any flies,
so a drawn value that is not physical raises before anything runs.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Iterable, Optional, Sequence, Union

import numpy as np

from . import _native
from ._native import Scenario, load

#: The environment variable a fault-tolerance test sets to a path: the first
#: chunk task to start (on any worker) creates that file and kills its own
#: worker process, so that Ray must retry the chunk elsewhere.
KILL_ONCE_ENV = "QUATCOPTER_TEST_KILL_WORKER_ONCE"


class SweepTable:
    """A sweep's table: ``sweep.csv``'s text and its columns.

    Attributes:
        csv: The text of ``sweep.csv``, byte for byte.
        columns: ``{name: array}`` in the file's order: float64 arrays for
            the numbers (parsed exactly: the file's numbers are shortest
            round-trip representations; an empty cell is NaN), ``int64`` for
            ``run`` and ``seed``, ``str`` for ``status``.
        engine: ``"batch"`` or ``"simulation"``: how the runs flew.
    """

    def __init__(self, csv: str, engine: str) -> None:
        self.csv = csv
        self.engine = engine
        lines = csv.splitlines()
        names = lines[0].split(",")
        cells = [line.split(",") for line in lines[1:]]
        self.columns: Dict[str, np.ndarray] = {}
        for k, name in enumerate(names):
            values = [row[k] for row in cells]
            if name in ("run", "seed"):
                self.columns[name] = np.array([int(v) for v in values], dtype=np.int64 if name == "run" else np.uint64)
            elif name == "status":
                self.columns[name] = np.array(values, dtype=str)
            else:
                self.columns[name] = np.array([float(v) if v else np.nan for v in values])

    def __len__(self) -> int:
        return len(self.columns["run"])

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def to_pandas(self) -> Any:
        """The table as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("SweepTable.to_pandas needs pandas: pip install 'quatcopter[pandas]'") from e
        return pandas.DataFrame(self.columns)

    def __repr__(self) -> str:
        return f"<quatcopter.SweepTable: {len(self)} runs, {self.engine} engine>"


def _fly_chunk(payload: tuple, start: int, stop: int) -> str:
    """Rows ``start..stop`` of the sweep ``payload`` describes, as
    ``sweep.csv`` lines (run in a Ray task)."""
    marker = os.environ.get(KILL_ONCE_ENV)
    if marker:
        try:
            os.close(os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        except FileExistsError:
            pass
        else:
            import signal

            os.kill(os.getpid(), signal.SIGKILL)
    plan = _native.SweepPlan._from_payload(payload)
    return plan.fly_csv(start, stop)


def sweep(
    scenario: Union[Scenario, str, "os.PathLike[str]"],
    runs: int,
    vary: Iterable[str] = (),
    *,
    engine: str = "auto",
    ray: bool = False,
    address: Optional[str] = None,
    chunk: Optional[int] = None,
    max_retries: int = 3,
) -> SweepTable:
    """Flies ``runs`` runs of ``scenario`` as ``quatcopter sweep SCENARIO
    --runs RUNS --vary ...`` does and returns its table.

    Args:
        scenario: A :class:`quatcopter.Scenario`, or a path or built-in name.
        runs: How many runs (run ``i`` flies with ``sim.seed + i``).
        vary: ``--vary`` specs: ``"KEY=LO..HI"`` (set) or ``"KEY*=LO..HI"``
            (scale), e.g. ``"vehicle.mass=0.8..1.2"``.
        engine: ``"auto"`` (the batch engine when every run qualifies),
            ``"batch"`` or ``"simulation"``, as ``--engine``.
        ray: Fly the runs as Ray tasks (``ray.init()`` is called when Ray
            is not initialised: a local cluster, or the one
            ``RAY_ADDRESS`` names).
        address: Fly on the Ray cluster at this address (``ray.init(address)``;
            implies ``ray=True``).
        chunk: Runs per Ray task (the sweep library's chunk when None).
        max_retries: How often Ray retries a chunk whose worker died.

    Raises:
        ValueError: A bad ``vary`` spec, ``runs`` out of range, or a run
            whose drawn values do not validate (naming the run, the values
            and the key), before anything flies.
    """
    if not isinstance(scenario, Scenario):
        scenario = load(scenario)
    plan = _native.SweepPlan(scenario, runs, list(vary), engine)
    if not ray and address is None:
        return SweepTable(plan.header() + plan.fly_csv(0, runs), plan.engine)
    try:
        import ray as ray_module
    except ImportError as e:
        raise ImportError("sweep(ray=True) needs ray: pip install 'quatcopter[ray]'") from e
    if not ray_module.is_initialized():
        ray_module.init(address=address)
    size = plan.chunk if chunk is None else int(chunk)
    if size < 1:
        raise ValueError(f"chunk must be >= 1 run, got {chunk!r}")
    task = ray_module.remote(max_retries=max_retries, retry_exceptions=False)(_fly_chunk)
    payload = ray_module.put(plan._payload())
    refs = [task.remote(payload, a, min(a + size, runs)) for a in range(0, runs, size)]
    parts: Sequence[str] = ray_module.get(refs)
    return SweepTable(plan.header() + "".join(parts), plan.engine)
