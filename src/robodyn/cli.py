"""The ``robodyn`` command: the outer shell over the library (the core never imports it).

    robodyn models                       the built-in robots (also: robodyn list)
    robodyn info puma560                 joints, parameters, frames and the tool pose
    robodyn report puma560 --trajectory ellipse --accel 15g --payload 1kg --out report
                                         the a-priori torques of a motion, per motor

ROBOT is a built-in name, a URDF file or a DH table (.json). Errors are one line on
stderr and a non-zero exit status; a report writes nothing unless it succeeds.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import pathlib
import re
import shutil
import sys
import tempfile

import numpy as np

from . import models
from .io.dh import load_dh
from .io.urdf import load_urdf
from .kinematics import frame_pose
from .model import Model, ModelError

G0 = 9.80665  # standard gravity, m/s² (for accelerations given in g)


def _load(spec: str) -> Model:
    path = pathlib.Path(spec)
    if spec.endswith((".urdf", ".json")) or path.is_file():
        if not path.is_file():
            raise ModelError(f"{spec}: no such file")
        return load_dh(path) if spec.endswith(".json") else load_urdf(path)
    return models.load(spec)


def _numbers(text: str | None, count: int | None, what: str) -> np.ndarray | None:
    if text is None:
        return None
    try:
        values = np.array([float(v) for v in text.replace(",", " ").split()])
    except ValueError:
        raise ValueError(f"{what} must be numbers separated by commas, got {text!r}") from None
    if count is not None and values.shape != (count,):
        raise ValueError(f"{what} needs {count} values, got {values.size}")
    if not np.isfinite(values).all():
        raise ValueError(f"{what} must be finite numbers, got {text!r}")
    return values


def _parse_q(text: str | None, model: Model) -> np.ndarray:
    if text is None:
        return np.zeros(model.n)
    return _numbers(text, model.n, "--q")


_QUANTITY = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*([a-zA-Z/²0-9^]*)\s*$")


def parse_quantity(text: str, units: dict, what: str) -> float:
    """``"15g"`` -> 147.1 with ``units = {"g": 9.80665, ...}``; a clear error otherwise."""
    m = _QUANTITY.match(text)
    if not m or m.group(2) not in units:
        raise ValueError(
            f"{what} must be a number with a unit ({', '.join(u or '(none)' for u in units)}), "
            f"got {text!r}"
        )
    return float(m.group(1)) * units[m.group(2)]


ACCEL_UNITS = {"g": G0, "m/s2": 1.0, "m/s^2": 1.0, "m/s²": 1.0, "": 1.0}
MASS_UNITS = {"kg": 1.0, "g": 1e-3, "": 1.0}
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "": 1.0}


def _num(x: float, width: int = 9) -> str:
    if np.isinf(x):
        return f"{'inf' if x > 0 else '-inf':>{width}}"
    return f"{x:>{width}.4g}"


def format_info(model: Model, q: np.ndarray) -> str:
    """The text ``robodyn info`` prints: description, parameters and a pose at ``q``."""
    kinds = ("revolute", "prismatic")
    lines = [f"{model.name}: {model.n} joints, {len(model.frame_names)} frames"]
    if model.source:
        lines.append(f"source: {model.source}")
    lines.append(f"gravity: {np.array2string(model.gravity, precision=4)} m/s^2 (base frame)")
    lines.append("")
    lines.append("joints  (limits in rad or m; friction on the joint side, N m or N)")
    lines.append(
        f"  {'#':>2} {'name':<16} {'kind':<9} {'parent':<14} {'q_min':>9} {'q_max':>9}"
        f" {'gear':>9} {'I_rotor':>9} {'F_v':>9} {'F_s+':>9} {'F_s-':>9}"
    )
    for i in range(model.n):
        p = model.parent[i]
        parent = "base" if p < 0 else model.joint_names[p]
        lines.append(
            f"  {i:>2} {model.joint_names[i]:<16} {kinds[model.kind[i]]:<9} {parent:<14}"
            f"{_num(model.q_min[i], 10)}{_num(model.q_max[i], 10)}"
            f"{_num(model.gear_ratio[i], 10)}{_num(model.rotor_inertia[i], 10)}"
            f"{_num(model.viscous[i], 10)}{_num(model.coulomb_pos[i], 10)}"
            f"{_num(model.coulomb_neg[i], 10)}"
        )
    lines.append("")
    lines.append(
        "bodies  (mass kg; CoM m in the joint frame; principal moments kg m^2 at the CoM)"
    )
    for i in range(model.n):
        lam = np.linalg.eigvalsh(model.inertia[i])
        lines.append(
            f"  {i:>2} {model.joint_names[i]:<16} m = {model.mass[i]:<9.4g} "
            f"com = {np.array2string(model.com[i], precision=4, suppress_small=True):<28} "
            f"I = {np.array2string(lam, precision=4)}"
        )
    lines.append(f"  total mass {model.mass.sum():.4g} kg")
    lines.append("")
    lines.append(f"frames: {', '.join(model.frame_names)}")
    lines.append("")
    lines.append(f"pose at q = {np.array2string(q, precision=4, separator=', ')}:")
    shown = [f for f in ("tool",) if f in model.frame_names] or list(model.frame_names[-1:])
    for f in shown:
        t = frame_pose(model, q, f)
        pos = np.array2string(t[:3, 3], precision=5, suppress_small=True)
        lines.append(f"  {f}: position {pos} m")
        for row in t[:3, :3]:
            lines.append(f"      {np.array2string(row, precision=5, suppress_small=True)}")
    return "\n".join(lines)


class _Progress:
    """A one-line progress bar on stderr, shown only on a terminal."""

    def __init__(self, label: str):
        self.label = label
        self.tty = sys.stderr.isatty()
        self.last = -1

    def __call__(self, done: int, total: int) -> None:
        if not self.tty:
            return
        pct = int(100 * done / max(total, 1))
        if pct != self.last:
            self.last = pct
            bar = "#" * (pct // 4)
            end = "\n" if done >= total else ""
            print(f"\r{self.label} [{bar:<25}] {pct:3d}%", end=end, file=sys.stderr, flush=True)


def _trajectory(model: Model, args):
    from .motion import cartesian
    from .motion import trajectory as tj

    kind = args.trajectory
    if kind in ("ellipse", "circle"):
        timing = {}
        if args.accel is not None and args.period is not None:
            raise ValueError("give --accel or --period, not both")
        if args.period is not None:
            timing["period"] = parse_quantity(args.period, TIME_UNITS, "--period")
        else:
            timing["peak_acceleration"] = parse_quantity(
                args.accel or "1g", ACCEL_UNITS, "--accel"
            )
        axes = _numbers(args.axes, 2 if kind == "ellipse" else 1, "--axes")
        if axes is not None and kind == "circle":
            axes = np.array([axes[0], axes[0]])
        plane = args.plane
        return cartesian.ellipse(
            model,
            _numbers(args.center, 3, "--center"),
            axes,
            plane,
            frame=args.frame,
            cycles=args.cycles,
            rate=args.rate,
            progress=_Progress("inverse kinematics"),
            **timing,
        )
    if kind == "sinusoid":
        amp = _numbers(args.amplitude, None, "--amplitude")
        freq = 1.0 if args.frequency is None else float(args.frequency)
        dur = parse_quantity(args.duration, TIME_UNITS, "--duration") if args.duration else 2.0
        return tj.sinusoid(0.5 if amp is None else amp, freq, dur, args.rate)
    raise ValueError(f"unknown trajectory {kind!r}")


def _write_report(report, model, traj, out: pathlib.Path) -> list[str]:
    """Write every file into a fresh temporary folder, then move them into ``out``."""
    from .report import plots as plot

    out.mkdir(parents=True, exist_ok=True)
    written = []
    with tempfile.TemporaryDirectory(dir=out, prefix=".robodyn-") as tmp:
        tmpdir = pathlib.Path(tmp)
        (tmpdir / "report.json").write_text(json.dumps(report.to_dict(), indent=2) + "\n")
        buf = io.StringIO()
        w = csv.writer(buf)
        names = report.joint_names
        w.writerow(
            [
                "time_s",
                *[f"q_{n}" for n in names],
                *[f"tau_{n}" for n in names],
                *[f"motor_tau_{n}" for n in names],
            ]
        )
        for k in range(report.t.shape[0]):
            w.writerow(
                [
                    f"{report.t[k]:.6g}",
                    *(f"{x:.9g}" for x in report.q[k]),
                    *(f"{x:.9g}" for x in report.tau[k]),
                    *(f"{x:.9g}" for x in report.motor_tau[k]),
                ]
            )
        (tmpdir / "report.csv").write_text(buf.getvalue())
        plot.plot_motor_torques(report, tmpdir / "motor_torques.png")
        plot.plot_terms(report, tmpdir / "torque_terms.png")
        frame = traj.cartesian.get("frame", "tool" if "tool" in model.frame_names else None)
        if frame is not None:
            traced = frame_pose(model, traj.q, frame)[:, :3, 3]
            plot.plot_path(
                traced,
                tmpdir / "path.png",
                f"{model.name}: {frame} path",
                traj.cartesian.get("position"),
            )
        for f in sorted(tmpdir.iterdir()):
            shutil.move(str(f), out / f.name)
            written.append(f.name)
    return written


def _default_frame(model: Model) -> str:
    """``"tool"`` when the model has one, else the last frame on the last joint's body
    (a URDF's tip link, e.g. ``tool0``)."""
    if "tool" in model.frame_names:
        return "tool"
    on_tip = [
        f for f, p in zip(model.frame_names, model.frame_parent, strict=True) if p == model.n - 1
    ]
    if not on_tip:
        raise ValueError(f"model {model.name!r} has no frame on a moving body; give --frame")
    return on_tip[-1]


def _report(args) -> int:
    from .payload import Payload
    from .report import torque_report

    model = _load(args.robot)
    if args.frame is None:
        args.frame = _default_frame(model)
    traj = _trajectory(model, args)
    payload = None
    if args.payload is not None:
        mass = parse_quantity(args.payload, MASS_UNITS, "--payload")
        payload = Payload(mass, frame=args.frame)
    report = torque_report(model, traj, payload=payload)
    print(
        f"{report.model_name}: {report.description}; {traj.t.shape[0]} samples over "
        f"{traj.duration:.3g} s"
    )
    print(report.table())
    if args.out is not None:
        files = _write_report(report, model, traj, pathlib.Path(args.out))
        print(f"wrote {', '.join(files)} to {args.out}")
    return 0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="robodyn", description="Robot manipulator models: kinematics, dynamics, torques."
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    sub.add_parser("models", help="list the built-in robots")
    sub.add_parser("list", help="list the built-in robots (same as models)")
    info = sub.add_parser("info", help="describe a robot: joints, parameters, frames, a pose")
    info.add_argument("robot", help="a built-in robot name, a URDF file or a DH .json file")
    info.add_argument("--q", help="joint values, comma-separated (rad, m); default zeros")
    rep = sub.add_parser(
        "report",
        help="a-priori torques of a trajectory, per joint and per motor",
        description="Compute the torques a motion needs (peak, RMS, power per motor), print "
        "a table and, with --out, write report.json, report.csv and PNG plots.",
    )
    rep.add_argument("robot", help="a built-in robot name, a URDF file or a DH .json file")
    rep.add_argument(
        "--trajectory",
        choices=("ellipse", "circle", "sinusoid"),
        default="ellipse",
        help="the motion (default: ellipse)",
    )
    rep.add_argument(
        "--accel",
        help="peak Cartesian acceleration of an ellipse/circle, e.g. 15g or 147m/s2 (default 1g)",
    )
    rep.add_argument("--period", help="period of an ellipse/circle instead of --accel, e.g. 2s")
    rep.add_argument(
        "--center",
        help="centre X,Y,Z in m (default: the tool at a well-conditioned start configuration)",
    )
    rep.add_argument("--axes", help="semi-axes A,B in m (a circle: its radius)")
    rep.add_argument(
        "--plane", default="xy", choices=("xy", "yz", "xz"), help="plane of the path (default xy)"
    )
    rep.add_argument("--cycles", type=int, default=1, help="revolutions (default 1)")
    rep.add_argument("--amplitude", help="sinusoid amplitude per joint, rad (default 0.5)")
    rep.add_argument("--frequency", help="sinusoid frequency, Hz (default 1)")
    rep.add_argument("--duration", help="sinusoid duration, e.g. 2s (default 2s)")
    rep.add_argument("--payload", help="a load at the frame, e.g. 1kg or 500g")
    rep.add_argument(
        "--frame",
        help="the frame that moves and carries the payload "
        "(default: 'tool', or a URDF's last link)",
    )
    rep.add_argument("--rate", type=float, default=1000.0, help="samples per second")
    rep.add_argument("--out", help="folder for report.json, report.csv and plots")
    return parser


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command in ("list", "models"):
            for name in models.names():
                print(name)
            return 0
        if args.command == "info":
            model = _load(args.robot)
            print(format_info(model, _parse_q(args.q, model)))
            return 0
        return _report(args)
    except (ModelError, ValueError, OSError) as exc:
        print(f"robodyn: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
