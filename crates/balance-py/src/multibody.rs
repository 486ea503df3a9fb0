//! Bindings of `balance_sim::multibody`: the rapier3d-f64 multibody
//! simulator of the bundled HOAP-2-like robot, stepped from Python
//! (sections 5.8-5.14). Re-exported by `humanoid_balance.sim`.

use balance_sim::multibody::{
    Command, CommandMode, Controller, MomentImpulse, MultibodySim, Observation, run,
};
use balance_sim::{Push, PushPoint, PushProfile};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::stub_types::Callable;
use crate::conv::{self, ArrayLike, F64Array, Obj, ToArray, ToPy};
use crate::sim::sim_err;

/// A push on the simulated robot (the disturbance of Fig. 5.4 and the push
/// experiments of section 5.10.4): a constant force over a duration or an
/// impulse, at the CoM or at a point of a link. Build it with
/// ``Push.force`` or ``Push.impulse``; schedule it with
/// ``MultibodySim.schedule_push``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "Push", module = "humanoid_balance.sim", frozen)]
#[derive(Clone)]
pub struct PyPush(Push);

/// Where a push acts: the CoM (`link` None) or `point` (link frame, m,
/// default the origin) of `link`.
fn push_point(link: Option<String>, point: Option<ArrayLike<'_>>) -> PyResult<PushPoint> {
    Ok(match (link, conv::opt_vec3("point", point)?) {
        (None, None) => PushPoint::Com,
        (None, Some(_)) => {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "point: a point of application needs its link",
            ));
        }
        (Some(link), point) => PushPoint::Link {
            link,
            point: point.unwrap_or_default(),
        },
    })
}

crate::broadcast::py_methods! {
    impl PyPush {
        getters {
            /// Start time (s).
            start: f64 = |s| s.0.start;
            /// ``"force"`` or ``"impulse"``.
            kind: &'static str = |s| match s.0.profile {
                PushProfile::Force { .. } => "force",
                PushProfile::Impulse { .. } => "impulse",
            };
            /// Duration (s); 0 for an impulse.
            duration: f64 = |s| match s.0.profile {
                PushProfile::Force { duration, .. } => duration,
                PushProfile::Impulse { .. } => 0.0,
            };
            /// The link pushed, or None for a push at the CoM.
            link: Option<String> = |s| match &s.0.at {
                PushPoint::Com => None,
                PushPoint::Link { link, .. } => Some(link.clone()),
            };
        }

        /// A constant ``force`` (N, world, ``(3,)``) over ``[start, start +
        /// duration)`` (s), at the CoM, or at ``point`` (link frame, m; default
        /// the origin) of ``link``. ``ValueError`` for a negative or non-finite
        /// time.
        #[staticmethod]
        #[pyo3(signature = (start, duration, force, *, link = None, point = None))]
        fn force(
            start: f64,
            duration: f64,
            force: ArrayLike<'_>,
            link: Option<String>,
            point: Option<ArrayLike<'_>>,
        ) -> PyResult<Self> {
            let duration = conv::finite("duration", duration)?;
            if duration < 0.0 {
                return Err(pyo3::exceptions::PyValueError::new_err("duration: must be >= 0"));
            }
            let (start, at) = (conv::finite("start", start)?, push_point(link, point)?);
            Ok(Self(Push::force(start, duration, conv::vec3("force", &force)?, at)))
        }

        /// An ``impulse`` (N s, world, ``(3,)``) at ``start`` (s), at the CoM or
        /// at ``point`` of ``link`` (the simulator applies ``impulse / dt``
        /// over one physics step).
        #[staticmethod]
        #[pyo3(signature = (start, impulse, *, link = None, point = None))]
        fn impulse(
            start: f64,
            impulse: ArrayLike<'_>,
            link: Option<String>,
            point: Option<ArrayLike<'_>>,
        ) -> PyResult<Self> {
            let (start, at) = (conv::finite("start", start)?, push_point(link, point)?);
            Ok(Self(Push::impulse(start, conv::vec3("impulse", &impulse)?, at)))
        }

        /// The impulse delivered (N s, world): ``force * duration`` or the
        /// impulse, ``(3,)``.
        #[getter]
        fn total_impulse<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            self.0.total_impulse().array(py)
        }

        /// The point of application in the link frame (m), ``(3,)``, or None
        /// for a push at the CoM.
        #[getter]
        fn point<'py>(&self, py: Python<'py>) -> Option<F64Array<'py>> {
            match &self.0.at {
                PushPoint::Com => None,
                PushPoint::Link { point, .. } => Some(point.array(py)),
            }
        }

        fn __repr__(&self) -> String {
            let j = self.0.total_impulse();
            let at = match &self.0.at {
                PushPoint::Com => "com".to_owned(),
                PushPoint::Link { link, point } => {
                    format!("{link:?} at [{:?}, {:?}, {:?}]", point.x, point.y, point.z)
                }
            };
            format!(
                "Push({}, start={:?}, duration={:?}, total_impulse=[{:?}, {:?}, {:?}], at={at})",
                self.kind(),
                self.0.start,
                self.duration(),
                j.x,
                j.y,
                j.z
            )
        }
    }
}

/// The multibody simulator (rapier3d-f64, reduced coordinates) of the
/// bundled robot standing on flat ground in its nominal configuration:
/// ``MultibodySim.hoap2(*, dt=None, solver_iterations=None, grf_lag=None)``.
/// State in Pinocchio's convention (as ``Robot``); joint commands in
/// ``Robot.joint_names`` order. Not thread-safe: use it from one thread.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "MultibodySim", module = "humanoid_balance.sim", unsendable)]
pub struct PyMultibodySim(MultibodySim);

crate::broadcast::py_methods! {
    impl PyMultibodySim {
        getters {
            /// Simulation time (s).
            time: f64 = |s| s.0.time();
            /// Number of actuated joints.
            num_joints: usize = |s| s.0.num_joints();
            /// Total mass (kg).
            mass: f64 = |s| s.0.mass();
            /// Physics step (s).
            dt: f64 = |s| s.0.settings().dt;
        }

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

        /// The configuration and velocity ``(q (nq,), v (nv,))``.
        fn state<'py>(
            &self,
            py: Python<'py>,
        ) -> PyResult<(F64Array<'py>, F64Array<'py>)> {
            let (q, v) = self.0.state().map_err(sim_err)?;
            Ok((
                conv::dyn_array(PyArray1::from_slice(py, q.as_slice())),
                conv::dyn_array(PyArray1::from_slice(py, v.as_slice())),
            ))
        }

        /// Sets the configuration ``q`` and velocity ``v``.
        fn set_state(&mut self, q: ArrayLike<'_>, v: ArrayLike<'_>) -> PyResult<()> {
            let m = self.0.model();
            let q = conv::dvec("q", &q, m.nq)?;
            let v = conv::dvec("v", &v, m.nv)?;
            self.0.set_state(&q, &v).map_err(sim_err)
        }

        /// The CoM (m, world), ``(3,)``.
        fn com<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.0.com().array(py))
        }

        /// Linear and angular momentum about the CoM ``(p (3,), L (3,))``.
        fn momentum<'py>(&self, py: Python<'py>) -> (F64Array<'py>, F64Array<'py>) {
            let (p, l) = self.0.momentum();
            (p.array(py), l.array(py))
        }

        /// Applies the joint torques ``tau`` (clipped to the limits) and the
        /// scheduled disturbances, then advances one physics step.
        fn step_torque(&mut self, tau: ArrayLike<'_>) -> PyResult<()> {
            let n = self.0.num_joints();
            let tau = conv::dvec("tau", &tau, n)?;
            self.0.step_torque(&tau).map_err(sim_err)
        }

        /// One physics step of the joint PD servo ``tau = kp (q_ref - q) + kd
        /// (v_ref - v) + tau_ff`` (implicit in rapier; torque-limited).
        fn step_position(
            &mut self,
            q_ref: ArrayLike<'_>,
            v_ref: ArrayLike<'_>,
            kp: ArrayLike<'_>,
            kd: ArrayLike<'_>,
            tau_ff: ArrayLike<'_>,
        ) -> PyResult<()> {
            let n = self.0.num_joints();
            let (q, v) = (
                conv::dvec("q_ref", &q_ref, n)?,
                conv::dvec("v_ref", &v_ref, n)?,
            );
            let (p, d) = (conv::dvec("kp", &kp, n)?, conv::dvec("kd", &kd, n)?);
            let f = conv::dvec("tau_ff", &tau_ff, n)?;
            self.0.step_position(&q, &v, &p, &d, &f).map_err(sim_err)
        }

        /// Schedules a ``Push`` (``ValueError`` for a link the model does not
        /// have).
        fn schedule_push(&mut self, push: &PyPush) -> PyResult<()> {
            self.0.schedule_push(push.0.clone()).map_err(sim_err)
        }

        /// Schedules a moment impulse (N m s, world axes) on ``link`` at ``time``.
        fn schedule_moment_impulse(
            &mut self,
            link: String,
            impulse: ArrayLike<'_>,
            time: f64,
        ) -> PyResult<()> {
            let m = MomentImpulse {
                time: conv::finite("time", time)?,
                link,
                impulse: conv::vec3("impulse", &impulse)?,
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
            controller: Obj<'py, Callable>,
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
            let mut c = PyTorqueController::new(controller.0.unbind(), self.0.num_joints());
            let sim = &mut self.0;
            let r = py.detach(|| run(sim, &mut c, period, duration, None));
            if let Some(e) = c.failure {
                return Err(e);
            }
            let s = r.map_err(sim_err)?;
            Ok(conv::fields_of!(py, s; fell, min_com_height, steps, wall_time, real_time_factor,
                cpu_time, cpu_real_time_factor, physics_time, controller_time))
        }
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
            let v = conv::dvec("tau", &out, self.n)?;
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

/// Registers the classes.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::add!(m; classes: PyMultibodySim, PyPush;);
    Ok(())
}
