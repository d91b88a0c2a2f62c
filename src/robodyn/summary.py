"""A model described in text: what ``robodyn info`` prints, for the library's users."""

from __future__ import annotations

import numpy as np

from ._validate import state
from .model import Model, tree_of

__all__ = ["describe"]


def _num(x: float, width: int = 9) -> str:
    if np.isinf(x):
        return f"{'inf' if x > 0 else '-inf':>{width}}"
    return f"{x:>{width}.4g}"


def describe(model, q=None) -> str:
    """A model described in text (what ``robodyn info`` prints): its source and gravity,
    each joint's kind, parent, limits and actuator (gear ratio, rotor inertia, joint-side
    friction), each body's mass, CoM and principal moments, its frames, and the tool
    frame's pose at ``q``.

    Args:
        model: a :class:`robodyn.Model` or a closed chain (its spanning tree's
            description, with a line naming its loops and actuated joints).
        q: (n,) joint positions for the pose (rad, m); default zeros, a closed chain's
            ``q0``.

    Raises ``ValueError`` for a ``q`` of the wrong shape or with non-finite values.
    """
    from .closed.chain import is_closed
    from .kinematics import frame_pose

    closed = model if is_closed(model) else None
    model = tree_of(model)
    if not isinstance(model, Model):
        raise ValueError(
            f"model must be a robodyn.Model or a closed chain, got {type(model).__name__}"
        )
    if q is None:
        q = np.array(closed.q0) if closed is not None else np.zeros(model.n)
    flat, lead = state(model, q, "q")
    if lead != ():
        raise ValueError(f"q must be one state of shape ({model.n},), got a batch {lead}")
    q = flat.reshape(model.n)
    kinds = ("revolute", "prismatic")
    lines = [f"{model.name}: {model.n} joints, {len(model.frame_names)} frames"]
    if closed is not None:
        loops = ", ".join(
            f"{lp.name} ({lp.kind}: {lp.frame_a}, {lp.frame_b})" for lp in closed.loops
        )
        lines.append(f"closed chain: actuated {list(closed.actuated_names)}, loops {loops}")
    if model.source:
        lines.append(f"source: {model.source}")
    lines.append(f"gravity: {np.array2string(model.gravity, precision=4)} m/s^2 (base frame)")
    lines.append("")
    lines.append("joints  (limits in rad or m; friction on the joint side, N m or N)")
    lines.append(
        f"  {'#':>2} {'name':<16} {'kind':<9} {'parent':<14} {'q_min':>9} {'q_max':>9}"
        f" {'gear':>9} {'I_rotor':>9} {'F_v':>9} {'F_s+':>9} {'F_s-':>9}"
    )
    for i in range(model.n):
        p = model.parent[i]
        parent = "base" if p < 0 else model.joint_names[p]
        lines.append(
            f"  {i:>2} {model.joint_names[i]:<16} {kinds[model.kind[i]]:<9} {parent:<14}"
            f"{_num(model.q_min[i], 10)}{_num(model.q_max[i], 10)}"
            f"{_num(model.gear_ratio[i], 10)}{_num(model.rotor_inertia[i], 10)}"
            f"{_num(model.viscous[i], 10)}{_num(model.coulomb_pos[i], 10)}"
            f"{_num(model.coulomb_neg[i], 10)}"
        )
    lines.append("")
    lines.append(
        "bodies  (mass kg; CoM m in the joint frame; principal moments kg m^2 at the CoM)"
    )
    for i in range(model.n):
        lam = np.linalg.eigvalsh(model.inertia[i])
        lines.append(
            f"  {i:>2} {model.joint_names[i]:<16} m = {model.mass[i]:<9.4g} "
            f"com = {np.array2string(model.com[i], precision=4, suppress_small=True):<28} "
            f"I = {np.array2string(lam, precision=4)}"
        )
    lines.append(f"  total mass {model.mass.sum():.4g} kg")
    lines.append("")
    lines.append(f"frames: {', '.join(model.frame_names)}")
    lines.append("")
    lines.append(f"pose at q = {np.array2string(q, precision=4, separator=', ')}:")
    shown = [f for f in ("tool",) if f in model.frame_names] or list(model.frame_names[-1:])
    for f in shown:
        t = frame_pose(model, q, f)
        pos = np.array2string(t[:3, 3], precision=5, suppress_small=True)
        lines.append(f"  {f}: position {pos} m")
        for row in t[:3, :3]:
            lines.append(f"      {np.array2string(row, precision=5, suppress_small=True)}")
    return "\n".join(lines)
