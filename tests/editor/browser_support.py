"""What the editor's browser tests share: the system Chromium, the served editor, a page, small waits.

Importing this module skips the importing test module, with the reason, where Playwright's Python package
or the browser is missing. Nothing here runs ``playwright install``: the browser is the system's.
"""

from __future__ import annotations

import json
import os
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

sync_api = pytest.importorskip("playwright.sync_api", reason="the editor page tests need Playwright's Python package")

CHROMIUM = os.environ.get("TWOFOLD_CHROMIUM", "/usr/bin/chromium")
if not Path(CHROMIUM).exists():
    pytest.skip(f"the editor page tests need Chromium at {CHROMIUM} (apt-get install chromium)",
                allow_module_level=True)

from twofold.editor.server import prepare_editor  # noqa: E402

ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]
#: where screenshots go, to be looked at by a person
SHOTS = Path(os.environ.get("TWOFOLD_SCREENSHOTS", "/tmp"))
VIEWPORT = {"width": 1280, "height": 900}
#: true once the page's status line says the file is saved
SAVED_STATUS = ("() => document.querySelector('#status').textContent.includes('saved')"
                " && !document.querySelector('#status').textContent.includes('unsaved')")


@pytest.fixture
def server(model_file: Path) -> Iterator[object]:
    """The editor of the test module's ``model_file``, served from a thread, autosaving after 0.2 s."""
    editor = prepare_editor(model_file, autosave_delay_s=0.2)
    thread = threading.Thread(target=editor.run, daemon=True)
    thread.start()
    try:
        yield editor
    finally:
        editor.stop()
        thread.join(10)


@pytest.fixture
def browser() -> Iterator[object]:
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
        try:
            yield b
        finally:
            b.close()


@pytest.fixture
def page(browser: object, server: object) -> Iterator[tuple[object, list[str]]]:
    """The editor's page, and the errors its console shows."""
    errors: list[str] = []
    pg = browser.new_page(viewport=VIEWPORT)  # type: ignore[attr-defined]
    pg.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    pg.on("pageerror", lambda e: errors.append(str(e)))
    pg.goto(server.url)  # type: ignore[attr-defined]
    yield pg, errors


def wait_until(predicate, timeout: float = 5.0) -> None:  # noqa: ANN001
    end = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > end:
            pytest.fail(f"not true after {timeout} s")
        time.sleep(0.02)


def on_disk(path: Path) -> dict | None:
    """The JSON in ``path``, or None while it cannot be read (not there yet, or not JSON)."""
    try:
        return json.loads(path.read_text("utf-8"))
    except (OSError, ValueError):
        return None


def draw_stroke(pg: object, shape: list[tuple[float, float]]) -> None:
    """Draw a closed stroke through ``shape`` (canvas pixels) with the pen, finished with Enter."""
    scale, left, top, _, _ = canvas_mapping(pg)
    pg.locator("#new-stroke").click()  # type: ignore[attr-defined]
    pg.wait_for_selector("#canvas.drawing")  # type: ignore[attr-defined]
    for x, y in shape:
        pg.mouse.click(left + scale * x, top + scale * y)  # type: ignore[attr-defined]
    pg.keyboard.press("Enter")  # type: ignore[attr-defined]


def canvas_mapping(pg: object) -> tuple[float, float, float, float, float]:
    """(scale, left, top, canvas width, canvas height): canvas pixel (x, y) is at page (left + scale·x, top + scale·y).

    Worked out here from the picture's box and viewBox (SVG's default xMidYMid meet), not by the page.
    """
    box = pg.locator("#picture").bounding_box()  # type: ignore[attr-defined]
    vb = [float(v) for v in pg.locator("#picture").get_attribute("viewBox").replace(",", " ").split()]  # type: ignore[attr-defined]
    scale = min(box["width"] / vb[2], box["height"] / vb[3])
    left = box["x"] + (box["width"] - scale * vb[2]) / 2 - scale * vb[0]
    top = box["y"] + (box["height"] - scale * vb[3]) / 2 - scale * vb[1]
    return scale, left, top, vb[2], vb[3]


def drag_handle(pg: object, index: int, step: tuple[float, float], moves: int = 5, before_release=None) -> None:  # noqa: ANN001
    """Press on handle ``index`` of the selected stroke, move ``moves`` times by ``step`` pixels, release
    (calling ``before_release()`` first, e.g. for a screenshot mid-drag)."""
    box = pg.locator(f'#handles .handle[data-index="{index}"]').bounding_box()  # type: ignore[attr-defined]
    hx, hy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    mouse = pg.mouse  # type: ignore[attr-defined]
    mouse.move(hx, hy)
    mouse.down()
    for i in range(1, moves + 1):
        mouse.move(hx + step[0] * i, hy + step[1] * i)
    if before_release is not None:
        before_release()
    mouse.up()
