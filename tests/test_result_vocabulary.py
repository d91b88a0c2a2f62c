"""One vocabulary for result objects (docs/conventions.md, "Results"; issue 12).

The fields are read from the dataclasses themselves, so a rewrite that brings back
``time`` / ``torque``, a ``message`` beside ``success``, or an error field named like a
provider method fails here.
"""

from __future__ import annotations

import dataclasses

import numpy as np

import robodyn
from robodyn.identification.filtering import Measurements
from robodyn.kinematics.analytic import AnalyticIK
from robodyn.kinematics.inverse import IKResult
from robodyn.motion.trajectory import Trajectory
from robodyn.report.torques import TorqueReport
from robodyn.simulation.result import SimulationResult
from robodyn.simulation.simplification import DynamicsError

SERIES = ("t", "q", "qd", "qdd")
# Methods of every dynamics provider (robodyn.simulation.control): never a field name.
PROVIDER_METHODS = (
    "mass_matrix",
    "gravity_torque",
    "spring_torque",
    "nonlinear_effects",
    "inverse_dynamics",
)


def fields(cls) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)]


def test_time_series_share_their_names():
    for cls in (Trajectory, SimulationResult, Measurements, TorqueReport):
        assert set(SERIES) <= set(fields(cls)), cls
        assert not {"time", "torque", "motor_torque"} & set(fields(cls)), cls
    for cls in (SimulationResult, Measurements, TorqueReport):
        assert "tau" in fields(cls), cls
    assert "motor_tau" in fields(TorqueReport)


def test_every_verdict_is_success_and_reason():
    for cls in (IKResult, AnalyticIK, SimulationResult):
        assert {"success", "reason"} <= set(fields(cls)), cls
        assert "message" not in fields(cls), cls
    assert "q" in fields(AnalyticIK) and "solutions" not in fields(AnalyticIK)


def test_no_result_field_is_named_like_a_provider_method():
    for cls in (DynamicsError, TorqueReport, SimulationResult):
        assert not set(PROVIDER_METHODS) & set(fields(cls)), cls
    assert all(name.endswith("_error") for name in fields(DynamicsError) if name != "count")


def test_a_simulation_reports_completed():
    arm = robodyn.models.load("one_dof_arm")
    for method in ("rk4", "DOP853"):  # a fixed-step and an adaptive (SciPy) integrator
        res = robodyn.simulate(arm, None, 0.05, np.array([0.1]), method=method, dt=1e-3)
        assert res.success and res.reason == "completed", method
        np.testing.assert_allclose(res.t[[0, -1]], [0.0, 0.05], rtol=1e-12)
