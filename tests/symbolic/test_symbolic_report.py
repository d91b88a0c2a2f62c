"""Readable output (the lectures' term-by-term torques, compact forms, LaTeX, the report)
and the equivalence check's exact and numeric answers.

The grouping is lecture notes 001's ("Inverse dynamic model dependencies"): acceleration
terms, square velocity terms (centrifugal q̇_j², Coriolis q̇_j q̇_k) and gravity terms;
the planar 2R values are lecture notes 003's h = m2 l1 lc2 sin θ2 (with +h θ̇1² in τ2,
shared/seeds/README.md).
"""

from __future__ import annotations

import pytest
import sympy as sp

import robodyn
from robodyn.symbolic import (
    compact,
    equivalent,
    lagrange,
    newton_euler,
    report,
    tau_terms,
    to_latex,
)


@pytest.fixture(scope="module")
def arm():
    model = robodyn.models.load("planar_2r")
    return lagrange(model, parameters="symbolic", actuators=False), newton_euler(
        model, parameters="symbolic", actuators=False
    )


def test_tau_terms_follow_the_lectures(arm):
    lag, ne = arm
    m2, l1, lc2 = (sp.Symbol(s, real=True) for s in ("m2", "l1", "lc2"))
    h = m2 * l1 * lc2 * sp.sin(lag.q[1])
    t1, t2 = tau_terms(lag)
    assert equivalent(t1["centrifugal"][1], -h).equal  # −h θ̇2²
    assert equivalent(t1["coriolis"][(0, 1)], -2 * h).equal  # −2h θ̇1 θ̇2
    assert equivalent(t2["centrifugal"][0], h).equal  # +h θ̇1²
    assert t2["coriolis"] == {}
    for a, b in zip(tau_terms(lag), tau_terms(ne), strict=True):  # both methods, same split
        for key in ("inertial", "centrifugal", "coriolis"):
            assert a[key].keys() == b[key].keys()
            for k in a[key]:
                assert equivalent(a[key][k], b[key][k]).equal
        assert equivalent(a["gravity"], b["gravity"]).equal
    parts = t1
    total = (
        sum(c * lag.qdd[j] for j, c in parts["inertial"].items())
        + sum(c * lag.qd[j] ** 2 for j, c in parts["centrifugal"].items())
        + sum(c * lag.qd[j] * lag.qd[k] for (j, k), c in parts["coriolis"].items())
        + parts["gravity"]
    )
    assert equivalent(total, lag.tau[0]).equal


def test_compact_forms_and_latex(arm):
    lag, ne = arm
    g1 = compact(lag.G[0])
    assert g1.has(sp.cos(lag.q[0] + lag.q[1]))
    assert equivalent(g1, lag.G[0]).equal
    tex = to_latex(lag)
    assert set(tex) == {"B", "C", "G", "tau"}
    for word in ("inertial", "centrifugal", "Coriolis", "gravity"):
        assert rf"\text{{{word}}}" in tex["tau"]
    assert r"l_{c2}" in tex["B"] and r"\ddot{q}_{1}" in tex["tau"]
    assert r"\cos{\left(q_{1} + q_{2} \right)}" in tex["G"]
    assert "Cqd" in to_latex(ne)


def test_report_markdown_and_latex():
    model = robodyn.models.load("planar_2r")
    md = report(model)
    for heading in (
        "# Dynamic model of planar_2r",
        "## Joints",
        "## Parameters",
        "### Inertia matrix",
        "### Joint torques, term by term",
        "## Implementation cost",
    ):
        assert heading in md
    assert "| $m_{1}$ | 2 | kg |" in md
    assert "| customized Newton-Euler |" in md and "| Lagrange closed form |" in md
    tex = report(newton_euler(robodyn.models.load("scara"), parameters="symbolic"), format="latex")
    assert tex.startswith(r"\documentclass{article}") and tex.rstrip().endswith(r"\end{document}")
    assert r"\subsection*{Parameters}" in tex
    with pytest.raises(ValueError, match="format"):
        report(model, format="html")


def test_equivalence_answers_exactly_or_says_it_checked_numerically():
    x, y = sp.symbols("x y", real=True)
    exact = equivalent(sp.sin(x) ** 2, 1 - sp.cos(x) ** 2)
    assert exact and exact.method == "symbolic"
    wrong = equivalent(sp.sin(x + y), sp.sin(x) * sp.cos(y))
    assert not wrong and wrong.residual == sp.Matrix([[sp.sin(y) * sp.cos(x)]])
    fuzzy = equivalent(sp.Float(0.5) * sp.sin(x), sp.sin(x) / 2)
    assert fuzzy and fuzzy.method == "numeric" and "numeric spot check" in fuzzy.message
    asked = equivalent(sp.sin(x), sp.sin(x) + 1e-3, method="numeric")
    assert not asked and asked.max_difference == pytest.approx(1e-3)
    with pytest.raises(ValueError, match="no exact comparison"):
        equivalent(sp.Float(0.5) * x, x / 2, method="symbolic")
    with pytest.raises(ValueError, match="cannot compare"):
        equivalent(sp.Matrix([x, y]), sp.Matrix([x]))
