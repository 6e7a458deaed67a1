"""The editor's HTTP and WebSocket API: a Starlette app over one `EditorSession`.

Every endpoint is described in ``docs/editor-api.md``. What this module decides:

- Security is one ASGI layer (`_Guard`) in front of everything, HTTP and WebSocket alike: the Host must
  be a loopback name (DNS rebinding), an ``Origin`` must be the server's own, the session token must
  come with the request (header, ``?token=`` or the cookie that a ``?token=`` sets), a request that rides
  on the cookie alone must not be a cross-site one (``Sec-Fetch-Site``), and bodies are read whole up to
  ``max_body_bytes`` before any handler sees them (413 beyond). So no route can forget a rule.
- Errors are JSON ``{"error": message, "problems": [[pointer, message], ...]}`` with a status that says
  what kind; an unexpected exception is logged on the server's terminal and answered with a 500 that
  carries no traceback.
- Posing, exporting and importing run in worker threads, so the event loop keeps serving the WebSocket
  and other tabs while a turntable is written.
"""

from __future__ import annotations

import asyncio
import base64
import hashlib
import hmac
import json
import logging
import os
import re
import threading
from collections import OrderedDict
from collections.abc import AsyncIterator, Awaitable, Callable, Sequence
from contextlib import asynccontextmanager
from importlib import resources
from pathlib import Path
from typing import Any

import anyio
from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.datastructures import MutableHeaders
from starlette.exceptions import HTTPException
from starlette.middleware import Middleware
from starlette.requests import HTTPConnection, Request
from starlette.responses import JSONResponse, PlainTextResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.types import ASGIApp, Message, Receive, Scope, Send
from starlette.websockets import WebSocket, WebSocketDisconnect

from twofold.errors import FileFormatError, ModelError, ProblemsError, TwofoldError, ViewError
from twofold.evaluate.pose import evaluator_for
from twofold.evaluate.views import view_key
from twofold.frame import Frame
from twofold.io.jsonfile import parse_json
from twofold.editor.media import media_routes
from twofold.editor.session import (
    AUTOSAVE_DELAY_S,
    BadRequest,
    Change,
    Conflict,
    EditorSession,
    NotFound,
    PathRefused,
    SessionError,
    check_boolean,
    folder_message,
    inside_folder,
    json_bool,
    json_int,
    json_number,
    json_str,
)

__all__ = ["COOKIE_PREFIX", "LOOPBACK_HOSTS", "TOKEN_HEADER", "create_app", "cookie_name"]

log = logging.getLogger("twofold.editor")

#: the request header that carries the session token
TOKEN_HEADER = "X-Twofold-Token"
#: the query parameter that carries it on the first page load
TOKEN_QUERY = "token"
#: the cookie's name is this, an underscore and the port: cookies do not tell ports apart, so two
#: editors open on one machine must not overwrite each other's
COOKIE_PREFIX = "twofold_token"
#: the Host names the editor answers to
LOOPBACK_HOSTS = ("localhost", "127.0.0.1", "::1")
#: the largest raster and animation the export endpoint makes (pixels of the longer side, frames)
MAX_EXPORT_SIZE = 8192
MAX_EXPORT_FRAMES = 3600
#: poses remembered per tab, for the depth order's hysteresis (a tab's last view)
MAX_TABS = 64
#: files listed by GET /api/files, and how deep into subfolders
MAX_LISTED_FILES = 2000
MAX_LIST_DEPTH = 3

_SECURITY_HEADERS = (
    ("x-content-type-options", "nosniff"),
    # the first page load's URL holds the token: never send it on as a referrer
    ("referrer-policy", "no-referrer"),
    ("x-frame-options", "DENY"),
    ("cache-control", "no-store"),
    ("cross-origin-opener-policy", "same-origin"),
    ("cross-origin-resource-policy", "same-origin"),
)
_CSP = ("default-src 'self'; script-src 'self'{scripts}; style-src 'self' 'unsafe-inline'; "
        "img-src 'self' data: blob:; connect-src 'self'{connect}; object-src 'none'; base-uri 'none'; "
        "form-action 'self'; frame-ancestors 'none'")
_INLINE = re.compile(r"<script\b[^>]*>(.*?)</script>", re.S | re.I)
_HOST = re.compile(r"\[([0-9A-Fa-f:.]+)\](?::(\d{1,5}))?|([^:\[\]/\s]+)(?::(\d{1,5}))?")
EXPORT_KINDS = {"svg": ".svg", "png": ".png", "gif": ".gif", "mp4": ".mp4"}


class UnsupportedMediaType(SessionError):
    """A request body that is not ``application/json``."""

    status = 415


class PayloadTooLarge(SessionError):
    """A request body over the size limit."""

    status = 413


def cookie_name(port: int | None) -> str:
    """The name of the token cookie for the editor on ``port``."""
    return f"{COOKIE_PREFIX}_{port if port is not None else 80}"


def error_response(status: int, message: str, problems: Sequence[tuple[str, str]] = (), **extra: Any) -> JSONResponse:
    """The JSON of every error: ``{"error": ..., "problems": [[pointer, message], ...], ...extra}``."""
    return JSONResponse({"error": message, "problems": [[p, m] for p, m in problems], **extra}, status_code=status)


def _split_host(value: str) -> tuple[str, int | None] | None:
    m = _HOST.fullmatch(value.strip())
    if m is None:
        return None
    name, port = (m.group(1), m.group(2)) if m.group(1) is not None else (m.group(3), m.group(4))
    return name.lower(), int(port) if port is not None else None


# --- the security layer ---------------------------------------------------------------------------------

class _Guard:
    """ASGI middleware that applies every security rule before any route runs (see the module's doc)."""

    def __init__(self, app: ASGIApp, token: str, hosts: Sequence[str], port: int | None, max_body_bytes: int) -> None:
        self.app = app
        self._token = token.encode("utf-8")
        self.hosts = {h.lower().strip("[]") for h in hosts}
        self.port = port
        self.max_body_bytes = max_body_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        conn = HTTPConnection(scope)
        host = conn.headers.get("host", "")
        refusal = self._host_refusal(host) or self._origin_refusal(conn, host)
        via = None
        if refusal is None:
            via = self._token_source(conn, host)
            if via is None:
                refusal = (401, "the session token is missing or wrong: open the URL that `twofold edit` printed "
                                f"(it ends in ?token=...), or send the {TOKEN_HEADER} header")
            elif via == "cookie":
                refusal = self._cross_site_refusal(conn)
        if refusal is not None:
            await self._refuse(scope, receive, send, *refusal)
            return
        if scope["type"] == "websocket":
            await self.app(scope, receive, send)
            return
        body = await self._read_body(conn, receive, send, scope)
        if body is None:
            return
        replayed = False

        async def replay() -> Message:
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        cookie = (f"{cookie_name(self._port_of(host))}={self._token.decode()}; HttpOnly; SameSite=Strict; Path=/"
                  if via == "query" else None)

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = MutableHeaders(scope=message)
                for name, value in _SECURITY_HEADERS:
                    if name not in headers:
                        headers[name] = value
                if "content-security-policy" not in headers:
                    headers["content-security-policy"] = _CSP.format(scripts="", connect="")
                if cookie is not None:
                    headers.append("set-cookie", cookie)
            await send(message)

        await self.app(scope, replay, send_with_headers)

    def _port_of(self, host: str) -> int | None:
        if self.port is not None:
            return self.port
        parsed = _split_host(host)
        return parsed[1] if parsed is not None else None

    def _host_refusal(self, host: str) -> tuple[int, str] | None:
        parsed = _split_host(host) if host else None
        if parsed is None:
            return 400, "the request has no valid Host header"
        name, port = parsed
        if name not in self.hosts:
            # a page on another name that resolves to this machine (DNS rebinding) gets here
            return 403, f"Host {host!r} refused: the editor answers only to {', '.join(sorted(self.hosts))}"
        if self.port is not None and (port if port is not None else 80) != self.port:
            return 403, f"Host {host!r} refused: the editor listens on port {self.port}"
        return None

    def _origin_refusal(self, conn: HTTPConnection, host: str) -> tuple[int, str] | None:
        origin = conn.headers.get("origin")
        if origin is None:
            return None  # same-origin GETs and non-browser clients send none; the token still applies
        if origin.lower() != f"http://{host.lower()}":
            return 403, f"cross-origin request refused: Origin {origin!r} is not this editor's (http://{host})"
        return None

    def _token_source(self, conn: HTTPConnection, host: str) -> str | None:
        """Where a valid token came from (``header``, ``query``, ``cookie``), or None."""
        given = conn.headers.get(TOKEN_HEADER)
        source = "header"
        if given is None:
            given, source = conn.query_params.get(TOKEN_QUERY), "query"
        if given is None:
            given, source = conn.cookies.get(cookie_name(self._port_of(host))), "cookie"
        if given is None:
            return None
        # constant time, so that the token cannot be guessed a character at a time from response times
        return source if hmac.compare_digest(given.encode("utf-8"), self._token) else None

    def _cross_site_refusal(self, conn: HTTPConnection) -> tuple[int, str] | None:
        # a cookie is sent by the browser whatever page asked: a request that rides on it alone must come
        # from this editor's own pages (another port on localhost is "same-site" but not same-origin)
        site = conn.headers.get("sec-fetch-site")
        if site is not None and site not in ("same-origin", "none"):
            return 403, f"cross-site request refused (Sec-Fetch-Site: {site})"
        return None

    async def _refuse(self, scope: Scope, receive: Receive, send: Send, status: int, message: str) -> None:
        if scope["type"] == "websocket":
            ws = WebSocket(scope, receive, send)
            await ws.receive()  # the connect message
            if "websocket.http.response" in scope.get("extensions", {}):
                await ws.send_denial_response(error_response(status, message))
            else:
                await ws.close(code=1008, reason=message[:120])
            return
        path = scope.get("path", "")
        response: Response
        if path.startswith("/api/"):
            response = error_response(status, message)
        else:
            response = PlainTextResponse(f"twofold edit: {message}\n", status_code=status)
        await response(scope, receive, send)

    async def _read_body(self, conn: HTTPConnection, receive: Receive, send: Send, scope: Scope) -> bytes | None:
        """The whole body, or None after answering 413 (or when the client went away)."""
        too_large = f"request body over the limit of {self.max_body_bytes} bytes"
        length = conn.headers.get("content-length")
        if length is not None:
            if not length.isdigit():
                await error_response(400, "bad Content-Length header")(scope, receive, send)
                return None
            if int(length) > self.max_body_bytes:
                await error_response(413, too_large)(scope, receive, send)
                return None
        chunks: list[bytes] = []
        total = 0
        while True:
            message = await receive()
            if message["type"] == "http.disconnect":
                return None
            chunk = message.get("body", b"")
            total += len(chunk)
            if total > self.max_body_bytes:  # a chunked body has no Content-Length to refuse it early
                await error_response(413, too_large)(scope, receive, send)
                return None
            chunks.append(chunk)
            if not message.get("more_body", False):
                return b"".join(chunks)


# --- the API --------------------------------------------------------------------------------------------

Handler = Callable[[Request], Awaitable[Response]]


def _json_errors(handler: Handler, folder: Path) -> Handler:
    """Answer every failure of ``handler`` as the JSON error of its kind; never a traceback.

    The library's messages name files by their full path; the page knows the folder, so it is taken out.
    """
    async def run(request: Request) -> Response:
        try:
            return await handler(request)
        except Exception as e:  # noqa: BLE001 - every failure becomes its JSON answer
            status, body = error_of(e, folder, f"{request.method} {request.url.path}")
            return JSONResponse(body, status_code=status)

    return run


def error_of(e: Exception, folder: Path, what: str) -> tuple[int, dict[str, Any]]:
    """The status and JSON body that answer a failure (`error_response`'s layout); an unexpected one is
    logged with ``what`` failed, and answered without its details."""
    if isinstance(e, SessionError):
        status, message, problems, extra = e.status, e.message, e.problems, e.extra
    elif isinstance(e, ProblemsError):
        status, message, problems, extra = 422, str(e), list(e.problems), {}
    elif isinstance(e, TwofoldError):
        status, message, problems, extra = 422, str(e), [], {}
    else:
        log.error("twofold edit: %s failed", what, exc_info=e)
        status, message, problems, extra = 500, "internal error in the editor server; its terminal shows the details", [], {}
    body = {"error": folder_message(message, folder), "problems": [[p, m] for p, m in problems], **extra}
    return status, body


async def _read_json(request: Request) -> dict[str, Any]:
    ctype = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if ctype != "application/json":
        raise UnsupportedMediaType(f"expected a JSON body (Content-Type: application/json), found {ctype or 'none'!r}")
    raw = await request.body()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise BadRequest(f"request body: byte {e.start}: not UTF-8") from None
    try:
        body = parse_json(text, "request body")
    except FileFormatError as e:
        raise BadRequest(str(e)) from None
    except ModelError as e:
        raise BadRequest("request body: numbers must be finite", e.problems) from None
    if not isinstance(body, dict):
        raise BadRequest("request body: expected a JSON object", [("", "expected an object")])
    return body


def _change_json(change: Change) -> dict[str, Any]:
    return {"revision": change.revision, "label": change.label, "can_undo": change.can_undo,
            "can_redo": change.can_redo, "committed": change.committed}


def _label(body: dict[str, Any]) -> str | None:
    label = json_str(body, "label", None)
    return None if label is None else label[:200]


class _Api:
    """The endpoints, bound to one session."""

    def __init__(self, session: EditorSession, max_body_bytes: int) -> None:
        self.session = session
        self.max_body_bytes = max_body_bytes
        self._tabs: OrderedDict[str, tuple[int, Frame]] = OrderedDict()
        self._lock = threading.Lock()
        self._index_html = resources.files("twofold.editor").joinpath("static", "index.html").read_text("utf-8")
        hashes = [base64.b64encode(hashlib.sha256(s.encode("utf-8")).digest()).decode()
                  for s in _INLINE.findall(self._index_html) if s.strip()]
        self._script_hashes = "".join(f" 'sha256-{h}'" for h in hashes)

    # -- the page --

    async def index(self, request: Request) -> Response:
        host = request.headers.get("host", "")
        csp = _CSP.format(scripts=self._script_hashes, connect=f" ws://{host}")
        return Response(self._index_html, media_type="text/html; charset=utf-8",
                        headers={"content-security-policy": csp})

    # -- the document --

    async def get_model(self, request: Request) -> Response:
        snap = await run_in_threadpool(self.session.snapshot)
        body: dict[str, Any] = {
            "file": self.session.path.name, "revision": snap.revision, "state": snap.state,
            "document": snap.document, "problems": [[p, m] for p, m in snap.problems],
            "saved_revision": snap.saved_revision, "save_error": snap.save_error,
            "dirty": snap.state != "invalid" and snap.saved_revision != snap.revision and
            not (snap.state == "new" and snap.revision == 0),
            "undo": snap.undo, "redo": snap.redo, "warnings": snap.warnings,
            "max_body_bytes": self.max_body_bytes, "autosave_delay_s": self.session.autosave_delay_s,
        }
        if snap.state == "invalid":
            body["text"] = snap.text
            n = len(snap.problems)
            return JSONResponse({"error": f"{self.session.path.name} failed to load ({n} problem{'s' if n != 1 else ''}); "
                                          "it is not changed until a valid document is put in its place", **body},
                                status_code=422)
        return JSONResponse(body)

    async def put_model(self, request: Request) -> Response:
        body = await _read_json(request)
        if "document" not in body:
            raise BadRequest("missing field 'document'", [("/document", "missing required field")])
        change = await run_in_threadpool(self.session.replace, body.get("base_revision"), body["document"],
                                         _label(body) or "replace the document", dry_run=json_bool(body, "dry_run"))
        return JSONResponse(_change_json(change))

    async def ops(self, request: Request) -> Response:
        body = await _read_json(request)
        change = await run_in_threadpool(self.session.apply, body.get("base_revision"), body.get("ops"),
                                         _label(body), dry_run=json_bool(body, "dry_run"))
        return JSONResponse(_change_json(change))

    async def undo(self, request: Request) -> Response:
        body = await _read_json(request)
        return JSONResponse(_change_json(await run_in_threadpool(self.session.undo, body.get("base_revision"))))

    async def redo(self, request: Request) -> Response:
        body = await _read_json(request)
        return JSONResponse(_change_json(await run_in_threadpool(self.session.redo, body.get("base_revision"))))

    async def save(self, request: Request) -> Response:
        body = await _read_json(request)
        saved = await run_in_threadpool(self.session.save, json_bool(body, "force"))
        return JSONResponse({"saved_revision": saved, "revision": self.session.revision})

    async def reload(self, request: Request) -> Response:
        body = await _read_json(request)
        return JSONResponse(_change_json(await run_in_threadpool(self.session.reload, body.get("base_revision"))))

    # -- views --

    async def pose(self, request: Request) -> Response:
        return JSONResponse(await self._pose_of(await _read_json(request)))

    async def _pose_of(self, body: Any) -> dict[str, Any]:
        """The answer to a pose request's body (over HTTP or the WebSocket)."""
        if not isinstance(body, dict):
            raise BadRequest("expected a JSON object", [("", "expected an object")])
        yaw, pitch = json_number(body, "yaw"), json_number(body, "pitch")
        roll, t = json_number(body, "roll", 0.0), json_number(body, "time", 0.0)
        size = json_int(body, "size", None, low=1, high=MAX_EXPORT_SIZE)
        tab = json_str(body, "tab", None)
        points = json_bool(body, "points")
        return await run_in_threadpool(self._pose, yaw, pitch, roll, t, size, tab, points)

    def _pose(self, yaw: float, pitch: float, roll: float, t: float, size: int | None, tab: str | None,
              points: bool) -> dict[str, Any]:
        from twofold.render.svg import frame_to_svg

        rev, _, model = self.session.current()
        previous = None
        if tab is not None:
            with self._lock:
                hit = self._tabs.get(tab)
            if hit is not None and hit[0] == rev:
                previous = hit[1]
        frame = evaluator_for(model).pose(yaw, pitch, roll, t, previous=previous)
        svg = frame_to_svg(frame, size=size)
        if tab is not None:
            with self._lock:
                self._tabs[tab] = (rev, frame)
                self._tabs.move_to_end(tab)
                while len(self._tabs) > MAX_TABS:
                    self._tabs.popitem(last=False)
        out: dict[str, Any] = {"revision": rev, "svg": svg, "order": frame.order, "width": frame.width,
                               "height": frame.height, "yaw": frame.yaw_deg, "pitch": frame.pitch_deg,
                               "roll": frame.roll_deg, "time": frame.time, "warnings": list(frame.warnings)}
        if points:
            out["drawables"] = [{"stroke": d.stroke_id, "closed": d.closed, "points": d.points.tolist(),
                                 "subpaths": list(d.subpaths)} for d in frame.drawables]
        return out

    def _stroke_index(self, model: Any, stroke: str) -> int:
        for i, s in enumerate(model.strokes):
            if s.id == stroke:
                return i
        raise NotFound(f"no stroke has the id {stroke!r}", [("/stroke", f"no stroke has the id {stroke!r}")])

    async def control_points(self, request: Request) -> Response:
        body = await _read_json(request)
        stroke = json_str(body, "stroke")
        yaw, pitch, t = json_number(body, "yaw"), json_number(body, "pitch"), json_number(body, "time", 0.0)
        return JSONResponse(await run_in_threadpool(self._control_points, stroke, yaw, pitch, t))

    def _control_points(self, stroke: str, yaw: float, pitch: float, t: float) -> dict[str, Any]:
        if not -90.0 <= pitch <= 90.0:
            raise ViewError(f"pitch must lie in −90..90 degrees, got {pitch:g}")
        rev, _, model = self.session.current()
        s = model.strokes[self._stroke_index(model, stroke)]
        ev = evaluator_for(model)
        pts = ev.control_points(stroke, yaw, pitch, t)
        key_view, to_key = ev.key_space(stroke, yaw, pitch, t)
        key_index = next((k for k, key in enumerate(s.keys)
                          if view_key(key.yaw_deg, key.pitch_deg) == key_view and key.time == t), None)
        return {"revision": rev, "stroke": stroke, "yaw": yaw, "pitch": pitch, "time": t, "curve": s.curve,
                "closed": s.closed, "mirror_of": s.mirror_of, "points": pts.tolist(),
                "canvas_offset": [model.canvas.width / 2.0, model.canvas.height / 2.0],
                "key_view": [key_view[0], key_view[1]], "key_points": to_key(pts).tolist(), "key_index": key_index}

    async def keys(self, request: Request) -> Response:
        body = await _read_json(request)
        stroke = json_str(body, "stroke")
        return JSONResponse(await run_in_threadpool(self._keys, stroke))

    def _keys(self, stroke: str) -> dict[str, Any]:
        rev, _, model = self.session.current()
        i = self._stroke_index(model, stroke)
        keys = evaluator_for(model).stroke_keys[i].keys
        return {"revision": rev, "stroke": stroke,
                "keys": [{"yaw": k.yaw_deg, "pitch": k.pitch_deg, "time": k.time, "source": k.source,
                          "drawn_index": k.drawn_index} for k in keys]}

    async def check_boolean(self, request: Request) -> Response:
        body = await _read_json(request)
        stroke, text = json_str(body, "stroke"), json_str(body, "expression")
        return JSONResponse(await run_in_threadpool(self._check_boolean, stroke, text))

    def _check_boolean(self, stroke: str, text: str) -> dict[str, Any]:
        rev, doc, _ = self.session.current()
        found = check_boolean(doc, stroke, text)
        return {"revision": rev, "stroke": stroke, "ok": found.ok, "refers_to": found.refers_to,
                "problems": [{"column": c, "message": m} for c, m in found.problems]}

    # -- files --

    def _protected(self, target: Path) -> bool:
        return target in (self.session.path.resolve(), self.session.backup.resolve())

    async def export(self, request: Request) -> Response:
        body = await _read_json(request)
        kind = json_str(body, "kind")
        if kind not in EXPORT_KINDS:
            raise BadRequest(f"field 'kind': expected one of {', '.join(EXPORT_KINDS)}, found {kind!r}",
                             [("/kind", "unknown kind")])
        rel = json_str(body, "path")
        target = inside_folder(self.session.folder, rel)
        if target.suffix.lower() != EXPORT_KINDS[kind]:
            raise BadRequest(f"{rel!r}: a {kind} export is written to a file ending in {EXPORT_KINDS[kind]}",
                             [("/path", f"expected a {EXPORT_KINDS[kind]} file")])
        if self._protected(target):
            raise PathRefused(f"{rel!r}: the model file and its backup cannot be export targets", [("/path", "protected")])
        if target.exists() and not json_bool(body, "overwrite"):
            raise Conflict(f"{rel!r} exists: send \"overwrite\": true to replace it", [("/path", "exists")], exists=True)
        if not target.parent.is_dir():
            raise NotFound(f"{rel!r}: its folder does not exist", [("/path", "no such folder")])
        size_default = None if kind == "svg" else 512
        job: dict[str, Any] = {
            "kind": kind, "target": target, "size": json_int(body, "size", size_default, low=1, high=MAX_EXPORT_SIZE),
            "yaw": json_number(body, "yaw", 0.0), "pitch": json_number(body, "pitch", 10.0 if kind in ("gif", "mp4") else 0.0),
            "roll": json_number(body, "roll", 0.0), "time": json_number(body, "time", 0.0),
            "frames": json_int(body, "frames", 72, low=1, high=MAX_EXPORT_FRAMES),
            "fps": json_number(body, "fps", 24.0),
        }
        result = await run_in_threadpool(self._export, job)
        result["path"] = target.relative_to(self.session.folder.resolve()).as_posix()
        return JSONResponse(result)

    def _export(self, job: dict[str, Any]) -> dict[str, Any]:
        rev, _, model = self.session.current()
        target: Path = job["target"]
        kind = job["kind"]
        warnings: list[str] = []
        frames = 1
        if kind in ("svg", "png"):
            frame = evaluator_for(model).pose(job["yaw"], job["pitch"], job["roll"], job["time"])
            warnings = list(frame.warnings)
            if kind == "svg":
                from twofold.render.svg import write_svg

                write_svg(frame, target, size=job["size"])
            else:
                from twofold.render.raster import write_png

                write_png(frame, target, size=job["size"])
        else:
            from twofold.render.video import write_animation
            from twofold.turntable import turntable

            frames = write_animation(turntable(model, frames=job["frames"], pitch=job["pitch"], time=job["time"],
                                               roll=job["roll"]), target, fps=job["fps"], size=job["size"])
        return {"revision": rev, "kind": kind, "bytes": target.stat().st_size, "frames": frames,
                "warnings": warnings}

    async def files(self, request: Request) -> Response:
        exts = {e.strip().lower().lstrip(".") for e in request.query_params.get("ext", "").split(",") if e.strip()}
        return JSONResponse(await run_in_threadpool(self._files, exts))

    def _files(self, exts: set[str]) -> dict[str, Any]:
        root = self.session.folder.resolve()
        out: list[dict[str, Any]] = []
        truncated = False
        for folder, dirs, names in os.walk(root):
            here = Path(folder)
            depth = len(here.relative_to(root).parts)
            dirs[:] = sorted(d for d in dirs if not d.startswith(".") and depth < MAX_LIST_DEPTH
                             and (here / d).resolve().is_relative_to(root))
            for name in sorted(names):
                p = here / name
                if name.startswith(".") or (exts and p.suffix.lower().lstrip(".") not in exts):
                    continue
                if not p.resolve().is_relative_to(root) or not p.is_file():
                    continue  # a symlink leading out is not shown, as it could not be read
                if len(out) >= MAX_LISTED_FILES:
                    truncated = True
                    break
                out.append({"path": p.relative_to(root).as_posix(), "bytes": p.stat().st_size})
        return {"files": out, "truncated": truncated}

    # -- the WebSocket --

    async def _socket_pose(self, request: dict[str, Any], put: Callable[[dict[str, Any]], None]) -> None:
        """Answer a ``{"type": "pose", "id", ...}`` message as `POST /api/pose` would: ``{"type": "pose",
        "id", "status", "body"}``, the body the HTTP answer's."""
        rid = request.get("id")
        fields = {k: v for k, v in request.items() if k not in ("type", "id")}
        try:
            status, body = 200, await self._pose_of(fields)
        except Exception as e:  # noqa: BLE001 - answered as POST /api/pose would answer it
            status, body = error_of(e, self.session.folder, "a pose over the WebSocket")
        put({"type": "pose", "id": rid, "status": status, "body": body})

    async def websocket(self, websocket: WebSocket) -> None:
        await websocket.accept()
        loop = asyncio.get_running_loop()
        queue: asyncio.Queue[dict[str, Any]] = asyncio.Queue(maxsize=256)

        def put(event: dict[str, Any]) -> None:
            if queue.full():  # a tab that does not read: the latest revision is what matters
                queue.get_nowait()
            queue.put_nowait(event)

        def on_event(event: dict[str, Any]) -> None:
            try:
                loop.call_soon_threadsafe(put, event)
            except RuntimeError:
                pass  # the loop is closed: the server is stopping and the socket with it

        unsubscribe = self.session.subscribe(on_event)
        try:
            await websocket.send_json({"type": "revision", "revision": self.session.revision, "label": None})
            async with anyio.create_task_group() as tg:
                async def push() -> None:
                    while True:
                        await websocket.send_json(await queue.get())

                tg.start_soon(push)
                while True:
                    message = await websocket.receive()
                    if message["type"] == "websocket.disconnect":
                        break
                    data = message.get("text") or message.get("bytes") or ""
                    if len(data) > self.max_body_bytes:
                        await websocket.close(code=1009)
                        break
                    request = _socket_request(data)
                    if request is not None and request.get("type") == "pose":
                        tg.start_soon(self._socket_pose, request, put)
                tg.cancel_scope.cancel()
        except WebSocketDisconnect:
            pass
        finally:
            unsubscribe()


def _socket_request(data: str | bytes) -> dict[str, Any] | None:
    """A WebSocket message as a JSON object, or None (anything else is ignored)."""
    try:
        message = json.loads(data)
    except (ValueError, UnicodeDecodeError):
        return None
    return message if isinstance(message, dict) else None


async def _http_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, HTTPException)
    return error_response(exc.status_code, f"{request.method} {request.url.path}: {exc.detail}")


def create_app(model_path: str | os.PathLike[str], token: str, *, max_body_bytes: int = 5_000_000,
               autosave_delay_s: float = AUTOSAVE_DELAY_S, port: int | None = None,
               hosts: Sequence[str] = LOOPBACK_HOSTS) -> Starlette:
    """The editor's Starlette app for the model file ``model_path``, guarded by ``token``.

    Parameters
    ----------
    model_path : path
        The model file; it need not exist (a new empty model, written on the first edit). A file that fails
        to load is served with its problems and not replaced until a valid document is put in its place.
    token : str
        The session's secret; every HTTP request and WebSocket must carry it (see docs/editor-api.md).
    max_body_bytes : int
        The largest request body (and WebSocket message) taken; larger ones get 413.
    autosave_delay_s : float
        Seconds from the first unsaved edit to its autosave.
    port : int, optional
        The port the server listens on: then a Host header must name it. None accepts any port (tests).
    hosts : sequence of str
        The Host names accepted (loopback names by default).

    The session is ``app.state.session``; it is closed (its last edits written) when the app shuts down.
    """
    if not token or len(token) < 16:
        raise TwofoldError("the editor's session token must be at least 16 characters")
    session = EditorSession(Path(model_path), autosave_delay_s=autosave_delay_s)
    api = _Api(session, max_body_bytes)
    static = resources.files("twofold.editor").joinpath("static")

    def route(path: str, handler: Handler, method: str) -> Route:
        return Route(path, _json_errors(handler, session.folder), methods=[method])

    routes = [
        Route("/", api.index, methods=["GET"]),
        route("/api/model", api.get_model, "GET"),
        route("/api/model", api.put_model, "PUT"),
        route("/api/ops", api.ops, "POST"),
        route("/api/undo", api.undo, "POST"),
        route("/api/redo", api.redo, "POST"),
        route("/api/save", api.save, "POST"),
        route("/api/reload", api.reload, "POST"),
        route("/api/pose", api.pose, "POST"),
        route("/api/control_points", api.control_points, "POST"),
        route("/api/keys", api.keys, "POST"),
        route("/api/check_boolean", api.check_boolean, "POST"),
        route("/api/export", api.export, "POST"),
        route("/api/files", api.files, "GET"),
        *media_routes(session, route),
        WebSocketRoute("/ws", api.websocket),
        Mount("/static", StaticFiles(directory=str(static)), name="static"),
    ]

    @asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        try:
            yield
        finally:
            await run_in_threadpool(session.close)

    app = Starlette(routes=routes, lifespan=lifespan, exception_handlers={HTTPException: _http_error},
                    middleware=[Middleware(_Guard, token=token, hosts=hosts, port=port, max_body_bytes=max_body_bytes)])
    app.state.session = session
    return app
