"""Row-by-row interpolation over 2, 3 or 4 surrounding key views, linear or Kochanek–Bartels cubic."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from twofold.errors import ModelError
from twofold.evaluate.grid import GridWeights
from twofold.io.jsonfile import document_from_model, model_from_document
from twofold.model import DeriveSwitches, KeyDrawing, KochanekBartels, Model, Stroke

GRID = np.array([[0.0, 0.0], [45.0, 0.0], [0.0, -30.0], [45.0, -30.0]])
AXIS = np.array([[0.0, 0.0], [45.0, 0.0], [90.0, 0.0], [180.0, 0.0]])
L = np.array([[0.0, 0.0], [45.0, 0.0], [0.0, -30.0]])
CUBIC = KochanekBartels()


def blend(g: GridWeights, yaw: float, pitch: float, values: np.ndarray) -> float:
    idx, w = g.query(yaw, pitch)
    return float((w[0] * values[idx[0]]).sum())


@pytest.mark.parametrize("views", [GRID, AXIS, L], ids=["grid", "axis", "L"])
@pytest.mark.parametrize("cubic", [None, CUBIC], ids=["linear", "cubic"])
def test_keys_are_reproduced_and_weights_sum_to_one(views: np.ndarray, cubic: KochanekBartels | None) -> None:
    g = GridWeights([views], cubic)
    for k, (yaw, pitch) in enumerate(views):
        idx, w = g.query(yaw, pitch)
        got = np.zeros(len(views))
        np.add.at(got, idx[0], w[0])
        np.testing.assert_allclose(got, np.eye(len(views))[k], atol=1e-12)
    for yaw in np.linspace(-180, 180, 37):
        for pitch in (-40.0, -30.0, -12.0, 0.0, 20.0):
            assert g.query(yaw, pitch)[1].sum() == pytest.approx(1.0)


def test_the_paper_cases_use_two_three_or_four_frames() -> None:
    def used(views: np.ndarray, yaw: float, pitch: float) -> int:
        return int((GridWeights([views]).query(yaw, pitch)[1] > 1e-12).sum())

    assert used(AXIS, 20, 0) == 2
    assert used(GRID, 20, -10) == 4
    assert used(L, 20, -10) == 3


def test_linear_grid_is_bilinear() -> None:
    values = np.array([0.0, 1.0, 2.0, 3.0])  # f = yaw/45 + 2·(−pitch/30)
    g = GridWeights([GRID])
    assert blend(g, 15, -10, values) == pytest.approx(15 / 45 + 2 * 10 / 30)


@given(st.floats(-179, 179))
def test_yaw_is_periodic(yaw: float) -> None:
    g = GridWeights([AXIS], CUBIC)
    values = np.array([0.0, 1.0, 4.0, 2.0])
    assert blend(g, yaw, 0, values) == pytest.approx(blend(g, yaw + 360, 0, values), abs=1e-9)


def test_the_cubic_has_no_kink_at_the_keys_and_the_linear_does() -> None:
    values = np.array([0.0, 1.0, 4.0, 2.0])
    h = 1e-4

    def slopes(cubic: KochanekBartels | None, at: float) -> tuple[float, float]:
        g = GridWeights([AXIS], cubic)
        f0 = blend(g, at, 0, values)
        return (f0 - blend(g, at - h, 0, values)) / h, (blend(g, at + h, 0, values) - f0) / h

    for key in (45.0, 90.0):
        left, right = slopes(CUBIC, key)
        assert left == pytest.approx(right, rel=1e-3, abs=1e-4)
        left, right = slopes(None, key)
        assert abs(left - right) > 1e-3


def test_tension_one_stops_at_the_keys() -> None:
    values = np.array([0.0, 1.0, 4.0, 2.0])
    g = GridWeights([AXIS], KochanekBartels(tension=1.0))
    h = 1e-4
    assert abs(blend(g, 45 + h, 0, values) - blend(g, 45, 0, values)) / h < 1e-3  # zero tangent at the key


def test_a_model_with_the_grid_scheme_reproduces_its_keys() -> None:
    t = np.linspace(0, 2 * np.pi, 10, endpoint=False)
    keys = tuple(KeyDrawing(y, p, np.c_[(30 + y / 3) * np.sin(t), -(20 - p / 3) * np.cos(t)]) for y, p in GRID)
    m = Model((Stroke("s", keys, derive=DeriveSwitches(False, False, False)),),
              view_interpolation="grid", cubic=CUBIC)
    for k in keys:
        got = m.pose(k.yaw_deg, k.pitch_deg).drawable("s").points[::3]
        np.testing.assert_allclose(got - got.mean(axis=0), k.points - k.points.mean(axis=0), atol=1e-9)
    again = model_from_document(document_from_model(m))
    assert again == m


def test_a_cubic_needs_the_grid_scheme() -> None:
    t = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    s = Stroke("s", (KeyDrawing(0, 0, np.c_[np.sin(t), np.cos(t)] * 10),))
    with pytest.raises(ModelError, match="/interpolation/curve"):
        Model((s,), cubic=CUBIC).pose(0, 0)
