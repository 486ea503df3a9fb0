//! The robots of the tests: the bundled HOAP-2-like robot standing on both
//! soles ([`Hoap2Stance`]), the real humanoids of PyPI's example-robot-data
//! (found through `BALANCE_TEST_ROBOTS`, fetched by
//! `scripts/fetch-test-robots`), and the named model lists the dynamics
//! identities run over.

use std::path::PathBuf;

use balance_core::Vec3;
use balance_core::contact::ContactSet;
use balance_core::math::spatial::SpatialVector;
use balance_core::model::{
    Data, MixedTransform, Model, ReferenceFrame, UrdfOptions, center_of_mass,
    centroidal_momentum_matrix, frame_jacobian,
};
use balance_core::robots::{HOAP2_SOLE_FRAMES, hoap2, hoap2_nominal_q};
use balance_core::wholebody::{SimpleBalanceController, SimpleBalanceSettings};
use nalgebra::{DVector, Matrix3};

use crate::Rng;
use crate::contacts::{contact_set, foot};
use crate::urdf::{double_pendulum_urdf, small_tree_urdf};

/// The external humanoids, relative to [`robots_dir`]: Unitree G1 (29 DoF),
/// Talos reduced, iCub reduced, Romeo (small), simple_humanoid.
pub const HUMANOIDS: [&str; 5] = [
    "g1_description/urdf/g1_29dof_rev_1_0.urdf",
    "talos_data/robots/talos_reduced.urdf",
    "icub_description/robots/icub_reduced.urdf",
    "romeo_description/urdf/romeo_small.urdf",
    "simple_humanoid_description/urdf/simple_humanoid.urdf",
];

/// Where example-robot-data's robots are expected: `BALANCE_TEST_ROBOTS`,
/// or where `scripts/fetch-test-robots` extracts them under `$HOME/.cache`.
/// Not checked (the benches skip a robot that is not there).
pub fn robots_path() -> PathBuf {
    std::env::var("BALANCE_TEST_ROBOTS")
        .unwrap_or_else(|_| {
            let home = std::env::var("HOME").unwrap_or_default();
            format!(
                "{home}/.cache/humanoid-balance/example-robot-data/cmeel.prefix/share/example-robot-data/robots"
            )
        })
        .into()
}

/// [`robots_path`], checked: `None` (and a loud message) when it is missing
/// and `BALANCE_SKIP_EXTERNAL_ROBOTS=1`.
///
/// # Panics
/// When the directory is missing and the skip is not asked for, with the
/// instructions to fetch the robots.
pub fn robots_dir() -> Option<PathBuf> {
    let p = robots_path();
    if p.is_dir() {
        return Some(p);
    }
    crate::skip_or_fail(
        "BALANCE_SKIP_EXTERNAL_ROBOTS",
        &format!("external-robot tests: {} not found", p.display()),
        &format!(
            "external robot URDFs not found at {}. Get them with `scripts/fetch-test-robots` \
             (prints the directory to set as BALANCE_TEST_ROBOTS)",
            p.display()
        ),
    )
}

/// The external humanoids with a floating base, named by their relative
/// path (empty if skipped). Romeo's `RShoulderYawLink` violates the
/// triangle inequality: it loads with the check off, as Pinocchio loads it.
pub fn humanoids() -> Vec<(String, Model)> {
    let Some(dir) = robots_dir() else {
        return Vec::new();
    };
    HUMANOIDS
        .iter()
        .map(|rel| {
            let opts = UrdfOptions {
                floating_base: true,
                check_triangle_inequality: !rel.starts_with("romeo"),
            };
            let m = Model::from_urdf_file_with(dir.join(rel), &opts)
                .unwrap_or_else(|e| panic!("{rel}: {e}"));
            (rel.to_string(), m)
        })
        .collect()
}

/// The model of [`small_tree_urdf`], with or without a floating base.
pub fn small_tree(floating_base: bool) -> Model {
    Model::from_urdf_str(&small_tree_urdf(), floating_base).expect("the small tree loads")
}

/// The floating-base models: the small tree, the bundled robot, then the
/// external humanoids.
pub fn floating_models() -> Vec<(String, Model)> {
    let mut v = vec![
        ("small floating".to_string(), small_tree(true)),
        (
            "bundled hoap2".to_string(),
            hoap2().expect("the bundled robot loads"),
        ),
    ];
    v.extend(humanoids());
    v
}

/// Every test model: the fixed-base small tree and double pendulum, then
/// the [`floating_models`].
pub fn all_models() -> Vec<(String, Model)> {
    let pendulum = double_pendulum_urdf(1.0, 0.7, 0.5, 0.2, 0.3, 0.01, 0.02);
    let mut v = vec![
        ("small fixed".to_string(), small_tree(false)),
        (
            "double pendulum".to_string(),
            Model::from_urdf_str(&pendulum, false).expect("the double pendulum loads"),
        ),
    ];
    v.extend(floating_models());
    v
}

/// The named `models`, each with its data and the stream of `seed`
/// (restarted per model, so that a model's draws do not depend on the
/// list): the loop of a property checked over several models.
pub fn each_model(
    models: Vec<(String, Model)>,
    seed: u64,
) -> impl Iterator<Item = (String, Model, Data, Rng)> {
    models.into_iter().map(move |(name, model)| {
        let data = model.create_data();
        (name, model, data, Rng::new(seed))
    })
}

/// The bundled robot on both soles: model, data, configuration, the sole
/// frames ([`HOAP2_SOLE_FRAMES`]: slot 0 the left sole, slot 1 the right)
/// and their two plane contacts ([`foot`]), left at the origin: the
/// controller under test places them from the kinematics (its
/// `poses_from_kinematics`).
pub struct Hoap2Stance {
    /// The bundled robot.
    pub model: Model,
    /// Its data.
    pub data: Data,
    /// The configuration (Pinocchio's convention).
    pub q: DVector<f64>,
    /// Frame ids of the left and right soles.
    pub frames: [usize; 2],
    /// The two sole contacts, poses not set.
    pub set: ContactSet<2>,
}

impl Hoap2Stance {
    /// In the nominal configuration (`hoap2_nominal_q`).
    pub fn nominal() -> Self {
        Self::with_joints(&[])
    }

    /// The nominal configuration with the named joints at the given angles
    /// (rad).
    pub fn with_joints(angles: &[(&str, f64)]) -> Self {
        let model = hoap2().expect("the bundled robot loads");
        let data = model.create_data();
        let mut q = hoap2_nominal_q(&model).expect("the nominal configuration");
        for &(name, a) in angles {
            let j = model
                .joint_id(name)
                .unwrap_or_else(|| panic!("joint {name}"));
            q[model.joints[j].idx_q] = a;
        }
        let frames = HOAP2_SOLE_FRAMES.map(|n| model.frame_id(n).expect("sole frame"));
        let set = contact_set([foot(0.0, 0.0); 2]);
        Self {
            model,
            data,
            q,
            frames,
            set,
        }
    }

    /// The simple balance controller of Fig. 5.25 (5.128) on the two soles,
    /// having placed the contacts at the soles' poses at [`Self::q`] (its
    /// `poses_from_kinematics`).
    pub fn balance_controller(
        &mut self,
        settings: SimpleBalanceSettings<2>,
    ) -> SimpleBalanceController<2> {
        let mut ctrl = SimpleBalanceController::new(&self.model, self.frames, settings)
            .expect("valid settings");
        ctrl.poses_from_kinematics(self.q.as_slice(), &mut self.set)
            .expect("the soles' poses");
        ctrl
    }

    /// The base rotation (world from base) at [`Self::q`].
    pub fn base_rotation(&mut self) -> Matrix3<f64> {
        let mut t = MixedTransform::new(&self.model).expect("floating base");
        t.update(&self.model, &mut self.data, self.q.as_slice())
            .expect("the transform");
        *t.base_rotation()
    }

    /// The twist `[v; omega]` (world axes, at the frame origin) of frame
    /// `frame` for the generalized velocity `v` at [`Self::q`].
    pub fn frame_twist(&mut self, frame: usize, v: &DVector<f64>) -> SpatialVector {
        let q = self.q.as_slice();
        let j = frame_jacobian(
            &self.model,
            &mut self.data,
            q,
            frame,
            ReferenceFrame::LocalWorldAligned,
        )
        .expect("frame Jacobian");
        SpatialVector::from_column_slice((j * v).as_slice())
    }

    /// The centroidal momentum `[P; L]` (about the CoM, world axes) of the
    /// generalized velocity `v` at [`Self::q`].
    pub fn momentum(&mut self, v: &DVector<f64>) -> SpatialVector {
        let a = centroidal_momentum_matrix(&self.model, &mut self.data, self.q.as_slice())
            .expect("centroidal momentum matrix");
        SpatialVector::from_column_slice((a * v).as_slice())
    }

    /// The CoM (m, world) at [`Self::q`].
    pub fn com(&mut self) -> Vec3 {
        *center_of_mass(&self.model, &mut self.data, self.q.as_slice()).expect("CoM")
    }
}
