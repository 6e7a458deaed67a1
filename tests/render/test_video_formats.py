"""APNG and WebM beside GIF and MP4, and transparent backgrounds: each file decoded and checked."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import imageio.v3 as iio
import imageio_ffmpeg
import numpy as np
import pytest
from PIL import Image

from twofold.cli import main
from twofold.errors import RenderError
from twofold.frame import Drawable, Frame
from twofold.model.core import Style
from twofold.render import video
from twofold.render.video import animation_kind, write_animation
from render_shapes import square_points


def sliding_square(n: int, background: str | None = "#ffffff") -> Iterator[Frame]:
    """``n`` frames of a 100² canvas with a red square sliding right, on ``background``."""
    for i in range(n):
        x = 5.0 + 60.0 * i / max(1, n - 1)
        d = Drawable("sq", square_points(x, 30, x + 30, 60), True, Style(fill="#ff0000", stroke=None), 0.0)
        yield Frame(100.0, 100.0, background, (d,), time=i / 24)


def apng_frames(path: Path) -> tuple[list[np.ndarray], list[float], str]:
    with Image.open(path) as im:
        assert im.format == "PNG" and getattr(im, "is_animated", False)
        frames, durations = [], []
        for i in range(im.n_frames):
            im.seek(i)
            frames.append(np.asarray(im.convert("RGBA")))
            durations.append(im.info["duration"])
        return frames, durations, im.mode


def webm_frames(path: Path) -> tuple[list[np.ndarray], tuple[int, int]]:
    """Decode with libvpx's own VP9 decoder: ffmpeg's native one ignores the alpha channel."""
    reader = imageio_ffmpeg.read_frames(str(path), pix_fmt="rgba", bits_per_pixel=32,
                                        input_params=["-c:v", "libvpx-vp9"])
    meta = next(reader)
    w, h = meta["size"]
    return [np.frombuffer(f, dtype=np.uint8).reshape(h, w, 4) for f in reader], (w, h)


def test_kinds_by_suffix() -> None:
    assert animation_kind("a.apng") == "apng" and animation_kind("a.WEBM") == "webm"
    with pytest.raises(RenderError, match="supported: .gif, .mp4, .apng, .webm"):
        animation_kind("a.png")  # .png stays one image


@pytest.mark.parametrize("transparent", [False, True])
def test_apng_frames_size_alpha_and_delays(tmp_path: Path, transparent: bool) -> None:
    target = tmp_path / "a.apng"
    assert write_animation(sliding_square(6), target, fps=24, size=50, transparent=transparent) == 6
    frames, durations, mode = apng_frames(target)
    assert len(frames) == 6 and frames[0].shape == (50, 50, 4)
    assert sum(durations) == pytest.approx(250, abs=1)  # 6 frames at 24 fps, rounding carried over
    assert mode == ("RGBA" if transparent else "RGB")
    corner, square = frames[0][2, 2], frames[0][22, 5]
    np.testing.assert_array_equal(square, [255, 0, 0, 255])
    np.testing.assert_array_equal(corner, [0, 0, 0, 0] if transparent else [255, 255, 255, 255])
    # each frame replaces the last, also where the square has moved away from
    assert frames[-1][22, 5, 3] == (0 if transparent else 255)
    assert [p.name for p in tmp_path.iterdir()] == ["a.apng"]


@pytest.mark.parametrize("transparent", [False, True])
def test_webm_frames_size_and_alpha(tmp_path: Path, transparent: bool) -> None:
    target = tmp_path / "a.webm"
    assert write_animation(sliding_square(8), target, fps=24, size=65, transparent=transparent) == 8
    frames, size = webm_frames(target)
    assert len(frames) == 8 and size == (64, 64)  # rounded down to even for 4:2:0 chroma
    first = frames[0].astype(float)
    np.testing.assert_allclose(first[28, 6], [255, 0, 0, 255], atol=40)  # VP9 is lossy
    if transparent:
        assert first[3, 3, 3] < 20 and first[60, 60, 3] < 20
    else:
        assert (first[..., 3] == 255).all()
        np.testing.assert_allclose(first[3, 3, :3], [255, 255, 255], atol=20)
    assert [p.name for p in tmp_path.iterdir()] == ["a.webm"]


def test_transparent_gif_has_a_transparent_index(tmp_path: Path) -> None:
    target = tmp_path / "a.gif"
    write_animation(sliding_square(4), target, fps=10, size=40, transparent=True)
    with Image.open(target) as im:
        assert im.n_frames == 4
        for i in range(im.n_frames):
            im.seek(i)
            rgba = np.asarray(im.convert("RGBA"))
            assert rgba[1, 1, 3] == 0
            assert (rgba[..., 3] == 255).sum() > 100  # the square is opaque
        im.seek(0)
        np.testing.assert_array_equal(np.asarray(im.convert("RGBA"))[18, 4], [255, 0, 0, 255])


def test_transparent_mp4_shows_the_matte(tmp_path: Path) -> None:
    target = tmp_path / "a.mp4"
    write_animation(sliding_square(2), target, size=64, transparent=True, matte="#00ff00")
    frame = iio.imread(target, plugin="FFMPEG", index=0)
    np.testing.assert_allclose(frame[5, 5].astype(float), [0, 255, 0], atol=40)


def test_transparent_png_folder_drops_the_background(tmp_path: Path) -> None:
    write_animation(sliding_square(2), f"{tmp_path}/", size=50, transparent=True)
    with Image.open(tmp_path / "frame_0000.png") as im:
        assert im.mode == "RGBA" and im.getpixel((0, 0))[3] == 0


def test_webm_without_vp9_says_so_before_rendering(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(video, "_ffmpeg_encoders", lambda: " V..... libx264  H.264\n")
    taken: list[int] = []

    def frames() -> Iterator[Frame]:
        for i, f in enumerate(sliding_square(3)):
            taken.append(i)
            yield f

    with pytest.raises(RenderError, match="VP9 encoder .libvpx-vp9."):
        write_animation(frames(), tmp_path / "a.webm")
    assert taken == [] and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["a.apng", "a.webm"])
def test_failure_midway_leaves_no_file(tmp_path: Path, name: str) -> None:
    def failing() -> Iterator[Frame]:
        yield from sliding_square(3)
        raise RuntimeError("evaluator blew up")

    with pytest.raises(RuntimeError, match="blew up"):
        write_animation(failing(), tmp_path / name, size=32)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("command", "source", "extra"), [
    ("turntable", "head", ["--frames", "6"]),
    ("animate", "orange", ["--fps", "4"]),
    ("render-scene", "house-flyby", ["--fps", "2"]),
])
def test_cli_writes_transparent_apng_and_webm(tmp_path: Path, command: str, source: str, extra: list[str]) -> None:
    apng, webm = tmp_path / "a.apng", tmp_path / "a.webm"
    for out in (apng, webm):
        assert main([command, source, "-o", str(out), "--size", "48", "--transparent", "--no-progress", *extra]) == 0
    frames, _, mode = apng_frames(apng)
    decoded, size = webm_frames(webm)
    assert mode == "RGBA" and len(frames) > 1 and len(decoded) >= len(frames)
    assert max(size) == 48 and max(frames[0].shape[:2]) == 48
    for image in (frames[0], decoded[0]):
        alpha = image[..., 3]
        assert alpha.min() < 20 and alpha.max() > 235  # a transparent background around opaque art


def test_cli_unknown_kind_is_a_clear_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["turntable", "head", "-o", str(tmp_path / "a.png"), "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert "unknown animation kind '.png'" in err and ".apng" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []
