"""The control-point group tool of Di Fiore et al. §3.2.5: select, pivot, move, rotate, scale.

Control points across strokes are selected in a view by a lasso (a polygon) or a rectangle, in the
view's screen space (pixels, model origin at (0, 0)). The selection, with a pivot, is a `PointGroup`;
groups nest, a child moving with its parent through the parent's pivot, so a hierarchy follows the
character's anatomy. `deform` applies a group's transforms (translate, rotate about the pivot, scale
about it) to the interpolated control points of the view and time, and stores the result as key
drawings there: a drawn key at that view and time is replaced, elsewhere a key is added. Because
control points move, not pixels, curves that meet stay joined.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.errors import TwofoldError
from twofold.evaluate.pose import evaluator_for
from twofold.evaluate.views import view_key
from twofold.model.core import KeyDrawing, Model


@dataclass(frozen=True)
class Selection:
    """Control points of several strokes: stroke id -> indices of its selected control points."""

    points: Mapping[str, tuple[int, ...]]

    def __len__(self) -> int:
        return sum(len(v) for v in self.points.values())


@dataclass(frozen=True)
class PointGroup:
    """A selection with a pivot and its own transform, and the groups that hang from it.

    The transform maps a point p to pivot + R(rotate_deg)·S(scale)·(p − pivot) + translate. A child's
    points (and its pivot) first follow every ancestor's transform, then its own.
    """

    selection: Selection
    pivot: tuple[float, float]
    translate: tuple[float, float] = (0.0, 0.0)
    rotate_deg: float = 0.0
    scale: tuple[float, float] = (1.0, 1.0)
    children: tuple[PointGroup, ...] = field(default=())

    def matrix(self) -> NDArray[np.float64]:
        """The transform as a 3×3 matrix on (x, y, 1)."""
        c, s = math.cos(math.radians(self.rotate_deg)), math.sin(math.radians(self.rotate_deg))
        px, py = self.pivot
        to_origin = np.array([[1, 0, -px], [0, 1, -py], [0, 0, 1.0]])
        scale = np.diag([self.scale[0], self.scale[1], 1.0])
        rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
        back = np.array([[1, 0, px + self.translate[0]], [0, 1, py + self.translate[1]], [0, 0, 1.0]])
        return back @ rot @ scale @ to_origin


def select_points(model: Model, yaw: float, pitch: float, time: float = 0.0, *,
                  lasso: ArrayLike | None = None,
                  rect: tuple[float, float, float, float] | None = None,
                  strokes: Sequence[str] | None = None) -> Selection:
    """The control points inside a lasso polygon (K, 2) or a rectangle (x0, y0, x1, y1) in the view.

    ``strokes`` limits the search to some strokes; mirror partners are skipped (edit their source).
    """
    if (lasso is None) == (rect is None):
        raise TwofoldError("select_points: give either a lasso polygon or a rectangle")
    if rect is not None:
        x0, y0, x1, y1 = rect
        polygon = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)
    else:
        polygon = np.asarray(lasso, dtype=float).reshape(-1, 2)
        if len(polygon) < 3:
            raise TwofoldError(f"select_points: a lasso needs at least 3 points, got {len(polygon)}")
    import shapely

    area = shapely.Polygon(polygon)
    ev = evaluator_for(model)
    chosen: dict[str, tuple[int, ...]] = {}
    for s in model.strokes:
        if (strokes is not None and s.id not in strokes) or s.mirror_of is not None:
            continue
        pts = ev.control_points(s.id, yaw, pitch, time)
        inside = np.flatnonzero(shapely.intersects_xy(area, pts[:, 0], pts[:, 1])).tolist()  # border included
        if inside:
            chosen[s.id] = tuple(inside)
    return Selection(chosen)


def _moved(group: PointGroup, parent: NDArray[np.float64], out: dict[str, dict[int, NDArray]]) -> None:
    m = group.matrix() @ parent
    for sid, indices in group.selection.points.items():
        out.setdefault(sid, {})
        for i in indices:
            out[sid][i] = m
    for child in group.children:
        # the child's pivot follows its parent: its own transform is taken about the moved pivot
        moved_pivot = (m @ np.array([*child.pivot, 1.0]))[:2]
        _moved(dataclasses.replace(child, pivot=(float(moved_pivot[0]), float(moved_pivot[1]))), m, out)


def deform(model: Model, group: PointGroup, yaw: float, pitch: float, time: float = 0.0) -> Model:
    """``model`` with the group's transforms applied in the view (yaw°, pitch°) at ``time``.

    Each touched stroke gets a key drawing at that view and time holding its moved control points (a
    drawn key there is replaced). Raises for a mirror partner: its keys are its source's.
    """
    ev = evaluator_for(model)
    matrices: dict[str, dict[int, NDArray]] = {}
    _moved(group, np.eye(3), matrices)
    strokes = list(model.strokes)
    index = {s.id: i for i, s in enumerate(strokes)}
    for sid, per_point in matrices.items():
        if sid not in index:
            raise TwofoldError(f"deform: no stroke has the id {sid!r}")
        stroke = strokes[index[sid]]
        if stroke.mirror_of is not None:
            raise TwofoldError(f"deform: {sid!r} is a mirror partner of {stroke.mirror_of!r}; edit that stroke")
        pts = ev.control_points(sid, yaw, pitch, time).copy()
        for i, m in per_point.items():
            if not 0 <= i < len(pts):
                raise TwofoldError(f"deform: stroke {sid!r} has no control point {i}")
            pts[i] = (m @ np.array([pts[i, 0], pts[i, 1], 1.0]))[:2]
        here = view_key(yaw, pitch)
        keys = list(stroke.keys)
        template = keys[0]
        new = KeyDrawing(here[0], here[1], pts, float(time), template.sharp, template.tension, template.widths)
        for k, key in enumerate(keys):
            if view_key(key.yaw_deg, key.pitch_deg) == here and key.time == time:
                keys[k] = dataclasses.replace(new, sharp=key.sharp, tension=key.tension, widths=key.widths)
                break
        else:
            keys.append(new)
        strokes[index[sid]] = dataclasses.replace(stroke, keys=tuple(keys))
    return dataclasses.replace(model, strokes=tuple(strokes))
