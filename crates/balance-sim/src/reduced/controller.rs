//! The reduced-model controller interface: a [`ReducedController`] maps a
//! [`ReducedObservation`] to a [`ReducedCommand`] of a [`super::plant::Plant`]
//! once per control period.

use balance_core::math::ConvexPolygon;
use balance_core::{Vec2, Vec3};

use super::plant::ReducedCommand;

/// What a controller sees at a control tick (ideal sensors).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReducedObservation {
    /// Time, in s.
    pub t: f64,
    /// Control period, in s.
    pub dt: f64,
    /// CoM position (world, ankle at the origin), in m.
    pub com: Vec3,
    /// CoM velocity, in m/s.
    pub com_vel: Vec3,
    /// Measured (actual, lagged) CoP, in m.
    pub cop: Vec2,
    /// CoP commanded at the previous tick after the BoS projection, in m.
    pub cop_cmd_prev: Vec2,
    /// Nominal `omega = sqrt(g / z_g)`, in 1/s.
    pub omega: f64,
    /// Nominal CoM height `z_g`, in m.
    pub z_g: f64,
    /// Mass, in kg.
    pub mass: f64,
    /// Gravity, in m/s^2.
    pub g: f64,
    /// The BoS.
    pub bos: ConvexPolygon,
    /// Maximal centroidal moment per axis, in N m (0 without LRWP).
    pub moment_max: f64,
    /// Desired gCoM position (the regulators' `x_g^des`), in m.
    pub com_des: Vec2,
}

impl ReducedObservation {
    /// The xCoM/ICP `r_g + r_g'/omega` (5.12), in m.
    #[must_use]
    pub fn xcom(&self) -> Vec2 {
        Vec2::new(
            self.com.x + self.com_vel.x / self.omega,
            self.com.y + self.com_vel.y / self.omega,
        )
    }

    /// The gCoM `r_g`, in m.
    #[must_use]
    pub fn gcom(&self) -> Vec2 {
        Vec2::new(self.com.x, self.com.y)
    }

    /// The gCoM velocity, in m/s.
    #[must_use]
    pub fn gcom_vel(&self) -> Vec2 {
        Vec2::new(self.com_vel.x, self.com_vel.y)
    }
}

/// A balance controller run at a fixed control period.
pub trait ReducedController {
    /// Short name for the summary and file names (e.g. `"icp"`).
    fn name(&self) -> String;

    /// Resets internal state before a run.
    fn reset(&mut self) {}

    /// Computes the command for this tick into `cmd` (which holds the last
    /// command on entry).
    ///
    /// # Errors
    /// A stabilizer error (e.g. non-finite input); the run stops with it.
    fn step(
        &mut self,
        obs: &ReducedObservation,
        cmd: &mut ReducedCommand,
    ) -> Result<(), balance_core::Error>;
}

/// The CoP held at a fixed point (open loop; e.g. `x_p = 0`, the ankle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantCop {
    /// The CoP held, in m.
    pub cop: Vec2,
}

impl ReducedController for ConstantCop {
    fn name(&self) -> String {
        "constant-cop".to_owned()
    }

    fn step(
        &mut self,
        _obs: &ReducedObservation,
        cmd: &mut ReducedCommand,
    ) -> Result<(), balance_core::Error> {
        cmd.cop = self.cop;
        Ok(())
    }
}
