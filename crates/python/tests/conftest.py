"""Shared fixtures: the CLI binary the Python results are compared with."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `quatcopter` binary (QUATCOPTER_BIN, else target/release/quatcopter)."""
    path = Path(os.environ.get("QUATCOPTER_BIN", REPO / "target" / "release" / "quatcopter"))
    if not path.exists():
        pytest.fail(f"no quatcopter binary at {path}: run `cargo build --release` (ci.sh does)")
    return path


def run_cli(cli: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    """Runs the CLI with `args`, returning the finished process."""
    p = subprocess.run([str(cli), *args], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"quatcopter {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p


def read_csv(path: Path) -> dict:
    """A CSV file as {column: float64 array}, each number parsed exactly
    (Python's float() round-trips the shortest representation the files
    use; an empty cell is NaN)."""
    lines = path.read_text().splitlines()
    names = lines[0].split(",")
    cols = [[] for _ in names]
    for line in lines[1:]:
        for c, field in zip(cols, line.split(",")):
            c.append(field)
    out = {}
    for n, c in zip(names, cols):
        try:
            out[n] = np.array([float(x) if x != "" else np.nan for x in c])
        except ValueError:
            out[n] = np.array(c)
    return out


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal float64 arrays bit for bit (every NaN equal to every NaN)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:
        return False
    both_nan = np.isnan(a) & np.isnan(b)
    return bool(np.all((a.view(np.uint64) == b.view(np.uint64)) | both_nan))


__all__ = ["REPO", "read_csv", "run_cli", "same_bits", "shutil"]
