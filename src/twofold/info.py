"""What `twofold info` reports about a model: strokes, groups, key views, anchors, warnings."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import numpy as np

from twofold.evaluate.ordering import constraint_cycles
from twofold.evaluate.pose import evaluator_for
from twofold.model.core import Model


@dataclass(frozen=True)
class StrokeInfo:
    id: str
    name: str | None
    curve: str
    closed: bool
    points: int
    drawn_views: tuple[tuple[float, float], ...]
    derived_views: dict[str, int]
    anchor_mode: str
    anchor_xyz: tuple[float, float, float]
    group: str | None
    boolean: str | None = None
    same_depth_as: str | None = None
    mirror_of: str | None = None
    visible: bool = True
    visibility_rules: int = 0


@dataclass(frozen=True)
class ModelInfo:
    name: str | None
    strokes: tuple[StrokeInfo, ...]
    groups: tuple[tuple[str, tuple[str, ...]], ...]
    warnings: tuple[str, ...]
    constraints: tuple[str, ...] = ()
    extreme_frames: tuple[str, ...] = ()
    order_source: str = "anchors"

    @property
    def mean_drawn_views(self) -> float:
        if not self.strokes:
            return 0.0
        return float(np.mean([len(s.drawn_views) for s in self.strokes]))


def model_info(model: Model) -> ModelInfo:
    """Facts about ``model`` and the warnings its evaluation raises."""
    ev = evaluator_for(model)
    out = []
    for i, (s, sk) in enumerate(zip(model.strokes, ev.stroke_keys, strict=True)):
        drawn = tuple(dict.fromkeys(k.view for k in sk.keys if k.source == "drawn"))
        derived: Counter[str] = Counter(k.source for k in sk.keys if k.source != "drawn")
        a = ev.anchors[0, i]
        out.append(StrokeInfo(s.id, s.name, s.curve, s.closed, sk.n_points, drawn, dict(derived),
                              s.anchor, (float(a[0]), float(a[1]), float(a[2])), ev.group_of.get(s.id),
                              s.boolean, s.same_depth_as, s.mirror_of, s.visible, len(s.visibility)))
    groups = tuple((g.id, g.strokes) for g in model.groups)
    constraints = tuple(
        f"{c.id + ': ' if c.id else ''}{c.above} above {c.below} in a region of {len(c.region.points)} points "
        f"(yaw {c.region.points[:, 0].min():g}..{c.region.points[:, 0].max():g}°, "
        f"pitch {c.region.points[:, 1].min():g}..{c.region.points[:, 1].max():g}°)"
        for c in model.constraints)
    cycles = tuple(f"at ({y:g}°, {p:g}°) and maybe elsewhere: {w}" for w, (y, p) in constraint_cycles(ev.rules))
    frames = tuple(f"{'part ' + repr(f.part) + ' ' if f.part else ''}({f.yaw_deg:g}°, {f.pitch_deg:g}°): "
                   f"{' < '.join(f.order)}" for f in model.extreme_frames)
    return ModelInfo(model.metadata.name, tuple(out), groups, tuple(ev.warnings) + cycles, constraints, frames,
                     model.order_source)


def format_info(info: ModelInfo, source: str) -> str:
    """The text `twofold info` prints."""
    lines = [f"{source}: {info.name or 'unnamed model'}",
             f"{len(info.strokes)} strokes, {len(info.groups)} groups, "
             f"{info.mean_drawn_views:.2f} drawn key views per stroke", ""]
    lines.append("strokes:")
    for s in info.strokes:
        label = s.id if not s.name or s.name == s.id else f"{s.id} ({s.name})"
        views = ", ".join(f"({y:g}°, {p:g}°)" for y, p in s.drawn_views)
        derived = ", ".join(f"{n} {kind}" for kind, n in sorted(s.derived_views.items())) or "none"
        ax, ay, az = s.anchor_xyz
        anchor = f"anchor ({ax:.1f}, {ay:.1f}, {az:.1f})" + (" [mode none: 2D position]" if s.anchor_mode == "none" else "")
        group = f", group {s.group}" if s.group else ""
        lines.append(f"  {label}: {s.curve}, {'closed' if s.closed else 'open'}, {s.points} points{group}")
        if s.mirror_of:
            lines.append(f"    mirror partner of {s.mirror_of}: its keys, mirrored in the vertical plane")
        else:
            lines.append(f"    drawn views: {views}")
        lines.append(f"    derived views: {derived}")
        lines.append(f"    {anchor}")
        if s.boolean:
            lines.append(f"    draws the Boolean expression: {s.boolean}")
        if s.same_depth_as:
            lines.append(f"    painted just above {s.same_depth_as}")
        if not s.visible or s.visibility_rules:
            rules = f", {s.visibility_rules} visibility rule{'s' if s.visibility_rules != 1 else ''}" if s.visibility_rules else ""
            lines.append(f"    {'hidden' if not s.visible else 'shown'} by default{rules}")
    if info.groups:
        lines.append("")
        lines.append("groups:")
        for gid, members in info.groups:
            lines.append(f"  {gid}: {', '.join(members)}")
    if info.extreme_frames:
        lines.append("")
        source = "the paint order comes from them" if info.order_source == "extreme-frames" else "not used for order"
        lines.append(f"extreme frames ({len(info.extreme_frames)}; {source}), back to front:")
        lines.extend(f"  {f}" for f in info.extreme_frames)
    if info.constraints:
        lines.append("")
        lines.append(f"overlap constraints ({len(info.constraints)}):")
        lines.extend(f"  {c}" for c in info.constraints)
    lines.append("")
    if info.warnings:
        lines.append("warnings:")
        lines.extend(f"  {w}" for w in info.warnings)
    else:
        lines.append("warnings: none")
    return "\n".join(lines)
