"""Readable output: compact forms, the lectures' term-by-term torques, LaTeX, a report.

The lectures write each joint torque as acceleration (inertial) terms, square-velocity
terms — centrifugal ``q̇_j²`` and Coriolis ``q̇_j q̇_k`` — and gravity terms (lecture
notes 001, "Inverse dynamic model dependencies"), then friction: :func:`tau_terms`
splits a result's Γ that way (from B and the Christoffel symbols for a Lagrange result,
from the polynomial structure of Γ in q̇, q̈ for a Newton-Euler one), :func:`compact`
gives the ``trigsimp``'d forms (``cos q1 cos q2 − sin q1 sin q2 -> cos(q1 + q2)``),
:func:`to_latex` the LaTeX of B, C (or C q̇), G and Γ, and :func:`report` a Markdown or
LaTeX document for a model.

Numbers with long fractions (numeric parameters are exact rationals) print as
6-digit decimals.
"""

from __future__ import annotations

import sympy as sp

from ..model import Model

__all__ = ["compact", "report", "tau_terms", "to_latex"]

GROUPS = ("inertial", "centrifugal", "coriolis", "gravity", "friction", "spring")
_TITLES = {
    "inertial": "inertial",
    "centrifugal": "centrifugal",
    "coriolis": "Coriolis",
    "gravity": "gravity",
    "friction": "friction",
    "spring": "spring",
}


def compact(x):
    """``trigsimp`` of an expression or matrix, then the terms collected by sin/cos.

    Exact (a rewriting, not an approximation). Slow on large entries (6-joint robots).
    """
    if isinstance(x, (sp.MatrixBase, sp.NDimArray)):
        return sp.Matrix(x).applyfunc(compact)
    e = sp.trigsimp(sp.sympify(x))
    trig = sorted(e.atoms(sp.sin, sp.cos), key=str)
    return sp.factor_terms(sp.collect(e, trig)) if trig else sp.factor_terms(e)


def _display(e):
    """Long exact fractions as 6-digit decimals, for reading."""
    e = sp.sympify(e)
    long = {r: sp.Float(r, 6) for r in e.atoms(sp.Rational) if r.q > 1000}
    return e.xreplace(long) if long else e


def tau_terms(result) -> list[dict]:
    """Γ_i split like the lectures, one dict per joint.

    Keys: ``"inertial"`` {j: coefficient of q̈_j} (row i of B), ``"centrifugal"``
    {j: coefficient of q̇_j²}, ``"coriolis"`` {(j, k): coefficient of q̇_j q̇_k, j < k},
    ``"gravity"`` (G_i), ``"friction"`` and ``"spring"`` (0 without the actuators).
    Joint indices are 0-based. The parts sum to Γ_i exactly.
    """
    view, n = result.view, result.view.n
    out = []
    if result.method == "lagrange":
        c = result.christoffel
        for i in range(n):
            out.append(
                {
                    "inertial": {j: result.B[i, j] for j in range(n) if result.B[i, j] != 0},
                    "centrifugal": {j: c[i, j, j] for j in range(n) if c[i, j, j] != 0},
                    "coriolis": {
                        (j, k): 2 * c[i, j, k]
                        for j in range(n)
                        for k in range(j + 1, n)
                        if c[i, j, k] != 0
                    },
                    "gravity": result.G[i],
                    "friction": result.F[i],
                    "spring": result.K[i],
                }
            )
        return out
    gens = [*view.qdd, *view.qd]
    for i in range(n):
        fric = view.friction_torque(i) if result.actuators else sp.S.Zero
        spring = view.spring_torque(i) if result.actuators else sp.S.Zero
        rigid = sp.expand(result.tau[i] - fric - spring)
        parts = {"inertial": {}, "centrifugal": {}, "coriolis": {}, "gravity": sp.S.Zero}
        for monom, coeff in sp.Poly(rigid, *gens).terms():
            acc, vel = monom[:n], monom[n:]
            if sum(acc) == 1 and sum(vel) == 0:
                j = acc.index(1)
                parts["inertial"][j] = parts["inertial"].get(j, 0) + coeff
            elif sum(acc) == 0 and sum(vel) == 2:
                idx = [j for j in range(n) for _ in range(vel[j])]
                key = "centrifugal" if idx[0] == idx[1] else "coriolis"
                k = idx[0] if key == "centrifugal" else tuple(idx)
                parts[key][k] = parts[key].get(k, 0) + coeff
            elif sum(monom) == 0:
                parts["gravity"] += coeff
            else:
                raise ValueError(f"Γ_{i + 1} has a term of unexpected degree: {monom}")
        parts["friction"], parts["spring"] = fric, spring
        out.append(parts)
    return out


def _tex(e, names) -> str:
    return sp.latex(_display(e), symbol_names=names)


def _coefficient_term(coeff, var, names, simplify) -> str:
    c = compact(coeff) if simplify else coeff
    c = _display(c)
    text = sp.latex(c, symbol_names=names)
    if c == 1:
        return var
    if c == -1:
        return f"-{var}"
    if c.is_Add:
        text = rf"\left({text}\right)"
    return f"{text} {var}"


def _join(terms) -> str:
    """Terms joined by " + ", or by a space before a term that brings its own minus."""
    out = ""
    for k, t in enumerate(terms):
        if k:
            out += " " if t.startswith("-") or t.startswith(r"\underbrace{-") else " + "
        out += t
    return out


def _grouped_tau(result, simplify) -> str:
    names = result.view.latex_names
    view = result.view
    lines = []
    for i, parts in enumerate(tau_terms(result)):
        groups = []
        acc = [
            _coefficient_term(c, sp.latex(view.qdd[j], symbol_names=names), names, simplify)
            for j, c in sorted(parts["inertial"].items())
        ]
        cen = [
            _coefficient_term(c, sp.latex(view.qd[j] ** 2, symbol_names=names), names, simplify)
            for j, c in sorted(parts["centrifugal"].items())
        ]
        cor = [
            _coefficient_term(
                c, sp.latex(view.qd[j] * view.qd[k], symbol_names=names), names, simplify
            )
            for (j, k), c in sorted(parts["coriolis"].items())
        ]
        for key, terms in (("inertial", acc), ("centrifugal", cen), ("coriolis", cor)):
            if terms:
                groups.append((key, _join(terms)))
        for key in ("gravity", "friction", "spring"):
            e = parts[key]
            if e != 0:
                groups.append((key, _tex(compact(e) if simplify else e, names)))
        body = _join([rf"\underbrace{{{t}}}_{{\text{{{_TITLES[k]}}}}}" for k, t in groups])
        lines.append(rf"\tau_{{{i + 1}}} &= {body or '0'}")
    return r"\begin{aligned}" + r" \\ ".join(lines) + r"\end{aligned}"


def to_latex(result, *, simplify: bool = True) -> dict[str, str]:
    """LaTeX of the model: ``"B"``, ``"C"`` (Lagrange) or ``"Cqd"`` (C q̇, Newton-Euler),
    ``"G"``, ``"F"`` and ``"K"`` (with the actuators), and ``"tau"`` (an ``aligned``
    block, each torque's terms grouped as in :func:`tau_terms`).

    ``simplify``: print the :func:`compact` forms (slow for 6-joint robots).
    """
    names = result.view.latex_names
    n = result.view.n
    parts = tau_terms(result)
    form = compact if simplify else (lambda x: x)
    b = sp.Matrix(n, n, lambda i, j: parts[i]["inertial"].get(j, 0))
    out = {"B": _tex(form(b), names)}
    if result.method == "lagrange":
        out["C"] = _tex(form(result.C), names)
    else:
        qd = result.view.qd
        h = sp.Matrix(
            [
                sum(c * qd[j] ** 2 for j, c in p["centrifugal"].items())
                + sum(c * qd[j] * qd[k] for (j, k), c in p["coriolis"].items())
                for p in parts
            ]
        )
        out["Cqd"] = _tex(form(h), names)
    out["G"] = _tex(form(sp.Matrix([p["gravity"] for p in parts])), names)
    if result.actuators:
        out["F"] = _tex(sp.Matrix([p["friction"] for p in parts]), names)
        out["K"] = _tex(sp.Matrix([p["spring"] for p in parts]), names)
    out["tau"] = _grouped_tau(result, simplify)
    return out


_UNITS = {
    "mass": "kg",
    "com": "m",
    "inertia": "kg·m²",
    "geometry": "m",
    "gravity": "m/s²",
    "actuators": "SI (joint side)",
}


def _escape(text: str) -> str:
    for a, b in (("\\", r"\textbackslash{}"), ("_", r"\_"), ("&", r"\&"), ("%", r"\%")):
        text = text.replace(a, b)
    return text


def report(
    model,
    *,
    method: str = "lagrange",
    parameters="symbolic",
    actuators: bool = True,
    format: str = "markdown",
    simplify: bool = True,
) -> str:
    """A Markdown (``format="markdown"``) or LaTeX (``"latex"``) document of the model.

    ``model``: a :class:`robodyn.Model` (derived here with ``method`` =
    ``"lagrange"`` or ``"newton_euler"``, ``parameters`` and ``actuators``) or a result.
    Sections: joints, parameters (symbol, value, unit), the model
    ``Γ = B q̈ + C q̇ + G + F + K`` with B, C, G and each Γ_i term by term, and the
    operation counts of the generated code (customized Newton-Euler, and the Lagrange
    closed form for a Lagrange result).
    """
    from .codegen import generate
    from .lagrange_method import lagrange
    from .newton_euler_method import newton_euler

    if format not in ("markdown", "latex"):
        raise ValueError(f"format must be 'markdown' or 'latex', got {format!r}")
    if isinstance(model, Model):
        derive = {"lagrange": lagrange, "newton_euler": newton_euler}.get(method)
        if derive is None:
            raise ValueError(f"method must be 'lagrange' or 'newton_euler', got {method!r}")
        result = derive(model, parameters=parameters, actuators=actuators)
    else:
        result = model
    view, m = result.view, result.model
    tex = to_latex(result, simplify=simplify)
    blocks = [("h1", f"Dynamic model of {m.name}")]
    derivation = "Lagrange" if result.method == "lagrange" else "customized Newton-Euler"
    blocks.append(
        (
            "p",
            f"Derived by the {derivation} method (robodyn.symbolic), "
            f"{'with' if result.actuators else 'without'} the actuator terms. "
            f"{m.n} joints. Source: {m.source or 'not given'}.",
        )
    )
    for note in view.notes:
        blocks.append(("p", f"Simplified: {note}."))
    blocks.append(("h2", "Joints"))
    rows = [
        [
            str(j + 1),
            m.joint_names[j],
            "revolute" if view.is_revolute(j) else "prismatic",
            "(" + ", ".join(f"{v:g}" for v in m.axis[j]) + ")",
            "base" if m.parent[j] < 0 else str(m.parent[j] + 1),
        ]
        for j in range(m.n)
    ]
    blocks.append(("table", ["j", "joint", "kind", "axis", "parent"], rows))
    if view.values:
        blocks.append(("h2", "Parameters"))
        rows = [
            [f"${view.latex_names[s]}$", f"{v:.6g}", _UNITS[view.categories[s]]]
            for s, v in view.values.items()
        ]
        blocks.append(("table", ["symbol", "value", "unit"], rows))
    blocks.append(("h2", "Inverse dynamic model"))
    general = r"\Gamma = B(q)\,\ddot q + C(q,\dot q)\,\dot q + G(q)"
    blocks.append(("math", general + (" + F + K" if result.actuators else "")))
    blocks.append(("h3", "Inertia matrix"))
    blocks.append(("math", "B(q) = " + tex["B"]))
    if "C" in tex:
        blocks.append(("h3", "Centrifugal and Coriolis matrix (Christoffel symbols)"))
        blocks.append(("math", r"C(q,\dot q) = " + tex["C"]))
    else:
        blocks.append(("h3", "Centrifugal and Coriolis torques"))
        blocks.append(("math", r"C(q,\dot q)\,\dot q = " + tex["Cqd"]))
    blocks.append(("h3", "Gravity"))
    blocks.append(("math", "G(q) = " + tex["G"]))
    if result.actuators and any(p["friction"] != 0 or p["spring"] != 0 for p in tau_terms(result)):
        blocks.append(("h3", "Friction and springs"))
        blocks.append(("math", "F = " + tex["F"] + r",\quad K = " + tex["K"]))
    blocks.append(("h3", "Joint torques, term by term"))
    blocks.append(("math", tex["tau"]))
    blocks.append(("h2", "Implementation cost"))
    costs = [("customized Newton-Euler", result)]
    if result.method == "lagrange":
        ne = newton_euler(view, actuators=result.actuators)
        costs = [("customized Newton-Euler", ne), ("Lagrange closed form", result)]
    rows = []
    for label, res in costs:
        ops = generate(res).op_count
        rows.append([label, str(ops["mul"]), str(ops["add"]), str(ops["func"])])
    blocks.append(
        ("table", ["generated Γ (common sub-expressions shared)", "mul", "add", "func"], rows)
    )
    blocks.append(
        (
            "p",
            "Counting rule: a*b*c is 2 multiplications, a − b one addition, x² one "
            "multiplication, a division one multiplication, sin/cos/sign one function each.",
        )
    )
    return _render(blocks, format)


def _render(blocks, fmt) -> str:
    out = []
    if fmt == "latex":
        out += [r"\documentclass{article}", r"\usepackage{amsmath}", r"\begin{document}"]
    for block in blocks:
        kind = block[0]
        if fmt == "markdown":
            if kind in ("h1", "h2", "h3"):
                out += ["#" * int(kind[1]) + " " + block[1], ""]
            elif kind == "p":
                out += [block[1], ""]
            elif kind == "math":
                out += ["$$", block[1], "$$", ""]
            else:
                head, rows = block[1], block[2]
                out.append("| " + " | ".join(head) + " |")
                out.append("|" + "---|" * len(head))
                out += ["| " + " | ".join(r) + " |" for r in rows]
                out.append("")
        else:
            if kind in ("h1", "h2", "h3"):
                cmd = {"h1": "section*", "h2": "subsection*", "h3": "subsubsection*"}[kind]
                out.append(rf"\{cmd}{{{_escape(block[1])}}}")
            elif kind == "p":
                out += [_escape(block[1]), ""]
            elif kind == "math":
                out += [r"\[", block[1], r"\]"]
            else:
                head, rows = block[1], block[2]
                out.append(r"\begin{tabular}{" + "l" * len(head) + "}")
                out.append(" & ".join(_escape(h) for h in head) + r" \\ \hline")
                for r in rows:
                    cells = [c if c.startswith("$") else _escape(c) for c in r]
                    out.append(" & ".join(cells) + r" \\")
                out += [r"\end{tabular}", ""]
    if fmt == "latex":
        out.append(r"\end{document}")
    return "\n".join(out) + "\n"
