//! The rapier world of [`MultibodySim`]: builder, state, actuation, sensing
//! and disturbances.

use crate::SimError;
use balance_core::Vec3;
use balance_core::math::spatial::Se3;
use balance_core::model::{JointType, Model};
use nalgebra::{DVector, Matrix3, UnitQuaternion};
use rapier3d_f64::glamx::{DMat3, DQuat, DVec3};
use rapier3d_f64::math::Pose;
use rapier3d_f64::prelude::{
    CCDSolver, CoefficientCombineRule, ColliderBuilder, ColliderHandle, ColliderSet,
    GenericJointBuilder, ImpulseJointSet, IntegrationParameters, IslandManager, JointAxesMask,
    JointAxis, MassProperties, MultibodyIndex, MultibodyJointSet, NarrowPhase, PhysicsPipeline,
    RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet,
};
use rapier3d_f64::utils::OrthonormalBasis;

fn err(s: impl Into<String>) -> SimError {
    SimError::Setting(s.into())
}

fn gv(v: &Vec3) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

fn nv3(v: DVec3) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

fn gmat(m: &Matrix3<f64>) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(m[(0, 0)], m[(1, 0)], m[(2, 0)]),
        DVec3::new(m[(0, 1)], m[(1, 1)], m[(2, 1)]),
        DVec3::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]),
    )
}

fn gpose(x: &Se3) -> Pose {
    Pose::from_parts(
        gv(&x.translation),
        DQuat::from_mat3(&gmat(&x.rotation)).normalize(),
    )
}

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

/// Sensor noise (zero-mean, uniform with the given standard deviations),
/// drawn from a seeded [`SplitMix64`]: the same seed gives the same run.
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

/// Settings of [`MultibodySim`].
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
    /// joint with [`MultibodySim::set_armature`]. Default 1e-4.
    pub armature: f64,
    /// Viscous joint damping (N m s/rad) of every joint; per joint with
    /// [`MultibodySim::set_damping`]. Default 0.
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

/// A push: a constant world force on a link during `[start, start + duration)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Push {
    /// Start time (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
    /// URDF link (frame) pushed.
    pub link: String,
    /// Point of application in that link's frame (m).
    pub point: Vec3,
    /// Force in the world frame (N).
    pub force: Vec3,
}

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
    /// Per contact body, in [`MultibodySettings::contacts`] order.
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

/// A small deterministic PRNG (SplitMix64), for sensor noise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    /// Zero-mean uniform sample with standard deviation `sigma`.
    pub fn noise(&mut self, sigma: f64) -> f64 {
        (self.uniform() - 0.5) * sigma * 12f64.sqrt()
    }
}

/// One actuated (non-free) joint: model joint, rapier link, DoF index.
#[derive(Debug, Clone, Copy)]
struct JointMap {
    model_joint: usize,
    link: usize,
    kind: JointType,
    idx_q: usize,
    idx_v: usize,
    /// Axis in the rapier child body's frame.
    axis_child: DVec3,
    /// Position limits enforced as rapier joint stops (`None`: none).
    limits: Option<[f64; 2]>,
    /// Whether the stop is currently handed to rapier.
    limit_on: bool,
}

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

/// The multibody simulation. Build with [`MultibodySim::new`].
pub struct MultibodySim {
    model: Model,
    settings: MultibodySettings,
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: rapier3d_f64::prelude::BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    mb: MultibodyIndex,
    floating: bool,
    /// Rapier body of each model joint (index 0: the universe for a fixed base).
    body_of_joint: Vec<Option<RigidBodyHandle>>,
    /// Body frame offset: rapier body frame = model joint frame * translation(offset).
    body_offset: Vec<Vec3>,
    joints: Vec<JointMap>,
    /// The joints' own viscous damping (N m s/rad).
    joint_damping: Vec<f64>,
    contact_colliders: Vec<Vec<ColliderHandle>>,
    /// Every robot collider with its URDF link.
    shapes: Vec<(String, ColliderHandle)>,
    contact_frames: Vec<usize>,
    ground_normal: DVec3,
    time: f64,
    steps: u64,
    // Actuation.
    torque_limit: DVector<f64>,
    tau_applied: DVector<f64>,
    saturated: Vec<bool>,
    /// Whether rapier's joint springs / servo damping are set (position mode
    /// last step): torque steps clear them only then.
    servo_active: bool,
    // Disturbances.
    pushes: Vec<Push>,
    moments: Vec<MomentImpulse>,
    // Sensing state.
    lagged: Vec<(Vec3, Vec3)>,
    /// Active solver contact points per contact body, last step.
    contact_points: Vec<usize>,
    rng: SplitMix64,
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
fn pose_of(
    bodies: &RigidBodySet,
    body_of_joint: &[Option<RigidBodyHandle>],
    body_offset: &[Vec3],
    joint: usize,
) -> Option<Pose> {
    let h = body_of_joint.get(joint).copied().flatten()?;
    let rb = bodies.get(h)?;
    let off = body_offset.get(joint)?;
    Some(*rb.position() * Pose::from_translation(-gv(off)))
}

/// Collision shapes of a URDF: `(link name, origin, shape)`: every
/// `<collision>`, and for the links of `visual_links` that have none, their
/// `<visual>` shapes.
fn collision_shapes(
    urdf: &str,
    visual_links: &[String],
) -> Result<Vec<(String, Se3, urdf_rs::Geometry)>, SimError> {
    let robot = urdf_rs::read_from_string(urdf).map_err(|e| err(format!("URDF: {e}")))?;
    let mut out = Vec::new();
    for name in visual_links {
        if !robot.links.iter().any(|l| &l.name == name) {
            return Err(err(format!("visual collider link {name} not in the URDF")));
        }
    }
    for l in &robot.links {
        for c in &l.collision {
            let o = &c.origin;
            out.push((
                l.name.clone(),
                Se3::from_xyz_rpy(o.xyz.0, o.rpy.0),
                c.geometry.clone(),
            ));
        }
        if l.collision.is_empty() && visual_links.contains(&l.name) {
            for c in &l.visual {
                let o = &c.origin;
                out.push((
                    l.name.clone(),
                    Se3::from_xyz_rpy(o.xyz.0, o.rpy.0),
                    c.geometry.clone(),
                ));
            }
        }
    }
    Ok(out)
}

impl MultibodySim {
    /// Builds the simulation of `model` (loaded from `urdf`, whose collision
    /// geometry is read here) with `settings`. The robot starts at the
    /// model's neutral configuration; call [`Self::set_state`].
    pub fn new(model: Model, urdf: &str, settings: MultibodySettings) -> Result<Self, SimError> {
        if !(settings.dt > 0.0 && settings.dt.is_finite()) {
            return Err(err("dt must be positive"));
        }
        if settings.solver_iterations == 0 {
            return Err(err("solver_iterations must be >= 1"));
        }
        if settings
            .limit_activation_margin
            .is_some_and(|m| !(m >= 0.0 && m.is_finite()))
        {
            return Err(err("limit_activation_margin must be >= 0"));
        }
        let floating = model.has_floating_base();
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut multibody_joints = MultibodyJointSet::new();
        let nj = model.njoints();
        let mut body_of_joint: Vec<Option<RigidBodyHandle>> = vec![None; nj];
        let mut body_offset = vec![Vec3::zeros(); nj];
        // Fixed base: the universe is a fixed body, root of the multibody.
        if !floating {
            let h = bodies.insert(RigidBodyBuilder::fixed().build());
            body_of_joint[0] = Some(h);
        }
        let mut joints = Vec::new();
        for (i, j) in model.joints.iter().enumerate().skip(1) {
            let inertia = &j.inertia;
            // The free root's frame is put at its CoM: rapier integrates the
            // free joint's origin with the root's CoM velocity.
            let offset = if j.kind == JointType::FreeFlyer {
                inertia.com
            } else {
                Vec3::zeros()
            };
            body_offset[i] = offset;
            let mp = MassProperties::with_inertia_matrix(
                gv(&(inertia.com - offset)),
                inertia.mass,
                gmat(&inertia.rotational),
            );
            let rb = RigidBodyBuilder::dynamic()
                .additional_mass_properties(mp)
                .can_sleep(false)
                .build();
            let h = bodies.insert(rb);
            body_of_joint[i] = Some(h);
            if j.kind == JointType::FreeFlyer {
                continue;
            }
            let parent = body_of_joint
                .get(j.parent)
                .copied()
                .flatten()
                .ok_or_else(|| err(format!("joint {}: parent body missing", j.name)))?;
            let axis = gv(&j.axis).normalize();
            let r_axis = DQuat::from_rotation_arc(DVec3::X, axis);
            let poff = body_offset[j.parent];
            let placement = Se3::new(j.placement.rotation, j.placement.translation - poff);
            let frame1 = gpose(&placement) * Pose::from_rotation(r_axis);
            let frame2 = Pose::from_rotation(r_axis);
            let (mask, ax) = match j.kind {
                JointType::Prismatic => (JointAxesMask::LOCKED_PRISMATIC_AXES, JointAxis::LinX),
                _ => (JointAxesMask::LOCKED_REVOLUTE_AXES, JointAxis::AngX),
            };
            let mut b = GenericJointBuilder::new(mask)
                .local_frame1(frame1)
                .local_frame2(frame2)
                .contacts_enabled(false);
            let (lo, hi) = (
                model.lower_position_limit[j.idx_q],
                model.upper_position_limit[j.idx_q],
            );
            let limits = (settings.position_limits
                && matches!(j.kind, JointType::Revolute | JointType::Prismatic)
                && lo.is_finite()
                && hi.is_finite()
                && lo < hi)
                .then_some([lo, hi]);
            if let Some(l) = limits {
                b = b.limits(ax, l);
            }
            multibody_joints
                .insert(parent, h, b.build(), true)
                .ok_or_else(|| err(format!("joint {}: rapier refused the joint", j.name)))?;
            joints.push(JointMap {
                model_joint: i,
                link: 0,
                kind: j.kind,
                idx_q: j.idx_q,
                idx_v: j.idx_v,
                axis_child: axis,
                limits,
                limit_on: limits.is_some(),
            });
        }
        let root = body_of_joint
            .get(if floating { 1 } else { 0 })
            .copied()
            .flatten()
            .ok_or_else(|| err("no root body"))?;
        let mb = if joints.is_empty() {
            return Err(err("the model has no joint besides the base"));
        } else {
            multibody_joints
                .rigid_body_link(root)
                .ok_or_else(|| err("root not in a multibody"))?
                .multibody
        };
        for jm in &mut joints {
            let h = body_of_joint[jm.model_joint].ok_or_else(|| err("body"))?;
            jm.link = multibody_joints
                .rigid_body_link(h)
                .ok_or_else(|| err("link"))?
                .id;
        }
        {
            let m = multibody_joints
                .get_multibody_mut(mb)
                .ok_or_else(|| err("multibody"))?;
            m.set_self_contacts_enabled(false);
        }
        // Colliders.
        let mut contact_colliders = vec![Vec::new(); settings.contacts.len()];
        let mut contact_frames = Vec::new();
        for c in &settings.contacts {
            if !(c.friction >= 0.0 && c.friction.is_finite()) {
                return Err(err(format!("contact {}: friction must be >= 0", c.link)));
            }
            contact_frames.push(
                model
                    .frame_id(&c.frame)
                    .ok_or_else(|| err(format!("contact frame {} not in the model", c.frame)))?,
            );
            model
                .frame_id(&c.link)
                .ok_or_else(|| err(format!("contact link {} not in the model", c.link)))?;
        }
        let mut shapes = Vec::new();
        for (link, origin, geom) in collision_shapes(urdf, &settings.visual_colliders)? {
            let Some(fid) = model.frame_id(&link) else {
                continue;
            };
            let f = &model.frames[fid];
            let Some(h) = body_of_joint.get(f.parent_joint).copied().flatten() else {
                continue;
            };
            let off = body_offset[f.parent_joint];
            let x = f.placement.compose(&origin);
            let x = Se3::new(x.rotation, x.translation - off);
            let builder = match geom {
                urdf_rs::Geometry::Box { size } => {
                    ColliderBuilder::cuboid(size.0[0] / 2.0, size.0[1] / 2.0, size.0[2] / 2.0)
                }
                urdf_rs::Geometry::Sphere { radius } => ColliderBuilder::ball(radius),
                _ => continue,
            };
            let k = settings.contacts.iter().position(|c| c.link == link);
            let mu = k
                .and_then(|k| settings.contacts.get(k))
                .map_or(1.0, |c| c.friction);
            let col = builder
                .position(gpose(&x))
                .density(0.0)
                .friction(mu)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution(0.0)
                .build();
            let ch = colliders.insert_with_parent(col, h, &mut bodies);
            if let Some(list) = k.and_then(|k| contact_colliders.get_mut(k)) {
                list.push(ch);
            }
            shapes.push((link, ch));
        }
        let [roll, pitch] = settings.ground_tilt;
        let tilt = DQuat::from_rotation_y(pitch) * DQuat::from_rotation_x(roll);
        let ground_normal = tilt * DVec3::Z;
        if settings.ground {
            let g = bodies.insert(RigidBodyBuilder::fixed().build());
            // A thick box whose top face is the plane through the origin.
            let col = ColliderBuilder::cuboid(50.0, 50.0, 0.5)
                .position(Pose::from_parts(tilt * DVec3::new(0.0, 0.0, -0.5), tilt))
                .friction(1e3)
                .restitution(0.0)
                .build();
            colliders.insert_with_parent(col, g, &mut bodies);
        }
        let params = IntegrationParameters {
            dt: settings.dt,
            num_solver_iterations: settings.solver_iterations,
            ..IntegrationParameters::default()
        };
        let nj_act = joints.len();
        let torque_limit =
            DVector::from_iterator(nj_act, joints.iter().map(|j| model.effort_limit[j.idx_v]));
        let rng = SplitMix64(settings.noise.map_or(0, |n| n.seed));
        let nc = settings.contacts.len();
        let mut sim = Self {
            model,
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: rapier3d_f64::prelude::BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints,
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            mb,
            floating,
            body_of_joint,
            body_offset,
            joint_damping: vec![0.0; nj_act],
            joints,
            contact_colliders,
            shapes,
            contact_frames,
            ground_normal,
            time: 0.0,
            steps: 0,
            torque_limit,
            tau_applied: DVector::zeros(nj_act),
            saturated: vec![false; nj_act],
            servo_active: true,
            pushes: Vec::new(),
            moments: Vec::new(),
            lagged: vec![(Vec3::zeros(), Vec3::zeros()); nc],
            contact_points: vec![0; nc],
            rng,
            settings,
        };
        let (arm, damp) = (sim.settings.armature, sim.settings.joint_damping);
        {
            let m = sim.multibody_mut()?;
            m.damping_mut().fill(0.0);
        }
        for k in 0..nj_act {
            sim.set_armature(k, arm)?;
            sim.set_damping(k, damp)?;
        }
        let q = sim.model.neutral();
        let v = DVector::zeros(sim.model.nv);
        sim.set_state(q.as_slice(), v.as_slice())?;
        Ok(sim)
    }

    /// The bundled robot (`balance_core::robots::hoap2`) with
    /// [`MultibodySettings::hoap2`] modified by `edit`, standing in its
    /// nominal configuration ([`balance_core::robots::hoap2_nominal_q`]).
    pub fn hoap2(edit: impl FnOnce(&mut MultibodySettings)) -> Result<Self, SimError> {
        let model = balance_core::robots::hoap2().map_err(|e| err(format!("model: {e}")))?;
        let q = balance_core::robots::hoap2_nominal_q(&model)?;
        let mut s = MultibodySettings::hoap2();
        edit(&mut s);
        let mut sim = Self::new(model, balance_core::robots::HOAP2_URDF, s)?;
        let v = DVector::zeros(sim.model.nv);
        sim.set_state(q.as_slice(), v.as_slice())?;
        Ok(sim)
    }

    fn multibody_mut(&mut self) -> Result<&mut rapier3d_f64::prelude::Multibody, SimError> {
        self.multibody_joints
            .get_multibody_mut(self.mb)
            .ok_or_else(|| err("multibody"))
    }

    fn multibody(&self) -> Result<&rapier3d_f64::prelude::Multibody, SimError> {
        self.multibody_joints
            .get_multibody(self.mb)
            .ok_or_else(|| err("multibody"))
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
            return Err(err("torque limit must be >= 0"));
        }
        *self
            .torque_limit
            .get_mut(k)
            .ok_or_else(|| err("joint index"))? = limit;
        Ok(())
    }

    fn dof(&self, k: usize) -> Result<usize, SimError> {
        let jm = self.joints.get(k).ok_or_else(|| err("joint index"))?;
        let m = self.multibody()?;
        Ok(m.link(jm.link).ok_or_else(|| err("link"))?.assembly_id())
    }

    /// Sets the armature (kg m^2 or kg) of joint `k` (joint order).
    pub fn set_armature(&mut self, k: usize, armature: f64) -> Result<(), SimError> {
        if !(armature >= 0.0 && armature.is_finite()) {
            return Err(err("armature must be >= 0"));
        }
        let d = self.dof(k)?;
        let m = self.multibody_mut()?;
        *m.armature_mut().get_mut(d).ok_or_else(|| err("dof"))? = armature;
        Ok(())
    }

    /// Sets the viscous damping (N m s/rad) of joint `k` (joint order),
    /// integrated implicitly by rapier.
    pub fn set_damping(&mut self, k: usize, damping: f64) -> Result<(), SimError> {
        if !(damping >= 0.0 && damping.is_finite()) {
            return Err(err("damping must be >= 0"));
        }
        let d = self.dof(k)?;
        *self
            .joint_damping
            .get_mut(k)
            .ok_or_else(|| err("joint index"))? = damping;
        let m = self.multibody_mut()?;
        *m.damping_mut().get_mut(d).ok_or_else(|| err("dof"))? = damping;
        Ok(())
    }

    /// Sets the state from Pinocchio-convention `q` (length `nq`) and `v`
    /// (length `nv`).
    pub fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<(), SimError> {
        if q.len() != self.model.nq || v.len() != self.model.nv {
            return Err(err("q / v length"));
        }
        if !q.iter().chain(v.iter()).all(|x| x.is_finite()) {
            return Err(err("q / v not finite"));
        }
        let mut root_vel = [0.0; 6];
        if self.floating {
            let p = DVec3::new(q[0], q[1], q[2]);
            let r = DQuat::from_xyzw(q[3], q[4], q[5], q[6]).normalize();
            let c = r * gv(&self.body_offset[1]);
            let w = r * DVec3::new(v[3], v[4], v[5]);
            let vo = r * DVec3::new(v[0], v[1], v[2]);
            let vc = vo + w.cross(c);
            root_vel = [vc.x, vc.y, vc.z, w.x, w.y, w.z];
            let h = self.body_of_joint[1].ok_or_else(|| err("root"))?;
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
            .ok_or_else(|| err("multibody"))?;
        let ndofs = m.ndofs();
        let mut disp = vec![0.0; ndofs];
        let mut vel = vec![0.0; ndofs];
        for (link, coord, x, xd) in targets {
            let l = m.link(link).ok_or_else(|| err("link"))?;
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
            let root = m.link(0).ok_or_else(|| err("root"))?;
            let pose = root.local_to_world();
            let r = pose.rotation;
            let c = r * gv(&self.body_offset[1]);
            let p = pose.translation - c;
            let vc = DVec3::new(gvel[0], gvel[1], gvel[2]);
            let w = DVec3::new(gvel[3], gvel[4], gvel[5]);
            let vo = vc - w.cross(c);
            let (vb, wb) = (r.inverse() * vo, r.inverse() * w);
            q.as_mut_slice()[..7].copy_from_slice(&[p.x, p.y, p.z, r.x, r.y, r.z, r.w]);
            v.as_mut_slice()[..6].copy_from_slice(&[vb.x, vb.y, vb.z, wb.x, wb.y, wb.z]);
        }
        for jm in &self.joints {
            let l = m.link(jm.link).ok_or_else(|| err("link"))?;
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
    fn joint_pose(&self, joint: usize) -> Option<Pose> {
        pose_of(&self.bodies, &self.body_of_joint, &self.body_offset, joint)
    }

    /// World placement of frame `frame` (model frame index) in the simulation.
    pub fn frame_placement(&self, frame: usize) -> Option<(UnitQuaternion<f64>, Vec3)> {
        let f = self.model.frames.get(frame)?;
        let x = self.joint_pose(f.parent_joint)? * gpose(&f.placement);
        let r = x.rotation;
        Some((
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(r.w, r.x, r.y, r.z)),
            nv3(x.translation),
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
                s += nv3(x.transform_point(gv(&j.inertia.com))) * j.inertia.mass;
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
            let c = x.transform_point(gv(&j.inertia.com));
            let lin = rb.linvel() * m;
            let r = DMat3::from_quat(x.rotation);
            let iw = r * gmat(&j.inertia.rotational) * r.transpose();
            p += lin;
            l += c.cross(lin) + iw * rb.angvel();
        }
        (nv3(p), nv3(l))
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
        (m, nv3(if m > 0.0 { s / m } else { s }))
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

    /// Schedules a push.
    pub fn schedule_push(&mut self, push: Push) -> Result<(), SimError> {
        self.model
            .frame_id(&push.link)
            .ok_or_else(|| err(format!("push link {} not in the model", push.link)))?;
        self.pushes.push(push);
        Ok(())
    }

    /// Schedules a moment impulse.
    pub fn schedule_moment_impulse(&mut self, m: MomentImpulse) -> Result<(), SimError> {
        self.model
            .frame_id(&m.link)
            .ok_or_else(|| err(format!("moment link {} not in the model", m.link)))?;
        self.moments.push(m);
        Ok(())
    }

    /// Applies the joint torques `tau` (joint order) for the next step,
    /// clipped to the torque limits, plus the scheduled disturbances active at
    /// the current time, then advances one physics step.
    pub fn step_torque(&mut self, tau: &[f64]) -> Result<(), SimError> {
        if tau.len() != self.joints.len() {
            return Err(err("tau length"));
        }
        if !tau.iter().all(|x| x.is_finite()) {
            return Err(err("tau not finite"));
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
            return Err(err("position command lengths"));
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
            return Err(err("position command not finite or negative gains"));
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
            .ok_or_else(|| err("multibody"))?;
        for (k, jm) in self.joints.iter().enumerate() {
            let axis = if jm.kind == JointType::Prismatic {
                0
            } else {
                3
            };
            let s = servo.get(k).copied().flatten();
            let (kp, rest, kd) = s.unwrap_or((0.0, 0.0, 0.0));
            let base = self.joint_damping.get(k).copied().unwrap_or(0.0);
            let l = m.link_mut(jm.link).ok_or_else(|| err("link"))?;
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
    fn advance(&mut self, tau: &[f64]) -> Result<(), SimError> {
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
            gv(&self.settings.gravity),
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

    fn apply_disturbances(&mut self) {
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
            if t + 1e-12 >= p.start
                && t + 1e-12 < p.start + p.duration
                && let Some(fr) = model.frame_id(&p.link).and_then(|f| model.frames.get(f))
                && let Some(x) = pose_of(bodies, body_of_joint, body_offset, fr.parent_joint)
            {
                let pt = x.transform_point(gv(&fr.placement.act_point(&p.point)));
                if let Some(rb) = body_of_joint
                    .get(fr.parent_joint)
                    .copied()
                    .flatten()
                    .and_then(|h| bodies.get_mut(h))
                {
                    rb.add_force_at_point(gv(&p.force), pt, true);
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
                rb.add_torque(gv(&m.impulse) / dt, true);
            }
        }
    }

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

    fn update_lag(&mut self) {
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
            *lf += (nv3(f) - *lf) * a;
            *lm += (nv3(m) - *lm) * a;
        }
    }

    fn cop_of(&self, f: &Vec3, m0: &Vec3) -> Option<Vec3> {
        let n = nv3(self.ground_normal);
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
        let noise = self.settings.noise;
        for k in 0..nc {
            let (mut f, m0) = self.lagged[k];
            let n = self.contact_points.get(k).copied().unwrap_or(0);
            if let Some(ns) = noise {
                for i in 0..3 {
                    f[i] += self.rng.noise(ns.contact_force);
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
        if let Some(ns) = noise {
            let (q, v) = (&mut obs.q, &mut obs.v);
            for jm in &self.joints {
                if jm.kind != JointType::RevoluteUnbounded {
                    q[jm.idx_q] += self.rng.noise(ns.joint_position);
                }
                v[jm.idx_v] += self.rng.noise(ns.joint_velocity);
            }
            if self.floating {
                for i in 3..6 {
                    v[i] += self.rng.noise(ns.base_angular_velocity);
                }
            }
        }
        let n = nv3(self.ground_normal);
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
