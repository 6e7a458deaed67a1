"""The bundled double-sided sheet samples: an orange peeled, a ribbon twisted, a card folded, a bottle rolled.

Each sample is ``<name>.json`` beside ``<name>-front.svg`` and ``<name>-back.svg`` in
``twofold/samples/sheets`` (written by ``tools/make_sheet_samples.py``). The tests check that each loads
cleanly, is canonical, renders at its first, middle and last times, and facts of the drawings that hold
only if the operation does what it should: measured in pixels of frames rasterised at one pixel per
sheet unit, by the colours the SVGs use.
"""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from twofold.frame import Frame
from twofold.sheet.document import document_from_sheet, load_sheet, save_sheet
from twofold.sheet.evaluate import SheetEvaluator
from twofold.sheet.model import Fold, Roll, Sheet, Twist

NAMES = ("orange", "ribbon", "card", "bottle")
FOLDER = Path(str(resources.files("twofold.samples").joinpath("sheets")))


@pytest.fixture(scope="module")
def evaluators() -> dict[str, SheetEvaluator]:
    return {name: SheetEvaluator(load_sheet(FOLDER / f"{name}.json")) for name in NAMES}


def rgba(ev: SheetEvaluator, time: float, background: bool = True) -> np.ndarray:
    """The frame at ``time``, one pixel per sheet unit: (H, W, 4) int; transparent background if asked."""
    frame = ev.frame(time)
    if not background:
        frame = Frame(frame.width, frame.height, None, tuple(frame.drawables), time=time)
    return frame.to_rgba(int(round(max(frame.width, frame.height)))).astype(int)


def mask(ev: SheetEvaluator, time: float) -> np.ndarray:
    """Where the sheet is drawn at ``time``: (H, W) bool."""
    return rgba(ev, time, background=False)[..., 3] > 127


def near(img: np.ndarray, colour: str, tol: float) -> np.ndarray:
    """Pixels within ``tol`` (RGB distance) of ``colour``."""
    c = np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)])
    return np.linalg.norm(img[..., :3] - c, axis=-1) <= tol


# ---------------------------------------------------------------------------------------------- every sample


@pytest.mark.parametrize("name", NAMES)
def test_files_are_there_and_named_relatively(name: str) -> None:
    doc = json.loads((FOLDER / f"{name}.json").read_text(encoding="utf-8"))
    assert doc["name"] == name
    assert doc["front"] == f"{name}-front.svg"
    assert doc["back"] == f"{name}-back.svg"
    for side in ("front", "back"):
        svg = FOLDER / f"{name}-{side}.svg"
        root = ET.fromstring(svg.read_text(encoding="utf-8"))
        # modest art: posing clips every shape, so a side keeps to a few hundred of them
        assert sum(1 for _ in root.iter()) < 400
        assert svg.stat().st_size < 64_000


@pytest.mark.parametrize("name", NAMES)
def test_json_is_canonical(name: str, tmp_path: Path) -> None:
    path = FOLDER / f"{name}.json"
    sheet = load_sheet(path)
    assert document_from_sheet(sheet) == json.loads(path.read_text(encoding="utf-8"))
    save_sheet(sheet, tmp_path / f"{name}.json")
    assert (tmp_path / f"{name}.json").read_text(encoding="utf-8") == path.read_text(encoding="utf-8")


@pytest.mark.parametrize("name", NAMES)
def test_loads_without_warnings_and_renders_first_middle_last(name: str, evaluators: dict[str, SheetEvaluator]) -> None:
    ev = evaluators[name]
    assert ev.warnings == []
    flat = mask(ev, 0.0)
    assert flat.mean() > 0.15
    for t in (0.0, ev.duration / 2, ev.duration):
        frame = ev.frame(t)
        assert frame.warnings == ()
        assert 0 < len(frame.drawables) < 600
        img = frame.to_rgba(200)
        assert img.shape[2] == 4 and (img[..., :3] != img[0, 0, :3]).any()


@pytest.mark.parametrize("name", NAMES)
def test_art_stays_on_the_sheet(name: str, evaluators: dict[str, SheetEvaluator]) -> None:
    """Rolled, twisted or folded, nothing is drawn outside the flat sheet's outline (a pixel's slack)."""
    ev = evaluators[name]
    flat = mask(ev, 0.0)
    grown = flat.copy()
    for axis in (0, 1):
        for shift in (-2, -1, 1, 2):
            grown |= np.roll(flat, shift, axis=axis)
    for t in np.linspace(0.0, ev.duration, 9):
        drawn = mask(ev, float(t))
        assert not (drawn & ~grown).any(), f"{name} at {t:.2f} s draws off the sheet"


def test_operations_are_the_ones_shown() -> None:
    kinds = {name: [type(op) for op in load_sheet(FOLDER / f"{name}.json").operations] for name in NAMES}
    assert kinds == {"orange": [Fold, Fold, Fold], "ribbon": [Twist], "card": [Fold, Fold], "bottle": [Roll]}


# ---------------------------------------------------------------------------------------------- orange

ORANGE_CENTRE = np.array([160.0, 176.0])
ORANGE_R = 118.0
#: the wedges' axes (degrees, y down), in the order they are peeled
ORANGE_WEDGES = (345.0, 90.0, 195.0)
PITH, IMPRINT = "#fbefd2", "#f6dca8"


def _pith_per_wedge(ev: SheetEvaluator, t: float) -> np.ndarray:
    img = rgba(ev, t)
    pith = near(img, PITH, 10) | near(img, IMPRINT, 10)
    yy, xx = np.mgrid[0:img.shape[0], 0:img.shape[1]]
    # inside the rind: the turned wedges land over the fruit, and the outline's soft edge is no pith
    pith &= np.hypot(xx + 0.5 - ORANGE_CENTRE[0], yy + 0.5 - ORANGE_CENTRE[1]) < ORANGE_R - 4
    ys, xs = np.nonzero(pith)
    angle = np.degrees(np.arctan2(ys + 0.5 - ORANGE_CENTRE[1], xs + 0.5 - ORANGE_CENTRE[0])) % 360
    off = np.abs((angle[:, None] - np.array(ORANGE_WEDGES)[None, :] + 180) % 360 - 180)
    nearest = np.argmin(off, axis=1)
    return np.bincount(nearest, minlength=3)


def test_orange_peels_its_three_wedges_one_after_another(evaluators: dict[str, SheetEvaluator]) -> None:
    ev = evaluators["orange"]
    sheet: Sheet = ev.sheet
    folds = [op for op in sheet.operations if isinstance(op, Fold)]
    assert [op.direction for op in folds] == ["forward"] * 3
    assert all(op.roi is not None for op in folds)
    # each wedge turns 0 → 180° in its own second, one after another
    spans = [(op.angle.keys[0].time, op.angle.keys[-1].time) for op in folds]
    assert all(b == pytest.approx(a + 1.0) for a, b in spans)
    assert spans[1][0] >= spans[0][1] and spans[2][0] >= spans[1][1]
    assert [op.angle.keys[-1].value[0] for op in folds] == [180.0] * 3

    assert _pith_per_wedge(ev, 0.0).sum() == 0          # the whole peel, its inside hidden
    done = [spans[0][1], spans[1][1], spans[2][1]]
    for turned, t in enumerate(done, start=1):
        counts = _pith_per_wedge(ev, t)
        # a turned wedge lies over the fruit showing its pith (about 3300 px each); the others are not yet
        assert (counts[:turned] > 1500).all(), (t, counts)
        assert (counts[turned:] < 20).all(), (t, counts)
    assert _pith_per_wedge(ev, ev.duration).sum() > 3 * 1500


def test_orange_fold_lines_move_inward_along_the_wedge(evaluators: dict[str, SheetEvaluator]) -> None:
    """Fig. 11: each line is keyed twice, first at the rind, then deeper in; the pith shown grows between."""
    ev = evaluators["orange"]
    folds = [op for op in ev.sheet.operations if isinstance(op, Fold)]
    for op, axis in zip(folds, ORANGE_WEDGES, strict=True):
        u = np.array([math.cos(math.radians(axis)), math.sin(math.radians(axis))])
        depth = [float(np.mean(k.line @ u - ORANGE_CENTRE @ u)) for k in op.line]
        assert len(depth) == 2 and depth[0] > 0.9 * ORANGE_R > 0.8 * ORANGE_R > depth[1] > 0.6 * ORANGE_R
    t0, t1 = folds[0].angle.keys[0].time, folds[0].angle.keys[-1].time
    shown = [_pith_per_wedge(ev, t0 + f * (t1 - t0))[0] for f in (0.7, 0.85, 1.0)]
    assert shown[0] < shown[1] < shown[2]


# ---------------------------------------------------------------------------------------------- ribbon


def _ribbon_sides(ev: SheetEvaluator, t: float) -> tuple[int, int]:
    """Pixels of the red front and of the gold back (by hue, so that shading does not matter)."""
    img = rgba(ev, t).astype(float)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    red = (r > 90) & (g < 0.45 * r) & (b < 0.5 * r)
    gold = (r > 90) & (g > 0.5 * r) & (g < 0.85 * r) & (b < 0.35 * r)
    return int(red.sum()), int(gold.sum())


def test_ribbon_shows_its_front_flat_and_both_sides_twisted(evaluators: dict[str, SheetEvaluator]) -> None:
    ev = evaluators["ribbon"]
    op = ev.sheet.operations[0]
    assert isinstance(op, Twist)
    values = [k.value[0] for k in op.amount.keys]
    assert values[0] == 0.0 and max(values) == 1.0 and values[-1] == 0.0
    full = next(k.time for k in op.amount.keys if k.value[0] == 1.0)

    red, gold = _ribbon_sides(ev, 0.0)
    assert gold == 0 and red > 10_000
    assert {d.style.fill for d in ev.frame(0.0).drawables} <= {"#d7263d", "#9e1b2c", "#f6d6da", "#ffffff"}
    red, gold = _ribbon_sides(ev, full)
    assert red > 4000 and gold > 4000
    # front and back alternate along it: several runs of each colour across the middle of the ribbon
    img = rgba(ev, full).astype(float)
    row = img[int(ev.height / 2), :, :3]
    gold_row = (row[:, 1] > 0.5 * row[:, 0]) & (row[:, 1] < 0.85 * row[:, 0]) & (row[:, 2] < 0.35 * row[:, 0])
    runs = int(np.count_nonzero(np.diff(gold_row.astype(int)) == 1))
    assert runs >= 2
    red, gold = _ribbon_sides(ev, ev.duration)
    assert gold == 0


def test_ribbon_twists_gradually(evaluators: dict[str, SheetEvaluator]) -> None:
    ev = evaluators["ribbon"]
    op = ev.sheet.operations[0]
    assert isinstance(op, Twist)
    start = op.amount.keys[0].time
    full = next(k.time for k in op.amount.keys if k.value[0] == 1.0)
    golds = [_ribbon_sides(ev, start + f * (full - start))[1] for f in (0.0, 0.3, 0.6, 1.0)]
    assert golds[0] == 0 < golds[1] < golds[3]
    assert golds[2] > 0


# ---------------------------------------------------------------------------------------------- card

CARD_W, CARD_H = 360, 240
NOTE_INK = "#1d3557"
COVER_PINK = "#ef476f"


def test_card_folds_in_half_then_in_quarters(evaluators: dict[str, SheetEvaluator]) -> None:
    ev = evaluators["card"]
    first, second = ev.sheet.operations
    assert isinstance(first, Fold) and isinstance(second, Fold)
    half = first.angle.keys[-1].time
    flat = mask(ev, 0.0).sum()
    assert mask(ev, (half + second.angle.keys[0].time) / 2).sum() / flat == pytest.approx(0.5, abs=0.03)
    assert mask(ev, ev.duration).sum() / flat == pytest.approx(0.25, abs=0.03)
    # the folded card lies where its top-left quarter was
    ys, xs = np.nonzero(mask(ev, ev.duration))
    assert xs.max() <= CARD_W / 2 + 1 and ys.max() <= CARD_H / 2 + 1


def test_card_shows_its_back_art_the_right_way_round(evaluators: dict[str, SheetEvaluator]) -> None:
    ev = evaluators["card"]
    first, second = ev.sheet.operations
    assert isinstance(first, Fold) and isinstance(second, Fold)
    halfway = (first.angle.keys[-1].time + second.angle.keys[0].time) / 2
    img = rgba(ev, halfway)
    ink = near(img, NOTE_INK, 30)
    # folded in half: the cover's title at the top, the note's lines in the lower half, read left to right
    assert ink[15:32, 40:140].sum() > 100
    assert ink[135:225, 15:175].sum() > 600
    assert not ink[:, CARD_W // 2 + 2:].any()
    end = rgba(ev, ev.duration)
    ink = near(end, NOTE_INK, 30)
    pink = near(end, COVER_PINK, 30)
    ys, _ = np.nonzero(ink)
    # the cover: "FOR YOU" at its top (not upside down) and "LOVE" at its lower right (not mirrored)
    assert len(ys) > 100 and ys.mean() < 40
    assert pink[93:102, 120:150].sum() > 40
    assert pink[93:102, 30:60].sum() == 0
    assert not ink[CARD_H // 2 + 2:, :].any()


def test_card_second_fold_shows_the_top_of_the_stack_while_it_tilts(evaluators: dict[str, SheetEvaluator]) -> None:
    """While the folded-in-half card's lower half tilts back (below 90°), its top layer, the note, is in sight."""
    ev = evaluators["card"]
    second = ev.sheet.operations[1]
    assert isinstance(second, Fold)
    t0, t1 = second.angle.keys[0].time, second.angle.keys[-1].time
    img = rgba(ev, t0 + 0.3 * (t1 - t0))
    window = img[128:160, 20:160]
    cream = near(window, "#fff4e0", 12) | near(window, NOTE_INK, 60)
    assert cream.mean() > 0.5


# ---------------------------------------------------------------------------------------------- bottle

BOTTLE_LABEL = (44, 156, 196, 300)  # x0, x1, y0, y1


def _label_sides(ev: SheetEvaluator, t: float) -> tuple[float, float]:
    """Fractions of the label's pixels that are the front label's warm cream and the back label's blue."""
    x0, x1, y0, y1 = BOTTLE_LABEL
    img = rgba(ev, t).astype(float)[y0 + 14:y1 - 14, x0 + 4:x1 - 4]
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return float((r > b + 40).mean()), float(((b > r + 12) & (b > g)).mean())


def test_bottle_label_turns_round_and_back(evaluators: dict[str, SheetEvaluator]) -> None:
    ev = evaluators["bottle"]
    op = ev.sheet.operations[0]
    assert isinstance(op, Roll) and op.roi is not None and op.cylinder == pytest.approx(0.6)
    keys = op.amount.keys
    assert keys[0].value[0] == 0.0 and keys[-1].value[0] == 0.0 and max(k.value[0] for k in keys) == 1.0
    full = next(k.time for k in keys if k.value[0] == 1.0)
    warm, blue = _label_sides(ev, 0.0)
    assert warm > 0.7 and blue < 0.01
    warm, blue = _label_sides(ev, full)
    assert blue > 0.6 and warm < 0.02
    mid_warm, mid_blue = _label_sides(ev, (keys[0].time + full) / 2)
    assert mid_warm > 0.1 and mid_blue > 0.1
    warm, blue = _label_sides(ev, ev.duration)
    assert warm > 0.7 and blue < 0.01


def test_bottle_keeps_its_silhouette_and_only_the_label_moves(evaluators: dict[str, SheetEvaluator]) -> None:
    ev = evaluators["bottle"]
    _, _, y0, y1 = BOTTLE_LABEL
    still = rgba(ev, 0.0)
    shape = mask(ev, 0.0)
    for t in np.linspace(0.0, ev.duration, 8)[1:]:
        other = mask(ev, float(t))
        assert (other ^ shape).sum() / shape.sum() < 0.005
        img = rgba(ev, float(t))
        outside = np.ones(shape.shape, dtype=bool)
        outside[y0 - 2:y1 + 2] = False
        assert np.abs(img[outside] - still[outside]).max() <= 2
