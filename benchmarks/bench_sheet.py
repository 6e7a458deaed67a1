"""Double-sided sheet benchmark (Yeh et al. §6.1) at the paper's size, stage by stage.

The paper (2.66 GHz CPU, 4 GB) reports, for a double-sided object with a shape mesh of 3,800 triangles
and about 40,000 line segments on its front and back SVGs together: preprocessing (mesh
parameterisation) 0.08 s, the mesh manipulation engine 0.018 s, rolling 0.195 s, twisting 0.035 s and
folding 0.327 s. Target: every stage at least 10× faster than the paper.

The two SVGs are made here, seeded, in a temporary folder: a rounded card on each side covered with
many small shapes (filled circles, some of them outlined, filled stars, stroked polylines) in a grid of
groups, as drawn art is grouped. Mesh steps are chosen so that the card's mesh has about 3,800
triangles; the counts actually reached are printed. Stages:

- mesh and parameterisation: `triangulate` of the silhouette, the four corners snapped onto its
  boundary, and `rectangle_map` (the harmonic map, its factorisation included; a new mesh each run).
  Below the table the parameterisation alone is timed too (a copy of the mesh each run, so that it is
  factorised again): the paper's figure is "the preprocessing (i.e., mesh parameterization)", and its
  §4.1 calls the triangulation a one-time offline pre-process; the table's row keeps both;
- manipulation: one `ArapSolver.solve` with 4 handles, a new drag position each call (factorised once);
- roll, twist, fold: one `SheetEvaluator.frame` each: every art point placed, with the Bézier control
  points, clips and paint order. A frame makes its `Drawable` objects (one per painted path) when a
  renderer first reads them, as the model evaluator's frames do; the table shows the time with them
  too. One roll at amount 0.5, one twist at amount 1, one fold at 180° with the crease refinement; each
  evaluator is built once, outside the timing, and warmed with one frame.

Each row is the median of several runs (the machine is shared and noisy). The table is the report, so
the script always exits 0; stages that miss the target say MISS. With ``--profile`` each stage that
misses is run again with timers around its parts (`PARTS`: the library's functions, patched for the
run only) and a breakdown by part is printed: own time (its time less that of the listed parts it
called) and time including them, per run. Run:
`.venv/bin/python benchmarks/bench_sheet.py [--repeat N] [--profile]`.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import math
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

from timing import dragging, median_seconds  # noqa: E402
from twofold.scene.keyframes import Track  # noqa: E402
from twofold.sheet.arap import ArapSolver  # noqa: E402
from twofold.sheet.art import read_art  # noqa: E402
from twofold.sheet.evaluate import SheetEvaluator  # noqa: E402
from twofold.sheet.harmonic import rectangle_map, snap_to_boundary  # noqa: E402
from twofold.sheet.mesh import SheetMesh, triangulate  # noqa: E402
from twofold.sheet.model import ArtSource, Fold, FoldLineKey, MeshSettings, Roll, Sheet, Twist  # noqa: E402

#: the paper's timings (§6.1), seconds
PAPER_S = {"mesh": 0.08, "arap": 0.018, "roll": 0.195, "twist": 0.035, "fold": 0.327}
SPEEDUP_TARGET = 10.0

#: the card: canvas, rectangle and corner radius (pixels)
CANVAS = (800.0, 500.0)
CARD = (20.0, 20.0, 780.0, 480.0)
CARD_RX = 36.0
#: mesh steps (pixels) that give the card about 3,800 triangles
MESH = MeshSettings(boundary_step=7.0, interior_step=18.0)
#: small shapes per side, about 20,000 segments each after flattening
SHAPES_PER_SIDE = 1780
#: groups of the art: a grid of tiles over the card
TILES = (8, 5)
PALETTE = ("#e94f37", "#f6ae2d", "#1d3557", "#457b9d", "#2a9d8f", "#8e44ad", "#f4a261", "#264653")


# ---------------------------------------------------------------------------------------------------
# the art


def _star(cx: float, cy: float, r: float, turn: float) -> str:
    pts = []
    for k in range(10):
        rad = r if k % 2 == 0 else 0.45 * r
        a = turn + k * math.pi / 5.0
        pts.append(f"{cx + rad * math.cos(a):.2f},{cy + rad * math.sin(a):.2f}")
    return " ".join(pts)


def card_svg(seed: int, paper: str) -> str:
    """One side: a rounded card, and `SHAPES_PER_SIDE` small shapes grouped by tile, seeded."""
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = CARD
    m = CARD_RX * 0.6  # shapes stay clear of the rounded corners' cut
    tx, ty = TILES
    tiles: list[list[str]] = [[] for _ in range(tx * ty)]
    for k in range(SHAPES_PER_SIDE):
        cx = float(rng.uniform(x0 + m, x1 - m))
        cy = float(rng.uniform(y0 + m, y1 - m))
        tile = min(int((cx - x0) / (x1 - x0) * tx), tx - 1) * ty + min(int((cy - y0) / (y1 - y0) * ty), ty - 1)
        colour = PALETTE[int(rng.integers(len(PALETTE)))]
        kind = rng.random()
        if kind < 0.45:
            r = float(rng.uniform(3.0, 12.0))
            outline = ' stroke="#222222" stroke-width="0.8"' if rng.random() < 0.3 else ""
            tiles[tile].append(f'<circle id="c{k}" cx="{cx:.2f}" cy="{cy:.2f}" r="{r:.2f}" fill="{colour}"{outline}/>')
        elif kind < 0.75:
            r = float(rng.uniform(5.0, 14.0))
            tiles[tile].append(f'<polygon id="s{k}" points="{_star(cx, cy, r, float(rng.uniform(0, 6.3)))}" '
                               f'fill="{colour}"/>')
        else:
            n = int(rng.integers(5, 12))
            steps = rng.normal(0.0, 6.0, (n, 2))
            walk = np.clip(np.cumsum(steps, axis=0) + (cx, cy), (x0 + m, y0 + m), (x1 - m, y1 - m))
            pts = " ".join(f"{p[0]:.2f},{p[1]:.2f}" for p in walk)
            tiles[tile].append(f'<polyline id="p{k}" points="{pts}" fill="none" stroke="{colour}" stroke-width="1.2"/>')
    groups = "\n".join(f'  <g id="tile-{i}">\n    ' + "\n    ".join(t) + "\n  </g>" for i, t in enumerate(tiles) if t)
    w, h = CANVAS
    return (f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w:g} {h:g}" width="{w:g}" height="{h:g}">\n'
            f'  <rect id="card" x="{x0:g}" y="{y0:g}" width="{x1 - x0:g}" height="{y1 - y0:g}" rx="{CARD_RX:g}" '
            f'fill="{paper}" stroke="#333333" stroke-width="2"/>\n{groups}\n</svg>\n')


def corner_points() -> np.ndarray:
    """The roll's corners a, c, b, d on the rounded card: the middles of its corner arcs."""
    x0, y0, x1, y1 = CARD
    d = CARD_RX * (1.0 - math.sqrt(0.5))
    return np.array([[x0 + d, y0 + d], [x1 - d, y0 + d], [x0 + d, y1 - d], [x1 - d, y1 - d]])


def sheets(front: Path, back: Path) -> dict[str, Sheet]:
    """The three posed sheets: one roll, one twist, one fold."""
    x0, y0, x1, y1 = CARD
    cx = 0.5 * (x0 + x1)
    roll = Roll(corner_points(), Track.constant(0.5))
    # the strip between the card's top and bottom edges: the whole card twists, as a ribbon
    twist = Twist((np.array([[x0, y0], [x1, y0]]), np.array([[x0, y1], [x1, y1]])), Track.constant(1.0))
    # a slanted line through the card's right half; the part right of it turns over onto the front
    line = np.array([[cx + 60.0, y0 - 10.0], [cx + 160.0, y1 + 10.0]])
    fold = Fold((FoldLineKey(0.0, line),), np.array([x1 - 30.0, 0.5 * (y0 + y1)]), Track.constant(180.0))
    sides = ArtSource(path=str(front)), ArtSource(path=str(back))
    ops: dict[str, Roll | Twist | Fold] = {"roll": roll, "twist": twist, "fold": fold}
    return {name: Sheet(*sides, operations=(op,), mesh=MESH, name=name) for name, op in ops.items()}


# ---------------------------------------------------------------------------------------------------
# where the time goes: timers around the library's parts

#: "module:function" or "module:Class.method"; a part missing from the library is skipped
PARTS = (
    # mesh and parameterisation
    "twofold.sheet.mesh:triangulate", "twofold.sheet.mesh:_check_outline", "twofold.sheet.mesh:_resample",
    "twofold.sheet.mesh:_graded_points", "twofold.sheet.mesh:_Lattice.points", "twofold.sheet.mesh:_Lattice.triangles",
    "twofold.sheet.mesh:_Lattice.border_edges", "twofold.sheet.mesh:_Lattice.slots",
    "twofold.sheet.mesh:_triangulate_with_lattice", "twofold.sheet.mesh:_constrained_delaunay",
    "twofold.sheet.mesh:_inside_by_loops", "twofold.sheet.mesh:_chord_splits", "twofold.sheet.mesh:_check_distinct",
    "twofold.sheet.mesh:SheetMesh.__post_init__", "twofold.sheet.harmonic:snap_to_boundary",
    "twofold.sheet.harmonic:rectangle_map", "twofold.sheet.harmonic:_InnerSystem.__init__",
    "twofold.sheet.harmonic:_InnerSystem.solve", "twofold.sheet.harmonic:_cot_weights",
    "scipy.sparse.linalg:splu", "qdldl:Solver",
    # art trees
    "twofold.sheet.clip:clip_tree", "twofold.sheet.clip:_clip_shapes", "twofold.sheet.clip:_rings_per_geometry",
    "twofold.sheet.clip:_lines_per_geometry", "twofold.sheet.clip:densify", "twofold.sheet.clip:prefixed",
    "twofold.sheet.clip:to_drawables", "twofold.sheet.clip:_closed_flags",
    "twofold.evaluate.curves:polyline_to_bezier", "twofold.sheet.art:map_points", "twofold.sheet.art:replace_points",
    "twofold.sheet.art:tree_points", "twofold.sheet.art:_shape_boxes", "twofold.sheet.art:_with_arrays",
    # point location and the operations
    "twofold.sheet.clip:MeshLocator.interpolate", "twofold.sheet.clip:MeshLocator.locate",
    "twofold.sheet.clip:MeshLocator._snap", "twofold.sheet.clip:RollingArt.roll",
    "twofold.sheet.clip:RollingArt._shading",
    "twofold.sheet.mesh:SheetMesh.locate", "twofold.sheet.twist:art_to_twisted", "twofold.sheet.twist:band_polygons",
    "twofold.sheet.twist:twist_pattern", "twofold.sheet.evaluate:_TwistPlan.section",
    "twofold.sheet.fold:fold_pieces", "twofold.sheet.fold:fold_line_at", "twofold.sheet.fold:_crease_warp",
    "twofold.sheet.fold:_crease", "twofold.sheet.fold:_component", "twofold.sheet.fold:Warp.apply",
    "twofold.sheet.fold:Piece.screen_region", "twofold.sheet.arap:ArapSolver.__init__",
    "twofold.sheet.arap:ArapSolver.solve",
    "twofold.sheet.evaluate:SheetEvaluator._paint",
    # GEOS, through shapely's module functions
    "shapely:intersection", "shapely:difference", "shapely:union_all", "shapely:clip_by_rect", "shapely:segmentize",
    "shapely:line_merge", "shapely:is_valid", "shapely:get_coordinates", "shapely:get_parts", "shapely:get_rings",
    "shapely:bounds", "shapely:linestrings", "shapely:contains_xy", "shapely:buffer", "shapely:transform",
)


class PartTimer:
    """Timers around functions and methods, patched in while it is active (``with PartTimer() as t``).

    A function is replaced in every loaded module of twofold (and its own) that holds it by name; a
    method in its class. A part called inside itself (recursion) is timed once, at the outside. A
    point map handed to ``map_points`` is timed as a part of its own.
    """

    def __init__(self, parts: tuple[str, ...] = PARTS) -> None:
        self.parts = parts
        self.stats: dict[str, list[float]] = {}  # name -> [calls, inclusive s, own s]
        self._stack: list[list[Any]] = []  # [name, seconds in listed parts below]
        self._undo: list[tuple[object, str, object]] = []
        self.missing: list[str] = []

    def timed(self, name: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        stack, stats = self._stack, self.stats

        @functools.wraps(fn)
        def run(*args: Any, **kwargs: Any) -> Any:
            for frame in stack:
                if frame[0] == name:
                    return fn(*args, **kwargs)
            stack.append([name, 0.0])
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                dt = time.perf_counter() - t0
                _, below = stack.pop()
                s = stats.setdefault(name, [0, 0.0, 0.0])
                s[0] += 1
                s[1] += dt
                s[2] += dt - below
                if stack:
                    stack[-1][1] += dt
        return run

    def _patch(self, spec: str) -> None:
        mod_name, attr = spec.split(":")
        try:
            mod = importlib.import_module(mod_name)
        except ImportError:
            self.missing.append(spec)
            return
        short = f"{mod_name.removeprefix('twofold.').removeprefix('sheet.')}.{attr}"
        if "." in attr:
            cls_name, meth = attr.split(".")
            cls = getattr(mod, cls_name, None)
            raw = None if cls is None else cls.__dict__.get(meth)
            if raw is None or not callable(raw):
                self.missing.append(spec)
                return
            try:
                setattr(cls, meth, self.timed(short, raw))
            except TypeError:  # a type of an extension module
                self.missing.append(spec)
                return
            self._undo.append((cls, meth, raw))
            return
        original = getattr(mod, attr, None)
        if original is None or not callable(original):
            self.missing.append(spec)
            return
        wrapper = self.timed(short, original)
        if attr == "map_points":
            inner = wrapper

            def wrapper(node: Any, fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
                return inner(node, self.timed(f"{short}: the point map it is given", fn), *args, **kwargs)
        holders = [m for n, m in list(sys.modules.items()) if n == mod_name or n.startswith("twofold")]
        for m in holders:
            for key, value in list(vars(m).items()):
                if value is original:
                    self._undo.append((m, key, value))
                    setattr(m, key, wrapper)

    def __enter__(self) -> PartTimer:
        for spec in self.parts:
            self._patch(spec)
        return self

    def __exit__(self, *exc: object) -> None:
        for owner, key, value in reversed(self._undo):
            setattr(owner, key, value)
        self._undo.clear()


def profile_stage(label: str, fn: Callable[[], object], runs: int, top: int = 14) -> None:
    """``fn`` run ``runs`` times under a `PartTimer`: the parts with the most own time, per run."""
    fn()
    with PartTimer() as timer:
        fn()  # warm the patched paths
        timer.stats.clear()
        t0 = time.perf_counter()
        for _ in range(runs):
            fn()
        total = (time.perf_counter() - t0) / runs
    rows = sorted(timer.stats.items(), key=lambda kv: -kv[1][2])
    own_sum = sum(s[2] for s in timer.stats.values()) / runs
    print(f"\n{label}: {total * 1e3:.1f} ms per run with the timers in ({runs} runs; they add a little to parts "
          "called often); parts by own time:")
    head = ("part", "calls/run", "own ms", "incl. ms", "own %")
    table = [head] + [(name, f"{s[0] / runs:g}", f"{s[2] / runs * 1e3:.2f}", f"{s[1] / runs * 1e3:.2f}",
                       f"{100 * s[2] / runs / total:.0f}%") for name, s in rows[:top]]
    table.append(("(in no listed part: the caller's own Python)", "", f"{(total - own_sum) * 1e3:.2f}", "",
                  f"{100 * (total - own_sum) / total:.0f}%"))
    widths = [max(len(r[i]) for r in table) for i in range(len(head))]
    for r in table:
        print("  " + "  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in enumerate(zip(r, widths, strict=True))))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7, help="runs per stage to take the median of (default: 7)")
    ap.add_argument("--profile", action="store_true", help="then time the parts of each stage that misses")
    ap.add_argument("--top", type=int, default=14, help="parts listed per stage with --profile (default: 14)")
    args = ap.parse_args(argv)
    rep = max(1, args.repeat)
    stages: list[tuple[str, Callable[[], object], float, float]] = []  # label, fn, our median, paper's
    info: list[tuple[str, float]] = []

    with tempfile.TemporaryDirectory() as tmp:
        front, back = Path(tmp) / "front.svg", Path(tmp) / "back.svg"
        front.write_text(card_svg(1, "#f4e3c1"), encoding="utf-8")
        back.write_text(card_svg(2, "#c1daf4"), encoding="utf-8")

        t0 = time.perf_counter()
        art_f, art_b = read_art(front), read_art(back)
        info.append(("read both SVGs (flatten, fill areas, silhouette)", time.perf_counter() - t0))
        segments = art_f.root.segment_count + art_b.root.segment_count
        shapes = art_f.root.shape_count + art_b.root.shape_count

        posed = sheets(front, back)
        built: dict[str, SheetEvaluator] = {}
        for name in ("roll", "twist", "fold"):
            t0 = time.perf_counter()
            built[name] = SheetEvaluator(posed[name])
            info.append((f"build the {name} evaluator (SVGs read again, operation prepared)", time.perf_counter() - t0))

        ev = built["roll"]
        silhouette = ev.silhouette
        mesh = ev.mesh
        step, inner = float(MESH.boundary_step), MESH.interior_step  # type: ignore[arg-type]

        def mesh_and_map() -> object:
            m = triangulate(silhouette, step, inner)
            corners, _ = snap_to_boundary(m, corner_points())
            return rectangle_map(m, corners, (0.0, 0.0, 0.5, 1.0))

        t_mesh = median_seconds(mesh_and_map, 1, repeat=rep)
        stages.append(("mesh + parameterisation", mesh_and_map, t_mesh, PAPER_S["mesh"]))

        # the parameterisation alone, on the mesh as built (a copy each run, so that its factorisation,
        # kept per mesh, is made again): the paper's figure is "the preprocessing (i.e., mesh
        # parameterization)", and §4.1 calls the triangulation a one-time offline pre-process
        def map_only() -> object:
            again = SheetMesh(mesh.vertices, mesh.triangles, mesh.boundary, mesh.holes)
            corners, _ = snap_to_boundary(again, corner_points())
            return rectangle_map(again, corners, (0.0, 0.0, 0.5, 1.0))

        info.append(("of the first row, the parameterisation alone (corners snapped, the harmonic map with its "
                     "factorisation; median)", median_seconds(map_only, 1, repeat=rep)))

        v = mesh.vertices
        handles = np.array([int(np.argmin(np.hypot(*(v - c).T))) for c in corner_points()])
        one_drag = dragging(ArapSolver(v, mesh.triangles, handles), v, handles)

        # a solve is fast: each run is the mean of 50 solves
        t_arap = median_seconds(one_drag, 50, repeat=rep)
        stages.append((f"manipulation solve ({len(handles)} handles)", one_drag, t_arap, PAPER_S["arap"]))

        # a frame is the operation done: every art point placed. Its drawable objects (one per painted
        # path) are made when a renderer first reads them; that time is shown beside it
        with_objects: dict[str, float] = {}
        for name, label in (("roll", "roll frame (amount 0.5)"), ("twist", "twist frame (amount 1)"),
                            ("fold", "fold frame (180°, refined crease)")):
            def frame(e: SheetEvaluator = built[name]) -> object:
                return e.frame(0.0)

            def frame_and_objects(e: SheetEvaluator = built[name]) -> object:
                return e.frame(0.0).drawables

            stages.append((label, frame, median_seconds(frame, 1, repeat=rep), PAPER_S[name]))
            with_objects[label] = median_seconds(frame_and_objects, 1, repeat=rep)
        drawn = {name: len(built[name].frame(0.0).drawables) for name in built}

        print("Double-sided sheet at the paper's size (paper: 3,800 triangles, ~40,000 segments; 2.66 GHz CPU)")
        print(f"  ours: mesh {len(mesh.vertices):,} vertices, {len(mesh.triangles):,} triangles "
              f"(boundary step {step:g} px, interior {inner:g} px)")
        print(f"        art {segments:,} segments in {shapes:,} shapes (front {art_f.root.segment_count:,}, "
              f"back {art_b.root.segment_count:,}), after flattening")
        print("        drawables per frame: " + ", ".join(f"{k} {n:,}" for k, n in drawn.items()))
        print(f"  medians of {rep} runs\n")
        head = ("stage", "ours", "paper", "speed-up", f"target (≥ {SPEEDUP_TARGET:g}×)", "",
                "with drawable objects")
        table = [head]
        for label, _, ours, paper in stages:
            speed = paper / ours
            objects = f"{with_objects[label] * 1e3:.2f} ms" if label in with_objects else ""
            table.append((label, f"{ours * 1e3:.2f} ms", f"{paper * 1e3:.0f} ms", f"{speed:.1f}×",
                          f"≤ {paper / SPEEDUP_TARGET * 1e3:.1f} ms", "ok" if speed >= SPEEDUP_TARGET else "MISS",
                          objects))
        widths = [max(len(r[i]) for r in table) for i in range(len(head))]
        print("  ".join(c.ljust(w) for c, w in zip(head, widths, strict=True)))
        print("  ".join("-" * w for w in widths))
        for r in table[1:]:
            print("  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)))
        misses = [r[0] for r in table[1:] if r[5] == "MISS"]
        print()
        print(f"MISS: {len(misses)} of {len(stages)} stages are less than {SPEEDUP_TARGET:g}× faster than the paper: "
              f"{', '.join(misses)}" if misses else
              f"all {len(stages)} stages at least {SPEEDUP_TARGET:g}× faster than the paper")
        print("\na frame: every art point placed, Bézier control points, clips and paint order included; its drawable "
              "objects are made when they are first read (last column: the frame with them)")
        print("\nonce per sheet (not in the paper's table; single runs unless marked):")
        for label, t in info:
            print(f"  {label}: {t * 1e3:.1f} ms" if t < 0.1 else f"  {label}: {t * 1e3:.0f} ms")

        if args.profile:
            for label, fn, ours, paper in stages:
                if paper / ours < SPEEDUP_TARGET:
                    profile_stage(label, fn, max(3, rep // 2), args.top)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
