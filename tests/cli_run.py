"""Run the robodyn command in a subprocess, as a user's shell would (shared by the CLI tests)."""

from __future__ import annotations

import subprocess
import sys


def run_cli(*args, cwd=None) -> subprocess.CompletedProcess:
    """``python -m robodyn.cli ARGS``: exit status, stdout and stderr as text."""
    return subprocess.run(
        [sys.executable, "-m", "robodyn.cli", *args],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
        cwd=cwd,
    )
