"""The ``twofold export lottie`` and ``twofold export html`` subcommands: parse, call the library, print."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from twofold.errors import TwofoldError

Runner = Callable[[argparse.Namespace], int]


def _positive_float(text: str) -> float:
    from twofold.cli import _finite

    v = _finite(text)
    if v <= 0.0:
        raise argparse.ArgumentTypeError(f"must be greater than 0, got {v:g}")
    return v


def _check_output(path: str, suffixes: tuple[str, ...], what: str) -> Path:
    """The output path, after checking its extension and folder (before any work is done)."""
    from twofold.io.atomic import check_output_folder

    out = Path(path)
    if out.suffix.lower() not in suffixes:
        raise TwofoldError(f"{out}: {what} is written to a {' or '.join(suffixes)} file, not "
                           f"{out.suffix or '(no extension)'!r}")
    return check_output_folder(out)


def _warn(frames: Any) -> None:
    seen: set[str] = set()
    for f in frames:
        for w in f.warnings:
            if w not in seen:
                seen.add(w)
                print(f"warning: {w}", file=sys.stderr)


def _run_lottie(args: argparse.Namespace) -> int:
    from twofold.export.lottie import write_lottie
    from twofold.export.sources import check_drawn, load_sequence

    out = _check_output(args.output, (".json",), "a Lottie animation")
    kind, sequence = load_sequence(args.source, frames=args.frames, fps=args.fps, pitch=args.pitch,
                                   size=args.size)
    check_drawn(sequence.frames, args.source)
    _warn(sequence.frames)
    size = args.size if args.size is not None else (None if kind == "scene" else 512)
    doc = write_lottie(sequence, out, size=size)
    what = "turntable" if kind == "model" else f"{kind} animation"
    print(f"wrote {out}: a {what} of {doc['op']} frames at {doc['fr']:g} fps, {doc['w']} × {doc['h']} px, "
          f"{len(doc['layers'])} layers")
    return 0


def _run_html(args: argparse.Namespace) -> int:
    from twofold.export.sources import load_model
    from twofold.export.viewer import view_grid, write_viewer

    out = _check_output(args.output, (".html", ".htm"), "a viewer")
    model = load_model(args.model)
    grid = view_grid(model, args.yaw_step, args.pitch_step, args.frames)
    views = write_viewer(model, out, grid, size=args.size, title=model.metadata.name or Path(args.model).stem)
    print(f"wrote {out}: {views} views ({len(grid.yaws)} yaws × {len(grid.pitches)} pitches × "
          f"{len(grid.times)} times), {out.stat().st_size / 1024:.0f} KiB")
    return 0


def add_web_parsers(formats: Any) -> dict[str, Runner]:
    """Add the ``lottie`` and ``html`` subparsers to ``formats``; returns their runners by format name."""
    from twofold.cli import _pitch, _positive_int

    lo = formats.add_parser("lottie", help="a turntable (model) or an animation (scene, sheet) as a Lottie file")
    lo.add_argument("source", metavar="MODEL|SCENE|SHEET", help="a model, scene or sheet file, or a bundled name")
    lo.add_argument("-o", "--output", required=True, help="the Lottie file to write (.json)")
    lo.add_argument("--frames", type=_positive_int, default=None, help="frames in one turn of a model (default: 72)")
    lo.add_argument("--fps", type=_positive_float, default=None,
                    help="frames per second (default: 24 for a model, else the scene's or sheet's)")
    lo.add_argument("--pitch", type=_pitch, default=None, help="degrees, for a model's turntable (default: 10)")
    lo.add_argument("--size", type=_positive_int, default=None,
                    help="pixels of the longer side (default: 512; a scene's own size)")

    ht = formats.add_parser("html", help="a standalone HTML page that turns the model by dragging")
    ht.add_argument("model", help="model file (.json) or the name of a bundled sample")
    ht.add_argument("-o", "--output", required=True, help="the page to write (.html)")
    ht.add_argument("--yaw-step", type=_positive_float, default=15.0, help="degrees between sampled yaws (default: 15)")
    ht.add_argument("--pitch-step", type=_positive_float, default=30.0,
                    help="degrees between sampled pitches, either side of 0 within ±90 (default: 30)")
    ht.add_argument("--size", type=_positive_int, default=512, help="pixels of the longer side (default: 512)")
    ht.add_argument("--frames", type=_positive_int, default=None,
                    help="times sampled over the model's animation (default: 8 if animated, else 1)")
    return {"lottie": _run_lottie, "html": _run_html}
