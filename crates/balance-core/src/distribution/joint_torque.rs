//! Joint-torque-based contact wrench optimization (section 5.10.6,
//! (5.129)-(5.134)), on the dynamics [`Model`], behind `alloc`.
//!
//! # What is solved
//!
//! (5.129) is the general solution of the contact-free projection of the
//! equation of motion `M qdd + h = S^T tau + J_c^T F`:
//! `V_r^T (M qdd + h - S^T tau) = 0` with `V_r` a basis of the null space of
//! `J_c` (`V_r^T J_c^T = 0`), i.e. every `tau` such that the residual
//! `tau^c = M qdd + h - S^T tau` lies in the range of `J_c^T`. Among those,
//! (5.129) with `W`, `tau_a` of (5.131)-(5.132) picks the minimizer of
//! (5.130): `1/2 ||tau||^2_{W_JT} + 1/2 ||F||^2_{W_CW} + b_JT^T tau +
//! b_CW^T tau^c`.
//!
//! # Reading of the chapter
//!
//! - `W_CW` in (5.133)-(5.134) weighs the contact wrenches `F` (its size is
//!   that of `J_c W_kappa J_c^T`, `6 NC x 6 NC`), while (5.131) writes
//!   `S W_CW S^T`, which needs a weight on the generalized contact force
//!   `tau^c` (`nv x nv`). The consistent reading (Righetti et al. \[126\]) is
//!   `W_c = P^T W_CW P` with `F = P tau^c`, `P = (J_c^T)^+`.
//! - With the chapter's choice `W_JT = 0`, `W = S W_c S^T` has rank at most
//!   `6 NC < n` (HOAP-2: 12 < 25), so `W^-1` and `W^-1/2` in (5.129) do not
//!   exist. The minimizer is still unique (the cost is positive definite on
//!   the feasible set). We therefore compute the same minimizer in the
//!   wrench parametrization of the feasible set: `tau = u_theta -
//!   J_ctheta^T F` with the base rows `J_cb^T F = u_b` (`u = M qdd + h`),
//!   a KKT system of size `m + 6` (`m` constraint rows). Whenever `W` is
//!   positive definite this equals (5.129) exactly (the integration test
//!   checks it against a literal SVD evaluation of (5.129)).
//! - The tracking variant: `c_CW = 1/2 ||F - F^ref||^2_{W_t}` is the
//!   linear term `b_CW` with `J_c b_CW = -W_t F^ref`, as in the chapter.
//! - The 1/2 factors of the quadratic terms are implied by (5.132).
//!
//! Conventions: Pinocchio `q`, `v` ([`crate::model`]); joint
//! torques `nv - 6` long; contact wrenches on the robot in world axes,
//! moments about each contact origin; point contacts carry forces only).
//!
//! Indexing: every index is below `nv` of the model the buffers were sized
//! for, or below `6 NC + 6` (constraint rows come from
//! [`ContactJacobians::constraint_rows`]); inputs are checked on entry.

use crate::contact::{ContactAxes, ContactJacobians, ContactSet, Wrench};
use crate::error::finite_slice;
use crate::math::dense::{
    cholesky_in_place, cholesky_solve, cholesky_solve_column, lower_solve_column,
};
use crate::model::{Data, Model, crba, rnea};
use crate::{Error, Result};
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector, Matrix3};

/// The contact-wrench weight `W_CW` of (5.130).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactWeight {
    /// (5.134): per contact `R_F^T W_F R_F` with `W_F = diag(alpha)` in the
    /// contact frame (see [`JointTorqueWeights::contact`]).
    Diagonal,
    /// (5.133) with `W_kappa = M^-1`: `W_CW = J_c M^-1 J_c^T` (Gauss'
    /// principle of least constraint, the dynamically consistent choice).
    Gauss,
}

/// Per-call parameters of [`JointTorqueWd::solve`] ((5.130)-(5.134)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointTorqueWeights<const NC: usize> {
    /// Which `W_CW` to use.
    pub kind: ContactWeight,
    /// `W_Fj` of (5.134) per slot: `(alpha_fx, alpha_fy, alpha_fz, alpha_mx,
    /// alpha_my, alpha_mz)` in the contact frame (the chapter fixes
    /// `alpha_fz = 1`; any positive value is accepted). Point contacts use
    /// the force entries only. Must be `> 0`.
    pub contact: [Wrench; NC],
    /// Optional reference contact wrenches `(F^c)^ref` (world axes, moments
    /// about the contact origins): the tracking variant at the end of 5.10.6,
    /// `W_t = W_CW`, `J_c b_CW = -W_t F^ref`.
    pub reference: Option<[Wrench; NC]>,
}

impl<const NC: usize> Default for JointTorqueWeights<NC> {
    /// (5.134) with all weights 1, no reference.
    fn default() -> Self {
        Self {
            kind: ContactWeight::Diagonal,
            contact: [Wrench::repeat(1.0); NC],
            reference: None,
        }
    }
}

/// Output of [`JointTorqueWd::solve`]; the torque is read with
/// [`JointTorqueWd::torque`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointTorqueOutput<const NC: usize> {
    /// The optimal contact wrenches implied by the torque (world axes, N and
    /// N m about each contact origin; zero for inactive slots).
    pub wrenches: [Wrench; NC],
    /// The contact wrenches recovered from the torque alone, by least
    /// squares on the full dynamics `J_c^T F = M qdd + h - S^T tau`.
    pub recovered: [Wrench; NC],
    /// `|| tau^c - J_c^T F_recovered ||` (N, N m): the part of
    /// `M qdd + h - S^T tau` outside the range of `J_c^T`, i.e.
    /// `|| V_r^T (M qdd + h - S^T tau) ||` for an orthonormal `V_r`. Zero up
    /// to rounding: the torque satisfies the dynamics with some wrench.
    pub dynamics_residual: f64,
}

/// Workspace of the joint-torque-based contact wrench optimization (5.129)
/// for `model` (floating base) and up to `NC` contacts; every buffer is
/// allocated in [`JointTorqueWd::new`], nothing per call.
#[derive(Debug, Clone)]
pub struct JointTorqueWd<const NC: usize> {
    nj: usize,
    jac: ContactJacobians<NC>,
    rows: Vec<usize>,
    w_jt: DVector<f64>,
    b_jt: DVector<f64>,
    u: DVector<f64>,
    tau: DVector<f64>,
    resid: DVector<f64>,
    h: DMatrix<f64>,
    hjb: DMatrix<f64>,
    schur: DMatrix<f64>,
    mchol: DMatrix<f64>,
    mjt: DMatrix<f64>,
    rhs: DVector<f64>,
    f: DVector<f64>,
    lam: DVector<f64>,
}

impl<const NC: usize> JointTorqueWd<NC> {
    /// Allocates for `model` (floating base, free flyer first) with slot `k`
    /// attached to model frame `frames[k]`. `W_JT = 0`, `b_JT = 0` (the
    /// chapter's contact-wrench minimization); change them with
    /// [`Self::set_joint_torque_weights`] / [`Self::set_joint_torque_linear`].
    pub fn new(model: &Model, frames: [usize; NC]) -> Result<Self> {
        if !model.has_floating_base() || model.nv < 6 {
            return Err(Error::InvalidSetting {
                name: "model",
                reason: "the joint-torque-based WD needs a floating base (free flyer)",
            });
        }
        let nv = model.nv;
        let nj = nv - 6;
        let c = 6 * NC;
        Ok(Self {
            nj,
            jac: ContactJacobians::new(model, frames, ContactAxes::World)?,
            rows: vec![0; c],
            w_jt: DVector::zeros(nj),
            b_jt: DVector::zeros(nj),
            u: DVector::zeros(nv),
            tau: DVector::zeros(nj),
            resid: DVector::zeros(nv),
            h: DMatrix::zeros(c, c),
            hjb: DMatrix::zeros(c, 6),
            schur: DMatrix::zeros(6, 6),
            mchol: DMatrix::zeros(nv, nv),
            mjt: DMatrix::zeros(nv, c),
            rhs: DVector::zeros(c),
            f: DVector::zeros(c),
            lam: DVector::zeros(6),
        })
    }

    /// Sets the diagonal of `W_JT` of (5.130)/(5.131) (`nv - 6`, `>= 0`,
    /// 1/(N m)^2 relative to the contact weights).
    pub fn set_joint_torque_weights(&mut self, w: &[f64]) -> Result<()> {
        finite_slice("w_jt", w, self.nj)?;
        if w.iter().any(|x| *x < 0.0) {
            return Err(Error::InvalidSetting {
                name: "w_jt",
                reason: "joint-torque weights must be >= 0",
            });
        }
        self.w_jt.as_mut_slice().copy_from_slice(w);
        Ok(())
    }

    /// Sets the linear joint-torque term `b_JT` of (5.130)/(5.132) (`nv - 6`).
    pub fn set_joint_torque_linear(&mut self, b: &[f64]) -> Result<()> {
        finite_slice("b_jt", b, self.nj)?;
        self.b_jt.as_mut_slice().copy_from_slice(b);
        Ok(())
    }

    /// The joint torque `tau` (5.129) of the last [`Self::solve`]
    /// (`nv - 6`, N m, `v[6..]` order).
    #[must_use]
    pub fn torque(&self) -> &[f64] {
        self.tau.as_slice()
    }

    /// The contact Jacobians of the last [`Self::solve`] (also to set the
    /// contact poses from the kinematics:
    /// [`ContactJacobians::poses_from_kinematics`]).
    #[must_use]
    pub fn jacobians(&self) -> &ContactJacobians<NC> {
        &self.jac
    }

    /// Solves (5.129)-(5.134) at `(q, v)` for the generalized acceleration
    /// `qdd` (`nv`, Pinocchio convention; it should satisfy the contact
    /// constraints `J_c qdd + J_c_dot v = 0` for the wrenches to be physical)
    /// and the active contacts of `set`. Allocation-free.
    ///
    /// Errors: sizes, `Error::NonFinite` for non-finite inputs or weights,
    /// `Error::InvalidSetting` for non-positive contact weights,
    /// `Error::Singular` if the active contacts cannot balance the base rows
    /// (fewer than six independent constraint rows, e.g. no contact).
    #[allow(clippy::too_many_arguments)]
    #[allow(clippy::indexing_slicing)] // indices below `nv` or `6 NC` (rows from `constraint_rows`) of buffers allocated at construction
    pub fn solve(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        qdd: &[f64],
        set: &ContactSet<NC>,
        weights: &JointTorqueWeights<NC>,
    ) -> Result<JointTorqueOutput<NC>> {
        let nv = self.nj + 6;
        if model.nv != nv {
            return Err(Error::DimensionMismatch {
                name: "model",
                expected: nv,
                got: model.nv,
            });
        }
        finite_slice("v", v, nv)?;
        finite_slice("qdd", qdd, nv)?;
        finite_slice("q", q, model.nq)?;
        for w in &weights.contact {
            crate::error::finite_vec("weights.contact", w)?;
            if w.iter().any(|x| *x <= 0.0) {
                return Err(Error::InvalidSetting {
                    name: "weights.contact",
                    reason: "contact weights alpha must be > 0",
                });
            }
        }
        if let Some(r) = &weights.reference {
            for w in r {
                crate::error::finite_vec("weights.reference", w)?;
            }
        }
        self.jac.update(model, data, q, set)?;
        let m = self.jac.constraint_rows(&mut self.rows);
        // u = M qdd + h.
        let full = rnea(model, data, q, v, qdd)?;
        self.u.copy_from(full);
        if !self.u.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite { name: "M qdd + h" });
        }
        let j = self.jac.stack();
        // H = W_CW (+ J_theta W_JT J_theta^T), on the active rows.
        self.h.fill(0.0);
        match weights.kind {
            ContactWeight::Diagonal => {
                diagonal_weight(&mut self.h, &self.rows[..m], set, weights);
            }
            ContactWeight::Gauss => {
                let mm = crba(model, data, q)?;
                self.mchol.copy_from(mm);
                cholesky_in_place(&mut self.mchol, nv, "M")?;
                for a in 0..m {
                    for c in 0..nv {
                        self.mjt[(c, a)] = j[(self.rows[a], c)];
                    }
                    lower_solve_column(&self.mchol, nv, &mut self.mjt, a)?;
                }
                for a in 0..m {
                    for b in 0..=a {
                        let mut s = 0.0;
                        for c in 0..nv {
                            s += self.mjt[(c, a)] * self.mjt[(c, b)];
                        }
                        self.h[(a, b)] = s;
                        self.h[(b, a)] = s;
                    }
                }
            }
        }
        // Linear term on F: b_F = J_c b_CW = -W_t F^ref.
        self.rhs.fill(0.0);
        if let Some(r) = &weights.reference {
            for a in 0..m {
                let mut s = 0.0;
                for b in 0..m {
                    let rb = self.rows[b];
                    s += self.h[(a, b)] * r[rb / 6][rb % 6];
                }
                // rhs = -g, g = b_F - J_theta (W_JT u_theta + b_JT).
                self.rhs[a] = s;
            }
        }
        for a in 0..m {
            let ra = self.rows[a];
            let mut s = 0.0;
            for k in 0..self.nj {
                s += j[(ra, 6 + k)] * (self.w_jt[k] * self.u[6 + k] + self.b_jt[k]);
            }
            self.rhs[a] += s;
            for b in 0..=a {
                let rb = self.rows[b];
                let mut t = 0.0;
                for k in 0..self.nj {
                    t += j[(ra, 6 + k)] * self.w_jt[k] * j[(rb, 6 + k)];
                }
                self.h[(a, b)] += t;
                if b != a {
                    self.h[(b, a)] += t;
                }
            }
        }
        // KKT: H f + J_b lam = -g, J_b^T f = u_b. Schur complement on lam.
        cholesky_in_place(&mut self.h, m, "W_CW")?;
        for c in 0..6 {
            for a in 0..m {
                self.hjb[(a, c)] = j[(self.rows[a], c)];
            }
            cholesky_solve_column(&self.h, m, &mut self.hjb, c)?;
        }
        self.f.copy_from(&self.rhs);
        cholesky_solve(&self.h, m, self.f.as_mut_slice())?;
        for r in 0..6 {
            let mut s = -self.u[r];
            for a in 0..m {
                s += j[(self.rows[a], r)] * self.f[a];
            }
            self.lam[r] = s;
            for c in 0..6 {
                let mut t = 0.0;
                for a in 0..m {
                    t += j[(self.rows[a], r)] * self.hjb[(a, c)];
                }
                self.schur[(r, c)] = t;
            }
        }
        cholesky_in_place(&mut self.schur, 6, "J_cb^T W_CW^-1 J_cb")?;
        cholesky_solve(&self.schur, 6, self.lam.as_mut_slice())?;
        for a in 0..m {
            let mut s = 0.0;
            for c in 0..6 {
                s += self.hjb[(a, c)] * self.lam[c];
            }
            self.f[a] -= s;
        }
        // tau = u_theta - J_theta^T F.
        for k in 0..self.nj {
            let mut s = self.u[6 + k];
            for a in 0..m {
                s -= j[(self.rows[a], 6 + k)] * self.f[a];
            }
            self.tau[k] = s;
        }
        let mut wrenches = [Wrench::zeros(); NC];
        for a in 0..m {
            let ra = self.rows[a];
            wrenches[ra / 6][ra % 6] = self.f[a];
        }
        if !self.tau.iter().all(|x| x.is_finite()) {
            return Err(Error::Singular {
                name: "joint torque",
            });
        }
        let (recovered, dynamics_residual) = self.recover(m)?;
        Ok(JointTorqueOutput {
            wrenches,
            recovered,
            dynamics_residual,
        })
    }

    /// Least-squares wrenches from the torque: `J J^T F = J (u - S^T tau)`,
    /// and the norm of the part of `u - S^T tau` outside the range of `J^T`.
    #[allow(clippy::indexing_slicing)] // indices below `nv` or `6 NC` (rows from `constraint_rows`) of buffers allocated at construction
    fn recover(&mut self, m: usize) -> Result<([Wrench; NC], f64)> {
        let j = self.jac.stack();
        let nv = self.nj + 6;
        for c in 0..nv {
            self.resid[c] = if c < 6 {
                self.u[c]
            } else {
                self.u[c] - self.tau[c - 6]
            };
        }
        for a in 0..m {
            let ra = self.rows[a];
            let mut s = 0.0;
            for c in 0..nv {
                s += j[(ra, c)] * self.resid[c];
            }
            self.f[a] = s;
            for b in 0..=a {
                let rb = self.rows[b];
                let mut t = 0.0;
                for c in 0..nv {
                    t += j[(ra, c)] * j[(rb, c)];
                }
                self.h[(a, b)] = t;
            }
        }
        cholesky_in_place(&mut self.h, m, "J_c J_c^T")?;
        cholesky_solve(&self.h, m, self.f.as_mut_slice())?;
        let mut out = [Wrench::zeros(); NC];
        for a in 0..m {
            let ra = self.rows[a];
            out[ra / 6][ra % 6] = self.f[a];
        }
        let mut r2 = 0.0;
        for c in 0..nv {
            let mut s = self.resid[c];
            for a in 0..m {
                s -= j[(self.rows[a], c)] * self.f[a];
            }
            r2 += s * s;
        }
        Ok((out, crate::math::float::sqrt(r2)))
    }
}

/// (5.134): block `Blk(R) diag(alpha) Blk(R)^T` per active slot, on the
/// constraint rows `rows`.
#[allow(clippy::indexing_slicing)] // indices below `nv` or `6 NC` (rows from `constraint_rows`) of buffers allocated at construction
fn diagonal_weight<const NC: usize>(
    h: &mut DMatrix<f64>,
    rows: &[usize],
    set: &ContactSet<NC>,
    weights: &JointTorqueWeights<NC>,
) {
    for (a, &ra) in rows.iter().enumerate() {
        for (b, &rb) in rows.iter().enumerate() {
            let k = ra / 6;
            if rb / 6 != k || (ra % 6 < 3) != (rb % 6 < 3) {
                continue;
            }
            let (Some(c), Some(alpha)) = (set.get(k), weights.contact.get(k)) else {
                continue;
            };
            let rot: Matrix3<f64> = c.rotation;
            let off = if ra % 6 < 3 { 0 } else { 3 };
            let (i, l) = (ra % 6 - off, rb % 6 - off);
            let mut s = 0.0;
            for e in 0..3 {
                s += rot[(i, e)] * alpha[off + e] * rot[(l, e)];
            }
            h[(a, b)] = s;
        }
    }
}
