"""The ``robodyn`` command: the outer shell over the library (the core never imports it).

    robodyn models                       the built-in robots
    robodyn info puma560                 joints, parameters, frames and the tool pose
    robodyn report puma560 --trajectory ellipse --accel 15g --payload 1kg --out report
                                         the a-priori torques of a motion, per motor
                                         (--html: report.html too; --quiet: no bars)
    robodyn size puma560 --accel 0.5g --out sizing
                                         a motor and gearbox per joint from a catalog
    robodyn map puma560 --accel 15g --payload 1kg --out map
                                         where in the workspace the motion can be done

ROBOT is a built-in name, a URDF file, an MJCF file (.xml, read by MuJoCo's compiler) or a
DH table (.json). A closed chain (a parallel robot: the built-in ``fourbar``, ``delta``,
``five_bar``, ``stewart``) is described on its spanning tree with its loops, and
reported on its actuated joints (its motors). Its default motion is the ellipse when
its frame can follow one (two or more translational degrees of freedom at q0: a
Delta, a five-bar, a Stewart platform), through the closed chain's inverse kinematics
from q0 in its working plane (the plane ⟂ gravity, or a planar mechanism's own plane;
``robodyn.cartesian.working_plane``), else (a one-DOF four-bar) a sinusoid of its
actuated joints about q0; either way the passive joints are assembled along it.
``report.csv`` carries the time, q, the joint and motor torques of every reported
joint and the frame's position in base coordinates (``tool_x``, ``tool_y``,
``tool_z``, m). Every error — a bad
option, an unknown robot, an unreadable or invalid file, a motion whose torques
overflow, an unexpected error of the library — is one line on stderr and exit status
2 (``--debug`` shows the traceback instead); Ctrl-C is one line and exit status 130.
A report with ``--out`` writes every file or none: the files are written into a hidden
staging folder and moved into place at the end, undone if one move fails
(:mod:`robodyn._cli_output`).

The pieces: :mod:`robodyn._cli_args` (robots by name or file, quantities with units),
:mod:`robodyn._cli_motion` (the motion options ``report`` and ``size`` share), and one
module per further command (``_cli_size``, ``_cli_map``; see ``_COMMAND_MODULES``).
"""

from __future__ import annotations

import argparse
import importlib
import pathlib
import sys
import warnings

import numpy as np

from . import models
from ._cli_args import _load, _numbers
from ._cli_motion import (
    _motion_options,
    add_motion_options,
    motion_of,
)
from .model import Model, ModelError

# The rest of the library (Numba kernels, the closed-chain package, Matplotlib) is
# imported inside the commands that use it, so `robodyn --help` and `robodyn models`
# start in a fraction of a second.

REPORT_FILES = ("report.json", "report.csv", "motor_torques.png", "torque_terms.png")


class _UsageError(Exception):
    """A command line argparse refuses (printed as one line, exit status 2)."""


class _Parser(argparse.ArgumentParser):
    """argparse with its errors raised (one line) instead of printed with the usage."""

    def error(self, message):
        raise _UsageError(f"{self.prog}: {message} (see {self.prog} --help)")


def _parse_q(text: str | None, model: Model) -> np.ndarray:
    """``--q``: n values (default zeros; a closed chain's: its q0, on the closure)."""
    from .closed import closure_residual
    from .closed.chain import is_closed

    if not is_closed(model):
        return np.zeros(model.n) if text is None else _numbers(text, model.n, "--q")
    if text is None:
        return np.array(model.q0)
    q = _numbers(text, model.n, "--q")
    residual = np.abs(closure_residual(model, q)).max()
    if residual > 1e-6:
        raise ValueError(
            f"--q is not a state of the closed chain {model.name!r}: its loops are open by "
            f"{residual:.3g} m (give all {model.n} joints {list(model.joint_names)} on the "
            "closure, e.g. from robodyn.closed.assemble; default: the model's q0)"
        )
    return q


def format_info(model: Model, q: np.ndarray) -> str:
    """The text ``robodyn info`` prints: :func:`robodyn.describe` at ``q``."""
    from .summary import describe

    return describe(model, q)


def _check_finite(report, args) -> None:
    """Refuse a report with inf or NaN torques (an overflow), naming the motion options.

    NaN in a summary is allowed (it means "no limit" in the utilisations); inf is not.
    """
    series = [report.t, report.q, report.qd, report.qdd, report.tau, report.motor_tau]
    series += list(report.terms.values())
    summary = [np.asarray(getattr(report, key), dtype=float) for key in report.SUMMARY]
    if all(np.isfinite(a).all() for a in series) and not any(np.isinf(a).any() for a in summary):
        return
    raise ValueError(
        f"the torques overflow (inf or NaN) for this motion ({_motion_options(args)}); "
        "choose a smaller or slower motion"
    )


def _report(args) -> int:
    from ._cli_output import commit, staged, write_report_files
    from .report import torque_report
    from .report.plots import path_frame

    if args.html and args.out is None:
        raise ValueError("--html writes report.html into the --out folder: give --out too")

    def files(model, traj):
        extra = (("path.png",) if path_frame(model, traj) else ()) + (
            ("report.html",) if args.html else ()
        )
        return REPORT_FILES + extra

    model, traj, payload = motion_of(args, out_files=files)
    out = None if args.out is None else pathlib.Path(args.out)
    try:
        with np.errstate(all="ignore"):  # an overflow is refused by _check_finite, by name
            report = torque_report(model, traj, payload=payload)
    except ModelError:
        raise
    except ValueError as exc:  # e.g. a limit or an overflow: say which motion
        raise ValueError(f"{exc} (the motion: {_motion_options(args)})") from None
    _check_finite(report, args)
    if out is not None:
        with staged(out) as folder:
            files = write_report_files(
                report, model, traj, folder, frame=args.frame, html=args.html, payload=payload
            )
            commit(folder, out, files)
    print(
        f"{report.model_name}: {report.description}; {traj.t.shape[0]} samples over "
        f"{traj.duration:.3g} s"
    )
    print(report.table())
    if out is not None:
        print(f"wrote {', '.join(files)} to {args.out}")
    return 0


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="robodyn", description="Robot manipulator models: kinematics, dynamics, torques."
    )
    parser.add_argument(
        "--debug", action="store_true", help="show the traceback of an error (before COMMAND)"
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    sub.add_parser("models", help="list the built-in robots")
    info = sub.add_parser("info", help="describe a robot: joints, parameters, frames, a pose")
    info.add_argument(
        "robot",
        help="a built-in robot name, a URDF file, an MJCF .xml file or a DH .json file",
    )
    info.add_argument("--q", help="joint values, comma-separated (rad, m); default zeros")
    rep = sub.add_parser(
        "report",
        help="a-priori torques of a trajectory, per joint and per motor",
        description="Compute the torques a motion needs (peak, RMS, power per motor), print "
        "a table and, with --out, write report.json, report.csv and PNG plots, with --html "
        "report.html too (all or none).",
    )
    rep.add_argument(
        "robot",
        help="a built-in robot name, a URDF file, an MJCF .xml file or a DH .json file",
    )
    add_motion_options(rep)
    rep.add_argument("--out", help="folder for report.json, report.csv and plots")
    rep.add_argument(
        "--html",
        action="store_true",
        help="also write report.html into --out: one self-contained page (robot, "
        "trajectory, torque table, plots) that opens offline",
    )
    for name in _COMMAND_MODULES:  # argparse only at import; their work loads on use
        importlib.import_module(f".{name}", __package__).add_parser(sub)
    return parser


def _command(args) -> int:
    if args.command == "models":
        for name in models.names():
            print(name)
        return 0
    if args.command == "info":
        model = _load(args.robot)
        print(format_info(model, _parse_q(args.q, model)))
        return 0
    if args.command == "report":
        return _report(args)
    return args.run(args)  # a command of _COMMAND_MODULES: its add_parser set run=


def _one_line(exc: BaseException) -> str:
    """The error line: the message with its line breaks folded; the type if unexpected."""
    text = " ".join(str(exc).split()) or type(exc).__name__
    if isinstance(exc, (ValueError, OSError, _UsageError)):  # ModelError is a ValueError
        return f"robodyn: error: {text}"
    return f"robodyn: error: unexpected {type(exc).__name__}: {text} (--debug shows where)"


def _warning_line(message, category, *_args, **_kwargs) -> None:
    """A warning (e.g. an inertia a loader repaired) as one line on stderr, no source."""
    text = " ".join(str(message).split())
    print(f"robodyn: warning: {category.__name__}: {text}", file=sys.stderr)


def main(argv=None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``); return the exit status:
    0 on success, 2 on any error (one line on stderr), 130 on Ctrl-C. Warnings are one
    line each too (``robodyn: warning: ...``)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv[: next((i for i, a in enumerate(argv) if a in _COMMANDS), None)]
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _warning_line
            return _command(_parser().parse_args(argv))
    except KeyboardInterrupt:
        print("robodyn: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        if debug:
            raise
        print(_one_line(exc), file=sys.stderr)
        return 2


# Commands that live in their own module (``robodyn/<module>.py``): each has
# ``add_parser(subparsers)``, which adds its parser with ``set_defaults(run=...)``, the
# function ``run(args) -> exit status``. The names their add_parser adds go in _COMMANDS.
_COMMAND_MODULES: tuple = ("_cli_map", "_cli_size")
_COMMANDS = ("models", "info", "report", "map", "size")


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
