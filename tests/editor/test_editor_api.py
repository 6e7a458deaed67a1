"""The editor's HTTP and WebSocket API, endpoint by endpoint, through Starlette's TestClient."""

from __future__ import annotations

import json
import os
import shutil
import statistics
import threading
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from starlette.testclient import TestClient

from twofold.editor.app import TOKEN_HEADER, create_app
from twofold.editor.session import backup_path
from twofold.io.jsonfile import document_from_model, load, save
from twofold.model.core import Model

TOKEN = "test-token-0123456789abcdef"
BASE = "http://127.0.0.1:5000"
WS = "ws://127.0.0.1:5000/ws"
AUTH = {TOKEN_HEADER: TOKEN}
FIXTURES = Path(__file__).resolve().parents[1] / "io" / "fixtures"
ALIEN = Path(os.environ.get("TWOFOLD_SHARED", Path(__file__).resolve().parents[3] / "shared")) / "rivers" / "alien.xml"


@pytest.fixture
def model_file(tmp_path: Path, head_model: Model) -> Path:
    """The head model (strokes ear_left, head, ear_right, nose; keys front, side, top) as ``head.json``."""
    path = tmp_path / "head.json"
    save(head_model, path)
    return path


def open_client(path: Path, **kwargs: object) -> TestClient:
    app = create_app(path, TOKEN, autosave_delay_s=0.1, **kwargs)  # type: ignore[arg-type]
    return TestClient(app, base_url=BASE, headers=AUTH)


@pytest.fixture
def client(model_file: Path) -> Iterator[TestClient]:
    with open_client(model_file) as c:
        yield c


def ops(c: TestClient, base: int, *operations: dict, **fields: object):  # noqa: ANN201
    return c.post("/api/ops", json={"base_revision": base, "ops": list(operations), **fields})


def document(c: TestClient) -> dict:
    return c.get("/api/model").json()["document"]


# --- the document ---------------------------------------------------------------------------------------

def test_get_model_gives_the_document_its_revision_and_no_problems(client: TestClient, head_model: Model) -> None:
    r = client.get("/api/model")
    assert r.status_code == 200
    body = r.json()
    assert body["revision"] == 0 and body["state"] == "ok" and body["problems"] == []
    assert body["file"] == "head.json" and body["saved_revision"] == 0 and body["dirty"] is False
    assert [s["id"] for s in body["document"]["strokes"]] == [s.id for s in head_model.strokes]
    assert body["undo"] == [] and body["redo"] == [] and body["save_error"] is None
    assert r.headers["content-type"].startswith("application/json")


def test_put_model_replaces_the_document_and_it_is_saved(client: TestClient, model_file: Path) -> None:
    doc = document(client)
    doc["metadata"]["description"] = "put"
    r = client.put("/api/model", json={"base_revision": 0, "document": doc, "label": "describe"})
    assert r.status_code == 200
    assert r.json() == {"revision": 1, "label": "describe", "can_undo": True, "can_redo": False, "committed": True}
    assert client.post("/api/save", json={}).json() == {"saved_revision": 1, "revision": 1}
    assert load(model_file).metadata.description == "put"


def test_a_put_document_shares_its_unchanged_parts_with_the_last_one(client: TestClient) -> None:
    # the undo history keeps whole documents: what a put did not change must not be copied
    session = client.app.state.session  # type: ignore[attr-defined]
    before = session.current()[1]
    doc = document(client)
    doc["strokes"].insert(0, {**doc["strokes"][3], "id": "nose0"})
    doc["strokes"][2]["name"] = "Big head"
    assert client.put("/api/model", json={"base_revision": 0, "document": doc}).status_code == 200
    after = session.current()[1]
    assert after["strokes"][1] is before["strokes"][0] and after["strokes"][4] is before["strokes"][3]
    assert after["strokes"][2] is not before["strokes"][1]
    assert after["strokes"][2]["keys"] is before["strokes"][1]["keys"] and after["canvas"] is before["canvas"]


def test_put_model_with_problems_is_refused_at_their_pointers_and_nothing_is_saved(client: TestClient,
                                                                                   model_file: Path) -> None:
    before = model_file.read_bytes()
    doc = document(client)
    doc["strokes"][1]["closed"] = "yes"
    doc["strokes"][2]["keys"][1]["points"] = doc["strokes"][2]["keys"][1]["points"][:5]
    r = client.put("/api/model", json={"base_revision": 0, "document": doc})
    assert r.status_code == 422
    pointers = [p for p, _ in r.json()["problems"]]
    assert "/strokes/1/closed" in pointers
    assert client.get("/api/model").json()["revision"] == 0
    time.sleep(0.3)
    assert model_file.read_bytes() == before
    r = client.put("/api/model", json={"base_revision": 0, "document": [1, 2]})
    assert r.status_code == 422 and r.json()["problems"] == [["", "expected an object"]]
    r = client.put("/api/model", json={"base_revision": 0})
    assert r.status_code == 400 and r.json()["problems"][0][0] == "/document"


def test_semantic_problems_come_back_at_their_pointers(client: TestClient) -> None:
    doc = document(client)
    doc["strokes"][3]["id"] = "head"
    r = client.put("/api/model", json={"base_revision": 0, "document": doc})
    assert r.status_code == 422
    assert r.json()["problems"] == [["/strokes/3/id", "stroke id 'head' is already used by /strokes/1"]]


def test_json_patch_operations_edit_the_document(client: TestClient) -> None:
    doc = document(client)
    nose = doc["strokes"][3]
    r = ops(client, 0, {"op": "add", "path": "/strokes/-", "value": {**nose, "id": "nose2"}},
            {"op": "replace", "path": "/strokes/4/style/fill", "value": "#ff0000"},
            {"op": "add", "path": "/strokes/0/name", "value": "Left ear"},
            {"op": "test", "path": "/strokes/1/name", "value": "Head"},
            label="add a second nose")
    assert r.status_code == 200 and r.json()["revision"] == 1 and r.json()["label"] == "add a second nose"
    doc = document(client)
    assert [s["id"] for s in doc["strokes"]] == ["ear_left", "head", "ear_right", "nose", "nose2"]
    assert doc["strokes"][4]["style"]["fill"] == "#ff0000" and doc["strokes"][0]["name"] == "Left ear"
    r = ops(client, 1, {"op": "move", "from": "/strokes/4", "path": "/strokes/0"},
            {"op": "copy", "from": "/strokes/1/style", "path": "/strokes/2/style"},
            {"op": "remove", "path": "/strokes/1/name"})
    assert r.status_code == 200
    doc = document(client)
    assert [s["id"] for s in doc["strokes"]] == ["nose2", "ear_left", "head", "ear_right", "nose"]
    assert doc["strokes"][2]["style"] == doc["strokes"][1]["style"] and "name" not in doc["strokes"][1]


def test_a_batch_is_applied_whole_or_not_at_all(client: TestClient) -> None:
    r = ops(client, 0, {"op": "add", "path": "/strokes/0/name", "value": "ok"},
            {"op": "replace", "path": "/strokes/9/name", "value": "no such stroke"})
    assert r.status_code == 422
    body = r.json()
    assert body["op"] == 1 and body["problems"] == [["/strokes/9", "no element 9 (the array has 4)"]]
    assert "name" not in document(client)["strokes"][0]
    r = ops(client, 0, {"op": "test", "path": "/strokes/1/name", "value": "Not the head"})
    assert r.status_code == 422 and r.json()["problems"] == [["/strokes/1/name", "test failed"]]
    # the operations apply, but the document they make is not valid
    r = ops(client, 0, {"op": "remove", "path": "/format"})
    assert r.status_code == 422 and r.json()["problems"][0][0] == "/format"
    assert client.get("/api/model").json()["revision"] == 0


def test_malformed_operations_are_bad_requests(client: TestClient) -> None:
    for bad, where in (({"op": "frobnicate", "path": ""}, "/ops/0/op"), ({"op": "add", "path": "strokes"}, "/ops/0/path"),
                       ({"op": "add", "path": "/strokes/-"}, "/ops/0/value"), ("add", "/ops/0")):
        r = ops(client, 0, bad)  # type: ignore[arg-type]
        assert r.status_code == 400, bad
        assert r.json()["problems"][0][0] == where
    r = client.post("/api/ops", json={"base_revision": 0, "ops": {"op": "add"}})
    assert r.status_code == 400


def test_dry_run_checks_without_changing(client: TestClient) -> None:
    r = ops(client, 0, {"op": "add", "path": "/strokes/0/boolean", "value": "head - nose"}, dry_run=True)
    assert r.status_code == 200 and r.json()["committed"] is False and r.json()["revision"] == 0
    r = ops(client, 0, {"op": "add", "path": "/strokes/0/boolean", "value": "head - (nose"}, dry_run=True)
    assert r.status_code == 422 and r.json()["problems"][0][0] == "/strokes/0/boolean"
    assert "boolean" not in document(client)["strokes"][0]


def test_deform_moves_a_point_in_a_view_and_keys_the_stroke_there(client: TestClient) -> None:
    view = {"yaw": 45, "pitch": 0}
    before = client.post("/api/control_points", json={"stroke": "nose", **view}).json()
    assert before["key_index"] is None and before["key_view"] == [45.0, 0.0]
    r = ops(client, 0, {"op": "deform", **view, "points": {"nose": [0, 1]}, "translate": [5, -2]}, label="move")
    assert r.status_code == 200
    keys = document(client)["strokes"][3]["keys"]
    assert len(keys) == 4 and (keys[3]["yaw"], keys[3]["pitch"]) == (45, 0)
    after = client.post("/api/control_points", json={"stroke": "nose", **view}).json()
    assert after["key_index"] == 3
    moved = np.array(after["points"]) - np.array(before["points"])
    assert np.allclose(moved[:2], [[5, -2], [5, -2]]) and np.allclose(moved[2:], 0)
    r = ops(client, 1, {"op": "deform", **view, "points": {"no_such": [0]}})
    assert r.status_code == 422


def test_undo_and_redo_step_through_the_changes(client: TestClient) -> None:
    assert client.post("/api/undo", json={"base_revision": 0}).status_code == 409  # nothing to undo
    ops(client, 0, {"op": "add", "path": "/strokes/0/name", "value": "one"}, label="first")
    ops(client, 1, {"op": "add", "path": "/strokes/0/name", "value": "two"}, label="second")
    assert client.get("/api/model").json()["undo"] == ["second", "first"]
    r = client.post("/api/undo", json={"base_revision": 2})
    assert r.json() == {"revision": 3, "label": "second", "can_undo": True, "can_redo": True, "committed": True}
    assert document(client)["strokes"][0]["name"] == "one"
    client.post("/api/undo", json={"base_revision": 3})
    assert "name" not in document(client)["strokes"][0]
    client.post("/api/redo", json={"base_revision": 4})
    assert document(client)["strokes"][0]["name"] == "one"
    assert client.get("/api/model").json()["redo"] == ["second"]
    ops(client, 5, {"op": "add", "path": "/strokes/0/name", "value": "three"})  # a new edit drops the redo
    assert client.post("/api/redo", json={"base_revision": 6}).status_code == 409


def test_a_stale_revision_gets_409_with_the_current_one_and_never_overwrites(client: TestClient) -> None:
    # two tabs both at revision 0; tab A edits first
    assert ops(client, 0, {"op": "add", "path": "/strokes/0/name", "value": "tab A"}).status_code == 200
    doc_b = document(client)
    doc_b["strokes"][0]["name"] = "tab B"
    for r in (ops(client, 0, {"op": "add", "path": "/strokes/0/name", "value": "tab B"}),
              client.put("/api/model", json={"base_revision": 0, "document": doc_b}),
              client.post("/api/undo", json={"base_revision": 0}),
              client.post("/api/reload", json={"base_revision": 0})):
        assert r.status_code == 409
        assert r.json()["revision"] == 1 and "revision" in r.json()["error"]
    assert document(client)["strokes"][0]["name"] == "tab A"
    r = client.post("/api/ops", json={"ops": []})
    assert r.status_code == 400 and r.json()["problems"] == [["/base_revision", "expected a whole number"]]


def test_the_websocket_tells_every_tab_of_a_new_revision(client: TestClient) -> None:
    with client.websocket_connect(WS, headers=AUTH) as tab_a, client.websocket_connect(WS, headers=AUTH) as tab_b:
        assert tab_a.receive_json() == {"type": "revision", "revision": 0, "label": None}
        assert tab_b.receive_json()["revision"] == 0
        ops(client, 0, {"op": "add", "path": "/strokes/0/name", "value": "x"}, label="rename")
        assert tab_b.receive_json() == {"type": "revision", "revision": 1, "label": "rename"}
        assert tab_a.receive_json() == {"type": "revision", "revision": 1, "label": "rename"}
        assert tab_b.receive_json() == {"type": "saved", "revision": 1}  # autosave, 0.1 s later
        assert tab_a.receive_json() == {"type": "saved", "revision": 1}
        client.post("/api/undo", json={"base_revision": 1})
        assert tab_a.receive_json() == {"type": "revision", "revision": 2, "label": "undo rename"}


def test_a_pose_over_the_websocket_is_answered_as_the_http_pose(client: TestClient) -> None:
    with client.websocket_connect(WS, headers=AUTH) as tab:
        assert tab.receive_json()["type"] == "revision"
        tab.send_json({"type": "pose", "id": 7, "yaw": 30, "pitch": -10})
        answer = tab.receive_json()
        assert (answer["type"], answer["id"], answer["status"]) == ("pose", 7, 200)
        assert answer["body"] == client.post("/api/pose", json={"yaw": 30, "pitch": -10}).json()
        # a bad request gets the HTTP answer's error, at its pointer, and the socket stays open
        tab.send_json({"type": "pose", "id": 8, "yaw": "east", "pitch": 0})
        bad = tab.receive_json()
        assert (bad["id"], bad["status"]) == (8, 400) and bad["body"]["problems"][0][0] == "/yaw"
        tab.send_text("not json")  # ignored, as any message the server does not know
        tab.send_json({"type": "pose", "id": 9, "yaw": 0, "pitch": 0})
        assert tab.receive_json()["id"] == 9


# --- views ----------------------------------------------------------------------------------------------

def test_pose_gives_the_svg_and_the_paint_order(client: TestClient) -> None:
    r = client.post("/api/pose", json={"yaw": 30, "pitch": -10, "tab": "t1"})
    assert r.status_code == 200
    body = r.json()
    assert body["svg"].startswith("<?xml") and 'data-stroke="nose"' in body["svg"]
    assert sorted(body["order"]) == ["ear_left", "ear_right", "head", "nose"]
    assert body["order"][-1] == "nose"  # in front of the head at this view
    assert (body["revision"], body["yaw"], body["pitch"], body["width"]) == (0, 30, -10, 512)
    small = client.post("/api/pose", json={"yaw": 30, "pitch": -10, "size": 128, "points": True}).json()
    assert 'width="128"' in small["svg"]
    assert [d["stroke"] for d in small["drawables"]] == small["order"]
    assert len(small["drawables"][0]["points"]) % 3 == 0
    r = client.post("/api/pose", json={"yaw": 0, "pitch": 100})
    assert r.status_code == 422 and "pitch" in r.json()["error"]
    r = client.post("/api/pose", json={"pitch": 0})
    assert r.status_code == 400 and r.json()["problems"] == [["/yaw", "missing required field"]]
    r = client.post("/api/pose", json={"yaw": True, "pitch": 0})
    assert r.status_code == 400


def test_control_points_give_the_interpolated_shape_and_reproduce_drawn_keys(client: TestClient,
                                                                            head_model: Model) -> None:
    r = client.post("/api/control_points", json={"stroke": "head", "yaw": 90, "pitch": 0})
    body = r.json()
    assert r.status_code == 200 and body["key_index"] == 1 and body["curve"] == "spline" and body["closed"]
    assert np.allclose(body["points"], head_model.strokes[1].keys[1].points, atol=1e-6)
    assert np.allclose(body["key_points"], body["points"]) and body["canvas_offset"] == [256, 256]
    r = client.post("/api/control_points", json={"stroke": "nobody", "yaw": 0, "pitch": 0})
    assert r.status_code == 404 and r.json()["problems"] == [["/stroke", "no stroke has the id 'nobody'"]]


def test_keys_lists_drawn_and_derived_key_views(client: TestClient) -> None:
    keys = client.post("/api/keys", json={"stroke": "head"}).json()["keys"]
    drawn = [(k["yaw"], k["pitch"]) for k in keys if k["source"] == "drawn"]
    assert drawn == [(0, 0), (90, 0), (0, -90)]
    assert {k["source"] for k in keys} > {"drawn"}  # reverse and pole copies too


# --- files ----------------------------------------------------------------------------------------------

def test_export_writes_svg_png_and_a_turntable_inside_the_folder(client: TestClient, tmp_path: Path) -> None:
    r = client.post("/api/export", json={"kind": "svg", "path": "front.svg", "yaw": 0, "pitch": 0})
    assert r.status_code == 200 and r.json()["path"] == "front.svg"
    assert (tmp_path / "front.svg").read_text("utf-8").startswith("<?xml")
    (tmp_path / "out").mkdir()
    r = client.post("/api/export", json={"kind": "png", "path": "out/side.png", "yaw": 90, "size": 64})
    assert r.status_code == 200 and (tmp_path / "out" / "side.png").read_bytes()[:4] == b"\x89PNG"
    r = client.post("/api/export", json={"kind": "gif", "path": "spin.gif", "frames": 3, "size": 32})
    assert r.status_code == 200 and r.json()["frames"] == 3 and (tmp_path / "spin.gif").stat().st_size > 0
    # an existing file is replaced only when asked
    r = client.post("/api/export", json={"kind": "svg", "path": "front.svg"})
    assert r.status_code == 409 and r.json()["exists"] is True
    assert client.post("/api/export", json={"kind": "svg", "path": "front.svg", "overwrite": True}).status_code == 200
    assert client.post("/api/export", json={"kind": "svg", "path": "front.png"}).status_code == 400
    assert client.post("/api/export", json={"kind": "pdf", "path": "x.pdf"}).status_code == 400
    assert client.post("/api/export", json={"kind": "svg", "path": "no/such/x.svg"}).status_code == 404
    r = client.post("/api/export", json={"kind": "gif", "path": "fast.gif", "frames": 2, "size": 16, "fps": 100})
    assert r.status_code == 422 and r.json()["error"].startswith("fast.gif: fps 100")  # named inside the folder
    assert not [p for p in tmp_path.rglob(".*") if p.is_file()]  # no temporary files left


def test_import_replaces_the_document_and_undo_brings_it_back(client: TestClient, tmp_path: Path) -> None:
    shutil.copy(FIXTURES / "rivers" / "two-billboards.xml", tmp_path / "designer.xml")
    r = client.post("/api/import", json={"kind": "rivers", "path": "designer.xml", "base_revision": 0})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["revision"] == 1 and body["label"] == "import designer.xml" and body["strokes"] >= 1
    ids = [s["id"] for s in document(client)["strokes"]]
    assert "head" not in ids
    for name in ("basic_front.svg", "basic_side.svg", "not_xml.svg"):
        shutil.copy(FIXTURES / "svg" / name, tmp_path / name)
    r = client.post("/api/import", json={"kind": "svg", "base_revision": 1, "name": "basic",
                                         "views": [{"path": "basic_front.svg", "yaw": 0, "pitch": 0},
                                                   {"path": "basic_side.svg", "yaw": 90, "pitch": 0}]})
    assert r.status_code == 200, r.text
    assert document(client)["metadata"]["name"] == "basic"
    assert not any(str(tmp_path) in w for w in r.json()["warnings"])  # file names relative to the folder
    client.post("/api/undo", json={"base_revision": 2})
    client.post("/api/undo", json={"base_revision": 3})
    assert "head" in [s["id"] for s in document(client)["strokes"]]
    r = client.post("/api/import", json={"kind": "rivers", "path": "missing.xml", "base_revision": 4})
    assert r.status_code == 404
    r = client.post("/api/import", json={"kind": "svg", "base_revision": 4,
                                         "views": [{"path": "not_xml.svg", "yaw": 0, "pitch": 0}]})
    assert r.status_code == 422 and str(tmp_path) not in r.json()["error"]
    assert client.post("/api/import", json={"kind": "obj", "path": "x", "base_revision": 4}).status_code == 400


def test_files_lists_the_folder(client: TestClient, tmp_path: Path) -> None:
    (tmp_path / "art").mkdir()
    (tmp_path / "art" / "front.svg").write_text("<svg/>")
    (tmp_path / ".hidden.svg").write_text("<svg/>")
    listed = client.get("/api/files").json()
    assert {f["path"] for f in listed["files"]} == {"head.json", "art/front.svg"} and not listed["truncated"]
    assert [f["path"] for f in client.get("/api/files?ext=svg").json()["files"]] == ["art/front.svg"]


# --- a new file, a broken file --------------------------------------------------------------------------

def test_a_new_model_file_is_created_by_the_first_edit(tmp_path: Path, head_model: Model) -> None:
    path = tmp_path / "new.json"
    with open_client(path) as c:
        body = c.get("/api/model").json()
        assert body["state"] == "new" and body["document"]["strokes"] == [] and body["saved_revision"] is None
        assert c.post("/api/pose", json={"yaw": 0, "pitch": 0}).json()["order"] == []
        time.sleep(0.3)
        assert not path.exists()
        stroke = json.loads(json.dumps(document_from_model(head_model)))["strokes"][1]
        assert ops(c, 0, {"op": "add", "path": "/strokes/-", "value": stroke}).status_code == 200
        c.post("/api/save", json={})
    assert [s.id for s in load(path).strokes] == ["head"]


def test_a_file_that_fails_to_load_is_shown_with_its_problems_and_not_replaced(tmp_path: Path,
                                                                               head_model: Model) -> None:
    path = tmp_path / "broken.json"
    doc = json.loads(json.dumps(document_from_model(head_model)))
    doc["strokes"][2]["curve"] = "wiggly"
    broken = json.dumps(doc).encode("utf-8")
    path.write_bytes(broken)
    with open_client(path) as c:
        r = c.get("/api/model")
        assert r.status_code == 422
        body = r.json()
        assert body["state"] == "invalid" and "failed to load" in body["error"]
        assert [p for p, _ in body["problems"]] == ["/strokes/2/curve"]
        assert body["document"]["strokes"][2]["curve"] == "wiggly" and body["text"] == broken.decode()
        for refused in (ops(c, 0, {"op": "replace", "path": "/strokes/2/curve", "value": "spline"}),
                        c.post("/api/pose", json={"yaw": 0, "pitch": 0}),
                        c.post("/api/save", json={}),
                        c.post("/api/export", json={"kind": "svg", "path": "x.svg"})):
            assert refused.status_code == 409 and refused.json()["problems"][0][0] == "/strokes/2/curve"
        time.sleep(0.3)
        assert path.read_bytes() == broken
        doc["strokes"][2]["curve"] = "spline"
        assert c.put("/api/model", json={"base_revision": 0, "document": doc}).status_code == 200
        assert c.get("/api/model").json()["state"] == "ok"
        c.post("/api/save", json={})
    assert load(path).strokes[2].curve == "spline"
    assert backup_path(path).read_bytes() == broken


def test_a_file_that_is_not_json_is_shown_with_the_line_and_column(tmp_path: Path) -> None:
    path = tmp_path / "garbage.json"
    path.write_text('{"format": "twofold",\n  oops}', "utf-8")
    with open_client(path) as c:
        body = c.get("/api/model").json()
        assert body["document"] is None and "line 2, column 3" in body["problems"][0][1]
        assert body["text"].endswith("oops}")


# --- errors ---------------------------------------------------------------------------------------------

def test_errors_are_json_with_a_status_and_never_a_traceback(client: TestClient,
                                                            monkeypatch: pytest.MonkeyPatch) -> None:
    r = client.post("/api/pose", content=b'{"yaw": 0, "pitch": ', headers={"content-type": "application/json"})
    assert r.status_code == 400 and "line 1, column" in r.json()["error"]
    r = client.post("/api/pose", content=b'{"yaw": NaN, "pitch": 0}', headers={"content-type": "application/json"})
    assert r.status_code == 400 and r.json()["problems"][0][0] == "/yaw"
    r = client.post("/api/pose", content=b'{"yaw": 0, "pitch": 0}', headers={"content-type": "text/plain"})
    assert r.status_code == 415
    r = client.post("/api/pose", json=[0, 0])
    assert r.status_code == 400
    r = client.get("/api/nothing")
    assert r.status_code == 404 and r.json()["error"].endswith("Not Found")
    r = client.delete("/api/model")
    assert r.status_code == 405 and "error" in r.json()

    def broken(*args: object, **kwargs: object) -> str:
        raise RuntimeError("a bug deep inside")

    import twofold.render.svg

    monkeypatch.setattr(twofold.render.svg, "frame_to_svg", broken)
    r = client.post("/api/pose", json={"yaw": 0, "pitch": 0})
    assert r.status_code == 500
    assert "Traceback" not in r.text and "a bug deep inside" not in r.text
    assert r.json()["problems"] == []


def test_the_page_loads_its_modules_and_allows_no_inline_script(client: TestClient) -> None:
    r = client.get("/")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    assert '<script type="module" src="/static/app.js">' in r.text
    csp = r.headers["content-security-policy"]
    # no inline script at all: script-src is 'self' alone
    assert csp.split("script-src")[1].split(";")[0].strip() == "'self'"


# --- the real server ------------------------------------------------------------------------------------

def test_run_editor_serves_on_a_free_port_and_prints_the_url(model_file: Path, monkeypatch: pytest.MonkeyPatch,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    # the "browser" fetches the page as a browser would, with the cookie from the first load, then
    # stops the server: run_editor returns, and the session has been closed
    import webbrowser

    from twofold.editor import server as editor_server

    made: list[editor_server.EditorServer] = []
    real_prepare = editor_server.prepare_editor

    def prepare(*args: object, **kwargs: object) -> editor_server.EditorServer:
        made.append(real_prepare(*args, **kwargs))  # type: ignore[arg-type]
        return made[-1]

    seen: dict[str, object] = {}

    def browser(url: str) -> bool:
        try:
            with urllib.request.urlopen(url, timeout=5) as page:
                seen["page"] = page.status
                cookie = page.headers["Set-Cookie"].split(";")[0]
            base = url.split("/?")[0]
            request = urllib.request.Request(base + "/api/model", headers={"Cookie": cookie})
            with urllib.request.urlopen(request, timeout=5) as api:
                seen["revision"] = json.loads(api.read())["revision"]
            from websockets.sync.client import connect

            with connect(base.replace("http", "ws") + "/ws", additional_headers={"Cookie": cookie, "Origin": base},
                         open_timeout=5) as ws:
                seen["ws"] = json.loads(ws.recv(timeout=5))
        finally:
            made[-1].stop()
        return True

    monkeypatch.setattr(editor_server, "prepare_editor", prepare)
    monkeypatch.setattr(webbrowser, "open", browser)
    # a server that never stops would hang the test run
    watchdog = threading.Timer(20.0, lambda: made[-1].stop() if made else None)
    watchdog.start()
    try:
        editor_server.run_editor(model_file, port=0, open_browser=True, token=TOKEN)
    finally:
        watchdog.cancel()
    url = made[-1].url
    # asyncio sets TCP_NODELAY only on sockets that say they are TCP: without it a pose waits ~40 ms
    import socket

    assert made[-1].socket.proto == socket.IPPROTO_TCP
    assert url == f"http://127.0.0.1:{made[-1].port}/?token={TOKEN}" and made[-1].port != 0
    assert url in capsys.readouterr().out
    assert seen == {"page": 200, "revision": 0, "ws": {"type": "revision", "revision": 0, "label": None}}


# --- speed ----------------------------------------------------------------------------------------------

@pytest.mark.skipif(not ALIEN.exists(), reason="the Rivers alien.xml test data is not beside the project")
def test_pose_latency_over_a_drag_across_views_of_the_alien(tmp_path: Path) -> None:
    shutil.copy(ALIEN, tmp_path / "alien.xml")
    with open_client(tmp_path / "alien.json") as c:
        r = c.post("/api/import", json={"kind": "rivers", "path": "alien.xml", "base_revision": 0})
        assert r.status_code == 200, r.text
        c.post("/api/pose", json={"yaw": 0, "pitch": 0})  # the first pose compiles the model
        times = []
        # a drag across the view grid: round once in yaw while the pitch swings up and down
        for k in range(240):
            yaw = -180.0 + 360.0 * k / 240
            pitch = 60.0 * float(np.sin(2 * np.pi * k / 80))
            start = time.perf_counter()
            r = c.post("/api/pose", json={"yaw": yaw, "pitch": pitch, "tab": "drag"})
            times.append(time.perf_counter() - start)
            assert r.status_code == 200
        assert len(r.json()["order"]) > 20
    median, p95 = statistics.median(times) * 1e3, float(np.percentile(times, 95)) * 1e3
    print(f"\n/api/pose over a drag across views of the alien ({len(times)} poses, TestClient): "
          f"median {median:.1f} ms, p95 {p95:.1f} ms (target p95 <= 30 ms)")
