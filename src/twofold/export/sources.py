"""What an export reads: a model, a scene or a double-sided sheet, named by a file or a bundled name,
and the frames each one shows over time (a turntable, or the animation)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from twofold.errors import TwofoldError
from twofold.frame import Frame
from twofold.model.core import Model

SourceKind = Literal["model", "scene", "sheet"]


@dataclass(frozen=True)
class FrameSequence:
    """Frames shown one after another at ``fps``.

    ``loop``: the sequence is a cycle (a turntable), so the frame after the last one is the first again.
    """

    frames: tuple[Frame, ...]
    fps: float
    loop: bool
    name: str


def _declared_format(path: Path) -> object:
    try:
        head = json.loads(path.read_text("utf-8-sig"))
    except (OSError, ValueError):
        return None  # the reader of the kind it is taken for says what is wrong with it
    return head.get("format") if isinstance(head, dict) else None


def source_kind(ref: str) -> tuple[SourceKind, Path]:
    """Whether ``ref`` names a model, a scene or a sheet, and its file.

    A file says what it holds by its ``"format"``; a name that is no file is looked up among the bundled
    samples, scenes and sheets, in that order.
    """
    from twofold.samples import SAMPLES, SHEET_SAMPLES, sample_path, sheet_sample_path
    from twofold.scene import SCENE_SAMPLES, scene_sample_path

    path = Path(ref)
    if not path.exists():
        if ref in SAMPLES:
            return "model", sample_path(ref)
        if ref in SCENE_SAMPLES:
            return "scene", scene_sample_path(ref)
        if ref in SHEET_SAMPLES:
            return "sheet", sheet_sample_path(ref)
        known = ", ".join((*SAMPLES, *SCENE_SAMPLES, *SHEET_SAMPLES))
        raise TwofoldError(f"{ref}: no such file, and no bundled model, scene or sheet of that name ({known})")
    declared = _declared_format(path)
    if declared == "twofold-scene":
        return "scene", path
    if declared == "twofold-sheet":
        return "sheet", path
    return "model", path


def load_model(ref: str) -> Model:
    """The model of file or bundled name ``ref``, checked to have something to draw."""
    from twofold.io.jsonfile import load

    kind, path = source_kind(ref)
    if kind != "model":
        raise TwofoldError(f"{ref}: this is a {kind}, and this export takes a model")
    model = load(path)
    if not model.strokes:
        raise TwofoldError(f"{ref}: the model has no strokes: there is nothing to export")
    return model


def model_length(model: Model) -> float:
    """Seconds of a model's own animation: the latest key time of its strokes and skeleton (0: a still)."""
    times = [k.time for s in model.strokes for k in s.keys]
    if model.animation is not None:
        times += [k.time for t in model.animation.tracks for k in t.keys]
        times += [k.time for g in model.animation.goals for k in g.target.keys]
    return max([0.0, *times])


def turntable_sequence(model: Model, frames: int, pitch: float, time: float = 0.0, fps: float = 24.0,
                       name: str = "turntable") -> FrameSequence:
    """One turn of ``model`` in ``frames`` frames at ``pitch``°, posed with hysteresis (a loop)."""
    from twofold.turntable import turntable

    return FrameSequence(tuple(turntable(model, frames=frames, pitch=pitch, time=time)), float(fps), True, name)


def load_sequence(ref: str, *, frames: int | None = None, fps: float | None = None, pitch: float | None = None,
                  size: int | None = None) -> tuple[SourceKind, FrameSequence]:
    """The frames of ``ref`` over time: a model's turntable, a scene's or a sheet's animation.

    ``frames`` and ``pitch`` belong to turntables; a scene's or sheet's frame count follows from its
    length and ``fps`` (default: its own). ``size`` is the longer side of a scene's canvas.

    Raises
    ------
    TwofoldError
        An option that does not apply to what ``ref`` holds, an empty model, a file that does not read.
    """
    kind, path = source_kind(ref)
    if kind == "model":
        model = load_model(ref)
        return kind, turntable_sequence(model, frames if frames is not None else 72,
                                        pitch if pitch is not None else 10.0, fps=fps or 24.0,
                                        name=model.metadata.name or path.stem)
    for option, value in (("--frames", frames), ("--pitch", pitch)):
        if value is not None:
            raise TwofoldError(f"{ref}: {option} applies to a model's turntable; a {kind}'s frames follow from its "
                               "length and --fps")
    if kind == "scene":
        from twofold.scene import load_scene, render_scene_frames
        from twofold.scene.render import canvas_size

        scene = load_scene(path)
        if not scene.objects:
            raise TwofoldError(f"{ref}: the scene has no objects: there is nothing to export")
        rate = float(fps or scene.fps)
        shown = tuple(render_scene_frames(scene, rate, canvas_size(scene, size)))
        return kind, FrameSequence(shown, rate, False, scene.metadata.name or path.stem)
    from twofold.sheet.document import load_sheet
    from twofold.sheet.evaluate import SheetEvaluator

    ev = SheetEvaluator(load_sheet(path))
    rate = float(fps or ev.sheet.output.fps)
    count = max(1, round(ev.duration * rate)) + 1
    shown = tuple(ev.frame(min(k / rate, ev.duration)) for k in range(count))
    return kind, FrameSequence(shown, rate, False, ev.sheet.name or path.stem)


def check_drawn(frames: Sequence[Frame], ref: str) -> None:
    """Raise when no frame of ``frames`` draws anything (every stroke hidden)."""
    if not any(f.drawables for f in frames):
        raise TwofoldError(f"{ref}: no frame draws anything: there is nothing to export")
