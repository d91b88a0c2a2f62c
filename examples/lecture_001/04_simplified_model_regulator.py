"""
Simplified models compensated by the regulator
==============================================

This tutorial follows lecture notes 001 (``shared/seeds/001_e7e25e19ec95f092.txt``), section
"Dynamic Model implementation / Implementation", its third slide: "possibility of
simplification: eliminate non-contributing expressions; sin θ = θ and cos θ = 1 for
small θ; omit small masses and inertias; omit friction … Simplification introduces
errors which have to be compensated with an on-line regulator. Good compromises lead
to a good result."

The PUMA 560 (the plant, exact) tracks a minimum-jerk move under computed-torque
control ``Γ = B̂(q)(q̈_d + k_d ė + k_p e) + n̂(q, q̇)``, with the exact model and with
three simplified ones in the controller (``robodyn.compare_control``):

* "small angles" (``robodyn.small_angle``: the model linearised about q = 0);
* "dropped terms": small masses and friction omitted (``robodyn.simplified``: the
  wrist's three bodies, each under 1 kg, and all friction dropped);
* "table 7 points": a look-up table of B and G on a coarse grid
  (``robodyn.lookup_table``, 7 points per joint).

With a model error Δ the error obeys ``ë + k_d ė + k_p e = B̂⁻¹ Δ``: the regulator
absorbs it, the more the stiffer its gains (about ∝ 1/k_p for slow errors).
"""

# %%
# The comparison
# --------------
import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd
from robodyn.motion.trajectory import minimum_jerk
from robodyn.simulation import tracking

puma = rd.models.load("puma560")
traj = minimum_jerk(np.zeros(6), [0.3, 0.4, -0.3, 0.2, -0.2, 0.3], 1.0, 1000)  # 1 s, rad
v_eps = tracking.choose_v_eps(puma, traj.q[0], method="rk4", dt=1e-3)  # compare_control's run
models = {
    "small angles": rd.small_angle(puma, v_eps=v_eps),
    "dropped terms": rd.simplified(puma, drop_bodies_below=1.0, drop_friction=True),
    "table 7 points": rd.lookup_table(puma, 7, v_eps=v_eps),
}
print("masses (kg):", np.round(puma.mass, 2))
slow = rd.compare_control(puma, traj, models, kp=100.0, kd=20.0)
print(slow)


def worst(comparison, name):
    """The largest tracking error |q − q_d| (rad) over joints and samples of one row."""
    return float(np.max(comparison.rows[name].max_error))


for name in models:
    assert worst(slow, name) > worst(slow, "exact"), name  # every simplification costs

# %%
# Stiffer gains compensate
# ------------------------
# Four times k_p (and twice k_d, the same damping ratio 1): the simplified models'
# errors fall by three to four (the names are kept short for the printed table).
stiff = rd.compare_control(puma, traj, models, kp=400.0, kd=40.0)
for name in ["exact", *models]:
    a, b = worst(slow, name), worst(stiff, name)
    print(f"{name:15s} max |e| {a:.2e} rad (kp 100) -> {b:.2e} rad (kp 400): / {a / b:.1f}")
for name in models:
    assert worst(stiff, name) < worst(slow, name) / 2, name

# %%
# The error along the move, joint 2 (the shoulder, which carries the arm):
fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
for ax, comp, title in zip(
    axes, (slow, stiff), ("kp = 100, kd = 20", "kp = 400, kd = 40"), strict=True
):
    for name in ["exact", *models]:
        run = comp.rows[name].result
        ax.plot(run.t, run.q[:, 1] - traj.q[:, 1], label=name)
    ax.set(xlabel="t (s)", title=f"PUMA 560 joint 2, {title}")
axes[0].set_ylabel("q − q_d (rad)")
axes[0].legend(fontsize=8)
fig.tight_layout()

# %%
# Dropping the wrist's masses and the friction is the crudest compromise here (the
# friction is large on the PUMA's geared joints); the small-angle model is good near
# q = 0, where this move stays; the coarse table errs by its interpolation error only.
