"""Cartesian paths of a frame (line, circle, ellipse) turned into joint trajectories.

Each path gives the frame's position p(t) analytically (its velocity and acceleration
too); the orientation is held at the frame's orientation in the start configuration
``q0``. Joint positions come from inverse kinematics, every sample solved from ``q0``
(so they depend on the pose alone and a closed path gives periodic joint motion, a
redundant arm included); joint velocities and accelerations are finite differences
of those positions, stated per path:

- closed paths (circle, ellipse) sampled over whole periods: the fourth-order
  periodic central difference ``(−q[k+2] + 8q[k+1] − 8q[k−1] + q[k−2]) / 12 dt``
  (error ∝ dt⁴);
- open paths (line): ``numpy.gradient`` with second-order one-sided ends, applied
  to q then to q̇ (error ∝ dt²).

Jerk and snap (``qddd``, ``qdddd``): a closed path of an open chain applies the same
periodic difference to q̈, then to q⁽³⁾ (error ∝ dt⁴ again, plus the inverse
kinematics' rounding, ~1e-14 rad, amplified by 1/dt³, 1/dt⁴; measured against a
band-limited spectral derivative on the Panda and the UR5, 1 s period: q⁽⁴⁾ within
1e-5 relative at 1 kHz and 250 Hz, 3e-5 at 100 Hz, where q̇ is within 1e-10 to
1e-6). They grow as rate⁴ above a few kHz. A line has ``None``: repeated
``numpy.gradient`` loses q⁽³⁾, q⁽⁴⁾ at the one-sided ends (errors of the order of
the values themselves), and so does a closed chain (its passive joints' q⁽³⁾, q⁽⁴⁾
would need the closure differentiated twice more).

A closed path runs at constant angular rate ω from t = 0 (a steady cycle, moving at
t = 0); ``peak_acceleration`` picks ω so that max |p̈| = ω² max(a, b) equals it.

A closed chain (:class:`robodyn.closed.ClosedChain`, a parallel robot) follows the path
through its own inverse kinematics (:func:`robodyn.closed.inverse_kinematics`, full
states on the closure, with continuation along the path from ``model.q0``, so the
whole path stays in q0's assembly and working modes). The rows solved are the frame's
position, plus its orientation (held) when the mechanism has more freedom than the
frame's position takes (a Stewart platform; not a Delta, whose parallelograms hold
the platform's orientation, nor a planar five-bar). The actuated coordinates are then
differentiated as above and the passive ones follow exactly from
``robodyn.closed.assemble(model, q_a, qd_a, qdd_a)``, so every sample is consistent
(closure, velocity and acceleration). Its defaults: start ``model.q0``, centre the
frame's position there, semi-axes 10 % and 5 % of the mechanism's size (the frame's
largest distance from an actuated joint's axis origin at q0) and the working plane
(:func:`working_plane`: the plane ⟂ gravity, or a planar mechanism's own plane). A
sample out of the workspace or at a singularity (the stacked closure and frame
Jacobian losing rank, or J_p: a parallel singularity) is a ``ValueError`` naming it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._progress import reporter
from .._validate import positive_float, positive_int
from ..closed.chain import is_closed
from ..kinematics.forward import frame_pose
from ..kinematics.inverse import IKResult, inverse_kinematics
from ..kinematics.jacobians import jacobian
from ..model import ModelError
from .trajectory import MAX_SAMPLES, Trajectory, _times, _vector

__all__ = ["PLANES", "circle", "default_axes", "default_start", "ellipse", "line", "working_plane"]

# Named planes: the two in-plane unit axes (u, v) of the base frame.
PLANES = {
    "xy": ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
    "yz": ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
    "xz": ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
}

# With progress reported, an open chain's path is solved in about _IK_STEPS blocks of
# at least _IK_BLOCK samples (one batched IK call each; the samples are independent).
# Blocks of 400 cost up to 3x the single call on two loaded cores (each parallel launch
# waits for a descheduled thread); from about 1000 the cost is within the noise.
_IK_STEPS, _IK_BLOCK = 20, 1024


def default_start(model, frame="tool", *, samples: int = 512, seed: int = 0) -> np.ndarray:
    """A well-conditioned start configuration (n,): of ``samples`` random configurations
    in the joint limits (±π where unlimited), the one whose frame Jacobian has the
    largest smallest singular value (the farthest from a singularity). A closed chain:
    its ``q0`` (a consistent state in its intended assembly mode)."""
    if is_closed(model):
        return np.array(model.q0)
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(model.q_min), model.q_min, -np.pi)
    hi = np.where(np.isfinite(model.q_max), model.q_max, np.pi)
    # Stay off the limits themselves, so a path has room on both sides.
    mid, half = 0.5 * (lo + hi), 0.4 * (hi - lo)
    qs = rng.uniform(mid - half, mid + half, size=(samples, model.n))
    sv = np.linalg.svd(jacobian(model, qs, frame), compute_uv=False)
    rows = min(6, model.n)
    return qs[int(np.argmax(sv[:, rows - 1]))]


def _plane_axes(plane):
    if isinstance(plane, str):
        if plane not in PLANES:
            raise ValueError(
                f"plane must be one of {list(PLANES)} or two (3,) axes, got {plane!r}"
            )
        u, v = (np.array(a) for a in PLANES[plane])
    else:
        u, v = (_vector(a, "plane", 3) for a in _pair(plane))
        if not np.linalg.norm(u) > 0:
            raise ValueError("plane: the first axis must not be zero")
        u = u / np.linalg.norm(u)
        v = v - (v @ u) * u
        if np.linalg.norm(v) < 1e-9:
            raise ValueError("plane axes must not be parallel")
        v = v / np.linalg.norm(v)
    return u, v


def working_plane(model, q, frame="tool") -> tuple[np.ndarray, np.ndarray]:
    """The plane (u, v) (two orthonormal (3,) base-frame axes) a frame's path lies in
    by default: ``"xy"`` for an open chain; for a closed chain the plane ⟂ gravity when
    the frame can move in it at ``q`` (u the base x axis, or y, projected into it, v =
    n × u with n against gravity), else the plane of the two largest singular
    directions of the frame's translational Jacobian J W (a planar mechanism's plane).

    ``ValueError`` when the frame cannot move in any plane (fewer than two
    translational degrees of freedom, e.g. a four-bar's one-DOF coupler point).
    """
    if not is_closed(model):
        model.frame_index(frame)  # a bad frame is refused by name here too
        return tuple(np.array(a) for a in PLANES["xy"])
    jv = jacobian(model, q, frame)[:3]  # (3, n_a): the frame's velocity per q̇_a
    s = np.linalg.svd(jv, compute_uv=False)
    if s.size < 2 or not s[1] > 1e-6 * max(s[0], 1e-300):
        raise ValueError(
            f"the frame {frame!r} of {model.name!r} cannot follow a planar path: it has "
            f"{int((s > 1e-6 * max(s[0], 1e-300)).sum()) if s.size else 0} translational "
            "degree(s) of freedom"
        )
    g = np.asarray(model.gravity, dtype=float)
    if np.linalg.norm(g) > 0:
        n = -g / np.linalg.norm(g)
        proj = jv - np.outer(n, n @ jv)
        sp = np.linalg.svd(proj, compute_uv=False)
        if sp[1] > 1e-3 * s[0]:
            return _plane_with_normal(n)
    w = np.linalg.svd(jv)[0]
    n = np.cross(w[:, 0], w[:, 1])
    return _plane_with_normal(n * np.sign(n[np.argmax(np.abs(n))]))


def _plane_with_normal(n):
    """(u, v) spanning the plane ⟂ n: u the base x (else y) projected, v = n × u."""
    n = n / np.linalg.norm(n)
    for e in np.eye(3)[:2]:
        u = e - (e @ n) * n
        if np.linalg.norm(u) > 0.1:
            u = u / np.linalg.norm(u)
            v = np.cross(n, u)
            return u, v / np.linalg.norm(v)
    raise AssertionError("unreachable: x and y cannot both be parallel to n")


def default_axes(model, q, frame="tool") -> np.ndarray:
    """Default semi-axes (2,) m of a path: 10 % and 5 % of the size at ``q`` — the
    frame's distance from the first joint (an open chain), or from the farthest
    actuated joint's origin (a closed chain: the mechanism's size)."""
    p = frame_pose(model, q, frame)[:3, 3]
    if is_closed(model):
        from ..kinematics.forward import forward_kinematics

        origins = forward_kinematics(model.tree, q)[model.actuated, :3, 3]
        size = np.linalg.norm(origins - p, axis=1).max()
    else:
        size = np.linalg.norm(p - _first_joint_origin(model, q))
    return np.array([0.10, 0.05]) * size


def _pair(plane):
    """``plane`` as two items (the in-plane axes), else ``ValueError`` naming plane."""
    try:
        u, v = plane
    except (TypeError, ValueError):
        raise ValueError(
            f"plane must be one of {list(PLANES)} or two (3,) axes, got {plane!r:.80}"
        ) from None
    return u, v


def _solve_path(model, frame, positions, rotation, q0, what, closed, progress=None):
    """Joint positions (N, n) for the frame poses along a path.

    Every sample is solved from the same start ``q0`` in one batched call, so the
    joint positions are a function of the pose alone: a closed path gives periodic
    joint motion, also for a redundant arm (continuation from the previous sample
    would let its null-space posture drift around each lap). A jump between
    consecutive samples far larger than the typical step (another IK branch) is an
    error, like an unreachable sample.
    """
    n_samples = positions.shape[0]
    targets = np.broadcast_to(np.eye(4), (n_samples, 4, 4)).copy()
    targets[:, :3, :3] = rotation
    targets[:, :3, 3] = positions
    res = _path_ik(model, targets, frame, q0, progress)
    bad = np.flatnonzero(~res.success)
    if bad.size:
        k = int(bad[0])
        raise ValueError(
            f"{what} is not reachable by {model.name!r} at sample {k} of {n_samples} "
            f"(position {np.array2string(positions[k], precision=4)} m): inverse "
            f"kinematics: {res.reason[k]}, residual {float(res.residual[k]):.3g}"
        )
    q = _unwrap(res.q, model)
    steps = np.abs(np.diff(np.vstack([q, q[:1]]) if closed else q, axis=0)).max(axis=1)
    typical = np.median(steps) + 1e-9
    jump = np.flatnonzero((steps > 20 * typical) & (steps > 0.05))
    if jump.size:
        k = int(jump[0])
        raise ValueError(
            f"{what}: inverse kinematics changes branch between samples {k} and "
            f"{(k + 1) % n_samples} (a joint moves {steps[k]:.3g} rad in one step); "
            "choose another start (q0), centre or a smaller path"
        )
    return q


def _path_ik(model, targets, frame, q0, progress) -> IKResult:
    """Inverse kinematics of the targets (N, 4, 4), each from q0 (n,); with a
    ``progress(done, total)`` callback, in blocks reported as they finish (the same
    result: every sample is solved on its own)."""
    count = targets.shape[0]
    if progress is None:
        return inverse_kinematics(model, targets, frame, q0=np.broadcast_to(q0, (count, model.n)))
    size = max(_IK_BLOCK, -(-count // _IK_STEPS))
    parts = []
    progress(0, count)
    for start in range(0, count, size):
        stop = min(start + size, count)
        starts = np.broadcast_to(q0, (stop - start, model.n))
        parts.append(inverse_kinematics(model, targets[start:stop], frame, q0=starts))
        progress(stop, count)
    return IKResult(
        **{
            f.name: np.concatenate([getattr(p, f.name) for p in parts])
            for f in dataclasses.fields(IKResult)
        }
    )


def _periodic_derivatives(q, dt):
    def d(x):
        return (
            -np.roll(x, -2, 0) + 8 * np.roll(x, -1, 0) - 8 * np.roll(x, 1, 0) + np.roll(x, 2, 0)
        ) / (12 * dt)

    qd = d(q)
    return qd, d(qd)


def _unwrap(q, model):
    """Continuous angles for revolute joints without limits (IK may wrap them)."""
    free = (model.kind == 0) & ~np.isfinite(model.q_min) & ~np.isfinite(model.q_max)
    q = q.copy()
    q[:, free] = np.unwrap(q[:, free], axis=0)
    return q


def ellipse(
    model,
    center=None,
    axes=None,
    *,
    plane=None,
    frame="tool",
    period=None,
    peak_acceleration=None,
    cycles: int = 1,
    rate: float = 1000.0,
    q0=None,
    progress=False,
) -> Trajectory:
    """The frame's origin around an ellipse, orientation held; a joint trajectory.

    Args:
        model: the robot.
        center: (3,) centre in the base frame, m; default the frame's position at q0.
        axes: (a, b) semi-axes along the plane's two axes, m; default
            :func:`default_axes` (10 % and 5 % of the frame's distance from the first
            joint at q0; a closed chain: of the mechanism's size).
        plane: ``"xy"``, ``"yz"``, ``"xz"`` or two (3,) in-plane directions (u, v);
            default :func:`working_plane` (``"xy"`` for an open chain).
        frame: the frame that traces the path.
        period: seconds per revolution; or ``peak_acceleration`` (m/s²): ω² max(a, b).
        cycles: whole revolutions to sample (the derivatives are periodic).
        rate: samples per second.
        q0: start configuration (n,), default :func:`default_start` (a closed chain:
            a full consistent state, default ``model.q0``).
        progress: ``False`` (silent), ``True`` (a tqdm bar on stderr, on a terminal
            only) or a ``callback(done, total)`` while inverse kinematics runs
            (:func:`robodyn._progress.reporter`): an open chain's path in blocks of
            at least 1024 samples (about 20 of them), a closed chain's (one
            continuation) at its start and end.

    The samples are spaced evenly over whole periods, so the rate is adjusted
    slightly from ``rate``. Raises ``ValueError`` if the ellipse is unreachable or the
    timing is not given exactly once. ``qddd``, ``qdddd``: by periodic differences
    (module docstring) for an open chain, ``None`` for a closed chain.
    """
    progress = reporter(progress, "inverse kinematics")
    q_start = default_start(model, frame) if q0 is None else _vector(q0, "q0", model.n)
    t0 = frame_pose(model, q_start, frame)
    c = t0[:3, 3].copy() if center is None else _vector(center, "center", 3)
    a, b = default_axes(model, q_start, frame) if axes is None else _vector(axes, "axes", 2)
    if not (a > 0 and b > 0):
        raise ValueError(f"axes must be two positive lengths, got {(a, b)}")
    u, v = working_plane(model, q_start, frame) if plane is None else _plane_axes(plane)
    if (period is None) == (peak_acceleration is None):
        raise ValueError("give exactly one of period (s) and peak_acceleration (m/s²)")
    if period is not None:
        w = 2 * np.pi / positive_float(period, "period")
    else:
        peak_acceleration = positive_float(peak_acceleration, "peak_acceleration")
        w = np.sqrt(peak_acceleration / max(a, b))
    cycles = positive_int(cycles, "cycles")
    rate = positive_float(rate, "rate")
    duration = min(cycles, MAX_SAMPLES) * 2 * np.pi / w  # min: no int-to-float overflow
    if cycles > MAX_SAMPLES or not duration * rate < MAX_SAMPLES:
        raise ValueError(
            f"period (or peak_acceleration), cycles and rate give {duration * rate:.3g} "
            f"samples, more than the {MAX_SAMPLES:.0e} allowed"
        )
    count = max(round(duration * rate), 8)
    t = np.arange(count) * (duration / count)  # whole periods: the last sample wraps
    phi = w * t
    ca, sb = a * np.cos(phi)[:, None], b * np.sin(phi)[:, None]
    pos = c + ca * u + sb * v
    vel = w * (-a * np.sin(phi)[:, None] * u + b * np.cos(phi)[:, None] * v)
    acc = -w * w * (ca * u + sb * v)
    if is_closed(model):
        q, qd, qdd = _closed_path(
            model, frame, pos, t0[:3, :3], q_start, "the ellipse", t[1] - t[0], progress
        )
        jerk = snap = None
    else:
        q = _solve_path(model, frame, pos, t0[:3, :3], q_start, "the ellipse", True, progress)
        qd, qdd = _periodic_derivatives(q, t[1] - t[0])
        jerk, snap = _periodic_derivatives(qdd, t[1] - t[0])
    desc = (
        f"ellipse {a:.3g} x {b:.3g} m, period {2 * np.pi / w:.3g} s, peak "
        f"acceleration {w * w * max(a, b):.4g} m/s²"
    )
    return Trajectory(
        t,
        q,
        qd,
        qdd,
        desc,
        {"frame": frame, "position": pos, "velocity": vel, "acceleration": acc},
        qddd=jerk,
        qdddd=snap,
    )


def circle(model, center=None, radius=None, *, plane=None, **options) -> Trajectory:
    """A circle: :func:`ellipse` with equal semi-axes ``radius`` (m; default the smaller
    of :func:`default_axes`, 5 % of the reach or size); ``plane`` and the keyword-only
    ``options`` as :func:`ellipse`."""
    if radius is None:
        frame = options.get("frame", "tool")
        q0 = options.get("q0")
        options["q0"] = default_start(model, frame) if q0 is None else _vector(q0, "q0", model.n)
        radius = default_axes(model, options["q0"], frame)[1]
    return ellipse(model, center, (radius, radius), plane=plane, **options)


def line(
    model,
    start,
    end,
    duration,
    *,
    frame="tool",
    rate: float = 1000.0,
    q0=None,
    progress=False,
) -> Trajectory:
    """A straight line from ``start`` to ``end`` (3,) m with a minimum-jerk time law.

    s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t / duration: rest to rest, orientation held at
    the frame's orientation in ``q0`` (default: inverse kinematics of ``start`` from
    :func:`default_start`; a closed chain: from ``model.q0``, the path by continuation).
    ``progress``: as :func:`ellipse`'s. ``qddd`` and ``qdddd`` are ``None`` (the
    differences lose them at the ends: module docstring).
    """
    progress = reporter(progress, "inverse kinematics")
    p0, p1 = _vector(start, "start", 3), _vector(end, "end", 3)
    t = _times(duration, rate)
    if t.shape[0] < 3:  # the derivatives are second-order differences
        raise ValueError(
            f"duration and rate give {t.shape[0]} samples; a line needs at least 3 "
            "(duration · rate >= 2)"
        )
    tau = t / t[-1]
    s = (10 * tau**3 - 15 * tau**4 + 6 * tau**5)[:, None]
    ds = ((30 * tau**2 - 60 * tau**3 + 30 * tau**4) / t[-1])[:, None]
    dds = ((60 * tau - 180 * tau**2 + 120 * tau**3) / t[-1] ** 2)[:, None]
    pos = p0 + s * (p1 - p0)
    q_start = default_start(model, frame) if q0 is None else _vector(q0, "q0", model.n)
    rot = frame_pose(model, q_start, frame)[:3, :3]
    dt = t[1] - t[0]
    if is_closed(model):
        q, qd, qdd = _closed_path(model, frame, pos, rot, q_start, "the line", dt, progress, False)
    else:
        q = _solve_path(model, frame, pos, rot, q_start, "the line", False, progress)
        qd = np.gradient(q, dt, axis=0, edge_order=2)
        qdd = np.gradient(qd, dt, axis=0, edge_order=2)
    return Trajectory(
        t,
        q,
        qd,
        qdd,
        f"line {np.linalg.norm(p1 - p0):.3g} m in {t[-1]:.3g} s",
        {
            "frame": frame,
            "position": pos,
            "velocity": ds * (p1 - p0),
            "acceleration": dds * (p1 - p0),
        },
    )


def _first_joint_origin(model, q):
    """Position (3,) of the first joint's frame (the robot's shoulder) at q."""
    if model.n == 0:
        raise ModelError(f"model {model.name!r} has no joints to move along a path")
    from ..kinematics.forward import forward_kinematics

    return forward_kinematics(model, q)[0, :3, 3]


def _closed_rows(model, q, frame) -> tuple[int, ...]:
    """The pose-error rows a closed chain's frame follows: its position, and its
    orientation too when the mechanism has more freedom than the position takes."""
    jac = jacobian(model, q, frame)  # (6, n_a) = J W
    rank = np.linalg.matrix_rank
    return (0, 1, 2, 3, 4, 5) if rank(jac, 1e-9) > rank(jac[:3], 1e-9) else (0, 1, 2)


def _closed_path(model, frame, positions, rotation, q0, what, dt, progress, periodic=True):
    """Full consistent (q, q̇, q̈) (N, n) of a closed chain along the frame's positions:
    inverse kinematics by continuation from q0, actuated derivatives by differences,
    the passive ones exactly by assemble."""
    from ..closed import assemble
    from ..closed.inverse import SINGULAR_RCOND, inverse_kinematics

    count = positions.shape[0]
    targets = np.broadcast_to(np.eye(4), (count, 4, 4)).copy()
    targets[:, :3, :3] = rotation
    targets[:, :3, 3] = positions
    rows = _closed_rows(model, q0, frame)
    if progress is not None:  # one continuation along the path: its start and end only
        progress(0, count)
    res = inverse_kinematics(model, targets, frame, q0, rows=rows, continuation=True, check=False)
    if progress is not None:
        progress(count, count)
    bad = np.flatnonzero(~res.success | (res.conditioning < SINGULAR_RCOND))
    if bad.size:
        k = int(bad[0])
        why = (
            f"a singularity (conditioning {float(res.conditioning[k]):.3g})"
            if res.success[k] or res.reason[k] == "singular"
            else f"closed-chain inverse kinematics: {res.reason[k]}, residual "
            f"{float(res.residual[k]):.3g}, closure {float(res.closure[k]):.3g}"
        )
        raise ValueError(
            f"{what} is not reachable by {model.name!r} at sample {k} of {count} (position "
            f"{np.array2string(positions[k], precision=4)} m): {why}; choose a smaller "
            "path (axes) or another centre"
        )
    q = _unwrap(res.q, model.tree)
    steps = np.abs(np.diff(np.vstack([q, q[:1]]) if periodic else q, axis=0)).max(axis=1)
    jump = np.flatnonzero((steps > 20 * (np.median(steps) + 1e-9)) & (steps > 0.05))
    if jump.size:
        k = int(jump[0])
        raise ValueError(
            f"{what}: {model.name!r} changes assembly or working mode between samples {k} "
            f"and {(k + 1) % count} (a joint moves {steps[k]:.3g} rad in one step), or "
            "passes a singularity; choose a smaller path or another centre"
        )
    qa = q[:, model.actuated]
    if periodic:
        qda, qdda = _periodic_derivatives(qa, dt)
    else:
        qda = np.gradient(qa, dt, axis=0, edge_order=2)
        qdda = np.gradient(qda, dt, axis=0, edge_order=2)
    try:
        asm = assemble(model, qa, qda, qdda, q0=q)
    except ValueError as exc:
        raise ValueError(f"{what}: {exc}") from None
    return asm.q, asm.qd, asm.qdd
