"""Singularities and mobility: singular values, manipulability, conditioning, Grübler.

Lecture notes 003: the Jacobian is singular where its columns stop spanning the task
space (for the planar 2R arm det J = l1 l2 sin θ2, so at θ2 = 0 and π); Grübler's
formula counts a mechanism's degrees of freedom. The Jacobian measures here take the
same ``frame`` / ``reference`` as :func:`robodyn.jacobian` (rows ``[linear;
angular]``, see ``docs/conventions.md``) and a ``rows`` selection: a planar arm's task
is ``rows=(0, 1)`` (x-y velocity of the point) or ``rows=(0, 1, 5)`` (plus the rate
of turn about z). Rows mix units (m/s per rad/s and rad/s per rad/s), so measures over
linear and angular rows together depend on the choice of metre; select rows of one
kind where that matters.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .._validate import positive_float, positive_int
from .jacobians import jacobian

__all__ = ["condition_number", "is_singular", "manipulability", "mobility", "singular_values"]


def select_rows(rows) -> np.ndarray:
    """``rows`` as an index array into the 6 Jacobian rows (``None``: all six).

    Raises ``ValueError`` naming ``rows`` unless it is a non-empty sequence of distinct
    integers in 0..5.
    """
    if rows is None:
        return np.arange(6)
    try:
        idx = np.asarray(rows)
    except (TypeError, ValueError):
        idx = np.asarray([], dtype=float)
    if (
        idx.ndim != 1
        or idx.size == 0
        or not np.issubdtype(idx.dtype, np.integer)
        or np.any((idx < 0) | (idx > 5))
        or np.unique(idx).size != idx.size
    ):
        raise ValueError(
            "rows must be a non-empty sequence of distinct Jacobian row indices in 0..5 "
            f"(0-2 linear x, y, z; 3-5 angular x, y, z), got {rows!r}"
        )
    return idx.astype(np.int64)


def _selected_jacobian(model, q, frame, reference, rows):
    idx = select_rows(rows)
    return jacobian(model, q, frame, reference=reference)[..., idx, :]


def singular_values(model, q, frame="tool", *, reference: str = "world", rows=None) -> np.ndarray:
    """Singular values of the (row-selected) Jacobian, largest first.

    Args:
        model: the robot.
        q: joint positions ``(n,)`` or ``(..., n)`` (rad, m).
        frame: frame name or index (see :func:`robodyn.jacobian`); default ``"tool"``.
        reference: ``"world"``, ``"local"`` or ``"spatial"`` (see :func:`robodyn.jacobian`).
        rows: Jacobian rows to keep (indices into ``[vx, vy, vz, wx, wy, wz]``);
            default all six.

    Returns:
        ``(..., min(r, n))`` with r the number of rows kept; units those of the rows
        (m/rad for linear rows of a revolute joint, 1 for angular rows).
    """
    j = _selected_jacobian(model, q, frame, reference, rows)
    return np.linalg.svd(j, compute_uv=False)


def manipulability(model, q, frame="tool", *, reference: str = "world", rows=None) -> np.ndarray:
    """Yoshikawa's manipulability measure w = √det(J Jᵀ) of the row-selected Jacobian.

    Yoshikawa, "Manipulability of robotic mechanisms", Int. J. Robotics Research 4(2),
    1985. Computed as the product of the singular values (the same number, without
    squaring the conditioning). For the planar 2R arm, ``rows=(0, 1)`` gives
    w = |det J| = l1 l2 |sin θ2| (lecture notes 003).

    Args: as :func:`singular_values`; at most n rows may be kept, since with more
    rows than joints det(J Jᵀ) = 0 at every configuration.

    Returns:
        ``(...)``: w ≥ 0 (units: product of the rows' units).
    """
    idx = select_rows(rows)
    if idx.size > model.n:
        raise ValueError(
            f"manipulability: rows selects {idx.size} Jacobian rows but model "
            f"{model.name!r} has n = {model.n} joints, so det(J Jᵀ) = 0 everywhere; select "
            f"at most {model.n} rows (a planar arm: rows=(0, 1) for the x-y velocity)"
        )
    return np.prod(singular_values(model, q, frame, reference=reference, rows=idx), axis=-1)


def condition_number(model, q, frame="tool", *, reference: str = "world", rows=None) -> np.ndarray:
    """2-norm condition number σ_max / σ_min of the row-selected Jacobian ``(...)``.

    ``inf`` where σ_min = 0 (also when J = 0). Args as :func:`singular_values`.
    """
    s = singular_values(model, q, frame, reference=reference, rows=rows)
    smax, smin = s[..., 0], s[..., -1]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(smin > 0.0, smax / np.where(smin > 0.0, smin, 1.0), np.inf)


def is_singular(
    model, q, frame="tool", *, reference: str = "world", rows=None, tol: float = 1e-9
) -> np.ndarray:
    """Whether the row-selected Jacobian is rank-deficient (rank < min(r, n)).

    The test is **relative**: σ_min ≤ tol · σ_max (so J = 0 counts as singular), i.e.
    the inverse condition number is at most ``tol``. For the planar 2R arm with
    ``rows=(0, 1)``, σ_min/σ_max ≈ l1 l2 |sin θ2| / σ_max², singular at θ2 = 0, π
    (lecture notes 003). Note that with more rows than joints this tests whether the
    joints' motions are independent, with fewer (redundant arm) whether the task
    directions are all reachable.

    Args: as :func:`singular_values`; ``tol`` ≥ 0.

    Returns:
        ``(...)`` bool (a NumPy bool scalar for one configuration).
    """
    tol = positive_float(tol, "tol", allow_zero=True)
    s = singular_values(model, q, frame, reference=reference, rows=rows)
    return s[..., -1] <= tol * s[..., 0]


def mobility(bodies: int, joints, *, m: int = 6) -> int:
    """Degrees of freedom of a mechanism by Grübler's formula (lecture notes 003).

        DOF = m (N − 1 − J) + Σ_{i=1..J} f_i

    Args:
        bodies: N, the number of bodies **including the ground**.
        joints: the joints' degrees of freedom f_i, one entry per joint (revolute and
            prismatic: 1, universal: 2, spherical: 3, ...), or a mapping
            ``{f: number of joints with f DOF}``.
        m: 6 for a spatial mechanism, 3 for a planar one.

    Returns:
        The integer DOF (negative: an over-constrained structure, by the count).

    Examples (lecture notes 003): a four-bar linkage ``mobility(4, [1] * 4, m=3) == 1``;
    the 5-body, 6-joint truss ``mobility(5, [1] * 6, m=3) == 0``; a serial 6R arm
    ``mobility(7, [1] * 6) == 6``.

    The formula only counts constraints, assuming they are independent; it is wrong
    whenever the geometry makes some of them redundant, for example:

    - over-constrained linkages that move although the count says they cannot:
      Bennett's spatial 4R linkage (count 6(4 − 1 − 4) + 4 = −2, actual DOF 1),
      Sarrus' linkage, Goldberg's 5R and Bricard's 6R linkages;
    - planar linkages with parallel (redundant) links, such as a parallelogram with
      a third, parallel coupler: the count is 0 (as for the lecture's 5-body truss,
      which the notes mark "????"), but the linkage moves with 1 DOF;
    - passive DOF: a link with spherical joints at both ends can spin about its own
      axis, a DOF the count includes but that moves nothing (the 6-SPS Stewart
      platform counts 12: 6 + 6 idle leg spins; as U-P-S legs it counts 6);
    - a planar or spherical mechanism counted with m = 6 gives the wrong number (its
      bodies have 3 DOF: use m = 3; a spherical four-bar then counts 1).

    The true mobility is n minus the rank of the constraint Jacobian at a configuration.
    """
    bodies = positive_int(bodies, "bodies")  # ground included
    if isinstance(m, bool) or m not in (3, 6):
        raise ValueError(f"m must be 6 (spatial) or 3 (planar), got {m!r}")
    if isinstance(joints, Mapping):
        items = list(joints.items())
    else:
        try:
            items = [(f, 1) for f in joints]
        except TypeError:
            raise ValueError(
                f"joints must be a sequence of per-joint DOF or a mapping {{DOF: count}}, "
                f"got {joints!r}"
            ) from None
    count, total = 0, 0
    for f, c in items:
        for value, what in ((f, "joint DOF"), (c, "joint count")):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise ValueError(f"joints: each {what} must be an integer, got {value!r}")
        if not 1 <= f <= m - 1:
            raise ValueError(f"joints: a joint's DOF must be in 1..{m - 1} for m = {m}, got {f!r}")
        if c < 0:
            raise ValueError(f"joints: a joint count must be >= 0, got {c!r}")
        count += int(c)
        total += int(f) * int(c)
    return int(m * (int(bodies) - 1 - count) + total)
