"""Properties that tie the dynamics functions to each other, with actuators on, and the
PUMA 560 against the Robotics Toolbox's inertia and gravity load."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import robodyn
from conftest import JIT_DISABLED
from random_models import random_model
from robodyn import Actuator


def _geared(rng, model):
    """The model with random actuators: rotor inertia, viscous, asymmetric Coulomb, springs."""
    acts = [
        Actuator(
            gear_ratio=float(rng.choice([-1, 1]) * rng.uniform(5, 100)),
            rotor_inertia=float(rng.uniform(1e-6, 1e-4)),
            viscous=float(rng.uniform(0, 2)),
            coulomb_pos=float(rng.uniform(0, 1)),
            coulomb_neg=float(rng.uniform(0, 1)),
            stiffness=float(rng.uniform(0, 20)),
            rest=float(rng.uniform(-1, 1)),
        )
        for _ in range(model.n)
    ]
    return model.replace(actuators=acts)


CASES = settings(max_examples=40 if not JIT_DISABLED else 5, deadline=None)
STATES = dict(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 12), tree=st.booleans())


@CASES
@given(**STATES)
def test_forward_dynamics_inverts_inverse_dynamics(seed, n, tree):
    rng = np.random.default_rng(seed)
    model = _geared(rng, random_model(rng, n, tree=tree))
    q, qd, qdd = rng.normal(size=(3, 4, n))
    f_ext = rng.normal(size=(4, n, 6))
    for actuators in (True, False):
        tau = robodyn.inverse_dynamics(model, q, qd, qdd, f_ext=f_ext, actuators=actuators)
        back = robodyn.forward_dynamics(model, q, qd, tau, f_ext=f_ext, actuators=actuators)
        np.testing.assert_allclose(back, qdd, rtol=1e-7, atol=1e-7)


@CASES
@given(**STATES)
def test_inverse_dynamics_is_b_qdd_plus_nonlinear_effects(seed, n, tree):
    rng = np.random.default_rng(seed)
    model = _geared(rng, random_model(rng, n, tree=tree))
    q, qd, qdd = rng.normal(size=(3, n))
    b = robodyn.mass_matrix(model, q)
    c = robodyn.coriolis_matrix(model, q, qd)
    g = robodyn.gravity_torque(model, q)
    friction = robodyn.nonlinear_effects(model, q, qd) - robodyn.nonlinear_effects(
        model, q, qd, actuators=False
    )
    tau = robodyn.inverse_dynamics(model, q, qd, qdd)
    scale = 1.0 + np.abs(tau).max()
    np.testing.assert_allclose(tau, b @ qdd + c @ qd + g + friction, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(np.linalg.eigvalsh(b).min() > 0, True)


@CASES
@given(**STATES)
def test_energy_balance_with_friction_and_springs(seed, n, tree):
    """d/dt (T + U) = q̇ᵀ (τ − F_v q̇ − F_s sgn q̇): springs store energy (in U), friction
    dissipates it; d/dt by central differences along q(t) = q0 + q̇ t + q̈ t²/2."""
    rng = np.random.default_rng(seed)
    model = _geared(rng, random_model(rng, n, tree=tree))
    q0, qd, qdd = rng.normal(size=(3, n))
    tau = robodyn.inverse_dynamics(model, q0, qd, qdd)
    coulomb = np.where(qd > 0, model.coulomb_pos, np.where(qd < 0, -model.coulomb_neg, 0.0))
    power = qd @ (tau - model.viscous * qd - coulomb)

    def energy(t):
        q = q0 + qd * t + 0.5 * qdd * t * t
        v = qd + qdd * t
        return robodyn.kinetic_energy(model, q, v) + robodyn.potential_energy(model, q)

    h = 1e-4
    rate = (-energy(2 * h) + 8 * energy(h) - 8 * energy(-h) + energy(-2 * h)) / (12 * h)
    np.testing.assert_allclose(rate, power, rtol=1e-6, atol=1e-6)


@CASES
@given(**STATES)
def test_b_dot_minus_2c_is_skew_with_mass_matrix(seed, n, tree):
    rng = np.random.default_rng(seed)
    model = random_model(rng, n, tree=tree)
    q, qd = rng.normal(size=(2, n))
    h = 1e-5
    b_dot = (robodyn.mass_matrix(model, q + h * qd) - robodyn.mass_matrix(model, q - h * qd)) / (
        2 * h
    )
    s = b_dot - 2 * robodyn.coriolis_matrix(model, q, qd)
    np.testing.assert_allclose(s, -s.T, rtol=0, atol=1e-6 * (1 + np.abs(b_dot).max()))


def test_puma560_mass_matrix_and_gravity_equal_robotics_toolbox(rng):
    rtb = pytest.importorskip("roboticstoolbox")
    puma = rtb.models.DH.Puma560()
    model = robodyn.models.load("puma560")
    q = rng.uniform(-np.pi, np.pi, size=(50, 6))
    np.testing.assert_allclose(
        robodyn.mass_matrix(model, q), puma.inertia(q), rtol=1e-9, atol=1e-9
    )
    np.testing.assert_allclose(
        robodyn.gravity_torque(model, q), puma.gravload(q), rtol=1e-9, atol=1e-9
    )
    qd = rng.uniform(-2, 2, size=(50, 6))
    tau = rng.normal(size=(50, 6)) * 20
    qdd = robodyn.forward_dynamics(model, q, qd, tau)
    np.testing.assert_allclose(puma.rne(q, qd, qdd), tau, rtol=1e-9, atol=1e-8)
