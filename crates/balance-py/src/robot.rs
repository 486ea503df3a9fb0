//! `humanoid_balance.Robot`: the rigid-body model of `balance_core::model`
//! (a `Model` and its `Data`, allocated once) with Pinocchio's conventions:
//! `q = [base position (world), base quaternion (x, y, z, w), joints]`,
//! `v = [base linear velocity (base frame), base angular velocity (base
//! frame), joint rates]`, z up, gravity 9.81 m/s^2 along -z, Jacobians
//! `6 x nv` with rows `[linear; angular]`.

use std::path::PathBuf;

use balance_core::math::spatial::Se3;
use balance_core::model::{self as mdl, Data, Model, ModelError, ReferenceFrame, UrdfOptions};
use nalgebra::{DMatrix, DVector};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::conv::stub_types::Frame;
use crate::conv::{self, ArrayLike, CoreResult, F64Array, Obj, ToArray, ToPy};

fn model_err(e: ModelError) -> PyErr {
    match e {
        ModelError::Io { .. } => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// A finite 1-D array of exactly `n` entries (`q`, `v`, `a`, `tau`).
pub(crate) use conv::dvec;

pub(crate) fn dmat<'py>(py: Python<'py>, m: &DMatrix<f64>) -> F64Array<'py> {
    conv::dyn_array(
        Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py),
    )
}

/// A robot from a URDF loader run without the GIL.
fn load(py: Python<'_>, f: impl FnOnce() -> Result<Model, ModelError> + Send) -> PyResult<PyRobot> {
    py.detach(f).map(PyRobot::new).map_err(model_err)
}

fn dvec_out<'py>(py: Python<'py>, v: &DVector<f64>) -> F64Array<'py> {
    conv::dyn_array(PyArray1::from_slice(py, v.as_slice()))
}

/// A vector or matrix a model algorithm returns (a borrow of `Data`, or the
/// nominal configuration), as a new float64 array.
trait Dense {
    fn array<'py>(&self, py: Python<'py>) -> F64Array<'py>;
}

impl Dense for DVector<f64> {
    fn array<'py>(&self, py: Python<'py>) -> F64Array<'py> {
        dvec_out(py, self)
    }
}

impl Dense for DMatrix<f64> {
    fn array<'py>(&self, py: Python<'py>) -> F64Array<'py> {
        dmat(py, self)
    }
}

impl<T: Dense> Dense for &T {
    fn array<'py>(&self, py: Python<'py>) -> F64Array<'py> {
        (**self).array(py)
    }
}

/// The result of a model algorithm as an array, its error as the binding's.
fn out<'py, T: Dense>(py: Python<'py>, r: balance_core::Result<T>) -> PyResult<F64Array<'py>> {
    r.map(|v| v.array(py)).py_err()
}

fn homogeneous<'py>(py: Python<'py>, x: &Se3) -> F64Array<'py> {
    conv::dyn_array(
        Array2::from_shape_fn((4, 4), |(i, j)| match (i, j) {
            (3, 3) => 1.0,
            (3, _) => 0.0,
            (_, 3) => x.translation[i],
            _ => x.rotation[(i, j)],
        })
        .into_pyarray(py),
    )
}

fn reference(s: &str) -> PyResult<ReferenceFrame> {
    match s {
        "local_world_aligned" | "world_aligned" => Ok(ReferenceFrame::LocalWorldAligned),
        "local" => Ok(ReferenceFrame::Local),
        other => Err(PyValueError::new_err(format!(
            "reference: expected 'local_world_aligned' or 'local', got {other:?}"
        ))),
    }
}

/// A humanoid's kinematic tree with inertias, loaded from URDF, and the
/// buffers of its algorithms (Pinocchio's ``Model``/``Data``; every URDF
/// link is a frame). Conventions are Pinocchio's: ``q = [base position
/// (world), base quaternion (x, y, z, w), joint positions]``, ``v = [base
/// linear velocity (base frame), base angular velocity (base frame), joint
/// velocities]``; a continuous joint has 2 coordinates (cos, sin) and 1
/// velocity. Used by sections 5.8-5.14.
///
/// Build with ``Robot.from_urdf(path, floating_base=True)`` or
/// ``Robot.from_urdf_string(text, floating_base=True)``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "Robot", module = "humanoid_balance")]
pub struct PyRobot {
    pub(crate) model: Model,
    data: Data,
}

impl PyRobot {
    fn new(model: Model) -> Self {
        let data = model.create_data();
        Self { model, data }
    }

    /// The frame indices of a sequence of frame names or indices, the
    /// argument `name` (`ValueError` if not a sequence or a frame unknown).
    pub(crate) fn frames(&self, name: &str, seq: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
        seq.try_iter()
            .map_err(|_| PyValueError::new_err(format!("{name}: expected a sequence of frames")))?
            .map(|f| self.frame(&f?))
            .collect()
    }

    /// A frame index from a name or an index (`ValueError` if unknown).
    pub(crate) fn frame(&self, frame: &Bound<'_, PyAny>) -> PyResult<usize> {
        if let Ok(name) = frame.extract::<String>() {
            return self
                .model
                .frame_id(&name)
                .ok_or_else(|| PyValueError::new_err(format!("frame: unknown frame {name:?}")));
        }
        let id: usize = frame
            .extract()
            .map_err(|_| PyValueError::new_err("frame: expected a frame name or index"))?;
        if id < self.model.frames.len() {
            Ok(id)
        } else {
            Err(PyValueError::new_err(format!(
                "frame: index {id} out of range (the robot has {} frames)",
                self.model.frames.len()
            )))
        }
    }

    fn q(&self, q: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        dvec("q", q, self.model.nq)
    }

    fn v(&self, name: &str, v: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        dvec(name, v, self.model.nv)
    }
}

crate::broadcast::py_methods! {
    impl PyRobot {
        getters {
            /// Robot name.
            name: &str = |s| &s.model.name;
            /// Number of configuration coordinates.
            nq: usize = |s| s.model.nq;
            /// Number of velocity coordinates (degrees of freedom).
            nv: usize = |s| s.model.nv;
            /// Whether the base floats (a free flyer ``root_joint``).
            has_floating_base: bool = |s| s.model.has_floating_base();
            /// The joints with coordinates, in the order of ``q[7:]`` and ``v[6:]``
            /// (``q`` and ``v`` for a fixed base).
            joint_names: Vec<String> = |s| s.model.joint_names().map(str::to_owned).collect();
            /// Every frame (URDF link) name, by frame index.
            frame_names: Vec<String> = |s| s.model.frames.iter().map(|f| f.name.clone()).collect();
            /// Total mass (kg).
            total_mass: f64 = |s| s.model.total_mass();
        }

        /// Loads a URDF file (no meshes are needed). ``floating_base`` adds a
        /// free flyer ``root_joint`` above the root link; ``check_triangle_inequality``
        /// rejects non-physical rotational inertias (some published URDFs need
        /// ``False``). ``OSError`` if the file cannot be read, ``ValueError``
        /// for an invalid model. Releases the GIL.
        #[staticmethod]
        #[pyo3(signature = (path, floating_base = true, *, check_triangle_inequality = true))]
        fn from_urdf(py: Python<'_>, path: PathBuf, floating_base: bool, check_triangle_inequality: bool) -> PyResult<Self> {
            let options = UrdfOptions { floating_base, check_triangle_inequality };
            load(py, move || Model::from_urdf_file_with(&path, &options))
        }

        /// Loads a URDF document from a string (see ``from_urdf``).
        #[staticmethod]
        #[pyo3(signature = (text, floating_base = true, *, check_triangle_inequality = true))]
        fn from_urdf_string(py: Python<'_>, text: String, floating_base: bool, check_triangle_inequality: bool) -> PyResult<Self> {
            let options = UrdfOptions { floating_base, check_triangle_inequality };
            load(py, move || Model::from_urdf_str_with(&text, &options))
        }

        /// The bundled robot (``balance_core::robots``): a small humanoid with
        /// the HOAP-2 parameters the chapter uses, 7 kg, 25 actuated DoF, CoM
        /// 0.279 m above the soles in the nominal stance (data set (5.17)), foot
        /// BoS (58, -40, 31.5, -31.5) mm about the ankle (5.10.4); floating base
        /// (``nq = 32``, ``nv = 31``). Frames ``l_sole``/``r_sole``,
        /// ``l_ankle``/``r_ankle``, ``l_hand_contact``/``r_hand_contact``.
        #[staticmethod]
        fn hoap2() -> PyResult<Self> {
            balance_core::robots::hoap2()
                .map(Self::new)
                .map_err(model_err)
        }

        /// The chapter's HOAP-2 data set of the reduced models
        /// (``balance_core::robots::DataSet``): data set (5.17), the foot of
        /// 5.10.4 and the reaction-wheel bound of Fig. 5.13, as a dict with
        /// ``z_g`` (m, 0.279), ``l_f`` (m, 0.096), ``foot``
        /// (``(x_max, x_min, y_max, y_min)``, m), ``mass`` (kg), ``g``,
        /// ``moment_max`` (N m), ``omega`` (1/s, (5.15): 5.9297) and ``x_rw_max``
        /// (m, (5.62)).
        #[staticmethod]
        fn hoap2_data_set(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
            let s = balance_core::robots::DataSet::hoap2();
            let d = conv::fields_of!(py, s; z_g, l_f, foot, mass, g, moment_max);
            d.set_item("omega", s.omega())?;
            d.set_item("x_rw_max", s.x_rw_max())?;
            Ok(d)
        }

        /// The nominal standing configuration of the bundled robot (Pinocchio's
        /// convention), ``(nq,)``; ``ValueError`` for another robot.
        fn hoap2_nominal_q<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            out(py, balance_core::robots::hoap2_nominal_q(&self.model))
        }

        /// Gravity in the world frame (m/s^2), ``(3,)``.
        #[getter]
        fn gravity<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.model.gravity.array(py))
        }

        /// Lower position limits per ``q`` coordinate (``-inf`` where none).
        #[getter]
        fn lower_position_limit<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            conv::dyn_array(PyArray1::from_slice(py, &self.model.lower_position_limit))
        }

        /// Upper position limits per ``q`` coordinate (``+inf`` where none).
        #[getter]
        fn upper_position_limit<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            conv::dyn_array(PyArray1::from_slice(py, &self.model.upper_position_limit))
        }

        /// Velocity limits per ``v`` coordinate (``inf`` where none).
        #[getter]
        fn velocity_limit<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            conv::dyn_array(PyArray1::from_slice(py, &self.model.velocity_limit))
        }

        /// Effort limits per ``v`` coordinate (N m or N; ``inf`` where none).
        #[getter]
        fn effort_limit<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            conv::dyn_array(PyArray1::from_slice(py, &self.model.effort_limit))
        }

        /// The neutral configuration (base at the origin, identity quaternion,
        /// joints at zero), ``(nq,)``.
        fn neutral<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            dvec_out(py, &self.model.neutral())
        }

        /// ``q (+) v dt``: the configuration reached from ``q`` holding ``v`` for
        /// ``dt`` s (quaternions renormalized).
        #[pyo3(signature = (q, v, dt = 1.0))]
        fn integrate<'py>(
            &self,
            py: Python<'py>,
            q: ArrayLike<'py>,
            v: ArrayLike<'py>,
            dt: f64,
        ) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            let v = self.v("v", &v)?;
            let dt = conv::finite("dt", dt)?;
            let mut out = vec![0.0; self.model.nq];
            mdl::integrate(&self.model, &q, &v, dt, &mut out).py_err()?;
            Ok(conv::dyn_array(PyArray1::from_vec(py, out)))
        }

        /// ``q1 (-) q0``: the velocity that reaches ``q1`` from ``q0`` in 1 s.
        fn difference<'py>(
            &self,
            py: Python<'py>,
            q0: ArrayLike<'py>,
            q1: ArrayLike<'py>,
        ) -> PyResult<F64Array<'py>> {
            let q0 = dvec("q0", &q0, self.model.nq)?;
            let q1 = dvec("q1", &q1, self.model.nq)?;
            let mut out = vec![0.0; self.model.nv];
            mdl::difference(&self.model, &q0, &q1, &mut out).py_err()?;
            Ok(conv::dyn_array(PyArray1::from_vec(py, out)))
        }

        /// Center of mass (m, world), ``(3,)``.
        fn com<'py>(&mut self, py: Python<'py>, q: ArrayLike<'py>) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            Ok(mdl::center_of_mass(&self.model, &mut self.data, &q)
                .py_err()?
                .array(py))
        }

        /// CoM velocity (m/s, world), ``(3,)``.
        fn com_velocity<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
            v: ArrayLike<'py>,
        ) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            let v = self.v("v", &v)?;
            Ok(
                mdl::center_of_mass_velocity(&self.model, &mut self.data, &q, &v)
                    .py_err()?
                    .array(py),
            )
        }

        /// CoM Jacobian (``3 x nv``, world axes): ``c_dot = J_com v``.
        fn com_jacobian<'py>(&mut self, py: Python<'py>, q: ArrayLike<'py>) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            out(py, mdl::com_jacobian(&self.model, &mut self.data, &q))
        }

        /// Joint-space inertia matrix ``M(q)`` (``nv x nv``, symmetric; CRBA).
        fn mass_matrix<'py>(&mut self, py: Python<'py>, q: ArrayLike<'py>) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            out(py, mdl::crba(&self.model, &mut self.data, &q))
        }

        /// Inverse dynamics (RNEA): ``tau = M(q) a + h(q, v)``, ``(nv,)``.
        fn rnea<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
            v: ArrayLike<'py>,
            a: ArrayLike<'py>,
        ) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            let v = self.v("v", &v)?;
            let a = self.v("a", &a)?;
            out(py, mdl::rnea(&self.model, &mut self.data, &q, &v, &a))
        }

        /// Nonlinear effects ``h(q, v) = C(q, v) v + g(q)``, ``(nv,)``.
        fn nonlinear_effects<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
            v: ArrayLike<'py>,
        ) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            let v = self.v("v", &v)?;
            out(py, mdl::nonlinear_effects(&self.model, &mut self.data, &q, &v))
        }

        /// Generalized gravity ``g(q)``, ``(nv,)``.
        fn gravity_torques<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
        ) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            out(py, mdl::gravity_torques(&self.model, &mut self.data, &q))
        }

        /// Forward dynamics ``ddq = M(q)^-1 (tau - h(q, v))``; ``BalanceError``
        /// (``kind == "singular"``) if ``M`` is not positive definite.
        fn forward_dynamics<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
            v: ArrayLike<'py>,
            tau: ArrayLike<'py>,
        ) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            let v = self.v("v", &v)?;
            let tau = self.v("tau", &tau)?;
            out(py, mdl::forward_dynamics(&self.model, &mut self.data, &q, &v, &tau))
        }

        /// Kinetic energy ``v^T M v / 2`` (J).
        fn kinetic_energy(&mut self, q: ArrayLike<'_>, v: ArrayLike<'_>) -> PyResult<f64> {
            let q = self.q(&q)?;
            let v = self.v("v", &v)?;
            mdl::kinetic_energy(&self.model, &mut self.data, &q, &v).py_err()
        }

        /// Centroidal momentum matrix ``A_G`` (``6 x nv``): maps ``v`` to the
        /// momentum ``[linear; angular]`` about the CoM in world-aligned axes
        /// (the chapter's ``A_C``, (5.147)).
        fn centroidal_momentum_matrix<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
        ) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            out(py, mdl::centroidal_momentum_matrix(&self.model, &mut self.data, &q))
        }

        /// Centroidal state at ``(q, v)`` as a dict: ``com`` (m), ``mass``
        /// (kg), ``momentum`` ``h_G = A_G v`` ``(6,)`` ``[linear; angular]``,
        /// ``momentum_bias`` ``A_G_dot v`` ``(6,)``, ``locked_inertia`` ``I_C``
        /// ``(3, 3)`` (CRB inertia about the CoM) and
        /// ``system_angular_velocity`` ``I_C^-1 L_C`` (4.87).
        fn centroidal_dynamics<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
            v: ArrayLike<'py>,
        ) -> PyResult<Bound<'py, PyDict>> {
            let q = self.q(&q)?;
            let v = self.v("v", &v)?;
            let c = mdl::centroidal_dynamics(&self.model, &mut self.data, &q, &v).py_err()?;
            let six = |l: balance_core::Vec3, a: balance_core::Vec3| {
                PyArray1::from_slice(py, &[l.x, l.y, l.z, a.x, a.y, a.z])
            };
            let d = PyDict::new(py);
            d.set_item("com", c.com.to_py(py)?)?;
            d.set_item("mass", c.mass)?;
            d.set_item("momentum", six(c.momentum.linear, c.momentum.angular))?;
            d.set_item(
                "momentum_bias",
                six(c.momentum_bias.linear, c.momentum_bias.angular),
            )?;
            d.set_item("locked_inertia", c.locked_inertia.to_py(py)?)?;
            d.set_item(
                "system_angular_velocity",
                c.system_angular_velocity.to_py(py)?,
            )?;
            Ok(d)
        }

        /// The coupling inertia of (5.91) for a floating base:
        /// ``(I_C (3, 3), H_C (3, nv - 6), J_omega = I_C^-1 H_C (3, nv - 6))``,
        /// so that ``L_C = I_C omega_B + H_C theta_dot``.
        fn coupling_inertia<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
        ) -> PyResult<(F64Array<'py>, F64Array<'py>, F64Array<'py>)> {
            let q = self.q(&q)?;
            let n = self.model.nv.saturating_sub(6);
            let mut h = DMatrix::zeros(3, n);
            let mut j = DMatrix::zeros(3, n);
            let i_c =
                mdl::coupling_inertia(&self.model, &mut self.data, &q, &mut h, &mut j).py_err()?;
            Ok((i_c.array(py), dmat(py, &h), dmat(py, &j)))
        }

        /// World placement of a frame (name or index) at ``q`` as a 4x4
        /// homogeneous transform (world from frame; Pinocchio's ``oMf``).
        fn frame_placement<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
            frame: Obj<'py, Frame>,
        ) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            let f = self.frame(&frame)?;
            Ok(homogeneous(
                py,
                mdl::frame_placement(&self.model, &mut self.data, &q, f).py_err()?,
            ))
        }

        /// Jacobian (``6 x nv``, rows ``[linear; angular]``) of a frame at ``q``:
        /// maps ``v`` to the frame twist at its origin, in world-aligned axes
        /// (``reference="local_world_aligned"``, default) or the frame's own
        /// (``"local"``).
        #[pyo3(signature = (q, frame, *, reference = "local_world_aligned"))]
        fn frame_jacobian<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
            frame: Obj<'py, Frame>,
            reference: &str,
        ) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            let f = self.frame(&frame)?;
            let r = self::reference(reference)?;
            out(py, mdl::frame_jacobian(&self.model, &mut self.data, &q, f, r))
        }

        /// Twist ``[linear; angular]`` (``(6,)``) of a frame's origin at ``(q,
        /// v)`` in ``reference`` axes.
        #[pyo3(signature = (q, v, frame, *, reference = "local_world_aligned"))]
        fn frame_velocity<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
            v: ArrayLike<'py>,
            frame: Obj<'py, Frame>,
            reference: &str,
        ) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            let v = self.v("v", &v)?;
            let f = self.frame(&frame)?;
            let r = self::reference(reference)?;
            let m = mdl::frame_velocity(&self.model, &mut self.data, &q, &v, f, r).py_err()?;
            let (l, a) = (m.linear, m.angular);
            Ok(conv::dyn_array(PyArray1::from_slice(
                py,
                &[l.x, l.y, l.z, a.x, a.y, a.z],
            )))
        }

        /// The acceleration bias ``J_dot v`` (``(6,)``, world axes) of a frame
        /// at ``(q, v)``: ``[p_ddot; omega_dot] = J v_dot + J_dot v``.
        fn frame_jdot_v<'py>(
            &mut self,
            py: Python<'py>,
            q: ArrayLike<'py>,
            v: ArrayLike<'py>,
            frame: Obj<'py, Frame>,
        ) -> PyResult<F64Array<'py>> {
            let q = self.q(&q)?;
            let v = self.v("v", &v)?;
            let f = self.frame(&frame)?;
            Ok(mdl::frame_jdot_v(&self.model, &mut self.data, &q, &v, f)
                .py_err()?
                .array(py))
        }

        fn __repr__(&self) -> String {
            format!(
                "Robot(name={:?}, nq={}, nv={}, frames={}, mass={:?})",
                self.model.name,
                self.model.nq,
                self.model.nv,
                self.model.frames.len(),
                self.model.total_mass()
            )
        }
    }
}

/// Registers the class.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRobot>()?;
    Ok(())
}
