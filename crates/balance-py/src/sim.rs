//! Bindings of `balance-sim`: the demo's scenarios (every wired stabilizer
//! on its reduced-model plant after a push), the closed-loop runner and the
//! phase portraits. Simulation runs release the GIL. Re-exported by
//! `humanoid_balance.sim`.

use std::path::PathBuf;

use balance_sim::SimError;
use balance_sim::reduced::demo::{self, DemoOptions};
use balance_sim::reduced::scenario::{self, Outcome, RunResult};
use balance_sim::reduced::{ReducedCommand, ReducedController, ReducedObservation};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::stub_types::Callable;
use crate::conv::{self, Obj};

/// Maps a simulator error: core errors as in [`conv::err`], invalid
/// settings (e.g. an unknown scenario) as `ValueError`, I/O as `OSError`.
pub(crate) fn sim_err(e: SimError) -> PyErr {
    match e {
        SimError::Core(c) => conv::err(c),
        SimError::Io { .. } | SimError::Csv { .. } => PyOSError::new_err(e.chain()),
        other => PyValueError::new_err(other.chain()),
    }
}

/// Options of the demo's scenarios (the flags of ``balance-sim demo``), all
/// keyword-only with the CLI defaults: ``push`` (velocity change ``dv`` in
/// m/s, an impulse ``M dv``, 0.3), ``push_angle`` (degrees from ``x`` for 2D
/// plants, 30), ``push_force`` (N over ``push_duration`` instead of an
/// impulse; None), ``push_duration`` (s, 0.1), ``push_time`` (s, 0.5),
/// ``duration`` (simulated s per run, 4.0), ``lag`` (GRF lag ``T_p`` of
/// (5.32) in s; None: no lag), ``dt`` (control period, 1 ms),
/// ``physics_dt`` (largest RK4 step, 0.5 ms), ``nonlinear_ip`` (use the
/// nonlinear IP for the 1D runs, False).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "DemoOptions", module = "humanoid_balance.sim", frozen)]
#[derive(Clone)]
pub struct PyDemoOptions(DemoOptions);

#[cfg_attr(feature = "stub-gen", crate::gen_stub_pymethods)]
#[pymethods]
impl PyDemoOptions {
    #[new]
    #[pyo3(signature = (*, push = None, push_angle = None, push_force = None, push_duration = None, push_time = None, duration = None, lag = None, dt = None, physics_dt = None, nonlinear_ip = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        push: Option<f64>,
        push_angle: Option<f64>,
        push_force: Option<f64>,
        push_duration: Option<f64>,
        push_time: Option<f64>,
        duration: Option<f64>,
        lag: Option<f64>,
        dt: Option<f64>,
        physics_dt: Option<f64>,
        nonlinear_ip: Option<bool>,
    ) -> PyResult<Self> {
        let d = DemoOptions::default();
        let o = DemoOptions {
            out: d.out.clone(),
            push: conv::finite("push", push.unwrap_or(d.push))?,
            push_angle: conv::finite("push_angle", push_angle.unwrap_or(d.push_angle))?,
            push_force: push_force
                .map(|f| conv::finite("push_force", f))
                .transpose()?,
            push_duration: conv::finite("push_duration", push_duration.unwrap_or(d.push_duration))?,
            push_time: conv::finite("push_time", push_time.unwrap_or(d.push_time))?,
            duration: conv::finite("duration", duration.unwrap_or(d.duration))?,
            lag: lag.map(|l| conv::finite("lag", l)).transpose()?,
            dt: conv::finite("dt", dt.unwrap_or(d.dt))?,
            physics_dt: conv::finite("physics_dt", physics_dt.unwrap_or(d.physics_dt))?,
            nonlinear_ip: nonlinear_ip.unwrap_or(d.nonlinear_ip),
        };
        Ok(Self(o))
    }

    /// The options as a dict of keyword arguments.
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        Ok(
            conv::fields_of!(py, self.0; push, push_angle, push_force, push_duration, push_time,
            duration, lag, dt, physics_dt, nonlinear_ip),
        )
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let d = self.settings(py)?;
        let parts: Vec<String> = d
            .iter()
            .map(|(k, v)| Ok(format!("{}={}", k.str()?, v.repr()?)))
            .collect::<PyResult<_>>()?;
        Ok(format!("DemoOptions({})", parts.join(", ")))
    }
}

fn options(o: Option<&PyDemoOptions>) -> DemoOptions {
    o.map_or_else(DemoOptions::default, |o| o.0.clone())
}

/// The log and summary of one closed-loop run (``balance_sim`` scenario).
///
/// ``log`` holds one row per control tick as numpy arrays: ``t`` (s),
/// ``com``/``com_vel`` ``(n, 3)`` (m, m/s), ``xcom`` (5.12), ``cop_cmd``
/// (after the BoS projection), ``cop`` (actual), ``moment`` (centroidal,
/// N m) ``(n, 2)``, ``f_z`` (N) and ``saturated`` (bool).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "RunResult", module = "humanoid_balance.sim", frozen)]
pub struct PyRunResult(RunResult);

crate::broadcast::py_methods! {
    impl PyRunResult {
        getters {
            /// Scenario name.
            scenario: &str = |s| &s.0.scenario;
            /// Controller name.
            controller: &str = |s| &s.0.controller;
            /// Plant model name.
            model: &str = |s| s.0.model;
            /// ``"recovered"`` (no fall, the xCoM settled within 5 mm), ``"not_settled"``
            /// or ``"fell"``.
            outcome: &'static str = |s| match s.0.outcome {
                Outcome::Recovered => "recovered",
                Outcome::NotSettled => "not_settled",
                Outcome::Fell(_) => "fell",
            };
            /// When a fall was detected (s), else None.
            fall_time: Option<f64> = |s| match s.0.outcome {
                Outcome::Fell(t) => Some(t),
                _ => None,
            };
            /// Whether the run ended without a fall and settled.
            recovered: bool = |s| s.0.recovered();
            /// Whether a fall was detected.
            fell: bool = |s| s.0.fell();
            /// Peak ``|r_p|`` of the actual CoP about the ankle (m).
            peak_cop: f64 = |s| s.0.peak_cop;
            /// Final ``|r_ex - r_ex^des|`` (m).
            final_xcom_error: f64 = |s| s.0.final_xcom_error;
            /// A controller error that stopped the run, if any.
            error: Option<&str> = |s| s.0.error.as_deref();
        }

        /// The log as a dict of numpy arrays (see the class docs).
        #[getter]
        fn log<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
            let rows = &self.0.rows;
            let n = rows.len();
            let d = PyDict::new(py);
            let col =
                |f: &dyn Fn(&scenario::LogRow) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
            let mat3 = |f: &dyn Fn(&scenario::LogRow) -> balance_core::Vec3| {
                Array2::from_shape_fn((n, 3), |(i, j)| rows.get(i).map_or(f64::NAN, |r| f(r)[j]))
            };
            let mat2 = |f: &dyn Fn(&scenario::LogRow) -> balance_core::Vec2| {
                Array2::from_shape_fn((n, 2), |(i, j)| rows.get(i).map_or(f64::NAN, |r| f(r)[j]))
            };
            d.set_item("t", PyArray1::from_vec(py, col(&|r| r.t)))?;
            d.set_item("com", mat3(&|r| r.com).into_pyarray(py))?;
            d.set_item("com_vel", mat3(&|r| r.com_vel).into_pyarray(py))?;
            d.set_item("xcom", mat2(&|r| r.xcom).into_pyarray(py))?;
            d.set_item("cop_cmd", mat2(&|r| r.cop_cmd).into_pyarray(py))?;
            d.set_item("cop", mat2(&|r| r.cop).into_pyarray(py))?;
            d.set_item("moment", mat2(&|r| r.moment).into_pyarray(py))?;
            d.set_item("f_z", PyArray1::from_vec(py, col(&|r| r.f_z)))?;
            let sat: Vec<bool> = rows.iter().map(|r| r.saturated).collect();
            d.set_item("saturated", PyArray1::from_vec(py, sat))?;
            Ok(d)
        }

        /// The CSV text of the log (the ``balance-sim`` format).
        fn csv(&self) -> String {
            self.0.csv()
        }

        /// Number of logged ticks.
        fn __len__(&self) -> usize {
            self.0.rows.len()
        }

        fn __repr__(&self) -> String {
            format!(
                "RunResult(scenario={:?}, controller={:?}, model={:?}, outcome={:?}, peak_cop={:?}, final_xcom_error={:?})",
                self.0.scenario,
                self.0.controller,
                self.0.model,
                self.outcome(),
                self.0.peak_cop,
                self.0.final_xcom_error
            )
        }
    }
}

/// The names of the demo's scenarios for ``options`` (e.g.
/// ``"icp-lip1d"``, ``"lrwp-beyond-lip1d"``, ``"moa-pm3d"``).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (*, options = None))]
fn scenario_names(options: Option<PyRef<'_, PyDemoOptions>>) -> PyResult<Vec<String>> {
    let o = self::options(options.as_deref());
    let runs = demo::runs(&o).map_err(sim_err)?;
    Ok(runs.into_iter().map(|r| r.scenario.name).collect())
}

/// Runs the demo's scenarios named ``names`` (all when None) and returns
/// their results, without writing files. Releases the GIL while simulating.
/// ``ValueError`` for an unknown name.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (names = None, *, options = None))]
fn run_scenarios(
    py: Python<'_>,
    names: Option<Vec<String>>,
    options: Option<PyRef<'_, PyDemoOptions>>,
) -> PyResult<Vec<PyRunResult>> {
    let o = self::options(options.as_deref());
    let results = py
        .detach(move || -> Result<Vec<RunResult>, SimError> {
            let all = demo::runs(&o)?;
            if let Some(names) = &names {
                let known: Vec<&str> = all.iter().map(|r| r.scenario.name.as_str()).collect();
                if let Some(bad) = names.iter().find(|n| !known.contains(&n.as_str())) {
                    return Err(SimError::Setting(format!(
                        "unknown scenario {bad:?}; known: {}",
                        known.join(", ")
                    )));
                }
            }
            let mut out = Vec::new();
            for mut r in all {
                if names
                    .as_ref()
                    .is_some_and(|n| !n.contains(&r.scenario.name))
                {
                    continue;
                }
                out.push(scenario::run(&r.scenario, r.controller.as_mut())?);
            }
            Ok(out)
        })
        .map_err(sim_err)?;
    Ok(results.into_iter().map(PyRunResult).collect())
}

/// Runs one scenario of the demo (see ``scenario_names``) and returns its
/// result, without writing files. Releases the GIL while simulating.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (name, *, options = None))]
fn run_scenario(
    py: Python<'_>,
    name: String,
    options: Option<PyRef<'_, PyDemoOptions>>,
) -> PyResult<PyRunResult> {
    let mut v = run_scenarios(py, Some(vec![name]), options)?;
    v.pop()
        .ok_or_else(|| PyValueError::new_err("scenario: no result"))
}

/// Runs the demo like ``balance-sim demo``: every scenario (or only
/// ``only``), a CSV and an SVG per run, the phase portraits of Figs. 5.5,
/// 5.9 A/B and 5.13 (all runs only) and ``summary.txt``, into ``out``
/// (created). Returns ``(files, results)``. Releases the GIL.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (out, *, only = None, options = None))]
fn run_demo(
    py: Python<'_>,
    out: PathBuf,
    only: Option<String>,
    options: Option<PyRef<'_, PyDemoOptions>>,
) -> PyResult<(Vec<PathBuf>, Vec<PyRunResult>)> {
    let mut o = self::options(options.as_deref());
    o.out = out;
    let report = py
        .detach(move || demo::run_selected(&o, only.as_deref()))
        .map_err(sim_err)?;
    Ok((
        report.files,
        report.results.into_iter().map(PyRunResult).collect(),
    ))
}

/// Writes the phase portraits (Figs. 5.5, 5.9 A/B, 5.13) as SVG into
/// ``out`` (must exist) and returns the files.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn write_portraits(py: Python<'_>, out: PathBuf) -> PyResult<Vec<PathBuf>> {
    py.detach(move || {
        let mut files = Vec::new();
        demo::write_portraits(&out, &mut files).map(|()| files)
    })
    .map_err(sim_err)
}

/// A `ReducedController` calling a Python callable each tick (holds the GIL).
struct PyController<'py> {
    callable: Bound<'py, PyAny>,
    name: String,
    failure: Option<PyErr>,
}

impl PyController<'_> {
    fn observation<'py>(py: Python<'py>, o: &ReducedObservation) -> PyResult<Bound<'py, PyDict>> {
        use crate::conv::ToPy;
        let d = PyDict::new(py);
        d.set_item("t", o.t)?;
        d.set_item("dt", o.dt)?;
        d.set_item("com", o.com.to_py(py)?)?;
        d.set_item("com_vel", o.com_vel.to_py(py)?)?;
        d.set_item("xcom", o.xcom().to_py(py)?)?;
        d.set_item("cop", o.cop.to_py(py)?)?;
        d.set_item("cop_cmd_prev", o.cop_cmd_prev.to_py(py)?)?;
        d.set_item("omega", o.omega)?;
        d.set_item("z_g", o.z_g)?;
        d.set_item("mass", o.mass)?;
        d.set_item("g", o.g)?;
        d.set_item("bos", o.bos.to_py(py)?)?;
        d.set_item("moment_max", o.moment_max)?;
        d.set_item("com_des", o.com_des.to_py(py)?)?;
        Ok(d)
    }

    fn command(&self, o: &ReducedObservation, cmd: &mut ReducedCommand) -> PyResult<()> {
        let py = self.callable.py();
        let out = self.callable.call1((Self::observation(py, o)?,))?;
        if let Ok(d) = out.cast::<PyDict>() {
            for (k, v) in d.iter() {
                let key: String = k.extract()?;
                match key.as_str() {
                    "cop" => cmd.cop = conv::vec2("cop", &v)?,
                    "moment" => cmd.moment = conv::vec2("moment", &v)?,
                    "vertical_force" => {
                        cmd.vertical_force = if v.is_none() {
                            None
                        } else {
                            Some(conv::finite("vertical_force", v.extract()?)?)
                        }
                    }
                    other => {
                        return Err(PyValueError::new_err(format!(
                            "controller: unknown command key {other:?} (expected cop, moment, vertical_force)"
                        )));
                    }
                }
            }
        } else {
            cmd.cop = conv::vec2("cop", &out)?;
        }
        Ok(())
    }
}

impl ReducedController for PyController<'_> {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn reset(&mut self) {
        if let Ok(r) = self.callable.getattr("reset")
            && let Err(e) = r.call0()
        {
            self.failure.get_or_insert(e);
        }
    }

    fn step(
        &mut self,
        obs: &ReducedObservation,
        cmd: &mut ReducedCommand,
    ) -> Result<(), balance_core::Error> {
        if self.failure.is_some() {
            return Err(balance_core::Error::Infeasible {
                name: "python controller",
            });
        }
        match self.command(obs, cmd) {
            Ok(()) => Ok(()),
            Err(e) => {
                self.failure = Some(e);
                Err(balance_core::Error::Infeasible {
                    name: "python controller",
                })
            }
        }
    }
}

/// Runs the plant, push and timing of the demo scenario ``name`` with a
/// Python controller instead of its stabilizer. ``controller(obs)`` is
/// called every control tick with a dict (``t``, ``dt``, ``com``,
/// ``com_vel``, ``xcom`` (5.12), ``cop`` (actual), ``cop_cmd_prev``,
/// ``omega``, ``z_g``, ``mass``, ``g``, ``bos`` (``ConvexPolygon``),
/// ``moment_max``, ``com_des``) and returns the desired CoP ``(2,)`` (the
/// plant projects it onto the BoS) or a dict with any of ``cop``,
/// ``moment`` (``(m_x, m_y)``, N m) and ``vertical_force`` (N, point-mass
/// plant). ``controller.reset()`` is called first if it exists. An
/// exception in the controller stops the run and is re-raised. Holds the
/// GIL (it calls Python every tick).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (name, controller, *, options = None))]
fn run_with_controller(
    name: String,
    controller: Obj<'_, Callable>,
    options: Option<PyRef<'_, PyDemoOptions>>,
) -> PyResult<PyRunResult> {
    let o = self::options(options.as_deref());
    let runs = demo::runs(&o).map_err(sim_err)?;
    let known: Vec<String> = runs.iter().map(|r| r.scenario.name.clone()).collect();
    let run = runs
        .into_iter()
        .find(|r| r.scenario.name == name)
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "unknown scenario {name:?}; known: {}",
                known.join(", ")
            ))
        })?;
    let label = controller
        .getattr("__name__")
        .and_then(|n| n.extract::<String>())
        .unwrap_or_else(|_| "python".to_owned());
    let mut c = PyController {
        callable: controller.0,
        name: label,
        failure: None,
    };
    let result = scenario::run(&run.scenario, &mut c).map_err(sim_err)?;
    if let Some(e) = c.failure {
        return Err(e);
    }
    Ok(PyRunResult(result))
}

/// Registers the classes and functions (flat in `_native`; the Python
/// module `humanoid_balance.sim` re-exports them).
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyDemoOptions>()?;
    m.add_class::<PyRunResult>()?;
    m.add_function(wrap_pyfunction!(scenario_names, m)?)?;
    m.add_function(wrap_pyfunction!(run_scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(run_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(run_demo, m)?)?;
    m.add_function(wrap_pyfunction!(run_with_controller, m)?)?;
    m.add_function(wrap_pyfunction!(write_portraits, m)?)?;
    crate::add!(m;
        constants: BEYOND_PUSH: f64 = demo::BEYOND_PUSH, DEFAULT_LAG: f64 = demo::DEFAULT_LAG,
            LAG_ICP_DT: f64 = demo::LAG_ICP_DT;
    );
    Ok(())
}
