"""Friction and spring torques of the actuators, in NumPy, for whole trajectories.

The same laws the compiled kernels apply joint by joint (``dynamics/_actuators.py``),
with an optional ``tanh`` regularisation of the Coulomb term for integrators.
"""

from __future__ import annotations

import numpy as np

from ..model import Model

__all__ = ["coulomb_torque", "passive_torque"]


def coulomb_torque(model: Model, qd, *, v_eps: float | None = None) -> np.ndarray:
    """Coulomb (dry) friction torque ``(..., n)`` of the model's actuators at velocities qd.

    ``v_eps=None`` (or 0): the exact law of the dynamics functions, ``+F_s+`` for
    ``q̇ > 0``, ``−F_s−`` for ``q̇ < 0`` and 0 at ``q̇ = 0``. ``v_eps > 0`` (rad/s or m/s):
    the regularised law ``F_s± tanh(q̇ / v_eps)`` (``F_s+`` where ``q̇ > 0``, ``F_s−``
    where ``q̇ < 0``): continuous, within 1 % of the exact value for ``|q̇| > 2.65
    v_eps``, and a viscous slope ``F_s / v_eps`` around rest.
    """
    v = np.asarray(qd, dtype=np.float64)
    if v.shape[-1:] != (model.n,):
        raise ValueError(f"qd must have shape (..., {model.n}), got {v.shape}")
    if v_eps is None or v_eps == 0:
        s = np.sign(v)
    else:
        if not (np.isfinite(v_eps) and v_eps > 0):
            raise ValueError(f"v_eps must be None or a positive velocity, got {v_eps!r}")
        s = np.tanh(v / v_eps)
    return np.where(s > 0, model.coulomb_pos * s, model.coulomb_neg * s)


def passive_torque(model: Model, q, qd, *, v_eps: float | None = None) -> np.ndarray:
    """Actuator torque ``(..., n)`` that opposes motion: viscous, Coulomb and spring.

    ``F_v q̇ + F_s(q̇) + K (q − q_rest)`` with the Coulomb term of :func:`coulomb_torque`
    (exact sign for ``v_eps=None``, ``tanh`` regularised otherwise); joint side
    (N·m or N).
    """
    q = np.asarray(q, dtype=np.float64)
    v = np.asarray(qd, dtype=np.float64)
    if q.shape != v.shape:
        raise ValueError(f"q and qd must have the same shape, got {q.shape} and {v.shape}")
    return (
        model.viscous * v
        + model.stiffness * (q - model.rest)
        + coulomb_torque(model, v, v_eps=v_eps)
    )
