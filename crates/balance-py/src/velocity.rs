//! Bindings of velocity-level whole-body control (section 5.8): the
//! pseudoinverses, null-space projectors and task-priority composition of
//! `balance_core::wholebody::nullspace` ((5.86), (5.92), (5.95), (5.97)) and
//! the RAM/V controller (5.92)-(5.100). Re-exported by
//! `humanoid_balance.wholebody`.

use balance_core::Vec3;
use balance_core::model::{Data, Model};
use balance_core::wholebody::{
    AngularReference, LinkTarget, PinvSettings, Pseudoinverse, RamV, RamVOutput, RamVSettings,
    RamVTarget, ResolvedMomentum, ResolvedMomentumSettings, Task, TaskPriority,
};
use nalgebra::{Matrix3, Vector6};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::conv::stub_types::Frames;
use crate::conv::{self, ArrayLike, CoreResult, F64Array, Obj};
use crate::robot::{PyRobot, dmat, dvec};

fn settings(
    rank_tolerance: Option<f64>,
    damping: Option<f64>,
    max_sweeps: Option<usize>,
) -> PinvSettings {
    conv::or_default!(
        d = PinvSettings {
            rank_tolerance,
            damping,
            max_sweeps
        }
    )
}

/// Pseudoinverse and null-space projector of ``rows x cols`` matrices
/// (one-sided Jacobi SVD, buffers allocated once):
/// ``Pseudoinverse(rows, cols, *, rank_tolerance=1e-10, damping=0.0,
/// max_sweeps=60)``. ``compute(J)`` decomposes ``J``; then ``pinv`` is the
/// Moore-Penrose inverse ``J^+`` (``damping = lambda > 0``: the damped
/// least-squares inverse ``J^T (J J^T + lambda^2 E)^-1``) and
/// ``null_projector`` the orthogonal projector ``N(J) = E - J^+ J`` of
/// (5.86), (5.92) at the numerical rank (singular values above
/// ``rank_tolerance`` times the largest).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "Pseudoinverse", module = "humanoid_balance")]
pub struct PyPseudoinverse(Pseudoinverse);

crate::broadcast::py_methods! {
    impl PyPseudoinverse {
        getters {
            /// The numerical rank of the last ``compute``'s matrix.
            rank: usize = |s| s.0.rank();
            /// ``(rows, cols)`` of the matrices this inverts.
            shape: (usize, usize) = |s| s.0.shape();
        }

        #[new]
        #[pyo3(signature = (rows, cols, *, rank_tolerance = None, damping = None, max_sweeps = None))]
        fn new(
            rows: usize,
            cols: usize,
            rank_tolerance: Option<f64>,
            damping: Option<f64>,
            max_sweeps: Option<usize>,
        ) -> PyResult<Self> {
            let s = settings(rank_tolerance, damping, max_sweeps);
            Pseudoinverse::new(rows, cols, s).py_err().map(Self)
        }

        /// Decomposes ``j`` ``(rows, cols)``. ``NotConvergedError`` if the
        /// Jacobi sweeps hit ``max_sweeps``.
        fn compute(&mut self, j: ArrayLike<'_>) -> PyResult<()> {
            let (r, c) = self.0.shape();
            let j = conv::dmatrix("j", &j, r, c)?;
            self.0.compute(&j).py_err()
        }

        /// ``J^+`` of the last ``compute``, ``(cols, rows)``.
        #[getter]
        fn pinv<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            dmat(py, self.0.pinv())
        }

        /// ``N(J)`` of the last ``compute``, ``(cols, cols)``.
        #[getter]
        fn null_projector<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            dmat(py, self.0.null_projector())
        }

        /// The singular values of the last ``compute``, ``(min(rows, cols),)``
        /// (unordered).
        #[getter]
        fn singular_values<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            conv::dyn_array(numpy::PyArray1::from_slice(py, self.0.singular_values()))
        }

        fn __repr__(&self) -> String {
            let (r, c) = self.0.shape();
            format!("Pseudoinverse(rows={r}, cols={c}, rank={})", self.0.rank())
        }
    }
}

/// Task-priority composition of velocity-level tasks ``J_k qdot = x_k``,
/// highest first (the recursive form of (2.86); (5.92), (5.95), (5.97) are
/// its two- to four-level cases): ``TaskPriority(n, task_rows, *,
/// rank_tolerance=1e-10, damping=0.0, max_sweeps=60)`` for ``n`` joint
/// velocities and ``task_rows[k]`` rows at level ``k``. ``solve(tasks,
/// qdot_u=None)`` with ``tasks`` a sequence of ``(J_k (m_k, n), x_k
/// (m_k,))`` returns ``qdot`` ``(n,)``: each level met as well as it can be
/// in the null space of the levels above (a lower level never changes a
/// higher level's task velocity, with ``damping = 0``), then ``qdot_u`` in
/// what all tasks leave free.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "TaskPriority", module = "humanoid_balance")]
pub struct PyTaskPriority(TaskPriority);

crate::broadcast::py_methods! {
    impl PyTaskPriority {
        getters {
            /// Number of joint velocities ``n``.
            dof: usize = |s| s.0.dof();
            /// Number of levels.
            levels: usize = |s| s.0.levels();
        }

        #[new]
        #[pyo3(signature = (n, task_rows, *, rank_tolerance = None, damping = None, max_sweeps = None))]
        fn new(
            n: usize,
            task_rows: Vec<usize>,
            rank_tolerance: Option<f64>,
            damping: Option<f64>,
            max_sweeps: Option<usize>,
        ) -> PyResult<Self> {
            let s = settings(rank_tolerance, damping, max_sweeps);
            TaskPriority::new(n, &task_rows, s).py_err().map(Self)
        }

        /// ``qdot`` ``(n,)`` for ``tasks`` (a sequence of ``(J_k, x_k)``, one
        /// per level, highest first) and the preferred velocity ``qdot_u``
        /// ``(n,)`` projected into what they leave free.
        #[pyo3(signature = (tasks, qdot_u = None))]
        fn solve<'py>(
            &mut self,
            py: Python<'py>,
            tasks: Vec<(ArrayLike<'py>, ArrayLike<'py>)>,
            qdot_u: Option<ArrayLike<'py>>,
        ) -> PyResult<F64Array<'py>> {
            let n = self.0.dof();
            if tasks.len() != self.0.levels() {
                return Err(PyValueError::new_err(format!(
                    "tasks: expected {} (J, x) pairs, one per level, got {}",
                    self.0.levels(),
                    tasks.len()
                )));
            }
            let mut js = Vec::with_capacity(tasks.len());
            let mut xs = Vec::with_capacity(tasks.len());
            for (k, (j, x)) in tasks.iter().enumerate() {
                let rows = self.0.restricted_jacobian(k).map_or(0, |b| b.nrows());
                js.push(conv::dmatrix(&format!("tasks[{k}] J"), j, rows, n)?);
                xs.push(dvec(&format!("tasks[{k}] x"), x, rows)?);
            }
            let tasks: Vec<Task<'_>> = js
                .iter()
                .zip(&xs)
                .map(|(jacobian, velocity)| Task { jacobian, velocity })
                .collect();
            let u = qdot_u.map(|u| dvec("qdot_u", &u, n)).transpose()?;
            let qdot = self.0.solve(&tasks, u.as_deref()).py_err()?;
            Ok(conv::dyn_array(numpy::PyArray1::from_slice(py, qdot)))
        }

        /// ``N_K`` of the last ``solve``: the projector onto the joint
        /// velocities that change no task, ``(n, n)``.
        #[getter]
        fn null_projector<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            dmat(py, self.0.null_projector())
        }

        /// The restricted Jacobian ``J_k N_{k-1}`` of level ``k`` in the last
        /// ``solve``, ``(m_k, n)``; ``IndexError`` beyond the last level.
        fn restricted_jacobian<'py>(&self, py: Python<'py>, k: usize) -> PyResult<F64Array<'py>> {
            self.0
                .restricted_jacobian(k)
                .map(|b| dmat(py, b))
                .ok_or_else(|| pyo3::exceptions::PyIndexError::new_err(format!("level {k}")))
        }

        /// The rank of level ``k``'s restricted Jacobian in the last
        /// ``solve``; ``IndexError`` beyond the last level.
        fn rank(&self, k: usize) -> PyResult<usize> {
            self.0
                .rank(k)
                .ok_or_else(|| pyo3::exceptions::PyIndexError::new_err(format!("level {k}")))
        }

        fn __repr__(&self) -> String {
            format!("TaskPriority(n={}, levels={})", self.0.dof(), self.0.levels())
        }
    }
}

conv::py_output! {
    /// The references of one ``RamV.step`` (world axes).
    PyRamVOutput(RamVOutput) as "RamVOutput" {
        /// ``v_C^ref`` (5.93), m/s, ``(3,)``.
        com_velocity: Vec3,
        /// ``omega_B^ref`` (5.94), rad/s, ``(3,)``.
        base_angular_velocity: Vec3,
        /// ``Delta omega^ref`` of level 3 (zero in the ``"free"`` mode), ``(3,)``.
        delta_omega: Vec3,
        /// ``omega_C = omega_B^ref + J_omega theta_dot`` (5.91): the system
        /// angular velocity of the commanded motion, rad/s, ``(3,)``.
        system_angular_velocity: Vec3,
    }
}

/// The angular mode of (5.97) from its name and its parameters.
fn angular_mode(
    mode: &str,
    delta_omega: Option<ArrayLike<'_>>,
    gain: f64,
    error: Option<ArrayLike<'_>>,
) -> PyResult<AngularReference> {
    Ok(match mode {
        "conserve" => AngularReference::Conserve,
        "rns" => AngularReference::ReactionNullSpace,
        "free" => AngularReference::Free,
        "relative" => AngularReference::Relative(
            delta_omega
                .map(|d| conv::vec3("delta_omega", &d))
                .transpose()?
                .ok_or_else(|| PyValueError::new_err("angular='relative' needs delta_omega"))?,
        ),
        "rolling_foot" => AngularReference::RollingFoot {
            gain,
            error: error
                .map(|e| conv::vec3("foot_error", &e))
                .transpose()?
                .ok_or_else(|| PyValueError::new_err("angular='rolling_foot' needs foot_error"))?,
        },
        other => {
            return Err(PyValueError::new_err(format!(
                "angular: expected 'conserve' (5.98), 'rns' (5.99), 'rolling_foot' (5.100), \
                 'relative' or 'free', got {other:?}"
            )));
        }
    })
}

/// The RAM/V controller of Fig. 5.16 at the velocity level, (5.92)-(5.100):
/// ``RamV(robot, constrained, moving=(), *, k_com=10.0, k_base=10.0,
/// k_swing=10.0, rank_tolerance=1e-10, damping=0.0)`` with the frames in
/// ``constrained`` held (6 rows each, the stance soles) and those in
/// ``moving`` given a pose task (5.96) (6 rows each, a swing sole); gains in
/// 1/s ((5.93), (5.94), (5.96)). ``step`` returns a ``RamVOutput``; the
/// commanded motion is ``joint_velocity`` (``nv - 6``) and
/// ``base_velocity`` (``nv``, Pinocchio's ``v``, the base twist that goes
/// with it). The model is cloned.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "RamV", module = "humanoid_balance")]
pub struct PyRamV {
    ramv: RamV,
    model: Model,
    data: Data,
    moving: usize,
}

#[cfg_attr(feature = "stub-gen", crate::gen_stub_pymethods)]
#[pymethods]
impl PyRamV {
    #[new]
    #[pyo3(signature = (robot, constrained, moving = None, *, k_com = None, k_base = None, k_swing = None, rank_tolerance = None, damping = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        robot: &PyRobot,
        constrained: Obj<'_, Frames>,
        moving: Option<Obj<'_, Frames>>,
        k_com: Option<f64>,
        k_base: Option<f64>,
        k_swing: Option<f64>,
        rank_tolerance: Option<f64>,
        damping: Option<f64>,
    ) -> PyResult<Self> {
        let c = robot.frames("constrained", &constrained)?;
        let mv = match moving {
            Some(m) => robot.frames("moving", &m)?,
            None => Vec::new(),
        };
        let pinv = settings(rank_tolerance, damping, None);
        let s = conv::or_default!(
            d = RamVSettings {
                k_com,
                k_base,
                k_swing
            },
            pinv
        );
        let ramv = RamV::new(&robot.model, &c, &mv, s).py_err()?;
        Ok(Self {
            ramv,
            model: robot.model.clone(),
            data: robot.model.create_data(),
            moving: mv.len(),
        })
    }

    /// One step of (5.97) at ``q``: CoM reference ``com`` (m, world) and
    /// ``com_velocity`` (5.93); base orientation ``base_rotation`` (3x3,
    /// world from base; default identity) and ``base_angular_velocity``
    /// (5.94); ``links`` one ``(position (3,), rotation (3, 3), twist (6,))``
    /// per moving frame (5.96); the mode ``angular``: ``"conserve"`` (5.98),
    /// ``"rns"`` (5.99), ``"rolling_foot"`` (5.100, with ``foot_gain`` and
    /// ``foot_error`` (3,)), ``"relative"`` (with ``delta_omega`` (3,)) or
    /// ``"free"``; ``joint_velocity`` the lowest-priority ``theta_dot_u``.
    #[pyo3(signature = (q, com, *, com_velocity = None, base_rotation = None, base_angular_velocity = None, links = None, angular = "conserve", delta_omega = None, foot_gain = 0.0, foot_error = None, joint_velocity = None))]
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        q: ArrayLike<'_>,
        com: ArrayLike<'_>,
        com_velocity: Option<ArrayLike<'_>>,
        base_rotation: Option<ArrayLike<'_>>,
        base_angular_velocity: Option<ArrayLike<'_>>,
        links: Option<Vec<(ArrayLike<'_>, ArrayLike<'_>, ArrayLike<'_>)>>,
        angular: &str,
        delta_omega: Option<ArrayLike<'_>>,
        foot_gain: f64,
        foot_error: Option<ArrayLike<'_>>,
        joint_velocity: Option<ArrayLike<'_>>,
    ) -> PyResult<PyRamVOutput> {
        let q = dvec("q", &q, self.model.nq)?;
        let zero = Vec3::zeros();
        let targets = links
            .unwrap_or_default()
            .iter()
            .map(|(p, r, t)| {
                Ok(LinkTarget {
                    position: conv::vec3("links position", p)?,
                    rotation: conv::matrix::<3, 3>("links rotation", r)?,
                    twist: conv::matrix::<6, 1>("links twist", t)?,
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        if targets.len() != self.moving {
            return Err(PyValueError::new_err(format!(
                "links: expected {} (position, rotation, twist) targets, one per moving frame, got {}",
                self.moving,
                targets.len()
            )));
        }
        let u = joint_velocity
            .map(|u| dvec("joint_velocity", &u, self.model.nv - 6))
            .transpose()?;
        let target = RamVTarget {
            com: conv::vec3("com", &com)?,
            com_velocity: conv::opt_vec3("com_velocity", com_velocity)?.unwrap_or(zero),
            base_rotation: base_rotation
                .map(|r| conv::matrix::<3, 3>("base_rotation", &r))
                .transpose()?
                .unwrap_or_else(Matrix3::identity),
            base_angular_velocity: conv::opt_vec3("base_angular_velocity", base_angular_velocity)?
                .unwrap_or(zero),
            links: &targets,
            angular: angular_mode(angular, delta_omega, foot_gain, foot_error)?,
            joint_velocity: u.as_deref(),
        };
        self.ramv
            .step(&self.model, &mut self.data, &q, &target)
            .py_err()
            .map(PyRamVOutput)
    }

    /// ``theta_dot`` of the last step, ``(nv - 6,)`` (rad/s).
    #[getter]
    fn joint_velocity<'py>(&self, py: Python<'py>) -> F64Array<'py> {
        conv::dyn_array(numpy::PyArray1::from_slice(py, self.ramv.joint_velocity()))
    }

    /// The base quasivelocity ``v`` of the last step (``nv``, Pinocchio's
    /// convention): integrate it to command a velocity-resolved robot.
    #[getter]
    fn base_velocity<'py>(&self, py: Python<'py>) -> F64Array<'py> {
        conv::dyn_array(numpy::PyArray1::from_slice(py, self.ramv.base_velocity()))
    }

    fn __repr__(&self) -> String {
        format!("RamV(moving={})", self.moving)
    }
}

/// Resolved momentum control (5.85)-(5.87), section 5.8.2:
/// ``ResolvedMomentum(robot, feet, *, controlled=(True,)*6,
/// rank_tolerance=1e-10, damping=0.0)`` for a floating-base robot with a
/// 6-DoF leg below each frame of ``feet``; ``controlled`` selects the
/// components of ``[P; L]`` that (5.86) enforces (the others are relaxed).
/// ``step(q, momentum (6,), foot_twists (n_feet, 6), base_reference)``
/// returns ``v`` (``nv``): the base twist and free joints from (5.86)
/// (``base_reference`` = ``[V_B (base frame, Pinocchio's v[:6]);
/// theta_dot_free]``, acting in the null space of ``S T_B``), the legs from
/// (5.87). The model is cloned.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "ResolvedMomentum", module = "humanoid_balance")]
pub struct PyResolvedMomentum {
    rm: ResolvedMomentum,
    model: Model,
    data: Data,
}

crate::broadcast::py_methods! {
    impl PyResolvedMomentum {
        getters {
            /// The ``v`` indices of the free joints (the order of ``theta_dot_free``).
            free_joints: Vec<usize> = |s| s.rm.free_joints().to_vec();
            /// The ``v`` indices of each leg's six joints, base side first.
            legs: Vec<[usize; 6]> = |s| s.rm.legs().to_vec();
        }

        #[new]
        #[pyo3(signature = (robot, feet, *, controlled = None, rank_tolerance = None, damping = None))]
        fn new(robot: &PyRobot, feet: Obj<'_, Frames>, controlled: Option<[bool; 6]>, rank_tolerance: Option<f64>, damping: Option<f64>) -> PyResult<Self> {
            let feet = robot.frames("feet", &feet)?;
            let pinv = settings(rank_tolerance, damping, None);
            let s = conv::or_default!(d = ResolvedMomentumSettings { controlled }, pinv);
            let rm = ResolvedMomentum::new(&robot.model, &feet, s).py_err()?;
            Ok(Self { rm, model: robot.model.clone(), data: robot.model.create_data() })
        }

        /// ``v`` (``nv``) for the momentum reference ``momentum`` (``[P; L]``
        /// about the CoM, world), the foot twists ``foot_twists`` (``(n_feet,
        /// 6)``, world axes at the foot frames) and ``base_reference`` (``6 +
        /// len(free_joints)``).
        fn step<'py>(&mut self, py: Python<'py>, q: ArrayLike<'py>, momentum: ArrayLike<'py>, foot_twists: ArrayLike<'py>, base_reference: ArrayLike<'py>) -> PyResult<F64Array<'py>> {
            let (q, l) = (dvec("q", &q, self.model.nq)?, conv::matrix::<6, 1>("momentum", &momentum)?);
            let n = self.rm.legs().len();
            let t = conv::dmatrix("foot_twists", &foot_twists, n, 6)?;
            let twists: Vec<Vector6<f64>> = (0..n).map(|k| Vector6::from_fn(|c, _| t[(k, c)])).collect();
            let r = dvec("base_reference", &base_reference, 6 + self.rm.free_joints().len())?;
            let v = self.rm.step(&self.model, &mut self.data, &q, &l, &twists, &r).py_err()?;
            Ok(conv::dyn_array(numpy::PyArray1::from_slice(py, v)))
        }

        fn __repr__(&self) -> String {
            format!("ResolvedMomentum(feet={})", self.rm.legs().len())
        }
    }
}

/// Registers the classes.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::add!(m; classes: PyPseudoinverse, PyTaskPriority, PyRamV, PyRamVOutput, PyResolvedMomentum;);
    Ok(())
}
