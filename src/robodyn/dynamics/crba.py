"""The joint-space mass matrix B(q) by the composite rigid body algorithm (CRBA).

For every body, from the leaves inward, the composite inertia of the subtree it carries
is accumulated in the body's frame; column ``i`` of B is the force ``F = I^c_i S_i`` that
subtree needs for a unit acceleration of joint ``i``, carried up the chain of joint
``i``'s ancestors ``j`` and projected on their motion subspaces: ``B[j, i] = S_jᵀ F``.
Entries of joints on different branches are zero. Both triangles are written from the
same number, so B is symmetric to the last bit.

Rigid-body inertias travel as 10 numbers ``(m, h, I_o)``: the mass, the first moment
``h = m c`` and the rotational inertia about the body-frame origin, ``I_o = I_c − m
[c]×²`` (6 entries, symmetric), all in the frame of the body that carries them.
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
from ..kinematics._kernels import joint_local
from ..model import Model
from ._actuators import armature

# Columns of a 10-number rigid-body inertia: mass, first moment m c, inertia about the
# body-frame origin (xx, xy, xz, yy, yz, zz).
_M, _HX, _HY, _HZ, _XX, _XY, _XZ, _YY, _YZ, _ZZ = range(10)


@njit(cache=True)
def body_inertias(pk, out):
    """Each body's ``(m, m c, I_o)`` (see the module docstring) into out (n, 10)."""
    for j in range(pk.shape[0]):
        m = pk[j, MASS]
        cx = pk[j, COM]
        cy = pk[j, COM + 1]
        cz = pk[j, COM + 2]
        out[j, _M] = m
        out[j, _HX] = m * cx
        out[j, _HY] = m * cy
        out[j, _HZ] = m * cz
        # Parallel axis: I_o = I_c + m (|c|² 1 − c cᵀ).
        out[j, _XX] = pk[j, INERTIA] + m * (cy * cy + cz * cz)
        out[j, _XY] = pk[j, INERTIA + 1] - m * cx * cy
        out[j, _XZ] = pk[j, INERTIA + 2] - m * cx * cz
        out[j, _YY] = pk[j, INERTIA + 4] + m * (cx * cx + cz * cz)
        out[j, _YZ] = pk[j, INERTIA + 5] - m * cy * cz
        out[j, _ZZ] = pk[j, INERTIA + 8] + m * (cx * cx + cy * cy)


@njit(cache=True, inline="always")
def _add_to_parent(ic, i, k, r, p):
    """ic[k] += body i's inertia ic[i] re-expressed in frame k (i's pose in k: r, p).

    m' = m, h' = R h + m p, I_o' = R I_o Rᵀ + (2 a·p + m|p|²) 1 − (p aᵀ + a pᵀ) − m p pᵀ
    with a = R h.
    """
    m = ic[i, _M]
    hx = ic[i, _HX]
    hy = ic[i, _HY]
    hz = ic[i, _HZ]
    xx = ic[i, _XX]
    xy = ic[i, _XY]
    xz = ic[i, _XZ]
    yy = ic[i, _YY]
    yz = ic[i, _YZ]
    zz = ic[i, _ZZ]
    r00 = r[0, 0]
    r01 = r[0, 1]
    r02 = r[0, 2]
    r10 = r[1, 0]
    r11 = r[1, 1]
    r12 = r[1, 2]
    r20 = r[2, 0]
    r21 = r[2, 1]
    r22 = r[2, 2]
    px = p[0]
    py = p[1]
    pz = p[2]
    ax = r00 * hx + r01 * hy + r02 * hz
    ay = r10 * hx + r11 * hy + r12 * hz
    az = r20 * hx + r21 * hy + r22 * hz
    # T = R I_o (rows of R times the symmetric I_o), then R I_o Rᵀ = T Rᵀ.
    t00 = r00 * xx + r01 * xy + r02 * xz
    t01 = r00 * xy + r01 * yy + r02 * yz
    t02 = r00 * xz + r01 * yz + r02 * zz
    t10 = r10 * xx + r11 * xy + r12 * xz
    t11 = r10 * xy + r11 * yy + r12 * yz
    t12 = r10 * xz + r11 * yz + r12 * zz
    t20 = r20 * xx + r21 * xy + r22 * xz
    t21 = r20 * xy + r21 * yy + r22 * yz
    t22 = r20 * xz + r21 * yz + r22 * zz
    d = 2.0 * (ax * px + ay * py + az * pz) + m * (px * px + py * py + pz * pz)
    ic[k, _M] += m
    ic[k, _HX] += ax + m * px
    ic[k, _HY] += ay + m * py
    ic[k, _HZ] += az + m * pz
    ic[k, _XX] += t00 * r00 + t01 * r01 + t02 * r02 + d - 2.0 * px * ax - m * px * px
    ic[k, _XY] += t00 * r10 + t01 * r11 + t02 * r12 - px * ay - ax * py - m * px * py
    ic[k, _XZ] += t00 * r20 + t01 * r21 + t02 * r22 - px * az - ax * pz - m * px * pz
    ic[k, _YY] += t10 * r10 + t11 * r11 + t12 * r12 + d - 2.0 * py * ay - m * py * py
    ic[k, _YZ] += t10 * r20 + t11 * r21 + t12 * r22 - py * az - ay * pz - m * py * pz
    ic[k, _ZZ] += t20 * r20 + t21 * r21 + t22 * r22 + d - 2.0 * pz * az - m * pz * pz


@njit(cache=True)
def mass_matrix_sample(pk, q, with_armature, ib, ic, rl, pl, out):
    """B(q) (n, n) of one configuration into ``out``.

    ``ib`` (n, 10): :func:`body_inertias`; scratch: ``ic`` (n, 10) composite inertias,
    ``rl`` (n, 3, 3), ``pl`` (n, 3) the bodies' poses in their parents' frames.
    """
    n = q.shape[0]
    for j in range(n):
        joint_local(pk, j, q[j], rl[j], pl[j])
        for k in range(10):
            ic[j, k] = ib[j, k]
        for k in range(n):
            out[j, k] = 0.0
    for i in range(n - 1, -1, -1):
        ux = pk[i, AXIS]
        uy = pk[i, AXIS + 1]
        uz = pk[i, AXIS + 2]
        m = ic[i, _M]
        hx = ic[i, _HX]
        hy = ic[i, _HY]
        hz = ic[i, _HZ]
        # F = I^c_i S_i = [m v − h × ω; h × v + I_o ω] for S_i = [v; ω].
        if pk[i, KIND] == 0.0:  # revolute: S = [0; u]
            fx = -(hy * uz - hz * uy)
            fy = -(hz * ux - hx * uz)
            fz = -(hx * uy - hy * ux)
            nx = ic[i, _XX] * ux + ic[i, _XY] * uy + ic[i, _XZ] * uz
            ny = ic[i, _XY] * ux + ic[i, _YY] * uy + ic[i, _YZ] * uz
            nz = ic[i, _XZ] * ux + ic[i, _YZ] * uy + ic[i, _ZZ] * uz
            d = ux * nx + uy * ny + uz * nz
        else:  # prismatic: S = [u; 0]
            fx = m * ux
            fy = m * uy
            fz = m * uz
            nx = hy * uz - hz * uy
            ny = hz * ux - hx * uz
            nz = hx * uy - hy * ux
            d = ux * fx + uy * fy + uz * fz
        if with_armature:
            d += armature(pk, i)
        out[i, i] = d
        j = i
        k = int(pk[j, PARENT])
        while k >= 0:
            # Carry F from frame j to its parent k: f' = R f, n' = R n + p × f'.
            r = rl[j]
            p = pl[j]
            gx = r[0, 0] * fx + r[0, 1] * fy + r[0, 2] * fz
            gy = r[1, 0] * fx + r[1, 1] * fy + r[1, 2] * fz
            gz = r[2, 0] * fx + r[2, 1] * fy + r[2, 2] * fz
            mx = r[0, 0] * nx + r[0, 1] * ny + r[0, 2] * nz + p[1] * gz - p[2] * gy
            my = r[1, 0] * nx + r[1, 1] * ny + r[1, 2] * nz + p[2] * gx - p[0] * gz
            mz = r[2, 0] * nx + r[2, 1] * ny + r[2, 2] * nz + p[0] * gy - p[1] * gx
            fx = gx
            fy = gy
            fz = gz
            nx = mx
            ny = my
            nz = mz
            vx = pk[k, AXIS]
            vy = pk[k, AXIS + 1]
            vz = pk[k, AXIS + 2]
            if pk[k, KIND] == 0.0:
                b = vx * nx + vy * ny + vz * nz
            else:
                b = vx * fx + vy * fy + vz * fz
            out[k, i] = b
            out[i, k] = b
            j = k
            k = int(pk[j, PARENT])
        k = int(pk[i, PARENT])
        if k >= 0:
            _add_to_parent(ic, i, k, rl[i], pl[i])


@batch_kernel
def _mass_matrix_batch(pk, q, with_armature, out, nchunks):
    count, n = q.shape
    ib = np.empty((n, 10))
    body_inertias(pk, ib)
    for c in prange(nchunks):
        ic = np.empty((n, 10))
        rl = np.empty((n, 3, 3))
        pl = np.empty((n, 3))
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            mass_matrix_sample(pk, q[s], with_armature, ib, ic, rl, pl, out[s])


@njit(types.boolean(PACKED, VECTOR, types.boolean, MATRIX), cache=True)
def _mass_matrix_one(pk, q, with_armature, out):
    """The single-state fast path: B into out (n, n); False (nothing written) when q is
    not accepted (see ``robodyn._fastpath``)."""
    n = pk.shape[0]
    if not vector_ok(q, n):
        return False
    # Four allocations measured ~0.08 µs faster here than views of one (the reshapes).
    ib = np.empty((n, 10))
    body_inertias(pk, ib)
    rl, pl = np.empty((n, 3, 3)), np.empty((n, 3))
    mass_matrix_sample(pk, q, with_armature, ib, np.empty((n, 10)), rl, pl, out)
    return True


_MASS_MATRIX_ONE = entry(_mass_matrix_one)


def mass_matrix(model, q, *, actuators: bool = True) -> np.ndarray:
    """The joint-space inertia matrix B(q), by the composite rigid body algorithm.

    Args:
        model: the robot (chains and trees).
        q: joint positions ``(n,)`` or a batch ``(..., n)`` (rad for revolute, m for
            prismatic joints).
        actuators: add each motor's reflected rotor inertia, the armature N² I_m
            (``model.armature``), to the diagonal (as Pinocchio does with
            ``model.armature``). ``False``: the rigid bodies alone.

    Returns:
        ``(..., n, n)`` symmetric positive definite B(q): kg·m² between revolute joints,
        kg between prismatic ones, kg·m between the two, such that the kinetic energy is
        ``½ q̇ᵀ B q̇`` (``robodyn.dynamics.energy.kinetic_energy``). Entries of two joints
        on different branches of a tree are 0.

    A closed chain gives its mass matrix in the actuated coordinates, Wᵀ B W
    ``(..., n_a, n_a)`` (:func:`robodyn.closed.mass_matrix`).

    Examples:
        Lecture 003's H at q = 0 (uniform rods, I = m l²/12): H11 = I1 + m1 lc1² + I2 +
        m2 (l1² + lc2² + 2 l1 lc2) = 8/3, H12 = I2 + m2 (lc2² + l1 lc2) = 5/6, H22 = 1/3:

        >>> import robodyn
        >>> from robodyn import models
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> print(robodyn.mass_matrix(arm, [0.0, 0.0]).round(4))
        [[2.6667 0.8333]
         [0.8333 0.3333]]
    """
    if type(model) is not Model:
        from ..closed import dynamics as closed

        return closed.mass_matrix(model, q, actuators=actuators)
    # The fast path (robodyn._fastpath, its is_vector test inlined).
    if type(q) is NDARRAY and q.strides == STRIDE and q.dtype is F64 and not JIT_DISABLED:
        n = model.n
        b = EMPTY((n, n))
        on = actuators if type(actuators) is bool else bool(actuators)
        if _MASS_MATRIX_ONE(model.packed, q, on, b):
            return b
    qs, lead = _validate.state(model, q, "q")
    n = model.n
    out = np.empty((qs.shape[0], n, n))
    _mass_matrix_batch(qs.shape[0], model.packed, qs, bool(actuators), out)
    return out.reshape((*lead, n, n))
