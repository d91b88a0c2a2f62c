"""robodyn.describe: the model in text, as ``robodyn info`` prints it."""

import numpy as np
import pytest

import robodyn as rd
from robodyn import cli


def test_describe_is_what_robodyn_info_prints(capsys):
    assert cli.main(["info", "puma560", "--q", "0,0.5,0,0,0,0"]) == 0
    printed = capsys.readouterr().out.rstrip("\n")
    puma = rd.models.load("puma560")
    assert rd.describe(puma, [0, 0.5, 0, 0, 0, 0]) == printed


def test_describe_lists_joints_bodies_frames_and_the_tool_pose():
    arm = rd.models.load("planar_2r")
    text = rd.describe(arm, [0.0, np.pi / 2])
    assert text.startswith("planar_2r: 2 joints")
    for name in (*arm.joint_names, *arm.frame_names):
        assert name in text
    tool = rd.frame_pose(arm, np.array([0.0, np.pi / 2]), "tool")[:3, 3]
    assert np.array2string(tool, precision=5, suppress_small=True) in text
    assert f"total mass {arm.mass.sum():.4g} kg" in text


def test_describe_of_a_closed_chain_names_its_loops_and_defaults_to_q0():
    fourbar = rd.models.load("fourbar")
    text = rd.describe(fourbar)
    assert "closed chain: actuated ['crank']" in text
    assert np.array2string(np.asarray(fourbar.q0), precision=4, separator=", ") in text


@pytest.mark.parametrize(
    "q, match",
    [([1.0, 2.0, 3.0], r"q must have shape \(2,\)"), (np.zeros((3, 2)), "one state"),
     ([np.nan, 0.0], "non-finite")],
)  # fmt: skip
def test_describe_refuses_a_bad_q(q, match):
    with pytest.raises(ValueError, match=match):
        rd.describe(rd.models.load("planar_2r"), q)


def test_describe_refuses_what_is_not_a_model():
    with pytest.raises(ValueError, match="model must be a robodyn.Model"):
        rd.describe("puma560")
