"""Interpolation weights over key views (Rivers §5.1): the one place this rule lives.

The key views of a stroke are points in the (yaw°, pitch°) rectangle. They are tiled at yaw ± 360 so
that the triangulation is periodic in yaw, then Delaunay-triangulated. A view inside a triangle gets
the barycentric weights of its three corners; a view outside every triangle gets the weights of the
nearest point on the nearest edge (two corners). One key view gives weight 1 to it; key views on one
line (two keys, or all at one pitch) interpolate along that line.

`ViewWeights` holds many such triangulations at once and answers a view for all of them in a few
vectorised numpy operations: a coarse grid over the rectangle lists, per cell, the triangles that may
contain a point of the cell.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import Delaunay, QhullError

from twofold.evaluate.views import wrap_yaw_scalar

CELL_DEG = 10.0
_NX = int(360 / CELL_DEG)
_NY = int(180 / CELL_DEG)
_EPS = 1e-9


def _tile(views: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    n = len(views)
    shifts = np.array([-360.0, 0.0, 360.0])
    pts = np.concatenate([views + np.array([s, 0.0]) for s in shifts])
    return pts, np.tile(np.arange(n), 3)


def _triangulate(views: NDArray[np.float64]) -> tuple[NDArray, NDArray, NDArray]:
    """Triangles (T, 3) and edges (E, 2) as key indices, and the tiled coordinates (P, 2) they index.

    Triangle and edge entries index the tiled points; `ViewWeights` maps them back to keys.
    """
    pts, _ = _tile(views)
    if len(views) == 1:
        # a single key: one degenerate edge at its unshifted copy (tiled index 1), weight 1 everywhere
        return np.zeros((0, 3), np.intp), np.array([[1, 1]], np.intp), pts
    centred = pts - pts.mean(axis=0)
    flat = np.linalg.matrix_rank(centred, tol=1e-6) < 2
    tris = np.zeros((0, 3), np.intp)
    if not flat:
        try:
            tris = Delaunay(pts).simplices.astype(np.intp)
        except QhullError:
            flat = True
    if flat:
        # all key views on one line: order them along it and join neighbours
        direction = np.linalg.svd(centred, full_matrices=False)[2][0]
        order = np.argsort(centred @ direction, kind="stable")
        return np.zeros((0, 3), np.intp), np.stack([order[:-1], order[1:]], axis=1), pts
    a, b, c = pts[tris[:, 0]], pts[tris[:, 1]], pts[tris[:, 2]]
    area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    lo = np.minimum(np.minimum(a, b), c)
    hi = np.maximum(np.maximum(a, b), c)
    keep = (np.abs(area) > 1e-9) & (hi[:, 0] >= -180 - CELL_DEG) & (lo[:, 0] <= 180 + CELL_DEG)
    tris = tris[keep]
    # boundary edges: those used by exactly one triangle
    e = np.sort(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]]), axis=1)
    uniq, counts = np.unique(e, axis=0, return_counts=True)
    return tris, uniq[counts == 1], pts


def _barycentric_maps(corners: NDArray[np.float64]) -> NDArray[np.float64]:
    """For triangles (T, 3, 2): matrices (T, 3, 3) with barycentric coordinates = M @ (x, y, 1)."""
    if len(corners) == 0:
        return np.zeros((0, 3, 3))
    homog = np.concatenate([corners, np.ones(corners.shape[:2] + (1,))], axis=2)  # rows (x_i, y_i, 1)
    # (x, y, 1) = Σ λ_i (x_i, y_i, 1), so λ = inverse(homogᵀ) @ (x, y, 1)
    return np.linalg.inv(np.transpose(homog, (0, 2, 1)))


class ViewWeights:
    """Interpolation weights for many key-view sets at once.

    Parameters
    ----------
    view_sets : sequence of (K_j, 2) float
        The distinct key views (yaw°, pitch°) of each set; yaw in (−180, 180].
    """

    def __init__(self, view_sets: Sequence[NDArray[np.float64]]) -> None:
        self.n_sets = len(view_sets)
        # entry 0 is a padding triangle that no view is inside
        tri_aff = [np.array([[[0.0, 0.0, -1.0]] * 3])]
        tri_keys = [np.zeros((1, 3), np.intp)]
        cands = []
        edge_a, edge_d, edge_keys, edge_sets = [], [], [], []
        t_off = 1
        for j, views in enumerate(view_sets):
            views = np.asarray(views, dtype=np.float64).reshape(-1, 2)
            n = len(views)
            tris, edges, pts = _triangulate(views)
            keys_of = np.tile(np.arange(n), 3)
            tri_aff.append(_barycentric_maps(pts[tris]))
            tri_keys.append(keys_of[tris])
            cands.append(self._cells(pts, tris, t_off))
            t_off += len(tris)
            ea = pts[edges[:, 0]]
            edge_a.append(ea)
            edge_d.append(pts[edges[:, 1]] - ea)
            edge_keys.append(keys_of[edges])
            edge_sets.append(np.full(len(edges), j))
        self._tri_affine = np.concatenate(tri_aff)  # (T, 3, 3): barycentrics = M @ (x, y, 1)
        self._tri_keys = np.concatenate(tri_keys)
        k_max = max((max((len(c) for c in cell), default=0) for cell in cands), default=0)
        k_max = max(k_max, 1)
        grid = np.zeros((max(self.n_sets, 1), _NX * _NY, k_max), dtype=np.intp)
        for j, cell in enumerate(cands):
            for ci, lst in enumerate(cell):
                grid[j, ci, : len(lst)] = lst
        self._grid = grid
        self._row_starts = np.arange(grid.shape[0]) * k_max
        self._edge_a = np.concatenate(edge_a) if edge_a else np.zeros((0, 2))
        self._edge_d = np.concatenate(edge_d) if edge_d else np.zeros((0, 2))
        self._edge_keys = np.concatenate(edge_keys) if edge_keys else np.zeros((0, 2), np.intp)
        self._edge_sets = np.concatenate(edge_sets) if edge_sets else np.zeros(0, np.intp)
        self._edge_len2 = np.maximum((self._edge_d**2).sum(axis=1), 1e-300)

    @staticmethod
    def _cells(pts: NDArray, tris: NDArray, offset: int) -> list[list[int]]:
        cells: list[list[int]] = [[] for _ in range(_NX * _NY)]
        for t, tri in enumerate(tris):
            p = pts[tri]
            x0, y0 = p.min(axis=0)
            x1, y1 = p.max(axis=0)
            ix0 = max(int(np.floor((x0 + 180.0) / CELL_DEG - _EPS)), 0)
            ix1 = min(int(np.floor((x1 + 180.0) / CELL_DEG + _EPS)), _NX - 1)
            iy0 = max(int(np.floor((y0 + 90.0) / CELL_DEG - _EPS)), 0)
            iy1 = min(int(np.floor((y1 + 90.0) / CELL_DEG + _EPS)), _NY - 1)
            for iy in range(iy0, iy1 + 1):
                for ix in range(ix0, ix1 + 1):
                    cells[iy * _NX + ix].append(offset + t)
        return cells

    def query(self, yaw_deg: float, pitch_deg: float) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """Key indices (n_sets, 3) and weights (n_sets, 3) of the view, per set; weights sum to 1."""
        x = wrap_yaw_scalar(float(yaw_deg))
        y = min(max(float(pitch_deg), -90.0), 90.0)
        ix = min(int((x + 180.0) / CELL_DEG), _NX - 1)
        iy = min(int((y + 90.0) / CELL_DEG), _NY - 1)
        cand = self._grid[:, iy * _NX + ix, :]  # (S, K); padding points at a triangle nothing is inside
        lam = self._tri_affine.take(cand, axis=0) @ np.array([x, y, 1.0])  # (S, K, 3) barycentrics
        inside = lam.min(axis=-1) >= -_EPS
        # the first candidate that contains the view, per set, as a flat index (take is the fast gather)
        first = np.argmax(inside, axis=1) + self._row_starts
        found = inside.take(first)
        idx = self._tri_keys.take(cand.take(first), axis=0)
        w = lam.reshape(-1, 3).take(first, axis=0)
        if not found.all():
            miss = np.flatnonzero(~found)
            e_idx, e_w = self._nearest_edges(x, y, miss)
            idx[miss] = e_idx
            w[miss] = e_w
        return idx, w

    def _nearest_edges(self, x: float, y: float, sets: NDArray[np.intp]) -> tuple[NDArray, NDArray]:
        """For the given sets: the nearest point on the nearest edge, as two-key weights."""
        sel = np.flatnonzero(np.isin(self._edge_sets, sets))
        a, dvec = self._edge_a[sel], self._edge_d[sel]
        t = np.clip(((x - a[:, 0]) * dvec[:, 0] + (y - a[:, 1]) * dvec[:, 1]) / self._edge_len2[sel], 0.0, 1.0)
        px, py = a[:, 0] + t * dvec[:, 0], a[:, 1] + t * dvec[:, 1]
        dist = (px - x) ** 2 + (py - y) ** 2
        owner = self._edge_sets[sel]
        idx = np.zeros((len(sets), 3), np.intp)
        w = np.zeros((len(sets), 3))
        for r, j in enumerate(sets):
            mine = np.flatnonzero(owner == j)
            best = mine[np.argmin(dist[mine] + 1e-9 * np.arange(len(mine)))]
            k0, k1 = self._edge_keys[sel[best]]
            idx[r] = (k0, k1, k0)
            w[r] = (1.0 - t[best], t[best], 0.0)
        return idx, w


def key_weights(views_deg: NDArray[np.float64], yaw_deg: float, pitch_deg: float) -> tuple[NDArray, NDArray]:
    """Weights (3,) and key indices (3,) of one view over one set of key views (K, 2)."""
    idx, w = ViewWeights([np.asarray(views_deg, float)]).query(yaw_deg, pitch_deg)
    return w[0], idx[0]
