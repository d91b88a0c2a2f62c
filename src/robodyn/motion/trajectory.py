"""Joint-space trajectories sampled to (t, q, q̇, q̈).

Every generator returns a :class:`Trajectory` whose velocities and accelerations are
the analytic derivatives of its positions (no finite differences). Times are
``t = k / rate`` for ``k = 0 .. N − 1`` with ``N = floor(duration · rate) + 1``, so the
first sample is at 0 and the last at the largest multiple of 1/rate not after the
duration. Positions are in rad (revolute) or m (prismatic); ``n`` joints per sample.

Cartesian paths (line, circle, ellipse) come from :mod:`robodyn.cartesian`, which
turns them into joint space by inverse kinematics.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._validate import positive_float

__all__ = [
    "Trajectory",
    "check_limits",
    "minimum_jerk",
    "polynomial",
    "sinusoid",
    "trapezoidal",
]


@dataclass(frozen=True)
class Trajectory:
    """A sampled motion: ``t`` (N,) s, ``q``, ``qd``, ``qdd`` (N, n).

    ``description`` says how it was made; ``cartesian`` holds the Cartesian path of a
    frame when the trajectory came from one (``frame``, ``position`` (N, 3),
    ``velocity``, ``acceleration``), else it is empty.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    description: str = ""
    cartesian: dict = field(default_factory=dict)

    def __post_init__(self):
        n_samples = self.t.shape[0]
        for name in ("q", "qd", "qdd"):
            a = getattr(self, name)
            if a.ndim != 2 or a.shape[0] != n_samples:
                raise ValueError(
                    f"trajectory {name} must have shape ({n_samples}, n), got {a.shape}"
                )

    @property
    def rate(self) -> float:
        """Samples per second."""
        return 1.0 / (self.t[1] - self.t[0]) if self.t.shape[0] > 1 else float("inf")

    @property
    def duration(self) -> float:
        """Time of the last sample, s."""
        return float(self.t[-1])


def _times(duration: float, rate: float) -> np.ndarray:
    duration = positive_float(duration, "duration")
    rate = positive_float(rate, "rate")
    count = int(np.floor(duration * rate + 1e-9)) + 1
    if count > 50_000_000:
        raise ValueError(f"{count} samples ({duration} s at {rate} Hz) is too many")
    return np.arange(count) / rate


def _vector(value, name, n=None) -> np.ndarray:
    a = np.atleast_1d(np.asarray(value, dtype=np.float64))
    if a.ndim != 1 or (n is not None and a.shape[0] not in (1, n)):
        want = "a number or a (n,) vector" if n is None else f"a number or shape ({n},)"
        raise ValueError(f"{name} must be {want}, got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} contains non-finite values")
    return a if n is None else np.broadcast_to(a, (n,)).copy()


def sinusoid(amplitude, frequency, duration, rate, *, offset=0.0) -> Trajectory:
    """``q = offset + amplitude · sin(2π · frequency · t)``, per joint.

    ``amplitude`` and ``offset`` are numbers or (n,) vectors (rad or m); ``frequency`` in
    Hz. The lectures' 1-DOF exercise uses amplitude 5, frequency 1.
    """
    amp = _vector(amplitude, "amplitude")
    off = _vector(offset, "offset")
    n = max(amp.shape[0], off.shape[0])
    amp, off = _vector(amp, "amplitude", n), _vector(off, "offset", n)
    (freq,) = _vector(frequency, "frequency", 1)
    t = _times(duration, rate)
    w = 2 * np.pi * freq
    s, c = np.sin(w * t)[:, None], np.cos(w * t)[:, None]
    return Trajectory(t, off + amp * s, amp * w * c, -amp * w * w * s, f"sinusoid {freq:g} Hz")


def _via_velocities(points, times):
    """Craig's heuristic: 0 at the ends; at a via point the mean of the two adjacent
    segment slopes when they have the same sign, else 0."""
    slopes = np.diff(points, axis=0) / np.diff(times)[:, None]
    v = np.zeros_like(points)
    inner = 0.5 * (slopes[:-1] + slopes[1:])
    same = np.sign(slopes[:-1]) == np.sign(slopes[1:])
    v[1:-1] = np.where(same, inner, 0.0)
    return v


def polynomial(points, times, rate, *, order: int = 5, velocities=None) -> Trajectory:
    """Piecewise cubic (``order=3``) or quintic (``order=5``) motion through via points.

    Args:
        points: (k, n) joint positions to pass through (k >= 2).
        times: (k,) strictly increasing times of the points, s (the first is the start).
        rate: samples per second.
        order: 3 (position and velocity continuous) or 5 (also acceleration, which is
            zero at every point).
        velocities: (k, n) joint velocities at the points; default zero at the ends and
            Craig's heuristic at via points (the mean of the adjacent slopes when they
            agree in sign, else zero).
    """
    p = np.asarray(points, dtype=np.float64)
    tv = np.asarray(times, dtype=np.float64)
    if p.ndim != 2 or p.shape[0] < 2:
        raise ValueError(f"points must have shape (k >= 2, n), got {p.shape}")
    if tv.shape != (p.shape[0],) or not np.all(np.diff(tv) > 0):
        raise ValueError(f"times must be {p.shape[0]} strictly increasing values, got {tv}")
    if order not in (3, 5):
        raise ValueError(f"order must be 3 (cubic) or 5 (quintic), got {order!r}")
    v = _via_velocities(p, tv) if velocities is None else np.asarray(velocities, float)
    if v.shape != p.shape:
        raise ValueError(f"velocities must have shape {p.shape}, got {v.shape}")
    if not (np.isfinite(p).all() and np.isfinite(v).all() and np.isfinite(tv).all()):
        raise ValueError("points, times and velocities must be finite")
    t = tv[0] + _times(tv[-1] - tv[0], rate)
    seg = np.clip(np.searchsorted(tv, t, side="right") - 1, 0, len(tv) - 2)
    T = (tv[seg + 1] - tv[seg])[:, None]
    s = ((t - tv[seg])[:, None]) / T
    p0, p1, v0, v1 = p[seg], p[seg + 1], v[seg] * T, v[seg + 1] * T
    # Hermite bases on s in [0, 1] (velocities scaled to the unit interval).
    if order == 3:
        h = [2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2]
        dh = [6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s]
        ddh = [12 * s - 6, 6 * s - 4, -12 * s + 6, 6 * s - 2]
    else:  # quintic with zero end accelerations
        h = [
            1 - 10 * s**3 + 15 * s**4 - 6 * s**5,
            s - 6 * s**3 + 8 * s**4 - 3 * s**5,
            10 * s**3 - 15 * s**4 + 6 * s**5,
            -4 * s**3 + 7 * s**4 - 3 * s**5,
        ]
        dh = [
            -30 * s**2 + 60 * s**3 - 30 * s**4,
            1 - 18 * s**2 + 32 * s**3 - 15 * s**4,
            30 * s**2 - 60 * s**3 + 30 * s**4,
            -12 * s**2 + 28 * s**3 - 15 * s**4,
        ]
        ddh = [
            -60 * s + 180 * s**2 - 120 * s**3,
            -36 * s + 96 * s**2 - 60 * s**3,
            60 * s - 180 * s**2 + 120 * s**3,
            -24 * s + 84 * s**2 - 60 * s**3,
        ]
    q = h[0] * p0 + h[1] * v0 + h[2] * p1 + h[3] * v1
    qd = (dh[0] * p0 + dh[1] * v0 + dh[2] * p1 + dh[3] * v1) / T
    qdd = (ddh[0] * p0 + ddh[1] * v0 + ddh[2] * p1 + ddh[3] * v1) / T**2
    kind = "cubic" if order == 3 else "quintic"
    return Trajectory(t, q, qd, qdd, f"{kind} through {p.shape[0]} points")


def minimum_jerk(start, goal, duration, rate) -> Trajectory:
    """Rest-to-rest minimum-jerk motion: ``s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`` (Flash & Hogan 1985)."""
    q0 = _vector(start, "start")
    q1 = _vector(goal, "goal", q0.shape[0])
    traj = polynomial(np.stack([q0, q1]), [0.0, float(duration)], rate, order=5)
    return Trajectory(traj.t, traj.q, traj.qd, traj.qdd, "minimum jerk")


def trapezoidal(start, goal, max_velocity, max_acceleration, rate) -> Trajectory:
    """Trapezoidal-velocity motion, all joints starting and arriving together.

    Each joint's fastest profile under its ``max_velocity`` and ``max_acceleration``
    ((n,) or numbers, > 0) is computed; the slowest sets the duration, and the other
    joints cruise slower (same acceleration) so they arrive at the same time. A joint
    that cannot reach its speed limit runs a triangular profile.
    """
    q0 = _vector(start, "start")
    n = q0.shape[0]
    q1 = _vector(goal, "goal", n)
    vmax = _vector(max_velocity, "max_velocity", n)
    amax = _vector(max_acceleration, "max_acceleration", n)
    if np.any(vmax <= 0) or np.any(amax <= 0):
        raise ValueError("max_velocity and max_acceleration must be > 0")
    dist = np.abs(q1 - q0)
    # Fastest time per joint: triangular if it cannot reach vmax.
    tri = dist < vmax**2 / amax
    t_min = np.where(tri, 2 * np.sqrt(dist / amax), dist / vmax + vmax / amax)
    total = float(t_min.max())
    if total == 0.0:
        t = np.zeros(1)
        return Trajectory(t, q0[None], np.zeros((1, n)), np.zeros((1, n)), "trapezoidal")
    # Cruise speed that takes exactly `total` with acceleration amax: v² / a − v T + D = 0.
    disc = np.maximum((amax * total) ** 2 - 4 * amax * dist, 0.0)
    v = (amax * total - np.sqrt(disc)) / 2
    ta = np.where(v > 0, v / amax, 0.0)
    t = _times(total, rate)[:, None]
    sign = np.sign(q1 - q0)
    acc_phase = t < ta
    dec_phase = t > total - ta
    pos = np.where(
        acc_phase,
        0.5 * amax * t**2,
        np.where(dec_phase, dist - 0.5 * amax * (total - t) ** 2, v * (t - 0.5 * ta)),
    )
    vel = np.where(acc_phase, amax * t, np.where(dec_phase, amax * (total - t), v))
    acc = np.where(acc_phase, amax, np.where(dec_phase, -amax, 0.0))
    zero = dist == 0
    pos, vel, acc = (np.where(zero, 0.0, x) for x in (pos, vel, acc))
    return Trajectory(t[:, 0], q0 + sign * pos, sign * vel, sign * acc, "trapezoidal")


def check_limits(model, trajectory: Trajectory) -> None:
    """Raise ``ValueError`` naming the joint, time and value where ``q`` leaves its limits."""
    q = trajectory.q
    if q.shape[1] != model.n:
        raise ValueError(
            f"trajectory has {q.shape[1]} joints but model {model.name!r} has {model.n}"
        )
    for name, bad in (("below", q < model.q_min), ("above", q > model.q_max)):
        if bad.any():
            k, j = np.argwhere(bad)[0]
            limit = model.q_min[j] if name == "below" else model.q_max[j]
            raise ValueError(
                f"joint {model.joint_names[j]!r} goes {name} its limit {limit:.6g} at "
                f"t = {trajectory.t[k]:.6g} s (q = {q[k, j]:.6g})"
            )
