"""Artist control (Rivers §4): overlap constraints, visibility, same-depth, hysteresis, mirrors, Booleans."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import shapely

from twofold.errors import ModelError
from twofold.evaluate.ordering import hysteresis_order
from twofold.evaluate.regions import RegionSet
from twofold.io.resample import flatten_bezier
from twofold.model import KeyDrawing, Model, OverlapConstraint, Region, Stroke, Style, VisibilityRule
from twofold.turntable import turntable

BOX = Region([[-45.0, -30.0], [45.0, -30.0], [45.0, 30.0], [-45.0, 30.0]])


def disc(sid: str, cx: float, r: float, depth_z: float, **fields: object) -> Stroke:
    """A disc whose anchor is at (cx, 0, depth_z): drawn in front and side views."""
    t = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    e = np.c_[r * np.sin(t), -r * np.cos(t)]
    keys = (KeyDrawing(0, 0, e + [cx, 0.0]), KeyDrawing(90, 0, e + [depth_z, 0.0]))
    return Stroke(sid, keys, **fields)


def outline(frame, sid: str) -> shapely.Geometry:
    """The filled region a drawable paints (even-odd over its subpaths), from its flattened curves."""
    d = frame.drawable(sid)
    geom = shapely.Polygon()
    for part in d.parts():
        geom = geom.symmetric_difference(shapely.Polygon(flatten_bezier(part, d.closed)))
    return geom


def area(frame, sid: str) -> float:
    return float(outline(frame, sid).area)


# --- regions -------------------------------------------------------------------------------------------


def test_regions_include_their_border_and_cross_the_yaw_seam() -> None:
    rs = RegionSet([BOX.points, np.array([[170.0, -10.0], [190.0, -10.0], [190.0, 10.0], [170.0, 10.0]])])
    assert rs.contains(0, 0).tolist() == [True, False]
    assert rs.contains(45, 30).tolist() == [True, False]  # a corner
    assert rs.contains(50, 0).tolist() == [False, False]
    assert rs.contains(-175, 0).tolist() == [False, True]  # 185 is −175
    assert rs.contains(175, 5).tolist() == [False, True]
    assert rs.contains(-165, 0).tolist() == [False, False]


# --- overlap constraints ---------------------------------------------------------------------------------


def test_a_constraint_overrides_depth_only_inside_its_region() -> None:
    front, back = disc("front", 0, 30, 40), disc("back", 0, 20, -40)
    m = Model((front, back), constraints=(OverlapConstraint("back", "front", BOX),))
    assert m.pose(0, 0).order == ["front", "back"]  # the constraint wins over depth
    assert m.pose(60, 0).order == ["back", "front"]  # outside the box: depth order


def test_constrained_order_is_otherwise_the_depth_order() -> None:
    strokes = tuple(disc(f"s{i}", 0, 10, z) for i, z in enumerate([30.0, 20.0, 10.0, 0.0]))  # s0 nearest
    m = Model(strokes, constraints=(OverlapConstraint("s3", "s2", BOX),))
    assert m.pose(0, 0).order == ["s2", "s3", "s1", "s0"]


def test_a_cycle_drops_its_most_recent_constraint_with_a_warning() -> None:
    a, b = disc("a", 0, 10, 10), disc("b", 0, 10, -10)
    m = Model((a, b), constraints=(OverlapConstraint("b", "a", BOX, id="first"),
                                    OverlapConstraint("a", "b", BOX, id="second")))
    frame = m.pose(0, 0)
    assert frame.order == ["a", "b"]  # "first" holds: b above a
    assert len(frame.warnings) == 1 and "second" in frame.warnings[0]


def test_constraints_naming_missing_strokes_are_model_errors() -> None:
    with pytest.raises(ModelError, match="/constraints/0/below: .*'nope'"):
        Model((disc("a", 0, 10, 0),), constraints=(OverlapConstraint("a", "nope", BOX),)).pose(0, 0)


# --- visibility ---------------------------------------------------------------------------------------------


def test_later_visibility_rules_override_earlier_ones() -> None:
    inner = Region([[-10.0, -10.0], [10.0, -10.0], [10.0, 10.0], [-10.0, 10.0]])
    s = disc("s", 0, 10, 0, visibility=(VisibilityRule(False, BOX), VisibilityRule(True, inner)))
    m = Model((s,))
    assert m.pose(0, 0).order == ["s"]
    assert m.pose(30, 0).order == []
    assert m.pose(90, 0).order == ["s"]


def test_complementary_appearances_switch_cleanly() -> None:
    """A stylised mouth near the front, a plain one elsewhere: exactly one is shown in every view."""
    fancy = disc("fancy", 0, 10, 50, visible=False, visibility=(VisibilityRule(True, BOX),))
    plain = disc("plain", 0, 8, 50, visibility=(VisibilityRule(False, BOX),))
    m = Model((fancy, plain))
    for yaw in np.arange(-180, 180, 2.5):
        shown = m.pose(float(yaw), 0).order
        assert len(shown) == 1
        assert shown == (["fancy"] if abs(yaw) <= 45 else ["plain"])


# --- same depth, hysteresis ----------------------------------------------------------------------------------


def test_a_glued_stroke_is_painted_just_above_its_base() -> None:
    eye, pupil, head = disc("eye", 0, 10, 60), disc("pupil", 0, 4, -100, same_depth_as="eye"), disc("head", 0, 50, 0)
    m = Model((pupil, eye, head))
    for yaw in (0, 45, 135, 180):
        order = m.pose(yaw, 0).order
        assert order.index("pupil") == order.index("eye") + 1, (yaw, order)


def test_same_depth_cycles_are_model_errors() -> None:
    a, b = disc("a", 0, 10, 0, same_depth_as="b"), disc("b", 0, 10, 0, same_depth_as="a")
    with pytest.raises(ModelError, match="cycle"):
        Model((a, b)).pose(0, 0)


def test_hysteresis_keeps_the_previous_order_inside_the_band() -> None:
    depth = np.array([0.0, 1.0, 10.0])
    assert hysteresis_order(depth, [1, 0, 2], band=2.0) == [1, 0, 2]  # 0 and 1 are within the band
    assert hysteresis_order(depth, [1, 0, 2], band=0.5) == [0, 1, 2]  # outside it depth decides
    assert hysteresis_order(depth, [2, 1, 0], band=2.0) == [1, 0, 2]  # far apart: reordered


def test_turning_back_and_forth_across_a_crossing_never_flickers() -> None:
    """Two strokes at nearly one depth, turned to and fro across the yaw where their depths cross."""
    a, b = disc("a", -1, 10, 0.5), disc("b", 1, 10, -0.5)  # depths cross at yaw −26.57°
    crossing = float(np.degrees(np.arctan2(-0.5, 1.0)))
    wiggle = [crossing + (0.3 if i % 2 else -0.3) for i in range(20)]

    def changes(model: Model) -> int:
        previous, orders = None, []
        for yaw in wiggle:
            previous = model.pose(yaw, 0, previous=previous)
            orders.append(tuple(previous.order))
        return sum(o1 != o2 for o1, o2 in zip(orders, orders[1:]))

    assert changes(Model((a, b), depth_hysteresis_px=2.0)) == 0
    assert changes(Model((a, b), depth_hysteresis_px=0.0)) == len(wiggle) - 1
    # where the depths are far apart the depth decides, hysteresis or not
    m = Model((disc("a", -10, 10, 5), disc("b", 10, 10, -5)), depth_hysteresis_px=2.0)
    assert m.pose(crossing + 60, 0, previous=m.pose(crossing - 60, 0)).order != m.pose(crossing - 60, 0).order


def test_a_turntable_carries_the_previous_order() -> None:
    a, b = disc("a", -10, 10, 5), disc("b", 10, 10, -5)  # depths 22 px apart at most: the band is small
    orders = [tuple(f.order) for f in turntable(Model((a, b), depth_hysteresis_px=2.0), frames=720, pitch=0)]
    assert sum(o1 != o2 for o1, o2 in zip(orders, orders[1:])) == 2  # once at each crossing


# --- mirror partners ------------------------------------------------------------------------------------------


def test_a_mirror_partner_is_its_source_mirrored() -> None:
    left = disc("eye_l", -40, 10, 60, style=Style(fill="#0000ff"))
    right = Stroke("eye_r", (), mirror_of="eye_l", style=Style(fill="#ff0000"))
    m = Model((left, right))
    for yaw, pitch in [(0, 0), (30, -20), (-70, 10), (150, 45)]:
        l_pts = m.pose(yaw, pitch).drawable("eye_l").points - 256
        r_pts = m.pose(-yaw, pitch).drawable("eye_r").points - 256
        # the right eye at −yaw is the left eye at yaw mirrored (as point sets)
        got = np.sort(np.round(r_pts * [-1, 1], 6), axis=0)
        want = np.sort(np.round(l_pts, 6), axis=0)
        np.testing.assert_allclose(got, want, atol=1e-6)
    assert m.pose(0, 0).drawable("eye_r").style.fill == "#ff0000"


def test_a_mirror_partner_with_keys_of_its_own_is_refused() -> None:
    left = disc("eye_l", -40, 10, 60)
    right = dataclasses.replace(left, id="eye_r", mirror_of="eye_l")
    with pytest.raises(ModelError, match="mirror partner has no keys"):
        Model((left, right)).pose(0, 0)


# --- Booleans ---------------------------------------------------------------------------------------------------


def test_union_intersection_and_difference() -> None:
    a, b = disc("a", -10, 20, 0), disc("b", 10, 20, 0)
    pa, pb = outline(Model((a,)).pose(0, 0), "a"), outline(Model((b,)).pose(0, 0), "b")
    for expr, want in [("a + b", pa.union(pb).area), ("a ∩ b", pa.intersection(pb).area),
                       ("a - b", pa.difference(pb).area), ("a | b", pa.union(pb).area), ("a & b", pa.intersection(pb).area)]:
        c = disc("c", 0, 5, 0, boolean=expr)
        got = area(Model((a, b, c)).pose(0, 0), "c")
        assert got == pytest.approx(want, rel=0.03), expr


def test_operands_can_be_hidden_helpers_and_the_result_is_one_shape() -> None:
    left = disc("l", -15, 20, 0, visible=False)
    right = disc("r", 15, 20, 0, visible=False)
    body = disc("body", 0, 5, 30, boolean="l + r", style=Style(fill="#00ff00"))
    frame = Model((left, right, body)).pose(0, 0)
    assert frame.order == ["body"]
    d = frame.drawable("body")
    assert d.subpaths == () and d.fill_rule == "evenodd"  # one ring: the union is a single shape


def test_a_difference_with_a_hole_has_two_rings() -> None:
    outer, hole = disc("outer", 0, 40, 0, visible=False), disc("hole", 0, 10, 0, visible=False)
    ring = disc("ring", 0, 5, 0, boolean="outer - hole")
    d = Model((outer, hole, ring)).pose(0, 0).drawable("ring")
    assert len(d.parts()) == 2


@pytest.mark.parametrize("expr, message", [
    ("a + ", "column 5"), ("a + (b", "column 7"), ("a + nope", "no stroke has the id or name 'nope'"),
])
def test_bad_expressions_are_model_errors_with_the_column(expr: str, message: str) -> None:
    a, b = disc("a", 0, 10, 0), disc("b", 0, 10, 0, boolean=expr)
    with pytest.raises(ModelError, match=message.replace("(", r"\(")):
        Model((a, b)).pose(0, 0)


def test_boolean_cycles_are_model_errors() -> None:
    a, b = disc("a", 0, 10, 0, boolean="a + b"), disc("b", 0, 10, 0, boolean="b * a")
    with pytest.raises(ModelError, match="cycle"):
        Model((a, b)).pose(0, 0)


def test_a_stroke_may_use_itself() -> None:
    """The paper's tongue: 'tongue ∩ mouth' set on the tongue keeps the part inside the mouth."""
    mouth, tongue = disc("mouth", 0, 20, 0), disc("tongue", 0, 15, 1, boolean="tongue ∩ mouth")
    tongue = dataclasses.replace(tongue, keys=tuple(dataclasses.replace(k, points=k.points + [0, 12]) for k in tongue.keys))
    frame = Model((mouth, tongue)).pose(0, 0)
    t, mo = outline(frame, "tongue"), outline(frame, "mouth")
    assert t.area > 100 and t.difference(mo.buffer(0.5)).area < 1.0
