"""Inverse kinematics of a frame: damped least squares (Levenberg-Marquardt), batched.

For a target pose ``T_d = (R_d, p_d)`` of a frame (base coordinates) the solver
minimises ``E(q) = ½ ‖e(q)‖²`` over ``q`` in the joint limits, with the error

    e(q) = [p_d − p(q);  log3(R_d R(q)ᵀ)]        (6,)  [m; rad], base axes

(only the first three rows with ``position_only``). ``log3`` is the rotation
vector (axis × angle, angle in [0, π]) of the matrix logarithm, computed robustly
near 0 and near π. Its derivative along ``q`` is ``−J(q)`` to first order, with
``J`` the world-aligned geometric Jacobian of the frame (rows ``[linear; angular]``,
``robodyn.jacobian(..., reference="world")``; Pinocchio's LOCAL_WORLD_ALIGNED).

Algorithm, per target (one Numba kernel, ``prange`` over chunks of targets):

1. Levenberg-Marquardt step ``dq = (JᵀJ + λI)⁻¹ Jᵀ e``, solved in the smaller of
   the two equivalent forms, ``dq = Jᵀ (J Jᵀ + λI)⁻¹ e`` when the task has no more
   rows than the robot has joints (no null-space round-off for redundant arms), by
   a small in-kernel Cholesky factorisation.
2. Joint limits by projection: joints at a limit whose step points out of the box are
   frozen (their column removed) and the step is solved again; the remaining step is
   clamped into ``[q_min, q_max]``. A revolute joint whose range spans a full turn
   (``q_max − q_min >= 2π``, e.g. the UR5's ±2π) is not stopped at a limit: a step
   past it continues 2π back inside the range (the same pose). Every iterate, and so
   every returned ``q``, lies in the limits.
3. Trust-region control of the damping (Levenberg 1944, Marquardt 1963) with
   Nielsen's update: a trial point is accepted only if ``E`` decreases; then
   ``λ ← λ · max(1/3, 1 − (2ρ − 1)³)`` with ``ρ`` the ratio of actual to predicted
   decrease (predicted by the linear model with the clamped step), else
   ``λ ← λ ν``, ``ν ← 2ν``. ``λ`` starts at ``damping · max diag`` of the normal
   matrix and is kept above ``1e-12`` times that scale. As ``λ → 0`` near a
   solution the step becomes the Gauss-Newton (pseudo-inverse) step, so convergence
   is fast to ``tol = 1e-12``; far from one, or at a singularity, it is a short
   gradient step. This is the damped-least-squares inverse kinematics of Wampler
   (1986) and Nakamura & Hanafusa (1986) with the adaptive damping of Chan &
   Lawrence (1988); like Sugihara (2011) the damping never lets ``E`` grow, so an
   unreachable target ends at a stationary point of ``E`` instead of diverging.
4. An attempt ends converged (``‖e‖ ≤ tol``), after ``max_iterations``, or stalled:
   the damping needed to decrease ``E`` exceeds ``1e10`` times its scale, the step
   vanishes, or ``E`` has not halved over the last 10 iterations (a local minimum, a
   joint limit in the way, or an unreachable target; cutting such attempts short
   makes restarts cheap). A failed attempt restarts from the next of ``restarts``
   random configurations, drawn uniformly in the limits from
   ``numpy.random.default_rng(seed)`` (the same starts for every target, so a target
   solved in a batch gives the same result as solved alone). The best attempt
   (smallest ``‖e‖``) is returned.

Measured on random reachable targets (forward kinematics of joint values drawn in the
limits; 2 sets of 2,000 targets per robot, and ``benchmarks/inverse_kinematics.py``):
from a random start about half (PUMA 560, Panda) to 90 % (UR5) of single attempts
converge; with 50 restarts (the default) 100 % of the targets were solved, with 10
restarts 98.8-99.9 %: the PUMA's and the Panda's joint limits leave few of the
solution branches for many targets.

References:
    K. Levenberg, Quart. Appl. Math. 2 (1944) 164-168, doi:10.1090/qam/10666;
    D. W. Marquardt, J. SIAM 11(2) (1963) 431-441, doi:10.1137/0111030;
    H. B. Nielsen, "Damping parameter in Marquardt's method", report IMM-REP-1999-05,
    Technical University of Denmark (1999);
    C. W. Wampler, "Manipulator inverse kinematic solutions based on vector formulations
    and damped least-squares methods", IEEE Trans. SMC 16(1) (1986) 93-101;
    Y. Nakamura, H. Hanafusa, "Inverse kinematic solutions with singularity robustness
    for robot manipulator control", J. Dyn. Syst. Meas. Control 108(3) (1986) 163-171;
    S. K. Chan, P. D. Lawrence, "General inverse kinematics with the error damped
    pseudoinverse", Proc. IEEE ICRA 1988;
    T. Sugihara, "Solvability-unconcerned inverse kinematics by the Levenberg-Marquardt
    method", IEEE Trans. Robotics 27(5) (2011) 984-991, doi:10.1109/TRO.2011.2148230.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from .. import _validate
from .._batch import batch_kernel
from ..model import REVOLUTE
from ._kernels import body_poses
from .jacobians import _columns

__all__ = ["REASONS", "IKResult", "inverse_kinematics"]

# Termination reasons, indexed by the kernel's reason code.
REASONS = ("converged", "max iterations", "joint limits", "unreachable")
_CONVERGED, _MAX_ITERATIONS, _JOINT_LIMITS, _UNREACHABLE = range(4)

# Damping above this multiple of its scale without a decrease of E: the attempt stalled.
_STALL = 1e10
# Damping never goes below this multiple of its scale (keeps the Cholesky well posed).
_FLOOR = 1e-12
_TWO_PI = 2.0 * math.pi
# An attempt whose E has not halved over this many iterations is abandoned (stalled).
_WINDOW = 10


@dataclass(frozen=True)
class IKResult:
    """The solution of :func:`inverse_kinematics`; leading shape ``(...)`` of the targets.

    Attributes:
        q: ``(..., n)`` joint positions (rad, m), within ``[q_min, q_max]`` when limits
            are respected, also where the solve failed (then the best point found).
        success: ``(...)`` bool, converged: ``residual <= tol``.
        residual: ``(...)`` final ``‖e‖``, the norm of the error vector solved for
            (6 rows [m; rad] combined, or the 3 position rows with ``position_only``).
        position_error: ``(...)`` ``‖p_d − p(q)‖`` (m).
        rotation_error: ``(...)`` angle of ``R_d R(q)ᵀ`` (rad, in [0, π]), also reported
            with ``position_only``.
        iterations: ``(...)`` int64, Levenberg-Marquardt iterations summed over all
            attempts (each iteration is one trial point).
        reason: ``(...)`` str, one of :data:`REASONS`: ``"converged"``; ``"max
            iterations"`` (the best attempt ran out of iterations); ``"joint limits"``
            (the best attempt stopped with joints held at a limit that the error wants
            to cross); ``"unreachable"`` (the best attempt stalled: the error stopped
            decreasing, because the target is out of reach or every restart ended in
            a local minimum).
    """

    q: np.ndarray
    success: np.ndarray
    residual: np.ndarray
    position_error: np.ndarray
    rotation_error: np.ndarray
    iterations: np.ndarray
    reason: np.ndarray


@njit(cache=True, inline="always")
def _log3(m00, m01, m02, m10, m11, m12, m20, m21, m22):
    """Rotation vector (3 floats, angle in [0, π]) of the rotation matrix m."""
    vx = m21 - m12  # vee(M − Mᵀ) = 2 sin(θ) u
    vy = m02 - m20
    vz = m10 - m01
    s2 = math.sqrt(vx * vx + vy * vy + vz * vz)
    c = 0.5 * (m00 + m11 + m22 - 1.0)
    theta = math.atan2(0.5 * s2, c)
    if c > -0.99:  # θ below ~172°: θ u = θ / (2 sin θ) vee(M − Mᵀ)
        if theta < 1e-4:
            f = 0.5 + theta * theta / 12.0
        else:
            f = theta / s2
        return f * vx, f * vy, f * vz
    # Near π the skew part vanishes: u uᵀ = (sym(M) − c I) / (1 − c), sign from vee.
    k = 1.0 / (1.0 - c)
    d0 = (m00 - c) * k
    d1 = (m11 - c) * k
    d2 = (m22 - c) * k
    if d0 >= d1 and d0 >= d2:
        ux = math.sqrt(max(d0, 0.0))
        uy = 0.5 * (m01 + m10) * k / ux
        uz = 0.5 * (m02 + m20) * k / ux
    elif d1 >= d2:
        uy = math.sqrt(max(d1, 0.0))
        ux = 0.5 * (m01 + m10) * k / uy
        uz = 0.5 * (m12 + m21) * k / uy
    else:
        uz = math.sqrt(max(d2, 0.0))
        ux = 0.5 * (m02 + m20) * k / uz
        uy = 0.5 * (m12 + m21) * k / uz
    un = math.sqrt(ux * ux + uy * uy + uz * uz)
    if ux * vx + uy * vy + uz * vz < 0.0:
        un = -un
    f = theta / un
    return f * ux, f * uy, f * uz


@njit(cache=True)
def _pose_error(pk, q, joint, tf, target, rows, t, rl, pl, rf, pf, e):
    """Pose of the frame (rf (3, 3), pf (3,); poses of its ancestors in t) and the
    error e[:rows] = [p_d − p; log3(R_d Rᵀ)]; returns ½‖e[:rows]‖²."""
    if joint < 0:
        for a in range(3):
            for b in range(3):
                rf[a, b] = tf[a, b]
            pf[a] = tf[a, 3]
    else:
        body_poses(pk, q, joint, t, rl, pl)
        for a in range(3):
            r0 = t[joint, a, 0]
            r1 = t[joint, a, 1]
            r2 = t[joint, a, 2]
            for b in range(3):
                rf[a, b] = r0 * tf[0, b] + r1 * tf[1, b] + r2 * tf[2, b]
            pf[a] = t[joint, a, 3] + r0 * tf[0, 3] + r1 * tf[1, 3] + r2 * tf[2, 3]
    for a in range(3):
        e[a] = target[a, 3] - pf[a]
    if rows == 6:
        # M = R_d Rᵀ, entries m_ab = Σ_c R_d[a, c] R[b, c].
        m00 = target[0, 0] * rf[0, 0] + target[0, 1] * rf[0, 1] + target[0, 2] * rf[0, 2]
        m01 = target[0, 0] * rf[1, 0] + target[0, 1] * rf[1, 1] + target[0, 2] * rf[1, 2]
        m02 = target[0, 0] * rf[2, 0] + target[0, 1] * rf[2, 1] + target[0, 2] * rf[2, 2]
        m10 = target[1, 0] * rf[0, 0] + target[1, 1] * rf[0, 1] + target[1, 2] * rf[0, 2]
        m11 = target[1, 0] * rf[1, 0] + target[1, 1] * rf[1, 1] + target[1, 2] * rf[1, 2]
        m12 = target[1, 0] * rf[2, 0] + target[1, 1] * rf[2, 1] + target[1, 2] * rf[2, 2]
        m20 = target[2, 0] * rf[0, 0] + target[2, 1] * rf[0, 1] + target[2, 2] * rf[0, 2]
        m21 = target[2, 0] * rf[1, 0] + target[2, 1] * rf[1, 1] + target[2, 2] * rf[1, 2]
        m22 = target[2, 0] * rf[2, 0] + target[2, 1] * rf[2, 1] + target[2, 2] * rf[2, 2]
        e[3], e[4], e[5] = _log3(m00, m01, m02, m10, m11, m12, m20, m21, m22)
    acc = 0.0
    for a in range(rows):
        acc += e[a] * e[a]
    return 0.5 * acc


@njit(cache=True)
def _cholesky_solve(a, b, k):
    """Solve a[:k, :k] x = b[:k] in place (b becomes x) by Cholesky, reading the lower
    triangle of ``a`` (overwritten by the factor); False if ``a`` is not positive definite."""
    for j in range(k):
        s = a[j, j]
        for p in range(j):
            s -= a[j, p] * a[j, p]
        if not s > 0.0:
            return False
        d = math.sqrt(s)
        a[j, j] = d
        for i in range(j + 1, k):
            s = a[i, j]
            for p in range(j):
                s -= a[i, p] * a[j, p]
            a[i, j] = s / d
    for i in range(k):  # L z = b
        s = b[i]
        for p in range(i):
            s -= a[i, p] * b[p]
        b[i] = s / a[i, i]
    for i in range(k - 1, -1, -1):  # Lᵀ x = z
        s = b[i]
        for p in range(i + 1, k):
            s -= a[p, i] * b[p]
        b[i] = s / a[i, i]
    return True


@njit(cache=True)
def _step(jac, e, rows, n, lam, task, m, y, dq):
    """Damped least-squares step dq (n,) = (JᵀJ + λI)⁻¹ Jᵀ e for J = jac[:rows].

    ``task``: solve the equivalent ``dq = Jᵀ (J Jᵀ + λI)⁻¹ e`` (rows × rows). Returns
    False if the factorisation fails (round-off with a tiny λ).
    """
    if task:
        for a in range(rows):
            for b in range(a + 1):
                s = 0.0
                for j in range(n):
                    s += jac[a, j] * jac[b, j]
                m[a, b] = s
            m[a, a] += lam
            y[a] = e[a]
        if not _cholesky_solve(m, y, rows):
            return False
        for j in range(n):
            s = 0.0
            for a in range(rows):
                s += jac[a, j] * y[a]
            dq[j] = s
        return True
    for i in range(n):
        for k in range(i + 1):
            s = 0.0
            for a in range(rows):
                s += jac[a, i] * jac[a, k]
            m[i, k] = s
        m[i, i] += lam
        s = 0.0
        for a in range(rows):
            s += jac[a, i] * e[a]
        dq[i] = s
    return _cholesky_solve(m, dq, n)


@batch_kernel
def _ik_batch(
    pk, bounds, starts, targets, q0, joint, tf, fpar, ipar, q_out, err_out, info, nchunks
):
    """Solve every target (count, 4, 4); see the module docstring for the algorithm.

    bounds (2, n) [q_min; q_max] (±inf: none); starts (restarts, n) restart points;
    q0 (1 or count, n) first starts; fpar [tol, damping]; ipar [max_iterations, rows].
    Writes q_out (count, n), err_out (count, 3) [‖e‖, position error, rotation
    angle], info (count, 2) [iterations, reason code].
    """
    count = targets.shape[0]
    n = pk.shape[0]
    tol = fpar[0]
    tau = fpar[1]
    max_iter = ipar[0]
    rows = ipar[1]
    nstarts = starts.shape[0]
    task = rows <= n
    msize = rows if task else n
    e_tol = 0.5 * tol * tol
    for c in prange(nchunks):
        # Two pose buffers (current point and trial point) swapped on acceptance.
        t2 = np.empty((2, n, 4, 4))
        rf2 = np.empty((2, 3, 3))
        pf2 = np.empty((2, 3))
        e2 = np.empty((2, 6))
        rl = np.empty((3, 3))
        pl = np.empty(3)
        jac = np.zeros((6, n))
        m = np.empty((msize, msize))
        y = np.empty(6)
        dq = np.empty(n)
        q = np.empty(n)
        qt = np.empty(n)
        qbest = np.empty(n)
        frozen = np.empty(n, np.bool_)
        for s in range(c * count // nchunks, (c + 1) * count // nchunks):
            target = targets[s]
            qs = q0[s] if q0.shape[0] > 1 else q0[0]
            best = np.inf
            best_reason = _UNREACHABLE
            total = 0
            for attempt in range(nstarts + 1):
                src = qs if attempt == 0 else starts[attempt - 1]
                for j in range(n):
                    q[j] = min(max(src[j], bounds[0, j]), bounds[1, j])
                cur = 0
                energy = _pose_error(
                    pk, q, joint, tf, target, rows, t2[0], rl, pl, rf2[0], pf2[0], e2[0]
                )
                reason = _MAX_ITERATIONS
                mark = energy
                held = False
                lam = -1.0
                nu = 2.0
                scale = 1.0
                it = 0
                while True:
                    if energy <= e_tol:
                        reason = _CONVERGED
                        break
                    if it >= max_iter:
                        reason = _MAX_ITERATIONS
                        break
                    if it % _WINDOW == 0:  # too slow: E must halve every _WINDOW steps
                        if it > 0 and energy > 0.5 * mark:
                            reason = _JOINT_LIMITS if held else _UNREACHABLE
                            break
                        mark = energy
                    it += 1
                    e = e2[cur]
                    for a in range(6):
                        for j in range(n):
                            jac[a, j] = 0.0
                    if joint >= 0:
                        pf = pf2[cur]
                        _columns(pk, t2[cur], joint, pf[0], pf[1], pf[2], 0, rf2[cur], jac)
                    if lam < 0.0:  # first iteration of the attempt: the damping's scale
                        big = 0.0
                        if task:
                            for a in range(rows):
                                d = 0.0
                                for j in range(n):
                                    d += jac[a, j] * jac[a, j]
                                big = max(big, d)
                        else:
                            for j in range(n):
                                d = 0.0
                                for a in range(rows):
                                    d += jac[a, j] * jac[a, j]
                                big = max(big, d)
                        scale = big if big > 0.0 else 1.0
                        lam = tau * scale
                    # Step, freezing joints held at a limit that the step would cross.
                    held = False
                    for j in range(n):
                        frozen[j] = False
                    ok = True
                    for _ in range(3):
                        ok = _step(jac, e, rows, n, lam, task, m, y, dq)
                        if not ok:
                            break
                        more = False
                        for j in range(n):
                            if (
                                not frozen[j]
                                and bounds[2, j] == 0.0
                                and (
                                    (q[j] <= bounds[0, j] and dq[j] < 0.0)
                                    or (q[j] >= bounds[1, j] and dq[j] > 0.0)
                                )
                            ):
                                frozen[j] = True
                                held = True
                                more = True
                                for a in range(rows):
                                    jac[a, j] = 0.0
                        if not more:
                            break
                    if ok:
                        dmax = 0.0
                        qabs = 0.0
                        for j in range(n):
                            x = q[j] + dq[j]
                            if x > bounds[1, j]:  # past a limit: a turn back, or the limit
                                if bounds[2, j] != 0.0 and x - _TWO_PI >= bounds[0, j]:
                                    x -= _TWO_PI
                                else:
                                    x = bounds[1, j]
                                    dq[j] = x - q[j]
                            elif x < bounds[0, j]:
                                if bounds[2, j] != 0.0 and x + _TWO_PI <= bounds[1, j]:
                                    x += _TWO_PI
                                else:
                                    x = bounds[0, j]
                                    dq[j] = x - q[j]
                            qt[j] = x
                            dmax = max(dmax, abs(dq[j]))
                            qabs = max(qabs, abs(q[j]))
                        if dmax <= 1e-15 * (1.0 + qabs):  # no move left: stationary
                            reason = _JOINT_LIMITS if held else _UNREACHABLE
                            break
                        trial = 1 - cur
                        et = e2[trial]
                        e_trial = _pose_error(
                            pk,
                            qt,
                            joint,
                            tf,
                            target,
                            rows,
                            t2[trial],
                            rl,
                            pl,
                            rf2[trial],
                            pf2[trial],
                            et,
                        )
                        if e_trial < energy:
                            # Decrease predicted by the linear model: eᵀJd − ½‖Jd‖².
                            pred = 0.0
                            for a in range(rows):
                                jd = 0.0
                                for j in range(n):
                                    jd += jac[a, j] * dq[j]
                                pred += e[a] * jd - 0.5 * jd * jd
                            rho = (energy - e_trial) / pred if pred > 0.0 else 1.0
                            g = 2.0 * rho - 1.0
                            lam *= max(1.0 / 3.0, 1.0 - g * g * g)
                            lam = max(lam, _FLOOR * scale)
                            nu = 2.0
                            for j in range(n):
                                q[j] = qt[j]
                            cur = trial
                            energy = e_trial
                            continue
                    lam *= nu
                    nu *= 2.0
                    if lam > _STALL * scale:
                        reason = _JOINT_LIMITS if held else _UNREACHABLE
                        break
                total += it
                if energy < best:
                    best = energy
                    best_reason = reason
                    for j in range(n):
                        qbest[j] = q[j]
                if reason == _CONVERGED:
                    break
            for j in range(n):
                q_out[s, j] = qbest[j]
            e = e2[0]
            _pose_error(pk, qbest, joint, tf, target, 6, t2[0], rl, pl, rf2[0], pf2[0], e)
            err_out[s, 0] = math.sqrt(2.0 * best)
            err_out[s, 1] = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
            err_out[s, 2] = math.sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5])
            info[s, 0] = total
            info[s, 1] = best_reason


@njit(cache=True)
def _target_defects(t, rotations):
    """Worst defects of the transforms t (N, 4, 4): (any non-finite, largest deviation
    of the last row from [0, 0, 0, 1], of R Rᵀ from I, smallest det R)."""
    bad = False
    row = 0.0
    ortho = 0.0
    det = np.inf
    for s in range(t.shape[0]):
        for a in range(4):
            for b in range(4):
                if not np.isfinite(t[s, a, b]):
                    bad = True
        for b in range(4):
            row = max(row, abs(t[s, 3, b] - (1.0 if b == 3 else 0.0)))
        if rotations:
            for a in range(3):
                for b in range(3):
                    d = t[s, a, 0] * t[s, b, 0] + t[s, a, 1] * t[s, b, 1] + t[s, a, 2] * t[s, b, 2]
                    ortho = max(ortho, abs(d - (1.0 if a == b else 0.0)))
            d = (
                t[s, 0, 0] * (t[s, 1, 1] * t[s, 2, 2] - t[s, 1, 2] * t[s, 2, 1])
                - t[s, 0, 1] * (t[s, 1, 0] * t[s, 2, 2] - t[s, 1, 2] * t[s, 2, 0])
                + t[s, 0, 2] * (t[s, 1, 0] * t[s, 2, 1] - t[s, 1, 1] * t[s, 2, 0])
            )
            det = min(det, d)
    return bad, row, ortho, det


def _targets(target_pose, position_only: bool) -> tuple[np.ndarray, tuple[int, ...]]:
    """``target_pose`` as a C-contiguous (N, 4, 4) float64 array and its leading shape."""
    try:
        a = np.asarray(target_pose, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(
            f"target_pose must be an array of shape (4, 4) or (..., 4, 4), got {target_pose!r}"
        ) from None
    if a.ndim < 2 or a.shape[-2:] != (4, 4):
        raise ValueError(f"target_pose must have shape (4, 4) or (..., 4, 4), got shape {a.shape}")
    lead = a.shape[:-2]
    flat = np.ascontiguousarray(a.reshape((math.prod(lead), 4, 4)))
    bad, row, ortho, det = _target_defects(flat, not position_only)
    if bad:
        raise ValueError("target_pose contains non-finite values (NaN or inf)")
    if row > 0.0:
        raise ValueError(
            "target_pose: the last row of a homogeneous transform must be [0, 0, 0, 1]"
        )
    if ortho > 1e-6 or det < 0.0:
        raise ValueError(
            "target_pose: the rotation block is not a proper rotation matrix "
            f"(|R Rᵀ − I| up to {ortho:.2e}, det R down to {det:.3g})"
        )
    return flat, lead


class _Setup:
    """What a call derives from the model alone (cached per model; never returned)."""

    def __init__(self, model):
        span = np.where(model.kind == REVOLUTE, 2.0 * np.pi, 2.0)
        lo, hi = model.q_min, model.q_max
        flo, fhi = np.isfinite(lo), np.isfinite(hi)
        # Restarts are drawn in the limits, or in (−π, π) for an unlimited revolute
        # joint, (−1, 1) m for an unlimited prismatic one, a span of 2π or 2 m from a
        # one-sided limit.
        self.box_lo = np.where(flo, lo, np.where(fhi, hi - span, -0.5 * span))
        self.box_hi = np.where(fhi, hi, self.box_lo + span)
        self.q_mid = (0.5 * (self.box_lo + self.box_hi)).reshape(1, model.n)
        # Row 2 flags revolute joints whose range spans a turn: a step past one limit
        # continues 2π back inside (the same pose) instead of stopping at the limit.
        turn = (model.kind == REVOLUTE) & (hi - lo >= 2.0 * np.pi)
        self.bounds = {
            True: np.stack([lo, hi, turn.astype(np.float64)]),
            False: np.array(
                [np.full(model.n, -np.inf), np.full(model.n, np.inf), np.zeros(model.n)]
            ),
        }
        self.unlimited = (model.kind == REVOLUTE) & ~flo & ~fhi
        self.starts = {}

    def restart_points(self, restarts: int, seed, respect_limits: bool) -> np.ndarray:
        """(restarts, n) points drawn uniformly in the box by ``default_rng(seed)``."""
        key = (restarts, seed, respect_limits)
        cacheable = isinstance(seed, (int, np.integer)) and not isinstance(seed, bool)
        if cacheable and key in self.starts:
            return self.starts[key]
        rng = np.random.default_rng(seed)
        b = self.bounds[respect_limits]
        u = rng.uniform(size=(restarts, self.box_lo.shape[0]))
        pts = np.clip(self.box_lo + u * (self.box_hi - self.box_lo), b[0], b[1])
        if cacheable:
            if len(self.starts) >= 16:
                self.starts.clear()
            self.starts[key] = pts
        return pts


_SETUPS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_REASON_NAMES = np.array(REASONS)


def _setup(model) -> _Setup:
    try:
        return _SETUPS[model]
    except KeyError:
        st = _SETUPS[model] = _Setup(model)
        return st


def _positive_int(value, name: str, minimum: int) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _positive_float(value, name: str, allow_zero: bool) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v) or v < 0.0 or (v == 0.0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be a finite number {bound}, got {value!r}")
    return v


def inverse_kinematics(
    model,
    target_pose,
    frame="tool",
    q0=None,
    *,
    position_only: bool = False,
    tol: float = 1e-12,
    max_iterations: int = 200,
    restarts: int = 50,
    seed=0,
    damping: float = 1e-3,
    respect_limits: bool = True,
    wrap: bool = False,
) -> IKResult:
    """Joint positions that put ``frame`` at ``target_pose`` (Levenberg-Marquardt).

    The algorithm, its error vector and its references are in the module docstring.

    Args:
        model: the robot.
        target_pose: desired pose of the frame in the base frame, ``(4, 4)`` or a batch
            ``(..., 4, 4)`` (homogeneous transforms, m). With ``position_only`` only
            the position column is used (the rotation block is not checked).
        frame: a frame name (``model.frame_names``) or index; default ``"tool"``.
        q0: first start ``(n,)`` or per target ``(..., n)`` (rad, m; leading axes
            broadcast against the targets'), clamped into the limits. Default: the
            middle of each joint's range (0 for an unlimited revolute joint).
        position_only: solve for the position of the frame's origin only (3 rows).
        tol: success when ``‖e‖ <= tol`` (the combined 6-vector [m; rad], or the
            3-vector of the position in m).
        max_iterations: Levenberg-Marquardt iterations per attempt (>= 1).
        restarts: further attempts from random starts after a failed one (>= 0).
        seed: seed of ``numpy.random.default_rng`` drawing the restart points (the
            same seed gives the same result).
        damping: initial damping λ relative to the largest diagonal entry of the normal
            matrix (> 0); it then adapts.
        respect_limits: keep every iterate in ``[model.q_min, model.q_max]``.
        wrap: return unlimited revolute joints wrapped into (−π, π] (off by default,
            which keeps solutions continuous with ``q0``).

    Returns:
        :class:`IKResult` with ``q`` of shape ``(..., n)`` and ``success``,
        ``residual``, ``position_error``, ``rotation_error``, ``iterations``,
        ``reason`` of shape ``(...)``, the leading shape of the targets (and ``q0``).
        A failed solve is not an error: ``success`` is False, ``q`` the best point
        found and ``reason`` says why.
    """
    k = model.frame_index(frame)
    targets, lead_t = _targets(target_pose, position_only)
    tol = _positive_float(tol, "tol", allow_zero=True)
    damping = _positive_float(damping, "damping", allow_zero=False)
    max_iterations = _positive_int(max_iterations, "max_iterations", 1)
    restarts = _positive_int(restarts, "restarts", 0)
    n = model.n
    st = _setup(model)
    if q0 is None:
        q0s, lead_q = st.q_mid, ()
    else:
        q0s, lead_q = _validate.state(model, q0, "q0")
    if lead_q == lead_t or lead_q == ():
        lead = lead_t
    else:
        try:
            lead = np.broadcast_shapes(lead_t, lead_q)
        except ValueError:
            raise ValueError(
                f"q0 has leading shape {lead_q} but target_pose has {lead_t}; they must be "
                "equal or broadcast"
            ) from None
    count = math.prod(lead)
    if lead_t != lead:
        targets = np.ascontiguousarray(
            np.broadcast_to(targets.reshape((*lead_t, 4, 4)), (*lead, 4, 4))
        ).reshape(count, 4, 4)
    if lead_q != lead and lead_q != ():
        q0s = np.ascontiguousarray(np.broadcast_to(q0s.reshape((*lead_q, n)), (*lead, n)))
        q0s = q0s.reshape(count, n)
    respect_limits = bool(respect_limits)
    bounds = st.bounds[respect_limits]
    starts = st.restart_points(restarts, seed, respect_limits)
    fpar = np.array([tol, damping])
    ipar = np.array([max_iterations, 3 if position_only else 6], dtype=np.int64)
    q = np.empty((count, n))
    err = np.empty((count, 3))
    info = np.empty((count, 2), dtype=np.int64)
    _ik_batch(
        count,
        model.packed,
        bounds,
        starts,
        targets,
        q0s,
        model.frame_parent[k],
        model.frame_placement[k],
        fpar,
        ipar,
        q,
        err,
        info,
    )
    if wrap:
        free = st.unlimited if respect_limits else model.kind == REVOLUTE
        q[:, free] = np.pi - np.mod(np.pi - q[:, free], 2.0 * np.pi)
    return IKResult(
        q=q.reshape((*lead, n)),
        success=(info[:, 1] == _CONVERGED).reshape(lead),
        residual=err[:, 0].reshape(lead),
        position_error=err[:, 1].reshape(lead),
        rotation_error=err[:, 2].reshape(lead),
        iterations=info[:, 0].reshape(lead),
        reason=_REASON_NAMES[info[:, 1]].reshape(lead),
    )
