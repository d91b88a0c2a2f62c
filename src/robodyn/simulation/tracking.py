"""Tracking one trajectory with several models of the robot in the controller.

:func:`compare_control` runs a desired trajectory under computed-torque control with
the exact model and with simplified, table-based or wrong models, and tabulates what
each costs in tracking error and torque — the lectures' "good compromises lead to a
good result" (seeds/001, implementation) made into a table.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .._validate import positive_float
from ..model import Model
from ..motion.trajectory import Trajectory
from .control import ComputedTorque, ModelDynamics, Reference, as_dynamics
from .integration import SimulationResult, choose_v_eps, simulate

__all__ = ["ControlComparison", "ControlRow", "compare_control"]


@dataclass(frozen=True)
class ControlRow:
    """One model's computed-torque run in :func:`compare_control`.

    ``max_error``, ``rms_error`` (n,): max and RMS over the samples of ``|q − q_d|``
    per joint (rad, m); ``max_torque_difference``, ``rms_torque_difference`` (n,): of
    ``τ − τ_exact`` (N·m, N) against the run with the exact model, sample by sample;
    ``rms_torque`` (n,) the RMS commanded torque; ``result``: the simulation.
    """

    name: str
    max_error: np.ndarray
    rms_error: np.ndarray
    max_torque_difference: np.ndarray
    rms_torque_difference: np.ndarray
    rms_torque: np.ndarray
    result: SimulationResult


@dataclass(frozen=True)
class ControlComparison:
    """The rows of :func:`compare_control`, by model name (the exact model first);
    ``kp``, ``kd`` the gains, ``v_eps`` the Coulomb regularisation of the runs."""

    joint_names: tuple
    rows: dict
    kp: np.ndarray
    kd: np.ndarray
    v_eps: float | None

    def table(self) -> str:
        """A plain-text table: per model and joint the tracking and torque figures."""
        head = (
            f"{'model':<16}{'joint':<16}{'max |e|':>12}{'rms e':>12}"
            f"{'max |dtau|':>13}{'rms dtau':>12}"
        )
        lines = [head, "-" * len(head)]
        for name, row in self.rows.items():
            for j, joint in enumerate(self.joint_names):
                lines.append(
                    f"{name[:15]:<16}{joint[:15]:<16}{row.max_error[j]:12.3e}"
                    f"{row.rms_error[j]:12.3e}{row.max_torque_difference[j]:13.3e}"
                    f"{row.rms_torque_difference[j]:12.3e}"
                )
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.table()


def compare_control(
    plant: Model,
    trajectory: Trajectory,
    models: Mapping,
    *,
    kp=400.0,
    kd=40.0,
    method: str = "rk4",
    dt: float = 1e-3,
    control_period: float | None = None,
    actuators: bool = True,
    v_eps="auto",
    **options,
) -> ControlComparison:
    """Track one trajectory by computed-torque control with the exact and other models.

    The plant is always ``plant`` (simulated by :func:`simulate`); the controller is
    :class:`robodyn.control.ComputedTorque` with gains ``kp`` (1/s²) and ``kd`` (1/s)
    and, in turn, the exact model (the row ``"exact"``: the plant's own dynamics as
    simulated, its Coulomb friction regularised with the simulation's ``v_eps``) and each
    entry of ``models`` (a simplified Model, a look-up table, a small-angle model, a
    model with wrong parameters, any dynamics provider). Each run starts on the
    trajectory (``q0 = q_d(0)``, ``qd0 = qd_d(0)``) and lasts its duration.

    Friction: a Model in ``models`` is given the plant's Coulomb law (the runs'
    ``v_eps``, in the result); a provider keeps its own, so build look-up tables and
    small-angle models with the same ``v_eps`` (pass it explicitly to both, or take it
    from :func:`choose_v_eps`) unless the friction mismatch is part of what is compared.

    Args:
        plant: the robot being controlled.
        trajectory: the desired motion (a :class:`robodyn.trajectory.Trajectory`).
        models: ``{name: model}``, the controller models to compare (not ``"exact"``).
        kp, kd: computed-torque gains, numbers or (n,).
        method, dt, control_period, actuators, v_eps, options: passed to
            :func:`simulate` (defaults: RK4 at 1 kHz, torque held over each step).

    Returns:
        A :class:`ControlComparison`; ``print()`` it for the table.
    """
    _check_inputs(plant, trajectory, models)
    q0 = trajectory.q[0]
    used = choose_v_eps(
        plant, q0, method=method, dt=positive_float(dt, "dt"), v_eps=v_eps, actuators=actuators
    )
    controllers = _controllers(plant, trajectory, models, kp, kd, actuators, used)
    ref = Reference(trajectory)
    rows = {}
    exact_tau = None
    for name, ctrl in controllers.items():
        res = simulate(
            plant,
            ctrl,
            trajectory.duration,
            q0,
            trajectory.qd[0],
            method=method,
            dt=dt,
            control_period=control_period,
            actuators=actuators,
            v_eps=0.0 if used is None else used,
            **options,
        )
        if exact_tau is None:
            exact_tau = res.tau
        rows[name] = _row(name, res, ref, exact_tau)
    first = controllers["exact"]
    return ControlComparison(plant.joint_names, rows, first.kp.copy(), first.kd.copy(), used)


def _check_inputs(plant, trajectory, models) -> None:
    if not isinstance(plant, Model):
        raise ValueError(f"plant must be a robodyn.Model, got {type(plant).__name__}")
    if not isinstance(trajectory, Trajectory):
        raise ValueError(f"trajectory must be a Trajectory, got {type(trajectory).__name__}")
    if trajectory.q.shape[1] != plant.n:
        raise ValueError(
            f"trajectory has {trajectory.q.shape[1]} joints, plant {plant.name!r} has {plant.n}"
        )
    if trajectory.duration <= 0:
        raise ValueError("trajectory must last longer than 0 s")
    if not isinstance(models, Mapping) or not models:
        raise ValueError("models must be a non-empty mapping {name: model or provider}")
    if "exact" in models:
        raise ValueError("models must not contain 'exact': that row is always the plant")


def _controllers(plant, trajectory, models, kp, kd, actuators, v_eps) -> dict:
    """``{"exact": ..., name: ...}`` computed-torque controllers, the plant's first."""
    exact = ModelDynamics(plant, actuators=actuators, v_eps=v_eps)
    controllers = {"exact": ComputedTorque(exact, kp, kd, trajectory)}
    for name, m in models.items():
        provider = (
            ModelDynamics(m, actuators=actuators, v_eps=v_eps)
            if isinstance(m, Model)
            else as_dynamics(m, actuators=actuators, name=f"models[{name!r}]")
        )
        controllers[str(name)] = ComputedTorque(provider, kp, kd, trajectory)
    return controllers


def _row(name, res, ref, exact_tau) -> ControlRow:
    """Tracking error (against ``ref``) and torque difference (against ``exact_tau``)."""
    qr, _, _ = ref.sample(res.t)
    err = np.abs(res.q - qr)
    dtau = res.tau - exact_tau
    return ControlRow(
        name=name,
        max_error=err.max(axis=0),
        rms_error=np.sqrt(np.mean(err**2, axis=0)),
        max_torque_difference=np.abs(dtau).max(axis=0),
        rms_torque_difference=np.sqrt(np.mean(dtau**2, axis=0)),
        rms_torque=np.sqrt(np.mean(res.tau**2, axis=0)),
        result=res,
    )
