"""Unit quaternions: the numeric kernels of the skeleton (products, matrices, slerp, squad, swing–twist).

Quaternions are ``(w, x, y, z)``, scalar first, unit length, Hamilton product; q turns a vector v into
q·v·q*, the same rotation as `quat_to_matrix(q) @ v`. Axes and signs are twofold's object space (x right,
y down, z toward the viewer of the front view), so `axis_angle((0, 1, 0), a)` is the Ry(a) of
`twofold.evaluate.views` and a bone turned by it is seen from the front as the view at yaw a.

Every function broadcasts over leading axes: ``q : (..., 4)``, ``v : (..., 3)``, ``m : (..., 3, 3)``.
Angles are radians here, in the kernels; `axis_angle` takes degrees, as the public API does.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: the identity rotation
IDENTITY: NDArray[np.float64] = np.array([1.0, 0.0, 0.0, 0.0])
IDENTITY.setflags(write=False)

# below this sine of a half angle a rotation is taken as the identity's neighbourhood: formulas switch to
# their first-order forms, which are exact to round-off there
_SMALL = 1e-12


def _join(w: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Scalar parts (..., 1) and vector parts (..., 3), leading axes broadcast, as quaternions (..., 4)."""
    lead = np.broadcast_shapes(w.shape[:-1], v.shape[:-1])
    return np.concatenate([np.broadcast_to(w, lead + (1,)), np.broadcast_to(v, lead + (3,))], axis=-1)


def quat_normalize(q: ArrayLike) -> NDArray[np.float64]:
    """``q`` scaled to unit length: (..., 4). A zero quaternion gives NaNs; callers validate before."""
    a = np.asarray(q, dtype=np.float64)
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def quat_multiply(p: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """Hamilton product p·q: (..., 4). The rotation q first, then p."""
    a = np.asarray(p, dtype=np.float64)
    b = np.asarray(q, dtype=np.float64)
    w1, x1, y1, z1 = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    w2, x2, y2, z2 = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=-1,
    )


def quat_conjugate(q: ArrayLike) -> NDArray[np.float64]:
    """q* = (w, −x, −y, −z): the inverse of a unit quaternion, (..., 4)."""
    a = np.array(q, dtype=np.float64)
    a[..., 1:] *= -1.0
    return a


def quat_canonical(q: ArrayLike) -> NDArray[np.float64]:
    """The one of ±q with w ≥ 0 (both are the same rotation): (..., 4)."""
    a = np.asarray(q, dtype=np.float64)
    return np.where(a[..., :1] < 0.0, -a, a)


def _quadratic_form() -> NDArray[np.float64]:
    """(16, 9): the entries of R(q) as quadratic forms in q, so that R = (q ⊗ q)·C for unit q.

    Written homogeneously (1 − 2(y² + z²) = w² + x² − y² − z²), one outer product and one matrix
    product give all the matrices at once: a third of the time of nine separate expressions.
    """
    c = np.zeros((4, 4, 3, 3))
    w, x, y, z = range(4)
    for i, signs in enumerate(((1, 1, -1, -1), (1, -1, 1, -1), (1, -1, -1, 1))):
        for k, sign in enumerate(signs):
            c[k, k, i, i] = sign
    for (i, j), (k, l), (m, n), sign in (
        ((0, 1), (x, y), (w, z), -1), ((1, 0), (x, y), (w, z), 1),
        ((0, 2), (x, z), (w, y), 1), ((2, 0), (x, z), (w, y), -1),
        ((1, 2), (y, z), (w, x), -1), ((2, 1), (y, z), (w, x), 1),
    ):
        c[k, l, i, j] = 2.0
        c[m, n, i, j] = 2.0 * sign
    return c.reshape(16, 9)


def _pivot_form() -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(9, 16) and (16,): the symmetric 4×4 matrix K(R) = D·R + E whose every column is q times a factor.

    Column j of K is 4·q_j·q; Shepperd's method reads q off the column with the largest diagonal.
    """
    d = np.zeros((3, 3, 4, 4))
    e = np.zeros((4, 4))
    e[np.diag_indices(4)] = 1.0
    for r, signs in enumerate(((1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1))):
        for i, sign in enumerate(signs):
            d[i, i, r, r] = sign
    for (i, j), (k, l), sign in (
        ((2, 1), (0, 1), 1), ((1, 2), (0, 1), -1),
        ((0, 2), (0, 2), 1), ((2, 0), (0, 2), -1),
        ((1, 0), (0, 3), 1), ((0, 1), (0, 3), -1),
        ((0, 1), (1, 2), 1), ((1, 0), (1, 2), 1),
        ((0, 2), (1, 3), 1), ((2, 0), (1, 3), 1),
        ((1, 2), (2, 3), 1), ((2, 1), (2, 3), 1),
    ):
        d[i, j, k, l] = d[i, j, l, k] = sign
    return d.reshape(9, 16), e.reshape(16)


_TO_MATRIX = _quadratic_form()
_FROM_MATRIX, _FROM_MATRIX_ONES = _pivot_form()


def quat_to_matrix(q: ArrayLike) -> NDArray[np.float64]:
    """The rotation matrix of a unit quaternion: (..., 3, 3)."""
    a = np.asarray(q, dtype=np.float64)
    outer = (a[..., :, None] * a[..., None, :]).reshape(a.shape[:-1] + (16,))
    return (outer @ _TO_MATRIX).reshape(a.shape[:-1] + (3, 3))


def quat_from_matrix(m: ArrayLike) -> NDArray[np.float64]:
    """The unit quaternion (w ≥ 0) of a rotation matrix: (..., 4).

    Shepperd's method: of the four ways to read the quaternion off the matrix, each element takes the one
    whose pivot (1 + trace, or 1 + twice a diagonal term minus the trace) is largest, so no division is
    by a small number.
    """
    a = np.asarray(m, dtype=np.float64)
    lead = a.shape[:-2]
    k = (a.reshape(lead + (9,)) @ _FROM_MATRIX + _FROM_MATRIX_ONES).reshape(lead + (4, 4))
    pick = np.argmax(np.diagonal(k, axis1=-2, axis2=-1), axis=-1)[..., None, None]
    q = np.take_along_axis(k, pick, axis=-1)[..., 0]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0.0, -q, q)


def axis_angle(axis_xyz: ArrayLike, angle_deg: ArrayLike) -> NDArray[np.float64]:
    """The rotation by ``angle_deg`` degrees about ``axis_xyz`` (normalised here): (..., 4).

    Right-handed in object coordinates: `axis_angle((0, 1, 0), a)` is Ry(a), `axis_angle((1, 0, 0), b)`
    is Rx(b), `axis_angle((0, 0, 1), r)` turns the image clockwise on screen (y down) for r > 0.
    """
    axis = np.asarray(axis_xyz, dtype=np.float64)
    axis = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    half = 0.5 * np.radians(np.asarray(angle_deg, dtype=np.float64))[..., None]
    return _join(np.cos(half), np.sin(half) * axis)


def quat_from_rotvec(rotvec: ArrayLike) -> NDArray[np.float64]:
    """The rotation of a rotation vector (axis times angle in radians): (..., 4)."""
    v = np.asarray(rotvec, dtype=np.float64)
    angle = np.linalg.norm(v, axis=-1, keepdims=True)
    half = 0.5 * angle
    # sin(θ/2)/θ, with its limit 1/2 at θ = 0
    scale = np.where(angle > _SMALL, np.sin(half) / np.where(angle > _SMALL, angle, 1.0), 0.5)
    return np.concatenate([np.cos(half), scale * v], axis=-1)


def quat_to_rotvec(q: ArrayLike) -> NDArray[np.float64]:
    """The rotation vector (axis times angle in radians, angle in [0, π]) of a unit quaternion: (..., 3)."""
    a = quat_canonical(q)
    s = np.linalg.norm(a[..., 1:], axis=-1, keepdims=True)
    angle = 2.0 * np.arctan2(s, a[..., :1])
    scale = np.where(s > _SMALL, angle / np.where(s > _SMALL, s, 1.0), 2.0)
    return scale * a[..., 1:]


def quat_angle(q: ArrayLike) -> NDArray[np.float64]:
    """The angle of the rotation, radians in [0, π]: (...)."""
    a = np.asarray(q, dtype=np.float64)
    return 2.0 * np.arctan2(np.linalg.norm(a[..., 1:], axis=-1), np.abs(a[..., 0]))


def quat_rotate(q: ArrayLike, v: ArrayLike) -> NDArray[np.float64]:
    """v turned by q: (..., 3). v + 2w(u×v) + 2u×(u×v) with u the vector part."""
    a = np.asarray(q, dtype=np.float64)
    b = np.asarray(v, dtype=np.float64)
    u = a[..., 1:]
    t = 2.0 * np.cross(u, b)
    return b + a[..., :1] * t + np.cross(u, t)


def quat_power(q: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
    """q^t: the fraction t of the rotation q along its shorter arc, (..., 4). q^0 = 1, q^1 = ±q."""
    a = quat_canonical(q)
    tt = np.asarray(t, dtype=np.float64)[..., None]
    s = np.linalg.norm(a[..., 1:], axis=-1, keepdims=True)
    half = np.arctan2(s, a[..., :1])
    # sin(t·θ/2)/sin(θ/2), with its limit t at θ = 0
    scale = np.where(s > _SMALL, np.sin(tt * half) / np.where(s > _SMALL, s, 1.0), tt)
    return _join(np.cos(tt * half), scale * a[..., 1:])


def slerp(q0: ArrayLike, q1: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
    """Spherical linear interpolation from q0 (u = 0) to q1 (u = 1) along the shorter arc: (..., 4).

    Constant angular speed; ``u`` outside [0, 1] extrapolates along the same great circle.
    """
    a = np.asarray(q0, dtype=np.float64)
    b = np.asarray(q1, dtype=np.float64)
    uu = np.asarray(u, dtype=np.float64)[..., None]
    dot = np.sum(a * b, axis=-1, keepdims=True)
    # q and −q are one rotation: go the short way
    b = np.where(dot < 0.0, -b, b)
    dot = np.abs(dot)
    theta = np.arccos(np.clip(dot, -1.0, 1.0))
    sin_t = np.sin(theta)
    near = sin_t < 1e-9
    safe = np.where(near, 1.0, sin_t)
    w0 = np.where(near, 1.0 - uu, np.sin((1.0 - uu) * theta) / safe)
    w1 = np.where(near, uu, np.sin(uu * theta) / safe)
    out = w0 * a + w1 * b
    return out / np.linalg.norm(out, axis=-1, keepdims=True)


def nlerp(q0: ArrayLike, q1: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
    """Normalised linear interpolation along the shorter arc: (..., 4). Slerp's path, not its speed."""
    a = np.asarray(q0, dtype=np.float64)
    b = np.asarray(q1, dtype=np.float64)
    uu = np.asarray(u, dtype=np.float64)[..., None]
    b = np.where(np.sum(a * b, axis=-1, keepdims=True) < 0.0, -b, b)
    out = (1.0 - uu) * a + uu * b
    return out / np.linalg.norm(out, axis=-1, keepdims=True)


def quat_log(q: ArrayLike) -> NDArray[np.float64]:
    """The vector part of log q, (θ/2)·axis: (..., 3). Half the rotation vector."""
    a = np.asarray(q, dtype=np.float64)
    s = np.linalg.norm(a[..., 1:], axis=-1, keepdims=True)
    half = np.arctan2(s, a[..., :1])
    scale = np.where(s > _SMALL, half / np.where(s > _SMALL, s, 1.0), 1.0)
    return scale * a[..., 1:]


def quat_exp(v: ArrayLike) -> NDArray[np.float64]:
    """exp of the pure quaternion (0, v): (cos|v|, sin|v|·v/|v|), (..., 4)."""
    b = np.asarray(v, dtype=np.float64)
    n = np.linalg.norm(b, axis=-1, keepdims=True)
    scale = np.where(n > _SMALL, np.sin(n) / np.where(n > _SMALL, n, 1.0), 1.0)
    return np.concatenate([np.cos(n), scale * b], axis=-1)


def align_signs(q: ArrayLike) -> NDArray[np.float64]:
    """A sequence of quaternions (K, 4) with signs flipped so that neighbours are on one hemisphere.

    Then slerp and squad between neighbours take the shorter arc, and squad's control points see a
    continuous sequence.
    """
    a = np.array(q, dtype=np.float64)
    for k in range(1, len(a)):
        if float(a[k] @ a[k - 1]) < 0.0:
            a[k] = -a[k]
    return a


def squad_controls(q: ArrayLike) -> NDArray[np.float64]:
    """Shoemake's inner control points s_k of a sign-aligned key sequence q : (K, 4) -> (K, 4).

    s_k = q_k·exp(−(log(q_k*·q_{k+1}) + log(q_k*·q_{k−1})) / 4); an end key is its own control point,
    so the curve leaves it along the chord.
    """
    a = np.asarray(q, dtype=np.float64)
    s = a.copy()
    if len(a) > 2:
        mid = a[1:-1]
        inv = quat_conjugate(mid)
        tangent = quat_log(quat_multiply(inv, a[2:])) + quat_log(quat_multiply(inv, a[:-2]))
        s[1:-1] = quat_normalize(quat_multiply(mid, quat_exp(-0.25 * tangent)))
    return s


def squad(q0: ArrayLike, q1: ArrayLike, s0: ArrayLike, s1: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
    """Spherical quadrangle interpolation between keys q0, q1 with control points s0, s1: (..., 4).

    slerp(slerp(q0, q1, u), slerp(s0, s1, u), 2u(1 − u)): passes through q0 at u = 0 and q1 at u = 1, and
    with `squad_controls` its tangent is continuous across evenly spaced keys.
    """
    uu = np.asarray(u, dtype=np.float64)
    return slerp(slerp(q0, q1, uu), slerp(s0, s1, uu), 2.0 * uu * (1.0 - uu))


def rotation_between(u: ArrayLike, v: ArrayLike) -> NDArray[np.float64]:
    """The smallest rotation turning direction u onto direction v: (..., 4).

    The axis is u×v; for opposite directions (a half turn, any axis perpendicular to u would do) the axis
    is u×e for the coordinate axis e least aligned with u, so the answer is deterministic.
    """
    a = np.asarray(u, dtype=np.float64)
    b = np.asarray(v, dtype=np.float64)
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    a, b = np.broadcast_arrays(a, b)
    q = np.concatenate([1.0 + np.sum(a * b, axis=-1, keepdims=True), np.cross(a, b)], axis=-1)
    opposite = q[..., :1] < 1e-12
    if np.any(opposite):
        perp = np.cross(a, np.eye(3)[np.argmin(np.abs(a), axis=-1)])
        q = np.where(opposite, np.concatenate([np.zeros_like(q[..., :1]), perp], axis=-1), q)
    return quat_normalize(q)


def swing_twist(q: ArrayLike, axis_xyz: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Split q = swing·twist: twist turns about the unit ``axis_xyz``, swing about an axis ⟂ to it.

    Returns ``(swing, twist)``, each (..., 4). A half-turn swing leaves the twist undefined; it is then
    the identity.
    """
    a = np.asarray(q, dtype=np.float64)
    axis = np.asarray(axis_xyz, dtype=np.float64)
    along = np.sum(a[..., 1:] * axis, axis=-1, keepdims=True)
    twist = _join(a[..., :1], along * axis)
    n = np.linalg.norm(twist, axis=-1, keepdims=True)
    twist = np.where(n > _SMALL, twist / np.where(n > _SMALL, n, 1.0), IDENTITY)
    swing = quat_multiply(a, quat_conjugate(twist))
    return swing, twist


def twist_angle(q: ArrayLike, axis_xyz: ArrayLike) -> NDArray[np.float64]:
    """The signed angle (radians, in (−π, π]) of q's twist about the unit ``axis_xyz``: (...)."""
    a = np.asarray(q, dtype=np.float64)
    along = np.sum(a[..., 1:] * np.asarray(axis_xyz, dtype=np.float64), axis=-1)
    angle = 2.0 * np.arctan2(along, a[..., 0])
    # q and −q are one rotation: bring the angle into (−π, π]
    return np.where(angle > np.pi, angle - 2.0 * np.pi, np.where(angle <= -np.pi, angle + 2.0 * np.pi, angle))
