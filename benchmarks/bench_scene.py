"""Scene benchmark: a 240-frame scene of three objects rendered to MP4 at 512². Target: ≤ 10 s.

    python benchmarks/bench_scene.py [--repeat N]

The scene is the bundled house, head and rocket side by side, a perspective camera sweeping across and
up in front of them over 10 s at 24 fps, each object turning. Prints the median wall time of writing
the MP4 (posing, placing, rasterising and encoding every frame), and the time of the frames alone.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

from twofold.scene import loads_scene, render_scene_frames, write_scene

TARGET_S = 10.0

SCENE = {
    "format": "twofold-scene",
    "version": 1,
    "output": {"width": 512, "height": 512, "background": "#d6ecf7", "fps": 24},
    "duration": 10,
    "camera": {
        "projection": "perspective",
        "fov": 45,
        "position": {"interpolation": "smooth", "keys": [
            {"time": 0, "value": [-700, -60, 900], "easing": "in"},
            {"time": 5, "value": [0, -420, 1000]},
            {"time": 10, "value": [600, -40, 900]}]},
        "look_at": [0, 0, 0],
    },
    "objects": [
        {"id": "house", "model": "house", "position": [-330, 20, 0], "scale": 0.9,
         "orientation": {"keys": [{"time": 0, "value": [50, 0, 0]}, {"time": 10, "value": [80, 0, 0]}]}},
        {"id": "head", "model": "head", "position": [0, 0, -150], "scale": 0.7,
         "orientation": {"keys": [{"time": 0, "value": [-30, 0, 0]}, {"time": 10, "value": [330, 0, 0]}]}},
        {"id": "rocket", "model": "rocket", "position": [330, -20, 60], "scale": 0.9,
         "orientation": {"interpolation": "smooth", "keys": [
             {"time": 0, "value": [0, 0, 0]}, {"time": 5, "value": [180, 10, 0]}, {"time": 10, "value": [360, 0, 0]}]}},
    ],
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs to take the median of (default: 3)")
    args = ap.parse_args(argv)
    scene = loads_scene(json.dumps(SCENE))
    n = scene.frame_count()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "scene.mp4"
        write_scene(scene, out)  # warm: evaluators, fonts, ffmpeg
        runs = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            written = write_scene(scene, out)
            runs.append(time.perf_counter() - t0)
        assert written == n == 240
    t0 = time.perf_counter()
    for frame in render_scene_frames(scene):
        _ = frame.drawables
    frames_only = time.perf_counter() - t0
    median = statistics.median(runs)
    verdict = "ok" if median <= TARGET_S else "MISS"
    print(f"scene: {n} frames, 3 objects, MP4 512²: median {median:.2f} s over {args.repeat} runs "
          f"(target ≤ {TARGET_S:g} s: {verdict}); frames alone {frames_only:.2f} s ({n / frames_only:,.0f} frames/s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
