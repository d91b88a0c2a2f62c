"""DH tables, standard and modified: conventions, offsets, inertial frames, errors."""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from conftest import BATCH
from robodyn import DHLink, ModelError
from robodyn.spatial import rot_x, rot_z, transform


def _std(theta, d, a, alpha):
    return transform(rot_z(theta), (0, 0, d)) @ transform(rot_x(alpha), (a, 0, 0))


def _mod(alpha, a, theta, d):
    return transform(rot_x(alpha), (a, 0, 0)) @ transform(rot_z(theta), (0, 0, d))


# An arbitrary 5-joint arm with a prismatic joint and offsets, as a standard table:
# (a, alpha, d, theta_const, kind, offset)
ARM = [
    (0.1, np.pi / 2, 0.4, 0.0, "revolute", 0.3),
    (0.5, 0.0, 0.05, 0.0, "revolute", -0.2),
    (0.05, -np.pi / 2, 0.0, 0.4, "prismatic", 0.25),
    (0.0, np.pi / 2, 0.3, 0.0, "revolute", 0.0),
    (0.02, 0.0, 0.1, 0.0, "revolute", 1.0),
]


def _rows_standard():
    return [
        DHLink(a=a, alpha=al, d=(0.0 if k == "prismatic" else d), theta=th, kind=k, offset=o)
        for a, al, d, th, k, o in ARM
    ]


def _rows_modified():
    """The same arm in the modified convention: row i holds (a_{i-1}, α_{i-1}, θ_i, d_i)."""
    rows, prev = [], (0.0, 0.0)
    for a, al, d, th, k, o in ARM:
        rows.append(
            DHLink(
                a=prev[0],
                alpha=prev[1],
                d=(0.0 if k == "prismatic" else d),
                theta=th,
                kind=k,
                offset=o,
            )
        )
        prev = (a, al)
    return rows, prev


def _variables(q):
    theta, d = [], []
    for qi, (_, _, d0, th0, k, o) in zip(q, ARM, strict=True):
        theta.append(qi + o if k == "revolute" else th0)
        d.append(d0 if k == "revolute" else qi + o)
    return theta, d


def test_standard_table_matches_hand_composition():
    base = transform(rot_z(0.7), (1.0, -2.0, 0.5))
    tool = transform(rot_x(0.1), (0, 0, 0.12))
    m = robodyn.from_dh(_rows_standard(), "standard", base=base, tool=tool)
    rng = np.random.default_rng(1)
    for q in rng.uniform(-2, 2, size=(20, 5)):
        theta, d = _variables(q)
        t = base.copy()
        for i, (a, al, *_rest) in enumerate(ARM):
            t = t @ _std(theta[i], d[i], a, al)
            np.testing.assert_allclose(robodyn.frame_pose(m, q, f"link{i + 1}"), t, atol=1e-13)
        np.testing.assert_allclose(robodyn.frame_pose(m, q, "tool"), t @ tool, atol=1e-13)
    np.testing.assert_array_equal(robodyn.frame_pose(m, np.zeros(5), "base"), base)


def test_modified_table_matches_hand_composition():
    rows, _ = _rows_modified()
    m = robodyn.from_dh(rows, "modified")
    q = np.array([0.3, -1.0, 0.2, 2.0, -0.4])
    theta, d = _variables(q)
    t = np.eye(4)
    for i, r in enumerate(rows):
        t = t @ _mod(r.alpha, r.a, theta[i], d[i])
        np.testing.assert_allclose(robodyn.frame_pose(m, q, f"link{i + 1}"), t, atol=1e-13)
        # In the modified convention the body frame is the DH link frame.
        np.testing.assert_allclose(robodyn.forward_kinematics(m, q)[i], t, atol=1e-13)


def test_standard_and_modified_descriptions_give_the_same_tool_pose():
    std = robodyn.from_dh(_rows_standard(), "standard")
    rows, (a_last, al_last) = _rows_modified()
    mod = robodyn.from_dh(rows, "modified", tool=_mod(al_last, a_last, 0.0, 0.0))
    q = np.random.default_rng(2).uniform(-3, 3, size=(max(BATCH, 100), 5))
    np.testing.assert_allclose(
        robodyn.frame_pose(std, q, "tool"), robodyn.frame_pose(mod, q, "tool"), rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(
        robodyn.jacobian(std, q, "tool"), robodyn.jacobian(mod, q, "tool"), rtol=0, atol=1e-12
    )


def test_inertial_parameters_are_in_the_dh_link_frame():
    """A body's CoM given in DH frame i lands at frame_i @ com in the world."""
    com = np.array([-0.2, 0.01, 0.03])
    inertia = np.array([[0.02, 0.001, 0.0], [0.001, 0.03, 0.002], [0.0, 0.002, 0.025]])
    rows = _rows_standard()
    rows[1] = DHLink(a=0.5, d=0.05, offset=-0.2, mass=3.0, com=com, inertia=inertia)
    m = robodyn.from_dh(rows, "standard")
    q = np.array([0.4, 1.1, 0.1, -0.3, 0.0])
    t_link = robodyn.frame_pose(m, q, "link2")
    t_body = robodyn.forward_kinematics(m, q)[1]
    np.testing.assert_allclose(
        t_body[:3, :3] @ m.com[1] + t_body[:3, 3], t_link[:3, :3] @ com + t_link[:3, 3], atol=1e-14
    )
    np.testing.assert_allclose(
        t_body[:3, :3] @ m.inertia[1] @ t_body[:3, :3].T,
        t_link[:3, :3] @ inertia @ t_link[:3, :3].T,
        atol=1e-15,
    )


def test_modified_tree():
    """Khalil-Kleinfinger trees: two branches on the first link."""
    rows = [
        DHLink(d=0.3),
        DHLink(a=0.4, parent=0),
        DHLink(a=0.4, alpha=np.pi, parent=0),
        DHLink(a=0.2, parent=2),
    ]
    m = robodyn.from_dh(rows, "modified")
    np.testing.assert_array_equal(m.parent, [-1, 0, 0, 2])
    q = np.array([0.5, 0.2, -0.3, 0.7])
    expect = _mod(0, 0, q[0], 0.3) @ _mod(np.pi, 0.4, q[2], 0) @ _mod(0, 0.2, q[3], 0)
    np.testing.assert_allclose(robodyn.frame_pose(m, q, "link4"), expect, atol=1e-13)


def test_rows_as_mappings_and_names():
    m = robodyn.from_dh(
        [
            {"a": 1.0, "name": "upper", "joint_name": "shoulder"},
            {"a": 0.5, "kind": "prismatic", "q_min": 0.0, "q_max": 0.3},
        ]
    )
    assert m.joint_names == ("shoulder", "joint2")
    assert m.frame_names == ("base", "upper", "link2", "tool")
    np.testing.assert_array_equal(m.q_max, [np.inf, 0.3])


@pytest.mark.parametrize(
    ("rows", "convention", "message"),
    [
        ([DHLink(theta=0.5)], "standard", "theta is the joint variable.*offset=0.5"),
        ([DHLink(kind="prismatic", d=0.5)], "standard", "d is the joint variable"),
        ([DHLink(kind="spherical")], "standard", "kind must be"),
        ([DHLink(a=np.nan)], "standard", "must be finite"),
        ([DHLink(), DHLink(parent=None)], "standard", "chains only"),
        ([DHLink(), DHLink(parent=5)], "modified", "parent 5 must be an earlier row"),
        ([{"length": 1.0}], "standard", "unknown keys"),
        ([DHLink()], "craig", "convention must be"),
        ([], "standard", "at least one row"),
        ([DHLink(mass=-1.0)], "standard", "mass must be >= 0"),
    ],
)
def test_bad_tables_raise_model_error(rows, convention, message):
    with pytest.raises(ModelError, match=message):
        robodyn.from_dh(rows, convention)


def test_load_dh_json_file(tmp_path):
    import json

    path = tmp_path / "arm.json"
    path.write_text(
        json.dumps(
            {
                "name": "two_link",
                "convention": "standard",
                "gravity": [0, -9.81, 0],
                "links": [
                    {
                        "a": 0.5,
                        "mass": 2.0,
                        "com": [-0.25, 0, 0],
                        "inertia": [[0.001, 0, 0], [0, 0.04, 0], [0, 0, 0.04]],
                        "actuator": {"gear_ratio": 50, "rotor_inertia": 1e-5, "viscous": 0.1},
                    },
                    {"a": 0.3, "q_min": -2, "q_max": 2},
                ],
            }
        )
    )
    m = robodyn.io.dh.load_dh(path)
    ref = robodyn.from_dh([DHLink(a=0.5), DHLink(a=0.3)])
    q = np.array([0.3, -0.7])
    np.testing.assert_allclose(
        robodyn.frame_pose(m, q, "tool"), robodyn.frame_pose(ref, q, "tool"), atol=1e-15
    )
    assert m.name == "two_link" and m.gear_ratio[0] == 50 and m.q_max[1] == 2
    np.testing.assert_array_equal(m.gravity, [0, -9.81, 0])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("{not json", "not valid JSON"),
        ('{"links": 3}', "expected an object with a 'links' list"),
        ('{"links": [], "colour": 1}', "unknown keys"),
        ('{"links": [{"a": 1, "actuator": {"ratio": 2}}]}', r"links\[0\].actuator"),
        ('{"links": [{"a": "__import__(\'os\')"}]}', "arm.json"),
    ],
)
def test_load_dh_errors_name_the_file(tmp_path, text, message):
    path = tmp_path / "arm.json"
    path.write_text(text)
    with pytest.raises(ModelError, match=message):
        robodyn.io.dh.load_dh(path)


# Issue 11, items 2 and 6: a DH table gets the same checks as a URDF, and its errors
# name the row and the field (a DH table is a description: ModelError).
@pytest.mark.parametrize(
    ("row", "message"),
    [
        (dict(a="x"), r"DH row 1 \(link2\): a must be a real number, got 'x'"),
        (dict(inertia="abc"), r"DH row 1 \(link2\): inertia must be real numbers of shape"),
        (dict(inertia=[[1, 0], [0, 1]]), r"DH row 1.*inertia must be real numbers of shape"),
        (dict(com=[0, 0]), r"DH row 1.*com must be real numbers of shape \(3,\)"),
        (dict(mass="1"), r"DH row 1.*mass must be a real number"),
        (dict(alpha=1j), r"DH row 1.*alpha must be a real number"),
        (dict(d=True), r"DH row 1.*d must be a real number, got True"),
        (dict(kind=3), r"DH row 1.*kind must be"),
        (dict(parent=True), r"DH row 1.*parent must be a row index"),
        (dict(actuator="motor"), r"DH row 1.*actuator must be an Actuator"),
        (dict(velocity_limit=-1.0), r"joint 'joint2': velocity_limit must be >= 0"),
        (dict(effort_limit=-2.0), r"joint 'joint2': effort_limit must be >= 0"),
        (dict(a=1e308), r"DH row 1.*a \(m\) 1e\+308 is out of the accepted range"),
        (dict(d=-1e200), r"DH row 1.*d \(m\) 1e\+200 is out of the accepted range"),
        (dict(mass=1e308), r"joint 'joint2'.*mass \(kg\) 1e\+308 is out of the accepted range"),
        (
            dict(actuator=robodyn.Actuator(coulomb_pos=1e308)),
            r"joint 'joint2'.*coulomb_pos 1e\+308 is out of the accepted range",
        ),
    ],
)
def test_bad_row_fields_name_row_and_field(row, message):
    rows = [DHLink(a=0.3, mass=1.0), DHLink(**{"a": 0.2, "mass": 1.0, **row})]
    with pytest.raises(ModelError, match=message):
        robodyn.from_dh(rows)


def test_bad_base_and_tool_are_model_errors():
    with pytest.raises(ModelError, match="base"):
        robodyn.from_dh([DHLink(a=1.0, mass=1.0)], base="abc")
    with pytest.raises(ModelError, match="tool"):
        robodyn.from_dh([DHLink(a=1.0, mass=1.0)], tool=np.eye(3))
