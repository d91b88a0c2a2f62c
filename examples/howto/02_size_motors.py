"""
Size motors along a trajectory
==============================

You have a robot and a motion it must make, and you want the torques each motor
needs and a motor and gearbox per joint that can deliver them. This page follows
lecture 001 (seeds/001_e7e25e19ec95f092.txt), section "Modèle dynamique inverse
d'un axe de robot": the *couple a priori* Γ_m = f_I(θ_d, θ̇_d, θ̈_d) of a desired
trajectory and its Γmax and Γrms per motor. docs/sizing.md has the conventions in
full (load torque, efficiency, the torque–speed envelope, the catalog schema).
"""

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd
from robodyn import sizing

puma = rd.models.load("puma560")

# %%
# A trajectory and its torque report
# ----------------------------------
#
# A minimum-jerk move of every joint in 1 s, sampled at 500 Hz, with a 1 kg load at
# the tool. :func:`robodyn.torque_report` applies the inverse dynamic model with the
# robot's gear ratios, rotor inertias and friction and summarises each joint.

goal = np.array([1.0, -0.5, 0.6, 0.5, 0.5, 1.0])
move = rd.trajectory.minimum_jerk(np.zeros(6), goal, 1.0, 500)
report = rd.torque_report(puma, move, payload=1.0)
print(report.table())

# %%
# The lecture's two figures per motor are Γmax = max \|Γ_m\| and Γrms =
# sqrt(mean Γ_m²) over the samples, with Γ_m = Γ / N on the motor side:

motor = report.tau / puma.gear_ratio
assert np.allclose(report.motor_tau, motor, rtol=1e-13, atol=0)
assert np.allclose(report.peak_motor_torque, np.abs(motor).max(axis=0), rtol=1e-13)
assert np.allclose(report.rms_motor_torque, np.sqrt((motor**2).mean(axis=0)), rtol=1e-13)
print("Γm max", report.peak_motor_torque.round(4), "N m")
print("Γm rms", report.rms_motor_torque.round(4), "N m")

# %%
# The report also splits Γ into its terms (inertial, Coriolis, gravity, friction,
# ...), which add up to Γ:

fig, ax = plt.subplots(figsize=(7, 3.5))
for name, term in report.terms.items():
    ax.plot(report.t, term[:, 1], label=name)
ax.plot(report.t, report.tau[:, 1], "k--", label="Γ (sum)")
ax.set(xlabel="t [s]", ylabel="joint 2 torque [N m]", title="Torque terms, joint 2")
ax.legend(fontsize=8)
fig.tight_layout()
total = sum(report.terms.values())
assert np.allclose(total, report.tau, rtol=1e-12, atol=1e-9)

# %%
# Check drives you picked
# -----------------------
#
# :func:`robodyn.sizing.check` rebuilds the model with each drive's rotor and
# gearbox inertia, recomputes the torques and checks the motor (RMS, peak, speed,
# torque–speed envelope) and the gearbox (rated and peak output torque, input
# speed). Here the 0.5 g ellipse of docs/sizing.md, with drives taken from the
# bundled catalog (maxon, Ametek Pittman, Beckhoff; each entry cites its datasheet).

ellipse = rd.cartesian.ellipse(puma, peak_acceleration=0.5 * 9.80665)
catalog = sizing.bundled_catalog()
motors = {m.name: m for m in catalog.motors}
gearboxes = {g.name: g for g in catalog.gearboxes}
big = sizing.Drive(motors["maxon 353297 48 V"], gearboxes["Beckhoff AG2400-TP050 MA 2-stage"], 66)
small = sizing.Drive(
    motors["maxon EC 45 flat 70 W 24 V"], gearboxes["Beckhoff AG3210-NP005 1-stage"], 10
)
verdict = sizing.check(puma, ellipse, [big, big, big, small, small, small], payload=1.0)
print(verdict.table())
print("passes:", verdict.success)
for row in verdict.rows():
    if not row["passed"]:
        print(row["joint"], "fails:", row["reason"])

# %%
# The motor torque of a drive follows docs/sizing.md's formula: the rotor and the
# gearbox input are accelerated directly, the load torque
# Γ_out = Γ − N² (I_m + I_g) q̈ passes the gear with efficiency η
# (Γ_m = (I_m + I_g) N q̈ + Γ_out / (N η) while the motor drives the load,
# Γ_out η / N when the load drives back). Checked for joint 1:

j = 0
N = 66.0  # |N|: the motor-side figures are in the joint's sense of rotation
inertia = big.motor.rotor_inertia + big.gearbox.input_inertia
eta = big.gearbox.efficiency
qd, qdd = verdict.report.qd[:, j], verdict.report.qdd[:, j]
out = verdict.report.tau[:, j] - N**2 * inertia * qdd
gear = np.where(out * qd >= 0, out / (N * eta), out * eta / N)
closed_form = inertia * N * qdd + gear
gap = np.abs(verdict.motor_tau[:, j] - closed_form).max()
print(f"joint 1 motor torque vs closed form: {gap:.1e} N m")
assert gap < 1e-10 * np.abs(closed_form).max()

# %%
# Operating points against the torque–speed envelope of joint 1's motor:

fig, ax = plt.subplots(figsize=(5, 3.5))
ax.plot(np.abs(verdict.motor_speed[:, j]), np.abs(verdict.motor_tau[:, j]), ".", ms=2)
m = big.motor
speed = np.linspace(0, m.max_speed, 50)
ceiling = np.where(
    speed <= m.rated_speed,
    m.peak_torque,
    m.peak_torque * (m.max_speed - speed) / (m.max_speed - m.rated_speed),
)
if np.isfinite(m.no_load_speed):
    ceiling = np.minimum(ceiling, m.peak_torque * (1 - speed / m.no_load_speed))
ax.plot(speed, ceiling, "r", label="peak envelope")
ax.axhline(m.continuous_torque, color="g", ls="--", label="continuous")
ax.set(xlabel="|ω_m| [rad/s]", ylabel="|Γ_m| [N m]", title=m.name)
ax.legend(fontsize=8)
fig.tight_layout()

# %%
# Let robodyn choose
# ------------------
#
# :func:`robodyn.sizing.select` checks every (motor, gearbox, ratio) of the catalog
# per joint and keeps the lightest passing one (``criterion="mass"``; also
# ``"inertia"``, ``"cost"``), then re-checks with the chosen drives in the model.

choice = sizing.select(puma, ellipse, catalog, payload=1.0)
print(choice.table())
print("every joint has a drive:", choice.success)
assert choice.check.success == choice.success

# %%
# A small sweep (serial, no Dask)
# -------------------------------
#
# :func:`robodyn.sizing.sweep <robodyn.sweep>` runs one torque report per case of a
# grid — here two payloads × two ellipse accelerations — into one table (a case that
# cannot be done is a row with its ``reason``, never an exception).
# ``scheduler="local"`` would spread the same cases over Dask workers with the same
# table.

table = sizing.sweep(
    {"robot": "puma560", "payload": [0.0, 1.0], "accel": [5 * 9.80665, 15 * 9.80665]}
)
for row in table.rows():
    print(
        f"payload {row['payload_kg']} kg, {row['accel_m_s2'] / 9.80665:.0f} g:"
        f" peak Γ joint2 {row['peak_torque_joint2']:.1f} N m, feasible {row['feasible']}"
    )
peaks = table.column("peak_torque_joint2")
assert peaks[3] > peaks[1] and peaks[3] > peaks[2]  # more load and more g: more torque
