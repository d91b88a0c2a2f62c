"""What the stiff-structure hypothesis costs along a trajectory: rigid vs elastic joints.

The lectures (seeds/001) list "stiff structures" among the simplifying hypotheses of the
dynamic model and "omit the secondary effects of missing stiffness" among its
simplifications. :func:`elastic_comparison` measures that omission for one motion: the
motor torques of the rigid model (``robodyn.torque_report``'s Γ) against those of the
elastic-joint model (:mod:`robodyn.dynamics.elastic_inverse`), the transmissions'
deflection, and the first resonance frequency of the joints along the way
(:func:`robodyn.dynamics.elastic_modes.resonance`). As the stiffness K grows the two
torques agree to O(1/K): τ_elastic − τ_rigid = J_m K⁻¹ τ̈_J + F_v K⁻¹ τ̇_J + Coulomb
friction's jump where θ̇ and q̇ differ in sign.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dynamics.elastic import _check_emodel
from ..dynamics.elastic_inverse import trajectory_inverse
from ..dynamics.elastic_modes import resonance
from ..dynamics.rnea import inverse_dynamics
from ..motion.trajectory import Trajectory, check_limits
from .torques import loaded

__all__ = ["ElasticComparison", "elastic_comparison"]


@dataclass(frozen=True)
class ElasticComparison:
    """The rigid and the elastic model's motor torques along one trajectory.

    Time series (N samples, n joints): ``t`` (N,) s; ``q``, ``qd``, ``qdd`` (N, n) the link
    motion; ``tau_rigid`` (N, n) the rigid model's joint-side torque (rotor inertia and
    friction on q̇); ``tau_elastic`` (N, n) the elastic model's joint-side motor torque
    N Γ_m; ``difference`` = ``tau_elastic − tau_rigid``; ``motor_q``, ``motor_qd``,
    ``motor_qdd`` (N, n) the motors' joint-side motion θ; ``deflection`` (N, n) θ − q
    (rad, m); ``first_resonance`` (N,) Hz, the lowest elastic mode at each sample's
    configuration (the model's gravity included).

    Per joint (n,): ``peak_rigid``, ``peak_elastic`` max |τ|; ``peak_difference`` max
    |difference|; ``relative_difference`` = peak_difference / peak_rigid (NaN where the
    rigid torque is zero); ``peak_deflection`` max |θ − q|. ``lowest_resonance``: the
    smallest ``first_resonance`` (Hz) along the motion.
    """

    model_name: str
    joint_names: tuple
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau_rigid: np.ndarray
    tau_elastic: np.ndarray
    difference: np.ndarray
    motor_q: np.ndarray
    motor_qd: np.ndarray
    motor_qdd: np.ndarray
    deflection: np.ndarray
    first_resonance: np.ndarray
    peak_rigid: np.ndarray
    peak_elastic: np.ndarray
    peak_difference: np.ndarray
    relative_difference: np.ndarray
    peak_deflection: np.ndarray
    lowest_resonance: float
    description: str = ""

    def table(self) -> str:
        """A fixed-width text table of the per-joint figures (N m, rad: revolute units)."""
        w = max(18, 2 + max((len(nm) for nm in self.joint_names), default=0))
        lines = [
            f"{'joint':<{w}}{'Γ rigid':>11}{'Γ elastic':>11}{'|ΔΓ| max':>11}"
            f"{'ΔΓ/Γ':>9}{'δ max':>11}",
            f"{'':<{w}}{'N m':>11}{'N m':>11}{'N m':>11}{'':>9}{'rad':>11}",
        ]
        for j, name in enumerate(self.joint_names):
            rel = self.relative_difference[j]
            rel_s = "      —" if not np.isfinite(rel) else f"{rel:8.1%}"
            lines.append(
                f"{name:<{w}}{self.peak_rigid[j]:>11.4g}{self.peak_elastic[j]:>11.4g}"
                f"{self.peak_difference[j]:>11.4g} {rel_s:>8}{self.peak_deflection[j]:>11.3g}"
            )
        lines.append(f"lowest first resonance along the motion: {self.lowest_resonance:.4g} Hz")
        return "\n".join(lines)


def elastic_comparison(model, trajectory: Trajectory, *, payload=None) -> ElasticComparison:
    """The rigid against the elastic-joint model's motor torques along ``trajectory``.

    Args:
        model: an :class:`~robodyn.dynamics.elastic.ElasticModel`; its ``rigid`` model is
            the stiff-structure one compared against.
        trajectory: the desired link motion (N, n), carrying its jerk and snap
            (``qddd``, ``qdddd``: the sinusoid, polynomial and minimum-jerk generators and
            an open chain's Cartesian ellipse and circle do), sampled at any times (with
            damped transmissions the deflection's filter is integrated between samples).
        payload: as ``robodyn.torque_report``'s (``None``, a mass in kg at the tool, or a
            :class:`robodyn.payload.Payload`).

    Raises ``ValueError`` for a model that is not elastic, a trajectory without jerk and
    snap, one that does not fit the model or leaves its joint limits.
    """
    emodel = loaded(_check_emodel(model, "elastic_comparison"), payload)
    check_limits(emodel.rigid, trajectory)  # shapes and limits, as torque_report checks
    tau_rigid = inverse_dynamics(emodel.rigid, trajectory.q, trajectory.qd, trajectory.qdd)
    el = trajectory_inverse(emodel, trajectory)
    modes = resonance(emodel, trajectory.q)
    diff = el.tau - tau_rigid
    peak_rigid = np.abs(tau_rigid).max(axis=0)
    peak_diff = np.abs(diff).max(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(peak_rigid > 0, peak_diff / peak_rigid, np.nan)
    first = np.asarray(modes.first_frequency, dtype=float).reshape(-1)
    return ElasticComparison(
        model_name=emodel.name,
        joint_names=tuple(emodel.rigid.joint_names),
        t=trajectory.t,
        q=trajectory.q,
        qd=trajectory.qd,
        qdd=trajectory.qdd,
        tau_rigid=tau_rigid,
        tau_elastic=el.tau,
        difference=diff,
        motor_q=el.motor_q,
        motor_qd=el.motor_qd,
        motor_qdd=el.motor_qdd,
        deflection=el.deflection,
        first_resonance=first,
        peak_rigid=peak_rigid,
        peak_elastic=np.abs(el.tau).max(axis=0),
        peak_difference=peak_diff,
        relative_difference=rel,
        peak_deflection=np.abs(el.deflection).max(axis=0),
        lowest_resonance=float(first.min()),
        description=trajectory.description,
    )
