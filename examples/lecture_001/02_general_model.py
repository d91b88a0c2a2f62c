"""
The general model Γ = B q̈ + G + C q̇ + F + K, term by term
============================================================

This tutorial follows lecture notes 001 (``shared/seeds/001_e7e25e19ec95f092.txt``), section
"Dynamics of robot manipulators / Organisation of the lecture, Part 3 –
Implementation": "the general expression of each dynamic model may be given by
Γ = B(q) q̈ + G(q) + C(q, q̇) + F(q, q̇) + K(q, q̇)". On the PUMA 560 (built-in
``puma560``: Corke's parameters, with motor inertia, gear ratios and friction), each
term is computed by its own robodyn function along a trajectory, plotted, and their sum
is asserted equal to the recursive inverse dynamics.
"""

# %%
# The arm and a trajectory
# ------------------------
# A minimum-jerk move of all six joints in 1 s. The PUMA 560 has no joint springs, so
# we give it a weak one (5 N m/rad about the zero pose, on every joint) to make the K
# term visible: ``Model.replace`` returns a modified copy, here with new actuators
# (``dataclasses.replace`` of each ``rd.Actuator``).
import dataclasses

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd
from robodyn.motion.trajectory import minimum_jerk

puma = rd.models.load("puma560")
puma = puma.replace(actuators=tuple(dataclasses.replace(a, stiffness=5.0) for a in puma.actuators))
start = np.zeros(6)
goal = np.array([1.0, 0.6, -0.8, 1.2, -0.9, 1.5])  # rad, within the joint limits
traj = minimum_jerk(start, goal, 1.0, 200)  # 1 s at 200 Hz
q, qd, qdd = traj.q, traj.qd, traj.qdd  # (N, 6) each

# %%
# Each term by its own function
# -----------------------------
# * B(q) q̈: the inertia matrix (composite rigid body algorithm), rotor inertia N² I_m
#   included (``actuators=True``, the default);
# * G(q): gravity alone;
# * C(q, q̇) q̇: the Christoffel-symbol Coriolis/centrifugal matrix times q̇;
# * F(q̇) = F_v q̇ + F_s sgn(q̇): viscous and Coulomb friction, joint side;
# * K(q) = k (q − q_rest): the springs.
B = rd.mass_matrix(puma, q)  # (N, 6, 6) kg m²
inertial = np.einsum("tij,tj->ti", B, qdd)
gravity = rd.gravity_torque(puma, q)
coriolis = np.einsum("tij,tj->ti", rd.coriolis_matrix(puma, q, qd), qd)
friction = puma.viscous * qd + rd.control.coulomb_torque(puma, qd)
spring = puma.stiffness * (q - puma.rest)
total = inertial + gravity + coriolis + friction + spring

tau = rd.inverse_dynamics(puma, q, qd, qdd)  # the recursive Newton-Euler algorithm
scale = np.abs(tau).max()
err = np.abs(total - tau).max()
print(f"max |sum of terms - inverse_dynamics| = {err:.1e} N m (torques up to {scale:.1f} N m)")
assert err < 1e-9 * scale, err

# %%
# The terms of the torque report are the same split (``TorqueReport.terms``):
report = rd.torque_report(puma, traj)
mine = {"inertial": inertial, "gravity": gravity, "coriolis": coriolis,
        "friction": friction, "spring": spring}  # fmt: skip
for name, value in mine.items():
    d = np.abs(report.terms[name] - value).max()
    print(f"{name:9s} peak {np.abs(value).max():8.3f} N m   vs report {d:.1e}")
    assert d < 1e-9 * scale, (name, d)

# %%
# The lecture also writes the nonlinear part as one vector: ``nonlinear_effects``
# is C q̇ + G + F + K, so Γ = B q̈ + nonlinear_effects.
nle = rd.nonlinear_effects(puma, q, qd)
assert np.abs(inertial + nle - tau).max() < 1e-9 * scale

# %%
# Plotted, for the shoulder and the elbow (joints 2 and 3), which carry the arm:
fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharex=True)
for ax, j in zip(axes, (1, 2), strict=True):
    for name, value in mine.items():
        ax.plot(traj.t, value[:, j], label=name)
    ax.plot(traj.t, tau[:, j], "k--", label="Γ (inverse_dynamics)")
    ax.set(xlabel="t (s)", ylabel="N m", title=f"PUMA 560 joint {j + 1}")
axes[0].legend(fontsize=8)
fig.tight_layout()

# %%
# Gravity dominates the shoulder; the inertial term (largely the reflected rotor
# inertia N² I_m: the PUMA's gear ratios are 53 to 108) shapes the start and stop; the
# velocity-dependent Coriolis/centrifugal term is small at these speeds; Coulomb
# friction jumps where a joint starts to move.
