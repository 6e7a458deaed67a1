"""Fixtures of the skeleton tests: the three-bone arm and the biped."""

from __future__ import annotations

import pytest
from skeleton_cases import make_arm

from twofold.skeleton import Skeleton, biped_skeleton


@pytest.fixture
def arm() -> Skeleton:
    """Three bones hanging down from the origin: upper (10), fore (8), hand (4)."""
    return make_arm()


@pytest.fixture
def biped() -> Skeleton:
    return biped_skeleton()
