//! Bindings of the MOA machinery of section 5.7: `balance_core::stability::moa`
//! (state spaces, closed loops, `O_inf` sets), `math::discrete`
//! (discretization), and the MOA-constrained regulator with the vertical
//! force law (5.80), (5.81) of `stabilizer::moa_regulator`.

use balance_core::GRAVITY;
use balance_core::Vec2;
use balance_core::math::ConvexPolygon;
use balance_core::math::discrete::{self as disc, Discretization};
use balance_core::stability::moa::{self as moa, MoaSet, MoaSettings};
use balance_core::stabilizer::moa_regulator::{
    MoaRegulator, MoaRegulatorOutput, MoaRegulatorSettings, VerticalForceLaw, VerticalForceOutput,
    VerticalForceSettings,
};
use nalgebra::{SMatrix, SVector};

type Vec4 = nalgebra::Vector4<f64>;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::broadcast::{self as bc, Broadcast, Fixed};
use crate::conv::stub_types::MoaBos;
use crate::conv::{
    self, ArrayLike, CoreResult, F64Array, Field, Obj, ToArray, ToPy, py_output, py_stabilizer,
};
use crate::polygon::PyConvexPolygon;
use crate::stability::IntervalArg;

/// The largest number of rows of an `O_inf` built from Python: sets are
/// built with this capacity (on a helper thread with a stack large enough
/// for it) and then stored with the smallest capacity of [`CAPACITIES`]
/// that holds them.
pub const MAX_MOA_ROWS: usize = 4096;
/// Largest time-varying prefix of [`planar_lip_moa`] and [`lip_moa`].
pub const MOA_PREFIX: usize = 64;
/// The row capacities a set is stored with.
const CAPACITIES: [usize; 3] = [64, 512, MAX_MOA_ROWS];
/// Stack of the construction thread: the LP tableaux of a
/// `MAX_MOA_ROWS`-row set take about 1 MB; a generous reservation (only
/// touched pages are committed).
const BUILD_STACK: usize = 64 << 20;

/// Runs `f` (an MOA construction at capacity `MAX_MOA_ROWS`) on a thread
/// whose stack is large enough for it, whatever the calling thread has.
fn on_build_stack<T: Send>(f: impl FnOnce() -> T + Send) -> PyResult<T> {
    std::thread::scope(|scope| {
        std::thread::Builder::new()
            .name("moa-build".to_owned())
            .stack_size(BUILD_STACK)
            .spawn_scoped(scope, f)
            .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("MOA build thread: {e}")))?
            .join()
            .map_err(|_| pyo3::exceptions::PyRuntimeError::new_err("MOA build thread panicked"))
    })
}

/// An `O_inf` in `R^N` stored with the smallest capacity that holds it.
#[derive(Clone)]
enum Rows<const N: usize> {
    R64(Box<MoaSet<N, 64>>),
    R512(Box<MoaSet<N, 512>>),
    Max(Box<MoaSet<N, MAX_MOA_ROWS>>),
}

/// Evaluates `$body` with `$s` bound to the set inside a [`Rows`].
macro_rules! with_rows {
    ($rows:expr, |$s:ident| $body:expr) => {
        match $rows {
            Rows::R64($s) => $body,
            Rows::R512($s) => $body,
            Rows::Max($s) => $body,
        }
    };
}

impl<const N: usize> Rows<N> {
    fn shrink(set: MoaSet<N, MAX_MOA_ROWS>) -> balance_core::Result<Self> {
        Ok(if set.len() <= CAPACITIES[0] {
            Rows::R64(Box::new(set.with_capacity()?))
        } else if set.len() <= CAPACITIES[1] {
            Rows::R512(Box::new(set.with_capacity()?))
        } else {
            Rows::Max(Box::new(set))
        })
    }
}

/// The set of a [`PyMoaSet`]: the one-axis LIP (`N = 2`) or the planar one
/// (`N = 4`).
#[derive(Clone)]
enum AnySet {
    One(Rows<2>),
    Planar(Rows<4>),
}

macro_rules! with_set {
    ($set:expr, |$s:ident| $body:expr) => {
        match $set {
            AnySet::One(r) => with_rows!(r, |$s| $body),
            AnySet::Planar(r) => with_rows!(r, |$s| $body),
        }
    };
}

/// Broadcasts `$f` (of the set `$s` and one state `$v`) over the states
/// `$x` (of the set's dimension, 2 or 4) of the argument `$name`.
macro_rules! with_state {
    ($set:expr, $py:expr, $name:literal, $x:expr, |$s:ident, $v:ident| $f:expr) => {
        match &$set.0 {
            AnySet::One(r) => with_rows!(r, |$s| bc::map($py, [bc::vector($name, &$x, 2)?], |e| {
                let $v = e.vn::<2>(0);
                $f
            })),
            AnySet::Planar(r) => {
                with_rows!(r, |$s| bc::map($py, [bc::vector($name, &$x, 4)?], |e| {
                    let $v = e.vn::<4>(0);
                    $f
                }))
            }
        }
    };
}

/// `bos` of a one-axis set: an `Interval` or a pair `(min, max)`, about the
/// equilibrium; as the two output rows `u <= max`, `-u <= -min`.
fn interval_rows(bos: &Bound<'_, PyAny>) -> PyResult<([SVector<f64, 1>; 2], [f64; 2])> {
    let i = crate::stability::interval("bos", bos)?;
    Ok((
        [SVector::<f64, 1>::new(1.0), SVector::<f64, 1>::new(-1.0)],
        [i.max(), -i.min()],
    ))
}

/// The `(1, 2)` gain `K = [k_p, k_d]` of a one-axis set, from ``(2,)`` or
/// ``(1, 2)``.
fn gain_1d(k: &Bound<'_, PyAny>) -> PyResult<SMatrix<f64, 1, 2>> {
    conv::matrix::<1, 2>("k", k)
}

// --- O_inf --------------------------------------------------------------------------

/// A maximal output admissible set ``O_inf = {x : S x <= a}`` (section 5.7)
/// of the LIP about the equilibrium: one axis, state ``x = (x_g, xdot_g)``
/// (``n_states == 2``), or the planar LIP, ``x = (x_g, xdot_g, y_g,
/// ydot_g)`` (``n_states == 4``), in m and m/s. At most ``MAX_MOA_ROWS``
/// rows; the storage is sized to the set at construction. Build it with
/// ``lip_moa``, ``planar_lip_moa`` or ``MoaSet.from_closed_loop``. With unit
/// BoS normals, ``a_i - S_i x`` is the distance (m) of the predicted ZMP at
/// the row's step from the row's BoS edge. ``margin``, ``contains`` and
/// ``ray_extent`` broadcast over states (``x`` of shape ``(n_states,)`` or
/// ``(..., n_states)``).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "MoaSet", module = "humanoid_balance", frozen)]
pub struct PyMoaSet(AnySet);

crate::broadcast::py_methods! {
    impl PyMoaSet {
        getters {
            /// The state dimension: 2 (one axis) or 4 (planar).
            n_states: usize = |s| match s.0 {
                AnySet::One(_) => 2,
                AnySet::Planar(_) => 4,
            };
            /// The row capacity the set is stored with (64, 512 or
            /// ``MAX_MOA_ROWS``: the smallest that holds it).
            capacity: usize = |s| with_set!(&s.0, |s| s.as_lp().capacity());
            /// For each row, the prediction step ``k`` it constrains (the ZMP at
            /// ``t_k``).
            row_steps: Vec<usize> = |s| with_set!(&s.0, |s| s.row_steps().to_vec());
            /// Blocks examined by the construction: the ``l`` with ``O_l =
            /// O_{l+1}`` (plus the prefix length).
            iterations: usize = |s| with_set!(&s.0, |s| s.iterations());
        }

        /// ``O_inf`` of ``x_{k+1} = dA_k x_k`` (5.81) with the output constraint
        /// ``B_s (-K x_k) <= c`` of the BoS: ``dA_k = prefix[k]`` for the first
        /// ``len(prefix)`` steps, then ``closed_loop``. One axis:
        /// ``closed_loop`` ``(2, 2)``, ``k`` the ``(2,)`` (or ``(1, 2)``) gain
        /// ``(k_p, k_d)`` of ``u = -k_p x - k_d xdot``, ``bos`` an ``Interval``
        /// (or a pair). Planar: ``closed_loop`` ``(4, 4)``, ``k`` ``(2, 4)``,
        /// ``bos`` a ``ConvexPolygon``. Releases the GIL. ``ValueError`` for an
        /// unstable tail or a BoS not containing the equilibrium strictly
        /// inside; ``NotConvergedError`` if the construction does not converge
        /// in ``max_iterations`` blocks, ``CapacityError`` beyond
        /// ``MAX_MOA_ROWS`` rows.
        #[staticmethod]
        #[pyo3(signature = (closed_loop, k, bos, *, prefix = None, max_iterations = None, redundancy_tol = None, prune = None))]
        #[allow(clippy::too_many_arguments)]
        fn from_closed_loop(
            py: Python<'_>,
            closed_loop: ArrayLike<'_>,
            k: ArrayLike<'_>,
            bos: Obj<'_, MoaBos>,
            prefix: Option<Vec<ArrayLike<'_>>>,
            max_iterations: Option<usize>,
            redundancy_tol: Option<f64>,
            prune: Option<bool>,
        ) -> PyResult<Self> {
            let s = moa_settings(max_iterations, redundancy_tol, prune);
            let prefix = prefix.unwrap_or_default();
            match conv::shape_of("closed_loop", &closed_loop)?.as_slice() {
                [2, 2] => {
                    let tail = conv::matrix::<2, 2>("closed_loop", &closed_loop)?;
                    let k = gain_1d(&k)?;
                    let (normals, offsets) = interval_rows(&bos)?;
                    let prefix: Vec<SMatrix<f64, 2, 2>> = prefix
                        .iter()
                        .enumerate()
                        .map(|(i, m)| conv::matrix::<2, 2>(&format!("prefix[{i}]"), m))
                        .collect::<PyResult<_>>()?;
                    let rows = py
                        .detach(|| {
                            on_build_stack(|| {
                                MoaSet::<2, MAX_MOA_ROWS>::with_prefix(
                                    &prefix, &tail, &k, &normals, &offsets, &s,
                                )
                                .and_then(Rows::shrink)
                            })
                        })?
                        .py_err()?;
                    Ok(Self(AnySet::One(rows)))
                }
                [4, 4] => {
                    let tail = conv::matrix::<4, 4>("closed_loop", &closed_loop)?;
                    let k = conv::matrix::<2, 4>("k", &k)?;
                    let bos: ConvexPolygon = bos
                        .cast::<PyConvexPolygon>()
                        .map_err(|_| {
                            pyo3::exceptions::PyTypeError::new_err(
                                "bos: expected a ConvexPolygon for a planar (4, 4) closed loop",
                            )
                        })?
                        .get()
                        .0;
                    let prefix: Vec<SMatrix<f64, 4, 4>> = prefix
                        .iter()
                        .enumerate()
                        .map(|(i, m)| conv::matrix::<4, 4>(&format!("prefix[{i}]"), m))
                        .collect::<PyResult<_>>()?;
                    let rows = py
                        .detach(|| {
                            on_build_stack(|| {
                                MoaSet::<4, MAX_MOA_ROWS>::with_prefix(
                                    &prefix,
                                    &tail,
                                    &k,
                                    bos.normals(),
                                    bos.offsets(),
                                    &s,
                                )
                                .and_then(Rows::shrink)
                            })
                        })?
                        .py_err()?;
                    Ok(Self(AnySet::Planar(rows)))
                }
                other => Err(conv::bad_shape("closed_loop", "(2, 2) or (4, 4)", other)),
            }
        }

        /// Number of rows.
        fn __len__(&self) -> usize {
            with_set!(&self.0, |s| s.len())
        }

        /// The rows ``S`` as an ``(n, n_states)`` array.
        #[getter(S)]
        fn rows<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
            with_set!(&self.0, |s| rows_array(py, s.rows()))
        }

        /// The right sides ``a`` (m), ``(n,)``.
        #[getter]
        fn a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
            with_set!(&self.0, |s| PyArray1::from_slice(py, s.offsets()))
        }

        /// ``min_i (a_i - S_i x)`` (m): ``>= 0`` iff ``x`` is in ``O_inf``.
        fn margin<'py>(&self, py: Python<'py>, x: ArrayLike<'py>) -> PyResult<Broadcast<'py, f64>> {
            with_state!(self, py, "x", x, |s, x| s.margin(&x))
        }

        /// Whether ``x`` is in ``O_inf``.
        fn contains<'py>(&self, py: Python<'py>, x: ArrayLike<'py>) -> PyResult<Broadcast<'py, bool>> {
            with_state!(self, py, "x", x, |s, x| s.contains(&x))
        }

        /// The largest ``t >= 0`` with ``t d`` in ``O_inf`` (``inf`` if the ray
        /// stays inside).
        fn ray_extent<'py>(&self, py: Python<'py>, d: ArrayLike<'py>) -> PyResult<Broadcast<'py, f64>> {
            with_state!(self, py, "d", d, |s, x| s.ray_extent(&x))
        }

        fn __repr__(&self) -> String {
            format!(
                "MoaSet(n_states={}, rows={}, iterations={})",
                self.n_states(),
                self.__len__(),
                self.iterations()
            )
        }
    }
}

fn rows_array<'py, const N: usize>(
    py: Python<'py>,
    rows: &[SVector<f64, N>],
) -> Bound<'py, PyArray2<f64>> {
    let a = numpy::ndarray::Array2::from_shape_fn((rows.len(), N), |(i, j)| {
        rows.get(i).map_or(f64::NAN, |r| r[j])
    });
    numpy::IntoPyArray::into_pyarray(a, py)
}

/// ``O_inf`` of the one-axis LIP, state ``(x_g, xdot_g)``, with per-step
/// ``omega_k`` (1/s) for the first ``len(omegas)`` steps (at most 64; e.g.
/// from ``lip_omega(z_g(t), zdd_g(t))``) and then ``omega_tail``; ``dA_k``
/// by ``method`` (``"euler"`` as printed in 5.7, or ``"zoh"``) with step
/// ``dt`` (s); ``k`` the gain ``(k_p, k_d)`` of ``u = -k_p x - k_d xdot``
/// (``linear.lip_regulator_gains`` or ``linear.lip_discrete_gains``);
/// ``bos`` an ``Interval`` (or pair) about the equilibrium. Half the rows of
/// the planar form for a rectangular BoS. Releases the GIL.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (omegas, omega_tail, dt, k, bos, *, method = "euler", max_iterations = None, redundancy_tol = None, prune = None))]
#[allow(clippy::too_many_arguments)]
fn lip_moa(
    py: Python<'_>,
    omegas: Vec<f64>,
    omega_tail: f64,
    dt: f64,
    k: ArrayLike<'_>,
    bos: IntervalArg<'_>,
    method: &str,
    max_iterations: Option<usize>,
    redundancy_tol: Option<f64>,
    prune: Option<bool>,
) -> PyResult<PyMoaSet> {
    conv::check_finite("omegas", omegas.iter().copied())?;
    let k = gain_1d(&k)?;
    let bos = bos.value("bos")?;
    let method = discretization("method", method)?;
    let s = moa_settings(max_iterations, redundancy_tol, prune);
    let rows = py
        .detach(|| {
            on_build_stack(|| {
                moa::lip_moa::<MAX_MOA_ROWS, MOA_PREFIX>(
                    &omegas, omega_tail, dt, &k, &bos, method, &s,
                )
                .and_then(Rows::shrink)
            })
        })?
        .py_err()?;
    Ok(PyMoaSet(AnySet::One(rows)))
}

/// ``O_inf`` of the planar LIP with per-step ``omega_k`` (1/s) for the first
/// ``len(omegas)`` steps (at most 64; e.g. from ``lip_omega(z_g(t), zdd_g(t))``)
/// and then ``omega_tail``; ``dA_k`` by ``method`` (``"euler"`` as printed
/// in 5.7, or ``"zoh"``) with step ``dt`` (s), ``K`` the ``(2, 4)`` gain
/// (``planar_gain_matrix``), BoS about the equilibrium. Releases the GIL.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (omegas, omega_tail, dt, k, bos, *, method = "euler", max_iterations = None, redundancy_tol = None, prune = None))]
#[allow(clippy::too_many_arguments)]
fn planar_lip_moa(
    py: Python<'_>,
    omegas: Vec<f64>,
    omega_tail: f64,
    dt: f64,
    k: ArrayLike<'_>,
    bos: &PyConvexPolygon,
    method: &str,
    max_iterations: Option<usize>,
    redundancy_tol: Option<f64>,
    prune: Option<bool>,
) -> PyResult<PyMoaSet> {
    conv::check_finite("omegas", omegas.iter().copied())?;
    let k = conv::matrix::<2, 4>("k", &k)?;
    let method = discretization("method", method)?;
    let s = moa_settings(max_iterations, redundancy_tol, prune);
    let bos = bos.0;
    let rows = py
        .detach(|| {
            on_build_stack(|| {
                moa::planar_lip_moa::<MAX_MOA_ROWS, MOA_PREFIX>(
                    &omegas, omega_tail, dt, &k, &bos, method, &s,
                )
                .and_then(Rows::shrink)
            })
        })?
        .py_err()?;
    Ok(PyMoaSet(AnySet::Planar(rows)))
}

type Poly<'py> = PyRef<'py, PyConvexPolygon>;

pub(crate) fn discretization(name: &str, s: &str) -> PyResult<Discretization> {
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
    type Stub = String;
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
    conv::or_default!(
        d = MoaSettings {
            max_iterations,
            redundancy_tol,
            prune
        }
    )
}

// --- state spaces and discretization ----------------------------------------------

bc::functions! {
    /// ``omega(t) = sqrt((zdd + g)/z)`` of section 5.7 (cf. (4.14)), 1/s.
    fn lip_omega(z: f64, zdd: f64; g: f64 = GRAVITY) -> f64 = moa::lip_omega(z, zdd, g);
}

/// The LIP state space (5.15) of one axis: ``A = [[0, 1], [omega^2, 0]]``,
/// ``B = [0, -omega^2]``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn lip_state_space(py: Python<'_>, omega: f64) -> PyResult<(F64Array<'_>, F64Array<'_>)> {
    let (a, b) = moa::lip_state_space(omega).py_err()?;
    Ok((a.array(py), b.array(py)))
}

/// The two-axis LIP of section 5.7, state ``(x_g, xdot_g, y_g, ydot_g)``,
/// input the ZMP: ``A`` ``(4, 4)``, ``B`` ``(4, 2)``, block diagonal.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn planar_lip_state_space(py: Python<'_>, omega: f64) -> PyResult<(F64Array<'_>, F64Array<'_>)> {
    let (a, b) = moa::planar_lip_state_space(omega).py_err()?;
    Ok((a.array(py), b.array(py)))
}

/// The ``(2, 4)`` feedback ``K = [[k_px, k_dx, 0, 0], [0, 0, k_py, k_dy]]``
/// of ``u = -K x`` (the ERRATA reading of the printed ``diag``).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn planar_gain_matrix<'py>(
    py: Python<'py>,
    k_px: f64,
    k_dx: f64,
    k_py: f64,
    k_dy: f64,
) -> F64Array<'py> {
    moa::planar_gain_matrix(k_px, k_dx, k_py, k_dy).array(py)
}

/// ``dA = A_d - B_d K`` (5.81) of the planar LIP at ``omega`` (1/s),
/// discretized with step ``dt`` (s) by ``method``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (omega, dt, k, *, method = "euler"))]
fn planar_lip_closed_loop<'py>(
    py: Python<'py>,
    omega: f64,
    dt: f64,
    k: ArrayLike<'py>,
    method: &str,
) -> PyResult<F64Array<'py>> {
    let k = conv::matrix::<2, 4>("k", &k)?;
    let m = discretization("method", method)?;
    Ok(moa::planar_lip_closed_loop(omega, dt, &k, m)
        .py_err()?
        .array(py))
}

/// ``dA = A_d - B_d K`` (5.81) of the one-axis LIP at ``omega`` (1/s),
/// discretized with step ``dt`` (s) by ``method``, for the gain ``k =
/// (k_p, k_d)`` of ``u = -k_p x - k_d xdot``: ``(2, 2)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (omega, dt, k, *, method = "euler"))]
fn lip_closed_loop<'py>(
    py: Python<'py>,
    omega: f64,
    dt: f64,
    k: ArrayLike<'py>,
    method: &str,
) -> PyResult<F64Array<'py>> {
    let k = gain_1d(&k)?;
    let m = discretization("method", method)?;
    Ok(moa::lip_closed_loop(omega, dt, &k, m).py_err()?.array(py))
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
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn is_schur_stable(a: ArrayLike<'_>) -> PyResult<bool> {
    square_dispatch!("a", &a, |N| Ok(moa::is_schur_stable(
        &conv::matrix::<N, N>("a", &a)?
    )))
}

/// The matrix exponential ``exp(x)`` of a square matrix (n <= 6).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn expm<'py>(py: Python<'py>, x: ArrayLike<'py>) -> PyResult<F64Array<'py>> {
    square_dispatch!("x", &x, |N| {
        let m = conv::matrix::<N, N>("x", &x)?;
        Ok(disc::expm(&m).py_err()?.array_2d(py))
    })
}

/// Discretizes ``xdot = A x + B u`` with step ``dt`` (s): ``method="euler"``
/// (``A_k = dt A + E``, ``B_k = dt B``, as printed in section 5.7) or
/// ``"zoh"`` (exact zero-order hold, for the LIP the closed form (5.16)).
/// ``a`` is ``(n, n)`` with ``n <= 6``, ``b`` ``(n, m)`` with ``m <= 3``;
/// returns ``(A_d, B_d)`` as 2-D arrays.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (a, b, dt, *, method = "euler"))]
fn discretize<'py>(
    py: Python<'py>,
    a: ArrayLike<'py>,
    b: ArrayLike<'py>,
    dt: f64,
    method: &str,
) -> PyResult<(F64Array<'py>, F64Array<'py>)> {
    let method = discretization("method", method)?;
    let bshape = conv::shape_of("b", &b)?;
    let m = match bshape.as_slice() {
        [_, m] => *m,
        [_] => 1,
        s => return Err(conv::bad_shape("b", "(n, m)", s)),
    };
    macro_rules! with_m {
        ($n:expr) => {{
            const N_: usize = $n;
            let am = conv::matrix::<N_, N_>("a", &a)?;
            match m {
                1 => {
                    let p = disc::discretize(&am, &conv::matrix::<N_, 1>("b", &b)?, dt, method)
                        .py_err()?;
                    Ok((p.a.array_2d(py), p.b.array_2d(py)))
                }
                2 => {
                    let p = disc::discretize(&am, &conv::matrix::<N_, 2>("b", &b)?, dt, method)
                        .py_err()?;
                    Ok((p.a.array_2d(py), p.b.array_2d(py)))
                }
                3 => {
                    let p = disc::discretize(&am, &conv::matrix::<N_, 3>("b", &b)?, dt, method)
                        .py_err()?;
                    Ok((p.a.array_2d(py), p.b.array_2d(py)))
                }
                _ => Err(conv::bad_shape("b", "(n, m) with m <= 3", &bshape)),
            }
        }};
    }
    let ashape = conv::shape_of("a", &a)?;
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

/// A [`MoaRegulator`] whose `O_inf` is stored with the smallest capacity
/// that holds it (see [`MAX_MOA_ROWS`]).
pub enum AnyRegulator {
    /// At most 64 rows.
    R64(Box<MoaRegulator<64>>),
    /// At most 512 rows.
    R512(Box<MoaRegulator<512>>),
    /// At most `MAX_MOA_ROWS` rows.
    Max(Box<MoaRegulator<MAX_MOA_ROWS>>),
}

macro_rules! with_reg {
    ($reg:expr, |$r:ident| $body:expr) => {
        match $reg {
            AnyRegulator::R64($r) => $body,
            AnyRegulator::R512($r) => $body,
            AnyRegulator::Max($r) => $body,
        }
    };
}

impl AnyRegulator {
    /// Builds the regulator at capacity `MAX_MOA_ROWS` on the build thread
    /// (GIL released), then shrinks it.
    fn new(s: &MoaRegulatorSettings) -> PyResult<Self> {
        Python::attach(|py| {
            py.detach(|| {
                on_build_stack(|| -> balance_core::Result<AnyRegulator> {
                    let r = MoaRegulator::<MAX_MOA_ROWS>::new(s)?;
                    Ok(if r.set().len() <= CAPACITIES[0] {
                        AnyRegulator::R64(Box::new(r.with_capacity()?))
                    } else if r.set().len() <= CAPACITIES[1] {
                        AnyRegulator::R512(Box::new(r.with_capacity()?))
                    } else {
                        AnyRegulator::Max(Box::new(r))
                    })
                })
            })
        })?
        .py_err()
    }

    fn set(&self) -> AnySet {
        AnySet::Planar(match self {
            AnyRegulator::R64(r) => Rows::R64(Box::new(*r.set())),
            AnyRegulator::R512(r) => Rows::R512(Box::new(*r.set())),
            AnyRegulator::Max(r) => Rows::Max(Box::new(*r.set())),
        })
    }
}

py_output! {
    /// The ZMP reference ``u_k = -K x_k`` of the regulator (5.81), its BoS
    /// projection and the state's admissibility (``MoaRegulator.step``).
    broadcast PyMoaRegulatorOutput(MoaRegulatorOutput) as "MoaRegulatorOutput" {
        /// The ZMP reference ``u_k = -K x_k`` (m, about the desired gCoM), ``(2,)``.
        zmp: Vec2,
        /// ``zmp`` projected onto the BoS, ``(2,)``.
        zmp_limited: Vec2,
        /// Whether ``zmp`` lay outside the BoS.
        saturated: bool,
        /// Whether the state lies in ``O_inf`` (the ZMP stays in the BoS now
        /// and at every future step).
        admissible: bool,
        /// ``min_i (a_i - S_i x_k)`` (m); negative outside ``O_inf``.
        margin: f64,
    }
}

py_stabilizer! {
    /// The MOA-constrained regulator of section 5.7: the discretized planar
    /// LIP closed loop (5.81) with ``u = -K x``, ``K = [[k_px, k_dx, 0, 0],
    /// [0, 0, k_py, k_dy]]``, and its ``O_inf`` (at most ``MAX_MOA_ROWS``
    /// rows, built at construction with the GIL released). ``step(state)``
    /// returns the ZMP reference, its BoS projection and whether the state
    /// is admissible; ``step``, ``is_admissible`` and ``margin`` broadcast
    /// over states ``(4,)`` or ``(..., 4)``.
    ///
    /// Keyword arguments (defaults: data set (5.17), ``dt = 5 ms``, the
    /// HOAP-2 foot, gains placing the poles at ``omega (-2, -3)``):
    /// ``com_height``, ``gravity``, ``dt``, ``k_px``, ``k_dx``, ``k_py``,
    /// ``k_dy``, ``bos``, ``discretization`` (``"euler"`` as printed, or
    /// ``"zoh"``).
    PyMoaRegulator(AnyRegulator, MoaRegulatorSettings) as "MoaRegulator" {
        new(s) => AnyRegulator::new(&s),
        settings {
            com_height: f64, gravity: f64, dt: f64, k_px: f64, k_dx: f64, k_py: f64, k_dy: f64,
            bos: Poly<'_>, discretization: String,
        }
        getters {
            /// The precomputed ``O_inf`` (a copy).
            set: PyMoaSet = |s| PyMoaSet(s.0.set());
            /// ``omega = sqrt(gravity/com_height)`` (1/s) of the closed loop (5.81).
            omega: f64 = |s| with_reg!(&s.0, |r| r.omega());
        }
        broadcast {
            /// One tick for the state ``(x_g, xdot_g, y_g, ydot_g)`` (m, m/s)
            /// about the desired gCoM.
            fn step(&mut self, state: Vec4) -> MoaRegulatorOutput = with_reg!(&mut self.0, |r| r.step(&state));

            /// Whether ``state`` lies in ``O_inf``.
            fn is_admissible(&self, state: Vec4) -> bool = with_reg!(&self.0, |r| r.is_admissible(&state));

            /// The margin ``min_i (a_i - S_i x)`` of ``state`` (m).
            fn margin(&self, state: Vec4) -> f64 = with_reg!(&self.0, |r| r.margin(&state));
        }
        methods {

            /// The ``(2, 4)`` feedback matrix ``K``.
            #[getter]
            fn gain_matrix<'py>(&self, py: Python<'py>) -> F64Array<'py> {
                with_reg!(&self.0, |r| r.gain_matrix().array(py))
            }

            /// The discrete closed-loop matrix ``dA = A_k - B_k K`` (5.81), ``(4, 4)``.
            #[getter]
            fn closed_loop<'py>(&self, py: Python<'py>) -> F64Array<'py> {
                with_reg!(&self.0, |r| r.closed_loop().array(py))
            }

        }
    }
}
py_output! {
    /// The vertical reaction-force reference of (5.80), before and after
    /// the clamp to ``>= 0`` (``VerticalForceLaw.force``).
    broadcast PyVerticalForceOutput(VerticalForceOutput) as "VerticalForceOutput" {
        /// The vertical reaction-force reference ``f_rz^ref >= 0`` (N).
        force: f64,
        /// (5.80) before clamping to ``>= 0`` (N).
        force_unlimited: f64,
        /// Whether (5.80) asked for a pulling force (clamped to 0).
        saturated: bool,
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
        broadcast {
            /// (5.80) for the measured ``z`` (m), ``zdot`` (m/s) and the desired
            /// ``z_des``, ``zdot_des``, ``zdd_des`` (m, m/s, m/s^2).
            fn force(&self, z: f64, zdot: f64, z_des: f64, zdot_des: f64, zdd_des: f64) -> VerticalForceOutput =
                self.0.force(z, zdot, z_des, zdot_des, zdd_des);
        }
        methods {
        }
    }
}

/// Registers the classes and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::add!(m;
        classes: PyMoaSet, PyMoaRegulator, PyMoaRegulatorOutput, PyVerticalForceLaw, PyVerticalForceOutput;
        functions: planar_lip_moa, lip_moa, lip_closed_loop, lip_omega, lip_state_space,
            planar_lip_state_space, planar_gain_matrix, planar_lip_closed_loop, is_schur_stable, expm,
            discretize;
    );
    crate::add!(m; constants: MAX_MOA_ROWS: usize = MAX_MOA_ROWS;);
    Ok(())
}
