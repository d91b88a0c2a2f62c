"""Simulation of the direct dynamic model with a controller in the loop.

The lectures' direct dynamic model ``q̈ = f_D(q, q̇, Γ)`` (seeds/001) "simulated by
integrator blocks": the state ``(q, q̇)`` is integrated in time with
``q̈ = forward_dynamics(q, q̇, τ)`` (the articulated body algorithm) and the torque ``τ``
from a controller (:mod:`robodyn.control`). :func:`compare_control` runs one desired
trajectory under computed-torque control with several models of the robot and tabulates
what each costs in tracking error and torque ("good compromises lead to a good
result").
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..dynamics import forward_dynamics, kinetic_energy, mass_matrix, potential_energy
from ..model import Model
from .control import _without_coulomb, as_dynamics

__all__ = [
    "LimitViolation",
    "SimulationResult",
    "choose_v_eps",
    "simulate",
]

FIXED_STEP_METHODS = ("rk4", "semi_implicit_euler")
ADAPTIVE_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
# Stable step on the negative real axis, h |λ| (RK4: 2.785; semi-implicit Euler's
# explicit velocity update: 2), and the fraction of it the automatic v_eps aims at.
_STABLE = {"rk4": 2.785, "semi_implicit_euler": 2.0}
_AUTO_V_EPS = 1e-3
_AUTO_MARGIN = 0.25


@dataclass(frozen=True)
class LimitViolation:
    """Where a joint left its limits during a simulation.

    ``quantity`` is ``"position"`` (``q`` outside ``[q_min, q_max]``, ``side`` ``"below"``
    or ``"above"``) or ``"velocity"`` (``|q̇|`` above ``velocity_limit``, side
    ``"above"``); ``limit`` the limit crossed, ``t_first`` / ``t_last`` the first and last
    sample times outside it (s), ``worst`` the extreme value reached (rad, m, rad/s,
    m/s) and ``fraction`` the fraction of samples outside.
    """

    joint: int
    name: str
    quantity: str
    side: str
    limit: float
    t_first: float
    t_last: float
    worst: float
    fraction: float


@dataclass(frozen=True)
class SimulationResult:
    """A simulated motion, sampled at ``t`` (N,) s.

    Attributes:
        t: sample times (N,), s; 0 to ``t_final``, spaced ``dt`` (the last interval may
            be shorter).
        q, qd, qdd: joint positions, velocities and accelerations (N, n) (rad, m, /s,
            /s²); ``qdd[k]`` is the direct model's acceleration at ``(t_k, q_k, qd_k,
            tau_k)``.
        tau: the joint torque applied at each sample (N, n), N·m or N; with a zero-order
            hold, the torque held from ``t_k`` on (the last sample: the torque held up
            to it).
        kinetic, potential: energies (N,) J (``robodyn.kinetic_energy`` /
            ``potential_energy`` of the simulated model, with its actuator terms when
            ``actuators``); ``energy = kinetic + potential``. NaN where the plant is a
            provider without a ``potential_energy`` method.
        method, dt, control_period, v_eps: how it was integrated (``control_period``
            ``None``: the controller was evaluated continuously, in every
            right-hand-side evaluation; ``v_eps``: the Coulomb regularisation velocity
            used, ``None`` where there was none or the law was exact).
        evaluations: calls of the direct dynamic model; ``controller_calls``: calls of
            ``controller.torque``.
        limit_violations: :class:`LimitViolation` records, one per joint and limit
            crossed (empty: the motion stayed within the limits).
        success, reason: the integrator's verdict (docs/conventions.md, "Results"):
            ``success`` True and ``reason`` ``"completed"`` when the motion reached
            ``t_final`` (a failed integration raises instead).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    energy: np.ndarray
    method: str
    dt: float
    control_period: float | None
    v_eps: float | None
    evaluations: int
    controller_calls: int
    limit_violations: tuple
    success: bool
    reason: str

    @property
    def energy_drift(self) -> float:
        """``max_k |E(t_k) − E(0)|`` (J)."""
        return float(np.max(np.abs(self.energy - self.energy[0])))

    @property
    def relative_energy_drift(self) -> float:
        """:attr:`energy_drift` over the largest kinetic energy of the run.

        The largest kinetic energy is the energy exchanged between T and U, a scale that
        does not depend on where U is zero; a run that never moves falls back to
        ``|E(0)|`` (or 1 J if that is 0).
        """
        scale = float(np.max(self.kinetic))
        if not scale > 0:
            scale = abs(float(self.energy[0])) or 1.0
        return self.energy_drift / scale


# --------------------------------------------------------------------------- validation


def _positive(value, name) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a positive number, got {value!r}") from None
    if not (math.isfinite(x) and x > 0):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return x


def _vector(value, n, name) -> np.ndarray:
    a = np.array(value, dtype=np.float64)
    if a.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} contains non-finite values (NaN or inf)")
    return np.ascontiguousarray(a)


def _plant(model, actuators):
    """(Model or None, provider or None, n)."""
    if isinstance(model, Model):
        return model, None, model.n
    provider = as_dynamics(model, actuators, "model")
    n = getattr(provider, "n", None)
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"model (a dynamics provider) must have an attribute n, got {n!r}")
    return None, provider, int(n)


def _has_coulomb(model: Model) -> bool:
    return bool(np.any(model.coulomb_pos > 0) or np.any(model.coulomb_neg > 0))


def _friction_rate(model: Model, q0) -> np.ndarray:
    """Per joint ``F_s (B⁻¹)_ii`` at q0 (1/s² per unit v_eps⁻¹): the regularised
    friction's linearised rate is this over v_eps."""
    binv = np.linalg.inv(mass_matrix(model, q0, actuators=True))
    return np.maximum(model.coulomb_pos, model.coulomb_neg) * np.diag(binv)


def choose_v_eps(model, q0, method: str, dt: float, v_eps="auto", actuators: bool = True):
    """The Coulomb regularisation velocity :func:`simulate` uses (``None``: none needed).

    ``v_eps="auto"``: ``1e-3`` (rad/s, m/s) for the adaptive methods; for the fixed-step
    ones the larger of ``1e-3`` and the value that puts the regularised friction's
    linearised rate ``F_s (B⁻¹)_ii(q0) / v_eps`` at a quarter of the method's stability
    bound ``h |λ| < 2.785`` (RK4) or ``2`` (semi-implicit Euler). A number is used as
    given (0: the exact, chattering ``sign`` law); a fixed step that the given value
    makes unstable raises a ``RuntimeWarning``.
    """
    if method not in FIXED_STEP_METHODS + ADAPTIVE_METHODS:
        raise ValueError(
            f"method must be one of {list(FIXED_STEP_METHODS + ADAPTIVE_METHODS)}, got {method!r}"
        )
    dt = _positive(dt, "dt")
    auto = isinstance(v_eps, str)
    if auto and v_eps != "auto":
        raise ValueError(f"v_eps must be 'auto', 0 or a positive velocity, got {v_eps!r}")
    if not auto:
        try:
            x = float(v_eps)
        except (TypeError, ValueError):
            raise ValueError(
                f"v_eps must be 'auto', 0 or a positive velocity, got {v_eps!r}"
            ) from None
        if not (math.isfinite(x) and x >= 0):
            raise ValueError(f"v_eps must be 'auto', 0 or a positive velocity, got {v_eps!r}")
    if not isinstance(model, Model) or not actuators or not _has_coulomb(model):
        return None
    if auto:
        if method not in _STABLE:
            return _AUTO_V_EPS
        rate = float(np.max(_friction_rate(model, q0)))
        return max(_AUTO_V_EPS, dt * rate / (_AUTO_MARGIN * _STABLE[method]))
    if x == 0:
        return None
    if method in _STABLE:
        hl = dt * float(np.max(_friction_rate(model, q0))) / x
        if hl > _STABLE[method]:
            warnings.warn(
                f"v_eps = {x:g} makes the regularised Coulomb friction unstable for "
                f"{method} at dt = {dt:g} (h|λ| = {hl:.3g} > {_STABLE[method]}): the motion "
                "will chatter; raise v_eps or lower dt",
                RuntimeWarning,
                stacklevel=3,
            )
    return x


# --------------------------------------------------------------------------- dynamics


def _accelerations(model, provider, actuators, v_eps, f_ext, counter):
    """``acc(t, q, qd, tau) -> q̈`` for the plant, counting calls in ``counter[0]``."""
    if provider is not None:

        def acc(t, q, qd, tau):
            counter[0] += 1
            b = provider.mass_matrix(q)
            return np.linalg.solve(b, tau - provider.nonlinear_effects(q, qd))

        return acc
    act = bool(actuators)
    fd_model = model if v_eps is None else _without_coulomb(model)
    cpos, cneg = model.coulomb_pos, model.coulomb_neg
    inv = 0.0 if v_eps is None else 1.0 / v_eps
    fext_fn = f_ext if callable(f_ext) else None
    fext_const = None if callable(f_ext) else f_ext
    if v_eps is None and f_ext is None:

        def acc(t, q, qd, tau):
            counter[0] += 1
            return forward_dynamics(fd_model, q, qd, tau, actuators=act)

        return acc

    def acc(t, q, qd, tau):
        counter[0] += 1
        if v_eps is not None:
            s = np.tanh(qd * inv)
            tau = tau - np.where(s > 0, cpos * s, cneg * s)
        f = fext_fn(t) if fext_fn is not None else fext_const
        return forward_dynamics(fd_model, q, qd, tau, f_ext=f, actuators=act)

    return acc


def _controller(controller, n, counter):
    if controller is None:
        zero = np.zeros(n)

        def torque(t, q, qd):
            return zero

        return torque
    method = controller.torque

    def torque(t, q, qd):
        counter[0] += 1
        tau = method(t, q, qd)
        if type(tau) is not np.ndarray or tau.dtype != np.float64 or tau.shape != (n,):
            tau = np.ascontiguousarray(tau, dtype=np.float64)
            if tau.shape != (n,):
                raise ValueError(
                    f"controller.torque(t, q, qd) must return shape ({n},), got {tau.shape}"
                )
        return tau

    return torque


# --------------------------------------------------------------------------- integrators


def _fixed_step(acc, torque, times, q0, qd0, method, every):
    steps = times.shape[0] - 1
    n = q0.shape[0]
    Q = np.empty((steps + 1, n))
    V = np.empty((steps + 1, n))
    A = np.empty((steps + 1, n))
    T = np.empty((steps + 1, n))
    q = q0.copy()
    v = qd0.copy()
    tau = None
    rk4 = method == "rk4"
    k = 0
    try:
        for k in range(steps):
            t = times[k]
            if k % every == 0:
                tau = torque(t, q, v)
            h = times[k + 1] - t
            a1 = acc(t, q, v, tau)
            Q[k] = q
            V[k] = v
            A[k] = a1
            T[k] = tau
            if rk4:
                hh = 0.5 * h
                th = t + hh
                v2 = v + hh * a1
                a2 = acc(th, q + hh * v, v2, tau)
                v3 = v + hh * a2
                a3 = acc(th, q + hh * v2, v3, tau)
                v4 = v + h * a3
                a4 = acc(t + h, q + h * v3, v4, tau)
                h6 = h / 6.0
                q = q + h6 * (v + 2.0 * (v2 + v3) + v4)
                v = v + h6 * (a1 + 2.0 * (a2 + a3) + a4)
            else:  # semi-implicit (symplectic) Euler: velocity first, then position
                v = v + h * a1
                q = q + h * v
    except ValueError as exc:  # a non-finite state: the explicit step diverged
        if np.isfinite(q).all() and np.isfinite(v).all():
            raise
        raise RuntimeError(
            f"simulate: the {method} integration diverged near t = {times[k]:.6g} s "
            f"(dt = {times[1] - times[0]:g} s); use a smaller dt or an adaptive method"
        ) from exc
    if tau is None:
        tau = torque(times[0], q, v)
    Q[steps] = q
    V[steps] = v
    T[steps] = tau
    A[steps] = acc(times[steps], q, v, tau)
    return Q, V, A, T, True, "fixed step"


def _adaptive_continuous(acc, torque, times, q0, qd0, method, rtol, atol, max_step):
    n = q0.shape[0]

    def rhs(t, y):
        q = y[:n]
        v = y[n:]
        return np.concatenate((v, acc(t, q, v, torque(t, q, v))))

    sol = solve_ivp(
        rhs,
        (times[0], times[-1]),
        np.concatenate((q0, qd0)),
        method=method,
        t_eval=times,
        rtol=rtol,
        atol=atol,
        max_step=max_step,
    )
    if sol.status != 0 or sol.y.shape[1] != times.shape[0]:
        raise RuntimeError(f"simulate: the integrator {method} failed: {sol.message}")
    Q = np.ascontiguousarray(sol.y[:n].T)
    V = np.ascontiguousarray(sol.y[n:].T)
    T = np.empty_like(Q)
    A = np.empty_like(Q)
    for k in range(times.shape[0]):
        T[k] = torque(times[k], Q[k], V[k])
        A[k] = acc(times[k], Q[k], V[k], T[k])
    return Q, V, A, T, True, sol.message


def _adaptive_held(acc, torque, times, q0, qd0, method, rtol, atol, max_step, every):
    n = q0.shape[0]
    count = times.shape[0]
    Q = np.empty((count, n))
    V = np.empty((count, n))
    A = np.empty((count, n))
    T = np.empty((count, n))
    y = np.concatenate((q0, qd0))
    message = ""
    for start in range(0, count - 1, every):
        stop = min(start + every, count - 1)
        tau = torque(times[start], y[:n].copy(), y[n:].copy())

        def rhs(t, z, tau=tau):
            v = z[n:]
            return np.concatenate((v, acc(t, z[:n], v, tau)))

        sol = solve_ivp(
            rhs,
            (times[start], times[stop]),
            y,
            method=method,
            t_eval=times[start : stop + 1],
            rtol=rtol,
            atol=atol,
            max_step=max_step,
        )
        if sol.status != 0:
            raise RuntimeError(
                f"simulate: the integrator {method} failed after t = {times[start]}: {sol.message}"
            )
        Q[start:stop] = sol.y[:n, :-1].T
        V[start:stop] = sol.y[n:, :-1].T
        T[start:stop] = tau
        y = sol.y[:, -1].copy()
        message = sol.message
    Q[-1] = y[:n]
    V[-1] = y[n:]
    T[-1] = T[-2] if count > 1 else torque(times[0], Q[0], V[0])
    for k in range(count):
        A[k] = acc(times[k], Q[k], V[k], T[k])
    return Q, V, A, T, True, message


def _limit_report(model, t, q, qd) -> tuple:
    if model is None:
        return ()
    out = []
    count = t.shape[0]
    for j in range(model.n):
        checks = (
            ("position", "below", q[:, j] < model.q_min[j], model.q_min[j], q[:, j], np.min),
            ("position", "above", q[:, j] > model.q_max[j], model.q_max[j], q[:, j], np.max),
            (
                "velocity",
                "above",
                np.abs(qd[:, j]) > model.velocity_limit[j],
                model.velocity_limit[j],
                np.abs(qd[:, j]),
                np.max,
            ),
        )
        for quantity, side, bad, limit, values, extreme in checks:
            if bad.any():
                idx = np.flatnonzero(bad)
                out.append(
                    LimitViolation(
                        joint=j,
                        name=model.joint_names[j],
                        quantity=quantity,
                        side=side,
                        limit=float(limit),
                        t_first=float(t[idx[0]]),
                        t_last=float(t[idx[-1]]),
                        worst=float(extreme(values[idx])),
                        fraction=idx.shape[0] / count,
                    )
                )
    return tuple(out)


# --------------------------------------------------------------------------- simulate


def simulate(
    model,
    controller,
    t_final: float,
    q0,
    qd0=None,
    *,
    method: str = "DOP853",
    dt: float = 1e-3,
    control_period: float | None = None,
    rtol: float = 1e-9,
    atol: float = 1e-9,
    max_step: float = np.inf,
    actuators: bool = True,
    f_ext=None,
    v_eps="auto",
) -> SimulationResult:
    """Integrate the direct dynamic model ``q̈ = f_D(q, q̇, τ)`` with a controller in the loop.

    The state ``(q, q̇)`` obeys ``q̇ = q̇``, ``q̈ = forward_dynamics(model, q, q̇, τ)``
    (the articulated body algorithm; rotor inertia, viscous and Coulomb friction and
    springs with ``actuators=True``) with ``τ = controller.torque(t, q, q̇)``.

    Integration (``method``):

    - an adaptive SciPy method (``"DOP853"`` default, ``"RK45"``, ``"RK23"``,
      ``"Radau"``, ``"BDF"``, ``"LSODA"``: :func:`scipy.integrate.solve_ivp` with
      ``rtol``, ``atol``, ``max_step``), the result sampled every ``dt`` from its dense
      output. Without ``control_period`` the controller is a continuous-time law,
      evaluated in every right-hand-side evaluation (it must be stateless: a
      ``sampled`` controller such as :class:`robodyn.control.PID` is refused); with
      ``control_period`` its torque is held (zero-order hold) and the integration
      restarts at every control instant, where τ jumps.
    - a fixed step ``dt``: ``"rk4"`` (classical Runge-Kutta, 4 dynamics calls a step) or
      ``"semi_implicit_euler"`` (``q̇ += dt q̈(q, q̇)``, then ``q += dt q̇``: one call a
      step, symplectic for separable systems). The controller is sampled every
      ``control_period`` (default ``dt``; a multiple of ``dt``) and its torque held:
      the controller-rate simulation of a digital controller.

    Coulomb friction: integrated with the regularised law ``F_s± tanh(q̇ / v_eps)``
    (:func:`robodyn.dynamics.friction.coulomb_torque`), continuous at rest so that the integrator
    does not chatter (the dynamics functions themselves use the exact ``sign``). A
    stuck joint then creeps at about ``v_eps · atanh(τ_load / F_s)``; sticking is stiff
    (rate ``F_s / (B v_eps)``), so with a small ``v_eps`` prefer ``"LSODA"``, ``"Radau"``
    or ``"BDF"`` (the 1-DOF arm held by friction: 2170 evaluations with LSODA, 152162
    with DOP853). ``v_eps="auto"`` (see :func:`choose_v_eps`): 1e-3 rad/s for the
    adaptive methods, larger if a fixed step needs it to stay stable (the 1-DOF arm at
    1 kHz: 0.091 rad/s, a creep of 0.07 rad/s); ``v_eps=0``: the exact ``sign`` law (it
    chatters). Frames and units of every quantity: ``docs/conventions.md``.

    Args:
        model: the plant: a :class:`robodyn.Model`, or a dynamics provider (e.g. a
            small-angle model or a look-up table), whose direct model is then
            ``q̈ = B(q)⁻¹ (τ − n(q, q̇))`` with its own friction law.
        controller: an object with ``torque(t, q, qd) -> (n,)`` (see
            :mod:`robodyn.control`), or ``None`` for zero torque. ``reset()`` is called
            first when it has one.
        t_final: duration (s), > 0; the simulation runs over ``[0, t_final]``.
        q0, qd0: initial positions and velocities (n,) (rad, m; rad/s, m/s); ``qd0``
            defaults to zero.
        method, dt, control_period, rtol, atol, max_step: see above (s for the times).
        actuators: as in the dynamics functions: include the drives (armature, friction,
            springs) or simulate the rigid bodies alone.
        f_ext: external wrenches on the robot, as ``forward_dynamics`` takes them (an
            (n, 6) body-frame array or ``{frame: (6,) world-aligned wrench}``), constant
            or a function of time ``f_ext(t)`` returning one.
        v_eps: the Coulomb regularisation velocity (rad/s, m/s), ``"auto"`` or 0.

    Returns:
        A :class:`SimulationResult`: ``t``, ``q``, ``qd``, ``qdd``, ``tau``, ``energy``
        (kinetic + potential) and the joint-limit violations.

    Raises:
        ValueError: a bad argument (named in the message). RuntimeError: the adaptive
        integrator failed, or a fixed step diverged (the state became non-finite).
    """
    plant_model, provider, n = _plant(model, actuators)
    t_final = _positive(t_final, "t_final")
    dt = _positive(dt, "dt")
    q0 = _vector(q0, n, "q0")
    qd0 = np.zeros(n) if qd0 is None else _vector(qd0, n, "qd0")
    if method not in FIXED_STEP_METHODS + ADAPTIVE_METHODS:
        raise ValueError(
            f"method must be one of {list(FIXED_STEP_METHODS + ADAPTIVE_METHODS)}, got {method!r}"
        )
    rtol = _positive(rtol, "rtol")
    atol = _positive(atol, "atol")
    max_step = _positive(max_step, "max_step") if max_step != np.inf else np.inf
    steps = math.ceil(t_final / dt - 1e-9)
    if steps > 50_000_000:
        raise ValueError(f"t_final / dt = {t_final / dt:.3g} steps is too many")
    times = np.minimum(np.arange(steps + 1) * dt, t_final)
    times[-1] = t_final
    every = None
    if control_period is not None:
        control_period = _positive(control_period, "control_period")
        ratio = control_period / dt
        every = round(ratio)
        if every < 1 or abs(ratio - every) > 1e-9 * max(1.0, ratio):
            raise ValueError(
                f"control_period ({control_period:g} s) must be a whole multiple of dt ({dt:g} s)"
            )
    if f_ext is not None and provider is not None:
        raise ValueError("f_ext needs a robodyn.Model as the plant, not a dynamics provider")
    if f_ext is not None and not callable(f_ext) and not isinstance(f_ext, Mapping):
        f_ext = np.asarray(f_ext, dtype=np.float64)
        if f_ext.shape != (n, 6) or not np.isfinite(f_ext).all():
            raise ValueError(
                f"f_ext must be a finite ({n}, 6) array, a {{frame: wrench}} mapping or a "
                f"function of time returning one, got shape {f_ext.shape}"
            )
    if controller is not None and not callable(getattr(controller, "torque", None)):
        raise ValueError(
            "controller must be None or an object with a method torque(t, q, qd), got "
            f"{type(controller).__name__}"
        )
    sampled = bool(getattr(controller, "sampled", False))
    if sampled and method in ADAPTIVE_METHODS and control_period is None:
        raise ValueError(
            f"controller {type(controller).__name__} is sampled (it keeps state between "
            f"calls); with the adaptive method {method!r} give control_period= for a "
            "zero-order hold"
        )
    used_v_eps = choose_v_eps(plant_model, q0, method, dt, v_eps, actuators)
    if controller is not None and callable(getattr(controller, "reset", None)):
        controller.reset()

    evaluations = [0]
    calls = [0]
    acc = _accelerations(plant_model, provider, actuators, used_v_eps, f_ext, evaluations)
    torque = _controller(controller, n, calls)
    if method in FIXED_STEP_METHODS:
        out = _fixed_step(acc, torque, times, q0, qd0, method, every or 1)
    elif every is None:
        out = _adaptive_continuous(acc, torque, times, q0, qd0, method, rtol, atol, max_step)
    else:
        out = _adaptive_held(acc, torque, times, q0, qd0, method, rtol, atol, max_step, every)
    Q, V, A, T, success, message = out

    if plant_model is not None:
        kin = kinetic_energy(plant_model, Q, V, actuators=actuators)
        pot = potential_energy(plant_model, Q, actuators=actuators)
        limits_model = plant_model
    else:
        kin = 0.5 * np.einsum("ki,kij,kj->k", V, provider.mass_matrix(Q), V)
        pot_fn = getattr(provider, "potential_energy", None)
        pot = (
            np.asarray(pot_fn(Q), dtype=np.float64)
            if callable(pot_fn)
            else np.full_like(kin, np.nan)
        )
        limits_model = getattr(provider, "model", None)
        if not isinstance(limits_model, Model):
            limits_model = None
    return SimulationResult(
        t=times,
        q=Q,
        qd=V,
        qdd=A,
        tau=T,
        kinetic=kin,
        potential=pot,
        energy=kin + pot,
        method=method,
        dt=dt,
        control_period=None if every is None else every * dt,
        v_eps=used_v_eps,
        evaluations=evaluations[0],
        controller_calls=calls[0],
        limit_violations=_limit_report(limits_model, times, Q, V),
        success=success,
        reason="completed" if success else message,
    )
