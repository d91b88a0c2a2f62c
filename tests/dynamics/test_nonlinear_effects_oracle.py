"""``nonlinear_effects`` (C(q, q̇) q̇ + G(q)) against Pinocchio 4.1's ``nonLinearEffects``
on the Panda, UR5, Kinova and double-pendulum URDFs of example-robot-data 6.0; with the
drives on, plus the friction and spring law of docs/conventions.md; and with a
``gravity=`` override against Pinocchio's ``model.gravity`` set to the same vector."""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from pin_oracle import close, load_pair

pin = pytest.importorskip("pinocchio")

ROBOTS = ("panda", "ur5", "kinova", "double_pendulum")


@pytest.fixture(scope="module", params=ROBOTS)
def pair(request, example_urdf):
    return load_pair(pin, example_urdf(request.param))


def _states(model, count=64, seed=5):
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(model.q_min), model.q_min, -np.pi)
    hi = np.where(np.isfinite(model.q_max), model.q_max, np.pi)
    q = rng.uniform(lo, hi, size=(count, model.n))
    qd = rng.uniform(-2.0, 2.0, size=(count, model.n))
    qd[:4] = 0.0  # at rest: G alone, and Coulomb friction 0
    return q, qd


def test_nonlinear_effects_vs_pinocchio(pair):
    q, qd = _states(pair.model)
    h = robodyn.nonlinear_effects(pair.model, q, qd, actuators=False)
    assert h.shape == q.shape
    close(h, pair.per_sample(pin.nonLinearEffects, q, qd), rtol=1e-10, scale=1e-10)


def test_nonlinear_effects_with_drives(pair):
    """actuators=True adds F_v q̇ + F_s(q̇) + K (q − q_rest), +F_s+ for q̇ > 0, −F_s− for
    q̇ < 0, 0 at rest; the rotor inertia does not enter (q̈ = 0)."""
    rng = np.random.default_rng(9)
    n = pair.model.n
    fv, fp, fn, k, rest = rng.uniform(0.0, 2.0, size=(5, n))
    acts = [
        robodyn.Actuator(
            gear_ratio=50.0,
            rotor_inertia=1e-4,
            viscous=fv[i],
            coulomb_pos=fp[i],
            coulomb_neg=fn[i],
            stiffness=k[i],
            rest=rest[i],
        )
        for i in range(n)
    ]
    model = pair.model.replace(actuators=acts)
    q, qd = _states(model)
    coulomb = np.where(qd > 0, fp, np.where(qd < 0, -fn, 0.0))
    expected = pair.per_sample(pin.nonLinearEffects, q, qd) + fv * qd + coulomb + k * (q - rest)
    close(robodyn.nonlinear_effects(model, q, qd), expected, rtol=1e-10, scale=1e-10)


def test_nonlinear_effects_gravity_override_vs_pinocchio(pair):
    g = np.array([1.5, -2.0, -7.0])  # m/s², base frame
    pm = pin.Model(pair.pin_model)
    pm.gravity = pin.Motion(g, np.zeros(3))
    q, qd = _states(pair.model)
    h = robodyn.nonlinear_effects(pair.model, q, qd, gravity=g, actuators=False)
    close(h, pair.per_sample(pin.nonLinearEffects, q, qd, pin_model=pm), rtol=1e-10, scale=1e-10)
