//! Bindings of the MOA machinery of section 5.7: `balance_core::stability::moa`
//! (state spaces, closed loops, `O_inf` sets), `math::discrete`
//! (discretization), and the MOA-constrained regulator with the vertical
//! force law (5.80), (5.81) of `stabilizer::moa_regulator`.

use balance_core::GRAVITY;
use balance_core::math::ConvexPolygon;
use balance_core::math::discrete::{self as disc, Discretization};
use balance_core::stability::moa::{self as moa, MoaSet, MoaSettings};
use balance_core::stabilizer::moa_regulator::{
    self as moareg, MoaRegulator, MoaRegulatorOutput, MoaRegulatorSettings, VerticalForceLaw,
    VerticalForceOutput, VerticalForceSettings,
};
use nalgebra::{SMatrix, SVector};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::broadcast as bc;
use crate::conv::{self, CoreResult, Field, ToPy, ToPy2d, py_output, py_stabilizer};
use crate::polygon::PyConvexPolygon;

/// Row capacity of the `O_inf` sets built from Python.
pub const MOA_ROWS: usize = 256;
/// Largest time-varying prefix of [`planar_lip_moa`].
pub const MOA_PREFIX: usize = 64;

type Poly<'py> = PyRef<'py, PyConvexPolygon>;

fn discretization(name: &str, s: &str) -> PyResult<Discretization> {
    match s {
        "euler" => Ok(Discretization::Euler),
        "zoh" => Ok(Discretization::ZeroOrderHold),
        other => Err(PyValueError::new_err(format!(
            "{name}: expected 'euler' or 'zoh', got {other:?}"
        ))),
    }
}

impl Field<Discretization> for String {
    fn core(self) -> PyResult<Discretization> {
        discretization("discretization", &self)
    }
}

impl ToPy for Discretization {
    fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = match self {
            Discretization::Euler => "euler",
            Discretization::ZeroOrderHold => "zoh",
        };
        Ok(pyo3::types::PyString::new(py, s).into_any())
    }
}

fn moa_settings(
    max_iterations: Option<usize>,
    redundancy_tol: Option<f64>,
    prune: Option<bool>,
) -> MoaSettings {
    let d = MoaSettings::default();
    MoaSettings {
        max_iterations: max_iterations.unwrap_or(d.max_iterations),
        redundancy_tol: redundancy_tol.unwrap_or(d.redundancy_tol),
        prune: prune.unwrap_or(d.prune),
        lp: d.lp,
    }
}

// --- O_inf --------------------------------------------------------------------------

/// A maximal output admissible set ``O_inf = {x : S x <= a}`` (section 5.7)
/// of the planar LIP, state ``x = (x_g, xdot_g, y_g, ydot_g)`` (m, m/s)
/// about the equilibrium, at most 256 rows. Build it with
/// ``MoaSet.from_closed_loop`` or ``planar_lip_moa``. With unit BoS normals,
/// ``a_i - S_i x`` is the distance (m) of the predicted ZMP at the row's
/// step from the row's BoS edge.
#[pyclass(name = "MoaSet", module = "humanoid_balance", frozen)]
pub struct PyMoaSet(pub Box<MoaSet<4, MOA_ROWS>>);

#[pymethods]
impl PyMoaSet {
    /// ``O_inf`` of ``x_{k+1} = dA_k x_k`` (5.81) with the output constraint
    /// ``B_s (-K x_k) <= c`` of the BoS polygon: ``dA_k = prefix[k]`` for the
    /// first ``len(prefix)`` steps (each ``(4, 4)``), then ``closed_loop``.
    /// ``k`` is the ``(2, 4)`` feedback of ``u = -K x``. Releases the GIL.
    /// ``ValueError`` for an unstable tail or a BoS not containing the
    /// equilibrium strictly inside; ``BalanceError`` if the construction
    /// does not converge in ``max_iterations`` blocks or exceeds 256 rows.
    #[staticmethod]
    #[pyo3(signature = (closed_loop, k, bos, *, prefix = None, max_iterations = None, redundancy_tol = None, prune = None))]
    #[allow(clippy::too_many_arguments)]
    fn from_closed_loop(
        py: Python<'_>,
        closed_loop: &Bound<'_, PyAny>,
        k: &Bound<'_, PyAny>,
        bos: &PyConvexPolygon,
        prefix: Option<Vec<Bound<'_, PyAny>>>,
        max_iterations: Option<usize>,
        redundancy_tol: Option<f64>,
        prune: Option<bool>,
    ) -> PyResult<Self> {
        let tail = conv::matrix::<4, 4>("closed_loop", closed_loop)?;
        let k = conv::matrix::<2, 4>("k", k)?;
        let prefix: Vec<SMatrix<f64, 4, 4>> = prefix
            .unwrap_or_default()
            .iter()
            .enumerate()
            .map(|(i, m)| conv::matrix::<4, 4>(&format!("prefix[{i}]"), m))
            .collect::<PyResult<_>>()?;
        let s = moa_settings(max_iterations, redundancy_tol, prune);
        let bos: ConvexPolygon = bos.0;
        let set = py
            .detach(|| {
                MoaSet::<4, MOA_ROWS>::with_prefix(
                    &prefix,
                    &tail,
                    &k,
                    bos.normals(),
                    bos.offsets(),
                    &s,
                )
                .map(Box::new)
            })
            .py_err()?;
        Ok(Self(set))
    }

    /// Number of rows.
    fn __len__(&self) -> usize {
        self.0.len()
    }

    /// The rows ``S`` as an ``(n, 4)`` array.
    #[getter(S)]
    fn rows<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows_array(py, self.0.rows())
    }

    /// The right sides ``a`` (m), ``(n,)``.
    #[getter]
    fn a<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        numpy::PyArray1::from_slice(py, self.0.offsets()).into_any()
    }

    /// For each row, the prediction step ``k`` it constrains (the ZMP at
    /// ``t_k``).
    #[getter]
    fn row_steps(&self) -> Vec<usize> {
        self.0.row_steps().to_vec()
    }

    /// Blocks examined by the construction.
    #[getter]
    fn iterations(&self) -> usize {
        self.0.iterations()
    }

    /// ``min_i (a_i - S_i x)`` (m): ``>= 0`` iff ``x`` is in ``O_inf``.
    fn margin(&self, x: &Bound<'_, PyAny>) -> PyResult<f64> {
        self.0.margin(&conv::matrix::<4, 1>("x", x)?).py_err()
    }

    /// Whether ``x`` (``(4,)``) is in ``O_inf``.
    fn contains(&self, x: &Bound<'_, PyAny>) -> PyResult<bool> {
        self.0.contains(&conv::matrix::<4, 1>("x", x)?).py_err()
    }

    /// The largest ``t >= 0`` with ``t d`` in ``O_inf`` (``inf`` if the ray
    /// stays inside).
    fn ray_extent(&self, d: &Bound<'_, PyAny>) -> PyResult<f64> {
        self.0.ray_extent(&conv::matrix::<4, 1>("d", d)?).py_err()
    }

    fn __repr__(&self) -> String {
        format!(
            "MoaSet(rows={}, iterations={})",
            self.0.len(),
            self.0.iterations()
        )
    }
}

fn rows_array<'py, const N: usize>(
    py: Python<'py>,
    rows: &[SVector<f64, N>],
) -> PyResult<Bound<'py, PyAny>> {
    let a = numpy::ndarray::Array2::from_shape_fn((rows.len(), N), |(i, j)| {
        rows.get(i).map_or(f64::NAN, |r| r[j])
    });
    Ok(numpy::IntoPyArray::into_pyarray(a, py).into_any())
}

/// ``O_inf`` of the planar LIP with per-step ``omega_k`` (1/s) for the first
/// ``len(omegas)`` steps (at most 64; e.g. from ``lip_omega(z_g(t), zdd_g(t))``)
/// and then ``omega_tail``; ``dA_k`` by ``method`` (``"euler"`` as printed
/// in 5.7, or ``"zoh"``) with step ``dt`` (s), ``K`` the ``(2, 4)`` gain
/// (``planar_gain_matrix``), BoS about the equilibrium. Releases the GIL.
#[pyfunction]
#[pyo3(signature = (omegas, omega_tail, dt, k, bos, *, method = "euler", max_iterations = None, redundancy_tol = None, prune = None))]
#[allow(clippy::too_many_arguments)]
fn planar_lip_moa(
    py: Python<'_>,
    omegas: Vec<f64>,
    omega_tail: f64,
    dt: f64,
    k: &Bound<'_, PyAny>,
    bos: &PyConvexPolygon,
    method: &str,
    max_iterations: Option<usize>,
    redundancy_tol: Option<f64>,
    prune: Option<bool>,
) -> PyResult<PyMoaSet> {
    conv::check_finite("omegas", omegas.iter().copied())?;
    let k = conv::matrix::<2, 4>("k", k)?;
    let method = discretization("method", method)?;
    let s = moa_settings(max_iterations, redundancy_tol, prune);
    let bos = bos.0;
    let set = py
        .detach(|| {
            moa::planar_lip_moa::<MOA_ROWS, MOA_PREFIX>(
                &omegas, omega_tail, dt, &k, &bos, method, &s,
            )
            .map(Box::new)
        })
        .py_err()?;
    Ok(PyMoaSet(set))
}

// --- state spaces and discretization ----------------------------------------------

/// ``omega(t) = sqrt((zdd + g)/z)`` of section 5.7 (cf. (4.14)), 1/s.
#[pyfunction]
#[pyo3(signature = (z, zdd, *, g = GRAVITY))]
fn lip_omega<'py>(
    py: Python<'py>,
    z: &Bound<'py, PyAny>,
    zdd: &Bound<'py, PyAny>,
    g: f64,
) -> PyResult<Bound<'py, PyAny>> {
    bc::map(py, [bc::scalar("z", z)?, bc::scalar("zdd", zdd)?], |e| moa::lip_omega(e.s(0), e.s(1), g))
}

/// The LIP state space (5.15) of one axis: ``A = [[0, 1], [omega^2, 0]]``,
/// ``B = [0, -omega^2]``.
#[pyfunction]
fn lip_state_space<'py>(
    py: Python<'py>,
    omega: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let (a, b) = moa::lip_state_space(omega).py_err()?;
    Ok((a.to_py(py)?, b.to_py(py)?))
}

/// The two-axis LIP of section 5.7, state ``(x_g, xdot_g, y_g, ydot_g)``,
/// input the ZMP: ``A`` ``(4, 4)``, ``B`` ``(4, 2)``, block diagonal.
#[pyfunction]
fn planar_lip_state_space<'py>(
    py: Python<'py>,
    omega: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let (a, b) = moa::planar_lip_state_space(omega).py_err()?;
    Ok((a.to_py(py)?, b.to_py(py)?))
}

/// The ``(2, 4)`` feedback ``K = [[k_px, k_dx, 0, 0], [0, 0, k_py, k_dy]]``
/// of ``u = -K x`` (the ERRATA reading of the printed ``diag``).
#[pyfunction]
fn planar_gain_matrix<'py>(
    py: Python<'py>,
    k_px: f64,
    k_dx: f64,
    k_py: f64,
    k_dy: f64,
) -> PyResult<Bound<'py, PyAny>> {
    moa::planar_gain_matrix(k_px, k_dx, k_py, k_dy).to_py(py)
}

/// ``dA = A_d - B_d K`` (5.81) of the planar LIP at ``omega`` (1/s),
/// discretized with step ``dt`` (s) by ``method``.
#[pyfunction]
#[pyo3(signature = (omega, dt, k, *, method = "euler"))]
fn planar_lip_closed_loop<'py>(
    py: Python<'py>,
    omega: f64,
    dt: f64,
    k: &Bound<'py, PyAny>,
    method: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let k = conv::matrix::<2, 4>("k", k)?;
    let m = discretization("method", method)?;
    moa::planar_lip_closed_loop(omega, dt, &k, m)
        .py_err()?
        .to_py(py)
}

/// Dispatches `$body` (a generic expression over const `N`) on the size of
/// a square matrix argument.
macro_rules! square_dispatch {
    ($name:expr, $obj:expr, |$n:ident| $body:expr) => {{
        let shape = conv::shape_of($name, $obj)?;
        match shape.as_slice() {
            [1, 1] => {
                const $n: usize = 1;
                $body
            }
            [2, 2] => {
                const $n: usize = 2;
                $body
            }
            [3, 3] => {
                const $n: usize = 3;
                $body
            }
            [4, 4] => {
                const $n: usize = 4;
                $body
            }
            [5, 5] => {
                const $n: usize = 5;
                $body
            }
            [6, 6] => {
                const $n: usize = 6;
                $body
            }
            s => Err(conv::bad_shape($name, "(n, n) with n <= 6", s)),
        }
    }};
}

/// Whether the spectral radius of the square matrix ``a`` (n <= 6) is
/// below one (asymptotic stability of ``x_{k+1} = a x_k``).
#[pyfunction]
fn is_schur_stable(a: &Bound<'_, PyAny>) -> PyResult<bool> {
    square_dispatch!("a", a, |N| Ok(moa::is_schur_stable(&conv::matrix::<N, N>(
        "a", a
    )?)))
}

/// The matrix exponential ``exp(x)`` of a square matrix (n <= 6).
#[pyfunction]
fn expm<'py>(py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    square_dispatch!("x", x, |N| {
        let m = conv::matrix::<N, N>("x", x)?;
        disc::expm(&m).py_err()?.to_py_2d(py)
    })
}

/// Discretizes ``xdot = A x + B u`` with step ``dt`` (s): ``method="euler"``
/// (``A_k = dt A + E``, ``B_k = dt B``, as printed in section 5.7) or
/// ``"zoh"`` (exact zero-order hold, for the LIP the closed form (5.16)).
/// ``a`` is ``(n, n)`` with ``n <= 6``, ``b`` ``(n, m)`` with ``m <= 3``;
/// returns ``(A_d, B_d)`` as 2-D arrays.
#[pyfunction]
#[pyo3(signature = (a, b, dt, *, method = "euler"))]
fn discretize<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    dt: f64,
    method: &str,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let method = discretization("method", method)?;
    let bshape = conv::shape_of("b", b)?;
    let m = match bshape.as_slice() {
        [_, m] => *m,
        [_] => 1,
        s => return Err(conv::bad_shape("b", "(n, m)", s)),
    };
    macro_rules! with_m {
        ($n:expr) => {{
            const N_: usize = $n;
            let am = conv::matrix::<N_, N_>("a", a)?;
            match m {
                1 => {
                    let p = disc::discretize(&am, &conv::matrix::<N_, 1>("b", b)?, dt, method)
                        .py_err()?;
                    Ok((p.a.to_py_2d(py)?, p.b.to_py_2d(py)?))
                }
                2 => {
                    let p = disc::discretize(&am, &conv::matrix::<N_, 2>("b", b)?, dt, method)
                        .py_err()?;
                    Ok((p.a.to_py_2d(py)?, p.b.to_py_2d(py)?))
                }
                3 => {
                    let p = disc::discretize(&am, &conv::matrix::<N_, 3>("b", b)?, dt, method)
                        .py_err()?;
                    Ok((p.a.to_py_2d(py)?, p.b.to_py_2d(py)?))
                }
                _ => Err(conv::bad_shape("b", "(n, m) with m <= 3", &bshape)),
            }
        }};
    }
    let ashape = conv::shape_of("a", a)?;
    match ashape.as_slice() {
        [1, 1] => with_m!(1),
        [2, 2] => with_m!(2),
        [3, 3] => with_m!(3),
        [4, 4] => with_m!(4),
        [5, 5] => with_m!(5),
        [6, 6] => with_m!(6),
        s => Err(conv::bad_shape("a", "(n, n) with n <= 6", s)),
    }
}

// --- MOA regulator (5.80), (5.81) -----------------------------------------------

py_output! {
    /// Output of one ``MoaRegulator.step``.
    PyMoaRegulatorOutput(MoaRegulatorOutput) as "MoaRegulatorOutput" {
        /// The ZMP reference ``u_k = -K x_k`` (m, about the desired gCoM), ``(2,)``.
        zmp,
        /// ``zmp`` projected onto the BoS, ``(2,)``.
        zmp_limited,
        /// Whether ``zmp`` lay outside the BoS.
        saturated,
        /// Whether the state lies in ``O_inf`` (the ZMP stays in the BoS now
        /// and at every future step).
        admissible,
        /// ``min_i (a_i - S_i x_k)`` (m); negative outside ``O_inf``.
        margin,
    }
}

py_stabilizer! {
    /// The MOA-constrained regulator of section 5.7: the discretized planar
    /// LIP closed loop (5.81) with ``u = -K x``, ``K = [[k_px, k_dx, 0, 0],
    /// [0, 0, k_py, k_dy]]``, and its ``O_inf`` (at most 256 rows, built at
    /// construction with the GIL released). ``step(state)`` returns the ZMP
    /// reference, its BoS projection and whether the state is admissible.
    ///
    /// Keyword arguments (defaults: data set (5.17), ``dt = 5 ms``, the
    /// HOAP-2 foot, gains placing the poles at ``omega (-2, -3)``):
    /// ``com_height``, ``gravity``, ``dt``, ``k_px``, ``k_dx``, ``k_py``,
    /// ``k_dy``, ``bos``, ``discretization`` (``"euler"`` as printed, or
    /// ``"zoh"``).
    PyMoaRegulator(MoaRegulator<MOA_ROWS>, MoaRegulatorSettings) as "MoaRegulator" {
        new(s) => Python::attach(|py| py.detach(|| MoaRegulator::<MOA_ROWS>::new(&s))),
        settings {
            com_height: f64, gravity: f64, dt: f64, k_px: f64, k_dx: f64, k_py: f64, k_dy: f64,
            bos: Poly<'_>, discretization: String,
        }
        methods {
            /// One tick for the state ``(x_g, xdot_g, y_g, ydot_g)`` (m, m/s)
            /// about the desired gCoM.
            fn step(&mut self, state: &Bound<'_, PyAny>) -> PyResult<PyMoaRegulatorOutput> {
                let x = conv::matrix::<4, 1>("state", state)?;
                self.0.step(&x).py_err().map(PyMoaRegulatorOutput)
            }

            /// Whether ``state`` lies in ``O_inf``.
            fn is_admissible(&self, state: &Bound<'_, PyAny>) -> PyResult<bool> {
                self.0.is_admissible(&conv::matrix::<4, 1>("state", state)?).py_err()
            }

            /// The margin ``min_i (a_i - S_i x)`` of ``state`` (m).
            fn margin(&self, state: &Bound<'_, PyAny>) -> PyResult<f64> {
                self.0.margin(&conv::matrix::<4, 1>("state", state)?).py_err()
            }

            /// The precomputed ``O_inf`` (a copy).
            #[getter]
            fn set(&self) -> PyMoaSet {
                PyMoaSet(Box::new(*self.0.set()))
            }

            /// The ``(2, 4)`` feedback matrix ``K``.
            #[getter]
            fn gain_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                self.0.gain_matrix().to_py(py)
            }

            /// The discrete closed-loop matrix ``dA = A_k - B_k K`` (5.81), ``(4, 4)``.
            #[getter]
            fn closed_loop<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                self.0.closed_loop().to_py(py)
            }

            /// ``omega = sqrt(g/z_g)``, 1/s.
            #[getter]
            fn omega(&self) -> f64 {
                self.0.omega()
            }
        }
    }
}

py_output! {
    /// Output of ``VerticalForceLaw.force``.
    PyVerticalForceOutput(VerticalForceOutput) as "VerticalForceOutput" {
        /// The vertical reaction-force reference ``f_rz^ref >= 0`` (N).
        force,
        /// (5.80) before clamping to ``>= 0`` (N).
        force_unlimited,
        /// Whether (5.80) asked for a pulling force (clamped to 0).
        saturated,
    }
}

py_stabilizer! {
    /// The vertical CoM tracking law (5.80): ``f_rz^ref = m (zdd^des + g) +
    /// k_pv (z^des - z) + k_dv (zdot^des - zdot)``, clamped to ``>= 0``.
    ///
    /// Keyword arguments: ``mass`` (kg, 7), ``k_pv`` (N/m, 700), ``k_dv``
    /// (N s/m, 140), ``gravity`` (9.81).
    PyVerticalForceLaw(VerticalForceLaw, VerticalForceSettings) as "VerticalForceLaw" {
        new(s) => VerticalForceLaw::new(&s),
        settings { mass: f64, k_pv: f64, k_dv: f64, gravity: f64 }
        methods {
            /// (5.80) for the measured ``z`` (m), ``zdot`` (m/s) and the desired
            /// ``z_des``, ``zdot_des``, ``zdd_des`` (m, m/s, m/s^2).
            fn force(
                &self,
                z: f64,
                zdot: f64,
                z_des: f64,
                zdot_des: f64,
                zdd_des: f64,
            ) -> PyResult<PyVerticalForceOutput> {
                self.0.force(z, zdot, z_des, zdot_des, zdd_des).py_err().map(PyVerticalForceOutput)
            }
        }
    }
}

/// Gains ``(k_p, k_d)`` of ``u = -k_p x - k_d xdot`` placing the LIP poles
/// at ``omega q1``, ``omega q2`` (section 5.4.3): ``k_p = -(q1 q2 + 1)``,
/// ``k_d = (q1 + q2)/omega``.
#[pyfunction]
fn lip_pole_placement_gains(omega: f64, q1: f64, q2: f64) -> PyResult<(f64, f64)> {
    moareg::lip_pole_placement_gains(omega, q1, q2).py_err()
}

/// Registers the classes and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMoaSet>()?;
    m.add_class::<PyMoaRegulator>()?;
    m.add_class::<PyMoaRegulatorOutput>()?;
    m.add_class::<PyVerticalForceLaw>()?;
    m.add_class::<PyVerticalForceOutput>()?;
    m.add_function(wrap_pyfunction!(planar_lip_moa, m)?)?;
    m.add_function(wrap_pyfunction!(lip_omega, m)?)?;
    m.add_function(wrap_pyfunction!(lip_state_space, m)?)?;
    m.add_function(wrap_pyfunction!(planar_lip_state_space, m)?)?;
    m.add_function(wrap_pyfunction!(planar_gain_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(planar_lip_closed_loop, m)?)?;
    m.add_function(wrap_pyfunction!(is_schur_stable, m)?)?;
    m.add_function(wrap_pyfunction!(expm, m)?)?;
    m.add_function(wrap_pyfunction!(discretize, m)?)?;
    m.add_function(wrap_pyfunction!(lip_pole_placement_gains, m)?)?;
    Ok(())
}
