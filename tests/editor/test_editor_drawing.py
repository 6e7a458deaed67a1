"""Drawing, renaming and deleting strokes in the editor page, in real headless Chromium (Debian's ``chromium``).

Skipped, with the reason, where Playwright's Python package or the browser is missing (as
``test_editor_page.py``). Never runs ``playwright install``: the browser is the system's.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from browser_support import SAVED_STATUS, SHOTS, browser, canvas_mapping, on_disk, page, server, wait_until  # noqa: F401

@pytest.fixture
def model_file(tmp_path: Path) -> Path:
    return tmp_path / "drawn.json"  # does not exist: the editor starts a new model


def test_draw_rename_delete_undo_and_reload(page: tuple[object, list[str]], model_file: Path) -> None:
    pg, errors = page
    assert not model_file.exists()
    pg.wait_for_selector("#picture")
    assert "new model" in pg.locator("#status").text_content()
    scale, left, top, width, height = canvas_mapping(pg)

    def click(x: float, y: float, *, sharp: bool = False) -> tuple[float, float]:
        """Click at canvas pixel (x, y); return the page point clicked."""
        px, py = left + scale * x, top + scale * y
        if sharp:
            pg.keyboard.down("Alt")
        pg.mouse.click(px, py)
        if sharp:
            pg.keyboard.up("Alt")
        return px, py

    # three strokes: a closed one (the button, Enter), one with a sharp corner (the key N), an open one
    # (double-click finishes)
    shapes = [
        {"canvas": [(150, 150), (250, 120), (300, 220), (170, 260)], "sharp": [False] * 4, "closed": True},
        {"canvas": [(320, 300), (420, 310), (400, 420), (330, 400)], "sharp": [False, True, False, False],
         "closed": True},
        {"canvas": [(100, 380), (180, 330), (260, 420)], "sharp": [False] * 3, "closed": False},
    ]
    for n, shape in enumerate(shapes):
        if n == 0:
            pg.locator("#new-stroke").click()
        else:
            pg.locator("body").press("n")
        pg.wait_for_selector("#canvas.drawing")
        pg.locator("#draw-open").set_checked(not shape["closed"])
        shape["page"] = []
        last = len(shape["canvas"]) - 1
        for i, ((x, y), sharp) in enumerate(zip(shape["canvas"], shape["sharp"])):
            if n == 2 and i == last:
                # a double-click adds its point once and finishes
                px, py = left + scale * x, top + scale * y
                pg.mouse.dblclick(px, py)
                shape["page"].append((px, py))
            else:
                shape["page"].append(click(x, y, sharp=sharp))
        if n == 0:
            assert pg.locator("#handles .new-handle").count() == 4
            pg.screenshot(path=str(SHOTS / "twofold-editor-drawing.png"))
        if n == 1:
            assert pg.locator("#handles .new-handle.sharp").count() == 1
        if n != 2:
            pg.keyboard.press("Enter")
        pg.wait_for_selector(f'#picture[data-revision="{n + 1}"]')
        pg.wait_for_selector("#canvas:not(.drawing)")
    # Esc cancels a stroke being drawn: nothing is added
    pg.locator("body").press("n")
    click(60, 60)
    click(90, 60)
    pg.keyboard.press("Escape")
    pg.wait_for_selector("#canvas:not(.drawing)")
    assert pg.locator("#strokes li").count() == 3

    # autosave writes the three strokes; each key's points, at the canvas centre, are where we clicked
    wait_until(lambda: len((on_disk(model_file) or {}).get("strokes", [])) == 3)
    document = on_disk(model_file)
    strokes = document["strokes"]
    assert len({s["id"] for s in strokes}) == 3
    for stroke, shape in zip(strokes, shapes):
        assert stroke["curve"] == "spline"
        assert stroke.get("closed", True) is shape["closed"]
        assert stroke["style"]
        [key] = stroke["keys"]
        assert (key["yaw"], key["pitch"], key.get("time", 0)) == (0, 0, 0)
        assert key.get("sharp", [False] * len(key["points"])) == shape["sharp"]
        assert len(key["points"]) == len(shape["page"])
        for (x, y), (px, py) in zip(key["points"], shape["page"]):
            sx, sy = left + scale * (x + width / 2), top + scale * (y + height / 2)
            assert abs(sx - px) <= 1 and abs(sy - py) <= 1, (stroke["id"], (x, y), (px, py))
    # the server's handles for a drawn stroke are drawn where we clicked, too (in the library's order, which
    # may start elsewhere or run the other way round)
    pg.locator(f'#strokes li[data-stroke="{strokes[1]["id"]}"]').click()
    pg.wait_for_selector("#handles .handle")
    boxes = [pg.locator(f'#handles .handle[data-index="{i}"]').bounding_box() for i in range(4)]
    centres = [(b["x"] + b["width"] / 2, b["y"] + b["height"] / 2) for b in boxes]
    # (the page's layout may have moved since: the message line above it shows "Drawing cancelled.")
    scale, left, top, width, height = canvas_mapping(pg)
    for x, y in shapes[1]["canvas"]:
        px, py = left + scale * x, top + scale * y
        assert min(max(abs(cx - px), abs(cy - py)) for cx, cy in centres) <= 1, ((px, py), centres)

    # rename the first stroke: double-click its name in the list, type, Enter
    first, second = strokes[0]["id"], strokes[1]["id"]
    pg.locator(f'#strokes li[data-stroke="{first}"] .name').dblclick()
    pg.locator("#stroke-name").fill("cheek")
    pg.locator("#stroke-name").press("Enter")
    pg.wait_for_selector('#picture[data-revision="4"]')
    assert pg.locator(f'#strokes li[data-stroke="{first}"] .name').text_content() == "cheek"

    # delete the second (the Delete key), then undo the delete
    pg.locator(f'#strokes li[data-stroke="{second}"]').click()
    pg.locator("body").press("Delete")
    pg.wait_for_selector('#picture[data-revision="5"]')
    assert pg.locator(f'#strokes li[data-stroke="{second}"]').count() == 0
    wait_until(lambda: len(on_disk(model_file)["strokes"]) == 2)
    pg.locator("#undo").click()
    pg.wait_for_selector('#picture[data-revision="6"]')
    wait_until(lambda: len(on_disk(model_file)["strokes"]) == 3)
    pg.wait_for_function(SAVED_STATUS)
    saved = on_disk(model_file)
    assert [s["id"] for s in saved["strokes"]] == [first, second, strokes[2]["id"]]
    assert saved["strokes"][0]["name"] == "cheek"
    assert saved["strokes"][1] == strokes[1]

    # reload the page: everything is there
    pg.reload()
    pg.wait_for_selector("#picture path[data-stroke]")
    names = pg.locator("#strokes li .name").all_text_contents()
    assert names == [s.get("name", s["id"]) for s in saved["strokes"]]
    assert names[0] == "cheek"
    assert pg.locator("#picture [data-stroke]").count() == 3
    pg.screenshot(path=str(SHOTS / "twofold-editor-drawn.png"))
    assert errors == []


def test_deleting_a_stroke_others_refer_to_is_refused(page: tuple[object, list[str]], server: object) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture")
    session = server.app.state.session  # type: ignore[attr-defined]
    key = {"yaw": 0, "pitch": 0, "time": 0, "points": [[-50, -50], [50, -50], [0, 50]]}
    session.apply(0, [{"op": "add", "path": "/strokes/-", "value": {"id": "eye", "keys": [key]}},
                      {"op": "add", "path": "/strokes/-",
                       "value": {"id": "pupil", "same_depth_as": "eye", "keys": [key]}}], "two")
    pg.wait_for_selector('#strokes li[data-stroke="pupil"]')
    pg.locator('#strokes li[data-stroke="eye"]').click()
    pg.locator("#delete-stroke").click()
    pg.wait_for_selector("#message.error")
    message = pg.locator("#message").text_content()
    assert "not deleted" in message and "pupil" in message
    assert session.snapshot().revision == 1
    # a reference the page does not look for (an extreme frame lists every stroke): the server refuses with
    # its problems, and the page shows them
    session.apply(1, [{"op": "add", "path": "/extreme_frames",
                       "value": [{"yaw": 0, "pitch": 0, "order": ["eye", "pupil"]}]}], "frame")
    pg.wait_for_selector('#picture[data-revision="2"]')
    pg.locator('#strokes li[data-stroke="pupil"]').click()
    pg.locator("body").press("Backspace")
    pg.wait_for_function("() => document.querySelector('#message').textContent.includes('/extreme_frames')")
    message = pg.locator("#message").text_content()
    assert "not deleted" in message
    assert session.snapshot().revision == 2
    pg.screenshot(path=str(SHOTS / "twofold-editor-delete-refused.png"))
    # without the frame, the one nothing refers to goes
    session.apply(2, [{"op": "remove", "path": "/extreme_frames"}], "no frame")
    pg.wait_for_selector('#picture[data-revision="3"]')
    pg.locator('#strokes li[data-stroke="pupil"]').click()
    pg.locator("#delete-stroke").click()
    pg.wait_for_selector('#picture[data-revision="4"]')
    assert [s["id"] for s in session.snapshot().document["strokes"]] == ["eye"]
    assert errors == [] or all("422" in e for e in errors)
