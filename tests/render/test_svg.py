"""SVG output: a valid SVG 1.1 document, one path per drawable, ids, escaping, scaling, errors."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from twofold.errors import OutputError, RenderError
from twofold.frame import Drawable, Frame
from twofold.model.core import Style
from twofold.render.svg import frame_to_svg, pixel_size, write_svg
from render_shapes import square_points

NS = "{http://www.w3.org/2000/svg}"
XML_ID = re.compile(r"[A-Za-z][A-Za-z0-9_.\-]*")
NUMBER = re.compile(r"-?\d+\.\d{2}")


def wave_points(n_segments: int = 3) -> np.ndarray:
    """An open cubic wave of ``n_segments`` segments: 3k + 1 points."""
    x = np.linspace(10, 90, 3 * n_segments + 1)
    y = 50 + 20 * np.sin(x / 9.0)
    return np.c_[x, y]


def drawable(stroke_id: str, points: np.ndarray | None = None, closed: bool = True,
             style: Style | None = None) -> Drawable:
    pts = square_points(10, 10, 40, 40) if points is None else points
    return Drawable(stroke_id, pts, closed, style or Style(fill="#ff0000", stroke="#000000"), 0.0)


@pytest.fixture
def frame() -> Frame:
    return Frame(200.0, 100.0, "#ffffff", (
        drawable("body"),
        drawable("arm", wave_points(), closed=False, style=Style(fill=None, stroke="navy", stroke_width=3)),
        drawable("eye", square_points(50, 20, 60, 30), style=Style(fill="rgba(0, 128, 0, 0.5)", stroke=None)),
    ))


def parse(text: str) -> ET.Element:
    assert text.startswith('<?xml version="1.0" encoding="UTF-8"?>')
    return ET.fromstring(text.encode("utf-8"))


def paths(root: ET.Element) -> list[ET.Element]:
    return root.findall(f"{NS}path")


def test_document_is_svg_1_1_with_canvas_view_box(frame: Frame) -> None:
    root = parse(frame_to_svg(frame))
    assert root.tag == f"{NS}svg"
    assert root.get("version") == "1.1"
    assert root.get("viewBox") == "0 0 200 100"
    assert (root.get("width"), root.get("height")) == ("200", "100")


def test_one_path_per_drawable_in_paint_order(frame: Frame) -> None:
    elements = paths(parse(frame_to_svg(frame)))
    assert [e.get("data-stroke") for e in elements] == ["body", "arm", "eye"]
    assert [e.get("id") for e in elements] == ["body", "arm", "eye"]


def test_background_rect_only_when_the_frame_has_one(frame: Frame) -> None:
    rect = parse(frame_to_svg(frame)).find(f"{NS}rect")
    assert rect is not None and rect.get("fill") == "#ffffff" and rect.get("width") == "200"
    bare = Frame(200.0, 100.0, None, frame.drawables)
    assert parse(frame_to_svg(bare)).find(f"{NS}rect") is None


def test_closed_path_data_returns_to_the_first_point() -> None:
    pts = square_points(10, 10, 40, 40)
    d = paths(parse(frame_to_svg(Frame(50, 50, None, (drawable("sq", pts),)))))[0].get("d")
    assert d is not None and d.startswith("M10.00 10.00 C") and d.endswith(" Z")
    numbers = [float(v) for v in NUMBER.findall(d)]
    assert len(numbers) == 2 * (len(pts) + 1)  # P0, then 3 points per segment, the last one P0 again
    assert numbers[-2:] == [10.0, 10.0]
    assert NUMBER.fullmatch(d.split()[1])  # two decimals


def test_open_path_data_has_3k_plus_1_points_and_no_close() -> None:
    pts = wave_points(4)
    d = paths(parse(frame_to_svg(Frame(100, 100, None, (drawable("w", pts, closed=False),)))))[0].get("d")
    assert d is not None and not d.endswith("Z")
    numbers = [float(v) for v in NUMBER.findall(d)]
    assert len(numbers) == 2 * len(pts)
    np.testing.assert_allclose(np.reshape(numbers, (-1, 2)), pts, atol=0.005)


def test_style_attributes(frame: Frame) -> None:
    body, arm, eye = paths(parse(frame_to_svg(frame)))
    assert (body.get("fill"), body.get("stroke"), body.get("stroke-width")) == ("#ff0000", "#000000", "2")
    assert (arm.get("fill"), arm.get("stroke"), arm.get("stroke-width")) == ("none", "#000080", "3")
    assert (eye.get("fill"), eye.get("fill-opacity"), eye.get("stroke")) == ("#008000", "0.5", "none")
    for e in (body, arm, eye):
        assert e.get("stroke-linejoin") == "round" and e.get("stroke-linecap") == "round"
        assert e.get("opacity") == "1"


def test_ids_are_xml_safe_and_unique() -> None:
    ids = ["body", "body", "1st", "left eye", "left_eye", "ünï", "", "a:b", "body-2"]
    frame = Frame(50, 50, None, tuple(drawable(i) for i in ids))
    elements = paths(parse(frame_to_svg(frame)))
    got = [e.get("id") for e in elements]
    assert all(g is not None and XML_ID.fullmatch(g) for g in got), got
    assert len(set(got)) == len(got)
    assert [e.get("data-stroke") for e in elements] == ids
    assert got[2] == "s-1st"


def test_special_characters_are_escaped() -> None:
    nasty = 'a<b>&"c\'\td\ne'
    frame = Frame(50, 50, None, (drawable(nasty),))
    text = frame_to_svg(frame)
    assert "<b>" not in text
    assert paths(parse(text))[0].get("data-stroke") == nasty


@settings(max_examples=60, deadline=None)
@given(st.lists(st.text(st.characters(blacklist_categories=("Cs", "Cc", "Cn")), max_size=12), min_size=1, max_size=6))
def test_any_stroke_ids_round_trip(ids: list[str]) -> None:
    frame = Frame(50, 50, None, tuple(drawable(i) for i in ids))
    elements = paths(parse(frame_to_svg(frame)))
    assert [e.get("data-stroke") for e in elements] == ids
    got = [e.get("id") for e in elements]
    assert len(set(got)) == len(got) and all(XML_ID.fullmatch(g or "") for g in got)


def test_control_characters_that_xml_cannot_hold_are_refused() -> None:
    with pytest.raises(RenderError, match="control character"):
        frame_to_svg(Frame(50, 50, None, (drawable("a\x01b"),)))


@pytest.mark.parametrize(("w", "h", "size", "expected"), [
    (200, 100, 512, ("512", "256")),
    (100, 200, 50, ("25", "50")),
    (300, 300, 64, ("64", "64")),
])
def test_size_scales_the_longer_side(w: float, h: float, size: int, expected: tuple[str, str]) -> None:
    root = parse(frame_to_svg(Frame(w, h, None, (drawable("a"),)), size=size))
    assert (root.get("width"), root.get("height")) == expected
    assert root.get("viewBox") == f"0 0 {w} {h}"


@pytest.mark.parametrize("size", [0, -3, 2.5, True])
def test_bad_size_is_a_render_error(size: object) -> None:
    with pytest.raises(RenderError, match="size"):
        frame_to_svg(Frame(50, 50, None, ()), size=size)  # type: ignore[arg-type]


def test_pixel_size_keeps_aspect() -> None:
    assert pixel_size(Frame(400, 300, None, ()), 512) == (512, 384)
    assert pixel_size(Frame(400, 300, None, ()), None) == (400, 300)
    with pytest.raises(RenderError, match="canvas"):
        pixel_size(Frame(0, 300, None, ()), 512)


@pytest.mark.parametrize(("points", "closed", "match"), [
    (np.zeros((4, 2)), True, "closed path: expected 3k points"),
    (np.zeros((6, 2)), False, r"open path: expected 3k \+ 1 points"),
    (np.zeros((6, 3)), True, r"expected an \(M, 2\) array"),
    (np.array([[0, 0], [1, np.nan], [2, 2]], dtype=float), True, "not all finite"),
])
def test_bad_control_polygons_name_the_stroke(points: np.ndarray, closed: bool, match: str) -> None:
    with pytest.raises(RenderError, match=match) as info:
        frame_to_svg(Frame(50, 50, None, (drawable("jaw", points, closed=closed),)))
    assert "'jaw'" in str(info.value)


def test_bad_colour_names_the_stroke_and_the_colour() -> None:
    with pytest.raises(RenderError, match=r"stroke 'jaw': fill: colour 'redd'"):
        frame_to_svg(Frame(50, 50, None, (drawable("jaw", style=Style(fill="redd")),)))
    with pytest.raises(RenderError, match=r"frame background: colour '#12'"):
        frame_to_svg(Frame(50, 50, "#12", ()))


@pytest.mark.parametrize(("style", "match"), [
    (Style(stroke_width=-1.0), "stroke_width"),
    (Style(opacity=1.5), "opacity"),
])
def test_bad_style_values_are_refused(style: Style, match: str) -> None:
    with pytest.raises(RenderError, match=match):
        frame_to_svg(Frame(50, 50, None, (drawable("a", style=style),)))


def test_zero_width_stroke_is_no_stroke() -> None:
    e = paths(parse(frame_to_svg(Frame(50, 50, None, (drawable("a", style=Style(stroke_width=0)),)))))[0]
    assert e.get("stroke") == "none"


def test_write_svg_is_atomic_and_matches(tmp_path: Path, frame: Frame) -> None:
    target = tmp_path / "f.svg"
    write_svg(frame, target, size=64)
    assert target.read_text(encoding="utf-8") == frame_to_svg(frame, size=64)
    assert [p.name for p in tmp_path.iterdir()] == ["f.svg"]


def test_write_svg_into_a_missing_folder_is_a_render_error(tmp_path: Path, frame: Frame) -> None:
    with pytest.raises(OutputError, match="does not exist"):
        write_svg(frame, tmp_path / "nope" / "f.svg")


def test_a_frame_shows_itself_in_jupyter_as_svg(frame: Frame) -> None:
    text = frame._repr_svg_()
    root = parse(text)
    assert root.tag == f"{NS}svg" and len(paths(root)) == len(frame.drawables)
