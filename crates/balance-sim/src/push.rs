//! [`Push`]: the external disturbance of both simulators.

use balance_core::Vec3;

/// How a push's force acts over time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PushProfile {
    /// A constant force (N, world) over `[start, start + duration)`.
    Force {
        /// Force, in N (world frame).
        force: Vec3,
        /// Duration, in s.
        duration: f64,
    },
    /// An impulse (N s, world) at `start`: the impulsive push of Fig. 5.4.
    /// The reduced models change the CoM velocity by `impulse / M` at once;
    /// the multibody simulator applies the force `impulse / dt` over one
    /// physics step.
    Impulse {
        /// Impulse, in N s (world frame).
        impulse: Vec3,
    },
}

/// Where a push acts.
#[derive(Debug, Clone, PartialEq)]
pub enum PushPoint {
    /// At the CoM: the reduced models (a point mass) have only this point.
    Com,
    /// At `point` (link frame, m) of the URDF link (or frame) `link`: the
    /// multibody simulator.
    Link {
        /// URDF link or frame name (e.g. `torso`).
        link: String,
        /// Point of application in that frame, in m.
        point: Vec3,
    },
}

/// An external push: a force profile from `start`, at a point of the body.
///
/// ```
/// use balance_core::Vec3;
/// use balance_sim::{Push, PushPoint};
/// // The demo's push: 0.8 N s as a constant force over 0.1 s on the torso.
/// let p = Push::force(0.5, 0.1, Vec3::new(8.0, 0.0, 0.0), PushPoint::link("torso"));
/// assert_eq!(p.total_impulse(), Vec3::new(8.0 * 0.1, 0.0, 0.0));
/// assert!(p.is_active(0.55, 0.001) && !p.is_active(0.6, 0.001));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Push {
    /// Start time, in s.
    pub start: f64,
    /// Force profile.
    pub profile: PushProfile,
    /// Point of application.
    pub at: PushPoint,
}

impl PushPoint {
    /// The origin of `link`.
    pub fn link(link: &str) -> Self {
        Self::Link {
            link: link.to_owned(),
            point: Vec3::zeros(),
        }
    }
}

impl Push {
    /// A constant `force` (N, world) over `[start, start + duration)` at `at`.
    pub fn force(start: f64, duration: f64, force: Vec3, at: PushPoint) -> Self {
        Self {
            start,
            profile: PushProfile::Force { force, duration },
            at,
        }
    }

    /// An `impulse` (N s, world) at `start` at `at`.
    pub fn impulse(start: f64, impulse: Vec3, at: PushPoint) -> Self {
        Self {
            start,
            profile: PushProfile::Impulse { impulse },
            at,
        }
    }

    /// The total impulse delivered (N s): `force * duration` or the impulse.
    pub fn total_impulse(&self) -> Vec3 {
        match self.profile {
            PushProfile::Force { force, duration } => force * duration,
            PushProfile::Impulse { impulse } => impulse,
        }
    }

    /// The force (N, world) acting over the step `[t, t + dt)` of a
    /// simulator stepping by `dt`: the constant force while `t` is within
    /// the push, `impulse / dt` on the step that starts at `start`
    /// (1e-12 s tolerance on the times), zero otherwise.
    pub fn force_over_step(&self, t: f64, dt: f64) -> Vec3 {
        let t = t + 1e-12;
        match self.profile {
            PushProfile::Force { force, duration }
                if t >= self.start && t < self.start + duration =>
            {
                force
            }
            PushProfile::Impulse { impulse } if t >= self.start && t < self.start + dt => {
                impulse / dt
            }
            _ => Vec3::zeros(),
        }
    }

    /// Whether the push acts during the step `[t, t + dt)` (see
    /// [`Self::force_over_step`]).
    pub fn is_active(&self, t: f64, dt: f64) -> bool {
        let t = t + 1e-12;
        let end = match self.profile {
            PushProfile::Force { duration, .. } => self.start + duration,
            PushProfile::Impulse { .. } => self.start + dt,
        };
        t >= self.start && t < end
    }

    /// Checks that the times and the force are finite and the duration is
    /// not negative.
    pub(crate) fn validate(&self) -> Result<(), crate::SimError> {
        let (v, d) = match self.profile {
            PushProfile::Force { force, duration } => (force, duration),
            PushProfile::Impulse { impulse } => (impulse, 0.0),
        };
        let point_ok = match &self.at {
            PushPoint::Com => true,
            PushPoint::Link { point, .. } => point.iter().all(|x| x.is_finite()),
        };
        if self.start.is_finite()
            && d.is_finite()
            && d >= 0.0
            && v.iter().all(|x| x.is_finite())
            && point_ok
        {
            Ok(())
        } else {
            Err(crate::SimError::Setting(
                "push: start, force and point must be finite, duration >= 0".into(),
            ))
        }
    }
}
