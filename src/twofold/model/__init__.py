"""Authored data: `Model`, `Stroke`, `KeyDrawing`, `Group`, `Style`, `Canvas`, `Metadata`."""

from twofold.model.core import (
    ANCHOR_MODES,
    CURVE_KINDS,
    SHAPE_BLENDS,
    Canvas,
    DeriveSwitches,
    Group,
    KeyDrawing,
    Metadata,
    Model,
    Stroke,
    Style,
)

__all__ = [
    "ANCHOR_MODES", "CURVE_KINDS", "SHAPE_BLENDS", "Canvas", "DeriveSwitches", "Group", "KeyDrawing",
    "Metadata", "Model", "Stroke", "Style",
]
