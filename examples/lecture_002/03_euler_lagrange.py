"""
The Euler-Lagrange model of a two-link arm
==========================================

This tutorial follows lecture notes 002 (``shared/seeds/002_4a311b203e2718b2.txt``), sections
"Euler-Lagrange Method (Energy-Based Approach)", "Potential energy of a rigid body",
"Applying Euler-Lagrange Equations" and "Robot Dynamic Model": with ``L = T − U``,

.. math::

    \\frac{d}{dt}\\frac{\\partial L}{\\partial \\dot q_k}
    - \\frac{\\partial L}{\\partial q_k} = u_k,
    \\qquad
    \\sum_j b_{kj} \\ddot q_j + \\sum_{i,j} C_{kij}(q) \\dot q_i \\dot q_j
    + \\frac{\\partial U}{\\partial q_k} = u_k .

**Erratum.** Eq. (15) prints the equation with the opposite sign,
``∂L/∂q_i − d/dt(∂L/∂q̇_i) = u_i``; the notes' own later slide ("Applying Euler-Lagrange
Equations") and lecture 001 use ``d/dt(∂L/∂q̇_i) − ∂L/∂q_i = u_i``, the sign for which
``u`` is the torque the motors apply (positive work ``u · q̇`` raises the energy).
Below, eq. (15) as printed gives ``u = −Γ``: it would have the motors push the arm down
to hold it still.

The arm is the built-in ``planar_2r`` (two revolute joints about z, gravity along −y),
its energies from ``robodyn.symbolic.lagrange`` with every parameter a symbol.
"""

# %%
# The energies
# ------------
import numpy as np
import sympy as sp

import robodyn as rd
from robodyn import symbolic as rs

arm = rd.models.load("planar_2r")
lag = rs.lagrange(arm, parameters="symbolic", actuators=False)
q, qd, qdd = lag.q, lag.qd, lag.qdd
print("T =", rs.compact(lag.T))
print("U =", rs.compact(lag.U))

# T = ½ q̇ᵀ M q̇ (eq. 19) and U = −Σ m_i gᵀ r_0,ci, numerically against robodyn's
# kinetic_energy and potential_energy at one state:
values = lag.view.values  # the model's numbers, by symbol
q0, qd0 = np.array([0.4, -0.9]), np.array([1.3, -0.7])
state = {**values, **dict(zip(q, q0, strict=True)), **dict(zip(qd, qd0, strict=True))}
T_num, U_num = float(lag.T.subs(state)), float(lag.U.subs(state))
assert abs(T_num - float(rd.kinetic_energy(arm, q0, qd0, actuators=False))) < 1e-12
assert abs(U_num - float(rd.potential_energy(arm, q0, actuators=False))) < 1e-12
assert sp.simplify(lag.T - (qd.T * lag.B * qd)[0] / 2) == 0

# %%
# Euler-Lagrange, by hand
# -----------------------
# d/dt of a function of (q, q̇) by the chain rule: ∂/∂q · q̇ + ∂/∂q̇ · q̈.
L = lag.T - lag.U


def ddt(expr):
    """The time derivative of ``expr(q, q̇)`` along the motion (q̈ the accelerations)."""
    return sum(sp.diff(expr, q[k]) * qd[k] + sp.diff(expr, qd[k]) * qdd[k] for k in range(2))


u = sp.Matrix([ddt(sp.diff(L, qd[k])) - sp.diff(L, q[k]) for k in range(2)])
assert sp.simplify(u - lag.tau) == sp.zeros(2, 1)  # = robodyn's B q̈ + C q̇ + G
ne = rs.newton_euler(arm, parameters="symbolic", actuators=False)
assert rs.equivalent(u, ne.tau).equal  # and its Newton-Euler model

# %%
# The structure of 002's "Robot Dynamic Model": inertial terms Σ_j b_kj q̈_j, the
# quadratic velocity terms, gravity ∂U/∂q_k:
G = sp.Matrix([sp.diff(lag.U, q[k]) for k in range(2)])
assert sp.simplify(G - lag.G) == sp.zeros(2, 1)
velocity = sp.simplify(u - lag.B * qdd - G)
print("Σ C_kij q̇_i q̇_j =", rs.compact(velocity).T)
assert sp.simplify(velocity - lag.C * qd) == sp.zeros(2, 1)
for k, terms in enumerate(rs.tau_terms(lag), start=1):
    print(f"u{k}:", {name: t for name, t in terms.items() if t not in (0, {})})

# %%
# The printed eq. (15)
# --------------------
# ``∂L/∂q − d/dt ∂L/∂q̇`` is exactly −u. Numerically: to hold the arm still at q0 the
# motors must supply G(q0) (``robodyn.gravity_torque``); eq. (15) gives −G(q0).
u_printed = sp.Matrix([sp.diff(L, q[k]) - ddt(sp.diff(L, qd[k])) for k in range(2)])
assert sp.simplify(u_printed + u) == sp.zeros(2, 1)
hold = {**values, **dict(zip(q, q0, strict=True))}
hold.update({s: 0 for s in [*qd, *qdd]})
u_hold = np.array(u.subs(hold), dtype=float).ravel()
u_hold_printed = np.array(u_printed.subs(hold), dtype=float).ravel()
G_rd = rd.gravity_torque(arm, q0)
print(f"holding torque: correct {u_hold}, printed eq. (15) {u_hold_printed}, robodyn G {G_rd}")
assert np.abs(u_hold - G_rd).max() < 1e-12
assert np.abs(u_hold_printed + G_rd).max() < 1e-12

# %%
# Simulated, the printed sign's torque does not hold the arm: released at rest with
# u = −G(q0) held constant, it falls with twice gravity's pull.
held = rd.simulate(arm, lambda t: G_rd, 0.5, q0, actuators=False)
dropped = rd.simulate(arm, lambda t: -G_rd, 0.5, q0, actuators=False)
print(f"after 0.5 s: |q − q0| = {np.abs(held.q[-1] - q0).max():.1e} rad (correct), "
      f"{np.abs(dropped.q[-1] - q0).max():.2f} rad (printed)")  # fmt: skip
assert np.abs(held.q[-1] - q0).max() < 1e-6
assert np.abs(dropped.q[-1] - q0).max() > 0.1
