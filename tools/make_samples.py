"""Author the bundled sample models of twofold with the Python API and save them.

    python tools/make_samples.py                      # writes src/twofold/samples/*.json
    python tools/make_samples.py --preview DIR        # also renders turntables and sweeps into DIR

Each stroke is drawn the way the Rivers et al. workflow asks: in the front (0°, 0°), side (90°, 0°)
and top (0°, −90°) views, plus more views only where the derived ones (reverse, poles, symmetric)
would be wrong: the far side of off-centre features, the face and hair from behind and below. Key points
are in each view's image space (pixels, x right, y down, model origin at (0, 0)); every closed curve
starts at its top landmark and runs clockwise on screen.

Strokes that come in left/right pairs are drawn once, for the one on the screen-left of the front view
(object x < 0), and mirrored through the plane x = 0: the key at (yaw, pitch) becomes the key at
(−yaw, pitch) with image x negated. Off-centre strokes such as an eye need their own far-side drawing
(yaw −90° for the left one): the reversed near-side drawing would give the far eye a near eye's shape.

Surface features are drawn around the projection of a 3D point (`at`), so that the anchor solved from
the key views is consistent; the big silhouettes (head, hair, rocket body) are drawn in absolute
coordinates.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

import twofold
from twofold.evaluate.views import rotation_of_view
from twofold import Canvas, DeriveSwitches, Group, KeyDrawing, Metadata, Model, Stroke, Style

ROOT = Path(__file__).resolve().parents[1]
SAMPLES_DIR = ROOT / "src" / "twofold" / "samples"

FRONT = (0.0, 0.0)
SIDE = (90.0, 0.0)  # the character faces screen right; sees the object's x < 0 side
FAR = (-90.0, 0.0)  # the other side: sees x > 0
BACK = (180.0, 0.0)
TOP = (0.0, -90.0)  # seen from above: the front of the object at the bottom of the screen
BELOW = (180.0, 90.0)  # seen from below, turned round: image (−x, z), the front at the bottom

AUTHOR = "twofold project"
LICENSE = "CC0-1.0"


# ---------------------------------------------------------------------------------------------------
# drawing helpers


def project(p: tuple[float, float, float], view: tuple[float, float]) -> np.ndarray:
    """Image position (2,) of the object point ``p`` in ``view``."""
    return (rotation_of_view(*view) @ np.asarray(p, float))[:2]


def rot(pts: np.ndarray, deg: float) -> np.ndarray:
    """Points turned by ``deg`` about their mean; positive is clockwise on a y-down screen."""
    t = math.radians(deg)
    m = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    c = pts.mean(axis=0)
    return (pts - c) @ m.T + c


def ellipse(rx: float, ry: float, n: int = 10, tilt: float = 0.0, squash_bottom: float = 0.0) -> np.ndarray:
    """Handles of an ellipse around (0, 0), starting at the top and running clockwise on screen.

    ``squash_bottom`` flattens the lower half (0: none), for shapes like a nose or a blush.
    """
    t = 2 * math.pi * np.arange(n) / n
    x, y = rx * np.sin(t), -ry * np.cos(t)
    y = np.where(y > 0, y * (1 - squash_bottom), y)
    pts = np.stack([x, y], axis=1)
    pts -= pts.mean(axis=0)
    return rot(pts, tilt)


def at(shape: np.ndarray, p3: tuple[float, float, float], view: tuple[float, float],
       offset: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """``shape`` moved so that its handles' mean sits on the projection of ``p3`` (plus ``offset``)."""
    shape = np.asarray(shape, float)
    return shape - shape.mean(axis=0) + project(p3, view) + np.asarray(offset, float)


def signed_area(pts: np.ndarray) -> float:
    x, y = pts[:, 0], pts[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def key(view: tuple[float, float], pts, sharp=None) -> KeyDrawing:
    pts = np.asarray(pts, float)
    return KeyDrawing(view[0], view[1], pts, sharp=None if sharp is None else np.asarray(sharp, bool))


def flags(n: int, *sharp_at: int) -> np.ndarray:
    s = np.zeros(n, bool)
    s[list(sharp_at)] = True
    return s


def mirror_partner(stroke: Stroke, new_id: str, name: str) -> Stroke:
    """The mirror partner of ``stroke``: no keys of its own, twofold mirrors the source's through x = 0."""
    return Stroke(new_id, (), name=name, style=stroke.style, anchor=stroke.anchor, mirror_of=stroke.id)


def anchor_of(views: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """The 3D point nearest (least squares) to the view lines through the key centres (Rivers §5.2)."""
    m, b = np.zeros((3, 3)), np.zeros(3)
    for (yaw, pitch), c in zip(views, centres):
        rows = rotation_of_view(yaw, pitch)[:2]
        m += rows.T @ rows
        b += rows.T @ c
    return np.linalg.lstsq(m, b, rcond=None)[0]


def check(model: Model) -> list[str]:
    """Authoring checks: equal point counts and clockwise closed keys (else exit), and per stroke the
    anchor its drawn keys give and how far the worst key's centre lies from that anchor's projection."""
    notes = []
    for s in model.strokes:
        if s.mirror_of is not None:
            continue  # no keys of its own: its source's are checked
        n = {len(k.points) for k in s.keys}
        if len(n) != 1:
            raise SystemExit(f"{s.id}: keys have different point counts {sorted(n)}")
        for k in s.keys:
            if s.closed and signed_area(np.asarray(k.points)) <= 0:
                raise SystemExit(f"{s.id}: key {k.view} is not clockwise on screen")
        views = np.array([k.view for k in s.keys])
        centres = np.array([np.asarray(k.points).mean(axis=0) for k in s.keys])
        a = anchor_of(views, centres)
        worst = max(float(np.linalg.norm(project(tuple(a), tuple(v)) - c)) for v, c in zip(views, centres))
        notes.append(f"  {s.id:14s} anchor ({a[0]:7.1f}, {a[1]:7.1f}, {a[2]:7.1f})  worst view miss {worst:5.1f}px")
    return notes


# ---------------------------------------------------------------------------------------------------
# the head

SKIN = "#ffd9b8"
SKIN_SHADE = "#f7b995"
HAIR = "#e0773a"
INK = "#3a2418"
WHITE = "#ffffff"
PUPIL = "#2e2a3f"
MOUTH = "#a8324a"
BLUSH = "#ff8f8f"
BROW = "#7a3b1c"


def head_face() -> Stroke:
    """The face: skin from the hairline down.

    Face and hair have their own anchors, the face's in front of and below the hair's, so the face
    covers the hair from the front and from below and goes behind it from behind and from high
    above. Each drawing is the face as seen where it is in front, and reaches under the hair where
    the hair is in front, so that the two never part on the way between key views.
    """
    front = [(0, -118), (72, -111), (122, -82), (146, -28), (151, 35), (136, 96), (96, 142),
             (0, 163), (-96, 142), (-136, 96), (-151, 35), (-146, -28), (-122, -82), (-72, -111)]
    # profile, facing right: forehead, brow, cheek, mouth, chin, jaw, nape, then up the hairline
    side = [(94, -117), (128, -86), (146, -38), (151, 22), (145, 78), (122, 134), (70, 160),
            (8, 150), (-52, 128), (-104, 92), (-84, 42), (-38, -6), (14, -48), (58, -96)]
    # from above: the forehead in front of the hairline, the cheeks at the sides, both reaching well
    # under the hair (which is in front here), so that the face meets the hair on the way down to it
    top = [(0, 66), (70, 56), (126, 16), (150, -36), (146, 44), (114, 102), (62, 134),
           (0, 146), (-62, 134), (-114, 102), (-146, 44), (-150, -36), (-126, 16), (-70, 56)]
    # from below (drawn at yaw 180, where the reversed top view would land: front of the face at the
    # bottom of the screen): all of it but the hair at the nape
    below = [(0, -108), (68, -98), (124, -74), (146, -42), (150, 10), (132, 80), (80, 128), (0, 150),
             (-80, 128), (-132, 80), (-150, 10), (-146, -42), (-124, -74), (-68, -98)]
    # from behind the face is under the hair but for the nape: drawn as the whole head's lower outline
    # up to the crown, so that on the way round and from high behind the skin reaches the silhouette
    back = [(0, -150), (80, -136), (130, -94), (150, -30), (151, 35), (136, 96), (96, 142),
            (0, 163), (-96, 142), (-136, 96), (-151, 35), (-150, -30), (-130, -94), (-80, -136)]
    return Stroke("face", (key(FRONT, front), key(SIDE, side), key(BACK, back), key(TOP, top),
                           key(BELOW, below)),
                  name="face", style=Style(SKIN, INK, 3.0), derive=DeriveSwitches(symmetric=True))


def head_hair() -> Stroke:
    """The hair: the head's crown and back. From the front it lies behind the face and reaches a little
    under it; from the side it meets the face along the hairline (there the two swap order)."""
    front = [(0, -168), (88, -154), (142, -112), (164, -48), (154, 6), (132, 24), (100, -34), (52, -58),
             (0, -64), (-52, -58), (-100, -34), (-132, 24), (-154, 6), (-164, -48), (-142, -112),
             (-88, -154)]
    # from behind it covers the head down to the nape (the reversed front would stop at the forehead)
    back = [(0, -168), (88, -154), (142, -112), (164, -48), (152, 8), (146, 50), (116, 88), (62, 104),
            (0, 108), (-62, 104), (-116, 88), (-146, 50), (-152, 8), (-164, -48), (-142, -112),
            (-88, -154)]
    side = [(6, -168), (74, -150), (106, -120), (66, -90), (26, -42), (-24, -2), (-70, 46), (-98, 96),
            (-128, 84), (-152, 36), (-163, -20), (-158, -72), (-136, -118), (-100, -150), (-58, -165),
            (-26, -169)]
    top = [(0, -162), (88, -140), (146, -86), (164, -18), (152, 40), (120, 72), (66, 93), (28, 98),
           (0, 99), (-28, 98), (-66, 93), (-120, 72), (-152, 40), (-164, -18), (-146, -86), (-88, -140)]
    return Stroke("hair", (key(FRONT, front), key(SIDE, side), key(BACK, back), key(TOP, top)),
                  name="hair", style=Style(HAIR, INK, 3.0), derive=DeriveSwitches(symmetric=True))


def quiff() -> Stroke:
    """The tuft on top: two flames leaning forward."""
    front = [(22, -214), (46, -182), (50, -150), (36, -126), (8, -114), (-22, -118), (-44, -134),
             (-50, -160), (-36, -190), (-4, -172)]
    side = [(100, -216), (158, -196), (140, -174), (118, -150), (100, -124), (60, -126), (20, -140),
            (0, -162), (20, -192), (60, -200)]
    top = [(0, 6), (30, 20), (46, 60), (38, 105), (16, 152), (-8, 140), (-32, 110), (-48, 70),
           (-44, 34), (-22, 18)]
    # centred on x = 0 (handle mean), like the face and hair: an anchor a pixel off the middle would
    # put the tuft in front of the hair at yaw 90° and behind it at −90°
    front = np.array(front, float) - [np.mean([p[0] for p in front]), 0.0]
    top = np.array(top, float) - [np.mean([p[0] for p in top]), 0.0]
    return Stroke("quiff", (key(FRONT, front, flags(10, 0, 8)), key(SIDE, side, flags(10, 1, 8)),
                            key(TOP, top, flags(10, 4))),
                  name="hair tuft", style=Style(HAIR, INK, 3.0), derive=DeriveSwitches(symmetric=True))


EAR_AT = (-160.0, 6.0, -16.0)


def ear_left() -> Stroke:
    front = np.array([(2, -38), (16, -26), (21, 2), (16, 28), (4, 38), (-12, 32), (-21, 8), (-20, -18),
                      (-12, -33)], float)
    side = np.array([(0, -38), (20, -26), (24, 2), (18, 28), (4, 40), (-14, 34), (-25, 10), (-24, -16),
                     (-14, -33)], float)
    top = np.array([(2, -14), (16, -11), (21, -2), (16, 7), (4, 11), (-12, 9), (-21, 3), (-20, -6),
                    (-12, -12)], float)
    return Stroke("ear_l", (key(FRONT, at(front, EAR_AT, FRONT)), key(SIDE, at(side, EAR_AT, SIDE)),
                            key(TOP, at(top, EAR_AT, TOP))),
                  name="ear (screen left)", style=Style(SKIN, INK, 3.0))


def ear_inner_left() -> Stroke:
    p = (EAR_AT[0] - 4, EAR_AT[1] + 2, EAR_AT[2] + 2)
    front = ellipse(5, 20, 8)
    side = ellipse(11, 22, 8, tilt=10)
    top = ellipse(5, 4, 8)
    return Stroke("ear_l_in", (key(FRONT, at(front, p, FRONT, (2, 0))), key(SIDE, at(side, p, SIDE, (3, 0))),
                               key(TOP, at(top, p, TOP))),
                  name="inner ear (screen left)", style=Style(SKIN_SHADE, None, 0.0))


def surface_keys(p3: tuple[float, float, float], front: np.ndarray, side: np.ndarray, far: np.ndarray,
                 top: np.ndarray, back: np.ndarray | None = None, inward: float = 6.0,
                 sharp=None) -> tuple[KeyDrawing, ...]:
    """Keys of an off-centre feature on the head's surface at ``p3`` (x < 0), one shape per view.

    The far side (yaw −90°) is hidden, but its drawing sets the feature's shape on the way there:
    a thin sliver foreshortens the far eye in a three-quarter view, where the reversed near-side
    drawing would keep it wide. It sits ``inward`` pixels towards the head's centre, which keeps the
    sliver inside the head's outline as it turns away. ``back`` (yaw 180°, also hidden) does the same
    for a feature that would otherwise show its full frontal width at the silhouette from behind.
    """
    far_in = inward if project(p3, FAR)[0] < 0 else -inward
    views = [(FRONT, front, (0, 0)), (SIDE, side, (0, 0)), (FAR, far, (far_in, 0)), (TOP, top, (0, 0))]
    if back is not None:
        views.append((BACK, back, (0, 0)))
    return tuple(key(v, at(shape, p3, v, off), sharp) for v, shape, off in views)


EYE_AT = (-52.0, -24.0, 128.0)
PUPIL_AT = (-48.0, -18.0, 135.0)
SHINE_AT = (-42.0, -30.0, 138.0)


def eye_left() -> Stroke:
    return Stroke("eye_l", surface_keys(
        EYE_AT, front=ellipse(23, 31, 10), side=ellipse(12, 30, 10, tilt=-4), far=ellipse(4, 28, 10),
        top=ellipse(22, 7, 10, tilt=20)),
        name="eye (screen left)", style=Style(WHITE, INK, 3.0))


def pupil_left() -> Stroke:
    return Stroke("pupil_l", surface_keys(
        PUPIL_AT, front=ellipse(12, 16, 10), side=ellipse(6, 15, 10, tilt=-4), far=ellipse(2, 14, 10),
        top=ellipse(11, 3, 10, tilt=20)),
        name="pupil (screen left)", style=Style(PUPIL, None, 0.0))


def shine_left() -> Stroke:
    return Stroke("shine_l", surface_keys(
        SHINE_AT, front=ellipse(4.5, 5, 8), side=ellipse(2.5, 4.5, 8), far=ellipse(1, 4, 8),
        top=ellipse(4, 1.2, 8)),
        name="eye shine (screen left)", style=Style(WHITE, None, 0.0))


BROW_AT = (-56.0, -80.0, 122.0)


def brow_shape(width: float, thick: float, arch: float, droop: float) -> np.ndarray:
    """A tapered arc, top-centre first and clockwise: width across, arch up in the middle."""
    w, t = width / 2, thick / 2
    pts = [(0, -arch - t), (w * 0.6, -arch * 0.75 - t * 0.9), (w, -droop * 0.2), (w * 0.6, -arch * 0.75 + t * 0.7),
           (0, -arch + t), (-w * 0.6, -arch * 0.6 + t * 0.7 + droop * 0.5), (-w, droop),
           (-w * 0.6, -arch * 0.6 - t * 0.9 + droop * 0.5)]
    return np.array(pts, float)


def brow_left() -> Stroke:
    return Stroke("brow_l", surface_keys(
        BROW_AT, front=brow_shape(54, 11, 8, 6), side=brow_shape(20, 10, 4, 3), far=brow_shape(7, 9, 2, 1),
        top=rot(brow_shape(52, 6, 2, 1), 22), sharp=flags(8, 2, 6)),
        name="eyebrow (screen left)", style=Style(BROW, INK, 2.0))


CHEEK_AT = (-92.0, 40.0, 104.0)


def cheek_left() -> Stroke:
    return Stroke("cheek_l", surface_keys(
        CHEEK_AT, front=ellipse(21, 12, 10), side=ellipse(13, 12, 10), far=ellipse(5, 11, 10),
        top=ellipse(20, 5, 10, tilt=38), back=ellipse(3, 10, 10)),
        name="cheek (screen left)", style=Style(BLUSH, None, 0.0, opacity=0.55))


NOSE_AT = (0.0, 22.0, 160.0)


def nose() -> Stroke:
    return Stroke("nose", (
        key(FRONT, at(ellipse(21, 17, 10, squash_bottom=0.1), NOSE_AT, FRONT)),
        key(SIDE, at(ellipse(19, 17, 10, squash_bottom=0.1), NOSE_AT, SIDE)),
        key(TOP, at(ellipse(21, 16, 10), NOSE_AT, TOP)),
    ), name="nose", style=Style(SKIN_SHADE, INK, 3.0), derive=DeriveSwitches(symmetric=True))


MOUTH_AT = (0.0, 72.0, 132.0)


def mouth() -> Stroke:
    front = np.array([(0, -8), (24, -10), (46, -17), (38, 2), (21, 16), (0, 22), (-21, 16), (-38, 2),
                      (-46, -17), (-24, -10)], float)
    side = np.array([(-2, -11), (6, -10), (13, -9), (12, 2), (8, 14), (1, 20), (-6, 12), (-11, 2),
                     (-16, -14), (-8, -12)], float)
    top = np.array([(0, -1), (24, -3), (44, -15), (37, -4), (21, 3), (0, 6), (-21, 3), (-37, -4),
                    (-44, -15), (-24, -3)], float)
    s = flags(10, 2, 8)
    # in profile the open mouth pokes a little out of the face's outline: near the side views it lies
    # just behind the face in depth order, and this is the part that still shows
    return Stroke("mouth", (key(FRONT, at(front, MOUTH_AT, FRONT), s),
                            key(SIDE, at(side, MOUTH_AT, SIDE, (10, 0)), s),
                            key(TOP, at(top, MOUTH_AT, TOP), s)),
                  name="mouth", style=Style(MOUTH, INK, 3.0), derive=DeriveSwitches(symmetric=True))


def head_model() -> Model:
    left = [ear_left(), ear_inner_left(), brow_left(), cheek_left(), eye_left(), pupil_left(), shine_left()]
    names = {"ear_l": ("ear_r", "ear (screen right)"), "ear_l_in": ("ear_r_in", "inner ear (screen right)"),
             "brow_l": ("brow_r", "eyebrow (screen right)"), "cheek_l": ("cheek_r", "cheek (screen right)"),
             "eye_l": ("eye_r", "eye (screen right)"), "pupil_l": ("pupil_r", "pupil (screen right)"),
             "shine_l": ("shine_r", "eye shine (screen right)")}
    # one side drawn gives two: the right-hand parts are mirror partners of the left-hand ones
    right = [mirror_partner(s, *names[s.id]) for s in left]
    by_id = {s.id: s for s in left + right}
    # model order breaks depth ties: inside a group (one anchor, one depth) it stacks white, pupil,
    # shine, and ear, inner ear. (Exactly at yaw ±90° the centred strokes all have depth ~0 and their
    # order comes from rounding; face and hair meet along the hairline there, so either order reads.)
    strokes = [head_face(), head_hair(), quiff(), nose(), mouth()]
    for side in ("l", "r"):
        strokes += [by_id[f"ear_{side}"], by_id[f"ear_{side}_in"], by_id[f"cheek_{side}"],
                    by_id[f"brow_{side}"], by_id[f"eye_{side}"], by_id[f"pupil_{side}"], by_id[f"shine_{side}"]]
    groups = (Group("eye_group_l", ("eye_l", "pupil_l", "shine_l"), name="eye (screen left)"),
              Group("eye_group_r", ("eye_r", "pupil_r", "shine_r"), name="eye (screen right)"),
              Group("ear_group_l", ("ear_l", "ear_l_in"), name="ear (screen left)"),
              Group("ear_group_r", ("ear_r", "ear_r_in"), name="ear (screen right)"))
    return Model(tuple(strokes), groups, canvas=Canvas(512, 512, "#eef5f3"),
                 metadata=Metadata(
                     name="head", author=AUTHOR, license=LICENSE,
                     description=("A friendly cartoon head with an orange quiff: face, hair, tuft, ears (with "
                                  "inner ears), eyes with pupils and shines (grouped), eyebrows, nose, mouth and "
                                  "cheeks. Every stroke is drawn in the front, side and top views; off-centre "
                                  "features also on the far side, the cheeks from behind, the face from below and "
                                  "the hair from behind. 'left'/'right' are screen sides in the front view.")))


# ---------------------------------------------------------------------------------------------------
# the rocket

HULL = "#f4f1ea"
RED = "#e2453c"
GLASS = "#7cc6e8"
FRAME = "#8d99ae"
FLAME = "#ff9f1c"
FLAME_CORE = "#ffe066"
ROCKET_INK = "#2b2d42"


def _circle_like(profile: np.ndarray, radius: float) -> np.ndarray:
    """A circle about (0, 0) with one handle per profile handle, spaced as the handles are along the
    profile's outline (so handle i of the top view sits where handle i of the side view turns)."""
    closed = np.vstack([profile, profile[:1]])
    seg = np.linalg.norm(np.diff(closed, axis=0), axis=1)
    frac = np.concatenate([[0.0], np.cumsum(seg)[:-1]]) / seg.sum()
    ang = 2 * math.pi * frac  # 0 at the top, clockwise on screen
    return np.stack([radius * np.sin(ang), -radius * np.cos(ang)], axis=1)


def rocket_body() -> Stroke:
    # the hull's top edge runs just under the cone's lower edge: the two swap order between front
    # and back (both are centred, so only their anchors' rounding decides), and either way it reads
    profile = np.array([(0, -99), (30, -101), (50, -86), (61, -40), (63, 14), (57, 72), (40, 118),
                        (0, 129), (-40, 118), (-57, 72), (-63, 14), (-61, -40), (-50, -86), (-30, -101)], float)
    top = _circle_like(profile, 63)
    return Stroke("body", (key(FRONT, profile), key(SIDE, profile), key(TOP, top - top.mean(axis=0))),
                  name="body", style=Style(HULL, ROCKET_INK, 3.0), derive=DeriveSwitches(symmetric=True))


def rocket_cone() -> Stroke:
    profile = np.array([(0, -200), (22, -172), (38, -134), (46, -108), (24, -100), (0, -98), (-24, -100),
                        (-46, -108), (-38, -134), (-22, -172)], float)
    s = flags(10, 0, 3, 7)
    top = _circle_like(profile, 46)
    return Stroke("cone", (key(FRONT, profile, s), key(SIDE, profile, s), key(TOP, top - top.mean(axis=0))),
                  name="nose cone", style=Style(RED, ROCKET_INK, 3.0), derive=DeriveSwitches(symmetric=True))


WINDOW_AT = (0.0, -34.0, 62.0)


def rocket_window(kind: str) -> Stroke:
    r = 27.0 if kind == "frame" else 18.0
    near = 2.0 if kind == "glass" else 0.0
    p = (WINDOW_AT[0], WINDOW_AT[1], WINDOW_AT[2] + near)
    keys = (key(FRONT, at(ellipse(r, r, 12), p, FRONT)),
            key(SIDE, at(ellipse(r * 0.3, r, 12), p, SIDE, (-r * 0.25, 0))),
            key(TOP, at(ellipse(r, r * 0.22, 12), p, TOP, (0, -r * 0.2))))
    style = Style(FRAME, ROCKET_INK, 3.0) if kind == "frame" else Style(GLASS, ROCKET_INK, 2.0)
    return Stroke(f"window_{kind}", keys, name=f"window {kind}", style=style, derive=DeriveSwitches(symmetric=True))


#: one swept fin in its own plane: (distance from the axis, y, which face of the fin when edge-on),
#: starting at the root's top and running clockwise for a fin on the right. The root runs just inside
#: the hull's outline, so the hull hides it; its handles sit on the centre line of an edge-on sliver,
#: which keeps the sliver from folding back on itself where the root is foreshortened (from above)
FIN_OUTLINE = ((60, 22, 0), (80, 54, -1), (106, 102, -1), (124, 158, 0), (92, 136, 1), (41, 112, 1),
               (56, 68, 0))
FIN_SHARP = (0, 3, 5)
FIN_HALF_THICKNESS = 5.0


def rocket_fin(fin_id: str, name: str, out: tuple[float, float]) -> Stroke:
    """The fin pointing along ``out`` (a unit (x, z)), drawn in the front, side and top views.

    Where the fin is seen edge-on its drawing is a sliver of the fin's thickness, its leading edge on
    one side and its trailing edge on the other, so that the sliver turns smoothly into the fin.
    """
    ox, oz = out
    outline = list(FIN_OUTLINE)
    sharp = flags(len(outline), *FIN_SHARP)
    p3 = np.array([(r * ox, y, r * oz) for r, y, _ in outline])
    broadside = FRONT if abs(ox) > 0.5 else SIDE
    if signed_area(np.array([project(tuple(p), broadside) for p in p3])) < 0:
        # a mirrored fin runs the other way round: reverse after the first handle, for every view alike
        order = np.concatenate([[0], np.arange(len(outline) - 1, 0, -1)])
        outline = [outline[i] for i in order]
        sharp, p3 = sharp[order], p3[order]
    side = np.array([f for _, _, f in outline])
    keys = []
    for view in (FRONT, SIDE, TOP):
        q = np.array([project(tuple(p), view) for p in p3])
        if abs(signed_area(q)) < 1.0:  # edge-on: give it thickness across its long axis
            axis = np.linalg.svd(q - q.mean(axis=0))[2][0]
            normal = np.array([-axis[1], axis[0]])
            q = q + FIN_HALF_THICKNESS * side[:, None] * normal
            if signed_area(q) < 0:
                q = q - 2 * FIN_HALF_THICKNESS * side[:, None] * normal
        keys.append(key(view, q, sharp))
    return Stroke(fin_id, tuple(keys), name=name, style=Style(RED, ROCKET_INK, 3.0))


FLAME_AT = (0.0, 168.0, 0.0)


def rocket_flame(kind: str) -> Stroke:
    s = 1.0 if kind == "outer" else 0.58
    front = np.array([(0, -34), (26, -28), (30, -4), (20, 24), (6, 52), (0, 72), (-6, 52), (-20, 24),
                      (-30, -4), (-26, -28)], float) * s
    top = np.array([(0, -30), (21, -21), (30, 0), (21, 21), (8, 28), (0, 30), (-8, 28), (-21, 21),
                    (-30, 0), (-21, -21)], float) * s
    sharp = flags(10, 5)
    p = FLAME_AT if kind == "outer" else (FLAME_AT[0], FLAME_AT[1] + 6, FLAME_AT[2])
    style = Style(FLAME, ROCKET_INK, 2.5) if kind == "outer" else Style(FLAME_CORE, None, 0.0)
    return Stroke(f"flame_{kind}", (key(FRONT, at(front, p, FRONT), sharp), key(SIDE, at(front, p, SIDE), sharp),
                                    key(TOP, at(top, p, TOP))),
                  name=f"flame ({kind})", style=style, derive=DeriveSwitches(symmetric=True))


def rocket_model() -> Model:
    fins = [rocket_fin("fin_l", "fin (screen left)", (-1.0, 0.0)),
            rocket_fin("fin_r", "fin (screen right)", (1.0, 0.0)),
            rocket_fin("fin_front", "fin (front)", (0.0, 1.0)),
            rocket_fin("fin_back", "fin (back)", (0.0, -1.0))]
    # hull, cone and flame lie on the axis, so at pitch 0 their depths tie up to rounding, and so do
    # the side fins' with the hull's in the front view: the parts meet edge to edge (the cone's lower
    # edge over the hull's top, the flame just under the hull, the fins' roots inside its outline),
    # so whichever is painted first, the picture is the same
    strokes = [rocket_flame("outer"), rocket_flame("inner"), *fins, rocket_body(), rocket_cone(),
               rocket_window("frame"), rocket_window("glass")]
    groups = (Group("window", ("window_frame", "window_glass"), name="window"),
              Group("flame", ("flame_outer", "flame_inner"), name="flame"))
    return Model(tuple(strokes), groups, canvas=Canvas(512, 512, "#1f2a44"),
                 metadata=Metadata(
                     name="rocket", author=AUTHOR, license=LICENSE,
                     description=("A toy rocket: hull, red nose cone, porthole (frame and glass, grouped), four "
                                  "swept fins and a flame. Drawn in the front, side and top views.")))


MODELS = {"head": head_model, "rocket": rocket_model}


# ---------------------------------------------------------------------------------------------------
# preview


def preview(model: Model, name: str, out: Path) -> list[Path]:
    from twofold.render.sheet import write_contact_sheet

    out.mkdir(parents=True, exist_ok=True)
    written = []
    rows = {
        "turn-p0": [(y, 0) for y in range(-180, 181, 30)],
        "turn-p20": [(y, 20) for y in range(-180, 181, 30)],
        "turn-m20": [(y, -20) for y in range(-180, 181, 30)],
        "pitch-y30": [(30, p) for p in range(-90, 91, 30)],
    }
    for row, views in rows.items():
        frames = [model.pose(yaw=y, pitch=p) for y, p in views]
        for f, (y, p) in zip(frames, views):
            path = out / f"{name}_{row}_y{y:+04d}_p{p:+03d}.png"
            f.to_png(path, size=384)
            written.append(path)
        sheet = out / f"{name}_{row}_sheet.png"
        write_contact_sheet(frames, sheet, columns=7, cell_size=220)
        written.append(sheet)
    return written


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preview", type=Path, help="also render turntables and pitch sweeps into this folder")
    ap.add_argument("--only", choices=sorted(MODELS), help="build one model only")
    args = ap.parse_args(argv)
    for name, build in MODELS.items():
        if args.only and name != args.only:
            continue
        model = build()
        print(f"{name}: {len(model.strokes)} strokes")
        print("\n".join(check(model)))
        path = SAMPLES_DIR / f"{name}.json"
        twofold.save(model, path)
        again = twofold.load(path)
        assert len(again.strokes) == len(model.strokes)
        print(f"  wrote {path.relative_to(ROOT)}")
        if args.preview:
            preview(again, name, args.preview)
    return 0


if __name__ == "__main__":
    sys.exit(main())
