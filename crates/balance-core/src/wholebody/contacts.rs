//! Contact Jacobians consistent with the contact wrench convention of
//! [`crate::contact`]: wrenches `[force; moment about the contact origin
//! r_k]` in world axes, so the Jacobian of slot `k` maps `v` to
//! `[velocity of the body point at r_k; angular velocity]` in world axes
//! (the power `F_k . (J_k v)` is then the contact power).
//!
//! Indexing: rows `6 k .. 6 k + 6` with `k < NC` and columns `< nv` of
//! buffers allocated for `NC` and the model at construction; frame indices
//! are validated at construction.
#![allow(clippy::indexing_slicing)]

use crate::contact::{ContactSet, Wrench};
use crate::model::{
    Data, Model, ReferenceFrame, forward_kinematics, frame_jacobian, frame_jdot_v, frame_velocity,
};
use crate::{Error, Result, Vec3};
use nalgebra::DMatrix;

/// The stacked contact Jacobian `J_c` (`6 NC x nv`) of the contact slots of a
/// [`ContactSet`], each slot attached to a model frame (the foot or hand
/// body it moves with). Rows of inactive slots are zero.
///
/// In the chapter's notation (3.6.4, (5.111)) the base columns (`0..6`,
/// Pinocchio's base-frame velocity) are `C_cB^T` and the joint columns
/// (`6..nv`) are `J_cB`, the base-quasivelocity constraint Jacobian.
#[derive(Debug, Clone)]
pub struct ContactJacobians<const NC: usize> {
    frames: [usize; NC],
    active: [bool; NC],
    point: [bool; NC],
    stack: DMatrix<f64>,
}

impl<const NC: usize> ContactJacobians<NC> {
    /// Allocates the stack for `model`; `frames[k]` is the model frame slot
    /// `k` moves with. Errors: a frame index out of range, `NC == 0`.
    pub fn new(model: &Model, frames: [usize; NC]) -> Result<Self> {
        if NC == 0 {
            return Err(Error::InvalidSetting {
                name: "NC",
                reason: "at least one contact slot",
            });
        }
        if frames.iter().any(|&f| f >= model.frames.len()) {
            return Err(Error::InvalidSetting {
                name: "contact_frames",
                reason: "frame index out of range",
            });
        }
        Ok(Self {
            frames,
            active: [false; NC],
            point: [false; NC],
            stack: DMatrix::zeros(6 * NC, model.nv),
        })
    }

    /// The model frame of each slot.
    #[must_use]
    pub fn frames(&self) -> &[usize; NC] {
        &self.frames
    }

    /// Which slots were active at the last [`Self::update`].
    #[must_use]
    pub fn active(&self) -> &[bool; NC] {
        &self.active
    }

    /// The rows of [`Self::stack`] that are constraints at the last
    /// [`Self::update`]: all six of an active plane contact, the three
    /// linear ones of an active point contact (a point contact transmits no
    /// moment). Writes the row indices into the first `n` entries of `rows`
    /// (length `6 NC` suffices) and returns `n` (rows beyond its length are
    /// dropped).
    pub fn constraint_rows(&self, rows: &mut [usize]) -> usize {
        let mut n = 0;
        for k in 0..NC {
            if !self.active[k] {
                continue;
            }
            let m = if self.point[k] { 3 } else { 6 };
            for r in 0..m {
                if let Some(x) = rows.get_mut(n) {
                    *x = 6 * k + r;
                    n += 1;
                }
            }
        }
        n
    }

    /// The stack `J_c` (`6 NC x nv`) of the last [`Self::update`].
    #[must_use]
    pub fn stack(&self) -> &DMatrix<f64> {
        &self.stack
    }

    /// Computes the Jacobian of each active slot at `q`, at its contact
    /// origin `r_k` (from `set`, world): `J_k = [J_lin,f - [(r_k - o_f)x]
    /// J_ang,f; J_ang,f]` from the world-aligned frame Jacobian at the frame
    /// origin `o_f`. Allocation-free.
    pub fn update(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        set: &ContactSet<NC>,
    ) -> Result<()> {
        self.stack.fill(0.0);
        self.active = [false; NC];
        self.point = [false; NC];
        for (k, c) in set.iter_active() {
            self.point[k] = c.is_point();
            let f = self.frames[k];
            frame_jacobian(model, data, q, f, ReferenceFrame::LocalWorldAligned)?;
            let d = c.position - data.world_from_frame[f].translation;
            for col in 0..model.nv {
                let lin = Vec3::new(
                    data.frame_jacobian[(0, col)],
                    data.frame_jacobian[(1, col)],
                    data.frame_jacobian[(2, col)],
                );
                let ang = Vec3::new(
                    data.frame_jacobian[(3, col)],
                    data.frame_jacobian[(4, col)],
                    data.frame_jacobian[(5, col)],
                );
                let lp = lin + ang.cross(&d);
                for r in 0..3 {
                    self.stack[(6 * k + r, col)] = lp[r];
                    self.stack[(6 * k + 3 + r, col)] = ang[r];
                }
            }
            self.active[k] = true;
        }
        Ok(())
    }

    /// `J_c^T F` (`nv`) of per-slot wrenches (inactive slots ignored), into
    /// `out`. Errors: `out` not of length `nv`.
    pub fn transpose_mul(&self, wrenches: &[Wrench; NC], out: &mut [f64]) -> Result<()> {
        if out.len() != self.stack.ncols() {
            return Err(Error::DimensionMismatch {
                name: "out",
                expected: self.stack.ncols(),
                got: out.len(),
            });
        }
        out.fill(0.0);
        for (k, w) in wrenches.iter().enumerate() {
            if !self.active[k] {
                continue;
            }
            for (col, o) in out.iter_mut().enumerate() {
                let mut s = 0.0;
                for r in 0..6 {
                    s += self.stack[(6 * k + r, col)] * w[r];
                }
                *o += s;
            }
        }
        Ok(())
    }

    /// The acceleration bias `Jdot_k v` of each active slot at `(q, v)`:
    /// `[a_p; alpha]` of the body point at `r_k` when `v_dot = 0` (world
    /// axes, no gravity), `a_p = a_o + alpha x d + omega x (omega x d)`,
    /// `d = r_k - o_f`. Zero for inactive slots.
    pub fn jdot_v(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        set: &ContactSet<NC>,
    ) -> Result<[Wrench; NC]> {
        let mut out = [Wrench::zeros(); NC];
        forward_kinematics(model, data, q)?;
        for (k, c) in set.iter_active() {
            let f = self.frames[k];
            let d = c.position - data.world_from_frame[f].translation;
            let tw = frame_velocity(model, data, q, v, f, ReferenceFrame::LocalWorldAligned)?;
            let a = frame_jdot_v(model, data, q, v, f)?;
            let w = tw.angular;
            let alpha = Vec3::new(a[3], a[4], a[5]);
            let ap = Vec3::new(a[0], a[1], a[2]) + alpha.cross(&d) + w.cross(&w.cross(&d));
            out[k] = Wrench::new(ap.x, ap.y, ap.z, alpha.x, alpha.y, alpha.z);
        }
        Ok(out)
    }

    /// Sets the pose of every active slot of `set` to its frame's world
    /// placement at `q` (position = frame origin, rotation = frame axes):
    /// for contacts held at known frames (e.g. the sole frames).
    pub fn poses_from_kinematics(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        set: &mut ContactSet<NC>,
    ) -> Result<()> {
        forward_kinematics(model, data, q)?;
        for k in 0..NC {
            if !set.is_active(k) {
                continue;
            }
            if let Some(c) = set.get(k).copied() {
                let o = data.world_from_frame[self.frames[k]];
                let mut c = c;
                c.position = o.translation;
                c.rotation = o.rotation;
                set.replace(k, c)?;
            }
        }
        Ok(())
    }
}
