"""Simplified symbolic models, each an explicit option, and the torque error they make.

The lectures' implementation slide (lecture notes 001, "Implementation"): "possibility
of simplification: eliminate non-contributing expressions; sin θ = θ and cos θ = 1 for
small θ; omit small masses and inertias; omit friction … Simplification introduces
errors which have to be compensated with an on-line regulator." The first is what
the customized Newton-Euler model always does (exactly); the others are the options
of :func:`simplify`, and :func:`compare` measures what each costs along a trajectory.

- ``small_angle``: sin q_j -> q_j, cos q_j -> 1 in the derived expressions (the
  Lagrange closed forms, or the Newton-Euler program, whose zeros and ones then
  propagate) for the chosen revolute joints;
- ``drop_bodies_below``: bodies lighter than this (kg) lose mass, CoM and inertia;
- ``drop_inertia_below``: bodies whose largest principal moment about the CoM is below
  this (kg·m²) keep their mass as a point mass at the CoM;
- ``drop_friction``: viscous and Coulomb friction removed;
- ``drop_rotor_inertia``: the armature N² I_m removed;
- ``drop_stiffness``: the joint springs removed.

The body and actuator options change the symbolic view and re-derive the model with the
same method; the result records what was dropped in ``view.notes`` and
``options["simplified"]``. ``robodyn.simplified`` takes the same options, with the same
names, on a numeric Model (there ``small_angle=True`` is refused: its numeric
counterpart is ``robodyn.small_angle``). Exact first: ``compare(exact, simplified,
trajectory)``, as ``dynamics_error(model, approx)``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import sympy as sp

from .._validate import threshold

__all__ = ["TorqueError", "compare", "simplify"]


def _joints(view, small_angle) -> list[int]:
    if small_angle is True:
        return [j for j in range(view.n) if view.is_revolute(j)]
    if not small_angle:
        return []
    model = view.model
    out = [model.joint_index(j) for j in small_angle]
    bad = [model.joint_names[j] for j in out if not view.is_revolute(j)]
    if bad:
        raise ValueError(f"small_angle applies to revolute joints; {bad} are prismatic")
    return out


def simplify(
    result,
    *,
    small_angle: bool | Iterable = False,
    drop_bodies_below: float | None = None,
    drop_inertia_below: float | None = None,
    drop_friction: bool = False,
    drop_rotor_inertia: bool = False,
    drop_stiffness: bool = False,
):
    """A simplified copy of a :func:`lagrange` or :func:`newton_euler` result.

    The options are ``robodyn.simplified``'s, with the same names.

    Args:
        result: the exact model.
        small_angle: ``True`` (every revolute joint) or the joints (names or indices)
            for which sin q ≈ q and cos q ≈ 1.
        drop_bodies_below: mass threshold (kg); lighter bodies are removed.
        drop_inertia_below: inertia threshold (kg·m²); bodies whose largest principal
            moment about the CoM is smaller become point masses.
        drop_friction: remove viscous and Coulomb friction (with the actuators).
        drop_rotor_inertia: remove the armature N² I_m (with the actuators).
        drop_stiffness: remove the joint springs (with the actuators).

    Returns:
        A result of the same kind; ``options["simplified"]`` lists what was applied.
    """
    for name, flag in (
        ("drop_friction", drop_friction),
        ("drop_rotor_inertia", drop_rotor_inertia),
        ("drop_stiffness", drop_stiffness),
    ):
        if not isinstance(flag, (bool, np.bool_)):
            raise ValueError(f"{name} must be True or False, got {flag!r}")
    view = result.view
    changes, notes = _body_changes(result, drop_bodies_below, drop_inertia_below)
    zeros = tuple(sp.S.Zero for _ in range(view.n))
    for flag, fields, note in (
        (drop_friction, ("viscous", "coulomb_pos", "coulomb_neg"), "friction dropped"),
        (drop_rotor_inertia, ("armature",), "rotor inertia dropped"),
        (drop_stiffness, ("stiffness",), "springs dropped"),
    ):
        if flag:
            changes.update(dict.fromkeys(fields, zeros))
            notes.append(note)
    if changes:
        view = view.substitute(note="; ".join(notes), **changes)
        result = _rederived(result, view)
    joints = _joints(view, small_angle)
    if joints:
        names = ", ".join(result.model.joint_names[j] for j in joints)
        notes.append(f"small angles: sin q ≈ q, cos q ≈ 1 for {names}")
        result = _small_angles(result, view.substitute(note=notes[-1]), joints)
    options = dict(result.options)
    options["simplified"] = tuple(options.get("simplified", ())) + tuple(notes)
    return dataclasses.replace(result, options=options)


def _body_changes(result, drop_bodies_below, drop_inertia_below) -> tuple[dict, list]:
    """View changes and notes of the body options (light bodies, small inertias)."""
    view, model = result.view, result.model
    mass_limit = threshold(drop_bodies_below, "drop_bodies_below", "mass (kg)")
    inertia_limit = threshold(drop_inertia_below, "drop_inertia_below", "inertia (kg·m²)")
    changes, notes = {}, []
    if mass_limit is not None:
        light = [j for j in range(view.n) if model.mass[j] < mass_limit]
        if light:
            zero3 = sp.zeros(3, 1)
            changes["mass"] = tuple(0 if j in light else m for j, m in enumerate(view.mass))
            changes["com"] = tuple(zero3 if j in light else c for j, c in enumerate(view.com))
            changes["inertia"] = tuple(
                sp.zeros(3, 3) if j in light else i for j, i in enumerate(view.inertia)
            )
            names = ", ".join(model.joint_names[j] for j in light)
            notes.append(f"bodies lighter than {drop_bodies_below:g} kg dropped ({names})")
    if inertia_limit is not None:
        small = [
            j for j in range(view.n) if np.linalg.eigvalsh(model.inertia[j]).max() < inertia_limit
        ]
        if small:
            inertia = changes.get("inertia", view.inertia)
            changes["inertia"] = tuple(
                sp.zeros(3, 3) if j in small else i for j, i in enumerate(inertia)
            )
            names = ", ".join(model.joint_names[j] for j in small)
            notes.append(
                f"inertias below {drop_inertia_below:g} kg·m² dropped, point masses kept ({names})"
            )
    return changes, notes


def _rederived(result, view):
    """``result``'s method (and its Newton-Euler options) applied again to ``view``."""
    from .lagrange_method import lagrange
    from .newton_euler_method import newton_euler

    if result.method == "lagrange":
        return lagrange(view, actuators=result.actuators)
    keep = {k: result.options[k] for k in ("wrench_form", "regroup") if k in result.options}
    return newton_euler(view, actuators=result.actuators, **keep)


def _small_angles(result, view, joints):
    """``result`` with sin q_j -> q_j, cos q_j -> 1 for ``joints``, carrying ``view``."""
    subs = {}
    for j in joints:
        subs[sp.sin(view.q[j])] = view.q[j]
        subs[sp.cos(view.q[j])] = sp.S.One
    if result.method == "lagrange":
        fields = ("T", "U", "B", "C", "G", "tau")
        new = {f: getattr(result, f).xreplace(subs) for f in fields}
        new["Jp"] = tuple(m.xreplace(subs) for m in result.Jp)
        new["Jo"] = tuple(m.xreplace(subs) for m in result.Jo)
        new["christoffel"] = result.christoffel.xreplace(subs)
        return dataclasses.replace(result, view=view, **new)
    program = result.program.propagated(subs).pruned()
    return dataclasses.replace(result, view=view, program=program)


@dataclass(frozen=True)
class TorqueError:
    """Torque error of a simplified model along a trajectory, per joint (N·m or N).

    Named as every result (docs/conventions.md, "Results"): ``max_error`` and
    ``rms_error`` (n,): max |Γ_s − Γ| and its RMS over the samples; ``peak_torque``,
    ``rms_torque`` (n,): the exact torques' peak and RMS (as in ``TorqueReport``), for
    scale; ``joint_names``. ``max_relative_error`` / ``rms_relative_error``: the errors
    over the exact peak / RMS (nan where that is 0).
    """

    max_error: np.ndarray
    rms_error: np.ndarray
    peak_torque: np.ndarray
    rms_torque: np.ndarray
    joint_names: tuple[str, ...]

    @property
    def max_relative_error(self) -> np.ndarray:
        """max error / exact peak, per joint."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.peak_torque > 0, self.max_error / self.peak_torque, np.nan)

    @property
    def rms_relative_error(self) -> np.ndarray:
        """RMS error / exact RMS, per joint."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.rms_torque > 0, self.rms_error / self.rms_torque, np.nan)

    def __str__(self) -> str:
        rows = [f"{'joint':<12} {'max err':>11} {'rms err':>11} {'peak':>11} {'rms':>11}"]
        for k, name in enumerate(self.joint_names):
            rows.append(
                f"{name:<12} {self.max_error[k]:11.4g} {self.rms_error[k]:11.4g} "
                f"{self.peak_torque[k]:11.4g} {self.rms_torque[k]:11.4g}"
            )
        return "\n".join(rows)


def _torque_function(x):
    """Γ(q, q̇, q̈) of a Model (numeric, with actuators), a symbolic result, a dynamics
    provider (``inverse_dynamics`` method: a look-up table, a small-angle model), or a
    callable."""
    from ..dynamics import inverse_dynamics
    from ..model import Model
    from .codegen import generate

    if isinstance(x, Model):
        return lambda q, qd, qdd: inverse_dynamics(x, q, qd, qdd)
    if hasattr(x, "view") and hasattr(x, "method"):
        return generate(x, "python").compile()
    if callable(getattr(x, "inverse_dynamics", None)):
        return x.inverse_dynamics
    if callable(x):
        return x
    raise ValueError(
        "expected a Model, a symbolic result, a dynamics provider or a callable, got "
        f"{type(x).__name__}"
    )


def compare(exact, simplified, trajectory) -> TorqueError:
    """Torque error of ``simplified`` against ``exact`` along ``trajectory``.

    The whole torque Γ is compared, like with like (a Model's with its actuators:
    friction and springs K (q − q_rest) included), so dropped springs show as their
    K (q − q_rest); the term by term errors (B, G alone, springs, velocity terms) of a
    numeric model or provider are
    ``robodyn.simulation.simplification.dynamics_error``'s.

    Args:
        exact, simplified: symbolic results, Models (their numeric
            ``inverse_dynamics``), dynamics providers (``robodyn.LookupTable``,
            ``robodyn.small_angle``'s model) or callables ``(q, qd, qdd) -> tau``.
            Exact first, as in ``dynamics_error(model, approx)``.
        trajectory: an object with ``q``, ``qd``, ``qdd`` (a ``robodyn.trajectory``
            trajectory) or a tuple ``(q, qd, qdd)`` of (N, n) arrays.
    """
    if hasattr(trajectory, "q"):
        q, qd, qdd = trajectory.q, trajectory.qd, trajectory.qdd
    else:
        q, qd, qdd = trajectory
    q, qd, qdd = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (q, qd, qdd))
    tau_e = np.asarray(_torque_function(exact)(q, qd, qdd)).reshape(q.shape)
    tau_s = np.asarray(_torque_function(simplified)(q, qd, qdd)).reshape(q.shape)
    err = tau_s - tau_e
    names = getattr(getattr(exact, "model", exact), "joint_names", None)
    names = tuple(names) if names is not None else tuple(f"q{j + 1}" for j in range(q.shape[1]))
    return TorqueError(
        max_error=np.abs(err).max(axis=0),
        rms_error=np.sqrt(np.mean(err**2, axis=0)),
        peak_torque=np.abs(tau_e).max(axis=0),
        rms_torque=np.sqrt(np.mean(tau_e**2, axis=0)),
        joint_names=names,
    )
