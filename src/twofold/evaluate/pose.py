"""The evaluator: a model compiled once into flat arrays, then posed in any view and time.

Per stroke, all keys (drawn and derived, in one correspondence) are grouped by view. For each global
time layer (every distinct key time of the model) a view's shape is the linear interpolation in time of
that view's keys, clamped at its first and last time. Each such shape is split into its centre (the
mean of its points, taken relative to the anchor's projection in its own view), its rotation relative
to the stroke's reference key (``polar`` blending; zero for ``linear``) and its de-rotated, centred
shape. Posing at (yaw, pitch, time):

1. time: the two layers around ``time`` are mixed linearly;
2. views: the interpolation weights of `twofold.evaluate.weights` blend centre offsets, rotations (as
   unit vectors: the weighted circular mean) and de-rotated shapes;
3. position: the shape is placed at the projection of the stroke's anchor (its group's, if grouped);
   anchor mode ``none`` keeps the blended 2D position;
4. order: `twofold.evaluate.ordering.paint_order` on the anchors' depths;
5. roll turns the image about the canvas centre (positive is clockwise on screen), and the origin moves
   to the canvas centre.

Nothing here mutates the model; the compiled arrays are cached per model object by `evaluator_for`.
"""

from __future__ import annotations

import dataclasses
import math
import weakref
from collections import defaultdict
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from twofold.errors import ModelError, ViewError
from twofold.evaluate.anchors import normal_equations, solve_anchors
from twofold.evaluate.curves import to_bezier
from twofold.evaluate.derived import EffectiveKey, effective_keys
from twofold.evaluate.boolean import BooleanPlan, OutlineBatch, rings_of, rings_to_bezier
from twofold.evaluate.ordering import OrderRules, frame_order, paint_order
from twofold.evaluate.outline import width_outline
from twofold.evaluate.regions import RegionSet
from twofold.evaluate.views import rot2, rotation, rotation_of_view, view_key, wrap_yaw_scalar
from twofold.evaluate.grid import GridWeights
from twofold.evaluate.weights import ViewWeights
from twofold.frame import Drawable, Frame
from twofold.io.jsonfile import check_model
from twofold.model.core import ExtremeFrame, KeyDrawing, Model, Stroke


#: points per cubic segment of an operand's outline in a Boolean operation
BOOLEAN_SAMPLES_PER_SEGMENT = 4

#: a stroke whose anchor misses a key view's centre by more than this many pixels, and by more than
#: `ANCHOR_DISAGREEMENT_SIZE` of its own size, gets a warning: the centre of a big silhouette moves
#: between views as its outline changes, a small part's should not
ANCHOR_DISAGREEMENT_PX = 20.0
ANCHOR_DISAGREEMENT_SIZE = 0.3


def _as_complex(xy: NDArray[np.float64]) -> NDArray[np.complex128]:
    return xy[..., 0] + 1j * xy[..., 1]


def _time_lerp(times: NDArray[np.float64], t: float) -> tuple[int, int, float]:
    """Indices of the two entries of sorted ``times`` around ``t`` and the mix between them (clamped)."""
    if len(times) == 1 or t <= times[0]:
        return 0, 0, 0.0
    if t >= times[-1]:
        n = len(times) - 1
        return n, n, 0.0
    hi = int(np.searchsorted(times, t, side="right"))
    lo = hi - 1
    return lo, hi, float((t - times[lo]) / (times[hi] - times[lo]))


#: the grouped keys of strokes already compiled, by the stroke object and the time layers (strokes are
#: immutable, and an edit makes new strokes only for what it changes): never changed once made
_STROKE_KEYS: dict[int, tuple[weakref.ref[Stroke], bytes, StrokeKeys]] = {}


def stroke_keys(stroke: Stroke, layers: NDArray[np.float64]) -> StrokeKeys:
    """`StrokeKeys` of ``stroke`` at ``layers``, made once per stroke object and layers."""
    tag = layers.tobytes()
    hit = _STROKE_KEYS.get(id(stroke))
    if hit is not None and hit[0]() is stroke and hit[1] == tag:
        return hit[2]
    made = StrokeKeys(stroke, layers)
    if hit is None or hit[0]() is not stroke:
        weakref.finalize(stroke, _STROKE_KEYS.pop, id(stroke), None)
    _STROKE_KEYS[id(stroke)] = (weakref.ref(stroke), tag, made)
    return made


class StrokeKeys:
    """The keys of one stroke grouped by view, with their shapes per global time layer."""

    def __init__(self, stroke: Stroke, layers: NDArray[np.float64]) -> None:
        keys = effective_keys(stroke)
        self.stroke = stroke
        self.keys = keys
        by_view: dict[tuple[float, float], list[EffectiveKey]] = defaultdict(list)
        for k in keys:
            by_view[k.view].append(k)
        self.views = sorted(by_view)
        self.n_points = len(keys[0].points)
        n_v, n_l = len(self.views), len(layers)
        self.points = np.zeros((n_l, n_v, self.n_points, 2))
        self.sharpness = np.zeros((n_l, n_v, self.n_points))
        #: prescribed normals (subdivision curves) as offsets, NaN where free; None when no key gives any
        self.offsets = (np.full((n_l, n_v, self.n_points), np.nan) if any(k.offsets is not None for k in keys)
                        else None)
        self.has_widths = keys[0].widths is not None
        self.widths = np.zeros((n_l, n_v, self.n_points))
        #: views whose keys are distinct 3D lines for the anchor: drawn and symmetric ones
        self.line_views = np.zeros(n_v, dtype=bool)
        for v, view in enumerate(self.views):
            ks = sorted(by_view[view], key=lambda k: k.time)
            times = np.array([k.time for k in ks])
            self.line_views[v] = any(k.source in ("drawn", "symmetric") for k in ks)
            for li, t in enumerate(layers):
                lo, hi, a = _time_lerp(times, float(t))
                self.points[li, v] = (1 - a) * ks[lo].points + a * ks[hi].points
                self.sharpness[li, v] = (1 - a) * ks[lo].sharpness + a * ks[hi].sharpness
                if self.offsets is not None:
                    # a normal held in only one of two keys in time is free between them
                    o_lo, o_hi = (np.full(self.n_points, np.nan) if k.offsets is None else k.offsets
                                  for k in (ks[lo], ks[hi]))
                    self.offsets[li, v] = o_lo if a == 0 else (1 - a) * o_lo + a * o_hi
                if self.has_widths:
                    w_lo, w_hi = ks[lo].widths, ks[hi].widths
                    assert w_lo is not None and w_hi is not None
                    self.widths[li, v] = (1 - a) * w_lo + a * w_hi
        #: control points per key in Bézier form
        self.n_out = to_bezier(np.zeros((self.n_points, 2)), stroke.curve, stroke.closed).shape[0]
        self.reference = keys[0].points - keys[0].points.mean(axis=0)


class Evaluator:
    """A model compiled for posing. Build with `evaluator_for`; call `pose`."""

    def __init__(self, model: Model) -> None:
        check_model(model)
        # a weak reference, so that the cache in `evaluator_for` never keeps a model alive
        self._model_ref = weakref.ref(model)
        self.canvas = model.canvas
        strokes = _with_mirrors(model.strokes)
        self.n_strokes = len(strokes)
        times = sorted({float(k.time) for s in strokes for k in s.keys}) or [0.0]
        self.layers = np.array(times)
        sk = [stroke_keys(s, self.layers) for s in strokes]
        self.stroke_keys = sk
        n_l = len(self.layers)

        # view sets shared by strokes with the same key views: one triangulation each
        set_ids: dict[tuple[tuple[float, float], ...], int] = {}
        stroke_set = []
        for k in sk:
            stroke_set.append(set_ids.setdefault(tuple(k.views), len(set_ids)))
        view_sets = [np.array(v, dtype=float) for v in set_ids]
        self.weights: ViewWeights | GridWeights = (
            GridWeights(view_sets, model.cubic) if model.view_interpolation == "grid" else ViewWeights(view_sets))
        self._stroke_set = np.array(stroke_set, dtype=np.intp)

        # anchors per layer, then groups share their members' mean
        anchors = np.zeros((n_l, self.n_strokes, 3))
        for li in range(n_l):
            ms, bs = [], []
            for k in sk:
                views = np.array(k.views, dtype=float)[k.line_views]
                centres = k.points[li][k.line_views].mean(axis=1)
                m, b = normal_equations(views, centres)
                ms.append(m)
                bs.append(b)
            if ms:
                anchors[li] = solve_anchors(np.array(ms), np.array(bs))
        self.auto = np.array([s.anchor == "auto" for s in strokes], dtype=bool)
        self.warnings: list[str] = []
        self._check_anchors(sk, anchors[0])
        index = {s.id: i for i, s in enumerate(strokes)}
        self.group_of: dict[str, str] = {}
        for g in model.groups:
            members = [index[m] for m in g.strokes if m in index]
            auto_members = [i for i in members if self.auto[i]] or members
            if not members:
                continue
            for i in members:
                if not self.auto[i]:
                    self.warnings.append(f"group {g.id!r}: stroke {strokes[i].label!r} has anchor mode none, "
                                         "so it keeps its own 2D position")
            shared = anchors[:, auto_members].mean(axis=1)
            for i in members:
                anchors[:, i] = shared
                self.group_of[strokes[i].id] = g.id
        self.anchors = anchors
        self._placed = anchors * self.auto[None, :, None]

        # per slot (stroke, view): centre offset, rotation, de-rotated shape, per layer
        polar = model.shape_blend == "polar"
        slot_base, pt_slot_base, n_slots, n_slot_pts = [], [], 0, 0
        cen_l, th_l, d_l, wid_l, handles_l = [], [], [], [], []
        for i, k in enumerate(sk):
            slot_base.append(n_slots)
            pt_slot_base.append(n_slot_pts)
            n_v = len(k.views)
            n_slots += n_v
            n_slot_pts += n_v * k.n_out
            centre = k.points.mean(axis=2)  # (L, V, 2)
            q = k.points - centre[:, :, None, :]
            if polar:
                ref = k.reference
                dot = np.einsum("lvnc,nc->lv", q, ref)
                cross = np.einsum("lvn,n->lv", q[..., 1], ref[:, 0]) - np.einsum("lvn,n->lv", q[..., 0], ref[:, 1])
                theta = np.arctan2(cross, dot)
            else:
                theta = np.zeros(centre.shape[:2])
            derot = np.einsum("lvab,lvnb->lvna", rot2(-theta), q)
            handles_l.append(derot)  # (L, V, N, 2): the de-rotated control points themselves, for editing            # each key's curve in Bézier form, so posing only blends control polygons: the conversion
            # is linear and commutes with the rotation and translation applied at pose time
            derot = to_bezier(derot, k.stroke.curve, k.stroke.closed, k.sharpness, k.offsets)
            if self.auto[i]:
                views = np.array(k.views, dtype=float)
                r = rotation(views[:, 0], views[:, 1])  # (V, 3, 3)
                proj = np.einsum("vab,lb->lva", r[:, :2, :], anchors[:, i])
                centre = centre - proj
            cen_l.append(centre)
            th_l.append(theta)
            d_l.append(derot.reshape(n_l, -1, 2))
            # widths follow the curve like a coordinate of it: the same linear conversion to Bézier form
            # (prescribed normals only bend the curve; its widths spread as without them)
            as_points = np.stack([k.widths, np.zeros_like(k.widths)], axis=-1)
            wid_l.append(to_bezier(as_points, k.stroke.curve, k.stroke.closed, k.sharpness)[..., 0].reshape(n_l, -1))
        self._slot_base = np.array(slot_base, dtype=np.intp)
        self._handles = [_as_complex(h) for h in handles_l]
        self._cen = _as_complex(np.concatenate(cen_l, axis=1) if cen_l else np.zeros((n_l, 0, 2)))
        theta_all = np.concatenate(th_l, axis=1) if th_l else np.zeros((n_l, 0))
        self._spin = np.exp(1j * theta_all)  # each key's rotation as a unit complex number
        self._derot = _as_complex(np.concatenate(d_l, axis=1) if d_l else np.zeros((n_l, 0, 2)))
        self._has_widths = [k.has_widths for k in sk]
        self._widths = np.concatenate(wid_l, axis=1) if any(self._has_widths) else None

        # per output control point: its stroke, and where its slot rows start
        n_out = np.array([k.n_out for k in sk], dtype=np.intp)
        self._pt_stroke = np.repeat(np.arange(self.n_strokes), n_out)
        out_off = np.concatenate([[0], np.cumsum(n_out)])
        self._local = np.arange(int(out_off[-1])) - out_off[self._pt_stroke]
        self._slot_pt_base = np.array(pt_slot_base, dtype=np.intp)
        self._n_out = n_out
        self._out_off = out_off.tolist()
        self._meta = [(s.id, s.closed, s.style, s.name) for s in strokes]
        self._index = {s.id: i for i, s in enumerate(strokes)}
        self.rules = _order_rules(model, strokes, self._index)
        by_name: dict[str, list[int]] = {}
        for i, s in enumerate(strokes):
            if s.name is not None:
                by_name.setdefault(s.name, []).append(i)
        self.booleans = BooleanPlan.build({i: s.boolean for i, s in enumerate(strokes) if s.boolean},
                                          self._index, by_name)
        self._bones = _compile_bones(model, strokes)
        self._frame_views: ViewWeights | GridWeights | None = None
        whole = [f for f in model.extreme_frames if f.part is None]
        if model.order_source == "extreme-frames":
            self._frame_views = _frame_weights(model, whole)
        # parts with frames of their own: (members, (F, M) ranks among the members, the frames' weights)
        self._parts: list[tuple[NDArray[np.intp], NDArray[np.intp], ViewWeights | GridWeights]] = []
        by_part: dict[str, list[ExtremeFrame]] = {}
        for f in model.extreme_frames:
            if f.part is not None:
                by_part.setdefault(f.part, []).append(f)
        for part_frames in by_part.values():
            first = part_frames[0].order
            part_members = np.array([self._index[sid] for sid in first], dtype=np.intp)
            ranks = np.array([[list(f.order).index(sid) for sid in first] for f in part_frames], dtype=np.intp)
            self._parts.append((part_members, ranks, _frame_weights(model, part_frames)))
        self._outlines = OutlineBatch(self.booleans.operands, self._out_off, [s.closed for s in strokes],
                                      BOOLEAN_SAMPLES_PER_SEGMENT)
        self._half = complex(model.canvas.width / 2.0, model.canvas.height / 2.0)

    def _check_anchors(self, sk: list[StrokeKeys], anchors: NDArray[np.float64]) -> None:
        """Warn where an anchor is a guess: one view only, or key views that disagree."""
        for i, k in enumerate(sk):
            if not self.auto[i]:
                continue
            views = np.array(k.views, dtype=float)[k.line_views]
            label = k.stroke.label
            directions = {view_key(y, p) for y, p in views}
            if len(directions) == 1:
                self.warnings.append(f"stroke {label!r}: drawn in one view only, so its depth is unknown "
                                     "(its anchor sits at depth 0 of that view)")
                continue
            r = rotation(views[:, 0], views[:, 1])[:, :2, :]
            centres = k.points[0][k.line_views].mean(axis=1)
            miss = np.linalg.norm(np.einsum("kab,b->ka", r, anchors[i]) - centres, axis=1).max()
            q = k.points[0] - k.points[0].mean(axis=1, keepdims=True)
            size = float(np.sqrt((q**2).sum(axis=2).mean()))  # RMS radius over all views
            if miss > max(ANCHOR_DISAGREEMENT_PX, ANCHOR_DISAGREEMENT_SIZE * size):
                self.warnings.append(f"stroke {label!r}: its key views disagree about its position by up to "
                                     f"{miss:.0f} px; redraw one of them, or use anchor mode none")

    def pose(self, yaw: float = 0.0, pitch: float = 0.0, roll: float = 0.0, time: float = 0.0,
             previous: Frame | None = None) -> Frame:
        """The model seen from (yaw°, pitch°), image rolled by ``roll``°, at ``time``.

        ``previous``: the frame shown just before (a turntable's last frame, an editor's last view); strokes
        whose depths are within the model's hysteresis band then keep its order.
        """
        for name, value in (("yaw", yaw), ("pitch", pitch), ("roll", roll), ("time", time)):
            if not math.isfinite(value):
                raise ViewError(f"{name} must be a finite number, got {value!r}")
        if not -90.0 <= pitch <= 90.0:
            raise ViewError(f"pitch must lie in −90..90 degrees, got {pitch:g}")
        canvas = self.canvas
        yaw_w = wrap_yaw_scalar(float(yaw))
        if self.n_strokes == 0:
            return Frame(canvas.width, canvas.height, canvas.background, (), yaw_w, pitch, roll, time)
        points, depth, widths = self._posed(yaw_w, pitch, roll, time)
        before = None
        if previous is not None:
            before = [self._index[sid] for sid in previous.order if sid in self._index]
        frame_weights = None
        if self._frame_views is not None:
            idx, w = self._frame_views.query(yaw_w, pitch)
            frame_weights = (idx[0], w[0])
        extra = self._bones.override_edges(yaw_w, pitch, time) if self._bones is not None else ()
        parts = []
        for members, ranks, views in self._parts:
            idx, w = views.query(yaw_w, pitch)
            parts.append(members[frame_order(ranks, idx[0], w[0])].tolist())
        order, warnings = paint_order(depth, yaw_w, pitch, self.rules, before, frame_weights, extra, parts)
        if self._bones is not None:
            warnings = [*warnings, *self._bones.goal_warnings(time)]
        meta, off, booleans, outlines = self._meta, self._out_off, self.booleans, self._outlines
        has_widths = self._has_widths

        def build() -> tuple[Drawable, ...]:
            results = booleans.results(outlines.polygons(points)) if booleans.trees else {}
            out = []
            for i in order:
                sid, closed, style, name = meta[i]
                if i in results:
                    ring_points, starts = rings_to_bezier(rings_of(results[i]))
                    if len(ring_points):
                        out.append(Drawable(sid, ring_points, True, style, float(depth[i]), name, starts, "evenodd"))
                    continue
                pts = points[off[i]:off[i + 1]]
                line: tuple[NDArray[np.float64], tuple[int, ...]] | None = None
                if widths is not None and has_widths[i]:
                    line = width_outline(pts, widths[off[i]:off[i + 1]], closed, style.ends)
                out.append(Drawable(sid, pts, closed, style, float(depth[i]), name,
                                    line_outline=None if line is None else line[0],
                                    line_subpaths=() if line is None else line[1]))
            return tuple(out)

        return Frame(canvas.width, canvas.height, canvas.background, None, yaw_w, pitch, roll, time,
                     tuple(warnings), _lazy=build, _order=tuple(meta[i][0] for i in order))

    def anchors_at(self, time: float = 0.0) -> NDArray[np.float64]:
        """Every stroke's 3D anchor at ``time`` (S, 3), in object space, in the order of `stroke_keys`
        (mirror partners included), interpolated between the key times as posing does."""
        l0, l1, a = _time_lerp(self.layers, float(time))
        return self.anchors[l0] + a * (self.anchors[l1] - self.anchors[l0])

    def control_points(self, stroke_id: str, yaw: float, pitch: float, time: float = 0.0) -> NDArray[np.float64]:
        """A stroke's interpolated control points in the view: (N, 2), the view's screen space (model origin
        at (0, 0), no roll), in the stroke's own curve kind.

        By the same rules as posing: the shape a key drawn here would need to reproduce what is shown.
        This is how a stroke is redrawn in a view where it has no key, or edited there. A stroke on a bone
        is shown where its bone takes it; `key_space` maps such points back to a key of the bone's view.
        """
        return self._stroke_in_view(stroke_id, yaw, pitch, time)[0]

    def key_space(self, stroke_id: str, yaw: float, pitch: float, time: float = 0.0
                  ) -> tuple[tuple[float, float], Callable[[NDArray[np.float64]], NDArray[np.float64]]]:
        """Where a key drawing of what a stroke shows in the view (yaw°, pitch°) at ``time`` goes.

        Returns the key's view and a map from points as `control_points` gives them (N, 2) to that key's
        points. For most strokes that is the view itself and the identity; a stroke on a bone is keyed at
        its bone's view of the camera, in the bone's frame, with the bone's roll undone.
        """
        _, view, to_key = self._stroke_in_view(stroke_id, yaw, pitch, time)
        return view, to_key

    def _stroke_in_view(self, stroke_id: str, yaw: float, pitch: float, time: float
                        ) -> tuple[NDArray[np.float64], tuple[float, float],
                                   Callable[[NDArray[np.float64]], NDArray[np.float64]]]:
        i = self._index[stroke_id]
        yaw = wrap_yaw_scalar(float(yaw))
        l0, l1, a = _time_lerp(self.layers, time)
        idx, w = self.weights.query(yaw, pitch)
        idx, w = idx.take(self._stroke_set, axis=0), w.take(self._stroke_set, axis=0)
        placed = self._placed[l0, i] + a * (self._placed[l1, i] - self._placed[l0, i])
        r = rotation_of_view(yaw, pitch)
        proj = complex(placed @ (r[0] + 1j * r[1]))
        # off bones the key is of this very view: it maps to itself
        roll, key_view, key_proj = 1.0 + 0j, view_key(yaw, pitch), proj
        if self._bones is not None and self._bones.carries(i):
            bones = self._bones.frames(yaw, pitch, time, self.weights, self._stroke_set, idx, w)
            idx, w = bones.idx, bones.w
            j = int(np.searchsorted(bones.strokes, i))
            anchor = self.anchors[l0, i] + a * (self.anchors[l1, i] - self.anchors[l0, i])
            cam = r @ (bones.rotations[j] @ anchor + bones.origins[j])
            proj = complex(cam[0], cam[1]) * float(self.auto[i])
            roll = complex(bones.roll[i])
            key_view = view_key(float(bones.views[i, 0]), float(bones.views[i, 1]))
            # a key's shape is kept relative to its own view of the anchor, as every key's is
            rv = rotation_of_view(*key_view)
            key_proj = complex(anchor @ (rv[0] + 1j * rv[1])) * float(self.auto[i])
        idx, w = idx[i], w[i]
        slots = self._slot_base[i] + idx
        spins, cen = self._spin[l0][slots], self._cen[l0][slots]
        shapes = self._handles[i][l0][idx]  # (K, N)
        if a:
            spins = spins + a * (self._spin[l1][slots] - spins)
            cen = cen + a * (self._cen[l1][slots] - cen)
            shapes = shapes + a * (self._handles[i][l1][idx] - shapes)
        z = (w * spins).sum()
        spin = z / abs(z) if abs(z) > 1e-12 else 1.0
        out = ((w[:, None] * shapes).sum(axis=0) * spin + (w * cen).sum()) * roll + proj

        def to_key(points: NDArray[np.float64]) -> NDArray[np.float64]:
            c = (np.asarray(points, float) @ [1.0, 1j] - proj) / roll + key_proj
            return np.stack([c.real, c.imag], axis=1)

        return np.stack([out.real, out.imag], axis=1), key_view, to_key

    def pose_arrays(self, yaw: float, pitch: float, roll: float, time: float) -> tuple[NDArray, NDArray]:
        """Bézier control points of all strokes in model order (M, 2), canvas pixels, and depths (S,)."""
        points, depth, _ = self._posed(yaw, pitch, roll, time)
        return points, depth

    def _posed(self, yaw: float, pitch: float, roll: float, time: float) -> tuple[NDArray, NDArray, NDArray | None]:
        """`pose_arrays`, and the line widths per control point (M,) when some stroke has them.

        Points are complex numbers (x + iy) inside, so that a rotation is one multiplication.
        """
        l0, l1, a = _time_lerp(self.layers, time)
        idx, w = self.weights.query(yaw, pitch)
        idx, w = idx.take(self._stroke_set, axis=0), w.take(self._stroke_set, axis=0)  # (S, K)
        bones = self._bones.frames(yaw, pitch, time, self.weights, self._stroke_set, idx, w) \
            if self._bones is not None else None
        if bones is not None:
            idx, w = bones.idx, bones.w
        slots = self._slot_base[:, None] + idx
        spins = self._spin[l0].take(slots)
        cen = self._cen[l0].take(slots)
        if a:
            spins = spins + a * (self._spin[l1].take(slots) - spins)
            cen = cen + a * (self._cen[l1].take(slots) - cen)
        # the blended rotation is the weighted circular mean of the corners' rotations: it needs no
        # unwrapping, so it is continuous across every triangle edge and reproduces each key
        z = (w * spins).sum(axis=1)
        mag = np.abs(z)
        spin = np.divide(z, mag, out=np.ones_like(z), where=mag > 1e-12)
        r = rotation_of_view(yaw, pitch)
        anchor = self.anchors[l0]
        placed = self._placed[l0]  # anchors of strokes placed by them; zero for anchor mode none
        if a:
            anchor = anchor + a * (self.anchors[l1] - anchor)
            placed = placed + a * (self._placed[l1] - placed)
        depth = anchor @ r[2]
        proj = placed @ (r[0] + 1j * r[1])
        local = (w * cen).sum(axis=1)
        if bones is not None:
            # strokes on bones: the anchor sits in the bone's frame, and the image turns by the bone's roll
            on = bones.strokes
            world = np.einsum("sab,sb->sa", bones.rotations, anchor[on]) + bones.origins
            cam = world @ r.T
            depth = depth.copy()
            depth[on] = cam[:, 2]
            proj = proj.copy()
            proj[on] = (cam[:, 0] + 1j * cam[:, 1]) * self.auto[on]
            spin = spin * bones.roll
            local = local * bones.roll
        base = local + proj  # (S,) complex
        coef = w * spin[:, None]  # (S, K): weight and rotation of each corner's shape

        # per output control point (M of them), corners along axis 0: gathers with take, which is
        # several times faster than fancy indexing on this hot path
        ps = self._pt_stroke
        corner_rows = (self._slot_pt_base + idx.T * self._n_out).take(ps, axis=1) + self._local  # (3, M)
        coef = coef.T.take(ps, axis=1)
        shape = self._derot[l0].take(corner_rows)
        if a:
            shape = shape + a * (self._derot[l1].take(corner_rows) - shape)
        if len(shape) == 3:
            out = shape[0] * coef[0] + shape[1] * coef[1] + shape[2] * coef[2] + base.take(ps)
        else:
            out = (shape * coef).sum(axis=0) + base.take(ps)
        if roll:
            out *= complex(math.cos(math.radians(roll)), math.sin(math.radians(roll)))
        out += self._half
        widths = None
        if self._widths is not None:
            wp = w.T.take(ps, axis=1)
            widths = self._widths[l0].take(corner_rows)
            if a:
                widths = widths + a * (self._widths[l1].take(corner_rows) - widths)
            widths = (wp * widths).sum(axis=0)
        return out.view(np.float64).reshape(-1, 2), depth, widths


@dataclasses.dataclass(frozen=True)
class _BoneFrames:
    """Per-pose state of strokes on bones: their views' weights, frames and image roll."""

    idx: NDArray[np.intp]
    w: NDArray[np.float64]
    strokes: NDArray[np.intp]
    rotations: NDArray[np.float64]
    origins: NDArray[np.float64]
    roll: NDArray[np.complex128]
    #: (S, 2) per stroke the view of its bone (yaw°, pitch°) its keys are blended at; NaN off bones
    views: NDArray[np.float64]


class _Bones:
    """A model's skeleton compiled for posing: which strokes ride which bones (Di Fiore et al. level 2)."""

    def __init__(self, model: Model, strokes: tuple[Stroke, ...]) -> None:
        from twofold.skeleton import AnimationSampler, attachment_table, rig_for

        assert model.skeleton is not None
        self.rig = rig_for(model.skeleton)
        self.sampler = AnimationSampler(model.skeleton, model.animation) if model.animation is not None else None
        self.strokes = np.array([i for i, s in enumerate(strokes) if s.bone is not None], dtype=np.intp)
        attachments = [strokes[i].bone for i in self.strokes]
        self.table = attachment_table(self.rig, attachments,  # type: ignore[arg-type]
                                      where="/strokes")
        # strokes on one attachment share one view of the camera
        groups: dict[tuple[object, ...], list[int]] = {}
        for j, att in enumerate(attachments):
            assert att is not None
            groups.setdefault((att.bones, att.weights), []).append(j)
        self.groups = [np.array(g, dtype=np.intp) for g in groups.values()]
        self.first = np.array([g[0] for g in self.groups], dtype=np.intp)
        self.n_strokes = len(strokes)
        # strokes by the (first) bone they are on, for order overrides between bones
        self.on_bone: dict[str, list[int]] = {}
        for i, att in zip(self.strokes, attachments, strict=True):
            assert att is not None
            self.on_bone.setdefault(att.bones[0], []).append(int(i))
        for o in model.bone_overrides:
            for b in (o.front, o.behind):
                if b not in self.rig.index:
                    raise ModelError([("/skeleton/overrides", f"order override {o.label}: no bone {b!r}")])
        self.overrides = model.bone_overrides
        # the overrides' regions, tested once per pose for all of them (an override without one holds everywhere)
        self._override_regions = RegionSet([o.region.points for o in self.overrides if o.region is not None])
        self._region_of = []
        k = 0
        for o in self.overrides:
            self._region_of.append(k if o.region is not None else -1)
            k += o.region is not None

    def override_edges(self, yaw: float, pitch: float, time: float) -> list[tuple[int, int, str]]:
        """(below, above, name) for every stroke pair that an active bone order override puts in order."""
        out: list[tuple[int, int, str]] = []
        if not self.overrides:
            return out
        inside = self._override_regions.contains(yaw, pitch)
        for o, r in zip(self.overrides, self._region_of, strict=True):
            if o.active(yaw, pitch, time, in_region=bool(inside[r]) if r >= 0 else None):
                name = f"bone order override {o.label}"
                out += [(lo, hi, name) for hi in self.on_bone.get(o.front, []) for lo in self.on_bone.get(o.behind, [])]
        return out

    def carries(self, stroke: int) -> bool:
        """Whether stroke ``stroke`` (model index) is on a bone."""
        k = int(np.searchsorted(self.strokes, stroke))
        return k < len(self.strokes) and int(self.strokes[k]) == stroke

    def goal_warnings(self, time: float) -> list[str]:
        """A line for each IK goal whose chain cannot reach its target at ``time`` (it stretches toward it)."""
        if self.sampler is None:
            return []
        return [f"IK goal {r.goal}: target ({r.target[0]:g}, {r.target[1]:g}, {r.target[2]:g}) out of reach at "
                f"time {time:g}; the chain's end stays {r.distance:.3g} short of it"
                for r in self.sampler.solve(time)[1] if not r.reached]

    def frames(self, yaw: float, pitch: float, time: float, weights: ViewWeights | GridWeights,
               stroke_set: NDArray[np.intp], idx: NDArray[np.intp], w: NDArray[np.float64]) -> _BoneFrames:
        from twofold.skeleton import attachment_frames, pose_skeleton, view_of_bone

        rotations = self.sampler.rotations(time) if self.sampler is not None else None
        pose = pose_skeleton(self.rig, rotations)
        frame_r, frame_o = attachment_frames(pose, self.table)
        v_yaw, v_pitch, v_roll = view_of_bone(frame_r[self.first], rotation_of_view(yaw, pitch))
        idx, w = idx.copy(), w.copy()
        roll = np.ones(self.n_strokes, dtype=np.complex128)
        views = np.full((self.n_strokes, 2), np.nan)
        for group, y, p, rl in zip(self.groups, v_yaw, v_pitch, v_roll, strict=True):
            members = self.strokes[group]
            view = (float(wrap_yaw_scalar(float(y))), float(min(max(p, -90.0), 90.0)))
            gi, gw = weights.query(*view)
            idx[members] = gi.take(stroke_set[members], axis=0)
            w[members] = gw.take(stroke_set[members], axis=0)
            roll[members] = complex(math.cos(math.radians(rl)), math.sin(math.radians(rl)))
            views[members] = view
        return _BoneFrames(idx, w, self.strokes, frame_r, frame_o, roll, views)


def _compile_bones(model: Model, strokes: tuple[Stroke, ...]) -> _Bones | None:
    on_bones = [i for i, s in enumerate(strokes) if s.bone is not None]
    if model.skeleton is None:
        if model.bone_overrides:
            raise ModelError([("/skeleton", "the model has bone order overrides but no skeleton")])
        if on_bones:
            raise ModelError([(f"/strokes/{i}", f"stroke {strokes[i].label!r} is on a bone, but the model has no "
                               "skeleton") for i in on_bones])
        return None
    return _Bones(model, strokes)


def _frame_weights(model: Model, frames: list[ExtremeFrame]) -> ViewWeights | GridWeights:
    """The weights of extreme frames' views, by the model's own view scheme (linear: votes need weights ≥ 0)."""
    views = [np.array([[wrap_yaw_scalar(f.yaw_deg), f.pitch_deg] for f in frames])]
    return GridWeights(views) if model.view_interpolation == "grid" else ViewWeights(views)


def _with_mirrors(strokes: tuple[Stroke, ...]) -> tuple[Stroke, ...]:
    """Strokes with each mirror partner given its source's keys mirrored in the plane x = 0.

    A key at (yaw, pitch) becomes one at (−yaw, pitch) with image x negated, so the partner's anchor is
    its source's mirrored. Curve kind, closedness and derived-view switches are the source's.
    """
    by_id = {s.id: s for s in strokes}
    out = []
    for s in strokes:
        if s.mirror_of is None:
            out.append(s)
            continue
        src = by_id[s.mirror_of]
        keys = tuple(KeyDrawing(float(wrap_yaw_scalar(-k.yaw_deg)), k.pitch_deg, k.points * np.array([-1.0, 1.0]),
                                k.time, k.sharp, k.tension, k.widths,
                                None if k.normals is None else 180.0 - k.normals) for k in src.keys)
        out.append(dataclasses.replace(s, keys=keys, closed=src.closed, curve=src.curve, derive=src.derive))
    return tuple(out)


def _order_rules(model: Model, strokes: tuple[Stroke, ...], index: dict[str, int]) -> OrderRules:
    constraints = model.constraints
    names = tuple(f"constraint {ci} ({c.id + ': ' if c.id else ''}{c.above!r} above {c.below!r})"
                  for ci, c in enumerate(constraints))
    rules = [(i, r) for i, s in enumerate(strokes) for r in s.visibility]
    regions = RegionSet([c.region.points for c in constraints] + [r.region.points for _, r in rules])
    return OrderRules(
        n_strokes=len(strokes),
        above=np.array([index[c.above] for c in constraints], dtype=np.intp),
        below=np.array([index[c.below] for c in constraints], dtype=np.intp),
        constraint_names=names,
        glued_to=tuple(index[s.same_depth_as] if s.same_depth_as else -1 for s in strokes),
        default_visible=np.array([s.visible for s in strokes], dtype=bool),
        visibility=tuple((i, r.visible) for i, r in rules),
        regions=regions,
        hysteresis_px=model.depth_hysteresis_px,
        frame_ranks=(np.array([[list(f.order).index(s.id) for s in strokes] for f in model.extreme_frames
                               if f.part is None], dtype=np.intp) if model.order_source == "extreme-frames" else None),
    )


_CACHE: dict[int, Evaluator] = {}


def evaluator_for(model: Model) -> Evaluator:
    """The compiled evaluator of ``model``, built on first use and kept while the model lives."""
    key = id(model)
    ev = _CACHE.get(key)
    if ev is None or ev._model_ref() is not model:
        ev = Evaluator(model)
        _CACHE[key] = ev
        weakref.finalize(model, _CACHE.pop, key, None)
    return ev
