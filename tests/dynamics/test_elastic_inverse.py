"""The elastic-joint inverse model: closed forms (1-DOF), round trips through the direct
model, convergence to the rigid model as K → ∞, damped transmissions, the torque report
and the rigid-vs-elastic comparison."""

from __future__ import annotations

import numpy as np
import pytest

import robodyn as rd
from robodyn.dynamics.elastic import elastic_forward_dynamics, elastic_model
from robodyn.dynamics.elastic_inverse import elastic_inverse_dynamics, trajectory_inverse
from robodyn.model import Actuator
from robodyn.models import one_dof_arm
from robodyn.motion.trajectory import Trajectory
from robodyn.report.elastic import elastic_comparison

# The lecture's 1-DOF arm (seeds/001, SetParams1Arm.m) with a gear and viscous friction.
IM, IARM, M_ARM, L, M_LOAD, G = 10e-4, 150e-4, 1.0, 0.25, 1.0, 10.0
N, KVIS = 5.0, 0.02
I_LINK = IARM + M_LOAD * L * L
G0 = (M_ARM * L / 2 + M_LOAD * L) * G
AMP, FREQ = 0.5, 1.0  # rad, Hz (the lecture's Amp = 5 is also covered below)


def _arm(k_vis=KVIS):
    return one_dof_arm.build(n=N, k_vis=k_vis)


def _sine(amp, w, t):
    """q = amp sin(w t) and its first four derivatives, each shaped like t."""
    s, c = np.sin(w * t), np.cos(w * t)
    return amp * s, amp * w * c, -amp * w**2 * s, -amp * w**3 * c, amp * w**4 * s


def _closed_form(K, t, amp=AMP, w=2 * np.pi * FREQ):
    """The 1-DOF elastic arm's motor torque for q = amp sin wt, derived by hand:
    τ_J = I q̈ + G0 sin q, θ = q + τ_J/K, τ = N² Im θ̈ + k_vis θ̇ + τ_J."""
    q, qd, qdd, q3, q4 = _sine(amp, w, t)
    tj = I_LINK * qdd + G0 * np.sin(q)
    tjd = I_LINK * q3 + G0 * np.cos(q) * qd
    tjdd = I_LINK * q4 + G0 * (np.cos(q) * qdd - np.sin(q) * qd**2)
    return N * N * IM * (qdd + tjdd / K) + KVIS * (qd + tjd / K) + tj, q + tj / K


def _simulate_from(em, tau, t_final, start):
    """The elastic model simulated under ``tau(t)`` from the link state ``start`` (q, q̇,
    q̈, q⁽³⁾, q⁽⁴⁾ at t = 0) with the motors where the inverse model puts them."""
    motors = elastic_inverse_dynamics(em, *start)
    sim = rd.simulate(
        em,
        tau,
        t_final,
        np.concatenate([start[0], motors.motor_q]),
        np.concatenate([start[1], motors.motor_qd]),
        rtol=1e-12,
        atol=1e-12,
        dt=0.01,
    )
    assert sim.success, sim.reason
    return sim


@pytest.mark.parametrize("amp", [AMP, 5.0])
def test_one_dof_motor_torque_equals_the_closed_form(amp):
    K = 300.0
    em = elastic_model(_arm(), stiffness=K)
    t = np.linspace(0.0, 2.0, 41)
    q, qd, qdd, q3, q4 = (a[:, None] for a in _sine(amp, 2 * np.pi, t))
    res = elastic_inverse_dynamics(em, q, qd, qdd, q3, q4)
    tau, theta = _closed_form(K, t, amp)
    scale = np.abs(tau).max()
    np.testing.assert_allclose(res.tau[:, 0], tau, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(res.motor_q[:, 0], theta, rtol=0, atol=1e-12 * abs(amp))
    np.testing.assert_allclose(res.deflection, res.motor_q - q, atol=1e-15)
    # the transmission torque satisfies the link equation
    np.testing.assert_allclose(
        res.transmission[:, 0], I_LINK * qdd[:, 0] + G0 * np.sin(q[:, 0]), atol=1e-12 * scale
    )


def test_one_dof_direct_model_under_that_torque_reproduces_the_motion():
    K = 300.0
    em = elastic_model(_arm(), stiffness=K)
    w = 2 * np.pi * FREQ

    def tau(t):
        return np.atleast_1d(_closed_form(K, np.asarray(t, dtype=float), AMP, w)[0])

    sim = _simulate_from(em, tau, 2.0, [np.atleast_1d(x) for x in _sine(AMP, w, 0.0)])
    q_want = _sine(AMP, w, sim.t)[0]
    assert np.abs(sim.q[:, 0] - q_want).max() < 1e-8
    np.testing.assert_allclose(sim.tau[:, 0], tau(sim.t), atol=1e-12)


def test_one_dof_torque_converges_to_the_rigid_model_as_one_over_k():
    """τ_elastic − τ_rigid = (J_m τ̈_J + F_v τ̇_J)/K exactly for this model: the peak
    difference falls tenfold for each tenfold stiffer transmission."""
    arm = _arm()
    t = np.linspace(0.0, 1.0, 201)
    q, qd, qdd, q3, q4 = (a[:, None] for a in _sine(AMP, 2 * np.pi, t))
    rigid = rd.inverse_dynamics(arm, q, qd, qdd)
    peaks = []
    for K in (1e2, 1e3, 1e4, 1e5):
        el = elastic_inverse_dynamics(elastic_model(arm, stiffness=K), q, qd, qdd, q3, q4)
        peaks.append(np.abs(el.tau - rigid).max())
    ratios = np.array(peaks[:-1]) / np.array(peaks[1:])
    np.testing.assert_allclose(ratios, 10.0, rtol=1e-6)
    assert peaks[-1] < 1e-3 * np.abs(rigid).max()


def _geared(model, ratio=50.0, rotor=2e-5):
    """``model`` with a gear and rotor inertia on every joint and no friction."""
    acts = [Actuator(gear_ratio=ratio, rotor_inertia=rotor) for _ in range(model.n)]
    return model.replace(actuators=acts)


def _sines(n, t):
    """A smooth motion of n joints (sums of two sines), its derivatives up to q⁽⁴⁾."""
    t = np.asarray(t, dtype=float)[..., None]
    k = np.arange(n)
    a1, w1 = 0.3 / (1 + 0.2 * k), 2.0 + 0.7 * k
    a2, w2 = 0.1, 5.0 - 0.3 * k
    out = []
    for d in range(5):
        s1 = np.sin(w1 * t + d * np.pi / 2) * a1 * w1**d
        s2 = np.sin(w2 * t + 0.4 + d * np.pi / 2) * a2 * w2**d
        out.append(s1 + s2 + (0.2 * k if d == 0 else 0.0))
    return out


def test_panda_inverse_then_direct_round_trip():
    arm = _geared(rd.models.load("panda"))
    em = elastic_model(arm, stiffness=np.linspace(4000.0, 1500.0, arm.n))
    n = arm.n

    def tau(t):
        return elastic_inverse_dynamics(em, *_sines(n, t)).tau

    sim = _simulate_from(em, tau, 0.5, _sines(n, 0.0))
    want = _sines(n, sim.t)
    assert np.abs(sim.q - want[0]).max() < 1e-8
    assert np.abs(sim.motor_q - elastic_inverse_dynamics(em, *want).motor_q).max() < 1e-8


def test_inverse_is_the_direct_models_inverse_at_each_state():
    """Feeding the inverse model's (q, θ, τ) to the direct model returns q̈ and θ̈."""
    arm = _geared(rd.models.load("ur5"))
    em = elastic_model(arm, stiffness=2500.0)
    states = _sines(arm.n, np.linspace(0, 1, 7))
    inv = elastic_inverse_dynamics(em, *states)
    qdd, motor_qdd = elastic_forward_dynamics(
        em, states[0], states[1], inv.motor_q, inv.motor_qd, inv.tau
    )
    np.testing.assert_allclose(qdd, states[2], atol=1e-9 * np.abs(states[2]).max())
    np.testing.assert_allclose(motor_qdd, inv.motor_qdd, atol=1e-9 * np.abs(inv.motor_qdd).max())


def _trajectory(n, t):
    q, qd, qdd, q3, q4 = _sines(n, t)
    return Trajectory(t, q, qd, qdd, "two sines", qddd=q3, qdddd=q4)


def test_damped_transmission_along_a_trajectory_is_the_direct_models_inverse():
    """With D > 0 the deflection solves D δ̇ + K δ = τ_J (integrated between samples);
    at every sample the direct model given (q, θ, τ) returns the desired q̈ and θ̈."""
    arm = _geared(rd.models.load("ur5"))
    em = elastic_model(arm, stiffness=3000.0, damping=np.geomspace(300.0, 1.0, arm.n))
    traj = _trajectory(arm.n, np.linspace(0.0, 1.0, 1001))
    inv = trajectory_inverse(em, traj)
    defl_d = inv.motor_qd - traj.qd
    np.testing.assert_allclose(
        inv.transmission,
        em.stiffness * inv.deflection + em.damping * defl_d,
        atol=1e-6 * np.abs(inv.transmission).max(),
    )
    # the filter's solution against SciPy's integration of D δ̇ + K δ = τ_J(t) with the
    # exact τ_J(t) of the analytic motion (time constants D/K from 0.1 s to 0.3 ms)
    from scipy.integrate import solve_ivp

    from robodyn.dynamics.time_derivatives import torque_rates

    k, d = em.stiffness, em.damping
    ref = solve_ivp(
        lambda s, x: (torque_rates(arm, *_sines(arm.n, s)).tau - k * x) / d,
        (0.0, 1.0),
        inv.deflection[0],
        t_eval=traj.t,
        method="Radau",
        rtol=1e-11,
        atol=1e-13,
    )
    err = np.abs(ref.y.T - inv.deflection).max(axis=0)
    assert (err < 1e-8 * np.abs(inv.deflection).max(axis=0)).all(), err
    qdd, motor_qdd = elastic_forward_dynamics(
        em, traj.q, traj.qd, inv.motor_q, inv.motor_qd, inv.tau
    )
    np.testing.assert_allclose(qdd, traj.qdd, atol=1e-8 * np.abs(traj.qdd).max())
    np.testing.assert_allclose(motor_qdd, inv.motor_qdd, atol=1e-8 * np.abs(inv.motor_qdd).max())


def test_damping_refused_at_a_single_state_and_trajectory_needs_its_snap():
    arm = _geared(rd.models.load("ur5"))
    em = elastic_model(arm, stiffness=3000.0, damping=1.0)
    with pytest.raises(ValueError, match="damped.*elastic_comparison"):
        elastic_inverse_dynamics(em, *_sines(arm.n, 0.0))
    t = np.linspace(0, 1, 11)
    q, qd, qdd, *_ = _sines(arm.n, t)
    with pytest.raises(ValueError, match="jerk and snap"):
        trajectory_inverse(em, Trajectory(t, q, qd, qdd, "no snap"))
    with pytest.raises(ValueError, match="ElasticModel"):
        elastic_inverse_dynamics(arm, *_sines(arm.n, 0.0))


def test_torque_report_of_an_elastic_model():
    arm = _geared(rd.models.load("ur5"))
    em = elastic_model(arm, stiffness=2000.0)
    traj = _trajectory(arm.n, np.linspace(0.0, 1.0, 201))
    rep = rd.torque_report(em, traj)
    inv = trajectory_inverse(em, traj)
    np.testing.assert_allclose(rep.tau, inv.tau)
    total = sum(rep.terms.values())
    np.testing.assert_allclose(total, rep.tau, atol=1e-10 * np.abs(rep.tau).max())
    np.testing.assert_allclose(rep.peak_motor_speed, np.abs(inv.motor_qd * 50.0).max(axis=0))
    np.testing.assert_allclose(rep.motor_tau, inv.tau / 50.0)
    # a payload reaches the links
    heavy = rd.torque_report(em, traj, payload=2.0)
    assert not np.allclose(heavy.tau, rep.tau)


def test_elastic_comparison_rigid_vs_elastic():
    arm = _geared(rd.models.load("ur5"))
    traj = _trajectory(arm.n, np.linspace(0.0, 1.0, 101))
    soft = elastic_comparison(elastic_model(arm, stiffness=2000.0), traj)
    stiff = elastic_comparison(elastic_model(arm, stiffness=2e5), traj)
    rigid = rd.torque_report(arm, traj)
    np.testing.assert_allclose(soft.tau_rigid, rigid.tau)
    np.testing.assert_allclose(soft.difference, soft.tau_elastic - soft.tau_rigid)
    # a hundredfold stiffer transmission: a hundredfold smaller difference and deflection
    np.testing.assert_allclose(soft.peak_difference / stiff.peak_difference, 100.0, rtol=0.02)
    np.testing.assert_allclose(soft.peak_deflection / stiff.peak_deflection, 100.0, rtol=1e-9)
    # resonance: ten times the frequency for a hundredfold stiffness (gravity aside)
    assert 9.0 < stiff.lowest_resonance / soft.lowest_resonance < 10.5
    assert soft.first_resonance.shape == (101,)
    assert "lowest first resonance" in soft.table()


def test_one_dof_comparison_resonance_is_the_two_mass_frequency():
    """Without gravity the 1-DOF arm's elastic mode is √(K (1/(N² I_m) + 1/I_link))."""
    arm = one_dof_arm.build(n=N, k_vis=0.0, g=0.0)
    K = 500.0
    t = np.linspace(0, 1, 11)
    q, qd, qdd, q3, q4 = (a[:, None] for a in _sine(AMP, 2 * np.pi, t))
    comp = elastic_comparison(
        elastic_model(arm, stiffness=K), Trajectory(t, q, qd, qdd, "", qddd=q3, qdddd=q4)
    )
    want = np.sqrt(K * (1 / (N * N * IM) + 1 / I_LINK)) / (2 * np.pi)
    np.testing.assert_allclose(comp.first_resonance, want, rtol=1e-12)
