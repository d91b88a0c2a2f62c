"""Inverse dynamics (RNEA), joint reactions, gravity, statics: closed forms, Pinocchio,
the Robotics Toolbox's PUMA 560, properties and the batch contract."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import robodyn
from conftest import BATCH, JIT_DISABLED
from random_models import random_model
from robodyn import Actuator

ROBOTS = ("panda", "ur5", "kinova", "double_pendulum")


def _random_states(model, count, rng):
    lo = np.where(np.isfinite(model.q_min), model.q_min, -np.pi)
    hi = np.where(np.isfinite(model.q_max), model.q_max, np.pi)
    q = rng.uniform(lo, hi, size=(count, model.n))
    return q, rng.normal(size=(count, model.n)), rng.normal(size=(count, model.n))


# --- Pinocchio (4.1) on example-robot-data URDFs --------------------------------------


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request, example_urdf):
    pin = pytest.importorskip("pinocchio")
    path = str(example_urdf(request.param))
    model = robodyn.load_urdf(path)
    pm = pin.buildModelFromUrdf(path)
    ids = [pm.getJointId(nm) for nm in model.joint_names]
    cols = np.array([pm.joints[j].idx_v for j in ids])

    def pin_q(q):
        out = np.zeros(pm.nq)
        for i, j in enumerate(ids):
            a = pm.joints[j].idx_q
            if pm.joints[j].nq == 1:
                out[a] = q[i]
            else:  # a continuous joint: (cos θ, sin θ)
                out[a], out[a + 1] = np.cos(q[i]), np.sin(q[i])
        return out

    def pin_v(v):
        out = np.zeros(pm.nv)
        out[cols] = v
        return out

    return pin, model, pm, ids, cols, pin_q, pin_v


def test_inverse_dynamics_equals_pinocchio_rnea(robot, rng):
    pin, model, pm, _, cols, pin_q, pin_v = robot
    q, qd, qdd = _random_states(model, max(BATCH, 100 if not JIT_DISABLED else 0), rng)
    tau = robodyn.inverse_dynamics(model, q, qd, qdd, actuators=False)
    data = pm.createData()
    for s in range(q.shape[0]):
        ref = pin.rnea(pm, data, pin_q(q[s]), pin_v(qd[s]), pin_v(qdd[s]))[cols]
        np.testing.assert_allclose(tau[s], ref, rtol=1e-10, atol=1e-10)


def test_armature_equals_pinocchio_armature(robot, rng):
    pin, model, pm, _, cols, pin_q, pin_v = robot
    acts = [
        Actuator(gear_ratio=rng.uniform(5, 100), rotor_inertia=rng.uniform(1e-5, 1e-4))
        for _ in range(model.n)
    ]
    geared = model.replace(actuators=acts)
    pm2 = pm.copy()
    arm = np.zeros(pm.nv)
    arm[cols] = geared.armature
    pm2.armature = arm
    data = pm2.createData()
    q, qd, qdd = _random_states(model, 16, rng)
    tau = robodyn.inverse_dynamics(geared, q, qd, qdd)
    for s in range(16):
        ref = pin.rnea(pm2, data, pin_q(q[s]), pin_v(qd[s]), pin_v(qdd[s]))[cols]
        np.testing.assert_allclose(tau[s], ref, rtol=1e-10, atol=1e-10)


def test_external_wrenches_and_joint_reactions_equal_pinocchio(robot, rng):
    pin, model, pm, ids, cols, pin_q, pin_v = robot
    q, qd, qdd = _random_states(model, 16, rng)
    fext = rng.normal(size=(16, model.n, 6))
    tau = robodyn.inverse_dynamics(model, q, qd, qdd, f_ext=fext, actuators=False)
    reactions = robodyn.joint_reactions(model, q, qd, qdd, f_ext=fext, reference="local")
    spatial = robodyn.joint_reactions(model, q, qd, qdd, f_ext=fext, reference="spatial")
    data = pm.createData()
    for s in range(16):
        forces = [pin.Force.Zero() for _ in range(pm.njoints)]
        for i, j in enumerate(ids):
            forces[j] = pin.Force(fext[s, i, :3], fext[s, i, 3:])
        ref = pin.rnea(pm, data, pin_q(q[s]), pin_v(qd[s]), pin_v(qdd[s]), forces)
        np.testing.assert_allclose(tau[s], ref[cols], rtol=1e-10, atol=1e-10)
        pin.forwardKinematics(pm, data, pin_q(q[s]))  # data.oMi; data.f is kept
        for i, j in enumerate(ids):
            np.testing.assert_allclose(reactions[s, i], data.f[j].vector, rtol=1e-10, atol=1e-10)
            world = data.oMi[j].act(data.f[j]).vector  # base axes, about the base origin
            np.testing.assert_allclose(spatial[s, i], world, rtol=1e-10, atol=1e-10)


def test_end_effector_wrench_is_minus_jacobian_transpose(robot, rng):
    _, model, *_ = robot
    frame = model.frame_names[-1]
    q, qd, qdd = _random_states(model, 16, rng)
    h = rng.normal(size=(16, 6))
    with_h = robodyn.inverse_dynamics(model, q, qd, qdd, f_ext={frame: h})
    without = robodyn.inverse_dynamics(model, q, qd, qdd)
    jac = robodyn.jacobian(model, q, frame)
    np.testing.assert_allclose(with_h, without - np.einsum("sji,sj->si", jac, h), atol=1e-10)


def test_world_reactions_are_rotated_local_reactions(robot, rng):
    _, model, *_ = robot
    q, qd, qdd = _random_states(model, 8, rng)
    local = robodyn.joint_reactions(model, q, qd, qdd, reference="local")
    world = robodyn.joint_reactions(model, q, qd, qdd)  # "world" is the default
    rot = robodyn.forward_kinematics(model, q)[..., :3, :3]
    np.testing.assert_allclose(
        world[..., :3], np.einsum("sjab,sjb->sja", rot, local[..., :3]), atol=1e-12
    )
    np.testing.assert_allclose(
        world[..., 3:], np.einsum("sjab,sjb->sja", rot, local[..., 3:]), atol=1e-12
    )


# --- the Robotics Toolbox's DH PUMA 560 (RTB 1.5), friction and motor inertia ---------------


def test_puma560_equals_robotics_toolbox_rne_with_friction(rng):
    rtb = pytest.importorskip("roboticstoolbox")
    puma = rtb.models.DH.Puma560()
    model = robodyn.models.load("puma560")
    q = rng.uniform(-np.pi, np.pi, size=(64, 6))
    qd = rng.uniform(-2, 2, size=(64, 6))  # both signs: RTB's Coulomb friction is asymmetric
    qdd = rng.normal(size=(64, 6))
    tau = robodyn.inverse_dynamics(model, q, qd, qdd)
    np.testing.assert_allclose(tau, puma.rne(q, qd, qdd), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(
        robodyn.gravity_torque(model, q), puma.gravload(q), rtol=1e-9, atol=1e-9
    )
    rigid = robodyn.inverse_dynamics(model, q, qd, qdd, actuators=False)
    np.testing.assert_allclose(
        rigid,
        puma.nofriction(True, True).rne(q, qd, qdd) - model.armature * qdd,
        rtol=1e-9,
        atol=1e-9,
    )


# --- the lectures' closed forms --------------------------------------------------------------


def test_planar_2r_lecture_equations():
    """Lecture 003 (errata in seeds/README.md): τ1 = H11 θ̈1 + H12 θ̈2 − h θ̇2² − 2h θ̇1 θ̇2 + G1,
    τ2 = H22 θ̈2 + H12 θ̈1 + h θ̇1² + G2, h = m2 l1 lc2 sin θ2."""
    p = dict(l1=0.8, l2=0.6, lc1=0.35, lc2=0.25, m1=3.0, m2=2.0, I1=0.12, I2=0.07, g=9.81)
    model = robodyn.models.load("planar_2r", **p)
    rng = np.random.default_rng(5)
    q, qd, qdd = rng.uniform(-3, 3, size=(3, 50, 2))
    t1, t2 = q[:, 0], q[:, 1]
    c2 = np.cos(t2)
    h11 = (
        p["m1"] * p["lc1"] ** 2
        + p["I1"]
        + p["I2"]
        + p["m2"] * (p["l1"] ** 2 + p["lc2"] ** 2 + 2 * p["l1"] * p["lc2"] * c2)
    )
    h12 = p["m2"] * (p["lc2"] ** 2 + p["l1"] * p["lc2"] * c2) + p["I2"]
    h22 = p["m2"] * p["lc2"] ** 2 + p["I2"]
    h = p["m2"] * p["l1"] * p["lc2"] * np.sin(t2)
    g1 = p["m1"] * p["lc1"] * p["g"] * np.cos(t1) + p["m2"] * p["g"] * (
        p["lc2"] * np.cos(t1 + t2) + p["l1"] * np.cos(t1)
    )
    g2 = p["m2"] * p["g"] * p["lc2"] * np.cos(t1 + t2)
    tau1 = h11 * qdd[:, 0] + h12 * qdd[:, 1] - h * qd[:, 1] ** 2 - 2 * h * qd[:, 0] * qd[:, 1] + g1
    tau2 = h22 * qdd[:, 1] + h12 * qdd[:, 0] + h * qd[:, 0] ** 2 + g2
    tau = robodyn.inverse_dynamics(model, q, qd, qdd)
    np.testing.assert_allclose(tau, np.stack([tau1, tau2], axis=1), rtol=0, atol=1e-12)


def test_cartesian_2link_closed_form():
    """Lecture 001: B = diag(m1 + m2, m2), G = [(m1 + m2) g0, 0]."""
    model = robodyn.models.load("cartesian_2link", m1=2.5, m2=1.5, g0=9.81)
    rng = np.random.default_rng(6)
    q, qd, qdd = rng.normal(size=(3, 20, 2))
    tau = robodyn.inverse_dynamics(model, q, qd, qdd)
    expect = np.stack([4.0 * qdd[:, 0] + 4.0 * 9.81, 1.5 * qdd[:, 1]], axis=1)
    np.testing.assert_allclose(tau, expect, rtol=0, atol=1e-12)


def test_one_dof_arm_exercise():
    """Lecture 001: J_T θ̈ = Γ − (m g l/2 + M g l) sin θ − k_vis θ̇, J_T = 0.0785 kg m²,
    θ from the hanging position; k_vis is added here as the actuator's viscous friction."""
    base = robodyn.models.load("one_dof_arm")
    a = base.actuators[0]
    model = base.replace(actuators=[Actuator(a.gear_ratio, a.rotor_inertia, viscous=0.02)])
    theta = np.linspace(-np.pi, np.pi, 37)[:, None]
    qd = np.full_like(theta, 0.7)
    qdd = np.full_like(theta, -1.3)
    tau = robodyn.inverse_dynamics(model, theta, qd, qdd)
    expect = 0.0785 * qdd + 3.75 * np.sin(theta) + 0.02 * qd
    np.testing.assert_allclose(tau, expect, rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        robodyn.gravity_torque(model, theta), 3.75 * np.sin(theta), atol=1e-12
    )


# --- actuators ------------------------------------------------------------------------------


def test_actuator_terms(rng):
    base = random_model(rng, 4)
    acts = [
        Actuator(
            gear_ratio=-30.0,
            rotor_inertia=2e-4,
            viscous=0.3,
            coulomb_pos=0.5,
            coulomb_neg=0.8,
            stiffness=12.0,
            rest=0.2,
        )
    ] * 4
    model = base.replace(actuators=acts)
    q, qd, qdd = rng.normal(size=(3, 30, 4))
    qd[0] = 0.0  # Coulomb friction is zero at rest
    rigid = robodyn.inverse_dynamics(model, q, qd, qdd, actuators=False)
    full = robodyn.inverse_dynamics(model, q, qd, qdd)
    coulomb = np.where(qd > 0, 0.5, np.where(qd < 0, -0.8, 0.0))
    expect = rigid + 900 * 2e-4 * qdd + 0.3 * qd + coulomb + 12.0 * (q - 0.2)
    np.testing.assert_allclose(full, expect, rtol=0, atol=1e-12)
    np.testing.assert_allclose(robodyn.motor_torques(model, full), full / -30.0, rtol=1e-15)
    # G(q) is gravity alone (issue 12): the spring is K (q − q_rest), its own term, and
    # the torque that holds q still is G + K (q − q_rest).
    zeros = np.zeros_like(q)
    np.testing.assert_allclose(
        robodyn.gravity_torque(model, q),
        robodyn.inverse_dynamics(model, q, zeros, zeros, actuators=False),
        atol=1e-12,
    )
    np.testing.assert_allclose(
        robodyn.inverse_dynamics(model, q, zeros, zeros),
        robodyn.gravity_torque(model, q) + 12.0 * (q - 0.2),
        atol=1e-12,
    )
    np.testing.assert_allclose(
        robodyn.static_torques(model, q, np.zeros(6), "tool"),
        robodyn.gravity_torque(model, q) + 12.0 * (q - 0.2),
        atol=1e-12,
    )


# --- statics ----------------------------------------------------------------------------------


def test_static_torques_equal_inverse_dynamics_at_rest(rng):
    model = random_model(rng, 7, tree=True)
    q = rng.normal(size=(20, 7))
    wrench = rng.normal(size=(20, 6))
    zeros = np.zeros_like(q)
    st_tau = robodyn.static_torques(model, q, wrench, "tool")
    id_tau = robodyn.inverse_dynamics(model, q, zeros, zeros, f_ext={"tool": -wrench})
    np.testing.assert_allclose(st_tau, id_tau, rtol=0, atol=1e-11)
    jt_f = np.einsum("sji,sj->si", robodyn.jacobian(model, q, "tool"), wrench)
    np.testing.assert_allclose(
        robodyn.static_torques(model, q, wrench, "tool", gravity=np.zeros(3)), jt_f, atol=1e-12
    )


def test_static_torques_gravity_is_a_vector_like_everywhere(rng):
    """Issue 11 item 9: gravity=[0, 0, 0] used to add the model's gravity (a bool there)."""
    model = random_model(rng, 5)
    q = rng.normal(size=5)
    wrench = rng.normal(size=6)
    jt_f = robodyn.jacobian(model, q, "tool").T @ wrench
    for zero in ([0, 0, 0], np.zeros(3)):
        np.testing.assert_allclose(
            robodyn.static_torques(model, q, wrench, "tool", gravity=zero), jt_f, atol=1e-12
        )
    moon = [0.0, 0.0, -1.62]
    np.testing.assert_allclose(
        robodyn.static_torques(model, q, wrench, "tool", gravity=moon),
        jt_f + robodyn.gravity_torque(model, q, gravity=moon),
        atol=1e-12,
    )
    for bad in (True, False, 9.81, "down", [0, 0]):
        with pytest.raises(ValueError, match="gravity must be None"):
            robodyn.static_torques(model, q, wrench, "tool", gravity=bad)


def test_planar_2r_statics_lecture():
    """Lecture 003: τ = Jᵀ F for the planar 2R arm, J from its closed form."""
    model = robodyn.models.load("planar_2r", l1=1.0, l2=0.5)
    t1, t2 = 0.4, -1.1
    fx, fy = 3.0, -2.0
    tau = robodyn.static_torques(model, [t1, t2], [fx, fy, 0, 0, 0, 0], gravity=[0, 0, 0])
    j = np.array(
        [
            [-np.sin(t1) - 0.5 * np.sin(t1 + t2), -0.5 * np.sin(t1 + t2)],
            [np.cos(t1) + 0.5 * np.cos(t1 + t2), 0.5 * np.cos(t1 + t2)],
        ]
    )
    np.testing.assert_allclose(tau, j.T @ [fx, fy], rtol=0, atol=1e-12)


# --- properties -------------------------------------------------------------------------------


@settings(max_examples=30 if not JIT_DISABLED else 5, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 12), tree=st.booleans())
def test_energy_balance_along_a_motion(seed, n, tree):
    """d/dt (T + U) = q̇ᵀ τ for the rigid body: power in equals energy gained.

    T = ½ q̇ᵀ B q̇ with B from unit accelerations of the RNEA; d/dt by central differences
    along q(t) = q0 + q̇ t (q̈ = 0 at t = 0 uses the RNEA's own C q̇ + G).
    """
    rng = np.random.default_rng(seed)
    model = random_model(rng, n, tree=tree)
    q0 = rng.uniform(-np.pi, np.pi, n)
    qd = rng.normal(size=n)
    qdd = rng.normal(size=n)
    zeros = np.zeros(n)

    def mass(q):
        g0 = robodyn.inverse_dynamics(model, q, zeros, zeros, gravity=np.zeros(3), actuators=False)
        return np.stack(
            [
                robodyn.inverse_dynamics(model, q, zeros, e, gravity=np.zeros(3), actuators=False)
                - g0
                for e in np.eye(n)
            ],
            1,
        )

    def energy(t):
        q = q0 + qd * t + 0.5 * qdd * t * t
        v = qd + qdd * t
        pot = sum(-model.mass[i] * (model.gravity @ c) for i, c in enumerate(_coms(model, q)))
        return 0.5 * v @ mass(q) @ v + pot

    dt = 1e-5
    power = qd @ robodyn.inverse_dynamics(model, q0, qd, qdd, actuators=False)
    np.testing.assert_allclose((energy(dt) - energy(-dt)) / (2 * dt), power, rtol=1e-6, atol=1e-6)


def _coms(model, q):
    poses = robodyn.forward_kinematics(model, q)
    return np.einsum("jab,jb->ja", poses[:, :3, :3], model.com) + poses[:, :3, 3]


# --- the batch contract ------------------------------------------------------------------------

FUNCTIONS = {
    "inverse_dynamics": lambda m, q, qd, qdd: robodyn.inverse_dynamics(m, q, qd, qdd),
    "rigid": lambda m, q, qd, qdd: robodyn.inverse_dynamics(m, q, qd, qdd, actuators=False),
    "joint_reactions": lambda m, q, qd, qdd: robodyn.joint_reactions(m, q, qd, qdd),
    "gravity_torque": lambda m, q, qd, qdd: robodyn.gravity_torque(m, q),
    "nonlinear_effects": lambda m, q, qd, qdd: robodyn.nonlinear_effects(m, q, qd),
    "static_torques": lambda m, q, qd, qdd: robodyn.static_torques(m, q, np.ones(6), "tool"),
}


@pytest.mark.parametrize("name", FUNCTIONS)
def test_batch_contract(name, rng):
    f = FUNCTIONS[name]
    model = random_model(rng, 6, tree=True).replace(
        actuators=[Actuator(10.0, 1e-4, 0.1, 0.2, 0.3)] * 6
    )
    count = 8 if JIT_DISABLED else 600
    q, qd, qdd = rng.normal(size=(3, count, 6))
    copies = [a.copy() for a in (q, qd, qdd)]
    batch = f(model, q, qd, qdd)
    for a, b in zip((q, qd, qdd), copies, strict=True):
        np.testing.assert_array_equal(a, b)
    single = np.stack([f(model, q[s], qd[s], qdd[s]) for s in range(count)])
    np.testing.assert_array_equal(batch, single)
    double = f(model, q[:6].reshape(2, 3, 6), qd[:6].reshape(2, 3, 6), qdd[:6].reshape(2, 3, 6))
    np.testing.assert_array_equal(double.reshape(6, *batch.shape[1:]), batch[:6])
    lists = f(model, list(q[0]), list(qd[0]), list(qdd[0]))
    np.testing.assert_array_equal(lists, batch[0])


def test_errors_name_the_argument(rng):
    model = random_model(rng, 3)
    z = np.zeros(3)
    with pytest.raises(ValueError, match=r"qd must have shape \(3,\) or \(\.\.\., 3\)"):
        robodyn.inverse_dynamics(model, z, np.zeros(4), z)
    with pytest.raises(ValueError, match="qdd contains non-finite"):
        robodyn.inverse_dynamics(model, z, z, [0, np.inf, 0])
    with pytest.raises(ValueError, match="qd has leading shape"):
        robodyn.inverse_dynamics(model, np.zeros((2, 3)), np.zeros((5, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"f_ext must have shape \(3, 6\)"):
        robodyn.inverse_dynamics(model, z, z, z, f_ext=np.zeros((2, 6)))
    with pytest.raises(ValueError, match=r"f_ext\['tool'\] must have shape"):
        robodyn.inverse_dynamics(model, z, z, z, f_ext={"tool": np.zeros(3)})
    with pytest.raises(ValueError, match="no frame 'hand'"):
        robodyn.inverse_dynamics(model, z, z, z, f_ext={"hand": np.zeros(6)})
    with pytest.raises(ValueError, match=r"gravity must have shape \(3,\)"):
        robodyn.inverse_dynamics(model, z, z, z, gravity=[0, -9.81])
    with pytest.raises(ValueError, match="reference must be one of"):
        robodyn.joint_reactions(model, z, z, z, reference="base")
    with pytest.raises(ValueError, match=r"wrench must have shape \(6,\)"):
        robodyn.static_torques(model, z, np.zeros(3), "tool")


def test_gravity_argument_overrides_the_model(rng):
    model = random_model(rng, 5)
    q = rng.normal(size=5)
    z = np.zeros(5)
    flipped = robodyn.inverse_dynamics(model, q, z, z, gravity=-model.gravity, actuators=False)
    np.testing.assert_allclose(flipped, -robodyn.gravity_torque(model, q), atol=1e-12)


def test_gravity_torque_equals_pinocchio(robot, rng):
    pin, model, pm, _, cols, pin_q, _ = robot
    q, _, _ = _random_states(model, 16, rng)
    g = robodyn.gravity_torque(model, q)
    data = pm.createData()
    for s in range(16):
        ref = pin.computeGeneralizedGravity(pm, data, pin_q(q[s]))[cols]
        np.testing.assert_allclose(g[s], ref, rtol=1e-10, atol=1e-10)


def test_panda_with_fingers_locked_equals_pinocchio_reduced_model(example_urdf, rng):
    """The fingers made fixed joints (merged at q = 0) equal Pinocchio's buildReducedModel."""
    pin = pytest.importorskip("pinocchio")
    path = example_urdf("panda")
    text = path.read_text()
    for j in ("panda_finger_joint1", "panda_finger_joint2"):
        text = text.replace(
            f'<joint name="{j}" type="prismatic">', f'<joint name="{j}" type="fixed">'
        )
    model = robodyn.load_urdf(text)
    assert model.n == 7
    pm = pin.buildModelFromUrdf(str(path))
    locked = [pm.getJointId("panda_finger_joint1"), pm.getJointId("panda_finger_joint2")]
    reduced = pin.buildReducedModel(pm, locked, np.zeros(pm.nq))
    assert list(reduced.names[1:]) == list(model.joint_names)
    data = reduced.createData()
    q, qd, qdd = _random_states(model, 32, rng)
    tau = robodyn.inverse_dynamics(model, q, qd, qdd, actuators=False)
    b = robodyn.mass_matrix(model, q, actuators=False)
    for s in range(32):
        np.testing.assert_allclose(
            tau[s], pin.rnea(reduced, data, q[s], qd[s], qdd[s]), rtol=1e-10, atol=1e-10
        )
        ref = pin.crba(reduced, data, q[s])
        ref = np.triu(ref) + np.triu(ref, 1).T
        np.testing.assert_allclose(b[s], ref, rtol=1e-10, atol=1e-12)
