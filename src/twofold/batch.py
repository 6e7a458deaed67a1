"""Batch rendering: many outputs (turntables, sprite sheets, scene videos, sheet animations) from one job.

A job (a JSON file, see ``docs/batch-format.md``, or a list of inputs on the command line) lists the
outputs. Each output's frames are split into chunks rendered by an executor — a
``concurrent.futures.ProcessPoolExecutor`` here, or a Dask cluster's ``Client.get_executor()`` — and
encoded in order in this process by the writers of `twofold.render.video` and
`twofold.export.sprites`, each output written atomically.

Frames that depend on the frame before them (a turntable's and a scene's depth hysteresis) render the
same in any chunking: this process first poses every frame, which is cheap, and hands each chunk the
paint order of the frame before it.

An output is skipped when it is up to date: a sidecar file ``.NAME.twofold-batch.json`` beside it
holds a SHA-256 of everything it was made from (the kind, the settings, the input files' contents —
for a scene its models, for a sheet its SVGs — and twofold's version), written after the output.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import multiprocessing
import os
import sys
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from dataclasses import dataclass, field, replace
from functools import lru_cache
from importlib import resources
from itertools import islice
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from twofold import __version__
from twofold.errors import ProblemsError, TwofoldError
from twofold.frame import Frame
from twofold.io.atomic import write_text_atomic

__all__ = ["BatchError", "BatchItem", "BatchResult", "KINDS", "connect_scheduler", "items_from_args", "load_job",
           "run_batch"]

KINDS: tuple[str, ...] = ("turntable", "sprites", "scene", "sheet")
SCHEMA_FILE = "twofold-batch-v1.schema.json"
#: seconds to wait for a Dask scheduler to answer
CONNECT_TIMEOUT_S = 5
SIDECAR = ".{}.twofold-batch.json"
#: the input each kind reads, and the settings it takes with their defaults (None: the input's own)
SOURCE_FIELD = {"turntable": "model", "sprites": "model", "scene": "scene", "sheet": "sheet"}
SETTINGS: dict[str, dict[str, Any]] = {
    "turntable": {"size": 512, "fps": 24, "transparent": False, "frames": 72, "pitch": 10.0, "time": 0.0},
    "sprites": {"size": 256, "frames": 1, "yaws": 8, "pitches": [0.0], "sprite_format": "atlas", "padding": 2},
    "scene": {"size": None, "fps": None, "transparent": False},
    "sheet": {"size": 512, "fps": None, "transparent": False},
}
DEFAULT_SUFFIX = {"turntable": ".mp4", "sprites": ".png", "scene": ".mp4", "sheet": ".mp4"}


class BatchError(ProblemsError):
    """A batch job that breaks rules of the job format: one line per problem, at its JSON pointer."""

    what = "batch job"


@dataclass(frozen=True)
class BatchItem:
    """One output of a job: what to render (``kind`` from the file ``source``), where, and how."""

    kind: str
    source: str
    #: a file, or a folder ending in a separator
    output: str
    settings: dict[str, Any]
    #: how messages name it: the job's JSON pointer and the output
    label: str


@dataclass
class BatchResult:
    """What a run did with each output: ``done``, ``skipped`` (up to date) and ``failed`` (label, reason)."""

    done: list[tuple[BatchItem, int]] = field(default_factory=list)
    skipped: list[BatchItem] = field(default_factory=list)
    failed: list[tuple[BatchItem, str]] = field(default_factory=list)


# ----------------------------------------------------------------------------------------- the job


@lru_cache(maxsize=1)
def schema() -> dict[str, Any]:
    """The JSON Schema of version 1 of the batch job format."""
    return json.loads(resources.files("twofold.io").joinpath("schema", SCHEMA_FILE).read_text("utf-8"))


def _bundled(kind: str) -> tuple[tuple[str, ...], Callable[[str], Path]]:
    if kind == "scene":
        from twofold.scene import SCENE_SAMPLES, scene_sample_path

        return SCENE_SAMPLES, scene_sample_path
    if kind == "sheet":
        from twofold.samples import SHEET_SAMPLES, sheet_sample_path

        return SHEET_SAMPLES, sheet_sample_path
    from twofold.samples import SAMPLES, sample_path

    return SAMPLES, sample_path


def resolve_source(kind: str, ref: str, base: Path) -> Path | None:
    """The input file ``ref`` (relative to ``base``), or the bundled file of that name; None if neither."""
    path = base / ref
    if path.is_file():
        return path
    names, path_of = _bundled(kind)
    return path_of(ref) if ref in names else None


def _item(kind: str, entry: dict[str, Any], defaults: dict[str, Any], base: Path, out_dir: Path, ptr: str,
          problems: list[tuple[str, str]]) -> BatchItem | None:
    src_field = SOURCE_FIELD[kind]
    allowed = SETTINGS[kind]
    for other in set(SOURCE_FIELD.values()) - {src_field}:
        if other in entry:
            problems.append((f"{ptr}/{other}", f"a {kind} output reads a {src_field!r}, not a {other!r}"))
    for key in entry:
        if key not in allowed and key not in ("kind", "output", *SOURCE_FIELD.values()):
            problems.append((f"{ptr}/{key}", f"{key!r} is not a setting of a {kind} output "
                                             f"(it takes: {', '.join(allowed)})"))
    ref = entry.get(src_field)
    if ref is None:
        problems.append((ptr, f"missing required field {src_field!r} (the {src_field} a {kind} output renders)"))
        return None
    source = resolve_source(kind, ref, base)
    if source is None:
        names, _ = _bundled(kind)
        problems.append((f"{ptr}/{src_field}", f"{ref!r}: no such file, nor a bundled {src_field} "
                                               f"({', '.join(names)})"))
        return None
    settings = {k: entry.get(k, defaults.get(k, v)) for k, v in allowed.items()}
    output = str(out_dir / entry["output"])
    if entry["output"].endswith(("/", os.sep)):
        output += os.sep
    return BatchItem(kind, str(source), output, settings, f"{ptr} ({entry['output']})")


def _output_problems(items: Sequence[BatchItem], pointers: Sequence[str]) -> list[tuple[str, str]]:
    from twofold.render.video import animation_kind

    problems: list[tuple[str, str]] = []
    seen: dict[str, str] = {}
    for item, ptr in zip(items, pointers, strict=True):
        key = os.path.normpath(os.path.abspath(item.output))
        if key in seen:
            problems.append((f"{ptr}/output", f"{item.output} is also the output of {seen[key]}"))
        seen.setdefault(key, ptr)
        if item.kind == "sprites":
            if item.settings["sprite_format"] == "atlas" and Path(item.output).suffix.lower() != ".png":
                problems.append((f"{ptr}/output", f"{item.output}: a sprite atlas is a .png file"))
            continue
        try:
            animation_kind(item.output)
        except TwofoldError as exc:
            problems.append((f"{ptr}/output", str(exc)))
    return problems


def load_job(path: str | os.PathLike[str]) -> list[BatchItem]:
    """Read a batch job file: its outputs, each with its input resolved and its settings complete.

    Raises
    ------
    FileFormatError
        The file cannot be read or is not JSON (with line and column).
    BatchError
        Every problem of the job, each at its JSON pointer: schema, inputs that don't exist, outputs
        of an unknown kind or named twice.
    """
    from twofold.io.jsonfile import document_text, header_problems, parse_json, schema_problems

    p = Path(path)
    doc = parse_json(document_text(p, "a batch job file", "batch job"), str(p))
    problems = header_problems(doc, "twofold-batch", 1, "batch job")
    if problems:
        raise BatchError(problems, str(p))
    problems = schema_problems(doc, schema())
    if problems:
        raise BatchError(problems, str(p))
    base = p.parent
    out_dir = base / doc.get("output_dir", ".")
    defaults = doc.get("defaults", {})
    items: list[BatchItem] = []
    pointers: list[str] = []
    for i, entry in enumerate(doc["outputs"]):
        item = _item(entry["kind"], entry, defaults, base, out_dir, f"/outputs/{i}", problems)
        if item is not None:
            items.append(item)
            pointers.append(f"/outputs/{i}")
    problems += _output_problems(items, pointers)
    if not problems and not out_dir.is_dir():
        problems.append(("/output_dir" if "output_dir" in doc else "", f"output folder {out_dir} does not exist"))
    if problems:
        raise BatchError(problems, str(p))
    return items


def items_from_args(sources: Sequence[str], kind: str, out_dir: str | os.PathLike[str],
                    settings: dict[str, Any], suffix: str | None = None) -> list[BatchItem]:
    """The outputs of ``twofold batch SOURCE… --kind KIND -o DIR``: one per source, ``DIR/STEM.SUFFIX``.

    ``settings`` may hold any setting; those the kind does not take are ignored, missing ones default.
    """
    if kind not in KINDS:
        raise TwofoldError(f"kind {kind!r}: expected one of {', '.join(KINDS)}")
    folder = Path(out_dir)
    if folder.exists() and not folder.is_dir():
        raise TwofoldError(f"{folder}: not a folder")
    ending = suffix or DEFAULT_SUFFIX[kind]
    if not ending.startswith("."):
        ending = "." + ending
    items: list[BatchItem] = []
    problems: list[tuple[str, str]] = []
    pointers: list[str] = []
    for i, ref in enumerate(sources):
        entry = {"kind": kind, SOURCE_FIELD[kind]: ref, "output": f"{Path(ref).stem}{ending}"}
        item = _item(kind, entry, {k: v for k, v in settings.items() if v is not None}, Path("."), folder,
                     f"inputs[{i}]", problems)
        if item is not None:
            items.append(item)
            pointers.append(f"inputs[{i}]")
    problems += _output_problems(items, pointers)
    if problems:
        raise TwofoldError("\n".join(f"{ptr}: {msg}" for ptr, msg in problems))
    # every input is good: the folder is made, as `twofold turntable -o DIR/` makes its own
    folder.mkdir(parents=True, exist_ok=True)
    return items


# ------------------------------------------------------------------------------------- up to date


def _file_digest(h: Any, path: Path) -> None:
    h.update(str(path.name).encode())
    h.update(path.read_bytes())


def input_digest(item: BatchItem) -> str:
    """SHA-256 of what ``item`` is made from: kind, settings, input contents, twofold's version."""
    h = hashlib.sha256()
    h.update(json.dumps({"kind": item.kind, "settings": item.settings, "twofold": __version__,
                         "output": Path(item.output).name}, sort_keys=True).encode())
    source = Path(item.source)
    _file_digest(h, source)
    if item.kind == "scene":
        from twofold.io.jsonfile import document_from_model, dumps
        from twofold.scene import load_scene

        for obj in load_scene(source).objects:  # the models it places, as read
            h.update(dumps(document_from_model(obj.model)).encode())
    elif item.kind == "sheet":
        from twofold.sheet.document import load_sheet

        sheet = load_sheet(source)
        for art in (sheet.front, sheet.back):
            if art.path is not None:
                _file_digest(h, Path(sheet.base) / art.path)
    return h.hexdigest()


def _sidecar(item: BatchItem) -> Path:
    out = Path(os.path.normpath(item.output))
    return out.parent / SIDECAR.format(out.name)


def _written(item: BatchItem) -> list[Path]:
    """The files that must exist for the output to count as written."""
    out = Path(os.path.normpath(item.output))
    if item.kind == "sprites":
        if item.settings["sprite_format"] == "dir":
            from twofold.export.sprites import DIR_JSON

            return [out / DIR_JSON]
        return [out, out.with_suffix(".json")]
    return [out]


def up_to_date(item: BatchItem, digest: str) -> bool:
    """Whether ``item``'s output exists and its sidecar records ``digest``."""
    side = _sidecar(item)
    if not side.is_file() or not all(p.exists() for p in _written(item)):
        return False
    try:
        return bool(json.loads(side.read_text("utf-8")).get("inputs_sha256") == digest)
    except (OSError, ValueError, AttributeError):
        return False


# ----------------------------------------------------------------------------- rendering in chunks


@lru_cache(maxsize=8)
def _loaded(kind: str, source: str, mtime_ns: int) -> Any:
    """The input of ``kind`` read from ``source``, once per process and file version."""
    if kind in ("turntable", "sprites"):
        from twofold.io.jsonfile import load

        return load(source)
    if kind == "scene":
        from twofold.scene import load_scene

        return load_scene(source)
    from twofold.sheet.document import load_sheet
    from twofold.sheet.evaluate import SheetEvaluator

    return SheetEvaluator(load_sheet(source))


def _load(kind: str, source: str) -> Any:
    return _loaded(kind, source, os.stat(source).st_mtime_ns)


def _order_frame(order: Sequence[str] | None) -> Frame | None:
    """A stand-in for a posed frame that carries only its paint order (all `pose` reads of ``previous``)."""
    return None if order is None else Frame(1.0, 1.0, None, (), _order=tuple(order))


@dataclass(frozen=True)
class Chunk:
    """Frames ``start``..``stop`` of one output, as a worker renders them (picklable, small)."""

    kind: str
    source: str
    settings: tuple[tuple[str, Any], ...]
    start: int
    stop: int
    out_kind: str
    width: int
    height: int
    #: the paint order(s) of the frame before ``start`` (the model's, or each scene object's), when known;
    #: when not (``guess``), the worker poses the `WARMUP` frames before ``start`` to find it
    state: Any = None
    guess: bool = False


@dataclass(frozen=True)
class ChunkResult:
    """A chunk's images, the state its first frame was posed with, and the state its last frame leaves."""

    images: list[NDArray[np.uint8]]
    start_state: Any
    end_state: Any


#: frames posed (not drawn) before a chunk to find the paint order it starts from
WARMUP = 6


def render_chunk(chunk: Chunk) -> ChunkResult:
    """Render one chunk's frames: (H, W, 4) uint8 each, exactly as `twofold.render.video.render_for` does."""
    states: list[Any] = []
    images = list(iter_chunk(chunk, states))
    return ChunkResult(images, states[0] if states else None, states[-1] if states else None)


def iter_chunk(chunk: Chunk, states: list[Any] | None = None) -> Iterator[NDArray[np.uint8]]:
    """`render_chunk`, one frame at a time; ``states`` is given the start state, then each frame's."""
    from twofold.render.video import render_for

    s = dict(chunk.settings)
    data = _load(chunk.kind, chunk.source)
    if chunk.kind == "sprites":
        from twofold.export.sprites import SpriteView, render_views

        for v in s["views"][chunk.start:chunk.stop]:
            yield from render_views(data, [SpriteView(*v)], s["size"])
        return
    transparent = bool(s.get("transparent"))
    for frame in _chunk_frames(chunk, data, s, [] if states is None else states):
        yield render_for(chunk.out_kind, frame, chunk.width, chunk.height,  # type: ignore[arg-type]
                         transparent=transparent)


def _chunk_frames(chunk: Chunk, data: Any, s: dict[str, Any], states: list[Any]) -> Iterator[Frame]:
    first = max(0, chunk.start - WARMUP) if chunk.guess else chunk.start
    if chunk.kind == "turntable":
        from twofold.evaluate.pose import evaluator_for
        from twofold.turntable import turntable_yaws

        ev = evaluator_for(data)
        yaws = turntable_yaws(s["frames"])
        previous = None if chunk.guess else _order_frame(chunk.state)
        for i in range(first, chunk.stop):
            if i == chunk.start:
                states.append(None if previous is None else tuple(previous.order))
            previous = ev.pose(yaws[i], s["pitch"], 0.0, s["time"], previous=previous)
            if i >= chunk.start:
                states.append(tuple(previous.order))
                yield previous
    elif chunk.kind == "scene":
        from twofold.scene.render import SceneRenderer

        renderer = SceneRenderer(data, (chunk.width, chunk.height))
        posed: dict[str, Any] = {} if chunk.guess else {k: _order_frame(v) for k, v in (chunk.state or {}).items()}
        for i in range(first, chunk.stop):
            if i == chunk.start:
                states.append({k: tuple(f.order) for k, f in posed.items()} or None)
            frame, posed = renderer.frame(i / s["fps"], posed)
            if i >= chunk.start:
                states.append({k: tuple(f.order) for k, f in posed.items()} or None)
                yield frame
    else:  # a sheet's frames depend on their time only
        for k in range(chunk.start, chunk.stop):
            yield data.frame(min(k / s["fps"], data.duration))


@dataclass
class _Plan:
    """An animation output ready to render: its frame count, pixel size and settings."""

    count: int
    width: int
    height: int
    settings: dict[str, Any]


def _plan(item: BatchItem, out_kind: str) -> _Plan:
    """The frame count and pixel size of an output (posing its first frame at most)."""
    from twofold.render.video import frame_pixels

    s = dict(item.settings)
    data = _load(item.kind, item.source)
    if item.kind == "turntable":
        if not data.strokes:
            raise TwofoldError(f"{item.source}: the model has no strokes: there is nothing to turn")
        canvas = Frame(data.canvas.width, data.canvas.height, None)  # the size of every frame
        w, h = frame_pixels(out_kind, canvas, s["size"])  # type: ignore[arg-type]
        return _Plan(s["frames"], w, h, s)
    if item.kind == "scene":
        from twofold.scene.render import canvas_size

        s["fps"] = float(s["fps"] or data.fps)
        cw, ch = canvas_size(data, s["size"])
        w, h = frame_pixels(out_kind, Frame(float(cw), float(ch), None), max(cw, ch))  # type: ignore[arg-type]
        return _Plan(data.frame_count(s["fps"]), w, h, s)
    s["fps"] = float(s["fps"] or data.sheet.output.fps)
    w, h = frame_pixels(out_kind, data.frame(0.0), s["size"])  # type: ignore[arg-type]
    return _Plan(max(1, round(data.duration * s["fps"])) + 1, w, h, s)


def _chunks(count: int, workers: int) -> list[tuple[int, int]]:
    # a few chunks per worker balance uneven frames; long chunks keep the warm-up posing small
    size = max(1, math.ceil(count / (max(1, workers) * 3)))
    return [(a, min(count, a + size)) for a in range(0, count, size)]


def _in_order(executor: Executor, chunks: Sequence[Chunk], window: int) -> Iterator[NDArray[np.uint8]]:
    """The chunks' images in frame order, at most ``window`` chunks in flight.

    A chunk whose worker guessed its start state wrongly (the warm-up did not reach the order the
    frames before it really leave) is rendered again here, from the right state: the frames are then
    exactly those of one long run.
    """
    pending: deque[Future[ChunkResult]] = deque()
    it = iter(chunks)
    for c in islice(it, window):
        pending.append(executor.submit(render_chunk, c))
    expected: Any = None  # the state the previous chunk's last frame left
    try:
        for chunk in chunks:
            result = pending.popleft().result()
            nxt = next(it, None)
            if nxt is not None:
                pending.append(executor.submit(render_chunk, nxt))
            if result.start_state != expected:
                result = render_chunk(replace(chunk, state=expected, guess=False))
            expected = result.end_state
            yield from result.images
    finally:
        for fut in pending:
            fut.cancel()


def _images(item: BatchItem, chunks: Sequence[Chunk], executor: Executor | None,
            window: int) -> Iterator[NDArray[np.uint8]]:
    if executor is None:  # one chain in this process, posed once, as the one-by-one commands do
        for chunk in chunks:
            yield from iter_chunk(chunk)
    else:
        yield from _in_order(executor, chunks, window)


def _settings_key(settings: dict[str, Any]) -> tuple[tuple[str, Any], ...]:
    return tuple((k, tuple(v) if isinstance(v, list) else v) for k, v in sorted(settings.items()))


def _render_item(item: BatchItem, executor: Executor | None, workers: int, progress: Any) -> int:
    window = 2 * max(1, workers)
    if item.kind == "sprites":
        return _render_sprites(item, executor, workers, window, progress)
    from twofold.render.video import check_animation_args, write_images

    s = item.settings
    fps_check = s["fps"] or 24  # the input's own rate is checked by its reader
    out_kind, _ = check_animation_args(item.output, fps_check, s["size"] or 1)
    plan = _plan(item, out_kind)
    bounds = _chunks(plan.count, workers) if executor is not None else [(0, plan.count)]
    settings = _settings_key(plan.settings)
    chunks = [Chunk(item.kind, item.source, settings, a, b, out_kind, plan.width, plan.height, guess=a > 0)
              for a, b in bounds]
    transparent = bool(plan.settings.get("transparent"))
    opaque = out_kind == "png-folder" and not transparent and _opaque_background(item)
    return write_images(_images(item, chunks, executor, window), item.output, plan.settings["fps"], progress,
                        transparent=transparent, opaque=opaque)


def _opaque_background(item: BatchItem) -> bool:
    from twofold.render.color import paint_color

    data = _load(item.kind, item.source)
    background = (data.canvas.background if item.kind == "turntable" else data.output.background
                  if item.kind == "scene" else data.sheet.output.background)
    colour = paint_color(background)
    return colour is not None and colour[3] >= 1.0


def _render_sprites(item: BatchItem, executor: Executor | None, workers: int, window: int,
                    progress: Any) -> int:
    from twofold.export.sprites import SpriteView, write_sprites

    s = item.settings
    model = _load(item.kind, item.source)

    def render(views: list[SpriteView]) -> list[NDArray[np.uint8]]:
        table = tuple((v.name, v.yaw_deg, v.pitch_deg, v.time) for v in views)
        settings = (("size", s["size"]), ("views", table))
        chunks = [Chunk("sprites", item.source, settings, a, b, "png-folder", 0, 0)
                  for a, b in _chunks(len(views), workers)]
        out = []
        for image in _images(item, chunks, executor, window):
            out.append(image)
            if progress is not None:
                progress.update(1)
        return out

    sheet = write_sprites(model, item.output, yaws=s["yaws"], pitches=s["pitches"], frames=s["frames"],
                          size=s["size"], fmt=s["sprite_format"], padding=s["padding"], render=render)
    return sheet.cells


def frame_total(item: BatchItem) -> int | None:
    """How many frames ``item`` renders, when known without loading its input (for a progress bar)."""
    s = item.settings
    if item.kind == "turntable":
        return int(s["frames"])
    if item.kind == "sprites":
        return int(s["yaws"]) * len(s["pitches"]) * int(s["frames"])
    return None


# ---------------------------------------------------------------------------------------- running


def connect_scheduler(address: str, timeout_s: float = CONNECT_TIMEOUT_S) -> Any:
    """A Dask ``Client`` of the scheduler at ``address`` (``tcp://HOST:PORT``), within ``timeout_s`` seconds.

    Raises
    ------
    TwofoldError
        Dask is not installed (saying how to install it), or the scheduler does not answer in time.
    """
    try:
        from distributed import Client
    except ImportError:
        raise TwofoldError("--scheduler needs Dask's distributed scheduler, which is not installed: "
                           "pip install 'twofold[dask]'") from None
    if "://" not in address:
        raise TwofoldError(f"scheduler {address!r}: expected an address like tcp://HOST:PORT")
    try:
        return Client(address, timeout=f"{timeout_s}s")
    except (OSError, TimeoutError) as exc:
        raise TwofoldError(f"scheduler {address}: no answer within {timeout_s:g} s ({exc}); is a dask scheduler "
                           f"running there, and is the port open?") from None
    except ValueError as exc:
        raise TwofoldError(f"scheduler {address!r}: {exc}") from None


@contextlib.contextmanager
def _local_pool(item: BatchItem, workers: int) -> Iterator[Executor]:
    """A process pool for one output, started after its input is read and compiled here.

    Where processes start by forking (Linux), each worker then begins with the input and its evaluator
    already built, instead of building them again: for a model that takes longer than many frames.
    """
    data = _load(item.kind, item.source)
    if item.kind in ("turntable", "sprites"):
        from twofold.evaluate.pose import evaluator_for

        evaluator_for(data)
    elif item.kind == "scene":
        from twofold.evaluate.pose import evaluator_for

        for obj in data.objects:
            evaluator_for(obj.model)
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork") if "fork" in methods else None
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context)
    try:
        yield pool
    finally:
        pool.shutdown(cancel_futures=True)


def run_batch(items: Sequence[BatchItem], *, workers: int = 1, executor: Executor | None = None,
              force: bool = False, progress: Any = None,
              report: Callable[[str], object] | None = None) -> BatchResult:
    """Render every item; a failing item is reported and the others still run.

    Parameters
    ----------
    workers : int
        Processes for a local `ProcessPoolExecutor` (1: render in this process); with ``executor``,
        how many chunks to keep in flight per output.
    executor : concurrent.futures.Executor, optional
        Where chunks render instead (a Dask ``Client.get_executor()``); it is not shut down here.
    force : bool
        Render outputs that are up to date too.
    progress : tqdm-like, optional
        ``update(1)`` per frame; ``set_description(label)`` (if it has one) as each output starts.
    report : callable, optional
        Told one line per output as it finishes: wrote, skipped or failed (with the reason).
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise TwofoldError(f"workers {workers!r}: expected a whole number ≥ 1")
    say = report or (lambda line: None)
    result = BatchResult()
    for item in items:
        if hasattr(progress, "set_description"):
            progress.set_description(Path(item.output).name)
        try:
            digest = input_digest(item)
            if not force and up_to_date(item, digest):
                result.skipped.append(item)
                if progress is not None and frame_total(item):
                    progress.update(frame_total(item))
                say(f"skipped {item.output} (up to date)")
                continue
            if executor is None and workers > 1:
                with _local_pool(item, workers) as pool:
                    n = _render_item(item, pool, workers, progress)
            else:
                n = _render_item(item, executor, workers, progress)
            write_text_atomic(_sidecar(item), json.dumps({"inputs_sha256": digest, "kind": item.kind,
                                                          "source": item.source}, indent=1) + "\n")
        except (TwofoldError, OSError) as exc:
            reason = str(exc) if not isinstance(exc, OSError) or not exc.filename else \
                f"{exc.filename}: {exc.strerror or exc}"
            result.failed.append((item, reason))
            say(f"FAILED {item.label}: {reason}")
        except Exception as exc:  # a bug in one output must not cost the others: report it and go on
            reason = f"{type(exc).__name__}: {exc}"
            result.failed.append((item, reason))
            say(f"FAILED {item.label}: {reason}")
        else:
            result.done.append((item, n))
            say(f"wrote {item.output} ({n} {'cells' if item.kind == 'sprites' else 'frames'})")
    return result


def print_summary(result: BatchResult) -> None:
    """One closing line on stderr: how many written, skipped and failed."""
    print(f"batch: {len(result.done)} written, {len(result.skipped)} up to date, {len(result.failed)} failed",
          file=sys.stderr)


def add_batch_arguments(b: Any, positive_int: Callable[[str], int], pitch: Callable[[str], float]) -> None:
    """The ``twofold batch`` options, on the argparse parser ``b``."""
    b.add_argument("inputs", nargs="+", metavar="JOB.json | INPUT",
                   help="a batch job file; or, with --kind, models, scenes or sheets (files or bundled names)")
    b.add_argument("--kind", choices=KINDS, help="what to make of each INPUT: turntable, sprites, scene or sheet")
    b.add_argument("-o", "--output", help="with --kind: the folder for the outputs, one per INPUT (NAME.mp4, …)")
    b.add_argument("--suffix", help="with --kind: the outputs' suffix (.mp4, .webm, .apng, .gif; sprites: .png)")
    b.add_argument("--frames", type=positive_int, help="with --kind: frames of a turntable, times of sprites")
    b.add_argument("--pitch", type=pitch, help="with --kind turntable: degrees (default: 10)")
    b.add_argument("--size", type=positive_int, help="with --kind: pixels of the longer side")
    b.add_argument("--fps", type=positive_int, help="with --kind: frames per second")
    b.add_argument("--transparent", action="store_true", default=None,
                   help="with --kind: no background where the format has alpha")
    b.add_argument("--workers", type=positive_int, default=1,
                   help="processes to render frames in (default: 1); with --scheduler, chunks in flight")
    b.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="render on this Dask cluster instead")
    b.add_argument("--force", action="store_true", help="render outputs that are up to date too")
    b.add_argument("--no-progress", action="store_true", help="don't show a progress bar")


def run_command(args: Any) -> int:
    """``twofold batch``: read the job, render it (here or on a cluster), report each output; 1 if any failed."""
    from tqdm import tqdm

    if args.kind is None:
        extra = [f"--{k}" for k in ("output", "suffix", "frames", "pitch", "size", "fps", "transparent")
                 if getattr(args, k) is not None]
        if len(args.inputs) != 1 or extra:
            raise TwofoldError("give one batch job file, or inputs with --kind (turntable, sprites, scene, sheet)"
                               + (f"; {', '.join(extra)} go with --kind" if extra else ""))
        items = load_job(args.inputs[0])
    else:
        if args.output is None:
            raise TwofoldError("--kind needs -o DIR, the folder for the outputs")
        settings = {"frames": args.frames, "pitch": args.pitch, "size": args.size, "fps": args.fps,
                    "transparent": args.transparent}
        items = items_from_args(args.inputs, args.kind, args.output, settings, args.suffix)
    client = connect_scheduler(args.scheduler) if args.scheduler else None
    try:
        executor = client.get_executor() if client is not None else None
        totals = [frame_total(i) for i in items]
        total = None if any(t is None for t in totals) else sum(t or 0 for t in totals)
        with tqdm(total=total, unit="frame", desc="batch", disable=args.no_progress or None,
                  file=sys.stderr) as bar:
            result = run_batch(items, workers=args.workers, executor=executor, force=args.force, progress=bar,
                               report=lambda line: bar.write(line, file=sys.stdout))
    finally:
        if client is not None:
            client.close()
    print_summary(result)
    return 1 if result.failed else 0
