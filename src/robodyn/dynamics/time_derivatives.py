"""Time derivatives τ̇, τ̈ of the rigid-body inverse dynamics along a motion.

    τ(t) = B(q) q̈ + C(q, q̇) q̇ + G(q),   evaluated along q(t)

Method: the recursive Newton-Euler algorithm of :mod:`robodyn.dynamics.rnea` run in
Taylor mode. Every scalar of the recursion (joint rotations and positions, spatial
velocities and accelerations, body wrenches, joint torques) is carried with its first
two time derivatives ``x⁽⁰⁾, x⁽¹⁾, x⁽²⁾``; sums add order by order and every product
follows Leibniz's rule ``(xy)⁽²⁾ = x⁽²⁾y + 2x⁽¹⁾y⁽¹⁾ + xy⁽²⁾``. The recursion is
bilinear in those scalars apart from cos q and sin q, whose derivatives come from
q̇, q̈ by the chain rule, so the result is exact (to rounding): no finite differences.
The inputs at an instant are q, q̇, q̈, q⁽³⁾, q⁽⁴⁾: q carries (q, q̇, q̈), q̇ carries
(q̇, q̈, q⁽³⁾), q̈ carries (q̈, q⁽³⁾, q⁽⁴⁾). Cost: about six RNEAs (Panda, one thread:
3.7 µs a sample in a batch against 0.58 µs for ``inverse_dynamics``).

Arrays with a Taylor axis put it first: a vector is ``x[k, c]`` (order k, component
c), a rotation ``r[k, a, b]``. Spatial vectors are ``[linear; angular]`` in each
body's own frame, wrenches ``[force; moment about the body origin]`` (as in rnea.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from .. import _validate
from .._batch import batch_kernel
from .._layout import AXIS, COM, INERTIA, KIND, MASS, PARENT, POS, ROT
from .rnea import gravity_vector

__all__ = ["TorqueRates", "torque_rates"]

_CLOSED = (
    "the time derivatives of the inverse dynamics are computed for open chains only; "
    "differentiate robodyn.closed.inverse_dynamics along the motion instead"
)


@dataclass(frozen=True)
class TorqueRates:
    """Rigid-body joint torques and their time derivatives, each shaped like q ``(..., n)``.

    ``tau`` (N·m, N for prismatic joints), ``taud`` = dτ/dt (N·m/s, N/s) and
    ``taudd`` = d²τ/dt² (N·m/s², N/s²).
    """

    tau: np.ndarray
    taud: np.ndarray
    taudd: np.ndarray


# Leibniz's rule to order 2, written out: (xy)⁽⁰⁾ = x₀y₀, (xy)⁽¹⁾ = x₁y₀ + x₀y₁,
# (xy)⁽²⁾ = x₂y₀ + 2x₁y₁ + x₀y₂ (index = order). The helpers read all their inputs
# into locals before writing: an output may then alias nothing and the compiler
# need not reload inputs after each store.
@njit(cache=True, inline="always")
def _cross(a0, a1, a2, b0, b1, b2):
    """The 3-vector a × b."""
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@njit(cache=True, inline="always")
def _cross_acc(x, y, out):
    """out⁽ᵏ⁾ += (x × y)⁽ᵏ⁾, k = 0, 1, 2; x, y, out (3, 3) [order, component]."""
    x00, x01, x02 = x[0, 0], x[0, 1], x[0, 2]
    x10, x11, x12 = x[1, 0], x[1, 1], x[1, 2]
    x20, x21, x22 = x[2, 0], x[2, 1], x[2, 2]
    y00, y01, y02 = y[0, 0], y[0, 1], y[0, 2]
    y10, y11, y12 = y[1, 0], y[1, 1], y[1, 2]
    y20, y21, y22 = y[2, 0], y[2, 1], y[2, 2]
    a0, a1, a2 = _cross(x00, x01, x02, y00, y01, y02)
    b0, b1, b2 = _cross(x10, x11, x12, y00, y01, y02)
    c0, c1, c2 = _cross(x00, x01, x02, y10, y11, y12)
    d0, d1, d2 = _cross(x20, x21, x22, y00, y01, y02)
    e0, e1, e2 = _cross(x10, x11, x12, y10, y11, y12)
    f0, f1, f2 = _cross(x00, x01, x02, y20, y21, y22)
    out[0, 0] += a0
    out[0, 1] += a1
    out[0, 2] += a2
    out[1, 0] += b0 + c0
    out[1, 1] += b1 + c1
    out[1, 2] += b2 + c2
    out[2, 0] += d0 + 2.0 * e0 + f0
    out[2, 1] += d1 + 2.0 * e1 + f1
    out[2, 2] += d2 + 2.0 * e2 + f2


@njit(cache=True, inline="always")
def _rot_acc(r, x, out, transpose):
    """out⁽ᵏ⁾ += (R x)⁽ᵏ⁾ (or (Rᵀ x)⁽ᵏ⁾); r (3, 3, 3) [order, row, col], x, out (3, 3)."""
    x00, x01, x02 = x[0, 0], x[0, 1], x[0, 2]
    x10, x11, x12 = x[1, 0], x[1, 1], x[1, 2]
    x20, x21, x22 = x[2, 0], x[2, 1], x[2, 2]
    for a in range(3):  # output component a
        if transpose:
            r00, r01, r02 = r[0, 0, a], r[0, 1, a], r[0, 2, a]
            r10, r11, r12 = r[1, 0, a], r[1, 1, a], r[1, 2, a]
            r20, r21, r22 = r[2, 0, a], r[2, 1, a], r[2, 2, a]
        else:
            r00, r01, r02 = r[0, a, 0], r[0, a, 1], r[0, a, 2]
            r10, r11, r12 = r[1, a, 0], r[1, a, 1], r[1, a, 2]
            r20, r21, r22 = r[2, a, 0], r[2, a, 1], r[2, a, 2]
        o0 = r00 * x00 + r01 * x01 + r02 * x02
        o1 = r10 * x00 + r11 * x01 + r12 * x02 + r00 * x10 + r01 * x11 + r02 * x12
        o2 = r20 * x00 + r21 * x01 + r22 * x02 + r00 * x20 + r01 * x21 + r02 * x22
        o2 += 2.0 * (r10 * x10 + r11 * x11 + r12 * x12)
        out[0, a] += o0
        out[1, a] += o1
        out[2, a] += o2


@njit(cache=True, inline="always")
def _axis_cross_acc(pk, j, w, s, out):
    """out⁽ᵏ⁾ += ((w × u) s)⁽ᵏ⁾ for joint j's constant axis u; w (3, 3), s (3,) a scalar."""
    u0, u1, u2 = pk[j, AXIS], pk[j, AXIS + 1], pk[j, AXIS + 2]
    a0, a1, a2 = _cross(w[0, 0], w[0, 1], w[0, 2], u0, u1, u2)
    b0, b1, b2 = _cross(w[1, 0], w[1, 1], w[1, 2], u0, u1, u2)
    c0, c1, c2 = _cross(w[2, 0], w[2, 1], w[2, 2], u0, u1, u2)
    t0, t1, t2 = s[0], s[1], s[2]
    out[0, 0] += a0 * t0
    out[0, 1] += a1 * t0
    out[0, 2] += a2 * t0
    out[1, 0] += b0 * t0 + a0 * t1
    out[1, 1] += b1 * t0 + a1 * t1
    out[1, 2] += b2 * t0 + a2 * t1
    out[2, 0] += c0 * t0 + 2.0 * b0 * t1 + a0 * t2
    out[2, 1] += c1 * t0 + 2.0 * b1 * t1 + a1 * t2
    out[2, 2] += c2 * t0 + 2.0 * b2 * t1 + a2 * t2


@njit(cache=True)
def _joint_taylor(pk, j, qj, r, p):
    """Body j's pose in its parent and its two time derivatives.

    qj (3,): (q, q̇, q̈) of joint j; into r (3, 3, 3) [order, row, col] and p (3, 3).
    Revolute: R = R_p (c I + s [u]× + (1 − c) u uᵀ), p constant; prismatic: R = R_p,
    p = p_p + R_p u q.
    """
    ux, uy, uz = pk[j, AXIS], pk[j, AXIS + 1], pk[j, AXIS + 2]
    if pk[j, KIND] == 0.0:
        # R⁽ᵏ⁾ = c⁽ᵏ⁾ R_p (I − u uᵀ) + s⁽ᵏ⁾ R_p [u]× (+ R_p u uᵀ at k = 0).
        c0, s0 = np.cos(qj[0]), np.sin(qj[0])
        c1, s1 = -s0 * qj[1], c0 * qj[1]
        c2, s2 = -c0 * qj[1] * qj[1] - s0 * qj[2], -s0 * qj[1] * qj[1] + c0 * qj[2]
        for e in range(3):
            p0, p1, p2 = pk[j, ROT + 3 * e], pk[j, ROT + 3 * e + 1], pk[j, ROT + 3 * e + 2]
            pu = p0 * ux + p1 * uy + p2 * uz
            c0e, c1e, c2e = pu * ux, pu * uy, pu * uz  # row e of R_p u uᵀ
            a0, a1, a2 = p0 - c0e, p1 - c1e, p2 - c2e  # of R_p (I − u uᵀ)
            k0, k1, k2 = p1 * uz - p2 * uy, p2 * ux - p0 * uz, p0 * uy - p1 * ux  # R_p [u]×
            r[0, e, 0] = c0 * a0 + s0 * k0 + c0e
            r[0, e, 1] = c0 * a1 + s0 * k1 + c1e
            r[0, e, 2] = c0 * a2 + s0 * k2 + c2e
            r[1, e, 0] = c1 * a0 + s1 * k0
            r[1, e, 1] = c1 * a1 + s1 * k1
            r[1, e, 2] = c1 * a2 + s1 * k2
            r[2, e, 0] = c2 * a0 + s2 * k0
            r[2, e, 1] = c2 * a1 + s2 * k1
            r[2, e, 2] = c2 * a2 + s2 * k2
            p[0, e] = pk[j, POS + e]
            p[1, e] = 0.0
            p[2, e] = 0.0
    else:
        r[1:] = 0.0
        for a in range(3):
            for b in range(3):
                r[0, a, b] = pk[j, ROT + 3 * a + b]
            ra = (
                pk[j, ROT + 3 * a] * ux + pk[j, ROT + 3 * a + 1] * uy + pk[j, ROT + 3 * a + 2] * uz
            )
            for k in range(3):
                p[k, a] = ra * qj[k]
            p[0, a] += pk[j, POS + a]


# Planes of the motion workspace ``mo`` (6, n, 3, 3) [quantity, body, order, component]:
# each body's velocity (linear, angular), acceleration (linear, angular) and wrench
# (force, moment), in its own frame; every mo[X, j] is a C-contiguous (3, 3).
VL, VW, AL, AW, FL, FM = 0, 1, 2, 3, 4, 5


@njit(cache=True)
def _forward(pk, qt, dqt, ddqt, g, r, p, mo, lv, la):
    """Taylor-mode forward recursion (``rnea.body_motion``) into mo's VL..AW planes and
    r (n, 3, 3, 3), p (n, 3, 3); qt, dqt, ddqt (n, 3): the joints' Taylor triples of
    q, q̇, q̈; lv, la (3, 3) scratch."""
    n = qt.shape[0]
    for j in range(n):
        _joint_taylor(pk, j, qt[j], r[j], p[j])
        i = int(pk[j, PARENT])
        v, w, a, b = mo[VL, j], mo[VW, j], mo[AL, j], mo[AW, j]
        v[:] = 0.0
        w[:] = 0.0
        a[:] = 0.0
        b[:] = 0.0
        if i < 0:
            lv[:] = 0.0
            la[:] = 0.0
            for c in range(3):
                la[0, c] = -g[c]  # gravity as a constant base acceleration
        else:  # the parent's motion at this body's origin, then in this body's axes
            lv[:] = mo[VL, i]
            la[:] = mo[AL, i]
            _cross_acc(mo[VW, i], p[j], lv)
            _cross_acc(mo[AW, i], p[j], la)
            _rot_acc(r[j], mo[VW, i], w, True)
            _rot_acc(r[j], mo[AW, i], b, True)
        _rot_acc(r[j], lv, v, True)
        _rot_acc(r[j], la, a, True)
        if pk[j, KIND] == 0.0:  # S = [0; u]: ω += u q̇, α += u q̈ + (ω × u) q̇, a += (v × u) q̇
            _add_axis(pk, j, dqt[j], w)
            _add_axis(pk, j, ddqt[j], b)
            _axis_cross_acc(pk, j, w, dqt[j], b)
            _axis_cross_acc(pk, j, v, dqt[j], a)
        else:  # S = [u; 0]: v += u q̇, a += u q̈ + (ω × u) q̇
            _add_axis(pk, j, dqt[j], v)
            _add_axis(pk, j, ddqt[j], a)
            _axis_cross_acc(pk, j, w, dqt[j], a)


@njit(cache=True, inline="always")
def _add_axis(pk, j, s, out):
    """out⁽ᵏ⁾ += u s⁽ᵏ⁾ for joint j's axis u and a Taylor scalar s (3,)."""
    for k in range(3):
        out[k, 0] += pk[j, AXIS] * s[k]
        out[k, 1] += pk[j, AXIS + 1] * s[k]
        out[k, 2] += pk[j, AXIS + 2] * s[k]


@njit(cache=True)
def _momentum(pk, j, lin_in, ang_in, lin, ang):
    """Body j's inertia times the Taylor motion (lin_in; ang_in) (3, 3) each:
    lin = m (x_lin + x_ang × c), ang = I_c x_ang + c × lin (about the body origin);
    the inertia is constant, so each order is mapped on its own."""
    m = pk[j, MASS]
    c0, c1, c2 = pk[j, COM], pk[j, COM + 1], pk[j, COM + 2]
    for k in range(3):
        w0, w1, w2 = ang_in[k, 0], ang_in[k, 1], ang_in[k, 2]
        h0 = m * (lin_in[k, 0] + w1 * c2 - w2 * c1)
        h1 = m * (lin_in[k, 1] + w2 * c0 - w0 * c2)
        h2 = m * (lin_in[k, 2] + w0 * c1 - w1 * c0)
        lin[k, 0], lin[k, 1], lin[k, 2] = h0, h1, h2
        for e in range(3):
            b = INERTIA + 3 * e
            ang[k, e] = pk[j, b] * w0 + pk[j, b + 1] * w1 + pk[j, b + 2] * w2
        ang[k, 0] += c1 * h2 - c2 * h1
        ang[k, 1] += c2 * h0 - c0 * h2
        ang[k, 2] += c0 * h1 - c1 * h0


@njit(cache=True)
def _wrenches(pk, mo, h, lm):
    """Body wrenches f = I a + v ×* (I v) with their derivatives into mo's FL, FM
    planes; h, lm (3, 3) scratch (the momentum)."""
    n = mo.shape[1]
    for j in range(n):
        v, w, f, m = mo[VL, j], mo[VW, j], mo[FL, j], mo[FM, j]
        _momentum(pk, j, v, w, h, lm)
        _momentum(pk, j, mo[AL, j], mo[AW, j], f, m)
        _cross_acc(w, h, f)  # ω × h
        _cross_acc(w, lm, m)  # ω × L
        _cross_acc(v, h, m)  # v × h


@njit(cache=True)
def torque_rates_sample(pk, q, qd, qdd, q3, q4, g, out, ws):
    """One state: τ, τ̇, τ̈ into out (3, n) [order, joint].

    q, qd, qdd, q3, q4 (n,): the motion's derivatives 0..4 at the instant; g (3,);
    ws: the scratch of :func:`_workspace`.
    """
    n = q.shape[0]
    taylor, r, p, mo, small = ws
    qt, dqt, ddqt = taylor[0], taylor[1], taylor[2]
    for j in range(n):
        qt[j, 0], qt[j, 1], qt[j, 2] = q[j], qd[j], qdd[j]
        dqt[j, 0], dqt[j, 1], dqt[j, 2] = qd[j], qdd[j], q3[j]
        ddqt[j, 0], ddqt[j, 1], ddqt[j, 2] = qdd[j], q3[j], q4[j]
    _forward(pk, qt, dqt, ddqt, g, r, p, mo, small[0], small[1])
    _wrenches(pk, mo, small[0], small[1])
    rf = small[2]
    for j in range(n - 1, -1, -1):
        f = mo[FM, j] if pk[j, KIND] == 0.0 else mo[FL, j]  # revolute: the moment
        for k in range(3):
            out[k, j] = pk[j, AXIS] * f[k, 0] + pk[j, AXIS + 1] * f[k, 1]
            out[k, j] += pk[j, AXIS + 2] * f[k, 2]
        i = int(pk[j, PARENT])
        if i >= 0:  # f_parent += [R f; R m + p × R f]
            rf[:] = 0.0
            _rot_acc(r[j], mo[FL, j], rf, False)
            fl = mo[FL, i]
            for k in range(3):
                fl[k, 0] += rf[k, 0]
                fl[k, 1] += rf[k, 1]
                fl[k, 2] += rf[k, 2]
            _rot_acc(r[j], mo[FM, j], mo[FM, i], False)
            _cross_acc(p[j], rf, mo[FM, i])


@njit(cache=True)
def _workspace(n):
    """Scratch for :func:`torque_rates_sample`, allocated once per thread."""
    return (
        np.empty((3, n, 3)),
        np.empty((n, 3, 3, 3)),
        np.empty((n, 3, 3)),
        np.empty((6, n, 3, 3)),
        np.empty((3, 3, 3)),
    )


@batch_kernel
def _torque_rates_batch(pk, q, qd, qdd, q3, q4, g, out, nchunks):
    """Batch: out (3, N, n) [order, sample, joint] from the (N, n) derivatives."""
    count = q.shape[0]
    n = q.shape[1]
    for c in prange(nchunks):
        ws = _workspace(n)
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            torque_rates_sample(pk, q[s], qd[s], qdd[s], q3[s], q4[s], g, out[:, s], ws)


def torque_rates(model, q, qd, qdd, qddd, qdddd, *, gravity=None) -> TorqueRates:
    """τ, τ̇, τ̈ of the rigid-body inverse dynamics along a motion (:class:`TorqueRates`).

    τ = B(q) q̈ + C(q, q̇) q̇ + G(q): bodies and gravity only, **no actuator terms** (no
    rotor inertia, friction or joint springs: ``inverse_dynamics(..., actuators=False)``),
    and no external wrenches. τ̇ and τ̈ are its exact first and second time derivatives
    along any motion q(t) whose derivatives at this instant are the arguments.

    Args:
        model: an open-chain robot (a tree; revolute and prismatic joints).
        q, qd, qdd, qddd, qdddd: joint positions, velocities, accelerations, jerks and
            snaps, ``(n,)`` or ``(..., n)`` with one leading shape (rad, rad/s, ... or
            m, m/s, ...).
        gravity: ``(3,)`` gravity in the base frame (m/s²); default ``model.gravity``.

    Returns ``TorqueRates(tau, taud, taudd)``, each ``(..., n)`` (N·m, N·m/s, N·m/s²;
    N, N/s, N/s² for prismatic joints). A closed chain is refused (``ValueError``).
    """
    _validate.open_chain(model, "torque_rates", _CLOSED)
    flats, lead = _validate.states(
        model, (q, "q"), (qd, "qd"), (qdd, "qdd"), (qddd, "qddd"), (qdddd, "qdddd")
    )
    g = gravity_vector(model, gravity)
    count = flats[0].shape[0]
    out = np.empty((3, count, model.n))  # each out[k] a C-contiguous result
    _torque_rates_batch(count, model.packed, *flats, g, out)
    shape = (*lead, model.n)
    return TorqueRates(*(out[k].reshape(shape) for k in range(3)))
