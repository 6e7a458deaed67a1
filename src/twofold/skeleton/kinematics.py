"""Forward kinematics: the world frames of all bones from their pose rotations, in a few numpy operations.

Each bone's frame relative to its parent's is the affine map A = [L | o]: L = rest·pose (the rest
orientation, then the pose rotation, both in the bone's parent frame) and o the head offset (measured
from the parent's tail or head, see `twofold.skeleton.bones`). A bone's world frame is the product of
the A's from the root down. Rather than walking the tree level by level, `pose_skeleton` composes all
bones at once by pointer jumping: each step replaces every bone's map to its current ancestor by the map
to that ancestor's ancestor, so a skeleton of depth D needs ⌈log₂ D⌉ batched 4×4 products (3 for a
20-bone biped). The ancestor tables of the steps are computed once per skeleton, in `SkeletonRig`.
"""

from __future__ import annotations

import weakref
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.errors import ModelError
from twofold.skeleton.bones import Skeleton, topological_order
from twofold.skeleton.limits import ConeLimit, HingeLimit
from twofold.skeleton.quaternions import quat_normalize, quat_to_matrix


def _read_only(a: NDArray) -> NDArray:
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class SkeletonRig:
    """A skeleton compiled into arrays for posing; computed once per skeleton by `rig_for`.

    parent : (B,) int, −1 for the root;  order : (B,) int, parents before children
    offset : (B, 3) each head in its parent's frame, the parent's tail included where it counts
    rest : (B, 4) unit rest quaternions;  rest_matrix : (B, 3, 3)
    direction : (B, 3) unit;  length : (B,);  tail_local : (B, 3) = direction·length
    jumps : per pointer-jumping step, (B + 1,) the ancestor of each bone (index B is the world, its own
        ancestor)
    """

    bone_ids: tuple[str, ...]
    index: Mapping[str, int]
    parent: NDArray[np.intp]
    order: NDArray[np.intp]
    depth: NDArray[np.intp]
    offset: NDArray[np.float64]
    rest: NDArray[np.float64]
    rest_matrix: NDArray[np.float64]
    direction: NDArray[np.float64]
    length: NDArray[np.float64]
    tail_local: NDArray[np.float64]
    jumps: tuple[NDArray[np.intp], ...]
    root: int
    #: each bone's joint limit, or None
    limits: tuple[HingeLimit | ConeLimit | None, ...]
    #: (B + 1, 4, 4) the constant part of the local maps: offsets, the homogeneous row, the world's identity
    template: NDArray[np.float64]

    @classmethod
    def build(cls, skeleton: Skeleton) -> SkeletonRig:
        bones = skeleton.bones
        n = len(bones)
        index = {b.id: i for i, b in enumerate(bones)}
        parent = np.array([-1 if b.parent is None else index[b.parent] for b in bones], dtype=np.intp)
        order = np.array(topological_order(parent.tolist()), dtype=np.intp)
        depth = np.zeros(n, dtype=np.intp)
        for i in order:
            depth[i] = 0 if parent[i] < 0 else depth[parent[i]] + 1
        rest = quat_normalize(np.stack([b.rest_rotation for b in bones]))
        direction = np.stack([b.direction for b in bones])
        direction = direction / np.linalg.norm(direction, axis=1, keepdims=True)
        length = np.array([float(b.length) for b in bones])
        tail_local = direction * length[:, None]
        offset = np.stack([b.head for b in bones]).astype(np.float64)
        for i, b in enumerate(bones):
            if b.parent is not None and b.relative_to == "tail":
                offset[i] += tail_local[parent[i]]
        # pointer jumping: ancestors at distance 1, 2, 4, … until every bone reaches the world (index n)
        anc = np.where(parent < 0, n, parent).astype(np.intp)
        anc = np.append(anc, n)
        jumps = []
        while np.any(anc[:n] != n):
            jumps.append(_read_only(anc.copy()))
            anc = anc[anc]
        template = np.zeros((n + 1, 4, 4))
        template[:n, :3, 3] = offset
        template[:, 3, 3] = 1.0
        template[n, :3, :3] = np.eye(3)
        return cls(
            bone_ids=tuple(index), index=index, parent=_read_only(parent), order=_read_only(order),
            depth=_read_only(depth), offset=_read_only(offset), rest=_read_only(rest),
            rest_matrix=_read_only(quat_to_matrix(rest)), direction=_read_only(direction),
            length=_read_only(length), tail_local=_read_only(tail_local), jumps=tuple(jumps),
            root=int(np.flatnonzero(parent < 0)[0]), limits=tuple(b.limit for b in bones),
            template=_read_only(template),
        )

    @property
    def n_bones(self) -> int:
        return len(self.bone_ids)

    def indices(self, bone_ids: tuple[str, ...] | list[str], where: str = "bones") -> NDArray[np.intp]:
        """The indices of ``bone_ids``; `ModelError` naming ``where`` and the first unknown id."""
        out = []
        for k, b in enumerate(bone_ids):
            i = self.index.get(b)
            if i is None:
                raise ModelError([(f"{where}/{k}", f"no bone \"{b}\" in the skeleton")])
            out.append(i)
        return np.array(out, dtype=np.intp)


_RIGS: dict[int, tuple[weakref.ref[Skeleton], SkeletonRig]] = {}


def rig_for(skeleton: Skeleton | SkeletonRig) -> SkeletonRig:
    """The compiled rig of ``skeleton``, built on first use and kept while the skeleton lives."""
    if isinstance(skeleton, SkeletonRig):
        return skeleton
    key = id(skeleton)
    entry = _RIGS.get(key)
    if entry is None or entry[0]() is not skeleton:
        rig = SkeletonRig.build(skeleton)
        _RIGS[key] = (weakref.ref(skeleton), rig)
        weakref.finalize(skeleton, _RIGS.pop, key, None)
        return rig
    return entry[1]


@dataclass(frozen=True, eq=False)
class SkeletonPose:
    """The world frames of a posed skeleton, in the skeleton's bone order.

    rotations : (B, 3, 3) each bone frame's world rotation (columns: the frame's axes in world space)
    heads : (B, 3) each frame's origin;  tails : (B, 3) head + rotation·(direction·length)
    """

    bone_ids: tuple[str, ...]
    rotations: NDArray[np.float64]
    heads: NDArray[np.float64]
    tails: NDArray[np.float64]

    def index(self, bone_id: str) -> int:
        return self.bone_ids.index(bone_id)


def pose_skeleton(skeleton: Skeleton | SkeletonRig, rotations: ArrayLike | None = None,
                  root_position: ArrayLike = (0.0, 0.0, 0.0)) -> SkeletonPose:
    """Forward kinematics: every bone's world rotation, head and tail.

    rotations : (B, 4) float, optional
        Each bone's pose rotation (w, x, y, z) relative to its rest frame, in ``skeleton.bones`` order;
        normalised here. None is the rest pose. `pose_rotations` makes one from a {bone id: rotation}.
    root_position : (3,) float
        Where the skeleton's origin is placed in world (object) space; the root's head is there plus
        the root's own ``head``.
    """
    rig = rig_for(skeleton)
    n = rig.n_bones
    if rotations is None:
        local_m = rig.rest_matrix
    else:
        pose_q = np.asarray(rotations, dtype=np.float64)
        if pose_q.shape != (n, 4):
            raise ModelError([("rotations", f"expected one quaternion (w, x, y, z) per bone, shape ({n}, 4), "
                                            f"got {pose_q.shape}")])
        pose_q = pose_q / np.sqrt(np.einsum("ij,ij->i", pose_q, pose_q))[:, None]
        local_m = np.matmul(rig.rest_matrix, quat_to_matrix(pose_q))
    m = rig.template.copy()
    m[:n, :3, :3] = local_m
    m[rig.root, :3, 3] += np.asarray(root_position, dtype=np.float64)
    for anc in rig.jumps:
        m = np.matmul(m[anc], m)
    world = m[:n, :3, :3]
    heads = m[:n, :3, 3]
    tails = heads + np.einsum("bij,bj->bi", world, rig.tail_local)
    return SkeletonPose(rig.bone_ids, world, heads, tails)


def pose_rotations(skeleton: Skeleton | SkeletonRig, rotations: Mapping[str, ArrayLike]) -> NDArray[np.float64]:
    """A (B, 4) pose-rotation array from {bone id: quaternion}; bones not named keep the identity."""
    rig = rig_for(skeleton)
    out = np.zeros((rig.n_bones, 4))
    out[:, 0] = 1.0
    for bone_id, q in rotations.items():
        i = rig.index.get(bone_id)
        if i is None:
            raise ModelError([("rotations", f"no bone \"{bone_id}\" in the skeleton")])
        out[i] = quat_normalize(q)
    return out
