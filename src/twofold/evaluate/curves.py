"""Curve kinds turned into cubic Bézier control polygons.

The interpolating spline is a Catmull–Rom spline through its handles: the tangent at handle i is
(P[i+1] − P[i−1]) / 2, scaled by (1 − sharpness) so that a sharp handle makes a corner. Open curves use
one-sided tangents at their ends.

The subdivision curve (Di Fiore et al. §3.3) refines its control polygon `SUBDIVISION_LEVELS` times with
a local tension t in [0, 1] per control point: a vertex moves to (1 − t)·(P[i−1] + 6 P[i] + P[i+1]) / 8
+ t·P[i], a new edge point is (1 − s)·(P[i] + P[i+1]) / 2 + s·(−P[i−1] + 9 P[i] + 9 P[i+1] − P[i+2]) / 16
with s the mean tension of its ends. Tension 0 everywhere is the approximating cubic B-spline scheme;
tension 1 everywhere the interpolating four-point scheme, whose curve passes through the control points;
mixed tensions pull the curve toward some points only. Open curves keep their end points. The refined
polygon is drawn with straight segments.

Normal interpolation: a control point may prescribe the curve's normal there. It is carried as the
angle from the control polygon's direction at the point, (P[i+1] − P[i−1]), to the wanted tangent
line, so that it turns and mirrors with the drawing (`normal_offsets`). After each refinement step
the two neighbours a, b of the point's descendant v (new edge points, so the change stays local to
the point's own segments) are moved by ±(T − T'),
where T = (b − a)/2 is the polygon's tangent at v and T' its projection on the wanted line: their sum,
hence the B-spline limit point (a + 4v + b)/6, is kept, and the limit tangent (b − a) lies on the line.
At an open end, the one neighbour is projected onto the line through the end.

Every curve leaves here in the layout of `twofold.frame.Drawable`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def bezier_point_count_ok(n: int, closed: bool) -> bool:
    """Whether ``n`` control points form a cubic Bézier path (3k closed, 3k + 1 open)."""
    if closed:
        return n >= 3 and n % 3 == 0
    return n >= 4 and n % 3 == 1


def min_spline_points(closed: bool) -> int:
    return 3 if closed else 2


def spline_neighbours(n: int, closed: bool) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.float64]]:
    """For each of ``n`` handles: the index of the previous and next handle, and the tangent divisor.

    Closed curves wrap; an open curve's end takes the one-sided difference (divisor 1 instead of 2).
    """
    i = np.arange(n)
    if closed:
        return (i - 1) % n, (i + 1) % n, np.full(n, 2.0)
    prev = np.maximum(i - 1, 0)
    nxt = np.minimum(i + 1, n - 1)
    div = np.where((i == 0) | (i == n - 1), 1.0, 2.0)
    return prev, nxt, div


def spline_bezier_layout(n: int, closed: bool) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Where each Bézier control point of an ``n``-handle spline comes from.

    Returns ``(handle, role)``: the handle index and role 0 (the handle itself), 1 (handle + tangent/3)
    or 2 (handle − tangent/3) for each control point, in Drawable layout.
    """
    segs = n if closed else n - 1
    handle = [0]
    role = [0]
    for k in range(segs):
        j = (k + 1) % n
        handle += [k, j, j]
        role += [1, 2, 0]
    if closed:
        handle, role = handle[:-1], role[:-1]
    return np.asarray(handle, dtype=np.intp), np.asarray(role, dtype=np.intp)


def spline_to_bezier(points: NDArray[np.float64], closed: bool,
                     sharpness: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
    """Catmull–Rom handles (..., N, 2) to Bézier control polygons (..., 3N or 3N − 2, 2).

    sharpness : (..., N) float in [0, 1], or None for a smooth curve
    """
    n = points.shape[-2]
    prev, nxt, div = spline_neighbours(n, closed)
    tangent = (points[..., nxt, :] - points[..., prev, :]) / div[:, None]
    if sharpness is not None:
        tangent = tangent * (1.0 - sharpness)[..., None]
    stacked = np.concatenate([points, points + tangent / 3.0, points - tangent / 3.0], axis=-2)
    handle, role = spline_bezier_layout(n, closed)
    return stacked[..., role * n + handle, :]


SUBDIVISION_LEVELS = 3


def _subdivide_once(n: int, closed: bool, tension: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
    """One refinement step as a matrix (M, n) and the tension of the M new points."""
    m = 2 * n if closed else 2 * n - 1
    step = np.zeros((m, n))
    new_t = np.zeros(m)
    idx = lambda i: i % n if closed else min(max(i, 0), n - 1)  # noqa: E731
    for i in range(n):
        t = tension[i]
        row = 2 * i
        if not closed and i in (0, n - 1):
            step[row, i] = 1.0  # open curves keep their ends
        else:
            step[row, idx(i - 1)] += (1 - t) / 8
            step[row, i] += (1 - t) * 6 / 8 + t
            step[row, idx(i + 1)] += (1 - t) / 8
        new_t[row] = t
        if closed or i < n - 1:
            j = (i + 1) % n
            e = 2 * i + 1
            s_ = (tension[i] + tension[j]) / 2
            step[e, i] += (1 - s_) / 2 + s_ * 9 / 16
            step[e, j] += (1 - s_) / 2 + s_ * 9 / 16
            if closed or i > 0:
                step[e, idx(i - 1)] += -s_ / 16
            else:  # reflect the missing neighbour: 2·P0 − P1
                step[e, i] += -2 * s_ / 16
                step[e, j] += s_ / 16
            if closed or j < n - 1:
                step[e, idx(j + 1)] += -s_ / 16
            else:
                step[e, j] += -2 * s_ / 16
                step[e, i] += s_ / 16
            new_t[e] = s_
    return step, new_t


def subdivision_matrix(n: int, closed: bool, tension: NDArray[np.float64] | None = None,
                       levels: int = SUBDIVISION_LEVELS) -> NDArray[np.float64]:
    """The refined polygon of ``n`` control points as a matrix (M, n): refined = matrix @ points."""
    t = np.zeros(n) if tension is None else np.clip(np.asarray(tension, float), 0.0, 1.0)
    total = np.eye(n)
    for _ in range(levels):
        step, t = _subdivide_once(len(t), closed, t)
        total = step @ total
    return total


def polygon_directions(points: NDArray[np.float64], closed: bool) -> NDArray[np.float64]:
    """The control polygon's direction at each point (..., N, 2): P[i+1] − P[i−1], one-sided at open ends."""
    prev, nxt, _ = spline_neighbours(points.shape[-2], closed)
    return points[..., nxt, :] - points[..., prev, :]


def normal_offsets(points: NDArray[np.float64], normals_deg: NDArray[np.float64], closed: bool) -> NDArray[np.float64]:
    """Prescribed normals (N,) in degrees (NaN: free) as offsets (N,) in radians from the polygon's direction.

    The offset is the angle from the polygon's direction at the point to the wanted tangent line (the
    normal turned by −90°), in (−π/2, π/2]: a line has no sign. NaN where free or where the polygon has no
    direction (coinciding neighbours).
    """
    d = polygon_directions(np.asarray(points, float), closed)
    chord = np.arctan2(d[..., 1], d[..., 0])
    tangent = np.radians(np.asarray(normals_deg, float)) - np.pi / 2
    off = (tangent - chord + np.pi / 2) % np.pi - np.pi / 2
    return np.where(np.hypot(d[..., 0], d[..., 1]) > 1e-12, off, np.nan)


def _hold_tangents(q: NDArray[np.float64], at: NDArray[np.intp], lines: NDArray[np.float64],
                   closed: bool) -> None:
    """Turn the polygon ``q`` (M, 2) at vertices ``at`` so that its tangent there lies on ``lines`` (K, 2)."""
    m = len(q)
    for k, u in zip(at.tolist(), lines, strict=True):
        if not closed and k in (0, m - 1):
            j = 1 if k == 0 else m - 2
            q[j] = q[k] + float((q[j] - q[k]) @ u) * u
            continue
        a, b = (k - 1) % m, (k + 1) % m
        t = (q[b] - q[a]) / 2.0
        off_line = t - float(t @ u) * u
        q[a] += off_line
        q[b] -= off_line


def _subdivide_with_normals(points: NDArray[np.float64], closed: bool, tension: NDArray[np.float64],
                            offsets: NDArray[np.float64], levels: int = SUBDIVISION_LEVELS) -> NDArray[np.float64]:
    """One key's refined polygon (M, 2) under its prescribed normals (see the module notes)."""
    held = np.flatnonzero(np.isfinite(offsets))
    d = polygon_directions(points, closed)[held]
    angle = np.arctan2(d[:, 1], d[:, 0]) + offsets[held]
    lines = np.c_[np.cos(angle), np.sin(angle)]
    q = np.array(points, dtype=np.float64)
    t = tension
    for level in range(1, levels + 1):
        step, t = _subdivide_once(len(t), closed, t)
        q = step @ q
        _hold_tangents(q, held * 2**level, lines, closed)
    return q


def polyline_to_bezier(points: NDArray[np.float64], closed: bool) -> NDArray[np.float64]:
    """A polygon (..., K, 2) as straight cubic segments in Drawable layout."""
    nxt = np.roll(points, -1, axis=-2) if closed else points[..., 1:, :]
    cur = points if closed else points[..., :-1, :]
    seg = np.stack([cur, cur + (nxt - cur) / 3.0, cur + 2.0 * (nxt - cur) / 3.0], axis=-2)
    flat = seg.reshape(*seg.shape[:-3], -1, 2)
    return flat if closed else np.concatenate([flat, points[..., -1:, :]], axis=-2)


def straight_cubics(points: NDArray, nxt: NDArray[np.intp]) -> NDArray:
    """`polyline_to_bezier`'s rule for many polylines at once: per point P, with Q = ``points[nxt]`` the
    next point of its polyline, the rows ``[P, P + (Q − P)/3, P + 2(Q − P)/3]``: (N, 3, 2) for (N, 2)
    points, (N, 3) for complex ones (x + iy). Laid end to end, a ring's rows are its closed layout; an
    open polyline's, less the two after its last point, its open one."""
    third = (points.take(nxt, axis=0) - points) / 3.0
    rows = np.empty((len(points), 3, *points.shape[1:]), dtype=points.dtype)
    rows[:, 0] = points
    np.add(points, third, out=rows[:, 1])
    np.add(rows[:, 1], third, out=rows[:, 2])
    return rows


def subdivision_to_bezier(points: NDArray[np.float64], closed: bool,
                          tension: NDArray[np.float64] | None = None,
                          offsets: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
    """Subdivision control points (..., N, 2) with tensions (..., N) as Bézier control polygons.

    offsets : (..., N) prescribed normals as `normal_offsets` (NaN: free), or None.
    """
    pts = np.asarray(points, dtype=np.float64)
    n = pts.shape[-2]
    if offsets is not None and np.isfinite(offsets).any():
        lead = pts.shape[:-2]
        flat_p = pts.reshape(-1, n, 2)
        flat_t = np.broadcast_to(np.zeros(n) if tension is None else np.clip(np.asarray(tension, float), 0, 1),
                                 (*lead, n)).reshape(-1, n)
        flat_o = np.broadcast_to(np.asarray(offsets, float), (*lead, n)).reshape(-1, n)
        refined = np.stack([_subdivide_with_normals(p, closed, t, o)
                            for p, t, o in zip(flat_p, flat_t, flat_o, strict=True)])
        return polyline_to_bezier(refined.reshape(*lead, -1, 2), closed)
    if tension is None or np.ndim(tension) == 1:
        refined = subdivision_matrix(n, closed, tension) @ pts
    else:
        lead = pts.shape[:-2]
        flat_p = pts.reshape(-1, n, 2)
        flat_t = np.asarray(tension, float).reshape(-1, n)
        refined = np.stack([subdivision_matrix(n, closed, t) @ p for p, t in zip(flat_p, flat_t, strict=True)])
        refined = refined.reshape(*lead, -1, 2)
    return polyline_to_bezier(refined, closed)


def to_bezier(points: NDArray[np.float64], curve: str, closed: bool,
              sharpness: NDArray[np.float64] | None = None,
              offsets: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
    """Control points of any curve kind (..., N, 2) as Bézier control polygons (..., M, 2).

    ``sharpness`` (..., N) is the spline's sharpness, or the subdivision curve's tension, per point;
    ``offsets`` (..., N) a subdivision curve's prescribed normals (`normal_offsets`; NaN: free).
    """
    if curve == "spline":
        return spline_to_bezier(points, closed, sharpness)
    if curve == "subdivision":
        return subdivision_to_bezier(points, closed, sharpness, offsets)
    return np.asarray(points, dtype=np.float64)
