"""Motion: joint-space trajectories and Cartesian paths through inverse kinematics.

Both sample to a :class:`~robodyn.motion.trajectory.Trajectory` ``(t, q, qd, qdd)``.
"""

from . import cartesian, trajectory
from .trajectory import Trajectory

__all__ = ["Trajectory", "cartesian", "trajectory"]
