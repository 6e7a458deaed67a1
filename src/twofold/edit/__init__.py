"""Editing a model: high-level tools that make new key drawings (Di Fiore et al. level 3)."""

from twofold.edit.deform import PointGroup, Selection, deform, select_points

__all__ = ["PointGroup", "Selection", "deform", "select_points"]
