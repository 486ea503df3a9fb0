"""humanoid_balance.ConvexPolygon: values, vectorization, bad input."""

import math
import pickle

import numpy as np
import pytest

import humanoid_balance as hb
from humanoid_balance import BalanceError, ConvexPolygon


def test_hoap2_foot_half_planes_are_unit_outward_normals(foot):
    # (4.32): B r <= c with unit rows; the ankle (origin) is inside, c > 0.
    B, c = foot.B, foot.c
    assert B.shape == (4, 2) and c.shape == (4,)
    np.testing.assert_allclose(np.linalg.norm(B, axis=1), 1.0, atol=1e-15)
    assert np.all(c > 0)
    np.testing.assert_allclose(sorted(c), [0.0315, 0.0315, 0.040, 0.058], atol=1e-15)
    # Every vertex satisfies every row (with equality on its two edges).
    slack = c[None, :] - foot.vertices @ B.T
    assert np.all(slack >= -1e-15)
    assert np.all(np.sum(np.isclose(slack, 0.0, atol=1e-15), axis=1) == 2)


def test_hoap2_foot_area_centroid_len(foot):
    assert len(foot) == 4
    assert foot.area == pytest.approx(0.098 * 0.063, rel=1e-14)
    np.testing.assert_allclose(foot.centroid, [0.009, 0.0], atol=1e-15)
    assert foot.vertices.dtype == np.float64


def test_hoap2_foot_dynamic_stability_margins(foot):
    # (5.4), Fig. 5.4: signed distance of the xCoM to the BoS boundary.
    assert foot.signed_distance([0.05, 0.0]) == pytest.approx(0.008, abs=1e-12)
    assert foot.signed_distance([0.068, 0.0]) == pytest.approx(-0.010, abs=1e-12)
    assert foot.signed_distance([0.0, 0.0]) == pytest.approx(0.0315, abs=1e-15)
    # Beyond the front-left corner by (3, 4) mm: 5 mm outside.
    assert foot.signed_distance((0.061, 0.0355)) == pytest.approx(-0.005, abs=1e-12)
    np.testing.assert_allclose(foot.closest_boundary_point([0.061, 0.0355]), [0.058, 0.0315], atol=1e-12)


def test_vectorized_queries_match_scalar_ones(foot):
    rng = np.random.default_rng(0)
    pts = rng.uniform(-0.1, 0.1, size=(50, 2))
    d = foot.signed_distance(pts)
    assert isinstance(d, np.ndarray) and d.shape == (50,)
    np.testing.assert_allclose(d, [foot.signed_distance(p) for p in pts])
    inside = foot.contains(pts)
    assert inside.dtype == np.bool_ and inside.shape == (50,)
    np.testing.assert_array_equal(inside, d >= 0)
    proj = foot.project(pts)
    assert proj.shape == (50, 2)
    assert np.all(foot.contains(proj))
    np.testing.assert_allclose(proj[inside], pts[inside])
    cb = foot.closest_boundary_point(pts)
    np.testing.assert_allclose(np.linalg.norm(cb - pts, axis=1), np.abs(d), atol=1e-14)
    empty = foot.signed_distance(np.zeros((0, 2)))
    assert empty.shape == (0,)


def test_scalar_results_are_python_scalars(foot):
    assert foot.contains([0.0, 0.0]) is True
    assert foot.contains([1.0, 0.0]) is False
    assert isinstance(foot.signed_distance([0.0, 0.0]), float)
    assert foot.project([1.0, 0.0]).shape == (2,)


def test_projection_is_the_bos_limiter(foot):
    np.testing.assert_allclose(foot.project([0.1, 0.0]), [0.058, 0.0], atol=1e-15)
    np.testing.assert_array_equal(foot.project([0.01, 0.01]), [0.01, 0.01])


def test_distance_along_direction(foot):
    assert foot.distance_along([0.0, 0.0], [1.0, 0.0]) == pytest.approx(0.058, abs=1e-15)
    assert foot.distance_along([0.0, 0.0], [-2.0, -2.0]) == pytest.approx(0.0315 * math.sqrt(2), abs=1e-12)
    many = foot.distance_along(np.zeros((3, 2)), [0.0, 1.0])
    np.testing.assert_allclose(many, [0.0315] * 3)
    with pytest.raises(ValueError, match="direction: must be nonzero"):
        foot.distance_along([0.0, 0.0], [0.0, 0.0])


def test_support_function(foot):
    assert foot.support([1.0, 0.0]) == pytest.approx(0.058)
    np.testing.assert_allclose(foot.support([[1.0, 0.0], [0.0, -1.0]]), [0.058, 0.0315])


def test_lrwp_enlargement_equals_minkowski_sum_with_square(foot):
    # (5.62): the LRWP enlarges the BoS by x_RW^max = m_c^max / (M g) in each
    # horizontal direction; for a rectangle the mitered offset equals the
    # Minkowski sum with the square of CMP offsets (5.59).
    m = 2.0 / (7.0 * hb.GRAVITY)
    e = foot.enlarged(m)
    s = foot.minkowski_sum(ConvexPolygon.rectangle(-m, m, -m, m))
    np.testing.assert_allclose(e.vertices, s.vertices, atol=1e-12)
    assert e.support([1.0, 0.0]) == pytest.approx(0.058 + m, abs=1e-12)
    assert e.area == pytest.approx((0.098 + 2 * m) * (0.063 + 2 * m), rel=1e-12)


def test_minkowski_sum_triangle_square_has_five_vertices():
    t = ConvexPolygon([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    sq = ConvexPolygon.rectangle(-0.1, 0.1, -0.1, 0.1)
    s = t.minkowski_sum(sq)
    assert len(s) == 5
    a = np.linspace(0, 2 * np.pi, 33)
    dirs = np.c_[np.cos(a), np.sin(a)]
    np.testing.assert_allclose(s.support(dirs), t.support(dirs) + sq.support(dirs), atol=1e-12)


def test_minkowski_sum_over_capacity_is_balance_error():
    a = np.linspace(0, 2 * np.pi, hb.MAX_VERTICES, endpoint=False)
    big = ConvexPolygon(np.c_[np.cos(a), np.sin(a)])
    tri = ConvexPolygon([[0.0, 0.0], [1.0, 0.01], [0.5, 1.0]])
    with pytest.raises(BalanceError, match="minkowski_sum") as info:
        big.minkowski_sum(tri)
    assert info.value.kind == "capacity_exceeded"


def test_translated(foot):
    t = foot.translated([0.1, -0.2])
    np.testing.assert_allclose(t.centroid, [0.109, -0.2], atol=1e-15)
    with pytest.raises(ValueError, match="d: value is not finite"):
        foot.translated([np.inf, 0.0])


def test_clockwise_input_reoriented_and_collinear_vertices_dropped():
    cw = [[0, 0], [0, 1], [1, 1], [1, 0.5], [1, 0], [1, 0]]
    p = ConvexPolygon(cw)
    assert len(p) == 4
    assert p.area == pytest.approx(1.0)
    # Counter-clockwise: positive shoelace area of the returned vertices.
    v = p.vertices
    assert 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]) > 0


def test_integer_and_list_input_accepted():
    p = ConvexPolygon(np.array([[0, 0], [2, 0], [0, 2]], dtype=np.int64))
    assert p.area == pytest.approx(2.0)
    assert p.contains((1, 0)) is True


def test_equality_repr_pickle(foot):
    same = ConvexPolygon.rectangle(-0.040, 0.058, -0.0315, 0.0315)
    assert foot == same
    assert foot != foot.enlarged(0.001)
    r = repr(foot)
    assert r.startswith("ConvexPolygon([[-0.04, -0.0315]")
    assert eval(r, {"ConvexPolygon": ConvexPolygon}) == foot
    assert pickle.loads(pickle.dumps(foot)) == foot


def test_docstrings_cite_equation():
    assert "(4.32)" in ConvexPolygon.__doc__
    assert "(5.4)" in ConvexPolygon.signed_distance.__doc__
    assert "(5.62)" in ConvexPolygon.enlarged.__doc__


# --- bad input -------------------------------------------------------------


@pytest.mark.parametrize(
    "vertices, match",
    [
        ([[0, 0], [1, 0]], "vertices: fewer than 3 distinct vertices"),
        ([[0, 0], [1, 0], [0, 0]], "vertices: fewer than 3 distinct vertices"),
        ([[0, 0], [1, 1], [2, 2]], "vertices: vertices are collinear"),
        ([[0, 0], [2, 0], [1, 0.5], [2, 2], [0, 2]], "vertices: vertices do not form a convex polygon"),
        ([[0, 0], [np.nan, 0], [0, 1]], "vertices: value is not finite"),
        ([[0, 0], [1, 0], [0, np.inf]], "vertices: value is not finite"),
        (np.zeros((3, 3)), r"vertices: expected shape \(n, 2\), got \(3, 3\)"),
        (np.zeros(6), r"vertices: expected shape \(n, 2\), got \(6,\)"),
    ],
)
def test_degenerate_or_malformed_polygons_raise_value_error(vertices, match):
    with pytest.raises(ValueError, match=match):
        ConvexPolygon(vertices)


def test_pentagram_is_not_convex():
    a = 2 * np.pi * 2 * np.arange(5) / 5
    with pytest.raises(ValueError, match="not form a convex polygon"):
        ConvexPolygon(np.c_[np.cos(a), np.sin(a)])


def test_too_many_vertices():
    a = np.linspace(0, 2 * np.pi, hb.MAX_VERTICES + 1, endpoint=False)
    with pytest.raises(ValueError, match="vertices: too many vertices"):
        ConvexPolygon(np.c_[np.cos(a), np.sin(a)])


def test_rectangle_bad_bounds():
    with pytest.raises(ValueError, match="x_max: value is not finite"):
        ConvexPolygon.rectangle(0.0, math.nan, 0.0, 1.0)
    with pytest.raises(ValueError, match="rectangle:"):
        ConvexPolygon.rectangle(0.0, 0.0, 0.0, 1.0)
    with pytest.raises(TypeError):
        ConvexPolygon.rectangle("a", 1.0, 0.0, 1.0)


def test_enlarged_too_much_shrink_and_nan(foot):
    with pytest.raises(ValueError, match="margin: the polygon degenerates"):
        foot.enlarged(-0.04)
    with pytest.raises(ValueError, match="margin: value is not finite"):
        foot.enlarged(math.nan)


@pytest.mark.parametrize("method", ["contains", "signed_distance", "closest_boundary_point", "project", "support"])
def test_point_queries_reject_bad_shapes_and_nan(foot, method):
    f = getattr(foot, method)
    name = "d" if method == "support" else "r"
    with pytest.raises(ValueError, match=rf"{name}: expected shape \(2,\) or \(n, 2\), got \(3,\)"):
        f([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=rf"{name}: expected shape \(2,\) or \(n, 2\), got \(2, 3\)"):
        f(np.zeros((2, 3)))
    with pytest.raises(ValueError, match=rf"{name}: value is not finite"):
        f([math.nan, 0.0])
    with pytest.raises(ValueError, match=rf"{name}: value is not finite"):
        f([[0.0, 0.0], [0.0, -math.inf]])
    with pytest.raises(TypeError, match=rf"{name}: expected an array of floats"):
        f(["a", "b"])


def test_distance_along_bad_direction(foot):
    with pytest.raises(ValueError, match=r"direction: expected shape \(2,\), got \(3,\)"):
        foot.distance_along([0.0, 0.0], [1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="direction: value is not finite"):
        foot.distance_along([0.0, 0.0], [math.nan, 0.0])


def test_polygon_is_immutable(foot):
    with pytest.raises(AttributeError):
        foot.vertices = np.zeros((3, 2))
    v = foot.vertices
    v[0, 0] = 99.0  # a copy: the polygon is unchanged
    assert foot.vertices[0, 0] == -0.040


# --- convex hull -------------------------------------------------------------


def test_convex_hull_of_both_soles_is_the_support_polygon():
    # Two HOAP-2 soles (x in [-40, 58] mm, y +-31.5 mm about each ankle), 88 mm apart.
    foot = np.array([[-0.040, -0.0315], [0.058, -0.0315], [0.058, 0.0315], [-0.040, 0.0315]])
    pts = np.vstack([foot + [0.0, 0.044], foot - [0.0, 0.044], [[0.0, 0.0], [0.058, 0.0]]])
    hull = ConvexPolygon.convex_hull(pts)
    assert isinstance(hull, ConvexPolygon) and len(hull.vertices) == 4
    assert hull.area == pytest.approx(0.098 * 0.151, rel=1e-12)
    assert all(hull.signed_distance(p) >= -1e-15 for p in pts)


@pytest.mark.parametrize(
    "points, match",
    [
        ([[0, 0], [1, 0], [0, 0]], "points: fewer than 3 distinct vertices"),
        ([[0, 0], [1, 1], [2, 2], [0.5, 0.5]], "points: vertices are collinear"),
        ([[0, 0], [np.nan, 0], [0, 1]], "points: value is not finite"),
        (np.c_[np.cos(np.arange(17) * 2 * np.pi / 17), np.sin(np.arange(17) * 2 * np.pi / 17)], "points: "),
    ],
)
def test_convex_hull_errors(points, match):
    with pytest.raises(ValueError, match=match):
        ConvexPolygon.convex_hull(points)
