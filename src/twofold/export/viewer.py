"""A standalone HTML viewer: one file, no server and no network, to turn a model by dragging and play
its animation.

The views are *sampled*: the model is posed at every yaw step, pitch step and animation frame, each view
written by twofold's own SVG writer (`twofold.render.svg.path_elements`), and the page shows the sampled
view nearest to where the drag has turned it. So what the page shows is exactly twofold's art, never a
blend the page made up. The views' SVG text is deflated (zlib) and inlined as base64; the page inflates
it with the browser's own ``DecompressionStream``, so the file stays small without a second encoding of
paths.
"""

from __future__ import annotations

import base64
import json
import math
import os
import zlib
from dataclasses import dataclass

from twofold.errors import RenderError
from twofold.evaluate.pose import evaluator_for
from twofold.export.sources import model_length
from twofold.frame import Frame
from twofold.io.atomic import write_text_atomic
from twofold.model.core import Model
from twofold.render.svg import background_element, fmt_number, path_elements, pixel_size

__all__ = ["DRAG_DEG_PER_PX", "ViewGrid", "viewer_html", "view_grid", "write_viewer"]

#: degrees the model turns per pixel dragged (right: yaw grows; down: pitch grows toward −90, from above)
DRAG_DEG_PER_PX = 0.5
_SEPARATOR = "\x00"  # between views in the inflated text; XML cannot hold it, so no view contains it


@dataclass(frozen=True)
class ViewGrid:
    """The sampled views: ``yaws`` × ``pitches`` × ``times``; view (t, p, y) is at (t·P + p)·Y + y."""

    yaws: tuple[float, ...]
    pitches: tuple[float, ...]
    times: tuple[float, ...]

    def index(self, yaw_i: int, pitch_i: int, time_i: int) -> int:
        return (time_i * len(self.pitches) + pitch_i) * len(self.yaws) + yaw_i


def _steps(step: float, what: str) -> None:
    if not (math.isfinite(step) and step > 0.0):
        raise RenderError(f"{what} {step!r}: expected a number of degrees greater than 0")


def view_grid(model: Model, yaw_step: float = 15.0, pitch_step: float = 30.0, frames: int | None = None) -> ViewGrid:
    """The views a viewer samples: yaws every ``yaw_step``° from 0, pitches every ``pitch_step``° either
    side of 0 within −90..90, and ``frames`` times spread over the model's animation (default: 8 for an
    animated model, 1 for a still one).

    Raises
    ------
    RenderError
        A step that is not positive, a yaw step over 360°, several frames of a model without animation.
    """
    _steps(yaw_step, "yaw step")
    _steps(pitch_step, "pitch step")
    if yaw_step > 360.0:
        raise RenderError(f"yaw step {yaw_step:g}: at most 360 degrees")
    yaws = tuple(k * yaw_step for k in range(max(1, math.ceil(360.0 / yaw_step - 1e-9))))
    half = int(math.floor(90.0 / pitch_step + 1e-9))
    pitches = tuple(k * pitch_step for k in range(-half, half + 1))
    length = model_length(model)
    if frames is None:
        frames = 8 if length > 0.0 else 1
    if isinstance(frames, bool) or not isinstance(frames, int) or frames < 1:
        raise RenderError(f"frames {frames!r}: expected a whole number of at least 1")
    if frames > 1 and length <= 0.0:
        raise RenderError(f"frames {frames}: the model has no animation (every key is at time 0); use 1")
    times = tuple(length * k / (frames - 1) for k in range(frames)) if frames > 1 else (0.0,)
    return ViewGrid(yaws, pitches, times)


def _pose_all(model: Model, grid: ViewGrid) -> list[Frame]:
    """Every view of ``grid`` in index order; along each turn, posed with the previous view (hysteresis)."""
    ev = evaluator_for(model)
    out: list[Frame] = []
    for t in grid.times:
        for p in grid.pitches:
            previous: Frame | None = None
            for y in grid.yaws:
                previous = ev.pose(y, p, 0.0, t, previous=previous)
                out.append(previous)
    return out


def viewer_html(model: Model, grid: ViewGrid, size: int = 512, title: str | None = None) -> str:
    """The viewer page of ``model`` over ``grid``, ``size`` pixels on the longer side.

    Raises
    ------
    RenderError
        A model without strokes, a bad size, or what the SVG writer rejects (naming the stroke).
    """
    if not model.strokes:
        raise RenderError("the model has no strokes: there is nothing to show")
    frames = _pose_all(model, grid)
    if not any(f.drawables for f in frames):
        raise RenderError("no view of the model draws anything: there is nothing to show")
    first = frames[0]
    width, height = pixel_size(first, size)
    bodies = []
    for f in frames:
        out: list[str] = []
        path_elements(f.drawables, set(), out)
        bodies.append("".join(out))
    packed = base64.b64encode(zlib.compress(_SEPARATOR.join(bodies).encode("utf-8"), 9)).decode("ascii")
    meta = {"yaws": grid.yaws, "pitches": grid.pitches, "times": grid.times, "degPerPx": DRAG_DEG_PER_PX,
            "length": model_length(model)}
    name = title or model.metadata.name or "twofold model"
    svg_open = (f'<svg id="view" xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
                f'viewBox="0 0 {fmt_number(first.width)} {fmt_number(first.height)}">')
    return (_PAGE.replace("@TITLE@", _escape(name))
            .replace("@SVG_OPEN@", svg_open)
            .replace("@BACKGROUND@", background_element(first))
            .replace("@META@", json.dumps(meta, separators=(",", ":")))
            .replace("@DATA@", packed))


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def write_viewer(model: Model, path: str | os.PathLike[str], grid: ViewGrid, size: int = 512,
                 title: str | None = None) -> int:
    """Write `viewer_html` to ``path`` atomically; returns the number of views it holds."""
    write_text_atomic(path, viewer_html(model, grid, size, title))
    return len(grid.yaws) * len(grid.pitches) * len(grid.times)


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>@TITLE@</title>
<style>
body { margin: 0; font: 14px system-ui, sans-serif; background: #f4f4f4; color: #222; }
main { display: flex; flex-direction: column; align-items: center; gap: 8px; padding: 12px; }
#stage { cursor: grab; touch-action: none; user-select: none; line-height: 0; box-shadow: 0 1px 4px #0003; }
#stage:active { cursor: grabbing; }
#bar { display: flex; gap: 12px; align-items: center; }
</style>
</head>
<body>
<main>
<div id="stage" tabindex="0" aria-label="drag to turn the model; arrow keys step the view">@SVG_OPEN@@BACKGROUND@<g id="art"></g></svg></div>
<div id="bar"><button id="play" type="button">play</button><span id="readout">loading…</span></div>
<p>Drag to turn. Views are sampled: the nearest one is shown.</p>
</main>
<script>
"use strict";
const META = @META@;
const DATA = "@DATA@";
const svg = document.getElementById("view"), art = document.getElementById("art");
const readout = document.getElementById("readout"), play = document.getElementById("play");
const Y = META.yaws.length, P = META.pitches.length, T = META.times.length;
let views = null, yaw = 0, pitch = 0, timeIndex = 0, shown = -1, timer = null;

function nearest(list, value, circular) {
  let best = 0, gap = Infinity;
  list.forEach((v, i) => {
    let d = Math.abs(v - value);
    if (circular) d = Math.min(d, 360 - d);
    if (d < gap) { gap = d; best = i; }
  });
  return best;
}

function show() {
  if (!views) return;
  const yi = nearest(META.yaws, ((yaw % 360) + 360) % 360, true);
  const pi = nearest(META.pitches, pitch, false);
  const k = (timeIndex * P + pi) * Y + yi;
  if (k === shown) return;
  shown = k;
  art.innerHTML = views[k];
  svg.dataset.yaw = META.yaws[yi];
  svg.dataset.pitch = META.pitches[pi];
  svg.dataset.time = META.times[timeIndex];
  svg.dataset.view = k;
  readout.textContent = `yaw ${META.yaws[yi]}°, pitch ${META.pitches[pi]}°` +
    (T > 1 ? `, time ${META.times[timeIndex].toFixed(2)} s` : "");
}

let drag = null;
svg.parentElement.addEventListener("pointerdown", e => {
  drag = {x: e.clientX, y: e.clientY, yaw, pitch};
  e.currentTarget.setPointerCapture(e.pointerId);
});
svg.parentElement.addEventListener("pointermove", e => {
  if (!drag) return;
  yaw = drag.yaw + (e.clientX - drag.x) * META.degPerPx;
  pitch = Math.max(-90, Math.min(90, drag.pitch - (e.clientY - drag.y) * META.degPerPx));
  show();
});
const stop = () => { drag = null; };
svg.parentElement.addEventListener("pointerup", stop);
svg.parentElement.addEventListener("pointercancel", stop);
svg.parentElement.addEventListener("keydown", e => {
  const yawStep = Y > 1 ? META.yaws[1] - META.yaws[0] : 360, pitchStep = P > 1 ? META.pitches[1] - META.pitches[0] : 0;
  const moves = {ArrowLeft: [-yawStep, 0], ArrowRight: [yawStep, 0], ArrowUp: [0, pitchStep], ArrowDown: [0, -pitchStep]};
  const m = moves[e.key];
  if (!m) return;
  e.preventDefault();
  yaw += m[0];
  pitch = Math.max(-90, Math.min(90, pitch + m[1]));
  show();
});

if (T > 1) {
  const stepMs = 1000 * META.length / (T - 1);
  play.addEventListener("click", () => {
    if (timer) { clearInterval(timer); timer = null; play.textContent = "play"; return; }
    play.textContent = "pause";
    timer = setInterval(() => { timeIndex = (timeIndex + 1) % T; show(); }, stepMs);
  });
} else {
  play.disabled = true;
  play.title = "this model has no animation";
}

(async () => {
  const bytes = Uint8Array.from(atob(DATA), c => c.charCodeAt(0));
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
  views = (await new Response(stream).text()).split("\\u0000");
  show();
  svg.dataset.ready = "1";
})();
</script>
</body>
</html>
"""
