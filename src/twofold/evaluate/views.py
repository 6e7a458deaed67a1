"""View space: the rotation of a view, yaw wrapping, and the image rotation between pole views.

Object space: x right, y down, z toward the viewer of the front view. The view (yaw, pitch) sees R·p with
R = Rx(pitch)·Ry(yaw); the image is (x, y) of R·p (orthographic) and the depth is its z (larger is nearer).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

POLE_PITCH_DEG = 90.0
#: two views closer than this (degrees) in yaw and in pitch are the same view
VIEW_TOLERANCE_DEG = 1e-6


def wrap_yaw(yaw_deg: ArrayLike) -> NDArray[np.float64]:
    """Yaw in degrees wrapped to (−180, 180]."""
    y = np.asarray(yaw_deg, dtype=np.float64)
    w = np.mod(y + 180.0, 360.0) - 180.0
    return np.where(w <= -180.0 + 1e-12, 180.0, w)


def rotation(yaw_deg: ArrayLike, pitch_deg: ArrayLike) -> NDArray[np.float64]:
    """R = Rx(pitch)·Ry(yaw): (..., 3, 3) for yaw and pitch of any broadcastable shape."""
    a = np.radians(np.asarray(yaw_deg, dtype=np.float64))
    b = np.radians(np.asarray(pitch_deg, dtype=np.float64))
    a, b = np.broadcast_arrays(a, b)
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    zero = np.zeros_like(a)
    # Rx(b)·Ry(a) written out: rows of Ry are (ca, 0, sa), (0, 1, 0), (−sa, 0, ca)
    r = np.stack(
        [
            np.stack([ca, zero, sa], axis=-1),
            np.stack([sb * sa, cb, -sb * ca], axis=-1),
            np.stack([-cb * sa, sb, cb * ca], axis=-1),
        ],
        axis=-2,
    )
    return r


def rotation_of_view(yaw_deg: float, pitch_deg: float) -> NDArray[np.float64]:
    """`rotation` for one scalar view, without array overhead: (3, 3). The same matrix."""
    a, b = math.radians(yaw_deg), math.radians(pitch_deg)
    ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
    return np.array([[ca, 0.0, sa], [sb * sa, cb, -sb * ca], [-cb * sa, sb, cb * ca]])


def wrap_yaw_scalar(yaw_deg: float) -> float:
    """`wrap_yaw` for one float."""
    w = math.fmod(yaw_deg + 180.0, 360.0)
    if w < 0:
        w += 360.0
    w -= 180.0
    return 180.0 if w <= -180.0 + 1e-12 else w


def rot2(angle_rad: ArrayLike) -> NDArray[np.float64]:
    """2D rotation matrices [[c, −s], [s, c]]: (..., 2, 2). In y-down images this turns clockwise."""
    t = np.asarray(angle_rad, dtype=np.float64)
    c, s = np.cos(t), np.sin(t)
    return np.stack([np.stack([c, -s], axis=-1), np.stack([s, c], axis=-1)], axis=-2)


def is_pole(pitch_deg: float) -> bool:
    return abs(abs(float(pitch_deg)) - POLE_PITCH_DEG) <= VIEW_TOLERANCE_DEG


def pole_image_rotation_deg(pitch_deg: float, yaw_delta_deg: float) -> float:
    """The image rotation that turns the pole view at yaw y into the one at yaw y + delta.

    From the matrices: at pitch +90 the image of (x, z) is [[cos y, sin y], [sin y, −cos y]]·(x, z), and
    that matrix at y + d equals rot2(d) times the one at y; at pitch −90 it is [[cos y, sin y],
    [−sin y, cos y]]·(x, z), and the factor is rot2(−d).
    """
    return yaw_delta_deg if pitch_deg > 0 else -yaw_delta_deg


def view_key(yaw_deg: float, pitch_deg: float) -> tuple[float, float]:
    """A hashable, canonical form of a view: yaw wrapped to (−180, 180], both rounded to 1e-6 degree."""
    return (round(float(wrap_yaw(yaw_deg)), 6) + 0.0, round(float(pitch_deg), 6) + 0.0)
