"""Rolling (Yeh et al. §4.1): the art clipped in the parameter space and mapped back onto the sheet.

The sheet's mesh carries two parameterisations of the same vertices: the front copy in u ∈ [0, 0.5] and
the back copy in u ∈ [0.5, 1], v ∈ [0, 1] for both (Fig. 3–4). The art of each side is carried once
from the rest mesh into its copy (`art_to_uv`): the front and back side by side make one *strip*. Rolling
slides a clipping window of width 0.5 along the strip and shows what is inside it on the sheet.

What is decided here:

- **The window.** ``roll_window(amount)`` is u ∈ [s, s + 0.5] with s = 0.5·amount: amount 0 shows the
  front only, amount 1 the back only, and in between the front leaves on the u = 0 side while the back
  comes in on the u = 0.5 side. The window reaches past v ∈ [0, 1] (−0.5..1.5): it clips in u only, so
  that art touching the top or bottom of the parameter rectangle is not clipped for nothing.
- **Window to sheet.** The window's content is laid on the sheet with its start on the sheet's u = 0
  side and its end on the u = 0.5 side: t = (u − s)/0.5 ∈ [0, 1] across the window, and the sheet's
  u′ = 0.5·t (`sheet_u`). The picture is the strip seen through the sliding window, stretched back onto
  the shape through the front copy of the mesh (`map_to_screen`). With a back copy uv_back = uv_front +
  (0.5, 0), amount 1 shows the back laid on the front's side (`twofold.sheet.art.mirrored`) exactly
  where it lies: the back seen through the paper, fitting the front's silhouette, which rolling never
  changes.
- **Cylinder.** An optional depth cue (Fig. 4, left and bottom right): within the window the strip runs
  over the visible half of a cylinder seen from the front, so t is placed where a point at angle π·t on
  the cylinder projects: u′ = 0.5·((1 − k)·t + k·(1 − cos πt)/2), with strength k ∈ [0, 1]. Content
  near the window's edges is compressed like the sides of a turning drum (du′/dt = 0.5·(1 − k) there),
  content in the middle stretched (0.5·(1 + k·(π/2 − 1))); u′ stays monotone, so nothing folds over.
- **Shading.** ShadingMap(u′) = 1 − 2(2u′ − 0.5)² on the sheet's u′ ∈ [0, 0.5] (`shading_map`): 1 in the
  middle, 0.5 at the edges. twofold's renderers paint flat vector fills, so the map is drawn as
  ``bands`` vertical bands of the sheet's parameter rectangle (`shading_bands`), each black with opacity
  strength·(1 − ShadingMap(u′)) at its middle, mapped through the mesh like the art and painted over it:
  black at opacity 1 − b over a colour c gives b·c, the map's brightness. The bands cover the parameter
  rectangle, which the mesh maps onto the sheet; `RollingArt` clips them further to where the window
  shows paint, so that the background in a card's rounded corners or beside a smaller back stays clean.
- **Clipping** is depth-first over the art's tree (`clip_tree`): a group or shape whose box lies inside
  the window is kept untouched, one whose box lies outside is dropped, and only shapes whose boxes
  straddle the window's edge are intersected with it, all in one vectorised shapely (GEOS) call — an
  exact polygon clipper standing in for Vatti's (GEOS's rectangle clipper for the roll window). The
  tree keeps its groups (Fig. 5, right). A clipped fill keeps its area and loses its stroke on the
  cut: its outline is clipped as lines.
- **Mapping** through a mesh (`MeshLocator`) is barycentric: each point is located in a triangle of one
  triangulation and the same weights are applied to the vertices' positions in the other. Points just
  outside the mesh (the silhouette's curve between mesh vertices, flattening error) snap to the closest
  point of the nearest triangle. Long segments are first split (`densify`) so that straight art edges
  follow the mesh's bends instead of cutting across triangles.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import cKDTree

from twofold.errors import SheetError
from twofold.evaluate.curves import straight_cubics
from twofold.frame import Drawable
from twofold.frame import drawable as make_drawable
from twofold.frame import with_points
from twofold.model.core import Style
from twofold.sheet.art import ArtItem, ArtNode, ArtShape, BBox, map_points, replace_points, tree_points
from twofold.sheet.mesh import TriangleGrid, barycentric_sum, ranges

__all__ = [
    "ClipStats",
    "MeshLocator",
    "PlacedArt",
    "RollingArt",
    "art_to_uv",
    "clip_tree",
    "densify",
    "map_to_screen",
    "place_drawables",
    "prefixed",
    "roll_window",
    "shading_bands",
    "shading_map",
    "sheet_u",
    "to_drawables",
    "window_to_sheet",
]

#: nearest triangles (by centroid) among which a point outside the mesh finds the closest
SNAP_CANDIDATES = 8
#: a box within this fraction of the window's size of its edge counts as inside or outside, not crossing:
#: interpolated uv lands on the parameter rectangle's edge only up to round-off
BOX_EPS = 1e-9
#: how far the roll window reaches past v ∈ [0, 1]
WINDOW_V_PAD = 0.5
DEFAULT_BANDS = 12
SHADE_COLOR = "#000000"
#: the roll locates every art point in the parameter mesh each frame: its grid's cells are this many
#: times finer than a mesh's own (`twofold.sheet.mesh.TriangleGrid`), built once per sheet (~15 ms at
#: the benchmark's size), and about 80% of points stop at their cell's first candidate instead of 47%
ROLL_GRID_FINENESS = 3.0


# ---------------------------------------------------------------------------------------------------
# point location in a triangle mesh


class MeshLocator:
    """Point location in any triangle mesh, and barycentric interpolation over it.

    vertices : (N, 2) float, triangles : (M, 3) int (any orientation). Degenerate triangles (no area) are
    never found. The search is the mesh's own grid (`twofold.sheet.mesh.TriangleGrid`); a point in no
    triangle (the silhouette's curve between mesh vertices, flattening error) snaps to the closest point
    of the nearest of the `SNAP_CANDIDATES` triangles whose centroids are nearest.
    """

    def __init__(self, vertices: ArrayLike, triangles: ArrayLike, fineness: float = 1.0) -> None:
        v = np.asarray(vertices, dtype=np.float64)
        t = np.asarray(triangles)
        if v.ndim != 2 or v.shape[1] != 2 or not np.isfinite(v).all():
            raise SheetError(f"mesh vertices: expected finite (N, 2) floats, found shape {v.shape}")
        if t.ndim != 2 or t.shape[1] != 3 or len(t) == 0 or not np.issubdtype(t.dtype, np.integer):
            raise SheetError(f"mesh triangles: expected (M, 3) integer indices, M ≥ 1, found {t.dtype} {t.shape}")
        if t.min() < 0 or t.max() >= len(v):
            raise SheetError(f"mesh triangles: indices {t.min()}..{t.max()} outside the {len(v)} vertices")
        t = t.astype(np.intp)
        self.vertices = v
        self.triangles = t
        p0 = v[t[:, 0]]
        e1, e2 = v[t[:, 1]] - p0, v[t[:, 2]] - p0
        det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
        span = float(np.ptp(v, axis=0).max()) or 1.0
        good = np.abs(det) > 1e-12 * span * span
        if not good.any():
            raise SheetError("mesh triangles: every triangle is degenerate (no area)")
        self._good = np.flatnonzero(good)
        self._grid = TriangleGrid(v, t[self._good].astype(np.int64), fineness)
        self._centroids = v[t].mean(axis=1)
        self._kd: cKDTree | None = None
        self._outline: Any = None

    def _bary(self, points: NDArray[np.float64], tri: NDArray[np.intp]) -> NDArray[np.float64]:
        a = self.vertices[self.triangles[tri, 0]]
        e1 = self.vertices[self.triangles[tri, 1]] - a
        e2 = self.vertices[self.triangles[tri, 2]] - a
        d = points - a
        det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
        l1 = (d[:, 0] * e2[:, 1] - d[:, 1] * e2[:, 0]) / det
        l2 = (e1[:, 0] * d[:, 1] - e1[:, 1] * d[:, 0]) / det
        return np.stack([1.0 - l1 - l2, l1, l2], axis=1)

    def locate(self, points: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """The triangle of each point and its barycentric weights there.

        points : (P, 2) float → triangle (P,) int, weights (P, 3) float, each row ≥ 0 and summing to 1.
        """
        p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if len(p) == 0:
            return np.full(0, -1, dtype=np.intp), np.zeros((0, 3))
        found, bary = self._grid.locate(p)
        tri = np.where(found >= 0, self._good[np.maximum(found, 0)], -1).astype(np.intp)
        lost = np.flatnonzero(tri < 0)
        if len(lost):
            tri[lost], bary[lost] = self._snap(p[lost])
        np.clip(bary, 0.0, 1.0, out=bary)
        bary /= (bary[:, 0] + bary[:, 1] + bary[:, 2])[:, None]
        return tri, bary

    def _snap(self, p: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """The closest point of the nearest triangle, for points in none: triangle and weights."""
        if self._kd is None:
            self._kd = cKDTree(self._centroids[self._good])
        k = min(SNAP_CANDIDATES, len(self._good))
        _, near = self._kd.query(p, k=k)
        cand = self._good[np.asarray(near).reshape(len(p), k)]  # (U, k)
        corners = self.vertices[self.triangles[cand]]  # (U, k, 3, 2)
        a, b = corners, np.roll(corners, -1, axis=2)
        ab = b - a
        q = p[:, None, None, :]
        s = np.einsum("uked,uked->uke", q - a, ab) / np.maximum(
            np.einsum("uked,uked->uke", ab, ab), 1e-300)
        closest = a + np.clip(s, 0.0, 1.0)[..., None] * ab  # on each edge of each candidate
        dist = np.einsum("uked,uked->uke", q - closest, q - closest)
        flat = dist.reshape(len(p), -1).argmin(axis=1)
        which, edge = flat // 3, flat % 3
        rows = np.arange(len(p))
        tri = cand[rows, which]
        point = closest[rows, which, edge]
        return tri, self._bary(point, tri)

    def interpolate(self, points: ArrayLike, values: ArrayLike) -> NDArray[np.float64]:
        """Per-vertex ``values`` (N, d) interpolated at ``points`` (P, 2): (P, d)."""
        vals = np.asarray(values, dtype=np.float64)
        if vals.shape[0] != len(self.vertices):
            raise SheetError(f"mesh values: {vals.shape[0]} rows for a mesh of {len(self.vertices)} vertices")
        tri, bary = self.locate(points)
        out = barycentric_sum(bary, np.take(self.triangles, tri, axis=0), vals.reshape(len(vals), -1))
        return out.reshape(len(tri), *vals.shape[1:])

    @property
    def outline(self) -> Any:
        """The area the mesh covers: the union of its triangles (shapely)."""
        if self._outline is None:
            self._outline = shapely.union_all(shapely.polygons(self.vertices[self.triangles[self._good]]))
        return self._outline

    @property
    def edge_length(self) -> float:
        """The median length of the mesh's edges."""
        v, t = self.vertices, self.triangles[self._good]
        edges = np.concatenate([v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 1]], v[t[:, 0]] - v[t[:, 2]]])
        return float(np.median(np.linalg.norm(edges, axis=1)))


# ---------------------------------------------------------------------------------------------------
# polylines: splitting long segments, and shapely results back to arrays


def _closed_flags(node: ArtNode) -> NDArray[np.bool_]:
    """Per polyline of `tree_points` (node): is it a ring?"""
    return node.packed[2]


def densify(node: ArtNode, max_segment: float) -> ArtNode:
    """``node`` with every segment longer than ``max_segment`` split into equal pieces no longer than it."""
    points, starts = tree_points(node)
    if len(points) == 0:
        return node
    closed = _closed_flags(node)
    counts = np.diff(starts)
    # a closed ring is a line back to its first point here, and loses that point again below
    first = starts[:-1][closed]
    coords = np.insert(points, starts[1:][closed], points[first], axis=0)
    lengths = counts + closed
    ids = np.repeat(np.arange(len(counts)), lengths)
    lines = shapely.segmentize(shapely.linestrings(coords, indices=ids), max_segment)
    dense, which = shapely.get_coordinates(lines, return_index=True)
    new_counts = np.bincount(which, minlength=len(counts))
    ends = np.cumsum(new_counts)
    keep = np.ones(len(dense), dtype=bool)
    keep[ends[closed] - 1] = False
    new_counts = new_counts - closed
    new_starts = np.zeros(len(counts) + 1, dtype=np.intp)
    np.cumsum(new_counts, out=new_starts[1:])
    return replace_points(node, dense[keep], new_starts)


def _rings_per_geometry(geoms: NDArray[Any]) -> list[list[NDArray[np.float64]]]:
    """The rings (exteriors and holes, last point dropped) of the polygons of each geometry."""
    out: list[list[NDArray[np.float64]]] = [[] for _ in range(len(geoms))]
    parts, owner = shapely.get_parts(geoms, return_index=True)
    polys = (shapely.get_type_id(parts) == 3) & ~shapely.is_empty(parts)
    parts, owner = parts[polys], owner[polys]
    if len(parts) == 0:
        return out
    rings, ring_part = shapely.get_rings(parts, return_index=True)
    coords, coord_ring = shapely.get_coordinates(rings, return_index=True)
    counts = np.bincount(coord_ring, minlength=len(rings))
    keep = np.ones(len(coords), dtype=bool)
    keep[np.cumsum(counts) - 1] = False  # the repeated first point
    for arr, o in zip(_views(coords[keep], counts - 1), owner[ring_part].tolist(), strict=True):
        if len(arr) >= 3:
            out[o].append(arr)
    return out


def _views(points: NDArray[np.float64], counts: NDArray[np.intp]) -> list[NDArray[np.float64]]:
    """``points`` cut into consecutive read-only pieces of ``counts`` rows."""
    points.setflags(write=False)
    ends = np.cumsum(counts).tolist()
    return [points[a:b] for a, b in zip([0, *ends[:-1]], ends, strict=True)]


def _lines_per_geometry(geoms: NDArray[Any]) -> list[list[NDArray[np.float64]]]:
    """The line strings of each geometry (points and polygons in it ignored)."""
    out: list[list[NDArray[np.float64]]] = [[] for _ in range(len(geoms))]
    parts, owner = shapely.get_parts(geoms, return_index=True)
    lines = np.isin(shapely.get_type_id(parts), (1, 2)) & ~shapely.is_empty(parts)
    parts, owner = parts[lines], owner[lines]
    if len(parts) == 0:
        return out
    coords, which = shapely.get_coordinates(parts, return_index=True)
    counts = np.bincount(which, minlength=len(parts))
    for arr, o in zip(_views(coords, counts), owner.tolist(), strict=True):
        if len(arr) >= 2:
            out[o].append(arr)
    return out


# ---------------------------------------------------------------------------------------------------
# hierarchical clipping


@dataclass
class ClipStats:
    """What one or more `clip_tree` calls did (counts add up over calls)."""

    #: shapes kept untouched because their box, or an ancestor's, lies inside the window
    shapes_inside: int = 0
    #: shapes dropped untouched because their box, or an ancestor's, lies outside
    shapes_outside: int = 0
    #: shapes intersected with the window
    shapes_clipped: int = 0
    #: of those, shapes with nothing left inside the window
    shapes_emptied: int = 0
    #: groups kept or dropped whole, without visiting what is below them
    nodes_inside: int = 0
    nodes_outside: int = 0


@dataclass
class _Open:
    """A group whose box straddles the window: its children, some still being clipped (ints)."""

    node: ArtNode
    parts: list[ArtItem | int | _Open] = field(default_factory=list)


def _is_box(window: Any) -> bool:
    x0, y0, x1, y1 = window.bounds
    return bool(window.geom_type == "Polygon" and not window.interiors
                and abs(window.area - (x1 - x0) * (y1 - y0)) <= 1e-12 * max((x1 - x0) * (y1 - y0), 1e-300))


def _box_sides(window: Any) -> Callable[[NDArray[np.float64]], NDArray[np.int8]]:
    """A function from boxes (K, 4) to, per box, 1 (inside ``window``), −1 (outside) or 0 (straddling
    its edge)."""
    wx0, wy0, wx1, wy1 = window.bounds
    ex, ey = BOX_EPS * max(wx1 - wx0, 1e-300), BOX_EPS * max(wy1 - wy0, 1e-300)
    if _is_box(window):
        def sides(b: NDArray[np.float64]) -> NDArray[np.int8]:
            x0, y0, x1, y1 = b.T
            outside = (x0 >= wx1 - ex) | (x1 <= wx0 + ex) | (y0 >= wy1 - ey) | (y1 <= wy0 + ey)
            inside = (x0 >= wx0 - ex) & (x1 <= wx1 + ex) & (y0 >= wy0 - ey) & (y1 <= wy1 + ey)
            return np.where(outside, -1, np.where(inside, 1, 0)).astype(np.int8)
        return sides
    shapely.prepare(window)

    def sides_polygon(b: NDArray[np.float64]) -> NDArray[np.int8]:
        x0, y0, x1, y1 = b.T
        out = np.full(len(b), -1, dtype=np.int8)
        near = np.flatnonzero((x0 <= x1) & (y0 <= y1) & (x0 <= wx1) & (x1 >= wx0) & (y0 <= wy1) & (y1 >= wy0))
        if len(near):
            rects = shapely.box(x0[near], y0[near], x1[near], y1[near])
            inside = shapely.contains(window, rects)
            out[near[inside]] = 1
            rest = ~inside
            out[near[rest]] = np.where(shapely.intersects(window, rects[rest]), 0, -1)
        return out
    return sides_polygon


def _clipper(window: Any) -> Any:
    """Geometries (array) → their parts inside ``window``, exactly; GEOS's rectangle clipper for a box.

    The rectangle clipper is several times faster than a general intersection; its result can be
    invalid in degenerate cases, and those few are clipped again by the general one.
    """
    if not _is_box(window):
        return lambda g: shapely.intersection(g, window)
    bounds = window.bounds

    def clip(g: NDArray[Any]) -> NDArray[Any]:
        out = shapely.clip_by_rect(g, *bounds)
        bad = ~shapely.is_valid(out)
        if bad.any():
            out[bad] = shapely.intersection(g[bad], window)
        return np.asarray(out)
    return clip


def _clip_shapes(shapes: Sequence[ArtShape], window: Any, max_segment: float | None,
                 stroke_outlines: bool = False) -> list[ArtItem | None]:
    """Each shape intersected with ``window``: fills as areas, strokes as lines; None where nothing is left.

    ``stroke_outlines``: strokes become the filled areas they paint (their lines widened by half the
    stroke width each way), clipped too, so that no stroke reaches past the window's edge; a shape with
    a fill and a stroke then becomes a group of the two.
    """
    clip = _clipper(window)
    fills = [i for i, s in enumerate(shapes) if s.filled]
    lines = [i for i, s in enumerate(shapes) if s.stroked]
    regions = clip(np.array([shapes[i].region for i in fills], dtype=object))
    if stroke_outlines and lines:
        return _clip_with_stroke_outlines(shapes, fills, lines, regions, clip, max_segment)
    # a ring's pieces that meet at its first point become one line again, so that its join is drawn
    strokes = shapely.line_merge(clip(np.array([shapes[i].linework for i in lines], dtype=object)))
    if max_segment is not None:
        # the window's cut edges are long: split them so that they follow the mesh's bends
        regions = shapely.segmentize(regions, max_segment)
        strokes = shapely.segmentize(strokes, max_segment)
    # each shape's box from its clipped area's and lines' boxes (NaN for nothing)
    box = np.full((len(shapes), 4), np.nan)
    if fills:
        box[fills] = shapely.bounds(regions)
    if lines:
        lb = shapely.bounds(strokes)
        box[lines, :2] = np.fmin(box[lines, :2], lb[:, :2])
        box[lines, 2:] = np.fmax(box[lines, 2:], lb[:, 2:])
    rings: list[list[NDArray[np.float64]]] = [[] for _ in shapes]
    opens: list[list[NDArray[np.float64]]] = [[] for _ in shapes]
    region_of: dict[int, Any] = {}
    for i, r, g in zip(fills, _rings_per_geometry(regions), regions, strict=True):
        rings[i], region_of[i] = r, g
    for i, o in zip(lines, _lines_per_geometry(strokes), strict=True):
        opens[i] = o
    out: list[ArtItem | None] = []
    for i, (s, b) in enumerate(zip(shapes, box.tolist(), strict=True)):
        if not rings[i] and not opens[i]:
            out.append(None)
            continue
        bbox: BBox = (b[0], b[1], b[2], b[3])
        out.append(ArtShape(s.id, tuple(rings[i]), s.style, "evenodd", tuple(opens[i]), False, bbox,
                            _region=region_of.get(i) if rings[i] else None))
    return out


def _clip_with_stroke_outlines(shapes: Sequence[ArtShape], fills: list[int], lines: list[int], regions: Any,
                               clip: Any, max_segment: float | None) -> list[ArtItem | None]:
    """`_clip_shapes` with strokes painted as clipped areas."""
    bands = clip(_stroke_areas([shapes[i] for i in lines]))
    if max_segment is not None:
        regions = shapely.segmentize(regions, max_segment)
        bands = shapely.segmentize(bands, max_segment)
    fill_of = dict(zip(fills, zip(regions, _rings_per_geometry(regions), strict=True), strict=True))
    band_of = dict(zip(lines, zip(bands, _rings_per_geometry(bands), strict=True), strict=True))
    out: list[ArtItem | None] = []
    for i, shape in enumerate(shapes):
        parts: list[ArtItem] = []
        if i in fill_of:
            g, rings = fill_of[i]
            if rings:
                parts.append(ArtShape(shape.id, tuple(rings), replace(shape.style, stroke=None), "evenodd", (),
                                      False, _region=g))
        if i in band_of:
            b, rings = band_of[i]
            if rings:
                style = replace(shape.style, fill=shape.style.stroke, stroke=None)
                parts.append(ArtShape(f"{shape.id}-stroke" if parts else shape.id, tuple(rings), style, "evenodd",
                                      (), False, _region=b))
        out.append(None if not parts else parts[0] if len(parts) == 1 else ArtNode(shape.id, tuple(parts)))
    return out


def _stroke_areas(shapes: Sequence[ArtShape]) -> NDArray[Any]:
    """The area each shape's stroke paints (its lines widened by half the stroke width each way), as an
    array of geometries; found once per shape (kept in its memo), for the clips of every frame."""
    areas = [s.memo.get("stroke area") for s in shapes]
    missing = [k for k, a in enumerate(areas) if a is None]
    if missing:
        widths = np.array([shapes[k].style.stroke_width for k in missing], dtype=np.float64)
        made = shapely.buffer(np.array([shapes[k].linework for k in missing], dtype=object), widths / 2.0,
                              quad_segs=4)
        for k, g in zip(missing, made.tolist(), strict=True):
            areas[k] = shapes[k].memo["stroke area"] = g
    out = np.empty(len(areas), dtype=object)
    out[:] = areas
    return out


def stroke_half_width(node: ArtNode) -> float:
    """Half the widest stroke below ``node`` (0 without strokes)."""
    return 0.5 * max((sh.style.stroke_width for sh in node.shapes() if sh.stroked), default=0.0)


def clip_tree(node: ArtNode, window: Any, *, stats: ClipStats | None = None,
              max_segment: float | None = None, stroke_outlines: bool = False,
              stroke_pad: float | None = None) -> ArtNode | None:
    """The art below ``node`` inside ``window`` (a shapely Polygon), groups kept; None if nothing is left.

    Depth first: a subtree whose box lies inside the window is kept as it is, one whose box lies outside
    is dropped, and only shapes whose own boxes straddle the window's edge are clipped (together, in one
    shapely call). Clipped shapes are filled even–odd and stroked along their clipped outlines only.
    ``max_segment`` splits the clipped shapes' longer segments (the cut edges). ``stats`` counts.
    ``stroke_outlines``: strokes that cross the window's edge become clipped filled areas (see
    `_clip_shapes`), and a box counts as inside only with half the widest stroke's width to spare
    (``stroke_pad``: that half width, when the caller knows it; else found here).
    """
    st = stats if stats is not None else ClipStats()
    pad = 0.0
    if stroke_outlines:
        pad = stroke_pad if stroke_pad is not None else stroke_half_width(node)
    sides: Callable[[NDArray[np.float64]], NDArray[np.int8]]
    if pad > 0.0:
        inner, outer = _box_sides(window.buffer(-pad, join_style="mitre")), _box_sides(window.buffer(pad))

        def padded(b: NDArray[np.float64]) -> NDArray[np.int8]:
            out = inner(b)
            rest = np.flatnonzero(out <= 0)
            if len(rest):
                out[rest] = np.where(outer(b[rest]) < 0, -1, 0)
            return out
        sides = padded
    else:
        sides = _box_sides(window)
    pending: list[ArtShape] = []

    def plan(item: ArtItem, where: int) -> ArtItem | int | _Open | None:
        if where != 0:
            inside = where > 0
            if isinstance(item, ArtShape):
                st.shapes_inside += inside
                st.shapes_outside += not inside
            else:
                st.nodes_inside += inside
                st.nodes_outside += not inside
                st.shapes_inside += item.shape_count if inside else 0
                st.shapes_outside += 0 if inside else item.shape_count
            return item if inside else None
        if isinstance(item, ArtShape):
            pending.append(item)
            return len(pending) - 1
        open_node = _Open(item)
        # the children's boxes classified at once
        for child, at in zip(item.children, sides(item.child_boxes).tolist(), strict=True):
            part = plan(child, at)
            if part is not None:
                open_node.parts.append(part)
        return open_node

    top = plan(node, int(sides(np.array([node.box], dtype=np.float64))[0]))
    clipped = _clip_shapes(pending, window, max_segment, stroke_outlines) if pending else []
    st.shapes_clipped += len(pending)
    st.shapes_emptied += sum(c is None for c in clipped)

    def build(part: ArtItem | int | _Open) -> ArtItem | None:
        if isinstance(part, int):
            return clipped[part]
        if isinstance(part, _Open):
            children = tuple(c for c in map(build, part.parts) if c is not None)
            return ArtNode(part.node.id, children) if children else None
        return part

    if top is None:
        return None
    out = build(top)
    if isinstance(out, ArtShape):
        return ArtNode(None, (out,))
    return out


# ---------------------------------------------------------------------------------------------------
# from the rest mesh to the strip, and from the window to the sheet and the screen


def _check_mesh_values(name: str, values: ArrayLike, n: int) -> NDArray[np.float64]:
    a = np.asarray(values, dtype=np.float64)
    if a.shape != (n, 2) or not np.isfinite(a).all():
        raise SheetError(f"{name}: expected finite ({n}, 2) floats, one row per mesh vertex, found shape {a.shape}")
    return a


def art_to_uv(node: ArtNode, xy: ArrayLike, uv: ArrayLike, triangles: ArrayLike, *,
              locator: MeshLocator | None = None, margin: float | None = None,
              max_segment: float | None = None) -> ArtNode | None:
    """The art carried from the rest mesh ``xy`` (N, 2) into the parameter space ``uv`` (N, 2).

    Art farther than ``margin`` (default: the median mesh edge) outside the mesh is clipped away first
    (back art that overhangs the front's silhouette); what remains outside snaps onto the mesh's edge.
    Segments longer than ``max_segment`` (default: the median mesh edge) are split before mapping, so that
    straight edges bend with the parameterisation. Every filled area is computed here, once, so that
    rolling does not.
    """
    loc = locator if locator is not None else MeshLocator(xy, triangles)
    uv_a = _check_mesh_values("uv", uv, len(loc.vertices))
    edge = loc.edge_length
    kept = clip_tree(node, loc.outline.buffer(edge if margin is None else margin))
    if kept is None:
        return None
    dense = densify(kept, edge if max_segment is None else max_segment)
    mapped = map_points(dense, lambda p: loc.interpolate(p, uv_a))
    for shape in mapped.shapes():
        if shape.filled:
            _ = shape.region  # rolling clips these areas: compute them now (winding rule, valid output)
        if shape.stroked:
            _ = shape.linework
    return mapped


def roll_window(amount: float) -> Any:
    """The clipping window for a roll of ``amount`` ∈ [0, 1]: u ∈ [s, s + 0.5] with s = 0.5·amount.

    v reaches past [0, 1] by `WINDOW_V_PAD`, since the window clips in u only.
    """
    a = _check_amount(amount)
    return shapely.box(0.5 * a, -WINDOW_V_PAD, 0.5 * a + 0.5, 1.0 + WINDOW_V_PAD)


def _check_amount(amount: float) -> float:
    a = float(amount)
    if not (math.isfinite(a) and 0.0 <= a <= 1.0):
        raise SheetError(f"roll amount {amount!r}: expected a number in 0..1 (0 the front, 1 the back)")
    return a


def _check_cylinder(cylinder: float) -> float:
    k = float(cylinder)
    if not (math.isfinite(k) and 0.0 <= k <= 1.0):
        raise SheetError(f"cylinder strength {cylinder!r}: expected a number in 0..1 (0 flat, 1 a full half drum)")
    return k


def sheet_u(u: ArrayLike, amount: float, cylinder: float = 0.0) -> NDArray[np.float64]:
    """Where strip parameter ``u`` inside the window of ``amount`` lies on the sheet: u′ ∈ [0, 0.5].

    t = (u − s)/0.5 with s = 0.5·amount, and u′ = 0.5·((1 − k)·t + k·(1 − cos πt)/2), k = ``cylinder``.
    """
    a, k = _check_amount(amount), _check_cylinder(cylinder)
    t = (np.asarray(u, dtype=np.float64) - 0.5 * a) / 0.5
    flat = t if k == 0.0 else (1.0 - k) * t + k * 0.5 * (1.0 - np.cos(np.pi * t))
    return np.asarray(0.5 * flat)


def window_to_sheet(node: ArtNode, amount: float, cylinder: float = 0.0) -> ArtNode:
    """Clipped strip art (`clip_tree` with `roll_window`) laid on the sheet's parameters u′ (`sheet_u`)."""
    a, k = _check_amount(amount), _check_cylinder(cylinder)
    return map_points(node, lambda p: np.stack([sheet_u(p[:, 0], a, k), p[:, 1]], axis=1))


def map_to_screen(node: ArtNode, uv_mesh: ArrayLike, screen_xy: ArrayLike, triangles: ArrayLike, *,
                  locator: MeshLocator | None = None) -> ArtNode:
    """Sheet art in the parameters ``uv_mesh`` (N, 2) carried to the mesh's ``screen_xy`` (N, 2).

    Every point of every shape is located at once in the uv triangulation (``locator``, if given, must be
    `MeshLocator` (uv_mesh, triangles)) and the screen positions of its triangle's corners are blended.
    """
    loc = locator if locator is not None else MeshLocator(uv_mesh, triangles)
    screen = _check_mesh_values("screen_xy", screen_xy, len(loc.vertices))
    return map_points(node, lambda p: loc.interpolate(p, screen))


def shading_map(u: ArrayLike) -> NDArray[np.float64]:
    """ShadingMap = 1 − 2(2u′ − 0.5)² at sheet parameters u′ ∈ [0, 0.5] (any shape): the brightness.

    1 in the middle of the sheet (u′ = 0.25), 0.5 at its sides (u′ = 0 and 0.5).
    """
    uu = np.asarray(u, dtype=np.float64)
    return np.asarray(1.0 - 2.0 * (2.0 * uu - 0.5) ** 2)


def shading_bands(count: int = DEFAULT_BANDS, strength: float = 1.0, max_segment: float | None = None) -> ArtNode:
    """The shading map as ``count`` vertical bands of the sheet's parameter rectangle [0, 0.5] × [0, 1].

    Band k is black with opacity strength·(1 − ShadingMap(u′ₖ)) at its middle u′ₖ; painted over the art
    (and mapped like it) it darkens by the map. Bands of opacity 0 are left out.
    """
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
        raise SheetError(f"shading bands {count!r}: expected a positive whole number")
    if not (math.isfinite(strength) and 0.0 <= strength <= 1.0):
        raise SheetError(f"shading strength {strength!r}: expected a number in 0..1")
    edges = np.linspace(0.0, 0.5, int(count) + 1)
    shade = strength * (1.0 - shading_map(0.5 * (edges[:-1] + edges[1:])))
    bands: list[ArtItem] = []
    for k in range(int(count)):
        if shade[k] <= 0.0:
            continue
        u0, u1 = edges[k], edges[k + 1]
        ring = np.array([[u0, 0.0], [u1, 0.0], [u1, 1.0], [u0, 1.0]])
        style = Style(fill=SHADE_COLOR, stroke=None, stroke_width=0.0, opacity=float(shade[k]))
        bands.append(ArtShape(f"shading-{k + 1}", (ring,), style, "nonzero", (), False))
    node = ArtNode("shading", tuple(bands))
    return densify(node, max_segment) if max_segment is not None and bands else node


def prefixed(node: ArtNode, prefix: str) -> ArtNode:
    """``node`` with ``prefix`` before every shape id (``"front/"``: ids stay unique across the sides)."""
    children: list[ArtItem] = [replace(c, id=prefix + c.id) if isinstance(c, ArtShape) else prefixed(c, prefix)
                               for c in node.children]
    return ArtNode(node.id, tuple(children), node.bbox, node.shape_count)


# ---------------------------------------------------------------------------------------------------
# drawables


def to_drawables(node: ArtNode, *, depth: float = 0.0, point_map: Callable[[NDArray[np.float64]],
                  NDArray[np.float64]] | None = None, prefix: str = "") -> list[Drawable]:
    """The shapes below ``node`` as `Drawable` s, in paint order: `place_drawables`, the objects made."""
    placed = place_drawables(node, depth=depth, point_map=point_map, prefix=prefix)
    return [] if placed is None else placed.drawables()


class PlacedArt:
    """Drawables of a side's art with every point placed, made into `Drawable` objects on request.

    templates : one `Drawable` per drawable, every field final but ``points``; points : their control
    points one after another, drawable k's at ``points[cuts[k]:ends[k]]``. A frame keeps these and makes
    the objects when a renderer first reads its drawables.
    """

    __slots__ = ("templates", "points", "cuts", "ends")

    def __init__(self, templates: list[Drawable], points: NDArray[np.float64], cuts: list[int],
                 ends: list[int]) -> None:
        self.templates, self.points, self.cuts, self.ends = templates, points, cuts, ends

    def drawables(self) -> list[Drawable]:
        placed = self.points
        return [with_points(t, placed[x:y]) for t, x, y in zip(self.templates, self.cuts, self.ends, strict=True)]


def place_drawables(node: ArtNode, *, depth: float = 0.0, point_map: Callable[[NDArray[np.float64]],
                    NDArray[np.float64]] | None = None, prefix: str = "") -> PlacedArt | None:
    """The shapes below ``node`` as drawables, in paint order, every point placed (None: no points):
    straight cubic segments, styles kept.

    A shape gives one closed drawable for its rings (fill, and stroke when ``stroke_rings``), and one open
    drawable for its stroked open paths, ``"<id>-stroke"`` when the shape has both, else ``"<id>"``. Ids
    are made unique with ``-2``, ``-3``… ``point_map`` moves every point first (one call, (P, 2) → (P, 2):
    what `map_points` does, without building a moved tree), and ``prefix`` goes before every id.

    Which drawables a node gives but for their points (ids, styles, subpaths, the polylines each draws)
    depends on the node alone: it is worked out once per node and per shape (`_layout`, kept in their
    ``memo``), so a tree clipped anew reuses it for every subtree and shape the clip left as they were.
    """
    points, starts = tree_points(node)
    if len(points) == 0:
        return None
    layout = _layout(node, prefix, depth)
    templates = layout.templates
    if layout.unique is None:
        ids = [t.stroke_id for t in templates]
        layout.unique = len(set(ids)) == len(ids)
    if not layout.unique:  # repeated SVG ids: renamed shape by shape in paint order
        namer = _Namer()
        templates = []
        for shape in node.all_shapes:
            templates += _shape_templates(shape, prefix, depth, namer)[0]
    if point_map is not None:
        moved = np.asarray(point_map(points), dtype=np.float64)
        if moved.shape != points.shape:
            raise SheetError(f"a point map returned shape {moved.shape} for points of shape {points.shape}")
        points = moved
    closed = _closed_flags(node)
    rows = straight_cubics(points, _next_points(node))
    # every polyline's rows laid end to end (closed: 3k; open: 3k + 1, the two after its last point
    # dropped); a drawable's polylines follow each other, so its rows are one stretch of them
    sizes = 3 * np.diff(starts) - 2 * (~closed)
    placed = rows.reshape(-1, 2)[ranges(3 * starts[:-1], 3 * starts[:-1] + sizes)]
    at = np.zeros(len(sizes) + 1, dtype=np.intp)
    np.cumsum(sizes, out=at[1:])
    return PlacedArt(templates, placed, at[layout.lo].tolist(), at[layout.hi].tolist())


@dataclass(eq=False)
class _Layout:
    """The drawables a node gives (`to_drawables`), but for their points.

    templates : one `Drawable` per drawable, every field final but ``points`` (empty).
    lo, hi : (D,) the range of the node's polylines (`tree_points` order) each drawable draws.
    n_polylines : the node's polyline count.
    unique : whether the ids are distinct, once checked (a layout put together from its subtrees'
        does not rename clashes; `to_drawables` checks the tree it is given).
    """

    templates: list[Drawable]
    lo: NDArray[np.intp]
    hi: NDArray[np.intp]
    n_polylines: int
    unique: bool | None = None


def _layout(node: ArtNode, prefix: str, depth: float) -> _Layout:
    key = ("drawables", prefix, depth)
    got: _Layout | None = node.memo.get(key)
    if got is not None:
        return got
    templates: list[Drawable] = []
    los: list[NDArray[np.intp]] = []
    his: list[NDArray[np.intp]] = []
    lo: list[int] = []  # a run of shapes' drawables, between groups
    hi: list[int] = []
    offset = 0
    for c in node.children:
        if isinstance(c, ArtNode):
            sub = _layout(c, prefix, depth)
            if lo:
                los.append(np.array(lo, dtype=np.intp))
                his.append(np.array(hi, dtype=np.intp))
                lo, hi = [], []
            templates += sub.templates
            los.append(sub.lo + offset)
            his.append(sub.hi + offset)
            offset += sub.n_polylines
            continue
        made = c.memo.get(key)
        if made is None:
            made = c.memo[key] = _shape_templates(c, prefix, depth, None)
        shown, spans, count = made
        if shown:
            templates += shown
            for x, y in spans:
                lo.append(offset + x)
                hi.append(offset + y)
        offset += count
    if lo or not los:
        los.append(np.array(lo, dtype=np.intp))
        his.append(np.array(hi, dtype=np.intp))
    got = node.memo[key] = _Layout(templates, np.concatenate(los), np.concatenate(his), offset)
    return got


def _next_points(node: ArtNode) -> NDArray[np.intp]:
    """Per point of `tree_points` (node), the next point of its polyline: a ring's last goes round to
    its first, an open polyline's last stays (kept in ``node.memo``)."""
    got = node.memo.get("next points")
    if got is None:
        _, starts, closed = node.packed
        got = np.arange(1, int(starts[-1]) + 1, dtype=np.intp)
        last = starts[1:] - 1
        got[last] = np.where(closed, starts[:-1], last)
        node.memo["next points"] = got
    return got


_NO_POINTS = np.zeros((0, 2))
_NO_POINTS.setflags(write=False)


class _Namer:
    """Ids made unique in the order they are asked for: a repeated one gets ``-2``, ``-3``…"""

    def __init__(self) -> None:
        self.used: dict[str, int] = {}

    def unique(self, name: str) -> str:
        used = self.used
        if name not in used:
            used[name] = 1
            return name
        k = used[name]
        while f"{name}-{k + 1}" in used:
            k += 1
        used[name] = k + 1
        used[f"{name}-{k + 1}"] = 1
        return f"{name}-{k + 1}"

    def fill(self, name: str) -> str:
        got = name if name not in self.used else self.unique(name)
        self.used.setdefault(got, 1)
        return got


_WITHOUT: dict[tuple[Style, str], Style] = {}


def _without(style: Style, part: str) -> Style:
    """``style`` with its ``"fill"`` or ``"stroke"`` set to None (kept for the next frames)."""
    got = _WITHOUT.get((style, part))
    if got is None:
        if len(_WITHOUT) > 4096:
            _WITHOUT.clear()
        got = _WITHOUT[(style, part)] = replace(style, fill=None) if part == "fill" else replace(style, stroke=None)
    return got


def _shape_templates(c: ArtShape, prefix: str, depth: float,
                     namer: _Namer | None) -> tuple[list[Drawable], list[tuple[int, int]], int]:
    """A shape's drawables but for their points, the range of its polylines each draws, and how many
    polylines it has."""
    nr, no = len(c.rings), len(c.open_paths)
    style = c.style
    sid = prefix + c.id
    fill_id: str | None = None
    out: list[Drawable] = []
    spans: list[tuple[int, int]] = []
    if nr and (style.fill is not None or (c.stroke_rings and style.stroke is not None)):
        shown = style if c.stroke_rings or style.stroke is None else _without(style, "stroke")
        subs = tuple(np.cumsum([3 * len(r) for r in c.rings[:-1]]).tolist()) if nr > 1 else ()
        fill_id = sid if namer is None else namer.fill(sid)
        out.append(make_drawable(fill_id, _NO_POINTS, True, shown, depth, sid, subs, c.fill_rule))
        spans.append((0, nr))
    if no and style.stroke is not None:
        subs = tuple(np.cumsum([3 * len(q) - 2 for q in c.open_paths[:-1]]).tolist()) if no > 1 else ()
        line_id = sid if fill_id is None else f"{fill_id}-stroke"
        if namer is not None:
            line_id = namer.unique(line_id)
        out.append(make_drawable(line_id, _NO_POINTS, False, _without(style, "fill"), depth, sid,
                                 subs))
        spans.append((nr, nr + no))
    return out, spans, nr + no


# ---------------------------------------------------------------------------------------------------
# the whole roll


class RollingArt:
    """A sheet's front and back art prepared for rolling: carried into the strip once, rolled per frame.

    front, back : the art of each side in the rest mesh's coordinates (the back laid on the front's side,
        `twofold.sheet.art.mirrored` and `~twofold.sheet.art.fit_back_to_front`).
    xy : (N, 2) rest positions; uv_front, uv_back : (N, 2) the front and back copies' parameters
        (u in [0, 0.5] and [0.5, 1]); triangles : (M, 3).
    Shape ids become ``"front/<id>"`` and ``"back/<id>"``.
    """

    def __init__(self, front: ArtNode, back: ArtNode | None, xy: ArrayLike, uv_front: ArrayLike,
                 uv_back: ArrayLike, triangles: ArrayLike) -> None:
        rest = MeshLocator(xy, triangles)
        uf = _check_mesh_values("uv_front", uv_front, len(rest.vertices))
        ub = _check_mesh_values("uv_back", uv_back, len(rest.vertices))
        for name, uv, lo in (("uv_front", uf, 0.0), ("uv_back", ub, 0.5)):
            if uv[:, 0].min() < lo - 1e-6 or uv[:, 0].max() > lo + 0.5 + 1e-6:
                raise SheetError(f"{name}: u runs {uv[:, 0].min():.6g}..{uv[:, 0].max():.6g}, expected "
                                 f"{lo:g}..{lo + 0.5:g} (front in 0..0.5, back in 0.5..1)")
        sides: list[ArtItem] = []
        for side, art, uv in (("front", front, uf), ("back", back, ub)):
            if art is None:
                continue
            carried = art_to_uv(prefixed(art, side + "/"), xy, uv, triangles, locator=rest)
            if carried is not None:
                sides.append(ArtNode(side, carried.children))
        self.strip = ArtNode("strip", tuple(sides))
        # located in every frame: a finer grid finds most points at their cell's first candidate
        self.sheet = MeshLocator(uf, triangles, fineness=ROLL_GRID_FINENESS)
        #: the longest a segment in the parameter space may be before it is split: the median uv edge
        self.max_segment = self.sheet.edge_length
        #: where the strip is painted (the union of its filled areas): shading darkens paint only, not
        #: the background that shows where neither side has art (a back smaller than the front)
        self.paper = shapely.segmentize(shapely.union_all([s.region for s in self.strip.shapes() if s.filled]),
                                        self.max_segment)

    def roll(self, amount: float, screen_xy: ArrayLike, *, cylinder: float = 0.0, shading: float = 0.0,
             bands: int = DEFAULT_BANDS, stats: ClipStats | None = None) -> ArtNode:
        """The sheet's art rolled by ``amount`` ∈ [0, 1], on the mesh posed at ``screen_xy`` (N, 2).

        cylinder : strength of the cylindrical depth cue (`sheet_u`); shading : strength of the shading
        bands painted over the art (0: none), clipped to where the window shows paint (`paper`).
        """
        a, k = _check_amount(amount), _check_cylinder(cylinder)
        screen = _check_mesh_values("screen_xy", screen_xy, len(self.sheet.vertices))
        clipped = clip_tree(self.strip, roll_window(a), stats=stats, max_segment=self.max_segment)
        children: list[ArtItem] = []
        if clipped is not None:
            def to_screen(p: NDArray[np.float64]) -> NDArray[np.float64]:
                return self.sheet.interpolate(np.stack([sheet_u(p[:, 0], a, k), p[:, 1]], axis=1), screen)
            children.append(map_points(clipped, to_screen))
        if shading > 0.0:
            shade = self._shading(a, k, shading, bands)
            if shade is not None:
                children.append(map_points(shade, lambda p: self.sheet.interpolate(p, screen)))
        return ArtNode("rolled", tuple(children))

    def roll_drawables(self, amount: float, screen_xy: ArrayLike, *, cylinder: float = 0.0,
                       shading: float = 0.0, bands: int = DEFAULT_BANDS) -> list[Drawable]:
        """`roll` as drawables, the points mapped on the way (no moved tree is built): the same picture."""
        return [d for p in self.roll_placed(amount, screen_xy, cylinder=cylinder, shading=shading, bands=bands)
                for d in p.drawables()]

    def roll_placed(self, amount: float, screen_xy: ArrayLike, *, cylinder: float = 0.0,
                    shading: float = 0.0, bands: int = DEFAULT_BANDS) -> list[PlacedArt]:
        """`roll_drawables` with every point placed, the drawable objects not made yet."""
        a, k = _check_amount(amount), _check_cylinder(cylinder)
        screen = _check_mesh_values("screen_xy", screen_xy, len(self.sheet.vertices))
        clipped = clip_tree(self.strip, roll_window(a), max_segment=self.max_segment)
        out: list[PlacedArt | None] = []
        if clipped is not None:
            out.append(place_drawables(clipped, point_map=lambda p: self.sheet.interpolate(
                np.stack([sheet_u(p[:, 0], a, k), p[:, 1]], axis=1), screen)))
        if shading > 0.0:
            shade = self._shading(a, k, shading, bands)
            if shade is not None:
                out.append(place_drawables(shade, point_map=lambda p: self.sheet.interpolate(p, screen)))
        return [p for p in out if p is not None]

    def _shading(self, amount: float, cylinder: float, strength: float, bands: int) -> ArtNode | None:
        """The shading bands in the sheet's parameters, clipped to the painted part of the window."""
        shade = shading_bands(bands, strength)
        painted = shapely.intersection(self.paper, roll_window(amount))
        if painted.is_empty or not shade.children:
            return None
        # u′ is monotone in u, so the moved area stays valid
        painted = shapely.transform(painted, lambda p: np.stack([sheet_u(p[:, 0], amount, cylinder), p[:, 1]], 1))
        return clip_tree(shade, painted, max_segment=self.max_segment)
