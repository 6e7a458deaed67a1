"""Author the bundled hand model, after the animated hand of Di Fiore et al. (2001), Figs. 14 and 15.

    python tools/make_hand.py                  # writes src/twofold/samples/hand.json
    python tools/make_hand.py --preview DIR    # also renders contact sheets of views and times into DIR

A cartoon hand on a 3D skeleton (Di Fiore's level 2): a sleeved forearm, the palm, a thumb of two
bones and four fingers of three, 16 bones in all, the finger joints hinges that bend one way. Every
stroke is drawn on one bone, in views of that bone; as the bones turn, each stroke shows the drawing
of the view the camera has of its bone, and the strokes are painted in the order of their anchors'
depths as the bones carry them. Over the animation time 0..1 the fingers curl into a fist (held
around 0.5, the thumb folding over them) and open again, while the forearm turns the hand about its
vertical axis from the palm (time 0, seen by a camera at yaw 0) past the side (0.5) to the back (1).

The hand is built in the bones' frames (x right, y down, z toward the viewer of the front view; the
fingers point up, −y, the palm faces +z), and each key is drawn from that construction, the way an
animator draws from a model sheet:

- the finger and thumb segments are round: each is the hull of two balls at its joints, so its
  outline in a view is the hull of two discs, exactly. Its control points are the points of that
  outline whose outward normals point in fixed directions on the screen (`outline_points`): point i
  keeps its role (the top, the upper right, ...) in every key. The segments are drawn level (from the
  front and the side), from 45° above and below, and end-on (pitch ±90), since a finger that bends
  toward or away from the camera is seen from its tip or its root; the views from behind are the
  derived ``reverse`` keys (exact for an outline seen from the opposite side), and the end-on views
  are turned into the pole copies;
- where two parts meet, one draws itself minus the other's end (Boolean strokes over hidden helper
  balls that ride the other's bone): a segment leaves out the ball of the joint at its tip, the palm
  the roots of the fingers, the thumb's root the palm's edge near it. The two then meet edge to edge,
  and whichever the depth order paints first (it changes as a finger turns across the view) the
  picture is the same: nothing pops at a joint;
- the palm is the hull of a few balls and ellipsoids (those at the knuckles are the fingers' own
  balls), drawn every 30° of yaw, since a wide flat part blended between the front and the side would
  shrink;
- the details are marks on the skin (`skin_mark`): palm lines, knuckle creases and nails, whose line
  is as wide as the skin under it faces the viewer and which shrink to nothing where it faces away.
  Each is glued on the stroke under it (``same_depth_as``), so it is hidden by its own drawing, not by
  the depth order: the nails and creases show only from the back, the palm lines from the front.

The sleeve is painted over the palm where the hand comes out of it (a bone order override: the two
bones coincide at the wrist, where their depths say nothing). Everything else is ordered by depth
alone: the thumb that folds over the fingers in the fist is in front of them in 3D.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import NamedTuple

import numpy as np

import twofold
from twofold import Canvas, DeriveSwitches, KeyDrawing, Metadata, Model, Stroke, Style
from twofold.evaluate.derived import effective_keys
from twofold.evaluate.views import rotation_of_view
from twofold.skeleton import (Attachment, Bone, BoneOrderOverride, BoneTrack, HingeLimit, RotationKey, Skeleton,
                              SkeletonAnimation, axis_angle, quat_from_matrix)
from twofold.skeleton.quaternions import quat_to_matrix

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "src" / "twofold" / "samples" / "hand.json"

# ---------------------------------------------------------------------------------------------------
# key views (yaw°, pitch°), all in the frame of the stroke's bone; the first is each stroke's reference

#: round parts look the same from every side at one pitch, so the front and the side carry the turn;
#: reverse gives the back and the other side, poles the end-on views at every yaw
ROUND_VIEWS = ((0.0, 0.0), (90.0, 0.0), (0.0, -45.0), (90.0, -45.0), (0.0, 45.0), (90.0, 45.0),
               (0.0, -90.0), (0.0, 90.0))
#: the palm is wide and flat: every 30° of yaw, or its width would shrink between the front and the side
PALM_VIEWS = tuple((float(y), float(p)) for p in (0, -45, 45) for y in range(0, 180, 30)) + \
    ((0.0, -90.0), (0.0, 90.0))


def facing_views(yaw_deg: float) -> tuple[tuple[float, float], ...]:
    """The views of a mark on the skin (a line, a nail) that faces the viewer of yaw ``yaw_deg``, that
    view first: the whole turn every 45° at three pitches, and end-on. Drawn all round rather than
    mirrored (``reverse``), since from behind a mark is not its mirror image but gone: it is drawn
    shrunk to a point there (`skin_mark`), so that the views between blend it away."""
    yaws = [float((yaw_deg + d + 180.0) % 360.0 - 180.0) for d in range(0, 360, 45)]
    return tuple((y, float(p)) for p in (0, -45, 45) for y in yaws) + ((0.0, -90.0), (0.0, 90.0))



ROUND_DERIVE = DeriveSwitches(reverse=True, poles=True, symmetric=False)
#: marks that face one way: their views from behind are not mirror images of those in front
FACING_DERIVE = DeriveSwitches(reverse=False, poles=True, symmetric=False)

# ---------------------------------------------------------------------------------------------------
# style

SKIN = "#f7c9a3"
INK = "#7b4a36"
CREASE = "#b9785a"
NAIL = "#fde4dc"
SLEEVE = "#3f6db3"
SLEEVE_INK = "#233f6e"
CUFF = "#f1f3f7"
BUTTON = "#f2c14e"
BACKGROUND = "#fbf4e6"

SKIN_STYLE = Style(SKIN, INK, 2.5)
CREASE_STYLE = Style(None, CREASE, 1.5, ends="round")

#: control points of an outline, and the subdivision tension through them: near 1 the curve passes
#: (nearly) through each, so it keeps the size of the construction, with a little rounding
OUTLINE_POINTS = 12
PALM_POINTS = 20
NAIL_POINTS = 10
TENSION = 0.9
#: hidden helpers that a stroke leaves out where another meets it are this much larger than the shape
#: they stand for: less than the ink's width wider, so the two outlines read as one
HELPER_MARGIN = 1.06

# ---------------------------------------------------------------------------------------------------
# the skeleton (object units are pixels)

#: the forearm's head (its root, below the canvas) in object space, and the bones' lengths; the wrist
#: is at y = 140, the middle finger's tip near y = −150
FOREARM_HEAD = (0.0, 320.0, 0.0)
FOREARM_LENGTH = 180.0
PALM_LENGTH = 154.0


class Finger(NamedTuple):
    """One finger's construction. (A named tuple rather than a dataclass, which needs its module
    registered: the sample test loads this script from its path.)"""

    name: str
    #: the knuckle, from the palm's tail (its upper end), in the palm's frame
    knuckle: tuple[float, float, float]
    #: the three segments' lengths, root to tip
    lengths: tuple[float, float, float]
    #: the radius at the knuckle and at the tip (the segments taper linearly)
    radius: tuple[float, float]
    #: the bend of each joint in the fist, degrees toward the palm
    fist_deg: tuple[float, float, float]


FINGERS = (
    Finger("index", (48.0, -2.0, 0.0), (48.0, 31.0, 26.0), (15.0, 12.0), (84.0, 100.0, 70.0)),
    Finger("middle", (16.0, -8.0, 0.0), (53.0, 35.0, 29.0), (15.5, 12.5), (88.0, 102.0, 72.0)),
    Finger("ring", (-16.0, -3.0, 0.0), (49.0, 32.0, 26.0), (14.5, 11.5), (90.0, 100.0, 70.0)),
    Finger("pinky", (-45.0, 7.0, 0.0), (38.0, 25.0, 23.0), (12.5, 10.3), (92.0, 98.0, 68.0)),
)

#: a finger bends one way, toward the palm (+z): right-handed about −x
BEND_AXIS = (-1.0, 0.0, 0.0)
#: how far each finger joint may bend
FINGER_LIMITS_DEG = (100.0, 110.0, 90.0)

#: the thumb's root, in the palm's frame measured from the palm's head (the wrist): at the palm's edge
THUMB_ROOT = (58.0, -88.0, 14.0)
THUMB_LENGTHS = (56.0, 38.0)
THUMB_RADIUS = (15.0, 12.0)
#: how far (in root radii) from its root the palm's edge covers the thumb
THUMB_SOCKET = 1.7
#: at rest the thumb points up and out from the palm, a little forward, and its tip bends a little
THUMB_REST_DIRECTION = (0.62, -0.74, 0.25)
THUMB_TIP_REST_BEND_DEG = 14.0
#: which way the thumb's back (its nail) faces at rest: outward and back
THUMB_BACK = (0.55, 0.0, -0.85)
#: in the fist the thumb's joint lies in front of the index finger's middle segment, this far to the
#: side of it and in front, and the tip points across the middle finger's, this far in front (palm frame)
THUMB_FIST_JOINT_FROM_INDEX = (20.0, 6.0, 26.0)
THUMB_FIST_TIP_FROM_MIDDLE = (0.0, 6.0, 30.0)

#: the palm's balls besides the knuckles (palm frame, from the wrist): the wrist, the heel of the hand
#: and the ball of the thumb
PALM_BALLS = (((26.0, -19.0, 0.0), (15.5, 15.5, 19.0)), ((-29.0, -19.0, 0.0), (15.5, 15.5, 19.0)),
              ((-44.0, -74.0, 0.0), (15.0, 15.0, 18.0)), ((36.0, -62.0, 6.0), (19.0, 19.0, 19.0)))

#: the sleeve, in the forearm's frame (from its head, up is −y): its ends and their radii; the cuff
#: round its top end
SLEEVE_SPAN = (40.0, -FOREARM_LENGTH - 16.0)
SLEEVE_RADIUS = (50.0, 47.0)
CUFF_SPAN = (-FOREARM_LENGTH + 18.0, -FOREARM_LENGTH - 19.0)
CUFF_RADIUS = 51.0
BUTTON_RADIUS = 7.0
#: the sleeve is cloth: its outline is rounder than its construction
SLEEVE_TENSION = 0.3


# ---------------------------------------------------------------------------------------------------
# drawing from the construction


def project(points, view: tuple[float, float]) -> np.ndarray:
    """Images (K, 2) of points (K, 3) of the bone's frame in the bone's view."""
    return np.asarray(points, float).reshape(-1, 3) @ rotation_of_view(*view)[:2].T


def toward_viewer(view: tuple[float, float]) -> np.ndarray:
    """The unit vector of the bone's frame that points at the viewer of ``view``."""
    return rotation_of_view(*view)[2]


def ball(centre, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """A ball as an ellipsoid: its centre (3,) and its semi-axes as the columns of a (3, 3) matrix."""
    return np.asarray(centre, float), radius * np.eye(3)


def ellipsoid(centre, radii) -> tuple[np.ndarray, np.ndarray]:
    """An ellipsoid with its axes along x, y, z."""
    return np.asarray(centre, float), np.diag(np.asarray(radii, float))


def disc3d(centre, radius: float, normal) -> tuple[np.ndarray, np.ndarray]:
    """A flat round disc (a sleeve's rim) as a degenerate ellipsoid."""
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    u = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(n, u)
    return np.asarray(centre, float), radius * np.stack([u, v, np.zeros(3)], axis=1)


def outline_points(parts, view: tuple[float, float], n: int) -> np.ndarray:
    """The outline of the convex hull of ellipsoids ``parts`` in ``view``: n points (n, 2), clockwise.

    Each ellipsoid projects to an ellipse {c + S^(1/2)·u : |u| ≤ 1}, S = P·Pᵀ with P the projected
    semi-axes; the hull's outline point with outward normal m is the one of the ellipse that reaches
    farthest along m, c + S·m / √(mᵀ·S·m). The normals run clockwise from just right of straight up,
    half a step off the axes, so that a straight edge along an axis (a finger seen level) never makes
    a normal ambiguous.
    """
    r = rotation_of_view(*view)[:2]
    centres = np.array([r @ c for c, _ in parts])
    shapes = np.array([(r @ a) @ (r @ a).T for _, a in parts])
    t = 2 * math.pi * (np.arange(n) + 0.5) / n
    normals = np.stack([np.sin(t), -np.cos(t)], axis=1)  # clockwise on a y-down screen
    reach = np.einsum("nj,kji,ni->nk", normals, shapes, normals)  # (n, K): mᵀ·S·m
    spread = np.sqrt(np.maximum(reach, 1e-12))
    support = normals @ centres.T + spread
    k = np.argmax(support, axis=1)
    sm = np.einsum("nij,nj->ni", shapes[k], normals)
    return centres[k] + sm / spread[np.arange(n), k][:, None]


def key(view: tuple[float, float], points, tension: float | None = None, widths=None) -> KeyDrawing:
    """A key drawing, its numbers rounded to a tenth of a pixel."""
    pts = np.round(np.asarray(points, float), 1)
    return KeyDrawing(view[0], view[1], pts,
                      tension=None if tension is None else np.full(len(pts), tension),
                      widths=None if widths is None else np.round(np.asarray(widths, float), 1))


def round_segment(length: float, r0: float, r1: float) -> list[tuple[np.ndarray, np.ndarray]]:
    """A finger segment in its bone's frame: the hull of a ball at the head and one at the tail."""
    return [ball((0.0, 0.0, 0.0), r0), ball((0.0, -length, 0.0), r1)]


def hull_stroke(sid: str, name: str, bone: str, parts, views, style: Style, n: int = OUTLINE_POINTS,
                derive: DeriveSwitches = ROUND_DERIVE, tension: float = TENSION, **kw) -> Stroke:
    """A closed subdivision stroke on ``bone``: in each of ``views`` the outline of the hull of ``parts``."""
    keys = tuple(key(v, outline_points(parts, v, n), tension) for v in views)
    return Stroke(sid, keys, name=name, style=style, curve="subdivision", derive=derive, bone=Attachment(bone), **kw)


def facing(normal, view: tuple[float, float]) -> float:
    """How much a surface with ``normal`` (in the bone's frame) faces the viewer: 0 edge-on or behind, 1 head-on."""
    return max(0.0, float(np.dot(np.asarray(normal, float) / np.linalg.norm(normal), toward_viewer(view))))


def skin_mark(sid: str, name: str, bone: str, points3d, normals, widths, facing_yaw: float, style: Style,
              closed: bool = False, **kw) -> Stroke:
    """A mark on a surface (a crease, a nail, a button) whose line has a varying width: as wide as
    ``widths`` where the surface faces the viewer, thinning to nothing as it turns edge-on, and shrunk to
    a point where it faces away. ``points3d`` (K, 3) and ``normals`` (K, 3) are in the bone's frame;
    the mark is drawn in `facing_views` of ``facing_yaw``, the view it faces. Glue it on the stroke
    under it (``same_depth_as``): it is hidden by its drawing, not by the depth order, so that it
    never pops in front of or behind its segment."""
    points3d = np.asarray(points3d, float)
    keys = []
    for v in facing_views(facing_yaw):
        face = np.array([facing(nm, v) for nm in normals])
        pts = project(points3d, v)
        # where its middle is edge-on or turned away the mark shrinks to a point: it is out of sight, and
        # drawn as it projects it would fold over itself (a nail seen edge-on) or run backwards (a line
        # seen from behind), which twofold's correspondence would take for the other way round
        if facing(np.mean(normals, axis=0), v) < 1e-9:
            pts = np.repeat(project(points3d.mean(axis=0), v), len(pts), axis=0)
            face = np.zeros_like(face)
        keys.append(key(v, pts, 0.5, np.asarray(widths) * face))
    return Stroke(sid, tuple(keys), name=name, style=style, closed=closed, curve="subdivision",
                  derive=FACING_DERIVE, bone=Attachment(bone), **kw)


def crease_stroke(sid: str, name: str, bone: str, points3d, normals, widths, facing_yaw: float,
                  **kw) -> Stroke:
    """An open line on the skin (see `skin_mark`)."""
    return skin_mark(sid, name, bone, points3d, normals, widths, facing_yaw, CREASE_STYLE, **kw)


# ---------------------------------------------------------------------------------------------------
# the skeleton and its animation


def thumb_rest_rotation() -> np.ndarray:
    """The thumb's rest frame in the palm's: its −y along the thumb, its −z toward the thumbnail."""
    down = -np.asarray(THUMB_REST_DIRECTION, float)
    down /= np.linalg.norm(down)
    back = np.asarray(THUMB_BACK, float)
    front = -(back - np.dot(back, down) * down)
    front /= np.linalg.norm(front)
    side = np.cross(down, front)
    return quat_from_matrix(np.stack([side, down, front], axis=1))


def thumb_tip_rest_rotation() -> np.ndarray:
    """The thumb's tip at rest, bent a little toward the palm side of the thumb (its +z)."""
    return axis_angle(BEND_AXIS, THUMB_TIP_REST_BEND_DEG)


def hinge_to(rest_world: np.ndarray, target_direction) -> tuple[tuple[float, float, float], float]:
    """The hinge (axis in the bone's rest frame, angle°) that turns a bone pointing along its −y onto
    ``target_direction`` (parent frame), for a bone whose rest frame is ``rest_world`` (3, 3) there."""
    local = rest_world.T @ (np.asarray(target_direction, float) / np.linalg.norm(target_direction))
    down = np.array([0.0, -1.0, 0.0])
    axis = np.cross(down, local)
    angle = math.degrees(math.atan2(np.linalg.norm(axis), float(np.dot(down, local))))
    axis = axis / np.linalg.norm(axis)
    return (round(float(axis[0]), 4), round(float(axis[1]), 4), round(float(axis[2]), 4)), round(angle, 2)


def finger_fist_positions() -> dict[str, np.ndarray]:
    """Where the fist puts the fingers' bones: {bone id: (head, tail)} in the palm's frame (from the wrist)."""
    from twofold.skeleton import pose_rotations, pose_skeleton

    up = (0.0, -1.0, 0.0)
    bones = [Bone("palm", length=PALM_LENGTH, direction=up)]
    rotations = {}
    for f in FINGERS:
        parent = "palm"
        for k, length in enumerate(f.lengths):
            bid = f"{f.name}{k + 1}"
            bones.append(Bone(bid, parent, head=f.knuckle if k == 0 else (0.0, 0.0, 0.0), length=length,
                              direction=up))
            rotations[bid] = axis_angle(BEND_AXIS, f.fist_deg[k])
            parent = bid
    sk = Skeleton(tuple(bones))
    pose = pose_skeleton(sk, pose_rotations(sk, rotations))
    return {b: np.stack([pose.heads[i], pose.tails[i]]) for i, b in enumerate(pose.bone_ids)}


def thumb_hinges() -> tuple[tuple[tuple[float, float, float], float], tuple[tuple[float, float, float], float]]:
    """The thumb's two hinges (axis, fist angle°), from where the fist puts its joint and its tip: in
    front of the curled index and middle fingers, so that it is nearer than they are in 3D."""
    fist = finger_fist_positions()
    joint = fist["index2"].mean(axis=0) + np.asarray(THUMB_FIST_JOINT_FROM_INDEX)
    tip = fist["middle2"].mean(axis=0) + np.asarray(THUMB_FIST_TIP_FROM_MIDDLE)
    rest = quat_to_matrix(thumb_rest_rotation())
    first = hinge_to(rest, joint - np.asarray(THUMB_ROOT, float))
    turned = rest @ quat_to_matrix(axis_angle(first[0], first[1])) @ quat_to_matrix(thumb_tip_rest_rotation())
    second = hinge_to(turned, tip - joint)
    return first, second


def skeleton() -> Skeleton:
    up = (0.0, -1.0, 0.0)
    bones = [Bone("forearm", head=FOREARM_HEAD, length=FOREARM_LENGTH, direction=up, name="forearm"),
             Bone("palm", "forearm", length=PALM_LENGTH, direction=up, name="palm")]
    (axis1, fist1), (axis2, fist2) = thumb_hinges()
    bones += [Bone("thumb1", "palm", head=THUMB_ROOT, rest_rotation=np.round(thumb_rest_rotation(), 6),
                   length=THUMB_LENGTHS[0], direction=up, relative_to="frame",
                   limit=HingeLimit(axis1, 0.0, math.ceil(fist1 + 10.0)), name="thumb (root)"),
              Bone("thumb2", "thumb1", rest_rotation=np.round(thumb_tip_rest_rotation(), 6),
                   length=THUMB_LENGTHS[1], direction=up,
                   limit=HingeLimit(axis2, 0.0, math.ceil(fist2 + 10.0)), name="thumb (tip)")]
    for f in FINGERS:
        parent = "palm"
        for k, (length, limit) in enumerate(zip(f.lengths, FINGER_LIMITS_DEG, strict=True)):
            bid = f"{f.name}{k + 1}"
            bones.append(Bone(bid, parent, head=f.knuckle if k == 0 else (0.0, 0.0, 0.0), length=length,
                              direction=up, limit=HingeLimit(BEND_AXIS, 0.0, limit),
                              name=f"{f.name} ({('root', 'middle', 'tip')[k]})"))
            parent = bid
    return Skeleton(tuple(bones), name="hand")


#: the times of the animation: open, fist, open
OPEN, FIST, OPEN_AGAIN = 0.0, 0.5, 1.0
#: when the fingers close and open again, (start, end) of each move; they hold the fist between
FINGERS_CLOSE, FINGERS_OPEN = (0.0, 0.4), (0.6, 1.0)
#: the thumb folds over the fingers once they are nearly curled, and leaves before they open, so that
#: it passes in front of them, not through them
THUMB_CLOSE, THUMB_OPEN = (0.15, 0.48), (0.52, 0.85)
#: a move eases in and out: keys at these fractions of its time, at smoothstep's values there, with
#: slerp between them (slerp holds still between equal keys, where squad would overshoot)
EASE_STEPS = (0.0, 0.2, 0.5, 0.8, 1.0)


def smoothstep(u: float) -> float:
    """3u² − 2u³: from 0 to 1 over u in 0..1, starting and ending at rest."""
    return u * u * (3.0 - 2.0 * u)


def hinge_track(bone: str, axis, fist_deg: float, close: tuple[float, float],
                open_: tuple[float, float]) -> BoneTrack:
    """A joint that bends from rest to ``fist_deg`` about ``axis`` over ``close``, holds, and straightens
    over ``open_``; held straight before and after."""
    keys = []
    for (t0, t1), (a0, a1) in ((close, (0.0, fist_deg)), (open_, (fist_deg, 0.0))):
        for u in EASE_STEPS:
            t = round(t0 + u * (t1 - t0), 6)
            if keys and t <= keys[-1].time:
                continue
            keys.append(RotationKey(t, np.round(axis_angle(axis, a0 + smoothstep(u) * (a1 - a0)), 6)))
    if keys[0].time > OPEN:
        keys.insert(0, RotationKey(OPEN, np.array([1.0, 0.0, 0.0, 0.0])))
    if keys[-1].time < OPEN_AGAIN:
        keys.append(RotationKey(OPEN_AGAIN, np.array([1.0, 0.0, 0.0, 0.0])))
    return BoneTrack(bone, tuple(keys))


def animation() -> SkeletonAnimation:
    """The wrist turns the hand half round (0°, 90°, 180° about the vertical, at constant speed) while
    the fingers curl into a fist and open again, easing in and out, and the thumb folds over them."""
    turn = BoneTrack("forearm", tuple(RotationKey(t, np.round(axis_angle((0.0, 1.0, 0.0), a), 6))
                                      for t, a in ((OPEN, 0.0), (FIST, 90.0), (OPEN_AGAIN, 180.0))))
    (axis1, fist1), (axis2, fist2) = thumb_hinges()
    tracks = [turn, hinge_track("thumb1", axis1, fist1, THUMB_CLOSE, THUMB_OPEN),
              hinge_track("thumb2", axis2, fist2, THUMB_CLOSE, THUMB_OPEN)]
    for f in FINGERS:
        tracks += [hinge_track(f"{f.name}{k + 1}", BEND_AXIS, a, FINGERS_CLOSE, FINGERS_OPEN)
                   for k, a in enumerate(f.fist_deg)]
    return SkeletonAnimation(tuple(tracks))


# ---------------------------------------------------------------------------------------------------
# the strokes


def helper_ball(sid: str, name: str, bone: str, radius: float, margin: float = HELPER_MARGIN) -> Stroke:
    """A hidden ball at the head of ``bone``, for Boolean expressions: a joint, a socket. A joint's is a
    hair larger than the joint (`HELPER_MARGIN`), so that leaving it out of a segment leaves no sliver
    of the segment's own end, whose curve runs along the same circle."""
    return hull_stroke(sid, name, bone, [ball((0.0, 0.0, 0.0), margin * radius)], ROUND_VIEWS, SKIN_STYLE,
                       visible=False)


def finger_strokes(f: Finger) -> list[Stroke]:
    """A finger's segments, the crease over the middle joint, the nail, and hidden helpers: the root
    that the palm leaves out and the balls at the two joints.

    A segment draws itself minus the ball of the joint at its tip, which the next segment's outline
    holds: so the two meet edge to edge, and whichever the depth order paints first (it changes as the
    finger turns across the view), the joint looks the same. Tip first in the model's order, so that
    where they tie in depth a root is painted over the next segment."""
    r_at = np.interp(np.cumsum((0.0, *f.lengths)), [0.0, sum(f.lengths)], f.radius)
    names = ("root", "middle", "tip")
    segs, joints = [], []
    for k in (2, 1, 0):
        bone = f"{f.name}{k + 1}"
        boolean = None
        if k < 2:
            joint = f"{f.name}_joint{k + 1}"
            joints.append(helper_ball(joint, f"{f.name} (joint {k + 1})", f"{f.name}{k + 2}", r_at[k + 1]))
            boolean = f"{bone} - {joint}"
        segs.append(hull_stroke(bone, f"{f.name} ({names[k]})", bone,
                                round_segment(f.lengths[k], r_at[k], r_at[k + 1]), ROUND_VIEWS, SKIN_STYLE,
                                boolean=boolean))
    root = hull_stroke(f"{f.name}_root", f"{f.name} (root, left out of the palm)", f"{f.name}1",
                       round_segment(r_at[0], HELPER_MARGIN * r_at[0], HELPER_MARGIN * r_at[0]), ROUND_VIEWS,
                       SKIN_STYLE, visible=False)
    return [*segs, knuckle_crease(f"{f.name}_crease", f"{f.name} (knuckle crease)", f"{f.name}2", r_at[1]),
            nail(f"{f.name}_nail", f"{f.name} (nail)", f"{f.name}3", f.lengths[2], r_at[2], r_at[3], f"{f.name}3"),
            root,
            *joints]


def knuckle_crease(sid: str, name: str, bone: str, radius: float) -> Stroke:
    """Two wrinkles' worth of line across the back of the middle joint (on the back, −z), bowed toward the tip."""
    psi = np.radians(np.linspace(-55.0, 55.0, 5))
    rr = radius * 0.98
    y = -4.0 - 3.0 * np.cos(psi * 1.4)
    pts = np.stack([rr * np.sin(psi), y, -rr * np.cos(psi)], axis=1)
    normals = np.stack([np.sin(psi), np.zeros_like(psi), -np.cos(psi)], axis=1)
    return crease_stroke(sid, name, bone, pts, normals, np.array([0.4, 1.8, 2.4, 1.8, 0.4]), 180.0,
                         same_depth_as=bone)


def nail(sid: str, name: str, bone: str, length: float, r_head: float, r_tail: float, on: str) -> Stroke:
    """A nail: an oval on the back of the last segment (−z) near its tip, lying on the skin, its rim a
    line as wide as it faces the viewer; glued on the segment ``on``, and gone from the palm side."""
    at = 0.66
    r = r_head + at * (r_tail - r_head)
    t = 2 * math.pi * np.arange(NAIL_POINTS) / NAIL_POINTS
    x = 0.6 * r * np.sin(t)
    z = -0.97 * np.sqrt(r * r - x * x)  # on the round back of the segment
    rim = np.stack([x, -at * length - 0.8 * r * np.cos(t), z], axis=1)
    normals = rim * np.array([1.0, 0.0, 1.0])
    return skin_mark(sid, name, bone, rim, normals, np.full(NAIL_POINTS, 1.6), 180.0, Style(NAIL, INK, 1.6),
                     closed=True, same_depth_as=on)


def thumb_strokes() -> list[Stroke]:
    """The thumb's two segments, its nail and hidden helpers. The root segment leaves out its joint ball
    (as a finger's segments do) and, near its root, the palm: the palm's edge always covers the thumb's
    root, whichever way the hand turns, so that the thumb never pops in front of the palm or behind it
    there (the thumb's root is well away from the palm's middle, whose depth orders the palm)."""
    r0, r1 = THUMB_RADIUS
    l1, l2 = THUMB_LENGTHS
    r_mid = r0 + (r1 - r0) * l1 / (l1 + l2)
    tip = hull_stroke("thumb2", "thumb (tip)", "thumb2", round_segment(l2, r_mid, r1), ROUND_VIEWS, SKIN_STYLE)
    base = hull_stroke("thumb1", "thumb (root)", "thumb1", round_segment(l1, r0, r_mid), ROUND_VIEWS, SKIN_STYLE,
                       boolean="thumb1 - palm * thumb_socket - thumb_joint")
    helpers = [helper_ball("thumb_socket", "thumb (where the palm covers it)", "thumb1", THUMB_SOCKET * r0, 1.0),
               helper_ball("thumb_joint", "thumb (joint)", "thumb2", r_mid)]
    return [tip, base, nail("thumb_nail", "thumb (nail)", "thumb2", l2, r_mid, r1, "thumb2"), *helpers]


def palm_balls() -> list[tuple[np.ndarray, np.ndarray]]:
    """The palm as the hull of balls in its frame (from the wrist): the knuckles (the fingers' own
    balls), and ellipsoids at the wrist, the heel and the ball of the thumb."""
    top = np.array([0.0, -PALM_LENGTH, 0.0])
    balls = [ball(top + np.asarray(f.knuckle), f.radius[0]) for f in FINGERS]
    balls += [ellipsoid(c, r) for c, r in PALM_BALLS]
    return balls


def palm_stroke() -> Stroke:
    """The palm, drawn minus the roots of the four fingers (see `finger_strokes`)."""
    roots = " - ".join(f"{f.name}_root" for f in FINGERS)
    return hull_stroke("palm", "palm", "palm", palm_balls(), PALM_VIEWS, SKIN_STYLE, n=PALM_POINTS,
                       boolean=f"palm - {roots}")


def palm_lines() -> list[Stroke]:
    """The heart, head and life lines on the palm's front (+z), glued on the palm."""
    z = 13.0
    lines = {
        "heart": ((-55.0, -120.0), (-34.0, -125.0), (-10.0, -127.0), (12.0, -134.0), (24.0, -143.0)),
        "head": ((46.0, -113.0), (22.0, -103.0), (-5.0, -96.0), (-26.0, -86.0), (-38.0, -77.0)),
        "life": ((43.0, -112.0), (27.0, -96.0), (16.0, -74.0), (13.0, -50.0), (19.0, -31.0)),
    }
    widths = np.array([0.6, 2.6, 3.4, 2.6, 0.6])
    out = []
    for name, xy in lines.items():
        pts = np.array([(x, y, z) for x, y in xy])
        out.append(crease_stroke(f"palm_{name}", f"{name} line", "palm", pts, [(0.0, 0.0, 1.0)] * len(pts),
                                 widths, 0.0, same_depth_as="palm"))
    return out


def sleeve_strokes() -> list[Stroke]:
    """The sleeve (a tapered tube), its cuff (glued on it) and a button on the cuff."""
    up = (0.0, 1.0, 0.0)
    (y0, y1), (r0, r1) = SLEEVE_SPAN, SLEEVE_RADIUS
    sleeve = hull_stroke("sleeve", "sleeve", "forearm",
                         [disc3d((0.0, y0, 0.0), r0, up), disc3d((0.0, y1, 0.0), r1, up)], ROUND_VIEWS,
                         Style(SLEEVE, SLEEVE_INK, 3.0), n=16, tension=SLEEVE_TENSION)
    c0, c1 = CUFF_SPAN
    cuff = hull_stroke("cuff", "cuff", "forearm",
                       [disc3d((0.0, c0, 0.0), CUFF_RADIUS, up), disc3d((0.0, c1, 0.0), CUFF_RADIUS, up)],
                       ROUND_VIEWS, Style(CUFF, SLEEVE_INK, 3.0), n=16, tension=SLEEVE_TENSION,
                       same_depth_as="sleeve")
    # a button on the cuff's front (the palm's side), which shows which way the arm has turned: glued on
    # the cuff (which takes the sleeve's depth), it is a mark on the cloth, gone from behind
    t = 2 * math.pi * np.arange(8) / 8
    ring = np.stack([BUTTON_RADIUS * np.sin(t), (c0 + c1) / 2 - BUTTON_RADIUS * np.cos(t),
                     np.full(8, CUFF_RADIUS)], axis=1)
    button = skin_mark("button", "cuff button", "forearm", ring, [(0.0, 0.0, 1.0)] * 8, np.full(8, 2.0), 0.0,
                       Style(BUTTON, SLEEVE_INK, 2.0), closed=True, same_depth_as="cuff")
    return [sleeve, cuff, button]


def hand_model() -> Model:
    strokes = [*sleeve_strokes(), palm_stroke(), *palm_lines(), *thumb_strokes()]
    for f in FINGERS:
        strokes += finger_strokes(f)
    # the hand comes out of the sleeve: the forearm's and the palm's bones meet at the wrist, where their
    # depths cannot say which is in front
    overrides = (BoneOrderOverride("forearm", "palm", id="sleeve-over-wrist"),)
    return Model(tuple(strokes), canvas=Canvas(512, 512, BACKGROUND), skeleton=skeleton(), animation=animation(),
                 bone_overrides=overrides,
                 metadata=Metadata(
                     name="hand", author="twofold project", license="CC0-1.0",
                     description=(
                         "A cartoon hand on a 3D skeleton after Di Fiore et al. (2001), Figs. 14-15: sleeve, "
                         "palm, a thumb of two bones and four fingers of three (16 bones). Over time 0..1 "
                         "the fingers curl into a fist (0.5) and open again while the wrist turns the hand "
                         "from the palm (0) past the side (0.5) to its back (1). Strokes are drawn in views "
                         "of their bones and ordered by the bones' depths. Made by tools/make_hand.py.")))


# ---------------------------------------------------------------------------------------------------


def renumbering(drawn: np.ndarray, used: np.ndarray, closed: bool) -> int | None:
    """How far twofold's correspondence moved a drawn key's points round its curve: 0 if not at all,
    the cyclic shift for a closed curve, None for any other re-ordering (a reversal, a jumble)."""
    n = len(drawn)
    for shift in range(n if closed else 1):
        if np.array_equal(np.roll(drawn, -shift, axis=0), used):
            return min(shift, n - shift)
    return None


def check(model: Model) -> list[str]:
    """Authoring checks (else exit): one point count per stroke, and each drawn key's points kept in
    the order drawn by twofold's correspondence, so that point i is the same place on the shape in
    every key. A nail or a button seen obliquely turns on the screen by about half its points' spacing,
    where twofold may take the next point as the start: one step round a closed mark is allowed there."""
    notes = []
    for s in model.strokes:
        counts = {len(k.points) for k in s.keys}
        if len(counts) != 1:
            raise SystemExit(f"{s.id}: keys have different point counts {sorted(counts)}")
        used = effective_keys(s)
        allowed = 1 if s.derive == FACING_DERIVE and s.closed else 0
        for k, e in zip(s.keys, used):
            moved = renumbering(np.asarray(k.points), e.points, s.closed)
            if moved is None or moved > allowed:
                raise SystemExit(f"{s.id}: key {k.view}: twofold re-orders its points")
        notes.append(f"  {s.id:16s} on {s.bone.bones[0]:8s} {len(s.keys):2d} keys ({len(used):2d} with derived) "
                     f"x {counts.pop()} points")
    return notes


def preview(model: Model, out: Path) -> list[Path]:
    rows: dict[str, list[tuple[float, ...]]] = {
        # the animation seen from the front: palm, fist from the side, back
        "time-y0": [(0.0, 0.0, t) for t in np.linspace(0.0, 1.0, 11)],
        # the animation from the other views
        "time-y-90": [(-90.0, 0.0, t) for t in np.linspace(0.0, 1.0, 11)],
        "time-y45-p20": [(45.0, 20.0, t) for t in np.linspace(0.0, 1.0, 11)],
        # turntables, open and fist
        "turn-open": [(float(y), 10.0, 0.0) for y in range(-180, 180, 30)],
        "turn-fist": [(float(y), 10.0, 0.5) for y in range(-180, 180, 30)],
        "turn-fist-above": [(float(y), -35.0, 0.5) for y in range(-180, 180, 30)],
    }
    from authoring import contact_rows

    return contact_rows(model, rows, out, "hand", cell_size=220, times=True)


def main(argv: list[str] | None = None) -> int:
    from authoring import run

    return run(argv, __doc__.splitlines()[0], hand_model, OUT, ROOT, lambda m: f"hand: {len(m.strokes)} strokes on {len(m.skeleton.bones)} bones", check, preview,
               "also render contact sheets of views and times into this folder")


if __name__ == "__main__":
    sys.exit(main())
