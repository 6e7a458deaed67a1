"""Inverse kinematics: the analytic two-bone solver and the limited chain solver."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from skeleton_cases import make_arm, quaternions, rot, unit_vectors

from twofold.errors import ModelError
from twofold.skeleton import (
    Bone,
    ConeLimit,
    HingeLimit,
    Skeleton,
    biped_skeleton,
    pose_skeleton,
    solve_chain,
    solve_two_bone,
    two_bone_ik,
)

lengths = st.floats(1.0, 20.0)
coords = st.floats(-30.0, 30.0)
points = st.tuples(coords, coords, coords).map(np.array)


def bend_side(root: np.ndarray, target: np.ndarray, joint: np.ndarray, bend: np.ndarray) -> float:
    """How far the joint is off the root–target line toward the bend direction (its ⟂ part)."""
    axis = (target - root) / np.linalg.norm(target - root)
    n = bend - (bend @ axis) * axis
    return float((joint - root) @ (n / np.linalg.norm(n)))


@given(points, unit_vectors, lengths, lengths, st.floats(0.05, 0.95), unit_vectors)
def test_two_bone_reaches_reachable_targets_bending_toward_the_pole(
        root: np.ndarray, direction: np.ndarray, l1: float, l2: float, where: float, bend: np.ndarray) -> None:
    # a target strictly inside the reachable shell, and a bend not along the line
    d = abs(l1 - l2) + where * (l1 + l2 - abs(l1 - l2))
    target = root + d * direction
    if np.linalg.norm(np.cross(bend, direction)) < 0.1:
        return
    s = two_bone_ik(root, target, l1, l2, bend)
    assert bool(s.reached)
    np.testing.assert_allclose(s.end, target, atol=1e-6)
    assert np.linalg.norm(s.joint - root) == pytest.approx(l1, abs=1e-9)
    assert np.linalg.norm(s.end - s.joint) == pytest.approx(l2, abs=1e-9)
    assert bend_side(root, target, s.joint, bend) >= -1e-9


def test_two_bone_unreachable_target_stretches_straight_toward_it() -> None:
    s = two_bone_ik([0, 0, 0], [30, 0, 0], 10.0, 8.0, [0, 0, 1])
    assert not bool(s.reached)
    assert float(s.distance) == pytest.approx(12.0)
    np.testing.assert_allclose(s.joint, [10, 0, 0], atol=1e-12)
    np.testing.assert_allclose(s.end, [18, 0, 0], atol=1e-12)


def test_two_bone_too_near_target_folds_and_reports() -> None:
    s = two_bone_ik([0, 0, 0], [1, 0, 0], 10.0, 8.0, [0, 0, 1])
    assert not bool(s.reached)
    assert float(s.distance) == pytest.approx(1.0)
    np.testing.assert_allclose(s.end, [2, 0, 0], atol=1e-12)


def test_two_bone_is_vectorised() -> None:
    targets = np.array([[0, 15, 0], [5, 5, 5], [0, 40, 0]], dtype=float)
    s = two_bone_ik(np.zeros(3), targets, 10.0, 8.0, [0, 0, 1])
    assert s.joint.shape == (3, 3)
    assert s.reached.tolist() == [True, True, False]


@given(st.tuples(st.floats(-60, 60), st.floats(-110, 0), st.floats(-60, 60)).map(np.array), unit_vectors)
def test_solve_two_bone_on_the_biped_arm(offset: np.ndarray, bend: np.ndarray) -> None:
    sk = biped_skeleton()
    shoulder = pose_skeleton(sk).heads[sk.index("upper_arm_l")]
    target = shoulder + offset
    d = np.linalg.norm(offset)
    if not 10.0 < d < 80.0 or np.linalg.norm(np.cross(bend, offset / d)) < 0.1:
        return
    result = solve_two_bone(sk, "upper_arm_l", "forearm_l", target, bend)
    assert result.reached
    pose = pose_skeleton(sk, result.rotations)
    np.testing.assert_allclose(pose.tails[sk.index("forearm_l")], target, atol=1e-6)
    elbow = pose.heads[sk.index("forearm_l")]
    assert bend_side(shoulder, target, elbow, bend) > 0.0
    # only the two bones moved
    moved = np.flatnonzero(np.abs(result.rotations - [1, 0, 0, 0]).max(axis=1) > 1e-12)
    assert set(moved) <= {sk.index("upper_arm_l"), sk.index("forearm_l")}


def test_solve_two_bone_out_of_reach_reports(arm: Skeleton) -> None:
    result = solve_two_bone(arm, "upper", "fore", [0.0, 0.0, 40.0], [0, 1, 0])
    assert not result.reached
    assert result.distance == pytest.approx(40.0 - 18.0)
    pose = pose_skeleton(arm, result.rotations)
    np.testing.assert_allclose(pose.tails[1], [0, 0, 18], atol=1e-9)


def test_solve_two_bone_keeps_the_current_bend_without_a_pole(arm: Skeleton) -> None:
    bent = np.tile([1.0, 0, 0, 0], (3, 1))
    bent[1] = rot((1, 0, 0), 60.0)  # the hand comes forward (+z): the elbow is behind the shoulder–hand line
    for target in ([0.0, 12.0, 0.0], [3.0, 12.0, 4.0]):
        result = solve_two_bone(arm, "upper", "fore", target, rotations=bent)
        assert result.reached
        pose = pose_skeleton(arm, result.rotations)
        assert bend_side(pose.heads[0], np.array(target), pose.heads[1], np.array([0.0, 0.0, -1.0])) > 0.0


def limited_chain(n: int, rng: np.random.Generator) -> Skeleton:
    """A chain of ``n`` bones with a mix of free, cone and hinge joints."""
    bones = []
    for i in range(n):
        kind = i % 3
        limit: HingeLimit | ConeLimit | None
        if kind == 0:
            limit = ConeLimit(float(rng.uniform(30, 120)), float(rng.uniform(-90, 0)), float(rng.uniform(0, 90)))
        elif kind == 1:
            lo = float(rng.uniform(-150, 0))
            limit = HingeLimit(tuple(rng.normal(size=3)), lo, float(rng.uniform(lo + 10, 150)))  # type: ignore[arg-type]
        else:
            limit = None
        bones.append(Bone(f"b{i}", None if i == 0 else f"b{i - 1}", length=float(rng.uniform(3, 10)), limit=limit))
    return Skeleton(tuple(bones))


@given(st.integers(2, 5), st.integers(0, 2**31 - 1), st.lists(quaternions, min_size=5, max_size=5))
def test_chain_solver_reaches_targets_within_limits(n: int, seed: int, qs: list[np.ndarray]) -> None:
    sk = limited_chain(n, np.random.default_rng(seed))
    # a target the limits allow: the end of a pose inside them
    inside = np.stack([b.limit.clamp(q, b.direction) if b.limit else q for b, q in zip(sk.bones, qs, strict=False)])
    target = pose_skeleton(sk, inside).tails[-1]
    result = solve_chain(sk, sk.bone_ids, target, tolerance=1e-4)
    assert result.reached, result.distance
    np.testing.assert_allclose(pose_skeleton(sk, result.rotations).tails[-1], target, atol=1e-4)
    for b, q in zip(sk.bones, result.rotations, strict=True):
        if b.limit is not None:
            assert b.limit.violation_deg(q, b.direction) < 1e-6


@given(unit_vectors, st.floats(1.05, 3.0))
def test_chain_solver_stretches_toward_an_unreachable_target(direction: np.ndarray, factor: float) -> None:
    arm = make_arm()
    target = 22.0 * factor * direction
    result = solve_chain(arm, arm.bone_ids, target)
    assert not result.reached
    assert result.distance == pytest.approx(22.0 * (factor - 1.0), abs=1e-6)
    pose = pose_skeleton(arm, result.rotations)
    for head, tail in zip(pose.heads, pose.tails, strict=True):
        np.testing.assert_allclose((tail - head) / np.linalg.norm(tail - head), direction, atol=1e-6)


def test_chain_solver_limited_out_of_reach_reports_and_respects_limits() -> None:
    sk = Skeleton((
        Bone("a", length=10.0, limit=ConeLimit(20.0)),
        Bone("b", "a", length=10.0, limit=HingeLimit((1.0, 0.0, 0.0), 0.0, 30.0)),
    ))
    result = solve_chain(sk, ("a", "b"), [0.0, -15.0, 0.0])  # straight up, behind the cone
    assert not result.reached
    assert result.distance > 1.0
    np.testing.assert_allclose(result.end, pose_skeleton(sk, result.rotations).tails[1], atol=1e-9)
    for b, q in zip(sk.bones, result.rotations, strict=True):
        assert b.limit is not None and b.limit.violation_deg(q, b.direction) < 1e-6


def test_chain_solver_on_the_biped_leg_keeps_the_rest(biped: Skeleton) -> None:
    rest = pose_skeleton(biped)
    hip = rest.heads[biped.index("thigh_l")]
    target = hip + np.array([0.0, 80.0, 30.0])  # the foot forward: the knee must bend (shin hinge ≤ 0)
    result = solve_chain(biped, ("thigh_l", "shin_l"), target)
    assert result.reached
    np.testing.assert_allclose(pose_skeleton(biped, result.rotations).tails[biped.index("shin_l")], target, atol=1e-4)
    knee = biped.bone("shin_l").limit
    assert knee is not None and knee.violation_deg(result.rotations[biped.index("shin_l")]) < 1e-6
    others = [i for i, b in enumerate(biped.bone_ids) if b not in ("thigh_l", "shin_l")]
    np.testing.assert_allclose(result.rotations[others], [[1, 0, 0, 0]] * len(others))


def test_chain_must_follow_parents(arm: Skeleton) -> None:
    with pytest.raises(ModelError, match='bone "hand" follows "upper" in the IK chain but its parent is "fore"'):
        solve_chain(arm, ("upper", "hand"), [0, 10, 0])
    with pytest.raises(ModelError, match='no bone "claw"'):
        solve_two_bone(arm, "fore", "claw", [0, 10, 0])
    with pytest.raises(ModelError, match="at least one bone"):
        solve_chain(arm, (), [0, 10, 0])


def test_chain_solver_is_deterministic() -> None:
    sk = limited_chain(5, np.random.default_rng(11))
    target = np.array([6.0, 14.0, -5.0])
    a = solve_chain(sk, sk.bone_ids, target)
    b = solve_chain(sk, sk.bone_ids, target)
    np.testing.assert_array_equal(a.rotations, b.rotations)
    assert a.distance == b.distance and a.reached == b.reached
