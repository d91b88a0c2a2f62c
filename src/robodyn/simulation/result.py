"""What :func:`robodyn.simulate` returns: the sampled motion and its joint-limit report."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LimitViolation", "SimulationResult", "limit_report"]


@dataclass(frozen=True)
class LimitViolation:
    """Where a joint left its limits during a simulation.

    ``quantity`` is ``"position"`` (``q`` outside ``[q_min, q_max]``, ``side`` ``"below"``
    or ``"above"``) or ``"velocity"`` (``|q̇|`` above ``velocity_limit``, side
    ``"above"``); ``limit`` the limit crossed, ``t_first`` / ``t_last`` the first and last
    sample times outside it (s), ``worst`` the extreme value reached (rad, m, rad/s,
    m/s) and ``fraction`` the fraction of samples outside.
    """

    joint: int
    name: str
    quantity: str
    side: str
    limit: float
    t_first: float
    t_last: float
    worst: float
    fraction: float


@dataclass(frozen=True)
class SimulationResult:
    """A simulated motion, sampled at ``t`` (N,) s.

    Attributes:
        t: sample times (N,), s; 0 to ``t_final``, spaced ``dt`` (the last interval may
            be shorter).
        q, qd, qdd: joint positions, velocities and accelerations (N, n) (rad, m, /s,
            /s²); ``qdd[k]`` is the direct model's acceleration at ``(t_k, q_k, qd_k,
            tau_k)``.
        tau: the joint torque applied at each sample (N, n), N·m or N; with a zero-order
            hold, the torque held from ``t_k`` on (the last sample: the torque held up
            to it). A closed chain's are its actuator torques (N, n_a), in
            ``model.actuated_names`` order (q, qd, qdd are full states).
        kinetic, potential: energies (N,) J (``robodyn.kinetic_energy`` /
            ``potential_energy`` of the simulated model, a closed chain's tree, with its
            actuator terms when ``actuators``); ``energy = kinetic + potential``. NaN
            where the plant is a provider without a ``potential_energy`` method.
        method, dt, control_period, v_eps: how it was integrated (``control_period``
            ``None``: the controller was evaluated continuously, in every
            right-hand-side evaluation; ``v_eps``: the Coulomb regularisation velocity
            used, ``None`` where there was none or the law was exact).
        evaluations: calls of the direct dynamic model; ``controller_calls``: calls of
            ``controller.torque``.
        limit_violations: :class:`LimitViolation` records, one per joint and limit
            crossed (empty: the motion stayed within the limits).
        success, reason: the integrator's verdict (docs/conventions.md, "Results"):
            ``success`` True and ``reason`` ``"completed"`` when the motion reached
            ``t_final`` (a failed integration raises instead).
        closure_residual: a closed chain's largest closure residual magnitude per
            sample (N,) (m for point rows, cosines for axis rows:
            ``robodyn.closed.closure_residual``); ``None`` for an open chain.
        motor_q, motor_qd, motor_qdd: an elastic-joint model's
            (:class:`robodyn.dynamics.elastic.ElasticModel`) motor positions,
            velocities and accelerations on the joint side, ``θ = θ_m / N`` (N, n) (rad,
            m, /s, /s²); ``None`` for a rigid model. For an elastic model ``q``, ``qd``,
            ``qdd`` are the links', ``tau`` the applied joint-side motor torque
            ``N Γ_m``, the energies :func:`robodyn.dynamics.elastic.elastic_energy`'s
            (transmission springs included) and the limit report the links'.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    energy: np.ndarray
    method: str
    dt: float
    control_period: float | None
    v_eps: float | None
    evaluations: int
    controller_calls: int
    limit_violations: tuple
    success: bool
    reason: str
    closure_residual: np.ndarray | None = None
    motor_q: np.ndarray | None = None
    motor_qd: np.ndarray | None = None
    motor_qdd: np.ndarray | None = None

    @property
    def energy_drift(self) -> float:
        """``max_k |E(t_k) − E(0)|`` (J)."""
        return float(np.max(np.abs(self.energy - self.energy[0])))

    @property
    def relative_energy_drift(self) -> float:
        """:attr:`energy_drift` over the largest kinetic energy of the run.

        The largest kinetic energy is the energy exchanged between T and U, a scale that
        does not depend on where U is zero; a run that never moves falls back to
        ``|E(0)|`` (or 1 J if that is 0).
        """
        scale = float(np.max(self.kinetic))
        if not scale > 0:
            scale = abs(float(self.energy[0])) or 1.0
        return self.energy_drift / scale


def limit_report(model, t, q, qd) -> tuple:
    """:class:`LimitViolation` records of the motion ``q``, ``qd`` (N, n) at ``t`` (N,).

    ``model`` None (a provider without a model): no limits known, ``()``.
    """
    if model is None:
        return ()
    out = []
    for j in range(model.n):
        speed = np.abs(qd[:, j])
        checks = (
            ("position", "below", q[:, j] < model.q_min[j], model.q_min[j], q[:, j], np.min),
            ("position", "above", q[:, j] > model.q_max[j], model.q_max[j], q[:, j], np.max),
            ("velocity", "above", speed > model.velocity_limit[j], model.velocity_limit[j],
             speed, np.max),
        )  # fmt: skip
        for quantity, side, bad, limit, values, extreme in checks:
            if bad.any():
                idx = np.flatnonzero(bad)
                out.append(
                    LimitViolation(
                        joint=j,
                        name=model.joint_names[j],
                        quantity=quantity,
                        side=side,
                        limit=float(limit),
                        t_first=float(t[idx[0]]),
                        t_last=float(t[idx[-1]]),
                        worst=float(extreme(values[idx])),
                        fraction=idx.shape[0] / t.shape[0],
                    )
                )
    return tuple(out)
