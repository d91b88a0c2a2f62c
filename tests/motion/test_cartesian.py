"""Cartesian paths through inverse kinematics: traced exactly, at the asked acceleration."""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from conftest import JIT_DISABLED
from robodyn import cartesian

G0 = 9.80665


def _periodic_d(x, dt):
    return (
        -np.roll(x, -2, 0) + 8 * np.roll(x, -1, 0) - 8 * np.roll(x, 1, 0) + np.roll(x, 2, 0)
    ) / (12 * dt)


@pytest.mark.parametrize("name", ["panda", "puma560"])
def test_ellipse_is_traced_at_the_requested_acceleration(name):
    """The issue's acceptance: within 1e-6 m by forward kinematics, peak acceleration
    within 1 % of 15 g (here computed independently from the traced positions)."""
    model = robodyn.models.load(name)
    rate = 300.0 if JIT_DISABLED else 2000.0
    traj = cartesian.ellipse(model, axes=(0.08, 0.04), peak_acceleration=15 * G0, rate=rate)
    traced = robodyn.frame_pose(model, traj.q, "tool")
    np.testing.assert_allclose(traced[:, :3, 3], traj.cartesian["position"], rtol=0, atol=1e-6)
    # Orientation held at the start's.
    np.testing.assert_allclose(
        traced[:, :3, :3], np.broadcast_to(traced[0, :3, :3], traced[:, :3, :3].shape), atol=1e-9
    )
    dt = traj.t[1] - traj.t[0]
    acc = _periodic_d(_periodic_d(traced[:, :3, 3], dt), dt)
    peak = np.linalg.norm(acc, axis=1).max()
    assert peak == pytest.approx(15 * G0, rel=0.01)
    # The joint derivatives are those of the joint positions (J q̇ = ẋ).
    jac = robodyn.jacobian(model, traj.q, "tool")
    np.testing.assert_allclose(
        np.einsum("sij,sj->si", jac[:, :3], traj.qd),
        traj.cartesian["velocity"],
        rtol=0,
        atol=1e-3 * peak * dt,
    )
    robodyn.trajectory.check_limits(model, traj)


def test_circle_and_period():
    model = robodyn.models.load("puma560")
    traj = cartesian.circle(model, radius=0.05, period=2.0, rate=100)
    assert traj.duration == pytest.approx(2.0 - 2.0 / traj.t.shape[0])
    r = np.linalg.norm(traj.cartesian["position"] - traj.cartesian["position"].mean(0), axis=1)
    np.testing.assert_allclose(r, 0.05, rtol=1e-12)


def test_line_is_rest_to_rest():
    model = robodyn.models.load("puma560")
    q0 = cartesian.default_start(model)
    p0 = robodyn.frame_pose(model, q0, "tool")[:3, 3]
    traj = cartesian.line(model, p0, p0 + np.array([0.05, -0.03, 0.02]), 1.0, rate=200, q0=q0)
    traced = robodyn.frame_pose(model, traj.q, "tool")[:, :3, 3]
    np.testing.assert_allclose(traced, traj.cartesian["position"], atol=1e-9)
    np.testing.assert_allclose(traj.qd[[0, -1]], 0.0, atol=1e-3)


def test_unreachable_ellipse_is_a_clear_error():
    model = robodyn.models.load("puma560")
    with pytest.raises(ValueError, match="the ellipse is not reachable by 'puma560' at sample"):
        cartesian.ellipse(model, center=(3.0, 0, 0.5), axes=(0.1, 0.05), period=1.0, rate=50)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (dict(period=1.0, peak_acceleration=10.0), "exactly one of period"),
        (dict(), "exactly one of period"),
        (dict(period=-1.0), "period must be a positive finite number, got -1.0"),
        (dict(period=1.0, plane="ab"), "plane must be one of"),
        (dict(period=1.0, axes=(0.1, -0.1)), "axes must be two positive"),
        (dict(period=1.0, cycles=0), "cycles must be an integer >= 1, got 0"),
    ],
)
def test_bad_ellipse_arguments(kwargs, message):
    with pytest.raises(ValueError, match=message):
        cartesian.ellipse(robodyn.models.load("puma560"), **kwargs)
