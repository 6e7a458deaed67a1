"""Interpolation over the surrounding key views, axis by axis (Di Fiore et al. §3.2.3).

The key views of a stroke are taken as rows of equal pitch. In each of the two rows around the view's
pitch, the keys around its yaw are blended (yaw is periodic); the two rows are then blended by pitch
(clamped at the first and last row). This gives the paper's cases: two keys when all lie on one axis,
four on a grid, three on an "L" (one axis and a single key on the other: that row is constant).

``linear`` blends neighbours linearly. ``cubic`` runs a Kochanek–Bartels spline through the keys along
each axis (tension, continuity, bias; all zero is a Catmull–Rom-type spline on the keys' actual
spacing), so that motion has no kinks at the keys (with continuity 0 it is C1 there). Weights may then
be negative; they always sum to one and reproduce every key at its view.
"""

from __future__ import annotations

from collections.abc import Sequence
import numpy as np
from numpy.typing import NDArray

from twofold.evaluate.views import wrap_yaw_scalar
from twofold.model.core import KochanekBartels

_EPS = 1e-9


def hermite_weights(s: float, h0: float, h1: float, h2: float, kb: KochanekBartels) -> tuple[float, ...]:
    """Weights of P0..P3 for the point at fraction ``s`` of the segment P1→P2.

    h0, h1, h2: the spacings x1 − x0, x2 − x1, x3 − x2 (a zero h0 or h2 means the end of the axis: the
    missing neighbour repeats its key, so its difference vanishes).
    """
    t, c, b = kb.tension, kb.continuity, kb.bias
    a_ = (1 - t) * (1 + b) * (1 + c) / 2
    b_ = (1 - t) * (1 - b) * (1 - c) / 2
    c_ = (1 - t) * (1 + b) * (1 - c) / 2
    d_ = (1 - t) * (1 - b) * (1 + c) / 2
    s2, s3 = s * s, s * s * s
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    r0 = h1 / h0 if h0 > _EPS else 0.0
    r2 = h1 / h2 if h2 > _EPS else 0.0
    if h0 <= _EPS:  # no key before P1: its difference is zero, give its share to the other side
        a_, b_ = 0.0, a_ + b_
    if h2 <= _EPS:
        c_, d_ = c_ + d_, 0.0
    w0 = -h10 * a_ * r0
    w1 = h00 + h10 * (a_ * r0 - b_) - h11 * c_
    w2 = h01 + h10 * b_ + h11 * (c_ - d_ * r2)
    w3 = h11 * d_ * r2
    return w0, w1, w2, w3


def _around(xs: NDArray[np.float64], x: float, periodic: bool) -> tuple[list[int], list[float], float]:
    """Indices of the keys x0, x1, x2, x3 around ``x`` (x1 ≤ x ≤ x2), their spacings, and the fraction."""
    n = len(xs)
    if periodic:
        hi = int(np.searchsorted(xs, x, side="right")) % n
        lo = (hi - 1) % n
        span = (xs[hi] - xs[lo]) % 360.0 or 360.0
        s = ((x - xs[lo]) % 360.0) / span
        prev, nxt = (lo - 1) % n, (hi + 1) % n
        h0 = (xs[lo] - xs[prev]) % 360.0 or 360.0
        h2 = (xs[nxt] - xs[hi]) % 360.0 or 360.0
        return [prev, lo, hi, nxt], [h0, span, h2], s
    if x <= xs[0]:
        return [0, 0, 0, 0], [0.0, 1.0, 0.0], 0.0
    if x >= xs[-1]:
        return [n - 1] * 4, [0.0, 1.0, 0.0], 0.0
    hi = int(np.searchsorted(xs, x, side="right"))
    lo = hi - 1
    prev, nxt = max(lo - 1, 0), min(hi + 1, n - 1)
    return [prev, lo, hi, nxt], [xs[lo] - xs[prev], xs[hi] - xs[lo], xs[nxt] - xs[hi]], (x - xs[lo]) / (xs[hi] - xs[lo])


def axis_weights(xs: NDArray[np.float64], x: float, periodic: bool,
                 kb: KochanekBartels | None) -> list[tuple[int, float]]:
    """(index, weight) of the keys at positions ``xs`` (sorted) blended at ``x`` along one axis."""
    if len(xs) == 1:
        return [(0, 1.0)]
    idx, (h0, h1, h2), s = _around(xs, x, periodic)
    if kb is None:
        return [(idx[1], 1.0 - s), (idx[2], s)]
    if len(xs) == 2 and periodic:  # two keys round a circle: no distinct outer neighbours
        h0 = h2 = 0.0
    return list(zip(idx, hermite_weights(s, h0, h1, h2, kb), strict=True))


class GridWeights:
    """Row-by-row weights for many key-view sets, with the query interface of `ViewWeights`."""

    def __init__(self, view_sets: Sequence[NDArray[np.float64]], cubic: KochanekBartels | None = None) -> None:
        self.cubic = cubic
        self.k = 16 if cubic is not None else 4
        self._sets = []
        for views in view_sets:
            v = np.asarray(views, dtype=np.float64).reshape(-1, 2)
            pitches = np.unique(v[:, 1])
            rows = []
            for p in pitches:
                members = np.flatnonzero(np.abs(v[:, 1] - p) < _EPS)
                order = np.argsort(v[members, 0])
                rows.append((v[members[order], 0], members[order]))
            self._sets.append((pitches, rows))
        self.n_sets = len(self._sets)

    def query(self, yaw_deg: float, pitch_deg: float) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """Key indices (n_sets, K) and weights (n_sets, K); unused entries have weight 0."""
        x = wrap_yaw_scalar(float(yaw_deg))
        y = min(max(float(pitch_deg), -90.0), 90.0)
        idx = np.zeros((self.n_sets, self.k), dtype=np.intp)
        w = np.zeros((self.n_sets, self.k))
        for j, (pitches, rows) in enumerate(self._sets):
            acc: dict[int, float] = {}
            for r, wr in axis_weights(pitches, y, False, self.cubic):
                if wr == 0.0:
                    continue
                yaws, members = rows[r]
                for c, wc in axis_weights(yaws, x, True, self.cubic):
                    key = int(members[c])
                    acc[key] = acc.get(key, 0.0) + wr * wc
            items = list(acc.items())[: self.k]
            idx[j, : len(items)] = [i for i, _ in items]
            w[j, : len(items)] = [v for _, v in items]
        return idx, w
