//! DCM-GI (5.117)-(5.127): continuity across the double-support area, full
//! unloading exactly at its boundary, the triple- and quadruple-support
//! extension, and the replay of the example of section 5.10.4 (Fig. 5.27).
#![allow(clippy::needless_range_loop)]

use balance_core::contact::{ContactSet, Wrench};
use balance_core::distribution::{
    DcmGi, DcmGiSettings, REPLAY_T0, REPLAY_T1, REPLAY_T2, ReplayGeometry, ReplaySample,
    replay_sample, sample_replay,
};
use balance_core::{GRAVITY, Vec2, Vec3};
use balance_testkit::contacts::{self, HALF_STANCE, contact_set, foot, foot_at, hand};
use nalgebra::Matrix3;
use proptest::prelude::*;

/// Right foot in slot 0, left in slot 1; ankles 80 mm apart.
fn feet() -> ContactSet<4> {
    contacts::feet(HALF_STANCE)
}

/// DS area at the inner BoS edges (Delta r_R = (0, 31.5) mm, Delta r_L = (0, -31.5) mm).
fn inner_gi() -> DcmGi<4> {
    let mut st = DcmGiSettings::<4>::default();
    st.ds_offsets[0] = Vec2::new(0.0, 0.0315);
    st.ds_offsets[1] = Vec2::new(0.0, -0.0315);
    DcmGi::new(st).unwrap()
}

#[test]
fn full_unloading_exactly_at_the_ds_boundary() {
    let s = feet();
    let gi = inner_gi();
    // r_R^ds = (0, -8.5) mm, r_L^ds = (0, 8.5) mm.
    let (sh, sat) = gi.shares(&s, &Vec3::new(0.0, 0.0085, 0.0)).unwrap();
    assert_eq!((sh[0], sh[1]), (0.0, 1.0));
    assert!(!sat);
    let (sh, _) = gi.shares(&s, &Vec3::new(0.0, 0.0085 - 1e-6, 0.0)).unwrap();
    assert!(sh[0] > 0.0 && sh[0] < 1e-4);
    // Beyond the boundary: stays fully unloaded (saturated), no NaN.
    let (sh, sat) = gi.shares(&s, &Vec3::new(0.0, 0.02, 0.0)).unwrap();
    assert_eq!((sh[0], sh[1]), (0.0, 1.0));
    assert!(sat);
    // The singular case r_X = r_k^ds of (5.123) through the whole distribution.
    let body = Wrench::new(0.0, 0.0, 68.7, 0.0, 0.0, 0.0);
    let out = gi
        .distribute(
            &s,
            &body,
            &Vec3::new(0.0, 0.0085, 0.279),
            &Vec3::new(0.0, 0.0085, 0.0),
        )
        .unwrap();
    assert!(out.wrenches.iter().all(|w| w.iter().all(|x| x.is_finite())));
    assert_eq!(out.wrenches[0], Wrench::zeros());
}

/// The replay's triple support: left foot, right foot, hand.
fn triangle() -> ContactSet<4> {
    let g = ReplayGeometry::default();
    let flat = Matrix3::identity();
    contact_set([
        foot_at(g.left_ankle, flat),
        foot_at(g.right_ankle, flat),
        hand(g.hand),
    ])
}

proptest! {
    /// Two contacts: the shares are Lipschitz with constant 1/|dr| (dr = 17 mm
    /// for the inner DS area), inside, across and outside the DS area.
    #[test]
    fn two_contact_shares_are_continuous(x in -0.03..0.03f64, y in -0.03..0.03f64,
                                         dx in -1e-4..1e-4f64, dy in -1e-4..1e-4f64) {
        let s = feet();
        let gi = inner_gi();
        let (a, _) = gi.shares(&s, &Vec3::new(x, y, 0.0)).unwrap();
        let (b, _) = gi.shares(&s, &Vec3::new(x + dx, y + dy, 0.0)).unwrap();
        let d = (dx * dx + dy * dy).sqrt();
        prop_assert!((a[0] - b[0]).abs() <= d / 0.017 + 1e-12);
        prop_assert!((a[0] + a[1] - 1.0).abs() < 1e-12 && a[0] >= 0.0 && a[1] >= 0.0);
    }

    /// Three contacts: barycentric shares, Lipschitz with 1/(smallest
    /// altitude of the triangle) inside and outside (boundary projection).
    #[test]
    fn triangle_shares_are_continuous(x in -0.05..0.08f64, y in -0.25..0.08f64,
                                      dx in -1e-4..1e-4f64, dy in -1e-4..1e-4f64) {
        let s = triangle();
        let gi = DcmGi::<4>::new(DcmGiSettings::default()).unwrap();
        let (a, _) = gi.shares(&s, &Vec3::new(x, y, 0.0)).unwrap();
        let (b, _) = gi.shares(&s, &Vec3::new(x + dx, y + dy, 0.0)).unwrap();
        let d = (dx * dx + dy * dy).sqrt();
        // Smallest altitude of the TS triangle (left, right ankle, hand): 19.0 mm (from the right ankle).
        let h_min = 0.0190;
        for k in 0..3 {
            prop_assert!((a[k] - b[k]).abs() <= d / h_min + 1e-12, "k {} {:?} {:?}", k, a, b);
            prop_assert!(a[k] >= 0.0);
        }
        prop_assert!((a.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn triangle_altitude_used_above() {
    let g = ReplayGeometry::default();
    let (l, r, h) = (g.left_ankle.xy(), g.right_ankle.xy(), g.hand.xy());
    let area2 = ((r - l).x * (h - l).y - (r - l).y * (h - l).x).abs();
    let alt = [
        area2 / (h - r).norm(),
        area2 / (h - l).norm(),
        area2 / (r - l).norm(),
    ];
    let m = alt.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(m > 0.0190 && m < 0.0191, "{alt:?}");
}

#[test]
fn four_contacts_reduce_to_the_edge_lever_rule() {
    // Two feet and two hands: the Wachspress shares on an edge are the
    // two-contact (5.123) shares of that edge, zero for the others.
    let mut s: ContactSet<4> = contact_set([
        foot(0.0, -0.05),
        foot(0.0, 0.05),
        hand(Vec3::new(0.25, 0.2, 0.4)),
        hand(Vec3::new(0.3, -0.15, 0.4)),
    ]);
    let gi = DcmGi::<4>::new(DcmGiSettings::default()).unwrap();
    let (sh, sat) = gi.shares(&s, &Vec3::new(0.0, 0.02, 0.0)).unwrap();
    assert!(!sat);
    assert!((sh[0] - 0.3).abs() < 1e-12 && (sh[1] - 0.7).abs() < 1e-12);
    assert!(sh[2].abs() < 1e-15 && sh[3].abs() < 1e-15);
    // Inside: positive, sums to one, reproduces the point.
    let x = Vec2::new(0.12, 0.01);
    let (sh, _) = gi.shares(&s, &Vec3::new(x.x, x.y, 0.0)).unwrap();
    let pts = gi.ds_points(&s).unwrap();
    let back: Vec2 = (0..4).map(|k| pts[k] * sh[k]).sum();
    assert!((back - x).norm() < 1e-12);
    assert!(sh.iter().all(|&v| v > 0.0));
    // Removing a zero-share contact leaves the distribution unchanged.
    let (sh, _) = gi.shares(&s, &Vec3::new(0.0, 0.02, 0.0)).unwrap();
    s.set_active(3, false).unwrap();
    let (sh3, _) = gi.shares(&s, &Vec3::new(0.0, 0.02, 0.0)).unwrap();
    for k in 0..3 {
        assert!((sh[k] - sh3[k]).abs() < 1e-12);
    }
}

#[test]
fn replay_of_section_5_10_4_unloads_left_foot_at_7s_and_hand_at_9s() {
    let g = ReplayGeometry::default();
    let mg = g.mass * GRAVITY;
    let mut buf = [replay_sample(&g, 0.0).unwrap(); 8001];
    let n = sample_replay(&g, 2.0, 10.0, &mut buf).unwrap();
    assert_eq!(n, 8001);
    let at = |t: f64| replay_sample(&g, t).unwrap();
    // Start (t <= 3 s): TS, all three contacts loaded.
    let s0 = at(REPLAY_T0);
    println!("shares at 3 s [left, right, hand]: {:?}", s0.shares);
    assert!(s0.shares.iter().all(|&s| s > 0.05));
    // Left foot force reaches zero at 7 s (exactly, from the TS side).
    let before = at(REPLAY_T1 - 1e-9);
    assert!(before.forces[0].norm() < 1e-9 * mg);
    assert!(at(REPLAY_T1 - 0.5).forces[0].z > 0.0);
    // Hand share 0.2 at 7 s (the waypoint is one fifth of the way to the hand).
    let s1 = at(REPLAY_T1);
    assert_eq!(s1.contacts, 2);
    assert!((s1.shares[2] - 0.2).abs() < 1e-12);
    // Hand force reaches zero at 9 s; then the right foot carries m g.
    assert!(at(REPLAY_T2 - 1e-9).forces[2].norm() < 1e-9 * mg);
    let s2 = at(REPLAY_T2);
    assert_eq!(s2.contacts, 1);
    assert!((s2.forces[1].z - mg).abs() < 1e-12);
    // Continuity across both switches and monotone unloading (1 ms samples).
    let samples: &[ReplaySample] = &buf[..n];
    let mut max_jump: f64 = 0.0;
    for w in samples.windows(2) {
        for k in 0..3 {
            max_jump = max_jump.max((w[1].forces[k] - w[0].forces[k]).norm());
        }
        if w[1].t <= REPLAY_T1 {
            assert!(w[1].forces[0].z <= w[0].forces[0].z + 1e-12);
        }
        if w[0].t >= REPLAY_T1 && w[1].t <= REPLAY_T2 {
            assert!(w[1].forces[2].z <= w[0].forces[2].z + 1e-12);
        }
        let total: f64 = w[1].forces.iter().map(|f| f.z).sum();
        assert!((total - mg).abs() < 1e-9);
    }
    println!("largest force step per 1 ms sample: {max_jump:.5} N (m g = {mg:.2} N)");
    // Quintic: peak rate 1.875 * share change / duration; well below 0.1 N per ms.
    assert!(max_jump < 0.05, "{max_jump}");
}

#[test]
fn replay_models_inertial_body_wrench_and_vrp_gi() {
    use balance_core::distribution::{ReplayBodyWrench, ReplayDistributor};
    let base = ReplayGeometry::default();
    let inertial = ReplayGeometry {
        body_wrench: ReplayBodyWrench::Inertial,
        ..base
    };
    // A quarter into the first quintic (3 s to 7 s): the CoM's acceleration
    // m (b - a) 60 s (1 - s)(1 - 2 s) / T^2 at s = 1/4, T = 4 s.
    let s = replay_sample(&inertial, 4.0).unwrap();
    let k = 60.0 * 0.25 * 0.75 * 0.5 / 16.0;
    let f: Vec3 = s.forces.iter().sum();
    assert!((f.x - base.mass * k * 0.030).abs() < 1e-9, "{f:?}");
    assert!((f.y + base.mass * k * 0.075).abs() < 1e-9, "{f:?}");
    let q = replay_sample(&base, 4.0).unwrap();
    assert!(
        q.forces
            .iter()
            .all(|f| f.x.abs() < 1e-12 && f.y.abs() < 1e-12)
    );
    // The hand is a point contact: no moment, in every model.
    assert_eq!(s.moments[2], Vec3::zeros());
    // VRP-GI: the VRP r_X - rdot_X / omega leads the DCM while it moves and
    // coincides with it at rest.
    let vrp = ReplayGeometry {
        distributor: ReplayDistributor::VrpGi,
        ..base
    };
    let moving = replay_sample(&vrp, 5.0).unwrap();
    assert!((moving.shares[0] - replay_sample(&base, 5.0).unwrap().shares[0]).abs() > 1e-3);
    let rest = replay_sample(&vrp, 2.0).unwrap();
    assert_eq!(rest.shares, replay_sample(&base, 2.0).unwrap().shares);
}
