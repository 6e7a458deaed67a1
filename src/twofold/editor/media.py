"""The editor's routes for the page's view and file panels: billboards, uploads, imports, downloads.

Mounted by `twofold.editor.app.create_app` behind the same security layer as every other route (token,
Host, Origin, body size), and answering errors the same way. Described in ``docs/editor-api.md``
(*View and file panels*). What this module decides:

- **Billboards** (``POST /api/billboards``) are what the exploded 3D view draws (Rivers et al. 2010, Fig. 2
  left): each painted stroke's picture at the view, and its anchor in 3D. The library poses; this only
  reads the frame and the evaluator's anchors.
- **Uploads** (``POST /api/upload``) put a file picked in the browser into the model's folder, so that the
  importers, which read files, can read it: only ``.xml`` and ``.svg`` files (what can be imported),
  only inside the folder, never the model or its backup, an existing file only when asked, written
  atomically.
- **Imports** (``POST /api/import_into``) replace the document or add the imported strokes to it, as
  one change (one undo step). Added strokes keep their ids unless the document has them already; then
  they get fresh ones, and every reference among the imported parts follows (mirror partners,
  same-depth links, Boolean expressions, groups, overlap constraints).
- **Downloads** (``POST /api/download``) answer the bytes of an SVG or PNG of a view or a GIF or MP4
  turntable, made by the library's writers, as an attachment; nothing is written in the folder.
"""

from __future__ import annotations

import base64
import binascii
import json
import re
import tempfile
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import JSONResponse, Response
from starlette.routing import Route

from twofold.editor.session import (
    BadRequest,
    Conflict,
    EditorSession,
    InvalidDocument,
    NotFound,
    PathRefused,
    folder_message,
    inside_folder,
    json_bool,
    json_int,
    json_number,
    json_str,
)
from twofold.errors import FileFormatError, ViewError
from twofold.evaluate.boolean import names, parse_expression, resolve_name
from twofold.evaluate.pose import evaluator_for
from twofold.evaluate.views import rotation_of_view
from twofold.io.atomic import write_bytes_atomic
from twofold.io.files import ImportResult
from twofold.io.jsonfile import document_from_model

__all__ = ["DOWNLOAD_TYPES", "UPLOAD_SUFFIXES", "import_job", "media_routes", "merge_documents"]

#: what an upload may be: the files the importers read
UPLOAD_SUFFIXES = (".xml", ".svg")
#: the kinds of download, and their media types
DOWNLOAD_TYPES = {"svg": "image/svg+xml", "png": "image/png", "gif": "image/gif", "mp4": "video/mp4"}
IMPORT_MODES = ("replace", "add")
_SAFE_NAME = re.compile(r"[^A-Za-z0-9._-]+")

RouteMaker = Callable[[str, Callable[[Request], Any], str], Route]


def _app() -> ModuleType:
    # app.py mounts these routes, so it is imported by the time a request comes
    from twofold.editor import app

    return app


def media_routes(session: EditorSession, route: RouteMaker) -> list[Route]:
    """The routes of this module, for ``session``, each made by ``route(path, handler, method)``."""
    media = _Media(session)
    return [
        route("/api/billboards", media.billboards, "POST"),
        route("/api/upload", media.upload, "POST"),
        # /api/import is the replacing import of the first API; /api/import_into also adds
        route("/api/import", media.import_into, "POST"),
        route("/api/import_into", media.import_into, "POST"),
        route("/api/download", media.download, "POST"),
    ]


def _view_fields(body: dict[str, Any]) -> tuple[float, float, float, float]:
    yaw, pitch = json_number(body, "yaw", 0.0), json_number(body, "pitch", 0.0)
    if not -90.0 <= pitch <= 90.0:
        raise ViewError(f"pitch must lie in −90..90 degrees, got {pitch:g}")
    return yaw, pitch, json_number(body, "roll", 0.0), json_number(body, "time", 0.0)


class _Media:
    def __init__(self, session: EditorSession) -> None:
        self.session = session

    # -- the exploded view --

    async def billboards(self, request: Request) -> Response:
        body = await _app()._read_json(request)
        yaw, pitch, _, t = _view_fields(body)
        return JSONResponse(await run_in_threadpool(self._billboards, yaw, pitch, t))

    def _billboards(self, yaw: float, pitch: float, t: float) -> dict[str, Any]:
        rev, _, model = self.session.current()
        ev = evaluator_for(model)
        frame = ev.pose(yaw, pitch, 0.0, t)
        anchors = ev.anchors_at(t)  # (S, 3), object space
        index = {sk.stroke.id: i for i, sk in enumerate(ev.stroke_keys)}
        r = rotation_of_view(frame.yaw_deg, pitch)
        cx, cy = frame.width / 2.0, frame.height / 2.0
        out = []
        for d in frame.drawables:
            i = index[d.stroke_id]
            seen = r @ anchors[i]
            # the billboard lies in the image plane at the depth that orders it; its picture is placed as
            # the canvas shows it, so from the view itself the exploded view is the canvas
            out.append({
                "stroke": d.stroke_id, "name": d.name, "closed": d.closed, "points": d.points.tolist(),
                "subpaths": list(d.subpaths), "depth": d.depth, "anchored": bool(ev.auto[i]),
                "anchor": anchors[i].tolist(), "anchor_view": [float(seen[0] + cx), float(seen[1] + cy), d.depth],
                "style": {"fill": d.style.fill, "stroke": d.style.stroke, "width": d.style.stroke_width,
                          "opacity": d.style.opacity},
            })
        return {"revision": rev, "yaw": frame.yaw_deg, "pitch": pitch, "time": t, "width": frame.width,
                "height": frame.height, "order": frame.order, "billboards": out}

    # -- files --

    async def upload(self, request: Request) -> Response:
        body = await _app()._read_json(request)
        rel = json_str(body, "path")
        target = inside_folder(self.session.folder, rel)
        if target in (self.session.path.resolve(), self.session.backup.resolve()):
            raise PathRefused(f"{rel!r}: the model file and its backup cannot be uploaded over", [("/path", "protected")])
        if target.suffix.lower() not in UPLOAD_SUFFIXES:
            raise BadRequest(f"{rel!r}: only files to import can be uploaded ({', '.join(UPLOAD_SUFFIXES)})",
                             [("/path", f"expected a file ending in {' or '.join(UPLOAD_SUFFIXES)}")])
        try:
            data = base64.b64decode(json_str(body, "data"), validate=True)
        except (binascii.Error, ValueError):
            raise BadRequest("field 'data': expected the file's bytes in base64", [("/data", "not base64")]) from None
        if not target.parent.is_dir():
            raise NotFound(f"{rel!r}: its folder does not exist", [("/path", "no such folder")])
        if target.exists() and not json_bool(body, "overwrite"):
            raise Conflict(f"{rel!r} exists: send \"overwrite\": true to replace it", [("/path", "exists")], exists=True)
        await run_in_threadpool(write_bytes_atomic, target, data)
        return JSONResponse({"path": target.relative_to(self.session.folder.resolve()).as_posix(), "bytes": len(data)})

    async def import_into(self, request: Request) -> Response:
        app = _app()
        body = await app._read_json(request)
        mode = json_str(body, "mode", "replace")
        if mode not in IMPORT_MODES:
            raise BadRequest(f"field 'mode': expected 'replace' or 'add', found {mode!r}", [("/mode", "unknown mode")])
        job, label = import_job(self.session.folder, body)
        base = body.get("base_revision")
        folder = self.session.folder

        def run() -> dict[str, Any]:
            try:
                result = job()
            except FileFormatError as e:
                raise InvalidDocument(folder_message(str(e), folder)) from None
            # a plain JSON copy, detached from the model: documents are stored as the file holds them
            imported = json.loads(json.dumps(document_from_model(result.model), allow_nan=False))
            warnings = [folder_message(w, folder) for w in result.warnings]
            renamed: dict[str, str] = {}
            if mode == "add":
                _, current, _ = self.session.current()
                doc, renamed, more = merge_documents(current, imported)
                warnings += more
                change = self.session.replace(base, doc, f"add {label[len('import '):]}")
            else:
                change = self.session.replace(base, imported, label)
            return {**app._change_json(change), "mode": mode, "warnings": warnings, "renamed": renamed,
                    "resampled": list(result.resampled), "strokes": len(result.model.strokes)}

        return JSONResponse(await run_in_threadpool(run))

    async def download(self, request: Request) -> Response:
        app = _app()
        body = await app._read_json(request)
        kind = json_str(body, "kind")
        if kind not in DOWNLOAD_TYPES:
            raise BadRequest(f"field 'kind': expected one of {', '.join(DOWNLOAD_TYPES)}, found {kind!r}",
                             [("/kind", "unknown kind")])
        yaw, pitch, roll, t = _view_fields(body)
        turntable = kind in ("gif", "mp4")
        if turntable and "pitch" not in body:
            pitch = 10.0
        size = json_int(body, "size", None if kind == "svg" else 512, low=1, high=app.MAX_EXPORT_SIZE)
        frames = json_int(body, "frames", 72, low=1, high=app.MAX_EXPORT_FRAMES)
        fps = json_number(body, "fps", 24.0)
        data, name = await run_in_threadpool(self._render, kind, yaw, pitch, roll, t, size, frames, fps)
        return Response(data, media_type=DOWNLOAD_TYPES[kind],
                        headers={"content-disposition": f'attachment; filename="{name}"'})

    def _render(self, kind: str, yaw: float, pitch: float, roll: float, t: float, size: int | None,
                frames: int, fps: float) -> tuple[bytes, str]:
        _, _, model = self.session.current()
        stem = _SAFE_NAME.sub("-", self.session.path.stem).strip("-") or "model"
        when = f"-t{t:g}" if t else ""
        if kind in ("svg", "png"):
            frame = evaluator_for(model).pose(yaw, pitch, roll, t)
            name = f"{stem}-yaw{frame.yaw_deg:g}-pitch{pitch:g}{when}.{kind}"
            if kind == "svg":
                from twofold.render.svg import frame_to_svg

                return frame_to_svg(frame, size=size).encode("utf-8"), name
            from twofold.render.raster import png_bytes

            return png_bytes(frame, size=size or 512), name
        from twofold.render.video import write_animation
        from twofold.turntable import turntable

        # the writers make files (the MP4 encoder needs one): a private temporary folder, not the model's
        with tempfile.TemporaryDirectory(prefix="twofold-download-") as tmp:
            target = Path(tmp) / f"turntable.{kind}"
            write_animation(turntable(model, frames=frames, pitch=pitch, time=t, roll=roll), target, fps=fps,
                            size=size or 512)
            return target.read_bytes(), f"{stem}-turntable-pitch{pitch:g}{when}.{kind}"


def import_job(folder: Path, body: dict[str, Any]) -> tuple[Callable[[], ImportResult], str]:
    """The import a request asks for (``kind`` ``rivers`` with a ``path``, or ``svg`` with ``views``), as a
    function to run in a worker thread, and the change's label; `BadRequest`/`NotFound` for a bad request.
    """
    kind = json_str(body, "kind")
    if kind == "rivers":
        source = _existing(inside_folder(folder, json_str(body, "path")), "/path")
        return (lambda: _import_rivers(source)), f"import {source.name}"
    if kind != "svg":
        raise BadRequest(f"field 'kind': expected 'rivers' or 'svg', found {kind!r}", [("/kind", "unknown kind")])
    views = body.get("views")
    if not isinstance(views, list) or not views:
        raise BadRequest("field 'views': expected [{\"path\", \"yaw\", \"pitch\"}, ...]",
                         [("/views", "expected a non-empty array")])
    specs = []
    for i, v in enumerate(views):
        where = f"/views/{i}"
        if not isinstance(v, dict):
            raise BadRequest(f"{where}: expected an object", [(where, "expected an object")])
        path = _existing(inside_folder(folder, v.get("path"), f"{where}/path"), f"{where}/path")
        specs.append((path, json_number(v, "yaw", where=where), json_number(v, "pitch", where=where)))
    name = json_str(body, "name", None)
    return (lambda: _import_svg(specs, name)), f"import {', '.join(p.name for p, _, _ in specs)}"


# --- adding one document's strokes to another ----------------------------------------------------------

def _fresh(base: str, taken: set[str]) -> str:
    n = 2
    while f"{base}-{n}" in taken:
        n += 1
    return f"{base}-{n}"


def _renamed_expression(text: str, strokes: list[dict[str, Any]], new_ids: dict[str, str]) -> str:
    """``text`` (a Boolean expression among ``strokes``) with each name written as its stroke's new id."""
    ids = {s["id"]: i for i, s in enumerate(strokes)}
    by_name: dict[str, list[int]] = {}
    for i, s in enumerate(strokes):
        if s.get("name") is not None:
            by_name.setdefault(s["name"], []).append(i)
    spans = []
    for n in names(parse_expression(text)):
        hit = resolve_name(n.name, ids, by_name)
        if isinstance(hit, str):
            continue  # a dangling name stays as it was: the document check reports it
        start = n.column - 1
        end = start + len(n.name) + (2 if text[start] == '"' else 0)
        # written as a quoted id: a name could now be ambiguous, an id never is
        spans.append((start, end, '"' + new_ids[strokes[hit]["id"]] + '"'))
    for start, end, value in sorted(spans, reverse=True):
        text = text[:start] + value + text[end:]
    return text


def merge_documents(current: dict[str, Any], imported: dict[str, Any]
                    ) -> tuple[dict[str, Any], dict[str, str], list[str]]:
    """``current`` with the strokes, groups and overlap constraints of ``imported`` added after its own.

    Returns the new document, the imported stroke ids that were renamed (old -> new) because ``current``
    has them, and warnings for what could not be added. The current document's canvas, settings and
    timeline stay; imported extreme frames are left out (a frame lists every stroke of its model).
    """
    if imported.get("skeleton") is not None:
        raise InvalidDocument("the imported model has a skeleton: it can only replace the document, not be added")
    taken = {s["id"] for s in current.get("strokes", [])}
    new_ids: dict[str, str] = {}
    for s in imported.get("strokes", []):
        new = s["id"] if s["id"] not in taken else _fresh(s["id"], taken)
        taken.add(new)
        new_ids[s["id"]] = new
    strokes = []
    for s in imported.get("strokes", []):
        s = {**s, "id": new_ids[s["id"]]}
        for ref in ("mirror_of", "same_depth_as"):
            if s.get(ref) in new_ids:
                s[ref] = new_ids[s[ref]]
        if isinstance(s.get("boolean"), str):
            s["boolean"] = _renamed_expression(s["boolean"], imported["strokes"], new_ids)
        strokes.append(s)
    group_ids = {g["id"] for g in current.get("groups", [])}
    groups = []
    for g in imported.get("groups", []):
        gid = g["id"] if g["id"] not in group_ids else _fresh(g["id"], group_ids)
        group_ids.add(gid)
        groups.append({**g, "id": gid, "strokes": [new_ids[m] for m in g["strokes"]]})
    constraint_ids = {c["id"] for c in current.get("constraints", []) if "id" in c}
    constraints = []
    for c in imported.get("constraints", []):
        c = {**c, "above": new_ids[c["above"]], "below": new_ids[c["below"]]}
        if "id" in c and c["id"] in constraint_ids:
            c["id"] = _fresh(c["id"], constraint_ids)
        constraint_ids.add(c.get("id", ""))
        constraints.append(c)
    warnings = []
    if imported.get("extreme_frames"):
        warnings.append(f"{len(imported['extreme_frames'])} extreme frame(s) of the imported model left out: "
                        "a frame lists every stroke of one model")
    doc = {**current, "strokes": [*current.get("strokes", []), *strokes]}
    if groups:
        doc["groups"] = [*current.get("groups", []), *groups]
    if constraints:
        doc["constraints"] = [*current.get("constraints", []), *constraints]
    return doc, {k: v for k, v in new_ids.items() if k != v}, warnings


def _existing(path: Path, where: str) -> Path:
    if not path.is_file():
        raise NotFound(f"{path.name}: no such file in the model's folder", [(where, "no such file")])
    return path


def _import_rivers(path: Path) -> Any:
    from twofold.io.rivers import import_rivers

    return import_rivers(path)


def _import_svg(specs: list[tuple[Path, float, float]], name: str | None) -> Any:
    from twofold.io.svg_import import import_svg_views

    return import_svg_views(specs, name=name)
