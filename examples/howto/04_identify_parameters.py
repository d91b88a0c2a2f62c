"""
Identify a robot's dynamic parameters
=====================================

You have a robot whose geometry you trust but whose masses, inertias and friction you
do not, plus measured joint positions and torques, and you want the parameters that
reproduce the torques. This page follows lecture 004 (seeds/004_8c898561bef8373a.txt),
section "Parameter Identification". It is the short recipe; the lecture 004 tutorial
works through the same steps at length. The model is linear in the parameters,
Γ = Y(q, q̇, q̈) π, so least squares estimate them, but only the *base parameters*
(the combinations that actually affect the torques) can be identified.

The "measurements" here are simulated: the two-link planar arm of lecture 003 with
friction, the torques of its inverse model plus noise.
"""

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd

ident = rd.identification

arm = rd.models.load("planar_2r")  # the vertical-plane 2R of lecture 003
truth = arm.replace(
    actuators=(
        rd.Actuator(viscous=0.3, coulomb_pos=0.5),
        rd.Actuator(viscous=0.2, coulomb_pos=0.3),
    )
)

# %%
# 1. The base parameters
# ----------------------
#
# From 2 × 14 standard parameters (10 per body, 4 per actuator), 13 combinations
# affect the torques. Each is named after the standard parameter it is built on
# and printed with its grouping (the coefficients in SI units: 0.25 = l1² in m²).

base = ident.base_parameters(truth)
for name, grouping in zip(base.names, base.groupings, strict=True):
    print(f"{name:6s} = {grouping}")
assert base.count == 13

# %%
# 2. An exciting trajectory
# -------------------------
#
# A finite Fourier series per joint, within position, velocity and acceleration
# limits, optimised for the condition number of the stacked regressor.

excitation = ident.excitation_trajectory(
    truth,
    acceleration_limit=20.0,  # rad/s²
    velocity_limit=4.0,  # rad/s
    q_min=[-2.0, -2.0],
    q_max=[2.0, 2.0],
    frequency=0.2,  # Hz: a 5 s period
    harmonics=3,
    rate=200.0,
    iterations=30,
)
motion = excitation.trajectory
print(
    f"cond(W): {excitation.initial_condition_number:.1f} at the start,"
    f" {excitation.condition_number:.1f} optimised; {len(motion.t)} samples"
)

# %%
# 3. The measurements: noisy positions and torques, filtered
# ----------------------------------------------------------
#
# Encoders give q, not q̇ and q̈: :func:`robodyn.identification.filter_measurements`
# low-passes q (zero-phase Butterworth) and differentiates it. The torques get
# 0.05 N m of noise.

rng = np.random.default_rng(0)
tau_true = rd.inverse_dynamics(truth, motion.q, motion.qd, motion.qdd)
q_measured = motion.q + rng.normal(0.0, 1e-4, motion.q.shape)  # rad
tau_measured = tau_true + rng.normal(0.0, 0.05, tau_true.shape)  # N m
data = ident.filter_measurements(motion.t, q_measured, tau_measured, cutoff_hz=3.0)

# %%
# 4. Identify
# -----------
#
# The model given to :func:`robodyn.identification.identify` provides the
# kinematics and gravity only; its inertial and friction values are not used.
# Weighted least squares with one noise level per joint (``weights="joint"``).
# Samples at the ends are dropped, where the filter has no data on one side.

keep = slice(20, -20)
result = ident.identify(
    arm, data.q[keep], data.qd[keep], data.qdd[keep], data.tau[keep], weights="joint"
)
beta_true = base.from_standard(ident.parameters(truth))  # β = B π
print(f"{'parameter':8s} {'true':>9s} {'identified':>11s} {'std':>8s}")
for name, b, v, s in zip(base.names, beta_true, result.values, result.std, strict=True):
    print(f"{name:8s} {b:9.4f} {v:11.4f} {s:8.4f}")
print("B(q) positive definite on the data:", result.positive_definite)

# %%
# On exact, noise-free data the estimate is the true β = B π to rounding, a check of
# the regressor and the base-parameter algebra (Γ = Y π = Y_b β exactly):

exact = ident.identify(arm, motion.q, motion.qd, motion.qdd, tau_true)
gap = np.abs(exact.values - beta_true).max()
print(f"noise-free data: max |β̂ − β| = {gap:.1e}")
assert gap < 1e-8 * np.abs(beta_true).max()

# %%
# With noise, each estimate is within a few of its own standard deviations (5σ, or
# a 3 % relative band for the well-excited parameters):

error = np.abs(result.values - beta_true)
assert np.all((error < 5 * result.std) | (error < 0.03 * np.abs(beta_true))), error

# %%
# 5. Validate on another motion
# -----------------------------
#
# The identified model should predict torques it was not fitted to:
# ``result.predict`` evaluates Y_b β̂ (the base regressor times the estimate). To get
# a *Model* back, ``identify(..., physical=True)`` finds a physically consistent
# standard-parameter vector π and :func:`robodyn.identification.with_parameters`
# turns it into one.

check = rd.trajectory.sinusoid([0.8, 1.2], 0.4, 3.0, 200.0, offset=[0.3, -0.5])
predicted = result.predict(check.q, check.qd, check.qdd)
actual = rd.inverse_dynamics(truth, check.q, check.qd, check.qdd)
rms = np.sqrt(((predicted - actual) ** 2).mean(axis=0))
print("validation RMS error per joint:", rms.round(4), "N m")
assert np.all(rms < 0.1 * np.sqrt((actual**2).mean(axis=0)))

fig, ax = plt.subplots(figsize=(7, 3.5))
ax.plot(check.t, actual[:, 0], label="true Γ_1")
ax.plot(check.t, predicted[:, 0], "--", label="identified model")
ax.set(xlabel="t [s]", ylabel="Γ_1 [N m]", title="Validation on a new motion")
ax.legend()
fig.tight_layout()
