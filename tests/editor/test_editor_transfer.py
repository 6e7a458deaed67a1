"""Import and export from the editor page, in real headless Chromium (Debian's ``chromium``).

Skipped, with the reason, where Playwright's Python package or the browser is missing. Never runs
``playwright install``: the browser is the system's.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from browser_support import SHOTS, browser, page, server  # noqa: F401  (fixtures)

from twofold.io.jsonfile import save
from twofold.model.core import Model

FIXTURES = Path(__file__).resolve().parents[1] / "io" / "fixtures"


@pytest.fixture
def model_file(tmp_path: Path, head_model: Model) -> Path:
    folder = tmp_path / "model"
    folder.mkdir()
    path = folder / "head.json"
    save(head_model, path)
    for name in ("basic_front.svg", "basic_side.svg"):
        shutil.copy(FIXTURES / "svg" / name, folder / name)
    return path


def test_import_into_the_model_from_the_page_and_undo(page: tuple[object, list[str]], server: object,
                                                      model_file: Path, tmp_path: Path) -> None:
    pg, errors = page
    session = server.app.state.session  # type: ignore[attr-defined]
    pg.wait_for_selector("#picture path[data-stroke]")
    head_ids = [s["id"] for s in session.snapshot().document["strokes"]]
    # the folder's files are listed
    pg.wait_for_selector('#import-files option[value="basic_side.svg"]', state="attached")
    # a designer file from elsewhere on this computer: uploaded into the model's folder, then imported
    elsewhere = tmp_path / "downloads"
    elsewhere.mkdir()
    shutil.copy(FIXTURES / "rivers" / "two-billboards.xml", elsewhere / "designer.xml")
    (model_file.parent / "designer.xml").write_text("<taken/>")  # a file of that name stays as it is
    pg.locator("#import-upload").set_input_files(str(elsewhere / "designer.xml"))
    pg.wait_for_selector('#import-files option[value="designer-2.xml"]:checked', state="attached")
    assert (model_file.parent / "designer-2.xml").read_bytes() == (elsewhere / "designer.xml").read_bytes()
    assert (model_file.parent / "designer.xml").read_text() == "<taken/>"
    assert pg.locator("#import-go").is_enabled()
    pg.locator("#import-mode").select_option("add")
    pg.locator("#import-go").click()
    pg.wait_for_selector('#picture[data-revision="1"]')
    ids = [s["id"] for s in session.snapshot().document["strokes"]]
    assert ids[:len(head_ids)] == head_ids and len(ids) > len(head_ids)
    assert pg.locator("#strokes li").count() == len(ids)
    assert "Added" in pg.locator("#message").text_content()
    pg.screenshot(path=str(SHOTS / "twofold-editor-imported.png"))
    # one change: one undo takes it all back
    pg.keyboard.press("Control+z")
    pg.wait_for_selector('#picture[data-revision="2"]')
    assert [s["id"] for s in session.snapshot().document["strokes"]] == head_ids

    # two SVG key views, their views guessed from the names; replacing the model
    pg.locator("#import-files").select_option(["basic_front.svg", "basic_side.svg"])
    rows = pg.locator("#import-views .import-view")
    assert rows.count() == 2
    views = [(r.get_attribute("data-path"), r.locator(".yaw").input_value(), r.locator(".pitch").input_value())
             for r in rows.all()]
    assert views == [("basic_front.svg", "0", "0"), ("basic_side.svg", "90", "0")]
    # a designer file and SVGs at once is not one import
    pg.locator("#import-files").select_option(["basic_front.svg", "designer-2.xml"])
    assert not pg.locator("#import-go").is_enabled()
    pg.locator("#import-files").select_option(["basic_front.svg", "basic_side.svg"])
    pg.locator("#import-mode").select_option("replace")
    pg.locator("#import-go").click()
    pg.wait_for_selector('#picture[data-revision="3"]')
    doc = session.snapshot().document
    assert not set(head_ids) & {s["id"] for s in doc["strokes"]}
    assert {(k["yaw"], k["pitch"]) for s in doc["strokes"] for k in s["keys"]} == {(0, 0), (90, 0)}
    assert errors == []


def test_export_downloads_the_view_and_a_turntable(page: tuple[object, list[str]], model_file: Path) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    listed = sorted(p.name for p in model_file.parent.iterdir())
    pg.locator('.viewgrid .lattice circle[data-yaw="45"][data-pitch="-18"]').click()
    pg.wait_for_selector('#picture[data-yaw="45"][data-pitch="-18"]')
    with pg.expect_download() as info:
        pg.locator("#export-svg").click()
    download = info.value
    assert download.suggested_filename == "head-yaw45-pitch-18.svg"
    svg = Path(download.path()).read_text("utf-8")
    assert "<svg" in svg and 'data-stroke="nose"' in svg
    pg.locator("#export-size").fill("128")
    with pg.expect_download() as info:
        pg.locator("#export-png").click()
    png = Path(info.value.path()).read_bytes()
    assert png.startswith(b"\x89PNG") and int.from_bytes(png[16:20], "big") == 128
    pg.locator("#export-frames").fill("6")
    with pg.expect_download(timeout=60_000) as info:
        pg.locator("#export-gif").click()
    assert info.value.suggested_filename == "head-turntable-pitch-18.gif"
    assert Path(info.value.path()).read_bytes().startswith(b"GIF8")
    pg.wait_for_function("() => document.querySelector('#message').textContent.startsWith('Downloaded')")
    assert sorted(p.name for p in model_file.parent.iterdir()) == listed  # nothing written in the folder
    assert errors == []
