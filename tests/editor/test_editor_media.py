"""The editor's routes for the view and file panels (`twofold.editor.media`), through Starlette's TestClient."""

from __future__ import annotations

import base64
import io
import shutil
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from starlette.testclient import TestClient

from twofold.editor.app import TOKEN_HEADER, create_app
from twofold.editor.media import merge_documents
from twofold.evaluate.views import rotation_of_view
from twofold.io.jsonfile import check_document, save
from twofold.model.core import Model

TOKEN = "test-token-0123456789abcdef"
BASE = "http://127.0.0.1:5000"
FIXTURES = Path(__file__).resolve().parents[1] / "io" / "fixtures"


@pytest.fixture
def model_file(tmp_path: Path, head_model: Model) -> Path:
    path = tmp_path / "head.json"
    save(head_model, path)
    return path


@pytest.fixture
def client(model_file: Path) -> Iterator[TestClient]:
    app = create_app(model_file, TOKEN, autosave_delay_s=0.1, max_body_bytes=200_000)
    with TestClient(app, base_url=BASE, headers={TOKEN_HEADER: TOKEN}) as c:
        yield c


def document(c: TestClient) -> dict:
    return c.get("/api/model").json()["document"]


# --- billboards -----------------------------------------------------------------------------------------

def test_billboards_give_each_painted_stroke_its_picture_and_anchor(client: TestClient, head_model: Model) -> None:
    pose = client.post("/api/pose", json={"yaw": 30, "pitch": -20, "points": True}).json()
    r = client.post("/api/billboards", json={"yaw": 30, "pitch": -20})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["order"] == pose["order"]
    boards = {b["stroke"]: b for b in body["billboards"]}
    assert [b["stroke"] for b in body["billboards"]] == pose["order"]
    # each picture is the canvas's (the pose's drawables, canvas pixels)
    for d in pose["drawables"]:
        assert np.allclose(boards[d["stroke"]]["points"], d["points"])
    # the nose's anchor is in front of the head, at (0, 10, 62) in object space (the fixture's)
    nose, head = boards["nose"], boards["head"]
    assert nose["anchor"] == pytest.approx([0, 10, 62], abs=2)
    assert nose["anchor_view"][2] > head["anchor_view"][2]
    # anchor_view is the anchor seen in the view, in canvas pixels, its depth the drawable's
    seen = rotation_of_view(30, -20) @ np.array(nose["anchor"])
    assert nose["anchor_view"][:2] == pytest.approx([seen[0] + body["width"] / 2, seen[1] + body["height"] / 2])
    assert nose["anchor_view"][2] == pytest.approx(nose["depth"]) == pytest.approx(seen[2])
    assert nose["style"]["stroke"] and nose["anchored"] is True
    assert client.post("/api/billboards", json={"yaw": 0, "pitch": 100}).status_code == 422
    assert client.post("/api/billboards", json={"yaw": "x"}).status_code == 400


# --- uploads --------------------------------------------------------------------------------------------

def b64(data: bytes) -> str:
    return base64.b64encode(data).decode()


def test_upload_writes_an_importable_file_inside_the_folder_only(client: TestClient, tmp_path: Path,
                                                                model_file: Path) -> None:
    data = (FIXTURES / "rivers" / "two-billboards.xml").read_bytes()
    r = client.post("/api/upload", json={"path": "designer.xml", "data": b64(data)})
    assert r.status_code == 200, r.text
    assert r.json() == {"path": "designer.xml", "bytes": len(data)}
    assert (tmp_path / "designer.xml").read_bytes() == data
    # an existing file only with overwrite
    r = client.post("/api/upload", json={"path": "designer.xml", "data": b64(b"<x/>")})
    assert r.status_code == 409 and r.json()["exists"] is True
    assert client.post("/api/upload", json={"path": "designer.xml", "data": b64(b"<x/>"),
                                            "overwrite": True}).status_code == 200
    assert (tmp_path / "designer.xml").read_bytes() == b"<x/>"
    # outside the folder, protected files, other kinds, bad data, missing folders
    for path in ("../out.xml", "/tmp/out.xml", "..\\out.xml", "C:\\out.xml"):
        r = client.post("/api/upload", json={"path": path, "data": b64(b"<x/>")})
        assert r.status_code == 403, path
    assert not (tmp_path.parent / "out.xml").exists()
    before = model_file.read_bytes()
    r = client.post("/api/upload", json={"path": "head.json", "data": b64(b"{}"), "overwrite": True})
    assert r.status_code == 403
    r = client.post("/api/upload", json={"path": "notes.txt", "data": b64(b"hi")})
    assert r.status_code == 400 and ".xml" in r.json()["error"]
    (tmp_path / "link.svg").symlink_to(model_file)
    r = client.post("/api/upload", json={"path": "head.json.bak.svg", "data": b64(b"<svg/>")})
    assert r.status_code == 200  # a new file of its own name is fine
    r = client.post("/api/upload", json={"path": "link.svg", "data": b64(b"<svg/>"), "overwrite": True})
    assert r.status_code == 403  # through the link, the model file itself
    assert model_file.read_bytes() == before
    assert client.post("/api/upload", json={"path": "x.svg", "data": "not base64!"}).status_code == 400
    assert client.post("/api/upload", json={"path": "no/such/x.svg", "data": b64(b"<svg/>")}).status_code == 404
    # the body limit applies (200 000 bytes here)
    r = client.post("/api/upload", json={"path": "big.svg", "data": b64(b"x" * 200_000)})
    assert r.status_code == 413 and not (tmp_path / "big.svg").exists()
    assert not [p for p in tmp_path.rglob(".*") if p.is_file()]  # no temporary files left


def test_upload_needs_the_token(model_file: Path) -> None:
    app = create_app(model_file, TOKEN)
    with TestClient(app, base_url=BASE) as c:
        r = c.post("/api/upload", json={"path": "x.svg", "data": b64(b"<svg/>")})
        assert r.status_code == 401
        r = c.post("/api/upload", json={"path": "x.svg", "data": b64(b"<svg/>")},
                   headers={TOKEN_HEADER: TOKEN, "Origin": "http://evil.example"})
        assert r.status_code == 403
    assert not (model_file.parent / "x.svg").exists()


# --- imports --------------------------------------------------------------------------------------------

def copy_fixtures(folder: Path) -> None:
    shutil.copy(FIXTURES / "rivers" / "two-billboards.xml", folder / "designer.xml")
    for name in ("basic_front.svg", "basic_side.svg"):
        shutil.copy(FIXTURES / "svg" / name, folder / name)


def test_import_into_adds_strokes_as_one_undoable_change(client: TestClient, tmp_path: Path) -> None:
    copy_fixtures(tmp_path)
    before = document(client)
    views = [{"path": "basic_front.svg", "yaw": 0, "pitch": 0}, {"path": "basic_side.svg", "yaw": 90, "pitch": 0}]
    r = client.post("/api/import_into", json={"kind": "svg", "views": views, "mode": "add", "base_revision": 0})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["revision"] == 1 and body["mode"] == "add" and body["label"].startswith("add basic_front.svg")
    doc = document(client)
    ids = [s["id"] for s in doc["strokes"]]
    assert ids[:len(before["strokes"])] == [s["id"] for s in before["strokes"]]
    assert len(ids) == len(before["strokes"]) + body["strokes"] and len(set(ids)) == len(ids)
    assert doc["canvas"] == before["canvas"] and doc["metadata"] == before["metadata"]
    # the same again: the ids are taken, so the new strokes get fresh ones
    r = client.post("/api/import_into", json={"kind": "svg", "views": views, "mode": "add", "base_revision": 1})
    assert r.status_code == 200, r.text
    renamed = r.json()["renamed"]
    assert len(renamed) == r.json()["strokes"] and all(new.startswith(old + "-") for old, new in renamed.items())
    # replace, then one undo per change brings each state back
    r = client.post("/api/import_into", json={"kind": "rivers", "path": "designer.xml", "base_revision": 2})
    assert r.status_code == 200 and r.json()["mode"] == "replace" and r.json()["label"] == "import designer.xml"
    assert "head" not in [s["id"] for s in document(client)["strokes"]]
    for rev in (3, 4, 5):
        assert client.post("/api/undo", json={"base_revision": rev}).status_code == 200
    assert document(client) == before


def test_import_into_refuses_bad_requests(client: TestClient, tmp_path: Path) -> None:
    copy_fixtures(tmp_path)
    r = client.post("/api/import_into", json={"kind": "rivers", "path": "designer.xml", "mode": "merge",
                                              "base_revision": 0})
    assert r.status_code == 400 and r.json()["problems"][0][0] == "/mode"
    r = client.post("/api/import_into", json={"kind": "rivers", "path": "../designer.xml", "base_revision": 0})
    assert r.status_code == 403
    r = client.post("/api/import_into", json={"kind": "rivers", "path": "missing.xml", "base_revision": 0})
    assert r.status_code == 404
    r = client.post("/api/import_into", json={"kind": "svg", "views": [{"path": "basic_front.svg"}],
                                              "base_revision": 0})
    assert r.status_code == 400 and r.json()["problems"][0][0] == "/views/0/yaw"
    r = client.post("/api/import_into", json={"kind": "rivers", "path": "designer.xml", "mode": "add",
                                              "base_revision": 7})
    assert r.status_code == 409 and r.json()["revision"] == 0
    (tmp_path / "broken.xml").write_text("<nope")
    r = client.post("/api/import_into", json={"kind": "rivers", "path": "broken.xml", "base_revision": 0})
    assert r.status_code == 422 and str(tmp_path) not in r.json()["error"]
    assert client.get("/api/model").json()["revision"] == 0


def test_merge_renames_every_reference_among_the_added_strokes() -> None:
    key = {"yaw": 0, "pitch": 0, "points": [[0, 0], [10, 0], [0, 10]]}
    current = {"format": "twofold", "version": 1, "strokes": [{"id": "eye", "keys": [key]},
                                                              {"id": "mouth", "name": "Mouth", "keys": [key]}],
               "groups": [{"id": "face", "strokes": ["eye"]}]}
    imported = {"format": "twofold", "version": 1, "extreme_frames": [{"yaw": 0, "pitch": 0, "order": ["eye"]}],
                "strokes": [{"id": "eye", "name": "Mouth", "keys": [key]},
                            {"id": "pupil", "same_depth_as": "eye", "keys": [key]},
                            {"id": "eye-right", "mirror_of": "eye"},
                            {"id": "lid", "boolean": 'Mouth ∩ ("eye" - pupil)', "keys": [key]}],
                "groups": [{"id": "face", "strokes": ["eye", "pupil"]}],
                "constraints": [{"id": "c", "above": "pupil", "below": "eye",
                                 "region": [[0, 0], [10, 0], [0, 10]]}]}
    doc, renamed, warnings = merge_documents(current, imported)
    assert renamed == {"eye": "eye-2"}
    by_id = {s["id"]: s for s in doc["strokes"]}
    assert list(by_id) == ["eye", "mouth", "eye-2", "pupil", "eye-right", "lid"]
    assert by_id["pupil"]["same_depth_as"] == "eye-2" and by_id["eye-right"]["mirror_of"] == "eye-2"
    # names resolved among the imported strokes, written as ids: "Mouth" was the imported eye's name
    assert by_id["lid"]["boolean"] == '"eye-2" ∩ ("eye-2" - "pupil")'
    assert doc["groups"] == [{"id": "face", "strokes": ["eye"]}, {"id": "face-2", "strokes": ["eye-2", "pupil"]}]
    assert doc["constraints"] == [{"id": "c", "above": "pupil", "below": "eye-2",
                                   "region": [[0, 0], [10, 0], [0, 10]]}]
    assert "extreme_frames" not in doc and "extreme frame" in warnings[0]
    assert check_document(doc) == []
    assert current["strokes"][0]["id"] == "eye" and len(current["strokes"]) == 2  # not changed


# --- downloads ------------------------------------------------------------------------------------------

def test_download_answers_the_view_or_a_turntable_as_an_attachment(client: TestClient, tmp_path: Path) -> None:
    listed = sorted(p.name for p in tmp_path.iterdir())
    r = client.post("/api/download", json={"kind": "svg", "yaw": 90, "pitch": 0})
    assert r.status_code == 200 and r.headers["content-type"].startswith("image/svg+xml")
    assert r.headers["content-disposition"] == 'attachment; filename="head-yaw90-pitch0.svg"'
    assert r.text == client.post("/api/pose", json={"yaw": 90, "pitch": 0}).json()["svg"]
    r = client.post("/api/download", json={"kind": "png", "yaw": 45, "pitch": -18, "size": 64})
    assert r.status_code == 200 and r.content.startswith(b"\x89PNG")
    from PIL import Image

    with Image.open(io.BytesIO(r.content)) as im:
        assert im.size == (64, 64)
        assert len(np.unique(np.asarray(im.convert("L")))) > 1  # something is drawn
    r = client.post("/api/download", json={"kind": "gif", "frames": 4, "size": 32, "fps": 8})
    assert r.status_code == 200 and r.content.startswith(b"GIF8")
    assert "turntable-pitch10" in r.headers["content-disposition"]
    with Image.open(io.BytesIO(r.content)) as im:
        assert im.n_frames == 4
    assert client.post("/api/download", json={"kind": "pdf"}).status_code == 400
    assert client.post("/api/download", json={"kind": "png", "size": 0}).status_code == 400
    assert client.post("/api/download", json={"kind": "gif", "frames": 2, "fps": 100}).status_code == 422
    assert sorted(p.name for p in tmp_path.iterdir()) == listed  # nothing written in the folder


def test_download_mp4(client: TestClient) -> None:
    pytest.importorskip("imageio_ffmpeg")
    r = client.post("/api/download", json={"kind": "mp4", "frames": 3, "size": 32, "fps": 12})
    assert r.status_code == 200 and r.headers["content-type"] == "video/mp4"
    assert r.content[4:8] == b"ftyp"
