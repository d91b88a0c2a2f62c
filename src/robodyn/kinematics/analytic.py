"""Closed-form inverse kinematics of planar 2R and 3R arms (lecture notes 003).

The arm is recognised from its geometry, not its name: a chain of two or three
revolute joints whose axes are all parallel, with the target frame fixed to the last
body. Rotations about parallel axes keep every point's height along the axis, so such
an arm moves the frame's origin in one plane, perpendicular to the axes, through the
origin at q = 0. Everything the closed form needs is read from forward kinematics at
q = 0: the plane, the link lengths (in-plane distances between consecutive axes, and
from the last axis to the frame's origin), the joints' zero references (the link
directions at q = 0) and the sense of each axis (an axis may point against the first
one, as URDF arms sometimes do). Base placements, DH offsets, offsets along the axes
and an arbitrary tool rotation are therefore all handled.

**The plane frame** P (returned as ``AnalyticIK.plane``, 4 × 4 in base coordinates):
origin where the first joint axis meets the motion plane, z along the first joint
axis (so planar angles are measured positively about it), x along the base x axis
projected onto the plane (the base y axis where x is within about 8° of the normal),
y = z × x. For ``robodyn.models.load("planar_2r")``/``("planar_3r")`` P is the base
frame. Planar coordinates of a base-frame point p are ``inverse_transform(P) @ p``.

**The closed form** (lecture notes 003, "inverse kinematics", planar 3R arm; the
2R arm is its wrist sub-problem). With the lecture's angles θ1 (link 1 from P's x
axis), θ2 (link 2 from link 1), θ3 (link 3 from link 2), all about P's z axis:

- wrist point: x_w = x_e − l3 cos φ_e, y_w = y_e − l3 sin φ_e (3R only; for 2R the
  frame's origin is the wrist), r² = x_w² + y_w²;
- θ2 = π − β = π − acos((l1² + l2² − r²) / (2 l1 l2)),
- θ1 = α − γ, α = atan2(y_w, x_w), γ = acos((r² + l1² − l2²) / (2 l1 r)),
- θ3 = φ_e − θ1 − θ2;
- the second solution θ1' = θ1 + 2γ, θ2' = −θ2, θ3' = θ3 + 2θ2 − 2γ.

The code evaluates the same angles as θ2 = atan2(s2, c2) and γ = atan2(l2 s2, l1 +
l2 c2), with s2 factored as √((L − r)(L + r)(r − L')(r + L'))/(2 l1 l2) (L = l1 + l2,
L' = |l1 − l2|), which stays accurate next to the workspace boundaries where the
acos form loses half the digits. Here φ_e is the tool's planar angle (see below) and
l3, φ_e include the constant angle between the tool's reference axis and link 3.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import positive_float, real_array
from ..model import REVOLUTE, ModelError
from .forward import forward_kinematics, frame_pose

__all__ = ["AnalyticIK", "analytic_ik"]

# Geometric tests on the model at q = 0 (parallel axes, non-zero links): relative to
# the arm's size; these are decisions about the description, far above round-off.
_GEOMETRY_TOL = 1e-9
# A wrist within this many ulps (of the reach l1 + l2) of a workspace boundary is on
# it: one solution (θ2 = 0 or π) instead of two that differ only by round-off.
_BOUNDARY_ULPS = 64


@dataclass(frozen=True, eq=False)
class AnalyticIK:
    """All closed-form inverse-kinematics solutions for one target.

    Named as every result with a verdict (docs/conventions.md, "Results").

    Attributes:
        q: ``(k, n)`` joint positions (rad), one row per solution, each joint wrapped
            into [−π, π) (or shifted by 2π into its limits); ``k`` is 2 inside the
            workspace (the lecture's solution first: θ2 ∈ (0, π) about the plane
            normal, then its mirror θ1' = θ1 + 2γ, θ2' = −θ2), 1 on a workspace
            boundary (the two coincide: θ2 = 0 or π), 0 when unreachable.
        success: ``True`` when there is at least one solution (``k > 0``).
        reason: ``"solved"`` on success, else why there is no solution (out of reach,
            off the plane, tilted, outside the joint limits).
        plane: ``(4, 4)`` the arm's plane frame P in base coordinates (module docstring).
        lengths: ``(l1, l2)`` or ``(l1, l2, l3)`` (m), the arm's link lengths.
    """

    q: np.ndarray
    success: bool
    reason: str
    plane: np.ndarray
    lengths: tuple[float, ...]


@dataclass(frozen=True)
class _Planar:
    """The planar-arm geometry read from forward kinematics at q = 0."""

    n: int
    plane: np.ndarray  # (4, 4) P in base coordinates
    lengths: tuple[float, ...]
    beta: tuple[float, ...]  # link directions at q = 0 in P (rad)
    sense: np.ndarray  # (n,) +1 / −1: each axis along / against P's z
    tool_ref: np.ndarray  # (3,) the tool's in-plane reference axis, in tool coordinates
    tool_normal: np.ndarray  # (3,) P's z axis in tool coordinates (constant)
    phi0: float  # planar angle of tool_ref at q = 0 (rad)


def _unsupported(model, why: str) -> ModelError:
    return ModelError(
        f"analytic_ik: no closed form is known for model {model.name!r} ({why}); "
        "closed forms cover planar RR and RRR chains only. Use the numerical "
        "robodyn.inverse_kinematics instead"
    )


def _planar_geometry(model, k: int) -> _Planar:
    n = model.n
    if n not in (2, 3):
        raise _unsupported(model, f"it has {n} joint{'s' * (n != 1)}, not 2 or 3")
    if np.any(model.kind != REVOLUTE):
        raise _unsupported(model, "not all joints are revolute")
    if np.any(model.parent != np.arange(-1, n - 1)):
        raise _unsupported(model, "its joints do not form a chain")
    if model.frame_parent[k] != n - 1:
        raise _unsupported(model, f"frame {model.frame_names[k]!r} is not fixed to the last body")
    q0 = np.zeros(n)
    t = forward_kinematics(model, q0)
    tf = frame_pose(model, q0, k)
    axes = np.einsum("jab,jb->ja", t[:, :3, :3], model.axis)
    normal = axes[0] / np.linalg.norm(axes[0])
    cosines = axes @ normal
    for j in range(1, n):
        if np.linalg.norm(np.cross(axes[j], normal)) > _GEOMETRY_TOL:
            raise _unsupported(
                model, f"joint axes 1 and {j + 1} are not parallel: not a planar arm"
            )
    sense = np.where(cosines > 0.0, 1.0, -1.0)
    # Project the axis points into the plane through the frame's origin.
    tip = tf[:3, 3]
    height = tip @ normal
    pts = t[:, :3, 3] - np.outer(t[:, :3, 3] @ normal - height, normal)
    ex = np.eye(3)[0] if abs(normal[0]) < 0.99 else np.eye(3)[1]
    ex = ex - (ex @ normal) * normal
    ex /= np.linalg.norm(ex)
    ey = np.cross(normal, ex)
    plane = np.eye(4)
    plane[:3, 0], plane[:3, 1], plane[:3, 2], plane[:3, 3] = ex, ey, normal, pts[0]
    plane.setflags(write=False)
    links = np.vstack([pts[1:], tip]) - pts
    lengths = np.linalg.norm(links, axis=1)
    scale = max(1.0, float(lengths.sum()))
    for j in range(2):
        if lengths[j] <= _GEOMETRY_TOL * scale:
            what = "the frame's origin" if j == n - 1 else f"joint axis {j + 2}"
            raise _unsupported(model, f"{what} lies on joint axis {j + 1} (zero link length)")
    beta = np.arctan2(links @ ey, links @ ex)
    if n == 3 and lengths[2] <= _GEOMETRY_TOL * scale:
        lengths[2], beta[2] = 0.0, 0.0  # the frame's origin is on axis 3: θ3 is orientation only
    # The tool's in-plane reference axis: its x axis, or its y axis where x is (nearly)
    # along the normal; fixed in the tool frame, it turns by Σ sense_j q_j about the normal.
    rt = tf[:3, :3]
    tool_normal = rt.T @ normal
    ref = np.eye(3)[0] if abs(tool_normal[0]) < 0.99 else np.eye(3)[1]
    ref = ref - (ref @ tool_normal) * tool_normal
    ref /= np.linalg.norm(ref)
    w = rt @ ref
    return _Planar(
        n=n,
        plane=plane,
        lengths=tuple(float(x) for x in lengths),
        beta=tuple(float(b) for b in beta),
        sense=sense,
        tool_ref=ref,
        tool_normal=tool_normal,
        phi0=float(np.arctan2(w @ ey, w @ ex)),
    )


def _two_link(l1: float, l2: float, x: float, y: float, where: str):
    """Lecture-angle solutions (θ1, θ2) placing the wrist at (x, y); or ([], reason)."""
    r = float(np.hypot(x, y))
    reach, inner = l1 + l2, abs(l1 - l2)
    band = _BOUNDARY_ULPS * np.finfo(float).eps * reach
    if r > reach + band:
        return [], (f"target out of reach: {where} |p_w| = {r:.6g} m > l1 + l2 = {reach:.6g} m")
    if r < inner - band:
        return [], (
            f"target out of reach: {where} |p_w| = {r:.6g} m < |l1 - l2| = {inner:.6g} m "
            "(inside the inner workspace boundary)"
        )
    alpha = float(np.arctan2(y, x))
    if r >= reach - band:  # stretched: θ2 = 0
        return [(alpha, 0.0)], ""
    if r <= inner + band:  # folded: θ2 = π
        if r <= band:  # l1 = l2 and the wrist on axis 1: every θ1 works; one is returned
            return [(None, np.pi)], ""
        return [(alpha if l1 > l2 else alpha + np.pi, np.pi)], ""
    c2 = (r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    s2 = np.sqrt((reach - r) * (reach + r) * (r - inner) * (r + inner)) / (2.0 * l1 * l2)
    theta2 = float(np.arctan2(s2, c2))  # π − β, in (0, π)
    gamma = float(np.arctan2(l2 * s2, l1 + l2 * c2))  # acos((r² + l1² − l2²)/(2 l1 r))
    return [(alpha - gamma, theta2), (alpha + gamma, -theta2)], ""


def _wrap_into_limits(model, q: np.ndarray) -> np.ndarray | None:
    """q wrapped into [−π, π) per joint, or shifted by whole turns into the limits."""
    q = (q + np.pi) % (2.0 * np.pi) - np.pi
    for j in range(q.shape[0]):
        lo, hi = model.q_min[j], model.q_max[j]
        if lo <= q[j] <= hi:
            continue
        if not np.isfinite(lo):
            turns = np.floor((hi - q[j]) / (2.0 * np.pi))  # the highest copy below hi
        else:
            turns = np.ceil((lo - q[j]) / (2.0 * np.pi))  # the lowest copy above lo
        q[j] += 2.0 * np.pi * turns
        if not lo <= q[j] <= hi:
            return None
    return q


def _target(geo: _Planar, target_pose, tol: float):
    """The target in plane coordinates: ((x, y, φ or None), reason)."""
    a = real_array(target_pose, "target_pose")
    if geo.n == 2:
        shapes = "(3,) a base-frame position, (2,) planar (x, y), or a (4, 4) pose"
        ok = a.shape in ((2,), (3,), (4, 4))
    else:
        shapes = "(3,) a planar pose (x, y, φ) in the arm's plane frame, or a (4, 4) pose"
        ok = a.shape in ((3,), (4, 4))
    if not ok:
        raise ValueError(
            f"target_pose must have shape {shapes} for the planar {geo.n}R arm; got shape "
            f"{a.shape} (a single target: batches are not supported)"
        )
    if not np.isfinite(a).all():
        raise ValueError("target_pose contains non-finite values (NaN or inf)")
    if a.shape == (2,) or (geo.n == 3 and a.shape == (3,)):
        return (float(a[0]), float(a[1]), float(a[2]) if geo.n == 3 else None), ""
    if a.shape == (4, 4):
        r = a[:3, :3]
        if np.abs(r @ r.T - np.eye(3)).max() > 1e-6 or np.abs(a[3] - [0, 0, 0, 1]).max() > 0:
            raise ValueError(
                "target_pose: a (4, 4) pose needs a rotation block and last row [0, 0, 0, 1]"
            )
        p = a[:3, 3]
    else:
        p = a
    e = p - geo.plane[:3, 3]
    ex, ey, normal = geo.plane[:3, 0], geo.plane[:3, 1], geo.plane[:3, 2]
    scale = max(1.0, sum(geo.lengths))
    off = float(e @ normal)
    if abs(off) > tol * scale:
        return None, (
            f"target is {off:.3g} m out of the arm's plane (plane normal {normal.round(6)} "
            f"through {geo.plane[:3, 3].round(6)}); a planar arm cannot leave it"
        )
    phi = None
    if geo.n == 3:
        r = a[:3, :3]
        u = r @ geo.tool_normal  # where the target puts the joint axis
        tilt = float(np.arctan2(np.linalg.norm(np.cross(u, normal)), u @ normal))
        if tilt > tol:
            return None, (
                f"target orientation tilts the plane normal by {tilt:.3g} rad; a planar "
                "3R arm can only rotate its tool about the normal"
            )
        w = r @ geo.tool_ref
        phi = float(np.arctan2(w @ ey, w @ ex))
    return (float(e @ ex), float(e @ ey), phi), ""


def analytic_ik(model, target_pose, frame="tool", *, tol: float = 1e-9) -> AnalyticIK:
    """All closed-form inverse-kinematics solutions of a planar 2R or 3R arm.

    Lecture notes 003, "inverse kinematics" (multiple solutions); the formulas and
    the conventions are in the module docstring. One target per call (no batches).

    Args:
        model: a chain of two or three revolute joints with parallel axes (any base
            placement, DH offsets, offsets along the axes, axes of either sense);
            recognised from forward kinematics at q = 0, not from its name.
        target_pose: for a 2R arm, a position ``(3,)`` in base coordinates (m), a
            planar position ``(2,)`` (x, y) in the plane frame P (m), or a ``(4, 4)``
            pose in base coordinates of which only the position is used (a 2R arm
            cannot choose its orientation). For a 3R arm, a planar pose ``(3,)``
            (x, y, φ) in P — φ (rad) the angle about P's z axis from P's x axis to the
            tool's reference axis (its x axis, or its y axis when x is along the
            joint axes; for ``planar_3r`` φ = θ1 + θ2 + θ3) — or a ``(4, 4)`` pose in
            base coordinates.
        frame: the target frame (name or index) on the last body; default ``"tool"``.
        tol: how far a base-frame target may lie off the arm's plane, relative to the
            arm's reach l1 + l2 (+ l3) in metres (at least 1 m), and how far a 3R
            target's orientation may tilt the joint axis (rad), before it is rejected
            as unreachable.

    Returns:
        :class:`AnalyticIK` (not a bare array): ``q`` ``(k, n)``, one row per solution,
        with k = 2 (both branches), 1 on
        a workspace boundary (the stretched θ2 = 0 or folded θ2 = π arm, within
        64 ulps of the reach; with l1 = l2 and the wrist on the first axis every θ1
        works and the one with q1 = 0 is returned), or 0 with ``success`` False and
        ``reason`` saying why (out of reach, off the plane, tilted, outside the joint
        limits); ``success`` True and ``reason`` ``"solved"`` otherwise. Solutions are
        wrapped into [−π, π) per joint, or shifted by whole turns into the joint
        limits; those that cannot be are dropped.

    Raises:
        robodyn.ModelError: the model is not a planar RR/RRR chain (no closed form is
            known for it; use the numerical ``inverse_kinematics``).
        ValueError: ``target_pose`` has the wrong shape or non-finite values.
    """
    k = model.frame_index(frame)
    geo = _planar_geometry(model, k)
    tol = positive_float(tol, "tol", allow_zero=True)
    target, reason = _target(geo, target_pose, tol)
    if target is None:
        none = np.empty((0, model.n))
        none.setflags(write=False)
        return AnalyticIK(none, False, reason, geo.plane, geo.lengths)
    x, y, phi = target
    l1, l2 = geo.lengths[:2]
    b1, b2 = geo.beta[:2]
    s = geo.sense
    if geo.n == 3:
        # Link 3's planar direction ψ is the tool angle φ plus a constant.
        psi = phi + geo.beta[2] - geo.phi0
        x, y = x - geo.lengths[2] * np.cos(psi), y - geo.lengths[2] * np.sin(psi)
    pairs, reason = _two_link(l1, l2, x, y, "wrist" if geo.n == 3 else "target")
    rows = []
    for theta1, theta2 in pairs:
        if theta1 is None:
            theta1 = b1
        q = [s[0] * (theta1 - b1), s[1] * (theta2 - (b2 - b1))]
        if geo.n == 3:
            theta3 = psi - theta1 - theta2
            q.append(s[2] * (theta3 - (geo.beta[2] - b2)))
        qw = _wrap_into_limits(model, np.array(q))
        if qw is not None:
            rows.append(qw)
    if pairs and not rows:
        reason = f"all {len(pairs)} closed-form solutions lie outside the joint limits"
    sol = np.array(rows, dtype=np.float64).reshape(-1, model.n)
    sol.setflags(write=False)
    found = sol.shape[0] > 0
    return AnalyticIK(sol, found, "solved" if found else reason, geo.plane, geo.lengths)
