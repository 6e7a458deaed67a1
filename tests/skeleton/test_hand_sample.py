"""The bundled hand (after Di Fiore et al. 2001, Figs. 14 and 15): a cartoon hand on a 3D skeleton.

Over its animation time 0..1 the fingers curl into a fist (0.5) and open again while the forearm turns
the hand about the vertical from the palm (0) past the side (0.5) to the back (1). The camera at yaw 0
therefore sees the palm at time 0 and the back at time 1; a camera at yaw −90 sees the fist from the
palm side.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
import json
import math
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Polygon, box
from shapely.ops import unary_union

import twofold
from twofold.evaluate.curves import to_bezier
from twofold.evaluate.derived import effective_keys
from twofold.evaluate.pose import evaluator_for
from twofold.frame import Drawable, Frame
from twofold.io.jsonfile import document_from_model
from twofold.model.core import Model
from twofold.samples import SAMPLES, sample_path
from twofold.skeleton import AnimationSampler, HingeLimit, pose_skeleton
from twofold.skeleton.quaternions import twist_angle

ROOT = Path(__file__).resolve().parents[2]
FINGERS = ("index", "middle", "ring", "pinky")
OPEN, FIST, OPEN_AGAIN = 0.0, 0.5, 1.0


@pytest.fixture(scope="module")
def hand() -> Model:
    return twofold.load(sample_path("hand"))


def load_script():  # noqa: ANN201
    spec = importlib.util.spec_from_file_location("make_hand", ROOT / "tools" / "make_hand.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# ---------------------------------------------------------------------------------------------------
# what is painted where: drawables as shapely regions


def _ring(part: np.ndarray) -> np.ndarray:
    """A closed path in Drawable layout (P0, then C1, C2, P per segment) as the polygon of its on-curve
    points: subdivision curves, Boolean results and lines of varying width are drawn with straight
    segments, their handles on the chords."""
    return part[::3]


def _evenodd(rings: list[np.ndarray]):  # noqa: ANN202
    region = Polygon()
    for ring in rings:
        if len(ring) >= 3:
            region = region.symmetric_difference(Polygon(ring).buffer(0))
    return region


def painted(d: Drawable):  # noqa: ANN202
    """The region a drawable covers: its fill (closed, filled) and its line of varying width, if any."""
    parts = []
    if d.closed and d.style.fill is not None:
        parts.append(_evenodd([_ring(p) for p in d.parts()]))
    if d.line_outline is not None:
        cuts = [0, *d.line_subpaths, len(d.line_outline)]
        parts.append(_evenodd([_ring(d.line_outline[a:b]) for a, b in zip(cuts[:-1], cuts[1:])]))
    return unary_union(parts) if parts else Polygon()


def visible_area(frame: Frame, stroke_id: str) -> float:
    """Square pixels of ``stroke_id`` that nothing painted after it covers (0 when it is not painted)."""
    drawables = frame.drawables
    ids = [d.stroke_id for d in drawables]
    if stroke_id not in ids:
        return 0.0
    i = ids.index(stroke_id)
    own = painted(drawables[i])
    if own.is_empty:
        return 0.0
    above = unary_union([g for d in drawables[i + 1:] if not (g := painted(d)).is_empty])
    return float(own.difference(above).area)


def before(order: list[str], back: str, front: str) -> bool:
    return order.index(back) < order.index(front)


# ---------------------------------------------------------------------------------------------------


def test_the_hand_is_a_bundled_sample_on_a_skeleton_of_sixteen_bones(hand: Model) -> None:
    assert "hand" in SAMPLES
    assert hand.skeleton is not None and hand.animation is not None
    bones = {b.id: b for b in hand.skeleton.bones}
    assert len(bones) == 16
    assert bones["forearm"].parent is None and bones["palm"].parent == "forearm"
    assert bones["thumb1"].parent == "palm" and bones["thumb2"].parent == "thumb1"
    for f in FINGERS:
        assert [bones[f"{f}{k}"].parent for k in (1, 2, 3)] == ["palm", f"{f}1", f"{f}2"]
        for k in (1, 2, 3):
            limit = bones[f"{f}{k}"].limit
            # a finger joint bends one way only, toward the palm
            assert isinstance(limit, HingeLimit) and limit.axis == (-1.0, 0.0, 0.0)
            assert limit.min_deg == 0.0 and 90.0 <= limit.max_deg <= 110.0
    assert all(isinstance(bones[b].limit, HingeLimit) for b in ("thumb1", "thumb2"))
    assert all(s.bone is not None for s in hand.strokes)
    assert evaluator_for(hand).warnings == []


def test_the_sample_file_is_what_the_authoring_script_makes(hand: Model, same_json: Callable[..., list[str]]) -> None:
    made = json.loads(json.dumps(document_from_model(load_script().hand_model())))
    assert same_json(made, json.loads(sample_path("hand").read_text())) == []


def test_the_segments_are_subdivision_curves_drawn_in_several_views_of_their_bones(hand: Model) -> None:
    for f in FINGERS:
        for k in (1, 2, 3):
            s = hand.stroke(f"{f}{k}")
            views = {k.view for k in s.keys}
            assert s.curve == "subdivision" and s.closed and s.style.fill is not None
            assert {(0.0, 0.0), (90.0, 0.0), (0.0, -90.0)} <= views  # front, side, end-on
            assert len(s.keys[0].points) <= 12  # a few control points
    assert any(k.widths is not None and np.ptp(k.widths) > 1.0 for k in hand.stroke("palm_life").keys)


def test_the_keyed_rotations_keep_to_the_joint_limits(hand: Model) -> None:
    assert hand.skeleton is not None and hand.animation is not None
    for track in hand.animation.tracks:
        limit = hand.skeleton.bone(track.bone).limit
        if limit is None:
            continue
        for key in track.keys:
            assert limit.violation_deg(key.rotation) < 1e-3, (track.bone, key.time)


def test_the_wrist_turns_the_hand_half_round_at_constant_speed(hand: Model) -> None:
    assert hand.skeleton is not None and hand.animation is not None
    sampler = AnimationSampler(hand.skeleton, hand.animation)
    forearm = hand.skeleton.index("forearm")
    for t in np.linspace(0.0, 1.0, 9):
        turn = math.degrees(float(twist_angle(sampler.rotations(float(t))[forearm], (0.0, 1.0, 0.0))))
        assert abs(turn) == pytest.approx(180.0 * t, abs=1e-6)


def bone_heads(hand: Model, time: float) -> dict[str, np.ndarray]:
    """Each bone's head in object space at ``time``."""
    assert hand.skeleton is not None and hand.animation is not None
    pose = pose_skeleton(hand.skeleton, AnimationSampler(hand.skeleton, hand.animation).rotations(time))
    return {b: pose.heads[i] for i, b in enumerate(pose.bone_ids)}


def palm_frame_points(hand: Model, time: float) -> dict[str, np.ndarray]:
    """Each bone's tail in the palm's frame (from the wrist; y up the palm is negative) at ``time``."""
    assert hand.skeleton is not None and hand.animation is not None
    pose = pose_skeleton(hand.skeleton, AnimationSampler(hand.skeleton, hand.animation).rotations(time))
    p = pose.index("palm")
    r, head = pose.rotations[p], pose.heads[p]
    return {b: r.T @ (pose.tails[i] - head) for i, b in enumerate(pose.bone_ids)}


def test_the_fingertips_reach_the_palm_in_the_fist_and_leave_it_open(hand: Model) -> None:
    palm = hand.skeleton.bone("palm") if hand.skeleton is not None else None
    assert palm is not None
    for time in (OPEN, OPEN_AGAIN):
        tails = palm_frame_points(hand, time)
        for f in FINGERS:
            # open: straight up, well above the knuckles
            assert tails[f"{f}3"][1] < -palm.length - 75.0, (f, time)
            assert abs(tails[f"{f}3"][2]) < 1e-6
    tails = palm_frame_points(hand, FIST)
    knuckles = palm_frame_points(hand, OPEN)
    for f in FINGERS:
        tip, knuckle = tails[f"{f}3"], knuckles["palm"] + np.asarray(hand.skeleton.bone(f"{f}1").head)
        # in the fist the tip is curled back down in front of the palm, close to its face
        assert knuckle[1] < tip[1] < knuckle[1] + 40.0, f
        assert 0.0 < tip[2] < 30.0, f
        assert np.linalg.norm(tip - knuckle) < 45.0, f
    # and the thumb lies across the front of the curled fingers
    thumb = tails["thumb2"]
    assert thumb[2] > max(tails[f"{f}2"][2] for f in ("index", "middle"))
    assert tails["middle1"][0] - 20.0 < thumb[0] < tails["index1"][0]


def test_the_fist_is_smaller_than_the_open_hand_in_the_picture(hand: Model) -> None:
    def top(frame: Frame) -> float:
        return min(float(d.points[:, 1].min()) for d in frame.drawables if d.stroke_id not in ("sleeve", "cuff"))

    open_hand = hand.pose(0.0, 0.0, time=OPEN)
    fist = hand.pose(-90.0, 0.0, time=FIST)  # the palm toward the camera again
    assert top(fist) > top(open_hand) + 80.0


def drawn_at(hand: Model, stroke_id: str, view: tuple[float, float]) -> np.ndarray:
    """The key (drawn or derived) of a stroke at a view, as the Bézier polygon a drawable carries."""
    s = hand.stroke(stroke_id)
    (k,) = [k for k in effective_keys(s) if k.view == view]
    return to_bezier(k.points, s.curve, s.closed, k.sharpness)


def test_the_drawing_shown_switches_as_the_wrist_turns(hand: Model) -> None:
    """The camera stays at yaw 0 while the wrist turns the hand round: a fingertip shows its front key at
    time 0 and its back key at time 1; the palm (lopsided: the ball of the thumb on one side) shows its
    front drawing, then its narrow side drawing, then its back drawing, the front one mirrored."""
    for time, view in ((OPEN, (0.0, 0.0)), (OPEN_AGAIN, (180.0, 0.0))):
        d = hand.pose(0.0, 0.0, time=time).drawable("index3")
        key = drawn_at(hand, "index3", view)
        shift = (d.points - key).mean(axis=0)  # the drawing, placed at the stroke's anchor
        np.testing.assert_allclose(d.points - shift, key, atol=1e-6)

    def width(points: np.ndarray) -> float:
        return float(np.ptp(points[:, 0]))

    for time, view in ((OPEN, (0.0, 0.0)), (FIST, (90.0, 0.0)), (OPEN_AGAIN, (180.0, 0.0))):
        shown = width(hand.pose(0.0, 0.0, time=time).drawable("palm").points)
        assert shown == pytest.approx(width(drawn_at(hand, "palm", view)), abs=2.0), time
    assert width(drawn_at(hand, "palm", (90.0, 0.0))) < 0.5 * width(drawn_at(hand, "palm", (0.0, 0.0)))

    # the palm's outline below the knuckles (where the fingers' roots are left out of it) is the key's,
    # placed at the wrist (the palm's head: the camera looks straight at it), and not the other side's
    for time, view, other in ((OPEN, (0.0, 0.0), (180.0, 0.0)), (OPEN_AGAIN, (180.0, 0.0), (0.0, 0.0))):
        wrist = bone_heads(hand, time)["palm"][:2] + np.array([hand.canvas.width / 2, hand.canvas.height / 2])
        shown = Polygon(_ring(hand.pose(0.0, 0.0, time=time).drawable("palm").points)).buffer(0)
        below = box(0.0, shown.bounds[1] + 35.0, hand.canvas.width, hand.canvas.height)
        shown = shown.intersection(below)

        def miss(v: tuple[float, float]) -> float:
            key = Polygon(_ring(drawn_at(hand, "palm", v)) + wrist).intersection(below)
            return float(key.symmetric_difference(shown).area / shown.area)

        assert miss(view) < 0.01 and miss(other) > 0.025, time


def test_the_depth_order_follows_the_bones_in_named_views(hand: Model) -> None:
    # the palm toward the camera: the thumb stands in front of the palm; the lines are on the palm, and the
    # sleeve over the wrist
    order = hand.pose(0.0, 0.0, time=OPEN).order
    assert before(order, "palm", "thumb1") and before(order, "palm", "palm_life")
    assert before(order, "palm", "sleeve") and before(order, "palm", "cuff")
    # the back toward the camera (the wrist has turned half round): the thumb is behind the palm, the nails
    # and creases on their segments
    order = hand.pose(0.0, 0.0, time=OPEN_AGAIN).order
    assert before(order, "thumb1", "palm") and before(order, "thumb2", "palm")
    for f in FINGERS:
        assert order.index(f"{f}_nail") == order.index(f"{f}3") + 1
        assert before(order, f"{f}2", f"{f}_crease")
    # the little finger's side toward the camera: the fingers overlap from the little finger inward, and
    # the thumb is behind the palm; from the thumb's side the other way round
    order = hand.pose(90.0, 0.0, time=OPEN).order
    assert before(order, "index1", "middle1") and before(order, "middle1", "ring1") and before(order, "ring1", "pinky1")
    assert before(order, "thumb1", "palm")
    order = hand.pose(-90.0, 0.0, time=OPEN).order
    assert before(order, "pinky1", "ring1") and before(order, "ring1", "middle1") and before(order, "middle1", "index1")
    assert before(order, "palm", "thumb1")
    # the fist from the palm side: the curled fingers in front of the palm, their tips tucked behind their
    # middle segments, and the thumb across the front of the index and middle fingers
    order = hand.pose(-90.0, 0.0, time=FIST).order
    for f in FINGERS:
        assert before(order, "palm", f"{f}2") and before(order, f"{f}3", f"{f}2")
    assert before(order, "index2", "thumb2") and before(order, "middle2", "thumb2")
    # the fist from the back: the palm hides the curled fingers and the thumb
    order = hand.pose(90.0, 0.0, time=FIST).order
    for f in FINGERS:
        assert before(order, f"{f}2", "palm") and before(order, f"{f}3", "palm")
    assert before(order, "thumb2", "palm")


def test_the_sleeve_stays_over_the_wrist_where_depth_alone_would_put_the_palm_in_front(hand: Model) -> None:
    frame = hand.pose(0.0, -40.0, time=OPEN)  # from above: the palm is nearer than the sleeve's middle
    depth = {d.stroke_id: d.depth for d in frame.drawables}
    assert depth["palm"] > depth["sleeve"]
    assert before(frame.order, "palm", "sleeve") and before(frame.order, "palm", "cuff")


@pytest.mark.parametrize("yaw", [-60.0, -30.0, 0.0, 30.0, 60.0])
def test_nails_are_hidden_and_palm_lines_shown_with_the_palm_toward_the_camera(hand: Model, yaw: float) -> None:
    frame = hand.pose(yaw, 10.0, time=OPEN)
    # (the thumb's nail faces outward and back: from the thumb's side it starts to show at yaw −60)
    for f in (*FINGERS, "thumb") if yaw > -60.0 else FINGERS:
        assert visible_area(frame, f"{f}_nail") < 1.0, f
    for f in FINGERS:
        assert visible_area(frame, f"{f}_crease") < 1.0, f
    for line in ("palm_heart", "palm_head", "palm_life"):
        assert visible_area(frame, line) > 30.0, line


@pytest.mark.parametrize("yaw", [150.0, 180.0, -150.0])
def test_nails_are_shown_and_palm_lines_hidden_with_the_back_toward_the_camera(hand: Model, yaw: float) -> None:
    frame = hand.pose(yaw, 10.0, time=OPEN)
    for f in FINGERS:
        assert visible_area(frame, f"{f}_nail") > 40.0, f
        assert visible_area(frame, f"{f}_crease") > 5.0, f
    for line in ("palm_heart", "palm_head", "palm_life"):
        assert visible_area(frame, line) < 1.0, line


def test_the_wrist_turn_alone_brings_the_nails_into_view(hand: Model) -> None:
    """The camera stays at the front; the nails appear because the hand turns, not the camera."""
    assert visible_area(hand.pose(0.0, 0.0, time=OPEN), "middle_nail") < 1.0
    assert visible_area(hand.pose(0.0, 0.0, time=OPEN_AGAIN), "middle_nail") > 40.0


@pytest.mark.parametrize("yaw", [0.0, 90.0, -90.0, 180.0])
def test_every_moment_of_the_animation_poses_without_warnings(hand: Model, yaw: float) -> None:
    previous = None
    for time in np.linspace(0.0, 1.0, 21):
        previous = hand.pose(yaw, 10.0, time=float(time), previous=previous)
        assert previous.warnings == ()
        assert len(previous.drawables) > 20
