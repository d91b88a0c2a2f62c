"""The pinned minimums CI installs (.ci/minimum-versions.txt) are pyproject's bounds.

Each runtime dependency and each test-extra dependency declared ``name>=X`` must be
pinned ``name==X`` in the constraints file, or listed there as left out with a reason;
and nothing else may be pinned. So the second CI run proves exactly what is declared.
"""

from __future__ import annotations

import pathlib
import re

import pytest

tomllib = pytest.importorskip("tomllib")  # Python >= 3.11

ROOT = pathlib.Path(__file__).resolve().parent.parent
REQ = re.compile(r"^\s*([A-Za-z0-9_.-]+)\s*>=\s*([0-9][0-9.]*)\s*(;.*)?$")


def declared() -> dict[str, str]:
    """name -> lower bound of [project.dependencies] and the ``test`` extra."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    out = {}
    for spec in project["dependencies"] + project["optional-dependencies"]["test"]:
        m = REQ.match(spec)
        assert m, f"pyproject.toml: {spec!r} is not of the form 'name>=version'"
        out[m.group(1).lower()] = m.group(2)
    return out


def pinned() -> tuple[dict[str, str], set[str]]:
    """(name -> pinned version, names left out) of .ci/minimum-versions.txt."""
    pins, left_out = {}, set()
    for line in (ROOT / ".ci" / "minimum-versions.txt").read_text().splitlines():
        if line.startswith("# left-out:"):
            name, _, reason = line[len("# left-out:") :].partition(":")
            assert reason.strip(), f"left-out {name.strip()!r} needs a reason"
            left_out.add(name.strip().lower())
        elif line.strip() and not line.startswith("#"):
            name, _, version = line.partition("==")
            pins[name.strip().lower()] = version.strip()
    return pins, left_out


def _same(a: str, b: str) -> bool:
    """Versions equal up to trailing zeros (``6`` is ``6.0``)."""
    x, y = ([int(p) for p in v.split(".")] for v in (a, b))
    width = max(len(x), len(y))
    return x + [0] * (width - len(x)) == y + [0] * (width - len(y))


def test_minimum_versions_agree_with_pyproject():
    """Every declared bound is pinned exactly or left out with a reason, nothing else."""
    bounds, (pins, left_out) = declared(), pinned()
    assert set(bounds) == set(pins) | left_out, "pyproject and the constraints list differ"
    assert not set(pins) & left_out
    for name, version in pins.items():
        assert _same(version, bounds[name]), f"{name}: pinned {version}, declared >={bounds[name]}"


def test_same_handles_trailing_zeros():
    """The comparison is not a string compare: 6 == 6.0, 1.24 != 1.24.1."""
    assert _same("6", "6.0") and _same("1.24.0", "1.24")
    assert not _same("1.24.1", "1.24") and not _same("1.1", "1.10")
