"""Skeleton benchmarks: forward kinematics of the 20-bone biped, and a whole skeletal pose for 60 strokes.

The target (issue: skeleton): a 20-bone character with 60 strokes poses at least 1,000 times per second;
the forward kinematics part should take well under 0.3 ms. A "skeletal pose" here is what the skeleton
gives the stroke evaluator for one frame: the keyed rotations sampled at a time, forward kinematics, the
60 strokes' frames (a third weighted across two bones), each stroke's view of the camera, and the
bones' depths. Run: `.venv/bin/python benchmarks/bench_skeleton.py`.
"""

from __future__ import annotations

import sys
from itertools import count

import numpy as np

from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from timing import median_seconds  # noqa: E402
from twofold.skeleton import (  # noqa: E402
    AnimationSampler,
    Attachment,
    BoneTrack,
    RotationKey,
    SkeletonAnimation,
    attachment_frames,
    attachment_table,
    axis_angle,
    biped_skeleton,
    bone_depths,
    camera_rotation,
    pose_skeleton,
    view_of_bone,
)

FK_TARGET_S = 0.3e-3
POSES_TARGET = 1000.0


def main() -> int:
    rng = np.random.default_rng(0)
    sk = biped_skeleton()
    n = len(sk.bones)
    rotations = axis_angle(rng.normal(size=(n, 3)), rng.uniform(-60, 60, n))

    t_fk = median_seconds(lambda: pose_skeleton(sk, rotations, (0.0, 0.0, 0.0)), 5000)

    # every bone keyed every second for ten seconds, squad on half of them
    tracks = tuple(
        BoneTrack(b.id, tuple(RotationKey(float(t), axis_angle(rng.normal(size=3), rng.uniform(-60, 60)))
                              for t in range(11)), "squad" if i % 2 else "slerp")
        for i, b in enumerate(sk.bones))
    sampler = AnimationSampler(sk, SkeletonAnimation(tracks))
    connected = [(b.parent, b.id) for b in sk.bones if b.parent is not None]
    attachments = [Attachment(connected[k % len(connected)], (0.4, 0.6)) if k % 3 == 0
                   else Attachment(sk.bones[k % n].id) for k in range(60)]
    table = attachment_table(sk, attachments)
    camera = camera_rotation(30.0, -10.0)
    times = count()

    def skeletal_pose() -> object:
        t = next(times) * 0.013 % 10.0
        pose = pose_skeleton(sk, sampler.rotations(t))
        frames, origins = attachment_frames(pose, table)
        views = view_of_bone(frames, camera)
        return views, origins, bone_depths(pose.heads, pose.tails, camera)

    t_sample = median_seconds(lambda: sampler.rotations(3.7), 5000)
    t_frames = median_seconds(lambda: attachment_frames(pose_skeleton(sk, rotations), table), 2000) - t_fk
    t_pose = median_seconds(skeletal_pose, 2000)

    rows = [
        ("FK, 20 bones", f"{t_fk * 1e3:.3f} ms ({1 / t_fk:,.0f} poses/s)", "< 0.3 ms",
         "ok" if t_fk < FK_TARGET_S else "MISS"),
        ("sample 20 keyed tracks", f"{t_sample * 1e3:.3f} ms", "", ""),
        ("60 stroke frames (20 blended)", f"{t_frames * 1e3:.3f} ms", "", ""),
        ("skeletal pose, 20 bones, 60 strokes", f"{t_pose * 1e3:.3f} ms ({1 / t_pose:,.0f} poses/s)",
         "≥ 1,000 poses/s", "ok" if 1 / t_pose >= POSES_TARGET else "MISS"),
    ]
    width = [max(len(r[i]) for r in rows) for i in range(4)]
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r, width, strict=True)).rstrip())
    return 0 if all(r[3] != "MISS" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
