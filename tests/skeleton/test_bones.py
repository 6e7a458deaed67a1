"""Skeleton validation: every problem is a ModelError naming the bone."""

from __future__ import annotations

import numpy as np
import pytest

from twofold.errors import ModelError
from twofold.skeleton import Bone, ConeLimit, HingeLimit, Skeleton


def test_valid_skeleton_has_its_root(arm: Skeleton) -> None:
    assert arm.root.id == "upper"
    assert arm.bone_ids == ("upper", "fore", "hand")
    assert arm.index("hand") == 2
    assert arm.children("upper") == ("fore",)


def test_cycle_is_an_error_naming_the_bones() -> None:
    with pytest.raises(ModelError) as err:
        Skeleton((Bone("root"), Bone("a", "c"), Bone("b", "a"), Bone("c", "b")))
    text = str(err.value)
    assert "cycle" in text
    for name in ('"a"', '"b"', '"c"'):
        assert name in text


def test_missing_parent_is_an_error_naming_the_bone() -> None:
    with pytest.raises(ModelError) as err:
        Skeleton((Bone("root"), Bone("forearm", "elbow")))
    assert 'bone "forearm"' in str(err.value)
    assert '"elbow"' in str(err.value)
    assert err.value.problems[0][0] == "/bones/1/parent"


def test_duplicate_id_is_an_error_naming_the_bone() -> None:
    with pytest.raises(ModelError) as err:
        Skeleton((Bone("root"), Bone("arm", "root"), Bone("arm", "root")))
    assert 'bone "arm": duplicate id' in str(err.value)
    assert err.value.problems[0][0] == "/bones/2"


def test_own_parent_is_an_error() -> None:
    with pytest.raises(ModelError, match='bone "loop" is its own parent'):
        Skeleton((Bone("root"), Bone("loop", "loop")))


def test_two_roots_are_an_error_naming_both() -> None:
    with pytest.raises(ModelError) as err:
        Skeleton((Bone("left"), Bone("right")))
    assert '"left"' in str(err.value) and '"right"' in str(err.value)


def test_empty_skeleton_is_an_error() -> None:
    with pytest.raises(ModelError, match="at least one bone"):
        Skeleton(())


@pytest.mark.parametrize(
    ("bone", "words"),
    [
        (Bone("b", "root", length=-1.0), "length"),
        (Bone("b", "root", length=float("nan")), "length"),
        (Bone("b", "root", head=np.array([0.0, np.inf, 0.0])), "head"),
        (Bone("b", "root", rest_rotation=np.zeros(4)), "rest_rotation"),
        (Bone("b", "root", direction=np.zeros(3)), "direction"),
        (Bone("b", "root", head=np.zeros(2)), "head"),
        (Bone("b", "root", relative_to="elbow"), "relative_to"),  # type: ignore[arg-type]
        (Bone("b", "root", limit=HingeLimit((0.0, 0.0, 0.0))), "hinge axis"),
        (Bone("b", "root", limit=HingeLimit((1.0, 0.0, 0.0), 90.0, 10.0)), "hinge range"),
        (Bone("b", "root", limit=ConeLimit(200.0)), "cone swing"),
        (Bone("b", "root", limit=ConeLimit(30.0, 10.0, -10.0)), "twist range"),
    ],
)
def test_bad_numbers_are_errors_naming_the_bone(bone: Bone, words: str) -> None:
    with pytest.raises(ModelError) as err:
        Skeleton((Bone("root"), bone))
    assert 'bone "b"' in str(err.value)
    assert words in str(err.value)


def test_unknown_bone_lookup_names_it(arm: Skeleton) -> None:
    with pytest.raises(ModelError, match='no bone "tail"'):
        arm.index("tail")


def test_bones_are_frozen_values() -> None:
    b = Bone("a", head=(1.0, 2.0, 3.0))  # type: ignore[arg-type]
    assert not b.head.flags.writeable
    assert b == Bone("a", head=np.array([1.0, 2.0, 3.0]))
    assert b != Bone("a", head=np.array([1.0, 2.0, 4.0]))
