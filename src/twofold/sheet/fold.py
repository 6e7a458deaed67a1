"""Folding a double-sided sheet (Yeh et al. §4.3): the sheet as layered pieces, each fold turning some over.

A folded sheet is a stack of *pieces*. A piece is a region of the flat sheet (a polygon in sheet
coordinates), the affine map that places it on the screen, the side it shows (front or back) and its
layer. The unfolded sheet is one piece: the silhouette, the identity, the front, layer 0.

A fold by a line turns over the part of the picture on one side of the line: the connected region,
holding the user's ``part`` point, of the pieces' screen regions (within the region of interest, if
one is given) on that side. Every piece is cut along the region's border (the fold line, or the
region of interest); the part inside turns about the line by the fold angle θ. Turning a flat piece
by θ about a line in the picture plane and looking at it orthographically is the affine map
``p ↦ p − (1 − cos θ)·d(p)·n`` (d the distance from the line, n the line's normal toward the part):
at 180° the mirror image about the line, at 90° the piece seen edge-on (nothing drawn). Past 90° the
piece shows its other side. Forward folds lay the turned pieces over everything, backward folds under
everything: the local layering of Fig. 9c; a stack keeps its order while it lifts and lands in reverse
order once it has turned past edge-on.

The crease refinement (Fig. 10) replaces the straight crease P1–P2 of the turned part by a cubic
Bézier whose control points leave P1 and P2 at ``theta_deg`` to P1–P2, ``length`` long (default
|P1P2|/2), bulging away from the turned part, so that the fold looks rounded. It is applied as handle
constraints through the shape manipulation engine (`twofold.sheet.arap`): the turned part is meshed
in the picture, its vertices on the crease are moved onto the curve, its vertices farther than half the
crease's length from it are held, and the rest follows as rigidly as possible; the enlarged area is
covered by the turned part, i.e. filled from the side it shows (the back, for a forward fold). The bulge
grows with (1 − cos θ)/2, so a flat sheet has a straight crease.

A later fold acts on the pieces as they lie, refinement aside: a piece that a later fold turns over
again loses its earlier crease refinement (the pieces it leaves in place keep theirs).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray

from twofold.errors import SheetError
from twofold.sheet.mesh import SheetMesh, barycentric_sum, triangulate

FRONT, BACK = 0, 1
#: a turned piece closer than this to edge-on (|cos θ|) is not drawn: it has no area on the screen
EDGE_ON = 1e-6
#: mesh edge of the crease refinement's warp, as a fraction of the crease's length
WARP_STEP = 1.0 / 24.0


@dataclass(frozen=True, eq=False)
class Warp:
    """A piecewise-linear map of the plane: ``mesh``'s vertices moved to ``after`` (N, 2)."""

    mesh: SheetMesh
    after: NDArray[np.float64]

    def apply(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """``points`` (P, 2) moved by the warp; points outside its mesh stay where they are."""
        tri, bary = self.mesh.locate(points)
        out = np.array(points, dtype=np.float64)
        inside = np.flatnonzero(tri >= 0)
        if len(inside):
            corners = np.take(self.mesh.triangles, np.take(tri, inside), axis=0)
            out[inside] = barycentric_sum(np.take(bary, inside, axis=0), corners, self.after)
        return out


@dataclass(frozen=True, eq=False)
class Piece:
    """A region of the flat sheet placed on the screen: ``matrix`` (3, 3) maps sheet to screen."""

    region: shapely.Geometry
    matrix: NDArray[np.float64]
    side: int = FRONT
    layer: float = 0.0
    #: the crease refinement of the fold that turned the piece, applied where the piece lay before that
    #: fold: screen = fold map ∘ warp ∘ ``warp_pre`` (the piece's map before the fold)
    warp: Warp | None = None
    warp_pre: NDArray[np.float64] | None = None

    @property
    def edge_on(self) -> bool:
        return abs(float(np.linalg.det(self.matrix[:2, :2]))) < EDGE_ON

    def screen_region(self) -> shapely.Geometry:
        """The region where the piece lies on the screen (before any crease warp)."""
        return _affine(self.region, self.matrix)

    def place(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Sheet points (P, 2) of this piece where the screen shows them, warp included."""
        if self.warp is None or self.warp_pre is None:
            m = self.matrix
            return points @ m[:2, :2].T + m[:2, 2]
        pre = self.warp_pre
        post = self.matrix @ np.linalg.inv(pre)
        q = self.warp.apply(points @ pre[:2, :2].T + pre[:2, 2])
        return q @ post[:2, :2].T + post[:2, 2]


def _affine(geom: shapely.Geometry, m: NDArray[np.float64]) -> shapely.Geometry:
    from shapely import affinity

    return affinity.affine_transform(geom, [m[0, 0], m[0, 1], m[1, 0], m[1, 1], m[0, 2], m[1, 2]])


def flat_sheet(silhouette: shapely.Geometry) -> list[Piece]:
    """The unfolded sheet: one piece, the front, where it is drawn."""
    return [Piece(silhouette, np.eye(3), FRONT, 0.0)]


def fold_matrix(p0: ArrayLike, p1: ArrayLike, toward: ArrayLike, angle_deg: float) -> NDArray[np.float64]:
    """The affine map (3, 3) of a fold by ``angle_deg`` about the line p0–p1, of the side holding ``toward``.

    ``p ↦ p − (1 − cos θ)·d(p)·n``: n the unit normal of the line pointing to ``toward``, d(p) = (p − p0)·n.
    """
    a, b, t = (np.asarray(v, dtype=np.float64) for v in (p0, p1, toward))
    u = b - a
    length = float(np.hypot(*u))
    if length < 1e-12:
        raise SheetError("a fold line needs two distinct points")
    n = np.array([-u[1], u[0]]) / length
    if float((t - a) @ n) < 0:
        n = -n
    k = 1.0 - math.cos(math.radians(angle_deg))
    lin = np.eye(2) - k * np.outer(n, n)
    out = np.eye(3)
    out[:2, :2] = lin
    out[:2, 2] = k * float(a @ n) * n
    return out


def _half_plane(p0: NDArray[np.float64], p1: NDArray[np.float64], toward: NDArray[np.float64],
                reach: float) -> shapely.Polygon:
    u = (p1 - p0) / float(np.hypot(*(p1 - p0)))
    n = np.array([-u[1], u[0]])
    if float((toward - p0) @ n) < 0:
        n = -n
    c = p0 - u * reach
    d = p0 + u * reach
    return shapely.Polygon([c, d, d + n * reach, c + n * reach])


def _component(zone: shapely.Geometry, point: NDArray[np.float64]) -> shapely.Geometry:
    """The polygon of ``zone`` holding ``point`` (or nearest to it)."""
    parts = list(getattr(zone, "geoms", [zone]))
    parts = [g for g in parts if g.geom_type == "Polygon" and g.area > 0]
    if not parts:
        return shapely.Polygon()
    pt = shapely.Point(point)
    return min(parts, key=lambda g: g.distance(pt))


@dataclass(frozen=True)
class FoldResult:
    """The pieces after a fold, and the crease P1–P2 on the screen (None when the line only grazes)."""

    pieces: list[Piece]
    crease: tuple[NDArray[np.float64], NDArray[np.float64]] | None


def fold_pieces(pieces: list[Piece], p0: ArrayLike, p1: ArrayLike, part: ArrayLike, angle_deg: float,
                direction: str = "forward", roi: shapely.Geometry | None = None,
                refine: tuple[float, float | None] | None = (45.0, None), where: str = "fold",
                cache: dict[object, object] | None = None) -> FoldResult:
    """Fold the part of the picture holding ``part`` over the line p0–p1 by ``angle_deg`` (0..180).

    The line, the part point and the region of interest are in screen coordinates of the pieces as they
    lie. ``refine``: (theta_deg, length or None) of the crease's Bézier, or None for a straight crease.
    ``cache``: a dict the caller keeps between frames, holding the factorised refinement of each turned
    region (its mesh and solver depend on the region and crease, not on the angle).
    Raises `SheetError` (naming ``where``) when the line misses the shape or the part is on the line.
    """
    a, b, t = (np.asarray(v, dtype=np.float64).reshape(2) for v in (p0, p1, part))
    if float(np.hypot(*(b - a))) < 1e-9:
        raise SheetError(f"{where}: the fold line's two points coincide at ({a[0]:g}, {a[1]:g})")
    u = (b - a) / float(np.hypot(*(b - a)))
    if abs(float((t - a) @ np.array([-u[1], u[0]]))) < 1e-9:
        raise SheetError(f"{where}: the part to fold, ({t[0]:g}, {t[1]:g}), lies on the fold line; "
                         "give a point on the side that turns over")
    if not 0.0 <= angle_deg <= 180.0:
        raise SheetError(f"{where}: the fold angle must lie in 0..180°, got {angle_deg:g}")
    if direction not in ("forward", "backward"):
        raise SheetError(f"{where}: direction must be forward or backward, got {direction!r}")
    shown = [p for p in pieces if not p.edge_on]
    screen = shapely.union_all([p.screen_region() for p in shown])
    if screen.is_empty:
        raise SheetError(f"{where}: nothing of the sheet is left to fold")
    minx, miny, maxx, maxy = screen.bounds
    reach = 4.0 * (max(maxx - minx, maxy - miny) + float(np.abs(np.r_[a, b, t]).max()) + 1.0)
    line = shapely.LineString([a - u * reach, a + u * reach])
    area = screen if roi is None else screen.intersection(roi)
    if not area.intersects(line) or area.intersection(line).length <= 1e-9:
        raise SheetError(f"{where}: the fold line through ({a[0]:g}, {a[1]:g}) and ({b[0]:g}, {b[1]:g}) misses "
                         f"the {'region of interest of the ' if roi is not None else ''}shape "
                         f"(it spans x {minx:.4g}..{maxx:.4g}, y {miny:.4g}..{maxy:.4g})")
    zone = _component(area.intersection(_half_plane(a, b, t, reach)), t)
    if zone.is_empty:
        raise SheetError(f"{where}: nothing of the shape lies on the side of the fold line where the part "
                         f"({t[0]:g}, {t[1]:g}) is")
    m = fold_matrix(a, b, t, angle_deg)
    turned_side = math.cos(math.radians(angle_deg)) < 0.0
    kept: list[Piece] = []
    flaps: list[Piece] = []
    for p in pieces:
        if p.edge_on:
            kept.append(p)
            continue
        s = p.screen_region()
        inside = s.intersection(zone)
        if inside.is_empty or inside.area <= 1e-9:
            kept.append(p)
            continue
        inv = np.asarray(np.linalg.inv(p.matrix), dtype=np.float64)
        outside = s.difference(zone)
        if not outside.is_empty and outside.area > 1e-9:
            kept.append(replace(p, region=_affine(outside, inv)))
        # a piece turned again loses its earlier crease refinement; this fold's is set below
        flaps.append(Piece(_affine(inside, inv), m @ p.matrix, (1 - p.side) if turned_side else p.side, p.layer,
                           None, p.matrix))
    if flaps:
        layers = [p.layer for p in pieces]
        lo, hi = min(p.layer for p in flaps), max(p.layer for p in flaps)
        # the turned stack lifts over (forward) or under (backward) the rest; once past edge-on it has
        # turned over, and its layers land in reverse order
        if direction == "forward":
            flaps = [replace(p, layer=max(layers) + 1.0 + ((hi - p.layer) if turned_side else (p.layer - lo)))
                     for p in flaps]
        else:
            flaps = [replace(p, layer=min(layers) - 1.0 - ((p.layer - lo) if turned_side else (hi - p.layer)))
                     for p in flaps]
    crease = _crease(zone, line)
    if refine is not None and crease is not None and flaps and not flaps[0].edge_on:
        warp = _crease_warp(zone, crease, t, angle_deg, refine, cache)
        if warp is not None:
            flaps = [replace(p, warp=warp) for p in flaps]
    return FoldResult(kept + flaps, crease)


def _crease(zone: shapely.Geometry, line: shapely.LineString) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """The longest stretch of the fold line along the turned region's border: P1, P2."""
    seg = zone.boundary.intersection(line.buffer(1e-7, cap_style="flat"))
    pieces = [g for g in getattr(seg, "geoms", [seg]) if g.geom_type == "LineString" and g.length > 1e-9]
    if not pieces:
        return None
    best = max(pieces, key=lambda g: g.length)
    xy = np.asarray(best.coords, dtype=np.float64)
    return xy[0], xy[-1]


def bezier_crease(p1: NDArray[np.float64], p2: NDArray[np.float64], bulge: NDArray[np.float64],
                  theta_deg: float, length: float) -> NDArray[np.float64]:
    """The control polygon (4, 2) of the crease curve: P1, C1, C2, P2, the controls toward ``bulge``."""
    u = (p2 - p1) / float(np.hypot(*(p2 - p1)))
    th = math.radians(theta_deg)
    c1 = p1 + length * (math.cos(th) * u + math.sin(th) * bulge)
    c2 = p2 + length * (-math.cos(th) * u + math.sin(th) * bulge)
    return np.stack([p1, c1, c2, p2])


def _bezier_at(ctrl: NDArray[np.float64], s: NDArray[np.float64]) -> NDArray[np.float64]:
    s = s[:, None]
    return ((1 - s) ** 3 * ctrl[0] + 3 * (1 - s) ** 2 * s * ctrl[1] + 3 * (1 - s) * s**2 * ctrl[2]
            + s**3 * ctrl[3])


def _crease_warp(zone: shapely.Geometry, crease: tuple[NDArray[np.float64], NDArray[np.float64]],
                 part: NDArray[np.float64], angle_deg: float, refine: tuple[float, float | None],
                 cache: dict[object, object] | None) -> Warp | None:
    """The ARAP warp of the turned region, where it lay before the fold, that bends its crease.

    The region is meshed and the solver factorised once per region and crease (kept in ``cache``); the
    crease's vertices go onto the Bézier, which bulges out of the region (toward the part that stays),
    the vertices farther than half the crease's length from it are held. The fold map then carries the
    bulge to the far side of the crease, away from the turned part, and (1 − cos θ)/2 grows it.
    """
    from twofold.sheet.arap import ArapSolver

    grow = (1.0 - math.cos(math.radians(angle_deg))) / 2.0
    p1, p2 = crease
    span = float(np.hypot(*(p2 - p1)))
    if grow <= 1e-9 or span <= 1e-9:
        return None
    theta_deg, length = refine
    length = span / 2.0 if length is None else float(length)
    key = (zone.wkb, p1.tobytes(), p2.tobytes())
    hit = cache.get(key) if cache is not None else None
    if hit is None:
        mesh = triangulate(zone, span * WARP_STEP, span * WARP_STEP * 4.0)
        u = (p2 - p1) / span
        n = np.array([-u[1], u[0]])
        into = n if float((part - p1) @ n) > 0 else -n  # toward the turned region
        v = mesh.vertices
        along = (v - p1) @ u / span
        off = np.abs((v - p1) @ n)
        on_crease = (off < 1e-6 * span + 1e-9) & (along > -1e-9) & (along < 1.0 + 1e-9)
        held = off > 0.5 * span
        handles = np.flatnonzero(on_crease | held)
        solver = ArapSolver(v, mesh.triangles, handles) if on_crease.sum() >= 2 and held.sum() >= 1 else None
        hit = _CreaseSolver(mesh, solver, handles, on_crease[handles], np.clip(along[handles], 0.0, 1.0), -into)
        if cache is not None:
            cache[key] = hit
    assert isinstance(hit, _CreaseSolver)
    if hit.solver is None:
        return None
    ctrl = bezier_crease(p1, p2, hit.bulge, theta_deg, length * grow)
    targets = hit.mesh.vertices[hit.handles].copy()
    targets[hit.on_crease] = _bezier_at(ctrl, hit.along[hit.on_crease])
    return Warp(hit.mesh, hit.solver.solve(targets))  # type: ignore[attr-defined]


@dataclass(frozen=True, eq=False)
class _CreaseSolver:
    """A turned region's refinement, factorised: its mesh, the solver, which handles are on the crease."""

    mesh: SheetMesh
    solver: object
    handles: NDArray[np.intp]
    on_crease: NDArray[np.bool_]
    along: NDArray[np.float64]
    bulge: NDArray[np.float64]


def _boundary_params(ring: shapely.LineString, p0: NDArray[np.float64], p1: NDArray[np.float64],
                     reach: float) -> tuple[float, float] | None:
    """Where the line p0–p1 (extended) first and last meets ``ring``: arc-length parameters along it."""
    u = (p1 - p0) / float(np.hypot(*(p1 - p0)))
    line = shapely.LineString([p0 - u * reach, p0 + u * reach])
    pts = shapely.get_coordinates(ring.intersection(line))
    if len(pts) < 2:
        return None
    along = (pts - p0) @ u
    first, last = pts[int(np.argmin(along))], pts[int(np.argmax(along))]
    return float(ring.project(shapely.Point(first))), float(ring.project(shapely.Point(last)))


def fold_line_at(keys: list[tuple[float, NDArray[np.float64]]], time: float,
                 region: shapely.Geometry | Callable[[], shapely.Geometry],
                 where: str = "fold") -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The fold line at ``time`` from keyed lines (time, (2, 2)), in-betweens moved along ``region``'s border.

    As in Yeh et al. Fig. 11, a key line is taken where it crosses the border of the region it folds
    (its two outermost crossings); between two keys each end slides along the border, the shorter way
    round, and the in-between line joins the two. Before the first key and after the last the line holds.
    ``region`` may be a function that gives it: it is then made only for an in-between line.
    """
    keys = sorted(keys, key=lambda k: k[0])
    if len(keys) == 1 or time <= keys[0][0]:
        line = keys[0][1]
        return line[0], line[1]
    if time >= keys[-1][0]:
        line = keys[-1][1]
        return line[0], line[1]
    k = int(np.searchsorted([t for t, _ in keys], time, side="right")) - 1
    (t0, l0), (t1, l1) = keys[k], keys[k + 1]
    f = (time - t0) / (t1 - t0)
    poly = _component(region() if callable(region) else region, (l0[0] + l0[1]) / 2.0)
    if poly.is_empty:
        raise SheetError(f"{where}: nothing of the shape is left to fold along")
    ring = shapely.LineString(poly.exterior.coords)
    minx, miny, maxx, maxy = poly.bounds
    reach = 4.0 * (max(maxx - minx, maxy - miny) + float(np.abs(np.r_[l0.ravel(), l1.ravel()]).max()) + 1.0)
    a = _boundary_params(ring, l0[0], l0[1], reach)
    b = _boundary_params(ring, l1[0], l1[1], reach)
    for params, t, line in ((a, t0, l0), (b, t1, l1)):
        if params is None:
            raise SheetError(f"{where}: the fold line keyed at time {t:g}, through ({line[0][0]:g}, {line[0][1]:g}) "
                             f"and ({line[1][0]:g}, {line[1][1]:g}), misses the shape")
    assert a is not None and b is not None
    total = ring.length

    def toward(s: float, e: float) -> float:
        d = (e - s) % total
        return d if d <= total / 2 else d - total

    straight = abs(toward(a[0], b[0])) + abs(toward(a[1], b[1]))
    crossed = abs(toward(a[0], b[1])) + abs(toward(a[1], b[0]))
    ends = (b[0], b[1]) if straight <= crossed else (b[1], b[0])
    out = []
    for s, e in zip(a, ends, strict=True):
        q = ring.interpolate((s + f * toward(s, e)) % total)
        out.append(np.array([q.x, q.y]))
    if float(np.hypot(*(out[1] - out[0]))) < 1e-9:
        raise SheetError(f"{where}: at time {time:g} the in-between fold line shrinks to a point")
    return out[0], out[1]
