"""3D skeletons for 2.5D characters (Di Fiore et al. 2001, level 2).

Bones in a hierarchy carry the strokes of a character; the animator keys the bones' rotations (or
places their ends by IK), and each stroke is then drawn from the view of the camera relative to its
bone, in an order that comes from the bones' depths.

Conventions (twofold's object space: x right, y down, z toward the viewer of the front view):

- Rotations are unit quaternions (w, x, y, z), Hamilton product, acting as q·v·q* (`quaternions`).
- A bone's *frame* is its parent's frame turned by its rest orientation and then by its pose rotation;
  its head is the frame's origin, its tail ``head + R·(direction·length)`` (`bones`).
- A camera with rotation C sees world points x as C·x; a bone's strokes are seen as the view
  C·R = Rz(roll)·Rx(pitch)·Ry(yaw) (`views`). Depth is the z of C·x, larger is nearer (`ordering`).
- Angles in the public API are degrees; radians only inside the kernels.

Authored data (frozen dataclasses): `Bone`, `Skeleton`, `HingeLimit`, `ConeLimit`, `RotationKey`,
`BoneTrack`, `SkeletonAnimation`, `IKGoal`, `Attachment`, `BoneOrderOverride`. Computed state, built once per
skeleton and never stored on it: `SkeletonRig` (`rig_for`), `AnimationSampler`, `AttachmentTable`,
`BoneOrderRules`.
"""

from twofold.skeleton.attachments import (
    Attachment,
    AttachmentTable,
    attachment_frame,
    attachment_frames,
    attachment_table,
    blend_frames,
)
from twofold.skeleton.biped import biped_skeleton
from twofold.skeleton.bones import Bone, Skeleton
from twofold.skeleton.goals import GoalReport, IKGoal
from twofold.skeleton.ik import IKResult, TwoBoneSolution, solve_chain, solve_two_bone, two_bone_ik
from twofold.skeleton.keyframes import (
    AnimationSampler,
    BoneTrack,
    RotationKey,
    SkeletonAnimation,
    interpolate_keys,
)
from twofold.skeleton.kinematics import SkeletonPose, SkeletonRig, pose_rotations, pose_skeleton, rig_for
from twofold.skeleton.limits import ConeLimit, HingeLimit
from twofold.skeleton.ordering import (
    BoneOrderOverride,
    BoneOrderRules,
    active_overrides,
    bone_depths,
    bone_order_rules,
    bone_paint_order,
)
from twofold.skeleton.quaternions import axis_angle, quat_from_matrix, quat_to_matrix, slerp, squad
from twofold.skeleton.views import camera_rotation, view_of_bone

__all__ = [
    "AnimationSampler",
    "Attachment",
    "AttachmentTable",
    "Bone",
    "BoneOrderOverride",
    "BoneOrderRules",
    "BoneTrack",
    "ConeLimit",
    "GoalReport",
    "HingeLimit",
    "IKGoal",
    "IKResult",
    "RotationKey",
    "Skeleton",
    "SkeletonAnimation",
    "SkeletonPose",
    "SkeletonRig",
    "TwoBoneSolution",
    "active_overrides",
    "attachment_frame",
    "attachment_frames",
    "attachment_table",
    "axis_angle",
    "biped_skeleton",
    "blend_frames",
    "bone_depths",
    "bone_order_rules",
    "bone_paint_order",
    "camera_rotation",
    "interpolate_keys",
    "pose_rotations",
    "pose_skeleton",
    "quat_from_matrix",
    "quat_to_matrix",
    "rig_for",
    "slerp",
    "solve_chain",
    "solve_two_bone",
    "squad",
    "two_bone_ik",
    "view_of_bone",
]
