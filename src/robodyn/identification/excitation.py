"""Excitation trajectories: finite Fourier series optimised for the regressor's condition.

Each joint follows a finite Fourier series of base frequency f (period T = 1/f), after
Swevers, Ganseman, Tükel, De Schutter & Van Brussel ("Optimal robot excitation and
identification", IEEE T-RA 13(5) 1997, doi:10.1109/70.631234):

    q_j(t) = q_j0 + Σ_{l=1..L} [a_jl / (ω l) · sin(ω l t) − b_jl / (ω l) · cos(ω l t)],  ω = 2π f

so q̇_j = Σ a_jl cos(ω l t) + b_jl sin(ω l t) and q̈_j = Σ ω l (b_jl cos − a_jl sin). The
motion is periodic (data over whole periods can be averaged) and band-limited to L·f.

Limits are enforced by construction: for any coefficients, each joint's series is scaled
(a_j, b_j by one factor s_j) so that it just reaches the first of its limits — position
(about the offset q_j0), velocity or acceleration — on a dense grid of the period, each
limit shrunk by ``margin`` first (the grid's sampling error is far below the margin). The
offset q_j0 moves within the middle half of the (shrunk) position range. The optimiser
(SciPy's L-BFGS-B, forward-difference gradients computed in one batched regressor call)
minimises log cond(W) of the stacked base regressor W on ``samples`` points of one period,
the criterion of Gautier & Khalil ("Exciting trajectories for the identification of base
inertial parameters of robots", IJRR 11(4) 1992, 362-375), here of W with unit-norm
columns by default (``scaled``), which does not depend on the parameters' units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._progress import reporter
from .._validate import positive_float, positive_int
from ..model import Model
from ..motion.trajectory import Trajectory
from .base import BaseParameters, base_parameters
from .linear_model import parameter_count, regressor

__all__ = ["Excitation", "excitation_trajectory", "fourier_trajectory", "regressor_condition"]


@dataclass(frozen=True, eq=False)
class Excitation:
    """An excitation trajectory and its Fourier description (see the module docstring).

    Attributes:
        trajectory: the sampled motion (t, q, q̇, q̈).
        a, b: (n, L) Fourier coefficients (rad/s; m/s for prismatic joints).
        offset: (n,) q_j0; frequency: f (Hz).
        condition_number: cond(W) of the base regressor stacked on ``trajectory``.
        initial_condition_number: the same for the random starting coefficients.
        iterations: optimiser iterations done.
    """

    trajectory: Trajectory
    a: np.ndarray = field(repr=False)
    b: np.ndarray = field(repr=False)
    offset: np.ndarray = field(repr=False)
    frequency: float
    condition_number: float
    initial_condition_number: float
    iterations: int


def _series(a, b, offset, omega, t):
    """q, q̇, q̈ (…, len(t), n) of coefficients a, b (…, n, L), offset (…, n)."""
    harm = np.arange(1, a.shape[-1] + 1)
    wl = omega * harm
    s = np.sin(np.multiply.outer(t, wl))  # (T, L)
    c = np.cos(np.multiply.outer(t, wl))
    u = (a / wl) @ s.T - (b / wl) @ c.T  # (…, n, T)
    q = offset[..., None, :] + np.swapaxes(u, -1, -2)
    qd = np.swapaxes(a @ c.T + b @ s.T, -1, -2)
    qdd = np.swapaxes((b * wl) @ c.T - (a * wl) @ s.T, -1, -2)
    return q, qd, qdd


def _jerk_snap(a, b, omega, t):
    """q⁽³⁾, q⁽⁴⁾ (len(t), n) of the series with coefficients a, b (n, L): each harmonic's
    derivatives of q̇ = a cos + b sin, times (ω l)² and (ω l)³."""
    wl = omega * np.arange(1, a.shape[-1] + 1)
    s = np.sin(np.multiply.outer(t, wl))
    c = np.cos(np.multiply.outer(t, wl))
    w2, w3 = wl * wl, wl * wl * wl
    return -((a * w2) @ c.T + (b * w2) @ s.T).T, ((a * w3) @ s.T - (b * w3) @ c.T).T


def fourier_trajectory(a, b, offset, frequency: float, duration: float, rate: float):
    """The finite Fourier series trajectory (module docstring) sampled at ``rate`` Hz.

    ``a``, ``b``: (n, L) coefficients; ``offset``: (n,) q_j0 (rad or m); ``frequency``:
    f (Hz); samples at t = k / rate for k = 0 … floor(duration · rate). The trajectory
    carries its exact jerk and snap (``qddd``, ``qdddd``) too.
    """
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    off = np.asarray(offset, dtype=np.float64)
    if a.ndim != 2 or b.shape != a.shape or a.shape[1] < 1:
        raise ValueError(f"a and b must have the same shape (n, L >= 1), got {a.shape}, {b.shape}")
    if off.shape != (a.shape[0],):
        raise ValueError(f"offset must have shape ({a.shape[0]},), got {off.shape}")
    frequency = positive_float(frequency, "frequency")
    duration = positive_float(duration, "duration")
    rate = positive_float(rate, "rate")
    if not (np.isfinite(a).all() and np.isfinite(b).all() and np.isfinite(off).all()):
        raise ValueError("a, b and offset must be finite")
    t = np.arange(math.floor(duration * rate + 1e-9) + 1) / rate
    q, qd, qdd = _series(a, b, off, 2 * np.pi * frequency, t)
    jerk, snap = _jerk_snap(a, b, 2 * np.pi * frequency, t)
    what = f"Fourier series {frequency:g} Hz, {a.shape[1]} harmonics"
    return Trajectory(t, q, qd, qdd, what, qddd=jerk, qdddd=snap)


def regressor_condition(
    model: Model, q, qd, qdd, *, base: BaseParameters | None = None, scaled: bool = True
) -> float:
    """cond(W) = σ_max / σ_min of the base regressor W stacked over the samples ``(N, n)``.

    ``scaled``: of W with unit-norm columns (W D⁻¹, D the column norms), which does not
    depend on the parameters' units; else of W as it is (SI units).
    """
    if base is None:
        base = base_parameters(model)
    w = base.regressor(regressor(model, q, qd, qdd, actuators=base.actuators))
    w = w.reshape(-1, base.count)
    if scaled:
        norms = np.linalg.norm(w, axis=0)
        w = w / np.where(norms > 0, norms, 1.0)
    s = np.linalg.svd(w, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else float("inf")


# Guards a division or a logarithm against 0 (float64's smallest normal is 2.2e-308).
_TINY = 1e-300
# Default optimisation samples: at least 64, 16 per cycle of the highest harmonic, and
# twice as many regressor rows (samples · n) as base parameters r.
_MIN_SAMPLES, _SAMPLES_PER_HARMONIC, _ROWS_PER_PARAMETER = 64, 16, 2
# The limit-scaling grid: 64 points per cycle of the highest harmonic (at least 256). A
# sinusoid's peak falls at most half a spacing off the grid, a relative error of
# 1 − cos(π/64) = 1.2e-3, far below the default margin 0.05.
_GRID_MIN, _GRID_PER_HARMONIC = 256, 64
# The offset q_j0 = mid + _OFFSET_SPAN · half · sin(x): the middle half of the range.
_OFFSET_SPAN = 0.5
# Forward-difference gradient: relative step 1e-6, between √ε = 1.5e-8 (round-off) and
# the kinks of the limit scaling, which a larger step would straddle more often.
_FD_STEP = 1e-6
# A restart of L-BFGS-B is kept only if it lowers log cond(W) by more than this.
_IMPROVEMENT = 1e-4


def _limit(value, default, name, n):
    v = default if value is None else np.asarray(value, dtype=np.float64)
    v = np.broadcast_to(np.asarray(v, dtype=np.float64), (n,)).copy()
    if not (np.isfinite(v).all() and (v > 0).all()):
        raise ValueError(
            f"{name} must be a finite positive number or ({n},) vector (the model gives "
            f"none where it is inf), got {v}"
        )
    return v


def _position_range(model, q_min, q_max, margin):
    """(mid, half) (n,) of the position range, the half-range shrunk by ``margin``."""
    n = model.n
    lo = np.broadcast_to(np.asarray(model.q_min if q_min is None else q_min, float), (n,))
    hi = np.broadcast_to(np.asarray(model.q_max if q_max is None else q_max, float), (n,))
    if not (np.isfinite(lo).all() and np.isfinite(hi).all() and (hi > lo).all()):
        raise ValueError(
            f"q_min and q_max must be finite with q_min < q_max for every joint (the model "
            f"gives inf where unlimited: pass q_min, q_max), got {lo}, {hi}"
        )
    return 0.5 * (hi + lo), 0.5 * (hi - lo) * (1 - margin)


def _base_of(model, base):
    """``base`` checked against the model, or ``base_parameters(model)``."""
    if base is None:
        return base_parameters(model)
    if (
        base.matrix.shape[1] != parameter_count(model, actuators=base.actuators)
        or base.model_name != model.name
    ):
        raise ValueError(f"base (of model {base.model_name!r}) does not belong to {model.name!r}")
    return base


@dataclass(frozen=True, eq=False)
class _Problem:
    """The optimisation of excitation_trajectory: raw vectors x (K, 2 n L + n) to
    coefficients scaled into the limits, and log cond(W) of their regressor."""

    model: Model
    base: BaseParameters
    harmonics: int
    mid: np.ndarray  # (n,) centre of the position range
    half: np.ndarray  # (n,) half-range, shrunk by the margin
    vel: np.ndarray  # (n,) |q̇| bound, shrunk
    acc: np.ndarray  # (n,) |q̈| bound, shrunk
    omega: float  # 2π f, rad/s
    t_opt: np.ndarray  # samples of one period where cond(W) is evaluated
    t_grid: np.ndarray  # dense grid of one period where the limits are checked
    scaled: bool

    def shape(self, x):
        """Scaled coefficients a, b (K, n, L) and offsets (K, n) of raw vectors x."""
        k, n, L = x.shape[0], self.model.n, self.harmonics
        a = x[:, : n * L].reshape(k, n, L)
        b = x[:, n * L : 2 * n * L].reshape(k, n, L)
        mid, half = self.mid, self.half
        off = mid + _OFFSET_SPAN * half * np.sin(x[:, 2 * n * L :])
        u, ud, udd = _series(a, b, np.zeros((k, n)), self.omega, self.t_grid)
        s = np.minimum.reduce(
            [
                (mid + half - off) / np.maximum(u.max(axis=1), _TINY),
                (off - (mid - half)) / np.maximum(-u.min(axis=1), _TINY),
                self.vel / np.maximum(np.abs(ud).max(axis=1), _TINY),
                self.acc / np.maximum(np.abs(udd).max(axis=1), _TINY),
            ]
        )  # each joint's series scaled to just reach its first limit
        return a * s[..., None], b * s[..., None], off

    def log_cond(self, x):
        """log cond(W) (K,) of the raw vectors x (K, dim), from the eigenvalues of WᵀW."""
        a, b, off = self.shape(x)
        q, qd, qdd = _series(a, b, off, self.omega, self.t_opt)
        base = self.base
        w = base.regressor(regressor(self.model, q, qd, qdd, actuators=base.actuators))
        w = w.reshape(x.shape[0], -1, base.count)
        gram = np.swapaxes(w, -1, -2) @ w
        if self.scaled:
            d = 1.0 / np.sqrt(np.maximum(np.diagonal(gram, axis1=1, axis2=2), _TINY))
            gram = gram * d[:, :, None] * d[:, None, :]
        lam = np.linalg.eigvalsh(gram)
        return 0.5 * (np.log(np.maximum(lam[:, -1], _TINY)) - np.log(np.maximum(lam[:, 0], _TINY)))

    def objective(self, x):
        """(log cond(W), its forward-difference gradient) at x (dim,): one batched call."""
        step = _FD_STEP * np.maximum(1.0, np.abs(x))
        f = self.log_cond(np.vstack([x, x + np.diag(step)]))
        return f[0], (f[1:] - f[0]) / step


def _random_start(seed, n, L) -> np.ndarray:
    """Raw starting vector: normal coefficients falling off as 1/l, uniform offsets."""
    rng = np.random.default_rng(seed)
    return np.concatenate(
        [
            (rng.normal(size=(2, n, L)) / np.arange(1, L + 1)).reshape(-1),
            rng.uniform(-1.0, 1.0, size=n),
        ]
    )


def _minimise(problem: _Problem, x0, iterations: int, progress=None):
    """L-BFGS-B from x0, restarted while it improves (the limit scaling has kinks where
    it stops); returns (best x, iterations done). ``progress(done, total)``: after each
    iteration, ``total = iterations``, and ``(iterations, iterations)`` at the end (the
    optimiser may stop early)."""
    import scipy.optimize  # ~0.2 s: loaded on use, not at import (start-up time)

    x, done = x0, 0
    if progress is not None:
        progress(0, iterations)
    if iterations == 0:
        return x, done
    best = problem.log_cond(x0[None])[0]
    step = [0]

    def each_iteration(*_):  # scipy's callback(xk)
        step[0] += 1
        if progress is not None:
            progress(min(done + step[0], iterations), iterations)

    while done < iterations:
        step[0] = 0
        sol = scipy.optimize.minimize(
            problem.objective,
            x,
            jac=True,
            method="L-BFGS-B",
            options={"maxiter": iterations - done},
            callback=each_iteration,
        )
        done += max(int(sol.nit), 1)
        if not sol.fun < best - _IMPROVEMENT:
            break
        x, best = sol.x, sol.fun
    if progress is not None:
        progress(iterations, iterations)
    return x, done


def _samples(samples, r, n, L) -> int:
    if samples is None:
        return max(_MIN_SAMPLES, _SAMPLES_PER_HARMONIC * L, math.ceil(_ROWS_PER_PARAMETER * r / n))
    if not isinstance(samples, (int, np.integer)) or samples * n <= r:
        raise ValueError(f"samples must be an integer > r / n = {r / n:g}, got {samples!r}")
    return int(samples)


def excitation_trajectory(
    model: Model,
    *,
    acceleration_limit,
    velocity_limit=None,
    q_min=None,
    q_max=None,
    frequency: float = 0.1,
    harmonics: int = 5,
    duration: float | None = None,
    rate: float = 100.0,
    margin: float = 0.05,
    base: BaseParameters | None = None,
    samples: int | None = None,
    iterations: int = 100,
    seed: int = 0,
    scaled: bool = True,
    progress=False,
) -> Excitation:
    """An excitation trajectory within limits, optimised for cond(W) (module docstring).

    Args:
        model: the robot.
        acceleration_limit: |q̈| bound, a number or (n,) (rad/s², m/s²).
        velocity_limit: |q̇| bound (rad/s, m/s); default ``model.velocity_limit``.
        q_min, q_max: position range (n,); default the model's joint limits. Every limit
            must be finite.
        frequency: base frequency f (Hz), the period is 1/f.
        harmonics: L, the number of harmonics.
        duration: seconds sampled (default one period); rate: samples per second.
        margin: fraction of each limit kept free (position: of the half-range).
        base: the base parameters whose regressor is conditioned (default
            ``base_parameters(model)``).
        samples: points of one period on which cond(W) is optimised (default
            ``max(64, 16 L, ceil(2 r / n))``).
        iterations: optimiser iterations; 0 returns the random starting trajectory
            (scaled into the limits), a reference to compare with.
        seed: seed of the random starting coefficients.
        scaled: minimise cond of W with unit-norm columns (default; independent of the
            parameters' units) or, ``False``, of W in SI units.
        progress: ``False`` (silent), ``True`` (a tqdm bar on stderr, on a terminal
            only) or a ``callback(done, total)`` called after each optimiser iteration
            (total ``iterations``; :func:`robodyn._progress.reporter`).

    The optimisation evaluates ``samples`` × (2 n L + n + 1) regressor samples per
    gradient (PUMA 560, L = 3, 30 iterations: about 4 s on two cores).
    """
    n = model.n
    progress = reporter(progress, "excitation optimisation")
    frequency = positive_float(frequency, "frequency")
    rate = positive_float(rate, "rate")
    L = positive_int(harmonics, "harmonics")
    iterations = positive_int(iterations, "iterations", minimum=0)
    margin = positive_float(margin, "margin", allow_zero=True)
    if not margin < 1:
        raise ValueError(f"margin must be in [0, 1), got {margin!r}")
    period = 1.0 / frequency
    duration = period if duration is None else positive_float(duration, "duration")
    mid, half = _position_range(model, q_min, q_max, margin)
    base = _base_of(model, base)
    samples = _samples(samples, base.count, n, L)
    grid = max(_GRID_MIN, _GRID_PER_HARMONIC * L)
    problem = _Problem(
        model=model,
        base=base,
        harmonics=L,
        mid=mid,
        half=half,
        vel=_limit(velocity_limit, model.velocity_limit, "velocity_limit", n) * (1 - margin),
        acc=_limit(acceleration_limit, None, "acceleration_limit", n) * (1 - margin),
        omega=2 * np.pi * frequency,
        t_opt=np.arange(samples) * (period / samples),
        t_grid=np.arange(grid) * (period / grid),
        scaled=scaled,
    )
    x0 = _random_start(seed, n, L)
    x, done = _minimise(problem, x0, iterations, progress)
    a, b, off = (v[0] for v in problem.shape(x[None]))
    traj = fourier_trajectory(a, b, off, frequency, duration, rate)
    a0, b0, off0 = (v[0] for v in problem.shape(x0[None]))
    start = fourier_trajectory(a0, b0, off0, frequency, duration, rate)
    return Excitation(
        trajectory=traj,
        a=a,
        b=b,
        offset=off,
        frequency=frequency,
        condition_number=regressor_condition(
            model, traj.q, traj.qd, traj.qdd, base=base, scaled=scaled
        ),
        initial_condition_number=regressor_condition(
            model, start.q, start.qd, start.qdd, base=base, scaled=scaled
        ),
        iterations=done,
    )
