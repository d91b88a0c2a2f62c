"""Simplified dynamic models, and the error each one makes.

The lectures' implementation slide (seeds/001): the dynamic model may be simplified —
omit small masses and inertias, omit friction, ``sin θ ≈ θ`` and ``cos θ ≈ 1`` for
small θ — and the error this introduces must be compensated by an on-line regulator.
Here, numerically (the symbolic counterparts are :func:`robodyn.symbolic.simplify` and
:func:`robodyn.symbolic.compare`):

- :func:`simplified` returns a new :class:`robodyn.Model` (via ``Model.replace``) with
  small bodies, small inertias, friction, rotor inertia or springs dropped; it is a
  Model, so every algorithm and every controller takes it. Its options are those of
  :func:`robodyn.symbolic.simplify`, with the same names and meanings;
- :func:`small_angle` returns a :class:`SmallAngleModel`, the dynamic model linearised
  about a reference configuration, as a dynamics provider (:mod:`robodyn.control`);
- :func:`dynamics_error` measures any of them (or a look-up table, or any provider)
  against the exact model on random states: "simplified models are separate, named, and
  always come with a measured error" (docs: DESIGN.md). Exact model first, as in
  :func:`robodyn.symbolic.compare`; :meth:`robodyn.LookupTable.max_error` calls it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np

from .._validate import positive_float, positive_int, threshold
from ..dynamics import gravity_torque, mass_matrix, potential_energy
from ..dynamics.friction import passive_torque
from ..model import PRISMATIC, REVOLUTE, Model
from .providers import ModelDynamics, _joint_springs, as_dynamics

__all__ = [
    "DynamicsError",
    "SmallAngleModel",
    "dynamics_error",
    "joint_ranges",
    "simplified",
    "small_angle",
]


def simplified(
    model: Model,
    *,
    small_angle: bool = False,
    drop_bodies_below: float | None = None,
    drop_inertia_below: float | None = None,
    drop_friction: bool = False,
    drop_rotor_inertia: bool = False,
    drop_stiffness: bool = False,
) -> Model:
    """A copy of ``model`` with the lectures' simplifications applied.

    The options are :func:`robodyn.symbolic.simplify`'s, with the same names.

    Args:
        model: the exact model.
        small_angle: must be False here: a Model has no sin q to replace. The numeric
            small-angle model is :func:`small_angle` (a dynamics provider, not a Model);
            ``True`` raises ``ValueError`` saying so.
        drop_bodies_below: bodies lighter than this (kg) lose their mass and inertia
            (mass 0, CoM at the joint origin, inertia 0); ``None`` keeps them all.
        drop_inertia_below: bodies whose largest principal moment about the CoM is below
            this (kg·m²) keep their mass as a point mass at the CoM (inertia 0).
        drop_friction: set viscous and Coulomb friction to zero.
        drop_rotor_inertia: set the motors' rotor inertia to zero (the armature N² I_m
            leaves B(q)); the gear ratios stay.
        drop_stiffness: remove the joint springs.

    Returns:
        A new :class:`robodyn.Model` (its name says what was dropped). A model whose last
        bodies and rotor inertias are all dropped can have a singular B(q): it may
        still serve a computed-torque controller, which never inverts B, but not the
        direct dynamic model.
    """
    if not isinstance(model, Model):
        raise ValueError(f"model must be a robodyn.Model, got {type(model).__name__}")
    flags = {
        "small_angle": small_angle,
        "drop_friction": drop_friction,
        "drop_rotor_inertia": drop_rotor_inertia,
        "drop_stiffness": drop_stiffness,
    }
    for name, flag in flags.items():
        if not isinstance(flag, (bool, np.bool_)):
            raise ValueError(f"{name} must be True or False, got {flag!r}")
    if small_angle:
        raise ValueError(
            "small_angle=True does not apply to a numeric Model (it has no sin q to "
            "replace); use robodyn.small_angle(model, q_ref), the linearised provider, or "
            "robodyn.symbolic.simplify(result, small_angle=True)"
        )
    changes, dropped = _drop_bodies(model, drop_bodies_below, drop_inertia_below)
    if drop_friction or drop_rotor_inertia or drop_stiffness:
        changes["actuators"] = [
            _stripped(a, drop_friction, drop_rotor_inertia, drop_stiffness)
            for a in model.actuators
        ]
        dropped += [
            s
            for f, s in (
                (drop_friction, "friction"),
                (drop_rotor_inertia, "rotor inertia"),
                (drop_stiffness, "springs"),
            )
            if f
        ]
    if not dropped:
        return model.replace()
    return model.replace(name=f"{model.name} (without {'; '.join(dropped)})", **changes)


def _drop_bodies(model: Model, mass_below, inertia_below) -> tuple[dict, list]:
    """Model.replace changes and notes for the body options (light bodies, small inertias)."""
    mass_limit = threshold(mass_below, "drop_bodies_below", "mass (kg)")
    inertia_limit = threshold(inertia_below, "drop_inertia_below", "inertia (kg·m²)")
    changes, dropped = {}, []
    mass, com, inertia = model.mass, model.com, model.inertia
    if mass_limit is not None:
        light = mass < mass_limit
        if light.any():
            mass = np.where(light, 0.0, mass)
            com = np.where(light[:, None], 0.0, com)
            inertia = np.where(light[:, None, None], 0.0, inertia)
            changes.update(mass=mass, com=com, inertia=inertia)
            names = [model.joint_names[j] for j in np.flatnonzero(light)]
            dropped.append(f"bodies < {mass_limit:g} kg ({', '.join(names)})")
    if inertia_limit is not None:
        held = np.abs(inertia).max(axis=(1, 2)) > 0  # not already dropped with its mass
        small = held & (np.linalg.eigvalsh(inertia).max(axis=1) < inertia_limit)
        if small.any():
            changes["inertia"] = np.where(small[:, None, None], 0.0, inertia)
            names = [model.joint_names[j] for j in np.flatnonzero(small)]
            dropped.append(f"inertias < {inertia_limit:g} kg m² ({', '.join(names)})")
    return changes, dropped


def _stripped(actuator, friction: bool, rotor_inertia: bool, stiffness: bool):
    """``actuator`` with the chosen terms set to zero (``dataclasses.replace``)."""
    zero = {}
    if friction:
        zero.update(viscous=0.0, coulomb_pos=0.0, coulomb_neg=0.0)
    if rotor_inertia:
        zero["rotor_inertia"] = 0.0
    if stiffness:
        zero["stiffness"] = 0.0
    return replace(actuator, **zero)


class SmallAngleModel:
    """The dynamic model linearised about ``(q_ref, q̇ = 0)``: a dynamics provider.

    What the lectures' ``sin θ ≈ θ``, ``cos θ ≈ 1`` gives for small motions about the
    reference, to first order in ``δq = q − q_ref`` and ``q̇``, done numerically:

    - ``B(q) ≈ B(q_ref)`` (constant: ``B_ref``, with the armature if ``actuators``);
    - ``C(q, q̇) q̇ ≈ 0`` (second order in q̇);
    - ``G(q) ≈ G(q_ref) + K_G δq``, ``K_G = ∂G/∂q(q_ref)`` by central differences
      (step 1e-6; symmetric, the Hessian of the potential energy);
    - the actuators' friction and springs, which are already linear or joint-local, are
      kept exactly (``actuators=True``; Coulomb friction with the law ``v_eps`` says, as
      :func:`robodyn.dynamics.friction.coulomb_torque`). ``gravity_torque`` is the
      linearised G alone; the springs K (q − q_rest) are ``spring_torque``.

    For the 1-DOF arm about ``q_ref = 0`` this is exactly ``J θ̈ + m g l θ = Γ``. The
    potential energy ``U(q_ref) + G_refᵀ δq + ½ δqᵀ K_G δq`` makes the linear model
    conservative, so it can be simulated with an energy check.

    Attributes: ``model``, ``q_ref`` (n,), ``mass_matrix_ref`` (n, n), ``gravity_ref``
    (n,), ``gravity_stiffness`` K_G (n, n), ``actuators``, ``v_eps``.
    """

    def __init__(
        self,
        model: Model,
        q_ref=None,
        actuators: bool = True,
        step: float = 1e-6,
        v_eps: float | None = None,
    ):
        if not isinstance(model, Model):
            raise ValueError(f"model must be a robodyn.Model, got {type(model).__name__}")
        n = model.n
        q0 = np.zeros(n) if q_ref is None else np.array(q_ref, dtype=np.float64)
        if q0.shape != (n,) or not np.isfinite(q0).all():
            raise ValueError(f"q_ref must be a finite array of shape ({n},), got {q_ref!r}")
        step = positive_float(step, "step")
        if v_eps is not None and not (np.isfinite(v_eps) and v_eps > 0):
            raise ValueError(f"v_eps must be None or a positive velocity, got {v_eps!r}")
        self.v_eps = v_eps
        self.model = model
        self.n = n
        self.q_ref = q0
        self.actuators = bool(actuators)
        self.mass_matrix_ref = mass_matrix(model, q0, actuators=self.actuators)
        self.gravity_ref = gravity_torque(model, q0)
        plus = q0 + step * np.eye(n)
        minus = q0 - step * np.eye(n)
        k = (gravity_torque(model, plus) - gravity_torque(model, minus)).T
        self.gravity_stiffness = 0.5 * (k + k.T) / (2 * step)
        self.potential_ref = float(potential_energy(model, q0, actuators=False))

    def __repr__(self):
        return f"SmallAngleModel({self.model.name!r}, q_ref={self.q_ref.tolist()})"

    def _q(self, q, name="q"):
        a = np.asarray(q, dtype=np.float64)
        if a.shape[-1:] != (self.n,):
            raise ValueError(f"{name} must have shape (..., {self.n}), got {a.shape}")
        return a

    def gravity_torque(self, q) -> np.ndarray:
        """The linearised G: ``G_ref + K_G (q − q_ref)``, gravity alone, ``(..., n)``."""
        q = self._q(q)
        return self.gravity_ref + (q - self.q_ref) @ self.gravity_stiffness.T

    def spring_torque(self, q) -> np.ndarray:
        """The joint springs K (q − q_rest), exact, ``(..., n)`` (zeros without
        ``actuators``)."""
        return _joint_springs(self.model, self._q(q), self.actuators)

    def nonlinear_effects(self, q, qd) -> np.ndarray:
        """The linearised ``n(q, q̇)``: gravity (+ friction and springs), ``(..., n)``."""
        q = self._q(q)
        qd = self._q(qd, "qd")
        g = self.gravity_torque(q)
        if self.actuators:
            g = g + passive_torque(self.model, q, qd, v_eps=self.v_eps)
        return g

    def mass_matrix(self, q) -> np.ndarray:
        """``B(q_ref)`` broadcast to ``(..., n, n)``."""
        q = self._q(q)
        return np.broadcast_to(self.mass_matrix_ref, (*q.shape[:-1], self.n, self.n)).copy()

    def inverse_dynamics(self, q, qd, qdd) -> np.ndarray:
        """``B_ref q̈ + n(q, q̇)``, ``(..., n)``."""
        qdd = self._q(qdd, "qdd")
        return qdd @ self.mass_matrix_ref.T + self.nonlinear_effects(q, qd)

    def potential_energy(self, q) -> np.ndarray:
        """``U_ref + G_refᵀ δq + ½ δqᵀ K_G δq`` (+ springs), ``(...)`` J."""
        dq = self._q(q) - self.q_ref
        u = self.potential_ref + dq @ self.gravity_ref
        u = u + 0.5 * np.einsum("...i,ij,...j->...", dq, self.gravity_stiffness, dq)
        if self.actuators:
            d = self._q(q) - self.model.rest
            u = u + 0.5 * np.sum(self.model.stiffness * d * d, axis=-1)
        return u


def small_angle(
    model: Model, q_ref=None, *, actuators: bool = True, v_eps: float | None = None
) -> SmallAngleModel:
    """The small-angle (linearised) model about ``q_ref`` (default ``q = 0``).

    See :class:`SmallAngleModel` for exactly what it is; ``v_eps`` its Coulomb law
    (``None``: exact ``sign``).
    """
    return SmallAngleModel(model, q_ref, actuators, v_eps=v_eps)


# --------------------------------------------------------------------------- errors


def joint_ranges(model: Model, *, ranges=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per joint the interval ``(lo (n,), hi (n,))`` states are drawn from, and ``periodic``.

    Default: the joint limits where both are finite and span less than one turn; a
    revolute joint with an infinite limit or a span of 2π or more is periodic over
    ``[−π, π)``; an unlimited prismatic joint gets ``[−1, 1]`` m (``periodic`` False).
    ``ranges`` (``{joint name or index: (lo, hi)}``) overrides joints; a revolute range
    of 2π or more is periodic.
    """
    n = model.n
    lo = np.where(np.isfinite(model.q_min), model.q_min, -np.inf).astype(np.float64)
    hi = np.where(np.isfinite(model.q_max), model.q_max, np.inf).astype(np.float64)
    if ranges is not None:
        if not isinstance(ranges, Mapping):
            raise ValueError("ranges must be a mapping {joint: (lo, hi)} or None")
        for joint, r in ranges.items():
            j = model.joint_index(joint)
            try:
                a, b = (float(x) for x in r)
            except (TypeError, ValueError):
                raise ValueError(f"ranges[{joint!r}] must be a pair (lo, hi), got {r!r}") from None
            if not (np.isfinite(a) and np.isfinite(b) and a < b):
                raise ValueError(f"ranges[{joint!r}] must be finite with lo < hi, got {r!r}")
            lo[j], hi[j] = a, b
    periodic = np.zeros(n, dtype=bool)
    for j in range(n):
        span = hi[j] - lo[j]
        if model.kind[j] == REVOLUTE and not span < 2 * np.pi:
            lo[j], hi[j], periodic[j] = -np.pi, np.pi, True
        elif model.kind[j] == PRISMATIC and not np.isfinite(span):
            lo[j], hi[j] = -1.0, 1.0
        elif span <= 0:
            raise ValueError(
                f"joint {model.joint_names[j]!r} has an empty range [{lo[j]}, {hi[j]}]; "
                "give ranges={joint: (lo, hi)}"
            )
    return lo, hi, periodic


@dataclass(frozen=True)
class DynamicsError:
    """Largest errors of an approximate model against the exact one on random states.

    Every field is named ``<quantity>_error`` (no field is named like a provider
    method such as ``mass_matrix``; docs/conventions.md, "Results"), each the max over
    states and entries of the approximation minus the exact value, term by term as the
    providers split ``n(q, q̇) = velocity terms + G(q) + K (q − q_rest)``:
    ``mass_matrix_error``: ``|B̂ − B|`` (kg·m², kg); ``gravity_error``: ``|Ĝ − G|``,
    gravity alone (N·m, N); ``spring_error``: of the joint springs ``|K̂ (q − q̂_rest) −
    K (q − q_rest)|`` (N·m, N; 0 without the actuators); ``velocity_terms_error``: of
    ``n(q, q̇) − G(q) − K (q − q_rest)`` (Coriolis, centrifugal, friction) at joint
    speeds drawn in ``±speed``; the ``*_relative_error`` fields divide by the largest
    exact magnitude of the same quantity over the states (by 1 where that is 0, as for
    a model without springs). ``count`` states.
    """

    mass_matrix_error: float
    gravity_error: float
    spring_error: float
    velocity_terms_error: float
    mass_matrix_relative_error: float
    gravity_relative_error: float
    spring_relative_error: float
    velocity_terms_relative_error: float
    count: int


def _scale(x):
    m = float(np.max(np.abs(x)))
    return m if m > 0 else 1.0


def dynamics_error(
    model: Model,
    approx,
    *,
    count: int = 1000,
    seed: int = 0,
    ranges=None,
    actuators: bool = True,
    speed: float = 1.0,
) -> DynamicsError:
    """Measure a simplified model, a table or any provider against the exact ``model``.

    Exact first, then the approximation, as :func:`robodyn.symbolic.compare`.

    States: ``count`` configurations uniform in :func:`joint_ranges` (``ranges``
    overrides joints), velocities uniform in ``±speed`` (rad/s, m/s), from
    ``numpy.random.default_rng(seed)``. The exact model is evaluated with the same
    ``actuators`` flag (exact Coulomb ``sign``). Like is compared with like: the
    provider's ``gravity_torque`` with :func:`robodyn.gravity_torque` (G alone), its
    ``spring_torque`` with K (q − q_rest), the rest of its ``nonlinear_effects`` with
    the rest of the model's (see :class:`DynamicsError`).
    """
    if not isinstance(model, Model):
        raise ValueError(f"model must be a robodyn.Model, got {type(model).__name__}")
    count = positive_int(count, "count")
    speed = positive_float(speed, "speed", allow_zero=True)
    provider = as_dynamics(approx, actuators=actuators, name="approx")
    if getattr(provider, "n", model.n) != model.n:
        raise ValueError(f"approx has {provider.n} joints, model {model.name!r} has {model.n}")
    lo, hi, _ = joint_ranges(model, ranges=ranges)
    rng = np.random.default_rng(seed)
    q = rng.uniform(lo, hi, size=(int(count), model.n))
    qd = rng.uniform(-speed, speed, size=q.shape)
    exact = _terms(ModelDynamics(model, actuators=actuators), q, qd)
    approx = _terms(provider, q, qd)
    err = {k: float(np.max(np.abs(approx[k] - exact[k]))) for k in exact}
    return DynamicsError(
        mass_matrix_error=err["mass_matrix"],
        gravity_error=err["gravity"],
        spring_error=err["spring"],
        velocity_terms_error=err["velocity_terms"],
        mass_matrix_relative_error=err["mass_matrix"] / _scale(exact["mass_matrix"]),
        gravity_relative_error=err["gravity"] / _scale(exact["gravity"]),
        spring_relative_error=err["spring"] / _scale(exact["spring"]),
        velocity_terms_relative_error=err["velocity_terms"] / _scale(exact["velocity_terms"]),
        count=int(count),
    )


def _terms(provider, q, qd) -> dict:
    """A provider's terms at the states ``q``, ``qd`` (N, n): ``mass_matrix`` (N, n, n),
    ``gravity`` G, ``spring`` K (q − q_rest) and ``velocity_terms`` n − G − K (N, n)."""
    g = provider.gravity_torque(q)
    k = provider.spring_torque(q)
    return {
        "mass_matrix": provider.mass_matrix(q),
        "gravity": g,
        "spring": k,
        "velocity_terms": provider.nonlinear_effects(q, qd) - g - k,
    }
