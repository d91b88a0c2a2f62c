"""The elastic-joint model: construction, direct dynamics, energy, equilibrium, resonance.

Oracles: the reduced elastic-joint model's two equations (Spong 1987,
doi:10.1115/1.3143860; damping as in De Luca & Book, Springer Handbook of Robotics,
"Flexible robots"), written out in the tests for the lectures' 1-DOF arm (lecture notes
001, SetParams1Arm.m: I_link = Iarm + M l² = 0.0775 kg·m², G(q) = (m l/2 + M l) g sin q
= 3.75 sin q N·m) and checked with robodyn's RNEA (an independent algorithm from the
ABA the direct model uses) on the PUMA 560; the two-mass oscillator's closed form
ω² = K (1/J_m + 1/I_link); the generalised eigenproblem S v = ω² M v solved in the
tests by NumPy / SciPy with ∂G/∂q by central differences.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import scipy.linalg

import robodyn
from robodyn.dynamics.elastic import (
    ElasticModel,
    elastic_energy,
    elastic_equilibrium,
    elastic_forward_dynamics,
    elastic_model,
)
from robodyn.dynamics.elastic_modes import resonance
from robodyn.model import Actuator
from robodyn.models import load, one_dof_arm

I_LINK = 150e-4 + 1.0 * 0.25**2  # Iarm + M l² (lecture notes 001), kg·m²
K_GRAV = 3.75  # (m l/2 + M l) g, N·m (lecture notes 001)
GEAR, IM = 10.0, 10e-4  # a gear ratio of 10 on the lecture's rotor: J_m = N² Im = 0.1
J_M = GEAR**2 * IM
K_VIS, F_C = 0.02, 0.05  # joint-side viscous (N·m·s/rad) and Coulomb (N·m) friction


def one_dof(coulomb=F_C):
    m = one_dof_arm.build(n=GEAR, k_vis=K_VIS)
    a = m.actuators[0]
    return m.replace(actuators=[Actuator(a.gear_ratio, a.rotor_inertia, a.viscous, coulomb)])


def puma(friction=True):
    p = load("puma560")
    if friction:
        return p
    return p.replace(
        actuators=[Actuator(gear_ratio=a.gear_ratio, rotor_inertia=a.rotor_inertia)
                   for a in p.actuators]
    )  # fmt: skip


# --------------------------------------------------------------------------- the model


def test_model_attributes_read_only_and_picklable():
    m = one_dof()
    em = elastic_model(m, stiffness=500.0, damping=[0.3])
    assert em.rigid is m and em.n == 1 and em.name == "one_dof_arm"
    np.testing.assert_array_equal(em.stiffness, [500.0])
    np.testing.assert_array_equal(em.damping, [0.3])
    np.testing.assert_allclose(em.motor_inertia, [J_M], rtol=1e-15)
    for a in (em.stiffness, em.damping, em.motor_inertia):
        with pytest.raises(ValueError):
            a[0] = 1.0
    with pytest.raises(AttributeError):
        em.stiffness = np.ones(1)
    back = pickle.loads(pickle.dumps(em))
    assert isinstance(back, ElasticModel)
    np.testing.assert_array_equal(back.stiffness, em.stiffness)
    np.testing.assert_array_equal(back.rigid.packed, m.packed)


def test_joint_without_rotor_inertia_is_a_model_error_naming_it():
    panda = load("panda")  # no rotor inertia in its description
    with pytest.raises(robodyn.ModelError, match=r"panda_joint1.*rotor"):
        elastic_model(panda, stiffness=1e4)


@pytest.mark.parametrize(
    ("kw", "pattern"),
    [
        ({"stiffness": 0.0}, r"stiffness must be finite and > 0.*joint1"),
        ({"stiffness": -1.0}, r"stiffness must be finite and > 0"),
        ({"stiffness": np.inf}, r"stiffness must be finite"),
        (
            {"stiffness": [1.0, 2.0]},
            r"stiffness must be a number or shape \(1,\), got",
        ),
        ({"stiffness": "stiff"}, r"stiffness must be"),
        ({"stiffness": 1.0, "damping": -0.1}, r"damping must be finite and >= 0.*joint1"),
        ({"stiffness": 1.0, "damping": np.nan}, r"damping must be finite"),
    ],
)
def test_bad_stiffness_and_damping_are_value_errors_naming_them(kw, pattern):
    with pytest.raises(ValueError, match=pattern):
        elastic_model(one_dof(), **kw)


def test_not_a_model_is_refused():
    with pytest.raises(ValueError, match="robodyn.Model"):
        elastic_model("arm", stiffness=1.0)
    with pytest.raises(ValueError, match="emodel must be an ElasticModel"):
        elastic_forward_dynamics(one_dof(), [0.0], [0.0], [0.0], [0.0], [0.0])


# --------------------------------------------------------------------------- direct model


@pytest.mark.parametrize("thd", [0.7, -0.4, 0.0])
def test_one_dof_forward_dynamics_against_the_two_equations(thd):
    """I q̈ + 3.75 sin q = τ_J; J_m θ̈ + k_vis θ̇ + F_c sign(θ̇) + τ_J = τ (test-written)."""
    k, d = 800.0, 0.5
    em = elastic_model(one_dof(), stiffness=k, damping=d)
    q, qd, th, tau = 0.4, -0.3, 0.43, 2.5
    qdd, thdd = elastic_forward_dynamics(em, [q], [qd], [th], [thd], [tau])
    tau_j = k * (th - q) + d * (thd - qd)
    np.testing.assert_allclose(qdd, [(tau_j - K_GRAV * np.sin(q)) / I_LINK], rtol=1e-12)
    motor = (tau - tau_j - K_VIS * thd - F_C * np.sign(thd)) / J_M
    np.testing.assert_allclose(thdd, [motor], rtol=1e-12)
    # The regularised Coulomb law (what simulate integrates): F_c tanh(θ̇ / v_eps).
    _, thdd_r = elastic_forward_dynamics(em, [q], [qd], [th], [thd], [tau], v_eps=0.1)
    motor_r = (tau - tau_j - K_VIS * thd - F_C * np.tanh(thd / 0.1)) / J_M
    np.testing.assert_allclose(thdd_r, [motor_r], rtol=1e-12)


def test_multi_joint_equations_hold_with_rnea():
    """PUMA 560 with its friction: ID(q, q̇, q̈) (bodies) + K_s (q − q_rest) = τ_J and the
    motor equation, q̈ and θ̈ from the direct model, on a batch (3, 2, 6)."""
    p = puma()
    k = np.array([3e3, 4e3, 2e3, 300.0, 200.0, 100.0])
    d = np.array([2.0, 3.0, 1.0, 0.1, 0.1, 0.05])
    em = elastic_model(p, stiffness=k, damping=d)
    rng = np.random.default_rng(7)
    q, qd, th, thd, tau = (rng.uniform(-1, 1, (3, 2, 6)) for _ in range(5))
    qdd, thdd = elastic_forward_dynamics(em, q, qd, th, thd, tau)
    assert qdd.shape == thdd.shape == (3, 2, 6)
    tau_j = k * (th - q) + d * (thd - qd)
    link = robodyn.inverse_dynamics(p, q, qd, qdd, actuators=False)
    np.testing.assert_allclose(link, tau_j, rtol=1e-9, atol=1e-9 * np.abs(tau_j).max())
    fric = p.viscous * thd + np.where(thd > 0, p.coulomb_pos, -p.coulomb_neg)
    np.testing.assert_allclose(p.armature * thdd + fric + tau_j, tau, rtol=1e-12, atol=1e-12)
    one = elastic_forward_dynamics(em, q[1, 0], qd[1, 0], th[1, 0], thd[1, 0], tau[1, 0])
    np.testing.assert_array_equal(one[0], qdd[1, 0])  # a batch equals its samples


def test_rigid_limit_the_two_equations_add_up():
    """At θ = q, θ̇ = q̇ with equal accelerations the sum is the rigid model with its
    actuators: (B + J_m) q̈ + c + g + F + K_s = τ (robodyn's inverse_dynamics)."""
    p = puma()
    em = elastic_model(p, stiffness=1e3)
    rng = np.random.default_rng(3)
    q, qd, tau = (rng.uniform(-1, 1, 6) for _ in range(3))
    qdd, thdd = elastic_forward_dynamics(em, q, qd, q, qd, tau)
    rigid_id = robodyn.inverse_dynamics(p, q, qd, qdd, actuators=True)
    # The rigid model's τ for q̈ differs from τ by J_m (q̈ − θ̈) alone.
    np.testing.assert_allclose(rigid_id + p.armature * (thdd - qdd), tau, atol=1e-10)


def test_bad_state_shapes_name_the_argument():
    em = elastic_model(one_dof(), stiffness=1.0)
    with pytest.raises(ValueError, match="motor_q"):
        elastic_forward_dynamics(em, [0.0], [0.0], [0.0, 1.0], [0.0], [0.0])
    with pytest.raises(ValueError, match="tau"):
        elastic_forward_dynamics(em, [0.0], [0.0], [0.0], [0.0], np.zeros((2, 1)))
    with pytest.raises(ValueError, match="motor_qd"):
        elastic_energy(em, [0.0], [0.0], [0.0], [np.nan])


# --------------------------------------------------------------------------- energy, rest


def test_energy_terms_one_dof():
    """T = ½ I q̇² + ½ J_m θ̇²; U = −3.75 cos q + ½ K (θ − q)² (0 at the base origin's
    height: the CoM hangs at −(m l/2 + M l)/(m + M) · cos q)."""
    em = elastic_model(one_dof(), stiffness=900.0)
    e = elastic_energy(em, [0.3], [0.2], [0.35], [-0.1])
    np.testing.assert_allclose(e.kinetic, 0.5 * I_LINK * 0.04 + 0.5 * J_M * 0.01, rtol=1e-12)
    pot = -K_GRAV * np.cos(0.3) + 0.5 * 900.0 * 0.05**2
    np.testing.assert_allclose(e.potential, pot, rtol=1e-12)
    np.testing.assert_allclose(e.energy, e.kinetic + e.potential, rtol=1e-15)


def test_equilibrium_holds_the_links_at_rest():
    p = puma()
    em = elastic_model(p, stiffness=np.linspace(500.0, 3e3, 6))
    q = np.array([[0.1, -0.5, 0.3, 0.2, -0.4, 0.1], [0.0, 0.3, -0.2, 0.0, 0.5, 0.0]])
    th = elastic_equilibrium(em, q)
    assert th.shape == (2, 6)
    zero = np.zeros_like(q)
    qdd, thdd = elastic_forward_dynamics(em, q, zero, th, zero, em.stiffness * (th - q))
    np.testing.assert_allclose(qdd, 0.0, atol=1e-9)
    np.testing.assert_allclose(thdd, 0.0, atol=1e-9)


# --------------------------------------------------------------------------- resonance


def test_one_dof_resonance_closed_form_without_gravity():
    """ω = √(K (1/J_m + 1/I_link)): the two-mass oscillator (the issue's acceptance)."""
    k = 800.0
    modes = resonance(elastic_model(one_dof(), stiffness=k), [0.4], gravity=np.zeros(3))
    expected = np.sqrt(k * (1.0 / J_M + 1.0 / I_LINK))
    np.testing.assert_allclose(modes.first, expected, rtol=1e-12)
    np.testing.assert_allclose(modes.omega[1], expected, rtol=1e-12)
    assert abs(modes.omega[0]) < 1e-6 * expected  # the rigid-body mode
    np.testing.assert_allclose(modes.frequency, modes.omega / (2 * np.pi), rtol=1e-15)
    np.testing.assert_allclose(modes.first_frequency, expected / (2 * np.pi), rtol=1e-12)


@pytest.mark.parametrize("q", [0.0, 0.4, 2.5])
def test_one_dof_resonance_with_gravity(q):
    """The eigenvalues of M⁻¹ S, M = diag(I, J_m), S = [[K + 3.75 cos q, −K], [−K, K]]."""
    k = 800.0
    modes = resonance(elastic_model(one_dof(), stiffness=k), [q])
    m = np.diag([I_LINK, J_M])
    s = np.array([[k + K_GRAV * np.cos(q), -k], [-k, k]])
    lam = np.sort(np.linalg.eigvals(np.linalg.solve(m, s)).real)
    np.testing.assert_allclose(modes.eigenvalues, lam, rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(modes.omega, np.sign(lam) * np.sqrt(np.abs(lam)), rtol=1e-10)


def test_puma_resonance_against_scipy_generalised_eigenproblem():
    """S from central differences of gravity_torque (step 1e-6), M from the bodies' B and
    J_m; SciPy's eigh(S, M). Mode shapes mass-normalised and S v = ω² M v."""
    p = puma()
    k = np.array([3e3, 4e3, 2e3, 300.0, 200.0, 100.0])
    em = elastic_model(p, stiffness=k)
    q = np.array([0.1, -0.5, 0.3, 0.2, -0.4, 0.1])
    h = 1e-6
    dg = np.empty((6, 6))
    for j in range(6):
        e = np.zeros(6)
        e[j] = h
        dg[:, j] = (robodyn.gravity_torque(p, q + e) - robodyn.gravity_torque(p, q - e)) / (2 * h)
    big_k = np.diag(k)
    s = np.block([[big_k + 0.5 * (dg + dg.T), -big_k], [-big_k, big_k]])
    m = scipy.linalg.block_diag(robodyn.mass_matrix(p, q, actuators=False), np.diag(p.armature))
    lam = scipy.linalg.eigh(s, m, eigvals_only=True)
    modes = resonance(em, q)
    np.testing.assert_allclose(modes.eigenvalues, lam, rtol=1e-6, atol=1e-6 * lam.max())
    v = modes.shapes
    np.testing.assert_allclose(v.T @ m @ v, np.eye(12), atol=1e-10)
    np.testing.assert_allclose(s @ v, m @ v * modes.eigenvalues, atol=1e-6 * lam.max())
    batch = resonance(em, np.stack([q, q]))
    assert batch.omega.shape == (2, 12) and batch.first.shape == (2,)
    np.testing.assert_allclose(batch.omega[1], modes.omega, rtol=1e-14)
    assert modes.first == modes.omega[6]
