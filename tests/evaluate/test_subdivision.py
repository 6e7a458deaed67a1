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


def on_curve(bezier: np.ndarray) -> np.ndarray:
    """The refined polygon back from its straight-segment Bézier layout."""
    return bezier[::3]


def tangent_at(poly: np.ndarray, k: int, closed: bool = True) -> np.ndarray:
    m = len(poly)
    d = poly[(k + 1) % m] - poly[(k - 1) % m] if closed or 0 < k < m - 1 else (
        poly[1] - poly[0] if k == 0 else poly[-1] - poly[-2])
    return d / np.linalg.norm(d)


@pytest.mark.parametrize("tension", [0.0, 0.5, 1.0])
@pytest.mark.parametrize("normal_deg", [0.0, 30.0, -70.0])
def test_a_prescribed_normal_is_the_curve_normal_at_its_point(tension: float, normal_deg: float) -> None:
    from twofold.evaluate.curves import SUBDIVISION_LEVELS, normal_offsets

    normals = np.array([normal_deg, np.nan, np.nan, np.nan])
    offsets = normal_offsets(SQUARE, normals, True)
    poly = on_curve(subdivision_to_bezier(SQUARE, True, np.full(4, tension), offsets))
    t = tangent_at(poly, 0)
    n = np.array([np.cos(np.radians(normal_deg)), np.sin(np.radians(normal_deg))])
    assert abs(float(t @ n)) < 1e-9  # the tangent is perpendicular to the prescribed normal
    # the other corners are not held: the curve there is the plain one
    plain = on_curve(subdivision_to_bezier(SQUARE, True, np.full(4, tension)))
    k = 2 * 2**SUBDIVISION_LEVELS
    np.testing.assert_allclose(tangent_at(poly, k), tangent_at(plain, k), atol=0.05)


def test_normals_at_open_ends_and_free_points_change_nothing_else() -> None:
    from twofold.evaluate.curves import normal_offsets

    line = np.array([[0.0, 0.0], [50.0, -40.0], [100.0, 0.0]])
    offsets = normal_offsets(line, np.array([-45.0, np.nan, np.nan]), False)
    poly = on_curve(subdivision_to_bezier(line, False, None, offsets))
    np.testing.assert_allclose(poly[0], line[0])  # the end stays
    n = np.array([np.cos(np.radians(-45.0)), np.sin(np.radians(-45.0))])
    assert abs(float(tangent_at(poly, 0, closed=False) @ n)) < 1e-9
    free = subdivision_to_bezier(line, False, None, normal_offsets(line, np.full(3, np.nan), False))
    np.testing.assert_allclose(free, subdivision_to_bezier(line, False))


@given(st.floats(-180, 180), st.floats(-90, 90))
def test_normals_turn_with_the_drawing(turn_deg: float, normal_deg: float) -> None:
    from twofold.evaluate.curves import normal_offsets

    c, s = np.cos(np.radians(turn_deg)), np.sin(np.radians(turn_deg))
    r = np.array([[c, -s], [s, c]])
    normals = np.array([normal_deg, np.nan, normal_deg + 40.0, np.nan])
    a = subdivision_to_bezier(SQUARE, True, None, normal_offsets(SQUARE, normals, True))
    b = subdivision_to_bezier(SQUARE @ r.T, True, None, normal_offsets(SQUARE @ r.T, normals + turn_deg, True))
    np.testing.assert_allclose(a @ r.T, b, atol=1e-7)


def leaf(normals: list[float | None] | None, symmetric: bool = False) -> Model:
    from twofold.model import DeriveSwitches

    pts = np.array([[0.0, -60.0], [30.0, 0.0], [0.0, 60.0], [-30.0, 0.0]])
    arr = None if normals is None else np.array([np.nan if v is None else v for v in normals])
    keys = (KeyDrawing(0, 0, pts, tension=np.array([1.0, 0.0, 1.0, 0.0]), normals=arr),
            KeyDrawing(60, 0, pts * [0.5, 1.0], tension=np.array([1.0, 0.0, 1.0, 0.0]), normals=arr))
    return Model((Stroke("leaf", keys, curve="subdivision", derive=DeriveSwitches(False, False, symmetric)),))


def test_normals_round_trip_and_shape_the_outline_in_a_model() -> None:
    m = leaf([-60.0, None, 120.0, None])  # the tips lean: their normals are tilted 30° from the leaf's axis
    again = model_from_document(document_from_model(m))
    key = again.stroke("leaf").keys[0]
    assert key.normals is not None and np.isnan(key.normals[1]) and key.normals[2] == 120.0
    assert document_from_model(m)["strokes"][0]["keys"][0]["normals"] == [-60, None, 120, None]
    held = m.pose(0, 0).drawable("leaf").points
    plain = leaf(None).pose(0, 0).drawable("leaf").points
    assert np.abs(held - plain).max() > 2.0  # the normals change the outline
    # the top tip (the first control point; tension 1, so the curve passes through it) has that normal
    poly = held[::3]
    (top,) = np.flatnonzero(np.all(np.isclose(poly, [256.0, 196.0]), axis=1))
    n = np.array([np.cos(np.radians(-60.0)), np.sin(np.radians(-60.0))])
    assert abs(float(tangent_at(poly, int(top)) @ n)) < 1e-6


def test_a_symmetric_key_mirrors_its_normals() -> None:
    m = leaf([30.0, None, None, None], symmetric=True)
    half = np.array([m.canvas.width / 2, m.canvas.height / 2])
    drawn = m.pose(60, 0).drawable("leaf").points[::3] - half  # the drawn key
    derived = m.pose(-60, 0).drawable("leaf").points[::3] - half  # its mirror image, with the normal mirrored
    mirrored = derived * [-1, 1]
    # the same outline up to where it starts and which way it runs
    assert max(float(np.linalg.norm(drawn - p, axis=1).min()) for p in mirrored) < 1e-6
    assert max(float(np.linalg.norm(mirrored - p, axis=1).min()) for p in drawn) < 1e-6


def test_normals_on_a_spline_are_refused() -> None:
    from twofold.errors import ModelError

    pts = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
    m = Model((Stroke("s", (KeyDrawing(0, 0, pts, normals=np.array([0.0, 0.0, 0.0])),)),))
    with pytest.raises(ModelError, match="normals are for subdivision curves"):
        m.pose(0, 0)
