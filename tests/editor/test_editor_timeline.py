"""The editor page's timeline and turntable, in real headless Chromium (Debian's ``chromium``).

Skipped, with the reason, where Playwright's Python package or the browser is missing. Never runs
``playwright install``: the browser is the system's.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from browser_support import SHOTS, browser, drag_handle, on_disk, page, server, wait_until  # noqa: F401  (fixtures)

from twofold.io.jsonfile import save
from twofold.model.core import Model

# every view the canvas shows, as "yaw,pitch", collected by the page from the picture's attributes
WATCH = """() => {
  window.__views = [];
  new MutationObserver(() => {
    const p = document.querySelector('#picture');
    if (p) window.__views.push(`${p.dataset.yaw},${p.dataset.pitch}`);
  }).observe(document.querySelector('#canvas'), {childList: true});
}"""


@pytest.fixture
def model_file(tmp_path: Path, head_model: Model) -> Path:
    path = tmp_path / "head.json"
    save(head_model, path)
    return path


# the canvas's geometry: every path's outline (classes such as the selection's left out)
OUTLINES = "[...document.querySelectorAll('#picture path')].map((p) => p.getAttribute('d')).join('|')"


def picture(pg: object) -> str:
    return pg.evaluate(f"() => {OUTLINES}")  # type: ignore[attr-defined]


def set_field(pg: object, selector: str, value: object) -> None:
    pg.locator(selector).fill(str(value))  # type: ignore[attr-defined]
    pg.locator(selector).press("Enter")  # type: ignore[attr-defined]


def test_timeline_frames_redraw_at_a_frame_and_play(page: tuple[object, list[str]], server: object,
                                                    model_file: Path) -> None:
    pg, errors = page
    session = server.app.state.session  # type: ignore[attr-defined]
    pg.wait_for_selector("#picture path[data-stroke]")
    # no timeline yet: as long as the keys (all at time 0)
    assert pg.locator("#timeline-frames").input_value() == "1"
    set_field(pg, "#timeline-frames", 12)
    pg.wait_for_selector('#picture[data-revision="1"]')
    assert session.snapshot().document["timeline"] == {"frames": 12, "fps": 12}
    assert pg.locator("#timeline-strip .cell").count() == 12
    set_field(pg, "#timeline-fps", 6)
    pg.wait_for_selector('#picture[data-revision="2"]')
    assert session.snapshot().document["timeline"] == {"frames": 12, "fps": 6}
    front_at_0 = picture(pg)

    # frame 6: the same picture (no key there yet); drag a nose handle: a key at time 6 in this view
    set_field(pg, "#timeline-frame", 6)
    pg.wait_for_function("() => document.querySelector('#timeline-out').textContent.startsWith('frame 6 ')")
    pg.locator('#strokes li[data-stroke="nose"]').click()
    pg.wait_for_selector("#handles .handle")
    assert "no key at this view" in pg.locator("#selection-info").text_content()
    nose_before = next(s for s in session.snapshot().document["strokes"] if s["id"] == "nose")
    drag_handle(pg, 0, (5, -6))
    pg.wait_for_selector('#picture[data-revision="3"]')
    nose = next(s for s in session.snapshot().document["strokes"] if s["id"] == "nose")
    assert len(nose["keys"]) == len(nose_before["keys"]) + 1
    new = nose["keys"][-1]
    assert (new["yaw"], new["pitch"], new["time"]) == (0, 0, 6)
    assert nose["keys"][:-1] == nose_before["keys"]  # the keys at time 0 are as they were
    at_6 = picture(pg)
    assert at_6 != front_at_0
    pg.wait_for_selector('#timeline-strip .cell.stroke-key[data-frame="6"]')
    # on the grid, the nose's keys at time 0 are faded at frame 6; its new key is not
    assert pg.locator(".viewgrid .keys .drawn:not(.other-time)").count() >= 1
    assert pg.locator(".viewgrid .keys .drawn.other-time").count() >= 1
    pg.screenshot(path=str(SHOTS / "twofold-editor-timeline.png"))

    # the frames between are in-betweens; frame 0 is as it was
    pg.locator("#timeline-prev").click()
    pg.wait_for_function("() => document.querySelector('#timeline-out').textContent.startsWith('frame 5 ')")
    pg.wait_for_function(f"(before) => {OUTLINES} !== before", arg=at_6)
    assert picture(pg) not in (at_6, front_at_0)
    pg.locator("#timeline-strip .cell[data-frame='0']").click()
    pg.wait_for_function("() => document.querySelector('#timeline-out').textContent.startsWith('frame 0 ')")
    pg.wait_for_function(f"(want) => {OUTLINES} === want", arg=front_at_0)

    # play runs through the frames, looping; stop stops
    pg.evaluate("""() => { window.__frames = new Set();
      new MutationObserver(() => window.__frames.add(document.querySelector('#timeline-out').textContent))
        .observe(document.querySelector('#timeline-out'), {childList: true, characterData: true, subtree: true}); }""")
    pg.locator("#timeline-play").click()
    assert pg.locator("#timeline-play").text_content() == "Stop"
    pg.wait_for_function("() => window.__frames.size >= 8", timeout=10_000)
    pg.locator("#timeline-play").click()
    assert pg.locator("#timeline-play").text_content() == "Play"
    stopped = pg.locator("#timeline-out").text_content()
    pg.wait_for_timeout(600)
    assert pg.locator("#timeline-out").text_content() == stopped

    # saved, and there after a reload
    wait_until(lambda: (on_disk(model_file) or {}).get("timeline") == {"frames": 12, "fps": 6})
    pg.reload()
    pg.wait_for_selector("#picture path[data-stroke]")
    assert pg.locator("#timeline-frames").input_value() == "12"
    assert pg.locator("#timeline-fps").input_value() == "6"
    # a frame count the format refuses is not sent
    set_field(pg, "#timeline-frames", 0)
    pg.wait_for_selector("#message.error")
    assert session.snapshot().document["timeline"]["frames"] == 12
    assert errors == []


def test_turntable_turns_once_round_at_the_pitch_and_stops(page: tuple[object, list[str]]) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    pg.locator('.viewgrid .lattice circle[data-yaw="0"][data-pitch="-18"]').click()
    pg.wait_for_selector('#picture[data-yaw="0"][data-pitch="-18"]')
    pg.evaluate(WATCH)
    set_field(pg, "#turntable-steps", 12)
    set_field(pg, "#turntable-seconds", 1.5)
    pg.locator("#turntable-play").click()
    assert pg.locator("#turntable-play").text_content() == "Stop"
    pg.screenshot(path=str(SHOTS / "twofold-editor-turntable.png"))
    # one turn, then it stops where it began
    pg.wait_for_function("() => document.querySelector('#turntable-play').textContent === 'Play turn'",
                         timeout=10_000)
    pg.wait_for_selector('#picture[data-yaw="0"][data-pitch="-18"]')
    views = pg.evaluate("window.__views")
    yaws = {float(v.split(",")[0]) for v in views}
    assert {v.split(",")[1] for v in views} == {"-18"}
    assert len(yaws) >= 6, views  # most of the 12 steps were shown (a slow pose may skip one)
    assert yaws <= {((30 * i + 180) % 360) - 180 for i in range(12)}
    # looping, it goes on until stopped; a view picked on the grid stops it too
    pg.locator("#turntable-loop").check()
    pg.locator("#turntable-play").click()
    pg.wait_for_timeout(2000)
    assert pg.locator("#turntable-play").text_content() == "Stop"
    pg.locator('.viewgrid .lattice circle[data-yaw="90"][data-pitch="0"]').click()
    pg.wait_for_function("() => document.querySelector('#turntable-play').textContent === 'Play turn'")
    pg.wait_for_selector('#picture[data-yaw="90"][data-pitch="0"]')
    pg.wait_for_timeout(300)
    assert pg.locator("#picture").get_attribute("data-yaw") == "90"
    assert errors == []
