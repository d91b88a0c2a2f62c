"""robodyn.simulate: the direct dynamic model integrated in time.

Oracles: the 1-DOF exercise arm's closed-form ODE (lecture notes 001, "Exercise - 1 dof
arm": J θ̈ = Γ − (m l/2 + M l) g sin θ − k_vis θ̇, J = Im + Iarm + M l² = 0.0785 kg·m²,
(m l/2 + M l) g = 3.75 N·m) integrated independently with SciPy's solve_ivp; the
linearised arm's analytic solution; energy conservation of free motion (Lagrangian
mechanics: with τ = 0 and no friction, T + U is constant).
"""

from __future__ import annotations

import os
import re
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import robodyn
from conftest import JIT_DISABLED
from robodyn.models import load
from robodyn.simulation.control import PD, PID
from robodyn.simulation.integration import choose_v_eps, simulate
from robodyn.simulation.simplification import simplified, small_angle

# Lecture notes 001, SetParams1Arm.m.
IM, IARM, M_ARM, L, M_LOAD, G0 = 10e-4, 150e-4, 1.0, 0.25, 1.0, 10.0
J_TOT = IM + IARM + M_LOAD * L * L  # 0.0785 kg m^2
K_GRAV = (M_ARM * L / 2 + M_LOAD * L) * G0  # 3.75 N m

# Free-motion durations (s): the 10 s, shortened when kernels run as Python.
FREE_T = 1.0 if JIT_DISABLED else 10.0


class Constant:
    """A controller returning one torque vector."""

    def __init__(self, tau):
        self.tau = np.asarray(tau, dtype=float)

    def torque(self, t, q, qd):
        return self.tau


def arm_ode(tau, k_vis=0.0):
    def rhs(t, y):
        return [y[1], (tau - K_GRAV * np.sin(y[0]) - k_vis * y[1]) / J_TOT]

    return rhs


def free_models(example_urdf):
    panda = simplified(load("panda"), drop_friction=True)
    pend = robodyn.load_urdf(example_urdf("double_pendulum"))
    inf = np.full(pend.n, np.inf)
    # The URDF's limits are 0..0 with velocity 0 (placeholders): drop them with the damping.
    pend = simplified(pend.replace(q_min=-inf, q_max=inf, velocity_limit=inf), drop_friction=True)
    return {
        "panda": (panda, np.array([0.3, -0.5, 0.2, -1.8, 0.1, 1.5, 0.4])),
        "double_pendulum": (pend, np.array([2.0, -1.0])),
    }


# --------------------------------------------------------------------------- 1-DOF arm


@pytest.mark.parametrize("k_vis", [0.0, 0.02])
@pytest.mark.parametrize(
    "method, options",
    [
        ("DOP853", {"rtol": 1e-12, "atol": 1e-12}),
        ("RK45", {"rtol": 1e-12, "atol": 1e-12}),
        ("rk4", {}),
    ],
)
def test_one_dof_constant_torque_matches_closed_form_ode(method, options, k_vis):
    arm = load("one_dof_arm")
    if k_vis:
        arm = arm.replace(actuators=[robodyn.Actuator(rotor_inertia=IM, viscous=k_vis)])
    tau0, q0, t_final = 2.0, 0.3, 3.0
    res = simulate(arm, Constant([tau0]), t_final, [q0], method=method, **options)
    ref = solve_ivp(
        arm_ode(tau0, k_vis),
        (0.0, t_final),
        [q0, 0.0],
        method="DOP853",
        rtol=1e-13,
        atol=1e-13,
        t_eval=res.t,
    )
    assert res.t[0] == 0.0 and res.t[-1] == t_final and res.q.shape == (3001, 1)
    np.testing.assert_allclose(res.q[:, 0], ref.y[0], rtol=0, atol=1e-8)
    np.testing.assert_allclose(res.qd[:, 0], ref.y[1], rtol=0, atol=1e-8)
    # q̈ is the direct model at each sample, τ the constant torque.
    qdd = (tau0 - K_GRAV * np.sin(ref.y[0]) - k_vis * ref.y[1]) / J_TOT
    np.testing.assert_allclose(res.qdd[:, 0], qdd, rtol=0, atol=1e-6)
    np.testing.assert_array_equal(res.tau, np.full((3001, 1), tau0))


def test_one_dof_energy_balance_with_constant_torque():
    # Without friction, E − τ (q − q0) is conserved: the work of a constant torque.
    arm = load("one_dof_arm")
    res = simulate(arm, Constant([1.5]), 2.0, [0.2], method="DOP853", rtol=1e-12, atol=1e-12)
    work = 1.5 * (res.q[:, 0] - 0.2)
    np.testing.assert_allclose(res.energy - work, res.energy[0], rtol=0, atol=1e-10)
    # The energies are the model's: T = ½ J q̇², U = −(m c) g · c(q) with c at 0.1875 m.
    np.testing.assert_allclose(res.kinetic, 0.5 * J_TOT * res.qd[:, 0] ** 2, rtol=1e-12)
    np.testing.assert_allclose(res.potential, -K_GRAV * np.cos(res.q[:, 0]), rtol=1e-12)


def test_small_angle_plant_matches_the_analytic_solution():
    # The linearised arm J θ̈ + k θ = τ: θ = τ/k + (θ0 − τ/k) cos(ω t), ω = sqrt(k / J).
    lin = small_angle(load("one_dof_arm"))
    tau0, q0 = 0.5, 0.1
    res = simulate(lin, Constant([tau0]), 2.0, [q0], method="DOP853", rtol=1e-12, atol=1e-12)
    w = np.sqrt(K_GRAV / J_TOT)
    exact = tau0 / K_GRAV + (q0 - tau0 / K_GRAV) * np.cos(w * res.t)
    np.testing.assert_allclose(res.q[:, 0], exact, rtol=0, atol=1e-9)
    # The provider's quadratic potential makes E − τ q conserved as well.
    np.testing.assert_allclose(
        res.energy - tau0 * res.q[:, 0], res.energy[0] - tau0 * q0, rtol=0, atol=1e-10
    )


# --------------------------------------------------------------------------- free motion


@pytest.mark.parametrize("name", ["panda", "double_pendulum"])
def test_free_motion_energy_adaptive_tight_tolerances(example_urdf, name):
    model, q0 = free_models(example_urdf)[name]
    res = simulate(model, None, FREE_T, q0, method="DOP853", rtol=1e-10, atol=1e-10)
    assert np.all(res.tau == 0.0)
    assert res.kinetic.max() > 0.1 * abs(res.energy[0])  # it really moved
    # Measured (JIT, 10 s): Panda 3.2e-10, double pendulum 1.3e-9 (drift / max T).
    assert res.relative_energy_drift < 1e-6
    assert res.energy_drift / abs(res.energy[0]) < 1e-6


@pytest.mark.parametrize("name", ["panda", "double_pendulum"])
def test_free_motion_energy_fixed_step(example_urdf, name):
    model, q0 = free_models(example_urdf)[name]
    euler = simulate(model, None, FREE_T, q0, method="semi_implicit_euler", dt=1e-3)
    finer = simulate(model, None, FREE_T, q0, method="semi_implicit_euler", dt=5e-4)
    rk4 = simulate(model, None, FREE_T, q0, method="rk4", dt=1e-3)
    assert euler.evaluations == euler.t.shape[0] and rk4.evaluations == 4 * rk4.t.shape[0] - 3
    # Semi-implicit Euler at 1 kHz: bounded and first order. Measured over 10 s (JIT),
    # drift / max T: Panda 0.75 (1 kHz), 0.36 (2 kHz); double pendulum 0.57, 0.20; the
    # motions are chaotic (joint speeds up to 240 and 55 rad/s).
    assert np.isfinite(euler.energy).all()
    assert euler.relative_energy_drift < 1.0
    assert finer.relative_energy_drift < 0.6 * euler.relative_energy_drift
    # RK4 at 1 kHz: measured 7.4e-7 (Panda), 5.1e-7 (double pendulum).
    assert rk4.relative_energy_drift < 3e-6
    assert rk4.relative_energy_drift < 1e-3 * euler.relative_energy_drift


def test_divergence_is_reported():
    stiff = load("one_dof_arm").replace(
        actuators=[robodyn.Actuator(rotor_inertia=IM, stiffness=1e6)]
    )  # ω = 3570 rad/s: h ω = 36 at dt = 10 ms
    with pytest.raises(RuntimeError, match="diverged"):
        simulate(stiff, None, 10.0, [0.1], method="rk4", dt=1e-2)


# --------------------------------------------------------------------------- friction


def _sign_changes(x):
    s = np.sign(x[np.abs(x) > 0])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def test_coulomb_friction_regularised_creep_without_chatter():
    # F_s = 5 N m holds the arm against its gravity torque 3.75 sin(1) = 3.16 N m: with
    # tanh(q̇ / v_eps) it creeps at q̇ = −v_eps atanh(G(q) / F_s), monotonically.
    fs = 5.0
    arm = load("one_dof_arm").replace(
        actuators=[robodyn.Actuator(rotor_inertia=IM, coulomb_pos=fs)]
    )
    # Sticking is stiff (F_s / (J v_eps) = 6.4e4 /s): a stiff solver takes it in stride
    # (measured: LSODA 2170 evaluations; DOP853 152162).
    res = simulate(arm, None, 2.0, [1.0], method="LSODA", v_eps=1e-3)
    assert res.v_eps == 1e-3
    after = res.t > 0.2
    creep = -1e-3 * np.arctanh(K_GRAV * np.sin(res.q[after, 0]) / fs)
    np.testing.assert_allclose(res.qd[after, 0], creep, rtol=1e-3)
    assert _sign_changes(res.qd[1:, 0]) == 0
    assert _sign_changes(np.diff(res.qd[:, 0])) <= 1  # one smooth turn from rest to creep
    assert res.evaluations < 10_000
    # A fixed step: the automatic v_eps keeps RK4 stable (and the creep faster).
    fixed = simulate(arm, None, 2.0, [1.0], method="rk4", dt=1e-3)
    v_auto = 1e-3 * fs / J_TOT / (0.25 * 2.785)  # dt F_s / (J · a quarter of 2.785)
    assert fixed.v_eps == pytest.approx(v_auto, rel=1e-12)
    assert _sign_changes(fixed.qd[1:, 0]) == 0
    assert _sign_changes(np.diff(fixed.qd[:, 0])) <= 1
    # The exact sign law (v_eps = 0) chatters: the velocity jumps up and down each step.
    exact = simulate(arm, None, 2.0, [1.0], method="rk4", dt=1e-3, v_eps=0.0)
    assert exact.v_eps is None
    assert _sign_changes(np.diff(exact.qd[:, 0])) > 500  # measured 1004 in 2000 steps


def test_unstable_v_eps_warns():
    arm = load("one_dof_arm").replace(
        actuators=[robodyn.Actuator(rotor_inertia=IM, coulomb_pos=5.0)]
    )
    with pytest.warns(RuntimeWarning, match="unstable"):
        choose_v_eps(arm, np.array([1.0]), method="rk4", dt=1e-3, v_eps=1e-5)
    assert choose_v_eps(arm, np.array([1.0]), method="DOP853", dt=1e-3) == 1e-3
    assert choose_v_eps(load("one_dof_arm"), np.array([1.0]), method="rk4", dt=1e-3) is None


# --------------------------------------------------------------------------- wrenches, limits


class WrenchTorque:
    """J(q)ᵀ h for a world-aligned force (Fx(t), 0, 0) at the arm's tool: the tool is at
    l (−sin θ, 0, −cos θ), the axis is y, so the joint torque is −l cos θ Fx."""

    def __init__(self, fx):
        self.fx = fx

    def torque(self, t, q, qd):
        return np.array([-L * np.cos(q[0]) * self.fx(t)])


def test_external_wrench_as_a_function_of_time():
    arm = load("one_dof_arm")

    def fx(t):
        return 3.0 * np.sin(4.0 * t)

    def wrench(t):
        return {"tool": np.array([fx(t), 0.0, 0.0, 0.0, 0.0, 0.0])}

    opts = {"method": "DOP853", "rtol": 1e-11, "atol": 1e-11}
    with_f = simulate(arm, None, 2.0, [0.4], f_ext=wrench, **opts)
    with_tau = simulate(arm, WrenchTorque(fx), 2.0, [0.4], **opts)
    np.testing.assert_allclose(with_f.q, with_tau.q, rtol=0, atol=1e-9)
    # A constant body-frame wrench array is accepted as well (here: zero).
    zero = simulate(arm, None, 0.5, [0.4], f_ext=np.zeros((1, 6)), method="rk4")
    free = simulate(arm, None, 0.5, [0.4], method="rk4")
    np.testing.assert_allclose(zero.q, free.q, rtol=0, atol=1e-14)


def test_joint_limits_are_reported():
    # Released at 1 rad, the arm swings to −1 rad: with limits ±0.5 rad it leaves both.
    arm = load("one_dof_arm").replace(q_min=[-0.5], q_max=[0.5], velocity_limit=[5.0])
    res = simulate(arm, None, 1.0, [1.0], method="DOP853", rtol=1e-10, atol=1e-10)
    kinds = {(v.quantity, v.side): v for v in res.limit_violations}
    assert set(kinds) == {("position", "above"), ("position", "below"), ("velocity", "above")}
    above = kinds["position", "above"]
    assert above.joint == 0 and above.name == "joint1" and above.t_first == 0.0
    assert above.worst == pytest.approx(1.0, abs=1e-9) and above.limit == 0.5
    below = kinds["position", "below"]
    assert below.worst == pytest.approx(-1.0, abs=1e-4)  # conservative swing, 1 ms samples
    first = res.t[np.argmax(res.q[:, 0] < -0.5)]
    assert below.t_first == first
    # Peak speed at the bottom: ½ J v² = 3.75 (1 − cos 1).
    vmax = np.sqrt(2 * K_GRAV * (1 - np.cos(1.0)) / J_TOT)
    assert kinds["velocity", "above"].worst == pytest.approx(vmax, rel=1e-6)
    assert simulate(load("one_dof_arm"), None, 0.1, [0.1]).limit_violations == ()


# --------------------------------------------------------------------------- sampling


class Counting:
    sampled = True

    def __init__(self):
        self.times = []

    def reset(self):
        self.times = []

    def torque(self, t, q, qd):
        self.times.append(t)
        return np.array([-2.0 * q[0] - 0.1 * qd[0]])


def test_zero_order_hold_with_a_control_period():
    arm = load("one_dof_arm")
    ctrl = Counting()
    res = simulate(arm, ctrl, 1.0, [0.3], method="rk4", dt=1e-3, control_period=5e-3)
    np.testing.assert_allclose(ctrl.times, np.arange(200) * 5e-3, rtol=0, atol=1e-15)
    assert res.controller_calls == 200 and res.control_period == pytest.approx(5e-3)
    held = res.tau[:-1, 0].reshape(200, 5)
    assert np.all(held == held[:, :1])
    # The adaptive integrator with the same hold integrates the same piecewise ODE.
    adaptive = simulate(
        arm, ctrl, 1.0, [0.3], method="DOP853", rtol=1e-12, atol=1e-12, control_period=5e-3
    )
    assert len(ctrl.times) == 200  # reset() cleared the list before the run
    np.testing.assert_allclose(adaptive.q, res.q, rtol=0, atol=1e-8)


def test_sampled_controller_needs_a_hold_with_adaptive_methods():
    arm = load("one_dof_arm")
    pid = PID(10.0, 1.0, 1.0, [0.0])
    with pytest.raises(ValueError, match="control_period"):
        simulate(arm, pid, 1.0, [0.1], method="DOP853")
    res = simulate(arm, pid, 0.1, [0.1], method="DOP853", control_period=1e-3)
    assert res.success and res.controller_calls == 100


def test_result_shapes_and_energy_against_the_dynamics_functions():
    panda = load("panda")
    q0 = np.array([0.3, -0.5, 0.2, -1.8, 0.1, 1.5, 0.4])
    ctrl = PD(20.0, 2.0, q0)
    res = simulate(panda, ctrl, 0.05, q0, np.full(7, 0.5), method="rk4", dt=1e-3)
    assert res.t.shape == (51,) and res.q.shape == res.qd.shape == res.tau.shape == (51, 7)
    assert res.energy.shape == (51,)
    b = robodyn.mass_matrix(panda, res.q)
    kin = 0.5 * np.einsum("ki,kij,kj->k", res.qd, b, res.qd)
    np.testing.assert_allclose(res.kinetic, kin, rtol=1e-12)
    np.testing.assert_allclose(res.energy, kin + robodyn.potential_energy(panda, res.q), 1e-12)
    qdd = robodyn.forward_dynamics(panda, res.q, res.qd, res.tau)
    np.testing.assert_allclose(res.qdd, qdd, rtol=1e-12, atol=1e-12)
    # The last step is shortened to end exactly at t_final.
    short = simulate(panda, None, 0.0105, q0, method="semi_implicit_euler", dt=1e-3)
    assert short.t.shape == (12,) and short.t[-1] == 0.0105


def test_invalid_arguments_name_the_argument():
    arm = load("one_dof_arm")
    cases = [
        ({"t_final": -1.0}, "t_final"),
        ({"q0": [0.1, 0.2]}, "q0"),
        ({"qd0": [np.nan]}, "qd0"),
        ({"method": "euler"}, "method"),
        ({"dt": 0.0}, "dt"),
        ({"control_period": 1.5e-3}, "control_period"),
        ({"rtol": -1.0}, "rtol"),
        ({"controller": object()}, "controller"),
        ({"controller": Constant([1.0, 2.0])}, r"shape \(1,\)"),
        ({"f_ext": np.zeros((2, 6))}, "f_ext"),
        ({"v_eps": -1.0}, "v_eps"),
        ({"model": object()}, "model"),
    ]
    base = {"model": arm, "controller": None, "t_final": 0.01, "q0": [0.1]}
    for change, match in cases:
        kw = {**base, **change}
        args = [kw.pop(k) for k in ("model", "controller", "t_final", "q0")]
        with pytest.raises(ValueError, match=match):
            simulate(*args, **kw)


# --------------------------------------------------------------------------- errors

# One fixed step of each kind and one adaptive method: every method must blame the same.
ERROR_METHODS = ["rk4", "semi_implicit_euler", "DOP853"]
T_BAD = 0.012  # s: the controller misbehaves from this time on (sample 12 at dt = 1 ms)


class BadAfter:
    """A controller returning ``value`` (or raising it) from ``T_BAD`` on, zero before."""

    def __init__(self, value, n=1):
        self.value, self.n = value, n

    def torque(self, t, q, qd):
        if t < T_BAD:
            return np.zeros(self.n)
        if isinstance(self.value, BaseException):
            raise self.value
        return self.value


def _bad_time(message) -> float:
    return float(re.search(r"at t = ([0-9.e+-]+) s", message).group(1))


@pytest.mark.parametrize("method", ERROR_METHODS)
@pytest.mark.parametrize("value", [np.array([1e300]), np.array([np.nan]), np.array([-np.inf])])
def test_a_bad_controller_torque_is_named_with_its_time(method, value):
    # At 641f096: rk4 said "qd contains non-finite values", the adaptive method raised a
    # bare RuntimeError from solve_ivp.
    arm = load("one_dof_arm")
    with pytest.raises(
        ValueError, match=r"controller returned non-finite or out-of-range torque"
    ) as info:
        simulate(arm, BadAfter(value), 0.05, [0.1], method=method, dt=1e-3)
    t = _bad_time(str(info.value))
    # Fixed steps sample the controller on the grid (exactly T_BAD); the adaptive method
    # evaluates it at its own times, first past T_BAD within one step of 1 ms or less here.
    if method in ("rk4", "semi_implicit_euler"):
        assert t == T_BAD
    else:
        assert T_BAD <= t < T_BAD + 1e-2


@pytest.mark.parametrize("method", ERROR_METHODS)
@pytest.mark.parametrize(
    "value, match",
    [
        (np.zeros(2), r"must return shape \(1,\), got \(2,\) at t = "),
        ("abc", r"must return an array of 1 numbers, got str 'abc' at t = "),
        (object(), r"must return an array of 1 numbers, got object .* at t = "),
    ],
)
def test_a_controller_returning_the_wrong_thing_is_named_with_its_time(method, value, match):
    arm = load("one_dof_arm")
    with pytest.raises(ValueError, match=r"controller\.torque\(t, q, qd\) " + match) as info:
        simulate(arm, BadAfter(value), 0.05, [0.1], method=method, dt=1e-3)
    assert T_BAD <= _bad_time(str(info.value)) < T_BAD + 1e-2


@pytest.mark.parametrize("method", ERROR_METHODS)
def test_a_controller_that_raises_surfaces_its_own_exception_with_the_time(method):
    arm = load("one_dof_arm")
    error = ZeroDivisionError("the user's own bug")
    with pytest.raises(ZeroDivisionError, match="the user's own bug") as info:
        simulate(arm, BadAfter(error), 0.05, [0.1], method=method, dt=1e-3)
    assert info.value is error  # unchanged, not wrapped
    if sys.version_info >= (3, 11):  # add_note: Python 3.11+
        (note,) = info.value.__notes__
        assert "controller.torque" in note
        assert T_BAD <= _bad_time(note) < T_BAD + 1e-2


@pytest.mark.parametrize("method", ERROR_METHODS)
def test_a_state_leaving_the_accepted_range_is_named_a_divergence_with_its_time(method):
    # A constant torque 1e28 N·m on J = 0.0785 kg·m² (lecture notes 001) accelerates at
    # a = 1.27e29 rad/s²; q = a t² / 2 passes the accepted ±1e30 at t = sqrt(2e30 / a)
    # = 3.96 s, long before gravity (3.75 N·m) matters. At 641f096 nothing was raised.
    arm = load("one_dof_arm")
    t_cross = np.sqrt(2e30 / (1e28 / J_TOT))
    with pytest.raises(RuntimeError, match=rf"the {method} integration diverged near t = ") as e:
        simulate(arm, Constant([1e28]), 6.0, [0.0], method=method, dt=1e-2)
    t = float(re.search(r"near t = ([0-9.e+-]+) s", str(e.value)).group(1))
    # The fixed steps find it at the first sample past t_cross (RK4: within its stages,
    # one step before); the adaptive method at one of its trial points after t_cross.
    assert t_cross - 0.02 <= t <= 6.0


@pytest.mark.parametrize("method", ["rk4", "semi_implicit_euler"])
def test_an_unstable_fixed_step_is_named_a_divergence(method):
    stiff = load("one_dof_arm").replace(
        actuators=[robodyn.Actuator(rotor_inertia=IM, stiffness=1e6)]
    )  # ω = 3570 rad/s: h ω = 36 at dt = 10 ms, outside both methods' stability regions
    with pytest.raises(RuntimeError, match=rf"{method} integration diverged near t = \d"):
        simulate(stiff, None, 10.0, [0.1], method=method, dt=1e-2)


def test_a_state_made_singular_by_divergence_is_a_divergence(example_urdf):
    # The URDF Panda falling freely, semi-implicit Euler at 10 ms (unstable for its
    # light fingers): at t = 3 s the fingers are ~1e13 m out, finite and within the
    # state bound, and B(q) is singular to round-off there. That is the integration's
    # failure, reported as simulate's RuntimeError with the time (before: forward_dynamics'
    # "B(q) is singular" ValueError, as if the model were bad). At t = 0 a singular B(q)
    # is still the model's ValueError (tests/test_robustness_model.py).
    panda = robodyn.load_urdf(example_urdf("panda"))
    assert panda.massless_joints == ()
    with pytest.raises(RuntimeError, match=r"became singular near t = [0-9.]+ s.*diverged") as e:
        simulate(panda, None, 10.0, np.zeros(panda.n), method="semi_implicit_euler", dt=1e-2)
    assert "use a smaller dt" in str(e.value) and "B(q) is singular" in str(e.value)
    run = simulate(panda, None, 2.0, np.zeros(panda.n), method="semi_implicit_euler", dt=1e-3)
    assert run.success  # a stable step integrates the same fall


# --------------------------------------------------------------------------- MuJoCo


def test_fixed_step_integrators_match_mujoco_on_the_panda_urdf(example_urdf):
    # MuJoCo 3+ (its own URDF reader, visuals and collisions stripped, contacts and
    # constraints off, timestep 1 ms) steps the same model with the same RK4 and, without
    # damping, the same semi-implicit Euler: the trajectories agree (measured with MuJoCo
    # 4.0.1: 1e-13 rad after 1 s; chaos amplifies rounding later).
    # The test extra installs MuJoCo; where CI (or ROBODYN_REQUIRE_ORACLES) is set a
    # missing MuJoCo fails this oracle instead of skipping it.
    if os.environ.get("CI") or os.environ.get("ROBODYN_REQUIRE_ORACLES"):
        import mujoco
    else:
        mujoco = pytest.importorskip("mujoco")

    path = example_urdf("panda")
    text = re.sub(r"<(visual|collision)\b.*?</\1>", "", path.read_text(), flags=re.S)
    mj = mujoco.MjModel.from_xml_string(text)
    mj.opt.timestep = 1e-3
    mj.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    mj.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    model = robodyn.load_urdf(path)
    assert mj.nv == model.n
    q0 = np.concatenate([[0.3, -0.5, 0.2, -1.8, 0.1, 1.5, 0.4], [0.01, 0.02]])
    steps = 200 if JIT_DISABLED else 1000
    runs = (
        (mujoco.mjtIntegrator.mjINT_RK4, "rk4", model),
        (
            mujoco.mjtIntegrator.mjINT_EULER,
            "semi_implicit_euler",
            simplified(model, drop_friction=True),
        ),
    )
    for integrator, method, ours in runs:
        if method == "semi_implicit_euler":
            mj.dof_damping[:] = 0.0  # MuJoCo's Euler integrates damping implicitly
        mj.opt.integrator = integrator
        data = mujoco.MjData(mj)
        data.qpos[:] = q0
        qs = np.empty((steps, model.n))
        for k in range(steps):
            mujoco.mj_step(mj, data)
            qs[k] = data.qpos
        res = simulate(ours, None, steps * 1e-3, q0, method=method, dt=1e-3)
        # The arm falls under gravity, not a trivial rest: joint 2 moves > 0.1 rad (measured
        # 0.20 rad in the 0.2 s of JIT-disabled runs, 3.5 rad in 1 s).
        assert np.ptp(qs[:, 1]) > 0.1
        np.testing.assert_allclose(res.q[1:], qs, rtol=0, atol=1e-9)
