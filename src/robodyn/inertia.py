"""Inertial parameters of particles and rigid bodies.

The lectures' vocabulary (``shared/seeds/002``): for a set of particles of masses
``m_i`` at positions ``p_i`` from a point O, the *inertia vector* for a unit vector
``n_a`` is ``l_a = Σ m_i p_i × (n_a × p_i)``, the *inertia scalar* for ``n_a, n_b`` is
``I_ab = l_a · n_b = Σ m_i (p_i × n_a)·(p_i × n_b)`` (a moment of inertia when
``a = b``, a product of inertia otherwise), and the *inertia matrix* for three unit
vectors ``n_1, n_2, n_3`` collects the nine scalars. Note the sign: with this
definition the off-diagonal entries of the inertia matrix are ``-Σ m x y`` (the
tensor convention used by URDF and every dynamics library), so ``I @ ω`` is the
angular momentum.

Units: kg, m, kg·m². An inertia matrix (3, 3) is *about the centre of mass* unless
the function's name says otherwise.
"""

from __future__ import annotations

import warnings

import numpy as np

__all__ = [
    "InertiaWarning",
    "box",
    "check_inertia",
    "combine",
    "cylinder",
    "inertia_matrix",
    "inertia_scalar",
    "inertia_vector",
    "moment_of_inertia",
    "parallel_axis",
    "point_mass",
    "product_of_inertia",
    "radius_of_gyration",
    "rod",
    "rotate",
    "solid_sphere",
]


class InertiaWarning(UserWarning):
    """An inertia within tolerance of physical validity was repaired."""


# --- particles ---------------------------------------------------------------


def _particles(masses, positions):
    m = np.asarray(masses, dtype=float).reshape(-1)
    p = np.asarray(positions, dtype=float)
    if p.shape == (3,):
        p = p.reshape(1, 3)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"positions must have shape (k, 3), got {p.shape}")
    if m.shape[0] != p.shape[0]:
        raise ValueError(
            f"masses has {m.shape[0]} entries but positions has {p.shape[0]} rows; "
            "expected one (3,) position per mass"
        )
    return m, p


def inertia_vector(masses, positions, n_a, point=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Inertia vector ``l_a = Σ m_i p_i × (n_a × p_i)`` (3,) relative to ``point``.

    ``positions`` (k, 3) are the particles' positions, ``point`` (3,) is O, both in
    the same frame; ``n_a`` (3,) is a unit vector.
    """
    m, p = _particles(masses, positions)
    p = p - _point(point)
    n = _unit(n_a, "n_a")
    return np.sum(m[:, None] * np.cross(p, np.cross(n, p)), axis=0)


def inertia_scalar(masses, positions, n_a, n_b, point=(0.0, 0.0, 0.0)) -> float:
    """Inertia scalar ``I_ab = Σ m_i (p_i × n_a)·(p_i × n_b)`` relative to ``point``."""
    m, p = _particles(masses, positions)
    p = p - _point(point)
    a, b = _unit(n_a, "n_a"), _unit(n_b, "n_b")
    return float(np.sum(m * np.einsum("ij,ij->i", np.cross(p, a), np.cross(p, b))))


def moment_of_inertia(masses, positions, n_a, point=(0.0, 0.0, 0.0)) -> float:
    """Moment of inertia about the line through ``point`` along ``n_a``: ``Σ m_i l_i²``."""
    return inertia_scalar(masses, positions, n_a, n_a, point)


def product_of_inertia(masses, positions, n_a, n_b, point=(0.0, 0.0, 0.0)) -> float:
    """Product of inertia ``I_ab`` for two perpendicular unit vectors ``n_a``, ``n_b``."""
    a, b = _unit(n_a, "n_a"), _unit(n_b, "n_b")
    if abs(a @ b) > 1e-12:
        raise ValueError("a product of inertia needs perpendicular unit vectors n_a, n_b")
    return inertia_scalar(masses, positions, a, b, point)


def inertia_matrix(masses, positions, point=(0.0, 0.0, 0.0), axes=None) -> np.ndarray:
    """Inertia matrix (3, 3) of particles relative to ``point`` for three unit vectors.

    ``axes`` (3, 3) holds the unit vectors n_1, n_2, n_3 as rows (default: the
    frame's own x, y, z). Entry (j, k) is the inertia scalar ``I_jk``.
    """
    n = np.eye(3) if axes is None else np.asarray(axes, dtype=float)
    if n.shape != (3, 3):
        raise ValueError(f"axes must have shape (3, 3) (one unit vector per row), got {n.shape}")
    if not np.allclose(n @ n.T, np.eye(3), rtol=0, atol=1e-9):
        raise ValueError("axes must be three mutually perpendicular unit vectors (rows)")
    return np.array(
        [
            [inertia_scalar(masses, positions, n[j], n[k], point) for k in range(3)]
            for j in range(3)
        ]
    )


def radius_of_gyration(moment: float, mass: float) -> float:
    """Radius of gyration ``k`` (m) with ``I = m k²``."""
    if not mass > 0:
        raise ValueError(f"mass must be positive for a radius of gyration, got {mass}")
    if not moment >= 0:
        raise ValueError(f"a moment of inertia is non-negative, got {moment}")
    return float(np.sqrt(moment / mass))


# --- solids (about their centre of mass, principal axes along the frame) -----


def point_mass() -> np.ndarray:
    """Inertia (3, 3) of a point mass about itself: zero."""
    return np.zeros((3, 3))


def rod(mass: float, length: float, axis: int = 0) -> np.ndarray:
    """Thin rod of ``length`` along frame axis ``axis`` (0, 1, 2): m L² / 12 across it."""
    i = np.full(3, mass * length**2 / 12.0)
    i[_axis(axis)] = 0.0
    return np.diag(i)


def box(mass: float, lx: float, ly: float, lz: float) -> np.ndarray:
    """Solid cuboid with edges lx, ly, lz along x, y, z."""
    return mass / 12.0 * np.diag([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2])


def cylinder(mass: float, radius: float, length: float, axis: int = 2) -> np.ndarray:
    """Solid cylinder, its axis along frame axis ``axis``: m r²/2 along, m(3r² + L²)/12 across."""
    i = np.full(3, mass * (3.0 * radius**2 + length**2) / 12.0)
    i[_axis(axis)] = mass * radius**2 / 2.0
    return np.diag(i)


def solid_sphere(mass: float, radius: float) -> np.ndarray:
    """Solid sphere: 2 m r² / 5 about every axis."""
    return np.eye(3) * (0.4 * mass * radius**2)


# --- transformations -----------------------------------------------------------


def parallel_axis(mass: float, inertia, offset) -> np.ndarray:
    """Inertia about a point displaced by ``offset`` (3,) from the centre of mass.

    ``I_O = I_G + m (|d|² 1 − d dᵀ)`` where ``d`` is the vector from O to the centre
    of mass (the sign of ``d`` does not matter). Use ``-m`` to go back to the CoM.
    """
    d = np.asarray(offset, dtype=float)
    return np.asarray(inertia, dtype=float) + mass * ((d @ d) * np.eye(3) - np.outer(d, d))


def rotate(inertia, rotation) -> np.ndarray:
    """Re-express an inertia matrix in another frame: ``R I Rᵀ``.

    ``rotation`` (3, 3) maps the inertia's frame to the new frame's coordinates.
    """
    r = np.asarray(rotation, dtype=float)
    return r @ np.asarray(inertia, dtype=float) @ r.T


def combine(mass_a, com_a, inertia_a, mass_b, com_b, inertia_b):
    """Combine two rigid bodies given in one frame into one body.

    Each body is (mass, CoM (3,), inertia (3, 3) about its own CoM), all expressed in
    the same frame. Returns ``(mass, com, inertia)`` with the inertia about the
    combined CoM. Two massless bodies combine to a massless body at the origin.
    """
    m = float(mass_a) + float(mass_b)
    ca, cb = np.asarray(com_a, dtype=float), np.asarray(com_b, dtype=float)
    if m == 0.0:
        return 0.0, np.zeros(3), np.asarray(inertia_a, float) + np.asarray(inertia_b, float)
    c = (mass_a * ca + mass_b * cb) / m
    i = parallel_axis(mass_a, inertia_a, ca - c) + parallel_axis(mass_b, inertia_b, cb - c)
    return m, c, 0.5 * (i + i.T)


# --- validation -----------------------------------------------------------------


def _point(v):
    v = np.asarray(v, dtype=float)
    if v.shape != (3,):
        raise ValueError(f"point must have shape (3,), got {v.shape}")
    return v


def _axis(axis):
    if axis not in (0, 1, 2):
        raise ValueError(f"axis must be 0 (x), 1 (y) or 2 (z), got {axis!r}")
    return axis


def _unit(v, name):
    v = np.asarray(v, dtype=float)
    if v.shape != (3,):
        raise ValueError(f"{name} must have shape (3,), got {v.shape}")
    norm = np.linalg.norm(v)
    if not np.isfinite(norm) or abs(norm - 1.0) > 1e-9:
        raise ValueError(f"{name} must be a unit vector, got norm {norm}")
    return v


def _nearest_valid(eig):
    """Euclidean projection of principal moments onto {λ ≥ 0, λ_i + λ_j ≥ λ_k}.

    With λ1 ≤ λ2 ≤ λ3 only λ1 ≥ 0 and λ1 + λ2 ≥ λ3 can bind. A triangle deficit
    e = λ3 − λ1 − λ2 > 0 projects onto that face, λ + (e/3)(1, 1, −1); if that makes
    λ1 negative the nearest point lies on the edge λ1 = 0, λ2 = λ3 = s. (λ1 < 0 always
    comes with e > 0, since λ3 ≥ λ2.)
    """
    lam = np.asarray(eig, dtype=float)
    order = np.argsort(lam)
    l1, l2, l3 = lam[order]
    e = l3 - l1 - l2
    if e > 0.0:
        x = np.array([l1 + e / 3.0, l2 + e / 3.0, l3 - e / 3.0])
        if x[0] < 0.0:
            s = max(0.5 * (l2 + l3), 0.0)
            x = np.array([0.0, s, s])
    else:
        x = np.array([l1, l2, l3])
    out = np.empty(3)
    out[order] = x
    return out


_CHECK_LIMIT = 1e100  # kg and kg·m²: a sanity bound of check_inertia, not a model bound


def check_inertia(mass, inertia, where: str, rtol: float = 1e-6, atol: float = 1e-6):
    """Validate a body's mass and inertia about its CoM; repair round-off violations.

    Checks: finite numbers, ``mass >= 0``, a (3, 3) matrix, symmetric, positive
    semi-definite, and the triangle inequality of the principal moments
    (``λ_i + λ_j >= λ_k``, which every real mass distribution satisfies).

    A violation (asymmetry, a negative principal moment, a triangle deficit) no
    larger than ``max(rtol * λ_max, atol)`` (kg·m²) is repaired to the nearest
    valid inertia (symmetric part; principal moments projected onto the valid set)
    with an :class:`InertiaWarning` naming ``where``. ``atol`` exists for tiny bodies
    of real files (a 1e-6 kg antenna with a −3.5e-8 kg·m² principal moment) whose
    inertia is numerically meaningless but harmless. Anything larger raises
    :class:`robodyn.ModelError`.

    Returns ``(mass, inertia)`` as a float and a (3, 3) array.
    """
    from .model import ModelError  # model imports this module

    try:
        m = float(mass)
    except (TypeError, ValueError):
        raise ModelError(f"{where}: mass must be a number, got {mass!r}") from None
    try:
        i = np.array(inertia, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{where}: inertia must be a (3, 3) matrix of numbers") from None
    if i.shape != (3, 3):
        raise ModelError(f"{where}: inertia must have shape (3, 3), got {i.shape}")
    if not np.isfinite(m) or not np.all(np.isfinite(i)):
        raise ModelError(f"{where}: mass and inertia must be finite numbers, got m={m}")
    if m < 0:
        raise ModelError(f"{where}: mass must be >= 0, got {m}")
    # Far beyond any body (the Earth: 6e24 kg, 8e37 kg·m²) and small enough that the
    # sums and the eigen-decomposition below cannot overflow (else inf or LinAlgError).
    if m > _CHECK_LIMIT or np.abs(i).max() > _CHECK_LIMIT:
        raise ModelError(
            f"{where}: mass and inertia entries must be at most {_CHECK_LIMIT:.0e} "
            f"(kg, kg·m²), got m={m:.3g}, largest inertia entry {np.abs(i).max():.3g}"
        )
    sym = 0.5 * (i + i.T)
    lam, vec = np.linalg.eigh(sym)
    tol = max(rtol * max(abs(lam).max(), 0.0), atol)
    asym = np.abs(i - i.T).max()
    lo = lam.min()
    deficit = lam.max() - (lam.sum() - lam.max())
    worst = max(asym, -lo, deficit)
    if worst <= 0.0:
        return m, sym
    if worst > tol:
        what = []
        if asym > tol:
            what.append(f"asymmetric by {asym:.3g}")
        if -lo > tol:
            what.append(f"a negative principal moment {lo:.3g}")
        if deficit > tol:
            what.append(
                f"principal moments {np.array2string(lam, precision=4)} that break "
                f"the triangle inequality by {deficit:.3g}"
            )
        raise ModelError(
            f"{where}: inertia is not physical ({'; '.join(what)} kg·m², tolerance "
            f"{tol:.3g}; a loader's inertia_rtol / inertia_atol arguments widen it)"
        )
    fixed = _nearest_valid(lam)
    repaired = (vec * fixed) @ vec.T
    repaired = 0.5 * (repaired + repaired.T)
    if np.abs(repaired - i).max() > 1e-12 * max(abs(lam).max(), 1e-300):
        warnings.warn(
            f"{where}: inertia violates physical validity by {worst:.3g} kg·m² "
            f"(within tolerance {tol:.3g}); repaired to the nearest valid inertia",
            InertiaWarning,
            stacklevel=3,
        )
    return m, repaired
