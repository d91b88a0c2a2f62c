"""Forward kinematics, frame poses, Jacobians and the CoM: closed forms, finite
differences, an independent NumPy composition, and the batch contract."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import robodyn
from conftest import BATCH, JIT_DISABLED
from random_models import random_model
from robodyn.spatial import axis_angle, transform

SHAPES = [(3, True), (6, False), (8, True), (12, True)]  # (n, tree)


def reference_poses(model, q):
    """Body poses (n, 4, 4) by plain NumPy composition (independent of the kernels)."""
    out = np.empty((model.n, 4, 4))
    for j in range(model.n):
        if model.kind[j] == robodyn.REVOLUTE:
            motion = transform(axis_angle(model.axis[j], q[j]))
        else:
            motion = transform(position=model.axis[j] * q[j])
        local = model.placement[j] @ motion
        p = model.parent[j]
        out[j] = local if p < 0 else out[p] @ local
    return out


@pytest.fixture(params=SHAPES, ids=[f"n{n}-{'tree' if t else 'chain'}" for n, t in SHAPES])
def model(request, rng):
    n, tree = request.param
    return random_model(rng, n, tree=tree)


def test_forward_kinematics_matches_numpy_composition(model, rng):
    q = rng.uniform(-3, 3, size=(BATCH, model.n))
    poses = robodyn.forward_kinematics(model, q)
    assert poses.shape == (BATCH, model.n, 4, 4)
    for s in range(BATCH):
        np.testing.assert_allclose(poses[s], reference_poses(model, q[s]), rtol=0, atol=1e-13)


def test_frame_pose_is_body_pose_times_placement(model, rng):
    q = rng.uniform(-3, 3, size=(BATCH, model.n))
    poses = robodyn.forward_kinematics(model, q)
    for k, name in enumerate(model.frame_names):
        t = robodyn.frame_pose(model, q, name)
        expect = poses[:, model.frame_parent[k]] @ model.frame_placement[k]
        np.testing.assert_allclose(t, expect, rtol=0, atol=1e-13)
    np.testing.assert_array_equal(
        robodyn.frame_pose(model, q, "tool"),
        robodyn.frame_pose(model, q, model.frame_index("tool")),
    )


def _fd_twist(model, q, frame, point, h=1e-6):
    """Central-difference Jacobian (6, n) of ``point`` on ``frame``, base axes at the point."""
    j = np.empty((6, model.n))
    for i in range(model.n):
        dq = np.zeros(model.n)
        dq[i] = h
        tp = robodyn.frame_pose(model, q + dq, frame)
        tm = robodyn.frame_pose(model, q - dq, frame)
        j[:3, i] = ((tp[:3, :3] @ point + tp[:3, 3]) - (tm[:3, :3] @ point + tm[:3, 3])) / (2 * h)
        w = (tp[:3, :3] - tm[:3, :3]) / (2 * h) @ robodyn.frame_pose(model, q, frame)[:3, :3].T
        j[3:, i] = [w[2, 1], w[0, 2], w[1, 0]]
    return j


@pytest.mark.parametrize("reference", ["world", "local", "spatial"])
def test_jacobian_matches_finite_differences(model, rng, reference):
    point = rng.uniform(-0.2, 0.2, size=3)
    q = rng.uniform(-3, 3, size=(min(BATCH, 16), model.n))
    jac = robodyn.jacobian(model, q, "tool", point=point, reference=reference)
    for s in range(q.shape[0]):
        fd = _fd_twist(model, q[s], "tool", point)
        t = robodyn.frame_pose(model, q[s], "tool")
        p = t[:3, :3] @ point + t[:3, 3]
        if reference == "local":
            fd = np.vstack([t[:3, :3].T @ fd[:3], t[:3, :3].T @ fd[3:]])
        elif reference == "spatial":
            fd[:3] -= np.cross(fd[3:].T, p).T  # v_O = v_p + ω × (O − p)
        np.testing.assert_allclose(jac[s], fd, rtol=0, atol=1e-8)


def test_jacobian_columns_of_other_branches_are_zero(rng):
    model = random_model(rng, 10, tree=True)
    q = rng.uniform(-3, 3, size=(4, model.n))
    k = model.frame_index("tool")
    support = set()
    j = model.frame_parent[k]
    while j >= 0:
        support.add(int(j))
        j = model.parent[j]
    jac = robodyn.jacobian(model, q, "tool")
    for i in range(model.n):
        if i not in support:
            np.testing.assert_array_equal(jac[..., i], 0.0)


def test_frame_on_base_is_fixed_with_zero_jacobian(rng):
    b = robodyn.ModelBuilder("one")
    b.add_joint("j", mass=1.0, inertia=np.eye(3) * 0.01)
    t = transform(axis_angle([0, 0, 1], 0.3), [1.0, 2.0, 3.0])
    b.add_frame("fixed", parent=None, placement=t)
    model = b.build()
    q = rng.uniform(-3, 3, size=(5, 1))
    np.testing.assert_array_equal(
        robodyn.frame_pose(model, q, "fixed"), np.broadcast_to(t, (5, 4, 4))
    )
    np.testing.assert_array_equal(robodyn.jacobian(model, q, "fixed"), 0.0)


def test_com_jacobians_equal_point_jacobians_at_each_com(model, rng):
    q = rng.uniform(-3, 3, size=(min(BATCH, 16), model.n))
    jc = robodyn.com_jacobians(model, q)
    assert jc.shape == (q.shape[0], model.n, 6, model.n)
    for i in range(model.n):
        ji = robodyn.jacobian(model, q, f"body{i}", point=model.com[i])
        np.testing.assert_allclose(jc[:, i], ji, rtol=0, atol=1e-14)


def test_center_of_mass_is_mass_weighted_mean(model, rng):
    q = rng.uniform(-3, 3, size=(BATCH, model.n))
    poses = robodyn.forward_kinematics(model, q)
    coms = np.einsum("sjab,jb->sja", poses[..., :3, :3], model.com) + poses[..., :3, 3]
    expect = np.einsum("j,sja->sa", model.mass, coms) / model.mass.sum()
    np.testing.assert_allclose(robodyn.center_of_mass(model, q), expect, rtol=0, atol=1e-14)


def test_planar_3r_closed_form():
    """Lecture 003, forward kinematic equations of the planar 3R arm."""
    lengths = (0.9, 0.6, 0.35)
    model = robodyn.from_dh([robodyn.DHLink(a=x) for x in lengths], name="planar3r")
    rng = np.random.default_rng(3)
    q = rng.uniform(-np.pi, np.pi, size=(max(BATCH, 100), 3))
    t = robodyn.frame_pose(model, q, "tool")
    l1, l2, l3 = lengths
    c1, c12, c123 = np.cos(q[:, 0]), np.cos(q[:, 0] + q[:, 1]), np.cos(q.sum(axis=1))
    s1, s12, s123 = np.sin(q[:, 0]), np.sin(q[:, 0] + q[:, 1]), np.sin(q.sum(axis=1))
    np.testing.assert_allclose(t[:, 0, 3], l1 * c1 + l2 * c12 + l3 * c123, rtol=0, atol=1e-12)
    np.testing.assert_allclose(t[:, 1, 3], l1 * s1 + l2 * s12 + l3 * s123, rtol=0, atol=1e-12)
    # The tool's orientation Rz(θ1 + θ2 + θ3), compared as matrices (an angle through
    # cos Δ ≈ 1 at 1e-12 would miss errors below 1.4e-6 rad).
    rz = np.zeros((q.shape[0], 3, 3))
    rz[:, 0, 0], rz[:, 0, 1], rz[:, 1, 0], rz[:, 1, 1] = c123, -s123, s123, c123
    rz[:, 2, 2] = 1.0
    np.testing.assert_allclose(t[:, :3, :3], rz, rtol=0, atol=1e-12)


# --- the batch contract, over every kinematic function ----------------------------

FUNCTIONS = {
    "forward_kinematics": lambda m, q: robodyn.forward_kinematics(m, q),
    "frame_pose": lambda m, q: robodyn.frame_pose(m, q, "tool"),
    "jacobian_world": lambda m, q: robodyn.jacobian(m, q, "tool"),
    "jacobian_local": lambda m, q: robodyn.jacobian(m, q, "tool", reference="local"),
    "jacobian_spatial": lambda m, q: robodyn.jacobian(m, q, "tool", reference="spatial"),
    "com_jacobians": lambda m, q: robodyn.com_jacobians(m, q),
    "center_of_mass": lambda m, q: robodyn.center_of_mass(m, q),
}


@pytest.mark.parametrize("name", FUNCTIONS)
def test_batch_contract(name, rng):
    f = FUNCTIONS[name]
    model = random_model(rng, 7, tree=True)
    # Large enough to take the parallel path (robodyn._validate.PARALLEL_THRESHOLD).
    count = 8 if JIT_DISABLED else 600
    q = rng.uniform(-3, 3, size=(count, model.n))
    q_copy = q.copy()
    batch = f(model, q)
    np.testing.assert_array_equal(q, q_copy)  # inputs are not mutated
    single = np.stack([f(model, qi) for qi in q])
    np.testing.assert_array_equal(batch, single)
    assert f(model, q[0]).shape == batch.shape[1:]
    double = f(model, q[:6].reshape(2, 3, model.n))
    assert double.shape == (2, 3, *batch.shape[1:])
    np.testing.assert_array_equal(double.reshape(6, *batch.shape[1:]), batch[:6])
    # Non-contiguous and integer input are accepted.
    np.testing.assert_array_equal(f(model, np.asfortranarray(q[:5])), batch[:5])
    assert np.all(np.isfinite(f(model, np.zeros(model.n, dtype=int))))


@pytest.mark.parametrize("name", FUNCTIONS)
def test_shape_errors_name_the_argument(name, rng):
    model = random_model(rng, 4)
    f = FUNCTIONS[name]
    with pytest.raises(
        ValueError, match=r"q must have shape \(4,\) or \(\.\.\., 4\).*got shape \(3,\)"
    ):
        f(model, np.zeros(3))
    with pytest.raises(ValueError, match=r"got shape \(\)"):
        f(model, 0.0)
    with pytest.raises(ValueError, match="non-finite"):
        f(model, [0.0, np.nan, 0.0, 0.0])


def test_bad_frame_and_reference_are_named(rng):
    model = random_model(rng, 3)
    with pytest.raises(ValueError, match="no frame 'flange'.*tool"):
        robodyn.frame_pose(model, np.zeros(3), "flange")
    with pytest.raises(ValueError, match="reference must be one of"):
        robodyn.jacobian(model, np.zeros(3), "tool", reference="LOCAL")
    with pytest.raises(ValueError, match=r"point must have shape \(3,\)"):
        robodyn.jacobian(model, np.zeros(3), "tool", point=[0, 0])
    with pytest.raises(ValueError, match="index in 0..3"):
        robodyn.jacobian(model, np.zeros(3), 99)


@pytest.mark.skipif(JIT_DISABLED, reason="10^5 samples through the plain-Python kernels")
def test_hundred_thousand_configurations_in_one_call(rng):
    model = random_model(rng, 7)
    q = rng.uniform(-3, 3, size=(100_000, model.n))
    poses = robodyn.forward_kinematics(model, q)
    assert poses.shape == (100_000, 7, 4, 4)
    for s in rng.integers(0, 100_000, size=20):
        np.testing.assert_allclose(poses[s], reference_poses(model, q[s]), rtol=0, atol=1e-13)


def test_a_urdf_without_moving_joints_is_refused():
    """A URDF of fixed joints only (a sensor mount) is not a robodyn model (issue 11,
    item 4): the reader refuses it, naming the file."""
    with pytest.raises(robodyn.ModelError, match=r"^<string>: no moving joint"):
        robodyn.load_urdf(
            "<robot name='mount'><link name='a'/><link name='b'/><joint name='f' type='fixed'>"
            "<parent link='a'/><child link='b'/><origin xyz='1 0 0'/></joint></robot>"
        )


@settings(max_examples=40 if not JIT_DISABLED else 8, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 12),
    tree=st.booleans(),
    reference=st.sampled_from(["world", "local", "spatial"]),
)
def test_jacobian_property_over_random_trees(seed, n, tree, reference):
    """Hypothesis: for any tree up to 12 joints, J q̇ is the twist of the frame."""
    rng = np.random.default_rng(seed)
    model = random_model(rng, n, tree=tree)
    q = rng.uniform(-np.pi, np.pi, size=n)
    fd = _fd_twist(model, q, "tool", np.zeros(3))
    t = robodyn.frame_pose(model, q, "tool")
    if reference == "local":
        fd = np.vstack([t[:3, :3].T @ fd[:3], t[:3, :3].T @ fd[3:]])
    elif reference == "spatial":
        fd[:3] -= np.cross(fd[3:].T, t[:3, 3]).T
    jac = robodyn.jacobian(model, q, "tool", reference=reference)
    np.testing.assert_allclose(jac, fd, rtol=0, atol=1e-7)
