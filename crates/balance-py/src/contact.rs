//! Bindings of `balance_core::contact` (point/plane contacts, friction
//! cones (3.9), torsion (3.11), CoP-in-BoS (4.32), the contact map (5.117)
//! and net wrench (5.118)) and `balance_core::distribution` (section 5.10:
//! weighted generalized inverse (5.114), multi-point pseudoinverse, ZMP
//! distributor (5.115), proportional (5.116), DCM-GI (5.119)-(5.127),
//! VRP-GI, and the replay of the example of section 5.10.4). Re-exported by
//! `humanoid_balance.contact` and `humanoid_balance.distribution`.
//!
//! Wrenches are `[force; moment]` `(6,)` arrays (reactions on the robot,
//! world axes, moments about the contact origin); a contact set holds at
//! most `MAX_CONTACTS` (4) contacts, and per-contact arrays are `(n, ...)`
//! with one row per contact of the set, in insertion order.

use balance_core::contact::{self as ct, Contact, ContactSet, ContactShape, Wrench};
use balance_core::distribution::{
    self as dist, DcmGi, DcmGiOutput, DcmGiSettings, ReplayBodyWrench, ReplayDistributor,
    ReplayGeometry, ZmpDistribution,
};
use balance_core::{Vec2, Vec3};
use nalgebra::Vector6;
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyUntypedArrayMethods};
use numpy::{PyArray1, PyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::{self, ArrayLike, CoreResult, F64Array, ToArray, ToPy};
use crate::polygon::PyConvexPolygon;

/// Capacity of a `ContactSet` built from Python.
pub const MAX_CONTACTS: usize = 4;
pub(crate) type Set = ContactSet<MAX_CONTACTS>;

pub(crate) fn wrench(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Wrench> {
    conv::matrix::<6, 1>(name, obj)
}

fn rows_out<'py, const C: usize>(
    py: Python<'py>,
    rows: &[nalgebra::SVector<f64, C>],
) -> F64Array<'py> {
    conv::dyn_array(
        Array2::from_shape_fn((rows.len(), C), |(i, j)| {
            rows.get(i).map_or(f64::NAN, |r| r[j])
        })
        .into_pyarray(py),
    )
}

/// `(n, C)` rows into `NC` fixed slots (zero-padded); `n` must be the
/// number of contacts of the set.
pub(crate) fn slots<const C: usize>(
    name: &str,
    obj: &Bound<'_, PyAny>,
    n: usize,
) -> PyResult<[nalgebra::SVector<f64, C>; MAX_CONTACTS]> {
    let a = conv::array(name, obj)?;
    if a.shape() != [n, C] {
        return Err(conv::bad_shape(name, &conv::shape_str(&[n, C]), a.shape()));
    }
    let view = a.as_array();
    conv::check_finite(name, view.iter().copied())?;
    let mut out = [nalgebra::SVector::<f64, C>::zeros(); MAX_CONTACTS];
    for (slot, row) in out.iter_mut().zip(view.rows()) {
        *slot = nalgebra::SVector::<f64, C>::from_iterator(row.iter().copied());
    }
    Ok(out)
}

// --- Contact --------------------------------------------------------------------

/// One contact: pose (origin ``position`` ``r_k`` (m, world) and rotation
/// ``R_k`` world-from-contact, column 2 the normal), Coulomb friction
/// ``mu`` (3.9), torsional friction ``gamma`` (m) (3.11), a minimal normal
/// force (N), and a shape: a point, or a plane with a BoS polygon in the
/// contact frame (4.32). Build with ``Contact.plane`` or ``Contact.point``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "Contact", module = "humanoid_balance", frozen)]
#[derive(Clone)]
pub struct PyContact(pub Contact);

crate::broadcast::py_methods! {
    impl PyContact {
        getters {
            /// Friction coefficient ``mu`` (3.9).
            mu: f64 = |s| s.0.mu;
            /// Torsional friction coefficient ``gamma`` (m), (3.11).
            gamma: f64 = |s| s.0.gamma;
            /// Smallest admissible normal force (N).
            min_normal_force: f64 = |s| s.0.min_normal_force;
            /// The BoS polygon of a plane contact (contact frame), None for a point.
            bos: Option<PyConvexPolygon> = |s| match s.0.shape {
                ContactShape::Plane(p) => Some(PyConvexPolygon(p)),
                ContactShape::Point => None,
            };
            /// Whether this is a point contact.
            is_point: bool = |s| s.0.is_point();
        }

        /// A plane contact with base of support ``bos`` (contact frame, m),
        /// e.g. the HOAP-2 foot about the ankle. ``ValueError`` for ``mu <= 0``,
        /// ``gamma < 0`` or a rotation that is not a rotation.
        #[staticmethod]
        #[pyo3(signature = (position, rotation, bos, mu, gamma = 0.0, *, min_normal_force = 0.0))]
        fn plane(
            position: ArrayLike<'_>,
            rotation: ArrayLike<'_>,
            bos: &PyConvexPolygon,
            mu: f64,
            gamma: f64,
            min_normal_force: f64,
        ) -> PyResult<Self> {
            let p = conv::vec3("position", &position)?;
            let r = conv::matrix::<3, 3>("rotation", &rotation)?;
            let c = Contact::plane(p, r, bos.0, mu, gamma).py_err()?;
            c.with_min_normal_force(min_normal_force).py_err().map(Self)
        }

        /// A point contact (force only).
        #[staticmethod]
        #[pyo3(signature = (position, rotation, mu, *, min_normal_force = 0.0))]
        fn point(
            position: ArrayLike<'_>,
            rotation: ArrayLike<'_>,
            mu: f64,
            min_normal_force: f64,
        ) -> PyResult<Self> {
            let p = conv::vec3("position", &position)?;
            let r = conv::matrix::<3, 3>("rotation", &rotation)?;
            let c = Contact::point(p, r, mu).py_err()?;
            c.with_min_normal_force(min_normal_force).py_err().map(Self)
        }

        /// Origin ``r_k`` (m, world), ``(3,)``.
        #[getter]
        fn position<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.0.position.array(py))
        }

        /// Rotation ``R_k`` (world from contact), ``(3, 3)``.
        #[getter]
        fn rotation<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.0.rotation.array(py))
        }

        /// The unit normal (world), ``(3,)``.
        #[getter]
        fn normal<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.0.normal().array(py))
        }

        /// A world wrench in the contact frame (moment about the origin).
        fn to_local<'py>(&self, py: Python<'py>, w: ArrayLike<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.0.to_local(&wrench("w", &w)?).array(py))
        }

        /// A contact-frame wrench in world axes.
        fn to_world<'py>(&self, py: Python<'py>, w_local: ArrayLike<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.0.to_world(&wrench("w_local", &w_local)?).array(py))
        }

        /// ``mu f_n - |f_t|`` (N) of the exact friction cone (3.9); ``>= 0`` inside.
        fn friction_cone_margin(&self, w: ArrayLike<'_>) -> PyResult<f64> {
            Ok(self.0.friction_cone_margin(&wrench("w", &w)?))
        }

        /// Whether the wrench's force is in the exact friction cone (3.9).
        fn in_friction_cone(&self, w: ArrayLike<'_>) -> PyResult<bool> {
            Ok(self.0.in_friction_cone(&wrench("w", &w)?))
        }

        /// Whether ``|m_n| <= gamma f_n`` (3.11).
        fn satisfies_torsion(&self, w: ArrayLike<'_>) -> PyResult<bool> {
            Ok(self.0.satisfies_torsion(&wrench("w", &w)?))
        }

        /// Local CoP ``(-m_y/f_n, m_x/f_n)`` (contact frame, m), None if
        /// ``f_n <= 0``.
        fn cop_local<'py>(
            &self,
            py: Python<'py>,
            w: ArrayLike<'py>,
        ) -> PyResult<Option<F64Array<'py>>> {
            Ok(self.0.cop_local(&wrench("w", &w)?).map(|c| c.array(py)))
        }

        /// The CoP in world coordinates (m), None if ``f_n <= 0``.
        fn cop_world<'py>(
            &self,
            py: Python<'py>,
            w: ArrayLike<'py>,
        ) -> PyResult<Option<F64Array<'py>>> {
            Ok(self.0.cop_world(&wrench("w", &w)?).map(|c| c.array(py)))
        }

        /// Every constraint exactly: (3.9), (3.11), ``f_n >= f_min``, CoP in
        /// the BoS (4.32) (plane) or zero moment (point), with tolerance ``tol``.
        #[pyo3(signature = (w, tol = 1e-9))]
        fn is_admissible(&self, w: ArrayLike<'_>, tol: f64) -> PyResult<bool> {
            Ok(self.0.is_admissible(&wrench("w", &w)?, tol))
        }

        /// The linearized constraints ``A w <= b`` of the contact wrench (world
        /// axes): an inscribed friction pyramid with ``facets`` facets (3.9),
        /// the unilateral row, torsion (3.11) and the BoS rows (4.32, times
        /// ``f_n``) for a plane. Returns ``(A (n, 6), b (n,))``.
        #[pyo3(signature = (facets = 4))]
        fn linear_constraints<'py>(
            &self,
            py: Python<'py>,
            facets: usize,
        ) -> PyResult<(F64Array<'py>, F64Array<'py>)> {
            let rows = self.0.linear_constraints(facets).py_err()?;
            Ok((
                rows_out(py, rows.rows()),
                conv::dyn_array(PyArray1::from_slice(py, rows.offsets())),
            ))
        }

        fn __repr__(&self) -> String {
            let p = self.0.position;
            let kind = if self.0.is_point() { "point" } else { "plane" };
            format!(
                "Contact({kind}, position=[{:?}, {:?}, {:?}], mu={:?}, gamma={:?})",
                p.x, p.y, p.z, self.0.mu, self.0.gamma
            )
        }
    }
}

// --- ContactSet ---------------------------------------------------------------------

/// A set of at most 4 contacts (5.117), each active or not. Per-contact
/// arrays (wrenches ``(n, 6)``, forces ``(n, 3)``, weights) have one row
/// per contact of the set, in the order given.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "ContactSet", module = "humanoid_balance")]
pub struct PyContactSet {
    pub(crate) set: Set,
    n: usize,
}

impl PyContactSet {
    /// Number of contacts (active or not).
    pub(crate) fn count(&self) -> usize {
        self.n
    }
}

crate::broadcast::py_methods! {
    impl PyContactSet {
        getters {
            /// The contacts, in slot order.
            contacts: Vec<PyContact> = |s| (0..s.n)
                .filter_map(|i| s.set.get(i).map(|c| PyContact(*c)))
            .collect();
            /// Number of active contacts.
            active_count: usize = |s| s.set.active_count();
        }

        #[new]
        fn new(contacts: Vec<PyRef<'_, PyContact>>) -> PyResult<Self> {
            let mut set = Set::new();
            for c in &contacts {
                set.insert(c.0).py_err()?;
            }
            Ok(Self {
                set,
                n: contacts.len(),
            })
        }

        /// Number of contacts (active or not).
        fn __len__(&self) -> usize {
            self.n
        }

        /// Activates or deactivates contact ``i``.
        fn set_active(&mut self, i: usize, on: bool) -> PyResult<()> {
            self.set.set_active(i, on).py_err()
        }

        /// Whether contact ``i`` is active.
        fn is_active(&self, i: usize) -> bool {
            self.set.is_active(i)
        }

        /// The blocks ``X_k`` of the contact map ``C_c`` (5.117) about ``r_c``,
        /// ``(n, 6, 6)`` (moment columns zeroed for point contacts, zero for
        /// inactive ones).
        fn contact_map<'py>(&self, py: Python<'py>, r_c: ArrayLike<'py>) -> PyResult<F64Array<'py>> {
            let blocks = self.set.contact_map(&conv::vec3("r_c", &r_c)?);
            let n = self.n;
            let a = Array3::from_shape_fn((n, 6, 6), |(k, i, j)| {
                blocks.get(k).map_or(0.0, |b| b[(i, j)])
            });
            Ok(conv::dyn_array(a.into_pyarray(py)))
        }

        /// The body wrench about ``r_c`` (5.117) of the contact wrenches
        /// ``(n, 6)``.
        fn body_wrench<'py>(
            &self,
            py: Python<'py>,
            wrenches: ArrayLike<'py>,
            r_c: ArrayLike<'py>,
        ) -> PyResult<F64Array<'py>> {
            let w = slots::<6>("wrenches", &wrenches, self.n)?;
            Ok(self
                .set
                .body_wrench(&w, &conv::vec3("r_c", &r_c)?)
                .py_err()?
                .array(py))
        }

        /// The net wrench (5.118) of ``body`` about ``r_c`` given the contact
        /// forces ``(n, 3)``: ``[f_C; m_C - sum_k (r_k - r_C) x f_k]`` (the
        /// sign of docs/errata.md).
        fn net_wrench<'py>(
            &self,
            py: Python<'py>,
            body: ArrayLike<'py>,
            r_c: ArrayLike<'py>,
            forces: ArrayLike<'py>,
        ) -> PyResult<F64Array<'py>> {
            let f = slots::<3>("forces", &forces, self.n)?;
            Ok(self
                .set
                .net_wrench(&wrench("body", &body)?, &conv::vec3("r_c", &r_c)?, &f)
                .py_err()?
                .array(py))
        }

        /// The net CoP of the contact wrenches ``(n, 6)`` on the plane ``z =
        /// ground_z`` (m, world); ``BalanceError`` if the normal force is ~0.
        #[pyo3(signature = (wrenches, ground_z = 0.0))]
        fn net_cop<'py>(
            &self,
            py: Python<'py>,
            wrenches: ArrayLike<'py>,
            ground_z: f64,
        ) -> PyResult<F64Array<'py>> {
            let w = slots::<6>("wrenches", &wrenches, self.n)?;
            Ok(self.set.net_cop(&w, ground_z).py_err()?.array(py))
        }

        /// Whether the body wrench ``body`` about ``r_c`` can be produced by
        /// admissible contact wrenches (linearized constraints, ``facets``
        /// pyramid facets; a dense LP). Returns a dict: ``consistent``,
        /// ``margin`` (the common slack), ``wrenches`` ``(n, 6)``. Releases the
        /// GIL.
        #[pyo3(signature = (body, r_c, facets = 4))]
        fn check_consistency<'py>(
            &self,
            py: Python<'py>,
            body: ArrayLike<'py>,
            r_c: ArrayLike<'py>,
            facets: usize,
        ) -> PyResult<Bound<'py, PyDict>> {
            let b = wrench("body", &body)?;
            let r = conv::vec3("r_c", &r_c)?;
            let set = self.set;
            let c = py
                .detach(move || set.check_consistency(&b, &r, facets))
                .py_err()?;
            let d = PyDict::new(py);
            d.set_item("consistent", c.consistent)?;
            d.set_item("margin", c.margin)?;
            d.set_item(
                "wrenches",
                rows_out(py, c.wrenches.get(..self.n).unwrap_or(&[])),
            )?;
            Ok(d)
        }

        fn __repr__(&self) -> String {
            format!(
                "ContactSet(contacts={}, active={})",
                self.n,
                self.set.active_count()
            )
        }
    }
}

// --- free functions -------------------------------------------------------------------

/// The cross-product matrix ``[v x]`` of a 3-vector.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn skew<'py>(py: Python<'py>, v: ArrayLike<'py>) -> PyResult<F64Array<'py>> {
    Ok(conv::vec3("v", &v)?.cross_matrix().array(py))
}

/// The wrench ``w`` (moment about ``from``) with its moment taken about
/// ``to``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(name = "shift_wrench", signature = (w, from_, to))]
fn shift_wrench<'py>(
    py: Python<'py>,
    w: ArrayLike<'py>,
    from_: ArrayLike<'py>,
    to: ArrayLike<'py>,
) -> PyResult<F64Array<'py>> {
    Ok(ct::shift_wrench(
        &wrench("w", &w)?,
        &conv::vec3("from_", &from_)?,
        &conv::vec3("to", &to)?,
    )
    .array(py))
}

/// The block of one contact in the contact map (5.117), ``[[E, 0],
/// [[(r_k - r_c)x], E]]``, ``(6, 6)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn contact_map_block<'py>(
    py: Python<'py>,
    r_k: ArrayLike<'py>,
    r_c: ArrayLike<'py>,
) -> PyResult<F64Array<'py>> {
    Ok(ct::contact_map_block(&conv::vec3("r_k", &r_k)?, &conv::vec3("r_c", &r_c)?).array(py))
}

/// The CoP (m, world) of a wrench (moment about ``about``) on the plane
/// ``z = ground_z``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (w, about, ground_z = 0.0))]
fn cop_of_wrench<'py>(
    py: Python<'py>,
    w: ArrayLike<'py>,
    about: ArrayLike<'py>,
    ground_z: f64,
) -> PyResult<F64Array<'py>> {
    Ok(
        ct::cop_of_wrench(&wrench("w", &w)?, &conv::vec3("about", &about)?, ground_z)
            .py_err()?
            .array(py),
    )
}

// --- distribution (5.10) ---------------------------------------------------------------

pub(crate) fn wrenches_out<'py>(
    py: Python<'py>,
    w: &[Wrench; MAX_CONTACTS],
    n: usize,
) -> F64Array<'py> {
    rows_out(py, w.get(..n).unwrap_or(&[]))
}

/// Weighted generalized inverse distribution (5.114): ``F = W^-1 C_c^T
/// (C_c W^-1 C_c^T)^-1 (F_C - C_c F_a) + F_a``. ``inv_weights`` ``(n, 6)``
/// is the diagonal of ``W_k^-1`` per contact (``>= 0``; the inverse weights
/// keep the limit of an infinite weight finite, docs/errata.md); ``internal`` the
/// null-space wrenches ``F_a`` ``(n, 6)`` or None. Returns ``(n, 6)`` with
/// ``C_c F = F_C``; ``BalanceError`` (singular) for a rank-deficient map.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (set, body, r_c, inv_weights, *, internal = None))]
fn weighted_gi<'py>(
    py: Python<'py>,
    set: &PyContactSet,
    body: ArrayLike<'py>,
    r_c: ArrayLike<'py>,
    inv_weights: ArrayLike<'py>,
    internal: Option<ArrayLike<'py>>,
) -> PyResult<F64Array<'py>> {
    let w: [Vector6<f64>; MAX_CONTACTS] = slots::<6>("inv_weights", &inv_weights, set.n)?;
    let fa = internal
        .map(|i| slots::<6>("internal", &i, set.n))
        .transpose()?;
    let out = dist::weighted_gi(
        &set.set,
        &wrench("body", &body)?,
        &conv::vec3("r_c", &r_c)?,
        &w,
        fa.as_ref(),
    )
    .py_err()?;
    Ok(wrenches_out(py, &out, set.n))
}

/// The plain pseudoinverse distribution, (5.114) with ``W = E``: splits the
/// load about evenly whatever the CoM (inconsistent with statics, section
/// 5.10). Returns ``(n, 6)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn pseudoinverse<'py>(
    py: Python<'py>,
    set: &PyContactSet,
    body: ArrayLike<'py>,
    r_c: ArrayLike<'py>,
) -> PyResult<F64Array<'py>> {
    let out = dist::pseudoinverse(&set.set, &wrench("body", &body)?, &conv::vec3("r_c", &r_c)?)
        .py_err()?;
    Ok(wrenches_out(py, &out, set.n))
}

fn multi_point<const K: usize>(
    points: ArrayLike<'_>,
    cop: Vec2,
    f_c: Vec3,
    internal: Option<ArrayLike<'_>>,
) -> PyResult<Vec<Vec3>> {
    let p: [Vec3; K] = {
        let a = conv::array("points", &points)?;
        let view = a.as_array();
        conv::check_finite("points", view.iter().copied())?;
        let mut out = [Vec3::zeros(); K];
        for (o, r) in out.iter_mut().zip(view.rows()) {
            *o = Vec3::from_iterator(r.iter().copied());
        }
        out
    };
    let fa: Option<[Vec2; K]> = match internal {
        Some(i) => {
            let a = conv::array("internal", &i)?;
            if a.shape() != [K, 2] {
                return Err(conv::bad_shape(
                    "internal",
                    &conv::shape_str(&[K, 2]),
                    a.shape(),
                ));
            }
            let view = a.as_array();
            conv::check_finite("internal", view.iter().copied())?;
            let mut out = [Vec2::zeros(); K];
            for (o, r) in out.iter_mut().zip(view.rows()) {
                *o = Vec2::from_iterator(r.iter().copied());
            }
            Some(out)
        }
        None => None,
    };
    Ok(dist::multi_point_pseudoinverse(&p, &cop, &f_c, fa.as_ref())
        .py_err()?
        .to_vec())
}

/// Distributes a net force ``f_c`` (N) with a desired net CoP ``cop``
/// ``(x_P, y_P)`` over ``K <= 8`` point contacts ``points`` ``(K, 3)`` by
/// the pseudoinverse solutions of section 5.10.1 (optional internal
/// tangential forces ``internal`` ``(K, 2)``). Returns the forces ``(K, 3)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (points, cop, f_c, *, internal = None))]
fn multi_point_pseudoinverse<'py>(
    py: Python<'py>,
    points: ArrayLike<'py>,
    cop: ArrayLike<'py>,
    f_c: ArrayLike<'py>,
    internal: Option<ArrayLike<'py>>,
) -> PyResult<F64Array<'py>> {
    let shape = conv::shape_of("points", &points)?;
    let cop = conv::vec2("cop", &cop)?;
    let f_c = conv::vec3("f_c", &f_c)?;
    let forces = match shape.as_slice() {
        [1, 3] => multi_point::<1>(points, cop, f_c, internal)?,
        [2, 3] => multi_point::<2>(points, cop, f_c, internal)?,
        [3, 3] => multi_point::<3>(points, cop, f_c, internal)?,
        [4, 3] => multi_point::<4>(points, cop, f_c, internal)?,
        [5, 3] => multi_point::<5>(points, cop, f_c, internal)?,
        [6, 3] => multi_point::<6>(points, cop, f_c, internal)?,
        [7, 3] => multi_point::<7>(points, cop, f_c, internal)?,
        [8, 3] => multi_point::<8>(points, cop, f_c, internal)?,
        s => return Err(conv::bad_shape("points", "(K, 3) with 1 <= K <= 8", s)),
    };
    Ok(rows_out(py, &forces))
}

/// Proportional distribution (5.116) over the two active plane contacts of
/// ``set`` (in the set's order; ``eta`` is the share of the first):
/// ``f_1 = eta f_C``, ``f_2 = (1 - eta) f_C``, moments split by the same
/// ratio about the force-weighted point of the contact origins (the point
/// the chapter leaves open, docs/errata.md). Returns ``(n, 6)`` (zero rows for
/// inactive contacts); ``ValueError`` for a point contact or another number
/// of active contacts.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn proportional<'py>(
    py: Python<'py>,
    set: &PyContactSet,
    body: ArrayLike<'py>,
    r_c: ArrayLike<'py>,
    eta: f64,
) -> PyResult<F64Array<'py>> {
    let out = dist::proportional(
        &set.set,
        &wrench("body", &body)?,
        &conv::vec3("r_c", &r_c)?,
        eta,
    )
    .py_err()?;
    Ok(wrenches_out(py, &out, set.n))
}

/// The statics-consistent ratio for (5.116): the lever rule of the ground
/// projection of ``point`` on the segment of the origins of the two active
/// contacts of ``set`` (``1`` over the first, ``0`` over the second).
/// Returns ``(eta, saturated)``: beyond the segment ``eta`` is clamped to
/// ``[0, 1]`` and ``saturated`` is True.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn eta_lever(set: &PyContactSet, point: ArrayLike<'_>) -> PyResult<(f64, bool)> {
    dist::eta_lever(&set.set, &conv::vec3("point", &point)?).py_err()
}

/// The interval ``(eta_min, eta_max)`` of ratios for which (5.116) keeps
/// both local CoPs in their BoS (4.32) and torsion (3.11), for the two
/// active plane contacts of ``set``; ``BalanceError`` (infeasible) if empty.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn proportional_eta_bounds(
    set: &PyContactSet,
    body: ArrayLike<'_>,
    r_c: ArrayLike<'_>,
) -> PyResult<(f64, f64)> {
    dist::proportional_eta_bounds(&set.set, &wrench("body", &body)?, &conv::vec3("r_c", &r_c)?)
        .py_err()
}

/// Output of ``zmp_distributor``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "ZmpDistribution", module = "humanoid_balance", frozen)]
pub struct PyZmpDistribution {
    out: ZmpDistribution<MAX_CONTACTS>,
    wrenches: Py<PyArrayDyn<f64>>,
    local_cops: Py<PyArrayDyn<f64>>,
}

crate::broadcast::py_methods! {
    impl PyZmpDistribution {
        getters {
            /// Force ratio ``alpha`` of the first active contact.
            alpha: f64 = |s| s.out.alpha;
            /// Whether the net CoP is inside one foot's BoS.
            single_support: bool = |s| s.out.single_support;
        }

        /// Contact wrenches ``(n, 6)`` in the set's order (world axes, moments
        /// about the contact origins; zero rows for inactive contacts).
        #[getter]
        fn wrenches(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
            self.wrenches.clone_ref(py)
        }

        /// Desired net CoP (world), ``(3,)``.
        #[getter]
        fn cop<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.out.cop.array(py))
        }

        /// Desired local CoPs (world), ``(n, 3)`` in the set's order (zero rows
        /// for inactive contacts).
        #[getter]
        fn local_cops(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
            self.local_cops.clone_ref(py)
        }
    }
}

/// ZMP distributor (5.10.2), (5.115) over the two active plane contacts of
/// ``set`` (in the set's order): local CoPs the closest BoS points to the
/// net CoP, force ratio ``alpha = d_2/(d_1 + d_2)`` of the first contact,
/// ankle moments from the local CoPs; the body wrench is reproduced exactly.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn zmp_distributor(
    py: Python<'_>,
    set: &PyContactSet,
    body: ArrayLike<'_>,
    r_c: ArrayLike<'_>,
) -> PyResult<PyZmpDistribution> {
    let out = dist::zmp_distributor(&set.set, &wrench("body", &body)?, &conv::vec3("r_c", &r_c)?)
        .py_err()?;
    Ok(PyZmpDistribution {
        out,
        wrenches: frozen(wrenches_out(py, &out.wrenches, set.n))?,
        local_cops: frozen(rows_out(py, out.local_cops.get(..set.n).unwrap_or(&[])))?,
    })
}

/// An output array made read-only (outputs are built once and shared by
/// every access of the attribute).
pub(crate) fn frozen(a: F64Array<'_>) -> PyResult<Py<PyArrayDyn<f64>>> {
    let kw = PyDict::new(a.py());
    kw.set_item("write", false)?;
    a.call_method("setflags", (), Some(&kw))?;
    Ok(a.unbind())
}

/// Output of ``DcmGi.distribute`` / ``vrp_gi``. Its arrays are built once
/// (read-only; copy them to modify).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "DcmGiOutput", module = "humanoid_balance", frozen)]
pub struct PyDcmGiOutput {
    out: DcmGiOutput<MAX_CONTACTS>,
    wrenches: Py<PyArrayDyn<f64>>,
    shares: Py<PyArrayDyn<f64>>,
    net: Py<PyArrayDyn<f64>>,
}

impl PyDcmGiOutput {
    /// Wraps `out` for a set of `n` contacts, building the arrays once.
    pub(crate) fn new(py: Python<'_>, out: DcmGiOutput<MAX_CONTACTS>, n: usize) -> PyResult<Self> {
        Ok(Self {
            out,
            wrenches: frozen(wrenches_out(py, &out.wrenches, n))?,
            shares: frozen(conv::dyn_array(PyArray1::from_slice(
                py,
                out.shares.get(..n).unwrap_or(&[]),
            )))?,
            net: frozen(out.net.array(py))?,
        })
    }
}

crate::broadcast::py_methods! {
    impl PyDcmGiOutput {
        getters {
            /// Whether the DCM was outside the DS area and was projected onto it.
            saturated: bool = |s| s.out.saturated;
        }

        /// Contact wrenches ``(n, 6)`` in the set's order (on the robot, world
        /// axes, moments about the contact origins; zero rows for inactive
        /// contacts); ``C_c F = F_C``.
        #[getter]
        pub(crate) fn wrenches(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
            self.wrenches.clone_ref(py)
        }

        /// Load shares ``s_k`` (normalized inverse weights, sum 1), ``(n,)``.
        #[getter]
        fn shares(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
            self.shares.clone_ref(py)
        }

        /// The net wrench (5.118) that was distributed, ``(6,)``.
        #[getter]
        fn net(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
            self.net.clone_ref(py)
        }
    }
}

/// DCM generalized inverse body-wrench distribution (5.119)-(5.127):
/// weights from the DCM position relative to the double-support (DS) area
/// spanned by the contacts' DS points. ``DcmGi(ds_offsets=None)``:
/// ``ds_offsets`` ``(n, 2)`` are the ``Delta r_k`` of (5.124), one row per
/// contact of the sets it will be used with, in the set's order (contact
/// frame, m; zero, the default of Fig. 5.23 B, puts the vertex at the
/// ankle/wrist projection), for up to 4 contacts. A set with another number
/// of contacts is a ``ValueError``: offsets belong to slots, so a contact
/// that lifts off is deactivated (``ContactSet.set_active``), never removed
/// from the set.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "DcmGi", module = "humanoid_balance", frozen)]
pub struct PyDcmGi(DcmGi<MAX_CONTACTS>, Option<usize>);

impl PyDcmGi {
    /// `ValueError` unless `set` has one contact per row of `ds_offsets`.
    fn check(&self, set: &PyContactSet) -> PyResult<()> {
        match self.1 {
            Some(n) if n != set.n => Err(PyValueError::new_err(format!(
                "ds_offsets: this DcmGi has offsets for {n} contacts, the set has {}; \
                 offsets belong to the set's slots (deactivate a contact instead of \
                 removing it)",
                set.n
            ))),
            _ => Ok(()),
        }
    }
}

#[cfg_attr(feature = "stub-gen", crate::gen_stub_pymethods)]
#[pymethods]
impl PyDcmGi {
    #[new]
    #[pyo3(signature = (*, ds_offsets = None))]
    fn new(ds_offsets: Option<ArrayLike<'_>>) -> PyResult<Self> {
        let mut s = DcmGiSettings::<MAX_CONTACTS>::default();
        let mut count = None;
        if let Some(o) = ds_offsets {
            let shape = conv::shape_of("ds_offsets", &o)?;
            let n = match shape.as_slice() {
                [n, 2] if (1..=MAX_CONTACTS).contains(n) => *n,
                _ => {
                    return Err(conv::bad_shape(
                        "ds_offsets",
                        &format!("(n, 2) with 1 <= n <= {MAX_CONTACTS}"),
                        &shape,
                    ));
                }
            };
            s.ds_offsets = slots::<2>("ds_offsets", &o, n)?;
            count = Some(n);
        }
        DcmGi::new(s).py_err().map(|g| Self(g, count))
    }

    /// The DS points of the contacts (ground, m), ``(n, 2)``.
    fn ds_points<'py>(&self, py: Python<'py>, set: &PyContactSet) -> PyResult<F64Array<'py>> {
        self.check(set)?;
        let p = self.0.ds_points(&set.set).py_err()?;
        Ok(rows_out(py, p.get(..set.n).unwrap_or(&[])))
    }

    /// Load shares at the DCM ``r_x`` and whether it was projected onto
    /// the DS area: ``(shares (n,), saturated)``.
    fn shares<'py>(
        &self,
        py: Python<'py>,
        set: &PyContactSet,
        r_x: ArrayLike<'py>,
    ) -> PyResult<(F64Array<'py>, bool)> {
        self.check(set)?;
        let (s, sat) = self
            .0
            .shares(&set.set, &conv::vec3("r_x", &r_x)?)
            .py_err()?;
        Ok((
            conv::dyn_array(PyArray1::from_slice(py, s.get(..set.n).unwrap_or(&[]))),
            sat,
        ))
    }

    /// The inverse weights ``W_k^-1`` (diagonals, ``(n, 6)``) at the DCM.
    fn inverse_weights<'py>(
        &self,
        py: Python<'py>,
        set: &PyContactSet,
        r_x: ArrayLike<'py>,
    ) -> PyResult<F64Array<'py>> {
        self.check(set)?;
        let w = self
            .0
            .inverse_weights(&set.set, &conv::vec3("r_x", &r_x)?)
            .py_err()?;
        Ok(rows_out(py, w.get(..set.n).unwrap_or(&[])))
    }

    /// Distributes the body wrench ``body`` about ``r_c`` with the DCM
    /// ``r_x``: (5.119)-(5.127).
    fn distribute(
        &self,
        py: Python<'_>,
        set: &PyContactSet,
        body: ArrayLike<'_>,
        r_c: ArrayLike<'_>,
        r_x: ArrayLike<'_>,
    ) -> PyResult<PyDcmGiOutput> {
        self.check(set)?;
        let out = self
            .0
            .distribute(
                &set.set,
                &wrench("body", &body)?,
                &conv::vec3("r_c", &r_c)?,
                &conv::vec3("r_x", &r_x)?,
            )
            .py_err()?;
        PyDcmGiOutput::new(py, out, set.n)
    }

    /// The DCM-GI weights in the weighted generalized inverse (5.114) of
    /// the full contact map, with optional internal wrenches ``(n, 6)``.
    #[pyo3(signature = (set, body, r_c, r_x, *, internal = None))]
    fn distribute_full_map<'py>(
        &self,
        py: Python<'py>,
        set: &PyContactSet,
        body: ArrayLike<'py>,
        r_c: ArrayLike<'py>,
        r_x: ArrayLike<'py>,
        internal: Option<ArrayLike<'py>>,
    ) -> PyResult<F64Array<'py>> {
        self.check(set)?;
        let fa = internal
            .map(|i| slots::<6>("internal", &i, set.n))
            .transpose()?;
        let out = self
            .0
            .distribute_full_map(
                &set.set,
                &wrench("body", &body)?,
                &conv::vec3("r_c", &r_c)?,
                &conv::vec3("r_x", &r_x)?,
                fa.as_ref(),
            )
            .py_err()?;
        Ok(wrenches_out(py, &out, set.n))
    }
}

/// VRP generalized inverse (section 5.10.5): the DCM-GI with the VRP in
/// place of the DCM and the minimal DS area.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn vrp_gi(
    py: Python<'_>,
    set: &PyContactSet,
    body: ArrayLike<'_>,
    r_c: ArrayLike<'_>,
    r_vrp: ArrayLike<'_>,
) -> PyResult<PyDcmGiOutput> {
    let out = dist::vrp_gi(
        &set.set,
        &wrench("body", &body)?,
        &conv::vec3("r_c", &r_c)?,
        &conv::vec3("r_vrp", &r_vrp)?,
    )
    .py_err()?;
    PyDcmGiOutput::new(py, out, set.n)
}

/// The raw two-contact weights ``[w_R, w_L]`` of (5.123) at the
/// horizontal point ``x`` for the DS points ``ds_r``, ``ds_l`` (singular,
/// zero, on the DS boundary; loads go with the other contact's weight).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn raw_weights_two(
    x: ArrayLike<'_>,
    ds_r: ArrayLike<'_>,
    ds_l: ArrayLike<'_>,
) -> PyResult<(f64, f64)> {
    let [a, b] = dist::raw_weights_two(
        &conv::vec2("x", &x)?,
        &conv::vec2("ds_r", &ds_r)?,
        &conv::vec2("ds_l", &ds_l)?,
    );
    Ok((a, b))
}

/// The geometry, mass and models of the replay of the multicontact example
/// of section 5.10.4 (the chapter does not give the geometry; the defaults
/// are the reconstruction of docs/errata.md). Keyword arguments, each
/// defaulting to the reconstruction: ``left_ankle``, ``right_ankle``,
/// ``hand`` ``(3,)`` (world, m), ``hand_tilt`` (rad, the hand surface's
/// inclination about the world ``x`` axis), ``foot_bos`` ``(x_max, x_min,
/// y_max, y_min)`` (m, about the ankle), ``waypoints`` ``(3, 3)`` (the DCM
/// at ``REPLAY_T0``, ``REPLAY_T1``, ``REPLAY_T2``), ``mass`` (kg),
/// ``com_height`` (m), ``body_wrench`` (``"quasi_static"``: gravity's
/// reaction; ``"inertial"``: plus the CoM's acceleration along the DCM
/// spline) and ``distributor`` (``"dcm_gi"`` or ``"vrp_gi"``).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "ReplayGeometry", module = "humanoid_balance", frozen)]
#[derive(Clone, Copy)]
pub struct PyReplayGeometry(ReplayGeometry);

fn body_wrench_name(b: ReplayBodyWrench) -> &'static str {
    match b {
        ReplayBodyWrench::QuasiStatic => "quasi_static",
        ReplayBodyWrench::Inertial => "inertial",
    }
}

fn distributor_name(d: ReplayDistributor) -> &'static str {
    match d {
        ReplayDistributor::DcmGi => "dcm_gi",
        ReplayDistributor::VrpGi => "vrp_gi",
    }
}

crate::broadcast::py_methods! {
    impl PyReplayGeometry {
        getters {
            /// Inclination of the hand's surface about the world ``x`` axis (rad).
            hand_tilt: f64 = |s| s.0.hand_tilt;
            /// Robot mass (kg).
            mass: f64 = |s| s.0.mass;
            /// CoM height above the ground (m).
            com_height: f64 = |s| s.0.com_height;
            /// ``"quasi_static"`` or ``"inertial"``.
            body_wrench: &'static str = |s| body_wrench_name(s.0.body_wrench);
            /// ``"dcm_gi"`` or ``"vrp_gi"``.
            distributor: &'static str = |s| distributor_name(s.0.distributor);
        }

        #[new]
        #[pyo3(signature = (*, left_ankle = None, right_ankle = None, hand = None, hand_tilt = None, foot_bos = None, waypoints = None, mass = None, com_height = None, body_wrench = None, distributor = None))]
        #[allow(clippy::too_many_arguments)]
        fn new(
            left_ankle: Option<ArrayLike<'_>>,
            right_ankle: Option<ArrayLike<'_>>,
            hand: Option<ArrayLike<'_>>,
            hand_tilt: Option<f64>,
            foot_bos: Option<ArrayLike<'_>>,
            waypoints: Option<ArrayLike<'_>>,
            mass: Option<f64>,
            com_height: Option<f64>,
            body_wrench: Option<&str>,
            distributor: Option<&str>,
        ) -> PyResult<Self> {
            let mut g = ReplayGeometry::default();
            if let Some(x) = left_ankle {
                g.left_ankle = conv::vec3("left_ankle", &x)?;
            }
            if let Some(x) = right_ankle {
                g.right_ankle = conv::vec3("right_ankle", &x)?;
            }
            if let Some(x) = hand {
                g.hand = conv::vec3("hand", &x)?;
            }
            if let Some(x) = hand_tilt {
                g.hand_tilt = conv::finite("hand_tilt", x)?;
            }
            if let Some(x) = foot_bos {
                g.foot_bos = conv::fixed::<4>("foot_bos", &x)?;
            }
            if let Some(x) = waypoints {
                let w = conv::matrix::<3, 3>("waypoints", &x)?;
                g.waypoints = [
                    w.row(0).transpose(),
                    w.row(1).transpose(),
                    w.row(2).transpose(),
                ];
            }
            if let Some(x) = mass {
                g.mass = conv::finite("mass", x)?;
            }
            if let Some(x) = com_height {
                g.com_height = conv::finite("com_height", x)?;
            }
            if let Some(b) = body_wrench {
                g.body_wrench = match b {
                    "quasi_static" => ReplayBodyWrench::QuasiStatic,
                    "inertial" => ReplayBodyWrench::Inertial,
                    other => {
                        return Err(PyValueError::new_err(format!(
                            "body_wrench: expected 'quasi_static' or 'inertial', got {other:?}"
                        )));
                    }
                };
            }
            if let Some(d) = distributor {
                g.distributor = match d {
                    "dcm_gi" => ReplayDistributor::DcmGi,
                    "vrp_gi" => ReplayDistributor::VrpGi,
                    other => {
                        return Err(PyValueError::new_err(format!(
                            "distributor: expected 'dcm_gi' or 'vrp_gi', got {other:?}"
                        )));
                    }
                };
            }
            // Validated like the replay itself (one sample at the start).
            dist::replay_sample(&g, dist::REPLAY_T0).py_err()?;
            Ok(Self(g))
        }

        /// Left ankle projection (world, m), ``(3,)``.
        #[getter]
        fn left_ankle<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.0.left_ankle.array(py))
        }

        /// Right ankle projection (world, m), ``(3,)``.
        #[getter]
        fn right_ankle<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.0.right_ankle.array(py))
        }

        /// Hand contact point (world, m), ``(3,)``.
        #[getter]
        fn hand<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.0.hand.array(py))
        }

        /// Foot BoS ``(x_max, x_min, y_max, y_min)`` about the ankle (m), ``(4,)``.
        #[getter]
        fn foot_bos<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            conv::dyn_array(PyArray1::from_slice(py, &self.0.foot_bos))
        }

        /// DCM waypoints at ``REPLAY_T0``, ``REPLAY_T1``, ``REPLAY_T2`` (m), ``(3, 3)``.
        #[getter]
        fn waypoints<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            rows_out(py, &self.0.waypoints)
        }

        fn __repr__(&self) -> String {
            format!(
                "ReplayGeometry(mass={:?}, com_height={:?}, body_wrench={:?}, distributor={:?})",
                self.0.mass,
                self.0.com_height,
                body_wrench_name(self.0.body_wrench),
                distributor_name(self.0.distributor)
            )
        }
    }
}

fn geometry_of(g: Option<&PyReplayGeometry>) -> ReplayGeometry {
    g.map_or_else(ReplayGeometry::default, |g| g.0)
}

fn replay_dict<'py>(py: Python<'py>, s: &dist::ReplaySample) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", s.t)?;
    d.set_item("dcm", s.dcm.to_py(py)?)?;
    d.set_item("forces", rows_out(py, &s.forces))?;
    d.set_item("moments", rows_out(py, &s.moments))?;
    d.set_item("shares", PyArray1::from_slice(py, &s.shares))?;
    d.set_item("contacts", s.contacts)?;
    Ok(d)
}

/// One sample of the replay of the multicontact example of section 5.10.4
/// at time ``t`` (s) for ``geometry`` (a ``ReplayGeometry``; default the
/// reconstruction of docs/errata.md): a dict with ``t``, ``dcm`` ``(3,)``,
/// ``forces`` and ``moments`` ``(3, 3)`` (world axes, moments about each
/// contact origin), ``shares`` ``(3,)``, all in the order ``[left foot,
/// right foot, hand]``, and ``contacts`` (number of contacts in the set: 3
/// triple, 2 double, 1 single support).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (t, *, geometry = None))]
fn replay_sample<'py>(
    py: Python<'py>,
    t: f64,
    geometry: Option<PyRef<'py, PyReplayGeometry>>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = dist::replay_sample(&geometry_of(geometry.as_deref()), t).py_err()?;
    replay_dict(py, &s)
}

/// ``n`` samples of the replay of section 5.10.4 between ``t_start`` and
/// ``t_end`` (s) for ``geometry`` (default the reconstruction): a dict of
/// arrays ``t`` ``(n,)``, ``dcm`` ``(n, 3)``, ``forces`` and ``moments``
/// ``(n, 3, 3)``, ``shares`` ``(n, 3)`` (contacts in the order ``[left foot,
/// right foot, hand]``), ``contacts`` ``(n,)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (t_start = dist::REPLAY_T0 - 1.0, t_end = dist::REPLAY_T2 + 1.0, n = 801, *, geometry = None))]
fn sample_replay<'py>(
    py: Python<'py>,
    t_start: f64,
    t_end: f64,
    n: usize,
    geometry: Option<PyRef<'py, PyReplayGeometry>>,
) -> PyResult<Bound<'py, PyDict>> {
    let g = geometry_of(geometry.as_deref());
    let first = dist::replay_sample(&g, conv::finite("t_start", t_start)?).py_err()?;
    let mut out = vec![first; n.max(2)];
    let m = dist::sample_replay(&g, t_start, t_end, &mut out).py_err()?;
    let s = out.get(..m).unwrap_or(&[]);
    let per_contact = |f: fn(&dist::ReplaySample) -> &[Vec3; 3]| {
        Array3::from_shape_fn((m, 3, 3), |(i, k, j)| {
            s.get(i)
                .and_then(|x| f(x).get(k))
                .map_or(f64::NAN, |v| v[j])
        })
        .into_pyarray(py)
    };
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_vec(py, s.iter().map(|x| x.t).collect()))?;
    d.set_item(
        "dcm",
        Array2::from_shape_fn((m, 3), |(i, j)| s.get(i).map_or(f64::NAN, |x| x.dcm[j]))
            .into_pyarray(py),
    )?;
    d.set_item("forces", per_contact(|x| &x.forces))?;
    d.set_item("moments", per_contact(|x| &x.moments))?;
    d.set_item(
        "shares",
        Array2::from_shape_fn((m, 3), |(i, k)| {
            s.get(i)
                .and_then(|x| x.shares.get(k))
                .copied()
                .unwrap_or(f64::NAN)
        })
        .into_pyarray(py),
    )?;
    d.set_item(
        "contacts",
        PyArray1::from_vec(py, s.iter().map(|x| x.contacts).collect()),
    )?;
    Ok(d)
}

/// Registers the classes and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::add!(m;
        constants: MAX_CONTACTS: usize = MAX_CONTACTS, REPLAY_T0: f64 = dist::REPLAY_T0,
            REPLAY_T1: f64 = dist::REPLAY_T1, REPLAY_T2: f64 = dist::REPLAY_T2;
    );
    m.add_class::<PyContact>()?;
    m.add_class::<PyContactSet>()?;
    m.add_class::<PyZmpDistribution>()?;
    m.add_class::<PyDcmGi>()?;
    m.add_class::<PyDcmGiOutput>()?;
    m.add_class::<PyReplayGeometry>()?;
    m.add_function(wrap_pyfunction!(skew, m)?)?;
    m.add_function(wrap_pyfunction!(shift_wrench, m)?)?;
    m.add_function(wrap_pyfunction!(contact_map_block, m)?)?;
    m.add_function(wrap_pyfunction!(cop_of_wrench, m)?)?;
    m.add_function(wrap_pyfunction!(weighted_gi, m)?)?;
    m.add_function(wrap_pyfunction!(pseudoinverse, m)?)?;
    m.add_function(wrap_pyfunction!(multi_point_pseudoinverse, m)?)?;
    m.add_function(wrap_pyfunction!(proportional, m)?)?;
    m.add_function(wrap_pyfunction!(eta_lever, m)?)?;
    m.add_function(wrap_pyfunction!(proportional_eta_bounds, m)?)?;
    m.add_function(wrap_pyfunction!(zmp_distributor, m)?)?;
    m.add_function(wrap_pyfunction!(vrp_gi, m)?)?;
    m.add_function(wrap_pyfunction!(raw_weights_two, m)?)?;
    m.add_function(wrap_pyfunction!(replay_sample, m)?)?;
    m.add_function(wrap_pyfunction!(sample_replay, m)?)?;
    Ok(())
}
