"""Shared fixtures: seeded randomness, a hypothesis profile, and small models built in code.

Models here are made the way an artist would make them: a 3D anchor and a shape per stroke, drawn
(projected) in the front, side and top views. Keys made this way have a consistent anchor, so posing
at a drawn view must give back the drawing exactly.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

from twofold.evaluate.views import rotation
from twofold.model.core import Canvas, DeriveSwitches, Group, KeyDrawing, Metadata, Model, Stroke, Style

# every run draws the same examples: a failure seen once is seen again
settings.register_profile(
    "twofold", max_examples=50, deadline=None, derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("TWOFOLD_HYPOTHESIS_PROFILE", "twofold"))

SEED = 20100725  # SIGGRAPH 2010


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator: each test that asks gets the same numbers on every run."""
    return np.random.default_rng(SEED)


def ellipse(n: int, rx: float, ry: float, cx: float = 0.0, cy: float = 0.0, start: int = 0,
            clockwise: bool = True) -> np.ndarray:
    """``n`` points on an axis-aligned ellipse: (n, 2).

    Point 0 is the top (y down: smallest y) when ``start`` is 0; ``start`` moves the first point by that
    many samples along the drawing direction. ``clockwise`` is as seen on screen (y down).
    """
    t = 2.0 * np.pi * (np.arange(n) + start) / n
    if not clockwise:
        t = -t
    return np.c_[cx + rx * np.sin(t), cy - ry * np.cos(t)]


def project(point_xyz: Sequence[float], yaw: float, pitch: float) -> np.ndarray:
    """The image (x, y) of a 3D point in the view (yaw°, pitch°): (2,)."""
    return (rotation(yaw, pitch) @ np.asarray(point_xyz, dtype=float))[:2]


def drawn_stroke(stroke_id: str, anchor_xyz: Sequence[float],
                 shapes: dict[tuple[float, float], np.ndarray], **kwargs: object) -> Stroke:
    """A stroke whose key in each view is ``shape`` centred on the projection of ``anchor_xyz``."""
    keys = []
    for (yaw, pitch), shape in shapes.items():
        shape = np.asarray(shape, dtype=float)
        keys.append(KeyDrawing(yaw, pitch, shape - shape.mean(axis=0) + project(anchor_xyz, yaw, pitch)))
    return Stroke(stroke_id, tuple(keys), **kwargs)  # type: ignore[arg-type]


FRONT, SIDE, TOP = (0.0, 0.0), (90.0, 0.0), (0.0, -90.0)


@pytest.fixture
def ellipse_points() -> Callable[..., np.ndarray]:
    """`ellipse` as a fixture: ``ellipse_points(n, rx, ry, cx=0, cy=0, start=0, clockwise=True)``."""
    return ellipse


@pytest.fixture
def project_point() -> Callable[[Sequence[float], float, float], np.ndarray]:
    """`project` as a fixture: ``project_point(xyz, yaw, pitch) -> (x, y)``."""
    return project


@pytest.fixture
def make_drawn_stroke() -> Callable[..., Stroke]:
    """`drawn_stroke` as a fixture: ``make_drawn_stroke(id, anchor_xyz, {view: shape}, **stroke_fields)``."""
    return drawn_stroke


@pytest.fixture
def head_model() -> Model:
    """An ellipse head with two ears and a nose, drawn in the front, side and top views.

    head: anchor at the origin; 60 × 70 in front, 55 deep, so 55 × 70 from the side and 60 × 55 from the top.
    ears: anchors at (±70, −50, 0). nose: anchor at (0, 10, 62), in front of the head.
    All strokes are closed splines of 12 handles drawn clockwise from their top.
    """
    head = drawn_stroke("head", (0.0, 0.0, 0.0), {
        FRONT: ellipse(12, 60, 70), SIDE: ellipse(12, 55, 70), TOP: ellipse(12, 60, 55)},
        name="Head", style=Style(fill="#ffe0c0"))
    ears = [
        drawn_stroke(sid, (sx * 70.0, -50.0, 0.0), {
            FRONT: ellipse(12, 12, 20), SIDE: ellipse(12, 16, 20), TOP: ellipse(12, 12, 8)})
        for sid, sx in (("ear_left", -1.0), ("ear_right", 1.0))
    ]
    nose = drawn_stroke("nose", (0.0, 10.0, 62.0), {
        FRONT: ellipse(12, 8, 8), SIDE: ellipse(12, 10, 8), TOP: ellipse(12, 8, 10)})
    return Model((ears[0], head, ears[1], nose), canvas=Canvas(512.0, 512.0, "#ffffff"),
                 metadata=Metadata(name="head"))


@pytest.fixture
def small_model() -> Model:
    """A small model using every field of the format: two strokes, a group, canvas and metadata."""
    a = Stroke(
        "a", (KeyDrawing(0.0, 0.0, ellipse(4, 20, 30)), KeyDrawing(90.0, 0.0, ellipse(4, 25, 30), time=0.0),
              KeyDrawing(0.0, 0.0, ellipse(4, 22, 33), time=10.0, sharp=[True, False, False, True])),
        name="body", style=Style(fill="#ff0000", stroke=None, stroke_width=1.5, opacity=0.5),
        closed=True, curve="spline", anchor="auto", derive=DeriveSwitches(reverse=False, poles=True, symmetric=True))
    b = Stroke(
        "b", (KeyDrawing(-45.5, 30.25, [[0, 0], [10, 0], [10, 10], [0, 10]]),
              KeyDrawing(180.0, -90.0, [[1, 0], [11, 0], [11, 10], [1, 10.5]])),
        closed=False, curve="bezier", anchor="none")
    return Model((a, b), groups=(Group("g", ("a", "b"), name="all"),),
                 canvas=Canvas(640.0, 480.0, None),
                 metadata=Metadata(name="small", author="tests", license="CC0", description="every field"),
                 shape_blend="linear")


def _json_differences(a: object, b: object, path: str = "") -> list[str]:
    """Where two JSON values differ, numbers compared to 1e-12 (relative): the last bits of a float
    may change with the numerical libraries' versions."""
    if isinstance(a, bool) or isinstance(b, bool) or not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
        if type(a) is not type(b):
            return [f"{path or '/'}: {a!r} != {b!r}"]
        if isinstance(a, dict) and isinstance(b, dict):
            out = [f"{path}/{k}: only on one side" for k in sorted(set(a) ^ set(b))]
            for k in sorted(set(a) & set(b)):
                out += _json_differences(a[k], b[k], f"{path}/{k}")
            return out
        if isinstance(a, list) and isinstance(b, list):
            if len(a) != len(b):
                return [f"{path or '/'}: {len(a)} items != {len(b)}"]
            return [d for i, (x, y) in enumerate(zip(a, b)) for d in _json_differences(x, y, f"{path}/{i}")]
        return [] if a == b else [f"{path or '/'}: {a!r} != {b!r}"]
    return [] if abs(a - b) <= 1e-12 * max(abs(a), abs(b), 1.0) else [f"{path or '/'}: {a!r} != {b!r}"]


@pytest.fixture
def same_json() -> Callable[[object, object], list[str]]:
    """``same_json(a, b)``: the JSON pointers where two documents differ (numbers to 1e-12), [] if none."""
    return _json_differences
