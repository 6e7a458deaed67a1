"""What the export tests share: running the command line, refusals, and comparing pictures."""

from __future__ import annotations

import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from PIL import Image, ImageFilter

from twofold.cli import main
from twofold.model.core import Model

#: a browser's picture against twofold's PNG, both blurred by a 1 px Gaussian (antialiasing differs): the
#: share of pixels off by more than this in some channel (0..255) is what the tests bound
PIXEL_OFF = 40


def exit_code(argv: list[str]) -> int:
    """What ``twofold ARGV`` exits with (argparse's usage errors raise SystemExit)."""
    try:
        return main(argv)
    except SystemExit as e:
        return int(e.code or 0)


def check_refused(argv: list[str], code: int, message: str, folder: Path, capsys: pytest.CaptureFixture[str],
                  monkeypatch: pytest.MonkeyPatch) -> None:
    """Run ``argv`` in ``folder`` (``EMPTY`` stands for a model without strokes there): it exits with
    ``code``, says ``message`` without a traceback, and writes nothing."""
    import twofold

    monkeypatch.chdir(folder)
    twofold.save(Model(()), folder / "empty.json")
    argv = [str(folder / "empty.json") if a == "EMPTY" else a for a in argv]
    assert exit_code(argv) == code
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert sorted(p.name for p in folder.iterdir()) == ["empty.json"]


def blurred(rgb: np.ndarray) -> np.ndarray:
    return np.asarray(Image.fromarray(rgb.astype(np.uint8)).filter(ImageFilter.GaussianBlur(1)), dtype=float)


def assert_close(got: np.ndarray, want: np.ndarray, mean_tolerance: float, share_tolerance: float,
                 what: str) -> None:
    """Two RGB pictures agree after a small blur: mean absolute difference and share of pixels off."""
    assert got.shape == want.shape, what
    diff = np.abs(blurred(got) - blurred(want))
    mean, share = float(diff.mean()), float((diff.max(axis=2) > PIXEL_OFF).mean())
    assert mean < mean_tolerance and share < share_tolerance, f"{what}: mean {mean:.2f}, share {share:.4f}"


def browser_support() -> ModuleType:
    """The editor tests' browser fixtures module (skips the test where Playwright or Chromium is missing)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "editor"))
    return pytest.importorskip("browser_support")
