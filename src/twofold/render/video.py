"""Animations: a stream of `Frame`s written as a GIF, an MP4 or a folder of PNG frames.

Frames are rasterised one at a time as they come, so a generator of frames is never held in memory
(except by Pillow's GIF writer, which needs every frame to build the file: use MP4 or a PNG folder for
long animations). Video files are written to a temporary file beside the target and renamed onto it
at the end, so a failed or interrupted export leaves no file behind.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Callable, Iterable, Iterator
from itertools import chain
from pathlib import Path
from typing import Any, Literal, Protocol, Union

import numpy as np
from numpy.typing import NDArray

from twofold.errors import OutputError, RenderError
from twofold.frame import Frame
from twofold.io.atomic import atomic_path, check_output_folder, write_bytes_atomic
from twofold.render.color import paint_color
from twofold.render.raster import backend_name, frame_png, render_rgba, rgb_of
from twofold.render.svg import pixel_size

__all__ = ["AnimationKind", "ProgressLike", "animation_kind", "write_animation"]

AnimationKind = Literal["gif", "mp4", "png-folder"]
SUPPORTED = ".gif, .mp4, or a folder for PNG frames (a path ending in '/' or an existing folder)"
FRAME_NAME = "frame_{:04d}.png"
_FRAME_NAME_RE = re.compile(r"frame_(\d{4,})\.png")
GIF_MAX_FPS = 50.0
# x264: "veryfast" keeps encoding well ahead of rasterising; crf 20 is visually clean on flat colour.
MP4_OUTPUT_PARAMS = ["-preset", "veryfast", "-crf", "20", "-movflags", "+faststart"]


class ProgressLike(Protocol):
    """Anything with tqdm's ``update(n)``: advanced by one per frame written."""

    def update(self, n: int = 1) -> object: ...


Progress = Union[Callable[[int], object], ProgressLike, None]


def animation_kind(path: str | os.PathLike[str]) -> AnimationKind:
    """What `write_animation` writes at ``path``: ``"gif"``, ``"mp4"`` or ``"png-folder"``.

    A path that ends with a separator or is an existing folder is a PNG folder; otherwise the
    extension decides (any case).

    Raises
    ------
    RenderError
        Any other extension, naming the path and the supported kinds.
    """
    text = os.fspath(path)
    if text.endswith(("/", os.sep)) or Path(text).is_dir():
        return "png-folder"
    suffix = Path(text).suffix.lower()
    if suffix == ".gif":
        return "gif"
    if suffix == ".mp4":
        return "mp4"
    raise RenderError(f"{text}: unknown animation kind {suffix or '(no extension)'!r}; supported: {SUPPORTED}")


def _progress_callback(progress: Progress) -> Callable[[int], object]:
    if progress is None:
        return lambda n_done: None
    update = getattr(progress, "update", None)
    if callable(update):
        return lambda n_done: update(1)
    if callable(progress):
        return progress
    raise RenderError(f"progress {progress!r}: expected None, a callable(n_done) or an object with update(n)")


def _check_target(kind: AnimationKind, path: str | os.PathLike[str]) -> Path:
    target = Path(path)
    if kind != "png-folder":
        return check_output_folder(target)
    if target.exists():
        if not target.is_dir():
            raise RenderError(f"{target}: not a folder")
        return target
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise OutputError(f"{target}: output folder {parent} does not exist")
    return target


def _frames(frames: Iterable[Frame]) -> Iterator[Frame]:
    """The frames, checked to be `Frame`s as they come; at least one."""
    it = iter(frames)
    first = next(it, None)
    if first is None:
        raise RenderError("write_animation: no frames")
    for i, frame in enumerate(chain([first], it)):
        if not isinstance(frame, Frame):
            raise RenderError(f"frames[{i}]: expected a Frame, found {type(frame).__name__}")
        yield frame


class _Sizer:
    """Pixel size of every frame: the first frame's; a frame of another canvas shape is an error."""

    def __init__(self, size: int, even: bool) -> None:
        self.size, self.even = size, even
        self.base: tuple[int, int] | None = None
        self.out: tuple[int, int] = (0, 0)

    def __call__(self, i: int, frame: Frame) -> tuple[int, int]:
        dims = pixel_size(frame, self.size)
        if self.base is None:
            self.base = dims
            w, h = dims
            if self.even:
                # yuv420p halves chroma in both directions: x264 needs even sizes
                w, h = w - w % 2, h - h % 2
                if w < 2 or h < 2:
                    raise RenderError(f"size {self.size}: the MP4 would be {w} x {h} pixels; at least 2 x 2")
            self.out = (w, h)
        elif dims != self.base:
            raise RenderError(f"frames[{i}]: {frame.width} x {frame.height} canvas gives {dims[0]} x {dims[1]} "
                              f"pixels; frames[0] gave {self.base[0]} x {self.base[1]}")
        return self.out


def _gif_durations_ms(n: int, fps: float) -> list[int]:
    # GIF delays are whole centiseconds: accumulate the rounding so the total length stays exact
    cs = [round((i + 1) * 100.0 / fps) - round(i * 100.0 / fps) for i in range(n)]
    return [10 * max(1, c) for c in cs]


def _write_gif(frames: Iterator[Frame], target: Path, fps: float, size: int, matte: str,
               backend: str | None, done: Callable[[int], object]) -> int:
    import imageio.v3 as iio

    first = next(frames)  # nothing is created for an empty stream
    sizer = _Sizer(size, even=False)
    n = 0
    with atomic_path(target) as tmp:
        with iio.imopen(tmp, "w", plugin="pillow", extension=".gif") as out:
            writer: Any = out  # the pillow plugin takes Pillow's save options as keywords
            pending: NDArray[np.uint8] | None = None
            for frame in chain([first], frames):
                w, h = sizer(n, frame)
                rgb = rgb_of(render_rgba(frame, w, h, matte=matte, backend=backend))
                if pending is not None:
                    writer.write(pending)
                pending = rgb
                n += 1
                done(n)
            # the per-frame delays go with the last write: Pillow takes them when it saves the file
            writer.write(pending, duration=_gif_durations_ms(n, fps), loop=0)
    return n


def _write_mp4(frames: Iterator[Frame], target: Path, fps: float, size: int, matte: str,
               backend: str | None, done: Callable[[int], object]) -> int:
    import imageio_ffmpeg

    sizer = _Sizer(size, even=True)
    first = next(frames)
    w, h = sizer(0, first)
    n = 0
    with atomic_path(target) as tmp:
        writer = imageio_ffmpeg.write_frames(
            str(tmp), (w, h), pix_fmt_in="rgba", pix_fmt_out="yuv420p", fps=fps, codec="libx264",
            quality=None, macro_block_size=2, ffmpeg_log_level="error", output_params=list(MP4_OUTPUT_PARAMS),
        )
        try:
            try:
                writer.send(None)
            except (OSError, RuntimeError) as exc:
                raise RenderError(f"{target}: could not start ffmpeg: {exc}") from None
            for frame in chain([first], frames):
                dims = sizer(n, frame)
                # the matte makes every pixel opaque; ffmpeg drops the alpha channel in its own process
                rgba = render_rgba(frame, dims[0], dims[1], matte=matte, backend=backend)
                try:
                    writer.send(rgba)
                except (OSError, RuntimeError) as exc:
                    raise RenderError(f"{target}: ffmpeg failed at frame {n}: {exc}") from None
                n += 1
                done(n)
        finally:
            try:
                writer.close()
            except (OSError, RuntimeError) as exc:
                raise RenderError(f"{target}: ffmpeg failed to finish the file: {exc}") from None
    return n


def _write_folder(frames: Iterator[Frame], target: Path, size: int, backend: str | None,
                  done: Callable[[int], object]) -> int:
    sizer = _Sizer(size, even=False)
    first = next(frames)  # nothing is created for an empty or failing stream
    target.mkdir(exist_ok=True)
    n = 0
    for frame in chain([first], frames):
        w, h = sizer(n, frame)
        rgba = render_rgba(frame, w, h, backend=backend)
        write_bytes_atomic(target / FRAME_NAME.format(n), frame_png(frame, rgba))
        n += 1
        done(n)
    # frames left from an earlier, longer export would read as part of this animation
    for entry in target.iterdir():
        m = _FRAME_NAME_RE.fullmatch(entry.name)
        if m is not None and int(m.group(1)) >= n and entry.is_file():
            entry.unlink()
    return n


def write_animation(frames: Iterable[Frame], path: str | os.PathLike[str], fps: float = 24, size: int = 512,
                    progress: Progress = None, *, matte: str = "#ffffff", backend: str | None = None) -> int:
    """Write ``frames`` as an animation; the kind follows ``path``.

    Parameters
    ----------
    frames : iterable of Frame
        Consumed once, frame by frame (a generator is fine). All frames must give the same pixel size.
    path : str or PathLike
        ``*.gif``: loops forever, per-frame delays in whole centiseconds with the rounding carried
        over so the total length is exact; Pillow merges identical consecutive frames (adding their
        delays), so a GIF may hold fewer frames than were given.
        ``*.mp4``: H.264 (libx264, yuv420p), each side rounded down to even.
        A folder (ends with ``/`` or exists): ``frame_0000.png``, ``frame_0001.png``, … each written
        atomically, with the frames' transparency kept; the folder itself is created if its parent
        exists, and ``frame_NNNN.png`` files beyond the new last frame are removed.
    fps : float
        Frames per second, > 0 (at most 50 for GIF, whose players slow shorter delays).
    size : int
        Pixels of the longer side (see `pixel_size`).
    progress : callable or tqdm-like, optional
        Told after each frame is written: a callable gets the number of frames done so far; an object
        with an ``update(n)`` method (a ``tqdm`` bar) gets ``update(1)``.
    matte : str
        CSS colour under each frame for the kinds without (full) alpha, GIF and MP4; frames whose
        background is opaque cover it.
    backend : {"skia", "resvg", "auto"}, optional
        The raster backend (see `twofold.render.raster.backend_name`).

    Returns
    -------
    int
        The number of frames rendered.

    Raises
    ------
    RenderError
        An unknown extension, a missing output folder, a bad ``fps``/``size``/``progress``/``matte``
        (all checked before any frame is rendered), no frames, frames of different sizes, an encoder
        failure. No file is left behind for a GIF or MP4 that failed.
    """
    kind = animation_kind(path)
    target = _check_target(kind, path)
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not math.isfinite(fps) or fps <= 0:
        raise RenderError(f"{target}: fps {fps!r}: expected a finite number > 0")
    if kind == "gif" and fps > GIF_MAX_FPS:
        raise RenderError(f"{target}: fps {fps}: GIF delays are centiseconds and players slow delays under "
                          f"2 cs; use fps <= {GIF_MAX_FPS:g}, or MP4")
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise RenderError(f"{target}: size {size!r}: expected a positive integer (pixels of the longer side)")
    done = _progress_callback(progress)
    backend_name(backend)
    try:
        if paint_color(matte) is None:
            raise RenderError("a matte must be a colour, not 'none'")
    except RenderError as exc:
        raise RenderError(f"{target}: matte: {exc}") from None
    stream = _frames(frames)
    if kind == "gif":
        return _write_gif(stream, target, float(fps), size, matte, backend, done)
    if kind == "mp4":
        return _write_mp4(stream, target, fps, size, matte, backend, done)
    return _write_folder(stream, target, size, backend, done)
