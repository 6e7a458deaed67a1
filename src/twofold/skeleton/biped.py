"""A 20-bone biped: a ready skeleton for examples, tests and benchmarks.

Sizes are pixels, for a character about 300 px tall. The skeleton's origin is at the hips; the character
faces the viewer of the front view (+z), so its left side is at +x (screen right). Every rest
orientation is the identity: each bone's frame is parallel to object space at rest, and strokes are
drawn in the character's own views. Limits: shoulders and hips are cones, elbows and knees hinges about
the x axis (elbows bring the hand forward, knees the foot back), wrists, ankles, neck and head cones.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from twofold.skeleton.bones import Bone, Skeleton
from twofold.skeleton.limits import ConeLimit, HingeLimit



def _v(x: float, y: float, z: float) -> NDArray[np.float64]:
    return np.array([x, y, z])


UP, DOWN, FORWARD = _v(0.0, -1.0, 0.0), _v(0.0, 1.0, 0.0), _v(0.0, 0.0, 1.0)


def biped_skeleton() -> Skeleton:
    """The 20-bone biped: hips (root), spine, chest, neck, head, jaw, and per side (``_l``, ``_r``)
    shoulder, upper_arm, forearm, hand, thigh, shin, foot."""
    bones = [
        Bone("hips", None, length=20.0, direction=UP, limit=ConeLimit(60.0)),
        Bone("spine", "hips", length=40.0, direction=UP, limit=ConeLimit(30.0, -30.0, 30.0)),
        Bone("chest", "spine", length=40.0, direction=UP, limit=ConeLimit(30.0, -30.0, 30.0)),
        Bone("neck", "chest", length=15.0, direction=UP, limit=ConeLimit(40.0, -60.0, 60.0)),
        Bone("head", "neck", length=40.0, direction=UP, limit=ConeLimit(40.0, -60.0, 60.0)),
        Bone("jaw", "head", head=_v(0.0, -8.0, 6.0), relative_to="frame", length=14.0,
             direction=_v(0.0, 0.6, 0.8), limit=HingeLimit((1.0, 0.0, 0.0), -5.0, 30.0)),
    ]
    for side, sx in (("l", 1.0), ("r", -1.0)):
        bones += [
            Bone(f"shoulder_{side}", "chest", head=_v(0.0, 8.0, 0.0), length=25.0, direction=_v(sx, 0.0, 0.0),
                 limit=ConeLimit(20.0, -10.0, 10.0)),
            Bone(f"upper_arm_{side}", f"shoulder_{side}", length=45.0, direction=DOWN, limit=ConeLimit(110.0, -90.0, 90.0)),
            Bone(f"forearm_{side}", f"upper_arm_{side}", length=40.0, direction=DOWN,
                 limit=HingeLimit((1.0, 0.0, 0.0), 0.0, 150.0)),
            Bone(f"hand_{side}", f"forearm_{side}", length=15.0, direction=DOWN, limit=ConeLimit(70.0, -80.0, 80.0)),
            Bone(f"thigh_{side}", "hips", head=_v(sx * 12.0, 0.0, 0.0), relative_to="frame", length=50.0,
                 direction=DOWN, limit=ConeLimit(100.0, -45.0, 45.0)),
            Bone(f"shin_{side}", f"thigh_{side}", length=50.0, direction=DOWN,
                 limit=HingeLimit((1.0, 0.0, 0.0), -150.0, 0.0)),
            Bone(f"foot_{side}", f"shin_{side}", length=18.0, direction=FORWARD, limit=ConeLimit(40.0, -20.0, 20.0)),
        ]
    return Skeleton(tuple(bones), name="biped")
