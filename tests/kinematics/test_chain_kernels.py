"""The serial-chain kernels of the single-state fast paths (robodyn.kinematics._chain).

They keep one running pose in registers instead of every body's pose; they must do the
same products in the same order as the general kernels, so the results are compared
bit for bit (signed zeros included: ``view(np.uint64)``), not with ``==``.
"""

from __future__ import annotations

import numpy as np

import robodyn
from random_models import random_model
from robodyn.kinematics import forward, jacobians
from robodyn.kinematics._chain import chain_frame, chain_jacobian, is_chain

# Axes along ±z (the 12-product case), y (UR5), general axes and prismatic joints.
BUILTINS = ("one_dof_arm", "cartesian_3p", "scara", "stanford_arm", "puma560", "panda", "ur5")


def _bits(a):
    return np.ascontiguousarray(a).view(np.uint64)


def _chains(example_urdf, rng):
    models = [robodyn.models.load(name) for name in BUILTINS]
    models.append(robodyn.load_urdf(example_urdf("panda")))  # fingers: a tree past body 6
    models += [random_model(rng, 7, prismatic=p) for p in (0.0, 0.5, 1.0)]
    return models


def _general(model, q, joint, tf, ref=None):
    """The general kernels (all bodies' poses), the path a tree takes."""
    n = model.n
    rl, pl, t, rf, p = (
        np.empty((3, 3)),
        np.empty(3),
        np.empty((n, 4, 4)),
        np.empty((3, 3)),
        np.empty(3),
    )
    if ref is None:
        out = np.empty((4, 4))
        forward._frame_sample(model.packed, q, joint, tf, out, rl, pl, t)
    else:
        out = np.empty((6, n))
        jacobians._jacobian_sample(
            model.packed, q, joint, tf, np.zeros(3), ref, out, rl, pl, t, rf, p
        )
    return out


def test_chain_kernels_equal_the_general_ones_bit_for_bit(example_urdf, rng):
    checked = 0
    for model in _chains(example_urdf, rng):
        # Random states, and zeros (cos 0 = 1, sin 0 = 0: where signed zeros appear).
        states = np.vstack([rng.uniform(-3.0, 3.0, size=(3, model.n)), np.zeros(model.n)])
        for name in model.frame_names:
            joint, tf = model._frame_lookup[name]
            if joint < 0 or not is_chain(model.packed, joint):
                continue
            for q in states:
                out = np.full((4, 4), np.nan)
                chain_frame(model.packed, q, joint, tf, out)
                assert np.array_equal(_bits(out), _bits(_general(model, q, joint, tf))), name
                for ref in (0, 1, 2):
                    jac = np.full((6, model.n), np.nan)
                    chain_jacobian(model.packed, q, joint, tf, ref, jac)
                    expected = _general(model, q, joint, tf, ref)
                    assert np.array_equal(_bits(jac), _bits(expected)), (model.name, name, ref)
                checked += 1
    assert checked > 100  # every built-in's frames on its chain were compared


def test_is_chain_tells_a_chain_prefix_from_a_tree(example_urdf):
    panda = robodyn.load_urdf(example_urdf("panda"))  # parents −1, 0, ..., 5, 6, 6
    assert is_chain(panda.packed, 6) and is_chain(panda.packed, 7)
    assert not is_chain(panda.packed, 8)  # the second finger hangs on body 6, not 7
    b = robodyn.ModelBuilder("fork")
    for name, parent in (("a", None), ("b", 0), ("c", 0)):
        b.add_joint(name, parent=parent, kind="revolute", axis=(0, 0, 1), mass=1.0)
    b.add_frame("tip", parent=2)
    fork = b.build()
    assert is_chain(fork.packed, 1) and not is_chain(fork.packed, 2)
    q = np.array([0.3, -0.2, 0.7])
    # The fast path of a frame off the chain (the general kernel) is still the batch's.
    assert np.array_equal(
        _bits(robodyn.frame_pose(fork, q, "tip")),
        _bits(robodyn.frame_pose(fork, q[None], "tip")[0]),
    )
    assert np.array_equal(
        _bits(robodyn.jacobian(fork, q, "tip")), _bits(robodyn.jacobian(fork, q[None], "tip")[0])
    )
