"""Drawing order from bones: depths for a camera, the flip as a bone passes behind, explicit overrides."""

from __future__ import annotations

import numpy as np
import pytest
from skeleton_cases import rot

from twofold.errors import ModelError
from twofold.evaluate.views import rotation
from twofold.model.core import Region
from twofold.skeleton import (
    Bone,
    BoneOrderOverride,
    Skeleton,
    active_overrides,
    bone_depths,
    bone_order_rules,
    bone_paint_order,
    pose_rotations,
    pose_skeleton,
)


@pytest.fixture
def two_arms() -> Skeleton:
    """A root and two bones hanging at x = −10 and x = +10."""
    return Skeleton((
        Bone("root"),
        Bone("left", "root", head=np.array([-10.0, 0.0, 0.0]), relative_to="frame", length=10.0),
        Bone("right", "root", head=np.array([10.0, 0.0, 0.0]), relative_to="frame", length=10.0),
    ))


def test_depth_is_the_midpoints_z_in_the_camera() -> None:
    heads = np.array([[0.0, 0.0, 5.0], [0.0, 0.0, 0.0]])
    tails = np.array([[0.0, 10.0, 15.0], [0.0, 0.0, -4.0]])
    np.testing.assert_allclose(bone_depths(heads, tails, np.eye(3)), [10.0, -2.0])
    # from behind (yaw 180) the order of depths reverses
    np.testing.assert_allclose(bone_depths(heads, tails, rotation(180.0, 0.0)), [-10.0, 2.0], atol=1e-12)


def test_depths_flip_when_a_bone_passes_behind_another_as_the_camera_turns(two_arms: Skeleton) -> None:
    pose = pose_skeleton(two_arms)
    signs = []
    yaws = np.arange(-175.0, 180.0, 5.0)
    for yaw in yaws:
        d = bone_depths(pose.heads, pose.tails, rotation(yaw, 0.0))
        signs.append(np.sign(d[1] - d[2]))
    signs_arr = np.array(signs)
    # the depth of x is −x·sin(yaw): the left bone is nearer for yaw in (0, 180), farther for (−180, 0)
    assert np.all(signs_arr[(yaws > 0) & (yaws < 180)] > 0)
    assert np.all(signs_arr[yaws < 0] < 0)
    assert signs_arr[yaws == 0][0] == 0
    order_side = bone_paint_order(bone_depths(pose.heads, pose.tails, rotation(90.0, 0.0)),
                                  bone_order_rules(two_arms, []), 90.0, 0.0)[0]
    assert order_side.index(2) < order_side.index(1)  # right painted first, left in front


def test_depths_follow_the_pose(two_arms: Skeleton) -> None:
    # the left arm swings forward (toward the front camera), then back
    for angle, nearer in ((60.0, True), (-60.0, False)):
        pose = pose_skeleton(two_arms, pose_rotations(two_arms, {"left": rot((1, 0, 0), angle)}))
        d = bone_depths(pose.heads, pose.tails, np.eye(3))
        assert bool(d[1] > d[2]) is nearer


def test_override_puts_a_bone_in_front_inside_its_views_and_times(two_arms: Skeleton) -> None:
    pose = pose_skeleton(two_arms)
    side = Region(np.array([[60.0, -30.0], [120.0, -30.0], [120.0, 30.0], [60.0, 30.0]]))
    rules = bone_order_rules(two_arms, [BoneOrderOverride("right", "left", side, (0.0, 2.0), id="hand behind hip")])
    d = bone_depths(pose.heads, pose.tails, rotation(90.0, 0.0))
    assert bone_paint_order(d, rules, 90.0, 0.0, time=1.0)[0].index(1) < bone_paint_order(d, rules, 90.0, 0.0, 1.0)[0].index(2)
    # outside the time range, or outside the views, the depth decides again
    assert bone_paint_order(d, rules, 90.0, 0.0, time=3.0)[0].index(2) < bone_paint_order(d, rules, 90.0, 0.0, 3.0)[0].index(1)
    d_far = bone_depths(pose.heads, pose.tails, rotation(150.0, 0.0))
    order = bone_paint_order(d_far, rules, 150.0, 0.0, time=1.0)[0]
    assert order.index(2) < order.index(1)
    assert active_overrides(rules, 90.0, 0.0, 1.0).tolist() == [0]
    assert active_overrides(rules, 90.0, 0.0, 2.5).tolist() == []
    assert BoneOrderOverride("right", "left", side).active(90.0, 0.0, 99.0)
    assert not BoneOrderOverride("right", "left", side, (0.0, 2.0)).active(90.0, 0.0, 99.0)


def test_an_override_cycle_drops_the_latest_with_a_warning(two_arms: Skeleton) -> None:
    rules = bone_order_rules(two_arms, [BoneOrderOverride("left", "right", id="first"),
                                        BoneOrderOverride("right", "left", id="second")])
    order, warnings = bone_paint_order(np.zeros(3), rules, 0.0, 0.0)
    assert order.index(2) < order.index(1)  # "first" holds: left in front of right
    assert len(warnings) == 1 and "second" in warnings[0]


@pytest.mark.parametrize(
    ("override", "words"),
    [
        (BoneOrderOverride("hand", "left"), 'front bone "hand" is not a bone'),
        (BoneOrderOverride("left", "hip"), 'behind bone "hip" is not a bone'),
        (BoneOrderOverride("left", "left"), "in front of itself"),
        (BoneOrderOverride("left", "right", time_range=(2.0, 1.0)), "start ≤ end"),
    ],
)
def test_bad_overrides_are_errors_naming_the_bones(two_arms: Skeleton, override: BoneOrderOverride, words: str) -> None:
    with pytest.raises(ModelError) as err:
        bone_order_rules(two_arms, [override])
    assert words in str(err.value)
