"""The ``twofold`` command line: parse, call the library, print. No algorithm lives here."""

from __future__ import annotations

import argparse
import os
import re
import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

from twofold import __version__
from twofold.errors import ModelError, SheetFileError, TwofoldError
from twofold.scene.errors import SceneError
from twofold.frame import Frame

EXIT_OK, EXIT_ERROR, EXIT_USAGE = 0, 1, 2
#: what `twofold sheet` does to a double-sided sheet
SHEET_ACTIONS = ("new", "roll", "twist", "fold")


class _Parser(argparse.ArgumentParser):
    """argparse that says what went wrong in one line, without a traceback, and exits 2.

    Values that start with a minus and a digit (``-10,60,210,60``: a point or a line) are values, not
    options.
    """

    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]
        self._negative_number_matcher = re.compile(r"^-\d[\d.,:eE+-]*$")

    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_USAGE)


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {v}")
    return v


def _finite(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if v != v or v in (float("inf"), float("-inf")):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return v


def _pitch(text: str) -> float:
    v = _finite(text)
    if not -90.0 <= v <= 90.0:
        raise argparse.ArgumentTypeError(f"pitch must lie in -90..90 degrees, got {v:g}")
    return v


def _numbers(text: str, count: int, what: str) -> list[float]:
    parts = text.split(",")
    if len(parts) != count:
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}")
    return [_finite(v) for v in parts]


def _point(text: str) -> tuple[float, float]:
    x, y = _numbers(text, 2, "a point X,Y")
    return (x, y)


def _segment(text: str) -> tuple[float | None, list[list[float]]]:
    """``X0,Y0,X1,Y1``, optionally after ``T:`` (the time of this key of a moving line)."""
    time: float | None = None
    if ":" in text:
        head, text = text.split(":", 1)
        time = _finite(head)
    x0, y0, x1, y1 = _numbers(text, 4, "a line X0,Y0,X1,Y1")
    return time, [[x0, y0], [x1, y1]]


def _keyed(text: str) -> list[tuple[float, float]]:
    """``V`` (a constant) or ``T:V,T:V,…`` (keys in time)."""
    if ":" not in text:
        return [(0.0, _finite(text))]
    keys = []
    for item in text.split(","):
        if item.count(":") != 1:
            raise argparse.ArgumentTypeError(f"expected time:value pairs separated by commas, got {text!r}")
        t, v = item.split(":")
        keys.append((_finite(t), _finite(v)))
    return keys


def _unit_interval(text: str) -> float:
    v = _finite(text)
    if not 0.0 <= v <= 1.0:
        raise argparse.ArgumentTypeError(f"must lie in 0..1, got {v:g}")
    return v


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="twofold", description="2.5D cartoon models: vector art drawn in a few views, turned to any view.")
    p.add_argument("--version", action="version", version=f"twofold {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    d = sub.add_parser("demo", help="render the bundled sample as a turntable and a contact sheet")
    d.add_argument("-o", "--output", default="twofold-demo", help="folder to write into (default: ./twofold-demo)")
    d.add_argument("--sample", default="head", help="which bundled sample (default: head)")
    d.add_argument("--size", type=_positive_int, default=384, help="pixels of the longer side (default: 384)")

    r = sub.add_parser("render", help="render one view of a model, or a sheet at a time, as SVG or PNG")
    r.add_argument("model", help="model or sheet file (.json), or the name of a bundled sample")
    r.add_argument("--yaw", type=_finite, default=0.0, help="degrees, turning about the vertical axis")
    r.add_argument("--pitch", type=_pitch, default=0.0, help="degrees, -90 (from above) .. 90 (from below)")
    r.add_argument("--roll", type=_finite, default=0.0, help="degrees, turning the image (clockwise)")
    r.add_argument("--time", type=_finite, default=0.0, help="animation time (seconds)")
    r.add_argument("--size", type=_positive_int, default=512, help="pixels of the longer side (default: 512)")
    r.add_argument("-o", "--output", required=True, help="out.svg or out.png")

    t = sub.add_parser("turntable", help="render a full turn as GIF, MP4 or a folder of PNGs")
    t.add_argument("model", help="model file (.json) or the name of a bundled sample")
    t.add_argument("-o", "--output", required=True, help="spin.gif, spin.mp4, spin.apng, spin.webm or DIR/")
    t.add_argument("--frames", type=_positive_int, default=72, help="frames in one turn (default: 72)")
    t.add_argument("--pitch", type=_pitch, default=10.0, help="degrees (default: 10)")
    t.add_argument("--time", type=_finite, default=0.0, help="animation time")
    t.add_argument("--fps", type=_positive_int, default=24, help="frames per second (default: 24)")
    t.add_argument("--size", type=_positive_int, default=512, help="pixels of the longer side (default: 512)")
    t.add_argument("--no-progress", action="store_true", help="don't show a progress bar")
    t.add_argument("--transparent", action="store_true",
                    help="no background where the format has alpha (.apng, .webm, .gif, DIR/); .mp4 shows white")

    rs = sub.add_parser("render-scene", help="render a scene (objects and a camera keyframed in time)")
    rs.add_argument("scene", help="scene file (.json) or the name of a bundled scene")
    rs.add_argument("-o", "--output", required=True,
                    help="out.mp4, out.gif, out.apng, out.webm or DIR/; with --frame: out.svg or out.png")
    rs.add_argument("--fps", type=_positive_int, default=None, help="frames per second (default: the scene's)")
    rs.add_argument("--size", type=_positive_int, default=None, help="pixels of the longer side (default: the scene's)")
    rs.add_argument("--frame", type=int, default=None, metavar="N", help="render only frame N (from 0)")
    rs.add_argument("--no-progress", action="store_true", help="don't show a progress bar")
    rs.add_argument("--transparent", action="store_true",
                    help="no background where the format has alpha (.apng, .webm, .gif, DIR/); .mp4 shows white")

    sh = sub.add_parser("views", help="a contact sheet of twelve views, as SVG or PNG")
    sh.add_argument("model", help="model file (.json) or the name of a bundled sample")
    sh.add_argument("-o", "--output", required=True, help="views.svg or views.png")
    sh.add_argument("--size", type=_positive_int, default=192, help="pixels of each view (default: 192)")
    sh.add_argument("--columns", type=_positive_int, default=4, help="views per row (default: 4)")
    sh.add_argument("--time", type=_finite, default=0.0, help="animation time (default: 0)")

    ds = sub.add_parser("sheet", help="make a double-sided sheet (front and back SVG) and add operations to it")
    acts = ds.add_subparsers(dest="action", metavar="ACTION", parser_class=_Parser, required=True)
    sn = acts.add_parser("new", help="a sheet from a front and a back SVG")
    sn.add_argument("front", help="the front's SVG file")
    sn.add_argument("back", help="the back's SVG file, drawn as seen from behind")
    sn.add_argument("-o", "--output", required=True, help="the sheet file to write (.json)")
    sn.add_argument("--name", help="the sheet's name (default: the output file's name)")
    sr = acts.add_parser("roll", help="roll the sheet (or a region of it) to show its back")
    sr.add_argument("sheet", help="the sheet file (.json), changed in place")
    sr.add_argument("--corners", type=_point, nargs=4, required=True, metavar="X,Y",
                    help="the points a c b d on the silhouette: a-b and c-d are the sides the roll runs between")
    sr.add_argument("--roi", type=_point, nargs="+", metavar="X,Y", help="a region of interest (a polygon)")
    sr.add_argument("--amount", type=_keyed, default=_keyed("0:0,1:1"), metavar="T:V,…",
                    help="0 (the front) .. 1 (the back), keyed as time:value pairs (default: 0:0,1:1)")
    sr.add_argument("--cylinder", type=_unit_interval, default=0.0, help="depth cue 0..1 (default: 0)")
    sr.add_argument("--no-shading", action="store_true", help="don't shade the rolled part")
    st = acts.add_parser("twist", help="twist the strip between two lines")
    st.add_argument("sheet", help="the sheet file (.json), changed in place")
    st.add_argument("--lines", type=_segment, nargs=2, required=True, metavar="X0,Y0,X1,Y1",
                    help="the strip's two edges, drawn the same way along it")
    st.add_argument("--alpha", type=_finite, default=6.283185307179586,
                    help="frequency of the twist, radians over the strip's length (default: 2π)")
    st.add_argument("--beta", type=_finite, default=1.5707963267948966, help="phase, 0..π (default: π/2)")
    st.add_argument("--amount", type=_keyed, default=_keyed("0:0,1:1"), metavar="T:V,…",
                    help="how much of the twist, keyed as time:value pairs (default: 0:0,1:1)")
    st.add_argument("--no-shading", action="store_true", help="don't shade the twisted bands")
    sf = acts.add_parser("fold", help="fold part of the sheet over a line")
    sf.add_argument("sheet", help="the sheet file (.json), changed in place")
    sf.add_argument("--line", type=_segment, nargs="+", required=True, metavar="[T:]X0,Y0,X1,Y1",
                    help="the fold line by two of its points; several, each with its time, to move it")
    sf.add_argument("--part", type=_point, required=True, metavar="X,Y", help="a point of the part that turns over")
    sf.add_argument("--angle", type=_keyed, default=_keyed("0:0,1:180"), metavar="T:V,…",
                    help="degrees, 0 (flat) .. 180 (folded flat), keyed as time:value pairs (default: 0:0,1:180)")
    sf.add_argument("--direction", choices=("forward", "backward"), default="forward",
                    help="forward over the sheet, or backward under it (default: forward)")
    sf.add_argument("--roi", type=_point, nargs="+", metavar="X,Y", help="a region of interest (a polygon)")
    sf.add_argument("--theta", type=_finite, default=45.0, help="crease curve angle in degrees (default: 45)")
    sf.add_argument("--length", type=_finite, default=None, help="crease curve control length (default: half the crease)")
    sf.add_argument("--no-refine", action="store_true", help="a straight crease")
    ed = sub.add_parser("edit", help="serve the model to the browser editor (a local server with a session token)")
    ed.add_argument("model", help="the model file (.json); a new one if it does not exist")
    ed.add_argument("--host", default="127.0.0.1", help="address to listen on (default: 127.0.0.1, this machine only)")
    ed.add_argument("--port", type=int, default=0, help="port (default: a free one)")
    ed.add_argument("--no-browser", action="store_true", help="print the URL but don't open a browser")
    an = sub.add_parser("animate", help="render a double-sided sheet's animation as GIF, MP4 or a folder of PNGs")
    an.add_argument("sheet", help="the sheet file (.json), or the name of a bundled sheet (orange, card, …)")
    an.add_argument("-o", "--output", required=True, help="out.gif, out.mp4, out.apng, out.webm or DIR/")
    an.add_argument("--fps", type=_positive_int, default=None, help="frames per second (default: the sheet's)")
    an.add_argument("--size", type=_positive_int, default=512, help="pixels of the longer side (default: 512)")
    an.add_argument("--no-progress", action="store_true", help="don't show a progress bar")
    an.add_argument("--transparent", action="store_true",
                    help="no background where the format has alpha (.apng, .webm, .gif, DIR/); .mp4 shows white")

    i = sub.add_parser("info", help="strokes, groups, key views, anchors and warnings of a model")
    i.add_argument("model", help="model file (.json) or the name of a bundled sample")

    v = sub.add_parser("validate", help="check a model file; one line per problem, exit 1 if any")
    v.add_argument("model", help="model file (.json) or the name of a bundled sample")

    imp = sub.add_parser("import", help="make a model from other files")
    kinds = imp.add_subparsers(dest="kind", metavar="KIND", parser_class=_Parser, required=True)
    ir = kinds.add_parser("rivers", help="a save file of the 2.5D Cartoon Models designer tool (.xml)")
    ir.add_argument("file", help="the designer's .xml save file")
    ir.add_argument("-o", "--output", required=True, help="the model file to write (.json)")
    isv = kinds.add_parser("svg", help="one SVG file per key view: front.svg@0,0 side.svg@90,0 top.svg@0,-90")
    isv.add_argument("views", nargs="+", metavar="FILE@YAW,PITCH", help="an SVG file and the view it is drawn in")
    isv.add_argument("-o", "--output", required=True, help="the model file to write (.json)")
    isv.add_argument("--name", help="the model's name (default: the output file's name)")

    from twofold.batch import add_batch_arguments

    add_batch_arguments(sub.add_parser("batch", help="render many turntables, sprite sheets, scenes and sheets, in "
                                       "parallel or on a Dask cluster"), _positive_int, _pitch)

    from twofold.export.commands import add_export_parsers

    exp = sub.add_parser("export", help="write a model, scene or sheet for other programs (Lottie, sprites, HTML)")
    add_export_parsers(exp.add_subparsers(dest="format", metavar="FORMAT", parser_class=_Parser, required=True))
    return p


def _file_or_bundled(ref: str, names: tuple[str, ...], path_of: Callable[[str], Path]) -> Path:
    """The file ``ref``, or the bundled file of that name (one of ``names``) when no such file exists."""
    path = Path(ref)
    if not path.exists() and ref in names:
        return path_of(ref)
    return path


def _model_path(ref: str) -> Path:
    """A model file, or the file of the bundled sample of that name when no such file exists."""
    from twofold.samples import SAMPLES, sample_path

    return _file_or_bundled(ref, SAMPLES, sample_path)


def _sheet_path(ref: str) -> Path:
    """A sheet file, or the file of the bundled sheet of that name when no such file exists."""
    from twofold.samples import SHEET_SAMPLES, sheet_sample_path

    return _file_or_bundled(ref, SHEET_SAMPLES, sheet_sample_path)


def _is_sheet(ref: str) -> bool:
    """Whether ``ref`` is a bundled sheet's name or a file holding a double-sided sheet ("format" says so)."""
    import json

    path = _sheet_path(ref)
    if not path.is_file():
        return False
    try:
        head = json.loads(path.read_text("utf-8-sig"))
    except (OSError, ValueError):
        return False  # the model reader says what is wrong with it
    return isinstance(head, dict) and head.get("format") == "twofold-sheet"


def _load(ref: str):  # noqa: ANN202
    from twofold.io.jsonfile import load

    return load(_model_path(ref))


def _cmd_demo(args: argparse.Namespace) -> int:
    from twofold.demo import run_demo

    result = run_demo(Path(args.output), sample=args.sample, size=args.size, progress=True)
    print(f"twofold demo: rendered the sample {result.sample!r} into {result.folder}/")
    for label, path in result.files:
        print(f"  {label:<16} {path}")
    return EXIT_OK


def _cmd_render(args: argparse.Namespace) -> int:
    from twofold.render.raster import write_png
    from twofold.render.svg import write_svg

    out = Path(args.output)
    suffix = out.suffix.lower()
    if suffix not in (".svg", ".png"):
        raise TwofoldError(f"{out}: unknown output kind {suffix or '(no extension)'!r}; use .svg or .png")
    if _is_sheet(args.model):
        from twofold.sheet.document import load_sheet
        from twofold.sheet.evaluate import SheetEvaluator

        frame = SheetEvaluator(load_sheet(_sheet_path(args.model))).frame(args.time)
    else:
        model = _load(args.model)
        frame = model.pose(yaw=args.yaw, pitch=args.pitch, roll=args.roll, time=args.time)
    for w in frame.warnings:
        print(f"warning: {w}", file=sys.stderr)
    if suffix == ".svg":
        write_svg(frame, out, size=args.size)
    else:
        write_png(frame, out, size=args.size)
    print(f"wrote {out}")
    return EXIT_OK


def _cmd_turntable(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from twofold.render.video import animation_kind, write_animation
    from twofold.turntable import turntable

    animation_kind(args.output)  # an unknown kind fails before any work
    model = _load(args.model)
    if not model.strokes:
        raise TwofoldError(f"{args.model}: the model has no strokes: there is nothing to turn")
    seen: dict[str, float] = {}

    def noting_warnings(frames: Iterator[Frame]) -> Iterator[Frame]:
        for frame in frames:
            for w in frame.warnings:
                seen.setdefault(w, frame.yaw_deg)
            yield frame

    frames = noting_warnings(turntable(model, frames=args.frames, pitch=args.pitch, time=args.time))
    with tqdm(total=args.frames, unit="frame", desc="turntable", disable=args.no_progress or None,
              file=sys.stderr) as bar:
        write_animation(frames, args.output, fps=args.fps, size=args.size, progress=bar,
                        transparent=args.transparent)
    for w, yaw in seen.items():
        print(f"warning: from yaw {yaw:g}°: {w}", file=sys.stderr)
    print(f"wrote {args.output} ({args.frames} frames at pitch {args.pitch:g}°)")
    return EXIT_OK


def _cmd_render_scene(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from twofold.render.raster import write_png
    from twofold.render.svg import write_svg
    from twofold.render.video import animation_kind
    from twofold.scene import SCENE_SAMPLES, load_scene, scene_frame, scene_sample_path, write_scene

    path = _file_or_bundled(args.scene, SCENE_SAMPLES, scene_sample_path)
    out = Path(args.output)
    if args.frame is not None:
        suffix = out.suffix.lower()
        if suffix not in (".svg", ".png"):
            raise TwofoldError(f"{out}: one frame is written as .svg or .png, not {suffix or '(no extension)'!r}")
        scene = load_scene(path)
        frame = scene_frame(scene, frame=args.frame, fps=args.fps, size=args.size)
        for w in frame.warnings:
            print(f"warning: {w}", file=sys.stderr)
        if suffix == ".svg":
            write_svg(frame, out)
        else:
            write_png(frame, out, size=int(max(frame.width, frame.height)))
        print(f"wrote {out} (frame {args.frame})")
        return EXIT_OK
    animation_kind(args.output)  # an unknown kind fails before any work
    scene = load_scene(path)
    with tqdm(total=scene.frame_count(args.fps), unit="frame", desc="render-scene", disable=args.no_progress or None, file=sys.stderr) as bar:
        if args.transparent:  # write_scene's frames, without their background
            from twofold.render.video import write_animation
            from twofold.scene import canvas_size, render_scene_frames

            cw, ch = canvas_size(scene, args.size)
            rate = float(args.fps or scene.fps)
            n = write_animation(render_scene_frames(scene, rate, (cw, ch)), args.output, fps=rate,
                                size=max(cw, ch), progress=bar, transparent=True)
        else:
            n = write_scene(scene, args.output, fps=args.fps, size=args.size, progress=bar)
    print(f"wrote {args.output} ({n} frames)")
    return EXIT_OK


def _cmd_views(args: argparse.Namespace) -> int:
    from twofold.demo import SHEET_VIEWS
    from twofold.render.sheet import write_contact_sheet

    out = Path(args.output)
    if out.suffix.lower() not in (".svg", ".png"):
        raise TwofoldError(f"{out}: unknown output kind {out.suffix or '(no extension)'!r}; use .svg or .png")
    model = _load(args.model)
    frames = [model.pose(yaw, pitch, time=args.time) for yaw, pitch in SHEET_VIEWS]
    write_contact_sheet(frames, out, columns=args.columns, cell_size=args.size, labels="view")
    print(f"wrote {out}")
    return EXIT_OK


def _track(keys: list[tuple[float, float]]):  # noqa: ANN202
    from twofold.scene.keyframes import Track

    return Track.of(keys, "smooth" if len(keys) > 2 else "linear")


def _cmd_sheet(args: argparse.Namespace) -> int:
    import dataclasses
    import os

    import numpy as np

    from twofold.sheet import model as sm
    from twofold.sheet.document import load_sheet, save_sheet

    if args.action == "new":
        out = Path(args.output)
        if out.suffix.lower() != ".json":
            raise TwofoldError(f"{out}: a sheet file ends in .json")
        from twofold.sheet.evaluate import SheetEvaluator

        folder = out.resolve().parent

        def source(path: str) -> sm.ArtSource:
            p = Path(path)
            if not p.is_file():
                raise TwofoldError(f"{path}: no such SVG file")
            return sm.ArtSource(path=os.path.relpath(p.resolve(), folder))

        sheet = sm.Sheet(source(args.front), source(args.back), name=args.name or out.stem, base=str(folder))
        ev = SheetEvaluator(sheet)  # reads both SVGs now: a bad one fails before anything is written
        for w in ev.warnings:
            print(f"warning: {w}", file=sys.stderr)
        save_sheet(sheet, out)
        print(f"wrote {out}: {ev.width:g} × {ev.height:g}, silhouette of {ev.silhouette.area:.0f} px²")
        return EXIT_OK
    path = Path(args.sheet)
    sheet = load_sheet(path)
    roi = None if getattr(args, "roi", None) is None else np.array(args.roi)
    op: sm.Operation
    if args.action == "roll":
        op = sm.Roll(np.array(args.corners), _track(args.amount), roi, args.cylinder, not args.no_shading)
    elif args.action == "twist":
        (_, a), (_, b) = args.lines
        op = sm.Twist((np.array(a), np.array(b)), _track(args.amount), args.alpha, args.beta, not args.no_shading)
    else:
        times = [t for t, _ in args.line]
        if len(args.line) > 1 and any(t is None for t in times):
            raise TwofoldError("a moving fold line gives each of its lines a time: T:X0,Y0,X1,Y1")
        keys = tuple(sm.FoldLineKey(t or 0.0, line) for t, line in args.line)
        refine = None if args.no_refine else sm.Refinement(args.theta, args.length)
        op = sm.Fold(keys, np.array(args.part), _track(args.angle), args.direction, roi, refine)
    changed = dataclasses.replace(sheet, operations=(*sheet.operations, op))
    from twofold.sheet.evaluate import SheetEvaluator

    ev = SheetEvaluator(changed)  # the new operation must pose: check it before the file changes
    ev.frame(0.0)
    ev.frame(ev.duration)
    for w in ev.warnings:
        print(f"warning: {w}", file=sys.stderr)
    save_sheet(changed, path)
    print(f"wrote {path}: operation {len(changed.operations) - 1} ({args.action}) added")
    return EXIT_OK


def _cmd_edit(args: argparse.Namespace) -> int:
    from twofold.editor.server import run_editor

    path = Path(args.model)
    if path.suffix.lower() != ".json":
        raise TwofoldError(f"{path}: a model file ends in .json")
    if not path.resolve().parent.is_dir():
        raise TwofoldError(f"{path}: the folder {path.resolve().parent} does not exist")
    run_editor(path, host=args.host, port=args.port, open_browser=not args.no_browser)
    return EXIT_OK


def _cmd_animate(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from twofold.render.video import animation_kind, write_animation
    from twofold.sheet.document import load_sheet
    from twofold.sheet.evaluate import SheetEvaluator

    animation_kind(args.output)  # an unknown kind fails before any work
    ev = SheetEvaluator(load_sheet(_sheet_path(args.sheet)))
    fps = float(args.fps or ev.sheet.output.fps)
    count = max(1, round(ev.duration * fps)) + 1
    for w in ev.warnings:
        print(f"warning: {w}", file=sys.stderr)
    frames = (ev.frame(min(k / fps, ev.duration)) for k in range(count))
    with tqdm(total=count, unit="frame", desc="animate", disable=args.no_progress or None, file=sys.stderr) as bar:
        write_animation(frames, args.output, fps=fps, size=args.size, progress=bar,
                        transparent=args.transparent)
    print(f"wrote {args.output} ({count} frames, {ev.duration:g} s)")
    return EXIT_OK


def _cmd_info(args: argparse.Namespace) -> int:
    from twofold.info import format_info, model_info

    model = _load(args.model)
    print(format_info(model_info(model), args.model))
    return EXIT_OK


def _cmd_validate(args: argparse.Namespace) -> int:
    from twofold.io.jsonfile import validate

    problems = validate(_model_path(args.model))
    if not problems:
        from twofold.evaluate.ordering import constraint_cycles
        from twofold.evaluate.pose import evaluator_for

        print(f"{args.model}: valid")
        for warning, (yaw, pitch) in constraint_cycles(evaluator_for(_load(args.model)).rules):
            print(f"warning: at ({yaw:g}°, {pitch:g}°) and maybe elsewhere: {warning}")
        return EXIT_OK
    for ptr, msg in problems:
        if ptr:
            print(f"{ptr}: {msg}")
        else:
            print(msg)
    return EXIT_ERROR


def _report_import(result: object, output: str) -> None:
    warnings = getattr(result, "warnings", ())
    resampled = getattr(result, "resampled", ())
    model = getattr(result, "model")
    for w in warnings:
        print(f"warning: {w}", file=sys.stderr)
    if resampled:
        print(f"resampled to a common point count: {', '.join(resampled)}")
    print(f"wrote {output}: {len(model.strokes)} strokes, {len(model.groups)} groups, "
          f"{len(model.constraints)} overlap constraints")


def _cmd_import(args: argparse.Namespace) -> int:
    from twofold.io.jsonfile import save

    out = Path(args.output)
    if out.suffix.lower() != ".json":
        raise TwofoldError(f"{out}: a model file ends in .json")
    if args.kind == "rivers":
        from twofold.io.rivers import import_rivers

        result: object = import_rivers(args.file)
    else:
        from twofold.io.svg_import import import_svg_views, parse_view_spec

        specs = [parse_view_spec(v) for v in args.views]
        result = import_svg_views(specs, name=args.name or out.stem)
    save(getattr(result, "model"), out)
    _report_import(result, str(out))
    return EXIT_OK


def _cmd_batch(args: argparse.Namespace) -> int:
    from twofold.batch import run_command

    return run_command(args)


def _cmd_export(args: argparse.Namespace) -> int:
    from twofold.export.commands import run_export

    return run_export(args)


COMMANDS = {"demo": _cmd_demo, "render": _cmd_render, "turntable": _cmd_turntable, "views": _cmd_views,
            "sheet": _cmd_sheet, "animate": _cmd_animate, "edit": _cmd_edit, "render-scene": _cmd_render_scene,
            "info": _cmd_info,
            "validate": _cmd_validate, "import": _cmd_import, "export": _cmd_export, "batch": _cmd_batch}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 1 error, 2 usage)."""
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    if len(argv) > 1 and argv[0] == "sheet" and argv[1] not in SHEET_ACTIONS and not argv[1].startswith("-"):
        # the contact sheet of views was once "twofold sheet MODEL"
        print("twofold: 'twofold sheet MODEL' is now 'twofold views MODEL'", file=sys.stderr)
        argv[0] = "views"
    args = parser.parse_args(argv)
    if not args.command:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    try:
        return COMMANDS[args.command](args)
    except ModelError as e:
        print(f"twofold {args.command}: the model has problems:", file=sys.stderr)
        print(str(e), file=sys.stderr)
        return EXIT_ERROR
    except SheetFileError as e:
        print(f"twofold {args.command}: the sheet has problems:", file=sys.stderr)
        print(str(e), file=sys.stderr)
        return EXIT_ERROR
    except SceneError as e:
        print(f"twofold {args.command}: the scene has problems:", file=sys.stderr)
        print(str(e), file=sys.stderr)
        return EXIT_ERROR
    except TwofoldError as e:
        print(f"twofold {args.command}: error: {e}", file=sys.stderr)
        return EXIT_ERROR
    except BrokenPipeError:
        # the reader went away (``twofold info head | head -2``): not an error, and nothing more to say
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_OK
    except OSError as e:
        where = f"{e.filename}: " if e.filename else ""
        print(f"twofold {args.command}: error: {where}{e.strerror or e}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("twofold: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
