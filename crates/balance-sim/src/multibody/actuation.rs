//! Actuation: torque steps, the joint PD servo (implicit in rapier), the
//! physics step itself and the joint stops handed to rapier near limits.

use super::convert::vec_to_rapier;
use super::setting;
use super::sim::{JointMap, MultibodySim};
use crate::SimError;
use balance_core::model::JointType;
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::prelude::JointAxis;

/// The joint coordinate of `jm` in Pinocchio's `q` (angle for continuous joints).
fn joint_coordinate(jm: &JointMap, q: &[f64]) -> f64 {
    match jm.kind {
        JointType::RevoluteUnbounded => q[jm.idx_q + 1].atan2(q[jm.idx_q]),
        _ => q[jm.idx_q],
    }
}

/// An angle difference wrapped to `(-pi, pi]` for continuous joints.
fn wrap_angle(d: f64, kind: JointType) -> f64 {
    if kind == JointType::RevoluteUnbounded {
        (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
    } else {
        d
    }
}

impl MultibodySim {
    /// Applies the joint torques `tau` (joint order) for the next step,
    /// clipped to the torque limits, plus the scheduled disturbances active at
    /// the current time, then advances one physics step.
    pub fn step_torque(&mut self, tau: &[f64]) -> Result<(), SimError> {
        if tau.len() != self.joints.len() {
            return Err(setting("tau length"));
        }
        if !tau.iter().all(|x| x.is_finite()) {
            return Err(setting("tau not finite"));
        }
        if self.servo_active {
            self.set_servo(&[])?;
            self.servo_active = false;
        }
        let mut applied = std::mem::take(&mut self.tau_applied);
        for (((a, s), t), lim) in applied
            .iter_mut()
            .zip(self.saturated.iter_mut())
            .zip(tau)
            .zip(self.torque_limit.iter())
        {
            *a = t.clamp(-lim, *lim);
            *s = t.abs() > *lim;
        }
        let r = self.advance(applied.as_slice());
        self.tau_applied = applied;
        r
    }

    /// Joint PD servo for one physics step: `tau = kp (q_ref - q) + kd
    /// (v_ref - v) + tau_ff` (joint order). The PD part is integrated
    /// implicitly by rapier (its joint spring and damping, backward Euler:
    /// stable for any gain on light links); a joint whose predicted torque
    /// exceeds its limit gets the explicit clipped torque for that step
    /// instead and is flagged saturated. The reported torque is the one
    /// backward Euler applied, `kp (q_ref - q+) + kd (v_ref - v+) + tau_ff`.
    pub fn step_position(
        &mut self,
        q_ref: &[f64],
        v_ref: &[f64],
        kp: &[f64],
        kd: &[f64],
        tau_ff: &[f64],
    ) -> Result<(), SimError> {
        let n = self.joints.len();
        if [q_ref.len(), v_ref.len(), kp.len(), kd.len(), tau_ff.len()]
            .iter()
            .any(|&l| l != n)
        {
            return Err(setting("position command lengths"));
        }
        if !q_ref
            .iter()
            .chain(v_ref)
            .chain(kp)
            .chain(kd)
            .chain(tau_ff)
            .all(|x| x.is_finite())
            || kp.iter().chain(kd).any(|&g| g < 0.0)
        {
            return Err(setting("position command not finite or negative gains"));
        }
        let (q, v) = self.state()?;
        let mut explicit = vec![0.0; n];
        let mut servo = Vec::with_capacity(n);
        for (k, jm) in self.joints.iter().enumerate() {
            let x = joint_coordinate(jm, q.as_slice());
            let est = kp[k] * (q_ref[k] - x) + kd[k] * (v_ref[k] - v[jm.idx_v]) + tau_ff[k];
            let lim = self.torque_limit[k];
            if est.abs() <= lim {
                self.saturated[k] = false;
                // Continuous joints: the spring rest is unwrapped near x.
                let rest = x + wrap_angle(q_ref[k] - x, jm.kind);
                servo.push(Some((kp[k], rest, kd[k])));
                explicit[k] = kd[k] * v_ref[k] + tau_ff[k];
            } else {
                self.saturated[k] = true;
                servo.push(None);
                explicit[k] = est.clamp(-lim, lim);
            }
        }
        self.set_servo(&servo)?;
        self.servo_active = true;
        self.advance(&explicit)?;
        let (q, v) = self.state()?;
        for (k, jm) in self.joints.iter().enumerate() {
            self.tau_applied[k] = match servo[k] {
                Some((kp_, rest, kd_)) => {
                    let x = joint_coordinate(jm, q.as_slice());
                    let x = rest + wrap_angle(x - rest, jm.kind);
                    kp_ * (rest - x) + kd_ * (v_ref[k] - v[jm.idx_v]) + tau_ff[k]
                }
                None => explicit[k],
            };
        }
        Ok(())
    }

    /// Sets rapier's implicit joint springs and damping: `servo[k] = Some((kp,
    /// rest, kd))` adds a spring and `kd` to the joint's own damping; `None`
    /// (or a short slice) leaves only the joint's own damping.
    fn set_servo(&mut self, servo: &[Option<(f64, f64, f64)>]) -> Result<(), SimError> {
        let m = self
            .multibody_joints
            .get_multibody_mut(self.mb)
            .ok_or_else(|| SimError::Rapier("multibody"))?;
        for (k, jm) in self.joints.iter().enumerate() {
            let axis = if jm.kind == JointType::Prismatic {
                0
            } else {
                3
            };
            let s = servo.get(k).copied().flatten();
            let (kp, rest, kd) = s.unwrap_or((0.0, 0.0, 0.0));
            let base = self.joint_damping.get(k).copied().unwrap_or(0.0);
            let l = m
                .link_mut(jm.link)
                .ok_or_else(|| SimError::Rapier("link"))?;
            l.joint.set_spring(axis, kp, rest);
            let d = l.assembly_id();
            if let Some(x) = m.damping_mut().get_mut(d) {
                *x = base + kd;
            }
        }
        Ok(())
    }

    /// Applies explicit joint torques (already clipped) and the disturbances,
    /// then steps the physics.
    pub(super) fn advance(&mut self, tau: &[f64]) -> Result<(), SimError> {
        for h in self.body_of_joint.iter().flatten() {
            if let Some(rb) = self.bodies.get_mut(*h) {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        for (k, jm) in self.joints.iter().enumerate() {
            let t = tau.get(k).copied().unwrap_or(0.0);
            let jt = &self.model.joints[jm.model_joint];
            let (Some(hc), Some(hp)) = (
                self.body_of_joint[jm.model_joint],
                self.body_of_joint.get(jt.parent).copied().flatten(),
            ) else {
                continue;
            };
            let axis = self
                .bodies
                .get(hc)
                .map_or(DVec3::ZERO, |rb| rb.position().rotation * jm.axis_child);
            if jm.kind == JointType::Prismatic {
                // A force pair along the axis at the child's origin.
                let p = self
                    .bodies
                    .get(hc)
                    .map_or(DVec3::ZERO, |b| b.position().translation);
                if let Some(rb) = self.bodies.get_mut(hc) {
                    rb.add_force_at_point(axis * t, p, true);
                }
                if let Some(rb) = self.bodies.get_mut(hp) {
                    rb.add_force_at_point(-axis * t, p, true);
                }
            } else {
                if let Some(rb) = self.bodies.get_mut(hc) {
                    rb.add_torque(axis * t, true);
                }
                if let Some(rb) = self.bodies.get_mut(hp) {
                    rb.add_torque(-axis * t, true);
                }
            }
        }
        self.apply_disturbances();
        self.update_limit_rows();
        self.pipeline.step(
            vec_to_rapier(&self.settings.gravity),
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
        self.steps += 1;
        self.time = self.steps as f64 * self.settings.dt;
        self.update_lag();
        Ok(())
    }

    /// Hands each joint stop to rapier only near its limit (see
    /// [`MultibodySettings::limit_activation_margin`]).
    fn update_limit_rows(&mut self) {
        let Some(margin) = self.settings.limit_activation_margin else {
            return;
        };
        let dt = self.settings.dt;
        let Some(m) = self.multibody_joints.get_multibody_mut(self.mb) else {
            return;
        };
        for jm in &mut self.joints {
            let Some([lo, hi]) = jm.limits else {
                continue;
            };
            let (ax, coord) = if jm.kind == JointType::Prismatic {
                (JointAxis::LinX, 0)
            } else {
                (JointAxis::AngX, 3)
            };
            let Some(d) = m.link(jm.link).map(|l| l.assembly_id()) else {
                continue;
            };
            let xd = m.generalized_velocity().get(d).copied().unwrap_or(0.0);
            let Some(l) = m.link_mut(jm.link) else {
                continue;
            };
            let x = l.joint.coords()[coord];
            let reach = margin + 5.0 * xd.abs() * dt;
            let near = x < lo + reach || x > hi - reach;
            if near != jm.limit_on {
                if near {
                    l.joint.data.set_limits(ax, [lo, hi]);
                } else {
                    l.joint.data.limit_axes.remove(ax.into());
                }
                jm.limit_on = near;
            }
        }
    }
}
