"""The lectures' simplifications (lecture notes 001, "Implementation": sin θ = θ and
cos θ = 1 for small θ, omit small masses and inertias, omit friction), each checked
against an independently simplified numeric model, and the error compare() measures.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from symbolic_chains import random_states

import robodyn
from robodyn.symbolic import compare, equivalent, generate, lagrange, newton_euler, simplify


@pytest.fixture(scope="module")
def puma():
    model = robodyn.models.load("puma560")
    return model, newton_euler(model)


def _torques(result, q, qd, qdd):
    return generate(result).compile()(q, qd, qdd)


def test_drop_friction(puma, rng):
    model, exact = puma
    simple = simplify(exact, drop_friction=True)
    assert simple.options["simplified"] == ("friction dropped",)
    acts = [
        robodyn.Actuator(a.gear_ratio, a.rotor_inertia, 0.0, 0.0, 0.0, a.stiffness, a.rest)
        for a in model.actuators
    ]
    q, qd, qdd = random_states(rng, model, 50)
    want = robodyn.inverse_dynamics(model.replace(actuators=acts), q, qd, qdd)
    np.testing.assert_allclose(_torques(simple, q, qd, qdd), want, atol=1e-11)
    err = compare(exact, simple, (q, qd, qdd))
    friction = model.viscous * qd + np.where(qd > 0, model.coulomb_pos, -model.coulomb_neg)
    np.testing.assert_allclose(err.max_error, np.abs(friction).max(axis=0), rtol=1e-10)
    np.testing.assert_allclose(err.rms_error, np.sqrt(np.mean(friction**2, axis=0)), rtol=1e-10)


def test_drop_light_bodies_and_small_inertias(puma, rng):
    model, exact = puma
    q, qd, qdd = random_states(rng, model, 50)
    light = model.mass < 0.5  # links 5 and 6, and link 1 (massless, as published)
    simple = simplify(exact, drop_bodies_below=0.5)
    assert "bodies lighter than 0.5 kg dropped (joint1, joint5, joint6)" in simple.view.notes[0]
    numeric = model.replace(
        mass=np.where(light, 0.0, model.mass),
        com=np.where(light[:, None], 0.0, model.com),
        inertia=np.where(light[:, None, None], 0.0, model.inertia),
    )
    np.testing.assert_allclose(
        _torques(simple, q, qd, qdd), robodyn.inverse_dynamics(numeric, q, qd, qdd), atol=1e-11
    )
    small = np.linalg.eigvalsh(model.inertia).max(axis=1) < 0.01
    point = simplify(exact, drop_inertia_below=0.01)
    numeric = model.replace(inertia=np.where(small[:, None, None], 0.0, model.inertia))
    np.testing.assert_allclose(
        _torques(point, q, qd, qdd), robodyn.inverse_dynamics(numeric, q, qd, qdd), atol=1e-11
    )
    err = compare(exact, simple, (q, qd, qdd))
    assert np.all(err.max_error > 0) and err.max_relative_error.max() < 0.5  # light: a small error


def test_small_angle_on_the_lecture_arm():
    model = robodyn.models.load("planar_2r")
    exact = lagrange(model, parameters="symbolic", actuators=False)
    small = simplify(exact, small_angle=True)
    m1, m2, l1, lc1, lc2, i1, i2 = (
        sp.Symbol(s, real=True) for s in ("m1", "m2", "l1", "lc1", "lc2", "Izz1_c", "Izz2_c")
    )
    h11 = m1 * lc1**2 + i1 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2) + i2  # cos θ2 -> 1
    assert equivalent(small.B[0, 0], h11).equal
    assert not small.tau.atoms(sp.sin, sp.cos)
    ne = simplify(
        newton_euler(model, parameters="symbolic", actuators=False), small_angle=["joint2"]
    )
    assert not any(e.has(sp.sin(ne.q[1]), sp.cos(ne.q[1])) for _, e in ne.assignments)
    assert any(e.has(sp.sin(ne.q[0])) for _, e in ne.assignments)
    errors = {}
    for amplitude in (0.05, 0.5):
        traj = robodyn.trajectory.sinusoid([amplitude, -amplitude], 0.5, 4.0, 100.0)
        errors[amplitude] = compare(model, simplify(lagrange(model), small_angle=True), traj)
        assert errors[amplitude].joint_names == model.joint_names
    assert errors[0.05].rms_relative_error.max() < 0.01 < errors[0.5].rms_relative_error.max()
    assert "max err" in str(errors[0.5])


def test_simplify_refuses_small_angles_on_prismatic_joints():
    result = newton_euler(robodyn.models.load("cartesian_2link"))
    with pytest.raises(ValueError, match="prismatic"):
        simplify(result, small_angle=["d1"])


def test_compare_takes_models_results_and_callables(puma, rng):
    model, exact = puma
    q, qd, qdd = random_states(rng, model, 10)
    err = compare(model, exact, (q, qd, qdd))
    assert err.max_error.max() < 1e-10  # the symbolic model is the numeric one
    err = compare(exact, lambda q, qd, qdd: np.zeros_like(q), (q, qd, qdd))
    np.testing.assert_allclose(err.max_error, err.peak_torque)
    table = robodyn.lookup_table(model, 3)  # a provider: compared by its inverse_dynamics
    err = compare(model, table, (q, qd, qdd))
    want = np.abs(table.inverse_dynamics(q, qd, qdd) - robodyn.inverse_dynamics(model, q, qd, qdd))
    np.testing.assert_allclose(err.max_error, want.max(axis=0), rtol=1e-12)


@pytest.mark.parametrize(
    "options",
    [
        {"drop_friction": True},
        {"drop_rotor_inertia": True},
        {"drop_stiffness": True},
        {"drop_bodies_below": 0.5},
        {"drop_inertia_below": 0.01},
    ],
)
def test_each_option_means_what_robodyn_simplified_means(options, rng):
    """The same option, the same simplification: symbolic vs numeric (``simplified``)."""
    import dataclasses

    base = robodyn.models.load("puma560")
    sprung = base.replace(  # springs, so that drop_stiffness has something to drop
        actuators=[dataclasses.replace(a, stiffness=3.0, rest=0.2) for a in base.actuators]
    )
    simple = simplify(newton_euler(sprung), **options)
    numeric = robodyn.simplified(sprung, **options)
    assert numeric.name != sprung.name  # something was dropped
    q, qd, qdd = random_states(rng, sprung, 30)
    want = robodyn.inverse_dynamics(numeric, q, qd, qdd)
    np.testing.assert_allclose(_torques(simple, q, qd, qdd), want, atol=1e-11)
    assert np.abs(want - robodyn.inverse_dynamics(sprung, q, qd, qdd)).max() > 1e-3


def test_simplify_checks_its_options_as_simplified_does(puma):
    model, exact = puma
    for name, bad in (
        ("drop_friction", "yes"),
        ("drop_bodies_below", -1.0),
        ("drop_inertia_below", "x"),
    ):
        with pytest.raises(ValueError, match=name):
            simplify(exact, **{name: bad})
        with pytest.raises(ValueError, match=name):
            robodyn.simplified(model, **{name: bad})
