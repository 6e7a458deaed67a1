"""Timeline rules: checked at every frame of the scene's own rate and at every key time inside it."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from twofold.model.core import Model
from twofold.scene import Camera, SceneError, Track, load_scene
from twofold.scene.checks import bounding_radius, sample_times, timeline_problems

from conftest import look_from, make_scene


def test_bounding_radius_reaches_the_farthest_drawn_point(ball: Model) -> None:
    assert bounding_radius(ball) == pytest.approx(55.0)  # the nose tip in the side view
    assert bounding_radius(Model(())) == 0.0


def test_samples_are_the_frames_and_the_key_times_inside_the_scene() -> None:
    cam = Camera(Track.of([(-1.0, (0, 0, 500)), (0.33, (0, 0, 400)), (5.0, (0, 0, 300))]))
    scene = make_scene([("ball", (0, 0, -400), (0, 0, 0), 1.0)], cam, duration=1.0)
    times = sample_times(scene)
    assert 0.33 in times and -1.0 not in times and 5.0 not in times
    assert np.allclose(times[times != 0.33], np.arange(10) / 10)


def test_a_camera_flying_through_an_object_between_keys(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["camera"] = {"position": {"keys": [{"time": 0, "value": [0, 0, 500]}, {"time": 1, "value": [0, 0, -500]}]},
                     "orientation": [0, 0, 0]}
    with pytest.raises(SceneError) as err:
        load_scene(write_scene_doc(doc))
    (ptr, msg), = err.value.problems
    assert ptr == "/camera/position"
    assert msg.startswith("at time 0.5 s the camera is 0 from object 'ball' (/objects/0), inside its bounding "
                          "radius 55")


def test_a_smooth_scale_that_dips_below_zero_between_keys(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["duration"] = 3
    doc["objects"][0]["scale"] = {"interpolation": "smooth", "keys": [
        {"time": 0, "value": 2}, {"time": 1, "value": 0.05}, {"time": 2, "value": 0.05}, {"time": 3, "value": 2}]}
    with pytest.raises(SceneError) as err:
        load_scene(write_scene_doc(doc))
    (ptr, msg), = err.value.problems
    assert ptr == "/objects/0/scale"
    assert msg.startswith("object 'ball': at time 1.") and "a scale must stay greater than 0" in msg
    doc["objects"][0]["scale"]["interpolation"] = "linear"
    load_scene(write_scene_doc(doc))  # linear never overshoots


def test_a_smooth_fov_that_overshoots(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    doc["duration"] = 3
    doc["camera"]["fov"] = {"interpolation": "smooth", "keys": [
        {"time": 0, "value": 10}, {"time": 1, "value": 170}, {"time": 2, "value": 170}, {"time": 3, "value": 10}]}
    with pytest.raises(SceneError, match=r"/camera/fov: at time 1\.\d+ s the field of view is 1\d\d\.\d+°"):
        load_scene(write_scene_doc(doc))


def test_looking_at_itself_at_a_key_time_between_frames(write_scene_doc: Callable, scene_doc: Callable) -> None:
    doc = scene_doc()
    # at 0.25 s (no frame at 10 fps) the camera's position is the target's
    doc["camera"]["position"] = {"keys": [{"time": 0, "value": [0, -100, 500]}, {"time": 0.25, "value": [0, -100, 300]},
                                          {"time": 1, "value": [0, -100, 500]}]}
    doc["camera"]["look_at"] = {"keys": [{"time": 0, "value": [0, 0, 0]}, {"time": 0.25, "value": [0, -100, 300]},
                                         {"time": 1, "value": [0, 0, 0]}]}
    with pytest.raises(SceneError, match=r"^.*scene.json: /camera/look_at: at time 0.25 s the camera looks at its own"):
        load_scene(write_scene_doc(doc))


def test_a_valid_scene_has_no_timeline_problems() -> None:
    scene = make_scene([("a", (0, 0, 0), (0, 0, 0), 1.0), ("b", (300, 0, -200), (40, 0, 0), 2.0)],
                       look_from((0, -200, 600)))
    assert timeline_problems(scene) == []
