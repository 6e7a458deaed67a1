"""What `twofold info` reports about a model: strokes, groups, key views, anchors, warnings."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import numpy as np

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


@dataclass(frozen=True)
class ModelInfo:
    name: str | None
    strokes: tuple[StrokeInfo, ...]
    groups: tuple[tuple[str, tuple[str, ...]], ...]
    warnings: tuple[str, ...]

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
        out.append(StrokeInfo(s.id, s.name, s.curve, s.closed, len(s.keys[0].points), drawn, dict(derived),
                              s.anchor, (float(a[0]), float(a[1]), float(a[2])), ev.group_of.get(s.id)))
    groups = tuple((g.id, g.strokes) for g in model.groups)
    return ModelInfo(model.metadata.name, tuple(out), groups, tuple(ev.warnings))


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
        lines.append(f"    drawn views: {views}")
        lines.append(f"    derived views: {derived}")
        lines.append(f"    {anchor}")
    if info.groups:
        lines.append("")
        lines.append("groups:")
        for gid, members in info.groups:
            lines.append(f"  {gid}: {', '.join(members)}")
    lines.append("")
    if info.warnings:
        lines.append("warnings:")
        lines.extend(f"  {w}" for w in info.warnings)
    else:
        lines.append("warnings: none")
    return "\n".join(lines)
