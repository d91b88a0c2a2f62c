"""
The lecture's two-link example: Jacobians, kinetic and potential energy
=======================================================================

This tutorial follows lecture notes 004 (``/work/shared/seeds/004_8c898561bef8373a.txt``),
sections "Example Robot Velocities" (the centroid Jacobians ``J_vc1``, ``J_vc2``),
"Example Robot Kinetic Energy" (translational and rotational components, combined
into ``D(q) = m1 J_vc1ᵀ J_vc1 + m2 J_vc2ᵀ J_vc2 + [[I1 + I2, I2], [I2, I2]]``) and
"Example Robot Potential Energy"
(``P = (m1 ℓc1 + m2 ℓ1) g sin q1 + m2 ℓc2 g sin(q1 + q2)``), then "Rewriting the
Lagrange Equation": ``τ = D(q) q̈ + C(q, q̇) q̇ + g(q)`` with the Christoffel symbols
``c_ijk``.

The arm is robodyn's ``planar_2r`` (the same arm as lecture 003's two-link example).
"""

import matplotlib.pyplot as plt
import numpy as np
import sympy as sp

import robodyn as rd

l1, l2, lc1, lc2, m1, m2, I1, I2, g = 0.5, 0.4, 0.25, 0.2, 2.0, 1.5, 0.05, 0.03, 9.81
arm = rd.models.load("planar_2r", l1=l1, l2=l2, lc1=lc1, lc2=lc2, m1=m1, m2=m2, I1=I1, I2=I2)

# %%
# The centroid Jacobians
# ----------------------
# :func:`robodyn.com_jacobians` gives, per body, the centroid's linear-velocity
# Jacobian over its angular-velocity Jacobian (base axes), ``(n, 6, n)``.


def jv_c1(q):
    """The lecture's J_vc1 (3, 2), m/rad."""
    return np.array([[-lc1 * np.sin(q[0]), 0.0], [lc1 * np.cos(q[0]), 0.0], [0.0, 0.0]])


def jv_c2(q):
    """The lecture's J_vc2 (3, 2), m/rad."""
    s1, c1, s12, c12 = np.sin(q[0]), np.cos(q[0]), np.sin(q.sum()), np.cos(q.sum())
    return np.array(
        [[-l1 * s1 - lc2 * s12, -lc2 * s12], [l1 * c1 + lc2 * c12, lc2 * c12], [0.0, 0.0]]
    )


q = np.array([0.7, -0.4])  # rad
qd = np.array([1.1, 0.8])  # rad/s
qdd = np.array([-0.6, 1.5])  # rad/s²
Jc = rd.com_jacobians(arm, q)  # (2, 6, 2)
print("robodyn J_vc2:\n", Jc[1, :3])
assert np.allclose(Jc[0, :3], jv_c1(q), atol=1e-12)
assert np.allclose(Jc[1, :3], jv_c2(q), atol=1e-12)
# ω1 = q̇1 k, ω2 = (q̇1 + q̇2) k: the angular rows are [0 0; 0 0; 1 0] and [.. ; 1 1]
assert np.allclose(Jc[0, 3:], [[0, 0], [0, 0], [1, 0]], atol=1e-12)
assert np.allclose(Jc[1, 3:], [[0, 0], [0, 0], [1, 1]], atol=1e-12)

# %%
# The kinetic energy and D(q)
# ---------------------------
# Translational part ``½ q̇ᵀ (m1 J_vc1ᵀ J_vc1 + m2 J_vc2ᵀ J_vc2) q̇``, rotational part
# ``½ q̇ᵀ (I1 [[1, 0], [0, 0]] + I2 [[1, 1], [1, 1]]) q̇``.


def inertia_d(q):
    """The lecture's D(q) (2, 2), kg·m²."""
    translational = m1 * jv_c1(q).T @ jv_c1(q) + m2 * jv_c2(q).T @ jv_c2(q)
    return translational + np.array([[I1 + I2, I2], [I2, I2]])


D = rd.mass_matrix(arm, q)
print("robodyn D(q):\n", D)
assert np.allclose(D, inertia_d(q), atol=1e-12)
T = rd.kinetic_energy(arm, q, qd)
print(f"K = {float(T):.6f} J, ½ q̇ᵀ D q̇ = {0.5 * qd @ inertia_d(q) @ qd:.6f} J")
assert abs(T - 0.5 * qd @ inertia_d(q) @ qd) < 1e-12

# %%
# The potential energy
# --------------------
# Gravity along −y: ``P = (m1 ℓc1 + m2 ℓ1) g sin q1 + m2 ℓc2 g sin(q1 + q2)``; its
# gradient ``φ_k = ∂P/∂q_k`` is the gravity vector g(q).

P_closed = (m1 * lc1 + m2 * l1) * g * np.sin(q[0]) + m2 * lc2 * g * np.sin(q.sum())
P = rd.potential_energy(arm, q)
print(f"P = {float(P):.6f} J (robodyn), {P_closed:.6f} J (lecture)")
assert abs(P - P_closed) < 1e-12
phi_closed = np.array(
    [(m1 * lc1 + m2 * l1) * g * np.cos(q[0]) + m2 * lc2 * g * np.cos(q.sum()),
     m2 * lc2 * g * np.cos(q.sum())]
)  # fmt: skip
assert np.allclose(rd.gravity_torque(arm, q), phi_closed, atol=1e-12)

# %%
# The Christoffel symbols and τ
# -----------------------------
# ``c_ijk = ½ (∂d_kj/∂q_i + ∂d_ki/∂q_j − ∂d_ij/∂q_k)``. Only d11 and d12 depend on q
# (through q2), with ``∂d11/∂q2 = −2h``, ``∂d12/∂q2 = −h``, ``h = m2 ℓ1 ℓc2 sin q2``:
# ``c121 = c211 = c221 = −h``, ``c112 = h``, the others 0, so
# ``C = [[−h q̇2, −h (q̇1 + q̇2)], [h q̇1, 0]]``.

h = m2 * l1 * lc2 * np.sin(q[1])
C_closed = np.array([[-h * qd[1], -h * (qd[0] + qd[1])], [h * qd[0], 0.0]])
C = rd.coriolis_matrix(arm, q, qd)
print("robodyn C(q, q̇):\n", C)
assert np.allclose(C, C_closed, atol=1e-12)
tau_closed = inertia_d(q) @ qdd + C_closed @ qd + phi_closed
tau = rd.inverse_dynamics(arm, q, qd, qdd)
print("τ = D q̈ + C q̇ + g:", tau_closed, " robodyn:", tau)
assert np.allclose(tau, tau_closed, atol=1e-12)

# %%
# Symbolically
# ------------
# :func:`robodyn.symbolic.lagrange` builds the same Jacobians and D(q) with the
# parameters as symbols (``Izz1_c``, ``Izz2_c``: I1, I2 about the centroids).

lag = rd.symbolic.lagrange(arm, parameters="symbolic")
s = {str(k): k for k in lag.view.values}
q1, q2 = list(lag.q)
M1, M2, L1, LC1, LC2, J1, J2 = (s[k] for k in ("m1", "m2", "l1", "lc1", "lc2", "Izz1_c", "Izz2_c"))
Jv1 = sp.Matrix([[-LC1 * sp.sin(q1), 0], [LC1 * sp.cos(q1), 0], [0, 0]])
Jv2 = sp.Matrix(
    [
        [-L1 * sp.sin(q1) - LC2 * sp.sin(q1 + q2), -LC2 * sp.sin(q1 + q2)],
        [L1 * sp.cos(q1) + LC2 * sp.cos(q1 + q2), LC2 * sp.cos(q1 + q2)],
        [0, 0],
    ]
)
D_sym = M1 * Jv1.T * Jv1 + M2 * Jv2.T * Jv2 + sp.Matrix([[J1 + J2, J2], [J2, J2]])
assert sp.simplify(lag.Jp[0] - Jv1) == sp.zeros(3, 2)
assert sp.simplify(lag.Jp[1] - Jv2) == sp.zeros(3, 2)
assert sp.simplify(lag.B - D_sym) == sp.zeros(2, 2)
print("D(q) =", sp.simplify(lag.B))

# %%
# The two energies over a swing of the elbow (q1 fixed, q̇ constant): the kinetic
# energy varies with q2 through d11 and d12 only.

q2s = np.linspace(-np.pi, np.pi, 121)
states = np.column_stack([np.full_like(q2s, q[0]), q2s])
Ts = rd.kinetic_energy(arm, states, np.broadcast_to(qd, states.shape))
Ps = rd.potential_energy(arm, states)
assert np.allclose(Ts, [0.5 * qd @ inertia_d(x) @ qd for x in states], atol=1e-12)
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(q2s, Ts, label="K = ½ q̇ᵀ D(q) q̇")
ax.plot(q2s, Ps, label="P(q)")
ax.set_xlabel("q2 (rad)")
ax.set_ylabel("energy (J)")
ax.set_title(f"two-link example, q1 = {q[0]} rad, q̇ = {tuple(qd)} rad/s")
ax.legend()
ax.grid(True)
fig.tight_layout()
