"""Curve kinds turned into cubic Bézier control polygons, and their centres.

The interpolating spline is a Catmull–Rom spline through its handles: the tangent at handle i is
(P[i+1] − P[i−1]) / 2, scaled by (1 − sharpness) so that a sharp handle makes a corner. Open curves use
one-sided tangents at their ends. Every curve leaves here in the layout of `twofold.frame.Drawable`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def bezier_point_count_ok(n: int, closed: bool) -> bool:
    """Whether ``n`` control points form a cubic Bézier path (3k closed, 3k + 1 open)."""
    if closed:
        return n >= 3 and n % 3 == 0
    return n >= 4 and n % 3 == 1


def min_spline_points(closed: bool) -> int:
    return 3 if closed else 2


def spline_neighbours(n: int, closed: bool) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.float64]]:
    """For each of ``n`` handles: the index of the previous and next handle, and the tangent divisor.

    Closed curves wrap; an open curve's end takes the one-sided difference (divisor 1 instead of 2).
    """
    i = np.arange(n)
    if closed:
        return (i - 1) % n, (i + 1) % n, np.full(n, 2.0)
    prev = np.maximum(i - 1, 0)
    nxt = np.minimum(i + 1, n - 1)
    div = np.where((i == 0) | (i == n - 1), 1.0, 2.0)
    return prev, nxt, div


def spline_bezier_layout(n: int, closed: bool) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Where each Bézier control point of an ``n``-handle spline comes from.

    Returns ``(handle, role)``: the handle index and role 0 (the handle itself), 1 (handle + tangent/3)
    or 2 (handle − tangent/3) for each control point, in Drawable layout.
    """
    segs = n if closed else n - 1
    handle = [0]
    role = [0]
    for k in range(segs):
        j = (k + 1) % n
        handle += [k, j, j]
        role += [1, 2, 0]
    if closed:
        handle, role = handle[:-1], role[:-1]
    return np.asarray(handle, dtype=np.intp), np.asarray(role, dtype=np.intp)


def spline_to_bezier(points: NDArray[np.float64], closed: bool,
                     sharpness: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
    """Catmull–Rom handles (..., N, 2) to Bézier control polygons (..., 3N or 3N − 2, 2).

    sharpness : (..., N) float in [0, 1], or None for a smooth curve
    """
    n = points.shape[-2]
    prev, nxt, div = spline_neighbours(n, closed)
    tangent = (points[..., nxt, :] - points[..., prev, :]) / div[:, None]
    if sharpness is not None:
        tangent = tangent * (1.0 - sharpness)[..., None]
    stacked = np.concatenate([points, points + tangent / 3.0, points - tangent / 3.0], axis=-2)
    handle, role = spline_bezier_layout(n, closed)
    return stacked[..., role * n + handle, :]


def to_bezier(points: NDArray[np.float64], curve: str, closed: bool,
              sharpness: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
    """Control points of either curve kind (..., N, 2) as Bézier control polygons (..., M, 2)."""
    if curve == "spline":
        return spline_to_bezier(points, closed, sharpness)
    return np.asarray(points, dtype=np.float64)
