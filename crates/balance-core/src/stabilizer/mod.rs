//! Reduced-model stabilizers (sections 5.4-5.8).
//!
//! Each stabilizer is a small struct built from validated settings
//! (`new(settings) -> Result<Self>`) with an allocation-free, panic-free
//! `step` that returns its output (a CoP/ZMP reference, a CoM velocity
//! reference, or a force) by value, after the limiter or projection onto
//! the BoS that the chapter prescribes.

pub mod ankle_pd;
pub mod best_com_zmp;
pub mod cmp;
pub mod crb;
pub mod dcm;
pub mod grf_lag;
pub mod icp;
pub mod moa_regulator;
#[cfg(test)]
mod test_support;
pub mod tpcc;
pub mod velocity_zmp;
pub mod zmp_manipulation;

pub use ankle_pd::{AnklePd, AnklePdOutput, AnklePdSettings};
pub use best_com_zmp::{BestComZmp, BestComZmpOutput, BestComZmpSettings, PhaseLine};
pub use cmp::{
    CmpMomentum, CmpMomentumOutput, CmpMomentumSettings, Lrwp1d, Lrwp1dOutput, Lrwp1dSettings,
    Lrwp2d, Lrwp2dOutput, Lrwp2dSettings,
};
pub use dcm::{Dcm, DcmOutput, DcmSettings};
pub use grf_lag::{GrfLagFilter, GrfLagInput, GrfLagOutput, GrfLagSettings, GrfLagStabilizer};
pub use icp::{
    Icp1d, Icp1dOutput, Icp1dSettings, Icp2d, Icp2dOutput, Icp2dSettings, LagEigenvalues,
};
pub use moa_regulator::{
    MoaRegulator, MoaRegulatorOutput, MoaRegulatorSettings, VerticalForceLaw, VerticalForceOutput,
    VerticalForceSettings,
};
pub use tpcc::{Tpcc, TpccForm, TpccInput, TpccOutput, TpccSettings};
pub use velocity_zmp::{
    LipVelocityZmp, LipVelocityZmpInput, LipVelocityZmpOutput, LipVelocityZmpSettings,
    ZmpPlannerManipulator, ZmpPlannerManipulatorInput, ZmpPlannerManipulatorOutput,
    ZmpPlannerManipulatorSettings,
};
pub use zmp_manipulation::{ZmpManipulation, ZmpManipulationSettings, ZmpOutput};
