"""Keyframe interpolation: linear exact at keys, smooth through the keys and C1, easing at the ends."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from twofold.scene.errors import SceneError
from twofold.scene.keyframes import EASINGS, Key, Track, TrackCurve, ease

finite = st.floats(-1e3, 1e3, allow_nan=False)


@st.composite
def keyed(draw: st.DrawFn, dims: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """Strictly increasing times (at least 0.05 apart) and values (K, dims)."""
    n = draw(st.integers(2, 6))
    gaps = draw(st.lists(st.floats(0.05, 3.0), min_size=n - 1, max_size=n - 1))
    start = draw(st.floats(-5.0, 5.0))
    times = start + np.concatenate([[0.0], np.cumsum(gaps)])
    values = np.array(draw(st.lists(st.lists(finite, min_size=dims, max_size=dims), min_size=n, max_size=n)))
    return times, values


def track(times: np.ndarray, values: np.ndarray, interpolation: str = "linear",
          easings: list[str] | None = None) -> Track:
    easings = easings or ["none"] * len(times)
    keys = tuple(Key(t, tuple(v), e) for t, v, e in zip(times, values, easings))  # type: ignore[arg-type]
    return Track(keys, interpolation)  # type: ignore[arg-type]


@given(keyed(), st.sampled_from(["linear", "smooth"]))
def test_every_interpolation_is_exact_at_its_keys(tv: tuple[np.ndarray, np.ndarray], kind: str) -> None:
    times, values = tv
    got = TrackCurve(track(times, values, kind)).sample(times)
    assert np.allclose(got, values, atol=1e-9 * (1 + np.abs(values).max()))


@given(keyed())
def test_linear_is_the_straight_line_between_keys(tv: tuple[np.ndarray, np.ndarray]) -> None:
    times, values = tv
    mid = (times[:-1] + times[1:]) / 2
    got = TrackCurve(track(times, values)).sample(mid)
    assert np.allclose(got, (values[:-1] + values[1:]) / 2, atol=1e-9 * (1 + np.abs(values).max()))


def test_values_hold_before_the_first_key_and_after_the_last() -> None:
    t = Track.of([(1.0, (0, 10, 20)), (2.0, (5, 15, 25))], "smooth")
    assert np.array_equal(t.at(-100.0), [0, 10, 20]) and np.array_equal(t.at(0.999), [0, 10, 20])
    assert np.array_equal(t.at(2.0), [5, 15, 25]) and np.array_equal(t.at(1e6), [5, 15, 25])


def velocity(curve: TrackCurve, t: float, side: int, h: float = 1e-6) -> np.ndarray:
    """One-sided derivative at ``t``: from the left (side −1) or the right (+1)."""
    a, b = (t - h, t) if side < 0 else (t, t + h)
    return (curve.sample([b])[0] - curve.sample([a])[0]) / h


@given(keyed(dims=2))
def test_smooth_is_c1_at_inner_keys(tv: tuple[np.ndarray, np.ndarray]) -> None:
    times, values = tv
    curve = TrackCurve(track(times, values, "smooth"))
    scale = 1 + np.abs(values).max() / np.diff(times).min()
    for i in range(1, len(times) - 1):
        left, right = velocity(curve, times[i], -1), velocity(curve, times[i], +1)
        assert np.allclose(left, right, atol=1e-3 * scale)
        # the Catmull–Rom tangent for uneven times
        assert np.allclose(right, (values[i + 1] - values[i - 1]) / (times[i + 1] - times[i - 1]), atol=1e-3 * scale)


def test_smooth_passes_through_keys_with_a_curve_not_a_polyline() -> None:
    t = Track.of([(0.0, 0.0), (1.0, 10.0), (2.0, 0.0)], "smooth")
    # at the inner key the velocity is (0 − 0) / 2 = 0: the top of the arc
    assert t.at(1.0)[0] == pytest.approx(10.0)
    assert t.at(0.5)[0] > 5.0  # above the chord, where linear would be
    assert velocity(TrackCurve(t), 1.0, +1)[0] == pytest.approx(0.0, abs=1e-4)


def test_smooth_with_two_keys_is_linear() -> None:
    t = Track.of([(0.0, (0.0, 4.0)), (2.0, (10.0, 0.0))], "smooth")
    assert np.allclose(t.at(0.5), [2.5, 3.0]) and np.allclose(t.at(1.5), [7.5, 1.0])


def d_ease(kind: str, u: float, h: float = 1e-7) -> float:
    lo, hi = max(0.0, u - h), min(1.0, u + h)
    return float((ease(kind, hi) - ease(kind, lo)) / (hi - lo))


@pytest.mark.parametrize("kind", EASINGS)
def test_easings_keep_their_endpoints_and_are_monotone(kind: str) -> None:
    u = np.linspace(0.0, 1.0, 201)
    e = ease(kind, u)
    assert e[0] == 0.0 and e[-1] == 1.0
    assert np.all(np.diff(e) >= 0)


@pytest.mark.parametrize(("kind", "start_speed", "end_speed"),
                         [("none", 1.0, 1.0), ("in", 0.0, 1.0), ("out", 1.0, 0.0), ("in-out", 0.0, 0.0)])
def test_easing_speeds_at_the_segment_ends(kind: str, start_speed: float, end_speed: float) -> None:
    assert d_ease(kind, 0.0) == pytest.approx(start_speed, abs=1e-5)
    assert d_ease(kind, 1.0) == pytest.approx(end_speed, abs=1e-5)


def test_ease_in_starts_from_rest_and_keeps_the_values_at_keys() -> None:
    t = Track.of([(0.0, 0.0, "in"), (1.0, 10.0), (3.0, 30.0)], "linear")
    curve = TrackCurve(t)
    assert np.allclose(curve.sample([0.0, 1.0, 3.0])[:, 0], [0.0, 10.0, 30.0])
    assert velocity(curve, 0.0, +1)[0] == pytest.approx(0.0, abs=1e-4)
    # "in" arrives at its natural speed: no jolt at the next key
    assert velocity(curve, 1.0, -1)[0] == pytest.approx(velocity(curve, 1.0, +1)[0], rel=1e-4)


def test_ease_out_on_a_smooth_track_stays_c1_at_its_start_and_stops_at_its_end() -> None:
    t = Track.of([(0.0, 0.0), (1.0, 4.0, "out"), (2.0, 10.0)], "smooth")
    curve = TrackCurve(t)
    assert velocity(curve, 1.0, -1)[0] == pytest.approx(velocity(curve, 1.0, +1)[0], rel=1e-4)
    assert velocity(curve, 2.0, -1)[0] == pytest.approx(0.0, abs=1e-4)


def test_in_out_rests_at_both_keys() -> None:
    curve = TrackCurve(Track.of([(0.0, 0.0, "in-out"), (2.0, 8.0)]))
    assert velocity(curve, 0.0, +1)[0] == pytest.approx(0.0, abs=1e-4)
    assert velocity(curve, 2.0, -1)[0] == pytest.approx(0.0, abs=1e-4)
    assert curve.sample([1.0])[0, 0] == pytest.approx(4.0)


def test_angles_are_interpolated_as_written_not_wrapped() -> None:
    t = Track.of([(0.0, (0.0, 0.0, 0.0)), (2.0, (720.0, -30.0, 0.0))])
    assert np.allclose(t.at(1.0), [360.0, -15.0, 0.0])


def test_constant_tracks() -> None:
    c = Track.constant(2.5)
    assert c.is_constant and c.size == 1 and c.at(123.0)[0] == 2.5
    assert not Track.of([(0.0, 1.0), (1.0, 2.0)]).is_constant
    assert not Track.of([(1.0, 1.0)]).is_constant  # a key at another time is written as a track


def test_an_unknown_easing_is_an_error_with_its_name() -> None:
    with pytest.raises(SceneError, match="unknown easing 'bounce'"):
        ease("bounce", 0.5)
