"""Geometric Jacobians of frames, points and the bodies' centres of mass.

Rows are ``[linear; angular]`` (Pinocchio's order). The three references
(``docs/conventions.md``):

- ``"world"``: linear velocity of the point and angular velocity, both in base
  coordinates — the textbook geometric Jacobian (Pinocchio's LOCAL_WORLD_ALIGNED);
- ``"local"``: the same two vectors in the frame's own axes (Pinocchio's LOCAL);
- ``"spatial"``: the spatial velocity at the base origin, in base coordinates:
  linear part is the velocity of the body point that coincides with the base origin
  (Pinocchio's WORLD).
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
from .._layout import AXIS, COM, KIND, PARENT
from ..model import Model
from ._chain import chain_jacobian, is_chain, joint_column
from ._kernels import body_poses, scratch_matrices, scratch_matrix

_REFERENCES = {"world": 0, "local": 1, "spatial": 2}
# The one vocabulary of ``reference=`` (Jacobians, their derivatives, joint reactions).
REFERENCES = tuple(_REFERENCES)


def check_reference(reference) -> str:
    """``reference`` if it is one of :data:`REFERENCES`, else a ``ValueError`` naming it."""
    if not isinstance(reference, str) or reference not in _REFERENCES:
        raise ValueError(f"reference must be one of {list(REFERENCES)}, got {reference!r}")
    return reference


@njit(cache=True)
def _columns(pk, t, joint, px, py, pz, ref, rf, out):
    """Fill out (6, n) with the Jacobian of world point (px, py, pz) on body ``joint``."""
    j = joint
    while j >= 0:
        ux = pk[j, AXIS]
        uy = pk[j, AXIS + 1]
        uz = pk[j, AXIS + 2]
        zx = t[j, 0, 0] * ux + t[j, 0, 1] * uy + t[j, 0, 2] * uz
        zy = t[j, 1, 0] * ux + t[j, 1, 1] * uy + t[j, 1, 2] * uz
        zz = t[j, 2, 0] * ux + t[j, 2, 1] * uy + t[j, 2, 2] * uz
        lx, ly, lz, ax, ay, az = joint_column(
            pk[j, KIND] == 0.0, ref, zx, zy, zz, t[j, 0, 3], t[j, 1, 3], t[j, 2, 3], px, py, pz
        )
        if ref == 1:  # into the frame's axes: Rfᵀ v
            out[0, j] = rf[0, 0] * lx + rf[1, 0] * ly + rf[2, 0] * lz
            out[1, j] = rf[0, 1] * lx + rf[1, 1] * ly + rf[2, 1] * lz
            out[2, j] = rf[0, 2] * lx + rf[1, 2] * ly + rf[2, 2] * lz
            out[3, j] = rf[0, 0] * ax + rf[1, 0] * ay + rf[2, 0] * az
            out[4, j] = rf[0, 1] * ax + rf[1, 1] * ay + rf[2, 1] * az
            out[5, j] = rf[0, 2] * ax + rf[1, 2] * ay + rf[2, 2] * az
        else:
            out[0, j] = lx
            out[1, j] = ly
            out[2, j] = lz
            out[3, j] = ax
            out[4, j] = ay
            out[5, j] = az
        j = int(pk[j, PARENT])


@njit(cache=True)
def _jacobian_sample(pk, q, joint, tf, pt, ref, o, rl, pl, t, rf, p):
    """The Jacobian (6, n) of one configuration into o.

    Frame at tf (4, 4) on body ``joint`` (−1: the base, all zero), point pt (3,) in its
    axes, ``ref`` a :data:`_REFERENCES` code; rl (3, 3), pl (3,), t (n, 4, 4),
    rf (3, 3), p (3,) are scratch.
    """
    n = o.shape[1]
    for a in range(6):
        for b in range(n):
            o[a, b] = 0.0
    if joint < 0:
        return
    body_poses(pk, q, joint, t, rl, pl)
    for a in range(3):
        for b in range(3):
            rf[a, b] = (
                t[joint, a, 0] * tf[0, b] + t[joint, a, 1] * tf[1, b] + t[joint, a, 2] * tf[2, b]
            )
    # Point in world coordinates: p_joint + R_joint t_f + R_f pt.
    for a in range(3):
        p[a] = t[joint, a, 3]
        for b in range(3):
            p[a] += t[joint, a, b] * tf[b, 3] + rf[a, b] * pt[b]
    _columns(pk, t, joint, p[0], p[1], p[2], ref, rf, o)


@batch_kernel
def _jacobian_batch(pk, q, joint, tf, pt, ref, out, nchunks):
    count, n = q.shape
    for c in prange(nchunks):
        rl = np.empty((3, 3))
        pl = np.empty(3)
        t = np.empty((n, 4, 4))
        rf = np.empty((3, 3))
        p = np.empty(3)
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            _jacobian_sample(pk, q[s], joint, tf, pt, ref, out[s], rl, pl, t, rf, p)


@njit(types.boolean(PACKED, VECTOR, types.int64, PACKED, types.int64, MATRIX), cache=True)
def _jacobian_one(pk, q, joint, tf, ref, out):
    """The single-state fast path, at the frame's origin: the Jacobian into out (6, n);
    False when q is not accepted (see ``robodyn._fastpath``)."""
    n = pk.shape[0]
    if not vector_ok(q, n):
        return False
    if joint >= 0 and is_chain(pk, joint):  # no (n, 4, 4) poses: robodyn.kinematics._chain
        chain_jacobian(pk, q, joint, tf, ref, out)
        return True
    w = np.empty(27 + 16 * n)
    rl, rf, pl, p, zero = (
        scratch_matrix(w, 0, 3, 3),
        scratch_matrix(w, 9, 3, 3),
        w[18:21],
        w[21:24],
        w[24:27],
    )
    zero[:] = 0.0
    t = scratch_matrices(w, 27, n, 4, 4)
    _jacobian_sample(pk, q, joint, tf, zero, ref, out, rl, pl, t, rf, p)
    return True


_JACOBIAN_ONE = entry(_jacobian_one)


@batch_kernel
def _com_jacobians_batch(pk, q, out, nchunks):
    count, n = q.shape
    for c in prange(nchunks):
        rl = np.empty((3, 3))
        pl = np.empty(3)
        t = np.empty((n, 4, 4))
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            body_poses(pk, q[s], n - 1, t, rl, pl)
            for i in range(n):
                o = out[s, i]
                for a in range(6):
                    for b in range(n):
                        o[a, b] = 0.0
                px = t[i, 0, 3] + t[i, 0, 0] * pk[i, COM] + t[i, 0, 1] * pk[i, COM + 1]
                py = t[i, 1, 3] + t[i, 1, 0] * pk[i, COM] + t[i, 1, 1] * pk[i, COM + 1]
                pz = t[i, 2, 3] + t[i, 2, 0] * pk[i, COM] + t[i, 2, 1] * pk[i, COM + 1]
                px += t[i, 0, 2] * pk[i, COM + 2]
                py += t[i, 1, 2] * pk[i, COM + 2]
                pz += t[i, 2, 2] * pk[i, COM + 2]
                _columns(pk, t, i, px, py, pz, 0, rl, o)


def jacobian(model, q, frame="tool", *, point=None, reference: str = "world") -> np.ndarray:
    """Geometric Jacobian ``(..., 6, n)`` of a frame, rows ``[linear; angular]``.

    Args:
        model: the robot.
        q: joint positions ``(n,)`` or ``(..., n)``.
        frame: a frame name (see ``model.frame_names``) or index; default ``"tool"``
            (every built-in model has one).
        point: optional point ``(3,)`` given in the frame's coordinates (m); the linear
            rows are then that point's velocity. Default: the frame's origin.
        reference: ``"world"`` (base axes at the point; Pinocchio LOCAL_WORLD_ALIGNED),
            ``"local"`` (frame axes at the point; Pinocchio LOCAL) or ``"spatial"``
            (base axes at the base origin; Pinocchio WORLD).

    Columns of joints that do not move the frame are zero.

    A closed chain (:class:`robodyn.closed.ClosedChain`) takes a full consistent state
    and gives the Jacobian in its actuated coordinates, ``(..., 6, n_a)`` = J_tree W
    (the frame's twist for actuated velocities q̇_a; ``robodyn.closed.velocity_map``).

    Examples:
        The linear rows of the planar arm's Jacobian, [[−l1 s1 − l2 s12, −l2 s12],
        [l1 c1 + l2 c12, l2 c12]] at q = (0, π/2):

        >>> import numpy as np, robodyn
        >>> from robodyn import models
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> J = robodyn.jacobian(arm, [0.0, np.pi / 2])
        >>> J.shape
        (6, 2)
        >>> print(J[:2].round(6))
        [[-1. -1.]
         [ 1.  0.]]
    """
    # The fast path (robodyn._fastpath, its is_vector test inlined): one plain float64
    # vector, a frame by name or int, the frame's origin; anything else goes the
    # validating way below.
    if (
        type(model) is Model
        and type(q) is NDARRAY
        and q.strides == STRIDE
        and q.dtype is F64
        and point is None
        and type(reference) is str
        and (type(frame) is str or type(frame) is int)
        and not JIT_DISABLED
    ):
        try:  # [] and unpacking: ~50 ns less than .get and two subscripts
            ref = _REFERENCES[reference]
            joint, placement = model._frame_lookup[frame]
        except KeyError:  # the validating path names the argument
            pass
        else:
            out = EMPTY((6, model.n))
            if _JACOBIAN_ONE(model.packed, q, joint, placement, ref, out):
                return out
    check_reference(reference)
    if type(model) is not Model:
        return _closed_jacobian(model, q, frame, point, reference)
    qs, lead = _validate.state(model, q, "q")
    k = model.frame_index(frame)
    pt = np.zeros(3) if point is None else _validate.point(point, "point")
    pk = model.packed
    out = np.empty((qs.shape[0], 6, model.n))
    _jacobian_batch(
        qs.shape[0],
        pk,
        qs,
        model.frame_parent[k],
        model.frame_placement[k],
        pt,
        _REFERENCES[reference],
        out,
    )
    return out.reshape((*lead, 6, model.n))


def _closed_jacobian(model, q, frame, point, reference):
    from ..closed import assembly, constraints, dynamics

    (qs,), lead = constraints.full_states(model, (q, "q"))
    dynamics.check_consistent(model, qs, what="jacobian")
    wmap = assembly.velocity_map(model, qs)
    jt = jacobian(model.tree, qs, frame, point=point, reference=reference)
    return (jt @ wmap).reshape((*lead, 6, model.n_actuated))


def com_jacobians(model, q) -> np.ndarray:
    """Per-body centre-of-mass Jacobians ``(..., n, 6, n)``.

    Entry ``[..., i, :, :]`` stacks ``J_p^i`` (3, n), the linear velocity of body i's
    CoM, over ``J_o^i`` (3, n), its angular velocity, both in base coordinates — the
    matrices the Lagrange method builds ``B(q) = Σ m_i J_pᵀJ_p + J_oᵀ R I Rᵀ J_o`` from.
    """
    qs, lead = _validate.state(model, q, "q")
    pk = model.packed
    out = np.empty((qs.shape[0], model.n, 6, model.n))
    _com_jacobians_batch(qs.shape[0], pk, qs, out)
    return out.reshape((*lead, model.n, 6, model.n))
