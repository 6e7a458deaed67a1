"""Lottie export: the layer plan keeps every frame's paint order, paths keep their vertex counts along
their keyframes, and lottie-web itself (installed with npm, run in headless Chromium) draws a frame as
twofold does.

The browser test installs lottie-web 5 into ``build/cache/npm`` (git-ignored) on first use, and skips,
saying why, where npm or Chromium is missing or the install fails (offline).
"""

from __future__ import annotations

import io
import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from export_support import assert_close, browser_support, check_refused
from PIL import Image

from twofold.cli import main
from twofold.export.lottie import bezier_to_lottie, lottie_document
from twofold.export.sources import FrameSequence, load_sequence, turntable_sequence

ROOT = Path(__file__).resolve().parents[2]
NPM_CACHE = ROOT / "build" / "cache" / "npm"
LOTTIE_JS = NPM_CACHE / "node_modules" / "lottie-web" / "build" / "player" / "lottie.min.js"
#: lottie-web against twofold's PNG, both blurred by a 1 px Gaussian (antialiasing differs): the mean
#: absolute difference of the channels (0..255) and the share of pixels off by more than 40 in a channel
MEAN_TOLERANCE = 4.0
SHARE_TOLERANCE = 0.02


def _names_alive(doc: dict, k: int) -> list[str]:
    """Stroke ids of the shape layers alive at frame k, back to front (as lottie-web stacks them)."""
    return [layer["nm"].rsplit(" @", 1)[0] for layer in reversed(doc["layers"])
            if layer["ty"] == 4 and layer["ip"] <= k < layer["op"]]


def _frame_names(frame: object) -> list[str]:
    seen: dict[str, int] = {}
    out = []
    for d in frame.drawables:  # type: ignore[attr-defined]
        n = seen.get(d.stroke_id, 0)
        seen[d.stroke_id] = n + 1
        out.append(d.stroke_id if n == 0 else f"{d.stroke_id} #{n + 1}")
    return out


def _key_value(prop: dict, k: int) -> dict:
    if prop["a"] == 0:
        return prop["k"]
    return next(key for key in prop["k"] if key["t"] == k)["s"][0]


@pytest.fixture(scope="module")
def head_turn() -> FrameSequence:
    from twofold.io.jsonfile import load
    from twofold.samples import sample_path

    model = load(sample_path("head"))
    return turntable_sequence(model, frames=24, pitch=10.0)


def test_bezier_layout_becomes_vertices_and_relative_tangents() -> None:
    pts = np.array([[0, 0], [1, 0], [2, 1], [3, 3], [4, 4], [5, 5]], dtype=float)  # closed, 2 segments
    v, i, o, closed = bezier_to_lottie(pts, True)
    assert closed and v.tolist() == [[0, 0], [3, 3]]
    assert o.tolist() == [[1, 0], [1, 1]]  # C1 of each segment minus its start
    assert i.tolist() == [[5, 5], [-1, -2]]  # C2 of the segment ending at the vertex minus the vertex
    v, i, o, closed = bezier_to_lottie(pts[:4], False)
    assert not closed and v.tolist() == [[0, 0], [3, 3]] and i[0].tolist() == [0, 0] and o[-1].tolist() == [0, 0]


def test_every_frame_keeps_its_paint_order_through_layer_in_and_out_points(head_turn: FrameSequence) -> None:
    doc = lottie_document(head_turn, 256)
    orders = {tuple(f.order) for f in head_turn.frames}
    assert len(orders) > 1, "the turn should change the paint order, or this test shows nothing"
    for k, frame in enumerate(head_turn.frames):
        assert _names_alive(doc, k) == _frame_names(frame), f"frame {k}"
    strokes = {d.stroke_id for f in head_turn.frames for d in f.drawables}
    assert len([la for la in doc["layers"] if la["ty"] == 4]) > len(strokes)  # some strokes were split
    assert doc["op"] == 24 and doc["w"] == 256 and doc["layers"][-1]["ty"] == 1  # background at the bottom


def test_paths_are_the_frames_and_keep_one_vertex_count_per_keyframed_path(head_turn: FrameSequence) -> None:
    doc = lottie_document(head_turn, None)
    k = 7
    alive = [la for la in reversed(doc["layers"]) if la["ty"] == 4 and la["ip"] <= k < la["op"]]
    for layer, d in zip(alive, head_turn.frames[k].drawables, strict=True):
        sh = next(it for it in layer["shapes"][0]["it"] if it["ty"] == "sh")
        v, _, o, _ = bezier_to_lottie(d.parts()[0], d.closed)
        got = _key_value(sh["ks"], k)
        assert np.abs(np.array(got["v"]) - v).max() <= 0.05 + 1e-9
        assert np.abs(np.array(got["o"]) - o).max() <= 0.05 + 1e-9
    for layer in doc["layers"]:
        for group in layer.get("shapes", []):
            for it in group["it"]:
                if it["ty"] == "sh" and it["ks"]["a"] == 1:
                    assert len({len(key["s"][0]["v"]) for key in it["ks"]["k"]}) == 1


def test_a_turntable_loops_into_its_first_frame(head_turn: FrameSequence) -> None:
    doc = lottie_document(head_turn, None)
    n = doc["op"]
    ends = [la for la in doc["layers"] if la["ty"] == 4 and la["op"] == n]
    looped = [la for la in ends if any(key["t"] == n for it in la["shapes"][0]["it"] if it["ty"] == "sh"
                                       and it["ks"]["a"] == 1 for key in it["ks"]["k"])]
    assert looped, "layers alive at the end should interpolate into frame 0"
    layer = looped[0]
    sh = next(it for it in layer["shapes"][0]["it"] if it["ty"] == "sh")
    name = layer["nm"].rsplit(" @", 1)[0]
    first = next(d for d in head_turn.frames[0].drawables if d.stroke_id == name)
    v, _, _, _ = bezier_to_lottie(first.parts()[0], first.closed)
    assert np.abs(np.array(_key_value(sh["ks"], n)["v"]) - v).max() <= 0.05 + 1e-9


@pytest.fixture(scope="module")
def ribbon() -> FrameSequence:
    """The twisting ribbon sheet at 4 fps: bands whose shapes are clipped to them."""
    return load_sequence("ribbon", fps=4.0)[1]


@pytest.fixture(scope="module")
def card() -> FrameSequence:
    """The card folding twice, at 4 fps: pieces whose outlines change vertex counts as the folds turn."""
    return load_sequence("card", fps=4.0)[1]


def _first_hold(doc: dict) -> int:
    """The first frame that a hold keyframe (a change of vertex count) jumps to."""
    holds = [key["t"] + 1 for la in doc["layers"] if la["ty"] == 4 for group in la["shapes"]
             for it in group["it"] if it["ty"] == "sh" and it["ks"]["a"] == 1
             for key in it["ks"]["k"] if key.get("h") == 1]
    assert holds, "the card's paths change vertex counts: there must be hold keyframes"
    return min(holds)


def test_changing_vertex_counts_are_padded_and_held(card: FrameSequence) -> None:
    doc = lottie_document(card, 256)
    k = _first_hold(doc)
    assert 0 < k < doc["op"]
    for j, frame in enumerate(card.frames):
        assert _names_alive(doc, j) == _frame_names(frame), f"frame {j}"


def test_clips_become_masks(ribbon: FrameSequence) -> None:
    doc = lottie_document(ribbon, 256)
    masked = [la for la in doc["layers"] if la.get("hasMask")]
    assert masked and all(m["mode"] == "a" for la in masked for m in la["masksProperties"])
    assert any(d.clip for f in ribbon.frames for d in f.drawables)
    for j, frame in enumerate(ribbon.frames):
        assert _names_alive(doc, j) == _frame_names(frame), f"frame {j}"


# ------------------------------------------------------------------------------------ command line


def test_the_command_writes_a_lottie_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "spin.json"
    assert main(["export", "lottie", "rocket", "-o", str(out), "--frames", "12", "--fps", "12", "--size", "200"]) == 0
    doc = json.loads(out.read_text("utf-8"))
    assert (doc["fr"], doc["op"], doc["w"], doc["h"]) == (12.0, 12, 200, 200)
    assert "wrote" in capsys.readouterr().out


@pytest.mark.parametrize("argv, code, message", [
    (["export", "gif", "head", "-o", "x.json"], 2, "invalid choice: 'gif'"),
    (["export", "lottie", "head", "-o", "x.json", "--size", "0"], 2, "must be at least 1, got 0"),
    (["export", "lottie", "EMPTY", "-o", "x.json"], 1, "the model has no strokes"),
    (["export", "lottie", "head", "-o", "x.gif"], 1, "a Lottie animation is written to a .json file"),
    (["export", "lottie", "orange", "-o", "x.json", "--frames", "10"], 1, "--frames applies to a model's turntable"),
    (["export", "lottie", "no-such-thing", "-o", "x.json"], 1, "no such file, and no bundled"),
])
def test_bad_input_is_refused_with_a_message_and_nothing_written(
        argv: list[str], code: int, message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    check_refused(argv, code, message, tmp_path, capsys, monkeypatch)


# ---------------------------------------------------------------------------------------- lottie-web


@pytest.fixture(scope="module")
def lottie_js() -> str:
    """lottie-web's player, installed by npm into the cache folder on first use."""
    if not LOTTIE_JS.is_file():
        npm = shutil.which("npm")
        if npm is None:
            pytest.skip("the lottie-web test needs npm (apt-get install npm)")
        NPM_CACHE.mkdir(parents=True, exist_ok=True)
        try:
            done = subprocess.run([npm, "install", "--prefix", str(NPM_CACHE), "--no-audit", "--no-fund",
                                   "lottie-web@5"], capture_output=True, text=True, timeout=300)
        except subprocess.TimeoutExpired:
            pytest.skip("npm install lottie-web@5 did not finish in 300 s (offline?)")
        if done.returncode != 0 or not LOTTIE_JS.is_file():
            pytest.skip(f"npm install lottie-web@5 failed (offline?): {done.stderr.strip()[-300:]}")
    return LOTTIE_JS.read_text("utf-8")


def _lottie_frames(lottie_js: str, doc: dict, frames: list[int]) -> list[np.ndarray]:
    bs = browser_support()
    out = []
    with bs.sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=bs.CHROMIUM, args=bs.ARGS, headless=True)
        try:
            pg = b.new_page(viewport={"width": doc["w"] + 20, "height": doc["h"] + 20})
            errors: list[str] = []
            pg.on("pageerror", lambda e: errors.append(str(e)))
            pg.set_content(f'<body style="margin:0"><div id="anim" style="width:{doc["w"]}px;'
                           f'height:{doc["h"]}px;line-height:0"></div></body>')
            pg.add_script_tag(content=lottie_js)
            pg.evaluate("""data => new Promise(done => {
                window.anim = lottie.loadAnimation({container: document.getElementById('anim'), renderer: 'svg',
                                                    loop: false, autoplay: false, animationData: data});
                anim.addEventListener('DOMLoaded', done);
            })""", doc)
            for k in frames:
                pg.evaluate("k => anim.goToAndStop(k, true)", k)
                shot = pg.locator("#anim").screenshot()
                out.append(np.asarray(Image.open(io.BytesIO(shot)).convert("RGB"), dtype=float))
            assert not errors, errors
        finally:
            b.close()
    return out


@pytest.mark.parametrize("ref", ["head", "airplane", "hand", "ribbon", "card", "house-flyby"])
def test_lottie_web_draws_the_frames_as_twofold_does(ref: str, lottie_js: str, head_turn: FrameSequence,
                                                     ribbon: FrameSequence, card: FrameSequence) -> None:
    """A frame where the paint order has just changed (head, the scene), where lines of varying width
    (airplane) or Boolean shapes with holes (hand) are drawn, where shapes are clipped to the twist's
    bands (ribbon), or where a hold keyframe has just jumped to another vertex count (card)."""
    from twofold.io.jsonfile import load
    from twofold.samples import sample_path

    size: int | None = 256
    if ref == "head":
        sequence = head_turn
    elif ref in ("airplane", "hand"):  # the hand's outlines are dense: few frames keep the file small
        sequence = turntable_sequence(load(sample_path(ref)), frames=12 if ref == "airplane" else 3, pitch=10.0)
    elif ref == "ribbon":
        sequence, size = ribbon, 320
    elif ref == "card":
        sequence = card
    else:
        sequence, size = load_sequence(ref, fps=6.0)[1], None
    doc = lottie_document(sequence, size)
    frames = sequence.frames
    if ref == "card":
        k = _first_hold(doc)
    elif ref == "ribbon":  # the frame with the most clipped shapes
        k = max(range(len(frames)), key=lambda j: sum(1 for d in frames[j].drawables if d.clip))
    elif ref == "airplane":
        k = next(j for j, f in enumerate(frames) if any(d.line_outline is not None for d in f.drawables))
    elif ref == "hand":
        k = next(j for j, f in enumerate(frames) if any(d.subpaths and d.fill_rule == "evenodd"
                                                        for d in f.drawables))
    else:
        k = next((j for j in range(1, len(frames)) if frames[j].order != frames[j - 1].order), len(frames) // 2)
    got, = _lottie_frames(lottie_js, doc, [k])
    want = sequence.frames[k].to_rgba(max(doc["w"], doc["h"]))[..., :3].astype(float)
    assert got.shape == want.shape
    Image.fromarray(np.vstack([got, want]).astype(np.uint8)).save(browser_support().SHOTS / f"twofold-lottie-{ref}-{k}.png")
    assert_close(got, want, MEAN_TOLERANCE, SHARE_TOLERANCE, f"{ref}, frame {k}")
