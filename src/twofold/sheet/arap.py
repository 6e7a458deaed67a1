"""As-rigid-as-possible shape manipulation with point handles (Yeh et al. §6.2, after Igarashi et al. 2005).

The engine deforms a triangle mesh so that chosen vertices (handles) go where the user drags them while
every triangle stays as close to its rest shape as it can. It works in two linear least-squares steps:

1. **Similarity step.** Each face f may move by its own best similarity (eq. 5). With ``A_f`` the 6 × 4
   matrix of the face's rest vertices (eq. 6) and ``b_f'`` its deformed coordinates, the conformal error is
   ``Ω_s = ||(A_f (A_fᵀA_f)⁻¹ A_fᵀ − I) b_f'||²``; step 1 minimises ``Σ_f Ω_s + w Ω_H`` with
   ``Ω_H = Σ_i ||v'_i − H_i||²`` over the handles.
2. **Scale-adjusting step.** Each face's similarity ``T_f = [[s, −r], [r, s]]`` is fitted to the step-1
   result and rescaled to the rotation ``T'_f = T_f / sqrt(s² + r²)``; step 2 minimises
   ``Σ_f Σ_{(i,j) ∈ E(f)} ||(v'_i − v'_j) − T'_f (v_i − v_j)||² + w Ω_H`` (eq. 7).

Both normal matrices depend only on the rest mesh, the handle set and ``w``, so `ArapSolver` factorises
them once; a drag (`ArapSolver.solve`) only back-substitutes. Vertices are stored interleaved in step 1
(``x_0, y_0, x_1, y_1, …``) because the similarity energy couples x and y; step 2's energy does not, so
its one N × N matrix serves x and y in a single two-column solve.

The handle weight ``w`` makes the handles soft: at the optimum, handle h misses its target by exactly
``(K v' − b)_h / w``, the pull of the shape energy at h over ``w``, where ``K v = b`` is the shape part of
the normal equations (``b = 0`` in step 1). ``K`` is dimensionless (step 1: a
sum of 6 × 6 projectors, one per face; step 2: an edge Laplacian), so the miss is bounded by the faces at
the handle, ``n_h``, over ``w``: step 1 misses by at most ``√3 n_h δ_h / w`` (``δ_h`` the largest move
of a vertex of those faces from rest), step 2 by at most ``2 n_h ε_h / w`` (``ε_h`` the largest misfit
``|(v'_i − v'_j) − T'_f (v_i − v_j)|`` of an edge at the handle). With ``w = 1000`` that is about
10⁻⁴ to a few 10⁻³ of the drag distance on the meshes of the tests.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import sparse
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import SuperLU, splu

from twofold.errors import SheetError

__all__ = ["ArapSolver", "rigid_fit", "DEFAULT_WEIGHT"]

#: the handle weight w of the paper ("w = 1000 in all our experiments")
DEFAULT_WEIGHT = 1000.0

# twice a face's area below this fraction of its longest edge squared is a degenerate (flat) face
_FLAT_FACE = 1e-12

# the three edges (i, j) of a face, as positions in its vertex triple: E(f) of eq. 7
_FACE_EDGES = np.array([[0, 1], [1, 2], [2, 0]])

# Up to this many handles the solver keeps step 1's answer to each handle coordinate (2H dense columns,
# found by back-substitution at construction): step 1 of a drag is then a small dense product instead of
# a sparse triangular solve, which is the slowest part of a drag. Beyond it the columns cost more memory
# and construction time than the back-substitution they save.
_RESPONSE_MAX_HANDLES = 32


def rigid_fit(src: ArrayLike, dst: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The least-squares rigid motion (rotation, no reflection, then translation) taking ``src`` to ``dst``.

    Parameters
    ----------
    src, dst : (P, 2) float
        Corresponding points, ``P ≥ 1``.

    Returns
    -------
    R : (2, 2) float
        A rotation (``det R = 1``); the identity when the points do not fix one (all ``src`` coincide).
    t : (2,) float
        The translation: ``dst ≈ src @ R.T + t``.

    Raises
    ------
    SheetError
        When the arrays are not both (P, 2) with the same P ≥ 1, or hold a value that is not finite.
    """
    a = np.asarray(src, dtype=float)
    b = np.asarray(dst, dtype=float)
    if a.ndim != 2 or a.shape[1] != 2 or a.shape != b.shape or a.shape[0] == 0:
        raise SheetError(f"rigid_fit: expected two (P, 2) arrays with the same P ≥ 1, got {a.shape} and {b.shape}")
    if not (np.isfinite(a).all() and np.isfinite(b).all()):
        raise SheetError("rigid_fit: the points must be finite")
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    p, q = a - ca, b - cb
    # in 2D the best rotation angle has a closed form: atan2 of the summed cross and dot products
    cos_sum = float(np.sum(p * q))
    sin_sum = float(np.sum(p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0]))
    theta = np.arctan2(sin_sum, cos_sum)
    c, s = np.cos(theta), np.sin(theta)
    rot = np.array([[c, -s], [s, c]])
    return rot, cb - rot @ ca


def _check_mesh(vertices: ArrayLike, triangles: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The mesh as a (N, 2) float and a (M, 3) int array, after checking shapes, indices and flat faces."""
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
        raise SheetError(f"ARAP mesh: vertices must be (N, 2) with N ≥ 3, got shape {v.shape}")
    if not np.isfinite(v).all():
        bad = np.flatnonzero(~np.isfinite(v).all(axis=1))
        raise SheetError(f"ARAP mesh: vertices {bad[:5].tolist()} are not finite")
    t_in = np.asarray(triangles)
    if t_in.ndim != 2 or t_in.shape[1] != 3 or t_in.shape[0] == 0:
        raise SheetError(f"ARAP mesh: triangles must be (M, 3) with M ≥ 1, got shape {t_in.shape}")
    if not np.issubdtype(t_in.dtype, np.integer):
        raise SheetError(f"ARAP mesh: triangles must hold integer vertex indices, got dtype {t_in.dtype}")
    t = t_in.astype(np.int64)
    n = v.shape[0]
    out = np.flatnonzero(((t < 0) | (t >= n)).any(axis=1))
    if out.size:
        raise SheetError(f"ARAP mesh: triangles {out[:5].tolist()} index vertices outside 0..{n - 1} "
                         f"(triangles[{out[0]}] = {t[out[0]].tolist()})")
    repeated = np.flatnonzero((t[:, 0] == t[:, 1]) | (t[:, 1] == t[:, 2]) | (t[:, 2] == t[:, 0]))
    if repeated.size:
        raise SheetError(f"ARAP mesh: triangles {repeated[:5].tolist()} repeat a vertex "
                         f"(triangles[{repeated[0]}] = {t[repeated[0]].tolist()})")
    p = v[t]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    twice_area = np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    longest_sq = np.max(np.sum((p - np.roll(p, 1, axis=1)) ** 2, axis=2), axis=1)
    flat = np.flatnonzero(twice_area <= _FLAT_FACE * longest_sq)
    if flat.size:
        raise SheetError(f"ARAP mesh: triangles {flat[:5].tolist()} are degenerate (zero area; "
                         f"triangles[{flat[0]}] = {t[flat[0]].tolist()})")
    unused = np.setdiff1d(np.arange(n), t.ravel())
    if unused.size:
        # a vertex in no face has no shape energy, so nothing would decide where it goes
        raise SheetError(f"ARAP mesh: vertices {unused[:5].tolist()} are in no triangle")
    return v, t


def _check_handles(handles: ArrayLike, n: int) -> NDArray[np.int64]:
    """The handle indices as a (H,) int array, after checking type, range and duplicates."""
    h_in = np.asarray(handles)
    if h_in.ndim != 1:
        raise SheetError(f"ARAP handles: expected a (H,) array of vertex indices, got shape {h_in.shape}")
    if h_in.size and (not np.issubdtype(h_in.dtype, np.integer) or h_in.dtype == np.bool_):
        raise SheetError(f"ARAP handles: vertex indices must be integers, got dtype {h_in.dtype}")
    h = h_in.astype(np.int64)
    if h.size == 0:
        raise SheetError("ARAP handles: no handles; at least one vertex must be held")
    out = h[(h < 0) | (h >= n)]
    if out.size:
        raise SheetError(f"ARAP handles: indices {out[:5].tolist()} are outside the vertices 0..{n - 1}")
    uniq, counts = np.unique(h, return_counts=True)
    if (counts > 1).any():
        raise SheetError(f"ARAP handles: vertices {uniq[counts > 1][:5].tolist()} are given more than once")
    return h


def _check_components(vertices: NDArray[np.float64], triangles: NDArray[np.int64],
                      handles: NDArray[np.int64]) -> None:
    """Raise unless every connected piece of the mesh holds two handles at different rest positions.

    Step 1's shape energy is zero for any similarity of a piece (4 degrees of freedom), so one handle
    leaves its rotation and scale free and the normal matrix singular.
    """
    n = vertices.shape[0]
    i, j = triangles[:, _FACE_EDGES[:, 0]].ravel(), triangles[:, _FACE_EDGES[:, 1]].ravel()
    graph = sparse.coo_matrix((np.ones(i.size), (i, j)), shape=(n, n))
    count, label = connected_components(graph, directed=False)
    for piece in range(count):
        held = handles[label[handles] == piece]
        spread = np.ptp(vertices[held], axis=0).max() if held.size else 0.0
        if held.size < 2 or spread == 0.0:
            first = int(np.flatnonzero(label == piece)[0])
            raise SheetError(
                f"ARAP handles: the mesh piece containing vertex {first} holds {held.size} handle(s)"
                f"{' at one rest position' if held.size >= 2 else ''}; each connected piece needs at least "
                f"two handles at different positions to fix its rotation and scale")


class ArapSolver:
    """Two-step as-rigid-as-possible deformation of one rest mesh for one set of point handles.

    Construction checks the mesh and handles, assembles both normal matrices and factorises them
    (sparse LU on CSC, symmetric mode); `solve` then costs at most two back-substitutions and a few
    vectorised passes over the faces, whatever the handle positions. With up to 32 handles step 1's
    answer to each handle coordinate is also kept, so a drag's step 1 is a small dense product and its
    only back-substitution is step 2's (x and y together).

    Parameters
    ----------
    vertices : (N, 2) float
        Rest positions. Every vertex must be in some triangle.
    triangles : (M, 3) int
        Faces as vertex indices, either orientation; none degenerate (zero area or a repeated vertex).
    handles : (H,) int
        The held vertices, distinct. With one handle the mesh translates rigidly to follow it (the
        answer with zero energy in both steps that neither turns nor scales the shape); with two or
        more, every connected piece of the mesh needs two handles at different rest positions.
    weight : float
        ``w``, the weight of the handle term against the shape energy (the paper's 1000).

    Raises
    ------
    SheetError
        For a bad mesh (shapes, indices, non-finite values, degenerate faces, unused vertices), bad
        handles (none, out of range, repeated, not integers, too few on a piece) or a weight that is
        not finite and positive.
    """

    def __init__(self, vertices: ArrayLike, triangles: ArrayLike, handles: ArrayLike,
                 weight: float = DEFAULT_WEIGHT) -> None:
        v, t = _check_mesh(vertices, triangles)
        h = _check_handles(handles, v.shape[0])
        w = float(weight)
        if not (np.isfinite(w) and w > 0.0):
            raise SheetError(f"ARAP weight: expected a finite positive number, got {weight!r}")
        self._vertices = v.copy()
        self._vertices.flags.writeable = False
        self._triangles = t.copy()
        self._triangles.flags.writeable = False
        self._handles = h.copy()
        self._handles.flags.writeable = False
        self._weight = w
        self._translate_only = h.size == 1
        if self._translate_only:
            return
        _check_components(v, t, h)
        n, m = v.shape[0], t.shape[0]

        # --- step 1: per-face projector onto the similarities of the rest face (eqs. 5-6) ---
        # Centring each face on its centroid changes A_f's columns by multiples of the translation
        # columns only, so the column space and hence the projector and (s, r) are the paper's; it keeps
        # A_fᵀA_f well conditioned for meshes far from the origin.
        p = v[t] - v[t].mean(axis=1, keepdims=True)  # (M, 3, 2)
        rows_xy = np.zeros((m, 3, 2, 4))  # eq. 6: the rows (x, −y, 1, 0) and (y, x, 0, 1) of each vertex
        rows_xy[:, :, 0, 0], rows_xy[:, :, 0, 1], rows_xy[:, :, 0, 2] = p[:, :, 0], -p[:, :, 1], 1.0
        rows_xy[:, :, 1, 0], rows_xy[:, :, 1, 1], rows_xy[:, :, 1, 3] = p[:, :, 1], p[:, :, 0], 1.0
        a_f = rows_xy.reshape(m, 6, 4)
        a_t = a_f.transpose(0, 2, 1)
        pinv = np.linalg.solve(a_t @ a_f, a_t)  # (M, 4, 6): [s, r, u, v] = pinv @ b_f'
        q_f = np.eye(6) - a_f @ pinv  # (M, 6, 6): Ω_s = b_f'ᵀ Q_f b_f' since Q_f is a symmetric projector
        dofs = (2 * t[:, :, None] + np.arange(2)).reshape(m, 6)  # interleaved x, y of each face
        hdofs = (2 * h[:, None] + np.arange(2)).ravel()
        rows = np.concatenate([np.broadcast_to(dofs[:, :, None], (m, 6, 6)).ravel(), hdofs])
        cols = np.concatenate([np.broadcast_to(dofs[:, None, :], (m, 6, 6)).ravel(), hdofs])
        data = np.concatenate([q_f.ravel(), np.full(hdofs.size, w)])
        k1 = sparse.csc_matrix((data, (rows, cols)), shape=(2 * n, 2 * n))
        self._lu1 = _factorise(k1)
        self._hdofs = hdofs
        # (s, r) of every face from the step-1 result x as one sparse product: fit @ x -> (2M,)
        fit_rows = np.broadcast_to(np.arange(2 * m).reshape(m, 2, 1), (m, 2, 6)).ravel()
        fit_cols = np.broadcast_to(dofs[:, None, :], (m, 2, 6)).ravel()
        self._fit = sparse.csr_matrix((pinv[:, :2, :].ravel(), (fit_rows, fit_cols)), shape=(2 * m, 2 * n))
        # step 1 is linear in the handle targets: x = K1⁻¹ (w E H) with E the handle columns
        self._response: NDArray[np.float64] | None = None
        self._fit_response: NDArray[np.float64] | None = None
        if h.size <= _RESPONSE_MAX_HANDLES:
            unit = np.zeros((2 * n, hdofs.size))
            unit[hdofs, np.arange(hdofs.size)] = w
            self._response = self._lu1.solve(unit)  # (2N, 2H)
            self._fit_response = np.asarray(self._fit @ self._response)  # (2M, 2H): H -> (s, r) per face

        # --- step 2: edge energy of eq. 7, same N × N matrix for x and y ---
        ei, ej = t[:, _FACE_EDGES[:, 0]].ravel(), t[:, _FACE_EDGES[:, 1]].ravel()  # (3M,) face by face
        e = np.arange(3 * m)
        incidence = sparse.csr_matrix(
            (np.r_[np.ones(3 * m), -np.ones(3 * m)], (np.r_[e, e], np.r_[ei, ej])), shape=(3 * m, n))
        pin = sparse.csc_matrix((np.full(h.size, w), (h, h)), shape=(n, n))
        self._lu2 = _factorise((incidence.T @ incidence).tocsc() + pin)
        # The right-hand side is Σ_f Σ_{(i,j) ∈ E(f)} ±T'_f (v_i − v_j) at i and j. Vertex i of face f
        # gets T'_f applied to (v_i − v_next) − (v_prev − v_i) = 3 (v_i − centroid_f), so the whole sum is
        # one sparse product with the (cos, sin) of every face's rotation, built here once.
        arm = 3.0 * p  # (M, 3, 2)
        ax, ay = arm[:, :, 0], arm[:, :, 1]
        row_x = np.broadcast_to(2 * t, (m, 3))
        col_c = np.broadcast_to(2 * np.arange(m)[:, None], (m, 3))
        rows = np.concatenate([row_x, row_x, row_x + 1, row_x + 1], axis=None)
        cols = np.concatenate([col_c, col_c + 1, col_c, col_c + 1], axis=None)
        data = np.concatenate([ax, -ay, ay, ax], axis=None)  # [[cos, −sin], [sin, cos]] @ arm
        self._rotated_arms = sparse.csr_matrix((data, (rows, cols)), shape=(2 * n, 2 * m))

    @property
    def vertices(self) -> NDArray[np.float64]:
        """Rest positions: (N, 2) float, read-only."""
        return self._vertices

    @property
    def triangles(self) -> NDArray[np.int64]:
        """Faces: (M, 3) int, read-only."""
        return self._triangles

    @property
    def handles(self) -> NDArray[np.int64]:
        """Held vertex indices: (H,) int, read-only, in the order `solve` takes their positions."""
        return self._handles

    @property
    def weight(self) -> float:
        """``w``, the handle weight."""
        return self._weight

    def _handle_targets(self, handle_xy: ArrayLike) -> NDArray[np.float64]:
        xy = np.asarray(handle_xy, dtype=float)
        if xy.shape != (self._handles.size, 2):
            raise SheetError(f"ARAP solve: expected handle positions of shape ({self._handles.size}, 2), "
                             f"one row per handle, got {xy.shape}")
        if not np.isfinite(xy).all():
            bad = np.flatnonzero(~np.isfinite(xy).all(axis=1))
            raise SheetError(f"ARAP solve: handle positions {bad[:5].tolist()} "
                             f"(vertices {self._handles[bad[:5]].tolist()}) are not finite")
        return xy

    def _step1(self, xy: NDArray[np.float64]) -> NDArray[np.float64]:
        """Step 1's interleaved (2N,) answer."""
        if self._response is not None:
            return self._response @ xy.ravel()
        rhs = np.zeros(2 * self._vertices.shape[0])
        rhs[self._hdofs] = self._weight * xy.ravel()
        solved: NDArray[np.float64] = self._lu1.solve(rhs)
        return solved

    def similarity_step(self, handle_xy: ArrayLike) -> NDArray[np.float64]:
        """Step 1 only: the mesh minimising ``Σ_f Ω_s + w Ω_H``.

        Parameters
        ----------
        handle_xy : (H, 2) float
            Target position of each handle, in the order of `handles`.

        Returns
        -------
        (N, 2) float
            Deformed vertex positions. Handles moved by one similarity reproduce it at every vertex.
        """
        xy = self._handle_targets(handle_xy)
        if self._translate_only:
            return self._vertices + (xy[0] - self._vertices[self._handles[0]])
        return self._step1(xy).reshape(-1, 2)

    def solve(self, handle_xy: ArrayLike) -> NDArray[np.float64]:
        """Both steps: the as-rigid-as-possible mesh (N, 2) for ``handle_xy`` (H, 2), as `similarity_step` takes.

        Handles moved by one rigid motion reproduce it at every vertex. A face that step 1 shrinks to a
        point (only when handles are dragged onto one another) has no rotation of its own; it keeps its
        rest orientation in step 2.
        """
        xy = self._handle_targets(handle_xy)
        if self._translate_only:
            return self._vertices + (xy[0] - self._vertices[self._handles[0]])
        if self._fit_response is not None:
            sr = (self._fit_response @ xy.ravel()).reshape(-1, 2)  # (M, 2): (s, r) of T_f per face
        else:
            sr = (self._fit @ self._step1(xy)).reshape(-1, 2)
        norm = np.hypot(sr[:, 0], sr[:, 1])
        shrunk = norm == 0.0
        if shrunk.any():
            norm[shrunk] = 1.0
            sr[shrunk] = (1.0, 0.0)
        rotation = sr / norm[:, None]  # (M, 2): (cos, sin) of T'_f = T_f / sqrt(s² + r²)
        rhs = (self._rotated_arms @ rotation.ravel()).reshape(-1, 2)
        rhs[self._handles] += self._weight * xy
        solved: NDArray[np.float64] = self._lu2.solve(rhs)
        return solved


def _factorise(matrix: sparse.csc_matrix) -> SuperLU:
    """Sparse LU of a symmetric positive definite normal matrix, ready for repeated back-substitution."""
    # symmetric mode: the ordering is chosen on A + Aᵀ and the diagonal taken as pivots, which is
    # stable for a positive definite matrix and keeps the fill of a Cholesky-like factor
    return splu(matrix, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                options={"SymmetricMode": True})
