"""The bundled house (after Di Fiore et al. 2001, Fig. 5) and its fly-by scene (Fig. 6)."""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
import json
from pathlib import Path

import numpy as np
import pytest

import twofold
from twofold.evaluate.pose import evaluator_for
from twofold.io.jsonfile import document_from_model
from twofold.model.core import Model
from twofold.samples import SAMPLES, sample_path
from twofold.scene import Scene, SceneRenderer, load_scene, render_scene_frames, scene_sample_path

ROOT = Path(__file__).resolve().parents[2]
KEY_VIEWS = [(45.0, -30.0), (0.0, 0.0), (45.0, 0.0), (0.0, -30.0), (90.0, 0.0), (90.0, -30.0)]


@pytest.fixture(scope="module")
def house() -> Model:
    return twofold.load(sample_path("house"))


@pytest.fixture(scope="module")
def flyby() -> Scene:
    return load_scene(scene_sample_path("house-flyby"))


def test_the_house_is_a_bundled_sample_of_ten_strokes_without_warnings(house: Model) -> None:
    assert "house" in SAMPLES
    assert len(house.strokes) == 10
    assert {"wall_front", "wall_side", "door", "window_l", "roof_left", "chimney"} <= {s.id for s in house.strokes}
    assert evaluator_for(house).warnings == []
    assert {k.view for s in house.strokes for k in s.keys} == set(KEY_VIEWS)


def test_the_sample_file_is_what_the_authoring_script_makes(house: Model, same_json: Callable[..., list[str]]) -> None:
    spec = importlib.util.spec_from_file_location("make_house", ROOT / "tools" / "make_house.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    made = json.loads(json.dumps(document_from_model(module.house_model())))
    assert same_json(made, json.loads(sample_path("house").read_text())) == []


@pytest.mark.parametrize("view", KEY_VIEWS)
def test_each_key_view_shows_its_drawings(house: Model, view: tuple[float, float]) -> None:
    frame = house.pose(*view)
    centre = np.array([house.canvas.width / 2, house.canvas.height / 2])
    for d in frame.drawables:
        (key,) = [k for k in house.stroke(d.stroke_id).keys if k.view == view]
        # the drawing, placed at its group's anchor: equal up to one shift for the whole stroke
        shift = (d.points - centre - key.points).mean(axis=0)
        assert np.allclose(d.points - centre - shift, key.points, atol=1e-6), d.stroke_id
        assert np.linalg.norm(shift) < 3.0


def test_openings_are_always_on_their_walls_and_the_roof_above_the_walls(house: Model) -> None:
    for yaw in range(0, 91, 15):
        for pitch in (0, -10, -20, -30):
            order = house.pose(yaw, pitch).order
            for hole, wall in (("door", "wall_front"), ("window_l", "wall_front"), ("window_side", "wall_side")):
                assert order.index(hole) > order.index(wall)
            walls_top = max(order.index("wall_front"), order.index("wall_side"))
            assert order.index("roof_left") > walls_top and order.index("roof_edge") > walls_top


def test_the_flyby_moves_the_camera_sideways_then_up_then_down(flyby: Scene) -> None:
    renderer = SceneRenderer(flyby)
    views = [renderer.views(i / flyby.fps)[0][0] for i in range(flyby.frame_count())]
    yaw = np.array([v.yaw_deg for v in views])
    pitch = np.array([v.pitch_deg for v in views])
    assert flyby.frame_count() == 120 and flyby.length == 5.0
    assert yaw[0] == pytest.approx(43.0, abs=1.0) and yaw[-1] == pytest.approx(0.0, abs=0.5)
    assert np.all(np.diff(yaw) <= 1e-9)  # sideways: turning steadily toward the front
    top = int(np.argmin(pitch))
    assert pitch[top] == pytest.approx(-29.5, abs=0.5) and 60 < top < 90  # up, at about 3.2 s ...
    assert pitch[0] > -3.0 and pitch[-1] > -3.0  # ... from and back to the level
    # always inside the views the house is drawn for, looking at its middle
    assert np.all((yaw >= -0.5) & (yaw <= 90.0) & (pitch >= -30.0) & (pitch <= 0.0))
    assert all(np.allclose(v.screen_xy, (320.0, 240.0)) for v in views)


def test_the_house_turns_smoothly_in_the_flyby_without_popping(flyby: Scene) -> None:
    previous: dict[str, np.ndarray] | None = None
    worst = 0.0
    for frame in render_scene_frames(flyby):
        assert frame.warnings == ()
        points = {d.stroke_id: d.points for d in frame.drawables}
        if previous is not None:
            shared = [k for k in points if k in previous]
            # only the right roof slope comes and goes (where it turns edge-on), nothing else
            assert set(points) ^ set(previous) <= {"house/roof_right"}
            worst = max(worst, max(float(np.abs(points[k] - previous[k]).max()) for k in shared))
        previous = points
    assert worst < 4.0  # pixels per frame at 640 x 480: no jumps
