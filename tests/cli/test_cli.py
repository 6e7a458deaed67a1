"""The command line end to end: every command on a real model, and user mistakes without tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from twofold.cli import main

BALL = {
    "format": "twofold",
    "version": 1,
    "metadata": {"name": "ball and nose"},
    "canvas": {"width": 200, "height": 200, "background": "#ffffff"},
    "strokes": [
        {"id": "ball", "style": {"fill": "#ee5533", "stroke": "#222222", "width": 3},
         "keys": [{"yaw": 0, "pitch": 0, "points": [[0, -60], [60, 0], [0, 60], [-60, 0]]},
                  {"yaw": 90, "pitch": 0, "points": [[0, -60], [50, 0], [0, 60], [-50, 0]]}]},
        {"id": "nose", "style": {"fill": "#3355ee"},
         "keys": [{"yaw": 0, "pitch": 0, "points": [[0, -10], [10, 0], [0, 10], [-10, 0]]},
                  {"yaw": 90, "pitch": 0, "points": [[50, -10], [60, 0], [50, 10], [40, 0]]}]},
    ],
}


@pytest.fixture
def ball_file(tmp_path: Path) -> Path:
    path = tmp_path / "ball.json"
    path.write_text(json.dumps(BALL))
    return path


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_render_svg_and_png(ball_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    svg = tmp_path / "front.svg"
    code, out, _ = run(["render", str(ball_file), "--yaw", "30", "--pitch", "-15", "-o", str(svg)], capsys)
    assert code == 0 and "front.svg" in out
    text = svg.read_text()
    assert 'data-stroke="ball"' in text and 'data-stroke="nose"' in text
    png = tmp_path / "front.png"
    code, _, _ = run(["render", str(ball_file), "--size", "128", "-o", str(png)], capsys)
    assert code == 0
    img = iio.imread(png)
    assert img.shape[:2] == (128, 128)
    # the nose is in front of the ball at the front view: the centre pixel is blue
    r, g, b = img[64, 64, :3]
    assert b > 200 and r < 100


def test_nose_goes_behind_when_turned_round(ball_file: Path, tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "back.png"
    assert run(["render", str(ball_file), "--yaw", "180", "--size", "100", "-o", str(png)], capsys)[0] == 0
    r, g, b = iio.imread(png)[50, 50, :3]
    assert r > 200 and b < 100  # the ball hides the nose


@pytest.mark.parametrize("name", ["spin.gif", "spin.mp4", "frames/"])
def test_turntable(ball_file: Path, tmp_path: Path, name: str, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / name
    if name.endswith("/"):
        out.mkdir()
    code, text, _ = run(["turntable", str(ball_file), "-o", str(out) + ("/" if name.endswith("/") else ""),
                         "--frames", "12", "--size", "64", "--no-progress"], capsys)
    assert code == 0, text
    if name.endswith("/"):
        assert len(sorted(out.glob("*.png"))) == 12
    else:
        frames = iio.imread(out, index=None)
        assert len(frames) == 12


def test_info(ball_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["info", str(ball_file)], capsys)
    assert code == 0
    assert "2 strokes" in out and "ball" in out and "(90°, 0°)" in out
    assert "reverse" in out  # derived key views are listed
    assert "anchor (" in out


def test_validate_ok_and_problems(ball_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert run(["validate", str(ball_file)], capsys)[0] == 0
    bad = json.loads(json.dumps(BALL))
    bad["strokes"][1]["keys"][1]["points"].append([1, 1])
    bad["strokes"][0]["colour"] = "red"
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    code, out, _ = run(["validate", str(path)], capsys)
    assert code == 1
    assert "/strokes/0/colour: unknown field 'colour'" in out


def test_validate_point_count_message(ball_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = json.loads(json.dumps(BALL))
    bad["strokes"][1]["keys"][1]["points"].append([1, 1])
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    code, out, _ = run(["validate", str(path)], capsys)
    assert code == 1
    assert out.strip() == "/strokes/1/keys/1/points: 5 points, but key 0 of this stroke has 4"


@pytest.mark.parametrize("args, needle", [
    (["render", "{model}", "-o", "{tmp}/missing/out.svg"], "does not exist"),
    (["render", "{model}", "-o", "{tmp}/out.bmp"], "unknown output kind"),
    (["render", "{tmp}/nope.json", "-o", "{tmp}/out.svg"], "no such file"),
    (["turntable", "{model}", "-o", "{tmp}/spin.avi", "--no-progress"], "avi"),
    (["turntable", "{model}", "-o", "{tmp}/missing/spin.gif", "--no-progress"], "does not exist"),
])
def test_user_mistakes_exit_nonzero_without_traceback(ball_file: Path, tmp_path: Path, args: list[str], needle: str,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    argv = [a.format(model=ball_file, tmp=tmp_path) for a in args]
    code, out, err = run(argv, capsys)
    assert code == 1
    assert needle in err
    assert "Traceback" not in err
    assert not list(tmp_path.glob("**/*.svg")) and not list(tmp_path.glob("**/*.gif"))


def test_not_json_names_line_and_column(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "broken.json"
    path.write_text('{\n  "format": "twofold",\n  "version": 1,\n  oops\n}')
    code, _, err = run(["render", str(path), "-o", str(tmp_path / "x.svg")], capsys)
    assert code == 1
    assert "line 4, column 3" in err


@pytest.mark.parametrize("argv", [["render", "m.json", "--pitch", "120", "-o", "x.svg"],
                                  ["turntable", "m.json", "-o", "x.gif", "--frames", "0"],
                                  ["render", "m.json", "--yaw", "nan", "-o", "x.svg"]])
def test_bad_arguments_are_usage_errors(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert "Traceback" not in capsys.readouterr().err


def test_console_script_runs_as_a_process(ball_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "p.svg"
    proc = subprocess.run([sys.executable, "-m", "twofold.cli", "render", str(ball_file), "-o", str(out)],
                          capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    assert out.read_text().startswith("<?xml")


def test_demo_writes_everything(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "demo"
    code, out, _ = run(["demo", "-o", str(folder), "--size", "128"], capsys)
    assert code == 0
    names = sorted(p.name for p in folder.iterdir())
    assert names == ["head-turntable.gif", "head-turntable.mp4", "head-views.png", "head-views.svg"]
    assert str(folder) in out
    gif = iio.imread(folder / "head-turntable.gif", index=None)
    assert len(gif) == 72
    # consecutive turntable frames differ: the head turns
    diffs = [np.abs(gif[i].astype(int) - gif[i + 1].astype(int)).mean() for i in range(len(gif) - 1)]
    assert min(diffs) > 0


def test_sheet(ball_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "sheet.png"
    code, _, _ = run(["views", str(ball_file), "-o", str(out), "--size", "64", "--columns", "6"], capsys)
    assert code == 0
    assert iio.imread(out).shape[1] >= 6 * 64
    code, _, err = run(["views", str(ball_file), "-o", str(tmp_path / "sheet.gif")], capsys)
    assert code == 1 and "unknown output kind" in err


def test_render_and_turntable_print_constraint_cycle_warnings(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = json.loads(json.dumps(BALL))
    everywhere = [[-180, -90], [180, -90], [180, 90], [-180, 90]]
    doc["constraints"] = [{"id": "one", "above": "ball", "below": "nose", "region": everywhere},
                          {"id": "two", "above": "nose", "below": "ball", "region": everywhere}]
    path = tmp_path / "cycle.json"
    path.write_text(json.dumps(doc))
    code, _, err = run(["render", str(path), "-o", str(tmp_path / "x.svg")], capsys)
    assert code == 0 and "dropped the most recent of them" in err and "two" in err
    code, _, err = run(["turntable", str(path), "-o", str(tmp_path / "t.gif"), "--frames", "4", "--size", "32",
                        "--no-progress"], capsys)
    assert code == 0 and err.count("dropped the most recent") == 1
    code, out, _ = run(["validate", str(path)], capsys)
    assert code == 0 and "warning:" in out and "two" in out


def test_render_scene(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "flyby.gif"
    code, text, _ = run(["render-scene", "house-flyby", "-o", str(out), "--size", "64", "--fps", "4",
                         "--no-progress"], capsys)
    assert code == 0 and "frames" in text
    assert len(iio.imread(out, index=None)) == 20  # 5 s at 4 fps
    code, _, _ = run(["render-scene", "house-flyby", "--frame", "3", "--fps", "4", "--size", "64",
                      "-o", str(tmp_path / "f.svg")], capsys)
    assert code == 0 and 'data-stroke="house/' in (tmp_path / "f.svg").read_text()
    code, _, err = run(["render-scene", "house-flyby", "--frame", "999", "-o", str(tmp_path / "f.png")], capsys)
    assert code == 1 and "frames" in err and "Traceback" not in err
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "twofold-scene", "version": 1, "colour": 1}')
    code, _, err = run(["render-scene", str(bad), "-o", str(tmp_path / "x.gif"), "--no-progress"], capsys)
    assert code == 1 and "scene has problems" in err and "colour" in err


def test_bundled_samples_by_name(capsys: pytest.CaptureFixture[str]) -> None:
    for name in ("head", "rocket", "house", "airplane"):
        code, out, _ = run(["validate", name], capsys)
        assert code == 0 and f"{name}: valid" in out
