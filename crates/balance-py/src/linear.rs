//! Bindings of `balance_core::math::linear`: pole placement (the LIP
//! regulator gains of (5.28), Ackermann's formula for 2- and 3-state
//! single-input systems as used for (5.34)) and the small polynomial and
//! eigenvalue helpers, and the small dense LP of `math::lp`. Poles are
//! Python complex numbers (or floats).

use balance_core::math::linear as lin;
use balance_core::math::lp::{DenseLp, LpOutcome, LpSettings};
use numpy::{PyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::{
    self, ArrayLike, CoreResult, F64Array, Field, Pole, PyPole, ToArray, ToPy, Typed,
};

/// Gains ``(k1, k2)`` of the regulator (5.28) for the dimensionless poles
/// ``q`` (the closed-loop poles are ``omega q1``, ``omega q2``): ``k1 =
/// -(q1 q2 + 1)``, ``k2 = (q1 + q2)/omega`` (s), for ``u = -k1 x* - k2
/// xdot*`` (ERRATA: (5.27) prints the gains swapped).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn lip_regulator_gains(omega: f64, q: Vec<PyPole>) -> PyResult<(f64, f64)> {
    let q: [Pole; 2] = q.core()?;
    let [k1, k2] = lin::lip_regulator_gains(omega, &q).py_err()?;
    Ok((k1, k2))
}

/// Gains ``(k_p, k_d)`` of the sampled-data LIP regulator ``u_k = -k_p x_k
/// - k_d xdot_k`` (section 5.7, (5.81)) for the same dimensionless poles
/// ``q`` as ``lip_regulator_gains``: the LIP (5.15) discretized with step
/// ``dt`` (s) by ``method`` (``"euler"`` or ``"zoh"``) gets the discrete
/// closed-loop poles ``exp(omega q_i dt)`` (Ackermann). With ``"zoh"`` the
/// sampled loop has the continuous design's modes at the samples; as ``dt
/// -> 0`` the gains tend to ``lip_regulator_gains``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (omega, dt, q, *, method = "euler"))]
fn lip_discrete_gains(omega: f64, dt: f64, q: Vec<PyPole>, method: &str) -> PyResult<(f64, f64)> {
    let q: [Pole; 2] = q.core()?;
    let method = crate::moa::discretization("method", method)?;
    let [kp, kd] = lin::lip_discrete_gains(omega, dt, &q, method).py_err()?;
    Ok((kp, kd))
}

/// Ackermann pole placement for a 2-state single-input system: the gain
/// ``K`` (``(2,)``) with ``eig(A - b K) = poles``. ``BalanceError`` if
/// ``(A, b)`` is not controllable.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn ackermann2<'py>(
    py: Python<'py>,
    a: ArrayLike<'py>,
    b: ArrayLike<'py>,
    poles: Vec<PyPole>,
) -> PyResult<F64Array<'py>> {
    let a = conv::matrix::<2, 2>("a", &a)?;
    let b = conv::matrix::<2, 1>("b", &b)?;
    let p: [Pole; 2] = poles.core()?;
    Ok(lin::ackermann2(&a, &b, &p).py_err()?.array(py))
}

/// Ackermann pole placement for a 3-state single-input system (used for the
/// GRF-lag model (5.34)): ``K`` (``(3,)``) with ``eig(A - b K) = poles``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn ackermann3<'py>(
    py: Python<'py>,
    a: ArrayLike<'py>,
    b: ArrayLike<'py>,
    poles: Vec<PyPole>,
) -> PyResult<F64Array<'py>> {
    let a = conv::matrix::<3, 3>("a", &a)?;
    let b = conv::matrix::<3, 1>("b", &b)?;
    let p: [Pole; 3] = poles.core()?;
    Ok(lin::ackermann3(&a, &b, &p).py_err()?.array(py))
}

/// Coefficients ``(c1, c0)`` of the monic ``(s - p1)(s - p2)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn monic_poly2(poles: Vec<PyPole>) -> PyResult<(f64, f64)> {
    let p: [Pole; 2] = poles.core()?;
    let [c1, c0] = lin::monic_poly2(&p).py_err()?;
    Ok((c1, c0))
}

/// Coefficients ``(c2, c1, c0)`` of the monic ``(s - p1)(s - p2)(s - p3)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn monic_poly3(poles: Vec<PyPole>) -> PyResult<(f64, f64, f64)> {
    let p: [Pole; 3] = poles.core()?;
    let [c2, c1, c0] = lin::monic_poly3(&p).py_err()?;
    Ok((c2, c1, c0))
}

/// ``det(s I - A) = s^2 + c1 s + c0`` of a 2x2 matrix: ``(c1, c0)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn char_poly2(a: ArrayLike<'_>) -> PyResult<(f64, f64)> {
    let [c1, c0] = lin::char_poly2(&conv::matrix::<2, 2>("a", &a)?);
    Ok((c1, c0))
}

/// ``det(s I - A) = s^3 + c2 s^2 + c1 s + c0`` of a 3x3 matrix.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn char_poly3(a: ArrayLike<'_>) -> PyResult<(f64, f64, f64)> {
    let [c2, c1, c0] = lin::char_poly3(&conv::matrix::<3, 3>("a", &a)?);
    Ok((c2, c1, c0))
}

/// Roots of ``s^2 + c1 s + c0`` (complex).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn quadratic_roots(py: Python<'_>, c1: f64, c0: f64) -> PyResult<Typed<'_, [Pole; 2]>> {
    lin::quadratic_roots(conv::finite("c1", c1)?, conv::finite("c0", c0)?).typed(py)
}

/// Roots of the monic cubic ``s^3 + c2 s^2 + c1 s + c0`` (complex, the
/// real root first).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn cubic_roots(py: Python<'_>, c2: f64, c1: f64, c0: f64) -> PyResult<Typed<'_, [Pole; 3]>> {
    lin::cubic_roots(c2, c1, c0).py_err()?.typed(py)
}

/// Eigenvalues of a 2x2 real matrix (complex).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn eigenvalues2<'py>(py: Python<'py>, a: ArrayLike<'py>) -> PyResult<Typed<'py, [Pole; 2]>> {
    lin::eigenvalues2(&conv::matrix::<2, 2>("a", &a)?).typed(py)
}

/// Eigenvalues of a 3x3 real matrix (complex).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn eigenvalues3<'py>(py: Python<'py>, a: ArrayLike<'py>) -> PyResult<Typed<'py, [Pole; 3]>> {
    lin::eigenvalues3(&conv::matrix::<3, 3>("a", &a)?)
        .py_err()?
        .typed(py)
}

/// Row capacity of [`lp_maximize`].
const LP_ROWS: usize = 64;

fn lp_solve<'py, const N: usize>(
    py: Python<'py>,
    s_obj: &Bound<'py, PyAny>,
    a: &[f64],
    c_obj: &Bound<'py, PyAny>,
    settings: &LpSettings,
) -> PyResult<Bound<'py, PyDict>> {
    let s = conv::array("S", s_obj)?;
    let c = conv::matrix::<N, 1>("c", c_obj)?;
    let mut lp = DenseLp::<N, LP_ROWS>::new();
    for (row, &ai) in s.as_array().rows().into_iter().zip(a) {
        let v = nalgebra::SVector::<f64, N>::from_iterator(row.iter().copied());
        lp.push(&v, ai).py_err()?;
    }
    let m = lp.len();
    let out = lp.maximize(&c, settings).py_err()?;
    let d = PyDict::new(py);
    match out {
        LpOutcome::Optimal { x, value, dual } => {
            d.set_item("status", "optimal")?;
            d.set_item("x", x.to_py(py)?)?;
            d.set_item("value", value)?;
            d.set_item(
                "dual",
                PyArray1::from_slice(py, dual.get(..m).unwrap_or(&[])),
            )?;
        }
        LpOutcome::Unbounded { ray } => {
            d.set_item("status", "unbounded")?;
            d.set_item("ray", ray.to_py(py)?)?;
        }
        LpOutcome::Infeasible { farkas } => {
            d.set_item("status", "infeasible")?;
            d.set_item(
                "farkas",
                PyArray1::from_slice(py, farkas.get(..m).unwrap_or(&[])),
            )?;
        }
        LpOutcome::IterationLimit { iterations } => {
            d.set_item("status", "iteration_limit")?;
            d.set_item("iterations", iterations)?;
        }
    }
    Ok(d)
}

/// The small dense LP of ``balance_core::math::lp`` (two-phase simplex,
/// Bland's rule; used for the redundancy tests of the MOA sets, section
/// 5.7): ``maximize c^T x`` subject to ``S x <= a`` with ``S`` ``(m, n)``,
/// ``n <= 6``, ``m <= 64``. Returns a dict with ``status`` (``"optimal"``:
/// ``x``, ``value``, ``dual`` with ``S^T y = c``; ``"unbounded"``: an
/// improving ``ray``; ``"infeasible"``: a Farkas certificate ``farkas``;
/// ``"iteration_limit"``: ``iterations``).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (s, a, c, *, max_iterations = None, pivot_tol = None, optimality_tol = None, feasibility_tol = None))]
#[allow(clippy::too_many_arguments)]
fn lp_maximize<'py>(
    py: Python<'py>,
    s: ArrayLike<'py>,
    a: ArrayLike<'py>,
    c: ArrayLike<'py>,
    max_iterations: Option<usize>,
    pivot_tol: Option<f64>,
    optimality_tol: Option<f64>,
    feasibility_tol: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let settings = conv::or_default!(
        d = LpSettings {
            max_iterations,
            pivot_tol,
            optimality_tol,
            feasibility_tol
        }
    );
    let shape = conv::shape_of("S", &s)?;
    let (m, n) = match shape.as_slice() {
        [m, n] if *m <= LP_ROWS && (1..=6).contains(n) => (*m, *n),
        other => {
            return Err(conv::bad_shape(
                "S",
                "(m, n) with m <= 64, 1 <= n <= 6",
                other,
            ));
        }
    };
    let a_arr = conv::array("a", &a)?;
    if a_arr.shape() != [m] {
        return Err(conv::bad_shape("a", &conv::shape_str(&[m]), a_arr.shape()));
    }
    let a_vals: Vec<f64> = a_arr.as_array().iter().copied().collect();
    conv::check_finite("a", a_vals.iter().copied())?;
    conv::check_finite("S", conv::array("S", &s)?.as_array().iter().copied())?;
    match n {
        1 => lp_solve::<1>(py, &s, &a_vals, &c, &settings),
        2 => lp_solve::<2>(py, &s, &a_vals, &c, &settings),
        3 => lp_solve::<3>(py, &s, &a_vals, &c, &settings),
        4 => lp_solve::<4>(py, &s, &a_vals, &c, &settings),
        5 => lp_solve::<5>(py, &s, &a_vals, &c, &settings),
        _ => lp_solve::<6>(py, &s, &a_vals, &c, &settings),
    }
}

/// Registers the functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(lip_regulator_gains, m)?)?;
    m.add_function(wrap_pyfunction!(lip_discrete_gains, m)?)?;
    m.add_function(wrap_pyfunction!(ackermann2, m)?)?;
    m.add_function(wrap_pyfunction!(ackermann3, m)?)?;
    m.add_function(wrap_pyfunction!(monic_poly2, m)?)?;
    m.add_function(wrap_pyfunction!(monic_poly3, m)?)?;
    m.add_function(wrap_pyfunction!(char_poly2, m)?)?;
    m.add_function(wrap_pyfunction!(char_poly3, m)?)?;
    m.add_function(wrap_pyfunction!(quadratic_roots, m)?)?;
    m.add_function(wrap_pyfunction!(cubic_roots, m)?)?;
    m.add_function(wrap_pyfunction!(eigenvalues2, m)?)?;
    m.add_function(wrap_pyfunction!(eigenvalues3, m)?)?;
    m.add_function(wrap_pyfunction!(lp_maximize, m)?)?;
    Ok(())
}
