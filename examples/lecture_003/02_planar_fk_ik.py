"""
Planar forward and inverse kinematics: both solutions
=====================================================

This tutorial follows lecture notes 003 (``/work/shared/seeds/003_80d4b276985bdb53.txt``),
section "2.2 Planar Kinematics": the forward kinematic equations of the planar
arm, the **inverse kinematics** of the three-link arm through its wrist point
(θ2 = π − β, θ1 = α − γ, θ3 = φe − θ1 − θ2) and its second solution
(θ1' = θ1 + 2γ, θ2' = −θ2, θ3' = θ3 + 2θ2 − 2γ).

Every closed form below is asserted against robodyn: the forward kinematics
against :func:`robodyn.frame_pose`, the inverse kinematics against the closed-form
solver :func:`robodyn.analytic_ik` and the numerical :func:`robodyn.inverse_kinematics`.
"""

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd

# %%
# Forward kinematics of the 2R and 3R arms
# ----------------------------------------
# The lecture writes ``x_e = l1 cos θ1 + l2 cos(θ1+θ2) + l3 cos(θ1+θ2+θ3)``,
# ``y_e`` likewise with sines and ``φ_e = θ1 + θ2 + θ3``. The built-in
# ``planar_3r`` arm is that arm (standard DH, joint axes along the base z axis);
# ``planar_2r`` is its two-link version.

L1, L2, L3 = 0.5, 0.4, 0.2  # m, the built-in defaults
arm2 = rd.models.load("planar_2r", l1=L1, l2=L2)
arm3 = rd.models.load("planar_3r", l1=L1, l2=L2, l3=L3)


def fk_3r(theta):
    """The lecture's (x_e, y_e, φ_e) of the 3R arm; ``theta`` (3,) rad -> (3,) m, m, rad."""
    t1, t12, t123 = np.cumsum(theta)
    x = L1 * np.cos(t1) + L2 * np.cos(t12) + L3 * np.cos(t123)
    y = L1 * np.sin(t1) + L2 * np.sin(t12) + L3 * np.sin(t123)
    return np.array([x, y, t123])


theta = np.array([0.3, 0.9, -0.5])
pose = rd.frame_pose(arm3, theta)  # (4, 4) tool pose in the base frame
phi = np.arctan2(pose[1, 0], pose[0, 0])  # angle of the tool's x axis about z
closed = fk_3r(theta)
print("robodyn  x, y, phi:", pose[0, 3], pose[1, 3], phi)
print("lecture  x, y, phi:", *closed)
assert np.allclose([pose[0, 3], pose[1, 3], phi], closed, atol=1e-12)

# %%
# Inverse kinematics of the 3R arm, the lecture's way
# ---------------------------------------------------
# Subtract the last link to get the wrist ``(x_w, y_w)``, then the law of
# cosines in the triangle (l1, l2, r) gives β and γ.


def ik_3r_lecture(x_e, y_e, phi_e):
    """Both lecture solutions (2, 3) rad of the 3R arm for the pose (m, m, rad)."""
    xw, yw = x_e - L3 * np.cos(phi_e), y_e - L3 * np.sin(phi_e)
    r2 = xw**2 + yw**2
    beta = np.arccos((L1**2 + L2**2 - r2) / (2 * L1 * L2))
    gamma = np.arccos((r2 + L1**2 - L2**2) / (2 * L1 * np.sqrt(r2)))
    alpha = np.arctan2(yw, xw)  # tan⁻¹(y_w/x_w) in the right quadrant
    t1, t2 = alpha - gamma, np.pi - beta
    t3 = phi_e - t1 - t2
    first = np.array([t1, t2, t3])
    second = np.array([t1 + 2 * gamma, -t2, t3 + 2 * t2 - 2 * gamma])
    return np.vstack([first, second]), gamma


def wrap(a):
    """Angles wrapped into [−π, π) (rad), any shape."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


target = closed  # the pose reached by ``theta`` above
lecture_solutions, gamma = ik_3r_lecture(*target)
ik = rd.analytic_ik(arm3, target)  # planar pose (x, y, φ)
print("lecture solutions (rad):\n", lecture_solutions)
print("analytic_ik solutions (rad):\n", ik.q, ik.reason)
assert ik.success and ik.q.shape == (2, 3)
assert np.allclose(wrap(ik.q - wrap(lecture_solutions)), 0.0, atol=1e-9)
for q in lecture_solutions:  # both reach the same pose
    assert np.allclose(wrap(fk_3r(q) - target), 0.0, atol=1e-12)
# the second solution's θ3' = θ3 + 2θ2 − 2γ is the lecture's printed identity
first, second = lecture_solutions
assert np.isclose(wrap(second[2] - (first[2] + 2 * first[1] - 2 * gamma)), 0.0, atol=1e-12)

# %%
# The numerical solver finds the branch nearest its initial guess: started
# near each closed-form solution it converges to that one.

full_target = rd.frame_pose(arm3, theta)
for q_closed in ik.q:
    num = rd.inverse_kinematics(arm3, full_target, q0=q_closed + 0.05, restarts=0)
    print("numeric:", num.q, num.reason, f"residual {num.residual:.1e}")
    assert num.success and np.allclose(wrap(num.q - q_closed), 0.0, atol=1e-8)

# %%
# The 2R arm: elbow up and elbow down
# -----------------------------------
# With ``l3 = 0`` the wrist is the tool: ``cos θ2 = (x² + y² − l1² − l2²)/(2 l1 l2)``
# and ``θ1 = atan2(y, x) − atan2(l2 sin θ2, l1 + l2 cos θ2)``, one solution for each
# sign of θ2.

x, y = 0.55, 0.35  # m, a target inside the annulus |l1 − l2| < r < l1 + l2
c2 = (x**2 + y**2 - L1**2 - L2**2) / (2 * L1 * L2)
closed_2r = []
for s2 in (np.sqrt(1 - c2**2), -np.sqrt(1 - c2**2)):
    t2 = np.arctan2(s2, c2)
    t1 = np.arctan2(y, x) - np.arctan2(L2 * s2, L1 + L2 * c2)
    closed_2r.append([t1, t2])
closed_2r = np.array(closed_2r)
ik2 = rd.analytic_ik(arm2, np.array([x, y]))
print("2R closed form (rad):\n", closed_2r)
print("2R analytic_ik (rad):\n", ik2.q)
assert np.allclose(wrap(ik2.q - closed_2r), 0.0, atol=1e-9)
for q in ik2.q:
    assert np.allclose(rd.frame_pose(arm2, q)[:2, 3], [x, y], atol=1e-12)

# %%
# Both solutions drawn: the joints (base, elbow, tool) of each branch.


def joint_points(model, q):
    """Base, elbow(s) and tool positions (n + 1, 2) in the plane (m) for ``q`` (n,).

    The DH link frames ``"link1"`` … sit at the distal end of each link (the bodies'
    own frames, :func:`robodyn.forward_kinematics`, sit at their joints).
    """
    tips = [rd.frame_pose(model, q, f"link{i + 1}")[:2, 3] for i in range(model.n)]
    return np.vstack([[0.0, 0.0], *tips])


fig, axes = plt.subplots(1, 2, figsize=(9, 4.2))
for ax, model, sols, title, tgt in (
    (axes[0], arm2, ik2.q, "2R: both IK solutions", (x, y)),
    (axes[1], arm3, ik.q, "3R: both IK solutions (same φe)", target[:2]),
):
    labels = ("θ2 > 0 (lecture's)", "θ2 < 0 (mirror)")
    for q, style, label in zip(sols, ("-o", "--s"), labels, strict=True):
        pts = joint_points(model, q)
        ax.plot(pts[:, 0], pts[:, 1], style, lw=2, label=label)
    ax.plot(*tgt, "k*", ms=12, label="target")
    ax.set_aspect("equal")
    ax.grid(True)
    ax.set_title(title)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="best", fontsize=8)
fig.tight_layout()
