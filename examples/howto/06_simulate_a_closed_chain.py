"""
Simulate a closed chain
=======================

You have a mechanism with a loop, such as a four-bar linkage or a five-bar, and you
want its passive joints, the torque its motor needs, and its motion under a
controller. This page follows lecture 003 (seeds/003_80d4b276985bdb53.txt), section
"Grübler's formular" (the mobility of the four-bar, DOF = 3 (4 − 1 − 4) + 4 = 1).
docs/closed_chains.md describes :mod:`robodyn.closed` in full: a closed chain is a
spanning-tree Model plus loop closures and a choice of actuated joints.
"""

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd
from robodyn import closed

# %%
# The mechanism and its mobility
# ------------------------------
#
# The built-in crank-rocker (steel bars; crank a, coupler b, rocker c, ground d) is
# a tree of three revolute joints (crank, coupler, rocker), cut at the
# coupler–rocker pin B and closed there by a planar loop. Only the crank is
# actuated. :func:`robodyn.closed_mobility` counts Grübler's formula and
# the true (instantaneous) mobility from the rank of the closure's Jacobian.

a, b, c, d = 0.10, 0.35, 0.30, 0.40  # m
fourbar = rd.models.load("fourbar", a=a, b=b, c=c, d=d)
print(fourbar, "state:", fourbar.joint_names)
mobility = closed.closed_mobility(fourbar)
print(f"Grübler: {mobility.grubler}, mobility: {mobility.mobility}")
assert mobility.grubler == 3 * (4 - 1 - 4) + 4 == 1  # the lecture's count
assert mobility.mobility == 1

five_bar = closed.closed_mobility(rd.models.load("five_bar"))
print(f"five-bar: Grübler {five_bar.grubler} (two motors), mobility {five_bar.mobility}")
assert five_bar.grubler == 3 * (5 - 1 - 5) + 5 == 2

# %%
# Assembly: the passive joints from the crank
# -------------------------------------------
#
# :func:`robodyn.closed.assemble` solves the passive joints (Newton's method) and
# their velocities and accelerations for given crank motion, here one turn per
# second, continued along the path so that the linkage stays in one assembly mode.

t = np.linspace(0.0, 1.0, 1001)
omega = 2 * np.pi  # rad/s
crank = (fourbar.q0[0] + omega * t)[:, None]
motion = closed.assemble(
    fourbar, crank, np.full_like(crank, omega), np.zeros_like(crank), continuation=True
)
q, qd, qdd = motion.q, motion.qd, motion.qdd  # full states (1001, 3)
print("closure residual:", np.abs(closed.closure_residual(fourbar, q)).max(), "m")

# %%
# Freudenstein's equation relates the crank angle θ2 and the rocker angle θ4 (both
# from the ground line) in closed form:
# K1 cos θ4 − K2 cos θ2 + K3 = cos(θ2 − θ4), K1 = d/a, K2 = d/c,
# K3 = (a² − b² + c² + d²) / (2 a c). The assembled states satisfy it:

theta2, theta4 = q[:, 0], q[:, 2]
K1, K2, K3 = d / a, d / c, (a**2 - b**2 + c**2 + d**2) / (2 * a * c)
freudenstein = K1 * np.cos(theta4) - K2 * np.cos(theta2) + K3 - np.cos(theta2 - theta4)
print(f"Freudenstein residual: {np.abs(freudenstein).max():.1e}")
assert np.abs(freudenstein).max() < 1e-10

# %%
# The crank torque
# ----------------
#
# :func:`robodyn.inverse_dynamics` on a closed chain returns the actuator torques,
# one per actuated joint. Its check is the power balance: without friction the
# motor's power Γ ω is the rate of change of the mechanism's energy T + U (the
# loop's internal forces do no work). The energies are the tree's, on full states.

tau = rd.inverse_dynamics(fourbar, q, qd, qdd)  # (1001, 1) N m
energy = rd.kinetic_energy(fourbar.tree, q, qd) + rd.potential_energy(fourbar.tree, q)
power = tau[:, 0] * omega
rate = np.gradient(energy, t)  # central differences, O(Δt²)
gap = np.abs(power - rate)[1:-1].max()
print(f"max |Γ ω − dE/dt| = {gap:.1e} W (peak power {np.abs(power).max():.2f} W)")
assert gap < 1e-4 * np.abs(power).max()

lam = closed.constraint_forces(fourbar, q, qd, qdd)  # (1001, 2): the pin force at B, N
fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
axes[0].plot(np.degrees(theta2), tau[:, 0])
axes[0].set(xlabel="crank angle [deg]", ylabel="Γ [N m]", title="Crank torque, 1 turn/s")
axes[1].plot(np.degrees(theta2), np.hypot(lam[:, 0], lam[:, 1]))
axes[1].set(xlabel="crank angle [deg]", ylabel="|λ| [N]", title="Pin force at B")
fig.tight_layout()

# %%
# The direct model gives the accelerations back from those torques:

back = rd.forward_dynamics(fourbar, q, qd, tau)
assert np.abs(back - qdd).max() < 1e-9 * np.abs(qdd).max()

# %%
# Simulation
# ----------
#
# :func:`robodyn.simulate` takes the closed chain as the plant. The loop is kept
# closed by the exact constraint (plus Baumgarte stabilisation of the drift), and
# the controller acts on the actuated joints (``joints=fourbar.actuated``). First
# the free linkage, released from the assembled start under gravity. The adaptive
# integrator keeps its energy and its closure:

free = rd.simulate(fourbar, None, 2.0, q[0], qd[0])
print(
    f"free motion: closure residual {np.abs(free.closure_residual).max():.1e} m,"
    f" relative energy drift {free.relative_energy_drift:.1e}"
)
assert np.abs(free.closure_residual).max() < 1e-6
assert abs(free.relative_energy_drift) < 1e-6


# %%
# Then a PD on the crank, tracking a sinusoid about the start angle:


def desired(time):
    """The crank's (q_d, qd_d, qdd_d), each (1,) rad, rad/s, rad/s²."""
    s, cs = np.sin(2.0 * time), np.cos(2.0 * time)
    return (
        np.array([fourbar.q0[0] + 0.5 * s]),
        np.array([cs]),  # 0.5 · 2 cos(2t)
        np.array([-2.0 * s]),
    )


pd = rd.control.PD(2.0, 0.2, desired, joints=fourbar.actuated)  # N m/rad, N m s/rad
run = rd.simulate(fourbar, pd, 2.0, q[0], np.zeros(3), method="rk4", dt=1e-3)
target = np.array([desired(time)[0][0] for time in run.t])
print(f"PD on the crank: max tracking error {np.abs(target - run.q[:, 0]).max():.3f} rad")
assert run.success and np.abs(closed.closure_residual(fourbar, run.q)).max() < 1e-6

fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(run.t, target, "k--", label="desired crank angle")
ax.plot(run.t, run.q[:, 0], label="crank")
ax.plot(run.t, run.q[:, 2], label="rocker (passive)")
ax.set(xlabel="t [s]", ylabel="angle [rad]", title="Four-bar under PD control")
ax.legend(fontsize=8)
fig.tight_layout()
