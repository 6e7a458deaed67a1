"""The editor page end to end under harsh conditions, in real headless Chromium (Debian's ``chromium``).

- The server is killed (SIGKILL, no chance to write on its way out) while edits are being made in the page:
  the model file is left valid, and holds every edit made more than ~1.5 s before the kill (autosave is
  due within a second of an edit).
- Redraw in a view: dragging a handle of a stroke in the side view, where it has no drawn key, adds a key
  there and leaves the front key and the front picture as they were.

Skipped, with the reason, where Playwright's Python package or the browser is missing (as
``test_editor_page.py``). Never runs ``playwright install``: the browser is the system's.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from importlib import resources
from pathlib import Path

import pytest
from browser_support import SHOTS, VIEWPORT, browser, canvas_mapping, drag_handle, on_disk, page, server, wait_until  # noqa: F401

import twofold
from twofold.editor.server import new_token
from twofold.editor.session import backup_path

#: edits acknowledged this long before the kill must be on disk (autosave is due within a second)
SAFE_S = 1.5

SERVE = ("import sys\n"
         "from twofold.editor.server import run_editor\n"
         "run_editor(sys.argv[1], port=0, open_browser=False, token=sys.argv[2])\n")


class ServerProcess:
    """`run_editor` in a process of its own, to be killed with SIGKILL."""

    def __init__(self, model: Path, token: str) -> None:
        self.proc = subprocess.Popen([sys.executable, "-c", SERVE, str(model), token], stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True, cwd=model.parent)
        self.url = ""
        lines: list[str] = []
        end = time.monotonic() + 20
        while time.monotonic() < end:
            line = self.proc.stdout.readline()  # type: ignore[union-attr]
            if not line:
                break
            lines.append(line)
            found = re.search(r"http://\S+\?token=\S+", line)
            if found:
                self.url = found.group(0)
                break
        if not self.url:
            self.kill()
            pytest.fail("the editor server printed no URL:\n" + "".join(lines))
        # keep its pipe drained (it prints little, but it must never block on a full pipe)
        threading.Thread(target=self.proc.stdout.read, daemon=True).start()  # type: ignore[union-attr]

    def kill(self) -> float:
        """SIGKILL it now; returns when (time.monotonic()) the signal was sent."""
        at = time.monotonic()
        if self.proc.poll() is None:
            os.kill(self.proc.pid, signal.SIGKILL)
        self.proc.wait(10)
        return at


def stroke_points(n: int) -> list[tuple[float, float]]:
    """The canvas pixels of the handles of the n-th stroke drawn: small triangles on a 6 × 4 lattice."""
    x, y = 80 + 70 * (n % 6), 80 + 90 * ((n // 6) % 4)
    return [(x, y), (x + 45, y + 10), (x + 15, y + 50)]


def test_killing_the_server_during_edits_leaves_the_file_valid_with_the_older_edits(
        browser: object, tmp_path: Path) -> None:
    model = tmp_path / "crash.json"  # a new model: every stroke on disk was drawn by this test
    token = new_token()
    drawn = 0  # strokes drawn so far, over both servers
    for round_, mode in enumerate(("after an edit", "mid-way")):
        server = ServerProcess(model, token)
        try:
            pg = browser.new_page(viewport=VIEWPORT)  # type: ignore[attr-defined]
            pg.goto(server.url)
            pg.wait_for_selector("#picture")
            # the restarted server shows what was on disk
            pg.wait_for_function(f"() => document.querySelectorAll('#strokes li').length === {drawn}")
            pg.wait_for_selector('#picture[data-revision="0"]')
            scale, left, top, _, _ = canvas_mapping(pg)
            acked: list[float] = []  # when the page showed each stroke of this round as applied
            start = time.monotonic()
            kill_at = None
            while kill_at is None:
                n = drawn + len(acked)
                pg.locator("body").press("n")
                pg.wait_for_selector("#canvas.drawing")
                points = stroke_points(n)
                for i, (x, y) in enumerate(points):
                    pg.mouse.click(left + scale * x, top + scale * y)
                    if mode == "mid-way" and time.monotonic() - start > 2.5 and i == 1:
                        # kill while a stroke is half drawn, right after the previous one was sent
                        kill_at = server.kill()
                        break
                if kill_at is not None:
                    break
                pg.keyboard.press("Enter")
                if mode == "mid-way" and len(acked) >= 1 and time.monotonic() - start > 2.0 and n % 2:
                    # or with the edit just sent, not yet answered
                    kill_at = server.kill()
                    break
                pg.wait_for_selector(f'#picture[data-revision="{len(acked) + 1}"]', timeout=5000)
                acked.append(time.monotonic())
                if mode == "after an edit" and time.monotonic() - start > 2.5:
                    kill_at = server.kill()
            assert server.proc.returncode == -signal.SIGKILL
            pg.screenshot(path=str(SHOTS / f"twofold-editor-killed-{round_}.png"))
            pg.close()
        finally:
            server.kill()
        # the file is valid: JSON that twofold loads, and so is its backup if there is one
        document = on_disk(model)
        assert document is not None, f"{model} is missing or not JSON after the kill ({mode})"
        twofold.load(model)
        if backup_path(model).exists():
            twofold.load(backup_path(model))
        assert not [p.name for p in tmp_path.iterdir() if p.name not in (model.name, backup_path(model).name)], \
            "a temporary file was left beside the model"
        strokes = document["strokes"]
        must = drawn + sum(1 for t in acked if t < kill_at - SAFE_S)
        assert len(acked) >= 3, f"too few edits before the kill ({mode}): {len(acked)}"
        assert must <= len(strokes) <= drawn + len(acked) + 1, (mode, must, len(strokes), drawn, len(acked))
        # the strokes on disk are those drawn, in order, with their handles where they were clicked
        for n, stroke in enumerate(strokes):
            [key] = stroke["keys"]
            (x0, y0), (e0, f0) = key["points"][0], stroke_points(n)[0]
            # (relative to the first handle, the key's origin being the canvas centre; within 2 px, as clicks
            # land on whole page pixels)
            assert len(key["points"]) == 3
            for (x, y), (e, f) in zip(key["points"], stroke_points(n)):
                assert abs((x - x0) - (e - e0)) <= 2 and abs((y - y0) - (f - f0)) <= 2, (n, key)
        print(f"killed {mode}: {len(acked)} strokes drawn this round, {len(strokes) - drawn} on disk, "
              f"{must - drawn} required (acknowledged > {SAFE_S} s before the kill)")
        drawn = len(strokes)
    # a last server starts on the file the second kill left, and shows it
    server = ServerProcess(model, token)
    try:
        pg = browser.new_page(viewport=VIEWPORT)  # type: ignore[attr-defined]
        pg.goto(server.url)
        pg.wait_for_function(f"() => document.querySelectorAll('#strokes li').length === {drawn}")
        pg.wait_for_function(f"() => document.querySelectorAll('#picture [data-stroke]').length === {drawn}")
        pg.screenshot(path=str(SHOTS / "twofold-editor-after-kills.png"))
    finally:
        server.kill()


@pytest.fixture
def model_file(head_file: tuple[Path, dict]) -> Path:
    """The file the `server` fixture serves: the head less its nose's side key."""
    return head_file[0]


@pytest.fixture
def head_file(tmp_path: Path) -> tuple[Path, dict]:
    """The bundled head, less the nose's side key (every stroke of the sample has one at yaw 90)."""
    with resources.as_file(resources.files("twofold.samples").joinpath("head.json")) as sample:
        document = json.loads(Path(sample).read_text("utf-8"))
    nose = next(s for s in document["strokes"] if s["id"] == "nose")
    nose["keys"] = [k for k in nose["keys"] if (k["yaw"], k["pitch"]) != (90, 0)]
    path = tmp_path / "head.json"
    path.write_text(json.dumps(document, indent=1), "utf-8")
    twofold.load(path)
    return path, document


def picture_markup(pg: object) -> str:
    """The picture's SVG, less the revision it was drawn at."""
    html = pg.locator("#picture").evaluate("e => e.outerHTML")  # type: ignore[attr-defined]
    return unselected(re.sub(r'\sdata-revision="\d+"', "", html))


def unselected(html: str) -> str:
    """The markup less the selected stroke's highlight (a class the page adds; not part of the picture)."""
    return html.replace(' class="selected"', "")


def strokes_markup(pg: object) -> list[str]:
    """Each stroke's element in the picture, in stroke-id order (not paint order)."""
    return sorted(unselected(h) for h in pg.evaluate(  # type: ignore[attr-defined]
        "() => [...document.querySelectorAll('#picture [data-stroke]')].map(e => e.outerHTML)"))


def view(pg: object, yaw: int) -> None:
    """Click the grid point (yaw, 0) (through a key's mark, which lies over it) and wait for its picture."""
    pg.locator(f'.viewgrid .lattice circle[data-yaw="{yaw}"][data-pitch="0"]').click(force=True)  # type: ignore[attr-defined]
    pg.wait_for_selector(f'#picture[data-yaw="{yaw}"][data-pitch="0"]')  # type: ignore[attr-defined]


def test_redrawing_in_the_side_view_adds_a_key_there_and_leaves_the_front(
        page: tuple[object, list[str]], head_file: tuple[Path, dict]) -> None:
    model, document = head_file
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    pg.wait_for_selector('#picture[data-yaw="0"][data-pitch="0"]')
    strokes_markup_front = strokes_markup(pg)
    before = next(s for s in document["strokes"] if s["id"] == "nose")
    view(pg, 90)
    view(pg, 0)
    front = picture_markup(pg)

    # the side view, on the grid; the nose has no drawn key there
    view(pg, 90)
    side = picture_markup(pg)
    assert side != front
    pg.locator('#strokes li[data-stroke="nose"]').click()
    pg.wait_for_selector("#handles .handle")
    assert "no key at this view" in pg.locator("#selection-info").text_content()

    # drag its first handle: on release a key is made here from the shape shown, and moved
    drag_handle(pg, 0, (-5, 4))
    pg.wait_for_selector('#picture[data-revision="1"]')
    assert "drawn key" in pg.locator("#selection-info").text_content()
    assert picture_markup(pg) != side

    def nose_on_disk() -> dict:
        return next(s for s in (on_disk(model) or {"strokes": []})["strokes"] if s["id"] == "nose")

    wait_until(lambda: any((k["yaw"], k["pitch"]) == (90, 0) for k in nose_on_disk()["keys"]))
    twofold.load(model)
    after = nose_on_disk()
    [new] = [k for k in after["keys"] if (k["yaw"], k["pitch"]) == (90, 0)]
    assert new.get("time", 0) == 0
    assert len(new["points"]) == len(before["keys"][0]["points"])
    # every key it had is as it was, the front one first of all
    assert [k for k in after["keys"] if k is not new] == before["keys"]
    assert next(k for k in after["keys"] if (k["yaw"], k["pitch"]) == (0, 0)) == before["keys"][0]
    # and nothing else in the file changed
    saved = on_disk(model)
    assert [s for s in saved["strokes"] if s["id"] != "nose"] == \
        [s for s in document["strokes"] if s["id"] != "nose"]
    pg.screenshot(path=str(SHOTS / "twofold-editor-side-key.png"))

    # browse the grid back to the front: the picture there is the one before the edit
    view(pg, 0)
    pg.wait_for_selector('#picture[data-revision="1"]')
    assert strokes_markup(pg) == strokes_markup_front
    # the paint order too, compared with the front reached the same way (0 -> 90 -> 0): the depth order's
    # hysteresis keeps the order of the previous view between strokes of equal depth (the mirror pairs)
    assert picture_markup(pg) == front
    pg.screenshot(path=str(SHOTS / "twofold-editor-front-after-side-key.png"))
    assert errors == []
