"""A 2.5D model from SVG drawings: one SVG file per key view, shapes matched by their ids.

Each file is the drawing of the model in one view (yaw°, pitch°). An element with the same ``id`` in
several files is one stroke drawn in several views; an id missing from a file gives the stroke no key in
that view. Shapes are read with svgelements (paths, rect, circle, ellipse, line, polyline, polygon,
inside groups with transforms) and become cubic Bézier strokes in the view's screen space: the first
view's viewBox is the canvas, and every view is shifted so that its canvas centre is the model origin.

What is decided here:

- Elliptical arcs are turned into cubics (one per quarter turn) in the element's own coordinates, from
  the centre parameters svgelements computes, and only then is the element's transform applied, to the
  control points: an affine map of a cubic is exact, and svgelements gets arcs under a non-uniform
  scale or a skew wrong.
- A path with several subpaths is split into strokes ``id``, ``id-2``, ``id-3``… (subpath k of every
  view gives stroke ``id-k``), and a warning says so. twofold strokes are single curves.
- Where a stroke has different numbers of segments in different views, its keys are resampled by arc
  length to one count of spline handles (`twofold.io.resample.common_count`); such strokes are listed in
  `SvgImport.resampled`. Start point and direction are left to the evaluator's correspondence step.
- Style (fill, stroke, stroke width scaled by the transform, opacity times the groups' opacities) comes
  from the first view that has the stroke.
- Elements without an id, ``<use>`` copies, text and images are skipped with a warning naming their
  place; shapes in ``<defs>``, ``<clipPath>``, ``<mask>``, ``<symbol>``, ``<marker>`` and ``<pattern>``
  are not drawn, so not imported.
- The XML is checked with the standard library's expat before svgelements sees it: entity declarations
  are refused (they can expand without bound), and so are undefined entities.
"""

from __future__ import annotations

import io
import math
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from xml.parsers import expat

import numpy as np
import svgelements as se
from numpy.typing import NDArray

from twofold.errors import FileFormatError, ViewError
from twofold.evaluate.views import view_key, wrap_yaw_scalar
from twofold.io.files import ImportResult, read_input
from twofold.io.resample import common_count
from twofold.model.core import Canvas, KeyDrawing, Metadata, Model, Stroke, Style

SVG_NS = "http://www.w3.org/2000/svg"
SHAPE_TAGS = frozenset({"path", "rect", "circle", "ellipse", "line", "polyline", "polygon"})
#: elements whose content is not drawn where it stands (it is referenced, or it is not graphics)
HIDDEN_CONTAINERS = frozenset({
    "defs", "clipPath", "mask", "symbol", "marker", "pattern", "linearGradient", "radialGradient",
    "filter", "metadata", "title", "desc", "style", "foreignObject", "use", "script",
})
#: elements that draw something but are not shapes a stroke can be made of
NON_SHAPE_GRAPHICS = frozenset({"text", "image", "textPath", "tspan"})
OPEN_TAGS = frozenset({"line", "polyline"})
#: one cubic per quarter turn: radial error 2.7e-4 of the radius
ARC_PIECE_RAD = math.pi / 2.0
#: a stroke resampled to a common count gets this many spline handles per Bézier segment of its widest
#: key: `common_count` counts on-curve points, and an SVG Bézier has few (a circle has 4)
HANDLES_PER_SEGMENT = 4

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_SPEC = re.compile(rf"\s*({_NUMBER})\s*,\s*({_NUMBER})\s*")
_PATH_START = re.compile(r"\s*[Mm]")

#: what `import_svg_views` returns
SvgImport = ImportResult


def parse_view_spec(text: str) -> tuple[Path, float, float]:
    """``"front.svg@0,0"`` → ``(Path("front.svg"), 0.0, 0.0)``: a file and the view (yaw°, pitch°) it draws.

    The last ``@`` splits the file from the view, so a file name may hold an ``@`` itself. Yaw is wrapped
    to (−180, 180]; pitch must lie in −90..90.
    """
    path, at, view = text.rpartition("@")
    example = "expected FILE.svg@YAW,PITCH in degrees, e.g. front.svg@0,0 or top.svg@0,-90"
    if not at or not path:
        raise ViewError(f"view spec {text!r}: no '@YAW,PITCH' after the file name; {example}")
    m = _SPEC.fullmatch(view)
    if m is None:
        raise ViewError(f"view spec {text!r}: {view!r} is not two numbers YAW,PITCH; {example}")
    yaw, pitch = _checked_view(float(m.group(1)), float(m.group(2)), f"view spec {text!r}")
    return Path(path), yaw, pitch


def _checked_view(yaw: float, pitch: float, where: str) -> tuple[float, float]:
    if not (math.isfinite(yaw) and math.isfinite(pitch)):
        raise ViewError(f"{where}: yaw {yaw!r} and pitch {pitch!r} must be finite numbers of degrees")
    if not -90.0 <= pitch <= 90.0:
        raise ViewError(f"{where}: pitch {pitch:g}° is outside −90..90")
    return wrap_yaw_scalar(yaw) + 0.0, pitch + 0.0


# ---------------------------------------------------------------------------------------------------
# the safe first pass: well-formed XML, an <svg> root, no entities; where each element is


@dataclass(frozen=True)
class _Element:
    tag: str
    id: str | None
    line: int
    column: int

    @property
    def place(self) -> str:
        return f"line {self.line}, column {self.column}"

    def describe(self) -> str:
        return f"<{self.tag} id=\"{self.id}\">" if self.id is not None else f"<{self.tag}>"


@dataclass
class _Scan:
    root_attrs: dict[str, str] = field(default_factory=dict)
    #: drawn shapes, in document order
    shapes: list[_Element] = field(default_factory=list)
    #: path data of the drawn paths with ids
    path_data: dict[str, str] = field(default_factory=dict)
    others: list[_Element] = field(default_factory=list)
    uses: list[_Element] = field(default_factory=list)


class _Stop(Exception):
    """Raised inside an expat handler to stop the parse with a message."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


def _local(name: str) -> tuple[str, str]:
    """An expat name ``"namespace local"`` (or ``"local"``) as (namespace, local name)."""
    ns, _, local = name.rpartition(" ")
    return ns, local


def _scan(raw: bytes, source: str) -> _Scan:
    """Check that ``raw`` is safe, well-formed SVG and note where its elements are."""
    parser = expat.ParserCreate(namespace_separator=" ")
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    scan = _Scan()
    hidden_depth: list[bool] = []  # per open element: is it or an ancestor not drawn?

    def here() -> str:
        return f"{source}: line {parser.CurrentLineNumber}, column {parser.CurrentColumnNumber + 1}"

    def entity_decl(name: str, *_: object) -> None:
        raise _Stop(f"{here()}: the document declares the entity {name!r}; documents with entity "
                    "declarations are refused, since entities can expand without bound "
                    "(save the drawing as plain SVG)")

    def skipped_entity(name: str, *_: object) -> None:
        raise _Stop(f"{here()}: the entity &{name}; is not defined")

    def start(name: str, attrs: dict[str, str]) -> None:
        ns, tag = _local(name)
        if not hidden_depth:
            if tag != "svg" or ns not in ("", SVG_NS):
                found = f"<{tag}>" + (f" in the namespace {ns!r}" if ns and ns != SVG_NS else "")
                raise _Stop(f"{here()}: the root element is {found}, expected <svg>: not an SVG file")
            scan.root_attrs = dict(attrs)
        parent_hidden = bool(hidden_depth) and hidden_depth[-1]
        foreign = ns not in ("", SVG_NS)
        el = _Element(tag, attrs.get("id"), parser.CurrentLineNumber, parser.CurrentColumnNumber + 1)
        if tag == "use" and not foreign:
            scan.uses.append(el)
        elif not parent_hidden and not foreign:
            if tag in SHAPE_TAGS:
                scan.shapes.append(el)
                if tag == "path" and el.id is not None:
                    scan.path_data[el.id] = attrs.get("d", "")
            elif tag in NON_SHAPE_GRAPHICS and el.id is not None:
                scan.others.append(el)
        hidden_depth.append(parent_hidden or foreign or tag in HIDDEN_CONTAINERS)

    def end(name: str) -> None:
        hidden_depth.pop()

    parser.EntityDeclHandler = entity_decl
    parser.UnparsedEntityDeclHandler = entity_decl
    parser.SkippedEntityHandler = skipped_entity
    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(raw, True)
    except _Stop as stop:
        raise FileFormatError(stop.message) from None
    except expat.ExpatError as e:
        raise FileFormatError(f"{source}: line {e.lineno}, column {e.offset + 1}: not well-formed XML, so not "
                              f"an SVG file: {expat.errors.messages[e.code]}") from None
    return scan


def _without_uses(raw: bytes) -> bytes:
    """The document with every ``<use>`` removed: its copies have no ids of their own, and a ``<use>``
    that refers to its own ancestor, or nested ones, would make svgelements expand without bound."""
    root = ET.fromstring(raw)  # safe: `_scan` refused entity declarations
    for parent in list(root.iter()):
        for child in list(parent):
            if isinstance(child.tag, str) and child.tag.rpartition("}")[2] == "use":
                parent.remove(child)
    return ET.tostring(root)


# ---------------------------------------------------------------------------------------------------
# one view: its canvas and its shapes as cubic control polygons in screen space


@dataclass(frozen=True)
class _Part:
    """One subpath of one element in one view: control points in Drawable layout."""

    points: NDArray[np.float64]
    closed: bool


@dataclass(frozen=True)
class _Shape:
    element: _Element
    parts: tuple[_Part, ...]
    style: Style


@dataclass(frozen=True)
class _View:
    source: str
    yaw: float
    pitch: float
    #: the canvas in user units: (x, y, width, height)
    box: tuple[float, float, float, float]
    shapes: tuple[_Shape, ...]
    #: every id an element of this view carries (shapes, text, images)
    ids: frozenset[str]


def _read(path: Path) -> bytes:
    return read_input(path, "an SVG file")


def _numbers(text: str) -> list[float]:
    return [float(t) for t in re.findall(_NUMBER, text)]


def parse_scanned(raw: bytes, scan: _Scan, source: str) -> tuple[se.SVG, tuple[float, float, float, float],
                                                                   NDArray[np.float64]]:
    """svgelements' reading of a scanned SVG (its copies by reference left out), its canvas box, and the
    viewport transform (viewBox → width × height, 3 × 3) that svgelements folds into every shape."""
    data = _without_uses(raw) if scan.uses else raw
    try:
        svg = se.SVG.parse(io.BytesIO(data), reify=False, on_error="ignore")
    except (ValueError, ZeroDivisionError, ET.ParseError) as e:
        raise FileFormatError(f"{source}: svgelements cannot read it: {e}") from None
    box = _canvas_box(scan, svg, source)
    viewport = _matrix(se.Matrix(svg.viewbox_transform)) if "viewBox" in scan.root_attrs else np.eye(3)
    return svg, box, viewport


def _canvas_box(scan: _Scan, svg: se.SVG, source: str) -> tuple[float, float, float, float]:
    attrs = scan.root_attrs
    if "viewBox" in attrs:
        vb = _numbers(attrs["viewBox"])
        if len(vb) != 4 or not (vb[2] > 0 and vb[3] > 0) or not all(map(math.isfinite, vb)):
            raise FileFormatError(f"{source}: line 1: viewBox {attrs['viewBox']!r}: expected four numbers "
                                  "x y width height, with width and height above 0")
        return (vb[0], vb[1], vb[2], vb[3])
    sizes = [attrs.get("width", ""), attrs.get("height", "")]
    if any(not s.strip() or s.strip().endswith("%") for s in sizes):
        raise FileFormatError(f"{source}: the <svg> has no viewBox and no width and height in units, so "
                              "its canvas (and the model origin at its centre) is unknown: add a viewBox")
    w, h = float(svg.width), float(svg.height)
    if not (w > 0 and h > 0 and math.isfinite(w) and math.isfinite(h)):
        raise FileFormatError(f"{source}: canvas {sizes[0]!r} × {sizes[1]!r}: width and height must be above 0")
    return (0.0, 0.0, w, h)


def _matrix(m: se.Matrix) -> NDArray[np.float64]:
    """An svgelements matrix (x' = a·x + c·y + e, y' = b·x + d·y + f) as a 3 × 3 array."""
    return np.array([[m.a, m.c, m.e], [m.b, m.d, m.f], [0.0, 0.0, 1.0]], dtype=float)


def _pt(p: se.Point) -> NDArray[np.float64]:
    return np.array([float(p[0]), float(p[1])])


def _arc_cubics(arc: se.Arc) -> NDArray[np.float64]:
    """An elliptical arc as cubics, one per quarter turn or less, in the arc's own coordinates: (3k, 2).

    Each piece from parameter t0 to t1 has its ends on the ellipse and end tangents of length
    k = 4/3·tan((t1 − t0)/4) times the derivative (the usual circle constant 0.5523 for a quarter), which
    keeps the radial error under 2.7e-4 of the radius; svgelements' own `as_cubic_curves` is 7 times
    coarser at a quarter turn.
    """
    pieces = max(1, math.ceil(abs(arc.sweep) / ARC_PIECE_RAD - 1e-9))
    t = arc.get_start_t() + np.linspace(0.0, arc.sweep, pieces + 1)
    phi = arc.get_rotation()
    turn = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    rx, ry = float(arc.rx), float(arc.ry)
    on = np.stack([rx * np.cos(t), ry * np.sin(t)], axis=1) @ turn.T + _pt(arc.center)
    slope = np.stack([-rx * np.sin(t), ry * np.cos(t)], axis=1) @ turn.T
    on[0], on[-1] = _pt(arc.start), _pt(arc.end)  # the path's own end points, exactly
    k = 4.0 / 3.0 * math.tan(arc.sweep / pieces / 4.0)
    c1, c2 = on[:-1] + k * slope[:-1], on[1:] - k * slope[1:]
    return np.stack([c1, c2, on[1:]], axis=1).reshape(-1, 2)


def _cubic_controls(seg: se.PathSegment) -> list[NDArray[np.float64]]:
    """The cubics of one drawing segment, as (C1, C2, P) triples flattened: 3·k points."""
    if isinstance(seg, se.CubicBezier):
        return [_pt(seg.control1), _pt(seg.control2), _pt(seg.end)]
    if isinstance(seg, se.QuadraticBezier):
        p0, q, p1 = _pt(seg.start), _pt(seg.control), _pt(seg.end)
        return [p0 + 2.0 / 3.0 * (q - p0), p1 + 2.0 / 3.0 * (q - p1), p1]
    if isinstance(seg, se.Arc) and seg.rx > 0 and seg.ry > 0 and seg.sweep != 0:
        return list(_arc_cubics(seg))
    # a line, or an arc with a zero radius, which SVG draws as a line
    p0, p1 = _pt(seg.start), _pt(seg.end)
    return [p0 + (p1 - p0) / 3.0, p0 + 2.0 * (p1 - p0) / 3.0, p1]


def split_segments(points: NDArray[np.float64], closed: bool, pieces: int) -> NDArray[np.float64]:
    """Each cubic of a Bézier control polygon split into ``pieces`` at equal steps of its parameter.

    points : (3S, 2) closed or (3S + 1, 2) open, Drawable layout → (3S·pieces, 2) or (3S·pieces + 1, 2)
    The curve is unchanged: each piece is the cubic restricted to [a, b], with end derivatives (b − a)·B′.
    """
    pts = np.concatenate([points, points[:1]]) if closed else np.asarray(points, float)
    segs = (len(pts) - 1) // 3
    ctrl = np.stack([pts[0:3 * segs:3], pts[1:3 * segs:3], pts[2:3 * segs:3], pts[3:3 * segs + 1:3]], axis=1)
    t = np.linspace(0.0, 1.0, pieces + 1)[:, None]
    u = 1.0 - t
    basis = np.hstack([u**3, 3 * u**2 * t, 3 * u * t**2, t**3])  # (pieces + 1, 4)
    dbasis = 3.0 * np.hstack([-(u**2), u**2 - 2 * u * t, 2 * u * t - t**2, t**2])
    on = np.einsum("pk,skd->spd", basis, ctrl)  # (S, pieces + 1, 2)
    slope = np.einsum("pk,skd->spd", dbasis, ctrl) / (3.0 * pieces)
    c1, c2, end = on[:, :-1] + slope[:, :-1], on[:, 1:] - slope[:, 1:], on[:, 1:]
    out = np.concatenate([pts[:1], np.stack([c1, c2, end], axis=2).reshape(-1, 2)])
    return out[:-1] if closed else out


def _subpaths(segments: Sequence[se.PathSegment]) -> list[_Part]:
    """Split path segments (untransformed) into subpaths of cubic control points."""
    parts: list[_Part] = []
    points: list[NDArray[np.float64]] = []
    start: NDArray[np.float64] | None = None

    def flush(closed: bool) -> None:
        nonlocal points
        if len(points) >= 4:
            pts = np.array(points)
            if closed:
                span = float(np.ptp(pts, axis=0).max())
                if np.abs(pts[-1] - pts[0]).max() > 1e-9 * max(span, 1.0):
                    p0, p1 = pts[-1], pts[0]  # the closing line that Z draws
                    pts = np.concatenate([pts, [p0 + (p1 - p0) / 3.0, p0 + 2.0 * (p1 - p0) / 3.0]])
                else:
                    pts = pts[:-1]  # the curve is back at its start: Z adds nothing
            parts.append(_Part(pts, closed))
        points = []

    for seg in segments:
        if isinstance(seg, se.Move):
            flush(False)
            start = _pt(seg.end)
            points = [start]
        elif isinstance(seg, se.Close):
            flush(True)
            points = []
        else:
            if not points:  # drawing on after a Z starts a new subpath where the last one began
                start = _pt(seg.start) if seg.start is not None else start
                if start is None:
                    continue
                points = [start]
            if isinstance(seg, se.Arc) and np.allclose(_pt(seg.start), _pt(seg.end)):
                continue  # an arc to its own start point draws nothing (SVG §9.5.1)
            points += _cubic_controls(seg)
    flush(False)
    return parts


def _opacity(element: se.SVGElement, source: str, warnings: list[str]) -> float:
    text = element.values.get(se.SVG_STRUCT_ATTRIB, {}).get("opacity")
    if text is None:
        return 1.0
    try:
        value = float(text[:-1]) / 100.0 if text.endswith("%") else float(text)
    except ValueError:
        warnings.append(f"{source}: opacity {text!r} is not a number: taken as 1")
        return 1.0
    return min(max(value, 0.0), 1.0) if math.isfinite(value) else 1.0


def _paint(shape: se.Shape, which: str, el: _Element, source: str, warnings: list[str]) -> str | None:
    text = str(shape.values.get(which, "")).strip()
    if text.startswith("url("):
        # a gradient or pattern: SVG's own fallback colour, given after the url, stands in
        fallback = text.partition(")")[2].strip()
        color = se.Color(fallback) if fallback and fallback != "none" else None
        warnings.append(f"{source}: {el.place}: {el.describe()}: {which} {text!r} is a gradient or pattern, "
                        f"which twofold does not paint: {which} {'none' if color is None else color.hex}")
        return None if color is None or color.value is None else str(color.hex)
    paint = getattr(shape, which)
    if paint is None or paint.value is None:
        return None
    return str(paint.hex)


def _style(shape: se.Shape, user: NDArray[np.float64], opacity: float, el: _Element, source: str,
           warnings: list[str]) -> Style:
    # a stroke width is a length: it scales with the square root of the area scale of the transform
    scale = math.sqrt(abs(float(np.linalg.det(user[:2, :2]))))
    width = float(shape.stroke_width) if shape.stroke_width is not None else 1.0
    return Style(fill=_paint(shape, "fill", el, source, warnings),
                 stroke=_paint(shape, "stroke", el, source, warnings),
                 stroke_width=width * scale, opacity=opacity)


def _drawn_shapes(group: se.Group, opacity: float, source: str,
                  warnings: list[str]) -> Iterator[tuple[se.Shape, float]]:
    """Shapes in document order, each with its opacity times the opacities of its groups."""
    for child in group:
        if isinstance(child, se.Use):
            continue
        if isinstance(child, se.Group):
            yield from _drawn_shapes(child, opacity * _opacity(child, source, warnings), source, warnings)
        elif isinstance(child, se.Shape):
            yield child, opacity * _opacity(child, source, warnings)


def _read_view(path: Path, yaw: float, pitch: float, warnings: list[str]) -> _View:
    source = str(path)
    raw = _read(path)
    scan = _scan(raw, source)

    seen: dict[str, _Element] = {}
    notes: list[tuple[int, int, str]] = []  # warnings about skipped elements, sorted by place below
    for el in [*scan.shapes, *scan.others]:
        if el.id is None:
            notes.append((el.line, el.column, f"{source}: {el.place}: {el.describe()} has no id: skipped"))
            continue
        if el.id in seen:
            raise FileFormatError(f"{source}: {el.place}: {el.describe()}: the id {el.id!r} is already used at "
                                  f"{seen[el.id].place}; ids must be unique to match shapes across views")
        seen[el.id] = el
        if el.tag not in SHAPE_TAGS:
            notes.append((el.line, el.column, f"{source}: {el.place}: {el.describe()} is not a shape: skipped"))
    for el in scan.uses:
        notes.append((el.line, el.column, f"{source}: {el.place}: {el.describe()} is a copy by reference, which "
                      "twofold does not import: skipped (draw each shape as an element with its own id)"))
    warnings.extend(msg for _, _, msg in sorted(notes))
    for sid, d in scan.path_data.items():
        el = seen[sid]
        if d.strip():
            try:
                se.Path(d)
                ok = bool(_PATH_START.match(d))
            except ValueError:
                ok = False
            if not ok:
                shown = d if len(d) <= 60 else d[:57] + "..."
                raise FileFormatError(f"{source}: {el.place}: {el.describe()}: cannot read the path data "
                                      f"{shown!r}: it must start with M and hold SVG path commands")

    svg, box, viewport = parse_scanned(raw, scan, source)
    # drawings stay in viewBox units
    to_user = np.linalg.inv(viewport)
    centre = np.array([box[0] + box[2] / 2.0, box[1] + box[3] / 2.0])

    shapes: list[_Shape] = []
    drawn: set[str] = set()
    empty: set[str] = set()
    for shape, opacity in _drawn_shapes(svg, _opacity(svg, source, warnings), source, warnings):
        sid = shape.id
        if sid is None or sid not in seen or seen[sid].tag not in SHAPE_TAGS or sid in drawn:
            continue  # no id (warned above), or content that is not drawn where it stands
        el = seen[sid]
        user = to_user @ _matrix(shape.transform)
        parts = []
        for part in _subpaths(shape.segments(transformed=False)):
            pts = part.points @ user[:2, :2].T + user[:2, 2] - centre
            closed = part.closed if el.tag not in OPEN_TAGS else False
            parts.append(_Part(pts, closed))
        if not parts:
            warnings.append(f"{source}: {el.place}: {el.describe()} draws nothing: skipped")
            empty.add(sid)
            continue
        drawn.add(sid)
        shapes.append(_Shape(el, tuple(parts), _style(shape, user, opacity, el, source, warnings)))
    for el in scan.shapes:
        if el.id is not None and el.id not in drawn and el.id not in empty:
            warnings.append(f"{source}: {el.place}: {el.describe()} is not drawn (display none, or a zero "
                            "size): skipped")
    if not shapes:
        raise FileFormatError(f"{source}: no drawn shapes with ids (path, rect, circle, ellipse, line, "
                              "polyline or polygon with an id attribute), so nothing to match across views")
    return _View(source, yaw, pitch, box, tuple(shapes), frozenset(seen))


# ---------------------------------------------------------------------------------------------------
# the views together: strokes matched by id


def _part_ids(views: Sequence[_View]) -> dict[str, list[str]]:
    """Stroke ids per element id: ``[id, id-2, …]`` for as many subpaths as its widest view has."""
    counts: dict[str, int] = {}
    for v in views:
        for s in v.shapes:
            counts[s.element.id or ""] = max(counts.get(s.element.id or "", 0), len(s.parts))
    every_id = set().union(*(v.ids for v in views))
    out: dict[str, list[str]] = {}
    for sid, n in counts.items():
        names = [sid] + [f"{sid}-{k}" for k in range(2, n + 1)]
        for extra in names[1:]:
            if extra in every_id:
                where = next(v for v in views if extra in v.ids)
                raise FileFormatError(f"{where.source}: the path {sid!r} has {n} subpaths, which become strokes "
                                      f"{', '.join(map(repr, names))}, but another element has the id {extra!r}: "
                                      "rename it, or split the path into elements of their own")
        out[sid] = names
    return out


def _closedness(view: _View, shape: _Shape, part: _Part) -> str:
    return (f"{'closed' if part.closed else 'open'} in {view.source} ({shape.element.place}, "
            f"{shape.element.describe()})")


def import_svg_views(specs: Sequence[tuple[str | os.PathLike[str], float, float]],
                     name: str | None = None) -> SvgImport:
    """A model from one SVG drawing per key view, its shapes matched by id across the files.

    specs : (file, yaw°, pitch°) per view, e.g. from `parse_view_spec`; the first view's canvas becomes
        the model's canvas, and its document order the stroke order (ids only in later views follow).
    name : the model's name (metadata), if any.

    Raises `FileFormatError` for a missing file, a file that is not SVG, two views at one (yaw, pitch),
    a view without shapes with ids, or views that share no id; `ViewError` for a view out of range.
    """
    if not specs:
        raise FileFormatError("no SVG views given: expected one FILE.svg@YAW,PITCH per key view")
    checked: list[tuple[Path, float, float]] = []
    taken: dict[tuple[float, float], Path] = {}
    for path, yaw, pitch in specs:
        p = Path(path)
        yaw, pitch = _checked_view(float(yaw), float(pitch), f"{p}@{yaw:g},{pitch:g}")
        k = view_key(yaw, pitch)
        if k in taken:
            raise FileFormatError(f"{p}: the view ({yaw:g}°, {pitch:g}°) is already drawn by {taken[k]}: "
                                  "give each file its own view")
        taken[k] = p
        checked.append((p, yaw, pitch))

    warnings: list[str] = []
    views = [_read_view(p, yaw, pitch, warnings) for p, yaw, pitch in checked]

    if len(views) > 1:
        for v in views:
            own = {s.element.id for s in v.shapes}
            elsewhere = set().union(*({s.element.id for s in w.shapes} for w in views if w is not v))
            if not own & elsewhere:
                shown = ", ".join(sorted(f"{i!r}" for i in own if i)[:8]) + (", …" if len(own) > 8 else "")
                others = ", ".join(w.source for w in views if w is not v)
                raise FileFormatError(f"{v.source}: none of its shape ids ({shown}) is in another view "
                                      f"({others}): shapes are matched across views by their id attribute")
    first = views[0]
    for v in views[1:]:
        if v.box[2:] != first.box[2:]:
            warnings.append(f"{v.source}: canvas {v.box[2]:g} × {v.box[3]:g} differs from {first.source}'s "
                            f"{first.box[2]:g} × {first.box[3]:g}: its drawing is centred on its own canvas")

    names = _part_ids(views)
    order: list[str] = []
    drawn: dict[str, list[tuple[_View, _Shape, _Part]]] = {}
    for v in views:
        for s in v.shapes:
            sid = s.element.id or ""
            for part_no, stroke_id in enumerate(names[sid]):
                if stroke_id not in drawn:
                    order.append(stroke_id)
                    drawn[stroke_id] = []
                if part_no < len(s.parts):
                    drawn[stroke_id].append((v, s, s.parts[part_no]))
            if len(s.parts) > 1:
                warnings.append(f"{v.source}: {s.element.place}: {s.element.describe()} has {len(s.parts)} "
                                f"subpaths: imported as strokes {', '.join(map(repr, names[sid][:len(s.parts)]))}")
            if len(s.parts) < len(names[sid]):
                missing = ", ".join(map(repr, names[sid][len(s.parts):]))
                warnings.append(f"{v.source}: {s.element.place}: {s.element.describe()} has {len(s.parts)} "
                                f"subpath(s) here, so {missing} has no key in this view")

    strokes: list[Stroke] = []
    resampled: list[str] = []
    for stroke_id in order:
        (v0, s0, p0), *rest = drawn[stroke_id]
        for v, s, part in rest:
            if part.closed != p0.closed:
                raise FileFormatError(
                    f"stroke {stroke_id!r}: {_closedness(v0, s0, p0)} but {_closedness(v, s, part)}: a stroke "
                    "is closed in every view or in none (end a closed path with Z)")
        keys = [part.points for _, _, part in drawn[stroke_id]]
        if len({len(pts) for pts in keys}) > 1:
            # split exactly first, so that `common_count` has handles enough to keep the drawn shapes
            keys = [split_segments(pts, p0.closed, HANDLES_PER_SEGMENT) for pts in keys]
        points, changed = common_count(keys, "bezier", p0.closed)
        if changed:
            resampled.append(stroke_id)
        strokes.append(Stroke(stroke_id, tuple(KeyDrawing(v.yaw, v.pitch, pts) for (v, _, _), pts
                                               in zip(drawn[stroke_id], points, strict=True)), style=s0.style, closed=p0.closed,
                              curve="spline" if changed else "bezier"))

    canvas = Canvas(first.box[2], first.box[3])
    return SvgImport(Model(tuple(strokes), canvas=canvas, metadata=Metadata(name=name)),
                     tuple(warnings), tuple(resampled))
