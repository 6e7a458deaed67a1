"""The Bézier pen of the editor page, in real headless Chromium: corners by clicks, smooth points by drags.

Skipped, with the reason, where Playwright's Python package or the browser is missing (see
``browser_support.py``).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from browser_support import SHOTS, browser, canvas_mapping, on_disk, page, server, wait_until  # noqa: F401


@pytest.fixture
def model_file(tmp_path: Path) -> Path:
    return tmp_path / "pen.json"  # a new model


def near(a: list[float], b: tuple[float, float], tol: float = 1.0) -> bool:
    return abs(a[0] - b[0]) <= tol and abs(a[1] - b[1]) <= tol


def test_the_pen_draws_closed_and_open_bezier_strokes(page: tuple[object, list[str]], server: object,
                                                       model_file: Path) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture")
    scale, left, top, width, height = canvas_mapping(pg)

    def at(x: float, y: float) -> tuple[float, float]:
        return left + scale * x, top + scale * y

    def screen(x: float, y: float) -> tuple[float, float]:
        """Canvas pixels to the view's screen space, where keys are stored (the origin at the centre)."""
        return x - width / 2, y - height / 2

    # a closed outline: a corner, a smooth point pulled out by a drag, a corner; a click on the first closes
    pg.locator("#pen").click()
    assert pg.locator("#pen").get_attribute("aria-pressed") == "true"
    pg.wait_for_selector("#canvas.tool")
    pg.mouse.click(*at(150, 150))
    pg.mouse.move(*at(300, 160))
    pg.mouse.down()
    pg.mouse.move(*at(320, 200), steps=4)
    pg.mouse.move(*at(340, 220), steps=4)
    pg.mouse.up()
    pg.mouse.click(*at(220, 300))
    # the curve so far and the smooth point's two handles are drawn while the pen is used
    assert pg.locator("#handles .pen-point").count() == 3
    assert pg.locator("#handles .pen-point.corner").count() == 2
    assert pg.locator("#handles .pen-handle").count() == 2
    assert pg.locator("#handles .pen-curve").count() == 1
    assert "Bézier pen: 3 points" in pg.locator("#selection-info").text_content()
    pg.screenshot(path=str(SHOTS / "twofold-editor-pen.png"))
    pg.mouse.click(*at(151, 151))  # near the first point: closes
    pg.wait_for_selector('#picture[data-revision="1"]')
    assert pg.locator("#pen").get_attribute("aria-pressed") == "false"
    doc = server.app.state.session.snapshot().document  # type: ignore[attr-defined]
    [stroke] = doc["strokes"]
    assert (stroke["curve"], stroke["closed"]) == ("bezier", True)
    points = stroke["keys"][0]["points"]
    # P0, then (C1, C2, P) per segment, the last segment back to P0: A, A, B-in, B, B-out, C, C, C, A
    a, b, c, d = screen(150, 150), screen(300, 160), screen(220, 300), screen(340, 220)
    b_in = (2 * b[0] - d[0], 2 * b[1] - d[1])
    expected = [a, a, b_in, b, d, c, c, c, a]
    assert len(points) == 9
    for got, want in zip(points, expected):
        assert near(got, want), (points, expected)
    # the server draws it as a curve through the cubic segments
    assert pg.locator(f'#picture [data-stroke="{stroke["id"]}"]').count() == 1
    assert pg.locator(f'#canvas #handles .handle').count() == 9  # it is selected: its control points are shown

    # an open line with the key P, finished by Enter: three smooth points, 3·2 + 1 control points
    pg.locator("#draw-open").check()
    pg.locator("body").press("p")
    pg.wait_for_selector("#canvas.tool")
    for x, y in ((100, 400), (200, 380), (300, 420)):
        pg.mouse.move(*at(x, y))
        pg.mouse.down()
        pg.mouse.move(*at(x + 30, y), steps=3)
        pg.mouse.up()
    # Backspace takes back the last point, Enter finishes
    pg.mouse.click(*at(420, 430))
    assert pg.locator("#handles .pen-point").count() == 4
    pg.keyboard.press("Backspace")
    assert pg.locator("#handles .pen-point").count() == 3
    pg.keyboard.press("Enter")
    pg.wait_for_selector('#picture[data-revision="2"]')
    doc = server.app.state.session.snapshot().document  # type: ignore[attr-defined]
    line = doc["strokes"][1]
    assert (line["curve"], line["closed"]) == ("bezier", False)
    pts = line["keys"][0]["points"]
    assert len(pts) == 7
    assert near(pts[0], screen(100, 400)) and near(pts[1], screen(130, 400))
    assert near(pts[2], screen(170, 380)) and near(pts[3], screen(200, 380)) and near(pts[4], screen(230, 380))
    assert near(pts[5], screen(270, 420)) and near(pts[6], screen(300, 420))

    # a double-click finishes too (here an open line of two corners); Esc cancels without adding anything
    pg.locator("body").press("p")
    pg.mouse.click(*at(80, 80))
    pg.mouse.dblclick(*at(160, 60))
    pg.wait_for_selector('#picture[data-revision="3"]')
    doc = server.app.state.session.snapshot().document  # type: ignore[attr-defined]
    assert len(doc["strokes"][2]["keys"][0]["points"]) == 4
    pg.locator("body").press("p")
    pg.mouse.click(*at(60, 60))
    pg.mouse.click(*at(90, 60))
    pg.keyboard.press("Escape")
    pg.wait_for_selector("#canvas:not(.tool)")
    assert pg.locator("#strokes li").count() == 3
    # one point is not a stroke: said, and the pen stays on
    pg.locator("body").press("p")
    pg.mouse.click(*at(60, 60))
    pg.keyboard.press("Enter")
    pg.wait_for_selector("#message.error")
    assert "at least 2 points" in pg.locator("#message").text_content()
    assert pg.locator("#pen").get_attribute("aria-pressed") == "true"
    pg.keyboard.press("Escape")

    # saved, and undo takes the strokes back one at a time
    wait_until(lambda: len((on_disk(model_file) or {}).get("strokes", [])) == 3)
    pg.locator("#undo").click()
    pg.wait_for_selector('#picture[data-revision="4"]')
    assert pg.locator("#strokes li").count() == 2
    pg.screenshot(path=str(SHOTS / "twofold-editor-pen-done.png"))
    assert errors == []
