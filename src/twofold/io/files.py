"""Reading input files, and what an importer hands back: shared by every reader in `twofold.io`."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from twofold.errors import FileFormatError
from twofold.model.core import Model


def read_input(path: str | os.PathLike[str], kind: str) -> bytes:
    """The bytes of an input file, or a `FileFormatError` naming it (``kind``: "a model file", …)."""
    p = Path(path)
    try:
        return p.read_bytes()
    except FileNotFoundError:
        raise FileFormatError(f"{p}: no such file") from None
    except IsADirectoryError:
        raise FileFormatError(f"{p}: is a folder, not {kind}") from None
    except OSError as e:
        raise FileFormatError(f"{p}: cannot be read: {e.strerror}") from None


@dataclass(frozen=True)
class ImportResult:
    """What an importer made: the model, what it skipped or changed, which strokes it resampled."""

    model: Model
    warnings: tuple[str, ...] = ()
    #: ids of the strokes whose keys were resampled to a common point count
    resampled: tuple[str, ...] = ()
