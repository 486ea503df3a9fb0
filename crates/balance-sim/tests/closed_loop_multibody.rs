//! Closed loop on the multibody simulator: the bundled robot under the
//! simple balance controller of Fig. 5.25 (5.128) stands with the CoP inside the
//! BoS, recovers from documented pushes in +x, -x, +y, -y, falls with the
//! controller switched off; identical runs give identical logs; the push-map
//! bisection works for any controller (checked with the position servo).
//!
//! Debug build with optimized dependencies: the controller runs at about
//! 0.15x real time here (balance-core is not optimized in the dev profile),
//! so the 10 s stand takes about 70 s; the tests run in parallel.
//!
//! The chapter claims recovery and a CoP inside the BoS; how large the ZMP
//! excursion, the CoM sag or the final DCM offset are is this
//! implementation's, pinned by the `REGRESSION_PIN_` constants below
//! (measured 2026-12-19 at f138cbd; a change that moves them is a behaviour
//! change to look at, not necessarily a bug).

use std::sync::OnceLock;

use balance_core::Vec2;
use balance_sim::multibody::RunLog;
use balance_sim::push_map::{bisect_push, push_bound, push_survival};
use balance_sim::push_recovery::{
    self, ACCEPTANCE_IMPULSES, ControllerKind, Recording, RunOptions, torso_push,
};

/// Regression pin: of the 10 000 ticks of the 10 s stand, more than this
/// many have both feet loaded (a finite net ZMP). Measured: 9 999 (all but the
/// first).
const REGRESSION_PIN_LOADED_TICKS: usize = 9_900;
/// Regression pin (m): standing 10 s, the CoM height stays within this of
/// its start. Measured: 1e-15 m.
const REGRESSION_PIN_STAND_COM_SAG: f64 = 2e-3;
/// Regression pin (m): standing 10 s, the net ZMP stays within this of the
/// static one (`Recording::peak_cop_excursion`). Measured: 7.3 mm.
const REGRESSION_PIN_STAND_ZMP_EXCURSION: f64 = 0.01;
/// Regression pin (m): after each acceptance push the net ZMP moves toward
/// the push by more than this (the push was a real disturbance: the DCM law
/// with k_X = 300 keeps the DCM within about 1 mm by moving the ZMP).
/// Measured: 44.6 mm (+x, 0.8 N s), 21.3 mm (-x, 0.5 N s), 20.8 mm
/// (+y, 0.4 N s), 19.6 mm (-y, 0.4 N s).
const REGRESSION_PIN_PUSH_ZMP_EXCURSION: f64 = 0.01;
/// Regression pin (m): 2.5 s after the start, the DCM ends within this of
/// its start (horizontally). Measured: 1e-12 to 2e-11 m (the DCM
/// returns to rest exactly; the pin is the looser bound kept from before).
const REGRESSION_PIN_FINAL_DCM_OFFSET: f64 = 0.002;
/// Regression pin (m): after a push the CoM height ends within this of its
/// start (upright). Measured: 2e-11 to 1e-10 m.
const REGRESSION_PIN_PUSH_COM_SAG: f64 = 5e-3;

/// Regression pin (N s): the position servo survives more than this push
/// toward +x (1.5 s runs). Measured: survived 2.5 N s, failed 3 N s (the
/// stiff body tips over its front edge; the chapter's bound (5.2) is for the
/// LIP).
const REGRESSION_PIN_JOINT_HOLD_SURVIVES: f64 = 0.0;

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
    assert!(r.min_cop_margin > 0.0);
    // Standing still: CoM height kept, ZMP does not wander.
    let sag = (r.ticks.last().unwrap().com.z - r.ticks[0].com.z).abs();
    println!(
        "stand 10 s: {checked} loaded ticks, CoM sag {sag:.2e} m, ZMP excursion {:.2e} m",
        r.peak_cop_excursion
    );
    assert!(
        checked > REGRESSION_PIN_LOADED_TICKS,
        "{checked} loaded ticks"
    );
    assert!(sag < REGRESSION_PIN_STAND_COM_SAG, "CoM sag {sag}");
    assert!(
        r.peak_cop_excursion < REGRESSION_PIN_STAND_ZMP_EXCURSION,
        "{}",
        r.peak_cop_excursion
    );
}

/// The acceptance push `k` of `ACCEPTANCE_IMPULSES` (2.5 s runs).
fn acceptance_run(k: usize) -> Recording {
    let (j, dir) = ACCEPTANCE_IMPULSES[k];
    run(
        ControllerKind::SimpleBalance,
        2.5,
        Some((j, Vec2::from(dir))),
    )
}

/// The +x acceptance run, shared by its recovery test and the determinism
/// test (which compares a second, shorter run with its beginning).
fn plus_x_run() -> &'static Recording {
    static RUN: OnceLock<Recording> = OnceLock::new();
    RUN.get_or_init(|| acceptance_run(0))
}

fn recovers(k: usize, r: &Recording) {
    let (j, dir) = ACCEPTANCE_IMPULSES[k];
    let d = Vec2::from(dir);
    assert!(r.recovered(), "push {j} N s toward {d}: {:?}", r.summary);
    // It was a real disturbance: the ZMP moved toward the push; the DCM
    // ends near its start, the CoM upright.
    let r0 = r.ticks[0].dcm;
    let z0 = r.ticks[5].zmp;
    let peak = r
        .ticks
        .iter()
        .map(|w| (w.zmp - z0).dot(&d))
        .filter(|x| x.is_finite())
        .fold(0.0f64, f64::max);
    let end = r.ticks.last().unwrap();
    let dcm_offset = (end.dcm - r0).xy().norm();
    let sag = (end.com.z - r.ticks[0].com.z).abs();
    println!(
        "push {j} N s toward {dir:?}: ZMP excursion {peak:.4} m, final DCM offset {dcm_offset:.2e} m, \
         CoM sag {sag:.2e} m"
    );
    assert!(
        peak > REGRESSION_PIN_PUSH_ZMP_EXCURSION,
        "ZMP excursion {peak}"
    );
    assert!(
        dcm_offset < REGRESSION_PIN_FINAL_DCM_OFFSET,
        "final DCM offset {dcm_offset}"
    );
    assert!(sag < REGRESSION_PIN_PUSH_COM_SAG, "CoM sag {sag}");
}

#[test]
fn simple_balance_recovers_from_push_plus_x() {
    recovers(0, plus_x_run());
}
#[test]
fn simple_balance_recovers_from_push_minus_x() {
    recovers(1, &acceptance_run(1));
}
#[test]
fn simple_balance_recovers_from_push_plus_y() {
    recovers(2, &acceptance_run(2));
}
#[test]
fn simple_balance_recovers_from_push_minus_y() {
    recovers(3, &acceptance_run(3));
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
    // A second run of the +x acceptance push, stopped at 0.8 s (after the
    // push): bitwise the first 800 rows of the shared 2.5 s run.
    let push = Some((ACCEPTANCE_IMPULSES[0].0, Vec2::x()));
    let b = run(ControllerKind::SimpleBalance, 0.8, push);
    assert_eq!(b.log.rows.len(), 800);
    let a = plus_x_run();
    let prefix = RunLog {
        header: a.log.header.clone(),
        rows: a.log.rows[..800].to_vec(),
    };
    assert_eq!(prefix.to_csv().unwrap(), b.log.to_csv().unwrap());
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
    // Three halvings of [0, 4] N s: a bracket 0.5 N s wide.
    assert!((hi - lo - 0.5).abs() < 1e-12, "{lo} {hi}");
    // It fails below 4 N s: beyond the bound (5.2) of the applied 0.1 s push
    // (2.4 N s times `finite_push_factor` 1.33) no CoP in the BoS captures
    // the LIP.
    assert!(hi < 4.0, "{lo} {hi}");
    assert!(lo > REGRESSION_PIN_JOINT_HOLD_SURVIVES, "{lo} {hi}");
    // The bound (5.2) toward +x: M omega s with s the xCoM's distance to the
    // front edge (about 0.058 m): 7 * 5.93 * 0.058 = 2.4 N s.
    let b = push_bound(0.0).unwrap();
    assert!(
        (b - 7.0 * (9.81f64 / 0.279).sqrt() * 0.058).abs() < 0.1,
        "{b}"
    );
    println!("joint hold +x: survived {lo} N s, failed {hi} N s, bound (5.2) {b:.3} N s");
}
