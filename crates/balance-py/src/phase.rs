//! Binding of `balance_core::stability::phase`: LIP phase-plane
//! trajectories under a law, for one or many initial states in one call.
//! Re-exported by `humanoid_balance.sim` (and used by
//! `humanoid_balance.plot`).

use balance_core::stability::phase::{LawSampling, LipPhaseBatch, PhaseSettings};
use numpy::ndarray::{Array2, ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArray1, PyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::conv::stub_types::{ConvergedTest, PhaseLaw};
use crate::conv::{self, ArrayLike, Broadcast, F64Array, Obj};
use crate::zmp::PyBestComZmp;

/// Trajectories of :func:`lip_phase_trajectory`: ``t`` ``(m,)`` (s, from 0
/// to exactly ``t_end``), ``x``, ``v`` (m, m/s) of shape ``batch + (m,)``
/// where ``batch`` is the broadcast shape of ``x0`` and ``v0`` (``()`` for
/// scalars), ``points`` of shape ``batch + (m, 2)`` (rows ``(x_g,
/// xdot_g)``, the input of :func:`humanoid_balance.plot.plot_trajectories`),
/// ``converged`` (bool or bool array: the convergence test at ``t_end``)
/// and ``t_exit`` (s, when ``|x_g|`` first exceeded ``x_limit``; ``inf`` if
/// never). The last recorded point is always the state at ``t_end`` (or at
/// the exit, for a state that left ``x_limit``).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "PhaseTrajectory", module = "humanoid_balance.sim", frozen)]
pub struct PyPhaseTrajectory {
    /// Record times ``(m,)`` (s), from 0 to exactly ``t_end``.
    #[pyo3(get)]
    t: Py<PyArrayDyn<f64>>,
    /// gCoM positions ``x_g`` (m), ``batch + (m,)``.
    #[pyo3(get)]
    x: Py<PyArrayDyn<f64>>,
    /// gCoM velocities ``xdot_g`` (m/s), ``batch + (m,)``.
    #[pyo3(get)]
    v: Py<PyArrayDyn<f64>>,
    /// Rows ``(x_g, xdot_g)``, ``batch + (m, 2)``.
    #[pyo3(get)]
    points: Py<PyArrayDyn<f64>>,
    converged: Py<PyAny>,
    t_exit: Py<PyAny>,
}

#[cfg_attr(feature = "stub-gen", crate::gen_stub_pymethods)]
#[pymethods]
impl PyPhaseTrajectory {
    /// The convergence test at ``t_end`` (bool, or a bool array ``batch``).
    #[getter]
    fn converged<'py>(&self, py: Python<'py>) -> Broadcast<'py, bool> {
        Broadcast::new(self.converged.bind(py).clone())
    }

    /// When ``|x_g|`` first exceeded ``x_limit`` (s); ``inf`` if never
    /// (a float, or an array ``batch``).
    #[getter]
    fn t_exit<'py>(&self, py: Python<'py>) -> Broadcast<'py, f64> {
        Broadcast::new(self.t_exit.bind(py).clone())
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let shape = self.x.bind(py).getattr("shape")?.repr()?.to_string();
        let m = self.t.bind(py).len();
        Ok(format!("PhaseTrajectory(shape={shape}, points={m})"))
    }
}

/// `x0`, `v0` broadcast to one shape and flattened (C order).
fn initial_states(
    x0: ArrayLike<'_>,
    v0: ArrayLike<'_>,
) -> PyResult<(Vec<usize>, Vec<f64>, Vec<f64>)> {
    let xa = conv::array("x0", &x0)?;
    let va = conv::array("v0", &v0)?;
    let (xs, vs) = (xa.shape().to_vec(), va.shape().to_vec());
    let ndim = xs.len().max(vs.len());
    let pad = |s: &[usize]| -> Vec<usize> {
        let mut p = vec![1; ndim - s.len()];
        p.extend_from_slice(s);
        p
    };
    let (px, pv) = (pad(&xs), pad(&vs));
    let mut shape = Vec::with_capacity(ndim);
    for (&a, &b) in px.iter().zip(&pv) {
        shape.push(match (a, b) {
            (a, b) if a == b => a,
            (1, b) => b,
            (a, 1) => a,
            _ => {
                return Err(PyValueError::new_err(format!(
                    "x0, v0: shapes {} and {} do not broadcast",
                    conv::shape_str(&xs),
                    conv::shape_str(&vs)
                )));
            }
        });
    }
    let flat = |a: &conv::Array<'_>, name: &str| -> PyResult<Vec<f64>> {
        let b = a
            .as_array()
            .broadcast(IxDyn(&shape))
            .ok_or_else(|| PyValueError::new_err(format!("{name}: cannot broadcast")))?
            .iter()
            .copied()
            .collect::<Vec<f64>>();
        conv::check_finite(name, b.iter().copied())?;
        Ok(b)
    };
    Ok((shape.clone(), flat(&xa, "x0")?, flat(&va, "v0")?))
}

/// A law called with the whole batch.
enum Law<'py> {
    /// The best CoM-ZMP regulator's limited law (5.27)-(5.31), `x_des = 0`.
    BestComZmp(balance_core::stabilizer::best_com_zmp::BestComZmp),
    /// A Python callable `law(x, v) -> u` on arrays of shape `(n,)`.
    Python(Bound<'py, PyAny>),
}

/// The law of `obj`: a `BestComZmp` (evaluated in Rust) or a callable.
fn law<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Law<'py>> {
    if let Ok(r) = obj.cast::<PyBestComZmp>() {
        return Ok(Law::BestComZmp(r.borrow().0));
    }
    if obj.is_callable() {
        return Ok(Law::Python(obj.clone()));
    }
    Err(PyTypeError::new_err(
        "law: expected a callable law(x, v) -> u or a stabilizers.BestComZmp",
    ))
}

/// Records of the states at the recorded steps, row-major `(m, n)`.
struct Records {
    t: Vec<f64>,
    x: Vec<f64>,
    v: Vec<f64>,
}

impl Records {
    fn push(&mut self, b: &LipPhaseBatch) {
        self.t.push(b.t());
        self.x.extend_from_slice(b.x());
        self.v.extend_from_slice(b.v());
    }
}

/// Integrates the batch to the end, recording every `every` steps and the
/// final state.
fn integrate<E: From<balance_core::Error>>(
    b: &mut LipPhaseBatch,
    every: usize,
    law: &mut impl FnMut(&[f64], &[f64], &mut [f64]) -> Result<(), E>,
) -> Result<Records, E> {
    let mut r = Records {
        t: Vec::new(),
        x: Vec::new(),
        v: Vec::new(),
    };
    r.push(b);
    while b.step(law)? {
        if b.steps_done().is_multiple_of(every) || b.is_done() {
            r.push(b);
        }
    }
    Ok(r)
}

/// A Python exception raised inside the law, carried through the core.
struct LawError(PyErr);

impl From<balance_core::Error> for LawError {
    fn from(e: balance_core::Error) -> Self {
        LawError(conv::err(e))
    }
}

/// `(m, n)` records as an array of shape `batch + (m,)`.
fn batch_major<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    m: usize,
    batch: &[usize],
) -> PyResult<F64Array<'py>> {
    let n = batch.iter().product::<usize>();
    let a = Array2::from_shape_vec((m, n), data)
        .map_err(|e| PyValueError::new_err(format!("records: {e}")))?;
    let t = a.reversed_axes().as_standard_layout().into_owned();
    let mut shape = batch.to_vec();
    shape.push(m);
    let (flat, _) = t.into_raw_vec_and_offset();
    let d = ArrayD::from_shape_vec(IxDyn(&shape), flat)
        .map_err(|e| PyValueError::new_err(format!("records: {e}")))?;
    Ok(conv::dyn_array(d.into_pyarray(py)))
}

/// The LIP (5.15) in the phase plane, ``xddot_g = omega^2 (x_g - u)``, under
/// a law ``u`` (a CoP, ZMP or CMP, m) from the initial states ``(x0, v0)``
/// (m, m/s; scalars or arrays, broadcast together: a whole grid of initial
/// states in one call), by RK4 with step ``dt`` for ``t_end`` s (the last
/// step shortened so that the final state is at exactly ``t_end``).
///
/// ``law`` is a callable ``law(x, v) -> u`` called with all states at once
/// (1-D arrays of the flattened batch; return an array of that length or a
/// scalar), or a :class:`~humanoid_balance.stabilizers.BestComZmp`, whose
/// limited law (5.27)-(5.31) with ``x_des = 0`` runs in Rust without a
/// Python call (the GIL is released). ``sampling="held"`` evaluates the law
/// once per step and holds it (the sampled-data loop, zero-order hold);
/// ``"continuous"`` at every RK4 stage (the continuous loop, (5.28) and
/// (5.29) while a limiter is active). Every ``every``-th step is recorded,
/// plus the final state. A state with ``|x_g| > x_limit`` (m) stops there
/// (``t_exit``). ``converged`` is the test applied at ``t_end``: a
/// tolerance (m) for ``max(|x_g|, |x_ex|) <= tol`` (``x_ex = x_g +
/// xdot_g/omega``) or a callable ``(x, v) -> bool array`` on the final
/// states. ``omega`` defaults to data set (5.17). Returns a
/// :class:`PhaseTrajectory`.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (law, x0, v0, *, omega = None, t_end = 10.0, dt = 1e-3, sampling = "held", every = 10, converged = None, x_limit = 1.0))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn lip_phase_trajectory<'py>(
    py: Python<'py>,
    law: Obj<'py, PhaseLaw>,
    x0: ArrayLike<'py>,
    v0: ArrayLike<'py>,
    omega: Option<f64>,
    t_end: f64,
    dt: f64,
    sampling: &str,
    every: usize,
    converged: Option<Obj<'py, ConvergedTest>>,
    x_limit: f64,
) -> PyResult<PyPhaseTrajectory> {
    let d = PhaseSettings::default();
    let sampling = match sampling {
        "held" => LawSampling::Held,
        "continuous" => LawSampling::Continuous,
        other => {
            return Err(PyValueError::new_err(format!(
                "sampling: expected 'held' or 'continuous', got {other:?}"
            )));
        }
    };
    if every == 0 {
        return Err(PyValueError::new_err("every: must be >= 1"));
    }
    let settings = PhaseSettings {
        omega: omega.unwrap_or(d.omega),
        dt,
        t_end,
        sampling,
        x_limit,
    };
    let (batch, xs, vs) = initial_states(x0, v0)?;
    let n = xs.len();
    let mut b = conv::CoreResult::py_err(LipPhaseBatch::new(settings, &xs, &vs))?;
    let records = match self::law(&law)? {
        Law::BestComZmp(reg) => py
            .detach(|| {
                integrate(&mut b, every, &mut |x: &[f64], v: &[f64], u: &mut [f64]| {
                    for ((u, &x), &v) in u.iter_mut().zip(x).zip(v) {
                        *u = reg.step(x, v, 0.0)?.zmp;
                    }
                    Ok::<(), balance_core::Error>(())
                })
            })
            .map_err(conv::err)?,
        Law::Python(f) => {
            let mut call = |x: &[f64], v: &[f64], u: &mut [f64]| -> Result<(), LawError> {
                let out = f
                    .call1((PyArray1::from_slice(py, x), PyArray1::from_slice(py, v)))
                    .map_err(LawError)?;
                let a = conv::array("law output", &out).map_err(LawError)?;
                let view = a.as_array();
                let bv = view.broadcast(IxDyn(&[n])).ok_or_else(|| {
                    LawError(conv::bad_shape(
                        "law output",
                        &format!("() or ({n},)"),
                        a.shape(),
                    ))
                })?;
                for (u, &y) in u.iter_mut().zip(bv.iter()) {
                    *u = y;
                }
                Ok(())
            };
            integrate(&mut b, every, &mut call).map_err(|e| e.0)?
        }
    };
    let m = records.t.len();
    let x = batch_major(py, records.x, m, &batch)?;
    let v = batch_major(py, records.v, m, &batch)?;
    let points = numpy::ndarray::Array::from_shape_fn(
        {
            let mut s = batch.clone();
            s.extend_from_slice(&[m, 2]);
            IxDyn(&s)
        },
        |_| 0.0,
    );
    let points = conv::dyn_array(points.into_pyarray(py));
    points.set_item((pyo3::types::PyEllipsis::get(py), 0), &x)?;
    points.set_item((pyo3::types::PyEllipsis::get(py), 1), &v)?;
    // The convergence test on the final states.
    let w = settings.omega;
    let ok: Vec<bool> = match converged {
        Some(c) if c.is_callable() => {
            let out = c.call1((
                PyArray1::from_slice(py, b.x()),
                PyArray1::from_slice(py, b.v()),
            ))?;
            let np = py.import("numpy")?;
            let kw = pyo3::types::PyDict::new(py);
            pyo3::types::PyDictMethods::set_item(&kw, "dtype", "bool")?;
            let arr = np.call_method("asarray", (out,), Some(&kw))?;
            np.call_method1("broadcast_to", (arr, (n,)))
                .map_err(|_| PyValueError::new_err(format!("converged: expected {n} results")))?
                .call_method0("tolist")?
                .extract()?
        }
        other => {
            let tol = match other {
                None => 0.005,
                Some(t) => conv::finite("converged", t.extract::<f64>()?)?,
            };
            b.x()
                .iter()
                .zip(b.v())
                .zip(b.t_exit())
                .map(|((&x, &v), &te)| te == f64::INFINITY && x.abs().max((x + v / w).abs()) <= tol)
                .collect()
        }
    };
    let (converged, t_exit) = if batch.is_empty() {
        (
            pyo3::types::PyBool::new(py, ok.first().copied().unwrap_or(false))
                .to_owned()
                .into_any(),
            pyo3::types::PyFloat::new(py, b.t_exit().first().copied().unwrap_or(f64::NAN))
                .into_any(),
        )
    } else {
        (
            crate::broadcast::array_of(py, ok, &batch, 0)?,
            crate::broadcast::array_of(py, b.t_exit().to_vec(), &batch, 0)?,
        )
    };
    Ok(PyPhaseTrajectory {
        t: conv::dyn_array(PyArray1::from_vec(py, records.t)).unbind(),
        x: x.unbind(),
        v: v.unbind(),
        points: points.unbind(),
        converged: converged.unbind(),
        t_exit: t_exit.unbind(),
    })
}

/// Registers the class and the function.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPhaseTrajectory>()?;
    m.add_function(wrap_pyfunction!(lip_phase_trajectory, m)?)?;
    Ok(())
}
