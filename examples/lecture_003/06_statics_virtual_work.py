"""
Statics by virtual work: τ = Jᵀ F and the joint reactions
=========================================================

This tutorial follows lecture notes 003 (``/work/shared/seeds/003_80d4b276985bdb53.txt``),
section "2.3 Statics": the balance of forces and moments on each link
(``f_{i-1,i} − f_{i,i+1} + m_i g = 0`` and the moment balance about the centroid),
then the principle of virtual work, ``δwork = τᵀ δq − Fᵀ δp = (τ − Jᵀ F)ᵀ δq``, whose
vanishing for every δq gives ``τ = Jᵀ F``, written out for the 2R arm.

robodyn's :func:`robodyn.static_torques` is ``τ = Jᵀ F + G(q)`` (F: the wrench the
tool exerts **on the environment**, base-aligned axes, at the tool), and
:func:`robodyn.joint_reactions` gives every ``f_{i-1,i}``, ``N_{i-1,i}``.
"""

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd

# %%
# τ = Jᵀ F on the 2R arm
# ----------------------
# The lecture's matrix: ``τ1 = (−l1 s1 − l2 s12) F1 + (l1 c1 + l2 c12) F2``,
# ``τ2 = −l2 s12 F1 + l2 c12 F2``. With gravity switched off (``gravity=np.zeros(3)``)
# robodyn's static torques are exactly that.

L1, L2 = 0.5, 0.4  # m
arm = rd.models.load("planar_2r", l1=L1, l2=L2)


def tau_jt_f(t1, t2, f1, f2):
    """The lecture's τ = Jᵀ F (N·m, (2,)) for θ (rad) and the tool force F1, F2 (N)."""
    s1, c1, s12, c12 = np.sin(t1), np.cos(t1), np.sin(t1 + t2), np.cos(t1 + t2)
    return np.array(
        [(-L1 * s1 - L2 * s12) * f1 + (L1 * c1 + L2 * c12) * f2, -L2 * s12 * f1 + L2 * c12 * f2]
    )


q = np.array([0.6, 0.8])  # rad
F = np.array([12.0, -30.0])  # N, pushed by the tool on the environment
wrench = np.array([F[0], F[1], 0.0, 0.0, 0.0, 0.0])
tau = rd.static_torques(arm, q, wrench, gravity=np.zeros(3))
print("robodyn  τ (N·m):", tau)
print("lecture  τ (N·m):", tau_jt_f(*q, *F))
assert np.allclose(tau, tau_jt_f(*q, *F), atol=1e-12)

# %%
# The virtual work vanishes to first order
# ----------------------------------------
# For a small virtual displacement δq the tool moves ``δp = p(q + δq) − p(q)``;
# ``τᵀ δq − Fᵀ δp`` is of second order in ``|δq|`` (it vanishes for infinitesimal δq).

direction = np.array([0.6, -0.8])  # a unit virtual displacement direction
for eps in (1e-3, 1e-4, 1e-5):
    dq = eps * direction
    dp = rd.frame_pose(arm, q + dq)[:2, 3] - rd.frame_pose(arm, q)[:2, 3]
    work = tau @ dq - F @ dp
    print(f"|δq| = {eps:.0e}: δwork = {work:+.2e} J")
    assert abs(work) < 100 * eps**2 * np.abs(F).sum()

# %%
# With its own weight: τ = Jᵀ F + G(q)
# ------------------------------------
# The arm's gravity torques are the lecture's (section 2.4)
# ``G1 = m1 lc1 g c1 + m2 g (lc2 c12 + l1 c1)``, ``G2 = m2 g lc2 c12``;
# ``static_torques`` adds them when ``gravity`` is left to the model's.

m1, m2, lc1, lc2, g = 2.0, 1.5, 0.25, 0.2, 9.81  # the planar_2r defaults
c1, c12 = np.cos(q[0]), np.cos(q.sum())
G = np.array([m1 * lc1 * g * c1 + m2 * g * (lc2 * c12 + L1 * c1), m2 * g * lc2 * c12])
tau_g = rd.static_torques(arm, q, wrench)
print("with gravity τ (N·m):", tau_g, " closed form:", tau_jt_f(*q, *F) + G)
assert np.allclose(tau_g, tau_jt_f(*q, *F) + G, atol=1e-12)

# %%
# Which joint is loaded most? The torque needed for a 20 N downward push
# (F = (0, −20) N) over the configurations θ2 ∈ (0, π) at θ1 = 0.3 rad.

theta2 = np.linspace(0.05, np.pi - 0.05, 60)
qs = np.column_stack([np.full_like(theta2, 0.3), theta2])
push = np.broadcast_to([0.0, -20.0, 0.0, 0.0, 0.0, 0.0], (60, 6))
taus = rd.static_torques(arm, qs, push, gravity=np.zeros(3))
assert np.allclose(taus, np.array([tau_jt_f(0.3, t2, 0.0, -20.0) for t2 in theta2]), atol=1e-12)
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(theta2, taus[:, 0], label="τ1")
ax.plot(theta2, taus[:, 1], label="τ2")
ax.set_xlabel("θ2 (rad)")
ax.set_ylabel("τ (N·m)")
ax.set_title("2R arm pushing 20 N down, θ1 = 0.3 rad")
ax.grid(True)
ax.legend()
fig.tight_layout()

# %%
# The joint reactions of a real arm
# ---------------------------------
# On the PUMA 560 at rest exerting a wrench F on its environment, the Newton-Euler
# reactions ``f_{i-1,i}``, ``N_{i-1,i}`` (:func:`robodyn.joint_reactions` at
# q̇ = q̈ = 0 with the environment's push-back ``f_ext = −F``) satisfy the lecture's
# balance on every link, with ``f_{n,n+1} = F``. With ``reference="spatial"`` the
# moments are about the base origin O, so the moment balance reads
# ``N_{i-1,i} − N_{i,i+1} + c_i × m_i g = 0`` (c_i: link i's centroid).

puma = rd.models.load("puma560")
qp = np.array([0.2, -0.4, 0.3, 0.5, 0.6, 0.7])
zero = np.zeros(6)
Fp = np.array([10.0, -5.0, 20.0, 1.0, 2.0, 3.0])  # N, N·m exerted by the tool
reac = rd.joint_reactions(puma, qp, zero, zero, f_ext={"tool": -Fp}, reference="spatial")
tool = rd.frame_pose(puma, qp)[:3, 3]
poses = rd.forward_kinematics(puma, qp)  # (6, 4, 4) body frames, where model.com is given
centroids = np.einsum("bij,bj->bi", poses[:, :3, :3], puma.com) + poses[:, :3, 3]
g_vec = puma.gravity
f_next = np.vstack([reac[1:, :3], Fp[:3]])  # f_{i,i+1}; the last is F
n_next = np.vstack([reac[1:, 3:], Fp[3:] + np.cross(tool, Fp[:3])])  # about O
force_balance = reac[:, :3] - f_next + puma.mass[:, None] * g_vec
moment_balance = reac[:, 3:] - n_next + np.cross(centroids, puma.mass[:, None] * g_vec)
print("largest force residual (N):", np.abs(force_balance).max())
print("largest moment residual (N·m):", np.abs(moment_balance).max())
assert np.abs(force_balance).max() < 1e-10
assert np.abs(moment_balance).max() < 1e-10

# %%
# The actuator torque is the reaction moment's component along the joint axis
# (the other components are carried by the bearings), and equals ``Jᵀ F + G``.
# With ``reference="world"`` the moment is about the joint's own origin.

reac_w = rd.joint_reactions(puma, qp, zero, zero, f_ext={"tool": -Fp})
axes = rd.jacobian(puma, qp)[3:, :].T  # (6, 3) joint axes in the base frame
tau_axis = np.einsum("ij,ij->i", axes, reac_w[:, 3:])
tau_static = rd.static_torques(puma, qp, Fp, actuators=False)
print("axis moments (N·m):", tau_axis)
print("Jᵀ F + G    (N·m):", tau_static)
assert np.allclose(tau_axis, tau_static, atol=1e-10)
# joint 1 carries the whole robot's weight plus the tool's force: f_01 = F − Σ m_i g
print("force through joint 1 (N):", reac[0, :3], " F − Σ m g:", Fp[:3] - puma.mass.sum() * g_vec)
assert np.allclose(reac[0, :3], Fp[:3] - puma.mass.sum() * g_vec, atol=1e-10)
