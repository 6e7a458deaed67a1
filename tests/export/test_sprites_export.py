"""Sprite sheets: the atlas JSON checked against its PNG, trims, pivots, the dir format and bad input."""

from __future__ import annotations

import json
from pathlib import Path
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from PIL import Image

from twofold.cli import main
from twofold.errors import RenderError
from twofold.export.packing import pack_rectangles
from twofold.export.sprites import SpriteView, render_views, write_sprites
from twofold.model.core import Canvas, Metadata, Model, Stroke, Style
from twofold.samples import sample_path
from twofold.io.jsonfile import load


FRONT, SIDE, TOP = (0.0, 0.0), (90.0, 0.0), (0.0, -90.0)


@pytest.fixture
def dot_model(ellipse_points: Callable[..., np.ndarray], make_drawn_stroke: Callable[..., Stroke]) -> Model:
    """A red dot at the model origin and a blue blob up and to one side (never over the dot at pitches
    -30..20), so every trim is lopsided."""
    drawn_stroke, ellipse = make_drawn_stroke, ellipse_points
    dot = drawn_stroke("dot", (0.0, 0.0, 0.0), {v: ellipse(12, 6, 6) for v in (FRONT, SIDE, TOP)},
                       style=Style(fill="#ff0000", stroke=None))
    blob = drawn_stroke("blob", (100.0, -100.0, 0.0), {v: ellipse(12, 20, 25) for v in (FRONT, SIDE, TOP)},
                        style=Style(fill="#0000ff", stroke=None))
    return Model((blob, dot), canvas=Canvas(400.0, 400.0, "#ffffff"), metadata=Metadata(name="dots"))


def read_sheet(json_path: Path) -> tuple[dict[str, Any], np.ndarray]:
    doc = json.loads(json_path.read_text("utf-8"))
    with Image.open(json_path.parent / doc["meta"]["image"]) as im:
        assert im.mode == "RGBA"
        return doc, np.asarray(im)


def view_of(entry: dict[str, Any], name: str) -> SpriteView:
    return SpriteView(name, entry["yaw_deg"], entry["pitch_deg"], entry["time"])


def check_atlas(doc: dict[str, Any], atlas: np.ndarray, model: Model, size: int) -> None:
    """Every rectangle inside the image, none overlapping, each holding exactly its view's trimmed render."""
    assert [atlas.shape[1], atlas.shape[0]] == [doc["meta"]["size"]["w"], doc["meta"]["size"]["h"]]
    covered = np.zeros(atlas.shape[:2], dtype=np.int32)
    for name, e in doc["frames"].items():
        f, s, src = e["frame"], e["spriteSourceSize"], e["sourceSize"]
        assert e["rotated"] is False
        assert 0 <= f["x"] and 0 <= f["y"] and f["x"] + f["w"] <= atlas.shape[1] and f["y"] + f["h"] <= atlas.shape[0]
        assert (f["w"], f["h"]) == (s["w"], s["h"])
        covered[f["y"]:f["y"] + f["h"], f["x"]:f["x"] + f["w"]] += 1
        full = render_views(model, [view_of(e, name)], size)[0]
        assert (full.shape[1], full.shape[0]) == (src["w"], src["h"])
        cell = atlas[f["y"]:f["y"] + f["h"], f["x"]:f["x"] + f["w"]]
        np.testing.assert_array_equal(cell, full[s["y"]:s["y"] + s["h"], s["x"]:s["x"] + s["w"]])
        # the trim is tight: something on each edge, nothing outside it
        alpha = cell[..., 3] > 0
        assert alpha[0].any() and alpha[-1].any() and alpha[:, 0].any() and alpha[:, -1].any(), name
        outside = full[..., 3].copy()
        outside[s["y"]:s["y"] + s["h"], s["x"]:s["x"] + s["w"]] = 0
        assert not outside.any(), name
        assert e["trimmed"] == ((s["x"], s["y"], s["w"], s["h"]) != (0, 0, src["w"], src["h"]))
    assert covered.max() == 1  # no two rectangles overlap
    assert not atlas[covered == 0, 3].any()  # and the atlas is transparent between them


def test_atlas_json_matches_its_png(tmp_path: Path) -> None:
    model = load(sample_path("head"))
    sheet = write_sprites(model, tmp_path / "atlas.png", yaws=8, pitches=[0.0, 30.0], size=96, padding=2)
    assert sheet.json_path == tmp_path / "atlas.json" and sheet.cells == 16
    doc, atlas = read_sheet(sheet.json_path)
    assert doc["meta"]["image"] == "atlas.png" and doc["meta"]["format"] == "RGBA8888"
    assert len(doc["frames"]) == 16
    check_atlas(doc, atlas, model, 96)
    views = {(e["yaw_deg"], e["pitch_deg"]) for e in doc["frames"].values()}
    assert views == {(45.0 * i, p) for i in range(8) for p in (0.0, 30.0)}
    assert "head_yaw135_pitch30_t00" in doc["frames"]
    # a turn per pitch, in yaw order, for engines that play named animations
    assert doc["animations"]["head_turn_pitch0_t00"] == [f"head_yaw{45 * i}_pitch0_t00" for i in range(8)]
    # packed tightly: the cells fill most of the atlas
    used = sum(e["frame"]["w"] * e["frame"]["h"] for e in doc["frames"].values())
    assert used / atlas[..., 0].size > 0.6


def test_pivot_is_the_model_origin(tmp_path: Path, dot_model: Model) -> None:
    sheet = write_sprites(dot_model, tmp_path / "dots.png", yaws=16, pitches=[-30.0, 0.0, 20.0], size=150)
    doc, atlas = read_sheet(sheet.json_path)
    check_atlas(doc, atlas, dot_model, 150)
    for name, e in doc["frames"].items():
        f, s, src, pivot = e["frame"], e["spriteSourceSize"], e["sourceSize"], e["pivot"]
        cell = atlas[f["y"]:f["y"] + f["h"], f["x"]:f["x"] + f["w"]].astype(float)
        red = (cell[..., 0] > 200) & (cell[..., 2] < 60) & (cell[..., 3] > 200)
        ys, xs = np.nonzero(red)
        assert len(xs) > 10, name  # the dot shows in every view
        # the pivot, from fractions of the untrimmed cell to pixels of the trimmed one, is the dot's centre
        px = pivot["x"] * src["w"] - s["x"]
        py = pivot["y"] * src["h"] - s["y"]
        assert abs((xs.mean() + 0.5) - px) < 1.0 and abs((ys.mean() + 0.5) - py) < 1.0, name
    trims = {(e["spriteSourceSize"]["x"], e["spriteSourceSize"]["y"]) for e in doc["frames"].values()}
    assert len(trims) > 4  # the trims differ from view to view, the pivot follows them


def test_frames_spread_over_the_animation(tmp_path: Path) -> None:
    hand = load(sample_path("hand"))
    sheet = write_sprites(hand, tmp_path / "hand.png", yaws=4, frames=3, size=64)
    doc, atlas = read_sheet(sheet.json_path)
    assert sorted({e["time"] for e in doc["frames"].values()}) == [0.0, 0.5, 1.0]
    assert doc["frames"]["hand_yaw90_pitch0_t02"]["time"] == 1.0
    check_atlas(doc, atlas, hand, 64)


def test_dir_format_one_png_per_view(tmp_path: Path, dot_model: Model) -> None:
    out = tmp_path / "cells"
    sheet = write_sprites(dot_model, out, yaws=4, size=80, fmt="dir")
    doc = json.loads((out / "sprites.json").read_text("utf-8"))
    assert sorted(p.name for p in out.iterdir()) == sorted([*(f"{n}.png" for n in doc["frames"]), "sprites.json"])
    assert len(sheet.images) == 4
    for name, e in doc["frames"].items():
        s = e["spriteSourceSize"]
        with Image.open(out / e["image"]) as im:
            cell = np.asarray(im)
        full = render_views(dot_model, [view_of(e, name)], 80)[0]
        np.testing.assert_array_equal(cell, full[s["y"]:s["y"] + s["h"], s["x"]:s["x"] + s["w"]])


def test_packer_never_overlaps_and_keeps_padding() -> None:
    rng = np.random.default_rng(7)
    for _ in range(50):
        sizes = [(int(w), int(h)) for w, h in rng.integers(1, 90, size=(int(rng.integers(1, 40)), 2))]
        pad = int(rng.integers(0, 4))
        p = pack_rectangles(sizes, pad)
        boxes = [(x, y, x + w, y + h) for (x, y), (w, h) in zip(p.positions, sizes, strict=True)]
        for i, a in enumerate(boxes):
            assert a[0] >= pad and a[1] >= pad and a[2] <= p.width - pad and a[3] <= p.height - pad
            for b in boxes[i + 1:]:
                assert a[2] + pad <= b[0] or b[2] + pad <= a[0] or a[3] + pad <= b[1] or b[3] + pad <= a[1]


def test_cli_atlas_and_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "rocket.png"
    assert main(["export", "sprites", "rocket", "-o", str(out), "--yaws", "16", "--pitches", "0,20",
                 "--size", "64", "--padding", "1"]) == 0
    doc, atlas = read_sheet(tmp_path / "rocket.json")
    assert len(doc["frames"]) == 32 and doc["meta"]["padding"] == 1
    check_atlas(doc, atlas, load(sample_path("rocket")), 64)
    capsys.readouterr()
    # bad input: a clear message, a non-zero exit, no traceback, nothing written
    for argv, status, words in [
        (["--size", "0"], 2, "--size: must be at least 1"),
        (["--format", "gif"], 2, "invalid choice: 'gif'"),
        (["--pitches", "0,120"], 2, "pitch must lie in -90..90"),
        (["--frames", "3"], 1, "the model has no animation"),
    ]:
        bad = tmp_path / "bad.png"
        with pytest.raises(SystemExit) if status == 2 else _no_raise():
            assert main(["export", "sprites", "rocket", "-o", str(bad), *argv]) == status
        err = capsys.readouterr().err
        assert words in err and "Traceback" not in err
        assert not bad.exists() and not bad.with_suffix(".json").exists()
    assert main(["export", "sprites", "rocket", "-o", str(tmp_path / "atlas.gif")]) == 1
    assert "a sprite atlas is a .png file" in capsys.readouterr().err


class _no_raise:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> bool:
        return False


def test_empty_model_is_refused(tmp_path: Path) -> None:
    with pytest.raises(RenderError, match="no strokes"):
        write_sprites(Model(()), tmp_path / "a.png")
    assert list(tmp_path.iterdir()) == []
