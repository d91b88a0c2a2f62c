"""
Identifying a robot's dynamic parameters from noisy data, end to end
====================================================================

This tutorial follows lecture notes 004 (``/work/shared/seeds/004_8c898561bef8373a.txt``),
section "Parameter Identification": the equations of motion
``τ = D(q) q̈ + C(q, q̇) q̇ + g(q)`` (section "Rewriting the Lagrange Equation") are
*linear* in the inertial parameters, ``τ = Y(q, q̇, q̈) π``, so π can be estimated by
least squares from measured motions and torques.

The whole path on the PUMA 560 (:mod:`robodyn.identification`):

1. the **base parameters** — the combinations of π that the torques can see;
2. an **excitation trajectory** (a Fourier series within the joint limits, optimised
   for the condition number of the regressor);
3. simulated **measurements**: the true model's inverse dynamics along the
   trajectory, plus encoder noise on q and current noise on τ;
4. **filtering**: zero-phase low-pass of q, then q̇ and q̈ by central differences;
5. **estimation** by weighted least squares, compared with the true base parameters,
   and the identified model's **torque prediction** on a fresh trajectory.
"""

import warnings

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd
from robodyn import identification as ident

# %%
# 1. The base parameters
# ----------------------
# π has 14 entries per joint (m, m·c, the inertia about the body-frame origin,
# then armature and viscous/Coulomb friction); many do not enter any torque, others
# only in fixed combinations. A pivoted QR of the regressor on random states finds
# the r identifiable combinations β = B π.

puma = rd.models.load("puma560")
base = ident.base_parameters(puma)
p = ident.parameter_count(puma)
beta_true = base.from_standard(ident.parameters(puma))  # (r,) the truth
print(f"{p} standard parameters, {base.count} base parameters; e.g.")
for name, grouping in list(zip(base.names, base.groupings, strict=True))[:4]:
    print(f"  {name:5s} = {grouping}")

# the regressor reproduces the inverse dynamics: τ = Y π (no springs on the PUMA)
rng = np.random.default_rng(0)
q_r, qd_r, qdd_r = rng.uniform(-1, 1, (3, 6))
Y = ident.regressor(puma, q_r, qd_r, qdd_r)
assert np.allclose(Y @ ident.parameters(puma), rd.inverse_dynamics(puma, q_r, qd_r, qdd_r))

# %%
# 2. An excitation trajectory
# ---------------------------
# Three harmonics of f = 0.1 Hz per joint, within the joint limits, ``|q̇| ≤ 1`` rad/s
# and ``|q̈| ≤ 3`` rad/s², sampled at 100 Hz for one period (10 s). A few optimiser
# iterations bring cond(W) of the scaled base regressor down.

exc = ident.excitation_trajectory(
    puma, acceleration_limit=3.0, velocity_limit=1.0, harmonics=3, iterations=15
)
traj = exc.trajectory
print(
    f"cond(W): {exc.initial_condition_number:.1f} (random start) -> "
    f"{exc.condition_number:.1f} after {exc.iterations} iterations; {len(traj.t)} samples"
)
assert exc.condition_number < exc.initial_condition_number
assert np.all(np.abs(traj.qd) <= 1.0 + 1e-9) and np.all(np.abs(traj.qdd) <= 3.0 + 1e-9)

# %%
# With exact data least squares returns the true base parameters (to round-off):
# the check that the whole chain is consistent before any noise is added.

tau_true = rd.inverse_dynamics(puma, traj.q, traj.qd, traj.qdd)
exact = ident.identify(puma, traj.q, traj.qd, traj.qdd, tau_true)
rel = np.max(np.abs(exact.values - beta_true)) / np.max(np.abs(beta_true))
print(f"noise-free: max |β̂ − β| / max |β| = {rel:.1e}")
assert rel < 1e-9

# %%
# 3. Simulated measurements
# -------------------------
# Encoder noise of 0.2 mrad on every q, and current noise of 2 % of each joint's
# RMS torque on τ (Gaussian, white).

q_noise = 2e-4  # rad
tau_noise = 0.02 * np.sqrt(np.mean(tau_true**2, axis=0))  # (6,) N·m
q_meas = traj.q + rng.normal(0.0, q_noise, traj.q.shape)
tau_meas = tau_true + rng.normal(0.0, 1.0, tau_true.shape) * tau_noise
print("torque noise σ per joint (N·m):", np.round(tau_noise, 4))

# %%
# 4. Filtering
# ------------
# q is low-passed at 1.5 Hz (5 × the top harmonic, 0.3 Hz) with a zero-phase
# Butterworth filter, then differentiated twice. The torques are left unfiltered:
# white noise on τ averages out in least squares, while a low-pass would smear
# the jumps of the Coulomb friction torque at each velocity reversal (shown below).
# The first and last 5 % of the samples (filter edge effects) are dropped.

meas = ident.filter_measurements(traj.t, q_meas, tau_meas, cutoff_hz=1.5)
keep = slice(len(traj.t) // 20, -len(traj.t) // 20)
qdd_err = np.sqrt(np.mean((meas.qdd[keep] - traj.qdd[keep]) ** 2))
dt = traj.t[1] - traj.t[0]
qdd_raw = np.gradient(np.gradient(q_meas, dt, axis=0), dt, axis=0)  # no filter
raw_err = np.sqrt(np.mean((qdd_raw[keep] - traj.qdd[keep]) ** 2))
print(f"RMS error of q̈: {qdd_err:.4f} rad/s² filtered, {raw_err:.3f} rad/s² unfiltered")
assert qdd_err < 0.1 < raw_err

# %%
# 5. Estimation and the comparison with the truth
# -----------------------------------------------
# Weighted least squares (``weights="joint"``: one noise level per joint, estimated
# from the residuals). The error of each base parameter is compared with its
# estimated standard deviation: with an unbiased estimate the ratios z are about
# N(0, 1). We assert every ``|z| < 4`` and, for the parameters identified to better than
# 1 % relative standard deviation, a relative error below 5 %.

est = ident.identify(
    puma, meas.q[keep], meas.qd[keep], meas.qdd[keep], meas.tau[keep], weights="joint"
)
z = (est.values - beta_true) / est.std
print(f"cond(W) = {est.condition_number:.1f}; B(q) positive definite: {est.positive_definite}")
print(f"RMS of z = {np.sqrt(np.mean(z**2)):.2f}, max |z| = {np.abs(z).max():.2f}")
print(f"{'name':6s} {'true':>10s} {'estimated':>10s} {'std':>9s} {'z':>6s}")
for i in np.argsort(-np.abs(beta_true))[:12]:  # the twelve largest
    print(
        f"{base.names[i]:6s} {beta_true[i]:10.4f} {est.values[i]:10.4f} "
        f"{est.std[i]:9.2e} {z[i]:+6.2f}"
    )
assert np.all(np.abs(z) < 4.0)
well = est.relative_std < 0.01
rel_err = np.abs(est.values[well] - beta_true[well]) / np.abs(beta_true[well])
print(f"{well.sum()} parameters with relative std < 1 %: max relative error {rel_err.max():.2%}")
assert rel_err.max() < 0.05
assert est.positive_definite

# %%
# Why not filter τ as well? Low-passing the torques (``tau_cutoff_hz``) smooths the
# Coulomb jumps, which the regressor (with sign(q̇)) keeps sharp: the friction
# parameters come out biased by many standard deviations.

with warnings.catch_warnings():
    warnings.simplefilter("ignore", ident.IdentificationWarning)
    smeared = ident.filter_measurements(traj.t, q_meas, tau_meas, cutoff_hz=1.5, tau_cutoff_hz=1.5)
    biased = ident.identify(
        puma,
        smeared.q[keep],
        smeared.qd[keep],
        smeared.qdd[keep],
        smeared.tau[keep],
        weights="joint",
    )
z_biased = (biased.values - beta_true) / biased.std
worst = int(np.argmax(np.abs(z_biased)))
print(f"τ filtered too: max |z| = {np.abs(z_biased).max():.1f} ({base.names[worst]})")
assert np.abs(z_biased).max() > 10.0

# %%
# Torque prediction on a fresh trajectory
# ---------------------------------------
# The identified model predicts the torques of a motion it was not fitted on (a
# random Fourier trajectory, ``iterations=0``) to within a fraction of the
# measurement noise.

check = ident.excitation_trajectory(
    puma, acceleration_limit=3.0, velocity_limit=1.0, harmonics=3, iterations=0, seed=7
).trajectory
tau_check = rd.inverse_dynamics(puma, check.q, check.qd, check.qdd)
tau_pred = est.predict(check.q, check.qd, check.qdd)
rms_pred = np.sqrt(np.mean((tau_pred - tau_check) ** 2, axis=0))
print("prediction RMS error / noise σ per joint:", np.round(rms_pred / tau_noise, 3))
assert np.all(rms_pred < 0.5 * tau_noise)

fig, axes = plt.subplots(3, 2, figsize=(9, 7), sharex=True)
for j, ax in enumerate(axes.T.ravel()):
    ax.plot(check.t, tau_check[:, j], "k", lw=2, label="true model")
    ax.plot(check.t, tau_pred[:, j], "C1--", lw=1.2, label="identified model")
    ax.set_ylabel(f"τ{j + 1} (N·m)")
    ax.grid(True)
axes[0, 0].legend(fontsize=8)
axes[-1, 0].set_xlabel("t (s)")
axes[-1, 1].set_xlabel("t (s)")
fig.suptitle("PUMA 560: torques predicted by the identified base parameters")
fig.tight_layout()

fig, ax = plt.subplots(figsize=(9, 3))
ax.bar(np.arange(base.count), z, color=np.where(np.abs(z) < 2, "C0", "C3"))
ax.axhline(2, color="k", ls=":", lw=1)
ax.axhline(-2, color="k", ls=":", lw=1)
ax.set_xticks(np.arange(base.count), base.names, rotation=90, fontsize=6)
ax.set_ylabel("(β̂ − β) / std")
ax.set_title("Estimation error of each base parameter in standard deviations")
fig.tight_layout()
