"""A double-sided sheet posed at a time: its art rolled, twisted, folded or dragged, as a `Frame`.

`SheetEvaluator` reads the two SVGs once (the back laid on the front's side, fitted to its outline),
meshes the silhouette (and each region of interest) once, and prepares each operation: the harmonic
parameterisation and the art carried into the packed strip for a roll, the factorised manipulation
engine for handles. `frame(time)` then samples the keyframes and builds the picture:

- **roll**: the strip seen through the sliding window, mapped back through the region's mesh (posed by
  the handles, if any); the rest of the sheet shows its front;
- **twist**: the strip between the two lines, band by band: each band shows its side's art at full width
  squeezed between its two curves (`twofold.sheet.twist`); art is mapped point by point, after splitting
  long segments, so that straight edges bend with the curves. The strip's cross-section is the
  silhouette's own at each x (the parameterisation for non-rectangular shapes), so a tapering leaf stays
  tapered; past the lines' ends the sheet keeps the twist's state at that end (turned rigidly with it),
  so that a twist ending inside the sheet still animates smoothly;
- **folds**: the pieces of `twofold.sheet.fold`, each fold's line keyed along the border of what it
  folds (Fig. 11), pieces painted by layer, each showing its side's art clipped to its region;
- **handles**: the mesh posed as rigidly as possible with the handles at their keyed positions, the art
  mapped through it.

Operations combine as follows: handles may follow a roll; folds may follow folds. Anything else raises
a `SheetError` that says the combination is not supported yet.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
from numpy.typing import NDArray

from twofold.errors import SheetError
from twofold.evaluate.curves import polyline_to_bezier, straight_cubics
from twofold.frame import Drawable, Frame, derived
from twofold.model.core import Style
from twofold.sheet.art import Art, ArtNode, fit_back_to_front, mirrored, read_art
from twofold.sheet.clip import (
    PlacedArt,
    RollingArt,
    clip_tree,
    densify,
    place_drawables,
    stroke_half_width,
    to_drawables,
)
from twofold.sheet.fold import BACK, FRONT, Piece, flat_sheet, fold_line_at, fold_pieces
from twofold.sheet.mesh import SheetMesh, ranges, triangulate
from twofold.sheet.model import ArtSource, Fold, Handles, Roll, Sheet, Twist

if TYPE_CHECKING:
    from twofold.scene.keyframes import Track, TrackCurve
    from twofold.sheet.twist import BandPolygon

#: boundary mesh step when the sheet gives none, as a fraction of the silhouette's perimeter
DEFAULT_STEP_FRACTION = 1.0 / 100.0
#: the longest art segment before it is split for a curved map, in pixels
MAX_SEGMENT_PX = 4.0
#: how far a straight piece of art may stand off the twist's curves (pixels): sets how finely it is split
TWIST_SAG_PX = 0.2
#: samples along x of the silhouette's cross-section in a twist
SECTION_SAMPLES = 257
#: strips across a twisted band that draw its shading
TWIST_SHADES = 6
_SHADE_EDGES = np.linspace(0.0, 1.0, TWIST_SHADES + 1)


def _read_side(source: ArtSource, base: str, side: str) -> Art:
    if source.text is not None:
        return read_art(source.text.encode("utf-8"))
    assert source.path is not None
    path = Path(source.path)
    return read_art(path if path.is_absolute() else Path(base) / path)




class SheetEvaluator:
    """A sheet compiled for posing at any time; build once, call `frame`."""

    def __init__(self, sheet: Sheet) -> None:
        self.sheet = sheet
        self.front = _read_side(sheet.front, sheet.base, "front")
        back = _read_side(sheet.back, sheet.base, "back")
        self.back, fitted = fit_back_to_front(self.front, mirrored(back))
        self.warnings: list[str] = [*self.front.warnings, *back.warnings, *fitted]
        self.silhouette = self.front.silhouette
        out = sheet.output
        self.width = float(out.width) if out.width is not None else float(self.front.width)
        self.height = float(out.height) if out.height is not None else float(self.front.height)
        kinds = [type(op).__name__.lower() for op in sheet.operations]
        self._check_program(kinds)
        self.ops = sheet.operations
        self._mesh: SheetMesh | None = None
        self._roll: tuple[Roll, RollingArt, SheetMesh, shapely.Geometry] | None = None
        self._handles: tuple[Handles, object, NDArray[np.intp]] | None = None
        self._twist: _TwistPlan | None = None
        # computed state of folds, kept between frames: factorised crease refinements, split art
        self._crease_cache: dict[object, object] = {}
        self._dense_art: dict[int, ArtNode] = {}
        self._curves: dict[int, tuple[Track, TrackCurve]] = {}
        self._pad = max(stroke_half_width(self.front.root), stroke_half_width(self.back.root))
        for i, op in enumerate(self.ops):
            where = f"operations/{i} ({type(op).__name__.lower()}{' ' + repr(op.id) if op.id else ''})"
            if isinstance(op, Roll):
                self._roll = self._prepare_roll(op, where)
            elif isinstance(op, Handles):
                self._handles = self._prepare_handles(op, where)
            elif isinstance(op, Twist):
                self._twist = _TwistPlan(op, self.silhouette, self.front, self.back, where)

    # ------------------------------------------------------------------------------------ preparing

    @staticmethod
    def _check_program(kinds: list[str]) -> None:
        folds = [k for k in kinds if k == "fold"]
        ok = (kinds in ([], ["roll"], ["twist"], ["handles"], ["roll", "handles"])
              or (folds and len(folds) == len(kinds)))
        if not ok:
            raise SheetError(f"operations {' → '.join(kinds)}: this combination is not supported yet "
                             "(supported: one roll, optionally followed by handles; one twist; handles alone; "
                             "any number of folds)")

    def _steps(self, region: shapely.Geometry) -> tuple[float, float | None]:
        m = self.sheet.mesh
        step = m.boundary_step if m.boundary_step is not None else region.length * DEFAULT_STEP_FRACTION
        return float(step), m.interior_step

    @property
    def mesh(self) -> SheetMesh:
        """The boundary-aware triangulation of the whole silhouette (built on first use)."""
        if self._mesh is None:
            self._mesh = triangulate(self.silhouette, *self._steps(self.silhouette))
        return self._mesh

    def _prepare_roll(self, op: Roll, where: str) -> tuple[Roll, RollingArt, SheetMesh, shapely.Geometry]:
        from twofold.sheet.harmonic import rectangle_map, snap_to_boundary

        region = self.silhouette
        if op.roi is not None:
            roi = shapely.Polygon(op.roi)
            if not roi.is_valid or roi.area <= 0:
                raise SheetError(f"{where}: the region of interest is not a simple polygon with an area")
            region = _largest(region.intersection(roi))
            if region.is_empty:
                raise SheetError(f"{where}: the region of interest does not overlap the shape")
        mesh = self.mesh if op.roi is None else triangulate(region, *self._steps(region))
        corners, dist = snap_to_boundary(mesh, op.corners)
        step = self._steps(region)[0]
        for name, d, p in zip("acbd", dist, op.corners, strict=True):
            if d > 2.0 * step:
                self.warnings.append(f"{where}: corner {name} at ({p[0]:g}, {p[1]:g}) is {d:.3g} px from the "
                                     "silhouette; it was moved onto it")
        uv_front = rectangle_map(mesh, corners, (0.0, 0.0, 0.5, 1.0))
        # the back continues the strip round the far edge (cd): the back's part behind that edge comes in
        # first, so at the full amount the back shows as drawn, as a card turned over does
        uv_back = np.stack([1.0 - uv_front[:, 0], uv_front[:, 1]], axis=1)
        front = clip_tree(self.front.root, region)
        back = clip_tree(self.back.root, region)
        if front is None:
            raise SheetError(f"{where}: the front has no art inside the region that rolls")
        rolling = RollingArt(front, back, mesh.vertices, uv_front, uv_back, mesh.triangles)
        rest = self.silhouette.difference(region) if op.roi is not None else shapely.Polygon()
        return op, rolling, mesh, rest

    def _prepare_handles(self, op: Handles, where: str) -> tuple[Handles, object, NDArray[np.intp]]:
        from twofold.sheet.arap import ArapSolver

        mesh = self._roll[2] if self._roll is not None else self.mesh
        d2 = ((op.points[:, None, :] - mesh.vertices[None, :, :]) ** 2).sum(axis=2)
        nearest = np.argmin(d2, axis=1)
        if len(set(nearest.tolist())) < len(nearest):
            raise SheetError(f"{where}: two handles fall on one mesh vertex; move them apart or make the mesh finer")
        far = np.sqrt(d2[np.arange(len(nearest)), nearest])
        for k, d in enumerate(far):
            if d > 2.0 * self._steps(self.silhouette)[0]:
                self.warnings.append(f"{where}: handle {k} at ({op.points[k][0]:g}, {op.points[k][1]:g}) is "
                                     f"{d:.3g} px from the sheet; it holds the nearest point of it")
        return op, ArapSolver(mesh.vertices, mesh.triangles, nearest), nearest

    # ------------------------------------------------------------------------------------ posing

    def _value(self, track: Track, time: float) -> NDArray[np.float64]:
        """A keyframed value at ``time``; each track is compiled once, on first use."""
        from twofold.scene.keyframes import TrackCurve

        curve = self._curves.get(id(track))
        if curve is None or curve[0] is not track:
            curve = self._curves[id(track)] = (track, TrackCurve(track))
        return curve[1].sample(np.array([time]))[0]

    @property
    def duration(self) -> float:
        """Seconds: the sheet's own, else its last key (at least 1)."""
        if self.sheet.duration is not None:
            return float(self.sheet.duration)
        last = 0.0
        for op in self.ops:
            tracks = [getattr(op, n) for n in ("amount", "angle", "positions") if hasattr(op, n)]
            for t in tracks:
                last = max(last, max(k.time for k in t.keys))
            if isinstance(op, Fold):
                last = max(last, max(k.time for k in op.line))
        return max(last, 1.0)

    def frame(self, time: float = 0.0) -> Frame:
        """The sheet at ``time`` (seconds) as a frame: drawables back to front, in the output's size."""
        if not math.isfinite(time):
            raise SheetError(f"time must be a finite number, got {time!r}")
        # every point is placed now; the drawable objects are made when a renderer first reads them
        if self._twist is not None:
            build = self._twist.frame(float(self._value(self._twist.op.amount, time)[0]))
        else:
            if self._roll is not None:
                placed = self._rolled(time)
            elif self._handles is not None:
                placed = self._dragged(time)
            else:
                placed = self._folded(time)

            def build() -> tuple[Drawable, ...]:
                return tuple(d for p in placed for d in p.drawables())
        return Frame(self.width, self.height, self.sheet.output.background, None, time=time,
                     warnings=tuple(self.warnings), _lazy=build)

    def _handle_positions(self, time: float) -> NDArray[np.float64] | None:
        if self._handles is None:
            return None
        op, solver, nearest = self._handles
        xy = self._value(op.positions, time).reshape(-1, 2)
        return solver.solve(xy)  # type: ignore[attr-defined,no-any-return]

    def _rolled(self, time: float) -> list[PlacedArt]:
        assert self._roll is not None
        op, rolling, mesh, rest = self._roll
        amount = float(np.clip(self._value(op.amount, time)[0], 0.0, 1.0))
        posed = self._handle_positions(time)
        screen = mesh.vertices if posed is None else posed
        out: list[PlacedArt] = []
        if not rest.is_empty:
            flat = clip_tree(self.front.root, rest, stroke_outlines=True)
            placed = None if flat is None else place_drawables(flat, prefix="front/")
            if placed is not None:
                out.append(placed)
        return out + rolling.roll_placed(amount, screen, cylinder=op.cylinder, shading=1.0 if op.shading else 0.0)

    def _dragged(self, time: float) -> list[PlacedArt]:
        from twofold.sheet.clip import MeshLocator

        posed = self._handle_positions(time)
        assert posed is not None
        mesh = self.mesh
        rest = MeshLocator(mesh.vertices, mesh.triangles)
        node = densify(self.front.root, rest.edge_length)
        placed = place_drawables(node, point_map=lambda p: rest.interpolate(p, posed), prefix="front/")
        return [] if placed is None else [placed]

    def _folded(self, time: float) -> list[PlacedArt]:
        pieces = flat_sheet(self.silhouette)
        for i, op in enumerate(self.ops):
            assert isinstance(op, Fold)
            where = f"operations/{i} (fold{' ' + repr(op.id) if op.id else ''})"
            angle = float(np.clip(self._value(op.angle, time)[0], 0.0, 180.0))
            if angle <= 0.0:
                continue
            roi = shapely.Polygon(op.roi) if op.roi is not None else None

            def region(pieces: list[Piece] = pieces, roi: shapely.Geometry | None = roi) -> shapely.Geometry:
                # what the fold's line slides along: the sheet as it lies, within the region of interest
                shown = shapely.union_all([p.screen_region() for p in pieces if not p.edge_on])
                return shown if roi is None else shown.intersection(roi)

            p0, p1 = fold_line_at([(k.time, k.line) for k in op.line], time, region, where)
            refine = None if op.refine is None else (op.refine.theta_deg, op.refine.length)
            pieces = fold_pieces(pieces, p0, p1, op.part, angle, op.direction, roi, refine, where,
                                 self._crease_cache).pieces
        return self._paint(pieces)

    def _dense(self, side: int) -> ArtNode:
        """A side's art with long segments split, for maps that bend it (built on first use)."""
        if side not in self._dense_art:
            self._dense_art[side] = densify((self.front if side == FRONT else self.back).root, MAX_SEGMENT_PX)
        return self._dense_art[side]

    def _paint(self, pieces: list[Piece]) -> list[PlacedArt]:
        out: list[PlacedArt] = []
        for k, p in enumerate(sorted(pieces, key=lambda q: q.layer)):
            if p.edge_on:
                continue
            # strokes that cross a piece's edge are painted as clipped areas, so that none reaches past it
            if p.warp is None:
                clipped = clip_tree((self.front if p.side == FRONT else self.back).root, p.region,
                                    stroke_outlines=True, stroke_pad=self._pad)
            else:
                # a bent piece: long segments split (once per side) so that they follow the bend
                clipped = clip_tree(self._dense(p.side), p.region, max_segment=MAX_SEGMENT_PX, stroke_outlines=True,
                                    stroke_pad=self._pad)
            if clipped is None:
                continue
            prefix = f"piece-{k}/{'front' if p.side == FRONT else 'back'}/"
            identity = p.warp is None and bool(np.array_equal(p.matrix, np.eye(3)))
            placed = place_drawables(clipped, point_map=None if identity else p.place, prefix=prefix)
            if placed is not None:
                out.append(placed)
        return out


def _largest(geom: shapely.Geometry) -> shapely.Geometry:
    parts = [g for g in getattr(geom, "geoms", [geom]) if g.geom_type == "Polygon"]
    return max(parts, key=lambda g: g.area) if parts else shapely.Polygon()


class _TwistPlan:
    """A twist's strip frame: x along the lines, the silhouette's cross-section at each x."""

    def __init__(self, op: Twist, silhouette: shapely.Geometry, front: Art, back: Art, where: str) -> None:
        self.op, self.where = op, where
        self.front, self.back = front, back
        self.pad = max(stroke_half_width(front.root), stroke_half_width(back.root))
        (a0, a1), (b0, b1) = op.lines
        axis = (a1 - a0) + (b1 - b0)
        if float(np.hypot(*axis)) < 1e-9:
            raise SheetError(f"{where}: the two lines run opposite ways; draw both in the same direction")
        self.ex = axis / float(np.hypot(*axis))
        self.ey = np.array([-self.ex[1], self.ex[0]])
        # the first line is the strip's y = −1 side
        if float((b0 + b1 - a0 - a1) @ self.ey) < 0:
            self.ey = -self.ey
        ends = np.array([a0, a1, b0, b1]) @ self.ex
        self.x_lo, self.x_hi = float(ends.min()), float(ends.max())
        self.length = self.x_hi - self.x_lo
        if self.length < 1e-9:
            raise SheetError(f"{where}: the twist lines have no length along the strip")
        self.y_a = float(np.mean(np.array([a0, a1]) @ self.ey))
        self.y_b = float(np.mean(np.array([b0, b1]) @ self.ey))
        # the strip runs between the lines across, and along as far as the sheet goes: past the lines'
        # ends the sheet keeps the twist's state at that end (turned rigidly with it), so that the twist
        # animates smoothly even when it ends inside the sheet
        along = shapely.get_coordinates(silhouette) @ self.ex
        self.s_lo, self.s_hi = float(min(along.min(), self.x_lo)) - 1.0, float(max(along.max(), self.x_hi)) + 1.0
        strip = shapely.Polygon([self._to_sheet(self.s_lo, self.y_a), self._to_sheet(self.s_hi, self.y_a),
                                 self._to_sheet(self.s_hi, self.y_b), self._to_sheet(self.s_lo, self.y_b)])
        inside = silhouette.intersection(strip)
        if inside.is_empty:
            raise SheetError(f"{where}: the strip between the two lines does not cross the shape")
        # the silhouette's cross-section inside the strip at sampled x: its own edges, for the parameterisation
        xs = np.linspace(self.s_lo, self.s_hi, SECTION_SAMPLES)
        lo, hi = np.full(len(xs), np.nan), np.full(len(xs), np.nan)
        span = max(abs(self.y_b - self.y_a), 1.0) * 4 + (self.s_hi - self.s_lo)
        for k, x in enumerate(xs):
            cut = shapely.LineString([self._to_sheet(x, self.y_a - span), self._to_sheet(x, self.y_b + span)])
            pts = shapely.get_coordinates(inside.intersection(cut))
            if len(pts):
                across = pts @ self.ey
                lo[k], hi[k] = across.min(), across.max()
        good = np.isfinite(lo)
        self.xs = xs[good]
        self.lo, self.hi = lo[good], hi[good]
        self.strip = strip
        self.inside = inside
        self.outside = silhouette.difference(strip)
        self._shade_styles: dict[float, Style] = {}
        self._prepare()

    def _to_sheet(self, x: float, y: float) -> NDArray[np.float64]:
        return x * self.ex + y * self.ey

    def section(self, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return np.interp(x, self.xs, self.lo), np.interp(x, self.xs, self.hi)

    def _prepare(self) -> None:
        """What every frame shares, made once: the flat part, and each side's art inside the
        strip (long segments split, strokes that leave the strip turned into areas) as drawables."""
        self._flat: list[Drawable] = []
        if not self.outside.is_empty:
            flat = clip_tree(self.front.root, self.outside, stroke_outlines=True)
            if flat is not None:
                self._flat = to_drawables(flat, prefix="flat/")
        # the twist's map is curved: long segments are split once here, not every frame
        step = self.max_segment()
        self._sides = tuple(_Templates(clip_tree(densify(art.root, step), self.strip, max_segment=step,
                                                 stroke_outlines=True, stroke_pad=self.pad), self, side)
                            for side, art in ((FRONT, self.front), (BACK, self.back)))
        # the shading darkens the sheet only: not a notch in its outline, nor past its ends
        self._inside_clip = tuple(np.asarray(r.coords)[:-1] for g in getattr(self.inside, "geoms", [self.inside])
                                  if g.geom_type == "Polygon" for r in (g.exterior, *g.interiors))

    def max_segment(self) -> float:
        """The longest straight piece of art that bends with the twist's curves to within
        `TWIST_SAG_PX`: from the curves' sharpest bend at the largest amount keyed (the bands' edges are
        cosines of the strip's half-height across), within [`MAX_SEGMENT_PX`/2, 4·`MAX_SEGMENT_PX`]."""
        amounts = [float(np.max(np.abs(np.asarray(k.value, dtype=np.float64)))) for k in self.op.amount.keys]
        rate = self.op.alpha * max(amounts, default=1.0) * 1.25 / self.length  # rad per pixel, with a margin
        half = 0.5 * float(np.max(self.hi - self.lo)) if len(self.lo) else 0.0
        bend = half * rate * rate  # 1 / the smallest radius of curvature, per pixel
        if bend <= 0.0:
            return 4.0 * MAX_SEGMENT_PX
        return float(np.clip(math.sqrt(8.0 * TWIST_SAG_PX / bend), 0.5 * MAX_SEGMENT_PX, 4.0 * MAX_SEGMENT_PX))

    def frame(self, amount: float) -> Callable[[], tuple[Drawable, ...]]:
        """The strip twisted by ``amount``: every art point placed now, the drawables made from them when
        the returned function is called (the `Frame`'s lazy drawables).

        The bands of one side follow each other along the strip without overlapping, so each shape of a
        side is placed by the band its left end lies in; a shape that reaches past that band's stretch is
        clipped to the band's outline, and placed again, clipped, by each further band it reaches.
        """
        from twofold.sheet.twist import band_polygons, between_curves, twist_pattern

        pattern = twist_pattern(self.op.alpha, self.op.beta, amount, length=1.0)
        bands = []
        for band in band_polygons(pattern):
            x0 = self.x_lo + band.x[0] * self.length
            x1 = self.x_lo + band.x[-1] * self.length
            if x1 - x0 < 1e-9:
                continue
            # a band alive at either end of the twist goes on past it, as the end's state
            x0 = self.s_lo if band.x[0] <= 1e-9 else x0
            x1 = self.s_hi if band.x[-1] >= 1.0 - 1e-9 else x1
            bands.append((band, x0, x1))
        # each band's shading strips and (last) its outline, the clip of its shapes that reach past it
        outlines = self._band_rings([band for band, _, _ in bands], _SHADE_EDGES)
        rings = [(o[-1],) for o in outlines]
        shades = self._shading([band for band, _, _ in bands], outlines[:, :-1]) if self.op.shading \
            else [[] for _ in bands]

        ey = complex(self.ey[0], self.ey[1])

        def place(side: _Templates, anchors: NDArray[np.intp] | slice, band: NDArray[np.int64]) -> NDArray[np.complex128]:
            # points as complex numbers x + iy: one gather per point instead of two. A side's points are
            # all in bands of its side, so how far across a band each lies is known beforehand
            if pattern.identity:
                y = side.t[anchors]
            else:
                lam = (side.lam if pattern.direction > 0 else side.lam_mirrored)[anchors]
                y = between_curves(pattern, band, pattern.alpha * side.xn[anchors], lam, single=True)
            return side.base[anchors] + (y + 1.0) * side.half_width[anchors] * ey

        # per side: each shape's first band, everything placed by it at once; then the further bands
        plans: list[tuple[Any, ...] | None] = []
        for k, side in enumerate(self._sides):
            mine = [(i, band, x0, x1) for i, (band, x0, x1) in enumerate(bands) if band.side == k]
            if not mine or not side.templates:
                plans.append(None)
                continue
            x0s = np.array([m[2] for m in mine])
            x1s = np.array([m[3] for m in mine])
            first = np.searchsorted(x1s, side.lo)            # the first band that ends past the shape's left
            last = np.searchsorted(x0s, side.hi, side="right") - 1
            shown = (first <= last) & (first < len(mine))
            first_c = np.minimum(first, len(mine) - 1)
            numbers = np.array([m[1].band for m in mine], dtype=np.int64)
            counts = np.diff(side.anchor_starts)
            rows = side.all_rows(place(side, slice(None), np.repeat(numbers[first_c], counts)))
            crossing = shown & ((side.lo < x0s[first_c]) | (side.hi > x1s[first_c]))
            # the further bands of shapes that reach past their first: all placed in one call
            again = np.flatnonzero(crossing & (last > first))
            reps = (last[again] - first[again]).astype(np.intp)
            js = np.repeat(again, reps)
            ms = ranges(first[again] + 1, last[again] + 1)
            extra, again_at = rows[:0], js
            if len(js):
                idx = ranges(side.anchor_starts[js], side.anchor_starts[js + 1])
                n_anchors = side.anchor_starts[js + 1] - side.anchor_starts[js]
                extra = side.some_rows(js, place(side, idx, np.repeat(numbers[ms], n_anchors)))
                again_at = 3 * (np.cumsum(n_anchors) - n_anchors)
            plans.append((side, (rows, extra), np.array([m[0] for m in mine], dtype=np.intp), first_c, shown,
                          crossing, js, ms, again_at))
        flat = self._flat

        def build() -> tuple[Drawable, ...]:
            numbers = [b.band for b, _, _ in bands]
            # each band's drawables come from the side it shows: runs of one side's entries, band by band
            runs: list[list[Drawable]] = [[] for _ in bands]
            for plan in plans:
                if plan is None:
                    continue
                side, sources, band_of, first_c, shown, crossing, js, ms, again_at = plan
                # what each drawable of this side shows: its band, its template, where its points start
                # in ``rows`` (first placement) or ``extra`` (placed again by a further band), whether
                # it is clipped to its band's outline; by band, then in paint order
                shown_j = np.flatnonzero(shown)
                e_band = np.concatenate([band_of[first_c[shown_j]], band_of[ms]])
                e_j = np.concatenate([shown_j, js])
                e_start = np.concatenate([3 * side.anchor_starts[shown_j], again_at])
                e_clip = np.concatenate([crossing[shown_j], np.ones(len(js), dtype=bool)])
                e_again = np.concatenate([np.zeros(len(shown_j), dtype=bool), np.ones(len(js), dtype=bool)])
                order = np.lexsort((e_j, e_band))
                e_band, e_j, e_start, e_clip, e_again = (e_band[order], e_j[order], e_start[order], e_clip[order],
                                                         e_again[order])
                cuts = np.flatnonzero(np.diff(e_band)) + 1
                bounds = [0, *cuts.tolist(), len(e_band)]
                templates, sizes, picks = side.templates, side.size_list, side.picks
                for lo, hi in zip(bounds[:-1], bounds[1:], strict=True):
                    if lo == hi:
                        continue
                    i = int(e_band[lo])
                    ids, ring = side.ids(numbers[i]), rings[i]
                    runs[i] = [derived(templates[j], ids[j], (sources[g][a:a + sizes[j]] if j not in picks
                                                              else sources[g][a + picks[j]]), ring if c else ())
                               for j, a, c, g in zip(e_j[lo:hi].tolist(), e_start[lo:hi].tolist(),
                                                     e_clip[lo:hi].tolist(), e_again[lo:hi].tolist(), strict=True)]
            out = list(flat)
            for i in range(len(bands)):
                out += runs[i]
                out += shades[i]
            return tuple(out)

        return build

    def _band_rings(self, bands: list[BandPolygon], edges: NDArray[np.float64]) -> NDArray[np.float64]:
        """The parts of each band between successive fractions ``edges`` (E,) of its width, then the whole
        band (between the first and the last edge), as rings in pixels (B, E, 2S + 4, 2); a band alive at
        an end of the twist goes on past it, as the end's state (elsewhere its end is a point twice)."""
        if not bands:
            return np.zeros((0, len(edges), 0, 2))
        xs = np.stack([b.x for b in bands])                                 # (B, S)
        lower = np.stack([b.lower for b in bands])
        upper = np.stack([b.upper for b in bands])
        x_px = self.x_lo + xs * self.length
        x_px = np.concatenate([np.where(xs[:, :1] <= 1e-9, self.s_lo, x_px[:, :1]), x_px,
                               np.where(xs[:, -1:] >= 1.0 - 1e-9, self.s_hi, x_px[:, -1:])], axis=1)
        lower = np.concatenate([lower[:, :1], lower, lower[:, -1:]], axis=1)  # (B, S + 2)
        upper = np.concatenate([upper[:, :1], upper, upper[:, -1:]], axis=1)
        lo, hi = self.section(x_px)
        ys = lower[:, None] + edges[None, :, None] * (upper - lower)[:, None]  # (B, E, S + 2)
        ys = lo[:, None] + (ys + 1.0) / 2.0 * (hi - lo)[:, None]               # across, in pixels
        first = np.concatenate([ys[:, :-1], ys[:, :1]], axis=1)              # (B, E, S + 2): lower sides
        second = np.concatenate([ys[:, 1:], ys[:, -1:]], axis=1)[:, :, ::-1]  # upper sides, backwards
        across = np.concatenate([first, second], axis=2)                     # (B, E, 2S + 4)
        ring_x = np.concatenate([x_px, x_px[:, ::-1]], axis=1)               # (B, 2S + 4)
        return ring_x[:, None, :, None] * self.ex + across[..., None] * self.ey

    def _shading(self, bands: list[BandPolygon], strips: NDArray[np.float64]) -> list[list[Drawable]]:
        """The bumped-normal shading of each band (`twofold.sheet.twist.shade_factor`) as translucent strips.

        twofold paints flat fills, so a band is cut across into `TWIST_SHADES` strips (``strips``: their
        rings, (B, TWIST_SHADES, K, 2)), each black at the opacity that darkens its colours by the shading
        at its middle (averaged along the band), clipped to the sheet inside the strip.
        """
        from twofold.sheet.twist import shade_factor

        if not bands:
            return []
        width = np.stack([b.upper - b.lower for b in bands])                # (B, S)
        mids = 0.5 * (_SHADE_EDGES[:-1] + _SHADE_EDGES[1:])
        dark = np.mean(1.0 - shade_factor(mids[None, :, None], width[:, None, :]), axis=2)  # (B, TWIST_SHADES)
        shown = dark >= 0.02
        out: list[list[Drawable]] = [[] for _ in bands]
        if not shown.any():
            return out
        rings = polyline_to_bezier(strips[shown], True)
        for r, (i, k) in enumerate(np.argwhere(shown).tolist()):
            level = round(float(dark[i, k]), 3)
            style = self._shade_styles.get(level)
            if style is None:
                style = self._shade_styles[level] = Style(fill="#000000", stroke=None, stroke_width=0.0,
                                                          opacity=level)
            out[i].append(Drawable(f"twist-shade-{bands[i].band}-{k}", rings[r], True, style, 0.0,
                                   clip=self._inside_clip, fill_rule="evenodd"))
        return out


def _complex_points(z: NDArray[np.complex128]) -> NDArray[np.float64]:
    """Points x + iy as an (N, 2) float array (a view, no copy)."""
    return z.view(np.float64).reshape(-1, 2)


class _Templates:
    """One side's art as drawables made once, for a twist: its Bézier control points are straight cubic
    segments, so a frame places only the segments' ends (the anchors) and puts the two inner control
    points of each segment at its thirds again. Each anchor's place in the strip (x along it, t across it
    in [−1, 1]) is found once here; a frame only bends t by its band.

    Placed anchors A (complex x + iy) and the step D to the next anchor of the same subpath make the
    control points ``[A, A + D/3, A + 2D/3]`` per anchor, laid end to end: a closed drawable's points are
    exactly its anchors' block of that array, an open one's the block less its last two entries. Only an
    open drawable of several subpaths needs its rows picked out (`picks`).
    """

    def __init__(self, node: ArtNode | None, plan: _TwistPlan, side: int) -> None:
        self.templates = to_drawables(node) if node is not None else []
        ex = plan.ex
        n = len(self.templates)
        sizes = np.array([len(d.points) for d in self.templates], dtype=np.intp)
        self.sizes = sizes
        row_starts = np.concatenate([[0], np.cumsum(sizes)]).astype(np.intp)
        points = np.concatenate([d.points for d in self.templates]) if n else np.zeros((0, 2))
        anchor_rows, nxt, counts = [], [], []
        #: the open drawables of several subpaths, whose rows are picked out of their anchors' block
        self.picks: dict[int, NDArray[np.intp]] = {}
        count = 0
        for j, d in enumerate(self.templates):
            cuts = [0, *d.subpaths, len(d.points)]
            here = 0
            picks = []
            for lo_row, hi_row in zip(cuts[:-1], cuts[1:], strict=True):
                m = hi_row - lo_row
                k = m // 3 if d.closed else (m - 1) // 3 + 1  # anchors of the subpath
                anchor_rows.append(row_starts[j] + lo_row + 3 * np.arange(k))
                step = np.arange(1, k + 1) if d.closed or k == 1 else np.minimum(np.arange(1, k + 1), k - 1)
                nxt.append(count + here + (step % k if d.closed else step))
                picks.append(3 * here + np.arange(m))
                here += k
            if not d.closed and len(cuts) > 2:
                self.picks[j] = np.concatenate(picks)
            counts.append(here)
            count += here
        self.nxt = np.concatenate(nxt) if nxt else np.zeros(0, dtype=np.intp)
        self.anchor_starts = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
        anchor_points = points[np.concatenate(anchor_rows)] if anchor_rows else np.zeros((0, 2))
        x = anchor_points @ ex
        lo, hi = plan.section(x)
        width = np.where(hi - lo > 1e-9, hi - lo, 1.0)
        self.t = np.clip(2.0 * ((anchor_points @ plan.ey) - lo) / width - 1.0, -1.0, 1.0)
        # the fraction of the way across a band of this side (`twist.twisted_y`), for either direction
        front = 0.5 * (self.t + 1.0)
        self.lam, self.lam_mirrored = (front, 1.0 - front) if side == FRONT else (1.0 - front, front)
        self.xn = np.clip((x - plan.x_lo) / plan.length, 0.0, 1.0)  # a frame's phase: its α times this
        base = x[:, None] * ex + lo[:, None] * plan.ey
        self.base = base[:, 0] + 1j * base[:, 1]
        self.half_width = 0.5 * (hi - lo)
        # how far each drawable reaches along the strip
        along = points @ ex
        self.lo = np.minimum.reduceat(along, row_starts[:-1]) if n else np.zeros(0)
        self.hi = np.maximum.reduceat(along, row_starts[:-1]) if n else np.zeros(0)
        self._ids: dict[int, list[str]] = {}
        self.size_list: list[int] = sizes.tolist()

    @staticmethod
    def control_points(anchors: NDArray[np.complex128], nxt: NDArray[np.intp]) -> NDArray[np.float64]:
        """(3A, 2): ``[A, A + D/3, A + 2D/3]`` per anchor, D the step to anchor ``nxt``."""
        return straight_cubics(anchors, nxt).reshape(-1).view(np.float64).reshape(-1, 2)

    def all_rows(self, anchors: NDArray[np.complex128]) -> NDArray[np.float64]:
        """The control points of every drawable, from every anchor placed."""
        return self.control_points(anchors, self.nxt)

    def some_rows(self, js: NDArray[np.intp], anchors: NDArray[np.complex128]) -> NDArray[np.float64]:
        """The control points of the drawables ``js``, from their anchors placed (concatenated in order)."""
        first, last = self.anchor_starts[js], self.anchor_starts[js + 1]
        counts = last - first
        shift = np.repeat(np.cumsum(counts) - counts - first, counts)
        return self.control_points(anchors, self.nxt[ranges(first, last)] + shift)

    def ids(self, band: int) -> list[str]:
        """The ids of the drawables as shown in ``band``."""
        ids = self._ids.get(band)
        if ids is None:
            ids = self._ids[band] = [f"band-{band}/{d.stroke_id}" for d in self.templates]
        return ids


_CACHE: dict[int, tuple[Sheet, SheetEvaluator]] = {}


def evaluator_for(sheet: Sheet) -> SheetEvaluator:
    """The compiled evaluator of ``sheet`` (kept for the last few sheets posed)."""
    hit = _CACHE.get(id(sheet))
    if hit is not None and hit[0] is sheet:
        return hit[1]
    ev = SheetEvaluator(sheet)
    if len(_CACHE) > 8:
        _CACHE.clear()
    _CACHE[id(sheet)] = (sheet, ev)
    return ev


def pose_sheet(sheet: Sheet, time: float = 0.0) -> Frame:
    """``sheet`` at ``time`` as a `Frame`."""
    return evaluator_for(sheet).frame(time)
