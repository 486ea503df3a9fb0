//! Bindings of `balance_core::optimize` (5.14): the contact-wrench QP of
//! 5.14.3, (5.177)-(5.181), on the dense allocation-free Goldfarb-Idnani
//! backend for two contacts (linearized friction cones) and on the clarabel
//! backend (exact second-order cones), and the generic dense QP solver
//! `DenseQp`. Re-exported by `humanoid_balance.optimize`.

use balance_core::contact::ContactSet;
use balance_core::optimize::{
    ConicSettings, ConicWrenchQp, DenseQp, DenseQpSettings, QpInfo, QpProblem, QpStatus,
    Relaxation, TwoFootDenseWrenchQp, WrenchBackend, WrenchProblem, WrenchSettings, WrenchSolution,
    WrenchStatus,
};
use balance_core::{Vec2, Vec3};
use nalgebra::SMatrix;
use numpy::ndarray::{Array2, ArrayView1, ArrayView2};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArrayLike1, PyArrayLike2, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::contact::PyContactSet;
use crate::conv::{self, ArrayLike, Converted, CoreResult, F64Array, ToArray};

/// Result of ``TwoFootWrenchQp.solve``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "WrenchSolution", module = "humanoid_balance", frozen)]
pub struct PyWrenchSolution(WrenchSolution<2>);

crate::broadcast::py_methods! {
    impl PyWrenchSolution {
        getters {
            /// ``"solved"`` (strict (5.180)), ``"relaxed"`` ((5.181)),
            /// ``"infeasible"``, ``"iteration_limit"`` or ``"numerical_failure"``.
            status: &'static str = |s| match s.0.status {
                WrenchStatus::Solved => "solved",
                WrenchStatus::Relaxed => "relaxed",
                WrenchStatus::Infeasible => "infeasible",
                WrenchStatus::IterationLimit => "iteration_limit",
                WrenchStatus::NumericalFailure => "numerical_failure",
            };
            /// Objective ``c_CW + c_CoP`` (plus ``c_SD`` when relaxed): the true
            /// value of (5.180)/(5.181), constant term included.
            objective: f64 = |s| s.0.objective;
            /// Largest violation of the constraint rows (N or N m).
            max_violation: f64 = |s| s.0.max_violation;
            /// Solver iterations (both attempts when a fallback happened).
            iterations: usize = |s| s.0.iterations;
            /// Active inequality rows at the solution.
            active_inequalities: usize = |s| s.0.active_inequalities;
        }

        /// Contact wrenches ``(2, 6)`` (N, N m) acting on the robot, in
        /// world-aligned axes with the moment about each contact origin (as every
        /// wrench of ``humanoid_balance.contact``; ``Contact.to_local`` gives the
        /// contact-frame wrench); zero unless solved or relaxed.
        #[getter]
        fn wrenches<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            let w = &self.0.wrenches;
            conv::dyn_array(
                Array2::from_shape_fn((2, 6), |(i, j)| w.get(i).map_or(f64::NAN, |x| x[j]))
                    .into_pyarray(py),
            )
        }

        /// ``sum_k C_k F_k - F_C^ref`` ``(6,)`` (world-aligned axes, moment about
        /// ``reference_point``): zero (to tolerance) when solved.
        #[getter]
        fn body_wrench_error<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.0.body_wrench_error.array(py))
        }

        fn __repr__(&self) -> String {
            format!(
                "WrenchSolution(status={:?}, objective={:?}, iterations={})",
                self.status(),
                self.0.objective,
                self.0.iterations
            )
        }
    }
}

fn relaxation(s: &str) -> PyResult<Relaxation> {
    match s {
        "never" => Ok(Relaxation::Never),
        "on_infeasible" => Ok(Relaxation::OnInfeasible),
        "always" => Ok(Relaxation::Always),
        other => Err(PyValueError::new_err(format!(
            "relaxation: expected 'never', 'on_infeasible' or 'always', got {other:?}"
        ))),
    }
}

/// The two-foot contact-wrench QP of section 5.14.3 on the dense
/// Goldfarb-Idnani backend (the algorithm of QuadProg++ used for Table
/// 5.3; warm-started, allocation-free per solve): minimize the wrench cost
/// ``c_CW`` plus the CoP tracking ``c_CoP`` (5.179) subject to the body
/// wrench (F_SD, (5.117)), inscribed friction pyramids (F_FC), torsion
/// (F_FT), CoP in the BoS (F_BoS, (4.32)) and the minimum normal forces;
/// the relaxed form (5.181) replaces F_SD by a penalty.
///
/// Keyword arguments (defaults of the core): ``force_weight`` (3, 1/N^2,
/// 1e-3 each), ``moment_weight`` (3, 1/(N m)^2, 1 each), ``cop_weight``
/// (10), ``sd_weight`` (6, 1e3 each), ``facets`` (4), ``relaxation``
/// (``"on_infeasible"``, ``"never"``, ``"always"``), and the QP's
/// ``max_iterations`` (200), ``feasibility_tolerance`` (1e-9),
/// ``dependency_tolerance`` (1e-12), ``warm_start`` (True).
///
/// Wrenches are ``[f; m]``; the body wrench is in world-aligned axes about
/// ``reference_point``; each solved contact wrench acts on the robot, in
/// world-aligned axes with the moment about its contact origin (the
/// convention of ``humanoid_balance.contact``).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "TwoFootWrenchQp", module = "humanoid_balance")]
pub struct PyTwoFootWrenchQp(Box<TwoFootDenseWrenchQp>);

#[cfg_attr(feature = "stub-gen", crate::gen_stub_pymethods)]
#[pymethods]
impl PyTwoFootWrenchQp {
    #[new]
    #[pyo3(signature = (*, force_weight = None, moment_weight = None, cop_weight = None, sd_weight = None, facets = None, relaxation = None, max_iterations = None, feasibility_tolerance = None, dependency_tolerance = None, warm_start = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        force_weight: Option<ArrayLike<'_>>,
        moment_weight: Option<ArrayLike<'_>>,
        cop_weight: Option<f64>,
        sd_weight: Option<ArrayLike<'_>>,
        facets: Option<usize>,
        relaxation: Option<&str>,
        max_iterations: Option<usize>,
        feasibility_tolerance: Option<f64>,
        dependency_tolerance: Option<f64>,
        warm_start: Option<bool>,
    ) -> PyResult<Self> {
        let s = wrench_settings(
            force_weight,
            moment_weight,
            cop_weight,
            sd_weight,
            facets,
            relaxation,
        )?;
        let qs = qp_settings(
            max_iterations,
            feasibility_tolerance,
            dependency_tolerance,
            warm_start,
        );
        TwoFootDenseWrenchQp::new(s, qs)
            .py_err()
            .map(|x| Self(Box::new(x)))
    }

    /// Forgets the warm start.
    fn reset(&mut self) {
        self.0.reset();
    }

    /// Solves for the two contacts of ``contacts`` (a ``ContactSet`` of two
    /// contacts, each active or not), the desired body wrench ``body_wrench``
    /// ``(6,)`` about ``reference_point`` ``(3,)``, and optional CoP
    /// references ``cop_reference`` ``(2, 2)`` (contact frames, m; default
    /// the contact origins). Infeasibility is a status, not an error.
    #[pyo3(signature = (contacts, body_wrench, reference_point, *, cop_reference = None))]
    fn solve(
        &mut self,
        contacts: &PyContactSet,
        body_wrench: ArrayLike<'_>,
        reference_point: ArrayLike<'_>,
        cop_reference: Option<ArrayLike<'_>>,
    ) -> PyResult<PyWrenchSolution> {
        let p = two_foot_problem(contacts, body_wrench, reference_point, cop_reference)?;
        self.0.solve(&p).py_err().map(PyWrenchSolution)
    }
}

fn wrench_settings(
    force_weight: Option<ArrayLike<'_>>,
    moment_weight: Option<ArrayLike<'_>>,
    cop_weight: Option<f64>,
    sd_weight: Option<ArrayLike<'_>>,
    facets: Option<usize>,
    relaxation: Option<&str>,
) -> PyResult<WrenchSettings> {
    let d = WrenchSettings::default();
    Ok(WrenchSettings {
        force_weight: force_weight
            .map(|w| conv::vec3("force_weight", &w))
            .transpose()?
            .unwrap_or(d.force_weight),
        moment_weight: moment_weight
            .map(|w| conv::vec3("moment_weight", &w))
            .transpose()?
            .unwrap_or(d.moment_weight),
        cop_weight: cop_weight.unwrap_or(d.cop_weight),
        sd_weight: sd_weight
            .map(|w| conv::matrix::<6, 1>("sd_weight", &w))
            .transpose()?
            .unwrap_or(d.sd_weight),
        facets: facets.unwrap_or(d.facets),
        relaxation: relaxation
            .map(self::relaxation)
            .transpose()?
            .unwrap_or(d.relaxation),
    })
}

fn qp_settings(
    max_iterations: Option<usize>,
    feasibility_tolerance: Option<f64>,
    dependency_tolerance: Option<f64>,
    warm_start: Option<bool>,
) -> DenseQpSettings {
    conv::or_default!(
        d = DenseQpSettings {
            max_iterations,
            feasibility_tolerance,
            dependency_tolerance,
            warm_start
        }
    )
}

/// The two-foot problem from the Python arguments (see
/// ``TwoFootWrenchQp.solve``).
fn two_foot_problem(
    contacts: &PyContactSet,
    body_wrench: ArrayLike<'_>,
    reference_point: ArrayLike<'_>,
    cop_reference: Option<ArrayLike<'_>>,
) -> PyResult<WrenchProblem<2>> {
    if contacts.count() != 2 {
        return Err(PyValueError::new_err(format!(
            "contacts: expected a ContactSet of 2 contacts, got {}",
            contacts.count()
        )));
    }
    let mut set = ContactSet::<2>::new();
    for i in 0..2 {
        if let Some(c) = contacts.set.get(i) {
            set.insert(*c).py_err()?;
            set.set_active(i, contacts.set.is_active(i)).py_err()?;
        }
    }
    let body = conv::matrix::<6, 1>("body_wrench", &body_wrench)?;
    let r: Vec3 = conv::vec3("reference_point", &reference_point)?;
    let mut p = WrenchProblem::new(set, body, r);
    if let Some(c) = cop_reference {
        let a = conv::array("cop_reference", &c)?;
        if a.shape() != [2, 2] {
            return Err(conv::bad_shape("cop_reference", "(2, 2)", a.shape()));
        }
        let v = a.as_array();
        conv::check_finite("cop_reference", v.iter().copied())?;
        for (slot, row) in p.cop_reference.iter_mut().zip(v.rows()) {
            *slot = Vec2::new(row[0], row[1]);
        }
    }
    Ok(p)
}

/// The two-foot contact-wrench problem of section 5.14.3 on the clarabel
/// backend with exact second-order friction cones (3.9) (the SOCP of
/// 5.14.2); same problem, arguments and result as ``TwoFootWrenchQp``. The
/// interior-point solver is set up by the first solve and updated in place
/// afterwards (no warm start exists in clarabel).
///
/// Keyword arguments: the weights of ``TwoFootWrenchQp`` (``force_weight``,
/// ``moment_weight``, ``cop_weight``, ``sd_weight``, ``facets``,
/// ``relaxation``), and ``exact_cone`` (True; False solves the inscribed
/// pyramid of ``facets`` facets, the dense backend's problem),
/// ``tolerance`` (1e-6: clarabel's gap and feasibility tolerances),
/// ``max_iterations`` (200), ``equilibrate`` (False),
/// ``iterative_refinement`` (False), ``rows_per_contact`` (7; 11 with the
/// pyramid rows of ``exact_cone=False`` and 4 facets).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "TwoFootConicWrenchQp", module = "humanoid_balance", unsendable)]
pub struct PyTwoFootConicWrenchQp(Box<ConicWrenchQp<2>>);

#[cfg_attr(feature = "stub-gen", crate::gen_stub_pymethods)]
#[pymethods]
impl PyTwoFootConicWrenchQp {
    #[new]
    #[pyo3(signature = (*, force_weight = None, moment_weight = None, cop_weight = None, sd_weight = None, facets = None, relaxation = None, exact_cone = true, tolerance = None, max_iterations = None, equilibrate = None, iterative_refinement = None, rows_per_contact = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        force_weight: Option<ArrayLike<'_>>,
        moment_weight: Option<ArrayLike<'_>>,
        cop_weight: Option<f64>,
        sd_weight: Option<ArrayLike<'_>>,
        facets: Option<usize>,
        relaxation: Option<&str>,
        exact_cone: bool,
        tolerance: Option<f64>,
        max_iterations: Option<u32>,
        equilibrate: Option<bool>,
        iterative_refinement: Option<bool>,
        rows_per_contact: Option<usize>,
    ) -> PyResult<Self> {
        let s = wrench_settings(
            force_weight,
            moment_weight,
            cop_weight,
            sd_weight,
            facets,
            relaxation,
        )?;
        let c = conv::or_default!(
            d = ConicSettings {
                tolerance,
                max_iterations,
                equilibrate,
                iterative_refinement
            },
            exact_cone,
            rows_per_contact: rows_per_contact.unwrap_or(if exact_cone {
                d.rows_per_contact
            } else {
                d.rows_per_contact + s.facets
            })
        );
        ConicWrenchQp::new(s, c).py_err().map(|x| Self(Box::new(x)))
    }

    /// Solves; see ``TwoFootWrenchQp.solve``. ``active_inequalities`` of the
    /// result is 0 (an interior-point method has no active set).
    #[pyo3(signature = (contacts, body_wrench, reference_point, *, cop_reference = None))]
    fn solve(
        &mut self,
        contacts: &PyContactSet,
        body_wrench: ArrayLike<'_>,
        reference_point: ArrayLike<'_>,
        cop_reference: Option<ArrayLike<'_>>,
    ) -> PyResult<PyWrenchSolution> {
        let p = two_foot_problem(contacts, body_wrench, reference_point, cop_reference)?;
        self.0.solve(&p).py_err().map(PyWrenchSolution)
    }
}

// --- generic dense QP ---------------------------------------------------------------

/// One fixed capacity of the generic solver: the core solver and the
/// problem buffer the numpy arrays are read into.
struct Bin<const N: usize, const ME: usize, const MI: usize> {
    qp: DenseQp<N, ME, MI>,
    p: QpProblem<N, ME, MI>,
    p_soft: SMatrix<f64, ME, ME>,
}

/// The operations of [`PyDenseQp`] on one capacity (sizes are checked by the
/// caller; entries beyond the problem's sizes are padding: identity Hessian,
/// zero rows, `0 x <= 1`).
trait DynQp: Send + Sync {
    fn set_hessian(&mut self, n: usize, h: ArrayView2<'_, f64>) -> balance_core::Result<()>;
    fn load_matrices(&mut self, a_eq: ArrayView2<'_, f64>, a_in: ArrayView2<'_, f64>);
    fn load_vectors(
        &mut self,
        g: ArrayView1<'_, f64>,
        b_eq: ArrayView1<'_, f64>,
        b_in: ArrayView1<'_, f64>,
    );
    fn set_constraints(&mut self) -> balance_core::Result<()>;
    fn solve(&mut self) -> balance_core::Result<QpInfo>;
    fn solve_rhs(&mut self) -> balance_core::Result<QpInfo>;
    fn solve_soft(&mut self, p_eq: ArrayView2<'_, f64>) -> balance_core::Result<QpInfo>;
    fn solution(&self, out: &mut [f64]) -> bool;
    fn multipliers(&self, l_eq: &mut [f64], l_in: &mut [f64]) -> bool;
    fn reset(&mut self);
}

impl<const N: usize, const ME: usize, const MI: usize> Bin<N, ME, MI> {
    fn boxed(settings: DenseQpSettings) -> balance_core::Result<Box<dyn DynQp>> {
        let mut p = QpProblem::zeros();
        p.b_in = nalgebra::SVector::repeat(1.0);
        Ok(Box::new(Self {
            qp: DenseQp::new(settings)?,
            p,
            p_soft: SMatrix::identity(),
        }))
    }
}

impl<const N: usize, const ME: usize, const MI: usize> DynQp for Bin<N, ME, MI> {
    fn set_hessian(&mut self, n: usize, h: ArrayView2<'_, f64>) -> balance_core::Result<()> {
        let hm = SMatrix::<f64, N, N>::from_fn(|i, j| {
            if i < n && j < n {
                h.get((i, j)).copied().unwrap_or(0.0)
            } else if i == j {
                1.0
            } else {
                0.0
            }
        });
        self.qp.set_hessian(&hm)
    }

    fn load_matrices(&mut self, a_eq: ArrayView2<'_, f64>, a_in: ArrayView2<'_, f64>) {
        read_rows(&mut self.p.a_eq, a_eq);
        read_rows(&mut self.p.a_in, a_in);
    }

    fn load_vectors(
        &mut self,
        g: ArrayView1<'_, f64>,
        b_eq: ArrayView1<'_, f64>,
        b_in: ArrayView1<'_, f64>,
    ) {
        read_vec(self.p.g.as_mut_slice(), g);
        read_vec(self.p.b_eq.as_mut_slice(), b_eq);
        read_vec(self.p.b_in.as_mut_slice(), b_in);
    }

    fn set_constraints(&mut self) -> balance_core::Result<()> {
        self.qp.set_constraints(&self.p.a_eq, &self.p.a_in)
    }

    fn solve(&mut self) -> balance_core::Result<QpInfo> {
        self.qp.solve(&self.p)
    }

    fn solve_rhs(&mut self) -> balance_core::Result<QpInfo> {
        self.qp.solve_rhs(&self.p.g, &self.p.b_eq, &self.p.b_in)
    }

    fn solve_soft(&mut self, p_eq: ArrayView2<'_, f64>) -> balance_core::Result<QpInfo> {
        for ((i, j), v) in p_eq.indexed_iter() {
            if let Some(x) = self.p_soft.get_mut((i, j)) {
                *x = *v;
            }
        }
        self.qp
            .solve_soft(&self.p.g, &self.p.b_eq, &self.p.b_in, &self.p_soft)
    }

    fn solution(&self, out: &mut [f64]) -> bool {
        match self.qp.solution() {
            Some(x) => {
                for (o, v) in out.iter_mut().zip(x.iter()) {
                    *o = *v;
                }
                true
            }
            None => false,
        }
    }

    fn multipliers(&self, l_eq: &mut [f64], l_in: &mut [f64]) -> bool {
        match self.qp.multipliers() {
            Some((le, li)) => {
                for (o, v) in l_eq.iter_mut().zip(le.iter()) {
                    *o = *v;
                }
                for (o, v) in l_in.iter_mut().zip(li.iter()) {
                    *o = *v;
                }
                true
            }
            None => false,
        }
    }

    fn reset(&mut self) {
        self.qp.reset();
    }
}

/// Copies a (row-major, usually C-contiguous) numpy matrix into the leading
/// block of a column-major `SMatrix`: the one copy of the numpy read.
fn read_rows<const R: usize, const C: usize>(dst: &mut SMatrix<f64, R, C>, a: ArrayView2<'_, f64>) {
    let (r, c) = a.dim();
    match a.as_slice() {
        Some(sl) => {
            for (i, row) in sl.chunks_exact(c.max(1)).enumerate().take(r.min(R)) {
                for (j, v) in row.iter().enumerate().take(C) {
                    if let Some(x) = dst.get_mut((i, j)) {
                        *x = *v;
                    }
                }
            }
        }
        None => {
            for ((i, j), v) in a.indexed_iter() {
                if let Some(x) = dst.get_mut((i, j)) {
                    *x = *v;
                }
            }
        }
    }
}

fn read_vec(dst: &mut [f64], a: ArrayView1<'_, f64>) {
    match a.as_slice() {
        Some(sl) => {
            let k = sl.len().min(dst.len());
            if let (Some(d), Some(s)) = (dst.get_mut(..k), sl.get(..k)) {
                d.copy_from_slice(s);
            }
        }
        None => {
            for (x, v) in dst.iter_mut().zip(a.iter()) {
                *x = *v;
            }
        }
    }
}

/// The capacities `(N, ME, MI)` the generic solver is compiled for; a problem
/// uses the first that holds it. The second is the two-foot wrench QP
/// (12 variables, 6 equalities, 22 inequalities) exactly.
pub(crate) const DENSE_QP_CAPACITIES: [(usize, usize, usize); 4] =
    [(6, 6, 12), (12, 6, 22), (12, 12, 48), (32, 32, 96)];

fn status_str(s: QpStatus) -> &'static str {
    match s {
        QpStatus::Solved => "solved",
        QpStatus::Infeasible => "infeasible",
        QpStatus::IterationLimit => "iteration_limit",
        QpStatus::NonFiniteInput => "non_finite_input",
        QpStatus::NumericalFailure => "numerical_failure",
    }
}

/// Diagnostics of the last ``DenseQp`` solve.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "QpInfo", module = "humanoid_balance", frozen)]
pub struct PyQpInfo(QpInfo);

crate::broadcast::py_methods! {
    impl PyQpInfo {
        getters {
            /// ``"solved"``, ``"infeasible"``, ``"iteration_limit"``,
            /// ``"non_finite_input"`` or ``"numerical_failure"``.
            status: &'static str = |s| status_str(s.0.status);
            /// Add/drop steps taken (warm-start drops included).
            iterations: usize = |s| s.0.iterations;
            /// Active inequality rows at the end.
            active_inequalities: usize = |s| s.0.active_inequalities;
            /// ``1/2 x^T H x + g^T x`` (plus ``1/2 e^T P^-1 e``, ``e = A_eq x -
            /// b_eq``, after ``solve_soft``) at the final iterate.
            objective: f64 = |s| s.0.objective;
            /// Largest constraint violation at the final iterate (row units).
            max_violation: f64 = |s| s.0.max_violation;
        }

        fn __repr__(&self) -> String {
            format!(
                "QpInfo(status={:?}, iterations={}, active_inequalities={}, objective={:?})",
                self.status(),
                self.0.iterations,
                self.0.active_inequalities,
                self.0.objective
            )
        }
    }
}

/// Generic dense convex QP, ``min 1/2 x^T H x + g^T x`` subject to ``A_eq x
/// = b_eq`` and ``A_in x <= b_in`` (the form (2.57) used for the
/// contact-wrench problem of 5.14.3), by the allocation-free Goldfarb-Idnani
/// dual active-set method of the core (range space, ``H^-1`` cached,
/// warm-started from the previous active set).
///
/// ``DenseQp(n, n_eq, n_in, *, max_iterations=200,
/// feasibility_tolerance=1e-9, dependency_tolerance=1e-12,
/// warm_start=True)``: fixed sizes; the solver is compiled for the
/// capacities ``DENSE_QP_CAPACITIES`` (``(n, n_eq, n_in)`` up to ``(32, 32,
/// 96)``; a smaller problem is padded, at some cost). ``set_hessian(H)``
/// once (symmetric positive definite, ``(n, n)``), then per problem
/// ``solve(g, a_eq, b_eq, a_in, b_in)`` (the matrices are compared with the
/// cached ones and refactored only when they change), or, with constant
/// matrices set by ``set_constraints(a_eq, a_in)``, ``solve_rhs(g, b_eq,
/// b_in)``. Both return ``(x, status)``: ``x`` ``(n,)`` when ``status ==
/// "solved"``, else ``None``; infeasibility is a status, never an
/// exception. ``info`` gives the diagnostics, ``multipliers()`` the KKT
/// multipliers.
///
/// >>> import numpy as np
/// >>> from humanoid_balance.optimize import DenseQp
/// >>> qp = DenseQp(2, 0, 2)
/// >>> qp.set_hessian(np.eye(2) * 2.0)
/// >>> x, status = qp.solve(np.array([-4.0, -4.0]), np.zeros((0, 2)), np.zeros(0),
/// ...                      np.eye(2), np.array([1.0, 0.5]))
/// >>> status, x.round(12).tolist()
/// ('solved', [1.0, 0.5])
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "DenseQp", module = "humanoid_balance")]
pub struct PyDenseQp {
    inner: Box<dyn DynQp>,
    n: usize,
    me: usize,
    mi: usize,
    capacity: (usize, usize, usize),
    hessian_set: bool,
    last: Option<QpInfo>,
}

type Vec1<'py> = Converted<PyArrayLike1<'py, f64, AllowTypeChange>>;
type Out1<'py> = Bound<'py, PyArray1<f64>>;
type Mat2<'py> = Converted<PyArrayLike2<'py, f64, AllowTypeChange>>;

impl PyDenseQp {
    fn check1(&self, name: &str, a: &Vec1<'_>, n: usize) -> PyResult<()> {
        if a.shape() != [n] {
            return Err(conv::bad_shape(name, &conv::shape_str(&[n]), a.shape()));
        }
        Ok(())
    }

    fn check2(&self, name: &str, a: &Mat2<'_>, r: usize, c: usize) -> PyResult<()> {
        if a.shape() != [r, c] {
            return Err(conv::bad_shape(name, &conv::shape_str(&[r, c]), a.shape()));
        }
        Ok(())
    }

    /// Checks the vectors `g`, `b_eq`, `b_in` of a solve (after
    /// `set_hessian`) and loads them.
    fn load_vectors(&mut self, g: &Vec1<'_>, b_eq: &Vec1<'_>, b_in: &Vec1<'_>) -> PyResult<()> {
        self.ready()?;
        self.check1("g", g, self.n)?;
        self.check1("b_eq", b_eq, self.me)?;
        self.check1("b_in", b_in, self.mi)?;
        self.inner
            .load_vectors(g.as_array(), b_eq.as_array(), b_in.as_array());
        Ok(())
    }

    fn ready(&self) -> PyResult<()> {
        if self.hessian_set {
            Ok(())
        } else {
            Err(PyValueError::new_err("DenseQp: call set_hessian first"))
        }
    }

    fn finish<'py>(
        &mut self,
        py: Python<'py>,
        info: QpInfo,
    ) -> (Option<Bound<'py, PyArray1<f64>>>, &'static str) {
        self.last = Some(info);
        let x = if info.status == QpStatus::Solved {
            // The largest capacity has 32 variables.
            let mut buf = [0.0; 32];
            let n = self.n.min(buf.len());
            self.inner
                .solution(&mut buf)
                .then(|| PyArray1::from_slice(py, buf.get(..n).unwrap_or(&[])))
        } else {
            None
        };
        (x, status_str(info.status))
    }
}

crate::broadcast::py_methods! {
    impl PyDenseQp {
        getters {
            /// ``(n, n_eq, n_in)``.
            shape: (usize, usize, usize) = |s| (s.n, s.me, s.mi);
            /// The compiled capacity ``(N, ME, MI)`` in use.
            capacity: (usize, usize, usize) = |s| s.capacity;
            /// Diagnostics of the last solve (``None`` before the first).
            info: Option<PyQpInfo> = |s| s.last.map(PyQpInfo);
        }

        #[new]
        #[pyo3(signature = (n, n_eq, n_in, *, max_iterations = None, feasibility_tolerance = None, dependency_tolerance = None, warm_start = None))]
        fn new(
            n: usize,
            n_eq: usize,
            n_in: usize,
            max_iterations: Option<usize>,
            feasibility_tolerance: Option<f64>,
            dependency_tolerance: Option<f64>,
            warm_start: Option<bool>,
        ) -> PyResult<Self> {
            if n == 0 || n_eq > n {
                return Err(PyValueError::new_err(format!(
                    "DenseQp: need n >= 1 and n_eq <= n, got n={n}, n_eq={n_eq}"
                )));
            }
            let s = qp_settings(
                max_iterations,
                feasibility_tolerance,
                dependency_tolerance,
                warm_start,
            );
            let cap = DENSE_QP_CAPACITIES
                .iter()
                .copied()
                .find(|&(cn, ce, ci)| n <= cn && n_eq <= ce && n_in <= ci)
                .ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "DenseQp: (n, n_eq, n_in) = ({n}, {n_eq}, {n_in}) exceeds every capacity {DENSE_QP_CAPACITIES:?}"
                    ))
                })?;
            let inner = match cap {
                (6, 6, 12) => Bin::<6, 6, 12>::boxed(s),
                (12, 6, 22) => Bin::<12, 6, 22>::boxed(s),
                (12, 12, 48) => Bin::<12, 12, 48>::boxed(s),
                _ => Bin::<32, 32, 96>::boxed(s),
            }
            .py_err()?;
            Ok(Self {
                inner,
                n,
                me: n_eq,
                mi: n_in,
                capacity: cap,
                hessian_set: false,
                last: None,
            })
        }

        /// Sets ``H`` ``(n, n)`` (symmetric positive definite; the upper
        /// triangle is used) and factors it. ``BalanceError`` (singular) if it
        /// is not positive definite, ``ValueError`` if not finite.
        fn set_hessian(&mut self, h: Mat2<'_>) -> PyResult<()> {
            self.check2("h", &h, self.n, self.n)?;
            self.hessian_set = false;
            self.inner.set_hessian(self.n, h.as_array()).py_err()?;
            self.hessian_set = true;
            Ok(())
        }

        /// Caches the constraint matrices ``a_eq`` ``(n_eq, n)`` and ``a_in``
        /// ``(n_in, n)`` (``H^-1`` times every row, their Gram matrix, the
        /// factored equalities) for ``solve_rhs``/``solve_soft``.
        fn set_constraints(&mut self, a_eq: Mat2<'_>, a_in: Mat2<'_>) -> PyResult<()> {
            self.ready()?;
            self.check2("a_eq", &a_eq, self.me, self.n)?;
            self.check2("a_in", &a_in, self.mi, self.n)?;
            self.inner.load_matrices(a_eq.as_array(), a_in.as_array());
            self.inner.set_constraints().py_err()
        }

        /// Solves the QP with all its data; returns ``(x, status)``.
        fn solve<'py>(
            &mut self,
            py: Python<'py>,
            g: Vec1<'py>,
            a_eq: Mat2<'py>,
            b_eq: Vec1<'py>,
            a_in: Mat2<'py>,
            b_in: Vec1<'py>,
        ) -> PyResult<(Option<Bound<'py, PyArray1<f64>>>, &'static str)> {
            self.check2("a_eq", &a_eq, self.me, self.n)?;
            self.check2("a_in", &a_in, self.mi, self.n)?;
            self.load_vectors(&g, &b_eq, &b_in)?;
            self.inner.load_matrices(a_eq.as_array(), a_in.as_array());
            let info = self.inner.solve().py_err()?;
            Ok(self.finish(py, info))
        }

        /// Solves with the matrices of ``set_constraints`` and new vectors;
        /// returns ``(x, status)``.
        fn solve_rhs<'py>(
            &mut self,
            py: Python<'py>,
            g: Vec1<'py>,
            b_eq: Vec1<'py>,
            b_in: Vec1<'py>,
        ) -> PyResult<(Option<Bound<'py, PyArray1<f64>>>, &'static str)> {
            self.load_vectors(&g, &b_eq, &b_in)?;
            let info = self.inner.solve_rhs().py_err()?;
            Ok(self.finish(py, info))
        }

        /// The soft-equality form with the matrices of ``set_constraints``:
        /// ``min 1/2 x^T H x + g^T x + 1/2 (A_eq x - b_eq)^T P^-1 (A_eq x - b_eq)``
        /// subject to ``A_in x <= b_in``; ``p_eq`` ``(n_eq, n_eq)`` symmetric
        /// positive definite (the relaxed problem (5.181) with weight ``W`` has
        /// ``P = (2 W)^-1``). Returns ``(x, status)``.
        fn solve_soft<'py>(
            &mut self,
            py: Python<'py>,
            g: Vec1<'py>,
            b_eq: Vec1<'py>,
            b_in: Vec1<'py>,
            p_eq: Mat2<'py>,
        ) -> PyResult<(Option<Bound<'py, PyArray1<f64>>>, &'static str)> {
            self.check2("p_eq", &p_eq, self.me, self.me)?;
            self.load_vectors(&g, &b_eq, &b_in)?;
            let info = self.inner.solve_soft(p_eq.as_array()).py_err()?;
            Ok(self.finish(py, info))
        }

        /// ``(l_eq (n_eq,), l_in (n_in,))`` of the last solve (``l_in >= 0``,
        /// zero for inactive rows; ``H x + g + A_eq^T l_eq + A_in^T l_in = 0``),
        /// or ``None`` unless it was solved.
        fn multipliers<'py>(&self, py: Python<'py>) -> Option<(Out1<'py>, Out1<'py>)> {
            let (ce, ci) = (self.capacity.1, self.capacity.2);
            let mut le = vec![0.0; ce];
            let mut li = vec![0.0; ci];
            if !self.inner.multipliers(&mut le, &mut li) {
                return None;
            }
            Some((
                PyArray1::from_slice(py, le.get(..self.me).unwrap_or(&[])),
                PyArray1::from_slice(py, li.get(..self.mi).unwrap_or(&[])),
            ))
        }

        /// Forgets the warm start.
        fn reset(&mut self) {
            self.inner.reset();
            self.last = None;
        }

        fn __repr__(&self) -> String {
            format!(
                "DenseQp(n={}, n_eq={}, n_in={}, capacity={:?})",
                self.n, self.me, self.mi, self.capacity
            )
        }
    }
}

/// Registers the classes.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTwoFootWrenchQp>()?;
    m.add_class::<PyTwoFootConicWrenchQp>()?;
    m.add_class::<PyWrenchSolution>()?;
    m.add_class::<PyDenseQp>()?;
    m.add_class::<PyQpInfo>()?;
    crate::add!(m;
        constants: DENSE_QP_CAPACITIES: Vec<(usize, usize, usize)> = DENSE_QP_CAPACITIES.to_vec();
    );
    Ok(())
}
