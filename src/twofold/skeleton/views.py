"""The camera seen from a bone: the view (yaw, pitch, roll) under which a bone's strokes are drawn.

Di Fiore et al. §3.2.4: rendering "calculates relative rotational angles with respect to the virtual
camera in order to find the appropriate extreme frames". A camera with rotation C sees a world point x
as C·x (twofold's convention: image = (x, y) of C·x, depth = its z, larger nearer). A stroke point p in
a bone frame with rotation R is at R·p + origin in the world, so the camera sees the stroke as the view
C·R of the stroke's own model. `view_of_bone` writes that matrix as twofold's view with a roll:

    C·R = Rz(roll)·Rx(pitch)·Ry(yaw)

with Rx, Ry as in `twofold.evaluate.views.rotation` and Rz(r) = [[cos r, −sin r, 0], [sin r, cos r, 0],
[0, 0, 1]], the image turned clockwise on screen (y down) for r > 0, as twofold's roll. Yaw and pitch
choose the key views to blend (category II, out of the drawing plane); roll is an image rotation
(category I, in the plane). Yaw and roll are in (−180, 180], pitch in [−90, 90]. At pitch ±90 yaw and
roll turn the image alike; there all of it is given to yaw and roll is 0.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.evaluate.views import rotation

#: |sin pitch| above this is a pole: yaw and roll are one freedom there
_POLE = 1.0 - 1e-12


def roll_matrix(roll_deg: ArrayLike) -> NDArray[np.float64]:
    """Rz(roll): (..., 3, 3). Turns the image clockwise on screen (y down) for positive roll."""
    r = np.radians(np.asarray(roll_deg, dtype=np.float64))
    c, s = np.cos(r), np.sin(r)
    zero, one = np.zeros_like(r), np.ones_like(r)
    return np.stack([np.stack([c, -s, zero], -1), np.stack([s, c, zero], -1), np.stack([zero, zero, one], -1)], -2)


def camera_rotation(yaw_deg: ArrayLike, pitch_deg: ArrayLike, roll_deg: ArrayLike = 0.0) -> NDArray[np.float64]:
    """The rotation Rz(roll)·Rx(pitch)·Ry(yaw) of a camera: (..., 3, 3). The inverse of `view_of_bone`."""
    return np.matmul(roll_matrix(roll_deg), rotation(yaw_deg, pitch_deg))


def view_of_bone(bone_world_rotation: ArrayLike, camera_rotation: ArrayLike
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The view of a bone's strokes from a camera: ``(yaw_deg, pitch_deg, roll_deg)``, each (...).

    bone_world_rotation : (..., 3, 3) the bone frame's (or stroke frame's) rotation in the world
    camera_rotation : (3, 3) or (..., 3, 3) the camera's: it sees a world point x as camera·x
    """
    m = np.matmul(np.asarray(camera_rotation, dtype=np.float64), np.asarray(bone_world_rotation, dtype=np.float64))
    # the z row is untouched by the roll: (−cos p·sin y, sin p, cos p·cos y)
    sin_p = np.clip(m[..., 2, 1], -1.0, 1.0)
    pitch = np.degrees(np.arcsin(sin_p))
    yaw = np.degrees(np.arctan2(-m[..., 2, 0], m[..., 2, 2]))
    # the y column is Rz(roll)·(0, cos p, sin p)
    roll = np.degrees(np.arctan2(-m[..., 0, 1], m[..., 1, 1]))
    pole = np.abs(sin_p) > _POLE
    if np.any(pole):
        # Rx(±90)·Ry(yaw) has the first row (cos y, 0, sin y): all the turn is read as yaw
        yaw = np.where(pole, np.degrees(np.arctan2(m[..., 0, 2], m[..., 0, 0])), yaw)
        roll = np.where(pole, 0.0, roll)
        pitch = np.where(pole, np.sign(sin_p) * 90.0, pitch)
    return _wrap(yaw), np.asarray(pitch, dtype=np.float64), _wrap(roll)


def _wrap(angle_deg: NDArray[np.float64]) -> NDArray[np.float64]:
    """Degrees into (−180, 180]."""
    w = np.mod(angle_deg + 180.0, 360.0) - 180.0
    return np.where(w <= -180.0, 180.0, w) + 0.0
