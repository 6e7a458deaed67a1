"""The twofold model file: one self-describing JSON document (``"format": "twofold"``, version 1).

Reading checks, in order: the bytes are UTF-8 JSON (else the line and column), every number is finite
(else its JSON pointer), the format and version, the JSON Schema shipped beside this module (unknown and
missing fields, types, ranges), then the rules a schema cannot say (point counts across keys, curve
layouts, duplicate keys, group members). Every problem is reported with its JSON pointer; a model is
built only from a document without problems. Writing is atomic. See ``docs/format.md``.
"""

from __future__ import annotations

import json
import math
import os
import weakref
from collections import OrderedDict
from collections.abc import Callable
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from twofold.errors import FileFormatError, ModelError
from twofold.evaluate.curves import bezier_point_count_ok, min_spline_points
from twofold.evaluate.graphs import find_cycle
from twofold.evaluate.views import view_key
from twofold.io.atomic import write_text_atomic
from twofold.io.files import read_input
from twofold.io.skeleton_json import (
    attachment_from_document,
    attachment_to_document,
    overrides_from_document,
    skeleton_from_document,
    skeleton_problems,
    skeleton_to_document,
)
from twofold.model.core import (
    DEFAULT_HYSTERESIS_PX,
    Canvas,
    DeriveSwitches,
    ExtremeFrame,
    Group,
    KeyDrawing,
    KochanekBartels,
    Metadata,
    Model,
    OverlapConstraint,
    Region,
    Stroke,
    Style,
    Timeline,
    VisibilityRule,
)

FORMAT = "twofold"
VERSION = 1
SCHEMA_FILE = "twofold-model-v1.schema.json"

Problem = tuple[str, str]


class _NonFinite:
    """Stands in for NaN or an infinity while parsing, so that its place can be reported."""

    def __init__(self, text: str) -> None:
        self.text = text


def pointer(parts: tuple[Any, ...] | list[Any]) -> str:
    """A JSON pointer (RFC 6901) from path parts."""
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in parts)


def parse_json(text: str, source: str) -> Any:
    """Parse ``text``; syntax errors name line and column, non-finite numbers their JSON pointer."""
    def parse_float(s: str) -> float | _NonFinite:
        v = float(s)
        return v if math.isfinite(v) else _NonFinite(s)

    try:
        doc = json.loads(text, parse_constant=_NonFinite, parse_float=parse_float)
    except json.JSONDecodeError as e:
        raise FileFormatError(f"{source}: line {e.lineno}, column {e.colno}: not valid JSON: {e.msg}") from None
    bad = list(_find_non_finite(doc, ()))
    if bad:
        raise ModelError([(p, f"{t} is not a finite number") for p, t in bad], source)
    return doc


def _find_non_finite(node: Any, path: tuple[Any, ...]):  # noqa: ANN202
    if isinstance(node, _NonFinite):
        yield pointer(path), node.text
    elif isinstance(node, dict):
        for k, v in node.items():
            yield from _find_non_finite(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _find_non_finite(v, (*path, i))


def document_text(path: Path, what: str, kind: str) -> str:
    """The text of a twofold document file (UTF-8, a byte-order mark allowed), for any of the formats.

    ``what`` names the file in a read error ("a model file"), ``kind`` the format in a decoding error.
    """
    raw = read_input(path, what)
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise FileFormatError(f"{path}: byte {e.start}: not UTF-8 text, so not a twofold {kind}") from None


def read_document(path: str | os.PathLike[str]) -> Any:
    """The parsed JSON of a model file, or a `FileFormatError` saying why it can't be read."""
    p = Path(path)
    return parse_json(document_text(p, "a model file", "JSON file"), str(p))


@lru_cache(maxsize=1)
def schema() -> dict[str, Any]:
    """The JSON Schema of version 1 of the format, as shipped in the package (a copy of its own)."""
    return json.loads(_schema_text())


@lru_cache(maxsize=1)
def _schema_text() -> str:
    return resources.files("twofold.io").joinpath("schema", SCHEMA_FILE).read_text("utf-8")


@lru_cache(maxsize=1)
def _checking_schema() -> dict[str, Any]:
    """`schema`, read once, for checking (never changed)."""
    return schema()


def describe(value: Any) -> str:
    """A value as a message names it: `string 'x'`, `number 3`, `an array of 2`, …"""
    if isinstance(value, bool):
        return f"boolean {str(value).lower()}"
    if isinstance(value, (int, float)):
        return f"number {value!r}"
    if isinstance(value, str):
        return f"string {value!r}" if len(value) < 40 else "a string"
    if value is None:
        return "null"
    if isinstance(value, list):
        return f"an array of {len(value)}"
    return "an object"


def schema_problems(doc: Any, schema_doc: dict[str, Any],
                    special: Callable[[Any, list[Any]], list[Problem] | None] | None = None) -> list[Problem]:
    """Every JSON Schema violation of ``doc`` as (JSON pointer, message), for any of twofold's formats.

    ``special(error, path)`` may word an error its own way (a list of problems) or return None for the
    common wording: unknown and missing fields, types, choices, ranges and counts.
    """
    from jsonschema import Draft202012Validator

    validator = Draft202012Validator(schema_doc)
    out: list[Problem] = []
    for err in sorted(validator.iter_errors(doc), key=lambda e: (list(map(str, e.absolute_path)), e.message)):
        where = list(err.absolute_path)
        kind = err.validator
        worded = special(err, where) if special is not None else None
        if worded is not None:
            out.extend(worded)
        elif kind == "additionalProperties":
            allowed = sorted(err.schema.get("properties", {}))
            for extra in sorted(set(err.instance) - set(allowed)):
                out.append((pointer([*where, extra]),
                            f"unknown field {extra!r} (expected one of: {', '.join(allowed)})"))
        elif kind == "required":
            missing = [r for r in err.validator_value if r not in err.instance]
            for m in missing:
                out.append((pointer(where), f"missing required field {m!r}"))
        elif kind == "type":
            want = err.validator_value
            want = " or ".join(want) if isinstance(want, list) else want
            out.append((pointer(where), f"expected {want}, found {describe(err.instance)}"))
        elif kind == "enum":
            opts = ", ".join(repr(v) for v in err.validator_value)
            out.append((pointer(where), f"expected one of {opts}, found {describe(err.instance)}"))
        elif kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
            out.append((pointer(where), f"{err.instance!r} is out of range ({kind} {err.validator_value})"))
        elif kind in ("minItems", "maxItems"):
            out.append((pointer(where), f"{len(err.instance)} items, {kind} is {err.validator_value}"))
        else:
            out.append((pointer(where), err.message))
    return out


def _point_count_problem(curve: str, closed: bool, n: int) -> str | None:
    if curve == "bezier" and not bezier_point_count_ok(n, closed):
        shape = "3k (closed)" if closed else "3k + 1 (open)"
        return f"{n} points, but a {'closed' if closed else 'open'} Bézier stroke needs {shape} control points"
    if curve in ("spline", "subdivision") and n < min_spline_points(closed):
        return f"{n} points, but a {'closed' if closed else 'open'} spline needs at least {min_spline_points(closed)}"
    return None


def _semantic_problems(doc: dict[str, Any]) -> list[Problem]:
    out: list[Problem] = []
    strokes = doc.get("strokes", [])
    seen_ids: dict[str, int] = {}
    for si, s in enumerate(strokes):
        sid = s["id"]
        if sid in seen_ids:
            out.append((f"/strokes/{si}/id", f"stroke id {sid!r} is already used by /strokes/{seen_ids[sid]}"))
        else:
            seen_ids[sid] = si
        curve, closed = s.get("curve", "spline"), s.get("closed", True)
        keys = s.get("keys", [])
        if "mirror_of" in s:
            if keys:
                out.append((f"/strokes/{si}/keys", "a mirror partner has no keys of its own: they are its "
                                                    f"source's, mirrored (mirror_of {s['mirror_of']!r})"))
            continue
        if not keys:
            out.append((f"/strokes/{si}", "missing required field 'keys' (only a mirror partner has none)"))
            continue
        n0 = len(keys[0]["points"])
        slots: dict[tuple[float, float, float], int] = {}
        for ki, k in enumerate(keys):
            n = len(k["points"])
            where = f"/strokes/{si}/keys/{ki}"
            if ki > 0 and n != n0:
                out.append((f"{where}/points", f"{n} points, but key 0 of this stroke has {n0}"))
            elif ki == 0 or n == n0:
                msg = _point_count_problem(curve, closed, n)
                if msg and ki == 0:
                    out.append((f"{where}/points", msg))
            if "sharp" in k and len(k["sharp"]) != n:
                out.append((f"{where}/sharp", f"{len(k['sharp'])} flags, but the key has {n} points"))
            if "tension" in k and len(k["tension"]) != n:
                out.append((f"{where}/tension", f"{len(k['tension'])} tensions, but the key has {n} points"))
            if "normals" in k and len(k["normals"]) != n:
                out.append((f"{where}/normals", f"{len(k['normals'])} normals, but the key has {n} points"))
            if "normals" in k and curve != "subdivision":
                out.append((f"{where}/normals", f"normals are for subdivision curves; this stroke is a {curve} curve"))
            if "widths" in k and len(k["widths"]) != n:
                out.append((f"{where}/widths", f"{len(k['widths'])} widths, but the key has {n} points"))
            if ("widths" in k) != ("widths" in keys[0]):
                out.append((f"{where}/widths", "either every key of a stroke gives widths or none does "
                                               f"(key 0 {'does' if 'widths' in keys[0] else 'does not'})"))
            slot = (*view_key(k["yaw"], k["pitch"]), float(k.get("time", 0.0)))
            if slot in slots:
                out.append((where, f"a second drawn key at view ({k['yaw']:g}°, {k['pitch']:g}°) and time "
                                   f"{slot[2]:g}: key {slots[slot]} is there already"))
            else:
                slots[slot] = ki
    out += _reference_problems(doc, seen_ids)
    out += skeleton_problems(doc)
    group_ids: dict[str, int] = {}
    member_of: dict[str, str] = {}
    for gi, g in enumerate(doc.get("groups", [])):
        if g["id"] in group_ids:
            out.append((f"/groups/{gi}/id", f"group id {g['id']!r} is already used by /groups/{group_ids[g['id']]}"))
        group_ids.setdefault(g["id"], gi)
        for mi, m in enumerate(g["strokes"]):
            where = f"/groups/{gi}/strokes/{mi}"
            if m not in seen_ids:
                out.append((where, f"no stroke has the id {m!r}"))
            elif m in member_of:
                out.append((where, f"stroke {m!r} is already in group {member_of[m]!r}"))
            else:
                member_of[m] = g["id"]
    return out


def _reference_problems(doc: dict[str, Any], ids: dict[str, int]) -> list[Problem]:
    """Names and ids that strokes and constraints refer to: they exist, and form no cycles."""
    from twofold.evaluate.boolean import BooleanSyntaxError, names, parse_expression, resolve_name

    out: list[Problem] = []
    strokes = doc.get("strokes", [])
    by_name: dict[str, list[int]] = {}
    for si, s in enumerate(strokes):
        if "name" in s:
            by_name.setdefault(s["name"], []).append(si)
    uses: dict[int, list[int]] = {}
    glued: dict[int, list[int]] = {}
    for si, s in enumerate(strokes):
        where = f"/strokes/{si}"
        if "boolean" in s:
            try:
                tree = parse_expression(s["boolean"])
            except BooleanSyntaxError as e:
                out.append((f"{where}/boolean", f"column {e.column}: {e.detail}"))
            else:
                for n in names(tree):
                    hit = resolve_name(n.name, ids, by_name)
                    if isinstance(hit, str):
                        out.append((f"{where}/boolean", f"column {n.column}: {hit}"))
                    elif hit != si:
                        uses.setdefault(si, []).append(hit)
        for field_name, what in (("same_depth_as", "same_depth_as"), ("mirror_of", "mirror_of")):
            if field_name in s:
                target = s[field_name]
                if target not in ids:
                    out.append((f"{where}/{field_name}", f"no stroke has the id {target!r}"))
                elif ids[target] == si:
                    out.append((f"{where}/{field_name}", f"a stroke cannot be its own {what}"))
                elif field_name == "same_depth_as":
                    glued.setdefault(si, []).append(ids[target])
                elif "mirror_of" in strokes[ids[target]]:
                    out.append((f"{where}/mirror_of", f"{target!r} is itself a mirror partner; mirror its source"))
    for graph, field_name, what in ((uses, "boolean", "Boolean expressions"), (glued, "same_depth_as", "same_depth_as")):
        # edges labelled by their source stroke, so the cycle comes back as the strokes along it
        loop = find_cycle({v: [(w, v) for w in ws] for v, ws in graph.items()})
        if loop:
            chain = " -> ".join(repr(strokes[i]["id"]) for i in [*loop, loop[0]])
            out.append((f"/strokes/{loop[0]}/{field_name}", f"{what} form a cycle: {chain}"))
    frames_seen: dict[tuple[str | None, float, float], int] = {}
    groups = {g["id"]: g for g in doc.get("groups", [])}
    for fi, f in enumerate(doc.get("extreme_frames", [])):
        where = f"/extreme_frames/{fi}"
        part = f.get("part")
        if part is not None and part not in groups:
            out.append((f"{where}/part", f"no group has the id {part!r}"))
            continue
        view = (part, *view_key(f["yaw"], f["pitch"]))
        if view in frames_seen:
            whose = f" of part {part!r}" if part is not None else ""
            out.append((where, f"a second extreme frame{whose} at ({f['yaw']:g}°, {f['pitch']:g}°): "
                               f"/extreme_frames/{frames_seen[view]} is there already"))
        frames_seen.setdefault(view, fi)
        members = [s["id"] for s in strokes] if part is None else list(groups[part]["strokes"])
        listed: dict[str, int] = {}
        for oi, sid in enumerate(f["order"]):
            if sid not in ids:
                out.append((f"{where}/order/{oi}", f"no stroke has the id {sid!r}"))
            elif part is not None and sid not in members:
                out.append((f"{where}/order/{oi}", f"{sid!r} is not in the group {part!r} this frame orders"))
            elif sid in listed:
                out.append((f"{where}/order/{oi}", f"{sid!r} is listed twice (first at /order/{listed[sid]})"))
            listed.setdefault(sid, oi)
        missing = [sid for sid in members if sid not in listed]
        if missing:
            out.append((f"{where}/order", f"the drawing order misses {len(missing)} stroke"
                                          f"{'s' if len(missing) > 1 else ''}: {', '.join(map(repr, missing))}"))
    interp = doc.get("interpolation", {})
    if interp.get("curve") == "cubic" and interp.get("views", "delaunay") != "grid":
        out.append(("/interpolation/curve", "a cubic runs along the axes of the grid scheme: set \"views\": \"grid\""))
    if doc.get("ordering", {}).get("source") == "extreme-frames" and not any(
            "part" not in f for f in doc.get("extreme_frames", [])):
        out.append(("/ordering/source", "the order comes from extreme frames, but the model has none of the whole "
                                        "model (frames of a part order only their part)"))
    for ci, c in enumerate(doc.get("constraints", [])):
        for end in ("above", "below"):
            if c[end] not in ids:
                out.append((f"/constraints/{ci}/{end}", f"no stroke has the id {c[end]!r}"))
        if c["above"] == c["below"]:
            out.append((f"/constraints/{ci}", f"a stroke cannot be above itself ({c['above']!r})"))
    return out


def header_problems(doc: Any, format_name: str, version: int, what: str,
                    other_formats: dict[str, str] | None = None) -> list[Problem]:
    """The first check of every twofold document: a JSON object of the right format and version.

    ``what`` names the kind in messages ("model", "scene"); ``other_formats`` maps another format's name
    to a message for a document of that kind given by mistake.
    """
    if not isinstance(doc, dict):
        return [("", f"expected a JSON object with \"format\": \"{format_name}\", found {describe(doc)}")]
    if doc.get("format") != format_name:
        given = doc.get("format")
        hint = (other_formats or {}).get(given) if isinstance(given, str) else None
        if hint:
            return [("/format", hint)]
        found = describe(doc["format"]) if "format" in doc else "no format field"
        return [("/format", f"not a twofold {what}: expected \"format\": \"{format_name}\", found {found}")]
    if doc.get("version") != version:
        v = doc.get("version")
        if isinstance(v, int) and not isinstance(v, bool) and v > version:
            reads = f"version {version}" if what == "model" else f"{what} version {version}"
            return [("/version", f"version {v} is newer than this twofold reads ({reads})")]
        return [("/version", f"expected version {version}, found {describe(v) if 'version' in doc else 'none'}")]
    return []


def check_document(doc: Any) -> list[Problem]:
    """Every problem of a parsed document, as (JSON pointer, message); empty when valid."""
    header = header_problems(doc, FORMAT, VERSION, "model")
    if header:
        return header
    strokes = doc.get("strokes")
    if isinstance(strokes, list) and all(isinstance(st, dict) for st in strokes):
        # each stroke on its own, remembered by its object: a document that shares unchanged strokes
        # with an earlier one (an editor's next version) has only its changed ones checked again
        problems = schema_problems({**doc, "strokes": []}, _checking_schema())
        for i, st in enumerate(strokes):
            problems += [(f"/strokes/{i}{ptr}", msg) for ptr, msg in _stroke_schema_problems(st)]
        problems.sort(key=lambda p: p[0].split("/"))
    else:
        problems = schema_problems(doc, _checking_schema())
    if problems:
        return problems
    return _semantic_problems(doc)


#: schema problems of stroke objects seen, by id (the object is kept, so the id stays its own)
_STROKE_PROBLEMS: OrderedDict[int, tuple[dict[str, Any], list[Problem]]] = OrderedDict()
_STROKE_CACHE_SIZE = 4096


def _stroke_schema_problems(stroke: dict[str, Any]) -> list[Problem]:
    """The schema problems of one stroke object, pointers relative to it. Documents are not changed in
    place once checked (an edit makes new objects for what it changes), so the answer is kept."""
    hit = _STROKE_PROBLEMS.get(id(stroke))
    if hit is not None and hit[0] is stroke:
        _STROKE_PROBLEMS.move_to_end(id(stroke))
        return hit[1]
    problems = schema_problems(stroke, _stroke_schema())
    _STROKE_PROBLEMS[id(stroke)] = (stroke, problems)
    while len(_STROKE_PROBLEMS) > _STROKE_CACHE_SIZE:
        _STROKE_PROBLEMS.popitem(last=False)
    return problems


@lru_cache(maxsize=1)
def _stroke_schema() -> dict[str, Any]:
    full = _checking_schema()
    return {"$schema": full.get("$schema"), "$ref": "#/$defs/stroke", "$defs": full["$defs"]}


#: models whose documents `check_document` accepted (by id, while they live): `check_model` need not
#: write them out and check them again when they are compiled
_CHECKED: dict[int, weakref.ref[Model]] = {}


def checked_model_from_document(doc: dict[str, Any], reuse: Callable[[dict[str, Any]], Stroke | None] | None = None,
                                ) -> Model:
    """`model_from_document` of a document that `check_document` has just accepted, remembered as checked.

    ``reuse(stroke_doc)`` may give the `Stroke` an earlier model built from that very stroke object (an
    editor shares unchanged parts between versions of a document): the stroke is then not built again,
    and what was compiled for it is reused (`twofold.evaluate.derived.effective_keys`).
    """
    model = model_from_document(doc, reuse)
    _CHECKED[id(model)] = weakref.ref(model)
    weakref.finalize(model, _CHECKED.pop, id(model), None)
    return model


def model_from_document(doc: dict[str, Any], reuse: Callable[[dict[str, Any]], Stroke | None] | None = None,
                        ) -> Model:
    """Build a `Model` from a document that `check_document` accepts (``reuse``: see
    `checked_model_from_document`)."""
    strokes = []
    for s in doc.get("strokes", []):
        again = reuse(s) if reuse is not None else None
        if again is not None:
            strokes.append(again)
            continue
        st = s.get("style", {})
        style = Style(fill=st.get("fill"), stroke=st.get("stroke", "#000000"),
                      stroke_width=float(st.get("width", 2.0)), opacity=float(st.get("opacity", 1.0)),
                      ends=st.get("ends", "round"))
        d = s.get("derive", {})
        derive = DeriveSwitches(reverse=d.get("reverse", True), poles=d.get("poles", True),
                                symmetric=d.get("symmetric", False))
        keys = tuple(
            KeyDrawing(float(k["yaw"]), float(k["pitch"]), np.array(k["points"], dtype=float),
                       float(k.get("time", 0.0)), np.array(k["sharp"], dtype=bool) if "sharp" in k else None,
                       np.array(k["tension"], dtype=float) if "tension" in k else None,
                       np.array(k["widths"], dtype=float) if "widths" in k else None,
                       np.array([np.nan if v is None else v for v in k["normals"]], dtype=float)
                       if "normals" in k else None)
            for k in s.get("keys", [])
        )
        rules = tuple(VisibilityRule(bool(r["visible"]), Region(np.array(r["region"], dtype=float)))
                      for r in s.get("visibility", []))
        strokes.append(Stroke(id=s["id"], keys=keys, name=s.get("name"), style=style,
                              closed=s.get("closed", True), curve=s.get("curve", "spline"),
                              anchor=s.get("anchor", "auto"), derive=derive, boolean=s.get("boolean"),
                              same_depth_as=s.get("same_depth_as"), mirror_of=s.get("mirror_of"),
                              visible=s.get("visible", True), visibility=rules,
                              bone=attachment_from_document(s.get("bone"))))
    groups = tuple(Group(g["id"], tuple(g["strokes"]), g.get("name")) for g in doc.get("groups", []))
    c = doc.get("canvas", {})
    canvas = Canvas(float(c.get("width", 512.0)), float(c.get("height", 512.0)), c.get("background", "#ffffff"))
    md = doc.get("metadata", {})
    metadata = Metadata(md.get("name"), md.get("author"), md.get("license"), md.get("description"))
    interp = doc.get("interpolation", {})
    blend = interp.get("shape", "polar")
    cubic = (KochanekBartels(float(interp.get("tension", 0.0)), float(interp.get("continuity", 0.0)),
                             float(interp.get("bias", 0.0))) if interp.get("curve") == "cubic" else None)
    constraints = tuple(OverlapConstraint(c["above"], c["below"], Region(np.array(c["region"], dtype=float)),
                                          c.get("id")) for c in doc.get("constraints", []))
    ordering = doc.get("ordering", {})
    hysteresis = float(ordering.get("hysteresis", DEFAULT_HYSTERESIS_PX))
    frames = tuple(ExtremeFrame(float(f["yaw"]), float(f["pitch"]), tuple(f["order"]), f.get("part"))
                   for f in doc.get("extreme_frames", []))
    skeleton, animation = skeleton_from_document(doc)
    tl = doc.get("timeline")
    timeline = Timeline(int(tl["frames"]), float(tl.get("fps", 12.0))) if tl is not None else None
    return Model(tuple(strokes), groups, canvas, metadata, blend, constraints, hysteresis, frames,
                 ordering.get("source", "anchors"), interp.get("views", "delaunay"), cubic, skeleton, animation,
                 overrides_from_document(doc), timeline)


def _num(v: float) -> float | int:
    f = float(v)
    return int(f) if f.is_integer() and abs(f) < 2**53 else f


def _region(region: Region) -> list[list[float | int]]:
    return [[_num(y), _num(p)] for y, p in region.points]


def document_from_model(model: Model) -> dict[str, Any]:
    """The JSON document of ``model``; every field is written, so loading it gives back an equal model."""
    md = {k: v for k, v in (("name", model.metadata.name), ("author", model.metadata.author),
                            ("license", model.metadata.license),
                            ("description", model.metadata.description)) if v is not None}
    strokes = []
    for s in model.strokes:
        entry: dict[str, Any] = {"id": s.id}
        if s.name is not None:
            entry["name"] = s.name
        entry.update({
            "closed": s.closed, "curve": s.curve, "anchor": s.anchor,
            "style": {"fill": s.style.fill, "stroke": s.style.stroke, "width": _num(s.style.stroke_width),
                      "opacity": _num(s.style.opacity), "ends": s.style.ends},
            "derive": {"reverse": s.derive.reverse, "poles": s.derive.poles, "symmetric": s.derive.symmetric},
        })
        for field_name in ("boolean", "same_depth_as", "mirror_of"):
            if getattr(s, field_name) is not None:
                entry[field_name] = getattr(s, field_name)
        entry["visible"] = s.visible
        if s.bone is not None:
            entry["bone"] = attachment_to_document(s.bone)
        if s.visibility:
            entry["visibility"] = [{"visible": r.visible, "region": _region(r.region)} for r in s.visibility]
        keys = []
        for k in s.keys:
            kd: dict[str, Any] = {"yaw": _num(k.yaw_deg), "pitch": _num(k.pitch_deg), "time": _num(k.time),
                                  "points": [[_num(x), _num(y)] for x, y in k.points]}
            if k.sharp is not None and k.sharp.any():
                kd["sharp"] = [bool(b) for b in k.sharp]
            if k.tension is not None:
                kd["tension"] = [_num(t) for t in k.tension]
            if k.widths is not None:
                kd["widths"] = [_num(t) for t in k.widths]
            if k.normals is not None:
                kd["normals"] = [None if np.isnan(t) else _num(t) for t in k.normals]
            keys.append(kd)
        if keys or s.mirror_of is None:
            entry["keys"] = keys
        strokes.append(entry)
    groups = []
    for g in model.groups:
        ge: dict[str, Any] = {"id": g.id}
        if g.name is not None:
            ge["name"] = g.name
        ge["strokes"] = list(g.strokes)
        groups.append(ge)
    return {
        "format": FORMAT, "version": VERSION, "metadata": md,
        "canvas": {"width": _num(model.canvas.width), "height": _num(model.canvas.height),
                   "background": model.canvas.background},
        "interpolation": {"shape": model.shape_blend, "views": model.view_interpolation,
                          **({"curve": "cubic", "tension": _num(model.cubic.tension),
                              "continuity": _num(model.cubic.continuity), "bias": _num(model.cubic.bias)}
                             if model.cubic is not None else {"curve": "linear"})},
        "ordering": {"hysteresis": _num(model.depth_hysteresis_px), "source": model.order_source},
        "strokes": strokes, "groups": groups,
        "constraints": [
            {**({"id": c.id} if c.id is not None else {}), "above": c.above, "below": c.below,
             "region": _region(c.region)}
            for c in model.constraints
        ],
        "extreme_frames": [{"yaw": _num(f.yaw_deg), "pitch": _num(f.pitch_deg), "order": list(f.order),
                            **({"part": f.part} if f.part is not None else {})}
                           for f in model.extreme_frames],
        **({"skeleton": skeleton_to_document(model.skeleton, model.animation, model.bone_overrides)}
           if model.skeleton is not None else {}),
        **({"timeline": {"frames": model.timeline.frames, "fps": _num(model.timeline.fps)}}
           if model.timeline is not None else {}),
    }


def dumps(doc: Any, indent: int = 2) -> str:
    """JSON text with objects indented and arrays of numbers (points) kept on one line."""
    def flat(v: Any) -> bool:
        return not isinstance(v, (dict, list)) or (isinstance(v, list) and all(not isinstance(x, (dict, list)) for x in v))

    def enc(v: Any, level: int) -> str:
        pad, inner = " " * (indent * level), " " * (indent * (level + 1))
        if isinstance(v, dict):
            if not v:
                return "{}"
            items = [f"{inner}{json.dumps(k, ensure_ascii=False)}: {enc(x, level + 1)}" for k, x in v.items()]
            return "{\n" + ",\n".join(items) + "\n" + pad + "}"
        if isinstance(v, list):
            if all(flat(x) for x in v) and all(isinstance(x, list) for x in v) and v:
                return "[" + ", ".join(json.dumps(x, allow_nan=False) for x in v) + "]"
            if all(not isinstance(x, (dict, list)) for x in v):
                return json.dumps(v, ensure_ascii=False, allow_nan=False)
            return "[\n" + ",\n".join(inner + enc(x, level + 1) for x in v) + "\n" + pad + "]"
        return json.dumps(v, ensure_ascii=False, allow_nan=False)

    return enc(doc, 0) + "\n"


def load(path: str | os.PathLike[str]) -> Model:
    """Read a model file; raises `FileFormatError` or `ModelError` (every problem, with its place)."""
    doc = read_document(path)
    problems = check_document(doc)
    if problems:
        raise ModelError(problems, str(path))
    return model_from_document(doc)


def loads(text: str, source: str = "<string>") -> Model:
    """`load` for JSON text."""
    doc = parse_json(text, source)
    problems = check_document(doc)
    if problems:
        raise ModelError(problems, source)
    return model_from_document(doc)


def _non_finite_problems(model: Model) -> list[Problem]:
    out: list[Problem] = []
    for name in ("width", "height"):
        if not math.isfinite(getattr(model.canvas, name)):
            out.append((f"/canvas/{name}", f"{getattr(model.canvas, name)!r} is not a finite number"))
    for si, s in enumerate(model.strokes):
        for name, value in (("width", s.style.stroke_width), ("opacity", s.style.opacity)):
            if not math.isfinite(value):
                out.append((f"/strokes/{si}/style/{name}", f"{value!r} is not a finite number"))
        for ki, k in enumerate(s.keys):
            for name, value in (("yaw", k.yaw_deg), ("pitch", k.pitch_deg), ("time", k.time)):
                if not math.isfinite(value):
                    out.append((f"/strokes/{si}/keys/{ki}/{name}", f"{value!r} is not a finite number"))
            bad = np.argwhere(~np.isfinite(k.points))
            if len(bad):
                p, c = bad[0]
                out.append((f"/strokes/{si}/keys/{ki}/points/{p}/{c}", f"{k.points[p, c]!r} is not a finite number"))
    return out


def model_problems(model: Model) -> list[Problem]:
    """Every problem of a model built in code, by the same rules as a file, with JSON pointers."""
    problems = _non_finite_problems(model)
    if problems:
        return problems
    return check_document(json.loads(json.dumps(document_from_model(model))))


def check_model(model: Model) -> None:
    """Raise `ModelError` naming every problem of ``model``; return quietly when it is valid."""
    hit = _CHECKED.get(id(model))
    if hit is not None and hit() is model:
        return
    problems = model_problems(model)
    if problems:
        # a model built in code has no file to look at: say which stroke each pointer is
        named = []
        for ptr, msg in problems:
            parts = ptr.split("/")
            if len(parts) > 2 and parts[1] == "strokes" and parts[2].isdigit() and int(parts[2]) < len(model.strokes):
                msg = f"stroke {model.strokes[int(parts[2])].label!r}: {msg}"
            named.append((ptr, msg))
        raise ModelError(named, f"model {model.metadata.name!r}" if model.metadata.name else "model")


def save(model: Model, path: str | os.PathLike[str]) -> None:
    """Write ``model`` to ``path`` atomically (a temporary file, then a rename)."""
    problems = model_problems(model)
    if problems:
        raise ModelError(problems, f"{path} (not written)")
    write_text_atomic(path, dumps(document_from_model(model)))


def validate(path: str | os.PathLike[str]) -> list[Problem]:
    """Every problem of a model file as (JSON pointer, message); empty when valid.

    A file that cannot be read at all gives a single problem at the root pointer.
    """
    try:
        doc = read_document(path)
    except ModelError as e:
        return e.problems
    except FileFormatError as e:
        return [("", str(e))]
    return check_document(doc)
