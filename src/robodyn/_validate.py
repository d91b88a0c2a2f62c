"""Argument checks shared by the public numeric functions (once per call, never in kernels)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Below this many samples a batch runs on one thread: thread start-up costs more.
PARALLEL_THRESHOLD = 256
_FLOAT64 = np.dtype(np.float64)  # a singleton: `is` is the cheapest test


def state(model, value, name: str = "q") -> tuple[np.ndarray, tuple[int, ...]]:
    """``value`` as a C-contiguous float64 (N, n) array and its leading shape.

    Accepts one state ``(n,)`` or a batch ``(..., n)``; raises ``ValueError`` naming
    the argument, the shape it got and the shape it wanted.
    """
    n = model.n
    if (
        type(value) is np.ndarray
        and value.ndim == 1
        and value.dtype is _FLOAT64
        and value.shape[0] == n
        and value.flags.c_contiguous
    ):  # the common single state: a view, no copy
        flat = value.reshape(1, n)
        if not _all_finite(flat):
            raise ValueError(f"{name} contains non-finite values (NaN or inf)")
        return flat, ()
    a = np.asarray(value, dtype=np.float64)
    if a.ndim == 0 or a.shape[-1] != n:
        raise ValueError(
            f"{name} must have shape ({n},) or (..., {n}) for model {model.name!r}, "
            f"got shape {a.shape}"
        )
    lead = a.shape[:-1]
    flat = np.ascontiguousarray(a.reshape(math.prod(lead), n))
    # A compiled loop is ~5x cheaper than np.isfinite(...).all() on one state; NumPy's
    # vectorised test wins on large batches.
    if not (_all_finite(flat) if flat.shape[0] < 1024 else np.isfinite(flat).all()):
        raise ValueError(f"{name} contains non-finite values (NaN or inf)")
    return flat, lead


def states(model, *named) -> tuple[list[np.ndarray], tuple[int, ...]]:
    """Several state arrays ``(value, name)`` of the same leading shape, as in :func:`state`.

    Returns the (N, n) arrays and the common leading shape; a mismatch names both
    arguments and their shapes.
    """
    flats, lead0, name0 = [], None, None
    for value, name in named:
        flat, lead = state(model, value, name)
        if lead0 is None:
            lead0, name0 = lead, name
        elif lead != lead0:
            raise ValueError(
                f"{name} has leading shape {lead} but {name0} has {lead0}; "
                "states of one call must have the same leading shape"
            )
        flats.append(flat)
    return flats, lead0


@njit(cache=True)
def _all_finite(a):
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            if not np.isfinite(a[i, j]):
                return False
    return True


def point(value, name: str = "point") -> np.ndarray:
    """A finite (3,) float64 vector."""
    a = np.asarray(value, dtype=np.float64)
    if a.shape != (3,):
        raise ValueError(f"{name} must have shape (3,), got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} contains non-finite values (NaN or inf)")
    return np.ascontiguousarray(a)


def chunks(count: int, parallel: bool) -> int:
    """Number of chunks a batch kernel splits ``count`` samples into (one per thread)."""
    if not parallel or count < PARALLEL_THRESHOLD:
        return 1
    import numba

    return max(1, min(numba.get_num_threads(), count // 64))


# --------------------------------------------------------------------------- scalars


def _real(value, name: str, what: str) -> float:
    """``value`` as a finite Python float, refusing bools, strings and non-numbers."""
    if isinstance(value, (bool, np.bool_, str, bytes)):
        raise ValueError(f"{name} must be {what}, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name} must be {what}, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be {what}, got {value!r}")
    return x


def finite_float(value, name: str) -> float:
    """A finite real number as a float; ``ValueError`` naming ``name`` otherwise.

    Bools, strings, NaN, ±inf and objects without ``__float__`` are refused.
    """
    return _real(value, name, "a finite number")


def positive_float(value, name: str, *, allow_zero: bool = False, maximum=None) -> float:
    """A finite number ``> 0`` (``>= 0`` with ``allow_zero``), at most ``maximum`` if given.

    Returns it as a float; ``ValueError`` naming ``name`` and what it got otherwise
    (bools, strings, NaN and ±inf are refused).
    """
    what = "a finite number >= 0" if allow_zero else "a positive finite number"
    if maximum is not None:
        what += f" <= {maximum:g}"
    x = _real(value, name, what)
    if x < 0 or (x == 0 and not allow_zero) or (maximum is not None and x > maximum):
        raise ValueError(f"{name} must be {what}, got {value!r}")
    return x


def positive_int(value, name: str, *, minimum: int = 1, maximum=None) -> int:
    """An integer ``>= minimum`` (and ``<= maximum`` if given) as an int.

    Accepts Python and NumPy integers and integral floats (``3.0``); refuses bools,
    strings, fractions, NaN and ±inf with a ``ValueError`` naming ``name``.
    """
    what = f"an integer >= {minimum}" + ("" if maximum is None else f" and <= {maximum}")
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be {what}, got {value!r}")
    if isinstance(value, (int, np.integer)):
        k = int(value)
    else:
        x = _real(value, name, what)
        if not x.is_integer():
            raise ValueError(f"{name} must be {what}, got {value!r}")
        k = int(x)
    if k < minimum or (maximum is not None and k > maximum):
        raise ValueError(f"{name} must be {what}, got {value!r}")
    return k
