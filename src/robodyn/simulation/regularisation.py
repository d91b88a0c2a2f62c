"""The Coulomb friction regularisation velocity ``v_eps`` that :func:`robodyn.simulate` uses.

The exact ``sign`` law chatters in an integrator; ``F_s± tanh(q̇ / v_eps)`` is smooth,
but its linearised rate ``F_s (B⁻¹)_ii / v_eps`` must stay inside a fixed-step method's
stability region.
"""

from __future__ import annotations

import warnings

import numpy as np

from .._validate import positive_float, state
from ..dynamics import forward_dynamics, mass_matrix
from ..model import Model, tree_of

__all__ = ["ADAPTIVE_METHODS", "FIXED_STEP_METHODS", "METHODS", "check_method", "choose_v_eps"]

FIXED_STEP_METHODS = ("rk4", "semi_implicit_euler")
ADAPTIVE_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
METHODS = FIXED_STEP_METHODS + ADAPTIVE_METHODS
# Stable step on the negative real axis, h |λ| (RK4: 2.785; semi-implicit Euler's
# explicit velocity update: 2), and the fraction of it the automatic v_eps aims at.
_STABLE = {"rk4": 2.785, "semi_implicit_euler": 2.0}
_AUTO_V_EPS = 1e-3
_AUTO_MARGIN = 0.25


def check_method(method) -> str:
    """``method`` if it is one of :data:`METHODS`, else ``ValueError`` naming it."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {list(METHODS)}, got {method!r}")
    return method


def _has_coulomb(model: Model) -> bool:
    return bool(np.any(model.coulomb_pos > 0) or np.any(model.coulomb_neg > 0))


def _friction_rate(model: Model, q0) -> np.ndarray:
    """Per joint ``F_s (B⁻¹)_ii`` at q0 (1/s² per unit v_eps⁻¹): the regularised
    friction's linearised rate is this over v_eps."""
    try:
        binv = np.linalg.inv(mass_matrix(model, q0, actuators=True))
    except np.linalg.LinAlgError:
        # B(q0) singular: forward_dynamics raises the error that names the massless
        # joints (or the joint whose articulated inertia vanishes at q0).
        zeros = np.zeros(model.n)
        forward_dynamics(model, q0, zeros, zeros, actuators=True)
        raise ValueError(
            f"simulate: B(q0) of model {model.name!r} is singular (q0 = {q0!r}); add rotor "
            "inertia or mass, or lock the joints that move none (Model.massless_joints)"
        ) from None
    return np.maximum(model.coulomb_pos, model.coulomb_neg) * np.diag(binv)


def _given_v_eps(v_eps):
    """``None`` for ``"auto"``, else the given velocity as a float >= 0."""
    if isinstance(v_eps, str):
        if v_eps != "auto":
            raise ValueError(f"v_eps must be 'auto', 0 or a positive velocity, got {v_eps!r}")
        return None
    try:
        return positive_float(v_eps, "v_eps", allow_zero=True)
    except ValueError:
        raise ValueError(
            f"v_eps must be 'auto', 0 or a positive velocity, got {v_eps!r}"
        ) from None


def _warn_if_unstable(rate: float, method, dt, x) -> None:
    hl = dt * rate / x
    if hl > _STABLE[method]:
        warnings.warn(
            f"v_eps = {x:g} makes the regularised Coulomb friction unstable for "
            f"{method} at dt = {dt:g} (h|λ| = {hl:.3g} > {_STABLE[method]}): the motion "
            "will chatter; raise v_eps or lower dt",
            RuntimeWarning,
            stacklevel=5,
        )


def v_eps_for_rate(x, rate, *, method: str, dt: float):
    """The regularisation velocity for the given ``x`` (``_given_v_eps``: None for
    "auto") and the friction's rate ``rate()`` (the largest ``F_s / inertia``, 1/s² per
    unit v_eps⁻¹; called only when needed): ``choose_v_eps``'s rule, shared with the
    elastic-joint plant (whose rate is the motors' ``F_s / J_m``)."""
    if x is None:
        if method not in _STABLE:
            return _AUTO_V_EPS
        return max(_AUTO_V_EPS, dt * rate() / (_AUTO_MARGIN * _STABLE[method]))
    if x == 0:
        return None
    if method in _STABLE:
        _warn_if_unstable(rate(), method, dt, x)
    return x


def _one_state(model: Model, q0) -> np.ndarray:
    """``q0`` as a float64 (n,) array, checked as every state (``ValueError`` naming q0)."""
    flat, lead = state(model, q0, "q0")
    if lead:
        got = (*lead, model.n)
        raise ValueError(f"q0 must have shape ({model.n},) for model {model.name!r}, got {got}")
    return flat[0]


def choose_v_eps(model, q0, *, method: str, dt: float, v_eps="auto", actuators: bool = True):
    """The Coulomb regularisation velocity :func:`simulate` uses (``None``: none needed).

    ``v_eps="auto"``: ``1e-3`` (rad/s, m/s) for the adaptive methods; for the fixed-step
    ones the larger of ``1e-3`` and the value that puts the regularised friction's
    linearised rate ``F_s (B⁻¹)_ii(q0) / v_eps`` at a quarter of the method's stability
    bound ``h |λ| < 2.785`` (RK4) or ``2`` (semi-implicit Euler). A number is used as
    given (0: the exact, chattering ``sign`` law); a fixed step that the given value
    makes unstable raises a ``RuntimeWarning``. ``q0`` is one state (n,) within ±1e30,
    checked as every ``q`` (``ValueError`` naming ``q0``) when ``model`` is a Model.
    """
    check_method(method)
    dt = positive_float(dt, "dt")
    x = _given_v_eps(v_eps)
    model = tree_of(model)  # a closed chain's friction is its tree's (a safe bound)
    if not isinstance(model, Model):
        return None
    q0 = _one_state(model, q0)
    if not actuators or not _has_coulomb(model):
        return None
    return v_eps_for_rate(
        x, lambda: float(np.max(_friction_rate(model, q0))), method=method, dt=dt
    )
