"""Author the bundled house model, after the house of Di Fiore et al. (2001), Figs. 5 and 6.

    python tools/make_house.py                  # writes src/twofold/samples/house.json
    python tools/make_house.py --preview DIR    # also renders its key views and a sweep into DIR

The house is built as a few planar faces and two boxes in object space (x right, y down, z toward the
front viewer; origin near the middle of the house), and each stroke is drawn in each key view as the
orthographic projection of its face: a cartoon house of ten flat-shaded strokes (walls, roof, door,
windows, chimney). Di Fiore's four extreme frames are the views at yaw 0° and 45° and at pitch 0° and
30° from above, which is pitch −30° in twofold (positive pitch is seen from below). Two more key views
at yaw 90° (the side) extend the range to the whole front-left quarter; the derived views (reverse,
poles) are off: the back of this house is not the mirrored front. The key views are blended as Di Fiore
blends extreme frames: the (up to four) surrounding ones, linearly along yaw and pitch (``"views": "grid"``),
and the control points linearly (``"shape": "linear"``).

The range a viewer can use is yaw 0..90 and pitch −30..0 (from the side wall on the x < 0 side round to
the front, from level to 30° above); outside it each stroke keeps the nearest drawn shape.

Faces that are edge-on or turned away in a key view are drawn as a one-pixel sliver along the line they
project to (their own outline kept in the same order and direction), so that every key of a stroke is
the same closed polygon and blends without folding. Depth order: walls by their anchors, the roof above
the walls in every view, openings glued to their wall and the chimney to its roof slope
(``same_depth_as``): a door is painted on its wall, never behind it.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

import twofold
from twofold.evaluate.views import rotation_of_view
from twofold import (Canvas, DeriveSwitches, Group, KeyDrawing, Metadata, Model, OverlapConstraint, Region, Stroke,
                     Style, VisibilityRule)

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "src" / "twofold" / "samples" / "house.json"

#: the key views: Di Fiore's four (yaw 0/45, pitch 0/−30) and the side at both pitches
VIEWS = ((45.0, -30.0), (0.0, 0.0), (45.0, 0.0), (0.0, -30.0), (90.0, 0.0), (90.0, -30.0))

# the body: a box; the front gable wall at z = +FRONT_Z, the visible side wall at x = −HALF_W
HALF_W, FRONT_Z = 100.0, 80.0
WALL_TOP, GROUND = -20.0, 110.0
ROOF_SLOPE = 0.72  # rise per unit run
OVERHANG_X, OVERHANG_Z = 18.0, 14.0
ROOF_THICK = 12.0  # vertical thickness of the roof slab

INK = "#3b2a20"
WALL = "#f3e2b8"
WALL_SHADE = "#dcc48f"
ROOF = "#c8553d"
ROOF_SHADE = "#a8412f"
ROOF_EDGE = "#7d2f22"
DOOR = "#7a4a2a"
GLASS = "#a8d8ea"
BRICK = "#9c4f32"

#: the width (pixels) of a face seen edge-on or from behind; a face painted under the one it stands on
#: edge beside moves this far inwards, so that the other covers it, outline and all
SLIVER_PX = 1.0
SLIVER_INSET_PX = 2.0


def project(points: np.ndarray, view: tuple[float, float]) -> np.ndarray:
    """Images (K, 2) of object points (K, 3) in ``view``."""
    return np.asarray(points, float) @ rotation_of_view(*view)[:2].T


def signed_area(q: np.ndarray) -> float:
    """Shoelace area; positive is clockwise on a y-down screen."""
    x, y = q[:, 0], q[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def bezier_polygon(corners: np.ndarray) -> np.ndarray:
    """A closed straight-edged Bézier path through ``corners`` (K, 2): 3K control points.

    The handles sit at the thirds of each edge, so a linear blend of two such paths is again one.
    """
    nxt = np.roll(corners, -1, axis=0)
    out = np.stack([corners, corners + (nxt - corners) / 3.0, corners + 2.0 * (nxt - corners) / 3.0], axis=1)
    return out.reshape(-1, 2)


def sliver(q: np.ndarray, reference: np.ndarray, inset: float) -> np.ndarray:
    """``q`` (an edge-on or mirrored image of a face) flattened onto its long axis, one pixel wide.

    Across the axis each corner keeps its place in ``reference`` (the face seen from the front) along
    the direction that ``q``'s axis does not see, so the sliver is the same polygon, in the same
    direction, only thin. ``inset`` moves it that many pixels towards the house's middle (the image
    origin), under the face it stands on edge beside.
    """
    c = q.mean(axis=0)
    axis = np.linalg.svd(q - c)[2][0]
    normal = np.array([-axis[1], axis[0]])
    along = (q - c) @ axis
    r = reference - reference.mean(axis=0)
    # along ≈ r·g: the reference's coordinate across g is the one the edge-on view has lost
    g = np.linalg.lstsq(r, along, rcond=None)[0]
    g_perp = np.array([-g[1], g[0]]) if np.linalg.norm(g) > 1e-9 else np.array([0.0, 1.0])
    across = r @ g_perp
    across = across / max(1e-9, np.abs(across).max()) * (SLIVER_PX / 2)
    out = c + along[:, None] * axis + across[:, None] * normal
    if signed_area(out) < 0:
        out = c + along[:, None] * axis - across[:, None] * normal
    inward = normal if float(normal @ -c) > 0 else -normal
    return out + inset * inward


def face_key(corners3d: np.ndarray, view: tuple[float, float], reference_view: tuple[float, float],
             inset: float) -> KeyDrawing:
    """The key of a planar face: its projection, or a sliver where it is edge-on or turned away.

    ``corners3d`` run clockwise as seen from the face's front side.
    """
    q = project(corners3d, view)
    ref = project(corners3d, reference_view)
    assert signed_area(ref) > 0, "corners must run clockwise seen from the reference view"
    extent = float(np.ptp(q, axis=0).max())
    if signed_area(q) < SLIVER_PX * extent:
        q = sliver(q, ref, inset)
    return KeyDrawing(view[0], view[1], bezier_polygon(q))


def box_silhouette(corner, view: tuple[float, float]) -> np.ndarray:
    """The outline (6, 2) of a box seen from the front, left and above: the six corners other than the
    nearest (left, top, front) and the farthest, in a fixed order, so every view gives the same hexagon
    (with coinciding corners where a face is edge-on)."""
    # corner(sx, sy, sz): sx −1 left / +1 right, sy −1 top / +1 bottom, sz −1 back / +1 front
    ring = [(1, -1, 1), (1, 1, 1), (-1, 1, 1), (-1, 1, -1), (-1, -1, -1), (1, -1, -1)]
    q = project(np.array([corner(*s) for s in ring]), view)
    if signed_area(project(np.array([corner(*s) for s in ring]), (45.0, -30.0))) < 0:
        q = q[::-1]
    return q


def face_stroke(sid: str, name: str, corners3d, style: Style, reference_view, inset: float = 0.0,
                **kw) -> Stroke:
    corners3d = np.asarray(corners3d, float)
    # the reference view first: the first key sets every other key's point correspondence
    views = (reference_view, *(v for v in VIEWS if v != reference_view))
    keys = tuple(face_key(corners3d, v, reference_view, inset) for v in views)
    return Stroke(sid, keys, name=name, style=style, curve="bezier",
                  derive=DeriveSwitches(reverse=False, poles=False, symmetric=False), **kw)


def turned_away(slope: float, side: int) -> Region:
    """The views in which the top of a roof slope faces away: those above its edge-on curve.

    The slope on side ``side`` (+1: x > 0) has the outward normal (side·sin a, −cos a, 0) with
    tan a = ``slope``; the viewer's direction is (−cos p·sin y, sin p, cos p·cos y), so the top is
    edge-on where tan p = −side·slope·sin y and faces away above that (towards pitch +90).
    """
    yaws = np.arange(-180.0, 180.1, 5.0)
    edge = np.degrees(np.arctan(-side * slope * np.sin(np.radians(yaws))))
    return Region(np.vstack([np.c_[yaws, edge], [[180.0, 90.0], [-180.0, 90.0]]]))


def gable_y(x: float) -> float:
    """Height (y, down) of the gable's sloped edge above x."""
    return WALL_TOP - (HALF_W - abs(x)) * ROOF_SLOPE


def roof_top_y(x: float) -> float:
    return gable_y(x) - ROOF_THICK


def house_model() -> Model:
    w, f, top, ground = HALF_W, FRONT_Z, WALL_TOP, GROUND
    ridge = gable_y(0.0)
    ex, ez = w + OVERHANG_X, f + OVERHANG_Z  # eave and front end of the roof
    front_ref, side_ref, above = (0.0, 0.0), (90.0, 0.0), (45.0, -30.0)

    # corners clockwise as seen from outside (y down): the front wall seen from +z, the side from −x
    wall_front = face_stroke("wall_front", "front wall", [(-w, ground, f), (-w, top, f), (0, ridge, f), (w, top, f),
                                                          (w, ground, f)], Style(WALL, INK, 3.0), front_ref)
    wall_side = face_stroke("wall_side", "side wall", [(-w, ground, -f), (-w, top, -f), (-w, top, f),
                                                       (-w, ground, f)], Style(WALL_SHADE, INK, 3.0), side_ref,
                            inset=SLIVER_INSET_PX)

    def opening(sid: str, name: str, x0: float, x1: float, y0: float, y1: float, style: Style,
                on: str) -> Stroke:
        if on == "front":
            z = f + 0.5
            c = [(x0, y1, z), (x0, y0, z), (x1, y0, z), (x1, y1, z)]
            return face_stroke(sid, name, c, style, front_ref, same_depth_as="wall_front")
        x = -w - 0.5  # x0..x1 are z here, back to front
        c = [(x, y1, x0), (x, y0, x0), (x, y0, x1), (x, y1, x1)]
        # on the side wall, under the front wall where it stands edge-on beside it (the view from the front)
        return face_stroke(sid, name, c, style, side_ref, inset=SLIVER_INSET_PX, same_depth_as="wall_side")

    door = opening("door", "door", -22, 22, 30, ground, Style(DOOR, INK, 3.0), "front")
    win_l = opening("window_l", "window (left)", -82, -44, 14, 56, Style(GLASS, INK, 3.0), "front")
    win_r = opening("window_r", "window (right)", 44, 82, 14, 56, Style(GLASS, INK, 3.0), "front")
    win_s = opening("window_side", "side window", -40, 10, 12, 58, Style(GLASS, INK, 3.0), "side")

    # roof slopes: their top surfaces, seen from above and from their own side
    ry = roof_top_y
    roof_left = face_stroke("roof_left", "roof (left slope)",
                            [(-ex, ry(-ex), ez), (-ex, ry(-ex), -ez), (0, ry(0), -ez), (0, ry(0), ez)],
                            Style(ROOF, INK, 3.0), above, inset=SLIVER_INSET_PX)
    roof_right = face_stroke("roof_right", "roof (right slope)",
                             [(0, ry(0), ez), (0, ry(0), -ez), (ex, ry(ex), -ez), (ex, ry(ex), ez)],
                             Style(ROOF_SHADE, INK, 3.0), (0.0, -30.0), inset=SLIVER_INSET_PX,
                             visibility=(VisibilityRule(False, turned_away(ROOF_SLOPE, +1)),))
    # the roof's front end: a chevron the slab's thickness deep, in the plane z = ez
    roof_edge = face_stroke("roof_edge", "roof edge",
                            [(-ex, gable_y(-ex), ez), (-ex, ry(-ex), ez), (0, ry(0), ez), (ex, ry(ex), ez),
                             (ex, gable_y(ex), ez), (0, ridge, ez)],
                            Style(ROOF_EDGE, INK, 3.0), front_ref)

    # the chimney: a box on the left slope, cut at the roof's surface
    cx0, cx1, cz0, cz1, c_top = -72.0, -46.0, -52.0, -26.0, -122.0

    def chimney_corner(sx: int, sy: int, sz: int) -> tuple[float, float, float]:
        x = cx0 if sx < 0 else cx1
        z = cz0 if sz < 0 else cz1
        return (x, c_top if sy < 0 else ry(x) + 4.0, z)

    chimney = Stroke("chimney", tuple(KeyDrawing(v[0], v[1], bezier_polygon(box_silhouette(chimney_corner, v)))
                                      for v in VIEWS),
                     name="chimney", style=Style(BRICK, INK, 3.0), curve="bezier",
                     derive=DeriveSwitches(reverse=False, poles=False, symmetric=False), same_depth_as="roof_left")

    everywhere = Region(np.array([[-180.0, -90.0], [180.0, -90.0], [180.0, 90.0], [-180.0, 90.0]]))
    constraints = tuple(OverlapConstraint(above, below, everywhere, f"{above}-over-{below}")
                        for above in ("roof_left", "roof_right", "roof_edge") for below in ("wall_front", "wall_side"))
    strokes = (wall_side, wall_front, door, win_l, win_r, win_s, roof_right, roof_left, chimney, roof_edge)
    # the walls and what is on them share one anchor, so that their corners meet in every view between keys
    # (and the roof's parts theirs): in model order, which is the order for every view of the range
    walls = Group("walls", ("wall_side", "window_side", "wall_front", "door", "window_l", "window_r"), name="walls")
    roof = Group("roof", ("roof_right", "roof_left", "chimney", "roof_edge"), name="roof")
    # Di Fiore's interpolation: the (up to) four surrounding extreme frames, blended linearly along each axis
    return Model(strokes, groups=(walls, roof), canvas=Canvas(400, 360, "#d6ecf7"), shape_blend="linear",
                 constraints=constraints, view_interpolation="grid",
                 metadata=Metadata(
                     name="house", author="twofold project", license="CC0-1.0",
                     description=("A cartoon house after Di Fiore et al. (2001), Fig. 5: gable wall with door and "
                                  "two windows, side wall with a window, roof and chimney. Key views at yaw 0, 45 "
                                  "and 90 and pitch 0 and -30 (from above); seen well from yaw 0..90, pitch "
                                  "-30..0. Made by tools/make_house.py.")))


def preview(model: Model, out: Path) -> list[Path]:
    from twofold.render.sheet import write_contact_sheet

    out.mkdir(parents=True, exist_ok=True)
    written = []
    rows = {"keys": list(VIEWS),
            "sweep-p0": [(y, 0.0) for y in range(0, 91, 15)],
            "sweep-p-15": [(y, -15.0) for y in range(0, 91, 15)],
            "sweep-p-30": [(y, -30.0) for y in range(0, 91, 15)]}
    for row, views in rows.items():
        frames = [model.pose(yaw=y, pitch=p) for y, p in views]
        sheet = out / f"house_{row}.png"
        write_contact_sheet(frames, sheet, columns=len(views), cell_size=220)
        written.append(sheet)
    return written


def main(argv: list[str] | None = None) -> int:
    from authoring import run

    return run(argv, __doc__.splitlines()[0], house_model, OUT, ROOT, lambda m: f"house: {len(m.strokes)} strokes",
               None, preview, "also render contact sheets of views into this folder")


if __name__ == "__main__":
    sys.exit(main())
