"""Joint-space controllers for the simulation loop, and the dynamics they may use.

A controller is any object with one method, ``torque(t, q, qd) -> tau``: time ``t``
(s), the measured joint positions ``q`` (n,) (rad, m) and velocities ``qd`` (n,)
(rad/s, m/s) in, the commanded joint torques ``tau`` (n,) (N·m, N) out. Two optional
members refine how :func:`robodyn.simulate` calls it: ``reset()`` (called once
before a run) and ``sampled = True`` (the controller keeps state between calls, as
:class:`PID` does, so it must be called at non-decreasing sample instants with its
torque held in between: a zero-order hold).

**Closed chains** (:class:`robodyn.closed.ClosedChain`): a controller measures the full
state (all the tree's joints) and commands the actuator torques ``(n_a,)``. :class:`PD`
and :class:`PID` act on the actuated joints when given ``joints=model.actuated`` (the
reference and gains are then ``(n_a,)``); :class:`GravityCompensatedPD` and
:class:`ComputedTorque` given a closed chain do so themselves, with its reduced
dynamics (:class:`~robodyn.simulation.closed_provider.ClosedChainDynamics`);
:class:`FeedForwardPD` refuses one (its feed-forward needs the reference's full state).

The controllers here follow a **reference**: a :class:`robodyn.trajectory.Trajectory`
(interpolated between its samples: see :class:`Reference`), a callable ``r(t) ->
(q_d, qd_d, qdd_d)``, or a set point ``q_d`` (n,) (then ``qd_d = qdd_d = 0``). Errors
are ``e = q_d − q`` and ``ė = qd_d − q̇``; gains are numbers or (n,) vectors (one per
joint, a diagonal gain matrix).

The model-based controllers take a **dynamics provider**: any object with the five
methods below, which mean what robodyn's functions of the same name mean for a model
(lectures: ``Γ = B(q) q̈ + C(q, q̇) q̇ + G(q) + F(q̇) + K (q − q_rest)``), each for one
state ``(n,)`` or a batch ``(..., n)``:

- ``mass_matrix(q) -> (..., n, n)``: B(q) (:func:`robodyn.mass_matrix`);
- ``nonlinear_effects(q, qd) -> (..., n)``: C(q, q̇) q̇ + G(q) (+ friction and springs)
  (:func:`robodyn.nonlinear_effects`);
- ``gravity_torque(q) -> (..., n)``: G(q), gravity alone (:func:`robodyn.gravity_torque`);
- ``spring_torque(q) -> (..., n)``: the joint springs K (q − q_rest), zero without the
  actuators (:func:`robodyn.identification.spring_torque`);
- ``inverse_dynamics(q, qd, qdd) -> (..., n)``: B(q) q̈ + nonlinear_effects(q, q̇)
  (:func:`robodyn.inverse_dynamics`).

The torque that holds a provider still at q is ``gravity_torque(q) + spring_torque(q)``
(= ``nonlinear_effects(q, 0)``): G is gravity, the spring is K, two terms as in the
torque report. The spring is its own method rather than hidden in G so that each
method means what the function of the same name means, and so that
:class:`GravityCompensatedPD` states what it compensates.

A :class:`robodyn.Model` is turned into one by :class:`ModelDynamics` (done
automatically by :func:`as_dynamics`); simplified models
(:func:`robodyn.simplified` returns a Model, :func:`robodyn.small_angle`
a provider) and look-up tables (:func:`robodyn.lookup_table`) are used the same
way. An elastic-joint model (:class:`robodyn.dynamics.elastic.ElasticModel`) given to a
model-based controller is used through its stiff-structure model ``model.rigid``: the
model a designer who neglects the transmissions' elasticity would use. Nothing checks
that a provider is exact: a controller given a wrong model simply
controls worse, which is the point of :func:`robodyn.compare_control`.
"""

from __future__ import annotations

import numpy as np

from ..closed.chain import is_closed
from ..dynamics.elastic import ElasticModel
from ..dynamics.friction import coulomb_torque, passive_torque
from ..motion.trajectory import Trajectory
from .closed_provider import ClosedChainDynamics, _joints, _measured
from .providers import ModelDynamics, _provider_n, as_dynamics

__all__ = [
    "PD",
    "PID",
    "ClosedChainDynamics",
    "ComputedTorque",
    "FeedForwardPD",
    "GravityCompensatedPD",
    "ModelDynamics",
    "Reference",
    "as_dynamics",
    "coulomb_torque",
    "passive_torque",
]

# --------------------------------------------------------------------------- references


# The quintic Hermite bases on [0, 1], weights of (p0, v0, a0, a1, v1, p1) (v and a scaled
# to the unit interval), as polynomial coefficients of s⁰..s⁵: _HERMITE[d] for the d-th
# derivative in s.
_H = np.array(
    [
        [1, 0, 0, -10, 15, -6],
        [0, 1, 0, -6, 8, -3],
        [0, 0, 0.5, -1.5, 1.5, -0.5],
        [0, 0, 0, 0.5, -1, 0.5],
        [0, 0, 0, -4, 7, -3],
        [0, 0, 0, 10, -15, 6],
    ]
)
_D = np.diag(np.arange(1.0, 6.0), 1)  # d/ds on coefficient vectors: c'_k = (k + 1) c_{k+1}
_HERMITE = np.stack([_H, _H @ _D.T, _H @ _D.T @ _D.T])  # (3, 6 bases, 6 powers)
_POWERS = np.arange(6.0)


class Reference:
    """A desired motion ``r(t) -> (q_d, qd_d, qdd_d)``, each (n,).

    Built from a :class:`~robodyn.trajectory.Trajectory` (samples ``t_k``): between
    samples ``q_d`` is the quintic Hermite interpolant of ``(q, q̇, q̈)`` at the two
    samples, ``qd_d`` and ``qdd_d`` its exact derivatives (so the three are consistent,
    the reference a C² motion, exact for polynomials up to degree 5, error O(h⁶));
    before the first sample the first is held, after the last the last. From a
    callable ``f(t)`` returning the three arrays, or from a set point ``q_d`` (n,) with
    zero velocity and acceleration.
    """

    def __init__(self, reference, *, name: str = "reference"):
        self._traj = None
        self._fn = None
        if isinstance(reference, Trajectory):
            t = np.asarray(reference.t, dtype=np.float64)
            if t.shape[0] < 1 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
                raise ValueError(f"{name}: trajectory times must be finite and increasing")
            self._traj = (
                t,
                np.ascontiguousarray(reference.q, dtype=np.float64),
                np.ascontiguousarray(reference.qd, dtype=np.float64),
                np.ascontiguousarray(reference.qdd, dtype=np.float64),
            )
            self.n = reference.q.shape[1]
            _, q, qd, qdd = self._traj
            h = np.diff(t)[:, None]
            # Per segment the Hermite data (p0, h v0, h² a0, h² a1, h v1, p1): (K − 1, 6, n).
            self._segments = np.stack(
                [q[:-1], h * qd[:-1], h * h * qdd[:-1], h * h * qdd[1:], h * qd[1:], q[1:]],
                axis=1,
            )
        elif callable(reference):
            self._fn = reference
            out = self._call(0.0, name)
            self.n = out[0].shape[0]
        else:
            qd = np.asarray(reference, dtype=np.float64)
            if qd.ndim != 1 or qd.shape[0] < 1 or not np.isfinite(qd).all():
                raise ValueError(
                    f"{name} must be a Trajectory, a callable t -> (q, qd, qdd) or a finite "
                    f"set point of shape (n,), got {reference!r}"
                )
            self.n = qd.shape[0]
            self._const = (qd.copy(), np.zeros(self.n), np.zeros(self.n))

    def _call(self, t, name="reference"):
        out = self._fn(t)
        try:
            q, qd, qdd = (np.asarray(x, dtype=np.float64) for x in out)
        except (TypeError, ValueError):
            raise ValueError(f"{name}(t) must return three arrays (q, qd, qdd)") from None
        if q.ndim != 1 or q.shape != qd.shape or q.shape != qdd.shape:
            raise ValueError(
                f"{name}(t) must return three arrays of shape (n,), got "
                f"{q.shape}, {qd.shape}, {qdd.shape}"
            )
        return q, qd, qdd

    def __call__(self, t: float):
        """``(q_d, qd_d, qdd_d)`` at time ``t`` (s)."""
        if self._traj is None:
            return self._call(t) if self._fn is not None else self._const
        ts, q, qd, qdd = self._traj
        last = ts.shape[0] - 1
        if t <= ts[0] or last == 0:
            return q[0], qd[0], qdd[0]
        if t >= ts[last]:
            return q[last], qd[last], qdd[last]
        k = int(np.searchsorted(ts, t, side="right")) - 1
        h = ts[k + 1] - ts[k]
        s = (t - ts[k]) / h
        out = (_HERMITE @ s**_POWERS) @ self._segments[k]  # value, d/ds, d²/ds²
        return out[0], out[1] / h, out[2] / (h * h)

    def sample(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The reference at each of the times ``t`` (N,): three (N, n) arrays."""
        rows = [self(float(tk)) for tk in np.asarray(t, dtype=np.float64).reshape(-1)]
        return tuple(np.array([r[i] for r in rows]).reshape(-1, self.n) for i in range(3))


def _numbers(value, n, name, what) -> np.ndarray:
    """``value`` as a float64 (n,) array: a number spread over the joints, or n numbers;
    bools, strings and non-numbers are refused by name."""
    if np.ndim(value) == 0:
        if isinstance(value, (bool, np.bool_, str, bytes)):
            raise ValueError(f"{name} must be {what}, got {value!r}")
        try:
            return np.full(n, float(value))
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be {what}, got {value!r:.80}") from None
    try:
        raw = np.asarray(value)
        g = raw.astype(np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be {what}, got {value!r:.80}") from None
    if raw.dtype.kind not in "iuf":
        raise ValueError(f"{name} must be {what}, got an array of {raw.dtype}")
    if g.shape != (n,):
        raise ValueError(f"{name} must be a number or have shape ({n},), got shape {g.shape}")
    return g


def _gain(value, n, name) -> np.ndarray:
    """A gain (n,): finite and >= 0, given as one number or per joint."""
    g = _numbers(value, n, name, "a number >= 0 or one per joint")
    if not np.isfinite(g).all() or np.any(g < 0):
        raise ValueError(f"{name} must be finite and >= 0, got {g}")
    return g


def _model_based(controller, model, kp, kd, reference, actuators) -> None:
    """Set a model-based controller's provider, joint count, reference and PD gains.

    A closed chain's provider is :class:`ClosedChainDynamics` and the controller acts on
    its actuated joints (``controller.joints``); otherwise on all (``joints`` None). An
    elastic-joint model (:class:`robodyn.dynamics.elastic.ElasticModel`) is designed
    for with its stiff-structure model ``model.rigid`` (bodies plus rotor inertia,
    friction and springs: what a designer who neglects the transmissions' elasticity
    would use).
    """
    if isinstance(model, ElasticModel):
        model = model.rigid
    if is_closed(model):
        controller.dynamics = ClosedChainDynamics(model, actuators=actuators)
        controller.joints = model.actuated
    else:
        controller.dynamics = as_dynamics(model, actuators=actuators)
        controller.joints = None
    controller.n = _provider_n(controller.dynamics, "model")
    controller.reference = _reference_for(reference, controller.n)
    controller.kp = _gain(kp, controller.n, "kp")
    controller.kd = _gain(kd, controller.n, "kd")


def _reference_for(reference, n=None) -> Reference:
    ref = reference if isinstance(reference, Reference) else Reference(reference)
    if n is not None and ref.n != n:
        raise ValueError(f"reference has {ref.n} joints but the model has {n}")
    return ref


# --------------------------------------------------------------------------- controllers


class PD:
    """Proportional-derivative control: ``τ = K_p (q_d − q) + K_d (qd_d − q̇)``.

    Args:
        kp: stiffness gains (N·m/rad, N/m), a number or (n,).
        kd: damping gains (N·m·s/rad, N·s/m), a number or (n,).
        reference: the desired motion (see :class:`Reference`).
        joints: None (act on every joint), or the indices of the measured state's
            entries the controller acts on (``model.actuated`` for a closed chain); the
            reference, gains and torque then have one entry per index.
    """

    def __init__(self, kp, kd, reference, *, joints=None):
        self.reference = _reference_for(reference)
        self.n = self.reference.n
        self.joints = _joints(joints)
        self._check_joints()
        self.kp = _gain(kp, self.n, "kp")
        self.kd = _gain(kd, self.n, "kd")

    def _check_joints(self):
        if self.joints is not None and self.joints.shape[0] != self.n:
            raise ValueError(
                f"reference has {self.n} joints but joints= selects {self.joints.shape[0]}"
            )

    def torque(self, t, q, qd) -> np.ndarray:
        """Commanded torque (n,) at time t (s) for the measured state (q, q̇)."""
        qr, qdr, _ = self.reference(t)
        q, qd = _measured(self.joints, q, qd)
        return self.kp * (qr - q) + self.kd * (qdr - qd)


class PID:
    """Discrete PID: ``τ_k = K_p e_k + K_i I_k + K_d ė_k``, ``I_k = I_{k−1} + e_k Δt_k``.

    The integral ``I`` of the position error is kept between calls (backward rectangle
    rule over the actual sample intervals ``Δt_k = t_k − t_{k−1}``, ``I_0 = 0``), so the
    controller is ``sampled``: the simulation calls it once per control period and holds
    its torque.
    ``reset()`` clears the integral; ``integral_limit`` (rad·s, m·s; number or (n,))
    clamps it (anti wind-up), ``inf`` by default.

    Args:
        kp, ki, kd: gains, numbers or (n,): N·m/rad, N·m/(rad·s), N·m·s/rad.
        reference: the desired motion (see :class:`Reference`).
        joints: the joints acted on, as for :class:`PD`.
    """

    sampled = True
    _check_joints = PD._check_joints

    def __init__(self, kp, ki, kd, reference, *, integral_limit=np.inf, joints=None):
        self.reference = _reference_for(reference)
        self.n = self.reference.n
        self.joints = _joints(joints)
        self._check_joints()
        self.kp = _gain(kp, self.n, "kp")
        self.ki = _gain(ki, self.n, "ki")
        self.kd = _gain(kd, self.n, "kd")
        lim = _numbers(integral_limit, self.n, "integral_limit", "a number > 0 (inf: none)")
        if np.any(np.isnan(lim)) or np.any(lim <= 0):
            raise ValueError(f"integral_limit must be > 0, a number or ({self.n},), got {lim}")
        self.integral_limit = lim
        self.reset()

    def reset(self) -> None:
        """Clear the integral and the time of the last sample."""
        self.integral = np.zeros(self.n)
        self._t_last = None

    def torque(self, t, q, qd) -> np.ndarray:
        """Commanded torque (n,); call at non-decreasing times (one call per sample)."""
        qr, qdr, _ = self.reference(t)
        q, qd = _measured(self.joints, q, qd)
        e = qr - q
        if self._t_last is not None:
            if t < self._t_last:
                raise ValueError(
                    f"PID.torque called at t = {t} after t = {self._t_last}; a PID keeps an "
                    "integral and needs non-decreasing sample times (call reset() to restart)"
                )
            self.integral = np.clip(
                self.integral + e * (t - self._t_last), -self.integral_limit, self.integral_limit
            )
        self._t_last = t
        return self.kp * e + self.ki * self.integral + self.kd * (qdr - qd)


class GravityCompensatedPD:
    """PD plus the model's holding torque at the measured q:
    ``τ = K_p e + K_d ė + Ĝ(q) + K̂ (q − q_rest)``.

    The compensated term is the gradient of the potential energy, gravity and joint
    springs both (the provider's ``gravity_torque`` plus ``spring_torque``): exact
    compensation makes a set point globally asymptotically stable for any positive
    gains (Takegaki & Arimoto 1981, doi:10.1115/1.3139651).

    Args:
        model: a :class:`robodyn.Model` or a dynamics provider (an ElasticModel: its
            ``rigid``).
        kp, kd: gains as for :class:`PD`.
        reference: the desired motion.
        actuators: used when ``model`` is a Model (see :class:`ModelDynamics`).
    """

    def __init__(self, model, kp, kd, reference, *, actuators: bool = True):
        _model_based(self, model, kp, kd, reference, actuators)

    def torque(self, t, q, qd) -> np.ndarray:
        """Commanded torque (n,)."""
        qr, qdr, _ = self.reference(t)
        hold = self.dynamics.gravity_torque(q) + self.dynamics.spring_torque(q)
        q, qd = _measured(self.joints, q, qd)
        return self.kp * (qr - q) + self.kd * (qdr - qd) + hold


class ComputedTorque:
    """Computed-torque (inverse-dynamics) control with the model the user gives it.

    ``τ = B̂(q) (qdd_d + K_d ė + K_p e) + n̂(q, q̇)``, evaluated as one call
    ``inverse_dynamics(q, q̇, qdd_d + K_d ė + K_p e)`` of the provider. With an exact
    model the closed loop is the linear, decoupled ``ë + K_d ė + K_p e = 0`` (critically
    damped for ``K_d = 2 √K_p``); a simplified, tabulated or wrong model leaves a
    residual that the PD part must reject.

    Args:
        model: a :class:`robodyn.Model`, a simplified Model, a
            :class:`robodyn.LookupTable`, a small-angle model or any provider.
        kp: acceleration gains per unit error (1/s²), a number or (n,).
        kd: acceleration gains per unit velocity error (1/s), a number or (n,).
        reference: the desired motion.
        actuators: used when ``model`` is a Model (see :class:`ModelDynamics`).
    """

    def __init__(self, model, kp, kd, reference, *, actuators: bool = True):
        _model_based(self, model, kp, kd, reference, actuators)

    def torque(self, t, q, qd) -> np.ndarray:
        """Commanded torque (n,)."""
        qr, qdr, qddr = self.reference(t)
        qm, qdm = _measured(self.joints, q, qd)
        v = qddr + self.kd * (qdr - qdm) + self.kp * (qr - qm)
        if self.joints is not None:  # a closed chain: v is the actuated acceleration
            return self.dynamics.actuated_inverse_dynamics(q, qd, v)
        return self.dynamics.inverse_dynamics(q, qd, v)


class FeedForwardPD:
    """The a-priori torques of the desired motion plus PD: ``τ = τ̂_d(t) + K_p e + K_d ė``.

    ``τ̂_d = inverse_dynamics(q_d, qd_d, qdd_d)`` of the given model along the
    reference (the lectures' "couple a priori"), computed at each call; the feedback
    acts on the measured state only through the PD terms.

    Args:
        model: a :class:`robodyn.Model` or a dynamics provider (an ElasticModel: its
            ``rigid``).
        kp, kd: gains as for :class:`PD` (N·m/rad, N·m·s/rad).
        reference: the desired motion.
        actuators: used when ``model`` is a Model (see :class:`ModelDynamics`).
    """

    def __init__(self, model, kp, kd, reference, *, actuators: bool = True):
        if is_closed(model):
            raise ValueError(
                f"FeedForwardPD does not support closed chains ({model.name!r}): its "
                "feed-forward needs the reference's full state; use ComputedTorque, or "
                "PD(..., joints=model.actuated) plus torques precomputed with "
                "robodyn.closed.inverse_dynamics on robodyn.closed.assemble(...) states"
            )
        _model_based(self, model, kp, kd, reference, actuators)

    def torque(self, t, q, qd) -> np.ndarray:
        """Commanded torque (n,)."""
        qr, qdr, qddr = self.reference(t)
        ff = self.dynamics.inverse_dynamics(qr, qdr, qddr)
        return ff + self.kp * (qr - q) + self.kd * (qdr - qd)
