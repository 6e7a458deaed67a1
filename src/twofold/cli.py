"""The ``twofold`` command line: parse, call the library, print. No algorithm lives here."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path

from twofold import __version__
from twofold.errors import ModelError, TwofoldError
from twofold.scene.errors import SceneError
from twofold.frame import Frame

EXIT_OK, EXIT_ERROR, EXIT_USAGE = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    """argparse that says what went wrong in one line, without a traceback, and exits 2."""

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


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="twofold", description="2.5D cartoon models: vector art drawn in a few views, turned to any view.")
    p.add_argument("--version", action="version", version=f"twofold {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    d = sub.add_parser("demo", help="render the bundled sample as a turntable and a contact sheet")
    d.add_argument("-o", "--output", default="twofold-demo", help="folder to write into (default: ./twofold-demo)")
    d.add_argument("--sample", default="head", help="which bundled sample (default: head)")
    d.add_argument("--size", type=_positive_int, default=384, help="pixels of the longer side (default: 384)")

    r = sub.add_parser("render", help="render one view as SVG or PNG")
    r.add_argument("model", help="model file (.json) or the name of a bundled sample")
    r.add_argument("--yaw", type=_finite, default=0.0, help="degrees, turning about the vertical axis")
    r.add_argument("--pitch", type=_pitch, default=0.0, help="degrees, -90 (from above) .. 90 (from below)")
    r.add_argument("--roll", type=_finite, default=0.0, help="degrees, turning the image (clockwise)")
    r.add_argument("--time", type=_finite, default=0.0, help="animation time")
    r.add_argument("--size", type=_positive_int, default=512, help="pixels of the longer side (default: 512)")
    r.add_argument("-o", "--output", required=True, help="out.svg or out.png")

    t = sub.add_parser("turntable", help="render a full turn as GIF, MP4 or a folder of PNGs")
    t.add_argument("model", help="model file (.json) or the name of a bundled sample")
    t.add_argument("-o", "--output", required=True, help="spin.gif, spin.mp4 or DIR/")
    t.add_argument("--frames", type=_positive_int, default=72, help="frames in one turn (default: 72)")
    t.add_argument("--pitch", type=_pitch, default=10.0, help="degrees (default: 10)")
    t.add_argument("--time", type=_finite, default=0.0, help="animation time")
    t.add_argument("--fps", type=_positive_int, default=24, help="frames per second (default: 24)")
    t.add_argument("--size", type=_positive_int, default=512, help="pixels of the longer side (default: 512)")
    t.add_argument("--no-progress", action="store_true", help="don't show a progress bar")

    rs = sub.add_parser("render-scene", help="render a scene (objects and a camera keyframed in time)")
    rs.add_argument("scene", help="scene file (.json) or the name of a bundled scene")
    rs.add_argument("-o", "--output", required=True, help="out.mp4, out.gif or DIR/; with --frame: out.svg or out.png")
    rs.add_argument("--fps", type=_positive_int, default=None, help="frames per second (default: the scene's)")
    rs.add_argument("--size", type=_positive_int, default=None, help="pixels of the longer side (default: the scene's)")
    rs.add_argument("--frame", type=int, default=None, metavar="N", help="render only frame N (from 0)")
    rs.add_argument("--no-progress", action="store_true", help="don't show a progress bar")

    sh = sub.add_parser("sheet", help="a contact sheet of twelve views, as SVG or PNG")
    sh.add_argument("model", help="model file (.json) or the name of a bundled sample")
    sh.add_argument("-o", "--output", required=True, help="sheet.svg or sheet.png")
    sh.add_argument("--size", type=_positive_int, default=192, help="pixels of each view (default: 192)")
    sh.add_argument("--columns", type=_positive_int, default=4, help="views per row (default: 4)")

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
    return p


def _model_path(ref: str) -> Path:
    """A model file, or the file of the bundled sample of that name when no such file exists."""
    from twofold.samples import SAMPLES, sample_path

    path = Path(ref)
    if not path.exists() and ref in SAMPLES:
        return sample_path(ref)
    return path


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
    seen: dict[str, float] = {}

    def noting_warnings(frames: Iterator[Frame]) -> Iterator[Frame]:
        for frame in frames:
            for w in frame.warnings:
                seen.setdefault(w, frame.yaw_deg)
            yield frame

    frames = noting_warnings(turntable(model, frames=args.frames, pitch=args.pitch, time=args.time))
    with tqdm(total=args.frames, unit="frame", desc="turntable", disable=args.no_progress or None,
              file=sys.stderr) as bar:
        write_animation(frames, args.output, fps=args.fps, size=args.size, progress=bar)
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

    path = Path(args.scene)
    if not path.exists() and args.scene in SCENE_SAMPLES:
        path = scene_sample_path(args.scene)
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
        n = write_scene(scene, args.output, fps=args.fps, size=args.size, progress=bar)
    print(f"wrote {args.output} ({n} frames)")
    return EXIT_OK


def _cmd_sheet(args: argparse.Namespace) -> int:
    from twofold.demo import SHEET_VIEWS
    from twofold.render.sheet import write_contact_sheet

    out = Path(args.output)
    if out.suffix.lower() not in (".svg", ".png"):
        raise TwofoldError(f"{out}: unknown output kind {out.suffix or '(no extension)'!r}; use .svg or .png")
    model = _load(args.model)
    frames = [model.pose(yaw, pitch) for yaw, pitch in SHEET_VIEWS]
    write_contact_sheet(frames, out, columns=args.columns, cell_size=args.size, labels="view")
    print(f"wrote {out}")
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


COMMANDS = {"demo": _cmd_demo, "render": _cmd_render, "turntable": _cmd_turntable, "sheet": _cmd_sheet,
            "render-scene": _cmd_render_scene,
            "info": _cmd_info,
            "validate": _cmd_validate, "import": _cmd_import}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 1 error, 2 usage)."""
    parser = build_parser()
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
    except SceneError as e:
        print(f"twofold {args.command}: the scene has problems:", file=sys.stderr)
        print(str(e), file=sys.stderr)
        return EXIT_ERROR
    except TwofoldError as e:
        print(f"twofold {args.command}: error: {e}", file=sys.stderr)
        return EXIT_ERROR
    except OSError as e:
        where = f"{e.filename}: " if e.filename else ""
        print(f"twofold {args.command}: error: {where}{e.strerror or e}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("twofold: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
