"""The robot model: a frozen description every algorithm reads.

A :class:`Model` has ``n`` joints, indexed ``0..n-1`` with parents before children
(``parent[i] < i``; ``-1`` is the base), so chains and trees are both described by
the ``parent`` array. Joint ``i`` moves body ``i``; the body's frame is the joint
frame: at configuration ``q`` its pose in the parent body's frame is

    placement[i] @ motion(kind[i], axis[i], q[i])

with ``motion`` a rotation about ``axis`` (revolute) or a translation along it
(prismatic). Body inertial parameters are in the body frame: ``mass`` (kg), ``com``
(m) and ``inertia`` about the CoM (kg·m²). Named frames (the tool centre point, the
links of a URDF, the DH link frames) are fixed to a joint's body, or to the base
(parent ``-1``). Everything is SI; see ``docs/conventions.md``.

Arrays are contiguous float64 (int64 for indices) and read-only, so a model is safe to
share between threads and processes; the kernels read one packed copy,
``model.packed`` (n, 37), laid out as ``robodyn._layout`` says.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from functools import cached_property

import numpy as np

from . import _describe as D
from . import _layout as L
from .errors import ModelError

__all__ = [
    "PRISMATIC",
    "REVOLUTE",
    "Actuator",
    "Frame",
    "Mimic",
    "Model",
    "ModelError",
]

REVOLUTE = 0
PRISMATIC = 1
_KINDS = {"revolute": REVOLUTE, "prismatic": PRISMATIC}


@dataclass(frozen=True)
class Actuator:
    """The drive of one joint. Defaults describe an ideal, direct drive.

    Friction and stiffness are **joint-side** quantities (torques in N·m, or forces
    in N for a prismatic joint, acting on the joint coordinate); descriptions given
    on the motor side are converted when the model is built (see
    ``Actuator.from_motor_side``).

    - ``gear_ratio`` N: motor turns per joint turn (q_motor = N q).
    - ``rotor_inertia`` I_m: motor rotor inertia on the motor side (kg·m²); the joint
      sees N² I_m (``Model.armature``).
    - ``viscous`` F_v: viscous friction, torque F_v q̇.
    - ``coulomb_pos`` F_s+, ``coulomb_neg`` F_s−: dry friction magnitudes (>= 0), the
      torque is +F_s+ for q̇ > 0 and −F_s− for q̇ < 0. ``coulomb_neg`` defaults to
      ``coulomb_pos``.
    - ``stiffness`` K and ``rest`` q_rest: a joint spring K (q − q_rest); 0 for none.
    """

    gear_ratio: float = 1.0
    rotor_inertia: float = 0.0
    viscous: float = 0.0
    coulomb_pos: float = 0.0
    coulomb_neg: float | None = None
    stiffness: float = 0.0
    rest: float = 0.0

    @classmethod
    def from_motor_side(
        cls,
        gear_ratio: float,
        rotor_inertia: float = 0.0,
        viscous: float = 0.0,
        coulomb_pos: float = 0.0,
        coulomb_neg: float | None = None,
        stiffness: float = 0.0,
        rest: float = 0.0,
    ) -> Actuator:
        """An actuator whose friction is given on the motor side (as RTB's DH models do).

        Motor-side viscous friction B_m becomes N² B_m on the joint, Coulomb friction
        T_c becomes |N| T_c; rotor inertia stays on the motor side (it is stored so).
        """
        n = float(gear_ratio)
        neg = None if coulomb_neg is None else abs(n) * coulomb_neg
        return cls(n, rotor_inertia, n * n * viscous, abs(n) * coulomb_pos, neg, stiffness, rest)


@dataclass(frozen=True)
class Frame:
    """A named frame fixed to body ``parent`` (−1: the base) at ``placement`` (4, 4)."""

    name: str
    parent: int
    placement: np.ndarray


@dataclass(frozen=True)
class Mimic:
    """A URDF mimic relation, kept for later use: q[joint] = multiplier q[mimicked] + offset.

    The joints stay independent coordinates in every algorithm (as Pinocchio does by
    default).
    """

    joint: int
    mimicked: int
    multiplier: float = 1.0
    offset: float = 0.0


# The per-joint actuator arrays of a Model, named as the Actuator fields they hold.
ACTUATOR_FIELDS = tuple(f.name for f in fields(Actuator))


_float_array = D.float_array
_check_transform = D.check_transform


def _check_tree(name, names, parent, kind):
    """The parent (n,) and kind (n,) int64 arrays, parents before children."""
    n = len(names)
    try:
        par = np.array(parent, dtype=np.int64).reshape(-1)
        kinds = np.array(kind, dtype=np.int64).reshape(-1)
    except (TypeError, ValueError, OverflowError):
        raise ModelError(f"model {name!r}: parent and kind must be integers") from None
    if par.shape != (n,):
        raise ModelError(f"model {name!r}: parent has {par.size} entries, expected {n}")
    for i, p in enumerate(par):
        if not -1 <= p < i:
            raise ModelError(
                f"joint {names[i]!r}: parent index {p} must be -1 (base) or a joint "
                f"before it (0..{i - 1}); order joints parents first"
            )
    if kinds.shape != (n,) or not np.all(np.isin(kinds, (REVOLUTE, PRISMATIC))):
        raise ModelError(f"model {name!r}: kind must be {n} values of REVOLUTE/PRISMATIC")
    return par, kinds


def _check_axes(name, names, axis):
    """Unit joint axes (n, 3); unit axes are kept bit for bit as given."""
    n = len(names)
    ax = _float_array(axis, (n, 3), f"model {name!r}: axis")
    norms = np.linalg.norm(ax, axis=1)
    for i in range(n):
        if not np.isfinite(norms[i]) or not 1e-9 <= norms[i] <= D.MAX_LENGTH:
            raise ModelError(f"joint {names[i]!r}: axis {ax[i]} is not a usable direction")
    # A rebuilt model (replace, pickle) must equal its original exactly.
    off = np.abs(norms - 1.0) > 4 * np.finfo(float).eps
    ax[off] = ax[off] / norms[off, None]
    return ax


def _check_frames(name, n, frames):
    """Frame names, parents (-1: the base) and placements, checked."""
    fnames, fpar, fpl = [], [], []
    for f in frames:
        if f.name in fnames:
            raise ModelError(f"model {name!r}: duplicate frame name {f.name!r}")
        if isinstance(f.parent, (bool, np.bool_)) or not -1 <= f.parent < n:
            raise ModelError(f"frame {f.name!r}: parent {f.parent!r} is not a joint index")
        fnames.append(str(f.name))
        fpar.append(int(f.parent))
        fpl.append(_check_transform(f.placement, f"frame {f.name!r} placement"))
    return fnames, fpar, fpl


def _readonly(a, dtype=np.float64):
    a = np.ascontiguousarray(a, dtype=dtype)
    a.setflags(write=False)
    return a


class Model:
    """A frozen robot description (see the module docstring for conventions).

    Build one with :class:`ModelBuilder`, :func:`robodyn.from_dh`,
    :func:`robodyn.load_urdf` or :func:`robodyn.models.load`; the constructor
    validates everything and raises :class:`ModelError` naming the element at fault.

    Attributes (``n`` joints, ``nf`` frames):
        name, source: what the robot is and where its description came from.
        joint_names (n,), parent (n,) int64, kind (n,) int64 (``REVOLUTE`` = 0,
        ``PRISMATIC`` = 1), axis (n, 3) unit vectors in the joint frame,
        placement (n, 4, 4), mass (n,), com (n, 3), inertia (n, 3, 3) about the CoM,
        q_min, q_max, velocity_limit, effort_limit (n,) (±inf where unlimited),
        gear_ratio, rotor_inertia, viscous, coulomb_pos, coulomb_neg, stiffness,
        rest (n,) the actuators, frame_names (nf,), frame_parent (nf,) int64,
        frame_placement (nf, 4, 4), gravity (3,) in the base frame (m/s²),
        mimic: tuple of :class:`Mimic`,
        massless_joints: names of the joints whose moving subtree has no mass (and,
        revolute, no inertia): B(q) is singular there, so the direct model needs their
        rotor inertia (``forward_dynamics`` raises ``ValueError`` otherwise).

    Every number is bounded (docs/conventions.md, "Accepted ranges";
    ``robodyn._describe``) so that no kernel can overflow.
    """

    def __init__(
        self,
        *,
        name: str,
        joint_names: Sequence[str],
        parent,
        kind,
        axis,
        placement,
        mass,
        com,
        inertia,
        q_min=None,
        q_max=None,
        velocity_limit=None,
        effort_limit=None,
        actuators: Sequence[Actuator] | None = None,
        frames: Sequence[Frame] = (),
        gravity=(0.0, 0.0, -9.81),
        mimic: Sequence[Mimic] = (),
        source: str = "",
        inertia_rtol: float = 1e-6,
        inertia_atol: float = 1e-6,
    ):
        names = tuple(str(s) for s in joint_names)
        n = len(names)
        if n == 0:
            raise ModelError(
                f"model {name!r}: no moving joint; a Model needs at least one (revolute "
                "or prismatic) joint"
            )
        if len(set(names)) != n:
            dup = sorted({s for s in names if names.count(s) > 1})
            raise ModelError(f"model {name!r}: duplicate joint names {dup}")
        par, kinds = _check_tree(name, names, parent, kind)
        ax = _check_axes(name, names, axis)
        pl = _float_array(placement, (n, 4, 4), f"model {name!r}: placement")
        for i in range(n):
            _check_transform(pl[i], f"joint {names[i]!r} placement")
        ms, cm, ine = D.check_bodies(name, names, mass, com, inertia, inertia_rtol, inertia_atol)
        qmin, qmax, vlim, elim = D.check_limits(
            name, names, q_min, q_max, velocity_limit, effort_limit
        )
        acts = tuple(actuators) if actuators is not None else (Actuator(),) * n
        act = D.check_actuators(name, names, acts, ACTUATOR_FIELDS)
        g = D.check_gravity(gravity, name)

        fnames, fpar, fpl = _check_frames(name, n, frames)
        mimic = D.check_mimic(name, names, mimic)

        self.name = str(name)
        self.source = str(source)
        self.n = n
        self.joint_names = names
        self.parent = _readonly(par, np.int64)
        self.kind = _readonly(kinds, np.int64)
        self.axis = _readonly(ax)
        self.placement = _readonly(pl)
        self.mass = _readonly(ms)
        self.com = _readonly(cm)
        self.inertia = _readonly(ine)
        self.q_min, self.q_max = _readonly(qmin), _readonly(qmax)
        self.velocity_limit, self.effort_limit = _readonly(vlim), _readonly(elim)
        for field_name, row in zip(ACTUATOR_FIELDS, act, strict=True):
            setattr(self, field_name, _readonly(row))
        self.gravity = _readonly(g)
        self.frame_names = tuple(fnames)
        self.frame_parent = _readonly(np.array(fpar, dtype=np.int64).reshape(-1), np.int64)
        self.frame_placement = _readonly(np.array(fpl, dtype=np.float64).reshape(-1, 4, 4))
        self.mimic = tuple(mimic)
        self.packed = _readonly(_pack(pl, ax, kinds, par, ms, cm, ine, act))
        # Known at freeze so that the direct model's error costs nothing per call.
        self.massless_joints = D.massless_joints(names, par, kinds, ms, ine)
        self._frozen = True

    def __setattr__(self, key, value):
        if getattr(self, "_frozen", False):
            raise AttributeError(f"Model is immutable; cannot set {key!r}")
        object.__setattr__(self, key, value)

    def __reduce__(self):
        return (_rebuild, (self.description(),))

    def __repr__(self):
        kinds = "".join("RP"[k] for k in self.kind)
        return f"<Model {self.name!r}: {self.n} joints ({kinds}), {len(self.frame_names)} frames>"

    @property
    def actuators(self) -> tuple[Actuator, ...]:
        """The actuators as :class:`Actuator` records, one per joint."""
        rows = [getattr(self, f) for f in ACTUATOR_FIELDS]
        return tuple(Actuator(*(float(r[i]) for r in rows)) for i in range(self.n))

    @property
    def armature(self) -> np.ndarray:
        """Rotor inertia reflected to the joint side, N² I_m (n,)."""
        return self.gear_ratio**2 * self.rotor_inertia

    @property
    def frames(self) -> tuple[Frame, ...]:
        """The named frames as :class:`Frame` records."""
        return tuple(
            Frame(nm, int(p), self.frame_placement[k].copy())
            for k, (nm, p) in enumerate(zip(self.frame_names, self.frame_parent, strict=True))
        )

    @cached_property
    def _frame_lookup(self) -> dict:
        """Frame name or plain ``int`` index -> (body index, placement (4, 4) read-only).

        The single-state fast paths' frame resolution, filled on first use (a cached
        property writes the instance ``__dict__``, past the frozen ``__setattr__``).
        Pickling and :meth:`replace` rebuild from :meth:`description`, so a copy gets
        its own. Callers test ``type(frame) is str or type(frame) is int`` first: a
        bool or NumPy integer takes :meth:`frame_index`'s path.
        """
        lookup = {}
        for k, (name, parent) in enumerate(zip(self.frame_names, self.frame_parent, strict=True)):
            lookup[name] = lookup[k] = (int(parent), self.frame_placement[k])
        return lookup

    def frame_index(self, frame) -> int:
        """Index of a frame given by name or index; a clear error otherwise."""
        if isinstance(frame, str):
            try:
                return self.frame_names.index(frame)
            except ValueError:
                raise ValueError(
                    f"model {self.name!r} has no frame {frame!r}; frames are "
                    f"{list(self.frame_names)}"
                ) from None
        if _is_index(frame) and 0 <= frame < len(self.frame_names):
            return int(frame)
        raise ValueError(
            f"frame must be a frame name or an index in 0..{len(self.frame_names) - 1}, "
            f"got {frame!r}"
        )

    def joint_index(self, joint) -> int:
        """Index of a joint given by name or index; a clear error otherwise."""
        if isinstance(joint, str):
            try:
                return self.joint_names.index(joint)
            except ValueError:
                raise ValueError(
                    f"model {self.name!r} has no joint {joint!r}; joints are "
                    f"{list(self.joint_names)}"
                ) from None
        if _is_index(joint) and 0 <= joint < self.n:
            return int(joint)
        raise ValueError(f"joint must be a name or an index in 0..{self.n - 1}, got {joint!r}")

    def description(self) -> dict:
        """The keyword arguments that rebuild this model: ``Model(**m.description())``."""
        return dict(
            name=self.name,
            joint_names=self.joint_names,
            parent=self.parent,
            kind=self.kind,
            axis=self.axis,
            placement=self.placement,
            mass=self.mass,
            com=self.com,
            inertia=self.inertia,
            q_min=self.q_min,
            q_max=self.q_max,
            velocity_limit=self.velocity_limit,
            effort_limit=self.effort_limit,
            actuators=self.actuators,
            frames=self.frames,
            gravity=self.gravity,
            mimic=self.mimic,
            source=self.source,
        )

    def replace(self, **changes) -> Model:
        """A new model with some description fields changed (e.g. ``gravity=...``,
        ``actuators=[...]``); an unknown field is a ``ValueError`` listing the fields."""
        d = self.description()
        unknown = set(changes) - set(d)
        if unknown:
            raise ValueError(f"unknown Model fields {sorted(unknown)}; fields are {sorted(d)}")
        d.update(changes)
        return Model(**d)


def tree_of(model):
    """The open-chain Model of ``model``: itself, or a closed chain's spanning tree.

    Functions that are the same on a closed chain's full state as on its tree (frame
    poses, energies) call this; anything else is returned as it is, for the caller's
    own checks to refuse.
    """
    if type(model) is Model:
        return model
    tree = getattr(model, "tree", None)
    return tree if type(tree) is Model else model


def _is_index(value) -> bool:
    """An int or NumPy integer, but not a bool (True is no frame or joint index)."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def _pack(placement, axis, kind, parent, mass, com, inertia, act):
    """The kernels' view of a model: see ``robodyn._layout``."""
    n = kind.shape[0]
    pk = np.empty((n, L.WIDTH))
    pk[:, L.ROT : L.ROT + 9] = placement[:, :3, :3].reshape(n, 9)
    pk[:, L.POS : L.POS + 3] = placement[:, :3, 3]
    pk[:, L.AXIS : L.AXIS + 3] = axis
    pk[:, L.KIND] = kind
    pk[:, L.PARENT] = parent
    pk[:, L.MASS] = mass
    pk[:, L.COM : L.COM + 3] = com
    pk[:, L.INERTIA : L.INERTIA + 9] = inertia.reshape(n, 9)
    pk[:, L.ACT : L.ACT + len(ACTUATOR_FIELDS)] = act.T
    return pk


def _rebuild(description):
    return Model(**description)


def __getattr__(name: str):
    """``robodyn.model.ModelBuilder``, as before: the builder is its own module, which
    imports this one, so it is resolved on first use (an import at the end of this
    module fails when ``robodyn.builder`` is imported first)."""
    if name == "ModelBuilder":
        from .builder import ModelBuilder

        return ModelBuilder
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
