"""robodyn.simulate on an elastic-joint model (robodyn.dynamics.elastic.ElasticModel).

Oracles: energy conservation of free motion (the reduced elastic-joint model, Spong 1987,
doi:10.1115/1.3143860, is Lagrangian: with τ = 0, no friction and D = 0 the energy
T + U with the transmission springs' ½ K (θ − q)² is constant) and its monotone decay
with transmission damping D > 0 (dE/dt = −(θ̇ − q̇)ᵀ D (θ̇ − q̇) <= 0); the rigid model as
the limit K → ∞ (θ → q); the lectures' 1-DOF arm (lecture notes 001, SetParams1Arm.m).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

import robodyn
from conftest import JIT_DISABLED
from robodyn.dynamics.elastic import elastic_equilibrium, elastic_model
from robodyn.model import Actuator
from robodyn.models import load, one_dof_arm
from robodyn.simulation.control import PD, GravityCompensatedPD

TIGHT = {"rtol": 1e-10, "atol": 1e-10}
PUMA_Q = np.array([0.1, -0.5, 0.3, 0.2, -0.4, 0.1])
# Stiff shoulder and elbow, soft wrist: highest mode 715 rad/s at PUMA_Q (resonance()),
# so that 1 s of DOP853 at 1e-10 costs ~26,000 evaluations.
PUMA_K = np.array([2e3, 2e3, 2e3, 20.0, 20.0, 20.0])


def puma_frictionless():
    p = load("puma560")
    return p.replace(
        actuators=[Actuator(gear_ratio=a.gear_ratio, rotor_inertia=a.rotor_inertia)
                   for a in p.actuators]
    )  # fmt: skip


def arm(n=10.0):
    return one_dof_arm.build(n=n)


def quintic_move(t):
    """0.5 rad -> 0.2 rad over 0.4 s, at rest at both ends (q, q̇, q̈ each (1,))."""
    tf = 0.4
    s = min(max(t / tf, 0.0), 1.0)
    p = 10 * s**3 - 15 * s**4 + 6 * s**5
    dp = (30 * s**2 - 60 * s**3 + 30 * s**4) / tf
    ddp = (60 * s - 180 * s**2 + 120 * s**3) / tf**2
    return np.array([0.5 - 0.3 * p]), np.array([-0.3 * dp]), np.array([-0.3 * ddp])


# --------------------------------------------------------------------------- energy


def test_free_motion_conserves_energy_puma():
    """τ = 0, D = 0, no friction: relative energy drift <= 1e-6 over 1 s (measured 1.4e-12)."""
    em = elastic_model(puma_frictionless(), stiffness=PUMA_K)
    x0 = np.concatenate((PUMA_Q, PUMA_Q + 0.02))  # the springs start twisted
    v0 = np.concatenate((np.full(6, 0.3), np.zeros(6)))
    t_final = 0.1 if JIT_DISABLED else 1.0
    r = robodyn.simulate(em, None, t_final, x0, v0, dt=1e-2, **TIGHT)
    assert r.motor_q.shape == r.q.shape == (r.t.shape[0], 6)
    assert r.relative_energy_drift < 1e-6
    twist = 0.5 * np.sum(PUMA_K * (r.motor_q - r.q) ** 2, axis=1)
    assert twist.max() > 1e-3 * np.abs(r.energy).max()  # the transmissions did work


def test_transmission_damping_dissipates_monotonically():
    damping = np.array([5.0, 5.0, 5.0, 0.05, 0.05, 0.05])
    em = elastic_model(puma_frictionless(), stiffness=PUMA_K, damping=damping)
    x0 = np.concatenate((PUMA_Q, PUMA_Q + 0.02))
    v0 = np.concatenate((np.full(6, 0.3), np.zeros(6)))
    r = robodyn.simulate(em, None, 0.5, x0, v0, dt=5e-3, **TIGHT)
    steps = np.diff(r.energy)
    assert steps.max() <= 1e-9 * np.abs(r.energy).max()  # never increases (round-off)
    assert r.energy[0] - r.energy[-1] > 0.1  # J: it did dissipate (measured 1.0)


# --------------------------------------------------------------------------- rigid limit


def test_stiff_transmissions_converge_to_the_rigid_model():
    """PD (motor feedback) along a quintic move, rigid plant vs K = 1e4, 1e5, 1e6 N·m/rad:
    max |q_elastic − q_rigid| falls as 1/K (measured 1.59e-4, 1.59e-5, 1.59e-6 rad: a
    ratio of 10.0 per decade)."""
    m = arm()
    pd = PD(40.0, 4.0, quintic_move)
    rigid = robodyn.simulate(m, pd, 0.5, [0.5], **TIGHT)
    errors = []
    for k in (1e4, 1e5, 1e6):
        r = robodyn.simulate(elastic_model(m, stiffness=k), pd, 0.5, [0.5], **TIGHT)
        errors.append(np.max(np.abs(r.q - rigid.q)))
    errors = np.array(errors)
    ratios = errors[:-1] / errors[1:]
    np.testing.assert_allclose(ratios, 10.0, rtol=0.05)
    assert errors[-1] < 3e-6


# --------------------------------------------------------------------------- options


class Recorder:
    """A PD on a set point that records what it measured."""

    def __init__(self, n, target):
        self.target = np.asarray(target, dtype=float)
        self.seen = []
        self.n = n

    def torque(self, t, q, qd):
        self.seen.append((t, np.array(q), np.array(qd)))
        return 30.0 * (self.target - q) - 3.0 * qd + 3.75 * np.sin(self.target)


@pytest.mark.parametrize("feedback", ["motor", "link"])
def test_feedback_selects_what_the_controller_measures(feedback):
    em = elastic_model(arm(), stiffness=300.0, damping=2.0)
    rec = Recorder(1, [0.3])
    r = robodyn.simulate(em, rec, 0.05, [0.5], method="rk4", dt=1e-3, feedback=feedback)
    pos, vel = (r.motor_q, r.motor_qd) if feedback == "motor" else (r.q, r.qd)
    seen_q = np.array([s[1] for s in rec.seen])
    seen_qd = np.array([s[2] for s in rec.seen])
    np.testing.assert_array_equal(seen_q, pos[:-1])  # called at every step's start
    np.testing.assert_array_equal(seen_qd, vel[:-1])
    assert not np.array_equal(r.q, r.motor_q)


def test_q0_links_or_links_and_motors():
    em = elastic_model(arm(), stiffness=300.0)
    r1 = robodyn.simulate(em, None, 0.05, [0.5], [0.2], method="rk4", dt=1e-3)
    th0 = elastic_equilibrium(em, [0.5])
    np.testing.assert_allclose(r1.motor_q[0], th0, rtol=1e-15)
    np.testing.assert_allclose(r1.motor_qd[0], [0.2], rtol=1e-15)  # motors move with the links
    x0 = np.concatenate(([0.5], th0))
    r2 = robodyn.simulate(em, None, 0.05, x0, [0.2, 0.2], method="rk4", dt=1e-3)
    np.testing.assert_array_equal(r2.q, r1.q)
    np.testing.assert_array_equal(r2.motor_q, r1.motor_q)
    # Started at the equilibrium, at rest, with τ holding it: nothing moves.
    hold = em.stiffness * (th0 - 0.5)
    r3 = robodyn.simulate(em, lambda t: hold, 0.05, [0.5], method="rk4", dt=1e-3)
    np.testing.assert_allclose(r3.q, 0.5, atol=1e-12)
    np.testing.assert_allclose(r3.motor_qdd, 0.0, atol=1e-9)


def test_motor_input_and_result_fields():
    gear = 10.0
    em = elastic_model(arm(gear), stiffness=300.0)
    r = robodyn.simulate(em, lambda t: [0.1], 0.02, [0.5], method="rk4", dt=1e-3, input="motor")
    np.testing.assert_allclose(r.tau, gear * 0.1, rtol=1e-15)  # τ = N Γm
    assert r.motor_qdd.shape == r.qdd.shape == (21, 1)
    np.testing.assert_allclose(r.energy, r.kinetic + r.potential, rtol=1e-15)
    rigid = robodyn.simulate(arm(), None, 0.02, [0.5], method="rk4", dt=1e-3)
    assert rigid.motor_q is None and rigid.motor_qd is None and rigid.motor_qdd is None


def test_model_based_controller_uses_the_rigid_model():
    """GravityCompensatedPD given the elastic model compensates the rigid G at the motor
    position θ: it rests where kp (q_d − θ) + G(θ) = G(q), θ = q + G(q)/K (solved here
    with brentq; G(q) = 3.75 sin q N·m, lecture notes 001), not at q_d."""
    m = arm()
    k, kp = 300.0, 10.0
    em = elastic_model(m, stiffness=k, damping=1.0)
    c = GravityCompensatedPD(em, kp, 1.0, [0.3])
    assert c.dynamics.model is m
    r = robodyn.simulate(em, c, 4.0, [0.3], dt=1e-2)

    def grav(q):
        return 3.75 * np.sin(q)

    def residual(q):
        th = q + grav(q) / k
        return kp * (0.3 - th) + grav(th) - grav(q)

    rest = brentq(residual, 0.2, 0.3, xtol=1e-14)
    np.testing.assert_allclose(r.q[-1], rest, atol=1e-6)
    assert abs(rest - 0.3) > 1e-3  # the stiff-structure model's error is visible


def test_link_limits_are_reported():
    m = arm()
    lim = m.replace(velocity_limit=[0.1])
    em = elastic_model(lim, stiffness=300.0)
    r = robodyn.simulate(em, None, 0.2, [1.0], method="rk4", dt=1e-3)
    assert [v.quantity for v in r.limit_violations] == ["velocity"]


@pytest.mark.parametrize(
    ("args", "kw", "pattern"),
    [
        (([0.5, 0.1, 0.2],), {}, r"q0 must have shape \(1,\) .* or \(2,\)"),
        (([0.5], [0.1, 0.2, 0.3]), {}, r"qd0 must have shape \(1,\) or \(2,\)"),
        (([[0.5], [0.4]],), {}, "batches"),
        (([0.5],), {"feedback": "encoder"}, "feedback must be 'motor' or 'link'"),
        (([0.5],), {"f_ext": np.zeros((1, 6))}, "f_ext"),
        (([0.5],), {"actuators": False}, "actuators=False"),
        (([np.nan],), {}, "q0"),
    ],
)
def test_bad_arguments(args, kw, pattern):
    em = elastic_model(arm(), stiffness=300.0)
    with pytest.raises(ValueError, match=pattern):
        robodyn.simulate(em, None, 0.01, *args, **kw)


def test_link_feedback_on_a_rigid_model_is_refused():
    with pytest.raises(ValueError, match="feedback='link' needs an elastic-joint model"):
        robodyn.simulate(arm(), None, 0.01, [0.5], feedback="link")


def test_a_diverging_fixed_step_is_a_runtime_error_with_the_time():
    """rk4 at dt = 10 ms on a 1e5 N·m/rad transmission (ω ≈ 1500 rad/s, h ω ≈ 15 > 2.8)."""
    em = elastic_model(arm(), stiffness=1e5)
    with pytest.raises(RuntimeError, match=r"rk4 integration diverged near t = "):
        robodyn.simulate(em, PD(1e3, 0.0, [0.2]), 50.0, [0.5], method="rk4", dt=1e-2)
