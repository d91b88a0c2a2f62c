"""Scalar pose kernels for the single-state fast paths of a serial chain.

:func:`robodyn.kinematics._kernels.body_poses` keeps every body's pose in an
(n, 4, 4) array a fast path must allocate; along a serial chain (body j's parent is
j − 1) one running pose in registers suffices: ~0.2 µs less a frame_pose, ~0.35 µs a
jacobian (Panda, 7 bodies, measured through the entry points). These kernels
do the same products as ``joint_local`` and ``body_poses`` in the same order, so their
numbers are the same to the last bit (tests/kinematics/test_chain_kernels.py). A pose
is a 12-tuple ``(r00, r01, r02, r10, r11, r12, r20, r21, r22, p0, p1, p2)``: the
rotation row by row, then the position.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .._layout import AXIS, KIND, PARENT, POS, ROT


@njit(cache=True, inline="always")
def is_chain(pk, joint):
    """True when bodies 0..joint form one serial chain (body j's parent is j − 1)."""
    for j in range(joint + 1):
        if pk[j, PARENT] != j - 1:
            return False
    return True


@njit(cache=True, inline="always")
def _rows(pk, j, m00, m01, m02, m10, m11, m12, m20, m21, m22):
    """The placement's rotation times m (3, 3), with the placement's position."""
    b0 = pk[j, ROT]
    b1 = pk[j, ROT + 1]
    b2 = pk[j, ROT + 2]
    r00 = b0 * m00 + b1 * m10 + b2 * m20
    r01 = b0 * m01 + b1 * m11 + b2 * m21
    r02 = b0 * m02 + b1 * m12 + b2 * m22
    b0 = pk[j, ROT + 3]
    b1 = pk[j, ROT + 4]
    b2 = pk[j, ROT + 5]
    r10 = b0 * m00 + b1 * m10 + b2 * m20
    r11 = b0 * m01 + b1 * m11 + b2 * m21
    r12 = b0 * m02 + b1 * m12 + b2 * m22
    b0 = pk[j, ROT + 6]
    b1 = pk[j, ROT + 7]
    b2 = pk[j, ROT + 8]
    r20 = b0 * m00 + b1 * m10 + b2 * m20
    r21 = b0 * m01 + b1 * m11 + b2 * m21
    r22 = b0 * m02 + b1 * m12 + b2 * m22
    return r00, r01, r02, r10, r11, r12, r20, r21, r22, pk[j, POS], pk[j, POS + 1], pk[j, POS + 2]


@njit(cache=True, inline="always")
def local_pose(pk, j, qj):
    """Body j's pose (12-tuple) in its parent's frame at q_j: ``joint_local``'s numbers."""
    ux = pk[j, AXIS]
    uy = pk[j, AXIS + 1]
    uz = pk[j, AXIS + 2]
    if pk[j, KIND] == 0.0:
        if ux == 0.0 and uy == 0.0:  # ±z: joint_local's 12-product case
            c = np.cos(qj)
            s = np.sin(qj) * uz
            b0 = pk[j, ROT]
            b1 = pk[j, ROT + 1]
            r00 = b0 * c + b1 * s
            r01 = b1 * c - b0 * s
            b0 = pk[j, ROT + 3]
            b1 = pk[j, ROT + 4]
            r10 = b0 * c + b1 * s
            r11 = b1 * c - b0 * s
            b0 = pk[j, ROT + 6]
            b1 = pk[j, ROT + 7]
            r20 = b0 * c + b1 * s
            r21 = b1 * c - b0 * s
            return (
                r00, r01, pk[j, ROT + 2], r10, r11, pk[j, ROT + 5],
                r20, r21, pk[j, ROT + 8], pk[j, POS], pk[j, POS + 1], pk[j, POS + 2],
            )  # fmt: skip
        c = np.cos(qj)
        s = np.sin(qj)
        t = 1.0 - c
        return _rows(
            pk,
            j,
            c + t * ux * ux,
            t * ux * uy - s * uz,
            t * ux * uz + s * uy,
            t * ux * uy + s * uz,
            c + t * uy * uy,
            t * uy * uz - s * ux,
            t * ux * uz - s * uy,
            t * uy * uz + s * ux,
            c + t * uz * uz,
        )
    r00 = pk[j, ROT]
    r01 = pk[j, ROT + 1]
    r02 = pk[j, ROT + 2]
    r10 = pk[j, ROT + 3]
    r11 = pk[j, ROT + 4]
    r12 = pk[j, ROT + 5]
    r20 = pk[j, ROT + 6]
    r21 = pk[j, ROT + 7]
    r22 = pk[j, ROT + 8]
    return (
        r00, r01, r02, r10, r11, r12, r20, r21, r22,
        pk[j, POS] + qj * (r00 * ux + r01 * uy + r02 * uz),
        pk[j, POS + 1] + qj * (r10 * ux + r11 * uy + r12 * uz),
        pk[j, POS + 2] + qj * (r20 * ux + r21 * uy + r22 * uz),
    )  # fmt: skip


@njit(cache=True, inline="always")
def compose(t, m):
    """Pose t ∘ m (12-tuples): ``body_poses``' product of a parent's pose t and a local m."""
    t00, t01, t02, t10, t11, t12, t20, t21, t22, t03, t13, t23 = t
    l00, l01, l02, l10, l11, l12, l20, l21, l22, p0, p1, p2 = m
    return (
        t00 * l00 + t01 * l10 + t02 * l20,
        t00 * l01 + t01 * l11 + t02 * l21,
        t00 * l02 + t01 * l12 + t02 * l22,
        t10 * l00 + t11 * l10 + t12 * l20,
        t10 * l01 + t11 * l11 + t12 * l21,
        t10 * l02 + t11 * l12 + t12 * l22,
        t20 * l00 + t21 * l10 + t22 * l20,
        t20 * l01 + t21 * l11 + t22 * l21,
        t20 * l02 + t21 * l12 + t22 * l22,
        t03 + t00 * p0 + t01 * p1 + t02 * p2,
        t13 + t10 * p0 + t11 * p1 + t12 * p2,
        t23 + t20 * p0 + t21 * p1 + t22 * p2,
    )


@njit(cache=True)
def chain_frame(pk, q, joint, tf, out):
    """World pose (4, 4) into out of the frame at tf (4, 4) on body ``joint`` ≥ 0 of a
    serial chain (:func:`is_chain`): ``forward._frame_sample``'s numbers."""
    t = local_pose(pk, 0, q[0])
    for j in range(1, joint + 1):
        t = compose(t, local_pose(pk, j, q[j]))
    for b in range(4):  # rows unrolled: a tuple indexed by a loop variable is slow
        out[0, b] = t[0] * tf[0, b] + t[1] * tf[1, b] + t[2] * tf[2, b]
        out[1, b] = t[3] * tf[0, b] + t[4] * tf[1, b] + t[5] * tf[2, b]
        out[2, b] = t[6] * tf[0, b] + t[7] * tf[1, b] + t[8] * tf[2, b]
        out[3, b] = 0.0
    out[0, 3] += t[9]
    out[1, 3] += t[10]
    out[2, 3] += t[11]
    out[3, 3] = 1.0


@njit(cache=True)
def chain_jacobian(pk, q, joint, tf, ref, out):
    """Jacobian (6, n) into out of the origin of the frame at tf (4, 4) on body
    ``joint`` ≥ 0 of a serial chain, ``ref`` a ``jacobians._REFERENCES`` code:
    ``jacobians._jacobian_sample``'s numbers at point 0. Columns 0..joint first hold
    each joint's world axis z (rows 0..2) and origin o (rows 3..5), no scratch."""
    n = out.shape[1]
    t = local_pose(pk, 0, q[0])
    for j in range(joint + 1):
        if j > 0:
            t = compose(t, local_pose(pk, j, q[j]))
        ux = pk[j, AXIS]
        uy = pk[j, AXIS + 1]
        uz = pk[j, AXIS + 2]
        out[0, j] = t[0] * ux + t[1] * uy + t[2] * uz
        out[1, j] = t[3] * ux + t[4] * uy + t[5] * uz
        out[2, j] = t[6] * ux + t[7] * uy + t[8] * uz
        out[3, j] = t[9]
        out[4, j] = t[10]
        out[5, j] = t[11]
    for j in range(joint + 1, n):
        for a in range(6):
            out[a, j] = 0.0
    rf = _frame_rotation(t, tf)
    # The frame origin p_joint + R_joint t_f (+ R_f·0, kept for the same signed zeros).
    px = t[9] + (t[0] * tf[0, 3] + rf[0] * 0.0)
    px += t[1] * tf[1, 3] + rf[1] * 0.0
    px += t[2] * tf[2, 3] + rf[2] * 0.0
    py = t[10] + (t[3] * tf[0, 3] + rf[3] * 0.0)
    py += t[4] * tf[1, 3] + rf[4] * 0.0
    py += t[5] * tf[2, 3] + rf[5] * 0.0
    pz = t[11] + (t[6] * tf[0, 3] + rf[6] * 0.0)
    pz += t[7] * tf[1, 3] + rf[7] * 0.0
    pz += t[8] * tf[2, 3] + rf[8] * 0.0
    for j in range(joint + 1):
        _column(pk, j, px, py, pz, ref, rf, out)


@njit(cache=True, inline="always")
def _frame_rotation(t, tf):
    """R_joint R_tf as a 9-tuple, row by row (``_jacobian_sample``'s rf)."""
    return (
        t[0] * tf[0, 0] + t[1] * tf[1, 0] + t[2] * tf[2, 0],
        t[0] * tf[0, 1] + t[1] * tf[1, 1] + t[2] * tf[2, 1],
        t[0] * tf[0, 2] + t[1] * tf[1, 2] + t[2] * tf[2, 2],
        t[3] * tf[0, 0] + t[4] * tf[1, 0] + t[5] * tf[2, 0],
        t[3] * tf[0, 1] + t[4] * tf[1, 1] + t[5] * tf[2, 1],
        t[3] * tf[0, 2] + t[4] * tf[1, 2] + t[5] * tf[2, 2],
        t[6] * tf[0, 0] + t[7] * tf[1, 0] + t[8] * tf[2, 0],
        t[6] * tf[0, 1] + t[7] * tf[1, 1] + t[8] * tf[2, 1],
        t[6] * tf[0, 2] + t[7] * tf[1, 2] + t[8] * tf[2, 2],
    )


@njit(cache=True, inline="always")
def _column(pk, j, px, py, pz, ref, rf, out):
    """Column j of the Jacobian from its axis and origin in out[:, j]: ``_columns``."""
    zx = out[0, j]
    zy = out[1, j]
    zz = out[2, j]
    lx, ly, lz, ax, ay, az = joint_column(
        pk[j, KIND] == 0.0, ref, zx, zy, zz, out[3, j], out[4, j], out[5, j], px, py, pz
    )
    if ref == 1:  # into the frame's axes: Rfᵀ v
        out[0, j] = rf[0] * lx + rf[3] * ly + rf[6] * lz
        out[1, j] = rf[1] * lx + rf[4] * ly + rf[7] * lz
        out[2, j] = rf[2] * lx + rf[5] * ly + rf[8] * lz
        out[3, j] = rf[0] * ax + rf[3] * ay + rf[6] * az
        out[4, j] = rf[1] * ax + rf[4] * ay + rf[7] * az
        out[5, j] = rf[2] * ax + rf[5] * ay + rf[8] * az
    else:
        out[0, j] = lx
        out[1, j] = ly
        out[2, j] = lz
        out[3, j] = ax
        out[4, j] = ay
        out[5, j] = az


@njit(cache=True, inline="always")
def joint_column(revolute, ref, zx, zy, zz, ox, oy, oz, px, py, pz):
    """A joint's Jacobian column (linear; angular) in base axes, as six numbers: axis z
    and origin o of the joint in the base frame, p the point (``ref`` 2: the body point
    at the base origin). Revolute: (z × (p − o); z); prismatic: (z; 0)."""
    if revolute:
        if ref == 2:  # velocity of the body point at the base origin
            dx = -ox
            dy = -oy
            dz = -oz
        else:
            dx = px - ox
            dy = py - oy
            dz = pz - oz
        return zy * dz - zz * dy, zz * dx - zx * dz, zx * dy - zy * dx, zx, zy, zz
    return zx, zy, zz, 0.0, 0.0, 0.0
