"""robodyn.compile_dynamics(model) beside the generic kernel and Pinocchio, in one process.

    python benchmarks/compiled.py [--batch 100000] [--repeat 7]

For Panda and UR5 (example-robot-data URDFs, rigid-body: ``actuators=False``, as
Pinocchio's ``rnea``) and the built-in PUMA 560 (friction and motor inertia on; no
Pinocchio model), it prints the median time of one call from Python (validation
included) and the per-sample time of a 10^5 batch for the robot-specific compiled
model (``robodyn.symbolic.compile_dynamics``: the customized Newton-Euler model printed as
straight-line Numba), against the generic kernel (``robodyn.inverse_dynamics``) and
Pinocchio (``pin.rnea``; ``pin.rneaInParallel`` with as many threads as Numba uses,
inputs laid out (nq, N) outside the timing), as ratios anchor / compiled (> 1: the
compiled model is faster). It also prints the compile time (cold: an empty cache
directory) and the generated code's operation count. Timing: ``timeit`` loops of
>= 0.2 s, ``--repeat`` repeats, the median quoted; compilation before timing.
Never part of the test suite.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np

import robodyn
from _common import median_time, robot_data, row
from robodyn.symbolic import compile_dynamics


def states(model, batch):
    rng = np.random.default_rng(0)
    lo = np.where(np.isfinite(model.q_min), model.q_min, -np.pi)
    hi = np.where(np.isfinite(model.q_max), model.q_max, np.pi)
    qs = rng.uniform(lo, hi, size=(batch, model.n))
    vs, accs = rng.normal(size=(2, batch, model.n))
    return qs, vs, accs


def bench(label, model, batch, repeat, threads, actuators, pin_model=None):
    start = time.perf_counter()
    fast = compile_dynamics(model, actuators=actuators)
    built = time.perf_counter() - start
    ops = fast.code.op_count
    print(
        f"{label}: {model.n} joints, batch {batch}, {threads} threads, actuators={actuators}; "
        f"compile {built:.2f} s; generated code {ops['mul']} mul, {ops['add']} add, "
        f"{ops['func']} func"
    )
    qs, vs, accs = states(model, batch)
    q, v, a = qs[0].copy(), vs[0].copy(), accs[0].copy()
    kw = {"actuators": actuators}
    err = np.abs(fast(qs, vs, accs) - robodyn.inverse_dynamics(model, qs, vs, accs, **kw)).max()
    print(f"  max |compiled - inverse_dynamics| over the batch: {err:.2e}")
    one = median_time(lambda: fast(q, v, a), repeat)
    many = median_time(lambda: fast(qs, vs, accs), repeat) / batch
    row(
        "one call, vs the generic kernel",
        one,
        median_time(lambda: robodyn.inverse_dynamics(model, q, v, a, **kw), repeat),
        "inverse_dynamics",
    )
    row(
        "batch, vs the generic kernel",
        many,
        median_time(lambda: robodyn.inverse_dynamics(model, qs, vs, accs, **kw), repeat) / batch,
        "inverse_dynamics",
        "sample",
    )
    if pin_model is None:
        return
    import pinocchio as pin

    pd = pin_model.createData()
    row(
        "one call, vs Pinocchio",
        one,
        median_time(lambda: pin.rnea(pin_model, pd, q, v, a), repeat),
        "pin.rnea",
    )
    pool = pin.ModelPool(pin_model, threads)
    qT, vT, aT = (np.asfortranarray(x.T) for x in (qs, vs, accs))
    out = np.zeros((pin_model.nv, batch), order="F")
    pin.rneaInParallel(threads, pool, qT, vT, aT, out)
    row(
        "batch, vs Pinocchio",
        many,
        median_time(lambda: pin.rneaInParallel(threads, pool, qT, vT, aT, out), repeat) / batch,
        "pin.rneaInParallel",
        "sample",
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--batch", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    import numba

    # A cold cache, so that the compile time printed is the first-use time.
    os.environ.setdefault("ROBODYN_CACHE_DIR", tempfile.mkdtemp(prefix="robodyn-bench-"))
    threads = numba.get_num_threads()
    print(
        f"robodyn {robodyn.__version__}, numba {numba.__version__}; medians of "
        f"{args.repeat} repeats"
    )
    try:
        import pinocchio as pin
    except ImportError:
        pin = None
        print("(Pinocchio not installed: pip install -e '.[bench]')")
    if pin is not None:
        root = robot_data()
        for label, rel in (
            ("Panda", "panda_description/urdf/panda.urdf"),
            ("UR5", "ur_description/urdf/ur5_robot.urdf"),
        ):
            path = root / rel
            bench(
                label,
                robodyn.load_urdf(path),
                args.batch,
                args.repeat,
                threads,
                False,
                pin.buildModelFromUrdf(str(path)),
            )
    bench(
        "PUMA 560 (built-in)",
        robodyn.models.load("puma560"),
        args.batch,
        args.repeat,
        threads,
        True,
    )


if __name__ == "__main__":
    main()
