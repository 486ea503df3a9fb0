//! [`DoubleSupportBalance`]: the simple balance controller of Fig. 5.25
//! ((5.128), `balance_core::wholebody::SimpleBalanceController`) as a
//! multibody [`Controller`] of the bundled robot standing on both feet.

use super::controller::{Command, CommandMode, Controller};
use super::sensing::Observation;
use crate::SimError;
use balance_core::Vec3;
use balance_core::contact::{Contact, ContactSet};
use balance_core::model::Model;
use balance_core::robots::{HOAP2_SOLE_FRAMES, hoap2_foot_bos};
use balance_core::wholebody::{
    BalanceTarget, SimpleBalanceController, SimpleBalanceOutput, SimpleBalanceSettings,
};
use nalgebra::Matrix3;

/// The simple balance controller of Fig. 5.25 on the bundled robot in
/// double support: both
/// soles are contact slots whose poses are taken from the kinematics at
/// construction (feet flat on the ground, not re-estimated: the controller
/// does not step). The desired DCM is fixed at the initial CoM (zero
/// velocity), so a push is rejected by the DCM law (5.107) alone.
#[derive(Debug, Clone)]
pub struct DoubleSupportBalance {
    ctrl: SimpleBalanceController<2>,
    set: ContactSet<2>,
    target: BalanceTarget,
    last: Option<SimpleBalanceOutput<2>>,
    errors: u64,
}

impl DoubleSupportBalance {
    /// Builds the controller for `model` (the simulation's), the initial
    /// configuration `q0` (feet on the ground; the desired DCM is the CoM at
    /// `q0`) and `settings` (the chapter's `k_X = 300`, `D_omega = 50` by
    /// default). The soles are [`HOAP2_SOLE_FRAMES`] with the foot BoS
    /// [`balance_core::robots::HOAP2_FOOT_BOS`] and friction `mu`.
    pub fn new(
        model: &Model,
        q0: &[f64],
        mu: f64,
        settings: SimpleBalanceSettings<2>,
    ) -> Result<Self, SimError> {
        let mut frames = [0usize; 2];
        for (f, name) in frames.iter_mut().zip(HOAP2_SOLE_FRAMES) {
            *f = model
                .frame_id(name)
                .ok_or_else(|| SimError::unknown("sole frame", name))?;
        }
        let bos = hoap2_foot_bos()?;
        let mut set = ContactSet::<2>::new();
        for _ in 0..2 {
            set.insert(Contact::plane(
                Vec3::zeros(),
                Matrix3::identity(),
                bos,
                mu,
                0.02,
            )?)?;
        }
        let mut ctrl = SimpleBalanceController::new(model, frames, settings)?;
        ctrl.poses_from_kinematics(q0, &mut set)?;
        let mut data = model.create_data();
        let com = *balance_core::model::center_of_mass(model, &mut data, q0)?;
        Ok(Self {
            ctrl,
            set,
            target: BalanceTarget::dcm(com),
            last: None,
            errors: 0,
        })
    }

    /// The desired DCM (m, world).
    pub fn target(&self) -> &BalanceTarget {
        &self.target
    }

    /// The output of the last successful step (DCM, distribution).
    pub fn last_output(&self) -> Option<&SimpleBalanceOutput<2>> {
        self.last.as_ref()
    }

    /// The contact set (sole poses, BoS).
    pub fn contacts(&self) -> &ContactSet<2> {
        &self.set
    }

    /// Number of ticks on which the controller returned an error (the
    /// command then was zero torque).
    pub fn errors(&self) -> u64 {
        self.errors
    }
}

impl Controller for DoubleSupportBalance {
    fn step(&mut self, obs: &Observation, cmd: &mut Command) {
        cmd.mode = CommandMode::Torque;
        match self
            .ctrl
            .step(obs.q.as_slice(), obs.v.as_slice(), &self.set, &self.target)
        {
            Ok(out) => {
                self.last = Some(out);
                for (c, t) in cmd.tau.iter_mut().zip(self.ctrl.torque()) {
                    *c = *t;
                }
            }
            Err(_) => {
                self.errors += 1;
                self.last = None;
                cmd.tau.fill(0.0);
            }
        }
    }

    fn com_state(&self) -> Option<(Vec3, Vec3)> {
        self.last.as_ref().map(|o| (o.com, o.com_velocity))
    }
}
