"""CSS colours and resolved paints: the one colour parser that the SVG writer and both rasterisers use.

A colour is parsed once into straight (not premultiplied) RGBA floats in [0, 1]; a `Style` is resolved
once into the paints a backend draws, so that every backend agrees on what "not painted" means.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from typing import NamedTuple

from twofold.errors import RenderError
from twofold.model.core import Style

RGBA = tuple[float, float, float, float]

# The CSS Color Module Level 4 named colours (the SVG 1.1 list plus "rebeccapurple").
_NAMED_TEXT = """
aliceblue=f0f8ff antiquewhite=faebd7 aqua=00ffff aquamarine=7fffd4 azure=f0ffff beige=f5f5dc bisque=ffe4c4
black=000000 blanchedalmond=ffebcd blue=0000ff blueviolet=8a2be2 brown=a52a2a burlywood=deb887
cadetblue=5f9ea0 chartreuse=7fff00 chocolate=d2691e coral=ff7f50 cornflowerblue=6495ed cornsilk=fff8dc
crimson=dc143c cyan=00ffff darkblue=00008b darkcyan=008b8b darkgoldenrod=b8860b darkgray=a9a9a9
darkgreen=006400 darkgrey=a9a9a9 darkkhaki=bdb76b darkmagenta=8b008b darkolivegreen=556b2f darkorange=ff8c00
darkorchid=9932cc darkred=8b0000 darksalmon=e9967a darkseagreen=8fbc8f darkslateblue=483d8b
darkslategray=2f4f4f darkslategrey=2f4f4f darkturquoise=00ced1 darkviolet=9400d3 deeppink=ff1493
deepskyblue=00bfff dimgray=696969 dimgrey=696969 dodgerblue=1e90ff firebrick=b22222 floralwhite=fffaf0
forestgreen=228b22 fuchsia=ff00ff gainsboro=dcdcdc ghostwhite=f8f8ff gold=ffd700 goldenrod=daa520
gray=808080 green=008000 greenyellow=adff2f grey=808080 honeydew=f0fff0 hotpink=ff69b4 indianred=cd5c5c
indigo=4b0082 ivory=fffff0 khaki=f0e68c lavender=e6e6fa lavenderblush=fff0f5 lawngreen=7cfc00
lemonchiffon=fffacd lightblue=add8e6 lightcoral=f08080 lightcyan=e0ffff lightgoldenrodyellow=fafad2
lightgray=d3d3d3 lightgreen=90ee90 lightgrey=d3d3d3 lightpink=ffb6c1 lightsalmon=ffa07a lightseagreen=20b2aa
lightskyblue=87cefa lightslategray=778899 lightslategrey=778899 lightsteelblue=b0c4de lightyellow=ffffe0
lime=00ff00 limegreen=32cd32 linen=faf0e6 magenta=ff00ff maroon=800000 mediumaquamarine=66cdaa
mediumblue=0000cd mediumorchid=ba55d3 mediumpurple=9370db mediumseagreen=3cb371 mediumslateblue=7b68ee
mediumspringgreen=00fa9a mediumturquoise=48d1cc mediumvioletred=c71585 midnightblue=191970 mintcream=f5fffa
mistyrose=ffe4e1 moccasin=ffe4b5 navajowhite=ffdead navy=000080 oldlace=fdf5e6 olive=808000 olivedrab=6b8e23
orange=ffa500 orangered=ff4500 orchid=da70d6 palegoldenrod=eee8aa palegreen=98fb98 paleturquoise=afeeee
palevioletred=db7093 papayawhip=ffefd5 peachpuff=ffdab9 peru=cd853f pink=ffc0cb plum=dda0dd
powderblue=b0e0e6 purple=800080 rebeccapurple=663399 red=ff0000 rosybrown=bc8f8f royalblue=4169e1
saddlebrown=8b4513 salmon=fa8072 sandybrown=f4a460 seagreen=2e8b57 seashell=fff5ee sienna=a0522d
silver=c0c0c0 skyblue=87ceeb slateblue=6a5acd slategray=708090 slategrey=708090 snow=fffafa
springgreen=00ff7f steelblue=4682b4 tan=d2b48c teal=008080 thistle=d8bfd8 tomato=ff6347 turquoise=40e0d0
violet=ee82ee wheat=f5deb3 white=ffffff whitesmoke=f5f5f5 yellow=ffff00 yellowgreen=9acd32
"""
NAMED_COLORS: dict[str, str] = dict(item.split("=") for item in _NAMED_TEXT.split())

_HEX = re.compile(r"#([0-9a-fA-F]{3,8})")
_FUNC = re.compile(r"(rgba?)\(\s*([^()]*?)\s*\)", re.IGNORECASE)
_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_ARG = re.compile(rf"({_NUMBER})(%?)")
_EXPECTED = "expected #rgb, #rgba, #rrggbb, #rrggbbaa, rgb(), rgba(), 'transparent' or a CSS colour name"


def _bad(text: str, why: str = "") -> RenderError:
    return RenderError(f"colour {text!r}: {why + '; ' if why else ''}{_EXPECTED}")


def _fraction(text: str, arg: str, full: float, what: str = "") -> float:
    """A number or percentage in a colour function, as a fraction of ``full``, clamped to [0, 1]."""
    m = _ARG.fullmatch(arg)
    if m is None:
        raise _bad(text, f"{what}{arg!r} is not a number or percentage")
    value = float(m.group(1)) / (100.0 if m.group(2) else full)
    # CSS clamps out-of-range values rather than rejecting them
    return min(1.0, max(0.0, value))


def _channel(text: str, arg: str) -> float:
    return _fraction(text, arg, 255.0)


def _alpha(text: str, arg: str) -> float:
    return _fraction(text, arg, 1.0, "alpha ")


def _parse_function(text: str, body: str) -> RGBA:
    alpha_arg: str | None = None
    if "," in body:
        args = [a.strip() for a in body.split(",")]
        if len(args) == 4:
            alpha_arg = args.pop()
    else:
        # CSS Color 4 space syntax: rgb(255 0 0 / 50%)
        head, slash, tail = body.partition("/")
        args = head.split()
        if slash:
            alpha_arg = tail.strip()
    if len(args) != 3:
        raise _bad(text, f"{len(args)} colour channels, expected 3")
    r, g, b = (_channel(text, a) for a in args)
    a = 1.0 if alpha_arg is None else _alpha(text, alpha_arg)
    if not all(math.isfinite(v) for v in (r, g, b, a)):
        raise _bad(text, "non-finite channel")
    return (r, g, b, a)


@lru_cache(maxsize=4096)
def parse_color(text: str) -> RGBA:
    """Parse a CSS colour into straight RGBA floats.

    Parameters
    ----------
    text : str
        ``#rgb``, ``#rgba``, ``#rrggbb``, ``#rrggbbaa``, ``rgb(r, g, b)``, ``rgba(r, g, b, a)`` (channels as
        0–255 numbers or percentages, alpha as 0–1 or a percentage; the CSS 4 form ``rgb(r g b / a)`` too),
        ``transparent`` or one of the 148 CSS colour names, any case, surrounding spaces ignored.

    Returns
    -------
    (r, g, b, a) : tuple of float
        Each in [0, 1]; out-of-range channels are clamped as CSS does.

    Raises
    ------
    RenderError
        For anything else, naming the colour text. ``"none"`` is a paint, not a colour: see `paint_color`.
    """
    if not isinstance(text, str):
        raise RenderError(f"colour {text!r}: expected a string, found {type(text).__name__}")
    s = text.strip()
    m = _HEX.fullmatch(s)
    if m is not None:
        digits = m.group(1)
        if len(digits) in (3, 4):
            digits = "".join(c * 2 for c in digits)
        elif len(digits) not in (6, 8):
            raise _bad(text, f"{len(digits)} hex digits")
        values = [int(digits[i:i + 2], 16) / 255.0 for i in range(0, len(digits), 2)]
        if len(values) == 3:
            values.append(1.0)
        return (values[0], values[1], values[2], values[3])
    m = _FUNC.fullmatch(s)
    if m is not None:
        return _parse_function(text, m.group(2))
    low = s.lower()
    if low == "transparent":
        return (0.0, 0.0, 0.0, 0.0)
    hex6 = NAMED_COLORS.get(low)
    if hex6 is not None:
        return (int(hex6[0:2], 16) / 255.0, int(hex6[2:4], 16) / 255.0, int(hex6[4:6], 16) / 255.0, 1.0)
    raise _bad(text)


def paint_color(text: str | None) -> RGBA | None:
    """The colour of a paint: ``None`` for ``None`` or the SVG keyword ``"none"`` (not painted)."""
    if text is None or (isinstance(text, str) and text.strip().lower() == "none"):
        return None
    return parse_color(text)


def paint_problems(text: object, where: str) -> list[tuple[str, str]]:
    """A document's problem with a paint at JSON pointer ``where`` ([] when it reads, or is absent)."""
    if text is None:
        return []
    try:
        paint_color(text)  # type: ignore[arg-type]
    except RenderError as e:
        return [(where, str(e))]
    return []


def to_hex(rgba: RGBA) -> str:
    """``#rrggbb`` of a parsed colour (alpha dropped: SVG 1.1 carries it in ``*-opacity``)."""
    r, g, b = (round(c * 255.0) for c in rgba[:3])
    return f"#{r:02x}{g:02x}{b:02x}"


class ResolvedStyle(NamedTuple):
    """A `Style` as every backend paints it.

    ``fill`` / ``stroke`` are straight RGBA or ``None`` for no paint; a stroke of width 0 is no stroke
    (SVG's rule; skia would draw a hairline). ``opacity`` applies to the fill and stroke together.
    """

    fill: RGBA | None
    stroke: RGBA | None
    stroke_width: float
    opacity: float


_STYLE_CACHE: dict[Style, ResolvedStyle] = {}


def resolve_style(style: Style, where: str = "") -> ResolvedStyle:
    """Resolve and check ``style``; ``where`` (e.g. ``'stroke "jaw"'``) prefixes error messages.

    Raises
    ------
    RenderError
        A bad colour, a negative or non-finite stroke width, an opacity outside [0, 1].
    """
    hit = _STYLE_CACHE.get(style)
    if hit is not None:
        return hit
    prefix = f"{where}: " if where else ""
    try:
        fill = paint_color(style.fill)
    except RenderError as exc:
        raise RenderError(f"{prefix}fill: {exc}") from None
    try:
        stroke = paint_color(style.stroke)
    except RenderError as exc:
        raise RenderError(f"{prefix}stroke: {exc}") from None
    width = float(style.stroke_width)
    if not math.isfinite(width) or width < 0.0:
        raise RenderError(f"{prefix}stroke_width: expected a finite number >= 0, found {style.stroke_width!r}")
    opacity = float(style.opacity)
    if not (0.0 <= opacity <= 1.0):
        raise RenderError(f"{prefix}opacity: expected a number in [0, 1], found {style.opacity!r}")
    if width == 0.0:
        stroke = None
    resolved = ResolvedStyle(fill, stroke, width, opacity)
    if len(_STYLE_CACHE) > 65536:  # evaluators make few distinct styles; this only bounds a pathological caller
        _STYLE_CACHE.clear()
    _STYLE_CACHE[style] = resolved
    return resolved
