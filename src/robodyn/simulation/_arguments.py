"""Argument checks of :func:`robodyn.simulate`: the plant, the states, the time grid,
the hold, the external wrenches and the controller (each ``ValueError`` names the
argument)."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from .._validate import bounded_array, positive_float, real_array
from ..closed.chain import is_closed
from ..closed.dynamics import _baumgarte, check_consistent
from ..model import Model
from .closed_provider import ClosedChainDynamics
from .providers import as_dynamics
from .regularisation import ADAPTIVE_METHODS

_MAX_STEPS = 50_000_000


def vector(value, n, name) -> np.ndarray:
    """An (n,) float64 state within ±STATE_BOUND, as every state is checked.

    ``ValueError`` naming ``name`` for a wrong shape, NaN/inf, values beyond ±1e30, and
    what NumPy would coerce silently (complex, masked, bool, string, object input).
    """
    a = real_array(value, name)
    if a.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got shape {a.shape}")
    a = bounded_array(a, name)
    return np.array(a, dtype=np.float64, order="C")  # a copy: the caller's array is kept


def plant(model, actuators):
    """(Model or None, provider or None, ClosedChain or None, n).

    A closed chain's Model is its tree (energies, limits, friction), n its length.
    """
    if isinstance(model, Model):
        return model, None, None, model.n
    if is_closed(model):
        return model.tree, None, model, model.n
    if isinstance(model, ClosedChainDynamics):
        raise ValueError(
            "model: a ClosedChainDynamics is a controller's model (full states in, "
            "actuated coordinates out); simulate its closed chain, model.model, instead"
        )
    provider = as_dynamics(model, actuators=actuators, name="model")
    n = getattr(provider, "n", None)
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"model (a dynamics provider) must have an attribute n, got {n!r}")
    return None, provider, None, int(n)


def closed_start(closed, q0, qd0, baumgarte):
    """``baumgarte`` as (α, β), after checking that (q0, qd0) is on the closure."""
    check_consistent(closed, q0[None], qd0[None], what="simulate (the initial state q0, qd0)")
    return _baumgarte(baumgarte)


def torque_hint(closed):
    """What a closed chain's controller must return, for the wrong-shape message."""
    if closed is None:
        return ""
    return (
        f" (the actuator torques of {closed.name!r}, joints {list(closed.actuated_names)}; "
        "a PD or PID given joints=model.actuated acts on them)"
    )


def time_grid(t_final, dt) -> np.ndarray:
    """Sample times 0, dt, ..., t_final (the last interval may be shorter).

    At least one step and at most ``_MAX_STEPS``: a ``t_final`` of at most 1e-9 dt
    would give no step (one sample, at t_final instead of 0), so it is refused.
    """
    ratio = t_final / dt  # finite or inf, both positive
    if ratio > _MAX_STEPS:
        raise ValueError(
            f"t_final / dt = {ratio:.3g} steps is too many (t_final = {t_final:g} s, "
            f"dt = {dt:g} s; at most {_MAX_STEPS:g} steps)"
        )
    steps = math.ceil(ratio - 1e-9)
    if steps < 1:
        raise ValueError(
            f"t_final must be more than 1e-9 dt = {1e-9 * dt:g} s (at least one step of "
            f"dt = {dt:g} s), got {t_final!r}"
        )
    times = np.minimum(np.arange(steps + 1) * dt, t_final)
    times[-1] = t_final
    return times


def hold_every(control_period, dt):
    """Steps per control period (None: no hold); a non-multiple of dt is refused."""
    if control_period is None:
        return None
    control_period = positive_float(control_period, "control_period")
    ratio = control_period / dt
    every = round(ratio)
    if every < 1 or abs(ratio - every) > 1e-9 * max(1.0, ratio):
        raise ValueError(
            f"control_period ({control_period:g} s) must be a whole multiple of dt ({dt:g} s)"
        )
    return every


def external(f_ext, provider, n):
    """``f_ext`` checked: None, a function of time, a mapping or a finite (n, 6) array."""
    if f_ext is not None and provider is not None:
        raise ValueError("f_ext needs a robodyn.Model as the plant, not a dynamics provider")
    if f_ext is None or callable(f_ext) or isinstance(f_ext, Mapping):
        return f_ext
    f_ext = bounded_array(f_ext, "f_ext")  # real, finite, within ±1e30
    if f_ext.shape != (n, 6):
        raise ValueError(
            f"f_ext must be a finite ({n}, 6) array, a {{frame: wrench}} mapping or a "
            f"function of time returning one, got shape {f_ext.shape}"
        )
    return f_ext


def check_controller(controller, method, control_period) -> None:
    if controller is not None and not callable(getattr(controller, "torque", None)):
        raise ValueError(
            "controller must be None, open-loop torques, a function tau(t) or "
            "tau(t, q, qd), or an object with a method torque(t, q, qd), got "
            f"{type(controller).__name__}"
        )
    sampled = bool(getattr(controller, "sampled", False))
    if sampled and method in ADAPTIVE_METHODS and control_period is None:
        raise ValueError(
            f"controller {type(controller).__name__} is sampled (it keeps state between "
            f"calls); with the adaptive method {method!r} give control_period= for a "
            "zero-order hold"
        )


def tolerances(o) -> tuple:
    """simulate's ``rtol``, ``atol`` and ``max_step`` (``o``: its options), each checked
    positive (``max_step`` may stay inf)."""
    return (
        positive_float(o.rtol, "rtol"),
        positive_float(o.atol, "atol"),
        positive_float(o.max_step, "max_step") if o.max_step != np.inf else np.inf,
    )
