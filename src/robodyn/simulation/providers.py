"""Dynamics providers: what a model-based controller (and a simplified plant) evaluates.

A provider is any object with the five methods of the protocol that
:mod:`robodyn.simulation.control` describes (``mass_matrix``, ``nonlinear_effects``,
``gravity_torque``, ``spring_torque``, ``inverse_dynamics``, each for one state or a
batch, meaning what robodyn's functions of the same name mean) and an attribute ``n``.
:class:`ModelDynamics` makes one of a :class:`robodyn.Model`; :func:`as_dynamics` takes
a Model or any provider.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..dynamics import gravity_torque, inverse_dynamics, mass_matrix
from ..dynamics.friction import coulomb_torque
from ..identification.linear_model import spring_torque
from ..model import Model

__all__ = ["ModelDynamics", "as_dynamics"]

_PROVIDER_METHODS = (
    "mass_matrix",
    "nonlinear_effects",
    "gravity_torque",
    "spring_torque",
    "inverse_dynamics",
)


def _joint_springs(model: Model, q, actuators: bool = True) -> np.ndarray:
    """The joint springs' torque K (q − q_rest) ``(..., n)`` (N·m, N) of ``model`` at
    ``q`` ``(..., n)`` (:func:`robodyn.identification.spring_torque`, which checks ``q``
    as every state is checked); zeros when ``actuators`` is False (the rigid bodies alone).

    Exact and joint-local: the providers compute it analytically, never tabulate it.
    """
    tau = spring_torque(model, q)
    return tau if actuators else np.zeros_like(tau)


def _without_coulomb(model: Model) -> Model:
    """The same model with its Coulomb friction set to zero (everything else kept)."""
    acts = [replace(a, coulomb_pos=0.0, coulomb_neg=0.0) for a in model.actuators]
    return model.replace(actuators=acts)


# --------------------------------------------------------------------------- providers


class ModelDynamics:
    """A :class:`robodyn.Model` seen through the dynamics-provider protocol.

    Each method calls robodyn's function of the same name on ``model`` (the exact
    recursive algorithms: RNEA for ``inverse_dynamics``, ``nonlinear_effects`` and
    ``gravity_torque``, CRBA for ``mass_matrix``), with the same ``actuators`` flag:
    rotor inertia N² I_m in B, viscous and Coulomb friction and springs in the other
    terms. ``gravity_torque`` is G(q) alone (:func:`robodyn.gravity_torque`), the
    springs are ``spring_torque``.

    ``v_eps`` (rad/s, m/s; ``None``: exact) replaces the Coulomb law ``sign(q̇)`` by
    ``tanh(q̇ / v_eps)`` (:func:`coulomb_torque`), the regularisation
    :func:`robodyn.simulate` integrates: with the simulation's ``v_eps``
    this provider is the plant exactly as simulated.
    """

    def __init__(self, model: Model, *, actuators: bool = True, v_eps: float | None = None):
        if not isinstance(model, Model):
            raise ValueError(f"model must be a robodyn.Model, got {type(model).__name__}")
        if v_eps is not None and not (np.isfinite(v_eps) and v_eps > 0):
            raise ValueError(f"v_eps must be None or a positive velocity, got {v_eps!r}")
        self.model = model
        self.n = model.n
        self.actuators = bool(actuators)
        self.v_eps = v_eps
        has_coulomb = bool(np.any(model.coulomb_pos) or np.any(model.coulomb_neg))
        self._regularise = self.actuators and v_eps is not None and has_coulomb
        self._rnea_model = _without_coulomb(model) if self._regularise else model

    def __repr__(self):
        return f"ModelDynamics({self.model.name!r}, actuators={self.actuators})"

    def inverse_dynamics(self, q, qd, qdd) -> np.ndarray:
        """B(q) q̈ + C(q, q̇) q̇ + G(q) (+ actuator terms), ``(..., n)``."""
        tau = inverse_dynamics(self._rnea_model, q, qd, qdd, actuators=self.actuators)
        if self._regularise:
            tau = tau + coulomb_torque(self.model, qd, v_eps=self.v_eps)
        return tau

    def nonlinear_effects(self, q, qd) -> np.ndarray:
        """C(q, q̇) q̇ + G(q) (+ friction and springs), ``(..., n)``."""
        qa = np.asarray(q, dtype=np.float64)
        return self.inverse_dynamics(q, qd, np.zeros(qa.shape))

    def gravity_torque(self, q) -> np.ndarray:
        """G(q), gravity alone (no springs), ``(..., n)``."""
        return gravity_torque(self.model, q)

    def spring_torque(self, q) -> np.ndarray:
        """The joint springs K (q − q_rest) ``(..., n)`` (zeros without ``actuators``)."""
        return _joint_springs(self.model, q, self.actuators)

    def mass_matrix(self, q) -> np.ndarray:
        """B(q) ``(..., n, n)`` (with the armature N² I_m if ``actuators``)."""
        return mass_matrix(self.model, q, actuators=self.actuators)


def as_dynamics(model, *, actuators: bool = True, name: str = "model"):
    """A dynamics provider for ``model``: a Model is wrapped in :class:`ModelDynamics`,
    an object with the provider's five methods is returned as it is.

    Raises ``ValueError`` naming ``name`` for anything else.
    """
    if isinstance(model, Model):
        return ModelDynamics(model, actuators=actuators)
    missing = [m for m in _PROVIDER_METHODS if not callable(getattr(model, m, None))]
    if missing:
        raise ValueError(
            f"{name} must be a robodyn.Model or a dynamics provider with methods "
            f"{list(_PROVIDER_METHODS)}; {type(model).__name__} lacks {missing}"
        )
    return model


def _provider_n(provider, name):
    n = getattr(provider, "n", None)
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"{name} must have an attribute n (the number of joints), got {n!r}")
    return int(n)
