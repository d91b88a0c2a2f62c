"""
Grübler's formula and where it fails
====================================

This tutorial follows lecture notes 003 (``/work/shared/seeds/003_80d4b276985bdb53.txt``),
section "2.2 Planar Kinematics", its part on **degrees of freedom**: Grübler's formula

.. math:: DOF = m (N - 1 - J) + \\sum_{i=1}^{J} f_i

(N bodies including the ground, J joints, m = 3 planar or 6 spatial, f_i each
joint's DOF), its examples ``3(4 − 1 − 4) + 4 = 1`` (a four-bar) and
``3(5 − 1 − 6) + 6 = 0`` — which the notes mark "????", since the mechanism in the
lost figure moves anyway.

The formula counts constraints as if they were independent. robodyn's
:func:`robodyn.closed_mobility` compares the count with the true mobility,
``n − rank J_c(q)`` (J_c: the loop-closure Jacobian), on the built-in closed chains.
"""

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd

# %%
# The lecture's two counts
# ------------------------
# :func:`robodyn.mobility` is the formula itself.


def grubler(m, bodies, dofs):
    """The lecture's DOF = m (N − 1 − J) + Σ f_i (an int)."""
    return m * (bodies - 1 - len(dofs)) + sum(dofs)


assert rd.mobility(4, [1] * 4, m=3) == grubler(3, 4, [1] * 4) == 1  # 3(4 − 1 − 4) + 4
assert rd.mobility(5, [1] * 6, m=3) == grubler(3, 5, [1] * 6) == 0  # 3(5 − 1 − 6) + 6
assert rd.mobility(7, [1] * 6) == 6  # a serial 6R arm: 6 (7 − 1 − 6) + 6
print("four-bar: 1, five-body truss: 0, serial 6R arm: 6")

# %%
# Counted with the wrong m, the planar four-bar becomes a "structure": a planar
# mechanism's bodies have 3 DOF, not 6.
assert rd.mobility(4, [1] * 4, m=6) == -2

# %%
# Count versus mobility on the built-in closed chains
# ---------------------------------------------------
# ``closed_mobility`` reports Grübler's count (with the bodies, joints and m it
# used) and the rank-based mobility at the model's consistent state ``q0``.

EXPECTED = {  # name: (Grübler's count, true mobility)
    "fourbar": (1, 1),
    "grubler_fourbar": (1, 1),
    "grubler_parallelogram3": (0, 1),
    "parallelogram": (-2, 1),
    "bennett": (-2, 1),
    "five_bar": (2, 2),
    "delta": (3, 3),
    "stewart": (6, 6),
}
print(f"{'model':24s} {'m':>2s} {'N':>3s} {'J':>3s} {'count':>6s} {'mobility':>9s}  redundant")
results = {}
for name, (count, mob) in EXPECTED.items():
    r = rd.closed_mobility(rd.models.load(name))
    results[name] = r
    print(
        f"{name:24s} {r.grubler_m:2d} {r.bodies:3d} {r.joints:3d} {r.grubler:6d} "
        f"{r.mobility:9d}  {len(r.redundant)}"
    )
    assert r.grubler == grubler(r.grubler_m, r.bodies, r.joint_dofs) == count
    assert r.mobility == mob
    assert r.over_constrained == (mob > count)

# %%
# Failure 1: the lecture's "????" — a parallelogram with a third crank
# --------------------------------------------------------------------
# Our reading of the lost figure (``grubler_parallelogram3``): three equal, parallel
# cranks pinned to one coupler. The third crank imposes nothing the other two do
# not already impose: one of the 4 closure equations is redundant, rank J_c = 3
# and the mechanism moves with 4 − 3 = 1 DOF, although Grübler counts 0.

chain = rd.models.load("grubler_parallelogram3")
r = results["grubler_parallelogram3"]
print("redundant closure row:", r.redundant_rows, " singular values:", r.singular_values)
Jc = rd.closed.constraint_jacobian(chain, chain.q0)  # (4, 4)
null = np.linalg.svd(Jc)[2][-1]  # the joint velocities that keep every loop closed
print("a velocity that keeps the loops closed (rad/s):", null / null[0])
assert np.allclose(Jc @ null, 0.0, atol=1e-12)
assert np.allclose(null / null[0], [1.0, -1.0, 1.0, 1.0], atol=1e-12)  # q = [θ, −θ, θ, θ]

# a finite motion, not only an instantaneous one: assemble the loop as crank 1 turns
# (``continuation`` follows the branch from one angle to the next)
angles = np.linspace(0.3, 2.8, 6)
motion = rd.closed.assemble(chain, angles[:, None], continuation=True)
assert np.allclose(rd.closed.closure_residual(chain, motion.q), 0.0, atol=1e-10)

fig, ax = plt.subplots(figsize=(7, 3.2))
pivots = np.array([[0.0, 0.0], [0.3, 0.0], [0.6, 0.0]])  # O1, O2, O3 (m), the defaults
for k, q in enumerate(motion.q):
    tips = np.array(
        [rd.frame_pose(chain, q, f)[:2, 3] for f in ("crank1_tip", "crank2_tip", "crank3_tip")]
    )
    colour = plt.cm.viridis(k / (len(angles) - 1))
    for pivot, tip in zip(pivots, tips, strict=True):
        ax.plot(*np.transpose([pivot, tip]), color=colour, lw=2)
    ax.plot(tips[:, 0], tips[:, 1], color=colour, lw=4, alpha=0.6)  # the coupler
ax.plot(pivots[:, 0], pivots[:, 1], "k^", ms=10)
ax.set_aspect("equal")
ax.set_title("Grübler: 3(5 − 1 − 6) + 6 = 0, yet it moves (crank 1 from 0.3 to 2.8 rad)")
ax.set_xlabel("x (m)")
ax.set_ylabel("y (m)")
ax.grid(True)
fig.tight_layout()

# %%
# Failure 2: Bennett's spatial 4R linkage
# ---------------------------------------
# Four revolute joints with skew axes, opposite links equal and
# ``a1 / sin α1 = a2 / sin α2`` (Bennett's condition). Counted as a spatial
# mechanism it is a structure, ``6(4 − 1 − 4) + 4 = −2``; yet it closes along the
# one-parameter motion ``θ3 = −θ1``, ``θ4 = −θ2`` with
# ``tan(θ1/2) tan(θ2/2) = sin((α2 + α1)/2) / sin((α2 − α1)/2)`` (G. T. Bennett, 1903).
# We assert the closure residual is zero along it.

bennett = rd.models.load("bennett")  # α1 = π/6, α2 = π/3 (the defaults)
alpha1, alpha2 = np.pi / 6, np.pi / 3
ratio = np.sin((alpha2 + alpha1) / 2) / np.sin((alpha2 - alpha1) / 2)
theta1 = np.linspace(0.2, 2.8, 14)
theta2 = 2 * np.arctan(ratio / np.tan(theta1 / 2))
states = np.column_stack([theta1, theta2, -theta1])  # the tree's joints j1, j2, j3
residual = np.abs(rd.closed.closure_residual(bennett, states)).max()
print(f"Bennett: largest closure residual along the motion {residual:.1e}")
assert residual < 1e-12
rb = results["bennett"]
print("Bennett redundant rows:", rb.redundant_rows)
assert rb.grubler == -2 and rb.mobility == 1 and len(rb.redundant) == 3

# %%
# The same holds for the planar parallelogram described as a spatial mechanism
# (``"parallelogram"``): with all hinge axes parallel, the out-of-plane point row and
# both axis rows of the cut hinge are implied by the others.

rp = results["parallelogram"]
print("parallelogram redundant rows:", rp.redundant_rows)
assert len(rp.redundant) == 3

# %%
# Where the formula is right: the five-bar (2 DOF), the Delta (3) and the
# Stewart platform modelled with U-P-S legs (6) have no redundant constraint.
for name in ("five_bar", "delta", "stewart"):
    assert not results[name].over_constrained
