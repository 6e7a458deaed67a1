"""Curve kinds as cubic Bézier control polygons: Catmull–Rom splines, sharp handles, layouts."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from twofold.evaluate.curves import (
    bezier_point_count_ok,
    min_spline_points,
    spline_bezier_layout,
    spline_to_bezier,
    to_bezier,
)

handles = st.integers(3, 9).flatmap(
    lambda n: st.lists(st.tuples(st.floats(-100, 100), st.floats(-100, 100)), min_size=n, max_size=n)).map(np.array)


@pytest.mark.parametrize("n, closed, ok", [(3, True, True), (6, True, True), (4, True, False), (0, True, False),
                                           (4, False, True), (7, False, True), (3, False, False), (1, False, False)])
def test_bezier_point_counts(n: int, closed: bool, ok: bool) -> None:
    assert bezier_point_count_ok(n, closed) is ok


def test_minimum_spline_points() -> None:
    assert min_spline_points(True) == 3 and min_spline_points(False) == 2


@settings(max_examples=50, deadline=None)
@given(handles, st.booleans())
def test_spline_passes_through_its_handles(pts: np.ndarray, closed: bool) -> None:
    out = spline_to_bezier(pts, closed)
    n = len(pts)
    assert out.shape == ((3 * n, 2) if closed else (3 * n - 2, 2))
    assert bezier_point_count_ok(len(out), closed)
    np.testing.assert_allclose(out[::3], pts)


@settings(max_examples=50, deadline=None)
@given(handles, st.booleans(), st.floats(-3, 3), st.floats(-50, 50), st.floats(-50, 50))
def test_spline_conversion_commutes_with_rotation_and_translation(pts: np.ndarray, closed: bool, turn: float,
                                                                  dx: float, dy: float) -> None:
    """Posing converts de-rotated shapes once and turns them later: this must be the same."""
    c, s = np.cos(turn), np.sin(turn)
    m = np.array([[c, -s], [s, c]])
    moved = pts @ m.T + [dx, dy]
    np.testing.assert_allclose(spline_to_bezier(moved, closed), spline_to_bezier(pts, closed) @ m.T + [dx, dy],
                               atol=1e-9)


def test_catmull_rom_tangents() -> None:
    pts = np.array([[0.0, 0.0], [30.0, 0.0], [30.0, 30.0], [0.0, 30.0]])
    out = spline_to_bezier(pts, closed=True)
    # segment 0 runs from handle 0 to 1: C1 = P0 + (P1 − P3)/6, C2 = P1 − (P2 − P0)/6
    np.testing.assert_allclose(out[1], pts[0] + (pts[1] - pts[3]) / 6)
    np.testing.assert_allclose(out[2], pts[1] - (pts[2] - pts[0]) / 6)
    np.testing.assert_allclose(out[3], pts[1])


def test_open_spline_ends_use_one_sided_tangents() -> None:
    pts = np.array([[0.0, 0.0], [30.0, 0.0], [60.0, 0.0]])
    out = spline_to_bezier(pts, closed=False)
    np.testing.assert_allclose(out, np.c_[np.arange(0.0, 61.0, 10.0), np.zeros(7)], atol=1e-12)


def test_sharp_handles_make_corners() -> None:
    pts = np.array([[0.0, 0.0], [30.0, 0.0], [30.0, 30.0]])
    out = spline_to_bezier(pts, closed=True, sharpness=np.ones(3))
    for i in range(3):
        np.testing.assert_allclose(out[3 * i + 1], pts[i])
        np.testing.assert_allclose(out[3 * i + 2], pts[(i + 1) % 3])
    half = spline_to_bezier(pts, closed=True, sharpness=np.full(3, 0.5))
    smooth = spline_to_bezier(pts, closed=True)
    np.testing.assert_allclose(half[1] - pts[0], (smooth[1] - pts[0]) / 2)


def test_layout_of_a_closed_spline() -> None:
    handle, role = spline_bezier_layout(3, closed=True)
    assert handle.tolist() == [0, 0, 1, 1, 1, 2, 2, 2, 0]
    assert role.tolist() == [0, 1, 2, 0, 1, 2, 0, 1, 2]


def test_stacks_of_shapes_convert_at_once(rng: np.random.Generator) -> None:
    pts = rng.normal(size=(2, 3, 5, 2))
    sharp = rng.uniform(size=(2, 3, 5))
    out = spline_to_bezier(pts, closed=True, sharpness=sharp)
    assert out.shape == (2, 3, 15, 2)
    np.testing.assert_allclose(out[1, 2], spline_to_bezier(pts[1, 2], True, sharp[1, 2]))


def test_bezier_points_pass_through() -> None:
    pts = np.arange(12.0).reshape(6, 2)
    np.testing.assert_array_equal(to_bezier(pts, "bezier", True), pts)
    np.testing.assert_allclose(to_bezier(pts[:3], "spline", True), spline_to_bezier(pts[:3], True))
