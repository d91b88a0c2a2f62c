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
from dataclasses import dataclass, field, fields

import numpy as np

from . import _layout as L
from .errors import ModelError
from .inertia import check_inertia

__all__ = [
    "PRISMATIC",
    "REVOLUTE",
    "Actuator",
    "Frame",
    "Mimic",
    "Model",
    "ModelBuilder",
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


def _float_array(value, shape, where):
    try:
        a = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ModelError(f"{where}: expected numbers of shape {shape}, got {value!r}") from None
    if a.shape != shape:
        raise ModelError(f"{where}: expected shape {shape}, got {a.shape}")
    return a


def _check_transform(t, where):
    t = _float_array(t, (4, 4), where)
    if not np.all(np.isfinite(t)):
        raise ModelError(f"{where}: transform contains non-finite numbers")
    r = t[:3, :3]
    if np.abs(r @ r.T - np.eye(3)).max() > 1e-9 or np.linalg.det(r) < 0:
        raise ModelError(f"{where}: rotation part is not a proper rotation matrix")
    if np.abs(t[3] - [0.0, 0.0, 0.0, 1.0]).max() > 0:
        raise ModelError(f"{where}: last row of a homogeneous transform must be [0, 0, 0, 1]")
    return t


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
        mimic: tuple of :class:`Mimic`.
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
        if len(set(names)) != n:
            dup = sorted({s for s in names if names.count(s) > 1})
            raise ModelError(f"model {name!r}: duplicate joint names {dup}")
        par = np.array(parent, dtype=np.int64).reshape(-1)
        if par.shape != (n,):
            raise ModelError(f"model {name!r}: parent has {par.size} entries, expected {n}")
        for i, p in enumerate(par):
            if not -1 <= p < i:
                raise ModelError(
                    f"joint {names[i]!r}: parent index {p} must be -1 (base) or a joint "
                    f"before it (0..{i - 1}); order joints parents first"
                )
        kinds = np.array(kind, dtype=np.int64).reshape(-1)
        if kinds.shape != (n,) or not np.all(np.isin(kinds, (REVOLUTE, PRISMATIC))):
            raise ModelError(f"model {name!r}: kind must be {n} values of REVOLUTE/PRISMATIC")
        ax = _float_array(axis, (n, 3), f"model {name!r}: axis")
        norms = np.linalg.norm(ax, axis=1)
        for i in range(n):
            if not np.isfinite(norms[i]) or norms[i] < 1e-9:
                raise ModelError(f"joint {names[i]!r}: axis {ax[i]} is not a usable direction")
        # Normalise, but leave unit axes bit for bit as given: a rebuilt model (replace,
        # pickle) must equal its original exactly.
        off = np.abs(norms - 1.0) > 4 * np.finfo(float).eps
        ax[off] = ax[off] / norms[off, None]
        pl = _float_array(placement, (n, 4, 4), f"model {name!r}: placement")
        for i in range(n):
            _check_transform(pl[i], f"joint {names[i]!r} placement")
        ms = _float_array(mass, (n,), f"model {name!r}: mass")
        cm = _float_array(com, (n, 3), f"model {name!r}: com")
        ine = _float_array(inertia, (n, 3, 3), f"model {name!r}: inertia")
        for i in range(n):
            if not np.all(np.isfinite(cm[i])):
                raise ModelError(f"body of joint {names[i]!r}: com must be finite, got {cm[i]}")
            ms[i], ine[i] = check_inertia(
                ms[i], ine[i], f"body of joint {names[i]!r}", inertia_rtol, inertia_atol
            )

        def limits(v, default, what):
            if v is None:
                return np.full(n, default)
            a = _float_array(v, (n,), f"model {name!r}: {what}")
            if np.any(np.isnan(a)):
                raise ModelError(f"model {name!r}: {what} contains NaN")
            return a

        qmin = limits(q_min, -np.inf, "q_min")
        qmax = limits(q_max, np.inf, "q_max")
        for i in range(n):
            if qmin[i] > qmax[i]:
                raise ModelError(
                    f"joint {names[i]!r}: lower limit {qmin[i]} above upper limit {qmax[i]}"
                )
        vlim = limits(velocity_limit, np.inf, "velocity_limit")
        elim = limits(effort_limit, np.inf, "effort_limit")
        acts = tuple(actuators) if actuators is not None else (Actuator(),) * n
        if len(acts) != n:
            raise ModelError(f"model {name!r}: {len(acts)} actuators for {n} joints")
        act = np.zeros((len(ACTUATOR_FIELDS), n))
        for i, a in enumerate(acts):
            neg = a.coulomb_pos if a.coulomb_neg is None else a.coulomb_neg
            row = [neg if f == "coulomb_neg" else getattr(a, f) for f in ACTUATOR_FIELDS]
            if not all(np.isfinite(row)):
                raise ModelError(f"joint {names[i]!r}: actuator parameters must be finite")
            if a.gear_ratio == 0:
                raise ModelError(f"joint {names[i]!r}: gear ratio must be non-zero")
            if min(a.rotor_inertia, a.viscous, a.coulomb_pos, neg, a.stiffness) < 0:
                raise ModelError(
                    f"joint {names[i]!r}: rotor inertia, friction and stiffness must be >= 0"
                )
            act[:, i] = row
        g = _float_array(gravity, (3,), f"model {name!r}: gravity")
        if not np.all(np.isfinite(g)):
            raise ModelError(f"model {name!r}: gravity must be finite, got {g}")

        fnames, fpar, fpl = [], [], []
        for f in frames:
            if f.name in fnames:
                raise ModelError(f"model {name!r}: duplicate frame name {f.name!r}")
            if not -1 <= f.parent < n:
                raise ModelError(f"frame {f.name!r}: parent {f.parent} is not a joint index")
            fnames.append(str(f.name))
            fpar.append(int(f.parent))
            fpl.append(_check_transform(f.placement, f"frame {f.name!r} placement"))
        for m_ in mimic:
            if not (0 <= m_.joint < n and 0 <= m_.mimicked < n) or m_.joint == m_.mimicked:
                raise ModelError(f"model {name!r}: invalid mimic relation {m_}")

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
        if isinstance(frame, (int, np.integer)) and 0 <= frame < len(self.frame_names):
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
        if isinstance(joint, (int, np.integer)) and 0 <= joint < self.n:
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
        """A new model with some description fields changed (e.g. ``gravity=...``)."""
        d = self.description()
        unknown = set(changes) - set(d)
        if unknown:
            raise TypeError(f"unknown Model fields {sorted(unknown)}; fields are {sorted(d)}")
        d.update(changes)
        return Model(**d)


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


@dataclass
class _JointSpec:
    name: str
    parent: int
    kind: int
    axis: np.ndarray
    placement: np.ndarray
    mass: float
    com: np.ndarray
    inertia: np.ndarray
    q_min: float
    q_max: float
    velocity_limit: float
    effort_limit: float
    actuator: Actuator


@dataclass
class ModelBuilder:
    """Build a :class:`Model` joint by joint, parents first.

    >>> import robodyn
    >>> b = robodyn.ModelBuilder("pendulum", gravity=(0, 0, -9.81))
    >>> j = b.add_joint("shoulder", parent=None, kind="revolute", axis=(0, 1, 0),
    ...                 mass=1.0, com=(0, 0, -0.5), body_frame="upper_arm")
    >>> b.add_frame("tool", parent="shoulder", placement=robodyn.spatial.translation(z=-1.0))
    >>> model = b.build()

    Parents are joint names, joint indices, or ``None`` for the base. Frames may be
    attached to a joint or to another frame (name), which is resolved to its joint.
    """

    name: str
    gravity: Sequence[float] = (0.0, 0.0, -9.81)
    source: str = ""
    inertia_rtol: float = 1e-6
    inertia_atol: float = 1e-6
    _joints: list = field(default_factory=list, repr=False)
    _frames: list = field(default_factory=list, repr=False)
    _mimic: list = field(default_factory=list, repr=False)

    def _joint_ref(self, parent, where) -> int:
        if parent is None or (isinstance(parent, (int, np.integer)) and parent == -1):
            return -1
        if isinstance(parent, str):
            for i, j in enumerate(self._joints):
                if j.name == parent:
                    return i
            raise ModelError(f"{where}: parent joint {parent!r} does not exist (yet)")
        if isinstance(parent, (int, np.integer)) and 0 <= parent < len(self._joints):
            return int(parent)
        raise ModelError(f"{where}: parent {parent!r} is not an existing joint")

    def add_joint(
        self,
        name: str,
        parent=None,
        kind: str = "revolute",
        axis=(0.0, 0.0, 1.0),
        placement=None,
        mass: float = 0.0,
        com=(0.0, 0.0, 0.0),
        inertia=None,
        q_min: float = -np.inf,
        q_max: float = np.inf,
        velocity_limit: float = np.inf,
        effort_limit: float = np.inf,
        actuator: Actuator | None = None,
        body_frame: str | None = None,
    ) -> int:
        """Add a joint moving a new body; returns its index.

        ``placement`` (4, 4): the joint frame in the parent body's frame at q = 0.
        ``mass``, ``com`` (3,), ``inertia`` (3, 3) about the CoM: the body, in the joint
        frame. ``body_frame``: also add a frame of that name at the joint frame.
        """
        where = f"joint {name!r}"
        if any(j.name == name for j in self._joints):
            raise ModelError(f"{where}: a joint of that name already exists")
        if kind not in _KINDS:
            raise ModelError(
                f"{where}: unknown joint kind {kind!r}; expected one of {list(_KINDS)}"
            )
        spec = _JointSpec(
            name=name,
            parent=self._joint_ref(parent, where),
            kind=_KINDS[kind],
            axis=_float_array(axis, (3,), f"{where} axis"),
            placement=np.eye(4) if placement is None else _check_transform(placement, where),
            mass=mass,
            com=_float_array(com, (3,), f"{where} com"),
            inertia=np.zeros((3, 3))
            if inertia is None
            else _float_array(inertia, (3, 3), f"{where} inertia"),
            q_min=q_min,
            q_max=q_max,
            velocity_limit=velocity_limit,
            effort_limit=effort_limit,
            actuator=actuator or Actuator(),
        )
        self._joints.append(spec)
        if body_frame is not None:
            self.add_frame(body_frame, parent=len(self._joints) - 1)
        return len(self._joints) - 1

    def add_frame(self, name: str, parent=None, placement=None) -> None:
        """Add a named frame fixed to joint ``parent``'s body (``None``: the base).

        ``parent`` may also name an existing frame: the new frame is then placed
        relative to it and attached to the same body.
        """
        where = f"frame {name!r}"
        t = np.eye(4) if placement is None else _check_transform(placement, where)
        if isinstance(parent, str) and not any(j.name == parent for j in self._joints):
            for f in self._frames:
                if f.name == parent:
                    self._frames.append(Frame(name, f.parent, f.placement @ t))
                    return
            raise ModelError(f"{where}: parent {parent!r} is neither a joint nor a frame")
        self._frames.append(Frame(name, self._joint_ref(parent, where), t))

    def add_mimic(self, joint, mimicked, multiplier: float = 1.0, offset: float = 0.0) -> None:
        """Record that ``joint`` mimics ``mimicked`` (kept, not enforced)."""
        self._mimic.append(
            Mimic(
                self._joint_ref(joint, "mimic"),
                self._joint_ref(mimicked, "mimic"),
                float(multiplier),
                float(offset),
            )
        )

    def build(self) -> Model:
        """Validate and freeze the description into a :class:`Model`."""
        j = self._joints
        return Model(
            name=self.name,
            joint_names=[s.name for s in j],
            parent=[s.parent for s in j],
            kind=[s.kind for s in j],
            axis=np.array([s.axis for s in j]).reshape(-1, 3),
            placement=np.array([s.placement for s in j]).reshape(-1, 4, 4),
            mass=[s.mass for s in j],
            com=np.array([s.com for s in j]).reshape(-1, 3),
            inertia=np.array([s.inertia for s in j]).reshape(-1, 3, 3),
            q_min=[s.q_min for s in j],
            q_max=[s.q_max for s in j],
            velocity_limit=[s.velocity_limit for s in j],
            effort_limit=[s.effort_limit for s in j],
            actuators=[s.actuator for s in j],
            frames=self._frames,
            gravity=self.gravity,
            mimic=self._mimic,
            source=self.source,
            inertia_rtol=self.inertia_rtol,
            inertia_atol=self.inertia_atol,
        )
