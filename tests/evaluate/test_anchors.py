"""Anchor positions (Rivers §5.2): the 3D point nearest to the key views' lines, minimum norm if free."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from twofold.evaluate.anchors import anchor_from_views, normal_equations, solve_anchors
from twofold.evaluate.views import rotation


def centres_of(point: np.ndarray, views: np.ndarray) -> np.ndarray:
    """The exact image of ``point`` in each view: (K, 2)."""
    return np.einsum("kab,b->ka", rotation(views[:, 0], views[:, 1])[:, :2, :], point)


def random_views(rng: np.random.Generator, k: int) -> np.ndarray:
    return np.c_[rng.uniform(-180, 180, k), rng.uniform(-90, 90, k)]


@pytest.mark.parametrize("k", [2, 3, 5])
def test_recovers_a_point_from_exact_projections(rng: np.random.Generator, k: int) -> None:
    for _ in range(20):
        point = rng.uniform(-200, 200, 3)
        views = random_views(rng, k)
        np.testing.assert_allclose(anchor_from_views(views, centres_of(point, views)), point, atol=1e-6)


def test_recovers_the_front_side_top_point() -> None:
    point = np.array([12.0, -30.0, 45.0])
    views = np.array([[0.0, 0.0], [90.0, 0.0], [0.0, -90.0]])
    centres = centres_of(point, views)
    np.testing.assert_allclose(centres, [[12, -30], [45, -30], [12, 45]], atol=1e-12)
    np.testing.assert_allclose(anchor_from_views(views, centres), point, atol=1e-9)


def test_least_squares_for_disagreeing_views() -> None:
    # front says x = 10, y = 0; side says z = 20, y = 6: y is the mean, 3
    views = np.array([[0.0, 0.0], [90.0, 0.0]])
    np.testing.assert_allclose(anchor_from_views(views, np.array([[10.0, 0.0], [20.0, 6.0]])), [10, 3, 20],
                               atol=1e-9)


@pytest.mark.parametrize("yaw, pitch", [(0, 0), (90, 0), (37, -20), (0, -90), (-120, 65)])
def test_a_single_view_gives_the_minimum_norm_point(yaw: float, pitch: float) -> None:
    centre = np.array([25.0, -40.0])
    a = anchor_from_views(np.array([[yaw, pitch]]), centre[None])
    r = rotation(yaw, pitch)
    projected = r @ a
    np.testing.assert_allclose(projected[:2], centre, atol=1e-9)
    assert projected[2] == pytest.approx(0.0, abs=1e-9)  # depth 0 in its view
    assert np.linalg.norm(a) == pytest.approx(np.linalg.norm(centre))


def test_views_about_the_vertical_axis_at_a_pole_leave_y_free() -> None:
    """All pole views look along y: they fix x and z only, and y is taken as 0 (minimum norm)."""
    point = np.array([30.0, 55.0, -20.0])
    views = np.array([[0.0, -90.0], [45.0, -90.0], [135.0, -90.0], [10.0, 90.0]])
    a = anchor_from_views(views, centres_of(point, views))
    assert np.all(np.isfinite(a))
    np.testing.assert_allclose(a, [30.0, 0.0, -20.0], atol=1e-9)


def test_front_and_back_views_leave_depth_free() -> None:
    point = np.array([10.0, -5.0, 70.0])
    views = np.array([[0.0, 0.0], [180.0, 0.0]])
    a = anchor_from_views(views, centres_of(point, views))
    np.testing.assert_allclose(a, [10.0, -5.0, 0.0], atol=1e-9)


def test_the_same_view_twice_is_like_one_view() -> None:
    views = np.array([[30.0, 10.0], [30.0, 10.0], [390.0, 10.0]])
    centres = np.array([[5.0, 6.0]] * 3)
    np.testing.assert_allclose(anchor_from_views(views, centres), anchor_from_views(views[:1], centres[:1]),
                               atol=1e-9)


def test_solve_anchors_batch_equals_one_by_one(rng: np.random.Generator) -> None:
    ms, bs, singles = [], [], []
    for k in (1, 2, 3, 5, 2, 4):
        views = random_views(rng, k)
        if k == 2:
            views[1] = views[0] + [180.0, 0.0]
            views[1, 1] = -views[0, 1]  # the reverse view: the same line, a degenerate problem
        centres = rng.uniform(-100, 100, (k, 2))
        m, b = normal_equations(views, centres)
        ms.append(m)
        bs.append(b)
        singles.append(anchor_from_views(views, centres))
    batch = solve_anchors(np.array(ms), np.array(bs))
    assert batch.shape == (6, 3)
    np.testing.assert_allclose(batch, np.array(singles), atol=1e-9)


def test_solve_anchors_of_nothing() -> None:
    assert solve_anchors(np.zeros((0, 3, 3)), np.zeros((0, 3))).shape == (0, 3)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(st.floats(-180, 180), st.floats(-90, 90)), min_size=1, max_size=6),
       st.tuples(*[st.floats(-300, 300)] * 3))
def test_the_anchor_is_optimal_and_minimal(views: list, point: tuple) -> None:
    """Exact projections: the anchor reproduces them; of all such points it has the least norm."""
    v = np.array(views, dtype=float)
    centres = centres_of(np.array(point), v)
    a = anchor_from_views(v, centres)
    np.testing.assert_allclose(centres_of(a, v), centres, atol=1e-6)
    assert np.linalg.norm(a) <= np.linalg.norm(point) + 1e-6
