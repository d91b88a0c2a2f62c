"""robodyn: modelling of robot manipulators — descriptions, kinematics, statics, dynamics.

Public names are re-exported here explicitly (``__all__``); conventions are in
docs/conventions.md. They load on first use (PEP 562): ``import robodyn`` imports
nothing heavy (no NumPy, Numba, SciPy, SymPy or Matplotlib), and ``robodyn.X`` or
``from robodyn import X`` imports X's module then. ``_LAZY`` says where each lives.
"""

import importlib

__version__ = "0.1.0"

# public name -> the module it comes from; a name that is that module's last component
# (``"closed": "robodyn.closed"``, ``"control": "robodyn.simulation.control"``) is the
# module itself, any other name is that module's attribute of the same name.
_LAZY = {
    # descriptions
    "PRISMATIC": "robodyn.model",
    "REVOLUTE": "robodyn.model",
    "Actuator": "robodyn.model",
    "Frame": "robodyn.model",
    "Mimic": "robodyn.model",
    "Model": "robodyn.model",
    "ModelBuilder": "robodyn.builder",
    "ModelError": "robodyn.model",
    "DHLink": "robodyn.io.dh",
    "from_dh": "robodyn.io.dh",
    "load_dh": "robodyn.io.dh",
    "load_mjcf": "robodyn.io.mjcf",
    "load_urdf": "robodyn.io.urdf",
    "Payload": "robodyn.payload",
    "with_payload": "robodyn.payload",
    # kinematics
    "AnalyticIK": "robodyn.kinematics",
    "IKResult": "robodyn.kinematics",
    "analytic_ik": "robodyn.kinematics",
    "center_of_mass": "robodyn.kinematics",
    "com_jacobians": "robodyn.kinematics",
    "condition_number": "robodyn.kinematics",
    "forward_kinematics": "robodyn.kinematics",
    "frame_acceleration_bias": "robodyn.kinematics",
    "frame_pose": "robodyn.kinematics",
    "inverse_kinematics": "robodyn.kinematics",
    "is_singular": "robodyn.kinematics",
    "jacobian": "robodyn.kinematics",
    "jacobian_derivative": "robodyn.kinematics",
    "joint_velocities": "robodyn.kinematics",
    "manipulability": "robodyn.kinematics",
    "mobility": "robodyn.kinematics",
    "singular_values": "robodyn.kinematics",
    # statics and dynamics
    "static_torques": "robodyn.statics",
    "describe": "robodyn.summary",
    "coriolis_matrix": "robodyn.dynamics",
    "forward_dynamics": "robodyn.dynamics",
    "gravity_torque": "robodyn.dynamics",
    "inverse_dynamics": "robodyn.dynamics",
    "joint_reactions": "robodyn.dynamics",
    "kinetic_energy": "robodyn.dynamics",
    "mass_matrix": "robodyn.dynamics",
    "motor_torques": "robodyn.dynamics",
    "nonlinear_effects": "robodyn.dynamics",
    "potential_energy": "robodyn.dynamics",
    "forward_dynamics_derivatives": "robodyn.dynamics.derivatives",
    "inverse_dynamics_derivatives": "robodyn.dynamics.derivatives",
    "linearize": "robodyn.dynamics.derivatives",
    "OperationalSpace": "robodyn.dynamics.operational",
    "operational_space": "robodyn.dynamics.operational",
    "state_derivative": "robodyn.dynamics.state_space",
    "to_state_space": "robodyn.dynamics.state_space",
    "ElasticModel": "robodyn.dynamics.elastic",
    "elastic_model": "robodyn.dynamics.elastic",
    "elastic_forward_dynamics": "robodyn.dynamics.elastic",
    "elastic_energy": "robodyn.dynamics.elastic",
    "elastic_equilibrium": "robodyn.dynamics.elastic",
    "elastic_inverse_dynamics": "robodyn.dynamics.elastic_inverse",
    "resonance": "robodyn.dynamics.elastic_modes",
    "torque_rates": "robodyn.dynamics.time_derivatives",
    "ElasticComparison": "robodyn.report.elastic",
    "elastic_comparison": "robodyn.report.elastic",
    # closed chains
    "ClosedChain": "robodyn.closed",
    "Loop": "robodyn.closed",
    "closed_mobility": "robodyn.closed",
    # motion, simulation, reports
    "LookupTable": "robodyn.simulation",
    "SimulationResult": "robodyn.simulation",
    "compare_control": "robodyn.simulation",
    "lookup_table": "robodyn.simulation",
    "simplified": "robodyn.simulation",
    "simulate": "robodyn.simulation",
    "small_angle": "robodyn.simulation",
    "TorqueReport": "robodyn.report",
    "torque_report": "robodyn.report",
    "compile_dynamics": "robodyn.symbolic",
    # sizing
    "sweep": "robodyn.sizing.sweeps",
    "workspace_map": "robodyn.sizing.maps",
    # modules
    "cartesian": "robodyn.motion.cartesian",
    "closed": "robodyn.closed",
    "control": "robodyn.simulation.control",
    "identification": "robodyn.identification",
    "inertia": "robodyn.inertia",
    "models": "robodyn.models",
    "motion": "robodyn.motion",
    "parallel": "robodyn.parallel",
    "payload": "robodyn.payload",
    "report": "robodyn.report",
    "simulation": "robodyn.simulation",
    "sizing": "robodyn.sizing",
    "spatial": "robodyn.spatial",
    "symbolic": "robodyn.symbolic",
    "trajectory": "robodyn.motion.trajectory",
}

# Subpackages that are not exported but were attributes of robodyn once imported
# (``robodyn.dynamics.rnea`` after ``import robodyn``): still reachable the same way.
_INTERNAL = ("builder", "dynamics", "errors", "io", "kinematics", "model", "statics")


def __getattr__(name):
    """Import the module of the public name ``name`` and return it (cached here)."""
    if name in _LAZY:
        path = _LAZY[name]
        module = importlib.import_module(path)
        value = module if path.rsplit(".", 1)[-1] == name else getattr(module, name)
    elif name in _INTERNAL:
        value = importlib.import_module(f"{__name__}.{name}")
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    """The loaded names and every public one (``__all__``), loaded or not."""
    return sorted(set(globals()) | set(__all__))


__all__ = [
    "PRISMATIC",
    "REVOLUTE",
    "Actuator",
    "AnalyticIK",
    "ClosedChain",
    "DHLink",
    "ElasticComparison",
    "ElasticModel",
    "Frame",
    "IKResult",
    "LookupTable",
    "Loop",
    "Mimic",
    "Model",
    "ModelBuilder",
    "ModelError",
    "OperationalSpace",
    "Payload",
    "SimulationResult",
    "TorqueReport",
    "__version__",
    "analytic_ik",
    "cartesian",
    "center_of_mass",
    "closed",
    "closed_mobility",
    "com_jacobians",
    "compare_control",
    "compile_dynamics",
    "condition_number",
    "control",
    "coriolis_matrix",
    "describe",
    "elastic_comparison",
    "elastic_energy",
    "elastic_equilibrium",
    "elastic_forward_dynamics",
    "elastic_inverse_dynamics",
    "elastic_model",
    "forward_dynamics",
    "forward_dynamics_derivatives",
    "forward_kinematics",
    "frame_acceleration_bias",
    "frame_pose",
    "from_dh",
    "gravity_torque",
    "identification",
    "inertia",
    "inverse_dynamics",
    "inverse_dynamics_derivatives",
    "inverse_kinematics",
    "is_singular",
    "jacobian",
    "jacobian_derivative",
    "joint_reactions",
    "joint_velocities",
    "kinetic_energy",
    "linearize",
    "load_dh",
    "load_mjcf",
    "load_urdf",
    "lookup_table",
    "manipulability",
    "mass_matrix",
    "mobility",
    "models",
    "motion",
    "motor_torques",
    "nonlinear_effects",
    "operational_space",
    "parallel",
    "payload",
    "potential_energy",
    "report",
    "resonance",
    "simplified",
    "simulate",
    "simulation",
    "singular_values",
    "sizing",
    "small_angle",
    "spatial",
    "state_derivative",
    "static_torques",
    "sweep",
    "symbolic",
    "to_state_space",
    "torque_rates",
    "torque_report",
    "trajectory",
    "with_payload",
    "workspace_map",
]
