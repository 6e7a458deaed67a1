"""The rules a scene keeps over its whole timeline, checked when it is loaded.

Keyframes are checked at the times a render at the scene's own frame rate shows (frame i at i / fps) and
at every key time inside the scene: a smooth track may overshoot between keys, and the camera may pass
through an object although no key puts it there. Rules:

- a look-at camera never looks at its own position;
- a camera is never inside an object: no closer to an object's position than the object's bounding
  radius, ``scale`` × `bounding_radius` of its model (a 2.5D model is a drawing that faces the camera; from
  inside its bounds it has no sensible picture);
- ``scale`` and ``ortho_height`` stay greater than 0 and ``fov`` inside (0, 180) degrees.

A render at another frame rate may show a time that was not checked: there a camera looking at itself, or
a scale or field of view out of range, is a `SceneError`, and an object the camera is inside is left out of
that frame with a warning (see `twofold.scene.render`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from twofold.model.core import Model
from twofold.scene.keyframes import TrackCurve

if TYPE_CHECKING:
    from twofold.scene.document import Scene

Problem = tuple[str, str]

#: a look-at target closer than this (relative to the size of the coordinates) is the camera's position
SAME_POINT_REL = 1e-9


def bounding_radius(model: Model) -> float:
    """The radius (model pixels) of a sphere about the model's origin that holds all of it.

    The largest distance from the origin of any key drawing's control point: each key is the model seen
    in some view, and a projection is never farther from the origin than the point it shows.
    """
    r = 0.0
    for s in model.strokes:
        for k in s.keys:
            if len(k.points):
                r = max(r, float(np.sqrt((np.asarray(k.points) ** 2).sum(axis=1)).max()))
    return r


def sample_times(scene: Scene, fps: float | None = None) -> NDArray[np.float64]:
    """The frame times at ``fps`` (default the scene's) and the key times within the scene, sorted."""
    rate = scene.fps if fps is None else float(fps)
    frames = np.arange(scene.frame_count(rate)) / rate
    length = scene.length
    keys = [k.time for _, t in scene.tracks() for k in t.keys if 0.0 <= k.time <= length]
    return np.unique(np.concatenate([frames, np.array(keys, dtype=np.float64)]))


def same_point(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Rows of (T, 3) arrays that are one point, to round-off."""
    size = np.maximum(1.0, np.maximum(np.abs(a).max(axis=-1), np.abs(b).max(axis=-1)))
    return np.linalg.norm(a - b, axis=-1) <= SAME_POINT_REL * size


def _first(mask: NDArray[np.bool_]) -> int | None:
    hits = np.flatnonzero(mask)
    return int(hits[0]) if len(hits) else None


def _xyz(v: NDArray[np.float64]) -> str:
    return "(" + ", ".join(f"{x:g}" for x in v) + ")"


def timeline_problems(scene: Scene) -> list[Problem]:
    """Every rule of the module notes that the scene breaks, at the first time it breaks it."""
    times = sample_times(scene)
    out: list[Problem] = []
    cam = scene.camera
    position = TrackCurve(cam.position).sample(times)
    if cam.look_at is not None:
        target = TrackCurve(cam.look_at).sample(times)
        i = _first(same_point(position, target))
        if i is not None:
            out.append(("/camera/look_at", f"at time {times[i]:g} s the camera looks at its own position "
                                           f"{_xyz(position[i])}: it has no direction to look in"))
    if cam.fov is not None:
        fov = TrackCurve(cam.fov).sample(times)[:, 0]
        i = _first((fov <= 0.0) | (fov >= 180.0))
        if i is not None:
            out.append(("/camera/fov", f"at time {times[i]:g} s the field of view is {fov[i]:g}°; it must stay "
                                       "between 0 and 180 (a smooth track overshoots its keys: use linear)"))
    if cam.ortho_height is not None:
        h = TrackCurve(cam.ortho_height).sample(times)[:, 0]
        i = _first(h <= 0.0)
        if i is not None:
            out.append(("/camera/ortho_height", f"at time {times[i]:g} s ortho_height is {h[i]:g}; it must "
                                                "stay greater than 0"))
    for oi, o in enumerate(scene.objects):
        scale = TrackCurve(o.scale).sample(times)[:, 0]
        i = _first(scale <= 0.0)
        if i is not None:
            out.append((f"/objects/{oi}/scale", f"object {o.id!r}: at time {times[i]:g} s the scale is "
                                                f"{scale[i]:g}; a scale must stay greater than 0 (a smooth "
                                                "track overshoots its keys: use linear, or move the keys)"))
            continue
        where = TrackCurve(o.position).sample(times)
        radius = bounding_radius(o.model)
        gap = np.linalg.norm(position - where, axis=1)
        i = _first(gap < scale * radius)
        if i is not None:
            out.append(("/camera/position", f"at time {times[i]:g} s the camera is {gap[i]:.4g} from object "
                                            f"{o.id!r} (/objects/{oi}), inside its bounding radius "
                                            f"{scale[i] * radius:.4g} (scale {scale[i]:g} × model radius "
                                            f"{radius:.4g}): keep the camera farther away"))
    return out
