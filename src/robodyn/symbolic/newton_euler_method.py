"""The inverse dynamic model by recursive Newton-Euler, in customized (SYMORO) form.

The recursion of the lectures' Newton-Euler approach (lecture notes 001, "Newton-Euler
approach"; the implementation slide: "implement the formulas recursively", "eliminate
non-contributing expressions"), written as W. Khalil and E. Dombre write it for
customized symbolic models (*Modeling, Identification and Control of Robots*, 2002,
§9.5; Khalil & Kleinfinger, "Minimum operations and minimum parameters of the dynamic
models of tree structure robots", IEEE J. Robotics Automation 3(6), 1987,
doi:10.1109/JRA.1987.1087145). Body j, parent i, all vectors in the body's own frame,
``R`` the rotation of body j in its parent's frame, ``P`` its origin there, u its axis:

forward, from the base (``ω = ω̇ = 0``, ``v̇ = −g``: gravity as a base acceleration)::

    ω_j  = Rᵀ ω_i + u q̇_j                       (revolute; Rᵀ ω_i prismatic)
    ω̇_j  = Rᵀ ω̇_i + u q̈_j + (Rᵀ ω_i) × u q̇_j    (revolute; Rᵀ ω̇_i prismatic)
    v̇_j  = Rᵀ (v̇_i + U_i P)  [+ u q̈_j + 2 ω_j × u q̇_j, prismatic]
    U_j  = [ω̇_j]× + [ω_j]×[ω_j]×

body wrenches, about the body origin (Newton and Euler), in the cheaper of two forms::

    origin:  F = m v̇ + U MS,     M = J ω̇ + ω × (J ω) + MS × v̇
    CoM:     F = m (v̇ + U c),    M = I_c ω̇ + ω × (I_c ω) + c × F

(``MS = m c``, ``J = I_c + m (|c|² 1 − c cᵀ)`` about the origin); backward, from the
leaves::

    f_j = F_j + Σ_k R_k f_k,    n_j = M_j + Σ_k (R_k n_k + P_k × R_k f_k)
    Γ_j = uᵀ n_j (revolute) or uᵀ f_j (prismatic)  [+ N² I_m q̈ + F_v q̇ + F_s sgn q̇ + K (q − q_r)]

Customization: every intermediate quantity is a named symbol (``w3x``, ``wd3y``,
``U2_13``, ``F4z`` …); a component that is 0, ±1, a number or a single symbol is
never named but substituted, so products with structural zeros and ones vanish; equal
quantities are named once; and at the end only what the torques need is kept. With
DH-like geometry (placement rotations that are signed permutations, axes along z) a
joint costs a bounded number of operations: the cost grows linearly in n.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import sympy as sp

from ..model import Model
from ._poly import trig_ring_for
from ._program import Program, ProgramBuilder
from .view import SymbolicModel, as_view

__all__ = ["NewtonEulerResult", "newton_euler"]

_XYZ = "xyz"


def _cross(a, b) -> sp.Matrix:
    return sp.Matrix(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


@dataclass(frozen=True)
class NewtonEulerResult:
    """The customized Newton-Euler model of a robot.

    Attributes:
        model: the numeric model; view: its :class:`~robodyn.symbolic.SymbolicModel`.
        q, qd, qdd: the joint variable symbols (n×1 SymPy matrices).
        program: the straight-line program: ``program.assignments`` the intermediate
            quantities in order (``(symbol, expression)``), ``program.outputs["tau"]``
            the n torque expressions in those symbols.
        actuators: whether the actuator terms are in (as ``inverse_dynamics``).
        tau: (property) the torques Γ (n×1) as closed-form expressions in q, q̇, q̈ and
            the parameters, by back-substitution (exact; can be large for 6+ joints).
    """

    model: Model
    view: SymbolicModel
    q: sp.Matrix
    qd: sp.Matrix
    qdd: sp.Matrix
    program: Program
    actuators: bool
    options: dict = field(default_factory=dict)

    method = "newton_euler"

    @property
    def assignments(self) -> list[tuple[sp.Symbol, sp.Expr]]:
        """The intermediate assignments ``(symbol, expression)``, in order."""
        return self.program.assignments

    @property
    def outputs(self) -> list[sp.Expr]:
        """Γ_1 … Γ_n as expressions in the intermediate symbols."""
        return self.program.outputs["tau"]

    def op_count(self) -> dict[str, int]:
        """Operations of the program before common sub-expressions (``_program`` rule)."""
        return self.program.op_count()

    @cached_property
    def _tau_poly(self):
        defined = {s for s, _ in self.program.assignments}
        exprs = [e for _, e in self.program.assignments] + self.outputs
        angles = [self.q[j] for j in range(self.view.n) if self.view.is_revolute(j)]
        ring = trig_ring_for(exprs, angles, exclude=defined)
        return ring, self.program.evaluate(ring)["tau"]

    @cached_property
    def tau(self) -> sp.Matrix:
        """Γ (n×1) in closed form: every intermediate substituted, exact normal form."""
        ring, polys = self._tau_poly
        return sp.Matrix([ring.to_expr(p) for p in polys])


def _u_entry(b: ProgramBuilder, j: int, w, wd, r: int, c: int) -> sp.Expr:
    """Entry (r, c) of U_j = [ω̇]× + [ω]×[ω]×, named (``U{j}_{rc}``)."""
    if r == c:
        s, t = [k for k in range(3) if k != r]
        e = -(_product(b, j, w, s, s) + _product(b, j, w, t, t))
    else:
        sign = 1 if (c - r) % 3 == 2 else -1  # [ω̇]×: (0,1) = −ω̇z, (0,2) = +ω̇y, …
        e = _product(b, j, w, r, c) + sign * wd[3 - r - c]
    return b.name(e, f"U{j + 1}_{r + 1}{c + 1}")


def _product(b: ProgramBuilder, j: int, w, r: int, c: int) -> sp.Expr:
    r, c = min(r, c), max(r, c)
    return b.name(w[r] * w[c], f"w{j + 1}{_XYZ[r]}{_XYZ[c]}")


def _u_times(b, j, w, wd, vec) -> sp.Matrix:
    """U_j vec, touching only the columns where vec is non-zero."""
    out = sp.zeros(3, 1)
    if w is None:  # the base: U = 0
        return out
    for c in range(3):
        if vec[c] != 0:
            for r in range(3):
                out[r] += _u_entry(b, j, w, wd, r, c) * vec[c]
    return out


def _gyroscopic(b, j, w, inertia, expanded: bool) -> sp.Matrix:
    """ω × (I ω): nested (name I ω first) or expanded on the shared products ω_r ω_c."""
    if not expanded:
        return _cross(w, b.vector(inertia * w, f"Iw{j + 1}"))
    gens = sorted(set().union(*(sp.sympify(e).free_symbols for e in w)), key=str)
    out = []
    for comp in _cross(w, inertia * w):
        total = sp.S.Zero
        if gens and comp != 0:
            for monom, coeff in sp.Poly(comp, *gens).terms():
                prod = sp.Mul(*(g**e for g, e in zip(gens, monom, strict=True)))
                total += b.name(coeff, f"k{j + 1}") * b.name(prod, f"w{j + 1}p")
        out.append(total)
    return sp.Matrix(out)


@dataclass(frozen=True)
class _Body:
    """Inertial parameters of a body about its origin: mass m, first moment h = m c (3×1),
    rotational inertia J (3×3) about the origin; ``com``/``inertia_c`` (about the CoM)
    when known (``None`` after regrouping left no physical meaning to them)."""

    m: sp.Expr
    h: sp.Matrix
    J: sp.Matrix
    com: sp.Matrix | None
    inertia_c: sp.Matrix | None


def _bodies(view: SymbolicModel) -> list[_Body]:
    out = []
    for j in range(view.n):
        m, c, ic = view.mass[j], view.com[j], view.inertia[j]
        jo = ic + m * ((c.T * c)[0] * sp.eye(3) - c * c.T)
        out.append(_Body(m, m * c, jo.applyfunc(sp.expand), c, ic))
    return out


def _skew(v) -> sp.Matrix:
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def regrouped(view: SymbolicModel, bodies: list[_Body]) -> list[_Body]:
    """Move the inertial parameters no joint torque depends on from each body to its parent.

    The base-parameter grouping of Khalil & Kleinfinger (1987) and Gautier & Khalil
    ("Direct calculation of minimum set of inertial parameters of serial robots", IEEE
    Trans. Robotics Automation 6(3), 1990, doi:10.1109/70.56660), done exactly on the
    numbers: a spatial inertia I' with ``I' S_j = 0`` that the joint motion leaves
    unchanged contributes the same torques carried by the parent body. For a revolute
    joint about u: a mass m' at the origin, a first moment μ u along the axis, and
    ``a (1 − u uᵀ)`` (all of m, the axial first moment, and for u = ±e_k the inertia
    that zeroes J_ll for the next axis l); for a prismatic joint: all of J. Children
    first, so that what a body receives moves on with it; what reaches the fixed base
    is dropped. Torques are unchanged exactly; joint reaction forces are not (only
    torques are computed here).
    """
    out = list(bodies)
    for j in range(view.n - 1, -1, -1):
        b, u = out[j], view.axis[j]
        rp, pp = view.placement_rotation[j], view.placement_translation[j]
        if view.is_revolute(j):
            mu = (u.T * b.h)[0]
            a = sp.S.Zero
            nz = [k for k in range(3) if u[k] != 0]
            if len(nz) == 1:
                other = (nz[0] + 2) % 3  # z -> y, x -> z, y -> x
                a = b.J[other, other]
            m_t, h_t, j_t = b.m, mu * u, a * (sp.eye(3) - u * u.T)
        else:
            m_t, h_t, j_t = sp.S.Zero, sp.zeros(3, 1), b.J
        out[j] = _Body(b.m - m_t, b.h - h_t, b.J - j_t, None, None)
        i = view.parent[j]
        if i < 0:
            continue
        h_r = rp * h_t  # parent axes, about body j's origin
        j_p = rp * j_t * rp.T - m_t * _skew(pp) * _skew(pp) - _skew(pp) * _skew(h_r)
        j_p = j_p - _skew(h_r) * _skew(pp)
        parent = out[i]
        out[i] = _Body(
            parent.m + m_t,
            parent.h + m_t * pp + h_r,
            (parent.J + j_p).applyfunc(sp.expand),
            None,
            None,
        )
    return [
        _Body(b.m, b.h, b.J, b.h / b.m, b.J + b.m * _skew(b.h / b.m) ** 2)
        if b.m != 0 and b.m.is_Number
        else b
        for b in out
    ]


def _body_wrench(b, body: _Body, j, w, wd, a, form, expanded):
    """(F, M): Newton's force and Euler's moment about body j's origin, body frame."""
    i = j + 1
    if form == "origin":
        h = b.vector(body.h, f"MS{i}")
        jo = sp.Matrix(3, 3, lambda r, k: b.name(body.J[r, k], f"J{i}{_XYZ[r]}{_XYZ[k]}"))
        force = b.vector(body.m * a + _u_times(b, j, w, wd, h), f"F{i}")
        moment = jo * wd + _gyroscopic(b, j, w, jo, expanded) + _cross(h, a)
    else:
        c, ic = body.com, body.inertia_c
        acc = b.vector(a + _u_times(b, j, w, wd, c), f"ac{i}")
        force = b.vector(body.m * acc, f"F{i}")
        moment = ic * wd + _gyroscopic(b, j, w, ic, expanded) + _cross(c, force)
    return force, b.vector(moment, f"M{i}")


def newton_euler(
    model,
    *,
    parameters="numeric",
    actuators: bool = True,
    keep_zeros: bool = False,
    wrench_form: str = "auto",
    regroup: bool | None = None,
) -> NewtonEulerResult:
    """The customized recursive Newton-Euler inverse dynamic model (module docstring).

    Args:
        model: a :class:`robodyn.Model` or a :class:`~robodyn.symbolic.SymbolicModel`.
        parameters, keep_zeros: how parameters enter (:func:`symbolic_model`); ignored
            when ``model`` is already a symbolic view.
        actuators: add N² I_m q̈ + F_v q̇ + Coulomb + K (q − q_rest) per joint, as
            ``robodyn.inverse_dynamics(..., actuators=True)`` does.
        wrench_form: ``"origin"``, ``"com"`` or ``"auto"`` (per body, the form with
            fewer operations).
        regroup: move the inertial parameters that no torque depends on to the parent
            body (:func:`regrouped`); default: when every inertial and geometric
            parameter is numeric. The torques are the same either way.

    Returns:
        A :class:`NewtonEulerResult`; ``robodyn.symbolic.generate`` turns it into code.
    """
    if wrench_form not in ("auto", "origin", "com"):
        raise ValueError(f"wrench_form must be 'auto', 'origin' or 'com', got {wrench_form!r}")
    view = as_view(model, parameters, keep_zeros)
    n = view.n
    bodies = _bodies(view)
    if regroup is None:
        data = [*view.mass, *view.com, *view.inertia, *view.placement_translation]
        regroup = not any(sp.sympify(x).free_symbols for x in data)
    if regroup:
        bodies = regrouped(view, bodies)
    b = ProgramBuilder()
    rot, pos = [], []
    for j in range(n):
        c = s = None
        if view.is_revolute(j):
            c = b.name(sp.cos(view.q[j]), f"C{j + 1}")
            s = b.name(sp.sin(view.q[j]), f"S{j + 1}")
        r, p = view.joint_pose(j, c, s)
        rot.append(
            sp.Matrix(3, 3, lambda a, k, j=j, r=r: b.name(r[a, k], f"R{j + 1}_{a + 1}{k + 1}"))
        )
        pos.append(b.vector(p, f"P{j + 1}"))

    w, wd, acc = [None] * n, [None] * n, [None] * n
    force, moment = [None] * n, [None] * n
    forms = ("origin", "com") if wrench_form == "auto" else (wrench_form,)
    for j in range(n):
        i = view.parent[j]
        rt, u = rot[j].T, view.axis[j]
        dq, ddq = view.qd[j], view.qdd[j]
        if i < 0:
            wi, wdi, ai = sp.zeros(3, 1), sp.zeros(3, 1), -view.gravity
            upos = sp.zeros(3, 1)
        else:
            wi, wdi, ai = w[i], wd[i], acc[i]
            upos = _u_times(b, i, w[i], wd[i], pos[j])
        ap = b.vector(ai + upos, f"ap{j + 1}")
        if view.is_revolute(j):
            wr = b.vector(rt * wi, f"wi{j + 1}")
            w[j] = b.vector(wr + u * dq, f"w{j + 1}")
            wd[j] = b.vector(rt * wdi + u * ddq + _cross(wr, u * dq), f"wd{j + 1}")
            acc[j] = b.vector(rt * ap, f"a{j + 1}")
        else:
            w[j] = b.vector(rt * wi, f"w{j + 1}")
            wd[j] = b.vector(rt * wdi, f"wd{j + 1}")
            acc[j] = b.vector(rt * ap + u * ddq + 2 * _cross(w[j], u * dq), f"a{j + 1}")
        best = None
        for form in forms if bodies[j].com is not None else ("origin",):
            for expanded in (False, True):
                trial = b.fork()
                start = len(trial.assignments)
                fm = _body_wrench(trial, bodies[j], j, w[j], wd[j], acc[j], form, expanded)
                cost = trial.cost_since(start)
                if best is None or cost < best[0]:
                    best = (cost, trial, fm)
        _, b, (force[j], moment[j]) = best

    taus = [None] * n
    children_f = [[] for _ in range(n)]
    children_n = [[] for _ in range(n)]
    for j in range(n - 1, -1, -1):
        f = b.vector(force[j] + sum(children_f[j], sp.zeros(3, 1)), f"f{j + 1}")
        nj = b.vector(moment[j] + sum(children_n[j], sp.zeros(3, 1)), f"n{j + 1}")
        u = view.axis[j]
        t = (u.T * (nj if view.is_revolute(j) else f))[0]
        if actuators:
            t += view.actuator_torque(j)
        taus[j] = t
        i = view.parent[j]
        if i >= 0:
            fr = b.vector(rot[j] * f, f"fr{j + 1}")
            children_f[i].append(fr)
            children_n[i].append(rot[j] * nj + _cross(pos[j], fr))
    inputs = (*view.q, *view.qd, *view.qdd)
    program = Program(b.assignments, {"tau": taus}, inputs).propagated().pruned()
    return NewtonEulerResult(
        model=view.model,
        view=view,
        q=view.q,
        qd=view.qd,
        qdd=view.qdd,
        program=program,
        actuators=bool(actuators),
        options={"wrench_form": wrench_form, "regroup": bool(regroup)},
    )
