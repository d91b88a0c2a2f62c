"""The integrators behind :func:`robodyn.simulate` and the right-hand side they step.

Each integrator takes ``acc(t, q, qd, tau) -> q̈`` and ``torque(t, q, qd) -> τ`` (built
here from the plant and the controller) and returns the sampled ``(Q, V, A, T, success,
message)``, each array (N, n). Failures are classified where they happen: a controller
that returns a bad torque (``ValueError`` naming ``controller.torque`` and the time), a
controller that raises (its own exception, with the time as a note), a state that
diverges (:class:`Diverged`, turned into a ``RuntimeError`` by ``simulate``).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .._fastpath import STATE_BOUND
from ..closed.assembly import maps_from
from ..closed.constraints import closure_terms
from ..closed.dynamics import accelerations as _closed_accelerations
from ..dynamics import forward_dynamics
from ..dynamics.aba import SingularInertia
from .providers import _without_coulomb

# The dynamics functions accept states and torques within ±STATE_BOUND (1e30,
# docs/conventions.md "Accepted ranges"); beyond it a motion has diverged and a torque
# is out of range.
TORQUE_BOUND = STATE_BOUND


class Diverged(Exception):
    """The state became non-finite or left ``|x| <= STATE_BOUND`` near time ``t`` (s)."""

    def __init__(self, t: float):
        super().__init__(f"the state diverged near t = {t:.6g} s")
        self.t = float(t)


class BecameSingular(Diverged):
    """The direct model refused a finite state reached after the start (B(q) singular to
    round-off), near time ``t`` (s): a diverging integration's symptom, not a bad model
    (a model singular at its start state is refused there, as ``forward_dynamics`` does).
    ``reason`` is that refusal's message, ``q_max`` / ``qd_max`` the state's size there."""

    def __init__(self, t: float, reason: str, q, qd):
        super().__init__(t)
        self.reason = reason
        self.q_max = float(np.max(np.abs(q), initial=0.0))
        self.qd_max = float(np.max(np.abs(qd), initial=0.0))


def _refused(exc: ValueError, t, q, qd, *, singular: bool) -> Exception:
    """What ``acc`` raises for the direct model's ``ValueError`` at (t, q, qd): the
    divergence when the state is out of range or, after the start, ``singular``."""
    if not _finite(q, qd):
        return Diverged(t)
    if t > 0.0 and singular:
        return BecameSingular(t, str(exc), q, qd)
    return exc


def _in_range(x, bound) -> bool:
    return bool(np.isfinite(x).all() and np.max(np.abs(x), initial=0.0) <= bound)


def first_divergence(times, Q, V):
    """The first sample time (s) where ``Q`` or ``V`` (N, n) is out of range, else None."""
    bad = ~(np.isfinite(Q) & np.isfinite(V)).all(axis=1)
    with np.errstate(invalid="ignore"):
        bad |= (np.abs(Q) > STATE_BOUND).any(axis=1) | (np.abs(V) > STATE_BOUND).any(axis=1)
    idx = np.flatnonzero(bad)
    return None if idx.shape[0] == 0 else float(times[idx[0]])


# --------------------------------------------------------------------------- right-hand side


def _finite(q, qd) -> bool:
    """Whether both are finite and within ±STATE_BOUND."""
    return _in_range(q, STATE_BOUND) and _in_range(qd, STATE_BOUND)


def accelerations(model, provider, actuators, v_eps, f_ext, counter):
    """``acc(t, q, qd, tau) -> q̈`` for the plant, counting calls in ``counter[0]``.

    A non-finite state (the integration diverged) raises :class:`Diverged`.
    """
    if provider is not None:

        def acc(t, q, qd, tau):  # a diverged state is caught after the run
            counter[0] += 1
            b = provider.mass_matrix(q)
            try:
                return np.linalg.solve(b, tau - provider.nonlinear_effects(q, qd))
            except np.linalg.LinAlgError:
                raise _refused(
                    _singular_provider(provider, b, t), t, q, qd, singular=True
                ) from None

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
            try:
                return forward_dynamics(fd_model, q, qd, tau, actuators=act)
            except ValueError as exc:  # a state out of range, or B(q) singular
                raise _refused(exc, t, q, qd, singular=isinstance(exc, SingularInertia)) from None

        return acc

    def acc(t, q, qd, tau):
        counter[0] += 1
        if v_eps is not None:
            s = np.tanh(qd * inv)
            tau = tau - np.where(s > 0, cpos * s, cneg * s)
        f = fext_fn(t) if fext_fn is not None else fext_const
        try:
            return forward_dynamics(fd_model, q, qd, tau, f_ext=f, actuators=act)
        except ValueError as exc:  # a state out of range, or B(q) singular
            raise _refused(exc, t, q, qd, singular=isinstance(exc, SingularInertia)) from None

    return acc


def closed_accelerations(cc, actuators, v_eps, f_ext, baumgarte, counter):
    """``acc(t, q, qd, tau) -> q̈`` (n,) for a closed chain ``cc``, ``tau`` (n_a,) the
    actuator torques, counting calls in ``counter[0]``.

    The reduced direct model (``robodyn.closed.forward_dynamics(..., method="reduced")``)
    with Baumgarte's stabilisation ``baumgarte = (α, β)`` (1/s). With ``v_eps`` the
    tree's Coulomb friction, on every joint, is the regularised ``F_s± tanh(q̇ / v_eps)``:
    a joint torque τ_c (n,) acts on the actuated coordinates as Wᵀ τ_c (virtual power),
    which the reduced form subtracts from the actuator torques (exact at any state, W
    being the map the reduced form uses there). A non-finite state raises
    :class:`Diverged`; another refused state (a parallel singularity) a ``ValueError``
    with the time.
    """
    act = bool(actuators)
    alpha, beta = baumgarte
    regularise = v_eps is not None
    if regularise:
        tree = cc.tree
        cpos, cneg, inv = tree.coulomb_pos, tree.coulomb_neg, 1.0 / v_eps
        cc = cc.replace(actuators=_without_coulomb(tree).actuators)
    fext_fn = f_ext if callable(f_ext) else None

    def one_sample(f):
        if f is None or isinstance(f, Mapping):
            return f
        return np.asarray(f)[None]  # an (n, 6) array -> (1, n, 6), one sample

    fext_const = one_sample(f_ext) if fext_fn is None else None

    def acc(t, q, qd, tau):
        counter[0] += 1
        qs, qds, taus = q[None], qd[None], tau[None]
        f = one_sample(fext_fn(t)) if fext_fn is not None else fext_const
        try:
            terms = None
            if regularise:
                s = np.tanh(qd * inv)
                terms = closure_terms(cc, qs, qds, bias=True)
                wmap, _ = maps_from(cc, terms[1], what="simulate")
                taus = taus - np.where(s > 0, cpos * s, cneg * s) @ wmap[0]
            out = _closed_accelerations(
                cc, qs, qds, taus, f, None, act, "reduced", alpha, beta, terms=terms
            )
        except ValueError as exc:
            if not _finite(q, qd):
                raise Diverged(t) from None
            raise ValueError(f"simulate, at t = {t:.6g} s: {exc}") from None
        if not np.isfinite(out).all():
            raise Diverged(t)
        return out[0]

    return acc


def _singular_provider(provider, b, t) -> ValueError:
    """The error for a provider whose B(q) (n, n) is singular at time ``t`` (s).

    Worded as ``forward_dynamics``' error: the joints whose diagonal entry is zero (they
    move no inertia), named from the provider's ``model`` or ``joint_names`` if it has one.
    """
    dead = np.flatnonzero(~(np.abs(np.diag(b)) > 0.0))
    names = getattr(getattr(provider, "model", None), "joint_names", None)
    names = getattr(provider, "joint_names", names)
    which = [repr(names[j]) if names is not None else f"{j + 1}" for j in dead]
    where = ""
    if which:
        one = len(which) == 1
        where = (
            (": joint " if one else ": joints ")
            + ", ".join(which)
            + (" moves no mass and has" if one else " move no mass and have")
            + " no rotor inertia"
        )
    return ValueError(
        f"simulate: B(q) of the dynamics provider (model) is singular at t = {t:.6g} s{where}; "
        "add rotor inertia or mass, or lock them (Model.massless_joints)"
    )


def _call_controller(method, t, q, qd):
    """``method(t, q, qd)``; an exception it raises propagates with the time as a note."""
    try:
        return method(t, q, qd)
    except Exception as exc:
        if hasattr(exc, "add_note"):  # Python 3.11+
            exc.add_note(f"raised by controller.torque(t, q, qd) at t = {t:.6g} s in simulate")
        raise


def as_torque(tau, n, t, q, qd, hint="", what=None) -> np.ndarray:
    """The controller's return value as a checked float64 (n,) array; ``what`` names the
    controller in the messages (default: ``controller.torque(t, q, qd)``), ``hint``
    completes the wrong-shape one. A torque out of range while the state ``q``, ``qd``
    (None: not known) is itself non-finite is the divergence (``Diverged``)."""
    call, who = ("controller.torque(t, q, qd)", "controller") if what is None else (what, what)
    if type(tau) is not np.ndarray or tau.dtype != np.float64:
        try:
            tau = np.asarray(tau, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            raise ValueError(
                f"{call} must return an array of {n} numbers, got "
                f"{type(tau).__name__} {tau!r:.80} at t = {t:.6g} s"
            ) from None
    if tau.shape != (n,):
        raise ValueError(
            f"{call} must return shape ({n},), got {tau.shape} at t = {t:.6g} s{hint}"
        )
    if not _in_range(tau, TORQUE_BOUND):
        if q is not None and not _finite(q, qd):
            raise Diverged(t)
        shown = np.array2string(tau, precision=3, threshold=12)
        raise ValueError(
            f"{who} returned non-finite or out-of-range torque {shown} at t = {t:.6g} s "
            f"(every |τ| must be finite and <= {TORQUE_BOUND:g} N·m or N)"
        )
    return tau if tau.flags.c_contiguous else np.ascontiguousarray(tau)


def controller_torque(controller, n, counter, hint=""):
    """``torque(t, q, qd) -> τ`` (n,) from ``controller`` (None: zero), counting calls;
    ``hint`` completes the message for a torque of the wrong shape."""
    if controller is None:
        zero = np.zeros(n)

        def torque(t, q, qd):
            return zero

        return torque
    method = controller.torque

    def torque(t, q, qd):
        counter[0] += 1
        return as_torque(_call_controller(method, t, q, qd), n, t, q, qd, hint)

    return torque


# --------------------------------------------------------------------------- fixed step


def _rk4_step(acc, t, h, q, v, a1, tau):
    """One classical Runge-Kutta step from ``(q, v)`` with ``a1 = acc(t, q, v, tau)``."""
    hh = 0.5 * h
    th = t + hh
    v2 = v + hh * a1
    a2 = acc(th, q + hh * v, v2, tau)
    v3 = v + hh * a2
    a3 = acc(th, q + hh * v2, v3, tau)
    v4 = v + h * a3
    a4 = acc(t + h, q + h * v3, v4, tau)
    h6 = h / 6.0
    return q + h6 * (v + 2.0 * (v2 + v3) + v4), v + h6 * (a1 + 2.0 * (a2 + a3) + a4)


def fixed_step(acc, torque, times, q0, qd0, method, every):
    """RK4 or semi-implicit Euler on the grid ``times``, the torque held ``every`` steps."""
    steps = times.shape[0] - 1
    n = q0.shape[0]
    Q, V, A = (np.empty((steps + 1, n)) for _ in range(3))
    T = None  # (steps + 1, torque size): n, or a closed chain's n_a
    q = q0.copy()
    v = qd0.copy()
    tau = None
    rk4 = method == "rk4"
    for k in range(steps):
        t = times[k]
        if k % every == 0:
            tau = torque(t, q, v)
            if T is None:
                T = np.empty((steps + 1, tau.shape[0]))
        h = times[k + 1] - t
        a1 = acc(t, q, v, tau)
        Q[k], V[k], A[k], T[k] = q, v, a1, tau
        if rk4:
            q, v = _rk4_step(acc, t, h, q, v, a1, tau)
        else:  # semi-implicit (symplectic) Euler: velocity first, then position
            v = v + h * a1
            q = q + h * v
    Q[steps], V[steps], T[steps] = q, v, tau  # steps >= 1: T and tau are set
    A[steps] = acc(times[steps], q, v, tau)
    return Q, V, A, T, True, "fixed step"


# --------------------------------------------------------------------------- adaptive


def _solve(rhs, t0, t1, y0, t_eval, method, rtol, atol, max_step):
    """:func:`scipy.integrate.solve_ivp` over ``[t0, t1]``; a failure raises.

    A failure where the state left its range raises :class:`Diverged`, any other a
    ``RuntimeError`` naming the method, the time reached and SciPy's message.
    """
    from scipy.integrate import solve_ivp  # here: 0.2-0.4 s that fixed steps never need

    sol = solve_ivp(
        rhs, (t0, t1), y0, method=method, t_eval=t_eval, rtol=rtol, atol=atol,
        max_step=max_step,
    )  # fmt: skip
    if sol.status != 0 or sol.y.shape[1] != t_eval.shape[0]:
        t_end = float(sol.t[-1]) if sol.t.shape[0] else t0
        n = y0.shape[0] // 2
        if sol.y.shape[1] and first_divergence(sol.t, sol.y[:n].T, sol.y[n:].T) is not None:
            raise Diverged(first_divergence(sol.t, sol.y[:n].T, sol.y[n:].T))
        raise RuntimeError(
            f"simulate: the integrator {method} failed at t = {t_end:.6g} s: {sol.message}"
        )
    return sol


def adaptive_continuous(acc, torque, times, q0, qd0, method, rtol, atol, max_step):
    """solve_ivp over the whole run, the controller evaluated in every right-hand side."""
    n = q0.shape[0]

    def rhs(t, y):
        q = y[:n]
        v = y[n:]
        return np.concatenate((v, acc(t, q, v, torque(t, q, v))))

    y0 = np.concatenate((q0, qd0))
    sol = _solve(rhs, times[0], times[-1], y0, times, method, rtol, atol, max_step)
    Q = np.ascontiguousarray(sol.y[:n].T)
    V = np.ascontiguousarray(sol.y[n:].T)
    A = np.empty_like(Q)
    T = None  # (N, torque size): n, or a closed chain's n_a
    for k in range(times.shape[0]):
        tau = torque(times[k], Q[k], V[k])
        if T is None:
            T = np.empty((times.shape[0], tau.shape[0]))
        T[k] = tau
        A[k] = acc(times[k], Q[k], V[k], tau)
    return Q, V, A, T, True, sol.message


def adaptive_held(acc, torque, times, q0, qd0, method, rtol, atol, max_step, every):
    """solve_ivp restarted at every control instant, the torque held between them."""
    n = q0.shape[0]
    count = times.shape[0]
    Q, V, A = (np.empty((count, n)) for _ in range(3))
    T = None  # (count, torque size): n, or a closed chain's n_a
    y = np.concatenate((q0, qd0))
    message = ""
    for start in range(0, count - 1, every):
        stop = min(start + every, count - 1)
        tau = torque(times[start], y[:n].copy(), y[n:].copy())
        if T is None:
            T = np.empty((count, tau.shape[0]))

        def rhs(t, z, tau=tau):
            v = z[n:]
            return np.concatenate((v, acc(t, z[:n], v, tau)))

        t_eval = times[start : stop + 1]
        sol = _solve(rhs, times[start], times[stop], y, t_eval, method, rtol, atol, max_step)
        Q[start:stop] = sol.y[:n, :-1].T
        V[start:stop] = sol.y[n:, :-1].T
        T[start:stop] = tau
        y = sol.y[:, -1].copy()
        message = sol.message
    Q[-1] = y[:n]
    V[-1] = y[n:]
    T[-1] = T[-2]  # count >= 2 (at least one step)
    for k in range(count):
        A[k] = acc(times[k], Q[k], V[k], T[k])
    return Q, V, A, T, True, message
