"""Lines of varying thickness (Di Fiore et al. §3.3): a posed curve and its widths as a filled outline.

The curve is sampled (`SAMPLES_PER_SEGMENT` per cubic segment) with its width, which runs along the curve
like a coordinate of it. Each sample is pushed half its width to either side along the curve's normal.
An open line is one ring: one side, the end cap, the other side back, the start cap; ends are "round"
(half circles) or "sharp" (a point half a width beyond the end). A closed line is two rings, the outer
and inner edge, filled even–odd. The result is a filled shape in the stroke's colour.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from twofold.evaluate.curves import polyline_to_bezier
from twofold.io.resample import flatten_bezier

SAMPLES_PER_SEGMENT = 8
CAP_STEPS = 8


def _normals(p: NDArray[np.float64], closed: bool) -> NDArray[np.float64]:
    if closed:
        d = np.roll(p, -1, axis=0) - np.roll(p, 1, axis=0)
    else:
        d = np.gradient(p, axis=0)
    length = np.linalg.norm(d, axis=1, keepdims=True)
    d = d / np.where(length > 1e-12, length, 1.0)
    return np.stack([-d[:, 1], d[:, 0]], axis=1)


def _cap(centre: NDArray, normal: NDArray, half: float, ends: str) -> NDArray[np.float64]:
    """Points from centre + normal·half round to centre − normal·half, bulging forward (along −normal⊥)."""
    forward = np.array([normal[1], -normal[0]])
    if ends == "sharp":
        return np.array([centre + forward * half])
    angles = np.linspace(0.0, np.pi, CAP_STEPS + 2)[1:-1]
    return centre + half * (np.cos(angles)[:, None] * normal + np.sin(angles)[:, None] * forward)


def width_outline(bezier: NDArray[np.float64], widths: NDArray[np.float64], closed: bool,
                  ends: str = "round") -> tuple[NDArray[np.float64], tuple[int, ...]]:
    """The outline of a line of varying width: Bézier points (straight segments) and subpath starts.

    bezier : (M, 2) the posed curve in Drawable layout; widths : (M,) a width per control point.
    """
    p = flatten_bezier(bezier, closed, SAMPLES_PER_SEGMENT)
    w = flatten_bezier(np.stack([widths, np.zeros_like(widths)], axis=1), closed, SAMPLES_PER_SEGMENT)[:, 0]
    if closed:
        p, w = p[:-1], w[:-1]  # the last sample repeats the first
    half = np.maximum(w, 0.0)[:, None] / 2.0
    n = _normals(p, closed)
    left, right = p + n * half, p - n * half
    if closed:
        outer = polyline_to_bezier(left, True)
        inner = polyline_to_bezier(right[::-1], True)
        return np.concatenate([outer, inner]), (len(outer),)
    end_cap = _cap(p[-1], n[-1], float(half[-1, 0]), ends)
    start_cap = _cap(p[0], -n[0], float(half[0, 0]), ends)
    ring = np.concatenate([left, end_cap, right[::-1], start_cap])
    return polyline_to_bezier(ring, True), ()
