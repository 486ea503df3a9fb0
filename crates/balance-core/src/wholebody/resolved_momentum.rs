//! Resolved momentum control (section 5.8.2), at the velocity level: the
//! spatial momentum written through the base twist, the free joints and
//! the foot twists (5.85), solved for the base twist and the free joints
//! with some momentum components relaxed (5.86), and the legs' inverse
//! kinematics (5.87).
//!
//! # The equations as computed
//!
//! With the centroidal momentum matrix `A_G` ([`crate::model::centroidal_momentum_matrix`],
//! `[linear; angular]` momentum about the CoM, world axes) split into the
//! columns of the base (`A_B`, Pinocchio's `v[..6]`: base-frame twist), of
//! the free joints (`A_free`: every joint not on a leg) and of each leg `j`
//! (`A_j`), and the foot Jacobian `J_Fj = [J_Fj,B, J_Fj,leg]` (world-aligned
//! twist at the sole frame):
//!
//! - (5.87): `theta_dot_Fj = J_Fj,leg^-1 (V_Fj - J_Fj,B V_B)` (6-DoF legs);
//! - (5.85): `L_C = T_B [V_B; theta_dot_free] + sum_j T_j V_Fj` with
//!   `T_B = [A_B - sum_j A_j J_Fj,leg^-1 J_Fj,B, A_free]` and `T_j = A_j
//!   J_Fj,leg^-1`;
//! - (5.86): `[V_B; theta_dot_free] = Tbar_B^+ S (L_C^ref - sum_j T_j
//!   V_Fj^ref) + (E - Tbar_B^+ Tbar_B) [V_B^ref; theta_dot_free^ref]`,
//!   `Tbar_B = S T_B`, `S` the rows of the controlled components
//!   ([`ResolvedMomentumSettings::controlled`]).
//!
//! The base reference acts only in the null space of `Tbar_B`: with every
//! component controlled, a base twist that would change the momentum is not
//! followed, the flaw 5.8.2 and 5.8.3 point out (RAM/V has no such limit).
//! Relaxing components (the selective approach of [69]) frees them.

use super::nullspace::{PinvSettings, Pseudoinverse};
use crate::error::finite_slice;
use crate::math::spatial::SpatialVector;
use crate::model::{
    Data, JointType, Model, ReferenceFrame, centroidal_momentum_matrix, frame_jacobian,
};
use crate::{Error, Result};
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector, Matrix6};

/// Settings of [`ResolvedMomentum`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResolvedMomentumSettings {
    /// The controlled components of `[P; L]` (linear momentum x, y, z, then
    /// angular momentum about the CoM x, y, z): the rows of `S` in (5.86).
    /// Default all six (the original law); e.g. `[true, true, true, true,
    /// true, false]` relaxes the vertical angular momentum.
    pub controlled: [bool; 6],
    /// The pseudoinverses of `Tbar_B` and of the legs.
    pub pinv: PinvSettings,
}

impl Default for ResolvedMomentumSettings {
    fn default() -> Self {
        Self {
            controlled: [true; 6],
            pinv: PinvSettings::default(),
        }
    }
}

/// Resolved momentum control (5.85)-(5.87) for a floating-base model with
/// 6-DoF legs ending at the given foot frames; buffers allocated at
/// construction.
#[derive(Clone, Debug)]
pub struct ResolvedMomentum {
    feet: Vec<usize>,
    /// `v` indices of each leg (6 per foot).
    legs: Vec<[usize; 6]>,
    /// `v` indices of the free joints.
    free: Vec<usize>,
    rows: Vec<usize>,
    leg_inv: Pseudoinverse,
    /// Per leg: `A_j J_Fj,leg^-1` (`T_j`) and `J_Fj,leg^-1 J_Fj,B`.
    t_feet: Vec<Matrix6<f64>>,
    k_base: Vec<Matrix6<f64>>,
    k_leg: Vec<Matrix6<f64>>,
    j_leg: DMatrix<f64>,
    t_b: DMatrix<f64>,
    tbar: DMatrix<f64>,
    pinv: Pseudoinverse,
    rhs: DVector<f64>,
    y: DVector<f64>,
    y_ref: DVector<f64>,
    v: DVector<f64>,
}

impl ResolvedMomentum {
    /// A controller for `model` (floating base) with one 6-DoF leg per frame
    /// of `feet` (the joints between the base and each foot). Errors: no
    /// floating base, an unknown frame, a leg without exactly six 1-DoF
    /// joints, legs that share joints, no controlled component.
    pub fn new(model: &Model, feet: &[usize], settings: ResolvedMomentumSettings) -> Result<Self> {
        if !model.has_floating_base() {
            return Err(Error::InvalidSetting {
                name: "model",
                reason: "resolved momentum needs a floating base",
            });
        }
        let mut legs = Vec::with_capacity(feet.len());
        for &f in feet {
            legs.push(leg_columns(model, f)?);
        }
        let mut on_leg = alloc::vec![false; model.nv];
        for leg in &legs {
            for &c in leg {
                if let Some(b) = on_leg.get_mut(c) {
                    if *b {
                        return Err(Error::InvalidSetting {
                            name: "feet",
                            reason: "two feet share a leg joint",
                        });
                    }
                    *b = true;
                }
            }
        }
        let free: Vec<usize> = (6..model.nv)
            .filter(|&c| !on_leg.get(c).copied().unwrap_or(true))
            .collect();
        let rows: Vec<usize> = (0..6)
            .filter(|&r| settings.controlled.get(r) == Some(&true))
            .collect();
        if rows.is_empty() {
            return Err(Error::InvalidSetting {
                name: "controlled",
                reason: "at least one momentum component",
            });
        }
        let nb = 6 + free.len();
        let n_feet = feet.len();
        Ok(Self {
            feet: feet.to_vec(),
            legs,
            leg_inv: Pseudoinverse::new(6, 6, settings.pinv)?,
            t_feet: alloc::vec![Matrix6::zeros(); n_feet],
            k_base: alloc::vec![Matrix6::zeros(); n_feet],
            k_leg: alloc::vec![Matrix6::zeros(); n_feet],
            j_leg: DMatrix::zeros(6, 6),
            t_b: DMatrix::zeros(6, nb),
            tbar: DMatrix::zeros(rows.len(), nb),
            pinv: Pseudoinverse::new(rows.len(), nb, settings.pinv)?,
            rhs: DVector::zeros(rows.len()),
            y: DVector::zeros(nb),
            y_ref: DVector::zeros(nb),
            v: DVector::zeros(model.nv),
            rows,
            free,
        })
    }

    /// The `v` indices of the free joints (the order of `theta_dot_free` in
    /// [`Self::step`]'s reference).
    #[must_use]
    pub fn free_joints(&self) -> &[usize] {
        &self.free
    }

    /// The `v` indices of each leg's six joints.
    #[must_use]
    pub fn legs(&self) -> &[[usize; 6]] {
        &self.legs
    }

    /// One step at `q`: the momentum reference `momentum` (`[P; L]` about
    /// the CoM, world axes, (5.86)), one foot twist reference per foot
    /// (`[v; omega]`, world axes at the foot frame; zero for a stance foot)
    /// and the reference `[V_B; theta_dot_free]` (`6 +` [`Self::free_joints`]
    /// long, `V_B` in Pinocchio's base-frame convention) for the null-space
    /// term. Returns the generalized velocity `v` (`nv`). Allocation-free.
    /// Errors: sizes, non-finite input, `Singular` for a leg at a kinematic
    /// singularity.
    #[allow(clippy::indexing_slicing)] // indices below nv, 6, or the row counts of buffers allocated at construction
    pub fn step(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        momentum: &SpatialVector,
        foot_twists: &[SpatialVector],
        base_reference: &[f64],
    ) -> Result<&[f64]> {
        finite_slice("q", q, model.nq)?;
        if model.nv != self.v.len() {
            return Err(Error::DimensionMismatch {
                name: "model nv",
                expected: self.v.len(),
                got: model.nv,
            });
        }
        if foot_twists.len() != self.feet.len() {
            return Err(Error::DimensionMismatch {
                name: "foot_twists",
                expected: self.feet.len(),
                got: foot_twists.len(),
            });
        }
        crate::error::finite_vec("momentum", momentum)?;
        for t in foot_twists {
            crate::error::finite_vec("foot_twists", t)?;
        }
        finite_slice("base_reference", base_reference, self.y_ref.len())?;
        // T_B starts as [A_B, A_free]; the legs' columns A_j go to t_feet.
        let a = centroidal_momentum_matrix(model, data, q)?;
        for r in 0..6 {
            for c in 0..6 {
                self.t_b[(r, c)] = a[(r, c)];
            }
            for (k, &c) in self.free.iter().enumerate() {
                self.t_b[(r, 6 + k)] = a[(r, c)];
            }
        }
        for (t, leg) in self.t_feet.iter_mut().zip(&self.legs) {
            *t = Matrix6::from_fn(|r, c| a[(r, leg[c])]);
        }
        let mut rest = *momentum;
        for (j, (&foot, leg)) in self.feet.iter().zip(&self.legs).enumerate() {
            let jf = frame_jacobian(model, data, q, foot, ReferenceFrame::LocalWorldAligned)?;
            let j_base = Matrix6::from_fn(|r, c| jf[(r, c)]);
            for r in 0..6 {
                for c in 0..6 {
                    self.j_leg[(r, c)] = jf[(r, leg[c])];
                }
            }
            // (5.87): J_leg^-1.
            self.leg_inv.compute(&self.j_leg)?;
            if self.leg_inv.rank() < 6 {
                return Err(Error::Singular {
                    name: "leg Jacobian (5.87)",
                });
            }
            let inv = Matrix6::from_fn(|r, c| self.leg_inv.pinv()[(r, c)]);
            let t_j = self.t_feet[j] * inv;
            // (5.85): T_B's base columns lose A_j J_leg^-1 J_B; T_j V_Fj
            // leaves the reference.
            let corr = t_j * j_base;
            for r in 0..6 {
                for c in 0..6 {
                    self.t_b[(r, c)] -= corr[(r, c)];
                }
            }
            rest -= t_j * foot_twists[j];
            self.t_feet[j] = t_j;
            self.k_leg[j] = inv;
            self.k_base[j] = inv * j_base;
        }
        // (5.86) on the controlled rows.
        for (i, &r) in self.rows.iter().enumerate() {
            self.rhs[i] = rest[r];
            for c in 0..self.t_b.ncols() {
                self.tbar[(i, c)] = self.t_b[(r, c)];
            }
        }
        self.pinv.compute(&self.tbar)?;
        self.y_ref.copy_from_slice(base_reference);
        self.y.gemv(1.0, self.pinv.pinv(), &self.rhs, 0.0);
        self.y
            .gemv(1.0, self.pinv.null_projector(), &self.y_ref, 1.0);
        self.v.fill(0.0);
        let v_b = SpatialVector::from_fn(|r, _| self.y[r]);
        self.v.fixed_rows_mut::<6>(0).copy_from(&v_b);
        for (k, &c) in self.free.iter().enumerate() {
            self.v[c] = self.y[6 + k];
        }
        // (5.87) for each leg.
        for (j, leg) in self.legs.iter().enumerate() {
            let theta = self.k_leg[j] * foot_twists[j] - self.k_base[j] * v_b;
            for (c, &col) in leg.iter().enumerate() {
                self.v[col] = theta[c];
            }
        }
        Ok(self.v.as_slice())
    }

    /// `T_B` (`6 x (6 + free)`) of the last [`Self::step`], (5.85).
    #[must_use]
    pub fn momentum_map(&self) -> &DMatrix<f64> {
        &self.t_b
    }
}

/// The `v` indices of the six 1-DoF joints between the base and frame
/// `foot`, base side first.
fn leg_columns(model: &Model, foot: usize) -> Result<[usize; 6]> {
    let frame = model.frames.get(foot).ok_or(Error::InvalidSetting {
        name: "feet",
        reason: "a frame index below the model's number of frames",
    })?;
    let mut cols = [0usize; 6];
    let mut n = 0;
    let mut j = frame.parent_joint;
    while let Some(joint) = model.joints.get(j) {
        match joint.kind {
            JointType::FreeFlyer | JointType::Universe => break,
            _ => {
                if n == 6 {
                    n += 1;
                    break;
                }
                if let Some(c) = cols.get_mut(n) {
                    *c = joint.idx_v;
                }
                n += 1;
            }
        }
        j = joint.parent;
    }
    if n != 6 {
        return Err(Error::InvalidSetting {
            name: "feet",
            reason: "each foot needs a leg of exactly six 1-DoF joints below the base (5.87)",
        });
    }
    cols.reverse();
    Ok(cols)
}
