"""twofold: 2.5D cartoon models, hand-drawn vector art that turns to any view."""

import os

from twofold.errors import FileFormatError, ModelError, OutputError, RenderError, TwofoldError, ViewError
from twofold.frame import Drawable, Frame
from twofold.model import (
    Canvas,
    DeriveSwitches,
    ExtremeFrame,
    Group,
    KeyDrawing,
    KochanekBartels,
    Metadata,
    Model,
    OverlapConstraint,
    Region,
    Stroke,
    Style,
    VisibilityRule,
)

__version__ = "0.1.0"


def load(path: str | os.PathLike[str]) -> Model:
    """Read a twofold model file: a `Model`, or `ModelError`/`FileFormatError` naming the place."""
    from twofold.io.jsonfile import load as _load

    return _load(path)


def save(model: Model, path: str | os.PathLike[str]) -> None:
    """Write ``model`` to ``path`` as a twofold JSON document (atomically)."""
    from twofold.io.jsonfile import save as _save

    _save(model, path)


__all__ = [
    "Canvas", "DeriveSwitches", "ExtremeFrame", "Drawable", "FileFormatError", "Frame", "Group", "KeyDrawing", "KochanekBartels", "Metadata",
    "Model", "ModelError", "OutputError", "OverlapConstraint", "Region", "RenderError", "Stroke", "Style", "TwofoldError", "ViewError", "VisibilityRule", "load", "save",
]
