"""Names that moved between the NumPy versions robodyn supports (numpy >= 1.24).

One place, so that code elsewhere never tests versions itself.
"""

from __future__ import annotations

import numpy as np

__all__ = ["trapezoid"]

# NumPy 2.0 renamed np.trapz (deprecated there) to np.trapezoid; same arguments.
trapezoid = getattr(np, "trapezoid", None) or np.trapz  # noqa: NPY201 (NumPy 1.x only)
