"""
The 1-DOF arm exercise: direct, inverse and chained models
==========================================================

This tutorial follows lecture notes 001 (``shared/seeds/001_e7e25e19ec95f092.txt``), sections
"Modèle dynamique direct d'un axe de robot", "Modèle dynamique inverse d'un axe de
robot" and "Exercise – 1 dof arm": the Simulink direct and inverse dynamic models of
one robot axis with the parameter file ``SetParams1Arm.m``, done with robodyn.

The lecture's model of the axis is

.. math::

    J_T \\ddot\\theta = n \\Gamma_m - M_b g \\tfrac{l}{2} \\sin\\theta - M g l \\sin\\theta
    - k_{vis} \\dot\\theta

with ``J_T = n² Im + Iarm + M l²`` (the file's ``Itot`` is the direct-drive case
``n = 1``) and ``M_b = m`` the arm's mass. Every number below is asserted against this
closed form, written out in the script.
"""

# %%
# The parameter file
# ------------------
# ``SetParams1Arm.m`` gives the inertias, masses, length, gravity and the sine's
# amplitude and frequency. It gives no gear ratio and no friction: the built-in model
# ``one_dof_arm`` takes them as ``n`` (motor turns per joint turn) and ``k_vis``
# (N m s/rad, joint side), by default 1 and 0 (the file's model). We also build a
# geared arm (n = 3, k_vis = 0.02) to show where each enters.
import matplotlib.pyplot as plt
import numpy as np
from scipy.integrate import solve_ivp

import robodyn as rd
from robodyn.models.one_dof_arm import build
from robodyn.motion.trajectory import sinusoid

Im, Iarm, m, l, M, g = 10e-4, 150e-4, 1.0, 0.25, 1.0, 10.0  # noqa: E741 (the file's names)
Amp, freq = 5.0, 1.0
w = 2 * np.pi * freq
I_load = M * l * l
Itot = Im + Iarm + I_load
print(f"Itot = {Itot:.4f} kg m^2")
assert abs(Itot - 0.0785) < 1e-15  # 0.001 + 0.015 + 1 · 0.25²

arm = rd.models.load("one_dof_arm")  # SetParams1Arm.m: n = 1, k_vis = 0
geared = build(n=3.0, k_vis=0.02)  # the same arm behind a 3:1 gear, with viscous friction


def closed_form_torque(theta, thetad, thetadd, *, n=1.0, k_vis=0.0):
    """Γm (N m, motor side) of the lecture's equation for θ, θ̇, θ̈ arrays (rad, rad/s, rad/s²)."""
    J_T = n * n * Im + Iarm + M * l * l
    gravity = (m * g * l / 2 + M * g * l) * np.sin(theta)
    return (J_T * thetadd + gravity + k_vis * thetad) / n


def closed_form_accel(theta, thetad, gamma_m, *, n=1.0, k_vis=0.0):
    """θ̈ (rad/s²) of the lecture's equation for θ, θ̇ (rad, rad/s) and Γm (N m)."""
    J_T = n * n * Im + Iarm + M * l * l
    gravity = (m * g * l / 2 + M * g * l) * np.sin(theta)
    return (n * gamma_m - gravity - k_vis * thetad) / J_T


# %%
# The direct model: θ(t) = f_D(Γm)
# --------------------------------
# Driven by ``Γm = Amp sin ωt`` (a torque, N m), from rest hanging down. The
# "integrator blocks" of the diagram are ``simulate``'s integrator; the input block is a
# plain function of time. With ``input="motor"`` the joint gets ``n Γm``.
def gamma_in(t):
    """The Sine Wave block: Γm(t) (1,) in N m."""
    return [Amp * np.sin(w * t)]


direct = rd.simulate(arm, gamma_in, 2.0, [0.0], dt=0.01, input="motor", rtol=1e-12, atol=1e-12)
theta = direct.q[:, 0]
print(f"direct model: theta(1 s) = {theta[100]:.3f} rad, theta(2 s) = {theta[-1]:.3f} rad")


def reference_ode(n=1.0, k_vis=0.0):
    """θ(t) on direct.t from SciPy's solve_ivp of the lecture's equation written by hand."""
    rhs = lambda t, x: [x[1], closed_form_accel(x[0], x[1], Amp * np.sin(w * t), n=n, k_vis=k_vis)]  # noqa: E731
    sol = solve_ivp(
        rhs, (0, 2.0), [0.0, 0.0], t_eval=direct.t, rtol=1e-12, atol=1e-12, method="DOP853"
    )
    return sol.y[0]


err = np.abs(theta - reference_ode()).max()
print(f"robodyn vs solve_ivp of the closed form: {err:.1e} rad")
assert err < 1e-8, err
# θ̈ along the run obeys the closed form at every sample:
acc_err = np.abs(
    direct.qdd[:, 0] - closed_form_accel(theta, direct.qd[:, 0], Amp * np.sin(w * direct.t))
).max()
assert acc_err < 1e-9, acc_err

direct_g = rd.simulate(
    geared, gamma_in, 2.0, [0.0], dt=0.01, input="motor", rtol=1e-12, atol=1e-12
)
err_g = np.abs(direct_g.q[:, 0] - reference_ode(n=3.0, k_vis=0.02)).max()
print(f"geared arm (n = 3, k_vis = 0.02): vs solve_ivp {err_g:.1e} rad")
assert err_g < 1e-8, err_g

# %%
# 5 N m exceeds the arm's peak gravity torque (m l/2 + M l) g = 3.75 N m, so the
# direct-drive arm goes over the top and keeps turning; the geared arm (3 × 5 N m at the
# joint, but a heavier reflected rotor and friction) swings further.
fig, ax = plt.subplots()
ax.plot(direct.t, theta, label="n = 1, k_vis = 0 (file)")
ax.plot(direct_g.t, direct_g.q[:, 0], label="n = 3, k_vis = 0.02")
ax.set(xlabel="t (s)", ylabel="θ (rad)", title="Direct model driven by Γm = 5 sin 2πt N m")
ax.legend()

# %%
# The inverse model: Γm = f_I(θ_d, θ̇_d, θ̈_d), the a-priori torque
# -----------------------------------------------------------------
# Now ``Amp sin ωt`` is the desired angle (rad: the file converts nothing). The inverse
# model is algebraic: ``inverse_dynamics`` then ``motor_torques`` (divide by n).
traj = sinusoid([Amp], freq, 1.0, 1000)  # one period at 1 kHz, with θ̇_d, θ̈_d
gamma_m = rd.motor_torques(arm, rd.inverse_dynamics(arm, traj.q, traj.qd, traj.qdd))[:, 0]
closed = closed_form_torque(traj.q[:, 0], traj.qd[:, 0], traj.qdd[:, 0])
assert np.abs(gamma_m - closed).max() < 1e-9, np.abs(gamma_m - closed).max()

gamma_g = rd.motor_torques(geared, rd.inverse_dynamics(geared, traj.q, traj.qd, traj.qdd))[:, 0]
closed_g = closed_form_torque(traj.q[:, 0], traj.qd[:, 0], traj.qdd[:, 0], n=3.0, k_vis=0.02)
assert np.abs(gamma_g - closed_g).max() < 1e-9, np.abs(gamma_g - closed_g).max()

# %%
# The a-priori torque's peak and RMS, by ``torque_report`` (which prints the table a
# motor is chosen from) and by the closed form:
report = rd.torque_report(arm, traj)
print(report.table())
peak, rms = np.abs(closed).max(), np.sqrt(np.mean(closed**2))
print(f"closed form: peak {peak:.2f} N m, RMS {rms:.2f} N m")
assert abs(report.peak_motor_torque[0] - peak) < 1e-9
assert abs(report.rms_motor_torque[0] - rms) < 1e-9
report_g = rd.torque_report(geared, traj)
print(
    f"geared: peak {report_g.peak_motor_torque[0]:.2f} N m,",
    f"RMS {report_g.rms_motor_torque[0]:.2f} N m (motor side)",
)
assert abs(report_g.peak_motor_torque[0] - np.abs(closed_g).max()) < 1e-9

fig, ax = plt.subplots()
ax.plot(traj.t, gamma_m, label="n = 1 (file)")
ax.plot(traj.t, gamma_g, label="n = 3, k_vis = 0.02")
ax.axhline(rms, ls="--", c="C0", lw=0.8)
ax.set(xlabel="t (s)", ylabel="Γm (N m)", title="A-priori motor torque for θ_d = 5 sin 2πt rad")
ax.legend()


# %%
# The two chained: inverse model into direct model
# ------------------------------------------------
# The inverse model's Γm(t), fed open loop to the direct model from θ_d(0), θ̇_d(0),
# reproduces θ_d(t). (Open loop through the upright position, errors grow at up to
# √(3.75 / 0.0785) ≈ 7 1/s, so tight integrator tolerances are needed.)
def a_priori(t):
    """The inverse model as an input block: Γm (1,) in N m for θ_d at time t (s)."""
    th, thd, thdd = Amp * np.sin(w * t), Amp * w * np.cos(w * t), -Amp * w * w * np.sin(w * t)
    return rd.motor_torques(arm, rd.inverse_dynamics(arm, [th], [thd], [thdd]))


chained = rd.simulate(
    arm, a_priori, 1.0, [0.0], [Amp * w], dt=0.01, input="motor", rtol=1e-12, atol=1e-12
)
chain_err = np.abs(chained.q[:, 0] - Amp * np.sin(w * chained.t)).max()
print(f"chained: max |θ - θ_d| = {chain_err:.1e} rad over the period")
assert chain_err < 1e-7, chain_err
