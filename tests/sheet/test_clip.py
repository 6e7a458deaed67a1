"""Rolling: point location in a mesh, hierarchical clipping, the sliding window, shading, drawables."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import Delaunay

from twofold.errors import SheetError
from twofold.model.core import Style
from twofold.sheet.art import ArtNode, ArtShape, fill_region, mirrored, read_art, tree_points
from twofold.sheet.clip import (
    ClipStats,
    MeshLocator,
    RollingArt,
    art_to_uv,
    clip_tree,
    densify,
    map_to_screen,
    roll_window,
    shading_bands,
    shading_map,
    sheet_u,
    to_drawables,
    window_to_sheet,
)

DATA = Path(__file__).parent / "data"
SEED = 20100725
W, H = 200.0, 120.0  # the card of tests/sheet/data


# ---------------------------------------------------------------------------------------------------
# fixtures: the card's front and back, and a mesh over its rectangle with uv a linear map of xy


@pytest.fixture(scope="module")
def front():
    return read_art(DATA / "front.svg")


@pytest.fixture(scope="module")
def back_laid():
    return mirrored(read_art(DATA / "back.svg"))


@pytest.fixture(scope="module")
def mesh():
    """(xy, uv_front, uv_back, triangles): a Delaunay mesh of a grid and seeded points in the card's box."""
    rng = np.random.default_rng(SEED)
    gx, gy = np.meshgrid(np.linspace(0, W, 21), np.linspace(0, H, 13))
    xy = np.concatenate([np.stack([gx.ravel(), gy.ravel()], axis=1), rng.uniform([3, 3], [W - 3, H - 3], (150, 2))])
    triangles = Delaunay(xy).simplices
    uv = np.stack([0.5 * xy[:, 0] / W, xy[:, 1] / H], axis=1)
    return xy, uv, uv + [0.5, 0.0], triangles


@pytest.fixture(scope="module")
def roller(front, back_laid, mesh):
    xy, uf, ub, tri = mesh
    return RollingArt(front.root, back_laid.root, xy, uf, ub, tri)


def square(sid: str, x: float, y: float, size: float = 0.1, fill: str | None = "#ff0000",
           stroke: str | None = None) -> ArtShape:
    ring = np.array([[x, y], [x + size, y], [x + size, y + size], [x, y + size]])
    return ArtShape(sid, (ring,), Style(fill=fill, stroke=stroke))


def visible(drawables) -> dict[str, object]:
    """Colour → the area painted in that colour and not painted over (painter's order, opaque fills)."""
    covered = shapely.Polygon()
    out: dict[str, object] = {}
    for d in reversed(drawables):
        if not d.closed or d.style.fill is None:
            continue
        region = fill_region([p[::3] for p in d.parts()], d.fill_rule)  # straight segments: on-curve points
        out[d.style.fill] = shapely.union(out.get(d.style.fill, shapely.Polygon()), region.difference(covered))
        covered = shapely.union(covered, region)
    return out


# ---------------------------------------------------------------------------------------------------
# point location


def test_locator_reproduces_points_inside(mesh) -> None:
    xy, _, _, tri = mesh
    loc = MeshLocator(xy, tri)
    pts = np.random.default_rng(SEED).uniform([0, 0], [W, H], (5000, 2))
    t, bary = loc.locate(pts)
    assert (t >= 0).all() and np.allclose(bary.sum(axis=1), 1) and (bary >= 0).all()
    np.testing.assert_allclose(loc.interpolate(pts, xy), pts, atol=1e-9)
    # each point lies in the triangle it was given
    corners = xy[tri[t]]
    np.testing.assert_allclose(np.einsum("pk,pkd->pd", bary, corners), pts, atol=1e-9)


def test_locator_snaps_points_outside_onto_the_edge(mesh) -> None:
    xy, _, _, tri = mesh
    loc = MeshLocator(xy, tri)
    outside = np.array([[-0.05, 60.0], [W + 0.2, 33.0], [100.0, -1e-3], [-50.0, 60.0], [-3.0, -4.0]])
    np.testing.assert_allclose(loc.interpolate(outside, xy), [[0, 60], [W, 33], [100, 0], [0, 60], [0, 0]],
                               atol=1e-9)


def test_locator_refuses_bad_meshes() -> None:
    with pytest.raises(SheetError, match="indices"):
        MeshLocator([[0, 0], [1, 0], [0, 1]], [[0, 1, 3]])
    with pytest.raises(SheetError, match="degenerate"):
        MeshLocator([[0, 0], [1, 0], [2, 0]], [[0, 1, 2]])
    with pytest.raises(SheetError, match="vertices"):
        MeshLocator([[0, 0, 0]], [[0, 0, 0]])


# ---------------------------------------------------------------------------------------------------
# hierarchical clipping


@pytest.fixture
def tree() -> ArtNode:
    return ArtNode("root", (
        ArtNode("left", (square("a", 0.0, 0.1), square("b", 0.1, 0.3))),  # wholly outside
        ArtNode("middle", (square("c", 0.4, 0.1), ArtNode("deep", (square("d", 0.5, 0.5), square("e", 0.6, 0.2))))),
        ArtNode("edge", (square("f", 0.25, 0.4), square("g", 0.75, 0.6), square("h", 0.45, 0.8))),
        ArtNode("right", (square("i", 0.9, 0.1),)),  # wholly outside
    ))


def test_clip_tree_skips_whole_subtrees(tree: ArtNode) -> None:
    stats = ClipStats()
    out = clip_tree(tree, shapely.box(0.3, 0.0, 0.8, 1.0), stats=stats)
    assert stats == ClipStats(shapes_inside=4, shapes_outside=3, shapes_clipped=2, shapes_emptied=0,
                              nodes_inside=1, nodes_outside=2)
    assert out is not None
    assert [c.id for c in out.children] == ["middle", "edge"]
    assert out.children[0] is tree.children[1]  # kept untouched, not rebuilt
    edge = out.children[1]
    assert isinstance(edge, ArtNode) and [c.id for c in edge.children] == ["f", "g", "h"]
    assert edge.children[2] is tree.children[2].children[2]
    f, g = edge.children[0], edge.children[1]
    assert isinstance(f, ArtShape) and isinstance(g, ArtShape)
    assert f.region.area == pytest.approx(0.005) and g.region.area == pytest.approx(0.005)
    assert f.box == pytest.approx((0.3, 0.4, 0.35, 0.5))


def test_clip_tree_drops_straddling_boxes_with_nothing_inside() -> None:
    # an L whose box crosses the window but whose arms stay outside it
    ell = ArtShape("ell", (np.array([[0, 0], [1, 0], [1, 0.1], [0.1, 0.1], [0.1, 1], [0, 1]], float),),
                   Style(fill="#000000", stroke=None))
    stats = ClipStats()
    assert clip_tree(ArtNode("g", (ell,)), shapely.box(0.5, 0.5, 2, 2), stats=stats) is None
    assert stats.shapes_clipped == 1 and stats.shapes_emptied == 1


def test_clipped_area_is_the_intersection_area() -> None:
    rng = np.random.default_rng(SEED)
    groups = []
    for g in range(6):
        shapes = []
        for k in range(8):
            c = rng.uniform(0, 1, 2)
            disc = shapely.Point(c).buffer(rng.uniform(0.02, 0.2))
            ring = np.asarray(disc.exterior.coords)[:-1]
            shapes.append(ArtShape(f"s{g}-{k}", (ring,), Style(fill="#102030", stroke=None)))
        groups.append(ArtNode(f"g{g}", (ArtNode(f"g{g}a", tuple(shapes[:4])), *shapes[4:])))
    tree = ArtNode("root", tuple(groups))
    window = shapely.Polygon([(0.2, 0.1), (0.9, 0.3), (0.7, 0.9), (0.1, 0.7)])
    stats = ClipStats()
    out = clip_tree(tree, window, stats=stats)
    assert out is not None
    expected = sum(shapely.intersection(s.region, window).area for s in tree.shapes())
    assert sum(s.region.area for s in out.shapes()) == pytest.approx(expected, rel=1e-9)
    assert stats.shapes_clipped > 0 and stats.shapes_inside > 0
    assert stats.shapes_inside + stats.shapes_outside + stats.shapes_clipped == 48
    # the output keeps the groups of the input
    ids = {n.id for n in tree.nodes()}
    assert {n.id for n in out.nodes()} <= ids


def test_clipped_strokes_follow_the_outline_not_the_cut() -> None:
    s = square("s", 0.0, 0.0, 1.0, fill="#ff0000", stroke="#000000")
    out = clip_tree(ArtNode(None, (s,)), shapely.box(0.5, -1, 2, 2))
    assert out is not None
    (c,) = out.children
    assert isinstance(c, ArtShape) and not c.stroke_rings and c.fill_rule == "evenodd"
    assert c.region.area == pytest.approx(0.5)
    assert sum(shapely.LineString(p).length for p in c.open_paths) == pytest.approx(2.0)  # top, right, bottom
    cut = [p for p in c.open_paths if np.allclose(p[:, 0], 0.5)]
    assert all(len(p) <= 1 for p in cut)


def test_clip_tree_splits_the_cut_edges() -> None:
    out = clip_tree(ArtNode(None, (square("s", 0.0, 0.0, 1.0),)), shapely.box(0.5, -1, 2, 2), max_segment=0.1)
    assert out is not None
    ring = next(out.shapes()).rings[0]
    assert np.linalg.norm(np.diff(np.concatenate([ring, ring[:1]]), axis=0), axis=1).max() <= 0.1 + 1e-12


def test_densify() -> None:
    s = square("s", 0.0, 0.0, 1.0, stroke="#000000")
    line = ArtShape("l", (), Style(stroke="#000000"), open_paths=(np.array([[0.0, 0.0], [0.0, 1.0]]),))
    out = densify(ArtNode(None, (s, line)), 0.3)
    dense_s, dense_l = list(out.shapes())
    assert len(dense_s.rings[0]) == 16 and len(dense_l.open_paths[0]) == 5
    assert dense_s.region.area == pytest.approx(1.0)
    np.testing.assert_allclose(dense_l.open_paths[0][:, 1], np.linspace(0, 1, 5))


# ---------------------------------------------------------------------------------------------------
# the strip and the mapping back to the screen


def test_art_to_uv_and_back_is_the_identity(front, mesh) -> None:
    xy, uf, _, tri = mesh
    loc = MeshLocator(xy, tri)
    uv_tree = art_to_uv(front.root, xy, uf, tri, locator=loc)
    assert uv_tree is not None
    x0, y0, x1, y1 = uv_tree.box
    assert x0 >= 0.0 and x1 <= 0.5 and y0 >= 0.0 and y1 <= 1.0
    back_on_screen = map_to_screen(uv_tree, uf, xy, tri)
    expected, _ = tree_points(densify(front.root, loc.edge_length))
    got, _ = tree_points(back_on_screen)
    np.testing.assert_allclose(got, expected, atol=1e-9)
    # and an affine pose of the mesh poses the art the same way
    posed, _ = tree_points(map_to_screen(uv_tree, uf, 2.0 * xy + [5.0, -3.0], tri))
    np.testing.assert_allclose(posed, 2.0 * expected + [5.0, -3.0], atol=1e-9)


def test_art_overhanging_the_mesh_is_clipped(mesh) -> None:
    xy, uf, _, tri = mesh
    wide = ArtNode(None, (ArtShape("wide", (np.array([[-40.0, 10], [240, 10], [240, 50], [-40, 50]]),),
                                   Style(fill="#00ff00", stroke=None)),))
    uv_tree = art_to_uv(wide, xy, uf, tri)
    assert uv_tree is not None
    shape = next(uv_tree.shapes())
    assert shape.region.area == pytest.approx(0.5 * 40 / H, rel=1e-3)
    assert uv_tree.box[0] >= 0.0 and uv_tree.box[2] <= 0.5


def test_roll_window() -> None:
    assert roll_window(0).bounds == (0.0, -0.5, 0.5, 1.5)
    assert roll_window(1).bounds == (0.5, -0.5, 1.0, 1.5)
    assert roll_window(0.5).bounds == (0.25, -0.5, 0.75, 1.5)
    with pytest.raises(SheetError, match="roll amount"):
        roll_window(1.5)
    with pytest.raises(SheetError, match="roll amount"):
        roll_window(float("nan"))


def test_sheet_u_maps_the_window_onto_the_sheet() -> None:
    for amount in (0.0, 0.3, 1.0):
        s = 0.5 * amount
        for k in (0.0, 0.5, 1.0):
            np.testing.assert_allclose(sheet_u([s, s + 0.25, s + 0.5], amount, k), [0, 0.25, 0.5], atol=1e-15)
            u = np.linspace(s, s + 0.5, 101)
            assert (np.diff(sheet_u(u, amount, k)) > 0).all()  # monotone: nothing folds over
    # the cylinder squeezes the window's sides and stretches its middle
    edge, mid = sheet_u([0.0, 0.01], 0, 1), sheet_u([0.245, 0.255], 0, 1)
    assert np.diff(edge)[0] < 0.1 * 0.01 and np.diff(mid)[0] > 0.01 * 1.5
    with pytest.raises(SheetError, match="cylinder"):
        sheet_u([0.1], 0.0, 2.0)


def test_window_to_sheet_moves_u_only() -> None:
    node = ArtNode(None, (square("s", 0.6, 0.2, 0.1),))
    out = window_to_sheet(node, 0.4)
    np.testing.assert_allclose(next(out.shapes()).rings[0], next(node.shapes()).rings[0] - [0.2, 0.0])


def test_shading() -> None:
    np.testing.assert_allclose(shading_map([0.0, 0.125, 0.25, 0.375, 0.5]), [0.5, 0.875, 1.0, 0.875, 0.5])
    bands = shading_bands(10, strength=0.8)
    shapes = list(bands.shapes())
    assert len(shapes) == 10 and all(s.style.fill == "#000000" and s.style.stroke is None for s in shapes)
    opacity = np.array([s.style.opacity for s in shapes])
    np.testing.assert_allclose(opacity, opacity[::-1])
    assert opacity[0] == pytest.approx(0.8 * (1 - shading_map(0.025)))
    assert shapely.union_all([s.region for s in shapes]).area == pytest.approx(0.5)
    assert shading_bands(4, strength=0.0).children == ()
    with pytest.raises(SheetError, match="bands"):
        shading_bands(0)


# ---------------------------------------------------------------------------------------------------
# the whole roll


def areas(regions: dict[str, object]) -> dict[str, float]:
    return {c: g.area for c, g in regions.items() if g.area > 1e-9}  # type: ignore[attr-defined]


def test_roll_0_shows_the_front(roller, front, mesh) -> None:
    stats = ClipStats()
    out = roller.roll(0.0, mesh[0], stats=stats)
    got, want = areas(visible(to_drawables(out))), areas(visible(to_drawables(front.root)))
    assert got.keys() == want.keys()
    for colour, area in want.items():
        assert got[colour] == pytest.approx(area, rel=1e-6, abs=1e-6), colour
    assert stats.shapes_clipped == 0 and stats.nodes_inside == 1 and stats.nodes_outside == 1


def test_roll_1_shows_the_back_laid_on_the_front(roller, back_laid, mesh) -> None:
    out = roller.roll(1.0, mesh[0])
    got, want = areas(visible(to_drawables(out))), areas(visible(to_drawables(back_laid.root)))
    assert got.keys() == want.keys()
    for colour, area in want.items():
        assert got[colour] == pytest.approx(area, rel=1e-6, abs=1e-6), colour


def test_roll_in_between_slides_the_strip(roller, front, back_laid, mesh) -> None:
    amount = 0.3
    cut = 2 * W * 0.5 * amount  # the window starts at u = 0.15, x = 60 of the front
    out = roller.roll(amount, mesh[0])
    got = visible(to_drawables(out))
    f, b = visible(to_drawables(front.root)), visible(to_drawables(back_laid.root))
    # front x ∈ [60, 200] shows at [0, 140], the laid back's x ∈ [0, 60] at [140, 200]
    for colour in set(f) | set(b):
        want = 0.0
        if colour in f:
            want += shapely.intersection(f[colour], shapely.box(cut, -1, W + 1, H + 1)).area  # type: ignore[arg-type]
        if colour in b:
            want += shapely.intersection(b[colour], shapely.box(-1, -1, cut, H + 1)).area  # type: ignore[arg-type]
        have = got[colour].area if colour in got else 0.0  # type: ignore[attr-defined]
        assert have == pytest.approx(want, rel=1e-6, abs=1e-6), colour
    card = got["#f4e3c1"]
    x0, _, x1, _ = card.bounds  # type: ignore[attr-defined]
    assert x0 == pytest.approx(0.0, abs=1e-9) and x1 == pytest.approx(W - cut)
    # the front card's border is stroked along its outline (its right edge at the seam, x = 140), not
    # along the window's cut (the sheet's left edge, x = 0)
    border = next(d for d in to_drawables(out) if d.stroke_id == "front/card-stroke")
    assert not border.closed and border.style.fill is None
    on = np.concatenate([part[::3] for part in border.parts()])
    assert np.isclose(on[:, 0], W - cut).sum() > 2
    for part in border.parts():
        on = part[::3]
        assert not (np.isclose(on[:-1, 0], 0.0) & np.isclose(on[1:, 0], 0.0)).any()


def test_roll_with_a_cylinder_bends_the_picture(roller, mesh) -> None:
    out = roller.roll(0.0, mesh[0], cylinder=1.0)
    sun = next(s for s in out.shapes() if s.id == "front/sun")
    p = sun.rings[0]
    # undo u′ = (1 − cos πt)/4 along x (u = x/400 on this mesh): the points lie on the drawn circle
    t = np.arccos(1.0 - 4.0 * p[:, 0] / (2 * W)) / np.pi
    x = 0.5 * t * 2 * W
    np.testing.assert_allclose(np.hypot(x - 55.0, p[:, 1] - 60.0), 28.0, atol=0.3)
    # left of the sheet's middle, the sun's left side (nearer the edge) is squeezed, its right stretched
    centre = 2 * W * sheet_u(55.0 / (2 * W), 0.0, 1.0)
    assert centre - p[:, 0].min() < 28.0 - 1.0 and p[:, 0].max() - centre > 28.0 + 1.0


def test_roll_with_shading_paints_bands_over_the_art(roller, mesh) -> None:
    out = roller.roll(0.5, mesh[0], shading=1.0, bands=8)
    assert [c.id for c in out.children] == ["strip", "shading"]
    drawables = to_drawables(out)
    shade = [d for d in drawables if d.stroke_id.startswith("shading-")]
    assert len(shade) == 8 and drawables[-8:] == shade
    covered = shapely.union_all([fill_region([p[::3] for p in d.parts()]) for d in shade])
    painted = shapely.union_all(list(visible(drawables[:-8]).values()))
    # the bands darken the paint, all of it, and not the background in the cards' corners
    assert covered.symmetric_difference(painted).area < 1e-6 * painted.area
    assert covered.area < W * H - 100


def test_no_shading_where_nothing_is_painted(front, mesh) -> None:
    xy, uf, ub, tri = mesh
    front_only = RollingArt(front.root, None, xy, uf, ub, tri)
    assert [c.id for c in front_only.roll(1.0, xy, shading=1.0).children] == []
    half = front_only.roll(0.5, xy, shading=1.0)
    assert [c.id for c in half.children] == ["strip", "shading"]
    shade = next(n for n in half.children if n.id == "shading")
    assert isinstance(shade, ArtNode) and shade.box[2] <= W / 2 + 1e-9  # only over the front's half


def test_roll_checks_its_inputs(roller, mesh, front) -> None:
    xy, uf, ub, tri = mesh
    with pytest.raises(SheetError, match="roll amount"):
        roller.roll(-0.1, xy)
    with pytest.raises(SheetError, match="screen_xy"):
        roller.roll(0.5, xy[:-1])
    with pytest.raises(SheetError, match="uv_back"):
        RollingArt(front.root, None, xy, uf, uf, tri)


# ---------------------------------------------------------------------------------------------------
# drawables


def test_to_drawables_layout_ids_and_styles() -> None:
    ring = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 3.0]])
    hole = np.array([[1.0, 1.0], [2.0, 1.0], [2.0, 2.0]])
    a = ArtShape("x", (ring, hole), Style(fill="#ff0000", stroke="#000000"), "evenodd")
    b = ArtShape("x", (ring,), Style(fill="#00ff00", stroke="#000000"), open_paths=(np.array([[0.0, 0], [1, 1]]),),
                 stroke_rings=False)
    line = ArtShape("x-stroke", (), Style(fill=None, stroke="#0000ff"),
                    open_paths=(np.array([[0.0, 0], [1, 0], [2, 0]]),))
    ds = to_drawables(ArtNode("root", (a, ArtNode("g", (b,)), line)), depth=0.0)
    assert [d.stroke_id for d in ds] == ["x", "x-2", "x-2-stroke", "x-stroke"]
    assert [d.closed for d in ds] == [True, True, False, False]
    first = ds[0]
    assert first.points.shape == (18, 2) and first.subpaths == (9,) and first.fill_rule == "evenodd"
    np.testing.assert_allclose(first.points[:3], [[0, 0], [1, 0], [2, 0]])  # P0, then C1, C2 at 1/3, 2/3
    np.testing.assert_allclose(first.points[6:9], [[3, 3], [2, 2], [1, 1]])  # the segment back to P0
    assert first.style.stroke == "#000000"
    assert ds[1].style.stroke is None and ds[1].style.fill == "#00ff00"  # clipped: the rings are fill only
    assert ds[2].style.fill is None and ds[2].points.shape == (4, 2) and ds[2].name == "x"
    assert ds[3].points.shape == (7, 2)
    assert all(d.depth == 0.0 for d in ds)


def test_to_drawables_of_the_card_renders(front) -> None:
    from twofold.frame import Frame

    frame = Frame(front.width, front.height, "#ffffff", tuple(to_drawables(front.root)))
    text = frame.to_svg()
    assert text.count("<path") == 8 and 'fill-rule="evenodd"' not in text
    assert math.isfinite(sum(float(d.points.sum()) for d in frame.drawables))


@settings(max_examples=20)
@given(amount=st.floats(0.0, 1.0))
def test_every_roll_covers_the_card(roller, mesh, amount: float) -> None:
    # front and back cards are each the whole card, and the card is symmetric: whatever the window shows,
    # it fills the card's area once
    out = roller.roll(amount, mesh[0])
    painted = shapely.union_all(list(visible(to_drawables(out)).values()))
    assert painted.area == pytest.approx(200 * 120 - (4 - math.pi) * 12**2, rel=2e-3)
    x0, y0, x1, y1 = painted.bounds
    assert x0 >= -1e-9 and x1 <= W + 1e-9 and y0 >= -1e-9 and y1 <= H + 1e-9
