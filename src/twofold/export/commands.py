"""The `twofold export FORMAT ...` command line: one subparser per format, each run by its own function."""

from __future__ import annotations

import argparse
from typing import Any, Callable

# format name -> the function that runs it; filled in by add_export_parsers
_RUNNERS: dict[str, Callable[[argparse.Namespace], int]] = {}


def add_export_parsers(formats: Any) -> None:
    """Add one subparser per export format to `formats` (an argparse subparsers action)."""
    from twofold.export.web_commands import add_web_parsers

    _RUNNERS.update(add_web_parsers(formats))
    from twofold.export.sprite_commands import add_sprites_parser

    _RUNNERS.update(add_sprites_parser(formats))


def run_export(args: argparse.Namespace) -> int:
    """Run the export named by `args.format`."""
    return _RUNNERS[args.format](args)
