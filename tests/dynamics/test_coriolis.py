"""The Coriolis matrix C(q, q̇): Christoffel symbols of an independently built B(q),
Ḃ − 2C skew-symmetric, Pinocchio on real URDFs, the lectures' closed forms, and the
batch contract.

The reference B(q) here is the lectures' Lagrange form (lecture notes 002, eq. 19),
``B = Σ_i m_i J_pᵢᵀ J_pᵢ + J_oᵢᵀ R_i I_i R_iᵀ J_oᵢ``, from ``robodyn.com_jacobians``
and ``robodyn.forward_kinematics`` only (already checked against Pinocchio by
tests/kinematics/test_pinocchio_oracle.py); its derivatives are central finite
differences, so nothing here shares code with the kernel under test.
"""

from __future__ import annotations

import inspect

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import robodyn
from conftest import BATCH, JIT_DISABLED
from random_models import random_model
from robodyn.dynamics.coriolis import coriolis_matrix
from robodyn.models import planar_2r

# Fourth-order central differences: truncation O(h⁴) ~1e-12 and rounding ~eps |B| / h
# ~1e-11 relative, so even random chains with |B| ~ 300 stay far inside FD_ATOL (the
# second-order formula's h² error reached 1e-6 there).
FD_STEP = 1e-3
FD_ATOL = 1e-6


def mass_matrix(model, q):
    """B(q) ``(..., n, n)`` by the Lagrange formula (independent of the dynamics code)."""
    jac = robodyn.com_jacobians(model, q)  # (..., n, 6, n)
    rot = robodyn.forward_kinematics(model, q)[..., :3, :3]
    inertia_world = rot @ model.inertia @ np.swapaxes(rot, -1, -2)
    jp, jo = jac[..., :3, :], jac[..., 3:, :]
    return np.einsum("i,...iak,...ial->...kl", model.mass, jp, jp) + np.einsum(
        "...iak,...iab,...ibl->...kl", jo, inertia_world, jo
    )


def derivative(model, q, step):
    """dB(q + t step)/dt at t = 0 (fourth-order central difference, unit t-step); ``step``
    (..., n) gives one derivative per leading index."""
    b = [mass_matrix(model, q + k * step) for k in (-2.0, -1.0, 1.0, 2.0)]
    return (b[0] - 8.0 * b[1] + 8.0 * b[2] - b[3]) / 12.0


def christoffel_coriolis(model, q, qd, h=FD_STEP):
    """C (n, n) from the Christoffel symbols of finite-difference ∂B/∂q (lecture 002).

    ``C_kj = Σ_i c_ijk q̇_i``, ``c_ijk = ½ (∂B_kj/∂q_i + ∂B_ki/∂q_j − ∂B_ij/∂q_k)``.
    """
    db = derivative(model, q, h * np.eye(model.n)) / h
    # db[i, a, b] = ∂B_ab/∂q_i; c[i, j, k] = c_ijk
    c = 0.5 * (np.einsum("ikj->ijk", db) + np.einsum("jki->ijk", db) - np.einsum("kij->ijk", db))
    return np.einsum("ijk,i->kj", c, qd)


def b_dot(model, q, qd, h=FD_STEP):
    """Ḃ = dB/dt along q̇, by a central difference in time."""
    h = h / max(1.0, float(np.linalg.norm(qd)))  # a step of at most h in q
    return derivative(model, q, h * qd) / h


# ---------------------------------------------------------------------------------------
# Properties on random chains and trees (Hypothesis for models and states)

model_seeds = st.integers(0, 2**32 - 1)
sizes = st.integers(1, 12)
EXAMPLES = 8 if JIT_DISABLED else 40


def _random_case(seed, n, tree):
    rng = np.random.default_rng(seed)
    model = random_model(rng, n, tree=tree)
    return model, rng.uniform(-np.pi, np.pi, size=n), rng.normal(size=n), rng


@settings(max_examples=EXAMPLES, deadline=None)
@given(seed=model_seeds, n=sizes, tree=st.booleans())
def test_matches_christoffel_symbols_of_mass_matrix(seed, n, tree):
    model, q, qd, _ = _random_case(seed, n, tree)
    c = coriolis_matrix(model, q, qd)
    assert c.shape == (n, n)
    np.testing.assert_allclose(c, christoffel_coriolis(model, q, qd), rtol=0, atol=FD_ATOL)


@settings(max_examples=EXAMPLES, deadline=None)
@given(seed=model_seeds, n=sizes, tree=st.booleans())
def test_b_dot_minus_2c_is_skew_symmetric(seed, n, tree):
    """Lecture notes 002: (Ḃ − 2C)ᵀ = −(Ḃ − 2C), Ḃ by finite differences of B."""
    model, q, qd, _ = _random_case(seed, n, tree)
    c = coriolis_matrix(model, q, qd)
    skew = b_dot(model, q, qd) - 2.0 * c
    np.testing.assert_allclose(skew + skew.T, 0.0, rtol=0, atol=FD_ATOL)


@settings(max_examples=EXAMPLES, deadline=None)
@given(seed=model_seeds, n=sizes, tree=st.booleans())
def test_christoffel_structure_exactly(seed, n, tree):
    """Without finite differences: C is linear in q̇ and C(q, x) y = C(q, y) x
    (c_ijk = c_jik), to rounding (1e-12 relative)."""
    model, q, x, rng = _random_case(seed, n, tree)
    y = rng.normal(size=n)
    cx, cy, cxy = coriolis_matrix(model, np.array([q, q, q]), np.array([x, y, 2.0 * x - y]))
    scale = max(1.0, np.abs(cx).max(), np.abs(cy).max())
    np.testing.assert_allclose(cx @ y, cy @ x, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(cxy, 2.0 * cx - cy, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("tree", [False, True])
def test_tree_branches_do_not_couple(tree):
    """C_ab = 0 unless a supports b or b supports a (a tree's separate branches)."""
    rng = np.random.default_rng(7)
    model = random_model(rng, 10, tree=tree)
    n = model.n
    related = np.eye(n, dtype=bool)
    for j in range(n):
        p = model.parent[j]
        while p >= 0:
            related[j, p] = related[p, j] = True
            p = model.parent[p]
    c = coriolis_matrix(model, rng.uniform(-3, 3, (BATCH, n)), rng.normal(size=(BATCH, n)))
    assert np.all(c[:, ~related] == 0.0)


# ---------------------------------------------------------------------------------------
# Pinocchio 4.1 on example-robot-data 6.0 URDFs


def _pin_states(pin_model, joint_ids, q, qd):
    """robodyn states (N, n) to Pinocchio's q (N, nq) and v (N, nv).

    Continuous joints (Kinova, the double pendulum) are (cos θ, sin θ) in Pinocchio's q.
    """
    pq = np.zeros((q.shape[0], pin_model.nq))
    pv = np.zeros((q.shape[0], pin_model.nv))
    for i, j in enumerate(joint_ids):
        a, nq = pin_model.joints[j].idx_q, pin_model.joints[j].nq
        if nq == 1:
            pq[:, a] = q[:, i]
        else:
            assert nq == 2
            pq[:, a] = np.cos(q[:, i])
            pq[:, a + 1] = np.sin(q[:, i])
        pv[:, pin_model.joints[j].idx_v] = qd[:, i]
    return pq, pv


@pytest.mark.parametrize("robot", ["panda", "ur5", "kinova", "double_pendulum"])
def test_against_pinocchio(robot, example_urdf):
    """``coriolis_matrix`` vs ``pin.computeCoriolisMatrix`` (rtol 1e-10, atol 1e-12), and
    C q̇ vs ``pin.nonLinearEffects − pin.computeGeneralizedGravity`` (= ``pin.rnea`` at
    q̈ = 0 minus gravity), on BATCH random states from one batched robodyn call."""
    pin = pytest.importorskip("pinocchio")
    path = str(example_urdf(robot))
    model = robodyn.load_urdf(path)
    pm = pin.buildModelFromUrdf(path)
    data = pm.createData()
    assert pm.nv == model.n
    joint_ids = [pm.getJointId(nm) for nm in model.joint_names]
    cols = np.array([pm.joints[j].idx_v for j in joint_ids])
    rng = np.random.default_rng(20261212)
    lo = np.where(np.isfinite(model.q_min), model.q_min, -np.pi)
    hi = np.where(np.isfinite(model.q_max), model.q_max, np.pi)
    q = rng.uniform(lo, hi, size=(BATCH, model.n))
    qd = rng.uniform(-2.0, 2.0, size=(BATCH, model.n))
    pq, pv = _pin_states(pm, joint_ids, q, qd)

    c = coriolis_matrix(model, q, qd)
    assert c.shape == (BATCH, model.n, model.n)
    expected = np.empty_like(c)
    bias = np.empty((BATCH, model.n))
    for s in range(BATCH):
        expected[s] = pin.computeCoriolisMatrix(pm, data, pq[s], pv[s])[np.ix_(cols, cols)]
        g = pin.computeGeneralizedGravity(pm, data, pq[s])
        nle = pin.nonLinearEffects(pm, data, pq[s], pv[s])
        rnea = pin.rnea(pm, data, pq[s], pv[s], np.zeros(pm.nv))
        np.testing.assert_allclose(nle, rnea, rtol=1e-12, atol=1e-12)
        bias[s] = (nle - g)[cols]
    np.testing.assert_allclose(c, expected, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(np.einsum("skj,sj->sk", c, qd), bias, rtol=1e-10, atol=1e-11)


# ---------------------------------------------------------------------------------------
# Closed forms from the lectures


def test_planar_2r_closed_form(rng):
    """Lecture notes 003, two-link planar arm, with h = m2 l1 lc2 sin θ2:
    τ1 = … − h θ̇2² − 2h θ̇1 θ̇2 and (errata in shared/seeds/README.md) τ2 = … + h θ̇1²,
    i.e. C q̇ = [−h θ̇2² − 2h θ̇1 θ̇2, h θ̇1²]; the Christoffel C is
    [[−h θ̇2, −h (θ̇1 + θ̇2)], [h θ̇1, 0]] (from ∂H11/∂θ2 = −2h, ∂H12/∂θ2 = −h)."""
    defaults = {k: v.default for k, v in inspect.signature(planar_2r.build).parameters.items()}
    m2, l1, lc2 = defaults["m2"], defaults["l1"], defaults["lc2"]
    model = robodyn.models.load("planar_2r")
    q = rng.uniform(-np.pi, np.pi, size=(BATCH, 2))
    qd = rng.uniform(-3.0, 3.0, size=(BATCH, 2))
    c = coriolis_matrix(model, q, qd)
    h = m2 * l1 * lc2 * np.sin(q[:, 1])
    t1, t2 = qd[:, 0], qd[:, 1]
    expected = np.zeros((BATCH, 2, 2))
    expected[:, 0, 0] = -h * t2
    expected[:, 0, 1] = -h * (t1 + t2)
    expected[:, 1, 0] = h * t1
    np.testing.assert_allclose(c, expected, rtol=0, atol=1e-12)
    bias = np.stack([-h * t2**2 - 2 * h * t1 * t2, h * t1**2], axis=-1)
    np.testing.assert_allclose(np.einsum("skj,sj->sk", c, qd), bias, rtol=0, atol=1e-12)


def test_cartesian_2link_has_no_coriolis_terms(rng):
    """Lecture notes 001, two-link Cartesian arm: B is constant, so C = 0."""
    model = robodyn.models.load("cartesian_2link")
    q = rng.uniform(-1.0, 1.0, size=(BATCH, 2))
    qd = rng.uniform(-3.0, 3.0, size=(BATCH, 2))
    np.testing.assert_allclose(coriolis_matrix(model, q, qd), 0.0, rtol=0, atol=1e-15)


def test_rotor_inertia_adds_nothing(rng):
    """Constant N² I_m does not change C (gyroscopic terms neglected), so
    coriolis_matrix has no actuators option."""
    model = random_model(rng, 5)
    # Both through Model.replace, so that both get the same (re-normalised) axes.
    base = model.replace(actuators=[robodyn.Actuator()] * model.n)
    geared = model.replace(
        actuators=[robodyn.Actuator(gear_ratio=50.0, rotor_inertia=1e-4)] * model.n
    )
    q = rng.uniform(-3, 3, size=(BATCH, base.n))
    qd = rng.normal(size=(BATCH, base.n))
    c = coriolis_matrix(base, q, qd)
    np.testing.assert_array_equal(coriolis_matrix(geared, q, qd), c)
    # Issue 11 item 9: the option used to be accepted and ignored; now it is refused.
    with pytest.raises(TypeError, match="actuators"):
        coriolis_matrix(geared, q, qd, actuators=False)


# ---------------------------------------------------------------------------------------
# Batch contract


@pytest.fixture
def tree_model(rng):
    return random_model(rng, 7, tree=True)


def test_batch_equals_loop_of_single_calls(tree_model, rng):
    # Past PARALLEL_THRESHOLD (256) with the JIT on, so the parallel build runs too.
    count = BATCH if JIT_DISABLED else 300
    q = rng.uniform(-3, 3, size=(count, tree_model.n))
    qd = rng.normal(size=(count, tree_model.n))
    c = coriolis_matrix(tree_model, q, qd)
    assert c.shape == (count, tree_model.n, tree_model.n)
    loop = np.array([coriolis_matrix(tree_model, q[s], qd[s]) for s in range(count)])
    np.testing.assert_array_equal(c, loop)


def test_double_leading_axes_and_list_input(tree_model, rng):
    n = tree_model.n
    q = rng.uniform(-3, 3, size=(2, 3, n))
    qd = rng.normal(size=(2, 3, n))
    c = coriolis_matrix(tree_model, q, qd)
    assert c.shape == (2, 3, n, n)
    flat = coriolis_matrix(tree_model, q.reshape(6, n), qd.reshape(6, n))
    np.testing.assert_array_equal(c.reshape(6, n, n), flat)
    single = coriolis_matrix(tree_model, list(q[1, 2]), tuple(qd[1, 2]))
    assert single.shape == (n, n)
    np.testing.assert_array_equal(single, c[1, 2])


def test_inputs_not_mutated(tree_model, rng):
    q = rng.uniform(-3, 3, size=(5, tree_model.n))
    qd = rng.normal(size=(5, tree_model.n))
    q0, qd0 = q.copy(), qd.copy()
    q.setflags(write=False)
    qd.setflags(write=False)
    coriolis_matrix(tree_model, q, qd)
    coriolis_matrix(tree_model, q[0], qd[0])
    np.testing.assert_array_equal(q, q0)
    np.testing.assert_array_equal(qd, qd0)


def test_shape_errors_name_the_argument(tree_model):
    n = tree_model.n
    with pytest.raises(ValueError, match=r"^q must have shape \(7,\) or \(\.\.\., 7\).*\(6,\)"):
        coriolis_matrix(tree_model, np.zeros(6), np.zeros(n))
    with pytest.raises(ValueError, match=r"^qd must have shape .*got shape \(3, 8\)"):
        coriolis_matrix(tree_model, np.zeros((3, n)), np.zeros((3, 8)))
    with pytest.raises(ValueError, match=r"^qd has leading shape \(2,\) but q has \(3,\)"):
        coriolis_matrix(tree_model, np.zeros((3, n)), np.zeros((2, n)))
    with pytest.raises(ValueError, match=r"^qd contains non-finite"):
        coriolis_matrix(tree_model, np.zeros(n), np.full(n, np.nan))
    with pytest.raises(ValueError, match=r"^q must have shape"):
        coriolis_matrix(tree_model, 0.0, np.zeros(n))
