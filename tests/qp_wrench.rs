//! The contact-wrench problem (5.180)/(5.181) of 5.14.3 on both backends:
//! constraints and body wrench hold, dense agrees with clarabel on the
//! linearized problem, the exact cone is never worse than the inscribed
//! pyramid, warm and cold solves agree, infeasible requests fall back to the
//! relaxed form with that status.
//!
//! Property tests run 256 cases each (proptest's default) so the debug suite
//! stays fast; every case is a fresh random feasible problem.

use balance_core::Vec3;
use balance_core::contact::{Contact, ContactSet, Wrench};
use balance_core::math::ConvexPolygon;
use balance_core::optimize::{
    ConicWrenchQp, DenseQpSettings, Relaxation, TwoFootDenseWrenchQp, WrenchBackend, WrenchProblem,
    WrenchSettings, WrenchStatus, kkt_residual,
};
use balance_testkit::contacts::contact_set;
use balance_testkit::wrench_qp::{
    MASS_G, dense, exact_not_worse, foot, linearized_agreement, random_feet, random_problem,
    warm_and_cold,
};
use nalgebra::{Matrix3, Rotation3};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// The clarabel backend of the tests, at tolerance 1e-10: at 1e-9 about 1
/// random problem in 10000 ends within the gap tolerance but 1.3-2.8e-3 N
/// from the dense optimum along a flat direction of the cost (objectives
/// equal to 5e-10), beyond the 1e-3 N agreement asserted below (found by
/// `examples/scan_conic_seeds.rs`).
fn conic(exact: bool) -> ConicWrenchQp<2> {
    balance_testkit::wrench_qp::conic(exact, 1e-10)
}

/// Regression pin: of the random problems of seeds 0..300, more than this
/// many solve with an active inequality (the property tests exercise the
/// active set). Measured 2026-12-19 at f138cbd: 167.
const REGRESSION_PIN_ACTIVE_PROBLEMS: usize = 30;
/// Regression pin (N, N m): the relaxed form (5.181) with a stiff
/// `W_SD = 1e6` on the feasible problem of seed 42 misses the body wrench by
/// less than this (largest component). Measured 2026-12-19 at f138cbd:
/// 3.4e-5. The chapter says only that the relaxed form trades the
/// equality for the penalty.
const REGRESSION_PIN_STIFF_RELAXED_ERROR: f64 = 0.05;

#[test]
fn static_double_support_is_solved_and_admissible() {
    let p = WrenchProblem::new(
        random_feet(Matrix3::identity(), Matrix3::identity()),
        Wrench::new(0.0, 0.0, MASS_G, 0.0, 0.0, 0.0),
        Vec3::new(0.01, 0.0, 0.6),
    );
    let s = dense().solve(&p).unwrap();
    assert_eq!(s.status, WrenchStatus::Solved);
    assert!(s.body_wrench_error.amax() < 1e-8);
    for (k, c) in p.contacts.iter_active() {
        assert!(c.is_admissible(&s.wrenches[k], 1e-9));
    }
    // Symmetric feet about the CoM's y: both feet carry weight.
    assert!(s.wrenches[0][2] > 50.0 && s.wrenches[1][2] > 50.0);
}

/// A foot and a hand on a tilted plate (normal 60 degrees from the
/// vertical): both backends return world-axes wrenches with the moment about
/// each contact origin. The body wrench is reproduced through the world-axes
/// contact map (5.117) and each wrench is admissible as a world wrench; the
/// same numbers read as contact-frame wrenches would miss the body wrench by
/// far, so this fails if the output axes were the contact frames.
#[test]
fn solved_wrenches_are_in_world_axes_on_a_tilted_hand_plate() {
    let plate = Rotation3::from_euler_angles(-std::f64::consts::FRAC_PI_3, 0.0, 0.4).into_inner();
    let hand_bos = ConvexPolygon::rectangle(-0.03, 0.03, -0.03, 0.03).unwrap();
    let hand = Contact::plane(Vec3::new(0.3, 0.25, 0.8), plate, hand_bos, 0.6, 0.01).unwrap();
    let set: ContactSet<2> = contact_set([
        foot(Vec3::new(0.0, -0.1, 0.0), Matrix3::identity(), 0.6),
        hand,
    ]);
    assert!(set.get(1).unwrap().normal().z < 0.6);
    let com = Vec3::new(0.05, 0.0, 0.6);
    let local = [
        Wrench::new(3.0, -2.0, 200.0, 0.5, -1.5, 0.2),
        Wrench::new(1.0, -1.5, 40.0, 0.1, 0.2, 0.05),
    ];
    let mut body = Wrench::zeros();
    for (k, c) in set.iter_active() {
        body += balance_core::contact::contact_map_block(&c.position, &com) * c.to_world(&local[k]);
    }
    let p = WrenchProblem::new(set, body, com);
    let solutions = [dense().solve(&p).unwrap(), conic(true).solve(&p).unwrap()];
    for s in solutions {
        assert_eq!(s.status, WrenchStatus::Solved);
        let back = p.contacts.body_wrench(&s.wrenches, &com).unwrap();
        assert!((back - body).amax() < 1e-5, "{:?}", back - body);
        for (k, c) in p.contacts.iter_active() {
            assert!(c.is_admissible(&s.wrenches[k], 1e-6), "slot {k}");
        }
        let hand = p.contacts.get(1).unwrap();
        assert!(hand.to_local(&s.wrenches[1])[2] > 1.0, "the hand pushes");
        let as_local = [
            p.contacts.get(0).unwrap().to_world(&s.wrenches[0]),
            hand.to_world(&s.wrenches[1]),
        ];
        let wrong = p.contacts.body_wrench(&as_local, &com).unwrap();
        assert!((wrong - body).amax() > 1.0);
    }
}

proptest! {
    #[test]
    fn dense_solutions_satisfy_constraints_and_kkt(seed in any::<u64>()) {
        let p = random_problem(seed);
        let mut qp = dense();
        let s = qp.solve(&p).unwrap();
        prop_assert_eq!(s.status, WrenchStatus::Solved);
        prop_assert!(s.body_wrench_error.amax() < 1e-7, "{:?}", s.body_wrench_error);
        prop_assert!(s.max_violation < 1e-7);
        for (k, c) in p.contacts.iter_active() {
            prop_assert!(c.is_admissible(&s.wrenches[k], 1e-7));
            let rows = c.linear_constraints(4).unwrap();
            prop_assert!(rows.max_violation(&s.wrenches[k]) < 1e-7);
        }
        // KKT of the underlying QP, with the solver's multipliers.
        let (h, qpdata) = qp.strict_qp();
        let x = nalgebra::SVector::<f64, 12>::from_fn(|i, _| s.wrenches[i / 6][i % 6]);
        let mut inner = balance_core::optimize::DenseQp::<12, 6, 22>::new(DenseQpSettings::default()).unwrap();
        inner.set_hessian(h).unwrap();
        inner.solve(qpdata).unwrap();
        let (le, li) = inner.multipliers().unwrap();
        prop_assert!((inner.solution().unwrap() - x).amax() < 1e-9);
        let k = kkt_residual(h, qpdata, &x, &le, &li);
        let scale = 1.0 + le.amax() + li.amax();
        prop_assert!(k.stationarity < 1e-8 * scale && k.dual <= 0.0 && k.complementarity < 1e-7 * scale, "{:?}", k);
    }

    /// Both solved, objectives within 1e-5 relative, forces to 1e-3 N and
    /// moments to 1e-3 N m (clarabel's tolerance).
    #[test]
    fn dense_agrees_with_clarabel_on_the_linearized_problem(seed in any::<u64>()) {
        let p = random_problem(seed);
        let d = dense().solve(&p).unwrap();
        let c = conic(false).solve(&p).unwrap();
        linearized_agreement(&d, &c).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn exact_cone_is_never_worse_than_inscribed_pyramid(seed in any::<u64>()) {
        let p = random_problem(seed);
        let d = dense().solve(&p).unwrap();
        let c = conic(true).solve(&p).unwrap();
        exact_not_worse(&p, &d, &c).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn warm_and_cold_agree_along_a_drifting_sequence(seed in any::<u64>()) {
        for (sw, sc) in warm_and_cold(&random_problem(seed), 20, 0.05, Vec3::zeros()) {
            prop_assert_eq!(sw.status, sc.status);
            if sw.status == WrenchStatus::Solved {
                for k in 0..2 {
                    prop_assert!((sw.wrenches[k] - sc.wrenches[k]).amax() < 1e-8);
                }
            }
        }
    }
}

fn assert_relaxed(s: &balance_core::optimize::WrenchSolution<2>, p: &WrenchProblem<2>, tol: f64) {
    assert_eq!(s.status, WrenchStatus::Relaxed);
    for (k, c) in p.contacts.iter_active() {
        assert!(
            c.is_admissible(&s.wrenches[k], tol),
            "{k}: {:?}",
            s.wrenches[k]
        );
    }
    assert!(
        s.body_wrench_error.amax() > 1e-3,
        "relaxed solution claims to reproduce the wrench"
    );
}

#[test]
fn wrench_outside_the_cone_falls_back_to_relaxed() {
    // Lateral force 2x the friction limit.
    let p = WrenchProblem::new(
        random_feet(Matrix3::identity(), Matrix3::identity()),
        Wrench::new(1.2 * MASS_G, 0.0, MASS_G, 0.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.6),
    );
    assert_relaxed(&dense().solve(&p).unwrap(), &p, 1e-7);
    assert_relaxed(&conic(true).solve(&p).unwrap(), &p, 1e-5);
    let mut strict_only = TwoFootDenseWrenchQp::new(
        WrenchSettings {
            relaxation: Relaxation::Never,
            ..WrenchSettings::default()
        },
        DenseQpSettings::default(),
    )
    .unwrap();
    let s = strict_only.solve(&p).unwrap();
    assert_eq!(s.status, WrenchStatus::Infeasible);
    assert!(s.wrenches.iter().all(|w| w.amax() == 0.0));
}

#[test]
fn zero_total_normal_force_falls_back_to_relaxed() {
    // f_min = 5 N per foot but zero total normal force requested.
    let p = WrenchProblem::new(
        random_feet(Matrix3::identity(), Matrix3::identity()),
        Wrench::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.6),
    );
    let d = dense().solve(&p).unwrap();
    assert_relaxed(&d, &p, 1e-7);
    let c = conic(true).solve(&p).unwrap();
    assert_relaxed(&c, &p, 1e-5);
    // Both feet at their minimum: the relaxed optimum pulls f_n down to it.
    for w in &d.wrenches {
        assert!((w[2] - 5.0).abs() < 1e-6, "{w:?}");
    }
}

#[test]
fn relaxed_form_on_request_approaches_strict_for_feasible_wrench() {
    let p = random_problem(42);
    let mut rel = TwoFootDenseWrenchQp::new(
        WrenchSettings {
            relaxation: Relaxation::Always,
            sd_weight: Wrench::repeat(1e6),
            ..WrenchSettings::default()
        },
        DenseQpSettings::default(),
    )
    .unwrap();
    let s = rel.solve(&p).unwrap();
    assert_eq!(s.status, WrenchStatus::Relaxed);
    // With a stiff W_SD the relaxed wrench error is small but not zero.
    let err = s.body_wrench_error.amax();
    println!("relaxed on request, W_SD 1e6: body wrench error {err:.2e}");
    assert!(err > 0.0, "{:?}", s.body_wrench_error);
    assert!(
        err < REGRESSION_PIN_STIFF_RELAXED_ERROR,
        "{:?}",
        s.body_wrench_error
    );
}

#[test]
fn inactive_contact_carries_no_wrench() {
    let mut p = WrenchProblem::new(
        random_feet(Matrix3::identity(), Matrix3::identity()),
        Wrench::new(0.0, 0.0, MASS_G, 0.0, 0.0, 0.0),
        Vec3::new(0.0, 0.1, 0.6),
    );
    p.contacts.set_active(1, false).unwrap();
    // Body moment about the CoM over the left ankle: zero.
    for s in [dense().solve(&p).unwrap(), conic(true).solve(&p).unwrap()] {
        assert_eq!(s.status, WrenchStatus::Solved);
        assert!(s.wrenches[1].amax() < 1e-6, "{:?}", s.wrenches[1]);
        assert!((s.wrenches[0][2] - MASS_G).abs() < 1e-4);
    }
}

#[test]
fn conic_reuses_its_setup_across_updates() {
    let mut c = conic(true);
    for seed in 0..20 {
        let p = random_problem(seed);
        let s = c.solve(&p).unwrap();
        assert_eq!(s.status, WrenchStatus::Solved);
        // Same answer as a freshly set-up solver.
        let f = conic(true).solve(&p).unwrap();
        for k in 0..2 {
            assert!((s.wrenches[k] - f.wrenches[k]).amax() < 1e-4);
        }
    }
}

#[test]
fn non_finite_body_wrench_is_an_error() {
    let mut p = random_problem(3);
    p.body_wrench[2] = f64::NAN;
    assert!(dense().solve(&p).is_err());
    assert!(conic(true).solve(&p).is_err());
}

#[test]
fn random_problems_exercise_active_inequalities() {
    // The properties above would be weak if no inequality were ever active.
    let mut qp = dense();
    let active = (0..300u64)
        .filter(|&s| qp.solve(&random_problem(s)).unwrap().active_inequalities > 0)
        .count();
    println!("{active} of 300 random problems have an active inequality");
    assert!(
        active > REGRESSION_PIN_ACTIVE_PROBLEMS,
        "only {active} of 300 problems had an active inequality"
    );
}

#[test]
fn stalled_interior_point_runs_are_retried_and_solved() {
    // Seeds of `random_problem` on which clarabel's homogeneous embedding
    // stalled at the backend's 0.999 step fraction (gap stuck near 1e-3 for
    // 200 iterations, status IterationLimit, wrenches 260 N off); the
    // backend retries once with clarabel's default 0.99 (found by
    // `examples/scan_conic_seeds.rs` over 20000 seeds: 3 stalls, none after
    // the retry).
    for (seed, exact) in [
        (12354711474016694571, false),
        (3559784311035703172, false),
        (4608448956280015584, true),
    ] {
        let p = random_problem(seed);
        let d = dense().solve(&p).unwrap();
        let c = conic(exact).solve(&p).unwrap();
        assert_eq!(c.status, WrenchStatus::Solved, "seed {seed}");
        assert!(
            c.objective <= d.objective * (1.0 + 1e-6) + 1e-9,
            "seed {seed}"
        );
        // And the property of its backend holds.
        let check = if exact {
            exact_not_worse(&p, &d, &c)
        } else {
            linearized_agreement(&d, &c)
        };
        assert_eq!(check, Ok(()), "seed {seed}");
    }
}
