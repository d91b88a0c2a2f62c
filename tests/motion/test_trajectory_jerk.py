"""Jerk and snap of the trajectories: Trajectory.qddd and Trajectory.qdddd."""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn.kinematics.forward import frame_pose
from robodyn.motion import cartesian
from robodyn.motion.trajectory import (
    Trajectory,
    minimum_jerk,
    polynomial,
    sinusoid,
    trapezoidal,
)


def test_sinusoid_closed_forms():
    """q = A sin ωt: q⁽³⁾ = −A ω³ cos ωt, q⁽⁴⁾ = A ω⁴ sin ωt, exact to 1e-13."""
    amp = np.array([0.5, -2.0])
    traj = sinusoid(amp, 1.5, 2.0, 100.0, offset=0.3)
    w = 2 * np.pi * 1.5
    t = traj.t[:, None]
    np.testing.assert_allclose(traj.qddd, -amp * w**3 * np.cos(w * t), rtol=1e-13, atol=1e-10)
    np.testing.assert_allclose(traj.qdddd, amp * w**4 * np.sin(w * t), rtol=1e-13, atol=1e-9)
    assert traj.qddd.shape == traj.qdddd.shape == traj.q.shape == (201, 2)


def _interior(t, knots, margin):
    """Samples at least ``margin`` s away from every knot (where differences are smooth)."""
    return np.min(np.abs(t[:, None] - np.asarray(knots)[None, :]), axis=1) > margin


@pytest.mark.parametrize("order", (3, 5))
def test_polynomial_against_differences(order):
    """q⁽³⁾ vs central differences of q̈ and q⁽⁴⁾ vs those of q⁽³⁾ (dt = 1 ms) inside the
    segments: the difference error is dt²/6 |q⁽⁵⁾|, ~1e-6 of |q⁽³⁾| here; bound 1e-4."""
    points = np.array([[0.0, 1.0], [0.8, -0.5], [0.2, 0.4], [1.0, 0.0]])
    times = [0.0, 0.7, 1.5, 2.2]
    traj = polynomial(points, times, 1000.0, order=order)
    dt = traj.t[1] - traj.t[0]
    inside = _interior(traj.t, times, 3 * dt)[1:-1]
    for rate, base in ((traj.qddd, traj.qdd), (traj.qdddd, traj.qddd)):
        fd = (base[2:] - base[:-2]) / (2 * dt)
        scale = np.abs(traj.qddd).max()
        err = np.abs(fd[inside] - rate[1:-1][inside]).max() / scale
        assert err < 1e-4
    if order == 3:
        assert np.all(traj.qdddd == 0.0)


def test_quintic_closed_form():
    """Rest-to-rest quintic 0 → d in T: q⁽³⁾ = d (60 − 360 s + 360 s²) / T³ and
    q⁽⁴⁾ = d (720 s − 360) / T⁴, s = t / T (the derivatives of 10s³ − 15s⁴ + 6s⁵)."""
    d, duration = 0.6, 2.0
    traj = minimum_jerk(0.0, d, duration, 50.0)
    s = traj.t / duration
    jerk = d * (60 - 360 * s + 360 * s**2) / duration**3
    snap = d * (720 * s - 360) / duration**4
    np.testing.assert_allclose(traj.qddd[:, 0], jerk, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(traj.qdddd[:, 0], snap, rtol=1e-12, atol=1e-12)
    same = polynomial([[0.0], [d]], [0.0, duration], 50.0, order=5)
    np.testing.assert_array_equal(traj.qddd, same.qddd)


def test_cubic_jerk_is_piecewise_constant():
    """A cubic from 0 to 1 in 1 s at rest: q = 3t² − 2t³, q⁽³⁾ = −12, q⁽⁴⁾ = 0."""
    traj = polynomial([[0.0], [1.0]], [0.0, 1.0], 20.0, order=3)
    np.testing.assert_allclose(traj.qddd, -12.0, rtol=1e-12)
    np.testing.assert_array_equal(traj.qdddd, 0.0)


def test_trapezoidal_has_no_jerk():
    """The jerk of a trapezoidal profile is impulsive: both fields are None."""
    traj = trapezoidal([0.0, 0.0], [1.0, -0.5], 1.0, 2.0, 100.0)
    assert traj.qddd is None and traj.qdddd is None


def test_fields_are_optional_and_checked():
    """Old positional calls still work (None); a wrong shape names the field."""
    t = np.arange(4) * 0.1
    q = np.zeros((4, 2))
    old = Trajectory(t, q, q, q, "by hand", {})
    assert old.qddd is None and old.qdddd is None
    Trajectory(t, q, q, q, qddd=q, qdddd=q)
    with pytest.raises(ValueError, match=r"qdddd must be None or have q's shape \(4, 2\)"):
        Trajectory(t, q, q, q, qdddd=np.zeros((4, 3)))


def _band_limited(q, dt, order, harmonics=30):
    """The order-th derivative of the periodic samples q (N, n) by FFT, keeping only the
    first ``harmonics`` harmonics (above them the spectrum is the IK's rounding)."""
    count = q.shape[0]
    k = np.fft.fftfreq(count, d=dt) * 2 * np.pi
    spec = np.fft.fft(q, axis=0)
    keep = (np.abs(np.fft.fftfreq(count) * count) <= harmonics)[:, None]
    return np.real(np.fft.ifft(np.where(keep, (1j * k[:, None]) ** order * spec, 0), axis=0))


def test_ellipse_jerk_and_snap():
    """UR5 ellipse, 1 s period at 250 Hz: q⁽³⁾, q⁽⁴⁾ against a band-limited spectral
    derivative of q within 1e-5 relative (measured 3e-7 and 9e-7; see cartesian's
    module docstring), and q̇, q̈ unchanged by the new fields."""
    model = robodyn.models.load("ur5")
    traj = cartesian.ellipse(model, period=1.0, rate=250.0)
    dt = traj.t[1] - traj.t[0]
    for order, value in ((3, traj.qddd), (4, traj.qdddd)):
        ref = _band_limited(traj.q, dt, order)
        assert np.abs(value - ref).max() / np.abs(ref).max() < 1e-5
    _, qdd = cartesian._periodic_derivatives(traj.q, dt)
    np.testing.assert_array_equal(traj.qdd, qdd)


def test_line_has_no_jerk():
    """A line's q⁽³⁾, q⁽⁴⁾ would come from repeated one-sided differences: None."""
    model = robodyn.models.load("ur5")
    q0 = cartesian.default_start(model)
    p0 = frame_pose(model, q0, "tool")[:3, 3]
    traj = cartesian.line(model, p0, p0 + np.array([0.05, 0.0, 0.0]), 0.5, rate=100.0, q0=q0)
    assert traj.qddd is None and traj.qdddd is None


def test_polynomial_jerk_overflow_gives_none():
    """A segment of 1e-80 s: q̈ = 0 at its start, but q⁽⁴⁾ = 360 / T⁴ overflows float64,
    so both fields are None rather than inf."""
    traj = polynomial([[0.0], [1.0]], [0.0, 1e-80], 1.0)
    assert np.isfinite(traj.qdd).all()
    assert traj.qddd is None and traj.qdddd is None


def test_closed_chain_ellipse_has_no_jerk():
    """A closed chain's passive joints have no q⁽³⁾, q⁽⁴⁾ from assemble: None."""
    traj = cartesian.ellipse(robodyn.models.load("five_bar"), period=1.0, rate=50.0)
    assert traj.qddd is None and traj.qdddd is None


def test_fourier_excitation_carries_its_exact_jerk_and_snap():
    """One harmonic written out (q = a/w sin wt − b/w cos wt): q⁽³⁾ = −a w² cos − b w² sin,
    q⁽⁴⁾ = a w³ sin − b w³ cos; several harmonics against differences of q̈."""
    from robodyn.identification import fourier_trajectory

    w = 2 * np.pi * 0.4
    one = fourier_trajectory([[0.3]], [[-0.2]], [0.1], 0.4, 2.0, 200)
    t = one.t
    np.testing.assert_allclose(
        one.qddd[:, 0], -0.3 * w**2 * np.cos(w * t) + 0.2 * w**2 * np.sin(w * t), atol=1e-14
    )
    np.testing.assert_allclose(
        one.qdddd[:, 0], 0.3 * w**3 * np.sin(w * t) + 0.2 * w**3 * np.cos(w * t), atol=1e-14
    )
    rng = np.random.default_rng(3)
    a, b = rng.uniform(-0.2, 0.2, (2, 3, 4))
    many = fourier_trajectory(a, b, np.zeros(3), 0.25, 4.0, 2000)
    h = 1.0 / 2000
    jerk = np.gradient(many.qdd, h, axis=0, edge_order=2)
    snap = np.gradient(many.qddd, h, axis=0, edge_order=2)
    assert np.abs(jerk - many.qddd).max() < 1e-4 * np.abs(many.qddd).max()
    assert np.abs(snap - many.qdddd).max() < 1e-4 * np.abs(many.qdddd).max()
