"""URDF loading: malformed and unsafe files, fixed-joint merging, inertial frames, limits,
friction, mimic, frames, and the example-robot-data robots against Pinocchio's reading.
"""

from __future__ import annotations

import time
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import robodyn
from robodyn import ModelError
from robodyn.inertia import InertiaWarning

INERTIA = '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025"/>'


def _link(name, mass=1.0, inertia=INERTIA, origin=""):
    return (
        f'<link name="{name}"><inertial>{origin}<mass value="{mass}"/>{inertia}</inertial></link>'
    )


def _joint(name, parent, child, jtype="revolute", body=""):
    return (
        f'<joint name="{name}" type="{jtype}"><parent link="{parent}"/>'
        f'<child link="{child}"/>{body}</joint>'
    )


def _diag(ixx, iyy, izz):
    return f'<inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/>'


def _robot(*parts, name="t"):
    return f'<?xml version="1.0"?>\n<robot name="{name}">\n' + "\n".join(parts) + "\n</robot>\n"


def _chain(joint_body="", jtype="revolute"):
    """base --j1--> arm: the smallest loadable robot, with ``joint_body`` inside <joint>."""
    return _robot(
        '<link name="base"/>', _link("arm"), _joint("j1", "base", "arm", jtype, joint_body)
    )


def _rot(r, p, y):
    """URDF rpy as an independent rotation: extrinsic x, y, z (= Rz(y) Ry(p) Rx(r))."""
    return Rotation.from_euler("xyz", [r, p, y]).as_matrix()


# --- malformed descriptions: each names the element at fault ----------------------


def test_missing_parent_link():
    xml = _robot('<link name="base"/>', _link("arm"), _joint("j1", "ghost", "arm"))
    with pytest.raises(ModelError, match=r"<string>: joint 'j1' \(line 5\).*parent link 'ghost'"):
        robodyn.load_urdf(xml)


def test_missing_child_link():
    xml = _robot('<link name="base"/>', _joint("j1", "base", "nowhere"))
    with pytest.raises(ModelError, match=r"joint 'j1'.*child link 'nowhere' does not exist"):
        robodyn.load_urdf(xml)


def test_cycle_detached_from_root():
    # base is the only root; a and b are each other's parent.
    xml = _robot(
        '<link name="base"/>',
        _link("a"),
        _link("b"),
        _joint("ab", "a", "b"),
        _joint("ba", "b", "a"),
    )
    with pytest.raises(ModelError, match=r"joints \[.*'ab'.*\] form a cycle through links"):
        robodyn.load_urdf(xml)


def test_cycle_without_root():
    xml = _robot(_link("a"), _link("b"), _joint("ab", "a", "b"), _joint("ba", "b", "a"))
    with pytest.raises(ModelError, match="cycle"):
        robodyn.load_urdf(xml)


def test_joint_to_itself_is_a_cycle():
    xml = _robot(
        '<link name="base"/>', _link("a"), _joint("j", "base", "a"), _joint("aa", "a", "a")
    )
    with pytest.raises(ModelError, match=r"joint 'aa'.*itself"):
        robodyn.load_urdf(xml)


def test_link_with_two_parents():
    xml = _robot(
        '<link name="base"/>',
        _link("a"),
        _link("c"),
        _joint("j1", "base", "a"),
        _joint("j2", "a", "c"),
        _joint("j3", "base", "c"),
    )
    with pytest.raises(ModelError, match=r"link 'c' .*child of two joints, 'j2' and 'j3'"):
        robodyn.load_urdf(xml)


def test_two_roots():
    xml = _robot('<link name="base"/>', _link("arm"), _link("stray"), _joint("j1", "base", "arm"))
    with pytest.raises(ModelError, match=r"roots \['base', 'stray'\]"):
        robodyn.load_urdf(xml)


def test_negative_mass():
    xml = _robot('<link name="base"/>', _link("arm", mass=-1.0), _joint("j1", "base", "arm"))
    with pytest.raises(ModelError, match=r"link 'arm' \(line 4\): mass must be >= 0"):
        robodyn.load_urdf(xml)


def test_non_physical_inertia():
    bad = '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="-1"/>'
    xml = _robot('<link name="base"/>', _link("arm", inertia=bad), _joint("j1", "base", "arm"))
    with pytest.raises(ModelError, match=r"link 'arm'.*inertia is not physical"):
        robodyn.load_urdf(xml)


def test_triangle_inequality_violation():
    bad = '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3"/>'  # 3 > 1 + 1
    xml = _robot('<link name="base"/>', _link("arm", inertia=bad), _joint("j1", "base", "arm"))
    with pytest.raises(ModelError, match=r"link 'arm'.*triangle inequality"):
        robodyn.load_urdf(xml)


@pytest.mark.parametrize("jtype", ["floating", "planar", "hinge"])
def test_unsupported_joint_type(jtype):
    with pytest.raises(ModelError, match=rf"joint 'j1'.*joint type '{jtype}'"):
        robodyn.load_urdf(_chain(jtype=jtype))


@pytest.mark.parametrize(
    ("body", "pattern"),
    [
        ('<origin xyz="nan 0 0"/>', r"joint 'j1'.*<origin xyz='nan 0 0'>: non-finite"),
        ('<origin rpy="0 inf 0"/>', r"joint 'j1'.*<origin rpy='0 inf 0'>: non-finite"),
        ('<origin xyz="1e999 0 0"/>', r"joint 'j1'.*<origin xyz=.*not a finite number"),
        ('<axis xyz="0 NaN 1"/>', r"joint 'j1'.*<axis xyz='0 NaN 1'>: non-finite"),
        ('<limit lower="-1" upper="nan"/>', r"joint 'j1'.*<limit upper='nan'>: non-finite"),
        ('<dynamics damping="-inf"/>', r"joint 'j1'.*<dynamics damping='-inf'>: non-finite"),
        ('<origin xyz="1 2"/>', r"joint 'j1'.*<origin xyz='1 2'>: expected 3 number"),
        ('<origin xyz="1 2 x"/>', r"joint 'j1'.*'x' is not a number"),
    ],
)
def test_bad_numbers_in_joint(body, pattern):
    with pytest.raises(ModelError, match=pattern):
        robodyn.load_urdf(_chain(body))


def test_nan_in_inertial():
    xml = _robot(
        '<link name="base"/>',
        _link("arm", origin='<origin xyz="0 0 nan"/>'),
        _joint("j1", "base", "arm"),
    )
    with pytest.raises(ModelError, match=r"link 'arm'.*<origin xyz='0 0 nan'>: non-finite"):
        robodyn.load_urdf(xml)


def test_zero_axis():
    with pytest.raises(ModelError, match=r"joint 'j1'.*<axis xyz> .* must not be zero"):
        robodyn.load_urdf(_chain('<axis xyz="0 0 0"/>'))


def test_zero_axis_is_fine_on_a_fixed_joint():
    # Kinova's URDF gives its fixed joints axis="0 0 0": meaningless there, not an error.
    xml = _robot(
        '<link name="base"/>',
        _link("arm"),
        _link("tip"),
        _joint("j1", "base", "arm"),
        _joint("f", "arm", "tip", "fixed", '<axis xyz="0 0 0"/>'),
    )
    assert robodyn.load_urdf(xml).n == 1


def test_lower_above_upper():
    with pytest.raises(ModelError, match=r"joint 'j1'.*lower 1.0 is above upper -1.0"):
        robodyn.load_urdf(_chain('<limit lower="1" upper="-1"/>'))


def test_malformed_xml():
    xml = '<robot name="t">\n  <link name="base">\n</robot>\n'
    with pytest.raises(ModelError, match=r"<string>: line 3, column \d+: malformed XML"):
        robodyn.load_urdf(xml)


def test_malformed_xml_names_the_file(tmp_path):
    path = tmp_path / "broken.urdf"
    path.write_text('<robot name="t"><link name="a"></robot>')
    with pytest.raises(ModelError, match="broken.urdf: line 1") as err:
        robodyn.load_urdf(path)
    assert str(err.value).startswith(str(path))


def test_entity_expansion_bomb_is_rejected_fast():
    lines = ['<!ENTITY lol0 "lol">'] + [
        f'<!ENTITY lol{k} "{f"&lol{k - 1};" * 10}">' for k in range(1, 10)
    ]
    bomb = (
        '<?xml version="1.0"?>\n<!DOCTYPE robot [\n' + "\n".join(lines) + "\n]>\n"
        '<robot name="&lol9;"><link name="base"/></robot>\n'
    )
    start = time.perf_counter()
    with pytest.raises(ModelError, match="DTDs and entities .* are not allowed"):
        robodyn.load_urdf(bomb)
    assert time.perf_counter() - start < 1.0


def test_external_entity_is_rejected(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("do not read me")
    xml = (
        f'<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY xxe SYSTEM "{secret.as_uri()}">]>\n'
        '<robot name="&xxe;"><link name="base"/></robot>\n'
    )
    with pytest.raises(ModelError, match="DTDs and entities") as err:
        robodyn.load_urdf(xml)
    assert "do not read me" not in str(err.value)


def test_external_dtd_is_rejected():
    xml = '<?xml version="1.0"?>\n<!DOCTYPE robot SYSTEM "http://example.invalid/x.dtd">\n<robot/>'
    with pytest.raises(ModelError, match="line 2: DTDs and entities"):
        robodyn.load_urdf(xml)


def test_undefined_entity_is_malformed():
    with pytest.raises(ModelError, match="malformed XML"):
        robodyn.load_urdf('<robot name="&xxe;"><link name="base"/></robot>')


@pytest.mark.parametrize(
    ("xml", "pattern"),
    [
        ('<robt name="t"><link name="a"/></robt>', "root element must be <robot>"),
        ('<robot name="t"/>', "has no <link>"),
        (_robot('<link name="a"/>', '<link name="a"/>'), "duplicate link name 'a'"),
        (
            _robot(
                '<link name="a"/>',
                _link("b"),
                _link("c"),
                _joint("j", "a", "b"),
                _joint("j", "b", "c"),
            ),
            "duplicate joint name 'j'",
        ),
        (
            _robot('<link name="a"/>', '<link name="b"><inertial/></link>', _joint("j", "a", "b")),
            r"link 'b'.*<inertial> needs a <mass>",
        ),
        (
            _robot('<link name="a"/>', _link("b"), '<joint name="j"><parent link="a"/></joint>'),
            r"joint 'j'.*needs a 'type'",
        ),
        (
            _robot(
                '<link name="a"/>',
                _link("b"),
                '<joint name="j" type="fixed"><parent link="a"/></joint>',
            ),
            r"joint 'j'.*<joint> needs a <child>",
        ),
        (_chain('<mimic joint="nope"/>'), r"joint 'j1'.*<mimic joint='nope'>"),
        (_chain('<limit effort="-1"/>'), r"joint 'j1'.*effort must be >= 0"),
        (_chain('<dynamics friction="-0.1"/>'), r"joint 'j1'.*friction must be >= 0"),
        (_chain('<origin xyz="0 0 0"/><origin xyz="0 0 1"/>'), r"joint 'j1'.*more than one"),
    ],
)
def test_other_malformed_descriptions(xml, pattern):
    with pytest.raises(ModelError, match=pattern):
        robodyn.load_urdf(xml)


# --- sources that cannot be read and text that cannot be decoded (issue 11, item 3) ---


def test_missing_file_is_a_model_error_naming_it(tmp_path):
    with pytest.raises(ModelError, match=r"absent\.urdf: cannot read the file \(No such file"):
        robodyn.load_urdf(tmp_path / "absent.urdf")


@pytest.mark.parametrize(
    ("path", "pattern"),
    [
        ("", r"^'': not a file path \(empty or blank\)"),  # was IsADirectoryError: '.'
        ("   ", r"^'   ': not a file path \(empty or blank\)"),
        ("a\0b.urdf", r"^'a\\x00b\.urdf': a file path cannot contain a NUL byte"),
        ("\ud800.urdf", r"^'\\ud800\.urdf': the path cannot be encoded"),
        ("/dev/null", r"^/dev/null: is not a regular file"),
    ],
)
def test_bad_paths_are_model_errors_naming_the_path(path, pattern):
    with pytest.raises(ModelError, match=pattern):
        robodyn.load_urdf(path)


def test_a_directory_is_a_model_error(tmp_path):
    with pytest.raises(ModelError, match=r": is a directory, not a URDF file"):
        robodyn.load_urdf(tmp_path)


def test_an_unreadable_file_is_a_model_error(tmp_path, monkeypatch):
    # chmod 000 does not stop root, so the refusal of open() is simulated.
    urdf = tmp_path / "locked.urdf"
    urdf.write_text(_chain())

    def refuse(*_args, **_kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(robodyn.io._source, "open", refuse, raising=False)
    with pytest.raises(
        ModelError, match=r"locked\.urdf: cannot read the file \(Permission denied"
    ):
        robodyn.load_urdf(urdf)


def test_a_file_or_text_over_the_size_cap_is_refused_unread(tmp_path):
    big = tmp_path / "big.urdf"
    with open(big, "wb") as f:
        f.truncate(robodyn.io.urdf.MAX_BYTES + 1)  # sparse: costs no disk
    with pytest.raises(ModelError, match=r"big\.urdf: 16777217 bytes is larger than the 16 MiB"):
        robodyn.load_urdf(big)
    text = "<robot>" + " " * robodyn.io.urdf.MAX_BYTES + "</robot>"
    with pytest.raises(ModelError, match=r"<string>: \d+ bytes is larger than the 16 MiB"):
        robodyn.load_urdf(text)


@pytest.mark.parametrize("encoding", ["klingon", "shift_jis", "utf-32"])
def test_unreadable_declared_encoding_is_a_model_error(encoding):
    # klingon: LookupError, shift_jis / utf-32: expat's ValueError, before the fix.
    xml = _chain().replace('<?xml version="1.0"?>', f'<?xml version="1.0" encoding="{encoding}"?>')
    with pytest.raises(ModelError, match=r"<string>: the encoding in the XML declaration"):
        robodyn.load_urdf(xml.encode())


def test_text_with_a_lone_surrogate_is_a_model_error():
    xml = _chain().replace('name="t"', 'name="\ud800"')
    with pytest.raises(ModelError, match=r"<string>: character \d+ \('\\ud800'\) is not valid"):
        robodyn.load_urdf(xml)


def test_huge_inertia_is_a_model_error_not_a_lin_alg_error():
    # 1e308 everywhere made i + i.T overflow to inf: LinAlgError "Eigenvalues did not
    # converge"; 1e308 on the diagonal alone was returned as an inf inertia.
    full = '<inertia ixx="1e308" ixy="1e308" ixz="1e308" iyy="1e308" iyz="1e308" izz="1e308"/>'
    for inertia in (full, _diag("1e308", "1e308", "1e308")):
        xml = _robot(
            '<link name="base"/>', _link("arm", inertia=inertia), _joint("j", "base", "arm")
        )
        with pytest.raises(
            ModelError, match=r"<string>: link 'arm' \(line 4\): .*at most 1e\+100"
        ):
            robodyn.load_urdf(xml)


def test_huge_axis_is_normalised_without_overflow():
    m = robodyn.load_urdf(_chain('<axis xyz="0 1e308 1e308"/>'))
    np.testing.assert_allclose(m.axis[0], [0, 2**-0.5, 2**-0.5], rtol=0, atol=1e-15)


def test_a_source_of_another_type_is_a_value_error():
    with pytest.raises(ValueError, match=r"source must be a path or URDF XML .* got int"):
        robodyn.load_urdf(5)


@pytest.mark.parametrize(
    ("option", "pattern"),
    [
        ({"inertia_rtol": "a"}, r"inertia_rtol must be a number >= 0, got 'a'"),
        ({"inertia_atol": -1.0}, r"inertia_atol must be a finite number >= 0"),
        ({"gravity": [0, 0]}, r"gravity must be a finite 3-vector"),
        ({"name": 3}, r"name must be a str or None, got int"),
    ],
)
def test_bad_options_are_value_errors_naming_them(option, pattern):
    with pytest.raises(ValueError, match=pattern):
        robodyn.load_urdf(_chain(), **option)


# --- what a good description becomes ----------------------------------------------


def test_fixed_joint_merging_against_a_hand_computation():
    # arm: 2 kg at (0.1, 0, 0), I = diag(0.01, 0.02, 0.03), in the body frame of j1.
    # tool: 1 kg at (0.1, 0, 0) of its own frame, I = diag(0.001, 0.002, 0.003); its frame
    # is at (0.5, 0, 0) of arm, turned by yaw 90°, so in arm's frame its CoM is at
    # (0.5, 0.1, 0) and its inertia diag(0.002, 0.001, 0.003) (x and y swap).
    at_x = '<origin xyz="0.1 0 0"/>'
    yaw90 = f'<origin xyz="0.5 0 0" rpy="0 0 {np.pi / 2!r}"/>'
    xml = _robot(
        '<link name="base"/>',
        _link("arm", 2.0, _diag(0.01, 0.02, 0.03), at_x),
        _link("tool", 1.0, _diag(0.001, 0.002, 0.003), at_x),
        _link("finger", 0.5, INERTIA),
        _link("plate", 5.0, INERTIA),
        _joint("j1", "base", "arm", body='<origin xyz="0 0 1"/><axis xyz="0 1 0"/>'),
        _joint("weld", "arm", "tool", "fixed", yaw90),
        _joint("j2", "tool", "finger", "prismatic", '<origin xyz="0 0 0.2"/>'),
        _joint("bolt", "base", "plate", "fixed", '<origin xyz="0 0 -0.1"/>'),
    )
    m = robodyn.load_urdf(xml)
    assert m.joint_names == ("j1", "j2")
    assert m.n == 2 and list(m.parent) == [-1, 0]
    # Mass and CoM: (2 (0.1, 0, 0) + 1 (0.5, 0.1, 0)) / 3.
    np.testing.assert_allclose(m.mass, [3.0, 0.5], rtol=0, atol=1e-15)
    c = np.array([0.7, 0.1, 0.0]) / 3.0
    np.testing.assert_allclose(m.com[0], c, rtol=0, atol=1e-15)
    # Inertia about c: each part's own inertia plus m (|d|² 1 − d dᵀ), d = its CoM − c.
    d_arm = np.array([0.1, 0.0, 0.0]) - c
    d_tool = np.array([0.5, 0.1, 0.0]) - c
    expected = (
        np.diag([0.01, 0.02, 0.03])
        + 2.0 * (d_arm @ d_arm * np.eye(3) - np.outer(d_arm, d_arm))
        + np.diag([0.002, 0.001, 0.003])
        + 1.0 * (d_tool @ d_tool * np.eye(3) - np.outer(d_tool, d_tool))
    )
    np.testing.assert_allclose(m.inertia[0], expected, rtol=0, atol=1e-15)
    # One entry evaluated by hand: d_arm = (−0.4, −0.1, 0) / 3, d_tool = (0.8, 0.2, 0) / 3,
    # Ixy = −(2 · 0.04 / 9 + 1 · 0.16 / 9) = −0.08 / 3 (no own products of inertia).
    assert m.inertia[0][0, 1] == pytest.approx(-0.08 / 3.0, abs=1e-15)
    # j2 sits 0.2 m along z of the tool frame; the tool frame composes into its placement.
    tool = np.eye(4)
    tool[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    tool[:3, 3] = [0.5, 0, 0]
    np.testing.assert_allclose(m.placement[1][:3, 3], [0.5, 0.0, 0.2], atol=1e-15)
    np.testing.assert_allclose(m.placement[1], tool @ _tz(0.2), atol=1e-15)
    np.testing.assert_allclose(m.placement[0], _tz(1.0), atol=0)
    # Frames: the tool frame on j1's body, the plate on the (unmoving) base.
    np.testing.assert_allclose(m.frame_placement[m.frame_index("tool")], tool, atol=1e-15)
    assert m.frame_parent[m.frame_index("tool")] == 0
    assert m.frame_parent[m.frame_index("plate")] == -1
    np.testing.assert_allclose(m.frame_placement[m.frame_index("plate")], _tz(-0.1), atol=0)
    # The plate's 5 kg hang from the base: they are not part of any moving body.
    assert m.mass.sum() == pytest.approx(3.5, abs=1e-15)


def _tz(z):
    t = np.eye(4)
    t[2, 3] = z
    return t


def test_inertial_origin_rpy():
    r, p, y = 0.3, -0.7, 1.1
    ie = '<inertia ixx="0.04" ixy="0.001" ixz="-0.002" iyy="0.05" iyz="0.003" izz="0.06"/>'
    origin = f'<origin xyz="0.1 -0.2 0.3" rpy="{r} {p} {y}"/>'
    xml = _robot('<link name="base"/>', _link("arm", 1.5, ie, origin), _joint("j1", "base", "arm"))
    m = robodyn.load_urdf(xml)
    i_inertial = np.array([[0.04, 0.001, -0.002], [0.001, 0.05, 0.003], [-0.002, 0.003, 0.06]])
    rot = _rot(r, p, y)
    np.testing.assert_allclose(m.inertia[0], rot @ i_inertial @ rot.T, rtol=0, atol=1e-15)
    np.testing.assert_allclose(m.com[0], [0.1, -0.2, 0.3], rtol=0, atol=0)
    assert m.mass[0] == 1.5


def test_yaw_quarter_turn_swaps_principal_moments():
    # Hand computation: yaw 90° maps inertial x to link y, so diag(1, 2, 3) -> diag(2, 1, 3).
    ie = '<inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/>'
    origin = f'<origin rpy="0 0 {np.pi / 2!r}"/>'
    xml = _robot('<link name="base"/>', _link("arm", 1.0, ie, origin), _joint("j1", "base", "arm"))
    np.testing.assert_allclose(
        robodyn.load_urdf(xml).inertia[0], np.diag([2.0, 1.0, 3.0]), atol=1e-15
    )


def test_joint_origin_and_axis():
    r, p, y = 0.2, 0.4, -0.9
    body = f'<origin xyz="1 2 3" rpy="{r} {p} {y}"/><axis xyz="0 3 4"/>'
    m = robodyn.load_urdf(_chain(body))
    np.testing.assert_allclose(m.placement[0][:3, :3], _rot(r, p, y), atol=1e-15)
    np.testing.assert_allclose(m.placement[0][:3, 3], [1, 2, 3], atol=0)
    np.testing.assert_allclose(m.axis[0], [0, 0.6, 0.8], atol=1e-15)


def test_default_axis_is_x():
    np.testing.assert_array_equal(robodyn.load_urdf(_chain()).axis[0], [1.0, 0.0, 0.0])


def test_continuous_joint_limits_are_infinite():
    m = robodyn.load_urdf(
        _chain('<limit lower="-3" upper="3" effort="12" velocity="2.5"/>', jtype="continuous")
    )
    assert m.kind[0] == robodyn.REVOLUTE
    assert m.q_min[0] == -np.inf and m.q_max[0] == np.inf
    assert m.velocity_limit[0] == 2.5 and m.effort_limit[0] == 12.0


def test_limits_and_missing_limits():
    m = robodyn.load_urdf(_chain('<limit lower="-0.5" upper="1.25" effort="7" velocity="3"/>'))
    assert (m.q_min[0], m.q_max[0], m.velocity_limit[0], m.effort_limit[0]) == (-0.5, 1.25, 3, 7)
    m = robodyn.load_urdf(_chain())
    assert (m.q_min[0], m.q_max[0], m.velocity_limit[0], m.effort_limit[0]) == (
        -np.inf,
        np.inf,
        np.inf,
        np.inf,
    )
    m = robodyn.load_urdf(_chain('<limit effort="1" velocity="1"/>', jtype="prismatic"))
    assert m.kind[0] == robodyn.PRISMATIC
    assert (m.q_min[0], m.q_max[0]) == (-np.inf, np.inf)


def test_dynamics_become_joint_friction():
    m = robodyn.load_urdf(_chain('<dynamics damping="0.25" friction="1.5"/>'))
    assert m.viscous[0] == 0.25
    assert m.coulomb_pos[0] == 1.5 and m.coulomb_neg[0] == 1.5
    assert m.gear_ratio[0] == 1.0 and m.rotor_inertia[0] == 0.0
    m = robodyn.load_urdf(_chain('<dynamics damping="0.5"/>'))
    assert (m.viscous[0], m.coulomb_pos[0]) == (0.5, 0.0)


def test_mimic_is_recorded():
    xml = _robot(
        '<link name="base"/>',
        _link("a"),
        _link("b"),
        _joint("j1", "base", "a"),
        _joint("j2", "base", "b", "prismatic", '<mimic joint="j1" multiplier="-2" offset="0.1"/>'),
    )
    m = robodyn.load_urdf(xml)
    assert m.mimic == (robodyn.Mimic(joint=1, mimicked=0, multiplier=-2.0, offset=0.1),)
    assert m.n == 2  # the mimicking joint stays a coordinate


def test_every_link_is_a_frame():
    xml = _robot(
        '<link name="world"/>',
        '<link name="base"/>',
        _link("a"),
        _link("a_tip"),
        _link("b"),
        _joint("mount", "world", "base", "fixed", '<origin xyz="0 0 0.5"/>'),
        _joint("j1", "base", "a"),
        _joint("tip", "a", "a_tip", "fixed", '<origin xyz="0.3 0 0"/>'),
        _joint("j2", "a_tip", "b"),
    )
    m = robodyn.load_urdf(xml)
    assert m.frame_names == ("world", "base", "a", "a_tip", "b")
    assert list(m.frame_parent) == [-1, -1, 0, 0, 1]
    np.testing.assert_array_equal(m.frame_placement[0], np.eye(4))
    np.testing.assert_array_equal(m.frame_placement[1], _tz(0.5))
    np.testing.assert_array_equal(m.frame_placement[2], np.eye(4))
    np.testing.assert_array_equal(m.frame_placement[3][:3, 3], [0.3, 0, 0])
    np.testing.assert_array_equal(m.frame_placement[4], np.eye(4))
    np.testing.assert_array_equal(m.placement[0], _tz(0.5))
    # Each link frame is where forward kinematics puts it.
    q = np.array([0.4, -1.1])
    for k, nm in enumerate(m.frame_names):
        pose = robodyn.frame_pose(m, q, nm)
        body = m.frame_parent[k]
        ref = (np.eye(4) if body < 0 else robodyn.forward_kinematics(m, q)[body]) @ (
            m.frame_placement[k]
        )
        np.testing.assert_allclose(pose, ref, atol=1e-15)


def test_depth_first_order_with_children_in_file_order():
    # base has children (in file order) via "zz" and "aa"; zz's subtree comes first.
    # (Pinocchio would put "aa" first: urdfdom visits siblings by joint name.)
    xml = _robot(
        '<link name="base"/>',
        _link("l1"),
        _link("l2"),
        _link("l3"),
        _link("l4"),
        _joint("zz", "base", "l1"),
        _joint("aa", "base", "l2"),
        _joint("mm", "l2", "l3"),
        _joint("bb", "l1", "l4"),
    )
    m = robodyn.load_urdf(xml)
    assert m.joint_names == ("zz", "bb", "aa", "mm")
    assert list(m.parent) == [-1, 0, -1, 2]
    assert m.frame_names == ("base", "l1", "l4", "l2", "l3")


def test_tiny_inertia_violation_warns_and_is_repaired():
    # Principal moments (1, 1, 2 + 1e-9) break λ3 <= λ1 + λ2 by 1e-9 kg·m²: round-off.
    ie = '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="2.000000001"/>'
    xml = _robot('<link name="base"/>', _link("arm", 1.0, ie), _joint("j1", "base", "arm"))
    with pytest.warns(InertiaWarning, match=r"<string>: link 'arm'.*repaired"):
        m = robodyn.load_urdf(xml)
    lam = np.linalg.eigvalsh(m.inertia[0])
    assert lam[2] <= lam[0] + lam[1] + 1e-15
    np.testing.assert_allclose(m.inertia[0], np.diag([1.0, 1.0, 2.0]), atol=1e-9)


def test_valid_inertia_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robodyn.load_urdf(_chain())


def test_source_name_and_gravity(tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(_chain(), encoding="utf-8")
    m = robodyn.load_urdf(path)
    assert (m.name, m.source) == ("t", str(path))
    np.testing.assert_array_equal(m.gravity, [0.0, 0.0, -9.81])
    m = robodyn.load_urdf(str(path), name="other", gravity=(0.0, 0.0, -10.0))
    assert (m.name, m.source) == ("other", str(path))
    np.testing.assert_array_equal(m.gravity, [0.0, 0.0, -10.0])
    m = robodyn.load_urdf("  \n" + _chain())
    assert m.source == "<string>"
    assert robodyn.load_urdf(_chain().encode()).n == 1


def test_ignores_visuals_transmissions_and_nested_joints():
    xml = _robot(
        '<link name="base"><visual><geometry><mesh filename="/nonexistent/x.stl"/>'
        "</geometry></visual></link>",
        _link("arm"),
        _joint("j1", "base", "arm"),
        '<transmission name="t1"><joint name="j1"><hardwareInterface>x</hardwareInterface>'
        '</joint><actuator name="m1"/></transmission>',
        '<gazebo reference="arm"><material>Gazebo/Grey</material></gazebo>',
    )
    assert robodyn.load_urdf(xml).joint_names == ("j1",)


# --- the example-robot-data robots -------------------------------------------------

EXPECTED_JOINTS = {"panda": 9, "ur5": 6, "kinova": 6, "double_pendulum": 2}


@pytest.mark.parametrize("robot", sorted(EXPECTED_JOINTS))
def test_example_robots_match_pinocchio(example_urdf, robot):
    """Joint order and merged inertial parameters equal Pinocchio 4.1's reading."""
    pin = pytest.importorskip("pinocchio")
    path = example_urdf(robot)
    m = robodyn.load_urdf(path)
    assert m.n == EXPECTED_JOINTS[robot]
    assert m.source == str(path)
    pm = pin.buildModelFromUrdf(str(path))
    assert m.joint_names == tuple(pm.names[1:])
    assert set(m.frame_names) == {f.name for f in pm.frames if f.type == pin.FrameType.BODY}
    for i, nm in enumerate(m.joint_names):
        inertia = pm.inertias[pm.getJointId(nm)]
        assert m.mass[i] == pytest.approx(inertia.mass, abs=1e-12)
        np.testing.assert_allclose(m.com[i], inertia.lever, rtol=0, atol=1e-12)
        np.testing.assert_allclose(m.inertia[i], inertia.inertia, rtol=0, atol=1e-12)


def test_no_moving_joint_is_a_model_error_naming_the_file(tmp_path):
    # issue 11, item 4: it loaded as a 0-joint model and `robodyn report` died later.
    xml = _robot(
        '<link name="a"/>', _link("b"), _joint("f", "a", "b", "fixed", '<origin xyz="1 0 0"/>')
    )
    urdf = tmp_path / "rigid.urdf"
    urdf.write_text(xml)
    message = r"no moving joint; robodyn models need at least one revolute or prismatic joint"
    with pytest.raises(ModelError, match=rf"^<string>: {message}"):
        robodyn.load_urdf(xml)
    with pytest.raises(ModelError, match=rf"rigid\.urdf: {message}"):
        robodyn.load_urdf(urdf)
    with pytest.raises(ModelError, match=rf"^<string>: {message}"):
        robodyn.load_urdf(_robot('<link name="alone"/>'))


def test_mimic_inside_a_fixed_joint_is_ignored():
    # Talos' URDFs (example-robot-data) have fixed joints with a <mimic>; it means nothing.
    body = '<mimic joint="j1" multiplier="2"/>'
    xml = _robot(
        '<link name="base"/>',
        _link("arm"),
        _link("tip"),
        _joint("j1", "base", "arm"),
        _joint("f", "arm", "tip", "fixed", body),
    )
    assert robodyn.load_urdf(xml).mimic == ()


def _nums(values):
    """Numbers as URDF text, exactly (repr of a float round-trips)."""
    return " ".join(repr(float(v)) for v in values)


def _random_origin(rng, reach):
    return (
        f'<origin xyz="{_nums(rng.uniform(-reach, reach, 3))}" '
        f'rpy="{_nums(rng.uniform(-np.pi, np.pi, 3))}"/>'
    )


def _random_urdf(rng, links=9):
    """A random tree: every joint type robodyn reads, rotated origins and inertial frames."""
    parts = ['<link name="l0"/>']
    for k in range(1, links):
        if rng.random() < 0.8:  # a box of random size: a physically valid inertia
            dims, mass = rng.uniform(0.05, 0.5, 3), rng.uniform(0.1, 3.0)
            moments = mass / 12 * (dims[[1, 0, 0]] ** 2 + dims[[2, 2, 1]] ** 2)
            parts.append(_link(f"l{k}", mass, _diag(*moments), _random_origin(rng, 0.3)))
        else:
            parts.append(f'<link name="l{k}"/>')
    for k in range(1, links):
        jtype = rng.choice(["revolute", "continuous", "prismatic", "fixed", "fixed"])
        body = (
            _random_origin(rng, 0.5)
            + f'<axis xyz="{_nums(rng.normal(size=3))}"/>'
            + '<limit lower="-2" upper="2" effort="10" velocity="3"/>'
        )
        parts.append(_joint(f"j{k}", f"l{rng.integers(k)}", f"l{k}", str(jtype), body))
    return _robot(*parts, name="random")


@pytest.mark.parametrize("seed", range(6))
def test_random_trees_match_pinocchio(seed):
    """Merged inertias and every link frame equal Pinocchio 4.1's reading of the same XML.

    Joints are matched by name: for branching trees Pinocchio orders siblings by joint
    name, robodyn by file order.
    """
    pin = pytest.importorskip("pinocchio")
    rng = np.random.default_rng(seed)
    xml = _random_urdf(rng)
    m = robodyn.load_urdf(xml)
    pm = pin.buildModelFromXML(xml)
    assert set(m.joint_names) == set(pm.names[1:])
    q = rng.uniform(-2, 2, m.n)
    pq = pin.neutral(pm)
    for i, nm in enumerate(m.joint_names):
        jid = pm.getJointId(nm)
        inertia, jm = pm.inertias[jid], pm.joints[jid]
        assert m.mass[i] == pytest.approx(inertia.mass, abs=1e-12)
        np.testing.assert_allclose(m.com[i], inertia.lever, rtol=0, atol=1e-12)
        np.testing.assert_allclose(m.inertia[i], inertia.inertia, rtol=0, atol=1e-12)
        if jm.nq == 1:
            pq[jm.idx_q] = q[i]
        else:  # continuous: (cos, sin)
            pq[jm.idx_q : jm.idx_q + 2] = np.cos(q[i]), np.sin(q[i])
    data = pm.createData()
    pin.framesForwardKinematics(pm, data, pq)
    for name in m.frame_names:
        expected = data.oMf[pm.getFrameId(name, pin.FrameType.BODY)].homogeneous
        np.testing.assert_allclose(
            robodyn.frame_pose(m, q, name), expected, rtol=0, atol=1e-12, err_msg=name
        )
