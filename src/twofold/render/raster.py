"""Raster output of a `Frame`: RGBA arrays and PNG files.

Two backends draw the same frame:

- ``skia`` (skia-python), the primary one: antialiased cubic paths, fill then stroke with round joins
  and caps, drawn on a surface cached per pixel size and thread.
- ``resvg`` (resvg-py), which renders `frame_to_svg`'s document. It is used when skia cannot be
  imported (skia-python needs the system's libEGL/libGL), with a warning once per process, or when
  asked for.

The backend is chosen by the ``backend`` argument, else the ``TWOFOLD_RASTER`` environment variable
(``skia``, ``resvg`` or ``auto``), else ``auto``. Asking for ``skia`` where it cannot be imported is an
error, not a fallback.
"""

from __future__ import annotations

import io
import os
import struct
import threading
import warnings
import zlib
from types import ModuleType
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from twofold.errors import RenderError
from twofold.frame import Drawable, Frame
from twofold.io.atomic import check_output_folder, write_bytes_atomic
from twofold.render.color import RGBA, paint_color, resolve_style
from twofold.render.svg import check_clip, check_points, pixel_size, svg_document

__all__ = ["BACKENDS", "ENV_VAR", "backend_name", "encode_png", "frame_png", "png_bytes", "rasterize", "render_rgba",
           "rgb_of", "write_png"]

BackendName = Literal["skia", "resvg"]
BACKENDS: tuple[str, ...] = ("skia", "resvg")
ENV_VAR = "TWOFOLD_RASTER"

_skia: ModuleType | None = None
_skia_error: str | None = None
_skia_tried = False
_fallback_warned = False
_lock = threading.Lock()
_local = threading.local()
_MAX_SURFACES = 8  # per thread: a few output sizes at a time (frames, thumbnails, sheet cells)


def _import_skia() -> ModuleType | None:
    global _skia, _skia_error, _skia_tried
    with _lock:
        if not _skia_tried:
            _skia_tried = True
            try:
                import skia
            except ImportError as exc:  # a missing libEGL/libGL surfaces here, from the extension's loader
                _skia_error = f"{type(exc).__name__}: {exc}"
            else:
                _skia = skia
    return _skia


def backend_name(backend: str | None = None) -> BackendName:
    """The raster backend that a call with ``backend`` uses: ``"skia"`` or ``"resvg"``.

    Parameters
    ----------
    backend : {"skia", "resvg", "auto"}, optional
        ``None`` reads ``TWOFOLD_RASTER`` (unset or empty means ``"auto"``). ``"auto"`` is skia when it
        imports, else resvg with a `RuntimeWarning` the first time in the process.

    Raises
    ------
    RenderError
        An unknown name, or ``"skia"`` asked for where skia-python cannot be imported.
    """
    global _fallback_warned
    source = "backend"
    if backend is None:
        backend = os.environ.get(ENV_VAR, "").strip().lower() or "auto"
        source = ENV_VAR
    if backend not in ("auto", *BACKENDS):
        raise RenderError(f"{source} {backend!r}: expected one of 'auto', 'skia', 'resvg'")
    if backend == "resvg":
        return "resvg"
    if _import_skia() is not None:
        return "skia"
    if backend == "skia":
        raise RenderError(f"{source} 'skia': skia-python cannot be imported ({_skia_error})")
    if not _fallback_warned:
        _fallback_warned = True
        warnings.warn(f"twofold: skia-python cannot be imported ({_skia_error}); rasterising with resvg",
                      RuntimeWarning, stacklevel=3)
    return "resvg"


# ---------------------------------------------------------------------------------------------- skia


def _skia_target(skia: Any, width: int, height: int) -> tuple[Any, Any, Any]:
    """(surface, canvas, straight-RGBA read info) for this thread and size, made once."""
    cache: dict[tuple[int, int], tuple[Any, Any, Any]] | None = getattr(_local, "surfaces", None)
    if cache is None:
        cache = _local.surfaces = {}
    hit = cache.get((width, height))
    if hit is None:
        if len(cache) >= _MAX_SURFACES:
            cache.clear()
        # the native (N32) order draws measurably faster than RGBA; readPixels swizzles once at the end
        info = skia.ImageInfo.Make(width, height, skia.kN32_ColorType, skia.kPremul_AlphaType)
        surface = skia.Surface.MakeRaster(info)
        if surface is None:
            raise RenderError(f"skia could not allocate a {width} x {height} surface")
        read_info = skia.ImageInfo.Make(width, height, skia.kRGBA_8888_ColorType, skia.kUnpremul_AlphaType)
        hit = cache[(width, height)] = (surface, surface.getCanvas(), read_info)
    return hit


def _skia_path(Path: Any, parts: list[list[float]], closed: bool, evenodd: bool, skia: Any) -> Any:
    """A skia path of flattened Bézier control polygons (Drawable layout), one subpath each."""
    path = Path()
    if evenodd:
        path.setFillType(skia.PathFillType.kEvenOdd)
    for flat in parts:
        path.moveTo(flat[0], flat[1])
        end = len(flat) - 4 if closed else len(flat)
        for i in range(2, end, 6):
            path.cubicTo(flat[i], flat[i + 1], flat[i + 2], flat[i + 3], flat[i + 4], flat[i + 5])
        if closed:
            path.cubicTo(flat[-4], flat[-3], flat[-2], flat[-1], flat[0], flat[1])
            path.close()
    return path


def _clip_path(d: Drawable, skia: Any) -> Any:
    """The skia path of a drawable's clip: its rings as polygons, even–odd."""
    path = skia.Path()
    path.setFillType(skia.PathFillType.kEvenOdd)
    for ring in check_clip(d):
        path.addPoly([skia.Point(x, y) for x, y in ring], True)
    return path


def _render_skia(frame: Frame, width: int, height: int, matte: RGBA | None) -> NDArray[np.uint8]:
    skia: Any = _skia
    surface, canvas, read_info = _skia_target(skia, width, height)
    canvas.clear(skia.Color4f(*matte) if matte is not None else skia.Color4f(0.0, 0.0, 0.0, 0.0))
    background = _background(frame)
    if background is not None and background[3] > 0.0:
        canvas.drawColor(skia.Color4f(*background), skia.BlendMode.kSrcOver)
    fill_paint = skia.Paint(AntiAlias=True, Style=skia.Paint.kFill_Style)
    stroke_paint = skia.Paint(AntiAlias=True, Style=skia.Paint.kStroke_Style,
                              StrokeJoin=skia.Paint.kRound_Join, StrokeCap=skia.Paint.kRound_Cap)
    Color4f, Path = skia.Color4f, skia.Path
    resolved_by_id: dict[int, Any] = {}
    canvas.save()
    try:
        canvas.scale(width / frame.width, height / frame.height)
        clipped: object = None  # the clip set on the canvas now (drawables in a run share it)
        for d in frame.drawables:
            if d.clip is not clipped:
                if clipped is not None:
                    canvas.restore()
                    clipped = None
                if d.clip:
                    canvas.save()
                    canvas.clipPath(_clip_path(d, skia), skia.ClipOp.kIntersect, True)
                    clipped = d.clip
            parts = [check_points(d)] if not d.subpaths else [
                check_points(Drawable(d.stroke_id, part, d.closed, d.style, d.depth)) for part in d.parts()]
            st = resolved_by_id.get(id(d.style))
            if st is None:
                st = resolved_by_id[id(d.style)] = resolve_style(d.style, f"stroke {d.stroke_id!r}")
            fill, stroke, opacity = st.fill, st.stroke, st.opacity
            if opacity <= 0.0 or (fill is None and stroke is None):
                continue
            path = _skia_path(Path, parts, d.closed, d.fill_rule == "evenodd", skia)
            line = None
            if d.line_outline is not None and stroke is not None:
                rings = Drawable(d.stroke_id, d.line_outline, True, d.style, d.depth, subpaths=d.line_subpaths)
                line = _skia_path(Path, [check_points(Drawable(d.stroke_id, r, True, d.style, d.depth))
                                         for r in rings.parts()], True, True, skia)
            # SVG's `opacity` is group opacity: where fill and stroke overlap, the stroke must not show
            # the fill through it, so both go through one layer; otherwise alpha alone is exact.
            layer = opacity < 1.0 and fill is not None and stroke is not None
            alpha = 1.0 if layer else opacity
            if layer:
                canvas.saveLayerAlpha(None, round(opacity * 255))
            if fill is not None:
                fill_paint.setColor4f(Color4f(fill[0], fill[1], fill[2], fill[3] * alpha))
                canvas.drawPath(path, fill_paint)
            if line is not None and stroke is not None:  # a line of varying width is its filled outline
                fill_paint.setColor4f(Color4f(stroke[0], stroke[1], stroke[2], stroke[3] * alpha))
                canvas.drawPath(line, fill_paint)
            elif stroke is not None:
                stroke_paint.setColor4f(Color4f(stroke[0], stroke[1], stroke[2], stroke[3] * alpha))
                stroke_paint.setStrokeWidth(st.stroke_width)
                canvas.drawPath(path, stroke_paint)
            if layer:
                canvas.restore()
    finally:
        canvas.restoreToCount(1)
    out = np.empty((height, width, 4), dtype=np.uint8)
    if not surface.readPixels(read_info, out, width * 4):
        raise RenderError(f"skia could not read back the {width} x {height} surface")
    return out


# --------------------------------------------------------------------------------------------- resvg


def _render_resvg(frame: Frame, width: int, height: int, matte: RGBA | None) -> NDArray[np.uint8]:
    import resvg_py
    from PIL import Image

    document = svg_document(frame, str(width), str(height), stretch=True)
    matte_css = None
    if matte is not None:
        matte_css = f"rgba({round(matte[0] * 255)}, {round(matte[1] * 255)}, {round(matte[2] * 255)}, {matte[3]})"
    try:
        png = resvg_py.svg_to_bytes(svg_string=document, background=matte_css)
    except ValueError as exc:
        raise RenderError(f"resvg could not render the frame ({width} x {height}): {exc}") from None
    with Image.open(io.BytesIO(bytes(png))) as im:
        out = np.asarray(im.convert("RGBA"))
    if out.shape[:2] != (height, width):
        raise RenderError(f"resvg rendered {out.shape[1]} x {out.shape[0]}, expected {width} x {height}")
    return out


# ---------------------------------------------------------------------------------------------- API


def _background(frame: Frame) -> RGBA | None:
    try:
        return paint_color(frame.background)
    except RenderError as exc:
        raise RenderError(f"frame background: {exc}") from None


def render_rgba(frame: Frame, width: int, height: int, matte: str | None = None,
                backend: str | None = None) -> NDArray[np.uint8]:
    """Rasterise ``frame`` stretched onto exactly ``width`` x ``height`` pixels.

    The lower-level call behind `rasterize`, for writers that need a fixed pixel size (even sizes for
    video, sheet cells). ``matte`` is a CSS colour painted under everything (for formats without
    alpha); ``None`` leaves uncovered pixels transparent.

    Returns
    -------
    (height, width, 4) uint8
        Straight (not premultiplied) RGBA, a new array.
    """
    for name, value in (("width", width), ("height", height)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise RenderError(f"{name} {value!r}: expected a positive integer number of pixels")
    pixel_size(frame, None)  # checks the canvas
    matte_rgba = None
    if matte is not None:
        try:
            matte_rgba = paint_color(matte)
        except RenderError as exc:
            raise RenderError(f"matte: {exc}") from None
    if backend_name(backend) == "skia":
        return _render_skia(frame, width, height, matte_rgba)
    return _render_resvg(frame, width, height, matte_rgba)


def rasterize(frame: Frame, size: int = 512, backend: str | None = None) -> NDArray[np.uint8]:
    """``frame`` as pixels whose longer side is ``size``, aspect kept.

    Parameters
    ----------
    frame : Frame
    size : int
        Pixels of the longer side.
    backend : {"skia", "resvg", "auto"}, optional
        See `backend_name`.

    Returns
    -------
    (H, W, 4) uint8
        Straight RGBA; pixels no drawable or background covers are (0, 0, 0, 0).
    """
    width, height = pixel_size(frame, size)
    return render_rgba(frame, width, height, backend=backend)


def _png_chunk(tag: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(data, zlib.crc32(tag)))


def encode_png(pixels: NDArray[np.uint8]) -> bytes:
    """PNG bytes of an (H, W, 3) RGB or (H, W, 4) RGBA uint8 image, tuned for flat cartoon images.

    Every row uses PNG's "Sub" filter (flat areas become runs of zeros) and zlib's run-length strategy.
    Measured at 512² on a 32-drawable frame (RGBA): ~4 ms, against ~7 ms for Pillow at compress_level=1
    (which tries every filter on every row) and 10-15 ms for skia's encoder, at about the same size.
    """
    if pixels.dtype != np.uint8 or pixels.ndim != 3 or pixels.shape[2] not in (3, 4):
        raise RenderError(f"PNG pixels: expected (H, W, 3|4) uint8, found {pixels.shape} {pixels.dtype}")
    height, width, channels = pixels.shape
    if height < 1 or width < 1:
        raise RenderError(f"PNG pixels: empty image {width} x {height}")
    rows = np.ascontiguousarray(pixels).reshape(height, width * channels)
    filtered = np.empty((height, width * channels + 1), dtype=np.uint8)
    filtered[:, 0] = 1  # filter type Sub
    filtered[:, 1:channels + 1] = rows[:, :channels]
    np.subtract(rows[:, channels:], rows[:, :-channels], out=filtered[:, channels + 1:])
    compressor = zlib.compressobj(1, zlib.DEFLATED, 15, 9, zlib.Z_RLE)
    data = compressor.compress(filtered.data) + compressor.flush()
    header = struct.pack(">IIBBBBB", width, height, 8, 6 if channels == 4 else 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + _png_chunk(b"IHDR", header) + _png_chunk(b"IDAT", data) + _png_chunk(b"IEND", b"")


def png_bytes(frame: Frame, size: int = 512, backend: str | None = None) -> bytes:
    """`rasterize` then `encode_png`; an opaque background gives an RGB PNG, else RGBA."""
    return frame_png(frame, rasterize(frame, size=size, backend=backend))


def frame_png(frame: Frame, rgba: NDArray[np.uint8]) -> bytes:
    """PNG bytes of ``rgba``, rendered from ``frame``: RGB when the frame's background is opaque, else RGBA."""
    background = _background(frame)
    if background is not None and background[3] >= 1.0:
        return encode_png(rgb_of(rgba))
    return encode_png(rgba)


def rgb_of(rgba: NDArray[np.uint8]) -> NDArray[np.uint8]:
    """The (H, W, 3) colour channels of an (H, W, 4) image as a new contiguous array (alpha dropped)."""
    from PIL import Image

    height, width = rgba.shape[:2]
    # Pillow's packer is ~4x faster than numpy's strided copy of three channels out of four
    image = Image.frombuffer("RGBA", (width, height), np.ascontiguousarray(rgba), "raw", "RGBA", 0, 1)
    return np.frombuffer(image.tobytes("raw", "RGB"), dtype=np.uint8).reshape(height, width, 3)


def write_png(frame: Frame, path: str | os.PathLike[str], size: int = 512, backend: str | None = None) -> None:
    """Write ``frame`` to ``path`` as a PNG whose longer side is ``size`` pixels, atomically.

    The PNG is RGB when the frame's background is opaque, RGBA otherwise.

    Raises
    ------
    RenderError
        A missing output folder (checked before rendering), or anything `rasterize` rejects.
    """
    check_output_folder(path)
    write_bytes_atomic(path, png_bytes(frame, size=size, backend=backend))

