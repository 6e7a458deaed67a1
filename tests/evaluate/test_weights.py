"""Interpolation weights over key views (Rivers §5.1): a partition of unity that reproduces the keys."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from twofold.evaluate.derived import effective_keys
from twofold.evaluate.views import wrap_yaw
from twofold.evaluate.weights import ViewWeights, key_weights
from twofold.model.core import KeyDrawing, Stroke

EPS = 1e-9


def per_key(views: np.ndarray, yaw: float, pitch: float) -> np.ndarray:
    """The weight of each key (K,), summing the corners that name the same key."""
    w, idx = key_weights(views, yaw, pitch)
    out = np.zeros(len(views))
    np.add.at(out, idx, w)
    return out


def check_partition(w: np.ndarray, idx: np.ndarray, n_keys: int) -> None:
    assert w.shape == (3,) and idx.shape == (3,)
    assert np.all(w >= -EPS), w
    assert w.sum() == pytest.approx(1.0, abs=1e-9)
    assert np.all((0 <= idx) & (idx < n_keys))


@pytest.fixture
def three_views() -> np.ndarray:
    """Front, side and top, the views an artist draws first."""
    return np.array([[0.0, 0.0], [90.0, 0.0], [0.0, -90.0]])


@pytest.fixture
def head_views(ellipse_points) -> np.ndarray:
    """All key views of a stroke drawn in front, side and top, with its reverse and pole keys."""
    e = ellipse_points(8, 40, 50)
    s = Stroke("head", (KeyDrawing(0, 0, e), KeyDrawing(90, 0, e), KeyDrawing(0, -90, e)))
    return np.array(sorted({k.view for k in effective_keys(s)}))


def test_one_key_gets_all_the_weight() -> None:
    views = np.array([[30.0, 20.0]])
    for yaw, pitch in [(30, 20), (-150, -20), (0, 90), (179.9, -89)]:
        w = per_key(views, yaw, pitch)
        np.testing.assert_allclose(w, [1.0], atol=1e-12)


def test_two_keys_interpolate_along_their_line() -> None:
    views = np.array([[0.0, 0.0], [90.0, 0.0]])
    np.testing.assert_allclose(per_key(views, 45, 0), [0.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(per_key(views, 22.5, 0), [0.75, 0.25], atol=1e-12)
    # off the line: the nearest point on it
    np.testing.assert_allclose(per_key(views, 45, -40), [0.5, 0.5], atol=1e-12)
    # round the back, yaw wraps: −90 lies between key 1 tiled at −270 and key 0 at 0
    np.testing.assert_allclose(per_key(views, -90, 0), [2 / 3, 1 / 3], atol=1e-12)
    np.testing.assert_allclose(per_key(views, 180, 0), [1 / 3, 2 / 3], atol=1e-12)


def test_collinear_keys_interpolate_between_neighbours() -> None:
    views = np.array([[0.0, 0.0], [45.0, 0.0], [90.0, 0.0]])
    np.testing.assert_allclose(per_key(views, 60, 0), [0.0, 2 / 3, 1 / 3], atol=1e-12)
    np.testing.assert_allclose(per_key(views, 60, 30), [0.0, 2 / 3, 1 / 3], atol=1e-12)
    np.testing.assert_allclose(per_key(views, 135, 0), [1 / 6, 0.0, 5 / 6], atol=1e-12)


def test_two_keys_one_above_the_other_blend_by_pitch() -> None:
    views = np.array([[0.0, 0.0], [0.0, -90.0]])
    for yaw in (0.0, 60.0, -170.0, 180.0):
        np.testing.assert_allclose(per_key(views, yaw, -45), [0.5, 0.5], atol=1e-9)
        np.testing.assert_allclose(per_key(views, yaw, -30), [2 / 3, 1 / 3], atol=1e-9)


def test_each_key_view_gets_weight_one(head_views: np.ndarray) -> None:
    for i, (yaw, pitch) in enumerate(head_views):
        w = per_key(head_views, yaw, pitch)
        assert w[i] == pytest.approx(1.0, abs=1e-9), (yaw, pitch)


def test_key_view_at_yaw_180_is_also_at_minus_180(head_views: np.ndarray) -> None:
    i = int(np.flatnonzero((head_views[:, 0] == 180.0) & (head_views[:, 1] == 0.0))[0])
    assert per_key(head_views, -180.0, 0.0)[i] == pytest.approx(1.0, abs=1e-9)
    assert per_key(head_views, 540.0, 0.0)[i] == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("pitch", [0.0, -10.0, -45.0, -80.0, -89.99, -90.0, 20.0, 60.0, 89.99, 90.0])
def test_weights_are_periodic_in_yaw(head_views: np.ndarray, pitch: float) -> None:
    """Yaw 179.9 and −179.9 are 0.2° apart: nearly the same weights; 180 and −180 exactly the same."""
    np.testing.assert_allclose(per_key(head_views, 180.0, pitch), per_key(head_views, -180.0, pitch), atol=1e-12)
    np.testing.assert_allclose(per_key(head_views, 180.0, pitch), per_key(head_views, -179.999999, pitch),
                               atol=1e-6)
    np.testing.assert_allclose(per_key(head_views, 179.9, pitch), per_key(head_views, -179.9, pitch), atol=0.03)


def test_blended_value_is_continuous_across_the_yaw_seam(head_views: np.ndarray, rng) -> None:
    values = rng.normal(size=(len(head_views), 4))
    for pitch in np.linspace(-90, 90, 19):
        a = per_key(head_views, 179.99, pitch) @ values
        b = per_key(head_views, -179.99, pitch) @ values
        np.testing.assert_allclose(a, b, atol=0.01)


def test_views_outside_the_hull_take_the_nearest_edge() -> None:
    # keys span pitch −45..0: a view below the band takes the pitch-0 edge, above it the pitch −45 edge
    views = np.array([[0.0, 0.0], [90.0, 0.0], [0.0, -45.0], [90.0, -45.0]])
    np.testing.assert_allclose(per_key(views, 45, 30), [0.5, 0.5, 0.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(per_key(views, 45, 90), [0.5, 0.5, 0.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(per_key(views, 45, -80), [0.0, 0.0, 0.5, 0.5], atol=1e-9)
    np.testing.assert_allclose(per_key(views, 0, 60), [1.0, 0.0, 0.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(per_key(views, 67.5, -60), [0.0, 0.0, 0.25, 0.75], atol=1e-9)
    w, idx = key_weights(views, 45, 30)
    assert np.count_nonzero(w > EPS) <= 2


def test_inside_a_triangle_the_weights_are_barycentric(three_views: np.ndarray) -> None:
    # the triangle (0, 0), (90, 0), (0, −90); the view (30, −30) = 1/3·A + 1/3·B + 1/3·C
    np.testing.assert_allclose(per_key(three_views, 30, -30), [1 / 3, 1 / 3, 1 / 3], atol=1e-9)


def test_view_weights_answers_many_sets_at_once(three_views: np.ndarray, head_views: np.ndarray) -> None:
    sets = [three_views, head_views, np.array([[10.0, 10.0]]), np.array([[0.0, 0.0], [90.0, 0.0]])]
    vw = ViewWeights(sets)
    for yaw, pitch in [(30, -30), (179.9, 5), (-100, 80), (0, -90)]:
        idx, w = vw.query(yaw, pitch)
        assert idx.shape == (4, 3) and w.shape == (4, 3)
        for j, views in enumerate(sets):
            w1, i1 = key_weights(views, yaw, pitch)
            a, b = np.zeros(len(views)), np.zeros(len(views))
            np.add.at(a, idx[j], w[j])
            np.add.at(b, i1, w1)
            np.testing.assert_allclose(a, b, atol=1e-12)


lattice_views = st.tuples(st.integers(-11, 12).map(lambda i: 15.0 * i), st.integers(-6, 6).map(lambda i: 15.0 * i))
free_views = st.tuples(st.floats(-179.0, 180.0), st.floats(-90.0, 90.0))
key_sets = st.lists(st.one_of(lattice_views, free_views), min_size=1, max_size=9,
                    unique_by=lambda v: (round(v[0], 3), round(v[1], 3)))


def far_apart(views: list[tuple[float, float]]) -> bool:
    """No two views closer than 1° (yaw taken round the circle): a well-posed key set."""
    for (y0, p0), (y1, p1) in itertools.combinations(views, 2):
        if abs(float(wrap_yaw(y0 - y1))) < 1.0 and abs(p0 - p1) < 1.0:
            return False
    return True


@settings(max_examples=50, deadline=None)
@given(key_sets.filter(far_apart), st.lists(free_views, min_size=1, max_size=6))
def test_weights_are_a_partition_of_unity(views: list, queries: list) -> None:
    v = np.array(views, dtype=float)
    for yaw, pitch in queries:
        w, idx = key_weights(v, yaw, pitch)
        check_partition(w, idx, len(v))


@settings(max_examples=50, deadline=None)
@given(key_sets.filter(far_apart))
def test_random_key_sets_reproduce_their_keys(views: list) -> None:
    v = np.array(views, dtype=float)
    for i, (yaw, pitch) in enumerate(views):
        assert per_key(v, yaw, pitch)[i] == pytest.approx(1.0, abs=1e-6)


@settings(max_examples=50, deadline=None)
@given(key_sets.filter(far_apart), st.lists(free_views, min_size=1, max_size=6))
def test_inside_the_band_the_weights_reproduce_the_view(views: list, queries: list) -> None:
    """Where a view lies inside the key views' pitch band, it is the weighted mean of its corners.

    The yaw of each corner is the key's yaw shifted by a multiple of 360 (the periodic tiling).
    """
    v = np.array(views, dtype=float)
    lo, hi = v[:, 1].min(), v[:, 1].max()
    if hi - lo < 1.0:
        return
    for yaw, pitch in queries:
        pitch = lo + (hi - lo) * (pitch + 90.0) / 180.0
        w, idx = key_weights(v, yaw, pitch)
        assert float(w @ v[idx, 1]) == pytest.approx(pitch, abs=1e-6)
        x = float(wrap_yaw(yaw))
        best = min(abs(float(w @ (v[idx, 0] + 360.0 * np.array(k))) - x)
                   for k in itertools.product((-1, 0, 1), repeat=3))
        assert best <= 1e-6
