"""twofold benchmarks: prints a table of medians. Run with `make bench`.

Targets on a 2-core machine (issue: core): ≥ 10,000 poses/s for 32 strokes; SVG ≥ 2,000 frames/s; PNG 512²
≥ 100 frames/s; a 120-frame MP4 turntable in ≤ 3 s; a 1,000-stroke pose in ≤ 10 ms.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from synthetic import biped_model, blob_model  # noqa: E402
from timing import median_seconds  # noqa: E402

from twofold.evaluate.pose import evaluator_for  # noqa: E402
from twofold.render.raster import png_bytes  # noqa: E402
from twofold.render.video import write_animation  # noqa: E402
from twofold.turntable import turntable  # noqa: E402


def main() -> None:
    rows: list[tuple[str, str, str, str]] = []
    m32 = blob_model(32)
    ev = evaluator_for(m32)
    yaws = iter(range(10**9))

    def pose() -> object:
        return ev.pose(next(yaws) * 0.37 % 360 - 180, 10.0)

    t = median_seconds(pose, 2000)
    rows.append(("pose, 32 strokes", f"{1 / t:,.0f} poses/s", "≥ 10,000 poses/s", "ok" if 1 / t >= 10_000 else "MISS"))

    frame = ev.pose(30.0, 10.0)
    _ = frame.drawables
    t = median_seconds(frame.to_svg, 500)
    rows.append(("SVG, 32 strokes", f"{1 / t:,.0f} frames/s", "≥ 2,000 frames/s", "ok" if 1 / t >= 2000 else "MISS"))
    t_ps = median_seconds(lambda: pose().to_svg(), 500)
    rows.append(("pose + SVG, 32 strokes", f"{1 / t_ps:,.0f} frames/s", "", ""))

    t = median_seconds(lambda: png_bytes(frame, 512), 30, repeat=5)
    rows.append(("PNG 512², 32 strokes", f"{1 / t:,.0f} frames/s", "≥ 100 frames/s", "ok" if 1 / t >= 100 else "MISS"))
    t = median_seconds(lambda: png_bytes(frame, 512, backend="resvg"), 10, repeat=3)
    rows.append(("PNG 512², resvg fallback", f"{1 / t:,.0f} frames/s", "", ""))

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "spin.mp4"

        def mp4() -> object:
            write_animation(turntable(m32, 120, 10.0), out, fps=24, size=512)
            return None

        t = median_seconds(mp4, 1, repeat=3)
    rows.append(("MP4 turntable, 120 frames 512²", f"{t:.2f} s", "≤ 3 s", "ok" if t <= 3 else "MISS"))

    for n in (10, 100, 1000):
        evn = evaluator_for(blob_model(n, seed=n))
        t = median_seconds(lambda evn=evn: evn.pose(33.0, 10.0), 200 if n < 1000 else 50)
        target = "≤ 10 ms" if n == 1000 else ""
        verdict = ("ok" if t <= 0.010 else "MISS") if n == 1000 else ""
        rows.append((f"pose, {n:,} strokes", f"{t * 1e3:.3f} ms", target, verdict))

    bm = biped_model()
    bev = evaluator_for(bm)
    times = iter(range(10**9))
    t = median_seconds(lambda: bev.pose(next(yaws) * 0.37 % 360 - 180, 10.0, time=(next(times) % 100) / 100), 500)
    rows.append((f"pose, {len(bm.skeleton.bones)}-bone character, {len(bm.strokes)} strokes", f"{1 / t:,.0f} poses/s",
                 "≥ 1,000 poses/s", "ok" if 1 / t >= 1000 else "MISS"))

    alien = Path(__file__).resolve().parents[2] / "shared" / "rivers" / "alien.xml"
    if alien.exists():
        from twofold.io.rivers import import_rivers

        am = import_rivers(alien).model
        aev = evaluator_for(am)
        previous = [None]

        def alien_pose() -> object:
            previous[0] = aev.pose(next(yaws) * 0.37 % 360 - 180, 10.0, previous=previous[0])
            return previous[0].drawables  # Booleans are evaluated when the drawables are read

        t = median_seconds(alien_pose, 300)
        rows.append((f"alien pose + drawables ({sum(1 for s in am.strokes if s.boolean)} Booleans, "
                     f"{len(am.constraints)} constraints)", f"{1 / t:,.0f} poses/s", "≥ 1,000 poses/s",
                     "ok" if 1 / t >= 1000 else "MISS"))
    else:
        rows.append(("alien pose (the Rivers alien.xml is not beside the project)", "skipped", "", ""))

    widths = [max(len(r[i]) for r in rows + [("benchmark", "median", "target", "")]) for i in range(4)]
    header = ("benchmark", "median", "target", "")
    print("  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)))
    print("  ".join("-" * w for w in widths))
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)))


if __name__ == "__main__":
    main()
