"""How fast the editor page answers on the imported Rivers alien, measured in real headless Chromium and printed.

The numbers are printed as a table (``pytest -s`` shows it) and written to ``build/editor-speed.txt``; they are
not asserted, as they depend on the machine. Targets (the editor's issue): browsing the view grid at 30
pictures a second or more, at most 30 ms (p95) from a view change to its picture, and at most 20 ms (p95)
for a handle drag to be redrawn. What is asserted is that the measurements were made: the drag browsed
views, the last view's picture is the one shown, and the handle drag was committed.

The page keeps its timings as User Timing entries (``static/timing.js``). Skipped when the Rivers test data
or the browser is missing.
"""

from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from types import SimpleNamespace

import pytest
from browser_support import browser, page  # noqa: F401  (fixtures)

from twofold.evaluate.pose import evaluator_for
from twofold.io.jsonfile import load, save

ALIEN = Path(os.environ.get("TWOFOLD_SHARED", Path(__file__).resolve().parents[3] / "shared")) / "rivers" / "alien.xml"
REPORT = Path(__file__).resolve().parents[2] / "build" / "editor-speed.txt"
#: the pointer's rate while dragging: a mouse reports about 60 times a second
MOVE_INTERVAL_S = 1 / 60

pytestmark = pytest.mark.skipif(not ALIEN.exists(), reason="the Rivers alien.xml test data is not beside the project")


@pytest.fixture
def model_file(tmp_path: Path) -> Path:
    from twofold.io.rivers import import_rivers

    path = tmp_path / "alien.json"
    save(import_rivers(ALIEN).model, path)
    return path


#: the editor in a process of its own, as `twofold edit` runs it (in the tests' process it would share
#: the interpreter with the browser's driver); it prints its URL, then serves until it is stopped
SERVE = ("import sys; from twofold.editor.server import prepare_editor; "
         "e = prepare_editor(sys.argv[1], autosave_delay_s=0.2); print(e.url, flush=True); e.run()")


@pytest.fixture
def server(model_file: Path) -> Iterator[SimpleNamespace]:
    proc = subprocess.Popen([sys.executable, "-c", SERVE, str(model_file)], stdout=subprocess.PIPE, text=True)
    try:
        url = proc.stdout.readline().strip()  # type: ignore[union-attr]
        assert url.startswith("http://"), "the editor did not start"
        yield SimpleNamespace(url=url)
    finally:
        proc.terminate()
        proc.wait(10)


def server_pose_times(model_file: Path, views: list[tuple[float, float]]) -> list[float]:
    """What /api/pose does for each view, timed here in milliseconds: pose (with the last frame) and SVG."""
    from twofold.render.svg import frame_to_svg

    ev = evaluator_for(load(model_file))
    out, previous = [], None
    for yaw, pitch in views:
        t = time.perf_counter()
        previous = ev.pose(yaw, pitch, 0.0, 0.0, previous=previous)
        frame_to_svg(previous)
        out.append((time.perf_counter() - t) * 1000)
    return out


def p95(values: list[float]) -> float:
    return statistics.quantiles(values, n=20, method="inclusive")[-1] if len(values) > 1 else values[0]


def paced(points: list[tuple[float, float]], move) -> float:  # noqa: ANN001
    """Move through ``points`` at the mouse's rate; the seconds it took."""
    start = time.perf_counter()
    for k, (x, y) in enumerate(points):
        move(x, y)
        delay = start + (k + 1) * MOVE_INTERVAL_S - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
    return time.perf_counter() - start


def entries(pg: object, name: str, since: float) -> list[dict]:
    return pg.evaluate(  # type: ignore[attr-defined]
        "([name, since]) => performance.getEntriesByName(name).filter((e) => e.startTime >= since)"
        ".map((e) => ({start: e.startTime, duration: e.duration}))", [name, since])


def test_speed_of_browsing_views_and_dragging_a_handle_on_the_alien(page: tuple[object, list[str]],
                                                                   model_file: Path) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    strokes = pg.locator("#strokes li").count()

    # the view grid's own units: one per degree, yaw across from x = 38, pitch down from y = 14
    box = pg.locator("#viewgrid svg.viewgrid").bounding_box()
    vb = [float(v) for v in pg.locator("#viewgrid svg.viewgrid").get_attribute("viewBox").split()]
    k = min(box["width"] / vb[2], box["height"] / vb[3])
    gx = box["x"] + (box["width"] - k * vb[2]) / 2
    gy = box["y"] + (box["height"] - k * vb[3]) / 2

    def grid(yaw: float, pitch: float) -> tuple[float, float]:
        return gx + k * (38 + yaw + 180), gy + k * (14 + pitch + 90)

    # a drag across the grid: yaw once round while the pitch swings ±60°, at a mouse's rate
    n = 240
    route = [(-180 + 360 * i / n, 60 * math.sin(2 * math.pi * i / n)) for i in range(n + 1)]
    path = [grid(*v) for v in route]
    pg.mouse.move(*path[0])
    pg.mouse.down()
    t0 = pg.evaluate("performance.now()")
    seconds = paced(path[1:], pg.mouse.move)
    t1 = pg.evaluate("performance.now()")
    pg.mouse.up()
    # the last view's picture is shown in the end
    pg.wait_for_function("() => document.querySelector('#picture').dataset.yaw === '180'")
    pictures = [e for e in entries(pg, "twofold:picture", t0) if e["start"] <= t1]
    views = [e["duration"] for e in entries(pg, "twofold:view", t0)]
    fetches = [e["duration"] for e in entries(pg, "twofold:pose-fetch", t0)]
    draws = [e["duration"] for e in entries(pg, "twofold:pose-draw", t0)]
    assert len(views) >= n // 2 and len(pictures) > 10
    fps = len(pictures) / ((t1 - t0) / 1000)

    # a handle drag: the selected stroke's first handle, round a small circle at a mouse's rate, then released
    pg.locator("#strokes li").first.click()
    pg.wait_for_selector("#handles .handle")
    hb = pg.locator('#handles .handle[data-index="0"]').bounding_box()
    hx, hy = hb["x"] + hb["width"] / 2, hb["y"] + hb["height"] / 2
    pg.mouse.move(hx, hy)
    pg.mouse.down()
    h0 = pg.evaluate("performance.now()")
    paced([(hx + 15 * math.sin(2 * math.pi * i / 120), hy + 15 * (1 - math.cos(2 * math.pi * i / 120)) + i / 10)
           for i in range(1, 121)], pg.mouse.move)
    pg.wait_for_timeout(100)
    handles = [e["duration"] for e in entries(pg, "twofold:handle", h0)]
    revision = int(pg.locator("#picture").get_attribute("data-revision"))
    r0 = time.perf_counter()
    pg.mouse.up()
    pg.wait_for_selector(f'#picture[data-revision="{revision + 1}"]', timeout=60_000)
    release_ms = (time.perf_counter() - r0) * 1000
    assert len(handles) >= 60
    # the server's part of a pose, on the same machine now (the page's server is a process of its own)
    served = server_pose_times(model_file, route)

    rows = [
        ("grid drag: pointer moves per second (the input)", f"{(len(path) - 1) / seconds:.1f}", "60 asked"),
        ("grid drag: pictures per second", f"{fps:.1f}", ">= 30"),
        ("view change -> its picture, p95 (ms)", f"{p95(views):.1f}", "<= 30"),
        ("view change -> its picture, median (ms)", f"{statistics.median(views):.1f}", ""),
        ("  pose request (server + transfer), p95 (ms)", f"{p95(fetches):.1f}", ""),
        ("    of which posing and SVG writing, p95 (ms)", f"{p95(served):.1f}", ""),
        ("  SVG parse and replace, p95 (ms)", f"{p95(draws):.1f}", ""),
        ("handle drag redraw, p95 (ms)", f"{p95(handles):.1f}", "<= 20"),
        ("handle release -> committed picture (ms)", f"{release_ms:.0f}", "(commit + recompile)"),
    ]
    title = (f"editor speed on the imported alien ({strokes} strokes), headless Chromium: "
             f"{len(path) - 1} moves over {seconds:.1f} s, {len(pictures)} pictures; {len(handles)} handle moves")
    width = max(len(r[0]) for r in rows)
    table = "\n".join([title] + [f"{a:<{width}}  {b:>8}  {c}" for a, b, c in rows])
    print("\n" + table)
    REPORT.parent.mkdir(exist_ok=True)
    REPORT.write_text(table + "\n", "utf-8")
    assert errors == []
