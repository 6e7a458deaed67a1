"""Joint limits: clamping lands inside, inside rotations are left alone, the nearest bound is chosen."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from skeleton_cases import quaternions, rot, same_rotation, unit_vectors

from twofold.skeleton import ConeLimit, HingeLimit
from twofold.skeleton.quaternions import quat_angle, quat_rotate, swing_twist

hinges = st.tuples(unit_vectors, st.floats(-170, 0), st.floats(0, 170)).map(
    lambda a: HingeLimit(tuple(a[0]), a[1], a[2]))  # type: ignore[arg-type]
cones = st.tuples(st.floats(0, 170), st.floats(-170, 0), st.floats(0, 170)).map(lambda a: ConeLimit(*a))


@given(hinges, quaternions)
def test_hinge_clamp_is_inside_and_idempotent(limit: HingeLimit, q: np.ndarray) -> None:
    c = limit.clamp(q)
    assert limit.violation_deg(c) < 1e-6
    assert same_rotation(limit.clamp(c), c)


@given(cones, quaternions, unit_vectors)
def test_cone_clamp_is_inside_and_idempotent(limit: ConeLimit, q: np.ndarray, direction: np.ndarray) -> None:
    c = limit.clamp(q, direction)
    assert limit.violation_deg(c, direction) < 1e-6
    assert same_rotation(limit.clamp(c, direction), c, 1e-9)


def test_hinge_keeps_inside_angles_and_picks_the_nearer_bound() -> None:
    knee = HingeLimit((1.0, 0.0, 0.0), 0.0, 150.0)
    assert same_rotation(knee.clamp(rot((1, 0, 0), 90.0)), rot((1, 0, 0), 90.0))
    assert knee.angle_deg(knee.clamp(rot((1, 0, 0), -20.0))) == pytest.approx(0.0, abs=1e-9)
    # −170° is 40° past 150 around the circle, but 170° before 0
    assert knee.angle_deg(knee.clamp(rot((1, 0, 0), -170.0))) == pytest.approx(150.0)
    # a turn about another axis is projected onto the hinge
    assert same_rotation(knee.clamp(rot((0, 1, 0), 30.0)), rot((1, 0, 0), 0.0))
    assert knee.violation_deg(rot((1, 0, 0), 160.0)) == pytest.approx(10.0)


def test_cone_shortens_the_swing_and_clamps_the_twist() -> None:
    shoulder = ConeLimit(45.0, -10.0, 10.0)
    down = np.array([0.0, 1.0, 0.0])
    c = shoulder.clamp(rot((1, 0, 0), 80.0), down)
    np.testing.assert_allclose(quat_rotate(c, down), quat_rotate(rot((1, 0, 0), 45.0), down), atol=1e-12)
    twisted = shoulder.clamp(rot((0, 1, 0), 30.0), down)
    assert np.degrees(float(quat_angle(twisted))) == pytest.approx(10.0)
    swing, _ = swing_twist(shoulder.clamp(rot((0, 0, 1), 20.0), down), down)
    assert np.degrees(float(quat_angle(swing))) == pytest.approx(20.0)
    assert shoulder.violation_deg(rot((1, 0, 0), 50.0), down) == pytest.approx(5.0)
