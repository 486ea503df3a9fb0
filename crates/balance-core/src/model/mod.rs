//! Rigid-body model of a humanoid (kinematic tree) and its dynamics, following
//! Pinocchio's `Model` / `Data` split.
//!
//! - [`Model`] is immutable: dimensions `nq`, `nv`, the joint tree (parents,
//!   placements, axes), body inertias (fixed URDF joints merged), limits,
//!   mimic tags, joint and frame names. Every URDF link is a [`Frame`].
//! - [`Data`] holds every buffer an algorithm writes; it is allocated once by
//!   [`Model::create_data`] and nothing in [`algorithms`] allocates afterwards.
//!
//! ## Conventions (exactly Pinocchio's)
//!
//! - `q = [base position (world, m), base quaternion (x, y, z, w), joints]`
//!   for a floating base (free flyer, joint 1 named `root_joint`); a fixed
//!   base has only joint coordinates. A continuous (unbounded revolute) joint
//!   has `nq = 2` (`cos`, `sin`) and `nv = 1`, as in Pinocchio.
//! - `v = [base linear velocity (base frame), base angular velocity (base
//!   frame), joint rates]`.
//! - Joint 0 is the universe; joints are numbered depth-first from the root
//!   link, a link's children in the byte order of their joint names (what
//!   Pinocchio's URDF parser does, through urdfdom's sorted joint map), and
//!   [`Model::joint_names`] lists the joints with coordinates in `q` order
//!   (after `root_joint`).
//! - Gravity `(0, 0, -9.81)` m/s^2 in the world frame.
//! - Jacobians are `6 x nv` with rows `[linear; angular]`.
//!
//! Used by sections 5.8-5.14 (momentum-based and whole-body balance control).

pub mod algorithms;
pub mod configuration;
mod error;
pub mod mixed;
mod trig;
#[cfg(feature = "urdf")]
mod urdf;

pub use algorithms::*;
pub use configuration::{difference, integrate, neutral};
pub use error::ModelError;
pub use mixed::{MixedDynamics, MixedTransform};
#[cfg(feature = "urdf")]
pub use urdf::UrdfOptions;

use crate::Vec3;
use crate::math::spatial::{Force, Inertia, Motion, Se3};
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector, Matrix3};

/// The type of a joint of the tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointType {
    /// The universe (joint 0 only): no coordinates.
    Universe,
    /// Free flyer (floating base): `nq = 7` (position, quaternion x y z w),
    /// `nv = 6` (linear, angular velocity in the base frame).
    FreeFlyer,
    /// Revolute about a unit axis of the joint frame: `nq = nv = 1` (rad).
    Revolute,
    /// Continuous (unbounded revolute): `nq = 2` (`cos`, `sin`), `nv = 1`.
    RevoluteUnbounded,
    /// Prismatic along a unit axis of the joint frame: `nq = nv = 1` (m).
    Prismatic,
}

impl JointType {
    /// Number of configuration coordinates.
    pub fn nq(self) -> usize {
        match self {
            JointType::Universe => 0,
            JointType::FreeFlyer => 7,
            JointType::RevoluteUnbounded => 2,
            JointType::Revolute | JointType::Prismatic => 1,
        }
    }
    /// Number of velocity coordinates.
    pub fn nv(self) -> usize {
        match self {
            JointType::Universe => 0,
            JointType::FreeFlyer => 6,
            JointType::Revolute | JointType::RevoluteUnbounded | JointType::Prismatic => 1,
        }
    }
}

/// One joint of the tree (joint frame = frame of its child link).
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name (URDF name; `universe` and `root_joint` for 0 and the free flyer).
    pub name: String,
    /// Joint type.
    pub kind: JointType,
    /// Parent joint index (0 for the universe itself).
    pub parent: usize,
    /// Placement of this joint's frame in the parent joint's frame at zero
    /// joint position (`parent_from_joint`, Pinocchio's `jointPlacements`).
    pub placement: Se3,
    /// Unit axis in the joint frame (revolute / prismatic), else zero.
    pub axis: Vec3,
    /// First index in `q`.
    pub idx_q: usize,
    /// First index in `v`.
    pub idx_v: usize,
    /// Inertia of the body carried by this joint (fixed-joint children
    /// merged), in the joint frame.
    pub inertia: Inertia,
}

/// A named frame rigidly attached to a joint (every URDF link is one).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Frame name (URDF link name).
    pub name: String,
    /// Joint the frame moves with.
    pub parent_joint: usize,
    /// Placement of the frame in its joint's frame (`joint_from_frame`).
    pub placement: Se3,
}

/// A URDF `<mimic>` tag, reported but not enforced: the joint keeps its own
/// DoF (Pinocchio's default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index of the mimicked joint.
    pub mimicked: usize,
    /// `q = multiplier * q_mimicked + offset`.
    pub multiplier: f64,
    /// Offset (rad or m).
    pub offset: f64,
}

/// Immutable kinematic tree with inertias (Pinocchio's `Model`).
#[derive(Debug, Clone)]
pub struct Model {
    /// Robot name.
    pub name: String,
    /// Number of configuration coordinates.
    pub nq: usize,
    /// Number of velocity coordinates (degrees of freedom).
    pub nv: usize,
    /// Joints, index 0 the universe, parents before children.
    pub joints: Vec<Joint>,
    /// Frames (every URDF link).
    pub frames: Vec<Frame>,
    /// Lower position limits per `q` coordinate (`-inf` where none).
    pub lower_position_limit: Vec<f64>,
    /// Upper position limits per `q` coordinate (`+inf` where none).
    pub upper_position_limit: Vec<f64>,
    /// Velocity limits per `v` coordinate (rad/s or m/s; `inf` where none).
    pub velocity_limit: Vec<f64>,
    /// Effort limits per `v` coordinate (N m or N; `inf` where none).
    pub effort_limit: Vec<f64>,
    /// Mimic tags per joint (`None` for most).
    pub mimics: Vec<Option<Mimic>>,
    /// Gravity in the world frame (m/s^2), `(0, 0, -9.81)`.
    pub gravity: Vec3,
    /// Index of the first joint of [`Model::joint_names`].
    pub(crate) first_actuated: usize,
}

impl Model {
    /// Number of joints including the universe (Pinocchio's `njoints`).
    pub fn njoints(&self) -> usize {
        self.joints.len()
    }

    /// Whether joint 1 is a free flyer.
    pub fn has_floating_base(&self) -> bool {
        self.joints
            .get(1)
            .is_some_and(|j| j.kind == JointType::FreeFlyer)
    }

    /// Names of the joints with coordinates after the base, in `q[7:]` /
    /// `v[6:]` order (or `q` / `v` order for a fixed base).
    pub fn joint_names(&self) -> impl ExactSizeIterator<Item = &str> + '_ {
        self.joints
            .get(self.first_actuated..)
            .unwrap_or(&[])
            .iter()
            .map(|j| j.name.as_str())
    }

    /// Index of the joint called `name`.
    pub fn joint_id(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Index of the frame called `name` (a URDF link name).
    pub fn frame_id(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// Total mass (kg) of the moving bodies (the universe's excluded).
    pub fn total_mass(&self) -> f64 {
        self.joints.iter().skip(1).map(|j| j.inertia.mass).sum()
    }

    /// The neutral configuration (zero joints, identity base quaternion,
    /// `cos = 1, sin = 0` for continuous joints).
    pub fn neutral(&self) -> DVector<f64> {
        let mut q = DVector::zeros(self.nq);
        configuration::neutral(self, q.as_mut_slice());
        q
    }

    /// Allocates the [`Data`] of this model (Pinocchio's `createData`).
    pub fn create_data(&self) -> Data {
        Data::new(self)
    }

    /// Builds a model from joints (index 0 the universe, parents before
    /// children) and frames; `idx_q`/`idx_v` are recomputed. Used by the URDF
    /// loader and by tests building trees by hand.
    pub fn from_parts(
        name: String,
        mut joints: Vec<Joint>,
        frames: Vec<Frame>,
    ) -> Result<Model, ModelError> {
        let (mut nq, mut nv) = (0, 0);
        let mut first_actuated = 1;
        for (i, j) in joints.iter_mut().enumerate() {
            if i == 0 {
                if j.kind != JointType::Universe {
                    return Err(ModelError::InvalidTree {
                        reason: "joint 0 must be the universe",
                    });
                }
                continue;
            }
            if j.parent >= i {
                return Err(ModelError::InvalidTree {
                    reason: "a joint's parent must come before it",
                });
            }
            match j.kind {
                JointType::Universe => {
                    return Err(ModelError::InvalidTree {
                        reason: "only joint 0 may be the universe",
                    });
                }
                JointType::FreeFlyer => {
                    if i != 1 || j.parent != 0 {
                        return Err(ModelError::FloatingJointInTree {
                            joint: j.name.clone(),
                        });
                    }
                    first_actuated = 2;
                }
                _ => {
                    let n = j.axis.norm();
                    if n.is_nan() || n <= 1e-12 || !n.is_finite() {
                        return Err(ModelError::InvalidAxis {
                            joint: j.name.clone(),
                        });
                    }
                    j.axis /= n;
                }
            }
            j.idx_q = nq;
            j.idx_v = nv;
            nq += j.kind.nq();
            nv += j.kind.nv();
        }
        if frames.iter().any(|f| f.parent_joint >= joints.len()) {
            return Err(ModelError::InvalidTree {
                reason: "frame parent joint out of range",
            });
        }
        let nj = joints.len();
        Ok(Model {
            name,
            nq,
            nv,
            joints,
            frames,
            lower_position_limit: vec![f64::NEG_INFINITY; nq],
            upper_position_limit: vec![f64::INFINITY; nq],
            velocity_limit: vec![f64::INFINITY; nv],
            effort_limit: vec![f64::INFINITY; nv],
            mimics: vec![None; nj],
            gravity: Vec3::new(0.0, 0.0, -crate::GRAVITY),
            first_actuated,
        })
    }
}

/// Every buffer the algorithms of [`algorithms`] write (Pinocchio's `Data`),
/// allocated once from a [`Model`]. Field names say the frame: `world_from_joint`
/// is Pinocchio's `oMi`, `parent_from_joint` its `liMi`.
#[derive(Debug, Clone)]
pub struct Data {
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    /// `liMi`: joint frame in its parent's frame at the last configuration.
    pub parent_from_joint: Vec<Se3>,
    /// `oMi`: joint frame in the world.
    pub world_from_joint: Vec<Se3>,
    /// `oMf`: frame placements in the world.
    pub world_from_frame: Vec<Se3>,
    /// Joint twists in the joint frames.
    pub joint_velocity: Vec<Motion>,
    /// Joint spatial accelerations in the joint frames (RNEA: with `-g`).
    pub joint_acceleration: Vec<Motion>,
    /// Joint wrenches in the joint frames (RNEA).
    pub joint_force: Vec<Force>,
    /// Composite rigid-body inertia of the whole robot in the world frame
    /// (entry 0, written by [`crba`], [`centroidal_momentum_matrix`] and
    /// [`centroidal_dynamics`]); the other entries are not written (the
    /// algorithms keep the per-subtree composites in an internal
    /// origin-referenced form).
    pub composite_inertia_world: Vec<Inertia>,
    /// Composite inertias of the subtrees, world frame, about the world origin.
    pub(crate) composite_origin: Vec<algorithms::OriginInertia>,
    /// CRBA: momentum `Y_i J_k` of each velocity column (world, origin).
    pub(crate) column_forces: Vec<Force>,
    /// Number of velocity coordinates of each joint's subtree.
    pub(crate) nv_subtree: Vec<usize>,
    /// Number of joints of each joint's subtree (itself included).
    pub(crate) subtree_size: Vec<usize>,
    /// Joint Jacobian columns: motion of each DoF, world frame at the world
    /// origin (Pinocchio's `data.J`, `WORLD`).
    pub joint_jacobian_columns: Vec<Motion>,
    /// Subtree masses (kg); entry 0 is the total mass.
    pub subtree_mass: Vec<f64>,
    /// Subtree mass-weighted CoM sums `sum m_k c_k` in the world (kg m).
    pub subtree_mass_com: Vec<Vec3>,
    /// Output: joint torques of [`rnea`] / [`nonlinear_effects`] /
    /// [`gravity_torques`] (`nv`).
    pub tau: DVector<f64>,
    /// Output: nonlinear effects `h(q, v)` (`nv`).
    pub nle: DVector<f64>,
    /// Output: generalized gravity `g(q)` (`nv`).
    pub gravity_torque: DVector<f64>,
    /// Output: joint-space inertia matrix `M(q)` (`nv x nv`).
    pub mass_matrix: DMatrix<f64>,
    /// Cholesky factor workspace (`nv x nv`, lower triangle).
    pub(crate) cholesky: DMatrix<f64>,
    /// Output: accelerations of [`forward_dynamics`] (`nv`).
    pub ddq: DVector<f64>,
    /// Output: a frame Jacobian (`6 x nv`).
    pub frame_jacobian: DMatrix<f64>,
    /// Output: CoM Jacobian (`3 x nv`, world axes).
    pub com_jacobian: DMatrix<f64>,
    /// Output: centroidal momentum matrix `A_G` (`6 x nv`).
    pub centroidal_momentum_matrix: DMatrix<f64>,
    /// Output: center of mass in the world (m).
    pub com: Vec3,
    /// Output: CoM velocity in the world (m/s).
    pub com_velocity: Vec3,
}

impl Data {
    /// Allocates every buffer for `model`.
    pub fn new(model: &Model) -> Data {
        let nj = model.njoints();
        let nv = model.nv;
        Data {
            nq: model.nq,
            nv,
            parent_from_joint: vec![Se3::IDENTITY; nj],
            world_from_joint: vec![Se3::IDENTITY; nj],
            world_from_frame: vec![Se3::IDENTITY; model.frames.len()],
            joint_velocity: vec![Motion::ZERO; nj],
            joint_acceleration: vec![Motion::ZERO; nj],
            joint_force: vec![Force::ZERO; nj],
            composite_inertia_world: vec![Inertia::ZERO; nj],
            composite_origin: vec![algorithms::OriginInertia::ZERO; nj],
            column_forces: vec![Force::ZERO; nv],
            nv_subtree: vec![0; nj],
            subtree_size: vec![0; nj],
            joint_jacobian_columns: vec![Motion::ZERO; nv],
            subtree_mass: vec![0.0; nj],
            subtree_mass_com: vec![Vec3::zeros(); nj],
            tau: DVector::zeros(nv),
            nle: DVector::zeros(nv),
            gravity_torque: DVector::zeros(nv),
            mass_matrix: DMatrix::zeros(nv, nv),
            cholesky: DMatrix::zeros(nv, nv),
            ddq: DVector::zeros(nv),
            frame_jacobian: DMatrix::zeros(6, nv),
            com_jacobian: DMatrix::zeros(3, nv),
            centroidal_momentum_matrix: DMatrix::zeros(6, nv),
            com: Vec3::zeros(),
            com_velocity: Vec3::zeros(),
        }
    }
}

/// A rotational inertia tensor from URDF's six numbers.
pub fn inertia_tensor(ixx: f64, ixy: f64, ixz: f64, iyy: f64, iyz: f64, izz: f64) -> Matrix3<f64> {
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}
