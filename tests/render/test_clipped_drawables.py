"""A drawable's clip: only what lies inside its rings is painted, by every backend and in SVG."""

from __future__ import annotations

import numpy as np
import pytest

from twofold.errors import RenderError
from twofold.evaluate.curves import polyline_to_bezier
from twofold.frame import Drawable, Frame, derived
from twofold.model.core import Style
from twofold.render.raster import rasterize

SQUARE = polyline_to_bezier(np.array([[10.0, 10.0], [90.0, 10.0], [90.0, 90.0], [10.0, 90.0]]), True)
LEFT_HALF = (np.array([[0.0, 0.0], [50.0, 0.0], [50.0, 100.0], [0.0, 100.0]]),)
RED = Style(fill="#ff0000", stroke="#000000", stroke_width=4.0)


def frame(*drawables: Drawable) -> Frame:
    return Frame(100.0, 100.0, "#ffffff", drawables)


@pytest.mark.parametrize("backend", ["skia", "resvg"])
def test_only_the_inside_of_the_clip_is_painted(backend: str) -> None:
    im = rasterize(frame(Drawable("a", SQUARE, True, RED, 0.0, clip=LEFT_HALF)), 100, backend=backend)
    assert tuple(im[50, 30]) == (255, 0, 0, 255)      # inside square and clip
    assert tuple(im[50, 70]) == (255, 255, 255, 255)  # inside the square, outside the clip: background
    assert tuple(im[10, 70]) == (255, 255, 255, 255)  # its outline is clipped too
    assert im[10, 30, 0] < 80                          # the outline inside the clip is drawn


@pytest.mark.parametrize("backend", ["skia", "resvg"])
def test_a_clip_with_a_hole_is_even_odd_and_ends_with_its_run(backend: str) -> None:
    ring = (np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 100.0]]),
            np.array([[40.0, 40.0], [60.0, 40.0], [60.0, 60.0], [40.0, 60.0]]))
    clipped = Drawable("a", SQUARE, True, Style(fill="#ff0000", stroke=None), 0.0, clip=ring)
    # the next drawable has no clip: it is painted whole, over the hole as well
    dot = polyline_to_bezier(np.array([[45.0, 45.0], [55.0, 45.0], [55.0, 55.0], [45.0, 55.0]]), True)
    im = rasterize(frame(clipped, Drawable("b", dot, True, Style(fill="#0000ff", stroke=None), 0.0)), 100,
                   backend=backend)
    assert tuple(im[20, 20]) == (255, 0, 0, 255)
    assert tuple(im[50, 50]) == (0, 0, 255, 255)
    assert tuple(im[42, 42]) == (255, 255, 255, 255)  # in the hole, outside the blue dot


def test_svg_shares_one_clip_path_per_clip_and_groups_runs() -> None:
    a = Drawable("a", SQUARE, True, RED, 0.0, clip=LEFT_HALF)
    b = derived(a, "b", SQUARE + 1.0, LEFT_HALF)
    c = derived(a, "c", SQUARE, ())
    svg = frame(a, b, c).to_svg()
    assert svg.count("<clipPath") == 1
    assert svg.count('clip-path="url(#clip)"') == 1
    # a and b inside the group, c after it
    group = svg[svg.index('<g clip-path'):svg.index("</g>")]
    assert 'id="a"' in group and 'id="b"' in group and 'id="c"' not in group
    assert 'id="c"' in svg[svg.index("</g>"):]


def test_derived_keeps_the_template_and_changes_what_it_is_given() -> None:
    t = Drawable("a", SQUARE, True, RED, 2.5, name="sq", fill_rule="evenodd")
    d = derived(t, "b", SQUARE * 2.0, LEFT_HALF)
    assert (d.stroke_id, d.style, d.depth, d.name, d.fill_rule) == ("b", RED, 2.5, "sq", "evenodd")
    assert np.array_equal(d.points, SQUARE * 2.0) and d.clip is LEFT_HALF
    assert t.stroke_id == "a" and t.clip == ()


@pytest.mark.parametrize("bad", [np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([[0.0, 0.0], [1.0, np.nan], [2.0, 0.0]])])
def test_a_bad_clip_is_refused_with_the_stroke_named(bad: np.ndarray) -> None:
    f = frame(Drawable("broken", SQUARE, True, RED, 0.0, clip=(bad,)))
    with pytest.raises(RenderError, match="'broken'.*clip"):
        f.to_svg()
    with pytest.raises(RenderError, match="'broken'.*clip"):
        rasterize(f, 50, backend="skia")
