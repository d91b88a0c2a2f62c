"""Numba kernels of the look-up tables (:mod:`robodyn.simulation.lookup`).

One table (B's upper triangle, or G) is a list of *groups*: components that depend on
the same joints, tabulated on a regular grid over those joints. For Numba the groups
are packed into a *descriptor* of two flat arrays, with this named layout:

``ints`` (int64): ``ints[0]`` the number of groups, then one record per group,

    [DIMS, COMPONENTS, VALUE_OFFSET, joints (DIMS), points (DIMS), components (COMPONENTS)]

``DIMS`` the grid's dimension (0: constants), ``COMPONENTS`` how many of the table's
components the group holds, ``VALUE_OFFSET`` where its values start in ``values``
(row-major over the grid, components fastest), then the joint of each grid axis, the
number of points on it and the table components the group fills;

``reals`` (float64): per group and grid axis, in the same order, the triple
``(LO, STEP, PERIODIC)``: the axis start (rad, m), its spacing and 1.0 for a periodic
axis (else 0.0).

:func:`pack_groups` builds it; :func:`interpolate` reads it with :func:`_group_record`
and evaluates each group in named steps (per-axis stencils, then the stencil corners),
each inlined by Numba (``inline="always"``) so that the split costs nothing.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["interpolate", "pack_groups"]

# The fixed fields at the start of a group record in ``ints``.
DIMS, COMPONENTS, VALUE_OFFSET = 0, 1, 2
HEADER = 3
# The fields of one grid axis in ``reals``.
LO, STEP, PERIODIC = 0, 1, 2
AXIS_FIELDS = 3


def pack_groups(groups, lo, step, periodic):
    """The descriptor ``(ints, reals, values)`` of a table's groups (module docstring).

    Args:
        groups: ``(joints, points, components, values)`` per group; ``values`` of shape
            ``(prod(points), len(components))`` (``(len(components),)`` for constants).
        lo, step: (n,) each joint's grid start and spacing (rad, m).
        periodic: (n,) bool, joints whose grid wraps over one turn.
    """
    ints = [len(groups)]
    reals = []
    chunks = []
    offset = 0
    for joints, points, comps, vals in groups:
        record = [0] * HEADER
        record[DIMS], record[COMPONENTS], record[VALUE_OFFSET] = len(joints), len(comps), offset
        ints += [*record, *joints, *points, *comps]
        for j in joints:
            axis = [0.0] * AXIS_FIELDS
            axis[LO], axis[STEP], axis[PERIODIC] = lo[j], step[j], 1.0 if periodic[j] else 0.0
            reals += axis
        chunks.append(vals.reshape(-1))
        offset += vals.size
    values = np.concatenate(chunks) if chunks else np.zeros(0)
    return (
        np.array(ints, dtype=np.int64),
        np.array(reals if reals else [0.0], dtype=np.float64),
        values,
    )


@njit(cache=True)
def _axis_weights(x, lo, step, g, periodic, cubic, idx, w, dw):
    """Interpolation stencil of one grid axis at coordinate x: 2 (linear) or 4 (cubic)
    grid indices ``idx``, weights ``w`` and their derivatives ``dw`` (per unit of x).

    Non-periodic axes clamp x to the grid (constant extrapolation, zero slope outside);
    cubic uses Keys' boundary rule f(-1) = 3 f(0) − 3 f(1) + f(2) at the ends.
    """
    u = (x - lo) / step
    inside = 1.0
    if periodic:
        u = u - g * math.floor(u / g)
        i = math.floor(u)
        if i >= g:  # rounding at the period's end
            i = 0
            u = 0.0
        f = u - i
    else:
        top = g - 1.0
        if u < 0.0:
            u = 0.0
            inside = 0.0
        elif u > top:
            u = top
            inside = 0.0
        i = int(u)
        if i > g - 2:
            i = g - 2
        f = u - i
    if not cubic:
        idx[0] = i
        idx[1] = (i + 1) % g if periodic else i + 1
        w[0] = 1.0 - f
        w[1] = f
        dw[0] = -inside / step
        dw[1] = inside / step
        return
    f2 = f * f
    f3 = f2 * f
    a0 = 0.5 * (-f3 + 2.0 * f2 - f)
    a1 = 0.5 * (3.0 * f3 - 5.0 * f2 + 2.0)
    a2 = 0.5 * (-3.0 * f3 + 4.0 * f2 + f)
    a3 = 0.5 * (f3 - f2)
    s = inside / step
    d0 = 0.5 * (-3.0 * f2 + 4.0 * f - 1.0) * s
    d1 = 0.5 * (9.0 * f2 - 10.0 * f) * s
    d2 = 0.5 * (-9.0 * f2 + 8.0 * f + 1.0) * s
    d3 = 0.5 * (3.0 * f2 - 2.0 * f) * s
    if periodic:
        idx[0] = (i - 1) % g
        idx[1] = i
        idx[2] = (i + 1) % g
        idx[3] = (i + 2) % g
    else:
        idx[0] = i - 1
        idx[1] = i
        idx[2] = i + 1
        idx[3] = i + 2
        if i == 0:  # ghost f(-1) = 3 f(0) - 3 f(1) + f(2)
            a1 += 3.0 * a0
            a2 -= 3.0 * a0
            a3 += a0
            d1 += 3.0 * d0
            d2 -= 3.0 * d0
            d3 += d0
            a0 = 0.0
            d0 = 0.0
            idx[0] = 0
        if i + 2 > g - 1:  # ghost f(g) = 3 f(g-1) - 3 f(g-2) + f(g-3)
            a2 += 3.0 * a3
            a1 -= 3.0 * a3
            a0 += a3
            d2 += 3.0 * d3
            d1 -= 3.0 * d3
            d0 += d3
            a3 = 0.0
            d3 = 0.0
            idx[3] = g - 1
    w[0] = a0
    w[1] = a1
    w[2] = a2
    w[3] = a3
    dw[0] = d0
    dw[1] = d1
    dw[2] = d2
    dw[3] = d3


@njit(cache=True, inline="always")
def _group_record(ints, p):
    """The group record starting at ``ints[p]``: ``(dims, components, value_offset,
    joints_at, points_at, components_at, next_p)``, the last four positions in ``ints``."""
    dims = ints[p + DIMS]
    ncomp = ints[p + COMPONENTS]
    joints_at = p + HEADER
    points_at = joints_at + dims
    comps_at = points_at + dims
    return dims, ncomp, ints[p + VALUE_OFFSET], joints_at, points_at, comps_at, comps_at + ncomp


@njit(cache=True, inline="always")
def _grid_strides(ints, points_at, dims, stride):
    """Row-major strides of the group's grid into ``stride[:dims]`` (last axis fastest)."""
    acc = 1
    for d in range(dims - 1, -1, -1):
        stride[d] = acc
        acc *= ints[points_at + d]


@njit(cache=True, inline="always")
def _stencils(q, s, ints, reals, r, joints_at, points_at, dims, cubic, idx, w, dw):
    """Each grid axis's stencil at the state ``q[s]``: ``idx``, ``w``, ``dw`` rows
    ``[:dims]``; the axes' (lo, step, periodic) start at ``reals[r]``."""
    for d in range(dims):
        a = r + AXIS_FIELDS * d
        _axis_weights(
            q[s, ints[joints_at + d]],
            reals[a + LO],
            reals[a + STEP],
            ints[points_at + d],
            reals[a + PERIODIC] != 0.0,
            cubic,
            idx[d],
            w[d],
            dw[d],
        )


@njit(cache=True, inline="always")
def _corner(it, dims, slots, idx, stride, w, sel):
    """Corner ``it`` of the stencil (base-``slots`` digits, last axis fastest): its flat
    grid index and weight; ``sel[:dims]`` receives the slot chosen on each axis."""
    rem = it
    flat = 0
    wt = 1.0
    for d in range(dims - 1, -1, -1):
        k = rem % slots
        rem //= slots
        sel[d] = k
        flat += idx[d, k] * stride[d]
        wt *= w[d, k]
    return flat, wt


@njit(cache=True, inline="always")
def _corner_gradient(dims, sel, w, dw, wd):
    """∂(corner weight)/∂x_d for each axis d into ``wd[:dims]`` (per unit of x_d)."""
    for d in range(dims):
        x = dw[d, sel[d]]
        for e in range(dims):
            if e != d:
                x *= w[e, sel[e]]
        wd[d] = x


@njit(cache=True, inline="always")
def _add_corner(
    s, values, base, ints, comps_at, joints_at, ncomp, dims, wt, wd, grad_on, out, grad
):
    """Add one corner's values ``values[base : base + ncomp]`` with weight ``wt`` to
    ``out[s]`` (and with ``wd`` to ``grad[s]``)."""
    for c in range(ncomp):
        val = values[base + c]
        comp = ints[comps_at + c]
        out[s, comp] += wt * val
        if grad_on:
            for d in range(dims):
                grad[s, comp, ints[joints_at + d]] += wd[d] * val


@njit(cache=True)
def interpolate(q, ints, reals, values, cubic, with_grad, out, grad):
    """All groups of one table at the states q (N, n), into out (N, m), grad (N, m, n).

    The descriptor ``(ints, reals, values)`` is :func:`pack_groups`'s; ``grad`` is only
    written with ``with_grad``.
    """
    count, n = q.shape
    m = out.shape[1]
    slots = 4 if cubic else 2
    idx = np.empty((n, 4), dtype=np.int64)
    w = np.empty((n, 4))
    dw = np.empty((n, 4))
    stride = np.empty(n, dtype=np.int64)
    sel = np.empty(n, dtype=np.int64)
    wd = np.empty(n)
    for s in range(count):
        for c in range(m):
            out[s, c] = 0.0
            if with_grad:
                for j in range(n):
                    grad[s, c, j] = 0.0
        p = 1
        r = 0
        for _ in range(ints[0]):
            dims, ncomp, voff, joints_at, points_at, comps_at, p = _group_record(ints, p)
            _grid_strides(ints, points_at, dims, stride)
            _stencils(q, s, ints, reals, r, joints_at, points_at, dims, cubic, idx, w, dw)
            r += AXIS_FIELDS * dims
            for it in range(slots**dims):
                flat, wt = _corner(it, dims, slots, idx, stride, w, sel)
                if with_grad:
                    _corner_gradient(dims, sel, w, dw, wd)
                elif wt == 0.0:
                    continue
                base = voff + flat * ncomp
                _add_corner(
                    s,
                    values,
                    base,
                    ints,
                    comps_at,
                    joints_at,
                    ncomp,
                    dims,
                    wt,
                    wd,
                    with_grad,
                    out,
                    grad,
                )
