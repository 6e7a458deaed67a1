"""Drawing order from extreme frames (Di Fiore et al. §3.2.2–3.2.3)."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from twofold.errors import ModelError
from twofold.evaluate.ordering import frame_order
from twofold.model import ExtremeFrame, Group, KeyDrawing, Model, Stroke


def blob(sid: str, z: float) -> Stroke:
    t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    e = np.c_[20 * np.sin(t), -20 * np.cos(t)]
    return Stroke(sid, (KeyDrawing(0, 0, e), KeyDrawing(90, 0, e + [z, 0.0])))


def model(frames: tuple[ExtremeFrame, ...]) -> Model:
    # anchors would put c in front from the front view (z = 30); the frames say otherwise
    return Model((blob("a", -30), blob("b", 0), blob("c", 30)), extreme_frames=frames, order_source="extreme-frames")


def test_between_two_frames_the_heavier_frame_decides() -> None:
    m = model((ExtremeFrame(0, 0, ("c", "b", "a")), ExtremeFrame(90, 0, ("a", "c", "b"))))
    for yaw in np.arange(0.0, 90.01, 0.5):
        if yaw != 45:  # where the weights cross, either order
            assert m.pose(yaw, 0).order == (["c", "b", "a"] if yaw < 45 else ["a", "c", "b"]), yaw


@given(st.permutations(range(5)), st.permutations(range(5)), st.floats(0, 1))
def test_two_frames_never_blend_into_an_order_that_matches_neither(p: list[int], q: list[int], t: float) -> None:
    ranks = np.array([np.argsort(p), np.argsort(q)])  # rank of stroke s in each frame
    order = frame_order(ranks, np.array([0, 1]), np.array([1 - t, t]))
    assert order in (list(p), list(q))


def test_four_frames_on_a_grid_reproduce_each_frame_at_its_view() -> None:
    orders = [("a", "b", "c"), ("b", "a", "c"), ("c", "a", "b"), ("c", "b", "a")]
    views = [(0, 0), (45, 0), (0, -30), (45, -30)]
    m = model(tuple(ExtremeFrame(y, p, o) for (y, p), o in zip(views, orders, strict=True)))
    for (yaw, pitch), order in zip(views, orders, strict=True):
        assert m.pose(yaw, pitch).order == list(order)
    inside = m.pose(20, -10).order
    assert sorted(inside) == ["a", "b", "c"]


def test_without_extreme_frames_the_anchors_order() -> None:
    m = Model((blob("a", -30), blob("b", 0), blob("c", 30)))
    assert m.pose(90, 0).order == ["a", "b", "c"]


@pytest.mark.parametrize("frames, needle", [
    ((ExtremeFrame(0, 0, ("a", "b")),), "misses 1 stroke: 'c'"),
    ((ExtremeFrame(0, 0, ("a", "b", "c", "zz")),), "no stroke has the id 'zz'"),
    ((ExtremeFrame(0, 0, ("a", "b", "c", "a")),), "listed twice"),
    ((ExtremeFrame(0, 0, ("a", "b", "c")), ExtremeFrame(-180, 0, ("a", "b", "c")),
      ExtremeFrame(180, 0, ("c", "b", "a"))), "a second extreme frame at (180°, 0°)"),
])
def test_bad_extreme_frames_are_model_errors(frames: tuple[ExtremeFrame, ...], needle: str) -> None:
    with pytest.raises(ModelError, match=needle.replace("(", r"\(").replace(")", r"\)")):
        model(frames).pose(0, 0)


def test_order_from_frames_needs_frames() -> None:
    with pytest.raises(ModelError, match="/ordering/source"):
        model(()).pose(0, 0)


def test_all_permutations_of_three_keep_every_stroke() -> None:
    for p, q in itertools.product(itertools.permutations("abc"), repeat=2):
        m = model((ExtremeFrame(0, 0, p), ExtremeFrame(90, 0, q)))
        assert sorted(m.pose(44, 0).order) == ["a", "b", "c"]


def test_with_the_grid_scheme_frame_orders_switch_at_the_grid_midlines() -> None:
    """Grid weights (not triangles) decide between frames: between (0, 0) and (90, 0) at any pitch of the row."""
    frames = (ExtremeFrame(0, 0, ("c", "b", "a")), ExtremeFrame(90, 0, ("a", "c", "b")),
              ExtremeFrame(0, -30, ("c", "b", "a")), ExtremeFrame(90, -30, ("a", "c", "b")))
    m = Model((blob("a", -30), blob("b", 0), blob("c", 30)), extreme_frames=frames, order_source="extreme-frames",
              view_interpolation="grid")
    for pitch in (0.0, -10.0, -20.0, -30.0):
        assert m.pose(44, pitch).order == ["c", "b", "a"], pitch
        assert m.pose(46, pitch).order == ["a", "c", "b"], pitch


def hand_with_fingers() -> Model:
    """A palm in front of a body (anchors decide those), and three fingers whose order a part's frames give."""
    body = blob("body", -60)
    palm = blob("palm", 0)
    # the anchors would stack the fingers f1 < f2 < f3 from the side; the part's frames say otherwise
    fingers = [blob(f"f{i}", 10.0 * i) for i in (1, 2, 3)]
    frames = (ExtremeFrame(0, 0, ("f3", "f2", "f1"), part="fingers"),
              ExtremeFrame(90, 0, ("f2", "f1", "f3"), part="fingers"))
    return Model((body, palm, *fingers), groups=(Group("fingers", ("f1", "f2", "f3")),), extreme_frames=frames)


def test_a_part_takes_its_order_from_its_own_frames_and_keeps_its_places() -> None:
    m = hand_with_fingers()
    anchors_only = dataclasses.replace(m, extreme_frames=())
    for yaw in np.arange(0.0, 90.01, 5.0):
        if yaw == 45:
            continue
        order = m.pose(yaw, 0).order
        plain = anchors_only.pose(yaw, 0).order
        part = [s for s in order if s.startswith("f")]
        assert part == (["f3", "f2", "f1"] if yaw < 45 else ["f2", "f1", "f3"]), yaw
        # the fingers sit where the anchors put fingers; the other strokes keep their places
        assert [s.startswith("f") for s in order] == [s.startswith("f") for s in plain]
        assert [s for s in order if not s.startswith("f")] == [s for s in plain if not s.startswith("f")]


@pytest.mark.parametrize("frame, needle", [
    (ExtremeFrame(0, 0, ("f1", "f2"), part="fingers"), "misses 1 stroke: 'f3'"),
    (ExtremeFrame(0, 0, ("f1", "f2", "f3", "palm"), part="fingers"), "'palm' is not in the group 'fingers'"),
    (ExtremeFrame(0, 0, ("f1", "f2", "f3"), part="toes"), "no group has the id 'toes'"),
])
def test_bad_frames_of_a_part_are_model_errors(frame: ExtremeFrame, needle: str) -> None:
    m = dataclasses.replace(hand_with_fingers(), extreme_frames=(frame,))
    with pytest.raises(ModelError, match=needle):
        m.pose(0, 0)


def test_frames_of_parts_only_cannot_order_the_whole_model() -> None:
    m = dataclasses.replace(hand_with_fingers(), order_source="extreme-frames")
    with pytest.raises(ModelError, match="none of the whole model"):
        m.pose(0, 0)
