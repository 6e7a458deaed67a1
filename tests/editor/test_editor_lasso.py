"""The control-point group tool (Di Fiore et al. §3.2.5) of the editor page, in real headless Chromium: lasso
control points of the selected strokes, place a pivot, move, rotate and scale them; one `deform` per release.

Skipped, with the reason, where Playwright's Python package or the browser is missing (see
``browser_support.py``). What the page did is checked against the library: the stroke's control points at the
view (`Evaluator.control_points`) after each release are the ones before, transformed as dragged.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from browser_support import SHOTS, browser, canvas_mapping, page, server, wait_until  # noqa: F401
from editor_samples import sample_copy

from twofold.evaluate.pose import evaluator_for

#: how far (canvas pixels) a point may land from where the drag says: mouse positions are whole page pixels
TOL = 1.5


@pytest.fixture
def model_file(tmp_path: Path) -> Path:
    return sample_copy(tmp_path)


def points_of(server: object, sid: str) -> np.ndarray:
    """The stroke's control points at the front view, in canvas pixels."""
    _, _, model = server.app.state.session.current()  # type: ignore[attr-defined]
    return evaluator_for(model).control_points(sid, 0.0, 0.0, 0.0) + np.array([model.canvas.width, model.canvas.height]) / 2


def rotated(p: np.ndarray, pivot: np.ndarray, deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    d = p - pivot
    return pivot + np.stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]], axis=1)


def test_lasso_move_rotate_scale_and_pivot(page: tuple[object, list[str]], server: object) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    scale, left, top, _, _ = canvas_mapping(pg)

    def at(x: float, y: float) -> tuple[float, float]:
        return left + scale * x, top + scale * y

    def drag(a: tuple[float, float], b: tuple[float, float], *, shift: bool = False) -> None:
        pg.mouse.move(*at(*a))
        if shift:
            pg.keyboard.down("Shift")
        pg.mouse.down()
        pg.mouse.move(*at(*b), steps=8)
        pg.mouse.up()
        if shift:
            pg.keyboard.up("Shift")

    def lasso(x0: float, y0: float, x1: float, y1: float) -> None:
        pg.mouse.move(*at(x0, y0))
        pg.mouse.down()
        for x, y in ((x1, y0), (x1, y1), (x0, y1), (x0, y0 + 1)):
            pg.mouse.move(*at(x, y), steps=6)
        pg.mouse.up()

    def attr(selector: str, *names: str) -> np.ndarray:
        return np.array([float(pg.locator(selector).first.get_attribute(n)) for n in names])

    def pivot() -> np.ndarray:
        return attr("#handles .lasso-pivot circle", "cx", "cy")

    pg.locator('#strokes li[data-stroke="nose"]').click()
    pg.locator("body").press("l")
    pg.wait_for_selector("#canvas.tool")
    assert pg.locator("#lasso").get_attribute("aria-pressed") == "true"
    pg.wait_for_function("() => document.querySelectorAll('#handles .lasso-point').length === 10")
    nose0 = points_of(server, "nose")

    # a lasso around the whole nose picks its 10 control points; the pivot starts at their centre
    lasso(226, 252, 286, 304)
    assert pg.locator("#handles .lasso-point.picked").count() == 10
    assert np.allclose(pivot(), nose0.mean(axis=0), atol=0.01)
    pg.screenshot(path=str(SHOTS / "twofold-editor-lasso.png"))

    # move: drag inside the lasso (away from the pivot at its centre, which a drag would move instead)
    drag((246, 270), (266, 260))
    pg.wait_for_selector('#picture[data-revision="1"]')
    nose1 = points_of(server, "nose")
    assert np.abs(nose1 - (nose0 + [20, -10])).max() <= TOL
    # the picked points, the lasso and the pivot moved with them
    wait_until(lambda: np.abs(pivot() - nose1.mean(axis=0)).max() <= TOL)

    # rotate: the round handle dragged a quarter turn about the pivot (clockwise on the screen, y down)
    c = pivot()
    h = attr("#handles .lasso-rotate", "cx", "cy")
    v = h - c
    drag(tuple(h), tuple(c + [-v[1], v[0]]))
    pg.wait_for_selector('#picture[data-revision="2"]')
    nose2 = points_of(server, "nose")
    assert np.abs(nose2 - rotated(nose1, c, 90.0)).max() <= TOL
    pg.screenshot(path=str(SHOTS / "twofold-editor-lasso-rotated.png"))

    # scale: a corner dragged away from the pivot, Shift keeps the proportions
    wait_until(lambda: np.abs(pivot() - nose2.mean(axis=0)).max() <= TOL)
    c = pivot()
    corner = attr("#handles .lasso-scale", "x", "y") + 4
    drag(tuple(corner), tuple(c + 1.5 * (corner - c)), shift=True)
    pg.wait_for_selector('#picture[data-revision="3"]')
    nose3 = points_of(server, "nose")
    assert np.abs(nose3 - (c + 1.5 * (nose2 - c))).max() <= TOL * 1.5

    # several strokes: Shift+click adds the mouth; Esc lets go of the points; a lasso around the left half
    # of both picks the points of each there
    pg.keyboard.press("Escape")
    assert pg.locator("#handles .lasso-point.picked").count() == 0
    pg.locator('#strokes li[data-stroke="mouth"]').click(modifiers=["Shift"])
    pg.wait_for_function("() => document.querySelectorAll('#handles .lasso-point').length === 20")
    mouth3 = points_of(server, "mouth")
    lasso(190, 240, 255, 360)
    left_nose, left_mouth = nose3[:, 0] < 255, mouth3[:, 0] < 255
    assert pg.locator("#handles .lasso-point.picked").count() == left_nose.sum() + left_mouth.sum() > 0
    # Alt+click places the pivot; the quarter turn goes about it
    pg.keyboard.down("Alt")
    pg.mouse.click(*at(240, 420))
    pg.keyboard.up("Alt")
    assert np.abs(pivot() - [240, 420]).max() <= TOL
    c = pivot()
    h = attr("#handles .lasso-rotate", "cx", "cy")
    v = h - c
    drag(tuple(h), tuple(c + [v[1], -v[0]]))  # a quarter turn back (counter-clockwise)
    pg.wait_for_selector('#picture[data-revision="4"]')
    nose4, mouth4 = points_of(server, "nose"), points_of(server, "mouth")
    assert np.abs(nose4[left_nose] - rotated(nose3[left_nose], c, -90.0)).max() <= TOL * 2
    assert np.abs(mouth4[left_mouth] - rotated(mouth3[left_mouth], c, -90.0)).max() <= TOL * 2
    # the points not lassoed stay where they were
    assert np.abs(nose4[~left_nose] - nose3[~left_nose]).max() < 1e-6
    assert np.abs(mouth4[~left_mouth] - mouth3[~left_mouth]).max() < 1e-6
    pg.screenshot(path=str(SHOTS / "twofold-editor-lasso-two-strokes.png"))

    # one deform for both strokes: one undo takes both back
    pg.locator("#undo").click()
    pg.wait_for_selector('#picture[data-revision="5"]')
    assert np.abs(points_of(server, "nose") - nose3).max() < 1e-6
    assert np.abs(points_of(server, "mouth") - mouth3).max() < 1e-6
    # Esc twice: lets go of the points, then leaves the tool
    pg.keyboard.press("Escape")
    pg.keyboard.press("Escape")
    pg.wait_for_selector("#canvas:not(.tool)")
    assert errors == []


def test_a_mirror_partner_is_not_lassoed_but_said(page: tuple[object, list[str]], server: object) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    pg.locator('#strokes li[data-stroke="eye_r"]').click()
    pg.locator("#lasso").click()
    pg.wait_for_function("() => document.querySelector('#selection-info').textContent.includes('mirror partner')")
    assert pg.locator("#handles .lasso-point").count() == 0
    assert "eye_r" in pg.locator("#selection-info").text_content()
    assert errors == []
