"""Keyframed bone rotations: per bone, keys (time, rotation) interpolated by slerp or squad.

The animator orients bones in time (Di Fiore et al. §3.2.4: "specification of key frames by the
animator, now by orienting skeleton bones in time"). A `BoneTrack` holds one bone's keys, strictly
increasing in time; before the first key and after the last the rotation holds still. Between keys:

- ``"slerp"``: constant angular speed along the shorter arc between neighbouring keys;
- ``"squad"``: Shoemake's spherical quadrangle through the same keys, with a continuous tangent across
  evenly spaced keys (smooth), see `twofold.skeleton.quaternions.squad`.

Neighbouring keys are taken on one hemisphere (q and −q are one rotation), so the interpolation always
turns the shorter way; a turn of more than 180° between two keys needs a key in between.

`AnimationSampler` compiles an animation against a skeleton into padded arrays once; its `rotations`
samples every bone at a time in a handful of vectorised operations, giving the (B, 4) array that
`twofold.skeleton.kinematics.pose_skeleton` takes.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.errors import ModelError, ViewError
from twofold.skeleton.bones import Skeleton
from twofold.skeleton.goals import GoalReport, GoalSolverSet, IKGoal, goal_problems
from twofold.skeleton.kinematics import SkeletonRig, rig_for
from twofold.skeleton.quaternions import align_signs, quat_normalize, slerp, squad, squad_controls

RotationInterpolation = Literal["slerp", "squad"]
ROTATION_INTERPOLATIONS: tuple[str, ...] = ("slerp", "squad")


@dataclass(frozen=True, eq=False)
class RotationKey:
    """A bone's pose rotation at one time. rotation : (4,) float, a quaternion (w, x, y, z)."""

    time: float
    rotation: NDArray[np.float64]

    def __post_init__(self) -> None:
        arr = np.array(self.rotation, dtype=np.float64).reshape(-1)
        arr.setflags(write=False)
        object.__setattr__(self, "rotation", arr)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, RotationKey):
            return NotImplemented
        return self.time == other.time and bool(np.array_equal(self.rotation, other.rotation))

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True)
class BoneTrack:
    """The keys of one bone's pose rotation, in increasing time."""

    bone: str
    keys: tuple[RotationKey, ...]
    interpolation: RotationInterpolation = "slerp"

    def __post_init__(self) -> None:
        object.__setattr__(self, "keys", tuple(self.keys))


@dataclass(frozen=True)
class SkeletonAnimation:
    """Keyframed pose rotations of some bones of a skeleton; bones without a track stay at rest.

    ``goals`` are IK goals (`twofold.skeleton.goals.IKGoal`) solved after the tracks, in order.
    """

    tracks: tuple[BoneTrack, ...] = field(default_factory=tuple)
    goals: tuple[IKGoal, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        object.__setattr__(self, "tracks", tuple(self.tracks))
        object.__setattr__(self, "goals", tuple(self.goals))


def _track_problems(k: int, track: BoneTrack, rig: SkeletonRig, seen: dict[str, int]) -> list[tuple[str, str]]:
    place = f"/tracks/{k}"
    problems = []
    if track.bone not in rig.index:
        problems.append((f"{place}/bone", f"track of bone \"{track.bone}\": no such bone in the skeleton"))
    elif track.bone in seen:
        problems.append((f"{place}/bone", f"track of bone \"{track.bone}\": track {seen[track.bone]} animates it too"))
    else:
        seen[track.bone] = k
    if track.interpolation not in ROTATION_INTERPOLATIONS:
        problems.append((f"{place}/interpolation", f"track of bone \"{track.bone}\": interpolation must be one of "
                                                   f"{', '.join(ROTATION_INTERPOLATIONS)}, got {track.interpolation!r}"))
    if not track.keys:
        problems.append((f"{place}/keys", f"track of bone \"{track.bone}\": needs at least one key"))
    previous = -math.inf
    for j, key in enumerate(track.keys):
        where = f"{place}/keys/{j}"
        if not (isinstance(key.time, numbers.Real) and math.isfinite(key.time)):
            problems.append((f"{where}/time", f"track of bone \"{track.bone}\", key {j}: time must be finite, got {key.time!r}"))
            continue
        q = key.rotation
        if q.shape != (4,) or not np.all(np.isfinite(q)) or float(np.linalg.norm(q)) < 1e-12:
            problems.append((f"{where}/rotation", f"track of bone \"{track.bone}\", key {j}: rotation must be a "
                                                  f"non-zero finite quaternion (w, x, y, z), got {q.tolist()}"))
        if key.time <= previous:
            problems.append((f"{where}/time", f"track of bone \"{track.bone}\", key {j}: time {key.time} is not after "
                                              f"the previous key's {previous}"))
        previous = float(key.time)
    return problems


class AnimationSampler:
    """An animation compiled against a skeleton: samples all bones' pose rotations at a time.

    Raises `ModelError` for a track of an unknown bone, two tracks of one bone, an empty track, keys out
    of time order or a bad quaternion, each naming the bone and key.
    """

    def __init__(self, skeleton: Skeleton | SkeletonRig, animation: SkeletonAnimation) -> None:
        rig = rig_for(skeleton)
        problems: list[tuple[str, str]] = []
        seen: dict[str, int] = {}
        for k, track in enumerate(animation.tracks):
            problems += _track_problems(k, track, rig, seen)
        parents = {b: (rig.bone_ids[p] if p >= 0 else None) for b, p in zip(rig.bone_ids, rig.parent, strict=True)}
        problems += goal_problems(animation.goals, set(rig.bone_ids), parents, place="/ik")
        if problems:
            raise ModelError(problems)
        self.rig = rig
        self._goals = GoalSolverSet(animation.goals) if animation.goals else None
        # the last time solved: a turntable poses many views at one time, and IK is the costly part
        self._solved: tuple[float, NDArray[np.float64], list[GoalReport]] | None = None
        self.n_bones = rig.n_bones
        tracks = animation.tracks
        n_keys = max((len(t.keys) for t in tracks), default=1)
        m = len(tracks)
        #: (T,) the bone index of each track
        self.bones = np.array([rig.index[t.bone] for t in tracks], dtype=np.intp)
        #: (T, K) key times, padded with +inf so that counting keys at or before a time finds the segment
        self.times = np.full((m, n_keys), np.inf)
        self.count = np.array([len(t.keys) for t in tracks], dtype=np.intp)
        # per segment k (keys k and k + 1; past the last key, the last key held): its two ends and the
        # angle between them, for the keys and for squad's control points, so sampling needs no arccos
        self._keys = _Segments(m, n_keys)
        self._controls = _Segments(m, n_keys)
        for k, t in enumerate(tracks):
            q = align_signs(quat_normalize(np.stack([key.rotation for key in t.keys])))
            self.times[k, :len(q)] = [key.time for key in t.keys]
            self._keys.fill(k, q)
            if t.interpolation == "squad":
                self._controls.fill(k, squad_controls(q))
        self.squad = np.flatnonzero([t.interpolation == "squad" for t in tracks]).astype(np.intp)
        self._rows = np.arange(m)
        self._rest = np.tile([1.0, 0.0, 0.0, 0.0], (self.n_bones, 1))

    def rotations(self, time: float) -> NDArray[np.float64]:
        """Every bone's pose rotation at ``time``: (B, 4) unit quaternions in skeleton order.

        The keyed rotations, then each IK goal's chain moved to its target (see `solve`).
        """
        return self.solve(time)[0]

    def solve(self, time: float) -> tuple[NDArray[np.float64], list[GoalReport]]:
        """The rotations at ``time`` (as `rotations`) and how each IK goal did there."""
        if self._goals is None:
            return self.keyed_rotations(time), []
        if self._solved is not None and self._solved[0] == time:
            return self._solved[1].copy(), self._solved[2]
        rotations, reports = self._goals.apply(self.rig, self.keyed_rotations(time), float(time))
        self._solved = (float(time), rotations, reports)
        return rotations.copy(), reports

    def keyed_rotations(self, time: float) -> NDArray[np.float64]:
        """Every bone's pose rotation at ``time`` from the tracks alone, before IK goals."""
        if not math.isfinite(time):
            raise ViewError(f"animation time must be a finite number, got {time!r}")
        out = self._rest.copy()
        if len(self.bones) == 0:
            return out
        after = np.count_nonzero(self.times <= time, axis=1)
        i0 = np.clip(after - 1, 0, self.count - 1)
        last = i0 >= self.count - 1
        t0 = self.times[self._rows, i0]
        t1 = self.times[self._rows, np.minimum(i0 + 1, self.count - 1)]
        u = np.where(last, 0.0, np.clip((time - t0) / np.where(last, 1.0, t1 - t0), 0.0, 1.0))
        q = self._keys.at(self._rows, i0, u)
        s = self.squad
        if len(s):
            inner = self._controls.at(s, i0[s], u[s])
            q[s] = slerp(q[s], inner, 2.0 * u[s] * (1.0 - u[s]))
        out[self.bones] = q
        return out


class _Segments:
    """Slerp segments with their angles precomputed: ends (T, K, 4), angle (T, K), 1/sin(angle) (T, K)."""

    def __init__(self, tracks: int, keys: int) -> None:
        self.start = np.zeros((tracks, keys, 4))
        self.start[..., 0] = 1.0
        self.end = self.start.copy()
        self.angle = np.zeros((tracks, keys))
        self.inv_sin = np.zeros((tracks, keys))

    def fill(self, track: int, q: NDArray[np.float64]) -> None:
        """Segments of track ``track`` from its sequence q (K, 4); past the last key, the last key held."""
        n = len(q)
        self.start[track, :n] = q
        self.start[track, n:] = q[-1]
        end = np.concatenate([q[1:], np.repeat(q[-1:], len(self.end[track]) - n + 1, axis=0)])
        # slerp goes the short way: the end on the start's hemisphere
        dot = np.einsum("ij,ij->i", self.start[track], end)
        end = np.where(dot[:, None] < 0.0, -end, end)
        self.end[track] = end
        angle = np.arccos(np.clip(np.abs(dot), 0.0, 1.0))
        self.angle[track] = angle
        self.inv_sin[track] = np.where(angle > _SMALL_ANGLE, 1.0 / np.where(angle > _SMALL_ANGLE, np.sin(angle), 1.0), 0.0)

    def at(self, rows: NDArray[np.intp], segment: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        """slerp along segment ``segment[i]`` of track ``rows[i]`` at ``u[i]``: (n, 4)."""
        a, b = self.start[rows, segment], self.end[rows, segment]
        angle, inv = self.angle[rows, segment], self.inv_sin[rows, segment]
        small = angle <= _SMALL_ANGLE
        w0 = np.where(small, 1.0 - u, np.sin((1.0 - u) * angle) * inv)
        w1 = np.where(small, u, np.sin(u * angle) * inv)
        q = w0[:, None] * a + w1[:, None] * b
        return q / np.sqrt(np.einsum("ij,ij->i", q, q))[:, None]


#: below this angle (radians) a slerp segment is a normalised linear blend: the same to round-off
_SMALL_ANGLE = 1e-6


def interpolate_keys(times: ArrayLike, rotations: ArrayLike, time: float,
                     interpolation: RotationInterpolation = "slerp") -> NDArray[np.float64]:
    """One track's rotation at ``time``: times (K,) increasing, rotations (K, 4) -> (4,).

    The same rule as `AnimationSampler`, for one track without a skeleton.
    """
    t = np.asarray(times, dtype=np.float64)
    q = align_signs(quat_normalize(rotations))
    k = int(np.searchsorted(t, time, side="right")) - 1
    if k < 0:
        return q[0]
    if k >= len(t) - 1:
        return q[-1]
    u = (time - t[k]) / (t[k + 1] - t[k])
    if interpolation == "squad":
        c = squad_controls(q)
        return squad(q[k], q[k + 1], c[k], c[k + 1], u)
    return slerp(q[k], q[k + 1], u)
