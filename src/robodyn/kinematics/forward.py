"""Forward kinematics: body poses, frame poses and the centre of mass, in the base frame."""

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
    SHAPE_44,
    STRIDE,
    VECTOR,
    entry,
    vector_ok,
)
from .._layout import COM, MASS
from ..model import Model, tree_of
from ._chain import chain_frame, is_chain
from ._kernels import body_poses, scratch_matrices, scratch_matrix

POSES = types.float64[:, :, ::1]  # (n, 4, 4), C-contiguous
PLACEMENT = PACKED  # a frame's read-only (4, 4) placement has Model.packed's type


@njit(cache=True)
def _fk_sample(pk, q, t, rl, pl):
    """All body poses (n, 4, 4) of one configuration into t, last rows included."""
    n = q.shape[0]
    body_poses(pk, q, n - 1, t, rl, pl)
    for j in range(n):
        t[j, 3, 0] = 0.0
        t[j, 3, 1] = 0.0
        t[j, 3, 2] = 0.0
        t[j, 3, 3] = 1.0


@batch_kernel
def _fk_batch(pk, q, out, nchunks):
    count = q.shape[0]
    for c in prange(nchunks):
        rl = np.empty((3, 3))
        pl = np.empty(3)
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            _fk_sample(pk, q[s], out[s], rl, pl)


@njit(types.boolean(PACKED, VECTOR, POSES), cache=True)
def _fk_one(pk, q, out):
    """The single-state fast path: poses into out (n, 4, 4); False (nothing written)
    when q has the wrong length or a value out of range (see ``robodyn._fastpath``)."""
    if not vector_ok(q, pk.shape[0]):
        return False
    w = np.empty(12)
    _fk_sample(pk, q, out, scratch_matrix(w, 0, 3, 3), w[9:12])
    return True


@njit(cache=True)
def _frame_sample(pk, q, joint, tf, out, rl, pl, t):
    """World pose (4, 4) of a frame at tf (4, 4) on body ``joint`` (−1: base)."""
    if joint < 0:
        for a in range(4):
            for b in range(4):
                out[a, b] = tf[a, b]
        return
    body_poses(pk, q, joint, t, rl, pl)
    for a in range(3):
        r0 = t[joint, a, 0]
        r1 = t[joint, a, 1]
        r2 = t[joint, a, 2]
        for b in range(4):
            out[a, b] = r0 * tf[0, b] + r1 * tf[1, b] + r2 * tf[2, b]
        out[a, 3] += t[joint, a, 3]
        out[3, a] = 0.0
    out[3, 3] = 1.0


@batch_kernel
def _frame_batch(pk, q, joint, tf, out, nchunks):
    count, n = q.shape
    for c in prange(nchunks):
        rl = np.empty((3, 3))
        pl = np.empty(3)
        t = np.empty((n, 4, 4))
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            _frame_sample(pk, q[s], joint, tf, out[s], rl, pl, t)


@njit(types.boolean(PACKED, VECTOR, types.int64, PLACEMENT, MATRIX), cache=True)
def _frame_one(pk, q, joint, tf, out):
    """The single-state fast path: the frame's pose into out (4, 4); False when q is
    not accepted (see ``robodyn._fastpath``)."""
    n = pk.shape[0]
    if not vector_ok(q, n):
        return False
    if joint >= 0 and is_chain(pk, joint):  # ~0.2 µs less (Panda): no (n, 4, 4) poses
        chain_frame(pk, q, joint, tf, out)
        return True
    w = np.empty(12 + 16 * n)
    t = scratch_matrices(w, 12, n, 4, 4)
    _frame_sample(pk, q, joint, tf, out, scratch_matrix(w, 0, 3, 3), w[9:12], t)
    return True


@batch_kernel
def _com_batch(pk, q, out, nchunks):
    count, n = q.shape
    total = 0.0
    for j in range(n):
        total += pk[j, MASS]
    for c in prange(nchunks):
        rl = np.empty((3, 3))
        pl = np.empty(3)
        t = np.empty((n, 4, 4))
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            body_poses(pk, q[s], n - 1, t, rl, pl)
            for a in range(3):
                acc = 0.0
                for j in range(n):
                    acc += pk[j, MASS] * (
                        t[j, a, 3]
                        + t[j, a, 0] * pk[j, COM]
                        + t[j, a, 1] * pk[j, COM + 1]
                        + t[j, a, 2] * pk[j, COM + 2]
                    )
                out[s, a] = acc / total


_FK_ONE, _FRAME_ONE = entry(_fk_one), entry(_frame_one)


def forward_kinematics(model, q) -> np.ndarray:
    """Poses of all bodies in the base frame.

    Args:
        model: the robot.
        q: joint positions ``(n,)`` or a batch ``(..., n)`` (rad, m).

    Returns:
        ``(..., n, 4, 4)`` homogeneous transforms, body ``i``'s frame (= joint ``i``'s
        frame) in base coordinates.

    Examples:
        >>> import numpy as np, robodyn
        >>> from robodyn import models
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> poses = robodyn.forward_kinematics(arm, [0.0, np.pi / 2])
        >>> poses.shape                                  # one 4x4 pose per body
        (2, 4, 4)
        >>> print(poses[1][:3, 3].round(6))              # body 2's origin, at the elbow
        [1. 0. 0.]
    """
    # The fast path (robodyn._fastpath; its is_vector test inlined).
    if (
        type(model) is Model
        and type(q) is NDARRAY
        and q.strides == STRIDE
        and q.dtype is F64
        and not JIT_DISABLED
    ):
        out = EMPTY((model.n, 4, 4))
        if _FK_ONE(model.packed, q, out):
            return out
    if type(model) is not Model:
        model = tree_of(model)
    qs, lead = _validate.state(model, q, "q")
    out = np.empty((qs.shape[0], model.n, 4, 4))
    pk = model.packed
    _fk_batch(qs.shape[0], pk, qs, out)
    return out.reshape((*lead, model.n, 4, 4))


def frame_pose(model, q, frame="tool") -> np.ndarray:
    """Pose ``(..., 4, 4)`` of a named frame (name or index; default ``"tool"``) in the
    base frame. A closed chain's full state gives its tree's frame poses.

    Examples:
        Lecture 003's planar FK, x = l1 cos θ1 + l2 cos(θ1 + θ2), y = l1 sin θ1 + l2 sin(θ1 + θ2):

        >>> import numpy as np, robodyn
        >>> from robodyn import models
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> print(robodyn.frame_pose(arm, [0.0, np.pi / 2]).round(6))
        [[ 0. -1.  0.  1.]
         [ 1.  0.  0.  1.]
         [ 0.  0.  1.  0.]
         [ 0.  0.  0.  1.]]
    """
    # The fast path (robodyn._fastpath, its is_vector test inlined): a plain float64
    # vector and a frame by name or int. Anything it does not take goes the validating way.
    if (
        type(model) is Model
        and type(q) is NDARRAY
        and q.strides == STRIDE
        and q.dtype is F64
        and (type(frame) is str or type(frame) is int)
        and not JIT_DISABLED
    ):
        try:  # [] and unpacking: ~50 ns less than .get and two subscripts
            joint, placement = model._frame_lookup[frame]
        except KeyError:  # not a frame: the validating path names it
            pass
        else:
            out = EMPTY(SHAPE_44)
            if _FRAME_ONE(model.packed, q, joint, placement, out):
                return out
    if type(model) is not Model:
        model = tree_of(model)
    qs, lead = _validate.state(model, q, "q")
    k = model.frame_index(frame)
    pk = model.packed
    out = np.empty((qs.shape[0], 4, 4))
    _frame_batch(qs.shape[0], pk, qs, model.frame_parent[k], model.frame_placement[k], out)
    return out.reshape((*lead, 4, 4))


def center_of_mass(model, q) -> np.ndarray:
    """Position ``(..., 3)`` of the robot's centre of mass (all bodies) in the base frame."""
    if type(model) is not Model:
        model = tree_of(model)
    qs, lead = _validate.state(model, q, "q")
    if not model.mass.sum() > 0:
        raise ValueError(f"model {model.name!r} has zero total mass: no centre of mass")
    pk = model.packed
    out = np.empty((qs.shape[0], 3))
    _com_batch(qs.shape[0], pk, qs, out)
    return out.reshape((*lead, 3))
