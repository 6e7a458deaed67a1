"""The editor's security rules, one test (or more) each: token, Host, Origin, cross-site, folder, body size."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest
from starlette.testclient import TestClient, WebSocketDenialResponse
from starlette.websockets import WebSocketDisconnect

from twofold.editor import app as editor_app
from twofold.editor.app import TOKEN_HEADER, cookie_name, create_app
from twofold.io.jsonfile import save
from twofold.model.core import Model

TOKEN = "security-token-0123456789abcdef"
PORT = 5000
BASE = f"http://127.0.0.1:{PORT}"
WS = f"ws://127.0.0.1:{PORT}/ws"
AUTH = {TOKEN_HEADER: TOKEN}
LIMIT = 20_000


@pytest.fixture
def model_file(tmp_path: Path, head_model: Model) -> Path:
    folder = tmp_path / "project"
    folder.mkdir()
    path = folder / "head.json"
    save(head_model, path)
    return path


def app_for(path: Path, port: int | None = PORT):  # noqa: ANN201
    return create_app(path, TOKEN, max_body_bytes=LIMIT, autosave_delay_s=0.1, port=port)


@pytest.fixture
def anonymous(model_file: Path) -> Iterator[TestClient]:
    """A client that sends no token of its own."""
    with TestClient(app_for(model_file), base_url=BASE) as c:
        yield c


@pytest.fixture
def client(model_file: Path) -> Iterator[TestClient]:
    with TestClient(app_for(model_file), base_url=BASE, headers=AUTH) as c:
        yield c


def ws_refusal(c: TestClient, url: str = WS, **headers: str) -> int:
    """The status with which the WebSocket handshake is refused (0 if it is accepted)."""
    try:
        with c.websocket_connect(url, headers=headers) as ws:
            ws.receive_json()
            return 0
    except WebSocketDenialResponse as e:
        return e.status_code
    except WebSocketDisconnect as e:
        return e.code


# --- the token ------------------------------------------------------------------------------------------

def test_every_request_needs_the_token(anonymous: TestClient) -> None:
    for path in ("/api/model", "/", "/static/index.html", "/api/files"):
        r = anonymous.get(path)
        assert r.status_code == 401, path
        assert "token" in r.text
    r = anonymous.post("/api/pose", json={"yaw": 0, "pitch": 0})
    assert r.status_code == 401 and r.json()["problems"] == []
    assert ws_refusal(anonymous) == 401


def test_a_wrong_token_is_refused_wherever_it_comes(anonymous: TestClient) -> None:
    wrong = TOKEN[:-1] + "X"
    assert anonymous.get("/api/model", headers={TOKEN_HEADER: wrong}).status_code == 401
    assert anonymous.get(f"/?token={wrong}").status_code == 401
    anonymous.cookies.set(cookie_name(PORT), wrong)
    assert anonymous.get("/api/model").status_code == 401
    assert ws_refusal(anonymous, **{TOKEN_HEADER: wrong}) == 401
    assert anonymous.get("/api/model", headers={TOKEN_HEADER: TOKEN}).status_code == 200


def test_the_token_is_compared_in_constant_time(anonymous: TestClient, monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[tuple[bytes, bytes]] = []
    real = editor_app.hmac.compare_digest

    def spy(a: bytes, b: bytes) -> bool:
        calls.append((a, b))
        return real(a, b)

    monkeypatch.setattr(editor_app.hmac, "compare_digest", spy)
    anonymous.get("/api/model", headers={TOKEN_HEADER: "guess"})
    assert calls == [(b"guess", TOKEN.encode())]


def test_the_first_page_load_trades_the_query_token_for_a_strict_http_only_cookie(model_file: Path) -> None:
    app = app_for(model_file)
    with TestClient(app, base_url=BASE) as c:
        r = c.get(f"/?token={TOKEN}")
        assert r.status_code == 200
        cookie = r.headers["set-cookie"]
        assert cookie.startswith(f"{cookie_name(PORT)}={TOKEN};")
        assert {"HttpOnly", "SameSite=Strict", "Path=/"} <= {part.strip() for part in cookie.split(";")}
        # the page's later requests carry only the cookie: module imports, static files, the API, the socket
        assert c.get("/static/index.html").status_code == 200
        assert c.get("/api/model").status_code == 200
        assert c.post("/api/pose", json={"yaw": 10, "pitch": 0},
                      headers={"Origin": BASE, "Sec-Fetch-Site": "same-origin"}).status_code == 200
        assert ws_refusal(c, Origin=BASE) == 0
    # another editor on another port has its own cookie: this one does not open it
    with TestClient(app_for(model_file, port=PORT + 1), base_url=f"http://127.0.0.1:{PORT + 1}") as other:
        other.cookies.set(cookie_name(PORT), TOKEN)
        assert other.get("/api/model").status_code == 401


def test_a_request_on_the_cookie_alone_from_another_site_is_refused(anonymous: TestClient) -> None:
    anonymous.cookies.set(cookie_name(PORT), TOKEN)
    # another port on localhost is "same-site" to the browser, but not this editor
    for site in ("cross-site", "same-site"):
        r = anonymous.get("/api/model", headers={"Sec-Fetch-Site": site})
        assert r.status_code == 403 and "cross-site" in r.json()["error"]
        assert ws_refusal(anonymous, **{"Sec-Fetch-Site": site}) == 403
    assert anonymous.get("/api/model", headers={"Sec-Fetch-Site": "same-origin"}).status_code == 200
    assert anonymous.get("/", headers={"Sec-Fetch-Site": "none"}).status_code == 200  # the URL typed or opened
    # a header token is not ambient: no other site can send it
    assert anonymous.get("/api/model", headers={"Sec-Fetch-Site": "cross-site", **AUTH}).status_code == 200


# --- the Host header ------------------------------------------------------------------------------------

@pytest.mark.parametrize("host", ["evil.example", f"evil.example:{PORT}", f"127.0.0.1.evil.example:{PORT}",
                                  f"localhost.:{PORT}", f"10.0.0.1:{PORT}", f"127.0.0.1:{PORT + 1}", "",
                                  f"127.0.0.1:{PORT}/x"])
def test_a_host_other_than_localhost_is_refused(client: TestClient, host: str) -> None:
    # a page on a name that resolves to 127.0.0.1 (DNS rebinding) sends its own name as the Host
    r = client.get("/api/model", headers={"host": host})
    assert r.status_code in (400, 403)
    assert "Host" in r.json()["error"]


@pytest.mark.parametrize("host", [f"127.0.0.1:{PORT}", f"localhost:{PORT}", f"LOCALHOST:{PORT}", f"[::1]:{PORT}"])
def test_loopback_hosts_with_the_servers_port_are_served(client: TestClient, host: str) -> None:
    assert client.get("/api/model", headers={"host": host}).status_code == 200


def test_the_websocket_checks_the_host_too(client: TestClient) -> None:
    assert ws_refusal(client, f"ws://evil.example:{PORT}/ws", **AUTH) == 403
    assert ws_refusal(client, WS, **AUTH) == 0


# --- the Origin -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("origin", ["http://evil.example", "null", f"http://localhost:{PORT}",
                                    f"https://127.0.0.1:{PORT}", f"http://127.0.0.1:{PORT + 1}"])
def test_a_cross_origin_request_is_refused(client: TestClient, origin: str) -> None:
    r = client.post("/api/ops", json={"base_revision": 0, "ops": [{"op": "add", "path": "/metadata/x", "value": 1}]},
                    headers={"Origin": origin})
    assert r.status_code == 403 and "cross-origin" in r.json()["error"]
    assert client.get("/api/model").json()["revision"] == 0
    assert ws_refusal(client, Origin=origin, **AUTH) == 403


def test_the_servers_own_origin_is_served(client: TestClient) -> None:
    r = client.post("/api/pose", json={"yaw": 0, "pitch": 0}, headers={"Origin": BASE})
    assert r.status_code == 200
    assert ws_refusal(client, Origin=BASE, **AUTH) == 0


# --- files inside the folder only -----------------------------------------------------------------------

@pytest.mark.parametrize("path", ["../outside.svg", "sub/../../outside.svg", "..\\outside.svg", "/tmp/outside.svg",
                                  "C:\\outside.svg", "C:outside.svg", "\\\\server\\share\\outside.svg",
                                  "nul\x00.svg"])
def test_export_outside_the_folder_is_refused(client: TestClient, model_file: Path, path: str) -> None:
    r = client.post("/api/export", json={"kind": "svg", "path": path})
    assert r.status_code == 403, r.text
    assert r.json()["problems"][0][0] == "/path"
    assert not (model_file.parent.parent / "outside.svg").exists()


def test_a_symlink_leading_outside_is_refused_for_reading_and_writing(client: TestClient, model_file: Path) -> None:
    folder = model_file.parent
    outside = folder.parent / "elsewhere"
    outside.mkdir()
    (outside / "secret.xml").write_text("<secret/>")
    try:
        os.symlink(outside, folder / "link")
        os.symlink(outside / "secret.xml", folder / "secret.xml")
    except OSError:
        pytest.skip("this file system cannot make symlinks")
    r = client.post("/api/export", json={"kind": "svg", "path": "link/x.svg"})
    assert r.status_code == 403 and "symlink" in r.json()["error"]
    assert not (outside / "x.svg").exists()
    for path in ("secret.xml", "link/secret.xml"):
        r = client.post("/api/import", json={"kind": "rivers", "path": path, "base_revision": 0})
        assert r.status_code == 403, path
    r = client.post("/api/import", json={"kind": "svg", "base_revision": 0,
                                         "views": [{"path": "../elsewhere/secret.xml", "yaw": 0, "pitch": 0}]})
    assert r.status_code == 403 and r.json()["problems"][0][0] == "/views/0/path"
    assert "secret.xml" not in {f["path"] for f in client.get("/api/files").json()["files"]}


def test_a_symlink_that_stays_inside_is_followed(client: TestClient, model_file: Path) -> None:
    (model_file.parent / "renders").mkdir()
    try:
        os.symlink(model_file.parent / "renders", model_file.parent / "out")
    except OSError:
        pytest.skip("this file system cannot make symlinks")
    assert client.post("/api/export", json={"kind": "svg", "path": "out/x.svg"}).status_code == 200
    assert (model_file.parent / "renders" / "x.svg").exists()


def test_the_model_file_itself_is_not_an_export_target(tmp_path: Path, head_model: Model) -> None:
    path = tmp_path / "model.svg"  # an odd name, but nothing must write over the model
    save(head_model, path)
    with TestClient(app_for(path), base_url=BASE, headers=AUTH) as c:
        r = c.post("/api/export", json={"kind": "svg", "path": "model.svg", "overwrite": True})
        assert r.status_code == 403
    assert path.read_text("utf-8").lstrip().startswith("{")


# --- body size ------------------------------------------------------------------------------------------

def test_a_body_over_the_limit_is_refused_with_413(client: TestClient) -> None:
    big = b'{"yaw": 0, "pitch": 0, "pad": "' + b"x" * LIMIT + b'"}'
    r = client.post("/api/pose", content=big, headers={"content-type": "application/json"})
    assert r.status_code == 413 and str(LIMIT) in r.json()["error"]

    def chunks() -> Iterator[bytes]:  # no Content-Length: the limit is counted as the body comes
        yield b'{"pad": "'
        for _ in range(LIMIT // 1000 + 2):
            yield b"x" * 1000
        yield b'"}'

    r = client.post("/api/pose", content=chunks(), headers={"content-type": "application/json"})
    assert r.status_code == 413
    assert client.post("/api/pose", json={"yaw": 0, "pitch": 0, "pad": "x" * (LIMIT // 2)}).status_code == 200


def test_a_websocket_message_over_the_limit_closes_the_socket(client: TestClient) -> None:
    with client.websocket_connect(WS, headers=AUTH) as ws:
        ws.receive_json()
        ws.send_text("x" * (LIMIT + 1))
        with pytest.raises(WebSocketDisconnect) as closed:
            ws.receive_json()
    assert closed.value.code == 1009


# --- headers --------------------------------------------------------------------------------------------

def test_responses_carry_headers_that_keep_the_page_to_itself(client: TestClient) -> None:
    for r in (client.get("/api/model"), client.get("/"), client.get("/static/index.html")):
        assert r.headers["x-content-type-options"] == "nosniff"
        assert r.headers["referrer-policy"] == "no-referrer"  # the first URL holds the token
        assert r.headers["x-frame-options"] == "DENY"
        assert "frame-ancestors 'none'" in r.headers["content-security-policy"]
        assert r.headers["cache-control"] == "no-store"
