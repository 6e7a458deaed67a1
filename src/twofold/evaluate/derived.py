"""Derived key views (Rivers §5.3) and the full, aligned key set of a stroke.

From a stroke's drawn keys, in this order of priority (a drawn key wins over a derived one at the
same view and time, and an earlier kind of derived key over a later one):

1. symmetric: a key at yaw > 0 gives one at −yaw, mirrored in x;
2. reverse: a key at (yaw, pitch) gives one at (yaw + 180, −pitch), mirrored in x. Exact, since
   R(yaw + 180, −pitch) = diag(−1, 1, −1)·R(yaw, pitch);
3. poles: a key at pitch ±90 gives keys at that pitch every `POLE_COPY_STEP_DEG` of yaw, as image
   rotations by the yaw difference (`twofold.evaluate.views.pole_image_rotation_deg`).

All keys are brought into one correspondence (`twofold.evaluate.correspondence`), pole copies too: a
turned copy's points sit elsewhere on the screen than its source's, and its best cyclic start against
the reference keeps the blend towards the pole from turning the shape.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from twofold.evaluate.correspondence import best_order
from twofold.evaluate.curves import normal_offsets
from twofold.evaluate.views import is_pole, pole_image_rotation_deg, rot2, view_key, wrap_yaw
from twofold.model.core import Stroke

#: yaw spacing of the derived pole keys: the lattice of the view grid at pitch ±90
POLE_COPY_STEP_DEG = 15.0

KeySource = Literal["drawn", "symmetric", "reverse", "pole"]


@dataclass(frozen=True, eq=False)
class EffectiveKey:
    """A key used for blending, drawn or derived; ``drawn_index`` is the drawn key it comes from.

    points : (N, 2) float, in the order aligned to the stroke's reference key
    sharpness : (N,) float in [0, 1], the curve's per-point parameter: a spline's sharpness, a subdivision
        curve's tension
    """

    yaw_deg: float
    pitch_deg: float
    time: float
    points: NDArray[np.float64]
    sharpness: NDArray[np.float64]
    source: KeySource
    drawn_index: int
    #: (N,) line widths per point, when the stroke's keys give them
    widths: NDArray[np.float64] | None = None
    #: (N,) prescribed normals as offsets from the control polygon's direction (radians, NaN: free), or None
    offsets: NDArray[np.float64] | None = None

    @property
    def view(self) -> tuple[float, float]:
        return view_key(self.yaw_deg, self.pitch_deg)


def _mirror(k: EffectiveKey, yaw: float, pitch: float, source: KeySource) -> EffectiveKey:
    pts = k.points * np.array([-1.0, 1.0])
    # a mirror turns the polygon's direction and the tangent the opposite ways: the offset changes sign
    offsets = None if k.offsets is None else -k.offsets
    return EffectiveKey(float(wrap_yaw(yaw)), pitch, k.time, pts, k.sharpness, source, k.drawn_index, k.widths,
                        offsets)


def _add(keys: list[EffectiveKey], seen: set[tuple[float, float, float]], key: EffectiveKey) -> None:
    slot = (*key.view, round(key.time, 9))
    if slot not in seen:
        seen.add(slot)
        keys.append(key)


#: effective keys of strokes already seen, by the stroke object: strokes are immutable, and an edit makes
#: new strokes only for what it changes, so a model recompiled after an edit redoes only those
_SEEN: dict[int, tuple[weakref.ref[Stroke], float, list[EffectiveKey]]] = {}


def effective_keys(stroke: Stroke, pole_step_deg: float = POLE_COPY_STEP_DEG) -> list[EffectiveKey]:
    """Every key of ``stroke`` used for blending: drawn, then derived, all in one correspondence."""
    hit = _SEEN.get(id(stroke))
    if hit is not None and hit[0]() is stroke and hit[1] == pole_step_deg:
        return list(hit[2])
    keys = _effective_keys(stroke, pole_step_deg)
    _SEEN[id(stroke)] = (weakref.ref(stroke), pole_step_deg, keys)
    weakref.finalize(stroke, _SEEN.pop, id(stroke), None)
    return list(keys)


def _effective_keys(stroke: Stroke, pole_step_deg: float) -> list[EffectiveKey]:
    keys: list[EffectiveKey] = []
    seen: set[tuple[float, float, float]] = set()
    for i, drawn in enumerate(stroke.keys):
        _add(keys, seen, EffectiveKey(float(wrap_yaw(drawn.yaw_deg)), float(drawn.pitch_deg), float(drawn.time),
                                      np.asarray(drawn.points, dtype=float),
                                      drawn.shape_parameter(stroke.curve), "drawn", i,
                                      None if drawn.widths is None else np.asarray(drawn.widths, float),
                                      None if drawn.normals is None else
                                      normal_offsets(drawn.points, drawn.normals, stroke.closed)))
    if stroke.derive.symmetric:
        for k in list(keys):
            y = float(k.yaw_deg)
            if 1e-9 < y < 180.0 - 1e-9 and not is_pole(k.pitch_deg):
                _add(keys, seen, _mirror(k, -y, k.pitch_deg, "symmetric"))
    if stroke.derive.reverse:
        for k in list(keys):
            _add(keys, seen, _mirror(k, k.yaw_deg + 180.0, -k.pitch_deg, "reverse"))
    keys = align_keys(keys, stroke)
    if stroke.derive.poles:
        for copy in align_keys(pole_copies(keys, pole_step_deg), stroke, keys[0].points):
            _add(keys, seen, copy)
    return keys


def align_keys(keys: list[EffectiveKey], stroke: Stroke,
               reference: NDArray[np.float64] | None = None) -> list[EffectiveKey]:
    """``keys`` re-ordered into the correspondence of ``reference`` (default: the first key)."""
    if not keys:
        return keys
    ref = keys[0].points if reference is None else reference
    step = 3 if stroke.curve == "bezier" else 1
    out = [] if reference is not None else [keys[0]]
    for k in (keys if reference is not None else keys[1:]):
        order = best_order(ref, k.points, stroke.closed, step, drawn=k.source == "drawn")
        # walked backwards, the polygon's direction turns by 180°, which the offset of a line does not see
        offsets = None if k.offsets is None else k.offsets[order]
        out.append(EffectiveKey(k.yaw_deg, k.pitch_deg, k.time, k.points[order], k.sharpness[order],
                                k.source, k.drawn_index, None if k.widths is None else k.widths[order], offsets))
    return out


def pole_copies(keys: list[EffectiveKey], step_deg: float) -> list[EffectiveKey]:
    """Keys at pitch ±90 for every lattice yaw, each rotated from the nearest pole key at that pitch."""
    out: list[EffectiveKey] = []
    occupied = {k.view for k in keys}
    lattice = -180.0 + step_deg * np.arange(int(round(360.0 / step_deg)))
    for pitch in (90.0, -90.0):
        sources = [k for k in keys if is_pole(k.pitch_deg) and np.sign(k.pitch_deg) == np.sign(pitch)]
        if not sources:
            continue
        src_yaws = np.array([k.yaw_deg for k in sources])
        for yaw in lattice:
            if view_key(yaw, pitch) in occupied:
                continue
            delta = wrap_yaw(yaw - src_yaws)
            nearest = float(np.abs(delta).min())
            for k, d in zip(sources, delta, strict=True):
                if abs(abs(float(d)) - nearest) > 1e-9:
                    continue
                m = rot2(np.radians(pole_image_rotation_deg(pitch, float(d))))
                out.append(EffectiveKey(float(wrap_yaw(yaw)), pitch, k.time, k.points @ m.T, k.sharpness,
                                        "pole", k.drawn_index, k.widths, k.offsets))
    return out
