"""The main job, ``robodyn report puma560 --trajectory ellipse --accel 15g --payload 1kg``,
term by term against the Robotics Toolbox for Python 1.5's DH PUMA 560
(``rtb.models.DH.Puma560()``, the source of robodyn's built-in parameters), carrying the
same 1 kg point mass at its end-effector origin (``DHRobot.payload(1.0)``; RTB's tool is
the identity, robodyn's "tool" frame is the last body's origin):

- ``inertial`` = ``inertia(q)`` q̈ (RTB's inertia holds the motor inertia G² Jm);
- ``coriolis`` = ``coriolis(q, q̇)`` q̇; ``gravity`` = ``gravload(q)``;
- ``friction`` = ``rne`` − ``nofriction(True, True).rne``, and RTB's motor-side law
  (``Link.friction``) by hand: G² B q̇ + |G| Tc±, Tc[0] for q̇ > 0, Tc[1] (< 0) for
  q̇ < 0: the direction is the joint's, whatever the sign of G;
- the total ``tau`` = ``rne(q, q̇, q̈)``;

and the summary against NumPy on the report's arrays (TorqueReport's docstring).
"""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from robodyn.motion import cartesian

rtb = pytest.importorskip("roboticstoolbox")

G0 = 9.80665  # standard gravity, m/s² (the CLI's "g")
TOL = dict(rtol=1e-9, atol=1e-9)  # N m; the terms reach 10³ N m


@pytest.fixture(scope="module")
def main_job():
    """(robodyn PUMA, the 15 g ellipse, its report with 1 kg, RTB's PUMA with 1 kg)."""
    puma = robodyn.models.load("puma560")
    path = cartesian.ellipse(puma, peak_acceleration=15 * G0)
    report = robodyn.torque_report(puma, path, payload=1.0)
    ref = rtb.models.DH.Puma560()
    ref.payload(1.0)  # a point mass at the end-effector origin
    return puma, path, report, ref


def test_main_job_path_peaks_at_15g(main_job):
    _, path, report, _ = main_job
    acc = np.linalg.norm(path.cartesian["acceleration"], axis=1)
    assert acc.max() == pytest.approx(15 * G0, rel=1e-9)
    assert report.t.shape[0] > 100 and report.model_name == "puma560+payload"


def test_main_job_terms_vs_robotics_toolbox(main_job):
    _, path, r, ref = main_job
    q, qd, qdd = path.q, path.qd, path.qdd
    b = np.array([ref.inertia(x) for x in q])
    np.testing.assert_allclose(r.terms["inertial"], np.einsum("sij,sj->si", b, qdd), **TOL)
    c = ref.coriolis(q, qd)
    np.testing.assert_allclose(r.terms["coriolis"], np.einsum("sij,sj->si", c, qd), **TOL)
    np.testing.assert_allclose(r.terms["gravity"], ref.gravload(q), **TOL)
    np.testing.assert_allclose(r.terms["spring"], 0.0, atol=0)  # the PUMA has no springs
    np.testing.assert_allclose(r.tau, ref.rne(q, qd, qdd), **TOL)


def test_main_job_friction_vs_robotics_toolbox(main_job):
    _, path, r, ref = main_job
    q, qd, qdd = path.q, path.qd, path.qdd
    from_rne = ref.rne(q, qd, qdd) - ref.nofriction(True, True).rne(q, qd, qdd)
    np.testing.assert_allclose(r.terms["friction"], from_rne, **TOL)
    gear = np.array([link.G for link in ref.links])
    visc = np.array([link.B for link in ref.links])
    tc = np.array([link.Tc for link in ref.links])  # (6, 2): motor side, q̇ > 0 / q̇ < 0
    coulomb_m = np.where(qd > 0, tc[:, 0], np.where(qd < 0, tc[:, 1], 0.0))
    by_hand = gear**2 * visc * qd + np.abs(gear) * coulomb_m
    np.testing.assert_allclose(r.terms["friction"], by_hand, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(r.motor_tau, r.tau / gear, rtol=1e-15, atol=0)


def test_main_job_summary_against_numpy(main_job):
    puma, _, r, _ = main_job
    power = np.abs(r.tau * r.qd)
    energy = np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(r.t)[:, None], axis=0)
    expected = {
        "peak_torque": np.abs(r.tau).max(0),
        "rms_torque": np.sqrt(np.mean(r.tau**2, axis=0)),
        "peak_motor_torque": np.abs(r.motor_tau).max(0),
        "rms_motor_torque": np.sqrt(np.mean(r.motor_tau**2, axis=0)),
        "peak_speed": np.abs(r.qd).max(0),
        "peak_motor_speed": np.abs(puma.gear_ratio * r.qd).max(0),
        "peak_power": power.max(0),
        "energy": energy,
    }
    for name, want in expected.items():
        np.testing.assert_allclose(getattr(r, name), want, rtol=1e-12, atol=0, err_msg=name)
    # The built-in PUMA states no effort or velocity limits: no utilisation.
    assert np.all(np.isnan(r.torque_utilisation)) and np.all(np.isnan(r.speed_utilisation))
