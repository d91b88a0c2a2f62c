"""The how-to pages (examples/howto/NN_*.py) run and exit 0.

Each script asserts its own numbers (closed forms written in the script: the actuator
part N² I_m q̈ + F_v q̇ + F_s sgn(q̇), a payload's m g l, the drive's motor torque of
docs/sizing.md, first-order convergence of a sampled controller, ...); this test runs
them as a user would, each in a subprocess with matplotlib's Agg backend, in a
temporary working directory, so a failed assertion or an exception fails the test.
The folder's six scripts take about 30 s together with the Numba cache warm.
"""

import ast
import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FOLDER = ROOT / "examples" / "howto"
SCRIPTS = sorted(FOLDER.glob("[0-9][0-9]_*.py"))
EXPECTED = {
    "01_load_your_robot.py",
    "02_size_motors.py",
    "03_simulate_a_controller.py",
    "04_identify_parameters.py",
    "05_generate_code.py",
    "06_simulate_a_closed_chain.py",
}


def test_scripts_found():
    """The folder holds the planned pages (guards against a glob that matches nothing)."""
    assert EXPECTED <= {p.name for p in SCRIPTS}, SCRIPTS


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_page_has_gallery_header(script):
    """The module docstring starts with a reST title underlined with '=' and names the
    lecture section it follows (sphinx-gallery renders it as the page's title)."""
    doc = ast.get_docstring(ast.parse(script.read_text(encoding="utf-8")), clean=False)
    assert doc is not None, f"{script.name}: no module docstring"
    lines = doc.strip("\n").splitlines()
    assert len(lines) >= 2 and set(lines[1]) == {"="}, lines[:2]
    assert len(lines[1]) >= len(lines[0]), "the '=' line must be as long as the title"
    assert "lecture" in doc and "seeds/00" in doc, f"{script.name}: no lecture section"


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_text_cells_are_valid_rest(script):
    """Every text cell parses as reST without a warning (a bare ``|x|`` is a
    substitution reference, an error in the built page); robodyn's roles are stubbed."""
    parser = pytest.importorskip("sphinx_gallery.py_source_parser")
    core = pytest.importorskip("docutils.core")
    from docutils import nodes
    from docutils.parsers.rst import roles

    def literal(name, rawtext, text, lineno, inliner, options=None, content=None):
        return [nodes.literal(rawtext, text)], []

    for role in ("func", "class", "mod", "meth", "data", "attr"):
        roles.register_local_role(role, literal)
    for block in parser.split_code_and_text_blocks(str(script))[1]:
        if block.type != "text":
            continue
        stream = io.StringIO()
        core.publish_doctree(
            block.content, settings_overrides={"warning_stream": stream, "report_level": 2}
        )
        assert stream.getvalue() == "", f"{script.name}, line {block.lineno}: {stream.getvalue()}"


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_page_runs(script, tmp_path):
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
    assert list(tmp_path.iterdir()) == [], "a script wrote into its working directory"
