"""The editor end to end, as a user works, in real headless Chromium (Debian's ``chromium``): draw a
three-stroke model, add a side-view key by redrawing, browse the grid, add an overlap region, undo and redo,
reload and find everything saved.

Skipped, with the reason, where Playwright's Python package or the browser is missing. Never runs
``playwright install``: the browser is the system's.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from browser_support import SAVED_STATUS, SHOTS, browser, drag_handle, draw_stroke, on_disk, page, server, wait_until  # noqa: F401
from test_editor_regions import draw_polygon

SHAPES = [
    [(150, 150), (250, 120), (300, 220), (170, 260)],
    [(300, 280), (400, 300), (380, 400), (310, 380)],
    [(200, 330), (280, 300), (330, 380), (240, 420)],
]


@pytest.fixture
def model_file(tmp_path: Path) -> Path:
    return tmp_path / "robot.json"  # does not exist: the editor starts a new model


def saved(path: Path) -> dict:
    doc = on_disk(path)
    assert doc is not None
    return doc


def test_draw_redraw_in_the_side_view_browse_overlap_undo_redo_reload(page: tuple[object, list[str]],
                                                                     server: object, model_file: Path) -> None:
    pg, errors = page
    session = server.app.state.session  # type: ignore[attr-defined]
    pg.wait_for_selector("#picture")
    # the first poses done (the picture is replaced by each one, so it is measured once they are)
    pg.wait_for_load_state("networkidle")

    # 1. three closed strokes in the front view
    for n, shape in enumerate(SHAPES):
        draw_stroke(pg, shape)
        pg.wait_for_selector(f'#picture[data-revision="{n + 1}"]')
        pg.wait_for_selector("#canvas:not(.drawing)")
    ids = [s["id"] for s in session.snapshot().document["strokes"]]
    assert len(ids) == 3
    first, second, third = ids

    # 2. the side view: select the first stroke, drag a handle: a key at (90°, 0°) from its shape there
    pg.locator('.viewgrid .lattice circle[data-yaw="90"][data-pitch="0"]').click()
    pg.wait_for_selector('#picture[data-yaw="90"][data-pitch="0"]')
    pg.locator(f'#strokes li[data-stroke="{first}"]').click()
    pg.wait_for_selector("#handles .handle")
    assert "no key at this view" in pg.locator("#selection-info").text_content()
    drag_handle(pg, 1, (-4, 3))
    pg.wait_for_selector('#picture[data-revision="4"]')
    keys = session.snapshot().document["strokes"][0]["keys"]
    assert [(k["yaw"], k["pitch"]) for k in keys] == [(0, 0), (90, 0)]
    assert len(keys[1]["points"]) == len(keys[0]["points"])  # the correspondence is kept
    pg.wait_for_function("() => document.querySelectorAll('.viewgrid .keys .drawn').length >= 2")
    pg.screenshot(path=str(SHOTS / "twofold-editor-e2e-side-key.png"))

    # 3. browse: a drag across the grid shows the views it passes and ends at the last one
    pg.evaluate("""() => { window.__yaws = new Set();
      new MutationObserver(() => window.__yaws.add(document.querySelector('#picture')?.dataset.yaw))
        .observe(document.querySelector('#canvas'), {childList: true}); }""")
    grid = pg.locator(".viewgrid").bounding_box()
    pg.mouse.move(grid["x"] + grid["width"] * 0.55, grid["y"] + grid["height"] * 0.45)
    pg.mouse.down()
    for i in range(1, 25):
        pg.mouse.move(grid["x"] + grid["width"] * (0.55 + 0.012 * i), grid["y"] + grid["height"] * (0.45 + 0.004 * i))
        pg.wait_for_timeout(15)
    pg.mouse.up()
    pg.wait_for_function("() => { const p = document.querySelector('#picture');"
                         " return p && `yaw ${p.dataset.yaw}°, pitch ${p.dataset.pitch}°` === "
                         "document.querySelector('#view-out').textContent; }")
    assert len(pg.evaluate("[...window.__yaws]")) >= 5
    assert session.snapshot().revision == 4  # browsing changes nothing

    # 4. an overlap region: the first stroke below the second over the views round the front
    pg.locator('.viewgrid .lattice circle[data-yaw="0"][data-pitch="0"]').click()
    pg.wait_for_selector('#picture[data-yaw="0"][data-pitch="0"]')
    pg.locator(f'#strokes li[data-stroke="{second}"]').click(modifiers=["Shift"])
    pg.wait_for_function(f"() => document.querySelector('#overlap-second').value === '{second}'")
    assert pg.locator("#overlap-first").input_value() == first
    pg.locator("#overlap-how").select_option("below")
    pg.locator("#overlap-draw").click()
    corners = [(-36, -36), (36, -36), (36, 36), (-36, 36)]
    draw_polygon(pg, corners)
    pg.wait_for_selector('#picture[data-revision="5"]')
    constraint = {"above": second, "below": first, "region": [list(c) for c in corners]}
    assert session.snapshot().document["constraints"] == [constraint]
    order = pg.evaluate("() => [...document.querySelectorAll('#picture [data-stroke]')].map((p) => p.dataset.stroke)")
    assert order.index(first) < order.index(second)
    pg.wait_for_selector(".viewgrid .regions polygon.overlap")
    pg.screenshot(path=str(SHOTS / "twofold-editor-e2e-overlap.png"))

    # 5. undo takes the region away, redo brings it back
    pg.keyboard.press("Control+z")
    pg.wait_for_selector('#picture[data-revision="6"]')
    assert session.snapshot().document.get("constraints", []) == []
    pg.wait_for_selector(".viewgrid .regions polygon.overlap", state="detached")
    pg.locator("#undo").click()
    pg.wait_for_selector('#picture[data-revision="7"]')
    assert len(session.snapshot().document["strokes"][0]["keys"]) == 1  # the side key is undone too
    pg.locator("#redo").click()
    pg.wait_for_selector('#picture[data-revision="8"]')
    pg.keyboard.press("Control+Shift+z")
    pg.wait_for_selector('#picture[data-revision="9"]')
    assert session.snapshot().document["constraints"] == [constraint]
    assert len(session.snapshot().document["strokes"][0]["keys"]) == 2
    pg.wait_for_selector(".viewgrid .regions polygon.overlap")

    # 6. on disk, and all there after a reload
    wait_until(lambda: saved(model_file).get("constraints") == [constraint]
               and len(saved(model_file)["strokes"][0]["keys"]) == 2)
    pg.wait_for_function(SAVED_STATUS)
    disk = saved(model_file)
    assert [s["id"] for s in disk["strokes"]] == ids
    assert [(k["yaw"], k["pitch"]) for k in disk["strokes"][0]["keys"]] == [(0, 0), (90, 0)]
    pg.reload()
    pg.wait_for_selector("#picture path[data-stroke]")
    assert pg.locator("#strokes li").count() == 3
    pg.locator(f'#strokes li[data-stroke="{first}"]').click()
    pg.wait_for_selector(".viewgrid .regions polygon.overlap")
    pg.wait_for_function("() => document.querySelectorAll('.viewgrid .keys .drawn').length >= 2")
    assert pg.locator(f'#region-list li[data-region="/constraints/0"]').count() == 1
    pg.locator('.viewgrid .lattice circle[data-yaw="90"][data-pitch="0"]').click()
    pg.wait_for_selector('#picture[data-yaw="90"][data-pitch="0"]')
    pg.wait_for_function("() => document.querySelector('#selection-info').textContent.includes('drawn key 1')")
    pg.screenshot(path=str(SHOTS / "twofold-editor-e2e-reloaded.png"))
    assert third in pg.locator("#strokes").inner_html()
    assert errors == []
