"""
Derive the equations and generate code
======================================

You have a robot model and want its dynamic equations in closed form: to read them,
to put them in a report, or to run them as fast straight-line code on a controller.
This page follows lecture 003 (seeds/003_80d4b276985bdb53.txt), section "2.4
Dynamics": the two-link planar arm's H11, H12, H22, h, G1, G2 by Lagrange, and lecture
001's "Dynamic Model implementation" ("reduce computational cost"): the generated
code's operation count. docs/symbolic.md describes :mod:`robodyn.symbolic` in full.
"""

import numpy as np
import sympy as sp

import robodyn as rd
from robodyn import symbolic as rs

# %%
# The planar arm, symbolically
# ----------------------------
#
# ``parameters="symbolic"`` turns every mass, length and inertia into a named
# symbol (docs/conventions.md, "Parameter names": ``lc2`` is the CoM distance on
# link 2, ``Izz2_c`` its inertia about the CoM). Joints are counted from 1, as in
# the lectures.

arm = rd.models.load("planar_2r")
lag = rs.lagrange(arm, parameters="symbolic", actuators=False)
print("B(q) =", lag.B)
print("G(q) =", lag.G.T)

# %%
# Lecture 003's closed forms, with the notes' erratum fixed: the printed
# "+ l1", "+ l2" in H11, H12, H22 are the link inertias I1, I2 (here ``Izz1_c``,
# ``Izz2_c``; shared/seeds/README.md lists the errata). Asserted symbolically:

symbols = {str(x): x for x in lag.tau.free_symbols}  # robodyn's (with assumptions)
q1, q2, qd1, qd2, qdd1, qdd2 = (symbols[k] for k in "q1 q2 qd1 qd2 qdd1 qdd2".split())
m1, m2, l1, lc1, lc2, g = (symbols[k] for k in "m1 m2 l1 lc1 lc2 g".split())
I1, I2 = symbols["Izz1_c"], symbols["Izz2_c"]
H11 = m1 * lc1**2 + I1 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * sp.cos(q2)) + I2
H12 = m2 * (lc2**2 + l1 * lc2 * sp.cos(q2)) + I2
H22 = m2 * lc2**2 + I2
h = m2 * l1 * lc2 * sp.sin(q2)
G1 = m1 * lc1 * g * sp.cos(q1) + m2 * g * (lc2 * sp.cos(q1 + q2) + l1 * sp.cos(q1))
G2 = m2 * g * lc2 * sp.cos(q1 + q2)
for derived, closed in [
    (lag.B[0, 0], H11),
    (lag.B[0, 1], H12),
    (lag.B[1, 1], H22),
    (lag.G[0], G1),
    (lag.G[1], G2),
]:
    assert sp.simplify(sp.expand_trig(derived - closed)) == 0, (derived, closed)

# %%
# The full τ: the correct second equation is τ2 = H21 θ̈1 + H22 θ̈2 + h θ̇1² + G2.
# The notes print − h θ̇1 θ̇2 in place of + h θ̇1², because their derivation omits
# ∂T/∂θ2. The printed form differs from the derived one by h (θ̇1² + θ̇1 θ̇2), which
# is not zero:

tau1 = H11 * qdd1 + H12 * qdd2 - h * qd2**2 - 2 * h * qd1 * qd2 + G1
tau2 = H12 * qdd1 + H22 * qdd2 + h * qd1**2 + G2
printed_tau2 = H12 * qdd1 + H22 * qdd2 - h * qd1 * qd2 + G2
assert sp.simplify(sp.expand_trig(lag.tau[0] - tau1)) == 0
assert sp.simplify(sp.expand_trig(lag.tau[1] - tau2)) == 0
print("derived − printed τ2 =", sp.factor(sp.simplify(lag.tau[1] - printed_tau2)))
assert sp.simplify(lag.tau[1] - printed_tau2) != 0

# %%
# Newton-Euler gives the same equations (robodyn's customized form, every
# intermediate quantity a named symbol), shown equal symbolically:

ne = rs.newton_euler(arm, parameters="symbolic", actuators=False)
same = rs.equivalent(lag, ne)
print(same)
assert same.equal

# %%
# LaTeX for a report (a dict: ``"B"``, ``"C"``, ``"G"``, ``"tau"``):

latex = rs.to_latex(lag)
print(latex["B"])

# %%
# Generated code and its operation count
# --------------------------------------
#
# :func:`robodyn.symbolic.generate` prints straight-line code (sin and cos once per
# joint, shared sub-expressions) for ``"python"``, ``"numba"`` or ``"c"``, and counts
# its operations. With numeric parameters the PUMA 560's inverse dynamics (no
# friction) costs 192 multiplications, 143 additions and 10 sin/cos (docs/symbolic.md
# beside Hollerbach's 852 / 738 for the general recursive Newton-Euler).

puma = rd.models.load("puma560")
code = rs.generate(rs.newton_euler(puma, actuators=False), target="python")
print("PUMA 560 inverse dynamics:", code.op_count)
assert code.op_count == {"mul": 192, "add": 143, "func": 10}
lines = code.source.splitlines()
first = next(i for i, line in enumerate(lines) if "wd2x =" in line)  # body 2, outward pass
print("\n".join(lines[first : first + 12]), "\n    ...")

# %%
# The generated function against the numeric recursive one, on a batch of random
# states (``actuators=False``: the generated code is the rigid-body model):

rng = np.random.default_rng(0)
q, qd, qdd = rng.uniform(-2.0, 2.0, (3, 200, puma.n))
generated = code.compile()
reference = rd.inverse_dynamics(puma, q, qd, qdd, actuators=False)
gap = np.abs(generated(q, qd, qdd) - reference).max()
print(f"generated Python vs inverse_dynamics: {gap:.1e} N m")
assert gap < 1e-10 * np.abs(reference).max()

# %%
# The same code in C, compiled by the system's C compiler when there is one:

if rs.find_c_compiler() is not None:
    c_code = rs.generate(rs.newton_euler(puma, actuators=False), target="c")
    gap_c = np.abs(c_code.compile()(q, qd, qdd) - reference).max()
    print(f"generated C vs inverse_dynamics: {gap_c:.1e} N m")
    assert gap_c < 1e-10 * np.abs(reference).max()
else:
    print("no C compiler found: the C target is skipped")

# %%
# :func:`robodyn.compile_dynamics` is that code in Numba for a robot, friction and
# rotor inertia included (``actuators=True``), batched like ``inverse_dynamics``:

fast = rd.compile_dynamics(puma)
full = rd.inverse_dynamics(puma, q, qd, qdd)
gap_fast = np.abs(fast(q, qd, qdd) - full).max()
print(f"compile_dynamics vs inverse_dynamics (with friction): {gap_fast:.1e} N m")
assert gap_fast < 1e-10 * np.abs(full).max()
