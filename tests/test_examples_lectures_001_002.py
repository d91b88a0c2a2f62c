"""The lecture 001 and 002 tutorials (examples/lecture_00{1,2}/*.py) run and exit 0.

Each script asserts its own numbers against the lecture's closed forms (written in the
script); this test runs them as a user would, each in a subprocess with matplotlib's
Agg backend, so a failed assertion or an exception fails the test.
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = sorted((ROOT / "examples").glob("lecture_00[12]/[0-9][0-9]_*.py"))


def test_scripts_found():
    """The folders hold the tutorials (guards against a glob that matches nothing)."""
    assert len(SCRIPTS) == 10, SCRIPTS


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_tutorial_runs(script, tmp_path):
    """The script exits 0 (its asserts hold) within 120 s."""
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, str(script)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-4000:]
