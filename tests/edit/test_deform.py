"""The control-point group tool (Di Fiore et al. §3.2.5): select, pivot, move, rotate, scale, nest."""

from __future__ import annotations

import numpy as np
import pytest

from twofold.edit import PointGroup, Selection, deform, reach, select_points, turn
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


def named_arm(limits: tuple[float, float] | None = None) -> PointGroup:
    """The arm as a hierarchy: the whole arm turns at the shoulder (−40, 0), the forearm at the elbow."""
    fore = PointGroup(Selection({"fore": (1, 2)}), pivot=(20.0, 0.0), name="fore", limits=limits)
    return PointGroup(Selection({"upper": (1, 2), "fore": (0,)}), pivot=(-40.0, 0.0), children=(fore,), name="arm")


def test_forward_kinematics_sets_the_named_groups_rotations() -> None:
    m = arm_model()
    bent = deform(m, turn(named_arm(), {"arm": 90.0, "fore": -90.0}), 0, 0)
    ev = evaluator_for(bent)
    # the arm points down from the shoulder, then the forearm turns back to the right at the elbow
    np.testing.assert_allclose(ev.control_points("upper", 0, 0), [[-40, 0], [-40, 30], [-40, 60]], atol=1e-9)
    np.testing.assert_allclose(ev.control_points("fore", 0, 0), [[-40, 60], [-10, 60], [20, 60]], atol=1e-9)
    with pytest.raises(TwofoldError, match="no group is named 'hand'"):
        turn(named_arm(), {"hand": 10.0})


def test_inverse_kinematics_puts_the_hand_on_the_target_and_keeps_the_arm_joined() -> None:
    m = arm_model()
    result = reach(named_arm(), ["arm", "fore"], end=(80.0, 0.0), target=(0.0, 60.0))
    assert result.reached and result.distance < 1e-3
    bent = deform(m, result.group, 0, 0)
    ev = evaluator_for(bent)
    fore, upper = ev.control_points("fore", 0, 0), ev.control_points("upper", 0, 0)
    np.testing.assert_allclose(fore[-1], [0.0, 60.0], atol=1e-3)
    np.testing.assert_allclose(upper[2], fore[0], atol=1e-9)  # joined at the elbow
    np.testing.assert_allclose(upper[0], [-40, 0], atol=1e-9)  # the shoulder stays
    # the bones keep their lengths: 60 from shoulder to elbow, 60 from elbow to hand
    assert np.linalg.norm(fore[0] - upper[0]) == pytest.approx(60, abs=1e-6)
    assert np.linalg.norm(fore[-1] - fore[0]) == pytest.approx(60, abs=1e-3)


def test_reach_respects_the_groups_limits_and_stretches_toward_a_far_target() -> None:
    # the elbow may only bend between 0° and 45°: the hand cannot fold back to the shoulder
    result = reach(named_arm(limits=(0.0, 45.0)), ["arm", "fore"], end=(80.0, 0.0), target=(-40.0, 30.0))
    fore = result.group.children[0]
    assert 0.0 - 1e-6 <= fore.rotate_deg <= 45.0 + 1e-6
    assert not result.reached
    far = reach(named_arm(), ["arm", "fore"], end=(80.0, 0.0), target=(-40.0, 500.0))
    assert not far.reached
    np.testing.assert_allclose(far.end, [-40.0, 120.0], atol=1e-2)  # stretched straight toward it


def test_reach_names_a_broken_chain() -> None:
    with pytest.raises(TwofoldError, match="'arm' follows 'fore'"):
        reach(named_arm(), ["fore", "arm"], end=(80.0, 0.0), target=(0.0, 0.0))
    with pytest.raises(TwofoldError, match="no group is named 'hand'"):
        reach(named_arm(), ["arm", "hand"], end=(80.0, 0.0), target=(0.0, 0.0))


def rolled_hand() -> Model:
    """A hand on a forearm that turns about the vertical and rolls in the picture between time 0 and 1."""
    from twofold.skeleton import Attachment, Bone, BoneTrack, RotationKey, Skeleton, SkeletonAnimation, axis_angle
    from twofold.skeleton.quaternions import quat_multiply

    t = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    palm = np.c_[20 * np.sin(t), 40 - 12 * np.cos(t)]
    turn = quat_multiply(axis_angle((0, 0, 1), 35.0), axis_angle((0, 1, 0), 30.0))
    skeleton = Skeleton((Bone("body", length=0.0), Bone("fore", parent="body", length=50.0)))
    anim = SkeletonAnimation((BoneTrack("fore", (RotationKey(0.0, axis_angle((0, 1, 0), 0.0)),
                                                  RotationKey(1.0, turn))),))
    hand = Stroke("hand", (KeyDrawing(0, 0, palm), KeyDrawing(90, 0, palm * [0.3, 1])), derive=OFF,
                  bone=Attachment("fore"))
    return Model((hand,), skeleton=skeleton, animation=anim)


def test_strokes_on_bones_are_selected_and_deformed_where_they_are_shown() -> None:
    m = rolled_hand()
    ev = evaluator_for(m)
    shown = ev.control_points("hand", 20, 10, time=1.0)
    frame = m.pose(20, 10, time=1.0)
    # the points the tool works on are those drawn (the drawable is the spline through them)
    np.testing.assert_allclose(frame.drawable("hand").points[0] - [m.canvas.width / 2, m.canvas.height / 2],
                               shown[0], atol=1e-9)
    sel = select_points(m, 20, 10, time=1.0, rect=tuple(np.r_[shown[0] - 1, shown[0] + 1]))
    assert dict(sel.points) == {"hand": (0,)}
    moved = deform(m, PointGroup(sel, pivot=(0.0, 0.0), translate=(6.0, -4.0)), 20, 10, time=1.0)
    after = evaluator_for(moved).control_points("hand", 20, 10, time=1.0)
    np.testing.assert_allclose(after[0], shown[0] + [6.0, -4.0], atol=1e-6)
    np.testing.assert_allclose(after[1:], shown[1:], atol=1e-6)
    # the key went to the bone's view of that camera, not to the camera's view
    (new,) = [k for k in moved.stroke("hand").keys if k.time == 1.0]
    assert (new.yaw_deg, new.pitch_deg) != (20.0, 10.0)
