"""The dynamic model by the Lagrange method, built the way the lectures build it.

Lecture notes 001 ("Lagrangian approach") and 003 (the n-joint case), step by step:

1. per-body Jacobians of the centre of mass: ``v_ci = J_p^i q̇``, ``ω_i = J_o^i q̇``,
   column j (for the joints j that carry body i) ``z_j × (p_ci − o_j)`` and ``z_j``
   for a revolute joint, ``z_j`` and 0 for a prismatic one (base axes);
2. the inertia matrix ``B(q) = Σ_i m_i J_p^iᵀ J_p^i + J_o^iᵀ R_i I_i R_iᵀ J_o^i``
   (I_i about the CoM, body axes; R_i the body's rotation) — plus the armature
   ``diag(N² I_m)`` with the actuators; ``T = ½ q̇ᵀ B q̇``;
3. ``U = −Σ_i m_i gᵀ p_ci`` (plus ``½ K (q − q_r)²`` for joint springs with the
   actuators);
4. the Christoffel symbols ``c_ijk = ½ (∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i)`` and
   ``C_ij = Σ_k c_ijk q̇_k`` (so that ``Ḃ − 2C`` is skew-symmetric), ``G_i = ∂U_g/∂q_i``;
5. ``Γ = B q̈ + C q̇ + G + F + K``: the lectures' general model (001, "Implementation"),
   ``F = F_v q̇ + F_s sgn(q̇)`` the friction and ``K = K (q − q_r)`` the springs (both
   zero without the actuators).

For the 2-link planar arm this reproduces lecture notes 003's H11, H12, H22,
``h = m2 l1 lc2 sin θ2``, G1 and G2 (with their "+l1", "+l2" read as the inertias
I1, I2), and ``τ2 = H21 θ̈1 + H22 θ̈2 + h θ̇1² + G2``: the notes' derivation drops
∂T/∂θ2 and writes −h θ̇1 θ̇2 there (an erratum; ``shared/seeds/README.md``).

Everything is computed exactly in the trigonometric polynomial ring of
``robodyn.symbolic._poly`` and returned in expanded normal form (polynomials in
sin q_j, cos q_j); ``robodyn.symbolic.compact`` gives the trigsimp'd forms.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from ..model import Model
from ._poly import TrigRing
from .view import SymbolicModel, as_view

__all__ = ["LagrangeResult", "lagrange"]


@dataclass(frozen=True)
class LagrangeResult:
    """The Lagrange dynamic model: ``Γ = B q̈ + C q̇ + G + F + K``.

    Attributes (SymPy; q, q̇, q̈ column vectors of symbols, n joints):
        model, view: the numeric model and its symbolic view.
        q, qd, qdd: joint positions, velocities, accelerations (n×1).
        Jp, Jo: per-body CoM Jacobians J_p^i, J_o^i (tuples of 3×n, base axes).
        T, U: kinetic and potential energy (scalars).
        B: inertia matrix (n×n, symmetric); christoffel: c_ijk (n×n×n Array);
        C: Coriolis/centrifugal matrix (n×n); G: gravity torques (n×1);
        F: friction torques (n×1); K: spring torques (n×1); tau: Γ (n×1).
        actuators: whether the actuator terms are in (as ``inverse_dynamics``).
    """

    model: Model
    view: SymbolicModel
    q: sp.Matrix
    qd: sp.Matrix
    qdd: sp.Matrix
    Jp: tuple[sp.Matrix, ...]
    Jo: tuple[sp.Matrix, ...]
    T: sp.Expr
    U: sp.Expr
    B: sp.Matrix
    christoffel: sp.Array
    C: sp.Matrix
    G: sp.Matrix
    F: sp.Matrix
    K: sp.Matrix
    tau: sp.Matrix
    actuators: bool
    options: dict = field(default_factory=dict)

    method = "lagrange"


def _ring_for(view: SymbolicModel) -> TrigRing:
    angles = [view.q[j] for j in range(view.n) if view.is_revolute(j)]
    others = [view.q[j] for j in range(view.n) if not view.is_revolute(j)]
    others += [*view.qd, *view.qdd, *view.values]
    return TrigRing(angles, others)


def _matrix(ring, m: sp.Matrix, env=None):
    return [[ring.from_expr(m[a, b], env) for b in range(m.cols)] for a in range(m.rows)]


def _matmul(ring, a, b):
    return [
        [
            ring.reduce(sum((a[i][k] * b[k][j] for k in range(len(b))), ring.zero))
            for j in range(len(b[0]))
        ]
        for i in range(len(a))
    ]


def _cross(ring, a, b):
    return [
        ring.reduce(a[1] * b[2] - a[2] * b[1]),
        ring.reduce(a[2] * b[0] - a[0] * b[2]),
        ring.reduce(a[0] * b[1] - a[1] * b[0]),
    ]


def _column(v):
    return [[x] for x in v]


def lagrange(
    model, *, parameters="numeric", actuators: bool = True, keep_zeros: bool = False
) -> LagrangeResult:
    """The Lagrange dynamic model of ``model`` (see the module docstring for each step).

    Args:
        model: a :class:`robodyn.Model` or a :class:`~robodyn.symbolic.SymbolicModel`.
        parameters, keep_zeros: how parameters enter (:func:`symbolic_model`); ignored
            when ``model`` is already a symbolic view.
        actuators: include the armature in B, the springs in U and K, friction in F,
            as ``robodyn.inverse_dynamics(..., actuators=True)`` does.

    Cost grows quickly with n (B has polynomial entries of degree 2 in each joint's
    sin/cos, Christoffel symbols are n³): fine up to 4-6 joints; for code generation of
    larger robots prefer :func:`~robodyn.symbolic.newton_euler`.
    """
    view = as_view(model, parameters, keep_zeros)
    n = view.n
    ring = _ring_for(view)
    trig = {}
    for j in range(n):
        if view.is_revolute(j):
            i = ring.index[view.q[j]]
            trig[j] = (ring.c[i], ring.s[i])
    rot, org = [None] * n, [None] * n  # body rotation and origin in the base frame
    axis, com = [None] * n, [None] * n
    for j in range(n):
        c, s = trig.get(j, (None, None))
        cs = {sp.Symbol("_c"): c, sp.Symbol("_s"): s} if c is not None else {}
        r_sym, p_sym = view.joint_pose(j, sp.Symbol("_c"), sp.Symbol("_s"))
        r = _matrix(ring, r_sym, cs)
        p = [row[0] for row in _matrix(ring, p_sym, cs)]
        i = view.parent[j]
        if i < 0:
            rot[j], org[j] = r, p
        else:
            rot[j] = _matmul(ring, rot[i], r)
            moved = _matmul(ring, rot[i], _column(p))
            org[j] = [org[i][a] + moved[a][0] for a in range(3)]
        u = _matrix(ring, view.axis[j])
        axis[j] = [row[0] for row in _matmul(ring, rot[j], u)]
        cb = _matmul(ring, rot[j], _matrix(ring, view.com[j]))
        com[j] = [org[j][a] + cb[a][0] for a in range(3)]

    chain = []  # the joints that move body i: its ancestors and itself
    for i in range(n):
        joints, k = [], i
        while k >= 0:
            joints.append(k)
            k = view.parent[k]
        chain.append(set(joints))

    zero3 = [ring.zero] * 3
    jp, jo = [], []
    for i in range(n):
        cols_p, cols_o = [], []
        for j in range(n):
            if j not in chain[i]:
                cols_p.append(zero3)
                cols_o.append(zero3)
            elif view.is_revolute(j):
                arm = [com[i][a] - org[j][a] for a in range(3)]
                cols_p.append(_cross(ring, axis[j], arm))
                cols_o.append(axis[j])
            else:
                cols_p.append(axis[j])
                cols_o.append(zero3)
        jp.append(cols_p)
        jo.append(cols_o)

    b = [[ring.zero] * n for _ in range(n)]
    for i in range(n):
        m = ring.from_expr(view.mass[i])
        inertia = _matrix(ring, view.inertia[i])
        rt = [[rot[i][c][a] for c in range(3)] for a in range(3)]
        world = _matmul(ring, _matmul(ring, rot[i], inertia), rt)  # R I Rᵀ
        for k in range(n):
            if k not in chain[i]:
                continue
            wk = [sum((world[a][c] * jo[i][k][c] for c in range(3)), ring.zero) for a in range(3)]
            for l_ in range(k, n):
                if l_ not in chain[i]:
                    continue
                lin = sum((jp[i][k][a] * jp[i][l_][a] for a in range(3)), ring.zero)
                ang = sum((jo[i][l_][a] * wk[a] for a in range(3)), ring.zero)
                b[k][l_] = b[k][l_] + m * lin + ang
    for k in range(n):
        for l_ in range(k, n):
            b[k][l_] = ring.reduce(b[k][l_])
            b[l_][k] = b[k][l_]
    if actuators:
        for k in range(n):
            b[k][k] = b[k][k] + ring.from_expr(view.armature[k])

    qd = [ring.from_expr(x) for x in view.qd]
    qdd = [ring.from_expr(x) for x in view.qdd]
    g = [ring.from_expr(x) for x in view.gravity]
    u_grav = ring.zero
    for i in range(n):
        m = ring.from_expr(view.mass[i])
        u_grav -= m * sum((g[a] * com[i][a] for a in range(3)), ring.zero)
    u_grav = ring.reduce(u_grav)
    u_spring = sum(
        (view.stiffness[j] * (view.q[j] - view.rest[j]) ** 2 / 2 for j in range(n)), sp.S.Zero
    )

    dq = view.q
    db = [[[ring.diff(b[i][j], dq[k]) for k in range(n)] for j in range(n)] for i in range(n)]
    half = ring.from_expr(sp.Rational(1, 2))
    chris = [
        [[half * (db[i][j][k] + db[i][k][j] - db[j][k][i]) for k in range(n)] for j in range(n)]
        for i in range(n)
    ]
    cmat = [
        [sum((chris[i][j][k] * qd[k] for k in range(n)), ring.zero) for j in range(n)]
        for i in range(n)
    ]
    grav = [ring.diff(u_grav, dq[i]) for i in range(n)]
    kin = ring.zero
    for i in range(n):
        for j in range(n):
            kin += half * b[i][j] * qd[i] * qd[j]
    tau_ring = []
    for i in range(n):
        t = grav[i]
        for j in range(n):
            t += b[i][j] * qdd[j] + cmat[i][j] * qd[j]
        tau_ring.append(ring.reduce(t))

    ex = ring.to_expr
    fric = sp.Matrix([view.friction_torque(j) if actuators else 0 for j in range(n)])
    spring = sp.Matrix([view.spring_torque(j) if actuators else 0 for j in range(n)])
    tau = sp.Matrix([ex(tau_ring[i]) + fric[i] + spring[i] for i in range(n)])

    def matrix(rows):
        return sp.Matrix([[ex(x) for x in row] for row in rows])

    return LagrangeResult(
        model=view.model,
        view=view,
        q=view.q,
        qd=view.qd,
        qdd=view.qdd,
        Jp=tuple(matrix([[jp[i][k][a] for k in range(n)] for a in range(3)]) for i in range(n)),
        Jo=tuple(matrix([[jo[i][k][a] for k in range(n)] for a in range(3)]) for i in range(n)),
        T=ex(ring.reduce(kin)),
        U=ex(u_grav) + (u_spring if actuators else 0),
        B=matrix(b),
        christoffel=sp.Array([[[ex(x) for x in row] for row in plane] for plane in chris]),
        C=matrix(cmat),
        G=sp.Matrix([ex(x) for x in grav]),
        F=fric,
        K=spring,
        tau=tau,
        actuators=bool(actuators),
    )
