"""The boundary-aware triangulation of a sheet (Yeh §3), point location in it, and fold-line splitting."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
import shapely.affinity
from hypothesis import example, given
from hypothesis import strategies as st

from twofold.errors import SheetError
from twofold.sheet import mesh as mesh_module
from twofold.sheet.mesh import SheetMesh, line_side, signed_areas, split_along_line, triangulate

STEP = 4.0
INNER = 32.0


def star_blob(n: int = 400, cx: float = 300.0, cy: float = 300.0) -> shapely.Polygon:
    """A smooth five-armed star with a bulge: concave, finely sampled."""
    th = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    r = 180.0 + 60.0 * np.cos(5.0 * th) + 20.0 * np.sin(3.0 * th)
    return shapely.Polygon(np.c_[cx + r * np.cos(th), cy + r * np.sin(th)])


def ellipse(n: int = 160, rx: float = 200.0, ry: float = 130.0) -> shapely.Polygon:
    th = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return shapely.Polygon(np.c_[300.0 + rx * np.cos(th), 250.0 + ry * np.sin(th)])


def sharp_star(points: int = 5, inner: float = 80.0, outer: float = 200.0) -> shapely.Polygon:
    th = np.linspace(0.0, 2.0 * np.pi, 2 * points, endpoint=False)
    r = np.where(np.arange(2 * points) % 2 == 0, outer, inner)
    return shapely.Polygon(np.c_[300.0 + r * np.cos(th), 300.0 + r * np.sin(th)])


L_SHAPE = shapely.Polygon([(0, 0), (300, 0), (300, 100), (100, 100), (100, 300), (0, 300)])
RING = shapely.Point(300, 300).buffer(200, 64).difference(shapely.Point(280, 320).buffer(70, 32))

SHAPES = {
    "ellipse": ellipse(),
    "L": L_SHAPE,
    "sharp star": sharp_star(),
    "star blob": star_blob(),
    "ring": RING,
    "rectangle": shapely.box(10, 20, 310, 220),
}


@pytest.fixture(scope="module")
def meshes() -> dict[str, SheetMesh]:
    """Each test shape meshed at the paper's density (boundary 4 px, inside 32 px)."""
    return {name: triangulate(poly, STEP, INNER) for name, poly in SHAPES.items()}


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20121203)


def corner_angles(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(M, 3) interior angles in degrees."""
    p = vertices[triangles]
    out = []
    for k in range(3):
        u = p[:, (k + 1) % 3] - p[:, k]
        w = p[:, (k + 2) % 3] - p[:, k]
        cos = (u * w).sum(1) / np.linalg.norm(u, axis=1) / np.linalg.norm(w, axis=1)
        out.append(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return np.stack(out, axis=1)


def edge_set(edges: np.ndarray) -> set[tuple[int, int]]:
    return {(int(a), int(b)) for a, b in np.sort(edges, axis=1)}


def shoelace(xy: np.ndarray) -> float:
    return float(np.sum(xy[:, 0] * np.roll(xy[:, 1], -1) - np.roll(xy[:, 0], -1) * xy[:, 1]) / 2.0)


def check_mesh(mesh: SheetMesh, poly: shapely.Polygon, step: float) -> None:
    """The invariants every mesh of ``poly`` keeps."""
    v, t = mesh.vertices, mesh.triangles
    area = signed_areas(v, t) / 2.0
    assert area.min() > 0.0, "every triangle is positive and not degenerate"
    assert math.isclose(area.sum(), poly.area, rel_tol=1e-6)
    assert len(np.unique(v, axis=0)) == len(v), "vertices are distinct"
    # no triangle outside: every triangle lies in the polygon (to rounding) and its centroid inside
    centroid = v[t].mean(axis=1)
    assert shapely.contains_xy(poly, centroid[:, 0], centroid[:, 1]).all()
    tris = shapely.polygons(v[t])
    assert shapely.within(tris, poly.buffer(1e-7)).all()
    # the loops are the mesh's boundary, and every triangle runs along them the same way
    directed = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    undirected = np.sort(directed, axis=1)
    uniq, count = np.unique(undirected, axis=0, return_counts=True)
    assert edge_set(uniq[count == 1]) == edge_set(mesh.loop_edges())
    tri_dir = {(int(a), int(b)) for a, b in directed}
    assert all((int(a), int(b)) in tri_dir for a, b in mesh.loop_edges())
    # boundary dense, loops wound as documented, every outline vertex kept
    loop_xy = v[mesh.boundary]
    step_len = np.linalg.norm(np.roll(loop_xy, -1, axis=0) - loop_xy, axis=1)
    assert step_len.max() <= step * 1.01
    assert shoelace(loop_xy) > 0
    assert all(shoelace(v[h]) < 0 for h in mesh.holes)
    outline_pts = shapely.get_coordinates(poly)
    d = np.min(np.linalg.norm(outline_pts[:, None, :] - v[np.concatenate(mesh.loops)][None], axis=2), axis=1)
    assert d.max() == 0.0
    # no chord: every triangle has a vertex off the boundary
    assert not mesh.on_boundary[t].all(axis=1).any()
    # the paper's weights stay positive with these angles
    assert corner_angles(v, t).min() > 5.0


# --------------------------------------------------------------------------------------------------
# triangulate


@pytest.mark.parametrize("name", list(SHAPES))
def test_mesh_covers_the_outline_and_keeps_its_invariants(meshes: dict[str, SheetMesh], name: str) -> None:
    check_mesh(meshes[name], SHAPES[name], STEP)


@pytest.mark.parametrize("name", list(SHAPES))
def test_union_of_triangles_is_the_polygon(meshes: dict[str, SheetMesh], name: str) -> None:
    mesh, poly = meshes[name], SHAPES[name]
    union = shapely.union_all(shapely.polygons(mesh.vertices[mesh.triangles]))
    assert shapely.symmetric_difference(union, poly).area <= 1e-6 * poly.area


@pytest.mark.parametrize("name", ["ellipse", "star blob", "ring"])
def test_inside_is_coarser_than_the_boundary(meshes: dict[str, SheetMesh], name: str) -> None:
    mesh = meshes[name]
    area = signed_areas(mesh.vertices, mesh.triangles) / 2.0
    touches = mesh.on_boundary[mesh.triangles].any(axis=1)
    assert area[~touches].mean() > 4.0 * area[touches].mean()
    edges = mesh.edges()
    length = np.linalg.norm(mesh.vertices[edges[:, 1]] - mesh.vertices[edges[:, 0]], axis=1)
    assert length.max() <= 2.0 * INNER


def test_the_inside_of_a_large_sheet_is_an_even_lattice() -> None:
    # rows near the boundary, then equilateral triangles at interior_step with no seam in the middle
    poly = shapely.box(0, 0, 600, 400)
    mesh = triangulate(poly, 4.0, 16.0)
    check_mesh(mesh, poly, 4.0)
    v, t = mesh.vertices, mesh.triangles
    centroid = v[t].mean(axis=1)
    deep = shapely.distance(poly.exterior, shapely.points(centroid)) > 100.0
    assert deep.sum() > 500
    angles = corner_angles(v, t[deep])
    assert angles.min() > 59.0 and angles.max() < 61.0
    edge = np.linalg.norm(v[t[deep]] - v[np.roll(t[deep], 1, axis=1)], axis=2)
    np.testing.assert_allclose(edge, 16.0, rtol=1e-6)
    # and the rows meet the lattice without crowding: no vertex nearer another than half the boundary step
    nearest = np.sort(np.linalg.norm(v[:, None, :] - v[None, :, :], axis=2), axis=1)[:, 1]
    assert nearest.min() > 2.0


def triangle_set(triangles: np.ndarray) -> set[tuple[int, ...]]:
    """Triangles as vertex triples from their smallest index on, in their own winding."""
    first = np.argmin(triangles, axis=1)
    return {tuple(int(t[(f + k) % 3]) for k in range(3)) for t, f in zip(triangles, first)}


@pytest.mark.parametrize("turn", [0.0, 23.0, 90.0])
def test_the_lattice_triangles_are_those_of_the_whole_triangulation(turn: float) -> None:
    # the mesher leaves the lattice's inside out of the Delaunay triangulation and fills it with the
    # lattice's own triangles: the mesh must be the triangulation of all its vertices all the same
    shapes = [shapely.affinity.rotate(poly, turn) for poly in (shapely.box(0, 0, 600, 400), star_blob(), RING)]
    shapes.append(shapely.affinity.rotate(shapely.union_all([shapely.Point(0, 0).buffer(300, 16),
                                                             shapely.box(250, -20, 700, 20)]), turn))
    for poly, (step, inner) in zip(shapes, [(4.0, 16.0), (4.0, 32.0), (3.0, 24.0), (5.0, 25.0)]):
        mesh = triangulate(poly, step, inner)
        check_mesh(mesh, poly, step)
        xy, tri = mesh_module._constrained_delaunay(mesh.vertices, list(mesh.loops), np.zeros((0, 2), np.int64),
                                                    mesh.outline())
        assert len(xy) == len(mesh.vertices), "no chord left to split"
        assert triangle_set(tri) == triangle_set(mesh.triangles)


def test_lattice_points_keep_clear_of_the_rows(monkeypatch: pytest.MonkeyPatch) -> None:
    # no lattice point nearer a row point than CLEARANCE lattice spacings, on random stars (where the
    # rows reach deep between the arms) and a dumbbell
    seen: list[tuple[np.ndarray, np.ndarray]] = []
    real = mesh_module._triangulate_with_lattice

    def spy(boundary_xy, rows, lattice, core_ids, core, loops, polygon):  # type: ignore[no-untyped-def]
        seen.append((rows, core))
        return real(boundary_xy, rows, lattice, core_ids, core, loops, polygon)

    monkeypatch.setattr(mesh_module, "_triangulate_with_lattice", spy)
    rng = np.random.default_rng(84)
    for _ in range(40):
        n = int(rng.integers(5, 30))
        r = rng.uniform(80.0, 400.0, n)
        th = np.sort(rng.uniform(0.0, 2.0 * np.pi, n))
        poly = shapely.Polygon(np.c_[r * np.cos(th), r * np.sin(th)])
        if not poly.is_valid:
            continue
        step = float(rng.choice([3.0, 5.0, 7.0]))
        inner = step * float(rng.choice([3.0, 5.0]))
        seen.clear()
        triangulate(poly, step, inner)
        rows, core = seen[0]
        if len(rows) and len(core):
            gap = np.min(np.linalg.norm(core[:, None, :] - rows[None, :, :], axis=2))
            assert gap >= mesh_module.CLEARANCE * inner


def test_lattice_triangles_slots_and_border_edges() -> None:
    lattice = mesh_module._Lattice((0.0, 0.0, 300.0, 200.0), 10.0, 17.0)
    pts, tri = lattice.points(), lattice.triangles()
    assert len(pts) == lattice.nx * lattice.ny and len(tri) == 2 * (lattice.nx - 1) * (lattice.ny - 1)
    assert signed_areas(pts, tri).min() > 0.0
    np.testing.assert_allclose(np.linalg.norm(pts[tri] - pts[np.roll(tri, 1, axis=1)], axis=2), 17.0)
    # each triangle's slot is its place in the list; a point off every triangle has none
    centroid = pts[tri].mean(axis=1)
    np.testing.assert_array_equal(lattice.slots(centroid[:, 0], centroid[:, 1]), np.arange(len(tri)))
    rng = np.random.default_rng(5)
    q = rng.uniform(-20.0, 320.0, (4000, 2))
    slot = lattice.slots(q[:, 0], q[:, 1])
    covered = shapely.union_all(shapely.polygons(pts[tri]))
    assert (shapely.contains_xy(covered, q[slot < 0, 0], q[slot < 0, 1]) == 0).all()
    assert shapely.intersects_xy(shapely.polygons(pts[tri[slot[slot >= 0]]]), q[slot >= 0, 0], q[slot >= 0, 1]).all()
    # border edges: those of a subset that no second triangle of it has
    for _ in range(10):
        sub = tri[rng.random(len(tri)) < 0.6]
        undirected = np.sort(np.concatenate([sub[:, [0, 1]], sub[:, [1, 2]], sub[:, [2, 0]]]), axis=1)
        uniq, count = np.unique(undirected, axis=0, return_counts=True)
        assert edge_set(lattice.border_edges(sub)) == edge_set(uniq[count == 1])


@pytest.mark.parametrize("turn", [0.0, 30.0, 61.0, 97.0, 143.0])
def test_rows_and_lattice_meet_cleanly_in_concave_bends(turn: float) -> None:
    # two discs joined by a neck: in the concave bends, rows reach past the lattice's edge
    dumbbell = shapely.union_all([shapely.Point(0, 0).buffer(300, 16), shapely.box(250, -20, 700, 20),
                                  shapely.Point(800, 0).buffer(150, 12)])
    poly = shapely.affinity.rotate(dumbbell, turn)
    for step, inner in ((3.0, 15.0), (3.0, 24.0), (5.0, 25.0), (7.0, 21.0)):
        mesh = triangulate(poly, step, inner)
        check_mesh(mesh, poly, step)
        assert corner_angles(mesh.vertices, mesh.triangles).min() > 15.0


def test_interior_step_defaults_to_eight_boundary_steps() -> None:
    poly = ellipse()
    a = triangulate(poly, STEP)
    b = triangulate(poly, STEP, 8 * STEP)
    np.testing.assert_array_equal(a.vertices, b.vertices)
    np.testing.assert_array_equal(a.triangles, b.triangles)


def test_uniform_mesh_when_steps_are_equal() -> None:
    mesh = triangulate(ellipse(), 10.0, 10.0)
    check_mesh(mesh, ellipse(), 10.0)
    edges = mesh.edges()
    length = np.linalg.norm(mesh.vertices[edges[:, 1]] - mesh.vertices[edges[:, 0]], axis=1)
    assert np.median(length) < 13.0


def test_dense_outline_keeps_every_vertex() -> None:
    # an outline sampled far finer than the step: the mesh never leaves it
    poly = ellipse(n=2000)
    mesh = triangulate(poly, 8.0, 40.0)
    check_mesh(mesh, poly, 8.0)
    assert len(mesh.boundary) == 2000


def test_repeated_points_and_winding_of_the_input_do_not_matter() -> None:
    xy = [(0, 0), (0, 0), (200, 0), (200, 120), (200, 120), (0, 120)]
    cw = shapely.Polygon(xy)
    ccw = shapely.Polygon(xy[::-1])
    for poly in (cw, ccw):
        mesh = triangulate(poly, 5.0, 20.0)
        check_mesh(mesh, shapely.Polygon(xy), 5.0)
        # the loop starts at the outline's first point, whichever way the outline ran
        assert tuple(mesh.vertices[mesh.boundary[0]]) == poly.exterior.coords[0]


def test_thin_and_sharp_shapes_mesh() -> None:
    # a sliver 3 px wide (narrower than a step) and a needle-sharp triangle
    for poly in (shapely.box(0, 0, 200, 3), shapely.Polygon([(0, 0), (300, 10), (0, 20)])):
        mesh = triangulate(poly, 4.0, 16.0)
        area = signed_areas(mesh.vertices, mesh.triangles) / 2.0
        assert area.min() > 0 and math.isclose(area.sum(), poly.area, rel_tol=1e-6)
        assert not mesh.on_boundary[mesh.triangles].all(axis=1).any()


@given(
    radii=st.lists(st.floats(60.0, 200.0), min_size=5, max_size=24),
    step=st.sampled_from([3.0, 5.0, 8.0]),
    ratio=st.sampled_from([1.0, 3.0, 8.0]),
)
# rows from seven sides meet in a crowd of interior points at the middle of this one
@example(radii=[121.25, 104.0, 70.0, 121.0, 110.0, 155.5, 155.25], step=3.0, ratio=1.0)
def test_random_star_shapes_mesh_cleanly(radii: list[float], step: float, ratio: float) -> None:
    th = np.linspace(0.0, 2.0 * np.pi, len(radii), endpoint=False)
    r = np.asarray(radii)
    poly = shapely.Polygon(np.c_[r * np.cos(th), r * np.sin(th)])
    mesh = triangulate(poly, step, step * ratio)
    check_mesh(mesh, poly, step)


def test_mesh_arrays_are_read_only(meshes: dict[str, SheetMesh]) -> None:
    mesh = meshes["ring"]
    for array in (mesh.vertices, mesh.triangles, mesh.boundary, *mesh.holes, mesh.on_boundary):
        with pytest.raises(ValueError):
            array[0] = 0
    assert mesh.vertices.dtype == np.float64 and mesh.triangles.dtype == np.int64
    assert mesh.boundary.dtype == np.int64 and len(mesh.holes) == 1


def test_edges_are_unique_and_sorted(meshes: dict[str, SheetMesh]) -> None:
    mesh = meshes["L"]
    e = mesh.edges()
    assert (e[:, 0] < e[:, 1]).all()
    assert len(np.unique(e, axis=0)) == len(e)
    assert edge_set(e) == edge_set(np.concatenate([mesh.triangles[:, [0, 1]], mesh.triangles[:, [1, 2]],
                                                   mesh.triangles[:, [2, 0]]]))
    # Euler: V − E + F = 1 − holes for a connected planar mesh
    assert len(mesh.vertices) - len(e) + len(mesh.triangles) == 1


def test_mesh_checks_its_arrays() -> None:
    v = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    with pytest.raises(SheetError, match="vertex indices"):
        SheetMesh(v, np.array([[0, 1, 3]]), np.array([0, 1, 2]))
    with pytest.raises(SheetError, match="at least 3"):
        SheetMesh(v, np.array([[0, 1, 2]]), np.array([0, 1]))
    with pytest.raises(SheetError, match=r"\(N, 2\)"):
        SheetMesh(np.zeros((3, 3)), np.array([[0, 1, 2]]), np.array([0, 1, 2]))


@pytest.mark.parametrize(
    ("outline", "message"),
    [
        (shapely.Polygon(), "empty"),
        (shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(2, 0, 3, 1)]), "MultiPolygon of 2 parts"),
        (shapely.Polygon([(0, 0), (10, 10), (10, 0), (0, 10)]), "Self-intersection"),
        (shapely.LineString([(0, 0), (1, 1)]), "expected a shapely Polygon"),
        ("square", "expected a shapely Polygon"),
        (shapely.Polygon([(0, 0), (10, 0), (10, 10), (0, 10)], [[(0, 0), (5, 2), (2, 5)]]), "touch"),
    ],
)
def test_bad_outlines_are_refused_with_a_reason(outline: object, message: str) -> None:
    with pytest.raises(SheetError, match=message):
        triangulate(outline, 1.0)  # type: ignore[arg-type]


@pytest.mark.parametrize("step", [0.0, -1.0, float("nan"), float("inf"), "four"])
def test_bad_steps_are_refused(step: object) -> None:
    with pytest.raises(SheetError, match="boundary_step"):
        triangulate(shapely.box(0, 0, 10, 10), step)  # type: ignore[arg-type]
    with pytest.raises(SheetError, match="interior_step"):
        triangulate(shapely.box(0, 0, 10, 10), 1.0, step)  # type: ignore[arg-type]


def test_interior_step_below_boundary_step_is_refused() -> None:
    with pytest.raises(SheetError, match="smaller than boundary_step"):
        triangulate(shapely.box(0, 0, 10, 10), 2.0, 1.0)


def test_absurdly_small_step_is_refused() -> None:
    with pytest.raises(SheetError, match="boundary vertices"):
        triangulate(shapely.box(0, 0, 1000, 1000), 1e-6)


# --------------------------------------------------------------------------------------------------
# locate


@pytest.mark.parametrize("name", ["star blob", "ring", "L"])
def test_locate_reconstructs_points_inside_and_rejects_outside(
    meshes: dict[str, SheetMesh], name: str, rng: np.random.Generator
) -> None:
    mesh, poly = meshes[name], SHAPES[name]
    x0, y0, x1, y1 = poly.bounds
    pts = rng.uniform([x0 - 20, y0 - 20], [x1 + 20, y1 + 20], size=(20000, 2))
    tri, bary = mesh.locate(pts)
    inside = shapely.contains_xy(poly, pts[:, 0], pts[:, 1])
    np.testing.assert_array_equal(tri >= 0, inside)
    found = tri >= 0
    corners = mesh.vertices[mesh.triangles[tri[found]]]
    np.testing.assert_allclose((bary[found, :, None] * corners).sum(axis=1), pts[found], atol=1e-9)
    np.testing.assert_allclose(bary[found].sum(axis=1), 1.0, atol=1e-12)
    assert bary[found].min() >= -1e-9
    assert np.isnan(bary[~found]).all()


def test_locate_is_exact_on_vertices_and_edges(meshes: dict[str, SheetMesh]) -> None:
    mesh = meshes["star blob"]
    tri, bary = mesh.locate(mesh.vertices)
    assert (tri >= 0).all()
    # the vertex's own weight is exactly one, the others exactly zero
    own = mesh.triangles[tri] == np.arange(len(mesh.vertices))[:, None]
    assert own.sum(axis=1).tolist() == [1] * len(mesh.vertices)
    assert (bary[own] == 1.0).all() and (bary[~own] == 0.0).all()
    e = mesh.edges()
    mids = 0.5 * (mesh.vertices[e[:, 0]] + mesh.vertices[e[:, 1]])
    tri, bary = mesh.locate(mids)
    assert (tri >= 0).all()
    np.testing.assert_allclose((bary[:, :, None] * mesh.vertices[mesh.triangles[tri]]).sum(axis=1), mids, atol=1e-9)


@pytest.mark.parametrize("name", ["star blob", "L", "ring", "rectangle"])
def test_locate_finds_every_point_of_the_outline(meshes: dict[str, SheetMesh], name: str) -> None:
    # SVG geometry drawn on the silhouette must map through the mesh, not fall off its edge
    poly = SHAPES[name]
    rings = [poly.exterior, *poly.interiors]
    pts = np.concatenate([
        shapely.get_coordinates(shapely.line_interpolate_point(ring, np.linspace(0.0, 1.0, 5001), normalized=True))
        for ring in rings
    ])
    tri, bary = meshes[name].locate(pts)
    assert (tri >= 0).all()
    corners = meshes[name].vertices[meshes[name].triangles[tri]]
    np.testing.assert_allclose((bary[:, :, None] * corners).sum(axis=1), pts, atol=1e-9)


def test_locate_handles_odd_input(meshes: dict[str, SheetMesh]) -> None:
    mesh = meshes["ellipse"]
    tri, bary = mesh.locate(np.array([[np.nan, 1.0], [np.inf, 0.0], [1e300, 1e300], [300.0, 250.0]]))
    assert tri[:3].tolist() == [-1, -1, -1] and tri[3] >= 0
    assert mesh.locate(np.zeros((0, 2)))[0].shape == (0,)
    with pytest.raises(SheetError, match=r"\(P, 2\)"):
        mesh.locate(np.zeros(5))


@given(st.lists(st.tuples(st.floats(-50, 650), st.floats(-50, 650)), min_size=1, max_size=50))
def test_locate_agrees_with_the_polygon(points: list[tuple[float, float]]) -> None:
    mesh = _STAR_MESH
    pts = np.array(points)
    tri, _ = mesh.locate(pts)
    d = shapely.distance(STAR_POLY.boundary, shapely.points(pts))
    clear = d > 1e-6  # points on the outline may go either way by rounding
    inside = shapely.contains_xy(STAR_POLY, pts[:, 0], pts[:, 1])
    np.testing.assert_array_equal((tri >= 0)[clear], inside[clear])


STAR_POLY = star_blob()
_STAR_MESH = triangulate(STAR_POLY, STEP, INNER)


# --------------------------------------------------------------------------------------------------
# split_along_line


def check_split(mesh: SheetMesh, split: SheetMesh, side: np.ndarray, poly: shapely.Polygon,
                p0: tuple[float, float], p1: tuple[float, float]) -> None:
    v, t = split.vertices, split.triangles
    area = signed_areas(v, t) / 2.0
    assert area.min() > 0 and math.isclose(area.sum(), poly.area, rel_tol=1e-9)
    assert len(np.unique(v, axis=0)) == len(v)
    assert not split.on_boundary[t].all(axis=1).any()
    assert side.shape == (len(v),) and side.dtype == np.int8
    s = line_side(v, p0, p1)
    np.testing.assert_array_equal(side[side != 0], np.sign(s[side != 0]))
    assert np.abs(s[side == 0]).max() < 1e-9
    ts = side[t]
    assert not ((ts.min(axis=1) < 0) & (ts.max(axis=1) > 0)).any(), "no triangle straddles the line"
    # edges on the line cover exactly the line's part inside the shape
    e = split.edges()
    on = e[(side[e] == 0).all(axis=1)]
    loop = edge_set(split.loop_edges())
    inner_on = [pair for pair in map(tuple, np.sort(on, axis=1)) if pair not in loop]
    length = sum(float(np.linalg.norm(v[a] - v[b])) for a, b in inner_on)
    d = np.subtract(p1, p0)
    far = 1e4 / np.hypot(*d)
    line = shapely.LineString([np.add(p0, -far * d), np.add(p0, far * d)])
    assert math.isclose(length, poly.intersection(line).length, rel_tol=1e-9)
    # old vertices keep their index; boundary ones stay on the outline, and in order
    n = len(mesh.vertices)
    moved = np.linalg.norm(v[:n] - mesh.vertices, axis=1)
    assert (side[:n][moved > 0] == 0).all(), "only vertices that moved onto the line moved"
    old_loop = [int(i) for i in split.boundary if i < n]
    start = old_loop.index(int(mesh.boundary[0]))
    assert old_loop[start:] + old_loop[:start] == mesh.boundary.tolist()
    assert split.boundary[0] == mesh.boundary[0]


LINES = [
    ("star blob", (100.0, 250.0), (500.0, 420.0)),
    ("L", (50.0, -10.0), (280.0, 310.0)),
    ("L", (250.0, 50.0), (50.0, 250.0)),  # through both arms: two pieces
    ("ring", (0.0, 300.0), (600.0, 310.0)),  # through the hole
    ("rectangle", (10.0, 120.0), (310.0, 120.0)),  # along resampled vertices
    ("rectangle", (10.0, 20.0), (310.0, 220.0)),  # corner to corner
    ("sharp star", (0.0, 250.0), (600.0, 260.0)),
]


@pytest.mark.parametrize(("name", "p0", "p1"), LINES)
def test_split_puts_edges_along_the_line(meshes: dict[str, SheetMesh], name: str,
                                         p0: tuple[float, float], p1: tuple[float, float]) -> None:
    mesh = meshes[name]
    split, side = split_along_line(mesh, p0, p1)
    check_split(mesh, split, side, SHAPES[name], p0, p1)
    assert (side > 0).any() and (side < 0).any()


def test_split_twice(meshes: dict[str, SheetMesh]) -> None:
    mesh = meshes["star blob"]
    once, _ = split_along_line(mesh, (100.0, 250.0), (500.0, 420.0))
    twice, side = split_along_line(once, (300.0, 50.0), (320.0, 550.0))
    check_split(once, twice, side, SHAPES["star blob"], (300.0, 50.0), (320.0, 550.0))


@given(angle=st.floats(0.0, 180.0), offset=st.floats(-150.0, 150.0))
def test_random_fold_lines(angle: float, offset: float) -> None:
    d = np.array([math.cos(math.radians(angle)), math.sin(math.radians(angle))])
    n = np.array([-d[1], d[0]])
    p0 = tuple(np.array([300.0, 300.0]) + offset * n)
    p1 = tuple(np.array(p0) + 50.0 * d)
    split, side = split_along_line(_STAR_MESH, p0, p1)
    check_split(_STAR_MESH, split, side, STAR_POLY, p0, p1)  # type: ignore[arg-type]


def test_split_side_convention() -> None:
    mesh = triangulate(shapely.box(0, 0, 100, 100), 10.0)
    split, side = split_along_line(mesh, (0.0, 50.0), (1.0, 50.0))
    # a line running right: +1 below it on screen (y down), the right-hand side walking along it
    below = split.vertices[:, 1] > 50.0 + 1e-9
    above = split.vertices[:, 1] < 50.0 - 1e-9
    assert (side[below] == 1).all() and (side[above] == -1).all()


@pytest.mark.parametrize(
    ("p0", "p1", "message"),
    [
        ((0.0, 500.0), (1.0, 500.0), "misses"),  # below the shape
        ((10.0, 20.0), (310.0, 20.0), "misses"),  # along its top side
        ((0.0, 0.0), (0.0, 0.0), "same point"),
        ((0.0, float("nan")), (1.0, 1.0), "finite point"),
    ],
)
def test_split_refuses_a_line_that_misses(meshes: dict[str, SheetMesh], p0: tuple[float, float],
                                          p1: tuple[float, float], message: str) -> None:
    with pytest.raises(SheetError, match=message):
        split_along_line(meshes["rectangle"], p0, p1)


def test_split_refuses_a_line_that_only_touches_a_corner() -> None:
    mesh = triangulate(shapely.Polygon([(0, 0), (100, 0), (50, 80)]), 5.0)
    with pytest.raises(SheetError, match="misses"):
        split_along_line(mesh, (0.0, 80.0), (100.0, 80.0))
