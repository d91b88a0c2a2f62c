"""τ, τ̇, τ̈ of the rigid-body inverse dynamics (robodyn.dynamics.time_derivatives)."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import robodyn
from conftest import JIT_DISABLED
from random_models import random_model
from robodyn._fastpath import STATE_BOUND
from robodyn.dynamics.time_derivatives import TorqueRates, torque_rates

MODELS = ("panda", "ur5", "stanford_arm", "cartesian_3p", "planar_2r")


def sinusoids(n: int, seed: int):
    """A smooth motion q(t) = Σ_i A_i sin(ω_i t + φ_i) per joint: derivs(t, k) gives
    q⁽ᵏ⁾(t) (n,) exactly (d/dt sin(x) = sin(x + π/2))."""
    rng = np.random.default_rng(seed)
    amp = rng.uniform(-1.0, 1.0, (3, n))
    omega = rng.uniform(0.5, 2.5, (3, n))
    phase = rng.uniform(0.0, 2 * np.pi, (3, n))

    def derivs(t, k):
        """q⁽ᵏ⁾ at the times t (any shape): shape (*t.shape, n)."""
        t = np.asarray(t, dtype=float)[..., None, None]
        return np.sum(amp * omega**k * np.sin(omega * t + phase + k * np.pi / 2), axis=-2)

    return derivs


def rates_at(model, derivs, t, **kw) -> TorqueRates:
    """torque_rates along ``derivs`` at time t (a float or an array of times)."""
    return torque_rates(model, *motion(derivs, t), **kw)


def motion(derivs, t):
    """(q, q̇, q̈, q⁽³⁾, q⁽⁴⁾) at the times t: each (*t.shape, n)."""
    return [derivs(t, k) for k in range(5)]


@pytest.mark.parametrize("name", MODELS)
def test_tau_is_the_rigid_body_inverse_dynamics(name):
    """tau == inverse_dynamics(..., actuators=False) to 1e-12 relative (same physics)."""
    model = robodyn.models.load(name)
    t = np.linspace(0.0, 3.0, 7)
    d = motion(sinusoids(model.n, 1), t)
    got = torque_rates(model, *d)
    want = robodyn.inverse_dynamics(model, d[0], d[1], d[2], actuators=False)
    assert got.tau.shape == want.shape == (7, model.n)
    np.testing.assert_allclose(got.tau, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


def test_random_tree_with_prismatic_joints_and_odd_gravity():
    """Trees, prismatic joints, arbitrary axes and gravity: tau matches the RNEA and
    τ̇, τ̈ match central differences (h = 1e-4 s, error O(h²) ~ 1e-8 relative)."""
    rng = np.random.default_rng(7)
    model = random_model(rng, 6, tree=True, prismatic=0.5)
    gravity = np.array([1.0, -2.0, -9.0])
    derivs = sinusoids(model.n, 2)
    d = motion(derivs, np.array([0.4]))
    got = torque_rates(model, *d, gravity=gravity)
    want = robodyn.inverse_dynamics(model, d[0], d[1], d[2], actuators=False, gravity=gravity)
    np.testing.assert_allclose(got.tau, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
    _check_against_differences(model, derivs, 0.4, gravity=gravity)


def test_pendulum_closed_form():
    """1-DOF arm (lecture notes 001: I = Iarm + M l² = 0.0775 kg·m² about the joint,
    m g c = (m l/2 + M l) g = 3.75 N·m): τ = I q̈ + mgc sin q and its derivatives by hand,
    to 1e-12."""
    model = robodyn.models.load("one_dof_arm")
    inertia, mgc = 0.0775, 3.75
    q, qd, qdd, q3, q4 = 0.7, -1.3, 2.1, -4.0, 5.5
    got = torque_rates(model, [q], [qd], [qdd], [q3], [q4])
    tau = inertia * qdd + mgc * np.sin(q)
    taud = inertia * q3 + mgc * np.cos(q) * qd
    taudd = inertia * q4 + mgc * (np.cos(q) * qdd - np.sin(q) * qd**2)
    np.testing.assert_allclose(got.tau, [tau], rtol=1e-12)
    np.testing.assert_allclose(got.taud, [taud], rtol=1e-12)
    np.testing.assert_allclose(got.taudd, [taudd], rtol=1e-12)


def _two_link_tau(t, q1, q2):
    """Lecture notes 003's 2R arm (H11, H12, H22, h, G1, G2) with planar_2r's defaults,
    as SymPy expressions of t for the joint functions q1(t), q2(t)."""
    l1, lc1, lc2, m1, m2, g = 0.5, 0.25, 0.2, 2.0, 1.5, 9.81
    i1, i2 = m1 * l1**2 / 12, m2 * 0.4**2 / 12
    a1, a2 = q1(t), q2(t)
    d1, d2 = sp.diff(a1, t), sp.diff(a2, t)
    dd1, dd2 = sp.diff(a1, t, 2), sp.diff(a2, t, 2)
    h11 = m1 * lc1**2 + i1 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * sp.cos(a2)) + i2
    h12 = m2 * (lc2**2 + l1 * lc2 * sp.cos(a2)) + i2
    h22 = m2 * lc2**2 + i2
    h = m2 * l1 * lc2 * sp.sin(a2)
    g1 = m1 * lc1 * g * sp.cos(a1) + m2 * g * (lc2 * sp.cos(a1 + a2) + l1 * sp.cos(a1))
    g2 = m2 * g * lc2 * sp.cos(a1 + a2)
    tau1 = h11 * dd1 + h12 * dd2 - h * d2**2 - 2 * h * d1 * d2 + g1
    tau2 = h22 * dd2 + h12 * dd1 + h * d1**2 + g2
    return [tau1, tau2]


def test_two_link_arm_against_sympy():
    """planar_2r: τ(t), τ̇, τ̈ from the lecture's closed form differentiated by SymPy, 1e-10."""
    t = sp.Symbol("t")
    q1, q2 = sp.Function("q1"), sp.Function("q2")
    taus = _two_link_tau(t, q1, q2)
    values = {1: (0.3, -0.8, 1.7, 2.2, -3.1), 2: (-1.1, 0.6, -0.9, 1.4, 4.0)}
    subs = {}
    for j, fn in ((1, q1), (2, q2)):
        for k in range(4, -1, -1):  # highest derivative first: the Derivative nodes go
            subs[sp.diff(fn(t), t, k) if k else fn(t)] = values[j][k]
    want = np.array(
        [[float(sp.diff(e, t, k).subs(subs)) for e in taus] for k in range(3)], dtype=float
    )
    model = robodyn.models.load("planar_2r")
    got = torque_rates(model, *[[values[1][k], values[2][k]] for k in range(5)])
    for k, name in enumerate(("tau", "taud", "taudd")):
        np.testing.assert_allclose(getattr(got, name), want[k], rtol=1e-10, atol=1e-12)


def _check_against_differences(model, derivs, t0, **kw):
    """τ̇ vs (τ(t+h) − τ(t−h)) / 2h and τ̈ vs the same of τ̇, h = 1e-4 s: the truncation
    error is h²/6 |x⁽³⁾| ~ 1e-9 relative for these O(1)-frequency motions, rounding
    ε |τ| / h ~ 1e-12; the bound 1e-6 leaves margin for both."""
    h = 1e-4
    r0, rp, rm = (rates_at(model, derivs, t, **kw) for t in (t0, t0 + h, t0 - h))
    for name, base in (("taud", "tau"), ("taudd", "taud")):
        fd = (getattr(rp, base) - getattr(rm, base)) / (2 * h)
        exact = getattr(r0, name)
        err = np.abs(fd - exact).max() / np.abs(exact).max()
        assert err < 1e-6, f"{name}: relative error {err:.2e} against central differences"


@pytest.mark.parametrize("name", ("panda", "ur5"))
@pytest.mark.parametrize("t0", (0.0, 0.9, 2.3))
def test_rates_against_central_differences(name, t0):
    """Panda and UR5 along a sum of sinusoids: τ̇, τ̈ agree with central differences of
    τ and τ̇ to < 1e-6 relative (h = 1e-4 s)."""
    model = robodyn.models.load(name)
    _check_against_differences(model, sinusoids(model.n, 3), t0)


def test_batch_shapes_and_single_state():
    """(..., n) in, (..., n) out; one state (n,) gives (n,); each sample as alone."""
    model = robodyn.models.load("panda")
    derivs = sinusoids(model.n, 4)
    times = np.linspace(0.0, 1.0, 6).reshape(2, 3)
    batch = rates_at(model, derivs, times)
    for name in ("tau", "taud", "taudd"):
        assert getattr(batch, name).shape == (2, 3, model.n)
    one = rates_at(model, derivs, times[1, 2])
    assert one.tau.shape == (model.n,)
    for name in ("tau", "taud", "taudd"):
        np.testing.assert_allclose(getattr(batch, name)[1, 2], getattr(one, name), rtol=1e-14)


@pytest.mark.skipif(JIT_DISABLED, reason="a large batch is slow without the JIT")
def test_parallel_batch_equals_serial():
    """A batch over the parallel threshold (256) gives the same numbers sample by sample."""
    model = robodyn.models.load("ur5")
    times = np.linspace(0.0, 5.0, 300)
    big = rates_at(model, sinusoids(model.n, 5), times)
    small = rates_at(model, sinusoids(model.n, 5), times[:10])
    np.testing.assert_allclose(big.taudd[:10], small.taudd, rtol=1e-14, atol=1e-12)


def test_wrong_shapes_and_values_are_refused():
    """Shapes name the argument with got vs expected; NaN/inf are refused like the RNEA."""
    model = robodyn.models.load("panda")
    n = model.n
    z = np.zeros(n)
    want = rf"qddd must have shape \({n},\) or \(\.\.\., {n}\).*got shape \({n + 1},\)"
    with pytest.raises(ValueError, match=want):
        torque_rates(model, z, z, z, np.zeros(n + 1), z)
    with pytest.raises(ValueError, match="qdddd has leading shape"):
        torque_rates(model, z, z, z, z, np.zeros((2, n)))
    bad = z.copy()
    bad[3] = np.nan
    with pytest.raises(ValueError, match="qdddd contains non-finite"):
        torque_rates(model, z, z, z, z, bad)
    with pytest.raises(ValueError, match="gravity must be None"):
        torque_rates(model, z, z, z, z, z, gravity=[0.0, 1.0])
    with pytest.raises(ValueError, match="closed chain"):
        fourbar = robodyn.models.load("fourbar")
        torque_rates(fourbar, *[np.zeros(fourbar.n)] * 5)


@pytest.mark.parametrize("name", ("ur5", "stanford_arm"))
def test_inputs_at_the_state_bound_give_finite_output(name):
    """Every input at ±1e30, the accepted bound (docs/conventions.md): τ̈ is of degree
    4 in q̇ (times q for prismatic joints), ~1e180 at most, finite."""
    model = robodyn.models.load(name)
    x = np.full(model.n, STATE_BOUND)
    got = torque_rates(model, x, x, -x, x, x)
    assert all(np.isfinite(getattr(got, k)).all() for k in ("tau", "taud", "taudd"))
