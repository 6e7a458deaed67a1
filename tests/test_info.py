"""`twofold info`: the facts about a model and the warnings its evaluation raises."""

from __future__ import annotations

import numpy as np

from twofold.info import format_info, model_info
from twofold.model import Group, KeyDrawing, Model, Stroke


def test_facts_of_the_head(head_model: Model) -> None:
    info = model_info(head_model)
    assert [s.id for s in info.strokes] == [s.id for s in head_model.strokes]
    head = next(s for s in info.strokes if s.id == "head")
    assert set(head.drawn_views) == {(0.0, 0.0), (90.0, 0.0), (0.0, -90.0)}
    assert head.derived_views["reverse"] == 3  # one per drawn view; the top view's lands at pitch +90
    assert head.derived_views["pole"] == 2 * 24 - 2  # both pole rows, less the drawn and reversed views
    np.testing.assert_allclose(head.anchor_xyz, (0.0, 0.0, 0.0), atol=1e-9)
    assert info.warnings == ()
    text = format_info(info, "head.json")
    assert "3 drawn key views per stroke" in text.replace("3.00", "3") and "warnings: none" in text


def test_a_stroke_drawn_in_one_view_is_warned_about(ellipse_points) -> None:
    m = Model((Stroke("blob", (KeyDrawing(0, 0, ellipse_points(8, 20, 20)),)),))
    (warning,) = model_info(m).warnings
    assert "'blob'" in warning and "one view only" in warning


def test_small_strokes_whose_views_disagree_are_warned_about(ellipse_points) -> None:
    # a 10 px dot drawn at x = 0 from the front and at x = 60 from the side: no 3D point fits both far
    # from the views' lines once the top view puts it at the origin
    e = ellipse_points(8, 10, 10)
    keys = (KeyDrawing(0, 0, e), KeyDrawing(90, 0, e + [60.0, 0.0]), KeyDrawing(0, -90, e + [0.0, -60.0]))
    (warning,) = model_info(Model((Stroke("dot", keys),))).warnings
    assert "'dot'" in warning and "disagree" in warning


def test_a_big_silhouette_may_move_a_little_between_views(ellipse_points) -> None:
    # the same 30 px disagreement on a shape of radius 150 is the outline changing, not an error
    e = ellipse_points(12, 150, 150)
    keys = (KeyDrawing(0, 0, e), KeyDrawing(90, 0, e + [30.0, 0.0]), KeyDrawing(0, -90, e + [0.0, -30.0]))
    assert model_info(Model((Stroke("face", keys),))).warnings == ()


def test_group_members_without_anchor_are_warned_about(ellipse_points) -> None:
    e = ellipse_points(8, 10, 10)
    a = Stroke("a", (KeyDrawing(0, 0, e), KeyDrawing(90, 0, e)))
    b = Stroke("b", (KeyDrawing(0, 0, e), KeyDrawing(90, 0, e)), anchor="none")
    info = model_info(Model((a, b), groups=(Group("pair", ("a", "b")),)))
    assert any("group 'pair'" in w and "'b'" in w for w in info.warnings)
    assert info.strokes[0].group == "pair"
