"""The Coriolis matrix C(q, q̇): the Christoffel-symbol factorization, by spatial algebra.

The lectures define C through the Christoffel symbols of the mass matrix B(q),

    C_kj = Σ_i c_ijk q̇_i,   c_ijk = ½ (∂B_kj/∂q_i + ∂B_ki/∂q_j − ∂B_ij/∂q_k),

so that B q̈ + C q̇ + G = τ and Ḃ − 2C is skew-symmetric. This module computes
exactly that matrix without differentiating B, in O(n·d) operations per state besides
zeroing the n² output (d: the depth of the tree; O(n²) for a chain), from the
body-level factorization of Echeandia & Wensing (2021), "A numerical method for
computing Christoffel-consistent Coriolis factorizations", ASME Letters in Dynamic
Systems and Control, doi:10.1115/1.4055127 (Pinocchio's ``computeCoriolisMatrix``
gives the same matrix: the tests compare them to 1e-10):

    C = Σ_k J_kᵀ (I_k J̇_k + B_k J_k),   B_k = ½ [(v_k×*) I_k − I_k (v_k×) + (I_k v_k)×̄*].

Spatial quantities are in base coordinates at the base origin, ``[linear; angular]``:
J_k (6, n) maps q̇ to body k's spatial velocity v_k (its columns are the joint motion
axes S_j of the joints supporting body k, and J̇_k's are Ṡ_j = v_j × S_j), I_k is body
k's spatial inertia, v× and v×* are the motion and force cross products and
(f×̄*) u = u ×* f (a skew-symmetric matrix in u).

Why it is the Christoffel C (checked numerically by tests/dynamics/test_coriolis.py
against finite differences of B): with İ_k = (v_k×*) I_k − I_k (v_k×),

- B_k + B_kᵀ = İ_k because (f×̄*) is skew-symmetric, so C + Cᵀ = Σ J̇ᵀIJ + JᵀIJ̇ +
  JᵀİJ = Ḃ;
- C(q, x) y = C(q, y) x for all x, y (C is linear in q̇ = x): the antisymmetric part
  is Σ_k J_kᵀ I_k [J̇_k(x) y − J̇_k(y) x − (J_k x) × (J_k y)], and both brackets equal
  Σ_{i ≺ j ≼ k} (x_i y_j − x_j y_i) S_i × S_j, since ∂S_j/∂q_i = S_i × S_j for i ≺ j.

In symbols (c_ijk: row k, column j, velocity i), the second is c_ijk = c_jik and the
first is c_ijk + c_ikj = ∂B_kj/∂q_i; adding two of these identities and subtracting
the third (as for the Levi-Civita connection) leaves exactly the Christoffel formula,
so the factorization is the Christoffel C and no other.

Evaluation. Summing over the bodies of each subtree (composite quantities, denoted
ᶜ) and writing B_k = ½ [İ_k + (h_k ×̄*)] with the body momentum h_k = I_k v_k gives,
for joints a, b on one branch (entries between different branches are zero):

- a ≼ b (a supports b):  C_ab = S_aᵀ F_b,  F_b = Iᶜ_b Ṡ_b + ½ İᶜ_b S_b + ½ S_b ×* hᶜ_b;
- b ≺ a:                 C_ab = (Iᶜ_a S_a)ᵀ Ṡ_b + (½ İᶜ_a S_a − ½ S_a ×* hᶜ_a)ᵀ S_b.

Iᶜ and İᶜ are stored as 10 and 9 inertial parameters (mass, first moment, rotational
inertia about the base origin; their rates) and hᶜ as a 6-vector: one forward pass
(poses, velocities, body terms), one backward pass (subtree sums), then the entries.

Actuators: the reflected rotor inertia N² I_m is a constant diagonal addition to B,
so it adds nothing to C. The gyroscopic coupling between a rotor and the links that
carry it is neglected, as in the lectures.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange, types

from .. import _validate
from .._batch import batch_kernel
from .._fastpath import (
    EMPTY,
    F64,
    JIT_DISABLED,
    MATRIX,
    NDARRAY,
    PACKED,
    STRIDE,
    VECTOR,
    entry,
    vector_ok,
)
from .._layout import AXIS, COM, INERTIA, KIND, MASS, PARENT
from ..kinematics._kernels import body_poses, scratch_matrices, scratch_matrix
from ..model import Model

# Columns of the per-joint scratch row (one (n, _W) array per chunk).
_S = 0  # S_j, joint motion axis (6)
_SD = 6  # Ṡ_j = v_j × S_j (6)
_V = 12  # v_j, body spatial velocity (6)
_M = 18  # composite mass (1)
_H = 19  # composite first moment Σ m c (3)
_I = 22  # composite rotational inertia about the base origin: xx, yy, zz, xy, xz, yz (6)
_DH = 28  # its rate: Σ m ċ (3)
_DI = 31  # rate of the rotational inertia (6)
_P = 37  # composite momentum Σ I_k v_k (6)
_F = 43  # F_j (6)
_G = 49  # Iᶜ_j S_j (6)
_Q = 55  # ½ İᶜ_j S_j − ½ S_j ×* hᶜ_j (6)
_W = 61


@njit(cache=True)
def _coriolis_sample(pk, q, qd, out, t, rl, pl, w):
    """C (n, n) of one state into ``out``; t (n, 4, 4), rl, pl, w (n, _W) are scratch."""
    n = q.shape[0]
    if n == 0:
        return
    body_poses(pk, q, n - 1, t, rl, pl)

    # Forward pass: motion axes, velocities, body inertia terms in base coordinates.
    for j in range(n):
        r = w[j]
        ux = pk[j, AXIS]
        uy = pk[j, AXIS + 1]
        uz = pk[j, AXIS + 2]
        zx = t[j, 0, 0] * ux + t[j, 0, 1] * uy + t[j, 0, 2] * uz
        zy = t[j, 1, 0] * ux + t[j, 1, 1] * uy + t[j, 1, 2] * uz
        zz = t[j, 2, 0] * ux + t[j, 2, 1] * uy + t[j, 2, 2] * uz
        ox = t[j, 0, 3]
        oy = t[j, 1, 3]
        oz = t[j, 2, 3]
        if pk[j, KIND] == 0.0:  # revolute: [o × z; z]
            s0 = oy * zz - oz * zy
            s1 = oz * zx - ox * zz
            s2 = ox * zy - oy * zx
            s3 = zx
            s4 = zy
            s5 = zz
        else:  # prismatic: [z; 0]
            s0 = zx
            s1 = zy
            s2 = zz
            s3 = 0.0
            s4 = 0.0
            s5 = 0.0
        r[_S] = s0
        r[_S + 1] = s1
        r[_S + 2] = s2
        r[_S + 3] = s3
        r[_S + 4] = s4
        r[_S + 5] = s5
        qdj = qd[j]
        p = int(pk[j, PARENT])
        if p < 0:
            vx = s0 * qdj
            vy = s1 * qdj
            vz = s2 * qdj
            wx = s3 * qdj
            wy = s4 * qdj
            wz = s5 * qdj
        else:
            vx = w[p, _V] + s0 * qdj
            vy = w[p, _V + 1] + s1 * qdj
            vz = w[p, _V + 2] + s2 * qdj
            wx = w[p, _V + 3] + s3 * qdj
            wy = w[p, _V + 4] + s4 * qdj
            wz = w[p, _V + 5] + s5 * qdj
        r[_V] = vx
        r[_V + 1] = vy
        r[_V + 2] = vz
        r[_V + 3] = wx
        r[_V + 4] = wy
        r[_V + 5] = wz
        # Ṡ = v × S = [ω × s_v + v_O × s_ω; ω × s_ω]
        r[_SD] = wy * s2 - wz * s1 + vy * s5 - vz * s4
        r[_SD + 1] = wz * s0 - wx * s2 + vz * s3 - vx * s5
        r[_SD + 2] = wx * s1 - wy * s0 + vx * s4 - vy * s3
        r[_SD + 3] = wy * s5 - wz * s4
        r[_SD + 4] = wz * s3 - wx * s5
        r[_SD + 5] = wx * s4 - wy * s3

        # Body j: mass m, CoM c (base coordinates), inertia about the CoM A = R I Rᵀ.
        m = pk[j, MASS]
        bx = pk[j, COM]
        by = pk[j, COM + 1]
        bz = pk[j, COM + 2]
        cx = ox + t[j, 0, 0] * bx + t[j, 0, 1] * by + t[j, 0, 2] * bz
        cy = oy + t[j, 1, 0] * bx + t[j, 1, 1] * by + t[j, 1, 2] * bz
        cz = oz + t[j, 2, 0] * bx + t[j, 2, 1] * by + t[j, 2, 2] * bz
        for a in range(3):  # rl = R I_body
            ra0 = t[j, a, 0]
            ra1 = t[j, a, 1]
            ra2 = t[j, a, 2]
            for b in range(3):
                rl[a, b] = (
                    ra0 * pk[j, INERTIA + b]
                    + ra1 * pk[j, INERTIA + 3 + b]
                    + ra2 * pk[j, INERTIA + 6 + b]
                )
        axx = rl[0, 0] * t[j, 0, 0] + rl[0, 1] * t[j, 0, 1] + rl[0, 2] * t[j, 0, 2]
        ayy = rl[1, 0] * t[j, 1, 0] + rl[1, 1] * t[j, 1, 1] + rl[1, 2] * t[j, 1, 2]
        azz = rl[2, 0] * t[j, 2, 0] + rl[2, 1] * t[j, 2, 1] + rl[2, 2] * t[j, 2, 2]
        axy = rl[0, 0] * t[j, 1, 0] + rl[0, 1] * t[j, 1, 1] + rl[0, 2] * t[j, 1, 2]
        axz = rl[0, 0] * t[j, 2, 0] + rl[0, 1] * t[j, 2, 1] + rl[0, 2] * t[j, 2, 2]
        ayz = rl[1, 0] * t[j, 2, 0] + rl[1, 1] * t[j, 2, 1] + rl[1, 2] * t[j, 2, 2]
        hx = m * cx
        hy = m * cy
        hz = m * cz
        # Rotational inertia about the base origin: A + m (|c|² E − c cᵀ).
        r[_M] = m
        r[_H] = hx
        r[_H + 1] = hy
        r[_H + 2] = hz
        r[_I] = axx + hy * cy + hz * cz
        r[_I + 1] = ayy + hx * cx + hz * cz
        r[_I + 2] = azz + hx * cx + hy * cy
        r[_I + 3] = axy - hx * cy
        r[_I + 4] = axz - hx * cz
        r[_I + 5] = ayz - hy * cz
        # Its rate: ċ = v_O + ω × c; d/dt A = [ω] A − A [ω] = X + Xᵀ with X = [ω] A;
        # d/dt m (|c|² E − c cᵀ) = m (2 c·ċ E − ċ cᵀ − c ċᵀ).
        dcx = vx + wy * cz - wz * cy
        dcy = vy + wz * cx - wx * cz
        dcz = vz + wx * cy - wy * cx
        r[_DH] = m * dcx
        r[_DH + 1] = m * dcy
        r[_DH + 2] = m * dcz
        x00 = wy * axz - wz * axy
        x11 = wz * axy - wx * ayz
        x22 = wx * ayz - wy * axz
        x01 = wy * ayz - wz * ayy
        x10 = wz * axx - wx * axz
        x02 = wy * azz - wz * ayz
        x20 = wx * axy - wy * axx
        x12 = wz * axz - wx * azz
        x21 = wx * ayy - wy * axy
        mdx = m * dcx
        mdy = m * dcy
        mdz = m * dcz
        r[_DI] = 2.0 * (x00 + mdy * cy + mdz * cz)
        r[_DI + 1] = 2.0 * (x11 + mdx * cx + mdz * cz)
        r[_DI + 2] = 2.0 * (x22 + mdx * cx + mdy * cy)
        r[_DI + 3] = x01 + x10 - mdx * cy - mdy * cx
        r[_DI + 4] = x02 + x20 - mdx * cz - mdz * cx
        r[_DI + 5] = x12 + x21 - mdy * cz - mdz * cy
        # Momentum I v = [m v_O + ω × h; h × v_O + Ī ω].
        ixx = r[_I]
        iyy = r[_I + 1]
        izz = r[_I + 2]
        ixy = r[_I + 3]
        ixz = r[_I + 4]
        iyz = r[_I + 5]
        r[_P] = m * vx + wy * hz - wz * hy
        r[_P + 1] = m * vy + wz * hx - wx * hz
        r[_P + 2] = m * vz + wx * hy - wy * hx
        r[_P + 3] = hy * vz - hz * vy + ixx * wx + ixy * wy + ixz * wz
        r[_P + 4] = hz * vx - hx * vz + ixy * wx + iyy * wy + iyz * wz
        r[_P + 5] = hx * vy - hy * vx + ixz * wx + iyz * wy + izz * wz

    # Backward pass: subtree sums of the inertia, its rate and the momentum.
    for j in range(n - 1, 0, -1):
        p = int(pk[j, PARENT])
        if p >= 0:
            for a in range(_M, _P + 6):
                w[p, a] += w[j, a]

    # Per joint: F_j, G_j = Iᶜ S_j and Q_j = ½ İᶜ S_j − ½ S_j ×* hᶜ.
    for j in range(n):
        r = w[j]
        m = r[_M]
        hx = r[_H]
        hy = r[_H + 1]
        hz = r[_H + 2]
        ixx = r[_I]
        iyy = r[_I + 1]
        izz = r[_I + 2]
        ixy = r[_I + 3]
        ixz = r[_I + 4]
        iyz = r[_I + 5]
        s0 = r[_S]
        s1 = r[_S + 1]
        s2 = r[_S + 2]
        s3 = r[_S + 3]
        s4 = r[_S + 4]
        s5 = r[_S + 5]
        # G = Iᶜ S = [m s_v − h × s_ω; h × s_v + Ī s_ω]
        r[_G] = m * s0 - hy * s5 + hz * s4
        r[_G + 1] = m * s1 - hz * s3 + hx * s5
        r[_G + 2] = m * s2 - hx * s4 + hy * s3
        r[_G + 3] = hy * s2 - hz * s1 + ixx * s3 + ixy * s4 + ixz * s5
        r[_G + 4] = hz * s0 - hx * s2 + ixy * s3 + iyy * s4 + iyz * s5
        r[_G + 5] = hx * s1 - hy * s0 + ixz * s3 + iyz * s4 + izz * s5
        # Iᶜ Ṡ
        d0 = r[_SD]
        d1 = r[_SD + 1]
        d2 = r[_SD + 2]
        d3 = r[_SD + 3]
        d4 = r[_SD + 4]
        d5 = r[_SD + 5]
        f0 = m * d0 - hy * d5 + hz * d4
        f1 = m * d1 - hz * d3 + hx * d5
        f2 = m * d2 - hx * d4 + hy * d3
        f3 = hy * d2 - hz * d1 + ixx * d3 + ixy * d4 + ixz * d5
        f4 = hz * d0 - hx * d2 + ixy * d3 + iyy * d4 + iyz * d5
        f5 = hx * d1 - hy * d0 + ixz * d3 + iyz * d4 + izz * d5
        # ½ İᶜ S = ½ [−ḣ × s_ω; ḣ × s_v + dĪ s_ω]
        gx = r[_DH]
        gy = r[_DH + 1]
        gz = r[_DH + 2]
        e0 = 0.5 * (gz * s4 - gy * s5)
        e1 = 0.5 * (gx * s5 - gz * s3)
        e2 = 0.5 * (gy * s3 - gx * s4)
        e3 = 0.5 * (gy * s2 - gz * s1 + r[_DI] * s3 + r[_DI + 3] * s4 + r[_DI + 4] * s5)
        e4 = 0.5 * (gz * s0 - gx * s2 + r[_DI + 3] * s3 + r[_DI + 1] * s4 + r[_DI + 5] * s5)
        e5 = 0.5 * (gx * s1 - gy * s0 + r[_DI + 4] * s3 + r[_DI + 5] * s4 + r[_DI + 2] * s5)
        # ½ S ×* hᶜ = ½ [s_ω × h_l; s_ω × h_a + s_v × h_l]
        pl0 = r[_P]
        pl1 = r[_P + 1]
        pl2 = r[_P + 2]
        pa0 = r[_P + 3]
        pa1 = r[_P + 4]
        pa2 = r[_P + 5]
        k0 = 0.5 * (s4 * pl2 - s5 * pl1)
        k1 = 0.5 * (s5 * pl0 - s3 * pl2)
        k2 = 0.5 * (s3 * pl1 - s4 * pl0)
        k3 = 0.5 * (s4 * pa2 - s5 * pa1 + s1 * pl2 - s2 * pl1)
        k4 = 0.5 * (s5 * pa0 - s3 * pa2 + s2 * pl0 - s0 * pl2)
        k5 = 0.5 * (s3 * pa1 - s4 * pa0 + s0 * pl1 - s1 * pl0)
        r[_F] = f0 + e0 + k0
        r[_F + 1] = f1 + e1 + k1
        r[_F + 2] = f2 + e2 + k2
        r[_F + 3] = f3 + e3 + k3
        r[_F + 4] = f4 + e4 + k4
        r[_F + 5] = f5 + e5 + k5
        r[_Q] = e0 - k0
        r[_Q + 1] = e1 - k1
        r[_Q + 2] = e2 - k2
        r[_Q + 3] = e3 - k3
        r[_Q + 4] = e4 - k4
        r[_Q + 5] = e5 - k5

    # Entries: zero off the branches; C_ab = S_a·F_b (a ≼ b), G_a·Ṡ_b + Q_a·S_b (b ≺ a).
    for a in range(n):
        for b in range(n):
            out[a, b] = 0.0
    for b in range(n):
        a = b
        while a >= 0:
            acc = 0.0
            for k in range(6):
                acc += w[a, _S + k] * w[b, _F + k]
            out[a, b] = acc
            a = int(pk[a, PARENT])
    for a in range(n):
        b = int(pk[a, PARENT])
        while b >= 0:
            acc = 0.0
            for k in range(6):
                acc += w[a, _G + k] * w[b, _SD + k] + w[a, _Q + k] * w[b, _S + k]
            out[a, b] = acc
            b = int(pk[b, PARENT])


@batch_kernel
def _coriolis_batch(pk, q, qd, out, nchunks):
    count, n = q.shape
    for c in prange(nchunks):
        rl = np.empty((3, 3))
        pl = np.empty(3)
        t = np.empty((n, 4, 4))
        w = np.empty((n, _W))
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            _coriolis_sample(pk, q[s], qd[s], out[s], t, rl, pl, w)


@njit(types.boolean(PACKED, VECTOR, VECTOR, MATRIX), cache=True)
def _coriolis_one(pk, q, qd, out):
    """The single-state fast path: C into out (n, n); False (nothing written) when q or
    q̇ is not accepted (see ``robodyn._fastpath``)."""
    n = pk.shape[0]
    if not (vector_ok(q, n) and vector_ok(qd, n)):
        return False
    s = np.empty(12 + (16 + _W) * n)
    t, w = scratch_matrices(s, 12, n, 4, 4), scratch_matrix(s, 12 + 16 * n, n, _W)
    _coriolis_sample(pk, q, qd, out, t, scratch_matrix(s, 0, 3, 3), s[9:12], w)
    return True


_CORIOLIS_ONE = entry(_coriolis_one)


def coriolis_matrix(model, q, qd) -> np.ndarray:
    """The Christoffel-symbol Coriolis matrix ``C(q, q̇)`` ``(..., n, n)``.

    ``C_kj = Σ_i c_ijk q̇_i`` with ``c_ijk = ½ (∂B_kj/∂q_i + ∂B_ki/∂q_j − ∂B_ij/∂q_k)``
    of the rigid-body mass matrix B(q) (lecture notes 002), so that ``C q̇`` is the
    vector of Coriolis and centrifugal torques of ``B q̈ + C q̇ + G = τ`` and
    ``Ḃ − 2C`` is skew-symmetric. Row k is joint k's torque (N·m) or force (N); column
    j multiplies q̇_j. Entries coupling joints on different branches of a tree are 0.

    There is no ``actuators=`` option: the reflected rotor inertia N² I_m is constant,
    so it adds nothing to C; the rotors' gyroscopic coupling is neglected (as in the
    lectures). C is the same with and without actuators.

    Args:
        model: the robot.
        q: joint positions ``(n,)`` or a batch ``(..., n)`` (rad, m).
        qd: joint velocities, the same shape as ``q`` (rad/s, m/s).

    Returns:
        ``(..., n, n)`` in N·m·s/rad (N·s/m for prismatic rows/columns), the leading
        axes those of ``q``.

    Algorithm: the body-level factorization ``C = Σ_k J_kᵀ (I_k J̇_k + B_k J_k)`` with
    ``B_k = ½ [(v_k×*) I_k − I_k (v_k×) + (I_k v_k)×̄*]`` (Echeandia & Wensing 2021,
    doi:10.1115/1.4055127), evaluated with subtree sums in O(n·depth) per state; see
    the module docstring for the derivation and why it is the Christoffel C. Spatial
    conventions: ``docs/conventions.md``.
    """
    if (
        type(model) is Model  # robodyn._fastpath: plain float64 vectors (is_vector inlined)
        and type(q) is NDARRAY
        and type(qd) is NDARRAY
        and q.strides == STRIDE
        and qd.strides == STRIDE
        and q.dtype is F64
        and qd.dtype is F64
        and not JIT_DISABLED
    ):
        n = model.n
        c = EMPTY((n, n))
        if _CORIOLIS_ONE(model.packed, q, qd, c):
            return c
    (qs, qds), lead = _validate.states(model, (q, "q"), (qd, "qd"))
    n = model.n
    out = np.empty((qs.shape[0], n, n))
    _coriolis_batch(qs.shape[0], model.packed, qs, qds, out)
    return out.reshape((*lead, n, n))
