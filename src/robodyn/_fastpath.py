"""What the single-state fast paths share (``rnea._rnea_one``, ``aba``, ``crba``).

A fast path is an ``njit`` with an explicit signature built from these types, so Numba
refuses (``TypeError``) anything but contiguous float64 vectors without compiling a new
specialisation; it checks lengths and range itself with :func:`vector_ok` and
reports ``ok``, and on ``not ok`` the public function takes its validating path, which
raises the error that names the argument. That saves a second compiled call (~0.2 µs)
on a ~2 µs budget. Under ``NUMBA_DISABLE_JIT=1`` the fast paths are skipped.

The callers call the compiled function through :func:`entry`, its machine-code entry
point, which skips the dispatcher's type matching (~0.2 µs of a ~1 µs call) and so
also its checks: a caller passes only arrays it has checked itself with
:func:`is_vector` (exactly ``np.ndarray``, one axis, float64 in native byte order,
C-contiguous) and arrays it made.
"""

from __future__ import annotations

import numpy as np
from numba import config, njit, types

from ._describe import STATE_BOUND  # the accepted range of a state value (1e30)

JIT_DISABLED = bool(config.DISABLE_JIT)
# The fast paths' callers test ``type(x) is NDARRAY``: Numba types an ndarray subclass
# by its data alone (a np.ma.MaskedArray once a plain array of its kind has been seen),
# so a mask would be ignored silently. ~15 ns an argument.
NDARRAY = np.ndarray
VECTOR = types.float64[::1]
MATRIX = types.float64[:, ::1]
PACKED = types.Array(types.float64, 2, "C", readonly=True)  # Model.packed
GRAVITY = types.Array(types.float64, 1, "C", readonly=True)  # Model.gravity


F64 = np.dtype(np.float64)  # the native float64 dtype (a '>f8' array's dtype is another)
# A one-axis array of 8-byte items with strides (8,) is C-contiguous; one comparison of
# the strides tuple checks both (~45 ns against ~65 ns for ``ndim`` and ``flags``). A
# vector of length 0 or 1 with other strides is contiguous too but goes the validating
# way, with the same result.
STRIDE = (8,)
# The hot paths allocate their result with this: one global lookup, not ``np`` then
# ``.empty``, and a constant shape tuple where there is one (~25 ns of a ~0.7 µs call).
EMPTY = np.empty
SHAPE_44 = (4, 4)


def is_vector(a) -> bool:
    """True when ``a`` is a plain NumPy float64 vector a fast path's entry may take:
    exactly ``np.ndarray``, one axis, native float64, C-contiguous (strides ``(8,)``).
    The hot paths inline this test (a Python call costs ~50 ns)."""
    return type(a) is NDARRAY and a.strides == STRIDE and a.dtype is F64


def entry(dispatcher):
    """The machine-code entry point of ``dispatcher``'s one compiled signature (an njit
    with an explicit signature), or ``dispatcher`` itself where Numba exposes none or
    under ``NUMBA_DISABLE_JIT=1``. Its arguments are not type-checked: see above."""
    try:
        (signature,) = dispatcher.signatures
        return dispatcher.overloads[signature].entry_point
    except (AttributeError, KeyError, TypeError, ValueError):
        return dispatcher


@njit(cache=True, inline="always")
def vector_ok(a, n):
    """True when ``a`` has length ``n`` and only values within ±STATE_BOUND (no NaN)."""
    if a.shape[0] != n:
        return False
    for j in range(n):
        if not abs(a[j]) <= STATE_BOUND:
            return False
    return True
