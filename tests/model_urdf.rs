//! URDF loader: accepts real humanoids, rejects each malformed case with its
//! typed error, never panics on mutated text (proptest), and keeps the
//! regressions found.

use balance_core::Error;
use balance_core::model::{self as m, JointType, Model, ModelError, UrdfOptions};
use balance_testkit::robots::{HUMANOIDS, humanoids, robots_dir, small_tree};
use balance_testkit::urdf::small_tree_urdf;
use proptest::prelude::*;

const INERTIAL: &str = r#"<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>"#;

fn two_links(joint_type: &str) -> String {
    format!(
        r#"<robot name="r"><link name="a">{INERTIAL}</link><link name="b">{INERTIAL}</link>
<joint name="j" type="{joint_type}"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#
    )
}

fn with_inertia(mass: &str, ixx: &str, iyy: &str, izz: &str, ixy: &str) -> String {
    format!(
        r#"<robot name="r"><link name="a"><inertial><mass value="{mass}"/><inertia ixx="{ixx}" ixy="{ixy}" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial></link></robot>"#
    )
}

#[test]
fn accepts_real_humanoids_with_floating_base() {
    for (name, model) in humanoids() {
        assert!(model.has_floating_base(), "{name}");
        assert_eq!(model.nq, model.nv + 1, "{name}");
        assert!(model.nv > 20, "{name}: nv {}", model.nv);
        assert!(
            model.total_mass() > 10.0,
            "{name}: mass {}",
            model.total_mass()
        );
        assert_eq!(model.joint_names().len(), model.njoints() - 2);
        eprintln!(
            "{name}: nq {} nv {} mass {:.3} kg, {} frames",
            model.nq,
            model.nv,
            model.total_mass(),
            model.frames.len()
        );
    }
}

#[test]
fn romeo_triangle_inequality_violation_is_reported_in_strict_mode() {
    let Some(dir) = robots_dir() else { return };
    let e = Model::from_urdf_file(dir.join(HUMANOIDS[3]), true).unwrap_err();
    assert!(
        matches!(e, ModelError::TriangleInequality { ref link } if link == "RShoulderYawLink"),
        "{e}"
    );
    // The message names the remedy, and the remedy loads it.
    assert!(
        e.to_string().contains("check_triangle_inequality=False"),
        "{e}"
    );
    let opts = UrdfOptions {
        floating_base: true,
        check_triangle_inequality: false,
    };
    assert!(Model::from_urdf_file_with(dir.join(HUMANOIDS[3]), &opts).is_ok());
}

#[test]
fn fixed_base_and_joint_types() {
    let m = Model::from_urdf_str(&two_links("continuous"), false).unwrap();
    assert_eq!((m.nq, m.nv), (2, 1));
    assert_eq!(m.joints[1].kind, JointType::RevoluteUnbounded);
    let m = Model::from_urdf_str(&two_links("prismatic"), true).unwrap();
    assert_eq!((m.nq, m.nv), (8, 7));
    assert_eq!(m.joints[2].kind, JointType::Prismatic);
    assert_eq!(m.frames.len(), 2);
}

#[test]
fn mimic_is_reported_and_keeps_its_dof() {
    let text = format!(
        r#"<robot name="r"><link name="a">{INERTIAL}</link><link name="b">{INERTIAL}</link><link name="c">{INERTIAL}</link>
<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1" multiplier="-2" offset="0.1"/></joint></robot>"#
    );
    let m = Model::from_urdf_str(&text, false).unwrap();
    assert_eq!(m.nv, 2);
    let mi = m.mimics[2].unwrap();
    assert_eq!((mi.mimicked, mi.multiplier, mi.offset), (1, -2.0, 0.1));
    let bad = text.replace(r#"mimic joint="j1""#, r#"mimic joint="nope""#);
    assert!(matches!(
        Model::from_urdf_str(&bad, false),
        Err(ModelError::MissingMimicJoint { .. })
    ));
}

#[test]
fn rejects_each_malformed_case_with_its_typed_error() {
    type Case = (String, fn(&ModelError) -> bool);
    let cases: Vec<Case> = vec![
        ("<robot name='r'><link name='a'>".into(), |e| {
            matches!(e, ModelError::MalformedXml { .. })
        }),
        ("not xml at all".into(), |e| {
            matches!(e, ModelError::MalformedXml { .. })
        }),
        (two_links("hinge"), |e| {
            matches!(e, ModelError::UnknownJointType { .. })
        }),
        (two_links("floating"), |e| {
            matches!(e, ModelError::FloatingJointInTree { .. })
        }),
        (two_links("planar"), |e| {
            matches!(e, ModelError::FloatingJointInTree { .. })
        }),
        (two_links("spherical"), |e| {
            matches!(e, ModelError::UnsupportedJointType { .. })
        }),
        (with_inertia("-1", "0.1", "0.1", "0.1", "0"), |e| {
            matches!(
                e,
                ModelError::InvalidInertial {
                    reason: "negative mass",
                    ..
                }
            )
        }),
        (with_inertia("1", "0.1", "-0.1", "0.1", "0"), |e| {
            matches!(e, ModelError::InvalidInertial { .. })
        }),
        (with_inertia("1", "0.1", "0.1", "0.1", "0.5"), |e| {
            matches!(e, ModelError::InvalidInertial { .. })
        }),
        (with_inertia("1", "0.1", "0.1", "0.5", "0"), |e| {
            matches!(e, ModelError::TriangleInequality { .. })
                && e.to_string().contains("check_triangle_inequality")
        }),
        (with_inertia("0", "0.1", "0.1", "0.1", "0"), |e| {
            matches!(e, ModelError::InvalidInertial { .. })
        }),
        (with_inertia("NaN", "0.1", "0.1", "0.1", "0"), |e| {
            matches!(e, ModelError::NonFinite { .. })
        }),
        (
            two_links("revolute").replace(r#"<link name="b">"#, r#"<link name="a">"#),
            |e| matches!(e, ModelError::DuplicateName { kind: "link", .. }),
        ),
        (
            two_links("revolute").replace(r#"<child link="b"/>"#, r#"<child link="zz"/>"#),
            |e| matches!(e, ModelError::MissingLink { .. }),
        ),
        (
            two_links("revolute").replace(r#"<parent link="a"/>"#, r#"<parent link="zz"/>"#),
            |e| matches!(e, ModelError::MissingLink { .. }),
        ),
        (
            two_links("revolute").replace(r#"<child link="b"/>"#, r#"<child link="a"/>"#),
            |e| matches!(e, ModelError::KinematicLoop { .. }),
        ),
        (
            two_links("revolute").replace(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 0"/>"#),
            |e| matches!(e, ModelError::InvalidAxis { .. }),
        ),
        (
            two_links("revolute").replace("</robot>", r#"<link name="c"/></robot>"#),
            |e| matches!(e, ModelError::MultipleRoots { .. }),
        ),
        ("<robot name='r'></robot>".into(), |e| {
            matches!(e, ModelError::NoLinks)
        }),
    ];
    for (text, ok) in &cases {
        match Model::from_urdf_str(text, true) {
            Err(e) => assert!(ok(&e), "wrong error {e:?} for {text}"),
            Ok(_) => panic!("accepted {text}"),
        }
    }
    // Loop: a -> b -> c -> b (c has a parent, b two parents) and a pure cycle.
    let cyc = format!(
        r#"<robot name="r"><link name="a">{INERTIAL}</link><link name="b">{INERTIAL}</link>
<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="b"/><child link="a"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#
    );
    assert!(matches!(
        Model::from_urdf_str(&cyc, true),
        Err(ModelError::KinematicLoop { .. })
    ));
    let dup_joint = two_links("revolute").replace("</robot>", r#"<link name="c"/><joint name="j" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#);
    assert!(matches!(
        Model::from_urdf_str(&dup_joint, true),
        Err(ModelError::DuplicateName { kind: "joint", .. })
    ));
    let e = Model::from_urdf_file("/nonexistent/robot.urdf", true).unwrap_err();
    assert!(matches!(e, ModelError::Io { .. }));
}

#[test]
fn algorithms_reject_wrong_sizes_and_non_finite_input() {
    let model = small_tree(true);
    let mut d = model.create_data();
    let q = model.neutral();
    let v = vec![0.0; model.nv];
    assert_eq!(
        m::rnea(&model, &mut d, &q.as_slice()[1..], &v, &v).unwrap_err(),
        Error::DimensionMismatch {
            name: "q",
            expected: model.nq,
            got: model.nq - 1
        }
    );
    let mut vn = v.clone();
    vn[3] = f64::INFINITY;
    assert_eq!(
        m::rnea(&model, &mut d, q.as_slice(), &vn, &v).unwrap_err(),
        Error::NonFinite { name: "v" }
    );
    assert!(matches!(
        m::frame_jacobian(&model, &mut d, q.as_slice(), 999, m::ReferenceFrame::Local),
        Err(Error::DimensionMismatch { name: "frame", .. })
    ));
    let other = Model::from_urdf_str(&two_links("revolute"), false).unwrap();
    let mut d_other = other.create_data();
    assert!(matches!(
        m::crba(&model, &mut d_other, q.as_slice()),
        Err(Error::DimensionMismatch { name: "data", .. })
    ));
}

#[test]
fn non_strict_options_accept_triangle_violations_only() {
    let text = with_inertia("1", "0.1", "0.1", "0.5", "0");
    let opts = UrdfOptions {
        floating_base: false,
        check_triangle_inequality: false,
    };
    assert!(Model::from_urdf_str_with(&text, &opts).is_ok());
    let neg = with_inertia("1", "0.1", "-0.1", "0.1", "0");
    assert!(Model::from_urdf_str_with(&neg, &opts).is_err());
}

fn loaded_ok_model_is_usable(text: &str) {
    for fb in [false, true] {
        if let Ok(model) = Model::from_urdf_str(text, fb) {
            let mut d = model.create_data();
            let q = model.neutral();
            let v = vec![0.1; model.nv];
            let _ = m::rnea(&model, &mut d, q.as_slice(), &v, &v);
            let _ = m::crba(&model, &mut d, q.as_slice());
            let _ = m::forward_dynamics(&model, &mut d, q.as_slice(), &v, &v);
            let _ = m::centroidal_dynamics(&model, &mut d, q.as_slice(), &v);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Random byte edits of a valid URDF: loading never panics, and whatever
    /// loads can be run through the dynamics without panicking.
    #[test]
    fn mutated_urdf_bytes_never_panic(edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..3), 1..8)) {
        let base = small_tree_urdf().into_bytes();
        let mut bytes = base.clone();
        for (idx, byte, op) in edits {
            if bytes.is_empty() { break; }
            let i = idx.index(bytes.len());
            match op {
                0 => bytes[i] = byte,
                1 => { bytes.remove(i); }
                _ => bytes.insert(i, byte),
            }
        }
        let text = String::from_utf8_lossy(&bytes).into_owned();
        loaded_ok_model_is_usable(&text);
    }

    /// Random line deletions, duplications and swaps.
    #[test]
    fn mutated_urdf_lines_never_panic(ops in prop::collection::vec((any::<prop::sample::Index>(), any::<prop::sample::Index>(), 0u8..3), 1..5)) {
        let base = small_tree_urdf().replace("><", ">\n<");
        let mut lines: Vec<&str> = base.lines().collect();
        for (a, b, op) in ops {
            if lines.is_empty() { break; }
            let (i, j) = (a.index(lines.len()), b.index(lines.len()));
            match op {
                0 => { lines.remove(i); }
                1 => { let l = lines[i]; lines.insert(j, l); }
                _ => lines.swap(i, j),
            }
        }
        loaded_ok_model_is_usable(&lines.join("\n"));
    }

    /// Numbers replaced by extreme values.
    #[test]
    fn extreme_numbers_never_panic(k in 0usize..60, val in prop::sample::select(vec!["1e308", "-1e308", "nan", "inf", "-inf", "0", "-0", "1e-320", "1e400"])) {
        let base = small_tree_urdf();
        let mut count = 0;
        let text: String = base
            .split('"')
            .enumerate()
            .map(|(i, s)| {
                if i % 2 == 1 && s.parse::<f64>().is_ok() {
                    count += 1;
                    if count == k { return val.to_string(); }
                }
                s.to_string()
            })
            .collect::<Vec<_>>()
            .join("\"");
        loaded_ok_model_is_usable(&text);
    }
}

/// Regression: iCub's `<texture />` without `filename` made urdf-rs fail on
/// a tag the model never uses; visuals are stripped before parsing.
#[test]
fn regression_empty_texture_in_visual_is_ignored() {
    let text = format!(
        r#"<robot name="r"><link name="a">{INERTIAL}<visual><geometry><mesh filename="x.dae"/></geometry><material name="m"><texture /></material></visual><collision><geometry><box size="1 1 1"/></geometry></collision></link></robot>"#
    );
    assert!(Model::from_urdf_str(&text, true).is_ok());
}

/// Regression: iCub's 1e-20 off-diagonal round-off with zero moments.
#[test]
fn regression_roundoff_inertia_is_accepted() {
    let text = with_inertia("0.2675", "0", "0", "0", "1.35525e-20");
    assert!(Model::from_urdf_str(&text, true).is_ok());
}
