"""
The kinetic energy of a rigid body and of an arm
================================================

This tutorial follows lecture notes 002 (``shared/seeds/002_4a311b203e2718b2.txt``), section
"Kinetic energy of a rigid body" and its equation (19): with ``v = v_c + ω × r`` the
first moment about the centre of mass vanishes and

.. math::

    T = \\tfrac12 m\\, v_c^T v_c + \\tfrac12 \\omega^T I_c\\, \\omega ,
    \\qquad
    T = \\tfrac12 \\dot q^T \\Big(\\sum_i m_i J_{L_i}^T J_{L_i} + J_{A_i}^T I_{c_i} J_{A_i}\\Big)
    \\dot q = \\tfrac12 \\dot q^T M(q) \\dot q .

**Erratum.** The notes print the rigid-body energy as ``T = ½ m v_cᵀ v_c + ωᵀ I_c ω``
(and ``T_i`` likewise): the rotational term lacks its ½. Their own integral
``½ ∫ (S(ω) r)ᵀ (S(ω) r) dm`` carries it (the slide drops the ½ there too), and
eq. (19) has it right. Below, the body-by-body sum with the ½ equals robodyn's
``kinetic_energy`` and ``½ q̇ᵀ M q̇``; the printed form does not.
"""

# %%
# One rigid body: the integral, by particles
# ------------------------------------------
# A rigid body sampled as many particles, moving with v = v_c + ω × r: the direct sum
# ½ Σ m_k v_kᵀ v_k equals ½ m v_cᵀ v_c + ½ ωᵀ I_c ω with I_c the particles' inertia matrix
# about their centre of mass (``robodyn.inertia.inertia_matrix``).
import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd

rng = np.random.default_rng(0)
r = rng.normal(size=(2000, 3)) * [0.3, 0.1, 0.05]
r -= r.mean(axis=0)  # about the centre of mass: Σ m r = 0 (equal masses)
dm = np.full(len(r), 2.0 / len(r))  # a 2 kg body
v_c, omega = np.array([0.5, -0.2, 0.1]), np.array([1.0, 3.0, -2.0])
v = v_c + np.cross(omega, r)
T_particles = 0.5 * dm @ np.sum(v * v, axis=1)
I_c = rd.inertia.inertia_matrix(dm, r)
T_correct = 0.5 * dm.sum() * v_c @ v_c + 0.5 * omega @ I_c @ omega
T_printed = 0.5 * dm.sum() * v_c @ v_c + omega @ I_c @ omega
print(f"particles {T_particles:.6f} J, ½mv² + ½ωᵀIω {T_correct:.6f} J, printed {T_printed:.6f} J")
assert abs(T_particles - T_correct) < 1e-12 * T_particles
assert abs(T_particles - T_printed) > 0.1 * T_particles  # the printed form is off


# %%
# An arm, body by body
# --------------------
# On the Panda: each body's CoM velocity v_ci = J_Li q̇ and angular velocity
# ω_i = J_Ai q̇ from ``com_jacobians`` (base coordinates), its inertia about the CoM
# turned into base axes, I = R I_c Rᵀ (``forward_kinematics`` gives R).
panda = rd.models.load("panda")
q = np.array([0.3, -0.5, 0.2, -1.8, 0.4, 1.2, -0.6])
qd = np.array([0.8, -0.6, 1.0, 0.7, -1.2, 0.9, 1.5])


def body_energies(model, q, qd):
    """(translational, rotational) kinetic energy (n,) each, J, of every body at (q, q̇)."""
    J = rd.com_jacobians(model, q)  # (n, 6, n)
    R = rd.forward_kinematics(model, q)[:, :3, :3]  # (n, 3, 3) body axes in base axes
    vc, w = J[:, :3] @ qd, J[:, 3:] @ qd  # (n, 3) each
    I_base = R @ model.inertia @ R.transpose(0, 2, 1)
    trans = 0.5 * model.mass * np.sum(vc * vc, axis=1)
    rot = 0.5 * np.einsum("ni,nij,nj->n", w, I_base, w)
    return trans, rot


trans, rot = body_energies(panda, q, qd)
T = trans.sum() + rot.sum()
T_rd = rd.kinetic_energy(panda, q, qd, actuators=False)
M = rd.mass_matrix(panda, q, actuators=False)
print(f"Σ (½ m v_cᵀv_c + ½ ωᵀ I_c ω) = {T:.9f} J")
print(f"kinetic_energy                = {float(T_rd):.9f} J")
print(f"½ q̇ᵀ M q̇                     = {0.5 * qd @ M @ qd:.9f} J")
assert abs(T - T_rd) < 1e-12 * T
assert abs(T - 0.5 * qd @ M @ qd) < 1e-12 * T
T_printed = trans.sum() + 2 * rot.sum()
print(f"printed form (no ½ on ωᵀIω)   = {T_printed:.9f} J: off by {T_printed - T:.3e} J")
assert T_printed - T > 1e-3 * T

# %%
# The CoM velocities the Jacobians give are the time derivatives of the CoM positions
# (a central difference along q + t q̇):
h = 1e-6


def com_positions(model, q):
    """CoM positions (n, 3), m, in base coordinates."""
    X = rd.forward_kinematics(model, q)
    return X[:, :3, 3] + np.einsum("nij,nj->ni", X[:, :3, :3], model.com)


vc_fd = (com_positions(panda, q + h * qd) - com_positions(panda, q - h * qd)) / (2 * h)
vc = rd.com_jacobians(panda, q)[:, :3] @ qd
assert np.abs(vc_fd - vc).max() < 1e-7, np.abs(vc_fd - vc).max()

# %%
# Each body's share, translational and rotational (the rotational part is what the
# missing ½ doubles):
fig, ax = plt.subplots()
k = np.arange(panda.n)
ax.bar(k - 0.2, trans, 0.4, label="½ m v_cᵀ v_c")
ax.bar(k + 0.2, rot, 0.4, label="½ ωᵀ I_c ω")
ax.set(
    xticks=k,
    xticklabels=[f"link {i + 1}" for i in k],
    ylabel="J",
    title="Panda: kinetic energy per body",
)
ax.legend()
