"""Which :func:`robodyn.simulate` calls the compiled loop can run, and its arrays.

The compiled loop (``_compiled_loop.run_rollouts``) takes a Model plant without
``f_ext`` (open chains), a fixed-step method, and a built-in controller whose law and
model it can evaluate: ``None`` (zero torque), open-loop torques (:class:`OpenLoop`),
:class:`~robodyn.control.PD` and :class:`~robodyn.control.PID` (``joints=None``),
:class:`~robodyn.control.GravityCompensatedPD`, :class:`~robodyn.control.ComputedTorque`
and :class:`~robodyn.control.FeedForwardPD` whose model is a :class:`robodyn.Model`
(exact or simplified: a Model either way; wrapped in a plain ``ModelDynamics``) or a
:class:`~robodyn.simulation.lookup.LookupTable` (its interpolation kernel, ``_lookup_kernels``),
each following a set point or a :class:`~robodyn.trajectory.Trajectory`. Everything
else (subclasses, callables as references, small-angle models, other providers,
closed chains, ``f_ext``, adaptive methods) takes the general path.
"""

from __future__ import annotations

import numba
import numpy as np

from .._layout import WIDTH
from ..model import Model
from . import _compiled_loop as loop
from .control import (
    _HERMITE,
    PD,
    PID,
    ComputedTorque,
    FeedForwardPD,
    GravityCompensatedPD,
    Reference,
)
from .lookup import LookupTable
from .providers import ModelDynamics, _without_coulomb
from .regularisation import FIXED_STEP_METHODS

# Tests set this False to force the general path (the two must agree).
ENABLED = True

_CODES = {
    PD: loop.PD,
    PID: loop.PID,
    GravityCompensatedPD: loop.GRAVITY_PD,
    ComputedTorque: loop.COMPUTED_TORQUE,
    FeedForwardPD: loop.FEED_FORWARD_PD,
}


class OpenLoop:
    """Sampled torques as a controller: row ``i`` of ``torques`` (rows, n) (N·m, N) is
    held over the ``i``-th control period (``sampled``: called once per period, in
    order; ``reset()`` rewinds it). What ``simulate`` makes of a torque array."""

    sampled = True

    def __init__(self, torques: np.ndarray):
        self.torques = torques
        self.n = torques.shape[1]
        self._row = 0

    def reset(self) -> None:
        """Back to the first row."""
        self._row = 0

    def torque(self, t, q, qd) -> np.ndarray:
        """The next row of torques (n,); past the last row, the last row."""
        row = self.torques[min(self._row, self.torques.shape[0] - 1)]
        self._row += 1
        return row


def _reference_data(ref: Reference, n: int):
    """(times (K,), segments (max(K − 1, 1), 6, n), q, qd, qdd (K, n), Hermite basis), or
    None for a callable reference."""
    if ref._traj is not None:
        ts, q, qd, qdd = ref._traj
        seg = ref._segments if ts.shape[0] > 1 else np.zeros((1, 6, n))
        arrays = (ts, seg, q, qd, qdd)
    elif getattr(ref, "_fn", None) is None:
        const = ref._const
        arrays = (np.zeros(1), np.zeros((1, 6, n)), const[0][None], const[1][None],
                  const[2][None])  # fmt: skip
    else:
        return None
    out = tuple(np.ascontiguousarray(a, dtype=np.float64) for a in arrays)
    return (*out, np.ascontiguousarray(_HERMITE))


def _dummy_reference(n: int):
    z = np.zeros((1, n))
    return (np.zeros(1), np.zeros((1, 6, n)), z, z, z, np.ascontiguousarray(_HERMITE))


def _no_table(n):
    """The look-up table slot of a controller without one (never read)."""
    ints, reals, values = np.zeros(1, dtype=np.int64), np.zeros(1), np.zeros(1)
    tab = (ints, reals, values, ints, reals, values)
    return tab, np.zeros((2, 0), dtype=np.int64), np.zeros(3)


def _table(table: LookupTable):
    """A look-up table's descriptors for the compiled loop: (B's and G's (ints, reals,
    values), B's upper-triangle indices (2, m), (cubic, coriolis, v_eps or 0))."""
    b, g = table._b, table._g
    tab = tuple(np.ascontiguousarray(a) for a in (b.ints, b.reals, b.values, g.ints, g.reals,
                                                  g.values))  # fmt: skip
    iu = np.ascontiguousarray(np.stack(table._iu), dtype=np.int64)
    v_eps = 0.0 if table.v_eps is None else float(table.v_eps)
    return tab, iu, np.array([float(table._cubic), float(table.coriolis), v_eps])


def _controller_model(controller, n):
    """(packed, gravity, actuators, use_lut, table) of a model-based controller's model:
    a plain ModelDynamics of a Model or a LookupTable; None for any other."""
    dyn = controller.dynamics
    if type(dyn) is LookupTable:
        pk = np.array(dyn.model.packed, dtype=np.float64)
        return pk, np.array(dyn.model.gravity), dyn.actuators, True, _table(dyn)
    if type(dyn) is not ModelDynamics or dyn._regularise or type(dyn.model) is not Model:
        return None
    gravity_pd = type(controller) is GravityCompensatedPD
    pk = dyn.model.packed if gravity_pd else dyn._rnea_model.packed
    pk = np.array(pk, dtype=np.float64)
    return pk, np.array(dyn.model.gravity), bool(dyn.actuators), False, _no_table(n)


def controller_plan(controller, n: int):
    """(code, gains (4, n), (cpk, cg, cact), reference arrays, open-loop torques
    (rows, n) or None) for the compiled loop, or None when it cannot evaluate it."""
    gains = np.zeros((4, n))
    ctl = (np.zeros((n, WIDTH)), np.zeros(3), False, False, _no_table(n))
    if controller is None:
        return loop.NONE, gains, ctl, _dummy_reference(n), None
    if type(controller) is OpenLoop:
        if controller.n != n:
            return None
        return loop.OPEN_LOOP, gains, ctl, _dummy_reference(n), controller.torques
    code = _CODES.get(type(controller))
    if code is None or getattr(controller, "joints", None) is not None or controller.n != n:
        return None
    ref = _reference_data(controller.reference, n)
    if ref is None or ref[2].shape[1] != n:
        return None
    gains[0] = controller.kp
    gains[2] = controller.kd
    if code == loop.PID:
        gains[1] = controller.ki
        gains[3] = controller.integral_limit
    if code in (loop.GRAVITY_PD, loop.COMPUTED_TORQUE, loop.FEED_FORWARD_PD):
        ctl = _controller_model(controller, n)
        if ctl is None:
            return None
    return code, gains, ctl, ref, None


def plan(plant_model, provider, closed, f_ext, method, controller, n):
    """The controller plan when the compiled loop can run this simulation, else None."""
    if not ENABLED or method not in FIXED_STEP_METHODS:
        return None
    if provider is not None or closed is not None or f_ext is not None:
        return None
    if type(plant_model) is not Model:
        return None
    return controller_plan(controller, n)


def _plant_arrays(models, v_eps, actuators):
    """(packed (M, n, W), gravity (M, 3), Coulomb + and − (M, n), 1 / v_eps (N,), act).

    ``models`` (M,) are the plants (M = 1 or N), ``v_eps`` (N,) each rollout's
    regularisation velocity (None: exact law). A regularised plant's packed array has
    its Coulomb friction zeroed (the kernel subtracts the tanh law), as the general
    path's ``_without_coulomb``.
    """
    regularise = [v is not None for v in v_eps]
    if len(models) == 1 and any(regularise) != all(regularise):
        models = [models[0]] * len(v_eps)  # mixed: one packed array per rollout
    pks = np.stack(
        [
            (_without_coulomb(m) if regularise[i if len(models) > 1 else 0] else m).packed
            for i, m in enumerate(models)
        ]
    )
    gravity = np.stack([m.gravity for m in models])
    cpos = np.stack([m.coulomb_pos for m in models]).astype(np.float64)
    cneg = np.stack([m.coulomb_neg for m in models]).astype(np.float64)
    inv = np.array([0.0 if v is None else 1.0 / v for v in v_eps])
    return (np.ascontiguousarray(pks), np.ascontiguousarray(gravity), cpos, cneg, inv,
            bool(actuators))  # fmt: skip


def run(models, v_eps, actuators, times, every, method, q0, qd0, control, torques, slots):
    """Run the compiled loop on N rollouts.

    ``models``: 1 or N plants; ``q0``, ``qd0`` (N, n); ``control`` a
    :func:`controller_plan`; ``torques`` (N or 1, rows, n) or None; ``slots`` (steps + 1,)
    the output row of each sample (-1: not kept). Returns ``(Q, V, A, T)`` (N, kept, n),
    the kinetic and potential energies (N, kept), the PID integral (N, n) and clock
    (N, 2), and the status (N,) (-1, or the step where a rollout stopped).
    """
    count, n = q0.shape
    kept = int(slots.max()) + 1
    code, gains, ctl, ref, _ = control
    if torques is None:
        torques = np.zeros((1, 1, n))
    out = tuple(np.zeros((count, kept, n)) for _ in range(4))
    out = (*out, np.zeros((count, n)), np.zeros((count, 2)))
    out = (*out, np.zeros((count, kept)), np.zeros((count, kept)))
    status = np.full(count, -1, dtype=np.int64)
    plant = _plant_arrays(models, v_eps, actuators)
    # One rollout per chunk, handed out one at a time (dynamic scheduling): threads
    # that finish early, or were descheduled on a busy machine, even out; a chunk's
    # scratch (a few small arrays) costs ~1 µs against a rollout's thousands of steps.
    with numba.parallel_chunksize(1):
        loop.run_rollouts(
            plant, times, int(every), method == "rk4", q0, qd0, code, gains, ctl, ref,
            np.ascontiguousarray(torques, dtype=np.float64), slots, out, status, count,
        )  # fmt: skip
    return out[:4], out[6:], out[4], out[5], status
