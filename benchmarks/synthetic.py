"""Synthetic models for the benchmarks: blobs at random 3D points, each drawn in three views."""

from __future__ import annotations

import numpy as np

from twofold.evaluate.views import rotation
from twofold.model import KeyDrawing, Model, Stroke, Style

VIEWS = ((0.0, 0.0), (90.0, 0.0), (0.0, -90.0))


def blob_model(n_strokes: int, handles: int = 12, seed: int = 0) -> Model:
    """``n_strokes`` closed spline blobs of ``handles`` points, keys at front, side and top views."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 2.0 * np.pi, handles, endpoint=False)
    strokes = []
    for i in range(n_strokes):
        centre = rng.normal(0.0, 60.0, 3)
        keys = []
        for yaw, pitch in VIEWS:
            c = rotation(yaw, pitch)[:2] @ centre
            rx, ry = rng.uniform(10, 40, 2)
            wobble = 1.0 + 0.1 * np.sin(3 * t + rng.uniform(0, 6))
            pts = np.stack([c[0] + rx * wobble * np.sin(t), c[1] - ry * wobble * np.cos(t)], axis=1)
            keys.append(KeyDrawing(yaw, pitch, pts))
        colour = "#%02x%02x%02x" % tuple(rng.integers(60, 240, 3))
        strokes.append(Stroke(f"blob{i}", tuple(keys), style=Style(fill=colour, stroke="#222222", stroke_width=2.0)))
    return Model(tuple(strokes))


def biped_model(strokes_per_bone: int = 3, seed: int = 0) -> Model:
    """The 20-bone biped of `twofold.skeleton.biped_skeleton` with blobs on every bone, keyed in an arm swing."""
    from twofold.skeleton import Attachment, BoneTrack, RotationKey, SkeletonAnimation, axis_angle, biped_skeleton

    skeleton = biped_skeleton()
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 2.0 * np.pi, 10, endpoint=False)
    strokes = []
    for bone in skeleton.bones:
        for k in range(strokes_per_bone):
            keys = []
            for yaw, pitch in VIEWS:
                c = rotation(yaw, pitch)[:2] @ rng.normal(0.0, 8.0, 3)
                r = rng.uniform(5, 15)
                keys.append(KeyDrawing(yaw, pitch, np.stack([c[0] + r * np.sin(t), c[1] - r * np.cos(t)], axis=1)))
            strokes.append(Stroke(f"{bone.id}-{k}", tuple(keys), bone=Attachment(bone.id),
                                  style=Style(fill="#%02x%02x%02x" % tuple(rng.integers(60, 240, 3)))))
    tracks = tuple(BoneTrack(b.id, (RotationKey(0.0, axis_angle((1, 0, 0), 0.0)),
                                    RotationKey(1.0, axis_angle((1, 0, 0), 30.0))))
                   for b in skeleton.bones[1:6])
    return Model(tuple(strokes), skeleton=skeleton, animation=SkeletonAnimation(tracks))
