"""Hostile arguments for the public functions (Hypothesis).

For each function one argument at a time is replaced by a hostile value (wrong shape,
NaN, inf, 1e300, complex, bool, str, None, masked or object arrays, negative counts,
bad frames) while the others stay valid. The contract (docs/errors.md): a result
whose numbers are finite, or ``ModelError`` / ``ValueError`` whose message names the
argument. Values that NumPy would otherwise coerce silently (a set mask, a non-zero
imaginary part, ``frame=True``), non-finite numbers and wrong shapes must be refused.
Bounded: a few dozen examples per function, the file runs in about 30 s.
"""

from __future__ import annotations

import re
import warnings

import hypothesis.strategies as st
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

import robodyn
from robodyn import trajectory as T

MODEL = robodyn.models.load("puma560")
N = MODEL.n
SETTINGS = settings(
    max_examples=12,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


def good():
    """Valid arguments every case starts from."""
    q = np.linspace(0.1, 0.6, N)
    return {
        "q": q,
        "qd": 0.5 * q,
        "qdd": -q,
        "tau": np.full(N, 2.0),
        "wrench": np.array([1.0, 0, 0, 0, 0, 0.5]),
        "frame": "tool",
        "target_pose": robodyn.frame_pose(MODEL, q, "tool"),
        "t_final": 0.01,
        "q0": q,
        "amplitude": np.full(N, 0.2),
        "offset": np.full(N, 0.1),
        "frequency": 0.5,
        "duration": 1.0,
        "rate": 50.0,
        "start": np.zeros(N),
        "goal": q,
        "max_velocity": np.full(N, 1.0),
        "max_acceleration": np.full(N, 2.0),
        "payload": 1.0,
    }


class _Zero:
    """A controller that applies no torque."""

    def torque(self, t, q, qd):
        """Zero torque (n,)."""
        return np.zeros(N)


def _sinusoid(a):
    """sinusoid with an (n,) offset, so that an amplitude of another length is wrong."""
    return T.sinusoid(a["amplitude"], a["frequency"], a["duration"], a["rate"], offset=a["offset"])


def _report(a):
    traj = _sinusoid(a)
    return robodyn.torque_report(MODEL, traj, payload=a["payload"])


# name -> (call taking the argument dict, the arguments to poison, the result's arrays)
CASES = {
    "inverse_dynamics": (
        lambda a: robodyn.inverse_dynamics(MODEL, a["q"], a["qd"], a["qdd"]),
        ("q", "qd", "qdd"),
    ),
    "forward_dynamics": (
        lambda a: robodyn.forward_dynamics(MODEL, a["q"], a["qd"], a["tau"]),
        ("q", "qd", "tau"),
    ),
    "mass_matrix": (lambda a: robodyn.mass_matrix(MODEL, a["q"]), ("q",)),
    "coriolis_matrix": (lambda a: robodyn.coriolis_matrix(MODEL, a["q"], a["qd"]), ("q", "qd")),
    "gravity_torque": (lambda a: robodyn.gravity_torque(MODEL, a["q"]), ("q",)),
    "jacobian": (lambda a: robodyn.jacobian(MODEL, a["q"], a["frame"]), ("q", "frame")),
    "frame_pose": (lambda a: robodyn.frame_pose(MODEL, a["q"], a["frame"]), ("q", "frame")),
    "joint_reactions": (
        lambda a: robodyn.joint_reactions(MODEL, a["q"], a["qd"], a["qdd"]),
        ("q", "qd", "qdd"),
    ),
    "static_torques": (
        lambda a: robodyn.static_torques(MODEL, a["q"], a["wrench"], a["frame"]),
        ("q", "wrench", "frame"),
    ),
    "inverse_kinematics": (
        lambda a: (
            robodyn.inverse_kinematics(
                MODEL, a["target_pose"], a["frame"], a["q0"], restarts=2, max_iterations=20
            ).q
        ),
        ("target_pose", "frame", "q0"),
    ),
    "simulate": (
        lambda a: robodyn.simulate(MODEL, _Zero(), a["t_final"], a["q0"]).q,
        ("t_final", "q0"),
    ),
    "torque_report": (lambda a: _report(a).tau, ("payload",)),
    "sinusoid": (
        lambda a: _sinusoid(a).q,
        ("amplitude", "frequency", "duration", "rate", "offset"),
    ),
    "minimum_jerk": (
        lambda a: T.minimum_jerk(a["start"], a["goal"], a["duration"], a["rate"]).q,
        ("start", "goal", "duration", "rate"),
    ),
    "trapezoidal": (
        lambda a: (
            T.trapezoidal(
                a["start"], a["goal"], a["max_velocity"], a["max_acceleration"], a["rate"]
            ).q
        ),
        ("start", "goal", "max_velocity", "max_acceleration", "rate"),
    ),
}

SCALARS = {"t_final", "frequency", "duration", "rate", "payload"}
FRAMES = {"frame"}
OPTIONAL = {"q0"}  # None is the documented default
# Trajectory generators take a number (the same for every joint) or an (n,) array.
BROADCAST = {"amplitude", "offset", "start", "goal", "max_velocity", "max_acceleration"}


def _poisoned(base: np.ndarray, draw) -> tuple[object, bool]:
    """A hostile variant of the array ``base``, and whether it must be refused."""
    i = draw(st.integers(0, base.size - 1))
    kind = draw(
        st.sampled_from(
            [
                "nan",
                "inf",
                "big",
                "huge",
                "complex",
                "complex0",
                "masked",
                "object",
                "bool",
                "str",
                "none",
                "longer",
                "shorter",
                "ragged",
                "scalar",
                "deep",
            ]
        )
    )
    flat = base.astype(float).ravel().copy()
    if kind in ("nan", "inf", "big", "huge"):
        flat[i] = {"nan": np.nan, "inf": -np.inf, "big": 1e300, "huge": -1.7e308}[kind]
        return flat.reshape(base.shape), kind in ("nan", "inf")
    if kind == "complex":
        c = flat.astype(complex)
        c[i] += 1j
        return c.reshape(base.shape), True
    if kind == "complex0":  # zero imaginary part: accepting it is fine, refusing too
        return flat.astype(complex).reshape(base.shape), False
    if kind == "masked":
        mask = np.zeros(flat.size, bool)
        mask[i] = True
        return np.ma.masked_array(flat, mask=mask).reshape(base.shape), True
    if kind == "object":
        o = flat.astype(object)
        o[i] = None
        return o.reshape(base.shape), True
    return {
        "bool": (np.ones(base.shape, bool), False),
        "str": ("abc", True),
        "none": (None, True),
        "longer": (np.zeros(base.size + 1), True),
        "shorter": (np.zeros(max(base.size - 1, 0)), True),
        "ragged": ([[1.0, 2.0], [3.0]], True),
        "scalar": (np.float64(0.3), base.ndim > 0),
        "deep": (np.zeros((2, 2, 2, 7)), True),
    }[kind]


def _hostile_scalar(draw) -> tuple[object, bool]:
    """A hostile count or duration, and whether it must be refused."""
    return draw(
        st.sampled_from(
            [
                (-1.0, True),
                (0.0, False),
                (np.nan, True),
                (np.inf, False),
                (1e300, False),
                (-1e300, True),
                ("x", True),
                (None, False),
                (True, False),
                (1 + 2j, True),
                (np.array([1.0, 2.0]), True),
                (5e-324, False),
            ]
        )
    )


def _hostile_frame(draw) -> tuple[object, bool]:
    """A bad frame argument, and whether it must be refused."""
    return draw(
        st.sampled_from(
            [
                (True, True),
                (False, True),
                (1.5, True),
                (-1, False),
                (10**6, True),
                ("nope", True),
                (b"tool", True),
                (np.int64(99), True),
                (["tool"], True),
                (np.nan, True),
                ("", True),
            ]
        )
    )


@st.composite
def hostile_value(draw, arg: str):
    """(hostile value, must it be refused) for the argument ``arg``."""
    if arg in FRAMES:
        return _hostile_frame(draw)
    if arg in SCALARS:
        return _hostile_scalar(draw)
    value, refuse = _poisoned(np.asarray(good()[arg]), draw)
    if value is None and arg in OPTIONAL:
        refuse = False
    # Only the "scalar" kind is a number; np.ndim() would raise on the ragged list.
    if arg in BROADCAST and isinstance(value, np.floating):
        refuse = False
    return value, refuse


def names(msg: str, arg: str) -> bool:
    """True when ``msg`` names ``arg`` as a word (``q`` is not named by ``qd``)."""
    return re.search(rf"(?<![A-Za-z0-9_]){re.escape(arg)}(?![A-Za-z0-9_])", msg) is not None


def _finite(value) -> bool:
    arr = np.asarray(value)
    return arr.dtype.kind not in "fc" or bool(np.all(np.isfinite(arr)))


def check(case: str, arg: str, value, must_refuse: bool) -> None:
    """Call ``case`` with ``arg=value``: finite result or an error naming ``arg``."""
    fn = CASES[case][0]
    args = good()
    args[arg] = value
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            result = fn(args)
    except ValueError as exc:  # robodyn.ModelError is a ValueError
        msg = str(exc)
        assert names(msg, arg), f"{case}({arg}={value!r}): message does not name {arg!r}: {msg}"
        return
    except Exception as exc:
        pytest.fail(f"{case}({arg}={value!r}) raised {type(exc).__name__}: {exc}")
    assert not must_refuse, f"{case}({arg}={value!r}) was accepted, should be refused"
    assert _finite(result), f"{case}({arg}={value!r}) returned non-finite numbers"


# Findings A1-A5 (static_torques wrench, inverse_kinematics target_pose, simulate,
# torque_report payload, the trajectory generators) were xfails here until fixed on
# 2026-12-15; every case is now strict.
def _params():
    for case, (_, args, *_rest) in CASES.items():
        for arg in args:
            yield pytest.param(case, arg, id=f"{case}-{arg}")


@pytest.mark.parametrize(("case", "arg"), list(_params()))
@SETTINGS
@given(data=st.data())
def test_hostile_argument(case, arg, data):
    """Finite result, or ModelError / ValueError naming the poisoned argument."""
    value, must_refuse = data.draw(hostile_value(arg), label="value")
    check(case, arg, value, must_refuse)


def test_check_can_fail():
    """The checker refuses an error that names another argument and a silent coercion."""
    with pytest.raises(AssertionError, match="does not name"):
        CASES["_names_other"] = (lambda a: robodyn.mass_matrix(MODEL, a["q"][:2]), ("qd",))
        try:
            check("_names_other", "qd", None, False)
        finally:
            del CASES["_names_other"]
    assert names("q must have shape (6,)", "q") and not names("qd must be finite", "q")
    with pytest.raises(AssertionError, match="should be refused"):
        check("mass_matrix", "q", good()["q"], True)


# Fields of a DH row / ModelBuilder.add_joint, with the default the row starts from.
FIELDS = {
    "a": 0.3,
    "alpha": 0.5,
    "d": 0.1,
    "offset": 0.2,
    "mass": 1.5,
    "com": [0.1, 0.0, 0.0],
    "inertia": np.diag([0.01, 0.02, 0.02]).tolist(),
    "q_min": -2.0,
    "q_max": 2.0,
    "velocity_limit": 3.0,
    "effort_limit": 40.0,
}
BUILDER_FIELDS = (
    "mass",
    "com",
    "inertia",
    "q_min",
    "q_max",
    "velocity_limit",
    "effort_limit",
    "axis",
    "placement",
)
NONNEGATIVE = {"mass", "velocity_limit", "effort_limit"}


@st.composite
def hostile_field(draw, names):
    """(field, hostile value, must it be refused) for a row or joint field."""
    name = draw(st.sampled_from(names))
    if name == "axis":
        base = np.array([0.0, 0.0, 1.0])
    elif name == "placement":
        base = np.eye(4)
    else:
        base = np.asarray(FIELDS[name], dtype=float)
    if base.ndim == 0:
        value, refuse = _hostile_scalar(draw)
        if isinstance(value, float) and value < 0:  # lengths, angles, limits may be < 0
            refuse = name in NONNEGATIVE
        if name in ("q_min", "q_max") and value is None:
            refuse = True
        if name in ("a", "d", "offset", "alpha", "mass") and isinstance(value, float):
            refuse = refuse or bool(np.isinf(value))
        return name, value, refuse
    value, refuse = _poisoned(base, draw)
    if name in ("inertia", "placement") and value is None:
        refuse = False  # None is the documented default (a point mass, the identity)
    return name, value, refuse


def _check_model(where: str, field: str, value, refuse: bool, build) -> None:
    """Build with ``field=value``: a model with finite dynamics or an error naming it."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model = build()
    except ValueError as exc:
        assert names(str(exc), field), (
            f"{where}({field}={value!r}): message lacks {field!r}: {exc}"
        )
        return
    except Exception as exc:
        pytest.fail(f"{where}({field}={value!r}) raised {type(exc).__name__}: {exc}")
    assert not refuse, f"{where}({field}={value!r}) was accepted, should be refused"
    q = np.full(model.n, 0.3)
    try:
        tau = robodyn.inverse_dynamics(model, q, q, q)
    except ValueError:
        return
    assert _finite(tau), f"{where}({field}={value!r}): inverse dynamics not finite"


# Findings B1-B4 (from_dh rows, ModelBuilder.add_joint fields) were xfails here until
# fixed on 2026-12-15.
def _field_params(names_):
    for name in names_:
        yield pytest.param(name, id=name)


@pytest.mark.parametrize("field", list(_field_params(FIELDS)))
@SETTINGS
@given(data=st.data())
def test_from_dh_hostile_field(field, data):
    """from_dh: a hostile row field gives an error naming the field (or a sound model)."""
    field, value, refuse = data.draw(hostile_field((field,)), label="field")
    row = dict(FIELDS, **{field: value})
    rows = [dict(FIELDS), row]
    _check_model("from_dh", field, value, refuse, lambda: robodyn.from_dh(rows))


@pytest.mark.parametrize("field", list(_field_params(BUILDER_FIELDS)))
@SETTINGS
@given(data=st.data())
def test_model_builder_hostile_field(field, data):
    """ModelBuilder.add_joint: a hostile field gives an error naming it (or a sound model)."""
    field, value, refuse = data.draw(hostile_field((field,)), label="field")

    def build():
        b = robodyn.ModelBuilder("fuzz")
        kw = {k: FIELDS[k] for k in BUILDER_FIELDS if k in FIELDS}
        kw[field] = value
        b.add_joint("j1", **kw)
        return b.build()

    _check_model("ModelBuilder.add_joint", field, value, refuse, build)
