"""The Model and its builder: validation, immutability, derived views."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import robodyn
from random_models import random_model
from robodyn import Actuator, ModelBuilder, ModelError
from robodyn.spatial import rot_x, transform


def _far_placement():
    """The two-joint model's placements with the second 1e200 m away (issue 11)."""
    t = np.stack([np.eye(4), np.eye(4)])
    t[1, 2, 3] = 1e200
    return t


def _two_joint_builder():
    b = ModelBuilder("two", gravity=(0, 0, -10))
    b.add_joint(
        "shoulder",
        kind="revolute",
        axis=(0, 0, 2.0),
        mass=1.0,
        com=(0.1, 0, 0),
        inertia=np.diag([0.01, 0.02, 0.02]),
        q_min=-1,
        q_max=1,
        actuator=Actuator(
            gear_ratio=50,
            rotor_inertia=1e-5,
            viscous=0.3,
            coulomb_pos=0.2,
            coulomb_neg=0.25,
            stiffness=5.0,
            rest=0.1,
        ),
        body_frame="upper",
    )
    b.add_joint(
        "slide",
        parent="shoulder",
        kind="prismatic",
        axis=(1, 0, 0),
        placement=transform(rot_x(0.2), (0.5, 0, 0)),
        mass=2.0,
    )
    b.add_frame("tool", parent="slide", placement=transform(position=(0, 0, 0.1)))
    b.add_frame("tip", parent="tool", placement=transform(position=(0, 0, 0.2)))
    return b


def test_builder_fields_and_defaults():
    m = _two_joint_builder().build()
    assert m.n == 2
    assert m.joint_names == ("shoulder", "slide")
    np.testing.assert_array_equal(m.parent, [-1, 0])
    np.testing.assert_array_equal(m.kind, [robodyn.REVOLUTE, robodyn.PRISMATIC])
    np.testing.assert_allclose(m.axis[0], [0, 0, 1], rtol=0, atol=0)  # normalised
    np.testing.assert_array_equal(m.q_min, [-1, -np.inf])
    np.testing.assert_array_equal(m.q_max, [1, np.inf])
    np.testing.assert_array_equal(m.gravity, [0, 0, -10])
    assert m.frame_names == ("upper", "tool", "tip")
    np.testing.assert_array_equal(m.frame_parent, [0, 1, 1])
    np.testing.assert_allclose(m.frame_placement[2][:3, 3], [0, 0, 0.3], rtol=0, atol=1e-15)
    # The second joint's actuator is ideal.
    assert m.actuators[1] == Actuator(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert m.actuators[0].coulomb_neg == 0.25
    np.testing.assert_allclose(m.armature, [50**2 * 1e-5, 0.0], rtol=1e-15)
    for a in (m.mass, m.com, m.inertia, m.placement, m.axis, m.gravity):
        assert a.dtype == np.float64 and a.flags.c_contiguous and not a.flags.writeable


def test_model_is_immutable_and_pickles():
    m = _two_joint_builder().build()
    with pytest.raises(AttributeError, match="immutable"):
        m.n = 3
    with pytest.raises(ValueError, match="read-only"):
        m.mass[0] = 5.0
    m2 = pickle.loads(pickle.dumps(m))
    for key, value in m.description().items():
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(getattr(m2, key), value)
    assert m2.frame_names == m.frame_names and m2.actuators == m.actuators


def test_replace_returns_a_new_model():
    m = _two_joint_builder().build()
    m2 = m.replace(gravity=(0, 0, 0))
    np.testing.assert_array_equal(m.gravity, [0, 0, -10])
    np.testing.assert_array_equal(m2.gravity, [0, 0, 0])
    with pytest.raises(ValueError, match="unknown Model fields"):
        m.replace(colour="red")


def test_from_motor_side_converts_friction():
    a = Actuator.from_motor_side(
        gear_ratio=-62.6, rotor_inertia=2e-4, viscous=1.48e-3, coulomb_pos=0.395, coulomb_neg=0.435
    )
    assert a.viscous == pytest.approx(62.6**2 * 1.48e-3, rel=1e-15)
    assert a.coulomb_pos == pytest.approx(62.6 * 0.395, rel=1e-15)
    assert a.coulomb_neg == pytest.approx(62.6 * 0.435, rel=1e-15)
    assert a.rotor_inertia == 2e-4


def test_trees_are_allowed(rng):
    m = random_model(rng, 9, tree=True)
    assert all(-1 <= p < i for i, p in enumerate(m.parent))


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (dict(parent=[-1, 1]), "joint 'slide': parent index 1 must be -1"),
        (dict(kind=[0, 7]), "kind must be"),
        (dict(axis=[[0, 0, 1], [0, 0, 0]]), "joint 'slide': axis"),
        (dict(mass=[1.0, -2.0]), "joint 'slide'.*mass must be >= 0"),
        (dict(mass=[1.0, np.nan]), "joint 'slide'.*finite"),
        (dict(inertia=[np.eye(3), np.diag([1.0, 1.0, 5.0])]), "joint 'slide'.*triangle"),
        (dict(inertia=[np.eye(3), np.diag([-1.0, 1.0, 1.0])]), "joint 'slide'.*negative"),
        (dict(com=[[0, 0, 0], [np.inf, 0, 0]]), "joint 'slide'.*com"),
        (dict(q_min=[2.0, 0.0], q_max=[1.0, 1.0]), "joint 'shoulder': lower limit"),
        (dict(joint_names=["a", "a"]), "duplicate joint names"),
        (dict(gravity=[0, 0]), "gravity"),
        (dict(actuators=[Actuator(gear_ratio=0), Actuator()]), "gear ratio must be non-zero"),
        (dict(actuators=[Actuator(viscous=-1), Actuator()]), "shoulder.*viscous must be >= 0"),
        (dict(actuators=[Actuator()]), "1 actuators for 2 joints"),
        # Issue 11 item 6: what the URDF reader refuses, every builder refuses.
        (dict(velocity_limit=[1.0, -1.0]), "joint 'slide': velocity_limit must be >= 0"),
        (dict(effort_limit=[-5.0, 1.0]), "joint 'shoulder': effort_limit must be >= 0"),
        (dict(joint_names=[], parent=[], kind=[], axis=np.zeros((0, 3))), "no moving joint"),
        # Issue 11 item 2: huge finite numbers are out of the stated ranges.
        (dict(mass=[1.0, 1e308]), "joint 'slide'.*mass.*out of the accepted range"),
        (dict(inertia=[np.eye(3), np.eye(3) * 1e308]), "joint 'slide'.*inertia.*accepted"),
        (dict(com=[[0, 0, 0], [1e200, 0, 0]]), "joint 'slide'.*com.*accepted range"),
        (dict(placement=_far_placement()), "joint 'slide' placement.*position.*accepted"),
        (dict(gravity=[0, 0, -1e300]), "gravity.*accepted range"),
        (dict(actuators=[Actuator(coulomb_pos=1e308), Actuator()]), "coulomb_pos.*accepted"),
        (dict(actuators=[Actuator(), Actuator(gear_ratio=1e300)]), "slide.*gear_ratio"),
        (dict(actuators=[Actuator(stiffness=1e300), Actuator()]), "stiffness.*accepted"),
        (dict(actuators=[Actuator(rotor_inertia=1e300), Actuator()]), "rotor_inertia.*accepted"),
        (dict(actuators=[Actuator(viscous="1"), Actuator()]), "viscous must be a real number"),
        (dict(q_max=[1e300, 1.0]), "joint 'shoulder': q_max"),
    ],
)
def test_invalid_descriptions_raise_model_error(change, message):
    m = _two_joint_builder().build()
    with pytest.raises(ModelError, match=message):
        m.replace(**change)


def test_bad_placements_and_frames():
    b = ModelBuilder("bad")
    bad = np.eye(4)
    bad[:3, :3] *= 2.0
    with pytest.raises(ModelError, match="joint 'j'.*not a proper rotation"):
        b.add_joint("j", placement=bad)
    nan = np.eye(4)
    nan[0, 3] = np.nan
    with pytest.raises(ModelError, match="joint 'j'.*non-finite"):
        b.add_joint("j", placement=nan)
    with pytest.raises(ModelError, match="unknown joint kind 'spherical'"):
        b.add_joint("j", kind="spherical")
    with pytest.raises(ModelError, match="parent joint 'nowhere' does not exist"):
        b.add_joint("j", parent="nowhere")
    b.add_joint("j")
    with pytest.raises(ModelError, match="already exists"):
        b.add_joint("j")
    b.add_frame("f", parent="j")
    b.add_frame("f", parent="j")
    with pytest.raises(ModelError, match="duplicate frame name 'f'"):
        b.build()


def test_frame_and_joint_lookup():
    m = _two_joint_builder().build()
    assert m.frame_index("tip") == 2 and m.frame_index(1) == 1
    assert m.joint_index("slide") == 1 and m.joint_index(0) == 0
    with pytest.raises(ValueError, match="no joint 'elbow'"):
        m.joint_index("elbow")
    with pytest.raises(ValueError, match="no frame 'elbow'"):
        m.frame_index("elbow")


def test_rebuilt_model_is_bit_for_bit_equal(rng):
    from random_models import random_model

    m = random_model(rng, 8, tree=True)
    for copy in (m.replace(), pickle.loads(pickle.dumps(m))):
        np.testing.assert_array_equal(copy.packed, m.packed)
        np.testing.assert_array_equal(copy.frame_placement, m.frame_placement)
