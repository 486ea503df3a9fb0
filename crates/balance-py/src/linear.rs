//! Bindings of `balance_core::math::linear`: pole placement (the LIP
//! regulator gains of (5.28), Ackermann's formula for 2- and 3-state
//! single-input systems as used for (5.34)) and the small polynomial and
//! eigenvalue helpers. Poles are Python complex numbers (or floats).

use balance_core::math::linear as lin;
use pyo3::prelude::*;

use crate::conv::{self, CoreResult, Field, Pole, PyPole, ToPy};

/// Gains ``(k1, k2)`` of the regulator (5.28) for the dimensionless poles
/// ``q`` (the closed-loop poles are ``omega q1``, ``omega q2``): ``k1 =
/// -(q1 q2 + 1)``, ``k2 = (q1 + q2)/omega`` (s), for ``u = -k1 x* - k2
/// xdot*`` (ERRATA: (5.27) prints the gains swapped).
#[pyfunction]
fn lip_regulator_gains(omega: f64, q: Vec<PyPole>) -> PyResult<(f64, f64)> {
    let q: [Pole; 2] = q.core()?;
    let [k1, k2] = lin::lip_regulator_gains(omega, &q).py_err()?;
    Ok((k1, k2))
}

/// Ackermann pole placement for a 2-state single-input system: the gain
/// ``K`` (``(2,)``) with ``eig(A - b K) = poles``. ``BalanceError`` if
/// ``(A, b)`` is not controllable.
#[pyfunction]
fn ackermann2<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    poles: Vec<PyPole>,
) -> PyResult<Bound<'py, PyAny>> {
    let a = conv::matrix::<2, 2>("a", a)?;
    let b = conv::matrix::<2, 1>("b", b)?;
    let p: [Pole; 2] = poles.core()?;
    lin::ackermann2(&a, &b, &p).py_err()?.to_py(py)
}

/// Ackermann pole placement for a 3-state single-input system (used for the
/// GRF-lag model (5.34)): ``K`` (``(3,)``) with ``eig(A - b K) = poles``.
#[pyfunction]
fn ackermann3<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    poles: Vec<PyPole>,
) -> PyResult<Bound<'py, PyAny>> {
    let a = conv::matrix::<3, 3>("a", a)?;
    let b = conv::matrix::<3, 1>("b", b)?;
    let p: [Pole; 3] = poles.core()?;
    lin::ackermann3(&a, &b, &p).py_err()?.to_py(py)
}

/// Coefficients ``(c1, c0)`` of the monic ``(s - p1)(s - p2)``.
#[pyfunction]
fn monic_poly2(poles: Vec<PyPole>) -> PyResult<(f64, f64)> {
    let p: [Pole; 2] = poles.core()?;
    let [c1, c0] = lin::monic_poly2(&p).py_err()?;
    Ok((c1, c0))
}

/// Coefficients ``(c2, c1, c0)`` of the monic ``(s - p1)(s - p2)(s - p3)``.
#[pyfunction]
fn monic_poly3(poles: Vec<PyPole>) -> PyResult<(f64, f64, f64)> {
    let p: [Pole; 3] = poles.core()?;
    let [c2, c1, c0] = lin::monic_poly3(&p).py_err()?;
    Ok((c2, c1, c0))
}

/// ``det(s I - A) = s^2 + c1 s + c0`` of a 2x2 matrix: ``(c1, c0)``.
#[pyfunction]
fn char_poly2(a: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
    let [c1, c0] = lin::char_poly2(&conv::matrix::<2, 2>("a", a)?);
    Ok((c1, c0))
}

/// ``det(s I - A) = s^3 + c2 s^2 + c1 s + c0`` of a 3x3 matrix.
#[pyfunction]
fn char_poly3(a: &Bound<'_, PyAny>) -> PyResult<(f64, f64, f64)> {
    let [c2, c1, c0] = lin::char_poly3(&conv::matrix::<3, 3>("a", a)?);
    Ok((c2, c1, c0))
}

/// Roots of ``s^2 + c1 s + c0`` (complex).
#[pyfunction]
fn quadratic_roots<'py>(py: Python<'py>, c1: f64, c0: f64) -> PyResult<Bound<'py, PyAny>> {
    lin::quadratic_roots(conv::finite("c1", c1)?, conv::finite("c0", c0)?).to_py(py)
}

/// Roots of the monic cubic ``s^3 + c2 s^2 + c1 s + c0`` (complex, the
/// real root first).
#[pyfunction]
fn cubic_roots<'py>(py: Python<'py>, c2: f64, c1: f64, c0: f64) -> PyResult<Bound<'py, PyAny>> {
    lin::cubic_roots(c2, c1, c0).py_err()?.to_py(py)
}

/// Eigenvalues of a 2x2 real matrix (complex).
#[pyfunction]
fn eigenvalues2<'py>(py: Python<'py>, a: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    lin::eigenvalues2(&conv::matrix::<2, 2>("a", a)?).to_py(py)
}

/// Eigenvalues of a 3x3 real matrix (complex).
#[pyfunction]
fn eigenvalues3<'py>(py: Python<'py>, a: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    lin::eigenvalues3(&conv::matrix::<3, 3>("a", a)?)
        .py_err()?
        .to_py(py)
}

/// Registers the functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(lip_regulator_gains, m)?)?;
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
    Ok(())
}
