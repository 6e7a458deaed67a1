"""`twofold sheet new|roll|twist|fold`, `twofold render SHEET`, `twofold animate SHEET` as a user runs them."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from twofold.cli import main

DATA = Path(__file__).resolve().parents[1] / "sheet" / "data"


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def card(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> Path:
    for name in ("front.svg", "back.svg"):
        shutil.copy(DATA / name, tmp_path / name)
    sheet = tmp_path / "card.json"
    code, out, err = run(["sheet", "new", str(tmp_path / "front.svg"), str(tmp_path / "back.svg"), "-o", str(sheet)],
                         capsys)
    assert code == 0, err
    return sheet


def test_a_new_sheet_refers_to_its_svgs_relatively(card: Path) -> None:
    doc = json.loads(card.read_text())
    assert doc["format"] == "twofold-sheet" and doc["front"] == "front.svg" and doc["back"] == "back.svg"
    assert doc.get("operations", []) == []


def test_fold_twice_then_render_and_animate(card: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["sheet", "fold", str(card), "--line", "130,-10,130,130", "--part", "180,60",
                        "--angle", "0:0,1:180"], capsys)
    assert code == 0, err
    code, _, err = run(["sheet", "fold", str(card), "--line", "-10,60,210,60", "--part", "60,100",
                        "--angle", "1:0,2:180", "--direction", "backward", "--no-refine"], capsys)
    assert code == 0, err
    ops = json.loads(card.read_text())["operations"]
    assert [o["type"] for o in ops] == ["fold", "fold"] and ops[1]["direction"] == "backward"
    flat, folded = tmp_path / "t0.png", tmp_path / "t2.png"
    assert run(["render", str(card), "--time", "0", "-o", str(flat), "--size", "200"], capsys)[0] == 0
    assert run(["render", str(card), "--time", "2", "-o", str(folded), "--size", "200"], capsys)[0] == 0
    from PIL import Image

    a = np.asarray(Image.open(flat).convert("RGB"), dtype=float)
    b = np.asarray(Image.open(folded).convert("RGB"), dtype=float)
    white = np.array([255.0, 255.0, 255.0])
    covered_a = (np.abs(a - white).sum(axis=2) > 30).mean()
    covered_b = (np.abs(b - white).sum(axis=2) > 30).mean()
    # folded in half twice, the card covers about a quarter... of its flat area (the crease bulges a little)
    assert 0.2 < covered_b / covered_a < 0.45
    svg = tmp_path / "half.svg"
    assert run(["render", str(card), "--time", "1", "-o", str(svg)], capsys)[0] == 0
    assert svg.read_text().startswith("<?xml") or "<svg" in svg.read_text()[:200]
    gif = tmp_path / "fold.gif"
    code, out, err = run(["animate", str(card), "-o", str(gif), "--fps", "4", "--size", "120", "--no-progress"], capsys)
    assert code == 0, err
    assert gif.stat().st_size > 0 and "9 frames" in out


def test_roll_and_twist_are_added_from_the_command_line(tmp_path: Path, card: Path,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    rolled = tmp_path / "rolled.json"
    shutil.copy(card, rolled)
    code, _, err = run(["sheet", "roll", str(rolled), "--corners", "0,0", "200,0", "0,120", "200,120",
                        "--amount", "0:0,2:1", "--cylinder", "0.5"], capsys)
    assert code == 0, err
    assert run(["render", str(rolled), "--time", "1", "-o", str(tmp_path / "r.png"), "--size", "100"], capsys)[0] == 0
    twisted = tmp_path / "twisted.json"
    shutil.copy(card, twisted)
    code, _, err = run(["sheet", "twist", str(twisted), "--lines", "-5,0,205,0", "-5,120,205,120",
                        "--alpha", "6.28"], capsys)
    assert code == 0, err
    assert run(["render", str(twisted), "--time", "1", "-o", str(tmp_path / "t.png"), "--size", "100"], capsys)[0] == 0


def test_bad_sheet_input_is_refused_without_a_traceback_and_nothing_is_written(
        tmp_path: Path, card: Path, capsys: pytest.CaptureFixture[str]) -> None:
    before = card.read_text()
    code, _, err = run(["sheet", "fold", str(card), "--line", "500,0,500,10", "--part", "510,5"], capsys)
    assert code == 1 and "misses the" in err and "Traceback" not in err
    assert card.read_text() == before
    not_svg = tmp_path / "notes.svg"
    not_svg.write_text("just some text")
    code, _, err = run(["sheet", "new", str(not_svg), str(not_svg), "-o", str(tmp_path / "x.json")], capsys)
    assert code == 1 and "notes.svg" in err and not (tmp_path / "x.json").exists()
    open_only = tmp_path / "lines.svg"
    open_only.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">'
                         '<path d="M0 0 L10 10" stroke="#000" fill="none"/></svg>')
    code, _, err = run(["sheet", "new", str(open_only), str(open_only), "-o", str(tmp_path / "y.json")], capsys)
    assert code == 1 and "closed" in err and not (tmp_path / "y.json").exists()
    code, _, err = run(["sheet", "roll", str(card), "--corners", "0,0", "0,0", "0,120", "200,120"], capsys)
    assert code == 1 and card.read_text() == before


def test_the_contact_sheet_of_views_keeps_its_old_spelling(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "views.png"
    code, _, err = run(["sheet", "head", "-o", str(out), "--size", "48"], capsys)
    assert code == 0 and out.exists() and "twofold views" in err


def test_corners_off_the_silhouette_are_snapped_with_a_warning(card: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(["sheet", "roll", str(card), "--corners", "-30,-30", "230,-30", "-30,150", "230,150"], capsys)
    assert code == 0
    assert "corner a" in err and "moved onto it" in err


def test_a_degenerate_region_of_interest_is_refused(card: Path, capsys: pytest.CaptureFixture[str]) -> None:
    before = card.read_text()
    code, _, err = run(["sheet", "roll", str(card), "--corners", "0,0", "200,0", "0,120", "200,120",
                        "--roi", "0,0", "100,0", "200,0"], capsys)
    assert code == 1 and "region of interest" in err and "Traceback" not in err
    assert card.read_text() == before


def test_a_self_crossing_outline_is_read_with_a_warning(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bow = tmp_path / "bow.svg"
    bow.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">'
                   '<path id="bow" d="M 0 0 L 100 100 L 100 0 L 0 100 Z" fill="#336699"/></svg>')
    code, _, err = run(["sheet", "new", str(bow), str(bow), "-o", str(tmp_path / "bow.json")], capsys)
    assert code == 0 and "bow" in err and "warning" in err
