"""The documentation site's configuration, checked without building it (fast).

The build itself (``make -C docs html``, warnings as errors) runs in CI (.ci/run). Here:
every public name has a docstring (the check docs/conf.py also runs at build time),
every tutorial or how-to script opens with a reST title docstring (sphinx-gallery
needs one), each gallery folder has its header, and the index's toctrees list the
galleries, the how-to pages, the topics and the API reference.
"""

from __future__ import annotations

import ast
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
GALLERIES = ["lecture_001", "lecture_002", "lecture_003", "lecture_004", "howto"]
sys.path.insert(0, str(DOCS / "_ext"))

import google_sections  # noqa: E402  (docs/_ext)
import public_names  # noqa: E402  (docs/_ext)


def test_every_public_name_has_a_docstring():
    """Each module and name of a public ``__all__`` has a docstring of its own."""
    assert public_names.undocumented() == []


def test_the_check_finds_a_missing_docstring(monkeypatch):
    """The check can fail: a public function without a docstring is reported by name."""
    import robodyn.kinematics as kin

    monkeypatch.setattr(kin.jacobian, "__doc__", None)
    assert "robodyn.kinematics.jacobian" in public_names.undocumented()


def test_public_modules_cover_the_subpackages():
    """The API reference has a page for each capability the brief names."""
    modules = set(public_names.public_modules())
    wanted = {"robodyn", "robodyn.dynamics", "robodyn.kinematics", "robodyn.simulation"}
    wanted |= {"robodyn.simulation.control", "robodyn.closed", "robodyn.parallel"}
    wanted |= {"robodyn.sizing", "robodyn.identification", "robodyn.symbolic"}
    wanted |= {"robodyn.io.urdf", "robodyn.io.dh", "robodyn.models", "robodyn.report"}
    assert wanted <= modules


def _scripts():
    return sorted((ROOT / "examples").glob("*/*.py"))


@pytest.mark.parametrize("script", _scripts(), ids=lambda p: f"{p.parent.name}/{p.name}")
def test_example_starts_with_a_rest_title(script):
    """A script's module docstring opens with a title underlined by ``=`` (reST)."""
    doc = ast.get_docstring(ast.parse(script.read_text()), clean=False)
    assert doc, f"{script}: no module docstring"
    lines = doc.strip("\n").splitlines()
    assert len(lines) >= 2 and lines[1].strip() and set(lines[1].strip()) == {"="}, script
    assert len(lines[1].strip()) >= len(lines[0].strip()), f"{script}: underline too short"


@pytest.mark.parametrize("gallery", GALLERIES)
def test_gallery_has_its_header_and_is_configured(gallery):
    """Each examples/ folder has its GALLERY_HEADER.rst and a place in conf.py."""
    assert (ROOT / "examples" / gallery / "GALLERY_HEADER.rst").is_file()
    conf = (DOCS / "conf.py").read_text()
    assert f'"{gallery}"' in conf or f"/{gallery}" in conf


def test_index_toctree_lists_the_galleries():
    """The index's toctrees hold the tutorials, how-to, API reference and the topics
    glob; the tutorials page lists each lecture's gallery."""
    index = (DOCS / "index.md").read_text()
    for page in ("lectures/index", "howto/index", "api/index"):
        assert f"\n{page}\n" in index, page
    assert ":glob:" in index and ":caption: Topics" in index
    lectures = (DOCS / "lectures" / "index.md").read_text()
    for gallery in GALLERIES[:4]:
        assert f"../tutorials/{gallery}/index" in lectures, gallery


def test_sections_are_normalised_for_napoleon():
    """Wrapped Raises lines join their entry, and a shape leaves the type position."""
    lines = [
        "Args:",
        "    q (n,): joint positions (rad).",
        "    model (Model): the robot.",
        "Raises:",
        "    ValueError: a bad argument, or a controller whose",
        "    ``torque`` returned something else.",
        "    |q| large.",
    ]
    out = google_sections.normalise(lines)
    assert out[1] == "    q: (n,) joint positions (rad)."
    assert out[2] == "    model (Model): the robot."
    assert out[5] == "        ``torque`` returned something else."
    assert google_sections.escape_bars("max |a − b| and ``|q|``") == "max \\|a − b\\| and ``|q|``"


def test_the_build_is_set_to_fail_on_what_issue_18_names():
    """The build fails on a warning (-W: a broken robodyn cross-reference with -n, a
    public name without a docstring from the builder-inited check) and on a failing
    script (abort_on_example_error), both in docs/Makefile and in CI's call of it."""
    makefile = (DOCS / "Makefile").read_text()
    opts = next(line for line in makefile.splitlines() if line.startswith("SPHINXOPTS"))
    assert {"-W", "-n", "--keep-going"} <= set(opts.split())
    ci = (ROOT / ".ci" / "run").read_text()
    call = next(line for line in ci.splitlines() if line.startswith("make -C docs"))
    assert "SPHINXOPTS" not in call or {"-W", "-n"} <= set(call.replace('"', " ").split())
    conf = (DOCS / "conf.py").read_text()
    assert '"abort_on_example_error": True' in conf
    assert "nitpicky = True" in conf
    assert 'app.connect("builder-inited", _check_docstrings)' in conf
