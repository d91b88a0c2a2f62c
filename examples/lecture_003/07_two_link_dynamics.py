"""
The two-link planar arm by Newton-Euler and Lagrange, with the notes' errata
============================================================================

This tutorial follows lecture notes 003 (``/work/shared/seeds/003_80d4b276985bdb53.txt``),
section "2.4 Dynamics": the Newton-Euler formulation of the two-link planar arm
(``τ1 = H11 θ̈1 + H12 θ̈2 − h θ̇2² − 2h θ̇1 θ̇2 + G1``, ``τ2 = …``) and the Lagrangian
formulation of the same arm (T, U, ``d/dt ∂L/∂q̇i − ∂L/∂qi = Qi``), plus the
inverse differential kinematics of section "2.2 Planar Kinematics".

The notes' printed formulas have four known errata (``seeds/README.md``). For each
we evaluate **the printed formula**, show it **failing** against robodyn, and the
**correct** one passing:

1. τ2's velocity term is ``+ h θ̇1²``, not ``− h θ̇1 θ̇2`` (the derivation omits ∂T/∂θ2);
2. the "+ l1", "+ l2" in H11, H12, H22 are the link inertias I1, I2, not lengths;
3. the Lagrangian τ1, τ2 are written with θ̇ where θ̈ is meant;
4. the θ̇2 formula of ``J⁻¹ v`` lacks the factor l2 on sin(θ1 + θ2).
"""

import numpy as np
import sympy as sp

import robodyn as rd

# %%
# The arm and the correct closed forms
# ------------------------------------
# ``planar_2r`` is the lecture's arm: link lengths l1, l2, centroids at lc1, lc2
# along the links, masses m1, m2, inertias I1, I2 about the centroids, gravity
# along −y (so ``U = m1 g lc1 s1 + m2 g (l1 s1 + lc2 s12)``).

l1, l2, lc1, lc2, m1, m2, I1, I2, g = 0.5, 0.4, 0.25, 0.2, 2.0, 1.5, 0.05, 0.03, 9.81
arm = rd.models.load("planar_2r", l1=l1, l2=l2, lc1=lc1, lc2=lc2, m1=m1, m2=m2, I1=I1, I2=I2)


def inertia_correct(t2):
    """H (2, 2) in kg·m² with the link inertias I1, I2 (erratum 2 corrected)."""
    h11 = m1 * lc1**2 + I1 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * np.cos(t2)) + I2
    h12 = m2 * (lc2**2 + l1 * lc2 * np.cos(t2)) + I2
    return np.array([[h11, h12], [h12, m2 * lc2**2 + I2]])


def gravity_2r(t1, t2):
    """G (2,) in N·m: the lecture's G1, G2."""
    g1 = m1 * lc1 * g * np.cos(t1) + m2 * g * (lc2 * np.cos(t1 + t2) + l1 * np.cos(t1))
    return np.array([g1, m2 * g * lc2 * np.cos(t1 + t2)])


def tau_correct(q, qd, qdd):
    """τ (2,) in N·m: τ1 = H11 θ̈1 + H12 θ̈2 − h θ̇2² − 2h θ̇1θ̇2 + G1, τ2 = … + h θ̇1² + G2."""
    H, G = inertia_correct(q[1]), gravity_2r(*q)
    h = m2 * l1 * lc2 * np.sin(q[1])
    velocity = np.array([-h * qd[1] ** 2 - 2 * h * qd[0] * qd[1], h * qd[0] ** 2])
    return H @ qdd + velocity + G


q = np.array([0.4, 0.9])  # rad
qd = np.array([1.2, -0.7])  # rad/s
qdd = np.array([0.5, 2.0])  # rad/s²
tau_rd = rd.inverse_dynamics(arm, q, qd, qdd)  # recursive Newton-Euler
print("robodyn (RNEA) τ (N·m):", tau_rd)
print("correct closed form  :", tau_correct(q, qd, qdd))
assert np.allclose(tau_rd, tau_correct(q, qd, qdd), atol=1e-12)
assert np.allclose(rd.mass_matrix(arm, q), inertia_correct(q[1]), atol=1e-12)
assert np.allclose(rd.gravity_torque(arm, q), gravity_2r(*q), atol=1e-12)

# %%
# Erratum 1: τ2's velocity term
# -----------------------------
# The notes print ``τ2 = H22 θ̈2 + H21 θ̈1 − h θ̇1 θ̇2 + G2``. The Lagrangian derivation
# keeps ``d/dt(∂L/∂θ̇2) = H12 θ̈1 + H22 θ̈2 + ∂H12/∂θ2 θ̇1θ̇2`` (that is the −h θ̇1θ̇2)
# but forgets ``∂T/∂θ2 = ½ ∂H11/∂θ2 θ̇1² + ∂H12/∂θ2 θ̇1θ̇2 = −h θ̇1² − h θ̇1θ̇2``. With it,
# the θ̇1θ̇2 terms cancel and ``+ h θ̇1²`` remains: the centrifugal torque on link 2
# from the rotation of link 1.

H, G = inertia_correct(q[1]), gravity_2r(*q)
h = m2 * l1 * lc2 * np.sin(q[1])
tau2_printed = H[1, 1] * qdd[1] + H[1, 0] * qdd[0] - h * qd[0] * qd[1] + G[1]
tau2_fixed = H[1, 1] * qdd[1] + H[1, 0] * qdd[0] + h * qd[0] ** 2 + G[1]
print(f"τ2 robodyn {tau_rd[1]:.6f}, printed {tau2_printed:.6f}, corrected {tau2_fixed:.6f}")
assert abs(tau2_printed - tau_rd[1]) > 1e-2
assert abs(tau2_fixed - tau_rd[1]) < 1e-12

# %%
# Erratum 2: "+ l1", "+ l2" in H are the inertias I1, I2
# ------------------------------------------------------
# Read literally (lengths in metres added to kg·m²) the printed H is wrong by
# ``l1 − I1`` and ``l2 − I2``; with the inertias it is robodyn's mass matrix.


def inertia_printed(t2):
    """H (2, 2) exactly as printed, with the lengths l1, l2 where I1, I2 belong."""
    h11 = m1 * lc1**2 + l1 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * np.cos(t2)) + l2
    h12 = m2 * (lc2**2 + l1 * lc2 * np.cos(t2)) + l2
    return np.array([[h11, h12], [h12, m2 * lc2**2 + l2]])


B = rd.mass_matrix(arm, q)
print("robodyn B:\n", B, "\nprinted H:\n", inertia_printed(q[1]))
assert np.abs(inertia_printed(q[1]) - B).max() > 0.3
assert np.allclose(inertia_correct(q[1]), B, atol=1e-12)

# %%
# Erratum 3: θ̇ printed for θ̈ in the Lagrangian τ1, τ2
# ----------------------------------------------------
# ``τ1 = H11 θ̇1 + H12 θ̇2 − m2 l1 lc2 θ̇2² sin θ2 − …`` multiplies the inertia by the
# *velocities*; ``d/dt(H11 θ̇1 + H12 θ̇2)`` gives accelerations.

vel_terms = np.array([-h * qd[1] ** 2 - 2 * h * qd[0] * qd[1], h * qd[0] ** 2])
tau1_printed = H[0] @ qd + vel_terms[0] + G[0]
tau1_fixed = H[0] @ qdd + vel_terms[0] + G[0]
print(f"τ1 robodyn {tau_rd[0]:.6f}, printed (θ̇) {tau1_printed:.6f}, with θ̈ {tau1_fixed:.6f}")
assert abs(tau1_printed - tau_rd[0]) > 1e-2
assert abs(tau1_fixed - tau_rd[0]) < 1e-12

# %%
# Erratum 4: the θ̇2 of the inverse differential kinematics
# --------------------------------------------------------
# ``θ̇2 = −(v_x [l1 c1 + l2 c12] + v_y [l1 s1 + sin(θ1+θ2)]) / (l1 l2 s2)`` as printed;
# the adjugate of J has ``−l1 s1 − l2 s12``, so the v_y term needs l2. robodyn's
# Jacobian, solved for the tool velocity, is the reference.

v = np.array([0.3, -0.2])  # m/s
s1, c1, s12, c12, s2 = np.sin(q[0]), np.cos(q[0]), np.sin(q.sum()), np.cos(q.sum()), np.sin(q[1])
qd_ref = np.linalg.solve(rd.jacobian(arm, q)[:2, :], v)
qd1_printed = (v[0] * c12 + v[1] * s12) / (l1 * s2)
qd2_printed = -(v[0] * (l1 * c1 + l2 * c12) + v[1] * (l1 * s1 + s12)) / (l1 * l2 * s2)
qd2_fixed = -(v[0] * (l1 * c1 + l2 * c12) + v[1] * (l1 * s1 + l2 * s12)) / (l1 * l2 * s2)
print(f"θ̇ from J⁻¹v {qd_ref}, printed θ̇2 {qd2_printed:.6f}, corrected θ̇2 {qd2_fixed:.6f}")
assert abs(qd1_printed - qd_ref[0]) < 1e-12  # the θ̇1 formula is right
assert abs(qd2_printed - qd_ref[1]) > 1e-2
assert abs(qd2_fixed - qd_ref[1]) < 1e-12

# %%
# Also in the Newton-Euler slide: the acceleration of the centroid c2
# -------------------------------------------------------------------
# The printed x component of ``v̇_c2`` starts ``−l1(θ̈1 sin θ1 + θ̇1² cos(θ1 + θ2))``;
# differentiating ``−l1 θ̇1 sin θ1`` gives ``θ̇1² cos θ1``. (Not in the README's list;
# the τ formulas above do not depend on it.) We check against robodyn's centroid
# Jacobian: ``v̇_c2 = J_c2 q̈ + d/dt(J_c2) q̇``, the derivative by a central difference.


def centroid_velocity_jacobian(qq):
    """Link 2's centroid linear-velocity Jacobian rows x, y (2, 2), m/rad."""
    return rd.com_jacobians(arm, qq)[1, :2, :]


dt = 1e-6
jc_plus = centroid_velocity_jacobian(q + qd * dt)
jc_minus = centroid_velocity_jacobian(q - qd * dt)
jdot = (jc_plus - jc_minus) / (2 * dt)
acc_ref = centroid_velocity_jacobian(q) @ qdd + jdot @ qd
w2, a2 = qd.sum(), qdd.sum()
ax_printed = -l1 * (qdd[0] * s1 + qd[0] ** 2 * c12) - lc2 * a2 * s12 - lc2 * w2**2 * c12
ax_fixed = -l1 * (qdd[0] * s1 + qd[0] ** 2 * c1) - lc2 * a2 * s12 - lc2 * w2**2 * c12
ay = l1 * (qdd[0] * c1 - qd[0] ** 2 * s1) - lc2 * w2**2 * s12 + lc2 * a2 * c12
print(f"v̇_c2 robodyn {acc_ref}, printed x {ax_printed:.6f}, corrected x {ax_fixed:.6f}")
assert abs(ax_printed - acc_ref[0]) > 1e-2
assert np.allclose([ax_fixed, ay], acc_ref, atol=1e-6)  # central-difference error ~1e-9

# %%
# Lagrange, symbolically
# ----------------------
# :func:`robodyn.symbolic.lagrange` with ``parameters="symbolic"`` derives
# ``Γ = B q̈ + C q̇ + G`` with the masses, lengths and inertias as symbols
# (``Izz1_c``, ``Izz2_c``: the lectures' I1, I2 about the centroids). We redo the
# lecture's derivation by hand in SymPy from its T and U and compare: the result is
# the corrected τ, not the printed one.

lag = rd.symbolic.lagrange(arm, parameters="symbolic")
sym = {str(s): s for s in lag.view.values}
M1, M2, L1s, LC1, LC2, J1, J2, gs = (
    sym[k] for k in ("m1", "m2", "l1", "lc1", "lc2", "Izz1_c", "Izz2_c", "g")
)
(t1, t2), (w1, w2s), (a1, a2s) = list(lag.q), list(lag.qd), list(lag.qdd)
H11 = M1 * LC1**2 + J1 + M2 * (L1s**2 + LC2**2 + 2 * L1s * LC2 * sp.cos(t2)) + J2
H12 = M2 * (LC2**2 + L1s * LC2 * sp.cos(t2)) + J2
H22 = M2 * LC2**2 + J2
T = H11 * w1**2 / 2 + H12 * w1 * w2s + H22 * w2s**2 / 2
U = M1 * gs * LC1 * sp.sin(t1) + M2 * gs * (L1s * sp.sin(t1) + LC2 * sp.sin(t1 + t2))
Lag = T - U
time_derivative = {t1: w1, t2: w2s, w1: a1, w2s: a2s}  # d/dt of each state symbol


def ddt(expr):
    """Total time derivative of ``expr`` along the motion (chain rule over the states)."""
    return sum(sp.diff(expr, s) * ds for s, ds in time_derivative.items())


by_hand = [sp.expand(ddt(sp.diff(Lag, w)) - sp.diff(Lag, t)) for w, t in ((w1, t1), (w2s, t2))]
hsym = M2 * L1s * LC2 * sp.sin(t2)
tau2_text = H22 * a2s + H12 * a1 - hsym * w1 * w2s + M2 * gs * LC2 * sp.cos(t1 + t2)
for i in range(2):
    assert sp.simplify(by_hand[i] - lag.tau[i]) == 0
assert sp.simplify(by_hand[1] - (tau2_text + hsym * w1 * w2s + hsym * w1**2)) == 0
print("τ2 (robodyn.symbolic.lagrange):", sp.factor_terms(sp.simplify(lag.tau[1])))
print("printed τ2 − correct τ2:", sp.simplify(tau2_text - lag.tau[1]))

# %%
# Newton-Euler, symbolically and numerically
# ------------------------------------------
# The customised recursive Newton-Euler model gives the same torques
# (:func:`robodyn.symbolic.equivalent` proves it), and both match the numeric
# recursion at random states.

ne = rd.symbolic.newton_euler(arm, parameters="symbolic")
same = rd.symbolic.equivalent(lag, ne)
print("Lagrange ≡ Newton-Euler:", same)
assert same
rng = np.random.default_rng(1)
for _ in range(5):
    qq, vv, aa = rng.uniform(-2, 2, (3, 2))
    assert np.allclose(rd.inverse_dynamics(arm, qq, vv, aa), tau_correct(qq, vv, aa), atol=1e-12)
