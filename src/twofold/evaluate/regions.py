"""Regions of the view space: which views a polygon in (yaw°, pitch°) covers, for many polygons at once.

A view is inside a region when it, or the same view at yaw ± 360, is inside the polygon by the even–odd
rule; points on an edge count as inside, so that regions drawn on the view grid's lattice include the
lattice views on their border.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

_ON_EDGE = 1e-9


class RegionSet:
    """Many polygons in view space, tested against one view at a time in a few numpy operations."""

    def __init__(self, polygons: Sequence[NDArray[np.float64]]) -> None:
        self.n = len(polygons)
        a, b, owner = [], [], []
        for i, poly in enumerate(polygons):
            p = np.asarray(poly, dtype=np.float64).reshape(-1, 2)
            a.append(p)
            b.append(np.roll(p, -1, axis=0))
            owner.append(np.full(len(p), i))
        self._a = np.concatenate(a) if a else np.zeros((0, 2))
        self._b = np.concatenate(b) if b else np.zeros((0, 2))
        self._owner = np.concatenate(owner) if owner else np.zeros(0, np.intp)
        d = self._b - self._a
        self._d = d
        self._len2 = np.maximum((d**2).sum(axis=1), 1e-300)
        # edges are stored polygon after polygon: per-polygon counts are sums over these runs
        self._starts = np.flatnonzero(np.r_[True, np.diff(self._owner) != 0]) if self.n else np.zeros(0, np.intp)

    def contains(self, yaw_deg: float, pitch_deg: float) -> NDArray[np.bool_]:
        """(n,) bool: which polygons contain the view (the view and its copies at yaw ± 360 at once)."""
        if self.n == 0:
            return np.zeros(0, dtype=bool)
        a, d = self._a, self._d
        x = np.array([[yaw_deg], [yaw_deg - 360.0], [yaw_deg + 360.0]])  # (3, 1) against (E,) edges
        y = pitch_deg
        straddle = (a[:, 1] > y) != (self._b[:, 1] > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_cross = a[:, 0] + (y - a[:, 1]) * d[:, 0] / d[:, 1]
        crossings = np.add.reduceat(straddle & (x < x_cross), self._starts, axis=1)  # (3, n)
        t = np.clip(((x - a[:, 0]) * d[:, 0] + (y - a[:, 1]) * d[:, 1]) / self._len2, 0.0, 1.0)
        dist2 = (a[:, 0] + t * d[:, 0] - x) ** 2 + (a[:, 1] + t * d[:, 1] - y) ** 2
        on_edge = np.add.reduceat(dist2 <= _ON_EDGE**2, self._starts, axis=1)
        return ((crossings % 2 == 1) | (on_edge > 0)).any(axis=0)
