"""The skeleton part of the model file: bones, limits, rotation tracks, and strokes' bones.

```
"skeleton": {
  "bones": [{"id": "arm", "parent": "body", "head": [x, y, z], "rotation": [w, x, y, z], "length": 40,
             "direction": [0, 1, 0], "relative_to": "tail" | "frame",
             "limit": {"hinge": {"axis": [x, y, z], "min": -90, "max": 90}}
                    | {"cone": {"max_swing": 45, "min_twist": -30, "max_twist": 30}}}],
  "animation": [{"bone": "arm", "interpolation": "slerp" | "squad",
                 "keys": [{"time": 0, "rotation": [w, x, y, z]}]}],
  "overrides": [{"id": "hand-in-front", "front": "hand", "behind": "hip", "region": [[yaw, pitch], ...],
                 "time": [start, end]}],
  "ik": [{"id": "reach", "chain": ["upper", "fore"], "solver": "chain" | "two-bone", "bend": [x, y, z],
          "target": [x, y, z] | {"interpolation": "linear" | "smooth",
                                 "keys": [{"time": 0, "value": [x, y, z], "easing": "in-out"}]}}]
}
stroke: "bone": "arm"  |  {"bones": ["upper", "fore"], "weights": [0.3, 0.7]}
```
Rotations are unit quaternions (w, x, y, z); see `twofold.skeleton` for their meaning.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from twofold.errors import ModelError

Problem = tuple[str, str]


def skeleton_from_document(doc: dict[str, Any]):  # noqa: ANN201
    """(Skeleton, SkeletonAnimation | None) of a document's ``skeleton``, or (None, None)."""
    from twofold.skeleton import Bone, BoneTrack, ConeLimit, HingeLimit, RotationKey, Skeleton, SkeletonAnimation

    sk = doc.get("skeleton")
    if sk is None:
        return None, None
    bones = []
    for b in sk["bones"]:
        limit: HingeLimit | ConeLimit | None = None
        if "limit" in b:
            lim = b["limit"]
            if "hinge" in lim:
                h = lim["hinge"]
                limit = HingeLimit(tuple(h["axis"]), float(h.get("min", -180.0)), float(h.get("max", 180.0)))
            else:
                c = lim["cone"]
                limit = ConeLimit(float(c["max_swing"]), float(c.get("min_twist", -180.0)),
                                  float(c.get("max_twist", 180.0)))
        bones.append(Bone(b["id"], b.get("parent"), np.array(b.get("head", [0, 0, 0]), float),
                          np.array(b.get("rotation", [1, 0, 0, 0]), float), float(b.get("length", 0.0)),
                          np.array(b.get("direction", [0, 1, 0]), float), b.get("relative_to", "tail"), limit,
                          b.get("name")))
    skeleton = Skeleton(tuple(bones))
    tracks = tuple(BoneTrack(t["bone"], tuple(RotationKey(float(k["time"]), np.array(k["rotation"], float))
                                              for k in t["keys"]), t.get("interpolation", "slerp"))
                   for t in sk.get("animation", []))
    goals = goals_from_document(sk.get("ik", []))
    return skeleton, (SkeletonAnimation(tracks, goals) if tracks or goals else None)


def goals_from_document(entries: list[dict[str, Any]]) -> tuple[Any, ...]:
    """The `twofold.skeleton.goals.IKGoal` of each entry of a skeleton's ``ik`` list."""
    from twofold.scene.keyframes import track_from_document
    from twofold.skeleton.goals import IKGoal

    return tuple(IKGoal(tuple(g["chain"]), track_from_document(g["target"]), g.get("solver", "chain"),
                        tuple(g["bend"]) if "bend" in g else None, g.get("id")) for g in entries)


def overrides_from_document(doc: dict[str, Any]) -> tuple[Any, ...]:
    """The skeleton's bone order overrides (`twofold.skeleton.BoneOrderOverride`), in file order."""
    from twofold.model.core import Region
    from twofold.skeleton import BoneOrderOverride

    return tuple(BoneOrderOverride(o["front"], o["behind"],
                                   Region(np.array(o["region"], float)) if "region" in o else None,
                                   (float(o["time"][0]), float(o["time"][1])) if "time" in o else None, o.get("id"))
                 for o in doc.get("skeleton", {}).get("overrides", []))


def attachment_from_document(value: Any):  # noqa: ANN201
    from twofold.skeleton import Attachment

    if value is None:
        return None
    if isinstance(value, str):
        return Attachment(value)
    return Attachment(tuple(value["bones"]), tuple(float(w) for w in value["weights"]))


def skeleton_problems(doc: dict[str, Any]) -> list[Problem]:
    """The skeleton's own rules (a root, parents that exist, no cycles, limits, tracks) at their place."""
    if "skeleton" not in doc:
        return [(f"/strokes/{i}/bone", "a stroke is on a bone, but the model has no skeleton")
                for i, s in enumerate(doc.get("strokes", [])) if "bone" in s]
    try:
        skeleton, animation = skeleton_from_document(doc)
        if animation is not None:
            from twofold.skeleton import AnimationSampler

            AnimationSampler(skeleton, animation)
        from twofold.skeleton import attachment_table

        on = [(i, attachment_from_document(s["bone"])) for i, s in enumerate(doc.get("strokes", [])) if "bone" in s]
        for i, att in on:
            try:
                attachment_table(skeleton, [att], where=f"/strokes/{i}/bone")
            except ModelError as e:
                return [(f"/strokes/{i}/bone" if not p.startswith("/strokes") else p, m) for p, m in e.problems]
    except ModelError as e:
        return [("/skeleton" + (p.replace("/tracks", "/animation") if p else ""), m) for p, m in e.problems]
    bone_ids = {b["id"] for b in doc["skeleton"]["bones"]}
    out: list[Problem] = []
    for k, o in enumerate(doc["skeleton"].get("overrides", [])):
        for end in ("front", "behind"):
            if o[end] not in bone_ids:
                out.append((f"/skeleton/overrides/{k}/{end}", f"no bone {o[end]!r} in the skeleton"))
        if "time" in o and o["time"][0] > o["time"][1]:
            out.append((f"/skeleton/overrides/{k}/time", f"starts at {o['time'][0]:g} after it ends at {o['time'][1]:g}"))
    return out


def skeleton_to_document(skeleton, animation, overrides=()) -> dict[str, Any]:  # noqa: ANN001
    from twofold.skeleton import HingeLimit

    def num(v: float) -> float | int:
        f = float(v)
        return int(f) if f.is_integer() and abs(f) < 2**53 else f

    bones = []
    for b in skeleton.bones:
        entry: dict[str, Any] = {"id": b.id}
        if b.parent is not None:
            entry["parent"] = b.parent
        entry.update({"head": [num(v) for v in b.head], "rotation": [num(v) for v in b.rest_rotation],
                      "length": num(b.length), "direction": [num(v) for v in b.direction],
                      "relative_to": b.relative_to})
        if b.limit is not None:
            if isinstance(b.limit, HingeLimit):
                entry["limit"] = {"hinge": {"axis": [num(v) for v in b.limit.axis], "min": num(b.limit.min_deg),
                                            "max": num(b.limit.max_deg)}}
            else:
                entry["limit"] = {"cone": {"max_swing": num(b.limit.max_swing_deg),
                                           "min_twist": num(b.limit.min_twist_deg),
                                           "max_twist": num(b.limit.max_twist_deg)}}
        if b.name is not None:
            entry["name"] = b.name
        bones.append(entry)
    out: dict[str, Any] = {"bones": bones}
    if animation is not None and animation.tracks:
        out["animation"] = [{"bone": t.bone, "interpolation": t.interpolation,
                             "keys": [{"time": num(k.time), "rotation": [num(v) for v in k.rotation]} for k in t.keys]}
                            for t in animation.tracks]
    if animation is not None and animation.goals:
        from twofold.scene.keyframes import document_from_track

        out["ik"] = [{**({"id": g.id} if g.id is not None else {}), "chain": list(g.chain), "solver": g.solver,
                      **({"bend": [num(v) for v in g.bend]} if g.bend is not None else {}),
                      "target": document_from_track(g.target)} for g in animation.goals]
    if overrides:
        out["overrides"] = [{**({"id": o.id} if o.id is not None else {}), "front": o.front, "behind": o.behind,
                             **({"region": [[num(y), num(p)] for y, p in o.region.points]} if o.region is not None else {}),
                             **({"time": [num(o.time_range[0]), num(o.time_range[1])]} if o.time_range else {})}
                            for o in overrides]
    return out


def attachment_to_document(att) -> Any:  # noqa: ANN001
    if len(att.bones) == 1 and att.weights in ((1.0,), ()):
        return att.bones[0]
    return {"bones": list(att.bones), "weights": [float(w) for w in att.weights]}
