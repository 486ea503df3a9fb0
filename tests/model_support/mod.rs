//! Shared helpers of the `model_*` integration tests: small hand-written
//! URDFs, the external humanoid URDFs, seeded random states and finite
//! differences.
#![allow(dead_code)]

use balance_core::model::{Model, UrdfOptions, integrate};
use nalgebra::DVector;
use std::path::PathBuf;

/// Link with a box-like inertia.
pub fn link(name: &str, mass: f64, com: [f64; 3], i: [f64; 3]) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{} {} {}" rpy="0.1 -0.2 0.3"/><mass value="{mass}"/><inertia ixx="{}" ixy="0.0001" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial></link>"#,
        com[0], com[1], com[2], i[0], i[1], i[2]
    )
}

/// Joint with origin and axis.
pub fn joint(
    name: &str,
    kind: &str,
    parent: &str,
    child: &str,
    xyz: [f64; 3],
    axis: [f64; 3],
) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><origin xyz="{} {} {}" rpy="0.05 0.1 -0.2"/><axis xyz="{} {} {}"/><limit lower="-2" upper="2" effort="10" velocity="5"/></joint>"#,
        xyz[0], xyz[1], xyz[2], axis[0], axis[1], axis[2]
    )
}

/// Planar pendulum: point-like mass `m` at distance `l` below a revolute
/// joint about y (link inertia `i_c` about its CoM on the y axis).
pub fn pendulum_urdf(m: f64, l: f64, i_c: f64) -> String {
    format!(
        r#"<robot name="pendulum">
<link name="world"/>
<link name="arm"><inertial><origin xyz="0 0 {}"/><mass value="{m}"/><inertia ixx="{i_c}" ixy="0" ixz="0" iyy="{i_c}" iyz="0" izz="{i_c}"/></inertial></link>
<joint name="hinge" type="revolute"><parent link="world"/><child link="arm"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="5" velocity="4"/></joint>
</robot>"#,
        -l
    )
}

/// Planar double pendulum about y: links of mass m1, m2, CoM at lc1, lc2
/// below their joints, second joint at l1 below the first; inertias about
/// the CoMs i1, i2 (about y).
pub fn double_pendulum_urdf(
    m1: f64,
    m2: f64,
    l1: f64,
    lc1: f64,
    lc2: f64,
    i1: f64,
    i2: f64,
) -> String {
    format!(
        r#"<robot name="double_pendulum">
<link name="world"/>
<link name="upper"><inertial><origin xyz="0 0 {}"/><mass value="{m1}"/><inertia ixx="{i1}" ixy="0" ixz="0" iyy="{i1}" iyz="0" izz="{i1}"/></inertial></link>
<link name="lower"><inertial><origin xyz="0 0 {}"/><mass value="{m2}"/><inertia ixx="{i2}" ixy="0" ixz="0" iyy="{i2}" iyz="0" izz="{i2}"/></inertial></link>
<link name="tip"/>
<joint name="shoulder" type="revolute"><parent link="world"/><child link="upper"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="5" velocity="4"/></joint>
<joint name="elbow" type="revolute"><parent link="upper"/><child link="lower"/><origin xyz="0 0 {}"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="5" velocity="4"/></joint>
<joint name="tip_fixed" type="fixed"><parent link="lower"/><child link="tip"/><origin xyz="0 0 -0.4"/></joint>
</robot>"#,
        -lc1, -lc2, -l1
    )
}

/// A small tree exercising every joint type: revolute, continuous,
/// prismatic, fixed (with a massive fixed child), skew axes.
pub fn small_tree_urdf() -> String {
    let mut s = String::from(r#"<robot name="small">"#);
    s += &link("base", 3.0, [0.01, 0.02, -0.03], [0.05, 0.06, 0.07]);
    s += &link("thigh", 1.2, [0.0, 0.01, -0.1], [0.02, 0.021, 0.005]);
    s += &link("shin", 0.8, [0.01, 0.0, -0.12], [0.015, 0.014, 0.004]);
    s += &link("foot", 0.4, [0.03, 0.0, -0.01], [0.001, 0.002, 0.0025]);
    s += &link("wheel", 0.3, [0.0, 0.0, 0.0], [0.001, 0.001, 0.0015]);
    s += &link("slider", 0.5, [0.0, 0.05, 0.0], [0.002, 0.001, 0.002]);
    s += &link("camera", 0.2, [0.02, 0.0, 0.0], [0.0004, 0.0003, 0.0003]);
    s += r#"<link name="sole"/>"#;
    s += &joint(
        "hip",
        "revolute",
        "base",
        "thigh",
        [0.0, 0.1, -0.05],
        [0.0, 1.0, 0.0],
    );
    s += &joint(
        "knee",
        "revolute",
        "thigh",
        "shin",
        [0.0, 0.0, -0.3],
        [0.2, 1.0, 0.1],
    );
    s += &joint(
        "ankle",
        "revolute",
        "shin",
        "foot",
        [0.0, 0.0, -0.3],
        [1.0, 0.0, 0.0],
    );
    s += r#"<joint name="sole_fixed" type="fixed"><parent link="foot"/><child link="sole"/><origin xyz="0.02 0 -0.04" rpy="0 0 0.3"/></joint>"#;
    s += &joint(
        "wheel_joint",
        "continuous",
        "base",
        "wheel",
        [0.1, -0.1, 0.0],
        [0.0, 0.0, 1.0],
    );
    s += &joint(
        "slide",
        "prismatic",
        "base",
        "slider",
        [0.0, 0.0, 0.2],
        [0.3, 0.0, 1.0],
    );
    s += r#"<joint name="camera_mount" type="fixed"><parent link="slider"/><child link="camera"/><origin xyz="0.05 0 0.1" rpy="0.2 0 0"/></joint>"#;
    s += "</robot>";
    s
}

/// Directory holding example-robot-data's robots: `BALANCE_TEST_ROBOTS` or
/// the default cache path. `None` (and a loud message) when missing and
/// `BALANCE_SKIP_EXTERNAL_ROBOTS=1`; panics with instructions otherwise.
pub fn robots_dir() -> Option<PathBuf> {
    let dir = std::env::var("BALANCE_TEST_ROBOTS").unwrap_or_else(|_| {
        // Where `scripts/fetch-test-robots` extracts them.
        let home = std::env::var("HOME").unwrap_or_default();
        format!(
            "{home}/.cache/humanoid-balance/example-robot-data/cmeel.prefix/share/example-robot-data/robots"
        )
    });
    let p = PathBuf::from(&dir);
    if p.is_dir() {
        return Some(p);
    }
    if std::env::var("BALANCE_SKIP_EXTERNAL_ROBOTS").as_deref() == Ok("1") {
        eprintln!(
            "!!!!! SKIPPING external-robot tests: {dir} not found and BALANCE_SKIP_EXTERNAL_ROBOTS=1 !!!!!"
        );
        return None;
    }
    panic!(
        "external robot URDFs not found at {dir}. Get them with \
         `scripts/fetch-test-robots` (prints the directory to set as BALANCE_TEST_ROBOTS) \
         (or set BALANCE_SKIP_EXTERNAL_ROBOTS=1 to skip these tests)"
    );
}

/// The external humanoids (relative paths under [`robots_dir`]).
pub const HUMANOIDS: [&str; 5] = [
    "g1_description/urdf/g1_29dof_rev_1_0.urdf",
    "talos_data/robots/talos_reduced.urdf",
    "icub_description/robots/icub_reduced.urdf",
    "romeo_description/urdf/romeo_small.urdf",
    "simple_humanoid_description/urdf/simple_humanoid.urdf",
];

/// Loads the external humanoids with a floating base (empty if skipped).
pub fn humanoids() -> Vec<(String, Model)> {
    let Some(dir) = robots_dir() else {
        return Vec::new();
    };
    HUMANOIDS
        .iter()
        .map(|rel| {
            // Romeo's RShoulderYawLink violates the triangle inequality.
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

#[path = "../random/mod.rs"]
mod random;
pub use random::Rng;

/// Random model states from the shared stream.
impl Rng {
    /// `n` numbers uniform in `[-scale, scale)`.
    pub fn vector(&mut self, n: usize, scale: f64) -> DVector<f64> {
        DVector::from_fn(n, |_, _| scale * self.next())
    }
    /// A random configuration: `neutral (+) random v`.
    pub fn config(&mut self, model: &Model) -> DVector<f64> {
        let q0 = model.neutral();
        let dv = self.vector(model.nv, 1.0);
        let mut q = q0.clone();
        integrate(model, q0.as_slice(), dv.as_slice(), 1.0, q.as_mut_slice()).unwrap();
        q
    }
}

/// `q (+) v dt`.
pub fn step(model: &Model, q: &DVector<f64>, v: &DVector<f64>, dt: f64) -> DVector<f64> {
    let mut out = q.clone();
    integrate(model, q.as_slice(), v.as_slice(), dt, out.as_mut_slice()).unwrap();
    out
}

/// Max absolute entry of a difference.
pub fn max_abs<'a>(
    a: impl IntoIterator<Item = &'a f64>,
    b: impl IntoIterator<Item = &'a f64>,
) -> f64 {
    a.into_iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
