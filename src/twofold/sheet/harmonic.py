"""The parameterisation of a sheet onto a rectangle, for rolling (Yeh et al. §4.1, eq. 1).

The artist marks four points on the silhouette, in the paper's order a, c, b, d. The paper names the
sides of the parametric rectangle ab and cd (perpendicular to the rolling direction) and ac and bd (the
other two). For those four to be the sides of a rectangle, the corners must lie around the silhouette
as a → c → d → b: a and c span one side, b and d the opposite one, so the marking order a, c, b, d is
"one side, then the opposite side", not the order around the shape. Here the order around the shape
follows ``mesh.boundary`` (clockwise on screen), so that the map keeps the triangles' orientation:

=======  ============  ==============================================
corner   uv            boundary arc that starts there
=======  ============  ==============================================
a        (u0, v0)      a → c onto side ac, v = v0, u from u0 to u1
c        (u1, v0)      c → d onto side cd, u = u1, v from v0 to v1
d        (u1, v1)      d → b onto side bd, v = v1, u from u1 to u0
b        (u0, v1)      b → a onto side ab, u = u0, v from v1 to v0
=======  ============  ==============================================

u runs along the rolling direction, from side ab (u = u0) to side cd (u = u1). With points marked in
reading order on screen (a top left, c top right, b bottom left, d bottom right) u grows to the right
and v downward, like x and y. The roller packs the front into ``region=(0, 0, 0.5, 1)`` and the back
into ``region=(0.5, 0, 1, 1)``.

Each arc goes onto its side by arc length (chord-length parameterisation); the interior vertices then
solve the Dirichlet problem of eq. (1) with cotangent weights. On a constrained Delaunay mesh
(`twofold.sheet.mesh.triangulate`) the weights of interior edges are never negative and no edge joins
two boundary vertices, so by Tutte's and Floater's theorem the map is an embedding and no triangle flips
(strictly so where no weight is exactly zero, as four cocircular points would make one). The interior
block of the system depends on the mesh alone, so it is factorised once per mesh (LDLᵀ, by qdldl,
Apache-2.0) and kept while the mesh lives: mapping the back after the front, or corners marked again,
costs a fraction of the first call.

A mesh with holes is refused: with the hole's boundary left free the map is not guaranteed to be one to
one, and the paper's sheets have none. Mesh the outline without its holes (``Polygon(outline.exterior)``)
to roll such a shape.
"""

from __future__ import annotations

import weakref

import numpy as np
import qdldl
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from twofold.errors import SheetError
from twofold.sheet.mesh import SheetMesh, signed_areas

#: the corners in the order the artist marks them, for messages
CORNER_NAMES = ("a", "c", "b", "d")


def _cot_weights(
    vertices: NDArray[np.float64], triangles: NDArray[np.int64]
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
    """The cotangent of each triangle corner with the edge opposite it: i (3M,), j (3M,), cot (3M,).

    Entry t + k·M is corner k of triangle t, and (i, j) are the other two corners.
    """
    # corner by corner, as (M,) columns: numpy's column shuffles of (M, 3) arrays cost several times more
    t0, t1, t2 = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    vx, vy = vertices[:, 0], vertices[:, 1]
    x0, x1, x2 = np.take(vx, t0), np.take(vx, t1), np.take(vx, t2)
    y0, y1, y2 = np.take(vy, t0), np.take(vy, t1), np.take(vy, t2)
    # the edge opposite corner k runs between the other two: e_k = p[k+2] − p[k+1]
    ex0, ex1, ex2 = x2 - x1, x0 - x2, x1 - x0
    ey0, ey1, ey2 = y2 - y1, y0 - y2, y1 - y0
    twice_area = np.abs(ex1 * ey2 - ey1 * ex2)
    if len(triangles) and not twice_area.min() > 0.0:
        t = int(np.argmin(twice_area))
        raise SheetError(f"triangles[{t}] {triangles[t].tolist()} has no area: its cotangents are infinite")
    # corner k sees its two edges as −e_{k+1} and e_{k+2}: cot = (u · w) / |u × w|
    neg = -twice_area
    cot = np.concatenate([(ex1 * ex2 + ey1 * ey2) / neg, (ex2 * ex0 + ey2 * ey0) / neg, (ex0 * ex1 + ey0 * ey1) / neg])
    i = np.concatenate([t1, t2, t0])
    j = np.concatenate([t2, t0, t1])
    return i, j, cot


def cotangent_laplacian(vertices: ArrayLike, triangles: ArrayLike) -> sp.csr_matrix:
    """The cotangent Laplacian of a triangle mesh (eq. 1): (N, N) sparse, symmetric, rows summing to 0.

    ``L[i, j] = −(cot α_ij + cot β_ij)`` for an edge (i, j), with α_ij and β_ij the angles opposite the
    edge (one angle on a boundary edge), and ``L[i, i] = −Σ_j L[i, j]``. These are the paper's weights,
    twice the linear finite-element stiffness matrix: ``xᵀ L x = 2 Σ_t area_t |∇x|²``. Linear functions
    are in its kernel at interior vertices.

    Parameters
    ----------
    vertices : (N, 2) float
    triangles : (M, 3) int
        Either orientation; a triangle without area raises `SheetError`.
    """
    v = np.asarray(vertices, dtype=np.float64)
    t = np.asarray(triangles, dtype=np.int64)
    if v.ndim != 2 or v.shape[1] != 2 or t.ndim != 2 or t.shape[1] != 3:
        raise SheetError(
            f"cotangent_laplacian: expected (N, 2) vertices and (M, 3) triangles, found {v.shape}, {t.shape}"
        )
    i, j, w = _cot_weights(v, t)
    n = len(v)
    rows = np.concatenate([i, j, i, j])
    cols = np.concatenate([j, i, i, j])
    vals = np.concatenate([-w, -w, w, w])
    return sp.csr_matrix((vals, (rows, cols)), shape=(n, n))


def _corner_positions(mesh: SheetMesh, corners: ArrayLike) -> NDArray[np.int64]:
    """Where the corners (a, c, b, d), as vertex indices, lie along ``mesh.boundary``: (4,) positions.

    Raises `SheetError` unless they are four distinct boundary vertices around the boundary in the
    order a → c → d → b.
    """
    idx = np.asarray(corners)
    if idx.shape != (4,) or not np.issubdtype(idx.dtype, np.integer):
        raise SheetError(f"corners: expected four vertex indices (a, c, b, d), found {corners!r}")
    where = np.full(len(mesh.vertices), -1, dtype=np.int64)
    where[mesh.boundary] = np.arange(len(mesh.boundary))
    if idx.min() < 0 or idx.max() >= len(mesh.vertices):
        raise SheetError(f"corners {idx.tolist()}: vertex indices must lie in 0..{len(mesh.vertices) - 1}")
    pos = where[idx]
    for name, vertex, p in zip(CORNER_NAMES, idx, pos):
        if p < 0:
            raise SheetError(f"corner {name}: vertex {int(vertex)} is not on the outer boundary")
    for k in range(4):
        for m in range(k + 1, 4):
            if idx[k] == idx[m]:
                raise SheetError(
                    f"corners {CORNER_NAMES[k]} and {CORNER_NAMES[m]} are the same boundary vertex {int(idx[k])}"
                )
    n = len(mesh.boundary)
    a, c, b, d = pos
    off_c, off_d, off_b = (c - a) % n, (d - a) % n, (b - a) % n
    if not off_c < off_d < off_b:
        order = "".join(CORNER_NAMES[k] for k in np.argsort((pos - a) % n))
        if off_b < off_d < off_c:
            hint = "they go round the other way: swap a with b and c with d (or mark them clockwise on screen)"
        else:
            hint = "ac and bd must be opposite sides of the rectangle, ab and cd the other two"
        raise SheetError(
            f"corners (a, c, b, d): around the boundary (clockwise on screen) they come as {', '.join(order)}, "
            f"expected a, c, d, b; {hint}"
        )
    return pos


def snap_to_boundary(mesh: SheetMesh, points: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """The boundary vertex nearest each of the four marked corners (a, c, b, d).

    Parameters
    ----------
    mesh : SheetMesh
    points : (4, 2) float
        The marked points a, c, b, d, in pixels, in the order the paper marks them.

    Returns
    -------
    indices : (4,) int64
        Vertex indices on ``mesh.boundary``, for `rectangle_map`.
    distances : (4,) float64
        How far each point was from its vertex, in pixels (a caller may warn when it is large).

    Raises
    ------
    SheetError
        When two points snap to one vertex, or the vertices do not lie around the boundary as
        a → c → d → b (see the module notes).
    """
    pts = np.asarray(points, dtype=np.float64)
    if pts.shape != (4, 2) or not np.isfinite(pts).all():
        raise SheetError(f"corners: expected four finite points (a, c, b, d) as (4, 2), found shape {pts.shape}")
    ring = np.take(mesh.vertices, mesh.boundary, axis=0)
    dx = pts[:, 0:1] - ring[None, :, 0]
    dy = pts[:, 1:2] - ring[None, :, 1]
    d2 = dx * dx + dy * dy
    nearest = np.argmin(d2, axis=1)
    indices = mesh.boundary[nearest].astype(np.int64)
    distances = np.sqrt(d2[np.arange(4), nearest])
    _corner_positions(mesh, indices)
    return indices, distances


def _check_region(region: ArrayLike) -> tuple[float, float, float, float]:
    r = np.asarray(region, dtype=np.float64)
    if r.shape != (4,) or not np.isfinite(r).all() or not (r[0] < r[2] and r[1] < r[3]):
        raise SheetError(f"region: expected finite (u0, v0, u1, v1) with u0 < u1 and v0 < v1, found {region!r}")
    return float(r[0]), float(r[1]), float(r[2]), float(r[3])


def rectangle_map(
    mesh: SheetMesh, corners: ArrayLike, region: tuple[float, float, float, float] = (0.0, 0.0, 1.0, 1.0)
) -> NDArray[np.float64]:
    """The harmonic map of the sheet onto the rectangle ``region`` (eq. 1): uv (N, 2).

    Parameters
    ----------
    mesh : SheetMesh
        Without holes.
    corners : (4,) int
        Vertex indices (a, c, b, d) on ``mesh.boundary``, as `snap_to_boundary` gives them; around the
        boundary they must come as a → c → d → b (see the module notes).
    region : (u0, v0, u1, v1)
        The rectangle: a goes to (u0, v0), c to (u1, v0), d to (u1, v1), b to (u0, v1).

    Returns
    -------
    uv : (N, 2) float64
        Boundary vertices on the rectangle's sides by arc length, interior vertices harmonic.

    Raises
    ------
    SheetError
        For a mesh with holes, corners out of order, or a bad region.
    """
    if mesh.holes:
        raise SheetError(
            f"rectangle_map: the mesh has {len(mesh.holes)} hole(s); a rectangle parameterisation needs a "
            "sheet without holes (mesh Polygon(outline.exterior) to roll this shape)"
        )
    u0, v0, u1, v1 = _check_region(region)
    pos = _corner_positions(mesh, corners)
    n_b = len(mesh.boundary)
    verts = mesh.vertices
    # the boundary from a, once round: arcs a→c, c→d, d→b, b→a end at offsets oc, od, ob, n_b
    start = int(pos[0])
    ring = np.concatenate([mesh.boundary[start:], mesh.boundary[:start]])
    oc, ob, od = (pos[1:] - pos[0]) % n_b
    xy = np.take(verts, ring, axis=0)
    d = np.concatenate([xy[1:], xy[:1]]) - xy
    step = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1])
    cum = np.concatenate([[0.0], np.cumsum(step)])
    starts = np.array([0, oc, od, ob])
    ends = np.array([oc, od, ob, n_b])
    k = np.arange(n_b)
    arc = np.searchsorted(starts, k, side="right") - 1
    t = (cum[k] - cum[starts[arc]]) / (cum[ends[arc]] - cum[starts[arc]])
    du, dv = u1 - u0, v1 - v0
    ring_uv = np.empty((n_b, 2))
    ring_uv[:, 0] = np.choose(arc, [u0 + t * du, np.full(n_b, u1), u1 - t * du, np.full(n_b, u0)])
    ring_uv[:, 1] = np.choose(arc, [np.full(n_b, v0), v0 + t * dv, np.full(n_b, v1), v1 - t * dv])

    uv = np.zeros((len(verts), 2))
    uv[ring] = ring_uv
    if mesh.on_boundary.all():
        return uv
    system = _inner_system(mesh)
    inner_uv = system.solve(uv)
    uv[system.inner, 0] = inner_uv[:, 0]
    uv[system.inner, 1] = inner_uv[:, 1]
    return uv


class _InnerSystem:
    """The interior block of a mesh's cotangent Laplacian, factorised, with the weights for the
    right-hand side: it depends on the mesh alone, not on the corners or the region."""

    def __init__(self, mesh: SheetMesh) -> None:
        vertices = mesh.vertices
        i, j, w = _cot_weights(vertices, mesh.triangles)
        n_all = len(vertices)
        self.inner = np.flatnonzero(~mesh.on_boundary)
        n = len(self.inner)
        # int32 indices: the sparse matrix and its factorisation keep them as they are
        number = np.full(n_all, -1, dtype=np.int32)
        number[self.inner] = np.arange(n, dtype=np.int32)
        diag = np.take(np.bincount(i, weights=w, minlength=n_all) + np.bincount(j, weights=w, minlength=n_all),
                       self.inner)
        ri = np.take(number, i)
        rj = np.take(number, j)
        inner_i = ri >= 0
        inner_j = rj >= 0
        both = np.flatnonzero(inner_i & inner_j)
        # the weights that pull an inner vertex toward a boundary one, for the right-hand side
        pull_i = np.flatnonzero(inner_i & ~inner_j)
        pull_j = np.flatnonzero(inner_j & ~inner_i)
        self.pull_row = np.concatenate([np.take(ri, pull_i), np.take(rj, pull_j)])
        self.pull_from = np.concatenate([np.take(j, pull_i), np.take(i, pull_j)])
        self.pull_w = np.concatenate([np.take(w, pull_i), np.take(w, pull_j)])
        ri, rj, wb = np.take(ri, both), np.take(rj, both), np.take(w, both)
        # the upper triangle (the two triangles beside an edge add up), every diagonal entry in it
        diag_idx = np.arange(n, dtype=np.int32)
        rows = np.concatenate([np.minimum(ri, rj), diag_idx])
        cols = np.concatenate([np.maximum(ri, rj), diag_idx])
        upper = sp.csc_matrix((np.concatenate([-wb, diag]), (rows, cols)), shape=(n, n))
        try:
            # symmetric positive definite (a Dirichlet block of a stiffness matrix): an LDLᵀ
            # factorisation in a fill-reducing (AMD) order, from the upper triangle alone, takes
            # about a quarter less time than SuperLU's LU of the whole matrix
            self.ldl = qdldl.Solver(upper, upper=True)
        except RuntimeError as exc:
            raise SheetError(
                f"rectangle_map: the cotangent system of {n} interior vertices is singular ({exc})"
            ) from exc

    def solve(self, values: NDArray[np.float64]) -> NDArray[np.float64]:
        """Values (I, 2) at the inner vertices with ``L x = 0`` there, given ``values`` (N, 2) at the
        boundary vertices (the rest are not read).

        Row by row, ``L_II x_I = −L_IB x_B`` reads
        ``Σ_j w_ij x_i − Σ_{j inner} w_ij x_j = Σ_{j boundary} w_ij x_j``.
        """
        n = len(self.inner)
        x = np.empty((n, 2))
        for k in range(2):
            pulled = self.pull_w * np.take(values[:, k], self.pull_from)
            x[:, k] = self.ldl.solve(np.bincount(self.pull_row, weights=pulled, minlength=n))
        if not np.isfinite(x).all():
            raise SheetError(
                f"rectangle_map: the cotangent system of {len(self.inner)} interior vertices has no finite solution"
            )
        return np.asarray(x, dtype=np.float64)


# the factorised system of each live mesh: the roller maps the front and the back, and the artist may
# mark the corners again, on one mesh; the entry goes with the mesh
_SYSTEMS: weakref.WeakKeyDictionary[SheetMesh, _InnerSystem] = weakref.WeakKeyDictionary()


def _inner_system(mesh: SheetMesh) -> _InnerSystem:
    system = _SYSTEMS.get(mesh)
    if system is None:
        system = _SYSTEMS[mesh] = _InnerSystem(mesh)
    return system


def flipped_triangles(uv: ArrayLike, triangles: ArrayLike) -> NDArray[np.int64]:
    """Indices of the triangles whose signed area in ``uv`` is ≤ 0: (F,) int64.

    The mesh's triangles are positive in (x, y) (`SheetMesh`), so these are the ones the map turned over
    or squashed flat.

    Parameters
    ----------
    uv : (N, 2) float
    triangles : (M, 3) int
    """
    return np.flatnonzero(signed_areas(np.asarray(uv, dtype=np.float64), np.asarray(triangles, dtype=np.int64)) <= 0.0)
