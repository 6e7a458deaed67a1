"""The model's optional ``timeline`` (frames and playback rate): read, written back, checked."""

from __future__ import annotations

import json

from twofold.io.jsonfile import check_document, document_from_model, loads
from twofold.model.core import Timeline

KEY = {"yaw": 0, "pitch": 0, "points": [[0, -10], [10, 10], [-10, 10]]}


def doc(**fields: object) -> dict:
    return {"format": "twofold", "version": 1, "strokes": [{"id": "a", "keys": [KEY]}], **fields}


def test_a_timeline_round_trips_and_none_is_written_when_absent() -> None:
    model = loads(json.dumps(doc(timeline={"frames": 24, "fps": 8})))
    assert model.timeline == Timeline(24, 8.0)
    assert document_from_model(model)["timeline"] == {"frames": 24, "fps": 8}
    assert loads(json.dumps(doc(timeline={"frames": 3}))).timeline == Timeline(3, 12.0)
    plain = loads(json.dumps(doc()))
    assert plain.timeline is None and "timeline" not in document_from_model(plain)


def test_a_bad_timeline_is_named_by_its_pointer() -> None:
    assert check_document(doc(timeline={"frames": 0})) == [("/timeline/frames", "0 is out of range (minimum 1)")]
    assert [p for p, _ in check_document(doc(timeline={"frames": 2.5}))] == ["/timeline/frames"]
    assert [p for p, _ in check_document(doc(timeline={"frames": 2, "fps": 0}))] == ["/timeline/fps"]
    assert [p for p, _ in check_document(doc(timeline={"fps": 3}))] == ["/timeline"]
    assert [p for p, _ in check_document(doc(timeline={"frames": 2, "length": 3}))] == ["/timeline/length"]
