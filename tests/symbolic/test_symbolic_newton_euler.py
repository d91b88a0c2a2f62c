"""The customized Newton-Euler model: exactly the Lagrange model, numerically the RNEA,
structurally customized (no trivial assignments, cost linear in n), and the PUMA 560
operation count beside the published figures.

Published figures for 6-joint inverse dynamics (J. M. Hollerbach, "A recursive
Lagrangian formulation of manipulator dynamics and a comparative study of dynamics
formulation complexity", IEEE Trans. SMC 10(11), 1980, doi:10.1109/TSMC.1980.4308393,
as tabulated in P. Corke, "Robotics, Vision and Control", and in the Robotics Toolbox
manual): general recursive Newton-Euler 852 multiplications / 738 additions; Kane's
method for a specific arm 646 / 394; the simplified symbolic RNE of the ARM package
(Murray & Neuman) 224 / 174.
"""

from __future__ import annotations

import time

import numpy as np
import pytest
import sympy as sp
from symbolic_chains import random_states, rational_chain

import robodyn
from random_models import random_model
from robodyn.symbolic import equivalent, generate, lagrange, newton_euler
from robodyn.symbolic._program import is_trivial

PUBLISHED = {
    "general recursive Newton-Euler": (852, 738),
    "Kane, specific arm": (646, 394),
    "ARM simplified symbolic RNE": (224, 174),
}


def _assert_exactly_equal(a, b):
    check = equivalent(a, b)
    assert check.method == "symbolic", check.message
    assert check.equal, check.residual


@pytest.mark.parametrize("name", ["cartesian_2link", "planar_2r", "planar_3r", "scara"])
@pytest.mark.parametrize("parameters", ["symbolic", "numeric"])
def test_newton_euler_equals_lagrange_exactly_on_the_lecture_robots(name, parameters):
    model = robodyn.models.load(name)
    _assert_exactly_equal(
        lagrange(model, parameters=parameters), newton_euler(model, parameters=parameters)
    )


@pytest.mark.parametrize("seed", range(4))
def test_newton_euler_equals_lagrange_exactly_on_random_chains(seed):
    rng = np.random.default_rng(seed)
    model = rational_chain(rng, 3 + seed % 2, prismatic=0.4, actuators=seed % 2 == 1)
    _assert_exactly_equal(lagrange(model), newton_euler(model))


def test_random_chains_mix_revolute_and_prismatic_joints():
    kinds = [set(rational_chain(np.random.default_rng(s), 3 + s % 2).kind) for s in range(4)]
    assert set().union(*kinds) == {0, 1}
    assert any(k == {0, 1} for k in kinds)


def test_newton_euler_equals_lagrange_exactly_on_the_puma_and_with_symbolic_actuators():
    puma = robodyn.models.load("puma560")
    _assert_exactly_equal(lagrange(puma), newton_euler(puma))  # friction, armature on
    chain = rational_chain(np.random.default_rng(7), 3, actuators=True)
    _assert_exactly_equal(
        lagrange(chain, parameters=["actuators", "mass"]),
        newton_euler(chain, parameters=["actuators", "mass"]),
    )


def test_regrouping_changes_no_torque():
    puma = robodyn.models.load("puma560")
    plain = newton_euler(puma, actuators=False, regroup=False)
    grouped = newton_euler(puma, actuators=False, regroup=True)
    _assert_exactly_equal(plain, grouped)
    assert grouped.op_count()["mul"] < plain.op_count()["mul"]
    for form in ("origin", "com"):
        _assert_exactly_equal(plain, newton_euler(puma, actuators=False, wrench_form=form))


@pytest.mark.parametrize("tree", [False, True])
def test_program_matches_the_numeric_rnea_on_random_models(tree, rng):
    for n in (3, 5):
        model = random_model(rng, n, tree=tree, prismatic=0.3)
        f = generate(newton_euler(model), "python").compile()
        q, qd, qdd = random_states(rng, model, 20)
        np.testing.assert_allclose(
            f(q, qd, qdd), robodyn.inverse_dynamics(model, q, qd, qdd), rtol=1e-12, atol=1e-12
        )


def test_every_intermediate_is_named_and_non_trivial():
    r = newton_euler(robodyn.models.load("puma560"), actuators=False)
    names = [s.name for s, _ in r.assignments]
    assert len(set(names)) == len(names)
    assert {"w3z", "wd3x", "U2_11", "F3x", "n2x"} <= set(names)
    for s, e in r.assignments:
        assert not is_trivial(e), (s, e)  # never a name for 0, ±1, a number or a symbol
    # sin and cos once per joint; joint 1 turns about gravity, so no torque depends on
    # q1 and its sin and cos are gone with the products they would have entered.
    trig = [e for _, e in r.assignments if e.func in (sp.sin, sp.cos)]
    assert sorted(map(str, trig)) == sorted(
        f"{f}(q{j})" for j in range(2, 7) for f in ("sin", "cos")
    )
    assert not any(e.atoms(sp.sin, sp.cos) for _, e in r.assignments if e not in trig)


def test_cost_grows_linearly_with_the_number_of_joints():
    counts = {}
    for n in (6, 12, 24):
        model = random_model(np.random.default_rng(3), n, prismatic=0.3)
        counts[n] = generate(newton_euler(model, actuators=False)).op_count
    for key in ("mul", "add"):
        first = (counts[12][key] - counts[6][key]) / 6
        second = (counts[24][key] - counts[12][key]) / 12
        assert abs(second - first) < 0.2 * first, (key, counts)  # constant cost per joint


def test_puma560_op_count_beats_the_published_figures(capsys):
    """newton_euler + generate on the PUMA 560 (numeric, no friction); time printed, not tested."""
    puma = robodyn.models.load("puma560")
    start = time.process_time()
    code = generate(newton_euler(puma, parameters="numeric", actuators=False), "c")
    elapsed = time.process_time() - start  # reported below; a test never fails on timing
    ops = code.op_count
    with capsys.disabled():
        print(f"\nPUMA 560 inverse dynamics, operation counts (derive + generate {elapsed:.2f} s)")
        for label, (mul, add) in PUBLISHED.items():
            print(f"  {label:<34} {mul:5d} mul {add:5d} add")
        print(
            f"  {'robodyn customized Newton-Euler':<34} {ops['mul']:5d} mul {ops['add']:5d} add"
            f" {ops['func']:3d} func"
        )
    arm_mul, arm_add = PUBLISHED["ARM simplified symbolic RNE"]
    assert ops["mul"] < arm_mul and ops["add"] < arm_add
    assert ops["func"] == 10  # sin and cos of joints 2..6: joint 1 turns about gravity


@pytest.mark.parametrize("name", ["planar_2r", "scara"])
def test_general_symbolic_models_agree_exactly(name):
    """keep_zeros=True: every inertial, geometric, gravity and actuator parameter a symbol."""
    model = robodyn.models.load(name)
    lag = lagrange(model, parameters="symbolic", keep_zeros=True)
    assert len(lag.view.parameters) >= 39
    _assert_exactly_equal(lag, newton_euler(model, parameters="symbolic", keep_zeros=True))
