//! The simple balance controller for torque-controlled robots of Fig. 5.25
//! (section 5.10.4): CRB trajectory tracking (5.107)/(5.108) with angular
//! damping, DCM-GI body-wrench distribution (5.127) and the JSID torque
//! (5.128) with distributed gravity compensation and null-space damping.
//!
//! Indexing: indices below `nv` of the model the buffers were allocated
//! for; inputs are checked on entry.

use super::jsid::{NullSpaceDamping, check_floating};
use crate::contact::{ContactAxes, ContactJacobians, ContactSet};
use crate::distribution::{DcmGi, DcmGiOutput, DcmGiSettings};
use crate::error::finite_slice;
use crate::model::{Data, Model, center_of_mass_velocity, centroidal_dynamics, gravity_torques};
use crate::stabilizer::crb::{
    AngularLaw, CrbInput, CrbOutput, CrbSettings, CrbTracking, orientation_error,
};
use crate::{Error, Result, Vec3};
use nalgebra::{DVector, Matrix3};

/// Settings of [`SimpleBalanceController`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimpleBalanceSettings<const NC: usize> {
    /// CRB tracking (5.107) and the angular law; `crb.mass` is replaced by
    /// the model's total mass at construction. Default: the example of
    /// 5.10.4, `k_X = 300` and the angular damper `D_omega = 50` read as the
    /// angular-velocity gain of (5.106) (1/s, `AngularLaw::Pd { k_omega: 50,
    /// k_o: 0 }`: `omegadot_B^ref = -D_omega omega_B`, mapped to a moment by
    /// the locked inertia `I_C` through (5.104)); `z_vrp = 0.279 m`. The
    /// literal `ldot_B^ref = -D_omega omega_B` with 50 N m s diverges on the
    /// 7 kg robot at 1 kHz (docs/errata.md).
    pub crb: CrbSettings,
    /// DCM-GI settings (DS-area offsets `Delta r_k`, default zero as in the
    /// example of 5.10.4).
    pub dcm_gi: DcmGiSettings<NC>,
    /// Joint damping gain `K_thetaD = k E` of (5.128), 1/s (>= 0). The
    /// chapter gives no value; default 10 1/s (our choice).
    pub joint_damping: f64,
}

impl<const NC: usize> Default for SimpleBalanceSettings<NC> {
    fn default() -> Self {
        Self {
            crb: CrbSettings {
                angular: AngularLaw::Pd {
                    k_omega: 50.0,
                    k_o: 0.0,
                },
                ..CrbSettings::default()
            },
            dcm_gi: DcmGiSettings::default(),
            joint_damping: 10.0,
        }
    }
}

/// Desired state of one step (world axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalanceTarget {
    /// Desired DCM `r_X^des` (m).
    pub r_x_des: Vec3,
    /// Desired DCM velocity `rdot_X^des` (m/s).
    pub rdot_x_des: Vec3,
    /// Desired base orientation (world from base; PD angular law only).
    pub base_rotation_des: Matrix3<f64>,
    /// Desired base angular velocity (rad/s; PD angular law only).
    pub omega_b_des: Vec3,
    /// Desired base angular acceleration (rad/s^2; PD angular law only).
    pub omegadot_b_des: Vec3,
}

impl BalanceTarget {
    /// A fixed desired DCM (zero velocity), identity base orientation.
    #[must_use]
    pub fn dcm(r_x_des: Vec3) -> Self {
        Self {
            r_x_des,
            rdot_x_des: Vec3::zeros(),
            base_rotation_des: Matrix3::identity(),
            omega_b_des: Vec3::zeros(),
            omegadot_b_des: Vec3::zeros(),
        }
    }
}

/// Result of one [`SimpleBalanceController::step`] (the torque itself is
/// read with [`SimpleBalanceController::torque`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimpleBalanceOutput<const NC: usize> {
    /// Measured CoM (m, world).
    pub com: Vec3,
    /// Measured CoM velocity (m/s, world).
    pub com_velocity: Vec3,
    /// Measured base angular velocity (rad/s, world axes).
    pub omega_b: Vec3,
    /// CRB tracking output: DCM, `vdot_C^ref`, `F_C^ref` (5.107), (5.108).
    pub crb: CrbOutput,
    /// DCM-GI distribution (5.127): reference contact wrenches per slot
    /// (world axes, moments about each contact origin), shares, saturation.
    pub distribution: DcmGiOutput<NC>,
}

/// The controller of Fig. 5.25 for a floating-base model with up to `NC`
/// contacts, slot `k` attached to model frame `contact_frames[k]`:
///
/// `tau = g_theta - J_cB^T (F^c)^ref - N*(J_cM) M_thetaM K_thetaD theta_dot` (5.128)
///
/// with `(F^c)^ref` the DCM-GI distribution (5.127) (no null-space term:
/// coplanar feet) of `F_C^ref` (5.108). Every buffer is allocated in
/// [`Self::new`]; [`Self::step`] allocates nothing. See
/// [`NullSpaceDamping`] for the reading of `N*` and `M_thetaM`.
#[derive(Debug, Clone)]
pub struct SimpleBalanceController<const NC: usize> {
    model: Model,
    data: Data,
    crb: CrbTracking,
    dcm_gi: DcmGi<NC>,
    jac: ContactJacobians<NC>,
    damping: NullSpaceDamping<NC>,
    gains: DVector<f64>,
    jtf: DVector<f64>,
    tau_g: DVector<f64>,
    tau_c: DVector<f64>,
    tau: DVector<f64>,
}

impl<const NC: usize> SimpleBalanceController<NC> {
    /// Builds the controller for `model` (floating base, cloned), contact
    /// slot frames and settings. Errors: fixed-base model, bad frame index,
    /// invalid settings.
    pub fn new(
        model: &Model,
        contact_frames: [usize; NC],
        settings: SimpleBalanceSettings<NC>,
    ) -> Result<Self> {
        let nj = check_floating(model)?;
        crate::error::nonnegative("joint_damping", settings.joint_damping)?;
        let mut crb = settings.crb;
        crb.mass = model.total_mass();
        Ok(Self {
            model: model.clone(),
            data: model.create_data(),
            crb: CrbTracking::new(crb)?,
            dcm_gi: DcmGi::new(settings.dcm_gi)?,
            jac: ContactJacobians::new(model, contact_frames, ContactAxes::World)?,
            damping: NullSpaceDamping::new(model)?,
            gains: DVector::from_element(nj, settings.joint_damping),
            jtf: DVector::zeros(model.nv),
            tau_g: DVector::zeros(nj),
            tau_c: DVector::zeros(nj),
            tau: DVector::zeros(nj),
        })
    }

    /// Sets per-joint damping gains `diag(K_thetaD)` (`nv - 6`, 1/s, >= 0).
    pub fn set_joint_damping(&mut self, gains: &[f64]) -> Result<()> {
        finite_slice("joint_damping", gains, self.gains.len())?;
        if gains.iter().any(|&k| k < 0.0) {
            return Err(Error::InvalidSetting {
                name: "joint_damping",
                reason: "must be >= 0",
            });
        }
        for (g, k) in self.gains.iter_mut().zip(gains) {
            *g = *k;
        }
        Ok(())
    }

    /// One control tick from the measured `q` (`nq`) and `v` (`nv`)
    /// (Pinocchio convention), the contact set (active slots = contacts in
    /// use, poses in world) and the desired DCM. Allocation-free. Errors:
    /// sizes, non-finite input, no active contact, DCM-GI geometry errors,
    /// singular constraint.
    #[allow(clippy::indexing_slicing)] // indices below `nv` of buffers allocated for the model; inputs checked on entry
    pub fn step(
        &mut self,
        q: &[f64],
        v: &[f64],
        contacts: &ContactSet<NC>,
        target: &BalanceTarget,
    ) -> Result<SimpleBalanceOutput<NC>> {
        let (model, data) = (&self.model, &mut self.data);
        finite_slice("q", q, model.nq)?;
        finite_slice("v", v, model.nv)?;
        crate::error::finite_vec("r_x_des", &target.r_x_des)?;
        crate::error::finite_vec("rdot_x_des", &target.rdot_x_des)?;
        let rdot_c = *center_of_mass_velocity(model, data, q, v)?;
        let r_c = data.com;
        let r_b = data.world_from_joint[1].rotation;
        let omega_b = r_b * Vec3::new(v[3], v[4], v[5]);
        let mut input = CrbInput::new(r_c, rdot_c, target.r_x_des, target.rdot_x_des, omega_b);
        if let AngularLaw::Pd { .. } = self.crb.settings().angular {
            let c = centroidal_dynamics(model, data, q, v)?;
            input.locked_inertia = c.locked_inertia;
            input.omega_b_des = target.omega_b_des;
            input.omegadot_b_des = target.omegadot_b_des;
            input.e_o = orientation_error(&target.base_rotation_des, &r_b);
        }
        let crb = self.crb.step(&input)?;
        let distribution =
            self.dcm_gi
                .distribute(contacts, &crb.body_wrench_ref, &r_c, &crb.r_x)?;
        // Distributed gravity compensation: g_theta - J_cB^T F^ref.
        let g = gravity_torques(model, data, q)?;
        for (t, gi) in self.tau_g.iter_mut().zip(g.iter().skip(6)) {
            *t = *gi;
        }
        self.jac.update(model, data, q, contacts)?;
        self.jac
            .transpose_mul(&distribution.wrenches, self.jtf.as_mut_slice())?;
        for (t, j) in self.tau_c.iter_mut().zip(self.jtf.iter().skip(6)) {
            *t = -*j;
        }
        let td = self
            .damping
            .compute(model, data, q, v, &self.jac, self.gains.as_slice())?;
        for (i, t) in self.tau.iter_mut().enumerate() {
            *t = self.tau_g[i] + self.tau_c[i] + td[i];
        }
        if !self.tau.iter().all(|t| t.is_finite()) {
            return Err(Error::NonFinite { name: "tau" });
        }
        Ok(SimpleBalanceOutput {
            com: r_c,
            com_velocity: rdot_c,
            omega_b,
            crb,
            distribution,
        })
    }

    /// Joint torque (5.128) of the last step (`nv - 6`, N m, `v[6..]` order).
    #[must_use]
    pub fn torque(&self) -> &[f64] {
        self.tau.as_slice()
    }

    /// The gravity term `g_theta` of the last step (N m).
    #[must_use]
    pub fn gravity_torque(&self) -> &[f64] {
        self.tau_g.as_slice()
    }

    /// The contact term `-J_cB^T (F^c)^ref` of the last step (N m).
    #[must_use]
    pub fn contact_torque(&self) -> &[f64] {
        self.tau_c.as_slice()
    }

    /// The null-space damping term `-N* M_thetaM K theta_dot` (N m).
    #[must_use]
    pub fn damping_torque(&self) -> &[f64] {
        self.damping.torque()
    }

    /// The contact Jacobians of the last step (at the contact origins).
    #[must_use]
    pub fn jacobians(&self) -> &ContactJacobians<NC> {
        &self.jac
    }

    /// The CRB tracking law in use (its `omega_X`, gravity wrench).
    #[must_use]
    pub fn crb(&self) -> &CrbTracking {
        &self.crb
    }

    /// The model.
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Sets the pose of every active slot of `set` to the world placement
    /// of its frame at `q` (e.g. sole frames held flat on the ground).
    pub fn poses_from_kinematics(&mut self, q: &[f64], set: &mut ContactSet<NC>) -> Result<()> {
        self.jac
            .poses_from_kinematics(&self.model, &mut self.data, q, set)
    }
}
