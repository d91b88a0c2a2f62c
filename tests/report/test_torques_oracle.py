"""The torque report (robodyn.torque_report) term by term against independent oracles.

On the UR5 URDF of example-robot-data 6.0, loaded by ``robodyn.load_urdf`` and by
Pinocchio 4.1's ``buildModelFromUrdf``, with drives added on robodyn's side:

- ``inertial`` = B(q) q̈ + N² I_m q̈, B from ``pin.crba``, N and I_m the drives' numbers;
- ``coriolis`` = C(q, q̇) q̇, C from ``pin.computeCoriolisMatrix``;
- ``gravity`` = G(q) from ``pin.computeGeneralizedGravity``;
- ``friction`` = F_v q̇ + F_s(q̇), the law of docs/conventions.md ("Dynamics"): +F_s+ for
  q̇ > 0, −F_s− for q̇ < 0, 0 at q̇ = 0 (the report uses the exact law, no tanh);
- ``spring`` = K (q − q_rest); the total ``tau`` = ``pin.rnea`` + the drives' part;

and the per-joint summary against NumPy on the report's own arrays, with the formulas of
the TorqueReport docstring: peak max |x|, RMS sqrt(mean x²) over the samples, power
|Γ q̇|, energy ∫ |Γ q̇| dt by the trapezoidal rule, utilisation peak / the URDF limit.
The main job on the PUMA 560 is checked against the Robotics Toolbox in
test_main_job_oracle.py.
"""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from pin_oracle import close, load_pair
from robodyn.motion import trajectory as tj

pin = pytest.importorskip("pinocchio")

# Drives for the UR5's six joints (illustrative numbers, of the size of the PUMA 560's):
# gear ratio N (one negative: the motor turns the other way), rotor inertia I_m (kg m²),
# viscous F_v (N m s), Coulomb F_s+ / F_s− (N m, asymmetric), spring K (N m/rad), q_rest.
DRIVES = {
    "gear_ratio": [62.6, -107.8, 53.7, 76.0, 71.9, 76.7],
    "rotor_inertia": [2.0e-4, 2.0e-4, 2.0e-4, 3.3e-5, 3.3e-5, 3.3e-5],
    "viscous": [1.48, 0.82, 1.38, 0.71, 0.73, 0.40],
    "coulomb_pos": [8.9, 12.1, 6.3, 1.2, 0.9, 1.0],
    "coulomb_neg": [4.2, 9.5, 7.7, 0.6, 1.4, 0.3],
    "stiffness": [0.0, 25.0, 0.0, 3.0, 0.0, 0.0],
    "rest": [0.0, -0.5, 0.0, 0.2, 0.0, 0.0],
}


@pytest.fixture(scope="module")
def ur5(example_urdf):
    """The UR5 pair, the robodyn side carrying DRIVES."""
    pair = load_pair(pin, example_urdf("ur5"))
    acts = [
        robodyn.Actuator(**{k: float(v[i]) for k, v in DRIVES.items()})
        for i in range(pair.model.n)
    ]
    return pair, pair.model.replace(actuators=acts)


def _joint_motion():
    """A quintic through via points inside the UR5's limits, at rest at both ends."""
    points = [
        [0.0, -1.2, 1.0, -1.4, -1.5, 0.0],
        [0.9, -0.6, 1.8, -0.9, -1.0, 1.2],
        [-0.4, -1.6, 0.6, -2.0, -2.1, -0.8],
    ]
    return tj.polynomial(points, [0.0, 0.8, 1.5], rate=400)


def _ellipse(model):
    """The main job's path on the UR5: tool0 around an ellipse at 5 g."""
    return robodyn.cartesian.ellipse(
        model, frame="tool0", peak_acceleration=5 * 9.80665, rate=1000
    )


@pytest.fixture(scope="module", params=["joint", "ellipse"])
def case(request, ur5):
    """(pair, model with drives, trajectory, report)."""
    pair, model = ur5
    traj = _joint_motion() if request.param == "joint" else _ellipse(model)
    return pair, model, traj, robodyn.torque_report(model, traj)


def _drive(name):
    return np.array(DRIVES[name], dtype=float)


def test_inertial_term_is_b_qdd_plus_rotor_inertia(case):
    pair, _, traj, r = case
    b = pair.mass_matrix(traj.q)
    armature = _drive("gear_ratio") ** 2 * _drive("rotor_inertia")  # N² I_m
    expected = np.einsum("sij,sj->si", b, traj.qdd) + armature * traj.qdd
    close(r.terms["inertial"], expected, rtol=1e-10, scale=1e-10)


def test_coriolis_term_is_c_qd(case):
    pair, _, traj, r = case
    c = pair.per_sample(pin.computeCoriolisMatrix, traj.q, traj.qd)
    close(r.terms["coriolis"], np.einsum("sij,sj->si", c, traj.qd), rtol=1e-10, scale=1e-10)


def test_gravity_term_is_g(case):
    pair, _, traj, r = case
    g = pair.per_sample(pin.computeGeneralizedGravity, traj.q)
    close(r.terms["gravity"], g, rtol=1e-10, scale=1e-10)


def test_friction_and_spring_terms_follow_the_stated_law(case):
    _, _, traj, r = case
    qd = traj.qd
    assert np.any(qd == 0.0) or traj.description.startswith("ellipse")  # rest at the ends
    coulomb = np.where(qd > 0, _drive("coulomb_pos"), np.where(qd < 0, -_drive("coulomb_neg"), 0))
    np.testing.assert_allclose(
        r.terms["friction"], _drive("viscous") * qd + coulomb, rtol=1e-14, atol=1e-14
    )
    spring = _drive("stiffness") * (traj.q - _drive("rest"))
    np.testing.assert_allclose(r.terms["spring"], spring, rtol=1e-14, atol=1e-14)


def test_total_is_pinocchio_rnea_plus_the_drives(case):
    pair, _, traj, r = case
    rigid = pair.per_sample(pin.rnea, traj.q, traj.qd, traj.qdd)
    qd = traj.qd
    drives = (
        _drive("gear_ratio") ** 2 * _drive("rotor_inertia") * traj.qdd
        + _drive("viscous") * qd
        + np.where(qd > 0, _drive("coulomb_pos"), np.where(qd < 0, -_drive("coulomb_neg"), 0))
        + _drive("stiffness") * (traj.q - _drive("rest"))
    )
    close(r.tau, rigid + drives, rtol=1e-10, scale=1e-10)
    close(sum(r.terms.values()), r.tau, rtol=1e-12, scale=1e-12)
    np.testing.assert_allclose(r.motor_tau, r.tau / _drive("gear_ratio"), rtol=1e-15, atol=0)


def _trapezoid(y, t):
    """∫ y dt over the samples, (N, n) -> (n,): Σ (y_k + y_k+1) / 2 (t_k+1 − t_k)."""
    return np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)[:, None], axis=0)


def test_summary_against_numpy_on_the_report_arrays(case):
    _, _, traj, r = case
    tau, motor, qd, t = r.tau, r.motor_tau, r.qd, r.t
    np.testing.assert_array_equal(t, traj.t)
    np.testing.assert_array_equal(qd, traj.qd)
    n_ratio = _drive("gear_ratio")
    expected = {
        "peak_torque": np.max(np.abs(tau), axis=0),
        "rms_torque": np.sqrt(np.mean(tau**2, axis=0)),
        "peak_motor_torque": np.max(np.abs(motor), axis=0),
        "rms_motor_torque": np.sqrt(np.mean(motor**2, axis=0)),
        "peak_speed": np.max(np.abs(qd), axis=0),
        "peak_motor_speed": np.max(np.abs(n_ratio * qd), axis=0),
        "peak_power": np.max(np.abs(tau * qd), axis=0),
        # The joint motion is at rest at both ends, where the trapezoid equals a rectangle
        # rule; the ellipse (power non-zero at the ends) tells them apart.
        "energy": _trapezoid(np.abs(tau * qd), t),
        # ur5_robot.urdf: effort 150, 150, 150, 28, 28, 28 N m; velocity 3.15 x 3, 3.2 x 3.
        "torque_utilisation": np.max(np.abs(tau), axis=0) / [150, 150, 150, 28, 28, 28],
        "speed_utilisation": np.max(np.abs(qd), axis=0) / [3.15, 3.15, 3.15, 3.2, 3.2, 3.2],
    }
    for name, want in expected.items():
        np.testing.assert_allclose(getattr(r, name), want, rtol=1e-12, atol=0, err_msg=name)
    assert np.all(r.energy > 0) and np.all(r.peak_power > 0)
