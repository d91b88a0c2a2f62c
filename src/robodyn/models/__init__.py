"""Built-in robots: ``names()`` lists them, ``load(name)`` builds one.

Each robot is one small module of this package with a ``build(**parameters)``
function whose docstring gives the source of every number (and says which numbers
are illustrative). Every built-in model has a frame named ``"tool"`` at its tool
centre point, joint names in ``q`` order, joint limits (±inf where unlimited) and
``model.source`` set to its citation. The closed chains (``"fourbar"``, the lectures'
Grübler examples ``"grubler_fourbar"`` and ``"grubler_parallelogram3"``, the
over-constrained ``"parallelogram"`` and ``"bennett"``) load as
:class:`robodyn.closed.ClosedChain`: their spanning tree ``model.tree`` has the joint
names, limits and frames, and ``model.q0`` is a consistent state.

>>> from robodyn import models
>>> puma = models.load("puma560")
>>> arm = models.load("planar_2r", l1=0.8, m1=3.0)   # keyword arguments go to build()
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # annotations only: `robodyn models` lists names without loading them
    from ..closed.chain import ClosedChain
    from ..model import Model

__all__ = ["load", "names"]

# name -> module of this package (the order is the order names() reports)
_ROBOTS = {
    "one_dof_arm": "one_dof_arm",
    "cartesian_2link": "cartesian_2link",
    "planar_2r": "planar_2r",
    "planar_3r": "planar_3r",
    "cartesian_3p": "cartesian_3p",
    "cylindrical": "cylindrical",
    "spherical": "spherical",
    "scara": "scara",
    "stanford_arm": "stanford_arm",
    "puma560": "puma560",
    "panda": "panda",
    "ur5": "ur5",
    # closed chains (robodyn.closed.ClosedChain): the four-bar, the lectures' Grübler
    # examples and over-constrained linkages
    "fourbar": "fourbar",
    "grubler_fourbar": "grubler_fourbar",
    "grubler_parallelogram3": "grubler_parallelogram3",
    "parallelogram": "parallelogram",
    "bennett": "bennett",
    # parallel robots (closed chains; closed-form kinematics in robodyn.parallel)
    "delta": "delta",
    "five_bar": "five_bar",
    "stewart": "stewart",
}


def names() -> list[str]:
    """The names of the built-in robots, in a fixed order."""
    return list(_ROBOTS)


def load(name: str, **parameters) -> Model | ClosedChain:
    """Build the built-in robot ``name``; ``parameters`` go to its module's ``build()``.

    Raises ``ValueError`` naming the available robots if ``name`` is unknown.

    Examples:
        A vertical 2R arm with unit links and masses (lecture 003's arm; keyword
        arguments go to its ``build``):

        >>> from robodyn import models
        >>> arm = models.load("planar_2r", l1=1.0, l2=1.0, lc1=0.5, lc2=0.5, m1=1.0, m2=1.0)
        >>> arm.n, arm.joint_names
        (2, ('joint1', 'joint2'))
        >>> "puma560" in models.names()
        True
    """
    if not isinstance(name, str) or name not in _ROBOTS:
        raise ValueError(f"unknown built-in robot {name!r}; available robots are {names()}")
    module = importlib.import_module(f"{__name__}.{_ROBOTS[name]}")
    return module.build(**parameters)
