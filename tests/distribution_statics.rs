//! Consistency with statics (section 5.10) and reproduction of the body
//! wrench by every noniterative distribution method.
#![allow(clippy::needless_range_loop)]

use balance_core::contact::{ContactSet, Wrench, force, moment};
use balance_core::distribution::{
    DcmGi, DcmGiSettings, eta_lever, multi_point_pseudoinverse, proportional, pseudoinverse,
    vrp_gi, weighted_gi, zmp_distributor,
};
use balance_core::{GRAVITY, Vec2, Vec3};
use balance_testkit::contacts::{self, HALF_STANCE};
use nalgebra::Vector6;
use proptest::prelude::*;

const MASS: f64 = 7.0;

/// Regression pin (fraction of m g): over the sweep of
/// `dcm_gi_full_map_reproduces_the_wrench_with_a_small_force_error`, the full
/// map (5.127) deviates from the policy's forces by less than this.
/// Measured 2026-12-19 at f138cbd: 3.0e-4. The chapter says only "a small
/// error, only in the force component".
const REGRESSION_PIN_FULL_MAP_FORCE_DEVIATION: f64 = 1e-3;

/// Right foot in slot 0, left in slot 1; ankles 80 mm apart.
fn feet() -> ContactSet<4> {
    contacts::feet(HALF_STANCE)
}

fn gravity() -> Wrench {
    Wrench::new(0.0, 0.0, MASS * GRAVITY, 0.0, 0.0, 0.0)
}

#[test]
fn com_over_one_ankle_loads_only_that_foot_under_dcm_gi_and_proportional() {
    let s = feet();
    let mg = MASS * GRAVITY;
    // Static: r_X = r_C, CoM 0.279 m above the right ankle.
    let r_c = Vec3::new(0.0, -0.04, 0.279);
    let gi = DcmGi::new(DcmGiSettings::default()).unwrap();
    let out = gi.distribute(&s, &gravity(), &r_c, &r_c).unwrap();
    assert_eq!(out.wrenches[1], Wrench::zeros(), "left foot unloaded");
    assert!((out.wrenches[0][2] - mg).abs() < 1e-12);
    // A structural force: no ankle moment (Fig. 5.23B).
    assert!(moment(&out.wrenches[0]).norm() < 1e-12);
    let (eta, saturated) = eta_lever(&s, &r_c).unwrap();
    assert_eq!((eta, saturated), (1.0, false));
    let w = proportional(&s, &gravity(), &r_c, eta).unwrap();
    assert_eq!(w[1], Wrench::zeros());
    assert!((w[0][2] - mg).abs() < 1e-12 && moment(&w[0]).norm() < 1e-12);
}

#[test]
fn plain_pseudoinverse_splits_evenly_and_is_inconsistent_with_statics() {
    // Section 5.10: with W = E the gravity term is split (almost) evenly even
    // when statics needs all the load on one foot. Measured: the left foot
    // takes 49.9 % of m g with the CoM over the right ankle, the difference
    // being carried by ankle moments (the CoPs leave the ankles).
    let s = feet();
    let mg = MASS * GRAVITY;
    let r_c = Vec3::new(0.0, -0.04, 0.279);
    let f = pseudoinverse(&s, &gravity(), &r_c).unwrap();
    let left = f[1][2] / mg;
    println!("pseudoinverse, CoM over right ankle: left share {left:.4}");
    assert!(left > 0.45 && left < 0.5, "left share {left}");
    // It reproduces the body wrench, but the statics-consistent solution has
    // a zero left force and zero ankle moments: the pseudoinverse needs
    // large moments instead (between them the ankles supply the left force's
    // moment about the CoM, about 0.5 m g 0.08 m = 2.7 N m).
    assert!((s.body_wrench(&f, &r_c).unwrap() - gravity()).norm() < 1e-10);
    assert!(moment(&f[0]).norm() > 1.0);
    // Symmetric posture: the even split is the static one.
    let f = pseudoinverse(&s, &gravity(), &Vec3::new(0.0, 0.0, 0.279)).unwrap();
    assert!((f[0][2] - 0.5 * mg).abs() < 1e-10 && (f[1][2] - 0.5 * mg).abs() < 1e-10);
}

#[test]
fn dcm_gi_full_map_reproduces_the_wrench_with_a_small_force_error() {
    // (5.127) literally: W^-1 C^T (C W^-1 C^T)^-1 with W_k = w_k E_6. The body
    // wrench is reproduced exactly; the forces deviate from the policy's
    // s_k f_C (the chapter's "small error, only in the force component").
    let s = feet();
    let mg = MASS * GRAVITY;
    let gi = DcmGi::new(DcmGiSettings::default()).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..=20 {
        let y = -0.04 + 0.004 * f64::from(k);
        let r_c = Vec3::new(0.01, y, 0.279);
        let r_x = Vec3::new(0.015, y, 0.0);
        let body = Wrench::new(1.0, -2.0, mg, 0.5, -0.3, 0.05);
        let full = gi.distribute_full_map(&s, &body, &r_c, &r_x, None);
        let Ok(full) = full else { continue };
        let pol = gi.distribute(&s, &body, &r_c, &r_x).unwrap();
        assert!((s.body_wrench(&full, &r_c).unwrap() - body).norm() < 1e-9);
        for j in 0..2 {
            let df = (force(&full[j]) - force(&pol.wrenches[j])).norm() / mg;
            worst = worst.max(df);
        }
    }
    println!("full-map DCM-GI: largest force deviation from the policy {worst:.4} m g");
    // A deviation exists (the chapter's "small error") ...
    assert!(worst > 1e-6, "{worst}");
    // ... and is as small as measured.
    assert!(worst < REGRESSION_PIN_FULL_MAP_FORCE_DEVIATION, "{worst}");
}

fn arb_state() -> impl Strategy<Value = ([f64; 6], [f64; 3], [f64; 2])> {
    (
        proptest::array::uniform6(-20.0..20.0f64),
        proptest::array::uniform3(-0.05..0.05f64),
        proptest::array::uniform2(-0.1..0.1f64),
    )
}

proptest! {
    #[test]
    fn every_method_reproduces_the_body_wrench((b, c, x) in arb_state(), eta in 0.0..=1.0f64) {
        let s = feet();
        let body = Wrench::new(b[0], b[1], MASS * GRAVITY + b[2], b[3], b[4], b[5]);
        let r_c = Vec3::new(c[0], c[1], 0.279 + c[2]);
        let r_x = Vec3::new(x[0], x[1], 0.0);
        let tol = 1e-9;
        let gi = DcmGi::new(DcmGiSettings::default()).unwrap();
        let o = gi.distribute(&s, &body, &r_c, &r_x).unwrap();
        prop_assert!((s.body_wrench(&o.wrenches, &r_c).unwrap() - body).norm() < tol);
        let v = vrp_gi(&s, &body, &r_c, &r_x).unwrap();
        prop_assert!((s.body_wrench(&v.wrenches, &r_c).unwrap() - body).norm() < tol);
        let w = weighted_gi(&s, &body, &r_c, &[Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3); 4], None).unwrap();
        prop_assert!((s.body_wrench(&w, &r_c).unwrap() - body).norm() < tol);
        let p = proportional(&s, &body, &r_c, eta).unwrap();
        prop_assert!((s.body_wrench(&p, &r_c).unwrap() - body).norm() < tol);
        let z = zmp_distributor(&s, &body, &r_c).unwrap();
        prop_assert!((s.body_wrench(&z.wrenches, &r_c).unwrap() - body).norm() < tol);
    }

    #[test]
    fn multi_point_reproduces_force_and_cop(f in proptest::array::uniform3(-10.0..10.0f64), cop in proptest::array::uniform2(-0.03..0.03f64)) {
        let pts = [Vec3::new(0.058, 0.03, 0.0), Vec3::new(-0.04, 0.03, 0.0), Vec3::new(-0.04, -0.03, 0.0), Vec3::new(0.058, -0.03, 0.0)];
        let fc = Vec3::new(f[0], f[1], 60.0 + f[2]);
        let out = multi_point_pseudoinverse(&pts, &Vec2::new(cop[0], cop[1]), &fc, None).unwrap();
        let sum: Vec3 = out.iter().sum();
        prop_assert!((sum - fc).norm() < 1e-9);
        let xp = pts.iter().zip(&out).map(|(p, f)| p.x * f.z).sum::<f64>() / sum.z;
        prop_assert!((xp - cop[0]).abs() < 1e-12);
    }

    #[test]
    fn no_panic_for_any_f64(v in proptest::array::uniform6(proptest::num::f64::ANY),
                            p in proptest::array::uniform3(proptest::num::f64::ANY),
                            e in proptest::num::f64::ANY) {
        let s = feet();
        let w = Wrench::from_row_slice(&v);
        let r = Vec3::from_row_slice(&p);
        let gi = DcmGi::new(DcmGiSettings::default()).unwrap();
        let _ = gi.distribute(&s, &w, &r, &r);
        let _ = gi.distribute_full_map(&s, &w, &r, &r, Some(&[w; 4]));
        let _ = vrp_gi(&s, &w, &r, &r);
        let _ = weighted_gi(&s, &w, &r, &[Vector6::repeat(e); 4], Some(&[w; 4]));
        let _ = proportional(&s, &w, &r, e);
        let _ = balance_core::distribution::proportional_eta_bounds(&s, &w, &r);
        let _ = zmp_distributor(&s, &w, &r);
        let _ = eta_lever(&s, &r);
        let pts = [r, Vec3::new(0.1, 0.0, 0.0), Vec3::new(0.0, 0.1, 0.0)];
        let _ = multi_point_pseudoinverse(&pts, &Vec2::new(p[0], e), &r, Some(&[Vec2::new(e, e); 3]));
        let _ = balance_core::distribution::replay_sample(&Default::default(), e);
    }
}
