"""A sheet posed in time: rolling by 0 is the front and by 1 the back, a twist of 0 is the identity,
keyframes interpolate, and operations that cannot combine say so."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from twofold.errors import SheetError
from twofold.scene.keyframes import Track
from twofold.sheet import ArtSource, Fold, FoldLineKey, Handles, Roll, Sheet, Twist, pose_sheet
from twofold.sheet.evaluate import SheetEvaluator

DATA = Path(__file__).resolve().parent / "data"
FRONT = ArtSource(path=str(DATA / "front.svg"))
BACK = ArtSource(path=str(DATA / "back.svg"))
CORNERS = [[0, 0], [200, 0], [0, 120], [200, 120]]
SIZE = 200


def rgb(sheet: Sheet, time: float = 0.0) -> np.ndarray:
    return pose_sheet(sheet, time).to_rgba(SIZE)[..., :3].astype(float)


def differs(a: np.ndarray, b: np.ndarray) -> float:
    """The fraction of pixels that differ by more than a little (anti-aliased edges move a pixel)."""
    return float((np.abs(a - b).max(axis=2) > 40).mean())


@pytest.fixture(scope="module")
def flat_front() -> np.ndarray:
    return rgb(Sheet(FRONT, BACK))


@pytest.fixture(scope="module")
def flat_back() -> np.ndarray:
    # the back as drawn: a sheet whose front is the back's SVG
    return rgb(Sheet(BACK, FRONT))


def test_rolling_by_zero_shows_the_front_and_by_one_the_back(flat_front: np.ndarray, flat_back: np.ndarray) -> None:
    roll = Sheet(FRONT, BACK, (Roll(CORNERS, Track.of([(0, 0), (1, 1)]), shading=False),))
    assert differs(rgb(roll, 0.0), flat_front) < 0.02
    assert differs(rgb(roll, 1.0), flat_back) < 0.02
    half = rgb(roll, 0.5)
    assert differs(half, flat_front) > 0.2 and differs(half, flat_back) > 0.2


def test_a_twist_of_amount_zero_is_the_identity(flat_front: np.ndarray) -> None:
    lines = ([[-5, 0], [205, 0]], [[-5, 120], [205, 120]])
    twist = Sheet(FRONT, BACK, (Twist(lines, Track.of([(0, 0), (1, 1)]), alpha=2 * np.pi),))
    assert differs(rgb(twist, 0.0), flat_front) < 0.01
    twisted = rgb(twist, 1.0)
    assert differs(twisted, flat_front) > 0.2
    # the back's colour shows in the twisted ribbon, never in the flat one
    teal = np.array([168, 218, 220], float)
    assert (np.abs(twisted - teal).max(axis=2) < 20).mean() > 0.05
    assert (np.abs(flat_front - teal).max(axis=2) < 20).mean() == 0.0


def test_keyframes_interpolate_in_time() -> None:
    fold = Sheet(FRONT, BACK, (Fold((FoldLineKey(0, [[130, -10], [130, 130]]),), [180, 60],
                                    Track.of([(0, 0), (2, 180)]), refine=None),))
    ev = SheetEvaluator(fold)
    widths = []
    for t in (0.0, 0.5, 1.5, 2.0):
        xs = np.concatenate([d.points[:, 0] for d in ev.frame(t).drawables])
        widths.append(float(xs.max() - xs.min()))
    # the flap at 45°, then 135°: its far edge at 130 + 70·cos θ
    np.testing.assert_allclose(widths, [200.0, 130.0 + 70 * np.cos(np.radians(45)), 130.0, 130.0], atol=0.6)
    assert ev.duration == 2.0


def test_handles_follow_their_keys() -> None:
    points = [[5, 5], [5, 115], [195, 60]]
    drag = Sheet(FRONT, BACK, (Handles(points, Track.of([(0, [5, 5, 5, 115, 195, 60]),
                                                          (1, [5, 5, 5, 115, 235, 60])])),))
    frame = pose_sheet(drag, 1.0)
    xs = np.concatenate([d.points[:, 0] for d in frame.drawables])
    assert xs.max() > 225.0  # the card stretched toward the dragged handle
    rest = pose_sheet(drag, 0.0)
    xs0 = np.concatenate([d.points[:, 0] for d in rest.drawables])
    assert xs0.max() == pytest.approx(200.0, abs=1.5)


def test_operations_that_do_not_combine_are_refused() -> None:
    lines = ([[-5, 0], [205, 0]], [[-5, 120], [205, 120]])
    mixed = Sheet(FRONT, BACK, (Twist(lines, Track.constant(1.0)),
                                Fold((FoldLineKey(0, [[130, -10], [130, 130]]),), [180, 60], Track.constant(90))))
    with pytest.raises(SheetError, match="not supported yet"):
        SheetEvaluator(mixed)


def test_a_stroke_across_a_fold_never_reaches_past_the_crease(tmp_path: Path) -> None:
    svg = ('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 200 100">'
           '<rect x="0" y="0" width="200" height="100" fill="#eeeeee"/>'
           '<path d="M 20 50 L 180 50" stroke="#000000" stroke-width="10" fill="none"/></svg>')
    side = ArtSource(text=svg)
    fold = Sheet(side, side, (Fold((FoldLineKey(0, [[100, -10], [100, 110]]),), [150, 50], Track.constant(180),
                                   "backward", refine=None),))
    frame = pose_sheet(fold, 0.0)
    xs = np.concatenate([d.points[:, 0] for d in frame.drawables])
    assert xs.max() <= 100.0 + 1e-6  # the line, 10 px wide, stops at the crease with the paper
    # and the line is still there, as an area of its colour on the part that stayed
    line = [d for d in frame.drawables if d.style.fill == "#000000"]
    assert line and max(d.points[:, 0].max() for d in line) == pytest.approx(100.0, abs=1e-6)
