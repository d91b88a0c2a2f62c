"""``with_payload`` / ``Payload`` against Pinocchio 4.1 with the load appended as a body.

The load (a mass, a CoM offset and a full inertia about its CoM, in the frame's axes) is
appended to Pinocchio's model with ``Model.appendBodyToJoint`` on the frame's parent
joint at the frame's placement (both read from Pinocchio's own model of the URDF), and
robodyn's model with the payload is compared on ``pin.rnea`` (with gravity) and
``pin.crba``, on the UR5 and Panda URDFs of example-robot-data 6.0.
"""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from pin_oracle import close, load_pair

pin = pytest.importorskip("pinocchio")

MASS = 2.3  # kg
COM = np.array([0.012, -0.021, 0.053])  # m, in the frame's coordinates
# About the load's CoM, frame axes (kg m²): symmetric, positive definite, and the
# principal moments satisfy the triangle inequality (a box-like body, turned).
INERTIA = np.array([[0.011, 0.0012, -0.0007], [0.0012, 0.009, 0.0004], [-0.0007, 0.0004, 0.006]])
ROBOTS = {"ur5": "tool0", "panda": "panda_hand"}


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def loaded(request, example_urdf):
    """(pair, frame, robodyn model with the payload, Pinocchio model with the body)."""
    pair = load_pair(pin, example_urdf(request.param))
    frame = ROBOTS[request.param]
    heavy = robodyn.with_payload(pair.model, MASS, com=COM, inertia=INERTIA, frame=frame)
    pm = pin.Model(pair.pin_model)
    f = pm.frames[pm.getFrameId(frame)]
    pm.appendBodyToJoint(f.parentJoint, pin.Inertia(MASS, COM, INERTIA), f.placement)
    return pair, frame, heavy, pm


def _states(model, count=64, seed=11):
    rng = np.random.default_rng(seed)
    q = rng.uniform(model.q_min, model.q_max, size=(count, model.n))
    qd, qdd = rng.uniform(-2.0, 2.0, size=(2, count, model.n))
    return q, qd, qdd


def test_payload_inverse_dynamics_vs_appended_body(loaded):
    pair, _, heavy, pm = loaded
    q, qd, qdd = _states(heavy)
    tau = robodyn.inverse_dynamics(heavy, q, qd, qdd, actuators=False)
    close(tau, pair.per_sample(pin.rnea, q, qd, qdd, pin_model=pm), rtol=1e-10, scale=1e-10)
    # The load changes the torques (the comparison is not vacuous).
    bare = robodyn.inverse_dynamics(pair.model, q, qd, qdd, actuators=False)
    assert np.abs(tau - bare).max() > 1.0


def test_payload_mass_matrix_vs_appended_body(loaded):
    pair, _, heavy, pm = loaded
    q, _, _ = _states(heavy)
    b = robodyn.mass_matrix(heavy, q, actuators=False)
    close(b, pair.mass_matrix(q, pin_model=pm), rtol=1e-10, scale=1e-12)


def test_payload_object_in_the_report_vs_appended_body(loaded):
    """``torque_report(..., payload=Payload(m, com, inertia, frame))``: its gravity and
    inertial terms are Pinocchio's G and B q̈ of the model with the body appended."""
    pair, frame, _, pm = loaded
    lo, hi = np.maximum(pair.model.q_min, -2.0), np.minimum(pair.model.q_max, 2.0)
    amplitude = np.minimum(0.3, 0.25 * (hi - lo))  # inside the limits (Panda fingers 4 cm)
    traj = robodyn.trajectory.sinusoid(amplitude, 1.0, 0.5, 100, offset=0.5 * (lo + hi))
    payload = robodyn.Payload(MASS, com=tuple(COM), inertia=INERTIA, frame=frame)
    r = robodyn.torque_report(pair.model, traj, payload=payload)
    g = pair.per_sample(pin.computeGeneralizedGravity, traj.q, pin_model=pm)
    close(r.terms["gravity"], g, rtol=1e-10, scale=1e-10)
    b = pair.mass_matrix(traj.q, pin_model=pm)
    close(r.terms["inertial"], np.einsum("sij,sj->si", b, traj.qdd), rtol=1e-10, scale=1e-10)
