//! Bindings of `balance_sim::multibody`: the rapier3d-f64 multibody
//! simulator of the bundled HOAP-2-like robot, stepped from Python
//! (sections 5.8-5.14). Re-exported by `humanoid_balance.sim`.

use balance_sim::multibody::{
    Command, CommandMode, Controller, MomentImpulse, MultibodySim, Observation, run,
};
use balance_sim::{Push, PushPoint};
use numpy::{PyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::{self, ToPy};
use crate::sim::sim_err;

fn floats(name: &str, obj: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<f64>> {
    let a = conv::array(name, obj)?;
    let shape = a.shape().to_vec();
    if shape != [n] {
        return Err(conv::bad_shape(name, &conv::shape_str(&[n]), &shape));
    }
    let v: Vec<f64> = a.as_array().iter().copied().collect();
    conv::check_finite(name, v.iter().copied())?;
    Ok(v)
}

/// The multibody simulator (rapier3d-f64, reduced coordinates) of the
/// bundled robot standing on flat ground in its nominal configuration:
/// ``MultibodySim.hoap2(*, dt=None, solver_iterations=None, grf_lag=None)``.
/// State in Pinocchio's convention (as ``Robot``); joint commands in
/// ``Robot.joint_names`` order. Not thread-safe: use it from one thread.
#[pyclass(name = "MultibodySim", module = "humanoid_balance.sim", unsendable)]
pub struct PyMultibodySim(MultibodySim);

#[pymethods]
impl PyMultibodySim {
    /// The bundled robot with the simulator's HOAP-2 settings, optionally
    /// changing the physics step ``dt`` (s), the solver iterations and the
    /// GRF lag (s, (5.32)).
    #[staticmethod]
    #[pyo3(signature = (*, dt = None, solver_iterations = None, grf_lag = None))]
    fn hoap2(
        dt: Option<f64>,
        solver_iterations: Option<usize>,
        grf_lag: Option<f64>,
    ) -> PyResult<Self> {
        MultibodySim::hoap2(|s| {
            if let Some(d) = dt {
                s.dt = d;
            }
            if let Some(i) = solver_iterations {
                s.solver_iterations = i;
            }
            if let Some(l) = grf_lag {
                s.grf_lag = l;
            }
        })
        .map(Self)
        .map_err(sim_err)
    }

    /// Simulation time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.0.time()
    }

    /// Number of actuated joints.
    #[getter]
    fn num_joints(&self) -> usize {
        self.0.num_joints()
    }

    /// Total mass (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.0.mass()
    }

    /// Physics step (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.0.settings().dt
    }

    /// The configuration and velocity ``(q (nq,), v (nv,))``.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (q, v) = self.0.state().map_err(sim_err)?;
        Ok((
            PyArray1::from_slice(py, q.as_slice()).into_any(),
            PyArray1::from_slice(py, v.as_slice()).into_any(),
        ))
    }

    /// Sets the configuration ``q`` and velocity ``v``.
    fn set_state(&mut self, q: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<()> {
        let m = self.0.model();
        let q = floats("q", q, m.nq)?;
        let v = floats("v", v, m.nv)?;
        self.0.set_state(&q, &v).map_err(sim_err)
    }

    /// The CoM (m, world), ``(3,)``.
    fn com<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.0.com().to_py(py)
    }

    /// Linear and angular momentum about the CoM ``(p (3,), L (3,))``.
    fn momentum<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (p, l) = self.0.momentum();
        Ok((p.to_py(py)?, l.to_py(py)?))
    }

    /// Applies the joint torques ``tau`` (clipped to the limits) and the
    /// scheduled disturbances, then advances one physics step.
    fn step_torque(&mut self, tau: &Bound<'_, PyAny>) -> PyResult<()> {
        let n = self.0.num_joints();
        let tau = floats("tau", tau, n)?;
        self.0.step_torque(&tau).map_err(sim_err)
    }

    /// One physics step of the joint PD servo ``tau = kp (q_ref - q) + kd
    /// (v_ref - v) + tau_ff`` (implicit in rapier; torque-limited).
    fn step_position(
        &mut self,
        q_ref: &Bound<'_, PyAny>,
        v_ref: &Bound<'_, PyAny>,
        kp: &Bound<'_, PyAny>,
        kd: &Bound<'_, PyAny>,
        tau_ff: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let n = self.0.num_joints();
        let (q, v) = (floats("q_ref", q_ref, n)?, floats("v_ref", v_ref, n)?);
        let (p, d) = (floats("kp", kp, n)?, floats("kd", kd, n)?);
        let f = floats("tau_ff", tau_ff, n)?;
        self.0.step_position(&q, &v, &p, &d, &f).map_err(sim_err)
    }

    /// Schedules a push: ``force`` (N, world) on ``link`` at ``point`` (link
    /// frame, m) from ``start`` for ``duration`` s.
    #[pyo3(signature = (link, force, *, start, duration, point = None))]
    fn schedule_push(
        &mut self,
        link: String,
        force: &Bound<'_, PyAny>,
        start: f64,
        duration: f64,
        point: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let duration = conv::finite("duration", duration)?;
        if duration < 0.0 {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "duration: must be >= 0",
            ));
        }
        let push = Push::force(
            conv::finite("start", start)?,
            duration,
            conv::vec3("force", force)?,
            PushPoint::Link {
                link,
                point: point
                    .map(|p| conv::vec3("point", p))
                    .transpose()?
                    .unwrap_or_default(),
            },
        );
        self.0.schedule_push(push).map_err(sim_err)
    }

    /// Schedules a moment impulse (N m s, world axes) on ``link`` at ``time``.
    fn schedule_moment_impulse(
        &mut self,
        link: String,
        impulse: &Bound<'_, PyAny>,
        time: f64,
    ) -> PyResult<()> {
        let m = MomentImpulse {
            time: conv::finite("time", time)?,
            link,
            impulse: conv::vec3("impulse", impulse)?,
        };
        self.0.schedule_moment_impulse(m).map_err(sim_err)
    }

    /// The observation as a dict: ``time``, ``q``, ``v``, ``tau`` (applied
    /// joint torques), ``saturated`` (per joint), ``contacts`` (a list of
    /// dicts ``force``, ``moment``, ``frame_origin``, ``cop``, ``points``),
    /// ``zmp`` (net ZMP on the ground, or None) and ``normal_force`` (N).
    fn observe<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let o = self.0.observe().map_err(sim_err)?;
        observation_dict(py, &o)
    }

    /// Runs the Python controller ``controller(obs) -> tau`` on this
    /// simulation for ``duration`` s: every ``control_period`` s (rounded to
    /// whole physics steps) it is called with the observation dict of
    /// ``observe()`` and returns the joint torques ``(num_joints,)`` (N m,
    /// ``Robot.joint_names`` order; clipped to the torque limits, held over
    /// the period). The stepping releases the GIL, which is reacquired for
    /// each call. An exception (or a wrong shape, a non-finite torque) stops
    /// the controller: zero torque for the rest of the run, then the
    /// exception is re-raised. Returns the runner's summary dict (``fell``:
    /// CoM below half its initial height; ``min_com_height``, ``steps``,
    /// ``wall_time``, ``real_time_factor``, ``cpu_time``,
    /// ``cpu_real_time_factor``, ``physics_time``, ``controller_time``).
    #[pyo3(signature = (controller, *, duration, control_period = 0.001))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        controller: Bound<'py, PyAny>,
        duration: f64,
        control_period: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let duration = conv::finite("duration", duration)?;
        let period = conv::finite("control_period", control_period)?;
        if !controller.is_callable() {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "controller: expected a callable obs -> tau",
            ));
        }
        let mut c = PyTorqueController::new(controller.unbind(), self.0.num_joints());
        let sim = &mut self.0;
        let r = py.detach(|| run(sim, &mut c, period, duration, None));
        if let Some(e) = c.failure {
            return Err(e);
        }
        let s = r.map_err(sim_err)?;
        let d = PyDict::new(py);
        d.set_item("fell", s.fell)?;
        d.set_item("min_com_height", s.min_com_height)?;
        d.set_item("steps", s.steps)?;
        d.set_item("wall_time", s.wall_time)?;
        d.set_item("real_time_factor", s.real_time_factor)?;
        d.set_item("cpu_time", s.cpu_time)?;
        d.set_item("cpu_real_time_factor", s.cpu_real_time_factor)?;
        d.set_item("physics_time", s.physics_time)?;
        d.set_item("controller_time", s.controller_time)?;
        Ok(d)
    }
}

/// The observation as the dict of ``MultibodySim.observe()``.
pub(crate) fn observation_dict<'py>(
    py: Python<'py>,
    o: &Observation,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time", o.time)?;
    d.set_item("q", PyArray1::from_slice(py, o.q.as_slice()))?;
    d.set_item("v", PyArray1::from_slice(py, o.v.as_slice()))?;
    d.set_item("tau", PyArray1::from_slice(py, o.tau.as_slice()))?;
    d.set_item("saturated", PyArray1::from_slice(py, &o.saturated))?;
    let mut cs = Vec::new();
    for c in &o.contacts {
        let e = PyDict::new(py);
        e.set_item("force", c.force.to_py(py)?)?;
        e.set_item("moment", c.moment.to_py(py)?)?;
        e.set_item("frame_origin", c.frame_origin.to_py(py)?)?;
        e.set_item("cop", c.cop.to_py(py)?)?;
        e.set_item("points", c.points)?;
        cs.push(e);
    }
    d.set_item("contacts", cs)?;
    d.set_item("zmp", o.zmp.to_py(py)?)?;
    d.set_item("normal_force", o.normal_force)?;
    Ok(d)
}

/// A torque-mode [`Controller`] calling a Python callable `obs -> tau` each
/// control tick. It is stepped with the GIL released (inside
/// `Python::detach`) and reacquires it for the call. After the first
/// failure it commands zero torque and keeps the error for the caller.
pub(crate) struct PyTorqueController {
    callable: Py<PyAny>,
    n: usize,
    /// The first error raised by (or about) the callable.
    pub(crate) failure: Option<PyErr>,
}

impl PyTorqueController {
    pub(crate) fn new(callable: Py<PyAny>, num_joints: usize) -> Self {
        Self {
            callable,
            n: num_joints,
            failure: None,
        }
    }

    fn call(&self, obs: &Observation, tau: &mut [f64]) -> PyResult<()> {
        Python::attach(|py| {
            let out = self
                .callable
                .bind(py)
                .call1((observation_dict(py, obs)?,))?;
            let v = floats("tau", &out, self.n)?;
            tau.copy_from_slice(&v);
            Ok(())
        })
    }
}

impl Controller for PyTorqueController {
    fn step(&mut self, obs: &Observation, cmd: &mut Command) {
        cmd.mode = CommandMode::Torque;
        if self.failure.is_some() {
            cmd.tau.fill(0.0);
            return;
        }
        if let Err(e) = self.call(obs, cmd.tau.as_mut_slice()) {
            self.failure = Some(e);
            cmd.tau.fill(0.0);
        }
    }
}

/// Registers the class.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMultibodySim>()?;
    Ok(())
}
