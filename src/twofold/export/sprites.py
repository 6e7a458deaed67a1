"""Sprite sheets: a model rendered in many views, each trimmed to what it covers, packed into one atlas.

The atlas is a PNG with a transparent background and a JSON description beside it in TexturePacker's
"hash" layout, which Phaser, PixiJS, Godot and Unity importers read: ``frames`` maps each cell's name to
its rectangle in the atlas (``frame``), where that rectangle sat in the untrimmed render
(``spriteSourceSize``), the untrimmed size (``sourceSize``) and the ``pivot``, the model origin's place
in the untrimmed cell as a fraction of it. Each frame also carries its view (``yaw_deg``, ``pitch_deg``)
and ``time``; ``animations`` lists, for each pitch and time, the cells of one turn (PixiJS's
spritesheet animations). Cells are never rotated.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from twofold import __version__
from twofold.errors import RenderError
from twofold.evaluate.pose import evaluator_for
from twofold.export.packing import pack_rectangles
from twofold.io.atomic import check_output_folder, write_bytes_atomic, write_text_atomic
from twofold.model.core import Model
from twofold.render.raster import encode_png, render_rgba
from twofold.render.svg import pixel_size
from twofold.render.video import clear_background

__all__ = ["SPRITE_FORMATS", "SpriteSheet", "SpriteView", "animation_span", "render_views", "sprite_views",
           "trim_box", "write_sprites"]

SpriteFormat = Literal["atlas", "dir"]
SPRITE_FORMATS: tuple[str, ...] = ("atlas", "dir")
#: the JSON written beside the per-view PNGs of ``format="dir"``
DIR_JSON = "sprites.json"


@dataclass(frozen=True)
class SpriteView:
    """One cell of a sprite sheet: its name and the view and time it shows."""

    name: str
    yaw_deg: float
    pitch_deg: float
    time: float


@dataclass(frozen=True)
class SpriteSheet:
    """What `write_sprites` wrote: the image files (one atlas, or one per view) and the JSON."""

    images: tuple[Path, ...]
    json_path: Path
    width: int
    height: int
    cells: int


def _label(value: float) -> str:
    return f"{value:g}".replace("-", "m")


def animation_span(model: Model) -> tuple[float, float]:
    """The first and last time of the model's animation: its timeline's frames (frame i at time i) where
    it has one, and the times at which its drawings or skeleton animation have a key."""
    times = [k.time for s in model.strokes for k in s.keys]
    timeline = getattr(model, "timeline", None)
    if timeline is not None:
        times += [0.0, float(timeline.frames - 1)]
    if model.animation is not None:
        times += [float(key.time) for track in model.animation.tracks for key in track.keys]
    return (min(times), max(times)) if times else (0.0, 0.0)


def animation_times(model: Model, frames: int) -> list[float]:
    """``frames`` times spread evenly over `animation_span`, both ends included (one frame: the start)."""
    if isinstance(frames, bool) or not isinstance(frames, int) or frames < 1:
        raise RenderError(f"frames {frames!r}: expected a whole number ≥ 1")
    t0, t1 = animation_span(model)
    if frames > 1 and t1 <= t0:
        raise RenderError(f"frames {frames}: the model has no animation (all its keys are at time {t0:g}); "
                          f"use 1 frame")
    if frames == 1:
        return [t0]
    return [float(t) for t in np.linspace(t0, t1, frames)]


def sprite_views(prefix: str, yaws: int, pitches: Sequence[float], times: Sequence[float]) -> list[SpriteView]:
    """The cells of a sheet: ``yaws`` yaw angles once round (from the front), at each pitch and time.

    Names are ``{prefix}_yaw{Y}_pitch{P}_t{K}`` (``K`` the time's index, ``m`` for a minus sign), unique
    and usable as file names.
    """
    if isinstance(yaws, bool) or not isinstance(yaws, int) or yaws < 1:
        raise RenderError(f"yaws {yaws!r}: expected a whole number of views ≥ 1")
    if not pitches:
        raise RenderError("pitches: expected at least one pitch")
    for p in pitches:
        if not (math.isfinite(p) and -90.0 <= p <= 90.0):
            raise RenderError(f"pitch {p!r}: expected a number in -90..90 degrees")
    if len(set(pitches)) != len(pitches):
        raise RenderError(f"pitches {list(pitches)}: each pitch once")
    digits = max(2, len(str(len(times) - 1)))
    out = []
    for k, t in enumerate(times):
        for p in pitches:
            for i in range(yaws):
                yaw = i * 360.0 / yaws
                out.append(SpriteView(f"{prefix}_yaw{_label(yaw)}_pitch{_label(p)}_t{k:0{digits}d}", yaw, float(p),
                                      float(t)))
    return out


def render_views(model: Model, views: Iterable[SpriteView], size: int, backend: str | None = None) -> list[NDArray[np.uint8]]:
    """Each view rendered at ``size`` (longer side) on a transparent background: (H, W, 4) uint8 each.

    Views are posed independently (no depth hysteresis between them), so any subset renders the same.
    """
    ev = evaluator_for(model)
    out = []
    for v in views:
        frame = clear_background(ev.pose(v.yaw_deg, v.pitch_deg, 0.0, v.time))
        w, h = pixel_size(frame, size)
        out.append(render_rgba(frame, w, h, backend=backend))
    return out


def trim_box(rgba: NDArray[np.uint8]) -> tuple[int, int, int, int] | None:
    """(x, y, w, h) of the smallest box holding every pixel with alpha > 0, or None for an empty image."""
    alpha = rgba[..., 3] > 0
    rows, cols = np.flatnonzero(alpha.any(axis=1)), np.flatnonzero(alpha.any(axis=0))
    if not len(rows):
        return None
    return int(cols[0]), int(rows[0]), int(cols[-1] - cols[0] + 1), int(rows[-1] - rows[0] + 1)


def _frame_entry(view: SpriteView, atlas_xy: tuple[int, int], box: tuple[int, int, int, int],
                 source: tuple[int, int], pivot_px: tuple[float, float]) -> dict[str, Any]:
    x, y, w, h = box
    sw, sh = source
    return {
        "frame": {"x": atlas_xy[0], "y": atlas_xy[1], "w": w, "h": h},
        "rotated": False,
        "trimmed": (x, y, w, h) != (0, 0, sw, sh),
        "spriteSourceSize": {"x": x, "y": y, "w": w, "h": h},
        "sourceSize": {"w": sw, "h": sh},
        "pivot": {"x": pivot_px[0] / sw, "y": pivot_px[1] / sh},
        "yaw_deg": view.yaw_deg, "pitch_deg": view.pitch_deg, "time": view.time,
    }


def _animations(views: Sequence[SpriteView], prefix: str) -> dict[str, list[str]]:
    turns: dict[str, list[str]] = {}
    times = sorted({v.time for v in views})
    digits = max(2, len(str(len(times) - 1)))
    for v in views:
        key = f"{prefix}_turn_pitch{_label(v.pitch_deg)}_t{times.index(v.time):0{digits}d}"
        turns.setdefault(key, []).append(v.name)
    return turns


def write_sprites(model: Model, path: str | os.PathLike[str], *, yaws: int = 8, pitches: Sequence[float] = (0.0,),
                  frames: int = 1, size: int = 256, fmt: str = "atlas", padding: int = 2, name: str | None = None,
                  backend: str | None = None,
                  render: Callable[[list[SpriteView]], list[NDArray[np.uint8]]] | None = None) -> SpriteSheet:
    """Render ``model`` in ``yaws`` x ``pitches`` x ``frames`` views and write them as a sprite sheet.

    Parameters
    ----------
    path : str or PathLike
        ``fmt="atlas"``: the atlas PNG; its JSON goes beside it with the suffix ``.json``.
        ``fmt="dir"``: a folder (created if its parent exists) for one trimmed PNG per view, named after
        the view, and ``sprites.json``, whose frames give each file (``image``) and its trim.
    yaws, pitches, frames :
        Views once round from the front, the pitches (degrees), and times spread over the model's
        animation (`animation_times`).
    size : int
        Pixels of the longer side of each untrimmed view.
    padding : int
        Transparent pixels between cells and round the atlas.
    name : str, optional
        Prefix of the cell names (default: the model's name, else the output's stem).
    render : callable, optional
        Renders a list of views (as `render_views` does); lets a caller spread the work over processes.

    Raises
    ------
    RenderError
        A bad count, pitch, size, padding or format; a model with no strokes, or no view that shows anything.
    """
    if fmt not in SPRITE_FORMATS:
        raise RenderError(f"sprite format {fmt!r}: expected one of {', '.join(SPRITE_FORMATS)}")
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise RenderError(f"size {size!r}: expected a positive integer (pixels of the longer side)")
    if isinstance(padding, bool) or not isinstance(padding, int) or padding < 0:
        raise RenderError(f"padding {padding!r}: expected a whole number of pixels ≥ 0")
    target = Path(path)
    if fmt == "atlas":
        if target.suffix.lower() != ".png":
            raise RenderError(f"{target}: a sprite atlas is a .png file (or use the dir format for a folder)")
        check_output_folder(target)
    elif target.exists() and not target.is_dir():
        raise RenderError(f"{target}: not a folder")
    else:
        check_output_folder(target)
    if not model.strokes:
        raise RenderError("the model has no strokes: there is nothing to put in a sprite sheet")
    prefix = name or model.metadata.name or target.stem
    prefix = "".join(c if c.isalnum() or c in "-_" else "_" for c in prefix) or "sprite"
    views = sprite_views(prefix, yaws, list(pitches), animation_times(model, frames))
    images = (render or (lambda vs: render_views(model, vs, size, backend)))(views)
    if len(images) != len(views):
        raise RenderError(f"render gave {len(images)} images for {len(views)} views")
    boxes = [trim_box(im) for im in images]
    if all(b is None for b in boxes):
        raise RenderError("no view of the model shows anything (every stroke is invisible or empty)")
    sources = [(im.shape[1], im.shape[0]) for im in images]
    # the model origin projects to the canvas centre in every view (roll turns about it too)
    pivots = [(w / 2.0, h / 2.0) for w, h in sources]
    # an empty view keeps a one-pixel transparent cell at the origin, so that every name is there
    cells = [b if b is not None else (int(p[0]), int(p[1]), 1, 1) for b, p in zip(boxes, pivots, strict=True)]
    meta: dict[str, Any] = {
        "app": "twofold", "version": __version__, "format": "RGBA8888", "scale": "1",
        "model": prefix, "yaws": yaws, "pitches": [float(p) for p in pitches],
        "times": sorted({v.time for v in views}), "cell_size": size,
    }
    frames_json: dict[str, Any] = {}
    if fmt == "dir":
        target.mkdir(exist_ok=True)
        files = []
        for v, im, (x, y, w, h), src, piv in zip(views, images, cells, sources, pivots, strict=True):
            file = target / f"{v.name}.png"
            write_bytes_atomic(file, encode_png(np.ascontiguousarray(im[y:y + h, x:x + w])))
            files.append(file)
            entry = _frame_entry(v, (0, 0), (x, y, w, h), src, piv)
            frames_json[v.name] = {**entry, "image": file.name}
        doc = {"frames": frames_json, "animations": _animations(views, prefix), "meta": meta}
        json_path = target / DIR_JSON
        write_text_atomic(json_path, json.dumps(doc, indent=1) + "\n")
        return SpriteSheet(tuple(files), json_path, 0, 0, len(views))
    packing = pack_rectangles([(w, h) for _, _, w, h in cells], padding)
    atlas = np.zeros((packing.height, packing.width, 4), dtype=np.uint8)
    for v, im, (x, y, w, h), (ax, ay), src, piv in zip(views, images, cells, packing.positions, sources, pivots,
                                                       strict=True):
        atlas[ay:ay + h, ax:ax + w] = im[y:y + h, x:x + w]
        frames_json[v.name] = _frame_entry(v, (ax, ay), (x, y, w, h), src, piv)
    meta.update(image=target.name, size={"w": packing.width, "h": packing.height}, padding=padding)
    doc = {"frames": frames_json, "animations": _animations(views, prefix), "meta": meta}
    json_path = target.with_suffix(".json")
    write_bytes_atomic(target, encode_png(atlas))
    write_text_atomic(json_path, json.dumps(doc, indent=1) + "\n")
    return SpriteSheet((target,), json_path, packing.width, packing.height, len(views))
