"""The Lagrange derivation: the lectures' closed forms exactly, skew symmetry of Ḃ − 2C,
and the numeric oracles (B, C, G, energies, per-body Jacobians) on real robots.

Closed forms: lecture notes 003 (two-link planar arm: H11, H12, H22, h, G1, G2, with
the errata of shared/seeds/README.md: "+l1", "+l2" are the link inertias I1, I2, and
τ2 carries +h θ̇1²) and lecture notes 001 (two-link Cartesian arm: J_p, B, G).
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from symbolic_chains import random_states

import robodyn
from robodyn.symbolic import equivalent, lagrange, symbolic_model


def _symbols(*names):
    return [sp.Symbol(n, real=True) for n in names]


@pytest.fixture(scope="module")
def planar_2r():
    return lagrange(robodyn.models.load("planar_2r"), parameters="symbolic", actuators=False)


def test_planar_2r_reproduces_the_lecture_closed_forms(planar_2r):
    r = planar_2r
    m1, m2, l1, lc1, lc2, i1, i2, g = _symbols(
        "m1", "m2", "l1", "lc1", "lc2", "Izz1_c", "Izz2_c", "g"
    )
    t1, t2 = r.q
    # Lecture notes 003, with "+l1", "+l2" read as the inertias I1, I2 (erratum).
    h11 = m1 * lc1**2 + i1 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * sp.cos(t2)) + i2
    h22 = m2 * lc2**2 + i2
    h12 = m2 * (lc2**2 + l1 * lc2 * sp.cos(t2)) + i2
    h = m2 * l1 * lc2 * sp.sin(t2)
    g1 = m1 * lc1 * g * sp.cos(t1) + m2 * g * (lc2 * sp.cos(t1 + t2) + l1 * sp.cos(t1))
    g2 = m2 * g * lc2 * sp.cos(t1 + t2)
    for got, want in (
        (r.B[0, 0], h11),
        (r.B[0, 1], h12),
        (r.B[1, 0], h12),
        (r.B[1, 1], h22),
        (r.G[0], g1),
        (r.G[1], g2),
        (-r.christoffel[0, 1, 1], h),  # τ1's −h θ̇2²
    ):
        check = equivalent(got, want)
        assert check.equal and check.method == "symbolic", (got, want, check.message)
    # The potential energy of the notes: U = m1 g lc1 sin θ1 + m2 g (l1 sin θ1 + lc2 sin(θ1+θ2)).
    u = m1 * g * lc1 * sp.sin(t1) + m2 * g * (l1 * sp.sin(t1) + lc2 * sp.sin(t1 + t2))
    assert equivalent(r.U, u).equal


def test_planar_2r_torques_have_the_correct_velocity_terms(planar_2r):
    """τ1 = H11 θ̈1 + H12 θ̈2 − h θ̇2² − 2h θ̇1θ̇2 + G1, τ2 = H21 θ̈1 + H22 θ̈2 + h θ̇1² + G2.

    Lecture notes 003 write −h θ̇1 θ̇2 in τ2: its derivation drops ∂T/∂θ2 (the
    erratum in shared/seeds/README.md); the correct form is tested.
    """
    r = planar_2r
    t2 = r.q[1]
    d1, d2 = r.qd
    a1, a2 = r.qdd
    m2, l1, lc2 = _symbols("m2", "l1", "lc2")
    h = m2 * l1 * lc2 * sp.sin(t2)
    tau1 = r.B[0, 0] * a1 + r.B[0, 1] * a2 - h * d2**2 - 2 * h * d1 * d2 + r.G[0]
    tau2 = r.B[1, 0] * a1 + r.B[1, 1] * a2 + h * d1**2 + r.G[1]
    assert equivalent(r.tau, sp.Matrix([tau1, tau2])).equal
    wrong = r.B[1, 0] * a1 + r.B[1, 1] * a2 - h * d1 * d2 + r.G[1]  # the notes' τ2
    assert not equivalent(r.tau[1], wrong).equal


def test_cartesian_2link_matches_lecture_001():
    r = lagrange(robodyn.models.load("cartesian_2link"), parameters="symbolic")
    m1, m2, g0 = _symbols("m1", "m2", "g")
    assert r.Jp[0] == sp.Matrix([[0, 0], [0, 0], [1, 0]])
    assert r.Jp[1] == sp.Matrix([[0, 1], [0, 0], [1, 0]])
    assert r.Jo[0] == sp.zeros(3, 2) and r.Jo[1] == sp.zeros(3, 2)
    assert r.B == sp.Matrix([[m1 + m2, 0], [0, m2]])
    assert r.C == sp.zeros(2, 2)
    assert sp.expand(r.G - sp.Matrix([(m1 + m2) * g0, 0])) == sp.zeros(2, 1)
    d1, d2 = r.qdd
    assert sp.expand(r.tau - sp.Matrix([(m1 + m2) * d1 + (m1 + m2) * g0, m2 * d2])) == sp.zeros(
        2, 1
    )


@pytest.mark.parametrize("name", ["planar_2r", "planar_3r"])
def test_bdot_minus_2c_is_skew_symmetric_symbolically(name):
    r = lagrange(robodyn.models.load(name), parameters="symbolic", actuators=False)
    n = r.B.rows
    bdot = sum((r.B.diff(r.q[k]) * r.qd[k] for k in range(n)), sp.zeros(n, n))
    s = bdot - 2 * r.C
    check = equivalent(s + s.T)
    assert check.equal and check.method == "symbolic", check.message
    assert not equivalent(bdot - r.C + (bdot - r.C).T).equal  # the check can fail


@pytest.mark.parametrize("name", ["scara", "puma560"])
def test_b_c_g_energies_and_jacobians_match_the_numeric_oracles(name, rng):
    model = robodyn.models.load(name)
    r = lagrange(model)  # numeric parameters, actuators on
    q, qd, _ = random_states(rng, model, 5)
    args = [*r.q, *r.qd]
    fb = sp.lambdify(args, r.B, "numpy")
    fc = sp.lambdify(args, r.C, "numpy")
    fg = sp.lambdify(args, r.G, "numpy")
    ft = sp.lambdify(args, r.T, "numpy")
    fu = sp.lambdify(args, r.U, "numpy")
    fj = [
        sp.lambdify(args, sp.Matrix.vstack(jp, jo), "numpy")
        for jp, jo in zip(r.Jp, r.Jo, strict=True)
    ]
    for s in range(q.shape[0]):
        x = [*q[s], *qd[s]]
        np.testing.assert_allclose(fb(*x), robodyn.mass_matrix(model, q[s]), atol=1e-12)
        np.testing.assert_allclose(fc(*x), robodyn.coriolis_matrix(model, q[s], qd[s]), atol=1e-11)
        np.testing.assert_allclose(
            np.ravel(fg(*x)), robodyn.gravity_torque(model, q[s]), atol=1e-11
        )
        np.testing.assert_allclose(ft(*x), robodyn.kinetic_energy(model, q[s], qd[s]), atol=1e-12)
        np.testing.assert_allclose(fu(*x), robodyn.potential_energy(model, q[s]), atol=1e-11)
        jac = robodyn.com_jacobians(model, q[s])
        for i in range(model.n):
            np.testing.assert_allclose(fj[i](*x), jac[i], atol=1e-12)


def test_actuator_terms_enter_b_f_k_and_u(rng):
    from symbolic_chains import rational_chain

    model = rational_chain(rng, 2, prismatic=0.0, actuators=True)
    r = lagrange(model, parameters=["actuators"])
    view = r.view
    ia = [sp.Symbol(f"Ia{j + 1}", real=True) for j in range(2)]
    bare = lagrange(model, parameters=["actuators"], actuators=False)
    assert equivalent(r.B - bare.B, sp.diag(*ia)).equal
    fv1 = sp.Symbol("Fv1", real=True)
    assert r.F[0].coeff(view.qd[0]) == fv1
    k1, qr1 = sp.Symbol("K1", real=True), sp.Symbol("qr1", real=True)
    assert sp.expand(r.K[0] - k1 * (view.q[0] - qr1)) == 0
    assert bare.F == sp.zeros(2, 1) and bare.K == sp.zeros(2, 1)
    springs = sum(view.stiffness[j] * (view.q[j] - view.rest[j]) ** 2 / 2 for j in range(2))
    assert sp.expand(r.U - bare.U - springs) == 0


def test_symbolic_model_names_and_subsets():
    model = robodyn.models.load("planar_2r")
    view = symbolic_model(model, parameters="symbolic")
    names = {s.name for s in view.parameters}
    assert {"m1", "m2", "lc1", "lc2", "l1", "Izz1_c", "Izz2_c", "g"} <= names
    assert view.com[0][0] == sp.Symbol("lc1", real=True)
    assert view.gravity[1] == -sp.Symbol("g", real=True)
    sub = symbolic_model(model, parameters=["m1", "gravity"])
    assert {s.name for s in sub.parameters} == {"m1", "g"}
    assert sub.mass[1] == sp.Rational(3, 2)
    with pytest.raises(ValueError, match="unknown parameter 'm9'"):
        symbolic_model(model, parameters=["m9"])
    general = symbolic_model(model, parameters="symbolic", keep_zeros=True)
    assert {"Ixx1_c", "Ixy1_c", "cy1", "l1y", "gx"} <= {s.name for s in general.parameters}
    puma = symbolic_model(robodyn.models.load("puma560"), parameters="symbolic")
    assert {"Ia1", "Fv1", "Fsp1", "Fsn1", "cx2", "l0"} <= {s.name for s in puma.parameters}
    latex = {s.name: t for s, t in general.latex_names.items()}
    assert latex["Izz1_c"] == "I_{c1,zz}" and latex["cy1"] == "c_{1y}"
    # Identification's names: shared only where the quantity is the same (mass,
    # armature, viscous friction); its origin-referred XX1 …, MX1 … are other names.
    origin = set(robodyn.identification.parameter_names(model))
    shared = origin & {s.name for s in general.parameters}
    assert shared == {f"{p}{k}" for p in ("m", "Ia", "Fv") for k in (1, 2)}


def test_numbers_become_exact_and_rotations_exactly_orthogonal(rng):
    from random_models import random_model

    model = random_model(rng, 4)
    view = symbolic_model(model)
    for j in range(model.n):
        r = view.placement_rotation[j]
        assert r * r.T == sp.eye(3)  # exactly, in rationals
        assert (view.axis[j].T * view.axis[j])[0] == 1
        np.testing.assert_allclose(
            np.array(r, dtype=float), model.placement[j][:3, :3], atol=1e-15
        )
        np.testing.assert_allclose(
            np.array(view.axis[j], dtype=float).ravel(), model.axis[j], atol=1e-15
        )
    puma = symbolic_model(robodyn.models.load("puma560"))
    assert puma.placement_rotation[1] == sp.Matrix([[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    assert puma.mass[1] == sp.Rational(87, 5)
