"""The editor page's status line tells the truth about the file on disk, whatever order the server's news
comes in, in real headless Chromium (Debian's ``chromium``).

Skipped, with the reason, where Playwright's Python package or the browser is missing.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
from browser_support import SAVED_STATUS, browser, draw_stroke, on_disk, page, server, wait_until  # noqa: F401

@pytest.fixture
def model_file(tmp_path: Path) -> Path:
    return tmp_path / "note.json"  # does not exist: the editor starts a new model


def test_saved_is_shown_when_the_save_comes_before_the_model_it_saved(page: tuple[object, list[str]],
                                                                      server: object, model_file: Path) -> None:
    # After an edit the page asks for the model. Here the answer, given before the autosave (0.2 s
    # later), reaches the page only after the server's "saved" event, and the server's news of the new
    # revision comes after that answer (as when it loses the race with the edit's own reply): the page
    # must not go on saying "unsaved" about a file that is saved.
    pg, errors = page
    late_news: list[str] = []
    sockets: list[object] = []

    def socket(ws: object) -> None:
        sockets.append(ws)
        upstream = ws.connect_to_server()  # type: ignore[attr-defined]

        def down(message: str | bytes) -> None:
            event = json.loads(message)
            if event.get("type") == "revision" and event.get("revision") == 2:
                late_news.append(message)  # type: ignore[arg-type]
            else:
                ws.send(message)  # type: ignore[attr-defined]

        upstream.on_message(down)
        ws.on_message(upstream.send)  # type: ignore[attr-defined]

    pg.route_web_socket("**/ws", socket)  # type: ignore[attr-defined]
    pg.reload()  # type: ignore[attr-defined]
    pg.wait_for_selector("#picture")  # type: ignore[attr-defined]
    pg.wait_for_load_state("networkidle")  # type: ignore[attr-defined]
    draw_stroke(pg, [(150, 150), (250, 120), (300, 220), (170, 260)])  # the first edit writes the file
    pg.wait_for_selector('#picture[data-revision="1"]')  # type: ignore[attr-defined]
    pg.wait_for_function(SAVED_STATUS, timeout=5000)  # type: ignore[attr-defined]

    held: list[dict] = []

    def late(route: object) -> None:
        answer = route.fetch()  # type: ignore[attr-defined]
        held.append(answer.json())
        time.sleep(0.8)  # the autosave is due 0.2 s after the edit
        route.fulfill(response=answer)  # type: ignore[attr-defined]
        for message in late_news:
            sockets[-1].send(message)  # type: ignore[attr-defined]
        late_news.clear()

    pg.route("**/api/model", late)  # type: ignore[attr-defined]
    draw_stroke(pg, [(300, 280), (400, 300), (380, 400), (310, 380)])
    # (waiting in Playwright, so that it serves the routes as the page uses them)
    pg.wait_for_selector('#picture[data-revision="2"]')  # type: ignore[attr-defined]
    assert held and held[0]["revision"] == 2 and held[0]["dirty"], "the model was answered before the save"
    wait_until(lambda: len((on_disk(model_file) or {}).get("strokes", [])) == 2)
    pg.wait_for_function(SAVED_STATUS, timeout=5000)  # type: ignore[attr-defined]
    assert not errors
