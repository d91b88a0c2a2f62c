"""Inverse kinematics of a frame: damped least squares (Levenberg-Marquardt), batched.

For a target pose ``T_d = (R_d, p_d)`` of a frame (base coordinates) the solver
minimises ``E(q) = ½ ‖e(q)‖²`` over ``q`` in the joint limits, with the error

    e(q) = [p_d − p(q);  log3(R_d R(q)ᵀ)]        (6,)  [m; rad], base axes

(only the first three rows with ``position_only``). ``log3`` is the rotation
vector (axis × angle, angle in [0, π]) of the matrix logarithm, computed robustly
near 0 and near π. Its derivative along ``q`` is ``−J(q)`` to first order, with
``J`` the world-aligned geometric Jacobian of the frame (rows ``[linear; angular]``,
``robodyn.jacobian(..., reference="world")``; Pinocchio's LOCAL_WORLD_ALIGNED).

Algorithm, per target (Numba kernels in ``_ik_kernels``, ``prange`` over chunks of
targets):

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

from .. import _validate
from .._validate import positive_float, positive_int
from ..model import REVOLUTE
from ._ik_kernels import _CONVERGED, _ik_batch, _target_defects

__all__ = ["REASONS", "IKResult", "inverse_kinematics"]

# Termination reasons, indexed by the kernel's reason code (kinematics/_ik_kernels.py).
REASONS = ("converged", "max iterations", "joint limits", "unreachable")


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


def _targets(target_pose, position_only: bool) -> tuple[np.ndarray, tuple[int, ...]]:
    """``target_pose`` as a C-contiguous (N, 4, 4) float64 array and its leading shape."""
    a = _validate.real_array(target_pose, "target_pose")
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

    Examples:
        >>> import numpy as np, robodyn
        >>> from robodyn import models
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> target = robodyn.frame_pose(arm, [0.3, 0.6])
        >>> found = robodyn.inverse_kinematics(arm, target, position_only=True)
        >>> bool(found.success)
        True
        >>> bool(np.allclose(robodyn.frame_pose(arm, found.q)[:2, 3], target[:2, 3]))
        True
    """
    k = model.frame_index(frame)
    targets, lead_t = _targets(target_pose, position_only)
    tol = positive_float(tol, "tol", allow_zero=True)
    damping = positive_float(damping, "damping")
    max_iterations = positive_int(max_iterations, "max_iterations")
    restarts = positive_int(restarts, "restarts", minimum=0)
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
