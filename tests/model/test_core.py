"""The authored model: frozen values, read-only arrays, equality and defaults."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from twofold.model import ANCHOR_MODES, CURVE_KINDS, SHAPE_BLENDS
from twofold.model.core import Canvas, DeriveSwitches, Group, KeyDrawing, Metadata, Model, Stroke, Style


@pytest.fixture
def key() -> KeyDrawing:
    return KeyDrawing(30.0, -15.0, [[0.0, 0.0], [10.0, 0.0], [5.0, 8.0]], time=2.0, sharp=[True, False, False])


def test_key_arrays_are_read_only(key: KeyDrawing) -> None:
    assert not key.points.flags.writeable and not key.sharp.flags.writeable
    with pytest.raises(ValueError):
        key.points[0, 0] = 99.0
    with pytest.raises(ValueError):
        key.sharp[1] = True
    np.testing.assert_array_equal(key.points[0], [0.0, 0.0])


def test_a_key_copies_its_input() -> None:
    src = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]])
    k = KeyDrawing(0, 0, src)
    src[0, 0] = 42.0
    assert k.points[0, 0] == 0.0
    assert src.flags.writeable  # the caller's array is left alone


def test_key_arrays_have_their_shapes_and_types() -> None:
    k = KeyDrawing(0, 0, [[1, 2], [3, 4], [5, 6]])
    assert k.points.dtype == np.float64 and k.points.shape == (3, 2)
    assert k.sharp.dtype == np.bool_ and k.sharp.shape == (3,)
    flat = KeyDrawing(0, 0, [1, 2, 3, 4])
    assert flat.points.shape == (2, 2)


def test_key_defaults() -> None:
    k = KeyDrawing(90, 0, [[0, 0], [1, 0], [0, 1]])
    assert k.time == 0.0
    np.testing.assert_array_equal(k.sharp, [False, False, False])
    assert k.view == (90.0, 0.0)


def test_key_equality(key: KeyDrawing) -> None:
    same = KeyDrawing(30.0, -15.0, np.array([[0, 0], [10, 0], [5, 8]], dtype=float), 2.0, [True, False, False])
    assert key == same
    assert key != KeyDrawing(30.0, -15.0, key.points, 2.0)  # sharp differs
    assert key != KeyDrawing(30.0, -15.0, key.points, 3.0, key.sharp)  # time
    assert key != KeyDrawing(31.0, -15.0, key.points, 2.0, key.sharp)  # yaw
    assert key != KeyDrawing(30.0, -16.0, key.points, 2.0, key.sharp)  # pitch
    assert key != KeyDrawing(30.0, -15.0, key.points + 1e-12, 2.0, key.sharp)  # points, exactly
    assert key != KeyDrawing(30.0, -15.0, key.points[:2], 2.0, key.sharp[:2])  # shape
    assert key != "not a key"


def test_keys_are_not_hashable(key: KeyDrawing) -> None:
    with pytest.raises(TypeError):
        hash(key)


def test_values_are_frozen(key: KeyDrawing) -> None:
    s = Stroke("s", (key,))
    m = Model((s,))
    for obj, field in ((key, "yaw_deg"), (s, "id"), (m, "strokes"), (Style(), "fill"), (Canvas(), "width"),
                       (Group("g", ("s",)), "strokes"), (DeriveSwitches(), "reverse"), (Metadata(), "name")):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(obj, field, None)


def test_stroke_defaults(key: KeyDrawing) -> None:
    s = Stroke("s", [key])
    assert s.keys == (key,) and isinstance(s.keys, tuple)
    assert s.name is None and s.label == "s"
    assert s.style == Style(fill=None, stroke="#000000", stroke_width=2.0, opacity=1.0)
    assert (s.closed, s.curve, s.anchor) == (True, "spline", "auto")
    assert s.derive == DeriveSwitches(reverse=True, poles=True, symmetric=False)
    assert Stroke("s", [key], name="Jaw").label == "Jaw"


def test_model_defaults_and_lookup(key: KeyDrawing) -> None:
    a, b = Stroke("a", (key,)), Stroke("b", (key,))
    m = Model([a, b], groups=[Group("g", ["a", "b"])])
    assert isinstance(m.strokes, tuple) and isinstance(m.groups, tuple) and isinstance(m.groups[0].strokes, tuple)
    assert m.canvas == Canvas(512.0, 512.0, "#ffffff")
    assert m.metadata == Metadata()
    assert m.shape_blend == "polar"
    assert m.stroke("b") is b
    with pytest.raises(KeyError):
        m.stroke("c")


def test_models_compare_by_value(key: KeyDrawing) -> None:
    def build() -> Model:
        k = KeyDrawing(30.0, -15.0, [[0.0, 0.0], [10.0, 0.0], [5.0, 8.0]], time=2.0, sharp=[True, False, False])
        return Model((Stroke("s", (k,), name="n"),), canvas=Canvas(100.0, 50.0))

    assert build() == build()
    assert build() != dataclasses.replace(build(), shape_blend="linear")


def test_editing_makes_a_new_value(key: KeyDrawing) -> None:
    s = Stroke("s", (key,))
    s2 = dataclasses.replace(s, closed=False)
    assert s.closed and not s2.closed
    assert s2.keys[0] is key


def test_the_vocabularies() -> None:
    assert set(CURVE_KINDS) == {"bezier", "spline", "subdivision"}
    assert set(ANCHOR_MODES) == {"auto", "none"}
    assert set(SHAPE_BLENDS) == {"polar", "linear"}
