"""The editor page's exploded 3D view (billboards and anchors), in real headless Chromium (Debian's ``chromium``).

Skipped, with the reason, where Playwright's Python package or the browser is missing. Never runs
``playwright install``: the browser is the system's.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from browser_support import SHOTS, browser, page, server  # noqa: F401  (fixtures)

from twofold.io.jsonfile import save
from twofold.model.core import Model

BOARDS = "() => [...document.querySelectorAll('#exploded .billboard')].map((g) => g.dataset.stroke)"
CROSS = """(id) => { const b = document.querySelector(`#exploded .billboard[data-stroke="${id}"] .anchor line`);
  return [Number(b.getAttribute('x1')) + 4, Number(b.getAttribute('y1'))]; }"""


@pytest.fixture
def model_file(tmp_path: Path, head_model: Model) -> Path:
    path = tmp_path / "head.json"
    save(head_model, path)
    return path


def drag(pg: object, selector: str, dx_fraction: float, dy_fraction: float = 0.0) -> None:
    box = pg.locator(selector).bounding_box()  # type: ignore[attr-defined]
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    pg.mouse.move(x, y)  # type: ignore[attr-defined]
    pg.mouse.down()  # type: ignore[attr-defined]
    for i in range(1, 11):
        pg.mouse.move(x + box["width"] * dx_fraction * i / 10, y + box["height"] * dy_fraction * i / 10)  # type: ignore[attr-defined]
    pg.mouse.up()  # type: ignore[attr-defined]


def test_exploded_view_shows_billboards_at_their_anchors_and_orbits(page: tuple[object, list[str]],
                                                                    server: object) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    pg.locator("#exploded-details summary").click()
    pg.wait_for_selector("#exploded .billboard")
    _, _, model = server.app.state.session.current()  # type: ignore[attr-defined]
    front_order = list(model.pose(0, 0).order)
    boards = pg.evaluate(BOARDS)
    assert sorted(boards) == sorted(front_order)
    assert pg.locator("#exploded .billboard .picture").count() == len(front_order)
    assert pg.locator("#exploded .billboard .board").count() == len(front_order)
    assert pg.locator("#exploded .billboard .anchor").count() == len(front_order)
    # seen from the default orbit (a little round and above), the nose is in front of the head: painted after it
    assert boards.index("nose") > boards.index("head")
    # the anchors: the ears are at (±70, −50, 0), so left and right of the head's, and above it
    head, left, right = (pg.evaluate(CROSS, s) for s in ("head", "ear_left", "ear_right"))
    assert left[0] < head[0] < right[0] and left[1] < head[1] and right[1] < head[1]
    pg.locator("#exploded").scroll_into_view_if_needed()
    pg.screenshot(path=str(SHOTS / "twofold-editor-exploded.png"))

    # orbit most of half a turn (two drags across the view): now the nose is behind the head
    before = pg.locator("#exploded-out").text_content()
    drag(pg, "#exploded", 0.49)
    assert pg.locator("#exploded-out").text_content() != before
    drag(pg, "#exploded", 0.49)
    boards = pg.evaluate(BOARDS)
    assert boards.index("nose") < boards.index("head")
    left, right = pg.evaluate(CROSS, "ear_left"), pg.evaluate(CROSS, "ear_right")
    assert left[0] > right[0]  # seen from behind, left and right swap
    pg.screenshot(path=str(SHOTS / "twofold-editor-exploded-behind.png"))
    pg.locator("#exploded-reset").click()
    boards = pg.evaluate(BOARDS)
    assert boards.index("nose") > boards.index("head")

    # another view of the model: the billboards are those of the new view (the side view hides an ear)
    pg.locator('.viewgrid .lattice circle[data-yaw="90"][data-pitch="0"]').click()
    pg.wait_for_selector('#picture[data-yaw="90"]')
    side_order = list(model.pose(90, 0).order)
    pg.wait_for_function(f"(want) => ({BOARDS})().sort().join() === want", arg=",".join(sorted(side_order)))
    # billboards can be hidden, the anchors stay
    pg.locator("#exploded-boards").uncheck()
    assert pg.locator("#exploded .board").count() == 0
    assert pg.locator("#exploded .anchor").count() == len(side_order)
    assert errors == []
