"""Contact sheets: grid layout, unique ids across cells, labels, SVG and PNG files."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from twofold.errors import OutputError, RenderError
from twofold.frame import Drawable, Frame
from twofold.model.core import Style
from twofold.render.sheet import contact_sheet_png, contact_sheet_svg, view_label, write_contact_sheet
from render_shapes import square_points

NS = "{http://www.w3.org/2000/svg}"


@pytest.fixture
def views() -> list[Frame]:
    """Five views of a red square whose canvas is not square, so cells are letterboxed."""
    d = Drawable("sq", square_points(0, 0, 200, 100), True, Style(fill="#ff0000", stroke=None), 0.0)
    return [Frame(200.0, 100.0, "#ffffff", (d,), yaw_deg=30.0 * i, pitch_deg=-15.0 if i % 2 else 0.0)
            for i in range(5)]


def test_view_label() -> None:
    assert view_label(Frame(1, 1, None, (), yaw_deg=30, pitch_deg=0)) == "yaw 30° pitch 0°"
    rolled = Frame(1, 1, None, (), yaw_deg=-12.5, pitch_deg=10, roll_deg=5)
    assert view_label(rolled) == "yaw -12.5° pitch 10° roll 5°"


def test_svg_sheet_nests_each_frame(views: list[Frame]) -> None:
    root = ET.fromstring(contact_sheet_svg(views, columns=3, cell_size=100).encode())
    cells = root.findall(f"{NS}g")
    assert [c.get("id") for c in cells] == [f"cell-{i}" for i in range(5)]
    assert all(c.get("transform", "").startswith("translate(") for c in cells)
    ids = [p.get("id") for p in root.iter(f"{NS}path")]
    assert ids == [f"c{i}-sq" for i in range(5)] and len(set(ids)) == 5
    assert [p.get("data-stroke") for p in root.iter(f"{NS}path")] == ["sq"] * 5
    texts = [t.text for t in root.iter(f"{NS}text")]
    assert texts == [view_label(f) for f in views]
    assert int(root.get("width", "0")) > 3 * 100 and int(root.get("height", "0")) > 2 * 100


def test_labels_given_absent_or_wrong(views: list[Frame]) -> None:
    root = ET.fromstring(contact_sheet_svg(views, 2, 64, labels=[f"<{i}>" for i in range(5)]).encode())
    assert [t.text for t in root.iter(f"{NS}text")] == [f"<{i}>" for i in range(5)]
    assert ET.fromstring(contact_sheet_svg(views, 2, 64, labels=None).encode()).find(f"{NS}text") is None
    with pytest.raises(RenderError, match="2 labels for 5 frames"):
        contact_sheet_svg(views, 2, 64, labels=["a", "b"])


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"columns": 0}, "columns"), ({"cell_size": 4}, "cell_size"), ({"labels": "views"}, "labels"),
])
def test_bad_arguments(views: list[Frame], kwargs: dict[str, object], match: str) -> None:
    with pytest.raises(RenderError, match=match):
        contact_sheet_svg(views, **kwargs)  # type: ignore[arg-type]
    with pytest.raises(RenderError, match="no frames"):
        contact_sheet_svg([])


def test_png_sheet_places_frames_in_cells(views: list[Frame]) -> None:
    img = contact_sheet_png(views, columns=3, cell_size=100, labels=None)
    pad = 4
    assert img.shape == (pad + 2 * (100 + pad), pad + 3 * (100 + pad), 3)
    # the second cell's frame is 100 x 50, centred vertically: red in its middle, sheet white above it
    x0 = pad + 100 + pad
    assert (img[pad + 50, x0 + 50] == [255, 0, 0]).all()
    assert (img[pad + 10, x0 + 50] == [255, 255, 255]).all()


def test_png_sheet_draws_labels(views: list[Frame]) -> None:
    with_labels = contact_sheet_png(views, 3, 100)
    without = contact_sheet_png(views, 3, 100, labels=None)
    assert with_labels.shape[0] > without.shape[0]
    band = with_labels[4 + 100:4 + 100 + 18, 4:104]
    assert (band < 200).any()  # dark text pixels under the first cell


@pytest.mark.parametrize("ext", ["svg", "png"])
def test_write_contact_sheet(tmp_path: Path, views: list[Frame], ext: str) -> None:
    target = tmp_path / f"sheet.{ext}"
    write_contact_sheet(views, target, columns=2, cell_size=64)
    assert [p.name for p in tmp_path.iterdir()] == [f"sheet.{ext}"]
    if ext == "png":
        with Image.open(target) as im:
            assert im.mode == "RGB"
    else:
        ET.fromstring(target.read_bytes())


def test_write_contact_sheet_errors(tmp_path: Path, views: list[Frame]) -> None:
    with pytest.raises(RenderError, match="supported: .svg, .png"):
        write_contact_sheet(views, tmp_path / "sheet.pdf")
    with pytest.raises(OutputError, match="does not exist"):
        write_contact_sheet(views, tmp_path / "nope" / "sheet.png")
    assert list(tmp_path.iterdir()) == []
