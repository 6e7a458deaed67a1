"""Render benchmark: median timings of SVG, raster, PNG and MP4 output for a synthetic cartoon frame.

The frame has 32 drawables of 12–40 control points (smooth wobbly blobs, half closed, half open, with
fills and 2 px strokes) on a 512² canvas. Run: ``.venv/bin/python benchmarks/bench_render.py``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from twofold.frame import Drawable, Frame
from twofold.model.core import Style
from twofold.render.raster import backend_name, png_bytes, rasterize
from twofold.render.svg import frame_to_svg
from twofold.render.video import write_animation

N_DRAWABLES = 32
SIZE = 512
MP4_FRAMES = 120


def blob(rng: np.random.Generator, centre: np.ndarray, radius: float, k: int, closed: bool) -> np.ndarray:
    """A smooth wobbly loop of ``k`` cubic segments: 3k points closed, 3k + 1 open."""
    t = np.linspace(0, 2 * np.pi, k, endpoint=False)
    r = radius * (1 + 0.15 * rng.standard_normal(k))
    p = centre + np.c_[np.cos(t), np.sin(t)] * r[:, None]
    tangent = np.c_[-np.sin(t), np.cos(t)] * r[:, None] * 4 / 3 * np.tan(np.pi / (2 * k))
    pts = [q for i in range(k) for q in (p[i], p[i] + tangent[i], p[(i + 1) % k] - tangent[(i + 1) % k])]
    if not closed:
        pts.append(p[0])
    return np.array(pts)


def synthetic_frame(seed: int = 0, shift: tuple[float, float] = (0.0, 0.0)) -> Frame:
    rng = np.random.default_rng(seed)
    drawables = []
    for i in range(N_DRAWABLES):
        closed = i % 2 == 0
        k = int(rng.integers(4, 14))
        pts = blob(rng, rng.uniform(100, 412, 2) + shift, float(rng.uniform(20, 80)), k, closed)
        fill = "#%02x%02x%02x" % tuple(int(c) for c in rng.integers(0, 256, 3)) if closed else None
        drawables.append(Drawable(f"stroke-{i}", pts, closed, Style(fill=fill, stroke="#1a1a1a", stroke_width=2.0),
                                  float(i)))
    return Frame(float(SIZE), float(SIZE), "#ffffff", tuple(drawables))


def median_seconds(fn: Callable[[], object], repeat: int, warmup: int = 3) -> float:
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def turntable_frames(n: int) -> Iterator[Frame]:
    for i in range(n):
        a = 2 * np.pi * i / n
        yield synthetic_frame(0, (30 * np.cos(a), 30 * np.sin(a)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args()
    repeat = 3 if args.quick else 1
    frame = synthetic_frame()
    points = [len(d.points) for d in frame.drawables]
    print(f"frame: {len(points)} drawables, {min(points)}–{max(points)} points (mean {np.mean(points):.1f}); "
          f"raster backend: {backend_name()}")
    rows: list[tuple[str, str]] = []

    t = median_seconds(lambda: frame_to_svg(frame), 300 * repeat if args.quick else 2000)
    rows.append(("SVG frame_to_svg", f"{1 / t:8.0f} frames/s  ({t * 1e6:.0f} µs)"))
    t = median_seconds(lambda: rasterize(frame, SIZE), 30 if args.quick else 200)
    rows.append((f"rasterize {SIZE}² (skia)", f"{1 / t:8.0f} frames/s  ({t * 1e3:.2f} ms)"))
    t = median_seconds(lambda: png_bytes(frame, SIZE), 30 if args.quick else 200)
    rows.append((f"PNG {SIZE}² rasterise+encode", f"{1 / t:8.0f} frames/s  ({t * 1e3:.2f} ms)"))
    t = median_seconds(lambda: png_bytes(frame, SIZE, backend="resvg"), 5 if args.quick else 30, warmup=1)
    rows.append((f"PNG {SIZE}² via resvg fallback", f"{1 / t:8.0f} frames/s  ({t * 1e3:.2f} ms)"))
    # frames are made up front: making them is the evaluator's time, not the renderer's
    frames = list(turntable_frames(MP4_FRAMES))
    with tempfile.TemporaryDirectory() as tmp:
        target = Path(tmp) / "bench.mp4"
        t = median_seconds(lambda: write_animation(iter(frames), target, fps=24, size=SIZE),
                           1 if args.quick else 3, warmup=1)
        rows.append((f"MP4 {MP4_FRAMES} frames {SIZE}² total", f"{t:8.2f} s  ({MP4_FRAMES / t:.0f} frames/s)"))
        t = median_seconds(lambda: write_animation(iter(frames), f"{tmp}/frames/", size=SIZE),
                           1 if args.quick else 3, warmup=1)
        rows.append((f"PNG folder {MP4_FRAMES} frames total", f"{t:8.2f} s  ({MP4_FRAMES / t:.0f} frames/s)"))
    width = max(len(name) for name, _ in rows)
    print(f"{'benchmark':<{width}}  median")
    for name, value in rows:
        print(f"{name:<{width}}  {value}")


if __name__ == "__main__":
    main()
