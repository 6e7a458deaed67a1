"""Twisting (Yeh et al. §4.2): cosine boundary curves, front/back bands, and the twisted strip.

Everything here works in a normalised *twist frame*: ``x`` runs along the twist, from 0 where the twist
starts to ``length``; ``y`` runs across the strip, from −1 on one user-sketched boundary to +1 on the other.
For non-rectangular shapes the caller computes ``y`` from the parameterisation (the harmonic map of §4.1,
``v`` mapped to [−1, 1]) and passes each vertex's cross-section in pixels (``across_px``) so that the
twist is scaled back into the shape's own width.

How this module reads the paper
-------------------------------
**Curves.** Eq. (2) gives the family ``f_k = cos(αx − kβ)``, 0 < β < π. Neighbours ``f_j`` and
``f_{j+1}`` cross at ``s_j = (j + ½)β/α`` (height ``cos(β/2)``) and again half a period later at
``e_{j+1} = π/α + (j + ½)β/α`` (height ``−cos(β/2)``); in between ``f_{j+1} > f_j``. We call that region,
bounded below by ``f_j`` and above by ``f_{j+1}``, the *lens* ``j``: one half-twist of the ribbon.
Consecutive lenses share a curve, so at any x the lenses alive there are stacked without gaps, and
their sides alternate (lens −1 is the front, lens 0 the back, …).

**Divisions, eq. (4).** ``[s_k, e_k]`` starts where lens k is born (``f_k`` meets ``f_{k+1}``) and ends
where lens k−1 dies (``f_{k−1}`` meets ``f_k`` for the second time), so it is exactly where lens k−1
(below ``f_k``, one side) and lens k (above ``f_k``, the other side) are both visible: front and back
mixed, with ``f_k`` — falling from ``cos(β/2)`` to ``−cos(β/2)`` and crossing zero at
``π/(2α) + kβ/α``, the middle of the range — as the line between them. Outside these ranges a single
lens, hence a single side, is visible. Both stated facts hold: ``s_0 = β/(2α)`` is mid-way between the
peaks of ``f_0`` (x = 0) and ``f_1`` (x = β/α), and ``(s_k + e_k)/2`` is the zero crossing of ``f_k``.

**First and last curves, eq. (3).** The twist starts flat and on the front: the first curve is −1 up
to ``x0 = (π − β)/α``, where ``f_{−1}`` touches −1, and ``f_{−1}`` after it, so lens −1 fills the whole
strip at x = 0 (where ``f_0 = 1``) and no lens older than it exists. A *closed* twist ends the same way
by the point symmetry (x, y) → (L − x, −y), which maps ``f_k`` onto ``f_{n−k}`` when
``αL = π + nβ``: the last curve is ``f_e = f_{n+1}`` for ``x < x1 = (n + 1)β/α = L − x0`` and +1 after
(``x1`` is where ``f_{n+1}`` peaks), and ``f_n`` reaches −1 exactly at ``x = L``, so lens n fills the
strip there. ``K = n + 3`` curves: ``f_s, f_0, …, f_n, f_e``; ``n + 2`` bands, sides alternating, so
α (with β fixed at π/2, as the paper does in practice) sets the number of front/back regions.

**Why lenses look like a twisted ribbon.** A ribbon of width 2 twisted about its axis by ``θ = αx``
projects to ``[−|cos θ|, |cos θ|]`` and shows the front where ``cos θ > 0``. That is the limit β → π of
the family: then ``f_{j+1} = −f_j`` and every lens is exactly one half-twist of the ribbon, pinching to
nothing where the ribbon is edge-on. For β < π neighbouring half-twists overlap by ``(π − β)/α`` (the
mixed ranges), so one half-twist fades into the next along the line ``f_k``, and the outline pinches
only to ``±cos(β/2)`` between them: β is the paper's "tightening factor". The twisted *shape* is
therefore the union of the lenses — between the lower and upper envelopes of the curves — and the
mesh is deformed into it ("deform the original mesh to these twisted boundaries").

**Texture.** Each lens shows the *whole width* of the strip at its x, squeezed linearly between its
two bounding curves, and mirrored on the back: the texture coordinate across the strip is the material
coordinate ``v`` of the limit ``y = v cos θ``, which runs from −1 at the lower curve to +1 at the upper
one on the front and the other way round on the back. The bounding curves carry the ribbon's edges
(in the limit ``f_0`` is the edge v = +1 and ``f_1`` the edge v = −1), which is what "interpolating
between the texture coordinates of its two bounding positions" needs. We rejected giving each lens only
a part of the width: the paper defines no texture coordinates inside the strip for the curves, and a
share of the width that changes with the number of lenses at x would jump where a lens is born. The
consequence, by design: inside a mixed range the same strip of art is seen twice, once on the front in
one lens and once on the back in the other, so a renderer draws band by band (`band_polygons`,
`art_to_twisted`).

**Vertices.** A vertex at (x, y) is moved into the twisted shape by interpolating between the bottom and
top of the column of lenses at its x (its ``y`` is a fraction of the strip, and keeps being one); the
two curves that then bound it give its band, its side and, by interpolating between their texture
coordinates, its texture coordinate. A triangle whose vertices lie in different bands straddles a
front/back line and has to be cut along the curve between them.

**Amount.** ``amount`` scales the phase rate: the twist at amount a uses ``|a|·α``. Every curve, lens and
envelope moves continuously with it, and a new lens enters at ``x = L`` as a point, so animating the
amount twists a ribbon up smoothly; ``amount = 0`` is exactly the identity and a negative amount is the
mirror image across the strip (y → −y): the other edge leads, i.e. the other sense of rotation of the
paper's drag. By default the twist is *open* at ``x = L``: the far end of the ribbon turns with the
twist, as the free end of a ribbon or a lock of hair does, which is what keeps the animation smooth.
``closed=True`` gives the paper's closed twist instead: α is rounded to the nearest value
``(π + nβ)/L`` that ends flat at L, so the number of half-twists is a whole number and changing the
amount makes half-twists appear whole (a closed end has a single side, and its side cannot change
continuously).

**Shading.** The paper bumps each vertex's normal by its distance to the nearest bounding curve. Here
the normal tilts by ``τ = τ_max · |2λ − 1|`` where λ ∈ [0, 1] is the position across the band, and
``τ_max = arccos(w / 2)`` for a band of width w: the tilt of a flat ribbon that would look that narrow.
The shading is ``floor + (1 − floor)·cos τ`` (Lambert, light from the viewer): 1 in the middle of a band,
darker towards its bounding curves, darker still in a narrow band, and 1 everywhere in an untwisted strip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from twofold.errors import SheetError

FRONT = 0
BACK = 1
#: how far outside [−1, 1] (across) or [0, length] (along, as a fraction of length) input may stray
#: before it is an error rather than rounding from the parameterisation
TOLERANCE = 1e-6
#: more curves than this means a twist too tight to draw (α·length/β too large, or β too small)
MAX_CURVES = 4096
#: the darkest a band's edge gets, by default
SHADING_FLOOR = 0.35

_HALF_PI = 0.5 * math.pi


_Array = TypeVar("_Array", bound="np.ndarray[Any, Any]")


def _readonly(a: _Array) -> _Array:
    a.setflags(write=False)
    return a


def _finite(name: str, value: float) -> float:
    v = float(value)
    if not math.isfinite(v):
        raise SheetError(f"twist: {name} = {value!r}, expected a finite number")
    return v


def _check_alpha_beta(alpha: float, beta: float) -> tuple[float, float]:
    a = _finite("alpha", alpha)
    b = _finite("beta", beta)
    if a <= 0.0:
        raise SheetError(f"twist: alpha = {a!r} rad per unit x, expected a frequency > 0")
    if not 0.0 < b < math.pi:
        raise SheetError(
            f"twist: beta = {b!r} rad ({math.degrees(b):.6g}°), expected a phase strictly between 0 and π"
        )
    return a, b


@dataclass(frozen=True)
class TwistPattern:
    """The curves and bands of one twist, resolved from (α, β, amount, length, closed).

    ``alpha`` is the phase rate actually used (rad per unit x): ``|amount|·α``, rounded to a closing value
    when ``closed``; 0 for the identity. Lenses are numbered ``−1 … last_lens``; band ``b`` is lens
    ``b − 1`` and lies between curves ``b`` and ``b + 1`` of `twist_curves`. ``last_lens`` is n with
    ``αL = π + nβ`` for a closed twist, and the newest lens born before the end (``s_m < L``) for an open
    one. ``direction`` is −1 for a negative amount: the pattern mirrored across the strip.
    """

    alpha: float
    beta: float
    length: float
    last_lens: int
    closed: bool
    direction: int

    @property
    def identity(self) -> bool:
        return self.alpha == 0.0

    @property
    def n_bands(self) -> int:
        return self.last_lens + 2

    @property
    def n_curves(self) -> int:
        return self.last_lens + 3

    @property
    def band_sides(self) -> NDArray[np.int8]:
        """(B,) int8: `FRONT` or `BACK` per band; they alternate, band 0 is the front."""
        return (np.arange(self.n_bands) % 2).astype(np.int8)

    @property
    def x0(self) -> float:
        """Where the first curve leaves −1 (``(π − β)/α``); infinite for the identity."""
        return math.inf if self.identity else (math.pi - self.beta) / self.alpha

    @property
    def x1(self) -> float:
        """Where the last curve of a closed twist reaches +1 (``(n + 1)β/α``); infinite when open."""
        if not self.closed or self.identity:
            return math.inf
        return (self.last_lens + 1) * self.beta / self.alpha


def closing_alpha(n: int, beta: float, length: float = 1.0) -> float:
    """The α whose twist closes flat at ``length`` with lenses −1 … n (n + 1 half-twists): (π + nβ)/L."""
    _check_alpha_beta(1.0, beta)
    if n < 0:
        raise SheetError(f"twist: a closed twist needs n >= 0 (at least one half-twist), got n = {n}")
    return (math.pi + n * beta) / _check_length(length)


def _check_length(length: float) -> float:
    L = _finite("length", length)
    if L <= 0.0:
        raise SheetError(f"twist: length = {L!r}, expected the length of the twist region > 0")
    return L


def twist_pattern(
    alpha: float, beta: float, amount: float = 1.0, *, length: float = 1.0, closed: bool = False
) -> TwistPattern:
    """Resolve a twist: how many curves and bands, and the phase rate used.

    Parameters
    ----------
    alpha : float
        Frequency of the curves, rad per unit x, > 0. With ``length`` 1, α = π is one half-twist.
    beta : float
        Phase between neighbouring curves, in (0, π); the paper uses π/2.
    amount : float
        Scales the phase rate; 0 is the identity, negative twists the other way.
    length : float
        Length of the twist region along x.
    closed : bool
        End flat at ``length`` (the paper's last curve) instead of open; rounds α, see the module notes.
    """
    a, b = _check_alpha_beta(alpha, beta)
    L = _check_length(length)
    amt = _finite("amount", amount)
    direction = -1 if amt < 0 else 1
    rate = abs(amt) * a
    if rate == 0.0:
        return TwistPattern(0.0, b, L, -1, bool(closed), 1)
    phase_end = rate * L
    if closed:
        n = round((phase_end - math.pi) / b)
        if n < 0:
            # not even one half-twist fits: the closed twist of this amount is the flat strip
            return TwistPattern(0.0, b, L, -1, True, 1)
        rate = (math.pi + n * b) / L
        last = n
    else:
        # the last lens born before the end: s_j = (j + ½)β/α < L
        last = math.ceil(phase_end / b - 0.5) - 1
    if last + 3 > MAX_CURVES:
        raise SheetError(
            f"twist: α·length = {phase_end:.6g} rad with β = {b:.6g} needs {last + 3} curves, "
            f"more than {MAX_CURVES}; twist less or raise β"
        )
    return TwistPattern(rate, b, L, max(last, -1), bool(closed), direction)


def divisions(alpha: float, beta: float, k: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Eq. (4): ``s_k = (k + ½)β/α`` and ``e_k = π/α + (k − ½)β/α``, the mixed range of curve k.

    ``k`` : any shape of integers; ``s_k, e_k`` have its shape. In ``[s_k, e_k]`` lens k−1 (below
    ``f_k``) and lens k (above) are both visible, front and back mixed; ``e_k − s_k = (π − β)/α``.
    """
    a, b = _check_alpha_beta(alpha, beta)
    kk = np.asarray(k, dtype=np.float64)
    if not np.all(np.isfinite(kk)):
        raise SheetError("twist: divisions need finite curve indices k")
    return (kk + 0.5) * b / a, (math.pi + (kk - 0.5) * b) / a


def _curve(p: TwistPattern, i: NDArray[np.int64], phi: NDArray[np.float64]) -> NDArray[np.float64]:
    """Curve ``i`` (−1 … last_lens + 1) at phase ``phi = αx``, with the special first and last curves."""
    v = np.cos(phi - i * p.beta)
    # first curve: flat at −1 until f_{−1} reaches its trough, so the twist starts flat on the front
    v = np.where((i == -1) & (phi <= math.pi - p.beta), -1.0, v)
    if p.closed:
        # last curve: the point-symmetric image of the first, flat at +1 from the peak of f_{n+1}
        v = np.where((i == p.last_lens + 1) & (phi >= i * p.beta), 1.0, v)
    return v


def _alive(p: TwistPattern, phi: NDArray[np.float64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Lowest and highest lens alive at phase ``phi``: lens j lives on ``s_j < x < e_{j+1}``."""
    hi = np.ceil(phi / p.beta - 0.5).astype(np.int64) - 1
    lo = np.floor((phi - math.pi) / p.beta - 0.5).astype(np.int64) + 1
    hi = np.clip(hi, -1, p.last_lens)
    lo = np.clip(lo, -1, p.last_lens)
    return lo, np.maximum(hi, lo)


def _phase(p: TwistPattern, x: ArrayLike, what: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    xs = np.asarray(x, dtype=np.float64)
    if not np.all(np.isfinite(xs)):
        raise SheetError(f"twist: {what} has a coordinate x that is not finite")
    tol = TOLERANCE * p.length
    if xs.size and (xs.min() < -tol or xs.max() > p.length + tol):
        raise SheetError(
            f"twist: {what} has x in [{xs.min():.6g}, {xs.max():.6g}], expected the twist region "
            f"[0, {p.length:.6g}]"
        )
    xs = np.clip(xs, 0.0, p.length)
    return xs, p.alpha * xs


def twist_curves(
    alpha: float, beta: float, x: ArrayLike, *, length: float = 1.0, closed: bool = False
) -> NDArray[np.float64]:
    """The paper's curves at full amount: (K, M) for ``x`` (M,) in [0, length], rows
    ``f_s, f_0, …, f_{last}, top``; ``K = last + 3`` (see `twist_pattern` for ``last``).

    Row 0 is the first curve of eq. (3); the last row is ``f_e`` for a closed twist and ``f_{m+1}`` (the
    top of the newest lens) for an open one. These are the raw curves: a curve only bounds a band where
    that band is alive; `band_bounds` gives the ordered, gap-free bounds.
    """
    p = twist_pattern(alpha, beta, 1.0, length=length, closed=closed)
    return pattern_curves(p, x)


def pattern_curves(p: TwistPattern, x: ArrayLike) -> NDArray[np.float64]:
    """`twist_curves` for a resolved pattern (any amount, before the mirror of a negative one): (K, M)."""
    _, phi = _phase(p, x, "the curve samples")
    i = np.arange(-1, p.last_lens + 2, dtype=np.int64)[:, None]
    return _curve(p, i, phi.reshape(1, -1))


def _stack(
    p: TwistPattern, phi: NDArray[np.float64]
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]]:
    lo, hi = _alive(p, phi)
    return lo, hi, _curve(p, lo, phi), _curve(p, hi + 1, phi)


def band_bounds(p: TwistPattern, x: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Lower and upper bound of every band at ``x`` (M,): two (B, M) arrays, in the twisted picture.

    Alive bands lie between their two curves; a band not alive at x has zero width at the bottom of the
    column (it has died there) or the top (not born yet), so the bands, in index order (reversed for a
    negative amount), tile the twisted column ``envelope(p, x)`` without gaps or overlaps.
    """
    _, phi = _phase(p, x, "the band samples")
    phi = phi.reshape(-1)
    lo, hi, bottom, top = _stack(p, phi)
    j = np.arange(-1, p.last_lens + 1, dtype=np.int64)[:, None]
    lower = _curve(p, j, phi[None, :])
    upper = _curve(p, j + 1, phi[None, :])
    dead = j < lo[None, :]
    unborn = j > hi[None, :]
    lower = np.where(dead, bottom, np.where(unborn, top, lower))
    upper = np.where(dead, bottom, np.where(unborn, top, upper))
    if p.direction < 0:
        return -upper, -lower
    return lower, upper


def envelope(p: TwistPattern, x: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The twisted outline at ``x`` (M,): bottom and top of the column of bands, each (M,), in [−1, 1]."""
    _, phi = _phase(p, x, "the outline samples")
    _, _, bottom, top = _stack(p, phi.reshape(-1))
    if p.direction < 0:
        return -top, -bottom
    return bottom, top


def band_x_ranges(p: TwistPattern) -> NDArray[np.float64]:
    """(B, 2): the x-interval in which each band is alive (clipped to the twist region)."""
    if p.identity:
        return np.array([[0.0, p.length]])
    j = np.arange(-1, p.last_lens + 1, dtype=np.float64)
    start = np.where(j < 0, 0.0, (j + 0.5) * p.beta / p.alpha)
    end = (math.pi + (j + 0.5) * p.beta) / p.alpha
    if p.closed:
        end[-1] = p.length
    return np.stack([np.clip(start, 0.0, p.length), np.clip(end, 0.0, p.length)], axis=1)


def _locate(
    p: TwistPattern, phi: NDArray[np.float64], yt: NDArray[np.float64], lo: NDArray[np.int64],
    hi: NDArray[np.int64],
) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]]:
    """Lens of each point (+ frame) in its column of alive lenses, and that lens's two bounds."""
    # at most ceil(π/β) lenses are alive at once: a fixed-width window above the lowest one
    width = max(1, math.ceil(math.pi / p.beta))
    offsets = np.arange(1, width + 1, dtype=np.int64)[None, :]
    idx = lo[:, None] + offsets
    inner = _curve(p, idx, phi[:, None])
    below = (idx <= hi[:, None]) & (inner <= yt[:, None])
    j = lo + below.sum(axis=1)
    return j, _curve(p, j, phi), _curve(p, j + 1, phi)


def _fraction(y: NDArray[np.float64], lower: NDArray[np.float64], upper: NDArray[np.float64]) -> NDArray[np.float64]:
    w = upper - lower
    safe = w > 1e-15
    lam = np.where(safe, (y - lower) / np.where(safe, w, 1.0), 0.5)
    return np.clip(lam, 0.0, 1.0)


def shade_factor(
    lam: ArrayLike, band_width: ArrayLike, floor: float = SHADING_FLOOR
) -> NDArray[np.float64]:
    """The bump shading: ``floor + (1 − floor)·cos(arccos(w/2)·|2λ − 1|)``, any shape.

    ``lam`` is the position across the band (0 at its lower curve, 1 at its upper), ``band_width`` its
    width in the normalised frame (2 for the whole strip).
    """
    f = _finite("shading floor", floor)
    if not 0.0 <= f <= 1.0:
        raise SheetError(f"twist: shading floor = {f!r}, expected a value in [0, 1]")
    lam_ = np.asarray(lam, dtype=np.float64)
    tau_max = np.arccos(np.clip(0.5 * np.asarray(band_width, dtype=np.float64), 0.0, 1.0))
    return f + (1.0 - f) * np.cos(tau_max * np.abs(2.0 * lam_ - 1.0))


@dataclass(frozen=True, eq=False)
class TwistResult:
    """The twist of N vertices, arrays read-only.

    y : (N,) float
        Twisted across coordinate in [−1, 1] (normalised frame).
    band : (N,) int64
        Band of each vertex (0 … B − 1); band b lies between curves b and b + 1.
    side : (N,) int8
        `FRONT` or `BACK`: the side its band shows.
    texture_y : (N,) float
        Texture (material) coordinate across the strip in [−1, 1]: where in the art, front or back, the
        vertex samples. The same coordinate on both faces; the caller maps it into the back art.
    shading : (N,) float
        Bump shading in (0, 1].
    lower, upper : (N,) float
        The two bounding positions (bounds of the vertex's band at its x), ``lower <= y <= upper``.
    offset_px : (N,) or (N, D) float, or None
        ``(y − y_original)/2 · across_px``: add it to the vertex's pixel position.
    """

    pattern: TwistPattern
    y: NDArray[np.float64]
    band: NDArray[np.int64]
    side: NDArray[np.int8]
    texture_y: NDArray[np.float64]
    shading: NDArray[np.float64]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    offset_px: NDArray[np.float64] | None = None

    @property
    def band_sides(self) -> NDArray[np.int8]:
        return self.pattern.band_sides


def _vertex_arrays(
    x: ArrayLike, y: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    xs = np.asarray(x, dtype=np.float64)
    ys = np.asarray(y, dtype=np.float64)
    if xs.ndim != 1 or xs.shape != ys.shape:
        raise SheetError(
            f"twist: x and y must be two 1-D arrays of the same length, got shapes {xs.shape} and {ys.shape}"
        )
    if not np.all(np.isfinite(ys)):
        raise SheetError("twist: a vertex has a coordinate y that is not finite")
    if ys.size and (ys.min() < -1.0 - TOLERANCE or ys.max() > 1.0 + TOLERANCE):
        bad = int(np.argmax((ys < -1.0 - TOLERANCE) | (ys > 1.0 + TOLERANCE)))
        raise SheetError(
            f"twist: vertex {bad} has y = {ys[bad]:.9g}, expected the normalised across coordinate in [−1, 1]"
        )
    return xs, np.clip(ys, -1.0, 1.0)


def twist_vertices(
    p: TwistPattern,
    x: ArrayLike,
    y: ArrayLike,
    *,
    across_px: ArrayLike | None = None,
    shading_floor: float = SHADING_FLOOR,
) -> TwistResult:
    """Twist vertices with a resolved pattern; see `twist`."""
    xs, ys = _vertex_arrays(x, y)
    across = None
    if across_px is not None:
        across = np.asarray(across_px, dtype=np.float64)
        if across.shape[:1] != xs.shape or across.ndim > 2:
            raise SheetError(
                f"twist: across_px must be (N,) or (N, D) for N = {xs.shape[0]} vertices, got {across.shape}"
            )
        if not np.all(np.isfinite(across)):
            raise SheetError("twist: across_px has a value that is not finite")
    n = xs.shape[0]
    _, phi = _phase(p, xs, "a vertex")
    if p.identity:
        y_new = ys.copy()
        band = np.zeros(n, dtype=np.int64)
        side = np.zeros(n, dtype=np.int8)
        texture = ys.copy()
        shading = shade_factor(np.full(n, 0.5), np.full(n, 2.0), shading_floor)
        lower, upper = np.full(n, -1.0), np.full(n, 1.0)
    else:
        # a negative twist is the positive one mirrored across the strip: y → −y, texture → −texture
        y_in = ys if p.direction > 0 else -ys
        lo, hi, bottom, top = _stack(p, phi)
        # the vertex keeps its fraction of the strip, now of the twisted column
        yt = bottom + 0.5 * (y_in + 1.0) * (top - bottom)
        j, lower, upper = _locate(p, phi, yt, lo, hi)
        lam = _fraction(yt, lower, upper)
        band = j + 1
        side = (band % 2).astype(np.int8)
        # front: −1 at the lower curve to +1 at the upper; back: mirrored, as y = v·cos θ has it
        texture = np.where(side == FRONT, 2.0 * lam - 1.0, 1.0 - 2.0 * lam)
        shading = shade_factor(lam, upper - lower, shading_floor)
        y_new = np.clip(yt, -1.0, 1.0)
        if p.direction < 0:
            y_new, texture, lower, upper = -y_new, -texture, -upper, -lower
    offset = None
    if across is not None:
        d = 0.5 * (y_new - ys)
        offset = d * across if across.ndim == 1 else d[:, None] * across
        _readonly(offset)
    return TwistResult(
        pattern=p,
        y=_readonly(y_new),
        band=_readonly(band),
        side=_readonly(side),
        texture_y=_readonly(texture),
        shading=_readonly(shading),
        lower=_readonly(lower),
        upper=_readonly(upper),
        offset_px=offset,
    )


def twist(
    x: ArrayLike,
    y: ArrayLike,
    alpha: float,
    beta: float,
    amount: float = 1.0,
    *,
    length: float = 1.0,
    closed: bool = False,
    across_px: ArrayLike | None = None,
    shading_floor: float = SHADING_FLOOR,
) -> TwistResult:
    """Twist the vertices of a strip.

    Parameters
    ----------
    x : (N,) float
        Position along the twist, in [0, length].
    y : (N,) float
        Normalised position across the strip, in [−1, 1] (from the parameterisation for any shape).
    alpha, beta, amount, length, closed
        See `twist_pattern`.
    across_px : (N,) or (N, D) float, optional
        Per vertex, the vector (or the signed distance) in pixels from the y = −1 boundary to the y = +1
        boundary through the vertex (``edge_plus_px − edge_minus_px`` at the vertex's x): scales the twist
        into the shape's own width, so a non-rectangular shape keeps its outline's proportions. The
        result's ``offset_px`` is then the move of each vertex, exactly 0 at amount 0.
    shading_floor : float
        Shading at a band's bounding curves when the band is seen edge-on; see `shade_factor`.

    Returns
    -------
    TwistResult
        Per vertex: twisted y, band, side, texture coordinate, shading, bounding positions, pixel offset.
    """
    p = twist_pattern(alpha, beta, amount, length=length, closed=closed)
    return twist_vertices(p, x, y, across_px=across_px, shading_floor=shading_floor)


def twisted_to_art(
    p: TwistPattern, x: ArrayLike, y: ArrayLike
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Which band a point of the twisted picture shows, and the texture coordinate it samples.

    ``x, y`` : (M,) points of the twisted picture (normalised frame). Returns ``band`` (M,), −1 outside
    the twisted outline, and ``texture_y`` (M,) (NaN outside). The inverse of `art_to_twisted`.
    """
    xs = np.asarray(x, dtype=np.float64).reshape(-1)
    ys = np.asarray(y, dtype=np.float64).reshape(-1)
    if xs.shape != ys.shape or not np.all(np.isfinite(ys)):
        raise SheetError("twist: twisted_to_art needs x and y of the same length, all finite")
    _, phi = _phase(p, xs, "a picture point")
    y_in = ys if p.direction > 0 else -ys
    lo, hi, bottom, top = _stack(p, phi)
    j, lower, upper = _locate(p, phi, y_in, lo, hi)
    lam = _fraction(y_in, lower, upper)
    band = j + 1
    texture = np.where(band % 2 == FRONT, 2.0 * lam - 1.0, 1.0 - 2.0 * lam)
    if p.direction < 0:
        texture = -texture
    outside = (y_in < bottom - 1e-12) | (y_in > top + 1e-12)
    return np.where(outside, -1, band), np.where(outside, np.nan, texture)


def art_to_twisted(
    p: TwistPattern, band: ArrayLike, x: ArrayLike, texture_y: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Where a point of the art lands in a band: the y between the band's curves at fraction t.

    Parameters
    ----------
    band : int or (M,) int
        The band the art is drawn in (its side says whether that is the front or the back art).
    x, texture_y : (M,) float
        The art point: along the twist, and its texture coordinate across the strip in [−1, 1].

    Returns
    -------
    y : (M,) float
        Twisted across coordinate: ``lower + (t + 1)/2·(upper − lower)`` on the front, mirrored on the
        back (and the whole mirrored for a negative amount), consistent with `twist`.
    inside : (M,) bool
        Whether x lies in the band's x-range; elsewhere the band is not drawn and y is meaningless.
    """
    xs = np.asarray(x, dtype=np.float64).reshape(-1)
    ts = np.asarray(texture_y, dtype=np.float64).reshape(-1)
    bs = np.broadcast_to(np.asarray(band, dtype=np.int64), xs.shape)
    if ts.shape != xs.shape or not np.all(np.isfinite(ts)):
        raise SheetError("twist: art_to_twisted needs x and texture_y of the same length, all finite")
    if bs.size and (bs.min() < 0 or bs.max() >= p.n_bands):
        raise SheetError(f"twist: band {int(bs.max() if bs.max() >= p.n_bands else bs.min())} "
                         f"does not exist; this twist has bands 0 … {p.n_bands - 1}")
    _, phi = _phase(p, xs, "an art point")
    ranges = band_x_ranges(p)
    inside = (xs >= ranges[bs, 0] - 1e-12) & (xs <= ranges[bs, 1] + 1e-12)
    return twisted_y(p, bs, phi, ts), inside


def twisted_y(p: TwistPattern, band: NDArray[np.int64], phi: NDArray[np.float64],
              texture_y: NDArray[np.float64]) -> NDArray[np.float64]:
    """`art_to_twisted`'s y without its checks: bands that exist, phases ``phi = αx`` with x in the twist
    region, ``texture_y`` in [−1, 1] (for callers that checked them once, such as a compiled sheet)."""
    if p.identity:
        return texture_y.copy()
    t_in = texture_y if p.direction > 0 else -texture_y
    lam = np.where(band % 2 == FRONT, 0.5 * (t_in + 1.0), 0.5 * (1.0 - t_in))
    return between_curves(p, band, phi, lam)


def between_curves(p: TwistPattern, band: NDArray[np.int64], phi: NDArray[np.float64],
                   lam: NDArray[np.float64], *, single: bool = False) -> NDArray[np.float64]:
    """``lower + λ·(upper − lower)``: the point at fraction ``lam`` of the way across ``band`` from its
    lower curve, at phases ``phi``, mirrored for a negative amount. `_curve` for the band's two curves,
    computed together (not for the identity pattern).

    ``single``: the cosines in single precision, after reducing their phases to [−π, π] in double (about
    ten times faster; y off by at most ~3e-7 of the strip's half-height, under 1e-4 px on the benchmark's
    460 px card, where the SVG writer keeps 0.01 px): for frames, which place tens of thousands of points.
    """
    upper_arg = phi - band * p.beta
    if single:
        # in place where it can be: a frame's arrays are large, and fewer of them keeps the heap still
        turns = upper_arg * (0.5 / math.pi)
        np.round(turns, out=turns)
        turns *= -2.0 * math.pi
        turns += upper_arg
        turned = turns.astype(np.float32)
        upper = np.cos(turned).astype(np.float64)
        turned += np.float32(p.beta)
        np.cos(turned, out=turned)
        lower = turned.astype(np.float64)
    else:
        lower = np.cos(upper_arg + p.beta)
        upper = np.cos(upper_arg)
    # the first curve (the lower one of band 0) is flat at −1 until f_{−1} reaches its trough
    first = band == 0
    if first.any():
        lower[first & (phi <= math.pi - p.beta)] = -1.0
    if p.closed:
        # the last curve: flat at +1 from the peak of f_{n+1}
        last = p.last_lens + 1
        upper[(band == last) & (phi >= last * p.beta)] = 1.0
        lower[(band == last + 1) & (phi >= last * p.beta)] = 1.0
    upper -= lower
    upper *= lam
    upper += lower
    if p.direction < 0:
        np.negative(upper, out=upper)
    return upper


def shade(
    p: TwistPattern, x: ArrayLike, y: ArrayLike, floor: float = SHADING_FLOOR
) -> NDArray[np.float64]:
    """The shading map of the twisted picture at points (x, y) (M,): see `shade_factor`; 1 outside."""
    xs = np.asarray(x, dtype=np.float64).reshape(-1)
    ys = np.asarray(y, dtype=np.float64).reshape(-1)
    if xs.shape != ys.shape or not np.all(np.isfinite(ys)):
        raise SheetError("twist: shade needs x and y of the same length, all finite")
    if p.identity:
        return shade_factor(np.full(xs.shape, 0.5), np.full(xs.shape, 2.0), floor)
    _, phi = _phase(p, xs, "a picture point")
    y_in = ys if p.direction > 0 else -ys
    lo, hi, _, _ = _stack(p, phi)
    _, lower, upper = _locate(p, phi, y_in, lo, hi)
    return shade_factor(_fraction(y_in, lower, upper), upper - lower, floor)


@dataclass(frozen=True, eq=False)
class BandPolygon:
    """One band of the twisted picture, sampled along x.

    x, lower, upper : (S,) float
        Samples over the band's x-range and its two bounding curves there (normalised frame); at a
        band's pointed ends lower == upper.
    side : int
        `FRONT` or `BACK`: which art fills it.
    """

    band: int
    side: int
    x: NDArray[np.float64]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]

    @property
    def polygon(self) -> NDArray[np.float64]:
        """(2S, 2): the lower curve left to right, then the upper curve back: a closed ring in (x, y)."""
        return np.concatenate(
            [np.stack([self.x, self.lower], axis=1), np.stack([self.x[::-1], self.upper[::-1]], axis=1)]
        )

    @property
    def art_rect(self) -> tuple[float, float, float, float]:
        """(x_min, t_min, x_max, t_max): the part of the art the band shows — all of its width."""
        return float(self.x[0]), -1.0, float(self.x[-1]), 1.0


def band_polygons(p: TwistPattern, samples: int = 65) -> list[BandPolygon]:
    """Every band of the twisted picture as a polygon, tagged with its side; bands of zero length are
    left out. ``samples`` points per band along x (at least 2)."""
    if samples < 2:
        raise SheetError(f"twist: band_polygons needs at least 2 samples per band, got {samples}")
    out: list[BandPolygon] = []
    ranges = band_x_ranges(p)
    for b in range(p.n_bands):
        x_lo, x_hi = ranges[b]
        if x_hi <= x_lo:
            continue
        xs = np.linspace(x_lo, x_hi, samples)
        if p.identity:
            lower, upper = np.full(samples, -1.0), np.ones(samples)
        else:
            phi = p.alpha * xs
            j = np.full(samples, b - 1, dtype=np.int64)
            lower, upper = _curve(p, j, phi), _curve(p, j + 1, phi)
            # the pointed ends are where the two curves cross: make them meet exactly
            ends = [0] if b > 0 else []
            if not (p.closed and b == p.n_bands - 1) and x_hi < p.length:
                ends.append(samples - 1)
            for e in ends:
                mid = 0.5 * (lower[e] + upper[e])
                lower[e] = upper[e] = mid
        if p.direction < 0:
            lower, upper = -upper, -lower
        out.append(BandPolygon(b, int(b % 2), _readonly(xs), _readonly(lower), _readonly(upper)))
    return out
