"""Simulation of the direct dynamic model with a controller in the loop.

The lectures' direct dynamic model ``q̈ = f_D(q, q̇, Γ)`` (seeds/001) "simulated by
integrator blocks": the state ``(q, q̇)`` is integrated in time with
``q̈ = forward_dynamics(q, q̇, τ)`` (the articulated body algorithm) and the torque ``τ``
from a controller (:mod:`robodyn.simulation.control`). This module checks the arguments
and assembles the result; the integrators are in ``_integrators``, the Coulomb
regularisation in :mod:`.regularisation`, the result type in :mod:`.result`.

A closed chain (:class:`robodyn.closed.ClosedChain`) is simulated on its full state
(all the tree's joints) with the reduced direct model and Baumgarte's drift
stabilisation (:func:`simulate`'s ``baumgarte``); its controller returns the actuator
torques.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from .._fastpath import STATE_BOUND
from .._validate import positive_float
from ..closed.constraints import closure_residual
from ..closed.dynamics import _baumgarte
from ..dynamics import kinetic_energy, potential_energy
from ..dynamics.elastic import ElasticModel
from ..model import Model
from . import _compiled_plan, _elastic, _inputs, _rollouts
from ._arguments import (
    check_controller,
    closed_start,
    external,
    hold_every,
    plant,
    time_grid,
    torque_hint,
    vector,
)
from ._arguments import tolerances as checked_tolerances
from ._integrators import (
    BecameSingular,
    Diverged,
    accelerations,
    adaptive_continuous,
    adaptive_held,
    closed_accelerations,
    controller_torque,
    first_divergence,
    fixed_step,
)
from .regularisation import (
    ADAPTIVE_METHODS,
    FIXED_STEP_METHODS,
    check_method,
    choose_v_eps,
)
from .result import LimitViolation, SimulationResult, limit_report

__all__ = [
    "ADAPTIVE_METHODS",
    "FIXED_STEP_METHODS",
    "LimitViolation",
    "SimulationResult",
    "choose_v_eps",
    "simulate",
]

# simulate's default Baumgarte rate for closed chains (1/s, α = β: critically damped
# closure error, time constant 0.1 s). Measured on the test four-bar (10 s of free
# motion, DOP853, rtol = atol = 1e-9): closure residual 8.2e-9 m without, 1.4e-10 m with
# 10 (2.2e-10 with 5, 2.4e-10 with 20, 8.4e-10 with 40), for 5 % more evaluations
# (13187 -> 13820; 200 1/s made the run 5x dearer): fast enough to hold the loop,
# slow enough to add no stiffness against the mechanism's own motion.
DEFAULT_BAUMGARTE = 10.0


# --------------------------------------------------------------------------- running


def _integrate(acc, torque, times, q0, qd0, method, every, tolerances):
    """Run the chosen integrator; a divergence raises ``RuntimeError`` with the time."""
    dt = times[1] - times[0] if times.shape[0] > 1 else times[0]
    try:
        if method in FIXED_STEP_METHODS:
            out = fixed_step(acc, torque, times, q0, qd0, method, every or 1)
        elif every is None:
            out = adaptive_continuous(acc, torque, times, q0, qd0, method, *tolerances)
        else:
            out = adaptive_held(acc, torque, times, q0, qd0, method, *tolerances, every)
        t_bad = first_divergence(times, out[0], out[1])
        if t_bad is not None:
            raise Diverged(t_bad)
    except Diverged as exc:
        advice = (
            f" (dt = {dt:g} s); use a smaller dt or an adaptive method"
            if method in FIXED_STEP_METHODS
            else "; check the model and the controller's gains"
        )
        if isinstance(exc, BecameSingular):
            raise RuntimeError(
                f"simulate: the direct model became singular near t = {exc.t:.6g} s, the "
                f"state grown to |q| up to {exc.q_max:.3g} and |q̇| up to {exc.qd_max:.3g}: "
                f"the {method} integration has likely diverged{advice} ({exc.reason})"
            ) from None
        raise RuntimeError(
            f"simulate: the {method} integration diverged near t = {exc.t:.6g} s (the state "
            f"became non-finite or exceeded ±{STATE_BOUND:g}){advice}"
        ) from None
    return out


def _energies(plant_model, provider, Q, V, actuators):
    """(kinetic, potential, the model whose limits apply or None)."""
    if plant_model is not None:
        kin = kinetic_energy(plant_model, Q, V, actuators=actuators)
        pot = potential_energy(plant_model, Q, actuators=actuators)
        return kin, pot, plant_model
    kin = 0.5 * np.einsum("ki,kij,kj->k", V, provider.mass_matrix(Q), V)
    pot_fn = getattr(provider, "potential_energy", None)
    if callable(pot_fn):
        pot = np.asarray(pot_fn(Q), dtype=np.float64)
    else:
        pot = np.full_like(kin, np.nan)
    limits_model = getattr(provider, "model", None)
    return kin, pot, limits_model if isinstance(limits_model, Model) else None


# --------------------------------------------------------------------------- one rollout


def _prepare(model, controller, t_final, q0, qd0, o) -> SimpleNamespace:
    """One rollout's checked arguments (``o``: simulate's options), in today's order."""
    plant_model, provider, closed, n = plant(model, o.actuators)
    t_final = positive_float(t_final, "t_final")
    dt = positive_float(o.dt, "dt")
    q0 = vector(q0, n, "q0")
    qd0 = np.zeros(n) if qd0 is None else vector(qd0, n, "qd0")
    check_method(o.method)
    tolerances = checked_tolerances(o)
    times = time_grid(t_final, dt)
    every = hold_every(o.control_period, dt)
    f_ext = external(o.f_ext, provider, n)
    n_tau = n if closed is None else closed.n_actuated
    controller = _rollouts.open_loop(
        _inputs.as_controller(controller, n_tau),
        n_tau,
        _rollouts.instants(times.shape[0] - 1, every),
    )
    check_controller(controller, o.method, o.control_period)
    if _inputs.check_input(o.input) == "motor":
        controller = _inputs.motor_side(
            controller, _inputs.gear_ratios(plant_model, provider, closed)
        )
    stabilise = (
        _baumgarte(o.baumgarte) if closed is None else closed_start(closed, q0, qd0, o.baumgarte)
    )
    v_eps = choose_v_eps(
        plant_model, q0, method=o.method, dt=dt, v_eps=o.v_eps, actuators=o.actuators
    )
    return SimpleNamespace(
        plant_model=plant_model, provider=provider, closed=closed, n=n, n_tau=n_tau,
        q0=q0, qd0=qd0, times=times, every=every, f_ext=f_ext, controller=controller,
        stabilise=stabilise, v_eps=v_eps, tolerances=tolerances, dt=dt, o=o,
    )  # fmt: skip


def _prepare_batch(model, controller, t_final, q0, qd0, o, count) -> list:
    """The checked arguments of ``count`` rollouts. Plants that are Models share the
    first rollout's checks, the states are checked at once and ``v_eps`` is chosen
    per rollout where there is Coulomb friction; other plants (providers, closed
    chains) are checked rollout by rollout."""
    models = _rollouts.check_models(model) if isinstance(model, (list, tuple)) else None
    per_u = isinstance(controller, np.ndarray) and controller.ndim == 3
    first = _prepare(
        model if models is None else models[0],
        controller[0] if per_u else controller,
        t_final, np.asarray(q0)[0] if np.ndim(q0) == 2 else q0,
        np.asarray(qd0)[0] if qd0 is not None and np.ndim(qd0) == 2 else qd0, o,
    )  # fmt: skip
    plain = first.provider is None and first.closed is None
    if type(first.plant_model) is not Model or not plain:
        args = _rollouts.rollout_arguments(model, controller, q0, qd0, count)
        return [_prepare(m, c, t_final, q, qd, o) for m, c, q, qd in args]
    n = first.n
    q0s = _rollouts.state_rows(q0, count, n, "q0")
    qd0s = _rollouts.state_rows(qd0, count, n, "qd0")
    if per_u:
        rows = _rollouts.instants(first.times.shape[0] - 1, first.every)
        torques = _rollouts.torque_array(controller, n, rows, count)
    setups = []
    for r in range(count):
        s = SimpleNamespace(**vars(first))
        s.plant_model = first.plant_model if models is None else models[r]
        s.q0, s.qd0 = q0s[r], qd0s[r]
        if per_u:
            s.controller = _compiled_plan.OpenLoop(torques[r])
            if o.input == "motor":
                s.controller = _inputs.motor_side(s.controller, s.plant_model.gear_ratio)
        if r and (models is not None or first.v_eps is not None):
            s.v_eps = choose_v_eps(
                s.plant_model, s.q0, method=o.method, dt=s.dt, v_eps=o.v_eps,
                actuators=o.actuators,
            )  # fmt: skip
        setups.append(s)
    return setups


def _general(s):
    """The general path (any plant, controller, method): (Q, V, A, T, success,
    message, evaluations, controller calls), arrays (steps + 1, n)."""
    controller = s.controller
    if controller is not None and callable(getattr(controller, "reset", None)):
        controller.reset()
    evaluations = [0]
    calls = [0]
    a = s.o.actuators
    if s.closed is None:
        acc = accelerations(s.plant_model, s.provider, a, s.v_eps, s.f_ext, evaluations)
    else:
        acc = closed_accelerations(s.closed, a, s.v_eps, s.f_ext, s.stabilise, evaluations)
    torque = controller_torque(controller, s.n_tau, calls, torque_hint(s.closed))
    out = _integrate(acc, torque, s.times, s.q0, s.qd0, s.o.method, s.every, s.tolerances)
    return (*out, evaluations[0], calls[0])


def _compiled(setups, control, idx):
    """The compiled loop on rollouts ``setups`` (one plan ``control``), samples ``idx``
    kept: (Q, V, A, T) (N, kept, n), evaluations and controller calls per rollout.

    A rollout that stops (divergence, a torque out of range, a singular B) is re-run on
    the general path, which raises today's error."""
    s0 = setups[0]
    steps = s0.times.shape[0] - 1
    same = all(s.plant_model is s0.plant_model for s in setups)
    models = [s0.plant_model] if same else [s.plant_model for s in setups]
    torques = None
    if control[0] == _compiled_plan.loop.OPEN_LOOP:  # shared (1, rows, n) or (N, rows, n)
        shared = all(s.controller is s0.controller for s in setups)
        torques = np.stack([s.controller.torques for s in (setups[:1] if shared else setups)])
    arrays, energies, integral, clock, status = _compiled_plan.run(
        models, [s.v_eps for s in setups], s0.o.actuators, s0.times, s0.every or 1,
        s0.o.method, np.stack([s.q0 for s in setups]), np.stack([s.qd0 for s in setups]),
        control, torques, _rollouts.slots_for(idx, steps),
    )  # fmt: skip
    for r in np.flatnonzero(status >= 0):
        _general(setups[r])  # raises the error the general path raises
        raise RuntimeError(  # pragma: no cover - the two paths disagree
            f"simulate: the compiled loop stopped rollout {r} at step {status[r]} "
            "where the general path did not"
        )
    if control[0] == _compiled_plan.loop.PID:  # the controller ends as after a run
        s0.controller.integral = integral[-1].copy()
        s0.controller._t_last = float(clock[-1, 0])
    evaluations = (4 * steps + 1) if s0.o.method == "rk4" else steps + 1
    calls = 0 if control[0] == _compiled_plan.loop.NONE else _rollouts.instants(steps, s0.every)
    return arrays, energies, evaluations, calls


def _result(s, idx, Q, V, A, T, success, message, evaluations, calls, energies=None):
    """One rollout's result (a SimulationResult) on the kept samples ``idx``;
    ``energies`` (kinetic, potential) when the compiled loop computed them."""
    if energies is None:
        kin, pot, limits_model = _energies(s.plant_model, s.provider, Q, V, s.o.actuators)
    else:
        (kin, pot), limits_model = energies, s.plant_model
    t = s.times[idx]
    return SimulationResult(
        t=t, q=Q, qd=V, qdd=A, tau=T, kinetic=kin, potential=pot, energy=kin + pot,
        method=s.o.method, dt=s.dt,
        control_period=None if s.every is None else s.every * s.dt,
        v_eps=s.v_eps, evaluations=evaluations, controller_calls=calls,
        limit_violations=limit_report(limits_model, t, Q, V),
        success=success, reason="completed" if success else message,
        closure_residual=None if s.closed is None else _max_residual(s.closed, Q),
    )  # fmt: skip


def _run(setups, keep, batch):
    """Simulate the rollouts ``setups``: one result, or a batch result when ``batch``."""
    s0 = setups[0]
    idx = _rollouts.kept_samples(keep, s0.times.shape[0] - 1)
    control = _compiled_plan.plan(
        s0.plant_model, s0.provider, s0.closed, s0.f_ext, s0.o.method, s0.controller, s0.n
    )
    if control is not None:
        (Q, V, A, T), (kin, pot), evaluations, calls = _compiled(setups, control, idx)
        if batch:
            energies = (kin, pot)
            return _rollouts.batch_result(setups, idx, Q, V, A, T, energies, evaluations, calls)
        one = (kin[0], pot[0])
        return _result(s0, idx, Q[0], V[0], A[0], T[0], True, "", evaluations, calls, one)
    results = []
    for s in setups:
        Q, V, A, T, ok, message, evaluations, calls = _general(s)
        results.append(
            _result(s, idx, Q[idx], V[idx], A[idx], T[idx], ok, message, evaluations, calls)
        )
    return _rollouts.stack(results) if batch else results[0]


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
    baumgarte=DEFAULT_BAUMGARTE,
    keep="all",
    input: str = "joint",
    feedback: str = "motor",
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

    The fixed-step methods run in one compiled loop (integrator, hold, controller,
    friction, bookkeeping; the 9-joint Panda with a PD: 2.6 µs a step with
    semi-implicit Euler, of which its ABA call is 1.7 µs, 7 µs with RK4; six times
    faster than the NumPy loop it replaces; the first call compiles it, ~20-30 s, once
    per installation: Numba's cache) when the plant is a :class:`robodyn.Model` without
    ``f_ext`` and the controller is ``None``, open-loop torques, or a built-in
    :class:`~robodyn.control.PD`, :class:`~robodyn.control.PID`,
    :class:`~robodyn.control.GravityCompensatedPD`,
    :class:`~robodyn.control.ComputedTorque` or :class:`~robodyn.control.FeedForwardPD`
    (``joints=None``) whose reference is a set point or a
    :class:`~robodyn.trajectory.Trajectory` and whose model, if any, is a
    :class:`robodyn.Model` (exact or :func:`robodyn.simplified`) or a
    :class:`~robodyn.simulation.lookup.LookupTable`. Anything else (a callable reference, a
    small-angle or other provider as the controller's model, a subclass, a Python
    controller, providers as plants, closed chains, ``f_ext``, the adaptive methods)
    takes the general path; both give the same result to round-off (measured within 3e-13 of
    each trace's scale on the PUMA 560 and the Panda: the friction law's tanh and the
    reference's Hermite sums are evaluated in another order).

    **Batches of rollouts.** Any of ``model`` (a sequence of N Models of one structure:
    the same joint count, kinds and parents, e.g. Monte-Carlo perturbations of the
    masses; the controller keeps its own model), ``q0`` (N, n), ``qd0`` (N, n) and
    open-loop torques (N, rows, n) may carry a batch; the others are shared. The N
    rollouts run in parallel threads (Numba's, ``numba.set_num_threads``) on the
    compiled loop, else one after the other on the general path; rollout i equals the
    single simulation of its arguments bit for bit (``v_eps="auto"`` is chosen per
    rollout from its plant and q0). ``controller`` is shared, its state (a PID's
    integral) kept per rollout. Memory: ``8 (4 n + 3)`` bytes per rollout per kept
    sample (q, qd, qdd, tau; kinetic, potential, energy): 312 B for the 9-joint Panda,
    312 MB for 1,000 rollouts of 1,000 steps; ``keep="final"`` or ``keep=k`` shrinks it.

    **Open loop.** ``controller`` may be an array of torques (rows, n) (N·m, N), row i
    held over the i-th control period (``rows = ceil(steps / (control_period / dt))``,
    ``steps = ceil(t_final / dt)``), or (N, rows, n) for a batch: the feed-forward of
    :func:`mujoco.rollout.rollout`. Or a plain function of time ``tau(t)``, or of time
    and state ``tau(t, q, qd)``, returning (n,) (the lectures' input block, e.g.
    ``lambda t: [5 * np.sin(2 * np.pi * t)]``): the arity is read from its signature
    (the positional parameters without a default: 1 or 3; ``*args``: 3; anything else
    is a ``ValueError``), its value checked at every call (shape (n,), finite, else a
    ``ValueError`` naming the function and the time). A Python function cannot be
    compiled, so it always takes the general path.

    **Motor-side input** (``input="motor"``): the controller's output is the motor
    torque Γm, and the joint gets ``N Γm`` (``N`` each joint's gear ratio,
    ``Model.gear_ratio``, motor turns per joint turn, sign kept; no efficiency): the
    inverse of :func:`robodyn.motor_torques`, so ``motor_torques(model, result.tau)``
    gives Γm back. ``result.tau`` stays the joint torque. Open-loop arrays are scaled
    once (compiled path); any other controller is wrapped (general path). A closed
    chain uses its actuated joints' ratios; a dynamics provider has none (ValueError).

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

    **Elastic joints** (``model`` an :class:`robodyn.dynamics.elastic.ElasticModel`, the
    reduced elastic-joint model of that module): the state is ``(q, θ, q̇, θ̇)``, links
    and motors (θ = θ_m / N, joint side), integrated with
    :func:`robodyn.dynamics.elastic.elastic_forward_dynamics` by the same integrators
    on the general path (no compiled loop). ``q0`` is (n,) (the links; the motors start
    at :func:`~robodyn.dynamics.elastic.elastic_equilibrium`, the transmission carrying
    the links' gravity) or (2n,) ``[q; θ]``; ``qd0`` (n,) (the motors move with the
    links) or (2n,). ``feedback="motor"`` (default: the motor encoders) or ``"link"``
    chooses the positions and velocities the controller sees; it commands the joint-side
    motor torque τ (``input="motor"``: Γ_m, τ = N Γ_m). Coulomb friction acts on θ̇,
    regularised as above (``v_eps="auto"`` sized on ``F_s / J_m``). The result's ``q``,
    ``qd``, ``qdd`` are the links', ``motor_q``, ``motor_qd``, ``motor_qdd`` the motors',
    ``tau`` the applied τ, the energies include the transmission springs. Not for an
    elastic model: batches, ``f_ext``, ``actuators=False`` (each a ``ValueError``).

    Args:
        model: the plant: a :class:`robodyn.Model`, a closed chain
            (:class:`robodyn.closed.ClosedChain`, see below), or a dynamics provider
            (e.g. a small-angle model or a look-up table), whose direct model is then
            ``q̈ = B(q)⁻¹ (τ − n(q, q̇))`` with its own friction law, or an elastic-joint
            model (see above).
        controller: an object with ``torque(t, q, qd) -> (n,)`` (see
            :mod:`robodyn.control`), a function ``tau(t)`` or ``tau(t, q, qd)``, open-loop
            torques (see above), or ``None`` for zero torque. ``reset()`` is called
            first when it has one. For a closed chain it receives the full state and
            returns the actuator torques ``(n_a,)`` in ``model.actuated_names`` order.
        t_final: duration (s), > 0; the simulation runs over ``[0, t_final]``.
        q0, qd0: initial positions and velocities (n,) (rad, m; rad/s, m/s); ``qd0``
            defaults to zero. For a closed chain, full states over all the tree's
            joints that satisfy the closure (``ValueError`` otherwise: build them with
            ``robodyn.closed.assemble(model, q_a, qd_a)``).
        method, dt, control_period, rtol, atol, max_step: see above (s for the times).
        actuators: as in the dynamics functions: include the drives (armature, friction,
            springs) or simulate the rigid bodies alone.
        f_ext: external wrenches on the robot, as ``forward_dynamics`` takes them (an
            (n, 6) body-frame array or ``{frame: (6,) world-aligned wrench}``), constant
            or a function of time ``f_ext(t)`` returning one.
        v_eps: the Coulomb regularisation velocity (rad/s, m/s), ``"auto"`` or 0.
        baumgarte: a closed chain's drift stabilisation (ignored for an open chain): a
            rate ω (1/s, α = β = ω), a pair (α, β), or None (the exact model: the
            closure residual then grows with the integration error). Default 10 1/s
            (``DEFAULT_BAUMGARTE``, measured beside the constant).
        keep: the samples kept in the result: ``"all"`` (default), ``"final"`` (the
            last only) or an int k (every k-th sample from t = 0, and the last). The
            energies and joint-limit violations are those of the kept samples.
        input: ``"joint"`` (default: the controller commands joint torques Γ) or
            ``"motor"`` (it commands motor torques Γm; the joint gets N Γm, see above).
        feedback: ``"motor"`` (default) or ``"link"``: what an elastic-joint model's
            controller measures (see above); a rigid model takes only the default.

    A closed chain is integrated on its full state with the reduced direct model
    (:func:`robodyn.closed.forward_dynamics`, ``method="reduced"``) in which the
    closure's acceleration condition is Baumgarte's φ̈ + 2α φ̇ + β² φ = 0, so a state
    that drifts off the closure is pulled back (on the test four-bar, 10 s of free
    motion at the default tolerances: closure residual 1.4e-10 m, relative energy drift
    3e-9). The actuators, friction (on every joint of the tree, Coulomb regularised as
    above through Wᵀ), springs, energies and joint limits are the tree's (``model.tree``);
    ``v_eps="auto"`` sizes itself on the tree's mass matrix, whose B⁻¹ diagonal bounds
    the closed chain's. A state at a parallel (type II) singularity is a ``ValueError``
    with the time.

    Returns:
        A :class:`SimulationResult`: ``t``, ``q``, ``qd``, ``qdd``, ``tau``, ``energy``
        (kinetic + potential) and the joint-limit violations; for a closed chain ``tau``
        holds the actuator torques (N, n_a) and ``closure_residual`` the largest
        closure residual magnitude per sample (N,). A batch of N rollouts: ``t``
        (kept,), ``q``, ``qd``, ``qdd``, ``tau`` (N, kept, n), ``kinetic``,
        ``potential``, ``energy`` (N, kept), ``limit_violations`` one tuple per rollout,
        ``v_eps`` None or (N,) (NaN: none), ``evaluations`` and ``controller_calls``
        summed over the rollouts, ``closure_residual`` None or (N, kept).

    Raises:
        ValueError: a bad argument (named in the message), or a controller whose
        ``torque`` returned something other than ``n`` finite numbers of at most
        ``1e30`` in magnitude (the message names ``controller.torque`` and the time).
        RuntimeError: the integration diverged (the state became non-finite or left
        ``|q|, |q̇| <= 1e30``; the message gives the time), or an adaptive integrator
        failed otherwise. An exception raised by ``controller.torque`` itself propagates
        unchanged, with the time as a note (``add_note``, Python 3.11+).

    Examples:
        A plain function ``(t, q, q̇) -> τ`` as the controller: gravity compensation holds the
        arm where it starts for 1 s (sampled every ``dt`` = 1 ms):

        >>> import numpy as np, robodyn
        >>> from robodyn import models
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> def hold(t, q, qd):
        ...     return robodyn.gravity_torque(arm, q)
        >>> run = robodyn.simulate(arm, hold, 1.0, [0.3, 0.6])
        >>> run.q.shape
        (1001, 2)
        >>> bool(np.abs(run.q[-1] - [0.3, 0.6]).max() < 1e-9)
        True
    """
    o = SimpleNamespace(
        method=method, dt=dt, control_period=control_period, rtol=rtol, atol=atol,
        max_step=max_step, actuators=actuators, f_ext=f_ext, v_eps=v_eps, baumgarte=baumgarte,
        input=input, feedback=_elastic.check_feedback(feedback, model),
    )  # fmt: skip
    if isinstance(model, ElasticModel):  # no batches (refused there)
        return _elastic.simulate_elastic(model, controller, t_final, q0, qd0, o, keep, _integrate)
    count = _rollouts.batch_size(model, controller, q0, qd0)
    if count is None:
        setups = [_prepare(model, controller, t_final, q0, qd0, o)]
        return _run(setups, keep, False)
    setups = _prepare_batch(model, controller, t_final, q0, qd0, o, count)
    return _run(setups, keep, True)


def _max_residual(closed, Q) -> np.ndarray:
    """Per sample the closure residual's largest magnitude (N,) (m, or cosines)."""
    res = closure_residual(closed, Q)
    return np.abs(res).max(axis=1) if res.shape[1] else np.zeros(Q.shape[0])
