"""The rectangle parameterisation of a sheet for rolling (Yeh §4.1, eq. 1)."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from twofold.errors import SheetError
from twofold.sheet.harmonic import cotangent_laplacian, flipped_triangles, rectangle_map, snap_to_boundary
from twofold.sheet.mesh import SheetMesh, triangulate


def star_blob() -> shapely.Polygon:
    """Five smooth arms and a bulge: concave, finely sampled."""
    th = np.linspace(0.0, 2.0 * np.pi, 400, endpoint=False)
    r = 180.0 + 60.0 * np.cos(5.0 * th) + 20.0 * np.sin(3.0 * th)
    return shapely.Polygon(np.c_[300.0 + r * np.cos(th), 300.0 + r * np.sin(th)])


def ellipse() -> shapely.Polygon:
    th = np.linspace(0.0, 2.0 * np.pi, 160, endpoint=False)
    return shapely.Polygon(np.c_[300.0 + 200.0 * np.cos(th), 250.0 + 130.0 * np.sin(th)])


RECT = shapely.box(10, 20, 310, 220)
L_SHAPE = shapely.Polygon([(0, 0), (300, 0), (300, 100), (100, 100), (100, 300), (0, 300)])
_STAR_R = np.where(np.arange(10) % 2 == 0, 200.0, 80.0)
_STAR_T = np.arange(10) * np.pi / 5
STAR = shapely.Polygon(np.c_[300 + _STAR_R * np.cos(_STAR_T), 300 + _STAR_R * np.sin(_STAR_T)])


@pytest.fixture(scope="module")
def rect_mesh() -> SheetMesh:
    return triangulate(RECT, 4.0, 32.0)


@pytest.fixture(scope="module")
def blob_mesh() -> SheetMesh:
    return triangulate(star_blob(), 4.0, 32.0)


def quarter_corners(mesh: SheetMesh) -> np.ndarray:
    """Corners (a, c, b, d) a quarter of the boundary apart, in the boundary's order a → c → d → b."""
    n = len(mesh.boundary)
    return mesh.boundary[[0, n // 4, 3 * n // 4, n // 2]]


def arcs(mesh: SheetMesh, corners: np.ndarray) -> dict[str, np.ndarray]:
    """The boundary vertices of each arc between corners, both ends included."""
    where = {int(v): k for k, v in enumerate(mesh.boundary)}
    a, c, b, d = (where[int(x)] for x in corners)
    ring = np.concatenate([mesh.boundary, mesh.boundary])
    n = len(mesh.boundary)

    def span(p: int, q: int) -> np.ndarray:
        return ring[p : p + (q - p) % n + 1]

    return {"ac": span(a, c), "cd": span(c, d), "db": span(d, b), "ba": span(b, a)}


# --------------------------------------------------------------------------------------------------
# cotangent Laplacian


def test_laplacian_of_a_right_triangle() -> None:
    v = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    lap = cotangent_laplacian(v, np.array([[0, 1, 2]])).toarray()
    # the right angle at 0 faces edge (1, 2): cot 90° = 0; the 45° angles give weight 1 to the others
    expected = np.array([[2.0, -1.0, -1.0], [-1.0, 1.0, 0.0], [-1.0, 0.0, 1.0]])
    np.testing.assert_allclose(lap, expected, atol=1e-15)


def test_laplacian_is_symmetric_with_zero_rows_and_linear_precision(blob_mesh: SheetMesh) -> None:
    lap = cotangent_laplacian(blob_mesh.vertices, blob_mesh.triangles)
    assert lap.shape == (len(blob_mesh.vertices),) * 2
    assert abs(lap - lap.T).max() == 0.0
    np.testing.assert_allclose(np.asarray(lap.sum(axis=1)).ravel(), 0.0, atol=1e-10)
    # linear functions are harmonic at interior vertices
    inner = ~blob_mesh.on_boundary
    np.testing.assert_allclose((lap @ blob_mesh.vertices)[inner], 0.0, atol=1e-9)
    x = np.random.default_rng(7).normal(size=len(blob_mesh.vertices))
    assert x @ (lap @ x) > 0.0


def test_delaunay_mesh_has_no_negative_interior_weights(blob_mesh: SheetMesh) -> None:
    lap = cotangent_laplacian(blob_mesh.vertices, blob_mesh.triangles).tocoo()
    off = lap.row != lap.col
    loop = {tuple(sorted(e)) for e in blob_mesh.loop_edges().tolist()}
    interior = np.array([(min(r, c), max(r, c)) not in loop for r, c in zip(lap.row[off], lap.col[off])])
    # off-diagonal entries are minus the weights: no weight below zero (to rounding)
    assert lap.data[off][interior].max() <= 1e-9


def test_laplacian_refuses_degenerate_triangles() -> None:
    v = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    with pytest.raises(SheetError, match=r"triangles\[0\].*no area"):
        cotangent_laplacian(v, np.array([[0, 1, 2]]))
    with pytest.raises(SheetError, match=r"\(N, 2\)"):
        cotangent_laplacian(np.zeros((3, 3)), np.array([[0, 1, 2]]))


# --------------------------------------------------------------------------------------------------
# rectangle_map


def test_rectangle_maps_affinely(rect_mesh: SheetMesh) -> None:
    corners, dist = snap_to_boundary(rect_mesh, np.array([[10, 20], [310, 20], [10, 220], [310, 220]], float))
    assert dist.max() == 0.0
    uv = rectangle_map(rect_mesh, corners)
    design = np.c_[rect_mesh.vertices, np.ones(len(rect_mesh.vertices))]
    coef = np.linalg.lstsq(design, uv, rcond=None)[0]
    np.testing.assert_allclose(design @ coef, uv, atol=1e-9)
    # reading order a, c, b, d: u grows right, v grows down, like x and y
    np.testing.assert_allclose(coef[:2], [[1 / 300, 0.0], [0.0, 1 / 200]], atol=1e-12)
    np.testing.assert_allclose(uv[corners], [[0, 0], [1, 0], [0, 1], [1, 1]], atol=0)


@pytest.mark.parametrize("region", [(0.0, 0.0, 0.5, 1.0), (0.5, 0.0, 1.0, 1.0), (-2.0, 3.0, 5.0, 4.5)])
def test_each_arc_lies_on_its_side_by_arc_length(
    blob_mesh: SheetMesh, region: tuple[float, float, float, float]
) -> None:
    corners = quarter_corners(blob_mesh)
    uv = rectangle_map(blob_mesh, corners, region)
    u0, v0, u1, v1 = region
    np.testing.assert_array_equal(uv[corners], [[u0, v0], [u1, v0], [u0, v1], [u1, v1]])
    sides = {"ac": (1, v0, 0, u0, u1), "cd": (0, u1, 1, v0, v1), "db": (1, v1, 0, u1, u0), "ba": (0, u0, 1, v1, v0)}
    for name, arc in arcs(blob_mesh, corners).items():
        fixed_axis, value, run_axis, start, end = sides[name]
        assert (uv[arc, fixed_axis] == value).all(), f"arc {name} is on its side"
        xy = blob_mesh.vertices[arc]
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
        np.testing.assert_allclose(uv[arc, run_axis], start + (end - start) * s / s[-1], atol=1e-12)
    # the interior stays inside the rectangle (maximum principle)
    assert (uv[:, 0] >= min(u0, u1) - 1e-12).all() and (uv[:, 0] <= max(u0, u1) + 1e-12).all()
    assert (uv[:, 1] >= v0 - 1e-12).all() and (uv[:, 1] <= v1 + 1e-12).all()


@pytest.mark.parametrize(
    "outline", [ellipse(), L_SHAPE, STAR, star_blob(), RECT], ids=["ellipse", "L", "star", "star blob", "rect"]
)
def test_no_triangle_flips(outline: shapely.Polygon) -> None:
    mesh = triangulate(outline, 4.0, 32.0)
    for shift in (0, len(mesh.boundary) // 7):
        corners = np.roll(mesh.boundary, -shift)[[0, len(mesh.boundary) // 4, 3 * len(mesh.boundary) // 4,
                                                  len(mesh.boundary) // 2]]
        uv = rectangle_map(mesh, corners, (0.0, 0.0, 0.5, 1.0))
        assert len(flipped_triangles(uv, mesh.triangles)) == 0


def test_l_shape_with_corners_at_its_ends() -> None:
    mesh = triangulate(L_SHAPE, 4.0, 32.0)
    # roll along the L: a and b at the arm's end, c and d at the foot of the leg; ac runs round the
    # inner (reflex) corner, bd round the outer one
    corners, _ = snap_to_boundary(mesh, np.array([[300, 100], [100, 300], [300, 0], [0, 300]], float))
    uv = rectangle_map(mesh, corners)
    assert len(flipped_triangles(uv, mesh.triangles)) == 0


@given(
    radii=st.lists(st.floats(80.0, 200.0), min_size=6, max_size=16),
    start=st.integers(0, 1000),
)
def test_random_star_shapes_map_without_flips(radii: list[float], start: int) -> None:
    th = np.linspace(0.0, 2.0 * np.pi, len(radii), endpoint=False)
    r = np.asarray(radii)
    mesh = triangulate(shapely.Polygon(np.c_[r * np.cos(th), r * np.sin(th)]), 6.0, 24.0)
    n = len(mesh.boundary)
    corners = np.roll(mesh.boundary, -(start % n))[[0, n // 4, 3 * n // 4, n // 2]]
    uv = rectangle_map(mesh, corners)
    assert len(flipped_triangles(uv, mesh.triangles)) == 0


def test_holes_are_refused() -> None:
    ring = shapely.Point(0, 0).buffer(100, 32).difference(shapely.Point(0, 0).buffer(30, 16))
    mesh = triangulate(ring, 5.0)
    with pytest.raises(SheetError, match=r"1 hole.*Polygon\(outline.exterior\)"):
        rectangle_map(mesh, quarter_corners(mesh))


@pytest.mark.parametrize("region", [(0, 0, 0, 1), (0, 1, 1, 0), (0, 0, np.nan, 1), (0, 0, 1)])
def test_bad_regions_are_refused(blob_mesh: SheetMesh, region: tuple[float, ...]) -> None:
    with pytest.raises(SheetError, match="region"):
        rectangle_map(blob_mesh, quarter_corners(blob_mesh), region)  # type: ignore[arg-type]


def test_corners_must_be_boundary_vertices_in_order(blob_mesh: SheetMesh) -> None:
    a, c, b, d = quarter_corners(blob_mesh)
    inner = int(np.flatnonzero(~blob_mesh.on_boundary)[0])
    with pytest.raises(SheetError, match="not on the outer boundary"):
        rectangle_map(blob_mesh, [a, c, b, inner])
    with pytest.raises(SheetError, match="same boundary vertex"):
        rectangle_map(blob_mesh, [a, c, a, d])
    with pytest.raises(SheetError, match="other way"):
        rectangle_map(blob_mesh, [a, b, c, d])  # around the boundary a → b → d → c: mirrored
    with pytest.raises(SheetError, match="opposite sides"):
        rectangle_map(blob_mesh, [a, c, d, b])  # a → c → b → d around: a bow tie
    with pytest.raises(SheetError, match="four vertex indices"):
        rectangle_map(blob_mesh, [a, c, b])


# --------------------------------------------------------------------------------------------------
# snap_to_boundary, flipped_triangles


def test_snap_finds_the_nearest_boundary_vertex(rect_mesh: SheetMesh) -> None:
    marks = np.array([[12.0, 18.0], [305.0, 21.0], [10.0, 230.0], [311.0, 219.0]])
    idx, dist = snap_to_boundary(rect_mesh, marks)
    ring = rect_mesh.vertices[rect_mesh.boundary]
    for k in range(4):
        nearest = np.min(np.linalg.norm(ring - marks[k], axis=1))
        assert dist[k] == pytest.approx(nearest)
        assert rect_mesh.on_boundary[idx[k]]
    np.testing.assert_allclose(rect_mesh.vertices[idx], [[10, 20], [306, 20], [10, 220], [310, 220]], atol=1e-6)
    assert dist[2] == pytest.approx(10.0)


def test_snap_refuses_bad_marks(rect_mesh: SheetMesh) -> None:
    with pytest.raises(SheetError, match="corners a and c are the same"):
        snap_to_boundary(rect_mesh, np.array([[10, 20], [10.5, 20], [10, 220], [310, 220]], float))
    with pytest.raises(SheetError, match="other way"):
        snap_to_boundary(rect_mesh, np.array([[10, 20], [10, 220], [310, 20], [310, 220]], float))
    with pytest.raises(SheetError, match="expected a, c, d, b"):
        snap_to_boundary(rect_mesh, np.array([[10, 20], [310, 20], [310, 220], [10, 220]], float))
    with pytest.raises(SheetError, match=r"\(4, 2\)"):
        snap_to_boundary(rect_mesh, np.zeros((3, 2)))


def test_flipped_triangles_sees_a_mirrored_map(rect_mesh: SheetMesh) -> None:
    corners, _ = snap_to_boundary(rect_mesh, np.array([[10, 20], [310, 20], [10, 220], [310, 220]], float))
    uv = rectangle_map(rect_mesh, corners)
    assert len(flipped_triangles(uv, rect_mesh.triangles)) == 0
    mirrored = uv * [-1.0, 1.0]
    np.testing.assert_array_equal(flipped_triangles(mirrored, rect_mesh.triangles), np.arange(len(rect_mesh.triangles)))
    squashed = uv.copy()
    squashed[:, 1] = 0.0
    assert len(flipped_triangles(squashed, rect_mesh.triangles)) == len(rect_mesh.triangles)


def test_a_second_map_of_one_mesh_reuses_its_factorisation(blob_mesh: SheetMesh) -> None:
    import gc

    from twofold.sheet import harmonic

    corners = quarter_corners(blob_mesh)
    front = rectangle_map(blob_mesh, corners, (0.0, 0.0, 0.5, 1.0))
    back = rectangle_map(blob_mesh, corners, (0.5, 0.0, 1.0, 1.0))
    # the same solve, moved by half: the map is affine in the rectangle
    np.testing.assert_allclose(back, front + [0.5, 0.0], atol=1e-12)
    assert blob_mesh in harmonic._SYSTEMS
    other = triangulate(ellipse(), 8.0)
    rectangle_map(other, quarter_corners(other))
    count = len(harmonic._SYSTEMS)
    del other
    gc.collect()
    assert len(harmonic._SYSTEMS) == count - 1, "the factorisation goes with its mesh"
