"""Identification, part 2: excitation trajectories and least-squares estimation.

The measured data are simulated: Γ = robodyn.inverse_dynamics(PUMA 560, q, q̇, q̈) along
an excitation trajectory plus 1 % Gaussian noise (per joint, σ_j = 1 % of that joint's
RMS torque on the trajectory), the PUMA's published parameters (robodyn.models.puma560:
Armstrong, Khatib & Burdick 1986; Corke & Armstrong-Hélouvry 1994) being the truth.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import robodyn
from conftest import JIT_DISABLED
from robodyn import models
from robodyn.identification import (
    IdentificationWarning,
    base_parameters,
    excitation_trajectory,
    filter_measurements,
    fourier_trajectory,
    identify,
    mass_matrix_eigenvalues,
    parameters,
    regressor_condition,
    with_parameters,
)

# Limits of the experiment (rad/s², rad/s); positions: the PUMA's joint limits.
ACC = np.array([6.0, 6.0, 8.0, 15.0, 15.0, 15.0])
VEL = np.array([1.5, 1.5, 2.0, 3.0, 3.0, 3.0])
FREQ = 0.1  # Hz: a 10 s period
# Sizes: the full test with JIT; smaller (fewer harmonics, samples, iterations) without.
HARMONICS = 2 if JIT_DISABLED else 3
SAMPLES = 24 if JIT_DISABLED else 32
ITERATIONS = 15 if JIT_DISABLED else 30
RATE = 50.0 if JIT_DISABLED else 100.0
PERIODS = 1 if JIT_DISABLED else 2
NOISE = 0.01
WELL_EXCITED = 0.005  # relative standard deviation: 2 % is then a 4σ bound


@pytest.fixture(scope="module")
def puma():
    model = models.load("puma560")
    base = base_parameters(model)
    exc = excitation_trajectory(
        model,
        acceleration_limit=ACC,
        velocity_limit=VEL,
        frequency=FREQ,
        harmonics=HARMONICS,
        duration=PERIODS / FREQ,
        rate=RATE,
        base=base,
        samples=SAMPLES,
        iterations=ITERATIONS,
        seed=0,
    )
    return model, base, exc


def _measure(model, traj, rng):
    tau = robodyn.inverse_dynamics(model, traj.q, traj.qd, traj.qdd)
    rms = np.sqrt(np.mean(tau**2, axis=0))
    return tau, tau + rng.normal(size=tau.shape) * NOISE * rms


def _validation(model, base, rng):
    """A different trajectory: random Fourier coefficients (another seed, 4 harmonics)."""
    traj = excitation_trajectory(
        model,
        acceleration_limit=ACC,
        velocity_limit=VEL,
        frequency=FREQ,
        harmonics=4,
        rate=RATE,
        base=base,
        iterations=0,
        seed=11,
    ).trajectory
    return traj, *_measure(model, traj, rng)


def _rms_ratio(pred, ref):
    return np.sqrt(np.mean((pred - ref) ** 2, axis=0)) / np.sqrt(np.mean(ref**2, axis=0))


# --- excitation ----------------------------------------------------------------------


def test_excitation_respects_all_limits(puma):
    model, _, exc = puma
    tr = exc.trajectory
    assert tr.q.shape == (int(PERIODS / FREQ * RATE) + 1, 6)
    assert np.all(tr.q >= model.q_min) and np.all(tr.q <= model.q_max)
    assert np.all(np.abs(tr.qd) <= VEL) and np.all(np.abs(tr.qdd) <= ACC)
    # Between the samples too: the same series sampled 20 times more densely.
    dense = fourier_trajectory(exc.a, exc.b, exc.offset, FREQ, 1 / FREQ, 20 * RATE)
    assert np.all(dense.q >= model.q_min) and np.all(dense.q <= model.q_max)
    assert np.all(np.abs(dense.qd) <= VEL) and np.all(np.abs(dense.qdd) <= ACC)
    # Each joint reaches at least one of its (5 % shrunk) limits: nothing is wasted.
    use = np.maximum.reduce(
        [
            np.abs(dense.qd).max(0) / VEL,
            np.abs(dense.qdd).max(0) / ACC,
            (dense.q.max(0) - exc.offset) / (model.q_max - exc.offset),
            (exc.offset - dense.q.min(0)) / (exc.offset - model.q_min),
        ]
    )
    assert np.all(use > 0.9)


def _uniformly_scaled_random(model, base, seed):
    """A random trajectory of the same length and limits: random Fourier coefficients
    (same harmonics and period, a_jl, b_jl ~ N(0, 1/l²)) about the middle of each
    joint's range, scaled by one factor, the largest that keeps every joint within all
    its limits (shrunk by the same 5 % margin)."""
    rng = np.random.default_rng(seed)
    a, b = rng.normal(size=(2, model.n, HARMONICS)) / np.arange(1, HARMONICS + 1)
    mid = 0.5 * (model.q_min + model.q_max)
    half = 0.5 * (model.q_max - model.q_min)
    dense = fourier_trajectory(a, b, mid, FREQ, 1 / FREQ, 10 * RATE)
    s = 0.95 * min(
        (half / np.abs(dense.q - mid).max(0)).min(),
        (VEL / np.abs(dense.qd).max(0)).min(),
        (ACC / np.abs(dense.qdd).max(0)).min(),
    )
    return fourier_trajectory(s * a, s * b, mid, FREQ, PERIODS / FREQ, RATE)


def test_excitation_is_better_conditioned_than_random_trajectories(puma):
    """Acceptance: cond(W) (unit-norm columns) at least 5× lower than a random
    trajectory's of the same length and limits (the median of 7 random draws). Measured
    with JIT: optimised 8.7, random 37–497 (median 51). Also ≥ 2× lower than random
    coefficients scaled joint by joint to their limits (the optimiser's starting family;
    measured 18–126, median 23), a stronger reference."""
    model, base, exc = puma
    tr = exc.trajectory
    assert exc.condition_number == pytest.approx(
        regressor_condition(model, tr.q, tr.qd, tr.qdd, base=base), rel=1e-12
    )
    random = []
    for seed in range(7):
        r = _uniformly_scaled_random(model, base, 100 + seed)
        assert np.all(np.abs(r.qd) <= VEL) and np.all(np.abs(r.qdd) <= ACC)
        assert np.all(r.q >= model.q_min) and np.all(r.q <= model.q_max)
        assert r.q.shape == tr.q.shape
        random.append(regressor_condition(model, r.q, r.qd, r.qdd, base=base))
    assert 5 * exc.condition_number <= np.median(random)
    per_joint = [
        excitation_trajectory(
            model,
            acceleration_limit=ACC,
            velocity_limit=VEL,
            frequency=FREQ,
            harmonics=HARMONICS,
            duration=PERIODS / FREQ,
            rate=RATE,
            base=base,
            iterations=0,
            seed=50 + seed,
        ).condition_number
        for seed in range(5)
    ]
    assert 2 * exc.condition_number <= np.median(per_joint)
    assert exc.condition_number < exc.initial_condition_number


def test_fourier_trajectory_derivatives_and_period():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(2, 3, 4))
    off = np.array([0.1, -0.2, 0.3])
    tr = fourier_trajectory(a, b, off, 0.5, 2.0, 2000.0)
    dt = 1 / 2000.0
    np.testing.assert_allclose(np.gradient(tr.q, dt, axis=0)[1:-1], tr.qd[1:-1], atol=2e-5)
    np.testing.assert_allclose(np.gradient(tr.qd, dt, axis=0)[1:-1], tr.qdd[1:-1], atol=2e-4)
    for x in (tr.q, tr.qd, tr.qdd):  # periodic: T = 2 s
        np.testing.assert_allclose(x[-1], x[0], atol=1e-12)
    np.testing.assert_allclose(tr.q.mean(axis=0), off, atol=1e-3)
    with pytest.raises(ValueError, match="offset"):
        fourier_trajectory(a, b, off[:2], 0.5, 2.0, 100.0)
    with pytest.raises(ValueError, match="frequency"):
        fourier_trajectory(a, b, off, 0.0, 2.0, 100.0)


def test_excitation_rejects_bad_arguments():
    arm = models.load("planar_2r")
    with pytest.raises(ValueError, match="q_min and q_max"):
        excitation_trajectory(arm, acceleration_limit=1.0, velocity_limit=1.0)
    kw = dict(q_min=-1.0, q_max=1.0, acceleration_limit=1.0)
    with pytest.raises(ValueError, match="velocity_limit"):
        excitation_trajectory(arm, **kw)
    with pytest.raises(ValueError, match="acceleration_limit"):
        excitation_trajectory(arm, **{**kw, "acceleration_limit": -1.0}, velocity_limit=1.0)
    with pytest.raises(ValueError, match="harmonics"):
        excitation_trajectory(arm, **kw, velocity_limit=1.0, harmonics=0)


# --- estimation ----------------------------------------------------------------------


def test_identify_puma_from_noisy_simulated_torques(puma, rng):
    """Acceptance: 1 % torque noise, weighted least squares. Well-excited base parameters
    (relative standard deviation < 0.5 %) are within 2 % of the truth; the identified
    model predicts a different trajectory's torques within 2 % RMS on every joint.
    Measured with JIT: 24 of 58 base parameters well excited, worst error 0.22 %, every
    error within 2.7 σ; validation RMS error 1.0 % of the RMS torque against the noisy
    torques (the noise itself) and ≤ 0.13 % against the noise-free ones."""
    model, base, exc = puma
    tr = exc.trajectory
    _, measured = _measure(model, tr, rng)
    with warnings.catch_warnings():
        warnings.simplefilter("error", IdentificationWarning)
        result = identify(model, tr.q, tr.qd, tr.qdd, measured, weights="joint", base=base)
    truth = base.from_standard(parameters(model))
    well = result.relative_std < WELL_EXCITED
    assert well.sum() >= (12 if JIT_DISABLED else 20)
    err = np.abs(result.values[well] - truth[well]) / np.abs(truth[well])
    assert np.all(err < 0.02), dict(zip(np.array(base.names)[well], err, strict=True))
    # The error of every parameter is within 5 standard deviations.
    assert np.all(np.abs(result.values - truth) < 5 * result.std)
    assert result.positive_definite and result.min_mass_eigenvalue > 0
    np.testing.assert_allclose(result.sigma / (NOISE * np.sqrt(np.mean(measured**2, 0))), 1, 0.1)
    val, clean, noisy = _validation(model, base, rng)
    pred = result.predict(val.q, val.qd, val.qdd)
    assert pred.shape == val.q.shape
    assert np.all(_rms_ratio(pred, noisy) < 0.02)
    assert np.all(_rms_ratio(pred, clean) < 0.005)


def test_identify_ordinary_least_squares_is_exact_without_noise(puma):
    model, base, exc = puma
    tr = exc.trajectory
    tau = robodyn.inverse_dynamics(model, tr.q, tr.qd, tr.qdd)
    result = identify(model, tr.q, tr.qd, tr.qdd, tau, base=base)
    truth = base.from_standard(parameters(model))
    scale = np.abs(truth).max()
    np.testing.assert_allclose(result.values, truth, rtol=1e-7, atol=1e-9 * scale)
    assert np.abs(result.residual).max() < 1e-8 * np.abs(tau).max()
    assert result.residual.shape == tau.shape and result.rms_residual.shape == (6,)
    assert result.names == base.names


def test_identify_in_a_given_gravity(puma):
    """gravity= (issue 12): torques measured under another gravity identify the same β
    when identify is told that gravity, and fail to without it."""
    model, base, exc = puma
    tr = exc.trajectory
    tilted = np.array([1.2, -0.5, -9.6])  # m/s², base frame (a tilted mounting)
    tau = robodyn.inverse_dynamics(model, tr.q, tr.qd, tr.qdd, gravity=tilted)
    # A tilted gravity makes more groupings identifiable than the fixture's vertical one,
    # so the base is computed in it (identify's default).
    result = identify(model, tr.q, tr.qd, tr.qdd, tau, gravity=tilted)
    assert result.base.count > base.count
    truth = result.base.from_standard(parameters(model))
    scale = np.abs(truth).max()
    np.testing.assert_allclose(result.values, truth, rtol=1e-7, atol=1e-9 * scale)
    assert np.abs(result.residual).max() < 1e-8 * np.abs(tau).max()
    with pytest.warns(IdentificationWarning, match="not positive definite"):
        wrong = identify(model, tr.q, tr.qd, tr.qdd, tau, base=base)
    assert np.abs(wrong.residual).max() > 1e-3 * np.abs(tau).max()
    with pytest.raises(ValueError, match="gravity must be None"):
        identify(model, tr.q, tr.qd, tr.qdd, tau, gravity=True, base=base)


def test_identify_with_given_weights_and_batches(puma, rng):
    model, base, exc = puma
    tr = exc.trajectory
    clean, measured = _measure(model, tr, rng)
    sigma = NOISE * np.sqrt(np.mean(clean**2, axis=0))
    a = identify(model, tr.q, tr.qd, tr.qdd, measured, weights=1 / sigma, base=base)
    b = identify(model, tr.q, tr.qd, tr.qdd, measured, weights="joint", base=base)
    np.testing.assert_allclose(a.values, b.values, rtol=0, atol=0.1 * a.std.max())
    np.testing.assert_allclose(a.std, b.std, rtol=0.1)
    np.testing.assert_allclose(a.sigma, sigma, rtol=0.1)
    # Leading axes: two halves as a (2, N/2, n) batch give the same estimate.
    k = (tr.q.shape[0] // 2) * 2
    split = [x[:k].reshape(2, k // 2, 6) for x in (tr.q, tr.qd, tr.qdd, measured)]
    c = identify(model, *split, base=base)
    d = identify(model, tr.q[:k], tr.qd[:k], tr.qdd[:k], measured[:k], base=base)
    np.testing.assert_allclose(c.values, d.values, rtol=1e-10, atol=1e-12)
    assert c.residual.shape == (2, k // 2, 6)


def test_identify_flags_a_mass_matrix_that_is_not_positive_definite(puma):
    """Torques of the opposite sign identify −β: B(q) = −B_true is negative definite."""
    model, base, exc = puma
    tr = exc.trajectory
    tau = robodyn.inverse_dynamics(model, tr.q, tr.qd, tr.qdd)
    with pytest.warns(IdentificationWarning, match="not positive definite"):
        result = identify(model, tr.q, tr.qd, tr.qdd, -tau, base=base, check_samples=20)
    assert not result.positive_definite and result.min_mass_eigenvalue < 0
    # The eigenvalues of B(q) from the true base parameters are those of mass_matrix.
    q = tr.q[:: max(1, tr.q.shape[0] // 5)]
    eig = mass_matrix_eigenvalues(
        model, q, base=base, values=base.from_standard(parameters(model))
    )
    ref = np.linalg.eigvalsh(robodyn.mass_matrix(model, q))
    np.testing.assert_allclose(eig, ref, rtol=1e-9)


def test_identify_physically_consistent(puma, rng):
    """physical=True: standard parameters that make a valid model (masses ≥ 0, inertias
    physical, friction ≥ 0) whose inverse dynamics is the identified model, and which
    predicts the validation trajectory as well (within 2 %)."""
    model, base, exc = puma
    tr = exc.trajectory
    _, measured = _measure(model, tr, rng)
    free = identify(model, tr.q, tr.qd, tr.qdd, measured, weights="joint", base=base)
    result = identify(
        model, tr.q, tr.qd, tr.qdd, measured, weights="joint", base=base, physical=True
    )
    fitted = with_parameters(model, result.standard)  # raises if not physical
    assert np.all(fitted.mass >= 0)
    np.testing.assert_allclose(result.values, base.from_standard(result.standard), rtol=1e-12)
    val, _, noisy = _validation(model, base, rng)
    pred = result.predict(val.q, val.qd, val.qdd)
    np.testing.assert_allclose(
        robodyn.inverse_dynamics(fitted, val.q, val.qd, val.qdd), pred, rtol=1e-9, atol=1e-9
    )
    assert np.all(_rms_ratio(pred, noisy) < 0.02)
    # The constraints cost little: the fit residual grows by < 1 %.
    assert np.all(result.rms_residual < 1.01 * free.rms_residual)


def test_identify_from_filtered_measurements(puma, rng):
    """A log-like pipeline: q at 1 kHz with 10⁻⁴ rad encoder noise, torques with 1 %
    noise (unfiltered), q filtered at 2 Hz (> 6 × the top harmonic), q̇, q̈ by central
    differences, 1 s trimmed at each end; the identified model predicts the clean
    validation torques within 3 % RMS (measured with JIT: ≤ 0.04 %; filtering the
    torques as well at 2 Hz gives 7-11 %: the Coulomb steps are smeared)."""
    model, base, exc = puma
    rate = 200.0 if JIT_DISABLED else 1000.0
    tr = fourier_trajectory(exc.a, exc.b, exc.offset, FREQ, PERIODS / FREQ, rate)
    _, measured = _measure(model, tr, rng)
    q_log = tr.q + rng.normal(size=tr.q.shape) * 1e-4
    data = filter_measurements(tr.t, q_log, measured, cutoff_hz=2.0).trimmed(int(rate))
    result = identify(model, data.q, data.qd, data.qdd, data.tau, weights="joint", base=base)
    val, clean_val, _ = _validation(model, base, rng)
    assert np.all(_rms_ratio(result.predict(val.q, val.qd, val.qdd), clean_val) < 0.03)


def test_identify_rejects_bad_input(puma):
    model, base, exc = puma
    tr = exc.trajectory
    tau = np.zeros_like(tr.q)
    with pytest.raises(ValueError, match="tau"):
        identify(model, tr.q, tr.qd, tr.qdd, tau[:, :5], base=base)
    with pytest.raises(ValueError, match="more samples"):
        identify(model, tr.q[:5], tr.qd[:5], tr.qdd[:5], tau[:5], base=base)
    with pytest.raises(ValueError, match="weights"):
        identify(model, tr.q, tr.qd, tr.qdd, tau, weights=np.ones(4), base=base)
    with pytest.raises(ValueError, match="weights must be finite and > 0"):
        identify(model, tr.q, tr.qd, tr.qdd, tau, weights=-np.ones(6), base=base)
    with pytest.raises(ValueError, match="base"):
        identify(model, tr.q, tr.qd, tr.qdd, tau, base=base_parameters(models.load("planar_2r")))
