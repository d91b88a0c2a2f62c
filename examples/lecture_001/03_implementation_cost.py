"""
The cost of an implementation: recursion, closed form, generated code, look-up table
====================================================================================

This tutorial follows lecture notes 001 (``shared/seeds/001_e7e25e19ec95f092.txt``), section
"Dynamic Model implementation / Implementation": "there is no unique solution"; the
goals are to reduce the computational cost by implementing the formulas recursively,
or by look-up tables ("no need for real-time calculation of the matrices", "size of
lookup-table depends on number of discrete positions → balance between size of memory
and calculations"). On the PUMA 560 (no friction: ``actuators=False``) we compute the
same inverse dynamic model four ways, assert that they agree, and time them.

The timings are measured on the machine that builds this page (medians of a few
repeats over one batch of states); they are printed, never asserted.
"""

# %%
# One batch of states
# -------------------
import time

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd
from robodyn import symbolic as rs

puma = rd.models.load("puma560")
rng = np.random.default_rng(0)
N = 2000
lo, hi = np.asarray(puma.q_min), np.asarray(puma.q_max)
q = rng.uniform(lo, hi, (N, puma.n))
qd = rng.uniform(-2.0, 2.0, (N, puma.n))
qdd = rng.uniform(-5.0, 5.0, (N, puma.n))


def median_time(f, repeats=5):
    """Median wall time (s) of ``f()`` over ``repeats`` calls, after one warm-up call."""
    f()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


# %%
# 1. The recursion (Newton-Euler, RNEA) and 2. the closed form B q̈ + C q̇ + G
# ---------------------------------------------------------------------------
def closed_form(q, qd, qdd):
    """B(q) q̈ + C(q, q̇) q̇ + G(q) (N, 6) N m, each matrix formed explicitly."""
    B = rd.mass_matrix(puma, q, actuators=False)
    C = rd.coriolis_matrix(puma, q, qd)
    return (
        np.einsum("tij,tj->ti", B, qdd)
        + np.einsum("tij,tj->ti", C, qd)
        + rd.gravity_torque(puma, q)
    )


tau = rd.inverse_dynamics(puma, q, qd, qdd, actuators=False)
scale = np.abs(tau).max()
assert np.abs(closed_form(q, qd, qdd) - tau).max() < 1e-9 * scale

# %%
# 3. Generated code
# -----------------
# ``robodyn.symbolic`` derives the customized Newton-Euler model (every intermediate a
# named symbol, zeros and ones substituted away) and prints it as straight-line code;
# its operation count is the lecture's "computational cost". ``compile_dynamics`` is
# the same code in Numba.
code = rs.generate(rs.newton_euler(puma, actuators=False), target="python")
print("generated Newton-Euler, PUMA 560:", code.op_count)
assert code.op_count == {"mul": 192, "add": 143, "func": 10}  # docs/symbolic.md's table
generated = code.compile()
compiled = rd.compile_dynamics(puma, actuators=False)
assert np.abs(generated(q, qd, qdd) - tau).max() < 1e-9 * scale
assert np.abs(compiled(q, qd, qdd) - tau).max() < 1e-9 * scale

# %%
# 4. Look-up tables
# -----------------
# ``lookup_table`` finds which joints each entry of B and G depends on (here q2…q5)
# and tabulates it on a regular grid (cubic interpolation); C q̇ comes from the table's
# derivatives. The interpolation error falls as the grid is refined (here by ~2.6 when
# the step halves: the velocity terms use the interpolant's derivatives) while the
# memory grows as points⁴.
errors, tables = {}, {}
for points in (7, 13):
    tables[points] = rd.lookup_table(puma, points, actuators=False)
    errors[points] = np.abs(tables[points].inverse_dynamics(q, qd, qdd) - tau).max()
    print(
        f"table, {points} points per joint: {tables[points].memory_bytes / 1e6:.2f} MB, "
        f"max error {errors[points]:.3f} N m ({errors[points] / scale:.1%} of the peak)"
    )
table = tables[13]
assert errors[13] < 0.02 * scale
assert errors[13] < errors[7] / 2  # the grid step halves

# %%
# Timings
# -------
methods = {
    "recursion (RNEA)": lambda: rd.inverse_dynamics(puma, q, qd, qdd, actuators=False),
    "closed form B q̈ + C q̇ + G": lambda: closed_form(q, qd, qdd),
    "generated code (NumPy)": lambda: generated(q, qd, qdd),
    "generated code (Numba)": lambda: compiled(q, qd, qdd),
    "look-up table (13 points)": lambda: table.inverse_dynamics(q, qd, qdd),
}
per_state = {name: median_time(f) / N * 1e6 for name, f in methods.items()}
for name, us in per_state.items():
    print(f"{name:28s} {us:8.2f} µs per state")

fig, ax = plt.subplots(figsize=(7, 3.5))
ax.barh(list(per_state), list(per_state.values()))
ax.set(
    xscale="log", xlabel="µs per state (median, batch of 2000)", title="PUMA 560 inverse dynamics"
)
fig.tight_layout()

# %%
# The recursion and the generated code cost O(n) per state; the closed form forms
# three n × n matrices (O(n²) and more); a table trades memory for arithmetic and
# carries its interpolation error, which a regulator must absorb (next tutorial).
