"""robodyn.control and robodyn.simulate.compare_control: controllers in the loop.

Oracles: the closed loop of computed-torque control with the exact model is the linear
ë + K_d ė + K_p e = 0 (so a trajectory that starts on the reference is tracked up to
the integrator's error); the 1-DOF exercise arm (lecture notes 001: J = 0.0785 kg·m²,
gravity torque 3.75 sin θ N·m) under PD settles where K_p (θ_d − θ) = 3.75 sin θ, under
gravity-compensated PD or PID at θ_d (Takegaki & Arimoto 1981,
doi:10.1115/1.3139651).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import brentq

import robodyn
from conftest import JIT_DISABLED
from robodyn.models import load
from robodyn.motion.trajectory import minimum_jerk, polynomial
from robodyn.simulation.control import (
    PD,
    PID,
    ComputedTorque,
    FeedForwardPD,
    GravityCompensatedPD,
    ModelDynamics,
    Reference,
    as_dynamics,
    coulomb_torque,
)
from robodyn.simulation.integration import choose_v_eps, simulate
from robodyn.simulation.lookup import lookup_table
from robodyn.simulation.simplification import simplified, small_angle
from robodyn.simulation.tracking import compare_control

K_GRAV = 3.75  # N m, lecture notes 001: (m l/2 + M l) g
# PUMA 560 quintic, rest to rest (rad), shortened when the kernels run as Python.
QA = np.array([0.0, 0.8, -2.5, 0.3, 0.5, 0.0])
QB = np.array([1.0, 0.2, -1.8, -0.5, 1.0, 1.2])
T_MOVE = 0.4 if JIT_DISABLED else 2.0


def quintic(duration=T_MOVE, rate=1000):
    return polynomial(np.stack([QA, QB]), [0.0, duration], rate=rate, order=5)


def tracking_error(res, reference):
    return np.abs(res.q - Reference(reference).sample(res.t)[0]).max(axis=0)


# --------------------------------------------------------------------------- computed torque


@pytest.fixture(scope="module")
def puma():
    return load("puma560")


def test_computed_torque_exact_model_tracks_a_quintic_on_the_puma(puma):
    # Continuous-time control, tight tolerances; the controller's model is the plant as
    # simulated (its Coulomb friction regularised with the simulation's v_eps).
    traj = quintic()
    ctrl = ComputedTorque(ModelDynamics(puma, v_eps=1e-3), 100.0, 20.0, traj)
    res = simulate(
        puma, ctrl, T_MOVE + 0.2, QA, method="DOP853", rtol=1e-10, atol=1e-10, v_eps=1e-3
    )
    err = tracking_error(res, traj)
    assert err.max() < 1e-6  # measured 1.5e-10 (2 s move), 3.9e-11 (0.4 s)
    # The joints really moved, and at the end they rest on the goal.
    np.testing.assert_allclose(res.q[-1], QB, rtol=0, atol=1e-6)


def test_computed_torque_with_masses_wrong_by_10_percent(puma):
    traj = quintic()
    v_eps = 1e-3
    exact = ComputedTorque(ModelDynamics(puma, v_eps=v_eps), 100.0, 20.0, traj)
    wrong_model = puma.replace(mass=puma.mass * 1.1)
    wrong = ComputedTorque(ModelDynamics(wrong_model, v_eps=v_eps), 100.0, 20.0, traj)
    opts = {"method": "DOP853", "rtol": 1e-10, "atol": 1e-10, "v_eps": v_eps}
    e_exact = tracking_error(simulate(puma, exact, T_MOVE, QA, **opts), traj).max()
    e_wrong = tracking_error(simulate(puma, wrong, T_MOVE, QA, **opts), traj)
    # Larger, bounded, reported: measured 8.1e-3 rad on the 2 s move, 1.1e-2 on 0.4 s.
    assert e_wrong.max() > 1000 * e_exact
    assert e_wrong.max() < 2e-2


def test_pd_gains_reduce_the_error_monotonically(puma):
    # Computed torque with the wrong masses, K_d = 2 sqrt(K_p) (critically damped):
    # the residual is rejected better as the gains grow (RK4, 1 kHz hold).
    traj = quintic()
    wrong = puma.replace(mass=puma.mass * 1.1)
    errors = []
    for kp in (25.0, 100.0, 400.0, 1600.0):
        ctrl = ComputedTorque(wrong, kp, 2 * np.sqrt(kp), traj)
        res = simulate(puma, ctrl, T_MOVE, QA, method="rk4", dt=1e-3)
        errors.append(tracking_error(res, traj).max())
    # Measured (2 s move): 4.4e-2, 1.3e-2, 4.0e-3, 1.2e-3 rad.
    assert all(a > 1.2 * b for a, b in itertools.pairwise(errors))


def test_feedforward_pd_beats_pd_and_the_exact_feedforward_beats_the_wrong_one(puma):
    traj = quintic()
    kp = np.array([400.0, 400.0, 400.0, 40.0, 40.0, 40.0])
    kd = 2 * np.sqrt(kp) * 0.5
    runs = {}
    for name, ctrl in {
        "pd": PD(kp, kd, traj),
        "gravity pd": GravityCompensatedPD(puma, kp, kd, traj),
        "feedforward exact": FeedForwardPD(ModelDynamics(puma, v_eps=0.02), kp, kd, traj),
        "feedforward wrong": FeedForwardPD(puma.replace(mass=puma.mass * 1.1), kp, kd, traj),
    }.items():
        res = simulate(puma, ctrl, T_MOVE, QA, method="rk4", dt=1e-3, v_eps=0.02)
        runs[name] = tracking_error(res, traj).max()
    # Measured (2 s move): PD 0.104 rad, gravity-compensated PD 0.104, feed-forward with
    # the wrong masses 1.2e-2, with the exact model 4.7e-5 (0.4 s move: 0.41, 0.40,
    # 2.2e-2, 2.1e-3).
    assert runs["gravity pd"] < runs["pd"]
    assert runs["feedforward wrong"] < 0.2 * runs["gravity pd"]
    assert runs["feedforward exact"] < 0.2 * runs["feedforward wrong"]


def test_computed_torque_accepts_tables_and_small_angle_models(puma):
    traj = quintic(duration=0.3, rate=1000)
    table = lookup_table(puma, 5)
    lin = small_angle(puma, q_ref=QA)
    for model in (table, lin, simplified(puma, drop_friction=True)):
        ctrl = ComputedTorque(model, 400.0, 40.0, traj)
        tau = ctrl.torque(0.1, traj.q[100], traj.qd[100])
        assert tau.shape == (6,) and np.isfinite(tau).all()


# --------------------------------------------------------------------------- 1-DOF regulation


def test_pd_gravity_compensation_and_pid_on_the_one_dof_arm():
    arm = load("one_dof_arm").replace(
        actuators=[robodyn.Actuator(rotor_inertia=10e-4, viscous=0.05)]
    )
    target, kp, kd = 0.8, 20.0, 1.0
    t_final = 3.0 if JIT_DISABLED else 8.0
    opts = {"method": "rk4", "dt": 1e-3}
    pd = simulate(arm, PD(kp, kd, [target]), t_final, [0.0], **opts)
    # PD alone settles where K_p (θ_d − θ) = 3.75 sin θ.
    settle = brentq(lambda x: kp * (target - x) - K_GRAV * np.sin(x), 0.0, target)
    assert pd.q[-1, 0] == pytest.approx(settle, abs=1e-6)
    assert abs(pd.q[-1, 0] - target) > 0.1
    gc = simulate(arm, GravityCompensatedPD(arm, kp, kd, [target]), t_final, [0.0], **opts)
    assert gc.q[-1, 0] == pytest.approx(target, abs=1e-6)
    pid = simulate(arm, PID(kp, 40.0, kd, [target]), t_final, [0.0], **opts)
    assert abs(pid.q[-1, 0] - target) < 2e-2 * abs(pd.q[-1, 0] - target)


def test_pid_integral_and_its_checks():
    pid = PID(2.0, 3.0, 0.5, [1.0])
    q, qd = np.zeros(1), np.zeros(1)
    np.testing.assert_allclose(pid.torque(0.0, q, qd), [2.0], rtol=1e-15)
    np.testing.assert_allclose(pid.torque(0.5, q, qd), [2.0 + 3.0 * 0.5], rtol=1e-15)
    np.testing.assert_allclose(pid.integral, [0.5], rtol=1e-15)
    with pytest.raises(ValueError, match="non-decreasing"):
        pid.torque(0.1, q, qd)
    pid.reset()
    np.testing.assert_allclose(pid.torque(0.1, q, qd), [2.0], rtol=1e-15)
    clamped = PID(0.0, 1.0, 0.0, [1.0], integral_limit=0.2)
    clamped.torque(0.0, q, qd)
    np.testing.assert_allclose(clamped.torque(10.0, q, qd), [0.2], rtol=1e-15)


# --------------------------------------------------------------------------- pieces


def test_reference_interpolation():
    traj = minimum_jerk([0.0, 1.0], [1.0, -0.5], 1.0, rate=50)
    ref = Reference(traj)
    for k in (0, 7, 50):
        q, qd, qdd = ref(traj.t[k])
        np.testing.assert_allclose(q, traj.q[k], rtol=0, atol=1e-14)
        np.testing.assert_allclose(qd, traj.qd[k], rtol=0, atol=1e-13)
        np.testing.assert_allclose(qdd, traj.qdd[k], rtol=0, atol=1e-12)
    # Between samples: the interpolant is the quintic Hermite of (q, q̇, q̈), exact for
    # the minimum-jerk quintic (here sampled at 50 Hz) against its closed form.
    t = np.linspace(0.0, 1.0, 997)[:, None]
    delta = np.array([1.0, -1.5])
    exact_q = np.array([0.0, 1.0]) + delta * (10 * t**3 - 15 * t**4 + 6 * t**5)
    exact_qd = delta * (30 * t**2 - 60 * t**3 + 30 * t**4)
    exact_qdd = delta * (60 * t - 180 * t**2 + 120 * t**3)
    q, qd, qdd = ref.sample(t[:, 0])
    np.testing.assert_allclose(q, exact_q, rtol=0, atol=1e-13)
    np.testing.assert_allclose(qd, exact_qd, rtol=0, atol=1e-11)
    np.testing.assert_allclose(qdd, exact_qdd, rtol=0, atol=1e-9)
    # A sine sampled at 100 Hz: the error is O(h⁶) (bound h⁶/720 ω⁶ + ... < 1e-9 here).
    t_s = np.arange(101) / 100
    w = 2 * np.pi
    sine = robodyn.trajectory.Trajectory(
        t_s,
        np.sin(w * t_s)[:, None],
        w * np.cos(w * t_s)[:, None],
        -w * w * np.sin(w * t_s)[:, None],
    )
    tt = np.linspace(0, 1, 333)
    np.testing.assert_allclose(Reference(sine).sample(tt)[0][:, 0], np.sin(w * tt), 0, 1e-9)
    # Held outside the samples; set points and callables.
    np.testing.assert_array_equal(ref(5.0)[0], traj.q[-1])
    point = Reference([0.3, 0.4])
    np.testing.assert_array_equal(point(1.0)[1], [0.0, 0.0])
    func = Reference(lambda t: (np.array([t]), np.array([1.0]), np.array([0.0])))
    assert func.n == 1 and func(2.0)[0][0] == 2.0
    with pytest.raises(ValueError, match="three arrays"):
        Reference(lambda t: 1.0)
    with pytest.raises(ValueError, match="reference"):
        Reference(np.zeros((2, 2)))


def test_model_dynamics_is_the_library(puma, rng):
    q = rng.uniform(-1, 1, (5, 6))
    qd = rng.uniform(-1, 1, (5, 6))
    qdd = rng.uniform(-1, 1, (5, 6))
    dyn = as_dynamics(puma)
    assert isinstance(dyn, ModelDynamics)
    np.testing.assert_allclose(
        dyn.inverse_dynamics(q, qd, qdd), robodyn.inverse_dynamics(puma, q, qd, qdd), 1e-13
    )
    np.testing.assert_allclose(
        dyn.nonlinear_effects(q, qd), robodyn.nonlinear_effects(puma, q, qd), 1e-13
    )
    np.testing.assert_allclose(dyn.gravity_torque(q), robodyn.gravity_torque(puma, q), 1e-13)
    np.testing.assert_allclose(dyn.mass_matrix(q), robodyn.mass_matrix(puma, q), 1e-13)
    # The regularised law: exact torque minus sign-Coulomb plus tanh-Coulomb.
    reg = ModelDynamics(puma, v_eps=0.1)
    sign = coulomb_torque(puma, qd)
    tanh = np.where(qd > 0, puma.coulomb_pos, puma.coulomb_neg) * np.tanh(qd / 0.1)
    np.testing.assert_allclose(
        reg.inverse_dynamics(q, qd, qdd),
        robodyn.inverse_dynamics(puma, q, qd, qdd) - sign + tanh,
        rtol=1e-12,
        atol=1e-10,
    )
    np.testing.assert_allclose(sign, np.where(qd > 0, puma.coulomb_pos, -puma.coulomb_neg))
    with pytest.raises(ValueError, match="dynamics provider"):
        as_dynamics(object())


def test_controller_arguments_are_checked(puma):
    traj = quintic(0.2)
    with pytest.raises(ValueError, match="kp"):
        PD(np.ones(3), 1.0, traj)
    with pytest.raises(ValueError, match="kd"):
        ComputedTorque(puma, 1.0, -1.0, traj)
    with pytest.raises(ValueError, match="joints"):
        ComputedTorque(puma, 1.0, 1.0, [0.0, 0.0])
    with pytest.raises(ValueError, match="model"):
        GravityCompensatedPD("puma", 1.0, 1.0, traj)
    with pytest.raises(ValueError, match="integral_limit"):
        PID(1.0, 1.0, 1.0, [0.0], integral_limit=0.0)
    # At 641f096 a bool was taken as the gain 1.0 and a string escaped NumPy's message.
    for bad in (True, "abc", None, [True]):
        with pytest.raises(ValueError, match=r"^kp must be a number >= 0 or one per joint"):
            PD(bad, 1.0, [0.0])
        with pytest.raises(ValueError, match=r"^integral_limit must be a number > 0"):
            PID(1.0, 1.0, 1.0, [0.0], integral_limit=bad)


# --------------------------------------------------------------------------- compare


def test_compare_control_tabulates_the_compromises(puma):
    traj = quintic()
    v_eps = choose_v_eps(puma, QA, method="rk4", dt=1e-3)
    grid = 5 if JIT_DISABLED else 9
    models = {
        "no friction": simplified(puma, drop_friction=True),
        "mass +10%": puma.replace(mass=puma.mass * 1.1),
        "table": lookup_table(puma, grid, v_eps=v_eps),
    }
    cmp = compare_control(puma, traj, models, kp=400.0, kd=40.0)
    assert list(cmp.rows) == ["exact", "no friction", "mass +10%", "table"]
    assert cmp.v_eps == pytest.approx(v_eps)
    rows = cmp.rows
    exact = rows["exact"]
    np.testing.assert_array_equal(exact.max_torque_difference, np.zeros(6))
    # Measured (2 s move, RK4 at 1 kHz, hold): exact 8.1e-5 rad (the hold's lag),
    # table (9 points, cubic) 1.4e-4, mass +10 % 2.0e-3, no friction 3.2e-2; the 0.4 s
    # move (no JIT): exact 4.9e-4.
    assert exact.max_error.max() < (1e-3 if JIT_DISABLED else 2e-4)
    for name in models:
        assert rows[name].max_error.max() > exact.max_error.max()
        assert rows[name].max_torque_difference.max() > 1e-3
    assert rows["table"].max_error.max() < rows["mass +10%"].max_error.max()
    assert rows["mass +10%"].max_error.max() < rows["no friction"].max_error.max()
    for row in rows.values():
        assert np.all(row.rms_error <= row.max_error)
        assert np.all(row.rms_torque_difference <= row.max_torque_difference)
    text = cmp.table()
    assert text.count("\n") == 1 + 4 * 6 and "mass +10%" in text
    with pytest.raises(ValueError, match="exact"):
        compare_control(puma, traj, {"exact": puma})
    with pytest.raises(ValueError, match="models"):
        compare_control(puma, traj, {})
