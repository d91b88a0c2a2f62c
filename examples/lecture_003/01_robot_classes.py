"""
Robot classes as built-in models, and their workspaces
======================================================

This tutorial follows lecture notes 003 (``/work/shared/seeds/003_80d4b276985bdb53.txt``),
section "2.1 Robot Mechanisms": prismatic and revolute joints, and the robot classes
they build — the **Cartesian** coordinate robot (three prismatic joints), the
**cylindrical** robot (2 prismatic + 1 revolute), the **spherical** robot
(1 prismatic + 2 revolute), the **SCARA** robot and the **articulated** robot.

Each class is a built-in model (:func:`robodyn.models.load`). For each we check the
tool position against the class's coordinates in closed form, then draw its
workspace: the tool positions reached by joint values sampled within the limits.
"""

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd

print("built-in models:", rd.models.names())

# %%
# The joint types of each class
# -----------------------------
# ``model.kind`` holds ``robodyn.PRISMATIC`` or ``robodyn.REVOLUTE`` per joint.

CLASSES = {
    "cartesian_3p": ("Cartesian", "PPP"),
    "cylindrical": ("cylindrical", "RPP"),
    "spherical": ("spherical", "RRP"),
    "scara": ("SCARA", "RRPR"),
    "puma560": ("articulated (PUMA 560)", "RRRRRR"),
    "ur5": ("articulated (UR5)", "RRRRRR"),
}
robots = {name: rd.models.load(name) for name in CLASSES}


def joint_types(model):
    """'P'/'R' per joint, in q order."""
    return "".join("P" if k == rd.PRISMATIC else "R" for k in model.kind)


for name, (label, expected) in CLASSES.items():
    print(f"{label:24s} {joint_types(robots[name])}")
    assert joint_types(robots[name]) == expected

# %%
# Sampling the joint space
# ------------------------
# Uniform samples within the joint limits; the UR5's ±2π limits are cut to ±π
# (the same positions, once).

rng = np.random.default_rng(0)
N = 3000


def sample(model):
    """(N, n) joint values uniform within the limits (revolute: at most ±π)."""
    lo, hi = model.q_min.copy(), model.q_max.copy()
    revolute = np.array([k == rd.REVOLUTE for k in model.kind])
    lo[revolute], hi[revolute] = np.maximum(lo, -np.pi)[revolute], np.minimum(hi, np.pi)[revolute]
    return rng.uniform(lo, hi, size=(N, model.n))


qs = {name: sample(model) for name, model in robots.items()}
tips = {name: rd.frame_pose(robots[name], qs[name])[:, :3, 3] for name in robots}  # (N, 3) m

# %%
# The classes' coordinates, asserted
# ----------------------------------
# Cartesian: ``(x, y, height + z − quill)``; cylindrical: ``(r cos θ, r sin θ, d1 + z)``;
# spherical: ``(d3 cos θ1 cos θ2, d3 sin θ1 cos θ2, h + d3 sin θ2)``; SCARA:
# ``(a1 c1 + a2 c12, a1 s1 + a2 s12, d1 − d3)`` (the models' docstrings give the
# constants; the offsets are read from q = 0 where they are not listed).

q, p = qs["cartesian_3p"], tips["cartesian_3p"]
offset = rd.frame_pose(robots["cartesian_3p"], np.zeros(3))[:3, 3]
assert np.allclose(p, offset + q, atol=1e-12)

q, p = qs["cylindrical"], tips["cylindrical"]
cyl = np.column_stack([q[:, 2] * np.cos(q[:, 0]), q[:, 2] * np.sin(q[:, 0]), 0.3 + q[:, 1]])
assert np.allclose(p, cyl, atol=1e-12)

q, p = qs["spherical"], tips["spherical"]
h = rd.frame_pose(robots["spherical"], [0.0, np.pi / 2, 0.3])[2, 3] - 0.3  # shoulder height
c2 = np.cos(q[:, 1])
sph = np.column_stack(
    [q[:, 2] * np.cos(q[:, 0]) * c2, q[:, 2] * np.sin(q[:, 0]) * c2, h + q[:, 2] * np.sin(q[:, 1])]
)
assert np.allclose(p, sph, atol=1e-12)

q, p = qs["scara"], tips["scara"]
a1, a2, d1 = 0.325, 0.275, 0.387
t12 = q[:, 0] + q[:, 1]
scara = np.column_stack(
    [
        a1 * np.cos(q[:, 0]) + a2 * np.cos(t12),
        a1 * np.sin(q[:, 0]) + a2 * np.sin(t12),
        d1 - q[:, 2],
    ]
)
assert np.allclose(p, scara, atol=1e-12)
print("tool positions of the four classes match their coordinates")

# %%
# The articulated arm: the PUMA's wrist centre (its tool, Paul's frames) stays
# within ``√((a2 + √(a3² + d4²))² + d3²)`` of the shoulder: the upper arm and the
# forearm stretched in line, plus the sideways shoulder offset d3.

shoulder = np.array([0.0, 0.0, 0.67183])  # m, d1 above the base
reach = np.linalg.norm(tips["puma560"] - shoulder, axis=1)
max_reach = np.hypot(0.4318 + np.hypot(0.0203, 0.4318), 0.15005)  # a2, a3, d4, d3 (m)
print(f"PUMA: farthest sample {reach.max():.3f} m from the shoulder, bound {max_reach:.3f} m")
assert reach.max() <= max_reach + 1e-12

# %%
# Their workspaces
# ----------------
# One scatter per class (colour: height). The Cartesian robot fills a box, the
# cylindrical one a thick cylindrical shell, the spherical one a thick spherical
# shell cut by the elevation limits, the SCARA an annulus swept vertically by
# the quill, the articulated arms an (almost) full sphere.

fig = plt.figure(figsize=(11, 7))
for k, (name, (label, types)) in enumerate(CLASSES.items()):
    ax = fig.add_subplot(2, 3, k + 1, projection="3d")
    p = tips[name]
    ax.scatter(p[:, 0], p[:, 1], p[:, 2], c=p[:, 2], s=1.5, cmap="viridis")
    ax.set_title(f"{label}\n{types}", fontsize=9)
    ax.set_xlabel("x (m)", fontsize=7)
    ax.set_ylabel("y (m)", fontsize=7)
    ax.set_zlabel("z (m)", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.set_box_aspect(np.ptp(p, axis=0) + 1e-3)
fig.tight_layout()
