"""Dynamics: inverse and direct dynamic models, B(q), C(q, q̇), G(q), energy, reactions,
derivatives and linearisation, the operational-space (Cartesian) model, state-space forms,
the time derivatives of the inverse dynamics and the elastic-joint model."""

import importlib

from .aba import forward_dynamics
from .coriolis import coriolis_matrix
from .crba import mass_matrix
from .energy import kinetic_energy, potential_energy
from .rnea import (
    gravity_torque,
    inverse_dynamics,
    joint_reactions,
    motor_torques,
    nonlinear_effects,
)

# Loaded on first use (name -> module): the derivatives' kernels (25-35 ms that
# inverse_dynamics and the report never need), the operational-space and elastic models.
_LAZY = {
    "forward_dynamics_derivatives": "derivatives",
    "inverse_dynamics_derivatives": "derivatives",
    "linearize": "derivatives",
    "OperationalSpace": "operational",
    "operational_space": "operational",
    "state_derivative": "state_space",
    "to_state_space": "state_space",
    "ElasticModel": "elastic",
    "ElasticEnergy": "elastic",
    "elastic_model": "elastic",
    "elastic_forward_dynamics": "elastic",
    "elastic_energy": "elastic",
    "elastic_equilibrium": "elastic",
    "ElasticModes": "elastic_modes",
    "resonance": "elastic_modes",
    "ElasticInverse": "elastic_inverse",
    "elastic_inverse_dynamics": "elastic_inverse",
    "TorqueRates": "time_derivatives",
    "torque_rates": "time_derivatives",
}


def __getattr__(name):
    if name in _LAZY:
        return getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "ElasticEnergy",
    "ElasticInverse",
    "ElasticModel",
    "ElasticModes",
    "OperationalSpace",
    "TorqueRates",
    "coriolis_matrix",
    "elastic_energy",
    "elastic_equilibrium",
    "elastic_forward_dynamics",
    "elastic_inverse_dynamics",
    "elastic_model",
    "forward_dynamics",
    "forward_dynamics_derivatives",
    "gravity_torque",
    "inverse_dynamics",
    "inverse_dynamics_derivatives",
    "joint_reactions",
    "kinetic_energy",
    "linearize",
    "mass_matrix",
    "motor_torques",
    "nonlinear_effects",
    "operational_space",
    "potential_energy",
    "resonance",
    "state_derivative",
    "to_state_space",
    "torque_rates",
]
