"""Import the save files of the Rivers, Igarashi & Durand (2010) designer tool (``Cartoon03SaveData`` XML).

The designer writes one .NET ``XmlSerializer`` document per cartoon. What each element becomes:

- ``gridMin``/``gridMax``: the view grid, in steps. X steps span yaw −180..180 and Y steps pitch −90..90,
  so yaw = X·180/gridMax.X and pitch = Y·90/gridMax.Y. Both signs agree with twofold's views: at X > 0
  the drawings face right (+x, like twofold's yaw 90) and at Y < 0 they show the view from above with the
  face at the bottom of the image (twofold's pitch −90); the one key at Y > 0 in the Alien shows the face
  at the top, as twofold's pitch +90 does.
- handle positions: pixels, x right, **y down**, origin at the centre of rotation, which is twofold's
  screen space as it is (the Alien's head is at negative y in the front view, its feet at positive y).
  They are neither scaled nor moved: a common 2D shift of every view is not a 3D motion, so it would
  change the anchors.
- ``BillboardData`` → a `Group` (``group-<n>``); ``moveIn3D`` false → anchor mode ``none`` for its strokes.
- ``StrokeData`` → a `Stroke`. Its id is its name where that is unique and plain, else ``stroke-<ID>``.
  ``fillColor``/``lineColor`` (RGBA 0–1) → CSS colours; alpha 0 is "not painted", a common alpha < 1
  is the style's opacity, different alphas are kept per colour as ``#rrggbbaa``. ``lineThickness`` →
  the line width. ``mirrorFrontToBack`` → derive ``reverse``, ``mirrorLeftHemisphere`` → ``symmetric``,
  ``rotateTopAndBottom`` → ``poles``. ``defaultVisibility`` → ``visible``; each ``visibilityPolygons``
  polygon → a rule that gives the opposite inside it (the Alien has none: this reading is inferred from
  the overlap constraints, whose polygons also override a default). ``booleanExp`` → ``boolean`` with the
  names replaced by stroke ids; ``sameZOrder`` (a name) → ``same_depth_as`` (an id).
- ``OverlapConstraintData`` → `OverlapConstraint` values in file order: ``overId`` above ``underId``
  inside each ``overPolygons`` polygon, below it inside each ``underPolygons`` one. ``defaultType``
  says what holds outside the polygons: ``Default3D`` nothing (depth decides), ``Over`` (``Under``)
  the over stroke above (below) everywhere, written as a constraint over the whole view space placed
  *after* the polygon ones, so that where they conflict the polygon wins (the later one of a cycle is
  dropped).
- ``frames``/``StrokeFrameData``/``frame`` → key times (frame numbers as they are); each ``PointData`` at
  grid ``index`` → a `KeyDrawing`; its ``spline`` ``handles`` are on-curve handles of a closed or open
  (``Closed``) Catmull–Rom spline, ``smoothingType`` ``Sharp`` → a sharp handle. Keys of one stroke with
  different handle counts are resampled to one count (`twofold.io.resample.common_count`) and reported.
- polygons (``Polygon``/``SerializationData``/``ArrayOfVector2``): each ring is a `Region`, its vertices
  turned from grid steps into degrees like the keys; ``SerializationData2`` holds one flag per ring
  (always ``true`` in known files); a ring flagged otherwise (a hole?) is left out with a warning.
- the canvas: square, white, sized so that the model fits in every view at every key time (it is posed
  over a grid of views: in-between views reach further than the drawn ones); the metadata name is the
  file's name without its extension.

Not carried over, each with a warning when the file has it: ``mirrorBottomToTop`` where it would add a
view that twofold does not derive (a key at pitch p giving one at −p mirrored in y: twofold's ``reverse``
and ``poles`` give the same at the poles, nothing between), ``hysteresisBlocks`` and ``hints`` (meaning
unknown), spline ``mirroring`` other than ``None``, tracing guides (``guide3DModel``, ``guideImages``).
``numFrames`` becomes the model's ``timeline`` (long enough for the last key); ``SerializationEdgesGenerated``
(a cache) carries nothing a model keeps. Any other element or attribute is a warning naming its path
(``/Cartoon03SaveData/billboards/BillboardData[3]/strokes/StrokeData[1]/foo``); references to strokes
that do not exist (constraints, Booleans, ``sameZOrder``) are warnings and the reference is dropped.

The XML is parsed with defusedxml and any document type declaration is refused, so entities can neither
expand nor reach outside the file.
"""

from __future__ import annotations

import math
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Union

import numpy as np
from numpy.typing import NDArray

from twofold.errors import FileFormatError
from twofold.evaluate.boolean import BooleanSyntaxError, Name, names, parse_expression, resolve_name
from twofold.evaluate.curves import min_spline_points
from twofold.evaluate.graphs import find_cycle
from twofold.evaluate.views import view_key
from twofold.io.files import ImportResult, read_input
from twofold.io.jsonfile import model_problems
from twofold.io.resample import common_count
from twofold.model.core import (
    Canvas,
    DeriveSwitches,
    Group,
    KeyDrawing,
    Metadata,
    Model,
    OverlapConstraint,
    Region,
    Stroke,
    Style,
    Timeline,
    VisibilityRule,
)

__all__ = ["RiversImport", "import_rivers", "MAX_FILE_BYTES"]

ROOT = "Cartoon03SaveData"
#: larger than any designer file could reasonably be; refused before parsing
MAX_FILE_BYTES = 256 * 1024 * 1024
#: unknown-element warnings listed one by one; the rest are counted
MAX_UNKNOWN_WARNINGS = 50
#: every view (yaw°, pitch°): what a default ``Over``/``Under`` constraint covers
WHOLE_VIEW_SPACE = ((-180.0, -90.0), (180.0, -90.0), (180.0, 90.0), (-180.0, 90.0))

#: the views the canvas is sized over (degrees), and the step its half-size is rounded up to (pixels)
CANVAS_YAWS = tuple(float(y) for y in range(-180, 180, 30))
CANVAS_PITCHES = tuple(float(p) for p in range(-90, 91, 30))
CANVAS_STEP = 16.0
#: a point turning between two sampled views 30° apart reaches up to 1/cos(15°) − 1 ≈ 3.5% further
CANVAS_SAMPLING_MARGIN = 1.04

_XSI_NIL = "{http://www.w3.org/2001/XMLSchema-instance}nil"
_GENERATED_ID = re.compile(r"stroke-\d+")


#: what `import_rivers` returns: the model, what did not carry over (each warning naming its element
#: path), and the strokes whose key drawings were resampled to a common handle count
RiversImport = ImportResult


# ----------------------------------------------------------------------------------------------------
# the structure of a save file: which children each element may have

class _Leaf:
    """An element holding text only."""


class _Opaque:
    """A known element whose contents twofold does not read: warned about when not empty."""

    def __init__(self, why: str) -> None:
        self.why = why


LEAF = _Leaf()
#: what a child element is: text, opaque, an element of a named type, or (item tag, item type): a list of
#: like elements, each named in paths with its 1-based index
Spec = Union[_Leaf, _Opaque, str, tuple[str, str]]

_VEC: dict[str, Spec] = {"X": LEAF, "Y": LEAF}
_TYPES: dict[str, dict[str, Spec]] = {
    "root": {
        "gridMin": "vec", "gridMax": "vec", "numFrames": LEAF,
        "billboards": ("BillboardData", "billboard"),
        "guide3DModel": _Opaque("a tracing guide, not part of the cartoon"),
        "guideImages": _Opaque("tracing guides, not part of the cartoon"),
        "guideOffsetX": LEAF, "guideOffsetY": LEAF, "guideOffsetZ": LEAF, "guideScale": LEAF,
    },
    "vec": _VEC,
    "billboard": {"moveIn3D": LEAF, "strokes": ("StrokeData", "stroke")},
    "stroke": {
        "ID": LEAF, "name": LEAF, "booleanExp": LEAF, "sameZOrder": LEAF,
        "fillColor": "color", "lineColor": "color", "lineThickness": LEAF,
        "mirrorBottomToTop": LEAF, "mirrorFrontToBack": LEAF, "mirrorLeftHemisphere": LEAF,
        "rotateTopAndBottom": LEAF, "defaultVisibility": LEAF,
        "visibilityPolygons": ("Polygon", "polygon"),
        "overlapConstraints": ("OverlapConstraintData", "overlap"),
        "frames": ("StrokeFrameData", "frame"),
        "hysteresisBlocks": _Opaque("meaning unknown; not imported"),
    },
    "color": {"R": LEAF, "G": LEAF, "B": LEAF, "A": LEAF},
    "overlap": {
        "defaultType": LEAF, "overPolygons": ("Polygon", "polygon"), "underPolygons": ("Polygon", "polygon"),
        "underId": LEAF, "overId": LEAF,
    },
    "polygon": {
        "SerializationData": ("ArrayOfVector2", "ring"), "SerializationData2": ("boolean", "leaf"),
        "SerializationEdgesGenerated": LEAF,
    },
    "frame": {"frame": LEAF, "points": ("PointData", "point"),
              "hints": _Opaque("meaning unknown; not imported")},
    "point": {"index": "vec", "spline": "spline"},
    "spline": {"mirroring": LEAF, "handles": ("Handle", "handle"), "Closed": LEAF},
    "handle": {"position": "vec", "smoothingType": LEAF, "segmentToNextHandleSmoothingType": LEAF,
               "segmentToNextHandleSurfaceType": LEAF},
}
#: element types that are themselves lists: a polygon's ring is a list of <Vector2>
_LIST_TYPES: dict[str, tuple[str, str]] = {"ring": ("Vector2", "vec")}


def _items(parent: ET.Element | None, tag: str, path: str) -> Iterator[tuple[ET.Element, str]]:
    """The children of ``parent`` named ``tag``, each with its path (1-based index)."""
    if parent is None:
        return
    n = 0
    for child in parent:
        if child.tag == tag:
            n += 1
            yield child, f"{path}/{tag}[{n}]"


@dataclass
class _Key:
    yaw_deg: float
    pitch_deg: float
    time: float
    points: NDArray[np.float64]
    sharp: NDArray[np.bool_]
    closed: bool
    path: str


@dataclass
class _RawStroke:
    rivers_id: int
    name: str
    path: str
    billboard: int
    move_in_3d: bool
    elem: ET.Element
    keys: list[_Key] = field(default_factory=list)


class _Reader:
    """One import: the parsed tree, the source's name, and the warnings collected on the way."""

    def __init__(self, root: ET.Element, source: str) -> None:
        self.root = root
        self.source = source
        self.warnings: list[str] = []
        self.unknown_listed = 0
        self.unknown_left_out = 0
        #: gridMax (X, Y): the steps that make yaw 180° and pitch 90°
        self.grid: tuple[float, float] = (1.0, 1.0)

    # -- messages ---------------------------------------------------------------------------------

    def warn(self, path: str, message: str) -> None:
        self.warnings.append(f"{path}: {message}")

    def error(self, path: str, message: str) -> FileFormatError:
        return FileFormatError(f"{self.source}: {path}: {message}")

    def _unknown(self, path: str, what: str) -> None:
        if self.unknown_listed >= MAX_UNKNOWN_WARNINGS:
            self.unknown_left_out += 1
        else:
            self.unknown_listed += 1
            self.warn(path, what)

    # -- structure check: every element and attribute twofold does not know ------------------------

    def check_structure(self, elem: ET.Element, type_name: str, path: str) -> None:
        self._check_attributes(elem, path)
        if type_name == "leaf":
            self._check_leaf(elem, path)
            return
        if type_name in _LIST_TYPES:
            tag, item_type = _LIST_TYPES[type_name]
            self._check_list(elem, tag, item_type, path)
            return
        spec = _TYPES[type_name]
        seen: set[str] = set()
        for child in elem:
            tag = child.tag if isinstance(child.tag, str) else str(child.tag)
            cpath = f"{path}/{tag}"
            if tag not in spec:
                self._unknown(cpath, f"unknown element <{tag}>, ignored")
                continue
            if tag in seen:
                self.warn(cpath, f"a second <{tag}>; only the first is read")
                continue
            seen.add(tag)
            kind = spec[tag]
            if isinstance(kind, _Leaf):
                self._check_attributes(child, cpath)
                self._check_leaf(child, cpath)
            elif isinstance(kind, _Opaque):
                self._check_attributes(child, cpath)
                if len(child) or (child.text or "").strip():
                    self.warn(cpath, f"<{tag}> has contents: {kind.why}")
            elif isinstance(kind, tuple):
                self._check_attributes(child, cpath)
                self._check_list(child, kind[0], kind[1], cpath)
            else:
                self.check_structure(child, kind, cpath)
        self._check_no_text(elem, path)

    def _check_list(self, elem: ET.Element, item_tag: str, item_type: str, path: str) -> None:
        n = 0
        for child in elem:
            if child.tag == item_tag:
                n += 1
                self.check_structure(child, item_type, f"{path}/{item_tag}[{n}]")
            else:
                self._unknown(f"{path}/{child.tag}", f"unknown element <{child.tag}> (expected <{item_tag}>), ignored")
        self._check_no_text(elem, path)

    def _check_no_text(self, elem: ET.Element, path: str) -> None:
        text = (elem.text or "").strip()
        if text:
            self._unknown(path, f"unexpected text {text[:40]!r} in <{elem.tag}>, ignored")

    def _check_leaf(self, elem: ET.Element, path: str) -> None:
        for child in elem:
            self._unknown(f"{path}/{child.tag}", f"unknown element <{child.tag}> inside <{elem.tag}>, ignored")

    def _check_attributes(self, elem: ET.Element, path: str) -> None:
        for name in elem.attrib:
            if name != _XSI_NIL:
                self._unknown(f"{path}/@{name}", f"unknown attribute {name!r}, ignored")

    # -- values -----------------------------------------------------------------------------------

    @staticmethod
    def text(parent: ET.Element, tag: str) -> str | None:
        """The stripped text of ``parent``'s first ``tag`` child; None when absent or xsi:nil."""
        child = parent.find(tag)
        if child is None or child.get(_XSI_NIL, "").strip().lower() == "true":
            return None
        return (child.text or "").strip()

    def number(self, parent: ET.Element, tag: str, path: str, default: float | None = None) -> float:
        """The number in ``parent``'s ``tag`` child; without a ``default`` the child is required."""
        raw = self.text(parent, tag)
        if raw is None:
            if default is None:
                raise self.error(path, f"missing required element <{tag}>")
            self.warn(f"{path}/{tag}", f"missing; {default:g} assumed")
            return default
        try:
            value = float(raw)
        except ValueError:
            raise self.error(f"{path}/{tag}", f"expected a number, found {raw!r}") from None
        if not math.isfinite(value):
            raise self.error(f"{path}/{tag}", f"expected a finite number, found {raw!r}")
        return value

    def integer(self, parent: ET.Element, tag: str, path: str) -> int:
        value = self.number(parent, tag, path)
        if not value.is_integer():
            raise self.error(f"{path}/{tag}", f"expected a whole number, found {value!r}")
        return int(value)

    def flag(self, parent: ET.Element, tag: str, path: str, default: bool) -> bool:
        raw = self.text(parent, tag)
        if raw is None:
            self.warn(f"{path}/{tag}", f"missing; {str(default).lower()} assumed")
            return default
        if raw.lower() in ("true", "1"):
            return True
        if raw.lower() in ("false", "0"):
            return False
        raise self.error(f"{path}/{tag}", f"expected true or false, found {raw!r}")

    def vec(self, parent: ET.Element, tag: str, path: str) -> tuple[float, float]:
        child = parent.find(tag)
        if child is None:
            raise self.error(path, f"missing required element <{tag}>")
        return self.number(child, "X", f"{path}/{tag}"), self.number(child, "Y", f"{path}/{tag}")

    def color(self, parent: ET.Element, tag: str, path: str, default: tuple[float, ...]) -> tuple[float, ...]:
        child = parent.find(tag)
        if child is None:
            self.warn(f"{path}/{tag}", f"missing; RGBA {default} assumed")
            return default
        out = []
        for c, d in zip("RGBA", default, strict=True):
            v = self.number(child, c, f"{path}/{tag}", default=d)
            if not 0.0 <= v <= 1.0:
                self.warn(f"{path}/{tag}/{c}", f"{v:g} is outside 0..1; clamped")
                v = min(max(v, 0.0), 1.0)
            out.append(v)
        return tuple(out)


# ----------------------------------------------------------------------------------------------------
# reading

def _parse(data: bytes, source: str) -> ET.Element:
    """The root element of ``data``; malformed XML names line and column, a DTD is refused."""
    import defusedxml
    from defusedxml.ElementTree import fromstring

    try:
        return fromstring(data, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except defusedxml.DTDForbidden as e:
        raise FileFormatError(
            f"{source}: refused: the file has a document type declaration (<!DOCTYPE {e.name}>). Rivers save "
            "files never have one, and the entities it may declare could expand without bound (an 'XML bomb') "
            "or read other files") from None
    except (defusedxml.EntitiesForbidden, defusedxml.ExternalReferenceForbidden) as e:
        raise FileFormatError(f"{source}: refused: the file declares XML entities or external references ({e}); "
                              "Rivers save files have none") from None
    except ET.ParseError as e:
        line, col = e.position
        what = str(e).split(": line ")[0]
        raise FileFormatError(f"{source}: line {line}, column {col + 1}: not well-formed XML: {what}") from None


def _css(rgba: tuple[float, ...], with_alpha: bool = False) -> str:
    """``#rrggbb``, or ``#rrggbbaa`` when ``with_alpha`` and the alpha is below 1."""
    parts = list(rgba[:4] if with_alpha and rgba[3] < 1.0 else rgba[:3])
    return "#" + "".join(f"{round(c * 255):02x}" for c in parts)


def _style(fill: tuple[float, ...], line: tuple[float, ...], width: float) -> Style:
    """Fill and line colours (RGBA 0–1) and width as a `Style`; alpha 0 or width 0 is not painted."""
    fill_a = fill[3] if fill[3] > 0 else None
    line_a = line[3] if line[3] > 0 and width > 0 else None
    alphas = {a for a in (fill_a, line_a) if a is not None}
    if len(alphas) <= 1:
        opacity = alphas.pop() if alphas else 1.0
        return Style(fill=_css(fill) if fill_a is not None else None,
                     stroke=_css(line) if line_a is not None else None,
                     stroke_width=width, opacity=opacity)
    # different alphas cannot share one opacity: each colour keeps its own
    return Style(fill=_css(fill, True), stroke=_css(line, True), stroke_width=width, opacity=1.0)


def _quote(stroke_id: str) -> str:
    """A stroke id as a Boolean operand: bare when the expression parser reads it as that one name."""
    try:
        tree = parse_expression(stroke_id)
    except BooleanSyntaxError:
        tree = None
    return stroke_id if isinstance(tree, Name) and tree.name == stroke_id else f'"{stroke_id}"'


def _plain_name(name: str) -> bool:
    return bool(name) and name == name.strip() and '"' not in name and len(name) <= 200


class _Importer(_Reader):
    def run(self, name: str, filename: str) -> RiversImport:
        root_path = f"/{self.root.tag}"
        self.check_structure(self.root, "root", root_path)
        if self.unknown_left_out:
            self.warn(root_path, f"{self.unknown_left_out} more unknown elements or attributes, not listed")

        gmax = self.vec(self.root, "gridMax", root_path)
        if gmax[0] <= 0 or gmax[1] <= 0:
            raise self.error(f"{root_path}/gridMax", f"expected positive X and Y, found ({gmax[0]:g}, {gmax[1]:g})")
        if self.root.find("gridMin") is not None:
            gmin = self.vec(self.root, "gridMin", root_path)
            if gmin != (-gmax[0], -gmax[1]):
                self.warn(f"{root_path}/gridMin", f"({gmin[0]:g}, {gmin[1]:g}) is not the mirror of gridMax "
                          f"({gmax[0]:g}, {gmax[1]:g}); yaw = X·180/{gmax[0]:g} and pitch = Y·90/{gmax[1]:g} "
                          "are used all the same")
        self.grid = gmax

        raws = self.read_strokes(root_path)
        ids = self.assign_ids(raws)
        by_name: dict[str, list[_RawStroke]] = {}
        for r in raws:
            if r.name:
                by_name.setdefault(r.name, []).append(r)
        by_rivers_id = {r.rivers_id: r for r in raws}

        strokes: list[Stroke] = []
        resampled: list[str] = []
        imported: dict[int, str] = {}  # rivers ID -> twofold id, strokes that made it into the model
        built: list[tuple[_RawStroke, Stroke]] = []
        for r in raws:
            stroke = self.build_stroke(r, ids[r.rivers_id], resampled)
            if stroke is not None:
                built.append((r, stroke))
                imported[r.rivers_id] = stroke.id
        # references, now that the strokes are known
        for r, stroke in built:
            stroke = self.resolve_references(r, stroke, imported, by_name)
            strokes.append(stroke)
        strokes = self.break_cycles(strokes, [r for r, _ in built])

        groups: list[Group] = []
        members: dict[int, list[str]] = {}
        for r in raws:
            if r.rivers_id in imported:
                members.setdefault(r.billboard, []).append(imported[r.rivers_id])
        for b, member_ids in members.items():
            groups.append(Group(f"group-{b}", tuple(member_ids)))

        constraints = self.read_constraints(raws, imported, by_rivers_id)

        model = Model(
            tuple(strokes), tuple(groups), Canvas(512.0, 512.0, "#ffffff"),
            Metadata(name=name or None,
                     description=f"imported from the Rivers et al. (2010) designer file {filename}"),
            constraints=tuple(constraints),
        )
        model = replace(model, canvas=self.canvas(model), timeline=self.timeline(model, root_path))
        problems = model_problems(model)
        if problems:  # a rule this importer does not yet know it can break: say so rather than hand it on
            raise FileFormatError(f"{self.source}: the imported model breaks twofold's rules:\n"
                                  + "\n".join(f"  {ptr}: {msg}" for ptr, msg in problems))
        return RiversImport(model, tuple(self.warnings), tuple(resampled))

    def timeline(self, model: Model, root_path: str) -> Timeline | None:
        """``numFrames`` as the timeline's length, made long enough to hold the last key (the designer's
        own files have keys at frame ``numFrames``, so its frames run 0 … numFrames)."""
        if self.root.find("numFrames") is None:
            return None
        n = self.integer(self.root, "numFrames", root_path)
        if n < 1:
            self.warn(f"{root_path}/numFrames", f"{n} frames: no timeline is kept")
            return None
        last = max((k.time for s in model.strokes for k in s.keys), default=0.0)
        return Timeline(max(n, int(math.floor(last)) + 1))

    def break_cycles(self, strokes: list[Stroke], raws: list[_RawStroke]) -> list[Stroke]:
        """Booleans and sameZOrder that refer round in a circle: the last stroke of each cycle lets go."""
        index = {s.id: i for i, s in enumerate(strokes)}
        by_name: dict[str, list[int]] = {}
        for i, s in enumerate(strokes):
            if s.name:
                by_name.setdefault(s.name, []).append(i)

        def boolean_uses(i: int) -> list[int]:
            text = strokes[i].boolean
            if not text:
                return []
            out = []
            for n in names(parse_expression(text)):
                hit = resolve_name(n.name, index, by_name)
                if isinstance(hit, int) and hit != i:
                    out.append(hit)
            return out

        def same_uses(i: int) -> list[int]:
            target = strokes[i].same_depth_as
            return [index[target]] if target in index else []

        for field_name, uses, what in (("boolean", boolean_uses, "Boolean expression"),
                                       ("same_depth_as", same_uses, "sameZOrder")):
            while True:
                graph = {i: [(j, i) for j in uses(i)] for i in range(len(strokes))}
                loop = find_cycle(graph)
                if loop is None:
                    break
                last = max(loop)
                chain = " -> ".join(strokes[i].id for i in [*loop, loop[0]])
                tag = "booleanExp" if field_name == "boolean" else "sameZOrder"
                self.warn(f"{raws[last].path}/{tag}", f"{self._who(raws[last])}: its {what} closes a cycle "
                                                      f"({chain}); not imported")
                strokes[last] = (replace(strokes[last], boolean=None) if field_name == "boolean"
                                 else replace(strokes[last], same_depth_as=None))
        return strokes

    # -- strokes ----------------------------------------------------------------------------------

    def read_strokes(self, root_path: str) -> list[_RawStroke]:
        raws: list[_RawStroke] = []
        seen: dict[int, str] = {}
        billboards = self.root.find("billboards")
        if billboards is None:
            self.warn(root_path, "no <billboards>: the model has no strokes")
        for bi, (bb, bpath) in enumerate(_items(billboards, "BillboardData", f"{root_path}/billboards"), start=1):
            move = self.flag(bb, "moveIn3D", bpath, True)
            for se, spath in _items(bb.find("strokes"), "StrokeData", f"{bpath}/strokes"):
                rid = self.integer(se, "ID", spath)
                if rid in seen:
                    raise self.error(f"{spath}/ID", f"stroke ID {rid} is already used by {seen[rid]}; overlap "
                                                    "constraints name strokes by ID, so it must be unique")
                seen[rid] = spath
                raw = _RawStroke(rid, self.text(se, "name") or "", spath, bi, move, se)
                raw.keys = self.read_keys(raw)
                raws.append(raw)
        return raws

    def read_keys(self, raw: _RawStroke) -> list[_Key]:
        keys: list[_Key] = []
        gx, gy = self.grid
        unknown_mirroring: set[str] = set()
        straight: set[str] = set()
        surface: set[str] = set()
        for fe, fpath in _items(raw.elem.find("frames"), "StrokeFrameData", f"{raw.path}/frames"):
            time = self.number(fe, "frame", fpath)
            for pe, ppath in _items(fe.find("points"), "PointData", f"{fpath}/points"):
                ix, iy = self.vec(pe, "index", ppath)
                yaw, pitch = ix * 180.0 / gx, iy * 90.0 / gy
                if abs(yaw) > 180.0 or abs(pitch) > 90.0:
                    self.warn(ppath, f"grid index ({ix:g}, {iy:g}) is outside the view grid (±{gx:g}, ±{gy:g}); "
                                     "key skipped")
                    continue
                spline = pe.find("spline")
                if spline is None:
                    raise self.error(ppath, "missing required element <spline>")
                spath = f"{ppath}/spline"
                mirroring = self.text(spline, "mirroring")
                if mirroring not in (None, "None"):
                    unknown_mirroring.add(mirroring)
                closed = self.flag(spline, "Closed", spath, True)
                pts, sharp = [], []
                for he, hpath in _items(spline.find("handles"), "Handle", f"{spath}/handles"):
                    pts.append(self.vec(he, "position", hpath))
                    smoothing = self.text(he, "smoothingType") or "Smooth"
                    if smoothing not in ("Smooth", "Sharp"):
                        self.warn(f"{hpath}/smoothingType", f"unknown value {smoothing!r}; Smooth assumed")
                    sharp.append(smoothing == "Sharp")
                    seg = self.text(he, "segmentToNextHandleSmoothingType")
                    if seg not in (None, "Smooth"):
                        straight.add(seg)
                    surf = self.text(he, "segmentToNextHandleSurfaceType")
                    if surf not in (None, "Sharp", "Smooth"):
                        surface.add(surf)
                need = min_spline_points(closed)
                if len(pts) < need:
                    self.warn(spath, f"{len(pts)} handles, but a {'closed' if closed else 'open'} stroke needs at "
                                     f"least {need}; key ({yaw:g}°, {pitch:g}°) at time {time:g} skipped")
                    continue
                slot = (*view_key(yaw, pitch), time)
                dup = next((k for k in keys if (*view_key(k.yaw_deg, k.pitch_deg), k.time) == slot), None)
                if dup is not None:
                    self.warn(ppath, f"a second key at view ({yaw:g}°, {pitch:g}°), time {time:g}; the first "
                                     f"({dup.path}) is kept")
                    continue
                keys.append(_Key(yaw, pitch, time, np.array(pts, dtype=float), np.array(sharp, dtype=bool),
                                 closed, ppath))
        who = self._who(raw)
        if unknown_mirroring:
            self.warn(raw.path, f"{who}: spline mirroring {', '.join(sorted(unknown_mirroring))} is not supported; "
                                "the handles are drawn as they are")
        if straight:
            self.warn(raw.path, f"{who}: segmentToNextHandleSmoothingType {', '.join(sorted(straight))} is not "
                                "supported; the segments are drawn smooth")
        if surface:
            self.warn(raw.path, f"{who}: segmentToNextHandleSurfaceType {', '.join(sorted(surface))} (meaning "
                                "unknown) is ignored")
        return keys

    @staticmethod
    def _who(raw: _RawStroke) -> str:
        return f"stroke {raw.name!r} (ID {raw.rivers_id})" if raw.name else f"stroke ID {raw.rivers_id}"

    def assign_ids(self, raws: list[_RawStroke]) -> dict[int, str]:
        """Stroke ids: the name where it is unique and plain, else ``stroke-<ID>``."""
        counts: dict[str, int] = {}
        for r in raws:
            counts[r.name] = counts.get(r.name, 0) + 1
        ids: dict[int, str] = {}
        for r in raws:
            own = f"stroke-{r.rivers_id}"
            usable = (_plain_name(r.name) and counts[r.name] == 1
                      and (not _GENERATED_ID.fullmatch(r.name) or r.name == own))
            ids[r.rivers_id] = r.name if usable else own
        for name, n in counts.items():
            if name and n > 1:
                self.warn("/" + self.root.tag, f"{n} strokes are named {name!r}; they get ids stroke-<ID>, and "
                                               "references to the name are ambiguous")
        return ids

    def build_stroke(self, raw: _RawStroke, stroke_id: str, resampled: list[str]) -> Stroke | None:
        se, path, who = raw.elem, raw.path, self._who(raw)
        if not raw.keys:
            self.warn(path, f"{who} has no usable key drawings; not imported")
            return None
        closed = raw.keys[0].closed
        if any(k.closed != closed for k in raw.keys):
            odd = next(k for k in raw.keys if k.closed != closed)
            self.warn(odd.path, f"{who}: Closed is {str(odd.closed).lower()} here but {str(closed).lower()} in its "
                                "first key; the stroke is drawn " + ("closed" if closed else "open"))
        points, changed = common_count([k.points for k in raw.keys], "spline", closed, [k.sharp for k in raw.keys])
        sharps = [k.sharp for k in raw.keys]
        if changed:
            resampled.append(stroke_id)
            if any(s.any() for s in sharps):
                self.warn(path, f"{who}: resampled to one handle count; its sharp handles become smooth")
            sharps = [np.zeros(len(p), dtype=bool) for p in points]
        keys = tuple(KeyDrawing(k.yaw_deg, k.pitch_deg, p, k.time, s)
                     for k, p, s in zip(raw.keys, points, sharps, strict=True))

        fill = self.color(se, "fillColor", path, (1.0, 1.0, 1.0, 1.0))
        line = self.color(se, "lineColor", path, (0.0, 0.0, 0.0, 1.0))
        width = self.number(se, "lineThickness", path, default=2.0)
        if width < 0:
            self.warn(f"{path}/lineThickness", f"{width:g} is negative; 0 (no line) used")
            width = 0.0

        derive = DeriveSwitches(
            reverse=self.flag(se, "mirrorFrontToBack", path, True),
            poles=self.flag(se, "rotateTopAndBottom", path, True),
            symmetric=self.flag(se, "mirrorLeftHemisphere", path, False),
        )
        if self.flag(se, "mirrorBottomToTop", path, False):
            between = [k for k in keys if 0.0 < abs(k.pitch_deg) < 90.0]
            poles_only = [k for k in keys if abs(k.pitch_deg) == 90.0]
            if between or (poles_only and not (derive.reverse and derive.poles)):
                where = between or poles_only
                views = ", ".join(sorted({f"({k.yaw_deg:g}°, {k.pitch_deg:g}°)" for k in where}))
                self.warn(f"{path}/mirrorBottomToTop",
                          f"{who}: mirrorBottomToTop (a key at pitch p gives one at −p, mirrored top to bottom) has "
                          f"no twofold equivalent; the views it would derive from {views} are not made")

        vis_text = self.text(se, "defaultVisibility")
        if vis_text is None:
            self.warn(f"{path}/defaultVisibility", "missing; Visible assumed")
        if vis_text in (None, "Visible", "Invisible"):
            visible = vis_text != "Invisible"
        else:
            self.warn(f"{path}/defaultVisibility", f"unknown value {vis_text!r}; Visible assumed")
            visible = True
        rules = tuple(VisibilityRule(not visible, region)
                      for region in self.regions(se.find("visibilityPolygons"), f"{path}/visibilityPolygons"))

        return Stroke(
            id=stroke_id, keys=keys, name=raw.name or None, style=_style(fill, line, width), closed=closed,
            curve="spline", anchor="auto" if raw.move_in_3d else "none", derive=derive,
            visible=visible, visibility=rules,
        )

    def resolve_references(self, raw: _RawStroke, stroke: Stroke, imported: dict[int, str],
                           by_name: dict[str, list[_RawStroke]]) -> Stroke:
        """``booleanExp`` and ``sameZOrder``: designer names turned into the ids of imported strokes."""
        who = self._who(raw)

        def target(name: str, where: str) -> tuple[str | None, str | None]:
            """The id a designer name refers to, or None and why not."""
            hits = [h for h in by_name.get(name, []) if h.rivers_id in imported]
            if not hits:
                return None, f"no imported stroke is named {name!r}"
            if len(hits) > 1:
                self.warn(where, f"{who}: {len(hits)} strokes are named {name!r}; the first ({self._who(hits[0])}) "
                                 "is used")
            return imported[hits[0].rivers_id], None

        boolean = None
        text = self.text(raw.elem, "booleanExp")
        if text:
            where = f"{raw.path}/booleanExp"
            try:
                tree = parse_expression(text)
            except BooleanSyntaxError as e:
                self.warn(where, f"{who}: Boolean expression {text!r} not imported (column {e.column}: {e.detail}); "
                                 "the stroke draws itself")
            else:
                spans, missing = [], []
                for n in names(tree):
                    tid, why = target(n.name, where)
                    if tid is None:
                        missing.append(f"column {n.column}: {why}")
                        continue
                    start = n.column - 1
                    end = start + len(n.name) + (2 if text[start] == '"' else 0)
                    spans.append((start, end, _quote(tid)))
                if missing:
                    self.warn(where, f"{who}: Boolean expression {text!r} not imported ({'; '.join(missing)}); "
                                     "the stroke draws itself")
                else:
                    boolean = text
                    for start, end, rep in sorted(spans, reverse=True):
                        boolean = boolean[:start] + rep + boolean[end:]

        same = None
        name = self.text(raw.elem, "sameZOrder")
        if name:
            where = f"{raw.path}/sameZOrder"
            same, why = target(name, where)
            if why:
                self.warn(where, f"{who}: sameZOrder not imported: {why}")
            elif same == stroke.id:
                self.warn(where, f"{who}: sameZOrder names the stroke itself; ignored")
                same = None
        return replace(stroke, boolean=boolean, same_depth_as=same)

    # -- view-space polygons ----------------------------------------------------------------------

    def regions(self, container: ET.Element | None, path: str) -> list[Region]:
        """Each ring of each ``Polygon`` in ``container``, in degrees."""
        out: list[Region] = []
        gx, gy = self.grid
        for pe, ppath in _items(container, "Polygon", path):
            flags = [(b.text or "").strip().lower() for b, _ in
                     _items(pe.find("SerializationData2"), "boolean", f"{ppath}/SerializationData2")]
            rings = list(_items(pe.find("SerializationData"), "ArrayOfVector2", f"{ppath}/SerializationData"))
            for ri, (re_, rpath) in enumerate(rings):
                if ri < len(flags) and flags[ri] != "true":
                    self.warn(rpath, f"a ring whose flag is {flags[ri]!r} (a hole?): not supported, ring ignored")
                    continue
                verts = [(x * 180.0 / gx, y * 90.0 / gy)
                         for x, y in (self._xy(v, vpath) for v, vpath in _items(re_, "Vector2", rpath))]
                if len(verts) < 3:
                    self.warn(rpath, f"a polygon of {len(verts)} points covers no views; ignored")
                    continue
                pitch = [p for _, p in verts]
                if max(abs(p) for p in pitch) > 90.0:
                    self.warn(rpath, "reaches past pitch ±90; clamped to the view grid")
                    verts = [(y, min(max(p, -90.0), 90.0)) for y, p in verts]
                out.append(Region(np.array(verts, dtype=float)))
        return out

    def _xy(self, v: ET.Element, path: str) -> tuple[float, float]:
        return self.number(v, "X", path), self.number(v, "Y", path)

    def read_constraints(self, raws: list[_RawStroke], imported: dict[int, str],
                         by_rivers_id: dict[int, _RawStroke]) -> list[OverlapConstraint]:
        out: list[OverlapConstraint] = []
        k = 0
        whole = Region(np.array(WHOLE_VIEW_SPACE))
        for r in raws:
            for ce, cpath in _items(r.elem.find("overlapConstraints"), "OverlapConstraintData",
                                    f"{r.path}/overlapConstraints"):
                k += 1
                over_id, under_id = self.integer(ce, "overId", cpath), self.integer(ce, "underId", cpath)
                missing = [i for i in (over_id, under_id) if i not in imported]
                if missing:
                    what = " and ".join(f"ID {i}" + ("" if i in by_rivers_id else " (no such stroke)")
                                        for i in missing)
                    self.warn(cpath, f"overlap constraint names {what}, not in the model; constraint skipped")
                    continue
                if over_id == under_id:
                    self.warn(cpath, f"overlap constraint puts stroke ID {over_id} over itself; skipped")
                    continue
                over, under = imported[over_id], imported[under_id]
                default = self.text(ce, "defaultType") or "Default3D"
                if default not in ("Default3D", "Over", "Under"):
                    self.warn(f"{cpath}/defaultType", f"unknown value {default!r}; Default3D (depth decides outside "
                                                      "the polygons) assumed")
                    default = "Default3D"
                over_regions = self.regions(ce.find("overPolygons"), f"{cpath}/overPolygons")
                under_regions = self.regions(ce.find("underPolygons"), f"{cpath}/underPolygons")
                # the polygons override the default: they come first, so a cycle drops the default
                parts: list[tuple[str, str, Region]] = []
                if default != "Over":
                    parts += [(over, under, g) for g in over_regions]
                if default != "Under":
                    parts += [(under, over, g) for g in under_regions]
                if default == "Over":
                    parts.append((over, under, whole))
                elif default == "Under":
                    parts.append((under, over, whole))
                if not parts:
                    self.warn(cpath, "overlap constraint with no polygons and default Default3D has no effect; "
                                     "skipped")
                    continue
                for j, (above, below, region) in enumerate(parts, start=1):
                    cid = f"overlap-{k}" if len(parts) == 1 else f"overlap-{k}.{j}"
                    out.append(OverlapConstraint(above, below, region, cid))
        return out

    # -- canvas -----------------------------------------------------------------------------------

    @staticmethod
    def canvas(model: Model) -> Canvas:
        """A square canvas, centred on the origin, that holds the model in every view and at every key time.

        The drawn keys alone are not enough: between the front and side views a figure reaches further
        (the Alien's feet and hands, by a quarter), so the model is posed over a grid of views and the
        reach of its Bézier control points, which bound the curves, is taken.
        """
        from twofold.evaluate.pose import Evaluator

        if not any(s.keys for s in model.strokes):
            return Canvas(512.0, 512.0, "#ffffff")
        # a throwaway evaluator: the model it would be cached under is not the one returned
        ev = Evaluator(model)
        centre = np.array([model.canvas.width / 2.0, model.canvas.height / 2.0])
        times = sorted({k.time for s in model.strokes for k in s.keys})
        reach = 0.0
        for time in times:
            for pitch in CANVAS_PITCHES:
                for yaw in CANVAS_YAWS:
                    points, _ = ev.pose_arrays(yaw, pitch, 0.0, time)
                    if len(points):
                        reach = max(reach, float(np.abs(np.asarray(points) - centre).max()))
        width = max(s.style.stroke_width for s in model.strokes)
        side = 2.0 * CANVAS_STEP * math.ceil((reach * CANVAS_SAMPLING_MARGIN + width) / CANVAS_STEP)
        return Canvas(max(side, CANVAS_STEP * 2), max(side, CANVAS_STEP * 2), "#ffffff")


def import_rivers(path: str | os.PathLike[str]) -> RiversImport:
    """Read a Rivers designer save file (``Cartoon03SaveData`` XML) into a twofold `Model`.

    Returns the model, the warnings (each naming the element path of what did not carry over exactly)
    and the ids of the strokes whose keys were resampled to a common handle count.

    Raises
    ------
    FileFormatError
        No such file, not well-formed XML (with line and column), a document type declaration (refused:
        entities could expand without bound), another root element, or a required value missing or not
        a number (with its element path).
    """
    p = Path(path)
    data = read_input(p, "a Rivers save file", MAX_FILE_BYTES)
    root = _parse(data, str(p))
    tag = root.tag if isinstance(root.tag, str) else ""
    if tag != ROOT:
        raise FileFormatError(f"{p}: not a Rivers designer save file: the root element is <{tag}>, "
                              f"expected <{ROOT}>")
    return _Importer(root, str(p)).run(p.stem, p.name)
