//! [`MultibodySim::new`] in named steps: the rapier bodies and joints of
//! the model's kinematic tree ([`RobotTree::build`]), the colliders of the
//! URDF ([`attach_colliders`]), the ground ([`add_ground`]), then the
//! joints' armature and damping and the neutral state.

use super::convert::{mat_to_rapier, pose_to_rapier, vec_to_rapier};
use super::sensing::SensorNoise;
use super::setting;
use super::settings::{ContactBody, MultibodySettings};
use super::sim::{JointMap, MultibodySim};
use crate::SimError;
use balance_core::Vec3;
use balance_core::math::spatial::Se3;
use balance_core::model::{JointType, Model};
use nalgebra::DVector;
use rapier3d_f64::glamx::{DQuat, DVec3};
use rapier3d_f64::math::Pose;
use rapier3d_f64::prelude::{
    BroadPhaseBvh, CCDSolver, CoefficientCombineRule, ColliderBuilder, ColliderHandle, ColliderSet,
    GenericJointBuilder, ImpulseJointSet, IntegrationParameters, IslandManager, JointAxesMask,
    JointAxis, MassProperties, MultibodyIndex, MultibodyJointSet, NarrowPhase, PhysicsPipeline,
    RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet,
};

/// Checks the numeric settings.
fn validate(settings: &MultibodySettings) -> Result<(), SimError> {
    if !(settings.dt > 0.0 && settings.dt.is_finite()) {
        return Err(setting("dt must be positive"));
    }
    if settings.solver_iterations == 0 {
        return Err(setting("solver_iterations must be >= 1"));
    }
    if settings
        .limit_activation_margin
        .is_some_and(|m| !(m >= 0.0 && m.is_finite()))
    {
        return Err(setting("limit_activation_margin must be >= 0"));
    }
    for c in &settings.contacts {
        if !(c.friction >= 0.0 && c.friction.is_finite()) {
            return Err(setting(format!(
                "contact {}: friction must be >= 0",
                c.link
            )));
        }
    }
    Ok(())
}

/// The robot as rapier bodies and one multibody: a body per moving body of
/// the model (fixed URDF joints merged) with exactly its mass, CoM and
/// rotational inertia, and a multibody joint per revolute/continuous/
/// prismatic joint reproducing the model's placement and axis.
struct RobotTree {
    bodies: RigidBodySet,
    multibody_joints: MultibodyJointSet,
    mb: MultibodyIndex,
    /// Rapier body of each model joint (index 0: the universe for a fixed base).
    body_of_joint: Vec<Option<RigidBodyHandle>>,
    /// Body frame offset: rapier body frame = model joint frame * translation(offset).
    body_offset: Vec<Vec3>,
    joints: Vec<JointMap>,
}

impl RobotTree {
    /// Inserts the bodies and joints of `model` (URDF position limits as
    /// joint stops if `position_limits`), then finds the multibody and each
    /// joint's link in it.
    fn build(model: &Model, position_limits: bool) -> Result<Self, SimError> {
        let floating = model.has_floating_base();
        let mut bodies = RigidBodySet::new();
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
                vec_to_rapier(&(inertia.com - offset)),
                inertia.mass,
                mat_to_rapier(&inertia.rotational),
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
                .ok_or(SimError::Rapier("parent body of a joint"))?;
            let axis = vec_to_rapier(&j.axis).normalize();
            let r_axis = DQuat::from_rotation_arc(DVec3::X, axis);
            let poff = body_offset[j.parent];
            let placement = Se3::new(j.placement.rotation, j.placement.translation - poff);
            let frame1 = pose_to_rapier(&placement) * Pose::from_rotation(r_axis);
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
            let limits = (position_limits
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
                .ok_or(SimError::Rapier("rapier refused a joint"))?;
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
            .ok_or(SimError::Rapier("no root body"))?;
        if joints.is_empty() {
            return Err(setting("the model has no joint besides the base"));
        }
        let mb = multibody_joints
            .rigid_body_link(root)
            .ok_or(SimError::Rapier("root not in a multibody"))?
            .multibody;
        for jm in &mut joints {
            let h = body_of_joint[jm.model_joint].ok_or(SimError::Rapier("body"))?;
            jm.link = multibody_joints
                .rigid_body_link(h)
                .ok_or(SimError::Rapier("link"))?
                .id;
        }
        multibody_joints
            .get_multibody_mut(mb)
            .ok_or(SimError::Rapier("multibody"))?
            .set_self_contacts_enabled(false);
        Ok(Self {
            bodies,
            multibody_joints,
            mb,
            body_of_joint,
            body_offset,
            joints,
        })
    }
}

/// The model frame of each contact body's reporting frame (checking that
/// its link exists too).
fn contact_frames(model: &Model, contacts: &[ContactBody]) -> Result<Vec<usize>, SimError> {
    contacts
        .iter()
        .map(|c| {
            model
                .frame_id(&c.link)
                .ok_or_else(|| SimError::unknown("contact link", &c.link))?;
            model
                .frame_id(&c.frame)
                .ok_or_else(|| SimError::unknown("contact frame", &c.frame))
        })
        .collect()
}

/// Collision shapes of a URDF: `(link name, origin, shape)`: every
/// `<collision>`, and for the links of `visual_links` that have none, their
/// `<visual>` shapes.
fn collision_shapes(
    urdf: &str,
    visual_links: &[String],
) -> Result<Vec<(String, Se3, urdf_rs::Geometry)>, SimError> {
    let robot = urdf_rs::read_from_string(urdf)?;
    let mut out = Vec::new();
    for name in visual_links {
        if !robot.links.iter().any(|l| &l.name == name) {
            return Err(SimError::unknown("visual collider link (URDF link)", name));
        }
    }
    for l in &robot.links {
        let shapes: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)> =
            if l.collision.is_empty() && visual_links.contains(&l.name) {
                l.visual.iter().map(|v| (&v.origin, &v.geometry)).collect()
            } else {
                l.collision
                    .iter()
                    .map(|c| (&c.origin, &c.geometry))
                    .collect()
            };
        for (o, geometry) in shapes {
            out.push((
                l.name.clone(),
                Se3::from_xyz_rpy(o.xyz.0, o.rpy.0),
                geometry.clone(),
            ));
        }
    }
    Ok(out)
}

/// The robot's colliders (massless; friction of their contact body, 1
/// otherwise): every collision box and sphere of `urdf` (other shapes are
/// ignored) and the visual ones of `visual_links`. Returns the colliders of
/// each contact body and every collider with its URDF link.
#[allow(clippy::type_complexity)]
fn attach_colliders(
    model: &Model,
    urdf: &str,
    contacts: &[ContactBody],
    visual_links: &[String],
    tree: &mut RobotTree,
    colliders: &mut ColliderSet,
) -> Result<(Vec<Vec<ColliderHandle>>, Vec<(String, ColliderHandle)>), SimError> {
    let RobotTree {
        bodies,
        body_of_joint,
        body_offset,
        ..
    } = tree;
    let mut contact_colliders = vec![Vec::new(); contacts.len()];
    let mut shapes = Vec::new();
    for (link, origin, geom) in collision_shapes(urdf, visual_links)? {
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
        let k = contacts.iter().position(|c| c.link == link);
        let mu = k.and_then(|k| contacts.get(k)).map_or(1.0, |c| c.friction);
        let col = builder
            .position(pose_to_rapier(&x))
            .density(0.0)
            .friction(mu)
            .friction_combine_rule(CoefficientCombineRule::Min)
            .restitution(0.0)
            .build();
        let ch = colliders.insert_with_parent(col, h, bodies);
        if let Some(list) = k.and_then(|k| contact_colliders.get_mut(k)) {
            list.push(ch);
        }
        shapes.push((link, ch));
    }
    Ok((contact_colliders, shapes))
}

/// The ground plane through the origin, tilted by `[roll, pitch]`, as a
/// fixed thick box (if `ground`); returns its normal.
fn add_ground(
    ground: bool,
    [roll, pitch]: [f64; 2],
    bodies: &mut RigidBodySet,
    colliders: &mut ColliderSet,
) -> DVec3 {
    let tilt = DQuat::from_rotation_y(pitch) * DQuat::from_rotation_x(roll);
    if ground {
        let g = bodies.insert(RigidBodyBuilder::fixed().build());
        // A thick box whose top face is the plane through the origin.
        let col = ColliderBuilder::cuboid(50.0, 50.0, 0.5)
            .position(Pose::from_parts(tilt * DVec3::new(0.0, 0.0, -0.5), tilt))
            .friction(1e3)
            .restitution(0.0)
            .build();
        colliders.insert_with_parent(col, g, bodies);
    }
    tilt * DVec3::Z
}

impl MultibodySim {
    /// Builds the simulation of `model` (loaded from `urdf`, whose collision
    /// geometry is read here) with `settings`. The robot starts at the
    /// model's neutral configuration; call [`Self::set_state`].
    ///
    /// # Errors
    /// Invalid settings, a contact or visual-collider name the model or the
    /// URDF lacks, a URDF that does not parse, a model without joints.
    pub fn new(model: Model, urdf: &str, settings: MultibodySettings) -> Result<Self, SimError> {
        validate(&settings)?;
        let noise = settings.noise.map(SensorNoise::new).transpose()?;
        let mut tree = RobotTree::build(&model, settings.position_limits)?;
        let contact_frames = contact_frames(&model, &settings.contacts)?;
        let mut colliders = ColliderSet::new();
        let (contact_colliders, shapes) = attach_colliders(
            &model,
            urdf,
            &settings.contacts,
            &settings.visual_colliders,
            &mut tree,
            &mut colliders,
        )?;
        let ground_normal = add_ground(
            settings.ground,
            settings.ground_tilt,
            &mut tree.bodies,
            &mut colliders,
        );
        let params = IntegrationParameters {
            dt: settings.dt,
            num_solver_iterations: settings.solver_iterations,
            ..IntegrationParameters::default()
        };
        let nj_act = tree.joints.len();
        let torque_limit = DVector::from_iterator(
            nj_act,
            tree.joints.iter().map(|j| model.effort_limit[j.idx_v]),
        );
        let nc = settings.contacts.len();
        let mut sim = Self {
            floating: model.has_floating_base(),
            model,
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: tree.bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: tree.multibody_joints,
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            mb: tree.mb,
            body_of_joint: tree.body_of_joint,
            body_offset: tree.body_offset,
            joint_damping: vec![0.0; nj_act],
            joints: tree.joints,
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
            noise,
            settings,
        };
        sim.configure_joints()?;
        let q = sim.model.neutral();
        let v = DVector::zeros(sim.model.nv);
        sim.set_state(q.as_slice(), v.as_slice())?;
        Ok(sim)
    }

    /// Zeroes rapier's default multibody damping (0.1 on every angular DoF,
    /// the free root's included), then sets every joint's armature and
    /// viscous damping from the settings.
    fn configure_joints(&mut self) -> Result<(), SimError> {
        let (arm, damp) = (self.settings.armature, self.settings.joint_damping);
        self.multibody_mut()?.damping_mut().fill(0.0);
        for k in 0..self.joints.len() {
            self.set_armature(k, arm)?;
            self.set_damping(k, damp)?;
        }
        Ok(())
    }

    /// The bundled robot (`balance_core::robots::hoap2`) with
    /// [`MultibodySettings::hoap2`] modified by `edit`, standing in its
    /// nominal configuration ([`balance_core::robots::hoap2_nominal_q`]).
    ///
    /// # Errors
    /// As [`Self::new`] for the edited settings.
    pub fn hoap2(edit: impl FnOnce(&mut MultibodySettings)) -> Result<Self, SimError> {
        let model = balance_core::robots::hoap2().map_err(SimError::Model)?;
        let q = balance_core::robots::hoap2_nominal_q(&model)?;
        let mut s = MultibodySettings::hoap2();
        edit(&mut s);
        let mut sim = Self::new(model, balance_core::robots::HOAP2_URDF, s)?;
        let v = DVector::zeros(sim.model.nv);
        sim.set_state(q.as_slice(), v.as_slice())?;
        Ok(sim)
    }
}
