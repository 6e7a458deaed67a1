"""What every sample-authoring script does when run: build, check, save, read back, preview."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Iterable
from pathlib import Path

import twofold


def run(argv: list[str] | None, description: str, build: Callable[[], twofold.Model], out: Path, root: Path,
        summary: Callable[[twofold.Model], str], check: Callable[[twofold.Model], Iterable[str]] | None = None,
        preview: Callable[[twofold.Model, Path], Iterable[Path]] | None = None,
        preview_help: str = "also render contact sheets into this folder") -> int:
    """Build the model, print its summary and checks, save it to ``out``, load it back, and preview it."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--preview", type=Path, help=preview_help)
    args = ap.parse_args(argv)
    model = build()
    print(summary(model))
    if check is not None:
        print("\n".join(check(model)))
    twofold.save(model, out)
    again = twofold.load(out)
    assert len(again.strokes) == len(model.strokes)
    print(f"  wrote {out.relative_to(root)}")
    if args.preview and preview is not None:
        for p in preview(again, args.preview):
            print(f"  {p}")
    return 0


def contact_rows(model: twofold.Model, rows: dict[str, list[tuple[float, ...]]], out: Path, prefix: str,
                 columns: Callable[[str], int] = lambda row: 6, cell_size: int = 200,
                 times: bool = False) -> list[Path]:
    """One contact sheet per row of views (yaw, pitch[, time]), each frame posed after the one before."""
    from twofold.render.sheet import write_contact_sheet

    out.mkdir(parents=True, exist_ok=True)
    written = []
    for row, views in rows.items():
        frames, prev = [], None
        for view in views:
            y, p, t = (*view, 0.0)[:3]
            prev = model.pose(yaw=y, pitch=p, time=t, previous=prev)
            frames.append(prev)
        path = out / f"{prefix}_{row}.png"
        labels: str | list[str] = ([f"yaw {y:g}  pitch {p:g}  t {t:.2f}" for y, p, t in views] if times
                                   else "view")
        write_contact_sheet(frames, path, columns=columns(row), cell_size=cell_size, labels=labels)
        written.append(path)
    return written
