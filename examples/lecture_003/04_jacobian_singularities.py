"""
The Jacobian, singularities and a manipulability map
====================================================

This tutorial follows lecture notes 003 (``/work/shared/seeds/003_80d4b276985bdb53.txt``),
section "2.2 Planar Kinematics", its differential part: the **Jacobian Matrix** of the
planar 2R arm, ``v_e = J q̇``, the columns ``J1``, ``J2`` whose alignment
(θ2 = 0 or 180°) makes J **singular**, and ``J⁻¹ = adj(J)/det J`` with
``det J = l1 l2 sin θ2``. It then looks at the same question on a real arm, the
PUMA 560, whose Jacobian vanishes at its wrist, elbow and shoulder singularities.
"""

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd

# %%
# The 2R Jacobian in closed form
# ------------------------------
# :func:`robodyn.jacobian` returns the geometric Jacobian ``(6, n)``, rows
# ``[linear; angular]`` in the base frame. Its rows 0 and 1 (v_x, v_y) are the
# lecture's 2 × 2 matrix.

L1, L2 = 0.5, 0.4  # m
arm = rd.models.load("planar_2r", l1=L1, l2=L2)


def jacobian_2r(t1, t2):
    """The lecture's 2 × 2 Jacobian (m/rad) of the 2R tool at θ1, θ2 (rad)."""
    s1, c1, s12, c12 = np.sin(t1), np.cos(t1), np.sin(t1 + t2), np.cos(t1 + t2)
    return np.array([[-L1 * s1 - L2 * s12, -L2 * s12], [L1 * c1 + L2 * c12, L2 * c12]])


q = np.array([0.4, 1.1])
J = rd.jacobian(arm, q)[:2, :]
print("robodyn J[:2]:\n", J)
print("lecture J:\n", jacobian_2r(*q))
assert np.allclose(J, jacobian_2r(*q), atol=1e-12)

# v_e = J1 θ̇1 + J2 θ̇2: a linear combination of the columns
qd = np.array([0.7, -0.3])
assert np.allclose(J @ qd, J[:, 0] * qd[0] + J[:, 1] * qd[1], atol=1e-15)

# %%
# det J = l1 l2 sin θ2, and the manipulability
# --------------------------------------------
# Yoshikawa's manipulability ``w = √det(J Jᵀ)`` of the two position rows is
# ``|det J|`` (:func:`robodyn.manipulability` with ``rows=(0, 1)``).

theta2 = np.linspace(-np.pi, np.pi, 73)
qs = np.column_stack([np.full_like(theta2, 0.3), theta2])  # (73, 2), a batch
dets = np.linalg.det(rd.jacobian(arm, qs)[..., :2, :])
w = rd.manipulability(arm, qs, rows=(0, 1))
closed = L1 * L2 * np.sin(theta2)
print(f"max |det J − l1 l2 sin θ2| over θ2: {np.max(np.abs(dets - closed)):.1e}")
assert np.allclose(dets, closed, atol=1e-12)
assert np.allclose(w, np.abs(closed), atol=1e-12)

# at θ2 = 0 and π the columns are parallel: the arm is singular
for t2 in (0.0, np.pi):
    sing = rd.is_singular(arm, [0.3, t2], rows=(0, 1))
    print(f"θ2 = {t2:.3f}: singular = {bool(sing)}")
    assert sing
assert not rd.is_singular(arm, q, rows=(0, 1))

# %%
# ``J⁻¹ = adj(J)/det J`` solves the inverse differential kinematics as long as
# ``sin θ2 ≠ 0``; the joint rates blow up like ``1/sin θ2`` near the singularity.
# (The lecture's written-out θ̇2 formula lacks a factor l2: see the two-link
# dynamics tutorial, ``07_two_link_dynamics.py``, for the check.)

v = np.array([0.1, 0.0])  # m/s
s1, c1, s12, c12 = np.sin(q[0]), np.cos(q[0]), np.sin(q.sum()), np.cos(q.sum())
adj = np.array([[L2 * c12, L2 * s12], [-L1 * c1 - L2 * c12, -L1 * s1 - L2 * s12]])
qd_closed = adj @ v / (L1 * L2 * np.sin(q[1]))
assert np.allclose(np.linalg.solve(J, v), qd_closed, atol=1e-12)

# %%
# A manipulability map of the 2R arm: sample the joint space, colour the tool
# positions by w. It is largest at θ2 = ±90° and zero on the outer
# (stretched, r = l1 + l2) and inner (folded, ``r = |l1 − l2|``) boundaries.

rng = np.random.default_rng(3)
samples = rng.uniform(-np.pi, np.pi, size=(4000, 2))
tips = rd.frame_pose(arm, samples)[:, :2, 3]  # (4000, 2) m
w_samples = rd.manipulability(arm, samples, rows=(0, 1))

fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(10, 4.2))
ax0.plot(theta2, w, lw=2, label="robodyn manipulability")
ax0.plot(theta2, np.abs(closed), "k--", label="|l1 l2 sin θ2|")
ax0.set_xlabel("θ2 (rad)")
ax0.set_ylabel("w (m²)")
ax0.legend()
ax0.grid(True)
sc = ax1.scatter(tips[:, 0], tips[:, 1], c=w_samples, s=4, cmap="viridis")
ax1.set_aspect("equal")
ax1.set_title("2R arm: manipulability over the workspace")
ax1.set_xlabel("x (m)")
ax1.set_ylabel("y (m)")
fig.colorbar(sc, ax=ax1, label="w (m²)")
fig.tight_layout()

# %%
# The PUMA 560: wrist, elbow and shoulder singularities
# -----------------------------------------------------
# For the six-joint PUMA (tool at the wrist centre, Paul's DH frames with
# ``a2 = 0.4318``, ``a3 = 0.0203``, ``d4 = 0.4318`` m) the 6 × 6 Jacobian's
# determinant factors as
#
# .. math:: \det J = a_2 \, \sin\theta_5 \,(d_4 c_3 + a_3 s_3)\,(a_2 c_2 + a_3 c_{23} - d_4 s_{23})
#
# (a factorisation we checked numerically, below, at random configurations); its
# three factors are the three singularities:
# **wrist** (θ5 = 0: axes 4 and 6 align), **elbow** (``d4 c3 + a3 s3 = 0``: the
# shoulder-wrist distance is extremal in θ3, the arm stretched or folded) and
# **shoulder** (the wrist centre on axis 1).

puma = rd.models.load("puma560")
a2, a3, d4, d3 = 0.4318, 0.0203, 0.4318, 0.15005


def det_puma(qp):
    """The factorised det J of the PUMA for ``qp`` (..., 6) rad; units m³."""
    c2, c3 = np.cos(qp[..., 1]), np.cos(qp[..., 2])
    s3, s5 = np.sin(qp[..., 2]), np.sin(qp[..., 4])
    c23, s23 = np.cos(qp[..., 1] + qp[..., 2]), np.sin(qp[..., 1] + qp[..., 2])
    return a2 * s5 * (d4 * c3 + a3 * s3) * (a2 * c2 + a3 * c23 - d4 * s23)


qp = rng.uniform(-1.0, 1.0, size=(50, 6))
dets_p = np.linalg.det(rd.jacobian(puma, qp))
print(f"PUMA: max |det J − factorised| = {np.max(np.abs(dets_p - det_puma(qp))):.1e}")
assert np.allclose(dets_p, det_puma(qp), atol=1e-12)

# the shoulder factor is the wrist centre's distance from axis 1 (offset d3 removed)
p = rd.frame_pose(puma, qp)[:, :3, 3]
t23 = qp[:, 1] + qp[:, 2]
shoulder = a2 * np.cos(qp[:, 1]) + a3 * np.cos(t23) - d4 * np.sin(t23)
assert np.allclose(np.abs(shoulder), np.sqrt(p[:, 0] ** 2 + p[:, 1] ** 2 - d3**2), atol=1e-12)

q_elbow = -np.arctan2(d4, a3)  # d4 c3 + a3 s3 = 0
for name, qs_ in (
    ("wrist θ5 = 0", [0.2, 0.3, 0.4, 0.5, 0.0, 0.6]),
    ("elbow θ3 = −atan(d4/a3)", [0.2, 0.3, q_elbow, 0.5, 0.7, 0.6]),
    ("shoulder", [0.2, np.arctan2(a2 + a3, d4), 0.0, 0.5, 0.7, 0.6]),
    ("regular", [0.2, 0.3, 0.4, 0.5, 0.7, 0.6]),
):
    sv = rd.singular_values(puma, qs_)
    print(f"{name:26s} σ_min = {sv[-1]:.2e}  singular = {bool(rd.is_singular(puma, qs_))}")
    assert bool(rd.is_singular(puma, qs_)) == (name != "regular")

# %%
# A map of the PUMA's manipulability over (θ3, θ5) at θ2 = 0.3 rad: the dark
# lines are the elbow (θ3 = −1.524 rad) and wrist (θ5 = 0) singularities.

t3 = np.linspace(puma.q_min[2], puma.q_max[2], 61)
t5 = np.linspace(puma.q_min[4], puma.q_max[4], 41)
T3, T5 = np.meshgrid(t3, t5)
grid = np.zeros((*T3.shape, 6))
grid[..., 1], grid[..., 2], grid[..., 4] = 0.3, T3, T5
wp = rd.manipulability(puma, grid)
assert np.allclose(wp, np.abs(det_puma(grid)), atol=1e-12)

fig, ax = plt.subplots(figsize=(6, 4))
mesh = ax.pcolormesh(T3, T5, wp, shading="auto", cmap="magma")
ax.axvline(q_elbow, color="c", ls="--", label="elbow singularity")
ax.axhline(0.0, color="w", ls=":", label="wrist singularity")
ax.set_xlabel("θ3 (rad)")
ax.set_ylabel("θ5 (rad)")
ax.set_title("PUMA 560 manipulability, θ2 = 0.3 rad")
ax.legend(loc="upper right", fontsize=8)
fig.colorbar(mesh, ax=ax, label="w = |det J| (m³)")
fig.tight_layout()
