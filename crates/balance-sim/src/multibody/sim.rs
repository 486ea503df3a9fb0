//! [`MultibodySim`]: the rapier world of the robot, its state in
//! Pinocchio's convention and what is measured of it without sensors (CoM,
//! momentum, frame placements, collider heights). Building it is in
//! `build.rs`, actuation in `actuation.rs`, sensing in `sensing.rs`,
//! disturbances in `disturbance.rs`.

use super::convert::{mat_to_rapier, pose_to_rapier, vec_from_rapier, vec_to_rapier};
use super::disturbance::MomentImpulse;
use super::sensing::SensorNoise;
use super::setting;
use super::settings::MultibodySettings;
use crate::{Push, SimError};
use balance_core::Vec3;
use balance_core::model::{JointType, Model};
use nalgebra::{DVector, UnitQuaternion};
use rapier3d_f64::glamx::{DMat3, DQuat, DVec3};
use rapier3d_f64::math::Pose;
use rapier3d_f64::prelude::{
    CCDSolver, ColliderHandle, ColliderSet, ImpulseJointSet, IntegrationParameters, IslandManager,
    MultibodyIndex, MultibodyJointSet, NarrowPhase, PhysicsPipeline, RigidBodyHandle, RigidBodySet,
    SoftBodySet,
};

/// One actuated (non-free) joint: model joint, rapier link, DoF index.
#[derive(Debug, Clone, Copy)]
pub(super) struct JointMap {
    pub(super) model_joint: usize,
    pub(super) link: usize,
    pub(super) kind: JointType,
    pub(super) idx_q: usize,
    pub(super) idx_v: usize,
    /// Axis in the rapier child body's frame.
    pub(super) axis_child: DVec3,
    /// Position limits enforced as rapier joint stops (`None`: none).
    pub(super) limits: Option<[f64; 2]>,
    /// Whether the stop is currently handed to rapier.
    pub(super) limit_on: bool,
}

/// The multibody simulation. Build with [`MultibodySim::new`].
pub struct MultibodySim {
    pub(super) model: Model,
    pub(super) settings: MultibodySettings,
    pub(super) params: IntegrationParameters,
    pub(super) pipeline: PhysicsPipeline,
    pub(super) islands: IslandManager,
    pub(super) broad_phase: rapier3d_f64::prelude::BroadPhaseBvh,
    pub(super) narrow_phase: NarrowPhase,
    pub(super) bodies: RigidBodySet,
    pub(super) colliders: ColliderSet,
    pub(super) impulse_joints: ImpulseJointSet,
    pub(super) multibody_joints: MultibodyJointSet,
    pub(super) soft_bodies: SoftBodySet,
    pub(super) ccd: CCDSolver,
    pub(super) mb: MultibodyIndex,
    pub(super) floating: bool,
    /// Rapier body of each model joint (index 0: the universe for a fixed base).
    pub(super) body_of_joint: Vec<Option<RigidBodyHandle>>,
    /// Body frame offset: rapier body frame = model joint frame * translation(offset).
    pub(super) body_offset: Vec<Vec3>,
    pub(super) joints: Vec<JointMap>,
    /// The joints' own viscous damping (N m s/rad).
    pub(super) joint_damping: Vec<f64>,
    pub(super) contact_colliders: Vec<Vec<ColliderHandle>>,
    /// Every robot collider with its URDF link.
    pub(super) shapes: Vec<(String, ColliderHandle)>,
    pub(super) contact_frames: Vec<usize>,
    pub(super) ground_normal: DVec3,
    pub(super) time: f64,
    pub(super) steps: u64,
    // Actuation.
    pub(super) torque_limit: DVector<f64>,
    pub(super) tau_applied: DVector<f64>,
    pub(super) saturated: Vec<bool>,
    /// Whether rapier's joint springs / servo damping are set (position mode
    /// last step): torque steps clear them only then.
    pub(super) servo_active: bool,
    // Disturbances.
    pub(super) pushes: Vec<Push>,
    pub(super) moments: Vec<MomentImpulse>,
    // Sensing state.
    pub(super) lagged: Vec<(Vec3, Vec3)>,
    /// Active solver contact points per contact body, last step.
    pub(super) contact_points: Vec<usize>,
    pub(super) noise: Option<SensorNoise>,
}

impl std::fmt::Debug for MultibodySim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MultibodySim")
            .field("model", &self.model.name)
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}

/// World pose of the rapier body carrying model joint `joint`, moved to the
/// model joint frame (undoing the body frame offset).
pub(super) fn pose_of(
    bodies: &RigidBodySet,
    body_of_joint: &[Option<RigidBodyHandle>],
    body_offset: &[Vec3],
    joint: usize,
) -> Option<Pose> {
    let h = body_of_joint.get(joint).copied().flatten()?;
    let rb = bodies.get(h)?;
    let off = body_offset.get(joint)?;
    Some(*rb.position() * Pose::from_translation(-vec_to_rapier(off)))
}

impl MultibodySim {
    pub(super) fn multibody_mut(
        &mut self,
    ) -> Result<&mut rapier3d_f64::prelude::Multibody, SimError> {
        self.multibody_joints
            .get_multibody_mut(self.mb)
            .ok_or(SimError::Rapier("multibody"))
    }

    pub(super) fn multibody(&self) -> Result<&rapier3d_f64::prelude::Multibody, SimError> {
        self.multibody_joints
            .get_multibody(self.mb)
            .ok_or(SimError::Rapier("multibody"))
    }

    /// The control model (same joint order as the simulation).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The settings.
    pub fn settings(&self) -> &MultibodySettings {
        &self.settings
    }

    /// Simulation time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Number of actuated joints (`nv - 6` with a floating base).
    pub fn num_joints(&self) -> usize {
        self.joints.len()
    }

    /// Torque limits per joint (N m), from the URDF's `effort` (inf where none).
    pub fn torque_limits(&self) -> &DVector<f64> {
        &self.torque_limit
    }

    /// Sets the torque limit of joint `k` (joint order), N m; `inf` for none.
    pub fn set_torque_limit(&mut self, k: usize, limit: f64) -> Result<(), SimError> {
        if limit.is_nan() || limit < 0.0 {
            return Err(setting("torque limit must be >= 0"));
        }
        *self
            .torque_limit
            .get_mut(k)
            .ok_or_else(|| setting("joint index"))? = limit;
        Ok(())
    }

    pub(super) fn dof(&self, k: usize) -> Result<usize, SimError> {
        let jm = self.joints.get(k).ok_or_else(|| setting("joint index"))?;
        let m = self.multibody()?;
        Ok(m.link(jm.link)
            .ok_or_else(|| SimError::Rapier("link"))?
            .assembly_id())
    }

    /// Sets the armature (kg m^2 or kg) of joint `k` (joint order).
    pub fn set_armature(&mut self, k: usize, armature: f64) -> Result<(), SimError> {
        if !(armature >= 0.0 && armature.is_finite()) {
            return Err(setting("armature must be >= 0"));
        }
        let d = self.dof(k)?;
        let m = self.multibody_mut()?;
        *m.armature_mut()
            .get_mut(d)
            .ok_or_else(|| SimError::Rapier("dof"))? = armature;
        Ok(())
    }

    /// Sets the viscous damping (N m s/rad) of joint `k` (joint order),
    /// integrated implicitly by rapier.
    pub fn set_damping(&mut self, k: usize, damping: f64) -> Result<(), SimError> {
        if !(damping >= 0.0 && damping.is_finite()) {
            return Err(setting("damping must be >= 0"));
        }
        let d = self.dof(k)?;
        *self
            .joint_damping
            .get_mut(k)
            .ok_or_else(|| setting("joint index"))? = damping;
        let m = self.multibody_mut()?;
        *m.damping_mut()
            .get_mut(d)
            .ok_or_else(|| SimError::Rapier("dof"))? = damping;
        Ok(())
    }

    /// Sets the state from Pinocchio-convention `q` (length `nq`) and `v`
    /// (length `nv`).
    pub fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<(), SimError> {
        if q.len() != self.model.nq || v.len() != self.model.nv {
            return Err(setting("q / v length"));
        }
        if !q.iter().chain(v.iter()).all(|x| x.is_finite()) {
            return Err(setting("q / v not finite"));
        }
        let mut root_vel = [0.0; 6];
        if self.floating {
            let p = DVec3::new(q[0], q[1], q[2]);
            let r = DQuat::from_xyzw(q[3], q[4], q[5], q[6]).normalize();
            let c = r * vec_to_rapier(&self.body_offset[1]);
            let w = r * DVec3::new(v[3], v[4], v[5]);
            let vo = r * DVec3::new(v[0], v[1], v[2]);
            let vc = vo + w.cross(c);
            root_vel = [vc.x, vc.y, vc.z, w.x, w.y, w.z];
            let h = self.body_of_joint[1].ok_or_else(|| SimError::Rapier("root"))?;
            if let Some(rb) = self.bodies.get_mut(h) {
                rb.set_position(Pose::from_parts(p + c, r), true);
            }
        }
        let targets: Vec<(usize, usize, f64, f64)> = self
            .joints
            .iter()
            .map(|jm| {
                let x = match jm.kind {
                    JointType::RevoluteUnbounded => q[jm.idx_q + 1].atan2(q[jm.idx_q]),
                    _ => q[jm.idx_q],
                };
                let coord = if jm.kind == JointType::Prismatic {
                    0
                } else {
                    3
                };
                (jm.link, coord, x, v[jm.idx_v])
            })
            .collect();
        let floating = self.floating;
        let m = self
            .multibody_joints
            .get_multibody_mut(self.mb)
            .ok_or(SimError::Rapier("multibody"))?;
        let ndofs = m.ndofs();
        let mut disp = vec![0.0; ndofs];
        let mut vel = vec![0.0; ndofs];
        for (link, coord, x, xd) in targets {
            let l = m.link(link).ok_or_else(|| SimError::Rapier("link"))?;
            let d = l.assembly_id();
            disp[d] = x - l.joint.coords()[coord];
            vel[d] = xd;
        }
        if floating {
            vel[..6].copy_from_slice(&root_vel);
        }
        m.apply_displacements(&disp);
        m.generalized_velocity_mut().copy_from_slice(vel.as_slice());
        m.forward_kinematics(&self.bodies, floating);
        m.update_rigid_bodies(&mut self.bodies, true);
        Ok(())
    }

    /// True state `(q, v)` in Pinocchio's convention (no noise).
    pub fn state(&self) -> Result<(DVector<f64>, DVector<f64>), SimError> {
        let mut q = DVector::zeros(self.model.nq);
        let mut v = DVector::zeros(self.model.nv);
        self.state_into(&mut q, &mut v)?;
        Ok((q, v))
    }

    /// [`Self::state`] written into `q` and `v` (resized to `nq`, `nv` if
    /// needed: allocation-free when they already have those lengths).
    pub fn state_into(&self, q: &mut DVector<f64>, v: &mut DVector<f64>) -> Result<(), SimError> {
        if q.len() != self.model.nq {
            *q = DVector::zeros(self.model.nq);
        }
        if v.len() != self.model.nv {
            *v = DVector::zeros(self.model.nv);
        }
        let m = self.multibody()?;
        let gvel = m.generalized_velocity();
        if self.floating {
            let root = m.link(0).ok_or_else(|| SimError::Rapier("root"))?;
            let pose = root.local_to_world();
            let r = pose.rotation;
            let c = r * vec_to_rapier(&self.body_offset[1]);
            let p = pose.translation - c;
            let vc = DVec3::new(gvel[0], gvel[1], gvel[2]);
            let w = DVec3::new(gvel[3], gvel[4], gvel[5]);
            let vo = vc - w.cross(c);
            let (vb, wb) = (r.inverse() * vo, r.inverse() * w);
            q.as_mut_slice()[..7].copy_from_slice(&[p.x, p.y, p.z, r.x, r.y, r.z, r.w]);
            v.as_mut_slice()[..6].copy_from_slice(&[vb.x, vb.y, vb.z, wb.x, wb.y, wb.z]);
        }
        for jm in &self.joints {
            let l = m.link(jm.link).ok_or_else(|| SimError::Rapier("link"))?;
            let coord = if jm.kind == JointType::Prismatic {
                0
            } else {
                3
            };
            let x = l.joint.coords()[coord];
            match jm.kind {
                JointType::RevoluteUnbounded => {
                    q[jm.idx_q] = x.cos();
                    q[jm.idx_q + 1] = x.sin();
                }
                _ => q[jm.idx_q] = x,
            }
            v[jm.idx_v] = gvel[l.assembly_id()];
        }
        Ok(())
    }

    /// World pose of the rapier body carrying model joint `joint` (its model
    /// joint frame) as `(rotation, translation)`.
    pub(super) fn joint_pose(&self, joint: usize) -> Option<Pose> {
        pose_of(&self.bodies, &self.body_of_joint, &self.body_offset, joint)
    }

    /// World placement of frame `frame` (model frame index) in the simulation.
    pub fn frame_placement(&self, frame: usize) -> Option<(UnitQuaternion<f64>, Vec3)> {
        let f = self.model.frames.get(frame)?;
        let x = self.joint_pose(f.parent_joint)? * pose_to_rapier(&f.placement);
        let r = x.rotation;
        Some((
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(r.w, r.x, r.y, r.z)),
            vec_from_rapier(x.translation),
        ))
    }

    /// Total mass (kg) of the robot's rapier bodies (valid after one step or
    /// after construction: the masses are the model's).
    pub fn mass(&self) -> f64 {
        self.model
            .joints
            .iter()
            .skip(1)
            .map(|j| j.inertia.mass)
            .sum()
    }

    /// Center of mass (m, world) computed from the rapier bodies' poses and
    /// the mass properties given to rapier.
    pub fn com(&self) -> Vec3 {
        let mut s = Vec3::zeros();
        let mut mt = 0.0;
        for (i, j) in self.model.joints.iter().enumerate().skip(1) {
            if let Some(x) = self.joint_pose(i) {
                s += vec_from_rapier(x.transform_point(vec_to_rapier(&j.inertia.com)))
                    * j.inertia.mass;
                mt += j.inertia.mass;
            }
        }
        if mt > 0.0 { s / mt } else { s }
    }

    /// Linear momentum (kg m/s) and angular momentum about the world origin
    /// (kg m^2/s) of the robot from the rapier bodies' velocities (call after
    /// a step: rapier updates body velocities during the step).
    pub fn momentum(&self) -> (Vec3, Vec3) {
        let (mut p, mut l) = (DVec3::ZERO, DVec3::ZERO);
        for (i, j) in self.model.joints.iter().enumerate().skip(1) {
            let (Some(rb), Some(x)) = (
                self.body_of_joint[i].and_then(|h| self.bodies.get(h)),
                self.joint_pose(i),
            ) else {
                continue;
            };
            let m = j.inertia.mass;
            let c = x.transform_point(vec_to_rapier(&j.inertia.com));
            let lin = rb.linvel() * m;
            let r = DMat3::from_quat(x.rotation);
            let iw = r * mat_to_rapier(&j.inertia.rotational) * r.transpose();
            p += lin;
            l += c.cross(lin) + iw * rb.angvel();
        }
        (vec_from_rapier(p), vec_from_rapier(l))
    }

    /// Mass (kg) and CoM (m, world) as rapier computes them from its bodies'
    /// world mass properties (valid once rapier has updated them: after a step).
    pub fn rapier_mass_com(&self) -> (f64, Vec3) {
        let (mut m, mut s) = (0.0, DVec3::ZERO);
        for h in self.body_of_joint.iter().skip(1).flatten() {
            if let Some(rb) = self.bodies.get(*h) {
                m += rb.mass();
                s += rb.center_of_mass() * rb.mass();
            }
        }
        (m, vec_from_rapier(if m > 0.0 { s / m } else { s }))
    }

    /// Names of the model joints in the order of rapier's generalized
    /// coordinates (must equal `Model::joint_names`).
    pub fn rapier_joint_order(&self) -> Vec<String> {
        let mut v: Vec<(usize, String)> = self
            .joints
            .iter()
            .filter_map(|jm| {
                let d = self.multibody().ok()?.link(jm.link)?.assembly_id();
                Some((d, self.model.joints.get(jm.model_joint)?.name.clone()))
            })
            .collect();
        v.sort();
        v.into_iter().map(|x| x.1).collect()
    }

    /// Lowest point of the collision shapes of URDF link `link` (m, signed
    /// height above the ground plane along its normal; box corners and
    /// sphere bottoms exactly), `None` if the link has no collider.
    pub fn lowest_point(&self, link: &str) -> Option<f64> {
        let n = self.ground_normal;
        let mut low: Option<f64> = None;
        for (l, h) in &self.shapes {
            if l != link {
                continue;
            }
            let Some(c) = self.colliders.get(*h) else {
                continue;
            };
            // From the parent body's pose (collider poses are synced only
            // during a step).
            let x = match (
                c.parent().and_then(|b| self.bodies.get(b)),
                c.position_wrt_parent(),
            ) {
                (Some(rb), Some(rel)) => *rb.position() * *rel,
                _ => *c.position(),
            };
            let z = if let Some(b) = c.shape().as_cuboid() {
                let e = b.half_extents;
                let mut m = f64::INFINITY;
                for i in 0..8 {
                    let s = |k: usize| if i & (1 << k) == 0 { -1.0 } else { 1.0 };
                    let p = x.transform_point(DVec3::new(s(0) * e.x, s(1) * e.y, s(2) * e.z));
                    m = m.min(n.dot(p));
                }
                m
            } else if let Some(b) = c.shape().as_ball() {
                n.dot(x.translation) - b.radius
            } else {
                continue;
            };
            low = Some(low.map_or(z, |l| l.min(z)));
        }
        low
    }

    /// URDF links that have collision shapes, in build order (repeated per
    /// shape).
    pub fn collider_links(&self) -> impl Iterator<Item = &str> {
        self.shapes.iter().map(|(l, _)| l.as_str())
    }
}
