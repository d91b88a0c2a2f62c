"""The README's API tour runs as written (with a real Panda URDF for 'panda.urdf') and
its numbers are right; the operation counts the README and docs/symbolic.md quote are
the generated code's."""

from __future__ import annotations

import doctest
import pathlib
import re

import numpy as np
import pytest

import robodyn

ROOT = pathlib.Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
SYMBOLIC_DOC = ROOT / "docs" / "symbolic.md"
G0 = 9.80665  # standard gravity, m/s² (the tour's 15 g)


@pytest.fixture(scope="module")
def tour(example_urdf):
    """The variables the README's first python block leaves behind."""
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "the README has no python example"
    code = blocks[0].replace('"panda.urdf"', repr(str(example_urdf("panda"))))
    scope: dict = {}
    exec(compile(code, str(README), "exec"), scope)  # the project's own README, not input
    return scope


def test_tour_states_lie_within_the_joint_limits(tour):
    puma, q = tour["puma"], tour["q"]
    assert q.shape == (100_000, puma.n)
    assert np.all(q >= puma.q_min) and np.all(q <= puma.q_max)


def test_tour_inverse_kinematics_reaches_all_100_targets(tour):
    """Targets from poses inside the limits are all reachable: 100 of 100 succeed, and
    the poses of the solutions (frame_pose) match the targets to 1e-9 m and rotation
    matrices to 1e-9 (the solver's own tolerance is 1e-12)."""
    puma, ik, tool = tour["puma"], tour["ik"], tour["tool"]
    assert ik.q.shape == (100, puma.n)
    assert int(np.count_nonzero(ik.success)) == 100, set(ik.reason)
    reached = robodyn.frame_pose(puma, ik.q, "tool")
    np.testing.assert_allclose(reached[:, :3, 3], tool[:100, :3, 3], rtol=0, atol=1e-9)
    np.testing.assert_allclose(reached[:, :3, :3], tool[:100, :3, :3], rtol=0, atol=1e-9)


def test_tour_dynamics_round_trip_and_closed_forms(tour):
    """forward_dynamics(inverse_dynamics(q̈)) = q̈; at rest Γ = B q̈ + G (docs/conventions.md:
    friction is 0 at q̇ = 0, the PUMA has no springs); τ = Jᵀ F + G for the static
    push (robodyn.static_torques' docstring)."""
    puma, q0 = tour["puma"], tour["q"][0]
    np.testing.assert_allclose(tour["qdd_back"], tour["qdd"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(
        tour["tau"], tour["B"] @ tour["qdd"] + tour["rigid"][0], rtol=1e-12, atol=1e-12
    )
    np.testing.assert_allclose(tour["C"], 0.0, atol=0)  # q̇ = 0
    np.testing.assert_allclose(tour["G"], tour["rigid"][0], rtol=1e-12, atol=1e-12)  # G alone
    force = np.array([0, 0, -10.0, 0, 0, 0])
    hold = tour["J"].T @ force + tour["rigid"][0]  # the push and the arm's weight
    np.testing.assert_allclose(tour["hold"], hold, rtol=1e-12, atol=1e-12)
    # The local Jacobian is the world one in the tool's axes: diag(Rᵀ, Rᵀ) J.
    r = robodyn.frame_pose(puma, q0, "tool")[:3, :3]
    rot = np.kron(np.eye(2), r.T)
    np.testing.assert_allclose(tour["J_local"], rot @ tour["J"], rtol=0, atol=1e-12)
    assert tour["poses"].shape == (100_000, 6, 4, 4) and tour["Jc"].shape == (6, 6, 6)


def test_tour_derivatives_and_rollouts(tour):
    """The derivatives against central differences of inverse_dynamics (h = 1e-6: error
    ~ h² + ε/h), linearize's lower rows against forward_dynamics_derivatives, and the
    batch of rollouts: its shape, and rollout 3 equal to its own single run."""
    puma, q0, qd, qdd = tour["puma"], tour["q"][0], tour["qd"], tour["qdd"]
    h, eye = 1e-6, np.eye(puma.n)
    fd = np.stack(
        [
            robodyn.inverse_dynamics(puma, q0 + h * e, qd, qdd)
            - robodyn.inverse_dynamics(puma, q0 - h * e, qd, qdd)
            for e in eye
        ],
        axis=1,
    ) / (2 * h)
    np.testing.assert_allclose(tour["dtau_dq"], fd, rtol=0, atol=1e-6)
    a, bu = tour["A"], tour["Bu"]
    assert a.shape == (12, 12) and bu.shape == (12, 6)
    np.testing.assert_array_equal(a[:6, 6:], eye)
    np.testing.assert_allclose(bu[6:] @ tour["B"], eye, atol=1e-9)  # B⁻¹ B
    runs = tour["runs"]
    assert runs.q.shape == (8, 501, 6) and runs.t.shape == (501,)
    one = robodyn.simulate(puma, tour["hold_pd"], 0.5, tour["q"][3], method="rk4", dt=1e-3)
    np.testing.assert_allclose(runs.q[3], one.q, rtol=0, atol=1e-14)


def test_tour_report_numbers(tour):
    """The 15 g ellipse: the planned acceleration peaks at 15 g, the tool follows the
    planned path (IK to 1e-12, checked at 1e-9 m), the summary is the arrays' max / RMS,
    and the 1 kg load adds its weight −J_pᵀ m g to the gravity term."""
    puma, path, report = tour["puma"], tour["path"], tour["report"]
    acc = np.linalg.norm(path.cartesian["acceleration"], axis=1)
    assert acc.max() == pytest.approx(15 * G0, rel=1e-9)
    traced = robodyn.frame_pose(puma, path.q, "tool")[:, :3, 3]
    np.testing.assert_allclose(traced, path.cartesian["position"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(report.peak_torque, np.abs(report.tau).max(0), rtol=1e-15)
    np.testing.assert_allclose(
        report.rms_motor_torque, np.sqrt(np.mean(report.motor_tau**2, axis=0)), rtol=1e-12
    )
    bare = robodyn.torque_report(puma, path)
    jac = robodyn.jacobian(puma, path.q, "tool")[:, :3]
    weight = -np.einsum("sij,i->sj", jac, 1.0 * puma.gravity)
    np.testing.assert_allclose(
        report.terms["gravity"] - bare.terms["gravity"], weight, rtol=1e-10, atol=1e-10
    )


def test_tour_pendulum_closed_form(tour):
    """The built pendulum: 1 kg at 0.5 m below a y hinge, G(θ) = m g l_c sin θ."""
    pendulum = tour["pendulum"]
    np.testing.assert_allclose(
        robodyn.frame_pose(pendulum, np.zeros(1), "tool")[:3, 3], [0, 0, -1.0], atol=1e-15
    )
    theta = np.linspace(-3.0, 3.0, 13)[:, None]
    zero = np.zeros_like(theta)
    g = robodyn.inverse_dynamics(pendulum, theta, zero, zero)
    np.testing.assert_allclose(g, 1.0 * 9.81 * 0.5 * np.sin(theta), rtol=1e-13, atol=1e-14)


def _quoted_counts():
    """(mul, add, func) as the README and docs/symbolic.md quote them for the PUMA 560."""
    readme = re.search(
        r"PUMA 560\s+inverse dynamics:\s+(\d+) multiplications,\s+(\d+) additions,\s+"
        r"(\d+) sin/cos",
        README.read_text(),
    )
    assert readme, "the README's op-count sentence moved: update this pattern"
    doc = SYMBOLIC_DOC.read_text()
    comment = re.search(r"\{'mul': (\d+), 'add': (\d+), 'func': (\d+)\}", doc)
    row = re.search(
        r"\| robodyn customized Newton-Euler \| (\d+) \| (\d+) \(\+ (\d+) sin/cos\)", doc
    )
    assert comment and row, "docs/symbolic.md's op counts moved: update these patterns"
    return [tuple(int(x) for x in m.groups()) for m in (readme, comment, row)]


def test_quoted_op_counts_are_the_generated_codes():
    """The generated C code of the PUMA 560's numeric inverse dynamics (customized
    Newton-Euler, no friction, as docs/symbolic.md states) counts exactly what the README
    and docs/symbolic.md say, so they cannot drift."""
    from robodyn import symbolic as rs

    puma = robodyn.models.load("puma560")
    ops = rs.generate(rs.newton_euler(puma, actuators=False), target="c").op_count
    for quoted in _quoted_counts():
        assert quoted == (ops["mul"], ops["add"], ops["func"])


def test_docstring_examples_run():
    for module in (robodyn.model, robodyn.models):
        failures, _ = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
        assert failures == 0, module.__name__


@pytest.fixture(scope="module")
def closed_tour():
    """The variables the README's closed-chain block leaves behind."""
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    code = next(b for b in blocks if "closed.assemble" in b)
    mjcf = ROOT / "tests" / "io" / "data" / "mjcf" / "rusr.xml"
    code = code.replace('"tests/io/data/mjcf/rusr.xml"', repr(str(mjcf)))
    scope: dict = {}
    exec(compile(code, str(README), "exec"), scope)  # the project's own README, not input
    return scope


def test_closed_chain_tour_runs_and_its_comments_hold(closed_tour):
    t = closed_tour
    assert t["motion"].success.all() and t["tau"].shape == (721, 1)
    np.testing.assert_allclose(t["qdd"], t["motion"].qdd, atol=1e-9)
    assert t["B_a"].shape == (721, 1, 1) and (t["B_a"] > 0).all()
    assert t["pin"].shape == (721, 2)
    assert t["free"].closure_residual.max() < 1e-9
    assert (t["mob"].grubler, t["mob"].mobility) == (0, 1)
    assert isinstance(t["loop"], robodyn.ClosedChain) and t["loop"].n == 4


def test_delta_table_is_what_the_report_computes():
    """The README's Delta table (Γmax, Γrms, Γm max, Γm rms per motor) is the report's."""
    text = README.read_text()
    block = text[text.index("robodyn report delta") :]
    rows = re.findall(r"^(motor_\d)\s+([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)", block, re.M)
    assert [r[0] for r in rows[:3]] == ["motor_1", "motor_2", "motor_3"]
    delta = robodyn.models.load("delta")
    path = robodyn.cartesian.ellipse(delta, peak_acceleration=15 * G0)
    report = robodyn.torque_report(delta, path, payload=1.0)
    quoted = np.array([[float(x) for x in r[1:]] for r in rows[:3]])
    computed = np.column_stack(
        [
            np.abs(report.tau).max(axis=0),
            np.sqrt((report.tau**2).mean(axis=0)),
            np.abs(report.motor_tau).max(axis=0),
            np.sqrt((report.motor_tau**2).mean(axis=0)),
        ]
    )
    np.testing.assert_allclose(computed, quoted, rtol=6e-4)


def test_sizing_example_runs_and_its_drives_pass():
    """The README's sizing block (its second python block) runs as written: the 0.5 g
    ellipse with 1 kg finds a passing pair per joint in the bundled catalog, check()
    of that choice agrees, and the sweep has one row per payload and acceleration."""
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    code = next(b for b in blocks if "robodyn.sizing" in b)
    scope: dict = {}
    exec(compile(code, str(README), "exec"), scope)  # the project's own README, not input
    choice, verdict, cases = scope["choice"], scope["verdict"], scope["cases"]
    assert choice.success and verdict.success
    np.testing.assert_allclose(verdict.utilisation, choice.check.utilisation, rtol=1e-12)
    assert len(cases) == 4
    assert list(cases.column("payload_kg")) == [0.0, 0.0, 1.0, 1.0]


def test_tour_state_space_operational_space_and_a_function_input(tour):
    """The tour's state-space model is linearize's (A, B); F = Λ ẍ + μ + p equals J⁻ᵀ Γ
    for the PUMA (non-redundant) at rest with q̈ = 1 (docs/operational_space.md); τ(t) = G
    holds the arm still, so the simulated q stays at q[0] (friction is 0 at rest and the
    PUMA has no springs)."""
    puma, q0, qd, qdd = tour["puma"], tour["q"][0], tour["qd"], tour["qdd"]
    np.testing.assert_array_equal(tour["ss"].A, tour["A"])
    np.testing.assert_array_equal(tour["ss"].B, tour["Bu"])
    osm, jac = tour["osm"], robodyn.jacobian(puma, q0, "tool")
    xdd = jac @ qdd + robodyn.frame_acceleration_bias(puma, q0, qd, "tool")
    force = osm.inertia @ xdd + osm.bias + osm.gravity
    np.testing.assert_allclose(jac.T @ force, tour["tau"], rtol=1e-9, atol=1e-9)
    held = tour["held"].q
    np.testing.assert_allclose(held, np.broadcast_to(q0, held.shape), rtol=0, atol=1e-9)


def test_tour_elastic_comparison(tour):
    """The tour's elastic PUMA: the rigid torques are torque_report's, the elastic ones
    the elastic inverse model's at each sample, and the quoted first resonance holds."""
    effects, sine = tour["effects"], tour["sine"]
    rigid = robodyn.torque_report(tour["puma"], sine)
    np.testing.assert_array_equal(effects.tau_rigid, rigid.tau)
    k = 137
    inv = robodyn.elastic_inverse_dynamics(
        tour["soft"], sine.q[k], sine.qd[k], sine.qdd[k], sine.qddd[k], sine.qdddd[k]
    )
    np.testing.assert_allclose(effects.tau_elastic[k], inv.tau, rtol=1e-12, atol=1e-12)
    assert round(effects.lowest_resonance, 1) == 10.6
    assert 0 < effects.relative_difference.max() < 0.01  # under 1 % on this slow motion
