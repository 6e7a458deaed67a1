"""The scene document: reading, the round trip, and every kind of bad input named by its place."""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from twofold.errors import FileFormatError
from twofold.scene import (
    SCENE_SAMPLES,
    Scene,
    SceneError,
    Track,
    document_from_scene,
    load_scene,
    loads_scene,
    save_scene,
    scene_problems,
    scene_sample_path,
    validate_scene,
)
from twofold.scene.document import check_document

Doc = dict[str, Any]


def problems_of(write: Callable[[Any], Path], doc: Any) -> list[tuple[str, str]]:
    with pytest.raises(SceneError) as err:
        load_scene(write(doc))
    return err.value.problems


def one_problem(write: Callable[[Any], Path], doc: Any) -> tuple[str, str]:
    found = problems_of(write, doc)
    assert len(found) == 1, found
    return found[0]


# ------------------------------------------------------------------------------------------ reading


def test_a_scene_reads_into_its_parts(write_scene_doc: Callable, scene_doc: Callable) -> None:
    scene = load_scene(write_scene_doc(scene_doc()))
    assert scene.output.width == 160 and scene.output.fps == 10.0 and scene.length == 1.0
    assert scene.camera.projection == "perspective" and scene.camera.fov == Track.constant(40.0)
    (ball,) = scene.objects
    assert ball.id == "ball" and ball.model_ref == "ball.json" and ball.model.strokes[0].id == "ball"
    assert ball.scale == Track.constant(1.0) and ball.position == Track.constant((0.0, 0.0, 0.0))
    assert scene.frame_count() == 10 and scene.frame_count(24) == 24


def test_defaults(write_scene_doc: Callable) -> None:
    doc = {"format": "twofold-scene", "version": 1, "camera": {"position": [0, 0, 500]},
           "objects": [{"id": "b", "model": "ball.json"}]}
    scene = load_scene(write_scene_doc(doc))
    assert (scene.output.width, scene.output.height, scene.output.fps) == (640, 480, 24.0)
    assert scene.duration is None and scene.length == 0.0 and scene.frame_count() == 1
    assert scene.camera.look_at is None and scene.camera.orientation is None


def test_the_length_defaults_to_the_latest_key(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    del doc["duration"]
    doc["objects"][0]["position"] = {"keys": [{"time": 0, "value": [0, 0, 0]}, {"time": 2.5, "value": [10, 0, 0]}]}
    assert load_scene(write_scene_doc(doc)).length == 2.5


def test_models_by_bundled_sample_name_and_shared_when_repeated(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["camera"]["position"] = [0, 0, 2000]
    doc["objects"] = [{"id": "h1", "model": "house"}, {"id": "h2", "model": "house", "position": [400, 0, -300]},
                      {"id": "b", "model": "ball.json"}, {"id": "b2", "model": "./ball.json"}]
    scene = load_scene(write_scene_doc(doc))
    assert scene.objects[0].model is scene.objects[1].model and len(scene.objects[0].model.strokes) == 10
    assert scene.objects[2].model is scene.objects[3].model


def test_model_paths_are_relative_to_the_scene_file(tmp_path: Path, ball_file: Path, scene_doc: Callable) -> None:
    sub = tmp_path / "scenes"
    sub.mkdir()
    doc = scene_doc()
    doc["objects"][0]["model"] = "../ball.json"
    path = sub / "s.json"
    path.write_text(json.dumps(doc))
    assert load_scene(path).objects[0].model.metadata.name == "ball"
    assert loads_scene(json.dumps(doc), base=sub).objects[0].model_ref == "../ball.json"


# ------------------------------------------------------------------------------------------ round trip


def test_the_sample_scene_round_trips(tmp_path: Path) -> None:
    scene = load_scene(scene_sample_path("house-flyby"))
    doc = document_from_scene(scene)
    again = loads_scene(json.dumps(doc))
    assert again == scene
    save_scene(scene, tmp_path / "copy.json")
    assert load_scene(tmp_path / "copy.json") == scene
    assert document_from_scene(load_scene(tmp_path / "copy.json")) == doc


def test_every_field_round_trips(write_scene_doc: Callable, scene_doc: Callable, tmp_path: Path) -> None:
    doc = scene_doc()
    doc["metadata"] = {"name": "all", "author": "tests", "license": "CC0-1.0", "description": "every field"}
    doc["camera"] = {"projection": "perspective", "fov": {"keys": [{"time": 0, "value": 30}, {"time": 1, "value": 50}]},
                     "position": {"interpolation": "smooth", "keys": [
                         {"time": 0, "value": [0, -10, 600], "easing": "in"},
                         {"time": 0.5, "value": [100, -50, 600], "easing": "in-out"},
                         {"time": 1, "value": [0, 0, 650]}]},
                     "look_at": [0, 0, 0], "roll": {"keys": [{"time": 0, "value": 0, "easing": "out"},
                                                             {"time": 1, "value": 5}]}}
    doc["objects"][0].update({"position": [1.5, 2, -3], "orientation": {"keys": [{"time": 0.25, "value": [0, 0, 0]}]},
                              "scale": 0.75,
                              "model_time": {"keys": [{"time": 0, "value": 0}, {"time": 1, "value": 4}]}})
    scene = load_scene(write_scene_doc(doc))
    save_scene(scene, tmp_path / "again.json")
    again = load_scene(tmp_path / "again.json")
    assert again == scene
    assert again.camera.position.keys[1].easing == "in-out" and again.objects[0].orientation.keys[0].time == 0.25
    written = json.loads((tmp_path / "again.json").read_text())
    assert written["objects"][0]["scale"] == 0.75  # constants are bare values
    assert written["camera"]["position"]["interpolation"] == "smooth"


def test_an_orthographic_camera_round_trips(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["camera"] = {"projection": "orthographic", "ortho_height": 300, "position": [0, 0, 500],
                     "orientation": [10, -20, 0]}
    scene = load_scene(write_scene_doc(doc))
    assert loads_scene(json.dumps(document_from_scene(scene)), base=write_scene_doc(doc).parent) == scene


def test_saving_a_scene_with_problems_writes_nothing(write_scene_doc: Callable, scene_doc: Callable,
                                                     tmp_path: Path) -> None:
    scene = load_scene(write_scene_doc(scene_doc()))
    bad = dataclasses.replace(scene, objects=(dataclasses.replace(scene.objects[0], scale=Track.constant(0.0)),))
    with pytest.raises(SceneError, match=r"/objects/0/scale: scale 0: a scale must be greater than 0"):
        save_scene(bad, tmp_path / "bad.json")
    assert not (tmp_path / "bad.json").exists()
    assert scene_problems(bad) == [("/objects/0/scale", "scale 0: a scale must be greater than 0")]


def test_a_scene_built_in_code_with_a_non_finite_number(write_scene_doc: Callable, scene_doc: Callable) -> None:
    scene = load_scene(write_scene_doc(scene_doc()))
    camera = dataclasses.replace(scene.camera, position=Track.constant((0, float("nan"), 5)))
    bad = dataclasses.replace(scene, camera=camera)
    assert scene_problems(bad) == [("/camera/position/1", "nan is not a finite number")]


def test_the_bundled_scenes() -> None:
    assert "house-flyby" in SCENE_SAMPLES
    assert scene_sample_path("house-flyby").is_file()
    with pytest.raises(Exception, match="unknown sample scene 'nope'; the bundled sample scenes are: house-flyby"):
        scene_sample_path("nope")


# ------------------------------------------------------------------------------------------ bad input


def test_not_json_names_line_and_column(write_scene_doc: Callable) -> None:
    with pytest.raises(FileFormatError, match=r"scene.json: line 3, column 1: not valid JSON"):
        load_scene(write_scene_doc('{\n  "format": "twofold-scene",\n}'))


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "s.json"
    path.write_bytes(b'{"format": "\xff"}')
    with pytest.raises(FileFormatError, match="byte 12: not UTF-8 text"):
        load_scene(path)


def test_a_missing_file(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match="nothing.json: no such file"):
        load_scene(tmp_path / "nothing.json")


def test_a_non_finite_number_names_its_place(write_scene_doc: Callable, scene_doc: Callable) -> None:
    text = json.dumps(scene_doc()).replace('"fov": 40', '"fov": NaN')
    assert one_problem(write_scene_doc, text) == ("/camera/fov", "NaN is not a finite number")


@pytest.mark.parametrize(("change", "expected"), [
    ({"format": "twofold"}, ("/format", "this is a twofold model, not a scene")),
    ({"format": "svg"}, ("/format", "not a twofold scene: expected \"format\": \"twofold-scene\", found string 'svg'")),
    ({"version": 2}, ("/version", "version 2 is newer than this twofold reads (scene version 1)")),
    ({"version": "1"}, ("/version", "expected version 1, found string '1'")),
])
def test_wrong_format_or_version(write_scene_doc: Callable, scene_doc: Callable, change: Doc,
                                 expected: tuple[str, str]) -> None:
    doc = {**scene_doc(), **change}
    ptr, msg = one_problem(write_scene_doc, doc)
    assert ptr == expected[0] and msg.startswith(expected[1])


def test_no_format_and_not_an_object(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    del doc["format"]
    assert one_problem(write_scene_doc, doc)[1].endswith("found no format field")
    found = one_problem(write_scene_doc, [1, 2])[1]
    assert found.startswith("expected a JSON object with \"format\": \"twofold-scene\"")


@pytest.mark.parametrize(("where", "pointer"), [
    (lambda d: d, "/colour"),
    (lambda d: d["camera"], "/camera/colour"),
    (lambda d: d["objects"][0], "/objects/0/colour"),
    (lambda d: d["output"], "/output/colour"),
])
def test_unknown_fields_are_named(write_scene_doc: Callable, scene_doc: Callable, where: Callable,
                                  pointer: str) -> None:
    doc = scene_doc()
    where(doc)["colour"] = "red"
    ptr, msg = one_problem(write_scene_doc, doc)
    assert ptr == pointer and msg.startswith("unknown field 'colour' (expected one of:")


def test_unknown_fields_in_a_track_and_a_key(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["camera"]["position"] = {"interp": "smooth", "keys": [{"time": 0, "value": [0, 0, 500], "ease": "in"}]}
    found = problems_of(write_scene_doc, doc)
    assert ("/camera/position/interp", "unknown field 'interp' (expected one of: interpolation, keys)") in found
    assert ("/camera/position/keys/0/ease", "unknown field 'ease' (expected one of: easing, time, value)") in found


def test_missing_fields_and_wrong_types(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    del doc["objects"][0]["model"]
    doc["camera"]["position"] = "far away"
    doc["camera"]["look_at"] = [0, 0]
    found = problems_of(write_scene_doc, doc)
    assert ("/objects/0", "missing required field 'model'") in found
    assert ("/camera/position", "expected an array or a track object, found string 'far away'") in found
    assert ("/camera/look_at", "2 items, minItems is 3") in found


def test_bad_enums(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["camera"]["projection"] = "fisheye"
    doc["objects"][0]["position"] = {"interpolation": "cubic",
                                     "keys": [{"time": 0, "value": [0, 0, 0], "easing": "bounce"}]}
    found = problems_of(write_scene_doc, doc)
    assert ("/camera/projection", "expected one of 'perspective', 'orthographic', found string 'fisheye'") in found
    assert ("/objects/0/position/interpolation", "expected one of 'linear', 'smooth', found string 'cubic'") in found
    assert ("/objects/0/position/keys/0/easing",
            "expected one of 'none', 'in', 'out', 'in-out', found string 'bounce'") in found


def test_a_model_file_that_does_not_exist(write_scene_doc: Callable, scene_doc: Callable, tmp_path: Path) -> None:
    doc = scene_doc()
    doc["objects"][0]["model"] = "models/missing.json"
    ptr, msg = one_problem(write_scene_doc, doc)
    assert ptr == "/objects/0/model"
    assert msg == f"model file 'models/missing.json' does not exist (looked for {tmp_path / 'models/missing.json'})"


def test_a_name_that_is_not_a_bundled_sample(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["objects"][0]["model"] = "ball"  # the file is ball.json: the hint says so
    ptr, msg = one_problem(write_scene_doc, doc)
    assert ptr == "/objects/0/model"
    assert msg.startswith("'ball' is not a bundled sample (they are: ") and "head" in msg and "house" in msg
    assert msg.endswith("to use the file beside the scene, write 'ball.json'")


def test_a_model_with_problems(write_scene_doc: Callable, scene_doc: Callable, tmp_path: Path) -> None:
    (tmp_path / "broken.json").write_text(json.dumps({"format": "twofold", "version": 1, "strokes": [{"id": 3}]}))
    doc = scene_doc()
    doc["objects"][0]["model"] = "broken.json"
    ptr, msg = one_problem(write_scene_doc, doc)
    assert ptr == "/objects/0/model" and msg.startswith("model 'broken.json' has problems: /strokes/0")
    (tmp_path / "notjson.json").write_text("{")
    doc["objects"][0]["model"] = "notjson.json"
    ptr, msg = one_problem(write_scene_doc, doc)
    assert ptr == "/objects/0/model" and "cannot be read" in msg and "not valid JSON" in msg


def test_keyframes_out_of_time_order(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["camera"]["position"] = {"keys": [{"time": 0, "value": [0, 0, 500]}, {"time": 2, "value": [0, 0, 600]},
                                          {"time": 1.5, "value": [0, 0, 700]}]}
    doc["objects"][0]["scale"] = {"keys": [{"time": 1, "value": 1}, {"time": 1, "value": 2}]}
    found = problems_of(write_scene_doc, doc)
    assert found == [
        ("/camera/position/keys/2/time",
         "time 1.5 is not after the previous key's time 2: keys must be in increasing time order"),
        ("/objects/0/scale/keys/1/time",
         "time 1 is not after the previous key's time 1: keys must be in increasing time order"),
    ]


def test_easing_on_the_last_key(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["camera"]["position"] = {"keys": [{"time": 0, "value": [0, 0, 500]},
                                          {"time": 1, "value": [0, 0, 600], "easing": "out"}]}
    assert one_problem(write_scene_doc, doc) == (
        "/camera/position/keys/1/easing",
        "the last key starts no segment: a key's easing shapes the way to the next key")


@pytest.mark.parametrize(("scale", "pointer"), [(0, "/objects/0/scale"), (-2, "/objects/0/scale"),
                                                ({"keys": [{"time": 0, "value": 1}, {"time": 1, "value": 0}]},
                                                 "/objects/0/scale/keys/1/value")])
def test_zero_or_negative_scale(write_scene_doc: Callable, scene_doc: Callable, scale: Any, pointer: str) -> None:
    doc = scene_doc()
    doc["objects"][0]["scale"] = scale
    ptr, msg = one_problem(write_scene_doc, doc)
    assert ptr == pointer and msg.endswith("a scale must be greater than 0")


def test_a_camera_looking_at_its_own_position(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["camera"]["look_at"] = [0, 0, 500]
    assert one_problem(write_scene_doc, doc) == (
        "/camera/look_at",
        "at time 0 s the camera looks at its own position (0, 0, 500): it has no direction to look in")


def test_a_camera_inside_an_object(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["camera"]["position"] = [0, 0, 30]  # the ball's bounding radius is 55, to the tip of its nose
    assert one_problem(write_scene_doc, doc) == (
        "/camera/position", "at time 0 s the camera is 30 from object 'ball' (/objects/0), inside its bounding radius "
                            "55 (scale 1 × model radius 55): keep the camera farther away")


def test_fov_out_of_range(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["camera"]["fov"] = 180
    assert one_problem(write_scene_doc, doc) == ("/camera/fov", "180 is out of range (exclusiveMaximum 180)")


@pytest.mark.parametrize(("change", "expected"), [
    ({"orientation": [0, 0, 0]},
     ("/camera", "the camera is aimed twice: give either 'look_at' or 'orientation', not both")),
    ({"look_at": None, "roll": 5}, ("/camera/roll", "'roll' turns a look-at camera's image")),
    ({"projection": "orthographic"}, ("/camera/fov", "an orthographic camera has no field of view")),
    ({"ortho_height": 100}, ("/camera/ortho_height", "a perspective camera has no 'ortho_height'")),
])
def test_camera_rules(write_scene_doc: Callable, scene_doc: Callable, change: Doc, expected: tuple[str, str]) -> None:
    doc = scene_doc()
    for k, v in change.items():
        if v is None:
            del doc["camera"][k]
        else:
            doc["camera"][k] = v
    ptr, msg = one_problem(write_scene_doc, doc)
    assert ptr == expected[0] and msg.startswith(expected[1])


def test_object_ids(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["camera"]["position"] = [0, 0, 900]
    doc["objects"] += [{"id": "ball", "model": "ball.json", "position": [200, 0, 0]},
                       {"id": "a/b", "model": "ball.json", "position": [-200, 0, 0]}]
    found = problems_of(write_scene_doc, doc)
    assert ("/objects/2/id", "object id 'a/b' contains '/': drawable ids are '<object id>/<stroke id>', so an "
                             "object id has no '/'") in found
    doc["objects"][2]["id"] = "c"
    assert one_problem(write_scene_doc, doc) == ("/objects/1/id", "object id 'ball' is already used by /objects/0")


def test_a_bad_background(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["output"]["background"] = "not-a-colour"
    ptr, msg = one_problem(write_scene_doc, doc)
    assert ptr == "/output/background" and "not-a-colour" in msg


def test_output_size_and_fps_ranges(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["output"].update({"width": 0, "height": 10.5, "fps": 0})
    found = problems_of(write_scene_doc, doc)
    assert ("/output/width", "0 is out of range (minimum 1)") in found
    assert ("/output/height", "expected integer, found number 10.5") in found
    assert ("/output/fps", "0 is out of range (exclusiveMinimum 0)") in found


def test_validate_lists_problems_and_reads_nothing_wrong_as_valid(write_scene_doc: Callable, scene_doc: Callable,
                                                                  tmp_path: Path) -> None:
    assert validate_scene(write_scene_doc(scene_doc())) == []
    doc = scene_doc()
    doc["objects"][0]["scale"] = -1
    assert validate_scene(write_scene_doc(doc)) == [("/objects/0/scale", "scale -1: a scale must be greater than 0")]
    assert validate_scene(tmp_path / "none.json")[0][0] == ""


def test_check_document_needs_no_files(scene_doc: Callable) -> None:
    assert check_document(scene_doc()) == []


def test_the_message_names_the_file_and_every_problem(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["objects"][0]["scale"] = 0
    doc["camera"]["fov"] = -3
    with pytest.raises(SceneError) as err:
        load_scene(write_scene_doc(doc))
    text = str(err.value)
    assert text.count("scene.json: ") == 2 and "/camera/fov: -3 is out of range" in text
    assert isinstance(err.value, Exception) and isinstance(load_scene(write_scene_doc(scene_doc())), Scene)
