"""A-priori torques along a trajectory: what each joint and each motor must deliver.

The lectures' question (seeds/001, "couples a priori"): given a desired motion, the
inverse dynamic model gives the joint torques Γ(t); through the gear ratio N each motor
delivers Γ_m = Γ / N at the speed N q̇ (rotor inertia and friction are part of Γ, as
the model's actuators say). A motor is sized on its peak torque Γmax and its RMS
torque Γrms (the thermal load), its peak speed and power.

A closed chain (:class:`robodyn.closed.ClosedChain`, a parallel robot) is reported on
its actuated joints (its motors): Γ_a = Wᵀ Γ_tree (:func:`robodyn.closed.inverse_dynamics`),
each term of the split projected the same way, so the terms still add up to Γ_a. Its
Cartesian paths (``robodyn.cartesian.ellipse`` etc.) come as full consistent states
from the closed chain's inverse kinematics; the ``robodyn report`` command's default
for a parallel robot is the ellipse in its working plane (see :mod:`robodyn.cli`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._compat import trapezoid
from .._describe import MAX_MASS
from .._validate import positive_float
from ..closed import assemble, velocity_map
from ..closed.chain import ClosedChain, is_closed
from ..closed.dynamics import inverse_dynamics as closed_inverse_dynamics
from ..dynamics.elastic import ElasticModel, elastic_model
from ..dynamics.elastic_inverse import trajectory_inverse
from ..dynamics.friction import coulomb_torque
from ..dynamics.rnea import gravity_torque, inverse_dynamics, motor_torques
from ..model import PRISMATIC, Model
from ..motion.trajectory import Trajectory, check_limits
from ..payload import Payload, with_payload

__all__ = ["TorqueReport", "torque_report"]

TERMS = ("inertial", "coriolis", "gravity", "friction", "spring")


@dataclass(frozen=True)
class TorqueReport:
    """Torques of a trajectory, per joint (index ``j`` in q order).

    Time series, named as in :class:`~robodyn.motion.trajectory.Trajectory`: ``t`` (N,)
    s; ``q``, ``qd``, ``qdd`` (N, n); ``tau`` (N, n) joint-side Γ (N·m or N);
    ``motor_tau`` (N, n) motor-side Γ / N (:func:`robodyn.motor_torques`); ``terms``:
    the split of ``tau`` into the lectures' ``"inertial"`` B(q) q̈ (rotor inertia
    included), ``"coriolis"`` C(q, q̇) q̇, ``"gravity"`` G(q), ``"friction"`` (viscous
    and Coulomb) and ``"spring"`` K (q − q_rest), which add up to ``tau``.

    Per joint (n,): ``peak_torque`` max |Γ|, ``rms_torque`` sqrt(mean Γ²),
    ``peak_motor_torque``, ``rms_motor_torque``, ``peak_speed`` max |q̇| (rad/s or m/s),
    ``peak_motor_speed`` max |N q̇|, ``peak_power`` max |Γ q̇| (W), ``energy`` ∫ |Γ q̇| dt
    (J, trapezoidal rule), and ``torque_utilisation`` / ``speed_utilisation``: peak over
    the model's effort / velocity limit (NaN where the model has none).

    For a closed chain the joints are its actuated ones (``joint_names`` =
    ``model.actuated_names``, n_a of them): ``q``, ``qd``, ``qdd`` are the actuated
    joints' motion and ``tau``, ``motor_tau``, the terms (N, n_a), every per-joint
    figure (n_a,) (the passive joints' motion: ``robodyn.closed.assemble``).
    """

    model_name: str
    joint_names: tuple
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    motor_tau: np.ndarray
    terms: dict
    peak_torque: np.ndarray
    rms_torque: np.ndarray
    peak_motor_torque: np.ndarray
    rms_motor_torque: np.ndarray
    peak_speed: np.ndarray
    peak_motor_speed: np.ndarray
    peak_power: np.ndarray
    energy: np.ndarray
    torque_utilisation: np.ndarray
    speed_utilisation: np.ndarray
    description: str = ""
    cartesian: dict = field(default_factory=dict)
    prismatic: tuple = ()  # per reported joint: True for a prismatic one (N, m/s)

    SUMMARY = (
        "peak_torque",
        "rms_torque",
        "peak_motor_torque",
        "rms_motor_torque",
        "peak_speed",
        "peak_motor_speed",
        "peak_power",
        "energy",
        "torque_utilisation",
        "speed_utilisation",
    )

    def to_dict(self, series: bool = False) -> dict:
        """Plain Python data (JSON-ready): the per-joint summary, and with ``series`` the
        time series too. NaN (no limit) becomes ``None``."""

        def plain(a):
            return [None if not np.isfinite(x) else float(x) for x in np.ravel(a)]

        out = {
            "model": self.model_name,
            "trajectory": self.description,
            "joints": list(self.joint_names),
            "samples": int(self.t.shape[0]),
            "duration_s": float(self.t[-1]),
        }
        for key in self.SUMMARY:
            out[key] = plain(getattr(self, key))
        if series:
            out["t"] = plain(self.t)
            out["tau"] = self.tau.tolist()
            out["motor_tau"] = self.motor_tau.tolist()
            out["terms"] = {k: v.tolist() for k, v in self.terms.items()}
        return out

    def _units(self) -> tuple[str, str]:
        """The table's torque and speed units: N m and rad/s (revolute joints), N and
        m/s (prismatic: a Stewart platform's legs), both where mixed."""
        kinds = set(self.prismatic) or {False}
        if kinds == {False}:
            return "N m", "rad/s"
        return ("N", "m/s") if kinds == {True} else ("N m|N", "rad/s|m/s")

    def table(self) -> str:
        """A fixed-width text table of the per-joint summary (units by joint kind)."""
        w = max(18, 2 + max((len(nm) for nm in self.joint_names), default=0))
        head = (
            f"{'joint':<{w}}{'Γmax':>10}{'Γrms':>10}{'Γm max':>10}{'Γm rms':>10}"
            f"{'q̇ max':>10}{'P max':>10}{'Γ/limit':>9}{'q̇/limit':>9}"
        )
        force, speed = self._units()
        units = (
            f"{'':<{w}}{force:>10}{force:>10}{force:>10}{force:>10}{speed:>10}"
            f"{'W':>10}{'':>9}{'':>9}"
        )
        lines = [head, units]
        for j, name in enumerate(self.joint_names):
            util = [
                "      —" if not np.isfinite(u) else f"{u:8.0%}"
                for u in (self.torque_utilisation[j], self.speed_utilisation[j])
            ]
            lines.append(
                f"{name:<{w}}{self.peak_torque[j]:>10.4g}{self.rms_torque[j]:>10.4g}"
                f"{self.peak_motor_torque[j]:>10.4g}{self.rms_motor_torque[j]:>10.4g}"
                f"{self.peak_speed[j]:>10.4g}{self.peak_power[j]:>10.4g}"
                f" {util[0]:>8} {util[1]:>8}"
            )
        return "\n".join(lines)


def torque_report(model, trajectory: Trajectory, *, payload=None) -> TorqueReport:
    """The a-priori torques of ``trajectory`` on ``model`` (see :class:`TorqueReport`).

    Args:
        model: the robot, with its actuators (gear ratios, rotor inertia, friction), a
            closed chain (:class:`robodyn.closed.ClosedChain`: its tree's actuators), or
            an elastic-joint model (:class:`robodyn.dynamics.elastic.ElasticModel`): its
            motor torques come from the elastic inverse model
            (:mod:`robodyn.dynamics.elastic_inverse`; the trajectory must carry its jerk
            and snap), the ``"inertial"`` term holds the rotor's J_m θ̈, ``"friction"``
            acts on the motor speed θ̇, and so do the peak motor speed and the power.
        trajectory: a :class:`robodyn.trajectory.Trajectory` for this model. For a
            closed chain either over all the tree's joints (n columns: full states that
            satisfy the closure and its derivatives) or over the actuated joints only
            (n_a columns, ``model.actuated_names`` order): the passive joints are then
            solved by ``robodyn.closed.assemble(..., continuation=True)`` from
            ``model.q0``, so the whole motion stays on q0's assembly mode.
        payload: ``None``, a mass in kg (a point mass at the ``"tool"`` frame) or a
            :class:`robodyn.payload.Payload` (on a closed chain: added to its tree).

    Raises ``ValueError`` if the trajectory leaves the joint limits or does not fit the
    model (or, for a closed chain, is not consistent, cannot be assembled, or crosses a
    parallel singularity).

    Examples:
        Held still at q = 0 the peak torque is the gravity torque, and the terms add up:

        >>> import numpy as np, robodyn
        >>> from robodyn import models, trajectory
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> report = robodyn.torque_report(arm, trajectory.sinusoid([0.0, 0.0], 1.0, 1.0, 100))
        >>> print(report.peak_torque.round(6))
        [19.62   4.905]
        >>> bool(np.allclose(sum(report.terms.values()), report.tau))
        True
    """
    model = loaded(model, payload)
    if isinstance(model, ElasticModel):
        return _elastic_report(model, trajectory)
    closed = model if is_closed(model) else None
    tree = model if closed is None else closed.tree
    if closed is not None:
        trajectory = _full_trajectory(closed, trajectory)
    check_limits(tree, trajectory)
    q, qd, qdd = trajectory.q, trajectory.qd, trajectory.qdd
    terms = _terms(tree, q, qd, qdd)
    if closed is None:
        tau = inverse_dynamics(model, q, qd, qdd)
        motor = motor_torques(model, tau)
        sel = slice(None)
    else:
        tau = closed_inverse_dynamics(closed, q, qd, qdd)  # checks the closure
        wmap = velocity_map(closed, q)
        terms = {k: np.einsum("kia,ki->ka", wmap, v) for k, v in terms.items()}
        sel = closed.actuated
        motor = tau / tree.gear_ratio[sel]
    return _report(model, tree, trajectory, tau, motor, terms, sel, names=_names(model))


def loaded(model, payload):
    """``model`` carrying ``payload`` (``torque_report``'s argument: None, a mass in kg or
    a Payload); an elastic model carries it on its links, its transmissions kept."""
    if payload is None:
        return model
    if not isinstance(payload, Payload):  # a mass, kg: checked by with_payload
        payload = Payload(_payload_mass(payload))
    if isinstance(model, ElasticModel):
        rigid = _with_payload(model.rigid, payload)
        return elastic_model(rigid, stiffness=model.stiffness, damping=model.damping)
    return _with_payload(model, payload)


def _elastic_report(emodel: ElasticModel, trajectory: Trajectory) -> TorqueReport:
    """The report of an elastic-joint model: the motor torques of its inverse model, the
    terms with the rotor inertia on θ̈ and the friction on θ̇, powers and motor speeds on θ̇."""
    tree = emodel.rigid
    check_limits(tree, trajectory)
    el = trajectory_inverse(emodel, trajectory)
    terms = _terms(tree, trajectory.q, trajectory.qd, trajectory.qdd)
    terms["inertial"] += emodel.motor_inertia * (el.motor_qdd - trajectory.qdd)
    terms["friction"] = tree.viscous * el.motor_qd + coulomb_torque(tree, el.motor_qd)
    motor = motor_torques(tree, el.tau)
    return _report(
        emodel,
        tree,
        trajectory,
        el.tau,
        motor,
        terms,
        slice(None),
        names=tree.joint_names,
        motor_qd=el.motor_qd,
    )


def _with_payload(model, payload):
    """``model`` carrying ``payload`` (a closed chain: on its tree, loops kept)."""
    args = dict(com=payload.com, inertia=payload.inertia, frame=payload.frame)
    if not is_closed(model):
        return with_payload(model, payload.mass, **args)
    tree = with_payload(model.tree, payload.mass, **args)
    return ClosedChain(tree, model.loops, model.actuated_names, q0=model.q0, name=model.name)


def _names(model) -> tuple:
    return model.actuated_names if is_closed(model) else model.joint_names


def _full_trajectory(cc, trajectory: Trajectory) -> Trajectory:
    """A closed chain's trajectory over all its joints (n_a columns: assembled)."""
    cols = trajectory.q.shape[1]
    if cols == cc.n:
        return trajectory
    if cols != cc.n_actuated:
        raise ValueError(
            f"trajectory has {cols} joints but the closed chain {cc.name!r} has {cc.n} "
            f"(full states) or {cc.n_actuated} actuated ones {list(cc.actuated_names)}"
        )
    asm = assemble(cc, trajectory.q, trajectory.qd, trajectory.qdd, continuation=True)
    return Trajectory(
        trajectory.t,
        asm.q,
        asm.qd,
        asm.qdd,
        description=trajectory.description,
        cartesian=dict(trajectory.cartesian),
    )


def _terms(model: Model, q, qd, qdd) -> dict:
    """The split of the open-chain Γ (N, n) into the lectures' terms (``TERMS``)."""
    zero = np.zeros_like(q)
    no_g = np.zeros(3)
    return {
        "inertial": inverse_dynamics(model, q, zero, qdd, gravity=no_g, actuators=False)
        + model.armature * qdd,
        "coriolis": inverse_dynamics(model, q, qd, zero, gravity=no_g, actuators=False),
        "gravity": gravity_torque(model, q),
        "friction": model.viscous * qd + coulomb_torque(model, qd),
        "spring": model.stiffness * (q - model.rest),
    }


def _report(model, tree, trajectory, tau, motor, terms, sel, *, names, motor_qd=None):
    """The report from the torques (N, k) of the k reported joints ``sel`` of ``tree``
    (``trajectory``: full states of ``tree``; ``motor_qd``: the motors' joint-side
    speed where it is not q̇, an elastic model's θ̇)."""
    q, qd_j, qdd = (a[:, sel] for a in (trajectory.q, trajectory.qd, trajectory.qdd))
    shaft = qd_j if motor_qd is None else motor_qd
    power = np.abs(tau * shaft)
    t = trajectory.t
    energy = trapezoid(power, t, axis=0) if t.shape[0] > 1 else np.zeros(tau.shape[1])

    def peak(a):
        return np.abs(a).max(axis=0)

    def rms(a):
        return np.sqrt(np.mean(a * a, axis=0))

    effort, speed = tree.effort_limit[sel], tree.velocity_limit[sel]
    with np.errstate(divide="ignore", invalid="ignore"):
        t_util = np.where(np.isfinite(effort), peak(tau) / effort, np.nan)
        v_util = np.where(np.isfinite(speed), peak(qd_j) / speed, np.nan)
    return TorqueReport(
        model_name=model.name,
        joint_names=names,
        t=t,
        q=q,
        qd=qd_j,
        qdd=qdd,
        tau=tau,
        motor_tau=motor,
        terms=terms,
        peak_torque=peak(tau),
        rms_torque=rms(tau),
        peak_motor_torque=peak(motor),
        rms_motor_torque=rms(motor),
        peak_speed=peak(qd_j),
        peak_motor_speed=peak(shaft * tree.gear_ratio[sel]),
        peak_power=power.max(axis=0),
        energy=energy,
        torque_utilisation=t_util,
        speed_utilisation=v_util,
        description=trajectory.description,
        cartesian=dict(trajectory.cartesian),
        prismatic=tuple(bool(k == PRISMATIC) for k in np.asarray(tree.kind)[sel]),
    )


def _payload_mass(payload) -> float:
    """``payload`` given as a number: its mass (kg, 0 .. 1e6), else ``ValueError``."""
    try:
        return positive_float(payload, "payload", allow_zero=True, maximum=MAX_MASS)
    except ValueError:
        raise ValueError(
            "payload must be None, a mass in kg (0 to 1e6) or a robodyn.payload.Payload, "
            f"got {payload!r:.80}"
        ) from None
