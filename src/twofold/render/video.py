"""Animations: a stream of `Frame`s written as a GIF, an APNG, an MP4, a WebM or a folder of PNG frames.

Frames are rasterised one at a time as they come, so a generator of frames is never held in memory
(except by Pillow's GIF and APNG writers, which need every frame to build the file: use MP4, WebM or a
PNG folder for long animations). Files are written to a temporary file beside the target and renamed
onto it at the end, so a failed or interrupted export leaves no file behind.

The writers also take images already rasterised (`write_images`), so that frames rendered elsewhere
(other processes, a cluster: `twofold.batch`) are encoded by the same code; `render_for` is the one
rule for how a frame becomes the pixels of each kind.
"""

from __future__ import annotations

import functools
import math
import os
import re
import subprocess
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
from twofold.render.raster import backend_name, encode_png, render_rgba, rgb_of
from twofold.render.svg import pixel_size

__all__ = ["AnimationKind", "ProgressLike", "animation_kind", "check_animation_args", "clear_background",
           "frame_pixels", "render_for", "write_animation", "write_images"]

AnimationKind = Literal["gif", "apng", "mp4", "webm", "png-folder"]
SUPPORTED = ".gif, .mp4, .apng, .webm, or a folder for PNG frames (a path ending in '/' or an existing folder)"
_SUFFIXES: dict[str, AnimationKind] = {".gif": "gif", ".apng": "apng", ".mp4": "mp4", ".webm": "webm"}
#: the kinds that keep an alpha channel when asked for a transparent background (GIF: one transparent index)
ALPHA_KINDS: tuple[AnimationKind, ...] = ("gif", "apng", "webm", "png-folder")
FRAME_NAME = "frame_{:04d}.png"
_FRAME_NAME_RE = re.compile(r"frame_(\d{4,})\.png")
GIF_MAX_FPS = 50.0
# x264: "veryfast" keeps encoding well ahead of rasterising; crf 20 is visually clean on flat colour.
MP4_OUTPUT_PARAMS = ["-preset", "veryfast", "-crf", "20", "-movflags", "+faststart"]
# VP9 in constant-quality mode (-b:v 0); cpu-used 4 with row threading keeps encoding near x264's pace
WEBM_OUTPUT_PARAMS = ["-b:v", "0", "-crf", "30", "-deadline", "good", "-cpu-used", "4", "-row-mt", "1"]
#: below this alpha a pixel of a transparent GIF is the transparent index; above, opaque over the matte
GIF_ALPHA_THRESHOLD = 128


class ProgressLike(Protocol):
    """Anything with tqdm's ``update(n)``: advanced by one per frame written."""

    def update(self, n: int = 1) -> object: ...


Progress = Union[Callable[[int], object], ProgressLike, None]


def animation_kind(path: str | os.PathLike[str]) -> AnimationKind:
    """What `write_animation` writes at ``path``: ``"gif"``, ``"apng"``, ``"mp4"``, ``"webm"`` or ``"png-folder"``.

    A path that ends with a separator or is an existing folder is a PNG folder; otherwise the
    extension decides (any case). ``.png`` is a single image, never an animation: APNG is ``.apng``.

    Raises
    ------
    RenderError
        Any other extension, naming the path and the supported kinds.
    """
    text = os.fspath(path)
    if text.endswith(("/", os.sep)) or Path(text).is_dir():
        return "png-folder"
    suffix = Path(text).suffix.lower()
    kind = _SUFFIXES.get(suffix)
    if kind is None:
        raise RenderError(f"{text}: unknown animation kind {suffix or '(no extension)'!r}; supported: {SUPPORTED}")
    return kind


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


@functools.lru_cache(maxsize=1)
def _ffmpeg_encoders() -> str:
    import imageio_ffmpeg

    try:
        exe = imageio_ffmpeg.get_ffmpeg_exe()
        done = subprocess.run([exe, "-hide_banner", "-encoders"], capture_output=True, text=True, timeout=30)
    except (OSError, RuntimeError, subprocess.SubprocessError) as exc:
        raise RenderError(f"ffmpeg cannot be run: {exc}") from None
    return done.stdout


def _check_vp9() -> None:
    if " libvpx-vp9 " not in _ffmpeg_encoders():
        raise RenderError("WebM needs ffmpeg's VP9 encoder (libvpx-vp9), which the ffmpeg of imageio-ffmpeg "
                          "here lacks; write .mp4, .gif or .apng instead, or set IMAGEIO_FFMPEG_EXE to an "
                          "ffmpeg built with libvpx")


def check_animation_args(path: str | os.PathLike[str], fps: float, size: int, matte: str = "#ffffff",
                         backend: str | None = None) -> tuple[AnimationKind, Path]:
    """The kind and target path of an animation, after checking everything that can be checked before
    a frame is rendered: the kind, the output folder, ``fps``, ``size``, ``matte``, ``backend`` and, for
    WebM, that ffmpeg has VP9."""
    kind = animation_kind(path)
    target = _check_target(kind, path)
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not math.isfinite(fps) or fps <= 0:
        raise RenderError(f"{target}: fps {fps!r}: expected a finite number > 0")
    if kind == "gif" and fps > GIF_MAX_FPS:
        raise RenderError(f"{target}: fps {fps}: GIF delays are centiseconds and players slow delays under "
                          f"2 cs; use fps <= {GIF_MAX_FPS:g}, or MP4")
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise RenderError(f"{target}: size {size!r}: expected a positive integer (pixels of the longer side)")
    backend_name(backend)
    try:
        if paint_color(matte) is None:
            raise RenderError("a matte must be a colour, not 'none'")
    except RenderError as exc:
        raise RenderError(f"{target}: matte: {exc}") from None
    if kind == "webm":
        try:
            _check_vp9()
        except RenderError as exc:
            raise RenderError(f"{target}: {exc}") from None
    return kind, target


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


def frame_pixels(kind: AnimationKind, frame: Frame, size: int) -> tuple[int, int]:
    """Pixel (width, height) of ``frame`` in an animation of ``kind``: `pixel_size`, each side rounded
    down to even for the video codecs (4:2:0 chroma halves both directions)."""
    w, h = pixel_size(frame, size)
    if kind in ("mp4", "webm"):
        w, h = w - w % 2, h - h % 2
        if w < 2 or h < 2:
            raise RenderError(f"size {size}: the {kind.upper()} would be {w} x {h} pixels; at least 2 x 2")
    return w, h


def clear_background(frame: Frame) -> Frame:
    """``frame`` without its background (the same drawables), so that uncovered pixels stay transparent."""
    if frame.background is None:
        return frame
    return Frame(frame.width, frame.height, None, frame.drawables, frame.yaw_deg, frame.pitch_deg,
                 frame.roll_deg, frame.time, frame.warnings)


def render_for(kind: AnimationKind, frame: Frame, width: int, height: int, *, matte: str = "#ffffff",
               transparent: bool = False, backend: str | None = None) -> NDArray[np.uint8]:
    """The (height, width, 4) uint8 RGBA image that an animation of ``kind`` encodes for ``frame``.

    ``transparent`` drops the frame's background; kinds without alpha (MP4) then show ``matte`` there.
    Without ``transparent`` the kinds without full alpha (GIF, APNG, MP4, WebM) get ``matte`` under the
    frame, and a PNG folder keeps the frame's own transparency.
    """
    if transparent:
        frame = clear_background(frame)
    keeps_alpha = kind == "png-folder" or (transparent and kind in ALPHA_KINDS)
    return render_rgba(frame, width, height, matte=None if keeps_alpha else matte, backend=backend)


def _gif_durations_ms(n: int, fps: float) -> list[int]:
    # GIF delays are whole centiseconds: accumulate the rounding so the total length stays exact
    cs = [round((i + 1) * 100.0 / fps) - round(i * 100.0 / fps) for i in range(n)]
    return [10 * max(1, c) for c in cs]


def _apng_durations_ms(n: int, fps: float) -> list[int]:
    ms = [round((i + 1) * 1000.0 / fps) - round(i * 1000.0 / fps) for i in range(n)]
    return [max(1, m) for m in ms]


def _over_matte(rgba: NDArray[np.uint8], matte: str) -> NDArray[np.uint8]:
    """The colours of ``rgba`` composited over the opaque ``matte``: (H, W, 3) uint8."""
    colour = paint_color(matte)
    assert colour is not None
    under = np.array(colour[:3], dtype=np.float32) * 255.0
    alpha = rgba[..., 3:4].astype(np.float32) / 255.0
    return np.clip(rgba[..., :3] * alpha + under * (1.0 - alpha) + 0.5, 0, 255).astype(np.uint8)


def _gif_frame(rgba: NDArray[np.uint8], matte: str) -> Any:
    """A palette image of ``rgba`` whose index 255 is transparent where alpha is under the threshold."""
    from PIL import Image

    pal = Image.fromarray(_over_matte(rgba, matte), "RGB").quantize(colors=255, dither=Image.Dither.NONE)
    index = np.asarray(pal).copy()
    index[rgba[..., 3] < GIF_ALPHA_THRESHOLD] = 255
    out = Image.fromarray(index, "P")
    palette = pal.getpalette() or []
    out.putpalette((palette + [0] * 768)[:768])
    out.info["transparency"] = 255
    return out


def _write_gif(images: Iterator[NDArray[np.uint8]], target: Path, fps: float, transparent: bool, matte: str,
               done: Callable[[int], object]) -> int:
    first = next(images)  # nothing is created for an empty stream
    n = 0
    if transparent:
        frames = []
        for rgba in chain([first], images):
            frames.append(_gif_frame(rgba, matte))
            n += 1
            done(n)
        with atomic_path(target) as tmp:
            # disposal 2 clears each frame's area to transparent before the next is drawn
            frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:], loop=0,
                           duration=_gif_durations_ms(n, fps), disposal=2, transparency=255, optimize=False)
        return n
    import imageio.v3 as iio

    with atomic_path(target) as tmp:
        with iio.imopen(tmp, "w", plugin="pillow", extension=".gif") as out:
            writer: Any = out  # the pillow plugin takes Pillow's save options as keywords
            pending: NDArray[np.uint8] | None = None
            for rgba in chain([first], images):
                rgb = rgb_of(rgba)
                if pending is not None:
                    writer.write(pending)
                pending = rgb
                n += 1
                done(n)
            # the per-frame delays go with the last write: Pillow takes them when it saves the file
            writer.write(pending, duration=_gif_durations_ms(n, fps), loop=0)
    return n


def _write_apng(images: Iterator[NDArray[np.uint8]], target: Path, fps: float, transparent: bool,
                done: Callable[[int], object]) -> int:
    from PIL import Image

    frames = []
    for rgba in images:
        frames.append(Image.fromarray(rgba, "RGBA") if transparent else Image.fromarray(rgb_of(rgba), "RGB"))
        done(len(frames))
    if not frames:
        raise RenderError(f"{target}: no frames")
    with atomic_path(target) as tmp:
        # blend 0 (OP_SOURCE) replaces each frame's area, alpha included, instead of drawing over the last
        frames[0].save(tmp, format="PNG", save_all=True, append_images=frames[1:], loop=0,
                       duration=_apng_durations_ms(len(frames), fps), disposal=0, blend=0,
                       default_image=False)
    return len(frames)


def _write_ffmpeg(kind: AnimationKind, images: Iterator[NDArray[np.uint8]], target: Path, fps: float,
                  transparent: bool, done: Callable[[int], object]) -> int:
    import imageio_ffmpeg

    first = next(images)
    h, w = first.shape[:2]
    if kind == "mp4":
        codec, pix_fmt, params = "libx264", "yuv420p", MP4_OUTPUT_PARAMS
    else:
        codec, pix_fmt, params = "libvpx-vp9", "yuva420p" if transparent else "yuv420p", WEBM_OUTPUT_PARAMS
    n = 0
    with atomic_path(target) as tmp:
        writer = imageio_ffmpeg.write_frames(
            str(tmp), (w, h), pix_fmt_in="rgba", pix_fmt_out=pix_fmt, fps=fps, codec=codec,
            quality=None, macro_block_size=2, ffmpeg_log_level="error", output_params=list(params),
        )
        try:
            try:
                writer.send(None)
            except (OSError, RuntimeError) as exc:
                raise RenderError(f"{target}: could not start ffmpeg: {exc}") from None
            for rgba in chain([first], images):
                # without alpha in the output ffmpeg drops the channel in its own process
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


def _write_folder(images: Iterator[NDArray[np.uint8]], target: Path, opaque: bool,
                  done: Callable[[int], object]) -> int:
    first = next(images)  # nothing is created for an empty or failing stream
    target.mkdir(exist_ok=True)
    n = 0
    for rgba in chain([first], images):
        write_bytes_atomic(target / FRAME_NAME.format(n), encode_png(rgb_of(rgba) if opaque else rgba))
        n += 1
        done(n)
    # frames left from an earlier, longer export would read as part of this animation
    for entry in target.iterdir():
        m = _FRAME_NAME_RE.fullmatch(entry.name)
        if m is not None and int(m.group(1)) >= n and entry.is_file():
            entry.unlink()
    return n


def write_images(images: Iterable[NDArray[np.uint8]], path: str | os.PathLike[str], fps: float = 24,
                 progress: Progress = None, *, transparent: bool = False, opaque: bool = False,
                 matte: str = "#ffffff") -> int:
    """Encode images made by `render_for` (all of one size, in order) as the animation at ``path``.

    ``transparent`` keeps their alpha in the kinds that have it (as `render_for` made them);
    ``opaque`` writes a PNG folder's frames as RGB (frames of an opaque background). Returns the
    number of frames written; a failure leaves no file (a PNG folder keeps the frames already written).
    """
    kind = animation_kind(path)
    target = _check_target(kind, path)
    done = _progress_callback(progress)
    checked = _same_size(images)
    if kind == "gif":
        return _write_gif(checked, target, float(fps), transparent, matte, done)
    if kind == "apng":
        return _write_apng(checked, target, float(fps), transparent, done)
    if kind in ("mp4", "webm"):
        return _write_ffmpeg(kind, checked, target, float(fps), transparent, done)
    return _write_folder(checked, target, opaque, done)


def _same_size(images: Iterable[NDArray[np.uint8]]) -> Iterator[NDArray[np.uint8]]:
    shape: tuple[int, ...] | None = None
    any_image = False
    for i, image in enumerate(images):
        any_image = True
        if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] != 4:
            raise RenderError(f"images[{i}]: expected (H, W, 4) uint8, found {image.shape} {image.dtype}")
        if shape is None:
            shape = image.shape
        elif image.shape != shape:
            raise RenderError(f"images[{i}]: {image.shape[1]} x {image.shape[0]} pixels; "
                              f"images[0] was {shape[1]} x {shape[0]}")
        yield image
    if not any_image:
        raise RenderError("write_animation: no frames")


def _opaque(frame: Frame) -> bool:
    try:
        colour = paint_color(frame.background)
    except RenderError:
        return False  # the renderer names the bad colour
    return colour is not None and colour[3] >= 1.0


def write_animation(frames: Iterable[Frame], path: str | os.PathLike[str], fps: float = 24, size: int = 512,
                    progress: Progress = None, *, matte: str = "#ffffff", backend: str | None = None,
                    transparent: bool = False) -> int:
    """Write ``frames`` as an animation; the kind follows ``path``.

    Parameters
    ----------
    frames : iterable of Frame
        Consumed once, frame by frame (a generator is fine). All frames must give the same pixel size.
    path : str or PathLike
        ``*.gif``: loops forever, per-frame delays in whole centiseconds with the rounding carried
        over so the total length is exact; Pillow merges identical consecutive frames (adding their
        delays), so a GIF may hold fewer frames than were given.
        ``*.apng``: an animated PNG (loops forever, delays in whole milliseconds, rounding carried over).
        ``*.mp4``: H.264 (libx264, yuv420p), each side rounded down to even.
        ``*.webm``: VP9 (libvpx-vp9), yuva420p with ``transparent`` else yuv420p, sides rounded down to even.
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
        CSS colour under each frame for the kinds without (full) alpha; frames whose background is
        opaque cover it. A transparent GIF composites its partly covered edge pixels over it.
    backend : {"skia", "resvg", "auto"}, optional
        The raster backend (see `twofold.render.raster.backend_name`).
    transparent : bool
        Drop the frames' background and keep the alpha: APNG and WebM with full alpha, GIF with one
        transparent palette index (alpha under 128), a PNG folder as RGBA. MP4 has no alpha: its
        uncovered pixels show ``matte``.

    Returns
    -------
    int
        The number of frames rendered.

    Raises
    ------
    RenderError
        An unknown extension, a missing output folder, a bad ``fps``/``size``/``progress``/``matte``
        (all checked before any frame is rendered), WebM without a VP9 encoder, no frames, frames of
        different sizes, an encoder failure. No file is left behind for a GIF, APNG, MP4 or WebM that
        failed.
    """
    kind, target = check_animation_args(path, fps, size, matte, backend)
    done = _progress_callback(progress)
    stream = _frames(frames)
    first = next(stream)
    dims = frame_pixels(kind, first, size)
    base = pixel_size(first, size)

    def images() -> Iterator[NDArray[np.uint8]]:
        for i, frame in enumerate(chain([first], stream)):
            if i and pixel_size(frame, size) != base:
                got = pixel_size(frame, size)
                raise RenderError(f"frames[{i}]: {frame.width} x {frame.height} canvas gives {got[0]} x {got[1]} "
                                  f"pixels; frames[0] gave {base[0]} x {base[1]}")
            yield render_for(kind, frame, dims[0], dims[1], matte=matte, transparent=transparent, backend=backend)

    return write_images(images(), target if kind != "png-folder" else f"{target}{os.sep}", fps, done,
                        transparent=transparent, opaque=not transparent and _opaque(first), matte=matte)
