"""Identification, part 1: the regressor, the parameter vector, base parameters, filtering.

Oracles: ``robodyn.inverse_dynamics`` (Y π = Γ), Pinocchio 4.1's
``computeJointTorqueRegressor`` (same parameter order and frames, column by column), the
closed forms of the 2R arm of lecture notes 003, the closed-form grouping rules of
Gautier & Khalil (IEEE T-RA 6(3) 1990, doi:10.1109/70.56655) for the base-parameter
counts, and an independent numeric rank: the SVD of torques of many random physical
models built without this module.
"""

from __future__ import annotations

import numpy as np
import pytest

import robodyn
from conftest import BATCH, JIT_DISABLED
from random_models import random_inertia, random_model
from robodyn import Actuator, ModelError, models
from robodyn.identification import (
    base_parameters,
    filter_measurements,
    parameter_count,
    parameter_names,
    parameters,
    regressor,
    spring_torque,
    with_parameters,
)

ROBOTS = ("panda", "ur5", "puma560")


def _states(model, count, rng):
    span = np.where(model.kind == 0, np.pi, 1.0)
    lo = np.where(np.isfinite(model.q_min), model.q_min, -span)
    hi = np.where(np.isfinite(model.q_max), model.q_max, span)
    q = rng.uniform(lo, hi, size=(count, model.n))
    return q, rng.normal(size=(count, model.n)), rng.normal(size=(count, model.n))


def _with_friction(model, rng, stiffness=0.0):
    acts = [
        Actuator(
            gear_ratio=float(rng.choice([-50.0, 1.0, 7.5])),
            rotor_inertia=float(rng.uniform(1e-5, 1e-3)),
            viscous=float(rng.uniform(0.0, 2.0)),
            coulomb_pos=float(rng.uniform(0.0, 1.0)),
            coulomb_neg=float(rng.uniform(0.0, 1.0)),
            stiffness=stiffness,
            rest=float(rng.uniform(-0.5, 0.5)),
        )
        for _ in range(model.n)
    ]
    return model.replace(actuators=acts)


# --- the regressor ---------------------------------------------------------------------


@pytest.mark.parametrize("name", ROBOTS)
def test_regressor_times_parameters_is_inverse_dynamics(name, rng):
    model = models.load(name)
    if name != "puma560":  # PUMA has its published friction; give the others some
        model = _with_friction(model, rng)
    q, qd, qdd = _states(model, max(BATCH, 200 if not JIT_DISABLED else 0), rng)
    qd[0, 0] = 0.0  # Coulomb friction is 0 at rest
    y = regressor(model, q, qd, qdd)
    assert y.shape == (q.shape[0], model.n, 14 * model.n)
    tau = robodyn.inverse_dynamics(model, q, qd, qdd)
    np.testing.assert_allclose(y @ parameters(model), tau, rtol=1e-10, atol=1e-10)
    y0 = regressor(model, q, qd, qdd, actuators=False)
    np.testing.assert_array_equal(y0, y[..., : 10 * model.n])
    tau0 = robodyn.inverse_dynamics(model, q, qd, qdd, actuators=False)
    np.testing.assert_allclose(
        y0 @ parameters(model, actuators=False), tau0, rtol=1e-10, atol=1e-10
    )


@pytest.mark.parametrize("tree", [False, True])
def test_regressor_on_random_trees_with_prismatic_joints_and_springs(tree, rng):
    model = _with_friction(random_model(rng, 7, tree=tree, prismatic=0.4), rng, stiffness=3.0)
    q, qd, qdd = _states(model, BATCH, rng)
    g = np.array([1.0, -2.0, -9.0])
    tau = robodyn.inverse_dynamics(model, q, qd, qdd, gravity=g)
    y = regressor(model, q, qd, qdd, gravity=g)
    np.testing.assert_allclose(
        y @ parameters(model) + spring_torque(model, q), tau, rtol=1e-10, atol=1e-10
    )


@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_regressor_columns_equal_pinocchio(name, example_urdf, rng):
    """Pinocchio's joint torque regressor uses the same 10 parameters per joint frame."""
    pin = pytest.importorskip("pinocchio")
    path = str(example_urdf(name))
    model = robodyn.load_urdf(path)
    pm = pin.buildModelFromUrdf(path)
    pd = pm.createData()
    ids = [pm.getJointId(nm) for nm in model.joint_names]
    if pm.nq != pm.nv:
        pytest.skip("continuous joints")
    rows = np.array([pm.joints[j].idx_v for j in ids])
    cols = np.concatenate([10 * (j - 1) + np.arange(10) for j in ids])
    q, qd, qdd = _states(model, 5, rng)
    y = regressor(model, q, qd, qdd, actuators=False)
    for s in range(q.shape[0]):
        args = []
        for x in (q[s], qd[s], qdd[s]):
            full = np.zeros(pm.nv)
            full[rows] = x
            args.append(full)
        yp = np.asarray(pin.computeJointTorqueRegressor(pm, pd, *args))[rows][:, cols]
        np.testing.assert_allclose(y[s], yp, rtol=0, atol=1e-11)


def test_regressor_batch_contract(rng):
    model = models.load("puma560")
    q, qd, qdd = _states(model, 6, rng)
    keep = [a.copy() for a in (q, qd, qdd)]
    y = regressor(model, q.reshape(2, 3, 6), qd.reshape(2, 3, 6), qdd.reshape(2, 3, 6))
    assert y.shape == (2, 3, 6, 84)
    for s in range(6):
        one = regressor(model, q[s], qd[s], qdd[s])
        assert one.shape == (6, 84)
        np.testing.assert_array_equal(one, y.reshape(6, 6, 84)[s])
    for a, b in zip((q, qd, qdd), keep, strict=True):
        np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError, match="qd"):
        regressor(model, q, qd[:, :5], qdd)
    with pytest.raises(ValueError, match="qdd has leading shape"):
        regressor(model, q, qd, qdd[:3])


# --- the parameter vector --------------------------------------------------------------


def test_parameters_of_the_2r_arm_closed_form():
    """Lecture notes 003 arm: body 1 (frame at joint 1, x along the link) has its CoM at
    (lc1, 0, 0) and I_zz about the joint = I1 + m1 lc1² (parallel axes)."""
    l1, lc1, m1, i1 = 0.5, 0.2, 2.0, 0.03
    arm = models.load("planar_2r", l1=l1, lc1=lc1, m1=m1, I1=i1)
    pi = parameters(arm, actuators=False)
    expect = [m1, m1 * lc1, 0.0, 0.0, 0.0, 0.0, i1 + m1 * lc1**2, 0.0, 0.0, i1 + m1 * lc1**2]
    np.testing.assert_allclose(pi[:10], expect, rtol=1e-14, atol=1e-15)
    assert parameter_count(arm) == 28 and parameter_count(arm, actuators=False) == 20


@pytest.mark.parametrize("name", [*ROBOTS, "random"])
def test_with_parameters_round_trips(name, rng):
    model = random_model(rng, 5, tree=True) if name == "random" else models.load(name)
    model = _with_friction(model, rng, stiffness=1.5) if name == "random" else model
    pi = parameters(model)
    back = with_parameters(model, pi)
    np.testing.assert_allclose(parameters(back), pi, rtol=1e-14, atol=1e-16)
    np.testing.assert_allclose(back.mass, model.mass, rtol=0, atol=0)
    np.testing.assert_allclose(back.com, model.com, rtol=1e-15, atol=1e-16)
    np.testing.assert_allclose(back.inertia, model.inertia, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(back.armature, model.armature, rtol=1e-15)
    for f in ("gear_ratio", "viscous", "coulomb_pos", "coulomb_neg", "stiffness", "rest"):
        np.testing.assert_array_equal(getattr(back, f), getattr(model, f))
    q, qd, qdd = _states(model, 5, rng)
    np.testing.assert_allclose(
        robodyn.inverse_dynamics(back, q, qd, qdd),
        robodyn.inverse_dynamics(model, q, qd, qdd),
        rtol=1e-12,
        atol=1e-12,
    )


def test_with_parameters_sets_what_it_is_given():
    model = models.load("puma560")
    m2, c2 = 2.0, np.array([0.1, -0.2, 0.3])
    ic = np.array([[0.05, 0.001, -0.002], [0.001, 0.06, 0.003], [-0.002, 0.003, 0.07]])
    io = ic + m2 * (c2 @ c2 * np.eye(3) - np.outer(c2, c2))
    pi = parameters(model)
    pi[10:20] = [m2, *(m2 * c2), io[0, 0], io[0, 1], io[1, 1], io[0, 2], io[1, 2], io[2, 2]]
    pi[60 + 4 * 2 : 60 + 4 * 3] = [0.3, 0.4, 0.5, 0.6]  # actuator 3
    m = with_parameters(model, pi)
    assert m.mass[1] == 2.0
    np.testing.assert_allclose(m.com[1], c2, rtol=1e-15)
    np.testing.assert_allclose(m.inertia[1], ic, rtol=1e-13, atol=1e-16)
    assert m.armature[2] == pytest.approx(0.3, rel=1e-15)
    assert m.rotor_inertia[2] == pytest.approx(0.3 / model.gear_ratio[2] ** 2, rel=1e-15)
    assert (m.viscous[2], m.coulomb_pos[2], m.coulomb_neg[2]) == (0.4, 0.5, 0.6)
    rigid = with_parameters(model, parameters(model, actuators=False), actuators=False)
    np.testing.assert_array_equal(rigid.rotor_inertia, model.rotor_inertia)


def test_with_parameters_rejects_bad_input():
    model = models.load("planar_2r")
    pi = parameters(model)
    with pytest.raises(ValueError, match=r"pi must have shape \(28,\)"):
        with_parameters(model, pi[:-1])
    with pytest.raises(ValueError, match="non-finite"):
        with_parameters(model, np.where(np.arange(28) == 3, np.nan, pi))
    bad = pi.copy()
    bad[0] = -1.0
    with pytest.raises(ValueError, match="body 1 .* mass -1.0 < 0"):
        with_parameters(model, bad)
    bad = pi.copy()
    bad[10] = 0.0
    with pytest.raises(ValueError, match="body 2 .* massless"):
        with_parameters(model, bad)
    bad = pi.copy()
    bad[19] = -1.0  # ZZ2 < 0: not a physical inertia
    with pytest.raises(ModelError, match="joint2"):
        with_parameters(model, bad)
    bad = pi.copy()
    bad[21] = -0.1  # negative viscous friction
    with pytest.raises(ModelError, match="joint1"):
        with_parameters(model, bad)


def test_parameter_names():
    names = parameter_names(models.load("puma560"))
    assert len(names) == 84 and len(set(names)) == 84
    first = ("m1", "MX1", "MY1", "MZ1", "XX1", "XY1", "YY1", "XZ1", "YZ1", "ZZ1")
    assert names[:10] == first
    assert names[20 + 3] == "MZ3" and names[60:64] == ("Ia1", "Fv1", "Fsp1", "Fsn1")
    assert len(parameter_names(models.load("puma560"), actuators=False)) == 60


# --- base parameters -------------------------------------------------------------------


def _torque_rank(model, actuators, rng):
    """rank of Y, computed without this module: Γ of many random physical models.

    Γ_k = Y π_k stacked for K > p random parameter sets π_k (which span R^p almost
    surely) has the rank of the stacked Y. The models come from ``Model.replace`` and
    ``inverse_dynamics`` only.
    """
    p = (14 if actuators else 10) * model.n
    count = max(30 if JIT_DISABLED else 60, int(np.ceil(3 * p / model.n)))
    q, qd, qdd = _states(model, count, rng)
    cols = []
    for _ in range(p + 10):
        mass = rng.uniform(0.5, 5.0, model.n)
        acts = [
            Actuator(
                gear_ratio=float(model.gear_ratio[j]),
                rotor_inertia=float(rng.uniform(0.1, 1.0) / model.gear_ratio[j] ** 2),
                viscous=float(rng.uniform(0.1, 1.0)),
                coulomb_pos=float(rng.uniform(0.1, 1.0)),
                coulomb_neg=float(rng.uniform(0.1, 1.0)),
            )
            for j in range(model.n)
        ]
        m = model.replace(
            mass=mass,
            com=rng.uniform(-0.3, 0.3, (model.n, 3)),
            inertia=np.array([random_inertia(rng, mk) for mk in mass]),
            actuators=acts,
        )
        cols.append(robodyn.inverse_dynamics(m, q, qd, qdd, actuators=actuators).ravel())
    s = np.linalg.svd(np.array(cols).T, compute_uv=False)
    rank = int(np.count_nonzero(s > 1e-9 * s[0]))
    assert s[rank - 1] > 1e4 * s[rank], "no clear gap in the singular values"
    return rank


# Counts by the rules of Gautier & Khalil (1990): a revolute link keeps at most 7 of its
# 10 parameters (YY, MZ, M regroup into its parent: XXR = XX − YY, ZZR = ZZ + YY);
# link 1, rotating about a fixed axis, keeps ZZR1 only when that axis is along gravity
# (PUMA 560, Panda), and ZZR1, MXR1, MY1 when gravity is across it (the vertical 2R
# arm); a link turning about an axis parallel to all earlier ones keeps ZZ, MX, MY
# (2R link 2). The armature Ia_j joins ZZR_j when ω_j · z_j = q̇_j (joint 1; joint 2 of
# the PUMA and Panda, perpendicular to joint 1), else it is a base parameter; viscous
# and the two Coulomb coefficients are 3 more per joint.
#   2R:    rigid 3 + 3 = 6;       with actuators 6 + Ia2 + 2·3 = 13
#   PUMA:  rigid 1 + 5·7 = 36;    with actuators 36 + Ia3..Ia6 + 6·3 = 58
#   Panda: rigid 1 + 6·7 = 43;    with actuators 43 + Ia3..Ia7 + 7·3 = 69
COUNTS = {"planar_2r": (6, 13), "puma560": (36, 58), "panda": (43, 69)}


@pytest.mark.parametrize("name", list(COUNTS))
@pytest.mark.parametrize("actuators", [False, True])
def test_base_parameter_counts(name, actuators, rng):
    model = models.load(name)
    base = base_parameters(model, actuators=actuators)
    assert base.count == COUNTS[name][actuators]
    assert base.count == _torque_rank(model, actuators, rng)
    assert len(base.names) == len(base.groupings) == base.count
    assert base.matrix.shape == (base.count, parameter_count(model, actuators=actuators))


@pytest.mark.parametrize("name", [*ROBOTS, "planar_2r", "tree"])
def test_base_regressor_reproduces_the_torques(name, rng):
    model = random_model(rng, 6, tree=True) if name == "tree" else models.load(name)
    model = _with_friction(model, rng) if name in ("tree", "panda") else model
    base = base_parameters(model)
    q, qd, qdd = _states(model, BATCH, rng)
    beta = base.from_standard(parameters(model))
    yb = base.regressor(regressor(model, q, qd, qdd))
    np.testing.assert_allclose(
        yb @ beta, robodyn.inverse_dynamics(model, q, qd, qdd), rtol=1e-9, atol=1e-9
    )


def test_base_parameters_of_the_2r_arm_closed_form():
    """Lecture notes 003 arm: H11 = I1 + m1 lc1² + I2 + m2 (l1² + lc2² + 2 l1 lc2 cos θ2),
    G1 = (m1 lc1 + m2 l1) g cos θ1 + m2 lc2 g cos(θ1 + θ2): the base parameters are
    ZZR1 = I1 + m1 lc1² + m2 l1² (+ Ia1), MXR1 = m1 lc1 + m2 l1, ZZ2 = I2 + m2 lc2²,
    MX2 = m2 lc2, and MY1 = MY2 = 0 for this arm."""
    l1, l2, lc1, lc2, m1, m2, i1, i2 = 0.5, 0.4, 0.2, 0.15, 2.0, 1.5, 0.04, 0.02
    arm = models.load("planar_2r", l1=l1, l2=l2, lc1=lc1, lc2=lc2, m1=m1, m2=m2, I1=i1, I2=i2)
    arm = arm.replace(actuators=[Actuator(gear_ratio=10.0, rotor_inertia=1e-3)] * 2)
    base = base_parameters(arm)
    assert base.names[:6] == ("MX1", "MY1", "ZZ1", "MX2", "MY2", "ZZ2")
    assert base.groupings[:6] == (
        "MX1 + 0.5·m2",
        "MY1",
        "ZZ1 + 0.25·m2 + Ia1",
        "MX2",
        "MY2",
        "ZZ2",
    )
    beta = dict(zip(base.names, base.from_standard(parameters(arm)), strict=True))
    assert beta["ZZ1"] == pytest.approx(i1 + m1 * lc1**2 + m2 * l1**2 + 0.1, rel=1e-12)
    assert beta["MX1"] == pytest.approx(m1 * lc1 + m2 * l1, rel=1e-12)
    assert beta["ZZ2"] == pytest.approx(i2 + m2 * lc2**2, rel=1e-12)
    assert beta["MX2"] == pytest.approx(m2 * lc2, rel=1e-12)
    assert abs(beta["MY1"]) < 1e-15 and abs(beta["MY2"]) < 1e-15
    assert beta["Ia2"] == pytest.approx(0.1, rel=1e-12)
    assert "XX2" in [base.standard_names[k] for k in base.unidentifiable]


def test_base_parameters_do_not_depend_on_the_values(rng):
    puma = models.load("puma560")
    other = puma.replace(
        mass=rng.uniform(1.0, 3.0, 6),
        com=rng.uniform(-0.1, 0.1, (6, 3)),
        inertia=np.array([random_inertia(rng, 1.0) for _ in range(6)]),
    )
    a, b = base_parameters(puma), base_parameters(other, seed=3)
    np.testing.assert_array_equal(a.independent, b.independent)
    np.testing.assert_allclose(a.regrouping, b.regrouping, rtol=1e-9, atol=1e-12)
    assert a.groupings[0].startswith("ZZ1 + YY2 + 0.208966·m3")  # a2² + d3² (m²)
    assert "ZZ6" in a.names and "Ia1" not in a.names and "Ia2" not in a.names
    assert "base parameters" in str(a)


def test_base_parameters_rejects_bad_arguments():
    arm = models.load("planar_2r")
    with pytest.raises(ValueError, match="samples"):
        base_parameters(arm, samples=3)
    with pytest.raises(ValueError, match="tol"):
        base_parameters(arm, tol=0.0)
    base = base_parameters(arm)
    with pytest.raises(ValueError, match="pi must have shape"):
        base.from_standard(np.zeros(5))
    with pytest.raises(ValueError, match="y must have shape"):
        base.regressor(np.zeros((2, 5)))


# --- filtering of measured data --------------------------------------------------------


def test_filter_measurements_on_a_noisy_sinusoid(rng):
    """q = A sin(ωt) at 1 kHz with noise 10⁻³ A (σ), τ = 3 cos(ωt) with noise 1 %:
    after a 10 Hz, order-4 zero-phase Butterworth (on τ too, when asked) and central
    differences, away from
    the first and last 0.5 s: q within 0.1 % of A, q̇ within 1 % of Aω, q̈ within 4 %
    of Aω², τ within 1 % (measured: 0.04 %, 0.2 %, 1.6 %, 0.4 %). At the ends, with the
    3-cut-off-period odd padding: q̇ within 5 %, q̈ within 20 % (measured 1.5 %, 6.6 %)."""
    fs, amp, w = 1000.0, 0.5, 2 * np.pi
    t = np.arange(5000) / fs
    q = amp * np.sin(w * t) + rng.normal(size=t.size) * 1e-3 * amp
    tau = 3.0 * np.cos(w * t) + rng.normal(size=t.size) * 0.03
    full = filter_measurements(t, q, tau, cutoff_hz=10.0, order=4, tau_cutoff_hz=10.0)
    assert full.q.shape == full.qd.shape == full.tau.shape == (5000, 1)
    m = full.trimmed(500)
    tt = m.t
    assert np.abs(m.q[:, 0] - amp * np.sin(w * tt)).max() < 1e-3 * amp
    assert np.abs(m.qd[:, 0] - amp * w * np.cos(w * tt)).max() < 0.01 * amp * w
    assert np.abs(m.qdd[:, 0] + amp * w**2 * np.sin(w * tt)).max() < 0.04 * amp * w**2
    assert np.abs(m.tau[:, 0] - 3.0 * np.cos(w * tt)).max() < 0.03
    assert np.abs(full.qd[:, 0] - amp * w * np.cos(w * t)).max() < 0.05 * amp * w
    assert np.abs(full.qdd[:, 0] + amp * w**2 * np.sin(w * t)).max() < 0.2 * amp * w**2
    raw = filter_measurements(t, q, tau, cutoff_hz=10.0)  # τ unfiltered by default
    np.testing.assert_array_equal(raw.tau[:, 0], tau)
    np.testing.assert_array_equal(raw.q, full.q)
    traj = m.trajectory
    assert traj.q.shape == (4000, 1) and traj.rate == pytest.approx(fs)


def test_filter_measurements_rejects_bad_input():
    t = np.arange(100) * 0.01
    q = np.zeros((100, 2))
    with pytest.raises(ValueError, match="cutoff_hz must be in"):
        filter_measurements(t, q, cutoff_hz=60.0)
    with pytest.raises(ValueError, match="uniformly spaced"):
        filter_measurements(t**2, q, cutoff_hz=5.0)
    with pytest.raises(ValueError, match="q must have shape"):
        filter_measurements(t, q[:50], cutoff_hz=5.0)
    with pytest.raises(ValueError, match="tau has 1 joints"):
        filter_measurements(t, q, np.zeros(100), cutoff_hz=5.0)
    with pytest.raises(ValueError, match="order"):
        filter_measurements(t, q, cutoff_hz=5.0, order=0)
    with pytest.raises(ValueError, match="count"):
        filter_measurements(t, q, cutoff_hz=5.0).trimmed(50)
