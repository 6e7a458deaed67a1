"""Raster output: pixels where the drawables are, antialiasing, aspect, backends, PNG files."""

from __future__ import annotations

import io
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from twofold.errors import OutputError, RenderError
from twofold.frame import Drawable, Frame
from twofold.model.core import Style
from twofold.render import raster
from twofold.render.raster import backend_name, encode_png, rasterize, write_png
from render_shapes import square_points

# Mean absolute difference (0-255 per channel) allowed between the skia and resvg renderings of the
# same frame: both antialias analytically, so they differ only along edges by a few levels.
BACKEND_TOLERANCE = 2.0


def circle_points(cx: float, cy: float, r: float, k: int = 4) -> np.ndarray:
    """A closed cubic circle of ``k`` segments."""
    t = np.linspace(0, 2 * np.pi, k, endpoint=False)
    p = np.c_[cx + r * np.cos(t), cy + r * np.sin(t)]
    tangent = np.c_[-np.sin(t), np.cos(t)] * r * 4 / 3 * np.tan(np.pi / (2 * k))
    return np.array([q for i in range(k) for q in (p[i], p[i] + tangent[i], p[(i + 1) % k] - tangent[(i + 1) % k])])


def red_square(background: str | None = "#ffffff", **style: object) -> Frame:
    st = Style(fill="#ff0000", stroke=None, **style)  # type: ignore[arg-type]
    return Frame(100.0, 100.0, background, (Drawable("sq", square_points(20, 20, 60, 60), True, st, 0.0),))


@pytest.fixture
def scene() -> Frame:
    """A few overlapping shapes with fills, strokes and opacity: what a cartoon frame looks like."""
    return Frame(200.0, 150.0, "#fafafa", (
        Drawable("head", circle_points(100, 75, 50, 6), True, Style(fill="#ffcc99", stroke="#000", stroke_width=3), 0),
        Drawable("eye", circle_points(80, 65, 8), True, Style(fill="white", stroke="black"), 0),
        Drawable("cheek", circle_points(125, 90, 12), True, Style(fill="rgba(255,0,0,0.5)", stroke=None), 0),
        Drawable("hat", square_points(60, 10, 140, 40), True, Style(fill="navy", stroke="#333", opacity=0.7), 0),
        Drawable("smile", np.array([[80, 100], [90, 115], [110, 115], [120, 100]], float), False,
                 Style(fill=None, stroke="#800000", stroke_width=4), 0),
    ))


def test_red_square_on_white() -> None:
    img = rasterize(red_square(), size=100)
    assert img.shape == (100, 100, 4) and img.dtype == np.uint8
    assert (img[25:55, 25:55] == [255, 0, 0, 255]).all()
    assert (img[:15] == [255, 255, 255, 255]).all() and (img[65:, :] == [255, 255, 255, 255]).all()


def test_scaling_follows_size() -> None:
    img = rasterize(red_square(), size=200)  # the square now spans 40..120 px
    assert (img[45:115, 45:115, :3] == [255, 0, 0]).all()
    assert (img[125:, :, :3] == 255).all()


def test_edges_are_antialiased() -> None:
    frame = Frame(100.0, 100.0, "#ffffff", (
        Drawable("sq", square_points(20.5, 20, 60, 60), True, Style(fill="#000000", stroke=None), 0.0),))
    img = rasterize(frame, size=100)
    edge = img[40, 20, 0]  # pixel 20 is half covered
    assert 100 < edge < 160, edge
    assert img[40, 19, 0] == 255 and img[40, 21, 0] == 0


def test_aspect_ratio_is_kept() -> None:
    frame = Frame(400.0, 200.0, None, ())
    assert rasterize(frame, size=100).shape == (50, 100, 4)
    assert rasterize(Frame(200.0, 400.0, None, ()), size=64).shape == (64, 32, 4)


def test_no_background_is_transparent() -> None:
    img = rasterize(red_square(background=None), size=100)
    assert (img[5, 5] == 0).all()
    assert (img[40, 40] == [255, 0, 0, 255]).all()


def test_opacity_blends_over_the_background() -> None:
    img = rasterize(red_square(opacity=0.5), size=100)
    np.testing.assert_allclose(img[40, 40, :3], [255, 128, 128], atol=2)


def test_opacity_is_group_opacity_like_svg() -> None:
    # a blue stroke over a red fill at 50%: the stroke must not show the red fill through it
    st = Style(fill="#ff0000", stroke="#0000ff", stroke_width=10, opacity=0.5)
    frame = Frame(100.0, 100.0, "#ffffff", (Drawable("sq", square_points(20, 20, 60, 60), True, st, 0.0),))
    img = rasterize(frame, size=100)
    np.testing.assert_allclose(img[40, 21, :3], [128, 128, 255], atol=2)  # stroke over the fill
    np.testing.assert_allclose(img[40, 40, :3], [255, 128, 128], atol=2)  # fill alone


def test_zero_stroke_width_draws_no_stroke() -> None:
    frame = Frame(100.0, 100.0, "#ffffff", (
        Drawable("sq", square_points(20, 20, 60, 60), True, Style(fill=None, stroke="#000", stroke_width=0), 0.0),))
    assert (rasterize(frame, size=100) == 255).all()


def test_cached_surface_is_cleared_between_frames() -> None:
    rasterize(red_square(), size=100)
    img = rasterize(Frame(100.0, 100.0, None, ()), size=100)
    assert (img == 0).all()


def test_bad_size_and_colour_are_render_errors() -> None:
    with pytest.raises(RenderError, match="size"):
        rasterize(red_square(), size=0)
    with pytest.raises(RenderError, match="colour 'reddish'"):
        rasterize(Frame(10.0, 10.0, "reddish", ()), size=10)


@pytest.mark.parametrize("how", ["argument", "environment"])
def test_resvg_backend_gives_a_similar_image(scene: Frame, how: str, monkeypatch: pytest.MonkeyPatch) -> None:
    reference = rasterize(scene, size=256, backend="skia")
    if how == "argument":
        other = rasterize(scene, size=256, backend="resvg")
    else:
        monkeypatch.setenv(raster.ENV_VAR, "resvg")
        assert backend_name() == "resvg"
        other = rasterize(scene, size=256)
    assert other.shape == reference.shape == (192, 256, 4)
    diff = np.abs(reference.astype(np.int16) - other.astype(np.int16)).mean()
    assert diff < BACKEND_TOLERANCE, diff


def test_backend_names(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(raster.ENV_VAR, raising=False)
    assert backend_name() == "skia"
    assert backend_name("resvg") == "resvg"
    monkeypatch.setenv(raster.ENV_VAR, "cairo")
    with pytest.raises(RenderError, match="TWOFOLD_RASTER 'cairo'"):
        backend_name()
    with pytest.raises(RenderError, match="backend 'gpu'"):
        backend_name("gpu")


def test_missing_skia_falls_back_to_resvg_with_one_warning(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(raster.ENV_VAR, raising=False)
    monkeypatch.setattr(raster, "_skia_tried", True)
    monkeypatch.setattr(raster, "_skia", None)
    monkeypatch.setattr(raster, "_skia_error", "ImportError: libEGL.so.1: cannot open shared object file")
    monkeypatch.setattr(raster, "_fallback_warned", False)
    with pytest.warns(RuntimeWarning, match="libEGL"):
        assert backend_name() == "resvg"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert backend_name() == "resvg"
        img = rasterize(red_square(), size=100)
    assert (img[40, 40] == [255, 0, 0, 255]).all()
    with pytest.raises(RenderError, match="skia-python cannot be imported"):
        backend_name("skia")


@pytest.mark.parametrize("channels", [3, 4])
def test_encode_png_round_trips(channels: int) -> None:
    rng = np.random.default_rng(7)
    pixels = rng.integers(0, 256, size=(37, 53, channels), dtype=np.uint8)
    pixels[10:20] = 200  # a flat band, as in cartoons
    with Image.open(io.BytesIO(encode_png(pixels))) as im:
        assert im.mode == ("RGB" if channels == 3 else "RGBA")
        np.testing.assert_array_equal(np.asarray(im), pixels)


def test_write_png(tmp_path: Path, scene: Frame) -> None:
    target = tmp_path / "scene.png"
    write_png(scene, target, size=128)
    assert [p.name for p in tmp_path.iterdir()] == ["scene.png"]
    with Image.open(target) as im:
        assert im.size == (128, 96) and im.mode == "RGB"  # opaque background: no alpha channel
        np.testing.assert_array_equal(np.asarray(im), rasterize(scene, size=128)[:, :, :3])
    write_png(red_square(background=None), target, size=50)
    with Image.open(target) as im:
        assert im.mode == "RGBA" and im.size == (50, 50)


def test_write_png_into_a_missing_folder(tmp_path: Path) -> None:
    with pytest.raises(OutputError, match="does not exist"):
        write_png(red_square(), tmp_path / "missing" / "x.png")
    assert list(tmp_path.iterdir()) == []


def test_frame_methods_use_the_renderers(tmp_path: Path) -> None:
    frame = red_square()
    assert frame.to_rgba(size=20).shape == (20, 20, 4)
    frame.to_png(tmp_path / "f.png", size=20)
    assert (tmp_path / "f.png").stat().st_size > 0


def test_real_import_failure_falls_back_once() -> None:
    # a fresh interpreter where `import skia` fails, as on a machine without libEGL/libGL
    code = (
        "import sys, warnings\n"
        "sys.modules['skia'] = None\n"
        "warnings.simplefilter('always')\n"
        "import numpy as np\n"
        "from twofold.frame import Drawable, Frame\n"
        "from twofold.model.core import Style\n"
        "from twofold.render.raster import backend_name, rasterize\n"
        "pts = np.array([[2, 2], [5, 2], [8, 2], [8, 8], [8, 8], [2, 8]], float)\n"
        "f = Frame(10.0, 10.0, '#ffffff', (Drawable('a', pts, True, Style(fill='red', stroke=None), 0.0),))\n"
        "with warnings.catch_warnings(record=True) as seen:\n"
        "    warnings.simplefilter('always')\n"
        "    a = rasterize(f, size=10); b = rasterize(f, size=10)\n"
        "print(backend_name(), len(seen), *a[5, 5].tolist())\n"
    )
    env = {k: v for k, v in os.environ.items() if k != raster.ENV_VAR}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["resvg", "1", "255", "0", "0", "255"]
