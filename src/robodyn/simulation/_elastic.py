"""robodyn.simulate for an elastic-joint model (robodyn.dynamics.elastic.ElasticModel).

The state is the link and motor coordinates together, ``x = [q; θ]`` (2n,) and
``ẋ = [q̇; θ̇]``, stepped by the general path's integrators (``_integrators``: the
adaptive SciPy methods, fixed-step rk4 and semi-implicit Euler; no compiled loop) with
``ẍ = elastic_forward_dynamics(...)``. The controller sees the motor or the link
coordinates (``feedback``) and commands the joint-side motor torque τ (or Γ_m with
``input="motor"``, τ = N Γ_m).
"""

from __future__ import annotations

import numpy as np

from .._fastpath import STATE_BOUND
from .._validate import positive_float
from ..dynamics.elastic import (
    ElasticModel,
    elastic_energy,
    elastic_equilibrium,
    transmission_torque,
)
from ..dynamics.elastic import elastic_forward_dynamics as _efd
from . import _inputs, _rollouts
from ._arguments import check_controller, hold_every, time_grid, vector
from ._arguments import tolerances as checked_tolerances
from ._integrators import Diverged, _finite, _in_range, controller_torque
from .regularisation import _given_v_eps, check_method, v_eps_for_rate
from .result import SimulationResult, limit_report

FEEDBACKS = ("motor", "link")


def check_feedback(feedback, model) -> str:
    """``feedback`` checked: ``"motor"`` or ``"link"``; a rigid plant takes only the default."""
    if not isinstance(feedback, str) or feedback not in FEEDBACKS:
        raise ValueError(f"feedback must be 'motor' or 'link', got {feedback!r}")
    if feedback != "motor" and not isinstance(model, ElasticModel):
        raise ValueError(
            f"feedback={feedback!r} needs an elastic-joint model (ElasticModel) as the plant: "
            "a rigid model has one coordinate per joint; leave feedback at its default"
        )
    return feedback


def _initial(emodel: ElasticModel, q0, qd0) -> tuple[np.ndarray, np.ndarray]:
    """(x0, v0) (2n,): q0 (n,) with the motors at elastic_equilibrium, or (2n,) [q; θ];
    qd0 None (rest), (n,) (the motors move with the links) or (2n,)."""
    n = emodel.n
    size = np.shape(q0)[-1:] if np.ndim(q0) == 1 else None
    if size == (2 * n,):
        x0 = vector(q0, 2 * n, "q0")
    else:
        if size != (n,):
            raise ValueError(
                f"q0 must have shape ({n},) (the links) or ({2 * n},) ([q; θ]) for the "
                f"elastic model {emodel.name!r}, got shape {np.shape(q0)}"
            )
        q = vector(q0, n, "q0")
        x0 = np.concatenate((q, elastic_equilibrium(emodel, q)))
    if qd0 is None:
        return x0, np.zeros(2 * n)
    if np.ndim(qd0) == 1 and np.shape(qd0) == (2 * n,):
        return x0, vector(qd0, 2 * n, "qd0")
    if np.ndim(qd0) != 1 or np.shape(qd0) != (n,):
        raise ValueError(
            f"qd0 must have shape ({n},) or ({2 * n},) for the elastic model "
            f"{emodel.name!r}, got shape {np.shape(qd0)}"
        )
    v = vector(qd0, n, "qd0")
    return x0, np.concatenate((v, v))


def elastic_v_eps(emodel: ElasticModel, *, method: str, dt: float, v_eps="auto"):
    """The Coulomb regularisation velocity on θ̇ (None: none), as ``choose_v_eps``
    chooses it for a rigid model, with the motor's rate ``F_s / J_m`` for ``F_s B⁻¹``."""
    x = _given_v_eps(v_eps)
    m = emodel.rigid
    fs = np.maximum(m.coulomb_pos, m.coulomb_neg)
    if not np.any(fs > 0):
        return None
    rate = lambda: float(np.max(fs / emodel.motor_inertia))  # noqa: E731
    return v_eps_for_rate(x, rate, method=method, dt=dt)


def _accelerations(emodel: ElasticModel, v_eps, counter):
    """``acc(t, x, v, tau) -> ẍ`` (2n,) = [q̈; θ̈], counting calls in ``counter[0]``."""
    n = emodel.n

    def acc(t, x, v, tau):
        counter[0] += 1
        try:
            qdd, thdd = _efd(emodel, x[:n], v[:n], x[n:], v[n:], tau, v_eps=v_eps)
        except ValueError:  # a state, or the spring's torque, out of range: diverged
            twist = transmission_torque(emodel, x[:n], v[:n], x[n:], v[n:])
            if _finite(x, v) and _in_range(twist, STATE_BOUND):
                raise
            raise Diverged(t) from None
        return np.concatenate((qdd, thdd))

    return acc


def _controller(emodel: ElasticModel, controller, times, every, o):
    """The checked controller (open-loop rows, a function, motor-side input wrapped)."""
    n = emodel.n
    controller = _rollouts.open_loop(
        _inputs.as_controller(controller, n), n, _rollouts.instants(times.shape[0] - 1, every)
    )
    check_controller(controller, o.method, o.control_period)
    if _inputs.check_input(o.input) == "motor":
        controller = _inputs.motor_side(controller, emodel.rigid.gear_ratio)
    if controller is not None and callable(getattr(controller, "reset", None)):
        controller.reset()
    return controller


def _feedback_torque(controller, n, feedback, calls):
    """``torque(t, x, v) -> τ`` (n,): the controller fed the motor or the link coordinates."""
    torque = controller_torque(controller, n, calls)
    lo = n if feedback == "motor" else 0

    def feed(t, x, v):
        return torque(t, x[lo : lo + n], v[lo : lo + n])

    return feed


def _check_options(o) -> None:
    """Refuse simulate's options that an elastic model does not take."""
    if o.f_ext is not None:
        raise ValueError("f_ext is not supported for an elastic-joint model (ElasticModel)")
    if not o.actuators:
        raise ValueError(
            "actuators=False is not supported for an elastic-joint model: its motors are "
            "its second half; simulate emodel.rigid for the rigid bodies alone"
        )


def simulate_elastic(emodel, controller, t_final, q0, qd0, o, keep, integrate):
    """simulate() for an ElasticModel (``o``: simulate's options; ``integrate``:
    integration's ``_integrate``). Returns a SimulationResult (link and motor series)."""
    _check_options(o)
    if _rollouts.batch_size(None, controller, q0, qd0) is not None:
        raise ValueError("simulate: batches of rollouts are not supported for an ElasticModel")
    n = emodel.n
    t_final = positive_float(t_final, "t_final")
    dt = positive_float(o.dt, "dt")
    x0, v0 = _initial(emodel, q0, qd0)
    check_method(o.method)
    tolerances = checked_tolerances(o)
    times = time_grid(t_final, dt)
    every = hold_every(o.control_period, dt)
    ctrl = _controller(emodel, controller, times, every, o)
    v_eps = elastic_v_eps(emodel, method=o.method, dt=dt, v_eps=o.v_eps)
    evaluations, calls = [0], [0]
    acc = _accelerations(emodel, v_eps, evaluations)
    torque = _feedback_torque(ctrl, n, o.feedback, calls)
    X, V, A, T, ok, message = integrate(acc, torque, times, x0, v0, o.method, every, tolerances)
    idx = _rollouts.kept_samples(keep, times.shape[0] - 1)
    X, V, A, T, t = X[idx], V[idx], A[idx], T[idx], times[idx]
    q, th, qd, thd = X[:, :n], X[:, n:], V[:, :n], V[:, n:]
    e = elastic_energy(emodel, q, qd, th, thd)
    return SimulationResult(
        t=t, q=q, qd=qd, qdd=A[:, :n], tau=T, kinetic=e.kinetic, potential=e.potential,
        energy=e.energy, method=o.method, dt=dt,
        control_period=None if every is None else every * dt, v_eps=v_eps,
        evaluations=evaluations[0], controller_calls=calls[0],
        limit_violations=limit_report(emodel.rigid, t, q, qd),
        success=ok, reason="completed" if ok else message,
        motor_q=th, motor_qd=thd, motor_qdd=A[:, n:],
    )  # fmt: skip
