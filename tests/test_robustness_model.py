"""Issue 11, items 1, 2 and 7: massless subtrees, huge numbers and silent coercions.

Every case here must end in a result with finite numbers or robodyn's documented
errors (``ModelError`` for a description, ``ValueError`` for an argument; see
``robodyn.errors``), never a ``ZeroDivisionError``, Numba ``SystemError``, a NaN, or a
silently coerced value.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import robodyn
from conftest import robot_data_root
from robodyn import Actuator, ModelBuilder
from robodyn.dynamics import forward_dynamics, inverse_dynamics, mass_matrix
from robodyn.kinematics import forward_kinematics, frame_pose, jacobian
from robodyn.spatial import translation
from robodyn.statics import static_torques

# 256 samples and more run the prange-parallel kernels (robodyn._validate).
LARGE = 300


def _hand(rotor_inertia=0.0):
    """An arm with two massless finger joints (revolute, then prismatic) on it."""
    b = ModelBuilder("hand")
    b.add_joint("arm", axis=(0, 1, 0), mass=1.0, com=(0.5, 0, 0), inertia=np.eye(3) * 0.01)
    act = Actuator(gear_ratio=10.0, rotor_inertia=rotor_inertia)
    b.add_joint("finger_a", parent="arm", placement=translation(x=1.0), actuator=act)
    b.add_joint("finger_b", parent="finger_a", kind="prismatic", actuator=act)
    b.add_frame("tool", parent="finger_b", placement=translation(x=0.1))
    return b.build()


def test_massless_joints_are_known_at_freeze():
    assert _hand().massless_joints == ("finger_a", "finger_b")
    assert _hand(rotor_inertia=1e-4).massless_joints == ("finger_a", "finger_b")
    # A point mass on a revolute joint's body is not massless (but see the pivot test).
    assert robodyn.models.load("panda").massless_joints == ()


@pytest.mark.parametrize("shape", [(3,), (4, 3), (LARGE, 3)])
def test_direct_model_of_a_massless_subtree_names_the_joints(shape):
    m = _hand()
    z = np.zeros(shape)
    message = "B\\(q\\) is singular: joints 'finger_a', 'finger_b' move no mass"
    with pytest.raises(ValueError, match=message):
        forward_dynamics(m, z, z, z)
    # Rotor inertia makes it well posed, but not with actuators=False.
    ma = _hand(rotor_inertia=1e-4)
    with pytest.raises(ValueError, match=message + ".*actuators=False"):
        forward_dynamics(ma, z, z, z, actuators=False)
    qdd = forward_dynamics(ma, z, z, np.ones(shape))
    # Joint 'finger_b' alone: N² I_m q̈ = τ, i.e. q̈ = 1 / (100 * 1e-4) = 100 m/s².
    np.testing.assert_allclose(qdd[..., 2], 100.0, rtol=1e-12)


def test_inverse_model_statics_and_kinematics_still_work_massless():
    m = _hand()
    q = np.array([0.3, -0.2, 0.05])
    tau = inverse_dynamics(m, q, np.ones(3), np.ones(3))
    # The fingers move nothing: no torque on them (exactly, they carry no mass).
    np.testing.assert_array_equal(tau[1:], 0.0)
    b = mass_matrix(m, q)
    np.testing.assert_array_equal(b[1:, :], 0.0)  # singular, and that is fine here
    assert np.isfinite(static_torques(m, q, np.ones(6))).all()
    assert np.isfinite(forward_kinematics(m, q)).all()
    assert np.isfinite(jacobian(m, q, "tool")).all()


def test_romeo_hands_are_massless_and_the_direct_model_says_so():
    root = robot_data_root()
    path = None if root is None else root / "romeo_description/urdf/romeo.urdf"
    if path is None or not path.is_file():
        pytest.skip("example-robot-data's romeo.urdf is not installed")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the file's tiny inertias are repaired
        m = robodyn.load_urdf(path)
    # Issue 11: "romeo.urdf from example-robot-data has 24 such hand bodies".
    assert len(m.massless_joints) == 24
    q = np.zeros(m.n)
    assert np.isfinite(inverse_dynamics(m, q, q, q)).all()
    for z in (q, np.zeros((LARGE, m.n))):
        with pytest.raises(ValueError, match="B\\(q\\) is singular: joints 'LHand'"):
            forward_dynamics(m, z, z, z)


def _point_mass_on_axis():
    """One revolute joint whose body is a point mass on the joint axis, off the origin."""
    b = ModelBuilder("on_axis")
    b.add_joint(
        "j", axis=(0, 0, 1), placement=translation(x=2.0, y=3.0), mass=1.0, com=(0, 0, 0.3)
    )
    return b.build()


@pytest.mark.parametrize(
    ("shape", "where"), [((1,), ""), ((2, LARGE, 1), " at sample \\(0, 0\\)")]
)
def test_a_zero_pivot_is_reported_by_the_kernel(shape, where):
    m = _point_mass_on_axis()
    assert m.massless_joints == ()  # it has mass: only the kernel can see D = 0
    z = np.zeros(shape)
    with pytest.raises(ValueError, match=f"B\\(q\\) is singular{where}: joint 'j' moves no"):
        forward_dynamics(m, z, z, z)


def test_simulate_fails_with_the_clear_message():
    from robodyn.simulation import simulate

    for method in ("DOP853", "rk4"):
        with pytest.raises(ValueError, match="B\\(q\\) is singular: joints 'finger_a'"):
            simulate(_hand(), None, 0.01, np.zeros(3), method=method)


def test_an_overflowing_direct_model_is_a_value_error():
    b = ModelBuilder("feather")
    b.add_joint("slide", kind="prismatic", mass=1e-300)
    m = b.build()
    # q̈ = τ / m = 1e330: beyond float64 for finite, accepted input.
    for tau in ([1e30], np.full((LARGE, 1), 1e30)):
        with pytest.raises(ValueError, match="forward_dynamics: the result overflowed"):
            forward_dynamics(m, np.zeros_like(tau), np.zeros_like(tau), tau)


def _calls(m):
    z = np.zeros(m.n)
    return {
        "inverse_dynamics": lambda x: inverse_dynamics(m, z, x, z),
        "forward_dynamics": lambda x: forward_dynamics(m, z, x, z),
        "mass_matrix": lambda x: mass_matrix(m, x),
        "forward_kinematics": lambda x: forward_kinematics(m, x),
        "jacobian": lambda x: jacobian(m, x, "tool"),
    }


@pytest.mark.parametrize("function", list(_calls(_hand())))
@pytest.mark.parametrize(
    ("value", "message"),
    [
        (np.full(7, 1e300), "has values up to 1e\\+300, out of the accepted range"),
        (np.full((LARGE, 7), -1e31), "has values up to 1e\\+31, out of the accepted range"),
        (np.zeros(7) + 0.5j, "complex numbers \\(the imaginary part would be dropped\\)"),
        (np.ma.masked_array(np.ones(7), mask=[1] + [0] * 6), "masked array"),
        (np.ones(7, dtype=bool), "got bools"),
        (["0.5"] * 7, "got strings"),
        (np.array([0.5] * 7, dtype=object), "got Python objects"),
    ],
)
def test_states_are_never_coerced_silently(function, value, message):
    panda = robodyn.models.load("panda")
    call = _calls(panda)[function]
    name = "qd" if "dynamics" in function else "q"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a ComplexWarning would be a silent coercion
        with pytest.raises(ValueError, match=f"^{name} .*{message}"):
            call(value)


def test_bools_are_no_frame_or_joint_index():
    m = robodyn.models.load("panda")
    q = np.zeros(m.n)
    assert m.frame_index(1) == 1
    for bad in (True, np.bool_(False)):
        with pytest.raises(ValueError, match="frame must be a frame name or an index"):
            frame_pose(m, q, bad)
        with pytest.raises(ValueError, match="joint must be a name or an index"):
            m.joint_index(bad)
    b = ModelBuilder("two")
    b.add_joint("a", mass=1.0)
    with pytest.raises(robodyn.ModelError, match="parent True is not an existing joint"):
        b.add_joint("b", parent=True, mass=1.0)


def test_a_model_needs_a_joint_from_every_builder():
    with pytest.raises(robodyn.ModelError, match="no moving joint"):
        ModelBuilder("empty").build()
    with pytest.raises(robodyn.ModelError, match="at least one row"):
        robodyn.from_dh([])


def test_builder_refuses_negative_limits_and_huge_numbers():
    b = ModelBuilder("b")
    b.add_joint("j", mass=1.0, velocity_limit=-1.0)
    with pytest.raises(robodyn.ModelError, match="joint 'j': velocity_limit must be >= 0"):
        b.build()
    with pytest.raises(robodyn.ModelError, match="joint 'k'.*position \\(m\\) 1e\\+200"):
        ModelBuilder("b").add_joint("k", placement=translation(z=1e200))


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("mass", "abc", "joint 'j' mass: expected"),
        ("velocity_limit", [1.0, 2.0], "joint 'j' velocity_limit: expected shape"),
        ("q_min", 1j, "joint 'j' q_min: expected real numbers"),
        ("actuator", "motor", "joint 'j': actuator must be an Actuator"),
        ("com", ("0", 0, 0), "joint 'j' com: expected real numbers"),
    ],
)
def test_builder_errors_name_joint_and_field(field, value, message):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning on the way
        with pytest.raises(robodyn.ModelError, match=message):
            ModelBuilder("b").add_joint("j", **{field: value})
