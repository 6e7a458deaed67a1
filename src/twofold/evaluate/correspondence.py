"""Point correspondence between the key drawings of one stroke (once per model, before blending).

Blending point i with point i only works when point i is the same place on the shape in every key.
Mirrored keys reverse a closed curve's direction, rotated pole keys move where its points sit, and
separately drawn keys may start elsewhere. Each key is therefore re-ordered against the stroke's
reference key (its first drawn key): closed curves get the reference's direction (the sign of the
control polygon's area) and the cyclic start that brings their normalised shape nearest to the
reference's; open curves get the direction that fits best.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

#: a drawn key keeps its own point order unless another order fits the reference this much better:
#: the artist's correspondence wins over a marginal improvement
DRAWN_KEEP_FACTOR = 1.1


def signed_area(points: NDArray[np.float64]) -> float:
    """Shoelace area of the control polygon (y down: positive is clockwise on screen)."""
    x, y = points[:, 0], points[:, 1]
    # the closing edge apart from the rest: this runs thousands of times when a model compiles
    return 0.5 * float(x[:-1] @ y[1:] - y[:-1] @ x[1:] + x[-1] * y[0] - y[-1] * x[0])


def normalised(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Points centred on their mean and scaled to unit RMS radius (a tiny shape is only centred)."""
    q = points - points.mean(axis=0)
    rms = float(np.sqrt((q * q).sum(axis=1).mean()))
    return q / rms if rms > 1e-9 else q


def _closed_orders(n: int, step: int, reverse: bool) -> NDArray[np.intp]:
    i = np.arange(n)
    shifts = np.arange(0, n, step)[:, None]
    return ((shifts - i) if reverse else (shifts + i)) % n


def best_order(reference: NDArray[np.float64], points: NDArray[np.float64], closed: bool, step: int,
               drawn: bool) -> NDArray[np.intp]:
    """The re-ordering of ``points`` that corresponds best to ``reference``: an index array (N,).

    ``step`` is the cyclic granularity (1 for spline handles, 3 for Bézier control points, whose
    on-curve points sit at multiples of 3). ``drawn`` keys keep their own order unless another fits
    the reference by more than `DRAWN_KEEP_FACTOR`.
    """
    n = len(points)
    identity = np.arange(n)
    if n != len(reference) or n < 2:
        return identity
    ref = normalised(reference)
    q = normalised(points)
    if closed:
        a_ref, a_pts = signed_area(reference), signed_area(points)
        flip = (a_ref > 0) != (a_pts > 0) and abs(a_pts) >= 1e-12 and abs(a_ref) >= 1e-12
        candidates = _closed_orders(n, step, reverse=flip)
    else:
        candidates = np.stack([identity, identity[::-1]])
    costs = ((q[candidates] - ref[None]) ** 2).sum(axis=(1, 2))
    best = int(np.argmin(costs))
    if drawn:
        ident_row = np.flatnonzero((candidates == identity).all(axis=1))
        if len(ident_row) and costs[ident_row[0]] <= DRAWN_KEEP_FACTOR * costs[best] + 1e-12:
            return identity
    return candidates[best]
