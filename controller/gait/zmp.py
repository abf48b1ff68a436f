"""Multi-mass ZMP (Eq. 7-8), support polygons, the stability margin and the cost J (Eq. 15-18).

All functions are pure and vectorised over samples. Polygons are ``(M, 2)`` arrays of
vertices [m] in counter-clockwise order (x forward, y left).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "GRAVITY",
    "cost_J",
    "cost_weights",
    "foot_rectangle",
    "foot_rectangles",
    "multimass_zmp",
    "polygon_edges",
    "signed_margin",
    "signed_margin_edges",
    "signed_margin_hull",
    "support_polygon",
]

GRAVITY = 9.81
"""Default gravitational acceleration [m/s²]."""


def multimass_zmp(m: ArrayLike, p: ArrayLike, a: ArrayLike, g: float = GRAVITY
                  ) -> NDArray[np.float64]:
    """ZMP of a system of point masses on level ground, Eq. (7)-(8).

    .. math::

        X_{zmp} = \\frac{\\sum m_i (\\ddot z_i + g) x_i - \\sum m_i \\ddot x_i z_i}
                        {\\sum m_i (\\ddot z_i + g)}

    and the same with ``y`` for ``Y_zmp``. Link rotational inertia is neglected (as in the
    paper and Huang et al. 2001).

    Parameters
    ----------
    m : (n,) array_like [kg]
        Masses.
    p : (N, n, 3) array_like [m]
        Mass positions (world, z measured from the ground plane z = 0).
    a : (N, n, 3) array_like [m/s²]
        Mass accelerations.
    g : float [m/s²]
        Gravitational acceleration.

    Returns
    -------
    zmp : (N, 2) ndarray [m]
    """
    m = np.asarray(m, dtype=float)
    p = np.asarray(p, dtype=float)
    a = np.asarray(a, dtype=float)
    if p.shape[-2:] != (m.shape[0], 3) or a.shape != p.shape:
        raise ValueError(f"multimass_zmp: m {m.shape}, p {p.shape}, a {a.shape} do not match "
                         "(n,), (N, n, 3), (N, n, 3)")
    w = m * (a[..., 2] + g)  # (N, n) [N]
    den = w.sum(axis=-1)
    x = ((w * p[..., 0]).sum(axis=-1) - (m * a[..., 0] * p[..., 2]).sum(axis=-1)) / den
    y = ((w * p[..., 1]).sum(axis=-1) - (m * a[..., 1] * p[..., 2]).sum(axis=-1)) / den
    return np.stack([x, y], axis=-1)


def foot_rectangle(ankle_xy: ArrayLike, l_ff: float, l_fb: float, width: float,
                   yaw: float = 0.0) -> NDArray[np.float64]:
    """Sole rectangle of a flat foot, (4, 2) counter-clockwise [m].

    Parameters
    ----------
    ankle_xy : (2,) array_like [m]
        Ankle position on the ground plane.
    l_ff, l_fb, width : float [m]
        Sole length in front of / behind the ankle, and width.
    yaw : float [rad]
        Foot heading about z.
    """
    c, s = np.cos(yaw), np.sin(yaw)
    local = np.array([[-l_fb, -width / 2], [l_ff, -width / 2], [l_ff, width / 2],
                      [-l_fb, width / 2]])
    return np.asarray(ankle_xy, dtype=float) + local @ np.array([[c, s], [-s, c]])


def support_polygon(rectangles: list[NDArray[np.float64]]) -> NDArray[np.float64]:
    """Convex hull of the contacting soles, (M, 2) counter-clockwise [m].

    One rectangle → itself (single support); two → their convex hull (double support).
    """
    pts = np.concatenate(rectangles, axis=0)
    if len(rectangles) == 1:
        return pts
    from scipy.spatial import ConvexHull

    hull = ConvexHull(pts)
    return pts[hull.vertices]  # counter-clockwise in 2-D


def signed_margin(points: ArrayLike, polygon: ArrayLike) -> NDArray[np.float64]:
    """Signed distance of points to a convex polygon's boundary [m], positive inside.

    Parameters
    ----------
    points : (N, 2) array_like [m]
    polygon : (M, 2) array_like [m]
        Convex, counter-clockwise.

    Returns
    -------
    d : (N,) ndarray [m]
        Inside: distance to the nearest edge; outside: minus the Euclidean distance to
        the polygon.
    """
    P = np.asarray(points, dtype=float).reshape(-1, 2)
    V = np.asarray(polygon, dtype=float)
    A, B = V, np.roll(V, -1, axis=0)
    E = B - A  # (M, 2)
    length = np.hypot(E[:, 0], E[:, 1])
    rel = P[:, None, :] - A[None, :, :]  # (N, M, 2)
    # left of a CCW edge = inside: cross(E, rel) / |E|
    line = (E[None, :, 0] * rel[..., 1] - E[None, :, 1] * rel[..., 0]) / length
    inside_d = line.min(axis=1)
    s = np.clip((rel * E[None]).sum(axis=-1) / (length * length), 0.0, 1.0)
    near = A[None] + s[..., None] * E[None]
    seg = np.hypot(P[:, None, 0] - near[..., 0], P[:, None, 1] - near[..., 1]).min(axis=1)
    return np.where(inside_d >= 0.0, inside_d, -seg)


def polygon_edges(polygons: list[NDArray[np.float64]] | tuple[NDArray[np.float64], ...],
                  index: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per-sample edge arrays of indexed convex polygons, for :func:`signed_margin_edges`.

    Polygons with fewer vertices are padded by repeating their first edge (which changes
    neither distance). Returns ``(A, E)``, each (N, M_max, 2) [m]: edge starts and vectors.
    """
    m = max(len(p) for p in polygons)
    starts = np.empty((len(polygons), m, 2))
    vecs = np.empty((len(polygons), m, 2))
    for k, p in enumerate(polygons):
        p = np.asarray(p, dtype=float)
        a, e = p, np.roll(p, -1, axis=0) - p
        pad = m - len(p)
        starts[k] = np.vstack([a, np.repeat(a[:1], pad, axis=0)])
        vecs[k] = np.vstack([e, np.repeat(e[:1], pad, axis=0)])
    idx = np.asarray(index, dtype=np.int64)
    return starts[idx], vecs[idx]


def signed_margin_edges(points: ArrayLike, A: NDArray[np.float64], E: NDArray[np.float64]
                        ) -> NDArray[np.float64]:
    """:func:`signed_margin` of each point to its own polygon given as edges (N, M, 2) [m]."""
    P = np.asarray(points, dtype=float)
    length2 = E[..., 0] ** 2 + E[..., 1] ** 2
    rel = P[:, None, :] - A
    cross = E[..., 0] * rel[..., 1] - E[..., 1] * rel[..., 0]
    inside_d = (cross / np.sqrt(length2)).min(axis=1)
    s = np.clip((rel[..., 0] * E[..., 0] + rel[..., 1] * E[..., 1]) / length2, 0.0, 1.0)
    dx = rel[..., 0] - s * E[..., 0]
    dy = rel[..., 1] - s * E[..., 1]
    seg = np.sqrt((dx * dx + dy * dy).min(axis=1))
    return np.where(inside_d >= 0.0, inside_d, -seg)


_CHUNK = 512
"""Samples per block of :func:`signed_margin_hull`."""


def signed_margin_hull(points: ArrayLike, corners: ArrayLike) -> NDArray[np.float64]:
    """:func:`signed_margin` of each point to the convex hull of its own corner set, for
    all samples at once [m] (positive inside).

    The hull's edges are the ordered corner pairs ``(i, j)`` with every corner on or left of
    ``i → j`` (a counter-clockwise hull); collinear corners give overlapping edges on the
    same boundary line, and repeated corners give zero-length pairs, which are skipped.
    Neither changes the distance.

    Parameters
    ----------
    points : (N, 2) array_like [m]
    corners : (N, K, 2) array_like [m]
        Per sample, K >= 3 points whose convex hull has an area (e.g. the corners of the
        soles in contact; a single sole can be given twice).

    Returns
    -------
    d : (N,) ndarray [m]
    """
    P = np.asarray(points, dtype=float).reshape(-1, 2)
    C = np.asarray(corners, dtype=float)
    if len(P) > _CHUNK:  # blocks that stay in cache (the temporaries are N·K²·2 floats)
        return np.concatenate([signed_margin_hull(P[a:a + _CHUNK], C[a:a + _CHUNK])
                               for a in range(0, len(P), _CHUNK)])
    k = C.shape[1]
    i, j = np.nonzero(~np.eye(k, dtype=bool))
    A, E = C[:, i], C[:, j] - C[:, i]  # (N, k(k-1), 2): candidate edges
    length2 = E[..., 0] ** 2 + E[..., 1] ** 2
    rel_c = C[:, None, :, :] - A[:, :, None, :]  # every corner relative to each edge start
    side = E[..., None, 0] * rel_c[..., 1] - E[..., None, 1] * rel_c[..., 0]
    scale = np.sqrt(length2)
    tol = 1e-12 * np.maximum(scale, 1e-300) * np.max(np.abs(C), axis=(1, 2))[:, None]
    edge = (length2 > 0.0) & np.all(side >= -tol[..., None], axis=-1)
    rel = P[:, None, :] - A
    cross = E[..., 0] * rel[..., 1] - E[..., 1] * rel[..., 0]
    with np.errstate(invalid="ignore", divide="ignore"):
        line = np.where(edge, cross / scale, np.inf)
        s = np.clip((rel[..., 0] * E[..., 0] + rel[..., 1] * E[..., 1]) / length2, 0.0, 1.0)
    dx = rel[..., 0] - s * E[..., 0]
    dy = rel[..., 1] - s * E[..., 1]
    seg = np.sqrt(np.where(edge, dx * dx + dy * dy, np.inf).min(axis=1))
    inside_d = line.min(axis=1)
    return np.where(inside_d >= 0.0, inside_d, -seg)


def foot_rectangles(ankle_xy: ArrayLike, l_ff: float, l_fb: float, width: float,
                    yaw: ArrayLike) -> NDArray[np.float64]:
    """:func:`foot_rectangle` for N samples at once, (N, 4, 2) [m]."""
    a = np.asarray(ankle_xy, dtype=float).reshape(-1, 2)
    y = np.asarray(yaw, dtype=float).reshape(-1)
    c, s = np.cos(y), np.sin(y)
    local = np.array([[-l_fb, -width / 2], [l_ff, -width / 2], [l_ff, width / 2],
                      [-l_fb, width / 2]])
    R = np.stack([np.stack([c, s], axis=-1), np.stack([-s, c], axis=-1)], axis=-2)  # (N,2,2)
    return a[:, None, :] + np.einsum("kd,nde->nke", local, R)


def cost_weights(foot_width: float, foot_length: float) -> tuple[float, float]:
    """Weights ``(a, b)`` of Eq. (16): ``a/b = W_foot/L_foot`` and ``a + b = 1`` [-]."""
    a = foot_width / (foot_width + foot_length)
    return a, 1.0 - a


def cost_J(zmp: ArrayLike, centre: ArrayLike, single: ArrayLike, a: float, b: float
           ) -> tuple[float, float]:
    """Stability cost ``(J_s, J_d)`` of Eq. (17)-(18) over sampled data [m²].

    Parameters
    ----------
    zmp : (N, 2) array_like [m]
        Planned ZMP.
    centre : (N, 2) array_like [m]
        Support-phase centre: the stance sole's centre in single support, the centre of
        the double-support polygon (the midpoint of the two sole centres) otherwise.
    single : (N,) array_like of bool
        True in single support.
    a, b : float
        Weights of Eq. (16).

    Returns
    -------
    J_s, J_d : float [m²]
        ``J = J_s + J_d``; the paper's GA fitness is ``C_max - J``.
    """
    d = np.asarray(zmp, dtype=float) - np.asarray(centre, dtype=float)
    ss = np.asarray(single, dtype=bool)
    J_s = a * float(np.sum(d[ss, 0] ** 2)) + b * float(np.sum(d[ss, 1] ** 2))
    J_d = float(np.sum(d[~ss] ** 2))
    return J_s, J_d
