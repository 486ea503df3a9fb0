//! The bundled robot: a small humanoid with parameters like the Fujitsu
//! HOAP-2 the chapter simulates (footnote to data set (5.17), section 5.10.4).
//!
//! 25 actuated DoF (6 per leg, 4 per arm, waist yaw, neck yaw and pitch, one
//! gripper per hand), 7.000 kg, 0.527 m tall in the nominal stance. The
//! numbers the chapter gives are matched exactly: CoM height 0.279 m above
//! the soles in the nominal stance (data set (5.17)) and the foot BoS
//! `(l_x^max, l_x^min, l_y^max, l_y^min) = (58, -40, 31.5, -31.5)` mm about
//! the ankle (5.10.4). Every other number (link boxes, masses, limits) is a
//! documented design of ours: see `crates/balance-core/robots/README.md`.
//!
//! Plain numbers need no feature: the constants below, the foot polygon
//! [`hoap2_foot_bos`] and the chapter's data set [`DataSet`] (5.17) of the
//! reduced models (LIP, IP, LRWP), which build `no_std`. The model itself
//! (`hoap2`, `hoap2_nominal_q`) needs the `urdf` feature.
//!
//! Frames (URDF links without inertia, attached by fixed joints):
//! [`HOAP2_SOLE_FRAMES`] (ankle projection on the sole plane, where the BoS
//! is expressed), [`HOAP2_ANKLE_FRAMES`] (ankle joint centers, 0.040 m above
//! the soles) and [`HOAP2_HAND_CONTACT_FRAMES`] (center of each hand's end
//! face). Every other URDF link is a frame too.
//!
//! ```
//! use balance_core::robots::DataSet;
//!
//! // Data set (5.17): omega = sqrt(g / z_g) is computed (5.9297 1/s; the
//! // printed 5.94 is a rounding slip, docs/errata.md).
//! let data = DataSet::hoap2();
//! assert_eq!(data.z_g, 0.279);
//! assert!((data.omega() - 5.9297).abs() < 1e-4);
//! ```
use crate::Result;
use crate::math::ConvexPolygon;
#[cfg(feature = "urdf")]
use crate::{
    Error,
    model::{JointType, Model, ModelError},
};
#[cfg(feature = "urdf")]
use nalgebra::DVector;

/// The bundled robot's URDF text (`robots/hoap2.urdf`), root link `pelvis`.
pub const HOAP2_URDF: &str = include_str!("../robots/hoap2.urdf");

/// CoM height above the soles in the nominal stance (m), data set (5.17).
pub const HOAP2_COM_HEIGHT: f64 = 0.279;

/// Foot BoS about the sole frame (= about the ankle projection),
/// `[x_min, x_max, y_min, y_max]` in m: the (58, -40, 31.5, -31.5) mm of
/// section 5.10.4, x forward, y left, identical for both feet.
pub const HOAP2_FOOT_BOS: [f64; 4] = [-0.040, 0.058, -0.0315, 0.0315];

/// Height of the ankle joint center above the sole (m).
pub const HOAP2_ANKLE_HEIGHT: f64 = 0.040;

/// Lateral distance between the two sole frames in the nominal stance (m);
/// the soles are at world `(0, +-0.044, 0)`.
pub const HOAP2_FEET_SEPARATION: f64 = 0.088;

/// Total mass of the bundled robot (kg).
pub const HOAP2_MASS: f64 = 7.0;

/// Sole frames `[left, right]`: on the sole plane under the ankle joint
/// center, axes parallel to the foot; the BoS [`HOAP2_FOOT_BOS`] is
/// expressed in them.
pub const HOAP2_SOLE_FRAMES: [&str; 2] = ["l_sole", "r_sole"];

/// Ankle frames `[left, right]`: at the ankle joint center (intersection of
/// the ankle pitch and roll axes), axes parallel to the foot.
pub const HOAP2_ANKLE_FRAMES: [&str; 2] = ["l_ankle", "r_ankle"];

/// Hand contact frames `[left, right]`: center of the end face of each hand
/// (its `-z` face with the arm hanging), axes parallel to the hand.
pub const HOAP2_HAND_CONTACT_FRAMES: [&str; 2] = ["l_hand_contact", "r_hand_contact"];

/// Joint angles (rad) of the nominal standing configuration that are not
/// zero; every other joint is zero (arms hanging, legs straight in the
/// frontal plane). Knees bent, feet flat: `ankle_pitch = -(hip_pitch + knee)`.
/// Solved so that the CoM is 0.279 m above the soles (data set (5.17)) and
/// over the midpoint between the ankles.
pub const HOAP2_NOMINAL_JOINT_ANGLES: [(&str, f64); 6] = [
    ("l_hip_pitch", -0.345_081_351),
    ("l_knee", 0.646_665_064),
    ("l_ankle_pitch", -0.301_583_713),
    ("r_hip_pitch", -0.345_081_351),
    ("r_knee", 0.646_665_064),
    ("r_ankle_pitch", -0.301_583_713),
];

/// Base (pelvis) position in the world (m) in the nominal stance, with the
/// identity orientation: it puts both sole frames at `z = 0`, at
/// `x = 0`, `y = +-0.044`.
pub const HOAP2_NOMINAL_BASE_POSITION: [f64; 3] = [-0.004_330_244, 0.0, 0.309_071_097];

/// Loads the bundled robot with a floating base (free flyer `root_joint` on
/// `pelvis`): `nq = 32`, `nv = 31` (25 actuated joints).
///
/// ```
/// use balance_core::model::center_of_mass;
/// use balance_core::robots::{hoap2, hoap2_nominal_q};
///
/// let model = hoap2().unwrap();
/// let mut data = model.create_data();
/// let q = hoap2_nominal_q(&model).unwrap();
/// let com = center_of_mass(&model, &mut data, q.as_slice()).unwrap();
/// assert!((com.z - 0.279).abs() < 1e-6); // data set (5.17)
/// ```
#[cfg(feature = "urdf")]
pub fn hoap2() -> core::result::Result<Model, ModelError> {
    Model::from_urdf_str(HOAP2_URDF, true)
}

/// The nominal standing configuration of the bundled robot in Pinocchio's
/// convention `q = [base position, base quaternion (x, y, z, w), joints]`
/// (length `model.nq`): base at [`HOAP2_NOMINAL_BASE_POSITION`] with the
/// identity orientation, joints set by name from
/// [`HOAP2_NOMINAL_JOINT_ANGLES`] (so the joint order of `model` does not
/// matter), every other joint at its neutral value. For a fixed-base model
/// only the joints are set.
///
/// Errors: [`Error::InvalidSetting`] naming the joint if `model` lacks one of
/// the nominal joints or it is not a revolute joint (i.e. `model` is not the
/// bundled robot).
#[cfg(feature = "urdf")]
pub fn hoap2_nominal_q(model: &Model) -> Result<DVector<f64>> {
    let mut q = model.neutral();
    if model.has_floating_base() {
        let base = model
            .joints
            .get(1)
            .ok_or(Error::InvalidSetting {
                name: "root_joint",
                reason: "floating-base model without a base joint",
            })?
            .idx_q;
        for (k, x) in HOAP2_NOMINAL_BASE_POSITION.iter().enumerate() {
            if let Some(c) = q.get_mut(base + k) {
                *c = *x;
            }
        }
    }
    for (name, angle) in HOAP2_NOMINAL_JOINT_ANGLES {
        let joint = model
            .joint_id(name)
            .and_then(|id| model.joints.get(id))
            .filter(|j| j.kind == JointType::Revolute)
            .ok_or(Error::InvalidSetting {
                name,
                reason: "no revolute joint of this name in the model (not the bundled HOAP-2)",
            })?;
        let c = q.get_mut(joint.idx_q).ok_or(Error::InvalidSetting {
            name,
            reason: "joint coordinate index outside q",
        })?;
        *c = angle;
    }
    Ok(q)
}

/// The foot BoS [`HOAP2_FOOT_BOS`] as a polygon in the sole frame (m), for
/// the CoP-in-BoS constraint (4.32).
pub fn hoap2_foot_bos() -> Result<ConvexPolygon> {
    let [x_min, x_max, y_min, y_max] = HOAP2_FOOT_BOS;
    Ok(ConvexPolygon::rectangle(x_min, x_max, y_min, y_max)?)
}

/// Half foot length `l_f` of the 1D models in data set (5.17), m: the BoS
/// `-l_f <= x_p <= l_f` of (5.2) (the 5.10.4 foot is 98 mm long; see
/// `docs/errata.md`).
pub const HOAP2_HALF_FOOT_LENGTH: f64 = 0.096;

/// Largest reaction-wheel (centroidal) moment `m_c^max` of the LRWP in
/// Fig. 5.13, N m.
pub const HOAP2_MOMENT_MAX: f64 = 2.0;

/// The HOAP-2 data set of the chapter for the reduced models (LIP (5.15),
/// IP, 3D LIP, LRWP (5.58)-(5.62)): data set (5.17) and the foot of 5.10.4.
/// Plain numbers (no model, no feature).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DataSet {
    /// Constant CoM height `z_g` of the LIP, in m (5.17: 0.279).
    pub z_g: f64,
    /// Half foot length `l_f` of the 1D models, in m (5.17: 0.096).
    pub l_f: f64,
    /// Foot rectangle about the ankle in the chapter's order
    /// `(x_max, x_min, y_max, y_min)`, in m (5.10.4: (58, -40, 31.5,
    /// -31.5) mm; [`HOAP2_FOOT_BOS`] in polygon order).
    pub foot: (f64, f64, f64, f64),
    /// Total mass `M`, in kg (7, [`HOAP2_MASS`]).
    pub mass: f64,
    /// Gravity `g`, in m/s^2 ([`crate::GRAVITY`]).
    pub g: f64,
    /// Maximal reaction-wheel torque `m_c^max` of the LRWP, in N m (Fig. 5.13: 2).
    pub moment_max: f64,
}

impl DataSet {
    /// The HOAP-2 values quoted above (the bundled robot's constants).
    #[must_use]
    pub const fn hoap2() -> Self {
        let [x_min, x_max, y_min, y_max] = HOAP2_FOOT_BOS;
        Self {
            z_g: HOAP2_COM_HEIGHT,
            l_f: HOAP2_HALF_FOOT_LENGTH,
            foot: (x_max, x_min, y_max, y_min),
            mass: HOAP2_MASS,
            g: crate::GRAVITY,
            moment_max: HOAP2_MOMENT_MAX,
        }
    }

    /// `omega = sqrt(g / z_g)` in 1/s (5.15); 5.9297 for HOAP-2 (the text's
    /// 5.94 is a rounding slip, `docs/errata.md`). NaN for a non-positive
    /// height or gravity.
    #[must_use]
    pub fn omega(&self) -> f64 {
        crate::stability::points::omega_lip(self.z_g, self.g).unwrap_or(f64::NAN)
    }

    /// `x_RW^max = m_c^max / (M g)` in m (5.62), by
    /// [`crate::stability::region::x_rw_max`]; NaN for invalid values.
    #[must_use]
    pub fn x_rw_max(&self) -> f64 {
        crate::stability::region::x_rw_max(self.moment_max, self.mass, self.g).unwrap_or(f64::NAN)
    }

    /// The 1D BoS `[-l_f, l_f]` of (5.2) as a rectangle (its `y` extent is
    /// the foot's; 1D models keep `y = 0`).
    ///
    /// Errors: [`crate::Error::Polygon`] for a non-positive `l_f`.
    pub fn bos_1d(&self) -> Result<ConvexPolygon> {
        Ok(ConvexPolygon::rectangle(
            -self.l_f,
            self.l_f,
            self.foot.3,
            self.foot.2,
        )?)
    }

    /// The 2D foot BoS about the ankle (5.10.4), the CoP-in-BoS polygon
    /// (4.32).
    ///
    /// Errors: [`crate::Error::Polygon`] for an empty foot rectangle.
    pub fn bos_2d(&self) -> Result<ConvexPolygon> {
        let (x_max, x_min, y_max, y_min) = self.foot;
        Ok(ConvexPolygon::rectangle(x_min, x_max, y_min, y_max)?)
    }
}

#[cfg(test)]
mod data_set_tests {
    use super::*;
    use crate::Vec2;

    #[test]
    fn hoap2_data_set_is_the_chapters_5_17() {
        let d = DataSet::hoap2();
        // (5.17): z_g = 0.279 m, l_f = 0.096 m; 5.10.4: the foot about the
        // ankle, M = 7 kg; Fig. 5.13: m_c^max = 2 N m.
        assert_eq!((d.z_g, d.l_f), (0.279, 0.096));
        assert_eq!(d.foot, (0.058, -0.040, 0.0315, -0.0315));
        assert_eq!((d.mass, d.g, d.moment_max), (7.0, 9.81, 2.0));
        // omega = sqrt(9.81 / 0.279) = 5.9297 1/s (printed 5.94: errata).
        assert!((d.omega() - 5.929_7).abs() < 1e-4, "{}", d.omega());
        assert!((d.omega() - 5.94).abs() > 0.01);
        // x_RW^max = 2 / (7 9.81) = 29.1 mm (5.62).
        assert!((d.x_rw_max() - 2.0 / (7.0 * 9.81)).abs() < 1e-15);
        assert!((d.x_rw_max() - 0.029_12).abs() < 1e-5);
    }

    #[test]
    fn data_set_boses_are_the_1d_strip_and_the_bundled_foot() {
        let d = DataSet::hoap2();
        let strip = d.bos_1d().unwrap();
        assert!(strip.contains(&Vec2::new(0.095, 0.0)));
        assert!(strip.contains(&Vec2::new(-0.095, 0.0)));
        assert!(!strip.contains(&Vec2::new(0.097, 0.0)));
        assert_eq!(d.bos_2d().unwrap(), hoap2_foot_bos().unwrap());
        let bad = DataSet { l_f: 0.0, ..d };
        assert!(matches!(bad.bos_1d(), Err(crate::Error::Polygon(_))));
        assert!(DataSet { z_g: -1.0, ..d }.omega().is_nan());
    }
}

#[cfg(all(test, feature = "urdf"))]
mod tests {
    use super::*;
    use crate::Vec3;
    use crate::math::spatial::Se3;
    use crate::model::{Data, center_of_mass, crba, frame_placement};
    use nalgebra::Matrix3;
    use std::format;
    use std::string::{String, ToString};
    use std::vec::Vec;

    fn nominal() -> (Model, Data, DVector<f64>) {
        let model = hoap2().expect("bundled URDF loads");
        let data = model.create_data();
        let q = hoap2_nominal_q(&model).expect("nominal q");
        (model, data, q)
    }

    fn placement(model: &Model, data: &mut Data, q: &DVector<f64>, name: &str) -> Se3 {
        let id = model
            .frame_id(name)
            .unwrap_or_else(|| panic!("frame {name}"));
        *frame_placement(model, data, q.as_slice(), id).expect("placement")
    }

    #[test]
    fn has_25_actuated_dof_on_a_floating_base() {
        let model = hoap2().unwrap();
        assert!(model.has_floating_base());
        assert_eq!(model.nv, 31);
        assert_eq!(model.nq, 32);
        assert_eq!(model.joint_names().len(), 25);
        let mut names: Vec<String> = model.joint_names().map(ToString::to_string).collect();
        names.sort_unstable();
        let mut expected: Vec<String> = ["waist_yaw", "neck_yaw", "neck_pitch"]
            .iter()
            .map(ToString::to_string)
            .collect();
        for s in ["l", "r"] {
            for j in [
                "hip_yaw",
                "hip_roll",
                "hip_pitch",
                "knee",
                "ankle_pitch",
                "ankle_roll",
                "shoulder_pitch",
                "shoulder_roll",
                "elbow_yaw",
                "elbow_pitch",
                "gripper",
            ] {
                expected.push(format!("{s}_{j}"));
            }
        }
        expected.sort_unstable();
        assert_eq!(names, expected);
    }

    #[test]
    fn total_mass_is_7_kg() {
        let model = hoap2().unwrap();
        assert!((model.total_mass() - HOAP2_MASS).abs() < 1e-12);
        assert!((model.total_mass() - 7.0).abs() < 1e-12);
    }

    #[test]
    fn nominal_com_height_is_0_279_m_above_the_soles() {
        // Data set (5.17): z_g = 0.279 m. Designed to 1e-7 m; the brief
        // asks for 1 mm.
        let (model, mut data, q) = nominal();
        let com = *center_of_mass(&model, &mut data, q.as_slice()).unwrap();
        let sole = placement(&model, &mut data, &q, "l_sole");
        assert!((com.z - sole.translation.z - 0.279).abs() < 1e-6, "{com}");
        assert!((com.z - HOAP2_COM_HEIGHT).abs() < 1e-6);
        // Laterally centered (symmetric robot).
        assert!(com.y.abs() < 1e-9, "{com}");
    }

    #[test]
    fn nominal_com_is_over_the_ankles_midpoint() {
        let (model, mut data, q) = nominal();
        let com = *center_of_mass(&model, &mut data, q.as_slice()).unwrap();
        let l = placement(&model, &mut data, &q, "l_ankle").translation;
        let r = placement(&model, &mut data, &q, "r_ankle").translation;
        let mid = (l + r) / 2.0;
        assert!((com.x - mid.x).abs() < 1e-6, "com {com} ankles {mid}");
        assert!((com.y - mid.y).abs() < 1e-9);
    }

    #[test]
    fn nominal_soles_are_flat_on_the_ground_and_parallel() {
        let (model, mut data, q) = nominal();
        for (name, y) in [("l_sole", 0.044), ("r_sole", -0.044)] {
            let s = placement(&model, &mut data, &q, name);
            assert!(s.translation.z.abs() < 1e-6, "{name} {}", s.translation);
            assert!(s.translation.x.abs() < 1e-6, "{name} {}", s.translation);
            assert!(
                (s.translation.y - y).abs() < 1e-12,
                "{name} {}",
                s.translation
            );
            assert!(
                (s.rotation - Matrix3::identity()).abs().max() < 1e-9,
                "{name} not flat: {}",
                s.rotation
            );
        }
        let l = placement(&model, &mut data, &q, "l_sole").translation;
        let r = placement(&model, &mut data, &q, "r_sole").translation;
        assert!(((l - r).norm() - HOAP2_FEET_SEPARATION).abs() < 1e-9);
    }

    #[test]
    fn ankles_are_40_mm_above_their_soles() {
        let (model, mut data, q) = nominal();
        for side in 0..2 {
            let a = placement(&model, &mut data, &q, HOAP2_ANKLE_FRAMES[side]);
            let s = placement(&model, &mut data, &q, HOAP2_SOLE_FRAMES[side]);
            let d = a.translation - s.translation;
            assert!(
                (d - Vec3::new(0.0, 0.0, HOAP2_ANKLE_HEIGHT)).norm() < 1e-12,
                "{d}"
            );
        }
    }

    #[test]
    fn nominal_stance_has_knees_bent_and_feet_flat_by_construction() {
        let (model, _, q) = nominal();
        let angle = |n: &str| {
            let j = model.joint_id(n).and_then(|i| model.joints.get(i)).unwrap();
            q[j.idx_q]
        };
        for s in ["l", "r"] {
            let (h, k, a) = (
                angle(&format!("{s}_hip_pitch")),
                angle(&format!("{s}_knee")),
                angle(&format!("{s}_ankle_pitch")),
            );
            assert!(k > 0.5, "knee {k}");
            assert!((h + k + a).abs() < 1e-12);
        }
        // Base quaternion identity (x, y, z, w), position as documented.
        assert_eq!(q.as_slice()[3..7], [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(q.as_slice()[0..3], HOAP2_NOMINAL_BASE_POSITION);
        // Every nominal joint within its limits.
        for i in 7..model.nq {
            assert!(model.lower_position_limit[i] <= q[i] && q[i] <= model.upper_position_limit[i]);
        }
    }

    #[test]
    fn every_named_frame_is_present() {
        let model = hoap2().unwrap();
        let frames = HOAP2_SOLE_FRAMES
            .iter()
            .chain(&HOAP2_ANKLE_FRAMES)
            .chain(&HOAP2_HAND_CONTACT_FRAMES);
        for name in frames {
            assert!(model.frame_id(name).is_some(), "frame {name} missing");
        }
        for link in [
            "pelvis", "torso", "head", "l_foot", "r_foot", "l_hand", "r_hand",
        ] {
            assert!(model.frame_id(link).is_some(), "frame {link} missing");
        }
    }

    #[test]
    fn foot_collision_box_bottom_face_is_the_bos_about_the_sole_frame() {
        // Section 5.10.4: (58, -40, 31.5, -31.5) mm about the ankle. Read the
        // collision boxes from the URDF itself (the model ignores geometry)
        // and express their bottom face in the sole frame given by the model.
        assert_eq!(HOAP2_FOOT_BOS, [-0.040, 0.058, -0.0315, 0.0315]);
        let robot = urdf_rs::read_from_string(HOAP2_URDF).unwrap();
        let (model, mut data, q) = nominal();
        for (foot, sole) in [("l_foot", "l_sole"), ("r_foot", "r_sole")] {
            let link = robot.links.iter().find(|l| l.name == foot).unwrap();
            assert_eq!(link.collision.len(), 1);
            let c = &link.collision[0];
            assert_eq!(*c.origin.rpy, [0.0, 0.0, 0.0]);
            let urdf_rs::Geometry::Box { size } = &c.geometry else {
                panic!("foot collision is not a box");
            };
            let (o, s) = (c.origin.xyz.0, size.0);
            // Box corners in the foot frame, then in the sole frame via the
            // world placements the loader computes.
            let wf = placement(&model, &mut data, &q, foot);
            let ws = placement(&model, &mut data, &q, sole);
            let to_sole = |p: Vec3| {
                ws.rotation.transpose() * (wf.rotation * p + wf.translation - ws.translation)
            };
            let lo = to_sole(Vec3::new(
                o[0] - s[0] / 2.0,
                o[1] - s[1] / 2.0,
                o[2] - s[2] / 2.0,
            ));
            let hi = to_sole(Vec3::new(
                o[0] + s[0] / 2.0,
                o[1] + s[1] / 2.0,
                o[2] - s[2] / 2.0,
            ));
            let got = [lo.x, hi.x, lo.y, hi.y];
            for (g, e) in got.iter().zip(HOAP2_FOOT_BOS) {
                assert!((g - e).abs() < 1e-9, "{foot}: {got:?}");
            }
            assert!(
                lo.z.abs() < 1e-9 && hi.z.abs() < 1e-9,
                "bottom face off the sole plane"
            );
        }
        let bos = hoap2_foot_bos().unwrap();
        assert!(bos.contains(&crate::Vec2::new(0.057, 0.031)));
        assert!(!bos.contains(&crate::Vec2::new(0.059, 0.0)));
        assert!(!bos.contains(&crate::Vec2::new(-0.041, 0.0)));
    }

    #[test]
    fn nominal_q_is_set_by_name_and_rejects_other_models() {
        let (model, _, q) = nominal();
        for (name, angle) in HOAP2_NOMINAL_JOINT_ANGLES {
            let j = model
                .joint_id(name)
                .and_then(|i| model.joints.get(i))
                .unwrap();
            assert_eq!(q[j.idx_q], angle, "{name}");
        }
        let nonzero = q.as_slice()[7..].iter().filter(|x| **x != 0.0).count();
        assert_eq!(nonzero, 6);
        // Fixed base: only the joints, same angles.
        let fixed = Model::from_urdf_str(HOAP2_URDF, false).unwrap();
        let qf = hoap2_nominal_q(&fixed).unwrap();
        assert_eq!(qf.len(), 25);
        assert_eq!(qf.iter().filter(|x| **x != 0.0).count(), 6);
        // A model without the HOAP-2 joints is a typed error, not a panic.
        let other = r#"<robot name="x"><link name="a"/><link name="b"/>
            <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
            <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
        let other = Model::from_urdf_str(other, true).unwrap();
        assert!(matches!(
            hoap2_nominal_q(&other),
            Err(Error::InvalidSetting {
                name: "l_hip_pitch",
                ..
            })
        ));
    }

    #[test]
    fn every_inertia_is_the_solid_box_of_its_visual() {
        // The documented rule (robots/README.md): each link is a solid box,
        // Ixx = m (b^2 + c^2) / 12 etc., centered at the inertial origin.
        let robot = urdf_rs::read_from_string(HOAP2_URDF).unwrap();
        let mut bodies = 0;
        for link in &robot.links {
            let m = link.inertial.mass.value;
            if m == 0.0 {
                assert!(
                    link.visual.is_empty(),
                    "{} massless but has geometry",
                    link.name
                );
                continue;
            }
            bodies += 1;
            let v = &link.visual[0];
            let urdf_rs::Geometry::Box { size } = &v.geometry else {
                panic!("{}: visual is not a box", link.name);
            };
            let [a, b, c] = size.0;
            assert_eq!(v.origin.xyz.0, link.inertial.origin.xyz.0, "{}", link.name);
            let i = &link.inertial.inertia;
            let expect = [
                m * (b * b + c * c) / 12.0,
                m * (a * a + c * c) / 12.0,
                m * (a * a + b * b) / 12.0,
            ];
            for (got, e) in [i.ixx, i.iyy, i.izz].iter().zip(expect) {
                assert!((got - e).abs() <= 1e-6 * e, "{}: {got} vs {e}", link.name);
            }
            assert_eq!([i.ixy, i.ixz, i.iyz], [0.0; 3]);
        }
        assert_eq!(bodies, 28);
    }

    #[test]
    fn mass_matrix_at_nominal_is_symmetric_positive_definite() {
        let (model, mut data, q) = nominal();
        let m = crba(&model, &mut data, q.as_slice()).unwrap().clone();
        assert!((&m - m.transpose()).abs().max() < 1e-12);
        assert!(m.clone().cholesky().is_some());
        // The base block's linear part is the total mass.
        for i in 0..3 {
            assert!((m[(i, i)] - 7.0).abs() < 1e-12);
        }
    }
}
