"""Derived key views (Rivers §5.3): reverse, symmetric and pole keys, and their priority."""

from __future__ import annotations

import math

import numpy as np
import pytest

from twofold.evaluate.correspondence import signed_area
from twofold.evaluate.derived import POLE_COPY_STEP_DEG, effective_keys
from twofold.evaluate.views import rot2, view_key
from twofold.model.core import DeriveSwitches, KeyDrawing, Stroke

MIRROR_X = np.array([-1.0, 1.0])
LATTICE = [-180.0 + POLE_COPY_STEP_DEG * i for i in range(int(360 / POLE_COPY_STEP_DEG))]
NO_DERIVED = DeriveSwitches(reverse=False, poles=False, symmetric=False)
REVERSE_ONLY = DeriveSwitches(reverse=True, poles=False, symmetric=False)


@pytest.fixture
def blob() -> np.ndarray:
    """An asymmetric closed shape (no mirror or rotation symmetry), 7 handles, clockwise on screen."""
    t = 2 * np.pi * np.arange(7) / 7
    r = 40 + 12 * np.cos(t) + 7 * np.sin(2 * t)
    return np.c_[15 + r * np.sin(t), -5 - 0.8 * r * np.cos(t)]


def by_view(keys: list) -> dict[tuple[float, float], list]:
    out: dict[tuple[float, float], list] = {}
    for k in keys:
        out.setdefault(k.view, []).append(k)
    return out


def only(keys: list, yaw: float, pitch: float):  # noqa: ANN202
    found = by_view(keys).get(view_key(yaw, pitch), [])
    assert len(found) == 1, f"expected one key at ({yaw}, {pitch}), found {len(found)}"
    return found[0]


def test_switches_off_give_only_the_drawn_keys(blob: np.ndarray) -> None:
    s = Stroke("s", (KeyDrawing(30, 20, blob), KeyDrawing(0, -90, blob * 0.5)), derive=NO_DERIVED)
    keys = effective_keys(s)
    assert [k.source for k in keys] == ["drawn", "drawn"]
    assert [k.view for k in keys] == [(30.0, 20.0), (0.0, -90.0)]
    np.testing.assert_array_equal(keys[0].points, blob)


def test_reverse_key_is_the_mirror_at_yaw_plus_180_and_minus_pitch(blob: np.ndarray, same_point_set) -> None:
    s = Stroke("s", (KeyDrawing(30, 20, blob),), derive=REVERSE_ONLY)
    keys = effective_keys(s)
    assert len(keys) == 2
    rev = only(keys, -150, -20)
    assert rev.source == "reverse" and rev.drawn_index == 0
    same_point_set(rev.points, blob * MIRROR_X)


@pytest.mark.parametrize("yaw, pitch, rev_yaw", [(120, 0, -60), (-100, 45, 80), (180, -30, 0), (0, 10, 180)])
def test_reverse_views_wrap_yaw(blob: np.ndarray, same_point_set, yaw: float, pitch: float, rev_yaw: float) -> None:
    keys = effective_keys(Stroke("s", (KeyDrawing(yaw, pitch, blob),), derive=REVERSE_ONLY))
    rev = only(keys, rev_yaw, -pitch)
    assert -180.0 < rev.yaw_deg <= 180.0
    same_point_set(rev.points, blob * MIRROR_X)


def test_reverse_key_keeps_the_time_of_its_source(blob: np.ndarray) -> None:
    s = Stroke("s", (KeyDrawing(0, 0, blob), KeyDrawing(0, 0, blob * 1.2, time=5.0)), derive=REVERSE_ONLY)
    times = sorted(k.time for k in by_view(effective_keys(s))[view_key(180, 0)])
    assert times == [0.0, 5.0]


def test_symmetric_key_mirrors_yaw(blob: np.ndarray, same_point_set) -> None:
    s = Stroke("s", (KeyDrawing(30, 10, blob),), derive=DeriveSwitches(reverse=False, poles=False, symmetric=True))
    keys = effective_keys(s)
    assert len(keys) == 2
    sym = only(keys, -30, 10)
    assert sym.source == "symmetric"
    same_point_set(sym.points, blob * MIRROR_X)


def test_symmetric_and_reverse_together_fill_four_views(blob: np.ndarray, same_point_set) -> None:
    s = Stroke("s", (KeyDrawing(30, 0, blob),), derive=DeriveSwitches(reverse=True, poles=False, symmetric=True))
    keys = effective_keys(s)
    assert sorted(k.view for k in keys) == sorted([(30.0, 0.0), (-30.0, 0.0), (-150.0, 0.0), (150.0, 0.0)])
    same_point_set(only(keys, -30, 0).points, blob * MIRROR_X)
    same_point_set(only(keys, -150, 0).points, blob * MIRROR_X)
    same_point_set(only(keys, 150, 0).points, blob)  # the reverse of the mirror


@pytest.mark.parametrize("yaw, pitch", [(0, 0), (-30, 0), (180, 0), (30, -90)])
def test_symmetric_keys_come_only_from_right_facing_views(blob: np.ndarray, yaw: float, pitch: float) -> None:
    s = Stroke("s", (KeyDrawing(yaw, pitch, blob),), derive=DeriveSwitches(reverse=False, poles=False, symmetric=True))
    assert [k.source for k in effective_keys(s)] == ["drawn"]


def test_pole_copies_every_15_degrees_are_image_rotations(blob: np.ndarray, same_point_set) -> None:
    s = Stroke("s", (KeyDrawing(0, -90, blob),), derive=DeriveSwitches(reverse=False, poles=True))
    keys = effective_keys(s)
    views = by_view(keys)
    assert set(views) == {view_key(y, -90) for y in LATTICE}
    for yaw in LATTICE:
        k = only(keys, yaw, -90)
        # pitch −90: the image at yaw y is the one at yaw 0 turned by −y
        expected = blob @ rot2(math.radians(-yaw)).T
        same_point_set(k.points, expected, atol=1e-9)
        assert k.source == ("drawn" if yaw == 0 else "pole")


def test_pole_copies_at_plus_90_turn_the_other_way(blob: np.ndarray, same_point_set) -> None:
    s = Stroke("s", (KeyDrawing(0, 90, blob),), derive=DeriveSwitches(reverse=False, poles=True))
    for yaw in (15.0, 90.0, -135.0, 180.0):
        same_point_set(only(effective_keys(s), yaw, 90).points, blob @ rot2(math.radians(yaw)).T, atol=1e-9)


def test_pole_key_off_the_lattice_and_its_reverse(blob: np.ndarray, same_point_set) -> None:
    s = Stroke("s", (KeyDrawing(20, -90, blob),))  # default switches: reverse and poles
    keys = effective_keys(s)
    views = set(by_view(keys))
    assert {view_key(y, -90) for y in LATTICE} <= views
    assert {view_key(y, 90) for y in LATTICE} <= views
    assert view_key(20, -90) in views and view_key(-160, 90) in views
    same_point_set(only(keys, 45, -90).points, blob @ rot2(math.radians(-25)).T, atol=1e-9)
    # +90 copies come from the reverse key at (−160, 90), the mirror of the drawing
    same_point_set(only(keys, -160, 90).points, blob * MIRROR_X)
    # at pitch +90 the image at yaw y + d is the one at yaw y turned by +d: (−160) + 85 = −75
    same_point_set(only(keys, -75, 90).points, (blob * MIRROR_X) @ rot2(math.radians(85)).T, atol=1e-9)


def test_each_pole_copy_comes_from_the_nearest_drawn_pole_key(blob: np.ndarray, same_point_set) -> None:
    other = blob * 0.5 + 3.0
    s = Stroke("s", (KeyDrawing(0, -90, blob), KeyDrawing(90, -90, other)), derive=DeriveSwitches(False, True))
    keys = effective_keys(s)
    same_point_set(only(keys, 30, -90).points, blob @ rot2(math.radians(-30)).T, atol=1e-9)
    same_point_set(only(keys, 60, -90).points, other @ rot2(math.radians(30)).T, atol=1e-9)
    same_point_set(only(keys, 90, -90).points, other)
    assert only(keys, 90, -90).source == "drawn"


def test_a_drawn_key_wins_over_a_derived_one_at_the_same_view(blob: np.ndarray, same_point_set) -> None:
    back = blob * 0.7 + np.array([5.0, 2.0])
    s = Stroke("s", (KeyDrawing(0, 0, blob), KeyDrawing(180, 0, back)), derive=REVERSE_ONLY)
    keys = effective_keys(s)
    assert len(keys) == 2
    k = only(keys, 180, 0)
    assert k.source == "drawn" and k.drawn_index == 1
    same_point_set(k.points, back)
    same_point_set(only(keys, 0, 0).points, blob)


def test_a_drawn_key_at_minus_180_wins_over_a_reverse_key_at_180(blob: np.ndarray) -> None:
    s = Stroke("s", (KeyDrawing(0, 0, blob), KeyDrawing(-180, 0, blob * 0.5)), derive=REVERSE_ONLY)
    k = only(effective_keys(s), 180, 0)
    assert k.source == "drawn"


def test_a_drawn_pole_key_wins_over_a_pole_copy(blob: np.ndarray) -> None:
    s = Stroke("s", (KeyDrawing(0, -90, blob), KeyDrawing(45, -90, blob * 0.5)),
               derive=DeriveSwitches(reverse=False, poles=True))
    assert only(effective_keys(s), 45, -90).source == "drawn"


def test_derived_keys_share_the_reference_direction(blob: np.ndarray) -> None:
    """Mirroring reverses a closed curve; derived keys are re-ordered to the reference's direction."""
    s = Stroke("s", (KeyDrawing(30, 0, blob), KeyDrawing(0, -90, blob * 0.8)),
               derive=DeriveSwitches(reverse=True, poles=True, symmetric=True))
    keys = effective_keys(s)
    ref_sign = np.sign(signed_area(blob))
    assert len(keys) > 10
    for k in keys:
        assert k.points.shape == blob.shape
        assert np.sign(signed_area(k.points)) == ref_sign, (k.view, k.source)
        assert -180.0 < k.yaw_deg <= 180.0


def test_effective_keys_do_not_touch_the_drawn_arrays(blob: np.ndarray) -> None:
    s = Stroke("s", (KeyDrawing(30, 0, blob), KeyDrawing(0, -90, blob * 0.8)))
    before = [k.points.copy() for k in s.keys]
    effective_keys(s)
    for k, b in zip(s.keys, before, strict=True):
        np.testing.assert_array_equal(k.points, b)
        assert not k.points.flags.writeable
