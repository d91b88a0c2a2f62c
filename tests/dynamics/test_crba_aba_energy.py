"""Mass matrix (CRBA), direct dynamics (ABA) and energies.

Three ways (DESIGN.md, Tests):

- against Pinocchio 4.1 (``pin.crba``, ``pin.aba`` with and without ``fext``,
  ``pin.computeKineticEnergy``, ``pin.computePotentialEnergy``) on the Panda, UR5,
  Kinova and double-pendulum URDFs of example-robot-data 6.0, each robodyn quantity
  from ONE batched call over ``BATCH`` random states (and 2 ``PARALLEL_THRESHOLD`` for the
  parallel kernel), to 1e-10 relative; and
  with rotor inertias, Pinocchio's ``model.armature`` set to robodyn's N² I_m;
- against the lectures' closed forms: the 2-link Cartesian arm and the 1-DOF arm
  (lecture notes 001), the 2-link planar arm's H11, H12, H22, G1, G2 (lecture notes
  003, with the errata of ``shared/seeds/README.md``);
- by properties over random chains and trees (Hypothesis): B symmetric positive
  definite, ``T = ½ q̇ᵀ B q̇``, ``q̈(τ1) − q̈(τ2) = B⁻¹ (τ1 − τ2)``, ``B q̈(q, 0, 0) =
  −∂U/∂q``, external wrenches equal to joint torques ``Jᵀ f``;

plus the batch contract (a batch equals the loop over its samples, single and double
leading axes, inputs not mutated, shape errors that name the argument).
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import robodyn
from conftest import BATCH, JIT_DISABLED
from random_models import random_model
from robodyn._validate import PARALLEL_THRESHOLD
from robodyn.dynamics.aba import forward_dynamics
from robodyn.dynamics.crba import mass_matrix
from robodyn.dynamics.energy import kinetic_energy, potential_energy
from robodyn.models import planar_2r

ROBOTS = ("panda", "ur5", "kinova", "double_pendulum")
RTOL = 1e-10


def random_actuators(rng, n, friction=True):
    """Random drives: gear ratios 1..100, rotor inertias, friction and springs."""
    return [
        robodyn.Actuator(
            gear_ratio=float(rng.uniform(1.0, 100.0)) * rng.choice([-1.0, 1.0]),
            rotor_inertia=float(rng.uniform(1e-6, 1e-4)),
            viscous=float(rng.uniform(0.0, 2.0)) if friction else 0.0,
            coulomb_pos=float(rng.uniform(0.0, 1.0)) if friction else 0.0,
            coulomb_neg=float(rng.uniform(0.0, 1.0)) if friction else 0.0,
            stiffness=float(rng.uniform(0.0, 20.0)) if friction else 0.0,
            rest=float(rng.uniform(-1.0, 1.0)),
        )
        for _ in range(n)
    ]


def close(actual, expected, rtol=RTOL, scale=1e-12):
    """assert_allclose with rtol and an atol of ``scale`` times the largest |expected|."""
    atol = scale * max(1.0, float(np.abs(expected).max(initial=0.0)))
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=atol)


# ---------------------------------------------------------------------------------------
# Pinocchio on real URDFs (only these tests need it: the closed forms and properties
# below run without Pinocchio)


@pytest.fixture(scope="module")
def pin():
    """Pinocchio, or skip the test that asks for it."""
    return pytest.importorskip("pinocchio")


@dataclass
class Case:
    pin: object  # the pinocchio module
    name: str
    model: robodyn.Model
    pin_model: object
    cols: np.ndarray  # (n,) Pinocchio velocity index of robodyn joint i
    joint_ids: list  # Pinocchio joint id of robodyn joint i
    q: np.ndarray  # (BATCH, n)
    qd: np.ndarray  # (BATCH, n)
    tau: np.ndarray  # (BATCH, n)
    pin_q: np.ndarray  # (BATCH, nq)

    def to_pin(self, x):
        """A (BATCH, n) robodyn velocity-like array in Pinocchio's column order."""
        out = np.empty_like(x)
        out[:, self.cols] = x
        return out

    def from_pin_matrix(self, m):
        """An (nv, nv) Pinocchio matrix in robodyn's joint order."""
        return m[np.ix_(self.cols, self.cols)]


@pytest.fixture(scope="module", params=ROBOTS)
def case(request, example_urdf, pin):
    path = str(example_urdf(request.param))
    model = robodyn.load_urdf(path)
    pm = pin.buildModelFromUrdf(path)
    assert pm.njoints - 1 == model.n and pm.nv == model.n
    joint_ids = [pm.getJointId(nm) for nm in model.joint_names]
    cols = np.array([pm.joints[j].idx_v for j in joint_ids])
    rng = np.random.default_rng(20261212)
    lo = np.where(np.isfinite(model.q_min), model.q_min, -np.pi)
    hi = np.where(np.isfinite(model.q_max), model.q_max, np.pi)
    q = rng.uniform(lo, hi, size=(BATCH, model.n))
    qd = rng.uniform(-2.0, 2.0, size=(BATCH, model.n))
    tau = rng.uniform(-5.0, 5.0, size=(BATCH, model.n))
    pin_q = np.zeros((BATCH, pm.nq))
    for i, j in enumerate(joint_ids):
        a, nq = pm.joints[j].idx_q, pm.joints[j].nq
        if nq == 1:
            pin_q[:, a] = q[:, i]
        else:  # continuous joint (Kinova): (cos θ, sin θ)
            assert nq == 2
            pin_q[:, a] = np.cos(q[:, i])
            pin_q[:, a + 1] = np.sin(q[:, i])
    return Case(pin, request.param, model, pm, cols, joint_ids, q, qd, tau, pin_q)


def with_rotors(case, seed=7):
    """(robodyn model with random rotors, Pinocchio model with the same armature)."""
    rng = np.random.default_rng(seed)
    n = case.model.n
    acts = [
        robodyn.Actuator(
            gear_ratio=float(rng.uniform(10.0, 160.0)),
            rotor_inertia=float(rng.uniform(1e-6, 1e-4)),
        )
        for _ in range(n)
    ]
    model = case.model.replace(actuators=acts)
    pm = case.pin.Model(case.pin_model)
    armature = np.zeros(pm.nv)
    armature[case.cols] = model.armature
    pm.armature = armature
    assert np.all(model.armature > 0)
    return model, pm


def pin_mass_matrices(case, pm, pin_q=None):
    """Pinocchio's B at ``pin_q`` (default the case's states) in robodyn's order."""
    pin_q = case.pin_q if pin_q is None else pin_q
    data = pm.createData()
    out = []
    for qs in pin_q:
        m = case.pin.crba(pm, data, qs)
        m = np.triu(m) + np.triu(m, 1).T  # Pinocchio fills the upper triangle
        out.append(case.from_pin_matrix(m))
    return np.array(out)


def pin_aba(case, pm, fext=None):
    pin = case.pin
    data = pm.createData()
    v, tau = case.to_pin(case.qd), case.to_pin(case.tau)
    out = np.empty((BATCH, case.model.n))
    for s in range(BATCH):
        if fext is None:
            a = pin.aba(pm, data, case.pin_q[s], v[s], tau[s])
        else:
            forces = [pin.Force.Zero() for _ in range(pm.njoints)]  # index 0: universe
            for i, j in enumerate(case.joint_ids):
                forces[j] = pin.Force(fext[s, i, :3], fext[s, i, 3:])
            a = pin.aba(pm, data, case.pin_q[s], v[s], tau[s], forces)
        out[s] = a[case.cols]
    return out


@pytest.mark.skipif(JIT_DISABLED, reason="a parallel-size batch through plain Python")
def test_parallel_batch_mass_matrix_vs_pinocchio(case):
    """A batch large enough for the prange kernel (PARALLEL_THRESHOLD samples and more),
    against Pinocchio sample by sample: the parallel path meets the oracle too."""
    count = 2 * PARALLEL_THRESHOLD
    rng = np.random.default_rng(29)
    picks = rng.integers(0, BATCH, size=count)
    q = case.q[picks] + rng.uniform(-0.05, 0.05, size=(count, case.model.n))
    pin_q = np.zeros((count, case.pin_model.nq))
    for i, j in enumerate(case.joint_ids):
        a, nq = case.pin_model.joints[j].idx_q, case.pin_model.joints[j].nq
        if nq == 1:
            pin_q[:, a] = q[:, i]
        else:  # continuous joint (Kinova): (cos θ, sin θ)
            pin_q[:, a], pin_q[:, a + 1] = np.cos(q[:, i]), np.sin(q[:, i])
    close(
        mass_matrix(case.model, q, actuators=False), pin_mass_matrices(case, case.pin_model, pin_q)
    )


def test_mass_matrix_vs_pinocchio(case):
    b = mass_matrix(case.model, case.q, actuators=False)
    assert b.shape == (BATCH, case.model.n, case.model.n)
    close(b, pin_mass_matrices(case, case.pin_model))


def test_mass_matrix_with_armature_vs_pinocchio(case):
    model, pm = with_rotors(case)
    b = mass_matrix(model, case.q)  # actuators=True
    close(b, pin_mass_matrices(case, pm))
    rigid = mass_matrix(model, case.q, actuators=False)
    close(b - rigid, np.broadcast_to(np.diag(model.armature), b.shape))


def test_forward_dynamics_vs_pinocchio(case):
    qdd = forward_dynamics(case.model, case.q, case.qd, case.tau, actuators=False)
    assert qdd.shape == (BATCH, case.model.n)
    close(qdd, pin_aba(case, case.pin_model), scale=1e-11)


def test_forward_dynamics_is_the_solve_of_pinocchio_crba_and_nle(case):
    """q̈ = B⁻¹ (τ − h) with B = pin.crba and h = pin.nonLinearEffects (C q̇ + G)."""
    pin = case.pin
    pm, data = case.pin_model, case.pin_model.createData()
    v, tau = case.to_pin(case.qd), case.to_pin(case.tau)
    expected = np.empty((BATCH, case.model.n))
    for s in range(BATCH):
        m = pin.crba(pm, data, case.pin_q[s])
        m = np.triu(m) + np.triu(m, 1).T
        h = pin.nonLinearEffects(pm, data, case.pin_q[s], v[s])
        expected[s] = np.linalg.solve(m, tau[s] - h)[case.cols]
    qdd = forward_dynamics(case.model, case.q, case.qd, case.tau, actuators=False)
    close(qdd, expected, rtol=1e-8, scale=1e-9)  # the solve amplifies by cond(B)


def test_forward_dynamics_with_armature_vs_pinocchio(case):
    model, pm = with_rotors(case)
    qdd = forward_dynamics(model, case.q, case.qd, case.tau)  # actuators=True
    close(qdd, pin_aba(case, pm), scale=1e-11)


def test_forward_dynamics_with_external_wrenches_vs_pinocchio(case):
    rng = np.random.default_rng(3)
    fext = rng.uniform(-10.0, 10.0, size=(BATCH, case.model.n, 6))
    fext_copy = fext.copy()
    qdd = forward_dynamics(case.model, case.q, case.qd, case.tau, f_ext=fext, actuators=False)
    np.testing.assert_array_equal(fext, fext_copy)
    close(qdd, pin_aba(case, case.pin_model, fext), scale=1e-11)


def test_kinetic_energy_vs_pinocchio(case):
    pin = case.pin
    pm, data = case.pin_model, case.pin_model.createData()
    v = case.to_pin(case.qd)
    expected = np.array(
        [pin.computeKineticEnergy(pm, data, case.pin_q[s], v[s]) for s in range(BATCH)]
    )
    t = kinetic_energy(case.model, case.q, case.qd, actuators=False)
    assert t.shape == (BATCH,)
    close(t, expected)


def test_potential_energy_vs_pinocchio(case):
    pin = case.pin
    pm, data = case.pin_model, case.pin_model.createData()
    expected = np.array([pin.computePotentialEnergy(pm, data, qs) for qs in case.pin_q])
    u = potential_energy(case.model, case.q, actuators=False)
    assert u.shape == (BATCH,)
    close(u, expected)


# ---------------------------------------------------------------------------------------
# Closed forms from the lectures


def test_cartesian_2link_mass_matrix(rng):
    """Lecture notes 001, two-link Cartesian arm: B = diag(m1 + m2, m2) for every q."""
    model = robodyn.models.load("cartesian_2link")
    m1, m2 = model.mass
    q = rng.uniform(-1.0, 1.0, size=(BATCH, 2))
    b = mass_matrix(model, q)
    np.testing.assert_allclose(
        b, np.broadcast_to(np.diag([m1 + m2, m2]), b.shape), rtol=0, atol=1e-12
    )
    # G = [(m1 + m2) g0, 0]: at rest with τ = 0 the arm falls at −g0 along d1.
    g0 = -model.gravity[2]
    qdd = forward_dynamics(model, q, np.zeros_like(q), np.zeros_like(q))
    np.testing.assert_allclose(qdd, np.broadcast_to([-g0, 0.0], qdd.shape), rtol=0, atol=1e-12)
    np.testing.assert_allclose(potential_energy(model, q), (m1 + m2) * g0 * q[:, 0], atol=1e-12)


PLANAR_2R = {k: p.default for k, p in inspect.signature(planar_2r.build).parameters.items()}


def planar_2r_closed_form(theta, theta_d):
    """Lecture notes 003: H (2, 2), G (2,), U and T of the 2-link planar arm."""
    p = PLANAR_2R
    l1, lc1, lc2, m1, m2, g = p["l1"], p["lc1"], p["lc2"], p["m1"], p["m2"], p["g"]
    i1 = m1 * l1**2 / 12.0 if p["I1"] is None else p["I1"]  # build()'s default rods
    i2 = m2 * p["l2"] ** 2 / 12.0 if p["I2"] is None else p["I2"]
    t1, t2 = theta[..., 0], theta[..., 1]
    c2 = np.cos(t2)
    h11 = m1 * lc1**2 + i1 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + i2
    h12 = m2 * (lc2**2 + l1 * lc2 * c2) + i2
    h22 = m2 * lc2**2 + i2 + 0 * c2
    h = np.stack([np.stack([h11, h12], -1), np.stack([h12, h22], -1)], -2)
    g1 = m1 * lc1 * g * np.cos(t1) + m2 * g * (lc2 * np.cos(t1 + t2) + l1 * np.cos(t1))
    g2 = m2 * g * lc2 * np.cos(t1 + t2)
    u = m1 * g * lc1 * np.sin(t1) + m2 * g * (l1 * np.sin(t1) + lc2 * np.sin(t1 + t2))
    t = 0.5 * np.einsum("...i,...ij,...j->...", theta_d, h, theta_d)
    return h, np.stack([g1, g2], -1), u, t


def test_planar_2r_closed_form(rng):
    model = robodyn.models.load("planar_2r")
    q = rng.uniform(-np.pi, np.pi, size=(BATCH, 2))
    qd = rng.uniform(-3.0, 3.0, size=(BATCH, 2))
    h, g, u, t = planar_2r_closed_form(q, qd)
    np.testing.assert_allclose(mass_matrix(model, q), h, rtol=0, atol=1e-12)
    np.testing.assert_allclose(potential_energy(model, q), u, rtol=0, atol=1e-12)
    np.testing.assert_allclose(kinetic_energy(model, q, qd), t, rtol=0, atol=1e-12)
    # At rest the arm falls with q̈ = −H⁻¹ G.
    qdd = forward_dynamics(model, q, np.zeros_like(q), np.zeros_like(q))
    np.testing.assert_allclose(qdd, np.linalg.solve(h, -g[..., None])[..., 0], atol=1e-11)


def test_one_dof_arm():
    """Lecture notes 001, 1-DOF arm: Itot = Im + Iarm + M l² = 0.0785 kg·m², Itot θ̈ =
    Γ − 3.75 sin θ (SetParams1Arm.m numbers; see robodyn.models.one_dof_arm)."""
    model = robodyn.models.load("one_dof_arm")
    theta = np.linspace(-np.pi, np.pi, 13)[:, None]
    np.testing.assert_allclose(mass_matrix(model, theta), 0.0785, rtol=0, atol=1e-15)
    np.testing.assert_allclose(
        mass_matrix(model, theta, actuators=False), 0.0775, rtol=0, atol=1e-15
    )
    zero = np.zeros_like(theta)
    qdd = forward_dynamics(model, theta, zero, zero)
    np.testing.assert_allclose(qdd, -3.75 * np.sin(theta) / 0.0785, rtol=1e-13, atol=1e-13)
    qdd = forward_dynamics(model, theta, zero, zero + 1.0, actuators=False)
    np.testing.assert_allclose(qdd, (1.0 - 3.75 * np.sin(theta)) / 0.0775, rtol=1e-13)
    np.testing.assert_allclose(
        potential_energy(model, theta), -3.75 * np.cos(theta[:, 0]), rtol=0, atol=1e-14
    )
    qd = np.full((13, 1), 2.0)
    np.testing.assert_allclose(kinetic_energy(model, theta, qd), 0.5 * 0.0785 * 4.0, rtol=1e-14)
    np.testing.assert_allclose(
        kinetic_energy(model, theta, qd, actuators=False), 0.5 * 0.0775 * 4.0, rtol=1e-14
    )


def test_passive_torques_enter_forward_dynamics(rng):
    """With the drives, q̈ = (τ − F_v q̇ − F_s sign(q̇) − K (q − q_rest) − G) / Itot."""
    acts = [
        robodyn.Actuator(
            gear_ratio=3.0,
            rotor_inertia=1e-4,
            viscous=0.3,
            coulomb_pos=0.2,
            coulomb_neg=0.5,
            stiffness=4.0,
            rest=0.1,
        )
    ]
    model = robodyn.models.load("one_dof_arm").replace(actuators=acts)
    itot = 0.0775 + 9.0 * 1e-4
    q = rng.uniform(-3.0, 3.0, size=(BATCH, 1))
    qd = rng.uniform(-2.0, 2.0, size=(BATCH, 1))
    qd[:5] = 0.0  # Coulomb friction is 0 at q̇ = 0
    tau = rng.uniform(-5.0, 5.0, size=(BATCH, 1))
    coulomb = np.where(qd > 0, 0.2, np.where(qd < 0, -0.5, 0.0))
    passive = 0.3 * qd + coulomb + 4.0 * (q - 0.1)
    expected = (tau - passive - 3.75 * np.sin(q)) / itot
    np.testing.assert_allclose(forward_dynamics(model, q, qd, tau), expected, rtol=1e-12)
    np.testing.assert_allclose(
        potential_energy(model, q),
        -3.75 * np.cos(q[:, 0]) + 0.5 * 4.0 * (q[:, 0] - 0.1) ** 2,
        rtol=1e-13,
        atol=1e-14,
    )
    np.testing.assert_allclose(
        potential_energy(model, q, actuators=False), -3.75 * np.cos(q[:, 0]), atol=1e-14
    )


def test_gravity_argument(rng):
    model = random_model(rng, 5, tree=True)
    q, qd, tau = rng.uniform(-2.0, 2.0, size=(3, 4, model.n))
    g = np.array([1.0, -2.0, 3.0])
    np.testing.assert_array_equal(
        forward_dynamics(model, q, qd, tau, gravity=g),
        forward_dynamics(model.replace(gravity=g), q, qd, tau),
    )
    np.testing.assert_array_equal(
        forward_dynamics(model, q, qd, tau, gravity=None),
        forward_dynamics(model, q, qd, tau, gravity=model.gravity),
    )
    np.testing.assert_allclose(
        forward_dynamics(model, q, 0 * qd, 0 * tau, gravity=[0, 0, 0]), 0.0, atol=0
    )
    with pytest.raises(ValueError, match=r"gravity must have shape \(3,\), got shape \(2,\)"):
        forward_dynamics(model, q, qd, tau, gravity=[0.0, 1.0])


# ---------------------------------------------------------------------------------------
# Properties over random chains and trees


def _random_case(seed, n, tree, friction=True):
    rng = np.random.default_rng(seed)
    model = random_model(rng, n, tree=tree)
    model = model.replace(actuators=random_actuators(rng, n, friction))
    q = rng.uniform(-np.pi, np.pi, size=(4, n))
    qd = rng.uniform(-2.0, 2.0, size=(4, n))
    return rng, model, q, qd


PROPERTY = settings(max_examples=8 if JIT_DISABLED else 40, deadline=None)
CASES = dict(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 12), tree=st.booleans())


@PROPERTY
@given(**CASES)
def test_mass_matrix_symmetric_positive_definite(seed, n, tree):
    _, model, q, _ = _random_case(seed, n, tree)
    for actuators in (False, True):
        b = mass_matrix(model, q, actuators=actuators)
        np.testing.assert_array_equal(b, np.swapaxes(b, -1, -2))  # exactly symmetric
        assert np.all(np.linalg.eigvalsh(b) > 0)
        np.linalg.cholesky(b)
    np.testing.assert_allclose(
        mass_matrix(model, q) - mass_matrix(model, q, actuators=False),
        np.broadcast_to(np.diag(model.armature), (4, n, n)),
        rtol=1e-12,
        atol=1e-12,
    )


@PROPERTY
@given(**CASES)
def test_kinetic_energy_is_half_qd_b_qd(seed, n, tree):
    _, model, q, qd = _random_case(seed, n, tree)
    for actuators in (False, True):
        b = mass_matrix(model, q, actuators=actuators)
        expected = 0.5 * np.einsum("si,sij,sj->s", qd, b, qd)
        np.testing.assert_allclose(
            kinetic_energy(model, q, qd, actuators=actuators), expected, rtol=1e-11
        )


@PROPERTY
@given(**CASES)
def test_forward_dynamics_is_linear_in_tau_through_b_inverse(seed, n, tree):
    """q̈(τ1) − q̈(τ2) = B⁻¹ (τ1 − τ2): velocity, gravity and passive torques (which
    depend on q and q̇ only, Coulomb friction included) cancel."""
    rng, model, q, qd = _random_case(seed, n, tree)
    tau1, tau2 = rng.uniform(-5.0, 5.0, size=(2, 4, n))
    for actuators in (False, True):
        b = mass_matrix(model, q, actuators=actuators)
        diff = forward_dynamics(model, q, qd, tau1, actuators=actuators) - forward_dynamics(
            model, q, qd, tau2, actuators=actuators
        )
        expected = np.linalg.solve(b, (tau1 - tau2)[..., None])[..., 0]
        close(diff, expected, rtol=1e-7, scale=1e-9)
        # The better-conditioned residual form: B Δq̈ = Δτ.
        close(np.einsum("sij,sj->si", b, diff), tau1 - tau2, rtol=1e-9, scale=1e-10)


@PROPERTY
@given(**CASES)
def test_gravity_torque_is_potential_gradient(seed, n, tree):
    """At rest, B q̈(q, 0, 0) = −∂U/∂q (gravity and springs; central differences)."""
    _, model, q, _ = _random_case(seed, n, tree)
    zero = np.zeros_like(q)
    for actuators in (False, True):
        torque = np.einsum(
            "sij,sj->si",
            mass_matrix(model, q, actuators=actuators),
            forward_dynamics(model, q, zero, zero, actuators=actuators),
        )
        h = 1e-6
        steps = h * np.eye(n)
        up = potential_energy(model, q[:, None, :] + steps, actuators=actuators)  # (4, n)
        down = potential_energy(model, q[:, None, :] - steps, actuators=actuators)
        np.testing.assert_allclose(torque, -(up - down) / (2 * h), rtol=0, atol=1e-6)


@PROPERTY
@given(**CASES)
def test_external_wrench_is_a_joint_torque(seed, n, tree):
    """A wrench f_i on body i (its frame) acts as τ = J_iᵀ f_i, J_i the body's "local"
    Jacobian at its origin (robodyn.jacobian, rows [v; ω] in body axes)."""
    rng, model, q, qd = _random_case(seed, n, tree)
    tau = rng.uniform(-5.0, 5.0, size=(4, n))
    fext = rng.uniform(-3.0, 3.0, size=(4, n, 6))
    fext[:, rng.random(n) < 0.3] = 0.0  # some bodies without a wrench
    equivalent = tau.copy()
    for i in range(n):
        jac = robodyn.jacobian(model, q, f"body{i}", reference="local")  # (4, 6, n)
        equivalent += np.einsum("skj,sk->sj", jac, fext[:, i])
    close(
        forward_dynamics(model, q, qd, tau, f_ext=fext),
        forward_dynamics(model, q, qd, equivalent),
        rtol=1e-9,
        scale=1e-10,
    )


@PROPERTY
@given(**CASES)
def test_frame_wrench_is_a_joint_torque(seed, n, tree):
    """{frame: h}, h world-aligned at the frame origin, acts as τ = J_frameᵀ h
    (robodyn.jacobian with reference "world")."""
    rng, model, q, qd = _random_case(seed, n, tree)
    tau = rng.uniform(-5.0, 5.0, size=(4, n))
    h = rng.uniform(-3.0, 3.0, size=(4, 6))
    jac = robodyn.jacobian(model, q, "tool", reference="world")  # (4, 6, n)
    close(
        forward_dynamics(model, q, qd, tau, f_ext={"tool": h}),
        forward_dynamics(model, q, qd, tau + np.einsum("skj,sk->sj", jac, h)),
        rtol=1e-9,
        scale=1e-10,
    )


# ---------------------------------------------------------------------------------------
# The batch contract

FUNCTIONS = {
    "mass_matrix": (lambda m, q, qd, tau: mass_matrix(m, q), 1),
    "mass_matrix_rigid": (lambda m, q, qd, tau: mass_matrix(m, q, actuators=False), 1),
    "forward_dynamics": (lambda m, q, qd, tau: forward_dynamics(m, q, qd, tau), 3),
    "forward_dynamics_rigid": (
        lambda m, q, qd, tau: forward_dynamics(m, q, qd, tau, actuators=False, gravity=[1, 2, 3]),
        3,
    ),
    "kinetic_energy": (lambda m, q, qd, tau: kinetic_energy(m, q, qd), 2),
    "potential_energy": (lambda m, q, qd, tau: potential_energy(m, q), 1),
}


@pytest.fixture
def contract_model(rng):
    model = random_model(rng, 7, tree=True)
    return model.replace(actuators=random_actuators(rng, 7))


@pytest.mark.parametrize("name", FUNCTIONS)
def test_batch_contract(name, contract_model, rng):
    f, _ = FUNCTIONS[name]
    model = contract_model
    # Large enough to take the parallel path (robodyn._validate.PARALLEL_THRESHOLD).
    count = 8 if JIT_DISABLED else 600
    q, qd, tau = rng.uniform(-3.0, 3.0, size=(3, count, model.n))
    qd[:3] = 0.0
    copies = [x.copy() for x in (q, qd, tau)]
    batch = f(model, q, qd, tau)
    for x, y in zip((q, qd, tau), copies, strict=True):
        np.testing.assert_array_equal(x, y)  # inputs are not mutated
    single = np.stack([f(model, q[s], qd[s], tau[s]) for s in range(count)])
    np.testing.assert_array_equal(batch, single)
    assert f(model, q[0], qd[0], tau[0]).shape == batch.shape[1:]
    assert isinstance(f(model, q[0], qd[0], tau[0]), np.ndarray)
    double = f(model, *(x[:6].reshape(2, 3, model.n) for x in (q, qd, tau)))
    assert double.shape == (2, 3, *batch.shape[1:])
    np.testing.assert_array_equal(double.reshape(6, *batch.shape[1:]), batch[:6])
    # Non-contiguous, list and integer input are accepted.
    fortran = f(model, *(np.asfortranarray(x[:5]) for x in (q, qd, tau)))
    np.testing.assert_array_equal(fortran, batch[:5])
    np.testing.assert_array_equal(f(model, q[0].tolist(), qd[0].tolist(), tau[0]), batch[0])
    zeros = np.zeros(model.n, dtype=int)
    assert np.all(np.isfinite(f(model, zeros, zeros, zeros)))


def test_batch_contract_with_external_wrenches(contract_model, rng):
    model = contract_model
    count = 8 if JIT_DISABLED else 600
    q, qd, tau = rng.uniform(-3.0, 3.0, size=(3, count, model.n))
    fext = rng.uniform(-3.0, 3.0, size=(count, model.n, 6))
    copy = fext.copy()
    batch = forward_dynamics(model, q, qd, tau, f_ext=fext)
    np.testing.assert_array_equal(fext, copy)
    single = np.stack(
        [forward_dynamics(model, q[s], qd[s], tau[s], f_ext=fext[s]) for s in range(count)]
    )
    np.testing.assert_array_equal(batch, single)
    double = forward_dynamics(
        model,
        *(x[:6].reshape(2, 3, model.n) for x in (q, qd, tau)),
        f_ext=fext[:6].reshape(2, 3, model.n, 6),
    )
    np.testing.assert_array_equal(double.reshape(6, model.n), batch[:6])
    # Zero wrenches change nothing.
    np.testing.assert_array_equal(
        forward_dynamics(model, q, qd, tau, f_ext=np.zeros((count, model.n, 6))),
        forward_dynamics(model, q, qd, tau),
    )


@pytest.mark.parametrize("name", FUNCTIONS)
def test_shape_errors_name_the_argument(name, rng):
    f, nargs = FUNCTIONS[name]
    model = random_model(rng, 7)
    good = np.zeros(7)
    for k, arg in enumerate(("q", "qd", "tau")[:nargs]):
        args = [good, good, good]
        args[k] = np.zeros(3)
        with pytest.raises(
            ValueError, match=rf"{arg} must have shape \(7,\) or \(\.\.\., 7\).*got shape \(3,\)"
        ):
            f(model, *args)
        for bad in ([0.0, np.nan, 0, 0, 0, 0, 0], np.array([0, 0, 0, 0, 0, 0, np.inf])):
            args[k] = bad  # a list (general path) and a float64 vector (fast path)
            with pytest.raises(ValueError, match=f"{arg} contains non-finite"):
                f(model, *args)
        if k > 0:
            args[k] = np.zeros((2, 7))
            with pytest.raises(ValueError, match=rf"{arg} has leading shape \(2,\) but q has"):
                f(model, *args)


def test_f_ext_errors_name_the_argument(rng):
    """The checks are robodyn.dynamics.rnea.body_wrenches', shared with inverse_dynamics."""
    model = random_model(rng, 4)
    q = np.zeros((5, 4))
    with pytest.raises(
        ValueError, match=r"f_ext must have shape \(5, 4, 6\).*got shape \(5, 4, 3\)"
    ):
        forward_dynamics(model, q, q, q, f_ext=np.zeros((5, 4, 3)))
    with pytest.raises(ValueError, match=r"f_ext must have shape \(4, 6\).*got shape \(1, 4, 6\)"):
        forward_dynamics(model, q[0], q[0], q[0], f_ext=np.zeros((1, 4, 6)))
    with pytest.raises(ValueError, match="f_ext contains non-finite"):
        forward_dynamics(model, q, q, q, f_ext=np.full((5, 4, 6), np.inf))
    with pytest.raises(ValueError, match=r"f_ext\['tool'\] must have shape"):
        forward_dynamics(model, q, q, q, f_ext={"tool": np.zeros(3)})
    with pytest.raises(ValueError, match="no frame 'hand'"):
        forward_dynamics(model, q, q, q, f_ext={"hand": np.zeros(6)})


@pytest.mark.skipif(JIT_DISABLED, reason="10^5 samples through the plain-Python kernels")
def test_hundred_thousand_states_in_one_call(rng):
    model = random_model(rng, 7)
    q, qd, tau = rng.uniform(-3.0, 3.0, size=(3, 100_000, model.n))
    qdd = forward_dynamics(model, q, qd, tau)
    b = mass_matrix(model, q)
    for s in rng.integers(0, 100_000, size=20):
        np.testing.assert_array_equal(qdd[s], forward_dynamics(model, q[s], qd[s], tau[s]))
        np.testing.assert_array_equal(b[s], mass_matrix(model, q[s]))
