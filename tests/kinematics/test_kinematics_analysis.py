"""Closed-form planar IK, singularity measures, Grübler's formula and differential kinematics.

Closed forms are from lecture notes 003 (``shared/seeds/003_80d4b276985bdb53.txt``):
planar 2R/3R inverse kinematics and the relation between its two solutions, the 2R
Jacobian and its inverse, det J = l1 l2 sin θ2, Grübler's formula and its examples.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import robodyn
from conftest import BATCH, JIT_DISABLED
from random_models import random_model
from robodyn.kinematics.analysis import (
    condition_number,
    is_singular,
    manipulability,
    mobility,
    singular_values,
)
from robodyn.kinematics.analytic import AnalyticIK, analytic_ik
from robodyn.kinematics.differential import (
    frame_acceleration_bias,
    jacobian_derivative,
    joint_velocities,
)
from robodyn.spatial import inverse_transform, rot_x, rot_z, transform, translation

TWO_PI = 2.0 * np.pi


def wrapped(a):
    """Angles (rad) wrapped into [−π, π)."""
    return (np.asarray(a) + np.pi) % TWO_PI - np.pi


def same_angles(a, b, atol):
    """Angles equal modulo 2π."""
    np.testing.assert_allclose(wrapped(np.asarray(a) - np.asarray(b)), 0.0, rtol=0, atol=atol)


def random_pose(rng, spread=1.0):
    return transform(
        Rotation.random(random_state=rng).as_matrix(), rng.uniform(-spread, spread, 3)
    )


def check_solutions(model, res, target, frame="tool", full_pose=True, atol=1e-12):
    """Every solution reproduces the target through frame_pose (pose or position)."""
    assert isinstance(res, AnalyticIK)
    assert res.q.shape[1] == model.n
    for sol in res.q:
        t = robodyn.frame_pose(model, sol, frame)
        if full_pose:
            np.testing.assert_allclose(t, target, rtol=0, atol=atol)
        else:
            np.testing.assert_allclose(t[:3, 3], target[:3, 3], rtol=0, atol=atol)


def lecture_angles(l1, l2, xw, yw):
    """Lecture notes 003: θ2 = π − acos((l1² + l2² − r²)/(2 l1 l2)),
    θ1 = atan2(y_w, x_w) − γ, γ = acos((r² + l1² − l2²)/(2 l1 r))."""
    r2 = xw**2 + yw**2
    theta2 = np.pi - np.arccos((l1**2 + l2**2 - r2) / (2 * l1 * l2))
    gamma = np.arccos((r2 + l1**2 - l2**2) / (2 * l1 * np.sqrt(r2)))
    return np.arctan2(yw, xw) - gamma, theta2, gamma


# --- analytic IK: the lecture's arms ---------------------------------------------------


def test_planar_2r_both_branches_reproduce_the_target(rng):
    model = robodyn.models.load("planar_2r")
    q = rng.uniform(-np.pi, np.pi, size=(max(BATCH, 50), 2))
    q[:, 1] = np.where(np.abs(q[:, 1]) < 0.05, 0.5, q[:, 1])  # away from the boundary
    for qi in q:
        target = robodyn.frame_pose(model, qi, "tool")
        for given in (target, target[:3, 3], target[:2, 3]):  # pose, position, planar
            res = analytic_ik(model, given)
            assert res.success and res.reason == "solved"
            assert res.q.shape == (2, 2)
            check_solutions(model, res, target, full_pose=False)
            # The configuration the target came from is one of the two.
            err = np.abs(wrapped(res.q - qi)).max(axis=1)
            assert err.min() < 1e-12
        np.testing.assert_array_equal(res.plane, np.eye(4))  # planar_2r: P is the base
        assert res.lengths == (0.5, 0.4)


def test_planar_3r_both_branches_reproduce_the_pose(rng):
    model = robodyn.models.load("planar_3r")
    q = rng.uniform(-np.pi, np.pi, size=(max(BATCH, 50), 3))
    q[:, 1] = np.where(np.abs(q[:, 1]) < 0.05, 0.5, q[:, 1])
    for qi in q:
        target = robodyn.frame_pose(model, qi, "tool")
        planar = (target[0, 3], target[1, 3], qi.sum())  # (x_e, y_e, φ_e), lecture notes 003
        for given in (target, planar):
            res = analytic_ik(model, given)
            assert res.success and res.reason == "solved"
            assert res.q.shape == (2, 3)
            check_solutions(model, res, target)
            assert np.abs(wrapped(res.q - qi)).max(axis=1).min() < 1e-12


@pytest.mark.parametrize("name", ["planar_2r", "planar_3r"])
def test_lecture_closed_form_and_the_relation_between_the_two_solutions(name, rng):
    """Lecture notes 003: the first solution is the lecture's formula, the second is
    θ1' = θ1 + 2γ, θ2' = −θ2 (θ3' = θ3 + 2θ2 − 2γ), γ = acos((r² + l1² − l2²)/(2 l1 r))."""
    model = robodyn.models.load(name)
    for qi in rng.uniform(-np.pi, np.pi, size=(30, model.n)):
        qi[1] = qi[1] if abs(qi[1]) > 0.05 else 1.0
        target = robodyn.frame_pose(model, qi, "tool")
        res = analytic_ik(model, target)
        l1, l2 = res.lengths[:2]
        phi = qi.sum()
        xw, yw = target[0, 3], target[1, 3]
        if model.n == 3:  # x_w = x_e − l3 cos φ_e, y_w = y_e − l3 sin φ_e
            xw, yw = xw - res.lengths[2] * np.cos(phi), yw - res.lengths[2] * np.sin(phi)
        t1, t2, gamma = lecture_angles(l1, l2, xw, yw)
        (a, b) = res.q
        same_angles(a[:2], [t1, t2], atol=1e-9)  # the acos form loses digits near ±1
        same_angles(b[:2], [a[0] + 2 * gamma, -a[1]], atol=1e-9)
        if model.n == 3:
            same_angles(a[2], phi - a[0] - a[1], atol=1e-12)  # θ3 = φ_e − θ1 − θ2
            same_angles(b[2], a[2] + 2 * a[1] - 2 * gamma, atol=1e-9)


@pytest.mark.parametrize("name", ["planar_2r", "planar_3r"])
@pytest.mark.parametrize("elbow", [0.0, np.pi])
def test_workspace_boundary_gives_one_solution(name, elbow, rng):
    """Stretched (θ2 = 0, |p_w| = l1 + l2) and folded (θ2 = π, |p_w| = |l1 − l2|): the
    two branches coincide and one solution is returned (within 64 ulps of the reach)."""
    model = robodyn.models.load(name)
    for _ in range(20):
        qi = rng.uniform(-np.pi, np.pi, size=model.n)
        qi[1] = elbow
        target = robodyn.frame_pose(model, qi, "tool")
        res = analytic_ik(model, target)
        assert res.q.shape == (1, model.n)
        assert res.success and res.reason == "solved"
        check_solutions(model, res, target, full_pose=model.n == 3)
        same_angles(res.q[0], qi, atol=1e-12)


def test_equal_links_folded_onto_the_first_axis():
    """l1 = l2 and the wrist on axis 1: every θ1 works; the one with q1 = 0 is returned."""
    model = robodyn.models.load("planar_2r", l1=0.4, l2=0.4)
    res = analytic_ik(model, [0.0, 0.0, 0.0])
    assert res.q.shape == (1, 2)
    np.testing.assert_allclose(res.q[0], [0.0, -np.pi], rtol=0, atol=0)
    np.testing.assert_allclose(
        robodyn.frame_pose(model, res.q[0], "tool")[:3, 3], 0.0, rtol=0, atol=1e-16
    )


def test_out_of_reach_gives_no_solution_and_a_reason():
    model = robodyn.models.load("planar_2r")  # l1 = 0.5, l2 = 0.4
    res = analytic_ik(model, [0.6, 0.7, 0.0])
    assert res.q.shape == (0, 2) and not res.success
    assert "out of reach" in res.reason and "> l1 + l2 = 0.9 m" in res.reason
    res = analytic_ik(model, [0.05, 0.0, 0.0])  # inside the hole |l1 − l2| = 0.1 m
    assert res.q.shape == (0, 2) and not res.success
    assert "< |l1 - l2| = 0.1 m" in res.reason
    res = analytic_ik(robodyn.models.load("planar_3r"), [1.0, 0.5, 0.3])
    assert res.q.shape == (0, 3) and not res.success
    assert "wrist |p_w|" in res.reason
    # Just beyond the stretched arm (a relative 1e-12): out of reach.
    res = analytic_ik(model, [0.9 * (1 + 1e-12), 0.0, 0.0])
    assert res.q.shape == (0, 2) and not res.success


# --- analytic IK: geometry, not names ---------------------------------------------------


def offset_dh_arm(rng, n):
    """A planar arm from DH rows with angle offsets, offsets d along the axes, a tilted
    and moved base and a tool turned about the joint axis."""
    rows = [
        robodyn.DHLink(
            a=float(rng.uniform(0.3, 0.8)),
            d=float(rng.uniform(-0.2, 0.2)),
            offset=float(rng.uniform(-np.pi, np.pi)),
        )
        for _ in range(n)
    ]
    base = random_pose(rng)
    tool = transform(rot_z(rng.uniform(-np.pi, np.pi)), [0.0, 0.0, 0.1])
    return robodyn.from_dh(rows, name=f"offset_{n}r", base=base, tool=tool)


@pytest.mark.parametrize("n", [2, 3])
def test_arm_with_moved_base_and_dh_offsets(n, rng):
    for _ in range(3):
        model = offset_dh_arm(rng, n)
        for qi in rng.uniform(-np.pi, np.pi, size=(10, n)):
            target = robodyn.frame_pose(model, qi, "tool")
            res = analytic_ik(model, target)
            assert res.q.shape[0] == 2
            check_solutions(model, res, target, full_pose=n == 3)
            assert np.abs(wrapped(res.q - qi)).max(axis=1).min() < 1e-10
            if n == 2:  # a base-frame position works too
                check_solutions(model, analytic_ik(model, target[:3, 3]), target, full_pose=False)
            else:  # the planar pose in the returned plane frame
                local = inverse_transform(res.plane) @ target
                planar = (local[0, 3], local[1, 3], np.arctan2(local[1, 0], local[0, 0]))
                check_solutions(model, analytic_ik(model, planar), target)


def builder_arm(n, tool_rotation):
    """A URDF-style planar arm: axes along ±y, offsets along the axis, a random tool."""
    b = robodyn.ModelBuilder(f"urdf_{n}r")
    base = transform(rot_x(0.3), [0.1, -0.2, 0.5])
    signs = [1.0, -1.0, 1.0][:n]
    for i in range(n):
        placement = base if i == 0 else translation(x=0.45 - 0.1 * i, y=0.05 * i, z=0.02 * i)
        b.add_joint(
            f"j{i}",
            parent=i - 1 if i else None,
            axis=(0, signs[i], 0),
            placement=placement,
            mass=1.0,
            inertia=np.eye(3) * 0.01,
        )
    b.add_frame("tcp", parent=n - 1, placement=transform(tool_rotation, [0.3, 0.07, -0.1]))
    return b.build()


@pytest.mark.parametrize("n", [2, 3])
def test_urdf_style_arm_with_reversed_axis(n, rng):
    # A random tool, and one whose x axis is along the joint axes (φ then uses its y axis).
    for tool_rotation in (Rotation.random(random_state=rng).as_matrix(), rot_z(np.pi / 2)):
        model = builder_arm(n, tool_rotation)
        for qi in rng.uniform(-np.pi, np.pi, size=(10, n)):
            target = robodyn.frame_pose(model, qi, "tcp")
            res = analytic_ik(model, target, frame="tcp")
            assert res.q.shape[0] == 2
            check_solutions(model, res, target, frame="tcp", full_pose=n == 3)
            assert np.abs(wrapped(res.q - qi)).max(axis=1).min() < 1e-10


def test_3r_with_the_tool_on_the_third_axis(rng):
    """l3 = 0: the wrist is the tool's origin and θ3 only sets the orientation."""
    rows = [robodyn.DHLink(a=0.5), robodyn.DHLink(a=0.3), robodyn.DHLink(a=0.0, d=0.1)]
    model = robodyn.from_dh(rows, name="l3_zero")
    for qi in rng.uniform(-np.pi, np.pi, size=(10, 3)):
        target = robodyn.frame_pose(model, qi, "tool")
        res = analytic_ik(model, target)
        assert res.q.shape == (2, 3)
        assert res.lengths[2] == 0.0
        check_solutions(model, res, target)


def test_off_plane_or_tilted_targets_have_no_solution(rng):
    model2 = offset_dh_arm(rng, 2)
    t = robodyn.frame_pose(model2, [0.3, 0.8], "tool")
    normal = analytic_ik(model2, t).plane[:3, 2]
    res = analytic_ik(model2, t[:3, 3] + 1e-4 * normal)
    assert res.q.shape == (0, 2) and not res.success
    assert "out of the arm's plane" in res.reason
    model3 = offset_dh_arm(rng, 3)
    t = robodyn.frame_pose(model3, [0.3, 0.8, -0.4], "tool")
    tilted = t.copy()
    tilted[:3, :3] = tilted[:3, :3] @ rot_x(1e-6)
    res = analytic_ik(model3, tilted)
    assert res.q.shape == (0, 3) and not res.success
    assert "tilts the plane normal" in res.reason
    # Within tol (1e-9 by default) it is accepted.
    assert analytic_ik(model3, tilted, tol=1e-5).q.shape == (2, 3)


def test_joint_limits_select_branches_and_whole_turns():
    rows = [
        robodyn.DHLink(a=0.5, q_min=0.0, q_max=TWO_PI),
        robodyn.DHLink(a=0.4, q_min=0.0, q_max=np.pi),
    ]
    model = robodyn.from_dh(rows, name="limited")
    target = robodyn.frame_pose(model, [5.0, 1.0], "tool")
    res = analytic_ik(model, target)
    assert res.q.shape == (1, 2)  # the θ2 < 0 branch is outside [0, π]
    np.testing.assert_allclose(res.q[0], [5.0, 1.0], rtol=0, atol=1e-12)
    rows[1] = robodyn.DHLink(a=0.4, q_min=0.0, q_max=0.5)
    res = analytic_ik(robodyn.from_dh(rows, name="limited"), target)
    assert res.q.shape == (0, 2) and not res.success
    assert "joint limits" in res.reason


@pytest.mark.parametrize(
    "make, why",
    [
        (lambda: robodyn.models.load("puma560"), "6 joints"),
        (lambda: robodyn.models.load("panda"), "7 joints"),
        (lambda: robodyn.models.load("spherical"), "not all joints are revolute"),
        (lambda: robodyn.models.load("one_dof_arm"), "1 joint, not 2 or 3"),
        (lambda: random_model(np.random.default_rng(5), 3, prismatic=0.0), "not parallel"),
        (lambda: random_model(np.random.default_rng(6), 3, tree=True, prismatic=0.0), ""),
    ],
)
def test_non_planar_models_raise_model_error(make, why):
    model = make()
    with pytest.raises(robodyn.ModelError, match=f"no closed form is known.*{why}"):
        analytic_ik(model, np.eye(4))
    with pytest.raises(robodyn.ModelError, match="inverse_kinematics"):
        analytic_ik(model, np.eye(4))


def test_frame_not_on_the_last_body_and_degenerate_links_raise():
    model = robodyn.models.load("planar_2r")
    with pytest.raises(robodyn.ModelError, match="'link1' is not fixed to the last body"):
        analytic_ik(model, [0.5, 0.0, 0.0], frame="link1")
    flat = robodyn.from_dh([robodyn.DHLink(a=0.0), robodyn.DHLink(a=0.4)], name="coaxial")
    with pytest.raises(robodyn.ModelError, match="zero link length"):
        analytic_ik(flat, [0.4, 0.0, 0.0])


def test_target_errors_name_the_argument():
    model2 = robodyn.models.load("planar_2r")
    model3 = robodyn.models.load("planar_3r")
    with pytest.raises(ValueError, match=r"target_pose must have shape.*got shape \(5, 3\)"):
        analytic_ik(model2, np.zeros((5, 3)))  # batches are not supported
    with pytest.raises(ValueError, match=r"target_pose must have shape.*got shape \(2,\)"):
        analytic_ik(model3, [0.1, 0.2])
    with pytest.raises(ValueError, match="target_pose contains non-finite"):
        analytic_ik(model2, [np.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match="target_pose: a \\(4, 4\\) pose"):
        analytic_ik(model3, np.zeros((4, 4)))
    with pytest.raises(ValueError, match="tol must be"):
        analytic_ik(model2, [0.5, 0.0, 0.0], tol=-1.0)


# --- singularities -----------------------------------------------------------------------


@pytest.mark.parametrize("lengths", [(0.5, 0.4), (1.3, 0.25)])
def test_manipulability_of_planar_2r_is_l1_l2_abs_sin_theta2(lengths, rng):
    """Lecture notes 003: det J = l1 l2 sin θ2 for the x-y rows of the 2R arm."""
    l1, l2 = lengths
    model = robodyn.models.load("planar_2r", l1=l1, l2=l2)
    q = rng.uniform(-np.pi, np.pi, size=(max(BATCH, 200), 2))
    w = manipulability(model, q, "tool", rows=(0, 1))
    assert w.shape == (q.shape[0],)
    np.testing.assert_allclose(w, l1 * l2 * np.abs(np.sin(q[:, 1])), rtol=1e-12, atol=1e-15)
    # Also sqrt(det(J Jᵀ)) computed directly.
    j = robodyn.jacobian(model, q, "tool")[:, :2]
    np.testing.assert_allclose(w, np.sqrt(np.linalg.det(j @ j.transpose(0, 2, 1))), rtol=1e-9)


def test_is_singular_planar_2r_at_theta2_zero_and_pi(rng):
    """Lecture notes 003: singular where θ2 is 0 or 180° (columns aligned)."""
    model = robodyn.models.load("planar_2r")
    theta1 = rng.uniform(-np.pi, np.pi, size=40)
    for theta2 in (0.0, np.pi, -np.pi, 1e-12, np.pi - 1e-12, -1e-11):
        q = np.stack([theta1, np.full_like(theta1, theta2)], axis=-1)
        assert np.all(is_singular(model, q, "tool", rows=(0, 1)))
        assert is_singular(model, q[0], "tool", rows=(0, 1))
    grid = np.concatenate([np.linspace(0.01, np.pi - 0.01, 60), -np.linspace(0.01, 3.13, 60)])
    q = np.stack([np.resize(theta1, grid.size), grid], axis=-1)
    assert not np.any(is_singular(model, q, "tool", rows=(0, 1)))
    # With a looser relative tolerance the band around the singularity widens.
    near = np.array([0.3, 1e-4])
    assert not is_singular(model, near, "tool", rows=(0, 1))
    assert is_singular(model, near, "tool", tol=1e-3, rows=(0, 1))
    assert type(is_singular(model, near, "tool", rows=(0, 1))) is np.bool_


@pytest.mark.parametrize("reference", ["world", "local", "spatial"])
@pytest.mark.parametrize("rows", [None, (0, 1, 2), (5, 0, 1), (3,)])
def test_singular_values_match_numpy_svd_of_the_jacobian(reference, rows, rng):
    for model in (robodyn.models.load("puma560"), random_model(rng, 5, tree=True)):
        q = rng.uniform(-3, 3, size=(BATCH, model.n))
        j = robodyn.jacobian(model, q, "tool", reference=reference)
        if rows is not None:
            j = j[:, list(rows)]
        s = singular_values(model, q, "tool", reference=reference, rows=rows)
        k = min(j.shape[1], model.n)
        assert s.shape == (BATCH, k)
        np.testing.assert_allclose(s, np.linalg.svd(j, compute_uv=False), rtol=1e-13, atol=1e-15)
        assert np.all(np.diff(s, axis=-1) <= 0)
        with np.errstate(divide="ignore"):  # tree branches off the tool: zero columns
            expect = s[:, 0] / s[:, -1]
        np.testing.assert_allclose(
            condition_number(model, q, "tool", rows=rows, reference=reference), expect, rtol=1e-13
        )


def test_condition_number_is_inf_for_a_zero_jacobian_and_is_singular_true():
    b = robodyn.ModelBuilder("fixed_frame")
    b.add_joint("j", mass=1.0, inertia=np.eye(3) * 0.01)
    b.add_frame("fixed", parent=None, placement=translation(1.0, 0.0, 0.0))
    model = b.build()
    assert condition_number(model, [0.3], "fixed") == np.inf
    assert is_singular(model, [0.3], "fixed")
    np.testing.assert_array_equal(singular_values(model, [0.3], "fixed"), [0.0])


def test_manipulability_and_rows_errors():
    model = robodyn.models.load("planar_2r")
    with pytest.raises(ValueError, match="rows selects 6 Jacobian rows.*n = 2.*rows=\\(0, 1\\)"):
        manipulability(model, [0.1, 0.2], "tool")
    for bad in [(0, 0), (6,), (), (0.5,), "xy", [[0, 1]]]:
        with pytest.raises(ValueError, match="rows must be a non-empty sequence"):
            singular_values(model, [0.1, 0.2], "tool", rows=bad)
    with pytest.raises(ValueError, match="tol must be"):
        is_singular(model, [0.1, 0.2], "tool", tol=np.nan)
    with pytest.raises(ValueError, match=r"q must have shape \(2,\)"):
        manipulability(model, [0.1, 0.2, 0.3], "tool", rows=(0, 1))


# --- Grübler's formula ---------------------------------------------------------------------


def test_mobility_lecture_examples():
    """Lecture notes 003: DOF = 3(4 − 1 − 4) + 4 = 1 and 3(5 − 1 − 6) + 6 = 0."""
    assert mobility(4, [1, 1, 1, 1], m=3) == 1  # four-bar linkage
    assert mobility(5, [1] * 6, m=3) == 0  # the 5-body, 6-joint truss
    assert mobility(7, [1] * 6) == 6  # a spatial 6R serial chain (ground + 6 links)
    assert mobility(7, {1: 6}, m=6) == 6
    assert mobility(3, [1, 1], m=3) == 2  # the planar 2R arm
    # 6-UPS Stewart platform: 14 bodies, 6 U + 6 P + 6 S joints.
    assert mobility(14, {2: 6, 1: 6, 3: 6}) == 6
    # Known failure (docstring): Bennett's linkage counts −2 but moves with 1 DOF.
    assert mobility(4, [1] * 4, m=6) == -2
    assert isinstance(mobility(4, np.array([1, 1, 1, 1]), m=3), int)


def test_mobility_errors():
    with pytest.raises(ValueError, match="m must be 6"):
        mobility(4, [1] * 4, m=2)
    with pytest.raises(ValueError, match="bodies must be an integer"):
        mobility(0, [1])
    with pytest.raises(ValueError, match="joint's DOF must be in 1..2"):
        mobility(4, [1, 1, 3], m=3)
    with pytest.raises(ValueError, match="each joint DOF must be an integer"):
        mobility(4, [1.5])
    with pytest.raises(ValueError, match="joints must be a sequence"):
        mobility(4, 3)


# --- joint velocities ---------------------------------------------------------------------


def test_joint_velocities_planar_2r_is_the_lecture_inverse_jacobian(rng):
    """Lecture notes 003: θ̇1 = (v_x c12 + v_y s12)/(l1 s2), θ̇2 = −(v_x (l1 c1 + l2 c12)
    + v_y (l1 s1 + l2 s12))/(l1 l2 s2) (the notes drop the factor l2 of s12 in θ̇2)."""
    l1, l2 = 0.5, 0.4
    model = robodyn.models.load("planar_2r", l1=l1, l2=l2)
    q = rng.uniform(-np.pi, np.pi, size=(BATCH, 2))
    q[:, 1] = np.where(np.abs(np.sin(q[:, 1])) < 0.1, 1.0, q[:, 1])
    v = rng.normal(size=(BATCH, 2))
    qd = joint_velocities(model, q, v, "tool", rows=(0, 1))
    c1, s1 = np.cos(q[:, 0]), np.sin(q[:, 0])
    c12, s12 = np.cos(q.sum(1)), np.sin(q.sum(1))
    s2 = np.sin(q[:, 1])
    expect = np.stack(
        [
            (v[:, 0] * c12 + v[:, 1] * s12) / (l1 * s2),
            -(v[:, 0] * (l1 * c1 + l2 * c12) + v[:, 1] * (l1 * s1 + l2 * s12)) / (l1 * l2 * s2),
        ],
        axis=-1,
    )
    np.testing.assert_allclose(qd, expect, rtol=1e-10, atol=1e-12)


def test_joint_velocities_square_nonsingular_reproduces_the_twist(rng):
    model = robodyn.models.load("puma560")
    q = rng.uniform(-2, 2, size=(4 * BATCH, 6))
    q = q[condition_number(model, q, "tool") < 1e3][:BATCH]
    v = rng.normal(size=(q.shape[0], 6))
    qd = joint_velocities(model, q, v, "tool")
    j = robodyn.jacobian(model, q, "tool")
    np.testing.assert_allclose(np.einsum("sij,sj->si", j, qd), v, rtol=0, atol=1e-10)
    np.testing.assert_allclose(qd, np.linalg.solve(j, v[..., None])[..., 0], rtol=1e-9)


@pytest.mark.parametrize("reference", ["world", "local", "spatial"])
def test_joint_velocities_redundant_panda_is_the_minimum_norm_solution(reference, rng):
    model = robodyn.models.load("panda")
    q = rng.uniform(model.q_min, model.q_max, size=(BATCH, 7))
    v = rng.normal(size=(BATCH, 6))
    qd = joint_velocities(model, q, v, "tool", reference=reference)
    j = robodyn.jacobian(model, q, "tool", reference=reference)
    np.testing.assert_allclose(np.einsum("sij,sj->si", j, qd), v, rtol=0, atol=1e-10)
    np.testing.assert_allclose(qd, np.einsum("sij,sj->si", np.linalg.pinv(j), v), rtol=1e-9)


def test_nullspace_term_leaves_the_twist_unchanged(rng):
    """J (I − J⁺J) z = 0: the null-space preference adds no tool motion."""
    model = robodyn.models.load("panda")
    q = rng.uniform(model.q_min, model.q_max, size=(BATCH, 7))
    z = rng.normal(size=(BATCH, 7))
    v = rng.normal(size=(BATCH, 6))
    j = robodyn.jacobian(model, q, "tool")
    qn = joint_velocities(model, q, np.zeros(6), "tool", nullspace=z)
    np.testing.assert_allclose(np.einsum("sij,sj->si", j, qn), 0.0, rtol=0, atol=1e-12)
    assert np.all(np.linalg.norm(qn, axis=-1) > 1e-3)  # there is a null space
    both = joint_velocities(model, q, v, "tool", nullspace=z)
    np.testing.assert_allclose(both, joint_velocities(model, q, v, "tool") + qn, atol=1e-12)
    # The projector is idempotent: projecting its own output changes nothing.
    again = joint_velocities(model, q, np.zeros(6), "tool", nullspace=qn)
    np.testing.assert_allclose(again, qn, rtol=0, atol=1e-12)


def pose_error(target, t):
    """[p_d − p; ½ vee(R_d Rᵀ − R R_dᵀ)] (6,): first order in the rotation error."""
    m = target[:3, :3] @ t[:3, :3].T
    m = 0.5 * (m - m.T)
    return np.concatenate([target[:3, 3] - t[:3, 3], [m[2, 1], m[0, 2], m[1, 0]]])


def test_nullspace_motion_moves_the_elbow_and_keeps_the_tool_pose():
    """Acceptance: null-space motion on the Panda keeps the tool pose within 1e-9 while
    the elbow moves. q̇ = J⁺ (k e) + (I − J⁺J) z, z on panda_joint3 (which swings the
    elbow), integrated with RK4 (h = 0.004 s, 250 steps, k = 10 /s); the drift stays near
    1e-11 (measured), so 1e-9 leaves a wide margin."""
    model = robodyn.models.load("panda")
    q = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8])
    target = robodyn.frame_pose(model, q, "tool")
    elbow0 = robodyn.frame_pose(model, q, "panda_link4")[:3, 3]
    z = np.zeros(7)
    z[2] = 1.0
    gain, h = 10.0, 0.004

    def f(qq):
        e = pose_error(target, robodyn.frame_pose(model, qq, "tool"))
        return joint_velocities(model, qq, gain * e, "tool", nullspace=z)

    q0, worst = q.copy(), 0.0
    for _ in range(250):
        k1 = f(q)
        k2 = f(q + 0.5 * h * k1)
        k3 = f(q + 0.5 * h * k2)
        k4 = f(q + h * k3)
        q = q + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        t = robodyn.frame_pose(model, q, "tool")
        worst = max(worst, np.abs(t[:3, 3] - target[:3, 3]).max())
        worst = max(worst, np.abs(pose_error(target, t)[3:]).max())
    assert worst < 1e-9
    assert abs(q[2] - q0[2]) >= 0.1  # the elbow joint moved ≥ 0.1 rad
    elbow = robodyn.frame_pose(model, q, "panda_link4")[:3, 3]
    assert np.linalg.norm(elbow - elbow0) > 0.01  # and the elbow by more than 1 cm
    assert np.all((q >= model.q_min) & (q <= model.q_max))


def test_damped_least_squares(rng):
    model = robodyn.models.load("panda")
    q = rng.uniform(model.q_min, model.q_max, size=(BATCH, 7))
    v = rng.normal(size=(BATCH, 6))
    j = robodyn.jacobian(model, q, "tool")
    lam = 0.05
    qd = joint_velocities(model, q, v, "tool", damping=lam)
    jt = j.transpose(0, 2, 1)
    expect = jt @ np.linalg.solve(j @ jt + lam**2 * np.eye(6), v[..., None])
    np.testing.assert_allclose(qd, expect[..., 0], rtol=1e-9, atol=1e-12)
    # "auto": no damping away from singularities (σ_min ≥ 10⁻² σ_max) ...
    s = singular_values(model, q, "tool")
    far = s[:, -1] >= 1e-2 * s[:, 0]
    auto = joint_velocities(model, q, v, "tool", damping="auto")
    np.testing.assert_array_equal(auto[far], joint_velocities(model, q, v, "tool")[far])
    # ... and bounded at an exact singularity (planar 2R stretched): |q̇| ≤ |v| / (2 λ).
    arm = robodyn.models.load("planar_2r")
    qs = np.array([0.3, 0.0])
    qsd = joint_velocities(arm, qs, [1.0, 0.0], "tool", rows=(0, 1), damping="auto")
    smax = singular_values(arm, qs, "tool", rows=(0, 1))[0]
    assert np.all(np.isfinite(qsd))
    assert np.linalg.norm(qsd) <= 1.0 / (2 * 1e-2 * smax) * (1 + 1e-9)


def test_joint_velocities_broadcast_and_errors(rng):
    model = robodyn.models.load("panda")
    q = rng.uniform(-1, 1, size=(3, 7))
    v = rng.normal(size=6)
    out = joint_velocities(model, q, v, "tool")  # one twist for a batch of q
    assert out.shape == (3, 7)
    np.testing.assert_allclose(out[1], joint_velocities(model, q[1], v, "tool"), atol=1e-15)
    with pytest.raises(ValueError, match=r"twist must have shape \(6,\).*got shape \(2,\)"):
        joint_velocities(model, q, [1.0, 2.0], "tool")
    with pytest.raises(ValueError, match=r"twist must have shape \(2,\)"):
        joint_velocities(model, q, v, "tool", rows=(0, 1))
    with pytest.raises(ValueError, match=r"nullspace must have shape \(7,\)"):
        joint_velocities(model, q, v, "tool", nullspace=np.zeros(6))
    with pytest.raises(ValueError, match=r"do not broadcast: q \(3,\), twist \(4,\)"):
        joint_velocities(model, q, np.zeros((4, 6)), "tool")
    with pytest.raises(ValueError, match="damping must be"):
        joint_velocities(model, q, v, "tool", damping=-1.0)
    with pytest.raises(ValueError, match="damping must be"):
        joint_velocities(model, q, v, "tool", damping="always")
    with pytest.raises(ValueError, match="twist contains non-finite"):
        joint_velocities(model, q, [np.inf] * 6, "tool")
    with pytest.raises(ValueError, match=r"q must have shape \(7,\)"):
        joint_velocities(model, q[:, :6], v, "tool")


# --- the Jacobian's derivative ----------------------------------------------------------


def fd_jacobian_rate(model, q, qd, frame, point, reference, h=1e-6):
    """Central difference of robodyn.jacobian along q̇: (J(q + h q̇) − J(q − h q̇)) / 2h."""
    jp = robodyn.jacobian(model, q + h * qd, frame, point=point, reference=reference)
    jm = robodyn.jacobian(model, q - h * qd, frame, point=point, reference=reference)
    return (jp - jm) / (2 * h)


SHAPES = [(3, False), (6, True), (8, True)]


@pytest.mark.parametrize("reference", ["world", "local", "spatial"])
@pytest.mark.parametrize(
    "shape", SHAPES, ids=[f"n{n}-{'tree' if t else 'chain'}" for n, t in SHAPES]
)
def test_jacobian_derivative_matches_finite_differences(shape, reference, rng):
    n, tree = shape
    for model in (random_model(rng, n, tree=tree), random_model(rng, n, tree=tree)):
        q = rng.uniform(-3, 3, size=(BATCH, n))
        qd = rng.normal(size=(BATCH, n))
        point = rng.uniform(-0.2, 0.2, size=3)
        jd = jacobian_derivative(model, q, qd, "tool", point=point, reference=reference)
        assert jd.shape == (BATCH, 6, n)
        fd = fd_jacobian_rate(model, q, qd, "tool", point, reference)
        np.testing.assert_allclose(jd, fd, rtol=0, atol=1e-7)


@pytest.mark.parametrize("reference", ["world", "local", "spatial"])
def test_jacobian_derivative_panda(reference, rng):
    model = robodyn.models.load("panda", hand=True)
    q = rng.uniform(model.q_min, model.q_max, size=(BATCH, 7))
    qd = rng.uniform(-2, 2, size=(BATCH, 7))
    for frame in ("tool", "panda_link4"):
        jd = jacobian_derivative(model, q, qd, frame, reference=reference)
        fd = fd_jacobian_rate(model, q, qd, frame, None, reference)
        np.testing.assert_allclose(jd, fd, rtol=0, atol=1e-7)
        # Joints beyond the frame's body do not move it: zero columns.
        if frame == "panda_link4":
            np.testing.assert_array_equal(jd[..., 4:], 0.0)


def test_frame_acceleration_bias_is_the_acceleration_at_zero_qdd(rng):
    """World reference: J̇ q̇ = [a_p; α] along q(t) = q + t q̇, by central second
    differences of the point's position (h = 1e-4, error ~1e-8) and first differences
    of ω = J_ω q̇."""
    model = random_model(rng, 6, tree=True)
    point = rng.uniform(-0.2, 0.2, size=3)
    h = 1e-4
    for _ in range(5):
        q, qd = rng.uniform(-3, 3, size=6), rng.normal(size=6)
        bias = frame_acceleration_bias(model, q, qd, "tool", point=point)

        def pos(t, q=q, qd=qd):
            m = robodyn.frame_pose(model, q + t * qd, "tool")
            return m[:3, :3] @ point + m[:3, 3]

        acc = (pos(h) - 2 * pos(0.0) + pos(-h)) / h**2
        np.testing.assert_allclose(bias[:3], acc, rtol=0, atol=1e-6)
        w = [robodyn.jacobian(model, q + t * qd, "tool")[3:] @ qd for t in (h, -h)]
        np.testing.assert_allclose(bias[3:], (w[0] - w[1]) / (2 * h), rtol=0, atol=1e-7)


def test_jacobian_derivative_of_a_base_frame_is_zero(rng):
    model = robodyn.models.load("planar_2r")
    jd = jacobian_derivative(model, rng.normal(size=(3, 2)), rng.normal(size=(3, 2)), "base")
    np.testing.assert_array_equal(jd, 0.0)


def test_jacobian_derivative_errors(rng):
    model = random_model(rng, 4)
    with pytest.raises(ValueError, match=r"qd has leading shape \(2,\) but q has \(\)"):
        jacobian_derivative(model, np.zeros(4), np.zeros((2, 4)), "tool")
    with pytest.raises(ValueError, match=r"qd must have shape \(4,\)"):
        jacobian_derivative(model, np.zeros(4), np.zeros(3), "tool")
    with pytest.raises(ValueError, match="reference must be one of"):
        jacobian_derivative(model, np.zeros(4), np.zeros(4), "tool", reference="body")
    with pytest.raises(ValueError, match=r"point must have shape \(3,\)"):
        jacobian_derivative(model, np.zeros(4), np.zeros(4), "tool", point=[0.0])
    with pytest.raises(ValueError, match="no frame 'hand'"):
        jacobian_derivative(model, np.zeros(4), np.zeros(4), "hand")


# --- the batch contract ---------------------------------------------------------------------

CONTRACT = {
    "singular_values": lambda m, q, qd: singular_values(m, q, "tool"),
    "manipulability": lambda m, q, qd: manipulability(m, q, "tool", rows=(0, 1, 2, 3)),
    "condition_number": lambda m, q, qd: condition_number(m, q, "tool"),
    "is_singular": lambda m, q, qd: is_singular(m, q, "tool"),
    "joint_velocities": lambda m, q, qd: joint_velocities(m, q, qd[..., :6], "tool"),
    "joint_velocities_nullspace": lambda m, q, qd: joint_velocities(
        m, q, qd[..., :6], "tool", damping="auto", nullspace=qd
    ),
    "jacobian_derivative": lambda m, q, qd: jacobian_derivative(m, q, qd, "tool"),
    "jacobian_derivative_local": lambda m, q, qd: jacobian_derivative(
        m, q, qd, "tool", reference="local"
    ),
    "frame_acceleration_bias": lambda m, q, qd: frame_acceleration_bias(m, q, qd, "tool"),
}


@pytest.mark.parametrize("name", CONTRACT)
def test_batch_contract(name, rng):
    f = CONTRACT[name]
    model = random_model(rng, 7, tree=True)
    count = 8 if JIT_DISABLED else 300
    q = rng.uniform(-3, 3, size=(count, model.n))
    qd = rng.normal(size=(count, model.n))
    q_copy, qd_copy = q.copy(), qd.copy()
    batch = f(model, q, qd)
    np.testing.assert_array_equal(q, q_copy)  # inputs are not mutated
    np.testing.assert_array_equal(qd, qd_copy)
    single = np.stack([f(model, q[s], qd[s]) for s in range(count)])
    np.testing.assert_allclose(batch, single, rtol=1e-12, atol=1e-13)
    assert np.shape(f(model, q[0], qd[0])) == batch.shape[1:]
    double = f(model, q[:6].reshape(2, 3, model.n), qd[:6].reshape(2, 3, model.n))
    assert double.shape == (2, 3, *batch.shape[1:])
    np.testing.assert_allclose(double.reshape(6, *batch.shape[1:]), batch[:6], atol=1e-13)
