"""The two-step as-rigid-as-possible engine (Yeh et al. §6.2): exactness on rigid motions and similarities,
the energies of eqs. 5-7 checked against an independent formulation, handle tolerance, factorise-once,
and errors."""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.typing import NDArray
from scipy.spatial import Delaunay

from twofold.errors import SheetError
from twofold.sheet import arap
from twofold.sheet.arap import ArapSolver, rigid_fit

SEED = 20100725


# --- meshes -----------------------------------------------------------------------------------------

def strip(nx: int = 21, ny: int = 5, length: float = 200.0, width: float = 40.0
          ) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]]:
    """A regular strip: vertices (nx·ny, 2), triangles (2(nx−1)(ny−1), 3), and the (nx, ny) index grid."""
    x, y = np.meshgrid(np.linspace(0.0, length, nx), np.linspace(0.0, width, ny), indexing="ij")
    v = np.c_[x.ravel(), y.ravel()]
    idx = np.arange(nx * ny).reshape(nx, ny)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    return v, np.r_[np.c_[a, b, c], np.c_[a, c, d]], idx


@lru_cache(maxsize=None)
def disc(n_ring: int = 40, radius: float = 100.0) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """A Delaunay mesh of a jittered grid inside a disc (seeded), centred away from the origin."""
    rng = np.random.default_rng(SEED)
    step = 2.0 * radius / 14
    g = np.stack(np.meshgrid(np.arange(-radius, radius + 1e-9, step),
                             np.arange(-radius, radius + 1e-9, step)), -1).reshape(-1, 2)
    g = g + rng.uniform(-0.3, 0.3, g.shape) * step
    g = g[np.hypot(g[:, 0], g[:, 1]) < radius - 0.4 * step]
    t = 2.0 * np.pi * np.arange(n_ring) / n_ring
    v = np.r_[g, radius * np.c_[np.cos(t), np.sin(t)]] + [350.0, -120.0]
    tri = Delaunay(v).simplices.astype(np.int64)
    v.flags.writeable = False
    tri.flags.writeable = False
    return v, tri


def areas(x: NDArray[np.float64], t: NDArray[np.int64]) -> NDArray[np.float64]:
    p = x[t]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    return 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])


def rotation(theta: float) -> NDArray[np.float64]:
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


@pytest.fixture(params=["response", "back-substitution"])
def step1_mode(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """Run a test with step 1 through the kept handle responses and again through back-substitution."""
    if request.param == "back-substitution":
        monkeypatch.setattr(arap, "_RESPONSE_MAX_HANDLES", 0)
    return str(request.param)


# --- an independent statement of the paper's energies -------------------------------------------------

def paper_a(v: NDArray[np.float64], t: NDArray[np.int64]) -> NDArray[np.float64]:
    """A_f of eq. 6 exactly as printed (uncentred rest coordinates): (M, 6, 4)."""
    p = v[t]
    a = np.zeros((t.shape[0], 3, 2, 4))
    a[:, :, 0, 0], a[:, :, 0, 1], a[:, :, 0, 2] = p[:, :, 0], -p[:, :, 1], 1.0
    a[:, :, 1, 0], a[:, :, 1, 1], a[:, :, 1, 3] = p[:, :, 1], p[:, :, 0], 1.0
    return a.reshape(-1, 6, 4)


def step1_gradient(v: NDArray[np.float64], t: NDArray[np.int64], h: NDArray[np.int64],
                   target: NDArray[np.float64], x: NDArray[np.float64], w: float) -> NDArray[np.float64]:
    """∇ of Σ_f Ω_s + w Ω_H at x, with Ω_s = ||(A_f A_f⁺ − I) b_f'||²: (N, 2)."""
    a = paper_a(v, t)
    q = np.eye(6) - a @ np.linalg.pinv(a)
    b = x[t].reshape(-1, 6)
    g_face = 2.0 * np.einsum("fij,fj->fi", q, b).reshape(-1, 3, 2)  # q is symmetric
    grad = np.zeros_like(x)
    np.add.at(grad, t, g_face)
    grad[h] += 2.0 * w * (x[h] - target)
    return grad


def paper_rotations(v: NDArray[np.float64], t: NDArray[np.int64], x1: NDArray[np.float64]) -> NDArray[np.float64]:
    """T'_f: each face's least-squares similarity to the step-1 mesh, rescaled to a rotation: (M, 2, 2)."""
    sruv = np.einsum("fij,fj->fi", np.linalg.pinv(paper_a(v, t)), x1[t].reshape(-1, 6))
    s, r = sruv[:, 0], sruv[:, 1]
    k = np.hypot(s, r)
    return np.stack([np.stack([s, -r], -1), np.stack([r, s], -1)], -2) / k[:, None, None]


def step2_gradient(v: NDArray[np.float64], t: NDArray[np.int64], h: NDArray[np.int64],
                   target: NDArray[np.float64], x1: NDArray[np.float64], x: NDArray[np.float64],
                   w: float) -> NDArray[np.float64]:
    """∇ of Σ_f Σ_{(i,j) ∈ E(f)} ||(x_i − x_j) − T'_f (v_i − v_j)||² + w Ω_H at x (eq. 7): (N, 2)."""
    rot = paper_rotations(v, t, x1)
    grad = np.zeros_like(x)
    for a, b in ((0, 1), (1, 2), (2, 0)):
        i, j = t[:, a], t[:, b]
        misfit = (x[i] - x[j]) - np.einsum("fij,fj->fi", rot, v[i] - v[j])
        np.add.at(grad, i, 2.0 * misfit)
        np.add.at(grad, j, -2.0 * misfit)
    grad[h] += 2.0 * w * (x[h] - target)
    return grad


# --- exactness ------------------------------------------------------------------------------------------

def test_handles_at_rest_give_the_rest_mesh(step1_mode: str) -> None:
    v, t = disc()
    solver = ArapSolver(v, t, [0, 17, 60])
    np.testing.assert_allclose(solver.similarity_step(v[solver.handles]), v, rtol=0, atol=1e-9)
    np.testing.assert_allclose(solver.solve(v[solver.handles]), v, rtol=0, atol=1e-9)


@given(theta=st.floats(-np.pi, np.pi), tx=st.floats(-1e3, 1e3), ty=st.floats(-1e3, 1e3),
       picks=st.lists(st.integers(0, 10**6), min_size=2, max_size=6, unique=True))
def test_rigid_motion_of_the_handles_moves_every_vertex_rigidly(theta: float, tx: float, ty: float,
                                                                 picks: list[int]) -> None:
    v, t = disc()
    # unsorted, spread-out handles: the order of handle_xy follows the order of the indices
    handles = list(dict.fromkeys(p * 7919 % v.shape[0] for p in picks))
    if len(handles) < 2:
        handles = [0, v.shape[0] - 1]
    solver = ArapSolver(v, t, handles)
    rot, shift = rotation(theta), np.array([tx, ty])
    expected = v @ rot.T + shift
    tol = 1e-8 * np.abs(expected).max()
    out = solver.solve(expected[solver.handles])
    assert np.abs(out - expected).max() <= tol
    assert np.abs(solver.similarity_step(expected[solver.handles]) - expected).max() <= tol


@given(scale=st.floats(0.05, 20.0), theta=st.floats(-np.pi, np.pi), tx=st.floats(-1e3, 1e3))
def test_similarity_of_the_handles_is_reproduced_by_step_one(scale: float, theta: float, tx: float) -> None:
    v, t = disc()
    solver = ArapSolver(v, t, [3, 40, 77, 101])
    expected = scale * v @ rotation(theta).T + [tx, -0.5 * tx]
    out = solver.similarity_step(expected[solver.handles])
    assert np.abs(out - expected).max() <= 1e-8 * np.abs(expected).max()


def test_rigid_motion_in_both_step_one_modes(step1_mode: str) -> None:
    v, t, idx = strip()
    solver = ArapSolver(v, t, [idx[-1, 0], idx[0, 0], idx[10, 4]])
    expected = v @ rotation(2.5).T + [-40.0, 900.0]
    np.testing.assert_allclose(solver.solve(expected[solver.handles]), expected, rtol=0,
                               atol=1e-8 * np.abs(expected).max())


def test_uniform_scale_in_step_one_and_a_rigid_step_two() -> None:
    """Two handles pulled apart by a uniform scale: step 1 scales the whole strip (a similarity), step 2
    only lengthens it, as it must to reach the handles, and keeps its width."""
    v, t, idx = strip()
    solver = ArapSolver(v, t, [idx[0, 2], idx[-1, 2]])
    centre = v.mean(axis=0)
    expected = centre + 1.5 * (v - centre)
    x1 = solver.similarity_step(expected[solver.handles])
    np.testing.assert_allclose(x1, expected, rtol=0, atol=1e-8 * np.abs(expected).max())
    x2 = solver.solve(expected[solver.handles])
    assert np.ptp(x2[:, 0]) == pytest.approx(300.0, rel=1e-2)
    np.testing.assert_allclose(np.ptp(x2[idx], axis=1)[:, 1], 40.0, rtol=1e-6)


# --- the energies are the paper's -----------------------------------------------------------------------

def drag(solver: ArapSolver, which: int, by: tuple[float, float]) -> NDArray[np.float64]:
    target = solver.vertices[solver.handles].copy()
    target[which] += by
    return target


def test_step_one_minimises_the_conformal_energy(step1_mode: str) -> None:
    v, t = disc()
    solver = ArapSolver(v, t, [0, 50, 90, 120])
    target = drag(solver, 1, (60.0, -35.0))
    x1 = solver.similarity_step(target)
    grad = step1_gradient(v, t, solver.handles, target, x1, solver.weight)
    # the handle term alone is ~2w·(miss); the gradient vanishes to rounding against it and the coordinates
    assert np.abs(grad).max() <= 1e-9 * solver.weight * np.abs(x1).max()


def test_step_two_minimises_the_edge_energy_with_normalised_similarities(step1_mode: str) -> None:
    v, t = disc()
    solver = ArapSolver(v, t, [0, 50, 90, 120])
    target = drag(solver, 2, (-70.0, 45.0))
    x1, x2 = solver.similarity_step(target), solver.solve(target)
    grad = step2_gradient(v, t, solver.handles, target, x1, x2, solver.weight)
    assert np.abs(grad).max() <= 1e-9 * solver.weight * np.abs(x2).max()


def test_both_step_one_modes_agree(monkeypatch: pytest.MonkeyPatch) -> None:
    v, t = disc()
    handles = [5, 45, 95]
    kept = ArapSolver(v, t, handles)
    monkeypatch.setattr(arap, "_RESPONSE_MAX_HANDLES", 0)
    solved = ArapSolver(v, t, handles)
    target = drag(kept, 0, (30.0, 80.0))
    np.testing.assert_allclose(kept.similarity_step(target), solved.similarity_step(target), atol=1e-9)
    np.testing.assert_allclose(kept.solve(target), solved.solve(target), atol=1e-9)


# --- handles, and what step 2 is for ---------------------------------------------------------------------

def test_handles_are_met_within_the_soft_constraint_tolerance(step1_mode: str) -> None:
    """With w = 1000 a handle is met to (shape force at the handle) / w.

    Step 1: the shape force at handle h is K_h x where K = Σ_f Q_f and K rest = 0, so with n_h faces at h,
    each Q_f a projector, |x_h − H_h| ≤ √3 · n_h · δ_h / w, δ_h the largest move from rest of a vertex of
    those faces. Step 2: the force is the sum of the two edge misfits of each face at h, so
    |x_h − H_h| ≤ 2 · n_h · ε_h / w, ε_h the largest misfit |(x_i − x_j) − T'_f (v_i − v_j)| of those
    edges.
    On this strip, dragged by a quarter of its length, both are far inside 10⁻³ of the drag.
    """
    v, t, idx = strip()
    handles = np.r_[idx[0, :], idx[-1, 2]]
    solver = ArapSolver(v, t, handles)
    by = np.array([0.0, 50.0])
    target = drag(solver, len(handles) - 1, tuple(by))
    x1, x2 = solver.similarity_step(target), solver.solve(target)
    w = solver.weight
    rot = paper_rotations(v, t, x1)
    for h_pos, h in enumerate(handles):
        faces = np.flatnonzero((t == h).any(axis=1))
        delta = np.linalg.norm(x1[t[faces]] - v[t[faces]], axis=2).max()
        assert np.linalg.norm(x1[h] - target[h_pos]) <= np.sqrt(3.0) * faces.size * delta / w + 1e-12
        misfits = []
        for f in faces:
            for a, b in ((0, 1), (1, 2), (2, 0)):
                i, j = t[f, a], t[f, b]
                if h in (i, j):
                    misfits.append(np.linalg.norm((x2[i] - x2[j]) - rot[f] @ (v[i] - v[j])))
        assert np.linalg.norm(x2[h] - target[h_pos]) <= 2.0 * faces.size * max(misfits) / w + 1e-12
    for x in (x1, x2):
        assert np.linalg.norm(x[handles] - target, axis=1).max() <= 1e-3 * np.linalg.norm(by)


def test_step_two_keeps_areas_closer_to_rest_than_step_one() -> None:
    """One end of a strip held, the other end's middle dragged across: step 1 lets faces grow and
    shrink (it only keeps them similar), step 2 brings their areas back towards the rest areas."""
    v, t, idx = strip()
    handles = np.r_[idx[0, :], idx[-1, 2]]
    solver = ArapSolver(v, t, handles)
    target = drag(solver, len(handles) - 1, (0.0, 50.0))
    rest = areas(v, t)
    err1 = np.abs(areas(solver.similarity_step(target), t) / rest - 1.0)
    err2 = np.abs(areas(solver.solve(target), t) / rest - 1.0)
    assert err2.mean() < 0.5 * err1.mean()
    assert err2.mean() < 0.05
    assert err2.max() < err1.max()


def test_one_handle_translates_the_mesh_rigidly() -> None:
    v, t = disc()
    solver = ArapSolver(v, t, [12])
    target = v[[12]] + [[-25.0, 130.0]]
    for out in (solver.solve(target), solver.similarity_step(target)):
        np.testing.assert_allclose(out, v + [-25.0, 130.0], rtol=0, atol=1e-12)


def test_handles_dragged_together_give_a_finite_mesh() -> None:
    """Two handles on one point collapse step 1 to that point; step 2 still gives a finite mesh."""
    v, t, idx = strip()
    solver = ArapSolver(v, t, [idx[0, 2], idx[-1, 2]])
    out = solver.solve([[100.0, 20.0], [100.0, 20.0]])
    assert np.isfinite(out).all()
    assert np.abs(out[solver.handles] - [100.0, 20.0]).max() < 1.0


# --- factorise once ------------------------------------------------------------------------------------

def test_solve_never_factorises(monkeypatch: pytest.MonkeyPatch, step1_mode: str) -> None:
    calls: list[int] = []
    real = arap.splu

    def counting(*args: object, **kwargs: object) -> object:
        calls.append(1)
        return real(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(arap, "splu", counting)
    v, t = disc()
    solver = ArapSolver(v, t, [0, 33, 66])
    assert len(calls) == 2  # one factorisation per step

    def refuse(*args: object, **kwargs: object) -> object:
        raise AssertionError("solve factorised a matrix")

    monkeypatch.setattr(arap, "splu", refuse)
    rng = np.random.default_rng(SEED)
    for _ in range(5):
        target = v[solver.handles] + rng.normal(scale=20.0, size=(3, 2))
        assert np.isfinite(solver.solve(target)).all()
        assert np.isfinite(solver.similarity_step(target)).all()


def test_rest_arrays_are_read_only_copies() -> None:
    v, t, idx = strip()
    v_in = v.copy()
    solver = ArapSolver(v_in, t, [idx[0, 0], idx[-1, 0]])
    v_in[:] = 0.0
    np.testing.assert_array_equal(solver.vertices, v)
    for arr in (solver.vertices, solver.triangles, solver.handles):
        assert not arr.flags.writeable


# --- errors ----------------------------------------------------------------------------------------------

@pytest.mark.parametrize("handles, message", [
    ([], "no handles"),
    ([0, 0], "more than once"),
    ([0, 105], "outside"),
    ([-1, 3], "outside"),
    ([0.0, 3.0], "integers"),
    ([[0, 1]], "shape"),
])
def test_bad_handle_indices(handles: list[Any], message: str) -> None:
    v, t, _ = strip()
    with pytest.raises(SheetError, match=message):
        ArapSolver(v, t, handles)


def test_each_mesh_piece_needs_two_handles() -> None:
    v, t, idx = strip()
    two = np.r_[v, v + [0.0, 100.0]]
    tt = np.r_[t, t + v.shape[0]]
    with pytest.raises(SheetError, match="piece containing vertex 105 holds 1 handle"):
        ArapSolver(two, tt, [idx[0, 0], idx[-1, 0], v.shape[0]])
    ArapSolver(two, tt, [idx[0, 0], idx[-1, 0], v.shape[0], v.shape[0] + 1])


def test_two_handles_at_one_rest_position() -> None:
    # vertex 4 lies on vertex 0, in a face of its own, so the piece is held at a single point
    v = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]])
    t = np.array([[0, 1, 2], [0, 2, 3], [4, 3, 2]])
    with pytest.raises(SheetError, match="one rest position"):
        ArapSolver(v, t, [0, 4])


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_handle_positions(bad: float) -> None:
    v, t, idx = strip()
    solver = ArapSolver(v, t, [idx[0, 0], idx[-1, 0]])
    target = v[solver.handles].copy()
    target[1, 0] = bad
    for step in (solver.solve, solver.similarity_step):
        with pytest.raises(SheetError, match=r"handle positions \[1\] .* not finite"):
            step(target)


def test_handle_positions_of_the_wrong_shape() -> None:
    v, t, idx = strip()
    solver = ArapSolver(v, t, [idx[0, 0], idx[-1, 0]])
    with pytest.raises(SheetError, match=r"shape \(2, 2\)"):
        solver.solve(np.zeros((3, 2)))


@pytest.mark.parametrize("triangles, message", [
    ([[0, 1, 2], [0, 2, 3], [1, 3, 4]], "degenerate"),  # 1, 3 and 4 are on one line
    ([[0, 1, 2], [0, 2, 2]], "repeat a vertex"),
    ([[0, 1, 2], [0, 2, 7]], "outside"),
    ([[0.0, 1.0, 2.0]], "integer"),
    ([[0, 1, 2, 3]], "shape"),
])
def test_bad_triangles(triangles: list[list[float]], message: str) -> None:
    v = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0], [-2.0, 4.0]])
    with pytest.raises(SheetError, match=message):
        ArapSolver(v, triangles, [0, 2])


def test_bad_vertices_and_weight() -> None:
    v, t, idx = strip()
    h = [idx[0, 0], idx[-1, 0]]
    with pytest.raises(SheetError, match="in no triangle"):
        ArapSolver(np.r_[v, [[5.0, 5.0]]], t, h)
    bad = v.copy()
    bad[7, 1] = np.nan
    with pytest.raises(SheetError, match=r"vertices \[7\] are not finite"):
        ArapSolver(bad, t, h)
    with pytest.raises(SheetError, match="vertices must be"):
        ArapSolver(v[:, :1], t, h)
    for w in (0.0, -1.0, np.nan, np.inf):
        with pytest.raises(SheetError, match="weight"):
            ArapSolver(v, t, h, weight=w)


# --- rigid_fit -----------------------------------------------------------------------------------------

@given(theta=st.floats(-np.pi, np.pi), tx=st.floats(-100, 100), ty=st.floats(-100, 100))
def test_rigid_fit_recovers_a_rigid_motion(theta: float, tx: float, ty: float) -> None:
    v, _ = disc()
    rot, shift = rotation(theta), np.array([tx, ty])
    r, t = rigid_fit(v, v @ rot.T + shift)
    np.testing.assert_allclose(r, rot, atol=1e-10)
    np.testing.assert_allclose(t, shift, atol=1e-7)


def test_rigid_fit_returns_a_rotation_for_a_mirror_image() -> None:
    rng = np.random.default_rng(SEED)
    p = rng.normal(size=(20, 2))
    r, _ = rigid_fit(p, p * [-1.0, 1.0])
    assert np.linalg.det(r) == pytest.approx(1.0)
    with pytest.raises(SheetError, match="same P"):
        rigid_fit(p, p[:5])
