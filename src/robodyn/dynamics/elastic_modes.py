"""Resonance of the elastic-joint robot: the linearised free motion at rest.

Around a rest state ``(q, θ = elastic_equilibrium(q))`` of the reduced elastic-joint
model (:mod:`robodyn.dynamics.elastic`), without damping, friction or torque, the small
motions ``x = [δq; δθ]`` obey ``M ẍ + S x = 0`` with

    M = blockdiag(B(q), J_m),     S = [[K + ∂g/∂q + K_s, −K], [−K, K]]

(``B`` the bodies' inertia, ``∂g/∂q`` the gravity torque's Jacobian, the Hessian of the
potential energy, from :func:`robodyn.dynamics.derivatives.inverse_dynamics_derivatives`
at ``q̇ = q̈ = 0``; ``K_s`` the joint springs). Its modes solve ``S v = ω² M v``,
computed as the symmetric eigenproblem of ``L⁻¹ S L⁻ᵀ`` (``M = L Lᵀ``, Cholesky).

Without gravity and springs, ``S`` has the n-dimensional null space ``δθ = δq``: n zero
(rigid-body) modes and n elastic ones. For one joint, ``ω² = K (1/J_m + 1/I_link)``
(I_link the link's inertia about the axis).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate
from .crba import mass_matrix
from .derivatives import inverse_dynamics_derivatives
from .elastic import ElasticModel, _check_emodel

__all__ = ["ElasticModes", "resonance"]


@dataclass(frozen=True)
class ElasticModes:
    """The free vibration modes of an elastic-joint robot at rest at ``q``.

    Attributes (``...`` the leading shape of ``q``):
        eigenvalues: ω² (..., 2n) (rad²/s²), ascending; a negative value is an unstable
            (divergent) direction of the linearisation (e.g. an arm balanced upright).
        omega: (..., 2n) rad/s, ``sign(ω²) √|ω²|``, ascending: the natural angular
            frequencies (negative: the growth rate of an unstable direction).
        frequency: ``omega / 2π`` (..., 2n) Hz.
        shapes: (..., 2n, 2n) the mode shapes as columns, rows ``[δq (n); δθ (n)]``,
            mass-normalised (``shapesᵀ M shapes = I``).
        first: (...) rad/s, the lowest of the n elastic modes (``omega[..., n]``: the
            n largest; without gravity the other n are the zero rigid-body modes).
    """

    eigenvalues: np.ndarray
    omega: np.ndarray
    frequency: np.ndarray
    shapes: np.ndarray
    first: np.ndarray

    @property
    def first_frequency(self) -> np.ndarray:
        """:attr:`first` in Hz (...)."""
        return self.first / (2.0 * np.pi)


def _matrices(emodel: ElasticModel, qs: np.ndarray, gravity) -> tuple[np.ndarray, np.ndarray]:
    """(M, S) (count, 2n, 2n) at the rest states ``qs`` (count, n)."""
    m = emodel.rigid
    count, n = qs.shape
    zeros = np.zeros_like(qs)
    # ∂Γ/∂q at q̇ = q̈ = 0 with the actuators: ∂g/∂q + diag(K_s) (friction adds nothing).
    dq, _ = inverse_dynamics_derivatives(m, qs, zeros, zeros, gravity=gravity, actuators=True)
    k = np.diag(emodel.stiffness)
    mm = np.zeros((count, 2 * n, 2 * n))
    mm[:, :n, :n] = mass_matrix(m, qs, actuators=False)
    mm[:, n:, n:] = np.diag(emodel.motor_inertia)
    ss = np.zeros_like(mm)
    ss[:, :n, :n] = 0.5 * (dq + np.swapaxes(dq, 1, 2)) + k  # symmetric up to round-off
    ss[:, :n, n:] = -k
    ss[:, n:, :n] = -k
    ss[:, n:, n:] = k
    return mm, ss


def resonance(model: ElasticModel, q, *, gravity=None) -> ElasticModes:
    """The linearised free motion of the elastic-joint robot at rest at ``q``.

    Args:
        model: the :class:`~robodyn.dynamics.elastic.ElasticModel`.
        q: link positions (n,) or (..., n) (rad, m); the motors sit at
            :func:`~robodyn.dynamics.elastic.elastic_equilibrium` (the linearisation
            does not depend on θ: the transmission is linear).
        gravity: ``(3,)`` base-frame gravity (m/s²); ``None``: the model's; zeros to
            drop it (then the n lowest modes are zero).

    Returns:
        An :class:`ElasticModes` (module docstring for the equations). No damping and no
        friction enter.

    Raises:
        ValueError: a bad argument (named), or a state whose link inertia B(q) is
            singular (a joint whose subtree moves no mass).
    """
    emodel = _check_emodel(model, "resonance")
    qs, lead = _validate.state(emodel.rigid, q, "q")
    n = emodel.n
    mm, ss = _matrices(emodel, qs, gravity)
    try:
        low = np.linalg.cholesky(mm)
    except np.linalg.LinAlgError:
        raise ValueError(
            f"resonance: B(q) of model {emodel.name!r} is singular at q (a joint whose "
            f"subtree moves no mass: {list(emodel.rigid.massless_joints)})"
        ) from None
    eye = np.broadcast_to(np.eye(2 * n), mm.shape)
    linv = np.linalg.solve(low, eye)  # L⁻¹
    a = linv @ ss @ np.swapaxes(linv, 1, 2)
    lam, vec = np.linalg.eigh(0.5 * (a + np.swapaxes(a, 1, 2)))
    shapes = np.swapaxes(linv, 1, 2) @ vec  # L⁻ᵀ v: mass-normalised
    omega = np.sign(lam) * np.sqrt(np.abs(lam))
    return ElasticModes(
        eigenvalues=lam.reshape((*lead, 2 * n)),
        omega=omega.reshape((*lead, 2 * n)),
        frequency=(omega / (2.0 * np.pi)).reshape((*lead, 2 * n)),
        shapes=shapes.reshape((*lead, 2 * n, 2 * n)),
        first=omega[:, n].reshape(lead),
    )
