"""Rectangle packing for texture atlases: a skyline packer, bottom-left rule, over a few bin widths.

Rectangles are placed tallest first on a "skyline" (the top edge of what is packed so far): each goes
where its top edge ends lowest, then leftmost. A few bin widths around the square root of the total
area are tried and the packing of the smallest area is kept, the squarer one on ties.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from twofold.errors import RenderError

__all__ = ["Packing", "pack_rectangles"]


@dataclass(frozen=True)
class Packing:
    """Where each rectangle went: ``positions[i]`` is the top-left (x, y) of rectangle i; the atlas is
    ``width`` x ``height`` pixels, with ``padding`` pixels round every rectangle and the border."""

    positions: tuple[tuple[int, int], ...]
    width: int
    height: int
    padding: int


def _skyline(sizes: Sequence[tuple[int, int]], order: Sequence[int], bin_width: int) -> list[tuple[int, int]] | None:
    """Skyline bottom-left placement of ``sizes`` (in ``order``) in a bin ``bin_width`` wide, unbounded height."""
    sky: list[list[int]] = [[0, 0, bin_width]]  # segments [x, y, width], left to right, covering the bin
    out: list[tuple[int, int]] = [(0, 0)] * len(sizes)
    for i in order:
        w, h = sizes[i]
        best: tuple[int, int, int] | None = None  # (top, x, segment index)
        for s, (x, _, _) in enumerate(sky):
            if x + w > bin_width:
                break
            # the rectangle rests on the highest segment under its span
            y, span, j = 0, 0, s
            while span < w:
                y = max(y, sky[j][1])
                span = sky[j][0] + sky[j][2] - x
                j += 1
            if best is None or (y + h, x) < (best[0], best[1]):
                best = (y + h, x, s)
        if best is None:
            return None
        top, x, _ = best
        out[i] = (x, top - h)
        # raise the skyline under the rectangle: cut the segments it covers, insert its top
        right = x + w
        new: list[list[int]] = []
        inserted = False
        for sx, sy, sw in sky:
            sr = sx + sw
            if sr <= x or sx >= right:
                new.append([sx, sy, sw])
                continue
            if sx < x:
                new.append([sx, sy, x - sx])
            if not inserted:
                new.append([x, top, w])
                inserted = True
            if sr > right:
                new.append([right, sy, sr - right])
        merged: list[list[int]] = []
        for seg in new:
            if merged and merged[-1][1] == seg[1]:
                merged[-1][2] += seg[2]
            else:
                merged.append(seg)
        sky = merged
    return out


def pack_rectangles(sizes: Sequence[tuple[int, int]], padding: int = 0) -> Packing:
    """Pack rectangles of ``sizes`` (width, height), unrotated and without overlap, into a small atlas.

    Parameters
    ----------
    sizes : sequence of (int, int)
        Positive whole pixel sizes.
    padding : int
        Transparent pixels kept between rectangles and round the atlas border (≥ 0).

    Raises
    ------
    RenderError
        No rectangles, a size that is not positive, a negative padding.
    """
    if not sizes:
        raise RenderError("packing: no rectangles to pack")
    if isinstance(padding, bool) or not isinstance(padding, int) or padding < 0:
        raise RenderError(f"padding {padding!r}: expected a whole number of pixels ≥ 0")
    for i, (w, h) in enumerate(sizes):
        if w < 1 or h < 1:
            raise RenderError(f"packing: rectangle {i} is {w} x {h}; sides must be at least 1 pixel")
    padded = [(w + padding, h + padding) for w, h in sizes]
    order = sorted(range(len(padded)), key=lambda i: (-padded[i][1], -padded[i][0], i))
    area = sum(w * h for w, h in padded)
    widest = max(w for w, _ in padded)
    side = math.sqrt(area)
    widths = sorted({max(widest, math.ceil(side * f)) for f in (1.0, 1.05, 1.1, 1.15, 1.2, 1.3, 1.4, 1.5)})
    best: tuple[int, float, list[tuple[int, int]], int, int] | None = None
    for bin_width in widths:
        placed = _skyline(padded, order, bin_width)
        if placed is None:
            continue
        w = max(x + padded[i][0] for i, (x, _) in enumerate(placed)) + padding
        h = max(y + padded[i][1] for i, (_, y) in enumerate(placed)) + padding
        key = (w * h, abs(math.log(w / h)))
        if best is None or key < (best[0], best[1]):
            best = (key[0], key[1], placed, w, h)
    assert best is not None  # the widest width always fits
    _, _, placed, w, h = best
    return Packing(tuple((x + padding, y + padding) for x, y in placed), w, h, padding)
