"""Timing for the benchmarks: medians, since the machine is shared and noisy."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable


def median_seconds(fn: Callable[[], object], number: int, repeat: int = 7) -> float:
    """Median over ``repeat`` runs of the mean time of one call, in seconds (after one warm-up call)."""
    fn()
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        runs.append((time.perf_counter() - t0) / number)
    return statistics.median(runs)


def dragging(solver: object, rest_xy: object, handles: object) -> Callable[[], object]:
    """One drag of an ARAP solver per call: the first handle moves on a circle, a new position every call,
    as in an interactive drag; the others stay."""
    import numpy as np

    calls = iter(range(10**9))
    rest = np.asarray(rest_xy)[np.asarray(handles)]

    def one_drag() -> object:
        k = next(calls)
        target = rest.copy()
        target[0] += (40.0 * np.cos(0.01 * k), 40.0 * np.sin(0.01 * k))
        return solver.solve(target)  # type: ignore[attr-defined]

    return one_drag
