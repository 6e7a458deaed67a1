"""The sample models bundled with twofold: a cartoon head and a toy rocket.

``SAMPLES`` names them; ``sample_path(name)`` is the path of one, ready for `twofold.load`::

    import twofold
    from twofold.samples import sample_path
    head = twofold.load(sample_path("head"))

The files are written by ``tools/make_samples.py`` in the source tree (CC0-1.0).
"""

from __future__ import annotations

import atexit
import contextlib
from importlib import resources
from pathlib import Path

from twofold.errors import TwofoldError

__all__ = ["SAMPLES", "sample_path"]

_SUFFIX = ".json"


def _names() -> tuple[str, ...]:
    files = resources.files(__name__)
    return tuple(sorted(f.name[: -len(_SUFFIX)] for f in files.iterdir()
                        if f.is_file() and f.name.endswith(_SUFFIX)))


#: the names of the bundled samples, sorted
SAMPLES: tuple[str, ...] = _names()

# a package imported from a zip file has no real paths; its files are extracted once, for the process
_extracted = contextlib.ExitStack()
atexit.register(_extracted.close)


def sample_path(name: str) -> Path:
    """The file of the bundled sample ``name`` (one of `SAMPLES`).

    Raises
    ------
    TwofoldError
        For a name that is not a bundled sample; the message lists the known ones.
    """
    if name not in SAMPLES:
        known = ", ".join(SAMPLES) or "(none)"
        raise TwofoldError(f"unknown sample {name!r}; the bundled samples are: {known}")
    ref = resources.files(__name__) / f"{name}{_SUFFIX}"
    if isinstance(ref, Path):
        return ref
    return Path(_extracted.enter_context(resources.as_file(ref)))
