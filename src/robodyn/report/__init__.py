"""Reports: the a-priori torque report along a trajectory, and its plots.

``plots`` (Matplotlib) is imported on use, never by the core.
"""

from .torques import TorqueReport, torque_report

__all__ = ["TorqueReport", "torque_report"]
