"""Look-up tables of the mass matrix B(q) and the gravity torque G(q).

The lectures' implementation slide (seeds/001): "no need for real-time calculation of
the matrices (look-up table in memory)"; the number of calculations becomes that of an
interpolation, and "the size of the look-up table depends on the number of discrete
positions: a balance between the size of memory and calculations".

:func:`lookup_table` finds numerically which joints each entry of B and G depends on
(the PUMA 560's B does not depend on q1 — nor on q6, whose body is symmetric about its
axis), groups the entries by that set of joints, tabulates each group on a regular grid
over its joints only, and interpolates (multilinear, or Catmull-Rom cubic, per
dimension). The resulting :class:`LookupTable` is a dynamics provider
(:mod:`robodyn.control`) usable wherever a model's dynamics is, and reports its memory
size (:attr:`LookupTable.memory_bytes`) and its error against the exact model
(:meth:`LookupTable.max_error`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .._progress import reporter
from .._validate import positive_float
from ..dynamics import gravity_torque, mass_matrix
from ..dynamics.friction import passive_torque
from ..model import Model
from ._lookup_kernels import interpolate, pack_groups
from .providers import _joint_springs
from .simplification import DynamicsError, dynamics_error, joint_ranges

__all__ = ["LookupTable", "TableGroup", "lookup_table"]

METHODS = ("linear", "cubic")
_CHUNK = 32768  # states per batched evaluation while building


# --------------------------------------------------------------------------- tables


@dataclass(frozen=True)
class TableGroup:
    """One tabulated group: the entries of ``quantity`` (``"mass_matrix"`` entries as
    ``(i, j)`` with i <= j, ``"gravity_torque"`` entries as ``(i,)``) that depend on
    exactly the joints ``joints``, on a grid of ``points`` per joint (``()``: constants);
    ``memory_bytes`` its stored values."""

    quantity: str
    joints: tuple
    points: tuple
    entries: tuple
    memory_bytes: int


class _Table:
    """Tabulated components f_c(q) of one quantity (B's upper triangle or G)."""

    def __init__(self, groups, lo, step, periodic, m):
        self.ints, self.reals, self.values = pack_groups(groups, lo, step, periodic)
        self.m = m

    def __call__(self, q, cubic, with_grad):
        count, n = q.shape
        out = np.empty((count, self.m))
        grad = np.empty((count, self.m, n) if with_grad else (1, 1, 1))
        interpolate(q, self.ints, self.reals, self.values, cubic, with_grad, out, grad)
        return out, grad


def _grid_counts(model, grid, minimum):
    n = model.n
    if isinstance(grid, (int, np.integer)) and not isinstance(grid, bool):
        counts = [int(grid)] * n
    elif isinstance(grid, Mapping):
        counts = [None] * n
        for joint, g in grid.items():
            counts[model.joint_index(joint)] = g
    elif isinstance(grid, Sequence) and not isinstance(grid, str) and len(grid) == n:
        counts = list(grid)
    else:
        raise ValueError(
            f"grid must be a number of points per joint, a sequence of {n} of them or a "
            f"mapping {{joint: points}}, got {grid!r}"
        )
    for j, g in enumerate(counts):
        if g is None:
            continue
        if not isinstance(g, (int, np.integer)) or isinstance(g, bool) or g < minimum:
            raise ValueError(
                f"grid for joint {model.joint_names[j]!r} must be an integer >= {minimum}, "
                f"got {g!r}"
            )
        counts[j] = int(g)
    return counts


def _dependencies(fn, lo, hi, samples, tol, rng):
    """(m, n) bool: which joints each component of fn(q) (N, m) depends on, and the
    components' values at one state."""
    n = lo.shape[0]
    q = rng.uniform(lo, hi, size=(samples, n))
    f0 = fn(q)
    scale = max(float(np.max(np.abs(f0))), 1e-300)
    dep = np.zeros((f0.shape[1], n), dtype=bool)
    for j in range(n):
        for _ in range(2):
            q2 = q.copy()
            q2[:, j] = rng.uniform(lo[j], hi[j], size=samples)
            dep[:, j] |= np.max(np.abs(fn(q2) - f0), axis=0) > tol * scale
    return dep, f0[0]


def _table_states(dep, counts) -> int:
    """States a table of the dependencies ``dep`` (m, n) evaluates: one grid per group."""
    sets = {tuple(np.flatnonzero(row)) for row in dep}
    return sum(math.prod(counts[j] or 0 for j in joints) for joints in sets if joints)


class _Ticks:
    """``progress(done, total)`` over the states tabulated, ``total`` known up front."""

    def __init__(self, progress, total: int):
        self.progress, self.total, self.done = progress, total, 0
        if progress is not None:
            progress(0, total)

    def __call__(self, states: int) -> None:
        self.done += states
        if self.progress is not None:
            self.progress(min(self.done, self.total), self.total)

    def finish(self) -> None:
        """End at ``total`` (already there unless the count was off)."""
        if self.progress is not None and self.done != self.total:
            self.progress(self.total, self.total)


def _tabulate(
    fn, dep, const, counts, lo, step, periodic, names, quantity, entry_names, unranged, tick
):
    groups = {}
    for c in range(dep.shape[0]):
        groups.setdefault(tuple(int(j) for j in np.flatnonzero(dep[c])), []).append(c)
    built = []
    info = []
    base = np.where(np.isfinite(lo), lo, 0.0)
    for joints, comps in sorted(groups.items(), key=lambda kv: (len(kv[0]), kv[0])):
        if not joints:
            vals = np.asarray(const[comps], dtype=np.float64)
            built.append(((), (), comps, vals))
            info.append(
                TableGroup(quantity, (), (), tuple(entry_names[c] for c in comps), 8 * len(comps))
            )
            continue
        points = []
        for j in joints:
            if j in unranged:
                raise ValueError(
                    f"{quantity} depends on joint {names[j]!r}, prismatic without limits: "
                    "give ranges={joint: (lo, hi)}"
                )
            if counts[j] is None:
                raise ValueError(
                    f"{quantity} depends on joint {names[j]!r}: grid must give it a number "
                    "of points"
                )
            points.append(counts[j])
        axes = [lo[j] + step[j] * np.arange(counts[j]) for j in joints]
        total = math.prod(points)
        vals = np.empty((total, len(comps)))
        mesh = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(total, len(joints))
        for start in range(0, total, _CHUNK):
            stop = min(start + _CHUNK, total)
            q = np.tile(base, (stop - start, 1))
            q[:, list(joints)] = mesh[start:stop]
            vals[start:stop] = fn(q)[:, comps]
            tick(stop - start)
        built.append((joints, tuple(points), comps, vals))
        info.append(
            TableGroup(
                quantity,
                tuple(names[j] for j in joints),
                tuple(points),
                tuple(entry_names[c] for c in comps),
                8 * vals.size,
            )
        )
    return _Table(built, lo, step, periodic, dep.shape[0]), tuple(info)


class LookupTable:
    """Tabulated B(q) and G(q) of a model: a dynamics provider (see :mod:`robodyn.control`).

    Built by :func:`lookup_table`. Each entry of B (upper triangle) and of G is
    interpolated over the joints it depends on only; the Coriolis and centrifugal
    vector is derived from the interpolated B by the lectures' formula
    ``c_i = Σ_jk (∂b_ij/∂q_k − ½ ∂b_jk/∂q_i) q̇_j q̇_k`` with the interpolant's analytic
    derivatives (``coriolis=True``), or neglected (``False``). Friction and springs
    (``actuators=True``) are joint-local and computed exactly from the model's actuators:
    the table holds G(q) alone (``gravity_torque``), the springs K (q − q_rest) are
    ``spring_torque`` (analytic, exact, never tabulated).

    Attributes:
        model: the exact model it was built from; ``n``; ``method`` (``"linear"``,
            ``"cubic"``); ``actuators``; ``coriolis``.
        ranges: (n, 2) the interval of each joint the grids span (rad, m); ``periodic``
            (n,) joints tabulated over one turn ``[−π, π)`` and wrapped; queries outside
            a non-periodic range are clamped to it (constant extrapolation).
        mass_matrix_joints, gravity_joints: the joints (indices) B and G depend on.
        groups: the :class:`TableGroup` records.
        memory_bytes: bytes of stored values (float64), all groups together.
    """

    def __init__(
        self,
        model,
        method,
        actuators,
        coriolis,
        lo,
        hi,
        periodic,
        counts,
        tol,
        seed,
        unranged,
        v_eps,
        progress=None,
    ):
        self.model = model
        self.v_eps = v_eps
        self.n = model.n
        self.method = method
        self.actuators = bool(actuators)
        self.coriolis = bool(coriolis)
        self.periodic = periodic.copy()
        self.ranges = np.stack([lo, hi], axis=1)
        n = model.n
        step = np.empty(n)
        for j in range(n):
            g = counts[j] if counts[j] is not None else 2
            step[j] = (hi[j] - lo[j]) / (g if periodic[j] else g - 1)
        iu = np.triu_indices(n)
        self._iu = iu
        act = self.actuators

        def b_fn(q):
            return mass_matrix(model, q, actuators=act)[:, iu[0], iu[1]]

        def g_fn(q):
            return gravity_torque(model, q)

        rng = np.random.default_rng(seed)
        names = model.joint_names
        dep_b, const_b = _dependencies(b_fn, lo, hi, 16, tol, rng)
        dep_g, const_g = _dependencies(g_fn, lo, hi, 16, tol, rng)
        b_names = tuple((int(i), int(j)) for i, j in zip(*iu, strict=True))
        g_names = tuple((i,) for i in range(n))
        tick = _Ticks(progress, _table_states(dep_b, counts) + _table_states(dep_g, counts))
        self._b, info_b = _tabulate(
            b_fn,
            dep_b,
            const_b,
            counts,
            lo,
            step,
            periodic,
            names,
            "mass_matrix",
            b_names,
            unranged,
            tick,
        )
        self._g, info_g = _tabulate(
            g_fn,
            dep_g,
            const_g,
            counts,
            lo,
            step,
            periodic,
            names,
            "gravity_torque",
            g_names,
            unranged,
            tick,
        )
        tick.finish()
        self.groups = info_b + info_g
        self.mass_matrix_joints = tuple(int(j) for j in np.flatnonzero(dep_b.any(axis=0)))
        self.gravity_joints = tuple(int(j) for j in np.flatnonzero(dep_g.any(axis=0)))
        self.memory_bytes = int(sum(g.memory_bytes for g in self.groups))
        self._cubic = method == "cubic"

    def __repr__(self):
        return (
            f"<LookupTable of {self.model.name!r}: {self.method}, "
            f"B over joints {list(self.mass_matrix_joints)}, G over "
            f"{list(self.gravity_joints)}, {self.memory_bytes / 1024:.1f} KiB>"
        )

    def _flat(self, q, name="q"):
        a = np.asarray(q, dtype=np.float64)
        if a.ndim == 0 or a.shape[-1] != self.n:
            raise ValueError(
                f"{name} must have shape ({self.n},) or (..., {self.n}), got {a.shape}"
            )
        if not np.isfinite(a).all():
            raise ValueError(f"{name} contains non-finite values (NaN or inf)")
        return np.ascontiguousarray(a.reshape(-1, self.n)), a.shape[:-1]

    def _full(self, upper):
        n = self.n
        b = np.empty((upper.shape[0], n, n))
        i, j = self._iu
        b[:, i, j] = upper
        b[:, j, i] = upper
        return b

    def mass_matrix(self, q) -> np.ndarray:
        """Interpolated B(q) ``(..., n, n)`` (symmetric; with the armature if
        ``actuators``)."""
        qs, lead = self._flat(q)
        upper, _ = self._b(qs, self._cubic, False)
        return self._full(upper).reshape((*lead, self.n, self.n))

    def _gravity(self, qs):
        g, _ = self._g(qs, self._cubic, False)
        return g

    def gravity_torque(self, q) -> np.ndarray:
        """Interpolated G(q) ``(..., n)``, gravity alone (no springs)."""
        qs, lead = self._flat(q)
        return self._gravity(qs).reshape((*lead, self.n))

    def spring_torque(self, q) -> np.ndarray:
        """The model's joint springs K (q − q_rest) ``(..., n)``, exact (zeros without
        ``actuators``)."""
        qs, lead = self._flat(q)
        return _joint_springs(self.model, qs, self.actuators).reshape((*lead, self.n))

    def _velocity_terms(self, qs, qds):
        if not self.coriolis:
            return np.zeros_like(qs), None
        upper, dup = self._b(qs, self._cubic, True)
        b = self._full(upper)
        n = self.n
        i, j = self._iu
        db = np.empty((qs.shape[0], n, n, n))  # db[s, i, j, k] = ∂b_ij / ∂q_k
        db[:, i, j, :] = dup
        db[:, j, i, :] = dup
        t1 = np.einsum("sijk,sj,sk->si", db, qds, qds)
        t2 = np.einsum("sjki,sj,sk->si", db, qds, qds)
        return t1 - 0.5 * t2, b

    def nonlinear_effects(self, q, qd) -> np.ndarray:
        """``c(q, q̇) + G(q)`` (+ friction and springs) ``(..., n)``, from the tables."""
        qs, lead = self._flat(q)
        qds, lead2 = self._flat(qd, "qd")
        if lead2 != lead:
            raise ValueError(f"qd has leading shape {lead2} but q has {lead}")
        c, _ = self._velocity_terms(qs, qds)
        out = c + self._gravity(qs)
        if self.actuators:
            out = out + passive_torque(self.model, qs, qds, v_eps=self.v_eps)
        return out.reshape((*lead, self.n))

    def inverse_dynamics(self, q, qd, qdd) -> np.ndarray:
        """``B(q) q̈ + c(q, q̇) + G(q)`` (+ friction and springs) ``(..., n)``."""
        qs, lead = self._flat(q)
        qds, lead2 = self._flat(qd, "qd")
        qdds, lead3 = self._flat(qdd, "qdd")
        if not lead == lead2 == lead3:
            raise ValueError(f"q, qd, qdd have leading shapes {lead}, {lead2}, {lead3}")
        c, b = self._velocity_terms(qs, qds)
        if b is None:
            upper, _ = self._b(qs, self._cubic, False)
            b = self._full(upper)
        out = np.einsum("sij,sj->si", b, qdds) + c + self._gravity(qs)
        if self.actuators:
            out = out + passive_torque(self.model, qs, qds, v_eps=self.v_eps)
        return out.reshape((*lead, self.n))

    def max_error(self, *, count: int = 1000, seed: int = 0, speed: float = 1.0) -> DynamicsError:
        """The table's largest errors against its exact model on ``count`` random states.

        States uniform over the table's ranges (every joint, tabulated or not), joint
        speeds in ``±speed`` for the velocity terms: ``dynamics_error(self.model, self,
        ...)`` (:func:`robodyn.simulation.simplification.dynamics_error`).
        """
        ranges = {j: (self.ranges[j, 0], self.ranges[j, 1]) for j in range(self.n)}
        return dynamics_error(
            self.model,
            self,
            count=count,
            seed=seed,
            ranges=ranges,
            actuators=self.actuators,
            speed=speed,
        )


def lookup_table(
    model: Model,
    grid,
    *,
    method: str = "cubic",
    ranges=None,
    actuators: bool = True,
    coriolis: bool = True,
    tol: float = 1e-10,
    seed: int = 0,
    v_eps: float | None = None,
    progress=False,
) -> LookupTable:
    """Tabulate B(q) and G(q) of ``model`` over the joints they depend on.

    Method: on 16 random states per test, each joint is redrawn twice; an entry of B
    (with the armature if ``actuators``) or of G (gravity only) depends on the joint if it
    changes by more than ``tol`` times the largest magnitude of that quantity. Entries
    with the same set of joints form one group, tabulated on the regular grid of those
    joints (entries on no joint are stored once, as constants); the other joints are
    irrelevant to them and are set to their range's lower end while tabulating.

    Args:
        model: the exact robot model.
        grid: points per tabulated joint: one integer for all, a sequence of ``n`` or a
            mapping ``{joint: points}`` (then every joint an entry depends on needs one).
            ``>= 2`` for linear, ``>= 3`` for cubic. A range ``[lo, hi]`` gets ``points``
            nodes including both ends; a periodic one ``points`` nodes a period apart
            (``2π / points``).
        method: ``"linear"`` (multilinear, C0, error O(h²)) or ``"cubic"`` (Catmull-Rom
            per axis, C1, error O(h³); Keys 1981, doi:10.1109/TASSP.1981.1163711).
        ranges: ``{joint: (lo, hi)}`` overriding the joint limits (see
            :func:`robodyn.simulation.simplification.joint_ranges`: unlimited revolute
            joints are periodic over ``[−π, π)``; an unlimited prismatic joint that must
            be tabulated needs a range here).
        actuators: include the armature in B and the actuators' friction and springs in
            the provider's torques.
        coriolis: derive C(q, q̇) q̇ from the table of B (see :class:`LookupTable`).
        tol, seed: the dependency test's relative threshold and random seed.
        v_eps: the Coulomb friction law of the provider's torques: ``None`` the exact
            ``sign``, a velocity the ``tanh(q̇ / v_eps)`` of
            :func:`robodyn.dynamics.friction.coulomb_torque` (to match a simulation's plant).
        progress: ``False`` (silent), ``True`` (a tqdm bar on stderr, on a terminal
            only) or a ``callback(done, total)`` over the grid states tabulated
            (:func:`robodyn._progress.reporter`).

    Returns:
        A :class:`LookupTable` (``memory_bytes``, ``max_error()``, ``groups``).
    """
    if not isinstance(model, Model):
        raise ValueError(f"model must be a robodyn.Model, got {type(model).__name__}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {list(METHODS)}, got {method!r}")
    if not positive_float(tol, "tol") < 1:
        raise ValueError(f"tol must be in (0, 1), got {tol!r}")
    counts = _grid_counts(model, grid, 3 if method == "cubic" else 2)
    lo, hi, periodic = joint_ranges(model, ranges=ranges)
    given = set() if ranges is None else {model.joint_index(j) for j in ranges}
    unranged = {
        j
        for j in range(model.n)
        if model.kind[j] != 0
        and not (np.isfinite(model.q_min[j]) and np.isfinite(model.q_max[j]))
        and j not in given
    }
    v_eps = None if v_eps is None else positive_float(v_eps, "v_eps")
    progress = reporter(progress, "look-up table")
    table = LookupTable(
        model,
        method,
        actuators,
        coriolis,
        lo,
        hi,
        periodic,
        counts,
        tol,
        seed,
        unranged,
        v_eps,
        progress=progress,
    )
    return table
