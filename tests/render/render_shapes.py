"""Cubic Bézier shapes for the render tests, in the control-point layout of `twofold.frame.Drawable`."""

from __future__ import annotations

import numpy as np


def square_points(x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
    """A closed cubic square: 4 segments, 12 points, straight handles at thirds."""
    corners = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)
    pts = []
    for i in range(4):
        a, b = corners[i], corners[(i + 1) % 4]
        pts += [a, a + (b - a) / 3, a + 2 * (b - a) / 3]
    return np.array(pts)
