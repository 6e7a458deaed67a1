"""The geometry of a scene: orientations, the camera's rotation, projection, and an object's view angles.

World space has the axes of object space: x right, **y down**, z toward the viewer of the front view.
An object with no rotation shows its front to a camera on the +z side looking toward −z.

- An **object's orientation** (yaw, pitch, roll), degrees, turns it by O = Ry(yaw)·Rx(pitch)·Rz(roll)
  (object to world): roll about its own front axis, then pitch about its own x axis, then yaw about the
  world vertical. Ry and Rx are the matrices of `twofold.evaluate.views`; Rz(a) = [[cos a, −sin a, 0],
  [sin a, cos a, 0], [0, 0, 1]] turns +x toward +y, clockwise on a y-down screen. So a front camera sees
  an object of yaw 30 at view yaw 30, of pitch 30 (its front tilted up) at pitch 30 (from below), and of
  roll 30 turned 30° clockwise.
- A **camera** has a world-to-camera rotation Q; it looks along its −z axis, its image x is its x axis
  and its image y (down) its y axis. With an ``orientation`` (yaw, pitch, roll), Q = Rz(roll)·Rx(pitch)·
  Ry(yaw): it sees an object with no rotation at exactly that view, so pitch −30 looks down from 30°
  above. With ``look_at``, Q turns the camera toward the target keeping the world's up (−y) up on screen
  (looking straight up or down, world x is image right), then ``roll`` turns the image.
- **View angles.** An object is seen through M = A·Q·O, where A (perspective only) is the smallest
  rotation that turns the line from the camera to the object onto the camera's axis: an object off to
  one side is seen along its line of sight, so turning the camera in place moves objects on screen but
  never turns them. M is split as twofold's view with image roll: M = Rz(roll)·Rx(pitch)·Ry(yaw).
- **Projection.** Perspective: a point at camera coordinates q is drawn at the canvas centre plus
  f·(q_x, q_y)/d, where d = −q_z is its depth along the camera's axis and f = (canvas height / 2) /
  tan(fov / 2); near it, the world is scaled by f/d pixels per unit. Orthographic: the centre plus
  s·(q_x, q_y), s = canvas height / ``ortho_height``, the same at every depth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.evaluate.views import rotation_of_view

Projection = Literal["perspective", "orthographic"]
PROJECTIONS: tuple[str, ...] = ("perspective", "orthographic")

#: image down in world space: the world's up is −y
WORLD_DOWN = np.array([0.0, 1.0, 0.0])
#: below this length the camera's forward is taken as vertical (look-at) or an object as on the axis
_TINY = 1e-12


def rz(roll_deg: float) -> NDArray[np.float64]:
    """The image roll Rz: (3, 3); positive turns clockwise on a y-down screen."""
    c, s = math.cos(math.radians(roll_deg)), math.sin(math.radians(roll_deg))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def view_matrix(yaw_deg: float, pitch_deg: float, roll_deg: float = 0.0) -> NDArray[np.float64]:
    """Rz(roll)·Rx(pitch)·Ry(yaw): twofold's view (yaw, pitch) with the image rolled by ``roll``. (3, 3)."""
    return rz(roll_deg) @ rotation_of_view(yaw_deg, pitch_deg)


def orientation_matrix(yaw_deg: float, pitch_deg: float, roll_deg: float = 0.0) -> NDArray[np.float64]:
    """An object's turn O = Ry(yaw)·Rx(pitch)·Rz(roll), object to world: (3, 3)."""
    ry = rotation_of_view(yaw_deg, 0.0)
    rx = rotation_of_view(0.0, pitch_deg)
    return ry @ rx @ rz(roll_deg)


def view_angles(m: ArrayLike) -> tuple[float, float, float]:
    """(yaw, pitch, roll) in degrees with ``m`` = Rz(roll)·Rx(pitch)·Ry(yaw).

    Yaw and roll are in (−180, 180], pitch in [−90, 90]. At a pole (pitch ±90) only yaw − roll (pitch −90)
    or yaw + roll (pitch +90) is defined, and all of it is given to yaw: twofold's pole views are one view
    turned in the image, so the picture is the same.
    """
    m = np.asarray(m, dtype=np.float64)
    pitch = math.asin(max(-1.0, min(1.0, float(m[2, 1]))))
    if math.cos(pitch) > 1e-9:
        yaw = math.atan2(-float(m[2, 0]), float(m[2, 2]))
        roll = math.atan2(-float(m[0, 1]), float(m[1, 1]))
    else:
        yaw, roll = math.atan2(float(m[0, 2]), float(m[0, 0])), 0.0
    return _deg(yaw), math.degrees(pitch), _deg(roll)


def _deg(rad: float) -> float:
    d = math.degrees(rad) + 0.0
    return 180.0 if d <= -180.0 + 1e-12 else d


def look_at_rotation(position: ArrayLike, target: ArrayLike, roll_deg: float = 0.0) -> NDArray[np.float64]:
    """World-to-camera rotation Q of a camera at ``position`` looking at ``target``: (3, 3).

    The world's up stays up on screen; looking straight up or down, world x is image right (so from
    above, the front of the world is at the bottom of the image, as in twofold's view from above).
    ``roll`` then turns the image clockwise. The caller makes sure the two points differ.
    """
    forward = np.asarray(target, dtype=np.float64) - np.asarray(position, dtype=np.float64)
    z = -forward / np.linalg.norm(forward)
    x = np.cross(WORLD_DOWN, z)
    n = float(np.linalg.norm(x))
    if n < 1e-9:
        x = np.array([1.0, 0.0, 0.0]) - z * z[0]
        n = float(np.linalg.norm(x))
    x = x / n
    y = np.cross(z, x)
    q = np.stack([x, y, z])
    return rz(roll_deg) @ q if roll_deg else q


def line_of_sight(q: ArrayLike) -> NDArray[np.float64]:
    """The smallest rotation A (3, 3) that turns the direction of camera-space point ``q`` onto the camera's
    axis (0, 0, −1). The point must be in front of the camera (q_z < 0)."""
    q = np.asarray(q, dtype=np.float64)
    a = q / np.linalg.norm(q)
    b = np.array([0.0, 0.0, -1.0])
    v = np.cross(a, b)
    c = float(a @ b)
    if float(v @ v) < _TINY:
        return np.eye(3)
    vx = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    return np.eye(3) + vx + vx @ vx / (1.0 + c)


@dataclass(frozen=True, eq=False)
class CameraPose:
    """The camera at one time, for one canvas: what projecting needs.

    position : (3,) float
        World position.
    rotation : (3, 3) float
        World to camera; the camera looks along its −z.
    focal_px : float
        Perspective: pixels per unit of (lateral offset / depth). Orthographic: pixels per world unit.
    """

    position: NDArray[np.float64]
    rotation: NDArray[np.float64]
    projection: Projection
    focal_px: float
    width: float
    height: float

    def to_camera(self, points_xyz: ArrayLike) -> NDArray[np.float64]:
        """Camera coordinates (N, 3) of world points (N, 3)."""
        return (np.asarray(points_xyz, dtype=np.float64).reshape(-1, 3) - self.position) @ self.rotation.T

    def project(self, points_xyz: ArrayLike) -> Projected:
        """Where world points (N, 3) are drawn, how much the world is scaled there, their depth and distance."""
        q = self.to_camera(points_xyz)
        depth = -q[:, 2]
        centre = np.array([self.width / 2.0, self.height / 2.0])
        if self.projection == "perspective":
            with np.errstate(divide="ignore", invalid="ignore"):
                scale = np.where(depth > 0, self.focal_px / depth, np.nan)
            distance = np.linalg.norm(q, axis=1)
        else:
            scale = np.full(len(q), self.focal_px)
            distance = depth
        return Projected(centre + q[:, :2] * scale[:, None], scale, depth, distance, q)


@dataclass(frozen=True, eq=False)
class Projected:
    """World points seen by a camera.

    xy : (N, 2) float
        Canvas pixels (NaN for points at or behind a perspective camera).
    scale : (N,) float
        Canvas pixels per world unit at each point.
    depth : (N,) float
        Along the camera's axis; positive in front of it.
    distance : (N,) float
        What orders objects, far first: the distance from the camera (perspective) or the depth
        (orthographic, where the camera's position along its axis is arbitrary).
    camera_xyz : (N, 3) float
        Camera coordinates.
    """

    xy: NDArray[np.float64]
    scale: NDArray[np.float64]
    depth: NDArray[np.float64]
    distance: NDArray[np.float64]
    camera_xyz: NDArray[np.float64]


def focal_length_px(fov_deg: float, height: float) -> float:
    """Pixels of a perspective camera's focal length for a vertical field of view over ``height``."""
    return (height / 2.0) / math.tan(math.radians(fov_deg) / 2.0)


def view_of(camera: CameraPose, orientation: NDArray[np.float64],
            camera_xyz: NDArray[np.float64]) -> tuple[float, float, float]:
    """The view (yaw, pitch, roll) in which ``camera`` sees an object turned by ``orientation`` (O, 3 × 3)
    at camera coordinates ``camera_xyz`` (3,)."""
    m = camera.rotation @ orientation
    if camera.projection == "perspective":
        m = line_of_sight(camera_xyz) @ m
    return view_angles(m)


__all__ = ["CameraPose", "PROJECTIONS", "Projected", "Projection", "focal_length_px", "line_of_sight",
           "look_at_rotation", "orientation_matrix", "rz", "view_angles", "view_matrix", "view_of"]
