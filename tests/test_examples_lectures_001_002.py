"""The lecture 001 and 002 tutorials (examples/lecture_00{1,2}/*.py) run and exit 0.

Each script asserts its own numbers against the lecture's closed forms (written in the
script); this test runs each as a user would, in a subprocess with matplotlib's Agg
backend, so a failed assertion or an exception fails the test. It also checks that
each script names the lecture file and section it follows and draws its figures.
"""

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = sorted((ROOT / "examples").glob("lecture_00[12]/[0-9][0-9]_*.py"))
LECTURES = {
    "lecture_001": "001_e7e25e19ec95f092.txt",
    "lecture_002": "002_4a311b203e2718b2.txt",
}
# scripts whose subject is formulas only (SymPy derivations, no picture)
NO_FIGURE = {"05_lagrange_vs_newton_euler.py", "03_euler_lagrange.py"}
RUNNER = (
    "import runpy, sys, matplotlib; matplotlib.use('Agg'); "
    "runpy.run_path(sys.argv[1], run_name='__main__'); "
    "import matplotlib.pyplot as plt; print('FIGURES', len(plt.get_fignums()))"
)


def _id(path):
    return f"{path.parent.name}/{path.name}"


def test_scripts_found():
    """The folders hold the ten tutorials of the brief (a glob matching nothing fails)."""
    assert len(SCRIPTS) == 10, SCRIPTS


@pytest.mark.parametrize("script", SCRIPTS, ids=_id)
def test_docstring_names_the_lecture(script):
    """A reST title underlined with '=', then the lecture file and a section heading."""
    doc = ast.get_docstring(ast.parse(script.read_text(encoding="utf-8")))
    assert doc, f"{script.name} has no module docstring"
    lines = doc.splitlines()
    assert set(lines[1]) == {"="} and len(lines[1]) >= len(lines[0]), lines[:2]
    assert LECTURES[script.parent.name] in doc
    assert "section" in doc


@pytest.mark.parametrize("script", SCRIPTS, ids=_id)
def test_tutorial_runs(script, tmp_path):
    """The script exits 0 (its asserts hold) within 120 s and draws its figures."""
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, "-c", RUNNER, str(script)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-4000:]
    figures = int(proc.stdout.rsplit("FIGURES", 1)[1])
    if script.name in NO_FIGURE:
        assert figures == 0, figures
    else:
        assert figures >= 1, f"{script.name} drew no figure"
    assert not list(tmp_path.iterdir()), "the script wrote files into its working directory"
