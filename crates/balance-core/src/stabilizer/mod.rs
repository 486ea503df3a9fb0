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

use crate::error::positive;
use crate::math::float::sqrt;
use crate::{Error, Result};

/// The sagittal BoS `[bos_min, bos_max]` (m) of the ZMP-based stabilizers'
/// settings (ankle PD, ZMP manipulation, best CoM-ZMP): finite ends and
/// `bos_min < bos_max`.
fn bos_interval(bos_min: f64, bos_max: f64) -> Result<()> {
    crate::error::ordered(
        ("bos_min", bos_min),
        ("bos_max", bos_max),
        ("bos_min", "must be < bos_max"),
    )
}

/// `M g` (N) for a mass `M` (kg) and gravity `g` (m/s^2), both finite and
/// `> 0`, with a finite product.
fn weight(mass: f64, g: f64) -> Result<f64> {
    positive("mass", mass)?;
    positive("g", g)?;
    let mg = mass * g;
    if mg.is_finite() {
        Ok(mg)
    } else {
        Err(Error::InvalidSetting {
            name: "mass",
            reason: "M g must be finite",
        })
    }
}

/// What the stabilizers built on the LIP/VRP dynamics of a point mass
/// precompute from its height `z` (m), mass `M` and gravity `g`: the DCM
/// stabilizer (5.76)-(5.79), the CMP momentum-rate stabilizer
/// (5.101)-(5.102) and the CRB trajectory tracking (5.103)-(5.108).
#[derive(Debug, Clone, Copy, PartialEq)]
struct LipConstants {
    /// `omega = sqrt(g/z)` (5.15), (5.70), 1/s.
    omega: f64,
    /// `1/omega`, s.
    inv_omega: f64,
    /// `M omega^2`, N/m.
    m_w2: f64,
    /// `M g`, N.
    m_g: f64,
}

impl LipConstants {
    /// Validates `z` (named `height` in the errors), `M` and `g` (finite,
    /// `> 0`) and that the constants are finite.
    fn new(height: &'static str, z: f64, mass: f64, g: f64) -> Result<Self> {
        positive(height, z)?;
        let m_g = weight(mass, g)?;
        let omega = sqrt(g / z);
        let m_w2 = mass * omega * omega;
        if !(omega.is_finite() && omega > 0.0 && m_w2.is_finite()) {
            return Err(Error::InvalidSetting {
                name: height,
                reason: "omega = sqrt(g/z) and M omega^2 must be finite and > 0",
            });
        }
        Ok(Self {
            omega,
            inv_omega: 1.0 / omega,
            m_w2,
            m_g,
        })
    }
}
