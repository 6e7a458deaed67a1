"""The file format's artist-control fields: constraints, visibility, Booleans, same-depth, mirrors."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest

from twofold.io.jsonfile import check_document, load, loads, save

SQUARE = [[0, 0], [10, 0], [10, 10], [0, 10]]
REGION = [[-45, -30], [45, -30], [45, 30], [-45, 30]]


@pytest.fixture
def doc() -> dict[str, Any]:
    return {
        "format": "twofold", "version": 1,
        "ordering": {"hysteresis": 1.5},
        "strokes": [
            {"id": "eye_l", "name": "left eye", "keys": [{"yaw": 0, "pitch": 0, "points": SQUARE},
                                                          {"yaw": 90, "pitch": 0, "points": SQUARE}]},
            {"id": "eye_r", "mirror_of": "eye_l", "style": {"fill": "#ff0000"}},
            {"id": "pupil", "same_depth_as": "eye_l", "keys": [{"yaw": 0, "pitch": 0, "points": SQUARE}]},
            {"id": "helper", "visible": False, "keys": [{"yaw": 0, "pitch": 0, "points": SQUARE}]},
            {"id": "both", "boolean": "\"left eye\" + helper - pupil",
             "visibility": [{"visible": False, "region": REGION}, {"visible": True, "region": [[0, 0], [5, 0], [5, 5]]}],
             "keys": [{"yaw": 0, "pitch": 0, "points": SQUARE}]},
        ],
        "constraints": [{"id": "c1", "above": "pupil", "below": "helper", "region": [[170, -10], [190, -10], [190, 10]]}],
    }


def test_round_trip_of_every_field(doc: dict[str, Any], tmp_path: Path) -> None:
    import json

    model = loads(json.dumps(doc))
    assert model.depth_hysteresis_px == 1.5
    assert model.stroke("eye_r").mirror_of == "eye_l" and model.stroke("eye_r").keys == ()
    assert model.stroke("both").visibility[1].visible is True
    assert model.constraints[0].id == "c1" and model.constraints[0].region.points[1, 0] == 190
    save(model, tmp_path / "m.json")
    assert load(tmp_path / "m.json") == model


@pytest.mark.parametrize("edit, pointer, needle", [
    (lambda d: d["strokes"][4].update(boolean="eye_l + (helper"), "/strokes/4/boolean", "column 16"),
    (lambda d: d["strokes"][4].update(boolean="eye_l * nobody"), "/strokes/4/boolean", "column 9: no stroke has the id or name 'nobody'"),
    (lambda d: (d["strokes"][3].update(boolean="both"),), "/strokes/3/boolean", "cycle"),
    (lambda d: d["strokes"][2].update(same_depth_as="ghost"), "/strokes/2/same_depth_as", "'ghost'"),
    (lambda d: d["strokes"][2].update(same_depth_as="pupil"), "/strokes/2/same_depth_as", "its own"),
    (lambda d: d["strokes"][1].update(mirror_of="pupil", keys=[{"yaw": 0, "pitch": 0, "points": SQUARE}]),
     "/strokes/1/keys", "mirror partner has no keys"),
    (lambda d: (d["strokes"][2].update(mirror_of="eye_r"), d["strokes"][2].pop("keys")), "/strokes/2/mirror_of",
     "itself a mirror partner"),
    (lambda d: d["strokes"][2].pop("keys"), "/strokes/2", "missing required field 'keys'"),
    (lambda d: d["constraints"][0].update(below="nobody"), "/constraints/0/below", "'nobody'"),
    (lambda d: d["constraints"][0].update(region=[[0, 0], [1, 1]]), "/constraints/0/region", "minItems"),
    (lambda d: d["constraints"][0].update(colour=1), "/constraints/0/colour", "unknown field"),
    (lambda d: d["strokes"][4]["visibility"][0].update(visible="yes"), "/strokes/4/visibility/0/visible", "boolean"),
    (lambda d: d.update(ordering={"hysteresis": -1}), "/ordering/hysteresis", "out of range"),
])
def test_bad_references_name_their_place(doc: dict[str, Any], edit, pointer: str, needle: str) -> None:
    bad = copy.deepcopy(doc)
    edit(bad)
    problems = check_document(bad)
    assert any(p == pointer and needle in m for p, m in problems), problems


def test_a_cycle_of_same_depth_links(doc: dict[str, Any]) -> None:
    doc["strokes"][0]["same_depth_as"] = "pupil"
    problems = check_document(doc)
    assert any("same_depth_as form a cycle" in m and "'eye_l'" in m and "'pupil'" in m for _, m in problems)
