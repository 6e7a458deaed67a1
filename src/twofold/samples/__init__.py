"""The sample models bundled with twofold: a cartoon head, a toy rocket, a house, an airplane and a hand.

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

__all__ = ["SAMPLES", "SHEET_SAMPLES", "bundled_names", "bundled_path", "sample_path", "sheet_sample_path"]

_SUFFIX = ".json"


def bundled_names(subfolder: str = "") -> tuple[str, ...]:
    """The names of the bundled files (*.json) in this package, or in one of its subfolders."""
    files = resources.files(__name__)
    folder = files.joinpath(subfolder) if subfolder else files
    if not folder.is_dir():
        return ()
    return tuple(sorted(f.name[: -len(_SUFFIX)] for f in folder.iterdir()
                        if f.is_file() and f.name.endswith(_SUFFIX)))


#: the names of the bundled samples, sorted
SAMPLES: tuple[str, ...] = bundled_names()

# a package imported from a zip file has no real paths; its files are extracted once, for the process
_extracted = contextlib.ExitStack()
atexit.register(_extracted.close)


#: the names of the bundled double-sided sheets (``samples/sheets``), sorted
SHEET_SAMPLES: tuple[str, ...] = bundled_names("sheets")


def sheet_sample_path(name: str) -> Path:
    """The file of the bundled double-sided sheet ``name`` (one of `SHEET_SAMPLES`); its SVGs lie beside it."""
    return bundled_path(name, "sheets", "sheet", SHEET_SAMPLES)


def sample_path(name: str) -> Path:
    """The file of the bundled sample ``name`` (one of `SAMPLES`).

    Raises
    ------
    TwofoldError
        For a name that is not a bundled sample; the message lists the known ones.
    """
    return bundled_path(name, "", "sample", SAMPLES)


def bundled_path(name: str, subfolder: str, kind: str, known: tuple[str, ...]) -> Path:
    """The real path of a bundled file; an unknown ``name`` is a `TwofoldError` listing the ``known`` ones."""
    if name not in known:
        listed = ", ".join(known) or "(none)"
        raise TwofoldError(f"unknown {kind} {name!r}; the bundled {kind}s are: {listed}")
    files = resources.files(__name__)
    ref = (files.joinpath(subfolder) if subfolder else files) / f"{name}{_SUFFIX}"
    if isinstance(ref, Path):
        return ref
    return Path(_extracted.enter_context(resources.as_file(ref)))
