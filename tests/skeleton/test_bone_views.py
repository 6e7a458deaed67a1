"""The camera seen from a bone: yaw, pitch and roll in twofold's view convention."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from skeleton_cases import rot

from twofold.evaluate.views import rot2, rotation
from twofold.skeleton import camera_rotation, view_of_bone
from twofold.skeleton.quaternions import quat_multiply, quat_to_matrix

FRONT = np.eye(3)
yaws = st.floats(-179.0, 180.0)
pitches = st.floats(-89.0, 89.0)
rolls = st.floats(-179.0, 180.0)


def bone(q: np.ndarray) -> np.ndarray:
    return quat_to_matrix(q)


def test_bone_turned_about_the_vertical_gives_yaw() -> None:
    yaw, pitch, roll = view_of_bone(bone(rot((0, 1, 0), 30.0)), FRONT)
    assert (float(yaw), float(pitch), float(roll)) == pytest.approx((30.0, 0.0, 0.0), abs=1e-9)


def test_bone_pitched_gives_pitch() -> None:
    yaw, pitch, roll = view_of_bone(bone(rot((1, 0, 0), -25.0)), FRONT)
    assert (float(yaw), float(pitch), float(roll)) == pytest.approx((0.0, -25.0, 0.0), abs=1e-9)


def test_bone_turned_and_pitched_gives_both() -> None:
    # R = Rx(pitch)·Ry(yaw): first the turn about the vertical, then the pitch
    q = quat_multiply(rot((1, 0, 0), 20.0), rot((0, 1, 0), 50.0))
    yaw, pitch, roll = view_of_bone(bone(q), FRONT)
    assert (float(yaw), float(pitch), float(roll)) == pytest.approx((50.0, 20.0, 0.0), abs=1e-9)


def test_bone_rolled_in_the_picture_plane_gives_roll() -> None:
    yaw, pitch, roll = view_of_bone(bone(rot((0, 0, 1), 35.0)), FRONT)
    assert (float(yaw), float(pitch), float(roll)) == pytest.approx((0.0, 0.0, 35.0), abs=1e-9)


def test_camera_turning_is_the_bone_turning_the_other_way() -> None:
    # a camera at yaw 40 looking at an unturned bone sees it as the view yaw 40
    yaw, _, _ = view_of_bone(FRONT, rotation(40.0, 0.0))
    assert float(yaw) == pytest.approx(40.0)
    # a bone turned 40° seen by a camera at yaw −40: the front view
    yaw, pitch, roll = view_of_bone(bone(rot((0, 1, 0), 40.0)), rotation(-40.0, 0.0))
    assert (float(yaw), float(pitch), float(roll)) == pytest.approx((0.0, 0.0, 0.0), abs=1e-9)


@given(yaws, pitches, rolls)
def test_view_round_trips_through_camera_rotation(yaw: float, pitch: float, roll: float) -> None:
    y, p, r = view_of_bone(camera_rotation(yaw, pitch, roll), FRONT)
    assert float(p) == pytest.approx(pitch, abs=1e-7)
    assert (float(y) - yaw + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=1e-7)
    assert (float(r) - roll + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=1e-7)


@given(yaws, pitches, rolls, st.tuples(*[st.floats(-50, 50)] * 3))
def test_image_is_the_view_then_the_roll(yaw: float, pitch: float, roll: float, p: tuple[float, float, float]) -> None:
    # what twofold draws: the view's image of the bone-local point, turned by the roll about the centre
    camera = rotation(-15.0, 10.0)
    r_bone = np.linalg.inv(camera) @ camera_rotation(yaw, pitch, roll)
    y, pt, rl = view_of_bone(r_bone, camera)
    seen = (camera @ r_bone @ np.array(p))[:2]
    drawn = rot2(np.radians(float(rl))) @ (rotation(float(y), float(pt)) @ np.array(p))[:2]
    np.testing.assert_allclose(seen, drawn, atol=1e-8)


def test_at_the_pole_the_turn_goes_to_yaw() -> None:
    for pitch in (90.0, -90.0):
        y, p, r = view_of_bone(camera_rotation(30.0, pitch, 20.0), FRONT)
        assert float(p) == pitch and float(r) == 0.0
        np.testing.assert_allclose(rotation(float(y), pitch), camera_rotation(30.0, pitch, 20.0), atol=1e-9)


def test_many_bones_at_once() -> None:
    bones = np.stack([bone(rot((0, 1, 0), a)) for a in (0.0, 30.0, 60.0)])
    yaw, pitch, roll = view_of_bone(bones, FRONT)
    np.testing.assert_allclose(yaw, [0, 30, 60], atol=1e-9)
    assert pitch.shape == roll.shape == (3,)


def test_posed_bones_and_their_strokes_see_the_camera_turned() -> None:
    from twofold.skeleton import Attachment, attachment_frame, biped_skeleton, pose_rotations, pose_skeleton

    sk = biped_skeleton()
    # the chest turns 30° about the vertical, the head tilts 20° (pitch) on top of it
    pose = pose_skeleton(sk, pose_rotations(sk, {"chest": rot((0, 1, 0), 30.0), "head": rot((1, 0, 0), 20.0)}))
    front = camera_rotation(0.0, 0.0)
    for bone, expected in (("hips", (0, 0, 0)), ("chest", (30, 0, 0)), ("shoulder_l", (30, 0, 0)),
                           ("neck", (30, 0, 0))):
        got = view_of_bone(pose.rotations[sk.index(bone)], front)
        assert tuple(float(g) for g in got) == pytest.approx(expected, abs=1e-9)
    # the head's frame is Ry(30)·Rx(20): not a pure (yaw, pitch) view; composing back gives it exactly
    y, p, r = view_of_bone(pose.rotations[sk.index("head")], front)
    np.testing.assert_allclose(camera_rotation(float(y), float(p), float(r)), pose.rotations[sk.index("head")],
                               atol=1e-12)
    # a camera at yaw −30 faces the turned chest: its strokes are seen from the front
    r_stroke, _ = attachment_frame(sk, pose, Attachment("chest"))
    assert tuple(float(g) for g in view_of_bone(r_stroke, camera_rotation(-30.0, 0.0))) == pytest.approx((0, 0, 0), abs=1e-9)
