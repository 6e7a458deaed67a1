"""The authored skeleton: bones in a hierarchy, each with a rest transform (Di Fiore et al. 2001, §3.2.4).

A bone is a frame (a rotation and an origin, its *head*) and a segment from the head to its *tail*:
``tail = head + R·(direction·length)``. Its rest frame is its parent's frame turned by ``rest_rotation``;
its head sits at ``head`` in the parent's frame, measured from the parent's tail (``relative_to="tail"``,
the default: a connected limb) or from the parent's head (``"frame"``: a bone placed freely on its
parent). A root's head and rest orientation are in skeleton space, which `pose_skeleton` places at the
root position.

The frame is where strokes attached to the bone are defined, and the segment is what IK aims and what
depth is measured on. They are kept apart on purpose: with the default identity rest orientation every
bone's frame is parallel to object space at rest, so the artist draws a bone's strokes in the
character's own views (front, side, top), whatever way the bone points. ``direction`` says which way
that is in the bone's frame; the default (0, 1, 0) hangs down the screen (y is down), as a resting
arm or leg does; a spine or a neck points up, (0, −1, 0).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.errors import ModelError
from twofold.evaluate.graphs import find_cycle
from twofold.skeleton.limits import ConeLimit, HingeLimit

HeadRelativeTo = Literal["tail", "frame"]
HEAD_RELATIVE_TO: tuple[str, ...] = ("tail", "frame")

#: a bone's direction in its own frame unless given: down the screen
DEFAULT_DIRECTION = (0.0, 1.0, 0.0)


def _frozen_vector(values: ArrayLike) -> NDArray[np.float64]:
    arr = np.array(values, dtype=np.float64).reshape(-1)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class Bone:
    """One bone: its place in the hierarchy, its rest transform, its length and its joint limit.

    head : (3,) float
        The head (the frame's origin) in the parent's frame, from the parent's tail or head as
        ``relative_to`` says; a root's head is in skeleton space.
    rest_rotation : (4,) float
        The rest orientation relative to the parent's frame, a unit quaternion (w, x, y, z); see
        `twofold.skeleton.quaternions.axis_angle`. Normalised when the skeleton is compiled.
    direction : (3,) float
        Which way the bone points in its own frame (normalised when compiled); the tail is
        ``head + R·(direction·length)``.
    length : float
        Head to tail, ≥ 0, in object units (pixels).
    """

    id: str
    parent: str | None = None
    head: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    rest_rotation: NDArray[np.float64] = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    length: float = 0.0
    direction: NDArray[np.float64] = field(default_factory=lambda: np.array(DEFAULT_DIRECTION))
    relative_to: HeadRelativeTo = "tail"
    #: the joint limit of the bone's pose rotation, respected by the IK chain solver
    limit: HingeLimit | ConeLimit | None = None
    name: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "head", _frozen_vector(self.head))
        object.__setattr__(self, "rest_rotation", _frozen_vector(self.rest_rotation))
        object.__setattr__(self, "direction", _frozen_vector(self.direction))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Bone):
            return NotImplemented
        return (
            self.id == other.id
            and self.parent == other.parent
            and self.head.shape == other.head.shape
            and bool(np.array_equal(self.head, other.head))
            and self.rest_rotation.shape == other.rest_rotation.shape
            and bool(np.array_equal(self.rest_rotation, other.rest_rotation))
            and self.length == other.length
            and self.direction.shape == other.direction.shape
            and bool(np.array_equal(self.direction, other.direction))
            and self.relative_to == other.relative_to
            and self.limit == other.limit
            and self.name == other.name
        )

    __hash__ = None  # type: ignore[assignment]


def _vector_problem(values: NDArray[np.float64], size: int, what: str, nonzero: bool) -> str | None:
    if values.shape != (size,):
        return f"{what} must have {size} numbers, got {values.size}"
    if not np.all(np.isfinite(values)):
        return f"{what} must be finite, got {values.tolist()}"
    if nonzero and float(np.linalg.norm(values)) < 1e-12:
        return f"{what} is the zero vector"
    return None


def _bone_problems(bone: Bone) -> list[str]:
    problems = []
    for values, size, what, nonzero in (
        (bone.head, 3, "head", False),
        (bone.rest_rotation, 4, "rest_rotation (a quaternion w, x, y, z)", True),
        (bone.direction, 3, "direction", True),
    ):
        p = _vector_problem(values, size, what, nonzero)
        if p:
            problems.append(p)
    if not (isinstance(bone.length, numbers.Real) and not isinstance(bone.length, bool) and math.isfinite(bone.length) and bone.length >= 0):
        problems.append(f"length must be a finite number ≥ 0, got {bone.length!r}")
    if bone.relative_to not in HEAD_RELATIVE_TO:
        problems.append(f"relative_to must be one of {', '.join(HEAD_RELATIVE_TO)}, got {bone.relative_to!r}")
    if bone.limit is not None:
        if not isinstance(bone.limit, HingeLimit | ConeLimit):
            problems.append(f"limit must be a HingeLimit or ConeLimit, got {type(bone.limit).__name__}")
        elif (p := bone.limit.problem()) is not None:
            problems.append(f"limit: {p}")
    return problems


def topological_order(parents: list[int]) -> list[int]:
    """Bone indices with every parent before its children (−1 is no parent); siblings keep their order."""
    children: dict[int, list[int]] = {}
    for i, p in enumerate(parents):
        children.setdefault(p, []).append(i)
    order: list[int] = []
    stack = list(reversed(children.get(-1, [])))
    while stack:
        i = stack.pop()
        order.append(i)
        stack.extend(reversed(children.get(i, [])))
    return order


@dataclass(frozen=True, eq=False)
class Skeleton:
    """Bones in a hierarchy with one root, validated on construction.

    Raises `twofold.errors.ModelError` listing every problem, each naming its bone: a duplicate id, a
    parent that is not a bone of the skeleton, a cycle of parents, no root or several, a bad number.
    The computed state (topological order, arrays) lives in `twofold.skeleton.kinematics.SkeletonRig`.
    """

    bones: tuple[Bone, ...]
    name: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "bones", tuple(self.bones))
        problems = _skeleton_problems(self.bones)
        if problems:
            raise ModelError(problems)

    @property
    def bone_ids(self) -> tuple[str, ...]:
        return tuple(b.id for b in self.bones)

    @property
    def root(self) -> Bone:
        """The one bone without a parent."""
        return next(b for b in self.bones if b.parent is None)

    def index(self, bone_id: str) -> int:
        """The position of bone ``bone_id`` in ``bones``; `ModelError` naming it when there is none."""
        for i, b in enumerate(self.bones):
            if b.id == bone_id:
                return i
        raise ModelError([("/bones", f"no bone \"{bone_id}\" in the skeleton (bones: {', '.join(self.bone_ids)})")])

    def bone(self, bone_id: str) -> Bone:
        return self.bones[self.index(bone_id)]

    def children(self, bone_id: str) -> tuple[str, ...]:
        return tuple(b.id for b in self.bones if b.parent == bone_id)


def _skeleton_problems(bones: Iterable[Bone]) -> list[tuple[str, str]]:
    bones = tuple(bones)
    problems: list[tuple[str, str]] = []
    if not bones:
        return [("/bones", "a skeleton needs at least one bone, got none")]
    first: dict[str, int] = {}
    for i, bone in enumerate(bones):
        place = f"/bones/{i}"
        if not isinstance(bone, Bone):
            problems.append((place, f"expected a Bone, got {type(bone).__name__}"))
            continue
        if not isinstance(bone.id, str) or not bone.id:
            problems.append((place, f"a bone id must be a non-empty string, got {bone.id!r}"))
        elif bone.id in first:
            problems.append((place, f"bone \"{bone.id}\": duplicate id, bone {first[bone.id]} has it too"))
        else:
            first[bone.id] = i
        problems += [(place, f"bone \"{bone.id}\": {p}") for p in _bone_problems(bone)]
    if problems:
        return problems
    for i, bone in enumerate(bones):
        if bone.parent is not None and bone.parent not in first:
            problems.append((f"/bones/{i}/parent",
                             f"bone \"{bone.id}\": parent \"{bone.parent}\" is not a bone of the skeleton"))
        elif bone.parent == bone.id:
            problems.append((f"/bones/{i}/parent", f"bone \"{bone.id}\" is its own parent"))
    if problems:
        return problems
    graph: dict[int, list[tuple[int, int]]] = {}
    for i, b in enumerate(bones):
        if b.parent is not None:
            graph.setdefault(first[b.parent], []).append((i, i))
    cycle = find_cycle(graph)
    if cycle is not None:
        # the edges of the cycle are labelled by their child bone: each one's parent is the one before
        ring = ", ".join(f"\"{bones[i].id}\" has parent \"{bones[i].parent}\"" for i in cycle)
        problems.append((f"/bones/{cycle[0]}/parent",
                         f"bone \"{bones[cycle[0]].id}\": parents form a cycle ({ring})"))
        return problems
    roots = [b.id for b in bones if b.parent is None]
    if len(roots) != 1:
        listed = ", ".join(f"\"{r}\"" for r in roots)
        problems.append(("/bones", f"a skeleton has exactly one root (a bone without parent), got {len(roots)}: {listed}"))
    return problems
