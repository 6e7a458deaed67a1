"""The stroke switches, style editing, Boolean expressions, grouping and ungrouping, in real headless Chromium.

Skipped, with the reason, where Playwright's Python package or the browser is missing (see
``browser_support.py``). Every change goes through the server's operations, so each is one undo step.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from browser_support import SHOTS, browser, on_disk, page, server, wait_until  # noqa: F401  (fixtures)
from editor_samples import sample_copy


@pytest.fixture
def model_file(tmp_path: Path) -> Path:
    return sample_copy(tmp_path)


def doc_of(server: object) -> dict:
    return server.app.state.session.snapshot().document  # type: ignore[attr-defined]


def stroke_of(server: object, sid: str) -> dict:
    return next(s for s in doc_of(server)["strokes"] if s["id"] == sid)


def at_revision(pg: object, n: int) -> None:
    pg.wait_for_selector(f'#picture[data-revision="{n}"]')  # type: ignore[attr-defined]


def row(sid: str) -> str:
    return f'#strokes li[data-stroke="{sid}"]'


def test_anchor_symmetric_mirror_and_group_switches(page: tuple[object, list[str]], server: object,
                                                     model_file: Path) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    assert pg.locator(f"{row('nose')} .switch.anchor").get_attribute("aria-pressed") == "true"

    # anchor mode: auto -> none, and the switch says so
    pg.locator(f"{row('nose')} .switch.anchor").click()
    at_revision(pg, 1)
    assert stroke_of(server, "nose")["anchor"] == "none"
    assert pg.locator(f"{row('nose')} .switch.anchor").get_attribute("aria-pressed") == "false"

    # derived symmetric keys: off -> on, the other derive switches kept
    assert stroke_of(server, "ear_l")["derive"]["symmetric"] is False
    pg.locator(f"{row('ear_l')} .switch.symmetric").click()
    at_revision(pg, 2)
    assert stroke_of(server, "ear_l")["derive"] == {"reverse": True, "poles": True, "symmetric": True}

    # a mirror partner: made (a new stroke with mirror_of and no keys, drawn on the canvas), then removed
    assert pg.locator(f"{row('quiff')} .switch.mirror").get_attribute("aria-pressed") == "false"
    before = pg.locator("#picture [data-stroke]").count()
    pg.locator(f"{row('quiff')} .switch.mirror").click()
    at_revision(pg, 3)
    [partner] = [s for s in doc_of(server)["strokes"] if s.get("mirror_of") == "quiff"]
    assert "keys" not in partner and partner["style"] == stroke_of(server, "quiff")["style"]
    pid = partner["id"]
    assert "mirror of quiff" in pg.locator(row(pid)).text_content()
    assert pg.locator(f"{row('quiff')} .switch.mirror").get_attribute("aria-pressed") == "true"
    # a partner takes its source's derived views: its own switch is off
    assert pg.locator(f"{row(pid)} .switch.symmetric").is_disabled()
    assert pg.locator(f'#picture [data-stroke="{pid}"]').count() == 1
    assert pg.locator("#picture [data-stroke]").count() == before + 1
    pg.screenshot(path=str(SHOTS / "twofold-editor-mirror-partner.png"))
    pg.locator(f"{row('quiff')} .switch.mirror").click()
    at_revision(pg, 4)
    assert not any(s.get("mirror_of") == "quiff" for s in doc_of(server)["strokes"])
    # removing a partner that is in a group takes it out of the group too (the format wants members to exist)
    assert pg.locator(f"{row('ear_l')} .switch.mirror").get_attribute("aria-pressed") == "true"
    pg.locator(f"{row('ear_l')} .switch.mirror").click()
    at_revision(pg, 5)
    assert "ear_r" not in [s["id"] for s in doc_of(server)["strokes"]]
    assert {g["id"]: g["strokes"] for g in doc_of(server)["groups"]}["ear_group_r"] == ["ear_r_in"]
    pg.locator("#undo").click()
    at_revision(pg, 6)
    assert {g["id"]: g["strokes"] for g in doc_of(server)["groups"]}["ear_group_r"] == ["ear_r", "ear_r_in"]

    # group: the menu moves nose into an existing group, then out of every group
    pg.locator(f"{row('nose')} select.group").select_option("eye_group_l")
    at_revision(pg, 7)
    groups = {g["id"]: g["strokes"] for g in doc_of(server)["groups"]}
    assert groups["eye_group_l"] == ["eye_l", "pupil_l", "shine_l", "nose"]
    # moving a stroke from one group to another takes it out of the first
    pg.locator(f"{row('nose')} select.group").select_option("ear_group_r")
    at_revision(pg, 8)
    groups = {g["id"]: g["strokes"] for g in doc_of(server)["groups"]}
    assert groups["eye_group_l"] == ["eye_l", "pupil_l", "shine_l"]
    assert groups["ear_group_r"] == ["ear_r", "ear_r_in", "nose"]
    pg.locator(f"{row('nose')} select.group").select_option("")
    at_revision(pg, 9)
    assert all("nose" not in g["strokes"] for g in doc_of(server)["groups"])
    assert pg.locator(f"{row('nose')} select.group").input_value() == ""

    # each switch was one undo step (the removal of ear_r is undone already): six undos leave the anchor's
    # change only
    for n in range(6):
        pg.locator("#undo").click()
        at_revision(pg, 10 + n)
    assert stroke_of(server, "nose")["anchor"] == "none"
    assert stroke_of(server, "ear_l")["derive"]["symmetric"] is False
    pg.locator("#undo").click()
    at_revision(pg, 16)
    assert stroke_of(server, "nose")["anchor"] == "auto"
    wait_until(lambda: (on_disk(model_file) or {}).get("strokes", [{}])[3].get("anchor") == "auto")
    assert errors == []


def test_style_of_the_selected_stroke(page: tuple[object, list[str]], server: object) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    pg.locator(row("mouth")).click()
    pg.wait_for_selector("#stroke-style:not([hidden])")
    assert pg.locator("#style-fill").input_value() == "#a8324a"
    assert pg.locator("#style-width").input_value() == "3"

    pg.locator("#style-fill").fill("#22aa44")
    at_revision(pg, 1)
    assert stroke_of(server, "mouth")["style"]["fill"] == "#22aa44"
    assert pg.locator('#picture [data-stroke="mouth"]').first.get_attribute("fill") == "#22aa44"

    pg.locator("#style-stroke").fill("#0000ff")
    at_revision(pg, 2)
    pg.locator("#style-width").fill("6.5")
    pg.locator("#style-width").press("Enter")
    at_revision(pg, 3)
    pg.locator("#style-opacity").evaluate("e => { e.value = '0.4'; e.dispatchEvent(new Event('change')); }")
    at_revision(pg, 4)
    style = stroke_of(server, "mouth")["style"]
    assert (style["stroke"], style["width"], style["opacity"]) == ("#0000ff", 6.5, 0.4)
    drawn = pg.locator('#picture [data-stroke="mouth"]').first
    assert drawn.get_attribute("stroke") == "#0000ff"
    assert float(drawn.get_attribute("stroke-width")) == pytest.approx(6.5)
    pg.screenshot(path=str(SHOTS / "twofold-editor-style.png"))

    # no fill: unticked, the field is off and the stroke has a null fill
    pg.locator("#style-fill-on").uncheck()
    at_revision(pg, 5)
    assert stroke_of(server, "mouth")["style"]["fill"] is None
    assert pg.locator("#style-fill").is_disabled()
    # a width the format refuses is not sent
    pg.locator("#style-width").fill("-2")
    pg.locator("#style-width").press("Enter")
    pg.wait_for_selector("#message.error")
    assert "width" in pg.locator("#message").text_content()
    assert server.app.state.session.revision == 5  # type: ignore[attr-defined]
    assert pg.locator("#style-width").input_value() == "6.5"
    assert errors == []


def test_boolean_expression_with_live_errors(page: tuple[object, list[str]], server: object) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    pg.locator(row("hair")).click()
    field = pg.locator("#stroke-boolean")
    field.click()
    # typed one key at a time: the server's check answers while typing, with the column of the problem
    field.press_sequentially("hair - (face", delay=20)
    pg.wait_for_function("() => document.querySelector('#boolean-check').textContent.includes(\"')' expected\")")
    check = pg.locator("#boolean-check")
    assert "bad" in check.get_attribute("class")
    text = check.text_content()
    lines = text.split("\n")
    assert lines[0] == "hair - (face"
    assert lines[1] == " " * 12 + "^"  # column 13: the end, where ')' is missing
    assert field.get_attribute("aria-invalid") == "true"
    pg.screenshot(path=str(SHOTS / "twofold-editor-boolean-error.png"))
    field.press_sequentially(" + nosy)", delay=20)
    pg.wait_for_function("() => document.querySelector('#boolean-check').textContent.includes('nosy')")
    assert "column 16" in check.text_content() and "no stroke has the id or name 'nosy'" in check.text_content()
    for _ in range(2):
        field.press("Backspace")
    field.press_sequentially("e)", delay=20)
    pg.wait_for_function("() => document.querySelector('#boolean-check').textContent.startsWith('uses')")
    assert check.text_content() == "uses hair, face, nose"
    assert field.get_attribute("aria-invalid") == "false"
    # nothing is committed while typing
    assert server.app.state.session.revision == 0  # type: ignore[attr-defined]
    field.press("Enter")
    at_revision(pg, 1)
    assert stroke_of(server, "hair")["boolean"] == "hair - (face + nose)"
    pg.screenshot(path=str(SHOTS / "twofold-editor-boolean.png"))
    # a cycle is found while typing too: face's expression may not use hair, which uses face
    pg.locator(row("face")).click()
    field.click()
    field.press_sequentially("face + hair", delay=20)
    pg.wait_for_function("() => document.querySelector('#boolean-check').textContent.includes('cycle')")
    # leaving the field (here: selecting another stroke) sets the expression, but not one with a problem
    pg.locator(row("hair")).click()
    pg.wait_for_selector("#message.error")
    assert "was not set" in pg.locator("#message").text_content() and "cycle" in pg.locator("#message").text_content()
    assert server.app.state.session.revision == 1  # type: ignore[attr-defined]
    assert "boolean" not in stroke_of(server, "face")
    # emptied, the expression is removed
    assert field.input_value() == "hair - (face + nose)"
    field.fill("")
    field.press("Enter")
    at_revision(pg, 2)
    assert "boolean" not in stroke_of(server, "hair")
    assert errors == []


def test_group_and_ungroup_several_strokes(page: tuple[object, list[str]], server: object) -> None:
    pg, errors = page
    pg.wait_for_selector("#picture path[data-stroke]")
    # Shift+click in the list and Ctrl+click on the canvas add strokes to the selection
    pg.locator(row("nose")).click()
    pg.locator(row("eye_l")).click(modifiers=["Shift"])
    pg.locator('#picture [data-stroke="mouth"]').first.click(modifiers=["Control"])
    pg.wait_for_function("() => document.querySelector('#chosen-count').textContent === '3 selected'")
    assert pg.locator("#strokes li.chosen").count() == 3
    assert pg.locator("#picture [data-stroke].selected").count() >= 3
    # Ctrl+click again takes one out
    pg.locator(row("mouth")).click(modifiers=["Control"])
    pg.wait_for_function("() => document.querySelector('#chosen-count').textContent === '2 selected'")
    pg.locator(row("mouth")).click(modifiers=["Shift"])
    pg.screenshot(path=str(SHOTS / "twofold-editor-several-selected.png"))

    pg.locator("#group-name").fill("Features")
    pg.locator("#group").click()
    at_revision(pg, 1)
    groups = {g["id"]: g for g in doc_of(server)["groups"]}
    assert groups["features"] == {"id": "features", "name": "Features", "strokes": ["nose", "eye_l", "mouth"]}
    # eye_l left its old group, which keeps its other members
    assert groups["eye_group_l"]["strokes"] == ["pupil_l", "shine_l"]
    assert pg.locator(f"{row('mouth')} select.group").input_value() == "features"

    # Ctrl+Shift+G ungroups: the groups of the selected strokes go
    pg.locator(row("nose")).click()
    pg.locator("body").press("Control+Shift+G")
    at_revision(pg, 2)
    assert "features" not in {g["id"] for g in doc_of(server)["groups"]}
    # Ctrl+G groups again (a default name when none is typed)
    pg.locator(row("pupil_r")).click(modifiers=["Shift"])
    pg.locator("body").press("Control+g")
    at_revision(pg, 3)
    made = [g for g in doc_of(server)["groups"] if "nose" in g["strokes"]]
    assert made == [{"id": "group", "strokes": ["nose", "pupil_r"]}]
    # undo back to the start
    for n in range(3):
        pg.locator("body").press("Control+z")
        at_revision(pg, 4 + n)
    groups = {g["id"]: g["strokes"] for g in doc_of(server)["groups"]}
    assert groups["eye_group_l"] == ["eye_l", "pupil_l", "shine_l"] and "features" not in groups
    assert errors == []
