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

import math
from dataclasses import dataclass, field

import numpy as np

from .._fastpath import STATE_BOUND
from .._validate import bounded_array, positive_float, real_array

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
    ``velocity``, ``acceleration``), else it is empty. ``qddd`` and ``qdddd`` (N, n)
    are the jerk q⁽³⁾ and snap q⁽⁴⁾ (rad/s³, rad/s⁴; m/s³, m/s⁴ for prismatic joints)
    where the generator gives them (each generator's docstring says how), else
    ``None`` (e.g. :func:`trapezoidal`, whose jerk is impulsive).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    description: str = ""
    cartesian: dict = field(default_factory=dict)
    qddd: np.ndarray | None = None
    qdddd: np.ndarray | None = None

    def __post_init__(self):
        n_samples = self.t.shape[0]
        for name in ("q", "qd", "qdd"):
            a = getattr(self, name)
            if a.ndim != 2 or a.shape[0] != n_samples:
                raise ValueError(
                    f"trajectory {name} must have shape ({n_samples}, n), got {a.shape}"
                )
        for name in ("qddd", "qdddd"):
            a = getattr(self, name)
            if a is not None and np.shape(a) != self.q.shape:
                raise ValueError(
                    f"trajectory {name} must be None or have q's shape {self.q.shape}, "
                    f"got {np.shape(a)}"
                )

    @property
    def rate(self) -> float:
        """Samples per second."""
        return 1.0 / (self.t[1] - self.t[0]) if self.t.shape[0] > 1 else float("inf")

    @property
    def duration(self) -> float:
        """Time of the last sample, s."""
        return float(self.t[-1])


# At most this many samples per trajectory (80 MB per (N, 1) array): far beyond any
# report, and it keeps a typo such as rate=1e300 from allocating without bound.
MAX_SAMPLES = 10_000_000
# Positions, velocities and accelerations given to a generator: the state bound of
# every numeric function (docs/conventions.md, "Accepted ranges").
VALUE_BOUND = STATE_BOUND
# Sinusoid frequencies (Hz): with |amplitude| <= 1e30 the acceleration stays below 1e50.
MAX_FREQUENCY = 1e9


def _times(duration, rate, *, names: str = "duration and rate") -> np.ndarray:
    """Sample times ``k / rate``, ``k = 0 .. floor(duration · rate)`` (s).

    ``duration`` (s, > 0) and ``rate`` (Hz, > 0) are finite numbers; more than
    :data:`MAX_SAMPLES` samples are refused, naming ``names``.
    """
    duration = positive_float(duration, "duration")
    rate = positive_float(rate, "rate")
    return np.arange(_sample_count(duration, rate, names)) / rate


def _sample_count(duration: float, rate: float, names: str) -> int:
    """``floor(duration · rate) + 1``, refused (naming ``names``) above MAX_SAMPLES."""
    product = duration * rate  # may be inf: both are finite
    if not product < MAX_SAMPLES:
        raise ValueError(
            f"{names} give {product:.3g} samples ({duration:.6g} s at {rate:.6g} Hz), "
            f"more than the {MAX_SAMPLES:.0e} allowed; lower the rate or the duration"
        )
    return math.floor(product + 1e-9) + 1


def _vector(value, name, n=None) -> np.ndarray:
    """``value`` as a float64 (n,) vector (a number is repeated), within ±VALUE_BOUND.

    ``ValueError`` naming ``name`` for a wrong shape, NaN/inf, out-of-range values and
    what NumPy would coerce silently (complex, masked, bool, string, object input).
    """
    a = np.atleast_1d(real_array(value, name))
    if a.ndim != 1 or (n is not None and a.shape[0] not in (1, n)):
        want = "a number or a (n,) vector" if n is None else f"a number or shape ({n},)"
        raise ValueError(f"{name} must be {want}, got shape {a.shape}")
    a = bounded_array(a, name)
    return a if n is None else np.broadcast_to(a, (n,)).copy()


def _vectors(**named) -> list[np.ndarray]:
    """Several :func:`_vector` s broadcast to one length n (each of length 1 or n).

    A length mismatch names every argument with its length.
    """
    vecs = {name: _vector(value, name) for name, value in named.items()}
    n = max(v.shape[0] for v in vecs.values())
    odd = [name for name, v in vecs.items() if v.shape[0] not in (1, n)]
    if odd:
        got = ", ".join(f"{name} has {v.shape[0]} values" for name, v in vecs.items())
        raise ValueError(f"{got}: each must be a number or a vector of the same length")
    return [np.broadcast_to(v, (n,)).copy() for v in vecs.values()]


def _finite_motion(q, qd, qdd, blame: str) -> None:
    """``ValueError`` naming ``blame`` unless every sample is finite (no overflow)."""
    if not (np.isfinite(q).all() and np.isfinite(qd).all() and np.isfinite(qdd).all()):
        raise ValueError(
            f"{blame}: the motion overflows float64 (velocities or accelerations beyond "
            "1.8e308); move a smaller distance or allow more time"
        )


def sinusoid(amplitude, frequency, duration, rate, *, offset=0.0) -> Trajectory:
    """``q = offset + amplitude · sin(2π · frequency · t)``, per joint.

    ``amplitude`` and ``offset`` are numbers or (n,) vectors (rad or m) within ±1e30;
    ``frequency`` in Hz, 0 to 1e9; ``duration`` (s) and ``rate`` (Hz) positive, at most
    1e7 samples (:data:`MAX_SAMPLES`). The lectures' 1-DOF exercise uses amplitude 5, frequency 1.
    Jerk and snap are exact: ``q⁽³⁾ = −A ω³ cos ωt``, ``q⁽⁴⁾ = A ω⁴ sin ωt``.
    """
    amp, off = _vectors(amplitude=amplitude, offset=offset)
    freq = positive_float(frequency, "frequency", allow_zero=True, maximum=MAX_FREQUENCY)
    t = _times(duration, rate)
    w = 2 * np.pi * freq
    s, c = np.sin(w * t)[:, None], np.cos(w * t)[:, None]
    jerk, snap = -amp * w**3 * c, amp * w**4 * s  # <= 1e30 (2π 1e9)⁴ ~ 2e69: finite
    return Trajectory(
        t,
        off + amp * s,
        amp * w * c,
        -amp * w * w * s,
        f"sinusoid {freq:g} Hz",
        qddd=jerk,
        qdddd=snap,
    )


def _via_velocities(points, times):
    """Craig's heuristic: 0 at the ends; at a via point the mean of the two adjacent
    segment slopes when they have the same sign, else 0."""
    with np.errstate(over="ignore"):  # an overflow is refused by name afterwards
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

    The jerk ``qddd`` and snap ``qdddd`` are the polynomials' own derivatives, segment
    by segment: piecewise constant jerk and zero snap for the cubic, piecewise
    quadratic and linear for the quintic. They jump at the via points (a sample on a
    point takes the segment that starts there), where the motion has no such
    derivative. ``None`` if they overflow float64 (segments far shorter than 1 µs).
    """
    p, tv, v = _via_points(points, times, velocities)
    if order not in (3, 5) or isinstance(order, bool):
        raise ValueError(f"order must be 3 (cubic) or 5 (quintic), got {order!r}")
    t = tv[0] + _times(tv[-1] - tv[0], rate, names="times and rate")
    seg = np.clip(np.searchsorted(tv, t, side="right") - 1, 0, len(tv) - 2)
    T = (tv[seg + 1] - tv[seg])[:, None]
    s = ((t - tv[seg])[:, None]) / T
    p0, p1, v0, v1 = p[seg], p[seg + 1], v[seg] * T, v[seg + 1] * T
    derivs = []
    with np.errstate(all="ignore"):  # an overflow is refused by name just below
        for k, h in enumerate(_hermite_bases(s, order)):
            derivs.append((h[0] * p0 + h[1] * v0 + h[2] * p1 + h[3] * v1) / T**k)
    q, qd, qdd, jerk, snap = derivs
    _finite_motion(q, qd, qdd, "points, times and velocities")
    if not (np.isfinite(jerk).all() and np.isfinite(snap).all()):
        jerk = snap = None
    kind = "cubic" if order == 3 else "quintic"
    return Trajectory(t, q, qd, qdd, f"{kind} through {p.shape[0]} points", qddd=jerk, qdddd=snap)


def _hermite_bases(s, order: int) -> list[list]:
    """The four Hermite bases (p0, v0, p1, v1 with velocities scaled to the unit
    interval) on s ∈ [0, 1] and their derivatives 1..4 in s: five lists of four."""
    one, zero = np.ones_like(s), np.zeros_like(s)
    if order == 3:
        return [
            [2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2],
            [6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s],
            [12 * s - 6, 6 * s - 4, -12 * s + 6, 6 * s - 2],
            [12 * one, 6 * one, -12 * one, 6 * one],
            [zero, zero, zero, zero],
        ]
    # quintic with zero end accelerations
    return [
        [
            1 - 10 * s**3 + 15 * s**4 - 6 * s**5,
            s - 6 * s**3 + 8 * s**4 - 3 * s**5,
            10 * s**3 - 15 * s**4 + 6 * s**5,
            -4 * s**3 + 7 * s**4 - 3 * s**5,
        ],
        [
            -30 * s**2 + 60 * s**3 - 30 * s**4,
            1 - 18 * s**2 + 32 * s**3 - 15 * s**4,
            30 * s**2 - 60 * s**3 + 30 * s**4,
            -12 * s**2 + 28 * s**3 - 15 * s**4,
        ],
        [
            -60 * s + 180 * s**2 - 120 * s**3,
            -36 * s + 96 * s**2 - 60 * s**3,
            60 * s - 180 * s**2 + 120 * s**3,
            -24 * s + 84 * s**2 - 60 * s**3,
        ],
        [
            -60 + 360 * s - 360 * s**2,
            -36 + 192 * s - 180 * s**2,
            60 - 360 * s + 360 * s**2,
            -24 + 168 * s - 180 * s**2,
        ],
        [360 - 720 * s, 192 - 360 * s, -360 + 720 * s, 168 - 360 * s],
    ]


def _checked(value, name: str, shape=None) -> np.ndarray:
    """A finite float64 array within ±VALUE_BOUND (of ``shape`` if given), naming ``name``."""
    a = real_array(value, name)
    if shape is not None and a.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got shape {a.shape}")
    return bounded_array(a, name)


def _via_points(points, times, velocities):
    """``polynomial``'s (k, n) points, (k,) times and (k, n) velocities, checked."""
    p = _checked(points, "points")
    if p.ndim != 2 or p.shape[0] < 2:
        raise ValueError(f"points must have shape (k >= 2, n), got shape {p.shape}")
    tv = _checked(times, "times", (p.shape[0],))
    if not np.all(np.diff(tv) > 0):
        raise ValueError(f"times must be {p.shape[0]} strictly increasing values, got {tv}")
    if velocities is None:
        return p, tv, _via_velocities(p, tv)
    return p, tv, _checked(velocities, "velocities", p.shape)


def minimum_jerk(start, goal, duration, rate) -> Trajectory:
    """Rest-to-rest minimum-jerk motion: ``s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`` (Flash & Hogan 1985).

    ``start``, ``goal``: numbers or (n,) vectors (rad, m); ``duration`` (s, > 0) and
    ``rate`` (Hz, > 0) as for every generator. Jerk and snap are the quintic's own
    (``qddd``, ``qdddd``: :func:`polynomial`); the jerk is nonzero at both ends.
    """
    q0, q1 = _vectors(start=start, goal=goal)
    duration = positive_float(duration, "duration")
    rate = positive_float(rate, "rate")
    _sample_count(duration, rate, "duration and rate")
    try:
        traj = polynomial(np.stack([q0, q1]), [0.0, duration], rate, order=5)
    except ValueError as exc:  # re-worded with this function's argument names
        msg = str(exc).replace("points, times and velocities", "start, goal and duration")
        raise ValueError(msg.replace("times and rate", "duration and rate")) from None
    return Trajectory(
        traj.t, traj.q, traj.qd, traj.qdd, "minimum jerk", qddd=traj.qddd, qdddd=traj.qdddd
    )


def trapezoidal(start, goal, max_velocity, max_acceleration, rate) -> Trajectory:
    """Trapezoidal-velocity motion, all joints starting and arriving together.

    Each joint's fastest profile under its ``max_velocity`` and ``max_acceleration``
    ((n,) or numbers, > 0) is computed; the slowest sets the duration, and the other
    joints cruise slower (same acceleration) so they arrive at the same time. A joint
    that cannot reach its speed limit runs a triangular profile. The acceleration is
    piecewise constant, so the jerk is a train of impulses: ``qddd`` and ``qdddd`` are
    ``None``.
    """
    q0, q1, vmax, amax = _vectors(
        start=start, goal=goal, max_velocity=max_velocity, max_acceleration=max_acceleration
    )
    n = q0.shape[0]
    for name, lim in (("max_velocity", vmax), ("max_acceleration", amax)):
        if np.any(lim <= 0):
            raise ValueError(f"{name} must be > 0, got {lim}")
    rate = positive_float(rate, "rate")
    dist = np.abs(q1 - q0)  # <= 2e30: the inputs are within ±1e30
    with np.errstate(over="ignore"):  # a huge time is refused below
        tri = dist < vmax**2 / amax  # triangular if it cannot reach vmax
        t_min = np.where(tri, 2 * np.sqrt(dist / amax), dist / vmax + vmax / amax)
    total = float(t_min.max())
    if total == 0.0:
        t = np.zeros(1)
        return Trajectory(t, q0[None], np.zeros((1, n)), np.zeros((1, n)), "trapezoidal")
    t = _trapezoid_times(total, rate)
    v = _cruise_speed(dist, amax, total)
    ta = np.where(v > 0, v / amax, 0.0)
    sign = np.sign(q1 - q0)
    acc_phase = t < ta
    dec_phase = t > total - ta
    with np.errstate(over="ignore"):  # only in the branches np.where does not take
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


def _trapezoid_times(total: float, rate: float) -> np.ndarray:
    """Sample times (N, 1) of a trapezoidal motion lasting ``total`` s (may be inf)."""
    if not total * rate < MAX_SAMPLES:
        raise ValueError(
            f"max_velocity, max_acceleration and rate: the motion lasts {total:.3g} s, "
            f"{total * rate:.3g} samples at {rate:.6g} Hz, more than the {MAX_SAMPLES:.0e} "
            "allowed; raise the limits or lower the rate"
        )
    return _times(total, rate)[:, None]


def _cruise_speed(dist, amax, total):
    """Cruise speed (n,) that covers ``dist`` in ``total`` s accelerating at ``amax``.

    The smaller root of v² / a − v T + D = 0, written v = 2 D / (T (1 + √(1 − r))) with
    r = 4 D / (a T²) <= 1, which neither overflows for a huge ``amax`` nor cancels.
    """
    with np.errstate(over="ignore"):  # a T = inf only makes r = 0
        r = np.clip((dist / total) * 4.0 / (amax * total), 0.0, 1.0)
    return 2.0 * (dist / total) / (1.0 + np.sqrt(1.0 - r))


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
