"""Twisting (Yeh §4.2): the curves and divisions of eqs. (2)–(4), bands that tile the twisted column with
alternating sides, the identity at amount 0, continuity, and the maps between art and picture."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from twofold.errors import SheetError
from twofold.sheet import twist as tw

PI = math.pi

alphas = st.floats(0.3 * PI, 4.0 * PI)
betas = st.floats(0.2 * PI, 0.9 * PI)
amounts = st.floats(-1.5, 1.5).filter(lambda a: abs(a) > 1e-3)
lengths = st.floats(0.5, 3.0)


@pytest.fixture
def vertices(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """2,000 vertices scattered over the unit twist region, with the corners and edges included."""
    x = np.concatenate([rng.uniform(0.0, 1.0, 1992), [0.0, 0.0, 1.0, 1.0, 0.5, 0.5, 0.25, 0.75]])
    y = np.concatenate([rng.uniform(-1.0, 1.0, 1992), [-1.0, 1.0, -1.0, 1.0, -1.0, 1.0, 0.0, 0.0]])
    return x, y


def f(alpha: float, beta: float, k: float, x: np.ndarray | float) -> np.ndarray:
    return np.cos(alpha * np.asarray(x) - k * beta)


# --- eqs. (2)–(4) ---------------------------------------------------------------------------------------


@given(alphas, betas, st.integers(-2, 8))
def test_divisions_are_the_intersections_of_eq_4(alpha: float, beta: float, k: int) -> None:
    s, e = tw.divisions(alpha, beta, k)
    assert s == pytest.approx((k + 0.5) * beta / alpha)
    assert e == pytest.approx(PI / alpha + (k - 0.5) * beta / alpha)
    # s_k: f_k meets f_{k+1}; e_k: f_{k−1} meets f_k (the second time), at ±cos(β/2)
    assert f(alpha, beta, k, s) == pytest.approx(f(alpha, beta, k + 1, s), abs=1e-12)
    assert f(alpha, beta, k - 1, e) == pytest.approx(f(alpha, beta, k, e), abs=1e-12)
    assert f(alpha, beta, k, s) == pytest.approx(math.cos(beta / 2), abs=1e-12)
    assert f(alpha, beta, k, e) == pytest.approx(-math.cos(beta / 2), abs=1e-12)
    # the first zero crossing of f_k, π/(2α) + kβ/α, is mid-way between s_k and e_k
    mid = 0.5 * (s + e)
    assert mid == pytest.approx(PI / (2 * alpha) + k * beta / alpha)
    assert f(alpha, beta, k, mid) == pytest.approx(0.0, abs=1e-12)
    assert e - s == pytest.approx((PI - beta) / alpha)


@given(alphas, betas)
def test_s0_is_mid_way_between_the_peaks_of_f0_and_f1(alpha: float, beta: float) -> None:
    s0, _ = tw.divisions(alpha, beta, 0)
    assert s0 == pytest.approx(0.5 * (0.0 + beta / alpha))


def test_divisions_broadcast_over_k() -> None:
    s, e = tw.divisions(2 * PI, PI / 2, np.arange(4).reshape(2, 2))
    assert s.shape == e.shape == (2, 2)


@given(alphas, betas, st.booleans())
def test_front_and_back_mix_exactly_inside_the_divisions(alpha: float, beta: float, closed: bool) -> None:
    p = tw.twist_pattern(alpha, beta, closed=closed)
    assume(not p.identity)  # a closed twist of less than half a turn is flat
    x = np.linspace(0.0, p.length, 2001)
    lower, upper = tw.band_bounds(p, x)
    alive = (upper - lower) > 1e-9
    sides = p.band_sides[:, None]
    mixed = np.asarray((alive & (sides == tw.FRONT)).any(axis=0) & (alive & (sides == tw.BACK)).any(axis=0))
    s, e = tw.divisions(p.alpha, p.beta, np.arange(0, p.last_lens + 1))
    inside = np.asarray(((x[:, None] > s[None, :]) & (x[:, None] < e[None, :])).any(axis=1))
    # away from the ends of the ranges, where a band is a sliver too thin to count
    ends = np.concatenate([s, e])
    far = np.asarray(np.abs(x[:, None] - ends[None, :]) > 1e-4 / p.alpha).all(axis=1)
    assert np.array_equal(mixed[far], inside[far])


def test_first_curve_is_flat_then_follows_f_minus_1() -> None:
    alpha, beta = 2.1 * PI, PI / 2
    x = np.linspace(0.0, 1.0, 1001)
    curves = tw.twist_curves(alpha, beta, x)
    x0 = (PI - beta) / alpha
    assert np.all(curves[0][x <= x0] == -1.0)
    assert np.allclose(curves[0][x > x0], f(alpha, beta, -1, x[x > x0]))
    # the first curve leaves −1 smoothly: f_{−1} has its trough at x0
    assert f(alpha, beta, -1, x0) == pytest.approx(-1.0)
    for k in range(curves.shape[0] - 2):
        assert np.allclose(curves[k + 1], f(alpha, beta, k, x))


def test_last_curve_of_a_closed_twist_is_the_mirror_of_the_first() -> None:
    beta = PI / 2
    alpha = tw.closing_alpha(3, beta)
    p = tw.twist_pattern(alpha, beta, closed=True)
    assert p.last_lens == 3 and p.alpha == pytest.approx(alpha)
    x = np.linspace(0.0, 1.0, 1001)
    curves = tw.twist_curves(alpha, beta, x, closed=True)
    assert curves.shape == (p.n_curves, x.size) == (6, 1001)
    x1 = 4 * beta / alpha
    assert x1 == pytest.approx(1.0 - (PI - beta) / alpha)
    assert np.all(curves[-1][x >= x1] == 1.0)
    assert np.allclose(curves[-1][x < x1], f(alpha, beta, 4, x[x < x1]))
    # the point symmetry (x, y) → (L − x, −y) takes the first curve onto the last
    assert np.allclose(curves[-1], -curves[0][::-1])


@given(st.integers(0, 6), betas)
def test_closed_twist_starts_and_ends_flat(n: int, beta: float) -> None:
    p = tw.twist_pattern(tw.closing_alpha(n, beta), beta, closed=True)
    lower, upper = tw.band_bounds(p, np.array([0.0, 1.0]))
    widths = upper - lower
    assert widths[0, 0] == pytest.approx(2.0) and np.allclose(widths[1:, 0], 0.0)
    assert widths[-1, 1] == pytest.approx(2.0) and np.allclose(widths[:-1, 1], 0.0, atol=1e-12)
    assert p.band_sides[-1] == (n + 1) % 2


@given(st.integers(0, 5), betas, st.floats(0.0, 1.0))
def test_closed_twist_is_point_symmetric(n: int, beta: float, u: float) -> None:
    p = tw.twist_pattern(tw.closing_alpha(n, beta), beta, closed=True)
    lo_a, up_a = tw.band_bounds(p, np.array([u]))
    lo_b, up_b = tw.band_bounds(p, np.array([1.0 - u]))
    assert np.allclose(lo_a[:, 0], -up_b[::-1, 0], atol=1e-9)
    assert np.allclose(up_a[:, 0], -lo_b[::-1, 0], atol=1e-9)


def test_closing_rounds_alpha_to_a_whole_number_of_half_twists() -> None:
    for a_pi, n in [(1.0, 0), (1.6, 1), (2.1, 2), (2.8, 4)]:
        p = tw.twist_pattern(a_pi * PI, PI / 2, closed=True)
        assert p.last_lens == n
        assert p.alpha == pytest.approx(tw.closing_alpha(n, PI / 2))
    # less than half a twist does not close: the strip stays flat
    assert tw.twist_pattern(0.5 * PI, PI / 2, closed=True).identity


def test_alpha_sets_the_number_of_regions() -> None:
    counts = [tw.twist_pattern(a * PI, PI / 2).n_bands for a in (1.0, 1.6, 2.1, 2.8)]
    assert counts == sorted(counts) and counts[0] < counts[-1]
    # an open twist has a band for every lens born before the end: s_j < L
    for a in (1.0, 1.6, 2.1, 2.8):
        p = tw.twist_pattern(a * PI, PI / 2)
        s, _ = tw.divisions(p.alpha, p.beta, np.arange(p.last_lens + 2))
        assert np.all(s[:-1] < 1.0) and s[-1] >= 1.0


# --- bands --------------------------------------------------------------------------------------------


@given(alphas, betas, amounts, lengths, st.booleans())
def test_bands_tile_the_twisted_column(alpha: float, beta: float, amount: float, length: float,
                                       closed: bool) -> None:
    p = tw.twist_pattern(alpha, beta, amount, length=length, closed=closed)
    x = np.linspace(0.0, length, 257)
    lower, upper = tw.band_bounds(p, x)
    bottom, top = tw.envelope(p, x)
    if p.direction < 0:
        lower, upper = lower[::-1], upper[::-1]
    assert np.all(upper - lower >= -1e-12)
    assert np.array_equal(upper[:-1], lower[1:])  # no gaps, no overlaps
    assert np.array_equal(lower[0], bottom) and np.array_equal(upper[-1], top)
    assert np.all(bottom >= -1.0) and np.all(top <= 1.0) and np.all(bottom < top)


@given(alphas, betas, amounts, st.booleans())
def test_sides_alternate_up_the_column(alpha: float, beta: float, amount: float, closed: bool) -> None:
    p = tw.twist_pattern(alpha, beta, amount, closed=closed)
    x = np.linspace(0.0, 1.0, 129)
    lower, upper = tw.band_bounds(p, x)
    for c in range(x.size):
        order = np.argsort(lower[:, c], kind="stable")
        alive = order[(upper[order, c] - lower[order, c]) > 1e-12]
        sides = p.band_sides[alive]
        assert np.all(sides[1:] != sides[:-1])
        # alive bands are consecutive lenses
        assert np.all(np.abs(np.diff(alive)) == 1)


def test_the_twist_starts_flat_on_the_front() -> None:
    p = tw.twist_pattern(2.8 * PI, 0.4 * PI)
    bottom, top = tw.envelope(p, np.array([0.0]))
    assert bottom[0] == -1.0 and top[0] == 1.0
    r = tw.twist_vertices(p, np.zeros(5), np.linspace(-1, 1, 5))
    assert np.all(r.side == tw.FRONT) and np.allclose(r.y, np.linspace(-1, 1, 5))


@given(alphas, betas, amounts, st.booleans())
def test_bands_and_outline_are_continuous_along_x(alpha: float, beta: float, amount: float,
                                                  closed: bool) -> None:
    p = tw.twist_pattern(alpha, beta, amount, closed=closed)
    x = np.linspace(0.0, 1.0, 20001)
    lower, upper = tw.band_bounds(p, x)
    bottom, top = tw.envelope(p, x)
    # every curve has slope at most α: a step of dx moves no bound by more than α·dx
    step = p.alpha * (x[1] - x[0]) * (1 + 1e-6) + 1e-12
    for a in (lower, upper):
        assert np.abs(np.diff(a, axis=-1)).max() <= step
    assert np.abs(np.diff(bottom)).max() <= step and np.abs(np.diff(top)).max() <= step


def test_band_x_ranges_and_polygons() -> None:
    p = tw.twist_pattern(2.1 * PI, PI / 2)
    ranges = tw.band_x_ranges(p)
    s, e = tw.divisions(p.alpha, p.beta, np.arange(-1, p.last_lens + 2))
    assert ranges[0, 0] == 0.0 and ranges[0, 1] == pytest.approx(e[1])  # lens −1 dies at e_0
    assert np.allclose(ranges[1:, 0], s[1:-1])  # lens j is born at s_j
    polys = tw.band_polygons(p, samples=401)
    assert [bp.band for bp in polys] == list(range(p.n_bands))
    assert [bp.side for bp in polys] == [b % 2 for b in range(p.n_bands)]
    area = 0.0
    for bp in polys:
        assert np.all(bp.upper - bp.lower >= -1e-12)
        assert bp.polygon.shape == (2 * 401, 2)
        assert bp.art_rect[1:4:2] == (-1.0, 1.0)
        # pointed where the band is born (and where it dies inside the region)
        if bp.band > 0:
            assert bp.lower[0] == bp.upper[0]
        area += float(np.trapezoid(bp.upper - bp.lower, bp.x))
    # together the polygons cover the twisted outline once
    x = np.linspace(0.0, 1.0, 20001)
    bottom, top = tw.envelope(p, x)
    assert area == pytest.approx(float(np.trapezoid(top - bottom, x)), rel=1e-4)


def test_physical_limit_is_a_twisted_ribbon() -> None:
    """As β → π each lens is the projection [−|cos θ|, |cos θ|] of a ribbon twisted by θ = αx, showing
    the whole width y = v·cos θ, front where cos θ > 0."""
    alpha, beta = 2.0 * PI, PI - 1e-7
    p = tw.twist_pattern(alpha, beta)
    x = np.linspace(0.0, 1.0, 997)
    bottom, top = tw.envelope(p, x)
    c = np.cos(alpha * x)
    assert np.allclose(top, np.abs(c), atol=1e-6) and np.allclose(bottom, -np.abs(c), atol=1e-6)
    v = np.linspace(-0.9, 0.9, 7)
    X, V = np.meshgrid(x, v)
    r = tw.twist(X.ravel(), V.ravel(), alpha, beta)
    keep = np.abs(np.cos(alpha * X.ravel())) > 1e-3
    cos_t = np.cos(alpha * X.ravel())[keep]
    assert np.allclose(r.y[keep], r.texture_y[keep] * cos_t, atol=1e-5)
    assert np.all(r.side[keep] == np.where(cos_t > 0, tw.FRONT, tw.BACK))


# --- vertices -----------------------------------------------------------------------------------------


@given(st.lists(st.tuples(st.floats(0.0, 1.0), st.floats(-1.0, 1.0)), min_size=1, max_size=50),
       alphas, betas, st.booleans())
def test_amount_zero_is_the_identity(points: list[tuple[float, float]], alpha: float, beta: float,
                                     closed: bool) -> None:
    x, y = np.array(points).T
    across = np.stack([np.ones_like(x), 3 * np.ones_like(x)], axis=1)
    r = tw.twist(x, y, alpha, beta, 0.0, closed=closed, across_px=across)
    assert np.array_equal(r.y, y) and np.array_equal(r.texture_y, y)
    assert np.all(r.side == tw.FRONT) and np.all(r.band == 0)
    assert np.all(r.shading == 1.0)
    assert r.offset_px is not None and np.all(r.offset_px == 0.0)


@given(alphas, betas, amounts, st.booleans())
def test_vertices_stay_in_the_strip_between_their_bounds(alpha: float, beta: float, amount: float,
                                                         closed: bool) -> None:
    rng = np.random.default_rng(7)
    x, y = rng.uniform(0, 1, 300), rng.uniform(-1, 1, 300)
    r = tw.twist(x, y, alpha, beta, amount, closed=closed)
    assert np.all(np.abs(r.y) <= 1.0)
    assert np.all(r.lower - 1e-12 <= r.y) and np.all(r.y <= r.upper + 1e-12)
    assert np.all((r.texture_y >= -1.0) & (r.texture_y <= 1.0))
    assert np.all((r.shading > 0.0) & (r.shading <= 1.0))
    assert np.array_equal(r.side, r.pattern.band_sides[r.band])
    # the bounds are those of the vertex's band
    lower, upper = tw.band_bounds(r.pattern, x)
    assert np.allclose(r.lower, lower[r.band, np.arange(300)])
    assert np.allclose(r.upper, upper[r.band, np.arange(300)])


def test_vertices_keep_their_order_and_fill_the_twisted_column() -> None:
    p = tw.twist_pattern(2.1 * PI, PI / 2)
    y = np.linspace(-1, 1, 11)
    for xv in np.linspace(0, 1, 23):
        r = tw.twist_vertices(p, np.full(11, xv), y)
        bottom, top = tw.envelope(p, np.array([xv]))
        assert np.all(np.diff(r.y) > 0)
        assert r.y[0] == pytest.approx(bottom[0]) and r.y[-1] == pytest.approx(top[0])


@given(alphas, betas, amounts, st.booleans())
def test_twisted_y_is_continuous_in_x_and_y(alpha: float, beta: float, amount: float, closed: bool) -> None:
    p = tw.twist_pattern(alpha, beta, amount, closed=closed)
    n = 4001
    for yv in (-1.0, -0.37, 0.0, 0.81, 1.0):
        r = tw.twist_vertices(p, np.linspace(0, 1, n), np.full(n, yv))
        assert np.abs(np.diff(r.y)).max() <= p.alpha / (n - 1) * 1.0001 + 1e-12
    for xv in (0.0, 0.13, 0.5, 0.77, 1.0):
        r = tw.twist_vertices(p, np.full(n, xv), np.linspace(-1, 1, n))
        assert np.abs(np.diff(r.y)).max() <= 2.0 / (n - 1) * 1.0001 + 1e-12


@given(alphas, betas, amounts)
def test_texture_is_continuous_within_a_band(alpha: float, beta: float, amount: float) -> None:
    p = tw.twist_pattern(alpha, beta, amount)
    n = 801
    X, Y = np.meshgrid(np.linspace(0, 1, n), np.linspace(-1, 1, 101))
    r = tw.twist_vertices(p, X.ravel(), Y.ravel())
    t = r.texture_y.reshape(X.shape)
    band = r.band.reshape(X.shape)
    w = (r.upper - r.lower).reshape(X.shape)
    w_min = np.minimum(w[:, 1:], w[:, :-1])
    same = (band[:, 1:] == band[:, :-1]) & (w_min > 0.05)
    # t = 2λ − 1 with λ = (y − lower)/w, and y, lower, upper all move at most α·dx: so a step dx moves
    # the texture at most 8α·dx/w within a band — no jumps
    bound = 8.0 * p.alpha * (1.0 / (n - 1)) / w_min
    assert np.all(np.abs(np.diff(t, axis=1))[same] <= bound[same] + 1e-9)


@given(st.floats(0.05, 1.0), st.floats(-0.99, 0.99), st.floats(0.0, 1.0))
def test_amount_animates_continuously(amount: float, yv: float, xv: float) -> None:
    y1 = tw.twist(np.array([xv]), np.array([yv]), 2.1 * PI, PI / 2, amount).y[0]
    y2 = tw.twist(np.array([xv]), np.array([yv]), 2.1 * PI, PI / 2, amount + 1e-6).y[0]
    assert abs(y2 - y1) < 1e-4


def test_small_amounts_approach_the_identity(vertices: tuple[np.ndarray, np.ndarray]) -> None:
    x, y = vertices
    r = tw.twist(x, y, 2.8 * PI, PI / 2, 1e-5)
    assert np.allclose(r.y, y, atol=1e-6) and np.allclose(r.texture_y, y, atol=1e-6)
    assert np.all(r.side == tw.FRONT) and np.allclose(r.shading, 1.0, atol=1e-3)


@given(alphas, betas, st.floats(0.01, 1.5), st.booleans())
def test_negative_amount_is_the_mirror_image(alpha: float, beta: float, amount: float, closed: bool) -> None:
    rng = np.random.default_rng(11)
    x, y = rng.uniform(0, 1, 200), rng.uniform(-1, 1, 200)
    a = tw.twist(x, y, alpha, beta, amount, closed=closed)
    b = tw.twist(x, -y, alpha, beta, -amount, closed=closed)
    assert np.allclose(b.y, -a.y) and np.allclose(b.texture_y, -a.texture_y)
    assert np.array_equal(a.side, b.side) and np.array_equal(a.band, b.band)
    assert np.allclose(a.shading, b.shading)


def test_back_bands_are_mirrored() -> None:
    p = tw.twist_pattern(2.1 * PI, PI / 2)
    xs = np.array([0.6])
    lower, upper = tw.band_bounds(p, xs)
    for b in range(p.n_bands):
        if upper[b, 0] - lower[b, 0] < 0.1:
            continue
        y_lo, _ = tw.art_to_twisted(p, b, xs, np.array([-1.0]))
        y_hi, _ = tw.art_to_twisted(p, b, xs, np.array([1.0]))
        if p.band_sides[b] == tw.FRONT:
            assert (y_lo[0], y_hi[0]) == pytest.approx((lower[b, 0], upper[b, 0]))
        else:
            assert (y_lo[0], y_hi[0]) == pytest.approx((upper[b, 0], lower[b, 0]))


@given(alphas, betas, amounts, st.booleans())
def test_art_and_picture_maps_agree_with_the_vertices(alpha: float, beta: float, amount: float,
                                                      closed: bool) -> None:
    rng = np.random.default_rng(5)
    x, y = rng.uniform(0, 1, 300), rng.uniform(-1, 1, 300)
    r = tw.twist(x, y, alpha, beta, amount, closed=closed)
    # a point of art at texture t in the vertex's band lands where the vertex went
    y_art, inside = tw.art_to_twisted(r.pattern, r.band, x, r.texture_y)
    wide = (r.upper - r.lower) > 1e-6
    assert np.all(inside[wide])
    assert np.allclose(y_art[wide], r.y[wide], atol=1e-9)
    band, t = tw.twisted_to_art(r.pattern, x, r.y)
    assert np.array_equal(band[wide], r.band[wide])
    assert np.allclose(t[wide], r.texture_y[wide], atol=1e-6)


def test_points_outside_the_twisted_outline_show_nothing() -> None:
    p = tw.twist_pattern(2.1 * PI, PI / 2)
    s1, _ = tw.divisions(p.alpha, p.beta, 1)
    band, t = tw.twisted_to_art(p, np.array([s1, s1]), np.array([0.99, 0.0]))
    assert band[0] == -1 and math.isnan(t[0])
    assert band[1] >= 0 and not math.isnan(t[1])


def test_shading_is_bright_in_the_middle_of_a_band_and_darker_at_its_curves() -> None:
    p = tw.twist_pattern(2.1 * PI, PI / 2)
    xs = np.full(3, 0.5)
    lower, upper = tw.band_bounds(p, xs[:1])
    b = int(np.argmax(upper[:, 0] - lower[:, 0]))
    lo, up = lower[b, 0], upper[b, 0]
    ys = np.array([lo + 1e-9, 0.5 * (lo + up), up - 1e-9])
    sh = tw.shade(p, xs, ys)
    assert sh[1] == pytest.approx(1.0)
    assert sh[0] < sh[1] and sh[2] < sh[1]
    assert sh[0] == pytest.approx(tw.SHADING_FLOOR + (1 - tw.SHADING_FLOOR) * (up - lo) / 2, rel=1e-6)
    assert tw.shade_factor(0.0, 2.0) == 1.0 and tw.shade_factor(1.0, 0.0) == pytest.approx(tw.SHADING_FLOOR)


def test_across_px_scales_the_twist_into_the_shape(vertices: tuple[np.ndarray, np.ndarray]) -> None:
    x, y = vertices
    width = 40.0 + 60.0 * x  # a tapering shape: the twist follows its width
    r1 = tw.twist(x, y, 2.1 * PI, PI / 2, across_px=width)
    assert r1.offset_px is not None
    assert np.allclose(r1.offset_px, 0.5 * (r1.y - y) * width)
    vec = np.stack([0.2 * width, width], axis=1)
    r2 = tw.twist(x, y, 2.1 * PI, PI / 2, across_px=vec)
    assert r2.offset_px is not None and r2.offset_px.shape == (x.size, 2)
    assert np.allclose(r2.offset_px, 0.5 * (r2.y - y)[:, None] * vec)
    # vertices on the y = ±1 edges stay on the twisted outline: at x = 0 they do not move
    assert np.all(r1.offset_px[(x == 0.0)] == 0.0)


def test_results_are_read_only(vertices: tuple[np.ndarray, np.ndarray]) -> None:
    r = tw.twist(*vertices, 2.1 * PI, PI / 2)
    with pytest.raises(ValueError):
        r.y[0] = 0.0


def test_narrow_beta_and_many_curves() -> None:
    r = tw.twist(np.linspace(0, 1, 500), np.linspace(-1, 1, 500), 6 * PI, 0.05 * PI)
    assert r.pattern.n_curves > 100
    assert np.all(np.abs(r.y) <= 1.0)


# --- errors -------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"beta": 0.0}, "beta"),
        ({"beta": PI}, "beta"),
        ({"beta": -1.0}, "beta"),
        ({"beta": math.nan}, "beta"),
        ({"alpha": 0.0}, "alpha"),
        ({"alpha": -PI}, "alpha"),
        ({"alpha": math.inf}, "alpha"),
        ({"amount": math.nan}, "amount"),
        ({"length": 0.0}, "length"),
        ({"alpha": 1e6}, "curves"),
    ],
)
def test_bad_parameters_raise_sheet_error(kwargs: dict[str, float], message: str) -> None:
    args = {"alpha": 2 * PI, "beta": PI / 2, "amount": 1.0, "length": 1.0} | kwargs
    with pytest.raises(SheetError, match=message):
        tw.twist(np.zeros(3), np.zeros(3), args["alpha"], args["beta"], args["amount"], length=args["length"])


def test_bad_vertices_raise_sheet_error() -> None:
    with pytest.raises(SheetError, match=r"vertex 1 has y = 1\.5"):
        tw.twist(np.zeros(3), np.array([0.0, 1.5, 0.0]), 2 * PI, PI / 2)
    with pytest.raises(SheetError, match="twist region"):
        tw.twist(np.array([0.0, 1.2]), np.zeros(2), 2 * PI, PI / 2)
    with pytest.raises(SheetError, match="not finite"):
        tw.twist(np.array([0.0, math.nan]), np.zeros(2), 2 * PI, PI / 2)
    with pytest.raises(SheetError, match="same length"):
        tw.twist(np.zeros(3), np.zeros(2), 2 * PI, PI / 2)
    with pytest.raises(SheetError, match="across_px"):
        tw.twist(np.zeros(3), np.zeros(3), 2 * PI, PI / 2, across_px=np.zeros(2))
    # rounding from the parameterisation is tolerated and clipped
    r = tw.twist(np.array([-1e-9, 1 + 1e-9]), np.array([1 + 1e-9, -1 - 1e-9]), 2 * PI, PI / 2)
    assert np.all(np.abs(r.y) <= 1.0)


def test_bad_requests_raise_sheet_error() -> None:
    p = tw.twist_pattern(2 * PI, PI / 2)
    with pytest.raises(SheetError, match="band 9"):
        tw.art_to_twisted(p, 9, np.zeros(1), np.zeros(1))
    with pytest.raises(SheetError, match="samples"):
        tw.band_polygons(p, samples=1)
    with pytest.raises(SheetError, match="n >= 0"):
        tw.closing_alpha(-1, PI / 2)
    with pytest.raises(SheetError, match="shading floor"):
        tw.twist(np.zeros(1), np.zeros(1), 2 * PI, PI / 2, shading_floor=1.5)


def test_identity_still_checks_its_input_and_takes_no_vertices() -> None:
    with pytest.raises(SheetError, match="twist region"):
        tw.twist(np.array([2.0]), np.zeros(1), 2 * PI, PI / 2, 0.0)
    r = tw.twist(np.zeros(0), np.zeros(0), 2 * PI, PI / 2)
    assert r.y.shape == r.band.shape == (0,)
