"""Joint-space trajectories: boundary conditions, consistency of q̇, q̈ with q, limits."""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn import trajectory as tj


def _fd(traj):
    """Central differences of q and q̇ (interior samples)."""
    dt = traj.t[1] - traj.t[0]
    return (traj.q[2:] - traj.q[:-2]) / (2 * dt), (traj.qd[2:] - traj.qd[:-2]) / (2 * dt)


def _assert_consistent(traj, tol_v, tol_a, breaks=()):
    """q̇, q̈ equal central differences of q, q̇, except at the samples next to ``breaks``
    (via-point times, where a difference spans two segments)."""
    v, a = _fd(traj)
    keep = np.ones(traj.t.shape[0] - 2, dtype=bool)
    for tb in breaks:
        keep[np.abs(traj.t[1:-1] - tb) < 1.5 / traj.rate] = False
    np.testing.assert_allclose(traj.qd[1:-1][keep], v[keep], rtol=0, atol=tol_v)
    np.testing.assert_allclose(traj.qdd[1:-1][keep], a[keep], rtol=0, atol=tol_a)


def test_sinusoid_is_the_lecture_exercise():
    """Lecture 001, 1-DOF exercise: Amp = 5, freq = 1."""
    traj = tj.sinusoid(5.0, 1.0, duration=2.0, rate=1000)
    assert traj.t.shape == (2001,) and traj.q.shape == (2001, 1)
    w = 2 * np.pi
    np.testing.assert_allclose(traj.q[:, 0], 5 * np.sin(w * traj.t), rtol=0, atol=1e-15)
    np.testing.assert_allclose(traj.qdd[:, 0], -5 * w * w * np.sin(w * traj.t), atol=1e-12)
    _assert_consistent(traj, 1e-3, 1e-2)
    assert traj.rate == pytest.approx(1000) and traj.duration == pytest.approx(2.0)


@pytest.mark.parametrize("order", [3, 5])
def test_polynomial_passes_through_via_points(order):
    points = np.array([[0.0, 1.0], [0.5, -0.2], [1.5, 0.3], [1.0, 1.0]])
    times = np.array([0.0, 1.0, 2.5, 3.0])
    traj = tj.polynomial(points, times, rate=1000, order=order)
    for p, t in zip(points, times, strict=True):
        k = round(float(t) * 1000)
        np.testing.assert_allclose(traj.q[k], p, rtol=0, atol=1e-12)
    np.testing.assert_allclose(traj.qd[[0, -1]], 0.0, atol=1e-12)
    if order == 5:
        np.testing.assert_allclose(traj.qdd[[0, -1]], 0.0, atol=1e-9)
    _assert_consistent(traj, 1e-4, 1e-2, breaks=times[1:-1])
    # Velocity is continuous at the via points (both orders).
    k = 1000
    jump_bound = 2e-3 * np.abs(traj.qdd).max() + 1e-9  # |Δq̇| over two samples
    assert np.all(np.abs(traj.qd[k + 1] - traj.qd[k - 1]) <= jump_bound)


def test_minimum_jerk_is_rest_to_rest():
    traj = tj.minimum_jerk([0.0, 1.0], [2.0, -1.0], duration=1.5, rate=2000)
    np.testing.assert_allclose(traj.q[-1], [2.0, -1.0], atol=1e-12)
    np.testing.assert_allclose(traj.qd[[0, -1]], 0.0, atol=1e-12)
    np.testing.assert_allclose(traj.qdd[[0, -1]], 0.0, atol=1e-9)
    # Peak speed of s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ is 15/8 · distance / duration.
    np.testing.assert_allclose(np.abs(traj.qd).max(axis=0), [15 / 8 * 2 / 1.5] * 2, rtol=1e-6)


def test_trapezoidal_respects_limits_and_synchronises():
    vmax = np.array([1.0, 2.0, 0.5])
    amax = np.array([2.0, 1.0, 4.0])
    traj = tj.trapezoidal([0, 0, 0], [1.0, -3.0, 0.2], vmax, amax, rate=1000)
    np.testing.assert_allclose(traj.q[-1], [1.0, -3.0, 0.2], atol=1e-9)
    assert np.all(np.abs(traj.qd) <= vmax + 1e-12)
    assert np.all(np.abs(traj.qdd) <= amax + 1e-12)
    np.testing.assert_allclose(traj.qd[[0, -1]], 0.0, atol=5e-3)
    # Joint 2 (3 rad at 2 rad/s, 1 rad/s²) is the slowest: triangular, 2 sqrt(3) s.
    assert traj.duration == pytest.approx(2 * np.sqrt(3.0), abs=1e-3)
    v, _ = _fd(traj)
    np.testing.assert_allclose(traj.qd[1:-1], v, atol=2e-3)


def test_check_limits_names_the_joint():
    model = robodyn.models.load("puma560")
    traj = tj.sinusoid(np.full(6, 3.0), 0.5, 1.0, 100)
    with pytest.raises(
        ValueError, match="joint 'joint3' goes above its limit 0.785398 at t = 0.09 s"
    ):
        tj.check_limits(model, traj)
    with pytest.raises(ValueError, match="has 2 joints but model 'puma560' has 6"):
        tj.check_limits(model, tj.sinusoid([0.1, 0.1], 1, 1, 10))


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: tj.sinusoid(1, 1, -1, 100), "duration must be a positive"),
        (lambda: tj.sinusoid(1, 1, 1, 0), "rate must be a positive"),
        (lambda: tj.sinusoid([1, np.nan], 1, 1, 10), "amplitude contains non-finite"),
        (lambda: tj.polynomial([[0], [1]], [0, 0], 10), "strictly increasing"),
        (lambda: tj.polynomial([[0], [1]], [0, 1], 10, order=4), "order must be 3"),
        (lambda: tj.trapezoidal([0], [1], 0, 1, 10), "must be > 0"),
        (lambda: tj.minimum_jerk([0, 0], [1, 1, 1], 1, 10), "start has 2 values, goal has 3"),
    ],
)
def test_bad_arguments(call, message):
    with pytest.raises(ValueError, match=message):
        call()
