//! Bindings of `balance_core::wholebody` (sections 5.9, 5.10.4): the simple
//! balance controller for torque-controlled robots of Fig. 5.25, (5.128),
//! and the contact-constrained forward dynamics to check it without a
//! simulator. Re-exported by `humanoid_balance.wholebody`.
//!
//! Both are built on a `Robot` (its model is cloned) with one model frame per
//! contact slot of the `ContactSet` passed to `step`/`solve` (slot `k` moves
//! with `contact_frames[k]`); up to `MAX_CONTACTS` contacts.

use balance_core::Vec3;
use balance_core::contact::Wrench;
use balance_core::model::{Data, Model};
use balance_core::stabilizer::crb::{AngularLaw, CrbSettings};
use balance_core::wholebody::{
    BalanceTarget, ConstrainedDynamics, SimpleBalanceController, SimpleBalanceOutput,
    SimpleBalanceSettings,
};
use nalgebra::{DMatrix, Matrix3};
use numpy::{PyArray1, PyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::contact::{MAX_CONTACTS, PyContactSet, PyDcmGiOutput, frozen, slots, wrenches_out};
use crate::conv::stub_types::Frames;
use crate::conv::{self, ArrayLike, CoreResult, F64Array, Obj, ToArray, ToPy};
use crate::crb::{PyAngularLaw, PyCrbOutput};
use crate::robot::{PyRobot, dmat, dvec};

type Nc = [usize; MAX_CONTACTS];

/// The slot frames from a sequence of frame names or indices of `robot`
/// (1 to `MAX_CONTACTS`); unused slots get frame 0 (never active).
pub(crate) fn frames(robot: &PyRobot, contact_frames: &Bound<'_, PyAny>) -> PyResult<(Nc, usize)> {
    let items = robot.frames("contact_frames", contact_frames)?;
    let n = items.len();
    if n == 0 || n > MAX_CONTACTS {
        return Err(PyValueError::new_err(format!(
            "contact_frames: expected 1 to {MAX_CONTACTS} frames, got {n}"
        )));
    }
    let mut out = [0usize; MAX_CONTACTS];
    out.iter_mut().zip(items).for_each(|(o, f)| *o = f);
    Ok((out, n))
}

/// `ValueError` unless the set has exactly one contact per slot frame.
fn check_set(set: &PyContactSet, n: usize) -> PyResult<()> {
    if set.count() == n {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "contacts: expected {n} contacts (one per contact frame), got {}",
            set.count()
        )))
    }
}

fn stack_rows<'py>(py: Python<'py>, m: &DMatrix<f64>, n: usize) -> F64Array<'py> {
    dmat(py, &m.rows(0, (6 * n).min(m.nrows())).into_owned())
}

fn slice_out<'py>(py: Python<'py>, s: &[f64]) -> F64Array<'py> {
    conv::dyn_array(PyArray1::from_slice(py, s))
}

/// Result of one ``SimpleBalanceController.step``: the joint torque (5.128)
/// and its three terms (``nv - 6``, N m, ``v[6:]`` order), the measured CoM
/// state, the CRB tracking output (5.107)/(5.108) and the DCM-GI
/// distribution (5.127) (wrenches ``(n, 6)`` on the robot, world axes,
/// moments about each contact origin). Its arrays and the distribution
/// object are built once (read-only; copy them to modify).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "SimpleBalanceOutput", module = "humanoid_balance", frozen)]
pub struct PySimpleBalanceOutput {
    out: SimpleBalanceOutput<MAX_CONTACTS>,
    n: usize,
    distribution: Py<PyDcmGiOutput>,
    tau: Py<PyArrayDyn<f64>>,
    tau_g: Py<PyArrayDyn<f64>>,
    tau_c: Py<PyArrayDyn<f64>>,
    tau_d: Py<PyArrayDyn<f64>>,
}

crate::broadcast::py_methods! {
    impl PySimpleBalanceOutput {
        getters {
            /// The CRB tracking output: DCM, ``vdot_C^ref``, ``F_C^ref`` (5.107),
            /// (5.108).
            crb: PyCrbOutput = |s| PyCrbOutput(s.out.crb);
        }

        /// ``tau = g_theta - J_cB^T (F^c)^ref - N* M_thetaM K_thetaD theta_dot``
        /// (5.128), ``(nv - 6,)`` N m.
        #[getter]
        fn tau(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
            self.tau.clone_ref(py)
        }

        /// The gravity term ``g_theta`` (N m).
        #[getter]
        fn gravity_torque(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
            self.tau_g.clone_ref(py)
        }

        /// The contact term ``-J_cB^T (F^c)^ref`` (N m).
        #[getter]
        fn contact_torque(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
            self.tau_c.clone_ref(py)
        }

        /// The null-space damping term ``-N*(J_cM) M_thetaM K_thetaD
        /// theta_dot`` (N m).
        #[getter]
        fn damping_torque(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
            self.tau_d.clone_ref(py)
        }

        /// Measured CoM (m, world), ``(3,)``.
        #[getter]
        fn com<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.out.com.array(py))
        }

        /// Measured CoM velocity (m/s, world), ``(3,)``.
        #[getter]
        fn com_velocity<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.out.com_velocity.array(py))
        }

        /// Measured base angular velocity (rad/s, world axes), ``(3,)``.
        #[getter]
        fn omega_b<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.out.omega_b.array(py))
        }

        /// The DCM-GI distribution (5.127) of ``F_C^ref``.
        #[getter]
        fn distribution(&self, py: Python<'_>) -> Py<PyDcmGiOutput> {
            self.distribution.clone_ref(py)
        }

        /// The reference contact wrenches ``(F^c)^ref``, ``(n, 6)``: the
        /// distribution's ``wrenches`` (the same array).
        #[getter]
        fn wrenches(&self, py: Python<'_>) -> Py<PyArrayDyn<f64>> {
            self.distribution.get().wrenches(py)
        }

        fn __repr__(&self) -> String {
            let c = self.out.com;
            let x = self.out.crb.r_x;
            format!(
                "SimpleBalanceOutput(com=[{:?}, {:?}, {:?}], r_x=[{:?}, {:?}, {:?}], contacts={}, saturated={})",
                c.x,
                c.y,
                c.z,
                x.x,
                x.y,
                x.z,
                self.n,
                if self.out.distribution.saturated {
                    "True"
                } else {
                    "False"
                }
            )
        }
    }
}

/// The simple balance controller for torque-controlled robots of Fig. 5.25
/// (section 5.10.4): CRB tracking (5.107)/(5.108) with an ``AngularLaw``,
/// DCM-GI distribution (5.127) of ``F_C^ref`` onto the contacts, and the
/// JSID torque (5.128)
///
/// ``tau = g_theta - J_cB^T (F^c)^ref - N*(J_cM) M_thetaM K_thetaD theta_dot``
///
/// ``SimpleBalanceController(robot, contact_frames, *, k_x=300.0,
/// z_vrp=0.279, angular=AngularLaw.pd(50.0, 0.0), ds_offsets=None,
/// joint_damping=10.0)``: ``robot`` a floating-base ``Robot`` (cloned; its
/// total mass replaces the CRB mass), ``contact_frames`` the model frame
/// (name or index) of each contact slot (1 to 4), ``ds_offsets`` the DS-area
/// offsets ``Delta r_k`` (5.124) ``(n, 2)`` (default zero), ``joint_damping``
/// ``K_thetaD = k E`` (1/s; the chapter gives no value). Defaults: the
/// chapter's ``k_X = 300``, ``D_omega = 50`` of the example of 5.10.4, read
/// as the angular-velocity gain of (5.106) (1/s, mapped to a moment by the
/// locked inertia ``I_C``); the literal moment law
/// ``AngularLaw.damping(50.0)`` (N m s) diverges on the bundled 7 kg robot.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "SimpleBalanceController", module = "humanoid_balance")]
pub struct PySimpleBalanceController {
    ctrl: SimpleBalanceController<MAX_CONTACTS>,
    n: usize,
    frames: Vec<usize>,
}

crate::broadcast::py_methods! {
    impl PySimpleBalanceController {
        getters {
            /// The model frame index of each contact slot.
            contact_frames: Vec<usize> = |s| s.frames.clone();
            /// ``omega_X = sqrt(g/z_vrp)`` of the CRB tracking law (1/s).
            omega: f64 = |s| s.ctrl.crb().omega();
        }

        #[new]
        #[pyo3(signature = (robot, contact_frames, *, k_x = None, z_vrp = None, angular = None, ds_offsets = None, joint_damping = None))]
        fn new(
            robot: &PyRobot,
            contact_frames: Obj<'_, Frames>,
            k_x: Option<f64>,
            z_vrp: Option<f64>,
            angular: Option<PyRef<'_, PyAngularLaw>>,
            ds_offsets: Option<ArrayLike<'_>>,
            joint_damping: Option<f64>,
        ) -> PyResult<Self> {
            let (fr, n) = frames(robot, &contact_frames)?;
            let mut s = SimpleBalanceSettings::<MAX_CONTACTS>::default();
            let d = CrbSettings::default();
            s.crb.k_x = k_x.unwrap_or(d.k_x);
            s.crb.z_vrp = z_vrp.unwrap_or(d.z_vrp);
            if let Some(a) = angular {
                s.crb.angular = a.0;
            }
            if let Some(o) = ds_offsets {
                s.dcm_gi.ds_offsets = slots::<2>("ds_offsets", &o, n)?;
            }
            if let Some(k) = joint_damping {
                s.joint_damping = k;
            }
            let ctrl = SimpleBalanceController::new(&robot.model, fr, s).py_err()?;
            Ok(Self {
                ctrl,
                n,
                frames: fr.get(..n).unwrap_or(&[]).to_vec(),
            })
        }

        /// The CRB gravity wrench ``G_C = [0, 0, M g, 0, 0, 0]`` (5.103) with
        /// the model's total mass, ``(6,)``.
        #[getter]
        fn gravity_wrench<'py>(&self, py: Python<'py>) -> PyResult<F64Array<'py>> {
            Ok(self.ctrl.crb().gravity_wrench().array(py))
        }

        /// The CRB settings in use as a dict (``k_x``, ``z_vrp``, ``mass``,
        /// ``g``, ``angular``).
        #[getter]
        fn crb_settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
            let s = self.ctrl.crb().settings();
            let d = pyo3::types::PyDict::new(py);
            pyo3::types::PyDictMethods::set_item(&d, "k_x", s.k_x)?;
            pyo3::types::PyDictMethods::set_item(&d, "z_vrp", s.z_vrp)?;
            pyo3::types::PyDictMethods::set_item(&d, "mass", s.mass)?;
            pyo3::types::PyDictMethods::set_item(&d, "g", s.g)?;
            pyo3::types::PyDictMethods::set_item(&d, "angular", s.angular.to_py(py)?)?;
            Ok(d)
        }

        /// Sets per-joint damping gains ``diag(K_thetaD)`` (``nv - 6``, 1/s, >= 0).
        fn set_joint_damping(&mut self, gains: ArrayLike<'_>) -> PyResult<()> {
            let nj = self.ctrl.model().nv.saturating_sub(6);
            let g = dvec("gains", &gains, nj)?;
            self.ctrl.set_joint_damping(&g).py_err()
        }

        /// Sets the pose of every active contact of ``contacts`` to the world
        /// placement of its slot frame at ``q`` (e.g. the soles flat on the
        /// ground), in place.
        fn poses_from_kinematics(
            &mut self,
            q: ArrayLike<'_>,
            mut contacts: PyRefMut<'_, PyContactSet>,
        ) -> PyResult<()> {
            check_set(&contacts, self.n)?;
            let q = dvec("q", &q, self.ctrl.model().nq)?;
            self.ctrl
                .poses_from_kinematics(&q, &mut contacts.set)
                .py_err()
        }

        /// One control tick of Fig. 5.25 from the measured ``q`` (``nq``) and
        /// ``v`` (``nv``) (Pinocchio convention), the contact set (one contact
        /// per slot frame; active ones in use, poses in world) and the desired
        /// DCM ``r_x_des`` (m, world) with optional ``rdot_x_des`` (m/s, default
        /// zero); ``base_rotation_des`` (default identity), ``omega_b_des`` and
        /// ``omegadot_b_des`` are used by the PD angular law (5.106) only.
        /// ``BalanceError`` for no active contact or a singular constraint.
        #[pyo3(signature = (q, v, contacts, r_x_des, *, rdot_x_des = None, base_rotation_des = None, omega_b_des = None, omegadot_b_des = None))]
        #[allow(clippy::too_many_arguments)]
        fn step(
            &mut self,
            py: Python<'_>,
            q: ArrayLike<'_>,
            v: ArrayLike<'_>,
            contacts: &PyContactSet,
            r_x_des: ArrayLike<'_>,
            rdot_x_des: Option<ArrayLike<'_>>,
            base_rotation_des: Option<ArrayLike<'_>>,
            omega_b_des: Option<ArrayLike<'_>>,
            omegadot_b_des: Option<ArrayLike<'_>>,
        ) -> PyResult<PySimpleBalanceOutput> {
            check_set(contacts, self.n)?;
            let m = self.ctrl.model();
            let q = dvec("q", &q, m.nq)?;
            let v = dvec("v", &v, m.nv)?;
            let target = BalanceTarget {
                r_x_des: conv::vec3("r_x_des", &r_x_des)?,
                rdot_x_des: conv::opt_vec3("rdot_x_des", rdot_x_des)?.unwrap_or_else(Vec3::zeros),
                base_rotation_des: base_rotation_des
                    .map(|r| conv::matrix::<3, 3>("base_rotation_des", &r))
                    .transpose()?
                    .unwrap_or_else(Matrix3::identity),
                omega_b_des: conv::opt_vec3("omega_b_des", omega_b_des)?.unwrap_or_else(Vec3::zeros),
                omegadot_b_des: conv::opt_vec3("omegadot_b_des", omegadot_b_des)?
                    .unwrap_or_else(Vec3::zeros),
            };
            let out = self.ctrl.step(&q, &v, &contacts.set, &target).py_err()?;
            let torque = |t: &[f64]| frozen(slice_out(py, t));
            Ok(PySimpleBalanceOutput {
                out,
                n: self.n,
                distribution: Py::new(py, PyDcmGiOutput::new(py, out.distribution, self.n)?)?,
                tau: torque(self.ctrl.torque())?,
                tau_g: torque(self.ctrl.gravity_torque())?,
                tau_c: torque(self.ctrl.contact_torque())?,
                tau_d: torque(self.ctrl.damping_torque())?,
            })
        }

        /// The stacked contact Jacobian ``J_c`` of the last step, ``(6 n, nv)``
        /// (rows ``[linear; angular]`` of each slot at its contact origin,
        /// world axes; zero rows for inactive slots): ``J_c^T F`` maps the
        /// contact wrenches to generalized forces.
        fn jacobians<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            stack_rows(py, self.ctrl.jacobians().stack(), self.n)
        }

        fn __repr__(&self) -> String {
            let s = self.ctrl.crb().settings();
            let ang = match s.angular {
                AngularLaw::Damping { d_omega } => format!("AngularLaw.damping({d_omega:?})"),
                AngularLaw::Pd { k_omega, k_o } => format!("AngularLaw.pd({k_omega:?}, {k_o:?})"),
            };
            format!(
                "SimpleBalanceController(contact_frames={:?}, k_x={:?}, z_vrp={:?}, angular={ang})",
                self.frames, s.k_x, s.z_vrp
            )
        }
    }
}

/// Contact-constrained forward dynamics with bilateral contacts, to check
/// torque controllers without a simulator: solves ``[M, -J_c^T; J_c, 0]
/// [a; F] = [S^T tau - h; -Jdot_c v + b]`` (Pinocchio's ``forwardDynamics``
/// with contacts; ``M a + h = S^T tau + J_c^T F``).
/// ``ConstrainedDynamics(robot, contact_frames)`` (floating base; the model
/// is cloned).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "ConstrainedDynamics", module = "humanoid_balance")]
pub struct PyConstrainedDynamics {
    dynamics: ConstrainedDynamics<MAX_CONTACTS>,
    model: Model,
    data: Data,
    n: usize,
}

#[cfg_attr(feature = "stub-gen", crate::gen_stub_pymethods)]
#[pymethods]
impl PyConstrainedDynamics {
    #[new]
    fn new(robot: &PyRobot, contact_frames: Obj<'_, Frames>) -> PyResult<Self> {
        let (fr, n) = frames(robot, &contact_frames)?;
        let dynamics = ConstrainedDynamics::new(&robot.model, fr).py_err()?;
        Ok(Self {
            dynamics,
            model: robot.model.clone(),
            data: robot.model.create_data(),
            n,
        })
    }

    /// Solves at ``(q, v)`` for the joint torque ``tau`` (``nv - 6``) with
    /// the active contacts of ``contacts`` held (bilateral), and an optional
    /// contact-acceleration correction ``b`` ``(n, 6)`` (``[linear;
    /// angular]``, world axes; e.g. Baumgarte terms). Returns ``(a (nv,),
    /// wrenches (n, 6))``: the generalized acceleration and the contact
    /// wrenches on the robot (world axes, moments about the contact
    /// origins; zero for inactive contacts). ``BalanceError`` (singular) for
    /// redundant constraints.
    #[pyo3(signature = (q, v, tau, contacts, *, b = None))]
    fn solve<'py>(
        &mut self,
        py: Python<'py>,
        q: ArrayLike<'py>,
        v: ArrayLike<'py>,
        tau: ArrayLike<'py>,
        contacts: &PyContactSet,
        b: Option<ArrayLike<'py>>,
    ) -> PyResult<(F64Array<'py>, F64Array<'py>)> {
        check_set(contacts, self.n)?;
        let q = dvec("q", &q, self.model.nq)?;
        let v = dvec("v", &v, self.model.nv)?;
        let tau = dvec("tau", &tau, self.model.nv.saturating_sub(6))?;
        let b: [Wrench; MAX_CONTACTS] = match b {
            Some(b) => slots::<6>("b", &b, self.n)?,
            None => [Wrench::zeros(); MAX_CONTACTS],
        };
        let w = self
            .dynamics
            .solve(&self.model, &mut self.data, &q, &v, &tau, &contacts.set, &b)
            .py_err()?;
        Ok((
            slice_out(py, self.dynamics.acceleration()),
            wrenches_out(py, &w, self.n),
        ))
    }

    /// The stacked contact Jacobian ``J_c`` of the last solve, ``(6 n, nv)``.
    fn jacobians<'py>(&self, py: Python<'py>) -> F64Array<'py> {
        stack_rows(py, self.dynamics.jacobians().stack(), self.n)
    }

    fn __repr__(&self) -> String {
        format!("ConstrainedDynamics(contacts={})", self.n)
    }
}

/// Registers the classes.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySimpleBalanceOutput>()?;
    m.add_class::<PySimpleBalanceController>()?;
    m.add_class::<PyConstrainedDynamics>()?;
    Ok(())
}
