"""Author the bundled airplane model, after the airplane of Di Fiore et al. (2001), Figs. 12 and 13.

    python tools/make_airplane.py                  # writes src/twofold/samples/airplane.json
    python tools/make_airplane.py --preview DIR    # also renders turntables and views from above into DIR

A cartoon propeller plane in the style of Di Fiore's level 1. Every stroke is drawn in every extreme
frame, and each extreme frame gives the drawing order of the whole plane in its view, back to front
(``ordering.source: "extreme-frames"``). The extreme frames are the turn about the vertical axis every
45° (yaw 0, ±45, ±90, ±135, 180) at pitch 0 and the same turn from 30° above (pitch −30): the "about
eight extreme frames around the y-axis, with some more around the x-axis" of §3.2.2. The views in
between blend the keys row by row with a Kochanek–Bartels cubic (``interpolation.views: "grid"``,
``curve: "cubic"``), as §3.2.3 proposes, and move the control points in 2D only (anchor mode
``none``, linear shape blending): every extreme frame is reproduced exactly, and pitches past the two
rows (from higher above, from below) show the nearest row's drawing unchanged. The row from above is
a whole turn, not a few yaws: the grid blends a row's keys round the circle, so a partial row would
blend the two sides of the plane into each other behind it.

The plane is built in object space (x right, y down, z toward the front viewer: the nose at +z, so
yaw 0 sees it head-on and yaw 90 sees its x < 0 side with the nose to screen right), and each key is
drawn from that construction, the way an animator works from a model sheet:

- round parts (fuselage, spinner, cockpit window, roundels) by their silhouette in the view, with the
  control points where rays from its middle meet it: point i keeps its place on screen (the top, the
  upper right, ...), so the fuselage goes from a circle (head-on) to a long profile (from the side)
  without twisting, which a point fixed on the body could not do: seen head-on its nose is in the
  middle, and it leaves to the right on one side and to the left on the other. The fuselage and
  spinner are ``subdivision`` curves of a few points whose tension rises to 1 at the ends (nose, tail)
  as far as the body is seen long, so the curve passes through the nose seen from the side;
- flat parts (wings, tail planes, fin) by their corners, each pushed half the part's thickness to the
  side of the outline it lies on, so that a part seen edge-on is a thin slab, not a line. They are
  open lines, filled, from the root round the tip back to the root: the root, inside the fuselage,
  has no ink (where a wing is painted over the fuselage it grows out of it), and an open line keeps
  its corners (see `check`);
- the propeller and the window's shine as open lines of varying width (``widths``): the blades as
  wide as they look in the view, with pointed tips (``style.ends: "sharp"``); the roundels as rings of
  varying width round a white disc.

Parts painted under others reach under them (wing and tail roots inside the fuselage), so that the
order can switch between two extreme frames without a gap. Derived views are off: all views are drawn.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from shapely.geometry import LineString, MultiPoint, Polygon
from shapely.ops import unary_union

import twofold
from twofold.evaluate.views import rotation_of_view
from twofold import (Canvas, DeriveSwitches, ExtremeFrame, KeyDrawing, KochanekBartels, Metadata, Model, Region,
                     Stroke, Style, VisibilityRule)
from twofold.evaluate.correspondence import best_order
from twofold.evaluate.curves import subdivision_matrix
from twofold.evaluate.derived import effective_keys

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "src" / "twofold" / "samples" / "airplane.json"

YAWS = (0.0, 45.0, 90.0, 135.0, 180.0, -135.0, -90.0, -45.0)
PITCHES = (0.0, -30.0)  # level, and from 30° above
VIEWS = tuple((y, p) for p in PITCHES for y in YAWS)

NO_DERIVED = DeriveSwitches(reverse=False, poles=False, symmetric=False)
ANCHOR = "none"  # Di Fiore's in-betweening: control points blended in 2D, position with shape

#: object units to pixels
SCALE = 1.1

INK = "#2b2d42"
BODY = "#e63946"
WING = "#f6bd3b"
GLASS = "#a8dadc"
SHINE = "#ffffff"
SPINNER = "#f1faee"
PROP = "#3d405b"
ROUNDEL_RING = "#1d3557"
ROUNDEL_CORE = "#f1faee"
SKY = "#e3f2fd"


# ---------------------------------------------------------------------------------------------------
# views


def project(points, view: tuple[float, float]) -> np.ndarray:
    """Images (K, 2) in pixels of object points (K, 3) in ``view``."""
    return SCALE * np.asarray(points, float).reshape(-1, 3) @ rotation_of_view(*view)[:2].T


def signed_area(q: np.ndarray) -> float:
    """Shoelace area; positive is clockwise on a y-down screen."""
    x, y = q[:, 0], q[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def key(view, pts, sharp=None, tension=None, widths=None) -> KeyDrawing:
    """A key drawing, its numbers rounded to a hundredth of a pixel (and of a tension)."""
    return KeyDrawing(view[0], view[1], np.round(np.asarray(pts, float), 2),
                      sharp=None if sharp is None else np.asarray(sharp, bool),
                      tension=None if tension is None else np.round(np.asarray(tension, float), 2),
                      widths=None if widths is None else np.round(np.asarray(widths, float), 2))


def flags(n: int, *at: int) -> np.ndarray:
    s = np.zeros(n, bool)
    s[list(at)] = True
    return s


def hull(q: np.ndarray) -> Polygon:
    """The convex hull of image points; a line (a disc edge-on) becomes a hairline polygon."""
    h = MultiPoint([tuple(p) for p in q]).convex_hull
    return h if h.geom_type == "Polygon" else h.buffer(0.5)


# ---------------------------------------------------------------------------------------------------
# round parts: silhouettes, and points where rays from their middle meet them


def ray_points(outline: Polygon, n: int) -> np.ndarray:
    """``n`` points (n, 2) on ``outline``, clockwise from the top, where rays from its centroid meet it.

    The rays are spread evenly in the outline's whitened frame (its second moments scaled to a circle,
    without turning it), so that a long outline gets points at its ends as well as along its sides,
    whichever way it lies. Point i keeps its role on screen in every view, and moves round with the
    outline as the outline turns.
    """
    ring = outline.exterior
    b = np.array([ring.interpolate(t).coords[0] for t in np.linspace(0, ring.length, 200, endpoint=False)])
    c = np.array(outline.centroid.coords[0])
    evals, evecs = np.linalg.eigh(np.cov((b - c).T) + np.eye(2) * 0.5)  # a hairline keeps a width
    half = evecs @ np.diag(np.sqrt(evals)) @ evecs.T  # C^(1/2): symmetric, so it turns nothing
    far = 10.0 * float(np.sqrt(evals.max())) + 10.0
    pts = []
    for i in range(n):
        t = 2 * math.pi * i / n
        d = half @ np.array([math.sin(t), -math.cos(t)])
        hit = LineString([tuple(c), tuple(c + far * d / np.linalg.norm(d))]).intersection(ring)
        found = [np.array(g.coords[0]) for g in getattr(hit, "geoms", [hit]) if not g.is_empty]
        if not found:
            raise SystemExit(f"ray {i} missed the outline")
        pts.append(max(found, key=lambda p: float(np.linalg.norm(p - c))))
    return np.array(pts)


def disc(centre, radius: float, view, normal=(0.0, 0.0, 1.0)) -> Polygon:
    """The image of a flat circle (``centre``, ``radius``, facing ``normal``)."""
    nrm = np.asarray(normal, float) / np.linalg.norm(normal)
    u = np.cross(nrm, [0.0, 1.0, 0.0] if abs(nrm[1]) < 0.9 else [1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(nrm, u)
    t = np.linspace(0, 2 * math.pi, 72, endpoint=False)
    return hull(project(np.asarray(centre, float) + radius * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v),
                        view))


def body_outline(sections, view) -> Polygon:
    """The silhouette of a body of round cross-sections ``[(x, y, z, r), ...]`` (each facing z)."""
    parts = [disc((x, y, z), max(r, 0.3), view) for x, y, z, r in sections]
    # each neighbouring pair of sections swept into one, so that the silhouette has no waist
    shape = unary_union(parts + [unary_union([a, b]).convex_hull for a, b in zip(parts, parts[1:])])
    return shape if shape.geom_type == "Polygon" else max(shape.geoms, key=lambda g: g.area)


def with_ends(pts: np.ndarray, outline: Polygon, ends3d, view, base: float) -> tuple[np.ndarray, np.ndarray]:
    """A round body's outline points and tensions, its ends sharp where they are seen side-on.

    ``ends3d``: (end, a point on the axis just inside it) per end (nose, tail). The outline point
    nearest to each end moves onto the silhouette's extreme point along the axis there (on a flat end,
    the one nearest the axis), and its tension rises from ``base`` to 1, both as far as the axis is
    seen side-on: seen from the side the curve passes through the nose and the tail, seen end-on it
    stays round."""
    pts = pts.copy()
    tension = np.full(len(pts), base)
    ring = outline.exterior
    dense = np.array([ring.interpolate(t).coords[0] for t in np.arange(0.0, ring.length, 0.5)])
    for end, inner in ends3d:
        e, d = project(end, view)[0], project(np.subtract(end, inner), view)[0]
        side_on = float(np.linalg.norm(d)) / (SCALE * float(np.linalg.norm(np.subtract(end, inner))))
        if side_on < 1e-3:
            continue
        reach = dense @ (d / np.linalg.norm(d))
        extreme = dense[reach > reach.max() - 1.0]
        tip = extreme[int(np.argmin(np.linalg.norm(extreme - e, axis=1)))]
        i = int(np.argmin(np.linalg.norm(pts - tip, axis=1)))
        sharp = min(1.0, 1.4 * side_on)
        pts[i] += sharp * (tip - pts[i])
        tension[i] = base + (1.0 - base) * sharp
    return pts, tension


# ---------------------------------------------------------------------------------------------------
# flat parts: corners pushed out to a slab


def slab_points(corners3d: np.ndarray, thickness_axis, thick: float, view, probe, flat: np.ndarray) -> np.ndarray:
    """The outline of a thin flat part: each corner pushed half ``thick`` along the part's thickness
    axis, to the side of the outline it lies on as seen from ``probe``: the view itself, or, where the
    part is edge-on, a view just off it, so that it keeps the sides it has next to it. The sides are
    told by ``flat``, the corners without dihedral."""
    axis = np.asarray(thickness_axis, float)[None, :]
    q = project(flat, probe)
    turning = 1.0 if signed_area(q) > 0 else -1.0  # clockwise on screen or not
    seen = project(axis, probe)[0]
    sides = np.zeros(len(q))
    for i in range(len(q)):
        e1, e2 = q[i] - q[i - 1], q[(i + 1) % len(q)] - q[i]
        # the outward normal at a corner of a clockwise (y down) polygon: (dy, −dx) of its edges
        nrm = turning * (np.array([e1[1], -e1[0]]) / (np.linalg.norm(e1) + 1e-9) +
                         np.array([e2[1], -e2[0]]) / (np.linalg.norm(e2) + 1e-9))
        sides[i] = 1.0 if float(nrm @ seen) >= 0 else -1.0
    return project(corners3d, view) + (thick / 2) * sides[:, None] * project(axis, view)


def probe_view(view, corners3d: np.ndarray, turn: tuple[float, float]) -> tuple[float, float]:
    """``view`` where the part shows its face; where it is edge-on, the view ``turn`` (Δyaw, Δpitch) away."""
    q = project(corners3d, view)
    extent = float(np.ptp(q, axis=0).max())
    if abs(signed_area(q)) > 0.05 * extent * extent:
        return view
    return (view[0] + turn[0], view[1] + turn[1])


# ---------------------------------------------------------------------------------------------------
# the plane in object space: x right, y down, z toward the nose

NOSE_Z = 122.0
TAIL_Z = -152.0

#: the fuselage's radius along its axis: a blunt nose for the spinner, tapering to the tail
FUSELAGE_PROFILE = ((NOSE_Z, 25.0), (119.0, 36.0), (112.0, 44.0), (98.0, 49.5), (60.0, 51.5), (20.0, 50.5),
                    (-20.0, 43.5), (-60.0, 32.5), (-100.0, 21.0), (-130.0, 13.5), (TAIL_Z, 8.0))
FUSELAGE_POINTS = 10
FUSELAGE_TENSION = 0.4

SPINNER_PROFILE = ((NOSE_Z - 2.0, 18.0), (132.0, 16.5), (141.0, 11.5), (148.0, 5.0), (152.0, 0.0))
SPINNER_POINTS = 8

#: the propeller turns in the plane z = PROP_Z; its two blades, BLADE_R long, lean PROP_LEAN_DEG from
#: upright (the upper one to screen right seen head-on)
PROP_Z = 126.0
BLADE_R = 80.0
PROP_LEAN_DEG = 20.0
BLADE_AT = (1.0, 0.55, 0.0, -0.55, -1.0)  # the line's points, tip to tip, in blade lengths
BLADE_CHORD = (8.0, 17.0, 9.0, 17.0, 8.0)  # the blades' width there

CANOPY_AT = (0.0, -45.0, 26.0)
CANOPY_SEMI = (23.0, 22.0, 38.0)  # x, y, z semi-axes of the glass bubble

ROUNDEL_Z = -52.0
ROUNDEL_R = 16.0
ROUNDEL_RING_PX = 7.0

WING_Y = 25.0  # a low wing, under the axis
#: less than the slab's thickness rises over the span: the edge-on wing stays one outline
WING_DIHEDRAL_DEG = 2.5
WING_THICK = 11.0
#: the wing on the x < 0 side (x, z): from the root's leading corner out along the leading edge, round
#: the tip, back along the trailing edge to the root's trailing corner; clockwise seen from above. The
#: root is inside the fuselage. The two tip corners lie at one span, so that edge-on the tip is a round
#: cap and not a hairpin
WING_PLANFORM = ((-38.0, 52.0), (-166.0, 33.0), (-187.0, 22.0), (-187.0, 3.0), (-176.0, -10.0), (-38.0, -22.0))
#: sharp at the root and where the straight edges meet the round tip (a smooth handle there would
#: overshoot past the tip, the edges being so much longer than the tip)
WING_SHARP = (0, 1, 4, 5)

TAIL_THICK = 7.0
TAIL_AT_Z = -130.0
#: the tail plane on the x < 0 side, like the wing; its root reaches 6 past the middle, so that the two
#: tail planes overlap under the tail cone and no seam shows where the drawn fuselage ends short of it
TAIL_PLANFORM = ((6.0, -100.0), (-62.0, -124.0), (-75.0, -133.0), (-75.0, -149.0), (-64.0, -156.0),
                 (6.0, -158.0))
TAIL_SHARP = (0, 1, 4, 5)

FIN_THICK = 7.0
#: the fin in the plane x = 0 (z, y), seen from the x < 0 side (yaw 90, nose to the right): from the
#: root's front up the swept leading edge, over the rounded top, down the trailing edge to the root's
#: back. ``None``: 4 px inside the fuselage's top line
FIN_OUTLINE = ((-92.0, None), (-136.0, -96.0), (-152.0, -108.0), (-166.0, -98.0), (-160.0, None))
FIN_SHARP = (1,)
#: seen from the x > 0 side the fin runs the other way, back to front, so that it runs the same way
#: round on screen in every key: each pair (root front and back, the upper corners front and back) lies
#: at nearly the same height, so where the fin is edge-on the two namings give the same drawing
FIN_MIRROR = (4, 3, 2, 1, 0)


def fuselage_centre_y(z: float) -> float:
    """The fuselage's axis rises toward the tail (y is down): the cartoon plane's upswept tail."""
    return -0.0012 * min(z, 0.0) ** 2


def fuselage_radius(z: float) -> float:
    zs, rs = zip(*FUSELAGE_PROFILE[::-1])
    return float(np.interp(z, zs, rs))


def fuselage_sections() -> list[tuple[float, float, float, float]]:
    return [(0.0, fuselage_centre_y(z), float(z), fuselage_radius(z)) for z in np.linspace(TAIL_Z, NOSE_Z, 56)]


def plate_corners(planform, y0: float, dihedral_deg: float, side: int) -> np.ndarray:
    """The corners (K, 3) of a wing-like plate (``planform`` given for x < 0) on ``side`` (−1: x < 0,
    +1: x > 0), at height ``y0`` rising outward by the dihedral: the same corners in the same order."""
    t = math.tan(math.radians(dihedral_deg))
    root = abs(planform[0][0])
    return np.array([(x if side < 0 else -x, y0 - (abs(x) - root) * t, z) for x, z in planform])


# ---------------------------------------------------------------------------------------------------
# strokes


def fuselage_key(view) -> KeyDrawing:
    ends = [((0.0, fuselage_centre_y(z), z), (0.0, fuselage_centre_y(z - 10 * s), z - 10 * s))
            for z, s in ((NOSE_Z, 1.0), (TAIL_Z, -1.0))]
    outline = body_outline(fuselage_sections(), view)
    pts, tension = with_ends(ray_points(outline, FUSELAGE_POINTS), outline, ends, view, FUSELAGE_TENSION)
    return key(view, pts, tension=tension)


def fuselage_drawn(view) -> Polygon:
    """The fuselage's outline as drawn in ``view``: its subdivision curve, a little inside the silhouette."""
    k = fuselage_key(view)
    return Polygon(subdivision_matrix(len(k.points), True, np.asarray(k.tension)) @ np.asarray(k.points))


def fuselage() -> Stroke:
    return Stroke("fuselage", tuple(fuselage_key(v) for v in VIEWS), name="fuselage", style=Style(BODY, INK, 3.0),
                  curve="subdivision", derive=NO_DERIVED, anchor=ANCHOR)


def spinner() -> Stroke:
    zs, rs = zip(*SPINNER_PROFILE)
    sections = [(0.0, 0.0, float(z), float(np.interp(z, zs, rs))) for z in np.linspace(zs[0], zs[-1], 16)]
    ends = [((0.0, 0.0, zs[0]), (0.0, 0.0, zs[0] + 10.0)), ((0.0, 0.0, zs[-1]), (0.0, 0.0, zs[-1] - 10.0))]
    keys = []
    for v in VIEWS:
        outline = body_outline(sections, v)
        pts, tension = with_ends(ray_points(outline, SPINNER_POINTS), outline, ends, v, 0.5)
        keys.append(key(v, pts, tension=tension))
    return Stroke("spinner", tuple(keys), name="propeller spinner", style=Style(SPINNER, INK, 2.5),
                  curve="subdivision", derive=NO_DERIVED, anchor=ANCHOR)


def propeller() -> Stroke:
    """Both blades as one open line, tip to tip, as wide as the blades look in the view: their chord
    across the line, foreshortened (a thin line where the propeller is seen edge-on)."""
    lean = math.radians(PROP_LEAN_DEG)
    blade = np.array([math.sin(lean), -math.cos(lean), 0.0])  # toward the upper tip
    chord = np.array([math.cos(lean), math.sin(lean), 0.0])
    along = BLADE_R * np.asarray(BLADE_AT)[:, None] * blade
    keys = []
    for v in VIEWS:
        b, c = project(blade, v)[0], project(chord, v)[0]
        across = abs(float(c[0] * b[1] - c[1] * b[0])) / max(float(np.linalg.norm(b)), 1e-9)
        keys.append(key(v, project(along + [0.0, 0.0, PROP_Z], v), widths=SCALE * np.asarray(BLADE_CHORD) *
                        max(across, 0.16)))
    return Stroke("propeller", tuple(keys), name="propeller", closed=False,
                  style=Style(None, PROP, 2.0, ends="sharp"), derive=NO_DERIVED, anchor=ANCHOR)


def canopy_outline(view) -> Polygon:
    """The glass bubble: an ellipsoid, whose outline is the hull of its projected points."""
    t, u = np.meshgrid(np.linspace(0, 2 * math.pi, 48, endpoint=False), np.linspace(-1, 1, 25))
    r = np.sqrt(1 - u**2)
    unit = np.stack([r * np.cos(t), r * np.sin(t), u], axis=-1).reshape(-1, 3)
    return hull(project(np.asarray(CANOPY_AT) + unit * np.asarray(CANOPY_SEMI), view))


def canopy() -> Stroke:
    return Stroke("canopy", tuple(key(v, ray_points(canopy_outline(v), 8)) for v in VIEWS), name="cockpit window",
                  style=Style(GLASS, INK, 2.5), derive=NO_DERIVED, anchor=ANCHOR)


def glint() -> Stroke:
    """The shine on the cockpit window: a short line of varying width inside its upper left edge,
    where the light (from the upper left of the screen) catches the glass in every view."""
    keys = []
    for v in VIEWS:
        outline = canopy_outline(v)
        rim = ray_points(outline, 16)[[11, 12, 13, 14, 15]]  # from the left round to just before the top
        c = np.array(outline.centroid.coords[0])
        keys.append(key(v, c + 0.62 * (rim - c), widths=SCALE * np.array([0.8, 3.0, 4.2, 3.0, 0.8])))
    return Stroke("glint", tuple(keys), name="window shine", closed=False, style=Style(None, SHINE, 2.0),
                  derive=NO_DERIVED, anchor=ANCHOR)


def roundel(side: int) -> Stroke:
    """A roundel on the fuselage's side (−1: x < 0): a white disc in a ring of varying width, the ring
    as thick as the disc is wide in each direction.

    Edge-on and from the far side it is a hairline on the fuselage's rim, under its ink, where it went
    out of sight (the x < 0 one: the left rim at yaw 0, the right rim at yaw 180), so that it thins away
    there; and it is hidden from the far side, since between the frames at the rim (yaw 0, 180), where
    it is painted over the fuselage, and the far ones, the cubic through the keys would give the
    hairline a little of the width it has on the near side."""
    centre = np.array([side * (fuselage_radius(ROUNDEL_Z) - 1.0), fuselage_centre_y(ROUNDEL_Z), ROUNDEL_Z])
    normal = np.array([float(side), 0.0, 0.0])
    n = 8
    keys = []
    for v in VIEWS:
        outline = disc(centre, ROUNDEL_R, v, normal=normal)
        pts = ray_points(outline, n)
        c = project(centre, v)[0]
        if float(normal @ rotation_of_view(*v)[2]) > 0.2:  # it faces the viewer
            widths = ROUNDEL_RING_PX * np.linalg.norm(pts - c, axis=1) / (SCALE * ROUNDEL_R)
        else:
            toward = -1.0 if (side < 0) == (abs(v[0]) <= 90) else 1.0  # the rim where it went out of sight
            hit = LineString([tuple(c), tuple(c + [toward * 400.0, 0.0])]).intersection(fuselage_drawn(v).exterior)
            found = [np.array(g.coords[0]) for g in getattr(hit, "geoms", [hit]) if not g.is_empty]
            rim_x = max(found, key=lambda p: abs(p[0] - c[0]))[0] - toward * 1.0
            y0, y1 = outline.bounds[1], outline.bounds[3]
            t = 2 * math.pi * np.arange(n) / n
            pts = np.stack([rim_x + 0.05 * np.sin(t), (y0 + y1) / 2 - (y1 - y0) / 2 * np.cos(t)], axis=1)
            widths = np.full(n, 0.3)
        keys.append(key(v, pts, widths=widths))
    far = (0.0, 180.0) if side > 0 else (-180.0, 0.0)
    hidden = VisibilityRule(False, Region([[far[0], -90.0], [far[1], -90.0], [far[1], 90.0], [far[0], 90.0]]))
    return Stroke("roundel_l" if side < 0 else "roundel_r", tuple(keys),
                  name=f"roundel ({'x < 0' if side < 0 else 'x > 0'} side)",
                  style=Style(ROUNDEL_CORE, ROUNDEL_RING, 2.0), derive=NO_DERIVED, anchor=ANCHOR, visibility=(hidden,))


def plate(sid: str, name: str, corners3d: np.ndarray, flat: np.ndarray, thick: float, sharp_at,
          style: Style) -> Stroke:
    """A wing or tail plane: an open line, filled, from the root's leading corner round the tip to the
    root's trailing corner; edge-on (at pitch 0) its sides are those seen from a little above."""
    n = len(corners3d)
    keys = tuple(key(v, slab_points(corners3d, (0, 1, 0), thick, v, probe_view(v, flat, (0.0, -4.0)), flat),
                     sharp=flags(n, *sharp_at)) for v in VIEWS)
    return Stroke(sid, keys, name=name, style=style, closed=False, derive=NO_DERIVED, anchor=ANCHOR)


def wing(side: int) -> Stroke:
    return plate("wing_l" if side < 0 else "wing_r", f"wing ({'x < 0' if side < 0 else 'x > 0'} side)",
                 plate_corners(WING_PLANFORM, WING_Y, WING_DIHEDRAL_DEG, side),
                 plate_corners(WING_PLANFORM, WING_Y, 0.0, side), WING_THICK, WING_SHARP, Style(WING, INK, 3.0))


def tail_plane(side: int) -> Stroke:
    corners = plate_corners(TAIL_PLANFORM, fuselage_centre_y(TAIL_AT_Z), 0.0, side)
    return plate("tail_l" if side < 0 else "tail_r", f"tail plane ({'x < 0' if side < 0 else 'x > 0'} side)",
                 corners, corners, TAIL_THICK, TAIL_SHARP, Style(WING, INK, 2.5))


def fin() -> Stroke:
    """The fin, an open line like the wings; seen from the x > 0 side its corners run the other way.

    Where it is edge-on (yaw 0 and 180) either naming draws the same sliver; the one taken is the one
    twofold's correspondence keeps against the first key (from above and behind, the two put the
    root's front at different ends of the sliver, and twofold would reverse the other)."""
    pts = np.array([(0.0, fuselage_centre_y(z) - fuselage_radius(z) + 4.0 if y is None else y, z)
                    for z, y in FIN_OUTLINE])
    n = len(pts)
    mirrored = np.array(FIN_MIRROR)
    sharp = flags(n, *FIN_SHARP)

    def drawing(v, from_left: bool) -> KeyDrawing:
        c = pts if from_left else pts[mirrored]
        turn = 4.0 if (abs(v[0]) < 90) == from_left else -4.0  # edge-on: as seen a little from that side
        return key(v, slab_points(c, (1, 0, 0), FIN_THICK, v, probe_view(v, c, (turn, 0.0)), c),
                   sharp=sharp if from_left else sharp[mirrored])

    keys: list[KeyDrawing] = []
    for v in VIEWS:
        toward_x = float(rotation_of_view(*v)[2][0])
        if abs(toward_x) > 1e-6:
            keys.append(drawing(v, toward_x < 0))
            continue
        for from_left in (True, False):
            k = drawing(v, from_left)
            if not keys or (best_order(np.asarray(keys[0].points), np.asarray(k.points), False, 1, True)
                            == np.arange(n)).all():
                break
        keys.append(k)
    return Stroke("fin", tuple(keys), name="tail fin", closed=False, style=Style(BODY, INK, 3.0), derive=NO_DERIVED,
                  anchor=ANCHOR)


# ---------------------------------------------------------------------------------------------------
# extreme frames: the drawing order of the whole plane in each view, back to front

ORDERS: dict[tuple[float, float], tuple[str, ...]] = {
    # head-on: all behind the fuselage but the cockpit, the propeller and its spinner (the roundels are
    # hairlines on the rim)
    (0.0, 0.0): ("tail_l", "tail_r", "fin", "wing_l", "wing_r", "fuselage", "roundel_l", "roundel_r",
                 "canopy", "glint", "propeller", "spinner"),
    # front quarter and side, the x < 0 side toward us: the far wing, tail plane and roundel behind the
    # fuselage, the near ones in front; the fin stands behind, its root hidden
    (45.0, 0.0): ("wing_r", "tail_r", "roundel_r", "fin", "fuselage", "roundel_l", "tail_l", "wing_l",
                  "canopy", "glint", "propeller", "spinner"),
    (90.0, 0.0): ("wing_r", "tail_r", "roundel_r", "fin", "fuselage", "roundel_l", "tail_l", "wing_l",
                  "canopy", "glint", "propeller", "spinner"),
    # rear quarter: the nose is far, the propeller and spinner go behind the fuselage; the tail is near
    (135.0, 0.0): ("spinner", "propeller", "wing_r", "tail_r", "roundel_r", "fuselage", "canopy", "glint",
                   "roundel_l", "wing_l", "tail_l", "fin"),
    # from behind: the propeller's tips show above and below the fuselage; the tail in front
    (180.0, 0.0): ("spinner", "propeller", "wing_l", "wing_r", "fuselage", "roundel_l", "roundel_r",
                   "canopy", "glint", "tail_l", "tail_r", "fin"),
    (-135.0, 0.0): ("spinner", "propeller", "wing_l", "tail_l", "roundel_l", "fuselage", "canopy", "glint",
                    "roundel_r", "wing_r", "tail_r", "fin"),
    (-90.0, 0.0): ("wing_l", "tail_l", "roundel_l", "fin", "fuselage", "roundel_r", "tail_r", "wing_r",
                   "canopy", "glint", "propeller", "spinner"),
    (-45.0, 0.0): ("wing_l", "tail_l", "roundel_l", "fin", "fuselage", "roundel_r", "tail_r", "wing_r",
                   "canopy", "glint", "propeller", "spinner"),
    # from 30° above: the low wings and the tail planes lie under the fuselage, but for the near ones
    # from the side; the fin stands on top of the fuselage and the tail planes
    (0.0, -30.0): ("tail_l", "tail_r", "wing_l", "wing_r", "fuselage", "roundel_l", "roundel_r", "fin",
                   "canopy", "glint", "propeller", "spinner"),
    (45.0, -30.0): ("wing_r", "tail_r", "roundel_r", "fuselage", "roundel_l", "tail_l", "fin", "wing_l",
                    "canopy", "glint", "propeller", "spinner"),
    (90.0, -30.0): ("wing_r", "tail_r", "roundel_r", "fuselage", "roundel_l", "tail_l", "fin", "wing_l",
                    "canopy", "glint", "propeller", "spinner"),
    (135.0, -30.0): ("spinner", "propeller", "wing_r", "tail_r", "roundel_r", "fuselage", "canopy", "glint",
                     "roundel_l", "wing_l", "tail_l", "fin"),
    (180.0, -30.0): ("spinner", "propeller", "wing_l", "wing_r", "fuselage", "roundel_l", "roundel_r",
                     "canopy", "glint", "tail_l", "tail_r", "fin"),
    (-135.0, -30.0): ("spinner", "propeller", "wing_l", "tail_l", "roundel_l", "fuselage", "canopy", "glint",
                      "roundel_r", "wing_r", "tail_r", "fin"),
    (-90.0, -30.0): ("wing_l", "tail_l", "roundel_l", "fuselage", "roundel_r", "tail_r", "fin", "wing_r",
                     "canopy", "glint", "propeller", "spinner"),
    (-45.0, -30.0): ("wing_l", "tail_l", "roundel_l", "fuselage", "roundel_r", "tail_r", "fin", "wing_r",
                     "canopy", "glint", "propeller", "spinner"),
}


def airplane_model() -> Model:
    strokes = (fuselage(), wing(-1), wing(+1), tail_plane(-1), tail_plane(+1), fin(), canopy(), glint(),
               roundel(-1), roundel(+1), propeller(), spinner())
    ids = [s.id for s in strokes]
    for view, order in ORDERS.items():
        if sorted(order) != sorted(ids):
            raise SystemExit(f"extreme frame {view}: {order} does not list every stroke once")
    return Model(strokes, canvas=Canvas(512, 512, SKY),
                 metadata=Metadata(
                     name="airplane", author="twofold project", license="CC0-1.0",
                     description=(
                         "A cartoon propeller plane after the airplane of Di Fiore et al. (2001): fuselage, "
                         "low wings, tail planes, fin, cockpit window with its shine, roundels, spinner and a "
                         "two-bladed propeller (a line of varying width). Sixteen extreme frames, every 45 "
                         "degrees of yaw level and from 30 degrees above, each with its own drawing order; "
                         "the views between blend the keys row by row with a Kochanek-Bartels cubic.")),
                 order_source="extreme-frames",
                 extreme_frames=tuple(ExtremeFrame(y, p, ORDERS[(y, p)]) for y, p in VIEWS),
                 view_interpolation="grid", cubic=KochanekBartels(), shape_blend="linear")


# ---------------------------------------------------------------------------------------------------


def check(model: Model) -> list[str]:
    """Authoring checks (else exit): every stroke drawn in every extreme frame with one point count,
    closed keys clockwise, and each key's point order the one twofold keeps.

    twofold brings every key into the point order of the stroke's first key where another order fits
    that key clearly better on screen, without allowing for a turn: a closed stroke that turns a quarter
    turn or more on screen (the wings, seen from above, point left at yaw 0 and right at yaw 180) would
    have its points re-numbered and blend a root with a tip between two frames. Open lines may only be
    reversed; the round parts' points keep their place on screen, which is what twofold compares."""
    notes = []
    for s in model.strokes:
        counts = {len(k.points) for k in s.keys}
        if len(counts) != 1:
            raise SystemExit(f"{s.id}: keys have different point counts {sorted(counts)}")
        if {k.view for k in s.keys} != set(VIEWS):
            raise SystemExit(f"{s.id}: keys at {sorted(k.view for k in s.keys)}, expected every extreme frame")
        for k, used in zip(s.keys, effective_keys(s)):
            if s.closed and signed_area(np.asarray(k.points)) <= 0:
                raise SystemExit(f"{s.id}: key {k.view} is not clockwise on screen")
            if not np.array_equal(np.asarray(k.points), used.points):
                raise SystemExit(f"{s.id}: key {k.view}: twofold re-orders its points")
        notes.append(f"  {s.id:10s} {s.curve:11s} {'closed' if s.closed else 'open  '} "
                     f"{len(s.keys)} keys x {counts.pop()} points")
    return notes


def preview(model: Model, out: Path) -> list[Path]:
    rows: dict[str, list[tuple[float, ...]]] = {
        "turn-p0": [(y, 0) for y in range(-180, 180, 15)],
        "turn-m20": [(y, -20) for y in range(-180, 180, 15)],
        "turn-m30": [(y, -30) for y in range(-180, 180, 15)],
        # from above: between the frames of the upper row, and past it (the row's drawing, unchanged)
        "above": [(y, -30) for y in (20, 70, 110, 160, -160, -110, -70, -20)] + [(y, -10) for y in (30, 150)]
        + [(y, -60) for y in (45, -135)],
        "keys": list(VIEWS),
    }
    from authoring import contact_rows

    return contact_rows(model, rows, out, "airplane", columns=lambda row: 8 if row == "keys" else 6)


def main(argv: list[str] | None = None) -> int:
    from authoring import run

    return run(argv, __doc__.splitlines()[0], airplane_model, OUT, ROOT,
               lambda m: f"airplane: {len(m.strokes)} strokes, {len(m.extreme_frames)} extreme frames", check, preview,
               "also render turntables and views from above into this folder")


if __name__ == "__main__":
    sys.exit(main())
