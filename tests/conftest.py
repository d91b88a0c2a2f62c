"""Shared fixtures: where the oracle robot descriptions live, random states."""

from __future__ import annotations

import os
import pathlib
import sysconfig

import numpy as np
import pytest

# pytest --doctest-modules (pyproject) imports every .py under testpaths: the fuzz
# driver imports atheris, which only the fuzz step needs (and only Linux has), and holds no
# doctests. `python tests/fuzz/run.py` is how it runs.
collect_ignore = ["fuzz/run.py"]

# Under NUMBA_DISABLE_JIT=1 kernels run as plain Python: tests shrink their batches.
JIT_DISABLED = os.environ.get("NUMBA_DISABLE_JIT", "0") == "1"
BATCH = 7 if JIT_DISABLED else 128


def robot_data_root() -> pathlib.Path | None:
    """``example-robot-data``'s robots folder (a data-only cmeel package), or None."""
    for key in ("purelib", "platlib", "data"):
        base = pathlib.Path(sysconfig.get_paths()[key])
        for cand in (
            base / "cmeel.prefix/share/example-robot-data/robots",
            base / "share/example-robot-data/robots",
        ):
            if cand.is_dir():
                return cand
    return None


EXAMPLE_URDFS = {
    "panda": "panda_description/urdf/panda.urdf",
    "ur5": "ur_description/urdf/ur5_robot.urdf",
    "kinova": "kinova_description/robots/kinova.urdf",
    "double_pendulum": "double_pendulum_description/urdf/double_pendulum.urdf",
}


@pytest.fixture(scope="session")
def example_urdf():
    """Function name -> path of an example-robot-data URDF (skips if not installed)."""
    root = robot_data_root()
    if root is None:
        pytest.skip("example-robot-data is not installed")

    def path(name: str) -> pathlib.Path:
        p = root / EXAMPLE_URDFS[name]
        if not p.is_file():
            pytest.skip(f"{p} is missing from example-robot-data")
        return p

    return path


@pytest.fixture
def rng():
    """A seeded generator: failures reproduce."""
    return np.random.default_rng(20261212)
