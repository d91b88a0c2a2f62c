"""
Angular velocity from Ṙ Rᵀ, and the inertia tensor
==================================================

This tutorial follows lecture notes 004 (``/work/shared/seeds/004_8c898561bef8373a.txt``),
sections "Determining Angular Velocities" and "Angular Velocities" (``Ṙ Rᵀ = S(ω0)``,
``Ṙ = S(ω) R``, ``ω0 = R ω``), "Combining Angular Velocities"
(``ω_n^0 = ω_1^0 + R_1^0 ω_2^1 + …``), "Using to Calculate Linear Velocity"
(``ṗ0 = ω0 × p0``), "Inertia Tensor" (the integrals I_xx … I_yz) and "Kinetic Energy of
Rigid Body" (``𝓘 = R I Rᵀ``, ``K = ½ m vᵀv + ½ ωᵀ 𝓘 ω``).

robodyn's tools: :func:`robodyn.spatial.vee` (the inverse of ``S(·)``,
:func:`robodyn.spatial.skew`), the rotations ``rot_x``, ``rot_z``, and the inertia
helpers of :mod:`robodyn.inertia`.
"""

import matplotlib.pyplot as plt
import numpy as np

from robodyn import inertia, spatial

# %%
# A rotation about a moving axis
# ------------------------------
# ``R(t) = Rz(α(t)) Rx(β(t))``: a turn β about an x axis that itself turns with α
# about z. Its angular velocity, by the lecture's combination rule, is
# ``ω0 = α̇ z + Rz(α) (β̇ x)`` in the fixed frame. We build Ṙ by the product rule from
# ``d Rz/dα = S(z) Rz`` and ``d Rx/dβ = S(x) Rx`` and recover ω with vee.

ez, ex = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])


def motion(t):
    """α, α̇, β, β̇ (rad, rad/s) at time t (s)."""
    return 0.8 * np.sin(1.3 * t), 0.8 * 1.3 * np.cos(1.3 * t), 0.5 * t**2, 1.0 * t


def rotation_and_rate(t):
    """R (3, 3) and Ṙ (3, 3, 1/s) of R = Rz(α) Rx(β) at time t (s)."""
    a, ad, b, bd = motion(t)
    rz, rx = spatial.rot_z(a), spatial.rot_x(b)
    r_dot = ad * spatial.skew(ez) @ rz @ rx + bd * rz @ spatial.skew(ex) @ rx
    return rz @ rx, r_dot


times = np.linspace(0.0, 3.0, 61)
omega_vee, omega_closed = [], []
for t in times:
    R, R_dot = rotation_and_rate(t)
    a, ad, b, bd = motion(t)
    omega_vee.append(spatial.vee(R_dot @ R.T))  # ω0, fixed-frame axes
    omega_closed.append(ad * ez + spatial.rot_z(a) @ (bd * ex))
    # the same ω in the moving frame's axes: vee(Rᵀ Ṙ) = Rᵀ ω0, i.e. ω0 = R ω
    assert np.allclose(R @ spatial.vee(R.T @ R_dot), omega_vee[-1], atol=1e-12)
omega_vee, omega_closed = np.array(omega_vee), np.array(omega_closed)
print("ω0 at t = 3 s, vee(Ṙ Rᵀ):", omega_vee[-1], " closed form:", omega_closed[-1])
assert np.allclose(omega_vee, omega_closed, atol=1e-12)

# %%
# ``Ṙ Rᵀ`` is skew: differentiating ``R Rᵀ = I`` gives ``S + Sᵀ = 0``. And a point
# fixed in the moving frame, ``p0 = R p1``, moves with ``ṗ0 = ω0 × p0``.

R, R_dot = rotation_and_rate(2.0)
S = R_dot @ R.T
assert np.abs(S + S.T).max() < 1e-12
p1 = np.array([0.3, -0.1, 0.2])
assert np.allclose(R_dot @ p1, np.cross(spatial.vee(S), R @ p1), atol=1e-12)

# %%
# The check against a numerical derivative of R(t) (central difference, error
# O(dt²)) shows vee needs only Ṙ to be consistent with R.

dt = 1e-5
R_fd = (rotation_and_rate(2.0 + dt)[0] - rotation_and_rate(2.0 - dt)[0]) / (2 * dt)
w_fd = spatial.vee(R_fd @ R.T, tol=1e-6)
print("ω0 from a finite-difference Ṙ:", w_fd)
assert np.allclose(w_fd, spatial.vee(S), atol=1e-8)

fig, ax = plt.subplots(figsize=(6, 3.5))
for k, name in enumerate("xyz"):
    ax.plot(times, omega_vee[:, k], label=f"ω0_{name} = vee(Ṙ Rᵀ)")
    ax.plot(times, omega_closed[:, k], "k:", lw=1)
ax.set_xlabel("t (s)")
ax.set_ylabel("ω (rad/s)")
ax.set_title("R = Rz(α) Rx(β): vee(Ṙ Rᵀ) and the closed form (dotted)")
ax.legend(fontsize=8)
ax.grid(True)
fig.tight_layout()

# %%
# The inertia tensor of a box and a cylinder
# ------------------------------------------
# The integrals ``I_xx = ∫(y² + z²) ρ dV`` … give, for a uniform box of edges
# a, b, c: ``m(b² + c²)/12`` etc., and for a solid cylinder of radius r, length L
# along z: ``m r²/2`` along and ``m(3r² + L²)/12`` across.

m, a_, b_, c_ = 3.0, 0.4, 0.2, 0.1  # kg, m
I_box = inertia.box(m, a_, b_, c_)
box_closed = m / 12 * np.diag([b_**2 + c_**2, a_**2 + c_**2, a_**2 + b_**2])
print("box inertia (kg·m²):\n", I_box)
assert np.allclose(I_box, box_closed, atol=1e-15)

mc, r, L = 2.0, 0.05, 0.3
I_cyl = inertia.cylinder(mc, r, L, axis=2)
cyl_closed = np.diag([mc * (3 * r**2 + L**2) / 12] * 2 + [mc * r**2 / 2])
assert np.allclose(I_cyl, cyl_closed, atol=1e-15)

# %%
# The integrals themselves, as a sum over a grid of particles (the midpoint rule,
# :func:`robodyn.inertia.inertia_matrix`): the products of inertia vanish by
# symmetry and the moments converge to the closed form as O(h²): on N cells per
# edge the midpoint sum of x² is exactly ``a²/12 (1 − 1/N²)``, so
# ``I_grid = I_box (1 − 1/N²)``.

for cells in (8, 16, 32):
    axes_ = [(np.arange(cells) + 0.5) / cells - 0.5 for _ in range(3)]
    X, Y, Z = np.meshgrid(axes_[0] * a_, axes_[1] * b_, axes_[2] * c_, indexing="ij")
    points = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
    masses = np.full(len(points), m / len(points))
    I_grid = inertia.inertia_matrix(masses, points)
    err = np.abs(I_grid - box_closed).max()
    print(f"{cells}³ particles: max |I_grid − I_box| = {err:.2e} kg·m²")
    assert np.allclose(I_grid, box_closed * (1 - 1 / cells**2), rtol=1e-12, atol=1e-15)

# %%
# In the inertial frame: ``𝓘 = R I Rᵀ`` (:func:`robodyn.inertia.rotate`), and the
# kinetic energy ``K = ½ m vᵀv + ½ ωᵀ 𝓘 ω`` is the same computed in body axes
# (``ω_b = Rᵀ ω0``, ``½ ω_bᵀ I ω_b``). Note the ½ on the rotational term (notes 002
# print it without; see the lecture 002 tutorials).

R = rotation_and_rate(1.0)[0]
omega0 = omega_closed[20]  # rad/s, at t = 1 s
v = np.array([0.4, 0.0, -0.2])  # m/s, the centroid's velocity
I_world = inertia.rotate(I_box, R)
assert np.allclose(I_world, R @ I_box @ R.T, atol=1e-15)
K_world = 0.5 * m * v @ v + 0.5 * omega0 @ I_world @ omega0
omega_body = R.T @ omega0
K_body = 0.5 * m * v @ v + 0.5 * omega_body @ I_box @ omega_body
print(f"K = {K_world:.6f} J (world axes) = {K_body:.6f} J (body axes)")
assert abs(K_world - K_body) < 1e-14
