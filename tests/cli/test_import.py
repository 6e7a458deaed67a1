"""`twofold import svg|rivers` end to end: a model written, or a clear message and exit 1."""

from __future__ import annotations

from pathlib import Path

import pytest

import twofold
from twofold.cli import main

ROOT = Path(__file__).resolve().parents[2]
PIP = ROOT / "docs" / "examples" / "svg-views"
FIXTURES = ROOT / "tests" / "io" / "fixtures"
ALIEN = ROOT.parent / "shared" / "rivers" / "alien.xml"


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_import_svg_views(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "pip.json"
    code, text, _ = run(["import", "svg", f"{PIP / 'front.svg'}@0,0", f"{PIP / 'side.svg'}@90,0",
                         f"{PIP / 'top.svg'}@0,-90", "-o", str(out)], capsys)
    assert code == 0
    assert "resampled to a common point count: body" in text
    model = twofold.load(out)
    assert {s.id for s in model.strokes} >= {"body", "belly", "beak"}
    assert model.metadata.name == "pip"


@pytest.mark.parametrize("views, needle", [
    (["{fx}/svg/not_svg.xml@0,0"], "not an SVG file"),
    (["{fx}/svg/not_xml.svg@0,0"], "line"),
    (["{fx}/svg/entity_bomb.svg@0,0"], "entit"),
    (["{pip}/front.svg"], "@YAW,PITCH"),
    (["{pip}/front.svg@0,0", "{pip}/side.svg@360,0"], "is already drawn by"),
    (["{tmp}/missing.svg@0,0"], "missing.svg"),
])
def test_import_svg_mistakes(tmp_path: Path, views: list[str], needle: str, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["import", "svg", *[v.format(fx=FIXTURES, pip=PIP, tmp=tmp_path) for v in views], "-o", str(tmp_path / "m.json")]
    code, _, err = run(argv, capsys)
    assert code == 1
    assert needle in err and "Traceback" not in err
    assert not (tmp_path / "m.json").exists()


def test_import_svg_without_common_ids(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a = tmp_path / "a.svg"
    b = tmp_path / "b.svg"
    a.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100"><circle id="x" cx="50" cy="50" r="9"/></svg>')
    b.write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100"><circle id="y" cx="50" cy="50" r="9"/></svg>')
    code, _, err = run(["import", "svg", f"{a}@0,0", f"{b}@90,0", "-o", str(tmp_path / "m.json")], capsys)
    assert code == 1 and "Traceback" not in err and "id" in err


@pytest.mark.parametrize("text, needle", [
    ("<Cartoon03SaveData><gridMin>", "line"),
    ('<?xml version="1.0"?>\n<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;">]>\n'
     "<Cartoon03SaveData>&lol2;</Cartoon03SaveData>", "entit"),
])
def test_import_rivers_mistakes(tmp_path: Path, text: str, needle: str, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "bad.xml"
    src.write_text(text)
    code, _, err = run(["import", "rivers", str(src), "-o", str(tmp_path / "m.json")], capsys)
    assert code == 1
    assert needle in err.lower() and "Traceback" not in err
    assert not (tmp_path / "m.json").exists()


@pytest.mark.skipif(not ALIEN.exists(), reason="the Rivers alien.xml test data is not beside the project")
def test_import_the_alien(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "alien.json"
    code, text, _ = run(["import", "rivers", str(ALIEN), "-o", str(out)], capsys)
    assert code == 0
    model = twofold.load(out)
    assert len(model.strokes) == 32 and len(model.groups) == 25
    assert sum(1 for s in model.strokes if s.boolean) == 3
    code, info, _ = run(["info", str(out)], capsys)
    assert code == 0 and "overlap constraints" in info and "draws the Boolean expression" in info
