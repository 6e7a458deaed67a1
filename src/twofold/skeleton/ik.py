"""Inverse kinematics: pose rotations that bring a chain's end to a target.

Two solvers, both returning an `IKResult` (the full (B, 4) pose rotations, the chain's solved) and
never raising for a target out of reach: the chain then stretches toward it as far as it can and the
result says ``reached=False`` with the distance left.

- `two_bone_ik` / `solve_two_bone`: the analytic solution for two bones (upper arm and forearm, thigh
  and shin) by the law of cosines, exact to round-off. A bend direction (a "pole") chooses, among the
  circle of solutions, the one whose joint lies on its side of the root–target line. It ignores joint
  limits: it is the tool for limbs whose bend direction is the limit.
- `solve_chain`: any chain, with each bone's joint limit. Limits are constraints on rotations (a hinge
  turns about its axis by an angle in a range; a cone bounds the swing of the bone's direction and its
  twist), so the solver works on rotations: cyclic coordinate descent (CCD) turns one joint at a time,
  end to root, to aim the end at the target, and projects each turn onto that joint's limit. CCD is
  robust far from the solution but crawls near it, where joints must move together, so damped least
  squares (Levenberg–Marquardt on small world rotations of the joints) finishes; a joint at a bound that
  a step would push further out loses that direction (an active set), and every step is projected onto
  the limits again. Every rotation returned is inside its limit. Where limits leave the target reachable
  only from another start, a few restarts from seeded poses inside the limits are tried, so the answer
  is the same on every run. FABRIK, the other common choice, moves positions and has to recover
  rotations and re-impose rotation limits afterwards; with limits given as rotations, CCD fits.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.errors import ModelError
from twofold.skeleton.bones import Skeleton
from twofold.skeleton.kinematics import SkeletonRig, pose_skeleton, rig_for
from twofold.skeleton.limits import ConeLimit, HingeLimit
from twofold.skeleton.quaternions import (
    axis_angle,
    quat_from_matrix,
    quat_multiply,
    quat_normalize,
    quat_angle,
    quat_to_matrix,
    rotation_between,
    swing_twist,
    twist_angle,
)

_EPS = 1e-12


@dataclass(frozen=True, eq=False)
class TwoBoneSolution:
    """Where a two-bone chain's joint and end go.

    joint, end : (..., 3) float;  reached : (...,) bool;  distance : (...,) float, end to target
    """

    joint: NDArray[np.float64]
    end: NDArray[np.float64]
    reached: NDArray[np.bool_]
    distance: NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class IKResult:
    """A solved pose.

    rotations : (B, 4) float
        Every bone's pose rotation (w, x, y, z) in skeleton order: the chain's solved, the others as given.
    reached : bool
        The chain's end is within the tolerance of the target.
    distance : float
        From the chain's end to the target, after solving (0 up to round-off when reached).
    end : (3,) float
        Where the chain's end (the last bone's tail) is.
    iterations : int
        Sweeps made (1 for the analytic solver).
    """

    rotations: NDArray[np.float64]
    reached: bool
    distance: float
    end: NDArray[np.float64]
    iterations: int


def _unit(v: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n > _EPS, n, 1.0), n[..., 0]


def _perpendicular(v: NDArray[np.float64]) -> NDArray[np.float64]:
    """A unit vector ⟂ v: v × e for the coordinate axis e least aligned with v."""
    e = np.eye(3)[np.argmin(np.abs(v), axis=-1)]
    return _unit(np.cross(v, e))[0]


def two_bone_ik(root_xyz: ArrayLike, target_xyz: ArrayLike, length_upper: ArrayLike, length_lower: ArrayLike,
                bend_xyz: ArrayLike, tolerance: float = 1e-9) -> TwoBoneSolution:
    """The joint and end of a two-bone chain from ``root_xyz`` reaching for ``target_xyz``: (..., 3) each.

    The joint is on the side of the root–target line that ``bend_xyz`` points to (a direction; only
    its part ⟂ the line counts). A target farther than l1 + l2 is met by the straight chain pointing at
    it, one nearer than |l1 − l2| by the folded chain; both report ``reached=False`` and the distance
    left. Degenerate inputs have a fixed answer: a bend along the line bends toward the coordinate axis
    least aligned with it; a target on the root folds the chain along the bend direction.
    """
    r = np.asarray(root_xyz, dtype=np.float64)
    t = np.asarray(target_xyz, dtype=np.float64)
    bend = np.asarray(bend_xyz, dtype=np.float64)
    l1 = np.asarray(length_upper, dtype=np.float64)
    l2 = np.asarray(length_lower, dtype=np.float64)
    axis, d = _unit(t - r)
    bend_unit, bend_norm = _unit(np.broadcast_to(bend, np.broadcast_shapes(bend.shape, axis.shape)))
    on_root = d <= _EPS
    axis = np.where(on_root[..., None], bend_unit, axis)
    n = bend_unit - np.sum(bend_unit * axis, axis=-1, keepdims=True) * axis
    n, n_norm = _unit(n)
    n = np.where(on_root[..., None], bend_unit, np.where((n_norm > 1e-9)[..., None], n, _perpendicular(axis)))
    dc = np.clip(d, np.abs(l1 - l2), l1 + l2)
    # the law of cosines: the joint's foot on the line is a from the root, the joint h off it
    safe = np.where(dc > _EPS, dc, 1.0)
    a = np.where(dc > _EPS, (l1 * l1 - l2 * l2 + dc * dc) / (2.0 * safe), 0.0)
    h = np.sqrt(np.maximum(l1 * l1 - a * a, 0.0))
    joint = r + a[..., None] * axis + h[..., None] * n
    end = r + dc[..., None] * axis
    distance = np.linalg.norm(t - end, axis=-1)
    return TwoBoneSolution(joint, end, distance <= tolerance, distance)


def _parent_rotation(pose_rotations: NDArray[np.float64], rig: SkeletonRig, bone: int) -> NDArray[np.float64]:
    p = int(rig.parent[bone])
    return np.eye(3) if p < 0 else pose_rotations[p]


def _turn_world(rotations: NDArray[np.float64], rig: SkeletonRig, world_rotations: NDArray[np.float64],
                bone: int, delta: NDArray[np.float64]) -> None:
    """Turn ``bone`` by the world rotation ``delta`` (3, 3): its pose rotation P becomes F*·delta·F·P."""
    frame = _parent_rotation(world_rotations, rig, bone) @ rig.rest_matrix[bone]
    local = frame.T @ delta @ frame
    rotations[bone] = quat_normalize(quat_multiply(quat_from_matrix(local), rotations[bone]))


def _check_chain(rig: SkeletonRig, chain: Sequence[str]) -> list[int]:
    if len(chain) == 0:
        raise ModelError([("chain", "an IK chain needs at least one bone, got none")])
    idx = [int(i) for i in rig.indices(list(chain), where="chain")]
    for k in range(1, len(idx)):
        if int(rig.parent[idx[k]]) != idx[k - 1]:
            parent = rig.parent[idx[k]]
            has = f"\"{rig.bone_ids[parent]}\"" if parent >= 0 else "none (it is the root)"
            raise ModelError([(f"chain/{k}", f"bone \"{chain[k]}\" follows \"{chain[k - 1]}\" in the IK chain but "
                                             f"its parent is {has}")])
    return idx


def _start(rig: SkeletonRig, rotations: ArrayLike | None) -> NDArray[np.float64]:
    if rotations is None:
        out = np.zeros((rig.n_bones, 4))
        out[:, 0] = 1.0
        return out
    out = np.array(rotations, dtype=np.float64)
    if out.shape != (rig.n_bones, 4):
        raise ModelError([("rotations", f"expected one quaternion per bone, shape ({rig.n_bones}, 4), got {out.shape}")])
    return quat_normalize(out)


def solve_two_bone(skeleton: Skeleton | SkeletonRig, upper: str, lower: str, target_xyz: ArrayLike,
                   bend_direction: ArrayLike | None = None, rotations: ArrayLike | None = None,
                   root_position: ArrayLike = (0.0, 0.0, 0.0), tolerance: float = 1e-9) -> IKResult:
    """Analytic IK for bone ``lower`` (a child of ``upper``): its tail to ``target_xyz``.

    ``bend_direction`` (world, (3,)) says which side the joint goes; None keeps the chain's current
    bend plane. Each bone turns by the smallest rotation that aims it, so its twist is kept from
    ``rotations`` (the pose to start from; None is the rest pose). Joint limits are not applied.
    """
    rig = rig_for(skeleton)
    iu, il = _check_chain(rig, [upper, lower])
    rot = _start(rig, rotations)
    target = np.asarray(target_xyz, dtype=np.float64)
    pose = pose_skeleton(rig, rot, root_position)
    root, joint_now = pose.heads[iu], pose.heads[il]
    l1 = float(np.linalg.norm(joint_now - root))
    l2 = float(rig.length[il])
    if bend_direction is None:
        # the joint's offset from the line from the root to the chain's end now: the current bend
        line, size = _unit(pose.tails[il] - root)
        bend = joint_now - root - float((joint_now - root) @ line) * line if size > _EPS else joint_now - root
    else:
        bend = np.asarray(bend_direction, dtype=np.float64)
    solution = two_bone_ik(root, target, l1, l2, bend)
    if l1 > _EPS:
        _turn_world(rot, rig, pose.rotations, iu, quat_to_matrix(rotation_between(joint_now - root, solution.joint - root)))
        pose = pose_skeleton(rig, rot, root_position)
    if l2 > _EPS:
        joint, end_now = pose.heads[il], pose.tails[il]
        _turn_world(rot, rig, pose.rotations, il, quat_to_matrix(rotation_between(end_now - joint, solution.end - joint)))
        pose = pose_skeleton(rig, rot, root_position)
    end = pose.tails[il]
    distance = float(np.linalg.norm(target - end))
    return IKResult(rot, distance <= tolerance, distance, end, 1)


class _Chain:
    """One IK chain of a rig: its bones, their limits, and the fixed frame of the chain's parent."""

    def __init__(self, rig: SkeletonRig, idx: list[int], limits: Sequence[HingeLimit | ConeLimit | None],
                 base_rotation: NDArray[np.float64], base_head: NDArray[np.float64]) -> None:
        self.rig, self.idx, self.base_rotation, self.base_head = rig, idx, base_rotation, base_head
        self.limits = [limits[b] for b in idx]
        self.segments = [rig.offset[b] for b in idx[1:]] + [rig.tail_local[idx[-1]]]
        self.reach = float(sum(np.linalg.norm(seg) for seg in self.segments))

    def clamp(self, k: int, q: NDArray[np.float64]) -> NDArray[np.float64]:
        limit = self.limits[k]
        return q if limit is None else limit.clamp(q, self.rig.direction[self.idx[k]])

    def frames(self, rot: NDArray[np.float64]) -> tuple[list[NDArray[np.float64]], list[NDArray[np.float64]],
                                                        list[NDArray[np.float64]], NDArray[np.float64]]:
        """Each chain bone's rest frame and world rotation (3, 3) and head (3,), and the chain's end."""
        rest_frames: list[NDArray[np.float64]] = []
        world: list[NDArray[np.float64]] = []
        heads: list[NDArray[np.float64]] = []
        r_parent, head = self.base_rotation, self.base_head
        for k, b in enumerate(self.idx):
            if k > 0:
                head = heads[-1] + world[-1] @ self.rig.offset[b]
            rest_frames.append(r_parent @ self.rig.rest_matrix[b])
            world.append(rest_frames[-1] @ quat_to_matrix(rot[b]))
            heads.append(head)
            r_parent = world[-1]
        return rest_frames, world, heads, heads[-1] + world[-1] @ self.segments[-1]

    def turned(self, k: int, rot: NDArray[np.float64], frame: NDArray[np.float64],
               world_turn: NDArray[np.float64]) -> NDArray[np.float64]:
        """Bone k's pose rotation turned by the world rotation ``world_turn`` (3, 3), inside its limit."""
        local = frame.T @ world_turn @ frame
        return self.clamp(k, quat_normalize(quat_multiply(quat_from_matrix(local), rot[self.idx[k]])))

    def stretch(self, rot: NDArray[np.float64], target: NDArray[np.float64]) -> None:
        """Aim every segment at the target, root first: the straight chain where the limits allow it."""
        for k, b in enumerate(self.idx):
            frames, world, heads, _ = self.frames(rot)
            seg = world[k] @ self.segments[k]
            if np.linalg.norm(seg) > _EPS and np.linalg.norm(target - heads[k]) > _EPS:
                rot[b] = self.turned(k, rot, frames[k], quat_to_matrix(rotation_between(seg, target - heads[k])))

    def ccd_sweep(self, rot: NDArray[np.float64], target: NDArray[np.float64]) -> None:
        """One CCD sweep, end to root: each joint turns to aim the end at the target, within its limit."""
        frames, _, heads, end = self.frames(rot)
        for k in range(len(self.idx) - 1, -1, -1):
            b = self.idx[k]
            frame, h = frames[k], heads[k]
            u, v = end - h, target - h
            old = quat_to_matrix(rot[b])
            limit = self.limits[k]
            if isinstance(limit, HingeLimit):
                axis = frame @ limit.unit_axis
                u_p, v_p = u - (u @ axis) * axis, v - (v @ axis) * axis
                if np.linalg.norm(u_p) <= _EPS or np.linalg.norm(v_p) <= _EPS:
                    continue
                phi = math.degrees(math.atan2(float(axis @ np.cross(u_p, v_p)), float(u_p @ v_p)))
                angle = (limit.angle_deg(rot[b]) + phi + 180.0) % 360.0 - 180.0
                rot[b] = limit.clamp(axis_angle(limit.unit_axis, angle))
            else:
                if np.linalg.norm(u) <= _EPS or np.linalg.norm(v) <= _EPS:
                    continue
                rot[b] = self.turned(k, rot, frame, quat_to_matrix(rotation_between(u, v)))
            # the end turns with the joint; the joints before it in the chain have not moved yet
            end = h + frame @ quat_to_matrix(rot[b]) @ old.T @ frame.T @ (end - h)

    def lm_step(self, rot: NDArray[np.float64], target: NDArray[np.float64], damping: float) -> NDArray[np.float64]:
        """One damped least-squares (Levenberg–Marquardt) step on the joints' rotations, within the limits.

        Each joint moves by a small world rotation about its head, in the directions its limit leaves
        free: its hinge axis, or all three for a cone or a free joint. A joint at a bound of its limit that
        the step would push further out loses that direction (an active set), and the step is solved
        again, so that the other joints make up for it instead of pushing into the limit.
        """
        frames, world, heads, end = self.frames(rot)
        error = target - end
        bases: list[NDArray[np.float64]] = []
        for k, limit in enumerate(self.limits):
            bases.append((frames[k] @ limit.unit_axis)[:, None] if isinstance(limit, HingeLimit) else np.eye(3))
        bounds = [self._outward_normals(k, frames[k], rot[b]) for k, b in enumerate(self.idx)]
        for _ in range(2 * len(self.idx) + 1):
            jac = np.concatenate([np.cross(basis.T, end - heads[k]).T for k, basis in enumerate(bases)], axis=1)
            if jac.shape[1] == 0:
                return rot
            step = jac.T @ np.linalg.solve(jac @ jac.T + damping**2 * np.eye(3), error)
            omegas, at = [], 0
            for basis in bases:
                omegas.append(basis @ step[at:at + basis.shape[1]])
                at += basis.shape[1]
            pushed = [(k, n) for k in range(len(self.idx)) for n in bounds[k] if float(omegas[k] @ n) > 1e-15]
            if not pushed:
                break
            for k, n in pushed:
                reduced = bases[k] - np.outer(n, n @ bases[k])
                u, sv, _ = np.linalg.svd(reduced, full_matrices=False)
                bases[k] = u[:, sv > 1e-9]
                bounds[k] = [m for m in bounds[k] if m is not n]
        new = rot.copy()
        for k, b in enumerate(self.idx):
            angle = float(np.linalg.norm(omegas[k]))
            if angle > _EPS:
                turn = quat_to_matrix(axis_angle(omegas[k], math.degrees(angle)))
                new[b] = self.turned(k, rot, frames[k], turn)
        return new

    def _outward_normals(self, k: int, frame: NDArray[np.float64], q: NDArray[np.float64]) -> list[NDArray[np.float64]]:
        """The world rotation axes along which bone k, posed by q, would leave its limit: [] inside."""
        limit = self.limits[k]
        at_bound = 1e-7  # degrees
        if isinstance(limit, HingeLimit):
            angle = limit.angle_deg(q)
            axis = frame @ limit.unit_axis
            return ([axis] if angle >= limit.max_deg - at_bound else []) + \
                   ([-axis] if angle <= limit.min_deg + at_bound else [])
        if not isinstance(limit, ConeLimit):
            return []
        d = self.rig.direction[self.idx[k]]
        swing, twist = swing_twist(q, d)
        rest_dir = frame @ d
        now_dir = frame @ quat_to_matrix(swing) @ d
        out = []
        if math.degrees(float(quat_angle(swing))) >= limit.max_swing_deg - at_bound:
            # the swing angle grows along rest × now
            n, size = _unit(np.cross(rest_dir, now_dir))
            if size > _EPS:
                out.append(n)
        twist_deg = math.degrees(float(twist_angle(twist, d)))
        if twist_deg >= limit.max_twist_deg - at_bound:
            out.append(now_dir)
        if twist_deg <= limit.min_twist_deg + at_bound:
            out.append(-now_dir)
        return out


def solve_chain(skeleton: Skeleton | SkeletonRig, chain: Sequence[str], target_xyz: ArrayLike, rotations: ArrayLike | None = None,
                root_position: ArrayLike = (0.0, 0.0, 0.0), tolerance: float = 1e-4,
                max_iterations: int = 200, restarts: int = 8) -> IKResult:
    """IK with joint limits: the tail of the last bone of ``chain`` to ``target_xyz``.

    chain : bone ids from the chain's first bone to its end, each the parent of the next.
    rotations : (B, 4), the pose to start from (None: the rest pose). The chain's rotations are first
        brought inside their limits; bones outside the chain keep theirs.
    tolerance : distance (object units) at which the target counts as reached.
    restarts : how many more starting poses to try when the first run stops short of a target within
        the chain's length; they are drawn inside the limits by a generator with a fixed seed, so the
        result is the same on every run. The best run is returned.

    Cyclic coordinate descent finds the way (robust far from the solution, and it honours limits one
    joint at a time); damped least squares then finishes (CCD crawls in the last stretch, where the
    joints must move together). A target beyond the chain's reach starts from the chain stretched
    straight at it. A run stops when reached, when no step brings the end nearer (a target out of
    reach, or one the limits keep away), or after ``max_iterations`` iterations.
    """
    rig = rig_for(skeleton)
    idx = _check_chain(rig, chain)
    rot = _start(rig, rotations)
    target = np.asarray(target_xyz, dtype=np.float64)
    pose = pose_skeleton(rig, rot, root_position)
    first = idx[0]
    ch = _Chain(rig, idx, rig.limits, _parent_rotation(pose.rotations, rig, first),
                pose.heads[first])
    best = _run(ch, rot, target, tolerance, max_iterations)
    if best.reached or np.linalg.norm(target - ch.base_head) > ch.reach:
        return best
    rng = np.random.default_rng(_RESTART_SEED)
    for _ in range(restarts):
        start = rot.copy()
        start[idx] = quat_normalize(rng.normal(size=(len(idx), 4)))
        result = _run(ch, start, target, tolerance, max_iterations)
        if result.distance < best.distance:
            best = result
        if best.reached:
            break
    return best


def _run(ch: _Chain, start: NDArray[np.float64], target: NDArray[np.float64], tolerance: float,
         max_iterations: int) -> IKResult:
    """One solve from ``start``: CCD while it makes good progress, then damped least squares."""
    rot = start.copy()
    for k, b in enumerate(ch.idx):
        rot[b] = ch.clamp(k, rot[b])
    if np.linalg.norm(target - ch.base_head) > ch.reach:
        ch.stretch(rot, target)

    def distance_of(r: NDArray[np.float64]) -> float:
        return float(np.linalg.norm(target - ch.frames(r)[3]))

    distance = distance_of(rot)
    iterations = 0
    while distance > tolerance and iterations < min(max_iterations, _CCD_SWEEPS):
        iterations += 1
        trial = rot.copy()
        ch.ccd_sweep(trial, target)
        d = distance_of(trial)
        if d >= distance:
            break
        rot, improved, distance = trial, distance - d, d
        if improved < 0.05 * distance:
            break
    scale = max(ch.reach, _EPS)
    damping = 0.1 * scale
    while distance > tolerance and iterations < max_iterations and damping < 1e6 * scale:
        iterations += 1
        trial = ch.lm_step(rot, target, damping)
        d = distance_of(trial)
        if d < distance:
            rot, distance = trial, d
            damping = max(damping / 3.0, 1e-9 * scale)
        else:
            damping *= 4.0
    return IKResult(rot, distance <= tolerance, distance, ch.frames(rot)[3], iterations)


#: CCD sweeps before damped least squares takes over
_CCD_SWEEPS = 20
#: the seed of the restarts' starting poses: the same poses, so the same answer, on every run
_RESTART_SEED = 2001
