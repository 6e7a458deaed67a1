"""Folding a sheet (Yeh et al. §4.3): pieces, mirror images, layering, the refined crease."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from twofold.errors import SheetError
from twofold.sheet.fold import BACK, FRONT, bezier_crease, flat_sheet, fold_matrix, fold_pieces

CARD = shapely.box(0, 0, 200, 120)


def mirror_x(geom: shapely.Geometry, x: float) -> shapely.Geometry:
    from shapely import affinity

    return affinity.affine_transform(geom, [-1, 0, 0, 1, 2 * x, 0])


def same(a: shapely.Geometry, b: shapely.Geometry, tol: float = 1e-6) -> bool:
    return a.symmetric_difference(b).area < tol


def test_a_fold_at_180_degrees_is_the_mirror_image_and_keeps_area() -> None:
    r = fold_pieces(flat_sheet(CARD), (120, -10), (120, 130), (180, 60), 180.0, refine=None)
    stay, flap = sorted(r.pieces, key=lambda p: p.layer)
    assert same(stay.screen_region(), shapely.box(0, 0, 120, 120))
    assert same(flap.region, shapely.box(120, 0, 200, 120))  # where it came from on the sheet
    assert same(flap.screen_region(), mirror_x(flap.region, 120.0))  # the mirror image about the line
    for p in r.pieces:
        assert p.screen_region().area == pytest.approx(p.region.area)
    assert flap.side == BACK and stay.side == FRONT
    assert flap.layer > stay.layer  # forward: over the sheet


@given(st.floats(0, 180), st.floats(20, 180), st.floats(-60, 60))
@settings(max_examples=40, deadline=None)
def test_the_fold_map_turns_the_part_about_the_line(angle: float, x: float, tilt: float) -> None:
    p0 = np.array([x, 0.0])
    p1 = p0 + [np.sin(np.radians(tilt)), np.cos(np.radians(tilt))]
    m = fold_matrix(p0, p1, p0 + [100.0, 0.0], angle)
    on_line = np.array([*(p0 + 37.0 * (p1 - p0)), 1.0])
    np.testing.assert_allclose(m @ on_line, on_line, atol=1e-9)  # the crease stays
    # a point at distance d from the line lands at d·cos θ on its normal
    n = np.array([p1[1] - p0[1], -(p1[0] - p0[0])])
    n = n if n @ [100.0, 0.0] > 0 else -n
    q = np.array([*(p0 + 10.0 * n), 1.0])
    got = (m @ q)[:2] - p0
    assert float(got @ n) == pytest.approx(10.0 * np.cos(np.radians(angle)), abs=1e-9)


def test_a_fold_at_zero_degrees_changes_nothing_on_the_screen() -> None:
    r = fold_pieces(flat_sheet(CARD), (120, -10), (120, 130), (180, 60), 0.0)
    assert same(shapely.union_all([p.screen_region() for p in r.pieces]), CARD)
    assert all(p.side == FRONT and p.warp is None for p in r.pieces)


def test_past_90_degrees_the_turned_part_shows_its_other_side_and_at_90_is_edge_on() -> None:
    sides = {a: [p for p in fold_pieces(flat_sheet(CARD), (120, 0), (120, 1), (180, 60), a).pieces
                 if p.layer > 0][0] for a in (60.0, 90.0, 120.0)}
    assert sides[60.0].side == FRONT and sides[120.0].side == BACK
    assert sides[90.0].edge_on and not sides[60.0].edge_on


def test_forward_folds_land_on_top_backward_ones_underneath_and_stacks_reverse() -> None:
    once = fold_pieces(flat_sheet(CARD), (120, 0), (120, 1), (180, 60), 180.0, refine=None).pieces
    # fold the folded card again across its width: the two layers of the top half turn over together
    twice = fold_pieces(once, (0, 60), (1, 60), (60, 20), 180.0, refine=None).pieces
    top = sorted((p for p in twice if p.screen_region().bounds[3] <= 120 and p.layer > 1), key=lambda p: p.layer)
    assert len(top) == 2
    # the stack turned over: what was the upper layer (the first flap) is now the lower of the two
    assert top[0].side == FRONT and top[1].side == BACK
    under = fold_pieces(flat_sheet(CARD), (120, 0), (120, 1), (180, 60), 180.0, "backward", refine=None).pieces
    flap = [p for p in under if p.side == BACK][0]
    assert flap.layer < min(p.layer for p in under if p is not flap)


def test_the_part_point_picks_one_arm_of_the_shape() -> None:
    u_shape = shapely.Polygon([(0, 0), (40, 0), (40, 80), (80, 80), (80, 0), (120, 0), (120, 120), (0, 120)])
    r = fold_pieces(flat_sheet(u_shape), (0, 40), (1, 40), (20, 10), 180.0, refine=None)
    flap = [p for p in r.pieces if p.layer > 0]
    assert len(flap) == 1 and same(flap[0].region, shapely.box(0, 0, 40, 40))


def test_a_region_of_interest_limits_the_fold() -> None:
    roi = shapely.box(150, 0, 210, 60)
    r = fold_pieces(flat_sheet(CARD), (170, -10), (170, 130), (190, 30), 180.0, roi=roi, refine=None)
    flap = [p for p in r.pieces if p.layer > 0][0]
    assert same(flap.region, shapely.box(170, 0, 200, 60))


@pytest.mark.parametrize(("line", "part", "needle"), [
    (((300, 0), (300, 1)), (310, 0), "misses the shape"),
    (((100, 0), (100, 1)), (100, 50), "lies on the fold line"),
    (((100, 0), (100, 0)), (150, 50), "coincide"),
])
def test_bad_folds_say_why(line: tuple, part: tuple, needle: str) -> None:
    with pytest.raises(SheetError, match=needle):
        fold_pieces(flat_sheet(CARD), *line, part, 180.0)


def test_the_refined_crease_follows_the_bezier_and_keeps_the_far_part() -> None:
    r = fold_pieces(flat_sheet(CARD), (120, -10), (120, 130), (180, 60), 180.0, refine=(45.0, None))
    assert r.crease is not None
    p1, p2 = sorted(r.crease, key=lambda p: p[1])
    np.testing.assert_allclose([p1, p2], [[120, 0], [120, 120]], atol=1e-6)
    flap = [p for p in r.pieces if p.layer > 0][0]
    assert flap.warp is not None
    crease = np.c_[np.full(121, 120.0), np.linspace(0.0, 120.0, 121)]
    shown = flap.place(crease)
    # the crease bulges away from the turned part (which now lies at x < 120), up to the curve's depth
    assert (shown[:, 0] >= 120.0 - 1e-6).all() and shown[:, 0].max() > 120.0 + 10.0
    ctrl = bezier_crease(np.array([120.0, 0.0]), np.array([120.0, 120.0]), np.array([1.0, 0.0]), 45.0, 60.0)
    s = np.linspace(0, 1, 201)[:, None]
    curve = ((1 - s) ** 3 * ctrl[0] + 3 * (1 - s) ** 2 * s * ctrl[1] + 3 * (1 - s) * s**2 * ctrl[2] + s**3 * ctrl[3])
    dist = np.min(np.linalg.norm(shown[:, None, :] - curve[None], axis=2), axis=1)
    assert dist.max() < 1.5  # on the curve, up to the soft handles and the mesh's straight edges
    far = np.array([[198.0, 20.0], [198.0, 100.0]])
    np.testing.assert_allclose(flap.place(far), [[42.0, 20.0], [42.0, 100.0]], atol=0.05)  # mirrored, unbent
    flat = fold_pieces(flat_sheet(CARD), (120, -10), (120, 130), (180, 60), 0.0)
    assert all(p.warp is None for p in flat.pieces)


def test_the_refinement_is_factorised_once_per_region_and_crease() -> None:
    cache: dict[object, object] = {}
    for angle in (60.0, 120.0, 180.0):
        fold_pieces(flat_sheet(CARD), (120, -10), (120, 130), (180, 60), angle, cache=cache)
    assert len(cache) == 1


def test_in_between_fold_lines_slide_along_the_border() -> None:
    from twofold.sheet.fold import fold_line_at

    keys = [(0.0, np.array([[200.0, 80.0], [160.0, 120.0]])),  # cuts the bottom-right corner
            (1.0, np.array([[200.0, 0.0], [80.0, 120.0]]))]
    a, b = fold_line_at(keys, 0.0, CARD)
    np.testing.assert_allclose([a, b], keys[0][1])
    mid = fold_line_at(keys, 0.5, CARD)
    border = CARD.exterior
    for p in mid:
        assert border.distance(shapely.Point(p)) < 1e-9  # the ends stay on the border
    ends = sorted(map(tuple, np.round(mid, 6)))
    # the right end slid up the right side from y 80 to 40, the bottom end left from x 160 to 120
    np.testing.assert_allclose(ends, [(120.0, 120.0), (200.0, 40.0)], atol=1e-6)
    with pytest.raises(SheetError, match="misses the shape"):
        fold_line_at([(0.0, np.array([[300.0, 0.0], [300.0, 1.0]])), (1.0, keys[1][1])], 0.5, CARD)


def test_a_lifting_stack_keeps_its_order_until_it_turns_over() -> None:
    once = fold_pieces(flat_sheet(CARD), (120, 0), (120, 1), (180, 60), 180.0, refine=None).pieces
    for angle, turned in ((45.0, False), (135.0, True)):
        twice = fold_pieces(once, (0, 60), (1, 60), (60, 100), angle, refine=None).pieces
        lifted = sorted((p for p in twice if p.layer > 1), key=lambda p: p.layer)
        # the lower half's two layers, named by where they are on the flat card: its left half under the
        # first flap (its right half, turned over it) while lifting; the other way once turned over
        came_from = ["left" if p.region.bounds[2] <= 120.0 + 1e-6 else "right" for p in lifted]
        assert came_from == (["right", "left"] if turned else ["left", "right"]), angle
