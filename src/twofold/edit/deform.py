"""The control-point group tool of Di Fiore et al. §3.2.5: select, pivot, move, rotate, scale.

Control points across strokes are selected in a view by a lasso (a polygon) or a rectangle, in the
view's screen space (pixels, model origin at (0, 0)). The selection, with a pivot, is a `PointGroup`;
groups nest, a child moving with its parent through the parent's pivot, so a hierarchy follows the
character's anatomy. `deform` applies a group's transforms (translate, rotate about the pivot, scale
about it) to the interpolated control points of the view and time, and stores the result as key
drawings there: a drawn key at that view and time is replaced, elsewhere a key is added. Because
control points move, not pixels, curves that meet stay joined.

Named groups of a hierarchy are driven like the bones of a skeleton (the paper: "a hierarchical model
of a curve drawing ... controlled with the aid of forward and inverse kinematics tools"): `turn` sets
the rotations of named groups (forward kinematics); `reach` turns a chain of nested groups so that a
point carried by the last one lands on a target, by building the chain as a planar skeleton (each
group a bone from its pivot to the next one's, hinged about the view axis, within the group's
``limits``) and solving it with the skeleton's IK (`twofold.skeleton.solve_chain`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.errors import ModelError, TwofoldError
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
    #: the group's name, by which `turn` and `reach` address it
    name: str | None = None
    #: the range ``(min_deg, max_deg)`` that `reach` keeps ``rotate_deg`` in; None: free
    limits: tuple[float, float] | None = None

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
    drawn key there is replaced); a stroke on a bone gets it at its bone's view of that camera view, so
    that posing there shows the moved points. Raises for a mirror partner: its keys are its source's.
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
        # a stroke on a bone is keyed in its bone's view, where it is drawn from
        here, to_key = ev.key_space(sid, yaw, pitch, time)
        pts = to_key(pts)
        keys = list(stroke.keys)
        template = keys[0]
        new = KeyDrawing(here[0], here[1], pts, float(time), template.sharp, template.tension, template.widths)
        for k, key in enumerate(keys):
            if view_key(key.yaw_deg, key.pitch_deg) == here and key.time == time:
                keys[k] = dataclasses.replace(new, sharp=key.sharp, tension=key.tension, widths=key.widths,
                                              normals=key.normals)
                break
        else:
            keys.append(new)
        strokes[index[sid]] = dataclasses.replace(stroke, keys=tuple(keys))
    return dataclasses.replace(model, strokes=tuple(strokes))


def _renamed(group: PointGroup, change: Mapping[str, float], add: bool, seen: set[str]) -> PointGroup:
    children = tuple(_renamed(c, change, add, seen) for c in group.children)
    rotate = group.rotate_deg
    if group.name is not None and group.name in change:
        seen.add(group.name)
        rotate = rotate + change[group.name] if add else float(change[group.name])
    return dataclasses.replace(group, rotate_deg=rotate, children=children)


def turn(group: PointGroup, angles: Mapping[str, float]) -> PointGroup:
    """Forward kinematics: ``group``'s hierarchy with the named groups' ``rotate_deg`` set to ``angles``."""
    seen: set[str] = set()
    out = _renamed(group, angles, False, seen)
    missing = sorted(set(angles) - seen)
    if missing:
        raise TwofoldError(f"turn: no group is named {missing[0]!r}")
    return out


def _world(group: PointGroup, parent: NDArray[np.float64], out: dict[str, tuple[PointGroup, NDArray]]) -> None:
    """Each named group's (group, world matrix) under the current transforms, as `deform` applies them."""
    m = group.matrix() @ parent
    if group.name is not None:
        out[group.name] = (group, m)
    for child in group.children:
        moved_pivot = (m @ np.array([*child.pivot, 1.0]))[:2]
        _world(dataclasses.replace(child, pivot=(float(moved_pivot[0]), float(moved_pivot[1]))), m, out)


def _apply(m: NDArray[np.float64], xy: NDArray[np.float64]) -> NDArray[np.float64]:
    return (m @ np.array([xy[0], xy[1], 1.0]))[:2]


@dataclass(frozen=True)
class ReachResult:
    """What `reach` made: the turned hierarchy, whether the end reached the target, and where it is."""

    group: PointGroup
    reached: bool
    distance: float
    end: tuple[float, float]


def reach(group: PointGroup, chain: Sequence[str], end: tuple[float, float], target: tuple[float, float],
          tolerance: float = 1e-3) -> ReachResult:
    """Inverse kinematics: turn the groups of ``chain`` so that ``end`` moves onto ``target``.

    chain : names of nested groups from the outermost to the innermost, each a child of the one before.
    end : a point (view pixels, as shown now, after the current transforms) carried by the last group,
        e.g. a fingertip. A target out of reach stretches the chain toward it (``reached`` is False).
    Each group turns about its pivot as it is now; its ``limits`` bound its ``rotate_deg``.
    """
    from twofold.skeleton import Bone, HingeLimit, Skeleton, solve_chain

    if not chain:
        raise TwofoldError("reach: the chain names no group")
    world: dict[str, tuple[PointGroup, NDArray]] = {}
    _world(group, np.eye(3), world)
    for name in chain:
        if name not in world:
            raise TwofoldError(f"reach: no group is named {name!r}")
    for a, b in zip(chain[:-1], chain[1:]):
        if not any(c.name == b for c in world[a][0].children):
            raise TwofoldError(f"reach: group {b!r} follows {a!r} in the chain but is not its child")
    pivots = [_apply(world[n][1], np.asarray(world[n][0].pivot, float)) for n in chain]
    joints = [*pivots, np.asarray(end, dtype=float)]
    bones = []
    for k, name in enumerate(chain):
        g = world[name][0]
        lo, hi = g.limits if g.limits is not None else (-180.0, 180.0)
        if not lo <= g.rotate_deg <= hi:
            raise TwofoldError(f"reach: group {name!r} turns {g.rotate_deg:g}°, outside its limits {lo:g}..{hi:g}°")
        # a planar hinge about the view axis keeps the solution in the picture
        limit = HingeLimit((0.0, 0.0, 1.0), max(lo - g.rotate_deg, -180.0), min(hi - g.rotate_deg, 180.0))
        step = joints[k + 1] - joints[k]
        length = float(np.hypot(*step))
        direction = np.array([step[0] / length, step[1] / length, 0.0] if length > 1e-12 else [1.0, 0.0, 0.0])
        head = np.array([joints[0][0], joints[0][1], 0.0] if k == 0 else [0.0, 0.0, 0.0])
        bones.append(Bone(f"g{k}", parent=None if k == 0 else f"g{k - 1}", head=head, length=length,
                          direction=direction, limit=limit))
    try:
        result = solve_chain(Skeleton(tuple(bones)), [b.id for b in bones], (target[0], target[1], 0.0),
                             tolerance=tolerance)
    except ModelError as e:  # a chain the skeleton cannot hold (not expected from the checks above)
        raise TwofoldError(f"reach: {e}") from e
    q = result.rotations
    # each bone turns about z only (its hinge): the quaternion (cos θ/2, 0, 0, sin θ/2)
    deltas = {name: (math.degrees(2.0 * math.atan2(float(q[k, 3]), float(q[k, 0]))) + 180.0) % 360.0 - 180.0
              for k, name in enumerate(chain)}
    turned = _renamed(group, deltas, True, set())
    after: dict[str, tuple[PointGroup, NDArray]] = {}
    _world(turned, np.eye(3), after)
    last = chain[-1]
    moved_end = _apply(after[last][1] @ np.linalg.inv(world[last][1]), np.asarray(end, float))
    distance = float(np.hypot(*(moved_end - np.asarray(target, float))))
    return ReachResult(turned, distance <= tolerance, distance, (float(moved_end[0]), float(moved_end[1])))
