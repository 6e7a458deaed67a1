"""The scene: authored data (`Scene`, `Camera`, `SceneObject`, `Output`) and its JSON document.

A scene document is one UTF-8 JSON file (``"format": "twofold-scene"``, ``"version": 1``; see
``docs/scene-format.md``). Reading checks, in order: the bytes are UTF-8 JSON (else the line and
column), every number is finite, the format and version, the JSON Schema shipped beside this module
(unknown and missing fields, types, ranges), the rules a schema cannot say (keys in time order, one way of
aiming the camera, unique object ids), the models each object refers to (the file exists and is a valid
model; a bundled sample exists), and last the rules that hold over the whole timeline (see
`twofold.scene.checks`). Every problem is reported with its JSON pointer; a scene is built only from a
document without problems. Writing is atomic.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

from twofold.errors import FileFormatError, ModelError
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
from twofold.io.jsonfile import load as load_model
from twofold.model.core import Metadata, Model
from twofold.scene.camera import Projection
from twofold.scene.errors import SceneError
from twofold.scene.keyframes import Track, _num, document_from_track, track_from_document

FORMAT = "twofold-scene"
VERSION = 1
SCHEMA_FILE = "twofold-scene-v1.schema.json"

#: what a camera sees when the document does not say
DEFAULT_FOV_DEG = 40.0
DEFAULT_OUTPUT = (640, 480)
DEFAULT_FPS = 24.0

Problem = tuple[str, str]


@dataclass(frozen=True)
class Output:
    """The frames a scene renders to: canvas pixels, background (CSS colour or ``None``) and frame rate."""

    width: int = DEFAULT_OUTPUT[0]
    height: int = DEFAULT_OUTPUT[1]
    background: str | None = "#ffffff"
    fps: float = DEFAULT_FPS


@dataclass(frozen=True)
class Camera:
    """The virtual camera, keyframed: where it is, where it looks, how it projects.

    Exactly one of ``look_at`` (a point, with an optional ``roll`` of the image) and ``orientation``
    (yaw, pitch, roll: the view it gives of an object with no rotation) aims it; neither means
    orientation (0, 0, 0), looking along −z. ``fov`` (vertical, degrees; default 40) is for perspective
    cameras, ``ortho_height`` (world units across the canvas height; default the output height) for
    orthographic ones.
    """

    position: Track
    look_at: Track | None = None
    orientation: Track | None = None
    roll: Track | None = None
    projection: Projection = "perspective"
    fov: Track | None = None
    ortho_height: Track | None = None


@dataclass(frozen=True)
class SceneObject:
    """One model placed in the world, keyframed.

    ``model_ref`` is what the document says: a path relative to the scene file (ending in ``.json``) or
    the name of a bundled sample. ``position`` is where the model's origin is, ``orientation`` (yaw,
    pitch, roll) its turn (see `twofold.scene.camera`), ``scale`` world units per model pixel, and
    ``model_time`` the time of the model's own animation at each scene time (``None``: the scene time).
    """

    id: str
    model: Model
    model_ref: str
    position: Track = field(default_factory=lambda: Track.constant((0.0, 0.0, 0.0)))
    orientation: Track = field(default_factory=lambda: Track.constant((0.0, 0.0, 0.0)))
    scale: Track = field(default_factory=lambda: Track.constant(1.0))
    model_time: Track | None = None


@dataclass(frozen=True)
class Scene:
    """Models in a 3D world and a camera, keyframed in time (Di Fiore et al. 2001, §3.2.3).

    ``duration`` in seconds; ``None`` means the time of the latest key (0 for a still).
    """

    camera: Camera
    objects: tuple[SceneObject, ...]
    output: Output = field(default_factory=Output)
    duration: float | None = None
    metadata: Metadata = field(default_factory=Metadata)

    def __post_init__(self) -> None:
        object.__setattr__(self, "objects", tuple(self.objects))

    def tracks(self) -> list[tuple[str, Track]]:
        """Every track with its JSON pointer."""
        out: list[tuple[str, Track]] = []
        for name in ("position", "look_at", "orientation", "roll", "fov", "ortho_height"):
            t = getattr(self.camera, name)
            if t is not None:
                out.append((f"/camera/{name}", t))
        for i, o in enumerate(self.objects):
            for name in ("position", "orientation", "scale", "model_time"):
                t = getattr(o, name)
                if t is not None:
                    out.append((f"/objects/{i}/{name}", t))
        return out

    @property
    def length(self) -> float:
        """The scene's length in seconds: ``duration``, or the latest key time (at least 0)."""
        if self.duration is not None:
            return float(self.duration)
        return max([0.0, *(k.time for _, t in self.tracks() for k in t.keys)])

    @property
    def fps(self) -> float:
        return float(self.output.fps)

    def frame_count(self, fps: float | None = None) -> int:
        """Frames of the scene at ``fps`` (default the output's): frame i shows time i / fps, and the last
        frame is the one before the end, as in any video; a still has one frame."""
        rate = self.fps if fps is None else float(fps)
        return max(1, round(self.length * rate))


# ---------------------------------------------------------------------------------------------- reading


@lru_cache(maxsize=1)
def schema() -> dict[str, Any]:
    """The JSON Schema of version 1 of the scene format, as shipped in the package."""
    text = resources.files("twofold.scene").joinpath("schema", SCHEMA_FILE).read_text("utf-8")
    return json.loads(text)


def _scene_wording(err: Any, where: list[Any]) -> list[Problem] | None:
    """The scene format's own wording of some schema errors (the rest is the common one)."""
    kind = err.validator
    if kind == "type":
        want = err.validator_value
        if isinstance(want, list) and "object" in want and len(want) == 2:
            # a keyframable property: a bare value or a track object
            other = [w for w in want if w != "object"][0]
            return [(pointer(where), f"expected {'a number' if other == 'number' else 'an array'} or a "
                                     f"track object, found {describe(err.instance)}")]
    if kind == "exclusiveMinimum" and "scale" in where:
        return [(pointer(where), f"scale {err.instance!r}: a scale must be greater than 0")]
    if kind == "pattern" and where and where[-1] == "id":
        return [(pointer(where), f"object id {err.instance!r} contains '/': drawable ids are "
                                 "'<object id>/<stroke id>', so an object id has no '/'")]
    return None


def _schema_problems(doc: Any) -> list[Problem]:
    return schema_problems(doc, schema(), _scene_wording)


_CAMERA_TRACKS = ("position", "look_at", "orientation", "roll", "fov", "ortho_height")
_OBJECT_TRACKS = ("position", "orientation", "scale", "model_time")


def _track_problems(value: Any, where: str) -> list[Problem]:
    if not isinstance(value, dict):
        return []
    out: list[Problem] = []
    keys = value["keys"]
    for i in range(1, len(keys)):
        t0, t1 = keys[i - 1]["time"], keys[i]["time"]
        if not t1 > t0:
            out.append((f"{where}/keys/{i}/time", f"time {t1:g} is not after the previous key's time {t0:g}: "
                                                  "keys must be in increasing time order"))
    last = keys[-1]
    if "easing" in last and last["easing"] != "none":
        out.append((f"{where}/keys/{len(keys) - 1}/easing",
                    "the last key starts no segment: a key's easing shapes the way to the next key"))
    return out


def _semantic_problems(doc: dict[str, Any]) -> list[Problem]:
    out: list[Problem] = []
    cam = doc["camera"]
    for name in _CAMERA_TRACKS:
        if name in cam:
            out += _track_problems(cam[name], f"/camera/{name}")
    if "look_at" in cam and "orientation" in cam:
        out.append(("/camera", "the camera is aimed twice: give either 'look_at' or 'orientation', not both"))
    if "roll" in cam and "look_at" not in cam:
        out.append(("/camera/roll", "'roll' turns a look-at camera's image; an orientation has its own roll "
                                    "(its third angle)"))
    projection = cam.get("projection", "perspective")
    if projection == "orthographic" and "fov" in cam:
        out.append(("/camera/fov", "an orthographic camera has no field of view; its 'ortho_height' sets how "
                                   "much it sees"))
    if projection == "perspective" and "ortho_height" in cam:
        out.append(("/camera/ortho_height", "a perspective camera has no 'ortho_height'; its 'fov' sets how "
                                            "much it sees (or set \"projection\": \"orthographic\")"))
    seen: dict[str, int] = {}
    for i, o in enumerate(doc["objects"]):
        for name in _OBJECT_TRACKS:
            if name in o:
                out += _track_problems(o[name], f"/objects/{i}/{name}")
        if o["id"] in seen:
            out.append((f"/objects/{i}/id", f"object id {o['id']!r} is already used by /objects/{seen[o['id']]}"))
        else:
            seen[o["id"]] = i
    from twofold.render.color import paint_problems

    return out + paint_problems(doc.get("output", {}).get("background"), "/output/background")


def check_document(doc: Any) -> list[Problem]:
    """Every problem of a parsed scene document that needs no files, as (JSON pointer, message)."""
    header = header_problems(doc, FORMAT, VERSION, "scene", {
        "twofold": "this is a twofold model, not a scene; a scene refers to models in its \"objects\" "
                   "(see docs/scene-format.md)"})
    if header:
        return header
    problems = _schema_problems(doc)
    if problems:
        return problems
    return _semantic_problems(doc)


def resolve_model_ref(ref: str, base: Path) -> Path | Problem:
    """The file a model reference names, or the problem with it (pointer left to the caller: '').

    A reference ending in ``.json`` is a path, relative to ``base`` (the scene file's folder) unless
    absolute; anything else is the name of a bundled sample.
    """
    from twofold.samples import SAMPLES, sample_path

    if ref.lower().endswith(".json"):
        path = base / ref
        if not path.is_file():
            what = "is a folder" if path.is_dir() else "does not exist"
            return ("", f"model file {ref!r} {what} (looked for {path})")
        return path
    if ref in SAMPLES:
        return sample_path(ref)
    hint = ""
    if (base / f"{ref}.json").is_file():
        hint = f"; to use the file beside the scene, write {ref + '.json'!r}"
    known = ", ".join(SAMPLES) or "(none)"
    return ("", f"{ref!r} is not a bundled sample (they are: {known}), and a model file's path ends in "
                f"'.json'{hint}")


def _load_models(doc: dict[str, Any], base: Path) -> tuple[dict[int, Model], list[Problem]]:
    models: dict[int, Model] = {}
    by_path: dict[Path, Model] = {}
    out: list[Problem] = []
    for i, o in enumerate(doc["objects"]):
        where = f"/objects/{i}/model"
        hit = resolve_model_ref(o["model"], base)
        if isinstance(hit, tuple):
            out.append((where, hit[1]))
            continue
        key = hit.resolve()
        if key not in by_path:
            try:
                by_path[key] = load_model(hit)
            except ModelError as e:
                first = "; ".join(f"{p or '/'}: {m}" for p, m in e.problems[:3])
                more = f" (and {len(e.problems) - 3} more)" if len(e.problems) > 3 else ""
                out.append((where, f"model {o['model']!r} has problems: {first}{more}"))
                continue
            except FileFormatError as e:
                out.append((where, f"model {o['model']!r} cannot be read: {e}"))
                continue
        models[i] = by_path[key]
    return models, out


def scene_from_document(doc: dict[str, Any], models: dict[int, Model]) -> Scene:
    """Build a `Scene` from a document `check_document` accepts and the models of its objects."""
    cam = doc["camera"]

    def opt(name: str) -> Track | None:
        return track_from_document(cam[name]) if name in cam else None

    camera = Camera(position=track_from_document(cam["position"]), look_at=opt("look_at"), orientation=opt("orientation"),
                    roll=opt("roll"), projection=cam.get("projection", "perspective"), fov=opt("fov"),
                    ortho_height=opt("ortho_height"))
    objects = []
    for i, o in enumerate(doc["objects"]):
        objects.append(SceneObject(
            id=o["id"], model=models[i], model_ref=o["model"],
            position=track_from_document(o.get("position", [0.0, 0.0, 0.0])),
            orientation=track_from_document(o.get("orientation", [0.0, 0.0, 0.0])),
            scale=track_from_document(o.get("scale", 1.0)),
            model_time=track_from_document(o["model_time"]) if "model_time" in o else None))
    out = doc.get("output", {})
    output = Output(int(out.get("width", DEFAULT_OUTPUT[0])), int(out.get("height", DEFAULT_OUTPUT[1])),
                    out.get("background", "#ffffff"), float(out.get("fps", DEFAULT_FPS)))
    md = doc.get("metadata", {})
    metadata = Metadata(md.get("name"), md.get("author"), md.get("license"), md.get("description"))
    duration = float(doc["duration"]) if "duration" in doc else None
    return Scene(camera, tuple(objects), output, duration, metadata)


def _read(path: Path) -> Any:
    return _parse(document_text(path, "a scene file", "scene file"), str(path))


def _parse(text: str, source: str) -> Any:
    try:
        return parse_json(text, source)
    except ModelError as e:  # numbers that are not finite, with their pointers
        raise SceneError(e.problems, source) from None


def _build(doc: Any, base: Path, source: str) -> Scene:
    from twofold.scene.checks import timeline_problems

    problems = check_document(doc)
    if problems:
        raise SceneError(problems, source)
    models, problems = _load_models(doc, base)
    if problems:
        raise SceneError(problems, source)
    scene = scene_from_document(doc, models)
    problems = timeline_problems(scene)
    if problems:
        raise SceneError(problems, source)
    return scene


def load_scene(path: str | os.PathLike[str]) -> Scene:
    """Read a scene file and the models it refers to.

    Raises
    ------
    FileFormatError
        The file cannot be read, is not UTF-8, or is not JSON (with line and column).
    SceneError
        Every problem of the document, each with its JSON pointer: schema, rules, models, timeline.
    """
    p = Path(path)
    return _build(_read(p), p.parent, str(p))


def loads_scene(text: str, base: str | os.PathLike[str] = ".", source: str = "<string>") -> Scene:
    """`load_scene` for JSON text; model paths are relative to ``base``."""
    return _build(_parse(text, source), Path(base), source)


def validate_scene(path: str | os.PathLike[str]) -> list[Problem]:
    """Every problem of a scene file as (JSON pointer, message); empty when valid.

    Stops at the first stage with problems (document, then models, then timeline). A file that cannot be
    read at all gives a single problem at the root pointer.
    """
    try:
        load_scene(path)
    except SceneError as e:
        return e.problems
    except FileFormatError as e:
        return [("", str(e))]
    return []


# ---------------------------------------------------------------------------------------------- writing


def document_from_scene(scene: Scene) -> dict[str, Any]:
    """The JSON document of ``scene``; loading it (beside the same models) gives back an equal scene."""
    md = {k: v for k, v in (("name", scene.metadata.name), ("author", scene.metadata.author),
                            ("license", scene.metadata.license),
                            ("description", scene.metadata.description)) if v is not None}
    cam: dict[str, Any] = {"projection": scene.camera.projection}
    for name in _CAMERA_TRACKS:
        t = getattr(scene.camera, name)
        if t is not None:
            cam[name] = document_from_track(t)
    objects = []
    for o in scene.objects:
        entry: dict[str, Any] = {"id": o.id, "model": o.model_ref}
        for name in _OBJECT_TRACKS:
            t = getattr(o, name)
            if t is not None:
                entry[name] = document_from_track(t)
        objects.append(entry)
    doc: dict[str, Any] = {"format": FORMAT, "version": VERSION}
    if md:
        doc["metadata"] = md
    doc["output"] = {"width": scene.output.width, "height": scene.output.height,
                     "background": scene.output.background, "fps": _num(scene.output.fps)}
    if scene.duration is not None:
        doc["duration"] = _num(scene.duration)
    doc["camera"] = cam
    doc["objects"] = objects
    return doc


def _non_finite(node: Any, path: tuple[Any, ...]) -> list[Problem]:
    if isinstance(node, float) and not math.isfinite(node):
        return [(pointer(path), f"{node!r} is not a finite number")]
    if isinstance(node, dict):
        return [p for k, v in node.items() for p in _non_finite(v, (*path, k))]
    if isinstance(node, list):
        return [p for i, v in enumerate(node) for p in _non_finite(v, (*path, i))]
    return []


def scene_problems(scene: Scene) -> list[Problem]:
    """Every problem of a scene built in code, by the same rules as a file, with JSON pointers."""
    from twofold.scene.checks import timeline_problems

    doc = document_from_scene(scene)
    problems = _non_finite(doc, ())
    if problems:
        return problems
    problems = check_document(json.loads(json.dumps(doc)))
    if problems:
        return problems
    return timeline_problems(scene)


def save_scene(scene: Scene, path: str | os.PathLike[str]) -> None:
    """Write ``scene`` to ``path`` atomically. Model references are written as they are: relative
    paths stay relative to the folder the scene is written to."""
    problems = scene_problems(scene)
    if problems:
        raise SceneError(problems, f"{path} (not written)")
    write_text_atomic(path, dumps(document_from_scene(scene)))
