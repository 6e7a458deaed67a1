"""The one CSS colour parser shared by the SVG writer and both rasterisers."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from twofold.errors import RenderError
from twofold.model.core import Style
from twofold.render.color import NAMED_COLORS, paint_color, parse_color, resolve_style, to_hex


@pytest.mark.parametrize(("text", "expected"), [
    ("#f00", (1.0, 0.0, 0.0, 1.0)),
    ("#F008", (1.0, 0.0, 0.0, 0x88 / 255)),
    ("#00ff00", (0.0, 1.0, 0.0, 1.0)),
    ("#0000ff80", (0.0, 0.0, 1.0, 0x80 / 255)),
    ("rgb(255, 0, 0)", (1.0, 0.0, 0.0, 1.0)),
    ("rgba(0, 255, 0, 0.25)", (0.0, 1.0, 0.0, 0.25)),
    ("RGB(100%, 50%, 0%)", (1.0, 0.5, 0.0, 1.0)),
    ("rgb(0 0 255 / 50%)", (0.0, 0.0, 1.0, 0.5)),
    ("rgb(300, -5, 0)", (1.0, 0.0, 0.0, 1.0)),  # clamped, as CSS does
    ("  Navy ", (0.0, 0.0, 128 / 255, 1.0)),
    ("transparent", (0.0, 0.0, 0.0, 0.0)),
])
def test_parse_color(text: str, expected: tuple[float, float, float, float]) -> None:
    assert parse_color(text) == pytest.approx(expected)


@pytest.mark.parametrize("text", ["", "#12", "#12345", "redd", "rgb(1, 2)", "rgb(a, b, c)", "hsl(0, 0%, 0%)",
                                  "none"])
def test_bad_colours_name_the_text(text: str) -> None:
    with pytest.raises(RenderError, match="colour"):
        parse_color(text)


def test_none_is_a_paint_not_a_colour() -> None:
    assert paint_color(None) is None and paint_color("none") is None and paint_color(" None ") is None


def test_all_148_css_names() -> None:
    assert len(NAMED_COLORS) == 148
    assert to_hex(parse_color("rebeccapurple")) == "#663399"


@given(st.integers(0, 0xFFFFFF))
def test_hex_round_trips(value: int) -> None:
    text = f"#{value:06x}"
    assert to_hex(parse_color(text)) == text


def test_resolve_style_rules() -> None:
    r = resolve_style(Style(fill="red", stroke="black", stroke_width=0.0, opacity=0.5))
    assert r.fill == (1.0, 0.0, 0.0, 1.0) and r.stroke is None and r.opacity == 0.5
    with pytest.raises(RenderError, match="where: stroke: colour 'blak'"):
        resolve_style(Style(stroke="blak"), "where")
