"""`twofold import svg`: one SVG file per key view, shapes matched by id, checked against exact geometry."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from twofold.errors import FileFormatError, TwofoldError, ViewError
from twofold.io.jsonfile import load, model_problems, save
from twofold.io.resample import flatten_bezier
from twofold.io.svg_import import SvgImport, import_svg_views, parse_view_spec, split_segments
from twofold.evaluate.curves import to_bezier
from twofold.model.core import Stroke

FIXTURES = Path(__file__).parent / "fixtures" / "svg"
EXAMPLE = Path(__file__).parents[2] / "docs" / "examples" / "svg-views"
#: the centre of the fixtures' 200 × 100 canvas, which becomes the model origin
CENTRE = np.array([100.0, 50.0])


def write_svg(folder: Path, name: str, body: str, root: str = 'viewBox="0 0 100 100"') -> Path:
    path = folder / name
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" {root}>\n{body}\n</svg>\n', encoding="utf-8")
    return path


@pytest.fixture
def basic() -> SvgImport:
    """The basic-shapes fixture in the front (0°, 0°) and side (90°, 0°) views."""
    return import_svg_views([(FIXTURES / "basic_front.svg", 0, 0), (FIXTURES / "basic_side.svg", 90, 0)],
                            name="basic")


@pytest.fixture
def arcs() -> SvgImport:
    return import_svg_views([(FIXTURES / "arc_transform.svg", 0, 0)])


def key(stroke: Stroke, yaw: float, pitch: float) -> np.ndarray:
    found = [k for k in stroke.keys if k.view == (yaw, pitch)]
    assert len(found) == 1, f"{stroke.id}: keys at {[k.view for k in stroke.keys]}"
    return np.asarray(found[0].points)


def on_curve(points: np.ndarray, closed: bool) -> np.ndarray:
    """The on-curve points P0, P1… of a Bézier control polygon in Drawable layout."""
    return points[0::3]


def samples(points: np.ndarray, closed: bool) -> np.ndarray:
    """Points densely along a Bézier control polygon."""
    return flatten_bezier(np.asarray(points), closed, per_segment=64)


def affine(matrix_rows: list[list[float]]) -> np.ndarray:
    m = np.eye(3)
    m[:2] = matrix_rows
    return m


def rotate(deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return affine([[c, -s, 0], [s, c, 0]])


def scale(sx: float, sy: float) -> np.ndarray:
    return affine([[sx, 0, 0], [0, sy, 0]])


def translate(tx: float, ty: float) -> np.ndarray:
    return affine([[1, 0, tx], [0, 1, ty]])


def skew_x(deg: float) -> np.ndarray:
    return affine([[1, math.tan(math.radians(deg)), 0], [0, 1, 0]])


def skew_y(deg: float) -> np.ndarray:
    return affine([[1, 0, 0], [math.tan(math.radians(deg)), 1, 0]])


def untransform(points: np.ndarray, matrix: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """Model-space points back in an element's own coordinates: undo the origin shift, then ``matrix``."""
    inv = np.linalg.inv(matrix)
    p = points + centre
    return p @ inv[:2, :2].T + inv[:2, 2]


# ------------------------------------------------------------------------------------------- view specs

@pytest.mark.parametrize("text, expected", [
    ("front.svg@0,0", (Path("front.svg"), 0.0, 0.0)),
    ("views/top.svg@0,-90", (Path("views/top.svg"), 0.0, -90.0)),
    ("me@home/side.svg@ 90 , 0 ", (Path("me@home/side.svg"), 90.0, 0.0)),
    ("back.svg@270,12.5", (Path("back.svg"), -90.0, 12.5)),
    ("back.svg@-180,0", (Path("back.svg"), 180.0, 0.0)),
    ("x.svg@1e1,-5E0", (Path("x.svg"), 10.0, -5.0)),
])
def test_parse_view_spec(text: str, expected: tuple[Path, float, float]) -> None:
    assert parse_view_spec(text) == expected


@pytest.mark.parametrize("text, says", [
    ("front.svg", "no '@YAW,PITCH'"),
    ("@0,0", "no '@YAW,PITCH'"),
    ("front.svg@", "is not two numbers"),
    ("front.svg@0", "is not two numbers"),
    ("front.svg@a,b", "is not two numbers"),
    ("front.svg@0,0,0", "is not two numbers"),
    ("front.svg@0,100", "pitch 100° is outside −90..90"),
    ("front.svg@nan,0", "is not two numbers"),
])
def test_bad_view_spec_is_named(text: str, says: str) -> None:
    with pytest.raises(ViewError) as err:
        parse_view_spec(text)
    assert repr(text) in str(err.value) and says in str(err.value)
    assert isinstance(err.value, TwofoldError)


# ------------------------------------------------------------------------------------------- basic shapes

def test_model_is_valid_and_saves(basic: SvgImport, tmp_path: Path) -> None:
    assert model_problems(basic.model) == []
    save(basic.model, tmp_path / "basic.json")
    again = load(tmp_path / "basic.json")
    assert [s.id for s in again.strokes] == [s.id for s in basic.model.strokes]
    assert again.metadata.name == "basic"


def test_canvas_is_the_first_views_viewbox(basic: SvgImport) -> None:
    # width="400" height="200" are the viewport; the viewBox (200 × 100) is the drawing's own size
    assert (basic.model.canvas.width, basic.model.canvas.height) == (200.0, 100.0)


def test_rect_corners_are_shifted_to_the_canvas_centre(basic: SvgImport) -> None:
    r = basic.model.stroke("r")
    assert r.closed and r.curve == "bezier"
    pts = key(r, 0, 0)
    assert pts.shape == (12, 2)
    corners = np.array([[10, 20], [40, 20], [40, 60], [10, 60]]) - CENTRE
    np.testing.assert_allclose(on_curve(pts, True), corners, atol=1e-9)
    # straight sides: the control points sit at thirds
    thirds = np.array([corners[0] + (corners[1] - corners[0]) * f for f in (1 / 3, 2 / 3)])
    np.testing.assert_allclose(pts[1:3], thirds, atol=1e-9)


@pytest.mark.parametrize("stroke_id, cx, cy, rx, ry", [("c", 100, 50, 20, 20), ("e", 150, 30, 30, 10)])
def test_circle_and_ellipse_lie_on_the_exact_curve(basic: SvgImport, stroke_id: str, cx: float, cy: float,
                                                   rx: float, ry: float) -> None:
    s = basic.model.stroke(stroke_id)
    pts = key(s, 0, 0)
    assert s.closed and pts.shape == (12, 2)  # one cubic per quarter
    q = samples(pts, True) + CENTRE
    r = np.hypot((q[:, 0] - cx) / rx, (q[:, 1] - cy) / ry)
    np.testing.assert_allclose(r, 1.0, atol=3e-4)
    on = on_curve(pts, True) + CENTRE
    np.testing.assert_allclose(np.hypot((on[:, 0] - cx) / rx, (on[:, 1] - cy) / ry), 1.0, atol=1e-12)


def test_line_and_polyline_are_open(basic: SvgImport) -> None:
    line = basic.model.stroke("l")
    assert not line.closed
    pts = key(line, 0, 0)
    assert pts.shape == (4, 2)
    np.testing.assert_allclose(pts[[0, 3]], np.array([[0, 0], [30, 90]]) - CENTRE, atol=1e-12)
    poly = basic.model.stroke("pl")
    assert not poly.closed
    np.testing.assert_allclose(on_curve(key(poly, 0, 0), False),
                               np.array([[10, 90], [20, 80], [30, 90]]) - CENTRE, atol=1e-12)


def test_polygon_is_closed_without_repeating_its_start(basic: SvgImport) -> None:
    pg = basic.model.stroke("pg")
    assert pg.closed
    # resampled (it has four corners in the side view), but its front key still runs round the triangle
    pts = key(pg, 0, 0) + CENTRE
    tri = np.array([[160, 60], [190, 90], [130, 90]], float)
    def cross(u: np.ndarray, v: np.ndarray) -> float:
        return float(u[0] * v[1] - u[1] * v[0])

    on_edge = [min(abs(cross(b - a, p - a)) / np.linalg.norm(b - a) for a, b in zip(tri, np.roll(tri, -1, 0)))
               for p in pts]
    assert max(on_edge) < 1e-6


def test_path_keeps_its_cubic(basic: SvgImport) -> None:
    p = basic.model.stroke("p")
    assert not p.closed and p.curve == "bezier"
    np.testing.assert_allclose(key(p, 0, 0), np.array([[60, 80], [70, 60], [90, 60], [100, 80]]) - CENTRE)
    np.testing.assert_allclose(key(p, 90, 0), np.array([[60, 80], [70, 50], [90, 50], [100, 80]]) - CENTRE)


def test_quadratic_and_relative_commands(tmp_path: Path) -> None:
    path = write_svg(tmp_path, "q.svg", '<path id="q" d="M 10 50 q 20 -40 40 0 t 40 0" fill="none" stroke="red"/>')
    q = import_svg_views([(path, 0, 0)]).model.stroke("q")
    pts = key(q, 0, 0) + 50.0
    # degree elevation: C1 = P0 + 2/3 (Q − P0), C2 = P1 + 2/3 (Q − P1); the smooth T reflects the control
    want = np.array([[10, 50], [10 + 40 / 3, 50 - 80 / 3], [50 - 40 / 3, 50 - 80 / 3], [50, 50],
                     [50 + 40 / 3, 50 + 80 / 3], [90 - 40 / 3, 50 + 80 / 3], [90, 50]], dtype=float)
    np.testing.assert_allclose(pts, want, atol=1e-9)


# ------------------------------------------------------------------------------------------- transforms

def test_group_transform_and_opacity(basic: SvgImport) -> None:
    gc = basic.model.stroke("gc")
    # translate(20,10) scale(2) of a circle at (10, 10), r 5: centre (40, 30), r 10
    q = samples(key(gc, 0, 0), True) + CENTRE
    np.testing.assert_allclose(np.hypot(q[:, 0] - 40, q[:, 1] - 30), 10.0, atol=3e-3)
    assert gc.style.opacity == pytest.approx(0.25)  # the group's 0.5 times its own 0.5
    assert gc.style.stroke_width == pytest.approx(2.0)  # stroke-width 1, scaled by 2
    assert gc.style.fill == "#008000"


def test_arc_under_non_uniform_scale_and_rotation_is_the_exact_ellipse(arcs: SvgImport) -> None:
    ring = arcs.model.stroke("ring")
    assert ring.closed
    pts = key(ring, 0, 0)
    m = translate(100, 50) @ rotate(30) @ scale(3, 1)
    local = untransform(samples(pts, True), m, CENTRE)
    np.testing.assert_allclose(np.hypot(local[:, 0], local[:, 1]), 20.0, atol=20 * 3e-4)
    np.testing.assert_allclose(np.hypot(*untransform(on_curve(pts, True), m, CENTRE).T), 20.0, atol=1e-9)
    # the image really is an ellipse 120 × 40 turned by 30°: its farthest points are 60 from the centre
    image = samples(pts, True) + CENTRE - [100, 50]
    assert np.hypot(image[:, 0], image[:, 1]).max() == pytest.approx(60.0, abs=0.02)
    assert np.hypot(image[:, 0], image[:, 1]).min() == pytest.approx(20.0, abs=0.02)


def test_rotated_elliptical_arc_under_skew(arcs: SvgImport) -> None:
    bow = arcs.model.stroke("bow")
    assert not bow.closed
    pts = key(bow, 0, 0)
    m = translate(40, 60) @ skew_x(20) @ scale(1, 2) @ rotate(-15)
    local = untransform(samples(pts, False), m, CENTRE) @ rotate(-20)[:2, :2].T  # into the ellipse's axes
    np.testing.assert_allclose(np.hypot(local[:, 0] / 30, local[:, 1] / 15), 1.0, atol=3e-4)
    t = np.unwrap(np.arctan2(local[:, 1] / 15, local[:, 0] / 30))
    assert t[0] == pytest.approx(0.0, abs=1e-6) and t[-1] == pytest.approx(2.0, abs=1e-6)
    assert np.all(np.diff(t) > 0)  # the short way, sweep-flag 1


def test_circle_under_skew(arcs: SvgImport) -> None:
    pts = key(arcs.model.stroke("blob"), 0, 0)
    local = untransform(samples(pts, True), skew_y(30), CENTRE)
    np.testing.assert_allclose(np.hypot(local[:, 0] - 150, local[:, 1] - 50), 10.0, atol=10 * 3e-4)


def test_nested_groups_and_viewport(tmp_path: Path) -> None:
    body = """<g transform="translate(10,0)"><g transform="scale(1,2)">
      <rect id="r" x="0" y="0" width="10" height="10" stroke="black" stroke-width="3"/></g></g>"""
    path = write_svg(tmp_path, "n.svg", body, 'width="100mm" height="50mm" viewBox="-50 -25 100 50"')
    result = import_svg_views([(path, 0, 0)])
    assert (result.model.canvas.width, result.model.canvas.height) == (100.0, 50.0)
    r = result.model.stroke("r")
    # the viewBox centre (0, 0) is the origin already
    np.testing.assert_allclose(on_curve(key(r, 0, 0), True), [[10, 0], [20, 0], [20, 20], [10, 20]], atol=1e-9)
    assert r.style.stroke_width == pytest.approx(3 * math.sqrt(2))


def test_canvas_from_width_and_height_without_viewbox(tmp_path: Path) -> None:
    path = write_svg(tmp_path, "wh.svg", '<circle id="c" cx="100" cy="40" r="5"/>', 'width="200" height="80"')
    result = import_svg_views([(path, 0, 0)])
    assert (result.model.canvas.width, result.model.canvas.height) == (200.0, 80.0)
    np.testing.assert_allclose(key(result.model.stroke("c"), 0, 0).mean(axis=0), [0, 0], atol=1e-9)


def test_no_canvas_size_is_an_error(tmp_path: Path) -> None:
    path = write_svg(tmp_path, "none.svg", '<circle id="c" cx="100" cy="40" r="5"/>', 'width="100%"')
    with pytest.raises(FileFormatError, match=r"none\.svg: the <svg> has no viewBox"):
        import_svg_views([(path, 0, 0)])


# ------------------------------------------------------------------------------------------- style

def test_style_comes_from_the_first_view(basic: SvgImport) -> None:
    r = basic.model.stroke("r")
    assert (r.style.fill, r.style.stroke, r.style.stroke_width, r.style.opacity) == ("#ff0000", "#000000", 2.0, 1.0)
    c = basic.model.stroke("c")
    assert (c.style.fill, c.style.stroke) == (None, "#0000ff")  # not the side view's yellow fill
    assert basic.model.stroke("e").style.fill == "#000000"  # SVG's default fill, stroke none
    assert basic.model.stroke("e").style.stroke is None


def test_style_of_a_stroke_first_drawn_in_a_later_view(basic: SvgImport) -> None:
    assert basic.model.stroke("only_side").style.fill == "#000000"


def test_css_classes_currentcolor_and_paint_opacity(tmp_path: Path) -> None:
    body = """<style>.skin { fill: #ffe0c0; stroke: currentColor }</style>
      <g color="#123456"><circle id="a" class="skin" r="5" cx="50" cy="50" fill-opacity="0.5"/></g>
      <circle id="b" r="5" cx="20" cy="20" style="fill: none; stroke: red; stroke-opacity: 0.25; opacity: 50%"/>"""
    model = import_svg_views([(write_svg(tmp_path, "css.svg", body), 0, 0)]).model
    assert (model.stroke("a").style.fill, model.stroke("a").style.stroke) == ("#ffe0c080", "#123456")
    b = model.stroke("b").style
    assert (b.fill, b.stroke, b.opacity) == (None, "#ff000040", 0.5)


def test_gradient_fill_is_reported(tmp_path: Path) -> None:
    body = """<defs><linearGradient id="g"><stop offset="0" stop-color="red"/></linearGradient></defs>
      <circle id="a" r="5" cx="50" cy="50" fill="url(#g)"/><circle id="b" r="5" fill="url(#g) #00ff00"/>"""
    result = import_svg_views([(write_svg(tmp_path, "grad.svg", body), 0, 0)])
    assert result.model.stroke("a").style.fill is None
    assert result.model.stroke("b").style.fill == "#00ff00"
    assert any("<circle id=\"a\">: fill 'url(#g)' is a gradient" in w for w in result.warnings)


# ------------------------------------------------------------------------------------------- matching

def test_ids_are_matched_across_views_in_document_order(basic: SvgImport) -> None:
    ids = [s.id for s in basic.model.strokes]
    # the front view's order, then the ids only in the side view
    assert ids == ["r", "c", "e", "l", "pl", "pg", "p", "gc", "only_side"]
    c = basic.model.stroke("c")
    assert [k.view for k in c.keys] == [(0.0, 0.0), (90.0, 0.0)]
    q = samples(key(c, 90, 0), True) + CENTRE
    np.testing.assert_allclose(np.hypot(q[:, 0] - 110, q[:, 1] - 50), 20.0, atol=0.01)


def test_missing_id_gives_no_key_in_that_view(basic: SvgImport) -> None:
    assert [k.view for k in basic.model.stroke("e").keys] == [(0.0, 0.0)]
    assert [k.view for k in basic.model.stroke("only_side").keys] == [(90.0, 0.0)]


def test_resampling_is_reported(basic: SvgImport) -> None:
    assert basic.resampled == ("pg",)
    pg = basic.model.stroke("pg")
    assert pg.curve == "spline"
    front, side = key(pg, 0, 0), key(pg, 90, 0)
    assert front.shape == side.shape == (16, 2)  # 4 handles per segment of the widest key (the square's 4)
    # arc-length stops: the square's perimeter of 140 in 16 equal steps from its first corner
    x, y = (side + CENTRE).T
    along = np.select([y == 60, x == 180, y == 90, x == 140], [x - 140, 40 + y - 60, 70 + 180 - x, 110 + 90 - y])
    assert np.all((np.isclose(y, 60) | np.isclose(y, 90)) | (np.isclose(x, 140) | np.isclose(x, 180)))
    np.testing.assert_allclose(along, np.arange(16) * 140 / 16, atol=1e-9)
    # strokes with one count in every view keep their Bézier exactly
    assert all(s.curve == "bezier" for s in basic.model.strokes if s.id != "pg")


def test_element_without_id_is_named_in_a_warning(basic: SvgImport) -> None:
    assert basic.warnings == (f"{FIXTURES / 'basic_front.svg'}: line 14, column 3: <circle> has no id: skipped",)


def test_views_are_the_given_ones(tmp_path: Path) -> None:
    a = write_svg(tmp_path, "a.svg", '<circle id="c" cx="50" cy="50" r="10"/>')
    b = write_svg(tmp_path, "b.svg", '<circle id="c" cx="40" cy="50" r="10"/>')
    model = import_svg_views([(a, 0, 0), (b, 270, -30)]).model
    assert [k.view for k in model.stroke("c").keys] == [(0.0, 0.0), (-90.0, -30.0)]


def test_split_segments_keeps_the_curve() -> None:
    pts = np.array([[0, 0], [10, 20], [30, 20], [40, 0], [30, -20], [10, -20]], float)
    split = split_segments(pts, True, 4)
    assert split.shape == (24, 2)
    np.testing.assert_allclose(split[::12], pts[::3])
    # every sample of the split curve lies on the original: compare with a dense sampling of it
    dense = flatten_bezier(pts, True, per_segment=4096)
    gap = np.linalg.norm(samples(split, True)[:, None] - dense[None], axis=2).min(axis=1)
    assert gap.max() < 0.01


# ------------------------------------------------------------------------------------------- subpaths, use, hidden

def test_multi_subpath_path_is_split_consistently(tmp_path: Path) -> None:
    front = write_svg(tmp_path, "f.svg", '<path id="eyes" d="M 20 20 h 10 v 10 h -10 Z M 60 20 h 10 v 10 h -10 Z"/>')
    side = write_svg(tmp_path, "s.svg", '<path id="eyes" d="M 40 20 h 5 v 10 h -5 Z"/>')
    result = import_svg_views([(front, 0, 0), (side, 90, 0)])
    assert [s.id for s in result.model.strokes] == ["eyes", "eyes-2"]
    assert [k.view for k in result.model.stroke("eyes").keys] == [(0.0, 0.0), (90.0, 0.0)]
    assert [k.view for k in result.model.stroke("eyes-2").keys] == [(0.0, 0.0)]
    np.testing.assert_allclose(on_curve(key(result.model.stroke("eyes-2"), 0, 0), True) + 50,
                               [[60, 20], [70, 20], [70, 30], [60, 30]])
    assert any("<path id=\"eyes\"> has 2 subpaths: imported as strokes 'eyes', 'eyes-2'" in w
               for w in result.warnings)
    assert any("'eyes-2' has no key in this view" in w for w in result.warnings)
    assert model_problems(result.model) == []


def test_split_name_taken_by_another_element(tmp_path: Path) -> None:
    path = write_svg(tmp_path, "f.svg", '<path id="a" d="M 0 0 L 1 1 M 5 5 L 6 6"/><circle id="a-2" r="3"/>')
    with pytest.raises(FileFormatError, match=r"another element has the id 'a-2'"):
        import_svg_views([(path, 0, 0)])


def test_use_is_skipped_and_never_expanded(tmp_path: Path) -> None:
    # a <use> of its own ancestor would expand without end; nested ones would multiply
    body = """<g id="g0"><circle id="c" cx="50" cy="50" r="5"/><use href="#g0" x="3"/></g>
      <use xmlns:xlink="http://www.w3.org/1999/xlink" xlink:href="#c" x="10"/>"""
    result = import_svg_views([(write_svg(tmp_path, "use.svg", body), 0, 0)])
    assert [s.id for s in result.model.strokes] == ["c"]
    assert sum("<use> is a copy by reference" in w for w in result.warnings) == 2


def test_hidden_and_non_drawn_content_is_not_imported(tmp_path: Path) -> None:
    body = """<defs><circle id="in_defs" r="3"/></defs>
      <mask id="m"><rect id="in_mask" width="5" height="5"/></mask>
      <symbol id="s"><rect id="in_symbol" width="5" height="5"/></symbol>
      <circle id="hidden" r="5" style="display:none"/>
      <circle id="zero" r="0"/>
      <text id="label" x="5" y="5">hi</text>
      <circle id="kept" cx="50" cy="50" r="5"/>"""
    result = import_svg_views([(write_svg(tmp_path, "h.svg", body), 0, 0)])
    assert [s.id for s in result.model.strokes] == ["kept"]
    text = "\n".join(result.warnings)
    assert '<circle id="hidden"> is not drawn' in text and '<circle id="zero"> is not drawn' in text
    assert '<text id="label"> is not a shape' in text
    assert "in_defs" not in text and "in_mask" not in text


def test_open_in_one_view_closed_in_another_is_an_error(tmp_path: Path) -> None:
    a = write_svg(tmp_path, "a.svg", '<path id="x" d="M 0 0 L 10 0 L 10 10 Z"/>')
    b = write_svg(tmp_path, "b.svg", '<path id="x" d="M 0 0 L 10 0 L 10 10"/>')
    with pytest.raises(FileFormatError, match=r"stroke 'x': closed in .*a\.svg .* but open in .*b\.svg"):
        import_svg_views([(a, 0, 0), (b, 90, 0)])


def test_duplicate_id_in_one_file(tmp_path: Path) -> None:
    path = write_svg(tmp_path, "d.svg", '<circle id="c" r="5"/>\n<rect id="c" width="3" height="3"/>')
    with pytest.raises(FileFormatError, match=r"d\.svg: line 3, column 1: <rect id=\"c\">: the id 'c' is "
                                              r"already used at line 2, column 1"):
        import_svg_views([(path, 0, 0)])


def test_bad_path_data_is_named(tmp_path: Path) -> None:
    path = write_svg(tmp_path, "p.svg", '<path id="p" d="M 0 0 L 10 x"/>')
    with pytest.raises(FileFormatError, match=r"p\.svg: line 2, column 1: <path id=\"p\">: cannot read the path"):
        import_svg_views([(path, 0, 0)])


# ------------------------------------------------------------------------------------------- errors

def test_not_svg(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError) as err:
        import_svg_views([(FIXTURES / "not_svg.xml", 0, 0)])
    assert str(err.value).startswith(f"{FIXTURES / 'not_svg.xml'}: line 2, column 1: the root element is <html>")
    assert "not an SVG file" in str(err.value)


def test_svg_in_another_namespace_is_not_svg(tmp_path: Path) -> None:
    path = tmp_path / "ns.svg"
    path.write_text('<svg xmlns="http://example.com/not-svg"><circle id="c" r="1"/></svg>')
    with pytest.raises(FileFormatError, match="in the namespace 'http://example.com/not-svg', expected <svg>"):
        import_svg_views([(path, 0, 0)])


def test_not_xml() -> None:
    with pytest.raises(FileFormatError) as err:
        import_svg_views([(FIXTURES / "not_xml.svg", 0, 0)])
    assert str(err.value) == (f"{FIXTURES / 'not_xml.svg'}: line 4, column 3: not well-formed XML, so not an SVG "
                              "file: mismatched tag")


def test_binary_file_is_not_xml(tmp_path: Path) -> None:
    path = tmp_path / "picture.svg"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    with pytest.raises(FileFormatError, match=r"picture\.svg: line 1, column \d+: not well-formed XML"):
        import_svg_views([(path, 0, 0)])


def test_entity_bomb_is_refused() -> None:
    with pytest.raises(FileFormatError) as err:
        import_svg_views([(FIXTURES / "entity_bomb.svg", 0, 0)])
    assert str(err.value).startswith(f"{FIXTURES / 'entity_bomb.svg'}: line 3, ")
    assert "declares the entity 'a'" in str(err.value) and "refused" in str(err.value)


def test_external_entity_is_refused(tmp_path: Path) -> None:
    secret = tmp_path / "secret.txt"
    secret.write_text("secret")
    path = tmp_path / "xxe.svg"
    path.write_text(f'<?xml version="1.0"?>\n<!DOCTYPE svg [<!ENTITY x SYSTEM "file://{secret}">]>\n'
                    '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><title>&x;</title>'
                    '<circle id="c" r="1"/></svg>')
    with pytest.raises(FileFormatError, match="declares the entity 'x'"):
        import_svg_views([(path, 0, 0)])


def test_plain_doctype_is_fine(tmp_path: Path) -> None:
    path = tmp_path / "dt.svg"
    path.write_text('<?xml version="1.0"?>\n<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" '
                    '"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">\n'
                    '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><circle id="c" r="1"/></svg>')
    assert [s.id for s in import_svg_views([(path, 0, 0)]).model.strokes] == ["c"]


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match=r"nope\.svg: no such file"):
        import_svg_views([(tmp_path / "nope.svg", 0, 0)])


def test_no_shapes_with_ids(tmp_path: Path) -> None:
    path = write_svg(tmp_path, "anon.svg", '<circle r="5"/><rect width="2" height="2"/>')
    with pytest.raises(FileFormatError, match=r"anon\.svg: no drawn shapes with ids"):
        import_svg_views([(path, 0, 0)])


def test_no_ids_in_common(tmp_path: Path) -> None:
    a = write_svg(tmp_path, "a.svg", '<circle id="head" r="5"/><circle id="nose" r="1"/>')
    b = write_svg(tmp_path, "b.svg", '<circle id="Head" r="5"/>')
    with pytest.raises(FileFormatError) as err:
        import_svg_views([(a, 0, 0), (b, 90, 0)])
    assert str(err.value).startswith(f"{a}: none of its shape ids ('head', 'nose') is in another view ({b})")


def test_duplicate_views(tmp_path: Path) -> None:
    a = write_svg(tmp_path, "a.svg", '<circle id="c" r="5"/>')
    b = write_svg(tmp_path, "b.svg", '<circle id="c" r="6"/>')
    with pytest.raises(FileFormatError, match=r"b\.svg: the view \(180°, 0°\) is already drawn by .*a\.svg"):
        import_svg_views([(a, -180, 0), (b, 180, 0)])


def test_no_views() -> None:
    with pytest.raises(FileFormatError, match="no SVG views given"):
        import_svg_views([])


def test_view_out_of_range(tmp_path: Path) -> None:
    with pytest.raises(ViewError, match="pitch 91° is outside"):
        import_svg_views([(write_svg(tmp_path, "a.svg", '<circle id="c" r="5"/>'), 0, 91)])


# ------------------------------------------------------------------------------------------- the docs example

@pytest.fixture
def pip() -> SvgImport:
    return import_svg_views([(EXAMPLE / "front.svg", 0, 0), (EXAMPLE / "side.svg", 90, 0),
                             (EXAMPLE / "top.svg", 0, -90)], name="pip")


def test_docs_example_imports_cleanly(pip: SvgImport) -> None:
    assert model_problems(pip.model) == []
    assert pip.warnings == ()
    assert pip.resampled == ("body",)  # six arcs in the side view, four in the others
    assert [s.id for s in pip.model.strokes] == ["body", "belly", "eye_left", "eye_right", "beak", "foot_left",
                                                 "foot_right"]
    assert [k.view for k in pip.model.stroke("foot_left").keys] == [(0.0, 0.0), (90.0, 0.0)]


@pytest.mark.parametrize("yaw, pitch", [(0, 0), (90, 0), (0, -90)])
def test_docs_example_key_views_reproduce_the_drawings(pip: SvgImport, yaw: float, pitch: float) -> None:
    frame = pip.model.pose(yaw, pitch)
    centre = np.array([pip.model.canvas.width, pip.model.canvas.height]) / 2
    for stroke in pip.model.strokes:
        drawn = [k for k in stroke.keys if k.view == (yaw, pitch)]
        if not drawn:
            continue
        want = to_bezier(np.asarray(drawn[0].points), stroke.curve, stroke.closed) + centre
        got = frame.drawable(stroke.id).points
        # the drawings were made with consistent anchors, so a key view gives its drawing back, up to the
        # start point the evaluator's correspondence chose for a closed curve (whole segments)
        assert got.shape == want.shape
        shifts = range(0, len(want), 3) if stroke.closed else [0]
        error = min(np.abs(np.roll(got, -k, axis=0) - want).max() for k in shifts)
        assert error < 1e-6, f"{stroke.id} at ({yaw}, {pitch}): {error}"


def test_docs_example_resampled_body_keeps_its_shape(pip: SvgImport) -> None:
    for (yaw, pitch), (rx, ry) in {(0.0, 0.0): (70, 100), (90.0, 0.0): (60, 100), (0.0, -90.0): (70, 60)}.items():
        pts = key(pip.model.stroke("body"), yaw, pitch)
        q = flatten_bezier(to_bezier(pts, "spline", True), True, 64)
        # within half a pixel of the drawn ellipse
        assert np.abs(np.hypot(q[:, 0] / rx, q[:, 1] / ry) - 1).max() * max(rx, ry) < 0.5
