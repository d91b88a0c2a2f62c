"""The inverse model of an elastic-joint robot: the motor torque a desired link motion needs.

The model (:mod:`robodyn.dynamics.elastic`, Spong 1987, joint-side motor position θ)::

    link:   B(q) q̈ + c(q, q̇) + g(q) + K_s (q − q_rest) = τ_J
    motor:  J_m θ̈ + F_v θ̇ + F_c(θ̇) + τ_J = τ
    τ_J = K (θ − q) + D (θ̇ − q̇)

Given the link motion q(t), the link equation gives the transmission torque τ_J(t), and
the motor must lead the link by the deflection δ = θ − q that transmits it. Without
damping (D = 0) δ = K⁻¹ τ_J, so θ̈ = q̈ + K⁻¹ τ̈_J: the motor torque needs the second time
derivative of τ_J, hence the link motion's jerk q⁽³⁾ and snap q⁽⁴⁾
(:func:`robodyn.torque_rates`). Trajectories from ``robodyn.trajectory.sinusoid``,
``polynomial``, ``minimum_jerk`` and an open chain's ``cartesian.ellipse`` / ``circle``
carry them (``qddd``, ``qdddd``); a trapezoidal profile (its jerk is impulsive) and a
``cartesian.line`` do not, and are refused.

With damping (D > 0) the deflection obeys the first-order filter D δ̇ + K δ = τ_J: it is
not a function of the instant but of the motion's past, so it is integrated along a
trajectory (:func:`elastic_comparison`, ``robodyn.torque_report``), from the static
deflection δ(0) = K⁻¹ τ_J(0) (the motors start as if the motion had been held). Between
samples τ_J is the quintic Hermite interpolant of τ_J, τ̇_J, τ̈_J at both ends, and the
filter is solved exactly for it (a polynomial particular solution plus the decaying
exponential).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .elastic import _check_emodel
from .friction import coulomb_torque
from .time_derivatives import torque_rates

__all__ = ["ElasticInverse", "elastic_inverse_dynamics", "trajectory_inverse"]


@dataclass(frozen=True)
class ElasticInverse:
    """The elastic-joint inverse model at one state or along a motion (shapes (..., n)).

    Attributes:
        tau: the joint-side motor torque τ = N Γ_m (N·m, N) that produces the link motion.
        motor_q, motor_qd, motor_qdd: the motors' joint-side position θ = θ_m / N (rad, m)
            and its two derivatives.
        transmission: the transmission torque τ_J = K (θ − q) + D (θ̇ − q̇) (N·m, N), what
            a rigid model would call the joint torque without rotor inertia and friction.
        deflection: δ = θ − q, the transmission's twist (rad, m).
    """

    tau: np.ndarray
    motor_q: np.ndarray
    motor_qd: np.ndarray
    motor_qdd: np.ndarray
    transmission: np.ndarray
    deflection: np.ndarray


def _transmission_rates(emodel, q, qd, qdd, qddd, qdddd, gravity):
    """τ_J, τ̇_J, τ̈_J (..., n) along the link motion: the bodies' inverse dynamics and
    its time derivatives, plus the link-side joint springs K_s (q − q_rest)."""
    rigid = emodel.rigid
    rates = torque_rates(rigid, q, qd, qdd, qddd, qdddd, gravity=gravity)
    ks = rigid.stiffness
    return (
        rates.tau + ks * (np.asarray(q, dtype=float) - rigid.rest),
        rates.taud + ks * np.asarray(qd, dtype=float),
        rates.taudd + ks * np.asarray(qdd, dtype=float),
    )


def _motor_torque(emodel, q, qd, qdd, defl, defl_d, defl_dd, tau_j) -> ElasticInverse:
    """The motor equation J_m θ̈ + F_v θ̇ + F_c(θ̇) + τ_J, from the deflection and its rates."""
    rigid = emodel.rigid
    theta, theta_d, theta_dd = q + defl, qd + defl_d, qdd + defl_dd
    tau = (
        emodel.motor_inertia * theta_dd
        + rigid.viscous * theta_d
        + coulomb_torque(rigid, theta_d)
        + tau_j
    )
    return ElasticInverse(tau, theta, theta_d, theta_dd, tau_j, defl)


def elastic_inverse_dynamics(model, q, qd, qdd, qddd, qdddd, *, gravity=None) -> ElasticInverse:
    """The motor torque that makes the links follow (q, q̇, q̈, q⁽³⁾, q⁽⁴⁾) at this instant.

    Args:
        model: an :class:`~robodyn.dynamics.elastic.ElasticModel` whose transmissions
            have no damping (with damping the deflection depends on the motion's past:
            use :func:`elastic_comparison` or ``robodyn.torque_report`` on a trajectory).
        q, qd, qdd, qddd, qdddd: the link motion and its derivatives up to the fourth,
            (n,) or (..., n) (rad, rad/s, ..., rad/s⁴; m for prismatic joints).
        gravity: ``None`` for the model's, else a 3-vector in the base frame (m/s²).

    Returns an :class:`ElasticInverse`: θ = q + K⁻¹ τ_J and its derivatives, and
    τ = J_m θ̈ + F_v θ̇ + F_c(θ̇) + τ_J (Coulomb friction with its exact sign law, as
    ``robodyn.inverse_dynamics``).

    Raises ``ValueError`` for a model that is not elastic, one with damping, or states
    of the wrong shape (named as ``robodyn.inverse_dynamics`` names them).
    """
    emodel = _check_emodel(model, "elastic_inverse_dynamics")
    if np.any(emodel.damping > 0):
        joints = [emodel.rigid.joint_names[j] for j in np.flatnonzero(emodel.damping > 0)]
        raise ValueError(
            "elastic_inverse_dynamics: the transmissions of joints "
            f"{joints} are damped, so the deflection obeys D δ̇ + K δ = τ_J and depends "
            "on the motion's past; pass the whole trajectory to robodyn.elastic_comparison "
            "or robodyn.torque_report instead"
        )
    tau_j, tau_jd, tau_jdd = _transmission_rates(emodel, q, qd, qdd, qddd, qdddd, gravity)
    k = emodel.stiffness
    q, qd, qdd = (np.asarray(a, dtype=float) for a in (q, qd, qdd))
    return _motor_torque(emodel, q, qd, qdd, tau_j / k, tau_jd / k, tau_jdd / k, tau_j)


# ----------------------------------------------------------------- along a trajectory


def _quintic_tail(f0, d0, a0, f1, d1, a1, h):
    """The cubic, quartic and quintic coefficients (each (n,)) of the quintic Hermite
    p(s) = f0 + d0 s + a0 s²/2 + c3 s³ + c4 s⁴ + c5 s⁵ on [0, h] with p, p', p'' equal to
    (f1, d1, a1) at s = h."""
    df = f1 - f0
    c3 = (20 * df - (8 * d1 + 12 * d0) * h - (3 * a0 - a1) * h * h) / (2 * h**3)
    c4 = (-30 * df + (14 * d1 + 16 * d0) * h + (3 * a0 - 2 * a1) * h * h) / (2 * h**4)
    c5 = (12 * df - 6 * (d1 + d0) * h - (a0 - a1) * h * h) / (2 * h**5)
    return c3, c4, c5


def _particular(f, d, a, p3, p4, p5, r, k):
    """y = K⁻¹ Σ_j (−r)^j p⁽ʲ⁾, the polynomial solution of r y' + y = p / K (r = D / K)."""
    return (f - r * d + r**2 * a - r**3 * p3 + r**4 * p4 - r**5 * p5) / k


def _damped_deflection(t, tau_j, tau_jd, tau_jdd, k, dmp):
    """δ (N, m) solving D δ̇ + K δ = τ_J exactly for the piecewise quintic τ_J, from
    δ(0) = τ_J(0) / K, for the m damped joints (k, dmp (m,))."""
    r = dmp / k
    defl = np.empty_like(tau_j)
    defl[0] = tau_j[0] / k
    for i in range(t.shape[0] - 1):
        h = t[i + 1] - t[i]
        f0, d0, a0 = tau_j[i], tau_jd[i], tau_jdd[i]
        f1, d1, a1 = tau_j[i + 1], tau_jd[i + 1], tau_jdd[i + 1]
        c3, c4, c5 = _quintic_tail(f0, d0, a0, f1, d1, a1, h)
        y0 = _particular(f0, d0, a0, 6 * c3, 24 * c4, 120 * c5, r, k)
        p3h = 6 * c3 + 24 * c4 * h + 60 * c5 * h * h
        p4h = 24 * c4 + 120 * c5 * h
        y1 = _particular(f1, d1, a1, p3h, p4h, 120 * c5, r, k)
        defl[i + 1] = y1 + (defl[i] - y0) * np.exp(-h / r)
    return defl


def trajectory_inverse(emodel, trajectory, *, gravity=None) -> ElasticInverse:
    """:func:`elastic_inverse_dynamics` along a sampled ``trajectory`` (N, n), damped
    transmissions included (their filter integrated from the static deflection)."""
    q, qd, qdd = trajectory.q, trajectory.qd, trajectory.qdd
    qddd, qdddd = getattr(trajectory, "qddd", None), getattr(trajectory, "qdddd", None)
    if qddd is None or qdddd is None:
        raise ValueError(
            "the elastic-joint inverse model needs the trajectory's jerk and snap "
            f"(qddd, qdddd), which {trajectory.description or 'this trajectory'!r} does not "
            "carry: robodyn.trajectory.sinusoid, polynomial, minimum_jerk and an open chain's "
            "cartesian.ellipse and circle give them; a trapezoidal profile cannot (its jerk "
            "is impulsive), nor cartesian.line"
        )
    tau_j, tau_jd, tau_jdd = _transmission_rates(emodel, q, qd, qdd, qddd, qdddd, gravity)
    k, dmp = emodel.stiffness, emodel.damping
    defl, defl_d, defl_dd = tau_j / k, tau_jd / k, tau_jdd / k
    damped = np.flatnonzero(dmp > 0)
    if damped.size:
        kd, dd = k[damped], dmp[damped]
        d = _damped_deflection(
            trajectory.t, tau_j[:, damped], tau_jd[:, damped], tau_jdd[:, damped], kd, dd
        )
        d_d = (tau_j[:, damped] - kd * d) / dd
        defl[:, damped] = d
        defl_d[:, damped] = d_d
        defl_dd[:, damped] = (tau_jd[:, damped] - kd * d_d) / dd
    return _motor_torque(emodel, q, qd, qdd, defl, defl_d, defl_dd, tau_j)
