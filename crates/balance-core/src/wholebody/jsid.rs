//! Joint-space inverse dynamics (JSID, (5.110)/(5.111)) and the null-space
//! joint damping of (5.128).
//!
//! Indexing: all indices are below `nv` of the model the buffers were
//! allocated for, or below `6 NC`; inputs are checked on entry.

use crate::contact::{ContactAxes, ContactJacobians, ContactSet, Wrench};
use crate::error::finite_slice;
use crate::math::dense::{cholesky_in_place, cholesky_solve, cholesky_solve_column};
use crate::model::{Data, Model, crba, rnea};
use crate::{Error, Result};
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

pub(crate) fn check_floating(model: &Model) -> Result<usize> {
    if !model.has_floating_base() || model.nv < 6 {
        return Err(Error::InvalidSetting {
            name: "model",
            reason: "whole-body control needs a floating base (free flyer)",
        });
    }
    Ok(model.nv - 6)
}

/// Output of [`Jsid::compute`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JsidOutput {
    /// Base rows of `M a + h - J_c^T F` (`[N; N m]` in the base frame, at
    /// the base origin): zero iff the contact wrenches are consistent with
    /// the acceleration `a` (the spatial dynamics (5.109)); the joint torque
    /// is unique only then ((5.110) assumes the WD and FSD solutions).
    pub base_residual: Vector6<f64>,
}

/// JSID (5.111) in the base quasivelocity (Pinocchio's `v`):
/// `tau = [M a + C v]_theta + g_theta - J_cB^T F`, i.e. the joint rows of
/// `rnea(q, v, a) - J_c^T F`. The gravity term `g_theta` is the joint part of
/// the generalized gravity (the "distributed" compensation of 3.6.4); `J_cB`
/// the joint columns of the contact Jacobians at the contact origins (see
/// [`ContactJacobians`], world axes). (5.110) in the mixed quasivelocity is the same
/// torque expressed in other coordinates (there `g_theta = 0` and gravity
/// enters only through `J_cM^T F`); with consistent `(a, F)` both agree.
#[derive(Debug, Clone)]
pub struct Jsid<const NC: usize> {
    jac: ContactJacobians<NC>,
    jtf: DVector<f64>,
    tau: DVector<f64>,
}

impl<const NC: usize> Jsid<NC> {
    /// Allocates for `model` (floating base) with slot `k` attached to
    /// model frame `frames[k]`.
    pub fn new(model: &Model, frames: [usize; NC]) -> Result<Self> {
        let nj = check_floating(model)?;
        Ok(Self {
            jac: ContactJacobians::new(model, frames, ContactAxes::World)?,
            jtf: DVector::zeros(model.nv),
            tau: DVector::zeros(nj),
        })
    }

    /// Computes the joint torque (5.111) for the generalized acceleration
    /// `a` (length `nv`, Pinocchio convention) and the contact wrenches
    /// `wrenches` of the active slots of `set` (world axes, moments about
    /// each contact origin). Allocation-free; read it with [`Self::torque`].
    #[allow(clippy::too_many_arguments)]
    #[allow(clippy::indexing_slicing)] // indices below `nv` or `6 NC` of buffers allocated at construction; inputs checked on entry
    pub fn compute(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        set: &ContactSet<NC>,
        wrenches: &[Wrench; NC],
    ) -> Result<JsidOutput> {
        for w in wrenches {
            crate::error::finite_vec("wrenches", w)?;
        }
        self.jac.update(model, data, q, set)?;
        self.jac.transpose_mul(wrenches, self.jtf.as_mut_slice())?;
        let full = rnea(model, data, q, v, a)?;
        let mut base = Vector6::zeros();
        for r in 0..6 {
            base[r] = full[r] - self.jtf[r];
        }
        for (i, t) in self.tau.iter_mut().enumerate() {
            *t = full[6 + i] - self.jtf[6 + i];
        }
        Ok(JsidOutput {
            base_residual: base,
        })
    }

    /// The joint torque of the last [`Self::compute`] (`nv - 6`, N m).
    #[must_use]
    pub fn torque(&self) -> &[f64] {
        self.tau.as_slice()
    }

    /// The contact Jacobians of the last [`Self::compute`].
    #[must_use]
    pub fn jacobians(&self) -> &ContactJacobians<NC> {
        &self.jac
    }
}

/// Null-space joint damping of (5.128):
/// `tau_D = -N*(J_cM) M_thetaM K_thetaD theta_dot`.
///
/// # Reading of the chapter
///
/// The text says the term "is derived from the null space of the mixed
/// quasivelocity constraint Jacobian to ensure that there will be no
/// interference with the other two terms". We implement the coordinates in
/// which that holds exactly: the mixed quasivelocity that decouples the
/// spatial from the joint dynamics (the base moving with the CoM so that
/// joint motion carries no generalized base momentum). There
///
/// - `M_thetaM = Mbar = M_thth - M_thb M_bb^-1 M_bth` (the Schur
///   complement, `= (S M^-1 S^T)^-1`, independent of how the base velocity
///   is parametrized),
/// - `J_cM = J_cth - J_cb M_bb^-1 M_bth` (the constraint Jacobian in those
///   coordinates; `J_c M^-1 S^T = J_cM Mbar^-1`),
/// - `N*(J_cM) = E - J_cM^T (J_cM^{-Mbar})^T` with the inertia-weighted
///   inverse `J^{-Mbar} = Mbar^-1 J^T (J Mbar^-1 J^T)^-1` (the dynamically
///   consistent null-space projector of 2.8 / 4.x).
///
/// Hence `tau_D = -(Mbar u - J_cM^T (J_cM Mbar^-1 J_cM^T)^-1 J_cM u)` with
/// `u = K_thetaD theta_dot`, and the defining property
/// `J_c M^-1 S^T tau_D = 0` (rows of the active constraints: six per
/// plane contact, the three linear ones per point contact): the damping torque produces no acceleration
/// of the contact points (no change of the contact wrenches of a
/// constrained system), whatever the base parametrization.
#[derive(Debug, Clone)]
pub struct NullSpaceDamping<const NC: usize> {
    nj: usize,
    x: DMatrix<f64>,
    m_bar: DMatrix<f64>,
    l_bar: DMatrix<f64>,
    j_cm: DMatrix<f64>,
    z: DMatrix<f64>,
    g: DMatrix<f64>,
    u: DVector<f64>,
    y: DVector<f64>,
    tau: DVector<f64>,
    rows: Vec<usize>,
}

impl<const NC: usize> NullSpaceDamping<NC> {
    /// Allocates for `model` (floating base).
    pub fn new(model: &Model) -> Result<Self> {
        let nj = check_floating(model)?;
        let c = 6 * NC;
        Ok(Self {
            nj,
            x: DMatrix::zeros(6, nj),
            m_bar: DMatrix::zeros(nj, nj),
            l_bar: DMatrix::zeros(nj, nj),
            j_cm: DMatrix::zeros(c, nj),
            z: DMatrix::zeros(nj, c),
            g: DMatrix::zeros(c, c),
            u: DVector::zeros(nj),
            y: DVector::zeros(c),
            tau: DVector::zeros(nj),
            rows: vec![0; c],
        })
    }

    /// Computes `tau_D` at `(q, v)` for the contact Jacobians `jac` (updated
    /// at the same `q`; its active slots are the constraint) and the
    /// diagonal gains `k_theta_d` (`nv - 6`, 1/s, `>= 0`). Runs [`crba`].
    /// Errors: sizes, non-finite input, `Error::Singular` if the active
    /// contact constraints are redundant (`J_cM Mbar^-1 J_cM^T` singular).
    #[allow(clippy::indexing_slicing)] // indices below `nv` or `6 NC` of buffers allocated at construction; inputs checked on entry
    pub fn compute(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        jac: &ContactJacobians<NC>,
        k_theta_d: &[f64],
    ) -> Result<&[f64]> {
        let nj = self.nj;
        finite_slice("v", v, nj + 6)?;
        finite_slice("k_theta_d", k_theta_d, nj)?;
        if jac.stack().ncols() != nj + 6 || model.nv != nj + 6 {
            return Err(Error::DimensionMismatch {
                name: "jacobians",
                expected: nj + 6,
                got: jac.stack().ncols(),
            });
        }
        let m = crba(model, data, q)?;
        let mut m_bb = Matrix6::zeros();
        for r in 0..6 {
            for c in 0..6 {
                m_bb[(r, c)] = m[(r, c)];
            }
        }
        let inv = m_bb.try_inverse().ok_or(Error::Singular { name: "M_bb" })?;
        // X = M_bb^-1 M_b,theta.
        for c in 0..nj {
            for r in 0..6 {
                let mut s = 0.0;
                for k in 0..6 {
                    s += inv[(r, k)] * m[(k, 6 + c)];
                }
                self.x[(r, c)] = s;
            }
        }
        // Mbar = M_thth - M_th,b X.
        for r in 0..nj {
            for c in 0..nj {
                let mut s = m[(6 + r, 6 + c)];
                for k in 0..6 {
                    s -= m[(6 + r, k)] * self.x[(k, c)];
                }
                self.m_bar[(r, c)] = s;
            }
        }
        // u = K theta_dot.
        for i in 0..nj {
            self.u[i] = k_theta_d[i] * v[6 + i];
        }
        // tau0 = Mbar u.
        for r in 0..nj {
            let mut s = 0.0;
            for c in 0..nj {
                s += self.m_bar[(r, c)] * self.u[c];
            }
            self.tau[r] = s;
        }
        // Active constraint rows.
        let nc = jac.constraint_rows(&mut self.rows);
        if nc > 0 {
            let j = jac.stack();
            for (i, &jr) in self.rows.iter().take(nc).enumerate() {
                for c in 0..nj {
                    let mut s = j[(jr, 6 + c)];
                    for b in 0..6 {
                        s -= j[(jr, b)] * self.x[(b, c)];
                    }
                    self.j_cm[(i, c)] = s;
                }
            }
            // Z = Mbar^-1 J_cM^T.
            self.l_bar.copy_from(&self.m_bar);
            cholesky_in_place(&mut self.l_bar, nj, "Mbar")?;
            for col in 0..nc {
                for r in 0..nj {
                    self.z[(r, col)] = self.j_cm[(col, r)];
                }
                cholesky_solve_column(&self.l_bar, nj, &mut self.z, col)?;
            }
            // G = J_cM Z, y = J_cM u.
            for r in 0..nc {
                for c in 0..nc {
                    let mut s = 0.0;
                    for k in 0..nj {
                        s += self.j_cm[(r, k)] * self.z[(k, c)];
                    }
                    self.g[(r, c)] = s;
                }
                let mut s = 0.0;
                for k in 0..nj {
                    s += self.j_cm[(r, k)] * self.u[k];
                }
                self.y[r] = s;
            }
            cholesky_in_place(&mut self.g, nc, "J_cM Mbar^-1 J_cM^T")?;
            cholesky_solve(&self.g, nc, self.y.as_mut_slice())?;
            for c in 0..nj {
                let mut s = 0.0;
                for r in 0..nc {
                    s += self.j_cm[(r, c)] * self.y[r];
                }
                self.tau[c] -= s;
            }
        }
        for t in self.tau.iter_mut() {
            *t = -*t;
        }
        if !self.tau.iter().all(|t| t.is_finite()) {
            return Err(Error::NonFinite {
                name: "tau_damping",
            });
        }
        Ok(self.tau.as_slice())
    }

    /// The joint-space inertia `Mbar = M_thetaM` of the last
    /// [`Self::compute`] (`(nv - 6)^2`, kg m^2).
    #[must_use]
    pub fn joint_inertia(&self) -> &DMatrix<f64> {
        &self.m_bar
    }

    /// The last damping torque (`nv - 6`, N m).
    #[must_use]
    pub fn torque(&self) -> &[f64] {
        self.tau.as_slice()
    }
}
