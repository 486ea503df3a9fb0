//! The multibody controller interface: a [`Controller`] maps an
//! [`Observation`] to a [`Command`] once per control period; the two
//! simplest controllers, [`JointHold`] and [`ZeroTorque`].

use super::sensing::Observation;
use nalgebra::DVector;

/// How a [`Command`] actuates the joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CommandMode {
    /// `tau` applied exactly (clipped to the torque limits).
    Torque,
    /// Joint PD servo at the physics rate: `kp (q_ref - q) + kd (v_ref - v) +
    /// tau` (clipped to the torque limits).
    Position,
}

/// A joint command, joint order (`Model::joint_names`), held constant over a
/// control period.
#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    /// Actuation mode.
    pub mode: CommandMode,
    /// Joint torques (N m), or feedforward torques in position mode.
    pub tau: DVector<f64>,
    /// Position references (rad), position mode.
    pub q_ref: DVector<f64>,
    /// Velocity references (rad/s), position mode.
    pub v_ref: DVector<f64>,
    /// Proportional gains (N m/rad), position mode.
    pub kp: DVector<f64>,
    /// Derivative gains (N m s/rad), position mode.
    pub kd: DVector<f64>,
}

impl Command {
    /// A zero torque command for `n` joints.
    pub fn zeros(n: usize) -> Self {
        Self {
            mode: CommandMode::Torque,
            tau: DVector::zeros(n),
            q_ref: DVector::zeros(n),
            v_ref: DVector::zeros(n),
            kp: DVector::zeros(n),
            kd: DVector::zeros(n),
        }
    }
}

/// A controller of the multibody simulation, called once per control period.
pub trait Controller {
    /// Writes the command for the next control period from the observation.
    fn step(&mut self, obs: &Observation, cmd: &mut Command);

    /// CoM (m) and CoM velocity (m/s), world, as the controller computed
    /// them from the observation of its last step, if it did (lets loggers
    /// skip recomputing them). Default `None`.
    fn com_state(&self) -> Option<(balance_core::Vec3, balance_core::Vec3)> {
        None
    }
}

/// A position-mode controller holding fixed joint references with fixed PD
/// gains (the servo of the statics test).
#[derive(Debug, Clone, PartialEq)]
pub struct JointHold {
    /// Joint references (rad), joint order.
    pub q_ref: DVector<f64>,
    /// Proportional gain (N m/rad), every joint.
    pub kp: f64,
    /// Derivative gain (N m s/rad), every joint.
    pub kd: f64,
}

impl Controller for JointHold {
    fn step(&mut self, _obs: &Observation, cmd: &mut Command) {
        cmd.mode = CommandMode::Position;
        cmd.q_ref.copy_from(&self.q_ref);
        cmd.v_ref.fill(0.0);
        cmd.tau.fill(0.0);
        cmd.kp.fill(self.kp);
        cmd.kd.fill(self.kd);
    }
}

/// The controller switched off: zero joint torque.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ZeroTorque;

impl Controller for ZeroTorque {
    fn step(&mut self, _obs: &Observation, cmd: &mut Command) {
        cmd.mode = CommandMode::Torque;
        cmd.tau.fill(0.0);
    }
}
