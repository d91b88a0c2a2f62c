"""Simulation speed: 10 s of the Panda at 1 kHz fixed step, robodyn beside MuJoCo.

    python benchmarks/simulation.py [--repeat 5] [--seconds 10]

One core (Numba limited to one thread; MuJoCo steps on one). For robodyn: the wall time
of ``robodyn.simulate.simulate`` (RK4 and semi-implicit Euler, ``dt = 1e-3``, zero
torque, and RK4 with a PD controller sampled at 1 kHz), the median of ``--repeat`` runs
after a warm-up, and the per-step overhead beyond the direct-model calls it makes.
For MuJoCo: the same URDF (example-robot-data's Panda, visual and collision elements
stripped), ``timestep = 1e-3``, contacts and all constraints disabled, the same initial
state, ``mj_step`` in a Python loop for the same number of steps with its Euler
(semi-implicit) and RK4 integrators, in the same process. It prints both and the ratio
MuJoCo / robodyn (> 1: robodyn is faster), and for the frictionless model the energy
drift of each integrator over the run (MuJoCo's ``mjENBL_ENERGY``). Never part of the
test suite.
"""

from __future__ import annotations

import argparse
import pathlib
import re
import statistics
import tempfile
import time

import numba
import numpy as np

import robodyn
from _common import robot_data
from robodyn.simulation.integration import simulate
from robodyn.simulation.simplification import simplified

Q0 = np.array([0.3, -0.5, 0.2, -1.8, 0.1, 1.5, 0.4])


def median_wall(fn, repeat: int) -> float:
    fn()  # warm-up: compilation, caches
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def q0_for(model) -> np.ndarray:
    q0 = np.zeros(model.n)
    q0[:7] = Q0
    return q0


def bench_robodyn(model, seconds, repeat):
    q0 = q0_for(model)
    rows = {}
    for method in ("rk4", "semi_implicit_euler"):
        rows[method] = median_wall(
            lambda m=method: simulate(model, None, seconds, q0, method=m, dt=1e-3), repeat
        )
    pd = robodyn.control.PD(50.0, 5.0, q0)
    rows["rk4 + PD (1 kHz hold)"] = median_wall(
        lambda: simulate(model, pd, seconds, q0, method="rk4", dt=1e-3), repeat
    )
    # The direct model alone: one call per evaluation.
    v, tau = np.zeros(model.n), np.zeros(model.n)
    count = 20000
    robodyn.forward_dynamics(model, q0, v, tau)
    t0 = time.perf_counter()
    for _ in range(count):
        robodyn.forward_dynamics(model, q0, v, tau)
    per_call = (time.perf_counter() - t0) / count
    return rows, per_call


def load_mujoco(urdf):
    try:
        import mujoco
    except ImportError:
        print("  (MuJoCo not installed: pip install -e '.[bench]')")
        return None
    text = pathlib.Path(urdf).read_text()
    text = re.sub(r"<(visual|collision)\b.*?</\1>", "", text, flags=re.S)
    try:
        mj = mujoco.MjModel.from_xml_string(text)
    except Exception as exc:  # MuJoCo's URDF reader refuses some files
        print(f"  (MuJoCo could not load the URDF: {exc})")
        return None
    mj.opt.timestep = 1e-3
    mj.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    mj.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    # Report MuJoCo's warnings (a diverging Euler run) here, not in MUJOCO_LOG.TXT.
    mujoco.set_mju_user_warning(lambda msg: print(f"  (MuJoCo warning: {msg.strip()})"))
    return mj


def mujoco_run(mj, q0, steps, integrator, energy=False):
    import mujoco

    mj.opt.integrator = integrator
    if energy:
        mj.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    else:
        mj.opt.enableflags &= ~int(mujoco.mjtEnableBit.mjENBL_ENERGY)
    data = mujoco.MjData(mj)
    data.qpos[:] = q0
    data.qvel[:] = 0.0
    mujoco.mj_forward(mj, data)
    e = np.empty((steps + 1, 2)) if energy else None
    if energy:
        e[0] = data.energy
    for k in range(steps):
        mujoco.mj_step(mj, data)
        if energy:  # data.energy belongs to the step's start: recompute it at its end
            mujoco.mj_forward(mj, data)
            e[k + 1] = data.energy
    return e


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--seconds", type=float, default=10.0)
    args = parser.parse_args()
    numba.set_num_threads(1)
    steps = round(args.seconds / 1e-3)
    urdf = robot_data() / "panda_description/urdf/panda.urdf"
    print(f"{args.seconds:g} s at 1 kHz ({steps} steps), one thread, median of {args.repeat}")

    builtin = robodyn.models.load("panda")
    rows, per_call = bench_robodyn(builtin, args.seconds, args.repeat)
    print(f"robodyn built-in Panda ({builtin.n} joints), forward_dynamics {per_call * 1e6:.2f} µs")
    for name, wall in rows.items():
        print(f"  {name:<28} {wall:8.3f} s")

    model = robodyn.load_urdf(urdf)
    rows, per_call = bench_robodyn(model, args.seconds, args.repeat)
    print(
        f"robodyn URDF Panda ({model.n} joints, fingers included), forward_dynamics "
        f"{per_call * 1e6:.2f} µs"
    )
    calls = {"rk4": 4, "semi_implicit_euler": 1, "rk4 + PD (1 kHz hold)": 4}
    for name, wall in rows.items():
        over = (wall - calls[name] * steps * per_call) / steps
        print(f"  {name:<28} {wall:8.3f} s   ({over * 1e6:5.1f} µs/step beyond the ABA calls)")

    mj = load_mujoco(urdf)
    if mj is None:
        return
    if mj.nv != model.n:
        print(f"  (MuJoCo made {mj.nv} dofs of {model.n} joints: skipped)")
        return
    import mujoco

    q0 = q0_for(model)
    data = mujoco.MjData(mj)
    data.qpos[:] = q0
    mujoco.mj_forward(mj, data)
    qdd = robodyn.forward_dynamics(model, q0, np.zeros(model.n), np.zeros(model.n))
    print(
        f"MuJoCo {mujoco.__version__} (same URDF; max |q̈_mujoco − q̈_robodyn| at q0 = "
        f"{np.abs(data.qacc - qdd).max():.2e} rad/s²)"
    )
    pairs = (
        ("semi_implicit_euler", "Euler", mujoco.mjtIntegrator.mjINT_EULER),
        ("rk4", "RK4", mujoco.mjtIntegrator.mjINT_RK4),
    )
    for ours, label, integrator in pairs:
        wall = median_wall(lambda i=integrator: mujoco_run(mj, q0, steps, i), args.repeat)
        print(
            f"  mj_step {label:<20} {wall:8.3f} s   robodyn {ours} {rows[ours]:.3f} s   "
            f"ratio {wall / rows[ours]:5.2f}"
        )

    # Energy drift of free motion over the run, both libraries: the same URDF with the
    # fingers welded (free, massless-ish sliders make B near singular in both) and no
    # joint damping.
    text = re.sub(r"<(visual|collision)\b.*?</\1>", "", urdf.read_text(), flags=re.S)
    text = re.sub(r'(<joint\s+name="panda_finger_joint\d"\s+type=)"prismatic"', r'\1"fixed"', text)
    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / "panda_arm.urdf"
        path.write_text(text)
        arm = simplified(robodyn.load_urdf(path), drop_friction=True)
    mj_arm = mujoco.MjModel.from_xml_string(text)
    mj_arm.opt.timestep = 1e-3
    mj_arm.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    mj_arm.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    mj_arm.dof_damping[:] = 0.0
    print(
        f"energy drift of free motion ({arm.n} joints, fingers welded, no damping), "
        "max |E − E0| / max T:"
    )
    for ours, label, integrator in pairs:
        e = mujoco_run(mj_arm, Q0, steps, integrator, energy=True)
        total = e.sum(axis=1)
        bad = ~np.isfinite(total) | (np.abs(total) > 1e6)
        if bad.any():
            mj_text = f"diverged near t = {np.argmax(bad) * 1e-3:.3f} s"
        else:
            mj_text = f"{np.abs(total - total[0]).max() / e[:, 1].max():9.3e}"
        try:
            res = simulate(arm, None, args.seconds, Q0, method=ours, dt=1e-3)
            text = f"{res.relative_energy_drift:9.3e}"
        except RuntimeError as exc:
            text = str(exc)
        print(f"  {label:<6} MuJoCo {mj_text}   robodyn {ours} {text}")
    short = 2000
    e = mujoco_run(mj_arm, Q0, short, mujoco.mjtIntegrator.mjINT_EULER, energy=True)
    total = e.sum(axis=1)
    res = simulate(arm, None, short * 1e-3, Q0, method="semi_implicit_euler", dt=1e-3)
    print(
        f"  Euler over the first {short * 1e-3:g} s: MuJoCo "
        f"{np.abs(total - total[0]).max() / e[:, 1].max():9.3e}   robodyn "
        f"{res.relative_energy_drift:9.3e}"
    )
    res = simulate(arm, None, args.seconds, Q0, method="DOP853", rtol=1e-10, atol=1e-10)
    print(f"         robodyn DOP853 (rtol = atol = 1e-10) {res.relative_energy_drift:9.3e}")


if __name__ == "__main__":
    main()
