"""The shared scalar validators (robodyn._validate) and their use by the public functions.

Every scalar option refuses bools, strings, NaN, ±inf and non-numbers with a ValueError
naming the argument and the value it got (issue 12, "one thing for one job").
"""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn._validate import finite_float, positive_float, positive_int
from robodyn.models import load
from robodyn.motion import cartesian
from robodyn.motion.trajectory import sinusoid
from robodyn.simulation.integration import simulate

BAD_NUMBERS = [True, False, np.bool_(True), "1.0", b"1", None, object(), [1.0], np.nan, np.inf]


@pytest.mark.parametrize("value", BAD_NUMBERS)
def test_every_validator_refuses_non_numbers_naming_the_argument(value):
    for check in (finite_float, positive_float, positive_int):
        with pytest.raises(ValueError, match=r"^my_arg must be .*, got "):
            check(value, "my_arg")


def test_accepted_values_and_bounds():
    assert finite_float(np.float32(-2.5), "x") == -2.5 and type(finite_float(3, "x")) is float
    assert positive_float(0.0, "x", allow_zero=True) == 0.0
    assert positive_float(2, "x", maximum=2) == 2.0
    assert positive_int(np.int64(4), "k") == 4 and positive_int(3.0, "k") == 3
    assert positive_int(0, "k", minimum=0) == 0
    for call, match in (
        (lambda: positive_float(0.0, "x"), "x must be a positive finite number, got 0.0"),
        (lambda: positive_float(-1e-300, "x", allow_zero=True), r"x must be a finite number >= 0"),
        (lambda: positive_float(3.0, "x", maximum=2), r"x must be a finite number in \(0, 2\]"),
        (lambda: positive_int(2.5, "k"), r"k must be an integer >= 1, got 2.5"),
        (lambda: positive_int(0, "k"), r"k must be an integer >= 1, got 0"),
        (lambda: positive_int(11, "k", maximum=10), r"k must be an integer >= 1 and <= 10"),
    ):
        with pytest.raises(ValueError, match=match):
            call()


# At 641f096 each of these was accepted (a bool taken as 1.0 or 1) or escaped as a
# TypeError; now each is a ValueError naming the option.
@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: simulate(load("one_dof_arm"), None, 0.01, [0.1], dt=True), "dt"),
        (lambda: simulate(load("one_dof_arm"), None, True, [0.1]), "t_final"),
        (lambda: simulate(load("one_dof_arm"), None, "0.01", [0.1]), "t_final"),
        (lambda: robodyn.inverse_kinematics(load("puma560"), np.eye(4), tol=True), "tol"),
        (lambda: sinusoid(1.0, 0.5, duration=True, rate=100.0), "duration"),
        (lambda: sinusoid(1.0, 0.5, duration=1.0, rate="100"), "rate"),
        (lambda: cartesian.ellipse(load("puma560"), period=np.inf), "period"),
    ],
)
def test_public_functions_use_the_shared_validators(call, name):
    with pytest.raises(ValueError, match=rf"^{name} must be "):
        call()
