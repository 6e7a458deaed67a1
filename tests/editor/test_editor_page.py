"""The editor page end to end, in real headless Chromium (Debian's ``chromium``, driven by Playwright).

Skipped, with the reason, where Playwright's Python package or the browser is missing. Never runs
``playwright install``: the browser is the system's.
"""

from __future__ import annotations

import json
import shutil
from importlib import resources
from pathlib import Path

import pytest
from browser_support import SAVED_STATUS, SHOTS, VIEWPORT, browser, drag_handle, page, server, wait_until  # noqa: F401  (fixtures)

@pytest.fixture
def model_file(tmp_path: Path) -> Path:
    path = tmp_path / "head.json"
    with resources.as_file(resources.files("twofold.samples").joinpath("head.json")) as sample:
        shutil.copyfile(sample, path)
    return path


def svg(pg: object) -> str:
    return pg.locator("#picture").evaluate("e => e.outerHTML")  # type: ignore[attr-defined]


def test_the_page_shows_browses_edits_and_undoes(page: tuple[object, list[str]], model_file: Path) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    # the token is out of the address bar; the canvas and the stroke list are there
    assert "token" not in pg.url
    document = json.loads(model_file.read_text("utf-8"))
    names = pg.locator("#strokes li .name").all_text_contents()
    assert names == [s.get("name", s["id"]) for s in document["strokes"]]
    assert "revision 0" in pg.locator("#status").text_content()
    pg.screenshot(path=str(SHOTS / "twofold-editor-front.png"))

    # clicking grid points changes the view
    front = svg(pg)
    pg.locator('.viewgrid .lattice circle[data-yaw="90"][data-pitch="0"]').click()
    pg.wait_for_selector('#picture[data-yaw="90"][data-pitch="0"]')
    side = svg(pg)
    assert side != front
    pg.locator('.viewgrid .lattice circle[data-yaw="45"][data-pitch="-18"]').click()
    pg.wait_for_selector('#picture[data-yaw="45"][data-pitch="-18"]')
    assert svg(pg) not in (front, side)
    # a drag across the grid browses continuously and ends at the last view
    box = pg.locator(".viewgrid").bounding_box()
    pg.mouse.move(box["x"] + box["width"] * 0.5, box["y"] + box["height"] * 0.5)
    pg.mouse.down()
    for i in range(1, 21):
        pg.mouse.move(box["x"] + box["width"] * (0.5 + 0.015 * i), box["y"] + box["height"] * (0.5 - 0.01 * i))
    pg.mouse.up()
    last = pg.locator("#view-out").text_content()
    pg.wait_for_function("() => { const p = document.querySelector('#picture');"
                         " return p && `yaw ${p.dataset.yaw}°, pitch ${p.dataset.pitch}°` === "
                         "document.querySelector('#view-out').textContent; }")
    assert last != "yaw 45°, pitch -18°"

    # a view with no key for the nose (yaw 45): select it in the list; its drawn keys show on the grid
    pg.locator('.viewgrid .lattice circle[data-yaw="45"][data-pitch="0"]').click()
    pg.wait_for_selector('#picture[data-yaw="45"][data-pitch="0"]')
    pg.locator('#strokes li[data-stroke="nose"]').click()
    pg.wait_for_selector("#handles .handle")
    assert pg.locator(".viewgrid .keys .drawn").count() >= 3
    assert pg.locator(".viewgrid .keys .derived").count() >= 1
    assert "no key at this view" in pg.locator("#selection-info").text_content()
    keys_before = len(next(s for s in document["strokes"] if s["id"] == "nose")["keys"])

    # drag a handle: on release the server deforms the stroke and adds a key here; autosave writes it
    drag_handle(pg, 0, (6, -4), before_release=lambda: pg.screenshot(path=str(SHOTS / "twofold-editor-dragging.png")))
    pg.wait_for_selector('#picture[data-revision="1"]')

    def nose_keys() -> int:
        strokes = json.loads(model_file.read_text("utf-8"))["strokes"]
        return len(next(s for s in strokes if s["id"] == "nose")["keys"])

    wait_until(lambda: nose_keys() == keys_before + 1)
    assert "drawn key" in pg.locator("#selection-info").text_content()
    pg.wait_for_function(SAVED_STATUS)
    pg.screenshot(path=str(SHOTS / "twofold-editor-edited.png"))

    # undo (Ctrl+Z) restores the file
    pg.locator("body").click(position={"x": 5, "y": 5})
    pg.keyboard.press("Control+z")
    pg.wait_for_selector('#picture[data-revision="2"]')
    wait_until(lambda: json.loads(model_file.read_text("utf-8")) == document)
    # redo (the button) brings the key back
    pg.locator("#redo").click()
    pg.wait_for_selector('#picture[data-revision="3"]')
    wait_until(lambda: nose_keys() == keys_before + 1)
    assert errors == []


def test_a_stale_tab_is_told_and_shows_the_other_tabs_change(page: tuple[object, list[str]], server: object) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    # another tab hides the mouth: this tab hears of it on the WebSocket and shows it
    session = server.app.state.session  # type: ignore[attr-defined]
    index = [s["id"] for s in session.snapshot().document["strokes"]].index("mouth")
    session.apply(0, [{"op": "add", "path": f"/strokes/{index}/visible", "value": False}], "hide")
    pg.wait_for_selector('#strokes li.hidden[data-stroke="mouth"]')
    pg.wait_for_selector('#picture[data-revision="1"]')
    assert pg.locator('#picture [data-stroke="mouth"]').count() == 0
    # an edit sent against an old revision (as by a tab that missed the news): refused with a clear message,
    # and the page shows the current version
    def stale(route: object) -> None:
        body = json.loads(route.request.post_data)  # type: ignore[attr-defined]
        route.continue_(post_data=json.dumps({**body, "base_revision": 0}))  # type: ignore[attr-defined]

    pg.route("**/api/ops", stale)
    pg.locator('#strokes li[data-stroke="nose"] input').click()
    pg.wait_for_selector("#message.error")
    message = pg.locator("#message").text_content()
    assert "not applied" in message.lower() and "revision 1" in message
    assert pg.locator('#strokes li[data-stroke="nose"] input').is_checked()
    assert session.snapshot().revision == 1
    pg.screenshot(path=str(SHOTS / "twofold-editor-stale.png"))
    assert errors == [] or all("409" in e for e in errors)
