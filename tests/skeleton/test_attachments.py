"""Strokes on bones: one bone gives its frame; two connected bones blend continuously between theirs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from skeleton_cases import quaternions, rot

from twofold.errors import ModelError
from twofold.skeleton import (
    Attachment,
    Skeleton,
    attachment_frame,
    attachment_frames,
    attachment_table,
    biped_skeleton,
    blend_frames,
    pose_skeleton,
)
from twofold.skeleton.quaternions import quat_angle, quat_from_matrix, quat_to_matrix

ARM = ("upper_arm_l", "forearm_l")


def biped_pose(qs: list[np.ndarray]) -> tuple[Skeleton, object]:
    sk = biped_skeleton()
    return sk, pose_skeleton(sk, np.stack(qs))


def angle_deg(ra: np.ndarray, rb: np.ndarray) -> float:
    return float(np.degrees(quat_angle(quat_from_matrix(ra.T @ rb))))


@given(st.lists(quaternions, min_size=20, max_size=20))
def test_one_bone_gives_its_frame(qs: list[np.ndarray]) -> None:
    sk, pose = biped_pose(qs)
    i = sk.index("head")
    r, o = attachment_frame(sk, pose, Attachment("head"))  # type: ignore[arg-type]
    np.testing.assert_allclose(r, pose.rotations[i])  # type: ignore[attr-defined]
    np.testing.assert_allclose(o, pose.heads[i])  # type: ignore[attr-defined]


@given(st.lists(quaternions, min_size=20, max_size=20), st.sampled_from(["slerp", "nlerp"]))
def test_weights_one_and_zero_give_each_bone(qs: list[np.ndarray], blend: str) -> None:
    sk, pose = biped_pose(qs)
    for weights, bone in (((1.0, 0.0), ARM[0]), ((0.0, 1.0), ARM[1])):
        r, o = attachment_frame(sk, pose, Attachment(ARM, weights), blend)  # type: ignore[arg-type]
        np.testing.assert_allclose(r, pose.rotations[sk.index(bone)], atol=1e-9)  # type: ignore[attr-defined]
        np.testing.assert_allclose(o, pose.heads[sk.index(bone)], atol=1e-9)  # type: ignore[attr-defined]


@given(st.lists(quaternions, min_size=20, max_size=20), st.floats(0.0, 1.0))
def test_slerp_blend_splits_the_angle(qs: list[np.ndarray], w: float) -> None:
    sk, pose = biped_pose(qs)
    a, b = sk.index(ARM[0]), sk.index(ARM[1])
    ra, rb = pose.rotations[a], pose.rotations[b]  # type: ignore[attr-defined]
    r, o = attachment_frame(sk, pose, Attachment(ARM, (1.0 - w, w)))  # type: ignore[arg-type]
    total = angle_deg(ra, rb)
    assert angle_deg(ra, r) == pytest.approx(w * total, abs=1e-6)
    assert angle_deg(r, rb) == pytest.approx((1.0 - w) * total, abs=1e-6)
    np.testing.assert_allclose(o, (1 - w) * pose.heads[a] + w * pose.heads[b], atol=1e-9)  # type: ignore[attr-defined]


def test_blend_is_continuous_in_the_weight() -> None:
    ra = np.eye(3)
    rb = quat_to_matrix(rot((0, 0, 1), 170.0))
    frames = [blend_frames(ra, np.zeros(3), rb, np.ones(3), w)[0] for w in np.linspace(0, 1, 101)]
    steps = [angle_deg(p, q) for p, q in zip(frames, frames[1:], strict=False)]
    assert max(steps) == pytest.approx(1.7, abs=1e-6)


def test_many_strokes_at_once_match_one_at_a_time(rng: np.random.Generator) -> None:
    sk = biped_skeleton()
    qs = rng.normal(size=(20, 4))
    pose = pose_skeleton(sk, qs)
    atts = [Attachment("head"), Attachment(ARM, (0.25, 0.75)), Attachment(("hips", "spine"), (0.5, 0.5)),
            Attachment(ARM, (0.0, 1.0)), Attachment("foot_r")]
    rs, os = attachment_frames(pose, attachment_table(sk, atts))
    for k, att in enumerate(atts):
        r, o = attachment_frame(sk, pose, att)
        np.testing.assert_allclose(rs[k], r, atol=1e-12)
        np.testing.assert_allclose(os[k], o, atol=1e-12)


def test_nlerp_and_slerp_agree_at_the_middle() -> None:
    ra, rb = np.eye(3), quat_to_matrix(rot((0, 1, 0), 120.0))
    np.testing.assert_allclose(blend_frames(ra, np.zeros(3), rb, np.zeros(3), 0.5, "nlerp")[0],
                               blend_frames(ra, np.zeros(3), rb, np.zeros(3), 0.5, "slerp")[0], atol=1e-12)
    # and differ between: nlerp is not at constant speed
    q_n = quat_from_matrix(blend_frames(ra, np.zeros(3), rb, np.zeros(3), 0.25, "nlerp")[0])
    assert float(np.degrees(quat_angle(q_n))) != pytest.approx(30.0, abs=1e-3)


@pytest.mark.parametrize(
    ("attachment", "words"),
    [
        (Attachment("wing"), 'no bone "wing"'),
        (Attachment(("head", "foot_l"), (0.5, 0.5)), "must be connected"),
        (Attachment(ARM, (0.5, 0.6)), "must sum to 1"),
        (Attachment(ARM, (1.5, -0.5)), "≥ 0"),
        (Attachment(ARM), "2 bones but 1 weights"),
        (Attachment(("head", "head"), (0.5, 0.5)), "the two bones are one"),
        (Attachment(("hips", "spine", "chest"), (0.2, 0.3, 0.5)), "one bone or weighted across two"),
    ],
)
def test_bad_attachments_are_errors_naming_them(attachment: Attachment, words: str) -> None:
    with pytest.raises(ModelError) as err:
        attachment_table(biped_skeleton(), [Attachment("head"), attachment])
    assert words in str(err.value)
    assert err.value.problems[0][0] == "/attachments/1"
