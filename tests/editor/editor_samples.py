"""Model files for the editor's tests: the bundled samples, copied where a test may change them."""

from __future__ import annotations

import shutil
from importlib import resources
from pathlib import Path


def sample_copy(folder: Path, name: str = "head.json") -> Path:
    """A copy of the bundled sample ``name`` (``twofold.samples``) in ``folder``."""
    path = folder / name
    with resources.as_file(resources.files("twofold.samples").joinpath(name)) as sample:
        shutil.copyfile(sample, path)
    return path
