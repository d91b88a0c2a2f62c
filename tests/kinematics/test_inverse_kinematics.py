"""Inverse kinematics: reachable random targets on real robots, checked independently
with ``frame_pose``; joint limits; position-only targets; unreachable targets; the batch
contract; determinism; the rotation logarithm near 0 and π.

Targets are forward kinematics of random joint values drawn inside the limits, so every
target is reachable by construction; the solver starts from its default ``q0``.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import robodyn
from conftest import JIT_DISABLED
from random_models import random_model
from robodyn.kinematics._ik_kernels import _log3
from robodyn.kinematics.inverse import REASONS, IKResult, inverse_kinematics
from robodyn.spatial import rot_z, transform

N_TARGETS = 30 if JIT_DISABLED else 1000
POSE_TOL = 1e-9  # m and rad, checked with frame_pose (the solver's own tol is 1e-12)
FAILED = set(REASONS) - {"converged"}


def pose_errors(model, q, frame, target):
    """Position (m) and rotation (rad) errors of frame at q against target, independently.

    The angle of R_d Rᵀ comes from the Frobenius distance ‖R_d − R‖_F = 2√2 sin(θ/2),
    which (unlike arccos of the trace) is accurate near θ = 0.
    """
    t = robodyn.frame_pose(model, q, frame)
    dp = np.linalg.norm(t[..., :3, 3] - target[..., :3, 3], axis=-1)
    fro = np.linalg.norm(t[..., :3, :3] - target[..., :3, :3], axis=(-2, -1))
    dr = 2.0 * np.arcsin(np.minimum(1.0, fro / (2.0 * np.sqrt(2.0))))
    return dp, dr


def within_limits(model, q):
    return bool(np.all((q >= model.q_min) & (q <= model.q_max)))


def random_targets(model, frame, rng, count):
    q = rng.uniform(model.q_min, model.q_max, size=(count, model.n))
    return q, robodyn.frame_pose(model, q, frame)


ROBOTS = {
    "puma560": lambda urdf: (robodyn.models.load("puma560"), "tool"),
    "panda": lambda urdf: (robodyn.models.load("panda"), "tool"),
    "ur5": lambda urdf: (robodyn.models.load("ur5"), "tool"),
    "panda_urdf": lambda urdf: (robodyn.load_urdf(urdf("panda")), "panda_hand"),
}


@pytest.fixture(params=list(ROBOTS))
def robot(request, example_urdf):
    return ROBOTS[request.param](example_urdf)


def test_reachable_targets_are_solved_in_one_batched_call(robot, rng):
    model, frame = robot
    _, targets = random_targets(model, frame, rng, N_TARGETS)
    res = inverse_kinematics(model, targets, frame)
    assert isinstance(res, IKResult)
    assert res.q.shape == (N_TARGETS, model.n)
    assert res.success.shape == res.reason.shape == res.iterations.shape == (N_TARGETS,)
    # Joint limits hold for every target, solved or not.
    assert within_limits(model, res.q)
    ok = res.success
    assert ok.mean() >= 0.99, f"success rate {ok.mean():.3f}, reasons {set(res.reason[~ok])}"
    assert set(res.reason[ok]) == {"converged"}
    assert set(res.reason[~ok]) <= FAILED
    dp, dr = pose_errors(model, res.q, frame, targets)
    assert dp[ok].max() < POSE_TOL
    assert dr[ok].max() < POSE_TOL
    np.testing.assert_array_less(res.residual[ok], 1e-12 * (1 + 1e-9))
    # The reported errors are the independently measured ones.
    np.testing.assert_allclose(res.position_error, dp, rtol=0, atol=1e-12)
    np.testing.assert_allclose(res.rotation_error, dr, rtol=0, atol=1e-12)


def test_position_only_on_a_redundant_arm(rng):
    model = robodyn.models.load("panda")  # 7 joints, 3 task rows
    _, targets = random_targets(model, "tool", rng, N_TARGETS)
    res = inverse_kinematics(model, targets, "tool", position_only=True)
    assert res.success.mean() >= 0.99
    assert within_limits(model, res.q)
    dp, dr = pose_errors(model, res.q, "tool", targets)
    assert dp[res.success].max() < POSE_TOL
    np.testing.assert_allclose(res.residual, res.position_error, rtol=0, atol=1e-15)
    # The orientation is free: a redundant arm lands far from the drawn one in general.
    assert np.median(dr) > 1e-3
    # The rotation block is neither used nor checked: garbage there changes nothing.
    junk = targets.copy()
    junk[:, :3, :3] = 7.0
    again = inverse_kinematics(model, junk, "tool", position_only=True)
    np.testing.assert_array_equal(again.q, res.q)


def test_unreachable_target_fails_with_a_reason_inside_the_limits():
    model = robodyn.models.load("puma560")  # reach about 0.9 m
    target = transform(position=[10.0, 0.0, 0.0])
    res = inverse_kinematics(model, target, "tool", restarts=3)
    assert res.q.shape == (6,)
    assert res.success.shape == ()
    assert not res.success
    assert str(res.reason) in FAILED
    assert within_limits(model, res.q)
    assert res.position_error > 9.0
    assert res.residual > 9.0


def _one_joint_arm(q_min=-1.0, q_max=1.0):
    """A 1-DoF arm: joint about z, tool 1 m along x (closed form: p = (cos q, sin q, 0))."""
    b = robodyn.ModelBuilder("one_joint")
    b.add_joint("j", axis=(0, 0, 1), mass=1.0, com=(0.5, 0, 0), q_min=q_min, q_max=q_max)
    b.add_frame("tool", parent="j", placement=transform(position=[1.0, 0.0, 0.0]))
    return b.build()


def test_target_beyond_a_joint_limit_stops_at_the_limit():
    model = _one_joint_arm()
    angle = 2.0  # outside [-1, 1]; the closest pose inside is at q = q_max = 1
    target = transform(rot_z(angle), [np.cos(angle), np.sin(angle), 0.0])
    res = inverse_kinematics(model, target, "tool")
    assert not res.success
    assert str(res.reason) == "joint limits"
    assert res.q[0] == 1.0
    free = inverse_kinematics(model, target, "tool", respect_limits=False)
    assert free.success
    np.testing.assert_allclose(free.q, [angle], rtol=0, atol=1e-12)


def test_wrap_unlimited_revolute_joints():
    model = _one_joint_arm(-np.inf, np.inf)
    angle = 3.0
    target = transform(rot_z(angle), [np.cos(angle), np.sin(angle), 0.0])
    q0 = [angle + 2 * np.pi - 0.1]
    plain = inverse_kinematics(model, target, "tool", q0)
    np.testing.assert_allclose(plain.q, [angle + 2 * np.pi], rtol=0, atol=1e-12)
    wrapped = inverse_kinematics(model, target, "tool", q0, wrap=True)
    np.testing.assert_allclose(wrapped.q, [angle], rtol=0, atol=1e-12)


def test_frame_fixed_to_the_base():
    # No joint moves it: the pose it has is solved at once, any other is unreachable.
    model = robodyn.models.load("ur5")
    assert model.frame_parent[model.frame_index("base")] == -1
    here = robodyn.frame_pose(model, np.zeros(6), "base")
    res = inverse_kinematics(model, np.stack([here, transform(position=[0, 0, 1.0])]), "base")
    np.testing.assert_array_equal(res.success, [True, False])
    np.testing.assert_array_equal(res.reason, ["converged", "unreachable"])
    np.testing.assert_array_equal(res.position_error, [0.0, 1.0])


def test_rotation_error_of_pi_at_the_start_converges():
    # q0 differs from a solution only by a half turn of the last joint (about the tool's
    # z axis): the initial rotation error is π, where log3's skew part vanishes.
    model = robodyn.models.load("puma560")
    q_true = np.array([0.3, 0.8, -0.9, 0.4, 0.7, -1.0])
    target = robodyn.frame_pose(model, q_true, "tool")
    q0 = q_true + np.array([0, 0, 0, 0, 0, np.pi])
    _, dr0 = pose_errors(model, q0, "tool", target)
    np.testing.assert_allclose(dr0, np.pi, rtol=0, atol=1e-7)
    # One step from there already turns the wrist (nearly) the whole half turn.
    first = inverse_kinematics(model, target, "tool", q0, max_iterations=1, restarts=0)
    assert first.rotation_error < 0.1
    res = inverse_kinematics(model, target, "tool", q0, restarts=0)
    assert res.success and str(res.reason) == "converged"
    dp, dr = pose_errors(model, res.q, "tool", target)
    assert dp < POSE_TOL and dr < POSE_TOL


def test_log3_matches_scipy_near_zero_generic_and_near_pi(rng):
    axes = rng.normal(size=(40, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.concatenate(
        [
            [0.0, 1e-12, 1e-8, 1e-5, 1e-4, 2e-4],
            rng.uniform(0, np.pi, 20),
            np.pi - np.array([0.2, 0.15, 1e-3, 1e-6, 1e-9, 1e-12, 0.0]),
        ]
    )
    for k, theta in enumerate(angles):
        rv = axes[k % len(axes)] * theta
        m = Rotation.from_rotvec(rv).as_matrix()
        got = np.array(_log3(*m.ravel()))
        if np.pi - theta < 1e-6:  # ±u are both logarithms at π (up to O(π − θ))
            assert abs(np.linalg.norm(got) - theta) < 1e-7
            assert abs(abs(got @ rv) / theta**2 - 1.0) < 1e-7
        else:
            np.testing.assert_allclose(got, rv, rtol=0, atol=1e-13)


@pytest.mark.parametrize(("n", "tree"), [(6, False), (8, False), (8, True)])
def test_any_model_random_chains_and_trees(rng, n, tree):
    # Arbitrary axes, placements and prismatic joints, no limits: the target frame is
    # "tool" (on the last joint, a leaf of the tree, whose other branches do not move it).
    model = random_model(rng, n, tree=tree)
    count = 10 if JIT_DISABLED else 200
    q = rng.uniform(-np.pi, np.pi, size=(count, n))
    targets = robodyn.frame_pose(model, q, "tool")
    res = inverse_kinematics(model, targets, "tool")
    ok = res.success
    assert ok.mean() >= 0.95, f"success rate {ok.mean():.3f}"
    dp, dr = pose_errors(model, res.q, "tool", targets)
    assert dp[ok].max() < POSE_TOL and dr[ok].max() < POSE_TOL


def test_batch_contract_shapes_and_loop_equality(rng):
    model = robodyn.models.load("ur5")
    q, targets = random_targets(model, "tool", rng, 6)
    grid = targets.reshape(2, 3, 4, 4)
    before = grid.copy()
    res = inverse_kinematics(model, grid, "tool")
    np.testing.assert_array_equal(grid, before)  # not mutated
    assert res.q.shape == (2, 3, 6)
    for name in ("success", "residual", "position_error", "rotation_error", "iterations"):
        assert getattr(res, name).shape == (2, 3), name
    assert res.reason.shape == (2, 3)
    assert res.iterations.dtype == np.int64 and res.success.dtype == bool
    flat = inverse_kinematics(model, targets, "tool")
    np.testing.assert_array_equal(res.q.reshape(6, 6), flat.q)
    for s in range(6):  # a batch equals the loop over its targets
        one = inverse_kinematics(model, targets[s], "tool")
        assert one.q.shape == (6,) and one.success.shape == () and one.reason.shape == ()
        np.testing.assert_array_equal(one.q, flat.q[s])
        assert one.iterations == flat.iterations[s] and one.reason == flat.reason[s]
    # q0: one start for all (n,), or one per target (..., n); neither is mutated.
    q0 = np.clip(q + 0.05, model.q_min, model.q_max).reshape(2, 3, 6)
    q0_before = q0.copy()
    per = inverse_kinematics(model, grid, "tool", q0)
    np.testing.assert_array_equal(q0, q0_before)
    assert per.q.shape == (2, 3, 6)
    assert per.success.all()
    common = inverse_kinematics(model, grid, "tool", q0[0, 0])
    assert common.q.shape == (2, 3, 6)
    # A single target with a batch of starts broadcasts to the starts' shape.
    many = inverse_kinematics(model, targets[0], "tool", q0)
    assert many.q.shape == (2, 3, 6)
    # An empty batch.
    empty = inverse_kinematics(model, np.zeros((0, 4, 4)), "tool")
    assert empty.q.shape == (0, 6) and empty.success.shape == (0,)


def test_bad_arguments_raise_value_errors_naming_them(rng):
    model = robodyn.models.load("ur5")
    _, targets = random_targets(model, "tool", rng, 3)
    with pytest.raises(ValueError, match=r"target_pose.*\(4, 4\).*got shape \(4, 3\)"):
        inverse_kinematics(model, np.eye(4)[:, :3], "tool")
    with pytest.raises(ValueError, match=r"target_pose.*got shape \(16,\)"):
        inverse_kinematics(model, np.eye(4).ravel(), "tool")
    with pytest.raises(ValueError, match=r"q0 must have shape \(6,\) or \(\.\.\., 6\)"):
        inverse_kinematics(model, targets, "tool", np.zeros(5))
    with pytest.raises(ValueError, match=r"q0 has leading shape \(2,\) but target_pose has \(3"):
        inverse_kinematics(model, targets, "tool", np.zeros((2, 6)))
    with pytest.raises(ValueError, match="q0 contains non-finite"):
        inverse_kinematics(model, targets, "tool", np.full(6, np.nan))
    bad = targets.copy()
    bad[1, 0, 3] = np.inf
    with pytest.raises(ValueError, match="target_pose contains non-finite"):
        inverse_kinematics(model, bad, "tool")
    bad = targets.copy()
    bad[2, 3, 0] = 0.5
    with pytest.raises(ValueError, match="target_pose: the last row"):
        inverse_kinematics(model, bad, "tool")
    bad = targets.copy()
    bad[0, :3, :3] *= 1.01
    with pytest.raises(ValueError, match="target_pose: the rotation block"):
        inverse_kinematics(model, bad, "tool")
    bad = targets.copy()
    bad[0, :3, 0] *= -1.0  # orthonormal, but a reflection
    with pytest.raises(ValueError, match="target_pose: the rotation block"):
        inverse_kinematics(model, bad, "tool")
    with pytest.raises(ValueError, match=r"no frame 'hand'; frames are \['base'"):
        inverse_kinematics(model, targets, "hand")
    for kwargs, name in [
        ({"tol": -1.0}, "tol"),
        ({"tol": np.nan}, "tol"),
        ({"damping": 0.0}, "damping"),
        ({"max_iterations": 0}, "max_iterations"),
        ({"max_iterations": 2.5}, "max_iterations"),
        ({"restarts": -1}, "restarts"),
    ]:
        with pytest.raises(ValueError, match=name):
            inverse_kinematics(model, targets, "tool", **kwargs)


def test_same_seed_same_result_and_seed_changes_only_restarts(rng):
    model = robodyn.models.load("puma560")
    _, targets = random_targets(model, "tool", rng, 10 if JIT_DISABLED else 200)
    a = inverse_kinematics(model, targets, "tool", seed=7)
    b = inverse_kinematics(model, targets, "tool", seed=7)
    for name in ("q", "success", "residual", "iterations", "reason"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    c = inverse_kinematics(model, targets, "tool", seed=8)
    # Targets solved by the first attempt (from q0) do not depend on the seed.
    first = inverse_kinematics(model, targets, "tool", restarts=0).success
    np.testing.assert_array_equal(c.q[first], a.q[first])
