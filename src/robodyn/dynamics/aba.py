"""The direct dynamic model q̈ = f(q, q̇, τ) by the articulated body algorithm (ABA).

Featherstone's three passes, O(n) for chains and trees, with every spatial quantity
expressed in the base frame at the base origin (the "world" form of the algorithm:
children's articulated inertias add to their parent's without a change of frame):

1. outward: body poses, motion subspaces ``S_i``, velocities ``v_i = v_λ + S_i q̇_i``,
   velocity-product accelerations ``c_i = v_i × S_i q̇_i``, the rigid inertias ``I_i``
   and bias forces ``p_i = v_i ×* I_i v_i − f_i`` (``f_i``: the external wrench);
2. inward: ``U_i = I^A_i S_i``, ``D_i = S_iᵀ U_i + N² I_m``,
   ``u_i = τ_i − τ_passive,i − S_iᵀ p^A_i`` (the actuator terms only with
   ``actuators=True``); the parent receives ``I^a_i = I^A_i − U_i U_iᵀ / D_i`` and
   ``p^A_i + I^a_i c_i + U_i u_i / D_i``;
3. outward: ``q̈_i = (u_i − U_iᵀ (a_λ + c_i)) / D_i``, ``a_i = a_λ + c_i + S_i q̈_i``,
   starting from the base acceleration ``−g`` (gravity enters as a base acceleration).

Spatial vectors are ``[linear; angular]``; wrenches ``[force; moment]``.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange, types

from .. import _validate
from .._batch import batch_kernel
from .._fastpath import GRAVITY, JIT_DISABLED, NDARRAY, PACKED, VECTOR, vector_ok
from .._layout import AXIS, COM, KIND, MASS, PARENT
from ..kinematics._kernels import body_poses
from ..model import Model
from ._aba_terms import body_kinetic, columns, rigid_inertia, rotated_inertia
from ._actuators import REST, STIFFNESS, armature, passive_torque
from .rnea import body_wrenches, gravity_vector

# A pivot D_i at most this fraction of the size of its terms is round-off of nothing:
# B(q) is singular there (see forward_dynamics_sample).
PIVOT_RTOL = 1e-12
_FLOAT_MAX = float(np.finfo(np.float64).max)


@njit(cache=True, inline="always")
def forward_dynamics_sample(
    pk, q, qd, tau, fext, fs, gx, gy, gz, with_actuators, t, rl, pl, sv, v, c, ia, pa, u, dv, out,
    en,
):  # fmt: skip
    """q̈ (n,) of one state into ``out``; returns a status (no exception, no NaN).

    ``fext[fs]`` (n, 6): the body wrenches (``fs < 0``: none); gravity ``(gx, gy, gz)``
    in the base frame. Scratch: ``t`` (n, 4, 4), ``rl`` (3, 3), ``pl`` (3,), ``sv``,
    ``v``, ``c``, ``pa``, ``u`` (n, 6), ``ia`` (n, 6, 6), ``dv`` (n,); ``out`` holds
    ``u_i / D_i`` until the last pass overwrites it with q̈. ``en`` (2,) receives the
    state's kinetic and potential energy (J, those of ``energy.kinetic_energy`` and
    ``potential_energy`` with ``with_actuators``) from the first pass's velocities and
    poses, a few products a body; ``en`` (0,): not computed.

    Inlined into its callers, and indexing the scratch arrays directly (no per-body
    views such as ``t[i]``): each Numba array view and each non-inlined call with
    these 16 arrays costs reference-count updates, ~15% of the sample's time.

    Status: ``-1`` done; ``i`` in 0..n−1: joint i's pivot ``D_i`` is not positive
    beyond round-off (``D_i <= PIVOT_RTOL Σ_e I^A_ee S_e²``: it moves no inertia in
    this state, B(q) is singular) and ``out`` is not valid; ``n``: a q̈ overflowed.
    """
    n = q.shape[0]
    body_poses(pk, q, n - 1, t, rl, pl)
    has_f = fs >= 0
    energy = en.shape[0] >= 2
    kin = 0.0
    pot = 0.0
    # Pass 1, outward: motion subspaces, velocities, bias terms and body inertias.
    for i in range(n):
        ox = t[i, 0, 3]
        oy = t[i, 1, 3]
        oz = t[i, 2, 3]
        ux = pk[i, AXIS]
        uy = pk[i, AXIS + 1]
        uz = pk[i, AXIS + 2]
        zx = t[i, 0, 0] * ux + t[i, 0, 1] * uy + t[i, 0, 2] * uz
        zy = t[i, 1, 0] * ux + t[i, 1, 1] * uy + t[i, 1, 2] * uz
        zz = t[i, 2, 0] * ux + t[i, 2, 1] * uy + t[i, 2, 2] * uz
        if pk[i, KIND] == 0.0:  # revolute about z through o: S = [o × z; z]
            s0 = oy * zz - oz * zy
            s1 = oz * zx - ox * zz
            s2 = ox * zy - oy * zx
            s3 = zx
            s4 = zy
            s5 = zz
        else:  # prismatic along z: S = [z; 0]
            s0 = zx
            s1 = zy
            s2 = zz
            s3 = 0.0
            s4 = 0.0
            s5 = 0.0
        sv[i, 0] = s0
        sv[i, 1] = s1
        sv[i, 2] = s2
        sv[i, 3] = s3
        sv[i, 4] = s4
        sv[i, 5] = s5
        w = qd[i]
        w0 = s0 * w
        w1 = s1 * w
        w2 = s2 * w
        w3 = s3 * w
        w4 = s4 * w
        w5 = s5 * w
        k = int(pk[i, PARENT])
        if k >= 0:
            v0 = v[k, 0] + w0
            v1 = v[k, 1] + w1
            v2 = v[k, 2] + w2
            v3 = v[k, 3] + w3
            v4 = v[k, 4] + w4
            v5 = v[k, 5] + w5
        else:
            v0 = w0
            v1 = w1
            v2 = w2
            v3 = w3
            v4 = w4
            v5 = w5
        v[i, 0] = v0
        v[i, 1] = v1
        v[i, 2] = v2
        v[i, 3] = v3
        v[i, 4] = v4
        v[i, 5] = v5
        # c = v × (S q̇): [ω × w_lin + v_lin × w_ang; ω × w_ang].
        c[i, 0] = v4 * w2 - v5 * w1 + v1 * w5 - v2 * w4
        c[i, 1] = v5 * w0 - v3 * w2 + v2 * w3 - v0 * w5
        c[i, 2] = v3 * w1 - v4 * w0 + v0 * w4 - v1 * w3
        c[i, 3] = v4 * w5 - v5 * w4
        c[i, 4] = v5 * w3 - v3 * w5
        c[i, 5] = v3 * w4 - v4 * w3
        # Rigid inertia in base axes about the base origin: mass m, first moment
        # h = m c_w (c_w the CoM), I_o = R I_c Rᵀ + m (|c_w|² 1 − c_w c_wᵀ).
        m = pk[i, MASS]
        bx = pk[i, COM]
        by = pk[i, COM + 1]
        bz = pk[i, COM + 2]
        cx = ox + t[i, 0, 0] * bx + t[i, 0, 1] * by + t[i, 0, 2] * bz
        cy = oy + t[i, 1, 0] * bx + t[i, 1, 1] * by + t[i, 1, 2] * bz
        cz = oz + t[i, 2, 0] * bx + t[i, 2, 1] * by + t[i, 2, 2] * bz
        hx = m * cx
        hy = m * cy
        hz = m * cz
        wxx, wyy, wzz, wxy, wxz, wyz = rotated_inertia(pk, i, t)
        if energy:  # m |v_c|² + ωᵀ (R I_c Rᵀ) ω, v_c = v_o + ω × c; −m g·c
            kin += body_kinetic(
                m, wxx, wyy, wzz, wxy, wxz, wyz, v0, v1, v2, v3, v4, v5, cx, cy, cz
            )
            pot -= m * (gx * cx + gy * cy + gz * cz)
            if with_actuators:
                kin += armature(pk, i) * w * w
                dq = q[i] - pk[i, REST]
                pot += 0.5 * pk[i, STIFFNESS] * dq * dq
        cc = cx * hx + cy * hy + cz * hz
        ixx = wxx + cc - cx * hx
        iyy = wyy + cc - cy * hy
        izz = wzz + cc - cz * hz
        ixy = wxy - cx * hy
        ixz = wxz - cx * hz
        iyz = wyz - cy * hz
        rigid_inertia(ia, i, m, hx, hy, hz, ixx, iyy, izz, ixy, ixz, iyz)
        # Momentum I v = [m v − h × ω; h × v + I_o ω], then bias v ×* I v.
        fx = m * v0 - (hy * v5 - hz * v4)
        fy = m * v1 - (hz * v3 - hx * v5)
        fz = m * v2 - (hx * v4 - hy * v3)
        nx = hy * v2 - hz * v1 + ixx * v3 + ixy * v4 + ixz * v5
        ny = hz * v0 - hx * v2 + ixy * v3 + iyy * v4 + iyz * v5
        nz = hx * v1 - hy * v0 + ixz * v3 + iyz * v4 + izz * v5
        p0 = v4 * fz - v5 * fy
        p1 = v5 * fx - v3 * fz
        p2 = v3 * fy - v4 * fx
        p3 = v1 * fz - v2 * fy + v4 * nz - v5 * ny
        p4 = v2 * fx - v0 * fz + v5 * nx - v3 * nz
        p5 = v0 * fy - v1 * fx + v3 * ny - v4 * nx
        if has_f:  # the body-frame wrench in base axes about the base origin
            e0 = fext[fs, i, 0]
            e1 = fext[fs, i, 1]
            e2 = fext[fs, i, 2]
            e3 = fext[fs, i, 3]
            e4 = fext[fs, i, 4]
            e5 = fext[fs, i, 5]
            gfx = t[i, 0, 0] * e0 + t[i, 0, 1] * e1 + t[i, 0, 2] * e2
            gfy = t[i, 1, 0] * e0 + t[i, 1, 1] * e1 + t[i, 1, 2] * e2
            gfz = t[i, 2, 0] * e0 + t[i, 2, 1] * e1 + t[i, 2, 2] * e2
            p0 -= gfx
            p1 -= gfy
            p2 -= gfz
            p3 -= t[i, 0, 0] * e3 + t[i, 0, 1] * e4 + t[i, 0, 2] * e5 + oy * gfz - oz * gfy
            p4 -= t[i, 1, 0] * e3 + t[i, 1, 1] * e4 + t[i, 1, 2] * e5 + oz * gfx - ox * gfz
            p5 -= t[i, 2, 0] * e3 + t[i, 2, 1] * e4 + t[i, 2, 2] * e5 + ox * gfy - oy * gfx
        pa[i, 0] = p0
        pa[i, 1] = p1
        pa[i, 2] = p2
        pa[i, 3] = p3
        pa[i, 4] = p4
        pa[i, 5] = p5
    # Pass 2, inward: articulated inertias and bias forces.
    for i in range(n - 1, -1, -1):
        u0, u1, u2, u3, u4, u5 = columns(ia, i, sv)  # U = I^A S (I^A symmetric)
        d = (
            sv[i, 0] * u0
            + sv[i, 1] * u1
            + sv[i, 2] * u2
            + sv[i, 3] * u3
            + sv[i, 4] * u4
            + sv[i, 5] * u5
        )
        ti = tau[i]
        # Σ I^A_ee S_e² bounds the terms summed in d (up to a factor 6, as |I^A_ef| <=
        # sqrt(I^A_ee I^A_ff)), so a d below it by ~1e-12 is round-off of nothing.
        scale = 0.0
        sp = 0.0
        for e in range(6):
            scale += ia[i, e, e] * sv[i, e] * sv[i, e]
            sp += sv[i, e] * pa[i, e]
        if with_actuators:
            d += armature(pk, i)
            ti -= passive_torque(pk, i, q[i], qd[i])
        # also d <= 0: the subtree moves no mass. Round-off in I^A - U Uᵀ/D can leave
        # a diagonal entry slightly negative, so the threshold is never below 0.
        if not d > max(PIVOT_RTOL * scale, 0.0):
            return i
        dinv = 1.0 / d
        ui = ti - sp
        out[i] = ui * dinv  # u_i / D_i until pass 3
        dv[i] = dinv
        u[i, 0] = u0
        u[i, 1] = u1
        u[i, 2] = u2
        u[i, 3] = u3
        u[i, 4] = u4
        u[i, 5] = u5
        k = int(pk[i, PARENT])
        if k >= 0:
            # I^a = I^A − U Uᵀ / D; p^a = p^A + I^A c + U (u − Uᵀ c) / D.
            h0, h1, h2, h3, h4, h5 = columns(ia, i, c)  # I^A c
            uc = (
                c[i, 0] * u0
                + c[i, 1] * u1
                + c[i, 2] * u2
                + c[i, 3] * u3
                + c[i, 4] * u4
                + c[i, 5] * u5
            )
            g = (ui - uc) * dinv
            pa[k, 0] += pa[i, 0] + u0 * g + h0
            pa[k, 1] += pa[i, 1] + u1 * g + h1
            pa[k, 2] += pa[i, 2] + u2 * g + h2
            pa[k, 3] += pa[i, 3] + u3 * g + h3
            pa[k, 4] += pa[i, 4] + u4 * g + h4
            pa[k, 5] += pa[i, 5] + u5 * g + h5
            for e in range(6):
                w = u[i, e] * dinv
                ia[k, e, 0] += ia[i, e, 0] - w * u0
                ia[k, e, 1] += ia[i, e, 1] - w * u1
                ia[k, e, 2] += ia[i, e, 2] - w * u2
                ia[k, e, 3] += ia[i, e, 3] - w * u3
                ia[k, e, 4] += ia[i, e, 4] - w * u4
                ia[k, e, 5] += ia[i, e, 5] - w * u5
    if energy:
        en[0] = 0.5 * kin
        en[1] = pot
    # Pass 3, outward: accelerations (the base accelerates at −g).
    for i in range(n):
        k = int(pk[i, PARENT])
        if k >= 0:
            a0 = v[k, 0]
            a1 = v[k, 1]
            a2 = v[k, 2]
            a3 = v[k, 3]
            a4 = v[k, 4]
            a5 = v[k, 5]
        else:
            a0 = -gx
            a1 = -gy
            a2 = -gz
            a3 = 0.0
            a4 = 0.0
            a5 = 0.0
        a0 += c[i, 0]
        a1 += c[i, 1]
        a2 += c[i, 2]
        a3 += c[i, 3]
        a4 += c[i, 4]
        a5 += c[i, 5]
        dinv = dv[i]
        x = out[i] - dinv * (
            u[i, 0] * a0 + u[i, 1] * a1 + u[i, 2] * a2 + u[i, 3] * a3 + u[i, 4] * a4 + u[i, 5] * a5
        )
        if not abs(x) <= _FLOAT_MAX:  # inf or NaN: a tiny pivot for huge forces
            return n
        out[i] = x
        # The velocities are no longer needed: v[i] now holds the acceleration a_i.
        v[i, 0] = a0 + sv[i, 0] * x
        v[i, 1] = a1 + sv[i, 1] * x
        v[i, 2] = a2 + sv[i, 2] * x
        v[i, 3] = a3 + sv[i, 3] * x
        v[i, 4] = a4 + sv[i, 4] * x
        v[i, 5] = a5 + sv[i, 5] * x
    return -1


@batch_kernel
def _forward_dynamics_batch(pk, q, qd, tau, fext, gravity, with_actuators, out, status, nchunks):
    count, n = q.shape
    gx = gravity[0]
    gy = gravity[1]
    gz = gravity[2]
    nf = fext.shape[0]
    for c in prange(nchunks):
        t = np.empty((n, 4, 4))
        rl = np.empty((3, 3))
        pl = np.empty(3)
        sv = np.empty((n, 6))
        v = np.empty((n, 6))
        cb = np.empty((n, 6))
        pa = np.empty((n, 6))
        u = np.empty((n, 6))
        ia = np.empty((n, 6, 6))
        dv = np.empty(n)
        no_energy = np.empty(0)
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            fs = s if nf > 0 else -1
            status[s] = forward_dynamics_sample(
                pk,
                q[s],
                qd[s],
                tau[s],
                fext,
                fs,
                gx,
                gy,
                gz,
                with_actuators,
                t,
                rl,
                pl,
                sv,
                v,
                cb,
                ia,
                pa,
                u,
                dv,
                out[s],
                no_energy,
            )


_NO_FEXT = np.zeros((0, 1, 6))  # "no external wrench": never read (fs = -1)


@njit(
    types.Tuple((VECTOR, types.boolean))(PACKED, VECTOR, VECTOR, VECTOR, GRAVITY, types.boolean),
    cache=True,
)
def _forward_dynamics_one(pk, q, qd, tau, g, with_actuators):
    """The single-state fast path: (q̈ (n,), ok).

    See ``robodyn._fastpath``: ``ok`` is False when a length is wrong, a value out of
    range, or the kernel's status not "done", and the caller then takes the validating
    path, which raises the error.
    """
    n = pk.shape[0]
    out = np.empty(n)
    if not (vector_ok(q, n) and vector_ok(qd, n) and vector_ok(tau, n)):
        return out, False
    fext = np.empty((0, n, 6))
    t = np.empty((n, 4, 4))
    rl = np.empty((3, 3))
    pl = np.empty(3)
    w = np.empty((5, n, 6))
    ia = np.empty((n, 6, 6))
    dv = np.empty(n)
    status = forward_dynamics_sample(
        pk,
        q,
        qd,
        tau,
        fext,
        -1,
        g[0],
        g[1],
        g[2],
        with_actuators,
        t,
        rl,
        pl,
        w[0],
        w[1],
        w[2],
        ia,
        w[3],
        w[4],
        dv,
        out,
        np.empty(0),
    )
    return out, status < 0


def forward_dynamics(
    model, q, qd, tau, *, f_ext=None, gravity=None, actuators: bool = True
) -> np.ndarray:
    """Joint accelerations from torques, the direct dynamic model, by the ABA.

    Solves ``B(q) q̈ + C(q, q̇) q̇ + G(q) + τ_passive = τ + Σ_i J_iᵀ f_i`` for q̈ in O(n)
    (``J_i`` body i's Jacobian, ``f_i`` the external wrench on it).

    Args:
        model: the robot (chains and trees).
        q, qd, tau: joint positions (rad, m), velocities (rad/s, m/s) and joint torques
            or forces (N·m, N), each ``(n,)`` or a batch ``(..., n)`` of one leading
            shape.
        f_ext: optional external wrenches acting ON the robot, as for
            :func:`robodyn.dynamics.rnea.inverse_dynamics` (one implementation,
            :func:`robodyn.dynamics.rnea.body_wrenches`): an array ``(..., n, 6)`` with
            the states' leading shape, row ``i`` being ``[force (N); moment (N·m) about
            body i's frame origin]`` in body i's own frame (Pinocchio's ``fext`` in the
            joints' LOCAL frames); or a mapping ``{frame: wrench}``, each wrench ``(6,)``
            or ``(..., 6)`` world-aligned at the frame's origin.
        actuators: include the drives: the armature N² I_m joins each joint's
            articulated inertia ``D_i = S_iᵀ I^A_i S_i + N² I_m`` (as Pinocchio does with
            ``model.armature``) and the passive torque (viscous, Coulomb — 0 at q̇ = 0 —
            and spring, ``robodyn.dynamics._actuators.passive_torque``) is subtracted
            from ``tau``. ``False``: rigid bodies driven by ``tau`` alone.
        gravity: ``(3,)`` gravitational acceleration in the base frame (m/s²);
            ``None``: ``model.gravity``.

    Returns:
        ``(..., n)`` joint accelerations q̈ (rad/s², m/s²).

    A closed chain takes its actuator torques ``tau`` ``(..., n_a)`` and returns the
    full accelerations ``(..., n)`` of a consistent state
    (:func:`robodyn.closed.forward_dynamics`, reduced form, no stabilisation).

    Examples:
        The gravity torque holds the arm still, and the direct model inverts the inverse one:

        >>> import numpy as np, robodyn
        >>> from robodyn import models
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> q, qd = np.array([0.3, 0.6]), np.array([0.5, -1.0])
        >>> held = robodyn.gravity_torque(arm, q)
        >>> print(robodyn.forward_dynamics(arm, q, [0.0, 0.0], held).round(9) + 0.0)
        [0. 0.]
        >>> tau = robodyn.inverse_dynamics(arm, q, qd, [1.0, 2.0])
        >>> print(robodyn.forward_dynamics(arm, q, qd, tau).round(9))
        [1. 2.]
    """
    if type(model) is not Model:
        from ..closed import dynamics as closed

        return closed.forward_dynamics(
            model, q, qd, tau, f_ext=f_ext, gravity=gravity, actuators=actuators
        )
    if (
        f_ext is None
        and gravity is None
        and type(q) is NDARRAY
        and q.ndim == 1  # a batch would pay Numba's failed signature search (~100 µs)
        and type(qd) is NDARRAY
        and type(tau) is NDARRAY
        and not JIT_DISABLED
    ):
        try:
            qdd, ok = _forward_dynamics_one(
                model.packed, q, qd, tau, model.gravity, bool(actuators)
            )
        except TypeError:  # not three contiguous float64 vectors: the general path
            pass
        else:
            if ok:
                return qdd
    (qs, qds, taus), lead = _validate.states(model, (q, "q"), (qd, "qd"), (tau, "tau"))
    g = gravity_vector(model, gravity)
    fext = body_wrenches(model, f_ext, qs, lead)
    out = np.empty(qs.shape)
    status = np.empty(qs.shape[0], dtype=np.int64)
    _forward_dynamics_batch(
        qs.shape[0],
        model.packed,
        qs,
        qds,
        taus,
        _NO_FEXT if fext is None else fext,
        g,
        bool(actuators),
        out,
        status,
    )
    if status.max(initial=-1) >= 0:
        raise _failure(model, status, lead, bool(actuators))
    return out.reshape((*lead, model.n))


class SingularInertia(ValueError):
    """``forward_dynamics``' refusal of a state where B(q) is singular (a ``ValueError``,
    as every refused argument; its own class so that ``simulate`` can tell a state its
    integration reached from a bad argument without reading the message)."""


def _failure(model, status, lead, actuators: bool) -> ValueError:
    """The error for the first sample whose kernel status is not "done"."""
    s = int(np.flatnonzero(status >= 0)[0])
    idx = tuple(int(k) for k in np.unravel_index(s, lead))
    at = "" if not lead else f" at sample {idx[0] if len(idx) == 1 else idx}"
    j = int(status[s])
    if j == model.n:
        return ValueError(
            f"forward_dynamics: the result overflowed (inf/NaN) for finite input{at}: "
            "tau, qd or f_ext are too large for this model's inertia"
        )
    arm = model.armature
    dead = [x for x in model.massless_joints if not (actuators and arm[model.joint_index(x)] > 0)]
    if dead:
        which = ("joint " if len(dead) == 1 else "joints ") + ", ".join(map(repr, dead))
        return SingularInertia(
            f"forward_dynamics: B(q) is singular: {which} "
            + ("moves no mass and has" if len(dead) == 1 else "move no mass and have")
            + " no rotor inertia"
            + ("" if actuators else " (actuators=False)")
            + "; add rotor inertia or mass, or lock them (Model.massless_joints)"
        )
    return SingularInertia(
        f"forward_dynamics: B(q) is singular{at}: joint {model.joint_names[j]!r} moves no "
        "inertia about its axis in this configuration (its articulated inertia D_i "
        f"is 0 to round-off, below {PIVOT_RTOL:g} of its terms)"
    )
