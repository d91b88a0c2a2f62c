"""Elastic joints: the reduced elastic-joint model, its direct dynamics and its energy.

The model is Spong's reduced elastic-joint model (M. W. Spong, "Modeling and control of
elastic joint robots", ASME J. Dyn. Syst. Meas. Control 109:310-319, 1987,
doi:10.1115/1.3143860) with the transmission damping of De Luca & Book ("Robots with
flexible elements", Springer Handbook of Robotics, 2008/2016, ch. "Flexible robots"),
written with the motor position on the joint side, ``θ = θ_m / N`` (rad or m):

    link:   B(q) q̈ + c(q, q̇) + g(q) + K_s (q − q_rest) = τ_J
    motor:  J_m θ̈ + F_v θ̇ + F_c(θ̇) + τ_J = τ          (τ = N Γ_m, joint side)
    τ_J = K (θ − q) + D (θ̇ − q̇)                       (the transmission's torque)

``B``, ``c``, ``g``: the rigid model's bodies only (``actuators=False`` in robodyn's
functions); ``J_m = N² I_m`` (``Model.armature``); ``F_v``, ``F_c``: the model's viscous
and Coulomb friction, acting on the motor (``θ̇``); ``K_s``, ``q_rest``: the model's
joint springs, kept on the link side. "Reduced" (Spong's simplifying assumption): the
rotor's kinetic energy is that of its own spin alone, so the motor equation is
decoupled from the link inertia except through τ_J. As ``K → ∞``, ``θ → q`` and the two
equations add up to the rigid model with its actuators (``B + J_m``, friction, springs).

Every joint is elastic: a per-joint mix of rigid and elastic joints is out of scope
(give a stiff joint a large K instead, at the price of a stiff ODE). A joint without
rotor inertia (``J_m = 0``) is refused: its motor equation would be algebraic.
Units: K in N·m/rad (N/m for a prismatic joint), D in N·m·s/rad (N·s/m); frames and
signs as in docs/conventions.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate
from ..errors import ModelError
from ..model import Model, _readonly
from .aba import forward_dynamics
from .energy import kinetic_energy, potential_energy
from .friction import coulomb_torque
from .rnea import gravity_torque

__all__ = [
    "ElasticEnergy",
    "ElasticModel",
    "elastic_energy",
    "elastic_equilibrium",
    "elastic_forward_dynamics",
    "elastic_model",
]


def _per_joint(value, model: Model, name: str, *, positive: bool) -> np.ndarray:
    """``value`` (a number or (n,)) as a float64 (n,) array: finite and > 0 (``positive``)
    or >= 0; a ``ValueError`` names the argument and the first bad joint."""
    try:
        a = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(
            f"{name} must be a number or an array of {model.n} numbers, got {value!r:.80}"
        ) from None
    if np.iscomplexobj(np.asarray(value)) or a.dtype == object:
        raise ValueError(f"{name} must be real, got {value!r:.80}")
    if a.ndim == 0:
        a = np.full(model.n, float(a))
    if a.shape != (model.n,):
        raise ValueError(f"{name} must be a number or shape ({model.n},), got shape {a.shape}")
    bad = ~np.isfinite(a) | ((a <= 0.0) if positive else (a < 0.0))
    if bad.any():
        j = int(np.flatnonzero(bad)[0])
        want = "finite and > 0" if positive else "finite and >= 0"
        raise ValueError(
            f"{name} must be {want} on every joint, got {a[j]!r} for joint "
            f"{model.joint_names[j]!r} of model {model.name!r}"
        )
    return a


@dataclass(frozen=True, eq=False)
class ElasticModel:
    """A robot whose every transmission is elastic (the reduced model: module docstring).

    Build one with :func:`elastic_model`. Frozen and picklable.

    Attributes:
        rigid: the :class:`robodyn.Model` as given: the stiff-structure model (its
            bodies, rotor inertias, friction, springs, limits, gravity).
        stiffness: K (n,) transmission stiffness (N·m/rad, N/m), read-only.
        damping: D (n,) transmission damping (N·m·s/rad, N·s/m), read-only.
    """

    rigid: Model
    stiffness: np.ndarray
    damping: np.ndarray

    def __post_init__(self):
        if type(self.rigid) is not Model:
            raise ValueError(
                f"model must be a robodyn.Model (an open chain), got {type(self.rigid).__name__}"
            )
        k = _per_joint(self.stiffness, self.rigid, "stiffness", positive=True)
        d = _per_joint(self.damping, self.rigid, "damping", positive=False)
        jm = self.rigid.armature
        if not (jm > 0.0).all():
            j = int(np.flatnonzero(~(jm > 0.0))[0])
            raise ModelError(
                f"model {self.rigid.name!r}: joint {self.rigid.joint_names[j]!r} has no rotor "
                "inertia (N² I_m = 0); an elastic joint needs the rotor's inertia (its motor "
                "equation would be algebraic): give its actuator a rotor_inertia"
            )
        object.__setattr__(self, "stiffness", _readonly(k))
        object.__setattr__(self, "damping", _readonly(d))
        object.__setattr__(self, "_motor_inertia", _readonly(jm))

    @property
    def n(self) -> int:
        """Number of joints (each has a link and a motor coordinate)."""
        return self.rigid.n

    @property
    def name(self) -> str:
        """The rigid model's name."""
        return self.rigid.name

    @property
    def motor_inertia(self) -> np.ndarray:
        """J_m = N² I_m (n,) (kg·m², kg): the rotor inertia on the joint side."""
        return self._motor_inertia

    def __repr__(self):
        return f"<ElasticModel {self.name!r}: {self.n} elastic joints>"


def elastic_model(model: Model, *, stiffness, damping=0.0) -> ElasticModel:
    """The elastic-joint model of ``model`` (Spong's reduced model: module docstring).

    Args:
        model: an open-chain :class:`robodyn.Model` whose every joint has rotor inertia
            (``Model.armature > 0``).
        stiffness: K, a number or (n,), finite and > 0 (N·m/rad, N/m).
        damping: D, a number or (n,), finite and >= 0 (N·m·s/rad, N·s/m); default 0.

    Raises:
        ModelError: a joint without rotor inertia (named).
        ValueError: a bad ``stiffness`` or ``damping`` (named, with the joint), or a
            ``model`` that is not a Model.
    """
    return ElasticModel(model, stiffness, damping)


def _check_emodel(emodel, name: str) -> ElasticModel:
    if not isinstance(emodel, ElasticModel):
        raise ValueError(
            f"{name}: emodel must be an ElasticModel (robodyn.dynamics.elastic.elastic_model), "
            f"got {type(emodel).__name__}"
        )
    return emodel


def transmission_torque(emodel: ElasticModel, q, qd, motor_q, motor_qd) -> np.ndarray:
    """τ_J = K (θ − q) + D (θ̇ − q̇) ``(..., n)`` (N·m, N): the torque the transmission
    applies to the link (and, reversed, to the motor). Arrays are not checked here."""
    return emodel.stiffness * (motor_q - q) + emodel.damping * (motor_qd - qd)


def elastic_forward_dynamics(
    model: ElasticModel, q, qd, motor_q, motor_qd, tau, *, gravity=None, v_eps=None
) -> tuple[np.ndarray, np.ndarray]:
    """The direct model of the elastic-joint robot: ``(q̈, θ̈)``, each ``(..., n)``.

    Link: ``q̈ = ABA(q, q̇, τ_J − K_s (q − q_rest))`` on the bodies alone
    (``robodyn.forward_dynamics(..., actuators=False)``); motor:
    ``θ̈ = (τ − τ_J − F_v θ̇ − F_c(θ̇)) / J_m`` with ``τ_J = K (θ − q) + D (θ̇ − q̇)``.

    Args:
        model: the :class:`ElasticModel`.
        q, qd: link positions and velocities (rad, m; /s), ``(n,)`` or ``(..., n)``.
        motor_q, motor_qd: motor positions and velocities on the joint side
            (θ = θ_m / N), same shape.
        tau: the joint-side motor torque τ = N Γ_m (N·m, N), same shape.
        gravity: ``(3,)`` base-frame gravity (m/s²); ``None``: the model's.
        v_eps: the Coulomb law on θ̇, as :func:`robodyn.dynamics.friction.coulomb_torque`:
            ``None`` (default) the exact ``sign``, ``> 0`` (rad/s, m/s) the
            ``tanh(θ̇ / v_eps)`` regularisation :func:`robodyn.simulate` integrates.

    Returns:
        ``(qdd, motor_qdd)`` (rad/s², m/s²), each of the input's shape.

    Raises:
        ValueError: a bad argument (named), or a singular link inertia (a joint whose
            subtree moves no mass: the bodies alone carry no rotor inertia here).
    """
    emodel = _check_emodel(model, "elastic_forward_dynamics")
    m = emodel.rigid
    named = ((q, "q"), (qd, "qd"), (motor_q, "motor_q"), (motor_qd, "motor_qd"), (tau, "tau"))
    (qs, qds, ths, thds, taus), lead = _validate.states(m, *named)
    tau_j = transmission_torque(emodel, qs, qds, ths, thds)
    link_tau = tau_j - m.stiffness * (qs - m.rest)
    qdd = forward_dynamics(m, qs, qds, link_tau, gravity=gravity, actuators=False)
    friction = m.viscous * thds + coulomb_torque(m, thds, v_eps=v_eps)
    motor_qdd = (taus - tau_j - friction) / emodel.motor_inertia
    shape = (*lead, m.n)
    return qdd.reshape(shape), motor_qdd.reshape(shape)


@dataclass(frozen=True)
class ElasticEnergy:
    """The elastic-joint robot's energy (J), each ``(...)`` (one per state).

    Attributes:
        kinetic: ``½ q̇ᵀ B(q) q̇ + ½ θ̇ᵀ J_m θ̇`` (bodies, then rotors).
        potential: gravity ``−Σ m_i g · c_i`` + the transmissions' ``½ (θ − q)ᵀ K (θ − q)``
            + the joint springs' ``½ K_s (q − q_rest)²``.
        energy: ``kinetic + potential``.
    """

    kinetic: np.ndarray
    potential: np.ndarray
    energy: np.ndarray


def elastic_energy(
    model: ElasticModel, q, qd, motor_q, motor_qd, *, gravity=None
) -> ElasticEnergy:
    """Kinetic and potential energy of the elastic-joint robot (see :class:`ElasticEnergy`).

    Without damping, friction and torque the total is conserved (the direct model is
    the Lagrange equations of this energy). States as in :func:`elastic_forward_dynamics`;
    ``gravity`` ``None``: the model's.
    """
    emodel = _check_emodel(model, "elastic_energy")
    m = emodel.rigid
    named = ((q, "q"), (qd, "qd"), (motor_q, "motor_q"), (motor_qd, "motor_qd"))
    (qs, qds, ths, thds), lead = _validate.states(m, *named)
    rotor = 0.5 * np.sum(emodel.motor_inertia * thds * thds, axis=1)
    kin = kinetic_energy(m, qs, qds, actuators=False) + rotor
    twist = ths - qs
    pot = potential_energy(m, qs, gravity=gravity, actuators=True)  # gravity + K_s springs
    pot = pot + 0.5 * np.sum(emodel.stiffness * twist * twist, axis=1)
    kin, pot = kin.reshape(lead), pot.reshape(lead)
    return ElasticEnergy(kinetic=kin, potential=pot, energy=np.asarray(kin + pot))


def elastic_equilibrium(model: ElasticModel, q, *, gravity=None) -> np.ndarray:
    """The motor positions θ ``(..., n)`` that hold the links at rest at ``q`` ``(..., n)``.

    ``θ = q + K⁻¹ (g(q) + K_s (q − q_rest))``: the transmission carries the link's
    gravity and spring torque (friction-free: with Coulomb friction any θ within its
    band also holds). ``gravity`` ``None``: the model's.
    """
    emodel = _check_emodel(model, "elastic_equilibrium")
    m = emodel.rigid
    qs, lead = _validate.state(m, q, "q")
    hold = gravity_torque(m, qs, gravity=gravity) + m.stiffness * (qs - m.rest)
    return (qs + hold / emodel.stiffness).reshape((*lead, m.n))
