"""Subdivision curves with local tension (Di Fiore et al. §3.3)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from twofold.evaluate.curves import subdivision_matrix, subdivision_to_bezier
from twofold.io.jsonfile import document_from_model, model_from_document
from twofold.model import KeyDrawing, Model, Stroke

SQUARE = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 100.0]])


def nearest(refined: np.ndarray, p: np.ndarray) -> float:
    return float(np.linalg.norm(refined - p, axis=1).min())


@given(st.integers(3, 12), st.booleans(), st.lists(st.floats(0, 1), min_size=12, max_size=12))
def test_rows_are_affine_combinations(n: int, closed: bool, tension: list[float]) -> None:
    m = subdivision_matrix(n, closed, np.array(tension[:n]))
    np.testing.assert_allclose(m.sum(axis=1), 1.0)


def test_tension_one_passes_through_the_points_and_zero_cuts_corners() -> None:
    through = subdivision_matrix(4, True, np.ones(4)) @ SQUARE
    assert max(nearest(through, p) for p in SQUARE) < 1e-9
    approx = subdivision_matrix(4, True, np.zeros(4)) @ SQUARE
    assert min(nearest(approx, p) for p in SQUARE) > 10  # a B-spline stays inside the control polygon


def test_local_tension_pulls_the_curve_to_one_point_only() -> None:
    refined = subdivision_matrix(4, True, np.array([1.0, 0.0, 0.0, 0.0])) @ SQUARE
    assert nearest(refined, SQUARE[0]) < 1e-9
    assert nearest(refined, SQUARE[2]) > 10


def test_open_curves_keep_their_ends() -> None:
    refined = subdivision_matrix(4, False) @ SQUARE
    np.testing.assert_allclose(refined[0], SQUARE[0])
    np.testing.assert_allclose(refined[-1], SQUARE[-1])


def test_few_points_make_a_smooth_outline() -> None:
    """The refined polygon turns by small angles everywhere (no corners) at tension 0."""
    refined = subdivision_matrix(5, True) @ np.array([[0, -50], [40, -10], [30, 40], [-30, 40], [-40, -10.0]])
    d = np.diff(np.vstack([refined, refined[:1]]), axis=0)
    turn = np.abs(np.angle(np.exp(1j * np.diff(np.unwrap(np.arctan2(d[:, 1], d[:, 0]))))))
    assert turn.max() < np.radians(15)


def test_bezier_layout() -> None:
    assert subdivision_to_bezier(SQUARE, True).shape == (3 * 32, 2)
    assert subdivision_to_bezier(SQUARE, False).shape == (3 * 24 + 1, 2)


def test_a_subdivision_stroke_poses_and_round_trips() -> None:
    keys = (KeyDrawing(0, 0, SQUARE - 50, tension=[1, 0, 0, 0]), KeyDrawing(90, 0, SQUARE * [0.5, 1] - [25, 50],
                                                                        tension=[1, 0, 0, 0]))
    m = Model((Stroke("blob", keys, curve="subdivision"),))
    d = m.pose(45, 0).drawable("blob")
    assert d.points.shape == (96, 2) and d.closed
    front = m.pose(0, 0).drawable("blob").points - 256
    assert nearest(front, SQUARE[0] - 50) < 1e-6  # the tension-1 corner is on the curve
    assert model_from_document(document_from_model(m)) == m


def test_tension_count_must_match() -> None:
    from twofold.errors import ModelError

    with pytest.raises(ModelError, match="tensions, but the key has 4 points"):
        Model((Stroke("b", (KeyDrawing(0, 0, SQUARE, tension=[0, 1]),), curve="subdivision"),)).pose(0, 0)
