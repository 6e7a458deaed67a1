"""`twofold demo`: a bundled sample turned once round (GIF and MP4) and a contact sheet (SVG and PNG)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from twofold.errors import OutputError
from twofold.io.jsonfile import load
from twofold.samples import sample_path

#: the views of the contact sheet: the three drawn views, in-betweens, the back, and views from above
SHEET_VIEWS: tuple[tuple[float, float], ...] = (
    (0, 0), (30, 0), (60, 0), (90, 0),
    (135, 0), (180, 0), (-45, 0), (-90, 0),
    (30, -30), (-30, -45), (20, -70), (0, -90),
)
TURNTABLE_FRAMES = 72
TURNTABLE_PITCH = 10.0


@dataclass(frozen=True)
class DemoResult:
    sample: str
    folder: Path
    files: tuple[tuple[str, Path], ...]


def run_demo(folder: Path, sample: str = "head", size: int = 384, progress: bool = False) -> DemoResult:
    """Render ``sample`` into ``folder`` (created if missing, its parent must exist)."""
    from tqdm import tqdm

    from twofold.render.sheet import write_contact_sheet
    from twofold.render.video import write_animation
    from twofold.turntable import turntable

    if not folder.parent.is_dir():
        raise OutputError(f"{folder}: its folder {folder.parent} does not exist")
    folder.mkdir(exist_ok=True)
    model = load(sample_path(sample))
    frames = [model.pose(yaw, pitch) for yaw, pitch in SHEET_VIEWS]
    files: list[tuple[str, Path]] = []
    for ext in ("svg", "png"):
        path = folder / f"{sample}-views.{ext}"
        write_contact_sheet(frames, path, columns=4, cell_size=size // 2, labels="view")
        files.append((f"contact sheet ({ext.upper()})", path))
    for ext in ("gif", "mp4"):
        path = folder / f"{sample}-turntable.{ext}"
        with tqdm(total=TURNTABLE_FRAMES, unit="frame", desc=f"{sample}-turntable.{ext}", disable=not progress or None) as bar:
            write_animation(turntable(model, TURNTABLE_FRAMES, TURNTABLE_PITCH), path, fps=24, size=size,
                            progress=bar)
        files.append((f"turntable ({ext.upper()})", path))
    return DemoResult(sample, folder, tuple(files))
