//! Bindings of `balance_sim::push_recovery` and `balance_sim::push_map`:
//! the closed-loop runs of the bundled
//! robot on the rapier multibody simulator (`balance-sim run <scenario>`,
//! `balance-sim demo`) and the push map (`balance-sim push-map`), sections
//! 5.10.4 and 5.13. Re-exported by `humanoid_balance.sim`. Every run releases
//! the GIL.

use std::path::PathBuf;

use balance_core::Vec2;
use balance_sim::push_map::{self as map, PushMapRow};
use balance_sim::push_recovery::{self, ControllerKind, Recording, RunOptions, Scenario};
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::stub_types::ControllerArg;
use crate::conv::{self, F64Array, Obj};
use crate::multibody::PyTorqueController;
use crate::polygon::PyConvexPolygon;
use crate::sim::sim_err;

/// The result of one multibody closed-loop run (``run_multibody``).
///
/// ``log`` holds one row per control tick (1 kHz) as numpy arrays: ``t``
/// (s), ``com`` and ``dcm`` ``(n, 3)`` (m, world; DCM ``r_C + rdot_C /
/// omega``, ``omega = sqrt(g / z_C0)``), ``zmp`` ``(n, 2)`` (net ZMP, NaN
/// without contact), ``foot_cop`` ``(n, 2, 2)`` (left, right; NaN if
/// unloaded), ``foot_force`` ``(n, 2, 3)`` (N), ``tau`` ``(n, joints)``
/// (applied joint torques, N m). ``table()`` is the runner's full CSV log
/// as ``(header, (n, columns) array)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "MultibodyResult", module = "humanoid_balance.sim", frozen)]
pub struct PyMultibodyResult {
    r: Recording,
    opts: RunOptions,
    /// The push as given: impulse (N s) and direction.
    push: Option<(f64, Vec2)>,
    name: String,
}

crate::broadcast::py_methods! {
    impl PyMultibodyResult {
        getters {
            /// The controller name (``simple-balance``, ``hold``, ``off``, or the Python
            /// controller's ``__name__``).
            controller: &str = |s| &s.name;
            /// Whether the robot fell: CoM below half its initial height.
            fell: bool = |s| s.r.summary.fell;
            /// Not fallen.
            recovered: bool = |s| s.r.recovered();
            /// Lowest CoM height seen (m, world z).
            min_com_height: f64 = |s| s.r.summary.min_com_height;
            /// Physics steps taken (1 ms each).
            steps: u64 = |s| s.r.summary.steps;
            /// Wall-clock time of the simulation (s).
            wall_time: f64 = |s| s.r.summary.wall_time;
            /// Simulated time / wall time.
            real_time_factor: f64 = |s| s.r.summary.real_time_factor;
            /// Largest horizontal distance of the net ZMP from its initial value (m).
            peak_cop_excursion: f64 = |s| s.r.peak_cop_excursion;
            /// Smallest signed distance (m, positive inside) of the net ZMP to the
            /// support polygon and of each foot's CoP to its sole, over the loaded
            /// ticks.
            min_cop_margin: f64 = |s| s.r.min_cop_margin;
            /// The support polygon (convex hull of both soles, world, m).
            support: PyConvexPolygon = |s| PyConvexPolygon(s.r.support);
            /// Each sole's polygon (left, right; world, m).
            feet: (PyConvexPolygon, PyConvexPolygon) = |s| {
                let [l, r] = s.r.feet;
                (PyConvexPolygon(l), PyConvexPolygon(r))
            };
            /// The joint names (columns of ``log["tau"]``).
            joint_names: Vec<String> = |s| s.r.joint_names.clone();
        }

        /// The push ``(impulse N s, direction (2,))`` or None.
        #[getter]
        fn push<'py>(&self, py: Python<'py>) -> Option<(f64, Bound<'py, PyArray1<f64>>)> {
            self.push.map(|(j, d)| (j, conv::out_vec2(py, &d)))
        }

        /// The summary as a dict (the fields above but the polygons and log).
        fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
            let d = PyDict::new(py);
            d.set_item("controller", self.controller())?;
            d.set_item("fell", self.fell())?;
            d.set_item("recovered", self.recovered())?;
            d.set_item("min_com_height", self.min_com_height())?;
            d.set_item("steps", self.steps())?;
            d.set_item("wall_time", self.wall_time())?;
            d.set_item("real_time_factor", self.real_time_factor())?;
            d.set_item("peak_cop_excursion", self.peak_cop_excursion())?;
            d.set_item("min_cop_margin", self.min_cop_margin())?;
            Ok(d)
        }

        /// The log as a dict of numpy arrays (see the class docs).
        #[getter]
        fn log<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
            let rows = &self.r.ticks;
            let n = rows.len();
            let nj = self.r.joint_names.len();
            let d = PyDict::new(py);
            d.set_item(
                "t",
                PyArray1::from_vec(py, rows.iter().map(|r| r.t).collect()),
            )?;
            let m3 = |f: &dyn Fn(&push_recovery::Tick) -> balance_core::Vec3| {
                Array2::from_shape_fn((n, 3), |(i, j)| rows.get(i).map_or(f64::NAN, |r| f(r)[j]))
            };
            d.set_item("com", m3(&|r| r.com).into_pyarray(py))?;
            d.set_item("dcm", m3(&|r| r.dcm).into_pyarray(py))?;
            let zmp =
                Array2::from_shape_fn((n, 2), |(i, j)| rows.get(i).map_or(f64::NAN, |r| r.zmp[j]));
            d.set_item("zmp", zmp.into_pyarray(py))?;
            let cop = Array3::from_shape_fn((n, 2, 2), |(i, k, j)| {
                rows.get(i)
                    .and_then(|r| r.foot_cop.get(k))
                    .map_or(f64::NAN, |c| c[j])
            });
            d.set_item("foot_cop", cop.into_pyarray(py))?;
            let force = Array3::from_shape_fn((n, 2, 3), |(i, k, j)| {
                rows.get(i)
                    .and_then(|r| r.foot_force.get(k))
                    .map_or(f64::NAN, |c| c[j])
            });
            d.set_item("foot_force", force.into_pyarray(py))?;
            let tau = Array2::from_shape_fn((n, nj), |(i, j)| {
                rows.get(i)
                    .and_then(|r| r.tau.get(j))
                    .copied()
                    .unwrap_or(f64::NAN)
            });
            d.set_item("tau", tau.into_pyarray(py))?;
            Ok(d)
        }

        /// The runner's full log (``balance-sim`` CSV columns: time, q, v,
        /// joint torques, per-contact wrench and CoP, ZMP, normal force, CoM) as
        /// ``(header, (n, columns) array)``.
        fn table<'py>(&self, py: Python<'py>) -> (Vec<String>, Bound<'py, PyArray2<f64>>) {
            let l = &self.r.log;
            let c = l.header.len();
            let a = Array2::from_shape_fn((l.rows.len(), c), |(i, j)| {
                l.rows
                    .get(i)
                    .and_then(|r| r.get(j))
                    .copied()
                    .unwrap_or(f64::NAN)
            });
            (l.header.clone(), a.into_pyarray(py))
        }

        /// The full log as CSV text (the ``balance-sim`` format).
        fn csv(&self) -> PyResult<String> {
            self.r.log.to_csv().map_err(sim_err)
        }

        /// The CLI's short summary text.
        fn summary_text(&self) -> String {
            push_recovery::summary_text(&self.r, &self.opts, None)
        }

        /// Writes the CSV log and the four SVG plots (ground plane, time, GRFs,
        /// torques) into ``out`` (created) as ``<stem>.csv``,
        /// ``<stem>_<plot>.svg``; returns the files. Releases the GIL.
        fn write(&self, py: Python<'_>, out: PathBuf, stem: String) -> PyResult<Vec<PathBuf>> {
            let r = &self.r;
            py.detach(|| push_recovery::write_outputs(r, &out, &stem))
                .map_err(sim_err)
        }

        /// Number of logged ticks.
        fn __len__(&self) -> usize {
            self.r.ticks.len()
        }

        fn __repr__(&self) -> String {
            format!(
                "MultibodyResult(controller={:?}, recovered={}, min_com_height={:?}, peak_cop_excursion={:?}, ticks={})",
                self.controller(),
                if self.recovered() { "True" } else { "False" },
                self.r.summary.min_com_height,
                self.r.peak_cop_excursion,
                self.r.ticks.len()
            )
        }
    }
}

/// The multibody scenarios as ``(name, description)``: ``stand`` (no push),
/// ``push-x``, ``push-mx``, ``push-y``, ``push-my`` (a push of the
/// acceptance size along +x, -x, +y, -y unless ``impulse`` is given) and
/// ``demo`` (the demo's +x push, ``DEMO_IMPULSE``).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn multibody_scenarios() -> Vec<(&'static str, &'static str)> {
    Scenario::ALL
        .iter()
        .map(|s| (s.name(), s.description()))
        .collect()
}

/// Runs a named multibody scenario (see ``multibody_scenarios``) on the
/// bundled robot (rapier3d-f64, 1 ms physics steps, control at 1 kHz) under
/// ``controller``: ``"simple-balance"`` (the simple balance controller of
/// Fig. 5.25, (5.128), with the chapter's ``k_X = 300``, ``D_omega = 50``),
/// ``"hold"`` (joint position servo holding the initial posture) or
/// ``"off"`` (zero torque). The push is a force of ``impulse /
/// PUSH_DURATION`` on ``PUSH_LINK`` from ``PUSH_TIME`` (``impulse`` in N s;
/// default: the scenario's size, as on the CLI: ``DEMO_IMPULSE`` for
/// ``demo``, ``ACCEPTANCE_IMPULSES`` for the ``push-*`` ones). ``duration`` in
/// s (the CLI's default 4 s). ``solver_iterations``: rapier's (1, the
/// CLI's). Releases the GIL. ``ValueError`` for an unknown scenario or
/// controller.
///
/// ``controller`` may also be a Python callable ``controller(obs) -> tau``
/// (a custom torque controller): called every control tick (1 kHz) with the
/// observation dict of ``MultibodySim.observe()`` (``time``, ``q``, ``v``
/// in Pinocchio's convention, ``tau``, ``saturated``, ``contacts``, ``zmp``,
/// ``normal_force``), it returns the joint torques ``(25,)`` (N m,
/// ``Robot.joint_names`` order). The GIL is released while stepping and
/// reacquired for each call; an exception stops the controller (zero torque
/// afterwards) and is re-raised after the run.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (scenario, *, controller = None, duration = 4.0, impulse = None, solver_iterations = 1))]
fn run_multibody(
    py: Python<'_>,
    scenario: &str,
    controller: Option<Obj<'_, ControllerArg>>,
    duration: f64,
    impulse: Option<f64>,
    solver_iterations: usize,
) -> PyResult<PyMultibodyResult> {
    // A name (str) or a callable.
    let (kind, callable) = match controller {
        None => (ControllerKind::SimpleBalance, None),
        Some(c) => {
            if let Ok(name) = c.extract::<String>() {
                (ControllerKind::from_name(&name).map_err(sim_err)?, None)
            } else if c.is_callable() {
                (ControllerKind::Off, Some(c.0))
            } else {
                return Err(pyo3::exceptions::PyTypeError::new_err(
                    "controller: expected simple-balance, hold, off or a callable obs -> tau",
                ));
            }
        }
    };
    let scenario = Scenario::from_name(scenario).map_err(sim_err)?;
    let duration = conv::finite("duration", duration)?;
    if duration < 0.0 {
        return Err(PyValueError::new_err("duration: must be >= 0"));
    }
    let j = match impulse {
        Some(j) => conv::finite("impulse", j)?,
        None => scenario.default_impulse(),
    };
    let push = scenario.direction().map(|d| (j, d));
    let opts = RunOptions {
        controller: kind,
        duration,
        push: push.map(|(j, d)| push_recovery::torso_push(j, d)),
        solver_iterations,
        progress: false,
    };
    let o = opts.clone();
    let Some(callable) = callable else {
        let r = py.detach(move || push_recovery::run(&o)).map_err(sim_err)?;
        let name = kind.name().to_owned();
        return Ok(PyMultibodyResult {
            r,
            opts,
            push,
            name,
        });
    };
    let name = callable
        .getattr("__name__")
        .and_then(|n| n.extract::<String>())
        .unwrap_or_else(|_| "python".to_owned());
    let sim = push_recovery::scenario_sim(&opts).map_err(sim_err)?;
    let mut c = PyTorqueController::new(callable.unbind(), sim.num_joints());
    let r = py.detach(|| push_recovery::run_with(sim, &mut c, &o));
    if let Some(e) = c.failure {
        return Err(e);
    }
    let mut r = r.map_err(sim_err)?;
    r.controller.clone_from(&name);
    Ok(PyMultibodyResult {
        r,
        opts,
        push,
        name,
    })
}

/// The push map (``push_map``): per direction, the largest survived push
/// impulse found by bisection beside the bound of the dynamic stability
/// region (5.2), ``M omega s`` (``s`` the distance from the initial xCoM to
/// the support polygon's boundary along the direction). Arrays ``(n,)``:
/// ``angles`` (rad from +x), ``directions`` ``(n, 2)``, ``survived`` and
/// ``failed`` (the final bisection bracket, N s), ``bounds`` (N s).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "PushMap", module = "humanoid_balance.sim", frozen)]
pub struct PyPushMap {
    rows: Vec<PushMapRow>,
    controller: &'static str,
}

impl PyPushMap {
    fn col<'py>(&self, py: Python<'py>, f: impl Fn(&PushMapRow) -> f64) -> F64Array<'py> {
        conv::dyn_array(PyArray1::from_vec(py, self.rows.iter().map(f).collect()))
    }
}

crate::broadcast::py_methods! {
    impl PyPushMap {
        getters {
            /// The controller name.
            controller: &'static str = |s| s.controller;
        }

        /// Direction angles from +x (rad), ``(n,)``.
        #[getter]
        fn angles<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            self.col(py, |r| r.angle)
        }

        /// Unit push directions (world horizontal), ``(n, 2)``.
        #[getter]
        fn directions<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            let d: Vec<Vec2> = self
                .rows
                .iter()
                .map(|r| Vec2::new(r.angle.cos(), r.angle.sin()))
                .collect();
            conv::dyn_array(conv::out_points(py, &d))
        }

        /// Largest survived impulse found (N s), ``(n,)``.
        #[getter]
        fn survived<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            self.col(py, |r| r.survived)
        }

        /// Smallest failed impulse found (N s; ``= survived`` when the largest
        /// impulse tried survived), ``(n,)``.
        #[getter]
        fn failed<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            self.col(py, |r| r.failed)
        }

        /// The bound (5.2) ``M omega s`` per direction (N s, impulsive push),
        /// ``(n,)``.
        #[getter]
        fn bounds<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            self.col(py, |r| r.bound)
        }

        /// The bound (5.62) per direction (N s, impulsive push): ``M omega s'``
        /// with ``s'`` the distance to the support polygon enlarged by
        /// ``x_RW^max = m_c_max / (M g)`` per axis, for a controller that can
        /// use angular momentum, ``(n,)``.
        #[getter]
        fn bounds_am<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            self.col(py, |r| r.bound_am)
        }

        /// The CSV text of ``balance-sim push-map`` (angles in degrees).
        fn csv(&self) -> String {
            map::push_map_csv(&self.rows)
        }

        /// Writes ``push_map.csv`` and the polar plot ``push_map.svg`` into
        /// ``out`` (created), as ``balance-sim push-map`` does; returns the
        /// files.
        fn write(&self, out: PathBuf) -> PyResult<Vec<PathBuf>> {
            map::write_push_map(&self.rows, self.controller, &out)
                .map(Vec::from)
                .map_err(sim_err)
        }

        fn __len__(&self) -> usize {
            self.rows.len()
        }

        fn __repr__(&self) -> String {
            format!(
                "PushMap(controller={:?}, directions={})",
                self.controller,
                self.rows.len()
            )
        }
    }
}

/// The push map of ``balance-sim push-map``: for ``directions`` evenly
/// spaced horizontal directions from +x, the largest push impulse (N s, a
/// force over ``PUSH_DURATION`` on ``PUSH_LINK`` at ``PUSH_TIME``) that
/// ``controller`` survives within ``duration`` s, by ``bisections`` halvings
/// of ``[0, max_impulse]``, beside the bounds (5.2) and (5.62) (the latter
/// with centroidal moments up to ``m_c_max`` N m). Each trial is a full
/// run: ``directions * (bisections + 1)`` runs (slow in a debug build),
/// spread over ``threads`` worker threads. ``m_c_max`` defaults to Fig.
/// 5.13's 2 N m (``balance_sim::push_map::DEFAULT_M_C_MAX``). Releases the
/// GIL.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
#[pyo3(signature = (*, controller = "simple-balance", directions = 8, max_impulse = 6.0, bisections = 6, duration = 2.5, solver_iterations = 1, m_c_max = 2.0, threads = 1))]
#[allow(clippy::too_many_arguments)]
fn push_map(
    py: Python<'_>,
    controller: &str,
    directions: usize,
    max_impulse: f64,
    bisections: usize,
    duration: f64,
    solver_iterations: usize,
    m_c_max: f64,
    threads: usize,
) -> PyResult<PyPushMap> {
    let kind = ControllerKind::from_name(controller).map_err(sim_err)?;
    let max_impulse = conv::finite("max_impulse", max_impulse)?;
    let duration = conv::finite("duration", duration)?;
    if directions == 0 {
        return Err(PyValueError::new_err("directions: must be >= 1"));
    }
    if max_impulse <= 0.0 {
        return Err(PyValueError::new_err("max_impulse: must be > 0"));
    }
    let m_c_max = conv::finite("m_c_max", m_c_max)?;
    let settings = map::PushMapSettings {
        directions,
        max_impulse,
        bisections,
        m_c_max,
        threads: threads.max(1),
    };
    let rows = py
        .detach(move || {
            let f = map::push_survival(kind, duration, solver_iterations);
            map::push_map(f, &settings, false)
        })
        .map_err(sim_err)?;
    Ok(PyPushMap {
        rows,
        controller: kind.name(),
    })
}

/// The bound of the dynamic stability region (5.2) for a push toward
/// ``angle`` (rad from +x) on the bundled robot standing: ``M omega s``
/// (N s), ``s`` the distance from the initial xCoM to the support polygon's
/// boundary along the direction.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyfunction)]
#[pyfunction]
fn push_bound(py: Python<'_>, angle: f64) -> PyResult<f64> {
    let angle = conv::finite("angle", angle)?;
    py.detach(move || map::push_bound(angle)).map_err(sim_err)
}

/// Registers the classes, functions and constants.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let acc: Vec<(f64, (f64, f64))> = push_recovery::ACCEPTANCE_IMPULSES
        .iter()
        .map(|(j, d)| (*j, (d[0], d[1])))
        .collect();
    crate::add!(m;
        constants: CONTROL_PERIOD: f64 = push_recovery::CONTROL_PERIOD,
            PUSH_DURATION: f64 = push_recovery::PUSH_DURATION, PUSH_TIME: f64 = push_recovery::PUSH_TIME,
            PUSH_LINK: String = push_recovery::PUSH_LINK, DEMO_IMPULSE: f64 = push_recovery::DEMO_IMPULSE,
            ACCEPTANCE_IMPULSES: Vec<(f64, (f64, f64))> = acc;
    );
    m.add_class::<PyMultibodyResult>()?;
    m.add_class::<PyPushMap>()?;
    m.add_function(wrap_pyfunction!(multibody_scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(run_multibody, m)?)?;
    m.add_function(wrap_pyfunction!(push_map, m)?)?;
    m.add_function(wrap_pyfunction!(push_bound, m)?)?;
    Ok(())
}
