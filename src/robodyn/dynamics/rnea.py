"""Inverse dynamic model by the recursive Newton-Euler algorithm (RNEA).

    Γ = B(q) q̈ + C(q, q̇) q̇ + G(q) + [N² I_m q̈ + F_v q̇ + F_s sgn(q̇) + K (q − q_rest)] − Jᵀ h

The bracket is the actuator part (``actuators=True``, the default). The forward
recursion carries each body's spatial velocity and acceleration in its own frame
(gravity enters as a base acceleration −g); the backward recursion sums the bodies'
wrenches into the wrench each joint transmits from its parent, whose projection on
the joint axis is the joint torque. Spatial vectors are ``[linear; angular]``, body
wrenches ``[force; moment about the body-frame origin]`` (docs/conventions.md).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange, types

from .. import _validate
from .._batch import batch_kernel
from .._fastpath import GRAVITY, JIT_DISABLED, PACKED, VECTOR, entry, is_vector, vector_ok
from .._layout import AXIS, COM, INERTIA, KIND, MASS, PARENT
from ..kinematics._kernels import scratch_matrices, scratch_matrix
from ..kinematics.jacobians import check_reference
from ..model import Model
from ._actuators import armature, passive_torque
from ._motion import body_motion


@njit(cache=True)
def rnea_sample(pk, q, qd, qdd, g, fext, use_fext, use_act, tau, f, r, p, v, a):
    """One state: torques into tau (n,), joint wrenches into f (n, 6).

    fext (n, 6): external wrenches on the bodies, body frame (read if use_fext).
    r (n, 3, 3), p (n, 3), v (n, 6), a (n, 6): scratch.
    """
    n = q.shape[0]
    body_motion(pk, q, qd, qdd, g, r, p, v, a)
    for j in range(n):
        v0, v1, v2, w0, w1, w2 = v[j, 0], v[j, 1], v[j, 2], v[j, 3], v[j, 4], v[j, 5]
        a0, a1, a2, b0, b1, b2 = a[j, 0], a[j, 1], a[j, 2], a[j, 3], a[j, 4], a[j, 5]
        # Body wrench f = I a + v ×* (I v) − f_ext, about the body origin.
        m = pk[j, MASS]
        c0, c1, c2 = pk[j, COM], pk[j, COM + 1], pk[j, COM + 2]
        # Momentum: h = m (v + ω × c), L = I_c ω + c × h.
        h0 = m * (v0 + w1 * c2 - w2 * c1)
        h1 = m * (v1 + w2 * c0 - w0 * c2)
        h2 = m * (v2 + w0 * c1 - w1 * c0)
        k0 = pk[j, INERTIA] * w0 + pk[j, INERTIA + 1] * w1 + pk[j, INERTIA + 2] * w2
        k1 = pk[j, INERTIA + 3] * w0 + pk[j, INERTIA + 4] * w1 + pk[j, INERTIA + 5] * w2
        k2 = pk[j, INERTIA + 6] * w0 + pk[j, INERTIA + 7] * w1 + pk[j, INERTIA + 8] * w2
        k0 += c1 * h2 - c2 * h1
        k1 += c2 * h0 - c0 * h2
        k2 += c0 * h1 - c1 * h0
        # I a, the same way.
        e0 = m * (a0 + b1 * c2 - b2 * c1)
        e1 = m * (a1 + b2 * c0 - b0 * c2)
        e2 = m * (a2 + b0 * c1 - b1 * c0)
        n0 = pk[j, INERTIA] * b0 + pk[j, INERTIA + 1] * b1 + pk[j, INERTIA + 2] * b2
        n1 = pk[j, INERTIA + 3] * b0 + pk[j, INERTIA + 4] * b1 + pk[j, INERTIA + 5] * b2
        n2 = pk[j, INERTIA + 6] * b0 + pk[j, INERTIA + 7] * b1 + pk[j, INERTIA + 8] * b2
        n0 += c1 * e2 - c2 * e1
        n1 += c2 * e0 - c0 * e2
        n2 += c0 * e1 - c1 * e0
        # v ×* (h; L) = (ω × h; ω × L + v × h).
        f[j, 0] = e0 + w1 * h2 - w2 * h1
        f[j, 1] = e1 + w2 * h0 - w0 * h2
        f[j, 2] = e2 + w0 * h1 - w1 * h0
        f[j, 3] = n0 + w1 * k2 - w2 * k1 + v1 * h2 - v2 * h1
        f[j, 4] = n1 + w2 * k0 - w0 * k2 + v2 * h0 - v0 * h2
        f[j, 5] = n2 + w0 * k1 - w1 * k0 + v0 * h1 - v1 * h0
        if use_fext:
            for k in range(6):
                f[j, k] -= fext[j, k]
    for j in range(n - 1, -1, -1):
        ux = pk[j, AXIS]
        uy = pk[j, AXIS + 1]
        uz = pk[j, AXIS + 2]
        if pk[j, KIND] == 0.0:
            t = ux * f[j, 3] + uy * f[j, 4] + uz * f[j, 5]
        else:
            t = ux * f[j, 0] + uy * f[j, 1] + uz * f[j, 2]
        if use_act:
            t += armature(pk, j) * qdd[j] + passive_torque(pk, j, q[j], qd[j])
        tau[j] = t
        i = int(pk[j, PARENT])
        if i >= 0:  # f_parent += [R f; R m + p × R f]
            rj = r[j]
            g0 = rj[0, 0] * f[j, 0] + rj[0, 1] * f[j, 1] + rj[0, 2] * f[j, 2]
            g1 = rj[1, 0] * f[j, 0] + rj[1, 1] * f[j, 1] + rj[1, 2] * f[j, 2]
            g2 = rj[2, 0] * f[j, 0] + rj[2, 1] * f[j, 1] + rj[2, 2] * f[j, 2]
            x0, x1, x2 = p[j, 0], p[j, 1], p[j, 2]
            f[i, 0] += g0
            f[i, 1] += g1
            f[i, 2] += g2
            f[i, 3] += rj[0, 0] * f[j, 3] + rj[0, 1] * f[j, 4] + rj[0, 2] * f[j, 5]
            f[i, 3] += x1 * g2 - x2 * g1
            f[i, 4] += rj[1, 0] * f[j, 3] + rj[1, 1] * f[j, 4] + rj[1, 2] * f[j, 5]
            f[i, 4] += x2 * g0 - x0 * g2
            f[i, 5] += rj[2, 0] * f[j, 3] + rj[2, 1] * f[j, 4] + rj[2, 2] * f[j, 5]
            f[i, 5] += x0 * g1 - x1 * g0


@batch_kernel
def _rnea_batch(pk, q, qd, qdd, g, fext, use_fext, use_act, tau, wrenches, keep, nchunks):
    """Batch RNEA; joint wrenches go to ``wrenches`` (N, n, 6) when ``keep``."""
    count, n = q.shape
    for c in prange(nchunks):
        r = np.empty((n, 3, 3))
        p = np.empty((n, 3))
        v = np.empty((n, 6))
        a = np.empty((n, 6))
        f = np.empty((n, 6))
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            fs = wrenches[s] if keep else f
            rnea_sample(
                pk,
                q[s],
                qd[s],
                qdd[s],
                g,
                fext[s if use_fext else 0],
                use_fext,
                use_act,
                tau[s],
                fs,
                r,
                p,
                v,
                a,
            )


# Placeholders for "no external wrench" and "joint wrenches not kept": the kernel never
# touches them then. Writable like the real arrays, so one compiled signature serves.
_NO_FEXT = np.zeros((1, 1, 6))
_NO_WRENCHES = np.zeros((1, 1, 6))


def gravity_vector(model, gravity) -> np.ndarray:
    """The gravity (3,) to use: the model's for ``None``, else a finite (3,) vector (m/s²,
    base frame); anything else (a bool, a scalar, a wrong shape) is a ``ValueError``.
    """
    if gravity is None:
        return model.gravity
    if isinstance(gravity, (bool, np.bool_, str)):
        raise ValueError(
            f"gravity must be None (the model's) or a finite (3,) vector, got {gravity!r}"
        )
    try:
        return _validate.point(gravity, "gravity")
    except (TypeError, ValueError) as exc:
        raise ValueError(
            f"gravity must be None (the model's) or a finite (3,) vector (m/s², base frame): {exc}"
        ) from None


def body_wrenches(model, f_ext, q, lead) -> np.ndarray | None:
    """External wrenches as an (N, n, 6) body-frame array, or None.

    ``f_ext`` is an array (..., n, 6) of body-frame wrenches ``[force; moment about the
    body origin]`` (Pinocchio's convention), or a mapping ``{frame: wrench}`` whose
    wrench (6,) or (..., 6) is **world-aligned at the frame's origin** (an end-effector
    wrench h acting on the robot).
    """
    if f_ext is None:
        return None
    count = q.shape[0]
    n = model.n
    if isinstance(f_ext, dict):
        from ..kinematics.forward import forward_kinematics, frame_pose

        out = np.zeros((count, n, 6))
        if not f_ext:
            return out
        poses = forward_kinematics(model, q)
        for frame, wrench in f_ext.items():
            k = model.frame_index(frame)
            w = _validate.bounded_array(wrench, f"f_ext[{frame!r}]")
            if w.shape[-1:] != (6,) or w.shape[:-1] not in ((), lead):
                raise ValueError(
                    f"f_ext[{frame!r}] must have shape (6,) or {(*lead, 6)}, got {w.shape}"
                )
            w = np.broadcast_to(w, (*lead, 6)).reshape(count, 6)
            b = model.frame_parent[k]
            if b < 0:
                continue  # a wrench on the base moves nothing
            rb = poses[:, b, :3, :3]
            arm = frame_pose(model, q, k)[:, :3, 3] - poses[:, b, :3, 3]  # world axes
            force = np.einsum("sji,sj->si", rb, w[:, :3])
            moment = np.einsum("sji,sj->si", rb, w[:, 3:] + np.cross(arm, w[:, :3]))
            out[:, b, :3] += force
            out[:, b, 3:] += moment
        return out
    w = _validate.bounded_array(f_ext, "f_ext")
    if w.shape != (*lead, n, 6):
        raise ValueError(
            f"f_ext must have shape {(*lead, n, 6)} (one body-frame wrench per body) or be "
            f"a {{frame: wrench}} mapping, got shape {w.shape}"
        )
    return np.ascontiguousarray(w.reshape(count, n, 6))


def _run(model, q, qd, qdd, f_ext, gravity, actuators, keep):
    (qs, qds, qdds), lead = _validate.states(model, (q, "q"), (qd, "qd"), (qdd, "qdd"))
    g = gravity_vector(model, gravity)
    fext = body_wrenches(model, f_ext, qs, lead)
    count = qs.shape[0]
    tau = np.empty((count, model.n))
    wrenches = np.empty((count, model.n, 6)) if keep else _NO_WRENCHES
    _rnea_batch(
        count,
        model.packed,
        qs,
        qds,
        qdds,
        g,
        _NO_FEXT if fext is None else fext,
        fext is not None,
        bool(actuators),
        tau,
        wrenches,
        keep,
    )
    return tau, wrenches, lead


@njit(
    types.Tuple((VECTOR, types.boolean))(PACKED, VECTOR, VECTOR, VECTOR, GRAVITY, types.boolean),
    cache=True,
)
def _rnea_one(pk, q, qd, qdd, g, use_act):
    """The single-state fast path: (tau (n,), ok).

    See ``robodyn._fastpath``: ``ok`` is False when a length is wrong or a value is
    not finite, and the caller then takes the validating path.
    """
    n = pk.shape[0]
    tau = np.empty(n)
    if not (vector_ok(q, n) and vector_ok(qd, n) and vector_ok(qdd, n)):
        return tau, False
    f = np.empty((n, 6))
    r = np.empty((n, 3, 3))
    p = np.empty((n, 3))
    v = np.empty((n, 6))
    a = np.empty((n, 6))
    rnea_sample(pk, q, qd, qdd, g, f, False, use_act, tau, f, r, p, v, a)
    return tau, True


_RNEA_ONE = entry(_rnea_one)


def inverse_dynamics(
    model, q, qd, qdd, *, f_ext=None, gravity=None, actuators: bool = True
) -> np.ndarray:
    """Joint torques Γ ``(..., n)`` (N·m, N) that produce the motion (q, q̇, q̈).

    Args:
        model: the robot.
        q, qd, qdd: joint positions, velocities, accelerations, ``(n,)`` or ``(..., n)``
            with the same leading shape.
        f_ext: external wrenches acting on the robot (see :func:`body_wrenches`): an
            array ``(..., n, 6)`` of body-frame wrenches, or ``{frame: wrench}`` with
            world-aligned wrenches ``[force; moment]`` at the frame origins. Γ then
            includes −Jᵀ h.
        gravity: ``(3,)`` gravity in the base frame (m/s²); default ``model.gravity``.
        actuators: add the actuator terms: reflected rotor inertia N² I_m q̈, viscous
            F_v q̇, Coulomb friction (+F_s+ for q̇ > 0, −F_s− for q̇ < 0, 0 at rest) and
            the joint spring K (q − q_rest).

    A closed chain (:class:`robodyn.closed.ClosedChain`) takes full consistent states
    and returns its actuator torques ``(..., n_a)`` (:func:`robodyn.closed.inverse_dynamics`).

    Examples:
        At rest the torque is the gravity torque, G1 = (m1 lc1 + m2 l1 + m2 lc2) g and
        G2 = m2 lc2 g at q = 0 (lecture 003's 2-link arm, g = 9.81 m/s²):

        >>> import robodyn
        >>> from robodyn import models
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> print(robodyn.inverse_dynamics(arm, [0, 0], [0, 0], [0, 0]).round(6))
        [19.62   4.905]
        >>> robodyn.inverse_dynamics(arm, [[0, 0]] * 5, [[0, 0]] * 5, [[0, 0]] * 5).shape
        (5, 2)
    """
    if type(model) is not Model:
        from ..closed import dynamics as closed

        return closed.inverse_dynamics(
            model, q, qd, qdd, f_ext=f_ext, gravity=gravity, actuators=actuators
        )
    if (
        f_ext is None
        and gravity is None
        and is_vector(q)  # plain float64 vectors: see robodyn._fastpath
        and is_vector(qd)
        and is_vector(qdd)
        and not JIT_DISABLED
    ):
        tau, ok = _RNEA_ONE(model.packed, q, qd, qdd, model.gravity, bool(actuators))
        if ok:
            return tau
    tau, _, lead = _run(model, q, qd, qdd, f_ext, gravity, actuators, False)
    return tau.reshape((*lead, model.n))


def joint_reactions(model, q, qd, qdd, *, f_ext=None, gravity=None, reference="world"):
    """Wrenches ``(..., n, 6)`` ``[force; moment]`` each joint transmits from parent to child.

    The Newton-Euler internal force f_{i-1,i} and moment N_{i-1,i}, rigid-body only
    (the actuator's friction acts inside the joint). ``reference`` has the Jacobians'
    vocabulary and default (docs/conventions.md): ``"world"``: base-aligned axes, moment
    about the joint origin; ``"local"``: the joint's own frame, moment about its origin
    (Pinocchio's ``data.f``); ``"spatial"``: base-aligned axes, moment about the base
    origin (the spatial force, Pinocchio's ``data.of``).
    """
    check_reference(reference)
    _, wrenches, lead = _run(model, q, qd, qdd, f_ext, gravity, False, True)
    if reference != "local":
        from ..kinematics.forward import forward_kinematics

        qs, _ = _validate.state(model, q, "q")
        poses = forward_kinematics(model, qs)
        rot = poses[:, :, :3, :3]
        force = np.einsum("sjab,sjb->sja", rot, wrenches[..., :3])
        moment = np.einsum("sjab,sjb->sja", rot, wrenches[..., 3:])
        if reference == "spatial":
            moment = moment + np.cross(poses[:, :, :3, 3], force)
        wrenches = np.concatenate([force, moment], axis=-1)
    return wrenches.reshape((*lead, model.n, 6))


@njit(types.boolean(PACKED, VECTOR, GRAVITY, VECTOR), cache=True)
def _gravity_one(pk, q, g, tau):
    """The single-state fast path of :func:`gravity_torque`: G(q) into tau (n,); False
    (nothing written) when q is not accepted (see ``robodyn._fastpath``)."""
    n = pk.shape[0]
    if not vector_ok(q, n):
        return False
    w = np.empty(31 * n)  # one allocation, cut into views
    zero = w[:n]  # q̇ = q̈ = 0; the batch path passes zero arrays too
    zero[:] = 0.0
    f, v, a = (
        scratch_matrix(w, n, n, 6),
        scratch_matrix(w, 7 * n, n, 6),
        scratch_matrix(w, 13 * n, n, 6),
    )
    r, p = scratch_matrices(w, 19 * n, n, 3, 3), scratch_matrix(w, 28 * n, n, 3)
    rnea_sample(pk, q, zero, zero, g, f, False, False, tau, f, r, p, v, a)
    return True


_GRAVITY_ONE = entry(_gravity_one)


def gravity_torque(model, q, *, gravity=None) -> np.ndarray:
    """G(q) ``(..., n)``: the lectures' gravity vector, gravity alone (N·m, N).

    The joint springs K (q − q_rest) are not part of G: the torque that holds the robot
    still is ``G(q) + K (q − q_rest)`` (:func:`inverse_dynamics` at q̇ = q̈ = 0).
    Friction, rotor inertia and springs do not depend on gravity, so there is no
    ``actuators=`` option.

    Examples:
        >>> import robodyn
        >>> from robodyn import models
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> print(robodyn.gravity_torque(arm, [0.0, 0.0]).round(6))  # G1, G2 of lecture 003
        [19.62   4.905]
    """
    if type(model) is not Model:
        from ..closed import dynamics as closed

        return closed.gravity_torque(model, q, gravity=gravity)
    if gravity is None and is_vector(q) and not JIT_DISABLED:
        tau = np.empty(model.n)
        if _GRAVITY_ONE(model.packed, q, model.gravity, tau):
            return tau
    qs, lead = _validate.state(model, q, "q")
    zeros = np.zeros_like(qs)
    tau, _, _ = _run(model, qs, zeros, zeros, None, gravity, False, False)
    return tau.reshape((*lead, model.n))


def nonlinear_effects(model, q, qd, *, gravity=None, actuators: bool = True) -> np.ndarray:
    """C(q, q̇) q̇ + G(q) ``(..., n)`` (plus friction and springs with ``actuators``)."""
    if type(model) is not Model:
        from ..closed import dynamics as closed

        return closed.nonlinear_effects(model, q, qd, gravity=gravity, actuators=actuators)
    (qs, qds), lead = _validate.states(model, (q, "q"), (qd, "qd"))
    tau, _, _ = _run(model, qs, qds, np.zeros_like(qs), None, gravity, actuators, False)
    return tau.reshape((*lead, model.n))


def motor_torques(model, tau) -> np.ndarray:
    """Motor-side torques Γ_m = Γ / N ``(..., n)`` through each joint's gear ratio N."""
    if type(model) is not Model:
        from ..closed import dynamics as closed

        return closed.motor_torques(model, tau)
    ts, lead = _validate.state(model, tau, "tau")
    return (ts / model.gear_ratio).reshape((*lead, model.n))
