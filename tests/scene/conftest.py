"""Fixtures for the scene tests: a small model file, scene documents built as dicts, and scenes in code.

The ball model is a circle of radius 50 drawn in the front and side views with a nose in front of it (its
tip 55 from the origin: the bounding radius); the nose shows which way it faces.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from twofold.model.core import Canvas, KeyDrawing, Metadata, Model, Stroke, Style
from twofold.scene.document import Camera, Output, Scene, SceneObject
from twofold.scene.keyframes import Track

BALL_RADIUS = 50.0


def ball_model() -> Model:
    """A ball of radius 50 with a nose 10 wide at (0, 0, 50): front (0°, 0°) and side (90°, 0°) keys."""
    r = BALL_RADIUS
    ball = Stroke("ball", (KeyDrawing(0, 0, [[0, -r], [r, 0], [0, r], [-r, 0]]),
                           KeyDrawing(90, 0, [[0, -r], [r, 0], [0, r], [-r, 0]])),
                  style=Style(fill="#ee5533", stroke="#222222", stroke_width=3.0))
    nose = Stroke("nose", (KeyDrawing(0, 0, [[0, -5], [5, 0], [0, 5], [-5, 0]]),
                           KeyDrawing(90, 0, [[r, -5], [r + 5, 0], [r, 5], [r - 5, 0]])),
                  style=Style(fill="#3355ee"))
    return Model((ball, nose), canvas=Canvas(200, 200, "#ffffff"), metadata=Metadata(name="ball"))


@pytest.fixture
def ball() -> Model:
    return ball_model()


@pytest.fixture
def ball_file(tmp_path: Path) -> Path:
    import twofold

    path = tmp_path / "ball.json"
    twofold.save(ball_model(), path)
    return path


def base_document() -> dict[str, Any]:
    """A valid scene: a perspective camera 500 in front of one ball (``ball.json``), looking at it, 1 s."""
    return {
        "format": "twofold-scene",
        "version": 1,
        "output": {"width": 160, "height": 120, "background": "#ffffff", "fps": 10},
        "duration": 1,
        "camera": {"projection": "perspective", "fov": 40, "position": [0, 0, 500], "look_at": [0, 0, 0]},
        "objects": [{"id": "ball", "model": "ball.json"}],
    }


@pytest.fixture
def scene_doc() -> Callable[[], dict[str, Any]]:
    """A fresh `base_document` per call, to change and write."""
    return base_document


@pytest.fixture
def write_scene_doc(tmp_path: Path, ball_file: Path) -> Callable[[Any], Path]:
    """Write a scene document (a dict, or raw text) beside ``ball.json``; returns its path."""
    def write(doc: Any, name: str = "scene.json") -> Path:
        path = tmp_path / name
        path.write_text(doc if isinstance(doc, str) else json.dumps(doc), encoding="utf-8")
        return path
    return write


def make_scene(objects: list[tuple[str, tuple[float, float, float], tuple[float, float, float], float]],
               camera: Camera, model: Model | None = None, size: tuple[int, int] = (160, 120),
               duration: float | None = 1.0) -> Scene:
    """A scene in code: objects as (id, position, orientation, scale), all the ball model."""
    m = model or ball_model()
    objs = tuple(SceneObject(oid, m, "ball.json", Track.constant(pos), Track.constant(ori), Track.constant(s))
                 for oid, pos, ori, s in objects)
    return Scene(camera, objs, Output(size[0], size[1], "#ffffff", 10.0), duration)


@pytest.fixture
def scene_of() -> Callable[..., Scene]:
    """`make_scene` as a fixture."""
    return make_scene


def look_from(position: tuple[float, float, float], target: tuple[float, float, float] = (0.0, 0.0, 0.0),
              projection: str = "perspective", **kw: Any) -> Camera:
    """A look-at camera, constant."""
    extra = {k: Track.constant(v) for k, v in kw.items()}
    return Camera(Track.constant(position), look_at=Track.constant(target),
                  projection=projection, **extra)  # type: ignore[arg-type]


@pytest.fixture
def camera_at() -> Callable[..., Camera]:
    """`look_from` as a fixture: ``camera_at(position, target=(0, 0, 0), projection=..., fov=..., roll=...)``."""
    return look_from
