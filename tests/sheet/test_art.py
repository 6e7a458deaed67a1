"""Reading a sheet's artwork: shapes, hierarchy, flattening, fill rules, the silhouette, the back's fit."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely

from twofold.errors import FileFormatError, SheetError
from twofold.sheet.art import (
    ArtNode,
    ArtShape,
    fill_region,
    fit_back_to_front,
    flatten_cubics,
    map_points,
    mirrored,
    read_art,
    silhouette_iou,
)

DATA = Path(__file__).parent / "data"
FRONT = DATA / "front.svg"
BACK = DATA / "back.svg"
CARD_AREA = 200 * 120 - (4 - math.pi) * 12**2  # the rounded card: corners of radius 12


def svg(body: str, box: str = "0 0 100 100") -> str:
    return f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{box}">{body}</svg>'


@pytest.fixture(scope="module")
def front():
    return read_art(FRONT)


@pytest.fixture(scope="module")
def back():
    return read_art(BACK)


def by_id(art, sid: str) -> ArtShape:
    return next(s for s in art.root.shapes() if s.id == sid)


# ---------------------------------------------------------------------------------------------------
# reading


def test_reads_canvas_shapes_and_groups_in_paint_order(front) -> None:
    assert (front.width, front.height) == (200.0, 120.0)
    assert [s.id for s in front.root.shapes()] == [
        "card", "sun", "ray-1", "ray-2", "letter-o", "letter-t", "smile", "underline"]
    assert [n.id for n in front.root.nodes()][1:] == ["picture", "rays", "title", "decor"]
    rays = next(n for n in front.root.nodes() if n.id == "rays")
    picture = next(n for n in front.root.nodes() if n.id == "picture")
    assert rays in picture.children
    assert front.root.shape_count == 8
    assert front.warnings == ()


def test_node_boxes_hold_their_children(front) -> None:
    for node in front.root.nodes():
        x0, y0, x1, y1 = node.box
        for s in node.shapes():
            pts = np.concatenate([*s.rings, *s.open_paths])
            assert pts[:, 0].min() >= x0 and pts[:, 0].max() <= x1
            assert pts[:, 1].min() >= y0 and pts[:, 1].max() <= y1


def test_style_and_transforms(front) -> None:
    card = by_id(front, "card")
    assert card.style.fill == "#f4e3c1" and card.style.stroke == "#333333" and card.style.stroke_width == 2.0
    sun = by_id(front, "sun")
    centre = sun.rings[0].mean(axis=0)
    np.testing.assert_allclose(centre, [55, 60], atol=1e-9)  # translate(55 60)
    np.testing.assert_allclose(np.linalg.norm(sun.rings[0] - [55, 60], axis=1), 28, atol=0.01)
    line = by_id(front, "underline")
    assert line.rings == () and len(line.open_paths) == 1 and line.style.fill is None
    np.testing.assert_allclose(line.open_paths[0], [[108, 70], [182, 70]])


def test_arc_under_a_skew_is_the_skewed_ellipse(front) -> None:
    # the arcs are turned into cubics before the transform: the points lie on the skewed ellipse
    smile = by_id(front, "smile")
    m = np.array([[1.0, math.tan(math.radians(30))], [0.0, 1.0]])
    local = (smile.rings[0] - [140, 92]) @ np.linalg.inv(m).T
    np.testing.assert_allclose((local[:, 0] / 20) ** 2 + (local[:, 1] / 10) ** 2, 1.0, atol=2e-3)
    # a skew keeps areas: π·20·10, less what the chords cut off
    assert smile.region.area == pytest.approx(math.pi * 200, rel=0.015)


def test_flattening_stays_within_tolerance() -> None:
    for tol in (1.0, 0.25, 0.05):
        art = read_art(svg('<circle id="c" cx="50" cy="50" r="40" fill="red"/>'), tolerance=tol)
        ring = by_id(art, "c").rings[0]
        mids = 0.5 * (ring + np.roll(ring, -1, axis=0))
        sag = 40 - np.linalg.norm(mids - [50, 50], axis=1)
        assert sag.max() <= tol + 0.02  # 0.02: the arc's cubic is off the circle by 2.7e-4 of the radius
        assert sag.max() > tol / 8  # and not much finer than asked


def test_flatten_cubics_keeps_lines_as_lines() -> None:
    line = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
    np.testing.assert_array_equal(flatten_cubics(line, False, 0.25), [[0, 0], [3, 0]])
    square = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [3, 1], [3, 2], [3, 3], [2, 3], [1, 3], [0, 3], [0, 2],
                       [0, 1]], dtype=float)
    assert len(flatten_cubics(square, True, 0.25)) == 4


def test_counter_of_letter_o_is_a_hole(front) -> None:
    o = by_id(front, "letter-o")
    assert o.fill_rule == "nonzero" and len(o.rings) == 2
    assert o.region.area == pytest.approx(30 * 40 - 14 * 24)


def test_fill_rules_on_a_self_crossing_star() -> None:
    star = [(50 + 40 * math.sin(4 * math.pi * k / 5), 50 - 40 * math.cos(4 * math.pi * k / 5)) for k in range(5)]
    d = "M" + " L".join(f"{x:.9f} {y:.9f}" for x, y in star) + " Z"
    nonzero = read_art(svg(f'<path id="s" d="{d}" fill="red"/>'))
    evenodd = read_art(svg(f'<path id="s" d="{d}" fill="red" fill-rule="evenodd"/>'))
    assert any("crosses itself" in w and 'id="s"' in w for w in nonzero.warnings)
    nz, eo = by_id(nonzero, "s").region, by_id(evenodd, "s").region
    assert nz.is_valid and eo.is_valid
    # the inner pentagon winds twice: nonzero fills it, evenodd does not
    r = 40 * math.cos(math.radians(72)) / math.cos(math.radians(36))
    pentagon = 2.5 * r * r * math.sin(math.radians(72))
    assert nz.area - eo.area == pytest.approx(pentagon, rel=1e-6)
    assert nz.contains(shapely.Point(50, 50)) and not eo.contains(shapely.Point(50, 50))


def test_fill_region_of_nested_rings() -> None:
    outer = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    inner_same = np.array([[2, 2], [8, 2], [8, 8], [2, 8]], float)  # same direction: nonzero fills it
    assert fill_region([outer, inner_same], "nonzero").area == pytest.approx(100)
    assert fill_region([outer, inner_same], "evenodd").area == pytest.approx(64)
    assert fill_region([outer, inner_same[::-1]], "nonzero").area == pytest.approx(64)
    assert fill_region([], "nonzero").is_empty


def test_open_filled_subpath_is_filled_and_stroked_open() -> None:
    art = read_art(svg('<rect id="bg" width="100" height="100" fill="white"/>'
                       '<path id="v" d="M10 10 L50 90 L90 10" fill="red" stroke="black"/>'))
    v = by_id(art, "v")
    assert not v.stroke_rings and v.region.area == pytest.approx(0.5 * 80 * 80)
    assert any(len(p) == 3 for p in v.open_paths)  # the open stroke, without the closing edge


def test_text_and_untitled_shapes() -> None:
    art = read_art(svg('<rect width="100" height="100" fill="white"/><circle cx="5" cy="5" r="2" fill="red"/>'
                       '<circle cx="9" cy="5" r="2" fill="red"/><text id="t" x="3" y="40">hi</text>'))
    assert [s.id for s in art.root.shapes()] == ["rect-1", "circle-1", "circle-2"]
    assert any("<text" in w and "convert text to paths" in w for w in art.warnings)


# ---------------------------------------------------------------------------------------------------
# the silhouette


def test_silhouette_is_the_union_of_the_filled_shapes(front) -> None:
    union = shapely.union_all([s.region for s in front.root.shapes() if s.filled])
    assert front.silhouette.geom_type == "Polygon"
    assert front.silhouette.symmetric_difference(union).area < 1e-6
    assert front.silhouette.area == pytest.approx(CARD_AREA, rel=1e-3)


def test_silhouette_fills_holes_with_a_warning() -> None:
    donut = read_art(svg('<path id="d" fill-rule="evenodd" fill="red" '
                         'd="M10 50 A40 40 0 1 0 90 50 A40 40 0 1 0 10 50 Z M30 50 A20 20 0 1 0 70 50 '
                         'A20 20 0 1 0 30 50 Z"/>'))
    assert by_id(donut, "d").region.area == pytest.approx(math.pi * (1600 - 400), rel=0.01)
    assert not donut.silhouette.interiors
    assert donut.silhouette.area == pytest.approx(math.pi * 1600, rel=0.01)
    assert any("hole" in w for w in donut.warnings)


def test_separate_pieces_keep_the_largest_with_a_warning() -> None:
    art = read_art(svg('<rect id="big" width="60" height="60" fill="red"/>'
                       '<rect id="small" x="80" y="80" width="10" height="10" fill="red"/>'))
    assert art.silhouette.area == pytest.approx(3600)
    assert any("2 separate pieces" in w for w in art.warnings)


def test_gaps_of_flattening_error_are_closed() -> None:
    art = read_art(svg('<rect width="50" height="50" fill="red"/><rect x="50.2" width="40" height="50" fill="red"/>'))
    assert art.silhouette.geom_type == "Polygon" and art.warnings == ()
    assert art.silhouette.area == pytest.approx(90.2 * 50, rel=1e-3)


def test_strokes_do_not_make_the_silhouette() -> None:
    art = read_art(svg('<rect width="50" height="50" fill="red"/>'
                       '<circle cx="80" cy="80" r="10" fill="none" stroke="black"/>'))
    assert art.silhouette.area == pytest.approx(2500) and art.warnings == ()


# ---------------------------------------------------------------------------------------------------
# errors


@pytest.mark.parametrize("text, message", [
    ("<this is not xml", "not well-formed XML"),
    ('<html xmlns="http://www.w3.org/1999/xhtml"/>', "not an SVG file"),
    ('<!DOCTYPE svg [<!ENTITY a "b">]><svg xmlns="http://www.w3.org/2000/svg"/>', "entity"),
])
def test_not_svg_is_a_file_format_error(text: str, message: str) -> None:
    with pytest.raises(FileFormatError, match=message):
        read_art(text)


def test_missing_file_names_it(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match="nope.svg: no such file"):
        read_art(tmp_path / "nope.svg")


@pytest.mark.parametrize("body", [
    '<line id="l" x1="0" y1="0" x2="10" y2="10" stroke="black"/>',
    '<circle id="c" cx="50" cy="50" r="10" fill="none" stroke="black"/>',
    '<text id="t">no shapes</text>',
])
def test_no_closed_filled_shape_is_a_sheet_error(tmp_path: Path, body: str) -> None:
    path = tmp_path / "lines.svg"
    path.write_text(svg(body))
    with pytest.raises(SheetError, match=r"lines\.svg: no closed filled shape"):
        read_art(path)


def test_bad_tolerance() -> None:
    with pytest.raises(SheetError, match="tolerance"):
        read_art(FRONT, tolerance=0)


# ---------------------------------------------------------------------------------------------------
# the back on the front's side


def test_mirrored_back_lines_up_with_the_front(front, back) -> None:
    laid = mirrored(back)
    assert silhouette_iou(front.silhouette, laid.silhouette) > 0.9999
    star = by_id(back, "star").rings[0]
    np.testing.assert_allclose(by_id(laid, "star").rings[0], np.stack([200 - star[:, 0], star[:, 1]], axis=1))
    assert by_id(laid, "moon").region.area == pytest.approx(by_id(back, "moon").region.area)
    # the star drawn near the back's left edge lies near the front's right edge
    assert by_id(laid, "star").box[0] > 100
    assert mirrored(laid).root.box == pytest.approx(back.root.box)


def test_fit_leaves_a_matching_back_alone(front, back) -> None:
    laid = mirrored(back)
    fitted, warnings = fit_back_to_front(front, laid)
    assert fitted is laid and warnings == ()


def test_fit_moves_a_back_drawn_elsewhere(front) -> None:
    # the card drawn on a wider canvas, 40 px to the right: a move lines it up
    shifted = read_art(svg('<rect id="card" x="40" y="0" width="200" height="120" rx="12" fill="#a8dadc"/>'
                           '<circle id="dot" cx="60" cy="50" r="5" fill="red"/>', box="0 0 300 120"))
    fitted, warnings = fit_back_to_front(front, shifted)
    assert len(warnings) == 1 and "moved by (-40, 0)" in warnings[0]
    assert silhouette_iou(front.silhouette, fitted.silhouette) > 0.9999
    np.testing.assert_allclose(by_id(fitted, "dot").rings[0].mean(axis=0), [20, 50], atol=1e-9)


def test_fit_maps_the_back_box_onto_the_front(front) -> None:
    small = read_art(svg('<rect id="card" x="10" y="20" width="100" height="60" fill="blue"/>'
                         '<circle id="dot" cx="60" cy="50" r="5" fill="red" stroke="black" stroke-width="2"/>',
                         box="0 0 120 100"))
    fitted, warnings = fit_back_to_front(front, small)
    assert fitted.silhouette.bounds == pytest.approx(front.silhouette.bounds)
    assert len(warnings) == 1 and "scaled by (2, 2)" in warnings[0]
    assert silhouette_iou(front.silhouette, fitted.silhouette) > 0.99
    dot = by_id(fitted, "dot")
    np.testing.assert_allclose(dot.rings[0].mean(axis=0), [100, 60], atol=1e-9)
    assert dot.style.stroke_width == pytest.approx(4.0)


def test_fit_warns_when_outlines_still_differ(front) -> None:
    diamond = read_art(svg('<polygon id="d" points="50,0 100,50 50,100 0,50" fill="blue"/>'))
    _, warnings = fit_back_to_front(front, diamond)
    assert len(warnings) == 2 and "still differs" in warnings[1]


def test_map_points_moves_every_point_once(front) -> None:
    calls: list[int] = []

    def shift(p: np.ndarray) -> np.ndarray:
        calls.append(len(p))
        return p + [1.0, 2.0]

    moved = map_points(front.root, shift)
    assert len(calls) == 1
    assert isinstance(moved, ArtNode) and [n.id for n in moved.nodes()] == [n.id for n in front.root.nodes()]
    assert moved.box == pytest.approx(np.add(front.root.box, [1, 2, 1, 2]))
    for a, b in zip(front.root.shapes(), moved.shapes(), strict=True):
        assert b.box == pytest.approx(np.add(a.box, [1, 2, 1, 2]))
        assert b.region.area == pytest.approx(a.region.area) if a.filled else True


def test_moved_shapes_have_every_field(front) -> None:
    import dataclasses

    moved = next(map_points(front.root, lambda p: p + 1.0).shapes())
    assert set(vars(moved)) == {f.name for f in dataclasses.fields(ArtShape)}
    assert all(not r.flags.writeable for r in moved.rings)
