"""
Redundancy: the planar 3R arm's self-motion
===========================================

This tutorial follows lecture notes 003 (``/work/shared/seeds/003_80d4b276985bdb53.txt``),
section "2.2 Planar Kinematics", its paragraph on the **redundant robot**: "when a
planar (spatial) robot arm has more than three (six) degrees of freedom, we can find
an infinite number of solutions that provide the same motion at the end-effecter" —
as the human elbow moves while the hand stays on the desk.

Here the task is the tool's *position* (x, y) only, so the planar 3R arm has one
DOF more than the task needs. Joint velocities in the null space of the 2 × 3
position Jacobian move the arm without moving the tool: its **self-motion**.
"""

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd

arm = rd.models.load("planar_3r")  # l1, l2, l3 = 0.5, 0.4, 0.2 m
L1, L2, L3 = 0.5, 0.4, 0.2


def position_jacobian(q):
    """Rows v_x, v_y (2, 3) of the tool's Jacobian (m/rad), base frame."""
    return rd.jacobian(arm, q)[:2, :]


def tool_xy(q):
    """Tool position (..., 2) in m for q (..., 3) rad."""
    return rd.frame_pose(arm, q)[..., :2, 3]


# %%
# Infinitely many joint velocities for one tool velocity
# ------------------------------------------------------
# ``q̇ = J⁺ v + (I − J⁺ J) z`` gives the tool velocity v for every z: J⁺ v is the
# least-norm solution, ``(I − J⁺ J)`` projects onto the null space of J.

q0 = np.array([0.2, 1.0, 0.9])
J = position_jacobian(q0)
J_pinv = np.linalg.pinv(J)
projector = np.eye(3) - J_pinv @ J
v = np.array([0.05, -0.02])  # m/s
rng = np.random.default_rng(0)
for _ in range(3):
    qd = J_pinv @ v + projector @ rng.standard_normal(3)
    print("q̇ =", np.round(qd, 4), " J q̇ =", J @ qd)
    assert np.allclose(J @ qd, v, atol=1e-12)

# %%
# The null space is one-dimensional; for the planar 3R its direction is the
# cross product of J's two rows (orthogonal to both).

n = np.cross(J[0], J[1])
n /= np.linalg.norm(n)
assert np.allclose(J @ n, 0.0, atol=1e-12)
assert np.allclose(projector, np.outer(n, n), atol=1e-12)
print("null-space direction:", n)

# %%
# Self-motion: following the null space
# -------------------------------------
# Integrating ``q̇ = n(q)`` moves every joint while the tool stays put. (RK4 steps;
# a small feedback ``J⁺ K (p0 − p)`` removes the integration drift.)


def null_direction(q, sign):
    """Unit null-space direction (3,) of J(q), oriented by ``sign`` (rad per unit step)."""
    Jq = position_jacobian(q)
    d = np.cross(Jq[0], Jq[1])
    return np.sign(sign @ d) * d / np.linalg.norm(d) if sign is not None else d / np.linalg.norm(d)


def self_motion(q_start, steps, h):
    """Configurations (steps + 1, 3) along the self-motion from ``q_start`` (step h rad)."""
    p_goal = tool_xy(q_start)
    path, q, direction = [q_start], q_start.copy(), null_direction(q_start, None)

    def rate(qq):
        dq = null_direction(qq, direction)
        return dq + np.linalg.pinv(position_jacobian(qq)) @ (10.0 * (p_goal - tool_xy(qq)))

    for _ in range(steps):
        k1 = rate(q)
        k2 = rate(q + h / 2 * k1)
        k3 = rate(q + h / 2 * k2)
        k4 = rate(q + h * k3)
        q = q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        direction = null_direction(q, direction)
        path.append(q)
    return np.array(path)


path = self_motion(q0, steps=100, h=0.03)
drift = np.linalg.norm(tool_xy(path) - tool_xy(q0), axis=1).max()
phi = path.sum(axis=1)  # the tool orientation φe = θ1 + θ2 + θ3 changes along it
print(f"tool drift along the self-motion: {drift:.1e} m")
print(f"φe along it: from {phi.min():.3f} to {phi.max():.3f} rad")
assert drift < 1e-6  # RK4 with h = 0.03: O(h⁴) per unit length, damped by the feedback
assert phi.max() - phi.min() > 0.5

# %%
# The self-motion is the set of IK solutions for the same (x, y) and every
# orientation φe: for each point of the path, the closed-form 3R inverse kinematics
# (:func:`robodyn.analytic_ik`, lecture section "inverse kinematics") at
# ``(x, y, φe)`` returns that configuration as one of its two solutions.

x, y = tool_xy(q0)
for q in path[::10]:
    ik = rd.analytic_ik(arm, np.array([x, y, q.sum()]))
    gap = np.abs((ik.q - q + np.pi) % (2 * np.pi) - np.pi).max(axis=1).min()
    assert ik.success and gap < 1e-5, gap  # rad: the path's drift (< 1e-6 m) over ~0.2 m links
print("every self-motion configuration is a closed-form IK solution for (x, y, φe)")

# %%
# The arm drawn along its self-motion: the tool (star) does not move.


def joint_points(q):
    """Base, elbows and tool (4, 2) in m."""
    tips = [rd.frame_pose(arm, q, f"link{i}")[:2, 3] for i in (1, 2, 3)]  # DH frames 1-3
    return np.vstack([[0.0, 0.0], *tips])


fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(10, 4.2))
for k, q in enumerate(path[::10]):
    pts = joint_points(q)
    ax0.plot(pts[:, 0], pts[:, 1], "-o", ms=3, color=plt.cm.plasma(k / 10), lw=1.5)
ax0.plot(x, y, "k*", ms=14)
ax0.set_aspect("equal")
ax0.set_title("planar 3R: self-motion at a fixed tool position")
ax0.set_xlabel("x (m)")
ax0.set_ylabel("y (m)")
ax0.grid(True)
for j in range(3):
    ax1.plot(np.arange(len(path)) * 0.03, path[:, j], label=f"θ{j + 1}")
ax1.set_xlabel("arc length along the null space (rad)")
ax1.set_ylabel("joint angle (rad)")
ax1.legend()
ax1.grid(True)
fig.tight_layout()
