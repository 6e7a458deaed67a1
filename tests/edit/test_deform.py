"""The control-point group tool (Di Fiore et al. §3.2.5): select, pivot, move, rotate, scale, nest."""

from __future__ import annotations

import numpy as np
import pytest

from twofold.edit import PointGroup, Selection, deform, select_points
from twofold.errors import TwofoldError
from twofold.evaluate.pose import evaluator_for
from twofold.model import DeriveSwitches, KeyDrawing, Model, Stroke

OFF = DeriveSwitches(False, False, False)


def arm_model() -> Model:
    """An upper arm and a forearm, open lines that meet at the elbow (20, 0), drawn front and side."""
    upper = np.array([[-40.0, 0.0], [-10.0, 0.0], [20.0, 0.0]])
    fore = np.array([[20.0, 0.0], [50.0, 0.0], [80.0, 0.0]])
    return Model((Stroke("upper", (KeyDrawing(0, 0, upper), KeyDrawing(90, 0, upper * [0.2, 1])), closed=False,
                         derive=OFF),
                  Stroke("fore", (KeyDrawing(0, 0, fore), KeyDrawing(90, 0, fore * [0.2, 1])), closed=False,
                         derive=OFF)))


def test_a_rectangle_selects_points_across_strokes() -> None:
    sel = select_points(arm_model(), 0, 0, rect=(15, -5, 100, 5))
    assert dict(sel.points) == {"upper": (2,), "fore": (0, 1, 2)}
    lasso = select_points(arm_model(), 0, 0, lasso=[[-50, -5], [-5, -5], [-5, 5], [-50, 5]])
    assert dict(lasso.points) == {"upper": (0, 1)}


def test_rotating_the_forearm_about_the_elbow_keeps_the_arm_joined() -> None:
    m = arm_model()
    sel = select_points(m, 0, 0, rect=(15, -5, 100, 5))
    bent = deform(m, PointGroup(sel, pivot=(20.0, 0.0), rotate_deg=90.0), 0, 0)
    ev = evaluator_for(bent)
    fore, upper = ev.control_points("fore", 0, 0), ev.control_points("upper", 0, 0)
    np.testing.assert_allclose(fore, [[20, 0], [20, 30], [20, 60]], atol=1e-9)
    np.testing.assert_allclose(upper[2], fore[0], atol=1e-9)  # still joined at the elbow
    # stored as the key at that view, replacing the drawn one; other views keep theirs
    assert len(bent.stroke("fore").keys) == 2
    np.testing.assert_allclose(bent.stroke("fore").keys[1].points, m.stroke("fore").keys[1].points)


def test_a_deformation_in_a_new_view_adds_a_key_there() -> None:
    m = arm_model()
    moved = deform(m, PointGroup(Selection({"upper": (0,)}), pivot=(0, 0), translate=(0.0, -10.0)), 45, 0)
    assert [(k.yaw_deg, k.pitch_deg) for k in moved.stroke("upper").keys] == [(0, 0), (90, 0), (45, 0)]
    before = evaluator_for(m).control_points("upper", 45, 0)
    after = evaluator_for(moved).control_points("upper", 45, 0)
    np.testing.assert_allclose(after[0], before[0] + [0, -10], atol=1e-9)
    np.testing.assert_allclose(after[1:], before[1:], atol=1e-9)


def test_groups_nest_through_their_pivots() -> None:
    """Bend the whole arm at the shoulder, then the forearm at the elbow, which moved with it."""
    m = arm_model()
    hand = PointGroup(Selection({"fore": (1, 2)}), pivot=(20.0, 0.0), rotate_deg=90.0)
    arm = PointGroup(Selection({"upper": (1, 2), "fore": (0,)}), pivot=(-40.0, 0.0), rotate_deg=90.0,
                     children=(hand,))
    bent = deform(m, arm, 0, 0)
    ev = evaluator_for(bent)
    upper, fore = ev.control_points("upper", 0, 0), ev.control_points("fore", 0, 0)
    np.testing.assert_allclose(upper, [[-40, 0], [-40, 30], [-40, 60]], atol=1e-9)  # straight down
    np.testing.assert_allclose(fore, [[-40, 60], [-70, 60], [-100, 60]], atol=1e-9)  # then turned again


def test_scale_about_the_pivot() -> None:
    m = arm_model()
    g = PointGroup(Selection({"fore": (0, 1, 2)}), pivot=(20.0, 0.0), scale=(2.0, 1.0))
    fore = evaluator_for(deform(m, g, 0, 0)).control_points("fore", 0, 0)
    np.testing.assert_allclose(fore[:, 0], [20, 80, 140], atol=1e-9)


def test_mistakes() -> None:
    m = arm_model()
    with pytest.raises(TwofoldError, match="either a lasso polygon or a rectangle"):
        select_points(m, 0, 0)
    with pytest.raises(TwofoldError, match="no control point 9"):
        deform(m, PointGroup(Selection({"fore": (9,)}), pivot=(0, 0)), 0, 0)
    mirrored = Model((*m.strokes, Stroke("fore_r", (), mirror_of="fore")))
    with pytest.raises(TwofoldError, match="mirror partner"):
        deform(mirrored, PointGroup(Selection({"fore_r": (0,)}), pivot=(0, 0)), 0, 0)
