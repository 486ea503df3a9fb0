//! Whole-body balance control with relative angular momentum/velocity
//! (RAM/V, section 5.8.3): the velocity law (5.97) with the CRB twist
//! references (5.93), (5.94), the end-link (swing) references (5.96) and
//! the relative angular velocity references (5.98) (system angular momentum
//! conserved), (5.99) (coupling momentum conserved: the reaction null
//! space, RNS) and (5.100) (the rolling-foot law of 5.8.4).
//!
//! # The law as a task hierarchy
//!
//! In the mixed quasivelocity `V_M = [v_C; omega_B; theta_dot]`
//! ([`crate::model::MixedTransform`], world axes) the twist of a link is
//! `J T^-1 V_M = C^T V_M + J_M theta_dot`: the first six columns of the
//! mixed Jacobian are `C^T` (the CRB twist's share), the rest the
//! joint-space Jacobian. With the CRB twist fixed to its reference
//! `V_M^ref = [v_C^ref; omega_B^ref]`, (5.97) is the three-level hierarchy
//! of [`super::TaskPriority`] over the joint rates:
//!
//! 1. `J_cM theta_dot = -C_cC^T V_M^ref`: the constrained links (the stance
//!    feet, fully constrained: `B_c = E`) do not move, (5.92);
//! 2. `J_mM theta_dot = V^m_ref - C_mC^T V_M^ref`: the end links with a
//!    motion task (the swing foot (5.96)), (5.95); its residual after level
//!    1 is the `(V~^m)^ref` of (5.95);
//! 3. `J_omega theta_dot = Delta omega^ref`, `J_omega = I_C^-1 H_C` (5.91):
//!    the relative angular velocity; its residual after levels 1-2 is the
//!    `Delta omega^ref - omega~` of (5.97) (`H_C`, `I_C` from
//!    [`crate::model::coupling_inertia`]);
//!
//! then `N(J_cM) N(Jbar_mM) N(Jbar_omega) theta_dot_u^ref`. The base twist
//! that goes with `theta_dot` is the CRB twist reference itself: [`RamV`]
//! returns both, and the base quasivelocity `v = T^-1 V_M` (Pinocchio's),
//! which a velocity-resolved robot integrates.
//!
//! # What the angular modes mean
//!
//! The system angular velocity is `omega_C = I_C^-1 l_C = omega_B + J_omega
//! theta_dot` ((5.89)-(5.91)). With level 3 met:
//!
//! - [`AngularReference::Conserve`] (5.98): `Delta omega^ref = -omega_B^ref`,
//!   so `omega_C = 0`: the centroidal angular momentum `l_C` stays zero (the
//!   arms move against the torso: antiphase in the twist of 5.8.3);
//! - [`AngularReference::ReactionNullSpace`] (5.99): `Delta omega^ref = 0`,
//!   so the coupling angular momentum `H_C theta_dot` is zero and `omega_C =
//!   omega_B` (the arms move with the torso);
//! - [`AngularReference::RollingFoot`] (5.100): `Delta omega^ref = -K_FST
//!   e_oST` from the stance-foot orientation error: angular momentum damping
//!   that rolls an unstable foot back flat (switch it off once the contact
//!   is stable, as 5.8.4 says).

use super::nullspace::{PinvSettings, Task, TaskPriority};
use crate::error::{finite_slice, nonnegative};
use crate::math::spatial::{SpatialVector, log3};
use crate::model::{
    Data, MixedTransform, Model, ReferenceFrame, coupling_inertia, frame_jacobian, frame_placement,
};
use crate::{Error, Result, Vec3};
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector, Matrix3};

/// Gains of [`RamV`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RamVSettings {
    /// `K_pC` of (5.93) (1/s, `>= 0`): CoM position feedback. Default 10:
    /// a 0.1 s time constant, well inside a 5 ms velocity loop.
    pub k_com: f64,
    /// `K_oB` of (5.94) (1/s, `>= 0`): base orientation feedback. Default
    /// 10, for the same reason.
    pub k_base: f64,
    /// `K_FSW` of (5.96) (1/s, `>= 0`): end-link (swing) pose feedback.
    /// Default 10.
    pub k_swing: f64,
    /// The pseudoinverses of the hierarchy (exact by default).
    pub pinv: PinvSettings,
}

impl Default for RamVSettings {
    fn default() -> Self {
        Self {
            k_com: 10.0,
            k_base: 10.0,
            k_swing: 10.0,
            pinv: PinvSettings::default(),
        }
    }
}

/// The relative angular velocity reference `Delta omega^ref` of (5.97).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AngularReference {
    /// (5.98): `omega_C^ref = 0`, the system angular momentum conserved
    /// (`Delta omega^ref = -omega_B^ref`).
    Conserve,
    /// (5.99): `omega_C^ref = omega_B^ref`, the coupling momentum conserved:
    /// the reaction null space (`Delta omega^ref = 0`).
    ReactionNullSpace,
    /// (5.100): `Delta omega^ref = -K_FST e_oST` with `gain = K_FST` (1/s)
    /// and `error = e_oST` the stance-foot orientation error (rad, world
    /// axes; e.g. [`RamV::orientation_error`] of the foot's frame against
    /// its flat orientation).
    RollingFoot {
        /// `K_FST` (1/s, `>= 0`).
        gain: f64,
        /// `e_oST` (rad, world axes).
        error: Vec3,
    },
    /// A given `Delta omega^ref` (rad/s, world axes).
    Relative(Vec3),
    /// No angular level: `theta_dot_u` directly after the end links, as in
    /// (5.95).
    Free,
}

/// A desired end-link pose and twist of (5.96).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkTarget {
    /// Desired position of the frame origin (m, world).
    pub position: Vec3,
    /// Desired orientation (world from frame).
    pub rotation: Matrix3<f64>,
    /// Desired twist `[v; omega]` (m/s, rad/s, world axes, at the frame
    /// origin).
    pub twist: SpatialVector,
}

/// The task of one [`RamV::step`].
#[derive(Clone, Copy, Debug)]
pub struct RamVTarget<'a> {
    /// `r_C^des` (m, world) of (5.93).
    pub com: Vec3,
    /// `v_C^des` (m/s, world) of (5.93).
    pub com_velocity: Vec3,
    /// Desired base orientation (world from base) of (5.94).
    pub base_rotation: Matrix3<f64>,
    /// `omega_B^des` (rad/s, world) of (5.94).
    pub base_angular_velocity: Vec3,
    /// One target per end link with a motion task ([`RamV::new`]'s
    /// `moving`), in that order.
    pub links: &'a [LinkTarget],
    /// `Delta omega^ref`.
    pub angular: AngularReference,
    /// `theta_dot_u^ref` (`nv - 6`), e.g. a posture or joint-limit gradient;
    /// `None`: zero.
    pub joint_velocity: Option<&'a [f64]>,
}

impl RamVTarget<'_> {
    /// Holding the CoM at `com` (m, world) with the base level and still:
    /// zero velocities, identity base orientation, no link targets, the
    /// system angular momentum conserved (5.98), no `theta_dot_u`. Change
    /// what a task needs with struct update syntax, e.g.
    /// `RamVTarget { base_angular_velocity: w, ..RamVTarget::new(com) }`.
    #[must_use]
    pub fn new(com: Vec3) -> Self {
        Self {
            com,
            com_velocity: Vec3::zeros(),
            base_rotation: Matrix3::identity(),
            base_angular_velocity: Vec3::zeros(),
            links: &[],
            angular: AngularReference::Conserve,
            joint_velocity: None,
        }
    }
}

/// The references of the last [`RamV::step`] (world axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RamVOutput {
    /// `v_C^ref` (5.93), m/s.
    pub com_velocity: Vec3,
    /// `omega_B^ref` (5.94), rad/s.
    pub base_angular_velocity: Vec3,
    /// `Delta omega^ref` used by level 3 (zero for [`AngularReference::Free`]).
    pub delta_omega: Vec3,
    /// `omega_C = omega_B^ref + J_omega theta_dot`: the system angular
    /// velocity the commanded motion has (rad/s), (5.91).
    pub system_angular_velocity: Vec3,
}

/// The RAM/V controller of Fig. 5.16 (velocity level), allocated at
/// construction for a model, its fully constrained links and its end links
/// with a motion task.
#[derive(Clone, Debug)]
pub struct RamV {
    settings: RamVSettings,
    nj: usize,
    constrained: Vec<usize>,
    moving: Vec<usize>,
    transform: MixedTransform,
    tasks: TaskPriority,
    /// Mixed Jacobian scratch, `6 x nv`.
    mixed: DMatrix<f64>,
    j_c: DMatrix<f64>,
    x_c: DVector<f64>,
    j_m: DMatrix<f64>,
    x_m: DVector<f64>,
    /// `H_C` and `J_omega` of (5.91), `3 x (nv - 6)`.
    h_c: DMatrix<f64>,
    j_omega: DMatrix<f64>,
    /// Level 3's Jacobian: `J_omega`, or zero without an angular task.
    j_w: DMatrix<f64>,
    x_w: DVector<f64>,
    v_mixed: DVector<f64>,
    v_base: DVector<f64>,
}

impl RamV {
    /// A controller for `model` (floating base) with the frames in
    /// `constrained` held (6 rows each, e.g. the stance soles) and those in
    /// `moving` given a motion task (6 rows each, e.g. a swing sole).
    /// Errors: no floating base, an unknown frame, settings out of range.
    pub fn new(
        model: &Model,
        constrained: &[usize],
        moving: &[usize],
        settings: RamVSettings,
    ) -> Result<Self> {
        check_settings(&settings)?;
        let transform = MixedTransform::new(model)?;
        for &f in constrained.iter().chain(moving) {
            if f >= model.frames.len() {
                return Err(Error::InvalidSetting {
                    name: "frame",
                    reason: "an index below the model's number of frames",
                });
            }
        }
        let nv = model.nv;
        let nj = nv - 6;
        // The levels that have rows (a double stance has no moving link).
        let rows: Vec<usize> = [6 * constrained.len(), 6 * moving.len(), 3]
            .into_iter()
            .filter(|&r| r > 0)
            .collect();
        Ok(Self {
            settings,
            nj,
            constrained: constrained.to_vec(),
            moving: moving.to_vec(),
            transform,
            tasks: TaskPriority::new(nj, &rows, settings.pinv)?,
            mixed: DMatrix::zeros(6, nv),
            j_c: DMatrix::zeros(6 * constrained.len(), nj),
            x_c: DVector::zeros(6 * constrained.len()),
            j_m: DMatrix::zeros(6 * moving.len(), nj),
            x_m: DVector::zeros(6 * moving.len()),
            h_c: DMatrix::zeros(3, nj),
            j_omega: DMatrix::zeros(3, nj),
            j_w: DMatrix::zeros(3, nj),
            x_w: DVector::zeros(3),
            v_mixed: DVector::zeros(nv),
            v_base: DVector::zeros(nv),
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &RamVSettings {
        &self.settings
    }

    /// The orientation error `log(R_des R^T)` (rad, world axes) of frame
    /// `frame` at `q` against `desired` (world from frame): the `e_o` of
    /// (5.94), (5.96) and (5.100).
    pub fn orientation_error(
        model: &Model,
        data: &mut Data,
        q: &[f64],
        frame: usize,
        desired: &Matrix3<f64>,
    ) -> Result<Vec3> {
        let x = frame_placement(model, data, q, frame)?;
        Ok(log3(&(desired * x.rotation.transpose())))
    }

    /// One step of (5.97) at `q`: the joint rates ([`Self::joint_velocity`]),
    /// the base quasivelocity ([`Self::base_velocity`]) and the references.
    /// Allocation-free. Errors: sizes, non-finite input, a wrong number of
    /// link targets, `NotConverged` from a pseudoinverse.
    #[allow(clippy::indexing_slicing)] // indices below `nv` or the row counts of buffers allocated at construction
    pub fn step(
        &mut self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        target: &RamVTarget<'_>,
    ) -> Result<RamVOutput> {
        finite_slice("q", q, model.nq)?;
        if target.links.len() != self.moving.len() {
            return Err(Error::DimensionMismatch {
                name: "links",
                expected: self.moving.len(),
                got: target.links.len(),
            });
        }
        if let Some(u) = target.joint_velocity {
            finite_slice("joint_velocity", u, self.nj)?;
        }
        check_target(target)?;
        self.transform.update(model, data, q)?;
        let r_c = *self.transform.com();
        let r_b = *self.transform.base_rotation();
        // (5.93), (5.94).
        let v_c = target.com_velocity + self.settings.k_com * (target.com - r_c);
        let e_ob = log3(&(target.base_rotation * r_b.transpose()));
        let w_b = target.base_angular_velocity + self.settings.k_base * e_ob;
        let mut v_m = SpatialVector::zeros();
        v_m.fixed_rows_mut::<3>(0).copy_from(&v_c);
        v_m.fixed_rows_mut::<3>(3).copy_from(&w_b);
        // Level 1: J_cM theta_dot = -C_cC^T V_M^ref.
        for (k, &f) in self.constrained.iter().enumerate() {
            let j = frame_jacobian(model, data, q, f, ReferenceFrame::LocalWorldAligned)?;
            self.transform.jacobian_to_mixed(j, &mut self.mixed)?;
            for r in 0..6 {
                let c: f64 = (0..6).map(|c| self.mixed[(r, c)] * v_m[c]).sum();
                self.x_c[6 * k + r] = -c;
                for c in 0..self.nj {
                    self.j_c[(6 * k + r, c)] = self.mixed[(r, 6 + c)];
                }
            }
        }
        // Level 2: J_mM theta_dot = V^m_ref - C_mC^T V_M^ref, (5.96).
        for (k, (&f, t)) in self.moving.iter().zip(target.links).enumerate() {
            let x = *frame_placement(model, data, q, f)?;
            let mut v_ref = t.twist;
            let e_p = t.position - x.translation;
            let e_o = log3(&(t.rotation * x.rotation.transpose()));
            for i in 0..3 {
                v_ref[i] += self.settings.k_swing * e_p[i];
                v_ref[3 + i] += self.settings.k_swing * e_o[i];
            }
            let j = frame_jacobian(model, data, q, f, ReferenceFrame::LocalWorldAligned)?;
            self.transform.jacobian_to_mixed(j, &mut self.mixed)?;
            for r in 0..6 {
                let c: f64 = (0..6).map(|c| self.mixed[(r, c)] * v_m[c]).sum();
                self.x_m[6 * k + r] = v_ref[r] - c;
                for c in 0..self.nj {
                    self.j_m[(6 * k + r, c)] = self.mixed[(r, 6 + c)];
                }
            }
        }
        // Level 3: J_omega = I_C^-1 H_C (5.91).
        coupling_inertia(model, data, q, &mut self.h_c, &mut self.j_omega)?;
        let delta = match target.angular {
            AngularReference::Conserve => -w_b,
            AngularReference::ReactionNullSpace | AngularReference::Free => Vec3::zeros(),
            AngularReference::RollingFoot { gain, error } => -gain * error,
            AngularReference::Relative(d) => d,
        };
        let free = matches!(target.angular, AngularReference::Free);
        self.x_w.copy_from(&delta);
        if free {
            // No angular task: a zero Jacobian leaves the level without rows
            // to meet (the hierarchy's levels are fixed at construction).
            self.j_w.fill(0.0);
        } else {
            self.j_w.copy_from(&self.j_omega);
        }
        let angular = Task {
            jacobian: &self.j_w,
            velocity: self.x_w.as_slice(),
        };
        let mut tasks = [angular; 3];
        let mut n = 0;
        if !self.constrained.is_empty() {
            tasks[n] = Task {
                jacobian: &self.j_c,
                velocity: self.x_c.as_slice(),
            };
            n += 1;
        }
        if !self.moving.is_empty() {
            tasks[n] = Task {
                jacobian: &self.j_m,
                velocity: self.x_m.as_slice(),
            };
            n += 1;
        }
        tasks[n] = angular;
        let theta_dot = self.tasks.solve(&tasks[..=n], target.joint_velocity)?;
        // omega_C = omega_B + J_omega theta_dot, (5.91).
        let mut system = w_b;
        for (c, th) in theta_dot.iter().enumerate() {
            system += self.j_omega.fixed_view::<3, 1>(0, c) * *th;
        }
        self.v_mixed.fixed_rows_mut::<6>(0).copy_from(&v_m);
        self.v_mixed.rows_mut(6, self.nj).copy_from_slice(theta_dot);
        self.transform
            .to_base(self.v_mixed.as_slice(), self.v_base.as_mut_slice())?;
        Ok(RamVOutput {
            com_velocity: v_c,
            base_angular_velocity: w_b,
            delta_omega: if free { Vec3::zeros() } else { delta },
            system_angular_velocity: system,
        })
    }

    /// The joint rates `theta_dot` (`nv - 6`, rad/s) of the last
    /// [`Self::step`].
    #[must_use]
    pub fn joint_velocity(&self) -> &[f64] {
        self.v_base.as_slice().get(6..).unwrap_or(&[])
    }

    /// The base quasivelocity `v = T^-1 [v_C^ref; omega_B^ref; theta_dot]`
    /// (`nv`, Pinocchio's convention) of the last [`Self::step`].
    #[must_use]
    pub fn base_velocity(&self) -> &[f64] {
        self.v_base.as_slice()
    }

    /// The task hierarchy of the last [`Self::step`] (levels: the
    /// constrained links, then the moving links if any, then the angular
    /// velocity): ranks, restricted Jacobians, the final null-space
    /// projector.
    #[must_use]
    pub fn hierarchy(&self) -> &TaskPriority {
        &self.tasks
    }

    /// The mixed quasivelocity `[v_C^ref; omega_B^ref; theta_dot]` (`nv`) of
    /// the last [`Self::step`].
    #[must_use]
    pub fn mixed_velocity(&self) -> &[f64] {
        self.v_mixed.as_slice()
    }
}

fn check_settings(s: &RamVSettings) -> Result<()> {
    nonnegative("k_com", s.k_com)?;
    nonnegative("k_base", s.k_base)?;
    nonnegative("k_swing", s.k_swing)?;
    Ok(())
}

fn check_target(t: &RamVTarget<'_>) -> Result<()> {
    let (com, com_velocity, base_rotation, base_angular_velocity) = (
        t.com,
        t.com_velocity,
        t.base_rotation,
        t.base_angular_velocity,
    );
    crate::error::check_finite!(com, com_velocity, base_rotation, base_angular_velocity);
    for l in t.links {
        crate::error::finite_vec("links", &l.position)?;
        crate::error::finite_vec("links", &l.rotation)?;
        crate::error::finite_vec("links", &l.twist)?;
    }
    match t.angular {
        AngularReference::RollingFoot { gain, error } => {
            nonnegative("gain", gain)?;
            crate::error::finite_vec("error", &error)?;
        }
        AngularReference::Relative(d) => crate::error::finite_vec("angular", &d)?,
        _ => {}
    }
    Ok(())
}
