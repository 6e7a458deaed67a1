"""Key drawings with different point counts brought to one count, for importers.

The original designer tool and hand-made SVG views draw one stroke with a different number of points
in each view; twofold needs the same count in every key (point i means one place on the shape). Each
key's curve is sampled by arc length to a common count of on-curve spline handles. Direction and start
point are left to the evaluator's correspondence step (`twofold.evaluate.correspondence`).
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from twofold.evaluate.curves import to_bezier

#: points per cubic segment when measuring arc length
SAMPLES_PER_SEGMENT = 24


@lru_cache(maxsize=16)
def bernstein(per_segment: int) -> NDArray[np.float64]:
    """(per_segment, 4): the cubic Bernstein weights at t = 0, 1/k, …, (k−1)/k."""
    t = np.linspace(0.0, 1.0, per_segment, endpoint=False)[:, None]
    u = 1.0 - t
    return np.concatenate([u**3, 3 * u**2 * t, 3 * u * t**2, t**3], axis=1)


def sample_cubics(bezier: NDArray[np.float64], closed: bool, steps: NDArray[np.intp] | int) -> NDArray[np.float64]:
    """Points along a Bézier control polygon (Drawable layout), ``steps`` per segment (one count, or one
    per segment): (Σ steps + 1, 2), each segment sampled at t = 0, 1/n, …, (n − 1)/n, then the last end.
    """
    pts = np.concatenate([bezier, bezier[:1]]) if closed else np.asarray(bezier)
    segs = (len(pts) - 1) // 3
    # each segment's four control points, overlapping at the shared ends
    ctrl = pts[3 * np.arange(segs)[:, None] + np.arange(4)]  # (S, 4, 2)
    n_steps = np.broadcast_to(np.asarray(steps, dtype=np.intp), (segs,))
    starts = np.concatenate([[0], np.cumsum(n_steps)[:-1]]).astype(np.intp)
    out = np.empty((int(n_steps.sum()) + 1, 2))
    for n in np.unique(n_steps):
        sel = n_steps == n
        # every segment with n steps at once
        out[starts[sel][:, None] + np.arange(n)] = bernstein(int(n)) @ ctrl[sel]
    out[-1] = pts[-1]
    return out


def flatten_bezier(bezier: NDArray[np.float64], closed: bool, per_segment: int = SAMPLES_PER_SEGMENT) -> NDArray:
    """Points along a Bézier control polygon (Drawable layout): (S·per_segment + 1, 2), ends included."""
    return sample_cubics(bezier, closed, per_segment)


def resample_curve(points: NDArray[np.float64], curve: str, closed: bool, count: int,
                   sharp: NDArray[np.bool_] | None = None) -> NDArray[np.float64]:
    """``count`` spline handles at equal arc length along a curve (its first point kept first).

    points : (N, 2) control points of a ``curve`` ("bezier" or "spline") curve
    """
    bezier = to_bezier(np.asarray(points, float), curve, closed,
                       None if sharp is None else np.asarray(sharp, float))
    poly = flatten_bezier(bezier, closed)
    seg = np.linalg.norm(np.diff(poly, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    total = arc[-1]
    if total <= 0:
        return np.repeat(poly[:1], count, axis=0)
    stops = np.linspace(0.0, total, count, endpoint=not closed)
    x = np.interp(stops, arc, poly[:, 0])
    y = np.interp(stops, arc, poly[:, 1])
    return np.stack([x, y], axis=1)


def common_count(keys: Sequence[NDArray[np.float64]], curve: str, closed: bool,
                 sharp: Sequence[NDArray[np.bool_] | None] | None = None) -> tuple[list[NDArray], bool]:
    """The keys of one stroke as spline handles of one count: (handles per key, whether any changed).

    When every key already has the same count they are returned as they are, and the stroke keeps its
    curve kind. Otherwise the keys become spline handles, as many as the largest key has on-curve points
    (at least 4), and the stroke's curve kind becomes ``"spline"``: a spline key that already has that
    many handles is kept as drawn (resampling it would move its curve), the others are sampled by arc
    length.
    """
    counts = {len(k) for k in keys}
    if len(counts) <= 1:
        return [np.asarray(k, float) for k in keys], False
    n = max(max(counts), 4)
    if curve == "bezier":
        n = max(n // 3, 4)  # on-curve points of the widest key
    flags = list(sharp) if sharp is not None else [None] * len(keys)
    out = [np.asarray(k, float) if curve == "spline" and len(k) == n else resample_curve(k, curve, closed, n, f)
           for k, f in zip(keys, flags, strict=True)]
    return out, True
