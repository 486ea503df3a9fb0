//! Disturbances: scheduled [`Push`]es and moment impulses.

use super::convert::vec_to_rapier;
use super::sim::{MultibodySim, pose_of};
use crate::{Push, PushPoint, SimError};
use balance_core::Vec3;

/// A moment impulse (N m s, world axes) on a link at time `time`, applied as
/// a constant moment over one physics step.
#[derive(Debug, Clone, PartialEq)]
pub struct MomentImpulse {
    /// Time (s).
    pub time: f64,
    /// URDF link (frame).
    pub link: String,
    /// Angular impulse (N m s), world axes.
    pub impulse: Vec3,
}

impl MultibodySim {
    /// Schedules a push. At [`PushPoint::Link`] the force acts at that
    /// point of the link; at [`PushPoint::Com`] it is spread over the
    /// bodies in proportion to their masses, each at its own CoM (a force at
    /// the robot's CoM, no moment about it). An impulse acts over the one
    /// physics step that starts at its time.
    ///
    /// # Errors
    /// A link the model does not have; non-finite times, force or point, a
    /// negative duration.
    pub fn schedule_push(&mut self, push: Push) -> Result<(), SimError> {
        push.validate()?;
        if let PushPoint::Link { link, .. } = &push.at {
            self.model
                .frame_id(link)
                .ok_or_else(|| SimError::unknown("push link", link))?;
        }
        self.pushes.push(push);
        Ok(())
    }

    /// Schedules a moment impulse.
    ///
    /// # Errors
    /// A link the model does not have.
    pub fn schedule_moment_impulse(&mut self, m: MomentImpulse) -> Result<(), SimError> {
        self.model
            .frame_id(&m.link)
            .ok_or_else(|| SimError::unknown("moment impulse link", &m.link))?;
        self.moments.push(m);
        Ok(())
    }

    /// Adds the forces and moments of the disturbances active over the
    /// coming step to the bodies.
    pub(super) fn apply_disturbances(&mut self) {
        let t = self.time;
        let dt = self.settings.dt;
        let Self {
            model,
            pushes,
            moments,
            bodies,
            body_of_joint,
            body_offset,
            ..
        } = self;
        for p in pushes.iter() {
            if !p.is_active(t, dt) {
                continue;
            }
            let force = p.force_over_step(t, dt);
            match &p.at {
                PushPoint::Link { link, point } => {
                    if let Some(fr) = model.frame_id(link).and_then(|f| model.frames.get(f))
                        && let Some(x) =
                            pose_of(bodies, body_of_joint, body_offset, fr.parent_joint)
                    {
                        let pt = x.transform_point(vec_to_rapier(&fr.placement.act_point(point)));
                        if let Some(rb) = body_of_joint
                            .get(fr.parent_joint)
                            .copied()
                            .flatten()
                            .and_then(|h| bodies.get_mut(h))
                        {
                            rb.add_force_at_point(vec_to_rapier(&force), pt, true);
                        }
                    }
                }
                PushPoint::Com => {
                    let total: f64 = model.joints.iter().skip(1).map(|j| j.inertia.mass).sum();
                    for (i, j) in model.joints.iter().enumerate().skip(1) {
                        if let Some(x) = pose_of(bodies, body_of_joint, body_offset, i)
                            && let Some(rb) = body_of_joint
                                .get(i)
                                .copied()
                                .flatten()
                                .and_then(|h| bodies.get_mut(h))
                        {
                            let c = x.transform_point(vec_to_rapier(&j.inertia.com));
                            let f = force * (j.inertia.mass / total);
                            rb.add_force_at_point(vec_to_rapier(&f), c, true);
                        }
                    }
                }
            }
        }
        for m in moments.iter() {
            if t + 1e-12 >= m.time
                && t + 1e-12 < m.time + dt
                && let Some(fr) = model.frame_id(&m.link).and_then(|f| model.frames.get(f))
                && let Some(rb) = body_of_joint
                    .get(fr.parent_joint)
                    .copied()
                    .flatten()
                    .and_then(|h| bodies.get_mut(h))
            {
                rb.add_torque(vec_to_rapier(&m.impulse) / dt, true);
            }
        }
    }
}
