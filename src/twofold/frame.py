"""`Frame`: one evaluated view of a model, independent of any output format.

A frame lists its drawables in paint order (back to front). Each drawable is a cubic Bézier path in
canvas pixels (origin at the canvas's top-left corner, y down) with the stroke's style, its depth and
its stroke id. Every renderer reads frames only.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from twofold.model.core import Style


@dataclass(frozen=True, eq=False)
class Drawable:
    """One painted path.

    points : (M, 2) float
        Cubic Bézier control polygon in canvas pixels: P0, then (C1, C2, P) per segment. A closed path
        has 3k points and its last segment returns to P0; an open one has 3k + 1.
    depth : float
        The anchor's depth in the view (larger is nearer). A stroke with anchor mode ``none`` is not
        placed by its anchor, but is still ordered by it: its depth is that of the anchor its key views
        give.
    """

    stroke_id: str
    points: NDArray[np.float64]
    closed: bool
    style: Style
    depth: float
    name: str | None = None
    #: where further subpaths start in ``points`` (a Boolean stroke's result may have several rings)
    subpaths: tuple[int, ...] = ()
    #: "nonzero", or "evenodd" for results of Boolean expressions, whose holes are rings
    fill_rule: str = "nonzero"
    #: a line of varying width: its filled outline (Bézier layout, closed rings, even–odd), painted in the
    #: stroke colour instead of stroking the path; ``line_subpaths`` are where further rings start
    line_outline: NDArray[np.float64] | None = None
    line_subpaths: tuple[int, ...] = ()
    #: a clipping region in canvas pixels: closed polylines ((K, 2) each, the last point not repeated),
    #: filled even–odd; only what lies inside is painted. Empty: no clip. Drawables that share a clip
    #: share the tuple itself (renderers then set it once for the run of them).
    clip: tuple[NDArray[np.float64], ...] = ()

    def parts(self) -> list[NDArray[np.float64]]:
        """The control polygons of each subpath, each in the layout above."""
        if not self.subpaths:
            return [self.points]
        cuts = [0, *self.subpaths, len(self.points)]
        return [self.points[a:b] for a, b in zip(cuts[:-1], cuts[1:], strict=True)]


#: the fields of `Drawable` that have defaults, with them (for `drawable`)
_DEFAULTS = {f.name: f.default for f in dataclasses.fields(Drawable) if f.default is not dataclasses.MISSING}


def drawable(stroke_id: str, points: NDArray[np.float64], closed: bool, style: Style, depth: float,
             name: str | None = None, subpaths: tuple[int, ...] = (), fill_rule: str = "nonzero") -> Drawable:
    """``Drawable(stroke_id, points, closed, style, depth, name, subpaths, fill_rule)``, the rest defaults,
    made without the frozen dataclass's field-by-field constructor: for code that makes thousands of
    drawables a frame from values it has checked (the sheets)."""
    out = object.__new__(Drawable)
    fields = out.__dict__
    fields.update(_DEFAULTS)
    fields.update(stroke_id=stroke_id, points=points, closed=closed, style=style, depth=depth, name=name,
                  subpaths=subpaths, fill_rule=fill_rule)
    return out


def derived(template: Drawable, stroke_id: str, points: NDArray[np.float64],
            clip: tuple[NDArray[np.float64], ...] = ()) -> Drawable:
    """``template`` with another id, control polygon and clip, every other field kept.

    What `dataclasses.replace` does, without re-running the checks of the constructor: for frames that
    build thousands of drawables from templates that are already valid.
    """
    fields = template.__dict__.copy()
    fields["stroke_id"] = stroke_id
    fields["points"] = points
    fields["clip"] = clip
    out = object.__new__(Drawable)
    object.__setattr__(out, "__dict__", fields)
    return out


def with_points(template: Drawable, points: NDArray[np.float64]) -> Drawable:
    """``template`` with another control polygon, every other field kept (no checks: see `derived`)."""
    fields = template.__dict__.copy()
    fields["points"] = points
    out = object.__new__(Drawable)
    object.__setattr__(out, "__dict__", fields)
    return out


class Frame:
    """The ordered drawables of one view, with the canvas they sit on.

    Frames made by the evaluator keep their geometry as one array and build `Drawable` objects only
    when ``drawables`` is first read, so that posing stays cheap.
    """

    __slots__ = ("width", "height", "background", "yaw_deg", "pitch_deg", "roll_deg", "time", "warnings",
                 "_drawables", "_lazy", "_order")

    def __init__(self, width: float, height: float, background: str | None,
                 drawables: tuple[Drawable, ...] | None = None, yaw_deg: float = 0.0, pitch_deg: float = 0.0,
                 roll_deg: float = 0.0, time: float = 0.0, warnings: tuple[str, ...] = (),
                 _lazy: Callable[[], tuple[Drawable, ...]] | None = None,
                 _order: tuple[str, ...] | None = None) -> None:
        if drawables is None and _lazy is None:
            drawables = ()
        self.width = width
        self.height = height
        self.background = background
        self.yaw_deg = yaw_deg
        self.pitch_deg = pitch_deg
        self.roll_deg = roll_deg
        self.time = time
        self.warnings = tuple(warnings)
        self._drawables = None if drawables is None else tuple(drawables)
        self._lazy = _lazy
        self._order = _order

    @property
    def drawables(self) -> tuple[Drawable, ...]:
        """The drawables in paint order, back to front."""
        if self._drawables is None:
            assert self._lazy is not None
            self._drawables = self._lazy()
            self._lazy = None
        return self._drawables

    def __repr__(self) -> str:
        return (f"Frame(yaw={self.yaw_deg:g}, pitch={self.pitch_deg:g}, roll={self.roll_deg:g}, "
                f"time={self.time:g}, {len(self.drawables)} drawables)")

    @property
    def order(self) -> list[str]:
        """Ids of the strokes shown, back to front (known without building the drawables)."""
        if self._order is not None:
            return list(self._order)
        return [d.stroke_id for d in self.drawables]

    def drawable(self, stroke_id: str) -> Drawable:
        for d in self.drawables:
            if d.stroke_id == stroke_id:
                return d
        raise KeyError(stroke_id)

    def to_svg(self, size: int | None = None) -> str:
        """This frame as an SVG 1.1 document; ``size`` sets the longer side in pixels."""
        from twofold.render.svg import frame_to_svg

        return frame_to_svg(self, size=size)

    def to_png(self, path: str | os.PathLike[str], size: int = 512) -> None:
        """Write this frame as a PNG whose longer side is ``size`` pixels (atomically)."""
        from twofold.render.raster import write_png

        write_png(self, path, size=size)

    def to_rgba(self, size: int = 512) -> NDArray[np.uint8]:
        """This frame rasterised: (H, W, 4) uint8, longer side ``size``."""
        from twofold.render.raster import rasterize

        return rasterize(self, size=size)

    def _repr_svg_(self) -> str:
        return self.to_svg(size=min(512, int(max(self.width, self.height))))
