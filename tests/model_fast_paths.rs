//! The specialized code paths of the rigid-body algorithms agree with the
//! general ones: joints about (plus or minus) a coordinate axis with an
//! unrotated placement (component picks instead of 3x3 products) against
//! the same model with axes nudged off the coordinate axes (general path),
//! and the subtree-row CRBA (joints in depth-first preorder) against the
//! ancestor-walk CRBA of a tree built out of preorder.

use balance_core::Vec3;
use balance_core::math::spatial::{Inertia, Se3};
use balance_core::model::{self as m, Joint, JointType, Model, ReferenceFrame};
use balance_testkit::Rng;
use balance_testkit::robots::{humanoids, small_tree};
use balance_testkit::urdf::aligned_urdf;
use nalgebra::{DMatrix, DVector, Matrix3};

/// The same model with every coordinate axis nudged by 1e-300 in another
/// component: the norm is still exactly 1, the classification fails, so the
/// general formulas run.
fn nudged(model: &Model) -> Model {
    let mut out = model.clone();
    let mut count = 0;
    for j in out.joints.iter_mut().skip(1) {
        if j.kind == JointType::FreeFlyer {
            continue;
        }
        let a = j.axis;
        j.axis = if a.x == 0.0 {
            Vec3::new(1e-300, a.y, a.z)
        } else {
            Vec3::new(a.x, 1e-300, a.z)
        };
        count += 1;
    }
    assert!(count >= 6);
    out
}

fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64, what: &str) {
    let err = (a - b).amax();
    assert!(err <= tol * (1.0 + a.amax()), "{what}: {err:e}");
}

#[test]
fn coordinate_axis_paths_match_the_general_path() {
    let mut models = vec![
        Model::from_urdf_str(&aligned_urdf(), true).unwrap(),
        Model::from_urdf_str(&aligned_urdf(), false).unwrap(),
    ];
    models.extend(humanoids().into_iter().map(|(_, m)| m));
    for fast in &models {
        let slow = nudged(fast);
        let (mut df, mut ds) = (fast.create_data(), slow.create_data());
        let mut rng = Rng::new(7);
        for _ in 0..3 {
            let (q, v) = rng.state(fast, 2.0);
            let a = rng.vector(fast.nv, 3.0);
            let (q, v, a) = (q.as_slice(), v.as_slice(), a.as_slice());
            m::forward_kinematics(fast, &mut df, q).unwrap();
            m::forward_kinematics(&slow, &mut ds, q).unwrap();
            for (x, y) in df.world_from_frame.iter().zip(ds.world_from_frame.iter()) {
                assert!((x.rotation - y.rotation).amax() < 1e-14);
                assert!((x.translation - y.translation).amax() < 1e-14);
            }
            let tol = 1e-13;
            close(
                m::crba(fast, &mut df, q).unwrap(),
                m::crba(&slow, &mut ds, q).unwrap(),
                tol,
                "crba",
            );
            let tf = m::rnea(fast, &mut df, q, v, a).unwrap().clone();
            let ts = m::rnea(&slow, &mut ds, q, v, a).unwrap().clone();
            assert!((&tf - &ts).amax() < tol * (1.0 + tf.amax()), "rnea");
            close(
                m::centroidal_momentum_matrix(fast, &mut df, q).unwrap(),
                m::centroidal_momentum_matrix(&slow, &mut ds, q).unwrap(),
                tol,
                "A_G",
            );
            let last = fast.frames.len() - 1;
            close(
                m::frame_jacobian(fast, &mut df, q, last, ReferenceFrame::Local).unwrap(),
                m::frame_jacobian(&slow, &mut ds, q, last, ReferenceFrame::Local).unwrap(),
                tol,
                "frame jacobian",
            );
        }
    }
}

/// A revolute joint of the hand-built tree about `axis`, placed at `xyz`
/// with rpy (0.1, -0.2, 0.3) in its parent, carrying `mass` (kg) at `com`
/// with principal moments (0.02, 0.03, 0.025) kg m^2.
fn revolute(
    name: &str,
    parent: usize,
    xyz: [f64; 3],
    axis: [f64; 3],
    mass: f64,
    com: [f64; 3],
) -> Joint {
    Joint {
        name: name.to_string(),
        kind: JointType::Revolute,
        parent,
        placement: Se3::from_xyz_rpy(xyz, [0.1, -0.2, 0.3]),
        axis: Vec3::from(axis),
        idx_q: 0,
        idx_v: 0,
        inertia: Inertia::new(
            mass,
            Vec3::from(com),
            Matrix3::from_diagonal(&Vec3::new(0.02, 0.03, 0.025)),
        ),
    }
}

#[test]
fn crba_out_of_preorder_equals_rnea_columns_and_the_preorder_tree() {
    // Joints 1 and 2 hang from the universe, 3 from 1, 4 from 2, 5 from 3:
    // not depth-first, so subtrees are not contiguous ranges of v.
    #[rustfmt::skip]
    let tree = [
        ("j1", 0, [0.0, 0.1, 0.0], [0.0, 1.0, 0.0], 1.0, [0.0, 0.0, -0.1]),
        ("j2", 0, [0.0, -0.1, 0.0], [1.0, 0.0, 0.0], 0.8, [0.1, 0.0, -0.1]),
        ("j3", 1, [0.0, 0.0, -0.3], [0.0, 0.0, 1.0], 0.6, [0.0, 0.02, -0.1]),
        ("j4", 2, [0.0, 0.0, -0.3], [0.3, 1.0, 0.0], 0.5, [0.0, 0.0, -0.1]),
        ("j5", 3, [0.0, 0.0, -0.2], [1.0, 0.0, 0.0], 0.4, [0.03, 0.0, -0.05]),
    ];
    // Joint 0 of every model, as the URDF loader builds it.
    let universe = small_tree(false).joints[0].clone();
    assert_eq!(universe.kind, JointType::Universe);
    let joints: Vec<Joint> = std::iter::once(universe)
        .chain(tree.map(|(name, parent, xyz, axis, mass, com)| {
            revolute(name, parent, xyz, axis, mass, com)
        }))
        .collect();
    let model = Model::from_parts("tree".into(), joints.clone(), Vec::new()).unwrap();
    let mut d = model.create_data();
    let mut rng = Rng::new(3);
    let q = rng.vector(model.nv, 1.0);
    let q = q.as_slice();
    let mm = m::crba(&model, &mut d, q).unwrap().clone();
    // Column k of M is rnea(q, 0, e_k) - g(q).
    let zero = vec![0.0; model.nv];
    let g = m::rnea(&model, &mut d, q, &zero, &zero).unwrap().clone();
    for k in 0..model.nv {
        let mut e = zero.clone();
        e[k] = 1.0;
        let col = m::rnea(&model, &mut d, q, &zero, &e).unwrap() - &g;
        assert!((mm.column(k) - col).amax() < 1e-12, "column {k}");
    }
    // Forward dynamics inverts RNEA on this order too.
    let v = rng.vector(model.nv, 1.0);
    let acc = rng.vector(model.nv, 2.0);
    let tau = m::rnea(&model, &mut d, q, v.as_slice(), acc.as_slice())
        .unwrap()
        .clone();
    let ddq = m::forward_dynamics(&model, &mut d, q, v.as_slice(), tau.as_slice()).unwrap();
    assert!((ddq - &acc).amax() < 1e-10, "forward dynamics");
    // The same tree in preorder (1, 3, 5, 2, 4) takes the subtree-row path
    // and gives M permuted.
    let order = [0usize, 1, 3, 5, 2, 4];
    let mut new_index = [0usize; 6];
    for (n, &o) in order.iter().enumerate() {
        new_index[o] = n;
    }
    let pre: Vec<Joint> = order
        .iter()
        .map(|&o| {
            let mut j = joints[o].clone();
            j.parent = new_index[j.parent];
            j
        })
        .collect();
    let pmodel = Model::from_parts("tree".into(), pre, Vec::new()).unwrap();
    let mut pd = pmodel.create_data();
    // v index of old joint o is o - 1; new index is new_index[o] - 1.
    let pq: Vec<f64> = order.iter().skip(1).map(|&o| q[o - 1]).collect();
    let pm = m::crba(&pmodel, &mut pd, &pq).unwrap().clone();
    for r in 1..6 {
        for c in 1..6 {
            let (pr, pc) = (new_index[r] - 1, new_index[c] - 1);
            assert!(
                (mm[(r - 1, c - 1)] - pm[(pr, pc)]).abs() < 1e-13,
                "M[{r},{c}]"
            );
        }
    }
    assert!(
        mm.iter().all(|x| x.is_finite())
            && DVector::from_iterator(5, (0..5).map(|i| mm[(i, i)])).min() > 0.0
    );
}
