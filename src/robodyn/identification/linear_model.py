"""The model linear in its dynamic parameters: Γ = Y(q, q̇, q̈) π (the regressor).

The parameter vector π (``p`` entries) stacks, for bodies ``1..n`` (joint order), the ten
standard inertial parameters of each body in its own body (joint) frame,

    [m, MX, MY, MZ, XX, XY, YY, XZ, YZ, ZZ]   (named m1, MX1, …, ZZ1 for body 1)

(Pinocchio's ``Inertia.toDynamicParameters`` order; the names are SYMORO's standard
parameters, Khalil & Dombre ch. 9): the first moments M· = m·c and the inertia tensor
**about the body-frame origin**, I_O = I_c + m (|c|² 1 − c cᵀ), whose entries are
XX … ZZ; the symbolic module's ``Ixx1_c`` … are about the CoM, a different quantity
with a different name (docs/conventions.md, "Parameter names"). Then, with
``actuators=True``, four parameters per actuator (joint-side quantities,
``robodyn.Actuator``):

    [Ia, Fv, Fsp, Fsn]

the armature Ia = N² I_m (the rotor inertia the joint sees), viscous friction F_v and
the Coulomb magnitudes F_s+ (for q̇ > 0) and F_s− (for q̇ < 0). Their regressor columns
are q̈_j, q̇_j, [q̇_j > 0] and −[q̇_j < 0] on joint j's row. So p = 10 n (rigid body
only) or 14 n (with actuators); body parameters come first, ``[10 n bodies | 4 n
actuators]``.

The joint spring K (q − q_rest) of an actuator is **not** a parameter: it is treated as
a known torque (:func:`spring_torque`), so in general

    Γ = Y(q, q̇, q̈) π + K (q − q_rest),

and Γ = Y π exactly for every model without springs (all the built-in robots). A spring
could be added later as two more columns (q_j and −1; the constant one is not
separable from F_s+ and F_s− on moving data, so only K would be identifiable).

The regressor is the Newton-Euler regressor (Atkeson, An & Hollerbach, "Estimation of
inertial parameters of manipulator loads and links", IJRR 5(3) 1986,
doi:10.1177/027836498600500306; Khalil & Dombre, "Modeling, Identification and Control
of Robots", 2002, ch. 12): the forward recursion of :mod:`robodyn.dynamics.rnea` gives
each body's spatial velocity and acceleration in its own frame (gravity as a base
acceleration), the body wrench is linear in the body's ten parameters, f_j = A_j π_j
(A_j (6, 10)), and the wrench of each unit parameter is carried to every ancestor i and
projected on its joint axis: Y[i, 10 j + k] = S_iᵀ X*_{i←j} A_j[:, k] for j in the
subtree of i. Spatial vectors are [linear; angular] (docs/conventions.md).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numba import njit, prange

from .. import _validate
from .._batch import batch_kernel
from .._layout import AXIS, KIND, PARENT
from ..dynamics._motion import body_motion
from ..dynamics.rnea import gravity_vector
from ..inertia import parallel_axis
from ..model import Model

__all__ = [
    "ACTUATOR_PARAMETERS",
    "BODY_PARAMETERS",
    "parameter_count",
    "parameter_names",
    "parameters",
    "regressor",
    "spring_torque",
    "with_parameters",
]

# Names of the ten body parameters and the four actuator parameters, in π order.
BODY_PARAMETERS = ("m", "MX", "MY", "MZ", "XX", "XY", "YY", "XZ", "YZ", "ZZ")
ACTUATOR_PARAMETERS = ("Ia", "Fv", "Fsp", "Fsn")
_NB = len(BODY_PARAMETERS)
_NA = len(ACTUATOR_PARAMETERS)


@njit(cache=True)
def regressor_sample(pk, q, qd, qdd, g, use_act, y, r, p, v, a):
    """One state: the regressor into y (n, p), zeroed here first.

    r (n, 3, 3), p (n, 3): each body's pose in its parent; v, a (n, 6): body-frame
    spatial velocity and acceleration [linear; angular]. All scratch.
    """
    n = q.shape[0]
    for i in range(n):
        for k in range(y.shape[1]):
            y[i, k] = 0.0
    body_motion(pk, q, qd, qdd, g, r, p, v, a)
    # Body wrenches of unit parameters, carried to every ancestor joint.
    for j in range(n):
        v0, v1, v2, w0, w1, w2 = v[j, 0], v[j, 1], v[j, 2], v[j, 3], v[j, 4], v[j, 5]
        a0, a1, a2, b0, b1, b2 = a[j, 0], a[j, 1], a[j, 2], a[j, 3], a[j, 4], a[j, 5]
        # ã = a_lin + ω × v: the acceleration of the material point at the origin.
        t0 = a0 + w1 * v2 - w2 * v1
        t1 = a1 + w2 * v0 - w0 * v2
        t2 = a2 + w0 * v1 - w1 * v0
        xx = w0 * w0
        yy = w1 * w1
        zz = w2 * w2
        xy = w0 * w1
        xz = w0 * w2
        yz = w1 * w2
        # Columns of A_j (force f, moment n about the origin), parameter by parameter:
        # m: f = ã, n = 0.   m c: f = (α× + ω×ω×) e_k, n = e_k × ã.
        # I_O entry E: f = 0, n = E α + ω × (E ω).
        f = (
            (t0, t1, t2),
            (-yy - zz, xy + b2, xz - b1),
            (xy - b2, -xx - zz, yz + b0),
            (xz + b1, yz - b0, -xx - yy),
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 0.0),
        )
        mo = (
            (0.0, 0.0, 0.0),
            (0.0, -t2, t1),
            (t2, 0.0, -t0),
            (-t1, t0, 0.0),
            (b0, xz, -xy),
            (b1 - xz, b0 + yz, xx - yy),
            (-yz, b1, xy),
            (b2 + xy, zz - xx, b0 - yz),
            (yy - zz, b2 - xy, b1 + xz),
            (yz, -xz, b2),
        )
        col = _NB * j
        for k in range(_NB):
            f0, f1, f2 = f[k]
            n0, n1, n2 = mo[k]
            i = j
            while True:
                if pk[i, KIND] == 0.0:
                    y[i, col + k] = pk[i, AXIS] * n0 + pk[i, AXIS + 1] * n1 + pk[i, AXIS + 2] * n2
                else:
                    y[i, col + k] = pk[i, AXIS] * f0 + pk[i, AXIS + 1] * f1 + pk[i, AXIS + 2] * f2
                h = int(pk[i, PARENT])
                if h < 0:
                    break
                ri = r[i]
                g0 = ri[0, 0] * f0 + ri[0, 1] * f1 + ri[0, 2] * f2
                g1 = ri[1, 0] * f0 + ri[1, 1] * f1 + ri[1, 2] * f2
                g2 = ri[2, 0] * f0 + ri[2, 1] * f1 + ri[2, 2] * f2
                x0, x1, x2 = p[i, 0], p[i, 1], p[i, 2]
                m0 = ri[0, 0] * n0 + ri[0, 1] * n1 + ri[0, 2] * n2 + x1 * g2 - x2 * g1
                m1 = ri[1, 0] * n0 + ri[1, 1] * n1 + ri[1, 2] * n2 + x2 * g0 - x0 * g2
                m2 = ri[2, 0] * n0 + ri[2, 1] * n1 + ri[2, 2] * n2 + x0 * g1 - x1 * g0
                f0, f1, f2 = g0, g1, g2
                n0, n1, n2 = m0, m1, m2
                i = h
    if use_act:
        base = _NB * n
        for j in range(n):
            c = base + _NA * j
            y[j, c] = qdd[j]
            y[j, c + 1] = qd[j]
            if qd[j] > 0.0:
                y[j, c + 2] = 1.0
            elif qd[j] < 0.0:
                y[j, c + 3] = -1.0


@batch_kernel
def _regressor_batch(pk, q, qd, qdd, g, use_act, out, nchunks):
    """Batch regressor into out (N, n, p)."""
    count, n = q.shape
    for c in prange(nchunks):
        r = np.empty((n, 3, 3))
        p = np.empty((n, 3))
        v = np.empty((n, 6))
        a = np.empty((n, 6))
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            regressor_sample(pk, q[s], qd[s], qdd[s], g, use_act, out[s], r, p, v, a)


def parameter_count(model: Model, *, actuators: bool = True) -> int:
    """p: the length of π, 10 n (rigid bodies) or 14 n (with actuators)."""
    return (_NB + (_NA if actuators else 0)) * model.n


def regressor(model: Model, q, qd, qdd, *, gravity=None, actuators: bool = True) -> np.ndarray:
    """The regressor Y ``(..., n, p)``: Γ = Y π (+ the known spring torque).

    Args:
        model: the robot; only its kinematics (and gravity) enter Y, never its
            inertial or friction values.
        q, qd, qdd: joint positions, velocities, accelerations ``(n,)`` or ``(..., n)``
            (rad, rad/s, rad/s²; m, m/s, m/s² for prismatic joints).
        gravity: ``(3,)`` base-frame gravity (m/s²); default ``model.gravity``.
        actuators: append the four actuator columns per joint (p = 14 n), else p = 10 n
            and Y π equals ``inverse_dynamics(..., actuators=False)``.

    With the parameters of :func:`parameters` (same ``actuators``),
    ``regressor(model, q, qd, qdd) @ parameters(model)`` equals
    ``inverse_dynamics(model, q, qd, qdd) − spring_torque(model, q)`` (N·m, N). Row i is
    joint i's torque; column order is :func:`parameter_names`.
    """
    (qs, qds, qdds), lead = _validate.states(model, (q, "q"), (qd, "qd"), (qdd, "qdd"))
    g = gravity_vector(model, gravity)
    count = qs.shape[0]
    out = np.empty((count, model.n, parameter_count(model, actuators=actuators)))
    _regressor_batch(count, model.packed, qs, qds, qdds, g, bool(actuators), out)
    return out.reshape((*lead, model.n, out.shape[-1]))


def spring_torque(model: Model, q) -> np.ndarray:
    """The joint springs' torque K (q − q_rest) ``(..., n)``: known, not a parameter."""
    qs, lead = _validate.state(model, q, "q")
    return (model.stiffness * (qs - model.rest)).reshape((*lead, model.n))


def parameter_names(model: Model, *, actuators: bool = True) -> tuple[str, ...]:
    """Names of the entries of π, e.g. ``"m3"``, ``"MX3"``, ``"XX3"``, ``"Fv2"``.

    A name is the parameter (:data:`BODY_PARAMETERS`, :data:`ACTUATOR_PARAMETERS`)
    followed by the 1-based joint (body) number k, which refers to
    ``model.joint_names[k - 1]`` (docs/conventions.md, "Parameter names"): ``m k``
    mass; ``MX k``, ``MY k``, ``MZ k`` the first moments m·c; ``XX k`` … ``ZZ k`` the
    inertia about the body-frame origin (SYMORO's standard parameters); ``Ia k``
    armature N² I_m, ``Fv k`` viscous, ``Fsp k`` / ``Fsn k`` the Coulomb magnitudes
    for q̇ > 0 / q̇ < 0 (the symbolic module's names for the same quantities).
    """
    names = [f"{p}{k}" for k in range(1, model.n + 1) for p in BODY_PARAMETERS]
    if actuators:
        names += [f"{p}{k}" for k in range(1, model.n + 1) for p in ACTUATOR_PARAMETERS]
    return tuple(names)


def parameters(model: Model, *, actuators: bool = True) -> np.ndarray:
    """π ``(p,)`` of a model, in :func:`parameter_names` order (SI units).

    Per body: m (kg), m·c (kg·m, body frame), the inertia about the body-frame origin
    (kg·m²) ``[Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`` (tensor convention: Ixy = −∫ x y dm);
    per actuator: armature N² I_m (kg·m²), F_v (N·m·s/rad), F_s+, F_s− (N·m).
    """
    n = model.n
    pi = np.empty(parameter_count(model, actuators=actuators))
    for j in range(n):
        m = model.mass[j]
        c = model.com[j]
        io = parallel_axis(m, model.inertia[j], c)
        pi[_NB * j : _NB * (j + 1)] = [
            m,
            m * c[0],
            m * c[1],
            m * c[2],
            io[0, 0],
            io[0, 1],
            io[1, 1],
            io[0, 2],
            io[1, 2],
            io[2, 2],
        ]
    if actuators:
        act = pi[_NB * n :].reshape(n, _NA)
        act[:, 0] = model.armature
        act[:, 1] = model.viscous
        act[:, 2] = model.coulomb_pos
        act[:, 3] = model.coulomb_neg
    return pi


def with_parameters(model: Model, pi, *, actuators: bool = True) -> Model:
    """A copy of ``model`` whose bodies (and actuators) take the parameters π ``(p,)``.

    Inverse of :func:`parameters`: per body the mass is m, the CoM c = (m c) / m and
    the inertia about the CoM I_c = I_O − m (|c|² 1 − c cᵀ); per actuator the rotor
    inertia becomes ``Ia / N²`` (the gear ratio N is kept; the armature is what the
    joint sees), the viscous and Coulomb coefficients are set, and the spring (K,
    q_rest) is kept. ``with_parameters(m, parameters(m))`` equals ``m`` to rounding
    (≤ a few ulp: c = (m·c)/m is not bit-exact in floating point).

    Raises ``ValueError`` for a wrong shape, non-finite values, a negative mass or a
    massless body with a non-zero first moment, and :class:`robodyn.ModelError` (a
    ``ValueError``) naming the body when an inertia is not physical (not positive
    semi-definite, or breaking the triangle inequality) or an actuator value is
    negative.
    """
    n = model.n
    want = parameter_count(model, actuators=actuators)
    x = np.asarray(pi, dtype=np.float64)
    if x.shape != (want,):
        raise ValueError(
            f"pi must have shape ({want},) for model {model.name!r} "
            f"({'with' if actuators else 'without'} actuators), got shape {x.shape}"
        )
    if not np.isfinite(x).all():
        raise ValueError("pi contains non-finite values (NaN or inf)")
    mass = np.empty(n)
    com = np.empty((n, 3))
    inertia = np.empty((n, 3, 3))
    for j in range(n):
        m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz = x[_NB * j : _NB * (j + 1)]
        h = np.array([hx, hy, hz])
        if m < 0:
            raise ValueError(f"pi: body {j + 1} ({model.joint_names[j]!r}) has mass {m} < 0")
        if m == 0:
            if np.any(h != 0):
                raise ValueError(
                    f"pi: body {j + 1} ({model.joint_names[j]!r}) is massless but has "
                    f"first moment m·c = {h}"
                )
            c = np.zeros(3)
        else:
            c = h / m
        io = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        mass[j] = m
        com[j] = c
        inertia[j] = parallel_axis(-m, io, c)
    changes = dict(mass=mass, com=com, inertia=inertia)
    if actuators:
        act = x[_NB * n :].reshape(n, _NA)
        changes["actuators"] = [
            replace(
                model.actuators[j],
                rotor_inertia=float(act[j, 0] / model.gear_ratio[j] ** 2),
                viscous=float(act[j, 1]),
                coulomb_pos=float(act[j, 2]),
                coulomb_neg=float(act[j, 3]),
            )
            for j in range(n)
        ]
    return model.replace(**changes)
