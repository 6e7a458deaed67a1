"""SVG 1.1 output of a `Frame`, and the path rules that every backend shares.

The writer is on the hot path of the editor and of batch exports, so each ``<path>`` element is made by
one ``%``-format of a template cached per (point count, closed): no per-number Python formatting.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterable
from functools import lru_cache
from xml.sax.saxutils import escape

import numpy as np

from twofold.errors import RenderError
from twofold.frame import Drawable, Frame
from twofold.io.atomic import write_text_atomic
from twofold.model.core import Style
from twofold.render.color import paint_color, resolve_style, to_hex

__all__ = ["check_points", "frame_to_svg", "path_elements", "pixel_size", "svg_document", "write_svg"]

SVG_HEADER = '<?xml version="1.0" encoding="UTF-8"?>\n'
SVG_NS = "http://www.w3.org/2000/svg"

# (points.shape, closed) -> template of the whole <path> element; a miss also validates the layout.
_TEMPLATES: dict[tuple[object, bool], str] = {}
_STYLE_ATTRS: dict[Style, str] = {}

_ID_UNSAFE = re.compile(r"[^A-Za-z0-9_.\-]")
# Characters XML 1.0 cannot carry at all, even as character references.
_XML_ILLEGAL = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ufffe\uffff]")
_ATTR_ENTITIES = {'"': "&quot;", "\n": "&#10;", "\r": "&#13;", "\t": "&#9;"}


def fmt_number(value: float, decimals: int = 2) -> str:
    """``value`` with at most ``decimals`` decimals and no trailing zeros (for attributes, not path data)."""
    text = f"{value:.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def pixel_size(frame: Frame, size: int | None) -> tuple[int, int]:
    """Output pixels (width, height) of ``frame``: the longer side is ``size``, aspect kept.

    ``size=None`` keeps the canvas size (rounded). The one rule for every backend.

    Raises
    ------
    RenderError
        A canvas that is not finite and positive, or a ``size`` that is not a positive integer.
    """
    w, h = frame.width, frame.height
    if not (math.isfinite(w) and math.isfinite(h) and w > 0 and h > 0):
        raise RenderError(f"frame canvas {w!r} x {h!r}: expected a finite, positive width and height")
    if size is None:
        return max(1, round(w)), max(1, round(h))
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise RenderError(f"size {size!r}: expected a positive integer (pixels of the longer side)")
    scale = size / max(w, h)
    return (size if w >= h else max(1, round(w * scale)), size if h >= w else max(1, round(h * scale)))


def _layout_template(d: Drawable) -> str:
    """Check a drawable's control polygon and make (and cache) the template of its ``<path>``."""
    pts = d.points
    shape = getattr(pts, "shape", None)
    where = f"stroke {d.stroke_id!r}"
    if shape is None or len(shape) != 2 or shape[1] != 2:
        raise RenderError(f"{where}: points: expected an (M, 2) array, found shape {shape}")
    n = shape[0]
    if d.closed:
        if n < 3 or n % 3:
            raise RenderError(f"{where}: closed path: expected 3k points (k >= 1), found {n}")
        pairs = n + 1  # the last segment returns to P0, which is passed again
    else:
        if n < 1 or n % 3 != 1:
            raise RenderError(f"{where}: open path: expected 3k + 1 points, found {n}")
        pairs = n
    body = "M%.2f %.2f"
    if pairs > 1:
        body += " C" + " ".join(["%.2f %.2f"] * (pairs - 1))
    if d.closed:
        body += " Z"
    template = '<path id="%s" data-stroke="%s" d="' + body + '" %s/>\n'
    _TEMPLATES[(shape, d.closed)] = template
    return template


def check_points(d: Drawable) -> list[float]:
    """The control polygon of ``d`` flattened to ``[x0, y0, x1, y1, ...]``, after checking it.

    Raises
    ------
    RenderError
        Not an (M, 2) array, a count that is not 3k (closed) or 3k + 1 (open), or non-finite points.
    """
    pts = d.points
    if (getattr(pts, "shape", None), d.closed) not in _TEMPLATES:
        _layout_template(d)
    flat: list[float] = pts.ravel().tolist()
    # nan and inf survive a sum, so one sum checks every coordinate
    if not math.isfinite(sum(flat)):
        raise RenderError(f"stroke {d.stroke_id!r}: points are not all finite")
    return flat


def check_clip(d: Drawable) -> list[list[list[float]]]:
    """The rings of ``d``'s clip as lists of [x, y], after checking them.

    Raises
    ------
    RenderError
        A ring that is not a finite (K, 2) array of three or more points.
    """
    rings = []
    for ring in d.clip:
        pts = np.asarray(ring, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3 or not np.all(np.isfinite(pts)):
            raise RenderError(f"stroke {d.stroke_id!r}: clip: expected finite (K, 2) rings of 3 or more points")
        rings.append(pts.tolist())
    return rings


@lru_cache(maxsize=65536)
def _ids(stroke_id: str) -> tuple[str, str]:
    """(XML-safe id, escaped ``data-stroke`` value) of a stroke id."""
    if not isinstance(stroke_id, str):
        raise RenderError(f"stroke id {stroke_id!r}: expected a string")
    if _XML_ILLEGAL.search(stroke_id):
        raise RenderError(f"stroke id {stroke_id!r}: contains a control character that XML 1.0 cannot hold")
    safe = _ID_UNSAFE.sub("_", stroke_id)
    if not safe[:1].isascii() or not safe[:1].isalpha():
        safe = "s-" + safe
    return safe, escape(stroke_id, _ATTR_ENTITIES)


def _unique(safe: str, used: set[str]) -> str:
    k = 2
    while f"{safe}-{k}" in used:
        k += 1
    return f"{safe}-{k}"


def _paint_attrs(name: str, rgba: tuple[float, float, float, float] | None) -> str:
    if rgba is None:
        return f'{name}="none"'
    text = f'{name}="{to_hex(rgba)}"'
    if rgba[3] < 1.0:
        text += f' {name}-opacity="{fmt_number(rgba[3], 3)}"'
    return text


def _style_attrs(d: Drawable) -> str:
    hit = _STYLE_ATTRS.get(d.style)
    if hit is None:
        resolved = resolve_style(d.style, f"stroke {d.stroke_id!r}")
        hit = (
            f'{_paint_attrs("fill", resolved.fill)} {_paint_attrs("stroke", resolved.stroke)} '
            f'stroke-width="{fmt_number(resolved.stroke_width)}" opacity="{fmt_number(resolved.opacity, 3)}" '
            'stroke-linejoin="round" stroke-linecap="round"'
        )
        if len(_STYLE_ATTRS) > 65536:
            _STYLE_ATTRS.clear()
        _STYLE_ATTRS[d.style] = hit
    return hit


def path_elements(drawables: Iterable[Drawable], used: set[str], out: list[str], id_prefix: str = "") -> None:
    """Append one ``<path>`` element per drawable to ``out``, in order.

    ``used`` holds the ids already in the document and is updated, so ids stay unique across several
    calls (a contact sheet); ``id_prefix`` (which must start with a letter) namespaces them.

    Raises
    ------
    RenderError
        A control polygon of the wrong shape or count, non-finite points, a bad style or stroke id.
    """
    templates = _TEMPLATES
    # styles are shared objects within a frame; an identity lookup is cheaper than hashing a Style
    local_styles: dict[int, str] = {}
    # a run of drawables under one clip goes in one group that refers to it
    clip_ids: dict[int, str] = {}
    open_clip: object = None
    for d in drawables:
        if d.clip is not open_clip and (d.clip or open_clip is not None):
            if open_clip is not None:
                out.append("</g>\n")
            open_clip = None
            if d.clip:
                cid = clip_ids.get(id(d.clip))
                if cid is None:
                    cid = clip_ids[id(d.clip)] = _clip_path(d, used, id_prefix, out)
                out.append(f'<g clip-path="url(#{cid})">\n')
                open_clip = d.clip
        if d.line_outline is not None:
            out.append(_outlined_line(d, used, id_prefix))
            continue
        if d.subpaths:
            out.append(_compound_path(d, used, id_prefix))
            continue
        flat = check_points(d)
        closed = d.closed
        template = templates[(d.points.shape, closed)]
        safe, data = _ids(d.stroke_id)
        if id_prefix:
            safe = id_prefix + safe
        if safe in used:
            safe = _unique(safe, used)
        used.add(safe)
        style = local_styles.get(id(d.style))
        if style is None:
            style = local_styles[id(d.style)] = _style_attrs(d)
        if closed:
            out.append(template % (safe, data, *flat, flat[0], flat[1], style))
        else:
            out.append(template % (safe, data, *flat, style))
    if open_clip is not None:
        out.append("</g>\n")


def _clip_path(d: Drawable, used: set[str], id_prefix: str, out: list[str]) -> str:
    """Append the ``<clipPath>`` of ``d``'s clip to ``out``; its id."""
    rings = ["M" + " ".join(f"{x:.2f} {y:.2f}" for x, y in ring) + " Z" for ring in check_clip(d)]
    safe = id_prefix + "clip"
    safe = _unique(safe, used) if safe in used else safe
    used.add(safe)
    out.append(f'<clipPath id="{safe}"><path d="{" ".join(rings)}" clip-rule="evenodd"/></clipPath>\n')
    return safe


def _path_data(d: Drawable) -> str:
    """The ``d`` attribute of a drawable's subpaths, plainly built (compound paths are rare)."""
    bodies = []
    for part in d.parts():
        flat = check_points(Drawable(d.stroke_id, part, d.closed, d.style, d.depth))
        coords = " ".join(f"{v:.2f}" for v in (flat + flat[:2] if d.closed else flat))
        head, _, tail = coords.partition(" ")
        first, _, rest = tail.partition(" ")
        bodies.append(f"M{head} {first} C{rest}" + (" Z" if d.closed else ""))
    return " ".join(bodies)


def _outlined_line(d: Drawable, used: set[str], id_prefix: str) -> str:
    """A stroke whose line varies in width: a group of its fill and its line's filled outline."""
    assert d.line_outline is not None
    resolved = resolve_style(d.style, f"stroke {d.stroke_id!r}")
    safe, data = _ids(d.stroke_id)
    safe = id_prefix + safe
    if safe in used:
        safe = _unique(safe, used)
    used.add(safe)
    parts = [f'<g id="{safe}" data-stroke="{data}" opacity="{fmt_number(resolved.opacity, 3)}">']
    if resolved.fill is not None:
        parts.append(f'<path d="{_path_data(d)}" {_paint_attrs("fill", resolved.fill)} stroke="none"/>')
    if resolved.stroke is not None:
        line = Drawable(d.stroke_id, d.line_outline, True, d.style, d.depth, subpaths=d.line_subpaths)
        parts.append(f'<path d="{_path_data(line)}" fill-rule="evenodd" {_paint_attrs("fill", resolved.stroke)} '
                     'stroke="none"/>')
    return "".join(parts) + "</g>\n"


def _compound_path(d: Drawable, used: set[str], id_prefix: str) -> str:
    """The ``<path>`` of a drawable with several subpaths (a Boolean result)."""
    safe, data = _ids(d.stroke_id)
    safe = id_prefix + safe
    if safe in used:
        safe = _unique(safe, used)
    used.add(safe)
    rule = ' fill-rule="evenodd"' if d.fill_rule == "evenodd" else ""
    return f'<path id="{safe}" data-stroke="{data}" d="{_path_data(d)}"{rule} {_style_attrs(d)}/>\n'


def background_element(frame: Frame) -> str:
    """The ``<rect>`` that paints the frame's background, or ``""`` when it has none."""
    try:
        rgba = paint_color(frame.background)
    except RenderError as exc:
        raise RenderError(f"frame background: {exc}") from None
    if rgba is None:
        return ""
    return (f'<rect x="0" y="0" width="{fmt_number(frame.width)}" height="{fmt_number(frame.height)}" '
            f'{_paint_attrs("fill", rgba)}/>\n')


def svg_document(frame: Frame, width: str, height: str, stretch: bool = False) -> str:
    """The SVG text of ``frame`` with the given ``width``/``height`` attributes.

    ``stretch`` sets ``preserveAspectRatio="none"`` so that a raster renderer fills exactly the pixel
    size `pixel_size` rounded to (the same mapping the skia backend uses).
    """
    pixel_size(frame, None)  # checks the canvas
    view_box = f"0 0 {fmt_number(frame.width)} {fmt_number(frame.height)}"
    aspect = ' preserveAspectRatio="none"' if stretch else ""
    parts = [SVG_HEADER,
             f'<svg xmlns="{SVG_NS}" version="1.1" width="{width}" height="{height}" '
             f'viewBox="{view_box}"{aspect}>\n',
             background_element(frame)]
    path_elements(frame.drawables, set(), parts)
    parts.append("</svg>\n")
    return "".join(parts)


def frame_to_svg(frame: Frame, size: int | None = None) -> str:
    """``frame`` as an SVG 1.1 document.

    Parameters
    ----------
    frame : Frame
        Drawables are written in paint order, one ``<path>`` each, with ``id`` (XML-safe, unique) and
        ``data-stroke`` (the exact stroke id).
    size : int, optional
        Pixels of the longer side for the ``width``/``height`` attributes; the ``viewBox`` is always the
        canvas, so coordinates stay in canvas pixels. ``None`` keeps the canvas size.

    Returns
    -------
    str
        The document, starting with the XML declaration.

    Raises
    ------
    RenderError
        A bad size, canvas, colour, style, stroke id or control polygon, naming the stroke.
    """
    if size is None:
        pixel_size(frame, None)
        width, height = fmt_number(frame.width), fmt_number(frame.height)
    else:
        w, h = pixel_size(frame, size)
        width, height = str(w), str(h)
    return svg_document(frame, width, height)


def write_svg(frame: Frame, path: str | os.PathLike[str], size: int | None = None) -> None:
    """Write `frame_to_svg` of ``frame`` to ``path`` atomically (UTF-8)."""
    write_text_atomic(path, frame_to_svg(frame, size=size))
