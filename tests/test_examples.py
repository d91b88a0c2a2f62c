"""The tutorials and how-to pages (examples/<folder>/NN_*.py) run and exit 0.

Each script asserts its own numbers against the lecture's closed forms written in the
script (the 1-DOF exercise's Itot θ̈ + ... = N Γm, the errata's printed formulas
failing, ...); this test runs each as a user would, in a subprocess with matplotlib's Agg
backend and an empty working directory, so a failed assertion or an exception fails
the test. It also checks what the rendered pages need: a reST title, the lecture
section the page follows, text cells that parse as reST, and the figures drawn. The
documentation build (``make -C docs html``, CI) runs them again to render them.
"""

import ast
import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# folder -> (the lecture file its pages follow, or None for any; the pages it holds)
FOLDERS = {
    "lecture_001": ("001_e7e25e19ec95f092.txt", 6),
    "lecture_002": ("002_4a311b203e2718b2.txt", 4),
    "lecture_003": ("003_80d4b276985bdb53.txt", 7),
    "lecture_004": ("004_8c898561bef8373a.txt", 3),
    "howto": (None, 6),
}
SCRIPTS = sorted(p for f in FOLDERS for p in (ROOT / "examples" / f).glob("[0-9][0-9]_*.py"))
# pages whose subject is numbers, text and formulas only (no picture)
NO_FIGURE = {
    "lecture_001/05_lagrange_vs_newton_euler.py",
    "lecture_002/03_euler_lagrange.py",
    "lecture_003/07_two_link_dynamics.py",
    "howto/01_load_your_robot.py",
    "howto/05_generate_code.py",
}
RUNNER = (
    "import runpy, sys, matplotlib; matplotlib.use('Agg'); "
    "runpy.run_path(sys.argv[1], run_name='__main__'); "
    "import matplotlib.pyplot as plt; print('FIGURES', len(plt.get_fignums()))"
)


def _id(path):
    return f"{path.parent.name}/{path.name}"


@pytest.mark.parametrize("folder", sorted(FOLDERS))
def test_each_folder_holds_its_pages(folder):
    """Guards against a glob that matches nothing (or a page that went missing)."""
    found = [p for p in SCRIPTS if p.parent.name == folder]
    assert len(found) == FOLDERS[folder][1], found


@pytest.mark.parametrize("script", SCRIPTS, ids=_id)
def test_docstring_names_the_lecture_section(script):
    """A reST title underlined with '=', then the lecture file and the section followed."""
    doc = ast.get_docstring(ast.parse(script.read_text(encoding="utf-8")))
    assert doc, f"{script.name} has no module docstring"
    lines = doc.splitlines()
    assert set(lines[1]) == {"="} and len(lines[1]) >= len(lines[0]), lines[:2]
    lecture = FOLDERS[script.parent.name][0]
    if lecture is None:  # a how-to page names the lecture it draws on
        assert "lecture" in doc and "seeds/00" in doc, doc[:300]
    else:
        assert lecture in doc and "section" in doc, doc[:300]


@pytest.mark.parametrize("script", SCRIPTS, ids=_id)
def test_text_cells_are_valid_rest(script):
    """Every text cell parses as reST without a warning (a bare ``|x|`` is a substitution
    reference, an error on the built page); Sphinx's roles are stubbed as literals."""
    parser = pytest.importorskip("sphinx_gallery.py_source_parser")
    core = pytest.importorskip("docutils.core")
    from docutils import nodes
    from docutils.parsers.rst import roles

    def literal(name, rawtext, text, lineno, inliner, options=None, content=None):
        return [nodes.literal(rawtext, text)], []

    for role in ("func", "class", "mod", "meth", "data", "attr", "doc", "ref", "math"):
        roles.register_local_role(role, literal)
    for block in parser.split_code_and_text_blocks(str(script))[1]:
        if block.type != "text":
            continue
        stream = io.StringIO()
        core.publish_doctree(
            block.content, settings_overrides={"warning_stream": stream, "report_level": 2}
        )
        assert stream.getvalue() == "", f"{_id(script)}, line {block.lineno}: {stream.getvalue()}"


@pytest.mark.parametrize("script", SCRIPTS, ids=_id)
def test_page_runs(script, tmp_path):
    """The script exits 0 (its asserts hold) within 120 s, draws its figures and writes
    nothing into its working directory."""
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
    if _id(script) in NO_FIGURE:
        assert figures == 0, figures
    else:
        assert figures >= 1, f"{_id(script)} drew no figure"
    assert not list(tmp_path.iterdir()), "the script wrote files into its working directory"
