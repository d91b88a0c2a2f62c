"""Kinematics: forward and inverse kinematics, Jacobians, singularities, mobility."""

from .analysis import condition_number, is_singular, manipulability, mobility, singular_values
from .analytic import AnalyticIK, analytic_ik
from .differential import frame_acceleration_bias, jacobian_derivative, joint_velocities
from .forward import center_of_mass, forward_kinematics, frame_pose
from .inverse import IKResult, inverse_kinematics
from .jacobians import com_jacobians, jacobian

__all__ = [
    "AnalyticIK",
    "IKResult",
    "analytic_ik",
    "center_of_mass",
    "com_jacobians",
    "condition_number",
    "forward_kinematics",
    "frame_acceleration_bias",
    "frame_pose",
    "inverse_kinematics",
    "is_singular",
    "jacobian",
    "jacobian_derivative",
    "joint_velocities",
    "manipulability",
    "mobility",
    "singular_values",
]
