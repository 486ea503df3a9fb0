//! [`MultibodySettings`]: what the simulator is built with.

use balance_core::Vec3;

/// A contact body: a URDF link whose `<collision>` shapes touch the ground,
/// with the frame its wrench is reported at.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactBody {
    /// URDF link carrying the collision shapes (e.g. `l_foot`).
    pub link: String,
    /// Frame (URDF link) at whose origin the wrench is reported (e.g. `l_sole`).
    pub frame: String,
    /// Coulomb friction coefficient against the ground (the pair uses this
    /// value: the ground's coefficient is made large and the rule is `Min`).
    pub friction: f64,
}

/// Sensor noise: zero-mean Gaussian (normal) with the given standard
/// deviations, drawn from a seeded xoshiro256++ generator
/// (`rand_xoshiro`): the same seed gives the same run. Each noisy channel
/// draws one sample per observation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseSettings {
    /// Seed of the generator.
    pub seed: u64,
    /// Joint position noise (rad).
    pub joint_position: f64,
    /// Joint velocity noise (rad/s).
    pub joint_velocity: f64,
    /// Base angular velocity noise (gyro, rad/s, base frame).
    pub base_angular_velocity: f64,
    /// Contact force noise (N, each world component; moments are exact).
    pub contact_force: f64,
}

/// Settings of [`super::MultibodySim`].
#[derive(Debug, Clone, PartialEq)]
pub struct MultibodySettings {
    /// Physics step (s). Default 0.001.
    pub dt: f64,
    /// Rapier solver iterations (its substeps, `num_solver_iterations`).
    /// Default 1: statics stay exact (see the tests) at a quarter of the
    /// cost of rapier's default 4.
    pub solver_iterations: usize,
    /// Gravity in the world (m/s^2). Default `(0, 0, -9.81)`.
    pub gravity: Vec3,
    /// Armature (reflected rotor inertia, kg m^2) of every joint; change per
    /// joint with [`super::MultibodySim::set_armature`]. Default 1e-4.
    pub armature: f64,
    /// Viscous joint damping (N m s/rad) of every joint; per joint with
    /// [`super::MultibodySim::set_damping`]. Default 0.
    pub joint_damping: f64,
    /// Enforce the URDF position limits as joint stops. Default true.
    pub position_limits: bool,
    /// Hand a joint's stop to rapier only while the joint is within this
    /// distance (rad or m, plus five steps of its current motion) of a
    /// limit; `None`: always (rapier then builds one limit row, with an LU
    /// solve of the mass matrix, per limited joint and step, even far from
    /// the limits, where its impulse is bounded to zero and does nothing).
    /// Default `Some(0.05)`: same motion, fewer solver rows.
    pub limit_activation_margin: Option<f64>,
    /// Contact bodies; colliders of other links touch the ground with
    /// friction 1 and report nothing.
    pub contacts: Vec<ContactBody>,
    /// URDF links without `<collision>` whose `<visual>` boxes and spheres
    /// are used as collision shapes (other links without `<collision>` do
    /// not collide). Self-contacts are disabled for the whole multibody, so
    /// these only touch the ground. Default empty;
    /// [`MultibodySettings::hoap2`] lists the trunk, head, thighs and shanks.
    pub visual_colliders: Vec<String>,
    /// Ground plane through the world origin, tilted by roll (about x) then
    /// pitch (about y), rad. Default `[0, 0]`.
    pub ground_tilt: [f64; 2],
    /// Add a ground plane. Default true.
    pub ground: bool,
    /// First-order lag time constant (s) of the measured contact wrenches, the
    /// GRF lag of (5.32); `0` for none.
    pub grf_lag: f64,
    /// Sensor noise; `None` for exact sensing.
    pub noise: Option<NoiseSettings>,
}

impl Default for MultibodySettings {
    fn default() -> Self {
        Self {
            dt: 0.001,
            solver_iterations: 1,
            gravity: Vec3::new(0.0, 0.0, -balance_core::GRAVITY),
            armature: 1e-4,
            joint_damping: 0.0,
            position_limits: true,
            limit_activation_margin: Some(0.05),
            contacts: Vec::new(),
            visual_colliders: Vec::new(),
            ground_tilt: [0.0, 0.0],
            ground: true,
            grf_lag: 0.0,
            noise: None,
        }
    }
}

impl MultibodySettings {
    /// Settings for the bundled robot: feet (`l_foot`/`r_foot` reported at
    /// `l_sole`/`r_sole`) and hands (`l_hand`/`r_hand` at
    /// `l_hand_contact`/`r_hand_contact`), friction 1; the trunk (`pelvis`,
    /// `torso`), `head`, thighs and shanks collide with their visual boxes
    /// ([`Self::visual_colliders`]; in the nominal stance their lowest
    /// corners are far above the ground, so standing is unchanged).
    pub fn hoap2() -> Self {
        let c = |link: &str, frame: &str| ContactBody {
            link: link.into(),
            frame: frame.into(),
            friction: 1.0,
        };
        Self {
            contacts: vec![
                c("l_foot", "l_sole"),
                c("r_foot", "r_sole"),
                c("l_hand", "l_hand_contact"),
                c("r_hand", "r_hand_contact"),
            ],
            visual_colliders: [
                "pelvis", "torso", "head", "l_thigh", "l_shank", "r_thigh", "r_shank",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            ..Self::default()
        }
    }
}
