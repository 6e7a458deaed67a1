"""Forward kinematics: known chains give known positions; the batched kernel equals a plain recursion."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from skeleton_cases import quaternions, rot

from twofold.errors import ModelError
from twofold.skeleton import Bone, Skeleton, pose_rotations, pose_skeleton, rig_for
from twofold.skeleton.quaternions import quat_multiply, quat_to_matrix


def reference_pose(skeleton: Skeleton, rotations: np.ndarray, root_position: np.ndarray) -> tuple[np.ndarray, ...]:
    """World rotations, heads and tails by walking from each bone up to the root: the definition."""
    index = {b.id: i for i, b in enumerate(skeleton.bones)}
    n = len(skeleton.bones)
    world = np.zeros((n, 3, 3))
    heads = np.zeros((n, 3))
    tails = np.zeros((n, 3))

    def frame(i: int) -> None:
        b = skeleton.bones[i]
        local = quat_to_matrix(quat_multiply(b.rest_rotation / np.linalg.norm(b.rest_rotation), rotations[i]))
        d = b.direction / np.linalg.norm(b.direction)
        if b.parent is None:
            world[i] = local
            heads[i] = root_position + b.head
        else:
            p = index[b.parent]
            frame(p)
            world[i] = world[p] @ local
            base = tails[p] if b.relative_to == "tail" else heads[p]
            heads[i] = base + world[p] @ b.head
        tails[i] = heads[i] + world[i] @ (d * b.length)

    for i in range(n):
        frame(i)
    return world, heads, tails


def test_rest_pose_of_a_straight_chain(arm: Skeleton) -> None:
    pose = pose_skeleton(arm)
    np.testing.assert_allclose(pose.heads, [[0, 0, 0], [0, 10, 0], [0, 18, 0]], atol=1e-12)
    np.testing.assert_allclose(pose.tails, [[0, 10, 0], [0, 18, 0], [0, 22, 0]], atol=1e-12)
    np.testing.assert_allclose(pose.rotations, np.broadcast_to(np.eye(3), (3, 3, 3)), atol=1e-12)


def test_known_positions_of_a_bent_chain(arm: Skeleton) -> None:
    # the upper bone turns 90° about z: (0, 1) → (−1, 0) (y down: clockwise on screen is positive)
    # the forearm then turns another 90° about z: it points up, (0, −1)
    r = pose_rotations(arm, {"upper": rot((0, 0, 1), 90.0), "fore": rot((0, 0, 1), 90.0)})
    pose = pose_skeleton(arm, r, root_position=(5.0, 0.0, 1.0))
    np.testing.assert_allclose(pose.heads, [[5, 0, 1], [-5, 0, 1], [-5, -8, 1]], atol=1e-12)
    np.testing.assert_allclose(pose.tails[2], [-5, -12, 1], atol=1e-12)


def test_elbow_bend_about_x_brings_the_hand_forward(arm: Skeleton) -> None:
    pose = pose_skeleton(arm, pose_rotations(arm, {"fore": rot((1, 0, 0), 90.0)}))
    np.testing.assert_allclose(pose.tails[1], [0, 10, 8], atol=1e-12)


def test_heads_relative_to_the_frame_and_rest_rotation() -> None:
    sk = Skeleton((
        Bone("hips", length=20.0, direction=np.array([0.0, -1.0, 0.0])),
        Bone("thigh", "hips", head=np.array([12.0, 0.0, 0.0]), relative_to="frame", length=50.0),
        Bone("tilted", "hips", rest_rotation=rot((0, 0, 1), -90.0), length=10.0),
    ))
    pose = pose_skeleton(sk)
    np.testing.assert_allclose(pose.heads[1], [12, 0, 0], atol=1e-12)
    np.testing.assert_allclose(pose.tails[1], [12, 50, 0], atol=1e-12)
    # at the hips' tail (0, −20, 0), turned −90° about z: (0, 1) → (1, 0)
    np.testing.assert_allclose(pose.heads[2], [0, -20, 0], atol=1e-12)
    np.testing.assert_allclose(pose.tails[2], [10, -20, 0], atol=1e-12)
    # turning the hips turns the frame-relative thigh about the hips' head
    turned = pose_skeleton(sk, pose_rotations(sk, {"hips": rot((0, 1, 0), 90.0)}))
    np.testing.assert_allclose(turned.heads[1], [0, 0, -12], atol=1e-12)


@given(st.lists(quaternions, min_size=20, max_size=20), st.tuples(*[st.floats(-100, 100)] * 3))
def test_batched_fk_equals_the_recursion(rotations: list[np.ndarray], root: tuple[float, float, float]) -> None:
    from twofold.skeleton import biped_skeleton

    sk = biped_skeleton()
    r = np.stack(rotations)
    pose = pose_skeleton(sk, r, root)
    world, heads, tails = reference_pose(sk, r, np.array(root))
    np.testing.assert_allclose(pose.rotations, world, atol=1e-9)
    np.testing.assert_allclose(pose.heads, heads, atol=1e-9)
    np.testing.assert_allclose(pose.tails, tails, atol=1e-9)
    # rigid: bone lengths and orthonormal frames survive any pose
    np.testing.assert_allclose(np.linalg.norm(pose.tails - pose.heads, axis=1), [b.length for b in sk.bones], atol=1e-9)
    np.testing.assert_allclose(np.einsum("bij,bkj->bik", pose.rotations, pose.rotations),
                               np.broadcast_to(np.eye(3), (20, 3, 3)), atol=1e-12)


def test_deep_chains_need_log_depth_steps() -> None:
    bones = [Bone("b0", length=1.0)] + [Bone(f"b{i}", f"b{i - 1}", length=1.0) for i in range(1, 33)]
    sk = Skeleton(tuple(bones))
    assert len(rig_for(sk).jumps) == 6  # depth 33 → ⌈log₂ 33⌉
    np.testing.assert_allclose(pose_skeleton(sk).tails[-1], [0, 33, 0], atol=1e-12)


def test_lone_root() -> None:
    sk = Skeleton((Bone("only", length=3.0),))
    np.testing.assert_allclose(pose_skeleton(sk, root_position=(1.0, 1.0, 1.0)).tails, [[1, 4, 1]])


def test_rig_is_built_once_per_skeleton(biped: Skeleton) -> None:
    assert rig_for(biped) is rig_for(biped)
    assert rig_for(rig_for(biped)) is rig_for(biped)
    order = rig_for(biped).order
    position = {int(b): k for k, b in enumerate(order)}
    for i, p in enumerate(rig_for(biped).parent):
        if p >= 0:
            assert position[int(p)] < position[i]


def test_wrong_rotation_shape_is_an_error(arm: Skeleton) -> None:
    with pytest.raises(ModelError, match=r"shape \(3, 4\)"):
        pose_skeleton(arm, np.zeros((2, 4)))
    with pytest.raises(ModelError, match='no bone "wing"'):
        pose_rotations(arm, {"wing": rot((0, 0, 1), 10.0)})
