"""Camera math: look-at, projection scale, the view convention and its split into (yaw, pitch, roll)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from twofold.evaluate.views import rotation
from twofold.scene.camera import (
    CameraPose,
    focal_length_px,
    line_of_sight,
    look_at_rotation,
    orientation_matrix,
    rz,
    view_angles,
    view_matrix,
)

coords = st.floats(-1e3, 1e3, allow_nan=False)
point = st.tuples(coords, coords, coords)


def pose(q: np.ndarray, position=(0.0, 0.0, 0.0), projection: str = "perspective", focal: float = 100.0,
         size: tuple[float, float] = (200.0, 100.0)) -> CameraPose:
    return CameraPose(np.asarray(position, float), q, projection, focal, *size)  # type: ignore[arg-type]


def test_a_camera_on_the_front_looking_at_the_origin_has_no_rotation() -> None:
    assert np.allclose(look_at_rotation((0, 0, 500), (0, 0, 0)), np.eye(3))


@given(point, point, st.floats(-180, 180))
def test_look_at_is_a_rotation_that_looks_at_the_target(position: tuple, target: tuple, roll: float) -> None:
    c, t = np.array(position), np.array(target)
    if np.linalg.norm(t - c) < 1e-3:
        return
    q = look_at_rotation(c, t, roll)
    assert np.allclose(q @ q.T, np.eye(3), atol=1e-9) and np.linalg.det(q) == pytest.approx(1.0)
    # the camera looks along its −z: the target lies on that axis, in front
    local = q @ (t - c)
    assert np.allclose(local[:2], 0.0, atol=1e-6 * np.linalg.norm(t - c))
    assert local[2] < 0


def test_look_at_keeps_the_world_up_on_screen() -> None:
    cam = pose(look_at_rotation((300, -50, 400), (0, 0, 0)), position=(300, -50, 400))
    seen = cam.project(np.array([[0.0, 0.0, 0.0], [0.0, -100.0, 0.0], [100.0, 0.0, 0.0]]))
    target, above, right = seen.xy
    assert np.allclose(target, [100.0, 50.0])  # the target is at the canvas centre
    assert above[1] < target[1] and abs(above[0] - target[0]) < 1e-6  # up is straight up
    assert right[0] > target[0]


def test_looking_straight_down_puts_the_front_at_the_bottom_as_twofold_does() -> None:
    q = look_at_rotation((0, -500, 0), (0, 0, 0))
    assert np.allclose(q, rotation(0.0, -90.0))  # twofold's view from above
    q_up = look_at_rotation((0, 500, 0), (0, 0, 0))
    assert np.allclose(q_up, rotation(0.0, 90.0))


def test_look_at_roll_turns_the_image_clockwise() -> None:
    q = look_at_rotation((0, 0, 500), (0, 0, 0), 90.0)
    cam = pose(q, position=(0, 0, 500))
    right = cam.project(np.array([[100.0, 0.0, 0.0]])).xy[0]
    # the world's +x, turned a quarter clockwise on a y-down screen, points down
    assert right[1] > 50.0 and abs(right[0] - 100.0) < 1e-9


def test_perspective_scale_halves_when_the_distance_doubles() -> None:
    cam = pose(np.eye(3), position=(0, 0, 0), focal=400.0)
    near, far = cam.project(np.array([[0.0, 0.0, -250.0], [0.0, 0.0, -500.0]])).scale
    assert near == pytest.approx(400.0 / 250.0) and far == pytest.approx(near / 2)
    # a point off the axis: offsets shrink by the same factor
    a, b = cam.project(np.array([[50.0, 0.0, -250.0], [50.0, 0.0, -500.0]])).xy
    assert (a[0] - 100.0) == pytest.approx(2 * (b[0] - 100.0))


def test_orthographic_scale_is_the_same_at_every_depth() -> None:
    cam = pose(np.eye(3), projection="orthographic", focal=2.0)
    seen = cam.project(np.array([[10.0, 0.0, -1.0], [10.0, 0.0, -1000.0]]))
    assert np.allclose(seen.scale, 2.0) and np.allclose(seen.xy[:, 0], 120.0)
    assert np.allclose(seen.distance, [1.0, 1000.0])  # orthographic order: depth along the axis


def test_points_behind_a_perspective_camera_have_no_image() -> None:
    seen = pose(np.eye(3)).project(np.array([[0.0, 0.0, 10.0]]))
    assert seen.depth[0] < 0 and np.isnan(seen.scale[0])


def test_focal_length_of_a_field_of_view() -> None:
    assert focal_length_px(90.0, 200.0) == pytest.approx(100.0)
    assert focal_length_px(60.0, 480.0) == pytest.approx(240.0 / math.tan(math.radians(30.0)))


def test_view_matrix_without_roll_is_twofolds_view() -> None:
    assert np.allclose(view_matrix(33.0, -21.0), rotation(33.0, -21.0))
    assert np.allclose(view_matrix(33.0, -21.0, 10.0), rz(10.0) @ rotation(33.0, -21.0))


@given(st.floats(-179.9, 180.0), st.floats(-89.9, 89.9), st.floats(-179.9, 180.0))
def test_view_angles_split_a_view_matrix_back_into_its_angles(yaw: float, pitch: float, roll: float) -> None:
    got = view_angles(view_matrix(yaw, pitch, roll))
    assert np.allclose(view_matrix(*got), view_matrix(yaw, pitch, roll), atol=1e-9)
    assert got[1] == pytest.approx(pitch, abs=1e-6)
    assert math.remainder(got[0] - yaw, 360.0) == pytest.approx(0.0, abs=1e-6)
    assert math.remainder(got[2] - roll, 360.0) == pytest.approx(0.0, abs=1e-6)


@given(st.floats(-180, 180), st.floats(-90, 90), st.floats(-180, 180))
def test_any_rotation_splits_into_a_view_that_rebuilds_it(yaw: float, pitch: float, roll: float) -> None:
    m = orientation_matrix(yaw, pitch, roll) @ rz(17.0)
    y, p, r = view_angles(m)
    assert -90.0 <= p <= 90.0
    assert np.allclose(view_matrix(y, p, r), m, atol=1e-7)


@pytest.mark.parametrize("pitch", [-90.0, 90.0])
def test_view_angles_at_the_poles_rebuild_the_same_matrix(pitch: float) -> None:
    m = view_matrix(40.0, pitch, 25.0)
    y, p, r = view_angles(m)
    assert p == pitch and r == 0.0
    assert np.allclose(view_matrix(y, p, r), m, atol=1e-9)


def test_single_axis_orientations_are_the_views_a_front_camera_sees() -> None:
    assert np.allclose(view_angles(orientation_matrix(30, 0, 0)), (30, 0, 0))
    assert np.allclose(view_angles(orientation_matrix(0, 20, 0)), (0, 20, 0))
    assert np.allclose(view_angles(orientation_matrix(0, 0, -15)), (0, 0, -15))


def test_orientation_turns_yaw_about_the_world_vertical_last() -> None:
    # pitch the front up, then turn about the world vertical: the front still points up by the pitch
    front = orientation_matrix(90.0, 30.0, 0.0) @ np.array([0.0, 0.0, 1.0])
    assert front[1] == pytest.approx(-math.sin(math.radians(30.0)))
    assert front[0] == pytest.approx(math.cos(math.radians(30.0)))


@given(point)
def test_line_of_sight_turns_a_point_onto_the_camera_axis(p: tuple) -> None:
    q = np.array(p, float)
    q[2] = -abs(q[2]) - 1.0  # in front of the camera
    a = line_of_sight(q)
    assert np.allclose(a @ a.T, np.eye(3), atol=1e-9)
    turned = a @ q
    assert np.allclose(turned[:2], 0.0, atol=1e-6 * np.linalg.norm(q)) and turned[2] < 0


def test_line_of_sight_of_a_point_on_the_axis_is_no_turn() -> None:
    assert np.array_equal(line_of_sight([0.0, 0.0, -5.0]), np.eye(3))
