//! Closed loop on the multibody simulator: the bundled robot under the
//! simple balance controller of Fig. 5.25 (5.128) stands with the CoP inside the
//! BoS, recovers from documented pushes in +x, -x, +y, -y, falls with the
//! controller switched off; identical runs give identical logs; the push-map
//! bisection works for any controller (checked with the position servo).
//!
//! Debug build with optimized dependencies: the controller runs at about
//! 0.15x real time here (balance-core is not optimized in the dev profile),
//! so the 10 s stand takes about 70 s; the tests run in parallel.

use balance_core::Vec2;
use balance_sim::push_map::{bisect_push, push_bound, push_survival};
use balance_sim::push_recovery::{
    self, ACCEPTANCE_IMPULSES, ControllerKind, Recording, RunOptions, torso_push,
};

fn options(controller: ControllerKind, duration: f64, push: Option<(f64, Vec2)>) -> RunOptions {
    RunOptions {
        controller,
        duration,
        push: push.map(|(j, d)| torso_push(j, d)),
        solver_iterations: 1,
        progress: false,
    }
}

fn run(controller: ControllerKind, duration: f64, push: Option<(f64, Vec2)>) -> Recording {
    push_recovery::run(&options(controller, duration, push)).unwrap()
}

#[test]
fn simple_balance_stands_10_s_with_cop_inside_bos() {
    let r = run(ControllerKind::SimpleBalance, 10.0, None);
    assert!(r.recovered(), "{:?}", r.summary);
    assert!((r.ticks.last().unwrap().t - 10.0).abs() < 2e-3);
    // Every loaded tick: each foot's CoP inside its sole polygon and the net
    // ZMP inside the convex hull of both (signed distance > 0).
    let mut checked = 0;
    for row in &r.ticks {
        if row.zmp.iter().all(|x| x.is_finite()) {
            assert!(
                r.support.signed_distance(&row.zmp) > 0.0,
                "t {} zmp {}",
                row.t,
                row.zmp
            );
            checked += 1;
        }
        for (c, f) in row.foot_cop.iter().zip(&r.feet) {
            if c.iter().all(|x| x.is_finite()) {
                assert!(f.signed_distance(c) > 0.0, "t {} foot cop {c}", row.t);
            }
        }
    }
    assert!(checked > 9_900, "{checked} loaded ticks");
    assert!(r.min_cop_margin > 0.0);
    // Standing still: CoM height kept, ZMP does not wander.
    let last = r.ticks.last().unwrap();
    assert!(
        (last.com.z - r.ticks[0].com.z).abs() < 2e-3,
        "{}",
        last.com.z
    );
    assert!(r.peak_cop_excursion < 0.01, "{}", r.peak_cop_excursion);
}

fn recovers(k: usize) {
    let (j, dir) = ACCEPTANCE_IMPULSES[k];
    let d = Vec2::new(dir[0], dir[1]);
    let r = run(ControllerKind::SimpleBalance, 2.5, Some((j, d)));
    assert!(r.recovered(), "push {j} N s toward {d}: {:?}", r.summary);
    // It was a real disturbance: the DCM law (k_X = 300) keeps the DCM
    // within about 1 mm (measured) by moving the net ZMP toward the push by
    // more than 10 mm; the DCM ends within 2 mm of its start, CoM upright.
    let r0 = r.ticks[0].dcm;
    let z0 = r.ticks[5].zmp;
    let peak = r
        .ticks
        .iter()
        .map(|w| (w.zmp - z0).dot(&d))
        .filter(|x| x.is_finite())
        .fold(0.0f64, f64::max);
    assert!(peak > 0.01, "ZMP excursion {peak}");
    let end = r.ticks.last().unwrap();
    assert!(
        (end.dcm - r0).xy().norm() < 0.002,
        "final DCM offset {}",
        (end.dcm - r0).xy().norm()
    );
    assert!((end.com.z - r.ticks[0].com.z).abs() < 5e-3);
}

#[test]
fn simple_balance_recovers_from_push_plus_x() {
    recovers(0);
}
#[test]
fn simple_balance_recovers_from_push_minus_x() {
    recovers(1);
}
#[test]
fn simple_balance_recovers_from_push_plus_y() {
    recovers(2);
}
#[test]
fn simple_balance_recovers_from_push_minus_y() {
    recovers(3);
}

#[test]
fn controller_off_falls_and_summary_says_so() {
    let r = run(ControllerKind::Off, 1.5, None);
    assert!(r.summary.fell, "{:?}", r.summary);
    assert!(!r.recovered());
    let text = push_recovery::summary_text(&r, &options(ControllerKind::Off, 1.5, None), None);
    assert!(text.contains("FELL"), "{text}");
    // The log shows it: the CoM height column drops below half its start.
    let col = r.log.header.iter().position(|h| h == "com_z").unwrap();
    let z0 = r.log.rows[0][col];
    assert!(r.log.rows.iter().any(|row| row[col] < 0.5 * z0));
}

#[test]
fn identical_runs_give_identical_logs() {
    let push = Some((ACCEPTANCE_IMPULSES[0].0, Vec2::x()));
    let a = run(ControllerKind::SimpleBalance, 0.8, push);
    let b = run(ControllerKind::SimpleBalance, 0.8, push);
    assert_eq!(a.log.rows.len(), 800);
    assert_eq!(a.log.to_csv().unwrap(), b.log.to_csv().unwrap());
}

#[test]
fn bisection_brackets_a_threshold_exactly() {
    let mut calls = 0;
    let (lo, hi) = bisect_push(
        |j| {
            calls += 1;
            Ok(j <= 1.234)
        },
        4.0,
        10,
    )
    .unwrap();
    assert_eq!(calls, 11);
    assert!(
        lo <= 1.234 && 1.234 < hi && hi - lo <= 4.0 / 1024.0 + 1e-15,
        "{lo} {hi}"
    );
    // Survives the whole range: no bisection.
    assert_eq!(bisect_push(|_| Ok(true), 2.0, 5).unwrap(), (2.0, 2.0));
}

#[test]
fn push_survival_bisection_with_joint_hold() {
    // The position servo holding the posture (a stiff body on its feet):
    // the bracket is consistent with the simulation at both ends.
    let f = push_survival(ControllerKind::JointHold, 1.5, 1);
    let (lo, hi) = bisect_push(|j| f(j, Vec2::x()), 4.0, 3).unwrap();
    assert!(
        lo > 0.0 && hi < 4.0 && (hi - lo - 0.5).abs() < 1e-12,
        "{lo} {hi}"
    );
    // The bound (5.2) toward +x: M omega s with s the xCoM's distance to the
    // front edge (about 0.058 m): 7 * 5.93 * 0.058 = 2.4 N s.
    let b = push_bound(0.0).unwrap();
    assert!(
        (b - 7.0 * (9.81f64 / 0.279).sqrt() * 0.058).abs() < 0.1,
        "{b}"
    );
    println!("joint hold +x: survived {lo} N s, failed {hi} N s, bound (5.2) {b:.3} N s");
}
