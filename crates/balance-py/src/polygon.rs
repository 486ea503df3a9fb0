//! `humanoid_balance.ConvexPolygon`: the base of support and the regions
//! derived from it, `B r <= c` of (4.32).

use balance_core::Vec2;
use balance_core::math::ConvexPolygon;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyType;

use crate::broadcast::{Broadcast, Out};
use crate::conv::{self, ArrayLike, Field, Points, ToPy};

/// A convex polygon in the ground plane (m), stored as its vertices
/// (counter-clockwise) and as the half-plane form ``B r <= c`` of (4.32),
/// (5.13): row ``i`` of ``B`` is the outward unit normal of edge ``i`` (from
/// vertex ``i`` to vertex ``i + 1``) and ``c[i]`` its offset, so
/// ``c[i] - B[i] @ r`` is the distance of ``r`` to the line of edge ``i``
/// (positive inside).
///
/// ``ConvexPolygon(vertices)`` takes an ``(n, 2)`` array in either
/// orientation; repeated vertices and vertices in the middle of an edge are
/// dropped. At most ``MAX_VERTICES`` (16) vertices. Raises ``ValueError``
/// ("vertices: ...") for fewer than three distinct vertices, collinear,
/// non-convex, too many or non-finite vertices.
///
/// Point arguments ``r`` of the query methods accept one point ``(2,)``
/// (scalar or ``(2,)`` result) or a batch ``(n, 2)`` (``(n,)`` or ``(n, 2)``
/// result), which is convenient for plotting. Non-finite points raise
/// ``ValueError``.
///
/// Example: the HOAP-2 foot about the ankle, (58, -40, 31.5, -31.5) mm
/// (section 5.10.4)::
///
///     >>> foot = ConvexPolygon.rectangle(-0.040, 0.058, -0.0315, 0.0315)
///     >>> round(foot.signed_distance([0.05, 0.0]), 6)
///     0.008
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "ConvexPolygon", module = "humanoid_balance", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyConvexPolygon(pub ConvexPolygon);

impl ToPy for ConvexPolygon {
    type Stub = PyConvexPolygon;
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(Bound::new(py, PyConvexPolygon(*self))?.into_any())
    }
}

impl Field<ConvexPolygon> for PyRef<'_, PyConvexPolygon> {
    fn core(self) -> PyResult<ConvexPolygon> {
        Ok(self.0)
    }
}

impl Field<Option<ConvexPolygon>> for PyRef<'_, PyConvexPolygon> {
    fn core(self) -> PyResult<Option<ConvexPolygon>> {
        Ok(Some(self.0))
    }
}

impl PyConvexPolygon {
    /// The HOAP-2 foot about the ankle, (58, -40, 31.5, -31.5) mm (section
    /// 5.10.4), the default BoS of the 2D stabilizers.
    pub(crate) fn hoap2_foot() -> PyResult<ConvexPolygon> {
        ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315)
            .map_err(|e| conv::polygon_err("bos", e))
    }
}

/// Applies `f` to one point (a single result) or to each point of a batch
/// (an array of the results, one row per point), like a broadcast
/// ([`Out`]).
fn points_map<'py, O: Out>(
    py: Python<'py>,
    r: Points,
    f: impl Fn(&Vec2) -> PyResult<O>,
) -> PyResult<Broadcast<'py, O>> {
    let value = match r {
        Points::One(p) => f(&p)?.one(py)?,
        Points::Many(ps) => {
            let mut acc = O::acc(ps.len());
            for p in &ps {
                f(p)?.push(&mut acc);
            }
            O::many(acc, py, &[ps.len()])?
        }
    };
    Ok(Broadcast::new(value))
}

crate::broadcast::py_methods! {
    impl PyConvexPolygon {
        getters {
            /// Area (m^2).
            area: f64 = |s| s.0.area();
        }

        #[new]
        #[pyo3(signature = (vertices))]
        fn new(vertices: ArrayLike<'_>) -> PyResult<Self> {
            let pts = conv::points2("vertices", &vertices)?;
            ConvexPolygon::from_vertices(&pts)
                .map(Self)
                .map_err(|e| conv::polygon_err("vertices", e))
        }

        /// The axis-aligned rectangle ``x_min <= x <= x_max``,
        /// ``y_min <= y <= y_max`` (m). The HOAP-2 foot BoS about the ankle,
        /// (58, -40, 31.5, -31.5) mm of section 5.10.4, is
        /// ``rectangle(-0.040, 0.058, -0.0315, 0.0315)``. Raises ``ValueError``
        /// for non-finite bounds or an empty rectangle.
        #[staticmethod]
        fn rectangle(x_min: f64, x_max: f64, y_min: f64, y_max: f64) -> PyResult<Self> {
            conv::finite("x_min", x_min)?;
            conv::finite("x_max", x_max)?;
            conv::finite("y_min", y_min)?;
            conv::finite("y_max", y_max)?;
            ConvexPolygon::rectangle(x_min, x_max, y_min, y_max)
                .map(Self)
                .map_err(|e| conv::polygon_err("rectangle", e))
        }

        /// The convex hull of ``points`` (an ``(n, 2)`` array in any order;
        /// duplicates, interior points and points on an edge allowed), e.g. the
        /// support polygon of both soles' corners. Raises ``ValueError`` for
        /// non-finite points, fewer than three distinct points, points on one
        /// line, or a hull of more than 16 vertices.
        #[classmethod]
        fn convex_hull(_cls: &Bound<'_, PyType>, points: ArrayLike<'_>) -> PyResult<Self> {
            let pts = conv::points2("points", &points)?;
            ConvexPolygon::convex_hull(&pts)
                .map(Self)
                .map_err(|e| match e {
                    balance_core::Error::Polygon(p) => conv::polygon_err("points", p),
                    other => conv::err(other),
                })
        }

        /// Vertices, counter-clockwise, as an ``(n, 2)`` array (m).
        #[getter]
        fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
            conv::out_points(py, self.0.vertices())
        }

        /// ``B`` of (4.32): the outward unit edge normals, ``(n, 2)``.
        #[getter(B)]
        fn normals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
            conv::out_points(py, self.0.normals())
        }

        /// ``c`` of (4.32): the edge offsets (m), ``(n,)``; ``B r <= c`` inside.
        #[getter(c)]
        fn offsets<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
            PyArray1::from_slice(py, self.0.offsets())
        }

        /// Area centroid (m), ``(2,)``.
        #[getter]
        fn centroid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
            conv::out_vec2(py, &self.0.centroid())
        }

        /// Whether ``r`` satisfies ``B r <= c`` of (4.32) (boundary included).
        /// ``r``: ``(2,)`` -> bool, ``(n, 2)`` -> ``(n,)`` bool array.
        fn contains<'py>(&self, py: Python<'py>, r: ArrayLike<'py>) -> PyResult<Broadcast<'py, bool>> {
            points_map(py, conv::points("r", &r)?, |p| Ok(self.0.contains(p)))
        }

        /// Signed Euclidean distance (m) from ``r`` to the boundary: positive
        /// inside, negative outside. With the xCoM as ``r`` this is the 2D
        /// dynamic stability margin (5.4), Fig. 5.4.
        /// ``r``: ``(2,)`` -> float, ``(n, 2)`` -> ``(n,)``.
        fn signed_distance<'py>(
            &self,
            py: Python<'py>,
            r: ArrayLike<'py>,
        ) -> PyResult<Broadcast<'py, f64>> {
            points_map(py, conv::points("r", &r)?, |p| {
                Ok(self.0.signed_distance(p))
            })
        }

        /// The boundary point closest to ``r`` (inside or outside), m.
        /// ``r``: ``(2,)`` -> ``(2,)``, ``(n, 2)`` -> ``(n, 2)``.
        fn closest_boundary_point<'py>(
            &self,
            py: Python<'py>,
            r: ArrayLike<'py>,
        ) -> PyResult<Broadcast<'py, Vec2>> {
            points_map(py, conv::points("r", &r)?, |p| {
                Ok(self.0.closest_boundary_point(p))
            })
        }

        /// Euclidean projection onto the polygon: ``r`` itself inside, the
        /// closest boundary point outside (the BoS limiter of Fig. 5.12).
        /// ``r``: ``(2,)`` -> ``(2,)``, ``(n, 2)`` -> ``(n, 2)``.
        fn project<'py>(&self, py: Python<'py>, r: ArrayLike<'py>) -> PyResult<Broadcast<'py, Vec2>> {
            points_map(py, conv::points("r", &r)?, |p| Ok(self.0.project(p)))
        }

        /// Distance (m) from ``r`` along ``direction`` (any nonzero length) to
        /// the boundary: the largest ``t`` with ``r + t d/|d|`` in the polygon,
        /// for ``r`` inside (the directional margin of section 5.3.2). For ``r``
        /// outside, the parameter where the ray leaves the last half-plane it
        /// faces (negative when the polygon lies behind).
        /// ``r``: ``(2,)`` -> float, ``(n, 2)`` -> ``(n,)``. Raises
        /// ``ValueError`` for a zero ``direction``.
        fn distance_along<'py>(
            &self,
            py: Python<'py>,
            r: ArrayLike<'py>,
            direction: ArrayLike<'py>,
        ) -> PyResult<Broadcast<'py, f64>> {
            let pts = conv::points("r", &r)?;
            let d = conv::vec2("direction", &direction)?;
            points_map(py, pts, |p| {
                self.0
                    .distance_along(p, &d)
                    .ok_or_else(|| PyValueError::new_err("direction: must be nonzero"))
            })
        }

        /// Support function ``max over r in P of d . r``.
        /// ``d``: ``(2,)`` -> float, ``(n, 2)`` -> ``(n,)``.
        fn support<'py>(&self, py: Python<'py>, d: ArrayLike<'py>) -> PyResult<Broadcast<'py, f64>> {
            points_map(py, conv::points("d", &d)?, |p| Ok(self.0.support(p)))
        }

        /// Every edge moved outward by ``margin`` (m; inward when negative),
        /// corners mitered: ``B r <= c + margin``. For a rectangle this is the
        /// LRWP enlargement (5.62) by ``x_RW^max`` in each horizontal direction.
        /// Raises ``ValueError`` if the polygon degenerates (too large a
        /// negative margin).
        fn enlarged(&self, margin: f64) -> PyResult<Self> {
            conv::finite("margin", margin)?;
            self.0
                .enlarged(margin)
                .map(Self)
                .map_err(|e| conv::polygon_err("margin", format_args!("the polygon degenerates ({e})")))
        }

        /// The polygon moved by ``d`` (m), ``(2,)``.
        fn translated(&self, d: ArrayLike<'_>) -> PyResult<Self> {
            let d = conv::vec2("d", &d)?;
            self.0
                .translated(&d)
                .map(Self)
                .map_err(|e| conv::polygon_err("d", e))
        }

        /// Minkowski sum ``self + other`` (exact), e.g. the LRWP capture region:
        /// the BoS plus the set of CMP offsets the centroidal moment can make
        /// (5.59), (5.62). Raises ``BalanceError`` if the sum has more than
        /// ``MAX_VERTICES`` vertices (the inputs are valid polygons, so capacity
        /// is the only way this can fail).
        fn minkowski_sum(&self, other: &Self) -> PyResult<Self> {
            self.0
                .minkowski_sum(&other.0)
                .map(Self)
                .map_err(|e| conv::balance_error("capacity_exceeded", format!("minkowski_sum: {e}")))
        }

        /// Number of vertices (= edges = rows of ``B``).
        fn __len__(&self) -> usize {
            self.0.len()
        }

        fn __repr__(&self) -> String {
            let vs: Vec<String> = self
                .0
                .vertices()
                .iter()
                .map(|v| format!("[{:?}, {:?}]", v.x, v.y))
                .collect();
            format!("ConvexPolygon([{}])", vs.join(", "))
        }

        fn __reduce__<'py>(
            slf: &Bound<'py, Self>,
        ) -> (Bound<'py, PyAny>, (Bound<'py, PyArray2<f64>>,)) {
            let cls = slf.get_type().into_any();
            (cls, (conv::out_points(slf.py(), slf.get().0.vertices()),))
        }
    }
}
