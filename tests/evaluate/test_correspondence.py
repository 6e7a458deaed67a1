"""Point correspondence: keys drawn from another start or in the other direction are re-ordered."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from twofold.evaluate.correspondence import DRAWN_KEEP_FACTOR, best_order, normalised, signed_area
from twofold.evaluate.curves import spline_to_bezier
from twofold.evaluate.derived import effective_keys
from twofold.evaluate.views import rot2
from twofold.model.core import DeriveSwitches, KeyDrawing, Stroke

N = 10


@pytest.fixture
def reference(ellipse_points) -> np.ndarray:
    """A 2:1 ellipse, clockwise from the top: no start point or direction fits it but the right one."""
    return ellipse_points(N, 60, 30, 5, -3)


@pytest.fixture
def bezier_reference(ellipse_points) -> np.ndarray:
    """A closed cubic Bézier ellipse of 5 segments (15 control points), lopsided so no shift fits but one."""
    handles = ellipse_points(5, 60, 30) + np.array([[0, 0], [8, 0], [0, 0], [0, 0], [0, 5]])
    return spline_to_bezier(handles, closed=True)


@pytest.fixture
def open_arc() -> np.ndarray:
    x = np.linspace(-40, 40, 6)
    return np.c_[x, 0.01 * x**2 + 0.2 * x]


@pytest.mark.parametrize("drawn", [True, False])
@pytest.mark.parametrize("start", [1, 3, 7])
def test_closed_key_from_another_start_is_rotated_back(ellipse_points, reference, start: int, drawn: bool) -> None:
    key = ellipse_points(N, 60, 30, 5, -3, start=start)
    order = best_order(reference, key, closed=True, step=1, drawn=drawn)
    np.testing.assert_allclose(key[order], reference, atol=1e-9)


@pytest.mark.parametrize("drawn", [True, False])
@pytest.mark.parametrize("start", [0, 2, 5])
def test_closed_key_in_the_other_direction_is_reversed(ellipse_points, reference, start: int, drawn: bool) -> None:
    key = ellipse_points(N, 60, 30, 5, -3, start=-start, clockwise=False)
    assert np.sign(signed_area(key)) != np.sign(signed_area(reference))
    order = best_order(reference, key, closed=True, step=1, drawn=drawn)
    np.testing.assert_allclose(key[order], reference, atol=1e-9)


def test_correspondence_ignores_position_and_size(ellipse_points, reference) -> None:
    key = 2.5 * ellipse_points(N, 60, 30, start=4, clockwise=False) + np.array([300.0, -120.0])
    order = best_order(reference, key, closed=True, step=1, drawn=True)
    np.testing.assert_allclose(normalised(key[order]), normalised(reference), atol=1e-9)


def test_stroke_keys_are_aligned_to_the_first_key(ellipse_points, reference) -> None:
    other = ellipse_points(N, 60, 30, 5, -3, start=-3, clockwise=False) * 1.5
    s = Stroke("s", (KeyDrawing(0, 0, reference), KeyDrawing(90, 0, other)),
               derive=DeriveSwitches(reverse=False, poles=False))
    keys = effective_keys(s)
    np.testing.assert_allclose(keys[1].points, reference * 1.5, atol=1e-9)


@pytest.mark.parametrize("roll", [3, 6, 9, 12])
@pytest.mark.parametrize("reverse", [False, True])
def test_bezier_closed_key_is_recovered(bezier_reference, roll: int, reverse: bool) -> None:
    """A closed Bézier path started at another on-curve point, or traversed backwards, is the same curve."""
    n = len(bezier_reference)
    i = np.arange(n)
    drawn_order = ((roll - i) if reverse else (roll + i)) % n
    key = bezier_reference[drawn_order]
    order = best_order(bezier_reference, key, closed=True, step=3, drawn=True)
    np.testing.assert_allclose(key[order], bezier_reference, atol=1e-9)


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 14), st.booleans(), st.booleans(), st.floats(-math.pi, math.pi))
def test_bezier_closed_curves_only_shift_by_multiples_of_3(roll: int, reverse: bool, drawn: bool,
                                                           turn: float) -> None:
    """Whatever the key looks like, its on-curve points (every third) stay on-curve points."""
    t = 2 * np.pi * np.arange(5) / 5
    handles = np.c_[60 * np.sin(t), -30 * np.cos(t)] + np.array([[0, 0], [8, 0], [0, 0], [0, 0], [0, 5]])
    ref = spline_to_bezier(handles, closed=True)
    n = len(ref)
    i = np.arange(n)
    key = ref[((roll - i) if reverse else (roll + i)) % n] @ rot2(turn).T
    order = best_order(ref, key, closed=True, step=3, drawn=drawn)
    assert sorted(order.tolist()) == list(range(n))
    assert all(int(o) % 3 == 0 for o in order[::3])
    steps = np.diff(np.r_[order, order[:1]]) % n
    assert (steps == 1).all() or (steps == n - 1).all(), "a cyclic shift, possibly reversed"


@pytest.mark.parametrize("drawn", [True, False])
def test_open_stroke_drawn_backwards_is_reversed(open_arc, drawn: bool) -> None:
    key = open_arc[::-1] * 0.8 + 10.0
    order = best_order(open_arc, key, closed=False, step=1, drawn=drawn)
    np.testing.assert_array_equal(order, np.arange(len(key))[::-1])


@pytest.mark.parametrize("drawn", [True, False])
def test_open_stroke_drawn_forwards_keeps_its_order(open_arc, drawn: bool) -> None:
    key = open_arc @ rot2(0.3).T + 4.0
    np.testing.assert_array_equal(best_order(open_arc, key, closed=False, step=1, drawn=drawn), np.arange(len(key)))


def test_open_bezier_reversal_keeps_on_curve_points_on_curve() -> None:
    ref = np.array([[0, 0], [10, -10], [20, -10], [30, 0], [40, 10], [50, 12], [60, 5]], dtype=float)
    order = best_order(ref, ref[::-1], closed=False, step=3, drawn=True)
    np.testing.assert_allclose(ref[::-1][order], ref)
    assert all(int(o) % 3 == 0 for o in order[::3])


def test_a_drawn_key_keeps_its_order_unless_another_fits_clearly_better(ellipse_points) -> None:
    """The artist's correspondence wins over a marginal improvement (DRAWN_KEEP_FACTOR)."""
    ref = ellipse_points(8, 50, 50)
    # turned by 23°: its own order is 23° off, the order shifted by one sample is 22° off
    key = ref @ rot2(math.radians(23.0)).T
    own = ((normalised(key) - normalised(ref)) ** 2).sum()
    shifted = ((normalised(key[np.roll(np.arange(8), 1)]) - normalised(ref)) ** 2).sum()
    assert shifted < own <= DRAWN_KEEP_FACTOR * shifted
    np.testing.assert_array_equal(best_order(ref, key, closed=True, step=1, drawn=True), np.arange(8))
    np.testing.assert_array_equal(best_order(ref, key, closed=True, step=1, drawn=False), np.roll(np.arange(8), 1))
    # turned by 30°, the shifted order fits clearly better: even a drawn key is re-ordered
    key30 = ref @ rot2(math.radians(30.0)).T
    np.testing.assert_array_equal(best_order(ref, key30, closed=True, step=1, drawn=True), np.roll(np.arange(8), 1))


def test_a_key_with_another_point_count_is_left_alone(reference) -> None:
    np.testing.assert_array_equal(best_order(reference, reference[:7], closed=True, step=1, drawn=False),
                                  np.arange(7))
