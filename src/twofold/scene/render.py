"""Rendering a scene: every object posed in the view the camera sees it from, placed, scaled and ordered.

At scene time t (Di Fiore et al. 2001, §3.2.3):

1. the camera's position, aim and lens are read from their tracks (`twofold.scene.camera`);
2. for each object, its position, orientation, scale and model time; its view (yaw, pitch, roll) is the
   split of the object-to-camera rotation into twofold's view convention (`view_of`);
3. the model is posed in that view at its model time, and its drawing is placed with its origin on the
   projection of the object's position, scaled by canvas pixels per world unit there × the object's scale
   (perspective: focal / depth; orthographic: the same everywhere); line widths scale with it;
4. objects are painted far first, by distance from the camera (orthographic: by depth along its axis),
   ties in document order; each model keeps its own paint order inside;
5. the result is one `Frame` on the scene's canvas; a drawable's id is ``"<object id>/<stroke id>"`` and
   its depth is in world units along the camera's view (−distance + scale × the stroke's own depth).

Objects at or behind the camera's plane are not drawn. An object the camera is inside (closer to its
position than its bounding radius, see `twofold.scene.checks`) is left out of the frame with a warning.
Each object is posed with its own previous frame, so that strokes of nearly equal depth keep their order.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Iterator
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from twofold.errors import RenderError
from twofold.evaluate.pose import Evaluator, evaluator_for
from twofold.frame import Drawable, Frame
from twofold.scene.camera import (
    CameraPose,
    focal_length_px,
    look_at_rotation,
    orientation_matrix,
    view_matrix,
    view_of,
)
from twofold.scene.checks import bounding_radius, same_point
from twofold.scene.document import DEFAULT_FOV_DEG, Scene, SceneObject
from twofold.scene.errors import SceneError
from twofold.scene.keyframes import Track, TrackCurve

Size = int | tuple[int, int] | None


@dataclass(frozen=True)
class ObjectView:
    """How one object is seen in one frame: computed, never stored on the scene.

    ``index`` is its place in ``scene.objects``; (``yaw_deg``, ``pitch_deg``, ``roll_deg``) the view its model
    is posed in, at ``model_time``; ``screen_xy`` where its origin is drawn (canvas pixels); ``scale`` canvas
    pixels per model pixel; ``distance`` what orders objects (far first); ``depth`` its distance along the
    camera's axis; ``world_scale`` its own scale (world units per model pixel).
    """

    object_id: str
    index: int
    yaw_deg: float
    pitch_deg: float
    roll_deg: float
    model_time: float
    screen_xy: tuple[float, float]
    scale: float
    distance: float
    depth: float
    world_scale: float


def canvas_size(scene: Scene, size: Size = None) -> tuple[int, int]:
    """The canvas (width, height) in pixels of frames rendered at ``size``.

    ``None``: the scene's output size. An int: the longer side, the output's aspect kept. A pair: exactly
    that (a perspective camera keeps its vertical field of view, so a wider canvas sees more at the sides).
    """
    w, h = scene.output.width, scene.output.height
    if size is None:
        return int(w), int(h)
    if isinstance(size, tuple):
        if (len(size) != 2 or any(isinstance(v, bool) or not isinstance(v, int) or v < 1 for v in size)):
            raise RenderError(f"size {size!r}: expected (width, height), positive whole numbers of pixels")
        return size[0], size[1]
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise RenderError(f"size {size!r}: expected a positive whole number (pixels of the longer side) or "
                          "(width, height)")
    k = size / max(w, h)
    return (size if w >= h else max(1, round(w * k)), size if h >= w else max(1, round(h * k)))


class _CompiledObject(NamedTuple):
    """One object's tracks compiled, its model's evaluator, bounding radius and canvas centre."""

    obj: SceneObject
    position: TrackCurve
    orientation: TrackCurve
    scale: TrackCurve
    model_time: TrackCurve | None
    evaluator: Evaluator
    radius: float
    #: where the evaluator draws the model's origin: its canvas centre
    centre: tuple[float, float]


def _curve(track: Track | None) -> TrackCurve | None:
    return None if track is None else TrackCurve(track)


class SceneRenderer:
    """A scene compiled for rendering on one canvas: track curves, model evaluators and bounding radii."""

    def __init__(self, scene: Scene, size: Size = None) -> None:
        self.scene = scene
        self.width, self.height = canvas_size(scene, size)
        cam = scene.camera
        self._position = TrackCurve(cam.position)
        self._look_at, self._orientation = _curve(cam.look_at), _curve(cam.orientation)
        self._roll, self._fov, self._ortho = _curve(cam.roll), _curve(cam.fov), _curve(cam.ortho_height)
        self._objects = [_CompiledObject(o, TrackCurve(o.position), TrackCurve(o.orientation), TrackCurve(o.scale),
                                         _curve(o.model_time), evaluator_for(o.model), bounding_radius(o.model),
                                         (o.model.canvas.width / 2.0, o.model.canvas.height / 2.0))
                         for o in scene.objects]

    def camera(self, time: float) -> CameraPose:
        """The camera at ``time`` for this canvas.

        Raises
        ------
        SceneError
            A look-at camera that looks at its own position, or a lens out of range, at this time.
        """
        t = np.array([float(time)])
        c = self._position.sample(t)[0]
        if self._look_at is not None:
            target = self._look_at.sample(t)[0]
            if same_point(c[None], target[None])[0]:
                raise SceneError([("/camera/look_at", f"at time {time:g} s the camera looks at its own position")])
            roll = float(self._roll.sample(t)[0, 0]) if self._roll is not None else 0.0
            q = look_at_rotation(c, target, roll)
        elif self._orientation is not None:
            q = view_matrix(*self._orientation.sample(t)[0])
        else:
            q = np.eye(3)
        if self.scene.camera.projection == "perspective":
            fov = float(self._fov.sample(t)[0, 0]) if self._fov is not None else DEFAULT_FOV_DEG
            if not 0.0 < fov < 180.0:
                raise SceneError([("/camera/fov", f"at time {time:g} s the field of view is {fov:g}°; it must "
                                                  "lie between 0 and 180")])
            focal = focal_length_px(fov, self.height)
        else:
            oh = float(self._ortho.sample(t)[0, 0]) if self._ortho is not None else float(self.scene.output.height)
            if not oh > 0.0:
                raise SceneError([("/camera/ortho_height", f"at time {time:g} s ortho_height is {oh:g}; it must "
                                                           "be greater than 0")])
            focal = self.height / oh
        return CameraPose(c, q, self.scene.camera.projection, focal, float(self.width), float(self.height))

    def views(self, time: float) -> tuple[list[ObjectView], list[str]]:
        """The objects seen at ``time`` in paint order (far first), and warnings for those left out."""
        t = np.array([float(time)])
        cam = self.camera(time)
        placed = []
        for oi, c in enumerate(self._objects):
            o, s = c.obj, float(c.scale.sample(t)[0, 0])
            if not s > 0.0:
                raise SceneError([(f"/objects/{oi}/scale", f"object {o.id!r}: at time {time:g} s the scale is "
                                                           f"{s:g}; a scale must be greater than 0")])
            model_time = float(c.model_time.sample(t)[0, 0]) if c.model_time is not None else float(time)
            placed.append((oi, c.position.sample(t)[0], c.orientation.sample(t)[0], s, model_time, c.radius))
        if not placed:
            return [], []
        proj = cam.project(np.array([p[1] for p in placed]))
        views, warnings = [], []
        for j, (oi, where, angles, s, model_time, radius) in enumerate(placed):
            o = self.scene.objects[oi]
            gap = float(np.linalg.norm(where - cam.position))
            if gap < s * radius:
                warnings.append(f"object {o.id!r}: the camera is inside it ({gap:.4g} from its position, within "
                                f"its bounding radius {s * radius:.4g}) at time {time:g} s; left out")
                continue
            if proj.depth[j] <= 0.0:
                continue  # at or behind the camera
            yaw, pitch, roll = view_of(cam, orientation_matrix(*angles), proj.camera_xyz[j])
            views.append(ObjectView(o.id, oi, yaw, pitch, roll, model_time,
                                    (float(proj.xy[j, 0]), float(proj.xy[j, 1])), float(proj.scale[j]) * s,
                                    float(proj.distance[j]), float(proj.depth[j]), s))
        # far first; sorted() is stable, so equal distances keep the document's order
        views = sorted(views, key=lambda v: -v.distance)
        return views, warnings

    def frame(self, time: float, previous: dict[str, Frame] | None = None) -> tuple[Frame, dict[str, Frame]]:
        """The scene at ``time`` as one `Frame`, and each object's own frame (pass them back as ``previous``
        for the next frame: strokes of nearly equal depth then keep their order)."""
        views, warnings = self.views(time)
        previous = previous or {}
        posed: dict[str, Frame] = {}
        drawables: list[Drawable] = []
        for v in views:
            c = self._objects[v.index]
            f = c.evaluator.pose(v.yaw_deg, v.pitch_deg, v.roll_deg, v.model_time, previous=previous.get(v.object_id))
            posed[v.object_id] = f
            offset = np.array(v.screen_xy) - v.scale * np.array(c.centre)
            for d in f.drawables:
                # replace() keeps every other field of the drawable as the model's evaluator made it
                outline = None if d.line_outline is None else d.line_outline * v.scale + offset
                drawables.append(dataclasses.replace(
                    d, stroke_id=f"{v.object_id}/{d.stroke_id}", points=d.points * v.scale + offset,
                    style=dataclasses.replace(d.style, stroke_width=d.style.stroke_width * v.scale),
                    depth=-v.distance + v.world_scale * d.depth, line_outline=outline,
                    clip=tuple(r * v.scale + offset for r in d.clip)))
            warnings += [f"object {v.object_id!r}: {w}" for w in f.warnings]
        out = self.scene.output
        return Frame(float(self.width), float(self.height), out.background, tuple(drawables), time=float(time),
                     warnings=tuple(warnings)), posed


def render_scene_frames(scene: Scene, fps: float | None = None, size: Size = None) -> Iterator[Frame]:
    """The frames of the whole scene, rendered lazily one by one: frame i shows time i / fps.

    ``fps`` defaults to the scene's; ``size`` is as in `canvas_size`. There are `Scene.frame_count` frames.
    """
    rate = _rate(scene, fps)
    renderer = SceneRenderer(scene, size)
    previous: dict[str, Frame] = {}
    for i in range(scene.frame_count(rate)):
        frame, previous = renderer.frame(i / rate, previous)
        yield frame


def scene_frame(scene: Scene, *, frame: int | None = None, time: float | None = None, fps: float | None = None,
                size: Size = None) -> Frame:
    """One frame of the scene: frame number ``frame`` at ``fps`` (default the scene's), or the scene at ``time``
    seconds. Give exactly one of the two.

    Raises
    ------
    RenderError
        Neither or both given, a frame number outside the scene, a time that is not finite.
    """
    if (frame is None) == (time is None):
        raise RenderError("scene_frame: give either frame (a frame number) or time (seconds), not both or neither")
    rate = _rate(scene, fps)
    if frame is not None:
        n = scene.frame_count(rate)
        if isinstance(frame, bool) or not isinstance(frame, int) or not 0 <= frame < n:
            raise RenderError(f"frame {frame!r}: the scene has {n} frames at {rate:g} fps (0..{n - 1})")
        at = frame / rate
    else:
        at = float(time)  # type: ignore[arg-type]
        if not math.isfinite(at):
            raise RenderError(f"time {time!r}: expected a finite number of seconds")
    return SceneRenderer(scene, size).frame(at)[0]


def write_scene(scene: Scene, path: str | os.PathLike[str], fps: float | None = None, size: Size = None,
                progress: object = None) -> int:
    """Render the whole scene to ``path``: ``*.gif``, ``*.mp4`` or a folder of PNG frames (see
    `twofold.render.video.write_animation`), at the canvas size of `canvas_size`. Returns the frames written."""
    from twofold.render.video import animation_kind, write_animation

    animation_kind(path)  # an unknown kind fails before any frame is rendered
    rate = _rate(scene, fps)
    w, h = canvas_size(scene, size)
    return write_animation(render_scene_frames(scene, rate, (w, h)), path, fps=rate, size=max(w, h),
                           progress=progress)  # type: ignore[arg-type]


def _rate(scene: Scene, fps: float | None) -> float:
    rate = scene.fps if fps is None else fps
    if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not math.isfinite(rate) or rate <= 0:
        raise RenderError(f"fps {fps!r}: expected a finite number > 0")
    return float(rate)
