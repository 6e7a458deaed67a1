"""POST /api/check_boolean: a stroke's Boolean expression checked while it is typed, through Starlette's TestClient."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from editor_samples import sample_copy
from starlette.testclient import TestClient

from twofold.editor.app import TOKEN_HEADER, create_app

TOKEN = "check-boolean-token-0123456789"


@pytest.fixture
def client(tmp_path: Path) -> Iterator[TestClient]:
    app = create_app(sample_copy(tmp_path), TOKEN, autosave_delay_s=0.1)
    with TestClient(app, base_url="http://127.0.0.1:5000", headers={TOKEN_HEADER: TOKEN}) as c:
        yield c


def check(c: TestClient, stroke: str, expression: str) -> dict:
    r = c.post("/api/check_boolean", json={"stroke": stroke, "expression": expression})
    assert r.status_code == 200, r.text
    return r.json()


def test_a_valid_expression_names_the_strokes_it_uses(client: TestClient) -> None:
    # names and ids both refer to strokes; "hair tuft" is the name of the stroke quiff
    body = check(client, "hair", 'hair - (face ∩ nose) + "hair tuft"')
    assert body == {"revision": 0, "stroke": "hair", "ok": True, "refers_to": ["hair", "face", "nose", "quiff"],
                    "problems": []}


@pytest.mark.parametrize(("expression", "column", "words"), [
    ("hair - (face", 13, "')' expected"),
    ("hair + ", 8, "a stroke name expected at the end"),
    ("hair face", 6, "unexpected 'face'"),
    ('face + "nose', 8, "a quote that is never closed"),
    ("", 1, "an empty expression"),
    ("face + nosy", 8, "no stroke has the id or name 'nosy'"),
])
def test_problems_come_with_their_column(client: TestClient, expression: str, column: int, words: str) -> None:
    body = check(client, "hair", expression)
    assert body["ok"] is False
    assert body["problems"][0]["column"] == column
    assert words in body["problems"][0]["message"]


def test_every_unknown_name_is_reported(client: TestClient) -> None:
    body = check(client, "hair", "nosy + face - eyes")
    assert [(p["column"], p["message"]) for p in body["problems"]] == [
        (1, "no stroke has the id or name 'nosy'"), (15, "no stroke has the id or name 'eyes'")]
    assert body["refers_to"] == ["face"]


def test_a_cycle_with_the_other_expressions_is_found(client: TestClient) -> None:
    doc = client.get("/api/model").json()["document"]
    i = [s["id"] for s in doc["strokes"]].index("hair")
    r = client.post("/api/ops", json={"base_revision": 0, "ops": [
        {"op": "add", "path": f"/strokes/{i}/boolean", "value": "hair - face"}]})
    assert r.status_code == 200
    body = check(client, "face", "face + hair")
    assert body["ok"] is False and body["revision"] == 1
    assert "cycle" in body["problems"][0]["message"] and "'face' -> 'hair' -> 'face'" in body["problems"][0]["message"]
    # a stroke's own name is its own outline, not a cycle
    assert check(client, "face", "face - nose")["ok"] is True
    # what the check says is what the server takes: the same expression as an operation is refused
    j = [s["id"] for s in doc["strokes"]].index("face")
    r = client.post("/api/ops", json={"base_revision": 1, "ops": [
        {"op": "add", "path": f"/strokes/{j}/boolean", "value": "face + hair"}]})
    assert r.status_code == 422 and "cycle" in r.text


def test_bad_requests(client: TestClient) -> None:
    r = client.post("/api/check_boolean", json={"stroke": "nobody", "expression": "face"})
    assert r.status_code == 404 and r.json()["problems"] == [["/stroke", "no stroke has the id 'nobody'"]]
    r = client.post("/api/check_boolean", json={"stroke": "face"})
    assert r.status_code == 400 and r.json()["problems"] == [["/expression", "missing required field"]]
    r = client.post("/api/check_boolean", json={"stroke": "face", "expression": 3})
    assert r.status_code == 400
    # the token is needed here as everywhere
    r = client.post("/api/check_boolean", json={"stroke": "face", "expression": "face"},
                    headers={TOKEN_HEADER: "wrong-token-wrong-token"})
    assert r.status_code == 401
