"""Strokes on bones: each stroke's frame in the world, from the bone (or two bones) it is attached to.

Di Fiore et al. §3.2.4: a sub-object's control points are defined in a local coordinate system placed
on its bone, and an attribution "can be weighted across two connected bones". Here a stroke's frame is

- attached to one bone: that bone's frame (rotation, and the head as origin);
- weighted across two connected bones a, b (one the parent of the other) with weights (1 − w, w): the
  rotation slerp(R_a, R_b, w) (or nlerp), the origin (1 − w)·head_a + w·head_b.

So the weights (1, 0) give exactly bone a's frame and (0, 1) bone b's, and everything in between is
continuous. A stroke's point p (in its frame) is at origin + R·p in the world, and the camera sees the
stroke as `twofold.skeleton.views.view_of_bone` of R says.

`attachment_table` checks the attachments against a skeleton once; `attachment_frames` then gives all
strokes' frames of a pose in a few vectorised operations.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.errors import ModelError
from twofold.skeleton.bones import Skeleton
from twofold.skeleton.kinematics import SkeletonPose, SkeletonRig, rig_for
from twofold.skeleton.quaternions import quat_from_matrix, quat_power, quat_to_matrix

RotationBlend = Literal["slerp", "nlerp"]
ROTATION_BLENDS: tuple[str, ...] = ("slerp", "nlerp")

#: weights must sum to 1 within this
WEIGHT_SUM_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Attachment:
    """Which bone a stroke is on: one bone id, or two connected bones and their weights (summing to 1).

    ``Attachment("forearm")``, ``Attachment(("upper_arm", "forearm"), (0.3, 0.7))``.
    """

    #: a bone id or a tuple of one or two; always a tuple after construction
    bones: tuple[str, ...] | str
    weights: tuple[float, ...] = (1.0,)

    def __post_init__(self) -> None:
        bones = (self.bones,) if isinstance(self.bones, str) else tuple(self.bones)
        object.__setattr__(self, "bones", bones)
        object.__setattr__(self, "weights", tuple(float(w) for w in self.weights))


def _attachment_problem(att: Attachment, rig: SkeletonRig) -> str | None:
    names = ", ".join(f"\"{b}\"" for b in att.bones)
    if len(att.bones) not in (1, 2):
        return f"attachment to {names}: a stroke is on one bone or weighted across two, got {len(att.bones)}"
    for b in att.bones:
        if b not in rig.index:
            return f"attachment to {names}: no bone \"{b}\" in the skeleton"
    if len(att.weights) != len(att.bones):
        return f"attachment to {names}: {len(att.bones)} bones but {len(att.weights)} weights"
    if not all(math.isfinite(w) and w >= 0.0 for w in att.weights):
        return f"attachment to {names}: weights must be finite and ≥ 0, got {list(att.weights)}"
    if abs(sum(att.weights) - 1.0) > WEIGHT_SUM_TOLERANCE:
        return f"attachment to {names}: weights must sum to 1, got {list(att.weights)} (sum {sum(att.weights)})"
    if len(att.bones) == 2:
        ia, ib = (rig.index[x] for x in att.bones)
        if ia == ib:
            return f"attachment to {names}: the two bones are one"
        if rig.parent[ia] != ib and rig.parent[ib] != ia:
            return f"attachment to {names}: weighted bones must be connected (one the parent of the other)"
    return None


@dataclass(frozen=True, eq=False)
class AttachmentTable:
    """Attachments compiled against a skeleton.

    first, second : (S,) int, bone indices (second = first for a stroke on one bone)
    weight : (S,) float, the weight of ``second``
    blended : (K,) int, the strokes whose weight is strictly between 0 and 1
    """

    first: NDArray[np.intp]
    second: NDArray[np.intp]
    weight: NDArray[np.float64]
    blended: NDArray[np.intp]

    def __len__(self) -> int:
        return len(self.first)


def attachment_table(skeleton: Skeleton | SkeletonRig, attachments: Sequence[Attachment],
                     where: str = "/attachments") -> AttachmentTable:
    """Check ``attachments`` against ``skeleton`` and compile them; `ModelError` naming each bad one."""
    rig = rig_for(skeleton)
    problems = []
    for s, att in enumerate(attachments):
        p = _attachment_problem(att, rig)
        if p is not None:
            problems.append((f"{where}/{s}", p))
    if problems:
        raise ModelError(problems)
    first = np.array([rig.index[a.bones[0]] for a in attachments], dtype=np.intp)
    second = np.array([rig.index[a.bones[-1]] for a in attachments], dtype=np.intp)
    weight = np.array([a.weights[-1] if len(a.bones) == 2 else 0.0 for a in attachments], dtype=np.float64)
    blended = np.flatnonzero((weight > 0.0) & (weight < 1.0)).astype(np.intp)
    return AttachmentTable(first, second, weight, blended)


def blend_frames(rotation_a: ArrayLike, origin_a: ArrayLike, rotation_b: ArrayLike, origin_b: ArrayLike,
                 weight_b: ArrayLike, blend: RotationBlend = "slerp") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Frames between a (weight 0) and b (weight 1): rotations (..., 3, 3), origins (..., 3).

    The rotation is R_a·(R_aᵀR_b)^w, slerp along the shorter arc, or its normalised linear blend
    (``"nlerp"``: the same path, not at constant speed); the origin is the linear blend.
    """
    ra = np.asarray(rotation_a, dtype=np.float64)
    rb = np.asarray(rotation_b, dtype=np.float64)
    w = np.asarray(weight_b, dtype=np.float64)
    relative = quat_from_matrix(np.matmul(np.swapaxes(ra, -1, -2), rb))  # w ≥ 0: the shorter arc
    if blend == "slerp":
        part = quat_power(relative, w)
    elif blend == "nlerp":
        part = (1.0 - w)[..., None] * np.array([1.0, 0.0, 0.0, 0.0]) + w[..., None] * relative
        part = part / np.linalg.norm(part, axis=-1, keepdims=True)
    else:
        raise ModelError([("blend", f"rotation blend must be one of {', '.join(ROTATION_BLENDS)}, got {blend!r}")])
    rotation = np.matmul(ra, quat_to_matrix(part))
    origin = (1.0 - w)[..., None] * np.asarray(origin_a, dtype=np.float64) + w[..., None] * np.asarray(origin_b)
    return rotation, origin


def attachment_frames(pose: SkeletonPose, table: AttachmentTable,
                      blend: RotationBlend = "slerp") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Every stroke's frame in ``pose``: rotations (S, 3, 3) and origins (S, 3)."""
    rotations = pose.rotations[table.first]
    origins = pose.heads[table.first]
    whole = np.flatnonzero(table.weight >= 1.0)
    if len(whole):
        rotations[whole] = pose.rotations[table.second[whole]]
        origins[whole] = pose.heads[table.second[whole]]
    k = table.blended
    if len(k):
        a, b = table.first[k], table.second[k]
        rotations[k], origins[k] = blend_frames(pose.rotations[a], pose.heads[a], pose.rotations[b], pose.heads[b],
                                                table.weight[k], blend)
    return rotations, origins


def attachment_frame(skeleton: Skeleton | SkeletonRig, pose: SkeletonPose, attachment: Attachment,
                     blend: RotationBlend = "slerp") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """One stroke's frame: rotation (3, 3) and origin (3,). For many strokes, `attachment_frames`."""
    rotations, origins = attachment_frames(pose, attachment_table(skeleton, [attachment]), blend)
    return rotations[0], origins[0]
