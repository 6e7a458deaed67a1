"""`twofold edit`: the editor's server on a free local port, opened in the browser with a session token.

As Jupyter does: a random token is made for each run, the URL that carries it is printed and opened in
the browser, and the first page load trades it for a cookie (see ``docs/editor-api.md``). The server
listens on 127.0.0.1 unless told otherwise; the socket is bound here, before the app is made, so that
the app knows its port and refuses Host headers that name another.
"""

from __future__ import annotations

import os
import secrets
import socket
import sys
import threading
import time
import webbrowser
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from twofold.errors import TwofoldError
from twofold.editor.session import AUTOSAVE_DELAY_S

__all__ = ["EditorServer", "editor_url", "new_token", "prepare_editor", "run_editor"]

#: the largest request body, and WebSocket message, the server takes
MAX_BODY_BYTES = 5_000_000
#: how long to wait for the server to listen before opening the browser anyway
BROWSER_WAIT_S = 10.0
_WILDCARDS = ("", "0.0.0.0", "::")


def new_token() -> str:
    """A fresh session token: 32 random bytes, URL-safe text."""
    return secrets.token_urlsafe(32)


def editor_url(host: str, port: int, token: str) -> str:
    """The URL that opens the editor: ``http://HOST:PORT/?token=TOKEN``."""
    shown = "127.0.0.1" if host in _WILDCARDS else host
    if ":" in shown:
        shown = f"[{shown}]"
    return f"http://{shown}:{port}/?token={token}"


def _require_server() -> Any:
    try:
        import starlette  # noqa: F401
        import uvicorn
    except ImportError as e:
        raise TwofoldError(f"twofold edit needs the editor's dependencies (starlette, uvicorn, websockets): "
                           f"{e.name} is not installed") from None
    return uvicorn


@dataclass
class EditorServer:
    """A prepared editor: the uvicorn server, its listening socket and the URL to open."""

    server: Any
    socket: socket.socket
    url: str
    port: int
    app: Any

    def run(self) -> None:
        """Serve until stopped (Ctrl+C, or `stop` from another thread); the socket is closed after."""
        try:
            self.server.run(sockets=[self.socket])
        finally:
            self.socket.close()

    def stop(self) -> None:
        """Ask the server to stop; it writes any unsaved edit on its way out."""
        self.server.should_exit = True

    @property
    def started(self) -> bool:
        return bool(self.server.started)


def prepare_editor(path: str | os.PathLike[str], host: str = "127.0.0.1", port: int = 0, *,
                   token: str | None = None, max_body_bytes: int = MAX_BODY_BYTES,
                   autosave_delay_s: float = AUTOSAVE_DELAY_S) -> EditorServer:
    """Bind the socket (``port=0``: a free one), make the app and the server; nothing is served yet.

    Raises `TwofoldError` for a model path whose folder does not exist, a folder given as the model, or an
    address that cannot be bound.
    """
    uvicorn = _require_server()
    from twofold.editor.app import LOOPBACK_HOSTS, create_app

    model = Path(path)
    if model.is_dir():
        raise TwofoldError(f"{model}: is a folder; give the model file (MODEL.json) to edit")
    if model.suffix.lower() != ".json":
        raise TwofoldError(f"{model}: a model file ends in .json")
    if not model.absolute().parent.is_dir():
        raise TwofoldError(f"{model}: its folder does not exist")
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    # proto given explicitly: asyncio sets TCP_NODELAY only on sockets that say they are TCP, and without
    # it every small response waits ~40 ms for a delayed ACK
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    try:
        if port:
            # a fixed port can be taken again at once after the last run stopped
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((host, port))
        sock.listen(128)
    except OSError as e:
        sock.close()
        raise TwofoldError(f"cannot listen on {host}:{port}: {e.strerror or e}") from None
    actual = int(sock.getsockname()[1])
    hosts = tuple(LOOPBACK_HOSTS)
    if host not in _WILDCARDS and host.lower() not in hosts:
        # an address asked for by name is one the user means to reach the editor by
        hosts += (host,)
    token = token or new_token()
    try:
        app = create_app(model, token, max_body_bytes=max_body_bytes, autosave_delay_s=autosave_delay_s,
                         port=actual, hosts=hosts)
    except BaseException:
        sock.close()
        raise
    config = uvicorn.Config(app, log_level="warning", access_log=False, ws_max_size=max_body_bytes,
                            proxy_headers=False, server_header=False, lifespan="on")
    return EditorServer(uvicorn.Server(config), sock, editor_url(host, actual, token), actual, app)


def _open_when_listening(editor: EditorServer) -> None:
    deadline = time.monotonic() + BROWSER_WAIT_S
    while not editor.started and time.monotonic() < deadline:
        time.sleep(0.05)
    try:
        opened = webbrowser.open(editor.url)
    except webbrowser.Error:
        opened = False
    if not opened:
        print("twofold edit: no browser could be opened; open the URL above in one", file=sys.stderr, flush=True)


def run_editor(path: str | os.PathLike[str], host: str = "127.0.0.1", port: int = 0,
               open_browser: bool = True, *, token: str | None = None,
               max_body_bytes: int = MAX_BODY_BYTES, autosave_delay_s: float = AUTOSAVE_DELAY_S) -> None:
    """Serve the editor for the model file ``path`` until Ctrl+C.

    Parameters
    ----------
    path : path
        The model file (``.json``); a new one if it does not exist.
    host : str
        The address to listen on: 127.0.0.1 by default, reachable from this machine only. Another address
        is also accepted as a Host name; a wildcard (0.0.0.0) listens everywhere but answers only to
        loopback names.
    port : int
        0 picks a free port.
    open_browser : bool
        Open the URL in the default browser once the server listens.
    token : str, optional
        The session token (a random one by default).

    The URL with the token is printed on stdout. Edits are autosaved as they are made; on the way out the
    last ones are written.
    """
    editor = prepare_editor(path, host, port, token=token, max_body_bytes=max_body_bytes,
                            autosave_delay_s=autosave_delay_s)
    print(f"twofold edit: {path}\n    {editor.url}\n"
          "Open that URL (it holds this session's token). Edits are saved as you make them; Ctrl+C stops.",
          flush=True)
    if host in _WILDCARDS:
        print("warning: listening on every address, but answering only to localhost and 127.0.0.1",
              file=sys.stderr, flush=True)
    if open_browser:
        threading.Thread(target=_open_when_listening, args=(editor,), name="twofold open browser",
                         daemon=True).start()
    editor.run()
    print("twofold edit: stopped; every edit is saved", flush=True)
