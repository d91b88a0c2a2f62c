"""Denavit-Hartenberg tables (standard and modified) to a :class:`robodyn.Model`.

Standard DH (Denavit-Hartenberg; Spong, Corke's ``DHRobot``): link frame i follows
link frame i−1 by

    T_{i-1,i} = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i),

joint i moves about / along z_{i−1}. Modified DH (Craig; Khalil-Kleinfinger, whose
(α, d, θ, r) are this module's (alpha, a, theta, d)):

    T_{i-1,i} = Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i),

joint i moves about / along z_i, and a row holds (a_{i−1}, α_{i−1}, θ_i, d_i).

The joint variable: for a revolute row θ_i = q_i + offset (``d`` constant), for a
prismatic row d_i = q_i + offset (``theta`` constant). A revolute row must not set
``theta`` (and a prismatic row must not set ``d``): the constant part of the joint
variable is ``offset``, one name for one thing.

Inertial parameters (``mass``, ``com``, ``inertia`` about the CoM) are given in the
row's own DH link frame i, as DH parameter tables publish them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields

import numpy as np

from .._describe import MAX_LENGTH, bounded, float_array
from .._fastpath import STATE_BOUND
from ..builder import ModelBuilder
from ..inertia import rotate
from ..model import Actuator, Model, ModelError
from ..spatial import rot_x, rot_z, transform

__all__ = ["DHLink", "from_dh"]


@dataclass(frozen=True)
class DHLink:
    """One row of a DH table (lengths in m, angles in rad); see the module docstring."""

    a: float = 0.0
    alpha: float = 0.0
    d: float = 0.0
    theta: float = 0.0
    kind: str = "revolute"
    offset: float = 0.0
    mass: float = 0.0
    com: Sequence[float] = (0.0, 0.0, 0.0)
    inertia: Sequence[Sequence[float]] | None = None
    q_min: float = -np.inf
    q_max: float = np.inf
    velocity_limit: float = np.inf
    effort_limit: float = np.inf
    actuator: Actuator | None = None
    name: str | None = None
    joint_name: str | None = None
    parent: int | None = -2  # −2: the previous row (a chain); None: the base


def _dh_standard_tail(a, alpha):
    return transform(rot_x(alpha), (a, 0.0, 0.0))


def _head(theta, d):
    """Rz(θ) Tz(d)."""
    return transform(rot_z(theta), (0.0, 0.0, d))


_SCALARS = (
    "a",
    "alpha",
    "d",
    "theta",
    "offset",
    "mass",
    "q_min",
    "q_max",
    "velocity_limit",
    "effort_limit",
)


def _real(value, where: str, field: str, shape=()):
    """``value`` as float64 of ``shape``; ModelError naming the row and the field."""
    if isinstance(value, np.ma.MaskedArray):
        raise ModelError(f"{where}: {field} is a masked array; a mask cannot be honoured")
    try:
        a = np.asarray(value)
        ok = a.dtype.kind in "iuf" and a.shape == shape
    except (TypeError, ValueError):  # ragged sequences
        ok = False
    if not ok:
        want = "a real number" if shape == () else f"real numbers of shape {shape}"
        raise ModelError(f"{where}: {field} must be {want}, got {value!r}")
    return a.astype(np.float64)


def _check_row(r: DHLink, where: str) -> None:
    """Types of a row's fields (values are checked by the Model)."""
    for f in _SCALARS:
        _real(getattr(r, f), where, f)
    _real(r.com, where, "com", (3,))
    if r.inertia is not None:
        _real(r.inertia, where, "inertia", (3, 3))
    if not isinstance(r.kind, str):
        raise ModelError(f"{where}: kind must be 'revolute' or 'prismatic', got {r.kind!r}")
    if r.actuator is not None and not isinstance(r.actuator, Actuator):
        raise ModelError(f"{where}: actuator must be an Actuator or None, got {r.actuator!r}")
    for f in ("name", "joint_name"):
        if getattr(r, f) is not None and not isinstance(getattr(r, f), str):
            raise ModelError(f"{where}: {f} must be a string or None, got {getattr(r, f)!r}")
    p = r.parent
    if p is not None and (isinstance(p, (bool, np.bool_)) or not isinstance(p, (int, np.integer))):
        raise ModelError(f"{where}: parent must be a row index or None, got {p!r}")


def _bounded_row(r: DHLink, where: str) -> None:
    """Lengths within ±MAX_LENGTH, angles within ±STATE_BOUND (docs/conventions.md)."""
    lengths = [("a", r.a), ("d", r.d)] + ([("offset", r.offset)] * (r.kind == "prismatic"))
    for f, v in lengths:
        bounded(v, MAX_LENGTH, where, f"{f} (m)")
    for f in ("alpha", "theta", "offset"):
        bounded(getattr(r, f), STATE_BOUND, where, f"{f} (rad)")


def _add_joint(builder, where: str, *args, **kwargs) -> None:
    """``builder.add_joint``, its ModelError prefixed with the row."""
    try:
        builder.add_joint(*args, **kwargs)
    except ModelError as e:
        raise ModelError(f"{where}: {e}") from None


def _as_link(row, i) -> DHLink:
    if isinstance(row, DHLink):
        return row
    if isinstance(row, Mapping):
        allowed = {f.name for f in fields(DHLink)}
        unknown = set(row) - allowed
        if unknown:
            raise ModelError(
                f"DH row {i}: unknown keys {sorted(unknown)}; allowed {sorted(allowed)}"
            )
        return DHLink(**row)
    raise ModelError(f"DH row {i}: expected a DHLink or a mapping, got {type(row).__name__}")


def from_dh(
    links,
    convention: str = "standard",
    *,
    name: str = "dh_robot",
    base=None,
    tool=None,
    gravity=(0.0, 0.0, -9.81),
    source: str = "",
) -> Model:
    """Build a model from a DH table.

    Args:
        links: rows, each a :class:`DHLink` or a mapping of its fields.
        convention: ``"standard"`` or ``"modified"`` (Craig / Khalil-Kleinfinger).
        base: transform (4, 4) of the DH base frame 0 in the world (default identity).
        tool: transform (4, 4) of the tool centre point in the last link frame.
        gravity: (3,) in the world frame, m/s².

    Frames: ``"base"`` (DH frame 0), each row's ``name`` (default ``link1..linkn``: DH
    link frame i), and ``"tool"``. Joints are named ``joint_name`` (default
    ``joint1..jointn``). With the modified convention a row's ``parent`` (a row index,
    or ``None`` for the base) describes a tree, Khalil-Kleinfinger style.

    Examples:
        Two unit links (standard DH, a = 1 m): at q = (0, π/2) the tool is at (1, 1, 0):

        >>> import numpy as np, robodyn
        >>> arm = robodyn.from_dh([robodyn.DHLink(a=1.0), robodyn.DHLink(a=1.0)])
        >>> print(robodyn.frame_pose(arm, [0.0, np.pi / 2])[:3, 3].round(6))
        [1. 1. 0.]
    """
    if convention not in ("standard", "modified"):
        raise ModelError(f"convention must be 'standard' or 'modified', got {convention!r}")
    rows = [_as_link(r, i) for i, r in enumerate(links)]
    if not rows:
        raise ModelError("a DH table needs at least one row")
    t_base = np.eye(4) if base is None else float_array(base, (4, 4), "DH table: base")
    b = ModelBuilder(name, gravity=gravity, source=source)
    b.add_frame("base", parent=None, placement=t_base)
    tails = []  # per row: body (joint) frame -> DH link frame
    for i, r in enumerate(rows):
        where = f"DH row {i} ({r.name if isinstance(r.name, str) else f'link{i + 1}'})"
        _check_row(r, where)
        if r.kind not in ("revolute", "prismatic"):
            raise ModelError(f"{where}: kind must be 'revolute' or 'prismatic', got {r.kind!r}")
        if r.kind == "revolute" and r.theta != 0.0:
            raise ModelError(
                f"{where}: theta is the joint variable of a revolute row; give its constant "
                f"part as offset={r.theta!r}"
            )
        if r.kind == "prismatic" and r.d != 0.0:
            raise ModelError(
                f"{where}: d is the joint variable of a prismatic row; give its constant "
                f"part as offset={r.d!r}"
            )
        _bounded_row(r, where)  # finite, each field named
        theta0 = r.offset if r.kind == "revolute" else r.theta
        d0 = r.d if r.kind == "revolute" else r.offset
        parent = i - 1 if r.parent == -2 else r.parent
        if parent is not None and not -1 <= parent < i:
            raise ModelError(f"{where}: parent {parent} must be an earlier row or None")
        if parent == -1:
            parent = None
        if convention == "standard":
            if parent not in (None, i - 1) or (parent is None and i > 0):
                raise ModelError(
                    f"{where}: the standard convention describes chains only; "
                    "use convention='modified' for a tree"
                )
            pre = t_base if parent is None else tails[parent]
            placement = pre @ _head(theta0, d0)
            tail = _dh_standard_tail(r.a, r.alpha)
        else:
            pre = t_base if parent is None else np.eye(4)
            placement = pre @ _dh_standard_tail(r.a, r.alpha) @ _head(theta0, d0)
            tail = np.eye(4)
        tails.append(tail)
        inertia_dh = np.zeros((3, 3)) if r.inertia is None else np.asarray(r.inertia, float)
        com_dh = np.asarray(r.com, dtype=float)
        _add_joint(
            b,
            where,
            r.joint_name or f"joint{i + 1}",
            parent=parent,
            kind=r.kind,
            axis=(0.0, 0.0, 1.0),
            placement=placement,
            mass=r.mass,
            com=tail[:3, :3] @ com_dh + tail[:3, 3],
            inertia=rotate(inertia_dh, tail[:3, :3]),
            q_min=r.q_min,
            q_max=r.q_max,
            velocity_limit=r.velocity_limit,
            effort_limit=r.effort_limit,
            actuator=r.actuator,
        )
        b.add_frame(r.name or f"link{i + 1}", parent=i, placement=tail)
    last = len(rows) - 1
    b.add_frame(
        "tool",
        parent=last,
        placement=tails[last]
        @ (np.eye(4) if tool is None else float_array(tool, (4, 4), "DH table: tool")),
    )
    return b.build()


def load_dh(path) -> Model:
    """Read a DH table from a JSON file (no code is evaluated).

    The file holds an object::

        {"name": "my_arm", "convention": "standard" | "modified",
         "gravity": [0, 0, -9.81],              (optional)
         "base": [[...4x4...]], "tool": [[...]],  (optional)
         "links": [{"a": 0.4, "alpha": 0, "d": 0, "kind": "revolute", "offset": 0,
                    "mass": 2.0, "com": [-0.2, 0, 0], "inertia": [[...3x3...]],
                    "q_min": -3.1, "q_max": 3.1, "name": "upper_arm",
                    "actuator": {"gear_ratio": 100, "rotor_inertia": 1e-5,
                                 "viscous": 0.1, "coulomb_pos": 0.2}}, ...]}

    Link keys are :class:`DHLink`'s fields; ``actuator`` keys are
    :class:`robodyn.Actuator`'s (joint side). Errors name the file and the link.
    """
    import json
    import pathlib

    p = pathlib.Path(path)
    try:
        doc = json.loads(p.read_text())
    except json.JSONDecodeError as e:
        raise ModelError(f"{p}: not valid JSON ({e.msg} at line {e.lineno})") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("links"), list):
        raise ModelError(f"{p}: expected an object with a 'links' list")
    allowed = {"name", "convention", "gravity", "base", "tool", "links", "source"}
    unknown = set(doc) - allowed
    if unknown:
        raise ModelError(f"{p}: unknown keys {sorted(unknown)}; allowed {sorted(allowed)}")
    rows = []
    for i, link in enumerate(doc["links"]):
        if not isinstance(link, dict):
            raise ModelError(f"{p}: links[{i}] must be an object")
        link = dict(link)
        act = link.pop("actuator", None)
        if act is not None:
            if not isinstance(act, dict):
                raise ModelError(f"{p}: links[{i}].actuator must be an object")
            try:
                link["actuator"] = Actuator(**act)
            except TypeError as e:
                raise ModelError(f"{p}: links[{i}].actuator: {e}") from None
        rows.append(link)
    try:
        return from_dh(
            rows,
            doc.get("convention", "standard"),
            name=str(doc.get("name", p.stem)),
            base=doc.get("base"),
            tool=doc.get("tool"),
            gravity=doc.get("gravity", (0.0, 0.0, -9.81)),
            source=str(doc.get("source", p)),
        )
    except ModelError as e:
        raise ModelError(f"{p}: {e}") from None
    except (TypeError, ValueError) as e:
        raise ModelError(f"{p}: {e}") from None
