"""The sheet document: reading, the round trip, atomic saving, and every kind of bad input at its place."""

from __future__ import annotations

import copy
import json
import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from twofold.errors import FileFormatError, SheetFileError
from twofold.scene.keyframes import Track
from twofold.sheet.document import (
    OPERATION_TYPES,
    check_document,
    document_from_sheet,
    load_sheet,
    loads_sheet,
    save_sheet,
    sheet_from_document,
    sheet_problems,
    validate_sheet,
)
from twofold.sheet.model import ArtSource, Fold, FoldLineKey, Handles, Refinement, Roll, Sheet, Twist

Doc = dict[str, Any]

# never parsed here: the document reader only checks that the files exist
FRONT_SVG = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 200 120"><rect width="200" height="120"/></svg>'
BACK_SVG = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 200 120"><circle cx="100" cy="60" r="50"/></svg>'


def sheet_doc() -> Doc:
    """A valid sheet using every operation and every field, in the form `document_from_sheet` writes."""
    return {
        "format": "twofold-sheet", "version": 1, "name": "card",
        "front": "card-front.svg", "back": "card-back.svg",
        "mesh": {"boundary_step": 6, "interior_step": 24},
        "output": {"width": 400, "height": 300, "background": "#ffffff", "fps": 24},
        "duration": 2,
        "operations": [
            {"type": "roll", "id": "r", "corners": [[0, 0], [200, 0], [0, 120], [200, 120]],
             "roi": [[0, 0], [200, 0], [200, 120], [0, 120]], "cylinder": 0.5, "shading": True,
             "amount": {"interpolation": "smooth", "keys": [{"time": 0, "value": 0, "easing": "in"},
                                                            {"time": 2, "value": 1}]}},
            {"type": "twist", "lines": [[[50, 0], [50, 120]], [[150, 0], [150, 120]]], "alpha": 6.28,
             "beta": 1.57, "shading": False, "amount": 0.5},
            {"type": "fold", "id": "corner",
             "line": {"keys": [{"time": 0, "line": [[150, 0], [200, 50]]},
                               {"time": 2, "line": [[100, 0], [200, 100]]}]},
             "part": [195, 5], "direction": "backward", "roi": [[100, 0], [200, 0], [200, 100]],
             "angle": {"interpolation": "linear", "keys": [{"time": 0, "value": 0}, {"time": 2, "value": 180}]},
             "refine": {"theta": 30, "length": 20}},
            {"type": "fold", "line": [[0, 60], [200, 60]], "part": [100, 100], "direction": "forward",
             "angle": 90, "refine": False},
            {"type": "handles", "points": [[10, 10], [190, 110]],
             "positions": {"interpolation": "linear", "keys": [{"time": 0, "value": [10, 10, 190, 110]},
                                                               {"time": 1, "value": [20, 10, 180, 100]}]}},
        ],
    }


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    """A folder with the two SVGs the document names."""
    (tmp_path / "card-front.svg").write_text(FRONT_SVG)
    (tmp_path / "card-back.svg").write_text(BACK_SVG)
    return tmp_path


@pytest.fixture
def write(folder: Path) -> Callable[[Any], Path]:
    """Write a document (a dict, or text as it is) to ``sheet.json`` beside the SVGs."""
    def put(doc: Any) -> Path:
        path = folder / "sheet.json"
        path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
        return path
    return put


def problems_of(write: Callable[[Any], Path], doc: Any) -> list[tuple[str, str]]:
    with pytest.raises(SheetFileError) as err:
        load_sheet(write(doc))
    return err.value.problems


def one_problem(write: Callable[[Any], Path], doc: Any) -> tuple[str, str]:
    found = problems_of(write, doc)
    assert len(found) == 1, found
    return found[0]


def with_op(i: int, **change: Any) -> Doc:
    """The sample document with fields of operation ``i`` changed (None removes one)."""
    doc = sheet_doc()
    for k, v in change.items():
        if v is None:
            del doc["operations"][i][k]
        else:
            doc["operations"][i][k] = v
    return doc


# ------------------------------------------------------------------------------------------ reading


def test_a_sheet_reads_into_its_parts(write: Callable, folder: Path) -> None:
    sheet = load_sheet(write(sheet_doc()))
    assert sheet.name == "card" and sheet.base == str(folder)
    assert sheet.front == ArtSource(path="card-front.svg") and sheet.back == ArtSource(path="card-back.svg")
    assert (sheet.mesh.boundary_step, sheet.mesh.interior_step) == (6.0, 24.0)
    out = sheet.output
    assert (out.width, out.height, out.background, out.fps) == (400, 300, "#ffffff", 24)
    assert sheet.duration == 2.0
    roll, twist, fold, flat_fold, handles = sheet.operations
    assert isinstance(roll, Roll) and roll.id == "r" and roll.corners.shape == (4, 2) and roll.cylinder == 0.5
    assert roll.amount == Track.of([(0, 0, "in"), (2, 1)], "smooth")
    assert isinstance(twist, Twist) and twist.alpha == 6.28 and twist.beta == 1.57 and not twist.shading
    assert twist.amount == Track.constant(0.5)
    np.testing.assert_array_equal(twist.lines[1], [[150, 0], [150, 120]])
    assert isinstance(fold, Fold) and fold.direction == "backward" and len(fold.line) == 2
    assert fold.line[1].time == 2.0 and fold.refine is not None and fold.refine.theta_deg == 30
    np.testing.assert_array_equal(fold.part, [195, 5])
    assert isinstance(flat_fold, Fold) and flat_fold.refine is None and flat_fold.line[0].time == 0.0
    assert flat_fold.roi is None and flat_fold.angle == Track.constant(90)
    assert isinstance(handles, Handles) and handles.positions.size == 4 and handles.points.shape == (2, 2)


def test_defaults(write: Callable) -> None:
    doc = {"format": "twofold-sheet", "version": 1, "front": "card-front.svg", "back": "card-back.svg",
           "operations": [{"type": "roll", "corners": [[0, 0], [1, 0], [0, 1], [1, 1]], "amount": 0},
                          {"type": "twist", "lines": [[[0, 0], [0, 1]], [[1, 0], [1, 1]]], "amount": 0},
                          {"type": "fold", "line": [[0, 0], [1, 1]], "part": [1, 0], "angle": 0}]}
    sheet = load_sheet(write(doc))
    assert sheet.name is None and sheet.duration is None
    assert sheet.mesh.boundary_step is None and sheet.mesh.interior_step is None
    out = sheet.output
    assert (out.width, out.height, out.background, out.fps) == (None, None, "#ffffff", 24)
    roll, twist, fold = sheet.operations
    assert isinstance(roll, Roll) and roll.cylinder == 0 and roll.shading and roll.roi is None and roll.id is None
    assert isinstance(twist, Twist) and twist.alpha == 2 * math.pi and twist.beta == math.pi / 2 and twist.shading
    assert isinstance(fold, Fold) and fold.direction == "forward" and fold.refine is not None
    assert (fold.refine.theta_deg, fold.refine.length) == (45.0, None)


def test_a_transparent_background_and_inline_svg(write: Callable) -> None:
    doc = sheet_doc()
    doc["output"]["background"] = None
    doc["front"] = {"svg": FRONT_SVG}
    sheet = load_sheet(write(doc))
    assert sheet.output.background is None
    assert sheet.front == ArtSource(text=FRONT_SVG) and sheet.back.path == "card-back.svg"


def test_svg_paths_are_kept_as_written_and_read_relative_to_the_sheet(folder: Path) -> None:
    sub = folder / "sheets"
    sub.mkdir()
    doc = sheet_doc()
    doc["front"], doc["back"] = "../card-front.svg", "../card-back.svg"
    (sub / "s.json").write_text(json.dumps(doc))
    sheet = load_sheet(sub / "s.json")
    assert sheet.front.path == "../card-front.svg" and sheet.base == str(sub)
    assert loads_sheet(json.dumps(doc), base=sub).back.path == "../card-back.svg"
    with pytest.raises(SheetFileError, match=r"/front: front SVG '../card-front.svg' does not exist"):
        loads_sheet(json.dumps(doc), base=folder)


# ------------------------------------------------------------------------------------------ round trip


def test_document_to_sheet_to_document(folder: Path) -> None:
    doc = sheet_doc()
    assert check_document(doc, folder) == []
    assert document_from_sheet(sheet_from_document(doc, folder)) == doc


def test_inline_svg_round_trips(folder: Path) -> None:
    doc = sheet_doc()
    doc["front"], doc["back"] = {"svg": FRONT_SVG}, {"svg": BACK_SVG}
    assert document_from_sheet(sheet_from_document(doc)) == doc


@pytest.mark.parametrize("inline", [False, True])
def test_save_then_load(write: Callable, folder: Path, inline: bool) -> None:
    doc = sheet_doc()
    if inline:
        doc["front"], doc["back"] = {"svg": FRONT_SVG}, {"svg": BACK_SVG}
    sheet = load_sheet(write(doc))
    save_sheet(sheet, folder / "copy.json")
    again = load_sheet(folder / "copy.json")
    # operations hold arrays and compare by identity: compare what they say
    assert document_from_sheet(again) == document_from_sheet(sheet) == doc
    assert (again.front, again.back, again.mesh, again.output, again.base) == (
        sheet.front, sheet.back, sheet.mesh, sheet.output, sheet.base)
    assert [type(op) for op in again.operations] == [type(op) for op in sheet.operations]


def test_a_sheet_built_in_code_round_trips(folder: Path) -> None:
    sheet = Sheet(ArtSource(path="card-front.svg"), ArtSource(text=BACK_SVG), operations=(
        Roll(np.array([[0, 0], [2.5, 0], [0, 1], [2.5, 1]]), Track.constant(0.25)),
        Fold((FoldLineKey(1.0, np.array([[0, 0], [1, 1]])),), np.array([1.0, 0.0]), Track.constant(45),
             refine=Refinement(60.0)),
        Handles(np.array([[3.0, 4.0]]), Track.of([(0, [3, 4]), (1.5, [5, 6])], "smooth"), id="hand"),
    ))
    save_sheet(sheet, folder / "code.json")
    written = json.loads((folder / "code.json").read_text())
    assert written["operations"][1]["line"] == {"keys": [{"time": 1, "line": [[0, 0], [1, 1]]}]}
    assert written["operations"][0]["amount"] == 0.25  # a constant is a bare value
    assert list(written["operations"][2])[:2] == ["type", "id"]
    assert document_from_sheet(load_sheet(folder / "code.json")) == written
    assert load_sheet(folder / "code.json").base == str(folder)


def test_saving_writes_arrays_of_points_on_one_line(write: Callable, folder: Path) -> None:
    save_sheet(load_sheet(write(sheet_doc())), folder / "copy.json")
    assert '"corners": [[0, 0], [200, 0], [0, 120], [200, 120]]' in (folder / "copy.json").read_text()


def test_saving_a_sheet_with_problems_writes_nothing(write: Callable, folder: Path) -> None:
    sheet = load_sheet(write(sheet_doc()))
    bad = Sheet(sheet.front, sheet.back, operations=(
        Roll(np.array([[0, 0], [1, 0], [0, 1], [1, 1]]), Track.constant(1.5)),))
    with pytest.raises(SheetFileError, match=r"copy.json \(not written\): /operations/0/amount: amount 1.5"):
        save_sheet(bad, folder / "copy.json")
    assert not (folder / "copy.json").exists()


def test_a_sheet_built_in_code_with_a_non_finite_number(write: Callable) -> None:
    sheet = load_sheet(write(sheet_doc()))
    bad = Sheet(sheet.front, sheet.back, operations=(
        Roll(np.array([[0, 0], [1, 0], [0, float("nan")], [1, 1]]), Track.constant(0.5)),))
    assert sheet_problems(bad) == [("/operations/0/corners/2/1", "NaN is not a finite number")]


def test_saving_is_atomic(write: Callable, folder: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    target = folder / "keep.json"
    target.write_text("old")
    sheet = load_sheet(write(sheet_doc()))

    def refuse(src: object, dst: object) -> None:
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(PermissionError):
        save_sheet(sheet, target)
    assert target.read_text() == "old"
    assert sorted(p.name for p in folder.iterdir()) == ["card-back.svg", "card-front.svg", "keep.json", "sheet.json"]


# ------------------------------------------------------------------------------------------ bad files


def test_not_json_names_line_and_column(write: Callable) -> None:
    with pytest.raises(FileFormatError, match=r"sheet.json: line 3, column 1: not valid JSON"):
        load_sheet(write('{\n  "format": "twofold-sheet",\n}'))


def test_an_svg_given_as_the_sheet(write: Callable) -> None:
    with pytest.raises(FileFormatError, match=r"line 1, column 1: not valid JSON.*this looks like XML or SVG"):
        load_sheet(write(FRONT_SVG))


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "s.json"
    path.write_bytes(b'{"format": "\xff"}')
    with pytest.raises(FileFormatError, match="byte 12: not UTF-8 text, so not a twofold sheet file"):
        load_sheet(path)


def test_a_missing_file(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match="nothing.json: no such file"):
        load_sheet(tmp_path / "nothing.json")
    assert validate_sheet(tmp_path / "nothing.json")[0][0] == ""


def test_a_non_finite_number_names_its_place(write: Callable) -> None:
    text = json.dumps(sheet_doc()).replace('"cylinder": 0.5', '"cylinder": NaN')
    assert one_problem(write, text) == ("/operations/0/cylinder", "NaN is not a finite number")


@pytest.mark.parametrize(("change", "expected"), [
    ({"format": "twofold"}, ("/format", "this is a twofold model, not a sheet")),
    ({"format": "twofold-scene"}, ("/format", "this is a twofold scene, not a sheet")),
    ({"format": "svg"}, ("/format", "not a twofold sheet: expected \"format\": \"twofold-sheet\", found string 'svg'")),
    ({"version": 2}, ("/version", "version 2 is newer than this twofold reads (sheet version 1)")),
    ({"version": "1"}, ("/version", "expected version 1, found string '1'")),
])
def test_wrong_format_or_version(write: Callable, change: Doc, expected: tuple[str, str]) -> None:
    ptr, msg = one_problem(write, {**sheet_doc(), **change})
    assert ptr == expected[0] and msg.startswith(expected[1])


def test_a_model_file_given_as_a_sheet(write: Callable, tmp_path: Path) -> None:
    import twofold
    from twofold.model.core import KeyDrawing, Model, Stroke

    path = tmp_path / "model.json"
    twofold.save(Model((Stroke("s", (KeyDrawing(0, 0, np.array([[0.0, 0], [10, 0], [10, 10], [0, 10]])),)),)), path)
    with pytest.raises(SheetFileError) as err:
        load_sheet(path)
    assert err.value.source == str(path)
    assert err.value.problems == [("/format", "this is a twofold model, not a sheet; a sheet names a front and a "
                                              "back SVG (see docs/sheet-format.md)")]


def test_not_an_object(write: Callable) -> None:
    assert one_problem(write, [1, 2])[1].startswith("expected a JSON object with \"format\": \"twofold-sheet\"")


# ------------------------------------------------------------------------------------------ schema


@pytest.mark.parametrize(("where", "pointer"), [
    (lambda d: d, "/colour"),
    (lambda d: d["mesh"], "/mesh/colour"),
    (lambda d: d["output"], "/output/colour"),
    (lambda d: d["operations"][0], "/operations/0/colour"),
    (lambda d: d["operations"][2]["line"]["keys"][0], "/operations/2/line/keys/0/colour"),
    (lambda d: d["operations"][2]["refine"], "/operations/2/refine/colour"),
    (lambda d: d["operations"][4]["positions"], "/operations/4/positions/colour"),
])
def test_unknown_fields_are_named(write: Callable, where: Callable, pointer: str) -> None:
    doc = sheet_doc()
    where(doc)["colour"] = "red"
    ptr, msg = one_problem(write, doc)
    assert ptr == pointer and msg.startswith("unknown field 'colour' (expected one of:")


def test_a_field_of_another_operation(write: Callable) -> None:
    assert one_problem(write, with_op(0, angle=90)) == (
        "/operations/0/angle", "unknown field 'angle' (expected one of: amount, corners, cylinder, id, roi, "
                               "shading, type)")


def test_an_unknown_operation_type_lists_the_known_ones(write: Callable) -> None:
    assert one_problem(write, with_op(1, type="bend")) == (
        "/operations/1/type", "unknown operation type 'bend'; the operations are: roll, twist, fold, handles")
    assert one_problem(write, with_op(1, type=5)) == (
        "/operations/1/type", "expected an operation type (one of: roll, twist, fold, handles), found number 5")
    assert OPERATION_TYPES == ("roll", "twist", "fold", "handles")


def test_missing_fields_and_wrong_types(write: Callable) -> None:
    doc = sheet_doc()
    del doc["back"]
    del doc["operations"][0]["corners"]
    del doc["operations"][3]["type"]
    doc["operations"][1]["amount"] = "lots"
    doc["operations"][2]["line"] = 3
    doc["operations"][4]["positions"] = "there"
    doc["front"] = 7
    doc["operations"][0]["shading"] = "yes"
    found = problems_of(write, doc)
    assert ("", "missing required field 'back'") in found
    assert ("/operations/0", "missing required field 'corners'") in found
    assert ("/operations/3", "missing required field 'type'") in found
    assert ("/operations/1/amount", "expected a number or a track object, found string 'lots'") in found
    assert ("/operations/2/line", "expected a line [[x1, y1], [x2, y2]] or {\"keys\": [{\"time\": …, \"line\": …}, "
                                  "…]}, found number 3") in found
    assert ("/operations/4/positions", "expected an array or a track object, found string 'there'") in found
    assert ("/front", "expected the SVG file's path or {\"svg\": \"<svg …>\"} (the SVG text itself), found "
                      "number 7") in found
    assert ("/operations/0/shading", "expected boolean, found string 'yes'") in found
    assert len(found) == 8, found


def test_bad_enums(write: Callable) -> None:
    doc = with_op(2, direction="sideways")
    doc["operations"][0]["amount"]["interpolation"] = "cubic"
    found = problems_of(write, doc)
    assert found == [
        ("/operations/0/amount/interpolation", "expected one of 'linear', 'smooth', found string 'cubic'"),
        ("/operations/2/direction", "expected one of 'forward', 'backward', found string 'sideways'"),
    ]


def test_inline_svg_and_empty_strings(write: Callable) -> None:
    doc = sheet_doc()
    doc["front"] = {"svg": ""}
    doc["back"] = {"text": BACK_SVG}
    doc["operations"][0]["id"] = ""
    found = problems_of(write, doc)
    assert found == [
        ("/back", "missing required field 'svg'"),
        ("/back/text", "unknown field 'text' (expected one of: svg)"),
        ("/front/svg", "the SVG text is empty"),
        ("/operations/0/id", "an operation id is empty"),
    ]


@pytest.mark.parametrize(("op", "change", "expected"), [
    (0, {"corners": [[0, 0], [1, 0], [0, 1]]},
     ("/operations/0/corners", "3 points, but a roll needs exactly 4 corners: a, c, b and d, in the order they "
                               "are marked on the silhouette")),
    (0, {"corners": [[0, 0], [1, 0], [0, 1], [1, 1], [2, 2]]},
     ("/operations/0/corners", "5 points, but a roll needs exactly 4 corners: a, c, b and d, in the order they "
                               "are marked on the silhouette")),
    (0, {"roi": [[0, 0], [1, 0]]},
     ("/operations/0/roi", "2 points, but a region of interest is a polygon of at least 3 points")),
    (0, {"corners": [[0, 0], [1, 0, 3], [0, 1], [1, 1]]},
     ("/operations/0/corners/1", "3 numbers, but a point is [x, y]")),
    (1, {"lines": [[[0, 0], [0, 1]]]},
     ("/operations/1/lines", "1 lines, but a twist needs exactly 2: the two boundaries of the strip that twists")),
    (1, {"lines": [[[0, 0], [0, 1]], [[1, 0]]]},
     ("/operations/1/lines/1", "1 points, but a line is given by exactly 2 points, [[x1, y1], [x2, y2]]")),
    (3, {"line": [[0, 0], [1, 1], [2, 2]]},
     ("/operations/3/line", "3 points, but a line is given by exactly 2 points, [[x1, y1], [x2, y2]]")),
    (2, {"line": {"keys": []}}, ("/operations/2/line/keys", "no keys: a track needs at least one key")),
    (3, {"part": [1]}, ("/operations/3/part", "1 numbers, but a point is [x, y]")),
    (4, {"points": [], "positions": [0, 0]},
     ("/operations/4/points", "no handles: a handles operation needs at least one point to drag")),
])
def test_point_counts(write: Callable, op: int, change: Doc, expected: tuple[str, str]) -> None:
    assert one_problem(write, with_op(op, **change)) == expected


@pytest.mark.parametrize(("op", "change", "expected"), [
    (0, {"amount": 1.5}, ("/operations/0/amount", "amount 1.5 is out of range: it must be between 0 and 1 "
                                                  "(0 shows the front, 1 the back)")),
    (0, {"amount": {"keys": [{"time": 0, "value": 0}, {"time": 1, "value": -0.5}]}},
     ("/operations/0/amount/keys/1/value", "amount -0.5 is out of range: it must be between 0 and 1 "
                                           "(0 shows the front, 1 the back)")),
    (0, {"cylinder": 2}, ("/operations/0/cylinder", "cylinder 2 is out of range: it must be between 0 and 1 "
                                                    "(0 rolls flat, 1 is the strongest cylindrical depth cue)")),
    (1, {"alpha": 0}, ("/operations/1/alpha", "alpha 0 is out of range: it must be greater than 0 (radians of "
                                              "the cosine family over the strip, π to 2.8π in the paper)")),
    (1, {"beta": math.pi}, ("/operations/1/beta", "beta 3.14159 is out of range: it must be strictly between 0 "
                                                  "and π (radians between neighbouring curves; the paper uses π/2)")),
    (1, {"beta": 0}, ("/operations/1/beta", "beta 0 is out of range: it must be strictly between 0 and π "
                                            "(radians between neighbouring curves; the paper uses π/2)")),
    (3, {"angle": 181}, ("/operations/3/angle", "angle 181 is out of range: it must be between 0 and 180 "
                                                "(degrees: 0 is flat, 180 folded flat over the line)")),
    (2, {"angle": {"keys": [{"time": 0, "value": -1}]}},
     ("/operations/2/angle/keys/0/value", "angle -1 is out of range: it must be between 0 and 180 "
                                          "(degrees: 0 is flat, 180 folded flat over the line)")),
    (2, {"refine": {"theta": 90}}, ("/operations/2/refine/theta", "theta 90 is out of range: it must be strictly "
                                                                  "between 0 and 90 (degrees between the crease "
                                                                  "and the Bézier's control arms)")),
    (2, {"refine": {"length": 0}}, ("/operations/2/refine/length", "length 0 is out of range: it must be greater "
                                                                   "than 0 (pixels from the crease's end to its "
                                                                   "control point)")),
    (2, {"refine": True}, ("/operations/2/refine", "expected false (a straight crease) or {\"theta\": …, "
                                                   "\"length\": …} (the Bézier crease), found boolean true")),
])
def test_operation_ranges(write: Callable, op: int, change: Doc, expected: tuple[str, str]) -> None:
    assert one_problem(write, with_op(op, **change)) == expected


def test_output_mesh_and_duration_ranges(write: Callable) -> None:
    doc = sheet_doc()
    doc["output"].update({"width": 0, "height": -3, "fps": 0})
    doc["mesh"]["boundary_step"] = 0
    doc["duration"] = 0
    found = problems_of(write, doc)
    assert found == [
        ("/duration", "duration 0 is out of range: it must be greater than 0 (seconds)"),
        ("/mesh/boundary_step", "boundary_step 0 is out of range: it must be greater than 0 (pixels)"),
        ("/output/fps", "fps 0 is out of range: it must be greater than 0 (frames per second)"),
        ("/output/height", "height -3 is out of range: it must be greater than 0 (pixels)"),
        ("/output/width", "width 0 is out of range: it must be greater than 0 (pixels)"),
    ]


# ------------------------------------------------------------------------------------------ rules


def test_keyframes_out_of_time_order(write: Callable) -> None:
    doc = sheet_doc()
    doc["operations"][0]["amount"] = {"keys": [{"time": 0, "value": 0}, {"time": 2, "value": 1},
                                               {"time": 1.5, "value": 0.5}]}
    doc["operations"][2]["line"]["keys"][1]["time"] = 0
    doc["operations"][4]["positions"]["keys"][1]["time"] = -1
    assert problems_of(write, doc) == [
        ("/operations/0/amount/keys/2/time",
         "time 1.5 is not after the previous key's time 2: keys must be in increasing time order"),
        ("/operations/2/line/keys/1/time",
         "time 0 is not after the previous key's time 0: keys must be in increasing time order"),
        ("/operations/4/positions/keys/1/time",
         "time -1 is not after the previous key's time 0: keys must be in increasing time order"),
    ]


def test_easing_on_the_last_key(write: Callable) -> None:
    doc = with_op(1, amount={"keys": [{"time": 0, "value": 0}, {"time": 1, "value": 2, "easing": "out"}]})
    assert one_problem(write, doc) == (
        "/operations/1/amount/keys/1/easing",
        "the last key starts no segment: a key's easing shapes the way to the next key")


def test_a_smooth_track_that_overshoots_its_range(write: Callable) -> None:
    # keys 0, 1, 1: the velocity at the middle key carries the curve above 1 before it settles
    doc = with_op(0, amount={"interpolation": "smooth", "keys": [{"time": 0, "value": 0}, {"time": 1, "value": 1},
                                                                 {"time": 2, "value": 1}]})
    ptr, msg = one_problem(write, doc)
    assert ptr == "/operations/0/amount"
    assert msg.startswith("the smooth track reaches amount 1.")
    assert msg.endswith("outside 0..1: a smooth track overshoots its keys (use linear, or move the keys)")
    doc["operations"][0]["amount"]["interpolation"] = "linear"
    assert check_document(doc) == []


@pytest.mark.parametrize(("roi", "message"), [
    ([[0, 0], [10, 10], [10, 0], [0, 10]],
     "the region of interest's outline meets itself at (5, 5): a region of interest is a simple polygon, its "
     "outline never crossing or touching itself"),
    ([[0, 0], [5, 5], [10, 10]], "the region of interest encloses no area: its 3 points lie on one line"),
    ([[1, 1], [1, 1], [1, 1], [1, 1]], "the region of interest encloses no area: its 4 points lie on one line"),
])
def test_a_region_of_interest_that_is_not_a_simple_polygon(write: Callable, roi: list[Any], message: str) -> None:
    assert one_problem(write, with_op(0, roi=roi)) == ("/operations/0/roi", message)
    assert one_problem(write, with_op(2, roi=roi)) == ("/operations/2/roi", message)


def test_corners_are_distinct(write: Callable) -> None:
    assert one_problem(write, with_op(0, corners=[[0, 0], [1, 0], [0, 0], [1, 1]])) == (
        "/operations/0/corners/2", "corner b is at (0, 0), where corner a is: the four corners are distinct points")


def test_lines_through_two_distinct_points(write: Callable) -> None:
    doc = with_op(1, lines=[[[5, 5], [5, 5]], [[9, 0], [9, 9]]])
    doc["operations"][2]["line"]["keys"][1]["line"] = [[3, 4], [3, 4]]
    doc["operations"][3]["line"] = [[0, 60], [0, 60]]
    assert problems_of(write, doc) == [
        ("/operations/1/lines/0", "both points of the line are (5, 5): a line needs two distinct points"),
        ("/operations/2/line/keys/1/line", "both points of the line are (3, 4): a line needs two distinct points"),
        ("/operations/3/line", "both points of the line are (0, 60): a line needs two distinct points"),
    ]


def test_twist_lines_that_cross(write: Callable) -> None:
    assert one_problem(write, with_op(1, lines=[[[0, 0], [10, 10]], [[0, 10], [10, 0]]])) == (
        "/operations/1/lines", "the twist lines meet at (5, 5): the strip that twists lies between them, so they "
                               "must not cross or touch")


def test_handle_positions_match_the_handles(write: Callable) -> None:
    doc = with_op(4, positions={"keys": [{"time": 0, "value": [1, 2, 3, 4]}, {"time": 1, "value": [1, 2, 3]}]})
    assert one_problem(write, doc) == (
        "/operations/4/positions/keys/1/value",
        "3 numbers, but 2 handles need 4: [x1, y1, x2, y2, …], one position per point of 'points', in its order")
    doc = with_op(4, points=[[0, 0]], positions=[1, 2, 3, 4])
    assert one_problem(write, doc) == (
        "/operations/4/positions",
        "4 numbers, but 1 handle need 2: [x1, y1, x2, y2, …], one position per point of 'points', in its order")


def test_handles_at_one_point(write: Callable) -> None:
    assert one_problem(write, with_op(4, points=[[10, 10], [10, 10]])) == (
        "/operations/4/points/1", "handle 1 is at (10, 10), where handle 0 is: one point cannot be dragged to two "
                                  "places")


def test_operation_ids_are_unique(write: Callable) -> None:
    assert one_problem(write, with_op(4, id="r")) == ("/operations/4/id",
                                                      "operation id 'r' is already used by /operations/0")


def test_a_bad_background(write: Callable) -> None:
    doc = sheet_doc()
    doc["output"]["background"] = "not-a-colour"
    ptr, msg = one_problem(write, doc)
    assert ptr == "/output/background" and "not-a-colour" in msg


def test_an_svg_file_that_does_not_exist(write: Callable, folder: Path) -> None:
    doc = sheet_doc()
    doc["back"] = "art/missing.svg"
    (folder / "art").mkdir()
    doc["front"] = "art"
    assert problems_of(write, doc) == [
        ("/front", f"front SVG 'art' is a folder, not an SVG file (looked for {folder / 'art'}, relative to the "
                   f"sheet's folder {folder})"),
        ("/back", f"back SVG 'art/missing.svg' does not exist (looked for {folder / 'art/missing.svg'}, relative "
                  f"to the sheet's folder {folder})"),
    ]


def test_svg_text_written_where_a_path_goes(write: Callable) -> None:
    ptr, msg = one_problem(write, {**sheet_doc(), "front": FRONT_SVG})
    assert ptr == "/front" and "does not exist" in msg
    assert msg.endswith("; inline SVG is written \"front\": {\"svg\": \"<svg …>\"}")


def test_check_document_needs_no_files() -> None:
    doc = sheet_doc()
    doc["front"] = "nowhere.svg"
    assert check_document(doc) == []
    assert check_document(copy.deepcopy(doc), base=".")[0][0] == "/front"


def test_validate_lists_problems(write: Callable) -> None:
    assert validate_sheet(write(sheet_doc())) == []
    assert validate_sheet(write(with_op(0, amount=2)))[0][0] == "/operations/0/amount"
    assert validate_sheet(write("["))[0][0] == ""


def test_the_message_names_the_file_and_every_problem(write: Callable) -> None:
    doc = with_op(0, amount=2, cylinder=-1)
    path = write(doc)
    with pytest.raises(SheetFileError) as err:
        load_sheet(path)
    text = str(err.value)
    assert err.value.source == str(path)
    assert f"{path}: /operations/0/amount: amount 2 is out of range" in text
    assert f"{path}: /operations/0/cylinder: cylinder -1 is out of range" in text


# ------------------------------------------------------------------------------------------ the format's page


def test_the_examples_in_the_format_page_are_valid(folder: Path) -> None:
    page = (Path(__file__).parents[2] / "docs" / "sheet-format.md").read_text("utf-8")
    blocks = [json.loads(b.split("```", 1)[0]) for b in page.split("```json\n")[1:]]
    assert len(blocks) == 3
    full, roll, track = blocks
    assert check_document(full, folder) == []
    assert document_from_sheet(loads_sheet(json.dumps(full), base=folder))["operations"][0]["id"] == "dog-ear"
    bare = {"format": "twofold-sheet", "version": 1, "front": "card-front.svg", "back": "card-back.svg"}
    assert check_document({**bare, "operations": [roll]}, folder) == []
    assert check_document({**bare, "operations": [{**roll, "amount": track}]}, folder) == []
