"""View space: rotation matrices, the axis conventions, the reverse and pole identities, yaw wrapping."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from twofold.evaluate.views import (
    is_pole,
    pole_image_rotation_deg,
    rot2,
    rotation,
    rotation_of_view,
    view_key,
    wrap_yaw,
    wrap_yaw_scalar,
)

yaws = st.floats(-720.0, 720.0, allow_nan=False)
pitches = st.floats(-90.0, 90.0, allow_nan=False)
coords = st.floats(-500.0, 500.0, allow_nan=False)
points_3d = st.lists(st.tuples(coords, coords, coords), min_size=1, max_size=8).map(np.array)


def ry(a_deg: float) -> np.ndarray:
    a = math.radians(a_deg)
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])


def rx(b_deg: float) -> np.ndarray:
    b = math.radians(b_deg)
    return np.array([[1, 0, 0], [0, math.cos(b), -math.sin(b)], [0, math.sin(b), math.cos(b)]])


@settings(max_examples=50, deadline=None)
@given(yaws, pitches)
def test_rotation_is_orthonormal_with_determinant_one(yaw: float, pitch: float) -> None:
    r = rotation(yaw, pitch)
    assert r.shape == (3, 3)
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-12)


@settings(max_examples=50, deadline=None)
@given(yaws, pitches)
def test_rotation_is_rx_pitch_times_ry_yaw(yaw: float, pitch: float) -> None:
    np.testing.assert_allclose(rotation(yaw, pitch), rx(pitch) @ ry(yaw), atol=1e-12)


@settings(max_examples=50, deadline=None)
@given(yaws, pitches)
def test_rotation_of_view_equals_rotation(yaw: float, pitch: float) -> None:
    np.testing.assert_allclose(rotation_of_view(yaw, pitch), rotation(yaw, pitch), atol=1e-15)


def test_rotation_broadcasts_over_arrays_of_views() -> None:
    yaw = np.array([[0.0, 30.0, 90.0], [180.0, -45.0, 12.5]])
    pitch = np.array([0.0, -90.0, 45.0])
    r = rotation(yaw, pitch)
    assert r.shape == (2, 3, 3, 3)
    for i in range(2):
        for j in range(3):
            np.testing.assert_allclose(r[i, j], rotation_of_view(yaw[i, j], pitch[j]), atol=1e-15)


def test_front_view_is_the_identity() -> None:
    np.testing.assert_allclose(rotation(0.0, 0.0), np.eye(3), atol=1e-15)


def test_at_yaw_90_a_nose_points_to_plus_x() -> None:
    r = 80.0
    image_and_depth = rotation(90.0, 0.0) @ np.array([0.0, 0.0, r])
    np.testing.assert_allclose(image_and_depth, [r, 0.0, 0.0], atol=1e-12)


def test_at_pitch_minus_90_the_top_of_the_head_faces_the_viewer() -> None:
    r = 80.0
    image_and_depth = rotation(0.0, -90.0) @ np.array([0.0, -r, 0.0])
    np.testing.assert_allclose(image_and_depth[:2], [0.0, 0.0], atol=1e-12)
    assert image_and_depth[2] == pytest.approx(r)  # depth: larger is nearer


def test_in_the_front_view_plus_z_is_nearest() -> None:
    near, far = rotation(0.0, 0.0) @ np.array([0.0, 0.0, 10.0]), rotation(0.0, 0.0) @ np.array([0.0, 0.0, -10.0])
    assert near[2] > far[2]


def test_at_yaw_180_the_nose_points_away_and_x_is_mirrored() -> None:
    m = rotation(180.0, 0.0)
    np.testing.assert_allclose(m @ [0.0, 0.0, 50.0], [0.0, 0.0, -50.0], atol=1e-12)
    np.testing.assert_allclose(m @ [30.0, 0.0, 0.0], [-30.0, 0.0, 0.0], atol=1e-12)


@settings(max_examples=50, deadline=None)
@given(yaws, pitches)
def test_reverse_view_identity(yaw: float, pitch: float) -> None:
    """R(yaw + 180, −pitch) = diag(−1, 1, −1)·R(yaw, pitch): the reverse view is the mirror image."""
    np.testing.assert_allclose(rotation(yaw + 180.0, -pitch), np.diag([-1.0, 1.0, -1.0]) @ rotation(yaw, pitch),
                               atol=1e-12)


@settings(max_examples=50, deadline=None)
@given(st.sampled_from([90.0, -90.0]), yaws, st.floats(-360.0, 360.0, allow_nan=False), points_3d)
def test_pole_views_differ_by_an_image_rotation(pitch: float, yaw: float, delta: float, pts: np.ndarray) -> None:
    """At pitch ±90 the image at yaw y + d is rot2(pole_image_rotation_deg(pitch, d)) · the image at yaw y."""
    image_a = pts @ rotation(yaw, pitch)[:2].T
    image_b = pts @ rotation(yaw + delta, pitch)[:2].T
    m = rot2(math.radians(pole_image_rotation_deg(pitch, delta)))
    np.testing.assert_allclose(image_b, image_a @ m.T, atol=1e-9)
    # and the depth does not change with yaw at a pole
    np.testing.assert_allclose(pts @ rotation(yaw + delta, pitch)[2], pts @ rotation(yaw, pitch)[2], atol=1e-9)


def test_rot2_turns_clockwise_on_a_y_down_screen() -> None:
    # (1, 0) is right of the centre; a quarter turn clockwise on screen brings it below (y down)
    np.testing.assert_allclose(rot2(math.radians(90.0)) @ [1.0, 0.0], [0.0, 1.0], atol=1e-15)
    assert rot2(np.zeros(4)).shape == (4, 2, 2)


@settings(max_examples=50, deadline=None)
@given(st.floats(-1e5, 1e5, allow_nan=False))
def test_wrap_yaw_range_and_equivalence(yaw: float) -> None:
    w = float(wrap_yaw(yaw))
    assert -180.0 < w <= 180.0
    # the same direction: equal modulo 360
    assert math.cos(math.radians(w)) == pytest.approx(math.cos(math.radians(yaw)), abs=1e-9)
    assert math.sin(math.radians(w)) == pytest.approx(math.sin(math.radians(yaw)), abs=1e-9)
    s = wrap_yaw_scalar(yaw)
    assert -180.0 < s <= 180.0
    assert abs(float(wrap_yaw(s - w))) <= 1e-9 or abs(abs(s - w) - 360.0) <= 1e-9


@pytest.mark.parametrize("yaw, expected", [
    (0.0, 0.0), (180.0, 180.0), (-180.0, 180.0), (540.0, 180.0), (-540.0, 180.0), (190.0, -170.0),
    (-190.0, 170.0), (360.0, 0.0), (725.0, 5.0), (-0.5, -0.5),
])
def test_wrap_yaw_examples(yaw: float, expected: float) -> None:
    assert float(wrap_yaw(yaw)) == pytest.approx(expected, abs=1e-12)
    assert wrap_yaw_scalar(yaw) == pytest.approx(expected, abs=1e-12)


def test_wrap_yaw_is_elementwise() -> None:
    np.testing.assert_allclose(wrap_yaw([-180.0, 270.0, 45.0]), [180.0, -90.0, 45.0])


def test_is_pole() -> None:
    assert is_pole(90.0) and is_pole(-90.0) and is_pole(90.0 - 1e-9)
    assert not is_pole(89.9) and not is_pole(0.0)


def test_view_key_treats_yaw_modulo_360() -> None:
    assert view_key(10.0, 30.0) != view_key(10.0, 31.0)
    assert view_key(-180.0, 0.0) == view_key(180.0, 0.0)
    assert view_key(370.0, -45.0) == view_key(10.0, -45.0)
