//! Contact Jacobians of a contact set (used by 5.9-5.12: the constraint
//! Jacobian `J_c` of (5.110), (5.128), (5.150) and the contact-consistent
//! accelerations `J_c v_dot + J_c_dot v = 0`).
//!
//! - A **point contact** constrains the velocity of one point rigidly
//!   attached to a frame (the frame origin plus an offset given in the
//!   frame's axes): 3 rows, the linear velocity of the point in world-aligned
//!   axes.
//! - A **plane contact** (a foot flat on the ground, a hand on a wall)
//!   constrains the frame's whole twist: 6 rows `[linear; angular]` at the
//!   frame origin, in the frame's own axes ([`ReferenceFrame::Local`], the
//!   contact frame `F_k` in which the chapter writes contact wrenches) or in
//!   world-aligned axes.
//!
//! [`ContactJacobians`] is a workspace sized once for at most `max_contacts`
//! contacts (6 rows each); [`ContactJacobians::compute`] stacks the rows of
//! the active contacts in order into a preallocated `6 max_contacts x nv`
//! buffer together with the bias `J_c_dot v`, allocating nothing.
//!
//! `J_dot v` convention: the time derivative of the stacked Jacobian along
//! the motion, times `v`: `d/dt (J_c(q) v) = J_c v_dot + J_c_dot v`. For a
//! point contact this is the classical acceleration of the point at
//! `v_dot = 0`; for a world-aligned plane contact it is `[p_ddot; omega_dot]`
//! of the frame origin (as [`frame_jdot_v`](super::frame_jdot_v)); for a
//! local plane contact it is the spatial acceleration of the frame in its own
//! axes (`d/dt` of the body twist), which differs from the classical
//! acceleration by `omega x v` in the linear rows. On a contact that does not
//! move (`J_c v = 0`) the constraint `J_c v_dot + J_c_dot v = 0` is the same in
//! every convention.
//!
//! Indexing: every index comes from the model (frames and joints validated
//! when the contact is added, joint velocity indices validated by
//! [`Model::from_parts`]) or from the fixed capacity; inputs are checked
//! against the model on entry.
#![allow(clippy::indexing_slicing)]

use super::algorithms::{
    ReferenceFrame, check_data, check_frame, check_vec, fk_frames, fk_positions, joint_jacobians,
    joint_twist,
};
use super::{Data, Model};
use crate::math::spatial::Motion;
use crate::{Error, Result, Vec3};
use alloc::vec::Vec;
use nalgebra::{DMatrix, DMatrixView, DVector};

/// The kind of a contact and the rows it contributes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactKind {
    /// A point `offset` (m, in the frame's axes) of the frame: 3 rows, the
    /// point's linear velocity in world-aligned axes.
    Point {
        /// Position of the contact point in the frame (m, frame axes).
        offset: Vec3,
    },
    /// The whole frame: 6 rows `[linear; angular]` at the frame origin in
    /// `reference` axes.
    Plane {
        /// Axes of the rows: the contact frame's own (`Local`) or the
        /// world's (`LocalWorldAligned`).
        reference: ReferenceFrame,
    },
}

impl ContactKind {
    /// Number of Jacobian rows of this kind (3 or 6).
    pub fn rows(&self) -> usize {
        match self {
            ContactKind::Point { .. } => 3,
            ContactKind::Plane { .. } => 6,
        }
    }
}

/// One contact: a frame of the model (see [`Model::frame_id`]) and its kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Frame index in [`Model::frames`].
    pub frame: usize,
    /// Point or plane contact.
    pub kind: ContactKind,
}

impl Contact {
    /// A point contact at the origin of `frame` (3 rows, world axes).
    pub fn point(frame: usize) -> Contact {
        Contact::point_at(frame, Vec3::zeros())
    }

    /// A point contact at `offset` (m, frame axes) from the origin of
    /// `frame` (3 rows, world axes), e.g. a sole corner.
    pub fn point_at(frame: usize, offset: Vec3) -> Contact {
        Contact {
            frame,
            kind: ContactKind::Point { offset },
        }
    }

    /// A plane contact at `frame` in the frame's own axes (6 rows).
    pub fn plane(frame: usize) -> Contact {
        Contact::plane_in(frame, ReferenceFrame::Local)
    }

    /// A plane contact at `frame` in `reference` axes (6 rows).
    pub fn plane_in(frame: usize, reference: ReferenceFrame) -> Contact {
        Contact {
            frame,
            kind: ContactKind::Plane { reference },
        }
    }
}

/// Workspace of a contact set: the stacked contact Jacobian `J_c`
/// (`rows() x nv`) and its bias `J_c_dot v` (`rows()`), sized at
/// construction for `max_contacts` contacts; nothing allocates afterwards.
#[derive(Debug, Clone)]
pub struct ContactJacobians {
    nv: usize,
    max_contacts: usize,
    contacts: Vec<Contact>,
    rows: usize,
    jacobian: DMatrix<f64>,
    bias: DVector<f64>,
}

impl ContactJacobians {
    /// A workspace for `model` holding up to `max_contacts` contacts
    /// (buffers of `6 max_contacts` rows), with no active contact.
    pub fn new(model: &Model, max_contacts: usize) -> ContactJacobians {
        ContactJacobians {
            nv: model.nv,
            max_contacts,
            contacts: Vec::with_capacity(max_contacts),
            rows: 0,
            jacobian: DMatrix::zeros(6 * max_contacts, model.nv),
            bias: DVector::zeros(6 * max_contacts),
        }
    }

    /// Capacity (contacts).
    pub fn max_contacts(&self) -> usize {
        self.max_contacts
    }

    /// Removes every contact.
    pub fn clear(&mut self) {
        self.contacts.clear();
        self.rows = 0;
    }

    /// Appends a contact. `Error::CapacityExceeded` when full,
    /// `Error::DimensionMismatch` for a frame or model of another shape.
    pub fn push(&mut self, model: &Model, contact: Contact) -> Result<()> {
        if model.nv != self.nv {
            return Err(Error::DimensionMismatch {
                name: "model",
                expected: self.nv,
                got: model.nv,
            });
        }
        check_frame(model, contact.frame)?;
        if let ContactKind::Point { offset } = contact.kind {
            crate::error::finite_vec("offset", &offset)?;
        }
        if self.contacts.len() >= self.max_contacts {
            return Err(Error::CapacityExceeded {
                name: "contacts",
                capacity: self.max_contacts,
            });
        }
        self.contacts.push(contact);
        self.rows += contact.kind.rows();
        Ok(())
    }

    /// Replaces the contact set (`clear` then `push` each); on error the set
    /// is left empty.
    pub fn set_contacts(&mut self, model: &Model, contacts: &[Contact]) -> Result<()> {
        self.clear();
        for c in contacts {
            if let Err(e) = self.push(model, *c) {
                self.clear();
                return Err(e);
            }
        }
        Ok(())
    }

    /// The active contacts, in row order.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// Number of stacked rows (3 per point, 6 per plane contact).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// First row of contact `i` in the stack.
    pub fn row_offset(&self, i: usize) -> Option<usize> {
        if i >= self.contacts.len() {
            return None;
        }
        Some(self.contacts.iter().take(i).map(|c| c.kind.rows()).sum())
    }

    /// The stacked contact Jacobian `J_c` (`rows() x nv`) of the last
    /// [`compute`](Self::compute).
    pub fn jacobian(&self) -> DMatrixView<'_, f64> {
        self.jacobian.rows(0, self.rows)
    }

    /// The stacked bias `J_c_dot v` (`rows()`, m/s^2 and rad/s^2) of the
    /// last [`compute`](Self::compute).
    pub fn jdot_v(&self) -> &[f64] {
        &self.bias.as_slice()[..self.rows]
    }

    /// Computes `J_c(q)` and `J_c_dot(q, v) v` of the active contacts
    /// (one forward kinematics pass for all of them).
    pub fn compute(&mut self, model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<()> {
        check_data(model, data)?;
        if model.nv != self.nv {
            return Err(Error::DimensionMismatch {
                name: "model",
                expected: self.nv,
                got: model.nv,
            });
        }
        check_vec("q", q, model.nq)?;
        check_vec("v", v, model.nv)?;
        if self.contacts.iter().any(|c| c.frame >= model.frames.len()) {
            return Err(Error::DimensionMismatch {
                name: "frame",
                expected: model.frames.len(),
                got: self.contacts.len(),
            });
        }
        fk_positions(model, data, q);
        fk_frames(model, data);
        joint_jacobians(model, data);
        // Twists and classical bias accelerations (v_dot = 0, no gravity),
        // joint frames.
        data.joint_velocity[0] = Motion::ZERO;
        data.joint_acceleration[0] = Motion::ZERO;
        for (i, j) in model.joints.iter().enumerate().skip(1) {
            let li = data.parent_from_joint[i];
            let vj = joint_twist(j, v);
            let vi = li.inv_act_motion(&data.joint_velocity[j.parent]) + vj;
            data.joint_velocity[i] = vi;
            data.joint_acceleration[i] =
                li.inv_act_motion(&data.joint_acceleration[j.parent]) + vi.cross_motion(&vj);
        }
        self.jacobian.rows_mut(0, self.rows).fill(0.0);
        let mut row = 0;
        for c in &self.contacts {
            let f = &model.frames[c.frame];
            let o = data.world_from_frame[c.frame];
            let r = o.rotation;
            let vf = f
                .placement
                .inv_act_motion(&data.joint_velocity[f.parent_joint]);
            let af = f
                .placement
                .inv_act_motion(&data.joint_acceleration[f.parent_joint]);
            match c.kind {
                ContactKind::Point { offset } => {
                    let p = o.translation + r * offset;
                    let mut i = f.parent_joint;
                    while i > 0 {
                        let j = &model.joints[i];
                        for k in j.idx_v..j.idx_v + j.kind.nv() {
                            let col = data.joint_jacobian_columns[k];
                            let lin = col.linear + col.angular.cross(&p);
                            for e in 0..3 {
                                self.jacobian[(row + e, k)] = lin[e];
                            }
                        }
                        i = j.parent;
                    }
                    let vp = vf.linear + vf.angular.cross(&offset);
                    let acc = r * (af.linear + af.angular.cross(&offset) + vf.angular.cross(&vp));
                    for e in 0..3 {
                        self.bias[row + e] = acc[e];
                    }
                    row += 3;
                }
                ContactKind::Plane { reference } => {
                    let rt = r.transpose();
                    let mut i = f.parent_joint;
                    while i > 0 {
                        let j = &model.joints[i];
                        for k in j.idx_v..j.idx_v + j.kind.nv() {
                            let col = data.joint_jacobian_columns[k];
                            let mut lin = col.linear + col.angular.cross(&o.translation);
                            let mut ang = col.angular;
                            if reference == ReferenceFrame::Local {
                                lin = rt * lin;
                                ang = rt * ang;
                            }
                            for e in 0..3 {
                                self.jacobian[(row + e, k)] = lin[e];
                                self.jacobian[(row + 3 + e, k)] = ang[e];
                            }
                        }
                        i = j.parent;
                    }
                    let (lin, ang) = match reference {
                        // d/dt of the body twist: the spatial acceleration.
                        ReferenceFrame::Local => (af.linear, af.angular),
                        ReferenceFrame::LocalWorldAligned => (
                            r * (af.linear + vf.angular.cross(&vf.linear)),
                            r * af.angular,
                        ),
                    };
                    for e in 0..3 {
                        self.bias[row + e] = lin[e];
                        self.bias[row + 3 + e] = ang[e];
                    }
                    row += 6;
                }
            }
        }
        Ok(())
    }
}
