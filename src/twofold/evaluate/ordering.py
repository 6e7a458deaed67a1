"""Depth order: the order strokes are painted in a view, back to front.

Strokes are sorted by their anchor's depth (far first); ties keep the model's stroke order, so the
result is deterministic. Depths are compared to `DEPTH_TIE_PX`: closer than that is a tie, so that
round-off never decides between strokes at one depth. This is the one place where paint order is decided: overlap and visibility
constraints and Boolean strokes plug in here (`paint_order` takes the view, so region tests can too).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


#: depths are rounded to this many pixels before sorting
DEPTH_TIE_PX = 1e-6


def depth_order(depth: NDArray[np.float64]) -> NDArray[np.intp]:
    """Indices that paint ``depth`` (S,) back to front; equal depths keep index order."""
    return np.argsort(np.round(depth / DEPTH_TIE_PX), kind="stable")


def paint_order(depth: NDArray[np.float64], yaw_deg: float, pitch_deg: float) -> NDArray[np.intp]:
    """The paint order of strokes in the view (yaw°, pitch°), given their depths (S,).

    Today this is the depth order; overlap constraints (a topological order with depth as priority)
    and visibility regions will refine it here.
    """
    del yaw_deg, pitch_deg  # used once region constraints exist
    return depth_order(depth)
