"""Joint limits: which pose rotations a bone may take, and the nearest allowed one to any rotation.

A limit constrains a bone's pose rotation P, the rotation of the bone relative to its rest frame (its
parent's frame turned by the bone's rest orientation); see `twofold.skeleton.bones`. Two kinds:

- `HingeLimit`: P turns about one axis of the rest frame only (an elbow, a knee), by an angle in
  ``[min_deg, max_deg]``.
- `ConeLimit`: the bone's direction may leave its rest direction by at most ``max_swing_deg`` (a
  shoulder, a hip, a neck), and the twist about the bone's own direction stays in
  ``[min_twist_deg, max_twist_deg]``. This is P split as swing·twist about the bone direction.

`clamp` projects a rotation onto the limit; `violation_deg` measures how far outside it is, 0 inside.
The IK solvers call `clamp` after every step, so what they return is always inside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.skeleton.quaternions import axis_angle, quat_angle, quat_multiply, swing_twist, twist_angle


def _clamp_angle_deg(angle_deg: float, lo: float, hi: float) -> float:
    """``angle_deg`` in [lo, hi], or the bound nearer to it around the circle."""
    if lo <= angle_deg <= hi:
        return angle_deg
    # distances around the circle, so that −170° with a range [0, 150] goes to 150, not to 0
    to_lo = (lo - angle_deg) % 360.0
    to_hi = (angle_deg - hi) % 360.0
    return lo if to_lo <= to_hi else hi


def _outside_deg(angle_deg: float, lo: float, hi: float) -> float:
    if lo <= angle_deg <= hi:
        return 0.0
    return min((lo - angle_deg) % 360.0, (angle_deg - hi) % 360.0)


@dataclass(frozen=True)
class HingeLimit:
    """A hinge: the pose rotation turns about ``axis`` (in the bone's rest frame) by ``min_deg..max_deg``.

    The angle is right-handed about the axis, in (−180, 180]; −180 ≤ min_deg ≤ max_deg ≤ 180.
    """

    axis: tuple[float, float, float]
    min_deg: float = -180.0
    max_deg: float = 180.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "axis", tuple(float(c) for c in self.axis))

    def problem(self) -> str | None:
        """What is wrong with this limit, or None."""
        if len(self.axis) != 3 or not all(math.isfinite(c) for c in self.axis):
            return f"hinge axis must be 3 finite numbers, got {self.axis}"
        if math.hypot(*self.axis) < 1e-12:
            return "hinge axis is the zero vector"
        if not (math.isfinite(self.min_deg) and math.isfinite(self.max_deg)):
            return f"hinge range must be finite, got {self.min_deg}..{self.max_deg}"
        if not -180.0 <= self.min_deg <= self.max_deg <= 180.0:
            return f"hinge range must satisfy −180 ≤ min ≤ max ≤ 180, got {self.min_deg}..{self.max_deg}"
        return None

    @property
    def unit_axis(self) -> NDArray[np.float64]:
        a = np.asarray(self.axis, dtype=np.float64)
        return a / np.linalg.norm(a)

    def angle_deg(self, rotation: ArrayLike) -> float:
        """The hinge angle of ``rotation``: its twist about the axis, degrees in (−180, 180]."""
        return math.degrees(float(twist_angle(rotation, self.unit_axis)))

    def clamp(self, rotation: ArrayLike, direction: ArrayLike | None = None) -> NDArray[np.float64]:
        """The allowed rotation nearest ``rotation``: its twist about the axis, angle clamped: (4,)."""
        angle = _clamp_angle_deg(self.angle_deg(rotation), self.min_deg, self.max_deg)
        return axis_angle(self.unit_axis, angle)

    def violation_deg(self, rotation: ArrayLike, direction: ArrayLike | None = None) -> float:
        """How far (degrees) ``rotation`` is outside the limit: its swing off the axis plus its angle out of range."""
        swing, twist = swing_twist(rotation, self.unit_axis)
        off_axis = math.degrees(float(quat_angle(swing)))
        angle = math.degrees(float(twist_angle(twist, self.unit_axis)))
        return off_axis + _outside_deg(angle, self.min_deg, self.max_deg)


@dataclass(frozen=True)
class ConeLimit:
    """A cone: the bone direction stays within ``max_swing_deg`` of its rest direction, twist in a range.

    The twist is the pose rotation's turn about the bone's own direction (right-handed, degrees in
    (−180, 180]); the default range leaves it free.
    """

    max_swing_deg: float
    min_twist_deg: float = -180.0
    max_twist_deg: float = 180.0

    def problem(self) -> str | None:
        """What is wrong with this limit, or None."""
        values = (self.max_swing_deg, self.min_twist_deg, self.max_twist_deg)
        if not all(math.isfinite(v) for v in values):
            return f"cone limit must be finite numbers, got {values}"
        if not 0.0 <= self.max_swing_deg <= 180.0:
            return f"cone swing must be within 0..180°, got {self.max_swing_deg}"
        if not -180.0 <= self.min_twist_deg <= self.max_twist_deg <= 180.0:
            return (f"cone twist range must satisfy −180 ≤ min ≤ max ≤ 180, "
                    f"got {self.min_twist_deg}..{self.max_twist_deg}")
        return None

    def clamp(self, rotation: ArrayLike, direction: ArrayLike | None = None) -> NDArray[np.float64]:
        """The allowed rotation nearest ``rotation``: swing shortened to the cone, twist clamped: (4,).

        ``direction`` is the bone's direction in its own frame (unit, (3,)): the twist axis.
        """
        d = _direction(direction)
        swing, twist = swing_twist(rotation, d)
        swing_deg = math.degrees(float(quat_angle(swing)))
        if swing_deg > self.max_swing_deg:
            axis = swing[1:] * np.sign(swing[0] if swing[0] != 0 else 1.0)
            swing = axis_angle(axis, self.max_swing_deg)
        twist_deg = _clamp_angle_deg(math.degrees(float(twist_angle(twist, d))), self.min_twist_deg,
                                     self.max_twist_deg)
        return quat_multiply(swing, axis_angle(d, twist_deg))

    def violation_deg(self, rotation: ArrayLike, direction: ArrayLike | None = None) -> float:
        """How far (degrees) ``rotation`` is outside the limit: swing past the cone plus twist out of range."""
        d = _direction(direction)
        swing, twist = swing_twist(rotation, d)
        over = max(0.0, math.degrees(float(quat_angle(swing))) - self.max_swing_deg)
        twist_deg = math.degrees(float(twist_angle(twist, d)))
        return over + _outside_deg(twist_deg, self.min_twist_deg, self.max_twist_deg)


def _direction(direction: ArrayLike | None) -> NDArray[np.float64]:
    if direction is None:
        # a bone's default direction (twofold.skeleton.bones.DEFAULT_DIRECTION)
        return np.array([0.0, 1.0, 0.0])
    d = np.asarray(direction, dtype=np.float64)
    return d / np.linalg.norm(d)


JointLimit = HingeLimit | ConeLimit
