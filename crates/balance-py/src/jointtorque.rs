//! Bindings of `balance_core::distribution::joint_torque`: the
//! joint-torque-based contact wrench optimization of section 5.10.6,
//! (5.129)-(5.134), on a `Robot` (floating base). Re-exported by
//! `humanoid_balance.distribution`.

use balance_core::contact::Wrench;
use balance_core::distribution::joint_torque::{ContactWeight, JointTorqueWd, JointTorqueWeights};
use balance_core::model::{Data, Model};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::contact::{MAX_CONTACTS, PyContactSet, slots, wrenches_out};
use crate::conv::stub_types::Frames;
use crate::conv::{ArrayLike, CoreResult, F64Array, Obj};
use crate::robot::{PyRobot, dvec};
use crate::wholebody::frames;

/// Result of ``JointTorqueWd.solve``: the joint torque ``tau`` (5.129)
/// (``nv - 6``, N m, ``v[6:]`` order), the optimal contact wrenches it
/// implies and those recovered from the torque alone by least squares on the
/// dynamics (``(n, 6)``, on the robot, world axes, moments about each
/// contact origin; zero for inactive contacts), and the dynamics residual
/// ``|| M qdd + h - S^T tau - J_c^T F_recovered ||`` (zero to rounding).
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "JointTorqueOutput", module = "humanoid_balance", frozen)]
pub struct PyJointTorqueOutput {
    tau: Vec<f64>,
    wrenches: [Wrench; MAX_CONTACTS],
    recovered: [Wrench; MAX_CONTACTS],
    residual: f64,
    n: usize,
}

crate::broadcast::py_methods! {
    impl PyJointTorqueOutput {
        getters {
            /// Dynamics residual (N, N m).
            dynamics_residual: f64 = |s| s.residual;
        }

        /// Joint torque ``(nv - 6,)`` (N m).
        #[getter]
        fn tau<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
            PyArray1::from_slice(py, &self.tau)
        }

        /// Optimal contact wrenches ``(n, 6)``.
        #[getter]
        fn wrenches<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            wrenches_out(py, &self.wrenches, self.n)
        }

        /// Contact wrenches recovered from ``tau`` ``(n, 6)``.
        #[getter]
        fn recovered<'py>(&self, py: Python<'py>) -> F64Array<'py> {
            wrenches_out(py, &self.recovered, self.n)
        }

        fn __repr__(&self) -> String {
            format!(
                "JointTorqueOutput(contacts={}, dynamics_residual={:?})",
                self.n, self.residual
            )
        }
    }
}

/// Joint-torque-based contact wrench optimization (section 5.10.6,
/// (5.129)-(5.134)): the joint torque minimizing ``1/2 tau^T W_JT tau +
/// b_JT^T tau + 1/2 F^T W_CW F`` subject to the full dynamics ``M qdd + h =
/// S^T tau + J_c^T F`` at a given generalized acceleration.
///
/// ``JointTorqueWd(robot, contact_frames)``: ``robot`` with a floating base
/// (its model is cloned), one model frame (name or index) per slot of the
/// ``ContactSet`` passed to ``solve``, up to 4. ``W_JT = 0`` and ``b_JT =
/// 0`` (the chapter's contact-wrench minimization) until
/// ``set_joint_torque_weights``/``set_joint_torque_linear``.
#[cfg_attr(feature = "stub-gen", crate::gen_stub_pyclass(module = "humanoid_balance._native"))]
#[pyclass(name = "JointTorqueWd", module = "humanoid_balance")]
pub struct PyJointTorqueWd {
    wd: JointTorqueWd<MAX_CONTACTS>,
    model: Model,
    data: Data,
    frames: Vec<usize>,
}

crate::broadcast::py_methods! {
    impl PyJointTorqueWd {
        getters {
            /// The model frame of each contact slot.
            contact_frames: Vec<usize> = |s| s.frames.clone();
        }

        #[new]
        fn new(robot: &PyRobot, contact_frames: Obj<'_, Frames>) -> PyResult<Self> {
            let (fr, n) = frames(robot, &contact_frames)?;
            let wd = JointTorqueWd::new(&robot.model, fr).py_err()?;
            Ok(Self {
                wd,
                model: robot.model.clone(),
                data: robot.model.create_data(),
                frames: fr.get(..n).unwrap_or(&[]).to_vec(),
            })
        }

        /// Sets the diagonal of ``W_JT`` (``nv - 6``, ``>= 0``).
        fn set_joint_torque_weights(&mut self, w: ArrayLike<'_>) -> PyResult<()> {
            let w = dvec("w", &w, self.model.nv.saturating_sub(6))?;
            self.wd.set_joint_torque_weights(&w).py_err()
        }

        /// Sets the linear joint-torque term ``b_JT`` (``nv - 6``).
        fn set_joint_torque_linear(&mut self, b: ArrayLike<'_>) -> PyResult<()> {
            let b = dvec("b", &b, self.model.nv.saturating_sub(6))?;
            self.wd.set_joint_torque_linear(&b).py_err()
        }

        /// Sets the pose of every active contact of ``contacts`` (in place) from
        /// the kinematics at ``q`` (the slot frames' placements).
        fn poses_from_kinematics(
            &mut self,
            q: ArrayLike<'_>,
            mut contacts: PyRefMut<'_, PyContactSet>,
        ) -> PyResult<()> {
            self.check_set(&contacts)?;
            let q = dvec("q", &q, self.model.nq)?;
            let jac = self.wd.jacobians();
            jac.poses_from_kinematics(&self.model, &mut self.data, &q, &mut contacts.set).py_err()
        }

        /// Solves (5.129)-(5.134) at ``(q, v)`` for the generalized acceleration
        /// ``qdd`` (``nv``) and the active contacts of ``contacts`` (one per
        /// contact frame). ``weight``: ``"diagonal"`` ((5.134), per contact
        /// ``contact_weights`` ``(n, 6)`` of ``(f_x, f_y, f_z, m_x, m_y, m_z)``
        /// in the contact frame, > 0, default ones) or ``"gauss"`` ((5.133) with
        /// ``W_kappa = M^-1``); ``reference`` ``(n, 6)``: reference contact
        /// wrenches for the tracking variant. ``BalanceError`` (singular) when
        /// the active contacts cannot balance the base.
        #[pyo3(signature = (q, v, qdd, contacts, *, weight = "diagonal", contact_weights = None, reference = None))]
        #[allow(clippy::too_many_arguments)]
        fn solve(
            &mut self,
            q: ArrayLike<'_>,
            v: ArrayLike<'_>,
            qdd: ArrayLike<'_>,
            contacts: &PyContactSet,
            weight: &str,
            contact_weights: Option<ArrayLike<'_>>,
            reference: Option<ArrayLike<'_>>,
        ) -> PyResult<PyJointTorqueOutput> {
            self.check_set(contacts)?;
            let n = self.frames.len();
            let q = dvec("q", &q, self.model.nq)?;
            let v = dvec("v", &v, self.model.nv)?;
            let qdd = dvec("qdd", &qdd, self.model.nv)?;
            let kind = match weight {
                "diagonal" => ContactWeight::Diagonal,
                "gauss" => ContactWeight::Gauss,
                other => {
                    return Err(PyValueError::new_err(format!(
                        "weight: expected 'diagonal' or 'gauss', got {other:?}"
                    )));
                }
            };
            let mut w = JointTorqueWeights::<MAX_CONTACTS> {
                kind,
                ..JointTorqueWeights::default()
            };
            if let Some(cw) = contact_weights {
                let s = slots::<6>("contact_weights", &cw, n)?;
                for (dst, src) in w.contact.iter_mut().zip(s.iter()).take(n) {
                    *dst = *src;
                }
            }
            if let Some(r) = reference {
                w.reference = Some(slots::<6>("reference", &r, n)?);
            }
            let out = self
                .wd
                .solve(&self.model, &mut self.data, &q, &v, &qdd, &contacts.set, &w)
                .py_err()?;
            Ok(PyJointTorqueOutput {
                tau: self.wd.torque().to_vec(),
                wrenches: out.wrenches,
                recovered: out.recovered,
                residual: out.dynamics_residual,
                n,
            })
        }

        fn __repr__(&self) -> String {
            format!("JointTorqueWd(contact_frames={:?})", self.frames)
        }
    }
}

impl PyJointTorqueWd {
    fn check_set(&self, set: &PyContactSet) -> PyResult<()> {
        if set.count() == self.frames.len() {
            Ok(())
        } else {
            Err(PyValueError::new_err(format!(
                "contacts: expected {} contacts (one per contact frame), got {}",
                self.frames.len(),
                set.count()
            )))
        }
    }
}

/// Registers the classes.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyJointTorqueWd>()?;
    m.add_class::<PyJointTorqueOutput>()?;
    Ok(())
}
