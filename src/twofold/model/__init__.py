"""Authored data: `Model`, `Stroke`, `KeyDrawing`, `Group`, `Style`, `Canvas`, `Metadata`."""

from twofold.model.core import (
    ANCHOR_MODES,
    CURVE_KINDS,
    DEFAULT_HYSTERESIS_PX,
    SHAPE_BLENDS,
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
    Timeline,
    VisibilityRule,
)

__all__ = [
    "ANCHOR_MODES", "CURVE_KINDS", "SHAPE_BLENDS", "Canvas", "DeriveSwitches", "ExtremeFrame", "Group", "KeyDrawing", "KochanekBartels",
    "Metadata", "Model", "OverlapConstraint", "Region", "Stroke", "Style", "Timeline", "VisibilityRule",
    "DEFAULT_HYSTERESIS_PX",
]
