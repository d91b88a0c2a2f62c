"""
Simulate a controller
=====================

You have a robot model and a motion, and you want to see how well a controller
tracks it when the direct dynamic model is the plant. This page follows lecture 001
(seeds/001_e7e25e19ec95f092.txt), section "Dynamic Model implementation": "simplification
introduces errors which have to be compensated with an on-line regulator" — here a
plain PD, a gravity-compensated PD and computed-torque control on the PUMA 560, the
plant being :func:`robodyn.simulate` of the full model (rotor inertia and friction
included).
"""

import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd

control = rd.control
puma = rd.models.load("puma560")

# %%
# The desired motion and the controllers
# --------------------------------------
#
# A minimum-jerk move of every joint in 1 s, sampled at 1 kHz, held for 0.5 s
# after. :class:`robodyn.control.Reference <robodyn.simulation.control.Reference>`
# interpolates it (quintic Hermite between the samples) for the controller.

q_start = np.zeros(puma.n)
goal = np.array([0.8, -0.4, 0.5, 0.6, -0.5, 0.7])
move = rd.trajectory.minimum_jerk(q_start, goal, 1.0, 1000)
reference = control.Reference(move)

# The plant's Coulomb friction F_s sgn(q̇) is regularised for the integrator within
# |q̇| < v_eps (rad/s); the computed-torque controller is given the same law through
# a dynamics provider, so that its model is exactly the plant.
v_eps = 0.01
exact = control.ModelDynamics(puma, v_eps=v_eps)
kp, kd = 400.0, 40.0  # 1/s², 1/s for computed torque: ë + K_d ė + K_p e = 0
controllers = {
    "PD": control.PD(300.0, 30.0, reference),  # N m/rad, N m s/rad
    "gravity-compensated PD": control.GravityCompensatedPD(puma, 300.0, 30.0, reference),
    "computed torque": control.ComputedTorque(exact, kp, kd, reference),
}

# %%
# The fixed-step compiled path
# ----------------------------
#
# With ``method="rk4"`` (or ``"semi_implicit_euler"``), a Model as the plant and a
# built-in controller whose model, if any, is a Model, the whole loop — controller,
# direct model, integrator — is one compiled kernel (compiled once, then cached on
# disk): the two PDs here. The computed-torque controller's provider (with its
# friction law) takes the general NumPy path at the same fixed step, with the same
# results to round-off (``simulate``'s docstring lists what compiles). The first
# sample of each run is the start state; ``result.q`` is (samples, n).

runs = {
    name: rd.simulate(puma, ctl, 1.5, q_start, method="rk4", dt=1e-3, v_eps=v_eps)
    for name, ctl in controllers.items()
}


def tracking_error(result):
    """The joint error q_d(t) − q(t), (samples, n) rad, at the result's times."""
    desired = np.array([reference(t)[0] for t in result.t])
    return desired - result.q


fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
for name, result in runs.items():
    assert result.success, result.reason
    error = tracking_error(result)
    print(f"{name:24s} max |e| = {np.abs(error).max():.2e} rad")
    axes[0].semilogy(result.t, np.abs(error).max(axis=1) + 1e-16, label=name)
axes[0].set(xlabel="t [s]", ylabel="max |q_d − q| [rad]", title="Tracking error")
axes[0].legend(fontsize=8)

# %%
# The plain PD lags behind and, holding at the goal, keeps a steady error where its
# spring K_p e balances gravity; the compensated PD has no such offset (its error
# is still decaying at 1.5 s, the gains being soft for the PUMA's inertia); computed
# torque with the exact model makes the error equation linear and decoupled,
# ë + K_d ė + K_p e = 0, so starting on the trajectory the error would stay zero;
# what is left is the controller's sample-and-hold (its torque is computed once per
# 1 ms step and held), an error of first order in the step: a 4× shorter step
# gives a 4× smaller error.

pd_final = np.abs(tracking_error(runs["PD"])[-1]).max()
gpd_final = np.abs(tracking_error(runs["gravity-compensated PD"])[-1]).max()
ct_error = np.abs(tracking_error(runs["computed torque"])).max()
print(f"error at 1.5 s: PD {pd_final:.2e} rad, gravity-compensated PD {gpd_final:.2e} rad")
assert gpd_final < 0.5 * pd_final, (gpd_final, pd_final)
assert ct_error < 1e-2 * pd_final, (ct_error, pd_final)
finer = rd.simulate(
    puma, controllers["computed torque"], 1.5, q_start, method="rk4", dt=2.5e-4, v_eps=v_eps
)
ratio = ct_error / np.abs(tracking_error(finer)).max()
print(f"computed torque: error at dt = 1 ms / at dt = 0.25 ms = {ratio:.2f} (first order: 4)")
assert 3.0 < ratio < 5.0, ratio

# %%
# Given the Model itself, ``ComputedTorque(puma, ...)`` compensates friction with
# the exact sgn(q̇), which differs from the plant's regularised law where q̇ is
# small — at the start and at the goal — and the error grows there:

plain = control.ComputedTorque(puma, kp, kd, reference)
mismatch = rd.simulate(puma, plain, 1.5, q_start, method="rk4", dt=1e-3, v_eps=v_eps)
print(
    f"computed torque, sgn(q̇) in the controller: {np.abs(tracking_error(mismatch)).max():.1e} rad"
)

# %%
# The torques each controller asked for (joint 2, the shoulder carrying the arm):

for name, result in runs.items():
    axes[1].plot(result.t, result.tau[:, 1], label=name)
axes[1].set(xlabel="t [s]", ylabel="Γ_2 [N m]", title="Joint 2 torque")
fig.tight_layout()

# %%
# The adaptive integrator
# -----------------------
#
# The default ``method="DOP853"`` (SciPy's adaptive Runge-Kutta, ``rtol`` and
# ``atol`` 1e-9) calls the controller from Python at every stage: slower, but it
# takes any controller, a plain function ``τ(t)`` or ``τ(t, q, q̇)`` included, and
# controls its own error. On the gravity-compensated PD it agrees with the
# compiled RK4 at 1 kHz to well below the tracking error itself:

adaptive = rd.simulate(puma, controllers["gravity-compensated PD"], 1.5, q_start, v_eps=v_eps)
fixed = runs["gravity-compensated PD"]
gap = np.abs(adaptive.q - fixed.q).max()
print(f"DOP853 vs compiled RK4: {gap:.1e} rad over {len(fixed.t)} samples")
print("right-hand-side evaluations:", adaptive.evaluations, "(adaptive)")
assert gap < 1e-2 * np.abs(tracking_error(fixed)).max()

# %%
# Many rollouts at once
# ---------------------
#
# ``q0`` of shape (N, n) runs N rollouts in the same compiled loop, in parallel
# threads. Here eight start states perturbed around the start, on the rigid-body
# model (``actuators=False`` for the plant and the controller, so that the
# computed-torque controller's model is a plain Model and the loop compiles); each
# is pulled back onto the motion.

starts = q_start + np.random.default_rng(0).normal(0.0, 0.05, (8, puma.n))
rigid_ct = control.ComputedTorque(puma, kp, kd, reference, actuators=False)
batch = rd.simulate(puma, rigid_ct, 1.5, starts, method="rk4", dt=1e-3, actuators=False)
final = np.abs(batch.q[:, -1] - goal).max()
print("8 rollouts:", batch.q.shape, f"max final error {final:.1e} rad")
# e(t) of ë + 40 ė + 400 e = 0 decays as (1 + 20 t) e^(-20 t): below 1e-9 of e(0)
# after the 1.5 s (the goal is held for the last 0.5 s).
assert final < 1e-6
