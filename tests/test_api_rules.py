"""Every public signature follows the API rule of DESIGN.md ("Algorithms") and docs/conventions.md.

The rule: the model first, then the state arguments positionally in the order
(model, q, qd, qdd/tau, frame), with the other "what" arguments a call is about
(``target_pose``, ``wrench``, ``trajectory`` ...) positional too; every option is
keyword-only, and an option used by two functions has the same name and default in both.
The walk covers every function reachable from ``robodyn.__all__`` and from the
``__all__`` of the public subpackages (and of the modules those list, e.g.
``robodyn.motion.trajectory``), so a new function that breaks the rule fails here.
"""

from __future__ import annotations

import importlib
import inspect
import types
from collections import defaultdict

import numpy as np
import pytest

import robodyn

# Packages whose __all__ is walked; a module an __all__ lists is walked too.
PACKAGES = (
    "robodyn",
    "robodyn.kinematics",
    "robodyn.dynamics",
    "robodyn.identification",
    "robodyn.symbolic",
    "robodyn.motion",
    "robodyn.simulation",
    "robodyn.report",
    "robodyn.io.dh",
    "robodyn.io.urdf",
    "robodyn.io.mjcf",
    "robodyn.models",
    "robodyn.closed",
    "robodyn.parallel",
)

# Not walked: the description-layer helpers take no model or state; every argument of
# theirs is a "what" (mass, lengths, angles), so the state/option rule says nothing.
SKIPPED_MODULES = ("robodyn.inertia", "robodyn.spatial")

# Positional names and their rank in the rule's order; names ranked None may stand
# anywhere after the model (the "what" a call is about).
STATE_ORDER = {"model": 0, "q": 1, "qd": 2, "qdd": 3, "tau": 3, "frame": 4}
# A closed chain's actuated coordinates stand where the full state would.
STATE_ORDER.update({"q_a": 1, "qd_a": 2, "qdd_a": 3})
WHAT = {
    # models and their descriptions
    "model", "plant", "exact", "approx", "simplified", "models", "links", "source", "path",
    "result", "a", "b",
    # the state and what a call is about
    "q", "qd", "qdd", "tau", "frame", "t", "target_pose", "wrench", "twist", "trajectory",
    "controller", "t_final", "q0", "qd0", "grid", "pi", "mass", "com", "inertia",
    "bodies", "joints", "q_a", "qd_a", "qdd_a",
    # parallel robots' closed forms: platform/tool position, pose, motor angles, lengths
    "p", "pd", "pdd", "pose", "acceleration", "theta", "thetad", "thetadd", "theta1",
    "lengths",
    # trajectory and path descriptions
    "amplitude", "frequency", "duration", "rate", "start", "goal", "end", "points",
    "times", "max_velocity", "max_acceleration", "center", "radius", "axes",
    # report and plot outputs
    "report", "positions",
    # sizing: the drive trains to check, the catalog to choose from, the cases to sweep
    "drives", "catalog", "cases",
    # an elastic-joint robot's motor coordinates, and a motion's jerk and snap
    "motor_q", "motor_qd", "qddd", "qdddd",
}  # fmt: skip
# Per-function "what" names beyond WHAT (qualified name -> names).
EXTRA_WHAT = {
    # the Fourier series' own coefficients: a (k, n), b (k, n), offset (n,)
    "robodyn.identification.excitation.fourier_trajectory": {"offset"},
    # the expression to compact
    "robodyn.symbolic.latex.compact": {"x"},
    # the convention the DH table is written in: part of the description it reads
    "robodyn.io.dh.from_dh": {"convention"},
    # the built-in robot to build
    "robodyn.models.load": {"name"},
    # the language the code is generated in: what the call produces
    "robodyn.symbolic.codegen.generate": {"target"},
    # the configuration the small-angle model is linearised about
    "robodyn.simulation.simplification.small_angle": {"q_ref"},
    # the state x = (q, q̇) and the input u = Γ of ẋ = f(x, u)
    "robodyn.dynamics.state_space.state_derivative": {"x", "u"},
}

# Options whose name is shared by functions with different meanings, so their defaults
# may differ (option -> reason).
DEFAULT_EXCEPTIONS = {
    "gravity": "from_dh/load_urdf store the gravity a new model gets (a vector, default "
    "(0, 0, -9.81)); every numeric function takes gravity=None meaning the model's",
    "method": "names a different vocabulary per function (integrator, interpolation, "
    "derivation, proof)",
    "tol": "tolerance of a different quantity per function (pose error, singular value, "
    "rank, table error)",
    "samples": "counts different things (random states, test points, start poses)",
    "rate": "a trajectory's sample rate: Cartesian paths default to 1 kHz for control, "
    "excitation trajectories to 100 Hz for identification logs",
    "damping": "Levenberg-Marquardt start damping in IK vs a fixed damped-least-squares "
    "factor in joint_velocities (0 = plain pseudo-inverse)",
    "v_eps": "simulation picks the Coulomb regularisation automatically ('auto'); the "
    "numeric functions take an explicit velocity or None",
    "parameters": "lagrange/newton_euler/symbolic_model default to numbers, the LaTeX "
    "report to symbols (a report is read, not evaluated)",
    "name": "the name a new model gets (from_dh, load_urdf) vs the argument name an "
    "error message uses (as_dynamics)",
    "order": "a Butterworth filter's order (4) vs a polynomial's degree (5)",
    "branch": "the Delta's inverse kinematics picks each leg's elbow (+1: out), its "
    "forward kinematics one of the two platform positions (-1: below the base)",
    "plane": "a Cartesian path lies in its robot's working plane by default (None: xy, or "
    "a closed chain's own); a workspace map is drawn over a named base plane, xy by default",
    "baumgarte": "the closed-chain direct model is exact by default (None: no drift "
    "correction), a simulation stabilises its loops by default (a rate in 1/s)",
}


def _functions():
    """(qualified name, function) for every public function the walk reaches."""
    found: dict[str, types.FunctionType] = {}
    seen_modules = set()

    def walk(module):
        if module.__name__ in seen_modules or module.__name__ in SKIPPED_MODULES:
            return
        seen_modules.add(module.__name__)
        names = getattr(module, "__all__", None)
        if names is None:
            names = [n for n, v in vars(module).items() if not n.startswith("_")]
        for name in names:
            obj = getattr(module, name)
            if isinstance(obj, types.ModuleType):
                if obj.__name__.startswith("robodyn."):
                    walk(obj)
            elif inspect.isfunction(obj) and obj.__module__.startswith("robodyn"):
                if obj.__module__ == module.__name__ or hasattr(module, "__all__"):
                    found[f"{obj.__module__}.{obj.__qualname__}"] = obj

    for package in PACKAGES:
        walk(importlib.import_module(package))
    return sorted(found.items())


FUNCTIONS = _functions()
POSITIONAL = (inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)


def _positional(fn):
    return [p for p in inspect.signature(fn).parameters.values() if p.kind in POSITIONAL]


def test_the_walk_reaches_the_main_functions():
    names = {name.rsplit(".", 1)[1] for name, _ in FUNCTIONS}
    for expected in ("inverse_dynamics", "jacobian", "simulate", "lagrange", "regressor"):
        assert expected in names
    assert len(FUNCTIONS) >= 60, len(FUNCTIONS)


@pytest.mark.parametrize("name, fn", FUNCTIONS, ids=[n for n, _ in FUNCTIONS])
def test_options_are_keyword_only(name, fn):
    allowed = WHAT | EXTRA_WHAT.get(name, set())
    options = [p.name for p in _positional(fn) if p.name not in allowed]
    assert not options, f"{name}: options {options} must be keyword-only (after *)"


@pytest.mark.parametrize("name, fn", FUNCTIONS, ids=[n for n, _ in FUNCTIONS])
def test_state_arguments_in_order(name, fn):
    params = [p.name for p in _positional(fn)]
    if "model" in params:
        assert params[0] == "model", f"{name}: the model comes first, got {params}"
    ranks = [STATE_ORDER[p] for p in params if p in STATE_ORDER]
    assert ranks == sorted(ranks), f"{name}: state order must be (model, q, qd, qdd/tau, frame)"


def test_an_option_has_one_default_everywhere():
    defaults = defaultdict(dict)
    for name, fn in FUNCTIONS:
        for p in inspect.signature(fn).parameters.values():
            # A required keyword (mass_matrix_eigenvalues' base=) has no default to clash.
            if p.default is not p.empty and (p.kind is p.KEYWORD_ONLY or p.name == "frame"):
                defaults[p.name][name] = repr(p.default)
    clashes = {
        option: where
        for option, where in defaults.items()
        if len(set(where.values())) > 1 and option not in DEFAULT_EXCEPTIONS
    }
    assert not clashes, f"options with different defaults: {clashes}"


RULE_DEFAULTS = [
    ("actuators", True),
    ("gravity", None),
    ("f_ext", None),
    ("reference", "world"),
    ("frame", "tool"),
    ("rows", None),
    ("point", None),
    ("seed", 0),
]


@pytest.mark.parametrize("option, default", RULE_DEFAULTS)
def test_the_shared_options_have_the_rule_default(option, default):
    users = []
    for name, fn in FUNCTIONS:
        p = inspect.signature(fn).parameters.get(option)
        if p is None or name.startswith(("robodyn.io.", "robodyn.models")):
            continue
        users.append(name)
        assert p.default == default and type(p.default) is type(default), (
            f"{name}: {option} defaults to {p.default!r}, the rule says {default!r}"
        )
    assert users, option


# --- the shared options are validated the same way everywhere -------------------------------

ARM = robodyn.models.load("planar_2r")
Q, QD, QDD = np.array([0.3, -0.7]), np.array([0.5, 0.2]), np.array([-1.0, 0.4])
POSE = robodyn.frame_pose(ARM, Q, "tool")
_ident = robodyn.identification
_STATES = np.random.default_rng(0).uniform(-1, 1, size=(3, 40, 2))
_TAU = robodyn.inverse_dynamics(ARM, *_STATES)
# A closed chain with ARM's gravity: a planar four-bar closed by a point in ARM's base.
_b = robodyn.ModelBuilder("loop", gravity=ARM.gravity)
_b.add_joint("crank", mass=1.0, com=(0.05, 0, 0), inertia=np.eye(3) * 1e-3)
_b.add_joint("coupler", "crank", placement=robodyn.spatial.translation(x=0.1), mass=1.0)
_b.add_joint("rocker", placement=robodyn.spatial.translation(x=0.4), mass=1.0)
_b.add_frame("tip", "coupler", robodyn.spatial.translation(x=0.35))
_b.add_frame("rocker_tip", "rocker", robodyn.spatial.translation(x=0.3))
_b.add_frame("tool", "coupler", robodyn.spatial.translation(x=0.2, y=0.05))
_b.add_loop("B", "tip", "rocker_tip", "planar")
_b.set_actuated(["crank"], q0=[0.5, 1.0, 2.0])
LOOP = _b.build()
LOOP_STATE = (lambda a: (a.q, a.qd, a.qdd))(robodyn.closed.assemble(LOOP, [0.3], [1], [0.5]))

# name -> call(**option); every walked function with a reference=, gravity= or frame
# parameter must be here, so a new one is checked too.
CALLS = {
    "jacobian": lambda **o: robodyn.jacobian(ARM, Q, **o),
    "jacobian_derivative": lambda **o: robodyn.jacobian_derivative(ARM, Q, QD, **o),
    "frame_acceleration_bias": lambda **o: robodyn.frame_acceleration_bias(ARM, Q, QD, **o),
    "joint_velocities": lambda **o: robodyn.joint_velocities(ARM, Q, np.ones(6), **o),
    "singular_values": lambda **o: robodyn.singular_values(ARM, Q, **o),
    "manipulability": lambda **o: robodyn.manipulability(ARM, Q, rows=(0, 1), **o),
    "condition_number": lambda **o: robodyn.condition_number(ARM, Q, **o),
    "is_singular": lambda **o: robodyn.is_singular(ARM, Q, **o),
    "frame_pose": lambda **o: robodyn.frame_pose(ARM, Q, **o),
    "inverse_kinematics": lambda **o: robodyn.inverse_kinematics(ARM, POSE, **o, restarts=1),
    "analytic_ik": lambda **o: robodyn.analytic_ik(ARM, POSE, **o),
    "static_torques": lambda **o: robodyn.static_torques(ARM, Q, np.ones(6), **o),
    "joint_reactions": lambda **o: robodyn.joint_reactions(ARM, Q, QD, QDD, **o),
    "inverse_dynamics": lambda **o: robodyn.inverse_dynamics(ARM, Q, QD, QDD, **o),
    "forward_dynamics": lambda **o: robodyn.forward_dynamics(ARM, Q, QD, QDD, **o),
    "inverse_dynamics_derivatives": lambda **o: robodyn.inverse_dynamics_derivatives(
        ARM, Q, QD, QDD, **o
    ),
    "forward_dynamics_derivatives": lambda **o: robodyn.forward_dynamics_derivatives(
        ARM, Q, QD, QDD, **o
    ),
    "linearize": lambda **o: np.hstack(robodyn.linearize(ARM, Q, QD, QDD, **o)),  # (A | B)
    "gravity_torque": lambda **o: robodyn.gravity_torque(ARM, Q, **o),
    "nonlinear_effects": lambda **o: robodyn.nonlinear_effects(ARM, Q, QD, **o),
    "potential_energy": lambda **o: robodyn.potential_energy(ARM, Q, **o),
    "regressor": lambda **o: _ident.regressor(ARM, Q, QD, QDD, **o),
    "identify": lambda **o: _ident.identify(ARM, *_STATES, _TAU, **o),
    "default_start": lambda **o: robodyn.cartesian.default_start(ARM, **o, samples=8),
    "ellipse": lambda **o: robodyn.cartesian.ellipse(ARM, axes=(0.05, 0.02), rate=20, **o),
    "line": lambda **o: robodyn.cartesian.line(ARM, [0.6, 0.2, 0], [0.6, 0.3, 0], 0.5, **o),
    "working_plane": lambda **o: robodyn.cartesian.working_plane(ARM, Q, **o),
    "default_axes": lambda **o: robodyn.cartesian.default_axes(ARM, Q, **o),
    "with_payload": lambda **o: robodyn.with_payload(ARM, 1.0, **o),
    "singularities": lambda **o: (
        robodyn.closed.singularities(LOOP, LOOP_STATE[0], **o).serial_sigma
    ),
    "constraint_forces": lambda **o: robodyn.closed.constraint_forces(LOOP, *LOOP_STATE, **o),
    "workspace_map": lambda **o: robodyn.workspace_map(ARM, grid=2, **o),
    "state_derivative": lambda **o: robodyn.state_derivative(ARM, np.r_[Q, QD], QDD, **o),
    "to_state_space": lambda **o: np.hstack(
        [(s := robodyn.to_state_space(ARM, Q, QD, QDD, **o)).A, s.B]
    ),
    "operational_space": lambda **o: (
        robodyn.operational_space(ARM, Q, np.ones(2), rows=(0, 1), **o).gravity
    ),
}
_EARM = robodyn.elastic_model(
    ARM.replace(actuators=[robodyn.Actuator(gear_ratio=10.0, rotor_inertia=1e-4)] * 2),
    stiffness=[800.0, 500.0],
)
_MOTOR_Q = Q + np.array([0.01, -0.02])
CALLS.update(
    {
        "torque_rates": lambda **o: robodyn.torque_rates(ARM, Q, QD, QDD, -QD, QDD, **o).taudd,
        "elastic_forward_dynamics": lambda **o: np.hstack(
            robodyn.elastic_forward_dynamics(_EARM, Q, QD, _MOTOR_Q, QD, QDD, **o)
        ),
        "elastic_energy": lambda **o: (
            robodyn.elastic_energy(_EARM, Q, QD, _MOTOR_Q, QD, **o).energy
        ),
        "elastic_equilibrium": lambda **o: robodyn.elastic_equilibrium(_EARM, Q, **o),
        "elastic_inverse_dynamics": lambda **o: (
            robodyn.elastic_inverse_dynamics(_EARM, Q, QD, QDD, -QD, QDD, **o).tau
        ),
        "resonance": lambda **o: robodyn.resonance(_EARM, Q, **o).omega,
    }
)
# Options of the model builders, not of a call on a model: checked by their own tests.
NOT_CALLED = {"from_dh", "load_urdf"}


def _users(option):
    return {
        name.rsplit(".", 1)[1]
        for name, fn in FUNCTIONS
        if option in inspect.signature(fn).parameters
    } - NOT_CALLED


@pytest.mark.parametrize("option", ["reference", "gravity", "frame"])
def test_every_user_of_a_shared_option_is_checked_here(option):
    assert _users(option) <= set(CALLS), _users(option) - set(CALLS)


@pytest.mark.parametrize("name", sorted(_users("reference")))
@pytest.mark.parametrize("bad", ["base", "World", "", None, ["world"], 0])
def test_reference_outside_the_vocabulary_is_a_value_error(name, bad):
    with pytest.raises(
        ValueError, match=r"reference must be one of \['world', 'local', 'spatial'\]"
    ):
        CALLS[name](reference=bad)


@pytest.mark.parametrize("name", sorted(_users("reference")))
def test_reference_default_is_world(name):
    np.testing.assert_array_equal(np.asarray(CALLS[name]()), CALLS[name](reference="world"))


@pytest.mark.parametrize("name", sorted(_users("gravity")))
@pytest.mark.parametrize("bad", [True, False, 9.81, "down", [0.0, -9.81], [0, 0, np.nan]])
def test_gravity_not_a_finite_3_vector_is_a_value_error(name, bad):
    with pytest.raises(ValueError, match="gravity must be None"):
        CALLS[name](gravity=bad)


@pytest.mark.parametrize("name", sorted(_users("gravity")))
def test_gravity_none_is_the_models(name):
    a, b = CALLS[name](), CALLS[name](gravity=ARM.gravity)
    a, b = (getattr(x, "values", x) for x in (a, b))  # identify: the estimate
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("name", sorted(_users("frame")))
@pytest.mark.parametrize("bad", [True, 99, -1, "hand", 1.0, None])
def test_frame_not_of_this_model_is_a_value_error(name, bad):
    with pytest.raises(ValueError, match="frame"):
        CALLS[name](frame=bad)
