"""Keyframed rotations: keys reproduced at their times, continuity between them, errors naming the key."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from skeleton_cases import quaternions, rot, same_rotation

from twofold.errors import ModelError, ViewError
from twofold.skeleton import AnimationSampler, BoneTrack, RotationKey, Skeleton, SkeletonAnimation, interpolate_keys
from twofold.skeleton.quaternions import quat_angle, quat_conjugate, quat_multiply

interpolations = st.sampled_from(["slerp", "squad"])
key_lists = st.lists(quaternions, min_size=1, max_size=6)


def angle_between(p: np.ndarray, q: np.ndarray) -> float:
    return float(quat_angle(quat_multiply(quat_conjugate(p), q)))


def track(bone: str, times: list[float], rotations: list[np.ndarray], how: str = "slerp") -> BoneTrack:
    return BoneTrack(bone, tuple(RotationKey(t, q) for t, q in zip(times, rotations, strict=True)), how)  # type: ignore[arg-type]


@given(key_lists, interpolations)
def test_keys_are_reproduced_at_their_times(keys: list[np.ndarray], how: str) -> None:
    from skeleton_cases import make_arm

    arm = make_arm()
    times = [0.5 * k for k in range(len(keys))]
    sampler = AnimationSampler(arm, SkeletonAnimation((track("fore", times, keys, how),)))
    for t, q in zip(times, keys, strict=True):
        r = sampler.rotations(t)
        assert same_rotation(r[1], q, 1e-9)
        np.testing.assert_allclose(r[[0, 2]], [[1, 0, 0, 0]] * 2)


@given(key_lists, interpolations, st.floats(-1.0, 4.0))
def test_sampler_is_continuous(keys: list[np.ndarray], how: str, t: float) -> None:
    from skeleton_cases import make_arm

    times = [0.5 * k for k in range(len(keys))]
    sampler = AnimationSampler(make_arm(), SkeletonAnimation((track("upper", times, keys, how),)))
    dt = 1e-6
    # bounded speed: a turn of at most π between keys half a time unit apart, squad a few times that
    assert angle_between(sampler.rotations(t)[0], sampler.rotations(t + dt)[0]) < 50.0 * dt


@given(key_lists, interpolations, st.floats(-1.0, 4.0))
def test_sampler_agrees_with_the_one_track_function(keys: list[np.ndarray], how: str, t: float) -> None:
    from skeleton_cases import make_arm

    times = [0.5 * k for k in range(len(keys))]
    sampler = AnimationSampler(make_arm(), SkeletonAnimation((track("hand", times, keys, how),)))
    assert same_rotation(sampler.rotations(t)[2], interpolate_keys(times, np.stack(keys), t, how), 1e-9)  # type: ignore[arg-type]


def test_slerp_between_two_keys_turns_at_constant_speed(arm: Skeleton) -> None:
    sampler = AnimationSampler(arm, SkeletonAnimation((track("upper", [0.0, 2.0], [rot((0, 0, 1), 0.0), rot((0, 0, 1), 90.0)]),)))
    for t, expected in ((0.5, 22.5), (1.0, 45.0), (1.5, 67.5)):
        assert same_rotation(sampler.rotations(t)[0], rot((0, 0, 1), expected))


def test_holds_before_the_first_key_and_after_the_last(arm: Skeleton) -> None:
    first, last = rot((0, 1, 0), 10.0), rot((0, 1, 0), 50.0)
    sampler = AnimationSampler(arm, SkeletonAnimation((track("upper", [1.0, 2.0], [first, last]),)))
    assert same_rotation(sampler.rotations(-5.0)[0], first)
    assert same_rotation(sampler.rotations(9.0)[0], last)


def test_keys_take_the_shorter_arc(arm: Skeleton) -> None:
    # −q is the same rotation as q: between them nothing turns
    q = rot((0, 0, 1), 40.0)
    sampler = AnimationSampler(arm, SkeletonAnimation((track("upper", [0.0, 1.0], [q, -q]),)))
    assert same_rotation(sampler.rotations(0.5)[0], q)


def test_squad_is_smooth_across_evenly_spaced_keys(arm: Skeleton) -> None:
    keys = [rot((0, 0, 1), 0.0), rot((0, 0, 1), 60.0), rot((1, 0, 0), 60.0), rot((0, 1, 0), 30.0)]
    squad = AnimationSampler(arm, SkeletonAnimation((track("upper", [0.0, 1.0, 2.0, 3.0], keys, "squad"),)))
    slerp = AnimationSampler(arm, SkeletonAnimation((track("upper", [0.0, 1.0, 2.0, 3.0], keys, "slerp"),)))
    h = 1e-4

    def velocity_jump(sampler: AnimationSampler, t: float) -> float:
        before = quat_multiply(quat_conjugate(sampler.rotations(t - h)[0]), sampler.rotations(t)[0])
        after = quat_multiply(quat_conjugate(sampler.rotations(t)[0]), sampler.rotations(t + h)[0])
        return float(np.linalg.norm(before[1:] * np.sign(before[0]) - after[1:] * np.sign(after[0]))) / h

    for t in (1.0, 2.0):
        assert velocity_jump(squad, t) < 1e-2
        assert velocity_jump(slerp, t) > 0.1  # slerp has a corner at a key


def test_bones_without_a_track_rest(arm: Skeleton) -> None:
    np.testing.assert_allclose(AnimationSampler(arm, SkeletonAnimation()).rotations(3.0), [[1, 0, 0, 0]] * 3)


@pytest.mark.parametrize(
    ("animation", "words"),
    [
        (SkeletonAnimation((track("wing", [0.0], [rot((0, 0, 1), 0.0)]),)), 'track of bone "wing": no such bone'),
        (SkeletonAnimation((track("fore", [0.0], [rot((0, 0, 1), 0.0)]), track("fore", [1.0], [rot((0, 0, 1), 0.0)]))),
         'track of bone "fore": track 0 animates it too'),
        (SkeletonAnimation((track("fore", [1.0, 1.0], [rot((0, 0, 1), 0.0)] * 2),)), 'bone "fore", key 1: time 1.0 is not after'),
        (SkeletonAnimation((track("fore", [0.0], [np.zeros(4)]),)), 'bone "fore", key 0: rotation'),
        (SkeletonAnimation((BoneTrack("fore", ()),)), 'bone "fore": needs at least one key'),
        (SkeletonAnimation((track("fore", [0.0], [rot((0, 0, 1), 0.0)], "cubic"),)), 'bone "fore": interpolation'),
    ],
)
def test_bad_animations_are_errors_naming_the_bone(arm: Skeleton, animation: SkeletonAnimation, words: str) -> None:
    with pytest.raises(ModelError) as err:
        AnimationSampler(arm, animation)
    assert words in str(err.value)


def test_time_must_be_finite(arm: Skeleton) -> None:
    with pytest.raises(ViewError):
        AnimationSampler(arm, SkeletonAnimation()).rotations(float("nan"))
