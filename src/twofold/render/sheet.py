"""Contact sheets: several frames side by side in a grid, each with a small label under it.

The SVG sheet nests each frame's drawables in a ``<g transform>`` (paths made by the same builder as
`frame_to_svg`); the PNG sheet rasterises each frame into its cell and draws the labels with Pillow's
built-in font.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Union
from xml.sax.saxutils import escape

import numpy as np
from numpy.typing import NDArray

from twofold.errors import RenderError
from twofold.frame import Frame
from twofold.io.atomic import check_output_folder, write_bytes_atomic, write_text_atomic
from twofold.render.color import paint_color, to_hex
from twofold.render.raster import encode_png, render_rgba
from twofold.render.svg import SVG_HEADER, SVG_NS, background_element, fmt_number, path_elements, pixel_size

__all__ = ["contact_sheet_png", "contact_sheet_svg", "view_label", "write_contact_sheet"]

Labels = Union[Sequence[str], Literal["view"], None]
LABEL_COLOR = "#333333"
OUTLINE_COLOR = "#cccccc"  # a hairline around each frame, so white frames on a white sheet still read as cells


def view_label(frame: Frame) -> str:
    """The default label of a frame: ``"yaw 30° pitch 0°"``, with roll and time when they are not 0."""
    text = f"yaw {fmt_number(frame.yaw_deg, 1)}° pitch {fmt_number(frame.pitch_deg, 1)}°"
    if frame.roll_deg:
        text += f" roll {fmt_number(frame.roll_deg, 1)}°"
    if frame.time:
        text += f" t {fmt_number(frame.time, 3)}"
    return text


@dataclass(frozen=True)
class _Cell:
    x: float  # the frame's top-left corner on the sheet
    y: float
    width: int  # the frame's pixels inside the square cell
    height: int
    label_x: float
    label_y: float  # baseline centre of the label


@dataclass(frozen=True)
class _Layout:
    width: int
    height: int
    cells: tuple[_Cell, ...]
    labels: tuple[str, ...] | None
    font_px: int


def _layout(frames: Sequence[Frame], columns: int, cell_size: int, labels: Labels) -> _Layout:
    if isinstance(frames, Frame) or not isinstance(frames, Sequence):
        raise RenderError(f"contact sheet: frames: expected a sequence of Frames, found {type(frames).__name__}")
    if not frames:
        raise RenderError("contact sheet: no frames")
    for i, frame in enumerate(frames):
        if not isinstance(frame, Frame):
            raise RenderError(f"contact sheet: frames[{i}]: expected a Frame, found {type(frame).__name__}")
    if isinstance(columns, bool) or not isinstance(columns, int) or columns < 1:
        raise RenderError(f"contact sheet: columns {columns!r}: expected a positive integer")
    if isinstance(cell_size, bool) or not isinstance(cell_size, int) or cell_size < 16:
        raise RenderError(f"contact sheet: cell_size {cell_size!r}: expected an integer >= 16 (pixels)")
    texts: tuple[str, ...] | None
    if labels is None:
        texts = None
    elif isinstance(labels, str):
        if labels != "view":
            raise RenderError(f"contact sheet: labels {labels!r}: expected 'view', None or one string per frame")
        texts = tuple(view_label(f) for f in frames)
    else:
        texts = tuple(labels)
        if len(texts) != len(frames):
            raise RenderError(f"contact sheet: {len(texts)} labels for {len(frames)} frames")
        for i, t in enumerate(texts):
            if not isinstance(t, str):
                raise RenderError(f"contact sheet: labels[{i}]: expected a string, found {type(t).__name__}")
    font_px = max(10, round(cell_size * 0.05))
    pad = max(4, cell_size // 32)
    band = round(font_px * 1.8) if texts is not None else 0
    columns = min(columns, len(frames))
    rows = math.ceil(len(frames) / columns)
    cells = []
    for i, frame in enumerate(frames):
        row, col = divmod(i, columns)
        cx, cy = pad + col * (cell_size + pad), pad + row * (cell_size + band + pad)
        w, h = pixel_size(frame, cell_size)
        cells.append(_Cell(cx + (cell_size - w) // 2, cy + (cell_size - h) // 2, w, h,
                           cx + cell_size / 2, cy + cell_size + band / 2 + font_px * 0.35))
    width = pad + columns * (cell_size + pad)
    height = pad + rows * (cell_size + band + pad)
    return _Layout(width, height, tuple(cells), texts, font_px)


def _sheet_background(background: str) -> tuple[float, float, float, float]:
    try:
        rgba = paint_color(background)
    except RenderError as exc:
        raise RenderError(f"contact sheet: background: {exc}") from None
    if rgba is None:
        raise RenderError("contact sheet: background: expected a colour, not 'none'")
    return rgba


def contact_sheet_svg(frames: Sequence[Frame], columns: int = 4, cell_size: int = 256,
                      labels: Labels = "view", background: str = "#ffffff") -> str:
    """Several frames in a grid as one SVG 1.1 document.

    Parameters
    ----------
    frames : sequence of Frame
        In reading order (left to right, then down).
    columns : int
        Cells per row (fewer when there are fewer frames).
    cell_size : int
        Side of each square cell in pixels; a frame's longer side fills it, centred.
    labels : sequence of str, "view" or None
        One label per frame under its cell; ``"view"`` labels each with `view_label`; ``None``: none.
    background : str
        CSS colour of the sheet around the cells.

    Returns
    -------
    str
        Each frame is a ``<g id="cell-N" transform="translate(x y) scale(s)">`` clipped to its canvas,
        holding its background and its paths; path ids are prefixed ``cN-`` to stay unique.
    """
    layout = _layout(frames, columns, cell_size, labels)
    sheet_rgba = _sheet_background(background)
    parts = [SVG_HEADER,
             f'<svg xmlns="{SVG_NS}" version="1.1" width="{layout.width}" height="{layout.height}" '
             f'viewBox="0 0 {layout.width} {layout.height}">\n',
             f'<rect x="0" y="0" width="{layout.width}" height="{layout.height}" fill="{to_hex(sheet_rgba)}"/>\n']
    used: set[str] = set()
    clips: dict[tuple[float, float], str] = {}
    for frame in frames:
        key = (frame.width, frame.height)
        if key not in clips:
            clips[key] = f"sheet-clip-{len(clips)}"
    parts.append("<defs>\n")
    for (w, h), clip_id in clips.items():
        used.add(clip_id)
        parts.append(f'<clipPath id="{clip_id}"><rect x="0" y="0" width="{fmt_number(w)}" '
                     f'height="{fmt_number(h)}"/></clipPath>\n')
    parts.append("</defs>\n")
    for i, (frame, cell) in enumerate(zip(frames, layout.cells)):
        sx, sy = cell.width / frame.width, cell.height / frame.height
        cell_id = f"cell-{i}"
        used.add(cell_id)
        parts.append(f'<g id="{cell_id}" transform="translate({fmt_number(cell.x)} {fmt_number(cell.y)}) '
                     f'scale({fmt_number(sx, 6)} {fmt_number(sy, 6)})" '
                     f'clip-path="url(#{clips[(frame.width, frame.height)]})">\n')
        parts.append(background_element(frame))
        path_elements(frame.drawables, used, parts, id_prefix=f"c{i}-")
        parts.append("</g>\n")
        parts.append(f'<rect x="{fmt_number(cell.x - 0.5)}" y="{fmt_number(cell.y - 0.5)}" '
                     f'width="{cell.width + 1}" height="{cell.height + 1}" fill="none" '
                     f'stroke="{OUTLINE_COLOR}" stroke-width="1"/>\n')
    if layout.labels is not None:
        for text, cell in zip(layout.labels, layout.cells):
            parts.append(f'<text x="{fmt_number(cell.label_x)}" y="{fmt_number(cell.label_y)}" '
                         f'font-family="sans-serif" font-size="{layout.font_px}" text-anchor="middle" '
                         f'fill="{LABEL_COLOR}">{escape(text)}</text>\n')
    parts.append("</svg>\n")
    return "".join(parts)


def contact_sheet_png(frames: Sequence[Frame], columns: int = 4, cell_size: int = 256,
                      labels: Labels = "view", background: str = "#ffffff",
                      backend: str | None = None) -> NDArray[np.uint8]:
    """The contact sheet of `contact_sheet_svg` as pixels: (H, W, 3) uint8 RGB, same layout."""
    from PIL import Image, ImageDraw, ImageFont

    layout = _layout(frames, columns, cell_size, labels)
    sheet_rgba = _sheet_background(background)
    if sheet_rgba[3] < 1.0:
        raise RenderError(f"contact sheet: background {background!r}: a PNG sheet needs an opaque colour")
    sheet = np.empty((layout.height, layout.width, 3), dtype=np.float32)
    sheet[:] = np.array(sheet_rgba[:3], dtype=np.float32) * 255.0
    for frame, cell in zip(frames, layout.cells):
        rgba = render_rgba(frame, cell.width, cell.height, backend=backend).astype(np.float32)
        x, y = int(cell.x), int(cell.y)
        dst = sheet[y:y + cell.height, x:x + cell.width]
        alpha = rgba[:, :, 3:4] / 255.0
        dst[:] = rgba[:, :, :3] * alpha + dst * (1.0 - alpha)  # straight alpha over the sheet
    image = Image.fromarray(np.clip(np.rint(sheet), 0, 255).astype(np.uint8), "RGB")
    draw = ImageDraw.Draw(image)
    for cell in layout.cells:
        x, y = int(cell.x), int(cell.y)
        draw.rectangle((x - 1, y - 1, x + cell.width, y + cell.height), outline=OUTLINE_COLOR, width=1)
    if layout.labels is not None:
        font = ImageFont.load_default(size=layout.font_px)
        for text, cell in zip(layout.labels, layout.cells):
            # "ms": centred on the baseline, as the SVG's text-anchor="middle" at y=baseline
            draw.text((cell.label_x, cell.label_y), text, fill=LABEL_COLOR, font=font, anchor="ms")
    return np.asarray(image)


def write_contact_sheet(frames: Sequence[Frame], path: str | os.PathLike[str], columns: int = 4,
                        cell_size: int = 256, labels: Labels = "view", background: str = "#ffffff",
                        backend: str | None = None) -> None:
    """Write a contact sheet to ``path``, atomically: ``.svg`` (`contact_sheet_svg`) or ``.png``.

    Raises
    ------
    RenderError
        Another extension, a missing output folder (both checked before rendering), or what the
        sheet functions reject.
    """
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in (".svg", ".png"):
        raise RenderError(f"{target}: unknown contact sheet kind {suffix or '(no extension)'!r}; "
                          "supported: .svg, .png")
    check_output_folder(target)
    if suffix == ".svg":
        write_text_atomic(target, contact_sheet_svg(frames, columns, cell_size, labels, background))
    else:
        pixels = contact_sheet_png(frames, columns, cell_size, labels, background, backend)
        write_bytes_atomic(target, encode_png(pixels))
