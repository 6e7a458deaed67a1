"""Shared cases for the skeleton tests: rotation strategies and small skeletons built in code."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from twofold.skeleton import Bone, Skeleton
from twofold.skeleton.quaternions import axis_angle, quat_normalize

finite = st.floats(-1.0, 1.0, allow_nan=False)
#: unit quaternions, spread over the sphere (normalised draws, away from zero)
quaternions = st.tuples(finite, finite, finite, finite).filter(lambda q: sum(c * c for c in q) > 1e-2).map(
    lambda q: quat_normalize(np.array(q)))
angles = st.floats(-179.0, 179.0, allow_nan=False)
unit_vectors = st.tuples(finite, finite, finite).filter(lambda v: sum(c * c for c in v) > 1e-2).map(
    lambda v: np.array(v) / np.linalg.norm(v))


def make_arm() -> Skeleton:
    """Three bones hanging down from the origin: upper (10), fore (8), hand (4)."""
    return Skeleton((
        Bone("upper", None, length=10.0),
        Bone("fore", "upper", length=8.0),
        Bone("hand", "fore", length=4.0),
    ))


def rot(axis: tuple[float, float, float], angle_deg: float) -> np.ndarray:
    """The quaternion of a turn about ``axis`` by ``angle_deg``."""
    return axis_angle(axis, angle_deg)


def same_rotation(p: np.ndarray, q: np.ndarray, atol: float = 1e-9) -> bool:
    """p and q are one rotation (q or −q)."""
    return bool(abs(abs(float(np.dot(p, q))) - 1.0) < atol)
