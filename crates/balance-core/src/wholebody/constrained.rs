//! Contact-constrained forward dynamics (bilateral contacts), for checking
//! torque controllers without a simulator: solves
//!
//! `[M  -J_c^T; J_c  0] [a; F] = [S^T tau - h; -Jdot_c v + b]`
//!
//! by `a = a_0 + M^-1 J_c^T F`, `a_0 = M^-1 (S^T tau - h)` and
//! `(J_c M^-1 J_c^T) F = -Jdot_c v + b - J_c a_0` (Pinocchio's
//! `forwardDynamics` with contacts). `b` is an optional contact-acceleration
//! correction (e.g. Baumgarte terms against drift). The contact wrenches
//! `F` act on the robot (world axes, moments about the contact origins).
//!
//! Indexing: all indices are below `nv` or `6 NC` of buffers allocated at
//! construction; inputs are checked on entry.

use super::jsid::check_floating;
use crate::contact::{ContactAxes, ContactJacobians, ContactSet, Wrench};
use crate::error::finite_slice;
use crate::math::dense::{cholesky_in_place, cholesky_solve, cholesky_solve_column};
use crate::math::spatial::SpatialVector;
use crate::model::{Data, Model, forward_dynamics};
use crate::{Error, Result};
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

/// Buffers of the constrained forward dynamics (see the module docs).
#[derive(Debug, Clone)]
pub struct ConstrainedDynamics<const NC: usize> {
    jac: ContactJacobians<NC>,
    full_tau: DVector<f64>,
    minv_jt: DMatrix<f64>,
    g: DMatrix<f64>,
    f: DVector<f64>,
    a: DVector<f64>,
    rows: Vec<usize>,
}

impl<const NC: usize> ConstrainedDynamics<NC> {
    /// Allocates for `model` (floating base) with slot `k` attached to
    /// model frame `frames[k]`.
    pub fn new(model: &Model, frames: [usize; NC]) -> Result<Self> {
        check_floating(model)?;
        let c = 6 * NC;
        Ok(Self {
            jac: ContactJacobians::new(model, frames, ContactAxes::World)?,
            full_tau: DVector::zeros(model.nv),
            minv_jt: DMatrix::zeros(model.nv, c),
            g: DMatrix::zeros(c, c),
            f: DVector::zeros(c),
            a: DVector::zeros(model.nv),
            rows: vec![0; c],
        })
    }

    /// Solves for the acceleration (read with [`Self::acceleration`]) and
    /// returns the contact wrenches of the active slots (zero elsewhere),
    /// for joint torque `tau` (`nv - 6`) and the correction `b` (per slot,
    /// `[linear; angular]` acceleration, world axes).
    #[allow(clippy::too_many_arguments)]
    #[allow(clippy::indexing_slicing)] // indices below `nv` or `6 NC` of buffers allocated at construction; inputs checked on entry
    pub fn solve(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
        set: &ContactSet<NC>,
        b: &[SpatialVector; NC],
    ) -> Result<[Wrench; NC]> {
        let nv = model.nv;
        finite_slice("tau", tau, nv.saturating_sub(6))?;
        finite_slice("v", v, nv)?;
        if self.full_tau.len() != nv {
            return Err(Error::DimensionMismatch {
                name: "model",
                expected: self.full_tau.len(),
                got: nv,
            });
        }
        for w in b {
            crate::error::finite_vec("b", w)?;
        }
        self.jac.update_with_bias(model, data, q, v, set)?;
        let jdv = *self.jac.bias();
        self.full_tau.fill(0.0);
        for (i, t) in tau.iter().enumerate() {
            self.full_tau[6 + i] = *t;
        }
        forward_dynamics(model, data, q, v, self.full_tau.as_slice())?;
        self.a.copy_from(&data.ddq);
        let nc = self.jac.constraint_rows(&mut self.rows);
        let j = self.jac.stack();
        let l = &data.cholesky;
        for (col, &jr) in self.rows.iter().take(nc).enumerate() {
            for i in 0..nv {
                self.minv_jt[(i, col)] = j[(jr, i)];
            }
            cholesky_solve_column(l, nv, &mut self.minv_jt, col)?;
        }
        for (row, &jr) in self.rows.iter().take(nc).enumerate() {
            for c in 0..nc {
                let mut s = 0.0;
                for i in 0..nv {
                    s += j[(jr, i)] * self.minv_jt[(i, c)];
                }
                self.g[(row, c)] = s;
            }
            let mut ja0 = 0.0;
            for i in 0..nv {
                ja0 += j[(jr, i)] * self.a[i];
            }
            let (k, r) = (jr / 6, jr % 6);
            self.f[row] = -jdv[k][r] + b[k][r] - ja0;
        }
        let mut out = [Wrench::zeros(); NC];
        if nc > 0 {
            cholesky_in_place(&mut self.g, nc, "J_c M^-1 J_c^T")?;
            cholesky_solve(&self.g, nc, self.f.as_mut_slice())?;
            for i in 0..nv {
                let mut s = 0.0;
                for c in 0..nc {
                    s += self.minv_jt[(i, c)] * self.f[c];
                }
                self.a[i] += s;
            }
            for (row, &jr) in self.rows.iter().take(nc).enumerate() {
                out[jr / 6][jr % 6] = self.f[row];
            }
        }
        if !self.a.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite {
                name: "acceleration",
            });
        }
        Ok(out)
    }

    /// The generalized acceleration of the last [`Self::solve`] (`nv`).
    #[must_use]
    pub fn acceleration(&self) -> &[f64] {
        self.a.as_slice()
    }

    /// The contact Jacobians of the last [`Self::solve`].
    #[must_use]
    pub fn jacobians(&self) -> &ContactJacobians<NC> {
        &self.jac
    }
}
