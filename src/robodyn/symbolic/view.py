"""The symbolic view of a :class:`robodyn.Model`: joint variables and parameters as SymPy.

:func:`symbolic_model` turns a numeric model into a :class:`SymbolicModel` that the
derivations (:func:`~robodyn.symbolic.lagrange`, :func:`~robodyn.symbolic.newton_euler`)
read. Joint variables are the symbols ``q1 … qn``, ``qd1 … qdn``, ``qdd1 … qddn``
(joints numbered from 1, as in the lectures). Every parameter is either its numeric
value in the model or a real SymPy symbol with a readable name:

=================  ==========================================================  ==========
category           names (j: joint / body number from 1)                       unit
=================  ==========================================================  ==========
``"mass"``         ``m{j}``                                                    kg
``"com"``          ``lc{j}`` when the CoM lies on one body axis, else          m
                   ``cx{j}``, ``cy{j}``, ``cz{j}`` (body frame)
``"inertia"``      ``Ixx{j}_c``, ``Ixy{j}_c``, ``Ixz{j}_c``, ``Iyy{j}_c``,           kg·m²
                   ``Iyz{j}_c``, ``Izz{j}_c``: about the CoM (``_c``), body axes;
                   identification's ``XX{j}`` … ``ZZ{j}`` are about the body
                   origin, a different quantity (docs/conventions.md)
``"geometry"``     ``l{k}`` (or ``l{k}x``, ``l{k}y``, ``l{k}z``): the offset of      m
                   the joint carried by body k (0: the base) from body k's
                   origin, in body k's frame; ``l{k}_{j}`` when body k carries
                   several joints
``"gravity"``      ``g`` when gravity lies on one base axis, else ``gx``,            m/s²
                   ``gy``, ``gz``
``"actuators"``    ``Ia{j}`` armature N² I_m, ``Fv{j}`` viscous, ``Fs{j}``          SI
                   Coulomb (``Fsp{j}``/``Fsn{j}`` when the two directions
                   differ), ``K{j}`` spring, ``qr{j}`` its rest position
=================  ==========================================================  ==========

``parameters="numeric"`` keeps every number; ``"symbolic"`` makes every parameter a
symbol; a collection of category and symbol names makes just those symbols. A
parameter that is exactly zero in the model stays a structural zero (it is not a
symbol, so products with it vanish, as SYMORO does for parameters declared zero)
unless ``keep_zeros=True``.

Numbers enter **exactly**: each float becomes the simplest rational within 4e-16 of it
(``0.4318 -> 2159/5000``, ``m l²/12`` of a rod ``-> 1/24``), entries within 1e-12 of
0 or ±1 in a placement rotation or joint axis snap to those values (so DH twists of
±π/2 give exact zeros), and every other rotation and axis is replaced by the nearest
*exactly* orthogonal / unit rational one (a Cayley transform and a stereographic
point with rational parameters, within 1e-15). The derivations are then exact
identities (Lagrange and Newton-Euler agree to the last digit, symbolically), and
their numeric values differ from the model's by rounding only. Placement rotations
stay numeric (they are not parameters).
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from fractions import Fraction

import numpy as np
import sympy as sp

from ..model import PRISMATIC, Model

__all__ = ["CATEGORIES", "SymbolicModel", "symbolic_model"]

CATEGORIES = ("mass", "com", "inertia", "geometry", "gravity", "actuators")

_ZERO = 1e-13  # |x| below this (SI units) is an exact zero in inertial/geometric data
_SNAP = 1e-12  # rotation / axis entries within this of 0 or ±1 snap to them
_ACTUATOR_FIELDS = ("viscous", "coulomb_pos", "coulomb_neg", "stiffness", "rest")


def real_symbol(name: str) -> sp.Symbol:
    """The one way this package makes symbols: real, so that conjugates never appear."""
    return sp.Symbol(name, real=True)


def exact_number(x: float) -> sp.Expr:
    """``x`` as an exact SymPy rational: 0 below 1e-13, else the shortest fraction within
    4e-16 |x| (``1/24``), else the shortest decimal that reads back as x (``2159/5000``)."""
    x = float(x)
    if not np.isfinite(x):
        raise ValueError(f"cannot make an exact number of {x!r}")
    if abs(x) < _ZERO:
        return sp.S.Zero
    f = _fraction(x, 4e-16 * abs(x) / max(1.0, abs(x)))
    if f.denominator > 10**6:
        f = Fraction(repr(x))
    return sp.Rational(f.numerator, f.denominator)


def _fraction(x: float, tol: float = 1e-15) -> Fraction:
    """The shortest rational within ``tol · max(1, |x|)`` of x, trying short ones first.

    (The best approximation with a large denominator bound would fit x's rounding
    noise instead of the short fraction it came from.)
    """
    if abs(x) < 1e-16:
        return Fraction(0)
    for limit in (10**2, 10**4, 10**6, 10**9):
        f = Fraction(x).limit_denominator(limit)
        if abs(float(f) - x) <= tol * max(1.0, abs(x)):
            return f
    return Fraction(x)


def _rat(f: Fraction) -> sp.Rational:
    return sp.Rational(f.numerator, f.denominator)


def _snap(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    for v in (0.0, 1.0, -1.0):
        a[np.abs(a - v) < _SNAP] = v
    return a


def _signed_permutations() -> list[np.ndarray]:
    out = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1, -1), repeat=3):
            p = np.zeros((3, 3))
            p[range(3), perm] = signs
            if np.linalg.det(p) > 0:
                out.append(p)
    return out


_PERMUTATIONS = _signed_permutations()


def exact_rotation(r: np.ndarray) -> sp.Matrix:
    """An exactly orthogonal rational 3×3 matrix within ~1e-15 of the rotation ``r``.

    A signed permutation (after snapping) is returned as is; otherwise
    ``r = P r0`` with the closest signed permutation P, and r0 is rebuilt by the Cayley
    transform ``r0 = I + 2 ([k]× + [k]×²) / (1 + |k|²)`` of a rational k.
    """
    s = _snap(r)
    if np.all(np.isin(s, (0.0, 1.0, -1.0))) and np.allclose(s @ s.T, np.eye(3)):
        return sp.Matrix(3, 3, [sp.Integer(int(v)) for v in s.ravel()])
    p = max(_PERMUTATIONS, key=lambda m: np.trace(m.T @ r))
    r0 = p.T @ r
    # Cayley: K = (r0 - I)(r0 + I)^-1 is skew; k its axial vector (r0 is far from π turns).
    k = (r0 - np.eye(3)) @ np.linalg.inv(r0 + np.eye(3))
    kv = [_rat(_fraction(v)) for v in (k[2, 1], k[0, 2], k[1, 0])]
    kx = sp.Matrix([[0, -kv[2], kv[1]], [kv[2], 0, -kv[0]], [-kv[1], kv[0], 0]])
    rr = sp.eye(3) + 2 * (kx + kx * kx) / (1 + sum(v * v for v in kv))
    return sp.Matrix(p.astype(int).tolist()) * rr


def exact_axis(u: np.ndarray) -> sp.Matrix:
    """An exactly unit rational 3-vector within ~1e-15 of the unit vector ``u``."""
    s = _snap(u)
    if np.count_nonzero(s) == 1:
        return sp.Matrix([sp.Integer(int(np.sign(v))) for v in s])
    sign = 1 if s[2] > -0.5 else -1  # project from the pole farthest from u
    a = _rat(_fraction(s[0] / (1.0 + sign * s[2])))
    b = _rat(_fraction(s[1] / (1.0 + sign * s[2])))
    d = 1 + a * a + b * b
    return sp.Matrix([2 * a / d, 2 * b / d, sign * (1 - a * a - b * b) / d])


@dataclass(frozen=True)
class _Candidate:
    """One parameter a symbol may stand for: name, category, value, where it goes.

    ``slots``: ``(field, index...)`` places in the view the symbol fills, with a sign
    (gravity ``(0, -g, 0)`` is ``-g`` in slot ``("gravity", 1)``).
    """

    name: str
    category: str
    value: float
    slots: tuple[tuple[int, tuple], ...]


def _latex_name(name: str) -> str:
    """``lc1 -> l_{c1}``, ``Izz1_c -> I_{c1,zz}``, ``Fsp2 -> F_{s2}^{+}`` …"""
    for pattern, fmt in (
        (r"^q(\d+)$", r"q_{\1}"),
        (r"^qd(\d+)$", r"\\dot{q}_{\1}"),
        (r"^qdd(\d+)$", r"\\ddot{q}_{\1}"),
        (r"^m(\d+)$", r"m_{\1}"),
        (r"^lc(\d+)$", r"l_{c\1}"),
        (r"^c([xyz])(\d+)$", r"c_{\2\1}"),
        (r"^I([xyz]{2})(\d+)_c$", r"I_{c\2,\1}"),
        (r"^l(\d+)$", r"l_{\1}"),
        (r"^l(\d+)([xyz])$", r"l_{\1\2}"),
        (r"^l(\d+)_(\d+)([xyz]?)$", r"l_{\1,\2\3}"),
        (r"^g([xyz])$", r"g_{\1}"),
        (r"^Ia(\d+)$", r"I_{a\1}"),
        (r"^Fv(\d+)$", r"F_{v\1}"),
        (r"^Fs(\d+)$", r"F_{s\1}"),
        (r"^Fsp(\d+)$", r"F_{s\1}^{+}"),
        (r"^Fsn(\d+)$", r"F_{s\1}^{-}"),
        (r"^K(\d+)$", r"K_{\1}"),
        (r"^qr(\d+)$", r"q_{r\1}"),
    ):
        if re.match(pattern, name):
            return re.sub(pattern, fmt, name)
    return name


@dataclass(frozen=True)
class SymbolicModel:
    """A model whose parameters are exact numbers or SymPy symbols (see the module doc).

    Per joint ``j`` (0-based here; symbol names count from 1): ``kind[j]``
    (``robodyn.REVOLUTE`` / ``PRISMATIC``), ``parent[j]`` (−1: base), ``axis[j]`` (3×1,
    exact unit vector in the joint frame), ``placement_rotation[j]`` (3×3 exact,
    orthogonal) and ``placement_translation[j]`` (3×1): the joint frame in the parent
    body frame at q = 0; ``mass[j]``, ``com[j]`` (3×1, body frame), ``inertia[j]``
    (3×3 about the CoM, body axes); the actuator's ``armature[j]`` (N² I_m),
    ``viscous[j]``, ``coulomb_pos[j]``, ``coulomb_neg[j]``, ``stiffness[j]``,
    ``rest[j]``; ``gravity`` (3×1, base frame). ``values`` maps every parameter symbol
    to the model's float value; ``latex_names`` maps every symbol (joint variables
    included) to its LaTeX form, ``categories`` every parameter symbol to its category;
    ``notes`` say what was changed after the view was built (simplifications).
    """

    model: Model
    q: sp.Matrix
    qd: sp.Matrix
    qdd: sp.Matrix
    kind: tuple[int, ...]
    parent: tuple[int, ...]
    axis: tuple[sp.Matrix, ...]
    placement_rotation: tuple[sp.Matrix, ...]
    placement_translation: tuple[sp.Matrix, ...]
    mass: tuple[sp.Expr, ...]
    com: tuple[sp.Matrix, ...]
    inertia: tuple[sp.Matrix, ...]
    armature: tuple[sp.Expr, ...]
    viscous: tuple[sp.Expr, ...]
    coulomb_pos: tuple[sp.Expr, ...]
    coulomb_neg: tuple[sp.Expr, ...]
    stiffness: tuple[sp.Expr, ...]
    rest: tuple[sp.Expr, ...]
    gravity: sp.Matrix
    values: dict = field(default_factory=dict)
    latex_names: dict = field(default_factory=dict)
    categories: dict = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.kind)

    @property
    def parameters(self) -> tuple[sp.Symbol, ...]:
        """The parameter symbols, in the order of the categories and joints."""
        return tuple(self.values)

    def is_revolute(self, j: int) -> bool:
        """Whether joint j (0-based) is revolute."""
        return self.kind[j] != PRISMATIC

    def motion_rotation(self, j: int, c: sp.Expr, s: sp.Expr) -> sp.Matrix:
        """Rot(axis_j, q_j) given c = cos q_j, s = sin q_j (identity for prismatic joints).

        Rodrigues: ``c I + (1 − c) u uᵀ + s [u]×``; for u = ±e_k only c, ±s, 0, 1 appear.
        """
        if not self.is_revolute(j):
            return sp.eye(3)
        u = self.axis[j]
        ux = sp.Matrix([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
        return c * sp.eye(3) + (1 - c) * (u * u.T) + s * ux

    def joint_pose(self, j: int, c: sp.Expr, s: sp.Expr) -> tuple[sp.Matrix, sp.Matrix]:
        """(R, p): body j's rotation and origin in its parent's frame at the state.

        ``R = R_p Rot(u, q)``, ``p = p_p`` (revolute) or ``p_p + R_p u q`` (prismatic),
        the placement ``[R_p, p_p]`` followed by the joint motion (docs/conventions.md).
        """
        rp, pp = self.placement_rotation[j], self.placement_translation[j]
        if self.is_revolute(j):
            return rp * self.motion_rotation(j, c, s), pp
        return rp, pp + rp * self.axis[j] * self.q[j]

    def coulomb_torque(self, j: int) -> sp.Expr:
        """Coulomb friction of joint j: +F_s+ for q̇ > 0, −F_s− for q̇ < 0, 0 at rest.

        Written ``a sgn(q̇) + b sgn(q̇)²`` with ``a = (F_s+ + F_s−)/2``,
        ``b = (F_s+ − F_s−)/2``: exact at q̇ = 0 too, and polynomial in sgn(q̇).
        """
        fp, fn = self.coulomb_pos[j], self.coulomb_neg[j]
        sgn = sp.sign(self.qd[j])
        if fp == fn:
            return fp * sgn
        return (fp + fn) / 2 * sgn + (fp - fn) / 2 * sgn**2

    def friction_torque(self, j: int) -> sp.Expr:
        """F_v q̇ + Coulomb friction of joint j (joint side, N·m or N)."""
        return self.viscous[j] * self.qd[j] + self.coulomb_torque(j)

    def spring_torque(self, j: int) -> sp.Expr:
        """K (q − q_rest) of joint j."""
        return self.stiffness[j] * (self.q[j] - self.rest[j])

    def actuator_torque(self, j: int) -> sp.Expr:
        """The actuator part of joint j's torque: N² I_m q̈ + friction + spring."""
        return self.armature[j] * self.qdd[j] + self.friction_torque(j) + self.spring_torque(j)

    def substitute(self, **changes) -> SymbolicModel:
        """A copy with some fields replaced (e.g. ``mass=...``), and a note appended.

        ``note=`` (str) records why, e.g. what a simplification dropped.
        """
        note = changes.pop("note", None)
        notes = self.notes + ((note,) if note else ())
        return replace(self, notes=notes, **changes)


def _vector_candidates(add, prefix, vec, category, field_name, index, keep_zeros):
    """Components of a 3-vector: one name ``prefix`` when one component is non-zero."""
    nz = [k for k in range(3) if vec[k] != 0]
    if not keep_zeros and len(nz) == 1:
        k = nz[0]
        sign = 1 if vec[k] > 0 else -1
        add(prefix, category, abs(float(vec[k])), ((sign, (field_name, *index, k)),))
        return
    for k in range(3):
        if keep_zeros or vec[k] != 0:
            add(f"{prefix}{'xyz'[k]}", category, vec[k], ((1, (field_name, *index, k)),))


def _candidates(model: Model, keep_zeros: bool) -> dict[str, _Candidate]:
    """Every parameter a symbol may stand for, keyed by name (in category order)."""
    out = {}

    def add(name, category, value, slots):
        out[name] = _Candidate(name, category, float(value), slots)

    n = model.n
    for j in range(n):
        if keep_zeros or model.mass[j] != 0.0:
            add(f"m{j + 1}", "mass", model.mass[j], ((1, ("mass", j)),))
    for j in range(n):
        c = [float(exact_number(v)) for v in model.com[j]]
        one = np.count_nonzero(c) == 1 and not keep_zeros
        if one and max(c) > 0:
            _vector_candidates(add, f"lc{j + 1}", c, "com", "com", (j,), keep_zeros)
        else:  # a CoM on a negative axis keeps its signed component names
            for k in range(3):
                if keep_zeros or c[k] != 0:
                    add(f"c{'xyz'[k]}{j + 1}", "com", c[k], ((1, ("com", j, k)),))
    for j in range(n):
        for a, b in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)):
            v = float(exact_number(model.inertia[j][a, b]))
            if keep_zeros or v != 0.0:
                name = f"I{'xyz'[a]}{'xyz'[b]}{j + 1}_c"
                add(name, "inertia", v, ((1, ("inertia", j, a, b)), (1, ("inertia", j, b, a))))
    siblings = {}
    for j in range(n):
        siblings.setdefault(int(model.parent[j]) + 1, []).append(j)
    for body, joints in siblings.items():
        for j in joints:
            p = [float(exact_number(v)) for v in model.placement[j][:3, 3]]
            prefix = f"l{body}" if len(joints) == 1 else f"l{body}_{j + 1}"
            _vector_candidates(add, prefix, p, "geometry", "translation", (j,), keep_zeros)
    g = [float(exact_number(v)) for v in model.gravity]
    _vector_candidates(add, "g", g, "gravity", "gravity", (), keep_zeros)
    for j in range(n):
        i = j + 1
        for name, fname, value in (
            (f"Ia{i}", "armature", model.armature[j]),
            (f"Fv{i}", "viscous", model.viscous[j]),
        ):
            if keep_zeros or value != 0.0:
                add(name, "actuators", value, ((1, (fname, j)),))
        fp, fn = model.coulomb_pos[j], model.coulomb_neg[j]
        if fp == fn:
            if keep_zeros or fp != 0.0:
                add(f"Fs{i}", "actuators", fp, ((1, ("coulomb_pos", j)), (1, ("coulomb_neg", j))))
        else:
            add(f"Fsp{i}", "actuators", fp, ((1, ("coulomb_pos", j)),))
            add(f"Fsn{i}", "actuators", fn, ((1, ("coulomb_neg", j)),))
        if keep_zeros or model.stiffness[j] != 0.0:
            add(f"K{i}", "actuators", model.stiffness[j], ((1, ("stiffness", j)),))
            if keep_zeros or model.rest[j] != 0.0:
                add(f"qr{i}", "actuators", model.rest[j], ((1, ("rest", j)),))
    return out


def _chosen(parameters, candidates: dict[str, _Candidate]) -> set[str]:
    if isinstance(parameters, str):
        if parameters == "numeric":
            return set()
        if parameters == "symbolic":
            return set(candidates)
        parameters = [parameters]
    chosen = set()
    for item in parameters:
        if item in CATEGORIES:
            chosen |= {c.name for c in candidates.values() if c.category == item}
        elif item in candidates:
            chosen.add(item)
        else:
            raise ValueError(
                f"unknown parameter {item!r}: expected 'numeric', 'symbolic', or a collection "
                f"of categories {list(CATEGORIES)} and parameter names "
                f"{sorted(candidates)}"
            )
    return chosen


def symbolic_model(
    model: Model,
    *,
    parameters: str | Iterable[str] = "numeric",
    keep_zeros: bool = False,
) -> SymbolicModel:
    """The symbolic view of ``model`` (see the module docstring for names and rules).

    Args:
        model: the robot.
        parameters: ``"numeric"`` (every parameter is its exact number), ``"symbolic"``
            (every non-zero parameter is a symbol), or a collection of categories
            (``"mass"``, ``"com"``, ``"inertia"``, ``"geometry"``, ``"gravity"``,
            ``"actuators"``) and parameter names (``"m1"``, ``"lc2"``, ``"Izz1_c"`` …).
        keep_zeros: make zero parameters symbols too (the general model of this
            structure); by default they are structural zeros.

    Raises ``ValueError`` for an unknown category or name (the message lists them).
    """
    if not isinstance(model, Model):
        raise ValueError(f"model must be a robodyn.Model, got {type(model).__name__}")
    candidates = _candidates(model, keep_zeros)
    chosen = _chosen(parameters, candidates)
    n = model.n

    def vec(a):
        return [exact_number(v) for v in a]

    # Exact numbers everywhere, then each chosen symbol into its slots.
    data = {
        "mass": vec(model.mass),
        "com": [vec(c) for c in model.com],
        "inertia": [[vec(row) for row in m] for m in model.inertia],
        "translation": [vec(p[:3, 3]) for p in model.placement],
        "gravity": vec(model.gravity),
        "armature": vec(model.armature),
        **{f: vec(getattr(model, f)) for f in _ACTUATOR_FIELDS},
    }
    values, latex, categories = {}, {}, {}
    for cand in candidates.values():
        if cand.name not in chosen:
            continue
        sym = real_symbol(cand.name)
        values[sym] = cand.value
        latex[sym] = _latex_name(cand.name)
        categories[sym] = cand.category
        for sign, (fname, *index) in cand.slots:
            target = data[fname]
            for k in index[:-1]:
                target = target[k]
            target[index[-1]] = sign * sym
    q = sp.Matrix([real_symbol(f"q{j + 1}") for j in range(n)])
    qd = sp.Matrix([real_symbol(f"qd{j + 1}") for j in range(n)])
    qdd = sp.Matrix([real_symbol(f"qdd{j + 1}") for j in range(n)])
    latex.update({s: _latex_name(s.name) for s in (*q, *qd, *qdd)})
    return SymbolicModel(
        model=model,
        q=q,
        qd=qd,
        qdd=qdd,
        kind=tuple(int(k) for k in model.kind),
        parent=tuple(int(p) for p in model.parent),
        axis=tuple(exact_axis(model.axis[j]) for j in range(n)),
        placement_rotation=tuple(exact_rotation(model.placement[j][:3, :3]) for j in range(n)),
        placement_translation=tuple(sp.Matrix(p) for p in data["translation"]),
        mass=tuple(data["mass"]),
        com=tuple(sp.Matrix(c) for c in data["com"]),
        inertia=tuple(sp.Matrix(m) for m in data["inertia"]),
        armature=tuple(data["armature"]),
        viscous=tuple(data["viscous"]),
        coulomb_pos=tuple(data["coulomb_pos"]),
        coulomb_neg=tuple(data["coulomb_neg"]),
        stiffness=tuple(data["stiffness"]),
        rest=tuple(data["rest"]),
        gravity=sp.Matrix(data["gravity"]),
        values=values,
        latex_names=latex,
        categories=categories,
    )


def as_view(
    model, parameters: str | Sequence[str] = "numeric", keep_zeros: bool = False
) -> SymbolicModel:
    """``model`` itself if it is a :class:`SymbolicModel`, else its symbolic view."""
    if isinstance(model, SymbolicModel):
        return model
    return symbolic_model(model, parameters=parameters, keep_zeros=keep_zeros)
