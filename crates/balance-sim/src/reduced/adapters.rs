//! [`ReducedController`] adapters for the stabilizers of `balance_core::stabilizer`.
//!
//! Each adapter feeds the stabilizer the quantities it needs from an
//! [`ReducedObservation`] (regulating to the desired gCoM `com_des` at rest) and
//! turns its output into a plant [`ReducedCommand`]: a CoP (which the plant limits
//! to the BoS), a centroidal moment for the LRWP, a vertical force for the
//! point mass. Stabilizers designed for position-controlled robots (the
//! velocity-based ZMP controller of Fig. 5.8) get a model of the task-space
//! controller: a stiff CoM velocity servo whose CoP follows from the LIP,
//! `r_p = r_g - r_g''/omega^2` (5.11).

use balance_core::stabilizer::{
    AnklePd, AnklePdSettings, BestComZmp, BestComZmpSettings, Dcm, DcmSettings, GrfLagInput,
    GrfLagSettings, GrfLagStabilizer, Icp1d, Icp1dSettings, Icp2d, Icp2dSettings, LipVelocityZmp,
    LipVelocityZmpInput, LipVelocityZmpSettings, Lrwp1d, Lrwp1dSettings, Lrwp2d, Lrwp2dSettings,
    MoaRegulator, MoaRegulatorSettings, Tpcc, TpccInput, TpccSettings, VerticalForceLaw,
    VerticalForceSettings, ZmpManipulation, ZmpManipulationSettings,
};
use balance_core::{Error, Vec2, Vec3};
use nalgebra::Vector4;

use super::controller::{ReducedController, ReducedObservation};
use super::plant::ReducedCommand;

/// A [`ReducedController`] wrapping a stabilizer of
/// `balance_core::stabilizer` as a tuple struct: the struct, its `new` from
/// the stabilizer's settings, and the controller's `name`, `step` (the body
/// with the stabilizer, the observation and the command bound to the given
/// names) and, if given, `reset`.
macro_rules! adapter {
    (
        $(#[$doc:meta])*
        $name:ident($inner:ty, $settings:ty), $label:literal,
        |$s:ident, $o:ident, $cmd:ident| $step:block
        $(, reset |$r:ident| $reset:block)?
    ) => {
        $(#[$doc])*
        #[derive(Debug, Clone)]
        pub struct $name(pub $inner);

        impl $name {
            /// With the settings `s`.
            ///
            /// # Errors
            /// Invalid settings (those the stabilizer's `new` rejects).
            pub fn new(s: $settings) -> Result<Self, Error> {
                Ok(Self(<$inner>::new(s)?))
            }
        }

        impl ReducedController for $name {
            fn name(&self) -> String {
                $label.to_owned()
            }

            $(
                fn reset(&mut self) {
                    let $r = &mut self.0;
                    $reset
                }
            )?

            fn step(
                &mut self,
                $o: &ReducedObservation,
                $cmd: &mut ReducedCommand,
            ) -> Result<(), Error> {
                let $s = &mut self.0;
                $step
                Ok(())
            }
        }
    };
}

adapter! {
    /// Ankle-torque PD (5.14): the torque's implied CoP `x_p = -m_y/f_z` is
    /// commanded; the plant clips it to the BoS (a foot cannot do more).
    AnklePdController(AnklePd, AnklePdSettings), "ankle-pd (5.14)",
    |pd, o, cmd| {
        let out = pd.step(o.com.x - o.com_des.x, o.com_vel.x, o.mass * o.g)?;
        cmd.cop = Vec2::new(o.com_des.x + out.cop, 0.0);
    }
}

adapter! {
    /// ZMP manipulation regulator (5.23) with its limiter (Fig. 5.6); on the
    /// nonlinear IP its vertical law (5.18) is evaluated and logged by the
    /// stabilizer but the constant-length IP fixes the height itself.
    ZmpManipulationController(ZmpManipulation, ZmpManipulationSettings),
    "zmp-manipulation (5.23)",
    |zm, o, cmd| {
        let out = zm.regulate(o.com.x, o.com_vel.x, o.com_des.x)?;
        cmd.cop = Vec2::new(out.zmp, 0.0);
    }
}

/// LIP-constrained velocity-based ZMP controller (5.26) (Fig. 5.8) with a
/// task-space CoM velocity servo of gain `k_servo` (1/s):
/// `r_g'' = k_servo (u - r_g')`, realized by the CoP
/// `r_p = r_g - r_g''/omega^2`. The measured ZMP fed back is the plant's
/// actual CoP.
#[derive(Debug, Clone)]
pub struct VelocityZmpController {
    /// The stabilizer.
    pub inner: LipVelocityZmp,
    /// Gain of the velocity servo, 1/s.
    pub k_servo: f64,
}

impl VelocityZmpController {
    /// With the settings `s` and servo gain `k_servo`.
    ///
    /// # Errors
    /// Invalid settings (including the ISS gain conditions of 5.4.2).
    pub fn new(s: LipVelocityZmpSettings, k_servo: f64) -> Result<Self, Error> {
        Ok(Self {
            inner: LipVelocityZmp::new(s)?,
            k_servo,
        })
    }
}

impl ReducedController for VelocityZmpController {
    fn name(&self) -> String {
        "velocity-zmp (5.26)".to_owned()
    }

    fn step(&mut self, o: &ReducedObservation, cmd: &mut ReducedCommand) -> Result<(), Error> {
        let out = self.inner.step(&LipVelocityZmpInput {
            r_g_des: o.com_des,
            rdot_g_des: Vec2::zeros(),
            rddot_g_des: Vec2::zeros(),
            r_g: o.gcom(),
            r_p: o.cop,
        })?;
        let acc = (out.u - o.gcom_vel()) * self.k_servo;
        cmd.cop = o.gcom() - acc / (o.omega * o.omega);
        Ok(())
    }
}

adapter! {
    /// Best CoM-ZMP regulator (5.27)-(5.31), sagittal.
    BestComZmpController(BestComZmp, BestComZmpSettings), "best-com-zmp (5.27)",
    |reg, o, cmd| {
        let out = reg.step(o.com.x, o.com_vel.x, o.com_des.x)?;
        cmd.cop = Vec2::new(out.zmp, 0.0);
    }
}

adapter! {
    /// GRF-lag tracking stabilizer (5.32)-(5.34), sagittal, regulating to rest
    /// at `com_des` with the measured (lagged) CoP in its state.
    GrfLagController(GrfLagStabilizer, GrfLagSettings), "grf-lag (5.34)",
    |lag, o, cmd| {
        let out = lag.step(&GrfLagInput {
            x_g: o.com.x,
            xdot_g: o.com_vel.x,
            x_p: o.cop.x,
            x_g_des: o.com_des.x,
            xdot_g_des: 0.0,
            x_p_des: o.com_des.x,
            xdot_p_des: 0.0,
        })?;
        cmd.cop = Vec2::new(out.u, 0.0);
    }
}

adapter! {
    /// TPCC (5.35)-(5.44): the desired ZMP `r_p_ref + Delta r_p` of the IP
    /// control is commanded directly (an ideal ZMP tracker stands in for the
    /// ZMP compensation of a position-controlled robot, whose CoM deviation
    /// (5.42)/(5.44) the stabilizer still computes). Its settings must
    /// satisfy `K > g`, `T_D > 0` (5.38).
    TpccController(Tpcc, TpccSettings), "tpcc (5.39)",
    |tpcc, o, cmd| {
        let out = tpcc.step(&TpccInput {
            r_g: o.gcom(),
            r_p: o.cop,
            r_p_ref: o.com_des,
        })?;
        cmd.cop = out.zmp_des;
    },
    reset |tpcc| {
        tpcc.reset();
    }
}

adapter! {
    /// ICP stabilizer (5.52), sagittal, with the BoS limiter.
    Icp1dController(Icp1d, Icp1dSettings), "icp (5.52)",
    |icp, o, cmd| {
        let out = icp.step(o.xcom().x, o.com_des.x)?;
        cmd.cop = Vec2::new(out.x_p_ref, 0.0);
    }
}

adapter! {
    /// ICP stabilizer in 2D (5.57) with the projection onto the BoS polygon.
    Icp2dController(Icp2d, Icp2dSettings), "icp-2d (5.57)",
    |icp, o, cmd| {
        let out = icp.step(&o.xcom(), &o.com_des)?;
        cmd.cop = out.r_p_ref;
    }
}

adapter! {
    /// LRWP/CMP stabilizer (5.58)-(5.62), sagittal: CoP plus centroidal moment.
    Lrwp1dController(Lrwp1d, Lrwp1dSettings), "lrwp-icp (5.61)",
    |lrwp, o, cmd| {
        let out = lrwp.step(o.xcom().x, o.com_des.x)?;
        cmd.cop = Vec2::new(out.x_p_ref, 0.0);
        // The sagittal m_c of (5.60) is the moment about +y.
        cmd.moment = Vec2::new(0.0, out.m_c_ref);
    }
}

adapter! {
    /// LRWP/CMP stabilizer in 2D: CoP in the BoS plus `(m_x, m_y)`.
    Lrwp2dController(Lrwp2d, Lrwp2dSettings), "lrwp-icp-2d (5.61)",
    |lrwp, o, cmd| {
        let out = lrwp.step(&o.xcom(), &o.com_des)?;
        cmd.cop = out.r_p_ref;
        cmd.moment = out.m_t_ref;
    }
}

adapter! {
    /// DCM stabilizer (5.76)-(5.79) on the 3D point mass: the reference force
    /// `f_C^ref` is realized without centroidal moment, so its line of action
    /// through the CoM gives the CoP `r_p = r_g - z_g f_xy / f_z`, and `f_z`
    /// drives the vertical dynamics. Desired DCM: at rest above `com_des` at
    /// the nominal height.
    DcmController(Dcm, DcmSettings), "dcm (5.79)",
    |dcm, o, cmd| {
        let des = Vec3::new(o.com_des.x, o.com_des.y, dcm.settings().z_vrp);
        let out = dcm.step(&o.com, &o.com_vel, &des, &Vec3::zeros())?;
        let f = out.f_c_ref;
        if f.z <= 0.0 {
            return Err(Error::Infeasible { name: "f_z" });
        }
        cmd.cop = o.gcom() - Vec2::new(f.x, f.y) * (o.com.z / f.z);
        cmd.vertical_force = Some(f.z);
    }
}

/// MOA-constrained regulator (5.80)-(5.81): the horizontal ZMP
/// `u_k = -K x_k` projected onto the BoS, `O_inf` membership counted, and
/// the vertical force law (5.80) holding the nominal height (on the 3D
/// point mass). The regulator's own sampling time should equal the
/// control period.
#[derive(Debug, Clone)]
pub struct MoaController<const R: usize> {
    /// The regulator.
    pub inner: MoaRegulator<R>,
    /// The vertical law (5.80).
    pub vertical: VerticalForceLaw,
    /// Ticks at which the state was outside `O_inf`.
    pub inadmissible_ticks: usize,
}

impl<const R: usize> MoaController<R> {
    /// With the settings `s` (the MOA set is built here) and `v`.
    ///
    /// # Errors
    /// Invalid settings or a failed MOA construction.
    pub fn new(s: &MoaRegulatorSettings, v: &VerticalForceSettings) -> Result<Self, Error> {
        Ok(Self {
            inner: MoaRegulator::new(s)?,
            vertical: VerticalForceLaw::new(v)?,
            inadmissible_ticks: 0,
        })
    }
}

impl<const R: usize> ReducedController for MoaController<R> {
    fn name(&self) -> String {
        "moa-regulator (5.81)".to_owned()
    }

    fn reset(&mut self) {
        self.inadmissible_ticks = 0;
    }

    fn step(&mut self, o: &ReducedObservation, cmd: &mut ReducedCommand) -> Result<(), Error> {
        let x = Vector4::new(
            o.com.x - o.com_des.x,
            o.com_vel.x,
            o.com.y - o.com_des.y,
            o.com_vel.y,
        );
        let out = self.inner.step(&x)?;
        if !out.admissible {
            self.inadmissible_ticks += 1;
        }
        cmd.cop = o.com_des + out.zmp_limited;
        let f = self.vertical.force(o.com.z, o.com_vel.z, o.z_g, 0.0, 0.0)?;
        cmd.vertical_force = Some(f.force);
        Ok(())
    }
}
