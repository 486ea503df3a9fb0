//! Bindings of `balance_core::optimize` (5.14): the contact-wrench QP of
//! 5.14.3, (5.177)-(5.181), on the dense allocation-free Goldfarb-Idnani
//! backend for two contacts (linearized friction cones). Re-exported by
//! `humanoid_balance.optimize`.

use balance_core::contact::ContactSet;
use balance_core::optimize::{
    DenseQpSettings, Relaxation, TwoFootDenseWrenchQp, WrenchBackend, WrenchProblem,
    WrenchSettings, WrenchSolution, WrenchStatus,
};
use balance_core::{Vec2, Vec3};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::contact::PyContactSet;
use crate::conv::{self, CoreResult, ToPy};

/// Result of ``TwoFootWrenchQp.solve``.
#[pyclass(name = "WrenchSolution", module = "humanoid_balance", frozen)]
pub struct PyWrenchSolution(WrenchSolution<2>);

#[pymethods]
impl PyWrenchSolution {
    /// Contact wrenches ``(2, 6)`` (N, N m; see the class docs of
    /// ``TwoFootWrenchQp`` for the frames); zero unless solved or relaxed.
    #[getter]
    fn wrenches<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let w = &self.0.wrenches;
        Array2::from_shape_fn((2, 6), |(i, j)| w.get(i).map_or(f64::NAN, |x| x[j]))
            .into_pyarray(py)
            .into_any()
    }

    /// ``"solved"`` (strict (5.180)), ``"relaxed"`` ((5.181)),
    /// ``"infeasible"``, ``"iteration_limit"`` or ``"numerical_failure"``.
    #[getter]
    fn status(&self) -> &'static str {
        match self.0.status {
            WrenchStatus::Solved => "solved",
            WrenchStatus::Relaxed => "relaxed",
            WrenchStatus::Infeasible => "infeasible",
            WrenchStatus::IterationLimit => "iteration_limit",
            WrenchStatus::NumericalFailure => "numerical_failure",
        }
    }

    /// ``sum_k C_k F_k - F_C^ref`` ``(6,)``: zero (to tolerance) when solved.
    #[getter]
    fn body_wrench_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.0.body_wrench_error.to_py(py)
    }

    /// Objective ``c_CW + c_CoP`` (plus ``c_SD`` when relaxed).
    #[getter]
    fn objective(&self) -> f64 {
        self.0.objective
    }

    /// Largest violation of the constraint rows (N or N m).
    #[getter]
    fn max_violation(&self) -> f64 {
        self.0.max_violation
    }

    /// Solver iterations (both attempts when a fallback happened).
    #[getter]
    fn iterations(&self) -> usize {
        self.0.iterations
    }

    /// Active inequality rows at the solution.
    #[getter]
    fn active_inequalities(&self) -> usize {
        self.0.active_inequalities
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
/// Wrenches are ``[f; tau]``; the body wrench is in world-aligned axes about
/// ``reference_point``; each contact's solved wrench is in its contact frame
/// (origin at the ankle's ground projection, ``z`` along the normal).
#[pyclass(name = "TwoFootWrenchQp", module = "humanoid_balance")]
pub struct PyTwoFootWrenchQp(Box<TwoFootDenseWrenchQp>);

#[pymethods]
impl PyTwoFootWrenchQp {
    #[new]
    #[pyo3(signature = (*, force_weight = None, moment_weight = None, cop_weight = None, sd_weight = None, facets = None, relaxation = None, max_iterations = None, feasibility_tolerance = None, dependency_tolerance = None, warm_start = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        force_weight: Option<&Bound<'_, PyAny>>,
        moment_weight: Option<&Bound<'_, PyAny>>,
        cop_weight: Option<f64>,
        sd_weight: Option<&Bound<'_, PyAny>>,
        facets: Option<usize>,
        relaxation: Option<&str>,
        max_iterations: Option<usize>,
        feasibility_tolerance: Option<f64>,
        dependency_tolerance: Option<f64>,
        warm_start: Option<bool>,
    ) -> PyResult<Self> {
        let d = WrenchSettings::default();
        let s = WrenchSettings {
            force_weight: force_weight
                .map(|w| conv::vec3("force_weight", w))
                .transpose()?
                .unwrap_or(d.force_weight),
            moment_weight: moment_weight
                .map(|w| conv::vec3("moment_weight", w))
                .transpose()?
                .unwrap_or(d.moment_weight),
            cop_weight: cop_weight.unwrap_or(d.cop_weight),
            sd_weight: sd_weight
                .map(|w| conv::matrix::<6, 1>("sd_weight", w))
                .transpose()?
                .unwrap_or(d.sd_weight),
            facets: facets.unwrap_or(d.facets),
            relaxation: relaxation
                .map(self::relaxation)
                .transpose()?
                .unwrap_or(d.relaxation),
        };
        let q = DenseQpSettings::default();
        let qs = DenseQpSettings {
            max_iterations: max_iterations.unwrap_or(q.max_iterations),
            feasibility_tolerance: feasibility_tolerance.unwrap_or(q.feasibility_tolerance),
            dependency_tolerance: dependency_tolerance.unwrap_or(q.dependency_tolerance),
            warm_start: warm_start.unwrap_or(q.warm_start),
        };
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
        body_wrench: &Bound<'_, PyAny>,
        reference_point: &Bound<'_, PyAny>,
        cop_reference: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyWrenchSolution> {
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
        let body = conv::matrix::<6, 1>("body_wrench", body_wrench)?;
        let r: Vec3 = conv::vec3("reference_point", reference_point)?;
        let mut p = WrenchProblem::new(set, body, r);
        if let Some(c) = cop_reference {
            let a = conv::array("cop_reference", c)?;
            if a.shape() != [2, 2] {
                return Err(conv::bad_shape("cop_reference", "(2, 2)", a.shape()));
            }
            let v = a.as_array();
            conv::check_finite("cop_reference", v.iter().copied())?;
            for (slot, row) in p.cop_reference.iter_mut().zip(v.rows()) {
                *slot = Vec2::new(row[0], row[1]);
            }
        }
        self.0.solve(&p).py_err().map(PyWrenchSolution)
    }
}

/// Registers the classes.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTwoFootWrenchQp>()?;
    m.add_class::<PyWrenchSolution>()?;
    Ok(())
}
