"""Identification of the dynamic parameters: regressor, base parameters, estimation.

The path of the data (DESIGN.md): measurements → identification → parameters.

- :func:`regressor` Y ``(..., n, p)`` with Γ = Y π; :func:`parameters` π of a model and
  :func:`with_parameters` back; :func:`parameter_names` ("m3", "MX3", "XX3", "Fv2" …:
  SYMORO's standard-parameter names, docs/conventions.md).
  π stacks per body [m, m·c, I about the body-frame origin] (Pinocchio's order), then per
  actuator [armature N² I_m, F_v, F_s+, F_s−]; joint springs are known, not parameters.
- :func:`base_parameters` → :class:`BaseParameters` (count, names, readable groupings,
  ``from_standard``), by a pivoted QR of the regressor on random states.
- :func:`identify` → :class:`Identification` (values, std, residual, ``predict``) by
  ordinary or weighted least squares, with a check that B(q) stays positive definite,
  and optional physically consistent estimation.
- :func:`excitation_trajectory` → :class:`Excitation`: finite Fourier series within
  position, velocity and acceleration limits, optimised for cond(W).
- :func:`filter_measurements` → :class:`Measurements`: zero-phase low-pass and central
  differences, so that logs, not only simulations, can be used.

Example (simulated data)::

    from robodyn import inverse_dynamics, models
    from robodyn import identification as ident

    puma = models.load("puma560")
    exc = ident.excitation_trajectory(puma, acceleration_limit=6.0, velocity_limit=1.5)
    tr = exc.trajectory
    result = ident.identify(puma, tr.q, tr.qd, tr.qdd, inverse_dynamics(puma, tr.q, tr.qd, tr.qdd))
    print(result.base)            # the base parameters and their groupings
"""

from .base import BaseParameters, base_parameters
from .estimation import Identification, IdentificationWarning, identify, mass_matrix_eigenvalues
from .excitation import Excitation, excitation_trajectory, fourier_trajectory, regressor_condition
from .filtering import Measurements, filter_measurements
from .linear_model import (
    parameter_count,
    parameter_names,
    parameters,
    regressor,
    spring_torque,
    with_parameters,
)

__all__ = [
    "BaseParameters",
    "Excitation",
    "Identification",
    "IdentificationWarning",
    "Measurements",
    "base_parameters",
    "excitation_trajectory",
    "filter_measurements",
    "fourier_trajectory",
    "identify",
    "mass_matrix_eigenvalues",
    "parameter_count",
    "parameter_names",
    "parameters",
    "regressor",
    "regressor_condition",
    "spring_torque",
    "with_parameters",
]
