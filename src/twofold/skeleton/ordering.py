"""Drawing order from the bones: each bone's depth for a camera, and the artist's explicit overrides.

Di Fiore et al. §3.2.4: at level 2 the sub-objects are drawn "in an order directly derived from the 3D
positional data of the bones"; where that order is wrong (bones that coincide or cross, "the right hand
moves behind the hip", or a dramatic effect) "some additional book-keeping ... is used to fall back to
the normal level 1 approach". Here:

- `bone_depths`: the depth of each bone's midpoint in the camera, twofold's depth (larger is nearer);
- `BoneOrderOverride`: "bone A in front of bone B" inside a region of camera views and a time range;
- `bone_paint_order`: the bones back to front, by depth with the active overrides imposed, through
  twofold's own overlap-constraint machinery (`twofold.evaluate.ordering.paint_order`): ties keep the
  skeleton's bone order, and where active overrides form a cycle the most recent one is dropped, with a
  warning naming it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.errors import ModelError
from twofold.evaluate.ordering import OrderRules, paint_order
from twofold.evaluate.regions import RegionSet
from twofold.model.core import Region
from twofold.skeleton.bones import Skeleton
from twofold.skeleton.kinematics import SkeletonRig, rig_for

#: a region covering every view: yaw −180..180 (the copies at ± 360 cover the seam), pitch −90..90
_ALL_VIEWS = np.array([[-180.0, -90.0], [180.0, -90.0], [180.0, 90.0], [-180.0, 90.0]])


def bone_depths(heads: ArrayLike, tails: ArrayLike, camera_rotation: ArrayLike) -> NDArray[np.float64]:
    """Each bone's depth in the camera: the z of camera·(head + tail)/2, larger is nearer. (B,)

    heads, tails : (B, 3) world positions (`SkeletonPose.heads`, `.tails`); camera_rotation : (3, 3).
    """
    mid = 0.5 * (np.asarray(heads, dtype=np.float64) + np.asarray(tails, dtype=np.float64))
    return mid @ np.asarray(camera_rotation, dtype=np.float64)[2]


@dataclass(frozen=True)
class BoneOrderOverride:
    """Bone ``front`` is drawn in front of bone ``behind`` in the camera views of ``region`` at times in
    ``time_range``.

    region : `twofold.model.core.Region` of camera views (yaw°, pitch°), None for every view.
    time_range : (start, end) inclusive, None for all time.
    Overrides are kept in the order they were added: in a cycle of active ones the latest is dropped.
    """

    front: str
    behind: str
    region: Region | None = None
    time_range: tuple[float, float] | None = None
    id: str | None = None

    @property
    def label(self) -> str:
        return self.id or f"\"{self.front}\" in front of \"{self.behind}\""

    def active(self, yaw_deg: float, pitch_deg: float, time: float, in_region: bool | None = None) -> bool:
        """Whether the override holds for the camera view (yaw°, pitch°) at ``time``.

        ``in_region``: whether the view is inside the region, when the caller has tested many at once.
        """
        if self.time_range is not None and not self.time_range[0] <= time <= self.time_range[1]:
            return False
        if self.region is None:
            return True
        if in_region is None:
            in_region = bool(RegionSet([self.region.points]).contains(yaw_deg, pitch_deg)[0])
        return in_region


def _override_problem(o: BoneOrderOverride, rig: SkeletonRig) -> str | None:
    for role, b in (("front", o.front), ("behind", o.behind)):
        if b not in rig.index:
            return f"override {o.label}: {role} bone \"{b}\" is not a bone of the skeleton"
    if o.front == o.behind:
        return f"override {o.label}: a bone cannot be in front of itself"
    if o.region is not None and len(o.region.points) < 3:
        return f"override {o.label}: a region needs at least 3 vertices, got {len(o.region.points)}"
    if o.time_range is not None:
        t0, t1 = o.time_range
        if not (math.isfinite(t0) and math.isfinite(t1) and t0 <= t1):
            return f"override {o.label}: time range must be finite with start ≤ end, got {o.time_range}"
    return None


@dataclass(frozen=True, eq=False)
class BoneOrderRules:
    """Overrides compiled against a skeleton: bone indices, regions, time ranges."""

    n_bones: int
    front: NDArray[np.intp]
    behind: NDArray[np.intp]
    labels: tuple[str, ...]
    regions: RegionSet
    #: (O, 2) start and end of each override's time range (±inf for all time)
    times: NDArray[np.float64]


def bone_order_rules(skeleton: Skeleton | SkeletonRig, overrides: Sequence[BoneOrderOverride],
                     where: str = "/bone_order") -> BoneOrderRules:
    """Check ``overrides`` against ``skeleton`` and compile them; `ModelError` naming each bad one."""
    rig = rig_for(skeleton)
    problems = [(f"{where}/{k}", p) for k, o in enumerate(overrides) if (p := _override_problem(o, rig)) is not None]
    if problems:
        raise ModelError(problems)
    times = np.array([o.time_range if o.time_range is not None else (-np.inf, np.inf) for o in overrides],
                     dtype=np.float64).reshape(-1, 2)
    return BoneOrderRules(
        n_bones=rig.n_bones,
        front=np.array([rig.index[o.front] for o in overrides], dtype=np.intp),
        behind=np.array([rig.index[o.behind] for o in overrides], dtype=np.intp),
        labels=tuple(o.label for o in overrides),
        regions=RegionSet([o.region.points if o.region is not None else _ALL_VIEWS for o in overrides]),
        times=times,
    )


def active_overrides(rules: BoneOrderRules, yaw_deg: float, pitch_deg: float, time: float) -> NDArray[np.intp]:
    """The indices of the overrides that hold in the camera view (yaw°, pitch°) at ``time``."""
    if len(rules.front) == 0:
        return np.zeros(0, dtype=np.intp)
    inside = rules.regions.contains(yaw_deg, pitch_deg)
    now = (rules.times[:, 0] <= time) & (time <= rules.times[:, 1])
    return np.flatnonzero(inside & now).astype(np.intp)


def bone_paint_order(depths: ArrayLike, rules: BoneOrderRules, yaw_deg: float, pitch_deg: float,
                     time: float = 0.0) -> tuple[list[int], list[str]]:
    """The bones back to front, and the warnings: by depth, with the active overrides imposed.

    depths : (B,) from `bone_depths`; the view (yaw°, pitch°) and time decide which overrides hold.
    """
    d = np.asarray(depths, dtype=np.float64)
    active = active_overrides(rules, yaw_deg, pitch_deg, time)
    n = rules.n_bones
    # the active overrides as overlap constraints that hold in every view: paint_order imposes them
    order_rules = OrderRules(
        n_strokes=n,
        above=rules.front[active],
        below=rules.behind[active],
        constraint_names=tuple(rules.labels[k] for k in active),
        glued_to=(-1,) * n,
        default_visible=np.ones(n, dtype=bool),
        regions=RegionSet([_ALL_VIEWS] * len(active)),
    )
    return paint_order(d, yaw_deg, pitch_deg, order_rules)
