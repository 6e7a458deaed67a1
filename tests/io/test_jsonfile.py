"""The twofold JSON format: round trips, and a message naming the place for every bad input."""

from __future__ import annotations

import copy
import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import twofold
from twofold.errors import FileFormatError, ModelError, TwofoldError
from twofold.io import jsonfile
from twofold.io.jsonfile import check_document, document_from_model, dumps, load, loads, save, schema, validate
from twofold.model.core import Canvas, DeriveSwitches, Group, KeyDrawing, Metadata, Model, Stroke, Style

TRIANGLE = [[0, 0], [10, 0], [5, 8]]


@pytest.fixture
def valid_doc() -> dict[str, Any]:
    """A small valid document: two strokes (three keys and one), a group."""
    return {
        "format": "twofold",
        "version": 1,
        "canvas": {"width": 400, "height": 300, "background": "#ffffff"},
        "strokes": [
            {"id": "head", "keys": [
                {"yaw": 0, "pitch": 0, "points": TRIANGLE},
                {"yaw": 90, "pitch": 0, "points": [[1, 0], [11, 0], [6, 8]]},
                {"yaw": 0, "pitch": -90, "time": 2.5, "points": [[0, 1], [10, 1], [5, 9]]},
            ]},
            {"id": "nose", "curve": "bezier", "closed": False,
             "keys": [{"yaw": 0, "pitch": 0, "points": [[0, 0], [1, 1], [2, 1], [3, 0]]}]},
        ],
        "groups": [{"id": "face", "strokes": ["head", "nose"]}],
    }


def write(tmp_path: Path, doc: Any, name: str = "model.json") -> Path:
    path = tmp_path / name
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc), encoding="utf-8")
    return path


def problems_of(tmp_path: Path, doc: Any) -> list[tuple[str, str]]:
    """The problems `load` reports (it must raise), checked against `validate`."""
    path = write(tmp_path, doc)
    with pytest.raises(ModelError) as info:
        load(path)
    assert str(path) in str(info.value)
    assert validate(path) == info.value.problems
    return info.value.problems


def pointers(problems: list[tuple[str, str]]) -> list[str]:
    return [p for p, _ in problems]


# --- round trips ------------------------------------------------------------------------------------


def test_the_valid_document_loads(tmp_path: Path, valid_doc: dict) -> None:
    m = load(write(tmp_path, valid_doc))
    assert [s.id for s in m.strokes] == ["head", "nose"]
    assert m.canvas == Canvas(400.0, 300.0, "#ffffff")
    head = m.stroke("head")
    assert head.curve == "spline" and head.closed and head.anchor == "auto"  # defaults
    assert head.derive == DeriveSwitches()
    assert head.keys[2].time == 2.5 and head.keys[2].view == (0.0, -90.0)
    np.testing.assert_array_equal(head.keys[0].points, TRIANGLE)
    assert m.groups == (Group("face", ("head", "nose")),)
    assert m.shape_blend == "polar"
    assert validate(write(tmp_path, valid_doc)) == []


def test_round_trip_of_a_model_using_every_field(tmp_path: Path, small_model: Model) -> None:
    path = tmp_path / "small.json"
    save(small_model, path)
    assert load(path) == small_model
    assert twofold.load(path) == small_model


def test_round_trip_of_the_head(tmp_path: Path, head_model: Model) -> None:
    twofold.save(head_model, tmp_path / "head.json")
    again = twofold.load(tmp_path / "head.json")
    assert again == head_model
    for a, b in zip(again.strokes, head_model.strokes, strict=True):
        for ka, kb in zip(a.keys, b.keys, strict=True):
            assert ka.points.tobytes() == kb.points.tobytes()  # every float exactly


def test_saved_text_loads_with_loads(small_model: Model) -> None:
    text = dumps(document_from_model(small_model))
    assert loads(text) == small_model
    assert json.loads(text)["format"] == "twofold"


def test_a_saved_file_is_utf8_json(tmp_path: Path, small_model: Model) -> None:
    m = Model(small_model.strokes, metadata=Metadata(name="Kätzchen 猫", description="ü\n\"quoted\""))
    save(m, tmp_path / "u.json")
    raw = (tmp_path / "u.json").read_bytes()
    assert "猫".encode() in raw
    assert load(tmp_path / "u.json").metadata == m.metadata


def test_a_utf8_bom_is_accepted(tmp_path: Path, valid_doc: dict) -> None:
    path = tmp_path / "bom.json"
    path.write_bytes(b"\xef\xbb\xbf" + json.dumps(valid_doc).encode())
    assert len(load(path).strokes) == 2


ids = st.text(st.characters(min_codepoint=33, max_codepoint=0x2FFF), min_size=1, max_size=12)
texts = st.none() | st.text(max_size=20)
finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
lattice = st.tuples(st.integers(-11, 12).map(lambda i: 15.0 * i), st.integers(-6, 6).map(lambda i: 15.0 * i))


@st.composite
def strokes(draw: st.DrawFn, sid: str) -> Stroke:
    curve = draw(st.sampled_from(["spline", "bezier"]))
    closed = draw(st.booleans())
    if curve == "bezier":
        n = 3 * draw(st.integers(1, 3)) + (0 if closed else 1)
    else:
        n = draw(st.integers(3, 7))
    slots = draw(st.lists(st.tuples(lattice, st.sampled_from([0.0, 1.5, 10.0])), min_size=1, max_size=4,
                          unique_by=lambda s: (s[0][0], s[0][1], s[1])))
    keys = []
    for (yaw, pitch), time in slots:
        pts = draw(st.lists(st.tuples(finite, finite), min_size=n, max_size=n))
        sharp = draw(st.none() | st.lists(st.booleans(), min_size=n, max_size=n))
        keys.append(KeyDrawing(yaw, pitch, np.array(pts), time, sharp))
    style = Style(fill=draw(texts), stroke=draw(texts), stroke_width=draw(st.floats(0, 50)),
                  opacity=draw(st.floats(0, 1)))
    return Stroke(sid, tuple(keys), name=draw(texts), style=style, closed=closed, curve=curve,  # type: ignore[arg-type]
                  anchor=draw(st.sampled_from(["auto", "none"])),
                  derive=DeriveSwitches(draw(st.booleans()), draw(st.booleans()), draw(st.booleans())))


@st.composite
def models(draw: st.DrawFn) -> Model:
    stroke_ids = draw(st.lists(ids, min_size=0, max_size=4, unique=True))
    ss = tuple(draw(strokes(sid)) for sid in stroke_ids)
    groups = []
    if len(stroke_ids) >= 2 and draw(st.booleans()):
        groups.append(Group(draw(ids), tuple(stroke_ids[:2]), draw(texts)))
    canvas = Canvas(draw(st.floats(1, 4096)), draw(st.floats(1, 4096)), draw(texts))
    metadata = Metadata(draw(texts), draw(texts), draw(texts), draw(texts))
    return Model(ss, tuple(groups), canvas, metadata, draw(st.sampled_from(["polar", "linear"])))


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(model=models())
def test_round_trip_of_generated_models(tmp_path: Path, model: Model) -> None:
    path = tmp_path / "gen.json"
    save(model, path)
    assert load(path) == model
    assert validate(path) == []


# --- files that cannot be read -----------------------------------------------------------------------


def test_not_json_names_line_and_column(tmp_path: Path) -> None:
    path = write(tmp_path, '{\n  "format": "twofold",\n  "version": 1,\n  "strokes": [,]\n}')
    with pytest.raises(FileFormatError) as info:
        load(path)
    msg = str(info.value)
    assert str(path) in msg and "line 4" in msg and "column 15" in msg
    assert isinstance(info.value, TwofoldError)
    (ptr, text), = validate(path)
    assert ptr == "" and "line 4" in text


def test_loads_of_not_json_names_line_and_column() -> None:
    with pytest.raises(FileFormatError, match=r"line 1, column 2"):
        loads("{oops}")


def test_a_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nowhere.json"
    with pytest.raises(FileFormatError) as info:
        load(path)
    assert str(path) in str(info.value) and "no such file" in str(info.value)
    (ptr, text), = validate(path)
    assert ptr == "" and "no such file" in text


def test_a_folder(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match="folder"):
        load(tmp_path)
    assert "folder" in validate(tmp_path)[0][1]


def test_bytes_that_are_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "latin1.json"
    raw = '{"format": "twofold", "metadata": {"name": "caf\u00e9"}}'.encode("latin-1")
    path.write_bytes(raw)
    with pytest.raises(FileFormatError) as info:
        load(path)
    where = raw.index("\u00e9".encode("latin-1"))
    assert "UTF-8" in str(info.value) and f"byte {where}" in str(info.value)
    (ptr, text), = validate(path)
    assert ptr == "" and "UTF-8" in text


# --- documents that break the rules -------------------------------------------------------------------


@pytest.mark.parametrize("doc, message", [
    ([1, 2, 3], "expected a JSON object"),
    ({"format": "svg", "version": 1, "strokes": []}, "not a twofold model"),
    ({"version": 1, "strokes": []}, "no format field"),
])
def test_wrong_format(tmp_path: Path, doc: Any, message: str) -> None:
    (ptr, text), = problems_of(tmp_path, doc)
    assert message in text
    assert ptr in ("", "/format")


def test_a_newer_version(tmp_path: Path, valid_doc: dict) -> None:
    valid_doc["version"] = 2
    (ptr, text), = problems_of(tmp_path, valid_doc)
    assert ptr == "/version" and "newer" in text and "2" in text


@pytest.mark.parametrize("version", ["1", None, 0, True])
def test_a_bad_version(tmp_path: Path, valid_doc: dict, version: Any) -> None:
    valid_doc["version"] = version
    assert pointers(problems_of(tmp_path, valid_doc)) == ["/version"]


def test_a_missing_field(tmp_path: Path, valid_doc: dict) -> None:
    del valid_doc["strokes"][0]["keys"][1]["points"]
    (ptr, text), = problems_of(tmp_path, valid_doc)
    assert ptr == "/strokes/0/keys/1" and "'points'" in text and "missing" in text


def test_a_missing_top_level_field(tmp_path: Path, valid_doc: dict) -> None:
    del valid_doc["strokes"]
    (ptr, text), = problems_of(tmp_path, valid_doc)
    assert ptr == "" and "'strokes'" in text


@pytest.mark.parametrize("where", [(), ("strokes", 1), ("strokes", 0, "keys", 2), ("canvas",), ("groups", 0)])
def test_an_unknown_field_is_named_by_its_pointer(tmp_path: Path, valid_doc: dict, where: tuple) -> None:
    node: Any = valid_doc
    for part in where:
        node = node[part]
    node["colour"] = "red"
    (ptr, text), = problems_of(tmp_path, valid_doc)
    assert ptr == "".join(f"/{p}" for p in where) + "/colour"
    assert "unknown field 'colour'" in text


def test_an_unknown_field_with_a_slash_is_escaped(tmp_path: Path, valid_doc: dict) -> None:
    valid_doc["canvas"]["a/b~c"] = 1
    assert pointers(problems_of(tmp_path, valid_doc)) == ["/canvas/a~1b~0c"]


@pytest.mark.parametrize("text, where", [
    ("NaN", "/strokes/0/keys/1/points/2/0"), ("Infinity", "/strokes/0/keys/1/points/2/0"),
    ("-Infinity", "/strokes/0/keys/1/points/2/0"), ("1e999", "/strokes/0/keys/1/points/2/0"),
])
def test_numbers_that_are_not_finite(tmp_path: Path, valid_doc: dict, text: str, where: str) -> None:
    valid_doc["strokes"][0]["keys"][1]["points"][2][0] = "@"
    raw = json.dumps(valid_doc).replace('"@"', text)
    (ptr, msg), = problems_of(tmp_path, raw)
    assert ptr == where and text in msg and "finite" in msg


def test_a_non_finite_yaw(tmp_path: Path, valid_doc: dict) -> None:
    raw = json.dumps(valid_doc).replace('"yaw": 90', '"yaw": NaN')
    assert pointers(problems_of(tmp_path, raw)) == ["/strokes/0/keys/1/yaw"]


def test_a_key_with_another_point_count(tmp_path: Path, valid_doc: dict) -> None:
    valid_doc["strokes"][0]["keys"][1]["points"].append([3, 3])
    problems = problems_of(tmp_path, valid_doc)
    assert problems == [("/strokes/0/keys/1/points", "4 points, but key 0 of this stroke has 3")]
    with pytest.raises(ModelError) as info:
        load(write(tmp_path, valid_doc))
    assert "/strokes/0/keys/1/points: 4 points, but key 0 of this stroke has 3" in str(info.value)


@pytest.mark.parametrize("second", [
    {"yaw": 0, "pitch": 0}, {"yaw": 0.0, "pitch": 0, "time": 0}, {"yaw": 360 - 360, "pitch": -0.0},
])
def test_two_drawn_keys_at_the_same_view_and_time(tmp_path: Path, valid_doc: dict, second: dict) -> None:
    valid_doc["strokes"][0]["keys"][1].update(second)
    (ptr, text), = problems_of(tmp_path, valid_doc)
    assert ptr == "/strokes/0/keys/1" and "key 0" in text


def test_yaw_180_and_minus_180_are_the_same_view(tmp_path: Path, valid_doc: dict) -> None:
    keys = valid_doc["strokes"][0]["keys"]
    keys[0]["yaw"], keys[1]["yaw"], keys[1]["pitch"] = 180, -180, 0
    (ptr, text), = problems_of(tmp_path, valid_doc)
    assert ptr == "/strokes/0/keys/1"


def test_the_same_view_at_another_time_is_fine(tmp_path: Path, valid_doc: dict) -> None:
    valid_doc["strokes"][0]["keys"][1].update({"yaw": 0, "pitch": 0, "time": 3})
    assert len(load(write(tmp_path, valid_doc)).stroke("head").keys) == 3


def test_a_group_naming_a_missing_stroke(tmp_path: Path, valid_doc: dict) -> None:
    valid_doc["groups"][0]["strokes"].append("ear")
    (ptr, text), = problems_of(tmp_path, valid_doc)
    assert ptr == "/groups/0/strokes/2" and "'ear'" in text


def test_a_stroke_in_two_groups(tmp_path: Path, valid_doc: dict) -> None:
    valid_doc["groups"].append({"id": "other", "strokes": ["nose"]})
    (ptr, text), = problems_of(tmp_path, valid_doc)
    assert ptr == "/groups/1/strokes/0" and "'face'" in text


def test_a_duplicate_stroke_id(tmp_path: Path, valid_doc: dict) -> None:
    valid_doc["strokes"][1]["id"] = "head"
    ptrs = pointers(problems_of(tmp_path, valid_doc))
    assert ptrs[0] == "/strokes/1/id"


def test_a_duplicate_group_id(tmp_path: Path, valid_doc: dict) -> None:
    valid_doc["strokes"].append({"id": "ear", "keys": [{"yaw": 0, "pitch": 0, "points": TRIANGLE}]})
    valid_doc["groups"].append({"id": "face", "strokes": ["ear"]})
    assert pointers(problems_of(tmp_path, valid_doc)) == ["/groups/1/id"]


@pytest.mark.parametrize("closed, n", [(False, 3), (False, 5), (True, 4), (True, 7)])
def test_a_bad_bezier_point_count(tmp_path: Path, valid_doc: dict, closed: bool, n: int) -> None:
    nose = valid_doc["strokes"][1]
    nose["closed"] = closed
    nose["keys"][0]["points"] = [[i, i % 2] for i in range(n)]
    (ptr, text), = problems_of(tmp_path, valid_doc)
    assert ptr == "/strokes/1/keys/0/points" and f"{n} points" in text and "Bézier" in text


@pytest.mark.parametrize("closed, n", [(False, 4), (False, 7), (True, 3), (True, 6)])
def test_good_bezier_point_counts(tmp_path: Path, valid_doc: dict, closed: bool, n: int) -> None:
    nose = valid_doc["strokes"][1]
    nose["closed"] = closed
    nose["keys"][0]["points"] = [[i, i % 2] for i in range(n)]
    assert len(load(write(tmp_path, valid_doc)).stroke("nose").keys[0].points) == n


def test_a_closed_spline_needs_three_points(tmp_path: Path, valid_doc: dict) -> None:
    for k in valid_doc["strokes"][0]["keys"]:
        k["points"] = k["points"][:2]
    assert pointers(problems_of(tmp_path, valid_doc)) == ["/strokes/0/keys/0/points"]


def test_sharp_flags_must_match_the_points(tmp_path: Path, valid_doc: dict) -> None:
    valid_doc["strokes"][0]["keys"][0]["sharp"] = [True, False]
    (ptr, text), = problems_of(tmp_path, valid_doc)
    assert ptr == "/strokes/0/keys/0/sharp" and "2 flags" in text


@pytest.mark.parametrize("path, value, where", [
    (("strokes", 0, "keys", 0, "yaw"), 200, "/strokes/0/keys/0/yaw"),
    (("strokes", 0, "keys", 0, "pitch"), -91, "/strokes/0/keys/0/pitch"),
    (("strokes", 0, "keys", 0, "points"), [[0, 0]], "/strokes/0/keys/0/points"),
    (("strokes", 0, "keys", 0, "points"), [[0, 0, 0], [1, 1, 1]], "/strokes/0/keys/0/points/0"),
    (("strokes", 0, "keys", 0, "points"), [[0, "a"], [1, 1], [2, 2]], "/strokes/0/keys/0/points/0/1"),
    (("strokes", 0, "curve"), "nurbs", "/strokes/0/curve"),
    (("strokes", 0, "anchor"), "sometimes", "/strokes/0/anchor"),
    (("strokes", 0, "closed"), "yes", "/strokes/0/closed"),
    (("strokes", 0, "keys"), [], "/strokes/0/keys"),
    (("strokes", 0, "id"), "", "/strokes/0/id"),
    (("canvas", "width"), 0, "/canvas/width"),
    (("canvas", "height"), -5, "/canvas/height"),
])
def test_schema_problems_are_named_by_their_pointer(tmp_path: Path, valid_doc: dict, path: tuple, value: Any,
                                                    where: str) -> None:
    node: Any = valid_doc
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value
    assert where in pointers(problems_of(tmp_path, valid_doc))


def test_every_problem_is_reported_at_once(tmp_path: Path, valid_doc: dict) -> None:
    valid_doc["strokes"][0]["colour"] = 1
    valid_doc["canvas"]["width"] = -1
    valid_doc["strokes"][1]["keys"][0]["yaw"] = 999
    ptrs = pointers(problems_of(tmp_path, valid_doc))
    assert {"/strokes/0/colour", "/canvas/width", "/strokes/1/keys/0/yaw"} <= set(ptrs)


def test_validate_returns_problems_instead_of_raising(tmp_path: Path, valid_doc: dict) -> None:
    valid_doc["strokes"][0]["keys"][1]["points"].append([3, 3])
    bad = write(tmp_path, valid_doc)
    problems = validate(bad)
    assert problems == [("/strokes/0/keys/1/points", "4 points, but key 0 of this stroke has 3")]
    assert validate(write(tmp_path, "[", name="broken.json"))[0][0] == ""


def test_check_document_does_not_change_the_document(valid_doc: dict) -> None:
    before = copy.deepcopy(valid_doc)
    assert check_document(valid_doc) == []
    assert valid_doc == before


def test_model_error_lists_pointers_in_its_message() -> None:
    err = ModelError([("/a/0", "bad"), ("", "worse")], "m.json")
    assert str(err) == "m.json: /a/0: bad\nm.json: /: worse"
    assert err.problems == [("/a/0", "bad"), ("", "worse")] and err.source == "m.json"


# --- saving ---------------------------------------------------------------------------------------------


def test_save_is_atomic(tmp_path: Path, small_model: Model, head_model: Model,
                        monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "model.json"
    save(small_model, path)
    old = path.read_bytes()

    def refuse(src: object, dst: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(OSError):
        save(head_model, path)
    assert path.read_bytes() == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model.json"]


def test_save_replaces_an_existing_file(tmp_path: Path, small_model: Model, head_model: Model) -> None:
    path = tmp_path / "model.json"
    save(small_model, path)
    save(head_model, path)
    assert load(path) == head_model
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model.json"]


def test_save_refuses_an_invalid_model_and_writes_nothing(tmp_path: Path) -> None:
    bad = Model((Stroke("s", (KeyDrawing(0, 0, TRIANGLE), KeyDrawing(90, 0, [[0, 0], [1, 1]]))),))
    with pytest.raises(ModelError) as info:
        save(bad, tmp_path / "bad.json")
    assert "/strokes/0/keys/1/points" in str(info.value)
    assert list(tmp_path.iterdir()) == []


def test_save_refuses_duplicate_keys(tmp_path: Path) -> None:
    bad = Model((Stroke("s", (KeyDrawing(180, 0, TRIANGLE), KeyDrawing(-180, 0, TRIANGLE))),))
    with pytest.raises(ModelError, match="/strokes/0/keys/1"):
        save(bad, tmp_path / "bad.json")
    assert list(tmp_path.iterdir()) == []


def test_save_refuses_a_non_finite_point_with_a_model_error(tmp_path: Path) -> None:
    bad = Model((Stroke("s", (KeyDrawing(0, 0, [[0, 0], [1, float("nan")], [2, 2]]),)),))
    try:
        with pytest.raises(ModelError, match="/strokes/0/keys/0/points/1/1"):
            save(bad, tmp_path / "nan.json")
    finally:
        assert list(tmp_path.iterdir()) == []


def test_documents_write_every_field(small_model: Model) -> None:
    doc = document_from_model(small_model)
    a = doc["strokes"][0]
    assert set(a) == {"id", "name", "closed", "curve", "anchor", "style", "derive", "visible", "keys"}
    assert doc["interpolation"] == {"shape": "linear", "views": "delaunay", "curve": "linear"}
    assert doc["ordering"] == {"hysteresis": small_model.depth_hysteresis_px, "source": "anchors"}
    assert doc["extreme_frames"] == []
    assert doc["constraints"] == []
    assert check_document(doc) == []


def test_the_schema_is_valid_json_schema() -> None:
    from jsonschema import Draft202012Validator

    Draft202012Validator.check_schema(schema())
    assert schema()["properties"]["version"] == {"const": jsonfile.VERSION}


def test_the_schema_accepts_what_save_writes(small_model: Model, head_model: Model) -> None:
    from jsonschema import Draft202012Validator

    validator = Draft202012Validator(schema())
    for m in (small_model, head_model, Model(())):
        assert list(validator.iter_errors(json.loads(dumps(document_from_model(m))))) == []
