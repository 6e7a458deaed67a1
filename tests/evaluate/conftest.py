"""Geometry helpers for the evaluation tests, as fixtures."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from scipy.spatial.distance import cdist


def polygon_area(points: np.ndarray) -> float:
    """Shoelace area of a closed polygon (y down: positive is clockwise on screen)."""
    x, y = np.asarray(points, float).T
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def bezier_samples(control: np.ndarray, closed: bool, per_segment: int = 24) -> np.ndarray:
    """Points along a cubic Bézier path in Drawable layout: (S, 2)."""
    p = np.asarray(control, float)
    if closed:
        p = np.vstack([p, p[:1]])
    t = np.linspace(0.0, 1.0, per_segment, endpoint=False)[:, None]
    out = []
    for s in range((len(p) - 1) // 3):
        a, b, c, d = p[3 * s: 3 * s + 4]
        out.append((1 - t) ** 3 * a + 3 * (1 - t) ** 2 * t * b + 3 * (1 - t) * t ** 2 * c + t ** 3 * d)
    if not closed:
        out.append(p[-1:])
    return np.vstack(out)


def hausdorff(a: np.ndarray, b: np.ndarray) -> float:
    d = cdist(np.asarray(a, float), np.asarray(b, float))
    return float(max(d.min(axis=0).max(), d.min(axis=1).max()))


def assert_same_point_set(actual: np.ndarray, expected: np.ndarray, atol: float = 1e-9) -> None:
    """The two (N, 2) arrays hold the same points, in any order (each point matched once)."""
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    assert actual.shape == expected.shape
    d = cdist(actual, expected)
    used = np.zeros(len(expected), dtype=bool)
    for i in range(len(actual)):
        free = np.where(used, np.inf, d[i])
        j = int(np.argmin(free))
        assert free[j] <= atol, f"point {actual[i]} has no match in {expected}"
        used[j] = True


@pytest.fixture
def area() -> Callable[[np.ndarray], float]:
    return polygon_area


@pytest.fixture
def curve_samples() -> Callable[..., np.ndarray]:
    return bezier_samples


@pytest.fixture
def curve_distance() -> Callable[[np.ndarray, np.ndarray], float]:
    """Symmetric Hausdorff distance between two sampled curves."""
    return hausdorff


@pytest.fixture
def same_point_set() -> Callable[..., None]:
    return assert_same_point_set
