"""
Lagrange and Newton-Euler on the two-link Cartesian arm
=======================================================

This tutorial follows lecture notes 001 (``shared/seeds/001_e7e25e19ec95f092.txt``), sections
"Lagrangian approach", "Example: 'Two-link cartesian arm'" (twice: Lagrange, then
Newton-Euler) and "Discussion of the two methods". The built-in ``cartesian_2link`` is
the lecture's arm: ``q = [d1 d2]ᵀ``, d1 vertical (along z), d2 horizontal (along x),
``g = [0 0 −g0]ᵀ``. ``robodyn.symbolic`` derives its model both ways with every
parameter a symbol; both are asserted equal to the lecture's result

.. math::

    \\begin{bmatrix} m_1 + m_2 & 0 \\\\ 0 & m_2 \\end{bmatrix}
    \\begin{bmatrix} \\ddot d_1 \\\\ \\ddot d_2 \\end{bmatrix}
    + \\begin{bmatrix} (m_1 + m_2) g_0 \\\\ 0 \\end{bmatrix}
    = \\begin{bmatrix} \\tau_1 \\\\ \\tau_2 \\end{bmatrix} .

**Erratum.** The notes write the Lagrange model as
``Γi = Σ b_ij q̈_j − Σ Σ (∂b_ij/∂q_k − ½ ∂b_jk/∂q_i) q̇_k q̇_j − …``; the velocity term's
sign is "+" (it is ``d/dt ∂T/∂q̇_i − ∂T/∂q_i``). On the Cartesian arm B is constant
and the term vanishes either way, so we check the sign on the planar 2R arm below.
"""

# %%
# Lagrange
# --------
import sympy as sp

import robodyn as rd
from robodyn import symbolic as rs

arm = rd.models.load("cartesian_2link")
lag = rs.lagrange(arm, parameters="symbolic", actuators=False)
print("Jp1 =", lag.Jp[0].tolist(), " Jp2 =", lag.Jp[1].tolist())
print("Jo1 =", lag.Jo[0].tolist(), " Jo2 =", lag.Jo[1].tolist())
assert lag.Jp[0] == sp.Matrix([[0, 0], [0, 0], [1, 0]])  # the lecture's J_p^1
assert lag.Jp[1] == sp.Matrix([[0, 1], [0, 0], [1, 0]])  # the lecture's J_p^2
assert lag.Jo[0] == sp.zeros(3, 2) and lag.Jo[1] == sp.zeros(3, 2)
print("B =", lag.B, " C =", lag.C, " G =", lag.G.T)

# %%
# The lecture's closed form, in the same symbols (``g`` is g0):
sym = {s.name: s for s in lag.tau.free_symbols}
m1, m2, g0 = sym["m1"], sym["m2"], sym["g"]
d1dd, d2dd = lag.qdd
B_lecture = sp.Matrix([[m1 + m2, 0], [0, m2]])
G_lecture = sp.Matrix([(m1 + m2) * g0, 0])
tau_lecture = B_lecture * lag.qdd + G_lecture
assert sp.simplify(lag.B - B_lecture) == sp.zeros(2, 2)
assert lag.C == sp.zeros(2, 2)  # B constant: no centrifugal, no Coriolis
assert sp.simplify(lag.G - G_lecture) == sp.zeros(2, 1)
assert sp.simplify(lag.tau - tau_lecture) == sp.zeros(2, 1)

# %%
# Newton-Euler
# ------------
# robodyn's recursive model names every intermediate quantity (velocities,
# accelerations, forces, moments); components that are 0 or ±1 are substituted, so
# only a few assignments remain.
ne = rs.newton_euler(arm, parameters="symbolic", actuators=False)
for lhs, rhs in ne.assignments[:12]:
    print(f"  {lhs} = {rhs}")
print("tau =", ne.tau.T)
assert sp.simplify(ne.tau - tau_lecture) == sp.zeros(2, 1)
print(rs.equivalent(lag, ne))
assert rs.equivalent(lag, ne).equal

# %%
# The lecture's own Newton-Euler solution, body by body: body 2 is pushed by f12 and
# pulled by gravity, ``f12 + m2 g − m2 v̇c2 = 0``; body 1 by ``f01 − f12 + m1 g − m1 v̇c1 =
# 0``. Motor 2 supplies f12's x component, motor 1 f01's z component.
g_vec = sp.Matrix([0, 0, -g0])
vdc1, vdc2 = sp.Matrix([0, 0, d1dd]), sp.Matrix([d2dd, 0, d1dd])
f12 = m2 * vdc2 - m2 * g_vec
f01 = f12 + m1 * vdc1 - m1 * g_vec
tau_by_hand = sp.Matrix([f01[2], f12[0]])
print("by hand: tau1 =", sp.expand(tau_by_hand[0]), " tau2 =", tau_by_hand[1])
assert sp.simplify(tau_by_hand - tau_lecture) == sp.zeros(2, 1)
# Newton-Euler also gives the internal reactions (the "sizing of the joints"): f12's
# z component m2 (d̈1 + g0) is carried by joint 2's guide, not its motor.
print("f12 =", f12.T, " f01 =", f01.T)

# %%
# The erratum, on the planar 2R arm
# ---------------------------------
# With the inertia matrix B(q) of a 2R arm, the correct velocity term
# ``+ Σ_jk (∂b_ij/∂q_k − ½ ∂b_jk/∂q_i) q̇_k q̇_j`` equals robodyn's C(q, q̇) q̇ (and the
# Newton-Euler model); the printed "−" gives its negative.
arm2 = rd.models.load("planar_2r")
lag2 = rs.lagrange(arm2, parameters="symbolic", actuators=False)
q, qd, B = lag2.q, lag2.qd, lag2.B
velocity = sp.Matrix(
    [
        sum(
            (sp.diff(B[i, j], q[k]) - sp.Rational(1, 2) * sp.diff(B[j, k], q[i])) * qd[k] * qd[j]
            for j in range(2)
            for k in range(2)
        )
        for i in range(2)
    ]
)
print("Σ (∂b_ij/∂q_k − ½ ∂b_jk/∂q_i) q̇_k q̇_j =", rs.compact(velocity).T)
assert sp.simplify(velocity - lag2.C * qd) == sp.zeros(2, 1)  # "+": correct
assert sp.simplify(-velocity - lag2.C * qd) != sp.zeros(2, 1)  # "−" (printed): wrong
ne2 = rs.newton_euler(arm2, parameters="symbolic", actuators=False)
tau_plus = B * lag2.qdd + velocity + lag2.G
assert rs.equivalent(tau_plus, ne2.tau).equal
assert not rs.equivalent(B * lag2.qdd - velocity + lag2.G, ne2.tau).equal
