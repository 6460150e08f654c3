"""quatcopter.run against the CLI's `quatcopter run`: the same log, bit for
bit, and the same summary."""

from __future__ import annotations

import json

import numpy as np
import pytest

import quatcopter
from conftest import read_csv, run_cli, same_bits

SCENARIOS = ["paper-circle", "paper-loop", "paper-circle-turbulence-noisy"]

# Keys whose values depend on the wall clock, and those that describe the
# replay.html a run folder holds (an in-memory run makes none).
TIMING = {"wall_time", "real_time_factor"}
REPLAY = {"replay_frames", "replay_every", "replay_error"}


@pytest.mark.parametrize("name", SCENARIOS)
def test_log_equals_cli_log_csv_bit_for_bit(cli, tmp_path, name):
    run_cli(cli, "run", name, "--out", str(tmp_path / "cli"), "--quiet")
    csv = read_csv(tmp_path / "cli" / "log.csv")
    result = quatcopter.run(quatcopter.load(name))
    assert list(result.log) == list(csv), "the same columns in the same order"
    for column, values in csv.items():
        got = result.log[column]
        assert got.dtype == np.float64
        assert same_bits(got, values), f"{name}: column {column} differs"
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert set(result.summary) == set(summary)
    for k, v in summary.items():
        if k not in TIMING | REPLAY:
            assert result.summary[k] == v, k
    assert result.summary["replay_frames"] is None
    assert result.status == summary["status"] == "ok"


def test_noisy_turbulent_log_has_wind_and_estimate_columns():
    log = quatcopter.run("paper-circle-turbulence-noisy").log
    for c in ("wind_x", "x_est", "qw_est"):
        assert c in log
    # The estimate is not the truth, and the wind blows.
    assert np.max(np.abs(log["x_est"] - log["x"])) > 0
    assert np.max(np.abs(log["wind_x"])) > 1.0


def test_write_writes_the_files_quatcopter_run_writes(cli, tmp_path):
    run_cli(cli, "run", "paper-loop", "--out", str(tmp_path / "cli"), "--quiet")
    result = quatcopter.run("paper-loop")
    out = result.write(tmp_path / "py")
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.name for p in out.iterdir()) == names
    for f in ("log.csv", "scenario.toml", "replay.html"):
        assert (out / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    a = json.loads((out / "summary.json").read_text())
    b = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert {k: v for k, v in a.items() if k not in TIMING} == {
        k: v for k, v in b.items() if k not in TIMING
    }


def test_run_with_out_keeps_the_log_and_writes_the_folder(tmp_path):
    result = quatcopter.run(quatcopter.load("paper-circle"), out=tmp_path / "run")
    csv = read_csv(tmp_path / "run" / "log.csv")
    assert all(same_bits(result.log[c], csv[c]) for c in csv)


def test_to_pandas_has_the_log_columns():
    pd = pytest.importorskip("pandas")
    result = quatcopter.run("paper-circle")
    df = result.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(result.log)
    assert len(df) == 6001
    assert same_bits(df["x"].to_numpy(), result.log["x"])


def test_a_failed_run_keeps_what_it_computed(cli, tmp_path):
    # The paper's literal attitude error tumbles on the circle once ψ_d
    # passes π and the run stops as diverged (README).
    text = quatcopter.load("paper-circle").to_toml()
    text = text.replace('attitude_error = "geodesic"', 'attitude_error = "paper"')
    path = tmp_path / "literal.toml"
    path.write_text(text)
    result = quatcopter.run(quatcopter.load(str(path)))
    assert result.status == "diverged"
    assert "exceeded sim.divergence_distance" in result.stop_reason
    p = run_cli(cli, "run", str(path), "--out", str(tmp_path / "cli"), "--quiet", check=False)
    assert p.returncode == 3
    csv = read_csv(tmp_path / "cli" / "log.csv")
    assert same_bits(result.log["t"], csv["t"])
    assert 30.0 < result.log["t"][-1] < 60.0
