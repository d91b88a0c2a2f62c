"""Differential kinematics: joint velocities for a twist, and the Jacobian's time derivative.

Lecture notes 003: the end-effector velocity is ṗ = J q̇, so q̇ = J⁻¹ ṗ where J is
square and non-singular; a redundant arm (more joints than task coordinates, like the
human arm or the 7-DOF Panda) has infinitely many solutions, q̇ = J⁺ ṗ + (I − J⁺J) z,
whose null-space part moves the elbow while the hand stays put.

Twists and Jacobian rows are ``[linear; angular]`` in the ``reference`` of
:func:`robodyn.jacobian` (``docs/conventions.md``): with ``"world"``, the velocity of
the frame's point and the angular velocity, both in base coordinates.
"""

from __future__ import annotations

import numpy as np

from .. import _validate
from ..model import REVOLUTE
from .analysis import select_rows
from .forward import forward_kinematics
from .jacobians import check_reference, jacobian

__all__ = ["frame_acceleration_bias", "jacobian_derivative", "joint_velocities"]

# Automatic damping (damping="auto"): active below this fraction of σ_max.
AUTO_DAMPING_THRESHOLD = 1e-2


def _batched(value, width: int, name: str) -> np.ndarray:
    a = _validate.real_array(value, name)
    if a.ndim == 0 or a.shape[-1] != width:
        raise ValueError(
            f"{name} must have shape ({width},) or (..., {width}), got shape {a.shape}"
        )
    if not np.isfinite(a).all():
        raise ValueError(f"{name} contains non-finite values (NaN or inf)")
    return a


def joint_velocities(
    model,
    q,
    twist,
    frame="tool",
    *,
    point=None,
    reference: str = "world",
    rows=None,
    damping=0.0,
    nullspace=None,
    rcond: float = 1e-12,
) -> np.ndarray:
    """Joint velocities q̇ ``(..., n)`` that give a frame the twist ``twist``.

    q̇ = J⁺_λ v + (I − J⁺J) z, computed from the SVD J = U Σ Vᵀ of the row-selected
    Jacobian: J⁺_λ = V diag(σ_i / (σ_i² + λ²)) Uᵀ over the singular values above
    ``rcond`` σ_max. With λ = 0 that is J⁻¹ for a square non-singular J, the
    minimum-norm solution for a redundant arm (more joints than rows) and the
    least-squares one for a deficient arm (fewer joints than rows; J q̇ = v then holds
    only where v is reachable). λ > 0 is damped least squares (Nakamura & Hanafusa,
    J. Dyn. Syst. Meas. Control 108(3), 1986; Wampler, IEEE Trans. SMC 16(1), 1986),
    which bounds q̇ near singularities at the price of a twist error.

    Args:
        model: the robot.
        q: joint positions ``(n,)`` or ``(..., n)``.
        twist: ``(r,)`` or ``(..., r)``, the desired ``[v; ω]`` components of the rows
            selected (all six by default): m/s and rad/s in ``reference``'s axes.
        frame, point, reference: as :func:`robodyn.jacobian`.
        rows: the Jacobian rows (task components) to satisfy, e.g. ``(0, 1)`` for a
            planar arm's x-y velocity (see :func:`robodyn.kinematics.analysis.select_rows`).
        damping: λ ≥ 0 (units of J's singular values), or ``"auto"``: λ² =
            (1 − (σ_min/ε)²) ε² where σ_min < ε = 10⁻² σ_max, else 0 — no damping
            away from singularities, full damping ε at them (the variable damping of
            Chiaverini, IEEE Trans. Robotics and Automation 13(3), 1997).
        nullspace: ``(n,)`` or ``(..., n)`` joint-velocity preference z (rad/s, m/s),
            projected by the exact null-space projector I − J⁺J (undamped, rank from
            ``rcond``) so it leaves J q̇ unchanged: J (I − J⁺J) z = 0. Only a
            redundant arm has a null space; elsewhere the projection is 0 except at
            singularities.
        rcond: singular values below ``rcond`` σ_max are treated as zero.

    Returns:
        ``(..., n)``; the leading axes of ``q``, ``twist`` and ``nullspace`` broadcast.
    """
    idx = select_rows(rows)
    jac = jacobian(model, q, frame, point=point, reference=reference)[..., idx, :]
    v = _batched(twist, idx.size, "twist")
    named = [("q", jac.shape[:-2]), ("twist", v.shape[:-1])]
    if nullspace is not None:
        z = _batched(nullspace, model.n, "nullspace")
        named.append(("nullspace", z.shape[:-1]))
    try:
        np.broadcast_shapes(*(s for _, s in named))
    except ValueError:
        got = ", ".join(f"{nm} {s}" for nm, s in named)
        raise ValueError(f"leading shapes do not broadcast: {got}") from None
    if isinstance(damping, str):
        if damping != "auto":
            raise ValueError(f"damping must be a number >= 0 or 'auto', got {damping!r}")
    elif not (np.isscalar(damping) and np.isfinite(damping) and damping >= 0):
        raise ValueError(f"damping must be a number >= 0 or 'auto', got {damping!r}")
    if not (np.isfinite(rcond) and 0 <= rcond < 1):
        raise ValueError(f"rcond must be a number in [0, 1), got {rcond!r}")
    u, s, vh = np.linalg.svd(jac, full_matrices=False)
    smax = s[..., :1]
    keep = s > rcond * smax
    if isinstance(damping, str):
        eps = AUTO_DAMPING_THRESHOLD * smax
        ratio = np.divide(s[..., -1:], eps, out=np.zeros_like(eps), where=eps > 0)
        lam2 = np.where(ratio < 1.0, (1.0 - ratio**2) * eps**2, 0.0)
    else:
        lam2 = float(damping) ** 2
    gain = np.where(keep, s / np.where(keep, s * s + lam2, 1.0), 0.0)
    qd = np.einsum("...kj,...k->...j", vh, gain * np.einsum("...ik,...i->...k", u, v))
    if nullspace is not None:
        comp = np.where(keep, np.einsum("...kj,...j->...k", vh, z), 0.0)
        qd = qd + z - np.einsum("...kj,...k->...j", vh, comp)
    return qd


def _velocities(model, q, qd, frame, point):
    """Per-body kinematics and the frame point's, all in base coordinates.

    Returns (z, p, w, v, k, pf, wf, vf): joint axes z (N, n, 3), body origins p
    (N, n, 3), body angular velocities w and origin velocities v (N, n, 3), the
    frame's body k, its point pf (N, 3), angular velocity wf and point velocity vf.
    """
    count, n = q.shape
    t = forward_kinematics(model, q)
    rot, p = t[..., :3, :3], t[..., :3, 3]
    z = np.einsum("sjab,jb->sja", rot, model.axis)
    w = np.zeros((count, n, 3))
    v = np.zeros((count, n, 3))
    for j in range(n):
        i = model.parent[j]
        if i >= 0:
            w[:, j] = w[:, i]
            v[:, j] = v[:, i] + np.cross(w[:, i], p[:, j] - p[:, i])
        if model.kind[j] == REVOLUTE:  # the axis passes through the body's origin
            w[:, j] += z[:, j] * qd[:, j, None]
        else:
            v[:, j] += z[:, j] * qd[:, j, None]
    k = model.frame_index(frame)
    body = int(model.frame_parent[k])
    tf = model.frame_placement[k]
    pt = np.zeros(3) if point is None else _validate.point(point, "point")
    if body < 0:
        pf = np.broadcast_to(tf[:3, :3] @ pt + tf[:3, 3], (count, 3))
        zero = np.zeros((count, 3))
        return z, p, w, v, body, pf, zero, zero, np.broadcast_to(tf[:3, :3], (count, 3, 3))
    rf = rot[:, body] @ tf[:3, :3]
    pf = p[:, body] + rot[:, body] @ tf[:3, 3] + rf @ pt
    wf = w[:, body]
    vf = v[:, body] + np.cross(wf, pf - p[:, body])
    return z, p, w, v, body, pf, wf, vf, rf


def jacobian_derivative(
    model, q, qd, frame="tool", *, point=None, reference: str = "world"
) -> np.ndarray:
    """Time derivative J̇ ``(..., 6, n)`` of :func:`robodyn.jacobian` along q̇.

    For acceleration-level work: ẍ = J q̈ + J̇ q̇ (see :func:`frame_acceleration_bias`).

    Derivation (base coordinates, body j's axis z_j through its origin p_j, ω_j its
    angular velocity, v_j its origin's velocity, p and v_p the frame point and its
    velocity): ż_j = ω_j × z_j, and column j of the ``"world"`` Jacobian is

    - revolute ``[z_j × (p − p_j); z_j]`` → ``[ż_j × (p − p_j) + z_j × (v_p − v_j); ż_j]``,
    - prismatic ``[z_j; 0]`` → ``[ż_j; 0]``;

    ``"spatial"`` (linear part at the base origin): revolute ``[p_j × z_j; z_j]`` →
    ``[v_j × z_j + p_j × ż_j; ż_j]``; ``"local"``: J_l = Bᵀ J_w with B = diag(R, R), R
    the frame's rotation, Ṙ = [ω]× R, so J̇_l = Bᵀ (J̇_w − diag([ω]×, [ω]×) J_w).
    Velocities come from one pass over the joints (parents first), vectorised with
    NumPy over the samples.

    Args:
        model: the robot.
        q, qd: joint positions and velocities ``(n,)`` or ``(..., n)``, same leading shape.
        frame, point, reference: as :func:`robodyn.jacobian`.

    Returns:
        ``(..., 6, n)``; columns of joints that do not move the frame are zero.
    """
    check_reference(reference)
    (qs, qds), lead = _validate.states(model, (q, "q"), (qd, "qd"))
    count, n = qs.shape
    z, p, w, v, body, pf, wf, vf, rf = _velocities(model, qs, qds, frame, point)
    jw = np.zeros((count, 6, n))
    jd = np.zeros((count, 6, n))
    j = body
    while j >= 0:
        zj = z[:, j]
        zdot = np.cross(w[:, j], zj)
        if model.kind[j] == REVOLUTE:
            if reference == "spatial":
                jw[:, :3, j] = np.cross(p[:, j], zj)
                jd[:, :3, j] = np.cross(v[:, j], zj) + np.cross(p[:, j], zdot)
            else:
                d = pf - p[:, j]
                jw[:, :3, j] = np.cross(zj, d)
                jd[:, :3, j] = np.cross(zdot, d) + np.cross(zj, vf - v[:, j])
            jw[:, 3:, j] = zj
            jd[:, 3:, j] = zdot
        else:
            jw[:, :3, j] = zj
            jd[:, :3, j] = zdot
        j = int(model.parent[j])
    if reference == "local":
        rt = np.swapaxes(rf, -1, -2)
        for blk in (slice(0, 3), slice(3, 6)):
            corr = jd[:, blk] - np.cross(wf[:, :, None], jw[:, blk], axis=1)
            jd[:, blk] = rt @ corr
    return jd.reshape((*lead, 6, n))


def frame_acceleration_bias(
    model, q, qd, frame="tool", *, point=None, reference: str = "world"
) -> np.ndarray:
    """The velocity-product term J̇ q̇ ``(..., 6)``: the frame's acceleration at q̈ = 0.

    d/dt (J q̇) = J q̈ + J̇ q̇. With ``reference="world"`` J q̇ = [v_p; ω] in base
    coordinates, so J̇ q̇ is ``[a_p; α]`` at q̈ = 0: the classical acceleration of the
    point and the angular acceleration. With ``"local"`` it is the derivative of the
    local components, Rᵀ a_p − ω_l × v_l (not Rᵀ a_p); with ``"spatial"`` the
    derivative of the spatial twist. Args as :func:`jacobian_derivative`.
    """
    jd = jacobian_derivative(model, q, qd, frame, point=point, reference=reference)
    qdv = _validate.real_array(qd, "qd")
    return np.einsum("...ij,...j->...i", jd, qdv.reshape((*jd.shape[:-2], model.n)))
