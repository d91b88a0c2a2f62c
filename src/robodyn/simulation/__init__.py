"""Simulation: the direct dynamic model in time with a controller in the loop.

``integration`` holds :func:`simulate`; ``control`` the controllers; ``tracking`` the
comparison of controller models; ``lookup`` tables of B and G; ``simplification`` the
simplified models and their measured error.
"""

from . import control, integration, lookup, simplification, tracking
from .integration import SimulationResult, simulate
from .lookup import LookupTable, lookup_table
from .simplification import simplified, small_angle
from .tracking import compare_control

__all__ = [
    "LookupTable",
    "SimulationResult",
    "compare_control",
    "control",
    "integration",
    "lookup",
    "lookup_table",
    "simplification",
    "simplified",
    "simulate",
    "small_angle",
    "tracking",
]
