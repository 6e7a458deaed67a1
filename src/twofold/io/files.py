"""Reading input files, and what an importer hands back: shared by every reader in `twofold.io`."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from twofold.errors import FileFormatError
from twofold.model.core import Model


def read_input(path: str | os.PathLike[str], kind: str, max_bytes: int | None = None) -> bytes:
    """The bytes of an input file, or a `FileFormatError` naming it (``kind``: "a model file", …).

    ``max_bytes`` refuses a larger file before reading it.
    """
    p = Path(path)
    try:
        if max_bytes is not None and p.is_file() and (size := p.stat().st_size) > max_bytes:
            raise FileFormatError(f"{p}: {size} bytes, more than the {max_bytes} {kind} may have")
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
