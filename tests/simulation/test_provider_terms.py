"""Dynamics providers split their torques as robodyn does: G is gravity, the spring is K.

Issue 12 ("Defaults and vocabularies"): ``robodyn.gravity_torque`` is G(q) alone, so a
provider's ``gravity_torque`` (ModelDynamics, LookupTable, SmallAngleModel) is G alone
too and the joint springs K (q − q_rest) are its ``spring_torque``. The controllers'
total torques stay what they were on a model with springs.

Oracles, independent of the providers: ``robodyn.gravity_torque`` (RNEA at q̇ = q̈ = 0
with gravity only), ``robodyn.inverse_dynamics``, and the spring law K (q − q_rest)
written out by hand from the stiffness and rest positions set below (docs/conventions.md,
"Actuators"). The PUMA 560 itself has no springs, so they are added with
``dataclasses.replace`` of its actuators. ``compare_control`` on the lectures' 1-DOF
arm with a spring: the torque a spring-less model misses is K |q − q_rest|.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import robodyn
from conftest import JIT_DISABLED
from robodyn.models import load
from robodyn.motion.trajectory import polynomial
from robodyn.simulation.control import (
    ComputedTorque,
    FeedForwardPD,
    GravityCompensatedPD,
    ModelDynamics,
    Reference,
)
from robodyn.simulation.lookup import lookup_table
from robodyn.simulation.simplification import dynamics_error, joint_ranges, simplified, small_angle
from robodyn.simulation.tracking import compare_control

K = np.array([40.0, 60.0, 25.0, 4.0, 3.0, 2.0])  # N m/rad, chosen for the test
REST = np.array([0.2, -0.4, 0.6, 0.1, -0.3, 0.5])  # rad
COUNT = 50 if JIT_DISABLED else 400
GRID = 5  # cubic table points per joint: coarse, the test is about the springs


@pytest.fixture(scope="module")
def puma():
    return load("puma560")


@pytest.fixture(scope="module")
def sprung(puma):
    acts = [
        dataclasses.replace(a, stiffness=k, rest=r)
        for a, k, r in zip(puma.actuators, K, REST, strict=True)
    ]
    return puma.replace(actuators=acts)


@pytest.fixture(scope="module")
def states():
    rng = np.random.default_rng(12)
    return rng.uniform(-1.0, 1.0, (3, 7, 6)), rng.uniform(-1.0, 1.0, (3, 7, 6))


def springs_by_hand(q):
    return K * (np.asarray(q) - REST)


def test_the_model_provider_splits_gravity_and_springs(sprung, states):
    q, _ = states
    dyn = ModelDynamics(sprung)
    np.testing.assert_allclose(dyn.gravity_torque(q), robodyn.gravity_torque(sprung, q), 0, 1e-12)
    np.testing.assert_allclose(dyn.spring_torque(q), springs_by_hand(q), rtol=1e-15, atol=0)
    # The holding torque is the two together, the model's n(q, 0).
    hold = robodyn.inverse_dynamics(sprung, q, np.zeros_like(q), np.zeros_like(q))
    np.testing.assert_allclose(dyn.gravity_torque(q) + dyn.spring_torque(q), hold, 0, 1e-11)
    for bad in (np.zeros(5), np.full(6, np.nan), "q"):
        with pytest.raises(ValueError, match="q "):
            dyn.spring_torque(bad)
    rigid = ModelDynamics(sprung, actuators=False)
    np.testing.assert_array_equal(rigid.spring_torque(q), np.zeros_like(q))
    np.testing.assert_array_equal(rigid.gravity_torque(q), dyn.gravity_torque(q))


def test_tables_hold_gravity_alone_and_add_the_analytic_spring(puma, sprung, states):
    q, qd = states
    table = lookup_table(sprung, GRID)
    plain = lookup_table(puma, GRID)
    # The same G table with or without springs (springs are not tabulated): the same
    # groups (G over q2..q5 only) and bitwise the same interpolated G.
    assert table.gravity_joints == plain.gravity_joints == (1, 2, 3, 4)
    g_groups = [g for g in table.groups if g.quantity == "gravity_torque"]
    assert g_groups == [g for g in plain.groups if g.quantity == "gravity_torque"]
    np.testing.assert_array_equal(table.gravity_torque(q), plain.gravity_torque(q))
    np.testing.assert_allclose(table.spring_torque(q), springs_by_hand(q), rtol=1e-15, atol=0)
    # n(q, q̇) still carries the springs: it differs from the plain table's by K (q − q_rest).
    np.testing.assert_allclose(
        table.nonlinear_effects(q, qd) - plain.nonlinear_effects(q, qd),
        springs_by_hand(q),
        rtol=0,
        atol=1e-11,
    )


def test_small_angle_model_splits_gravity_and_springs(sprung):
    q_ref = np.array([0.1, 0.8, -2.5, 0.3, 0.5, 0.0])
    lin = small_angle(sprung, q_ref)
    dq = 1e-4 * np.array([1.0, -2.0, 0.5, 3.0, -1.0, 2.0])
    # First order in δq: G's error is O(|δq|²) (1e-8 scale), no spring inside it.
    exact = robodyn.gravity_torque(sprung, q_ref + dq)
    assert np.abs(lin.gravity_torque(q_ref + dq) - exact).max() < 1e-6
    np.testing.assert_allclose(lin.spring_torque(q_ref + dq), springs_by_hand(q_ref + dq), 1e-15)
    zero = np.zeros(6)
    np.testing.assert_allclose(
        lin.nonlinear_effects(q_ref + dq, zero),
        lin.gravity_torque(q_ref + dq) + springs_by_hand(q_ref + dq),
        rtol=0,
        atol=1e-12,
    )


def reference():
    """A smooth desired motion r(t) = (q_d, q̇_d, q̈_d) for the controller checks."""
    w = np.array([1.0, 0.7, 1.3, 0.5, 0.9, 1.1])
    return Reference(
        lambda t: (0.3 * np.sin(w * t), 0.3 * w * np.cos(w * t), -0.3 * w * w * np.sin(w * t))
    )


def test_controller_torques_on_a_model_with_springs(sprung):
    kp, kd = 300.0, 30.0
    t, q, qd = 0.37, np.array([0.2, -0.1, 0.4, 0.3, -0.2, 0.1]), np.full(6, 0.3)
    qr, qdr, qddr = reference()(t)
    pd = kp * (qr - q) + kd * (qdr - qd)
    # Gravity compensation: PD + G(q) + K (q − q_rest), the torque that holds q still.
    gc = GravityCompensatedPD(sprung, kp, kd, reference()).torque(t, q, qd)
    hand = pd + robodyn.gravity_torque(sprung, q) + springs_by_hand(q)
    np.testing.assert_allclose(gc, hand, rtol=0, atol=1e-11)
    # Computed torque: one inverse-dynamics call at the commanded acceleration.
    ct = ComputedTorque(sprung, kp, kd, reference()).torque(t, q, qd)
    v = qddr + kd * (qdr - qd) + kp * (qr - q)
    np.testing.assert_allclose(ct, robodyn.inverse_dynamics(sprung, q, qd, v), 0, 1e-11)
    # Feed-forward: the reference's inverse dynamics (springs included) plus PD.
    ff = FeedForwardPD(sprung, kp, kd, reference()).torque(t, q, qd)
    np.testing.assert_allclose(ff, robodyn.inverse_dynamics(sprung, qr, qdr, qddr) + pd, 0, 1e-11)


def test_gravity_compensation_through_a_table_keeps_the_springs(sprung):
    table = lookup_table(sprung, GRID)
    t, q, qd = 0.2, np.array([0.1, 0.5, -0.8, 0.2, 0.4, -0.3]), np.zeros(6)
    tau = GravityCompensatedPD(table, 0.0, 0.0, np.zeros(6)).torque(t, q, qd)
    np.testing.assert_allclose(tau, table.gravity_torque(q) + springs_by_hand(q), 0, 1e-13)
    # Against the exact holding torque: off by the table's G error only, the springs
    # being exact (measured 0.128 N m at this q with 5 points, cubic; the largest over
    # 400 random states, dynamics_error's gravity_error, is 1.94 N m).
    exact = robodyn.gravity_torque(sprung, q) + springs_by_hand(q)
    g_err = np.abs(table.gravity_torque(q) - robodyn.gravity_torque(sprung, q))
    np.testing.assert_allclose(np.abs(tau - exact), g_err, rtol=0, atol=1e-12)
    assert np.abs(tau - exact).max() < 0.5


def test_dynamics_error_compares_like_with_like(puma, sprung):
    same = dynamics_error(sprung, sprung, count=COUNT)
    assert same.gravity_error == same.spring_error == same.velocity_terms_error == 0.0
    # Dropping the springs is a spring error, not a gravity error.
    err = dynamics_error(sprung, simplified(sprung, drop_stiffness=True), count=COUNT, seed=4)
    assert err.gravity_error == 0.0 and err.mass_matrix_error == 0.0
    assert err.velocity_terms_error < 1e-10
    lo, hi, _ = joint_ranges(sprung)
    q = np.random.default_rng(4).uniform(lo, hi, size=(COUNT, 6))  # the states it drew
    assert err.spring_error == pytest.approx(np.abs(springs_by_hand(q)).max(), rel=1e-12)
    assert err.spring_relative_error == pytest.approx(1.0, rel=1e-12)
    # A table's spring is analytic: no spring error; its G error is the plain table's.
    table = dynamics_error(sprung, lookup_table(sprung, GRID), count=COUNT)
    plain = dynamics_error(puma, lookup_table(puma, GRID), count=COUNT)
    assert table.spring_error == 0.0
    assert table.gravity_error == plain.gravity_error > 0.0


def test_symbolic_compare_sees_the_dropped_springs_in_the_torque(sprung):
    pytest.importorskip("sympy")
    from robodyn.symbolic import compare

    rng = np.random.default_rng(5)
    q, qd, qdd = (rng.uniform(-1, 1, (20, 6)) for _ in range(3))
    err = compare(sprung, simplified(sprung, drop_stiffness=True), (q, qd, qdd))
    np.testing.assert_allclose(err.max_error, np.abs(springs_by_hand(q)).max(axis=0), 1e-9)


def test_compare_control_on_an_arm_with_a_spring():
    # The lectures' 1-DOF arm (lecture notes 001) with a spring K = 5 N m/rad at
    # q_rest = 0.3 rad, moved 0 -> 0.6 rad in 1 s (quintic) under computed torque.
    arm = load("one_dof_arm")
    arm = arm.replace(actuators=[dataclasses.replace(arm.actuators[0], stiffness=5.0, rest=0.3)])
    traj = polynomial(np.array([[0.0], [0.6]]), [0.0, 1.0], rate=1000, order=5)
    models = {"no springs": simplified(arm, drop_stiffness=True), "small angle": small_angle(arm)}
    rows = compare_control(arm, traj, models, kp=400.0, kd=40.0).rows
    # Measured (RK4, 1 kHz): exact 1.26e-4 rad, small angle 4.0e-3, no springs 4.0e-2.
    assert rows["exact"].max_error[0] < 2e-4
    assert rows["small angle"].max_error[0] < 1e-2
    assert rows["no springs"].max_error[0] > 100 * rows["exact"].max_error[0]
    # The torque the spring-less model misses is the spring, largest at either end of
    # the move: K |q − q_rest| = 5 · 0.3 = 1.5 N m.
    assert rows["no springs"].max_torque_difference[0] == pytest.approx(1.5, rel=1e-2)
