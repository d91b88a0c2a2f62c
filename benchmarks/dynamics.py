"""Dynamics speed against the anchors, measured in one process on the same random states.

    python benchmarks/dynamics.py [--batch 100000] [--repeat 7]

For each robot (Panda and UR5 from example-robot-data; RTB's DH PUMA 560 and Panda)
and each function robodyn has, it prints the median time of one call from Python (validation
included) and the per-sample time of a 10^5 batch, beside Pinocchio (one call; its
``rneaInParallel`` / ``abaInParallel`` with as many threads as Numba uses, inputs laid
out (nq, N) as Pinocchio wants them, outside the timing), the Robotics Toolbox (its DH
Puma560 and Panda ``rne`` on a trajectory) and MuJoCo (the same URDF, ``mj_inverse``
in a loop), and the ratio anchor / robodyn (> 1: robodyn is faster). Timing: ``timeit`` with
loops of >= 0.2 s, ``--repeat`` repeats, the median quoted; compilation before timing.
Never part of the test suite.
"""

from __future__ import annotations

import argparse
import pathlib

import numpy as np

import robodyn
from _common import median_time, robot_data, row


def bench_urdf(name, urdf, batch, repeat, threads):
    import pinocchio as pin

    model = robodyn.load_urdf(urdf)
    pm = pin.buildModelFromUrdf(str(urdf))
    pd = pm.createData()
    rng = np.random.default_rng(0)
    lo = np.where(np.isfinite(model.q_min), model.q_min, -np.pi)
    hi = np.where(np.isfinite(model.q_max), model.q_max, np.pi)
    qs = rng.uniform(lo, hi, size=(batch, model.n))
    vs, accs = rng.normal(size=(2, batch, model.n))
    q, v, a = qs[0].copy(), vs[0].copy(), accs[0].copy()
    print(f"{name}: {model.n} joints, batch {batch}, {threads} threads")
    rigid = {"actuators": False}
    robodyn.inverse_dynamics(model, qs, vs, accs, **rigid)
    row(
        "inverse_dynamics, one call",
        median_time(lambda: robodyn.inverse_dynamics(model, q, v, a, **rigid), repeat),
        median_time(lambda: pin.rnea(pm, pd, q, v, a), repeat),
        "pin.rnea",
    )
    small = (qs[:3].copy(), vs[:3].copy(), accs[:3].copy())

    def pin_rnea_three():
        for k in range(3):
            pin.rnea(pm, pd, small[0][k], small[1][k], small[2][k])

    row(
        "inverse_dynamics, batch of 3 vs a loop of 3",
        median_time(lambda: robodyn.inverse_dynamics(model, *small, **rigid), repeat),
        median_time(pin_rnea_three, repeat),
        "pin.rnea x3",
    )
    sub = range(min(batch, 2000))

    def pin_rnea_loop():
        for k in sub:
            pin.rnea(pm, pd, qs[k], vs[k], accs[k])

    row(
        "inverse_dynamics, batch vs a Python loop",
        median_time(lambda: robodyn.inverse_dynamics(model, qs, vs, accs, **rigid), repeat)
        / batch,
        median_time(pin_rnea_loop, repeat) / len(sub),
        "pin.rnea loop of 2000",
        "sample",
    )
    pool = pin.ModelPool(pm, threads)
    qT, vT, aT = (np.asfortranarray(x.T) for x in (qs, vs, accs))
    out = np.zeros((pm.nv, batch), order="F")
    pin.rneaInParallel(threads, pool, qT, vT, aT, out)
    row(
        "inverse_dynamics, batch",
        median_time(lambda: robodyn.inverse_dynamics(model, qs, vs, accs, **rigid), repeat)
        / batch,
        median_time(lambda: pin.rneaInParallel(threads, pool, qT, vT, aT, out), repeat) / batch,
        "pin.rneaInParallel",
        "sample",
    )
    if hasattr(robodyn, "forward_dynamics"):
        robodyn.forward_dynamics(model, qs, vs, accs, **rigid)
        row(
            "forward_dynamics, one call",
            median_time(lambda: robodyn.forward_dynamics(model, q, v, a, **rigid), repeat),
            median_time(lambda: pin.aba(pm, pd, q, v, a), repeat),
            "pin.aba",
        )
        pin.abaInParallel(threads, pool, qT, vT, aT, out)
        row(
            "forward_dynamics, batch",
            median_time(lambda: robodyn.forward_dynamics(model, qs, vs, accs, **rigid), repeat)
            / batch,
            median_time(lambda: pin.abaInParallel(threads, pool, qT, vT, aT, out), repeat) / batch,
            "pin.abaInParallel",
            "sample",
        )
    if hasattr(robodyn, "mass_matrix"):
        robodyn.mass_matrix(model, qs[:1000], **rigid)
        row(
            "mass_matrix, one call",
            median_time(lambda: robodyn.mass_matrix(model, q, **rigid), repeat),
            median_time(lambda: pin.crba(pm, pd, q), repeat),
            "pin.crba",
        )
    if hasattr(robodyn, "coriolis_matrix"):
        robodyn.coriolis_matrix(model, qs[:1000], vs[:1000])
        row(
            "coriolis_matrix, one call",
            median_time(lambda: robodyn.coriolis_matrix(model, q, v), repeat),
            median_time(lambda: pin.computeCoriolisMatrix(pm, pd, q, v), repeat),
            "pin.computeCoriolis",
        )
    row(
        "gravity_torque, one call",
        median_time(lambda: robodyn.gravity_torque(model, q), repeat),
        median_time(lambda: pin.computeGeneralizedGravity(pm, pd, q), repeat),
        "pin.computeGravity",
    )
    bench_torque_rates(model, qs, vs, accs, repeat)
    bench_mujoco(urdf, model, qs[:2000], vs[:2000], accs[:2000], repeat)


def bench_torque_rates(model, qs, vs, accs, repeat):
    """τ, τ̇, τ̈ per sample against robodyn's own inverse_dynamics (no anchor has τ̈):
    the ratio < 1 is its cost in RNEAs, inverted."""
    from robodyn.dynamics.time_derivatives import torque_rates

    count = min(len(qs), 10_000)
    motion = (qs[:count], vs[:count], accs[:count], vs[:count], accs[:count])
    torque_rates(model, *motion)
    row(
        "torque_rates (τ, τ̇, τ̈), batch",
        median_time(lambda: torque_rates(model, *motion), repeat) / count,
        median_time(lambda: robodyn.inverse_dynamics(model, *motion[:3], actuators=False), repeat)
        / count,
        "robodyn inverse_dynamics",
        "sample",
    )


def bench_mujoco(urdf, model, qs, vs, accs, repeat):
    try:
        import mujoco
    except ImportError:
        print("  (MuJoCo not installed: pip install -e '.[bench]')")
        return
    import re

    text = pathlib.Path(urdf).read_text()
    # Visual and collision elements name meshes MuJoCo would try to load.
    text = re.sub(r"<(visual|collision)\b.*?</\1>", "", text, flags=re.S)
    try:
        mj = mujoco.MjModel.from_xml_string(text)
    except Exception as exc:  # MuJoCo's own URDF reader refuses some files
        print(f"  (MuJoCo could not load the URDF: {exc})")
        return
    if mj.nv != model.n:
        print(f"  (MuJoCo made {mj.nv} dofs of {model.n} joints: skipped)")
        return
    data = mujoco.MjData(mj)
    mj.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    count = qs.shape[0]

    def loop():
        for s in range(count):
            data.qpos[:] = qs[s]
            data.qvel[:] = vs[s]
            data.qacc[:] = accs[s]
            mujoco.mj_inverse(mj, data)

    robodyn.inverse_dynamics(model, qs, vs, accs, actuators=False)
    row(
        "inverse_dynamics, loop of 2000",
        median_time(
            lambda: [
                robodyn.inverse_dynamics(model, qs[s], vs[s], accs[s], actuators=False)
                for s in range(count)
            ],
            repeat,
        )
        / count,
        median_time(loop, repeat) / count,
        "mujoco mj_inverse loop",
        "sample",
    )


def bench_rtb(batch, repeat):
    try:
        import roboticstoolbox as rtb
    except ImportError:
        print("Robotics Toolbox not installed: skipped")
        return
    bench_rtb_robot(
        "PUMA 560 (DH, friction and motor inertia on)",
        rtb.models.DH.Puma560(),
        robodyn.models.load("puma560"),
        batch,
        repeat,
    )
    bench_rtb_robot(
        "Panda (DH; robodyn's built-in panda beside RTB's DH Panda)",
        rtb.models.DH.Panda(),
        robodyn.models.load("panda"),
        batch,
        repeat,
    )


def bench_rtb_robot(label, r, model, batch, repeat):
    rng = np.random.default_rng(0)
    qs = rng.uniform(-np.pi, np.pi, size=(batch, model.n))
    vs, accs = rng.normal(size=(2, batch, model.n))
    robodyn.inverse_dynamics(model, qs, vs, accs)
    print(f"{label}, batch {batch}")
    row(
        "inverse_dynamics, one call",
        median_time(lambda: robodyn.inverse_dynamics(model, qs[0], vs[0], accs[0]), repeat),
        median_time(lambda: r.rne(qs[0], vs[0], accs[0]), repeat),
        "rtb.rne",
    )
    q, v = qs[0], vs[0]
    for name, ours, theirs in (
        ("mass_matrix", lambda: robodyn.mass_matrix(model, q), lambda: r.inertia(q)),
        (
            "coriolis_matrix",
            lambda: robodyn.coriolis_matrix(model, q, v),
            lambda: r.coriolis(q, v),
        ),
        ("gravity_torque", lambda: robodyn.gravity_torque(model, q), lambda: r.gravload(q)),
    ):
        ours()
        row(f"{name}, one call", median_time(ours, repeat), median_time(theirs, repeat), "rtb")
    sub = slice(0, 2000)
    row(
        "inverse_dynamics, batch",
        median_time(lambda: robodyn.inverse_dynamics(model, qs, vs, accs), repeat) / batch,
        median_time(lambda: r.rne(qs[sub], vs[sub], accs[sub]), repeat) / 2000,
        "rtb.rne trajectory",
        "sample",
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--batch", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    import numba

    threads = numba.get_num_threads()
    print(
        f"robodyn {robodyn.__version__}, numba {numba.__version__}; medians of "
        f"{args.repeat} repeats"
    )
    root = robot_data()
    bench_urdf(
        "Panda", root / "panda_description/urdf/panda.urdf", args.batch, args.repeat, threads
    )
    bench_urdf(
        "UR5", root / "ur_description/urdf/ur5_robot.urdf", args.batch, args.repeat, threads
    )
    bench_rtb(args.batch, args.repeat)


if __name__ == "__main__":
    main()
