"""Depth order: the order strokes are painted in a view, back to front.

Strokes are sorted by their anchor's depth (far first); ties keep the model's stroke order, so the
result is deterministic. This is the one place where paint order is decided: overlap and visibility
constraints and Boolean strokes plug in here (`paint_order` takes the view, so region tests can too).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def depth_order(depth: NDArray[np.float64]) -> NDArray[np.intp]:
    """Indices that paint ``depth`` (S,) back to front; equal depths keep index order."""
    return np.argsort(depth, kind="stable")


def paint_order(depth: NDArray[np.float64], yaw_deg: float, pitch_deg: float) -> NDArray[np.intp]:
    """The paint order of strokes in the view (yaw°, pitch°), given their depths (S,).

    Today this is the depth order; overlap constraints (a topological order with depth as priority)
    and visibility regions will refine it here.
    """
    del yaw_deg, pitch_deg  # used once region constraints exist
    return depth_order(depth)
