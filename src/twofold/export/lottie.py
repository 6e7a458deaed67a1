"""Lottie (Bodymovin JSON) export of a sequence of frames: a turntable or an animation.

Each stroke becomes shape layers whose path is keyframed at every frame. Two rules of the format
shape the file:

- Lottie has no per-frame paint order: layers stack in one fixed order for the whole animation. A
  stroke is therefore split into *segments*, each a layer alive (``ip``..``op``) over frames where the
  stroke keeps its place among the others. From one frame to the next the strokes that keep their
  relative order are the longest increasing run of their previous places; only the others start new
  layers, inserted in the fixed stack just above the stroke painted below them. This keeps every
  frame's order exactly while making few layers.
- A path interpolates only between keyframes of the same vertex count (players copy vertices one by
  one). Within a segment each subpath is padded to its largest count with repeats of its last vertex
  (zero-length segments draw nothing), and where the real count changes the keyframe is a hold
  (``"h": 1``): the shape jumps, exactly, at the next frame. A change in the number of subpaths or in
  what is painted starts a new segment.

Fills, strokes (round caps and joins, as every twofold backend draws them), their colours, alphas and
widths and the stroke's opacity (on the layer, so fill and stroke fade as one, like SVG's
``opacity``) are static where constant and keyframed where they change. A line of varying width is its
filled outline, as the `Frame` holds it. A clipping region becomes the layer's masks (added, and
subtracted for holes). The background is a solid layer at the bottom.
"""

from __future__ import annotations

import bisect
import json
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from twofold.errors import RenderError
from twofold.export.sources import FrameSequence
from twofold.frame import Drawable, Frame
from twofold.io.atomic import write_text_atomic
from twofold.render.color import paint_color, resolve_style
from twofold.render.svg import check_clip, check_points, pixel_size

__all__ = ["LOTTIE_VERSION", "lottie_document", "write_lottie"]

#: the Bodymovin format version written (lottie-web 5.x reads it)
LOTTIE_VERSION = "5.7.4"
_DECIMALS = 1
_LINEAR_OUT = {"x": [0.0], "y": [0.0]}
_LINEAR_IN = {"x": [1.0], "y": [1.0]}

# one subpath as Lottie holds it: vertices, in-tangents, out-tangents (relative to the vertex), closed
_Path = tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], bool]


def bezier_to_lottie(points: NDArray[np.float64], closed: bool) -> _Path:
    """A control polygon in the `Drawable` layout as Lottie vertices and relative tangents.

    points : (M, 2) float
        P0, then (C1, C2, P) per segment; 3k points closed (the last segment returns to P0), 3k + 1 open.
    """
    v = points[0::3]
    c1, c2 = points[1::3], points[2::3]
    if closed:
        return v, np.roll(c2, 1, axis=0) - v, c1 - v, True
    zero = np.zeros((1, 2))
    return v, np.vstack([zero, c2 - v[1:]]), np.vstack([c1 - v[:-1], zero]), False


def _pad(path: _Path, count: int) -> _Path:
    """``path`` with ``count`` vertices: repeats of its last vertex, which draw nothing, fill it up."""
    v, i, o, closed = path
    extra = count - len(v)
    if extra <= 0:
        return path
    zeros = np.zeros((extra, 2))
    # the last vertex's out-tangent leads to what follows it: it moves to the last repeat
    return (np.vstack([v, np.repeat(v[-1:], extra, axis=0)]), np.vstack([i, zeros]),
            np.vstack([o[:-1], zeros, o[-1:]]), closed)


def _shape_value(path: _Path) -> dict[str, Any]:
    v, i, o, closed = path
    r = _DECIMALS
    return {"c": closed, "v": np.round(v, r).tolist(), "i": np.round(i, r).tolist(), "o": np.round(o, r).tolist()}


def _static(value: Any) -> dict[str, Any]:
    return {"a": 0, "k": value}


def _animated(values: Sequence[Any], start: int, holds: Sequence[bool] | None = None) -> dict[str, Any]:
    """A property: static when every frame's value is the same, else one keyframe per frame from ``start``.

    ``holds[j]``: keyframe j keeps its value until keyframe j + 1 instead of interpolating to it.
    """
    if all(v == values[0] for v in values[1:]):
        return _static(values[0])
    keys: list[dict[str, Any]] = []
    for j, value in enumerate(values):
        # a keyframe's value is always an array, a scalar property's too
        key: dict[str, Any] = {"t": start + j, "s": value if isinstance(value, list) else [value]}
        if j < len(values) - 1:
            if holds is not None and holds[j]:
                key["h"] = 1
            else:
                key["o"], key["i"] = _LINEAR_OUT, _LINEAR_IN
        keys.append(key)
    return {"a": 1, "k": keys}


def _color(rgba: tuple[float, float, float, float]) -> list[float]:
    return [round(rgba[0], 4), round(rgba[1], 4), round(rgba[2], 4), 1]


# --------------------------------------------------------------------------------------------- layers


def _signature(d: Drawable) -> tuple[object, ...]:
    """What must stay the same along one layer: what is painted and how many subpaths carry it."""
    st = resolve_style(d.style, f"stroke {d.stroke_id!r}")
    rings = None if d.line_outline is None else len(d.line_subpaths) + 1
    clip = _clip_modes(d) if d.clip else ()
    return (d.closed, len(d.subpaths) + 1, rings, st.fill is not None, st.stroke is not None, d.fill_rule, clip)


@dataclass
class _Segment:
    """One stroke over consecutive frames at one place in the paint order: one Lottie layer."""

    key: tuple[str, int]
    start: int
    signature: tuple[object, ...]
    drawables: list[Drawable] = field(default_factory=list)

    @property
    def end(self) -> int:
        return self.start + len(self.drawables)


def _keyed(frame: Frame) -> list[tuple[tuple[str, int], Drawable]]:
    """The frame's drawables, each under (stroke id, how many drawables of that id came before it)."""
    seen: dict[str, int] = {}
    out = []
    for d in frame.drawables:
        n = seen.get(d.stroke_id, 0)
        seen[d.stroke_id] = n + 1
        out.append(((d.stroke_id, n), d))
    return out


def _longest_increasing(values: Sequence[int]) -> set[int]:
    """Indices into ``values`` of one longest strictly increasing subsequence (patience sorting)."""
    tails: list[int] = []  # values[tail_at[k]] is the least tail of an increasing run of length k + 1
    tail_at: list[int] = []
    parent = [-1] * len(values)
    for j, v in enumerate(values):
        k = bisect.bisect_left(tails, v)
        if k == len(tails):
            tails.append(v)
            tail_at.append(j)
        else:
            tails[k] = v
            tail_at[k] = j
        parent[j] = tail_at[k - 1] if k else -1
    chosen: set[int] = set()
    j = tail_at[-1] if tail_at else -1
    while j >= 0:
        chosen.add(j)
        j = parent[j]
    return chosen


def plan_layers(frames: Sequence[Frame], shown: int) -> list[_Segment]:
    """Split each stroke of ``frames`` into segments, returned in one stacking order, back to front.

    Frames from index ``shown`` on only extend segments already alive (a loop's return to its first
    frame, so that the last frame interpolates into it); segments starting there are dropped.
    """
    stack: list[_Segment] = []
    alive: dict[tuple[str, int], tuple[int, _Segment]] = {}  # key -> (place in the previous frame, segment)
    for k, frame in enumerate(frames):
        items = _keyed(frame)
        signatures = [_signature(d) for _, d in items]
        candidates = [j for j, (key, _) in enumerate(items)
                      if key in alive and alive[key][1].signature == signatures[j]]
        keep = {candidates[j] for j in _longest_increasing([alive[items[c][0]][0] for c in candidates])}
        after: dict[int, list[_Segment]] = {}  # id of a continuing segment (or 0: the bottom) -> new ones above it
        below = 0
        now: dict[tuple[str, int], tuple[int, _Segment]] = {}
        for j, (key, d) in enumerate(items):
            if j in keep:
                seg = alive[key][1]
                below = id(seg)
            else:
                seg = _Segment(key, k, signatures[j])
                if k < shown:  # new ones above the same continuing one keep this frame's order
                    after.setdefault(below, []).append(seg)
            seg.drawables.append(d)
            now[key] = (j, seg)
        if after:
            rebuilt = list(after.get(0, []))
            for seg in stack:
                rebuilt.append(seg)
                rebuilt.extend(after.get(id(seg), []))
            stack = rebuilt
        alive = now
    return stack


# --------------------------------------------------------------------------------------------- shapes


def _paths(d: Drawable, outline: bool) -> list[_Path]:
    """Lottie paths of a drawable's subpaths, or of its line's outline rings."""
    if outline:
        assert d.line_outline is not None
        rings = Drawable(d.stroke_id, d.line_outline, True, d.style, d.depth, subpaths=d.line_subpaths)
        parts, closed = rings.parts(), True
    else:
        parts, closed = d.parts(), d.closed
    out = []
    for part in parts:
        check_points(Drawable(d.stroke_id, part, closed, d.style, d.depth))  # layout and finiteness
        out.append(bezier_to_lottie(np.asarray(part, dtype=np.float64), closed))
    return out


def _path_properties(per_frame: Sequence[Sequence[_Path]], scale: float, start: int) -> list[dict[str, Any]]:
    """One keyframed path property per path slot of ``per_frame`` (frame j: its paths, same count)."""
    props = []
    for p in range(len(per_frame[0])):
        paths = [(v * scale, i * scale, o * scale, c) for v, i, o, c in (f[p] for f in per_frame)]
        counts = [len(v) for v, _, _, _ in paths]
        top = max(counts)
        values = [[_shape_value(_pad(path, top))] for path in paths]
        holds = [a != b for a, b in zip(counts[:-1], counts[1:], strict=True)]
        prop = _animated(values, start, holds)
        props.append(_static(values[0][0]) if prop["a"] == 0 else prop)
    return props


def _path_items(seg: _Segment, scale: float, outline: bool) -> list[dict[str, Any]]:
    """One keyframed ``sh`` item per subpath of the segment's drawables."""
    props = _path_properties([_paths(d, outline) for d in seg.drawables], scale, seg.start)
    return [{"ty": "sh", "nm": f"path {p}", "ind": p, "ks": prop} for p, prop in enumerate(props)]


def _clip_rings(d: Drawable) -> list[_Path]:
    """The clip's rings as closed Lottie polylines (every tangent zero)."""
    check_clip(d)
    return [(np.asarray(r, dtype=np.float64), np.zeros((len(r), 2)), np.zeros((len(r), 2)), True) for r in d.clip]


def _clip_modes(d: Drawable) -> tuple[str, ...]:
    """Mask modes that give the clip's even–odd region: a ring inside an odd number of others cuts a hole.

    Masks apply in order, so rings are taken outermost first (see `_clip_order`); exact for rings that
    nest or lie apart, which is what clipping regions are (crossing rings are not told apart).
    """
    return tuple("s" if depth % 2 else "a" for depth, _ in _clip_order(d))


def _clip_order(d: Drawable) -> list[tuple[int, int]]:
    """(nesting depth, ring index) of the clip's rings, outermost first."""
    if len(d.clip) == 1:
        return [(0, 0)]
    import shapely

    polygons = [shapely.Polygon(r) for r in d.clip]
    depth = [sum(1 for k, other in enumerate(polygons) if k != j and other.contains(shapely.Point(r[0])))
             for j, r in enumerate(d.clip)]
    return sorted((depth[j], j) for j in range(len(d.clip)))


def _masks(seg: _Segment, scale: float) -> list[dict[str, Any]]:
    """The layer's masks: the clip of its drawables, keyframed like its paths."""
    per_frame = []
    for d in seg.drawables:
        rings = _clip_rings(d)
        per_frame.append([rings[j] for _, j in _clip_order(d)])
    props = _path_properties(per_frame, scale, seg.start)
    modes = _clip_modes(seg.drawables[0])
    return [{"inv": False, "mode": mode, "nm": f"clip {n}", "pt": prop, "o": _static(100), "x": _static(0)}
            for n, (mode, prop) in enumerate(zip(modes, props, strict=True))]


def _transform_item() -> dict[str, Any]:
    return {"ty": "tr", "nm": "transform", "p": _static([0, 0]), "a": _static([0, 0]), "s": _static([100, 100]),
            "r": _static(0), "o": _static(100), "sk": _static(0), "sa": _static(0)}


def _fill_item(colors: list[tuple[float, float, float, float]], start: int, evenodd: bool) -> dict[str, Any]:
    return {"ty": "fl", "nm": "fill", "c": _animated([_color(c) for c in colors], start),
            "o": _animated([round(c[3] * 100.0, 2) for c in colors], start), "r": 2 if evenodd else 1}


def _layer(seg: _Segment, index: int, scale: float, stop: int) -> dict[str, Any]:
    """The shape layer of one segment, alive from its first frame to ``stop`` (exclusive)."""
    resolved = [resolve_style(d.style, f"stroke {d.stroke_id!r}") for d in seg.drawables]
    first = seg.drawables[0]
    start = seg.start
    shapes: list[dict[str, Any]] = []
    if first.line_outline is not None and resolved[0].stroke is not None:
        line_it = _path_items(seg, scale, True)
        line_it += [_fill_item([r.stroke for r in resolved if r.stroke is not None], start, True), _transform_item()]
        shapes.append({"ty": "gr", "nm": "line", "np": len(line_it) - 1, "it": line_it})
        stroked = False
    else:
        stroked = resolved[0].stroke is not None
    if resolved[0].fill is not None or stroked:
        it = _path_items(seg, scale, False)
        if stroked:  # above the fill: Lottie paints a group's earlier items on top
            it.append({"ty": "st", "nm": "stroke",
                       "c": _animated([_color(r.stroke) for r in resolved if r.stroke is not None], start),
                       "o": _animated([round(r.stroke[3] * 100.0, 2) for r in resolved if r.stroke is not None],
                                      start),
                       "w": _animated([round(r.stroke_width * scale, 3) for r in resolved], start),
                       "lc": 2, "lj": 2, "ml": 4})
        if resolved[0].fill is not None:
            it.append(_fill_item([r.fill for r in resolved if r.fill is not None], start,
                                 first.fill_rule == "evenodd"))
        it.append(_transform_item())
        shapes.append({"ty": "gr", "nm": "shape", "np": len(it) - 1, "it": it})
    name = seg.key[0] if seg.key[1] == 0 else f"{seg.key[0]} #{seg.key[1] + 1}"
    ks = {"o": _animated([round(r.opacity * 100.0, 2) for r in resolved], start), "r": _static(0),
          "p": _static([0, 0, 0]), "a": _static([0, 0, 0]), "s": _static([100, 100, 100])}
    layer = {"ddd": 0, "ind": index, "ty": 4, "nm": f"{name} @{start}", "sr": 1, "ks": ks, "ao": 0,
             "shapes": shapes, "ip": start, "op": stop, "st": 0, "bm": 0}
    if first.clip:
        layer["hasMask"] = True
        layer["masksProperties"] = _masks(seg, scale)
    return layer


def _background_layer(frame: Frame, width: int, height: int, index: int, total: int) -> dict[str, Any] | None:
    try:
        rgba = paint_color(frame.background)
    except RenderError as exc:
        raise RenderError(f"frame background: {exc}") from None
    if rgba is None or rgba[3] <= 0.0:
        return None
    r, g, b = (round(c * 255.0) for c in rgba[:3])
    ks = {"o": _static(round(rgba[3] * 100.0, 2)), "r": _static(0), "p": _static([0, 0, 0]),
          "a": _static([0, 0, 0]), "s": _static([100, 100, 100])}
    return {"ddd": 0, "ind": index, "ty": 1, "nm": "background", "sr": 1, "ks": ks, "ao": 0,
            "sw": width, "sh": height, "sc": f"#{r:02x}{g:02x}{b:02x}", "ip": 0, "op": total, "st": 0, "bm": 0}


def lottie_document(sequence: FrameSequence, size: int | None = None) -> dict[str, Any]:
    """The Lottie animation of ``sequence`` as a JSON-ready dict.

    Frame k of the sequence is Lottie frame k; the animation runs from 0 to the frame count (``op``) at
    the sequence's fps, and the player interpolates between frames. ``size`` is the longer side in
    pixels (default: the canvas size).

    Raises
    ------
    RenderError
        No frames, frames of different canvases, a bad size, style, colour or control polygon.
    """
    frames = list(sequence.frames)
    if not frames:
        raise RenderError("a Lottie animation needs at least one frame")
    first = frames[0]
    if any((f.width, f.height) != (first.width, first.height) for f in frames):
        raise RenderError("the frames of one Lottie animation must share one canvas size")
    width, height = pixel_size(first, size)
    scale = width / first.width
    total = len(frames)
    extended = frames + [frames[0]] if sequence.loop and total > 1 else frames
    segments = plan_layers(extended, total)
    layers = []
    # Lottie lists layers top first; the plan is back to front
    for n, seg in enumerate(reversed(segments)):
        layers.append(_layer(seg, n + 1, scale, min(seg.end, total)))
    background = _background_layer(first, width, height, len(layers) + 1, total)
    if background is not None:
        layers.append(background)
    return {"v": LOTTIE_VERSION, "fr": float(sequence.fps), "ip": 0, "op": total, "w": width, "h": height,
            "nm": sequence.name, "ddd": 0, "assets": [], "layers": layers, "markers": []}


def write_lottie(sequence: FrameSequence, path: str | os.PathLike[str], size: int | None = None) -> dict[str, Any]:
    """Write `lottie_document` of ``sequence`` to ``path`` (compact JSON, atomically); returns the document."""
    doc = lottie_document(sequence, size)
    write_text_atomic(path, json.dumps(doc, separators=(",", ":"), allow_nan=False))
    return doc
