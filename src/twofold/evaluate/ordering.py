"""Paint order: the order strokes are painted in a view, back to front, and which are shown.

1. Depth: strokes are sorted by their anchor's depth (far first); ties keep the model's stroke order.
   Depths are compared to `DEPTH_TIE_PX`, so round-off never decides between strokes at one depth.
   Or, for a model that takes its order from extreme frames (Di Fiore et al. §3.2.3): the orders of the
   frames being blended are combined by weighted pairwise votes (`frame_order`), so that between two
   frames the order is the heavier frame's, and it changes exactly where their weights cross.
2. Hysteresis: given the previous frame's order (a turntable, an editor session), two strokes whose
   depths differ by no more than the model's band keep their previous relative order, so that turning
   slowly never flickers. Outside the band the depth decides.
3. Overlap constraints (Rivers §4.2): each constraint active in the view (its region contains the view)
   puts one stroke above another. The order satisfies every active constraint and is otherwise the depth
   order: a topological order that takes, at each step, the farthest stroke whose constraints allow it.
   Where active constraints form a cycle, the most recently added constraint of the cycle is dropped,
   with a warning naming it.
4. "Same depth as": a stroke glued to another is painted immediately above it (after it, and after the
   strokes glued to it before in the model's order).
5. Visibility (Rivers §4.3): a stroke is shown by default (or hidden, if so declared); each visibility
   rule whose region contains the view sets it shown or hidden, later rules winning.
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from twofold.evaluate.graphs import find_cycle
from twofold.evaluate.regions import RegionSet

#: depths are rounded to this many pixels before sorting
DEPTH_TIE_PX = 1e-6


def depth_order(depth: NDArray[np.float64]) -> NDArray[np.intp]:
    """Indices that paint ``depth`` (S,) back to front; equal depths keep index order."""
    return np.argsort(np.round(depth / DEPTH_TIE_PX), kind="stable")


def hysteresis_order(depth: NDArray[np.float64], previous: Sequence[int], band: float) -> list[int]:
    """Depth order that keeps ``previous`` order between strokes less than ``band`` apart in depth.

    An insertion sort of the previous order: a stroke moves behind the ones before it only while they
    are nearer than it by more than the band. Strokes missing from ``previous`` join in depth order.
    """
    start = [i for i in previous if 0 <= i < len(depth)]
    if len(start) < len(depth):
        seen = set(start)
        start += [int(i) for i in depth_order(depth) if int(i) not in seen]
    out: list[int] = []
    for i in start:
        j = len(out)
        while j > 0 and depth[out[j - 1]] > depth[i] + band:
            j -= 1
        out.insert(j, i)
    return out


@dataclass(frozen=True)
class OrderRules:
    """The ordering rules of one model, compiled: constraints, glue, visibility, hysteresis."""

    n_strokes: int
    above: NDArray[np.intp] = field(default_factory=lambda: np.zeros(0, np.intp))
    below: NDArray[np.intp] = field(default_factory=lambda: np.zeros(0, np.intp))
    constraint_names: tuple[str, ...] = ()
    glued_to: tuple[int, ...] = ()  # per stroke: the stroke it is glued above, or −1
    default_visible: NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, bool))
    #: per visibility rule, in order: (stroke index, visible)
    visibility: tuple[tuple[int, bool], ...] = ()
    regions: RegionSet = field(default_factory=lambda: RegionSet([]))  # constraints' regions, then rules'
    hysteresis_px: float = 0.0
    #: (F, S) rank of each stroke in each extreme frame, when the order comes from extreme frames
    frame_ranks: NDArray[np.intp] | None = None

    @property
    def trivial(self) -> bool:
        """No constraint, glue or visibility rule: the depth (or frame) order is the whole story."""
        return (len(self.above) == 0 and not self.visibility and all(g < 0 for g in self.glued_to)
                and bool(self.default_visible.all()) and self.frame_ranks is None)


def _break_cycles(edges: list[tuple[int, int, int]], names: Sequence[str]) -> tuple[list[tuple[int, int, int]], list[str]]:
    """Drop, from each cycle among (below, above, constraint) edges, its most recent constraint."""
    warnings: list[str] = []
    edges = list(edges)
    while True:
        graph: dict[int, list[tuple[int, int]]] = {}
        for lo, hi, c in edges:
            graph.setdefault(lo, []).append((hi, c))
        cycle = find_cycle(graph)
        if cycle is None:
            return edges, warnings
        worst = max(cycle)
        warnings.append(f"overlap constraints form a cycle here; dropped the most recent of them, {names[worst]}")
        edges = [e for e in edges if e[2] != worst]


def frame_order(ranks: NDArray[np.intp], frames: NDArray[np.intp], weights: NDArray[np.float64]) -> list[int]:
    """Back-to-front order from the extreme frames blended in a view.

    ranks : (F, S) each stroke's place in each frame's order; frames, weights : (K,) the blended frames.
    Stroke s goes behind stroke t when the frames putting s behind t carry more than half the weight (on
    an exact tie, the heaviest frame decides); strokes are then sorted by how many others they go behind.
    With two frames this is exactly the heavier frame's order.
    """
    r = ranks[frames]  # (K, S)
    behind = (r[:, :, None] < r[:, None, :]).astype(np.float64)  # (K, S, S): s behind t in frame k
    votes = np.tensordot(weights, behind, axes=1)
    heaviest = r[int(np.argmax(weights))]
    tie = np.isclose(votes, 0.5) & np.isclose(votes.T, 0.5)
    wins = (votes > 0.5 + 1e-12) | (tie & (heaviest[:, None] < heaviest[None, :]))
    score = wins.sum(axis=1)  # how many strokes each one is painted before
    borda = weights @ r
    return [int(i) for i in np.lexsort((borda, -score))]


def place_parts(order: list[int], parts: Sequence[Sequence[int]]) -> list[int]:
    """``order`` with each part's members re-stacked in the part's own order, in the places they held.

    The part as a whole keeps its places among the other strokes (the model's order decides those); only
    who takes which of those places comes from the part's extreme frames.
    """
    out = list(order)
    for members in parts:
        slots = sorted(i for i, s in enumerate(out) if s in set(members))
        for slot, s in zip(slots, members, strict=True):
            out[slot] = s
    return out


def paint_order(depth: NDArray[np.float64], yaw_deg: float, pitch_deg: float, rules: OrderRules | None = None,
                previous: Sequence[int] | None = None,
                frame_weights: tuple[NDArray[np.intp], NDArray[np.float64]] | None = None,
                extra: Sequence[tuple[int, int, str]] = (),
                parts: Sequence[Sequence[int]] = ()) -> tuple[list[int], list[str]]:
    """The shown strokes of a view, back to front, and the warnings of this view.

    depth : (S,) the anchors' depths in the view; ``previous``: the previous frame's order, if any;
    ``frame_weights``: the extreme frames blended in the view and their weights, for a model whose
    order comes from extreme frames. ``extra``: further active constraints (below, above, name), added
    after the model's own (bone order overrides). ``parts``: the members of each part that has extreme
    frames of its own, in the order its frames give here (`place_parts`).
    """
    band = rules.hysteresis_px if rules is not None else 0.0
    if frame_weights is not None and rules is not None and rules.frame_ranks is not None:
        order = frame_order(rules.frame_ranks, *frame_weights)
    elif previous is not None and band > 0:
        order = hysteresis_order(depth, previous, band)
    else:
        order = depth_order(depth).tolist()
    if parts:
        order = place_parts(order, parts)
    if rules is None or (rules.trivial and not extra):
        return order, []
    warnings: list[str] = []
    n_c = len(rules.above)
    active_regions = rules.regions.contains(yaw_deg, pitch_deg)
    active = np.flatnonzero(active_regions[:n_c])
    if len(active) or extra:
        edges = [(int(rules.below[c]), int(rules.above[c]), int(c)) for c in active]
        edges += [(lo, hi, n_c + k) for k, (lo, hi, _) in enumerate(extra)]
        edges, warnings = _break_cycles(edges, (*rules.constraint_names, *(name for _, _, name in extra)))
        order = _constrained(order, edges)
    if any(g >= 0 for g in rules.glued_to):
        order = _glue(order, rules.glued_to)
    visible = rules.default_visible.copy()
    for (stroke, shown), inside in zip(rules.visibility, active_regions[n_c:], strict=True):
        if inside:
            visible[stroke] = shown
    return [i for i in order if visible[i]], warnings


def _constrained(order: list[int], edges: list[tuple[int, int, int]]) -> list[int]:
    """A topological order of ``edges`` (below before above) that follows ``order`` where it can."""
    rank = {s: r for r, s in enumerate(order)}
    succ: dict[int, list[int]] = {}
    indegree = dict.fromkeys(order, 0)
    for lo, hi, _ in edges:
        succ.setdefault(lo, []).append(hi)
        indegree[hi] += 1
    heap = [(rank[s], s) for s in order if indegree[s] == 0]
    heapq.heapify(heap)
    out: list[int] = []
    while heap:
        _, s = heapq.heappop(heap)
        out.append(s)
        for t in succ.get(s, []):
            indegree[t] -= 1
            if indegree[t] == 0:
                heapq.heappush(heap, (rank[t], t))
    return out


def _glue(order: list[int], glued_to: Sequence[int]) -> list[int]:
    """``order`` with every glued stroke moved to just above its base (bases first, model order)."""
    children: dict[int, list[int]] = {}
    for s, base in enumerate(glued_to):
        if base >= 0:
            children.setdefault(base, []).append(s)
    out: list[int] = []

    def emit(s: int) -> None:
        out.append(s)
        for c in children.get(s, []):
            emit(c)

    for s in order:
        if glued_to[s] < 0:
            emit(s)
    return out


def constraint_cycles(rules: OrderRules, step_deg: float = 10.0) -> list[tuple[str, tuple[float, float]]]:
    """Cycles among overlap constraints over a grid of views: (warning, first view where it occurs).

    The grid spans yaw −180..180 and pitch −90..90 every ``step_deg``.
    """
    n_c = len(rules.above)
    if n_c == 0:
        return []
    found: dict[str, tuple[float, float]] = {}
    for pitch in np.arange(-90.0, 90.0 + 1e-9, step_deg):
        for yaw in np.arange(-180.0, 180.0, step_deg):
            active = np.flatnonzero(rules.regions.contains(float(yaw), float(pitch))[:n_c])
            if len(active) < 2:
                continue
            _, warnings = _break_cycles([(int(rules.below[c]), int(rules.above[c]), int(c)) for c in active],
                                        rules.constraint_names)
            for w in warnings:
                found.setdefault(w, (float(yaw), float(pitch)))
    return list(found.items())
