"""Least-squares estimation of the base parameters from measured motion and torques.

The inverse dynamic model, linear in the base parameters, is sampled along the
measured motion and stacked (Gautier & Khalil's IDIM-LS; Khalil & Dombre, "Modeling,
Identification and Control of Robots", 2002, ch. 12):

    Γ_meas − K (q − q_rest) = W β + ρ,   W = [Y_b(q_1, q̇_1, q̈_1); …] ((N·n, r))

- ordinary least squares: β̂ = argmin |W β − Γ|², σ² = |ρ|² / (N n − r),
  cov(β̂) = σ² (WᵀW)⁻¹;
- weighted least squares: every equation multiplied by a weight w (the inverse of its
  noise standard deviation); ``weights="joint"`` estimates one standard deviation per
  joint from the ordinary fit's residuals, σ_j² = |ρ_j|² / (N − r / n), refits with
  w_j = 1 / σ_j, and re-estimates σ_j from that fit's residuals (three rounds: the
  ordinary fit, driven by the large joints, leaks into the small joints' residuals)
  (Gautier & Poignet, "Extended Kalman filtering and weighted least
  squares dynamic identification of robot", Control Engineering Practice 9(12) 2001,
  1361-1372). The covariance is s² (WᵀΣ⁻¹W)⁻¹ with s² the
  weighted residual variance.

The standard deviations are those of the least-squares theory (independent zero-mean
noise, W exact); they say nothing about errors of the model structure.

Physical consistency (``physical=True``): the standard parameters π are estimated
instead, min |W (B π) − Γ|² (weighted), with each body's pseudo-inertia
J = [[Σ, h], [hᵀ, m]] (Σ = ½ tr(I_O) 1 − I_O, h = m c) written J = L Lᵀ, L lower
triangular (10 numbers, the body's parameter count), which is exactly the set of
physically consistent bodies (mass ≥ 0, inertia positive semi-definite and satisfying
the triangle inequality: Wensing, Kim & Slotine, "Linear matrix inequalities for
physically consistent inertial parameter identification", IEEE RA-L 3(1) 2018,
doi:10.1109/LRA.2017.2729659), and armature and friction ≥ 0 (bounds), solved with
``scipy.optimize.least_squares``. A small pull towards the model's own parameters
(weight 10⁻³ of the smallest singular value of W) fixes the directions the torques do
not see.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import _validate
from .._validate import positive_int
from ..dynamics.rnea import gravity_vector
from ..model import Model
from .base import BaseParameters, base_parameters
from .linear_model import parameter_count, parameters, regressor, spring_torque

__all__ = ["Identification", "IdentificationWarning", "identify", "mass_matrix_eigenvalues"]


class IdentificationWarning(UserWarning):
    """An identification result is suspect (poor excitation, B(q) not positive definite)."""


@dataclass(frozen=True, eq=False)
class Identification:
    """The result of :func:`identify`.

    Attributes:
        values: (r,) the identified base parameters β̂ (SI units), ``base.names`` order.
        std: (r,) their standard deviations.
        relative_std: (r,) std / |value| (inf where the value is 0).
        covariance: (r, r).
        residual: (..., n) measured minus predicted torques on the data (N·m, N).
        rms_residual: (n,) per joint.
        sigma: (n,) the per-joint noise standard deviations used as weights
            (``weights="joint"``), else the square root of the residual variance.
        condition_number: of the (weighted) stacked base regressor W with unit-norm
            columns (as :func:`regressor_condition` with ``scaled=True``).
        positive_definite: whether B(q) of the identified model is positive definite
            at every checked sample of the data; ``min_mass_eigenvalue`` the smallest
            eigenvalue found (kg·m²).
        standard: (p,) physically consistent standard parameters (``physical=True``),
            else None; ``robodyn.identification.with_parameters(model, standard)`` is a
            valid model, and ``values`` are then its base parameters (``std`` and
            ``covariance`` stay those of the unconstrained estimate).
        base: the :class:`BaseParameters`; model: the model whose kinematics were used.
    """

    values: np.ndarray
    std: np.ndarray
    relative_std: np.ndarray
    covariance: np.ndarray = field(repr=False)
    residual: np.ndarray = field(repr=False)
    rms_residual: np.ndarray
    sigma: np.ndarray
    condition_number: float
    positive_definite: bool
    min_mass_eigenvalue: float
    standard: np.ndarray | None = field(repr=False)
    base: BaseParameters = field(repr=False)
    model: Model = field(repr=False)

    @property
    def names(self) -> tuple[str, ...]:
        """The base parameters' names (``base.names``)."""
        return self.base.names

    def predict(self, q, qd, qdd) -> np.ndarray:
        """Torques ``(..., n)`` of the identified model, Y_b β̂ + K (q − q_rest)."""
        y = regressor(self.model, q, qd, qdd, actuators=self.base.actuators)
        return self.base.regressor(y) @ self.values + spring_torque(self.model, q)


def mass_matrix_eigenvalues(model: Model, q, *, base: BaseParameters, values) -> np.ndarray:
    """Eigenvalues ``(..., n)`` (ascending) of B(q) built from base parameters β.

    Column k of B(q) is Y_b(q, 0, e_k) β with gravity off (friction is zero at rest),
    armature included when ``base.actuators``.

    Args:
        model: the robot ``base`` belongs to.
        q: joint positions ``(n,)`` or ``(..., n)`` (rad, m).
        base: the :class:`BaseParameters` the values are of.
        values: β ``(base.count,)``, e.g. :attr:`Identification.values`.
    """
    if not isinstance(base, BaseParameters):
        raise ValueError(f"base must be a BaseParameters, got {type(base).__name__}")
    qs, lead = _validate.state(model, q, "q")
    beta = np.asarray(values, dtype=np.float64)
    if beta.shape != (base.count,):
        raise ValueError(f"values must have shape ({base.count},), got shape {beta.shape}")
    n = model.n
    count = qs.shape[0]
    qrep = np.repeat(qs[:, None, :], n, axis=1)
    eye = np.broadcast_to(np.eye(n), (count, n, n))
    zero = np.zeros_like(qrep)
    y = regressor(model, qrep, zero, eye, gravity=np.zeros(3), actuators=base.actuators)
    b = base.regressor(y) @ beta  # (count, column k, row i)
    b = 0.5 * (b + np.swapaxes(b, -1, -2))
    return np.linalg.eigvalsh(b).reshape((*lead, n))


def _weights(weights, tau_shape, n):
    if weights is None or (isinstance(weights, str) and weights == "joint"):
        return weights
    w = np.asarray(weights, dtype=np.float64)
    try:
        w = np.broadcast_to(w, tau_shape)
    except ValueError:
        raise ValueError(
            f"weights must be None, 'joint' or an array broadcastable to tau's shape "
            f"{tau_shape} (e.g. ({n},)), got shape {w.shape}"
        ) from None
    if not (np.isfinite(w).all() and (w > 0).all()):
        raise ValueError("weights must be finite and > 0")
    return w.reshape(-1)


def _solve(a, b):
    """Least squares: (β, (AᵀA)⁻¹, singular values of A, residual).

    Through the normal equations of the column-equilibrated A (an r × r eigenproblem,
    relative accuracy ~ε·cond² ≤ 1e-8), or the SVD of A itself when cond > 1e4.
    """
    norms = np.linalg.norm(a, axis=0)
    d = 1.0 / np.where(norms > 0, norms, 1.0)
    ad = a * d
    lam, vec = np.linalg.eigh(ad.T @ ad)
    lam = np.maximum(lam[::-1], 0.0)
    vec = vec[:, ::-1]
    if lam[-1] > lam[0] * 1e-8:
        s = np.sqrt(lam)
        inv2 = 1.0 / lam
        beta_d = vec @ (inv2 * (vec.T @ (ad.T @ b)))
    else:
        u, s, vt = np.linalg.svd(ad, full_matrices=False)
        vec = vt.T
        keep = s > s[0] * a.shape[0] * np.finfo(float).eps
        inv = np.where(keep, 1.0 / np.where(keep, s, 1.0), 0.0)
        inv2 = inv**2
        beta_d = vec @ (inv * (u.T @ b))
    cov = d[:, None] * ((vec * inv2) @ vec.T) * d[None, :]
    beta = d * beta_d
    return beta, cov, s, b - a @ beta


def identify(
    model: Model,
    q,
    qd,
    qdd,
    tau,
    *,
    weights=None,
    gravity=None,
    base: BaseParameters | None = None,
    actuators: bool = True,
    physical: bool = False,
    check_samples: int = 1000,
) -> Identification:
    """Identify the base parameters from motion (q, q̇, q̈) and joint torques τ.

    Args:
        model: the robot's kinematics (and gravity, and any joint springs, which are
            subtracted as known); its inertial and friction values are not used, except
            as the prior of ``physical=True``.
        q, qd, qdd, tau: ``(..., n)`` samples (rad, rad/s, rad/s², N·m; m, N for
            prismatic joints) with the same leading shape, e.g. from a
            :class:`robodyn.trajectory.Trajectory` or :func:`filter_measurements`.
        weights: None (ordinary least squares), ``"joint"`` (one noise level per joint,
            estimated; see the module docstring) or an array broadcastable to τ's shape
            of positive weights multiplying each equation.
        gravity: ``(3,)`` gravity in the base frame during the measurements (m/s²);
            ``None``: ``model.gravity``. The default ``base`` is computed in it too;
            a given ``base`` must come from a model with the same gravity direction
            (which groupings are identifiable depends on it).
        base: the base parameters to identify (default ``base_parameters(model,
            actuators=actuators)``).
        actuators: identify armature and friction too (when ``base`` is not given).
        physical: also fit physically consistent standard parameters (slower).
        check_samples: at most this many samples (evenly spread over the data) where
            B(q) of the identified model is checked for positive definiteness.

    Emits an :class:`IdentificationWarning` when the data do not excite every base
    parameter (condition number above 10⁶) or when B(q) is not positive definite.

    Examples:
        Exact torques along a Fourier excitation give back the base parameters, e.g.
        MX1 + l1 m2 = m1 lc1 + l1 m2 = 1.5 kg·m (lecture 004's regrouping):

        >>> import numpy as np, robodyn
        >>> from robodyn import identification, models
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> motion = identification.fourier_trajectory(
        ...     a=[[0.5, 0.2], [0.4, -0.3]], b=[[0.3, 0.1], [-0.2, 0.2]], offset=[0.0, 0.5],
        ...     frequency=0.2, duration=5.0, rate=100)
        >>> tau = robodyn.inverse_dynamics(arm, motion.q, motion.qd, motion.qdd)
        >>> found = identification.identify(arm, motion.q, motion.qd, motion.qdd, tau)
        >>> found.base.names[0], round(float(found.values[0]), 6)
        ('MX1', 1.5)
    """
    (qs, qds, qdds, ts), lead = _validate.states(
        model, (q, "q"), (qd, "qd"), (qdd, "qdd"), (tau, "tau")
    )
    if gravity is not None:
        model = model.replace(gravity=gravity_vector(model, gravity))
    if base is None:
        base = base_parameters(model, actuators=actuators)
    elif not isinstance(base, BaseParameters):
        raise ValueError(f"base must be a BaseParameters, got {type(base).__name__}")
    elif (
        base.matrix.shape[1] != parameter_count(model, actuators=base.actuators)
        or base.model_name != model.name
    ):
        raise ValueError(
            f"base (of model {base.model_name!r}, {base.matrix.shape[1]} standard "
            f"parameters) does not belong to model {model.name!r}"
        )
    n = model.n
    r = base.count
    rows = ts.size
    if rows <= r:
        raise ValueError(
            f"{ts.shape[0]} samples give {rows} equations for {r} base parameters; "
            "more samples are needed"
        )
    check_samples = positive_int(check_samples, "check_samples")
    w = _weights(weights, ts.shape, n)
    y = base.regressor(regressor(model, qs, qds, qdds, actuators=base.actuators))
    a = y.reshape(rows, r)
    b = (ts - spring_torque(model, qs)).reshape(rows)
    dof = rows - r
    if isinstance(w, str):  # "joint": OLS, then three rounds of per-joint σ and WLS
        res = _solve(a, b)[3]
        for _ in range(3):
            sigma = np.sqrt(np.sum(res.reshape(-1, n) ** 2, axis=0) / (ts.shape[0] - r / n))
            sigma = np.where(sigma > 0, sigma, sigma.max() if sigma.max() > 0 else 1.0)
            w = np.tile(1.0 / sigma, ts.shape[0])
            res = b - a @ _solve(a * w[:, None], b * w)[0]
    if w is None:
        beta, cov, s, res = _solve(a, b)
        s2 = res @ res / dof
        sigma = np.full(n, np.sqrt(s2))
    else:
        beta, cov, s, res = _solve(a * w[:, None], b * w)
        s2 = res @ res / dof
        if weights is not None and not isinstance(weights, str):
            sigma = np.sqrt(s2) / np.sqrt(np.mean(w.reshape(-1, n) ** 2, axis=0))
    cov = cov * s2
    cond = float(s[0] / s[-1]) if s[-1] > 0 else float("inf")
    if cond > 1e6:
        warnings.warn(
            f"the data excite the {r} base parameters poorly (condition number {cond:.3g}); "
            "the estimates of some are unreliable",
            IdentificationWarning,
            stacklevel=2,
        )
    standard = None
    if physical:
        wa = a if w is None else a * w[:, None]
        wb = b if w is None else b * w
        standard = _physical(model, base, wa, wb)
        beta = base.from_standard(standard)  # std: the unconstrained estimate's
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    with np.errstate(divide="ignore"):
        rel = np.where(beta != 0, std / np.abs(beta), np.inf)
    residual = ts - (a @ beta).reshape(ts.shape) - spring_torque(model, qs)
    pick = np.unique(np.linspace(0, qs.shape[0] - 1, min(check_samples, qs.shape[0])).round())
    eig = mass_matrix_eigenvalues(model, qs[pick.astype(np.int64)], base=base, values=beta)
    lam = float(eig[:, 0].min())
    if not lam > 0:
        warnings.warn(
            f"the identified model's mass matrix B(q) is not positive definite on the data "
            f"(smallest eigenvalue {lam:.3g}); the model is not physical",
            IdentificationWarning,
            stacklevel=2,
        )
    return Identification(
        values=beta,
        std=std,
        relative_std=rel,
        covariance=cov,
        residual=residual.reshape((*lead, n)),
        rms_residual=np.sqrt(np.mean(residual**2, axis=0)),
        sigma=sigma,
        condition_number=cond,
        positive_definite=lam > 0,
        min_mass_eigenvalue=lam,
        standard=standard,
        base=base,
        model=model,
    )


# --- physically consistent estimation ------------------------------------------------

_TRIL = np.tril_indices(4)


def _from_pseudo_inertia(j):
    """π_j (…, 10) of pseudo-inertias J (…, 4, 4) (a linear map)."""
    sig = j[..., :3, :3]
    io = np.trace(sig, axis1=-2, axis2=-1)[..., None, None] * np.eye(3) - sig
    return np.stack(
        [
            j[..., 3, 3],
            j[..., 0, 3],
            j[..., 1, 3],
            j[..., 2, 3],
            io[..., 0, 0],
            io[..., 0, 1],
            io[..., 1, 1],
            io[..., 0, 2],
            io[..., 1, 2],
            io[..., 2, 2],
        ],
        axis=-1,
    )


# dJ / dL_ab for J = L Lᵀ is E_ab Lᵀ + L E_ba: the unit matrices E_ab of the entries of L.
_UNIT = np.zeros((10, 4, 4))
_UNIT[np.arange(10), _TRIL[0], _TRIL[1]] = 1.0


def _pseudo_inertia(pi_body):
    m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz = pi_body
    io = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    j = np.zeros((4, 4))
    j[:3, :3] = 0.5 * np.trace(io) * np.eye(3) - io
    j[:3, 3] = j[3, :3] = (hx, hy, hz)
    j[3, 3] = m
    return j


def _physical(model, base, a, b, max_nfev=200):
    """Physically consistent π minimising |a B π − b|² (+ a small prior pull)."""
    n = model.n
    nb = 10 * n
    prior = parameters(model, actuators=base.actuators)
    x0 = []
    for k in range(n):
        j = _pseudo_inertia(prior[10 * k : 10 * k + 10])
        lam, vec = np.linalg.eigh(j)
        floor = 1e-6 * max(lam.max(), 1e-6)
        j = (vec * np.maximum(lam, floor)) @ vec.T  # nearest positive definite
        x0.append(np.linalg.cholesky(0.5 * (j + j.T))[_TRIL])
    x0 = np.concatenate([*x0, np.maximum(prior[nb:], 0.0)])
    # |a β − b|² = |R β − R⁻ᵀ aᵀ b|² + const with RᵀR = aᵀa: r residuals, not N n.
    lam, vec = np.linalg.eigh(a.T @ a)
    keep = lam > lam.max() * 1e-14
    root = np.sqrt(lam[keep])
    rmat = root[:, None] * vec[:, keep].T
    rhs = (vec[:, keep].T @ (a.T @ b)) / root
    m = rmat @ base.matrix  # (r, p): β-residual in terms of π
    pull = np.full(prior.size, 1e-3 * root.min())

    def unpack(x):
        lower = np.zeros((n, 4, 4))
        lower[:, _TRIL[0], _TRIL[1]] = x[:nb].reshape(n, 10)
        return lower

    def standard(x):
        lower = unpack(x)
        body = _from_pseudo_inertia(lower @ np.swapaxes(lower, -1, -2))
        return np.concatenate([body.reshape(nb), x[nb:]])

    def residual(x):
        pi = standard(x)
        return np.concatenate([m @ pi - rhs, pull * (pi - prior)])

    def jacobian(x):
        lower = unpack(x)
        d = _UNIT[None] @ np.swapaxes(lower, -1, -2)[:, None]  # (n, 10, 4, 4): E Lᵀ
        dpi = _from_pseudo_inertia(d + np.swapaxes(d, -1, -2))  # (n, 10 entries, 10 π)
        jac = np.zeros((x.size, x.size))
        for k in range(n):
            jac[10 * k : 10 * k + 10, 10 * k : 10 * k + 10] = dpi[k].T
        jac[nb:, nb:] = np.eye(x.size - nb)
        return np.vstack([m @ jac, pull[:, None] * jac])

    lo = np.concatenate([np.full(nb, -np.inf), np.zeros(x0.size - nb)])
    import scipy.optimize  # ~0.2 s: loaded on use, not at import (start-up time)

    sol = scipy.optimize.least_squares(
        residual,
        x0,
        jac=jacobian,
        bounds=(lo, np.inf),
        x_scale="jac",
        tr_solver="lsmr",
        max_nfev=max_nfev,
    )
    return standard(sol.x)
