"""Strokes on the bones of a skeleton (Di Fiore et al. level 2): views, positions and order from bones."""

from __future__ import annotations

import numpy as np
import pytest

from twofold.errors import ModelError
from twofold.model import DeriveSwitches, KeyDrawing, Model, Stroke
from twofold.skeleton import Attachment, Bone, BoneTrack, RotationKey, Skeleton, SkeletonAnimation, axis_angle

OFF = DeriveSwitches(False, False, False)
T = np.linspace(0, 2 * np.pi, 8, endpoint=False)


def blob(rx: float, ry: float, at: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    return np.c_[at[0] + rx * np.sin(T), at[1] - ry * np.cos(T)]


def turning_arm() -> Model:
    """One bone that turns 90° about the vertical between time 0 and 1; a hand on it, drawn front and side."""
    skeleton = Skeleton((Bone("arm", head=(0.0, 0.0, 0.0), length=50.0),))
    turn = SkeletonAnimation((BoneTrack("arm", (RotationKey(0.0, axis_angle((0, 1, 0), 0.0)),
                                                 RotationKey(1.0, axis_angle((0, 1, 0), 90.0)))),))
    hand = Stroke("hand", (KeyDrawing(0, 0, blob(30, 10)), KeyDrawing(90, 0, blob(10, 30))), derive=OFF,
                  bone=Attachment("arm"))
    return Model((hand,), skeleton=skeleton, animation=turn)


def size(points: np.ndarray) -> np.ndarray:
    return points.max(axis=0) - points.min(axis=0)


def test_a_stroke_shows_the_view_of_its_bone() -> None:
    m = turning_arm()
    wide = size(m.pose(0, 0, time=0.0).drawable("hand").points)
    tall = size(m.pose(0, 0, time=1.0).drawable("hand").points)
    assert wide[0] > 2 * wide[1]  # the front key: the bone faces the camera
    assert tall[1] > 2 * tall[0]  # the side key: the bone has turned 90°
    # turning the camera the other way undoes the bone's turn
    back = size(m.pose(-90, 0, time=1.0).drawable("hand").points)
    np.testing.assert_allclose(back, wide, atol=1e-6)


def test_the_anchor_rides_the_bone() -> None:
    """A stroke 60 px down a bone that rolls 90° in the picture plane ends up 60 px to the side."""
    skeleton = Skeleton((Bone("arm", length=60.0),))
    roll = SkeletonAnimation((BoneTrack("arm", (RotationKey(0.0, axis_angle((0, 0, 1), 0.0)),
                                                 RotationKey(1.0, axis_angle((0, 0, 1), 90.0)))),))
    dot = Stroke("dot", (KeyDrawing(0, 0, blob(5, 5, (0, 60))), KeyDrawing(90, 0, blob(5, 5, (0, 60)))),
                 derive=OFF, bone=Attachment("arm"))
    m = Model((dot,), skeleton=skeleton, animation=roll)
    start = m.pose(0, 0, time=0.0).drawable("dot").points.mean(axis=0) - 256
    end = m.pose(0, 0, time=1.0).drawable("dot").points.mean(axis=0) - 256
    np.testing.assert_allclose(start, [0, 60], atol=1e-6)
    assert np.linalg.norm(end) == pytest.approx(60, abs=1e-6) and abs(end[1]) < 1e-6


def swinging_hand(overrides: tuple[object, ...] = ()) -> Model:
    """A hand on a bone that swings from in front of the body (time 0) to behind it (time 1)."""
    skeleton = Skeleton((Bone("body", length=10.0), Bone("arm", parent="body", head=(0.0, 0.0, 0.0), length=40.0,
                                                           direction=(0.0, 0.0, 1.0))))
    swing = SkeletonAnimation((BoneTrack("arm", (RotationKey(0.0, axis_angle((0, 1, 0), 0.0)),
                                                  RotationKey(1.0, axis_angle((0, 1, 0), 180.0)))),))
    body = Stroke("body", (KeyDrawing(0, 0, blob(40, 60)), KeyDrawing(90, 0, blob(30, 60))), derive=OFF,
                  bone=Attachment("body"))
    hand = Stroke("hand", (KeyDrawing(0, 0, blob(8, 8)), KeyDrawing(90, 0, blob(8, 8, (40, 0)))), derive=OFF,
                  bone=Attachment("arm"))
    return Model((hand, body), skeleton=skeleton, animation=swing, bone_overrides=overrides)  # type: ignore[arg-type]


def test_order_follows_the_bones_depth() -> None:
    m = swinging_hand()
    assert m.pose(0, 0, time=0.0).order == ["body", "hand"]  # in front
    assert m.pose(0, 0, time=1.0).order == ["hand", "body"]  # swung round behind


def test_a_stroke_on_a_bone_needs_a_skeleton() -> None:
    s = Stroke("s", (KeyDrawing(0, 0, blob(5, 5)),), bone=Attachment("arm"))
    with pytest.raises(ModelError, match="on a bone, but the model has no skeleton"):
        Model((s,)).pose(0, 0)
    with pytest.raises(ModelError, match="no bone"):
        Model((s,), skeleton=Skeleton((Bone("leg", length=1.0),))).pose(0, 0)


def test_an_override_puts_one_bone_in_front_where_they_cross() -> None:
    """The hand swings behind the body; an override keeps it in front from time 0.5 on, in every view."""
    from twofold.skeleton import BoneOrderOverride

    m = swinging_hand((BoneOrderOverride("arm", "body", time_range=(0.5, 1.0), id="hand-in-front"),))
    assert m.pose(0, 0, time=1.0).order == ["body", "hand"]  # the override holds
    assert swinging_hand().pose(0, 0, time=1.0).order == ["hand", "body"]
    assert m.pose(180, 0, time=0.25).order == ["hand", "body"]  # outside its time range, depth decides
    with pytest.raises(ModelError, match="no bone 'leg'"):
        swinging_hand((BoneOrderOverride("leg", "body"),)).pose(0, 0)
