"""Scenes: 2.5D models placed in a 3D world with a virtual camera, both keyframed in time.

Di Fiore, Schaeken, Elens and Van Reeth, *Automatic in-betweening in computer assisted animation by
exploiting 2.5D modelling techniques* (2001), §3.2.3: the animator keys the position and orientation of
objects and of the camera; each frame computes every object's view angles relative to the camera and
poses the model there. The file format is ``docs/scene-format.md``; the conventions are in
`twofold.scene.camera`. ::

    from twofold.scene import load_scene, scene_sample_path, write_scene
    scene = load_scene(scene_sample_path("house-flyby"))
    write_scene(scene, "flyby.mp4")
"""

from __future__ import annotations

from pathlib import Path

from twofold.scene.camera import CameraPose, view_angles, view_matrix
from twofold.scene.document import (
    Camera,
    Output,
    Scene,
    SceneObject,
    document_from_scene,
    load_scene,
    loads_scene,
    save_scene,
    scene_problems,
    validate_scene,
)
from twofold.samples import bundled_names, bundled_path
from twofold.scene.errors import SceneError
from twofold.scene.keyframes import Key, Track
from twofold.scene.render import (
    ObjectView,
    SceneRenderer,
    canvas_size,
    render_scene_frames,
    scene_frame,
    write_scene,
)

#: the names of the bundled sample scenes, sorted
SCENE_SAMPLES: tuple[str, ...] = bundled_names("scenes")


def scene_sample_path(name: str) -> Path:
    """The file of the bundled sample scene ``name`` (one of `SCENE_SAMPLES`); unknown names list the known."""
    return bundled_path(name, "scenes", "sample scene", SCENE_SAMPLES)



__all__ = [
    "Camera", "CameraPose", "Key", "ObjectView", "Output", "SCENE_SAMPLES", "Scene", "SceneError", "SceneObject",
    "SceneRenderer", "Track", "canvas_size", "document_from_scene", "load_scene", "loads_scene",
    "render_scene_frames", "save_scene", "scene_frame", "scene_problems", "scene_sample_path", "validate_scene",
    "view_angles", "view_matrix", "write_scene",
]
