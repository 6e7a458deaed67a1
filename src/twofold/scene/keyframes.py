"""Keyframed values: a `Track` of keys in time, and `TrackCurve`, the same compiled for sampling.

A track holds keys (time, value, easing) in strictly increasing time. Between two keys the value is
interpolated ``"linear"``-ly or ``"smooth"``-ly (a Catmull–Rom spline through the keys: cubic Hermite
segments whose velocity at an inner key is (v[i+1] − v[i−1]) / (t[i+1] − t[i−1]), one-sided at the first
and last key, so the curve passes through every key with a continuous velocity). A key's ``easing`` reshapes
the segment from that key to the next by remapping its local time u ∈ [0, 1]:

- ``"none"``: u;
- ``"in"``: 2u² − u³, starting from rest at the segment's first key and arriving with its natural speed;
- ``"out"``: the mirror of ``"in"``, leaving with its natural speed and coming to rest at the next key;
- ``"in-out"``: 3u² − 2u³ (smoothstep), at rest at both ends.

Before the first key the value is the first key's, after the last the last key's. Values are vectors (a
position, angles in degrees, interpolated component by component, so yaw 0 → 720 turns twice) or
scalars (vectors of one).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.scene.errors import SceneError

Interpolation = Literal["linear", "smooth"]
Easing = Literal["none", "in", "out", "in-out"]

INTERPOLATIONS: tuple[str, ...] = ("linear", "smooth")
EASINGS: tuple[str, ...] = ("none", "in", "out", "in-out")


def ease(kind: str | NDArray[np.str_], u: ArrayLike) -> NDArray[np.float64]:
    """The eased local time of a segment: ``u`` in [0, 1] remapped by ``kind`` (one of `EASINGS`).

    ``kind`` is one name, or one name per ``u``. Every easing keeps 0 at 0 and 1 at 1 and is monotone.
    """
    u = np.clip(np.asarray(u, dtype=np.float64), 0.0, 1.0)
    kinds = np.broadcast_to(np.asarray(kind), u.shape)
    unknown = set(np.unique(kinds).tolist()) - set(EASINGS)
    if unknown:
        raise SceneError([("", f"unknown easing {sorted(unknown)[0]!r}; expected one of {', '.join(EASINGS)}")])
    eased_in = u * u * (2.0 - u)
    return np.select([kinds == "in", kinds == "out", kinds == "in-out"],
                     [eased_in, 1.0 - (1.0 - u) ** 2 * (1.0 + u), u * u * (3.0 - 2.0 * u)], u)


@dataclass(frozen=True)
class Key:
    """One key of a track: at ``time`` (seconds) the track has ``value``.

    ``easing`` shapes the segment from this key to the next (see the module notes); the last key of a
    track starts no segment, so it has none.
    """

    time: float
    value: tuple[float, ...]
    easing: Easing = "none"

    def __post_init__(self) -> None:
        object.__setattr__(self, "time", float(self.time))
        object.__setattr__(self, "value", tuple(float(v) for v in np.atleast_1d(np.asarray(self.value, dtype=float))))


@dataclass(frozen=True)
class Track:
    """A keyframed value: keys in strictly increasing time and how to interpolate between them.

    A constant is a track of one key at time 0 (`Track.constant`); documents write it as a bare value.
    """

    keys: tuple[Key, ...]
    interpolation: Interpolation = "linear"

    def __post_init__(self) -> None:
        object.__setattr__(self, "keys", tuple(self.keys))

    @classmethod
    def constant(cls, value: ArrayLike) -> Track:
        return cls((Key(0.0, tuple(np.atleast_1d(np.asarray(value, dtype=float)))),))

    @classmethod
    def of(cls, keys: Sequence[tuple[Any, ...]], interpolation: Interpolation = "linear") -> Track:
        """A track from ``(time, value)`` or ``(time, value, easing)`` tuples."""
        out = []
        for k in keys:
            easing = cast(Easing, k[2]) if len(k) > 2 else "none"
            out.append(Key(float(k[0]), tuple(np.atleast_1d(np.asarray(k[1], dtype=float))), easing))
        return cls(tuple(out), interpolation)

    @property
    def is_constant(self) -> bool:
        """One key at time 0 and nothing else said: written as a bare value."""
        return (len(self.keys) == 1 and self.keys[0].time == 0.0 and self.keys[0].easing == "none"
                and self.interpolation == "linear")

    @property
    def size(self) -> int:
        """The number of components of the value."""
        return len(self.keys[0].value)

    def at(self, time: float) -> NDArray[np.float64]:
        """The value at ``time``: (D,)."""
        return TrackCurve(self).sample(np.array([float(time)]))[0]


class TrackCurve:
    """A `Track` compiled for sampling many times at once: arrays of times, values and velocities."""

    __slots__ = ("times", "values", "velocity", "easings", "smooth")

    def __init__(self, track: Track) -> None:
        self.times = np.array([k.time for k in track.keys], dtype=np.float64)
        self.values = np.array([k.value for k in track.keys], dtype=np.float64)  # (K, D)
        self.easings = np.array([k.easing for k in track.keys])
        self.smooth = track.interpolation == "smooth"
        self.velocity = catmull_rom_velocity(self.times, self.values) if self.smooth else None

    def sample(self, times: ArrayLike) -> NDArray[np.float64]:
        """Values at ``times`` (T,): (T, D)."""
        t = np.asarray(times, dtype=np.float64).reshape(-1)
        n = len(self.times)
        if n == 1:
            return np.repeat(self.values, len(t), axis=0)
        i = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, n - 2)
        t0, t1 = self.times[i], self.times[i + 1]
        h = t1 - t0
        u = ease(self.easings[i], (t - t0) / h)[:, None]
        v0, v1 = self.values[i], self.values[i + 1]
        if self.velocity is None:
            return v0 + u * (v1 - v0)
        m0, m1 = self.velocity[i] * h[:, None], self.velocity[i + 1] * h[:, None]
        u2, u3 = u * u, u * u * u
        return ((2 * u3 - 3 * u2 + 1) * v0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * v1
                + (u3 - u2) * m1)


def track_from_document(value: Any) -> Track:
    """A track from its document form: a bare value (a constant) or ``{"interpolation", "keys"}``.

    The value must already be valid against the schema (numbers, keys with ``time`` and ``value``).
    """
    if isinstance(value, dict):
        keys = tuple(Key(float(k["time"]), tuple(_vector(k["value"])), k.get("easing", "none")) for k in value["keys"])
        return Track(keys, value.get("interpolation", "linear"))
    return Track.constant(_vector(value))


def _vector(value: Any) -> list[float]:
    return [float(v) for v in value] if isinstance(value, list) else [float(value)]


def _num(v: float) -> float | int:
    f = float(v)
    return int(f) if f.is_integer() and abs(f) < 2**53 else f


def _value(values: tuple[float, ...]) -> Any:
    return _num(values[0]) if len(values) == 1 else [_num(v) for v in values]


def document_from_track(track: Track) -> Any:
    """A bare value for a constant track, else ``{"interpolation": …, "keys": […]}``."""
    if track.is_constant:
        return _value(track.keys[0].value)
    keys = []
    for k in track.keys:
        entry: dict[str, Any] = {"time": _num(k.time), "value": _value(k.value)}
        if k.easing != "none":
            entry["easing"] = k.easing
        keys.append(entry)
    return {"interpolation": track.interpolation, "keys": keys}


def catmull_rom_velocity(times: NDArray[np.float64], values: NDArray[np.float64]) -> NDArray[np.float64]:
    """Velocity (value per second) at each key of a smooth track: (K, D).

    Inner keys: (v[i+1] − v[i−1]) / (t[i+1] − t[i−1]), the Catmull–Rom tangent for keys unevenly spaced in
    time; the first and last keys take the slope of their one segment.
    """
    k = len(times)
    vel = np.zeros_like(values)
    if k < 2:
        return vel
    vel[0] = (values[1] - values[0]) / (times[1] - times[0])
    vel[-1] = (values[-1] - values[-2]) / (times[-1] - times[-2])
    if k > 2:
        vel[1:-1] = (values[2:] - values[:-2]) / (times[2:] - times[:-2])[:, None]
    return vel
