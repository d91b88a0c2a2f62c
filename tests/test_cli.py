"""The ``robodyn`` command line: info on a built-in robot and on a URDF, errors."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import numpy as np
import pytest

import robodyn
from cli_run import run_cli
from robodyn import cli


def test_info_prints_joints_parameters_and_the_tool_pose(capsys):
    assert cli.main(["info", "puma560", "--q", "0.1,0.2,-0.3,0.4,0.5,0.6"]) == 0
    out = capsys.readouterr().out
    puma = robodyn.models.load("puma560")
    for name in puma.joint_names:
        assert name in out
    assert f"total mass {puma.mass.sum():.4g} kg" in out
    q = np.array([0.1, 0.2, -0.3, 0.4, 0.5, 0.6])
    expected = robodyn.frame_pose(puma, q, "tool")[:3, 3]
    line = next(ln for ln in out.splitlines() if ln.strip().startswith("tool: position"))
    printed = np.array([float(v) for v in re.findall(r"-?\d+\.?\d*(?:e-?\d+)?", line)])
    np.testing.assert_allclose(printed, expected, rtol=0, atol=1e-5)


def test_models_names_every_built_in_and_list_is_gone(capsys):
    # issue 12: `list` and `models` were the same command; `models` stays.
    assert cli.main(["models"]) == 0
    assert capsys.readouterr().out.split() == robodyn.models.names()
    assert cli.main(["list"]) == 2
    assert "invalid choice: 'list'" in capsys.readouterr().err


def test_info_on_a_urdf_file(tmp_path, capsys):
    urdf = tmp_path / "pendulum.urdf"
    urdf.write_text(
        """<robot name="pendulum">
          <link name="base"/>
          <link name="arm"><inertial><mass value="2"/><origin xyz="0 0 -0.5"/>
            <inertia ixx="0.1" iyy="0.1" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
          <joint name="hinge" type="revolute"><parent link="base"/><child link="arm"/>
            <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
        </robot>"""
    )
    assert cli.main(["info", str(urdf)]) == 0
    out = capsys.readouterr().out
    assert "pendulum: 1 joints" in out and "hinge" in out and "total mass 2 kg" in out


def test_errors_exit_2_with_a_message(tmp_path, capsys):
    assert cli.main(["info", "no_such_robot"]) == 2
    assert "no_such_robot" in capsys.readouterr().err
    assert cli.main(["info", "puma560", "--q", "1,2"]) == 2
    assert "--q needs 6 values" in capsys.readouterr().err
    assert cli.main(["info", "puma560", "--q", "__import__('os')"]) == 2
    assert "--q must be numbers separated by commas" in capsys.readouterr().err
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'>")
    assert cli.main(["info", str(bad)]) == 2
    assert "bad.urdf" in capsys.readouterr().err


def test_console_script_entry_point_runs():
    result = subprocess.run(
        [sys.executable, "-m", "robodyn.cli", "info", "one_dof_arm"],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert "one_dof_arm" in result.stdout


def test_report_writes_every_file(tmp_path):
    out = tmp_path / "report"
    result = run_cli(
        "report",
        "puma560",
        "--trajectory",
        "ellipse",
        "--accel",
        "15g",
        "--payload",
        "1kg",
        "--axes",
        "0.08,0.04",
        "--rate",
        "500",
        "--out",
        str(out),
    )
    assert result.returncode == 0, result.stderr
    assert "joint6" in result.stdout and "Γrms" in result.stdout
    names = sorted(p.name for p in out.iterdir())
    assert names == [
        "motor_torques.png",
        "path.png",
        "report.csv",
        "report.json",
        "torque_terms.png",
    ]
    data = json.loads((out / "report.json").read_text())
    assert data["model"] == "puma560+payload" and len(data["rms_torque"]) == 6
    rows = (out / "report.csv").read_text().splitlines()
    assert rows[0].startswith("time_s,q_joint1") and len(rows) > 30
    for png in ("motor_torques.png", "path.png", "torque_terms.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("report", "no_such_robot"), "unknown built-in robot 'no_such_robot'"),
        (("report", "BAD_URDF"), "malformed XML"),
        (
            ("report", "puma560", "--center", "3,0,0.5", "--axes", "0.1,0.05", "--period", "1s"),
            "the ellipse is not reachable",
        ),
        (("report", "puma560", "--accel", "15 gg"), "--accel must be a number with a unit"),
        (("report", "puma560", "--payload", "1 stone"), "--payload must be a number"),
    ],
)
def test_report_errors_are_one_line_and_write_nothing(tmp_path, args, message):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'>")
    out = tmp_path / "out"
    args = tuple(str(bad) if a == "BAD_URDF" else a for a in args)
    result = run_cli(*args, "--out", str(out))
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("robodyn: error:"), result.stderr
    assert message in lines[0]
    assert not out.exists()  # not even an empty folder


def test_models_and_help():
    result = run_cli("models")
    assert result.returncode == 0 and "puma560" in result.stdout.split()
    for cmd in ((), ("report",), ("info",), ("models",)):
        r = run_cli(*cmd, "--help")
        assert r.returncode == 0 and "usage: robodyn" in r.stdout


def test_report_on_a_urdf_uses_its_tip_link(example_urdf, capsys):
    code = cli.main(
        ["report", str(example_urdf("ur5")), "--accel", "2g", "--payload", "500g", "--rate", "200"]
    )
    out = capsys.readouterr()
    assert code == 0, out.err
    assert "ur5+payload" in out.out and "shoulder_lift_joint" in out.out
    assert "%" in out.out  # the UR5 URDF has effort and velocity limits: utilisation shown
