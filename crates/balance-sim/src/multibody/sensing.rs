//! Sensing: the [`Observation`] (state, applied torques, contact wrenches
//! from the solver's impulses, CoPs and the net ZMP), with the GRF lag
//! (5.32) and Gaussian sensor noise if configured.

use super::convert::vec_from_rapier;
use super::settings::NoiseSettings;
use super::sim::MultibodySim;
use crate::SimError;
use balance_core::Vec3;
use balance_core::model::JointType;
use nalgebra::DVector;
use rand_distr::{Distribution, Normal};
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::utils::OrthonormalBasis;

/// The sensor-noise generator of [`NoiseSettings`]: zero-mean normal
/// distributions with the configured standard deviations, sampled from a
/// xoshiro256++ stream seeded once.
#[derive(Debug, Clone)]
pub(super) struct SensorNoise {
    rng: Xoshiro256PlusPlus,
    joint_position: Normal<f64>,
    joint_velocity: Normal<f64>,
    base_angular_velocity: Normal<f64>,
    contact_force: Normal<f64>,
}

impl SensorNoise {
    /// The generator of `s`.
    ///
    /// # Errors
    /// A negative or non-finite standard deviation.
    pub(super) fn new(s: NoiseSettings) -> Result<Self, SimError> {
        let normal = |name: &str, sigma: f64| {
            if sigma.is_finite() && sigma >= 0.0 {
                Normal::new(0.0, sigma).map_err(|e| SimError::Setting(format!("noise {name}: {e}")))
            } else {
                Err(SimError::Setting(format!(
                    "noise {name}: standard deviation must be >= 0, got {sigma}"
                )))
            }
        };
        Ok(Self {
            rng: Xoshiro256PlusPlus::seed_from_u64(s.seed),
            joint_position: normal("joint_position", s.joint_position)?,
            joint_velocity: normal("joint_velocity", s.joint_velocity)?,
            base_angular_velocity: normal("base_angular_velocity", s.base_angular_velocity)?,
            contact_force: normal("contact_force", s.contact_force)?,
        })
    }
}

/// Measured wrench of one contact body (from the solver's impulses).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactMeasurement {
    /// Contact force on the robot (N), world frame.
    pub force: Vec3,
    /// Contact moment on the robot about [`Self::frame_origin`] (N m), world axes.
    pub moment: Vec3,
    /// World position of the reporting frame (m).
    pub frame_origin: Vec3,
    /// Center of pressure on the ground plane (m, world), `None` when the
    /// normal force is below 1e-6 N.
    pub cop: Option<Vec3>,
    /// Number of active solver contact points.
    pub points: usize,
}

/// What the controller sees (measured; noisy and lagged if configured).
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Simulation time (s).
    pub time: f64,
    /// Configuration, Pinocchio convention (length `model.nq`).
    pub q: DVector<f64>,
    /// Velocity, Pinocchio convention (length `model.nv`).
    pub v: DVector<f64>,
    /// Joint torques applied during the last physics step (N m or N), joint
    /// order (length `nv - 6` for a floating base).
    pub tau: DVector<f64>,
    /// Joints whose command hit the torque limit during the last step.
    pub saturated: Vec<bool>,
    /// Per contact body, in [`super::MultibodySettings::contacts`] order.
    pub contacts: Vec<ContactMeasurement>,
    /// Net ZMP (= net CoP) of all contact bodies on the ground plane (m,
    /// world), `None` without normal force.
    pub zmp: Option<Vec3>,
    /// Sum of the normal forces (N) along the ground normal.
    pub normal_force: f64,
}

impl Observation {
    /// An empty observation (zero-length buffers), to be filled by
    /// [`MultibodySim::observe_into`].
    pub fn empty() -> Self {
        Self {
            time: 0.0,
            q: DVector::zeros(0),
            v: DVector::zeros(0),
            tau: DVector::zeros(0),
            saturated: Vec::new(),
            contacts: Vec::new(),
            zmp: None,
            normal_force: 0.0,
        }
    }
}

impl MultibodySim {
    /// Exact contact wrench of contact body `k` from the last step's solver
    /// impulses: force on the robot (world) and moment about the world origin.
    fn raw_contact(&self, k: usize) -> (DVec3, DVec3, usize) {
        let (mut f, mut m, mut n) = (DVec3::ZERO, DVec3::ZERO, 0);
        let Some(list) = self.contact_colliders.get(k) else {
            return (f, m, n);
        };
        let inv_dt = 1.0 / self.settings.dt;
        for ch in list {
            for pair in self.narrow_phase.contact_pairs_with(*ch) {
                let sign = if pair.collider1 == *ch { 1.0 } else { -1.0 };
                for man in pair.solver_manifolds() {
                    let d1 = -man.data.normal;
                    let t1 = d1.orthonormal_vector();
                    let t2 = d1.cross(t1);
                    for sc in man.data.solver_contacts.iter() {
                        let id = sc.contact_indices()[0] as usize;
                        let Some(pt) = man.points.get(id) else {
                            continue;
                        };
                        let imp = d1 * pt.data.impulse
                            + t1 * pt.data.tangent_impulse[0]
                            + t2 * pt.data.tangent_impulse[1];
                        let force = imp * (sign * inv_dt);
                        let (p1, p2) = man.data.solver_contact_world_points(sc, &self.bodies);
                        let p = (p1 + p2) * 0.5;
                        f += force;
                        m += p.cross(force);
                        n += 1;
                    }
                }
            }
        }
        (f, m, n)
    }

    pub(super) fn update_lag(&mut self) {
        let tau = self.settings.grf_lag;
        let a = if tau > 0.0 {
            1.0 - (-self.settings.dt / tau).exp()
        } else {
            1.0
        };
        for k in 0..self.lagged.len() {
            let (f, m, n) = self.raw_contact(k);
            if let Some(p) = self.contact_points.get_mut(k) {
                *p = n;
            }
            let (lf, lm) = &mut self.lagged[k];
            *lf += (vec_from_rapier(f) - *lf) * a;
            *lm += (vec_from_rapier(m) - *lm) * a;
        }
    }

    fn cop_of(&self, f: &Vec3, m0: &Vec3) -> Option<Vec3> {
        let n = vec_from_rapier(self.ground_normal);
        let fn_ = n.dot(f);
        (fn_ > 1e-6).then(|| n.cross(m0) / fn_)
    }

    /// The observation (measured state, applied torques, contact wrenches,
    /// CoPs and ZMP), with noise if configured. Mutable because noise draws
    /// advance the generator.
    pub fn observe(&mut self) -> Result<Observation, SimError> {
        let mut obs = Observation::empty();
        self.observe_into(&mut obs)?;
        Ok(obs)
    }

    /// [`Self::observe`] written into `obs`, reusing its buffers: allocation
    /// free once `obs` has the simulation's sizes (after the first call).
    /// Same values and noise draws as [`Self::observe`].
    pub fn observe_into(&mut self, obs: &mut Observation) -> Result<(), SimError> {
        self.state_into(&mut obs.q, &mut obs.v)?;
        let nc = self.lagged.len();
        obs.contacts.clear();
        obs.contacts.reserve(nc);
        let (mut ft, mut mt) = (Vec3::zeros(), Vec3::zeros());
        for k in 0..nc {
            let (mut f, m0) = self.lagged[k];
            let n = self.contact_points.get(k).copied().unwrap_or(0);
            if let Some(ns) = self.noise.as_mut() {
                for x in f.iter_mut() {
                    *x += ns.contact_force.sample(&mut ns.rng);
                }
            }
            ft += f;
            mt += m0;
            let o = self
                .contact_frames
                .get(k)
                .and_then(|&fid| self.frame_placement(fid))
                .map_or(Vec3::zeros(), |x| x.1);
            obs.contacts.push(ContactMeasurement {
                force: f,
                moment: m0 - o.cross(&f),
                frame_origin: o,
                cop: self.cop_of(&f, &m0),
                points: n,
            });
        }
        if let Some(ns) = self.noise.as_mut() {
            let (q, v) = (&mut obs.q, &mut obs.v);
            for jm in &self.joints {
                if jm.kind != JointType::RevoluteUnbounded {
                    q[jm.idx_q] += ns.joint_position.sample(&mut ns.rng);
                }
                v[jm.idx_v] += ns.joint_velocity.sample(&mut ns.rng);
            }
            if self.floating {
                for i in 3..6 {
                    v[i] += ns.base_angular_velocity.sample(&mut ns.rng);
                }
            }
        }
        let n = vec_from_rapier(self.ground_normal);
        obs.time = self.time;
        if obs.tau.len() == self.tau_applied.len() {
            obs.tau.copy_from(&self.tau_applied);
        } else {
            obs.tau = self.tau_applied.clone();
        }
        obs.saturated.clear();
        obs.saturated.extend_from_slice(&self.saturated);
        obs.zmp = self.cop_of(&ft, &mt);
        obs.normal_force = n.dot(&ft);
        Ok(())
    }
}
