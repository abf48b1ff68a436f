"""Multi-mass ZMP (Eq. 7-8), support polygons, signed margin and cost J on analytic cases."""

from __future__ import annotations

import numpy as np
import pytest

from controller.gait.zmp import (
    cost_J,
    cost_weights,
    foot_rectangle,
    foot_rectangles,
    multimass_zmp,
    signed_margin,
    signed_margin_hull,
    support_polygon,
)


def test_static_zmp_is_com_projection():
    """With zero accelerations the ZMP equals the horizontal projection of the CoM."""
    rng = np.random.default_rng(0)
    m = rng.uniform(1, 20, 7)
    p = rng.uniform(-0.5, 1.0, (30, 7, 3))
    zmp = multimass_zmp(m, p, np.zeros_like(p))
    com = (m[None, :, None] * p).sum(axis=1) / m.sum()
    assert np.allclose(zmp, com[:, :2], atol=1e-14)


def test_cart_table_point_mass():
    """A single point mass gives the cart-table ZMP x − z·ẍ/(z̈ + g) (and the same in y)."""
    rng = np.random.default_rng(1)
    p = rng.uniform(0.2, 1.0, (50, 1, 3))
    a = rng.uniform(-3, 3, (50, 1, 3))
    zmp = multimass_zmp(np.array([5.0]), p, a, g=9.81)
    x, y, z = p[:, 0, 0], p[:, 0, 1], p[:, 0, 2]
    assert np.allclose(zmp[:, 0], x - z * a[:, 0, 0] / (a[:, 0, 2] + 9.81))
    assert np.allclose(zmp[:, 1], y - z * a[:, 0, 1] / (a[:, 0, 2] + 9.81))


def test_zmp_shape_mismatch_raises():
    """Mismatched shapes raise ValueError naming the shapes."""
    with pytest.raises(ValueError, match="do not match"):
        multimass_zmp(np.ones(3), np.zeros((4, 2, 3)), np.zeros((4, 2, 3)))


def test_margin_of_rectangle_is_distance_to_nearest_edge():
    """Inside a 0.24 × 0.14 sole the margin is the distance to the nearest edge; outside,
    minus the Euclidean distance (corner case included)."""
    rect = foot_rectangle((0.0, 0.0), 0.17, 0.07, 0.14)
    pts = np.array([[0.05, 0.0], [0.16, 0.0], [0.0, 0.065], [0.27, 0.0], [0.20, 0.11]])
    d = signed_margin(pts, rect)
    assert np.allclose(d, [0.07, 0.01, 0.005, -0.10, -np.hypot(0.03, 0.04)])


def test_double_support_polygon_is_hull_of_both_soles():
    """The double-support polygon contains both soles' corners and the midpoint between the
    feet, and its area is the hull's (two offset rectangles)."""
    r1 = foot_rectangle((0.0, -0.11), 0.17, 0.07, 0.14)
    r2 = foot_rectangle((0.3, 0.11), 0.17, 0.07, 0.14)
    poly = support_polygon([r1, r2])
    assert np.all(signed_margin(np.vstack([r1, r2]), poly) >= -1e-12)
    assert signed_margin(np.array([[0.2, 0.0]]), poly)[0] > 0.05
    x, y = poly[:, 0], poly[:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    # hull of a rectangle and its translate by d = Minkowski sum with the segment d:
    # area = w·h + |d_x|·h + |d_y|·w
    expected = 0.24 * 0.14 + 0.3 * 0.14 + 0.22 * 0.24
    assert area == pytest.approx(expected, rel=1e-12)


def test_cost_weights_and_J():
    """a/b = W/L with a + b = 1, and J_s, J_d are the weighted sums of squared offsets."""
    a, b = cost_weights(0.14, 0.24)
    assert a / b == pytest.approx(0.14 / 0.24) and a + b == pytest.approx(1.0)
    zmp = np.array([[0.1, 0.0], [0.0, 0.2], [0.3, 0.4]])
    centre = np.zeros((3, 2))
    J_s, J_d = cost_J(zmp, centre, np.array([True, True, False]), a, b)
    assert J_s == pytest.approx(a * 0.01 + b * 0.04)
    assert J_d == pytest.approx(0.25)


def test_padded_edge_margin_equals_polygon_margin():
    """signed_margin_edges on padded per-sample edges equals signed_margin per polygon."""
    from controller.gait.zmp import polygon_edges, signed_margin_edges

    r1 = foot_rectangle((0.0, -0.11), 0.17, 0.07, 0.14)
    r2 = foot_rectangle((0.3, 0.11), 0.17, 0.07, 0.14)
    polys = (r1, support_polygon([r1, r2]), r2)
    rng = np.random.default_rng(4)
    pts = rng.uniform([-0.2, -0.3], [0.6, 0.3], (300, 2))
    idx = rng.integers(0, 3, 300)
    got = signed_margin_edges(pts, *polygon_edges(polys, idx))
    ref = np.array([signed_margin(p[None], polys[i])[0] for p, i in zip(pts, idx)])
    assert np.allclose(got, ref, atol=1e-14)


def test_signed_margin_hull_equals_the_hull_then_signed_margin():
    """signed_margin_hull (all samples at once) equals scipy's ConvexHull of each sample's
    corners followed by signed_margin, to 1e-12 m, for two random soles (overlapping,
    apart, one given twice, yawed) and points inside, on and outside."""
    rng = np.random.default_rng(7)
    n = 600
    ank = rng.uniform(-0.3, 0.3, (n, 2, 2))
    yaw = rng.uniform(-0.6, 0.6, (n, 2))
    single = rng.random(n) < 0.3
    pts = rng.uniform(-0.5, 0.5, (n, 2))
    pts[::7] = ank[::7, 0]  # at an ankle: inside
    r = [foot_rectangles(ank[:, f], 0.2, 0.05, 0.1, yaw[:, f]) for f in (0, 1)]
    second = np.where(single[:, None, None], r[0], r[1])
    got = signed_margin_hull(pts, np.concatenate([r[0], second], axis=1))
    for k in range(n):
        rects = [foot_rectangle(ank[k, f], 0.2, 0.05, 0.1, float(yaw[k, f]))
                 for f in ((0,) if single[k] else (0, 1))]
        assert np.allclose(rects[0], r[0][k], rtol=0, atol=1e-15)
        want = signed_margin(pts[k:k + 1], support_polygon(rects))[0]
        assert abs(got[k] - want) <= 1e-12, (k, got[k], want)
    assert (got > 0).any() and (got < 0).any()


def test_signed_margin_hull_of_a_square_is_analytic():
    """Unit square given as 8 corners (each twice, one collinear midpoint): the centre is
    0.5 inside, (2, 0.5) is 1 outside, (2, 2) is √2 outside."""
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0], [1, 1], [0, 0], [0, 1.0]])
    got = signed_margin_hull([[0.5, 0.5], [2.0, 0.5], [2.0, 2.0]], np.stack([sq] * 3))
    assert np.allclose(got, [0.5, -1.0, -np.sqrt(2.0)], rtol=0, atol=1e-15)
