"""Pinocchio as the oracle on an example-robot-data URDF: the same file loaded by
``robodyn.load_urdf`` and ``pinocchio.buildModelFromUrdf``, and Pinocchio 4.1's
algorithms evaluated sample by sample, returned in robodyn's joint order.

Pinocchio is imported by the caller (``pytest.importorskip``) and passed in, so this
module imports without it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import robodyn


@dataclass(frozen=True)
class PinPair:
    """One URDF as a robodyn ``model`` and a Pinocchio ``pin_model``.

    ``joint_ids[i]`` is the Pinocchio joint id of robodyn joint ``i`` and ``cols[i]``
    its velocity index (Pinocchio may order the joints differently).
    """

    pin: object
    model: robodyn.Model
    pin_model: object
    joint_ids: tuple
    cols: np.ndarray

    def pin_q(self, q: np.ndarray) -> np.ndarray:
        """(N, n) robodyn joint values -> (N, nq) Pinocchio configurations (a continuous
        joint becomes (cos θ, sin θ))."""
        out = np.zeros((q.shape[0], self.pin_model.nq))
        for i, j in enumerate(self.joint_ids):
            a, nq = self.pin_model.joints[j].idx_q, self.pin_model.joints[j].nq
            if nq == 1:
                out[:, a] = q[:, i]
            else:
                out[:, a], out[:, a + 1] = np.cos(q[:, i]), np.sin(q[:, i])
        return out

    def to_pin(self, x: np.ndarray) -> np.ndarray:
        """(N, n) velocity-like array in robodyn order -> Pinocchio's column order."""
        out = np.empty_like(x)
        out[:, self.cols] = x
        return out

    def per_sample(self, fn, q, *rest, pin_model=None) -> np.ndarray:
        """``fn(pin_model, data, q_s, *rest_s)`` for every sample, in robodyn order:
        a (N, n) result for a vector function, (N, n, n) for a matrix one."""
        pm = self.pin_model if pin_model is None else pin_model
        data = pm.createData()
        qs = self.pin_q(q)
        rest = [self.to_pin(x) for x in rest]
        out = []
        for s in range(q.shape[0]):
            r = np.array(fn(pm, data, qs[s], *(x[s] for x in rest)))
            if r.ndim == 1:
                out.append(r[self.cols])
            else:
                out.append(r[np.ix_(self.cols, self.cols)])
        return np.array(out)

    def mass_matrix(self, q, pin_model=None) -> np.ndarray:
        """B(q) (N, n, n) from ``pin.crba`` (upper triangle mirrored)."""

        def crba(pm, data, qs):
            m = self.pin.crba(pm, data, qs)
            return np.triu(m) + np.triu(m, 1).T

        return self.per_sample(crba, q, pin_model=pin_model)


def load_pair(pin, path) -> PinPair:
    """The URDF at ``path`` loaded by both libraries (one DOF per moving joint)."""
    model = robodyn.load_urdf(str(path))
    pm = pin.buildModelFromUrdf(str(path))
    assert pm.nv == model.n, "every moving joint must have one DOF"
    joint_ids = tuple(pm.getJointId(nm) for nm in model.joint_names)
    cols = np.array([pm.joints[j].idx_v for j in joint_ids])
    return PinPair(pin, model, pm, joint_ids, cols)


def close(actual, expected, rtol=1e-10, scale=1e-10):
    """assert_allclose with ``rtol`` and an atol of ``scale`` times max(1, max |expected|)."""
    atol = scale * max(1.0, float(np.abs(expected).max(initial=0.0)))
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=atol)
