"""
Inertia vectors, inertia scalars and the inertia matrix of a set of particles
=============================================================================

This tutorial follows lecture notes 002 (``shared/seeds/002_4a311b203e2718b2.txt``), section
"Inertia Vectors and Inertia Scalars", equations (1) to (13): the inertia vector
``l_a = Σ m_i p_i × (n_a × p_i)`` of a set of particles relative to a point O, the
inertia scalar ``I_ab = l_a · n_b = Σ m_i (p_i × n_a)·(p_i × n_b)``, moments and
products of inertia, the radius of gyration, the change of unit vectors (9)-(12) and
the inertia matrix (13). Each is computed with ``robodyn.inertia`` and asserted
against the definition written out in the script.
"""

# %%
# A set of particles
# ------------------
# Four particles (kg, m) relative to O = 0, in one frame with unit vectors n_1, n_2, n_3.
import matplotlib.pyplot as plt
import numpy as np

import robodyn as rd

masses = np.array([1.0, 2.0, 0.5, 1.5])
p = np.array([[0.3, 0.0, 0.1], [-0.2, 0.4, 0.0], [0.1, -0.3, 0.5], [0.0, 0.2, -0.4]])
n = np.eye(3)  # n_1, n_2, n_3 as rows
tol = 1e-14


def l_vector(n_a):
    """Eq. (1): Σ m_i p_i × (n_a × p_i), (3,) kg m², by a loop over the particles."""
    return sum(m_i * np.cross(p_i, np.cross(n_a, p_i)) for m_i, p_i in zip(masses, p, strict=True))


def i_scalar(n_a, n_b):
    """Eq. (3): Σ m_i (p_i × n_a)·(p_i × n_b), kg m²."""
    return sum(
        m_i * np.cross(p_i, n_a) @ np.cross(p_i, n_b) for m_i, p_i in zip(masses, p, strict=True)
    )


# %%
# Inertia vectors and scalars, eqs. (1)-(5)
# -----------------------------------------
# A skew unit vector n_a and another n_b:
n_a = np.array([1.0, 2.0, 2.0]) / 3.0
n_b = np.array([2.0, -1.0, 0.0]) / np.sqrt(5.0)
l_a = rd.inertia.inertia_vector(masses, p, n_a)
print("l_a =", l_a)
assert np.abs(l_a - l_vector(n_a)).max() < tol
I_ab = rd.inertia.inertia_scalar(masses, p, n_a, n_b)
print(f"I_ab = {I_ab:.6f} kg m^2")
assert abs(I_ab - l_a @ n_b) < tol  # eq. (2)
assert abs(I_ab - i_scalar(n_a, n_b)) < tol  # eq. (3)
assert abs(I_ab - rd.inertia.inertia_scalar(masses, p, n_b, n_a)) < tol  # eq. (5)

# %%
# Moment of inertia and radius of gyration, eqs. (6)-(8)
# ------------------------------------------------------
# About the line L_a through O along n_a: Σ m_i l_i² with l_i the distance from P_i to
# the line, and I_a = m k_a².
I_a = rd.inertia.moment_of_inertia(masses, p, n_a)
dist2 = np.sum(np.cross(p, n_a) ** 2, axis=1)  # |p_i × n_a|² = l_i²
assert abs(I_a - masses @ dist2) < tol  # eq. (6)
assert abs(I_a - i_scalar(n_a, n_a)) < tol  # I_a = I_aa
k_a = rd.inertia.radius_of_gyration(I_a, masses.sum())
print(f"I_a = {I_a:.6f} kg m^2, k_a = {k_a:.6f} m")
assert abs(masses.sum() * k_a**2 - I_a) < tol  # eq. (7)

# %%
# The inertia matrix and the change of unit vectors, eqs. (9)-(13)
# ----------------------------------------------------------------
# Entry (j, k) is I_jk = Σ m (p × n_j)·(p × n_k): for the frame's own axes it is the
# familiar tensor Σ m ((pᵀp) 1 − p pᵀ) (products of inertia with their minus sign).
Imat = rd.inertia.inertia_matrix(masses, p)
print("I =\n", Imat)
assert np.abs(Imat - [[i_scalar(a, b) for b in n] for a in n]).max() < tol  # eq. (13)
tensor = sum(
    m_i * (p_i @ p_i * np.eye(3) - np.outer(p_i, p_i)) for m_i, p_i in zip(masses, p, strict=True)
)
assert np.abs(Imat - tensor).max() < tol
a, b = n @ n_a, n @ n_b  # eqs. (10), (12): a_j = n_a · n_j
l_j = [rd.inertia.inertia_vector(masses, p, n_j) for n_j in n]
assert (
    np.abs(l_a - sum(a_j * l_jj for a_j, l_jj in zip(a, l_j, strict=True))).max() < tol
)  # eq. (9)
assert abs(I_ab - a @ Imat @ b) < tol  # eq. (11)

# %%
# Relative to another point: the matrix about the centre of mass G plus the
# parallel-axis term m ((dᵀd) 1 − d dᵀ) gives the matrix about O.
c = masses @ p / masses.sum()
I_G = rd.inertia.inertia_matrix(masses, p, point=c)
assert np.abs(rd.inertia.parallel_axis(masses.sum(), I_G, c) - Imat).max() < tol
print("centre of mass", c)

# %%
# The moment of inertia about a line through O, as the line turns in the n_1-n_2
# plane: I(φ) = aᵀ I a with a = (cos φ, sin φ, 0); its extremes are two of the
# principal moments (the eigenvalues of the 2x2 block).
phi = np.linspace(0, np.pi, 181)
lines = np.stack([np.cos(phi), np.sin(phi), 0 * phi], axis=1)
moments = [rd.inertia.moment_of_inertia(masses, p, u) for u in lines]
fig, ax = plt.subplots()
ax.plot(np.degrees(phi), moments)
for e in np.linalg.eigvalsh(Imat[:2, :2]):
    ax.axhline(e, ls="--", c="k", lw=0.8)
ax.set(
    xlabel="φ (deg)",
    ylabel="I_a (kg m²)",
    title="Moment of inertia about a line in the n1-n2 plane",
)
assert abs(max(moments) - np.linalg.eigvalsh(Imat[:2, :2]).max()) < 1e-3 * max(moments)
