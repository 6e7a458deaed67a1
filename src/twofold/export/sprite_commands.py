"""The ``twofold export sprites`` subcommand: parse, call `twofold.export.sprites`, print."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from twofold.errors import TwofoldError

Runner = Callable[[argparse.Namespace], int]


def _pitches(text: str) -> list[float]:
    from twofold.cli import _pitch

    return [_pitch(p.strip()) for p in text.split(",") if p.strip()] or [0.0]


def add_sprites_parser(formats: Any) -> dict[str, Runner]:
    """Add ``sprites`` to the export subparsers; returns its runner by name."""
    from twofold.cli import _positive_int

    sp = formats.add_parser("sprites", help="a sprite sheet: trimmed views packed in one atlas PNG + TexturePacker JSON")
    sp.add_argument("model", help="model file (.json) or the name of a bundled sample")
    sp.add_argument("-o", "--output", required=True,
                    help="atlas.png (its JSON goes beside it as atlas.json), or a folder with --format dir")
    sp.add_argument("--yaws", type=_positive_int, default=8, help="views once round, from the front (default: 8)")
    sp.add_argument("--pitches", type=_pitches, default=[0.0], metavar="P1,P2,…",
                    help="pitches in degrees, each a row of views (default: 0)")
    sp.add_argument("--frames", type=_positive_int, default=1,
                    help="times spread over the model's animation, both ends included (default: 1, the start)")
    sp.add_argument("--size", type=_positive_int, default=256, help="pixels of the longer side of a view (default: 256)")
    sp.add_argument("--format", dest="sprite_format", choices=("atlas", "dir"), default="atlas",
                    help="one packed atlas (default), or one PNG per view in a folder")
    sp.add_argument("--padding", type=int, default=2, help="transparent pixels between cells (default: 2)")
    return {"sprites": _run_sprites}


def _run_sprites(args: argparse.Namespace) -> int:
    from twofold.cli import _load
    from twofold.export.sprites import write_sprites

    out = Path(args.output)
    if args.sprite_format == "atlas" and out.suffix.lower() != ".png":
        raise TwofoldError(f"{out}: a sprite atlas is a .png file, not {out.suffix or '(no extension)'!r} "
                           f"(or use --format dir for a folder)")
    model = _load(args.model)
    sheet = write_sprites(model, out, yaws=args.yaws, pitches=args.pitches, frames=args.frames, size=args.size,
                          fmt=args.sprite_format, padding=args.padding)
    if args.sprite_format == "atlas":
        print(f"wrote {out} ({sheet.width} × {sheet.height} px, {sheet.cells} cells) and {sheet.json_path}")
    else:
        print(f"wrote {sheet.cells} PNGs and {sheet.json_path} into {out}/")
    if sheet.cells > 1 and sheet.width * sheet.height > 4096 * 4096:
        print("warning: the atlas is larger than 4096 × 4096, more than many GPUs take as one texture",
              file=sys.stderr)
    return 0
