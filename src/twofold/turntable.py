"""Turntables: a model turned once round its vertical axis, as a sequence of frames."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from twofold.errors import TwofoldError
from twofold.evaluate.pose import evaluator_for
from twofold.frame import Frame
from twofold.model.core import Model


def turntable_yaws(frames: int) -> list[float]:
    """``frames`` yaw angles (degrees) once round, starting at the front view: 0, 360/n, …"""
    if frames < 1:
        raise TwofoldError(f"a turntable needs at least 1 frame, got {frames}")
    return [float(y) for y in np.arange(frames) * (360.0 / frames)]


def turntable(model: Model, frames: int = 72, pitch: float = 10.0, time: float = 0.0,
              roll: float = 0.0) -> Iterator[Frame]:
    """The frames of one full turn at ``pitch``°, posed lazily one by one.

    Each frame is posed with the previous one, so strokes at nearly equal depths keep their order
    (the model's depth hysteresis) instead of flickering.
    """
    ev = evaluator_for(model)
    previous: Frame | None = None
    for yaw in turntable_yaws(frames):
        previous = ev.pose(yaw, pitch, roll, time, previous=previous)
        yield previous
