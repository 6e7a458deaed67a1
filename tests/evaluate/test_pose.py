"""Posing a model: keys reproduced, continuity, no collapse, depth order, groups, roll, time, errors."""

from __future__ import annotations

import copy
import dataclasses
import gc
import math
import weakref

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from twofold.errors import ModelError, TwofoldError, ViewError
from twofold.evaluate.anchors import anchor_from_views
from twofold.evaluate.curves import to_bezier
from twofold.evaluate.views import rot2, rotation
from twofold.frame import Frame
from twofold.model.core import Canvas, DeriveSwitches, Group, KeyDrawing, Model, Stroke

NO_DERIVED = DeriveSwitches(reverse=False, poles=False, symmetric=False)


def centre_of(model: Model) -> np.ndarray:
    return np.array([model.canvas.width / 2.0, model.canvas.height / 2.0])


def key_bezier(stroke: Stroke, key: KeyDrawing) -> np.ndarray:
    """A drawn key as the control polygon the frame must hold, relative to the model origin."""
    return to_bezier(np.asarray(key.points, float), stroke.curve, stroke.closed, np.asarray(key.sharp, float))


def posed(model: Model, stroke_id: str, yaw: float, pitch: float, roll: float = 0.0, time: float = 0.0) -> np.ndarray:
    """A stroke's posed control points relative to the canvas centre."""
    return model.pose(yaw, pitch, roll, time).drawable(stroke_id).points - centre_of(model)


def all_points(frame: Frame) -> dict[str, np.ndarray]:
    return {d.stroke_id: d.points for d in frame.drawables}


def max_move(a: Frame, b: Frame) -> float:
    pa, pb = all_points(a), all_points(b)
    assert pa.keys() == pb.keys()
    return max(float(np.abs(pa[k] - pb[k]).max()) for k in pa)


def angle_from_up_deg(points: np.ndarray) -> float:
    """The angle of point 0 about the points' mean, from straight up (y down), in (−180, 180]."""
    v = points[0] - points.mean(axis=0)
    return math.degrees(math.atan2(v[0], -v[1]))


# --- small models ------------------------------------------------------------------------------------


@pytest.fixture
def timed_model(ellipse_points) -> Model:
    """One stroke drawn at the front view at time 0 and time 10: bigger and moved, not turned."""
    e = ellipse_points(6, 30, 20)
    later = 1.5 * e + np.array([20.0, 10.0])
    s = Stroke("s", (KeyDrawing(0, 0, e), KeyDrawing(0, 0, later, time=10.0), KeyDrawing(90, 0, e)))
    return Model((s,))


@pytest.fixture
def free_model(ellipse_points) -> Model:
    """A stroke with anchor mode 'none', drawn at (0, 0) around (50, 0) and at (90, 0) around (−30, 20)."""
    s = Stroke("ear", (KeyDrawing(0, 0, ellipse_points(6, 10, 15, 50, 0)),
                       KeyDrawing(90, 0, ellipse_points(6, 10, 15, -30, 20))),
               anchor="none", derive=NO_DERIVED)
    return Model((s,))


@pytest.fixture
def grouped_model(make_drawn_stroke, ellipse_points) -> Model:
    """A pupil and an eye drawn with slightly disagreeing positions, grouped."""
    eye = make_drawn_stroke("eye", (20.0, -10.0, 40.0), {(0, 0): ellipse_points(8, 12, 8),
                                                         (90, 0): ellipse_points(8, 5, 8)})
    pupil = make_drawn_stroke("pupil", (22.0, -9.0, 44.0), {(0, 0): ellipse_points(8, 4, 4),
                                                            (90, 0): ellipse_points(8, 2, 4)})
    other = make_drawn_stroke("other", (-30.0, 0.0, 0.0), {(0, 0): ellipse_points(8, 4, 4),
                                                           (90, 0): ellipse_points(8, 2, 4)})
    return Model((eye, pupil, other), groups=(Group("eyeball", ("eye", "pupil")),))


# --- keys reproduced ---------------------------------------------------------------------------------


@pytest.mark.parametrize("blend", ["polar", "linear"])
def test_posing_at_a_drawn_view_gives_the_drawing_back(head_model: Model, blend: str) -> None:
    model = dataclasses.replace(head_model, shape_blend=blend)
    for stroke in model.strokes:
        for key in stroke.keys:
            np.testing.assert_allclose(posed(model, stroke.id, key.yaw_deg, key.pitch_deg), key_bezier(stroke, key),
                                       atol=1e-9, err_msg=f"{stroke.id} at {key.view}")


def test_keys_are_reproduced_in_canvas_pixels(head_model: Model) -> None:
    model = dataclasses.replace(head_model, canvas=Canvas(300.0, 200.0, None))
    frame = model.pose(0, 0)
    head = model.stroke("head")
    np.testing.assert_allclose(frame.drawable("head").points, key_bezier(head, head.keys[0]) + [150.0, 100.0],
                               atol=1e-9)
    assert frame.width == 300.0 and frame.height == 200.0 and frame.background is None


def test_a_bezier_stroke_is_reproduced_as_drawn() -> None:
    pts = np.array([[0, -20], [11, -20], [20, -11], [20, 0], [20, 11], [11, 20], [0, 20], [-11, 20],
                    [-20, 11], [-20, 0], [-20, -11], [-11, -20]], dtype=float)
    s = Stroke("b", (KeyDrawing(0, 0, pts), KeyDrawing(90, 0, pts * [0.5, 1.0] + [30.0, 0.0])), curve="bezier")
    m = Model((s,))
    np.testing.assert_allclose(posed(m, "b", 0, 0), pts, atol=1e-9)
    np.testing.assert_allclose(posed(m, "b", 90, 0), pts * [0.5, 1.0] + [30.0, 0.0], atol=1e-9)


def test_a_sharp_spline_handle_is_reproduced() -> None:
    pts = np.array([[0, -30], [30, 20], [-30, 20]], dtype=float)
    s = Stroke("t", (KeyDrawing(0, 0, pts, sharp=[True, True, True]), KeyDrawing(90, 0, pts * 0.5)))
    m = Model((s,))
    out = posed(m, "t", 0, 0)
    np.testing.assert_allclose(out, key_bezier(s, s.keys[0]), atol=1e-9)
    # fully sharp: the Bézier handles sit on their corners
    np.testing.assert_allclose(out[1], pts[0], atol=1e-9)
    np.testing.assert_allclose(out[2], pts[1], atol=1e-9)


lattice_views = st.tuples(st.integers(-11, 12).map(lambda i: 15.0 * i), st.integers(-6, 6).map(lambda i: 15.0 * i))


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(views=st.lists(lattice_views, min_size=1, max_size=4, unique=True), data=st.data())
def test_random_models_reproduce_their_keys_up_to_translation(same_point_set, views: list,
                                                             data: st.DataObject) -> None:
    """Keys drawn anywhere, with anchors that need not agree: at a drawn view, the drawn shape.

    A drawn key may be re-ordered into the stroke's correspondence (another start, the other way
    round): the same curve, so its control points are compared as a set.
    """
    n = data.draw(st.integers(3, 6))
    pt = st.tuples(st.floats(-80, 80), st.floats(-80, 80))
    keys = tuple(KeyDrawing(y, p, np.array(data.draw(st.lists(pt, min_size=n, max_size=n)))) for y, p in views)
    closed = data.draw(st.booleans())
    derive = DeriveSwitches(data.draw(st.booleans()), data.draw(st.booleans()), data.draw(st.booleans()))
    s = Stroke("s", keys, closed=closed, derive=derive)
    m = Model((s,))
    for key in keys:
        got = posed(m, "s", key.yaw_deg, key.pitch_deg)
        want = key_bezier(s, key)
        same_point_set(got - got.mean(axis=0), want - want.mean(axis=0), atol=1e-6)


# --- continuity ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("pitch", [-90.0, -60.0, -30.0, -5.0, 0.0, 5.0, 45.0, 89.0, 90.0])
def test_continuous_across_yaw_180(head_model: Model, pitch: float) -> None:
    a, b = head_model.pose(179.995, pitch), head_model.pose(-179.995, pitch)
    assert max_move(a, b) < 0.1
    assert max_move(head_model.pose(180.0, pitch), head_model.pose(-180.0, pitch)) < 1e-9


def test_small_changes_of_view_move_points_a_little(head_model: Model) -> None:
    """0.01° anywhere on a grid of views, in yaw and in pitch: every point moves less than a pixel."""
    for pitch in np.arange(-90.0, 90.1, 10.0):
        for yaw in np.arange(-180.0, 180.0, 20.0):
            base = head_model.pose(yaw, pitch)
            assert max_move(base, head_model.pose(yaw + 0.01, pitch)) < 1.0, (yaw, pitch)
            p2 = pitch - 0.01 if pitch > 0 else pitch + 0.01
            assert max_move(base, head_model.pose(yaw, p2)) < 1.0, (yaw, pitch)


@pytest.mark.parametrize("pole", [90.0, -90.0])
@pytest.mark.parametrize("yaw", [0.0, 7.5, 33.0, 90.0, 151.0, -100.0, 180.0])
def test_continuous_at_the_poles(head_model: Model, pole: float, yaw: float) -> None:
    near = pole - math.copysign(0.01, pole)
    assert max_move(head_model.pose(yaw, pole), head_model.pose(yaw, near)) < 1.0
    assert max_move(head_model.pose(yaw, pole), head_model.pose(yaw + 0.01, pole)) < 1.0


def test_fine_pitch_sweeps_have_no_jumps(head_model: Model) -> None:
    for yaw in (0.0, 5.0, 45.0, 100.0, -135.0):
        frames = [head_model.pose(yaw, p) for p in np.linspace(-90, 90, 721)]
        jumps = [max_move(a, b) for a, b in zip(frames, frames[1:])]
        assert max(jumps) < 2.0, (yaw, int(np.argmax(jumps)))


def test_continuous_in_time(timed_model: Model) -> None:
    for t in (-1.0, 0.0, 2.5, 5.0, 9.995, 10.0, 12.0):
        assert max_move(timed_model.pose(30, 10, time=t), timed_model.pose(30, 10, time=t + 0.01)) < 0.05


def line_model_with_spread_rotations() -> Model:
    """A straight stroke drawn turned by 0°, 92° and −92° in three views (no derived keys).

    Turned by 92°, the drawn order still fits better than the reversed one by less than
    DRAWN_KEEP_FACTOR, so the keys keep their order and their rotations spread 184° round the circle.
    """
    line = np.array([[-30.0, 0.0], [0.0, 0.0], [30.0, 0.0]])
    keys = (KeyDrawing(0, 0, line), KeyDrawing(90, 0, line @ rot2(math.radians(92)).T),
            KeyDrawing(45, -60, line @ rot2(math.radians(-92)).T))
    return Model((Stroke("line", keys, closed=False, derive=NO_DERIVED),))


def test_continuous_when_key_rotations_spread_widely() -> None:
    m = line_model_with_spread_rotations()
    for pitch in (-10.0, -20.0):
        pts = np.array([m.pose(y, pitch).drawable("line").points for y in np.linspace(40.0, 50.0, 1001)])
        jumps = np.abs(np.diff(pts, axis=0)).max(axis=(1, 2))
        assert jumps.max() < 1.0, f"pitch {pitch}: a {jumps.max():.1f} px jump for a 0.01° step"


def test_continuous_for_an_open_stroke_drawn_in_the_top_view() -> None:
    s = Stroke("brow", (KeyDrawing(0, -90, [[43.0, 17.0], [73.0, 19.0], [25.0, 25.0]]),), closed=False)
    m = Model((s,))
    pts = np.array([m.pose(y, 40.0).drawable("brow").points for y in np.linspace(-95.6, -95.3, 301)])
    assert np.abs(np.diff(pts, axis=0)).max() < 1.0


# --- the head: no collapse, no twist ---------------------------------------------------------------------


def sweep_views() -> list[tuple[float, float]]:
    turntable = [(float(y), 0.0) for y in np.arange(-180.0, 180.0, 5.0)]
    pitch_sweep = [(0.0, float(p)) for p in np.arange(-90.0, 90.1, 5.0)]
    side_sweep = [(90.0, float(p)) for p in np.arange(-90.0, 90.1, 5.0)]
    return turntable + pitch_sweep + side_sweep


def diagonal_views() -> list[tuple[float, float]]:
    """Views between the drawn ones: pitch sweeps at yaw 45 and −135, a turntable at pitch −45."""
    return ([(45.0, float(p)) for p in np.arange(-90.0, 90.1, 5.0)]
            + [(-135.0, float(p)) for p in np.arange(-90.0, 90.1, 5.0)]
            + [(float(y), -45.0) for y in np.arange(-180.0, 180.0, 5.0)])


def test_no_stroke_shrinks_over_a_turntable_and_pitch_sweeps(head_model: Model, area) -> None:
    for stroke in head_model.strokes:
        smallest = min(abs(area(key_bezier(stroke, k))) for k in stroke.keys)
        for yaw, pitch in sweep_views() + diagonal_views():
            a = abs(area(posed(head_model, stroke.id, yaw, pitch)))
            assert a >= 0.7 * smallest, f"{stroke.id} at ({yaw}, {pitch}): area {a:.0f}, smallest key {smallest:.0f}"


def test_no_stroke_blows_up_either(head_model: Model, area) -> None:
    for stroke in head_model.strokes:
        largest = max(abs(area(key_bezier(stroke, k))) for k in stroke.keys)
        for yaw, pitch in sweep_views() + diagonal_views():
            assert abs(area(posed(head_model, stroke.id, yaw, pitch))) <= 1.3 * largest


def test_the_head_does_not_twist(head_model: Model) -> None:
    """Point 0 (the top of the head in front) stays near the top over the turntable and the pitch sweeps."""
    for yaw, pitch in sweep_views():
        assert abs(angle_from_up_deg(posed(head_model, "head", yaw, pitch))) < 30.0, (yaw, pitch)


def test_the_head_keeps_its_drawing_direction(head_model: Model, area) -> None:
    for yaw, pitch in sweep_views():
        assert area(posed(head_model, "head", yaw, pitch)) > 0, (yaw, pitch)


def test_turning_half_round_mirrors_the_front_view(head_model: Model, curve_samples, curve_distance) -> None:
    front = curve_samples(posed(head_model, "head", 0, 0), True)
    back = curve_samples(posed(head_model, "head", 180, 0), True)
    assert curve_distance(back, front * [-1.0, 1.0]) < 1e-6


@pytest.mark.parametrize("pole", [-90.0, 90.0])
@pytest.mark.parametrize("step, tolerance", [(15.0, 1e-6), (2.5, 3.0)])
def test_pole_views_are_turned_copies(head_model: Model, pole: float, step: float, tolerance: float,
                                      curve_samples, curve_distance) -> None:
    """All views at pitch ±90 are one view turned in the image (for a stroke anchored at the origin).

    On the 15° lattice of derived pole keys exactly; between them up to about 5% of the head's size.
    """
    ref = curve_samples(posed(head_model, "head", 0, pole), True)
    for yaw in np.arange(-180.0, 180.0, step):
        turn = math.radians(yaw if pole > 0 else -yaw)
        got = curve_samples(posed(head_model, "head", yaw, pole), True)
        assert curve_distance(got, ref @ rot2(turn).T) < tolerance, yaw


# --- depth order ----------------------------------------------------------------------------------------


def test_the_nose_is_in_front_at_yaw_0_and_behind_at_yaw_180(head_model: Model) -> None:
    front, back = head_model.pose(0, 0).order, head_model.pose(180, 0).order
    assert front.index("nose") > front.index("head")
    assert back.index("nose") < back.index("head")


def test_the_near_ear_is_painted_over_the_far_one(head_model: Model) -> None:
    # at yaw 90 the nose points to +x: the left ear (x < 0) comes toward the viewer
    order = head_model.pose(90, 0).order
    assert order.index("ear_left") > order.index("head") > order.index("ear_right")
    order = head_model.pose(-90, 0).order
    assert order.index("ear_right") > order.index("head") > order.index("ear_left")


def test_depths_are_the_anchors_depths(head_model: Model) -> None:
    frame = head_model.pose(0, 0)
    assert frame.drawable("nose").depth == pytest.approx(62.0, abs=1e-6)
    assert frame.drawable("head").depth == pytest.approx(0.0, abs=1e-6)
    depths = [d.depth for d in frame.drawables]
    assert depths == sorted(depths)  # painted back to front
    top = head_model.pose(0, -90)
    assert top.drawable("ear_left").depth == pytest.approx(50.0, abs=1e-6)  # y = −50 faces the top viewer


def test_equal_depths_keep_the_model_order(ellipse_points) -> None:
    strokes = tuple(Stroke(sid, (KeyDrawing(0, 0, ellipse_points(5, 10, 10, x, 0)),)) for sid, x in
                    (("c", 0.0), ("a", 20.0), ("b", -20.0)))
    assert Model(strokes).pose(0, 0).order == ["c", "a", "b"]


# --- anchors, groups, anchor mode 'none' -------------------------------------------------------------------


def test_anchors_follow_the_3d_point(head_model: Model) -> None:
    """A stroke drawn at the projections of a 3D point sits at that point's projection in any view."""
    nose = np.array([0.0, 10.0, 62.0])
    for yaw, pitch in [(30, 0), (45, -45), (-120, 20), (170, 80)]:
        expected = (rotation(yaw, pitch) @ nose)[:2]
        np.testing.assert_allclose(posed(head_model, "nose", yaw, pitch).mean(axis=0), expected, atol=1.0)


def anchor_from_depths(model: Model, stroke_id: str) -> np.ndarray:
    """A stroke's anchor read back from its depths: z in the front view, −x at yaw 90, −y from the top."""
    d = [model.pose(y, p).drawable(stroke_id).depth for y, p in ((0, 0), (90, 0), (0, -90))]
    return np.array([-d[1], -d[2], d[0]])


def test_grouped_strokes_share_one_anchor(grouped_model: Model) -> None:
    eye, pupil, other = (grouped_model.stroke(s) for s in ("eye", "pupil", "other"))
    single = [anchor_from_views(np.array([k.view for k in s.keys]), np.array([k.points.mean(axis=0) for k in s.keys]))
              for s in (eye, pupil, other)]
    np.testing.assert_allclose(single[0], [20, -10, 40], atol=1e-9)
    np.testing.assert_allclose(single[1], [22, -9, 44], atol=1e-9)
    shared = (single[0] + single[1]) / 2  # the mean of the members' anchors (Rivers §5.2)
    np.testing.assert_allclose(anchor_from_depths(grouped_model, "eye"), shared, atol=1e-9)
    np.testing.assert_allclose(anchor_from_depths(grouped_model, "pupil"), shared, atol=1e-9)
    np.testing.assert_allclose(anchor_from_depths(grouped_model, "other"), single[2], atol=1e-9)
    for yaw, pitch in [(0, 0), (45, 0), (135, -30), (-90, 60)]:
        frame = grouped_model.pose(yaw, pitch)
        assert frame.drawable("eye").depth == pytest.approx(frame.drawable("pupil").depth, abs=1e-9)


def test_grouped_strokes_move_as_one_billboard(grouped_model: Model) -> None:
    """Between the keys, the pupil keeps to the eye: their offset is blended, not their two anchors."""
    ungrouped = dataclasses.replace(grouped_model, groups=())
    for yaw in (30.0, 45.0, 60.0):
        g, u = grouped_model.pose(yaw, 0), ungrouped.pose(yaw, 0)
        gap_g = g.drawable("pupil").points.mean(axis=0) - g.drawable("eye").points.mean(axis=0)
        gap_u = u.drawable("pupil").points.mean(axis=0) - u.drawable("eye").points.mean(axis=0)
        # drawn gaps: (2, 1) in front, (4, 1) from the side; one anchor blends them
        assert np.linalg.norm(gap_g - [2 + 2 * yaw / 90, 1]) < 1e-6
        assert np.linalg.norm(gap_u - gap_g) > 1e-3


def test_grouped_strokes_still_reproduce_their_keys(grouped_model: Model) -> None:
    for sid in ("eye", "pupil"):
        s = grouped_model.stroke(sid)
        for k in s.keys:
            np.testing.assert_allclose(posed(grouped_model, sid, *k.view), key_bezier(s, k), atol=1e-9)


def test_anchor_mode_none_interpolates_2d_positions(free_model: Model) -> None:
    np.testing.assert_allclose(posed(free_model, "ear", 0, 0).mean(axis=0), [50, 0], atol=1e-9)
    np.testing.assert_allclose(posed(free_model, "ear", 90, 0).mean(axis=0), [-30, 20], atol=1e-9)
    np.testing.assert_allclose(posed(free_model, "ear", 45, 0).mean(axis=0), [10, 10], atol=1e-9)
    np.testing.assert_allclose(posed(free_model, "ear", 22.5, 0).mean(axis=0), [30, 5], atol=1e-9)
    # with an anchor the same keys follow the 3D point (50, 10, −30) instead
    auto = Model((dataclasses.replace(free_model.strokes[0], anchor="auto"),))
    np.testing.assert_allclose(posed(auto, "ear", 45, 0).mean(axis=0), [20 / math.sqrt(2), 10], atol=1e-9)


def test_a_stroke_without_anchor_is_ordered_by_the_anchor_its_keys_give(free_model: Model) -> None:
    depth = free_model.pose(45, 0).drawable("ear").depth
    auto = Model((dataclasses.replace(free_model.strokes[0], anchor="auto"),))
    assert math.isfinite(depth)
    assert depth == pytest.approx(auto.pose(45, 0).drawable("ear").depth)


# --- roll, canvas --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("roll", [30.0, 90.0, -45.0, 180.0, 400.0])
def test_roll_turns_the_image_about_the_canvas_centre(head_model: Model, roll: float) -> None:
    model = dataclasses.replace(head_model, canvas=Canvas(400.0, 300.0, "#000"))
    c = np.array([200.0, 150.0])
    plain, rolled = model.pose(20, -30), model.pose(20, -30, roll=roll)
    m = rot2(math.radians(roll))
    for d in plain.drawables:
        np.testing.assert_allclose(rolled.drawable(d.stroke_id).points, (d.points - c) @ m.T + c, atol=1e-9)
    assert rolled.order == plain.order
    assert rolled.roll_deg == roll


def test_positive_roll_is_clockwise_on_screen(head_model: Model) -> None:
    # the right ear's anchor is up and to the right; a quarter turn clockwise takes it down and to the right
    frame = head_model.pose(0, 0, roll=90)
    ear = frame.drawable("ear_right").points.mean(axis=0) - centre_of(head_model)
    np.testing.assert_allclose(ear, [50.0, 70.0], atol=1e-6)


def test_frame_records_its_view(head_model: Model) -> None:
    frame = head_model.pose(-190.0, 12.0, 5.0, 3.0)
    assert frame.yaw_deg == pytest.approx(170.0)
    assert (frame.pitch_deg, frame.roll_deg, frame.time) == (12.0, 5.0, 3.0)
    assert sorted(frame.order) == sorted(s.id for s in head_model.strokes)
    head = frame.drawable("head")
    assert head.closed and head.name == "Head" and head.style == head_model.stroke("head").style
    assert head.points.shape == (36, 2)  # a closed spline of 12 handles: 12 cubic segments


def test_frames_are_lazy_but_complete(head_model: Model) -> None:
    frame = head_model.pose(10, 10)
    assert "4 drawables" in repr(frame)
    assert frame.drawables is frame.drawables  # built once
    with pytest.raises(KeyError):
        frame.drawable("tail")


def test_yaw_wraps(head_model: Model) -> None:
    assert max_move(head_model.pose(370.0, 20.0), head_model.pose(10.0, 20.0)) < 1e-9
    assert max_move(head_model.pose(-350.0, 20.0), head_model.pose(10.0, 20.0)) < 1e-9


# --- time -------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("blend", ["polar", "linear"])
def test_time_interpolates_between_keys_at_the_same_view(timed_model: Model, blend: str) -> None:
    m = dataclasses.replace(timed_model, shape_blend=blend)
    s = m.stroke("s")
    k0, k10 = key_bezier(s, s.keys[0]), key_bezier(s, s.keys[1])
    np.testing.assert_allclose(posed(m, "s", 0, 0, time=0.0), k0, atol=1e-9)
    np.testing.assert_allclose(posed(m, "s", 0, 0, time=10.0), k10, atol=1e-9)
    np.testing.assert_allclose(posed(m, "s", 0, 0, time=5.0), (k0 + k10) / 2, atol=1e-9)
    np.testing.assert_allclose(posed(m, "s", 0, 0, time=2.5), 0.75 * k0 + 0.25 * k10, atol=1e-9)


def test_time_is_clamped_outside_the_keys(timed_model: Model) -> None:
    s = timed_model.stroke("s")
    np.testing.assert_allclose(posed(timed_model, "s", 0, 0, time=-5.0), key_bezier(s, s.keys[0]), atol=1e-9)
    np.testing.assert_allclose(posed(timed_model, "s", 0, 0, time=25.0), key_bezier(s, s.keys[1]), atol=1e-9)


def test_a_view_drawn_once_holds_its_drawing_at_every_time(timed_model: Model) -> None:
    s = timed_model.stroke("s")
    side = key_bezier(s, s.keys[2])
    for t in (0.0, 5.0, 10.0):
        got = posed(timed_model, "s", 90, 0, time=t)
        np.testing.assert_allclose(got - got.mean(axis=0), side - side.mean(axis=0), atol=1e-9)


# --- errors, empty models, immutability ---------------------------------------------------------------------


@pytest.mark.parametrize("view", [
    dict(yaw=0.0, pitch=100.0), dict(yaw=0.0, pitch=-90.5), dict(yaw=float("nan"), pitch=0.0),
    dict(yaw=0.0, pitch=float("nan")), dict(yaw=float("inf"), pitch=0.0), dict(yaw=0.0, pitch=0.0, roll=float("nan")),
    dict(yaw=0.0, pitch=0.0, time=float("inf")),
])
def test_pose_refuses_impossible_views(head_model: Model, view: dict) -> None:
    with pytest.raises(ViewError) as info:
        head_model.pose(**view)
    assert isinstance(info.value, TwofoldError)
    assert str(info.value)


def test_an_empty_model_gives_an_empty_frame() -> None:
    frame = Model(()).pose(30, 10)
    assert isinstance(frame, Frame)
    assert frame.drawables == () and frame.order == []
    assert (frame.width, frame.height) == (512.0, 512.0)


def test_posing_never_mutates_the_model(head_model: Model, grouped_model: Model, timed_model: Model) -> None:
    for model in (head_model, grouped_model, timed_model):
        before = copy.deepcopy(model)
        for yaw, pitch, t in [(0, 0, 0), (33, -20, 5), (180, 90, 12), (-90, -90, 0)]:
            for d in model.pose(yaw, pitch, 15.0, t).drawables:
                if d.points.flags.writeable:
                    d.points[...] = 0.0  # a renderer scribbling on its frame
        assert model == before
        for s, s_before in zip(model.strokes, before.strokes, strict=True):
            for k, k_before in zip(s.keys, s_before.keys, strict=True):
                assert not k.points.flags.writeable and not k.sharp.flags.writeable
                np.testing.assert_array_equal(k.points, k_before.points)


def test_a_frame_scribbled_on_does_not_change_the_next_pose(head_model: Model) -> None:
    first = all_points(head_model.pose(20, 20))
    frame = head_model.pose(20, 20)
    for d in frame.drawables:
        if d.points.flags.writeable:
            d.points[...] = 1e6
    again = all_points(head_model.pose(20, 20))
    for k in first:
        np.testing.assert_array_equal(first[k], again[k])


def test_an_edited_model_gets_its_own_evaluation(head_model: Model) -> None:
    moved = dataclasses.replace(head_model, canvas=Canvas(1000.0, 1000.0))
    assert head_model.pose(0, 0).drawable("head").points.mean(axis=0) == pytest.approx([256, 256])
    assert moved.pose(0, 0).drawable("head").points.mean(axis=0) == pytest.approx([500, 500])


def test_a_posed_model_can_be_freed(ellipse_points) -> None:
    model = Model((Stroke("s", (KeyDrawing(0, 0, ellipse_points(5, 10, 10)),)),))
    model.pose(10, 0)
    ref = weakref.ref(model)
    del model
    gc.collect()
    assert ref() is None


def test_keys_with_different_point_counts_give_a_model_error(ellipse_points) -> None:
    s = Stroke("jaw", (KeyDrawing(0, 0, ellipse_points(12, 10, 10)), KeyDrawing(90, 0, ellipse_points(14, 10, 10))))
    with pytest.raises(ModelError, match="jaw"):
        Model((s,)).pose(0, 0)
