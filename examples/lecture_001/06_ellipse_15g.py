"""
A-priori torques along the 15 g ellipse with 1 kg
=================================================

This tutorial follows lecture notes 001 (``shared/seeds/001_e7e25e19ec95f092.txt``), section
"Modèle dynamique inverse d'un axe de robot": "Exemples de couples dynamiques a priori
suite à une trajectoire «Ellipse», 15g avec 1kg de charge", a table of Γmax and Γrms
for motors 1, 2 and 3 of a three-motor pick-and-place robot (the slide's numbers are
lost with its figure). We compute that table on the built-in Delta (a
``robodyn.closed.ClosedChain``, see the parallel-robots page) and on a serial arm, the
PUMA 560 (the README's main job), with ``robodyn.cartesian.ellipse`` and
``robodyn.torque_report``.

Two closed forms are asserted: the ellipse at a constant rate has acceleration
``ẍ = −ω² (x − c)``, peak ``ω² a = 15 g``; and the 1 kg load adds exactly
``Jᵀ m (ẍ − g)`` to the joint torques (virtual work: the tool pushes the load with
``m (ẍ − g)``, ``J`` maps joint rates to the tool's velocity).
"""

# %%
# The Delta
# ---------
# The ellipse lies in the platform's horizontal working plane, centred at the model's
# reference pose; its semi-axes default to the mechanism's size (10 % and 5 %).
import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd

G15 = 15 * 9.80665  # m/s²
delta = rd.models.load("delta")
path = rd.cartesian.ellipse(delta, peak_acceleration=G15)
print(path.description)
report = rd.torque_report(delta, path, payload=1.0)
empty = rd.torque_report(delta, path)  # the same path, no load
print(report.table())


def check_ellipse(path, label):
    """Assert the path's tool acceleration (N, 3) is −ω²(x − c) with peak 15 g."""
    x, xdd = path.cartesian["position"], path.cartesian["acceleration"]
    c = 0.5 * (x.max(axis=0) + x.min(axis=0))
    a = 0.5 * (x.max(axis=0) - x.min(axis=0)).max()
    w2 = G15 / a  # ω² from the closed form ω² a = 15 g
    err = np.abs(xdd + w2 * (x - c)).max()
    print(f"{label}: a = {a:.4f} m, ω = {np.sqrt(w2):.2f} rad/s, |ẍ + ω²(x − c)| ≤ {err:.1e} m/s²")
    assert err < 1e-3 * G15, err  # c and a from the samples: ~1e-4 of the peak
    assert abs(np.linalg.norm(xdd, axis=1).max() - G15) < 1e-3 * G15


check_ellipse(path, "delta")

# %%
# The load's share: with ``J = delta_jacobian`` (ṗ = J θ̇, the platform only
# translates), ``Γ_load = Jᵀ · 1 kg · (p̈ − g)``:
p, pdd = path.cartesian["position"], path.cartesian["acceleration"]
J = rd.parallel.delta_jacobian(delta, p)  # (N, 3, 3)
load = np.einsum("tji,tj->ti", J, 1.0 * (pdd - delta.gravity))
err = np.abs(report.tau - empty.tau - load).max()
print(f"delta: load torque vs Jᵀ m (p̈ − g): {err:.1e} N m")
# the closed chain's motion comes from a numerical continuation (loop closure to about
# 1e-9 m), the closed form from the exact ellipse: they agree to ~4e-8 of the peak.
assert err < 1e-6 * np.abs(report.tau).max(), err

# %%
# The PUMA 560
# ------------
# The README's job: the tool traces a horizontal 8 cm × 4 cm ellipse at 15 g with
# 1 kg at the tool, joint motion by inverse kinematics.
puma = rd.models.load("puma560")
ppath = rd.cartesian.ellipse(puma, axes=(0.08, 0.04), peak_acceleration=G15)
print(ppath.description)
preport = rd.torque_report(puma, ppath, payload=1.0)
pempty = rd.torque_report(puma, ppath)
print(preport.table())
check_ellipse(ppath, "puma560")

Jp = rd.jacobian(puma, ppath.q, "tool")[:, :3, :]  # (N, 3, 6) linear part, world axes
xdd = ppath.cartesian["acceleration"]
pload = np.einsum("tji,tj->ti", Jp, 1.0 * (xdd - puma.gravity))
perr = np.abs(preport.tau - pempty.tau - pload).max()
print(f"puma560: load torque vs Jᵀ m (ẍ − g): {perr:.1e} N m")
# q, q̇, q̈ come from numerical inverse kinematics of the exact ellipse: ~1e-7 of the peak.
assert perr < 1e-6 * np.abs(preport.tau).max(), perr

# %%
# The lecture's table, for both robots: peak and RMS motor-side torque Γm = Γ/N per
# motor (the PUMA's first three motors, which carry the arm), with and without the load.
fig, axes = plt.subplots(1, 2, figsize=(10, 4))
for ax, (name, rep, emp) in zip(
    axes, [("Delta", report, empty), ("PUMA 560", preport, pempty)], strict=True
):
    k = np.arange(3)
    ax.bar(k - 0.3, rep.peak_motor_torque[:3], 0.2, label="Γmax, 1 kg")
    ax.bar(k - 0.1, emp.peak_motor_torque[:3], 0.2, label="Γmax, no load")
    ax.bar(k + 0.1, rep.rms_motor_torque[:3], 0.2, label="Γrms, 1 kg")
    ax.bar(k + 0.3, emp.rms_motor_torque[:3], 0.2, label="Γrms, no load")
    ax.set(xticks=k, xticklabels=[f"motor {i + 1}" for i in k], ylabel="|Γm| (N m)", title=name)
axes[0].legend(fontsize=8)
fig.tight_layout()

fig, axes = plt.subplots(1, 2, figsize=(10, 4))
for ax, (name, rep) in zip(axes, [("Delta", report), ("PUMA 560", preport)], strict=True):
    for i in range(3):
        ax.plot(rep.t, rep.motor_tau[:, i], label=f"motor {i + 1}")
    ax.set(xlabel="t (s)", ylabel="Γm (N m)", title=f"{name}: 15 g ellipse, 1 kg")
axes[0].legend()
fig.tight_layout()
for name, rep in [("delta", report), ("puma560", preport)]:
    print(
        name,
        "Γm max",
        np.round(rep.peak_motor_torque[:3], 3),
        "Γm rms",
        np.round(rep.rms_motor_torque[:3], 3),
    )
