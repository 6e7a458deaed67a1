"""Anchor positions (Rivers §5.2), solved in closed form.

A key view (yaw, pitch) with the stroke's centre (cx, cy) in its image defines the 3D line of points
A with R·A = (cx, cy, ·). With r0, r1 the first two rows of R, the squared distance from A to that
line is (r0·A − cx)² + (r1·A − cy)². The anchor minimises the sum over the key views: the normal
equations M·A = b with M = Σ (r0 r0ᵀ + r1 r1ᵀ) and b = Σ (r0 cx + r1 cy). Where the lines leave a
direction free (one key view; views about one axis only), the minimum-norm solution is taken — the
point the paper's iteration from the origin converges to.

The centre of a stroke in a view is the mean of its control points.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from twofold.evaluate.views import rotation


#: anchor coordinates smaller than this (pixels) are exactly zero
ANCHOR_SNAP_PX = 1e-9


def normal_equations(views_deg: NDArray[np.float64], centres: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
    """M (3, 3) and b (3,) of the anchor's least-squares problem.

    views_deg : (K, 2) float, (yaw°, pitch°) per key view
    centres : (K, 2) float, the stroke's centre in each view's image
    """
    r = rotation(views_deg[:, 0], views_deg[:, 1])  # (K, 3, 3)
    rows = r[:, :2, :]  # (K, 2, 3)
    m = np.einsum("kia,kib->ab", rows, rows)
    b = np.einsum("kia,ki->a", rows, centres)
    return m, b


def solve_anchors(m: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Minimum-norm solutions of a stack of normal equations: m (S, 3, 3), b (S, 3) -> (S, 3)."""
    if len(m) == 0:
        return np.zeros((0, 3))
    pinv = np.linalg.pinv(m, rcond=1e-9, hermitian=True)
    a = np.einsum("sab,sb->sa", pinv, b)
    # a stroke drawn on the symmetry plane must sit exactly on it: round-off of 1e-15 would otherwise
    # decide depth ties between centred strokes
    a[np.abs(a) < ANCHOR_SNAP_PX] = 0.0
    return a


def anchor_from_views(views_deg: NDArray[np.float64], centres: NDArray[np.float64]) -> NDArray[np.float64]:
    """The 3D point nearest (least squares) to the lines of the given key views: (3,)."""
    m, b = normal_equations(np.asarray(views_deg, float).reshape(-1, 2), np.asarray(centres, float).reshape(-1, 2))
    return solve_anchors(m[None], b[None])[0]
