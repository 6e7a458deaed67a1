"""`SceneError`: a scene that breaks a rule of the scene format or cannot be rendered."""

from __future__ import annotations

from twofold.errors import ProblemsError


class SceneError(ProblemsError):
    """A scene document or a scene built in code that breaks a rule, or a frame that cannot be rendered."""

    what = "scene"
