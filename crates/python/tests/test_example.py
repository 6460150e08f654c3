"""The training example runs end to end (a couple of generations: how well
a full run trains is the script's own printout, not a test)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import REPO

pytest.importorskip("gymnasium")


def test_train_hover_runs_and_reports():
    p = subprocess.run(
        [sys.executable, str(REPO / "examples" / "train_hover.py"), "--generations", "2", "--pairs", "4"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, p.stderr
    assert "trained in" in p.stdout
    assert "held hover for the whole 5 s:" in p.stdout
