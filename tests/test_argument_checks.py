"""Issue 11 items 2 and 7 for the arguments that are not states (fuzz findings A1-A5).

Every case is a hostile argument that the fuzz run of tests/fuzz/test_arguments.py
found accepted silently or refused with an error that names nothing: it must now be a
``ValueError`` (or ``ModelError``, a ``ValueError``) whose message names the argument.
The bounds quoted are docs/conventions.md, "Accepted ranges" (states and other
arrays within ±1e30, at most 1e7 trajectory samples, |mimic multiplier| <= 1e6).
"""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn import Actuator, ModelBuilder
from robodyn import trajectory as T
from robodyn.motion import cartesian
from robodyn.payload import with_payload
from robodyn.simulation.control import ModelDynamics
from robodyn.spatial import translation

PUMA = robodyn.models.load("puma560")
N = PUMA.n
Q = np.linspace(0.1, 0.6, N)


def _complex(values, i=0):
    c = np.asarray(values, dtype=complex).copy()
    c.flat[i] += 1j
    return c


def _masked(values, i=0):
    mask = np.zeros(np.size(values), bool)
    mask[i] = True
    return np.ma.masked_array(np.ravel(values), mask=mask).reshape(np.shape(values))


def _refused(call, *words):
    """``call()`` raises ValueError whose message contains every one of ``words``."""
    with pytest.raises(ValueError) as info:
        call()
    for w in words:
        assert w in str(info.value), f"{w!r} not in: {info.value}"
    return str(info.value)


# --------------------------------------------------------------------------- A1 statics

WRENCH = np.array([1.0, 0, 0, 0, 0, 0.5])


@pytest.mark.parametrize(
    "wrench",
    [_complex(WRENCH), _masked(WRENCH), "abc", [[1.0, 2.0], [3.0]], np.full(6, 1e31)],
    ids=["complex", "masked", "str", "ragged", "1e31"],
)
def test_static_torques_refuses_a_bad_wrench_by_name(wrench):
    _refused(lambda: robodyn.static_torques(PUMA, Q, wrench, "tool"), "wrench")


# --------------------------------------------------------------------------- f_ext


@pytest.mark.parametrize(
    "f_ext",
    [np.full((N, 6), 1e300), _complex(np.zeros((N, 6))), _masked(np.zeros((N, 6))), "abc"],
    ids=["1e300", "complex", "masked", "str"],
)
def test_inverse_dynamics_refuses_a_bad_f_ext_array(f_ext):
    # Before: 1e300 overflowed the recursion to inf, complex lost its imaginary part.
    _refused(lambda: robodyn.inverse_dynamics(PUMA, Q, Q, Q, f_ext=f_ext), "f_ext")


@pytest.mark.parametrize("wrench", [np.full(6, 1e300), _complex(WRENCH), _masked(WRENCH)], ids=str)
def test_f_ext_mapping_names_the_frame(wrench):
    _refused(
        lambda: robodyn.inverse_dynamics(PUMA, Q, Q, Q, f_ext={"tool": wrench}), "f_ext['tool']"
    )


def test_f_ext_at_the_bound_still_runs():
    tau = robodyn.inverse_dynamics(PUMA, Q, Q, Q, f_ext={"tool": np.full(6, 1e30)})
    assert np.isfinite(tau).all()


# --------------------------------------------------------------------------- A2 kinematics

POSE = robodyn.frame_pose(PUMA, Q, "tool")


@pytest.mark.parametrize("pose", [_complex(POSE, 3), _masked(POSE, 3)], ids=["complex", "masked"])
def test_inverse_kinematics_refuses_complex_and_masked_targets(pose):
    _refused(
        lambda: robodyn.inverse_kinematics(PUMA, pose, "tool", restarts=1, max_iterations=5),
        "target_pose",
    )


ARM = robodyn.models.load("planar_2r")


@pytest.mark.parametrize(
    "target", [_complex([0.5, 0.2]), _masked([0.5, 0.2])], ids=["complex", "masked"]
)
def test_analytic_ik_refuses_complex_and_masked_targets(target):
    _refused(lambda: robodyn.analytic_ik(ARM, target), "target_pose")


@pytest.mark.parametrize(
    "twist", [_complex(np.ones(6)), _masked(np.ones(6)), "abc"], ids=["complex", "masked", "str"]
)
def test_joint_velocities_refuses_a_bad_twist(twist):
    from robodyn.kinematics.differential import joint_velocities

    _refused(lambda: joint_velocities(PUMA, Q, twist, "tool"), "twist")


# --------------------------------------------------------------------------- A3 simulate


def test_simulate_refuses_a_t_final_with_no_step():
    # Before: AttributeError: 'list' object has no attribute 'shape' (one sample at
    # t_final, so solve_ivp got an empty span).
    _refused(lambda: robodyn.simulate(PUMA, None, 5e-324, Q), "t_final", "1e-9 dt")
    _refused(lambda: robodyn.simulate(PUMA, None, 5e-324, Q, method="rk4"), "t_final")


def test_simulate_refuses_too_many_steps_without_overflow():
    # t_final / dt = inf: before, math.ceil(inf) raised OverflowError.
    _refused(lambda: robodyn.simulate(PUMA, None, 1e300, Q, dt=1e-300), "t_final", "dt")


@pytest.mark.parametrize("name", ["q0", "qd0"])
@pytest.mark.parametrize(
    "make",
    [
        lambda: np.r_[1e300, Q[1:]],
        lambda: np.r_[-1.7e308, Q[1:]],
        lambda: _complex(Q),
        lambda: _masked(Q),
    ],
    ids=["1e300", "-1.7e308", "complex", "masked"],
)
def test_simulate_refuses_a_bad_initial_state_up_front(name, make):
    # Before: 1e300 ran and failed as "the DOP853 integration diverged" (RuntimeError);
    # complex and masked were coerced.
    value = make()
    args = {"q0": Q, "qd0": None, name: value}
    _refused(lambda: robodyn.simulate(PUMA, None, 0.01, args["q0"], args["qd0"]), name)


@pytest.mark.parametrize(
    "f_ext", [_complex(np.zeros((N, 6))), _masked(np.zeros((N, 6))), np.full((N, 6), 1e300)]
)
def test_simulate_refuses_a_bad_constant_f_ext(f_ext):
    # Before: complex was coerced (ComplexWarning), 1e300 ran into the integration.
    _refused(lambda: robodyn.simulate(PUMA, None, 0.01, Q, f_ext=f_ext), "f_ext")


def _coulomb_hand():
    """A 2-joint arm whose second joint moves no mass; both joints have Coulomb friction."""
    b = ModelBuilder("hand")
    act = Actuator(coulomb_pos=0.5)
    b.add_joint(
        "arm", axis=(0, 1, 0), mass=1.0, com=(0.5, 0, 0), inertia=np.eye(3) * 0.01, actuator=act
    )
    b.add_joint("finger", parent="arm", placement=translation(x=1.0), actuator=act)
    return b.build()


@pytest.mark.parametrize("method", ["rk4", "semi_implicit_euler"])
def test_simulate_massless_joint_with_coulomb_names_it(method):
    # Before: the fixed-step v_eps choice inverted B(q0): LinAlgError: Singular matrix.
    model = _coulomb_hand()
    msg = _refused(
        lambda: robodyn.simulate(model, None, 0.01, np.zeros(2), method=method),
        "B(q) is singular",
        "'finger'",
    )
    assert "Model.massless_joints" in msg
    assert model.massless_joints == ("finger",)


@pytest.mark.parametrize("method", ["rk4", "DOP853"])
def test_simulate_singular_provider_is_a_value_error(method):
    # A dynamics provider whose B(q) is singular: np.linalg.solve's LinAlgError before.
    provider = ModelDynamics(_coulomb_hand())
    _refused(
        lambda: robodyn.simulate(provider, None, 0.01, np.zeros(2), method=method),
        "singular",
        "'finger'",
    )


# --------------------------------------------------------------------------- A4 trajectories

AMP = np.full(N, 0.2)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: T.sinusoid(_complex(AMP), 0.5, 1.0, 50.0), "amplitude"),
        (lambda: T.sinusoid(_masked(AMP), 0.5, 1.0, 50.0), "amplitude"),
        (lambda: T.sinusoid(AMP, -1.0, 1.0, 50.0), "frequency"),
        (lambda: T.sinusoid(AMP, 1 + 2j, 1.0, 50.0), "frequency"),
        (lambda: T.sinusoid(AMP, 1e300, 1.0, 50.0), "frequency"),
        (lambda: T.sinusoid(AMP, 0.5, 1.0, "x"), "rate"),
        (lambda: T.sinusoid(AMP, 0.5, 1.0, None), "rate"),
        (lambda: T.sinusoid(AMP, 0.5, 1.0, 1 + 2j), "rate"),
        (lambda: T.sinusoid(AMP, 0.5, 1.0, np.array([1.0, 2.0])), "rate"),
        (lambda: T.minimum_jerk(np.zeros(N), Q, None, 50.0), "duration"),
        (lambda: T.minimum_jerk(np.zeros(N), Q, -1.0, 50.0), "duration"),
        (lambda: T.minimum_jerk(np.zeros(N), Q, 1.0, "x"), "rate"),
        (lambda: T.minimum_jerk(_complex(np.zeros(N)), Q, 1.0, 50.0), "start"),
        (lambda: T.minimum_jerk(np.zeros(N), _masked(Q), 1.0, 50.0), "goal"),
        (lambda: T.minimum_jerk(np.zeros(N + 1), Q, 1.0, 50.0), "start"),
        (lambda: T.minimum_jerk(np.zeros(N), Q, 5e-324, 50.0), "duration"),
        (lambda: T.trapezoidal(np.zeros(N), Q, _complex(np.ones(N)), 2.0, 50.0), "max_velocity"),
        (
            lambda: T.trapezoidal(np.zeros(N), Q, 1.0, _masked(np.ones(N)), 50.0),
            "max_acceleration",
        ),
        (lambda: T.trapezoidal(np.zeros(N), Q, 1.0, 2.0, None), "rate"),
        (lambda: T.trapezoidal(np.r_[-1.7e308, np.zeros(N - 1)], Q, 1.0, 2.0, 50.0), "start"),
        (lambda: T.trapezoidal(np.zeros(N), Q, 1e-300, 2.0, 50.0), "max_velocity"),
        (lambda: T.polynomial([[0.0], [1.0]], [0.0, 1e-200], 1e199), "times"),
        (lambda: T.polynomial(_complex([[0.0], [1.0]]), [0.0, 1.0], 10.0), "points"),
    ],
)
def test_trajectory_generators_refuse_by_name(call, name):
    _refused(call, name)


@pytest.mark.parametrize(
    "call",
    [
        lambda: T.sinusoid(AMP, 0.5, 1e300, 50.0),
        lambda: T.sinusoid(AMP, 0.5, 1.0, 1e300),
        lambda: T.minimum_jerk(np.zeros(N), Q, 1e300, 50.0),
    ],
    ids=["duration=1e300", "rate=1e300", "minimum_jerk duration=1e300"],
)
def test_sample_count_is_capped_with_a_short_message(call):
    # Before: "ValueError: 1000...0 samples (...) is too many" (a 300-digit number).
    msg = _refused(call, "duration", "rate", "1e+07")
    assert len(msg) < 200


def test_start_of_the_wrong_length_is_reported_as_start():
    # Before: "goal must be a number or shape (7,)".
    call = lambda: T.minimum_jerk(np.zeros(N + 1), Q, 1.0, 50.0)  # noqa: E731
    _refused(call, "start has 7 values, goal has 6")


def test_trapezoidal_huge_acceleration_limit_gives_finite_numbers():
    # Before: (a T)² overflowed, the cruise speed was inf − inf = NaN.
    traj = T.trapezoidal(np.zeros(N), Q, np.ones(N), np.full(N, 1e30), 50.0)
    assert np.isfinite(traj.q).all() and np.isfinite(traj.qd).all()
    assert np.isfinite(traj.qdd).all()
    np.testing.assert_allclose(traj.q[-1], Q, atol=1e-12)
    # At a huge acceleration the motion is a constant-speed cruise: the slowest joint
    # takes |ΔQ|max / vmax = 0.6 s.
    assert traj.duration == pytest.approx(0.6, abs=1 / 50.0)


def test_trapezoidal_rewritten_cruise_speed_agrees_with_the_quadratic_root():
    # v = 2D / (T (1 + sqrt(1 − 4D/(a T²)))) equals the smaller root (aT − sqrt(·))/2.
    dist, amax, total = np.array([0.5, 0.1]), np.array([2.0, 3.0]), 1.5
    from robodyn.motion.trajectory import _cruise_speed

    old = (amax * total - np.sqrt((amax * total) ** 2 - 4 * amax * dist)) / 2
    np.testing.assert_allclose(_cruise_speed(dist, amax, total), old, rtol=1e-14)


def test_cartesian_line_and_ellipse_check_rate_and_plane():
    _refused(lambda: cartesian.ellipse(ARM, period=1.0, rate="x"), "rate")
    _refused(lambda: cartesian.ellipse(ARM, period=1.0, rate=1e300), "rate")
    _refused(lambda: cartesian.ellipse(ARM, period=1.0, plane=5), "plane")
    _refused(
        lambda: cartesian.ellipse(ARM, period=1.0, plane=(_complex(np.ones(3)), (0, 1, 0))),
        "plane",
    )
    _refused(lambda: cartesian.line(ARM, (0.5, 0, 0), (0.6, 0, 0), 1.0, rate=1.0), "rate")


# --------------------------------------------------------------------------- A5 payload

TRAJ = T.sinusoid(AMP, 0.5, 1.0, 50.0)


@pytest.mark.parametrize(
    "payload", ["x", 1 + 2j, np.array([1.0, 2.0]), -1.0, np.nan, True], ids=str
)
def test_torque_report_refuses_a_bad_payload(payload):
    _refused(lambda: robodyn.torque_report(PUMA, TRAJ, payload=payload), "payload")


@pytest.mark.parametrize(
    "options",
    [
        {"mass": 1 + 2j},
        {"mass": 1e7},
        {"com": _complex(np.zeros(3))},
        {"com": _masked(np.zeros(3))},
        {"com": (0.0, 0.0, 1e5)},
        {"inertia": _complex(np.eye(3) * 0.01)},
        {"inertia": _masked(np.eye(3) * 0.01)},
    ],
    ids=str,
)
def test_with_payload_refuses_bad_fields(options):
    args = {"mass": 1.0, **options}
    mass = args.pop("mass")
    msg = _refused(lambda: with_payload(PUMA, mass, **args), "payload")
    field = next(iter(options))
    assert field in msg


def test_a_good_payload_still_adds_its_mass():
    heavy = with_payload(PUMA, 2.0, com=(0, 0, 0.1), inertia=np.eye(3) * 1e-3)
    assert heavy.mass.sum() == pytest.approx(PUMA.mass.sum() + 2.0, abs=1e-12)


# --------------------------------------------------------------------------- mimic

_URDF = """<robot name="r"><link name="a"/>
<link name="b"><inertial><mass value="1"/>
<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="c"><inertial><mass value="1"/>
<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/>
<mimic joint="j1" multiplier="MUL" offset="OFF"/></joint></robot>"""


@pytest.mark.parametrize(
    ("mul", "off", "field"),
    [("1e308", "0", "multiplier"), ("-2e6", "0", "multiplier"), ("1", "1e31", "offset")],
)
def test_mimic_out_of_range_is_a_model_error(mul, off, field):
    with pytest.raises(robodyn.ModelError, match=rf"joint 'j2': mimic.*{field}"):
        robodyn.load_urdf(_URDF.replace("MUL", mul).replace("OFF", off))


def test_mimic_in_range_is_kept():
    model = robodyn.load_urdf(_URDF.replace("MUL", "-1e6").replace("OFF", "0.5"))
    (m,) = model.mimic
    assert (m.joint, m.mimicked, m.multiplier, m.offset) == (1, 0, -1e6, 0.5)


# --------------------------------------------------------------------------- H10 small gaps


def _two_joints():
    b = ModelBuilder("mimic")
    b.add_joint("a", mass=1.0, com=(0.1, 0, 0))
    b.add_joint("b", parent="a", mass=1.0, com=(0.1, 0, 0))
    return b


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("multiplier", 1 + 2j),  # before: bare TypeError from float()
        ("multiplier", "abc"),  # before: "could not convert string to float: 'abc'"
        ("multiplier", np.complex128(2.0)),  # before: accepted, ComplexWarning
        ("multiplier", True),
        ("offset", None),  # before: bare TypeError
        ("offset", np.nan),
        ("multiplier", 2e6),  # |multiplier| <= MAX_MIMIC = 1e6 (docs/conventions.md)
    ],
)
def test_add_mimic_names_the_joint_and_the_field(field, value):
    b = _two_joints()
    kw = {"multiplier": 1.0, "offset": 0.0, field: value}
    with pytest.raises(robodyn.ModelError) as info:
        b.add_mimic("b", "a", **kw)
    assert "joint 'b'" in str(info.value) and field in str(info.value), str(info.value)


def test_add_mimic_keeps_valid_values_as_floats():
    b = _two_joints()
    b.add_mimic("b", "a", np.float32(0.5), 1)
    (m,) = b.build().mimic
    assert (m.joint, m.mimicked, m.multiplier, m.offset) == (1, 0, 0.5, 1.0)
    assert type(m.multiplier) is float and type(m.offset) is float


@pytest.mark.parametrize("field", ["gear_ratio", "viscous", "coulomb_pos", "rest"])
@pytest.mark.parametrize("value", [np.complex128(0.5 + 1j), np.complex128(0.5)])
def test_actuator_complex_numpy_scalar_is_refused(field, value):
    # Before: np.complex128 is an np.number, so it passed and float() dropped 1j.
    b = ModelBuilder("act")
    b.add_joint("j1", mass=1.0, com=(0.1, 0, 0), actuator=Actuator(**{field: value}))
    with pytest.raises(robodyn.ModelError) as info:
        b.build()
    assert "joint 'j1'" in str(info.value) and field in str(info.value), str(info.value)


@pytest.mark.parametrize(
    "q0",
    [np.zeros(N + 1), np.full(N, np.nan), np.full(N, 1e31), _complex(Q), "abc", np.zeros((2, N))],
    ids=["length", "nan", "1e31", "complex", "str", "batch"],
)
@pytest.mark.parametrize("method", ["rk4", "DOP853"])
def test_choose_v_eps_checks_q0(q0, method):
    # Before: q0 went unchecked into mass_matrix (or was not looked at, for DOP853).
    from robodyn.simulation.regularisation import choose_v_eps

    model = robodyn.models.load("puma560").replace(actuators=[Actuator(coulomb_pos=0.5)] * N)
    _refused(lambda: choose_v_eps(model, q0, method=method, dt=1e-3), "q0")


def test_choose_v_eps_still_returns_the_automatic_value():
    from robodyn.simulation.regularisation import choose_v_eps

    model = PUMA.replace(actuators=[Actuator(coulomb_pos=0.5)] * N)
    assert choose_v_eps(model, Q, method="DOP853", dt=1e-3) == 1e-3  # _AUTO_V_EPS
    assert choose_v_eps(PUMA.replace(actuators=[Actuator()] * N), Q, method="rk4", dt=1e-3) is None


@pytest.mark.parametrize(
    ("allow_zero", "text"),
    [
        (True, "x must be a finite number in [0, 1e+06], got 2000000.0"),
        (False, "x must be a finite number in (0, 1e+06], got 2000000.0"),
    ],
)
def test_positive_float_states_an_interval(allow_zero, text):
    # Before: "x must be a finite number >= 0 <= 1e+06".
    from robodyn._validate import positive_float

    with pytest.raises(ValueError) as info:
        positive_float(2e6, "x", allow_zero=allow_zero, maximum=1e6)
    assert str(info.value) == text
