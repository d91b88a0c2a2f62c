"""Kinematics of real URDFs against Pinocchio (the project's acceptance oracle).

Panda, UR5 and Kinova from example-robot-data 6.0, loaded by ``robodyn.load_urdf`` and
by ``pinocchio.buildModelFromUrdf`` (Pinocchio 4.1). On ``BATCH`` random configurations
(>= 100 with the JIT on; inside the joint limits where finite, else in [-π, π]), each
robodyn quantity comes from ONE batched call and must equal Pinocchio's to 1e-12
(absolute):

- body poses ``forward_kinematics`` vs ``data.oMi``;
- ``frame_pose`` of every URDF link vs ``data.oMf`` of Pinocchio's BODY frame of that name;
- ``jacobian`` with reference world / local / spatial vs ``getFrameJacobian`` with
  LOCAL_WORLD_ALIGNED / LOCAL / WORLD, at the frame origin and at a point offset;
- ``com_jacobians`` and ``center_of_mass`` vs Pinocchio (see ``test_com_jacobians``).

Index maps: robodyn joint i is Pinocchio's joint of the same name. Kinova's continuous
joints are one angle θ in robodyn and two coordinates (cos θ, sin θ) in Pinocchio
(nq = 9, nv = 6), so configurations are converted with each Pinocchio joint's
``idx_q`` / ``nq`` and Jacobian columns are matched by ``idx_v``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

import robodyn
from conftest import BATCH, JIT_DISABLED
from robodyn._validate import PARALLEL_THRESHOLD

pin = pytest.importorskip("pinocchio")

ROBOTS = ("panda", "ur5", "kinova")
ATOL = 1e-12
# An offset point (m), given in each frame's own axes, for the Jacobian of a point.
POINT = np.array([0.07, -0.11, 0.23])
REFERENCES = {
    "world": pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
    "local": pin.ReferenceFrame.LOCAL,
    "spatial": pin.ReferenceFrame.WORLD,
}


@dataclass
class Case:
    model: robodyn.Model
    pin_model: object  # pinocchio.Model with extra OP frames (point offsets, body CoMs)
    datas: list  # one pinocchio.Data per sample, kinematics and Jacobians computed
    q: np.ndarray  # (BATCH, n) robodyn configurations
    pin_q: np.ndarray  # (BATCH, nq) the same configurations for Pinocchio
    joint_ids: list  # Pinocchio joint id of robodyn joint i
    cols: np.ndarray  # (n,) Pinocchio velocity column of robodyn joint i
    point_frames: dict  # link name -> Pinocchio frame id of the link frame moved by POINT
    com_frames: list  # robodyn joint i -> Pinocchio frame id at its body's CoM


def _random_q(model, count, rng):
    lo = np.where(np.isfinite(model.q_min), model.q_min, -np.pi)
    hi = np.where(np.isfinite(model.q_max), model.q_max, np.pi)
    return rng.uniform(lo, hi, size=(count, model.n))


@pytest.fixture(scope="module", params=ROBOTS)
def case(request, example_urdf):
    path = str(example_urdf(request.param))
    model = robodyn.load_urdf(path)
    pm = pin.buildModelFromUrdf(path)
    assert pm.njoints - 1 == model.n and pm.nv == model.n
    joint_ids = [pm.getJointId(nm) for nm in model.joint_names]
    assert sorted(joint_ids) == list(range(1, pm.njoints))
    cols = np.array([pm.joints[j].idx_v for j in joint_ids])

    # Extra frames, added before any Data exists: each link frame moved by POINT (in its
    # own axes), and a frame at each body's CoM (Pinocchio's inertia lever) with the
    # body's axes. append_inertia=False: the frames carry no mass.
    point_frames = {}
    for name in model.frame_names:
        fid = pm.getFrameId(name, pin.FrameType.BODY)
        f = pm.frames[fid]
        placement = f.placement * pin.SE3(np.eye(3), POINT)
        point_frames[name] = pm.addFrame(
            pin.Frame(f"{name}@point", f.parentJoint, fid, placement, pin.FrameType.OP_FRAME),
            False,
        )
    com_frames = []
    for nm, j in zip(model.joint_names, joint_ids, strict=True):
        placement = pin.SE3(np.eye(3), pm.inertias[j].lever)
        parent = pm.getFrameId(nm, pin.FrameType.JOINT)
        com_frames.append(
            pm.addFrame(
                pin.Frame(f"{nm}@com", j, parent, placement, pin.FrameType.OP_FRAME), False
            )
        )

    rng = np.random.default_rng(20261212)
    q = _random_q(model, BATCH, rng)
    pin_q = np.zeros((BATCH, pm.nq))
    for i, j in enumerate(joint_ids):
        a, nq = pm.joints[j].idx_q, pm.joints[j].nq
        if nq == 1:
            pin_q[:, a] = q[:, i]
        else:  # continuous joint: (cos θ, sin θ)
            assert nq == 2
            pin_q[:, a] = np.cos(q[:, i])
            pin_q[:, a + 1] = np.sin(q[:, i])
    datas = []
    for s in range(BATCH):
        data = pm.createData()
        pin.computeJointJacobians(pm, data, pin_q[s])  # also runs forward kinematics
        pin.updateFramePlacements(pm, data)
        datas.append(data)
    return Case(model, pm, datas, q, pin_q, joint_ids, cols, point_frames, com_frames)


@pytest.mark.skipif(JIT_DISABLED, reason="a parallel-size batch through plain Python")
def test_parallel_batch_vs_pinocchio(case):
    """The states repeated to a batch past PARALLEL_THRESHOLD (the prange kernels): body
    poses and every link's pose still equal Pinocchio's oMi / oMf."""
    reps = PARALLEL_THRESHOLD // BATCH + 1
    q = np.tile(case.q, (reps, 1))
    assert q.shape[0] >= PARALLEL_THRESHOLD
    oMi = np.array([[d.oMi[j].homogeneous for j in case.joint_ids] for d in case.datas])
    poses = robodyn.forward_kinematics(case.model, q)
    np.testing.assert_allclose(poses, np.tile(oMi, (reps, 1, 1, 1)), rtol=0, atol=ATOL)
    pm = case.pin_model
    for name in case.model.frame_names:
        fid = pm.getFrameId(name, pin.FrameType.BODY)
        oMf = np.array([d.oMf[fid].homogeneous for d in case.datas])
        pose = robodyn.frame_pose(case.model, q, name)
        np.testing.assert_allclose(pose, np.tile(oMf, (reps, 1, 1)), rtol=0, atol=ATOL)


def test_configuration_map_through_pinocchio(case):
    """The test's q -> Pinocchio map, checked by Pinocchio itself: ``pin.difference``
    from the neutral configuration gives back every robodyn joint value (a continuous
    joint's (cos θ, sin θ) decodes to θ in (−π, π], where the states are drawn)."""
    pm = case.pin_model
    neutral = pin.neutral(pm)
    back = np.array([pin.difference(pm, neutral, qs) for qs in case.pin_q])
    np.testing.assert_allclose(back[:, case.cols], case.q, rtol=0, atol=1e-12)


def test_forward_kinematics(case):
    poses = robodyn.forward_kinematics(case.model, case.q)  # (BATCH, n, 4, 4)
    assert poses.shape == (BATCH, case.model.n, 4, 4)
    expected = np.array([[d.oMi[j].homogeneous for j in case.joint_ids] for d in case.datas])
    np.testing.assert_allclose(poses, expected, rtol=0, atol=ATOL)


def test_frame_pose_of_every_link(case):
    pm = case.pin_model
    for name in case.model.frame_names:
        fid = pm.getFrameId(name, pin.FrameType.BODY)
        pose = robodyn.frame_pose(case.model, case.q, name)  # (BATCH, 4, 4)
        expected = np.array([d.oMf[fid].homogeneous for d in case.datas])
        np.testing.assert_allclose(pose, expected, rtol=0, atol=ATOL, err_msg=name)


@pytest.mark.parametrize("reference", sorted(REFERENCES))
def test_frame_jacobians(case, reference):
    pm, ref = case.pin_model, REFERENCES[reference]
    for name in case.model.frame_names:
        fid = pm.getFrameId(name, pin.FrameType.BODY)
        jac = robodyn.jacobian(case.model, case.q, name, reference=reference)  # (BATCH, 6, n)
        expected = np.array(
            [pin.getFrameJacobian(pm, d, fid, ref)[:, case.cols] for d in case.datas]
        )
        np.testing.assert_allclose(jac, expected, rtol=0, atol=ATOL, err_msg=name)


@pytest.mark.parametrize("reference", sorted(REFERENCES))
def test_point_jacobians(case, reference):
    """A point given in a frame's axes = Pinocchio's Jacobian of a frame moved there.

    For "world" and "local" the linear rows are the point's velocity (in base resp.
    frame axes); for "spatial" the point does not matter (the body's velocity at the
    base origin), which the comparison with the moved frame also checks.
    """
    pm, ref = case.pin_model, REFERENCES[reference]
    for name in case.model.frame_names:
        fid = case.point_frames[name]
        jac = robodyn.jacobian(case.model, case.q, name, point=POINT, reference=reference)
        expected = np.array(
            [pin.getFrameJacobian(pm, d, fid, ref)[:, case.cols] for d in case.datas]
        )
        np.testing.assert_allclose(jac, expected, rtol=0, atol=ATOL, err_msg=name)


def test_point_jacobian_by_twist_transport(case):
    """The same point Jacobian from the frame's own one: v_p = v_o + ω × (R_f p)."""
    pm = case.pin_model
    name = case.model.frame_names[-1]
    fid = pm.getFrameId(name, pin.FrameType.BODY)
    jac = robodyn.jacobian(case.model, case.q, name, point=POINT, reference="world")
    for s, d in enumerate(case.datas):
        j_o = pin.getFrameJacobian(pm, d, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        r = d.oMf[fid].rotation @ POINT
        expected = j_o.copy()
        expected[:3] += np.cross(j_o[3:].T, r).T
        np.testing.assert_allclose(jac[s], expected[:, case.cols], rtol=0, atol=ATOL)


def test_com_jacobians(case):
    """Per-body CoM Jacobians vs Pinocchio's Jacobian of a frame placed at the CoM.

    Method: for body i, a Pinocchio OP frame is added on joint i at the body's CoM
    (``model.inertias[i].lever``) with the body's axes; its LOCAL_WORLD_ALIGNED
    Jacobian is the CoM's linear velocity over the body's angular velocity, both in
    base axes — exactly robodyn's ``com_jacobians[..., i, :, :]``. Pinocchio places the
    frame itself, so this also checks robodyn's merged CoM. As a second, aggregate check
    Σ m_i J_p^i / M must be Pinocchio's ``jacobianCenterOfMass``.
    """
    pm, m = case.pin_model, case.model
    jac = robodyn.com_jacobians(m, case.q)  # (BATCH, n, 6, n)
    assert jac.shape == (BATCH, m.n, 6, m.n)
    lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    expected = np.array(
        [
            [pin.getFrameJacobian(pm, d, f, lwa)[:, case.cols] for f in case.com_frames]
            for d in case.datas
        ]
    )
    np.testing.assert_allclose(jac, expected, rtol=0, atol=ATOL)
    total = np.einsum("i,sirc->src", m.mass, jac[:, :, :3, :]) / m.mass.sum()
    data = pm.createData()
    for s in range(BATCH):
        j_com = pin.jacobianCenterOfMass(pm, data, case.pin_q[s])
        np.testing.assert_allclose(total[s], j_com[:, case.cols], rtol=0, atol=ATOL)


def test_center_of_mass(case):
    """Both exclude the base (Pinocchio's "universe" body, robodyn's dropped links)."""
    com = robodyn.center_of_mass(case.model, case.q)  # (BATCH, 3)
    data = case.pin_model.createData()
    expected = np.array([pin.centerOfMass(case.pin_model, data, qs) for qs in case.pin_q])
    np.testing.assert_allclose(com, expected, rtol=0, atol=ATOL)
