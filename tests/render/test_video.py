"""Animations: GIF, MP4 and PNG folders, frame counts, errors before rendering, atomic writes."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from PIL import Image

from twofold.errors import OutputError, RenderError
from twofold.frame import Drawable, Frame
from twofold.model.core import Style
from twofold.render.video import animation_kind, write_animation
from render_shapes import square_points


def moving_square(n: int, width: float = 100.0, height: float = 100.0,
                  background: str | None = "#ffffff") -> Iterator[Frame]:
    """``n`` frames of a red square sliding right: every frame differs (GIF writers merge equal ones)."""
    for i in range(n):
        x = 5.0 + 60.0 * i / max(1, n - 1)
        d = Drawable("sq", square_points(x, 30, x + 30, 60), True, Style(fill="#ff0000", stroke="#000"), 0.0)
        yield Frame(width, height, background, (d,), time=i / 24)


class Counter:
    """A generator wrapper that records how many frames were taken from it."""

    def __init__(self, frames: Iterator[Frame]) -> None:
        self.frames, self.taken = frames, 0

    def __iter__(self) -> Iterator[Frame]:
        for f in self.frames:
            self.taken += 1
            yield f


def failing_after(k: int) -> Iterator[Frame]:
    yield from moving_square(k)
    raise RuntimeError("evaluator blew up")


def test_animation_kinds(tmp_path: Path) -> None:
    assert animation_kind("a.gif") == "gif" and animation_kind("a.MP4") == "mp4"
    assert animation_kind("frames/") == "png-folder" and animation_kind(tmp_path) == "png-folder"
    with pytest.raises(RenderError, match=r"a\.avi: unknown animation kind '\.avi'; supported: \.gif, \.mp4"):
        animation_kind("a.avi")


def test_gif_frames_durations_and_loop(tmp_path: Path) -> None:
    target = tmp_path / "a.gif"
    assert write_animation(moving_square(6), target, fps=10, size=64) == 6
    frames = iio.imread(target, index=None)
    assert frames.shape[:3] == (6, 64, 64)
    with Image.open(target) as im:
        assert im.info["loop"] == 0
        durations = []
        for i in range(im.n_frames):
            im.seek(i)
            durations.append(im.info["duration"])
    assert durations == [100] * 6
    assert [p.name for p in tmp_path.iterdir()] == ["a.gif"]


def test_gif_delays_keep_the_total_length_at_24_fps(tmp_path: Path) -> None:
    target = tmp_path / "a.gif"
    write_animation(moving_square(24), target, fps=24, size=32)
    with Image.open(target) as im:
        total = 0
        for i in range(im.n_frames):
            im.seek(i)
            total += im.info["duration"]
    assert im.n_frames == 24 and total == 1000


def test_mp4_frame_count_and_even_size(tmp_path: Path) -> None:
    target = tmp_path / "a.mp4"
    assert write_animation(moving_square(12), target, fps=24, size=101) == 12
    frames = iio.imread(target, plugin="FFMPEG", index=None)
    assert frames.shape == (12, 100, 100, 3)  # 101 rounded down to even
    # the red square is where the first frame put it (H.264 is lossy: loose tolerance)
    np.testing.assert_allclose(frames[0, 45, 20].astype(float), [255, 0, 0], atol=40)
    assert [p.name for p in tmp_path.iterdir()] == ["a.mp4"]


def test_mp4_of_a_transparent_frame_uses_the_matte(tmp_path: Path) -> None:
    target = tmp_path / "a.mp4"
    write_animation(moving_square(2, background=None), target, size=64, matte="#00ff00")
    frame = iio.imread(target, plugin="FFMPEG", index=0)
    np.testing.assert_allclose(frame[5, 5].astype(float), [0, 255, 0], atol=40)


def test_png_folder(tmp_path: Path) -> None:
    folder = tmp_path / "frames"
    assert write_animation(moving_square(5, 200, 100), f"{folder}/", size=64) == 5
    names = sorted(p.name for p in folder.iterdir())
    assert names == [f"frame_{i:04d}.png" for i in range(5)]
    with Image.open(folder / "frame_0000.png") as im:
        assert im.size == (64, 32)
    # an existing folder without the trailing slash; a shorter export removes the stale frames
    assert write_animation(moving_square(3), folder, size=64) == 3
    assert sorted(p.name for p in folder.iterdir()) == [f"frame_{i:04d}.png" for i in range(3)]


def test_png_folder_keeps_transparency(tmp_path: Path) -> None:
    write_animation(moving_square(2, background=None), f"{tmp_path}/", size=50)
    with Image.open(tmp_path / "frame_0000.png") as im:
        assert im.mode == "RGBA" and im.getpixel((0, 0))[3] == 0


@pytest.mark.parametrize("name", ["a.avi", "a", "a.png"])
def test_unknown_extension_fails_before_rendering(tmp_path: Path, name: str) -> None:
    frames = Counter(moving_square(3))
    with pytest.raises(RenderError, match="supported: .gif, .mp4") as info:
        write_animation(frames, tmp_path / name)
    assert name in str(info.value)
    assert frames.taken == 0 and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["missing/a.gif", "missing/a.mp4", "missing/frames/"])
def test_missing_folder_fails_before_rendering(tmp_path: Path, name: str) -> None:
    frames = Counter(moving_square(3))
    with pytest.raises(OutputError, match="does not exist"):
        write_animation(frames, f"{tmp_path}/{name}")
    assert frames.taken == 0 and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"fps": 0}, "fps"), ({"fps": 60}, "GIF delays"), ({"size": 0}, "size"), ({"progress": 3}, "progress"),
    ({"matte": "none"}, "matte"), ({"backend": "cairo"}, "backend"),
])
def test_bad_arguments_fail_before_rendering(tmp_path: Path, kwargs: dict[str, object], match: str) -> None:
    frames = Counter(moving_square(3))
    with pytest.raises(RenderError, match=match):
        write_animation(frames, tmp_path / "a.gif", **kwargs)  # type: ignore[arg-type]
    assert frames.taken == 0 and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["a.gif", "a.mp4"])
def test_failure_midway_leaves_no_file(tmp_path: Path, name: str) -> None:
    with pytest.raises(RuntimeError, match="blew up"):
        write_animation(failing_after(3), tmp_path / name, size=32)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["a.gif", "a.mp4", "frames/"])
def test_no_frames_is_an_error_and_leaves_nothing(tmp_path: Path, name: str) -> None:
    with pytest.raises(RenderError, match="no frames"):
        write_animation(iter(()), f"{tmp_path}/{name}")
    assert list(tmp_path.iterdir()) == []


def test_frames_of_another_size_are_refused(tmp_path: Path) -> None:
    frames = [*moving_square(2), *moving_square(1, width=200)]
    with pytest.raises(RenderError, match=r"frames\[2\]"):
        write_animation(frames, tmp_path / "a.mp4", size=64)
    assert list(tmp_path.iterdir()) == []


def test_not_a_frame_is_refused(tmp_path: Path) -> None:
    with pytest.raises(RenderError, match=r"frames\[1\]: expected a Frame"):
        write_animation([next(moving_square(1)), "frame"], tmp_path / "a.gif", size=32)  # type: ignore[list-item]


def test_progress_callable_and_tqdm_like(tmp_path: Path) -> None:
    seen: list[int] = []
    write_animation(moving_square(4), tmp_path / "a.gif", size=32, progress=seen.append)
    assert seen == [1, 2, 3, 4]

    class Bar:
        n = 0

        def update(self, n: int = 1) -> None:
            self.n += n

    bar = Bar()
    write_animation(moving_square(4), tmp_path / "b.mp4", size=32, progress=bar)
    assert bar.n == 4


def test_frames_are_consumed_lazily(tmp_path: Path) -> None:
    taken: list[int] = []

    def frames() -> Iterator[Frame]:
        for i, f in enumerate(moving_square(5)):
            taken.append(i)
            yield f

    done: list[tuple[int, int]] = []
    write_animation(frames(), tmp_path / "a.mp4", size=32, progress=lambda n: done.append((n, len(taken))))
    # frame n is written before frame n + 1 is asked for (the first is peeked to size the video)
    assert done == [(1, 1), (2, 2), (3, 3), (4, 4), (5, 5)]
