"""
Ḃ − 2C is skew-symmetric
========================

This tutorial follows lecture notes 002 (``shared/seeds/002_4a311b203e2718b2.txt``), section
"Robot Dynamic Model", its last slide: with the model written
``M(q) q̈ + S(q, q̇) q̇ + g(q) = U``, ``(Ṁ − 2S)ᵀ = −(Ṁ − 2S)``. (Lecture 001 writes
the inertia matrix ``B`` and the Coriolis matrix ``C``; robodyn follows 001.)

The property holds for **one** choice of ``C``: the Christoffel-symbol matrix
``C_ij = Σ_k c_ijk q̇_k``, ``c_ijk = ½ (∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i)``, which is
what ``robodyn.coriolis_matrix`` and ``robodyn.symbolic.lagrange`` return. Other
matrices give the same vector ``C q̇`` but not a skew ``Ḃ − 2C``; we show one, the
factorisation read off lecture 001's Lagrange model.
"""

# %%
# Numerically, on the Panda
# -------------------------
# Ḃ = Σ_k ∂B/∂q_k q̇_k, by a central difference of ``mass_matrix`` along q̇.
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp

import robodyn as rd
from robodyn import symbolic as rs

panda = rd.models.load("panda")
rng = np.random.default_rng(1)
q = rng.uniform(-1.0, 1.0, panda.n)
qd = rng.uniform(-1.5, 1.5, panda.n)
h = 1e-6


def b_dot(model, q, qd):
    """Ḃ(q, q̇) (n, n), kg m²/s, by a central difference of B along q̇."""
    return (rd.mass_matrix(model, q + h * qd) - rd.mass_matrix(model, q - h * qd)) / (2 * h)


Bd = b_dot(panda, q, qd)
C = rd.coriolis_matrix(panda, q, qd)
N = Bd - 2 * C
sym_part = np.abs(N + N.T).max()
print(f"max |N + Nᵀ| = {sym_part:.1e}  (|Ḃ| up to {np.abs(Bd).max():.3f})")
assert sym_part < 1e-7 * np.abs(Bd).max(), sym_part  # the difference's error ~h²
x = rng.normal(size=panda.n)
print(f"xᵀ (Ḃ − 2C) x = {x @ N @ x:.1e} for a random x")
assert abs(x @ N @ x) < 1e-7 * np.abs(Bd).max() * (x @ x)

# %%
# Another factorisation: lecture 001 writes the velocity term as
# ``Σ_j Σ_k (∂b_ij/∂q_k − ½ ∂b_jk/∂q_i) q̇_k q̇_j`` (with "+", see the 001 erratum),
# i.e. ``C'_ij = Σ_k (∂b_ij/∂q_k − ½ ∂b_jk/∂q_i) q̇_k``. Same ``C' q̇``, but ``Ḃ − 2C'``
# is not skew.


def b_partials(model, q):
    """∂B/∂q_k (n, n, n) kg m²/rad, index [k, i, j], by central differences."""
    e = np.eye(model.n) * h
    return np.stack(
        [
            (rd.mass_matrix(model, q + e[k]) - rd.mass_matrix(model, q - e[k])) / (2 * h)
            for k in range(model.n)
        ]
    )


dB = b_partials(panda, q)
C_alt = np.einsum("kij,k->ij", dB, qd) - 0.5 * np.einsum("ijk,k->ij", dB, qd)
# (dB[i, j, k] = ∂b_jk/∂q_i, so the second sum is Σ_k ∂b_jk/∂q_i q̇_k.)
assert np.abs(C_alt @ qd - C @ qd).max() < 1e-7 * np.abs(C @ qd).max()
N_alt = Bd - 2 * C_alt
print(f"lecture-001 form: same C q̇, but max |N' + N'ᵀ| = {np.abs(N_alt + N_alt.T).max():.3f}")
assert np.abs(N_alt + N_alt.T).max() > 1e-2 * np.abs(Bd).max()

fig, axes = plt.subplots(1, 2, figsize=(9, 4))
for ax, mat, title in zip(
    axes, (N, N_alt), ("Ḃ − 2C (Christoffel)", "Ḃ − 2C' (lecture 001 form)"), strict=True
):
    lim = np.abs(mat).max()
    im = ax.imshow(mat, cmap="RdBu", vmin=-lim, vmax=lim)
    ax.set(title=title, xlabel="j", ylabel="i")
    fig.colorbar(im, ax=ax, shrink=0.8)
fig.tight_layout()

# %%
# Symbolically, on two links
# --------------------------
# ``robodyn.symbolic.lagrange`` on the planar 2R arm, all parameters symbols; Ḃ by the
# chain rule, and N + Nᵀ simplifies to the zero matrix.
arm = rd.models.load("planar_2r")
lag = rs.lagrange(arm, parameters="symbolic", actuators=False)
B_dot = sum((lag.B.diff(lag.q[k]) * lag.qd[k] for k in range(arm.n)), sp.zeros(arm.n, arm.n))
N_sym = B_dot - 2 * lag.C
print("B =", rs.compact(lag.B))
print("C =", rs.compact(lag.C))
print("Ḃ − 2C =", sp.simplify(N_sym))
assert sp.simplify(N_sym + N_sym.T) == sp.zeros(arm.n, arm.n)
assert sp.simplify(N_sym) != sp.zeros(arm.n, arm.n)  # skew, not zero
