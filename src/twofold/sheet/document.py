"""The sheet document: one JSON file <-> `twofold.sheet.model.Sheet` (see ``docs/sheet-format.md``).

A sheet document is one UTF-8 JSON file (``"format": "twofold-sheet"``, ``"version": 1``) that names
the front and back SVG (or holds them inline) and lists the operations on the sheet. Reading checks, in
order: the bytes are UTF-8 JSON (else the line and column), every number is finite, the format and
version, the JSON Schema shipped beside this module (unknown and missing fields, types, ranges, point
counts), then the rules a schema cannot say: keys in time order, regions of interest that are simple
polygons with an area, lines through two distinct points, twist lines that do not cross, handle
positions that match the handles, unique operation ids, a background colour the renderers read, smooth
tracks that stay in range between their keys, and (when the sheet's folder is known) SVG files that
exist. The SVGs themselves are not read here: `twofold.sheet.art` does that when the sheet is
evaluated. Every problem is reported with its JSON pointer; a sheet is built only from a document
without problems. Writing is atomic.
"""

from __future__ import annotations

import json
import math
import os
import re
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from twofold.errors import FileFormatError, ModelError, SheetError, SheetFileError
from twofold.io.atomic import write_text_atomic
from twofold.io.jsonfile import (
    describe,
    document_text,
    dumps,
    header_problems,
    parse_json,
    pointer,
    schema_problems,
)

# The scene's track rule (keys in increasing time, no easing on the last key) is used, not copied, so
# that every keyframed value in twofold is checked and worded one way.
from twofold.scene.document import _track_problems
from twofold.scene.keyframes import TrackCurve, _num, document_from_track, track_from_document
from twofold.sheet.model import (
    ArtSource,
    Fold,
    FoldLineKey,
    Handles,
    MeshSettings,
    Operation,
    Refinement,
    Roll,
    Sheet,
    SheetOutput,
    Twist,
)

FORMAT = "twofold-sheet"
VERSION = 1
SCHEMA_FILE = "twofold-sheet-v1.schema.json"

#: the operation types, in the order the format documents them
OPERATION_TYPES: tuple[str, ...] = ("roll", "twist", "fold", "handles")

#: samples per segment when a smooth track is checked for overshooting its range between keys
OVERSHOOT_SAMPLES = 64

Problem = tuple[str, str]

#: what a range is for, said after a number out of range (the field's name is the last in its pointer)
_RANGE_NOTES: dict[str, str] = {
    "amount": "0 shows the front, 1 the back",
    "cylinder": "0 rolls flat, 1 is the strongest cylindrical depth cue",
    "angle": "degrees: 0 is flat, 180 folded flat over the line",
    "alpha": "radians of the cosine family over the strip, π to 2.8π in the paper",
    "beta": "radians between neighbouring curves; the paper uses π/2",
    "theta": "degrees between the crease and the Bézier's control arms",
    "length": "pixels from the crease's end to its control point",
    "boundary_step": "pixels",
    "interior_step": "pixels",
    "width": "pixels",
    "height": "pixels",
    "fps": "frames per second",
    "duration": "seconds",
}

#: point counts, by the schema title of the array that has the wrong number of items
_COUNT_MESSAGES: dict[str, str] = {
    "point": "{n} numbers, but a point is [x, y]",
    "line": "{n} points, but a line is given by exactly 2 points, [[x1, y1], [x2, y2]]",
    "corners": "{n} points, but a roll needs exactly 4 corners: a, c, b and d, in the order they are "
               "marked on the silhouette",
    "lines": "{n} lines, but a twist needs exactly 2: the two boundaries of the strip that twists",
    "roi": "{n} points, but a region of interest is a polygon of at least 3 points",
    "handles": "no handles: a handles operation needs at least one point to drag",
    "keys": "no keys: a track needs at least one key",
}


# ---------------------------------------------------------------------------------------------- reading


@lru_cache(maxsize=1)
def schema() -> dict[str, Any]:
    """The JSON Schema of version 1 of the sheet format, as shipped in the package."""
    text = resources.files("twofold.sheet").joinpath("schema", SCHEMA_FILE).read_text("utf-8")
    return json.loads(text)


def _bound(v: float) -> str:
    return "π" if v == math.pi else f"{v:g}"


def _range_text(s: dict[str, Any]) -> str:
    """The range a schema node allows, in words: "between 0 and 1", "greater than 0", …"""
    lo, lo_open = (s["minimum"], False) if "minimum" in s else (s.get("exclusiveMinimum"), True)
    hi, hi_open = (s["maximum"], False) if "maximum" in s else (s.get("exclusiveMaximum"), True)
    if lo is not None and hi is not None:
        strictly = "strictly " if lo_open and hi_open else ""
        return f"{strictly}between {_bound(lo)} and {_bound(hi)}"
    if lo is not None:
        return f"greater than {_bound(lo)}" if lo_open else f"at least {_bound(lo)}"
    if hi is not None:
        return f"less than {_bound(hi)}" if hi_open else f"at most {_bound(hi)}"
    return "in range"


def _field_name(where: list[Any]) -> str:
    # a track's key value is reported under the track's own name: /operations/0/amount/keys/1/value
    names = [p for p in where if isinstance(p, str) and p not in ("keys", "value")]
    return names[-1] if names else ""


def _sheet_wording(err: Any, where: list[Any]) -> list[Problem] | None:
    """The sheet format's own wording of some schema errors (the rest is the common one)."""
    kind = err.validator
    at = pointer(where)
    last = where[-1] if where else None
    if kind == "type":
        want = err.validator_value
        if isinstance(want, list) and "object" in want and len(want) == 2:
            if last in ("front", "back"):
                return [(at, "expected the SVG file's path or {\"svg\": \"<svg …>\"} (the SVG text itself), "
                             f"found {describe(err.instance)}")]
            if last == "line":
                return [(at, "expected a line [[x1, y1], [x2, y2]] or "
                             "{\"keys\": [{\"time\": …, \"line\": …}, …]}, "
                             f"found {describe(err.instance)}")]
            other = [w for w in want if w != "object"][0]
            noun = "a number" if other == "number" else "an array"
            return [(at, f"expected {noun} or a track object, found {describe(err.instance)}")]
    if kind in ("minItems", "maxItems"):
        message = _COUNT_MESSAGES.get(err.schema.get("title", ""))
        if message is not None:
            return [(at, message.format(n=len(err.instance)))]
    if kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        name = _field_name(where)
        note = _RANGE_NOTES.get(name)
        tail = f" ({note})" if note else ""
        return [(at, f"{name} {err.instance:g} is out of range: it must be {_range_text(err.schema)}{tail}")]
    if kind == "enum" and len(where) == 3 and where[0] == "operations" and last == "type":
        known = ", ".join(OPERATION_TYPES)
        if isinstance(err.instance, str):
            return [(at, f"unknown operation type {err.instance!r}; the operations are: {known}")]
        return [(at, f"expected an operation type (one of: {known}), found {describe(err.instance)}")]
    if kind == "const" and last == "refine":
        return [(at, "expected false (a straight crease) or {\"theta\": …, \"length\": …} (the Bézier crease), "
                     f"found {describe(err.instance)}")]
    if kind == "minLength":
        what = {"front": "the front SVG's path", "back": "the back SVG's path", "svg": "the SVG text",
                "id": "an operation id"}.get(str(last), "the text")
        return [(at, f"{what} is empty")]
    return None


def _schema_problems(doc: Any) -> list[Problem]:
    return schema_problems(doc, schema(), _sheet_wording)


def _xy(p: Any) -> str:
    return f"({float(p[0]):g}, {float(p[1]):g})"


def _roi_problems(points: list[Any], where: str) -> list[Problem]:
    """A region of interest is a simple polygon with an area (the mesh is cut along it)."""
    pts = np.asarray(points, dtype=np.float64)
    if shapely.MultiPoint(pts).convex_hull.area <= 0.0:
        return [(where, f"the region of interest encloses no area: its {len(pts)} points lie on one line")]
    polygon = shapely.Polygon(pts)
    if polygon.is_valid:
        return []
    reason = shapely.is_valid_reason(polygon)
    hit = re.search(r"\[(\S+) (\S+)\]", reason)
    if hit and "elf-intersection" in reason:
        return [(where, f"the region of interest's outline meets itself at {_xy((hit[1], hit[2]))}: a region "
                        "of interest is a simple polygon, its outline never crossing or touching itself")]
    return [(where, f"the region of interest is not a simple polygon: {reason}")]


def _line_problems(line: list[Any], where: str) -> list[Problem]:
    if np.array_equal(np.asarray(line[0], dtype=float), np.asarray(line[1], dtype=float)):
        return [(where, f"both points of the line are {_xy(line[0])}: a line needs two distinct points")]
    return []


def _overshoot_problems(value: Any, where: str, lo: float, hi: float, name: str) -> list[Problem]:
    """A smooth track whose keys are in range can still leave it between them (Catmull–Rom overshoots)."""
    if not isinstance(value, dict) or value.get("interpolation") != "smooth" or len(value["keys"]) < 3:
        return []  # linear segments and eased ones stay between their keys
    curve = TrackCurve(track_from_document(value))
    u = np.linspace(0.0, 1.0, OVERSHOOT_SAMPLES + 1)[1:-1]
    times = (curve.times[:-1, None] + u[None, :] * np.diff(curve.times)[:, None]).reshape(-1)
    values = curve.sample(times)[:, 0]
    # round-off at a key that sits on the bound is not an overshoot
    tol = 1e-9 * max(1.0, abs(lo), abs(hi))
    bad = np.flatnonzero((values < lo - tol) | (values > hi + tol))
    if len(bad) == 0:
        return []
    i = int(bad[0])
    return [(where, f"the smooth track reaches {name} {values[i]:.4g} at time {times[i]:.4g} s, outside "
                    f"{_bound(lo)}..{_bound(hi)}: a smooth track overshoots its keys (use linear, or move "
                    "the keys)")]


def _keyed_problems(value: Any, where: str, lo: float | None = None, hi: float | None = None,
                    name: str = "") -> list[Problem]:
    out = _track_problems(value, where)
    if not out and lo is not None and hi is not None:
        out += _overshoot_problems(value, where, lo, hi, name)
    return out


def _roll_problems(op: dict[str, Any], where: str) -> list[Problem]:
    out: list[Problem] = []
    corners = op["corners"]
    names = ("a", "c", "b", "d")  # the order they are marked in (§4.1)
    for i in range(4):
        for j in range(i):
            if np.array_equal(np.asarray(corners[i], dtype=float), np.asarray(corners[j], dtype=float)):
                out.append((f"{where}/corners/{i}", f"corner {names[i]} is at {_xy(corners[i])}, where corner "
                                                    f"{names[j]} is: the four corners are distinct points"))
    if "roi" in op:
        out += _roi_problems(op["roi"], f"{where}/roi")
    out += _keyed_problems(op["amount"], f"{where}/amount", 0.0, 1.0, "amount")
    return out


def _twist_problems(op: dict[str, Any], where: str) -> list[Problem]:
    out: list[Problem] = []
    lines = op["lines"]
    for i, line in enumerate(lines):
        out += _line_problems(line, f"{where}/lines/{i}")
    if not out:
        meet = shapely.LineString(lines[0]).intersection(shapely.LineString(lines[1]))
        if not meet.is_empty:
            at = meet.representative_point()
            out.append((f"{where}/lines", f"the twist lines meet at {_xy((at.x, at.y))}: the strip that twists "
                                          "lies between them, so they must not cross or touch"))
    out += _keyed_problems(op["amount"], f"{where}/amount")
    return out


def _fold_problems(op: dict[str, Any], where: str) -> list[Problem]:
    out: list[Problem] = []
    line = op["line"]
    if isinstance(line, dict):
        out += _track_problems(line, f"{where}/line")
        for i, k in enumerate(line["keys"]):
            out += _line_problems(k["line"], f"{where}/line/keys/{i}/line")
    else:
        out += _line_problems(line, f"{where}/line")
    if "roi" in op:
        out += _roi_problems(op["roi"], f"{where}/roi")
    out += _keyed_problems(op["angle"], f"{where}/angle", 0.0, 180.0, "angle")
    return out


def _handles_problems(op: dict[str, Any], where: str) -> list[Problem]:
    out: list[Problem] = []
    points = op["points"]
    seen: dict[tuple[float, float], int] = {}
    for i, p in enumerate(points):
        key = (float(p[0]), float(p[1]))
        if key in seen:
            out.append((f"{where}/points/{i}", f"handle {i} is at {_xy(p)}, where handle {seen[key]} is: one "
                                               "point cannot be dragged to two places"))
        seen.setdefault(key, i)
    want = 2 * len(points)
    positions = op["positions"]
    values = ([(f"{where}/positions/keys/{i}/value", k["value"]) for i, k in enumerate(positions["keys"])]
              if isinstance(positions, dict) else [(f"{where}/positions", positions)])
    for at, v in values:
        if len(v) != want:
            s = "" if len(points) == 1 else "s"
            out.append((at, f"{len(v)} numbers, but {len(points)} handle{s} need {want}: [x1, y1, x2, y2, …], "
                            "one position per point of 'points', in its order"))
    out += _track_problems(positions, f"{where}/positions")
    return out


_OPERATION_RULES = {"roll": _roll_problems, "twist": _twist_problems, "fold": _fold_problems,
                    "handles": _handles_problems}


def _semantic_problems(doc: dict[str, Any]) -> list[Problem]:
    out: list[Problem] = []
    ids: dict[str, int] = {}
    for i, op in enumerate(doc.get("operations", [])):
        where = f"/operations/{i}"
        if "id" in op:
            if op["id"] in ids:
                out.append((f"{where}/id", f"operation id {op['id']!r} is already used by "
                                           f"/operations/{ids[op['id']]}"))
            ids.setdefault(op["id"], i)
        out += _OPERATION_RULES[op["type"]](op, where)
    from twofold.render.color import paint_problems

    return out + paint_problems(doc.get("output", {}).get("background"), "/output/background")


def _art_problems(doc: dict[str, Any], base: Path) -> list[Problem]:
    """SVG paths that name no file (the SVGs are read, and their problems told, by the evaluator)."""
    out: list[Problem] = []
    for side in ("front", "back"):
        ref = doc[side]
        if not isinstance(ref, str):
            continue
        path = base / ref
        if path.is_file():
            continue
        what = "is a folder, not an SVG file" if path.is_dir() else "does not exist"
        where = f"looked for {path}" if Path(ref).is_absolute() else \
            f"looked for {path}, relative to the sheet's folder {base}"
        hint = (f"; inline SVG is written \"{side}\": {{\"svg\": \"<svg …>\"}}"
                if ref.lstrip().startswith("<") else "")
        shown = repr(ref) if len(ref) < 60 else repr(ref[:57] + "...")
        out.append((f"/{side}", f"{side} SVG {shown} {what} ({where}){hint}"))
    return out


def check_document(doc: Any, base: str | os.PathLike[str] | None = None) -> list[Problem]:
    """Every problem of a parsed sheet document, as (JSON pointer, message); empty when valid.

    Parameters
    ----------
    doc
        The parsed JSON.
    base
        The folder that relative SVG paths are read from (the sheet file's). None checks no files:
        the document alone.
    """
    header = header_problems(doc, FORMAT, VERSION, "sheet", {
        "twofold": "this is a twofold model, not a sheet; a sheet names a front and a back SVG "
                   "(see docs/sheet-format.md)",
        "twofold-scene": "this is a twofold scene, not a sheet; a sheet names a front and a back SVG "
                         "(see docs/sheet-format.md)"})
    if header:
        return header
    problems = _schema_problems(doc)
    if problems:
        return problems
    problems = _semantic_problems(doc)
    if base is not None:
        problems += _art_problems(doc, Path(base))
    return problems


def _art(value: Any) -> ArtSource:
    return ArtSource(text=value["svg"]) if isinstance(value, dict) else ArtSource(path=value)


def _opt_points(op: dict[str, Any], name: str) -> np.ndarray | None:
    return np.asarray(op[name], dtype=np.float64) if name in op else None


def _operation(op: dict[str, Any]) -> Operation:
    kind = op["type"]
    if kind == "roll":
        return Roll(corners=np.asarray(op["corners"], dtype=np.float64), amount=track_from_document(op["amount"]),
                    roi=_opt_points(op, "roi"), cylinder=float(op.get("cylinder", 0.0)),
                    shading=bool(op.get("shading", True)), id=op.get("id"))
    if kind == "twist":
        a, b = (np.asarray(line, dtype=np.float64) for line in op["lines"])
        return Twist(lines=(a, b), amount=track_from_document(op["amount"]),
                     alpha=float(op.get("alpha", Twist.alpha)), beta=float(op.get("beta", Twist.beta)),
                     shading=bool(op.get("shading", True)), id=op.get("id"))
    if kind == "fold":
        line = op["line"]
        keys = ([(k["time"], k["line"]) for k in line["keys"]] if isinstance(line, dict) else [(0.0, line)])
        refine = op.get("refine", {})
        refinement = (None if refine is False else
                      Refinement(float(refine.get("theta", 45.0)),
                                 float(refine["length"]) if "length" in refine else None))
        return Fold(line=tuple(FoldLineKey(t, np.asarray(v, dtype=np.float64)) for t, v in keys),
                    part=np.asarray(op["part"], dtype=np.float64), angle=track_from_document(op["angle"]),
                    direction=op.get("direction", "forward"), roi=_opt_points(op, "roi"), refine=refinement,
                    id=op.get("id"))
    return Handles(points=np.asarray(op["points"], dtype=np.float64),
                   positions=track_from_document(op["positions"]), id=op.get("id"))


def sheet_from_document(doc: dict[str, Any], base: str | os.PathLike[str] = ".") -> Sheet:
    """Build a `Sheet` from a document that `check_document` accepts; ``base`` becomes `Sheet.base`."""
    mesh = doc.get("mesh", {})
    out = doc.get("output", {})
    output = SheetOutput(float(out["width"]) if "width" in out else None,
                         float(out["height"]) if "height" in out else None,
                         out.get("background", SheetOutput.background), float(out.get("fps", SheetOutput.fps)))
    return Sheet(
        front=_art(doc["front"]), back=_art(doc["back"]),
        operations=tuple(_operation(op) for op in doc.get("operations", [])),
        mesh=MeshSettings(float(mesh["boundary_step"]) if "boundary_step" in mesh else None,
                          float(mesh["interior_step"]) if "interior_step" in mesh else None),
        output=output, duration=float(doc["duration"]) if "duration" in doc else None,
        name=doc.get("name"), base=str(base))


def _parse(text: str, source: str) -> Any:
    try:
        return parse_json(text, source)
    except ModelError as e:  # numbers that are not finite, with their pointers
        raise SheetFileError(e.problems, source) from None
    except FileFormatError as e:
        if text.lstrip().startswith("<"):
            raise FileFormatError(f"{e}; this looks like XML or SVG, but a sheet file is JSON that names its "
                                  "front and back SVGs (see docs/sheet-format.md)") from None
        raise


def _read(path: Path) -> Any:
    return _parse(document_text(path, "a sheet file", "sheet file"), str(path))


def _build(doc: Any, base: Path, source: str) -> Sheet:
    problems = check_document(doc, base)
    if problems:
        raise SheetFileError(problems, source)
    return sheet_from_document(doc, base)


def load_sheet(path: str | os.PathLike[str]) -> Sheet:
    """Read a sheet file; its `Sheet.base` is the file's folder, where relative SVG paths are read from.

    Raises
    ------
    FileFormatError
        The file cannot be read, is not UTF-8, or is not JSON (with line and column).
    SheetFileError
        Every problem of the document, each with its JSON pointer, the file as its source.
    """
    p = Path(path)
    return _build(_read(p), p.parent, str(p))


def loads_sheet(text: str, base: str | os.PathLike[str] = ".", source: str = "<string>") -> Sheet:
    """`load_sheet` for JSON text; SVG paths are relative to ``base``."""
    return _build(_parse(text, source), Path(base), source)


def validate_sheet(path: str | os.PathLike[str]) -> list[Problem]:
    """Every problem of a sheet file as (JSON pointer, message); empty when valid.

    A file that cannot be read at all gives a single problem at the root pointer.
    """
    p = Path(path)
    try:
        doc = _read(p)
    except SheetFileError as e:
        return e.problems
    except FileFormatError as e:
        return [("", str(e))]
    return check_document(doc, p.parent)


# ---------------------------------------------------------------------------------------------- writing


def _pts(points: np.ndarray) -> list[list[float | int]]:
    return [[_num(x), _num(y)] for x, y in np.asarray(points, dtype=np.float64).reshape(-1, 2)]


def _art_doc(art: ArtSource) -> Any:
    return art.path if art.path is not None else {"svg": art.text}


def _operation_doc(op: Operation, i: int) -> dict[str, Any]:
    entry: dict[str, Any]
    if isinstance(op, Roll):
        entry = {"type": "roll", "corners": _pts(op.corners)}
        if op.roi is not None:
            entry["roi"] = _pts(op.roi)
        entry.update({"cylinder": _num(op.cylinder), "shading": op.shading,
                      "amount": document_from_track(op.amount)})
    elif isinstance(op, Twist):
        entry = {"type": "twist", "lines": [_pts(line) for line in op.lines], "alpha": _num(op.alpha),
                 "beta": _num(op.beta), "shading": op.shading, "amount": document_from_track(op.amount)}
    elif isinstance(op, Fold):
        keys = op.line
        line: Any = (_pts(keys[0].line) if len(keys) == 1 and keys[0].time == 0.0 else
                     {"keys": [{"time": _num(k.time), "line": _pts(k.line)} for k in keys]})
        entry = {"type": "fold", "line": line, "part": [_num(op.part[0]), _num(op.part[1])],
                 "direction": op.direction}
        if op.roi is not None:
            entry["roi"] = _pts(op.roi)
        entry["angle"] = document_from_track(op.angle)
        if op.refine is None:
            entry["refine"] = False
        else:
            entry["refine"] = {"theta": _num(op.refine.theta_deg)}
            if op.refine.length is not None:
                entry["refine"]["length"] = _num(op.refine.length)
    elif isinstance(op, Handles):
        entry = {"type": "handles", "points": _pts(op.points), "positions": document_from_track(op.positions)}
    else:
        raise SheetError(f"operations[{i}]: {type(op).__name__} is not a sheet operation (expected Roll, Twist, "
                         "Fold or Handles)")
    if op.id is not None:
        # the id first, so that a reader of the file sees which operation it is before its numbers
        entry = {"type": entry.pop("type"), "id": op.id, **entry}
    return entry


def document_from_sheet(sheet: Sheet) -> dict[str, Any]:
    """The JSON document of ``sheet``; loading it (beside the same SVGs) gives back an equal sheet.

    Every field is written except those whose absence means "computed" (mesh steps, picture size,
    duration) or "none" (name, regions of interest, ids). `Sheet.base` is not written: a sheet's folder
    is where its file is.
    """
    doc: dict[str, Any] = {"format": FORMAT, "version": VERSION}
    if sheet.name is not None:
        doc["name"] = sheet.name
    doc["front"] = _art_doc(sheet.front)
    doc["back"] = _art_doc(sheet.back)
    mesh = {k: _num(v) for k, v in (("boundary_step", sheet.mesh.boundary_step),
                                    ("interior_step", sheet.mesh.interior_step)) if v is not None}
    if mesh:
        doc["mesh"] = mesh
    out: dict[str, Any] = {k: _num(v) for k, v in (("width", sheet.output.width), ("height", sheet.output.height))
                           if v is not None}
    out.update({"background": sheet.output.background, "fps": _num(sheet.output.fps)})
    doc["output"] = out
    if sheet.duration is not None:
        doc["duration"] = _num(sheet.duration)
    doc["operations"] = [_operation_doc(op, i) for i, op in enumerate(sheet.operations)]
    return doc


def sheet_problems(sheet: Sheet) -> list[Problem]:
    """Every problem of a sheet built in code, by the same rules as a file (SVG files not looked for)."""
    doc = document_from_sheet(sheet)
    try:
        # through JSON text: tuples become arrays as in a file, and NaN or an infinity gets its pointer
        parsed = parse_json(json.dumps(doc), "sheet")
    except ModelError as e:
        return list(e.problems)
    return check_document(parsed)


def save_sheet(sheet: Sheet, path: str | os.PathLike[str]) -> None:
    """Write ``sheet`` to ``path`` atomically (a temporary file, then a rename).

    SVG paths are written as they are: relative ones are read, when the file is loaded, relative to the
    folder it is written to. A sheet with problems is not written (`SheetFileError`).
    """
    problems = sheet_problems(sheet)
    if problems:
        raise SheetFileError(problems, f"{path} (not written)")
    write_text_atomic(path, dumps(document_from_sheet(sheet)))


__all__ = [
    "FORMAT",
    "OPERATION_TYPES",
    "VERSION",
    "check_document",
    "document_from_sheet",
    "load_sheet",
    "loads_sheet",
    "save_sheet",
    "schema",
    "sheet_from_document",
    "sheet_problems",
    "validate_sheet",
]
