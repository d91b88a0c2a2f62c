"""The lecture 003 and 004 tutorials (examples/lecture_00{3,4}/*.py) run and exit 0.

Each script asserts its own numbers against the lecture's closed forms (written in the
script); this test runs each as a user would, in a subprocess with matplotlib's Agg
backend, so a failed assertion or an exception fails the test. It also checks that
each script names the lecture section it follows and draws its figures.
"""

import ast
import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = sorted((ROOT / "examples").glob("lecture_00[34]/[0-9][0-9]_*.py"))
LECTURES = {
    "lecture_003": "003_80d4b276985bdb53.txt",
    "lecture_004": "004_8c898561bef8373a.txt",
}
# scripts whose subject has no picture (numbers and formulas only)
NO_FIGURE = {"07_two_link_dynamics.py"}
RUNNER = (
    "import runpy, sys, matplotlib; matplotlib.use('Agg'); "
    "runpy.run_path(sys.argv[1], run_name='__main__'); "
    "import matplotlib.pyplot as plt; print('FIGURES', len(plt.get_fignums()))"
)


def _id(path):
    return f"{path.parent.name}/{path.name}"


def test_scripts_found():
    """The folders hold the tutorials (guards against a glob that matches nothing)."""
    assert len(SCRIPTS) >= 6, SCRIPTS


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
def test_text_cells_are_valid_rest(script):
    """The docstring and the text cells parse as reST without errors (``|x|`` would be a
    substitution, ``name_`` a link); Sphinx's own roles (``:func:``) are not known here."""
    docutils_core = pytest.importorskip("docutils.core")
    parser = pytest.importorskip("sphinx_gallery.py_source_parser")
    blocks = parser.split_code_and_text_blocks(str(script))[1]
    text = "\n\n".join(block[1] for block in blocks if block[0] == "text")
    stream = io.StringIO()
    docutils_core.publish_doctree(
        text, settings_overrides={"warning_stream": stream, "report_level": 2}
    )
    problems = [
        line
        for line in stream.getvalue().splitlines()
        if ("ERROR" in line or "WARNING" in line) and "interpreted text role" not in line
    ]
    assert not problems, problems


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
    if script.name not in NO_FIGURE:
        assert figures >= 1, f"{script.name} drew no figure"
    assert not list(tmp_path.iterdir()), "the script wrote files into its working directory"
