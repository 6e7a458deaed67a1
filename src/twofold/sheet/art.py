"""The artwork of a double-sided sheet: the front and back SVG read into a tree of flattened shapes.

A sheet (Yeh et al. §3) is one piece of paper with a picture on each side. Each side is read from an SVG
file into an `Art`: a tree of `ArtNode` groups (the SVG's ``<g>`` hierarchy, kept so that a clipper can
skip whole subtrees, §4.1 and Fig. 5) whose leaves are `ArtShape` s, each one painted element with its
outlines flattened to polylines. The front's filled shapes give the sheet its silhouette.

What is decided here:

- Shapes are read as the SVG importer reads them (`twofold.io.svg_import`): the same safe XML check,
  the same cubics (elliptical arcs turned into cubics in the element's own coordinates, *before* its
  transform, since svgelements gets arcs under a skew wrong), the same style (stroke width scaled by
  the transform, opacity times the groups' opacities). Coordinates are canvas pixels: the viewBox's
  user units with its top-left corner at (0, 0), y down.
- Cubics are flattened to polylines at ``tolerance`` pixels: each cubic gets the fewest equal parameter
  steps n for which the chord polygon stays within the tolerance, n = ⌈√(0.75·M / tolerance)⌉ with M
  the largest second difference of its control points (|B″| ≤ 6M, chord error ≤ |B″|/(8n²)). The samples
  are sampled by the one rule every flattener uses, `twofold.io.resample.sample_cubics`.
- A shape's filled area (`ArtShape.region`) follows its SVG ``fill-rule``, also for outlines that cross
  themselves: the rings are noded, and each face is kept when its winding number is non-zero (nonzero)
  or odd (evenodd). A ring that crosses itself is therefore filled as a browser fills it, not "repaired";
  a warning names the element, since the silhouette and the mesh see the filled area only.
- The silhouette is the union of the filled areas of the shapes that have a fill (strokes do not count:
  a stroke drawn on the outline spills half its width over the sheet's edge). It is one piece of paper
  without holes, because rolling maps the sheet onto a rectangle (§4.1), which needs a disk:

  * holes inside the union are filled, with a warning giving their count and largest area;
  * pieces closer than ``tolerance`` to each other (gaps left by flattening) are joined by a closing of
    that radius; if several pieces remain, the largest is kept and a warning lists the others, whose
    art then lies off the sheet;
  * a drawing without a closed filled shape is refused (`SheetError`).
- Open subpaths are filled as if closed when their shape has a fill, as SVG does; their stroke then stays
  open (the shape's stroke is carried by `ArtShape.open_paths`, ``stroke_rings=False``).
- ``<text>``, ``<image>`` and ``<use>`` are skipped with a warning (convert text to paths first).
- The back is drawn as seen from behind. `mirrored` lays it on the front's side of the paper (mirrored
  left to right about its silhouette's middle); `fit_back_to_front` then moves it, and if need be
  scales it, onto the front's silhouette, which stays the sheet's outline: it warns at each step.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any, Union

import numpy as np
import shapely
import svgelements as se
from numpy.typing import ArrayLike, NDArray

from twofold.errors import SheetError
from twofold.io.files import read_input
from twofold.io.resample import sample_cubics

# The importer's readers are private there; they are used, not copied, so that an SVG is read one way.
from twofold.io.svg_import import (
    _Element,
    _matrix,
    _opacity,
    _scan,
    _style,
    _subpaths,
    parse_scanned,
)
from twofold.model.core import Style

__all__ = [
    "Art",
    "ArtItem",
    "ArtNode",
    "ArtShape",
    "BBox",
    "EMPTY_BBOX",
    "fill_region",
    "fit_back_to_front",
    "flatten_cubics",
    "map_points",
    "mirrored",
    "read_art",
    "replace_points",
    "silhouette_iou",
    "tree_points",
]

#: (x_min, y_min, x_max, y_max)
BBox = tuple[float, float, float, float]
#: the box of nothing: outside every window
EMPTY_BBOX: BBox = (math.inf, math.inf, -math.inf, -math.inf)
#: most steps one cubic is flattened into (a cubic of 10^5 pixels at the default tolerance)
MAX_STEPS_PER_CUBIC = 1024
#: below this IoU the back's silhouette is fitted onto the front's (`fit_back_to_front`)
MIN_IOU = 0.98

FillRule = str  # "nonzero" or "evenodd"


def _frozen(arrays: Sequence[ArrayLike]) -> tuple[NDArray[np.float64], ...]:
    """Read-only float arrays: read-only ones as they are (views of one array, on the hot path), others
    copied, so that a caller's array is never frozen or shared."""
    out = []
    for a in arrays:
        if not (isinstance(a, np.ndarray) and a.dtype == np.float64 and not a.flags.writeable):
            a = np.array(a, dtype=np.float64)
            a.setflags(write=False)
        out.append(a)
    return tuple(out)


def _bbox_of(arrays: Sequence[NDArray[np.float64]]) -> BBox:
    if not arrays:
        return EMPTY_BBOX
    a = arrays[0] if len(arrays) == 1 else np.concatenate(arrays)
    x0, y0 = a.min(axis=0).tolist()
    x1, y1 = a.max(axis=0).tolist()
    return (x0, y0, x1, y1)


def _union_bbox(boxes: Sequence[BBox]) -> BBox:
    if not boxes:
        return EMPTY_BBOX
    x0, y0, x1, y1 = zip(*boxes, strict=True)
    return (min(x0), min(y0), max(x1), max(y1))


@dataclass(frozen=True, eq=False)
class ArtShape:
    """One painted element of a side's art, flattened.

    rings : tuple of (P, 2) float
        Closed polylines (the last point is not repeated), filled under ``fill_rule`` with
        ``style.fill``, and stroked with ``style.stroke`` when ``stroke_rings``.
    open_paths : tuple of (Q, 2) float
        Polylines that are only stroked, never filled (lines, open subpaths, pieces of clipped outlines).
    stroke_rings : bool
        Whether the rings are also the stroke. False after clipping (the window's cut edges are not
        outlines) and for filled open subpaths; the stroke is then ``open_paths`` alone.
    bbox : (x_min, y_min, x_max, y_max) of every point; computed when not given.
    region : the filled area as a valid shapely geometry, if its maker knows it; else computed from the
        rings on first use (`fill_region`).
    """

    id: str
    rings: tuple[NDArray[np.float64], ...]
    style: Style
    fill_rule: FillRule = "nonzero"
    open_paths: tuple[NDArray[np.float64], ...] = ()
    stroke_rings: bool = True
    bbox: BBox | None = None
    _region: Any = field(default=None, repr=False)
    _linework: Any = field(default=None, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "rings", _frozen(self.rings))
        object.__setattr__(self, "open_paths", _frozen(self.open_paths))
        if self.bbox is None:
            object.__setattr__(self, "bbox", _bbox_of((*self.rings, *self.open_paths)))

    @property
    def box(self) -> BBox:
        """``bbox``, never None."""
        assert self.bbox is not None
        return self.bbox

    @property
    def region(self) -> Any:
        """The filled area (rings under the fill rule): a valid shapely Polygon or MultiPolygon."""
        if self._region is None:
            object.__setattr__(self, "_region", fill_region(self.rings, self.fill_rule))
        return self._region

    @property
    def linework(self) -> Any:
        """What the stroke draws, as one shapely MultiLineString: the rings (closed) when
        ``stroke_rings``, and the open paths."""
        if self._linework is None:
            lines = [np.concatenate([r, r[:1]]) for r in self.rings] if self.stroke_rings else []
            lines += [p for p in self.open_paths if len(p) >= 2]
            object.__setattr__(self, "_linework", shapely.MultiLineString(lines) if lines
                               else shapely.MultiLineString())
        return self._linework

    @property
    def filled(self) -> bool:
        """Whether this shape paints an area."""
        return self.style.fill is not None and bool(self.rings)

    @property
    def stroked(self) -> bool:
        """Whether this shape paints a line."""
        return self.style.stroke is not None and (bool(self.open_paths) or (self.stroke_rings and bool(self.rings)))

    @cached_property
    def memo(self) -> dict[Any, Any]:
        """What other modules derive from this shape, kept while it lives (see `ArtNode.memo`)."""
        return {}

    @cached_property
    def polylines(self) -> tuple[list[NDArray[np.float64]], list[int], list[bool]]:
        """Its rings, then its open paths; their point counts; whether each is a ring (for `ArtNode.packed`)."""
        lines = [*self.rings, *self.open_paths]
        return lines, [len(a) for a in lines], [True] * len(self.rings) + [False] * len(self.open_paths)

    @property
    def segment_count(self) -> int:
        """Line segments of its polylines (a ring of P points has P)."""
        return sum(len(r) for r in self.rings) + sum(max(len(p) - 1, 0) for p in self.open_paths)


@dataclass(frozen=True, eq=False)
class ArtNode:
    """A group of the art: children in paint order (back to front), and the box around all of them.

    bbox : (x_min, y_min, x_max, y_max) of every point below; `EMPTY_BBOX` for an empty group.
    shape_count : how many shapes lie below (for counting what a clipper skipped).
    """

    id: str | None
    children: tuple[ArtNode | ArtShape, ...]
    bbox: BBox | None = None
    shape_count: int = field(default=-1)

    def __post_init__(self) -> None:
        object.__setattr__(self, "children", tuple(self.children))
        if self.bbox is None:
            object.__setattr__(self, "bbox", _union_bbox([c.box for c in self.children]))
        if self.shape_count < 0:
            object.__setattr__(self, "shape_count", sum(1 if isinstance(c, ArtShape) else c.shape_count
                                                        for c in self.children))

    @property
    def box(self) -> BBox:
        """``bbox``, never None."""
        assert self.bbox is not None
        return self.bbox

    def shapes(self) -> Iterator[ArtShape]:
        """Every shape below, in paint order."""
        return iter(self.all_shapes)

    @cached_property
    def packed(self) -> tuple[NDArray[np.float64], NDArray[np.intp], NDArray[np.bool_]]:
        """Every polyline below in paint order, packed (found once; read-only): points (P, 2), where each
        polyline starts (K + 1,), and whether each is a ring (K,). See `tree_points`."""
        pieces: list[NDArray[np.float64]] = []
        counts: list[NDArray[np.intp]] = []
        rings: list[NDArray[np.bool_]] = []
        run_counts: list[int] = []  # a run of shapes, between groups
        run_rings: list[bool] = []
        for c in self.children:
            if isinstance(c, ArtShape):
                lines, line_sizes, line_rings = c.polylines
                pieces += lines
                run_counts += line_sizes
                run_rings += line_rings
            else:
                if run_counts:
                    counts.append(np.array(run_counts, dtype=np.intp))
                    rings.append(np.array(run_rings, dtype=bool))
                    run_counts, run_rings = [], []
                pts, starts, closed = c.packed
                pieces.append(pts)
                counts.append(np.diff(starts))
                rings.append(closed)
        counts.append(np.array(run_counts, dtype=np.intp))
        rings.append(np.array(run_rings, dtype=bool))
        points = np.concatenate(pieces) if pieces else np.zeros((0, 2))
        sizes = np.concatenate(counts)
        starts = np.zeros(len(sizes) + 1, dtype=np.intp)
        np.cumsum(sizes, out=starts[1:])
        flags = np.concatenate(rings)
        for a in (points, starts, flags):
            a.setflags(write=False)
        return points, starts, flags

    @cached_property
    def all_shapes(self) -> tuple[ArtShape, ...]:
        """Every shape below, in paint order (found once: the node never changes)."""
        out: list[ArtShape] = []
        for c in self.children:
            if isinstance(c, ArtShape):
                out.append(c)
            else:
                out.extend(c.all_shapes)
        return tuple(out)

    @cached_property
    def child_boxes(self) -> NDArray[np.float64]:
        """The boxes of its children, (K, 4) (found once; read-only)."""
        boxes = np.array([c.box for c in self.children], dtype=np.float64).reshape(-1, 4)
        boxes.setflags(write=False)
        return boxes

    @cached_property
    def memo(self) -> dict[Any, Any]:
        """What other modules derive from this node, kept while it lives (the node never changes): e.g.
        how `twofold.sheet.clip.to_drawables` lays out its drawables."""
        return {}

    def nodes(self) -> Iterator[ArtNode]:
        """This node and every group below it, depth first."""
        yield self
        for c in self.children:
            if isinstance(c, ArtNode):
                yield from c.nodes()

    @property
    def segment_count(self) -> int:
        """Line segments of every shape below."""
        return sum(s.segment_count for s in self.shapes())


ArtItem = Union[ArtNode, ArtShape]


@dataclass(frozen=True, eq=False)
class Art:
    """One side of a sheet, read from SVG.

    root : the document's tree of groups and shapes, in canvas pixels.
    width, height : the canvas (the viewBox's size, or the width and height when there is none).
    silhouette : shapely Polygon, one piece without holes: the union of the filled shapes.
    source : the file it was read from (or ``"SVG text"``).
    warnings : what was skipped or changed while reading, each naming the file and the element.
    """

    root: ArtNode
    width: float
    height: float
    silhouette: Any
    source: str = "SVG text"
    warnings: tuple[str, ...] = ()


# ---------------------------------------------------------------------------------------------------
# kernels: flattening, filled areas, mapping points of a whole tree at once


def flatten_cubics(points: ArrayLike, closed: bool, tolerance: float) -> NDArray[np.float64]:
    """A cubic Bézier control polygon as a polyline within ``tolerance`` of the curve.

    points : (3S, 2) closed or (3S + 1, 2) open, in the layout of `twofold.frame.Drawable`
    → (P, 2): a closed ring without its last point repeated, or an open polyline with both ends.
    Consecutive repeated points are dropped.
    """
    pts = np.asarray(points, dtype=np.float64)
    ring = np.concatenate([pts, pts[:1]]) if closed else pts
    segs = (len(ring) - 1) // 3
    if segs <= 0:
        return ring[:1].copy()
    ctrl = ring[3 * np.arange(segs)[:, None] + np.arange(4)]  # (S, 4, 2)
    second = np.maximum(np.linalg.norm(ctrl[:, 0] - 2 * ctrl[:, 1] + ctrl[:, 2], axis=1),
                        np.linalg.norm(ctrl[:, 1] - 2 * ctrl[:, 2] + ctrl[:, 3], axis=1))
    # the chord of a cubic sampled in n equal steps is within 0.75·M/n² of it (M its largest second difference)
    steps = np.clip(np.ceil(np.sqrt(0.75 * second / tolerance)), 1, MAX_STEPS_PER_CUBIC).astype(np.intp)
    out = sample_cubics(pts, closed, steps)
    keep = np.ones(len(out), dtype=bool)
    keep[1:] = np.any(out[1:] != out[:-1], axis=1)
    out = out[keep]
    if closed and len(out) > 1 and np.array_equal(out[0], out[-1]):
        out = out[:-1]
    return out


def _winding_numbers(points: NDArray[np.float64], rings: Sequence[NDArray[np.float64]]) -> NDArray[np.intp]:
    """Winding number of each point (F, 2) around the closed rings together: (F,) int."""
    a = np.concatenate(rings)
    b = np.concatenate([np.roll(r, -1, axis=0) for r in rings])
    out = np.zeros(len(points), dtype=np.intp)
    chunk = max(1, 4_000_000 // max(len(a), 1))  # bounds the (F, E) temporaries
    for i in range(0, len(points), chunk):
        p = points[i:i + chunk, None, :]
        cross = (b[:, 0] - a[:, 0]) * (p[..., 1] - a[:, 1]) - (p[..., 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
        up = (a[:, 1] <= p[..., 1]) & (b[:, 1] > p[..., 1]) & (cross > 0)
        down = (b[:, 1] <= p[..., 1]) & (a[:, 1] > p[..., 1]) & (cross < 0)
        out[i:i + chunk] = up.sum(axis=1) - down.sum(axis=1)
    return out


def fill_region(rings: Sequence[NDArray[np.float64]], fill_rule: FillRule = "nonzero") -> Any:
    """The area that closed ``rings`` fill under an SVG fill rule, as one valid shapely geometry.

    rings : (P, 2) float each, last point not repeated. Rings may cross themselves and each other: the
    rings are noded, and each face of the arrangement is kept when its winding number is non-zero
    (``"nonzero"``) or odd (``"evenodd"``).
    """
    rings = [r for r in rings if len(r) >= 3]
    if not rings:
        return shapely.Polygon()
    if len(rings) == 1:
        poly = shapely.Polygon(rings[0])
        if poly.is_valid:
            return poly
    lines = shapely.MultiLineString([np.concatenate([r, r[:1]]) for r in rings])
    noded = shapely.union_all(shapely.get_parts(lines))  # splits the rings where they cross
    faces = shapely.get_parts(shapely.polygonize(shapely.get_parts(noded)))
    if len(faces) == 0:
        return shapely.Polygon()
    probes = shapely.get_coordinates(shapely.point_on_surface(faces))
    winding = _winding_numbers(probes, rings)
    keep = winding % 2 != 0 if fill_rule == "evenodd" else winding != 0
    if not keep.any():
        return shapely.Polygon()
    return shapely.union_all(faces[keep])


def _moved_shape(like: ArtShape, rings: tuple[NDArray[np.float64], ...], open_paths: tuple[NDArray[np.float64], ...],
                 style: Style, bbox: BBox) -> ArtShape:
    """``like`` with new polylines: read-only float arrays and their box, made by `replace_points`.

    Rolling moves every visible shape every frame; skipping the checks and copies of ``__init__`` for
    arrays made here keeps that off the frame time. Every field of `ArtShape` is set.
    """
    shape = object.__new__(ArtShape)
    shape.__dict__.update(id=like.id, rings=rings, style=style, fill_rule=like.fill_rule, open_paths=open_paths,
                          stroke_rings=like.stroke_rings, bbox=bbox, _region=None, _linework=None)
    return shape


def _with_arrays(node: ArtNode, arrays: list[NDArray[np.float64]], boxes: list[BBox],
                 style: Callable[[Style], Style] | None, at: list[int]) -> ArtNode:
    """``node`` rebuilt with its polylines taken in order from ``arrays`` (and boxes per shape).

    ``at`` holds the next polyline's and the next shape's index (a cursor shared by the recursion).
    """
    children: list[ArtItem] = []
    for c in node.children:
        if isinstance(c, ArtShape):
            k, n = at[0], len(c.rings)
            m = n + len(c.open_paths)
            children.append(_moved_shape(c, tuple(arrays[k:k + n]), tuple(arrays[k + n:k + m]),
                                         style(c.style) if style else c.style, boxes[at[1]]))
            at[0] += m
            at[1] += 1
        else:
            children.append(_with_arrays(c, arrays, boxes, style, at))
    return ArtNode(node.id, tuple(children), shape_count=node.shape_count)


def tree_points(node: ArtNode) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """Every point of every polyline below ``node`` in paint order, and where each polyline starts.

    → points (P, 2), starts (K + 1,): polyline k is ``points[starts[k]:starts[k + 1]]``.
    """
    points, starts, _ = node.packed
    return points, starts


def _shape_boxes(node: ArtNode, points: NDArray[np.float64], starts: NDArray[np.intp]) -> list[BBox]:
    """The box of each shape below ``node``, from its polylines' points, vectorised."""
    counts: list[int] = [len(s.rings) + len(s.open_paths) for s in node.shapes()]
    if len(points) == 0:
        return [EMPTY_BBOX] * len(counts)
    first = starts[:-1]
    lo = np.stack([np.minimum.reduceat(points[:, 0], first), np.minimum.reduceat(points[:, 1], first)], axis=1)
    hi = np.stack([np.maximum.reduceat(points[:, 0], first), np.maximum.reduceat(points[:, 1], first)], axis=1)
    shape_first = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.intp)
    has = np.asarray(counts) > 0
    slo = np.full((len(counts), 2), np.inf)
    shi = np.full((len(counts), 2), -np.inf)
    if has.any():
        slo[has] = np.minimum.reduceat(lo, shape_first[has], axis=0)
        shi[has] = np.maximum.reduceat(hi, shape_first[has], axis=0)
    return [tuple(b) for b in np.concatenate([slo, shi], axis=1).tolist()]  # type: ignore[misc]


def map_points(node: ArtNode, fn: Callable[[NDArray[np.float64]], NDArray[np.float64]],
               style: Callable[[Style], Style] | None = None) -> ArtNode:
    """``node`` with every point moved by ``fn``, called once on all points: (P, 2) → (P, 2).

    ``style`` changes each shape's style (a stroke width under a scale). Known filled areas are dropped
    and recomputed from the moved rings when asked for.
    """
    points, starts = tree_points(node)
    # the packed points are the node's own (read-only): ``fn`` gets a copy it may change
    moved = np.asarray(fn(points.copy()), dtype=np.float64) if len(points) else points
    if moved.shape != points.shape:
        raise SheetError(f"a point map returned shape {moved.shape} for points of shape {points.shape}")
    return replace_points(node, moved, starts, style)


def replace_points(node: ArtNode, points: NDArray[np.float64], starts: NDArray[np.intp],
                   style: Callable[[Style], Style] | None = None) -> ArtNode:
    """``node`` with its polylines replaced, in the order of `tree_points`, by ``points`` cut at ``starts``."""
    pts = np.array(points, dtype=np.float64)
    pts.setflags(write=False)  # the shapes' arrays are views of it, read-only without a copy each
    bounds = starts.tolist()
    arrays = [pts[a:b] for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
    boxes = _shape_boxes(node, pts, starts)
    return _with_arrays(node, arrays, boxes, style, [0, 0])


# ---------------------------------------------------------------------------------------------------
# reading


def _source_bytes(source: str | os.PathLike[str] | bytes) -> tuple[bytes, str]:
    if isinstance(source, bytes):
        return source, "SVG text"
    if isinstance(source, str) and source.lstrip().startswith("<"):
        return source.encode("utf-8"), "SVG text"
    return read_input(Path(source), "an SVG file"), str(source)


@dataclass
class _Reader:
    source: str
    tolerance: float
    to_canvas: NDArray[np.float64]
    places: dict[str, _Element]
    scan_shapes: list[_Element]
    warnings: list[str] = field(default_factory=list)
    taken: set[str] = field(default_factory=set)
    untitled: dict[str, int] = field(default_factory=dict)
    cursor: int = 0

    def element(self, shape: se.SVGElement, tag: str) -> _Element:
        """The scanned element of ``shape``: by id, else the next of its tag in document order."""
        sid = shape.id
        if sid is not None and sid in self.places:
            return self.places[sid]
        for k in range(self.cursor, len(self.scan_shapes)):
            el = self.scan_shapes[k]
            if el.tag == tag and el.id is None:
                self.cursor = k + 1
                return el
        return _Element(tag, sid, 0, 0)

    def where(self, el: _Element) -> str:
        return f"{self.source}: {el.place}: {el.describe()}" if el.line else f"{self.source}: {el.describe()}"

    def shape_id(self, el: _Element) -> str:
        if el.id is not None and el.id not in self.taken:
            self.taken.add(el.id)
            return el.id
        base = el.id or el.tag
        # an untitled circle is "circle-1"; a second element with the id "x" is "x-2"
        k = self.untitled.get(base, 1 if el.id else 0)
        while True:
            k += 1
            name = f"{base}-{k}"
            if name not in self.taken and name not in self.places:
                break
        self.untitled[base] = k
        self.taken.add(name)
        return name

    def group(self, group: se.Group, gid: str | None, opacity: float) -> ArtNode:
        children: list[ArtItem] = []
        for child in group:
            if isinstance(child, se.Use):
                continue  # removed before parsing; `_scan` noted them
            if isinstance(child, se.Group):
                node = self.group(child, child.id, opacity * _opacity(child, self.source, self.warnings))
                if node.children:
                    children.append(node)
            elif isinstance(child, se.Shape):
                shape = self.shape(child, opacity * _opacity(child, self.source, self.warnings))
                if shape is not None:
                    children.append(shape)
            elif isinstance(child, (se.Text, se.Image)):
                what = "text" if isinstance(child, se.Text) else "an image"
                name = f' id="{child.id}"' if child.id else ""
                el = self.places.get(child.id) if child.id else None
                where = f"{self.source}: {el.place}" if el is not None else self.source
                self.warnings.append(f"{where}: <{child.values.get('tag', 'text')}{name}> is {what}, which a sheet "
                                     "does not read: skipped (convert text to paths)")
        return ArtNode(gid, tuple(children))

    def shape(self, shape: se.Shape, opacity: float) -> ArtShape | None:
        tag = str(shape.values.get("tag", type(shape).__name__.lower()))
        el = self.element(shape, tag)
        user = self.to_canvas @ _matrix(shape.transform)
        style = _style(shape, user, opacity, el, self.source, self.warnings)
        closed_parts: list[NDArray[np.float64]] = []
        open_parts: list[NDArray[np.float64]] = []
        for part in _subpaths(shape.segments(transformed=False)):
            pts = part.points @ user[:2, :2].T + user[:2, 2]
            closed = part.closed and tag not in ("line", "polyline")
            line = flatten_cubics(pts, closed, self.tolerance)
            (closed_parts if closed else open_parts).append(line)
        rule = "evenodd" if str(shape.values.get("fill-rule", "nonzero")).strip() == "evenodd" else "nonzero"
        where = self.where(el)
        rings = [r for r in closed_parts if len(r) >= 3]
        if len(rings) < len(closed_parts):
            self.warnings.append(f"{where}: {len(closed_parts) - len(rings)} closed subpath(s) of fewer than "
                                 "3 distinct points draw no area: their fill is skipped")
        stroke_rings = True
        opens = [p for p in open_parts if len(p) >= 2]
        if style.fill is not None and any(len(p) >= 3 for p in opens):
            # SVG fills an open subpath as if closed, but strokes it open
            if style.stroke is not None:
                stroke_rings = False
                opens = [np.concatenate([r, r[:1]]) for r in rings] + opens
            else:
                opens = []
            rings += [p for p in open_parts if len(p) >= 3]
        if not rings and not opens:
            self.warnings.append(f"{where} draws nothing: skipped")
            return None
        if style.fill is not None and rings:
            valid = shapely.is_valid([shapely.Polygon(r) for r in rings])
            for k in np.flatnonzero(~np.asarray(valid)):
                self.warnings.append(f"{where}: outline {k + 1} crosses itself: filled by the SVG fill rule "
                                     f"({rule}), as a browser fills it")
        return ArtShape(self.shape_id(el), tuple(rings), style, rule, tuple(opens), stroke_rings)


def _silhouette(root: ArtNode, source: str, tolerance: float, warnings: list[str]) -> Any:
    filled = [s for s in root.shapes() if s.filled and s.style.opacity > 0]
    if not filled:
        raise SheetError(f"{source}: no closed filled shape: a sheet's silhouette is the union of its filled "
                         "shapes (give the outline a fill, and close it with Z)")
    union = shapely.union_all([s.region for s in filled])
    pieces = [p for p in shapely.get_parts(union) if p.geom_type == "Polygon" and not p.is_empty]
    if len(pieces) > 1:
        # gaps of flattening error between touching shapes: a closing of that radius joins them
        union = union.buffer(tolerance, join_style="mitre").buffer(-tolerance, join_style="mitre")
        pieces = [p for p in shapely.get_parts(union) if p.geom_type == "Polygon" and not p.is_empty]
    if not pieces:
        raise SheetError(f"{source}: the filled shapes enclose no area, so the sheet has no silhouette")
    pieces.sort(key=lambda p: -p.area)
    largest = pieces[0]
    if len(pieces) > 1:
        others = "; ".join(f"{p.area:.4g} px² at x {p.bounds[0]:.1f}..{p.bounds[2]:.1f}, "
                           f"y {p.bounds[1]:.1f}..{p.bounds[3]:.1f}" for p in pieces[1:6])
        more = f" and {len(pieces) - 6} more" if len(pieces) > 6 else ""
        warnings.append(f"{source}: the filled shapes form {len(pieces)} separate pieces; a sheet is one piece "
                        f"of paper, so the largest ({largest.area:.4g} px²) is kept and art on the others lies "
                        f"off the sheet: {others}{more}")
    if largest.interiors:
        areas = [shapely.Polygon(h).area for h in largest.interiors]
        warnings.append(f"{source}: the silhouette has {len(areas)} hole(s) (largest {max(areas):.4g} px²), "
                        "which are filled: rolling maps the sheet onto a rectangle, so it has no holes")
    return shapely.Polygon(largest.exterior)


def read_art(source: str | os.PathLike[str] | bytes, tolerance: float = 0.25) -> Art:
    """One side of a sheet from an SVG file (a path) or SVG text (a string starting with ``<``, or bytes).

    tolerance : how far (canvas pixels) a flattened polyline may stray from its curve.

    Raises
    ------
    FileFormatError
        A missing file, a document that is not well-formed XML or not SVG, entity declarations.
    SheetError
        No closed filled shape, so no silhouette; a tolerance that is not a positive number.
    """
    if not (isinstance(tolerance, (int, float)) and math.isfinite(tolerance) and tolerance > 0):
        raise SheetError(f"tolerance {tolerance!r}: expected a positive number of pixels")
    raw, name = _source_bytes(source)
    scan = _scan(raw, name)
    warnings: list[str] = []
    for el in scan.uses:
        warnings.append(f"{name}: {el.place}: {el.describe()} is a copy by reference, which a sheet does not "
                        "read: skipped (draw each shape as an element of its own)")
    svg, box, viewport = parse_scanned(raw, scan, name)
    # art stays in viewBox units, with the viewBox's corner at (0, 0)
    shift = np.array([[1.0, 0.0, -box[0]], [0.0, 1.0, -box[1]], [0.0, 0.0, 1.0]])
    places = {el.id: el for el in reversed(scan.shapes) if el.id is not None}
    places.update({el.id: el for el in scan.others if el.id is not None})
    reader = _Reader(name, float(tolerance), shift @ np.linalg.inv(viewport), places, list(scan.shapes), warnings)
    root = reader.group(svg, svg.id, _opacity(svg, name, warnings))
    silhouette = _silhouette(root, name, float(tolerance), warnings)
    return Art(root, float(box[2]), float(box[3]), silhouette, name, tuple(warnings))


# ---------------------------------------------------------------------------------------------------
# the back on the front's side


def _with_root(art: Art, fn: Callable[[NDArray[np.float64]], NDArray[np.float64]],
               style: Callable[[Style], Style] | None = None) -> Art:
    return replace(art, root=map_points(art.root, fn, style),
                   silhouette=shapely.Polygon(shapely.transform(art.silhouette, fn).exterior))


def mirrored(art: Art, axis_x: float | None = None) -> Art:
    """The back laid on the front's side of the sheet: mirrored in the vertical line x = ``axis_x``.

    The back is drawn as seen from behind; seen through the paper from the front it is mirrored left to
    right. ``axis_x`` is by default the middle of the silhouette's bounding box, so that the silhouette
    keeps its box (and a symmetric outline lands on itself).
    """
    if axis_x is None:
        x0, _, x1, _ = art.silhouette.bounds
        axis_x = 0.5 * (x0 + x1)
    a = float(axis_x)

    def flip(p: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.stack([2.0 * a - p[:, 0], p[:, 1]], axis=1)

    return _with_root(art, flip)


def silhouette_iou(a: Any, b: Any) -> float:
    """Intersection over union of two shapely areas (1 for equal ones)."""
    union = shapely.union(a, b).area
    return float(shapely.intersection(a, b).area / union) if union > 0 else 1.0


def fit_back_to_front(front: Art, back: Art, min_iou: float = MIN_IOU) -> tuple[Art, tuple[str, ...]]:
    """The back, already on the front's side (`mirrored`), fitted onto the front's silhouette.

    The sheet's outline is the front's (§3). When the two silhouettes overlap with an IoU of at least
    ``min_iou`` the back is returned unchanged. Otherwise, in this order, each step with a warning:

    1. it is moved so that its silhouette's bounding box has the front's centre (a back drawn on a
       canvas of another size, or mirrored about another line); if that is enough, it is returned;
    2. it is scaled along x and y so that the boxes are equal (an axis-aligned affine map; stroke
       widths scale with the square root of the area scale);
    3. if the outlines still differ, a warning says that back art outside the front's outline will be
       clipped away and that parts of the sheet may show no back art.

    Nothing finer (no non-rigid fit of the outlines) is attempted.

    → (fitted back, warnings)
    """
    iou = silhouette_iou(front.silhouette, back.silhouette)
    if iou >= min_iou:
        return back, ()
    fx0, fy0, fx1, fy1 = front.silhouette.bounds
    bx0, by0, bx1, by1 = back.silhouette.bounds
    differs = f"{back.source}: its silhouette differs from {front.source}'s (IoU {iou:.3f} < {min_iou:g})"
    mx, my = 0.5 * (fx0 + fx1 - bx0 - bx1), 0.5 * (fy0 + fy1 - by0 - by1)
    moved = _with_root(back, lambda p: p + [mx, my])
    if silhouette_iou(front.silhouette, moved.silhouette) >= min_iou:
        return moved, (f"{differs}: moved by ({mx:.4g}, {my:.4g}) so that the silhouettes' boxes share their "
                       "centre",)
    sx, sy = (fx1 - fx0) / (bx1 - bx0), (fy1 - fy0) / (by1 - by0)
    dx, dy = fx0 - sx * bx0, fy0 - sy * by0
    width_scale = math.sqrt(abs(sx * sy))

    def fit(p: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.stack([sx * p[:, 0] + dx, sy * p[:, 1] + dy], axis=1)

    def widths(s: Style) -> Style:
        return replace(s, stroke_width=s.stroke_width * width_scale)

    fitted = _with_root(back, fit, widths)
    warnings = [f"{differs}: scaled by ({sx:.4g}, {sy:.4g}) and moved by ({dx:.4g}, {dy:.4g}) so that its "
                "silhouette's bounding box is the front's"]
    after = silhouette_iou(front.silhouette, fitted.silhouette)
    if after < min_iou:
        warnings.append(f"{back.source}: after the fit its outline still differs from the front's (IoU "
                        f"{after:.3f}): the sheet's outline is the front's, back art outside it is clipped away, "
                        "and parts of the sheet may show no back art")
    return fitted, tuple(warnings)
