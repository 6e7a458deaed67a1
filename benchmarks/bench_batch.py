"""Batch benchmark: a 360-frame turntable at 512² rendered by `twofold batch` with 1 and 2 processes.

    python benchmarks/bench_batch.py [--repeat N] [--frames N] [--output mp4|apng|folder]

The bundled head turns once at pitch 10°; its frames are posed here, rasterised in chunks by the
processes and encoded in order into an MP4 (by default) in this process. Prints, for each process
count, the median wall time over the runs and the frames per second, then the scaling ratio (frames/s
with 2 processes over frames/s with 1). The pool's start-up is inside the timing, as a user sees it.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

from twofold.batch import BatchItem, SETTINGS, run_batch
from twofold.samples import sample_path

SUFFIX = {"mp4": "spin.mp4", "apng": "spin.apng", "folder": "spin" + os.sep}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs to take the median of (default: 3)")
    ap.add_argument("--frames", type=int, default=360, help="frames of the turn (default: 360)")
    ap.add_argument("--output", choices=tuple(SUFFIX), default="mp4", help="what to write (default: mp4)")
    args = ap.parse_args(argv)
    settings = {**SETTINGS["turntable"], "frames": args.frames, "size": 512}
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        item = BatchItem("turntable", str(sample_path("head")), str(Path(tmp) / SUFFIX[args.output]), settings,
                         "bench")
        run_batch([item], workers=1, force=True)  # warm: imports, ffmpeg, the file cache
        for workers in (1, 2):
            runs = []
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                result = run_batch([item], workers=workers, force=True)
                runs.append(time.perf_counter() - t0)
                assert not result.failed and result.done[0][1] == args.frames, result.failed
            rows.append((workers, statistics.median(runs)))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    # other work on the machine takes cores from the pool: the load average says how busy it was
    print(f"batch turntable: {args.frames} frames at 512², {args.output}, median of {args.repeat} runs "
          f"({os.cpu_count()} CPUs, load average {load:.1f})")
    print(f"{'processes':>10} {'seconds':>9} {'frames/s':>9}")
    for workers, seconds in rows:
        print(f"{workers:>10} {seconds:>9.2f} {args.frames / seconds:>9.1f}")
    ratio = rows[0][1] / rows[1][1]
    print(f"scaling 1 → 2 processes: {ratio:.2f}x (2.00x would be perfect)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
