"""Quaternion kernels: agreement with scipy and with twofold's view matrices, slerp, squad, swing–twist."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from twofold.evaluate.views import rotation
from twofold.skeleton.quaternions import (
    align_signs,
    axis_angle,
    nlerp,
    quat_angle,
    quat_conjugate,
    quat_from_matrix,
    quat_from_rotvec,
    quat_multiply,
    quat_power,
    quat_rotate,
    quat_to_matrix,
    quat_to_rotvec,
    rotation_between,
    slerp,
    squad,
    squad_controls,
    swing_twist,
    twist_angle,
)

from skeleton_cases import angles, quaternions, same_rotation, unit_vectors


@given(quaternions)
def test_matrix_agrees_with_scipy(q: np.ndarray) -> None:
    scipy_q = np.r_[q[1:], q[0]]  # scipy is scalar-last
    np.testing.assert_allclose(quat_to_matrix(q), Rotation.from_quat(scipy_q).as_matrix(), atol=1e-12)


@given(quaternions)
def test_matrix_round_trip(q: np.ndarray) -> None:
    assert same_rotation(quat_from_matrix(quat_to_matrix(q)), q, 1e-12)
    assert quat_from_matrix(quat_to_matrix(q))[0] >= 0.0


def test_matrix_round_trip_near_half_turns() -> None:
    for axis in np.eye(3):
        q = axis_angle(axis, 180.0)
        assert same_rotation(quat_from_matrix(quat_to_matrix(q)), q, 1e-12)


@given(angles)
def test_axis_angle_is_twofolds_ry_and_rx(a: float) -> None:
    np.testing.assert_allclose(quat_to_matrix(axis_angle((0, 1, 0), a)), rotation(a, 0.0), atol=1e-12)
    np.testing.assert_allclose(quat_to_matrix(axis_angle((1, 0, 0), a)), rotation(0.0, a), atol=1e-12)


def test_positive_z_turn_is_clockwise_on_screen() -> None:
    # y is down: (1, 0) going to (0, 1) is clockwise as seen
    np.testing.assert_allclose(quat_rotate(axis_angle((0, 0, 1), 90.0), [1.0, 0.0, 0.0]), [0.0, 1.0, 0.0], atol=1e-12)


@given(quaternions, quaternions)
def test_product_is_matrix_product(p: np.ndarray, q: np.ndarray) -> None:
    np.testing.assert_allclose(quat_to_matrix(quat_multiply(p, q)), quat_to_matrix(p) @ quat_to_matrix(q), atol=1e-12)
    np.testing.assert_allclose(quat_multiply(q, quat_conjugate(q)), [1, 0, 0, 0], atol=1e-12)


@given(quaternions, st.tuples(*[st.floats(-5, 5)] * 3))
def test_rotate_is_matrix_times_vector(q: np.ndarray, v: tuple[float, float, float]) -> None:
    np.testing.assert_allclose(quat_rotate(q, v), quat_to_matrix(q) @ np.array(v), atol=1e-11)


@given(quaternions)
def test_rotvec_round_trip(q: np.ndarray) -> None:
    assert same_rotation(quat_from_rotvec(quat_to_rotvec(q)), q, 1e-12)
    assert np.linalg.norm(quat_to_rotvec(q)) == pytest.approx(float(quat_angle(q)), abs=1e-12)


@given(quaternions, quaternions)
def test_slerp_ends_and_constant_speed(p: np.ndarray, q: np.ndarray) -> None:
    assert same_rotation(slerp(p, q, 0.0), p)
    assert same_rotation(slerp(p, q, 1.0), q)
    total = float(quat_angle(quat_multiply(quat_conjugate(p), q)))
    for u in (0.25, 0.5, 0.8):
        part = float(quat_angle(quat_multiply(quat_conjugate(p), slerp(p, q, u))))
        assert part == pytest.approx(u * total, abs=1e-7)


@given(quaternions, quaternions, st.floats(0.0, 1.0))
def test_nlerp_is_on_slerps_path(p: np.ndarray, q: np.ndarray, u: float) -> None:
    n = nlerp(p, q, u)
    # on the great circle through p and q: n is a combination of p and the (sign-aligned) q
    q = q if np.dot(p, q) >= 0 else -q
    basis = np.stack([p, q], axis=1)
    coef, *_ = np.linalg.lstsq(basis, n, rcond=None)
    np.testing.assert_allclose(basis @ coef, n, atol=1e-9)


@given(quaternions, st.floats(0.0, 1.0))
def test_power_is_slerp_from_identity(q: np.ndarray, t: float) -> None:
    assert same_rotation(quat_power(q, t), slerp([1.0, 0, 0, 0], q, t), 1e-9)


@given(st.lists(quaternions, min_size=2, max_size=6))
def test_squad_passes_through_keys(keys: list[np.ndarray]) -> None:
    q = align_signs(np.stack(keys))
    s = squad_controls(q)
    for k in range(len(q) - 1):
        assert same_rotation(squad(q[k], q[k + 1], s[k], s[k + 1], 0.0), q[k])
        assert same_rotation(squad(q[k], q[k + 1], s[k], s[k + 1], 1.0), q[k + 1])


@given(unit_vectors, unit_vectors)
def test_rotation_between_turns_u_onto_v(u: np.ndarray, v: np.ndarray) -> None:
    np.testing.assert_allclose(quat_rotate(rotation_between(u, v), u), v, atol=1e-9)


def test_rotation_between_opposite_directions() -> None:
    for u in np.eye(3):
        np.testing.assert_allclose(quat_rotate(rotation_between(u, -u), u), -u, atol=1e-12)


@given(quaternions, unit_vectors)
def test_swing_twist_recomposes(q: np.ndarray, axis: np.ndarray) -> None:
    swing, twist = swing_twist(q, axis)
    assert same_rotation(quat_multiply(swing, twist), q, 1e-9)
    # the twist turns about the axis, the swing about an axis ⟂ to it
    np.testing.assert_allclose(np.cross(twist[1:], axis), 0.0, atol=1e-9)
    assert abs(float(np.dot(swing[1:], axis))) < 1e-9


@given(angles, unit_vectors)
def test_twist_angle_of_a_pure_twist(a: float, axis: np.ndarray) -> None:
    assert np.degrees(float(twist_angle(axis_angle(axis, a), axis))) == pytest.approx(a, abs=1e-7)
