"""``robodyn report ... --out DIR`` writes report.json equal to ``torque_report(...).to_dict()``
for the same inputs (the CLI run in-process through ``robodyn.cli.main``)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import robodyn
from robodyn import cli
from robodyn.motion import cartesian

G0 = 9.80665  # standard gravity, m/s² (the CLI's "g" unit)


def _api_dict(model, payload, **path):
    """The same report through the Python API, as JSON would give it back."""
    traj = cartesian.ellipse(model, **path)
    report = robodyn.torque_report(model, traj, payload=payload)
    return json.loads(json.dumps(report.to_dict()))


def test_main_job_report_json_equals_to_dict(tmp_path, capsys):
    """The README's main job: ``robodyn report puma560 --trajectory ellipse --accel 15g
    --payload 1kg``."""
    out = tmp_path / "report"
    argv = ["report", "puma560", "--trajectory", "ellipse", "--accel", "15g"]
    assert cli.main([*argv, "--payload", "1kg", "--out", str(out)]) == 0
    assert "joint6" in capsys.readouterr().out
    written = json.loads((out / "report.json").read_text())
    puma = robodyn.models.load("puma560")
    payload = robodyn.Payload(1.0, frame="tool")
    expected = _api_dict(puma, payload, frame="tool", peak_acceleration=15 * G0)
    assert written == expected  # exact: JSON round-trips float64
    assert written["model"] == "puma560+payload" and written["samples"] > 100
    # to_dict holds the per-joint summary the table prints, one entry per joint.
    assert all(len(written[k]) == puma.n for k in robodyn.TorqueReport.SUMMARY)
    assert np.all(np.array(written["peak_torque"]) > 0)


def test_urdf_report_json_equals_to_dict(tmp_path, capsys, example_urdf):
    """A URDF robot: the default frame is its tip link (UR5: ``tool0``); no payload; a
    period instead of an acceleration; the URDF's limits give the utilisations."""
    path = example_urdf("ur5")
    out = tmp_path / "ur5"
    argv = ["report", str(path), "--period", "2s", "--rate", "200", "--out", str(out)]
    assert cli.main(argv) == 0
    capsys.readouterr()
    written = json.loads((out / "report.json").read_text())
    model = robodyn.load_urdf(str(path))
    expected = _api_dict(model, None, frame="tool0", period=2.0, rate=200.0)
    assert written == expected
    assert None not in written["speed_utilisation"]  # the URDF states velocity limits


@pytest.mark.parametrize("bad", [["--accel", "15g", "--period", "2s"], ["--payload", "1 stone"]])
def test_bad_arguments_write_no_report(tmp_path, capsys, bad):
    """A refused request fails (non-zero status, a message on stderr) and writes nothing."""
    out = tmp_path / "none"
    assert cli.main(["report", "planar_2r", *bad, "--out", str(out)]) != 0
    assert "error" in capsys.readouterr().err.lower()
    assert not (out / "report.json").exists()
