//! Contact Jacobians of the slots of a [`ContactSet`] on a rigid-body
//! [`Model`] (behind `alloc`): the constraint Jacobian `J_c` of (5.110),
//! (5.111), (5.128), (5.129), (5.150) and its acceleration bias
//! `J_c_dot v` for the contact-consistent accelerations
//! `J_c v_dot + J_c_dot v = 0`.
//!
//! Slot `k` of the set moves with a model frame `frames[k]` (the foot or
//! hand body); its rows describe the motion of **the body point at the
//! contact origin `r_k`** (the slot's position, world), the point about
//! which the contact wrench's moment is taken. [`ContactAxes`] says in which
//! axes the rows are written:
//!
//! - [`ContactAxes::World`]: `J_k v = [v_p; omega]` in world-aligned axes,
//!   the axes of the contact wrenches of [`crate::contact`]; `J_c^T F` maps
//!   the contact wrenches to generalized forces and `F_k . (J_k v)` is the
//!   contact power.
//! - [`ContactAxes::Contact`]: `J_k v = [R_k^T v_p; R_k^T omega]` in the
//!   slot's contact frame `R_k` (world from contact), the axes of the local
//!   wrench `[R_k^T f; R_k^T m]` of [`Contact::to_local`]; the power
//!   `F_k^local . (J_k v)` is the same number.
//!
//! The bias is the classical acceleration of that body point at
//! `v_dot = 0` (no gravity), `[a_p; alpha]`, in the same axes (the contact
//! frame is fixed in the world, so `d/dt (J_k v) = J_k v_dot + J_k_dot v`
//! in both conventions).
//!
//! The stack has `6 NC` rows, six per slot at rows `6 k .. 6 k + 6` whatever
//! the contact's kind, zero for inactive slots: a contact switch changes
//! data, never sizes. A point contact constrains only its three linear rows
//! ([`ContactJacobians::constraint_rows`]); a plane contact all six.

use super::{Contact, ContactSet, Wrench};
use crate::math::spatial::SpatialVector;
use crate::model::{
    Data, Model, bias_accelerations, check_data, fk_frames, fk_positions, forward_kinematics,
    joint_jacobians,
};
use crate::{Error, Result, Vec3};
use nalgebra::{DMatrix, Matrix3};

/// Axes of the rows of [`ContactJacobians`] (see the module docs); the
/// reference point is always the contact origin `r_k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactAxes {
    /// World-aligned axes (the contact wrench convention of
    /// [`crate::contact`]).
    World,
    /// The contact frame `R_k` of each slot (the local wrench axes of
    /// [`Contact::to_local`]).
    Contact,
}

/// The stacked contact Jacobian `J_c` (`6 NC x nv`) of the slots of a
/// [`ContactSet`] and its bias `J_c_dot v`, slot `k` attached to model frame
/// `frames[k]`; every buffer allocated in [`Self::new`], nothing per
/// update.
///
/// In the chapter's notation (3.6.4, (5.111)) the base columns (`0..6`,
/// Pinocchio's base-frame velocity) are `C_cB^T` and the joint columns
/// (`6..nv`) are `J_cB`, the base-quasivelocity constraint Jacobian.
#[derive(Debug, Clone)]
pub struct ContactJacobians<const NC: usize> {
    axes: ContactAxes,
    frames: [usize; NC],
    nv: usize,
    active: [bool; NC],
    point: [bool; NC],
    stack: DMatrix<f64>,
    bias: [SpatialVector; NC],
}

impl<const NC: usize> ContactJacobians<NC> {
    /// Allocates the stack for `model`; `frames[k]` is the model frame slot
    /// `k` moves with, `axes` the axes of the rows. Errors: a frame index
    /// out of range, `NC == 0`.
    pub fn new(model: &Model, frames: [usize; NC], axes: ContactAxes) -> Result<Self> {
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
            axes,
            frames,
            nv: model.nv,
            active: [false; NC],
            point: [false; NC],
            stack: DMatrix::zeros(6 * NC, model.nv),
            bias: [SpatialVector::zeros(); NC],
        })
    }

    /// The axes of the rows.
    #[must_use]
    pub fn axes(&self) -> ContactAxes {
        self.axes
    }

    /// The model frame of each slot.
    #[must_use]
    pub fn frames(&self) -> &[usize; NC] {
        &self.frames
    }

    /// Which slots were active at the last update.
    #[must_use]
    pub fn active(&self) -> &[bool; NC] {
        &self.active
    }

    /// The rows of [`Self::stack`] that are constraints at the last update:
    /// all six of an active plane contact, the three linear ones of an
    /// active point contact (a point contact transmits no moment). Writes
    /// the row indices into the first `n` entries of `rows` (length `6 NC`
    /// suffices) and returns `n` (rows beyond its length are dropped).
    pub fn constraint_rows(&self, rows: &mut [usize]) -> usize {
        let mut n = 0;
        for (k, (&on, &point)) in self.active.iter().zip(&self.point).enumerate() {
            if !on {
                continue;
            }
            let m = if point { 3 } else { 6 };
            for r in 0..m {
                if let Some(x) = rows.get_mut(n) {
                    *x = 6 * k + r;
                    n += 1;
                }
            }
        }
        n
    }

    /// The stack `J_c` (`6 NC x nv`) of the last update.
    #[must_use]
    pub fn stack(&self) -> &DMatrix<f64> {
        &self.stack
    }

    /// The bias `J_k_dot v = [a_p; alpha]` per slot (m/s^2, rad/s^2, in
    /// [`Self::axes`]) of the last [`Self::update_with_bias`]; zero for
    /// inactive slots and after [`Self::update`].
    #[must_use]
    pub fn bias(&self) -> &[SpatialVector; NC] {
        &self.bias
    }

    /// Computes `J_c(q)` of the active slots of `set` at their contact
    /// origins (one forward-kinematics pass for all). Allocation-free.
    /// Errors: sizes, non-finite `q`, a model of another shape.
    pub fn update(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        set: &ContactSet<NC>,
    ) -> Result<()> {
        self.check(model, data)?;
        crate::error::finite_slice("q", q, model.nq)?;
        fk_positions(model, data, q);
        fk_frames(model, data);
        joint_jacobians(model, data);
        self.fill_stack(model, data, set)?;
        self.bias = [SpatialVector::zeros(); NC];
        Ok(())
    }

    /// [`Self::update`] and the bias `J_c_dot v` at `(q, v)` (read it with
    /// [`Self::bias`]), in one kinematics pass. Allocation-free.
    pub fn update_with_bias(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        v: &[f64],
        set: &ContactSet<NC>,
    ) -> Result<()> {
        self.check(model, data)?;
        crate::error::finite_slice("q", q, model.nq)?;
        crate::error::finite_slice("v", v, model.nv)?;
        fk_positions(model, data, q);
        fk_frames(model, data);
        joint_jacobians(model, data);
        self.fill_stack(model, data, set)?;
        bias_accelerations(model, data, v);
        self.bias = [SpatialVector::zeros(); NC];
        for (k, c) in set.iter_active() {
            let frame = self.frames.get(k).copied().unwrap_or(usize::MAX);
            if let Some(b) = self.bias.get_mut(k) {
                *b = point_bias(model, data, frame, c, self.axes)?;
            }
        }
        Ok(())
    }

    /// `J_c^T F` (`nv`) of per-slot wrenches (inactive slots ignored; in
    /// [`Self::axes`]), into `out`. Errors: `out` not of length `nv`.
    pub fn transpose_mul(&self, wrenches: &[Wrench; NC], out: &mut [f64]) -> Result<()> {
        crate::error::length("out", out.len(), self.nv)?;
        out.fill(0.0);
        for (k, w) in wrenches.iter().enumerate() {
            if !self.active.get(k).copied().unwrap_or(false) {
                continue;
            }
            let block = self.stack.rows(6 * k, 6);
            for (o, col) in out.iter_mut().zip(block.column_iter()) {
                *o += col.dot(w);
            }
        }
        Ok(())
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
        for (k, &frame) in self.frames.iter().enumerate() {
            if !set.is_active(k) {
                continue;
            }
            let (Some(c), Some(o)) = (set.get(k).copied(), data.world_from_frame.get(frame)) else {
                continue;
            };
            let mut c = c;
            c.position = o.translation;
            c.rotation = o.rotation;
            set.replace(k, c)?;
        }
        Ok(())
    }

    /// `data` and `model` match each other and the model of [`Self::new`].
    fn check(&self, model: &Model, data: &Data) -> Result<()> {
        check_data(model, data)?;
        if model.nv != self.nv || self.frames.iter().any(|&f| f >= model.frames.len()) {
            return Err(Error::DimensionMismatch {
                name: "model",
                expected: self.nv,
                got: model.nv,
            });
        }
        Ok(())
    }

    /// The rows of every active slot from the joint Jacobian columns of
    /// `data` (kinematics at the current `q` already computed).
    fn fill_stack(&mut self, model: &Model, data: &Data, set: &ContactSet<NC>) -> Result<()> {
        self.stack.fill(0.0);
        self.active = [false; NC];
        self.point = [false; NC];
        for (k, c) in set.iter_active() {
            let frame = self.frames.get(k).copied().unwrap_or(usize::MAX);
            let rt = match self.axes {
                ContactAxes::World => None,
                ContactAxes::Contact => Some(c.rotation.transpose()),
            };
            write_slot_rows(
                &mut self.stack,
                model,
                data,
                k,
                frame,
                &c.position,
                rt.as_ref(),
            )?;
            if let (Some(a), Some(p)) = (self.active.get_mut(k), self.point.get_mut(k)) {
                *a = true;
                *p = c.is_point();
            }
        }
        Ok(())
    }
}

/// Rows `6 k .. 6 k + 6` of `stack`: the columns of the joints supporting
/// `frame`, `[v_O + omega x p; omega]` of the body point at `p` (world), in
/// world axes or rotated by `rt` (`R_k^T`).
// Joint and frame indices come from the model (validated by
// `Model::from_parts`, frame checked by the caller); `6 k + 5 < 6 NC` rows and
// columns `< nv` of the stack allocated for that model.
#[allow(clippy::indexing_slicing)]
fn write_slot_rows(
    stack: &mut DMatrix<f64>,
    model: &Model,
    data: &Data,
    k: usize,
    frame: usize,
    p: &Vec3,
    rt: Option<&Matrix3<f64>>,
) -> Result<()> {
    let f = model.frames.get(frame).ok_or(Error::InvalidSetting {
        name: "contact_frames",
        reason: "frame index out of range",
    })?;
    let mut i = f.parent_joint;
    while i > 0 {
        let j = &model.joints[i];
        for col in j.idx_v..j.idx_v + j.kind.nv() {
            let m = data.joint_jacobian_columns[col];
            let mut lin = m.linear + m.angular.cross(p);
            let mut ang = m.angular;
            if let Some(rt) = rt {
                lin = rt * lin;
                ang = rt * ang;
            }
            for e in 0..3 {
                stack[(6 * k + e, col)] = lin[e];
                stack[(6 * k + 3 + e, col)] = ang[e];
            }
        }
        i = j.parent;
    }
    Ok(())
}

/// `[a_p; alpha]` of the body point at the contact origin of `c`, moving
/// with `frame`, at `v_dot = 0`: `a_p = R (a + alpha x d + omega x (v +
/// omega x d))` from the frame's spatial acceleration `(a, alpha)` and twist
/// `(v, omega)` in its own axes, `d = R^T (r_k - o_f)`; in `axes`.
fn point_bias(
    model: &Model,
    data: &Data,
    frame: usize,
    c: &Contact,
    axes: ContactAxes,
) -> Result<SpatialVector> {
    let missing = Error::InvalidSetting {
        name: "contact_frames",
        reason: "frame index out of range",
    };
    let f = model.frames.get(frame).ok_or(missing)?;
    let (Some(o), Some(vj), Some(aj)) = (
        data.world_from_frame.get(frame),
        data.joint_velocity.get(f.parent_joint),
        data.joint_acceleration.get(f.parent_joint),
    ) else {
        return Err(missing);
    };
    let vf = f.placement.inv_act_motion(vj);
    let af = f.placement.inv_act_motion(aj);
    let r = o.rotation;
    let d = r.transpose() * (c.position - o.translation);
    let vp = vf.linear + vf.angular.cross(&d);
    let mut lin = r * (af.linear + af.angular.cross(&d) + vf.angular.cross(&vp));
    let mut ang = r * af.angular;
    if axes == ContactAxes::Contact {
        let rt = c.rotation.transpose();
        lin = rt * lin;
        ang = rt * ang;
    }
    Ok(super::wrench(&lin, &ang))
}
