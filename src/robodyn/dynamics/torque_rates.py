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
(q̇, q̈, q⁽³⁾), q̈ carries (q̈, q⁽³⁾, q⁽⁴⁾). Cost: about four RNEAs.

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


@njit(cache=True, inline="always")
def _weight(k, i):
    """Leibniz weight of x⁽ⁱ⁾ y⁽ᵏ⁻ⁱ⁾ in (xy)⁽ᵏ⁾, k <= 2: the binomial C(k, i)."""
    return 2.0 if k == 2 and i == 1 else 1.0


@njit(cache=True)
def _cross_acc(x, y, out):
    """out⁽ᵏ⁾ += (x × y)⁽ᵏ⁾, k = 0, 1, 2; x, y, out (3, 3) [order, component]."""
    for k in range(3):  # out must not alias x or y
        for i in range(k + 1):
            c = _weight(k, i)
            x0, x1, x2 = x[i, 0], x[i, 1], x[i, 2]
            y0, y1, y2 = y[k - i, 0], y[k - i, 1], y[k - i, 2]
            out[k, 0] += c * (x1 * y2 - x2 * y1)
            out[k, 1] += c * (x2 * y0 - x0 * y2)
            out[k, 2] += c * (x0 * y1 - x1 * y0)


@njit(cache=True)
def _rot_acc(r, x, out, transpose):
    """out⁽ᵏ⁾ += (R x)⁽ᵏ⁾ (or (Rᵀ x)⁽ᵏ⁾); r (3, 3, 3), x, out (3, 3) [order, ...]."""
    for k in range(3):
        for i in range(k + 1):
            c = _weight(k, i)
            ri = r[i]
            xk = x[k - i]
            for a in range(3):
                if transpose:
                    s = ri[0, a] * xk[0] + ri[1, a] * xk[1] + ri[2, a] * xk[2]
                else:
                    s = ri[a, 0] * xk[0] + ri[a, 1] * xk[1] + ri[a, 2] * xk[2]
                out[k, a] += c * s


@njit(cache=True)
def _axis_cross_acc(pk, j, w, s, out):
    """out⁽ᵏ⁾ += ((w × u) s)⁽ᵏ⁾ for joint j's constant axis u; w (3, 3), s (3,) a scalar."""
    ux, uy, uz = pk[j, AXIS], pk[j, AXIS + 1], pk[j, AXIS + 2]
    for k in range(3):
        for i in range(k + 1):
            c = _weight(k, i) * s[k - i]
            out[k, 0] += c * (w[i, 1] * uz - w[i, 2] * uy)
            out[k, 1] += c * (w[i, 2] * ux - w[i, 0] * uz)
            out[k, 2] += c * (w[i, 0] * uy - w[i, 1] * ux)


@njit(cache=True)
def _joint_taylor(pk, j, qj, r, p):
    """Body j's pose in its parent and its two time derivatives.

    qj (3,): (q, q̇, q̈) of joint j; into r (3, 3, 3) [order, row, col] and p (3, 3).
    Revolute: R = R_p (c I + s [u]× + (1 − c) u uᵀ), p constant; prismatic: R = R_p,
    p = p_p + R_p u q.
    """
    ux, uy, uz = pk[j, AXIS], pk[j, AXIS + 1], pk[j, AXIS + 2]
    r[:] = 0.0
    p[:] = 0.0
    if pk[j, KIND] == 0.0:
        c0, s0 = np.cos(qj[0]), np.sin(qj[0])
        cs = (c0, -s0 * qj[1], -c0 * qj[1] * qj[1] - s0 * qj[2])
        ss = (s0, c0 * qj[1], -s0 * qj[1] * qj[1] + c0 * qj[2])
        u = (ux, uy, uz)
        skew = ((0.0, -uz, uy), (uz, 0.0, -ux), (-uy, ux, 0.0))
        for k in range(3):
            ck, sk = cs[k], ss[k]
            for a in range(3):
                for b in range(3):
                    # (1 − c)⁽ᵏ⁾ is 1 − c at k = 0 and −c⁽ᵏ⁾ after.
                    m = sk * skew[a][b] - ck * u[a] * u[b]
                    if a == b:
                        m += ck
                    if k == 0:
                        m += u[a] * u[b]
                    for e in range(3):
                        r[k, e, b] += pk[j, ROT + 3 * e + a] * m
        for a in range(3):
            p[0, a] = pk[j, POS + a]
    else:
        for a in range(3):
            for b in range(3):
                r[0, a, b] = pk[j, ROT + 3 * a + b]
            ra = (
                pk[j, ROT + 3 * a] * ux + pk[j, ROT + 3 * a + 1] * uy + pk[j, ROT + 3 * a + 2] * uz
            )
            for k in range(3):
                p[k, a] = ra * qj[k]
            p[0, a] += pk[j, POS + a]


@njit(cache=True)
def _forward(pk, qt, dqt, ddqt, g, r, p, v, a, lv, la):
    """Taylor-mode forward recursion (rnea.body_motion): r (n, 3, 3, 3), p (n, 3, 3),
    v, a (n, 3, 6) [body, order, component]; qt, dqt, ddqt (n, 3) the joints' Taylor
    triples of q, q̇, q̈; lv, la (3, 3) scratch."""
    n = qt.shape[0]
    for j in range(n):
        _joint_taylor(pk, j, qt[j], r[j], p[j])
        i = int(pk[j, PARENT])
        lv[:] = 0.0
        la[:] = 0.0
        v[j] = 0.0
        a[j] = 0.0
        if i < 0:
            for c in range(3):
                la[0, c] = -g[c]  # gravity as a constant base acceleration
        else:
            lv[:] = v[i, :, :3]
            la[:] = a[i, :, :3]
            _cross_acc(v[i, :, 3:], p[j], lv)
            _cross_acc(a[i, :, 3:], p[j], la)
            _rot_acc(r[j], v[i, :, 3:], v[j, :, 3:], True)
            _rot_acc(r[j], a[i, :, 3:], a[j, :, 3:], True)
        _rot_acc(r[j], lv, v[j, :, :3], True)
        _rot_acc(r[j], la, a[j, :, :3], True)
        u = pk[j, AXIS : AXIS + 3]
        if pk[j, KIND] == 0.0:  # S = [0; u]: ω += u q̇, α += u q̈ + (ω × u) q̇, a += (v × u) q̇
            for k in range(3):
                for c in range(3):
                    v[j, k, 3 + c] += u[c] * dqt[j, k]
                    a[j, k, 3 + c] += u[c] * ddqt[j, k]
            _axis_cross_acc(pk, j, v[j, :, 3:], dqt[j], a[j, :, 3:])
            _axis_cross_acc(pk, j, v[j, :, :3], dqt[j], a[j, :, :3])
        else:  # S = [u; 0]: v += u q̇, a += u q̈ + (ω × u) q̇
            for k in range(3):
                for c in range(3):
                    v[j, k, c] += u[c] * dqt[j, k]
                    a[j, k, c] += u[c] * ddqt[j, k]
            _axis_cross_acc(pk, j, v[j, :, 3:], dqt[j], a[j, :, :3])


@njit(cache=True)
def _momentum(pk, j, x, lin, ang):
    """Body j's inertia times the Taylor motion x (3, 6): lin = m (x_lin + x_ang × c),
    ang = I_c x_ang + c × lin (about the body origin), each (3, 3); I is constant."""
    m = pk[j, MASS]
    c0, c1, c2 = pk[j, COM], pk[j, COM + 1], pk[j, COM + 2]
    for k in range(3):
        w0, w1, w2 = x[k, 3], x[k, 4], x[k, 5]
        h0 = m * (x[k, 0] + w1 * c2 - w2 * c1)
        h1 = m * (x[k, 1] + w2 * c0 - w0 * c2)
        h2 = m * (x[k, 2] + w0 * c1 - w1 * c0)
        lin[k, 0], lin[k, 1], lin[k, 2] = h0, h1, h2
        for e in range(3):
            b = INERTIA + 3 * e
            ang[k, e] = pk[j, b] * w0 + pk[j, b + 1] * w1 + pk[j, b + 2] * w2
        ang[k, 0] += c1 * h2 - c2 * h1
        ang[k, 1] += c2 * h0 - c0 * h2
        ang[k, 2] += c0 * h1 - c1 * h0


@njit(cache=True)
def _wrenches(pk, v, a, f, h, lm, e, nm):
    """Body wrenches f = I a + v ×* (I v) with their derivatives into f (n, 3, 6);
    h, lm, e, nm (3, 3) scratch."""
    n = v.shape[0]
    for j in range(n):
        _momentum(pk, j, v[j], h, lm)
        _momentum(pk, j, a[j], e, nm)
        f[j, :, :3] = e
        f[j, :, 3:] = nm
        _cross_acc(v[j, :, 3:], h, f[j, :, :3])  # ω × h
        _cross_acc(v[j, :, 3:], lm, f[j, :, 3:])  # ω × L
        _cross_acc(v[j, :, :3], h, f[j, :, 3:])  # v × h


@njit(cache=True)
def torque_rates_sample(pk, q, qd, qdd, q3, q4, g, out, ws):
    """One state: τ, τ̇, τ̈ into out (3, n) [order, joint].

    q, qd, qdd, q3, q4 (n,): the motion's derivatives 0..4 at the instant; g (3,);
    ws: the scratch of :func:`_workspace`.
    """
    n = q.shape[0]
    taylor, r, p, v, a, f, small = ws
    qt, dqt, ddqt = taylor[0], taylor[1], taylor[2]
    for j in range(n):
        qt[j, 0], qt[j, 1], qt[j, 2] = q[j], qd[j], qdd[j]
        dqt[j, 0], dqt[j, 1], dqt[j, 2] = qd[j], qdd[j], q3[j]
        ddqt[j, 0], ddqt[j, 1], ddqt[j, 2] = qdd[j], q3[j], q4[j]
    _forward(pk, qt, dqt, ddqt, g, r, p, v, a, small[0], small[1])
    _wrenches(pk, v, a, f, small[0], small[1], small[2], small[3])
    rf = small[4]
    for j in range(n - 1, -1, -1):
        lo = 3 if pk[j, KIND] == 0.0 else 0  # a revolute joint takes the moment
        for k in range(3):
            fk = f[j, k]
            out[k, j] = pk[j, AXIS] * fk[lo] + pk[j, AXIS + 1] * fk[lo + 1]
            out[k, j] += pk[j, AXIS + 2] * fk[lo + 2]
        i = int(pk[j, PARENT])
        if i >= 0:  # f_parent += [R f; R m + p × R f]
            rf[:] = 0.0
            _rot_acc(r[j], f[j, :, :3], rf, False)
            f[i, :, :3] += rf
            _rot_acc(r[j], f[j, :, 3:], f[i, :, 3:], False)
            _cross_acc(p[j], rf, f[i, :, 3:])


@njit(cache=True)
def _workspace(n):
    """Scratch for :func:`torque_rates_sample`, allocated once per thread."""
    return (
        np.empty((3, n, 3)),
        np.empty((n, 3, 3, 3)),
        np.empty((n, 3, 3)),
        np.empty((n, 3, 6)),
        np.empty((n, 3, 6)),
        np.empty((n, 3, 6)),
        np.empty((5, 3, 3)),
    )


@batch_kernel
def _torque_rates_batch(pk, q, qd, qdd, q3, q4, g, out, nchunks):
    """Batch: out (N, 3, n) from the (N, n) derivatives."""
    count = q.shape[0]
    n = q.shape[1]
    for c in prange(nchunks):
        ws = _workspace(n)
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            torque_rates_sample(pk, q[s], qd[s], qdd[s], q3[s], q4[s], g, out[s], ws)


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
    out = np.empty((count, 3, model.n))
    _torque_rates_batch(count, model.packed, *flats, g, out)
    shape = (*lead, model.n)
    return TorqueRates(*(out[:, k].reshape(shape) for k in range(3)))
