"""quatcopter.sweep against the CLI's `quatcopter sweep`: the same sweep.csv,
bit for bit, locally and as Ray tasks on a local cluster, also when a worker
is killed mid-sweep."""

from __future__ import annotations

import os

import numpy as np
import pytest

import quatcopter
from conftest import run_cli

VARY = ["vehicle.mass=0.8..1.2", "vehicle.inertia*=0.8..1.2"]


def cli_sweep(cli, tmp_path, scenario, runs, vary):
    args = ["sweep", scenario, "--runs", str(runs), "--out", str(tmp_path / "cli"), "--quiet"]
    for v in vary:
        args += ["--vary", v]
    run_cli(cli, *args)
    return (tmp_path / "cli" / "sweep.csv").read_text()


@pytest.mark.parametrize(
    "scenario,runs,vary",
    [("paper-circle", 40, ["vehicle.mass=0.9..1.1"]), ("paper-circle-turbulence-noisy", 6, VARY)],
)
def test_local_sweep_equals_cli_sweep_csv(cli, tmp_path, scenario, runs, vary):
    table = quatcopter.sweep(scenario, runs, vary)
    assert table.csv == cli_sweep(cli, tmp_path, scenario, runs, vary)
    assert len(table) == runs
    assert np.array_equal(table["run"], np.arange(runs))
    assert set(table["status"]) == {"ok"}


def test_bad_sweeps_raise_before_anything_flies():
    # Each names this call's own arguments (`vary`, `runs`, `engine`),
    # never a flag of the command line.
    for args, kwargs, match in [
        ((3, ["vehicle.mass=2..1"]), {}, "^vary `vehicle.mass=2..1`: the low end 2 is above the high end 1"),
        ((3, ["vehicle.mas=1..2"]), {}, "^vary `vehicle.mas=1..2`: `vehicle.mas`: .*did you mean `vehicle.mass`"),
        ((0,), {}, "^runs = 0: .*at least 1"),
        ((3, ["vehicle.mass=-2..-1"]), {}, "rejected: .*drawn by vary `vehicle.mass=-2..-1`"),
    ]:
        with pytest.raises(ValueError, match=match) as e:
            quatcopter.sweep("paper-circle", *args, **kwargs)
        assert "--" not in str(e.value), e.value
    with pytest.raises(ValueError, match='^engine="batch": run 0: a block-diagram scheme') as e:
        quatcopter.sweep("paper-circle-scheme", 2, engine="batch")
    assert "--" not in str(e.value), e.value


ray = pytest.importorskip("ray")


@pytest.fixture(scope="module")
def local_ray(tmp_path_factory):
    marker = tmp_path_factory.mktemp("ray") / "killed-once"
    ray.init(
        num_cpus=2,
        include_dashboard=False,
        runtime_env={"env_vars": {quatcopter.sweep_module.KILL_ONCE_ENV: str(marker)}},
        log_to_driver=False,
    )
    yield marker
    ray.shutdown()


def test_ray_sweep_equals_cli_sweep_csv_even_when_a_worker_is_killed(cli, tmp_path, local_ray):
    # The first chunk task to start kills its own worker process
    # (SIGKILL); Ray retries that chunk on a new worker.
    marker = local_ray
    runs = 24
    want = cli_sweep(cli, tmp_path, "paper-circle-turbulence-noisy", runs, VARY)
    assert not marker.exists()
    table = quatcopter.sweep("paper-circle-turbulence-noisy", runs, VARY, ray=True, chunk=4)
    assert marker.exists(), "a worker was killed mid-sweep"
    assert table.csv == want
    assert table.engine == "simulation" or table.engine == "batch"
    # And a batch-engine sweep in chunks, no kill this time.
    want = cli_sweep(cli, tmp_path / "b", "paper-circle", 50, ["vehicle.mass=0.9..1.1"])
    got = quatcopter.sweep("paper-circle", 50, ["vehicle.mass=0.9..1.1"], ray=True, chunk=7)
    assert got.engine == "batch"
    assert got.csv == want
    df = got.to_pandas()
    assert list(df.columns) == want.splitlines()[0].split(",")
