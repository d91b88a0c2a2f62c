"""robodyn.lookup and robodyn.simplify: approximate models, each with a measured error.

Oracles: the exact model (CRBA, RNEA) on random states; SciPy's
RegularGridInterpolator (linear) on the same grid; the lectures' 1-DOF arm (lecture
notes 001: J = Im + Iarm + M l² = 0.0785 kg·m², G = 3.75 sin θ N·m) whose small-angle
model is J θ̈ + 3.75 θ = Γ; the PUMA 560's structure (B independent of q1; the wrist's
last body symmetric about its axis, Armstrong, Khatib & Burdick 1986,
doi:10.1109/ROBOT.1986.1087644).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator

import robodyn
from conftest import JIT_DISABLED
from robodyn.models import load
from robodyn.simulation.control import passive_torque
from robodyn.simulation.lookup import lookup_table
from robodyn.simulation.simplification import dynamics_error, joint_ranges, simplified, small_angle

COUNT = 50 if JIT_DISABLED else 1000  # random states of the error measurements


@pytest.fixture(scope="module")
def puma():
    return load("puma560")


@pytest.fixture(scope="module")
def puma_table(puma):
    return lookup_table(puma, 9, method="cubic")


def test_puma_dependencies_are_found_numerically(puma, puma_table, rng):
    # B and G of the PUMA depend on q2..q5 only (indices 1..4).
    assert puma_table.mass_matrix_joints == (1, 2, 3, 4)
    assert puma_table.gravity_joints == (1, 2, 3, 4)
    # Check the claim on the exact model: moving q1 and q6 changes neither B nor G.
    q = rng.uniform(-2, 2, (20, 6))
    moved = q.copy()
    moved[:, [0, 5]] = rng.uniform(-3, 3, (20, 2))
    np.testing.assert_allclose(
        robodyn.mass_matrix(puma, moved), robodyn.mass_matrix(puma, q), rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(
        robodyn.gravity_torque(puma, moved),
        robodyn.gravity_torque(puma, q),
        rtol=0,
        atol=1e-12,
    )
    groups = {(g.quantity, g.joints): g for g in puma_table.groups}
    b00 = groups["mass_matrix", ("joint2", "joint3", "joint4", "joint5")]
    assert (0, 0) in b00.entries and b00.points == (9, 9, 9, 9)
    assert groups["mass_matrix", ()].entries == ((3, 4), (4, 4), (4, 5), (5, 5))
    assert groups["gravity_torque", ()].entries == ((0,), (5,))


def test_puma_table_memory_and_error_bound(puma_table):
    # Stated grid: 9 points per joint, cubic. Memory: the groups' float64 values,
    # B: 9⁴·6 + 9³·4 + 9²·5 + 9·2 + 4, G: 9⁴·4 + 2.
    b_values = 9**4 * 6 + 9**3 * 4 + 9**2 * 5 + 9 * 2 + 4
    g_values = 9**4 * 4 + 2
    assert puma_table.memory_bytes == 8 * (b_values + g_values)  # 551,640 bytes
    err = puma_table.max_error(count=COUNT, seed=1)
    assert err.count == COUNT
    # Measured on 1000 states: max |B̂ − B| 0.099 kg m² (1.9 % of max |B|),
    # max |Ĝ − G| 0.30 N m (0.65 %).
    assert err.mass_matrix_error < 0.12
    assert err.gravity_error < 0.4
    assert err.mass_matrix_relative_error < 0.025


@pytest.mark.parametrize("method, order", [("linear", 2.0), ("cubic", 2.5)])
def test_table_error_shrinks_as_the_grid_is_refined(puma, method, order):
    grids = (5, 9) if JIT_DISABLED else (5, 9, 17)
    errors = [lookup_table(puma, g, method=method).max_error(count=COUNT, seed=2) for g in grids]
    eb = [e.mass_matrix_error for e in errors]
    eg = [e.gravity_error for e in errors]
    # Halving the step divides the error by about 2^order (measured: linear 3.2, 3.8
    # on B; cubic 5.7, 6.0 on B and 6.6, 6.2 on G).
    for a, b in itertools.pairwise(eb):
        assert a > 0.8 * 2**order * b
    for a, b in itertools.pairwise(eg):
        assert a > 0.8 * 2**order * b


def test_table_is_exact_on_its_nodes_and_linear_matches_scipy(puma, rng):
    table = lookup_table(puma, 5, method="linear")
    lo, hi = table.ranges[:, 0], table.ranges[:, 1]
    axes = [np.linspace(lo[j], hi[j], 5) for j in (1, 2, 3, 4)]
    nodes = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)[::37]
    q = np.zeros((nodes.shape[0], 6))
    q[:, 1:5] = nodes
    q[:, 0] = rng.uniform(-2, 2, q.shape[0])  # q1 and q6 do not matter
    np.testing.assert_allclose(table.mass_matrix(q), robodyn.mass_matrix(puma, q), 0, 1e-12)
    np.testing.assert_allclose(
        table.gravity_torque(q), robodyn.gravity_torque(puma, q), rtol=0, atol=1e-11
    )
    # Between the nodes: B[0, 0] against SciPy's multilinear interpolation of the same
    # grid values.
    grid_q = np.zeros((5**4, 6))
    grid_q[:, 1:5] = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)
    values = robodyn.mass_matrix(puma, grid_q)[:, 0, 0].reshape(5, 5, 5, 5)
    scipy_b00 = RegularGridInterpolator(axes, values, method="linear")
    qs = rng.uniform(lo, hi, (200, 6))
    np.testing.assert_allclose(
        table.mass_matrix(qs)[:, 0, 0], scipy_b00(qs[:, 1:5]), rtol=1e-12, atol=1e-12
    )


def test_table_coriolis_from_the_interpolated_mass_matrix(puma, puma_table, rng):
    lo, hi = puma_table.ranges[:, 0], puma_table.ranges[:, 1]
    q = rng.uniform(lo, hi, (5, 6))
    qd = rng.uniform(-1, 1, (5, 6))
    # The analytic derivatives of the cubic interpolant against central differences of
    # the table's own B: c_i = Σ_jk (∂b_ij/∂q_k − ½ ∂b_jk/∂q_i) q̇_j q̇_k.
    h = 1e-6
    db = np.stack(
        [
            (puma_table.mass_matrix(q + h * e) - puma_table.mass_matrix(q - h * e)) / (2 * h)
            for e in np.eye(6)
        ],
        axis=-1,
    )
    c = np.einsum("sijk,sj,sk->si", db, qd, qd) - 0.5 * np.einsum("sjki,sj,sk->si", db, qd, qd)
    rigid = puma_table.nonlinear_effects(q, qd) - puma_table.gravity_torque(q)
    friction = passive_torque(puma, q, qd)
    np.testing.assert_allclose(rigid - friction, c, rtol=0, atol=1e-6)
    # ...and it approaches the exact Coriolis vector as the grid is refined.
    e9 = puma_table.max_error(count=COUNT, seed=3).velocity_terms_error
    e17 = lookup_table(puma, 5 if JIT_DISABLED else 17).max_error(count=COUNT, seed=3)
    if not JIT_DISABLED:
        assert e17.velocity_terms_error < 0.5 * e9  # measured 0.475 -> 0.152 N m at 1 rad/s
    no_c = lookup_table(puma, 5, coriolis=False)
    np.testing.assert_allclose(
        no_c.nonlinear_effects(q, qd) - no_c.gravity_torque(q), friction, rtol=1e-12
    )


def test_periodic_joints_wrap(example_urdf, rng):
    pend = robodyn.load_urdf(example_urdf("double_pendulum"))
    inf = np.full(2, np.inf)
    pend = pend.replace(q_min=-inf, q_max=inf)
    table = lookup_table(pend, 24)
    assert table.periodic.tolist() == [True, True]
    assert table.mass_matrix_joints == (1,) and table.gravity_joints == (0, 1)
    q = rng.uniform(-np.pi, np.pi, (50, 2))
    shifted = q + 2 * np.pi * rng.integers(-3, 4, (50, 2))
    np.testing.assert_allclose(table.mass_matrix(shifted), table.mass_matrix(q), 0, 1e-12)
    np.testing.assert_allclose(table.gravity_torque(shifted), table.gravity_torque(q), 0, 1e-12)
    err = table.max_error(count=COUNT)
    assert err.mass_matrix_relative_error < 1e-3 and err.gravity_relative_error < 1e-3


def test_lookup_table_arguments_are_checked(puma):
    with pytest.raises(ValueError, match="method"):
        lookup_table(puma, 5, method="quadratic")
    with pytest.raises(ValueError, match=">= 3"):
        lookup_table(puma, 2, method="cubic")
    with pytest.raises(ValueError, match="grid"):
        lookup_table(puma, "fine")
    with pytest.raises(ValueError, match="joint2"):
        lookup_table(puma, {"joint3": 5, "joint4": 5, "joint5": 5})
    # The cylindrical robot's B depends on its radial (prismatic) joint; unlimited, that
    # joint needs a range. B is quadratic in the radius: cubic Catmull-Rom (with Keys'
    # end rule) reproduces quadratics, so the table is exact up to rounding.
    cyl = load("cylindrical")
    unlimited = cyl.replace(q_min=[-np.pi, 0.1, -np.inf], q_max=[np.pi, 1.0, np.inf])
    with pytest.raises(ValueError, match="ranges"):
        lookup_table(unlimited, 5)
    table = lookup_table(unlimited, 5, ranges={2: (0.2, 0.8)})
    assert table.mass_matrix_joints == (2,)
    assert table.max_error(count=COUNT).mass_matrix_error < 1e-12
    with pytest.raises(ValueError, match="q"):
        lookup_table(puma, 3).mass_matrix(np.zeros(5))


# --------------------------------------------------------------------------- simplified


def test_simplified_models_and_their_errors(puma):
    light = simplified(puma, drop_bodies_below=0.5)
    np.testing.assert_array_equal(light.mass, [0.0, 17.4, 4.8, 0.82, 0.0, 0.0])
    assert np.all(light.inertia[4:] == 0) and "joint5" in light.name
    no_friction = simplified(puma, drop_friction=True)
    assert np.all(no_friction.viscous == 0) and np.all(no_friction.coulomb_pos == 0)
    err = dynamics_error(puma, no_friction, count=COUNT)
    assert err.mass_matrix_error == 0.0 and err.gravity_error == 0.0
    assert err.velocity_terms_error > 1.0  # the friction it dropped (PUMA joint 1: ~25 N m)
    no_rotor = simplified(puma, drop_rotor_inertia=True)
    err = dynamics_error(puma, no_rotor, count=COUNT)
    assert err.mass_matrix_error == pytest.approx(puma.armature.max(), rel=1e-12)
    assert err.gravity_error == 0.0
    assert dynamics_error(puma, light, count=COUNT).mass_matrix_error > 0.0
    same = simplified(puma)
    np.testing.assert_array_equal(same.mass, puma.mass)
    with pytest.raises(ValueError, match="drop_bodies_below"):
        simplified(puma, drop_bodies_below=-1.0)
    with pytest.raises(ValueError, match="drop_friction"):
        simplified(puma, drop_friction="yes")


def test_simplified_takes_the_symbolic_options(puma):
    """One option set, one spelling: robodyn.simplified and robodyn.symbolic.simplify."""
    import inspect

    from robodyn.symbolic import simplify

    def options(f):
        sig = inspect.signature(f).parameters.values()
        return {p.name: p.default for p in sig if p.kind is p.KEYWORD_ONLY}

    assert options(simplified) == options(simplify)
    with pytest.raises(ValueError, match="small_angle"):
        simplified(puma, small_angle=True)
    # The PUMA model's bodies 5 and 6: largest principal moments 4e-4 and 1.5e-4 kg m².
    point = simplified(puma, drop_inertia_below=1e-3)
    small = np.linalg.eigvalsh(puma.inertia).max(axis=1) < 1e-3
    np.testing.assert_array_equal(small, [False] * 4 + [True] * 2)
    np.testing.assert_array_equal(point.mass, puma.mass)
    np.testing.assert_array_equal(point.inertia[small], 0.0)
    np.testing.assert_array_equal(point.inertia[~small], puma.inertia[~small])
    no_spring = simplified(puma, drop_stiffness=True, drop_rotor_inertia=True)
    assert np.all(no_spring.stiffness == 0) and np.all(no_spring.armature == 0)
    np.testing.assert_array_equal(no_spring.viscous, puma.viscous)


def test_small_angle_model_of_the_one_dof_arm():
    arm = load("one_dof_arm")
    lin = small_angle(arm)
    # J θ̈ + 3.75 θ = Γ exactly: B = 0.0785, K_G = 3.75 (lecture notes 001).
    np.testing.assert_allclose(lin.mass_matrix_ref, [[0.0785]], rtol=1e-12)
    np.testing.assert_allclose(lin.gravity_stiffness, [[3.75]], rtol=1e-8)
    np.testing.assert_allclose(lin.gravity_torque(np.array([0.2])), [3.75 * 0.2], rtol=1e-8)
    # Its error within ±0.1 rad is 3.75 (θ − sin θ) at the ends: 6.25e-4 N m.
    err = dynamics_error(arm, lin, count=COUNT, ranges={0: (-0.1, 0.1)})
    assert err.gravity_error == pytest.approx(3.75 * (0.1 - np.sin(0.1)), rel=2e-2)
    assert err.gravity_error < 3.75 * (0.1 - np.sin(0.1)) * (1 + 1e-6)
    assert err.mass_matrix_error < 1e-15


def test_small_angle_about_a_reference_configuration(puma, rng):
    q_ref = np.array([0.1, 0.8, -2.5, 0.3, 0.5, 0.0])
    lin = small_angle(puma, q_ref=q_ref)
    np.testing.assert_allclose(lin.mass_matrix(q_ref + 0.3), robodyn.mass_matrix(puma, q_ref))
    dq = 1e-4 * rng.normal(size=6)
    # First order: the error of G is O(|δq|²).
    exact = robodyn.gravity_torque(puma, q_ref + dq)
    approx = lin.gravity_torque(q_ref + dq)  # G alone: the springs are spring_torque
    assert np.abs(approx - exact).max() < 1e-6
    np.testing.assert_allclose(lin.gravity_stiffness, lin.gravity_stiffness.T, rtol=0, atol=0)
    # Its potential's gradient is its gravity torque.
    h = 1e-6
    grad = [
        (lin.potential_energy(q_ref + h * e) - lin.potential_energy(q_ref - h * e)) / (2 * h)
        for e in np.eye(6)
    ]
    np.testing.assert_allclose(grad, lin.gravity_torque(q_ref), rtol=1e-6, atol=1e-6)
    with pytest.raises(ValueError, match="q_ref"):
        small_angle(puma, q_ref=np.zeros(3))


def test_joint_ranges():
    arm = load("one_dof_arm")
    lo, hi, periodic = joint_ranges(arm)
    assert lo.tolist() == [-np.pi] and hi.tolist() == [np.pi] and periodic.tolist() == [True]
    lo, hi, periodic = joint_ranges(arm, ranges={"joint1": (-0.5, 0.5)})
    assert lo.tolist() == [-0.5] and periodic.tolist() == [False]
    with pytest.raises(ValueError, match="ranges"):
        joint_ranges(arm, ranges={"joint1": (1.0, 0.0)})


def test_packed_descriptor_layout_and_kernel(rng):
    """The kernels on a hand-made table: a 2-D group (joints 2, 0) filling components
    2 and 0, and a constant group filling component 1; linear against SciPy."""
    from robodyn.simulation._lookup_kernels import (
        AXIS_FIELDS,
        COMPONENTS,
        DIMS,
        HEADER,
        STEP,
        VALUE_OFFSET,
        interpolate,
        pack_groups,
    )

    lo, step, periodic = np.array([-1.0, 0.0, 0.5]), np.array([0.5, 1.0, 0.25]), np.zeros(3)
    grid = rng.normal(size=(4, 5, 2))  # points on joint 2, on joint 0; 2 components
    const = np.array([7.0])
    ints, reals, values = pack_groups(
        [((2, 0), (4, 5), (2, 0), grid.reshape(20, 2)), ((), (), (1,), const)],
        lo,
        step,
        periodic,
    )
    assert ints[0] == 2 and ints[1 + DIMS] == 2 and ints[1 + COMPONENTS] == 2
    assert ints[1 + VALUE_OFFSET] == 0 and list(ints[1 + HEADER : 1 + HEADER + 6]) == [
        2, 0, 4, 5, 2, 0,
    ]  # fmt: skip
    second = 1 + HEADER + 6
    assert ints[second + DIMS] == 0 and ints[second + VALUE_OFFSET] == 40
    assert reals.shape == (2 * AXIS_FIELDS,) and reals[STEP] == 0.25 and reals[4] == 0.5
    q = rng.uniform([-1.0, 0.0, 0.5], [1.0, 0.0, 1.25], size=(50, 3))
    out, grad = np.empty((50, 3)), np.empty((50, 3, 3))
    interpolate(q, ints, reals, values, False, True, out, grad)
    axes = (0.5 + 0.25 * np.arange(4), -1.0 + 0.5 * np.arange(5))
    for c, comp in ((0, 2), (1, 0)):
        want = RegularGridInterpolator(axes, grid[:, :, c])(q[:, [2, 0]])
        np.testing.assert_allclose(out[:, comp], want, rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(out[:, 1], 7.0)
    np.testing.assert_array_equal(grad[:, 1], 0.0)
    np.testing.assert_array_equal(grad[:, :, 1], 0.0)  # nothing depends on joint 1
    h = 1e-7  # bilinear: linear along each axis inside a cell, so differences are exact
    for j in (0, 2):
        dq = np.zeros(3)
        dq[j] = h
        up, down = np.empty((50, 3)), np.empty((50, 3))
        interpolate(q + dq, ints, reals, values, False, False, up, grad[:0])
        interpolate(q - dq, ints, reals, values, False, False, down, grad[:0])
        np.testing.assert_allclose(grad[:, [0, 2], j], (up - down)[:, [0, 2]] / (2 * h), atol=1e-6)
