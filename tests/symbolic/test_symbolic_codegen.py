"""Generated code (Python, Numba, C) against the numeric inverse dynamics, its batching
and validation, the printed code against its operation count, and robodyn.compile_dynamics.

The C target is compiled with the system compiler when one is found (skipped with the
reason otherwise). Under NUMBA_DISABLE_JIT=1 the Numba target runs as plain Python.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
import sympy as sp
from symbolic_chains import random_states

import robodyn
from conftest import JIT_DISABLED
from robodyn.symbolic import (
    compile_dynamics,
    find_c_compiler,
    generate,
    lagrange,
    newton_euler,
    symbolic_model,
)
from robodyn.symbolic._program import total_ops

TARGETS = [
    "python",
    "numba",
    pytest.param(
        "c",
        marks=pytest.mark.skipif(
            find_c_compiler() is None, reason="no C compiler found ($CC, cc, gcc, clang)"
        ),
    ),
]


@pytest.fixture(scope="module", params=["puma560", "panda"])
def robot(request):
    """(model, {actuators: NewtonEulerResult}): Newton-Euler, the fast path for 7 joints."""
    model = robodyn.models.load(request.param)
    return model, {a: newton_euler(model, actuators=a) for a in (True, False)}


@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize("actuators", [True, False])
def test_generated_code_equals_inverse_dynamics(robot, target, actuators):
    model, results = robot
    f = generate(results[actuators], target).compile()
    rng = np.random.default_rng(100)
    q, qd, qdd = random_states(rng, model, 100)
    want = robodyn.inverse_dynamics(model, q, qd, qdd, actuators=actuators)
    np.testing.assert_allclose(f(q, qd, qdd), want, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(f(q[3], qd[3], qdd[3]), want[3], rtol=1e-12, atol=1e-12)
    shaped = f(q.reshape(4, 25, -1), qd.reshape(4, 25, -1), qdd.reshape(4, 25, -1))
    assert shaped.shape == (4, 25, model.n)
    np.testing.assert_array_equal(shaped.reshape(100, -1), f(q, qd, qdd))


@pytest.mark.parametrize("target", TARGETS)
def test_lagrange_code_computes_tau_b_and_g(target):
    model = robodyn.models.load("scara")
    code = generate(lagrange(model), target)
    assert code.functions == ("tau", "B", "G")
    rng = np.random.default_rng(5)
    q, qd, qdd = random_states(rng, model, 50)
    np.testing.assert_allclose(
        code.compile()(q, qd, qdd), robodyn.inverse_dynamics(model, q, qd, qdd), atol=1e-12
    )
    np.testing.assert_allclose(code.compile("B")(q), robodyn.mass_matrix(model, q), atol=1e-12)
    np.testing.assert_allclose(code.compile("G")(q), robodyn.gravity_torque(model, q), atol=1e-12)
    assert code.compile("B")(q[0]).shape == (4, 4)


def test_symbolic_parameters_become_named_constants():
    model = robodyn.models.load("planar_2r")
    result = lagrange(model, parameters="symbolic")
    code = generate(result)
    assert re.search(r"^m2 = 1\.5$", code.source, re.M)
    assert code.parameters["g"] == 9.81
    rng = np.random.default_rng(2)
    q, qd, qdd = random_states(rng, model, 10)
    np.testing.assert_allclose(
        code.compile()(q, qd, qdd), robodyn.inverse_dynamics(model, q, qd, qdd), atol=1e-12
    )
    heavier = generate(result, values={"m2": 3.0}).compile()
    want = robodyn.inverse_dynamics(
        robodyn.models.load("planar_2r", m2=3.0, I2=1.5 * 0.4**2 / 12), q, qd, qdd
    )
    np.testing.assert_allclose(heavier(q, qd, qdd), want, atol=1e-12)


def test_generated_functions_validate_their_input():
    model = robodyn.models.load("planar_3r")
    f = generate(newton_euler(model)).compile()
    with pytest.raises(ValueError, match=r"qd must have shape \(3,\)"):
        f(np.zeros(3), np.zeros(2), np.zeros(3))
    with pytest.raises(ValueError, match="non-finite"):
        f(np.array([0.0, np.nan, 0.0]), np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match="function must be one of"):
        generate(newton_euler(model)).compile("B")
    with pytest.raises(ValueError, match="target must be one of"):
        generate(newton_euler(model), "fortran")


def test_op_count_rule():
    a, b, c, x = sp.symbols("a b c x", real=True)

    def ops(e, mul=0, add=0, func=0):
        return total_ops([e]) == {"mul": mul, "add": add, "func": func}

    assert ops(a * b * c, mul=2)
    assert ops(a - b, add=1)
    assert ops(x**2, mul=1)
    assert ops(sp.sin(x) + sp.cos(x), add=1, func=2)
    assert ops(a / b, mul=1)  # a division counts as a multiplication
    assert ops(2 * a * b, mul=2)
    assert ops(-a * b, mul=1)  # negation is free
    assert ops(1 / x**2, mul=2)


@pytest.mark.parametrize("target", ["python", "numba", "c"])
def test_printed_code_has_exactly_the_counted_operations(target):
    """Count '*', '/', binary '+'/'-' and calls in the printed lines: the op count."""
    code = generate(newton_euler(robodyn.models.load("puma560")), target)
    body = [
        line.split("=", 1)[1]
        for line in code.source.splitlines()
        if re.match(r"\s+(const double )?\w+(\[.*\])? = ", line)
        and "q[" not in line
        and "qd[" not in line
        and "qdd[" not in line
        and "np.empty" not in line
    ]
    text = "\n".join(body)
    muls = text.count("*") + text.count("/")
    adds = text.count(" + ") + text.count(" - ")
    funcs = len(re.findall(r"\b(sin|cos|sign|rd_sign)\(", text))
    assert {"mul": muls, "add": adds, "func": funcs} == code.op_count


def test_compile_dynamics_is_inverse_dynamics_compiled():
    model = robodyn.models.load("puma560")
    rng = np.random.default_rng(9)
    for actuators in (True, False):
        f = compile_dynamics(model, actuators=actuators)
        assert f.code.target == "numba"
        count = 300 if not JIT_DISABLED else 20  # >= 256 takes the parallel loop
        q, qd, qdd = random_states(rng, model, count)
        want = robodyn.inverse_dynamics(model, q, qd, qdd, actuators=actuators)
        np.testing.assert_allclose(f(q, qd, qdd), want, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(f(q[:5], qd[:5], qdd[:5]), want[:5], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(f(q[0], qd[0], qdd[0]), want[0], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(
            f(list(q[1]), tuple(qd[1]), qdd[1]), want[1], rtol=1e-12, atol=1e-12
        )
        assert f(
            q[:4].reshape(2, 2, 6), qd[:4].reshape(2, 2, 6), qdd[:4].reshape(2, 2, 6)
        ).shape == (
            2,
            2,
            6,
        )
    with pytest.raises(ValueError, match=r"q must have shape \(6,\)"):
        f(np.zeros(5), np.zeros(6), np.zeros(6))
    with pytest.raises(ValueError, match="non-finite"):
        f(np.full(6, np.inf), np.zeros(6), np.zeros(6))
    assert "mul" in repr(f)


def test_symbolic_view_rejects_what_it_cannot_represent():
    with pytest.raises(ValueError, match="must be a robodyn.Model"):
        symbolic_model("puma560")
