"""The standalone HTML viewer: sampled views, and the page itself in headless Chromium turned by a
scripted drag, its picture compared with twofold's own PNGs of the views it shows."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from export_support import assert_close, browser_support, check_refused
from PIL import Image

from twofold.cli import main
from twofold.errors import RenderError
from twofold.export.viewer import DRAG_DEG_PER_PX, view_grid
from twofold.io.jsonfile import load
from twofold.samples import sample_path
from twofold.turntable import turntable

#: the page's SVG against twofold's PNG, both blurred by a 1 px Gaussian (antialiasing differs): the mean
#: absolute difference of the channels (0..255) and the share of pixels off by more than 40 in a channel
#: (see `export_support.assert_close`)
MEAN_TOLERANCE = 3.0
SHARE_TOLERANCE = 0.01


def test_the_grid_samples_yaws_pitches_either_side_of_zero_and_the_animation() -> None:
    head = load(sample_path("head"))
    grid = view_grid(head, yaw_step=30, pitch_step=40)
    assert grid.yaws == tuple(float(30 * k) for k in range(12))
    assert grid.pitches == (-80.0, -40.0, 0.0, 40.0, 80.0) and grid.times == (0.0,)
    hand = view_grid(load(sample_path("hand")), 90, 90, frames=3)
    assert hand.times == (0.0, 0.5, 1.0) and hand.index(1, 2, 1) == (1 * 3 + 2) * 4 + 1
    with pytest.raises(RenderError, match="no animation"):
        view_grid(head, frames=2)
    with pytest.raises(RenderError, match="greater than 0"):
        view_grid(head, yaw_step=0.0)


@pytest.mark.parametrize("argv, code, message", [
    (["export", "html", "head", "-o", "v.html", "--size", "0"], 2, "must be at least 1, got 0"),
    (["export", "html", "EMPTY", "-o", "v.html"], 1, "the model has no strokes"),
    (["export", "html", "head", "-o", "v.svg"], 1, "a viewer is written to a .html or .htm file"),
    (["export", "html", "house-flyby", "-o", "v.html"], 1, "this is a scene, and this export takes a model"),
    (["export", "html", "head", "-o", "v.html", "--yaw-step", "0"], 2, "must be greater than 0"),
])
def test_bad_input_is_refused_with_a_message_and_nothing_written(
        argv: list[str], code: int, message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    check_refused(argv, code, message, tmp_path, capsys, monkeypatch)


def _close(got: np.ndarray, want: np.ndarray, what: str) -> None:
    assert_close(got, want, MEAN_TOLERANCE, SHARE_TOLERANCE, what)


def test_the_page_turns_by_dragging_and_shows_twofolds_views(tmp_path: Path) -> None:
    bs = browser_support()
    page_file = tmp_path / "head.html"
    assert main(["export", "html", "head", "-o", str(page_file), "--yaw-step", "30", "--pitch-step", "45",
                 "--size", "256"]) == 0
    text = page_file.read_text("utf-8")
    assert "http://" not in text.replace("http://www.w3.org/2000/svg", "") and "https://" not in text
    assert len(text) < 400_000, "the head's 60 views should stay small"
    head = load(sample_path("head"))
    # the page poses each turn with hysteresis from yaw 0, as a turntable does
    turn = list(turntable(head, frames=12, pitch=0.0))

    with bs.sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=bs.CHROMIUM, args=bs.ARGS, headless=True)
        try:
            pg = b.new_page(viewport={"width": 600, "height": 500})
            errors: list[str] = []
            pg.on("pageerror", lambda e: errors.append(str(e)))
            pg.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            pg.route("**/*", lambda route: route.abort() if not route.request.url.startswith("file:")
                     else route.continue_())  # the page must need nothing from a network
            pg.goto(page_file.as_uri())
            pg.wait_for_selector("#view[data-ready='1']")
            view = pg.locator("#view")

            def shot() -> np.ndarray:
                return np.asarray(Image.open(io.BytesIO(view.screenshot())).convert("RGB"), dtype=float)

            front = shot()
            assert (view.get_attribute("data-yaw"), view.get_attribute("data-pitch")) == ("0", "0")
            box = view.bounding_box()
            assert box is not None
            x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
            dx = 64.0 / DRAG_DEG_PER_PX  # a drag of 64°, whose nearest sampled yaw is 60°
            pg.mouse.move(x, y)
            pg.mouse.down()
            for k in range(1, 9):
                pg.mouse.move(x + dx * k / 8, y)
            pg.mouse.up()
            assert view.get_attribute("data-yaw") == "60" and view.get_attribute("data-pitch") == "0"
            turned = shot()
            assert not errors, errors
        finally:
            b.close()
    Image.fromarray(np.hstack([front, turned]).astype(np.uint8)).save(bs.SHOTS / "twofold-viewer-head.png")
    _close(front, turn[0].to_rgba(256)[..., :3].astype(float), "yaw 0")
    _close(turned, turn[2].to_rgba(256)[..., :3].astype(float), "yaw 60")
    assert float(np.abs(front - turned).mean()) > 5.0, "the drag should have turned the model"


def test_the_play_button_steps_through_the_animation(tmp_path: Path) -> None:
    bs = browser_support()
    page_file = tmp_path / "hand.html"
    assert main(["export", "html", "hand", "-o", str(page_file), "--yaw-step", "180", "--pitch-step", "90",
                 "--frames", "3", "--size", "128"]) == 0
    with bs.sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=bs.CHROMIUM, args=bs.ARGS, headless=True)
        try:
            pg = b.new_page()
            pg.goto(page_file.as_uri())
            pg.wait_for_selector("#view[data-ready='1']")
            assert pg.locator("#view").get_attribute("data-time") == "0"
            before = pg.locator("#art").inner_html()
            pg.click("#play")
            pg.wait_for_function("document.getElementById('view').dataset.time !== '0'", timeout=5000)
            assert pg.locator("#view").get_attribute("data-time") == "0.5"
            assert pg.locator("#art").inner_html() != before
        finally:
            b.close()
