"""Skeletons in the model file: bones, limits, tracks and strokes' bones, with place-naming errors."""

from __future__ import annotations

import copy
import json
from typing import Any

import numpy as np
import pytest

from twofold.io.jsonfile import check_document, document_from_model, loads

SQUARE = [[0, 0], [10, 0], [10, 10], [0, 10]]


@pytest.fixture
def doc() -> dict[str, Any]:
    return {
        "format": "twofold", "version": 1,
        "skeleton": {
            "bones": [{"id": "body", "length": 40},
                      {"id": "arm", "parent": "body", "length": 30, "direction": [1, 0, 0],
                       "limit": {"hinge": {"axis": [0, 0, 1], "min": -90, "max": 90}}},
                      {"id": "hand", "parent": "arm", "length": 10, "limit": {"cone": {"max_swing": 45}}}],
            "animation": [{"bone": "arm", "keys": [{"time": 0, "rotation": [1, 0, 0, 0]},
                                                   {"time": 1, "rotation": [0.7071068, 0, 0, 0.7071068]}]}],
            "overrides": [{"id": "arm-first", "front": "arm", "behind": "body", "time": [0.5, 1],
                           "region": [[-45, -30], [45, -30], [45, 30], [-45, 30]]}],
        },
        "strokes": [
            {"id": "torso", "bone": "body", "keys": [{"yaw": 0, "pitch": 0, "points": SQUARE}]},
            {"id": "sleeve", "bone": {"bones": ["body", "arm"], "weights": [0.25, 0.75]},
             "keys": [{"yaw": 0, "pitch": 0, "points": SQUARE}]},
        ],
    }


def test_round_trip_and_posing(doc: dict[str, Any]) -> None:
    model = loads(json.dumps(doc))
    assert [b.id for b in model.skeleton.bones] == ["body", "arm", "hand"]
    assert model.stroke("sleeve").bone.weights == (0.25, 0.75)
    assert model.bone_overrides[0].time_range == (0.5, 1.0) and model.bone_overrides[0].region is not None
    again = loads(json.dumps(document_from_model(model)))
    assert document_from_model(again) == document_from_model(model)
    a = model.pose(0, 0, time=0).drawable("sleeve").points
    b = model.pose(0, 0, time=1).drawable("sleeve").points
    assert np.abs(a - b).max() > 1  # the arm's track moves the sleeve


@pytest.mark.parametrize("edit, pointer, needle", [
    (lambda d: d["skeleton"]["bones"][1].update(parent="ghost"), "/skeleton/bones/1/parent", "ghost"),
    (lambda d: d["skeleton"]["bones"][0].update(parent="hand"), "/skeleton", "cycle"),
    (lambda d: d["strokes"][0].update(bone="leg"), "/strokes/0/bone", "no bone"),
    (lambda d: d["strokes"][1]["bone"].update(weights=[0.5, 0.6]), "/strokes/1/bone", "sum to 1"),
    (lambda d: d.pop("skeleton"), "/strokes/0/bone", "no skeleton"),
    (lambda d: d["skeleton"]["animation"][0]["keys"].reverse(), "/skeleton/animation/0", "not after the previous key"),
    (lambda d: d["skeleton"]["bones"][1]["limit"].update(cone={"max_swing": 1}), "/skeleton/bones/1/limit", "too many properties"),
    (lambda d: d["skeleton"]["overrides"][0].update(behind="tail"), "/skeleton/overrides/0/behind", "'tail'"),
    (lambda d: d["skeleton"]["overrides"][0].update(time=[2, 1]), "/skeleton/overrides/0/time", "after it ends"),
])
def test_bad_skeletons_name_their_place(doc: dict[str, Any], edit, pointer: str, needle: str) -> None:
    bad = copy.deepcopy(doc)
    edit(bad)
    problems = check_document(bad)
    assert any(p.startswith(pointer) and needle in m for p, m in problems), problems
