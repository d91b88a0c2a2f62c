"""Payloads: a load rigidly attached to a frame becomes part of that frame's body."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._describe import MAX_LENGTH, MAX_MASS, RANGES
from ._validate import positive_float, real_array
from .inertia import check_inertia, combine, rotate
from .model import Model, ModelError

__all__ = ["Payload", "with_payload"]


@dataclass(frozen=True)
class Payload:
    """A load, as a record: ``mass`` (kg), ``com`` (3,) and ``inertia`` (3, 3) about its
    CoM in the axes of ``frame`` (default a point mass at the tool centre point).

    ``torque_report(..., payload=)`` and the CLI take one; the model carrying it is
    ``with_payload(model, p.mass, com=p.com, inertia=p.inertia, frame=p.frame)``
    (:func:`with_payload` is the one way to attach a load).
    """

    mass: float
    com: tuple = (0.0, 0.0, 0.0)
    inertia: object = None
    frame: object = "tool"


def with_payload(
    model: Model, mass: float, *, com=(0.0, 0.0, 0.0), inertia=None, frame="tool"
) -> Model:
    """A new model carrying a load at ``frame``: a point mass or a rigid body.

    Args:
        model: the robot (unchanged).
        mass: the load's mass, kg (>= 0).
        com: (3,) the load's centre of mass in the frame's coordinates, m.
        inertia: (3, 3) the load's inertia about its own CoM in the frame's axes,
            kg·m² (default: a point mass).
        frame: the frame it is attached to (name or index; default the tool).

    The load is combined with the frame's body (parallel-axis theorem), so every
    algorithm sees it; the model's name gets a ``+payload`` suffix.
    """
    k = model.frame_index(frame)
    body = int(model.frame_parent[k])
    if body < 0:
        raise ValueError(
            f"frame {model.frame_names[k]!r} is fixed to the base: a payload there moves nothing"
        )
    m, c, i_load = _load(mass, com, inertia)
    place = model.frame_placement[k]
    c_body = place[:3, :3] @ c + place[:3, 3]
    i_body = rotate(i_load, place[:3, :3])
    masses, coms, inertias = model.mass.copy(), model.com.copy(), model.inertia.copy()
    masses[body], coms[body], inertias[body] = combine(
        masses[body], coms[body], inertias[body], m, c_body, i_body
    )
    return model.replace(name=f"{model.name}+payload", mass=masses, com=coms, inertia=inertias)


def _load(mass, com, inertia):
    """The payload's (mass, com (3,), inertia (3, 3)) checked as a description is.

    ``robodyn.ModelError`` (a ``ValueError``, as :func:`check_inertia` raises) naming
    ``payload`` and the field for what is not a real number in the accepted ranges
    (docs/conventions.md): 0 <= mass <= 1e6 kg, |com| <= 1e4 m, a physical inertia.
    """
    try:
        m = positive_float(mass, "mass", allow_zero=True, maximum=MAX_MASS)
        c = real_array(com, "com")
        i = np.zeros((3, 3)) if inertia is None else real_array(inertia, "inertia")
    except ValueError as exc:
        raise ModelError(f"payload: {exc} (kg, m, kg·m²; {RANGES})") from None
    if c.shape != (3,) or not np.isfinite(c).all() or np.abs(c).max() > MAX_LENGTH:
        raise ModelError(
            f"payload com must be a finite (3,) vector within ±{MAX_LENGTH:g} m ({RANGES}), "
            f"got {com!r}"
        )
    m, i = check_inertia(m, i, "payload")
    return m, c, i
