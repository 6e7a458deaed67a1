"""The overlap and visibility tools of the editor page, in real headless Chromium (Debian's ``chromium``).

Skipped, with the reason, where Playwright's Python package or the browser is missing. Never runs
``playwright install``: the browser is the system's.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from browser_support import SHOTS, browser, on_disk, page, server, wait_until  # noqa: F401  (fixtures)

from twofold.io.jsonfile import save
from twofold.model.core import Model


@pytest.fixture
def model_file(tmp_path: Path, head_model: Model) -> Path:
    """The test head (strokes ear_left, head, ear_right, nose; keys front, side, top)."""
    path = tmp_path / "head.json"
    save(head_model, path)
    return path


def lattice(pg: object, yaw: float, pitch: float) -> tuple[float, float]:
    """The page point of the view grid's lattice point (yaw, pitch) (the 9° × 18° grid)."""
    box = pg.locator(f'.viewgrid .lattice circle[data-yaw="{yaw:g}"][data-pitch="{pitch:g}"]').bounding_box()  # type: ignore[attr-defined]
    return box["x"] + box["width"] / 2, box["y"] + box["height"] / 2


def draw_polygon(pg: object, corners: list[tuple[float, float]]) -> None:
    """Click the corners on the grid; a double-click on the last one closes the polygon."""
    for yaw, pitch in corners[:-1]:
        pg.mouse.click(*lattice(pg, yaw, pitch))  # type: ignore[attr-defined]
    pg.mouse.dblclick(*lattice(pg, *corners[-1]))  # type: ignore[attr-defined]


def order(server: object, yaw: float, pitch: float) -> list[str]:
    rev, _, model = server.app.state.session.current()  # type: ignore[attr-defined]
    return list(model.pose(yaw, pitch).order)


def test_overlap_and_visibility_regions_are_drawn_edited_flipped_and_deleted(
        page: tuple[object, list[str]], server: object, model_file: Path) -> None:
    pg, errors = page
    session = server.app.state.session  # type: ignore[attr-defined]
    pg.wait_for_selector("#picture path[data-stroke]")
    doc = session.snapshot().document
    n_constraints = len(doc.get("constraints", []))

    # two strokes: the first clicked, then Shift+click the second
    pg.locator('#strokes li[data-stroke="ear_left"]').click()
    pg.locator('#strokes li[data-stroke="head"]').click(modifiers=["Shift"])
    pg.wait_for_function("() => document.querySelector('#overlap-second').value === 'head'")
    assert pg.locator("#overlap-first").input_value() == "ear_left"

    # "ear_left below head" over the front views: the ear is painted under the head there, not elsewhere
    pg.locator("#overlap-how").select_option("below")
    pg.locator("#overlap-draw").click()
    assert "Drawing the overlap region" in pg.locator("#region-hint").text_content()
    corners = [(-27, -36), (27, -36), (27, 36), (-27, 36)]
    draw_polygon(pg, corners)
    pg.wait_for_selector('#picture[data-revision="1"]')
    constraint = session.snapshot().document["constraints"][n_constraints]
    assert constraint == {"above": "head", "below": "ear_left", "region": [list(c) for c in corners]}
    now = order(server, 0, 0)
    assert now.index("ear_left") < now.index("head")
    assert order(server, 180, 0) == list(model_order_at(server, 180, 0))
    path = f"/constraints/{n_constraints}"
    pg.wait_for_selector(f'.viewgrid .regions polygon.overlap[data-region="{path}"]')
    assert pg.locator(f'#region-list li[data-region="{path}"]').count() == 1
    pg.screenshot(path=str(SHOTS / "twofold-editor-overlap-region.png"))

    # the new region is active: drag its first corner to another lattice point
    handle = pg.locator(f'.viewgrid .region-handle[data-region="{path}"][data-index="0"]')
    hb = handle.bounding_box()
    pg.mouse.move(hb["x"] + hb["width"] / 2, hb["y"] + hb["height"] / 2)
    pg.mouse.down()
    tx, ty = lattice(pg, -45, -54)
    for i in range(1, 6):
        pg.mouse.move(hb["x"] + (tx - hb["x"]) * i / 5, hb["y"] + (ty - hb["y"]) * i / 5)
    pg.mouse.up()
    pg.wait_for_selector('#picture[data-revision="2"]')
    moved = session.snapshot().document["constraints"][n_constraints]["region"]
    assert moved[0] == [-45, -54]  # on the lattice point it was dropped on
    assert moved[1:] == [list(c) for c in corners[1:]]
    # the grid shows where the view was: the drag moved a corner, not the view
    assert pg.locator("#picture").get_attribute("data-yaw") == "0"

    # flip: now the ear is above the head in that region
    pg.locator(f'#region-list li[data-region="{path}"] .flip').click()
    pg.wait_for_selector('#picture[data-revision="3"]')
    flipped = session.snapshot().document["constraints"][n_constraints]
    assert (flipped["above"], flipped["below"]) == ("ear_left", "head")
    now = order(server, 0, 0)
    assert now.index("ear_left") > now.index("head")

    # a visibility region for the nose alone: invisible around the side view
    pg.locator('#strokes li[data-stroke="nose"]').click()
    pg.wait_for_function("() => document.querySelector('#visibility-stroke').textContent.includes('nose')")
    assert pg.locator("#visibility-draw").is_enabled()
    pg.locator("#visibility-how").select_option("invisible")
    pg.locator("#visibility-draw").click()
    # Esc cancels a polygon, and Backspace while drawing takes back a corner, not the selected stroke
    pg.mouse.click(*lattice(pg, 72, -18))
    pg.keyboard.press("Backspace")
    pg.keyboard.press("Escape")
    pg.wait_for_function("() => !document.querySelector('.viewgrid').classList.contains('drawing-region')")
    assert session.snapshot().revision == 3
    assert "nose" in [s["id"] for s in session.snapshot().document["strokes"]]
    pg.locator("#visibility-draw").click()
    draw_polygon(pg, [(72, -18), (108, -18), (108, 18), (72, 18)])
    pg.wait_for_selector('#picture[data-revision="4"]')
    nose_index = [s["id"] for s in session.snapshot().document["strokes"]].index("nose")
    rules = session.snapshot().document["strokes"][nose_index]["visibility"]
    assert rules[-1] == {"visible": False, "region": [[72, -18], [108, -18], [108, 18], [72, 18]]}
    assert "nose" not in order(server, 90, 0) and "nose" in order(server, 45, 0)
    vpath = f"/strokes/{nose_index}/visibility/{len(rules) - 1}"
    pg.wait_for_selector(f'.viewgrid .regions polygon.invisible[data-region="{vpath}"]')
    pg.screenshot(path=str(SHOTS / "twofold-editor-visibility-region.png"))
    pg.locator(f'#region-list li[data-region="{vpath}"] .flip').click()
    pg.wait_for_selector('#picture[data-revision="5"]')
    assert session.snapshot().document["strokes"][nose_index]["visibility"][-1]["visible"] is True

    # delete the overlap region (shown again once its strokes are selected), then undo brings it back
    pg.locator('#strokes li[data-stroke="head"]').click()
    pg.locator(f'#region-list li[data-region="{path}"] .delete').click()
    pg.wait_for_selector('#picture[data-revision="6"]')
    assert len(session.snapshot().document.get("constraints", [])) == n_constraints
    pg.locator("#undo").click()
    pg.wait_for_selector('#picture[data-revision="7"]')
    assert session.snapshot().document["constraints"][n_constraints] == flipped
    pg.wait_for_selector(f'.viewgrid .regions polygon[data-region="{path}"]')
    # everything is on disk
    wait_until(lambda: (on_disk(model_file) or {}).get("constraints", [None] * 99)[n_constraints:] == [flipped])

    # a region across the seam (yaw past 180, as the format allows) is drawn at both ends of the map
    seam = {"above": "head", "below": "ear_right", "region": [[170, -10], [190, -10], [190, 10], [170, 10]]}
    session.apply(7, [{"op": "add", "path": "/constraints/-", "value": seam}], "seam")
    spath = f"/constraints/{n_constraints + 1}"
    pg.wait_for_selector('#picture[data-revision="8"]')
    pg.wait_for_function(f"() => document.querySelectorAll('.viewgrid .regions polygon[data-region=\"{spath}\"]').length === 2")
    # as stored (by the right end of the map), and a turn back (by the left end)
    stored, wrapped = (pg.locator(f'.viewgrid .regions polygon[data-region="{spath}"]').nth(i).bounding_box()
                       for i in (0, 1))
    grid = pg.locator(".viewgrid").bounding_box()
    assert wrapped["x"] < grid["x"] + grid["width"] * 0.2 < grid["x"] + grid["width"] * 0.8 < stored["x"]
    assert errors == []


def model_order_at(server: object, yaw: float, pitch: float) -> list[str]:
    """The order at a view outside every region drawn here: what the depth order gives, as before."""
    _, _, model = server.app.state.session.current()  # type: ignore[attr-defined]
    return list(dataclasses.replace(model, constraints=model.constraints[:-1]).pose(yaw, pitch).order)
