"""Editing a model: high-level tools that make new key drawings (Di Fiore et al. level 3)."""

from twofold.edit.deform import PointGroup, ReachResult, Selection, deform, reach, select_points, turn

__all__ = ["PointGroup", "ReachResult", "Selection", "deform", "reach", "select_points", "turn"]
