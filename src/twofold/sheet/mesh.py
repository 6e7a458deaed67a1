"""The boundary-aware triangulation of a sheet's silhouette (Yeh et al. §3), point location in it, and
re-triangulation along a fold line (§4.3).

The mesh is dense along the silhouette and coarse inside: the outline is resampled at
``boundary_step``, interior points are laid in rows parallel to the boundary whose spacing grows row by
row (the boundary's spacing next to it) up to ``interior_step``, a hexagonal lattice at that spacing
fills the inside, and a constrained Delaunay triangulation (pythoncdt, MPL-2.0) keeps every outline
edge. The lattice's inside skips the triangulation: its own triangles are already those of the
triangulation of all the points.

Conventions (pixels, x right, y down):

- every triangle ``(i, j, k)`` has a positive signed area ``(v_j - v_i) × (v_k - v_i)`` computed as
  ``dx1 * dy2 - dy1 * dx2``; on screen (y down) its corners run clockwise;
- the outer loop ``boundary`` winds the same way as the triangles (positive shoelace area, clockwise on
  screen, the sheet on the right-hand side when walking along it on screen), and each hole loop winds
  the other way, so that the sheet is on the same side of every loop edge;
- no edge joins two boundary vertices unless it is a loop edge: every triangle has at least one vertex
  off the boundary. A harmonic map onto a rectangle (`twofold.sheet.harmonic`) would squash a triangle
  with three vertices on one side of the rectangle, so such ears and chords are split at their midpoint.

`SheetMesh.locate` finds the triangle and barycentric coordinates of many points at once (a uniform grid
of candidate triangles per cell), to carry SVG geometry through a deformed mesh.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import pythoncdt
import shapely
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from twofold.errors import SheetError

#: each row of interior points parallel to the boundary is this much coarser than the one before
ROW_GROWTH = 1.4
#: rows are an equilateral triangle's height apart
ROW_HEIGHT = math.sqrt(3.0) / 2.0
#: how far a sharp corner's offset vertex may move, in offset distances
MITER_LIMIT = 2.0
#: two interior points nearer than this many spacings (of the finer) are one too many; above 1/√3, so
#: that no other point lies in a lattice triangle's circumcircle (`_triangulate_with_lattice`)
CLEARANCE = 0.6
#: interior_step when none is given, in boundary steps
DEFAULT_INTERIOR_STEPS = 8.0
#: a guard against steps that would make a mesh no machine can hold
MAX_BOUNDARY_VERTICES = 1_000_000
#: vertices nearer the fold line than this fraction of their shortest edge move onto it
SNAP_TO_LINE = 0.25
#: a point whose barycentric coordinates are all ≥ −LOCATE_EPS is inside the triangle (points of the
#: outline itself are inside although added boundary points sit a `DENT` toward the sheet)
LOCATE_EPS = 1e-7
#: candidates tried one at a time, per point, before the rest are tried all at once
LOCATE_PASSES = 4
#: points added on outline edges move this fraction of the coordinates' size toward the sheet
DENT = 1e-12
#: rounds of chord splitting before giving up (one or two are enough on every shape tried)
MAX_CHORD_ROUNDS = 12


def _readonly(array: NDArray) -> NDArray:
    array.setflags(write=False)
    return array


def _cross(ax: NDArray, ay: NDArray, bx: NDArray, by: NDArray) -> NDArray:
    return ax * by - ay * bx


def signed_areas(vertices: NDArray[np.float64], triangles: NDArray[np.int64]) -> NDArray[np.float64]:
    """Twice the signed area of each triangle: (M,) float, ``(b - a) × (c - a)``.

    Parameters
    ----------
    vertices : (N, 2) float
    triangles : (M, 3) int
    """
    x = np.take(vertices[:, 0], triangles)
    y = np.take(vertices[:, 1], triangles)
    return _cross(x[:, 1] - x[:, 0], y[:, 1] - y[:, 0], x[:, 2] - x[:, 0], y[:, 2] - y[:, 0])


@dataclass(frozen=True, eq=False)
class SheetMesh:
    """A triangulated silhouette: read-only arrays, built by `triangulate` or `split_along_line`.

    Attributes
    ----------
    vertices : (N, 2) float64
        Positions in pixels (x right, y down).
    triangles : (M, 3) int64
        Vertex indices; each triangle has a positive ``(b - a) × (c - a)`` (clockwise on screen).
    boundary : (B,) int64
        The outer silhouette loop in order, without repeating the first vertex; it winds like the
        triangles (positive shoelace area, clockwise on screen).
    holes : tuple of (H_k,) int64
        The inner loops, each winding the other way (counter-clockwise on screen).
    """

    vertices: NDArray[np.float64]
    triangles: NDArray[np.int64]
    boundary: NDArray[np.int64]
    holes: tuple[NDArray[np.int64], ...] = ()

    def __post_init__(self) -> None:
        vertices = np.array(self.vertices, dtype=np.float64)
        triangles = np.array(self.triangles, dtype=np.int64)
        boundary = np.array(self.boundary, dtype=np.int64)
        holes = tuple(np.array(h, dtype=np.int64) for h in self.holes)
        if vertices.ndim != 2 or vertices.shape[1] != 2 or not np.isfinite(vertices).all():
            raise SheetError(f"mesh vertices: expected finite (N, 2) coordinates, found shape {vertices.shape}")
        n = len(vertices)
        if triangles.ndim != 2 or triangles.shape[1] != 3:
            raise SheetError(f"mesh triangles: expected (M, 3) vertex indices, found shape {triangles.shape}")
        for name, idx in [("triangles", triangles), ("boundary", boundary)] + [
            (f"holes[{k}]", h) for k, h in enumerate(holes)
        ]:
            if idx.size and (idx.min() < 0 or idx.max() >= n):
                raise SheetError(f"mesh {name}: vertex indices must lie in 0..{n - 1}, found {idx.min()}..{idx.max()}")
        for name, loop in [("boundary", boundary)] + [(f"holes[{k}]", h) for k, h in enumerate(holes)]:
            if loop.ndim != 1 or len(loop) < 3:
                raise SheetError(f"mesh {name}: expected a loop of at least 3 vertex indices, found shape {loop.shape}")
        object.__setattr__(self, "vertices", _readonly(vertices))
        object.__setattr__(self, "triangles", _readonly(triangles))
        object.__setattr__(self, "boundary", _readonly(boundary))
        object.__setattr__(self, "holes", tuple(_readonly(h) for h in holes))

    @property
    def loops(self) -> tuple[NDArray[np.int64], ...]:
        """The outer loop followed by the hole loops."""
        return (self.boundary, *self.holes)

    @cached_property
    def on_boundary(self) -> NDArray[np.bool_]:
        """(N,) bool: the vertex lies on the outer loop or on a hole loop."""
        mask = np.zeros(len(self.vertices), dtype=bool)
        mask[np.concatenate(self.loops)] = True
        return _readonly(mask)

    def loop_edges(self) -> NDArray[np.int64]:
        """(L, 2) int64: the directed edges of every loop, ``(loop[i], loop[i + 1])``, outer loop first."""
        return _loop_edges(list(self.loops))

    def edges(self) -> NDArray[np.int64]:
        """(E, 2) int64: the unique undirected edges, each as ``(i, j)`` with ``i < j``, sorted."""
        return _unique_edges(self.triangles)

    def outline(self) -> shapely.Polygon:
        """The polygon the loops bound."""
        return shapely.Polygon(self.vertices[self.boundary], [self.vertices[h] for h in self.holes])

    @cached_property
    def _grid(self) -> TriangleGrid:
        # the point-location index is derived from the (immutable) mesh, so the mesh may keep it
        return TriangleGrid(self.vertices, self.triangles)

    def locate(self, points: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        """The triangle holding each point, and the point's barycentric coordinates in it.

        Points on an edge or a vertex are found (in one of the triangles that share it), and so is a
        point outside a triangle by less than ``LOCATE_EPS`` of the triangle's size (the outline's own
        points, next to the boundary points that sit a `DENT` inside); barycentric coordinates
        reproduce a vertex exactly. The index behind this is built on the first call and kept.

        Parameters
        ----------
        points : (P, 2) float

        Returns
        -------
        triangle : (P,) int64
            Index into ``triangles``; −1 for points outside the mesh (or not finite).
        barycentric : (P, 3) float64
            Weights of the triangle's three corners, summing to 1; NaN for points outside.
        """
        pts = np.asarray(points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise SheetError(f"locate: expected (P, 2) points, found shape {pts.shape}")
        return self._grid.locate(pts)


def barycentric_sum(weights: NDArray[np.float64], corners: NDArray[np.int64],
                    values: NDArray[np.float64]) -> NDArray[np.float64]:
    """Per point, its triangle's corner ``values`` (N, d) weighted by its barycentric ``weights``
    (P, 3); ``corners`` (P, 3) are the corners' vertex indices → (P, d)."""
    # np.take, not values[...]: numpy's fancy indexing of (N, d) rows is several times slower
    out = weights[:, 0:1] * np.take(values, corners[:, 0], axis=0)
    out += weights[:, 1:2] * np.take(values, corners[:, 1], axis=0)
    out += weights[:, 2:3] * np.take(values, corners[:, 2], axis=0)
    return out


def ranges(starts: NDArray[np.intp], ends: NDArray[np.intp]) -> NDArray[np.intp]:
    """``starts[0]…ends[0]−1, starts[1]…ends[1]−1, …`` as one array (with ``starts`` 0: each entry's
    place in its group of ``ends`` entries)."""
    counts = ends - starts
    if not len(counts):
        return np.zeros(0, dtype=np.intp)
    offsets = np.cumsum(counts) - counts
    return np.arange(int(counts.sum()), dtype=np.intp) + np.repeat(starts - offsets, counts)


def _centroids(xy: NDArray[np.float64], tri: NDArray[np.int64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The centroids of the triangles ``tri`` (T, 3) of points ``xy``, as x (T,) and y (T,)."""
    x = np.take(xy[:, 0], tri)
    y = np.take(xy[:, 1], tri)
    return (x[:, 0] + x[:, 1] + x[:, 2]) / 3.0, (y[:, 0] + y[:, 1] + y[:, 2]) / 3.0


def _unique_edges(triangles: NDArray[np.int64]) -> NDArray[np.int64]:
    e = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    e.sort(axis=1)
    n = int(e.max()) + 1 if e.size else 1
    # one integer key per edge: np.unique on 1-D keys is much faster than on rows
    keys = np.unique(e[:, 0] * n + e[:, 1])
    return np.stack([keys // n, keys % n], axis=1)


class TriangleGrid:
    """A uniform grid over the mesh: each cell lists the triangles whose bounding box touches it, the
    ones likeliest to hold a point of the cell (the one holding the cell's centre) first.

    The cell is about the size of a typical (boundary) triangle, so a cell lists a few triangles and a
    large interior triangle is listed in a few dozen cells. Points try their cell's candidates one at a
    time for ``LOCATE_PASSES`` rounds, each round only for the points still unplaced (most find their
    triangle in the first); the rest, mostly points outside the mesh, try all remaining at once.
    ``fineness`` divides the cell: finer cells list fewer triangles each, so that more points stop at
    their first candidate, for a grid that costs more to build (for meshes located in many times).
    """

    def __init__(self, vertices: NDArray[np.float64], triangles: NDArray[np.int64], fineness: float = 1.0) -> None:
        m = len(triangles)
        a = vertices[triangles[:, 0]]
        b = vertices[triangles[:, 1]]
        c = vertices[triangles[:, 2]]
        e1 = b - a
        e2 = c - a
        det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
        # per triangle, packed for one gather per query: a, e1, e2, det
        self.data = np.column_stack([a, e1, e2, det])
        lo = np.minimum(np.minimum(a, b), c)
        hi = np.maximum(np.maximum(a, b), c)
        self.origin = lo.min(axis=0) if m else np.zeros(2)
        extent = (hi.max(axis=0) - self.origin) if m else np.zeros(2)
        # half a typical triangle across: most points then stop at their cell's first candidate
        cell = 0.5 * math.sqrt(2.0 * float(np.median(np.abs(det)))) if m else 1.0
        # at most about four cells per triangle, whatever the spread of triangle sizes
        cell = max(cell, math.sqrt(float(extent[0] * extent[1]) / (4.0 * max(m, 1))), 1e-12) / fineness
        self.cell = cell
        # the same division as the cells of boxes and points below: the far edge lands in the last cell
        last = np.floor(extent / cell).astype(np.int64)
        self.shape = (int(last[0]) + 1, int(last[1]) + 1)
        i0 = np.floor((lo - self.origin) / cell).astype(np.int64)
        i1 = np.floor((hi - self.origin) / cell).astype(np.int64)
        wx = i1[:, 0] - i0[:, 0] + 1
        wy = i1[:, 1] - i0[:, 1] + 1
        counts = wx * wy
        tri = np.repeat(np.arange(m), counts)
        k = ranges(np.zeros_like(counts), counts)
        cx = i0[tri, 0] + k // wy[tri]
        cy = i0[tri, 1] + k % wy[tri]
        cell_id = cx * self.shape[1] + cy
        centre_x = self.origin[0] + (cx + 0.5) * cell
        centre_y = self.origin[1] + (cy + 0.5) * cell
        l0, l1, l2 = self._bary(centre_x, centre_y, tri)
        # candidates most likely to hold a point of the cell first: the least negative barycentric
        # coordinate at the cell's centre (positive: the triangle holds the centre)
        fit = np.clip(np.minimum(np.minimum(l0, l1), l2), -1.0, 1.0)
        # one float key sorts by cell, then by fit within the cell (a lexsort costs several times more)
        order = np.argsort(cell_id + 0.25 * (1.0 - fit))
        self.entries = tri[order]
        self.starts = np.searchsorted(cell_id[order], np.arange(self.shape[0] * self.shape[1] + 1))

    def _bary(self, x: NDArray, y: NDArray, tri: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        d = np.take(self.data, tri, axis=0)
        dx = x - d[:, 0]
        dy = y - d[:, 1]
        # p = a + l1·e1 + l2·e2, with the products det is made of: a vertex gives exactly 0 and 1
        l1 = (dx * d[:, 5] - dy * d[:, 4]) / d[:, 6]
        l2 = (d[:, 2] * dy - d[:, 3] * dx) / d[:, 6]
        return 1.0 - l1 - l2, l1, l2

    def locate(self, pts: NDArray[np.float64]) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        p = len(pts)
        tri_out = np.full(p, -1, dtype=np.int64)
        bary_out = np.full((p, 3), np.nan)
        x = np.ascontiguousarray(pts[:, 0])
        y = np.ascontiguousarray(pts[:, 1])
        # the same division as for the triangles' boxes: a point on a box's edge lands in a listed cell
        fx = (x - self.origin[0]) / self.cell
        fy = (y - self.origin[1]) / self.cell
        ok = (fx >= 0) & (fy >= 0) & (fx < self.shape[0]) & (fy < self.shape[1])  # NaN fails too
        idx = np.flatnonzero(ok)
        cid = fx[idx].astype(np.int64) * self.shape[1] + fy[idx].astype(np.int64)
        start = self.starts[cid]
        n_c = self.starts[cid + 1] - start
        has = n_c > 0
        if not has.all():
            idx, start, n_c = idx[has], start[has], n_c[has]
        if len(idx) == 0:
            return tri_out, bary_out
        px, py = x[idx], y[idx]
        # passes over the candidates in their order, each for the points still unplaced; the first
        # pass (where most points stop) writes every point's result, and undoes the misses'
        for k in range(LOCATE_PASSES):
            if k:
                live = n_c > k
                if not live.all():
                    idx, start, n_c, px, py = idx[live], start[live], n_c[live], px[live], py[live]
                if len(idx) == 0:
                    return tri_out, bary_out
            t = self.entries[start + k]
            l0, l1, l2 = self._bary(px, py, t)
            hit = np.minimum(np.minimum(l0, l1), l2) >= -LOCATE_EPS
            if k == 0:
                tri_out[idx] = t
                bary_out[idx, 0] = l0
                bary_out[idx, 1] = l1
                bary_out[idx, 2] = l2
                miss = np.flatnonzero(~hit)
                tri_out[idx[miss]] = -1
                bary_out[idx[miss]] = np.nan
                idx, start, n_c, px, py = idx[miss], start[miss], n_c[miss], px[miss], py[miss]
                continue
            found = idx[hit]
            tri_out[found] = t[hit]
            bary_out[found, 0] = l0[hit]
            bary_out[found, 1] = l1[hit]
            bary_out[found, 2] = l2[hit]
            miss = ~hit
            idx, start, n_c, px, py = idx[miss], start[miss], n_c[miss], px[miss], py[miss]
        # the rest (points outside the mesh, mostly): every remaining candidate, the best fit wins
        rest = n_c > LOCATE_PASSES
        idx, start, n_c, px, py = idx[rest], start[rest] + LOCATE_PASSES, n_c[rest] - LOCATE_PASSES, px[rest], py[rest]
        if len(idx) == 0:
            return tri_out, bary_out
        group = np.cumsum(n_c) - n_c
        pair_tri = self.entries[ranges(start, start + n_c)]
        l0, l1, l2 = self._bary(np.repeat(px, n_c), np.repeat(py, n_c), pair_tri)
        score = np.minimum(np.minimum(l0, l1), l2)
        best = np.maximum.reduceat(score, group)
        first = np.flatnonzero(score == np.repeat(best, n_c))
        first = first[np.searchsorted(first, group)]
        inside = best >= -LOCATE_EPS
        sel = first[inside]
        found = idx[inside]
        tri_out[found] = pair_tri[sel]
        bary_out[found, 0] = l0[sel]
        bary_out[found, 1] = l1[sel]
        bary_out[found, 2] = l2[sel]
        return tri_out, bary_out


# --------------------------------------------------------------------------------------------------
# input checks


def _check_step(name: str, value: float) -> float:
    try:
        step = float(value)
    except (TypeError, ValueError):
        raise SheetError(f"{name}: expected a positive number of pixels, found {value!r}") from None
    if not math.isfinite(step) or step <= 0.0:
        raise SheetError(f"{name}: expected a positive, finite number of pixels, found {value!r}")
    return step


def _check_outline(outline: object) -> shapely.Polygon:
    if isinstance(outline, shapely.MultiPolygon):
        raise SheetError(
            f"outline: a sheet is one connected shape, found a MultiPolygon of {len(outline.geoms)} parts; "
            "mesh each part on its own"
        )
    if not isinstance(outline, shapely.Polygon):
        raise SheetError(f"outline: expected a shapely Polygon, found {type(outline).__name__}")
    if outline.is_empty:
        raise SheetError("outline: the polygon is empty")
    if not np.isfinite(shapely.get_coordinates(outline)).all():
        raise SheetError("outline: coordinates must be finite")
    if not outline.is_valid:
        raise SheetError(f"outline: not a valid polygon: {shapely.is_valid_reason(outline)}")
    if not outline.area > 0.0:
        raise SheetError(f"outline: the polygon is degenerate (area {outline.area})")
    return outline


def _ring_xy(ring: shapely.LinearRing, positive: bool, tol: float) -> NDArray[np.float64]:
    """The ring's distinct vertices (R, 2), wound with a positive (or negative) shoelace area."""
    xy = np.asarray(ring.coords, dtype=np.float64)[:-1]
    # repeated points are valid in a shapely ring but would be duplicate mesh vertices; of a run, the
    # last stays, so the ring still starts at its first point
    d = np.concatenate([xy[1:], xy[:1]]) - xy
    xy = np.compress(d[:, 0] ** 2 + d[:, 1] ** 2 > tol * tol, xy, axis=0)
    x, y = xy[:, 0], xy[:, 1]
    shoelace = float(np.dot(x[:-1], y[1:]) - np.dot(y[:-1], x[1:]) + x[-1] * y[0] - y[-1] * x[0])
    if (shoelace > 0) != positive:
        xy = np.concatenate([xy[:1], xy[:0:-1]])  # the other way round, from the same first point
    return xy


def _resample(xy: NDArray[np.float64], step: float, dent: float) -> NDArray[np.float64]:
    """The closed polyline (R, 2) with every edge longer than ``step`` split evenly: (S, 2).

    Every input vertex is kept, so the mesh covers the outline (corners included). The points added on
    an edge move ``dent`` toward the sheet (to the left of the edge): rounding may put a point on a
    straight edge a hair outside it, and three such loop vertices would make a sliver triangle inside
    the sheet that no interior point can flip away; a dent of ~1e-12 of the coordinates is thousands
    of rounding errors and far below anything drawn.
    """
    seg = np.concatenate([xy[1:], xy[:1]]) - xy
    length = np.sqrt(seg[:, 0] ** 2 + seg[:, 1] ** 2)
    # the slack keeps an edge of exactly k steps in k pieces despite rounding
    pieces = np.maximum(np.ceil(length / step * (1.0 - 1e-12)), 1).astype(np.int64)
    owner = np.repeat(np.arange(len(xy)), pieces)
    k = ranges(np.zeros_like(pieces), pieces)
    t = (k / pieces[owner])[:, None]
    # per edge, packed for one gather: its start, its vector and its unit normal toward the sheet
    packed = np.empty((len(xy), 6))
    packed[:, 0:2] = xy
    packed[:, 2:4] = seg
    packed[:, 4] = -seg[:, 1] / length
    packed[:, 5] = seg[:, 0] / length
    at = np.take(packed, owner, axis=0)
    return at[:, 0:2] + t * at[:, 2:4] + (k > 0)[:, None] * dent * at[:, 4:6]


# --------------------------------------------------------------------------------------------------
# interior points


def _loop_neighbours(sizes: NDArray[np.int64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """For loops stored one after another (sizes (L,)): the next and the previous index of each entry."""
    ends = np.cumsum(sizes)
    start = np.repeat(ends - sizes, sizes)
    local = np.arange(int(ends[-1])) - start
    size = np.repeat(sizes, sizes)
    return start + (local + 1) % size, start + (local - 1) % size


def _graded_points(
    polygon: shapely.Polygon, rings: list[NDArray[np.float64]], boundary_step: float, interior_step: float
) -> tuple[NDArray[np.float64], _Lattice, NDArray[np.int64], NDArray[np.float64]]:
    """Interior points: rows parallel to the boundary (P, 2), each row ``ROW_GROWTH`` times coarser
    than the one before up to ``interior_step``, and a hexagonal lattice at ``interior_step`` deeper in
    (the lattice, the numbers of the points it keeps, ascending, and those points (K, 2)).

    The first row starts from the boundary's own spacing there (its edges, smoothed), so that an outline
    with short edges among long ones still gets well-shaped triangles. Row 0 holds the apex of an
    equilateral triangle on every boundary edge; row k ≥ 1 samples, at its own spacing, the loops offset
    inward (mitred) by the row's depth. Rows are staggered by half a spacing, as in a hexagonal lattice,
    and end with the first row at which the finest part of the boundary reaches ``interior_step``.
    A row point nearer the boundary than 0.9 of its row's depth is past the middle of the shape (or in
    the swallowtail of an offset) and is dropped; where rows from two sides meet, the coarser of two
    points nearer than ``CLEARANCE`` spacings is dropped.

    The lattice (rows along x) keeps the points that lie a row's height deeper than the last row of
    their nearest boundary vertex, so it is as far from the rows as rows are from each other: the inside
    of a large sheet is one even grid of equilateral triangles, with no seam where rows from opposite
    sides would meet. Where rows reach further (their mitred corners in a concave bend), a lattice point
    nearer a row point than ``CLEARANCE`` lattice spacings is dropped.

    Parameters
    ----------
    polygon : shapely.Polygon
        The resampled outline (prepared).
    rings : list of (R_k, 2) float
        Its loops, the sheet on the left of each (outer loop positive, holes negative).
    boundary_step, interior_step : float
        The largest boundary edge and the spacing deep inside.
    """
    b = np.concatenate(rings)
    n_b = len(b)
    sizes = np.array([len(r) for r in rings], dtype=np.int64)
    ends = np.cumsum(sizes)
    nxt, prv = _loop_neighbours(sizes)
    edge = np.take(b, nxt, axis=0) - b
    length = np.sqrt(edge[:, 0] ** 2 + edge[:, 1] ** 2)
    normal = np.stack([-edge[:, 1], edge[:, 0]], axis=1) / length[:, None]  # toward the sheet
    n_prev = np.take(normal, prv, axis=0)
    # the mitre keeps an offset vertex at the offset distance from both of its edges' lines
    cos_turn = n_prev[:, 0] * normal[:, 0] + n_prev[:, 1] * normal[:, 1]
    miter = (n_prev + normal) / np.maximum(1.0 + cos_turn, 1e-12)[:, None]
    mlen = np.sqrt(miter[:, 0] ** 2 + miter[:, 1] ** 2)
    miter *= (np.minimum(mlen, MITER_LIMIT) / np.maximum(mlen, 1e-300))[:, None]
    # the boundary's spacing at each vertex, smoothed along the loop so that rows vary gently
    local = 0.5 * (length + length[prv])
    for _ in range(2):
        local = 0.25 * (local[prv] + 2.0 * local + local[nxt])
    local = np.minimum(local, boundary_step)

    # no point is deeper than the radius of a disc of the sheet's area
    max_depth = math.sqrt(polygon.area / math.pi)
    n_rows = 0
    finest = float(local.min())
    depth_finest = ROW_HEIGHT * finest
    while depth_finest < max_depth and finest < interior_step:
        n_rows += 1
        finest = min(interior_step, finest * ROW_GROWTH)
        depth_finest += ROW_HEIGHT * finest
    n_rows = max(n_rows, 1)
    grow = ROW_GROWTH ** np.arange(1, n_rows + 1)
    h = np.minimum(interior_step, local[None, :] * grow[:, None])  # (R, B): spacing of row r at vertex i
    depth = ROW_HEIGHT * (local[None, :] + np.cumsum(h, axis=0))  # (R, B)
    off = b[None, :, :] + depth[:, :, None] * miter[None, :, :]  # (R, B, 2): every row's offset loops
    seg = np.take(off, nxt, axis=1) - off
    seg_len = np.sqrt(seg[..., 0] ** 2 + seg[..., 1] ** 2)
    # spacings per segment, counted along all rows' loops laid end to end: one searchsorted samples
    # them all; a segment deeper than any point can be counts for nothing
    per_seg = seg_len / (0.5 * (h + h[:, nxt]))
    # a vertex's rows end with its first row at interior_step (the lattice takes over there)
    ended = np.zeros(h.shape, dtype=bool)
    ended[1:] = h[:-1] >= interior_step
    per_seg[ended | (depth > max_depth)] = 0.0
    flat_seg = per_seg.ravel()
    cum = np.cumsum(flat_seg)
    n_loops = len(sizes)
    group_end = cum.reshape(n_rows, n_b)[:, ends - 1].ravel()  # (R·L,): one group per row and loop
    group_len = group_end - np.concatenate([[0.0], group_end[:-1]])
    count = np.round(group_len).astype(np.int64)
    owner = np.repeat(np.arange(len(group_len)), count)
    k = ranges(np.zeros_like(count), count)
    row = owner // n_loops
    at = (group_end - group_len)[owner] + (k + 0.5 * (row % 2)) * (group_len / np.maximum(count, 1))[owner]
    j = np.minimum(np.searchsorted(cum, at, side="right"), len(cum) - 1)
    f = np.clip((at - (cum[j] - flat_seg[j])) / np.maximum(flat_seg[j], 1e-300), 0.0, 1.0)
    rows_xy = np.take(off.reshape(-1, 2), j, axis=0) + f[:, None] * np.take(seg.reshape(-1, 2), j, axis=0)
    jn = (j // n_b) * n_b + nxt[j % n_b]
    row_depth = (1.0 - f) * depth.ravel()[j] + f * depth.ravel()[jn]
    row_h = (1.0 - f) * h.ravel()[j] + f * h.ravel()[jn]

    apex_h = 0.5 * (local + local[nxt])
    apex = b + 0.5 * edge + ROW_HEIGHT * apex_h[:, None] * normal
    # the core: a lattice at interior_step, a row's height deeper than the last row of its nearest
    # boundary vertex, so that it keeps its clearance from the rows as the rows keep theirs
    last_depth = np.take(depth, ((~ended).sum(axis=0) - 1) * n_b + np.arange(n_b))
    core_need = last_depth + ROW_HEIGHT * interior_step
    lattice = _Lattice(polygon.bounds, float(core_need.min()), interior_step)
    core = lattice.points()
    n_rowed = n_b + len(rows_xy)
    pts = np.concatenate([apex, rows_xy, core])
    need = np.concatenate([0.9 * ROW_HEIGHT * apex_h, 0.9 * row_depth])
    bound = max(float(need.max()), float(core_need.max()))
    dist, nearest = cKDTree(b).query(pts, distance_upper_bound=bound)
    # lattice points beyond the bound have no nearest vertex (index n_b): they are deep enough
    need = np.concatenate([need, np.append(core_need, 0.0)[nearest[n_rowed:]]])
    keep = dist >= need
    near_ok = np.flatnonzero(keep)
    keep[near_ok] = shapely.contains_xy(polygon, pts[near_ok, 0], pts[near_ok, 1])
    core_ids = np.flatnonzero(keep[n_rowed:])
    core = np.take(core, core_ids, axis=0)
    # (a lattice point beyond the bound is at least that far)
    core_dist = np.minimum(np.take(dist[n_rowed:], core_ids), bound)
    keep = keep[:n_rowed]
    # no row point is further than this from its nearest boundary vertex (inf: some are beyond the bound)
    row_reach = float(np.max(dist[:n_rowed], where=keep, initial=0.0))
    pts = np.compress(keep, pts[:n_rowed], axis=0)
    spacing = np.concatenate([apex_h, row_h])[keep]
    rank = np.concatenate([np.zeros(n_b, dtype=np.int64), row + 1])[keep]
    if len(pts) == 0:
        return pts, lattice, core_ids, core
    # built for two queries: an unbalanced tree without shrunk node boxes builds fastest
    tree = cKDTree(pts, balanced_tree=False, compact_nodes=False)
    if len(core):
        # where a row comes nearer a lattice point than CLEARANCE lattice spacings (a row's mitred
        # corner in a concave bend reaches deeper than the last row of the lattice point's nearest
        # vertex), the row wins. A lattice point whose nearest boundary vertex is further than any
        # row point's by CLEARANCE spacings is that far from every row point (triangle inequality)
        clear = core_dist >= row_reach + CLEARANCE * interior_step
        test = np.flatnonzero(~clear)
        gap, _ = tree.query(np.take(core, test, axis=0), distance_upper_bound=CLEARANCE * interior_step)
        clear[test] = gap >= CLEARANCE * interior_step
        core_ids = np.compress(clear, core_ids)
        core = np.compress(clear, core, axis=0)
    pairs = tree.query_pairs(CLEARANCE * float(spacing.max()), output_type="ndarray")  # (Q, 2), i < j
    i, j = pairs[:, 0], pairs[:, 1]
    d = np.take(pts, i, axis=0) - np.take(pts, j, axis=0)
    d2 = d[:, 0] ** 2 + d[:, 1] ** 2
    near = d2 < (CLEARANCE * np.minimum(spacing[i], spacing[j])) ** 2
    i, j = i[near], j[near]
    # of two points too near, the one in the finer row wins (it fits the boundary); in a row, the first.
    # Where rows from several sides meet, a crowd of points is thinned one pair at a time, finest pairs
    # first and of those the nearest, then by index (never in the order the tree happened to find them),
    # skipping pairs whose loser or winner is gone already (the crowd may be any size)
    loser = np.where(rank[i] > rank[j], i, j)
    winner = np.where(loser == i, j, i)
    gone = np.zeros(len(pts), dtype=bool)
    for k in np.lexsort((j, i, d2[near], np.minimum(rank[i], rank[j]))).tolist():
        if not gone[winner[k]]:
            gone[loser[k]] = True
    return np.compress(~gone, pts, axis=0), lattice, core_ids, core


class _Lattice:
    """A hexagonal lattice of spacing ``step`` (rows along x, odd rows shifted half a spacing) over the
    box ``bounds`` shrunk by ``inset``, centred in it; its points and triangles are numbered row by row.

    Triangle slots: between rows r and r + 1, cell c (points c and c + 1 of each row) holds two
    triangles, slot ``2 (r (nx − 1) + c) + k``. In the skewed coordinates of that band, s along the row
    (a point's column number at both of its rows) and t ∈ [0, 1) across it, triangle k = 0 is the one
    with the cell's two points of row r and one of row r + 1.
    """

    def __init__(self, bounds: tuple[float, float, float, float], inset: float, step: float) -> None:
        x0, y0, x1, y1 = bounds[0] + inset, bounds[1] + inset, bounds[2] - inset, bounds[3] - inset
        self.step = step
        self.dy = ROW_HEIGHT * step
        self.nx = int((x1 - x0) / step) + 1 if x1 >= x0 and y1 >= y0 else 0
        self.ny = int((y1 - y0) / self.dy) + 1 if x1 >= x0 and y1 >= y0 else 0
        self.oy = 0.5 * (y0 + y1 - (self.ny - 1) * self.dy)
        self.ox = 0.5 * (x0 + x1 - (self.nx - 1) * step)

    def points(self) -> NDArray[np.float64]:
        """Every point (ny·nx, 2), row by row."""
        odd = np.arange(self.ny) % 2
        # rows staggered by half a spacing, a quarter each way
        x = self.ox + self.step * (np.arange(self.nx)[None, :] + 0.5 * odd[:, None] - 0.25)
        y = np.broadcast_to((self.oy + self.dy * np.arange(self.ny))[:, None], x.shape)
        return np.stack([x.ravel(), y.ravel()], axis=1)

    def triangles(self) -> NDArray[np.int64]:
        """Every triangle ((ny − 1)(nx − 1)·2, 3) by slot, as point numbers, each with a positive
        ``(b − a) × (c − a)``."""
        nx, ny = self.nx, self.ny
        if nx < 2 or ny < 2:
            return np.zeros((0, 3), dtype=np.int64)
        g = np.arange(ny * nx, dtype=np.int64).reshape(ny, nx)
        p00, p10, p01, p11 = g[:-1, :-1], g[:-1, 1:], g[1:, :-1], g[1:, 1:]
        out = np.empty((ny - 1, nx - 1, 2, 3), dtype=np.int64)
        out[:, :, 0, 0] = p00
        out[:, :, 0, 1] = p10
        out[:, :, 0, 2] = p01
        out[:, :, 1, 0] = p01
        out[:, :, 1, 1] = p10
        out[:, :, 1, 2] = p11
        # even bands: row r runs a quarter left, row r + 1 a quarter right; odd bands the other way
        out[1::2, :, 0, 2] = p11[1::2]
        out[1::2, :, 1, 1] = p00[1::2]
        return out.reshape(-1, 3)

    def border_edges(self, triangles: NDArray[np.int64]) -> NDArray[np.int64]:
        """The edges (E, 2) of these lattice triangles (T, 3) that only one of them has."""
        a = triangles.T.ravel()
        b = triangles[:, [1, 2, 0]].T.ravel()
        lo = np.minimum(a, b)
        hi = np.maximum(a, b)
        # each point owns three edges: to the next point of its row (0), and to the row above, the
        # nearer point on the left (1) and on the right (2)
        row = lo // self.nx
        col = lo - row * self.nx
        hrow = hi // self.nx
        key = 3 * lo + np.where(hrow == row, 0, (hi - hrow * self.nx) - col + 2 - (row & 1))
        once = np.bincount(key, minlength=3 * self.nx * self.ny) == 1
        keep = np.take(once, key)
        return np.stack([np.compress(keep, a), np.compress(keep, b)], axis=1)

    def slots(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.int64]:
        """The slot of the triangle holding each point, −1 outside the lattice's triangles."""
        fy = (y - self.oy) / self.dy
        band = np.floor(fy)
        t = fy - band
        odd = band % 2 == 1
        # skewed along the band: a point's column number at both of its rows
        s = (x - self.ox) / self.step + np.where(odd, 0.5 * t - 0.25, 0.25 - 0.5 * t)
        cell = np.floor(s)
        w = s - cell
        k = np.where(odd, w < t, w + t >= 1.0)
        slot = (2 * (band * (self.nx - 1) + cell) + k).astype(np.int64)
        ok = (band >= 0) & (band < self.ny - 1) & (cell >= 0) & (cell < self.nx - 1)
        return np.where(ok, slot, -1)


# --------------------------------------------------------------------------------------------------
# constrained Delaunay triangulation

# the key of an undirected edge (i, j), i < j, as one integer: indices stay far below 2**31
_KEY_BASE = np.int64(1) << np.int64(31)


def _edge_keys(edges: NDArray[np.int64]) -> NDArray[np.int64]:
    e = np.sort(edges, axis=1)
    return e[:, 0] * _KEY_BASE + e[:, 1]


def _loop_edges(loops: list[NDArray[np.int64]]) -> NDArray[np.int64]:
    starts = np.concatenate(loops)
    ends = np.concatenate([np.concatenate([loop[1:], loop[:1]]) for loop in loops])
    return np.stack([starts, ends], axis=1)


def _buffer(array: NDArray) -> Any:
    # pythoncdt reads any C-contiguous buffer; its stubs do not know ndarray is one
    return np.ascontiguousarray(array)


def _constrained_delaunay(
    points: NDArray[np.float64],
    loops: list[NDArray[np.int64]],
    chains: NDArray[np.int64],
    polygon: shapely.Polygon,
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Triangulate ``points`` keeping every loop edge and every ``chains`` edge; keep the triangles inside
    the region the loops bound.

    Chords (edges between two loop vertices that are not loop edges, chain edges included) are split,
    the new point appended to the points: after this no triangle has three loop corners.

    Parameters
    ----------
    points : (N, 2) float
        Loop vertices anywhere in the array; every other point lies strictly inside the polygon.
    loops : list of (L_k,) int
        The closed loops (outer loop and holes) as indices into ``points``, the sheet on the left of
        each in (x, y) (positive outer loop, negative holes).
    chains : (C, 2) int
        Further edges to keep (a fold line, the border of a lattice region), between points inside or
        on the loops.
    polygon : shapely.Polygon
        The region the loops bound, for the rare triangle with three loop corners and no loop edge.

    Returns
    -------
    points : (N', 2) float
        The input points, then the points that split chords.
    triangles : (M, 3) int64
        Triangles with positive signed area.
    """
    loop_edges = _loop_edges(loops)
    constraints = np.concatenate([loop_edges, chains.reshape(-1, 2)]).astype(np.uintc)
    # the next vertex along its loop, −1 off the loops: tells loop edges and their direction in O(1)
    nxt = np.full(len(points), -1, dtype=np.int64)
    nxt[loop_edges[:, 0]] = loop_edges[:, 1]
    cdt = pythoncdt.Triangulation(
        pythoncdt.VertexInsertionOrder.AUTO, pythoncdt.IntersectingConstraintEdges.NOT_ALLOWED, 0.0
    )
    try:
        cdt.insert_vertices(_buffer(points))
        cdt.insert_edges(_buffer(constraints))
    except Exception as exc:  # pythoncdt raises C++ error types of its own; say where it happened
        raise SheetError(f"constrained Delaunay triangulation of {len(points)} points failed: {exc}") from exc
    xy = np.asarray(points, dtype=np.float64)
    for chord_round in range(MAX_CHORD_ROUNDS + 1):
        # pythoncdt's vertices 0..2 are its super-triangle until the triangulation is finalised
        tri = cdt.triangles_array()["vertices"].astype(np.int64) - 3
        tri = np.compress((tri[:, 0] >= 0) & (tri[:, 1] >= 0) & (tri[:, 2] >= 0), tri, axis=0)
        on_loop = np.take(nxt, tri) >= 0
        # a triangle with a corner off the loops is inside: the constraints fence that corner in
        inside = ~(on_loop[:, 0] & on_loop[:, 1] & on_loop[:, 2])
        cand = np.flatnonzero(~inside)
        if len(cand):
            inside[cand] = _inside_by_loops(xy, np.take(tri, cand, axis=0), nxt, polygon)
        tri = np.compress(inside, tri, axis=0)
        on_loop = np.compress(inside, on_loop, axis=0)
        # sides (u, v) of inside triangles between loop vertices that are not loop edges, w the
        # triangle's third corner (column by column: numpy's column shuffles cost more)
        t0, t1, t2 = tri[:, 0], tri[:, 1], tri[:, 2]
        l0, l1, l2 = on_loop[:, 0], on_loop[:, 1], on_loop[:, 2]
        both = np.concatenate([l0 & l1, l1 & l2, l2 & l0])
        u = np.compress(both, np.concatenate([t0, t1, t2]))
        v = np.compress(both, np.concatenate([t1, t2, t0]))
        w = np.compress(both, np.concatenate([t2, t0, t1]))
        chord = (np.take(nxt, u) != v) & (np.take(nxt, v) != u)
        if not chord.any() or chord_round == MAX_CHORD_ROUNDS:
            break
        mid = _chord_splits(xy, u[chord], v[chord], w[chord])
        try:
            cdt.insert_vertices(_buffer(mid))
        except Exception as exc:
            raise SheetError(f"splitting {len(mid)} chords of the triangulation failed: {exc}") from exc
        xy = np.concatenate([xy, mid])
        nxt = np.concatenate([nxt, np.full(len(mid), -1, dtype=np.int64)])
    area = signed_areas(xy, tri)
    if not (area > 0).all():
        # pythoncdt winds triangles counter-clockwise in its (x, y) frame by exact predicates
        raise SheetError(f"constrained Delaunay triangulation: triangle {int(np.argmin(area))} has area {area.min():g}")
    return xy, tri


def _chord_splits(
    xy: NDArray[np.float64], u: NDArray[np.int64], v: NDArray[np.int64], w: NDArray[np.int64]
) -> NDArray[np.float64]:
    """One new point (C, 2) per chord, given each triangle side (u, v) that is a chord and the
    triangle's third corner w (a chord appears once per triangle beside it).

    The midpoint, which takes the chord out of the Delaunay triangulation; but where the triangle on
    one side is a sliver (three nearly collinear loop vertices), the midpoint may be a vertex already:
    then the point goes a third of the way from the midpoint toward the corner on the other side.
    """
    a, b, c = xy[u], xy[v], xy[w]
    ab = b - a
    twice_area = np.abs(_cross(ab[:, 0], ab[:, 1], c[:, 0] - a[:, 0], c[:, 1] - a[:, 1]))
    sliver = twice_area <= 1e-9 * (ab * ab).sum(axis=1)
    mid = 0.5 * (a + b)
    toward = mid + (c - mid) / 3.0
    key = np.minimum(u, v) * _KEY_BASE + np.maximum(u, v)
    # per chord, its sides ordered with the non-sliver triangle first
    order = np.lexsort((sliver, key))
    key, sliver, mid, toward = key[order], sliver[order], mid[order], toward[order]
    first = np.flatnonzero(np.diff(key, prepend=-1) != 0)
    has_sliver = np.maximum.reduceat(sliver.astype(np.int8), first) > 0
    return np.where(has_sliver[:, None], toward[first], mid[first])


def _inside_by_loops(
    xy: NDArray[np.float64], tri: NDArray[np.int64], nxt: NDArray[np.int64], polygon: shapely.Polygon
) -> NDArray[np.bool_]:
    """Which of these triangles (T, 3), all of whose corners are loop vertices, lie inside the sheet.

    The sheet is on the left (in x, y) of every directed loop edge and pythoncdt's triangles run
    counter-clockwise by exact predicates: a triangle that runs along a loop edge is inside, one that
    runs against it is outside. This holds for slivers of nearly collinear loop vertices, whose
    centroid is too near the loop to test; the rest (no loop edge) test their centroid.
    """
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    along = (nxt[a] == b) | (nxt[b] == c) | (nxt[c] == a)
    against = (nxt[b] == a) | (nxt[c] == b) | (nxt[a] == c)
    inside = along.copy()
    rest = np.flatnonzero(~along & ~against)
    if len(rest):
        inside[rest] = shapely.contains_xy(polygon, *_centroids(xy, np.take(tri, rest, axis=0)))
    return inside


def triangulate(outline: shapely.Polygon, boundary_step: float, interior_step: float | None = None) -> SheetMesh:
    """The boundary-aware triangulation of a silhouette (Yeh et al. §3).

    Every outline vertex is kept and every outline edge longer than ``boundary_step`` is split evenly, so
    the mesh covers the outline (the added points sit `DENT` of the coordinates toward the sheet, see
    `_resample`). Interior vertices lie in rows parallel to the boundary, the first at the boundary's
    spacing, each next ``ROW_GROWTH`` times coarser, up to ``interior_step``; deeper inside they form a
    hexagonal lattice at ``interior_step``. The triangulation is a
    constrained Delaunay triangulation of these points (pythoncdt): every edge off the outline is
    locally Delaunay, so the cotangent weights of interior edges are never negative. No triangle has
    three vertices on the boundary (see the module notes).

    An outline flattened from curves much finer than ``boundary_step`` keeps its fine vertices (the mesh
    never leaves the outline) and the mesh grows fine along them; simplify it first
    (``shapely.simplify``) for a coarser boundary.

    Parameters
    ----------
    outline : shapely.Polygon
        The silhouette in pixels, holes allowed; a MultiPolygon is refused (one sheet, one shape).
    boundary_step : float
        The longest boundary edge, in pixels.
    interior_step : float, optional
        The spacing of vertices deep inside, in pixels, at least ``boundary_step``; by default
        ``DEFAULT_INTERIOR_STEPS`` boundary steps.

    Returns
    -------
    SheetMesh
        Boundary vertices first (the outer loop from the outline's first vertex, then each hole from
        its first vertex), then interior vertices.

    Raises
    ------
    SheetError
        For an outline that is empty, not a Polygon, degenerate or invalid (self-intersecting: the
        message says where), and for steps that are not positive and finite.
    """
    step = _check_step("boundary_step", boundary_step)
    inner = DEFAULT_INTERIOR_STEPS * step if interior_step is None else _check_step("interior_step", interior_step)
    if inner < step:
        raise SheetError(
            f"interior_step {inner:g} is smaller than boundary_step {step:g}: the inside is the coarse part"
        )
    polygon = _check_outline(outline)
    if polygon.length / step > MAX_BOUNDARY_VERTICES:
        raise SheetError(
            f"boundary_step {step:g}: the outline is {polygon.length:.6g} px long, which would take more than "
            f"{MAX_BOUNDARY_VERTICES} boundary vertices"
        )
    x0, y0, x1, y1 = polygon.bounds
    tol = 1e-12 * math.hypot(x1 - x0, y1 - y0)
    dent = _dent(polygon.bounds)
    rings = [_resample(_ring_xy(polygon.exterior, True, tol), step, dent)]
    rings += [_resample(_ring_xy(hole, False, tol), step, dent) for hole in polygon.interiors]
    boundary_xy = np.concatenate(rings)
    _check_distinct(boundary_xy)
    sizes = np.array([len(r) for r in rings])
    loops = [np.arange(s - n, s, dtype=np.int64) for s, n in zip(np.cumsum(sizes), sizes)]
    shape = shapely.Polygon(rings[0], rings[1:])
    shapely.prepare(shape)
    rows, lattice, core_ids, core = _graded_points(shape, rings, step, inner)
    xy, tri = _triangulate_with_lattice(boundary_xy, rows, lattice, core_ids, core, loops, shape)
    return SheetMesh(xy, tri, loops[0], tuple(loops[1:]))


def _triangulate_with_lattice(
    boundary_xy: NDArray[np.float64],
    rows: NDArray[np.float64],
    lattice: _Lattice,
    core_ids: NDArray[np.int64],
    core: NDArray[np.float64],
    loops: list[NDArray[np.int64]],
    polygon: shapely.Polygon,
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The constrained Delaunay triangulation of the boundary, the rows and the lattice points kept
    (``core_ids``), with the lattice's own triangles taken as they are.

    A lattice triangle whose three points are kept is a triangle of the full triangulation: its
    circumcircle (radius step/√3) holds no other point, since no row point and no boundary vertex comes
    nearer a lattice point than ``CLEARANCE`` > 1/√3 of a step (`_graded_points`). So the lattice points
    all of whose six triangles are kept need not go through the triangulation: the rest is triangulated
    with the lattice region's border edges as constraints, the triangles it puts inside that region are
    dropped, and the lattice's triangles fill it. The result is the triangulation of all the points,
    for less of pythoncdt's insertion time. Vertices come out as boundary, rows, kept lattice points
    (in ``core_ids`` order), then any that split chords.
    """
    n_pre = len(boundary_xy) + len(rows)
    kept = np.zeros(lattice.nx * lattice.ny, dtype=bool)
    kept[core_ids] = True
    grid_tri = lattice.triangles()
    corner_kept = np.take(kept, grid_tri)
    whole = corner_kept[:, 0] & corner_kept[:, 1] & corner_kept[:, 2]
    whole_tri = np.compress(whole, grid_tri, axis=0)
    # lattice point number → its place among the kept ones
    place = np.full(len(kept), -1, dtype=np.int64)
    place[core_ids] = np.arange(len(core_ids))
    lat_tri = np.take(place, whole_tri)
    # a point with all six of its triangles whole is inside the lattice region; the others are on its
    # border, or stand alone
    count = np.bincount(lat_tri.ravel(), minlength=len(core_ids))
    outer = np.flatnonzero(count < 6)
    # the kept lattice point → its number in the triangulation's input
    number = np.full(len(core_ids), -1, dtype=np.int64)
    number[outer] = n_pre + np.arange(len(outer))
    border = np.take(number, np.take(place, lattice.border_edges(whole_tri)))
    points = np.concatenate([boundary_xy, rows, np.take(core, outer, axis=0)])
    xy, tri = _constrained_delaunay(points, loops, border, polygon)
    if len(lat_tri):
        # the triangles the triangulation put in the lattice region: all corners on its border, the
        # centroid in a whole lattice triangle
        on_region = np.zeros(len(xy), dtype=bool)
        on_region[np.take(number, np.flatnonzero(count))] = True
        corner_on = np.take(on_region, tri)
        cand = np.flatnonzero(corner_on[:, 0] & corner_on[:, 1] & corner_on[:, 2])
        slot = lattice.slots(*_centroids(xy, np.take(tri, cand, axis=0)))
        drop = np.zeros(len(tri), dtype=bool)
        drop[cand] = np.take(np.append(whole, False), slot)
        tri = np.compress(~drop, tri, axis=0)
    # back to the order boundary, rows, lattice, chord splits
    n_in = len(points)
    final = np.concatenate([np.arange(n_pre), n_pre + outer, len(core_ids) + np.arange(n_in, len(xy)) - len(outer)])
    out_xy = np.concatenate([points[:n_pre], core, xy[n_in:]])
    return out_xy, np.concatenate([np.take(final, tri), n_pre + lat_tri])


def _dent(bounds: tuple[float, float, float, float]) -> float:
    """How far new boundary points move toward the sheet (see `_resample`): DENT of the coordinates."""
    x0, y0, x1, y1 = bounds
    return DENT * (max(abs(x0), abs(y0), abs(x1), abs(y1)) + math.hypot(x1 - x0, y1 - y0))


def _check_distinct(xy: NDArray[np.float64]) -> None:
    # a hole may touch the outline (or another hole) at one point and still be a valid polygon; the
    # touching point would be two mesh vertices at one place
    order = np.lexsort((xy[:, 1], xy[:, 0]))
    s = np.take(xy, order, axis=0)
    same = (s[1:, 0] == s[:-1, 0]) & (s[1:, 1] == s[:-1, 1])
    if same.any():
        x, y = xy[order[int(np.argmax(same))]]
        raise SheetError(f"outline: two of its rings touch at ({x:g}, {y:g}); a sheet needs rings apart")


# --------------------------------------------------------------------------------------------------
# fold lines


def _point(name: str, value: ArrayLike) -> NDArray[np.float64]:
    p = np.asarray(value, dtype=np.float64)
    if p.shape != (2,) or not np.isfinite(p).all():
        raise SheetError(f"{name}: expected a finite point (x, y), found {value!r}")
    return p


def line_side(points: ArrayLike, p0: ArrayLike, p1: ArrayLike) -> NDArray[np.float64]:
    """The signed distance (P,) of each point from the line through p0 and p1, in pixels.

    Positive on the right-hand side of the direction p0 → p1 as seen on screen (y down): for a line
    running to the right, positive below it.
    """
    a = _point("p0", p0)
    b = _point("p1", p1)
    d = b - a
    length = float(np.hypot(d[0], d[1]))
    if length == 0.0:
        raise SheetError(f"fold line: p0 and p1 are the same point ({a[0]:g}, {a[1]:g})")
    u = d / length
    rel = np.asarray(points, dtype=np.float64).reshape(-1, 2) - a
    return u[0] * rel[:, 1] - u[1] * rel[:, 0]


def split_along_line(mesh: SheetMesh, p0: ArrayLike, p1: ArrayLike) -> tuple[SheetMesh, NDArray[np.int8]]:
    """Re-triangulate the mesh so that edges run along the part of the line through p0, p1 inside it.

    The line's crossings with the boundary become boundary vertices, inserted into their loop. Inside,
    the line gets vertices at the mesh's own spacing there: the lengths of the edges it crosses set the
    spacing, which grows from the boundary inward like the mesh. (Taking the crossings themselves would
    put line vertices arbitrarily near old vertices: slivers.) Near the line:

    - an interior vertex nearer the line than ``SNAP_TO_LINE`` of its shortest edge moves onto it and
      becomes one of the line's vertices;
    - a boundary crossing within ``SNAP_TO_LINE`` of an edge's length from a boundary vertex that lies
      on the straight line through its loop neighbours (as the vertices resampling added do) moves that
      vertex onto the crossing instead: the outline does not change.

    Then the whole mesh is triangulated again (constrained Delaunay) with the line's pieces inside the
    shape as constraints. Re-running the triangulation, rather than cutting the crossed triangles, keeps
    every other edge locally Delaunay, so triangle quality stays close to that of `triangulate`.

    Parameters
    ----------
    mesh : SheetMesh
    p0, p1 : (2,) float
        Two distinct points of the fold line, in pixels; the line extends past them both ways.

    Returns
    -------
    mesh : SheetMesh
        ``vertices[:N]`` are the old vertices in their order (those moved onto the line move by less than
        a quarter of an edge), the new ones follow; each loop starts at the same vertex as before.
    side : (N',) int8
        Per vertex: +1 on the right-hand side of p0 → p1 as seen on screen (see `line_side`), −1 on the
        left, 0 on the line. No triangle has corners on both sides.

    Raises
    ------
    SheetError
        When p0 and p1 coincide or are not finite, or the line misses the inside of the shape.
    """
    a = _point("p0", p0)
    b = _point("p1", p1)
    u = b - a
    length = float(np.hypot(u[0], u[1]))
    if length == 0.0:
        raise SheetError(f"fold line: p0 and p1 are the same point ({a[0]:g}, {a[1]:g})")
    u = u / length
    verts = np.array(mesh.vertices)
    n_old = len(verts)
    s = line_side(verts, a, b)
    t = (verts - a) @ u
    edges = mesh.edges()
    elen = np.linalg.norm(verts[edges[:, 1]] - verts[edges[:, 0]], axis=1)
    shortest = np.full(n_old, np.inf)
    np.minimum.at(shortest, edges[:, 0], elen)
    np.minimum.at(shortest, edges[:, 1], elen)
    # within a millionth of an edge is on the line already
    on = np.abs(s) <= 1e-6 * shortest
    polygon = mesh.outline()
    shapely.prepare(polygon)
    dent = _dent(polygon.bounds)
    target = a + t[:, None] * u  # each vertex's foot on the line

    snap = np.flatnonzero(~mesh.on_boundary & ~on & (np.abs(s) < SNAP_TO_LINE * shortest))
    # a vertex next to where the line leaves the shape stays put: its foot may be outside
    snap = snap[shapely.contains_xy(polygon, target[snap, 0], target[snap, 1])]
    verts[snap] = target[snap]
    on[snap] = True
    sign = np.sign(s)
    sign[on] = 0

    # crossings with the loops
    new_xy: list[NDArray[np.float64]] = []
    n_total = n_old
    loops: list[NDArray[np.int64]] = []
    for loop in mesh.loops:  # a pass per loop (a few), vectorised along it
        nxt = np.roll(loop, -1)
        prv = np.roll(loop, 1)
        k = np.flatnonzero(sign[loop] * sign[nxt] < 0)
        i, j = loop[k], nxt[k]
        f = s[i] / (s[i] - s[j])
        x = verts[i] + f[:, None] * (verts[j] - verts[i])
        # along the line a dent into the sheet, as `_resample` does for the points it adds
        edge = verts[j] - verts[i]
        into = (-edge[:, 1] * u[0] + edge[:, 0] * u[1]) / np.linalg.norm(edge, axis=1)
        x += (dent * np.sign(into) / np.maximum(np.abs(into), 1e-3))[:, None] * u
        # a vertex on the straight line through its neighbours can slide along it onto a near crossing
        straight = _collinear(verts[prv], verts[loop], verts[nxt])
        slide_i = (f < SNAP_TO_LINE) & straight[k]
        slide_j = ~slide_i & (f > 1.0 - SNAP_TO_LINE) & straight[(k + 1) % len(loop)]
        verts[i[slide_i]] = x[slide_i]
        verts[j[slide_j]] = x[slide_j]
        on[i[slide_i]] = True
        on[j[slide_j]] = True
        add = ~slide_i & ~slide_j
        new_xy.append(x[add])
        loops.append(np.insert(loop, k[add] + 1, n_total + np.arange(int(add.sum()))))
        n_total += int(add.sum())
    sign[on] = 0
    boundary_cross = np.concatenate(new_xy)
    n_bc = len(boundary_cross)

    # the crossings with the other edges tell the mesh's spacing along the line; points are laid at that
    # spacing between the fixed points (vertices on the line and boundary crossings)
    inner = ~np.isin(_edge_keys(edges), _edge_keys(mesh.loop_edges()))
    e = edges[inner & (sign[edges[:, 0]] * sign[edges[:, 1]] < 0)]
    i, j = e[:, 0], e[:, 1]
    f = s[i] / (s[i] - s[j])
    cross_t = ((verts[i] + f[:, None] * (verts[j] - verts[i])) - a) @ u
    cross_len = np.linalg.norm(verts[j] - verts[i], axis=1)

    on_idx = np.flatnonzero(on)
    fixed_ids = np.concatenate([on_idx, n_old + np.arange(n_bc)])
    fixed_t = np.concatenate([(verts[on_idx] - a) @ u, (boundary_cross - a) @ u])
    order = np.argsort(fixed_t, kind="stable")
    fixed_ids, fixed_t = fixed_ids[order], fixed_t[order]
    new_t = _resample_line(fixed_t, cross_t, cross_len)
    if len(new_t):
        # only the pieces inside the shape get points: a gap outside it (a concave shape) stays empty
        gap = np.clip(np.searchsorted(fixed_t, new_t) - 1, 0, len(fixed_t) - 2)
        gap_mid = a + (0.5 * (fixed_t[:-1] + fixed_t[1:]))[:, None] * u
        new_t = new_t[shapely.contains_xy(polygon, gap_mid[:, 0], gap_mid[:, 1])[gap]]
    line_pts = a + new_t[:, None] * u
    points = np.concatenate([verts, boundary_cross, line_pts])
    line_ids = np.concatenate([fixed_ids, n_old + n_bc + np.arange(len(line_pts))])
    line_ids = line_ids[np.argsort(np.concatenate([fixed_t, new_t]), kind="stable")]

    # between consecutive points on the line the segment is inside the shape or outside as a whole:
    # every boundary crossing is one of the points
    mid = 0.5 * (points[line_ids[:-1]] + points[line_ids[1:]])
    inside = shapely.contains_xy(polygon, mid[:, 0], mid[:, 1])
    chains = np.stack([line_ids[:-1], line_ids[1:]], axis=1)[inside]
    if len(chains) == 0:
        x0, y0, x1, y1 = polygon.bounds
        raise SheetError(
            f"fold line through ({a[0]:g}, {a[1]:g}) and ({b[0]:g}, {b[1]:g}) misses the inside of the shape "
            f"(bounds {x0:g}, {y0:g} to {x1:g}, {y1:g})"
        )
    xy, tri = _constrained_delaunay(points, loops, chains, polygon)
    on_line = np.zeros(len(xy), dtype=bool)
    on_line[line_ids] = True
    side = np.sign(line_side(xy, a, b)).astype(np.int8)
    # points that split a chord along the line lie on it too
    extra = np.arange(len(points), len(xy))
    scale = max(length, float(np.ptp(xy)))
    on_line[extra[np.abs(line_side(xy[extra], a, b)) <= 1e-9 * scale]] = True
    side[on_line] = 0
    return SheetMesh(xy, tri, loops[0], tuple(loops[1:])), side


def _resample_line(
    fixed_t: NDArray[np.float64], cross_t: NDArray[np.float64], cross_len: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Parameters (K,) of new points on the line between the sorted ``fixed_t``, spaced like the mesh.

    The spacing h(t) interpolates the lengths of the edges the line crosses (at ``cross_t``); each gap
    between fixed points gets round(∫ dt / h) pieces, placed at equal steps of that integral, so the
    points are dense near the boundary and sparse inside, as the mesh is.
    """
    if len(cross_t) == 0 or len(fixed_t) < 2:
        return np.zeros(0)
    order = np.argsort(cross_t)
    ct, ch = cross_t[order], cross_len[order]
    grid = np.union1d(fixed_t, ct)
    h = np.interp(grid, ct, ch)
    # trapezoids of 1/h: the number of mesh spacings from the first grid point
    count = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(grid) * (1.0 / h[:-1] + 1.0 / h[1:]))])
    at_fixed = np.interp(fixed_t, grid, count)
    span = np.diff(at_fixed)
    pieces = np.maximum(np.round(span), 1).astype(np.int64)
    owner = np.repeat(np.arange(len(span)), pieces - 1)
    k = np.arange(len(owner)) - np.repeat(np.cumsum(pieces - 1) - (pieces - 1), pieces - 1) + 1
    targets = at_fixed[owner] + span[owner] * k / pieces[owner]
    return np.interp(targets, count, grid)


def _collinear(prev: NDArray[np.float64], mid: NDArray[np.float64], nxt: NDArray[np.float64]) -> NDArray[np.bool_]:
    """(K,) bool: ``mid`` lies on the segment from ``prev`` to ``nxt`` (to rounding)."""
    d = nxt - prev
    m = mid - prev
    cross = _cross(d[:, 0], d[:, 1], m[:, 0], m[:, 1])
    dot = (d * m).sum(axis=1)
    length2 = (d * d).sum(axis=1)
    return (np.abs(cross) <= 1e-9 * length2) & (dot > 0) & (dot < length2)
